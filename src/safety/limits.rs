//! Input bounds (Omega) and joint limits (U_Gamma) as constraints on `u`.
//!
//! Joint limits keep every joint viable (see [`super::viability`]): within one sample its
//! speed stays within the limit and it can still stop before its position limits with the
//! deceleration its drive always has. For acceleration input they tighten the input box,
//! for torque input they are rows on `q'' = A u + b` (the control map).

use crate::math::SplitMix64;
use crate::robot::{InputKind, JointMatrix, JointVector, Robot, MAX_DOF};

use super::constraint_rows::RowSet;
use super::qp::LinearConstraint;
use super::viability::JointRange;
use super::ControllerError;

/// `q'' = a u + b`: identity for acceleration input, `M^-1 (u - N)` for torque input.
#[derive(Clone, Copy, Debug)]
pub(super) struct ControlMap {
    /// Acceleration per unit input.
    pub a: JointMatrix,
    /// Acceleration at zero input (rad/s^2).
    pub b: JointVector,
}

impl ControlMap {
    /// The map of `robot` at state (`q`, `dq`); `None` when the mass matrix is singular.
    pub fn new(robot: &Robot, q: &JointVector, dq: &JointVector) -> Option<Self> {
        let n = robot.dof();
        match robot.input_kind() {
            InputKind::Acceleration => {
                let mut a = JointMatrix::zeros();
                for j in 0..n {
                    a[(j, j)] = 1.0;
                }
                Some(Self {
                    a,
                    b: JointVector::zeros(),
                })
            }
            InputKind::Torque => {
                let m = robot.mass_matrix(q).ok()?;
                let bias = robot.bias_forces(q, dq).ok()?;
                let m_inv = invert_leading_block(&m, n)?;
                Some(Self {
                    a: m_inv,
                    b: -(m_inv * bias),
                })
            }
        }
    }
}

/// Inverse of the leading `n x n` block of a symmetric positive definite matrix, zero elsewhere.
fn invert_leading_block(m: &JointMatrix, n: usize) -> Option<JointMatrix> {
    let mut padded = *m;
    for j in n..padded.nrows() {
        padded[(j, j)] = 1.0;
    }
    let inv = padded.cholesky()?.inverse();
    let mut out = JointMatrix::zeros();
    out.view_mut((0, 0), (n, n))
        .copy_from(&inv.view((0, 0), (n, n)));
    Some(out)
}

/// Bounds on the input, `lo <= u <= hi` (same unit as `u`).
#[derive(Clone, Copy, Debug)]
pub(super) struct InputBox {
    /// Lower bound.
    pub lo: JointVector,
    /// Upper bound.
    pub hi: JointVector,
}

impl InputBox {
    /// The box `[-u_max, u_max]`; zero-width past the robot's joints.
    pub fn of(robot: &Robot) -> Self {
        let hi = robot.u_max();
        Self { lo: -hi, hi }
    }
}

/// The fraction of the sampled torque headroom a torque robot's braking deceleration uses:
/// the bound is taken over sampled states, so it keeps a tenth in reserve between samples.
const TORQUE_HEADROOM_SHARE: f64 = 0.9;
/// Grid points per joint for the mass-matrix bound of a robot with at most two joints.
const GRID_POINTS: usize = 65;
/// Random postures for the mass-matrix bound of a robot with more joints.
const RANDOM_POSTURES: usize = 4096;

/// Time step (s) of the finite difference that measures how fast a torque robot's
/// acceleration drifts under a held torque.
const JERK_PROBE: f64 = 1e-4;
/// Factor on the sampled drift rate: the maximum is taken over sampled states only.
const JERK_SAFETY: f64 = 2.0;

/// Every joint's limits and the deceleration it can always produce, fixed per robot.
#[derive(Clone, Debug)]
pub(super) struct JointLimits {
    ranges: [JointRange; MAX_DOF],
    /// Bound on how fast each joint's acceleration drifts under a held torque (rad/s^3);
    /// zero for acceleration input, whose acceleration is the input itself.
    jerk: JointVector,
    dof: usize,
}

impl JointLimits {
    /// The limits of `robot`. Acceleration input: the deceleration is `u_max`. Torque input:
    /// `D_j = s d_j` with `d_j = u_max_j / max M_jj` and the largest `s` with
    /// `sum_k max|M_jk| D_k + max|N_j| <= u_max_j` for every joint (maxima over sampled
    /// postures and speeds up to the limit), times [`TORQUE_HEADROOM_SHARE`]: then braking
    /// every joint at once at up to `D` is within the torque bounds in every state.
    pub fn of(robot: &Robot) -> Result<Self, ControllerError> {
        let decel = match robot.input_kind() {
            InputKind::Acceleration => robot.u_max(),
            InputKind::Torque => torque_decelerations(robot)?,
        };
        let (q_min, q_max, dq_max) = (robot.q_min(), robot.q_max(), robot.dq_max());
        let mut ranges = [JointRange {
            q_min: 0.0,
            q_max: 0.0,
            dq_max: 0.0,
            decel: 1.0,
        }; MAX_DOF];
        for (j, range) in ranges.iter_mut().enumerate().take(robot.dof()) {
            *range = JointRange {
                q_min: q_min[j],
                q_max: q_max[j],
                dq_max: dq_max[j],
                decel: decel[j],
            };
        }
        let jerk = match robot.input_kind() {
            InputKind::Acceleration => JointVector::zeros(),
            InputKind::Torque => torque_jerk_bound(robot)? * JERK_SAFETY,
        };
        Ok(Self {
            ranges,
            jerk,
            dof: robot.dof(),
        })
    }

    /// Joint `j`'s range for the viability rows of a torque robot over a sample `dt`: the
    /// position limits moved in by how far the plant can end up from the predicted state. The
    /// rows hold the acceleration of the sample's start; under the held torque it drifts by at
    /// most `J t`, so the end of the sample is off by `J dt^3/6` in position and `J dt^2/2` in
    /// speed, which moves `q + S(v)` by at most `J dt^3/6 + (v_max/D + dt/2) J dt^2/2`.
    fn drift_safe_range(&self, j: usize, dt: f64) -> JointRange {
        let range = self.ranges[j];
        let (jerk, dt2) = (self.jerk[j], dt * dt);
        let slope = range.dq_max / range.decel + 0.5 * dt;
        let margin = (jerk * dt2 * dt / 6.0 + slope * jerk * dt2 / 2.0)
            .min(0.25 * (range.q_max - range.q_min));
        JointRange {
            q_min: range.q_min + margin,
            q_max: range.q_max - margin,
            ..range
        }
    }

    /// The time to stop from the speed limit at the guaranteed deceleration, slowest joint (s).
    pub fn stopping_time(&self) -> f64 {
        self.ranges[..self.dof]
            .iter()
            .map(|r| r.dq_max / r.decel)
            .fold(0.0, f64::max)
    }

    /// Tighten the box of an acceleration-driven robot to the viable accelerations over the
    /// sample `dt` (never empty: past a limit it shrinks to the returning acceleration).
    pub fn tighten_box(&self, q: &JointVector, dq: &JointVector, dt: f64, bounds: &mut InputBox) {
        for j in 0..self.dof {
            (bounds.lo[j], bounds.hi[j]) =
                self.ranges[j].acceleration_range(q[j], dq[j], dt, bounds.lo[j], bounds.hi[j]);
        }
    }

    /// Rows of a torque-driven robot, appended to `rows` after its safety rows: every joint's
    /// acceleration `A_j u + b_j` within its viable range over the sample `dt`.
    pub fn push_rows(
        &self,
        q: &JointVector,
        dq: &JointVector,
        dt: f64,
        map: &ControlMap,
        rows: &mut RowSet,
    ) {
        for j in 0..self.dof {
            let range = self.drift_safe_range(j, dt);
            let (lo, hi) =
                range.acceleration_range(q[j], dq[j], dt, f64::NEG_INFINITY, f64::INFINITY);
            let a_row: JointVector = map.a.row(j).transpose();
            rows.push_limit(LinearConstraint {
                a: a_row,
                b: hi - map.b[j],
            });
            rows.push_limit(LinearConstraint {
                a: -a_row,
                b: map.b[j] - lo,
            });
        }
    }
}

/// Largest `|d q''/dt|` of every joint (rad/s^3) under a held torque at a corner of the torque
/// box, over the postures and speeds of [`dynamics_bounds`]: `q''` at the state and at the
/// state a short time `JERK_PROBE` later, by finite difference.
fn torque_jerk_bound(robot: &Robot) -> Result<JointVector, ControllerError> {
    let n = robot.dof();
    let failed = |e: crate::robot::RobotError| ControllerError::Settings(e.to_string());
    let u_max = robot.u_max();
    let dq_max = robot.dq_max();
    let mut jerk = JointVector::zeros();
    let h = JERK_PROBE;
    let mut rng = SplitMix64::new(0x7e4c_d41f);
    // Few joints: every speed and torque corner per posture; more: one random corner of each.
    let corners = if n <= 2 { 1usize << (2 * n) } else { 1 };
    let sign = |bit: bool| if bit { 1.0 } else { -1.0 };
    for p in 0..posture_count(n) {
        let q = sampled_posture(robot, p, &mut rng);
        for c in 0..corners {
            let code = if n <= 2 { c } else { rng.next_u64() as usize };
            let (mut dq, mut u) = (JointVector::zeros(), JointVector::zeros());
            for j in 0..n {
                dq[j] = sign(code >> j & 1 == 1) * dq_max[j];
                u[j] = sign(code >> (j + n) & 1 == 1) * u_max[j];
            }
            let ddq = robot.forward_dynamics(&q, &dq, &u).map_err(failed)?;
            let (q_h, dq_h) = (q + dq * h + ddq * (0.5 * h * h), dq + ddq * h);
            let ddq_h = robot.forward_dynamics(&q_h, &dq_h, &u).map_err(failed)?;
            jerk = jerk.zip_map(&((ddq_h - ddq) / h), |a, b| a.max(b.abs()));
        }
    }
    Ok(jerk)
}

/// The braking deceleration of every joint of a torque robot (see [`JointLimits::of`]).
fn torque_decelerations(robot: &Robot) -> Result<JointVector, ControllerError> {
    let n = robot.dof();
    let (mass_bound, bias_bound) = dynamics_bounds(robot)?;
    let u_max = robot.u_max();
    let mut scale = JointVector::zeros();
    for j in 0..n {
        scale[j] = u_max[j] / mass_bound[(j, j)];
    }
    let mut share = f64::INFINITY;
    for j in 0..n {
        let demand: f64 = (0..n).map(|k| mass_bound[(j, k)] * scale[k]).sum();
        share = share.min((u_max[j] - bias_bound[j]) / demand);
    }
    if !(share > 0.0 && share.is_finite()) {
        return Err(ControllerError::Settings(
            "the torque bounds cannot brake the robot against its bias forces at the speed limit"
                .into(),
        ));
    }
    Ok(scale * (share * TORQUE_HEADROOM_SHARE))
}

/// Entry-wise maxima of `|M(q)|` and `|N(q, dq)|` over sampled postures within the joint
/// limits and speeds in `{-dq_max, 0, dq_max}` per joint.
fn dynamics_bounds(robot: &Robot) -> Result<(JointMatrix, JointVector), ControllerError> {
    let n = robot.dof();
    let dq_max = robot.dq_max();
    let failed = |e: crate::robot::RobotError| ControllerError::Settings(e.to_string());
    let mut mass = JointMatrix::zeros();
    let mut bias = JointVector::zeros();
    let mut rng = SplitMix64::new(0x5afe_b4a6e);
    let postures = posture_count(n);
    let speed_corners = 3usize.pow(n as u32).min(729);
    for p in 0..postures {
        let q = sampled_posture(robot, p, &mut rng);
        let m = robot.mass_matrix(&q).map_err(failed)?;
        mass = mass.zip_map(&m, |a, b| a.max(b.abs()));
        for c in 0..speed_corners {
            let mut dq = JointVector::zeros();
            let mut code = c;
            for j in 0..n {
                dq[j] = (code % 3) as f64 - 1.0;
                dq[j] *= dq_max[j];
                code /= 3;
            }
            let nb = robot.bias_forces(&q, &dq).map_err(failed)?;
            bias = bias.zip_map(&nb, |a, b| a.max(b.abs()));
        }
    }
    Ok((mass, bias))
}

/// How many postures the dynamics bounds sample for a robot with `n` joints.
fn posture_count(n: usize) -> usize {
    if n <= 2 {
        GRID_POINTS.pow(n as u32)
    } else {
        RANDOM_POSTURES
    }
}

/// Posture `p` of the sampling: a grid point for at most two joints, else a random posture
/// within the joint limits.
fn sampled_posture(robot: &Robot, p: usize, rng: &mut SplitMix64) -> JointVector {
    let n = robot.dof();
    let (q_min, q_max) = (robot.q_min(), robot.q_max());
    let mut q = JointVector::zeros();
    let mut index = p;
    for j in 0..n {
        let f = if n <= 2 {
            let k = index % GRID_POINTS;
            index /= GRID_POINTS;
            k as f64 / (GRID_POINTS - 1) as f64
        } else {
            rng.next_f64()
        };
        q[j] = q_min[j] + f * (q_max[j] - q_min[j]);
    }
    q
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Integrate `q'' = f(q, q', u)` with the torque held over `dt` (fine RK4): the truth.
    fn held_torque_end(
        robot: &Robot,
        q: JointVector,
        dq: JointVector,
        u: &JointVector,
        dt: f64,
    ) -> (JointVector, JointVector) {
        let steps = 200;
        let h = dt / steps as f64;
        let f = |q: &JointVector, dq: &JointVector| robot.forward_dynamics(q, dq, u).unwrap();
        let (mut q, mut dq) = (q, dq);
        for _ in 0..steps {
            let (k1q, k1v) = (dq, f(&q, &dq));
            let (k2q, k2v) = (
                dq + k1v * (h / 2.0),
                f(&(q + k1q * (h / 2.0)), &(dq + k1v * (h / 2.0))),
            );
            let (k3q, k3v) = (
                dq + k2v * (h / 2.0),
                f(&(q + k2q * (h / 2.0)), &(dq + k2v * (h / 2.0))),
            );
            let (k4q, k4v) = (dq + k3v * h, f(&(q + k3q * h), &(dq + k3v * h)));
            q += (k1q + k2q * 2.0 + k3q * 2.0 + k4q) * (h / 6.0);
            dq += (k1v + k2v * 2.0 + k3v * 2.0 + k4v) * (h / 6.0);
        }
        (q, dq)
    }

    #[test]
    fn the_drift_margin_covers_the_held_torque_plant_of_planar2() {
        let robot = Robot::builtin("planar2").unwrap();
        let limits = JointLimits::of(&robot).unwrap();
        let mut rng = SplitMix64::new(8);
        for dt in [0.01, 0.05, 0.1] {
            for _ in 0..300 {
                let draw = |rng: &mut SplitMix64, m: f64| m * (2.0 * rng.next_f64() - 1.0);
                let q = JointVector::from_fn(|j, _| if j < 2 { draw(&mut rng, 3.0) } else { 0.0 });
                let dq = JointVector::from_fn(|j, _| if j < 2 { draw(&mut rng, 1.0) } else { 0.0 });
                let u = JointVector::from_fn(|j, _| {
                    if j < 2 {
                        draw(&mut rng, robot.u_max()[j])
                    } else {
                        0.0
                    }
                });
                let ddq = robot.forward_dynamics(&q, &dq, &u).unwrap();
                let (q_end, dq_end) = held_torque_end(&robot, q, dq, &u, dt);
                for j in 0..2 {
                    let range = limits.ranges[j];
                    // Error of q + S(v) at the end against the constant-acceleration prediction.
                    let (q_pred, v_pred) = (
                        q[j] + dq[j] * dt + 0.5 * ddq[j] * dt * dt,
                        dq[j] + ddq[j] * dt,
                    );
                    let slope = range.dq_max / range.decel + 0.5 * dt;
                    let error = (q_end[j] - q_pred).abs() + slope * (dq_end[j] - v_pred).abs();
                    let margin = range.q_max - limits.drift_safe_range(j, dt).q_max;
                    assert!(
                        error <= margin,
                        "joint {j}, dt {dt}: error {error} > margin {margin}"
                    );
                }
            }
        }
    }
}
