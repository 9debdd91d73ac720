//! The planar human: one sphere at z = 0 (case A, the planar arm moves in the plane z = 0).

use super::{CapsuleMotion, HumanCapsuleSpec, HumanDescription};
use crate::geometry::Vec3;

/// Default disk radius (m): a hand-sized disk. The authors' SCARA demo used a point; a non-zero
/// radius only makes the clearance more conservative. Against the 0.535 m planar arm it is
/// small enough to pass between the arm and its base.
pub const DISK_DEFAULT_RADIUS: f64 = 0.05;

/// Default minimum distance (m): the `robot.margin` of the authors' SCARA demo.
pub const DISK_DEFAULT_MIN_DISTANCE: f64 = 0.05;

/// Description of the one-sphere human.
pub(super) fn description(radius: f64, min_distance: f64) -> HumanDescription {
    HumanDescription {
        name: "disk".to_string(),
        capsules: vec![HumanCapsuleSpec {
            part: "disk".to_string(),
            radius,
            min_distance,
        }],
    }
}

/// The disk's capsule axis (a point at (x, y, 0), m) moving with velocity (vx, vy, 0) (m/s).
pub fn disk_motion(x: f64, y: f64, vx: f64, vy: f64) -> CapsuleMotion {
    let p = Vec3::new(x, y, 0.0);
    let v = Vec3::new(vx, vy, 0.0);
    CapsuleMotion {
        a: p,
        b: p,
        va: v,
        vb: v,
    }
}
