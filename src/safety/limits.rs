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
/// Joint by joint, the position limit is dropped when it contradicts the speed limit or the
/// input bound, and the speed limit when it contradicts the input bound: the returned flag
/// says whether anything was dropped.
pub(super) fn tighten_box_by_joint_limits(
    robot: &Robot,
    q: &JointVector,
    dq: &JointVector,
    dt: f64,
    bounds: &mut InputBox,
) -> bool {
    let (q_min, q_max, dq_max) = (robot.q_min(), robot.q_max(), robot.dq_max());
    let half_dt2 = 0.5 * dt * dt;
    let mut dropped = false;
    let (lo, hi) = (&mut bounds.lo, &mut bounds.hi);
    for j in 0..robot.dof() {
        let speed = ((-dq_max[j] - dq[j]) / dt, (dq_max[j] - dq[j]) / dt);
        let reach = q[j] + dt * dq[j];
        let position = ((q_min[j] - reach) / half_dt2, (q_max[j] - reach) / half_dt2);
        let (l1, h1) = (lo[j].max(speed.0), hi[j].min(speed.1));
        if l1 > h1 {
            dropped = true;
            continue;
        }
        let (l2, h2) = (l1.max(position.0), h1.min(position.1));
        if l2 > h2 {
            dropped = true;
            (lo[j], hi[j]) = (l1, h1);
        } else {
            (lo[j], hi[j]) = (l2, h2);
        }
    }
    dropped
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
