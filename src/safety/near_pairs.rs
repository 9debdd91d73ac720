//! Near-pair search: which robot/human capsule pairs need their exact distance and a
//! constraint row, and which pair is critical (eq. 6).

use crate::geometry::{capsule_distance, point_segment_closest, Capsule, CapsuleContact, Vec3};

use super::human_history::HumanHistory;
use super::scene::Scene;
use super::settings::SafetySettings;

/// Pairs whose pessimistic distance one sample ahead is below this (m) always get evaluated.
const NEAR_PAIR_FLOOR: f64 = 0.01;

/// The critical pair of a step (eq. 6): 0-based capsule indices and their distance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CriticalPair {
    /// Robot capsule (0-based).
    pub robot: usize,
    /// Human capsule (0-based).
    pub human: usize,
    /// Surface distance of the pair (m).
    pub distance: f64,
}

/// A robot/human capsule pair by 0-based indices.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct PairIndex {
    /// Robot capsule.
    pub robot: usize,
    /// Human capsule.
    pub human: usize,
}

/// Subtracted from the lower bounds that are not the old per-pair sphere gap (m): they then
/// stay below the exact distance whatever the rounding of their few operations.
const BOUND_SLACK: f64 = 1e-9;

/// The ball around a capsule: centre (m) and radius (m).
#[derive(Clone, Copy, Debug, Default)]
struct BoundingSphere {
    centre: Vec3,
    radius: f64,
}

impl BoundingSphere {
    /// The smallest ball around `capsule` centred at its segment's midpoint.
    fn around(capsule: &Capsule) -> Self {
        let (a, b) = (capsule.segment.a, capsule.segment.b);
        Self {
            centre: (a + b) * 0.5,
            radius: (b - a).norm() * 0.5 + capsule.radius,
        }
    }

    /// A ball holding every ball of `spheres` (centred at the middle of their centres' box).
    fn enclosing(spheres: &[Self]) -> Self {
        let Some(first) = spheres.first() else {
            return Self::default();
        };
        let (mut lo, mut hi) = (first.centre, first.centre);
        for s in spheres {
            lo = lo.inf(&s.centre);
            hi = hi.sup(&s.centre);
        }
        let centre = (lo + hi) * 0.5;
        let radius = spheres
            .iter()
            .map(|s| (s.centre - centre).norm() + s.radius)
            .fold(0.0, f64::max);
        Self { centre, radius }
    }

    /// A lower bound of the distance between what the two balls hold (m).
    fn gap(&self, other: &Self) -> f64 {
        (self.centre - other.centre).norm() - self.radius - other.radius
    }
}

/// A lower bound of the surface distance of `robot` and a human capsule of segment midpoint
/// `centre`, half length plus radius `reach` (m): the distance of that midpoint to the robot's
/// axis, less what both capsules add to it. Tight for the short human capsules.
fn axis_gap(robot: &Capsule, centre: &Vec3, reach: f64) -> f64 {
    point_segment_closest(centre, &robot.segment).distance - reach - robot.radius - BOUND_SLACK
}

/// The pair with the smallest `d / dmin` found so far: ratio and flat index.
#[derive(Clone, Copy, Debug)]
struct Best {
    ratio: f64,
    index: usize,
}

impl Best {
    /// Whether `(ratio, index)` comes before this one (smaller ratio, then lower index, as
    /// the first minimum of a scan in pair order).
    fn beaten_by(&self, ratio: f64, index: usize) -> bool {
        ratio < self.ratio || (ratio == self.ratio && index < self.index)
    }
}

/// Which pairs need their exact distance and which may need a constraint row, and the
/// critical pair. Work is hierarchical: a human capsule far from the ball around the whole
/// robot costs one ball test; the critical pair is found by branch and bound (the last
/// critical pair first), so a pair gets its exact distance only if its bounds say it could
/// be the closest, could reach phi = 0 within the sample, or could be below its `dmin`.
pub(super) struct NearPairs {
    n_human: usize,
    /// Every pair is measured and may need a row (the reference without culling, for tests).
    exhaustive: bool,
    /// Per pair (robot-major), the contact; valid where `measured`.
    contacts: Vec<CapsuleContact>,
    /// Per pair, whether `contacts` holds its exact contact of this step.
    measured: Vec<bool>,
    /// Per pair of a near human capsule, the bounding-sphere lower bound of its distance (m).
    lower_bounds: Vec<f64>,
    /// Per pair of a near human capsule, whether its phi could reach zero within a sample:
    /// only these can meet the criterion, so only these get a constraint row (and a rate).
    may_reach_zero: Vec<bool>,
    /// Per robot capsule, its bounding sphere.
    robot_spheres: Vec<BoundingSphere>,
    /// The ball around every robot capsule.
    robot_sphere: BoundingSphere,
    /// Fastest endpoint of any robot capsule (m/s).
    robot_speed: f64,
    /// Per human capsule, its bounding sphere.
    human_spheres: Vec<BoundingSphere>,
    /// Per human capsule, a lower bound of its distance to every robot capsule (m).
    human_gaps: Vec<f64>,
    /// Human capsules some pair of which may need a row or be below its `dmin`, ascending:
    /// the only ones whose pairs the rows look at.
    near_humans: Vec<usize>,
    /// The critical pair of this step.
    critical: Option<Best>,
}

impl NearPairs {
    /// Storage for `n_robot` x `n_human` pairs.
    pub fn new(n_robot: usize, n_human: usize) -> Self {
        let point = Capsule::sphere(Vec3::zeros(), 0.0);
        let placeholder = capsule_distance(&point, &point);
        let n_pairs = n_robot * n_human;
        Self {
            n_human,
            exhaustive: false,
            contacts: vec![placeholder; n_pairs],
            measured: vec![false; n_pairs],
            lower_bounds: vec![0.0; n_pairs],
            may_reach_zero: vec![false; n_pairs],
            robot_spheres: vec![BoundingSphere::default(); n_robot],
            robot_sphere: BoundingSphere::default(),
            robot_speed: 0.0,
            human_spheres: vec![BoundingSphere::default(); n_human],
            human_gaps: vec![0.0; n_human],
            near_humans: Vec::with_capacity(n_human),
            critical: None,
        }
    }

    /// Measure every pair and give every pair the chance of a row (`true`): the reference the
    /// culled search must answer bit for bit (tests).
    pub fn set_exhaustive(&mut self, exhaustive: bool) {
        self.exhaustive = exhaustive;
    }

    /// The contact of `pair` at the last update; `pair` must be measured (the critical pair,
    /// a pair that may need a row, a pair of a near human below its `dmin`).
    pub fn contact(&self, pair: PairIndex) -> &CapsuleContact {
        let k = pair.robot * self.n_human + pair.human;
        debug_assert!(self.measured[k], "pair {pair:?} was not measured");
        &self.contacts[k]
    }

    /// The human capsules whose pairs may need a row or be below their `dmin` (ascending).
    pub fn near_humans(&self) -> &[usize] {
        &self.near_humans
    }

    /// The exact contact of `pair` if this step measured it.
    pub fn measured_contact(&self, pair: PairIndex) -> Option<&CapsuleContact> {
        let k = pair.robot * self.n_human + pair.human;
        self.measured[k].then(|| &self.contacts[k])
    }

    /// Whether `pair` could meet the criterion this sample (phi could reach zero), so it may
    /// need a constraint row; `pair.human` must be a near human.
    pub fn may_need_row(&self, pair: PairIndex) -> bool {
        self.may_reach_zero[pair.robot * self.n_human + pair.human]
    }

    /// Bounding spheres of every capsule and of the whole robot, and a lower bound of each
    /// human capsule's distance to the robot; call before [`Self::mark_candidates`].
    pub fn bound(&mut self, scene: &Scene, settings: &SafetySettings) {
        for (sphere, r) in self.robot_spheres.iter_mut().zip(&scene.robot) {
            *sphere = BoundingSphere::around(&r.capsule);
        }
        self.robot_sphere = BoundingSphere::enclosing(&self.robot_spheres);
        self.robot_speed = scene.robot_speed.iter().copied().fold(0.0, f64::max);
        for j in 0..self.n_human {
            let human = scene.human_capsule(j, settings.human_radius[j]);
            self.human_spheres[j] = BoundingSphere::around(&human);
            self.human_gaps[j] = self.robot_sphere.gap(&self.human_spheres[j]) - BOUND_SLACK;
        }
        self.measured.fill(false);
    }

    /// Mark, with the scene's current acceleration bounds, the pairs whose phi could reach
    /// zero within a sample and the near human capsules. Larger bounds mark a superset.
    pub fn mark_candidates(
        &mut self,
        scene: &Scene,
        settings: &SafetySettings,
        history: &HumanHistory,
    ) {
        let n_human = self.n_human;
        let robot_accel = scene.robot_accel.iter().copied().fold(0.0, f64::max);
        self.near_humans.clear();
        for j in 0..n_human {
            let dmin = settings.capsule_dmin(j);
            let (gap, human_speed) = (self.human_gaps[j], scene.human_speed[j]);
            let human_accel = history.peak_acceleration(j);
            // The whole robot first: phi is monotone in the bounds, so a group that cannot
            // reach zero has no pair that can.
            let closing = self.robot_speed + human_speed;
            let accel = robot_accel + human_accel;
            let group_reaches =
                self.exhaustive || phi_could_reach_zero(settings, gap, closing, accel, j);
            if !group_reaches && gap >= dmin {
                continue;
            }
            self.near_humans.push(j);
            let human = &self.human_spheres[j];
            for (i, robot) in self.robot_spheres.iter().enumerate() {
                let k = i * n_human + j;
                let lb = robot.gap(human);
                self.lower_bounds[k] = lb;
                let closing = scene.robot_speed[i] + human_speed;
                let accel = scene.robot_accel[i] + human_accel;
                self.may_reach_zero[k] = self.exhaustive
                    || (group_reaches && phi_could_reach_zero(settings, lb, closing, accel, j));
            }
        }
    }

    /// Whether some pair of robot capsule `i` may need a constraint row.
    pub fn robot_may_need_row(&self, i: usize) -> bool {
        let row = i * self.n_human;
        self.near_humans
            .iter()
            .any(|&j| self.may_reach_zero[row + j])
    }

    /// Whether robot capsule `i` is in a measured pair below its `dmin` (a no-approach row);
    /// such a pair always belongs to a near human. Call after [`Self::measure`].
    pub fn robot_below_dmin(&self, i: usize, settings: &SafetySettings) -> bool {
        let row = i * self.n_human;
        self.near_humans.iter().any(|&j| {
            let k = row + j;
            self.measured[k] && self.contacts[k].distance < settings.capsule_dmin(j)
        })
    }

    /// Exact distances of the pairs that may need a row or be below their `dmin`, then the
    /// critical pair by branch and bound over every pair.
    pub fn measure(&mut self, scene: &Scene, settings: &SafetySettings) {
        let n_human = self.n_human;
        let mut best: Option<Best> = None;
        for n in 0..self.near_humans.len() {
            let j = self.near_humans[n];
            let dmin = settings.capsule_dmin(j);
            for i in 0..self.robot_spheres.len() {
                let k = i * n_human + j;
                if self.may_reach_zero[k] || self.lower_bounds[k] < dmin || self.exhaustive {
                    let contact = measure_pair(scene, settings, i, j);
                    self.record(k, contact, settings, &mut best);
                }
            }
        }
        // Seed: the last critical pair, else the human capsule nearest the robot's ball.
        let seed = self
            .critical
            .map(|c| c.index)
            .filter(|&k| k < self.contacts.len())
            .or_else(|| self.nearest_by_gap(settings));
        if let Some(k) = seed.filter(|&k| !self.measured[k]) {
            let contact = measure_pair(scene, settings, k / n_human, k % n_human);
            self.record(k, contact, settings, &mut best);
        }
        self.branch_and_bound(scene, settings, &mut best);
        self.critical = best;
    }

    /// Every unmeasured pair whose lower bounds over its `dmin` do not exceed the best ratio
    /// gets its exact distance; a pair skipped has a ratio above the final best, so the best
    /// is the first minimum of all pairs.
    fn branch_and_bound(
        &mut self,
        scene: &Scene,
        settings: &SafetySettings,
        best: &mut Option<Best>,
    ) {
        let n_human = self.n_human;
        for j in 0..n_human {
            let dmin = settings.capsule_dmin(j);
            let beyond = |lb: f64, best: &Option<Best>| best.is_some_and(|b| lb / dmin > b.ratio);
            if beyond(self.human_gaps[j], best) {
                continue;
            }
            let human = self.human_spheres[j];
            for i in 0..self.robot_spheres.len() {
                let k = i * n_human + j;
                if self.measured[k] || beyond(self.robot_spheres[i].gap(&human), best) {
                    continue;
                }
                let capsule = &scene.robot[i].capsule;
                if beyond(axis_gap(capsule, &human.centre, human.radius), best) {
                    continue;
                }
                let contact = measure_pair(scene, settings, i, j);
                self.record(k, contact, settings, best);
            }
        }
    }

    /// Store the exact contact of pair `k` and keep the best.
    fn record(
        &mut self,
        k: usize,
        contact: CapsuleContact,
        settings: &SafetySettings,
        best: &mut Option<Best>,
    ) {
        self.contacts[k] = contact;
        self.measured[k] = true;
        let ratio = contact.distance / settings.capsule_dmin(k % self.n_human);
        if best.is_none_or(|b| b.beaten_by(ratio, k)) {
            *best = Some(Best { ratio, index: k });
        }
    }

    /// The pair of the human capsule nearest the robot's ball (by gap over `dmin`) and the
    /// robot capsule nearest it, if any pair exists.
    fn nearest_by_gap(&self, settings: &SafetySettings) -> Option<usize> {
        let ratio = |j: usize| self.human_gaps[j] / settings.capsule_dmin(j);
        let j = (0..self.n_human).min_by(|&x, &y| ratio(x).total_cmp(&ratio(y)))?;
        let human = &self.human_spheres[j];
        let i = (0..self.robot_spheres.len()).min_by(|&x, &y| {
            let gap = |i: usize| self.robot_spheres[i].gap(human);
            gap(x).total_cmp(&gap(y))
        })?;
        Some(i * self.n_human + j)
    }

    /// The pair with the smallest `d / dmin` (eq. 6), the first in pair order on a tie.
    pub fn critical(&self, _settings: &SafetySettings) -> Option<PairIndex> {
        self.critical.map(|b| PairIndex {
            robot: b.index / self.n_human,
            human: b.index % self.n_human,
        })
    }

    /// [`Self::critical`] with its distance.
    pub fn critical_pair(&self, settings: &SafetySettings) -> Option<CriticalPair> {
        self.critical(settings).map(|pair| CriticalPair {
            robot: pair.robot,
            human: pair.human,
            distance: self.contact(pair).distance,
        })
    }
}

/// The exact contact of robot capsule `i` and human capsule `j`.
fn measure_pair(scene: &Scene, settings: &SafetySettings, i: usize, j: usize) -> CapsuleContact {
    let human = scene.human_capsule(j, settings.human_radius[j]);
    capsule_distance(&scene.robot[i].capsule, &human)
}

/// Whether phi of a pair at least `lower_bound` apart (m), closing at most at
/// `closing_speed` (m/s) with the robot side accelerating at most at `robot_accel` (m/s^2),
/// could be `>= 0` now or one sample ahead (the human holds its velocity, as in eq. 9).
fn phi_could_reach_zero(
    settings: &SafetySettings,
    lower_bound: f64,
    closing_speed: f64,
    robot_accel: f64,
    j: usize,
) -> bool {
    // Over the forward-looking horizon, which is at least the sample.
    let dt = settings.look_ahead();
    let nearest = lower_bound - closing_speed * dt - 0.5 * robot_accel * dt * dt;
    if nearest <= NEAR_PAIR_FLOOR {
        return true;
    }
    // The rate of d' also holds the turning of the witness direction, at most v^2 / L.
    let turning = closing_speed * closing_speed / nearest;
    let speed = closing_speed + (robot_accel + turning) * dt;
    let dmin = settings.capsule_dmin(j);
    let index = settings
        .index
        .evaluate(nearest, -speed, dmin, settings.gamma);
    index.phi >= 0.0
}
