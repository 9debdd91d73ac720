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
        let bounded = |now: Vec3, before: Vec3| {
            let a = (now - before) / dt;
            a * (HUMAN_ACCELERATION_LIMIT / a.norm().max(HUMAN_ACCELERATION_LIMIT))
        };
        for (j, h) in human.iter().enumerate() {
            let now = [h.va, h.vb];
            let accel = if self.started {
                let [before_a, before_b] = unpack(&self.velocity[j]);
                [bounded(h.va, before_a), bounded(h.vb, before_b)]
            } else {
                [Vec3::zeros(); 2]
            };
            self.velocity[j] = pack(&now);
            self.acceleration[j] = pack(&accel);
            self.peak[j] = peak_of(&accel);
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
