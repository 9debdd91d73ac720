//! The safety rows of eq. (9): for every candidate pair that meets the criterion, the set of
//! safe control `phi' = c + a^T u` written as a linear constraint on `u`, with the worst case
//! over the velocity confidence set when velocities are estimated.

use crate::geometry::{CapsuleContact, CapsuleMotion, Vec3, TOLERANCE};
use crate::predict::HumanPredictor;
use crate::robot::JointVector;

use super::control_map::ControlMap;
use super::distance_rate::{motion_rate, velocity_rate_floor, PairRate, SegmentDirection};
use super::human_history::HumanHistory;
use super::index::IndexValue;
use super::pair_search::near_pairs::{NearPairs, PairIndex};
use super::pair_search::scene::{RobotCapsuleState, Scene};
use super::row_set::{NormalGain, RowSet, SafetyRequest, SafetyRow};
use super::settings::{SafetySettings, VelocitySource};
use super::tolerances::{CRITERION_ROUNDING, PREDICTION_ROUNDING, TURN_INFLATION};

/// Step of the central difference over human velocities (m/s); the rate of phi is quadratic in
/// them, so the central difference is exact up to rounding.
const VELOCITY_PROBE: f64 = 1.0;

/// One candidate pair's `phi`, the offset of its rate `phi' = c + a^T u` and `a^T u_ref`
/// computed another way, with a bound on its rounding: enough to decide whether the
/// forward-looking row could be needed before the gain `a` is built.
#[derive(Clone, Copy, Debug)]
struct PairTerms {
    phi: f64,
    rate_offset: f64,
    /// `dphi/dd'` of the pair.
    dphi_ddot: f64,
    /// `a^T u_ref` summed as `kappa n . J_c (A u_ref)` (phi per second).
    input_rate: f64,
    /// `kappa |n| . |J_c| |A| |u_ref|`: at least every partial sum of `a^T u_ref` in either
    /// order of summation (phi per second).
    input_bound: f64,
    uncertainty: Uncertainty,
}

impl PairTerms {
    /// Whether the forward-looking row `phi + h (c + a^T u_ref) + worst case >= 0` could be
    /// met as the rows compute it: `false` only when it is below zero by more than any
    /// difference of rounding between the two orders of `a^T u_ref`.
    fn forward_may_reach_zero(&self, horizon: f64) -> bool {
        let dev = self.uncertainty.next;
        let next = self.phi + horizon * (self.rate_offset + self.input_rate) + dev;
        let scale =
            self.phi.abs() + horizon * (self.rate_offset.abs() + self.input_bound) + dev.abs();
        // A NaN keeps the pair for the exact test.
        next >= -PREDICTION_ROUNDING * scale || next.is_nan() || scale.is_nan()
    }
}

/// What one robot capsule contributes to each of its pairs' rows.
struct RobotMotion {
    /// Endpoint velocities and accelerations at `u = 0`.
    direction: SegmentDirection,
    /// What `u_ref` adds to the endpoint accelerations.
    input: EndpointInput,
}

/// The endpoint accelerations of a robot capsule due to `u_ref` and their bound.
#[derive(Clone, Copy, Debug)]
struct EndpointInput {
    /// `J_a (A u_ref)`, `J_b (A u_ref)` (m/s^2).
    a: Vec3,
    b: Vec3,
    /// `|J_a| |A| |u_ref|`, `|J_b| |A| |u_ref|` (m/s^2).
    bound_a: Vec3,
    bound_b: Vec3,
}

impl EndpointInput {
    /// Of capsule `state` from `A u_ref` and `|A| |u_ref|`.
    fn of(state: &RobotCapsuleState, a_u: &JointVector, abs_a_u: &JointVector) -> Self {
        Self {
            a: state.jac_a * a_u,
            b: state.jac_b * a_u,
            bound_a: state.jac_a.abs() * abs_a_u,
            bound_b: state.jac_b.abs() * abs_a_u,
        }
    }

    /// `kappa n . J_c (A u_ref)` at the robot closest point of `contact`, which is
    /// `a^T u_ref` of the pair's row summed in another order, and its bound
    /// `|kappa| |n| . |J_c| |A| |u_ref|`.
    fn along(&self, contact: &CapsuleContact, kappa: f64) -> (f64, f64) {
        let (w0, w1, n) = (1.0 - contact.s, contact.s, contact.normal);
        let rate = kappa * n.dot(&(self.a * w0 + self.b * w1));
        let bound = kappa.abs() * n.abs().dot(&(self.bound_a * w0 + self.bound_b * w1));
        (rate, bound)
    }
}

/// `J_c b` at the robot closest point of `contact` on capsule `robot` (`J_c` its Jacobian)
/// and the gain `A^T J_c^T n` of `u` on that point's acceleration along the normal.
fn gain_along_normal(
    robot: &RobotCapsuleState,
    contact: &CapsuleContact,
    map: &ControlMap,
) -> (Vec3, JointVector) {
    // u enters through -n . J_c q'' with q'' = A u + b (b is in the offset).
    let (w0, w1, n) = (1.0 - contact.s, contact.s, contact.normal);
    if map.is_identity() {
        // J_c^T n column by column, each entry and sum as the matrix product forms them,
        // without the 3 x 8 J_c or its padding.
        let mut gain = JointVector::zeros();
        for j in 0..map.dof() {
            let column = robot.jac_a.column(j) * w0 + robot.jac_b.column(j) * w1;
            gain[j] = column[0] * n[0] + column[1] * n[1] + column[2] * n[2];
        }
        return (Vec3::zeros(), gain);
    }
    let jac_c = robot.jac_a * w0 + robot.jac_b * w1;
    let gain = map.input_gain(&(jac_c.transpose() * n));
    (jac_c * map.b, gain)
}

/// The part of `phi'` that does not depend on `u`, from the index's partial derivatives
/// `value` and the pair's `d'` and its rate at zero input.
fn free_rate(value: &IndexValue, rate: &PairRate) -> f64 {
    value.dphi_dd * rate.d + value.dphi_ddot * rate.d_dot
}

/// How much the worst case over the velocity confidence set adds to each quantity of a pair.
#[derive(Clone, Copy, Debug, Default)]
struct Uncertainty {
    /// To phi.
    phi: f64,
    /// To the rate `phi'` (phi per second).
    rate: f64,
    /// To the one-step prediction `phi + dt phi'`.
    next: f64,
}

/// What the safety rows of one step are built from.
pub(super) struct RowSources<'a> {
    /// The controller's settings.
    pub settings: &'a SafetySettings,
    /// Robot and human capsules of the step.
    pub scene: &'a Scene,
    /// Pair distances and candidates.
    pub pairs: &'a NearPairs,
    /// The human motion predictor (velocity estimates and their confidence sets).
    pub predictor: &'a HumanPredictor,
    /// Human accelerations between committed samples.
    pub history: &'a HumanHistory,
    /// `q'' = A u + b` at this state.
    pub map: &'a ControlMap,
}

impl RowSources<'_> {
    /// Eq. (9) rows for every candidate pair that meets the criterion, appended to `rows`.
    pub fn push_safety_rows(&self, u_ref: &JointVector, rows: &mut RowSet) {
        let (horizon, criterion) = (self.pairs.look_ahead(), self.settings.criterion);
        // Only pairs of near human capsules whose phi can reach zero this sample can meet the
        // criterion; in pair order (robot-major), as the rows' order matters to the QP.
        let mut input = None;
        for robot in 0..self.scene.robot.len() {
            // Each computed at the first pair that needs it: a capsule whose pairs all fail
            // the pre-test needs only its turning rate.
            let (mut turn, mut motion) = (None, None);
            for &human in self.pairs.near_humans() {
                let pair = PairIndex { robot, human };
                if !self.pairs.may_need_row(pair) {
                    continue;
                }
                let turn = *turn.get_or_insert_with(|| self.axis_turn(robot));
                if !self.may_meet_criterion(pair, turn) {
                    debug_assert!(
                        {
                            let input = self.input_acceleration(u_ref);
                            let motion = self.robot_motion(robot, &input);
                            !self.exact_meets_criterion(pair, &motion, u_ref)
                        },
                        "pair {pair:?} skipped by its velocity floor meets the criterion"
                    );
                    continue;
                }
                let input = input.get_or_insert_with(|| self.input_acceleration(u_ref));
                let motion = motion.get_or_insert_with(|| self.robot_motion(robot, input));
                let terms = self.pair_terms(pair, motion);
                let dev = terms.uncertainty;
                let reactive = criterion.reactive() && terms.phi + dev.phi >= 0.0;
                let forward_may = criterion.forward()
                    && (self.pairs.exhaustive() || terms.forward_may_reach_zero(horizon));
                if !reactive && !forward_may {
                    debug_assert!(
                        !(criterion.forward() && self.exact_next(pair, &terms, u_ref) >= 0.0),
                        "pair {pair:?} skipped whose forward row is needed"
                    );
                    continue;
                }
                self.push_pair_rows(pair, &terms, reactive, u_ref, rows);
            }
        }
    }

    /// The rows of `pair` that meet the criterion (`reactive`: the reactive one does), its
    /// `terms` computed, with the normal gain kept for its no-approach row.
    fn push_pair_rows(
        &self,
        pair: PairIndex,
        terms: &PairTerms,
        reactive: bool,
        u_ref: &JointVector,
        rows: &mut RowSet,
    ) {
        let (horizon, criterion) = (self.pairs.look_ahead(), self.settings.criterion);
        let dev = terms.uncertainty;
        let normal = self.normal_gain(pair);
        let rate_gain = normal.gain * -terms.dphi_ddot;
        rows.keep_pair_gain(normal);
        let contact = self.pairs.contact(pair);
        let closeness = contact.distance / self.pairs.dmin(pair.human);
        let request = |row| SafetyRequest {
            row,
            closeness,
            pair,
        };
        if reactive {
            // phi' = c + a u <= -eta in the worst case
            let rate_offset = terms.rate_offset + dev.rate;
            let phi = terms.phi + dev.phi;
            let row = SafetyRow::Reactive { rate_offset, phi };
            rows.push_safety(rate_gain, request(row));
        }
        let next = terms.phi + horizon * (terms.rate_offset + rate_gain.dot(u_ref));
        if criterion.forward() && next + dev.next >= 0.0 {
            // phi + h (c + a u) <= -eta h in the worst case
            let (phi, rate_offset) = (terms.phi + dev.next, terms.rate_offset);
            let row = SafetyRow::Forward { phi, rate_offset };
            rows.push_safety(rate_gain, request(row));
        }
    }

    /// Whether `pair` could meet the criterion, from its exact phi and `d'` and a floor of the
    /// rate of `d'` (phi' falls as `d''` rises), before [`Self::pair_terms`]: the
    /// accelerations add at least `-accel` (both capsules' bounds); with at most one closest
    /// point sliding the velocities add at least `-(2 v W + ad W^2)` (`v` both capsules'
    /// speed bounds, `W` the sliding axis' turning rate, `ad` the axis distance), with both
    /// sliding [`velocity_rate_floor`] (the pair's own angle). `false` only when
    /// `phi + h phi'` is below zero beyond its rounding (and phi below zero for criterion I);
    /// `true` with a velocity estimate (its worst case is not bounded here) and for the
    /// exhaustive reference.
    fn may_meet_criterion(&self, pair: PairIndex, robot_turn: f64) -> bool {
        if self.settings.velocity_source == VelocitySource::Estimated || self.pairs.exhaustive() {
            return true;
        }
        let criterion = self.settings.criterion;
        let contact = self.pairs.contact(pair);
        let robot = &self.scene.robot[pair.robot].motion;
        let human = &self.scene.human[pair.human];
        // Bit for bit the d' and phi of `pair_terms`.
        let w = human.velocity_at(contact.t) - robot.velocity_at(contact.s);
        let d_dot = contact.normal.dot(&w);
        let dmin = self.pairs.dmin(pair.human);
        let value =
            self.settings
                .index
                .evaluate(contact.distance, d_dot, dmin, self.settings.gamma);
        if criterion.reactive() && (value.phi >= 0.0 || value.phi.is_nan()) {
            return true;
        }
        if !criterion.forward() {
            return false;
        }
        let ad = contact.axis_distance;
        if ad < TOLERANCE || ad.is_nan() {
            return true;
        }
        let (i, j) = (pair.robot, pair.human);
        let closing = self.scene.robot_speed[i] + self.scene.human_speed[j];
        let (s_free, t_free) = (
            contact.s > 0.0 && contact.s < 1.0,
            contact.t > 0.0 && contact.t < 1.0,
        );
        let sliding = |turn: f64| 2.0 * closing * turn + ad * turn * turn;
        let velocities = match (s_free, t_free) {
            (true, true) => -velocity_rate_floor(contact, robot, human, &w),
            (true, false) => sliding(robot_turn),
            (false, true) => sliding(self.pairs.human_turn(j)),
            (false, false) => 0.0,
        };
        let fall = self.scene.robot_accel[i] + self.history.peak_acceleration(j) + velocities;
        let h = self.pairs.look_ahead();
        let (slope, weight) = (value.dphi_dd * d_dot, -value.dphi_ddot * fall);
        let next = value.phi + h * (slope + weight);
        // The exact rate cancels terms of |w|^2 / ad: its rounding is far inside this.
        let cancelled = -value.dphi_ddot * closing * closing / ad;
        let scale = value.phi.abs() + h * (slope.abs() + weight.abs() + cancelled);
        // A NaN (or an infinite floor) keeps the pair for the exact terms.
        let (share, floor) = CRITERION_ROUNDING;
        next >= -(share * scale + floor) || next.is_nan() || scale.is_nan()
    }

    /// Whether the rows of `pair` would meet the criterion (debug checks of the pre-tests).
    fn exact_meets_criterion(
        &self,
        pair: PairIndex,
        motion: &RobotMotion,
        u_ref: &JointVector,
    ) -> bool {
        let criterion = self.settings.criterion;
        let terms = self.pair_terms(pair, motion);
        let reactive = criterion.reactive() && terms.phi + terms.uncertainty.phi >= 0.0;
        reactive || (criterion.forward() && self.exact_next(pair, &terms, u_ref) >= 0.0)
    }

    /// `phi + h (c + a^T u_ref)` plus its worst case as the rows compute it (debug checks).
    fn exact_next(&self, pair: PairIndex, terms: &PairTerms, u_ref: &JointVector) -> f64 {
        let rate_gain = self.normal_gain(pair).gain * -terms.dphi_ddot;
        let horizon = self.pairs.look_ahead();
        let next = terms.phi + horizon * (terms.rate_offset + rate_gain.dot(u_ref));
        next + terms.uncertainty.next
    }

    /// The Jacobian of the closest point of `pair`'s robot capsule and the gain of `u` on the
    /// robot point's acceleration along the normal, `A^T J_c^T n`.
    pub fn normal_gain(&self, pair: PairIndex) -> NormalGain {
        let contact = self.pairs.contact(pair);
        let robot = &self.scene.robot[pair.robot];
        let (input_drift, gain) = gain_along_normal(robot, contact, self.map);
        NormalGain {
            pair,
            input_drift,
            gain,
        }
    }

    /// The joint accelerations `A u_ref` (rad/s^2) that `u_ref` adds, and `|A| |u_ref|`.
    fn input_acceleration(&self, u_ref: &JointVector) -> [JointVector; 2] {
        let map = self.map;
        [
            map.input_acceleration(u_ref),
            map.abs_input_acceleration(&u_ref.abs()),
        ]
    }

    /// What robot capsule `robot` (refined) contributes to every pair of it: the drift of its
    /// endpoints' accelerations (`u = 0`) and their acceleration from `input`
    /// ([`Self::input_acceleration`]) with its bound.
    fn robot_motion(&self, robot: usize, input: &[JointVector; 2]) -> RobotMotion {
        let state = &self.scene.robot[robot];
        let [a_u, abs_a_u] = input;
        RobotMotion {
            direction: SegmentDirection {
                rho_a: state.motion.va,
                rho_b: state.motion.vb,
                alpha_a: self.map.drift_acceleration(&state.bias_a, &state.jac_a),
                alpha_b: self.map.drift_acceleration(&state.bias_b, &state.jac_b),
            },
            input: EndpointInput::of(state, a_u, abs_a_u),
        }
    }

    /// Turning rate `|vb - va| / |b - a|` of robot capsule `robot`'s axis (moved), inflated
    /// against rounding (rad/s; 0 for a point).
    fn axis_turn(&self, robot: usize) -> f64 {
        let motion = &self.scene.robot[robot].motion;
        let length_sq = (motion.b - motion.a).norm_squared();
        if length_sq > TOLERANCE * TOLERANCE {
            ((motion.vb - motion.va).norm_squared() / length_sq).sqrt() * TURN_INFLATION
        } else {
            0.0
        }
    }

    /// `phi` of `pair`, the offset `c` of its rate `phi' = c + a^T u` (eq. 9) and what its
    /// gain makes of `u_ref` (without the gain itself, see [`Self::normal_gain`]).
    fn pair_terms(&self, pair: PairIndex, motion: &RobotMotion) -> PairTerms {
        let contact = self.pairs.contact(pair);
        let robot = &self.scene.robot[pair.robot];
        debug_assert!(robot.refined, "capsule of a row not refined");
        let human = &self.scene.human[pair.human];
        let j = pair.human;
        let dmin = self.pairs.dmin(j);
        let rate = self.motion_rate(contact, robot, &motion.direction, human, j);
        // rate.d is d'.
        let value =
            self.settings
                .index
                .evaluate(contact.distance, rate.d, dmin, self.settings.gamma);
        let rate_offset = free_rate(&value, &rate);
        let (input_rate, input_bound) = motion.input.along(contact, -value.dphi_ddot);
        let uncertainty = if self.settings.velocity_source == VelocitySource::Estimated {
            self.velocity_uncertainty(j, contact, robot, &motion.direction, human, &value)
        } else {
            Uncertainty::default()
        };
        PairTerms {
            phi: value.phi,
            rate_offset,
            dphi_ddot: value.dphi_ddot,
            input_rate,
            input_bound,
            uncertainty,
        }
    }

    /// `d'` and the rate of `d'` at zero input, with the robot capsule's drift accelerations
    /// in `robot_dir` and the human capsule `j` moving as `human`.
    fn motion_rate(
        &self,
        contact: &CapsuleContact,
        robot: &RobotCapsuleState,
        robot_dir: &SegmentDirection,
        human: &CapsuleMotion,
        j: usize,
    ) -> PairRate {
        // Human accelerations: the change of the velocities over the last sample.
        let [alpha_a, alpha_b] = self.history.acceleration(j);
        let human_dir = SegmentDirection {
            rho_a: human.va,
            rho_b: human.vb,
            alpha_a,
            alpha_b,
        };
        motion_rate(contact, &robot.motion, human, robot_dir, &human_dir)
    }

    /// Worst-case increase of phi, of its rate and of the one-step prediction over the
    /// predictor's confidence set of the two endpoint velocities of human capsule `j` (Safe
    /// Exploration): each linear in the velocities, so the worst case is closed form.
    fn velocity_uncertainty(
        &self,
        j: usize,
        contact: &CapsuleContact,
        robot: &RobotCapsuleState,
        robot_dir: &SegmentDirection,
        human: &CapsuleMotion,
        value: &IndexValue,
    ) -> Uncertainty {
        let dphi_ddot = value.dphi_ddot;
        let mut grad_rate = [Vec3::zeros(); 2];
        for (e, g) in grad_rate.iter_mut().enumerate() {
            for k in 0..3 {
                let probe = |h: f64| {
                    let mut moved = *human;
                    if e == 0 {
                        moved.va[k] += h;
                    } else {
                        moved.vb[k] += h;
                    }
                    let rate = self.motion_rate(contact, robot, robot_dir, &moved, j);
                    free_rate(value, &rate)
                };
                g[k] = (probe(VELOCITY_PROBE) - probe(-VELOCITY_PROBE)) / (2.0 * VELOCITY_PROBE);
            }
        }
        let grad_phi = [
            contact.normal * (dphi_ddot * (1.0 - contact.t)),
            contact.normal * (dphi_ddot * contact.t),
        ];
        let eps = 0.5 * self.settings.epsilon;
        let dt = self.pairs.look_ahead();
        let deviation = |g: [Vec3; 2]| -> f64 {
            (0..2)
                .map(|e| {
                    let point = 2 * j + e;
                    let v = self.predictor.velocity(point);
                    self.predictor.worst_case_linear(point, &g[e], eps) - g[e].dot(&v)
                })
                .sum()
        };
        let next = [
            grad_phi[0] + grad_rate[0] * dt,
            grad_phi[1] + grad_rate[1] * dt,
        ];
        Uncertainty {
            phi: deviation(grad_phi),
            rate: deviation(grad_rate),
            next: deviation(next),
        }
    }
}

#[cfg(test)]
#[path = "safety_rows_tests.rs"]
mod tests;
