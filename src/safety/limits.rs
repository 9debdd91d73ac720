//! Input bounds (Omega) and joint limits (U_Gamma) as constraints on `u`.
//!
//! Joint limits look one sample ahead with `u` held: `dq + dt q''` within the speed limit and
//! `q + dt dq + dt^2/2 q''` within the position limits, where `q'' = A u + b` (the control map).

use crate::robot::{InputKind, JointMatrix, JointVector, Robot};

use super::constraint_rows::RowSet;
use super::qp::LinearConstraint;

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

/// Tighten the box of an acceleration-driven robot by its joint limits.
///
/// The position limits are kept viable: after the sample the joint must still be able to stop
/// before its limit with the full input bound as deceleration. Joint by joint, the speed limit
/// is dropped when it contradicts the input bound; a position limit that cannot be kept within
/// the input bound gets the full input towards the inside (the joint brakes as hard as it can)
/// instead of the input that would drive it on. The returned flag says whether a limit had to
/// give way.
pub(super) fn tighten_box_by_joint_limits(
    robot: &Robot,
    q: &JointVector,
    dq: &JointVector,
    dt: f64,
    bounds: &mut InputBox,
) -> bool {
    let (q_min, q_max, dq_max) = (robot.q_min(), robot.q_max(), robot.dq_max());
    let u_max = robot.u_max();
    let mut dropped = false;
    let (lo, hi) = (&mut bounds.lo, &mut bounds.hi);
    for j in 0..robot.dof() {
        let speed = ((-dq_max[j] - dq[j]) / dt, (dq_max[j] - dq[j]) / dt);
        let position = (
            -braking_upper_bound(-q[j], -dq[j], -q_min[j], dt, u_max[j]),
            braking_upper_bound(q[j], dq[j], q_max[j], dt, u_max[j]),
        );
        let (mut l1, mut h1) = (lo[j].max(speed.0), hi[j].min(speed.1));
        if l1 > h1 {
            dropped = true;
            (l1, h1) = (lo[j], hi[j]);
        }
        let (l2, h2) = (l1.max(position.0), h1.min(position.1));
        (lo[j], hi[j]) = if l2 <= h2 {
            (l2, h2)
        } else if position.0 > h1 {
            dropped = true;
            (h1, h1)
        } else {
            dropped = true;
            (l1, l1)
        };
    }
    dropped
}

/// The largest input (rad/s^2) after which a joint at `q` (rad) moving at `dq` (rad/s) can
/// still stop at or before `q_max` (rad) by decelerating at `decel` (rad/s^2), with the input
/// held for `dt` (s): `q' + max(v', 0)^2 / (2 decel) <= q_max`, `q' = q + dt dq + dt^2/2 u`,
/// `v' = dq + dt u`. Without deceleration (`decel <= 0`) only the one-sample position counts.
fn braking_upper_bound(q: f64, dq: f64, q_max: f64, dt: f64, decel: f64) -> f64 {
    let one_sample = (q_max - q - dt * dq) / (0.5 * dt * dt);
    let at_rest = -dq / dt;
    if one_sample <= at_rest || decel <= 0.0 {
        // The joint must be at rest or turning back after the sample: a linear bound.
        return one_sample;
    }
    // v'^2 / (2 decel) + dt/2 v' + c <= 0 with c = q + dt dq / 2 - q_max <= 0 here.
    let c = q + 0.5 * dt * dq - q_max;
    let speed = decel * (-0.5 * dt + (0.25 * dt * dt - 2.0 * c / decel).sqrt());
    (speed - dq) / dt
}

/// Joint-limit rows of a torque-driven robot, appended to `rows` after its safety rows.
pub(super) fn push_joint_limit_rows(
    robot: &Robot,
    q: &JointVector,
    dq: &JointVector,
    dt: f64,
    map: &ControlMap,
    rows: &mut RowSet,
) {
    let (q_min, q_max, dq_max) = (robot.q_min(), robot.q_max(), robot.dq_max());
    let half_dt2 = 0.5 * dt * dt;
    for j in 0..robot.dof() {
        let a_row: JointVector = map.a.row(j).transpose();
        let b_j = map.b[j];
        // dq + dt (a u + b) <= dq_max  and  >= -dq_max
        rows.push_limit(LinearConstraint {
            a: a_row * dt,
            b: dq_max[j] - dq[j] - dt * b_j,
        });
        rows.push_limit(LinearConstraint {
            a: -a_row * dt,
            b: dq_max[j] + dq[j] + dt * b_j,
        });
        // q + dt dq + dt^2/2 (a u + b) within [q_min, q_max]
        let reach = q[j] + dt * dq[j] + half_dt2 * b_j;
        rows.push_limit(LinearConstraint {
            a: a_row * half_dt2,
            b: q_max[j] - reach,
        });
        rows.push_limit(LinearConstraint {
            a: -a_row * half_dt2,
            b: reach - q_min[j],
        });
    }
}
