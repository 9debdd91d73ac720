//! The safe set algorithm as the paper publishes it: the critical pair's index alone,
//! `phi = D - d^2 - k_d d'` (or the general form), the chosen criterion, the set of safe
//! control `phi' <= -eta` (criterion I) and `phi + dt phi' <= -eta dt` (criterion II), and the
//! QP of eq. 10 over the input box alone. No viability, no-approach or braking rows, no
//! relaxation: where no input in the box keeps the rows, the robot brakes within the box.

use crate::robot::JointVector;

use super::super::assemble::{Assembly, Problem};
use super::super::braking::brake;
use super::super::decide::{Attempt, Decision};
use super::super::index::IndexValue;
use super::super::qp::{LinearConstraint, SafeControlQp};
use super::pair_motion::PairMotion;
use super::solve::found;
use super::MethodDecision;

/// The critical pair's rows: `phi'(u) = dphi/dd d' + dphi/dd' d''(u)`, with
/// `d''(u) = d''_free - gain . u`, written `a . u <= b`. Reactive: `phi' <= -eta` where
/// `phi >= 0`; forward-looking: `phi + dt phi' <= -eta dt` where `u_ref` would give
/// `phi + dt phi' >= 0`. The rows in order (reactive first), at most two.
pub fn paper_rows(
    motion: &PairMotion,
    value: &IndexValue,
    (eta, dt): (f64, f64),
    (reactive, forward): (bool, bool),
    u_ref: &JointVector,
) -> ([Option<LinearConstraint>; 2], f64) {
    // phi' = c + a . u
    let c = value.dphi_dd * motion.d_dot + value.dphi_ddot * motion.d_ddot_free;
    let a = motion.gain * -value.dphi_ddot;
    let reactive_row = (reactive && value.phi >= 0.0).then(|| LinearConstraint::new(a, -eta - c));
    let next = value.phi + dt * (c + a.dot(u_ref));
    let forward_row =
        (forward && next >= 0.0).then(|| LinearConstraint::new(a, -eta - c - value.phi / dt));
    ([reactive_row, forward_row], c)
}

impl Assembly<'_> {
    /// `ssa_paper`: eq. 10 with the critical pair's rows of the criterion and the input box.
    pub(super) fn ssa_paper(
        &self,
        problem: &mut Problem,
        qp: &mut SafeControlQp,
    ) -> MethodDecision {
        self.input_box_only(problem);
        let decision = match self.sources.pairs.critical() {
            None => found(self.inputs.u_ref, Attempt::AllRows, false),
            Some(pair) => {
                let motion = self.sources.pair_motion(pair);
                let settings = self.sources.settings;
                let value =
                    settings
                        .index
                        .evaluate(motion.d, motion.d_dot, motion.dmin, settings.gamma);
                let criterion = (settings.criterion.reactive(), settings.criterion.forward());
                let (rows, _) = paper_rows(
                    &motion,
                    &value,
                    (settings.eta, settings.dt),
                    criterion,
                    &self.inputs.u_ref,
                );
                for row in rows.into_iter().flatten() {
                    problem.method_rows.propose(motion.d, row);
                }
                problem.method_rows.commit();
                self.closest_keeping(&self.inputs.u_ref, problem, qp)
                    .map_or_else(
                        || self.box_brake(problem, qp),
                        |u| found(u, Attempt::AllRows, false),
                    )
            }
        };
        MethodDecision {
            decision,
            margin: None,
        }
    }

    /// The brake within the input box alone (the paper has no other fallback).
    fn box_brake(&self, _problem: &Problem, qp: &mut SafeControlQp) -> Decision {
        let (dq, dt) = (&self.inputs.dq, self.sources.settings.dt);
        let (u, by) = brake(self.dynamics, dq, dt, qp, None, self.robot);
        Decision {
            u,
            attempt: Attempt::SafeStop,
            relaxed: false,
            brake: Some(by),
        }
    }
}
