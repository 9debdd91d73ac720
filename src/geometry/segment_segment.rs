//! Closest points between two segments.

use super::{Segment, Vec3};

/// Closest points of two segments: `p = s1.point_at(s)`, `q = s2.point_at(t)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SegmentClosest {
    /// Parameter of the closest point on the first segment, in [0, 1].
    pub s: f64,
    /// Parameter of the closest point on the second segment, in [0, 1].
    pub t: f64,
    /// Closest point on the first segment (m).
    pub p: Vec3,
    /// Closest point on the second segment (m).
    pub q: Vec3,
    /// `|q - p|` (m).
    pub distance: f64,
}

/// Closest points between two segments (exact, robust for parallel and zero-length segments).
pub fn segment_closest_points(s1: &Segment, s2: &Segment) -> SegmentClosest {
    let _ = (s1, s2);
    todo!("geometry helper")
}
