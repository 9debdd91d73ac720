//! Human endpoint velocities between committed samples and the accelerations they imply.

use serde::{Deserialize, Serialize};

use crate::geometry::{CapsuleMotion, Vec3};

/// Human accelerations estimated from velocity changes are bounded by this (m/s^2): a sprint
/// start, a stumble.
pub(super) const HUMAN_ACCELERATION_LIMIT: f64 = 10.0;

/// Human endpoint velocities at the last two committed samples and the accelerations they
/// imply, computed only for the capsules a step asks for ([`HumanHistory::refresh`]): a far
/// walker's capsules never need theirs.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub(super) struct HumanHistory {
    /// Per capsule, the velocities of `a` and `b` at the last sample (m/s), as bit patterns so a
    /// saved state restores exactly.
    velocity: Vec<[u64; 6]>,
    /// Per capsule, the velocities at the sample before (m/s), bit patterns.
    previous: Vec<[u64; 6]>,
    /// The time between those two samples (s), bit pattern.
    interval: u64,
    /// Whether `previous` holds a sample (before the second sample, no acceleration).
    accelerating: bool,
    /// Whether `velocity` holds a sample yet.
    started: bool,
    /// Derived (not saved): per capsule, its accelerations and their larger norm, valid where
    /// `fresh`.
    #[serde(skip)]
    derived: Vec<([Vec3; 2], f64)>,
    /// Per capsule, whether `derived` holds this sample's values.
    #[serde(skip)]
    fresh: Vec<bool>,
}

/// Equal histories hold the same samples (the derived values follow from them).
impl PartialEq for HumanHistory {
    fn eq(&self, other: &Self) -> bool {
        (&self.velocity, &self.previous, self.interval)
            == (&other.velocity, &other.previous, other.interval)
            && (self.accelerating, self.started) == (other.accelerating, other.started)
    }
}

impl HumanHistory {
    /// An empty history for `n_human` capsules.
    pub fn new(n_human: usize) -> Self {
        Self {
            velocity: vec![[0; 6]; n_human],
            previous: vec![[0; 6]; n_human],
            interval: 0,
            accelerating: false,
            started: false,
            derived: vec![([Vec3::zeros(); 2], 0.0); n_human],
            fresh: vec![false; n_human],
        }
    }

    /// A deserialized history with room for its derived values.
    pub fn restored(mut self) -> Self {
        let n = self.velocity.len();
        self.derived = vec![([Vec3::zeros(); 2], 0.0); n];
        self.fresh = vec![false; n];
        self
    }

    /// How many human capsules this history covers.
    pub fn capsule_count(&self) -> usize {
        self.velocity.len()
    }

    /// Take the velocities of a committed sample (`dt` after the last one, s).
    pub fn record(&mut self, human: &[CapsuleMotion], dt: f64) {
        if self.started {
            std::mem::swap(&mut self.previous, &mut self.velocity);
        }
        for (slot, h) in self.velocity.iter_mut().zip(human) {
            *slot = pack(&[h.va, h.vb]);
        }
        self.accelerating = self.started;
        self.started = true;
        self.interval = dt.to_bits();
        self.fresh.fill(false);
    }

    /// Compute the accelerations of capsule `j` for this sample, once.
    pub fn refresh(&mut self, j: usize) {
        if !self.fresh[j] {
            self.derived[j] = self.compute(j);
            self.fresh[j] = true;
        }
    }

    /// The accelerations of capsule `j` and their larger norm: the change of its endpoint
    /// velocities over the last sample, bounded by what a human can do. Below the limit the
    /// bounded acceleration is the raw one, so its norm is the one already taken.
    fn compute(&self, j: usize) -> ([Vec3; 2], f64) {
        if !self.accelerating {
            return ([Vec3::zeros(); 2], 0.0);
        }
        let dt = f64::from_bits(self.interval);
        let bounded = |now: Vec3, before: Vec3| {
            let a = (now - before) / dt;
            let norm = a.norm();
            let bounded = a * (HUMAN_ACCELERATION_LIMIT / norm.max(HUMAN_ACCELERATION_LIMIT));
            let bounded_norm = if norm <= HUMAN_ACCELERATION_LIMIT {
                norm
            } else {
                bounded.norm()
            };
            (bounded, bounded_norm)
        };
        let [now_a, now_b] = unpack(&self.velocity[j]);
        let [before_a, before_b] = unpack(&self.previous[j]);
        let ((a, norm_a), (b, norm_b)) = (bounded(now_a, before_a), bounded(now_b, before_b));
        ([a, b], norm_a.max(norm_b))
    }

    /// Largest endpoint acceleration of human capsule `j` (m/s^2).
    pub fn peak_acceleration(&self, j: usize) -> f64 {
        if self.fresh[j] {
            self.derived[j].1
        } else {
            self.compute(j).1
        }
    }

    /// Accelerations of the endpoints of human capsule `j` (m/s^2).
    pub fn acceleration(&self, j: usize) -> [Vec3; 2] {
        if self.fresh[j] {
            self.derived[j].0
        } else {
            self.compute(j).0
        }
    }
}

/// The bit patterns of two 3-vectors, `a` then `b`.
fn pack(v: &[Vec3; 2]) -> [u64; 6] {
    std::array::from_fn(|k| v[k / 3][k % 3].to_bits())
}

/// The two 3-vectors of [`pack`]'s bit patterns.
fn unpack(bits: &[u64; 6]) -> [Vec3; 2] {
    [0, 1].map(|e| {
        Vec3::new(
            f64::from_bits(bits[3 * e]),
            f64::from_bits(bits[3 * e + 1]),
            f64::from_bits(bits[3 * e + 2]),
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::SplitMix64;

    /// The kept peak is the larger norm of the stored accelerations, bit for bit, below and
    /// beyond the human limit, and a serialized history restores it.
    #[test]
    fn kept_peak_is_the_norm_of_the_stored_accelerations() {
        let mut rng = SplitMix64::new(41);
        let mut history = HumanHistory::new(4);
        let mut limited = 0;
        for _ in 0..500 {
            let speed = [0.01, 0.5, 3.0][(rng.next_u64() % 3) as usize];
            let mut v = || {
                Vec3::new(
                    rng.uniform(-speed, speed),
                    rng.uniform(-speed, speed),
                    rng.uniform(-speed, speed),
                )
            };
            let human: Vec<CapsuleMotion> = (0..4)
                .map(|_| CapsuleMotion {
                    va: v(),
                    vb: v(),
                    ..CapsuleMotion::default()
                })
                .collect();
            history.record(&human, 0.05);
            for j in 0..4 {
                let [a, b] = history.acceleration(j);
                let want = a.norm().max(b.norm());
                assert_eq!(history.peak_acceleration(j).to_bits(), want.to_bits());
                limited += (want >= 0.999 * HUMAN_ACCELERATION_LIMIT) as usize;
            }
            let bytes = serde_json::to_vec(&history).unwrap();
            let restored = serde_json::from_slice::<HumanHistory>(&bytes)
                .unwrap()
                .restored();
            assert_eq!(restored, history);
        }
        assert!(limited > 100, "only {limited} capsules at the limit");
    }
}
