//! The potential field of Khatib (IJRR 1986): `u_ref` plus, for every measured pair closer
//! than `d0`, a repulsive acceleration of the robot's closest point away from the human,
//! `k_rep (1/d - 1/d0) / d^2`, taken to the joints by the Jacobian's transpose (and the mass
//! matrix for torque input), clipped to the input box (tightened by the joint limits for
//! acceleration input). No QP and no stop.

use crate::robot::JointVector;

use super::super::assemble::{Assembly, Problem};
use super::super::decide::Attempt;
use super::pair_motion::PairMotion;
use super::solve::found;
use super::{MethodDecision, PotentialField};

/// Below this distance (m) the field is evaluated as at it: `1/d^2` has no bound at contact.
pub const FIELD_FLOOR: f64 = 1.0e-3;

/// The repulsive magnitude `k_rep (1/d - 1/d0) / d^2` (m/s^2) at distance `d`, 0 from `d0`.
pub fn repulsion(field: &PotentialField, d: f64) -> f64 {
    if d >= field.d0 {
        return 0.0;
    }
    let d = d.max(FIELD_FLOOR);
    field.k_rep * (1.0 / d - 1.0 / field.d0) / (d * d)
}

/// The joint accelerations (rad/s^2) of the repulsion of one pair: `-J_c^T n` times it.
pub fn repulsive_acceleration(field: &PotentialField, motion: &PairMotion) -> JointVector {
    motion.speed_gain * -repulsion(field, motion.d)
}

impl Assembly<'_> {
    /// `pfm`: `u_ref` plus every near pair's repulsion, clipped to the box.
    pub(super) fn pfm(&self, field: &PotentialField, problem: &mut Problem) -> MethodDecision {
        self.input_box(problem, true);
        let mut accel = JointVector::zeros();
        for pair in self.sources.measured_pairs() {
            let motion = self.sources.pair_motion(pair);
            accel += repulsive_acceleration(field, &motion);
        }
        // u = inertia (q'' - b) maps an acceleration to the input; b is already in u_ref.
        let push = self.dynamics.inertia * accel;
        let (lo, hi) = (&problem.bounds.lo, &problem.bounds.hi);
        let u = (self.inputs.u_ref + push).zip_zip_map(lo, hi, |x, l, h| x.clamp(l, h));
        let u = u.map(|x| if x.is_finite() { x } else { 0.0 });
        let margin = self.critical_margin(|m| field.d0 - m.d);
        MethodDecision {
            decision: found(u, Attempt::AllRows, false),
            margin,
        }
    }
}
