//! Closest point of a segment to a point.

use super::{is_point, Segment, Vec3};

/// Closest point of a segment to a query point: `q = segment.point_at(t)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointSegmentClosest {
    /// Parameter of the closest point on the segment, in [0, 1].
    pub t: f64,
    /// Closest point on the segment (m).
    pub q: Vec3,
    /// Distance from the query point to `q` (m).
    pub distance: f64,
}

/// Closest point of `segment` to `point` (exact orthogonal projection, clamped to the segment).
///
/// A segment shorter than [`super::TOLERANCE`] is its first endpoint (`t = 0`).
pub fn point_segment_closest(point: &Vec3, segment: &Segment) -> PointSegmentClosest {
    let direction = segment.b - segment.a;
    let length_sq = direction.norm_squared();
    let t = if is_point(length_sq) {
        0.0
    } else {
        projection_parameter(point, &segment.a, &direction, length_sq)
    };
    let q = segment.point_at(t);
    PointSegmentClosest {
        t,
        q,
        distance: (q - point).norm(),
    }
}

/// Parameter in [0, 1] of the projection of `point` on the segment `start + t * direction`,
/// whose squared length `length_sq` (m^2) must be above the point tolerance.
#[inline]
pub(crate) fn projection_parameter(
    point: &Vec3,
    start: &Vec3,
    direction: &Vec3,
    length_sq: f64,
) -> f64 {
    (direction.dot(&(point - start)) / length_sq).clamp(0.0, 1.0)
}
