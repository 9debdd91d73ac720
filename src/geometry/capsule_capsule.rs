//! Surface distance between two capsules.

use super::{are_parallel, is_point, segment_closest_points, Capsule, Segment};
use super::{Vec3, TOLERANCE};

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
///
/// `normal = (axis_point2 - axis_point1) / axis_distance` when `axis_distance >= TOLERANCE`.
/// When the axes touch (`axis_distance < TOLERANCE`) the direction is undefined and a
/// deterministic unit vector is returned instead: `d1 x d2` normalised (`d1`, `d2` the axis
/// directions `b - a`) if both axes are proper segments and not parallel; otherwise a fixed
/// perpendicular of the first proper axis (see [`unit_perpendicular`]); `+z` when both are points.
pub fn capsule_distance(c1: &Capsule, c2: &Capsule) -> CapsuleContact {
    let closest = segment_closest_points(&c1.segment, &c2.segment);
    let normal = if closest.distance >= TOLERANCE {
        (closest.q - closest.p) / closest.distance
    } else {
        touching_normal(&c1.segment, &c2.segment)
    };
    CapsuleContact {
        distance: closest.distance - c1.radius - c2.radius,
        axis_distance: closest.distance,
        s: closest.s,
        t: closest.t,
        axis_point1: closest.p,
        axis_point2: closest.q,
        normal,
    }
}

/// Deterministic unit normal for two axes that touch (see [`capsule_distance`]).
fn touching_normal(s1: &Segment, s2: &Segment) -> Vec3 {
    let d1 = s1.b - s1.a;
    let d2 = s2.b - s2.a;
    let len1_sq = d1.norm_squared();
    let len2_sq = d2.norm_squared();
    match (is_point(len1_sq), is_point(len2_sq)) {
        (true, true) => Vec3::z(),
        (true, false) => unit_perpendicular(&d2),
        (false, true) => unit_perpendicular(&d1),
        (false, false) => {
            let n = d1.cross(&d2);
            let n_sq = n.norm_squared();
            if are_parallel(n_sq, len1_sq, len2_sq) {
                unit_perpendicular(&d1)
            } else {
                n / n_sq.sqrt()
            }
        }
    }
}

/// Fixed unit vector perpendicular to the non-zero `direction`: `direction x e_k` normalised,
/// with `e_k` the basis axis of the smallest `|direction_k|` (lowest index on ties).
pub fn unit_perpendicular(direction: &Vec3) -> Vec3 {
    let abs = direction.abs();
    let axis = if abs.x <= abs.y && abs.x <= abs.z {
        Vec3::x()
    } else if abs.y <= abs.z {
        Vec3::y()
    } else {
        Vec3::z()
    };
    direction.cross(&axis).normalize()
}
