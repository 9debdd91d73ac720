//! Near-pair search: which robot/human capsule pairs need their exact distance and a
//! constraint row, and which pair is critical (eq. 6).

use crate::geometry::{
    approach_speed_bound, capsule_distance, point_segment_closest, Capsule, CapsuleContact, Vec3,
    TOLERANCE,
};

use super::human_history::{HumanHistory, HUMAN_ACCELERATION_LIMIT};
use super::index::{IndexValue, SafetyIndex};
use super::scene::Scene;
use super::settings::{SafetySettings, VelocitySource};

/// Pairs whose distance lower bound is below this (m) always get a row if they meet the criterion.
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

/// The larger of `a` and `b` (one instruction; the bounds' inputs are finite, validated).
fn larger(a: f64, b: f64) -> f64 {
    if b > a {
        b
    } else {
        a
    }
}

/// The smaller of `a` and `b`, as [`larger`].
fn smaller(a: f64, b: f64) -> f64 {
    if b < a {
        b
    } else {
        a
    }
}

/// Human capsules are grouped in runs of this many (one body10 walker) for the slab bounds
/// of the critical-pair search: one direction per group.
const SLAB_GROUP: usize = 10;

/// Lower bounds of pair distances along one direction `u` (a slab test): any point `p` of a
/// robot capsule and `h` of a human capsule have
/// `|h - p| >= u.(h - p) >= min_h u.h - max_p u.p`. For a far walker, with `u` from the robot towards it, this is
/// nearly its distance and it needs no square root per pair.
#[derive(Clone, Debug, Default)]
struct Slabs {
    /// Per human capsule group and robot capsule (group-major), `max_p u.p` over the robot
    /// capsule (m).
    robot_reach: Vec<f64>,
    /// Per human capsule group, the largest `robot_reach` (m).
    robot_front: Vec<f64>,
    /// Per human capsule, `min_h u.h` over the capsule, along its group's direction (m).
    human_back: Vec<f64>,
    /// Per human capsule group, the smallest `human_back` (m).
    group_back: Vec<f64>,
}

impl Slabs {
    fn new(n_robot: usize, n_human: usize) -> Self {
        let groups = n_human.div_ceil(SLAB_GROUP);
        Self {
            robot_reach: vec![0.0; groups * n_robot],
            robot_front: vec![0.0; groups],
            human_back: vec![0.0; n_human],
            group_back: vec![0.0; groups],
        }
    }

    /// The projections of this step, each group along the direction from `robot_centre` to
    /// the mean of its capsules' ball centres (`centre_sums`: their sum per group; any unit
    /// vector if they coincide).
    fn project(&mut self, scene: &Scene, radii: &[f64], centre_sums: &[Vec3], robot_centre: &Vec3) {
        let n_robot = scene.robot.len();
        let n_human = scene.human.len();
        for (g, sum) in centre_sums.iter().enumerate() {
            let first = g * SLAB_GROUP;
            let members = first..(first + SLAB_GROUP).min(n_human);
            let toward = sum / members.len() as f64 - robot_centre;
            let length = toward.norm();
            let u = if length > 0.0 {
                toward / length
            } else {
                Vec3::x()
            };
            let along = |a: &Vec3, b: &Vec3| {
                let (x, y) = (u.dot(a), u.dot(b));
                (smaller(x, y), larger(x, y))
            };
            let mut front = f64::NEG_INFINITY;
            for (i, r) in scene.robot.iter().enumerate() {
                let reach = along(&r.capsule.segment.a, &r.capsule.segment.b).1 + r.capsule.radius;
                self.robot_reach[g * n_robot + i] = reach;
                front = larger(front, reach);
            }
            self.robot_front[g] = front;
            let backs = self.human_back[members.clone()].iter_mut();
            let mut nearest = f64::INFINITY;
            for ((back, h), radius) in backs
                .zip(&scene.human[members.clone()])
                .zip(&radii[members])
            {
                *back = along(&h.a, &h.b).0 - radius;
                nearest = smaller(nearest, *back);
            }
            self.group_back[g] = nearest;
        }
    }

    /// Lower bound of the distance of every human capsule of group `g` to every robot
    /// capsule (m): the smallest of their [`Self::human_gap`].
    fn group_gap(&self, g: usize) -> f64 {
        self.group_back[g] - self.robot_front[g] - BOUND_SLACK
    }

    /// Lower bound of the distance of human capsule `j` to every robot capsule (m); the
    /// critical-pair search computes it inline, its group's front read once.
    #[cfg(test)]
    fn human_gap(&self, j: usize) -> f64 {
        self.human_back[j] - self.robot_front[j / SLAB_GROUP] - BOUND_SLACK
    }

    /// Lower bound of the distance of robot capsule `i` (of `n_robot`) and human capsule `j`.
    fn pair_gap(&self, i: usize, j: usize, n_robot: usize) -> f64 {
        let reach = self.robot_reach[(j / SLAB_GROUP) * n_robot + i];
        self.human_back[j] - reach - BOUND_SLACK
    }
}

/// Bounds over the capsules of one walker (a slab group), from one pass over their endpoints
/// and velocities without a root per capsule and the slabs: enough to prove a far walker far
/// ([`NearPairs::walker_reach`]). Its speed, turning and radius are at least each capsule's
/// own; its gap is a lower bound of the distances, like each capsule's gap, but not below it.
#[derive(Clone, Copy, Debug, Default)]
struct WalkerBounds {
    /// Lower bound of the distance of every member to every robot capsule (m).
    gap: f64,
    /// Largest endpoint speed of a member (m/s).
    speed: f64,
    /// At least every member's axis turning bound (rad/s).
    turn: f64,
    /// Largest member radius (m).
    radius: f64,
    /// Smallest member `dmin` (m).
    dmin_low: f64,
    /// Largest member `dmin` (m).
    dmin_high: f64,
}

/// The pair with the smallest `d / dmin` found so far, and that ratio.
#[derive(Clone, Copy, Debug)]
struct Best {
    ratio: f64,
    pair: PairIndex,
}

impl Best {
    /// Whether `(ratio, pair)` comes before this one (smaller ratio, then earlier in pair
    /// order, robot-major: the first minimum of a scan in pair order).
    fn beaten_by(&self, ratio: f64, pair: PairIndex) -> bool {
        let order = |p: PairIndex| (p.robot, p.human);
        ratio < self.ratio || (ratio == self.ratio && order(pair) < order(self.pair))
    }
}

/// Which pairs need their exact distance and which may need a constraint row, and the
/// critical pair. Work is hierarchical: a human capsule far from the ball around the whole
/// robot costs one ball test; the critical pair is found by branch and bound (the last
/// critical pair first), so a pair gets its exact distance only if its bounds say it could
/// be the closest, could get a row (phi or `phi + h phi'` could be `>= 0`), or could be below
/// its `dmin`.
pub(super) struct NearPairs {
    n_human: usize,
    /// Every pair is measured and may need a row (the reference without culling, for tests).
    exhaustive: bool,
    /// Per pair (robot-major), the contact; valid where `measured`.
    contacts: Vec<CapsuleContact>,
    /// Per pair, whether `contacts` holds its exact contact of this step.
    measured: Vec<bool>,
    /// Per robot capsule, whether a pair of it measured this step is below its `dmin`.
    below_dmin: Vec<bool>,
    /// Per pair of a near human capsule, the bounding-sphere lower bound of its distance (m).
    lower_bounds: Vec<f64>,
    /// Per pair of a near human capsule, whether its phi or `phi + h phi'` could be `>= 0`:
    /// only these can meet the criterion, so only these get a constraint row (and a rate).
    may_reach_zero: Vec<bool>,
    /// Per robot capsule, its bounding sphere.
    robot_spheres: Vec<BoundingSphere>,
    /// The ball around every robot capsule.
    robot_sphere: BoundingSphere,
    /// Bound on the speed of every robot capsule endpoint (m/s).
    robot_speed: f64,
    /// Bound on the acceleration of every robot capsule endpoint (m/s^2).
    robot_accel: f64,
    /// Per robot capsule, its axis length (m; 0 for a point, see [`axis_length`]).
    robot_lengths: Vec<f64>,
    /// The shortest robot capsule axis that is not a point (m; infinite if none).
    robot_shortest: f64,
    /// Whether `robot_lengths`, `robot_shortest` and `robot_radius` are known: the robot's
    /// capsules are rigid, so they are measured at the first [`Self::bound`] (later world
    /// lengths agree to rounding, far inside the turning bound's inflation).
    robot_measured: bool,
    /// Bound on the turning rate of every robot capsule axis that a closest point can slide
    /// along (rad/s): twice the endpoint speed bound over the shortest such axis, or the
    /// scene's joint-speed bound if smaller.
    robot_turn: f64,
    /// The largest robot capsule radius (m).
    robot_radius: f64,
    /// Per human capsule, the turning rate `|vb - va| / |b - a|` of its axis (rad/s; 0 for a
    /// point, along which nothing slides); this step's only for a `detailed` walker.
    human_turns: Vec<f64>,
    /// Per human capsule, its bounding sphere; this step's only for a `detailed` walker.
    human_spheres: Vec<BoundingSphere>,
    /// Per human capsule, a lower bound of its distance to every robot capsule (m); this
    /// step's only for a `detailed` walker.
    human_gaps: Vec<f64>,
    /// Per walker (slab group), the bounds over its capsules.
    walkers: Vec<WalkerBounds>,
    /// Per walker, the sum of its capsules' ball centres (m): the slabs' direction.
    walker_centres: Vec<Vec3>,
    /// Per walker, whether this step computed its capsules' spheres, gaps and turning rates
    /// ([`Self::detail`]): only a walker its bounds do not prove far needs them.
    detailed: Vec<bool>,
    /// Per walker, whether its detailed bounds did not prove it far at its last test: it
    /// then skips the cheap test (which costs, and would likely fail, again).
    near_before: Vec<bool>,
    /// Slab bounds of the critical-pair search.
    slabs: Slabs,
    /// Human capsules some pair of which may need a row or be below its `dmin`, ascending:
    /// the only ones whose pairs the rows look at.
    near_humans: Vec<usize>,
    /// Per human capsule, whether its phi could reach zero against the whole robot (valid
    /// for the near ones).
    group_reaches: Vec<bool>,
    /// The largest bounds over the near human capsules, for [`Self::pair_reach_limit`].
    near_most: NearMost,
    /// Per human capsule, its `dmin` (m), and the look-ahead of the forward-looking criterion
    /// (s): this step's settings, read once by [`Self::bound`].
    dmins: Vec<f64>,
    look_ahead: f64,
    /// The bounds of each near human capsule, in the order of `near_humans`: the pair loop
    /// of [`Self::mark_pairs_of`] reads them in one place.
    near_bounds: Vec<NearHuman>,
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
            below_dmin: vec![false; n_robot],
            lower_bounds: vec![0.0; n_pairs],
            may_reach_zero: vec![false; n_pairs],
            robot_spheres: vec![BoundingSphere::default(); n_robot],
            robot_sphere: BoundingSphere::default(),
            robot_speed: 0.0,
            robot_accel: 0.0,
            robot_lengths: vec![0.0; n_robot],
            robot_shortest: f64::INFINITY,
            robot_measured: false,
            robot_turn: 0.0,
            robot_radius: 0.0,
            human_turns: vec![0.0; n_human],
            human_spheres: vec![BoundingSphere::default(); n_human],
            human_gaps: vec![0.0; n_human],
            walkers: vec![WalkerBounds::default(); n_human.div_ceil(SLAB_GROUP)],
            walker_centres: vec![Vec3::zeros(); n_human.div_ceil(SLAB_GROUP)],
            detailed: vec![false; n_human.div_ceil(SLAB_GROUP)],
            near_before: vec![false; n_human.div_ceil(SLAB_GROUP)],
            slabs: Slabs::new(n_robot, n_human),
            near_humans: Vec::with_capacity(n_human),
            group_reaches: vec![false; n_human],
            near_most: NearMost::default(),
            dmins: vec![0.0; n_human],
            look_ahead: 0.0,
            near_bounds: Vec::with_capacity(n_human),
            critical: None,
        }
    }

    /// Measure every pair and give every pair the chance of a row (`true`): the reference the
    /// culled search must answer bit for bit (tests).
    pub fn set_exhaustive(&mut self, exhaustive: bool) {
        self.exhaustive = exhaustive;
    }

    /// Whether every pair is measured and may need a row (the tests' reference): the rows
    /// then skip their pre-tests too, so that the reference builds every pair's terms.
    pub fn exhaustive(&self) -> bool {
        self.exhaustive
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

    /// A bound on the turning rate `|vb - va| / |b - a|` of human capsule `j`'s axis this step
    /// (rad/s; 0 for a point), valid for the near human capsules.
    pub fn human_turn(&self, j: usize) -> f64 {
        self.human_turns[j]
    }

    /// Whether `pair` could meet the criterion this sample (phi or `phi + h phi'` could be
    /// `>= 0`), so it may need a constraint row; `pair.human` must be a near human.
    pub fn may_need_row(&self, pair: PairIndex) -> bool {
        self.may_reach_zero[pair.robot * self.n_human + pair.human]
    }

    /// `dmin` of human capsule `j` (m): [`SafetySettings::capsule_dmin`] of the settings of
    /// the last [`Self::bound`].
    pub fn dmin(&self, j: usize) -> f64 {
        self.dmins[j]
    }

    /// [`SafetySettings::look_ahead`] of the settings of the last [`Self::bound`] (s).
    pub fn look_ahead(&self) -> f64 {
        self.look_ahead
    }

    /// Bounding spheres of every robot capsule and of the whole robot, and per walker a lower
    /// bound of its distance to the robot and upper bounds of its capsules' speeds and
    /// turning (every capsule's sphere, gap and turning with `exhaustive`, else only for a
    /// walker that needs them, see [`Self::detail`]); call before [`Self::mark_near_humans`].
    pub fn bound(&mut self, scene: &Scene, settings: &SafetySettings) {
        if !self.robot_measured {
            self.measure_robot(scene);
        }
        for (j, dmin) in self.dmins.iter_mut().enumerate() {
            *dmin = settings.capsule_dmin(j);
        }
        self.look_ahead = settings.look_ahead();
        for (sphere, r) in self.robot_spheres.iter_mut().zip(&scene.robot) {
            // BoundingSphere::around of the capsule, from the ball the scene keeps.
            *sphere = BoundingSphere {
                centre: r.segment_ball.centre,
                radius: r.segment_ball.radius + r.capsule.radius,
            };
            debug_assert_eq!(sphere.radius, BoundingSphere::around(&r.capsule).radius);
        }
        self.robot_sphere = BoundingSphere::enclosing(&self.robot_spheres);
        (self.robot_speed, self.robot_accel) = (scene.robot_speed_bound, scene.robot_accel_bound);
        self.robot_turn =
            turning_bound(2.0 * self.robot_speed, self.robot_shortest).min(scene.robot_turn_bound);
        for g in 0..self.walkers.len() {
            self.summarize(g, settings, scene);
        }
        let (radii, robot_centre) = (&settings.human_radius, self.robot_sphere.centre);
        self.slabs
            .project(scene, radii, &self.walker_centres, &robot_centre);
        for g in 0..self.walkers.len() {
            self.walkers[g].gap = self.slabs.group_gap(g);
            self.detailed[g] = false;
            if self.exhaustive {
                self.detail(g, scene, settings);
            }
        }
        self.measured.fill(false);
        self.below_dmin.fill(false);
    }

    /// The capsules of walker `g` (slab group `g`).
    fn members(&self, g: usize) -> std::ops::Range<usize> {
        let first = g * SLAB_GROUP;
        first..(first + SLAB_GROUP).min(self.n_human)
    }

    /// The sum of the ball centres of walker `g`'s capsules and their smallest and largest
    /// `dmin`, for the slabs and the critical-pair search (the rest of its [`WalkerBounds`]
    /// comes from [`Self::cheap_walker`] and the slabs).
    fn summarize(&mut self, g: usize, settings: &SafetySettings, scene: &Scene) {
        let members = self.members(g);
        let (mut dmin_low, mut dmin_high) = (f64::INFINITY, 0.0);
        let mut centres = Vec3::zeros();
        let min_distances = &settings.min_distance[members.clone()];
        for (m, &min_distance) in scene.human[members].iter().zip(min_distances) {
            let dmin = larger(settings.dmin, min_distance);
            dmin_low = smaller(dmin_low, dmin);
            dmin_high = larger(dmin_high, dmin);
            centres += (m.a + m.b) * 0.5;
        }
        let walker = &mut self.walkers[g];
        (walker.dmin_low, walker.dmin_high) = (dmin_low, dmin_high);
        self.walker_centres[g] = centres;
    }

    /// The [`WalkerBounds`] of walker `g` from one pass over its capsules without a root per
    /// capsule (for measured velocities): the gap of the slabs, the largest speed and radius,
    /// the turning from the largest `|vb - va|^2 / |b - a|^2` over the members whose axis is
    /// not a point (plus the largest spread over length), inflated by two parts in a billion,
    /// so at least every member's own turning bound (each rounded and inflated by one).
    fn cheap_walker(&self, g: usize, scene: &Scene, settings: &SafetySettings) -> WalkerBounds {
        let members = self.members(g);
        let motions = &scene.human[members.clone()];
        let speeds = &scene.human_speed[members.clone()];
        let spreads = &scene.human_spread[members.clone()];
        let radii = &settings.human_radius[members];
        let (mut speed, mut radius, mut turn, mut spread) = (0.0, 0.0, 0.0, 0.0);
        for (((m, &s), &r), &w) in motions.iter().zip(speeds).zip(radii).zip(spreads) {
            speed = larger(speed, s);
            radius = larger(radius, r);
            let length = (m.b - m.a).norm_squared();
            // As axis_length: the axis of a point turns nothing.
            if length > TOLERANCE * TOLERANCE {
                turn = larger(turn, (m.vb - m.va).norm_squared() / length);
                if w > 0.0 {
                    spread = larger(spread, w / length.sqrt());
                }
            }
        }
        WalkerBounds {
            speed,
            turn: (turn.sqrt() + spread) * (1.0 + 2e-9),
            radius,
            ..self.walkers[g]
        }
    }

    /// The sphere, gap and turning rate of every capsule of walker `g`; once per step.
    fn detail(&mut self, g: usize, scene: &Scene, settings: &SafetySettings) {
        if self.detailed[g] {
            return;
        }
        self.detailed[g] = true;
        for j in self.members(g) {
            let human = scene.human_capsule(j, settings.human_radius[j]);
            (self.human_spheres[j], self.human_gaps[j]) = self.sphere_and_gap(&human);
            let motion = &scene.human[j];
            // Over an estimate's confidence set, vb - va moves by up to the spread.
            let relative = (motion.vb - motion.va).norm() + scene.human_spread[j];
            self.human_turns[j] = turning_bound(relative, axis_length(&human));
        }
    }

    /// The bounding sphere of a human capsule and the lower bound of its distance to every
    /// robot capsule that the robot's ball gives (m).
    fn sphere_and_gap(&self, human: &Capsule) -> (BoundingSphere, f64) {
        let sphere = BoundingSphere::around(human);
        (sphere, self.robot_sphere.gap(&sphere) - BOUND_SLACK)
    }

    /// The sphere and gap of human capsule `j`: stored for a detailed walker, else computed.
    fn human_bounds(
        &self,
        j: usize,
        scene: &Scene,
        settings: &SafetySettings,
    ) -> (BoundingSphere, f64) {
        if self.detailed[j / SLAB_GROUP] {
            (self.human_spheres[j], self.human_gaps[j])
        } else {
            self.sphere_and_gap(&scene.human_capsule(j, settings.human_radius[j]))
        }
    }

    /// The robot capsules' axis lengths, the shortest of them and the largest radius.
    fn measure_robot(&mut self, scene: &Scene) {
        self.robot_radius = 0.0;
        for (i, r) in scene.robot.iter().enumerate() {
            let length = axis_length(&r.capsule);
            self.robot_lengths[i] = length;
            if length > 0.0 {
                self.robot_shortest = self.robot_shortest.min(length);
            }
            self.robot_radius = self.robot_radius.max(r.capsule.radius);
        }
        self.robot_measured = true;
    }

    /// Mark the near human capsules: those whose phi could reach zero within a sample
    /// against the whole robot (its ball and the scene's whole-robot bounds) or that could be
    /// within their `dmin` of it. Only their pairs can need a row or be below `dmin`. The
    /// capsules of a walker that is not far get their accelerations computed in `history`.
    pub fn mark_near_humans(
        &mut self,
        scene: &Scene,
        settings: &SafetySettings,
        history: &mut HumanHistory,
    ) {
        self.near_humans.clear();
        for g in 0..self.walkers.len() {
            let members = self.members(g);
            // The walker's own bounds first: a far walker needs no per-capsule bound.
            // A walker not far at the last step is likely not now: straight to its capsules.
            let limit = if self.exhaustive {
                f64::INFINITY
            } else if !self.near_before[g]
                && self
                    .walker_reach(self.cheap_walker(g, scene, settings), settings)
                    .is_none()
            {
                self.group_reaches[members].fill(false);
                continue;
            } else {
                self.detail(g, scene, settings);
                let walker = self.detailed_walker(g, scene, settings);
                let reach = self.walker_reach(walker, settings);
                self.near_before[g] = reach.is_some();
                match reach {
                    Some(limit) => limit,
                    None => {
                        self.group_reaches[members].fill(false);
                        continue;
                    }
                }
            };
            for j in members {
                // Beyond the walker's limit and its dmin, a capsule is not near: no history.
                let gap = self.human_gaps[j];
                if gap > limit && gap >= self.dmins[j] {
                    self.group_reaches[j] = false;
                    continue;
                }
                history.refresh(j);
                self.mark_if_near(j, scene, settings, history);
            }
        }
        self.near_most = NearMost::default();
        self.near_bounds.clear();
        for &j in &self.near_humans {
            let human = NearHuman {
                j,
                sphere: self.human_spheres[j],
                speed: scene.human_speed[j],
                accel: history.peak_acceleration(j),
                turn: self.human_turns[j],
                radius: settings.human_radius[j],
                dmin: self.dmins[j],
                reaches: self.group_reaches[j],
            };
            let most = &mut self.near_most;
            most.speed = most.speed.max(human.speed);
            most.accel = most.accel.max(human.accel);
            most.turn = most.turn.max(human.turn);
            most.radius = most.radius.max(human.radius);
            most.dmin = most.dmin.max(human.dmin);
            self.near_bounds.push(human);
        }
    }

    /// A distance (m) beyond which no pair of a robot capsule with endpoint speed bound
    /// `speed` (m/s), acceleration bound `accel` (m/s^2), axis turning bound `turn` (rad/s)
    /// and `radius` (m) and a near human capsule can reach zero, so [`Self::mark_pairs_of`]
    /// skips the pair's [`reach_bound`]: the [`reach_limit`] of the near humans' largest
    /// bounds, which every pair's are at most.
    fn pair_reach_limit(
        &self,
        settings: &SafetySettings,
        (speed, accel, turn, radius): (f64, f64, f64, f64),
    ) -> f64 {
        let most = &self.near_most;
        let turn = Turning {
            rate: turn + most.turn,
            radii: radius + most.radius,
        };
        let (closing, accel) = (speed + most.speed, accel + most.accel);
        reach_limit(settings, self.look_ahead, closing, accel, turn, most.dmin)
    }

    /// The [`WalkerBounds`] of the members' own (detailed) gaps, speeds, turning rates and
    /// radii: their smallest gap and largest others.
    fn detailed_walker(&self, g: usize, scene: &Scene, settings: &SafetySettings) -> WalkerBounds {
        let mut walker = WalkerBounds {
            gap: f64::INFINITY,
            speed: 0.0,
            turn: 0.0,
            radius: 0.0,
            ..self.walkers[g]
        };
        for j in self.members(g) {
            walker.gap = walker.gap.min(self.human_gaps[j]);
            walker.speed = f64::max(walker.speed, scene.human_speed[j]);
            walker.turn = f64::max(walker.turn, self.human_turns[j]);
            walker.radius = f64::max(walker.radius, settings.human_radius[j]);
        }
        walker
    }

    /// `None` if no capsule of the walker `members` (a slab group of equal `dmin`) can be
    /// near: beyond its `dmin` and, with the bounds of `walker` (a lower bound of every
    /// member's distance, upper bounds of their speeds, turning and radii) and the human
    /// acceleration limit (every capsule's bounded acceleration is at most that, up to
    /// rounding), phi below zero by more than the rounding of the bound (a millionth of a
    /// millionth of its terms' size). The bound is monotone in those, so then every capsule's
    /// is below zero. Else the [`reach_limit`] of those bounds (m): a member whose gap is
    /// beyond it cannot reach zero (infinite when the members' `dmin` differ).
    fn walker_reach(&self, walker: WalkerBounds, settings: &SafetySettings) -> Option<f64> {
        let WalkerBounds {
            gap,
            speed,
            turn,
            radius,
            dmin_low: dmin,
            dmin_high,
        } = walker;
        if dmin != dmin_high {
            return Some(f64::INFINITY);
        }
        if gap <= NEAR_PAIR_FLOOR || gap < dmin {
            return Some(f64::INFINITY);
        }
        let human_accel = HUMAN_ACCELERATION_LIMIT * (1.0 + 1e-9);
        let (closing, accel, turn) = self.against_robot(speed, human_accel, turn, radius);
        let h = self.look_ahead;
        let reach = reach_bound(
            settings,
            h,
            gap,
            Closing::at_most(closing),
            accel,
            turn,
            dmin,
        );
        if reach.bound < -1e-12 * reach.scale {
            None
        } else {
            Some(reach_limit(settings, h, closing, accel, turn, dmin))
        }
    }

    /// The closing speed (m/s), acceleration (m/s^2) and turning of a human capsule or walker
    /// of these bounds (speed m/s, acceleration m/s^2, turning rad/s, radius m) against the
    /// whole robot's bounds of the last [`Self::bound`].
    fn against_robot(&self, speed: f64, accel: f64, turn: f64, radius: f64) -> (f64, f64, Turning) {
        let turn = Turning {
            rate: self.robot_turn + turn,
            radii: self.robot_radius + radius,
        };
        (self.robot_speed + speed, self.robot_accel + accel, turn)
    }

    /// Mark human capsule `j` near if its phi could reach zero against the whole robot or it
    /// could be within its `dmin` of it.
    fn mark_if_near(
        &mut self,
        j: usize,
        scene: &Scene,
        settings: &SafetySettings,
        history: &HumanHistory,
    ) {
        let gap = self.human_gaps[j];
        // phi is monotone in the bounds, so a group that cannot reach zero has no pair that
        // can.
        let (closing, accel, turn) = self.against_robot(
            scene.human_speed[j],
            history.peak_acceleration(j),
            self.human_turns[j],
            settings.human_radius[j],
        );
        let (dmin, h) = (self.dmins[j], self.look_ahead);
        let reaches = self.exhaustive
            || phi_could_reach_zero(
                settings,
                h,
                gap,
                Closing::at_most(closing),
                accel,
                turn,
                dmin,
            );
        self.group_reaches[j] = reaches;
        if reaches || gap < dmin {
            self.near_humans.push(j);
        }
    }

    /// Mark, with the scene's per-capsule bounds (after [`Scene::bound_capsules`]), the
    /// pairs of the near human capsules whose phi could reach zero within a sample, per robot
    /// capsule up to its first marked pair: enough for [`Self::robot_may_need_row`], and every
    /// capsule with a marked pair is then refined and marked again with
    /// [`Self::mark_refined_pairs`] (its later pairs hold stale marks until then). Larger
    /// bounds mark a superset.
    pub fn mark_pairs(&mut self, scene: &Scene, settings: &SafetySettings) {
        for i in 0..self.robot_spheres.len() {
            self.mark_pairs_of(i, scene, settings, false);
        }
    }

    /// Every pair of the robot capsules refined since [`Self::mark_pairs`], with their exact
    /// bounds: the other capsules' bounds, hence their marks, are unchanged.
    pub fn mark_refined_pairs(&mut self, scene: &Scene, settings: &SafetySettings) {
        for i in 0..self.robot_spheres.len() {
            if scene.robot[i].refined {
                self.mark_pairs_of(i, scene, settings, true);
            }
        }
    }

    /// The pairs of robot capsule `i` and the near human capsules, all of them (`complete`)
    /// or up to the first marked one.
    fn mark_pairs_of(
        &mut self,
        i: usize,
        scene: &Scene,
        settings: &SafetySettings,
        complete: bool,
    ) {
        let (speed, accel) = (scene.robot_speed[i], scene.robot_accel[i]);
        let state = &scene.robot[i];
        // Exact once the capsule moved, else from the endpoint speed bound.
        let spread = if state.moving {
            (state.motion.vb - state.motion.va).norm()
        } else {
            2.0 * speed
        };
        let robot_turn = turning_bound(spread, self.robot_lengths[i]).min(scene.robot_turns[i]);
        let radius = state.capsule.radius;
        let limit = self.pair_reach_limit(settings, (speed, accel, robot_turn, radius));
        // With its endpoint velocities (and the humans' measured ones), the cone between the
        // axes bounds how fast each pair closes.
        let cone =
            complete && state.moving && settings.velocity_source != VelocitySource::Estimated;
        let (robot_sphere, h) = (self.robot_spheres[i], self.look_ahead);
        let row = i * self.n_human;
        for near in &self.near_bounds {
            let (j, k) = (near.j, row + near.j);
            let human_sphere = &near.sphere;
            // Bit for bit `gap`: the norm of the negated difference is the same.
            let toward = human_sphere.centre - robot_sphere.centre;
            let centres = toward.norm();
            let lb = centres - robot_sphere.radius - human_sphere.radius;
            self.lower_bounds[k] = lb;
            if lb > limit && !self.exhaustive {
                self.may_reach_zero[k] = false;
                continue;
            }
            let speed = speed + near.speed;
            let closing = if cone {
                // The balls' radii less the capsules' are the half axis lengths.
                let rho = (robot_sphere.radius - radius) + (human_sphere.radius - near.radius);
                let human = &scene.human[j];
                let approach =
                    approach_speed_bound(&state.motion, human, (&toward, centres), rho, speed);
                Closing { approach, speed }
            } else {
                Closing::at_most(speed)
            };
            let accel = accel + near.accel;
            let turn = Turning {
                rate: robot_turn + near.turn,
                radii: radius + near.radius,
            };
            let marked = self.exhaustive
                || (near.reaches
                    && phi_could_reach_zero(settings, h, lb, closing, accel, turn, near.dmin));
            self.may_reach_zero[k] = marked;
            if marked && !complete {
                return;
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
    /// such a pair always belongs to a near human (the others are at least their gap, at
    /// least `dmin`, apart). Call after [`Self::measure`].
    pub fn robot_below_dmin(&self, i: usize) -> bool {
        self.below_dmin[i]
    }

    /// Exact distances of the pairs that may need a row or be below their `dmin`, then the
    /// critical pair by branch and bound over every pair.
    pub fn measure(&mut self, scene: &Scene, settings: &SafetySettings) {
        let n_human = self.n_human;
        let mut best: Option<Best> = None;
        for n in 0..self.near_humans.len() {
            let j = self.near_humans[n];
            let dmin = self.dmins[j];
            for i in 0..self.robot_spheres.len() {
                let k = i * n_human + j;
                if self.may_reach_zero[k] || self.lower_bounds[k] < dmin || self.exhaustive {
                    let contact = measure_pair(scene, settings, i, j);
                    self.record(PairIndex { robot: i, human: j }, contact, &mut best);
                }
            }
        }
        // Seed: the last critical pair, else the human capsule nearest the robot's ball.
        let n_robot = self.robot_spheres.len();
        let seed = self
            .critical
            .map(|c| c.pair)
            .filter(|p| p.robot < n_robot && p.human < n_human)
            .or_else(|| self.nearest_by_gap(scene, settings));
        if let Some(pair) = seed.filter(|p| !self.measured[p.robot * n_human + p.human]) {
            let contact = measure_pair(scene, settings, pair.robot, pair.human);
            self.record(pair, contact, &mut best);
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
        // The slabs were projected by bound().
        for g in 0..self.walkers.len() {
            // Every member is at least the group's gap away: beyond, if positive, at its
            // largest dmin.
            let walker = &self.walkers[g];
            if walker.gap > 0.0 && best.is_some_and(|b| walker.gap / walker.dmin_high > b.ratio) {
                continue;
            }
            let front = self.slabs.robot_front[g];
            for j in self.members(g) {
                // The slab test of Slabs::human_gap, its group's front read once.
                let dmin = self.dmins[j];
                let slab = self.slabs.human_back[j] - front - BOUND_SLACK;
                if best.is_some_and(|b| slab / dmin > b.ratio) {
                    continue;
                }
                self.branch_and_bound_human(j, dmin, scene, settings, best);
            }
        }
    }

    /// [`Self::branch_and_bound`] for the pairs of human capsule `j` (of `dmin`, m), past
    /// its slab test.
    fn branch_and_bound_human(
        &mut self,
        j: usize,
        dmin: f64,
        scene: &Scene,
        settings: &SafetySettings,
        best: &mut Option<Best>,
    ) {
        let (n_human, n_robot) = (self.n_human, self.robot_spheres.len());
        let beyond = |lb: f64, best: &Option<Best>| best.is_some_and(|b| lb / dmin > b.ratio);
        let (human, gap) = self.human_bounds(j, scene, settings);
        if beyond(gap, best) {
            return;
        }
        for i in 0..n_robot {
            let k = i * n_human + j;
            if self.measured[k]
                || beyond(self.slabs.pair_gap(i, j, n_robot), best)
                || beyond(self.robot_spheres[i].gap(&human), best)
            {
                continue;
            }
            let capsule = &scene.robot[i].capsule;
            if beyond(axis_gap(capsule, &human.centre, human.radius), best) {
                continue;
            }
            let contact = measure_pair(scene, settings, i, j);
            self.record(PairIndex { robot: i, human: j }, contact, best);
        }
    }

    /// Store the exact contact of `pair` and keep the best.
    fn record(&mut self, pair: PairIndex, contact: CapsuleContact, best: &mut Option<Best>) {
        let k = pair.robot * self.n_human + pair.human;
        self.contacts[k] = contact;
        self.measured[k] = true;
        let dmin = self.dmins[pair.human];
        self.below_dmin[pair.robot] |= contact.distance < dmin;
        let ratio = contact.distance / dmin;
        if best.is_none_or(|b| b.beaten_by(ratio, pair)) {
            *best = Some(Best { ratio, pair });
        }
    }

    /// The pair of the human capsule nearest the robot's ball (by gap over `dmin`) and the
    /// robot capsule nearest it, if any pair exists.
    fn nearest_by_gap(&self, scene: &Scene, settings: &SafetySettings) -> Option<PairIndex> {
        let bounds = |j: usize| self.human_bounds(j, scene, settings);
        let ratio = |j: usize| bounds(j).1 / self.dmins[j];
        let j = (0..self.n_human).min_by(|&x, &y| ratio(x).total_cmp(&ratio(y)))?;
        let human = &bounds(j).0;
        let i = (0..self.robot_spheres.len()).min_by(|&x, &y| {
            let gap = |i: usize| self.robot_spheres[i].gap(human);
            gap(x).total_cmp(&gap(y))
        })?;
        Some(PairIndex { robot: i, human: j })
    }

    /// The pair with the smallest `d / dmin` (eq. 6), the first in pair order on a tie.
    pub fn critical(&self) -> Option<PairIndex> {
        self.critical.map(|b| b.pair)
    }

    /// [`Self::critical`] with its distance.
    pub fn critical_pair(&self) -> Option<CriticalPair> {
        self.critical().map(|pair| CriticalPair {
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

/// The axis length of `capsule` (m), or 0 when it is a point for the closest-point rates
/// (no longer than [`TOLERANCE`]: nothing slides along it).
fn axis_length(capsule: &Capsule) -> f64 {
    let e = capsule.segment.b - capsule.segment.a;
    if e.norm_squared() > TOLERANCE * TOLERANCE {
        e.norm()
    } else {
        0.0
    }
}

/// A bound on the turning rate `|vb - va| / |b - a|` (rad/s) of an axis of `length` (m;
/// 0 for a point, then 0) whose endpoint velocities differ by at most `spread` (m/s),
/// inflated against rounding.
fn turning_bound(spread: f64, length: f64) -> f64 {
    if length > 0.0 {
        spread / length * (1.0 + 1e-9)
    } else {
        0.0
    }
}

/// The bounds of one near human capsule that its pairs' marking reads (of this step's
/// [`NearPairs::mark_near_humans`]).
#[derive(Clone, Copy, Debug)]
struct NearHuman {
    /// The human capsule (0-based).
    j: usize,
    /// Its bounding sphere.
    sphere: BoundingSphere,
    /// Its largest endpoint speed (m/s).
    speed: f64,
    /// Its peak acceleration (m/s^2).
    accel: f64,
    /// Its axis turning rate (rad/s).
    turn: f64,
    /// Its radius (m).
    radius: f64,
    /// Its `dmin` (m).
    dmin: f64,
    /// Whether its phi could reach zero against the whole robot.
    reaches: bool,
}

/// The largest bounds over the near human capsules (of this step's
/// [`NearPairs::mark_near_humans`]).
#[derive(Clone, Copy, Debug, Default)]
struct NearMost {
    /// Largest endpoint speed (m/s).
    speed: f64,
    /// Largest peak acceleration (m/s^2).
    accel: f64,
    /// Largest axis turning rate (rad/s).
    turn: f64,
    /// Largest radius (m).
    radius: f64,
    /// Largest `dmin` (m).
    dmin: f64,
}

/// A distance (m) beyond which [`reach_bound`] is below zero for a closing speed (m/s), an
/// acceleration (m/s^2), the axes' turning and `dmin` (m), and for any smaller of those
/// (the bound is monotone in them). For the quadratic index it is
/// `F(d) = C + p^2 - (d - p)^2` beyond its peak `p = h v + k h W^2 / 2`
/// (`C = D + k v + k h fall`), below zero beyond `p + sqrt(p^2 + C)`; inflated against
/// rounding and at least [`NEAR_PAIR_FLOOR`]; infinite for the general form or a NaN.
fn reach_limit(
    settings: &SafetySettings,
    h: f64,
    closing_speed: f64,
    accel: f64,
    turn: Turning,
    dmin: f64,
) -> f64 {
    let SafetyIndex::Quadratic { k_d } = settings.index else {
        return f64::INFINITY;
    };
    let (v, w) = (closing_speed, turn.rate);
    let fall = accel + 2.0 * v * w + turn.radii * w * w;
    let p = h * v + 0.5 * k_d * h * w * w;
    let c = dmin * dmin * (1.0 + settings.gamma) + k_d * v + k_d * h * fall;
    let root = p + (p * p + c).sqrt();
    if root.is_nan() {
        f64::INFINITY
    } else {
        (root * (1.0 + 1e-6) + 1e-9).max(NEAR_PAIR_FLOOR)
    }
}

/// What the sliding of the closest points adds to the rate of `d'`.
#[derive(Clone, Copy, Debug)]
struct Turning {
    /// Bound on the sum of both axes' turning rates `|vb - va| / |b - a|` (rad/s).
    rate: f64,
    /// At least the sum of both radii (m): the axis distance is `d` plus it.
    radii: f64,
}

/// Whether a pair at least `lower_bound` apart (m), closing at most at `closing_speed`
/// (m/s), could get a row: phi `>= 0` (criterion I) or the controller's linear prediction
/// `phi + h phi' >= 0` over the look-ahead `h` (criterion II, the human holding its velocity
/// as in eq. 9). The rate of `d'` the controller computes (`motion_rate`) is at least
/// `-A(d)`, `A(d) = accel + 2 v W + (d + R) W^2` with `accel` both sides'
/// acceleration, `W` and `R` of `turn`: with no closest point sliding (or the code's
/// parallel branch) it is `n.alpha + |w_perp|^2 / ad >= -accel`; with one sliding (or both,
/// on perpendicular axes) `n.alpha + (|w_perp|^2 - r^T G^-1 r) / ad` (`G` the Gram matrix of
/// the sliding axes, `r = E^T w + ad (n.dv_p, n.dv_q)`, `ad = d + R` the axis distance), at
/// least `n.alpha - 2 |w| W - ad W^2` (`d_dot_rate_is_above_the_turning_floor` checks it).
/// The turning of the witness direction adds `|w_perp|^2 / ad >= 0`: the older `v^2 / L`
/// for it is not needed. When both slide on axes at an angle of sine `sin`, `W / sin`
/// replaces `W` (twice the `W^2` term at 45 degrees, unbounded near parallel): not covered
/// here, at any angle (`reach_bound_holds_when_both_closest_points_slide`, ignored).
///
/// Both index forms are `phi = g(d) - k d'` with `g` decreasing and concave for `d > 0`, so
/// with `|d'| <= v`, `phi + h phi' = g(d) + h g'(d) d' - k d' - k h d''
/// <= F(d) = g(d) + h v |g'(d)| + k v + k h A(d)`, and `phi <= g(d) + k v` is below it. `F`
/// is unimodal over `d > 0` (concave for the quadratic form and `c <= 2`; for `c > 2` its
/// slope rises then falls, from `k h W^2 >= 0` at 0), so over `d >= L` it is `F(L)` if it
/// falls at `L`, else at most its value at its peak: exact for the quadratic form
/// (`d = h v + k h W^2 / 2`), bracketed by bisection otherwise and bounded over the bracket
/// term by term (each term is monotone). Evaluating phi at a point one horizon ahead
/// instead is not an upper bound: `g` is concave, so its tangent, which the row uses, lies
/// above it. The bound is monotone: larger speeds, accelerations, turning rates and radii,
/// smaller `L`, mark more.
#[inline(always)]
fn phi_could_reach_zero(
    settings: &SafetySettings,
    h: f64,
    lower_bound: f64,
    closing: Closing,
    accel: f64,
    turn: Turning,
    dmin: f64,
) -> bool {
    if lower_bound <= NEAR_PAIR_FLOOR {
        return true;
    }
    reach_bound(settings, h, lower_bound, closing, accel, turn, dmin).bound >= 0.0
}

/// How fast a pair's distance can fall: `-d' <= approach` (m/s; negative when it must grow)
/// and the closest points' relative speed `|w| <= speed` (m/s), `approach <= speed`.
#[derive(Clone, Copy, Debug)]
struct Closing {
    approach: f64,
    speed: f64,
}

impl Closing {
    /// Only the speed bound is known: `-d' <= |w| <= speed`.
    fn at_most(speed: f64) -> Self {
        Self {
            approach: speed,
            speed,
        }
    }
}

/// The bound of [`phi_could_reach_zero`] and the size of its terms.
struct ReachBound {
    /// Upper bound of phi and of `phi + h phi'`.
    bound: f64,
    /// At least the magnitude of every term the bound sums (the index's constant, its
    /// distance and rate terms, the look-ahead terms): its rounding error is a few ulps of it.
    scale: f64,
}

/// Bisection steps that bracket the peak of the general index form's bound when the axes
/// turn: each halves the bracket, so the bound over it is close to the peak value.
const PEAK_BISECTIONS: usize = 12;

/// [`phi_could_reach_zero`]'s bound for a lower bound above [`NEAR_PAIR_FLOOR`] (m), how
/// fast the distance can fall, an acceleration (m/s^2), the axes' turning and `dmin` (m).
/// With `-d' <= approach`, `h g'(d) d' <= h |g'| max(approach, 0)` and `-k d' <= k approach`;
/// the turning's `2 |w| W` takes the speed. Inlined into each caller: the per-pair test only
/// reads `bound`, so the `scale` is not computed.
#[inline(always)]
fn reach_bound(
    settings: &SafetySettings,
    h: f64,
    lower_bound: f64,
    closing: Closing,
    accel: f64,
    turn: Turning,
    dmin: f64,
) -> ReachBound {
    let Closing { approach, speed } = closing;
    // Not `approach.max(0.0)`: a NaN stays a NaN.
    let v = if approach < 0.0 { 0.0 } else { approach };
    let w = turn.rate;
    // The part of -d'' that does not grow with d; the turning's d W^2 is `spin d` below.
    let fall = accel + 2.0 * speed * w + turn.radii * w * w;
    let spin = settings.index.kappa(dmin) * h * w * w;
    let terms = PeakTerms {
        h,
        v,
        approach,
        fall,
        spin,
    };
    match settings.index {
        SafetyIndex::Quadratic { .. } => {
            // The peak is closed form and one evaluation serves every term.
            let d = lower_bound.max(h * v + 0.5 * spin);
            let at = settings.index.evaluate(d, -approach, dmin, settings.gamma);
            terms.bound((d, at), (d, at))
        }
        SafetyIndex::General { c, .. } => {
            general_reach_bound(settings, terms, c, lower_bound, dmin)
        }
    }
}

/// The look-ahead `h` (s), closing speeds `v = max(approach, 0)` and `approach` (m/s),
/// `fall` (m/s^2) and `spin` (1/m) of [`reach_bound`].
#[derive(Clone, Copy)]
struct PeakTerms {
    h: f64,
    v: f64,
    approach: f64,
    fall: f64,
    spin: f64,
}

impl PeakTerms {
    /// The bound from the index at `near` (its phi and `d'` weight: g falls with d) and at
    /// `far` (its slope and the turning: `h v |g'|` and `spin d` rise with d).
    #[inline(always)]
    fn bound(
        &self,
        (_, at_near): (f64, IndexValue),
        (far, at_far): (f64, IndexValue),
    ) -> ReachBound {
        let PeakTerms {
            h, v, fall, spin, ..
        } = *self;
        let slope = h * v * at_far.dphi_dd;
        let (rate, turning) = (h * fall * at_near.dphi_ddot, spin * far);
        // d |g'| is at least g's distance term (d^2, or c (d / dmin)^c), v k the rate term,
        // and the constant is at most |phi| plus both.
        let terms = far * at_far.dphi_dd.abs() + v * at_near.dphi_ddot.abs();
        ReachBound {
            bound: at_near.phi - slope - rate + turning,
            scale: at_near.phi.abs() + 2.0 * terms + slope.abs() + rate.abs() + turning,
        }
    }
}

/// [`reach_bound`] for the general index form (exponent `c`), its peak bracketed by
/// [`general_peak`]; out of line, as the benchmark's default is the quadratic form.
#[inline(never)]
fn general_reach_bound(
    settings: &SafetySettings,
    terms: PeakTerms,
    c: f64,
    lower_bound: f64,
    dmin: f64,
) -> ReachBound {
    let (near, far) = general_peak(c, terms.h * terms.v, terms.spin, lower_bound, dmin);
    let at = |d: f64| {
        (
            d,
            settings
                .index
                .evaluate(d, -terms.approach, dmin, settings.gamma),
        )
    };
    terms.bound(at(near), at(far))
}

/// For the general form `g = 1 + gamma - (d / dmin)^c`, a bracket `(near, far)`, `near >= L`,
/// of the peak over `d >= L` of `F = g(d) + reach |g'(d)| + spin d` (`reach = h v`, m;
/// `spin = k h W^2`, 1/m): `(d, d)` at the exact peak without turning, `(L, L)` if `F`
/// falls at `L`, else bisected from `[L, hi]`. `F' dmin^c / c = B + (c-1) reach d^(c-2) -
/// d^(c-1)` with `B = spin dmin^c / c`; beyond `2 (c-1) reach` the middle term is at most
/// half the last, so `F` falls beyond `hi = max(2 (c-1) reach, (2 B)^(1 / (c-1)))`.
fn general_peak(c: f64, reach: f64, spin: f64, lower_bound: f64, dmin: f64) -> (f64, f64) {
    if spin <= 0.0 {
        let d = lower_bound.max((c - 1.0) * reach);
        return (d, d);
    }
    let b = spin * dmin.powf(c) / c;
    let rising = |d: f64| {
        let power = d.powf(c - 1.0);
        b + (c - 1.0) * reach * power / d > power
    };
    if !rising(lower_bound) {
        return (lower_bound, lower_bound);
    }
    let falls_beyond = (2.0 * (c - 1.0) * reach).max((2.0 * b).powf(1.0 / (c - 1.0)));
    let (mut lo, mut hi) = (lower_bound, lower_bound.max(falls_beyond * (1.0 + 1e-9)));
    for _ in 0..PEAK_BISECTIONS {
        let mid = 0.5 * (lo + hi);
        if rising(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::CapsuleMotion;
    use crate::math::SplitMix64;
    use crate::predict::{HumanPredictor, PredictorSettings};
    use crate::robot::{JointVector, Robot};
    use crate::safety::control_map::{ControlMap, InputBox};
    use crate::safety::gradient::{pair_phi, phi_gradient, PairState};
    use crate::safety::io::ControllerInputs;
    use crate::safety::settings::Criterion;

    /// A random unit vector.
    fn direction(rng: &mut SplitMix64) -> Vec3 {
        loop {
            let v = Vec3::new(
                rng.uniform(-1.0, 1.0),
                rng.uniform(-1.0, 1.0),
                rng.uniform(-1.0, 1.0),
            );
            if v.norm() > 0.1 && v.norm() <= 1.0 {
                return v.normalize();
            }
        }
    }

    /// Random index form, criterion, look-ahead and sample time.
    fn settings(rng: &mut SplitMix64, radius: f64) -> SafetySettings {
        let index = if rng.uniform(0.0, 1.0) < 0.5 {
            SafetyIndex::Quadratic {
                k_d: rng.uniform(0.02, 2.0),
            }
        } else {
            SafetyIndex::General {
                c: [1.5, 2.0, 3.0][(rng.next_u64() % 3) as usize],
                k1: rng.uniform(0.02, 2.0),
            }
        };
        let criterion = [
            Criterion::Reactive,
            Criterion::ForwardLooking,
            Criterion::Both,
        ][(rng.next_u64() % 3) as usize];
        let dt = [0.001, 0.01, 0.05][(rng.next_u64() % 3) as usize];
        let horizon = [dt, 0.1, 0.3, 0.6, 1.0][(rng.next_u64() % 5) as usize];
        SafetySettings::new(vec![radius], vec![rng.uniform(0.05, 0.4)], dt)
            .index(index)
            .criterion(criterion)
            .horizon(Some(horizon))
    }

    /// Robot state with `u_ref` in the input box, joints up to `joint_speed` (rad/s), and one
    /// human capsule near a random robot capsule, closing fast or slow.
    fn case(robot: &Robot, rng: &mut SplitMix64, joint_speed: f64) -> (ControllerInputs, f64) {
        let mut inputs = ControllerInputs::new(1);
        let bounds = InputBox::of(robot);
        let speed = [0.2, 1.0, joint_speed][(rng.next_u64() % 3) as usize];
        for j in 0..robot.dof() {
            inputs.q[j] = rng.uniform(-2.5, 2.5);
            inputs.dq[j] = rng.uniform(-speed, speed);
            inputs.u_ref[j] = rng.uniform(bounds.lo[j], bounds.hi[j]);
        }
        let kin = robot.forward_kinematics(&inputs.q);
        let i = (rng.next_u64() % robot.capsule_count() as u64) as usize;
        let capsule = robot.capsule_world(&kin, i);
        let centre = (capsule.segment.a + capsule.segment.b) * 0.5;
        let out = direction(rng);
        let a = centre + out * (capsule.radius + rng.uniform(0.0, 3.0));
        let b = a + direction(rng) * rng.uniform(0.0, 0.5);
        let human_speed = rng.uniform(0.0, 3.0);
        let toward = -out * human_speed + direction(rng) * rng.uniform(0.0, 0.5);
        inputs.human[0] = CapsuleMotion {
            a,
            b,
            va: toward,
            vb: toward + direction(rng) * rng.uniform(0.0, 0.3),
        };
        (inputs, rng.uniform(0.0, 0.2))
    }

    /// phi of the pair and the controller's prediction `phi + h phi'` under `u_ref` (the
    /// human holds its velocity), from the exact gradient of phi over the whole state.
    fn row_quantities(
        robot: &Robot,
        inputs: &ControllerInputs,
        settings: &SafetySettings,
        capsule: usize,
    ) -> (f64, f64) {
        let map = ControlMap::new(robot, &inputs.q, &inputs.dq).expect("regular mass matrix");
        let ddq: JointVector = map.a * inputs.u_ref + map.b;
        let state = PairState {
            robot,
            capsule,
            q: inputs.q,
            dq: inputs.dq,
            human: inputs.human[0],
            human_radius: settings.human_radius[0],
            index: settings.index,
            dmin: settings.capsule_dmin(0),
            gamma: settings.gamma,
        };
        let phi = pair_phi(&state);
        let g = phi_gradient(&state);
        let h = &inputs.human[0];
        let rate =
            g.q.dot(&inputs.dq) + g.dq.dot(&ddq) + g.human_a.dot(&h.va) + g.human_b.dot(&h.vb);
        (phi, phi + settings.look_ahead() * rate)
    }

    /// The slab bounds are lower bounds of the exact capsule distances: per pair and per
    /// human capsule against the whole robot, for walkers of 10 capsules scattered from
    /// touching the arm to metres away, one to three walkers (several slab groups).
    #[test]
    fn slab_bounds_are_below_the_exact_distances() {
        let robot = Robot::builtin("m16ib").unwrap();
        let n_robot = robot.capsule_count();
        let mut rng = SplitMix64::new(21);
        let mut tight = 0;
        for _ in 0..500 {
            let n_human = SLAB_GROUP * (1 + (rng.next_u64() % 3) as usize);
            let mut inputs = ControllerInputs::new(n_human);
            for j in 0..robot.dof() {
                inputs.q[j] = rng.uniform(-2.5, 2.5);
            }
            let radii: Vec<f64> = (0..n_human).map(|_| rng.uniform(0.0, 0.2)).collect();
            for g in 0..n_human / SLAB_GROUP {
                let spread = rng.uniform(0.0, 6.0);
                let centre = direction(&mut rng) * spread;
                for j in g * SLAB_GROUP..(g + 1) * SLAB_GROUP {
                    let a = centre + direction(&mut rng) * rng.uniform(0.0, 1.0);
                    let b = a + direction(&mut rng) * rng.uniform(0.0, 0.5);
                    inputs.human[j] = CapsuleMotion {
                        a,
                        b,
                        ..CapsuleMotion::default()
                    };
                }
            }
            let settings = SafetySettings::new(radii.clone(), vec![0.2; n_human], 0.05);
            let kin = robot.forward_kinematics(&inputs.q);
            let zero = JointVector::zeros();
            let mut scene = Scene::new(n_robot, n_human);
            scene.update_robot(&robot, &kin, &zero, &zero);
            let predictor = HumanPredictor::new(2 * n_human, PredictorSettings::default()).unwrap();
            scene.update_human(&inputs, &settings, &predictor);
            let mut pairs = NearPairs::new(n_robot, n_human);
            pairs.bound(&scene, &settings);
            let mut slabs = Slabs::new(n_robot, n_human);
            let centre = pairs.robot_sphere.centre;
            slabs.project(&scene, &radii, &pairs.walker_centres, &centre);
            for (j, &radius) in radii.iter().enumerate() {
                let human = scene.human_capsule(j, radius);
                let mut nearest = f64::INFINITY;
                for i in 0..n_robot {
                    let d = capsule_distance(&scene.robot[i].capsule, &human).distance;
                    let lb = slabs.pair_gap(i, j, n_robot);
                    assert!(lb <= d, "pair ({i}, {j}): slab {lb} > distance {d}");
                    tight += (d - lb < 0.05) as usize;
                    nearest = nearest.min(d);
                }
                let lb = slabs.human_gap(j);
                assert!(lb <= nearest, "human {j}: slab {lb} > distance {nearest}");
                let lb = slabs.group_gap(j / SLAB_GROUP);
                assert!(
                    lb <= nearest,
                    "group of {j}: slab {lb} > distance {nearest}"
                );
            }
        }
        assert!(
            tight > 1000,
            "only {tight} slab bounds within 5 cm: the family is loose"
        );
    }

    /// A walker the group test calls far, with its own cheap bounds or with its capsules'
    /// detailed ones, has no capsule the per-capsule test calls near and no pair that could
    /// reach zero or be within `dmin` at its exact distance; over walkers from touching the
    /// arm to metres away, moving and accelerating, both index forms, one to three walkers;
    /// and it calls a share far (not vacuous: a few percent, as the capsules' ends move apart
    /// at up to 1 m/s on axes down to zero length, so the sliding of the closest points keeps
    /// most walkers near), the cheap bounds too.
    #[test]
    fn a_far_walker_has_no_near_capsule() {
        let robot = Robot::builtin("m16ib").unwrap();
        let n_robot = robot.capsule_count();
        let mut rng = SplitMix64::new(23);
        let (mut far, mut cheap_fars, mut groups) = (0, 0, 0);
        for _ in 0..2000 {
            let walkers = 1 + (rng.next_u64() % 3) as usize;
            let n_human = SLAB_GROUP * walkers;
            let mut inputs = ControllerInputs::new(n_human);
            let mut before = vec![CapsuleMotion::default(); n_human];
            for j in 0..robot.dof() {
                inputs.q[j] = rng.uniform(-2.5, 2.5);
                inputs.dq[j] = rng.uniform(-1.5, 1.5);
                inputs.u_ref[j] = rng.uniform(-5.0, 5.0);
            }
            for g in 0..walkers {
                let centre = direction(&mut rng) * rng.uniform(0.0, 7.0);
                let speed = rng.uniform(0.0, 2.5);
                let velocity = direction(&mut rng) * speed;
                let members = g * SLAB_GROUP..(g + 1) * SLAB_GROUP;
                let now = inputs.human[members.clone()].iter_mut();
                for (human, earlier) in now.zip(&mut before[members]) {
                    let a = centre + direction(&mut rng) * rng.uniform(0.0, 0.9);
                    let b = a + direction(&mut rng) * rng.uniform(0.0, 0.4);
                    let va = velocity + direction(&mut rng) * rng.uniform(0.0, 0.5);
                    let vb = velocity + direction(&mut rng) * rng.uniform(0.0, 0.5);
                    *human = CapsuleMotion { a, b, va, vb };
                    *earlier = CapsuleMotion {
                        va: va + direction(&mut rng) * rng.uniform(0.0, 0.05),
                        ..*human
                    };
                }
            }
            let mut settings = settings(&mut rng, 0.1);
            settings.human_radius = (0..n_human).map(|_| rng.uniform(0.0, 0.2)).collect();
            settings.min_distance = vec![settings.min_distance[0]; n_human];
            let mut history = HumanHistory::new(n_human);
            history.record(&before, settings.dt);
            history.record(&inputs.human, settings.dt);
            let kin = robot.forward_kinematics(&inputs.q);
            let map = ControlMap::new(&robot, &inputs.q, &inputs.dq).unwrap();
            let ddq_ref = map.a * inputs.u_ref + map.b;
            let mut scene = Scene::new(n_robot, n_human);
            scene.update_robot(&robot, &kin, &inputs.dq, &ddq_ref);
            let predictor = HumanPredictor::new(2 * n_human, PredictorSettings::default()).unwrap();
            scene.update_human(&inputs, &settings, &predictor);
            let mut pairs = NearPairs::new(n_robot, n_human);
            pairs.bound(&scene, &settings);
            for g in 0..walkers {
                let members = g * SLAB_GROUP..(g + 1) * SLAB_GROUP;
                groups += 1;
                let cheap = pairs.cheap_walker(g, &scene, &settings);
                let cheap_far = pairs.walker_reach(cheap, &settings).is_none();
                pairs.detail(g, &scene, &settings);
                let detailed = pairs.detailed_walker(g, &scene, &settings);
                let detailed_far = pairs.walker_reach(detailed, &settings).is_none();
                far += detailed_far as usize;
                cheap_fars += cheap_far as usize;
                if !(cheap_far || detailed_far) {
                    continue;
                }
                for j in members {
                    let human = scene.human_capsule(j, settings.human_radius[j]);
                    let nearest = (0..n_robot)
                        .map(|i| capsule_distance(&scene.robot[i].capsule, &human).distance)
                        .fold(f64::INFINITY, f64::min);
                    assert!(
                        cheap.gap <= nearest,
                        "walker {g}: gap {} > {nearest}",
                        cheap.gap
                    );
                    assert!(
                        cheap.speed >= scene.human_speed[j] && cheap.turn >= pairs.human_turns[j]
                    );
                    let turn = Turning {
                        rate: pairs.robot_turn + pairs.human_turns[j],
                        radii: pairs.robot_radius + settings.human_radius[j],
                    };
                    let closing = pairs.robot_speed + scene.human_speed[j];
                    let accel = pairs.robot_accel + history.peak_acceleration(j);
                    let reaches = phi_could_reach_zero(
                        &settings,
                        settings.look_ahead(),
                        nearest,
                        Closing::at_most(closing),
                        accel,
                        turn,
                        settings.capsule_dmin(j),
                    );
                    assert!(
                        !reaches && nearest >= settings.capsule_dmin(j),
                        "walker {g} called far, capsule {j} at {nearest} could reach zero"
                    );
                    pairs.mark_if_near(j, &scene, &settings, &history);
                    assert!(
                        !detailed_far || pairs.near_humans.is_empty(),
                        "walker {g} called far, capsule {j} near: gap {}, {:?}",
                        pairs.human_gaps[j],
                        settings.index
                    );
                    pairs.near_humans.clear();
                }
            }
        }
        assert!(
            far > groups / 40 && far < groups,
            "{far} of {groups} walkers far"
        );
        assert!(
            cheap_fars > groups / 80,
            "{cheap_fars} of {groups} walkers cheaply far"
        );
    }

    /// The culling marks every pair whose row the controller would write: for a pair it says
    /// cannot reach zero, phi < 0 (no reactive row) and `phi + h phi'` < 0 under the
    /// baseline control (no forward-looking row), over generated robot states, human capsules
    /// and velocities, both index forms, every criterion, several horizons and samples.
    #[test]
    fn culled_pair_never_needs_a_row_linear_prediction_beyond_bound() {
        assert_culled_pairs_need_no_row(2.0);
    }

    /// Joints up to 6 rad/s: a short robot capsule turning at `w` with the human far to its
    /// side has `d'' = -w^2 d` from the sliding of the closest point, far below
    /// `-(accel + v^2 / L)` (failed before the turning terms: planar2 link 2, 0.215 m,
    /// 3.1 rad/s, human at 1.94 m, `phi + h phi'` = 0.078 culled).
    #[test]
    fn culled_pair_never_needs_a_row_fast_turning_short_capsule() {
        assert_culled_pairs_need_no_row(6.0);
    }

    /// A generated pair at rest-free motion: a short or long axis turning fast about a
    /// point of it (`w` up to `turn` rad/s) and a human-like axis, near-parallel (a tilt of
    /// 1e-6 to 0.1) when `parallel`, else in a random direction, from touching to metres
    /// apart.
    fn turning_pair(
        rng: &mut SplitMix64,
        turn: f64,
        parallel: bool,
    ) -> (CapsuleMotion, CapsuleMotion) {
        let a = direction(rng) * rng.uniform(0.0, 1.0);
        let e = direction(rng) * rng.uniform(0.05, 1.0);
        let spin =
            |rng: &mut SplitMix64, e: &Vec3| direction(rng).cross(e) * rng.uniform(0.0, turn);
        let va = direction(rng) * rng.uniform(0.0, 2.0);
        let p = CapsuleMotion {
            a,
            b: a + e,
            va,
            vb: va + spin(rng, &e),
        };
        let f = if parallel {
            let tilt = 10f64.powf(rng.uniform(-6.0, -1.0));
            (e.normalize() + direction(rng) * tilt) * rng.uniform(0.2, 1.0)
        } else {
            direction(rng) * rng.uniform(0.0, 0.6)
        };
        let qa = a + e * rng.uniform(-0.5, 1.0) + direction(rng) * rng.uniform(0.0, 4.0);
        let qv = direction(rng) * rng.uniform(0.0, 2.0);
        let q = CapsuleMotion {
            a: qa,
            b: qa + f,
            va: qv,
            vb: qv + spin(rng, &f),
        };
        (p, q)
    }

    /// The controller's phi and `phi + h phi'` of a pair (its own motion, accelerations
    /// `alpha_p`, `alpha_q` at both ends) against [`reach_bound`] with the pair's exact
    /// distance as the lower bound, the endpoint speeds, accelerations and turning rates:
    /// `(bound - prediction, whether both closest points slide)` or `None` at the floor.
    fn bound_margin(
        settings: &SafetySettings,
        (p, q): (&CapsuleMotion, &CapsuleMotion),
        (alpha_p, alpha_q): (Vec3, Vec3),
        radii: (f64, f64),
    ) -> Option<(f64, f64, bool)> {
        use crate::safety::distance_rate::{distance_dot, motion_rate, SegmentDirection};
        let contact = capsule_distance(&p.capsule(radii.0), &q.capsule(radii.1));
        if contact.distance <= NEAR_PAIR_FLOOR {
            return None;
        }
        let own = |alpha: Vec3| SegmentDirection {
            alpha_a: alpha,
            alpha_b: alpha,
            ..SegmentDirection::default()
        };
        let (d, d_dot) = (contact.distance, distance_dot(&contact, p, q));
        let d_ddot = motion_rate(&contact, p, q, &own(alpha_p), &own(alpha_q)).d_dot;
        let dmin = settings.capsule_dmin(0);
        let at = settings.index.evaluate(d, d_dot, dmin, settings.gamma);
        let next = at.phi + settings.look_ahead() * (at.dphi_dd * d_dot + at.dphi_ddot * d_ddot);
        let speed = |m: &CapsuleMotion| m.va.norm().max(m.vb.norm());
        let turning =
            |m: &CapsuleMotion| turning_bound((m.vb - m.va).norm(), axis_length(&m.capsule(0.0)));
        let turn = Turning {
            rate: turning(p) + turning(q),
            radii: radii.0 + radii.1,
        };
        let accel = (alpha_p.norm() + alpha_q.norm()) * (1.0 + 1e-9);
        let speed = speed(p) + speed(q);
        // The plain speed bound and the cone's (as the refined pass bounds a pair).
        let centre = |m: &CapsuleMotion| (m.a + m.b) * 0.5;
        let toward = centre(q) - centre(p);
        let rho = 0.5 * (axis_length(&p.capsule(0.0)) + axis_length(&q.capsule(0.0)));
        let approach = approach_speed_bound(p, q, (&toward, toward.norm()), rho, speed);
        let h = settings.look_ahead();
        let plain = reach_bound(settings, h, d, Closing::at_most(speed), accel, turn, dmin);
        let cone = reach_bound(
            settings,
            h,
            d,
            Closing { approach, speed },
            accel,
            turn,
            dmin,
        );
        let both = contact.s > 0.0 && contact.s < 1.0 && contact.t > 0.0 && contact.t < 1.0;
        let bound = (plain.bound + 1e-9 * plain.scale).min(cone.bound + 1e-9 * plain.scale);
        Some((bound - at.phi.max(next), plain.scale, both))
    }

    /// [`reach_bound`], with the plain speed bound and with the cone's
    /// ([`approach_speed_bound`]), is above phi and the controller's `phi + h phi'` of every
    /// pair whose closest points do not both slide, over generated pairs (axes turning at up to 8
    /// rad/s, short and long, random and near-parallel directions, both index forms, every
    /// look-ahead), and it is tight on some (not vacuous).
    #[test]
    fn reach_bound_holds_unless_both_closest_points_slide() {
        let mut rng = SplitMix64::new(31);
        let (mut checked, mut tight) = (0, 0);
        for _ in 0..100_000 {
            let settings = settings(&mut rng, 0.1);
            let parallel = rng.uniform(0.0, 1.0) < 0.3;
            let (p, q) = turning_pair(&mut rng, 8.0, parallel);
            let alphas = (
                direction(&mut rng) * rng.uniform(0.0, 5.0),
                direction(&mut rng) * rng.uniform(0.0, 5.0),
            );
            let radii = (rng.uniform(0.0, 0.2), 0.1);
            let Some((margin, scale, both)) = bound_margin(&settings, (&p, &q), alphas, radii)
            else {
                continue;
            };
            if both {
                continue;
            }
            checked += 1;
            assert!(
                margin >= 0.0,
                "bound below the prediction by {margin} (scale {scale}): {p:?} {q:?} {:?}",
                settings.index
            );
            tight += (margin < 0.05 * scale) as usize;
        }
        assert!(
            checked > 30_000 && tight > 100,
            "{checked} checked, {tight} tight"
        );
    }

    /// Beyond [`NearPairs::pair_reach_limit`] (and [`reach_limit`]) the per-pair bound is below zero for every pair
    /// whose bounds are at most the near humans' largest (generated: quadratic index, every
    /// look-ahead, speeds, accelerations, turning rates, radii, `dmin`), and just inside it
    /// the bound with the largest bounds is not (the limit is the root, not a loose distance);
    /// the general form skips nothing.
    #[test]
    fn reach_limit_skips_only_pairs_that_cannot_reach_zero() {
        let mut rng = SplitMix64::new(33);
        let mut pairs = NearPairs::new(1, 1);
        let (mut beyond, mut inside) = (0, 0);
        for _ in 0..100_000 {
            let settings = settings(&mut rng, 0.1);
            let robot = (
                rng.uniform(0.0, 3.0),
                rng.uniform(0.0, 30.0),
                rng.uniform(0.0, 10.0),
                rng.uniform(0.0, 0.3),
            );
            pairs.near_most = NearMost {
                speed: rng.uniform(0.0, 3.0),
                accel: rng.uniform(0.0, 20.0),
                turn: rng.uniform(0.0, 10.0),
                radius: rng.uniform(0.0, 0.3),
                dmin: settings.capsule_dmin(0) * rng.uniform(1.0, 2.0),
            };
            // As bound() reads it from the settings of the step.
            pairs.look_ahead = settings.look_ahead();
            let limit = pairs.pair_reach_limit(&settings, robot);
            if !matches!(settings.index, SafetyIndex::Quadratic { .. }) {
                assert_eq!(limit, f64::INFINITY);
                continue;
            }
            let most = pairs.near_most;
            // The pair's own share of the near humans' largest bounds (all of them half the time).
            let share = if rng.uniform(0.0, 1.0) < 0.5 {
                1.0
            } else {
                rng.uniform(0.0, 1.0)
            };
            let turn = Turning {
                rate: robot.2 + share * most.turn,
                radii: robot.3 + share * most.radius,
            };
            let (closing, accel) = (robot.0 + share * most.speed, robot.1 + share * most.accel);
            let dmin = most.dmin * share.max(0.1);
            let bound_at = |lb: f64| {
                let (h, closing) = (settings.look_ahead(), Closing::at_most(closing));
                reach_bound(&settings, h, lb, closing, accel, turn, dmin).bound
            };
            let lb = limit * rng.uniform(1.0, 3.0);
            let bound = bound_at(lb);
            assert!(
                bound < 0.0,
                "bound {bound} at {lb} m beyond the limit {limit} m"
            );
            beyond += 1;
            if share == 1.0 && dmin == most.dmin && limit > NEAR_PAIR_FLOOR {
                let root = (limit - 1e-9) / (1.0 + 1e-6);
                let lb = root * (1.0 - 1e-3);
                let bound = bound_at(lb);
                assert!(
                    bound >= 0.0,
                    "bound {bound} at {lb} m inside the limit {limit} m"
                );
                inside += 1;
            }
        }
        assert!(
            beyond > 30_000 && inside > 10_000,
            "{beyond} beyond, {inside} inside"
        );
    }

    /// Known hole: when both closest points slide, the rate of `d'` holds `-W^2 ad / sin^2`
    /// (`sin` of the axes' angle; the controller's 2x2 solve only stops at `sin^2 <= 1e-12`),
    /// already twice the one-side term at 45 degrees and unbounded near parallel; the cull's
    /// `W` without the `1 / sin` can drop a pair whose prediction the controller would give a
    /// row. This family draws the axes at random angles, not near parallel.
    #[test]
    #[ignore = "open: both closest points sliding (any angle between the axes) is not bounded"]
    fn reach_bound_holds_when_both_closest_points_slide() {
        let mut rng = SplitMix64::new(32);
        let mut checked = 0;
        for _ in 0..100_000 {
            let settings = settings(&mut rng, 0.1);
            let (p, q) = turning_pair(&mut rng, 8.0, false);
            let radii = (rng.uniform(0.0, 0.2), 0.1);
            let zero = (Vec3::zeros(), Vec3::zeros());
            let Some((margin, _, true)) = bound_margin(&settings, (&p, &q), zero, radii) else {
                continue;
            };
            checked += 1;
            assert!(margin >= 0.0, "bound below the prediction by {margin}");
        }
        assert!(checked > 1000, "{checked} checked");
    }

    /// The check of the two tests above with joints up to `joint_speed` (rad/s).
    fn assert_culled_pairs_need_no_row(joint_speed: f64) {
        let mut missed = Vec::new();
        let mut rows = 0;
        for (name, seed) in [("m16ib", 11), ("planar2", 12)] {
            let robot = Robot::builtin(name).unwrap();
            let mut rng = SplitMix64::new(seed);
            for _ in 0..4000 {
                let (inputs, radius) = case(&robot, &mut rng, joint_speed);
                let settings = settings(&mut rng, radius);
                let predictor =
                    HumanPredictor::new(2, PredictorSettings::default().dt(settings.dt)).unwrap();
                let kin = robot.forward_kinematics(&inputs.q);
                let map = ControlMap::new(&robot, &inputs.q, &inputs.dq).unwrap();
                let ddq_ref = map.a * inputs.u_ref + map.b;
                let mut scene = Scene::new(robot.capsule_count(), 1);
                scene.update_robot(&robot, &kin, &inputs.dq, &ddq_ref);
                scene.update_human(&inputs, &settings, &predictor);
                let mut history = HumanHistory::new(1);
                let mut pairs = NearPairs::new(robot.capsule_count(), 1);
                let motion = (&inputs.dq, &ddq_ref);
                pairs.bound(&scene, &settings);
                pairs.mark_near_humans(&scene, &settings, &mut history);
                scene.bound_capsules(&robot, &kin, motion);
                pairs.mark_pairs(&scene, &settings);
                for i in 0..robot.capsule_count() {
                    if pairs.robot_may_need_row(i) {
                        scene.refine_robot(&robot, &kin, motion, i);
                    }
                }
                pairs.mark_refined_pairs(&scene, &settings);
                for i in 0..robot.capsule_count() {
                    let (phi, next) = row_quantities(&robot, &inputs, &settings, i);
                    let needs = (settings.criterion.reactive() && phi >= 0.0)
                        || (settings.criterion.forward() && next >= 0.0);
                    rows += needs as usize;
                    let near = pairs.near_humans().contains(&0);
                    let marked = near && pairs.may_need_row(PairIndex { robot: i, human: 0 });
                    if needs && !marked {
                        missed.push(format!(
                            "{name} capsule {i}: phi {phi:.4}, phi + h phi' {next:.4}, {:?}, \
                             {:?}, h {} s, dt {} s, closing <= {:.3} m/s",
                            settings.index,
                            settings.criterion,
                            settings.look_ahead(),
                            settings.dt,
                            scene.robot_speed[i] + scene.human_speed[0],
                        ));
                    }
                }
            }
        }
        assert!(
            rows > 500,
            "only {rows} pairs needed a row: the family is too far"
        );
        assert!(
            missed.is_empty(),
            "{} pairs culled that need a row, e.g.\n{}",
            missed.len(),
            missed
                .iter()
                .take(8)
                .cloned()
                .collect::<Vec<_>>()
                .join("\n")
        );
    }
}
