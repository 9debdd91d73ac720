//! Near-pair search: which robot/human capsule pairs need their exact distance and a
//! constraint row, and which pair is critical (eq. 6).

use crate::geometry::{capsule_distance, Capsule, CapsuleContact, Vec3};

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

/// The ball around a capsule: centre (m) and radius (m).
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

    /// A lower bound of the distance between what the two balls hold (m).
    fn gap(&self, other: &Self) -> f64 {
        (self.centre - other.centre).norm() - self.radius - other.radius
    }
}

/// Distances of every pair (exact where the pair may matter) and which pairs are candidates.
pub(super) struct NearPairs {
    n_human: usize,
    /// Per pair (robot-major), the contact; infinite distance where proven far.
    contacts: Vec<CapsuleContact>,
    /// Bounding-sphere lower bounds of the pair distances (m).
    lower_bounds: Vec<f64>,
    /// Pairs that get their exact distance: those within the band of the critical pair (by
    /// ratio or margin) and those whose phi could reach zero within a sample.
    candidate: Vec<bool>,
    /// Pairs whose phi could reach zero within a sample: only these can meet the criterion,
    /// so only these get a constraint row (and their rate).
    may_reach_zero: Vec<bool>,
    /// Flat index of the pair with the smallest bound over its `dmin`, and its contact.
    seed_index: usize,
    seed: CapsuleContact,
}

impl NearPairs {
    /// Storage for `n_robot` x `n_human` pairs.
    pub fn new(n_robot: usize, n_human: usize) -> Self {
        let point = Capsule::sphere(Vec3::zeros(), 0.0);
        let placeholder = capsule_distance(&point, &point);
        Self {
            n_human,
            contacts: vec![placeholder; n_robot * n_human],
            lower_bounds: vec![0.0; n_robot * n_human],
            candidate: vec![false; n_robot * n_human],
            may_reach_zero: vec![false; n_robot * n_human],
            seed_index: 0,
            seed: placeholder,
        }
    }

    /// The contact of `pair` at the last update.
    pub fn contact(&self, pair: PairIndex) -> &CapsuleContact {
        &self.contacts[pair.robot * self.n_human + pair.human]
    }

    /// Whether `pair` could meet the criterion this sample (phi could reach zero), so it may
    /// need a constraint row.
    pub fn may_need_row(&self, pair: PairIndex) -> bool {
        self.may_reach_zero[pair.robot * self.n_human + pair.human]
    }

    /// Bounding-sphere bounds of every pair and the exact distance of the pair most likely to
    /// be critical (the seed of the search); call before [`Self::mark_candidates`].
    pub fn bound(&mut self, scene: &Scene, settings: &SafetySettings) {
        let first = self.update_lower_bounds(scene, settings);
        let (i, j) = (first / self.n_human, first % self.n_human);
        let human = scene.human_capsule(j, settings.human_radius[j]);
        self.seed = capsule_distance(&scene.robot[i].capsule, &human);
        self.seed_index = first;
    }

    /// Mark the candidates with the scene's current acceleration bounds: pairs near the seed
    /// (by ratio or within the band) and pairs whose phi could reach zero within a sample.
    /// Larger bounds mark a superset.
    pub fn mark_candidates(
        &mut self,
        scene: &Scene,
        settings: &SafetySettings,
        history: &HumanHistory,
    ) {
        let n_human = self.n_human;
        let seed_j = self.seed_index % n_human;
        let ratio_bound = self.seed.distance / settings.capsule_dmin(seed_j);
        let margin_bound = self.seed.distance - settings.capsule_dmin(seed_j) + settings.pair_band;
        for k in 0..self.candidate.len() {
            let (i, j) = (k / n_human, k % n_human);
            let dmin = settings.capsule_dmin(j);
            let lb = self.lower_bounds[k];
            let near = lb / dmin <= ratio_bound || lb - dmin <= margin_bound;
            let closing = scene.robot_speed[i] + scene.human_speed[j];
            let accel = scene.robot_accel[i] + history.peak_acceleration(j);
            self.may_reach_zero[k] = phi_could_reach_zero(settings, lb, closing, accel, j);
            self.candidate[k] = near || self.may_reach_zero[k];
        }
    }

    /// Whether some pair of robot capsule `i` may need a constraint row.
    pub fn robot_may_need_row(&self, i: usize) -> bool {
        self.may_reach_zero[i * self.n_human..(i + 1) * self.n_human]
            .iter()
            .any(|&c| c)
    }

    /// Exact distances of the seed and every candidate; the others, proven far by their
    /// bounding spheres, get an infinite distance.
    pub fn measure(&mut self, scene: &Scene, settings: &SafetySettings) {
        let n_human = self.n_human;
        for k in 0..self.contacts.len() {
            self.contacts[k] = if k == self.seed_index {
                self.seed
            } else if self.candidate[k] {
                let (i, j) = (k / n_human, k % n_human);
                let human = scene.human_capsule(j, settings.human_radius[j]);
                capsule_distance(&scene.robot[i].capsule, &human)
            } else {
                CapsuleContact {
                    distance: f64::INFINITY,
                    ..self.seed
                }
            };
        }
    }

    /// Bounding-sphere lower bounds of every pair; returns the pair (flat index) with the
    /// smallest bound over its `dmin`.
    fn update_lower_bounds(&mut self, scene: &Scene, settings: &SafetySettings) -> usize {
        let mut first = (0, f64::INFINITY);
        for (i, r) in scene.robot.iter().enumerate() {
            let robot_sphere = BoundingSphere::around(&r.capsule);
            for j in 0..self.n_human {
                let human = scene.human_capsule(j, settings.human_radius[j]);
                let k = i * self.n_human + j;
                self.lower_bounds[k] = robot_sphere.gap(&BoundingSphere::around(&human));
                let ratio = self.lower_bounds[k] / settings.capsule_dmin(j);
                if ratio < first.1 {
                    first = (k, ratio);
                }
            }
        }
        first.0
    }

    /// The pair with the smallest `d / dmin` (eq. 6).
    pub fn critical(&self, settings: &SafetySettings) -> Option<PairIndex> {
        let mut best: Option<(PairIndex, f64)> = None;
        for (k, c) in self.contacts.iter().enumerate() {
            let j = k % self.n_human;
            let ratio = c.distance / settings.capsule_dmin(j);
            if best.is_none_or(|(_, r)| ratio < r) {
                let pair = PairIndex {
                    robot: k / self.n_human,
                    human: j,
                };
                best = Some((pair, ratio));
            }
        }
        best.map(|(pair, _)| pair)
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
