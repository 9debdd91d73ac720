//! Closest points between two segments.
//!
//! Clamp-and-reproject (Ericson, "Real-Time Collision Detection", §5.1.9): the closest point of
//! the infinite lines fixes `s`, clamped to [0, 1]; `t` is the exact projection of that point on
//! segment 2; if `t` has to be clamped, `s` is re-projected from the clamped point. The line
//! parameter is computed geometrically, as the crossing of line 1 with the plane that contains
//! line 2 and the common perpendicular `n = d1 x d2`, not from `a e - b^2` (which cancels
//! catastrophically near parallel and makes the distance jump there). Rounding in `n` only tilts
//! that plane about line 2: the crossing slides along line 1, but the distance error is second
//! order in the tilt (or the slide is clamped to the segment, where the error is second order in
//! `length * sin(angle)`), so it stays at the level of rounding the input (~1e-16 m per metre)
//! all the way down to parallel. Below the parallel tolerance every `s` on the overlap is
//! optimal: `s = 0` is picked and the same reprojection makes the distance exact; the switch
//! costs at most `TOLERANCE * length` (m), so the distance is continuous through parallel.

use super::point_segment::projection_parameter;
use super::{are_parallel, is_point, Segment, Vec3};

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
///
/// A segment shorter than [`super::TOLERANCE`] is its first endpoint (parameter 0). When many
/// pairs are closest (parallel overlap) the search starts from `s = 0` and reprojects, so the
/// same input always gives the same pair.
pub fn segment_closest_points(s1: &Segment, s2: &Segment) -> SegmentClosest {
    let dirs = Directions::of(s1, s2);
    let (d1, d2, len1_sq, len2_sq) = (dirs.d1, dirs.d2, dirs.len1_sq, dirs.len2_sq);
    let (s, t) = match (is_point(len1_sq), is_point(len2_sq)) {
        (true, true) => (0.0, 0.0),
        (true, false) => (0.0, projection_parameter(&s1.a, &s2.a, &d2, len2_sq)),
        (false, true) => (projection_parameter(&s2.a, &s1.a, &d1, len1_sq), 0.0),
        (false, false) => segment_parameters(s1, s2, &dirs),
    };
    let p = s1.point_at(s);
    let q = s2.point_at(t);
    SegmentClosest {
        s,
        t,
        p,
        q,
        distance: (q - p).norm(),
    }
}

/// Direction vectors `b - a` of two segments and their squared lengths (m^2).
struct Directions {
    d1: Vec3,
    d2: Vec3,
    len1_sq: f64,
    len2_sq: f64,
}

impl Directions {
    /// The directions of `s1` and `s2`.
    fn of(s1: &Segment, s2: &Segment) -> Self {
        let (d1, d2) = (s1.b - s1.a, s2.b - s2.a);
        Directions {
            d1,
            d2,
            len1_sq: d1.norm_squared(),
            len2_sq: d2.norm_squared(),
        }
    }
}

/// Closest parameters `(s, t)` of two proper (non-point) segments with directions `dirs`.
fn segment_parameters(s1: &Segment, s2: &Segment, dirs: &Directions) -> (f64, f64) {
    let s_line = line_parameter(s1, s2, dirs);
    let t = dirs.d2.dot(&(s1.point_at(s_line) - s2.a)) / dirs.len2_sq;
    if t < 0.0 {
        (
            projection_parameter(&s2.a, &s1.a, &dirs.d1, dirs.len1_sq),
            0.0,
        )
    } else if t > 1.0 {
        (
            projection_parameter(&s2.b, &s1.a, &dirs.d1, dirs.len1_sq),
            1.0,
        )
    } else {
        (s_line, t)
    }
}

/// Parameter on segment 1, clamped to [0, 1], of the closest point of line 1 to line 2;
/// 0 when the lines are parallel (every overlap point is then equally close).
fn line_parameter(s1: &Segment, s2: &Segment, dirs: &Directions) -> f64 {
    let (d1, d2, len1_sq, len2_sq) = (&dirs.d1, &dirs.d2, dirs.len1_sq, dirs.len2_sq);
    let n = d1.cross(d2);
    if are_parallel(n.norm_squared(), len1_sq, len2_sq) {
        return 0.0;
    }
    // Normal of the plane through line 2 that contains the common perpendicular `n`.
    let plane_normal = d2.cross(&n);
    let denominator = plane_normal.dot(d1);
    if denominator <= 0.0 {
        // Exactly |n|^2 > 0 in exact arithmetic; rounding can only get here when parallel.
        // (NaN input is not caught here: it propagates to a NaN distance, never a finite one.)
        return 0.0;
    }
    (plane_normal.dot(&(s2.a - s1.a)) / denominator).clamp(0.0, 1.0)
}
