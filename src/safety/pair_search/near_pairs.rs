//! The pair search's state: per pair its contact and marks, per capsule and walker the
//! bounds of this step, and the bounds every later part of the search reads.

use crate::geometry::{capsule_distance, Ball, Capsule, CapsuleContact, Vec3};

use super::super::human_history::HumanHistory;
use super::super::settings::SafetySettings;
use super::reach::{axis_length, turning_bound};
use super::scene::Scene;
use super::slabs::{larger, smaller, Slabs, SLAB_GROUP};
use super::PairCulling;

/// A robot/human capsule pair by 0-based indices.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(in crate::safety) struct PairIndex {
    /// Robot capsule.
    pub robot: usize,
    /// Human capsule.
    pub human: usize,
}

/// Which pairs need their exact distance and which may need a constraint row, and the
/// critical pair. Work is hierarchical: a human capsule far from the ball around the whole
/// robot costs one ball test; the critical pair is found by branch and bound (the last
/// critical pair first), so a pair gets its exact distance only if its bounds say it could
/// be the closest, could get a row (phi or `phi + h phi'` could be `>= 0`), or could be below
/// its `dmin`.
pub(in crate::safety) struct NearPairs {
    /// Human capsules.
    pub(super) n_human: usize,
    /// Which pairs are measured and may need a row.
    pub(super) culling: PairCulling,
    /// Per pair (robot-major), the contact; valid where `measured`.
    pub(super) contacts: Vec<CapsuleContact>,
    /// Per pair, whether `contacts` holds its exact contact of this step.
    pub(super) measured: Vec<bool>,
    /// Per human capsule, its `dmin` plus its braking reach
    /// ([`SafetySettings::braking_reach`] of the robot's speed-limit bound and the capsule's
    /// speed) (m): a pair closer than this may need a no-approach row, so it is measured.
    pub(super) row_reach: Vec<f64>,
    /// Per robot capsule, whether a pair of it measured this step is within its
    /// `row_reach` (its capsule then needs its bias accelerations).
    pub(super) in_row_reach: Vec<bool>,
    /// Per pair of a near human capsule, the bounding-sphere lower bound of its distance (m).
    pub(super) lower_bounds: Vec<f64>,
    /// Per pair of a near human capsule, whether its phi or `phi + h phi'` could be `>= 0`:
    /// only these can meet the criterion, so only these get a constraint row (and a rate).
    pub(super) may_reach_zero: Vec<bool>,
    /// Per robot capsule, its bounding sphere.
    pub(super) robot_spheres: Vec<Ball>,
    /// The ball around every robot capsule.
    pub(super) robot_sphere: Ball,
    /// Bound on the speed of every robot capsule endpoint (m/s).
    pub(super) robot_speed: f64,
    /// Bound on the acceleration of every robot capsule endpoint (m/s^2).
    pub(super) robot_accel: f64,
    /// Bound on the speed of every robot capsule endpoint at the speed limits (m/s).
    pub(super) robot_speed_limit: f64,
    /// Per robot capsule, its axis length (m; 0 for a point, see [`axis_length`]).
    pub(super) robot_lengths: Vec<f64>,
    /// The shortest robot capsule axis that is not a point (m; infinite if none).
    pub(super) robot_shortest: f64,
    /// Whether `robot_lengths`, `robot_shortest` and `robot_radius` are known: the robot's
    /// capsules are rigid, so they are measured at the first [`Self::bound`] (later world
    /// lengths agree to rounding, far inside the turning bound's inflation).
    pub(super) robot_measured: bool,
    /// Bound on the turning rate of every robot capsule axis that a closest point can slide
    /// along (rad/s): twice the endpoint speed bound over the shortest such axis, or the
    /// scene's joint-speed bound if smaller.
    pub(super) robot_turn: f64,
    /// The largest robot capsule radius (m).
    pub(super) robot_radius: f64,
    /// Per human capsule, the turning rate `|vb - va| / |b - a|` of its axis (rad/s; 0 for a
    /// point, along which nothing slides); this step's only for a `detailed` walker.
    pub(super) human_turns: Vec<f64>,
    /// Per human capsule, its bounding sphere; this step's only for a `detailed` walker.
    pub(super) human_spheres: Vec<Ball>,
    /// Per human capsule, a lower bound of its distance to every robot capsule (m); this
    /// step's only for a `detailed` walker.
    pub(super) human_gaps: Vec<f64>,
    /// Per walker (slab group), the bounds over its capsules.
    pub(super) walkers: Vec<WalkerBounds>,
    /// Per walker, the sum of its capsules' ball centres (m): the slabs' direction.
    pub(super) walker_centres: Vec<Vec3>,
    /// Per walker, whether this step computed its capsules' spheres, gaps and turning rates
    /// ([`Self::detail`]): only a walker its bounds do not prove far needs them.
    pub(super) detailed: Vec<bool>,
    /// Per walker, whether its detailed bounds did not prove it far at its last test: it
    /// then skips the cheap test (which costs, and would likely fail, again).
    pub(super) near_before: Vec<bool>,
    /// Slab bounds of the critical-pair search.
    pub(super) slabs: Slabs,
    /// Human capsules some pair of which may need a row or be within its `row_reach`, ascending:
    /// the only ones whose pairs the rows look at.
    pub(super) near_humans: Vec<usize>,
    /// Per human capsule, whether its phi could reach zero against the whole robot (valid
    /// for the near ones).
    pub(super) group_reaches: Vec<bool>,
    /// The largest bounds over the near human capsules, for [`Self::pair_reach_limit`].
    pub(super) near_most: NearMost,
    /// Per human capsule, its `dmin` (m), and the look-ahead of the forward-looking criterion
    /// (s): this step's settings, read once by [`Self::bound`].
    pub(super) dmins: Vec<f64>,
    /// See `dmins`.
    pub(super) look_ahead: f64,
    /// The bounds of each near human capsule, in the order of `near_humans`: the pair loop
    /// of [`Self::mark_pairs_of`] reads them in one place.
    pub(super) near_bounds: Vec<NearHuman>,
    /// The critical pair of this step.
    pub(super) critical: Option<Best>,
}

/// The pair with the smallest `d / dmin` found so far, and that ratio.
#[derive(Clone, Copy, Debug)]
pub(super) struct Best {
    /// `d / dmin` of the pair.
    pub(super) ratio: f64,
    /// The pair.
    pub(super) pair: PairIndex,
}

/// Bounds over the capsules of one walker (a slab group), from one pass over their endpoints
/// and velocities without a root per capsule and the slabs: enough to prove a far walker far
/// ([`NearPairs::walker_reach`]). Its speed, turning and radius are at least each capsule's
/// own; its gap is a lower bound of the distances, like each capsule's gap, but not below it.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct WalkerBounds {
    /// Lower bound of the distance of every member to every robot capsule (m).
    pub(super) gap: f64,
    /// Largest endpoint speed of a member (m/s).
    pub(super) speed: f64,
    /// At least every member's axis turning bound (rad/s).
    pub(super) turn: f64,
    /// Largest member radius (m).
    pub(super) radius: f64,
    /// Smallest member `dmin` (m).
    pub(super) dmin_low: f64,
    /// Largest member `dmin` (m).
    pub(super) dmin_high: f64,
}

impl NearPairs {
    /// Storage for `n_robot` x `n_human` pairs, searched with `culling`.
    pub fn new(n_robot: usize, n_human: usize, culling: PairCulling) -> Self {
        let point = Capsule::sphere(Vec3::zeros(), 0.0);
        let placeholder = capsule_distance(&point, &point);
        let n_pairs = n_robot * n_human;
        Self {
            n_human,
            culling,
            contacts: vec![placeholder; n_pairs],
            measured: vec![false; n_pairs],
            row_reach: vec![0.0; n_human],
            in_row_reach: vec![false; n_robot],
            lower_bounds: vec![0.0; n_pairs],
            may_reach_zero: vec![false; n_pairs],
            robot_spheres: vec![Ball::default(); n_robot],
            robot_sphere: Ball::default(),
            robot_speed: 0.0,
            robot_accel: 0.0,
            robot_speed_limit: 0.0,
            robot_lengths: vec![0.0; n_robot],
            robot_shortest: f64::INFINITY,
            robot_measured: false,
            robot_turn: 0.0,
            robot_radius: 0.0,
            human_turns: vec![0.0; n_human],
            human_spheres: vec![Ball::default(); n_human],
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

    /// Whether every pair is measured and may need a row (the tests' reference): the rows
    /// then skip their pre-tests too, so that the reference builds every pair's terms.
    pub fn exhaustive(&self) -> bool {
        self.culling == PairCulling::Exhaustive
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

    /// The distance (m) within which a pair of human capsule `j` may need a no-approach row
    /// (its `dmin` plus its braking reach, of the last [`Self::bound`]).
    pub fn row_reach(&self, j: usize) -> f64 {
        self.row_reach[j]
    }

    /// Whether robot capsule `i` is in a measured pair within its [`Self::row_reach`] (a
    /// no-approach row may need its bias accelerations). Call after [`Self::measure`].
    pub fn robot_in_row_reach(&self, i: usize) -> bool {
        self.in_row_reach[i]
    }

    /// [`SafetySettings::look_ahead`] of the settings of the last [`Self::bound`] (s).
    pub fn look_ahead(&self) -> f64 {
        self.look_ahead
    }

    /// Bounding spheres of every robot capsule and of the whole robot, and per walker a lower
    /// bound of its distance to the robot and upper bounds of its capsules' speeds and
    /// turning (each capsule's sphere, gap and turning only for a walker that needs them, see
    /// [`Self::detail`]); call before [`Self::mark_near_humans`] or [`Self::mark_every_pair`].
    pub fn bound(&mut self, scene: &Scene, settings: &SafetySettings) {
        if !self.robot_measured {
            self.measure_robot(scene);
        }
        self.robot_speed_limit = scene.robot_speed_limit_bound;
        for (j, dmin) in self.dmins.iter_mut().enumerate() {
            *dmin = settings.capsule_dmin(j);
            let reach = settings.braking_reach(self.robot_speed_limit, scene.human_speed[j]);
            self.row_reach[j] = *dmin + reach;
        }
        self.look_ahead = settings.look_ahead();
        for (sphere, r) in self.robot_spheres.iter_mut().zip(&scene.robot) {
            // Ball::around_capsule, from the segment's ball the scene keeps.
            *sphere = r.segment_ball.grown(r.capsule.radius);
        }
        self.robot_sphere = Ball::enclosing(&self.robot_spheres);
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
        }
        self.measured.fill(false);
        self.in_row_reach.fill(false);
    }

    /// The capsules of walker `g` (slab group `g`).
    pub(super) fn members(&self, g: usize) -> std::ops::Range<usize> {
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

    /// The sphere, gap and turning rate of every capsule of walker `g`; once per step.
    pub(super) fn detail(&mut self, g: usize, scene: &Scene, settings: &SafetySettings) {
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
    fn sphere_and_gap(&self, human: &Capsule) -> (Ball, f64) {
        let sphere = Ball::around_capsule(human);
        (sphere, self.robot_sphere.gap_bound(&sphere))
    }

    /// The sphere and gap of human capsule `j`: stored for a detailed walker, else computed.
    pub(super) fn human_bounds(
        &self,
        j: usize,
        scene: &Scene,
        settings: &SafetySettings,
    ) -> (Ball, f64) {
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

    /// The exhaustive policy's marks, in place of [`Self::mark_near_humans`] and the pair
    /// marking: every walker detailed, every human capsule near (its history refreshed), every
    /// pair measured and given the chance of a row.
    pub(super) fn mark_every_pair(
        &mut self,
        scene: &Scene,
        settings: &SafetySettings,
        history: &mut HumanHistory,
    ) {
        for g in 0..self.walkers.len() {
            self.detail(g, scene, settings);
        }
        self.near_humans.clear();
        for j in 0..self.n_human {
            history.refresh(j);
            self.near_humans.push(j);
        }
        self.may_reach_zero.fill(true);
    }
}

/// The bounds of one near human capsule that its pairs' marking reads (of this step's
/// [`NearPairs::mark_near_humans`]).
#[derive(Clone, Copy, Debug)]
pub(super) struct NearHuman {
    /// The human capsule (0-based).
    pub(super) j: usize,
    /// Its bounding sphere.
    pub(super) sphere: Ball,
    /// Its largest endpoint speed (m/s).
    pub(super) speed: f64,
    /// Its peak acceleration (m/s^2).
    pub(super) accel: f64,
    /// Its axis turning rate (rad/s).
    pub(super) turn: f64,
    /// Its radius (m).
    pub(super) radius: f64,
    /// Its `dmin` (m).
    pub(super) dmin: f64,
    /// Whether its phi could reach zero against the whole robot.
    pub(super) reaches: bool,
}

/// The largest bounds over the near human capsules (of this step's
/// [`NearPairs::mark_near_humans`]).
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct NearMost {
    /// Largest endpoint speed (m/s).
    pub(super) speed: f64,
    /// Largest peak acceleration (m/s^2).
    pub(super) accel: f64,
    /// Largest axis turning rate (rad/s).
    pub(super) turn: f64,
    /// Largest radius (m).
    pub(super) radius: f64,
    /// Largest `dmin` (m).
    pub(super) dmin: f64,
}
