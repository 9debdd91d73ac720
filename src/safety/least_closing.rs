//! The braking input that closes least on the pairs of the no-approach rows: where no input
//! keeps every row, the rows are loosened for a braking reference, and one that merely beats
//! a few fixed candidates can still close on a pair while another input keeps them all but a
//! little. Bisection on a common loosening `t` (m/s) of every no-approach row: the least `t`
//! for which some braking input keeps `a^T u <= b + t` on all of them.

use crate::robot::{InputKind, JointVector, MAX_DOF};

use super::assemble::{Assembly, Problem, ReferenceInputs};
use super::braking::kept_answer;
use super::control_map::InputBox;
use super::qp::{LinearConstraint, SafeControlQp, MAX_QP_ROWS};
use super::row_set::RowKind;

/// Bisection steps on the loosening: its resolution is the starting excess over `2^STEPS`.
const BISECTION_STEPS: usize = 8;
/// Closing speed (m/s) beyond the rows below which the starting brake is kept: a smaller one
/// is not worth the solves (a tenth of the referee's 0.05 m/s).
const WORTH_IMPROVING: f64 = 5e-3;
/// Closing speed (m/s) by which an input that speeds a joint up must close less than the best
/// braking input to be taken instead (a fifth of the referee's 0.05 m/s): braking is what
/// a stop should do unless it closes on a pair where driving a joint would not.
const SPEEDING_UP_WORTH: f64 = 1e-2;

impl Assembly<'_> {
    /// A braking input whose largest no-approach excess is below `excess(start)`, nearest
    /// `start` at the least common loosening that bisection finds; `None` when none is better.
    /// For an acceleration robot within the braking box (no joint sped up); for a torque
    /// robot within the torque box and its joint-limit rows (no box of joint accelerations is
    /// one of torques), so a joint may be driven where that makes the pairs close less.
    pub(super) fn least_closing_brake(
        &self,
        problem: &Problem,
        start: &JointVector,
        qp: &mut SafeControlQp,
        inputs: ReferenceInputs,
    ) -> Option<JointVector> {
        if self.robot.input_kind() == InputKind::Torque {
            let joint_limits = problem.rows.rows_of(RowKind::JointLimit);
            let kept = (&problem.bounds, joint_limits);
            return least_closing_within(problem, start, qp, kept, None, self);
        }
        let braking = self.braking_box(problem);
        let braked = least_closing_within(problem, start, qp, (&braking, &[]), None, self);
        if inputs == ReferenceInputs::ForStop {
            return braked;
        }
        let from = braked.unwrap_or(*start);
        let excess = |u: &JointVector| problem.rows.worst_mean_closing_excess(u);
        // Driving a joint to move one capsule away may not swing another into a human: no
        // row is loosened beyond what the brake `from` closes on it.
        let whole = least_closing_within(
            problem,
            &from,
            qp,
            (&problem.bounds, &[]),
            Some(&from),
            self,
        )
        .filter(|u| excess(u) < excess(&from) - SPEEDING_UP_WORTH);
        whole.or(braked)
    }

    /// Whether `u` speeds some joint of an acceleration robot up over the sample.
    pub(super) fn speeds_a_joint_up(&self, u: &JointVector) -> bool {
        let (dq, dt) = (&self.inputs.dq, self.sources.settings.dt);
        self.robot.input_kind() == InputKind::Acceleration
            && (0..self.robot.dof().min(MAX_DOF)).any(|j| (dq[j] + dt * u[j]).abs() > dq[j].abs())
    }

    /// The box of braking inputs: within the problem's box, and no joint sped up over the
    /// sample (`|dq + dt u| <= |dq|`), where the box allows it.
    fn braking_box(&self, problem: &Problem) -> InputBox {
        let (dq, dt) = (&self.inputs.dq, self.sources.settings.dt);
        let (mut lo, mut hi) = (problem.bounds.lo, problem.bounds.hi);
        for j in 0..self.robot.dof().min(MAX_DOF) {
            let v = dq[j];
            let (b_lo, b_hi) = ((-v.abs() - v) / dt, (v.abs() - v) / dt);
            let (new_lo, new_hi) = (lo[j].max(b_lo), hi[j].min(b_hi));
            if new_lo <= new_hi {
                (lo[j], hi[j]) = (new_lo, new_hi);
            }
        }
        InputBox { lo, hi }
    }
}

/// [`Assembly::least_closing_brake`] within `bounds`, keeping the rows `kept`, and with
/// `no_worse_than` no row loosened beyond that input's excess on it: an input keeping every
/// row where one does, else the least common loosening of the rows beyond their mean credits
/// (each what its pair below `dmin` separates at now, so that the loosening bounds the worst
/// closing over the sample).
/// `None` when `start` already closes by at most [`WORTH_IMPROVING`] beyond the rows (or over
/// the sample) or nothing there closes less.
fn least_closing_within(
    problem: &Problem,
    start: &JointVector,
    qp: &mut SafeControlQp,
    (bounds, kept): (&InputBox, &[LinearConstraint]),
    no_worse_than: Option<&JointVector>,
    assembly: &Assembly<'_>,
) -> Option<JointVector> {
    let (rows, credits) = (
        problem.rows.rows_of(RowKind::NoApproach),
        problem.rows.mean_credits(),
    );
    let excess = |u: &JointVector| problem.rows.worst_mean_closing_excess(u);
    let raw_excess = problem.rows.worst_no_approach_excess(start);
    if rows.is_empty()
        || rows.len() + kept.len() > MAX_QP_ROWS
        || raw_excess.is_nan()
        || raw_excess <= WORTH_IMPROVING
    {
        return None;
    }
    let mut loosened = [LinearConstraint {
        a: JointVector::zeros(),
        b: 0.0,
    }; MAX_QP_ROWS];
    loosened[..kept.len()].copy_from_slice(kept);
    // `t = None`: the rows as they are; `Some(t)`: each beyond its credit by `t` (capped).
    let mut solve = |t: Option<f64>| {
        let rows_now = loosened[kept.len()..]
            .iter_mut()
            .zip(rows.iter().zip(credits));
        for (slot, (row, credit)) in rows_now {
            let b = t.map_or(row.b, |t| {
                let cap = no_worse_than.map_or(t, |u| (row.a.dot(u) - row.b - credit).max(0.0));
                row.b + credit + t.min(cap)
            });
            *slot = LinearConstraint { b, ..*row };
        }
        let rows = &loosened[..kept.len() + rows.len()];
        kept_answer(qp, &assembly.dynamics.map.a, start, rows, bounds)
    };
    if let Some(u) = solve(None) {
        return Some(u);
    }
    let start_excess = excess(start);
    if start_excess <= WORTH_IMPROVING {
        return None;
    }
    least_loosening(|t| solve(Some(t)), start_excess).filter(|u| excess(u) < start_excess)
}

/// The answer of `solve` at the least loosening in `[0, most]` that bisection finds (`0`
/// first); `None` when none answers below `most`.
fn least_loosening(
    mut solve: impl FnMut(f64) -> Option<JointVector>,
    most: f64,
) -> Option<JointVector> {
    let (mut t_lo, mut t_hi) = (0.0, most);
    let mut best = solve(0.0);
    if best.is_none() {
        for _ in 0..BISECTION_STEPS {
            let t = 0.5 * (t_lo + t_hi);
            match solve(t) {
                Some(u) => (best, t_hi) = (Some(u), t),
                None => t_lo = t,
            }
        }
    }
    best
}
