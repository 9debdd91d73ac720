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
    /// Pairs that get a constraint row if they meet the criterion: those within the band of the
    /// critical pair and those whose phi could reach zero within a sample.
    candidate: Vec<bool>,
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
        }
    }

    /// The contact of `pair` at the last update.
    pub fn contact(&self, pair: PairIndex) -> &CapsuleContact {
        &self.contacts[pair.robot * self.n_human + pair.human]
    }

    /// Whether `pair` is a candidate for a constraint row.
    pub fn is_candidate(&self, pair: PairIndex) -> bool {
        self.candidate[pair.robot * self.n_human + pair.human]
    }

    /// Exact distances of every pair that can be critical or within the band; the others, proven
    /// far by their bounding spheres, get an infinite distance.
    pub fn update(&mut self, scene: &Scene, settings: &SafetySettings, history: &HumanHistory) {
        let n_human = self.n_human;
        let human_capsule = |j: usize| scene.human_capsule(j, settings.human_radius[j]);
        let first = self.update_lower_bounds(scene, settings);
        let exact = |k: usize| {
            let (i, j) = (k / n_human, k % n_human);
            capsule_distance(&scene.robot[i].capsule, &human_capsule(j))
        };
        let seed = exact(first);
        let seed_j = first % n_human;
        let ratio_bound = seed.distance / settings.capsule_dmin(seed_j);
        let margin_bound = seed.distance - settings.capsule_dmin(seed_j) + settings.pair_band;
        for k in 0..self.contacts.len() {
            let (i, j) = (k / n_human, k % n_human);
            let dmin = settings.capsule_dmin(j);
            let lb = self.lower_bounds[k];
            let near = lb / dmin <= ratio_bound || lb - dmin <= margin_bound;
            let closing = scene.robot_speed[i] + scene.human_speed[j];
            let accel = scene.robot_accel[i] + history.peak_acceleration(j);
            self.candidate[k] = near || phi_could_reach_zero(settings, lb, closing, accel, j);
            self.contacts[k] = if k == first {
                seed
            } else if self.candidate[k] {
                exact(k)
            } else {
                CapsuleContact {
                    distance: f64::INFINITY,
                    ..seed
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
