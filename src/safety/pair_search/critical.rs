//! The exact distances the search needs and the critical pair (eq. 6) by branch and bound.

use crate::geometry::{capsule_distance, point_segment_closest, Capsule, CapsuleContact, Vec3};

use super::super::settings::SafetySettings;
use super::super::tolerances::BOUND_SLACK;
use super::near_pairs::{Best, NearPairs, PairIndex};
use super::scene::Scene;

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

impl Best {
    /// Whether `(ratio, pair)` comes before this one (smaller ratio, then earlier in pair
    /// order, robot-major: the first minimum of a scan in pair order).
    fn beaten_by(&self, ratio: f64, pair: PairIndex) -> bool {
        let order = |p: PairIndex| (p.robot, p.human);
        ratio < self.ratio || (ratio == self.ratio && order(pair) < order(self.pair))
    }
}

/// A lower bound of the surface distance of `robot` and a human capsule of segment midpoint
/// `centre`, half length plus radius `reach` (m): the distance of that midpoint to the robot's
/// axis, less what both capsules add to it. Tight for the short human capsules.
fn axis_gap(robot: &Capsule, centre: &Vec3, reach: f64) -> f64 {
    point_segment_closest(centre, &robot.segment).distance - reach - robot.radius - BOUND_SLACK
}

/// The ratio of a lower bound to its `dmin` beyond which a pair cannot beat `best`: its ratio,
/// or infinite before the first (nothing is beyond it, as `None` beats nothing).
fn cutoff(best: &Option<Best>) -> f64 {
    best.map_or(f64::INFINITY, |b| b.ratio)
}

impl NearPairs {
    /// Exact distances of the pairs that may need a row or be within their `row_reach`, then the
    /// critical pair by branch and bound over every pair.
    pub fn measure(&mut self, scene: &Scene, settings: &SafetySettings) {
        let n_human = self.n_human;
        let mut best: Option<Best> = None;
        for n in 0..self.near_humans.len() {
            let j = self.near_humans[n];
            let reach = self.row_reach[j];
            for i in 0..self.robot_spheres.len() {
                let k = i * n_human + j;
                if self.may_reach_zero[k] || self.lower_bounds[k] < reach {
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
            if walker.gap > 0.0 && walker.gap / walker.dmin_high > cutoff(best) {
                continue;
            }
            let front = self.slabs.robot_front[g];
            for j in self.members(g) {
                // The slab test of Slabs::human_gap, its group's front read once.
                let dmin = self.dmins[j];
                let slab = self.slabs.human_back[j] - front - BOUND_SLACK;
                if slab / dmin > cutoff(best) {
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
        let mut ratio = cutoff(best);
        let beyond = |lb: f64, ratio: f64| lb / dmin > ratio;
        let (human, gap) = self.human_bounds(j, scene, settings);
        if beyond(gap, ratio) {
            return;
        }
        for i in 0..n_robot {
            let k = i * n_human + j;
            if self.measured[k]
                || beyond(self.slabs.pair_gap(i, j, n_robot), ratio)
                || beyond(self.robot_spheres[i].gap(&human), ratio)
            {
                continue;
            }
            let capsule = &scene.robot[i].capsule;
            if beyond(axis_gap(capsule, &human.centre, human.radius), ratio) {
                continue;
            }
            let contact = measure_pair(scene, settings, i, j);
            self.record(PairIndex { robot: i, human: j }, contact, best);
            ratio = cutoff(best);
        }
    }

    /// Store the exact contact of `pair` and keep the best.
    fn record(&mut self, pair: PairIndex, contact: CapsuleContact, best: &mut Option<Best>) {
        let k = pair.robot * self.n_human + pair.human;
        self.contacts[k] = contact;
        self.measured[k] = true;
        let dmin = self.dmins[pair.human];
        self.in_row_reach[pair.robot] |= contact.distance < self.row_reach[pair.human];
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
