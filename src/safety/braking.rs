//! The brakes: what a step falls back to when no safe control is found (status 3), when its
//! input is invalid (status 4), and what the no-approach rows are loosened to keep. One
//! ordered list, [`SAFE_STOP_BRAKES`]; the first brake that answers is applied.

use crate::robot::{JointMatrix, JointVector, Robot, MAX_DOF};

use super::control_map::{ControlMap, Dynamics, InputBox};
use super::qp::{LinearConstraint, QpProblem, SafeControlQp};
use super::relaxation::answer_keeps;
use super::tolerances::{BRAKE_ROOM, SINGLE_JOINT_TOLERANCE};
use super::validation::JOINT_SPEED_FACTOR;

/// One way to brake, as a safe stop tries them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Brake {
    /// The no-approach rows' braking reference, known to keep every hard row and the box and
    /// to speed no joint up: applied without a solve.
    Reference,
    /// The input closest to full braking (in the inertia metric) that keeps every hard row
    /// and the box: one bounded QP solve.
    HardRows,
    /// The same keeping the joint-limit rows alone (a no-approach row can contradict a joint
    /// that comes back from past its limit); tried only when there are other hard rows.
    JointLimitRows,
    /// The braking acceleration clamped into the single-joint rows' ranges, in closed form:
    /// no iteration, always answers ([`closed_form_brake`]).
    ClosedForm,
}

/// The brakes of a safe stop, in the order they are tried.
pub const SAFE_STOP_BRAKES: [Brake; 4] = [
    Brake::Reference,
    Brake::HardRows,
    Brake::JointLimitRows,
    Brake::ClosedForm,
];

/// The hard constraints of a step that a brake must keep: the hard rows and the input box
/// (tightened by the joint limits for an acceleration robot).
#[derive(Clone, Copy)]
pub(super) struct HardRows<'a> {
    /// Every hard row `a^T u <= b` (never relaxed): joint limits, then no-approach rows.
    pub rows: &'a [LinearConstraint],
    /// The joint-limit rows among them: where the rows contradict each other, these are
    /// kept and the others given up.
    pub joint_limits: &'a [LinearConstraint],
    /// The input box of the step.
    pub bounds: &'a InputBox,
    /// The no-approach rows' braking reference ([`Brake::Reference`]), where known.
    pub reference: Option<JointVector>,
}

/// The joint speeds a brake brakes from: `dq` clamped to the physical range that input
/// validation accepts (a faster joint is braked as from that speed, with the full input
/// anyway); `None` where the state or `dt` is not finite (then the brake is zero).
pub(super) fn brakeable_speeds(
    robot: &Robot,
    q: &JointVector,
    dq: &JointVector,
    dt: f64,
) -> Option<JointVector> {
    let n = robot.dof();
    let finite = (0..n).all(|j| q[j].is_finite() && dq[j].is_finite());
    if !(finite && dt > 0.0 && dt.is_finite()) {
        return None;
    }
    let dq_max = robot.dq_max();
    Some(dq.zip_map(&dq_max, |v, m| {
        let bound = JOINT_SPEED_FACTOR * m;
        v.clamp(-bound, bound)
    }))
}

/// The brake of a state whose inputs were not validated (status 4): within the robot's box,
/// from its own dynamics at the clamped speeds; zero where the state is not finite or the
/// mass matrix is singular.
pub(super) fn unvalidated_brake(
    robot: &Robot,
    q: &JointVector,
    dq: &JointVector,
    dt: f64,
    qp: &mut SafeControlQp,
) -> JointVector {
    let Some(dq) = brakeable_speeds(robot, q, dq, dt) else {
        return JointVector::zeros();
    };
    match Dynamics::at(robot, q, &dq) {
        Some(dynamics) => brake(&dynamics, &dq, dt, qp, None, robot).0,
        None => JointVector::zeros(),
    }
}

/// The QP's answer for `weight`, `u_ref`, `rows` and `bounds`, used only when it keeps every
/// row and the box ([`answer_keeps`]); `None` otherwise.
pub(super) fn kept_answer(
    qp: &mut SafeControlQp,
    weight: &JointMatrix,
    u_ref: &JointVector,
    rows: &[LinearConstraint],
    bounds: &InputBox,
) -> Option<JointVector> {
    let problem = QpProblem {
        weight,
        u_ref,
        rows,
        lo: &bounds.lo,
        hi: &bounds.hi,
    };
    qp.solve_control(&problem)
        .ok()
        .map(|solution| solution.u)
        .filter(|u| answer_keeps(u, rows, bounds))
}

/// Safe stop: the input that brings the joints to rest within one sample as far as the input
/// bounds allow, the first of [`SAFE_STOP_BRAKES`] that answers (and which one). For a torque
/// robot the bounded torque is the one whose acceleration is closest to the braking one in
/// the inertia metric (a small QP): clamping joint by joint would let the coupling speed up
/// another joint. With `hard` rows the brake is the input closest to that one which keeps
/// them (a plain brake can still close on a human inside dmin, or run a joint past its
/// limit). Bounded: at most two QP solves within their step cap, then the closed form. `dq`
/// comes from [`brakeable_speeds`]; `dynamics` are the state's. Finite: a non-finite
/// component left is replaced by zero, within the input box.
pub(super) fn brake(
    dynamics: &Dynamics,
    dq: &JointVector,
    dt: f64,
    qp: &mut SafeControlQp,
    hard: Option<HardRows>,
    robot: &Robot,
) -> (JointVector, Brake) {
    let accel = -dq / dt;
    let robot_box = InputBox::of(robot);
    let bounds = hard.map_or(&robot_box, |h| h.bounds);
    let (map, inertia) = (&dynamics.map, &dynamics.inertia);
    let wanted = inertia * (accel - map.b);
    let rows = hard.map_or(&[][..], |h| h.rows);
    let joint_limits = hard.map_or(&[][..], |h| h.joint_limits);
    let mut solve = |rows: &[LinearConstraint]| kept_answer(qp, &map.a, &wanted, rows, bounds);
    let mut braked = None;
    for brake in SAFE_STOP_BRAKES {
        braked = match brake {
            Brake::Reference => hard.and_then(|h| h.reference),
            Brake::HardRows => solve(rows),
            // An acceleration robot has its joint limits in the box: its rows are all
            // no-approach, and the closed form takes them.
            Brake::JointLimitRows => {
                let fewer = !joint_limits.is_empty() && joint_limits.len() < rows.len();
                fewer.then(|| solve(joint_limits)).flatten()
            }
            Brake::ClosedForm => {
                let last = if joint_limits.is_empty() {
                    rows
                } else {
                    joint_limits
                };
                Some(closed_form_brake(&accel, map, inertia, last, bounds))
            }
        }
        .map(|u| (u, brake));
        if braked.is_some() {
            break;
        }
    }
    let (u, by) = braked.expect("the closed form always answers");
    // Guard: clamp propagates NaN, and a QP fed extreme numbers could answer one.
    let finite = u.map(|x| if x.is_finite() { x } else { 0.0 });
    let clamped = finite.zip_zip_map(&bounds.lo, &bounds.hi, |w, l, h| w.clamp(l, h));
    (clamped, by)
}

/// The input that slows every joint in proportion, `q'' = -lambda dq`, with the largest
/// `lambda` in `[0, 1/dt]` that keeps the box and `rows` (`a^T u <= b`). Every point of the
/// arm then keeps its direction of motion and slows by the same factor (bias accelerations
/// aside), so the robot's closing speed along every pair normal falls at once; a brake
/// clamped joint by joint can turn a sideways motion into an approach. `None` when no
/// `lambda` keeps them, or the mass matrix cannot be computed.
pub(super) fn proportional_brake(
    dynamics: &Dynamics,
    dq: &JointVector,
    dt: f64,
    rows: &[LinearConstraint],
    bounds: &InputBox,
) -> Option<JointVector> {
    let (map, inertia) = (&dynamics.map, &dynamics.inertia);
    // u(lambda) = base + lambda slope, from q'' = A u + b.
    let base = -(inertia * map.b);
    let slope = -(inertia * dq);
    let mut range = LambdaRange {
        lo: 0.0,
        hi: 1.0 / dt,
    };
    for j in 0..map.dof() {
        range.keep(base[j], slope[j], bounds.hi[j]);
        range.keep(-base[j], -slope[j], -bounds.lo[j]);
    }
    for row in rows {
        range.keep(row.a.dot(&base), row.a.dot(&slope), row.b);
    }
    (range.lo <= range.hi).then(|| base + slope * range.hi)
}

/// The braking factors `lambda` of [`proportional_brake`] still allowed.
struct LambdaRange {
    lo: f64,
    hi: f64,
}

impl LambdaRange {
    /// Narrow to the `lambda` with `offset + lambda gain <= bound`.
    fn keep(&mut self, offset: f64, gain: f64, bound: f64) {
        if !bound.is_finite() {
            return;
        }
        // Rounding in the bounds (a joint at rest can get a bound of -1e-19 on the wrong
        // side of zero) must not rule out a brake.
        let room = bound - offset + BRAKE_ROOM * (1.0 + bound.abs());
        if gain.abs() <= SINGLE_JOINT_TOLERANCE * (room.abs() + 1.0) {
            if room < 0.0 {
                self.lo = f64::INFINITY;
            }
        } else if gain > 0.0 {
            self.hi = self.hi.min(room / gain);
        } else {
            self.lo = self.lo.max(room / gain);
        }
    }
}

/// The joint accelerations in `bounds` that minimise `a^T q''` among those that speed no
/// joint up over the sample (`|dq + q'' dt| <= |dq|`, a joint at rest held); where the box
/// leaves no such acceleration (a joint returning from past its limit), the box's nearest.
pub(super) fn braking_corner(
    a: &JointVector,
    dq: &JointVector,
    dt: f64,
    bounds: &InputBox,
) -> JointVector {
    JointVector::from_fn(|j, _| {
        let full = -2.0 * dq[j] / dt;
        let (lo, hi) = (
            full.min(0.0).max(bounds.lo[j]),
            full.max(0.0).min(bounds.hi[j]),
        );
        if lo > hi {
            0.0f64.clamp(bounds.lo[j], bounds.hi[j])
        } else if a[j] > 0.0 {
            lo
        } else {
            hi
        }
    })
}

/// The last resort of the safe stop, in closed form: every hard row that bounds a single
/// joint's acceleration (the joint-limit rows of a torque robot, `A_j u + b_j` within the
/// joint's viable range) narrows that joint's acceleration range; the braking acceleration
/// clamped into those ranges, else (if its input leaves the box) the acceleration of zero
/// input clamped into them, mapped to the input `u = M (q'' - b)`. The first of the two inside
/// the box keeps every joint-limit row exactly; if neither is, the first, clamped into the box
/// by the caller. Rows that couple joints (no-approach rows) are not looked at.
fn closed_form_brake(
    accel: &JointVector,
    map: &ControlMap,
    inertia: &JointMatrix,
    rows: &[LinearConstraint],
    bounds: &InputBox,
) -> JointVector {
    let (lo, hi) = single_joint_acceleration_ranges(map, inertia, rows);
    let within =
        |x: &JointVector| x.zip_zip_map(&lo, &hi, |v, l, h| if l <= h { v.clamp(l, h) } else { v });
    let input = |ddq: JointVector| inertia * (ddq - map.b);
    let in_box =
        |u: &JointVector| (0..MAX_DOF).all(|j| bounds.lo[j] <= u[j] && u[j] <= bounds.hi[j]);
    let braking = input(within(accel));
    if in_box(&braking) {
        return braking;
    }
    let coasting = input(within(&map.b));
    if in_box(&coasting) {
        coasting
    } else {
        braking
    }
}

/// Per joint, the acceleration range `[lo, hi]` (rad/s^2, or the unit of `u` per unit `q''`)
/// that the hard rows bounding only that joint's acceleration allow; infinite where none does.
/// A row `a^T u <= beta` reads `c^T q'' <= beta + c^T b` with `c = M a` (`u = M (q'' - b)`).
fn single_joint_acceleration_ranges(
    map: &ControlMap,
    inertia: &JointMatrix,
    rows: &[LinearConstraint],
) -> (JointVector, JointVector) {
    let mut lo = JointVector::repeat(f64::NEG_INFINITY);
    let mut hi = JointVector::repeat(f64::INFINITY);
    for row in rows {
        let c = inertia * row.a;
        let (j, cj) = c
            .iter()
            .copied()
            .enumerate()
            .fold((0, 0.0_f64), |best, (k, v)| {
                if v.abs() > best.1.abs() {
                    (k, v)
                } else {
                    best
                }
            });
        let single = cj != 0.0
            && c.iter()
                .enumerate()
                .all(|(k, v)| k == j || v.abs() <= SINGLE_JOINT_TOLERANCE * cj.abs());
        if !single {
            continue;
        }
        let limit = (row.b + cj * map.b[j]) / cj;
        if cj > 0.0 {
            hi[j] = hi[j].min(limit);
        } else {
            lo[j] = lo[j].max(limit);
        }
    }
    (lo, hi)
}

#[cfg(test)]
#[path = "braking_tests.rs"]
mod tests;
