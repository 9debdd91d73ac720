//! A moving capsule axis: the one motion type of robot and human capsules.

use serde::{Deserialize, Serialize};

use super::{Capsule, Vec3};

/// A moving capsule axis: segment endpoints (m) and their velocities (m/s), world frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CapsuleMotion {
    /// First endpoint (m).
    pub a: Vec3,
    /// Second endpoint (m).
    pub b: Vec3,
    /// Velocity of `a` (m/s).
    pub va: Vec3,
    /// Velocity of `b` (m/s).
    pub vb: Vec3,
}

impl CapsuleMotion {
    /// The capsule of this axis with the given radius (m).
    pub fn capsule(&self, radius: f64) -> Capsule {
        Capsule::new(self.a, self.b, radius)
    }

    /// Velocity of the material point at parameter `s` (m/s); rigid segments move affinely.
    pub fn velocity_at(&self, s: f64) -> Vec3 {
        self.va * (1.0 - s) + self.vb * s
    }
}
