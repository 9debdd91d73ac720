//! Input validation: the first input that is not a physical state, named for status 4.

use crate::geometry::Vec3;
use crate::robot::Robot;

use super::io::{ControllerInputs, InvalidInput, Signal};
use super::settings::SafetySettings;

/// A joint more than this beyond its limit (rad) is not a physical state; closer, it is a
/// plant that overshot and gets the control that brings it back.
const JOINT_RANGE_SLACK: f64 = 100.0;
/// A joint faster than this multiple of its speed limit is not a physical state.
pub(super) const JOINT_SPEED_FACTOR: f64 = 10.0;
/// A baseline control beyond this multiple of the input bound `u_max` is not a control any
/// baseline means (and beyond it the torque arithmetic could overflow): invalid input.
const U_REF_FACTOR: f64 = 1.0e3;
/// No human point is farther from the origin than this (m).
const HUMAN_POSITION_LIMIT: f64 = 1.0e3;
/// No human point moves faster than this (m/s).
const HUMAN_SPEED_LIMIT: f64 = 15.0;

/// The limits beyond which the controller takes an input for no physical state (status 4).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InputLimits {
    /// How far beyond its position limit a joint may be (rad).
    pub joint_range_slack: f64,
    /// How many times its speed limit a joint may move.
    pub joint_speed_factor: f64,
    /// How many times the input bound `u_max` a baseline control may be.
    pub u_ref_factor: f64,
    /// How far from the origin a human point may be (m).
    pub human_position: f64,
    /// How fast a human point may move (m/s).
    pub human_speed: f64,
}

impl InputLimits {
    /// The limits [`validate`] checks.
    pub const CHECKED: InputLimits = InputLimits {
        joint_range_slack: JOINT_RANGE_SLACK,
        joint_speed_factor: JOINT_SPEED_FACTOR,
        u_ref_factor: U_REF_FACTOR,
        human_position: HUMAN_POSITION_LIMIT,
        human_speed: HUMAN_SPEED_LIMIT,
    };
}

/// First bad input for `robot` and `settings` (one radius per human capsule), if any.
pub(super) fn validate(
    robot: &Robot,
    settings: &SafetySettings,
    inputs: &ControllerInputs,
) -> Result<(), InvalidInput> {
    if plainly_valid(robot, settings, inputs) {
        return Ok(());
    }
    first_invalid(robot, settings, inputs)
}

/// [`validate`] check by check.
fn first_invalid(
    robot: &Robot,
    settings: &SafetySettings,
    inputs: &ControllerInputs,
) -> Result<(), InvalidInput> {
    validate_joints(robot, inputs)?;
    let n_human = settings.human_radius.len();
    if inputs.human.len() != n_human {
        return Err(InvalidInput {
            signal: Signal::HumanA,
            index: inputs.human.len(),
            value: f64::NAN,
            why: "wrong number of human capsules",
        });
    }
    for (i, h) in inputs.human.iter().enumerate() {
        let r = settings.human_radius[i];
        if !(r.is_finite() && r >= 0.0) {
            return Err(InvalidInput {
                signal: Signal::HumanRadius,
                index: i,
                value: r,
                why: "radius must be finite and >= 0",
            });
        }
        check_human_point(Signal::HumanA, i, &h.a, HUMAN_POSITION_LIMIT)?;
        check_human_point(Signal::HumanB, i, &h.b, HUMAN_POSITION_LIMIT)?;
        check_human_point(Signal::HumanVa, i, &h.va, HUMAN_SPEED_LIMIT)?;
        check_human_point(Signal::HumanVb, i, &h.vb, HUMAN_SPEED_LIMIT)?;
    }
    Ok(())
}

/// Whether every check of [`validate`] passes, each human point well inside its limit: one
/// pass without early exit (vector instructions); when it says no, [`validate`] runs the
/// checks one by one to name the first failure (or find none, for a point just inside).
fn plainly_valid(robot: &Robot, settings: &SafetySettings, inputs: &ControllerInputs) -> bool {
    let (q_min, q_max, dq_max) = (robot.q_min(), robot.q_max(), robot.dq_max());
    let u_max = robot.u_max();
    let mut valid = inputs.human.len() == settings.human_radius.len();
    for j in 0..robot.dof() {
        let (q, dq, u) = (inputs.q[j], inputs.dq[j], inputs.u_ref[j]);
        valid &= q.is_finite() & (q >= q_min[j] - JOINT_RANGE_SLACK);
        valid &= q <= q_max[j] + JOINT_RANGE_SLACK;
        valid &= dq.is_finite() & (dq.abs() <= JOINT_SPEED_FACTOR * dq_max[j]);
        valid &= u.is_finite() & (u.abs() <= U_REF_FACTOR * u_max[j]);
    }
    let inside = |v: &Vec3, limit: f64| v.norm_squared() < 0.99 * limit * limit;
    for (h, &r) in inputs.human.iter().zip(&settings.human_radius) {
        valid &= r.is_finite() & (r >= 0.0);
        valid &= inside(&h.a, HUMAN_POSITION_LIMIT) & inside(&h.b, HUMAN_POSITION_LIMIT);
        valid &= inside(&h.va, HUMAN_SPEED_LIMIT) & inside(&h.vb, HUMAN_SPEED_LIMIT);
    }
    valid
}

/// First bad joint position, speed or baseline control, joint by joint.
fn validate_joints(robot: &Robot, inputs: &ControllerInputs) -> Result<(), InvalidInput> {
    let (q_min, q_max, dq_max) = (robot.q_min(), robot.q_max(), robot.dq_max());
    let u_max = robot.u_max();
    let bad = |signal, index, value, why| {
        Err(InvalidInput {
            signal,
            index,
            value,
            why,
        })
    };
    for j in 0..robot.dof() {
        let (q, dq, u) = (inputs.q[j], inputs.dq[j], inputs.u_ref[j]);
        if !q.is_finite() {
            return bad(Signal::Q, j, q, "not a finite number");
        }
        if q < q_min[j] - JOINT_RANGE_SLACK || q > q_max[j] + JOINT_RANGE_SLACK {
            return bad(Signal::Q, j, q, "more than 100 rad beyond the joint limit");
        }
        if !dq.is_finite() {
            return bad(Signal::Dq, j, dq, "not a finite number");
        }
        if dq.abs() > JOINT_SPEED_FACTOR * dq_max[j] {
            return bad(
                Signal::Dq,
                j,
                dq,
                "more than 10 times the joint speed limit",
            );
        }
        if !u.is_finite() {
            return bad(Signal::URef, j, u, "not a finite number");
        }
        if u.abs() > U_REF_FACTOR * u_max[j] {
            return bad(
                Signal::URef,
                j,
                u,
                "more than 1000 times the input bound u_max",
            );
        }
    }
    Ok(())
}

/// A human point or velocity `v` must be finite and within `limit` (m or m/s).
fn check_human_point(
    signal: Signal,
    index: usize,
    v: &Vec3,
    limit: f64,
) -> Result<(), InvalidInput> {
    // The common case without a square root: well inside the limit, hence finite (a NaN or
    // infinite component, or an overflow, makes the comparison false).
    if v.norm_squared() < 0.99 * limit * limit {
        return Ok(());
    }
    if let Some(&x) = v.iter().find(|x| !x.is_finite()) {
        return Err(InvalidInput {
            signal,
            index,
            value: x,
            why: "not a finite number",
        });
    }
    if v.norm() > limit {
        let why = if limit == HUMAN_SPEED_LIMIT {
            "faster than 15 m/s: not a human"
        } else {
            "farther than 1 km from the origin"
        };
        return Err(InvalidInput {
            signal,
            index,
            value: v.norm(),
            why,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::SplitMix64;

    /// A value near `limit` (either sign): inside, on it, just beyond, far beyond, or not a
    /// number.
    fn near_limit(rng: &mut SplitMix64, limit: f64) -> f64 {
        let sign = if rng.uniform(0.0, 1.0) < 0.5 {
            -1.0
        } else {
            1.0
        };
        let scale = [0.5, 0.995, 1.0, 1.0 + 1e-12, 2.0][(rng.next_u64() % 5) as usize];
        match rng.next_u64() % 40 {
            0 => f64::NAN,
            1 => f64::INFINITY * sign,
            _ => sign * limit * scale,
        }
    }

    /// The one-pass shortcut answers what the checks one by one answer, on inputs drawn
    /// around every limit (joints, baseline control, human points and speeds, radii), with
    /// NaN and infinities; and it takes the common case.
    #[test]
    fn shortcut_validation_answers_as_the_checks_one_by_one() {
        let robot = Robot::builtin("m16ib").unwrap();
        let (q_min, q_max, dq_max, u_max) =
            (robot.q_min(), robot.q_max(), robot.dq_max(), robot.u_max());
        let mut rng = SplitMix64::new(31);
        let (mut shortcut, mut bad) = (0, 0);
        for _ in 0..20000 {
            let n_human = 1 + (rng.next_u64() % 3) as usize;
            let mut inputs = ControllerInputs::new(n_human);
            let rare = |rng: &mut SplitMix64| rng.next_u64().is_multiple_of(30);
            for j in 0..robot.dof() {
                inputs.q[j] = rng.uniform(q_min[j], q_max[j]);
                if rare(&mut rng) {
                    inputs.q[j] = q_max[j] + near_limit(&mut rng, JOINT_RANGE_SLACK);
                }
                inputs.dq[j] = rng.uniform(-dq_max[j], dq_max[j]);
                if rare(&mut rng) {
                    inputs.dq[j] = near_limit(&mut rng, JOINT_SPEED_FACTOR * dq_max[j]);
                }
                inputs.u_ref[j] = rng.uniform(-u_max[j], u_max[j]);
                if rare(&mut rng) {
                    inputs.u_ref[j] = near_limit(&mut rng, U_REF_FACTOR * u_max[j]);
                }
            }
            let mut radius = vec![0.1; n_human];
            for (h, r) in inputs.human.iter_mut().zip(&mut radius) {
                for (v, limit) in [
                    (&mut h.a, HUMAN_POSITION_LIMIT),
                    (&mut h.b, HUMAN_POSITION_LIMIT),
                    (&mut h.va, HUMAN_SPEED_LIMIT),
                    (&mut h.vb, HUMAN_SPEED_LIMIT),
                ] {
                    *v = Vec3::new(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), 0.5);
                    if rare(&mut rng) {
                        v[(rng.next_u64() % 3) as usize] = near_limit(&mut rng, limit);
                    }
                }
                if rare(&mut rng) {
                    *r = [-0.1, f64::NAN, 0.0][(rng.next_u64() % 3) as usize];
                }
            }
            let settings = SafetySettings::new(radius, vec![0.2; n_human], 0.05);
            let want = first_invalid(&robot, &settings, &inputs);
            let got = validate(&robot, &settings, &inputs);
            let key = |r: &Result<(), InvalidInput>| {
                r.map_err(|e| (e.signal, e.index, e.value.to_bits(), e.why))
            };
            assert_eq!(key(&got), key(&want), "{inputs:?}");
            shortcut += plainly_valid(&robot, &settings, &inputs) as usize;
            bad += want.is_err() as usize;
        }
        assert!(
            shortcut > 5000 && bad > 2000,
            "{shortcut} shortcuts, {bad} invalid"
        );
    }
}
