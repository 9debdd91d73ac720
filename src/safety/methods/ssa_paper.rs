//! The safe set algorithm as the paper publishes it and as its authors' code computes it: the
//! critical pair's index alone, `phi = D - d^2 - k_d d'` (or the general form), the chosen
//! criterion with its set of safe control (II: `phi(t + dt) < 0`, the case studies' `U_S`;
//! I: `phi' <= -eta` while `phi >= 0`), and the step of eq. 10 as the authors' code takes it:
//! `u_ref` projected on each row it breaks in turn, in the metric `Q = M(q)^-1` (the code's
//! `U + M a' (a M a')^-1 change`; `Q = I` for acceleration input), then clipped to the input
//! box. No viability, no-approach or braking rows, no stop: where the box cuts a projection
//! back, the row is given up (status 2).

use crate::robot::{JointMatrix, JointVector};

use super::super::assemble::{Assembly, Problem};
use super::super::decide::Attempt;
use super::super::index::IndexValue;
use super::super::qp::LinearConstraint;
use super::super::relaxation::answer_keeps;
use super::pair_motion::PairMotion;
use super::solve::found;
use super::MethodDecision;

/// The critical pair's rows, `a . u <= b`, with `phi'(u) = dphi/dd d' + dphi/dd' d''(u)` and
/// `d''(u) = d''_free - gain . u`, in the order the authors' code applies them: criterion II's
/// `phi(t + dt) = phi + dt phi' <= -eta dt` when `u_ref` would give `phi(t + dt) >= 0`, then
/// criterion I's set of safe control (eq. 9), `phi' <= -eta`, while `phi >= 0`. `None` where
/// the criterion does not ask for the row.
pub fn paper_rows(
    motion: &PairMotion,
    value: &IndexValue,
    (eta, dt): (f64, f64),
    (reactive, forward): (bool, bool),
    u_ref: &JointVector,
) -> [Option<LinearConstraint>; 2] {
    // phi' = c + a . u
    let c = value.dphi_dd * motion.d_dot + value.dphi_ddot * motion.d_ddot_free;
    let a = motion.gain * -value.dphi_ddot;
    let next = value.phi + dt * (c + a.dot(u_ref));
    let forward_row =
        (forward && next >= 0.0).then(|| LinearConstraint::new(a, -eta - c - value.phi / dt));
    let reactive_row = (reactive && value.phi >= 0.0).then(|| LinearConstraint::new(a, -eta - c));
    [forward_row, reactive_row]
}

/// The authors' step: from `u_ref`, each row that the current `u` breaks projected on in the
/// metric whose inverse is `metric` (`u += metric a (b - a . u) / (a . metric a)`), in order;
/// then every entry clipped to `[lo, hi]` (a non-finite one becomes 0 first).
pub fn project_then_clip(
    u_ref: &JointVector,
    rows: &[LinearConstraint],
    metric: &JointMatrix,
    (lo, hi): (&JointVector, &JointVector),
) -> JointVector {
    let mut u = *u_ref;
    for row in rows {
        let excess = row.a.dot(&u) - row.b;
        let toward = metric * row.a;
        let weight = row.a.dot(&toward);
        // A row without a gain on u (weight 0) cannot be met by any input: left as it is.
        if excess > 0.0 && weight > 0.0 {
            u -= toward * (excess / weight);
        }
    }
    let finite = u.map(|x| if x.is_finite() { x } else { 0.0 });
    finite.zip_zip_map(lo, hi, |x, lo, hi| x.clamp(lo, hi))
}

impl Assembly<'_> {
    /// `ssa_paper`: the authors' step on the critical pair's rows, within the input box.
    pub(super) fn ssa_paper(&self, problem: &mut Problem) -> MethodDecision {
        self.input_box(problem, false);
        let u_ref = self.inputs.u_ref;
        let rows = match self.sources.pairs.critical() {
            None => [None, None],
            Some(pair) => {
                let motion = self.sources.pair_motion(pair);
                let settings = self.sources.settings;
                let value =
                    settings
                        .index
                        .evaluate(motion.d, motion.d_dot, motion.dmin, settings.gamma);
                let criterion = (settings.criterion.reactive(), settings.criterion.forward());
                paper_rows(
                    &motion,
                    &value,
                    (settings.eta, settings.dt),
                    criterion,
                    &u_ref,
                )
            }
        };
        let mut asked = [LinearConstraint::new(JointVector::zeros(), 0.0); 2];
        let mut count = 0;
        for row in rows.into_iter().flatten() {
            asked[count] = row;
            count += 1;
        }
        let asked = &asked[..count];
        let bounds = &problem.bounds;
        let u = project_then_clip(
            &u_ref,
            asked,
            &self.dynamics.inertia,
            (&bounds.lo, &bounds.hi),
        );
        let kept = answer_keeps(&u, asked, bounds);
        MethodDecision {
            decision: found(u, Attempt::AllRows, !kept),
            margin: None,
        }
    }
}
