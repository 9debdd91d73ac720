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
}

impl HumanHistory {
    /// An empty history for `n_human` capsules.
    pub fn new(n_human: usize) -> Self {
        Self {
            velocity: vec![[0; 6]; n_human],
            acceleration: vec![[0; 6]; n_human],
            started: false,
        }
    }

    /// How many human capsules this history covers.
    pub fn capsule_count(&self) -> usize {
        self.velocity.len()
    }

    /// Take the velocities of a committed sample; the acceleration is their change over `dt`,
    /// bounded by what a human can do.
    pub fn record(&mut self, human: &[CapsuleMotion], dt: f64) {
        for (j, h) in human.iter().enumerate() {
            let now = [h.va, h.vb];
            let before = unpack(&self.velocity[j]);
            let accel = if self.started {
                [0, 1].map(|e| {
                    let a = (now[e] - before[e]) / dt;
                    a * (HUMAN_ACCELERATION_LIMIT / a.norm().max(HUMAN_ACCELERATION_LIMIT))
                })
            } else {
                [Vec3::zeros(); 2]
            };
            self.velocity[j] = pack(&now);
            self.acceleration[j] = pack(&accel);
        }
        self.started = true;
    }

    /// Largest endpoint acceleration of human capsule `j` (m/s^2).
    pub fn peak_acceleration(&self, j: usize) -> f64 {
        let [a, b] = self.acceleration(j);
        a.norm().max(b.norm())
    }

    /// Accelerations of the endpoints of human capsule `j` (m/s^2).
    pub fn acceleration(&self, j: usize) -> [Vec3; 2] {
        unpack(&self.acceleration[j])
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
