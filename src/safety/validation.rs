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

/// First bad input for `robot` and `settings` (one radius per human capsule), if any.
pub(super) fn validate(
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
