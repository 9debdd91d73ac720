//! The QP's constraint rows of one step, each of a kind: safety rows (eq. 9) with what each
//! asks per relaxation level, then the hard rows: joint limits, then no-approach rows.

use crate::geometry::Vec3;
use crate::robot::JointVector;

use super::pair_search::near_pairs::PairIndex;
use super::qp::LinearConstraint;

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

/// The kinds of row a step's QP holds, in the order they are stored.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum RowKind {
    /// A pair's safety row (eq. 9), relaxed level by level.
    Safety,
    /// A joint's viable acceleration range (torque input); never relaxed.
    JointLimit,
    /// A pair's no-approach row; never relaxed, loosened only to a braking input.
    NoApproach,
}

/// The QP's constraint rows: safety rows first, each with its request, then the hard rows:
/// joint limits, then no-approach rows. One type owns them so that a row and its request
/// move together and every row is asked for by its kind.
pub(super) struct RowSet {
    rows: Vec<LinearConstraint>,
    /// How many of the hard rows (after the safety rows) are joint-limit rows.
    joint_limits: usize,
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
    /// One per no-approach row, in their order: how far (m/s) the row's separating speed
    /// after the sample may fall below its bound while the mean over the sample still does
    /// not close (a pair separating now), for [`Self::worst_mean_closing_excess`].
    mean_credits: Vec<f64>,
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
            joint_limits: 0,
            requests: Vec::with_capacity(safety_rows),
            safety_capacity: safety_rows,
            capacity: safety_rows + limit_rows,
            pair_gains: Vec::with_capacity(safety_rows),
            n_human,
            pair_rows: vec![0; n_robot * n_human],
            gain_slot: vec![NO_GAIN; n_robot * n_human],
            mean_credits: Vec::with_capacity(safety_rows + limit_rows),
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
        self.joint_limits = 0;
        self.requests.clear();
        self.pair_gains.clear();
        self.mean_credits.clear();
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
    pub fn keep_pair_gain(&mut self, gain: NormalGain) {
        if self.pair_gains.len() < self.pair_gains.capacity() {
            let k = self.pair_entry(gain.pair);
            if self.gain_slot[k] == NO_GAIN {
                self.gain_slot[k] = self.pair_gains.len() as u32;
            }
            self.pair_gains.push(gain);
        }
    }

    /// The normal gain kept for `pair` this step, if any.
    pub fn pair_gain(&self, pair: PairIndex) -> Option<&NormalGain> {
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

    /// Append a hard row of `kind` (joint-limit rows before every no-approach row), after
    /// every safety row. When the set is full (the QP's capacity, e.g. many humans near) the
    /// farthest pair's safety row gives way to it; with no safety row left it is not added.
    /// Never beyond the capacity: no allocation, and the QP always holds the rows.
    pub fn push_hard(&mut self, kind: RowKind, row: LinearConstraint) -> bool {
        debug_assert!(kind != RowKind::Safety, "safety rows come with a request");
        debug_assert!(
            kind == RowKind::NoApproach || self.rows_of(RowKind::NoApproach).is_empty(),
            "joint limits come first"
        );
        if self.rows.len() >= self.capacity && !self.drop_farthest_safety_row() {
            return false;
        }
        self.rows.push(row);
        match kind {
            RowKind::JointLimit => self.joint_limits += 1,
            RowKind::NoApproach => self.mean_credits.push(0.0),
            RowKind::Safety => {}
        }
        true
    }

    /// Append a no-approach row ([`Self::push_hard`]) with its mean credit (m/s, >= 0): what
    /// its pair separates at now, below `dmin`, else 0.
    pub fn push_no_approach(&mut self, row: LinearConstraint, mean_credit: f64) {
        if self.push_hard(RowKind::NoApproach, row) {
            if let Some(last) = self.mean_credits.last_mut() {
                *last = mean_credit;
            }
        }
    }

    /// The no-approach rows' mean credits, in their order.
    pub fn mean_credits(&self) -> &[f64] {
        debug_assert_eq!(
            self.mean_credits.len(),
            self.rows_of(RowKind::NoApproach).len()
        );
        &self.mean_credits
    }

    /// The largest excess of `u` over the no-approach rows less each row's mean credit: twice
    /// the closing speed over the sample of the pair below `dmin` that `u` closes most on,
    /// or the excess of an above-`dmin` row (`-inf` when there are none).
    pub fn worst_mean_closing_excess(&self, u: &JointVector) -> f64 {
        self.rows_of(RowKind::NoApproach)
            .iter()
            .zip(self.mean_credits())
            .map(|(r, c)| r.a.dot(u) - r.b - c)
            .fold(f64::NEG_INFINITY, f64::max)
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

    /// The rows of `kind`, in their order.
    pub fn rows_of(&self, kind: RowKind) -> &[LinearConstraint] {
        let (safety, limits) = (self.requests.len(), self.joint_limits);
        match kind {
            RowKind::Safety => &self.rows[..safety],
            RowKind::JointLimit => &self.rows[safety..safety + limits],
            RowKind::NoApproach => &self.rows[safety + limits..],
        }
    }

    /// The hard rows (joint limits, then no-approach rows), after the safety rows.
    pub fn hard_rows(&self) -> &[LinearConstraint] {
        &self.rows[self.requests.len()..]
    }

    /// The largest excess `a^T u - b` of `u` over the no-approach rows (negative: `u` keeps
    /// them all with that much to spare; `-inf` when there are none).
    pub fn worst_no_approach_excess(&self, u: &JointVector) -> f64 {
        self.worst_no_approach_row(u)
            .map_or(f64::NEG_INFINITY, |r| r.a.dot(u) - r.b)
    }

    /// The no-approach row that `u` exceeds most.
    pub fn worst_no_approach_row(&self, u: &JointVector) -> Option<&LinearConstraint> {
        self.rows_of(RowKind::NoApproach)
            .iter()
            .max_by(|x, y| (x.a.dot(u) - x.b).total_cmp(&(y.a.dot(u) - y.b)))
    }

    /// Loosen the no-approach rows just so far that `u` keeps each of them with `slack` to
    /// spare.
    pub fn loosen_no_approach_rows_for(&mut self, u: &JointVector, slack: f64) {
        let start = self.requests.len() + self.joint_limits;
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
    pub fn has_safety_row_of(&self, robot: usize) -> bool {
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

/// What the control map's drift adds to a pair's robot closest point (`J_c b`) and
/// `A^T J_c^T n`, shared by its safety and no-approach rows.
#[derive(Clone, Copy, Debug)]
pub(super) struct NormalGain {
    pub pair: PairIndex,
    /// `J_c b` (m/s^2; zero, unused, for acceleration input).
    pub input_drift: Vec3,
    pub gain: JointVector,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn request(closeness: f64, robot: usize) -> SafetyRequest {
        SafetyRequest {
            row: SafetyRow::Reactive {
                rate_offset: 0.0,
                phi: 0.0,
            },
            closeness,
            pair: PairIndex { robot, human: 0 },
        }
    }

    fn row(k: usize) -> LinearConstraint {
        let mut a = JointVector::zeros();
        a[k % 3] = 1.0 + k as f64;
        LinearConstraint {
            a,
            b: 0.1 * k as f64,
        }
    }

    /// Each no-approach row keeps its own mean credit when a full set displaces safety rows
    /// for it, and a row that finds no room adds no credit: the worst excess beyond the
    /// credits is the largest of `a . u - b - credit`, row by row.
    #[test]
    fn no_approach_rows_keep_their_mean_credits_when_safety_rows_give_way() {
        let mut rows = RowSet::with_capacity(2, 3, (3, 1));
        rows.push_safety(row(0).a, request(0.3, 0));
        rows.push_safety(row(1).a, request(0.1, 1));
        let credits = [0.0, 0.3, 0.1, 0.2, 0.5, 0.7];
        for (k, credit) in credits.iter().enumerate() {
            rows.push_no_approach(row(k + 2), *credit);
        }
        // Three fit beside the safety rows, two more displace them, the sixth finds no room.
        assert_eq!(rows.rows_of(RowKind::Safety).len(), 0);
        assert_eq!(rows.mean_credits(), &credits[..5]);
        let u = JointVector::from_fn(|j, _| 0.2 * j as f64 - 0.1);
        let brute = (0..5)
            .map(|k| row(k + 2).a.dot(&u) - row(k + 2).b - credits[k])
            .fold(f64::NEG_INFINITY, f64::max);
        assert_eq!(rows.worst_mean_closing_excess(&u), brute);
        rows.clear();
        assert!(rows.mean_credits().is_empty());
        assert_eq!(rows.worst_mean_closing_excess(&u), f64::NEG_INFINITY);
    }
}
