//! The safe stop (status 3 and 4): brake within the input bounds and report the index as at
//! contact.

use crate::robot::{InputKind, JointVector, Robot};

use super::io::{ControllerOutputs, Status};
use super::limits::{ControlMap, InputBox};
use super::qp::SafeControlQp;
use super::settings::SafetySettings;
use super::validation::JOINT_SPEED_FACTOR;

/// The outputs of a safe stop with `status`: the braking input and, since no pair is
/// evaluated, the index of a pair at contact (no NaN reaches an output).
pub(super) fn safe_stop(
    robot: &Robot,
    settings: &SafetySettings,
    q: &JointVector,
    dq: &JointVector,
    qp: &mut SafeControlQp,
    status: Status,
) -> ControllerOutputs {
    let u = brake(robot, q, dq, settings.dt, qp);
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
/// clamping joint by joint would let the coupling speed up another joint.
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
    let u = match robot.input_kind() {
        InputKind::Acceleration => clamped(accel),
        InputKind::Torque => {
            let (Some(map), Ok(m)) = (ControlMap::new(robot, q, &dq), robot.mass_matrix(q)) else {
                return JointVector::zeros();
            };
            let wanted = m * (accel - map.b);
            match qp.solve(&map.a, &wanted, &[], &lo, &hi) {
                Ok(solution) => solution.u,
                Err(_) => clamped(wanted),
            }
        }
    };
    // Guard: clamp propagates NaN, and a QP fed extreme numbers could answer one.
    clamped(u.map(|x| if x.is_finite() { x } else { 0.0 }))
}
