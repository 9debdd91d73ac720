//! The safe stop (status 3 and 4): brake within the input bounds and report the index as at
//! contact.

use crate::robot::{InputKind, JointMatrix, JointVector, Robot};

use super::io::{ControllerOutputs, Status};
use super::limits::{ControlMap, InputBox};
use super::qp::{LinearConstraint, SafeControlQp};
use super::settings::SafetySettings;
use super::validation::JOINT_SPEED_FACTOR;

/// The hard constraints of a step that the brake must keep: the joint-limit and no-approach
/// rows and the input box (tightened by the joint limits for an acceleration robot).
#[derive(Clone, Copy)]
pub(super) struct HardRows<'a> {
    /// Rows `a^T u <= b` that are never relaxed.
    pub rows: &'a [LinearConstraint],
    /// The input box of the step.
    pub bounds: &'a InputBox,
}

/// The outputs of a safe stop with `status`: the braking input (the one closest to braking
/// that keeps `hard`, where given and met) and, since no pair is evaluated, the index of a
/// pair at contact (no NaN reaches an output).
pub(super) fn safe_stop(
    robot: &Robot,
    settings: &SafetySettings,
    q: &JointVector,
    dq: &JointVector,
    qp: &mut SafeControlQp,
    status: Status,
    hard: Option<HardRows>,
) -> ControllerOutputs {
    let u = brake(robot, q, dq, settings.dt, qp, hard);
    let dmin = (0..settings.human_radius.len())
        .map(|j| settings.capsule_dmin(j))
        .fold(0.0, f64::max);
    ControllerOutputs {
        u,
        phi: dmin * dmin * (1.0 + settings.gamma),
        d: 0.0,
        d_dot: 0.0,
        active: true,
        critical_robot: 0,
        critical_human: 0,
        status,
    }
}

/// Safe stop: the input that brings the joints to rest within one sample as far as the input
/// bounds allow; zero where the state is not finite. For a torque robot the bounded torque is
/// the one whose acceleration is closest to the braking one in the inertia metric (a small QP):
/// clamping joint by joint would let the coupling speed up another joint. With `hard` rows the
/// brake is the input closest to that one which keeps them (a plain brake can still close on a
/// human inside dmin, or run a joint past its limit); if none does, the plain brake.
///
/// Finite by construction: the speeds are first clamped to the physical range that input
/// validation accepts (a faster joint is braked as from that speed, with the full input
/// anyway), and any non-finite component left is replaced by zero, within the input box.
fn brake(
    robot: &Robot,
    q: &JointVector,
    dq: &JointVector,
    dt: f64,
    qp: &mut SafeControlQp,
    hard: Option<HardRows>,
) -> JointVector {
    let n = robot.dof();
    let finite = (0..n).all(|j| q[j].is_finite() && dq[j].is_finite());
    if !(finite && dt > 0.0 && dt.is_finite()) {
        return JointVector::zeros();
    }
    let dq_max = robot.dq_max();
    let dq = dq.zip_map(&dq_max, |v, m| {
        let bound = JOINT_SPEED_FACTOR * m;
        v.clamp(-bound, bound)
    });
    let accel = -dq / dt;
    let InputBox { lo, hi } = InputBox::of(robot);
    let clamped = |wanted: JointVector| wanted.zip_zip_map(&lo, &hi, |w, l, h| w.clamp(l, h));
    // The braking input and the metric in which another input is closest to it.
    let (wanted, metric) = match robot.input_kind() {
        InputKind::Acceleration => (accel, JointMatrix::identity()),
        InputKind::Torque => {
            let (Some(map), Ok(m)) = (ControlMap::new(robot, q, &dq), robot.mass_matrix(q)) else {
                return JointVector::zeros();
            };
            (m * (accel - map.b), map.a)
        }
    };
    let kept = hard.and_then(|h| {
        let b = h.bounds;
        qp.solve(&metric, &wanted, h.rows, &b.lo, &b.hi).ok()
    });
    let u = match kept {
        Some(solution) => solution.u,
        // The metric is I for an acceleration robot: the closest input is the clamped one.
        None if robot.input_kind() == InputKind::Acceleration => clamped(wanted),
        None => match qp.solve(&metric, &wanted, &[], &lo, &hi) {
            Ok(solution) => solution.u,
            Err(_) => clamped(wanted),
        },
    };
    // Guard: clamp propagates NaN, and a QP fed extreme numbers could answer one.
    clamped(u.map(|x| if x.is_finite() { x } else { 0.0 }))
}
