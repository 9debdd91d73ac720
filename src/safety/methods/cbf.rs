//! The control barrier function method: per measured pair, `h = d - dmin` of relative degree
//! two, kept by the exponential condition `h'' + (a1 + a2) h' + a1 a2 h >= 0` (Nguyen and
//! Sreenath, ACC 2016), in eq. 10's QP with `ssa`'s box, viability rows and brakes.

use crate::robot::JointVector;

use super::super::assemble::{Assembly, Problem};
use super::super::decide::Attempt;
use super::super::qp::{LinearConstraint, SafeControlQp};
use super::pair_motion::PairMotion;
use super::solve::found;
use super::{CbfGains, MethodDecision};

/// The barrier row of a pair: `d''(u) + (a1 + a2) d' + a1 a2 (d - dmin) >= 0` as
/// `gain . u <= d''_free + (a1 + a2) d' + a1 a2 (d - dmin)`.
pub fn barrier_row(motion: &PairMotion, gains: &CbfGains) -> LinearConstraint {
    let h = motion.d - motion.dmin;
    let b = motion.d_ddot_free + (gains.a1 + gains.a2) * motion.d_dot + gains.a1 * gains.a2 * h;
    LinearConstraint::new(motion.gain, b)
}

/// The first-order barrier `psi_1 = h' + a1 h` (m/s), kept non-negative by the condition;
/// the method reports `-psi_1` as `phi`.
pub fn first_order_barrier(motion: &PairMotion, gains: &CbfGains) -> f64 {
    motion.d_dot + gains.a1 * (motion.d - motion.dmin)
}

impl Assembly<'_> {
    /// `cbf`: the input closest to `u_ref` keeping every pair's barrier row and viability;
    /// else the closest pair's row alone (status 2); else the safe stop.
    pub(super) fn cbf(
        &self,
        gains: &CbfGains,
        problem: &mut Problem,
        qp: &mut SafeControlQp,
    ) -> MethodDecision {
        let viability = self.viability(problem);
        for pair in self.sources.measured_pairs() {
            let motion = self.sources.pair_motion(pair);
            let row = barrier_row(&motion, gains);
            // A row that every input in the box keeps changes nothing; one of a capsule the
            // input cannot move (a fixed base) no input could keep, and would only stop the arm.
            if problem.bounds.highest(&row.a) <= row.b || row.a == JointVector::zeros() {
                continue;
            }
            problem.method_rows.propose(motion.d, row);
        }
        problem.method_rows.commit();
        let closest = problem.method_rows.closest_own();
        let margin = self.critical_margin(|m| -first_order_barrier(m, gains));
        let u_ref = self.inputs.u_ref;
        let decision = if let Some(u) = self.closest_keeping(&u_ref, problem, qp) {
            found(u, Attempt::AllRows, false)
        } else if let Some(u) = closest.and_then(|i| {
            problem.method_rows.keep_only_own(viability, i);
            self.closest_keeping(&u_ref, problem, qp)
        }) {
            found(u, Attempt::ClosestPair, true)
        } else {
            self.full_brake(problem, qp)
        };
        MethodDecision { decision, margin }
    }

    /// `margin` of the critical pair's motion, if there is a critical pair.
    pub(super) fn critical_margin(&self, margin: impl Fn(&PairMotion) -> f64) -> Option<f64> {
        let pair = self.sources.pairs.critical()?;
        Some(margin(&self.sources.pair_motion(pair)))
    }
}
