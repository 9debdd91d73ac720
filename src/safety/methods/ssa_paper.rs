//! The safe set algorithm as the paper publishes it: the critical pair's index alone,
//! `phi = D - d^2 - k_d d'` (or the general form), the chosen criterion with its set of
//! safe control (I: `phi' <= -eta` while `phi >= 0`; II: `phi(t + dt) < 0`, the case
//! studies' `U_S`), and the QP of eq. 10 over the input box alone; where that is empty,
//! `eta` shrunk, as the paper says. No viability, no-approach or braking rows: where no
//! input in the box keeps the rows, the robot brakes within the box.

use crate::robot::JointVector;

use super::super::assemble::{Assembly, Problem};
use super::super::braking::brake;
use super::super::control_map::InputBox;
use super::super::decide::{Attempt, Decision};
use super::super::index::IndexValue;
use super::super::qp::{LinearConstraint, SafeControlQp};
use super::pair_motion::PairMotion;
use super::solve::found;
use super::MethodDecision;

/// The critical pair's rows, `a . u <= b`, with `phi'(u) = dphi/dd d' + dphi/dd' d''(u)` and
/// `d''(u) = d''_free - gain . u`: criterion I's set of safe control (eq. 9),
/// `phi' <= -eta`, while `phi >= 0` (or always, with `always_reactive`); criterion II's,
/// `phi(t + dt) = phi + dt phi' <= -eta dt`, when `u_ref` would give `phi(t + dt) >= 0`.
/// Reactive first; `None` where the criterion does not ask for the row.
pub fn paper_rows(
    motion: &PairMotion,
    value: &IndexValue,
    (eta, dt): (f64, f64),
    (reactive, forward): (bool, bool),
    u_ref: &JointVector,
) -> [Option<LinearConstraint>; 2] {
    let (c, a) = index_rate(motion, value);
    let reactive_row = (reactive && value.phi >= 0.0).then(|| LinearConstraint::new(a, -eta - c));
    let next = value.phi + dt * (c + a.dot(u_ref));
    let forward_row =
        (forward && next >= 0.0).then(|| LinearConstraint::new(a, -eta - c - value.phi / dt));
    [reactive_row, forward_row]
}

/// `phi' = c + a . u` of the pair: `(c, a)`.
fn index_rate(motion: &PairMotion, value: &IndexValue) -> (f64, JointVector) {
    let c = value.dphi_dd * motion.d_dot + value.dphi_ddot * motion.d_ddot_free;
    (c, motion.gain * -value.dphi_ddot)
}

/// Share of a row's least value over the box (plus one) that a relaxed row keeps above it, so
/// that the QP's feasibility tolerance finds an input.
const REACHABLE_ROOM: f64 = 1.0e-9;

impl Assembly<'_> {
    /// `ssa_paper`: eq. 10 with the critical pair's rows and the input box; where no input
    /// in the box keeps them, `eta` shrunk as the paper says: halved (up to `eta_relaxations`
    /// times), then to the least level some input in the box meets (status 2); then the brake
    /// within the box (status 3).
    pub(super) fn ssa_paper(
        &self,
        problem: &mut Problem,
        qp: &mut SafeControlQp,
    ) -> MethodDecision {
        let u_ref = self.inputs.u_ref;
        let Some(pair) = self.sources.pairs.critical() else {
            self.input_box_only(problem);
            return MethodDecision {
                decision: found(u_ref, Attempt::AllRows, false),
                margin: None,
            };
        };
        let motion = self.sources.pair_motion(pair);
        let settings = self.sources.settings;
        let value = settings
            .index
            .evaluate(motion.d, motion.d_dot, motion.dmin, settings.gamma);
        let criterion = (settings.criterion.reactive(), settings.criterion.forward());
        let decision = self.paper_ladder(&motion, &value, criterion, problem, qp);
        MethodDecision {
            decision,
            margin: None,
        }
    }

    /// The rows at `eta`, halved up to `eta_relaxations` times where no input in the box keeps
    /// them, then at the least level the box admits, then the brake within the box.
    fn paper_ladder(
        &self,
        motion: &PairMotion,
        value: &IndexValue,
        criterion: (bool, bool),
        problem: &mut Problem,
        qp: &mut SafeControlQp,
    ) -> Decision {
        let (u_ref, settings) = (self.inputs.u_ref, self.sources.settings);
        let mut solve = |rows: &[Option<LinearConstraint>]| {
            self.input_box_only(problem);
            for row in rows.iter().flatten() {
                problem.method_rows.propose(motion.d, *row);
            }
            problem.method_rows.commit();
            self.closest_keeping(&u_ref, problem, qp)
        };
        let mut eta = settings.eta;
        for relaxation in 0..=settings.eta_relaxations {
            let rows = paper_rows(motion, value, (eta, settings.dt), criterion, &u_ref);
            if rows.iter().all(Option::is_none) {
                return found(u_ref, Attempt::AllRows, false);
            }
            if let Some(u) = solve(&rows) {
                return found(u, Attempt::AllRows, relaxation > 0);
            }
            if relaxation < settings.eta_relaxations {
                eta *= 0.5;
            }
        }
        // Still empty: eta shrunk on, below zero, to the least value the box admits for each
        // row (the strictest level some input meets; the rows' inputs are then the box's
        // corner that lowers phi most).
        let rows = paper_rows(motion, value, (eta, settings.dt), criterion, &u_ref);
        let bounds = InputBox::of(self.robot);
        let reachable = rows.map(|row| {
            row.map(|r| {
                let least = bounds.lowest(&r.a);
                let room = REACHABLE_ROOM * (1.0 + least.abs());
                LinearConstraint::new(r.a, r.b.max(least + room))
            })
        });
        match solve(&reachable) {
            Some(u) => found(u, Attempt::ClosestPair, true),
            None => self.box_brake(qp),
        }
    }

    /// The brake within the input box alone (the paper has no other fallback).
    fn box_brake(&self, qp: &mut SafeControlQp) -> Decision {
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
