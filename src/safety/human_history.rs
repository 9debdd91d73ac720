//! Human endpoint velocities between committed samples and the accelerations they imply.

use serde::{Deserialize, Serialize};

use crate::geometry::{CapsuleMotion, Vec3};

/// Human accelerations estimated from velocity changes are bounded by this (m/s^2): a sprint
/// start, a stumble.
const HUMAN_ACCELERATION_LIMIT: f64 = 10.0;

/// Human endpoint velocities at the last committed sample and the accelerations they imply.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(super) struct HumanHistory {
    /// Per capsule, the velocities of `a` and `b` at the last sample (m/s), as bit patterns so a
    /// saved state restores exactly.
    velocity: Vec<[u64; 6]>,
    /// Per capsule, the accelerations of `a` and `b` (m/s^2), bit patterns.
    acceleration: Vec<[u64; 6]>,
    /// Whether `velocity` holds a sample yet.
    started: bool,
    /// Per capsule, [`HumanHistory::peak_acceleration`] of the stored accelerations (m/s^2):
    /// derived, so not saved (rebuilt by [`HumanHistory::restored`]).
    #[serde(skip)]
    peak: Vec<f64>,
}

impl HumanHistory {
    /// An empty history for `n_human` capsules.
    pub fn new(n_human: usize) -> Self {
        Self {
            velocity: vec![[0; 6]; n_human],
            acceleration: vec![[0; 6]; n_human],
            started: false,
            peak: vec![0.0; n_human],
        }
    }

    /// A deserialized history with its derived peaks rebuilt.
    pub fn restored(mut self) -> Self {
        self.peak = (0..self.acceleration.len())
            .map(|j| peak_of(&self.acceleration(j)))
            .collect();
        self
    }

    /// How many human capsules this history covers.
    pub fn capsule_count(&self) -> usize {
        self.velocity.len()
    }

    /// Take the velocities of a committed sample; the acceleration is their change over `dt`,
    /// bounded by what a human can do.
    pub fn record(&mut self, human: &[CapsuleMotion], dt: f64) {
        // The bounded acceleration and its norm: below the limit the scale is exactly 1, so
        // the norm is the one already taken.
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
        for (j, h) in human.iter().enumerate() {
            let now = [h.va, h.vb];
            let (accel, peak) = if self.started {
                let [before_a, before_b] = unpack(&self.velocity[j]);
                let ((a, norm_a), (b, norm_b)) = (bounded(h.va, before_a), bounded(h.vb, before_b));
                ([a, b], norm_a.max(norm_b))
            } else {
                ([Vec3::zeros(); 2], 0.0)
            };
            self.velocity[j] = pack(&now);
            self.acceleration[j] = pack(&accel);
            self.peak[j] = peak;
        }
        self.started = true;
    }

    /// Largest endpoint acceleration of human capsule `j` (m/s^2).
    pub fn peak_acceleration(&self, j: usize) -> f64 {
        self.peak[j]
    }

    /// Accelerations of the endpoints of human capsule `j` (m/s^2).
    pub fn acceleration(&self, j: usize) -> [Vec3; 2] {
        unpack(&self.acceleration[j])
    }
}

/// The larger norm of two endpoint accelerations (m/s^2).
fn peak_of([a, b]: &[Vec3; 2]) -> f64 {
    a.norm().max(b.norm())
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
