//! Surface distance between two capsules.

use super::{Capsule, Vec3};

/// Distance between two capsules with the witness points and direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CapsuleContact {
    /// Surface distance (m): axis distance minus both radii; negative when they overlap.
    pub distance: f64,
    /// Distance between the two axis segments (m), >= 0.
    pub axis_distance: f64,
    /// Parameter of the closest axis point on the first capsule's segment, in [0, 1].
    pub s: f64,
    /// Parameter of the closest axis point on the second capsule's segment, in [0, 1].
    pub t: f64,
    /// Closest axis point of the first capsule (m).
    pub axis_point1: Vec3,
    /// Closest axis point of the second capsule (m).
    pub axis_point2: Vec3,
    /// Unit witness direction from capsule 1 towards capsule 2; when the axes touch it is a
    /// deterministic unit vector perpendicular to both axes where one exists.
    pub normal: Vec3,
}

/// Surface distance between two capsules with witness points and direction.
pub fn capsule_distance(c1: &Capsule, c2: &Capsule) -> CapsuleContact {
    let _ = (c1, c2);
    todo!("geometry helper")
}
