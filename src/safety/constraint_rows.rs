//! The safety rows of eq. (9): for every candidate pair that meets the criterion, the set of
//! safe control `phi' = c + a^T u` written as a linear constraint on `u`, with the worst case
//! over the velocity confidence set when velocities are estimated.

use crate::geometry::{CapsuleContact, CapsuleMotion, Vec3, TOLERANCE};
use crate::predict::HumanPredictor;
use crate::robot::JointVector;

use super::distance_rate::{
    distance_dot, motion_rate, velocity_rate_floor, PairRate, SegmentDirection,
};
use super::human_history::HumanHistory;
use super::index::IndexValue;
use super::io::ControllerOutputs;
use super::limits::{ControlMap, InputBox};
use super::near_pairs::{NearPairs, PairIndex};
use super::qp::LinearConstraint;
use super::scene::{RobotCapsuleState, Scene};
use super::settings::{SafetySettings, VelocitySource};

/// Step of the central difference over human velocities (m/s); the rate of phi is quadratic in
/// them, so the central difference is exact up to rounding.
const VELOCITY_PROBE: f64 = 1.0;

/// How far below the robot contribution to the distance rate of the braking input a
/// no-approach row is put (m/s): the braking input, often a corner of the box, then lies
/// inside every row, and the QP has an interior. Far below the referee's 0.05 m/s.
pub(super) const NO_APPROACH_SLACK: f64 = 1e-6;

/// Share of the best deceleration along a pair normal this sample that the no-approach rows
/// above `d_min` count on for the samples to come (the configuration, and so that best,
/// changes as the arm brakes).
const BRAKING_SHARE: f64 = 0.5;

/// Closing speed (m/s) the robot may have along a pair normal at `gap` (m) over `d_min` and
/// still stop closing before `d_min`, braking at `decel` (m/s^2) from the next sample on
/// (samples of `dt`, s) while the human approaches along the normal at `human` (m/s, >= 0):
/// the largest `v` with `v^2 + 2 human v <= 2 decel (gap - dt (v + human))`, the robot's
/// braking distance plus what the human covers meanwhile. Zero at `gap = 0` or no deceleration.
pub(super) fn braking_allowance(gap: f64, decel: f64, human: f64, dt: f64) -> f64 {
    let (decel, human) = (decel.max(0.0), human.max(0.0));
    let reach = (gap - dt * human).max(0.0);
    let half_b = human + decel * dt;
    ((half_b * half_b + 2.0 * decel * reach).sqrt() - half_b).max(0.0)
}

/// The robot's own separating speed along a pair normal after one sample, `r(u) = r0 + g . u`
/// (m/s), the human held still and the closest point fixed on its link; the current one; the
/// human's approach speed along the normal (m/s, >= 0).
struct NormalRate {
    r0: f64,
    g: JointVector,
    now: f64,
    human_approach: f64,
}

/// The largest `g . u` over the box (at a vertex).
fn highest_in_box(g: &JointVector, bounds: &InputBox) -> f64 {
    (0..g.len())
        .map(|j| (g[j] * bounds.lo[j]).max(g[j] * bounds.hi[j]))
        .sum()
}

/// What a safety row asks of `phi' = c + a^T u`, its right-hand side set per relaxation level.
#[derive(Clone, Copy, Debug)]
pub(super) enum SafetyRow {
    /// Criterion I: `phi' <= -margin`; `rate_offset` is `c` (worst case).
    Reactive {
        /// `c` of the worst case (phi per second).
        rate_offset: f64,
        /// `phi` of the worst case (>= 0: the row exists because the pair is unsafe).
        phi: f64,
    },
    /// Criterion II: `phi + h phi' <= target` over the look-ahead `h`; `phi` and `rate_offset` as in the worst case.
    Forward {
        /// phi plus the worst-case increase of the one-step prediction.
        phi: f64,
        /// `c` (phi per second).
        rate_offset: f64,
    },
}

/// A safety row's request and how close its pair is.
#[derive(Clone, Copy, Debug)]
pub(super) struct SafetyRequest {
    /// What the row asks.
    pub row: SafetyRow,
    /// Distance of the row's pair over its `d_min` (the measure of the critical pair).
    pub closeness: f64,
    /// The row's pair.
    pub pair: PairIndex,
}

/// The QP's constraint rows: safety rows first, each with its request, then the fixed
/// joint-limit rows. One type owns both so that a row and its request move together.
pub(super) struct RowSet {
    rows: Vec<LinearConstraint>,
    /// One per safety row, in the order of the first `requests.len()` rows.
    requests: Vec<SafetyRequest>,
    /// Most safety rows held; beyond, a closer pair's row displaces the farthest one.
    safety_capacity: usize,
    /// Most rows in all (the QP's capacity).
    capacity: usize,
    /// The normal gains the safety rows of this step built, for the no-approach rows (up to
    /// `safety_capacity` of them; beyond, those rows build their own).
    pair_gains: Vec<NormalGain>,
    /// Human capsules per robot capsule: pair `(i, j)` is entry `i * n_human + j` below.
    n_human: usize,
    /// Per pair, how many safety rows it has now (the no-approach rows ask this of every
    /// measured pair: one lookup instead of a search of the requests).
    pair_rows: Vec<u8>,
    /// Per pair, its entry in `pair_gains` (`NO_GAIN`: none).
    gain_slot: Vec<u32>,
}

/// `RowSet::gain_slot` of a pair without a kept gain.
const NO_GAIN: u32 = u32::MAX;

impl RowSet {
    /// An empty set that holds up to `safety_rows` safety rows and `limit_rows` fixed rows
    /// without allocating, for the pairs of `n_robot` x `n_human` capsules.
    pub fn with_capacity(
        safety_rows: usize,
        limit_rows: usize,
        (n_robot, n_human): (usize, usize),
    ) -> Self {
        Self {
            rows: Vec::with_capacity(safety_rows + limit_rows),
            requests: Vec::with_capacity(safety_rows),
            safety_capacity: safety_rows,
            capacity: safety_rows + limit_rows,
            pair_gains: Vec::with_capacity(safety_rows),
            n_human,
            pair_rows: vec![0; n_robot * n_human],
            gain_slot: vec![NO_GAIN; n_robot * n_human],
        }
    }

    /// Remove every row and every kept gain.
    pub fn clear(&mut self) {
        for r in 0..self.requests.len() {
            let k = self.pair_entry(self.requests[r].pair);
            self.pair_rows[k] = 0;
        }
        for g in 0..self.pair_gains.len() {
            let k = self.pair_entry(self.pair_gains[g].pair);
            self.gain_slot[k] = NO_GAIN;
        }
        self.rows.clear();
        self.requests.clear();
        self.pair_gains.clear();
    }

    /// The entry of `pair` in the per-pair tables.
    fn pair_entry(&self, pair: PairIndex) -> usize {
        pair.robot * self.n_human + pair.human
    }

    /// Count `request`'s pair as having one more (`true`) or one fewer safety row.
    fn count_row(&mut self, request: &SafetyRequest, added: bool) {
        let k = self.pair_entry(request.pair);
        if added {
            self.pair_rows[k] += 1;
        } else {
            self.pair_rows[k] -= 1;
        }
    }

    /// Keep a pair's normal gain for its no-approach row, while there is room.
    fn keep_pair_gain(&mut self, gain: NormalGain) {
        if self.pair_gains.len() < self.pair_gains.capacity() {
            let k = self.pair_entry(gain.pair);
            if self.gain_slot[k] == NO_GAIN {
                self.gain_slot[k] = self.pair_gains.len() as u32;
            }
            self.pair_gains.push(gain);
        }
    }

    /// The normal gain kept for `pair` this step, if any.
    fn pair_gain(&self, pair: PairIndex) -> Option<&NormalGain> {
        let slot = self.gain_slot[self.pair_entry(pair)];
        (slot != NO_GAIN).then(|| &self.pair_gains[slot as usize])
    }

    /// Append a safety row with gradient `a`; its right-hand side is set per relaxation level.
    pub fn push_safety(&mut self, a: JointVector, request: SafetyRequest) {
        debug_assert_eq!(
            self.rows.len(),
            self.requests.len(),
            "safety rows come first"
        );
        let row = LinearConstraint { a, b: 0.0 };
        if self.requests.len() < self.safety_capacity {
            self.rows.push(row);
            self.count_row(&request, true);
            self.requests.push(request);
            return;
        }
        // Full: the farthest pair's row gives way to a closer one (the order does not matter
        // to the QP; the critical pair, the closest, always stays).
        let farthest = (0..self.requests.len()).max_by(|&x, &y| {
            self.requests[x]
                .closeness
                .total_cmp(&self.requests[y].closeness)
        });
        if let Some(r) = farthest.filter(|&r| self.requests[r].closeness > request.closeness) {
            self.rows[r] = row;
            let displaced = self.requests[r];
            self.count_row(&displaced, false);
            self.count_row(&request, true);
            self.requests[r] = request;
        }
    }

    /// Append a fixed row (a joint limit or a no-approach row), after every safety row. When
    /// the set is full (the QP's capacity, e.g. many humans near) the farthest pair's safety
    /// row gives way to it; with no safety row left it is not added. Never beyond the
    /// capacity: no allocation, and the QP always holds the rows.
    pub fn push_limit(&mut self, row: LinearConstraint) {
        if self.rows.len() >= self.capacity && !self.drop_farthest_safety_row() {
            return;
        }
        self.rows.push(row);
    }

    /// Removes the safety row of the farthest pair; `false` when there is none.
    fn drop_farthest_safety_row(&mut self) -> bool {
        let farthest = (0..self.requests.len()).max_by(|&x, &y| {
            self.requests[x]
                .closeness
                .total_cmp(&self.requests[y].closeness)
        });
        let Some(r) = farthest else {
            return false;
        };
        // The order of the safety rows does not matter: move the last one into its place.
        let last = self.requests.len() - 1;
        self.rows.swap(r, last);
        self.requests.swap(r, last);
        self.rows.remove(last);
        if let Some(dropped) = self.requests.pop() {
            self.count_row(&dropped, false);
        }
        true
    }

    /// How many safety rows there are.
    pub fn safety_count(&self) -> usize {
        self.requests.len()
    }

    /// Every row, safety rows first.
    pub fn rows(&self) -> &[LinearConstraint] {
        &self.rows
    }

    /// The fixed rows after the safety rows.
    pub fn limit_rows(&self) -> &[LinearConstraint] {
        &self.rows[self.requests.len()..]
    }

    /// The largest excess `a^T u - b` of `u` over the fixed rows from the `from`-th on
    /// (negative: `u` keeps them all with that much to spare; `-inf` when there are none).
    pub fn worst_limit_excess(&self, from: usize, u: &JointVector) -> f64 {
        self.worst_limit_row(from, u)
            .map_or(f64::NEG_INFINITY, |r| r.a.dot(u) - r.b)
    }

    /// The fixed row (from the `from`-th on) that `u` exceeds most.
    pub fn worst_limit_row(&self, from: usize, u: &JointVector) -> Option<&LinearConstraint> {
        let rows = self.limit_rows();
        rows[from.min(rows.len())..]
            .iter()
            .max_by(|x, y| (x.a.dot(u) - x.b).total_cmp(&(y.a.dot(u) - y.b)))
    }

    /// Loosen the fixed rows from the `from`-th on just so far that `u` keeps each of them
    /// with `slack` to spare.
    pub fn loosen_limit_rows_for(&mut self, from: usize, u: &JointVector, slack: f64) {
        let start = self.requests.len() + from;
        for row in self.rows.iter_mut().skip(start) {
            row.b = row.b.max(row.a.dot(u)) + slack;
        }
    }

    /// Whether some safety row belongs to `pair`.
    pub fn has_safety_row(&self, pair: PairIndex) -> bool {
        let counted = self.pair_rows[self.pair_entry(pair)] > 0;
        debug_assert_eq!(counted, self.requests.iter().any(|r| r.pair == pair));
        counted
    }

    /// Whether some safety row belongs to a pair of robot capsule `robot`.
    fn has_safety_row_of(&self, robot: usize) -> bool {
        self.requests.iter().any(|r| r.pair.robot == robot)
    }

    /// Safety row `r`.
    pub fn safety_row(&self, r: usize) -> &LinearConstraint {
        &self.rows[r]
    }

    /// What safety row `r` asks.
    pub fn request(&self, r: usize) -> &SafetyRequest {
        &self.requests[r]
    }

    /// Set the right-hand side of safety row `r`.
    pub fn set_safety_bound(&mut self, r: usize, b: f64) {
        self.rows[r].b = b;
    }

    /// The smallest `closeness` among the safety rows.
    pub fn closest_closeness(&self) -> f64 {
        self.requests
            .iter()
            .map(|r| r.closeness)
            .fold(f64::INFINITY, f64::min)
    }

    /// Keep only the safety rows of the closest pair (moved to the front, in order, the fixed
    /// rows after them).
    pub fn keep_closest_pair_rows(&mut self) {
        let closest = self.closest_closeness();
        let n_safety = self.requests.len();
        let mut kept = 0;
        for r in 0..n_safety {
            if self.requests[r].closeness <= closest {
                self.rows.swap(kept, r);
                self.requests.swap(kept, r);
                kept += 1;
            }
        }
        self.rows.drain(kept..n_safety);
        for r in kept..n_safety {
            let dropped = self.requests[r];
            self.count_row(&dropped, false);
        }
        self.requests.truncate(kept);
    }
}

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

/// Relative rounding allowed between two summation orders of the forward prediction; each
/// is within a few dozen ulps (1e-14) of the exact value, far inside this.
const PREDICTION_ROUNDING: f64 = 1e-12;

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

/// What the control map's drift adds to a pair's robot closest point (`J_c b`) and
/// `A^T J_c^T n`, shared by its safety and no-approach rows.
#[derive(Clone, Copy, Debug)]
pub(super) struct NormalGain {
    pair: PairIndex,
    /// `J_c b` (m/s^2; zero, unused, for acceleration input).
    input_drift: Vec3,
    gain: JointVector,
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
    /// Eq. (9) rows for every pair within the band of the critical pair that meets the
    /// criterion, appended to `rows`; fills the critical pair's outputs.
    pub fn push_safety_rows(
        &self,
        u_ref: &JointVector,
        critical: PairIndex,
        rows: &mut RowSet,
        out: &mut ControllerOutputs,
    ) {
        let (horizon, criterion) = (self.pairs.look_ahead(), self.settings.criterion);
        self.critical_outputs(critical, out);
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
                let normal = self.normal_gain(pair);
                let rate_gain = normal.gain * -terms.dphi_ddot;
                rows.keep_pair_gain(normal);
                let contact = self.pairs.contact(pair);
                let closeness = contact.distance / self.pairs.dmin(human);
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
        next >= -(1e-9 * scale + 1e-12) || next.is_nan() || scale.is_nan()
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

    /// The critical pair's outputs: phi, distance, its rate and the 1-based capsules.
    fn critical_outputs(&self, pair: PairIndex, out: &mut ControllerOutputs) {
        let contact = self.pairs.contact(pair);
        debug_assert!(
            self.scene.robot[pair.robot].moving,
            "critical capsule not moved"
        );
        let d_dot = distance_dot(
            contact,
            &self.scene.robot[pair.robot].motion,
            &self.scene.human[pair.human],
        );
        let dmin = self.pairs.dmin(pair.human);
        let value =
            self.settings
                .index
                .evaluate(contact.distance, d_dot, dmin, self.settings.gamma);
        out.phi = value.phi;
        out.d = contact.distance;
        out.d_dot = d_dot;
        out.critical_robot = pair.robot as u32 + 1;
        out.critical_human = pair.human as u32 + 1;
    }

    /// No-approach rows (`no_approach`), hard rows after the safety rows. For every measured
    /// pair below dmin and every pair with a safety row above it, the robot's own separating speed along the pair normal
    /// after this sample, the human held still and the closest point fixed on its link,
    /// `r(u) = -n . (v_c + dt a_c(u))` (m/s), must be `>= -allowance`: below `d_min` the
    /// allowance is zero (the robot only moves away or sideways); above it, the closing speed
    /// from which the robot still stops before `d_min` while the human keeps approaching
    /// ([`braking_allowance`], speed and separation monitoring as in ISO/TS 15066), so that it
    /// does not arrive at `d_min` closing faster than one sample can brake. A robot that
    /// cannot meet them within the sample is then held to a common braking input by
    /// [`RowSet::loosen_limit_rows_for`]. Rows no input in `bounds` can violate are left out.
    pub fn push_no_approach_rows(&self, dt: f64, bounds: &InputBox, rows: &mut RowSet) {
        for robot in 0..self.scene.robot.len() {
            // A capsule with no pair below its dmin and no safety row has no such row (rows are
            // only ever dropped here, never added).
            let none = !self.pairs.robot_below_dmin(robot) && !rows.has_safety_row_of(robot);
            if !self.scene.robot[robot].refined || none {
                continue;
            }
            for &human in self.pairs.near_humans() {
                let pair = PairIndex { robot, human };
                let Some(contact) = self.pairs.measured_contact(pair) else {
                    continue;
                };
                let gap = contact.distance - self.pairs.dmin(human);
                // Above dmin only pairs that met the criterion (the set culling provably
                // keeps, so that a culled controller answers as one measuring every pair).
                if gap >= 0.0 && !rows.has_safety_row(pair) {
                    continue;
                }
                let known = rows.pair_gain(pair);
                let rate = self.normal_rate(pair, contact, dt, known);
                let lowest = rate.r0 - highest_in_box(&-rate.g, bounds);
                // The allowance is >= 0 (never NaN): a row no input makes negative is out
                // without it.
                if lowest >= 0.0 {
                    continue;
                }
                let allowance = if gap < 0.0 {
                    0.0
                } else {
                    let best = rate.r0 + highest_in_box(&rate.g, bounds);
                    let decel = BRAKING_SHARE * (best - rate.now) / dt;
                    braking_allowance(gap, decel, rate.human_approach, dt)
                };
                let floor = -allowance;
                if lowest >= floor {
                    continue;
                }
                // r(u) = r0 + g . u >= floor, i.e. -g . u <= r0 - floor.
                rows.push_limit(LinearConstraint {
                    a: -rate.g,
                    b: rate.r0 - floor,
                });
            }
        }
    }

    /// The robot's separating speed along the normal of `contact` (robot capsule `robot`,
    /// refined, and human capsule `human`) after a sample of `dt` (s) as an affine function of
    /// `u`, the current one, and the human's approach speed along the normal. The Jacobian
    /// and gain along the normal come from `known` when the safety rows built them.
    fn normal_rate(
        &self,
        pair: PairIndex,
        contact: &CapsuleContact,
        dt: f64,
        known: Option<&NormalGain>,
    ) -> NormalRate {
        let state = &self.scene.robot[pair.robot];
        debug_assert!(state.refined, "capsule of a no-approach row not refined");
        let (s, n) = (contact.s, contact.normal);
        let velocity = state.motion.velocity_at(s);
        let bias = state.bias_a * (1.0 - s) + state.bias_b * s;
        let built;
        let normal = match known {
            Some(normal) => normal,
            None => {
                built = self.normal_gain(pair);
                &built
            }
        };
        let drift = self.map.with_input_drift(&bias, &normal.input_drift);
        NormalRate {
            r0: -n.dot(&(velocity + drift * dt)),
            g: normal.gain * -dt,
            now: -n.dot(&velocity),
            human_approach: (-n.dot(&self.scene.human[pair.human].velocity_at(contact.t))).max(0.0),
        }
    }

    /// The Jacobian of the closest point of `pair`'s robot capsule and the gain of `u` on the
    /// robot point's acceleration along the normal, `A^T J_c^T n`.
    fn normal_gain(&self, pair: PairIndex) -> NormalGain {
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
            ((motion.vb - motion.va).norm_squared() / length_sq).sqrt() * (1.0 + 1e-9)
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
        let rate_offset = value.dphi_dd * rate.d + value.dphi_ddot * rate.d_dot;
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

    /// The part of `phi'` that does not depend on `u`, the human capsule `j` moving as
    /// `human`, with the index's partial derivatives `value` at this distance (they do not
    /// depend on `d'`).
    fn rate_offset(
        &self,
        contact: &CapsuleContact,
        robot: &RobotCapsuleState,
        robot_dir: &SegmentDirection,
        human: &CapsuleMotion,
        j: usize,
        value: &IndexValue,
    ) -> f64 {
        let rate = self.motion_rate(contact, robot, robot_dir, human, j);
        value.dphi_dd * rate.d + value.dphi_ddot * rate.d_dot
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
                    self.rate_offset(contact, robot, robot_dir, &moved, j, value)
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
mod tests {
    use super::*;
    use crate::geometry::{capsule_distance, Capsule};
    use crate::math::SplitMix64;
    use crate::robot::JointMatrix;

    /// A random 3-vector with entries in `[-scale, scale]`.
    fn vec3(rng: &mut SplitMix64, scale: f64) -> Vec3 {
        Vec3::from_fn(|_, _| rng.uniform(-scale, scale))
    }

    /// The forward test before the gain is built never skips a pair whose row the exact sum
    /// `phi + h (c + a^T u_ref)` (+ worst case) asks for, with that sum put at zero to the
    /// last few ulps, over random Jacobians, control maps (entries over six decades, so that
    /// the sum cancels), inputs, contacts, gains and horizons; and it skips the pairs below
    /// zero by a millionth of their scale (not vacuous).
    #[test]
    fn forward_test_before_the_gain_never_skips_a_needed_row() {
        let mut rng = SplitMix64::new(31);
        let (mut kept_at_zero, mut skipped_below) = (0, 0);
        let cases = 20000;
        for case in 0..cases {
            let dof = 1 + (rng.next_u64() % 8) as usize;
            let spread = 10f64.powf(rng.uniform(-3.0, 3.0));
            let mut state = RobotCapsuleState {
                moving: true,
                refined: true,
                ..RobotCapsuleState::at_rest()
            };
            let mut a = JointMatrix::zeros();
            let mut u_ref = JointVector::zeros();
            for j in 0..dof {
                for r in 0..3 {
                    state.jac_a[(r, j)] = rng.uniform(-2.0, 2.0);
                    state.jac_b[(r, j)] = rng.uniform(-2.0, 2.0);
                }
                for k in 0..dof {
                    a[(k, j)] = rng.uniform(-1.0, 1.0) * spread.powf(rng.uniform(-1.0, 1.0));
                }
                u_ref[j] = rng.uniform(-100.0, 100.0);
            }
            let robot = Capsule::new(vec3(&mut rng, 1.0), vec3(&mut rng, 1.0), 0.1);
            let human = Capsule::new(vec3(&mut rng, 2.0), vec3(&mut rng, 2.0), 0.1);
            let contact = capsule_distance(&robot, &human);
            let kappa = rng.uniform(0.01, 20.0);
            let map = ControlMap::general(a, JointVector::zeros(), dof);
            let (_, gain) = gain_along_normal(&state, &contact, &map);
            let exact_input = (gain * kappa).dot(&u_ref);
            let input = EndpointInput::of(&state, &(a * u_ref), &(a.abs() * u_ref.abs()));
            let (input_rate, input_bound) = input.along(&contact, kappa);
            let horizon = rng.uniform(0.001, 1.0);
            let rate_offset = rng.uniform(-10.0, 10.0);
            let dev = if case % 2 == 0 {
                0.0
            } else {
                rng.uniform(0.0, 1.0)
            };
            let zero_phi = -(horizon * (rate_offset + exact_input)) - dev;
            let terms = |phi: f64| PairTerms {
                phi,
                rate_offset,
                dphi_ddot: -kappa,
                input_rate,
                input_bound,
                uncertainty: Uncertainty {
                    next: dev,
                    ..Uncertainty::default()
                },
            };
            for ulps in -4i64..=4 {
                let phi = f64::from_bits((zero_phi.to_bits() as i64 + ulps) as u64);
                let exact = phi + horizon * (rate_offset + exact_input) + dev;
                if exact >= 0.0 {
                    kept_at_zero += 1;
                    assert!(
                        terms(phi).forward_may_reach_zero(horizon),
                        "case {case}: exact {exact:e} >= 0 skipped"
                    );
                }
            }
            let scale = zero_phi.abs() + horizon * (rate_offset.abs() + input_bound) + dev;
            let below = zero_phi - 1e-6 * scale;
            skipped_below += !terms(below).forward_may_reach_zero(horizon) as usize;
        }
        assert!(kept_at_zero > cases, "only {kept_at_zero} cases at zero");
        assert_eq!(skipped_below, cases, "cases below zero kept");
    }

    /// The acceleration robots' gain, formed column by column, is the general path's
    /// `A^T J_c^T n` with `A` the identity (equal values, zero signs aside) for random
    /// Jacobians on 1 to 8 joints and random contacts; both add no drift.
    #[test]
    fn identity_gain_is_the_matrix_product() {
        let mut rng = SplitMix64::new(37);
        let robot = crate::robot::Robot::builtin("m16ib").unwrap();
        let posture = robot.home();
        for case in 0..2000 {
            let dof = if case % 4 == 0 {
                6
            } else {
                1 + (rng.next_u64() % 8) as usize
            };
            let mut state = RobotCapsuleState {
                moving: true,
                refined: true,
                ..RobotCapsuleState::at_rest()
            };
            for j in 0..dof {
                for r in 0..3 {
                    state.jac_a[(r, j)] = rng.uniform(-2.0, 2.0);
                    state.jac_b[(r, j)] = rng.uniform(-2.0, 2.0);
                }
            }
            let robot_capsule = Capsule::new(vec3(&mut rng, 1.0), vec3(&mut rng, 1.0), 0.1);
            let human = Capsule::new(vec3(&mut rng, 2.0), vec3(&mut rng, 2.0), 0.1);
            let contact = capsule_distance(&robot_capsule, &human);
            let mut a = JointMatrix::zeros();
            for j in 0..dof {
                a[(j, j)] = 1.0;
            }
            let general = ControlMap::general(a, JointVector::zeros(), dof);
            let (drift, expected) = gain_along_normal(&state, &contact, &general);
            let identity = if dof == 6 {
                ControlMap::new(&robot, &posture, &JointVector::zeros()).unwrap()
            } else {
                ControlMap::identity(dof)
            };
            assert!(identity.is_identity());
            let (none, gain) = gain_along_normal(&state, &contact, &identity);
            assert_eq!(gain, expected, "case {case}, {dof} joints");
            assert_eq!((drift, none), (Vec3::zeros(), Vec3::zeros()));
        }
    }

    /// Whether a robot closing at `v0` (m/s) on a human approaching at `human` (m/s) stops
    /// closing before the `gap` (m) is used up, braking at `decel` from the next sample of
    /// `dt` on: the discrete motion itself, step by step.
    fn stops_within(v0: f64, gap: f64, decel: f64, human: f64, dt: f64) -> bool {
        let (mut v, mut left) = (v0, gap - dt * (v0 + human));
        while v > 0.0 {
            let next = (v - decel * dt).max(0.0);
            // Exact distance over the sample at constant deceleration.
            let t_stop = (v / decel).min(dt);
            left -= v * t_stop - 0.5 * decel * t_stop * t_stop + human * t_stop;
            v = next;
        }
        left >= -1e-9
    }

    /// The allowance is the braking curve: a robot at it stops within the gap while the
    /// human keeps coming, and one a little faster does not (simulated, over a family of
    /// gaps, decelerations, human speeds and samples).
    #[test]
    fn the_braking_allowance_is_the_largest_speed_that_stops_within_the_gap() {
        for dt in [0.001, 0.01, 0.05] {
            for decel in [0.5, 2.0, 10.0] {
                for human in [0.0, 0.5, 1.6] {
                    for gap in [0.0, 0.01, 0.1, 0.5] {
                        let v = braking_allowance(gap, decel, human, dt);
                        let case = format!("dt {dt} a {decel} human {human} gap {gap}: {v}");
                        // Within one sample of the human no speed is enough: zero.
                        if gap >= dt * human {
                            assert!(stops_within(v, gap, decel, human, dt), "{case}");
                        } else {
                            assert_eq!(v, 0.0, "{case}");
                        }
                        let over = v * 1.05 + 0.02;
                        if v > 0.0 || gap > dt * human + 0.01 {
                            assert!(!stops_within(over, gap, decel, human, dt), "{case}");
                        }
                        // The human's approach only ever takes allowance away.
                        assert!(v <= braking_allowance(gap, decel, 0.0, dt) + 1e-12);
                    }
                }
            }
        }
        assert_eq!(braking_allowance(0.0, 3.0, 0.0, 0.01), 0.0);
        assert_eq!(braking_allowance(0.2, 0.0, 0.0, 0.01), 0.0);
    }
}
