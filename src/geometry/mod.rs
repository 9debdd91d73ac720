//! Segments, capsules, closest points and distances.
//!
//! A capsule is a segment swept by a ball; a sphere is a capsule whose segment has zero length.
//! Every query here is exact (analytic) and robust for parallel, crossing and degenerate input.

mod approach_cone;
mod ball;
mod capsule_capsule;
mod capsule_motion;
mod point_segment;
mod segment_segment;

pub use approach_cone::approach_speed_bound;
pub use ball::{Ball, BALL_SLACK};
pub use capsule_capsule::{capsule_distance, unit_perpendicular, CapsuleContact};
pub use capsule_motion::CapsuleMotion;
pub use point_segment::{point_segment_closest, PointSegmentClosest};
pub use segment_segment::{segment_closest_points, SegmentClosest};

use serde::{Deserialize, Serialize};

/// 3-vector of the world frame (m, m/s, ...).
pub type Vec3 = nalgebra::Vector3<f64>;

/// The one tolerance of the geometry queries: a segment shorter than it (m) is a point, two
/// directions whose angle has a sine below it are parallel, two axes closer than it (m) touch
/// (their normal is then chosen by rule, see [`capsule_distance`]).
pub const TOLERANCE: f64 = 1e-12;

/// True when a segment of squared length `length_sq` (m^2) is shorter than [`TOLERANCE`].
#[inline]
pub(crate) fn is_point(length_sq: f64) -> bool {
    length_sq <= TOLERANCE * TOLERANCE
}

/// True when two directions of squared lengths `len1_sq`, `len2_sq` with squared cross product
/// `cross_sq` make an angle whose sine is at most [`TOLERANCE`] (scale-free test).
#[inline]
pub(crate) fn are_parallel(cross_sq: f64, len1_sq: f64, len2_sq: f64) -> bool {
    cross_sq <= TOLERANCE * TOLERANCE * len1_sq * len2_sq
}

/// A straight segment from `a` to `b` (m); `a == b` is a point.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Segment {
    /// First endpoint (m).
    pub a: Vec3,
    /// Second endpoint (m).
    pub b: Vec3,
}

impl Segment {
    /// Segment from its two endpoints.
    pub fn new(a: Vec3, b: Vec3) -> Self {
        Self { a, b }
    }

    /// Point at parameter `s` in [0, 1] (0 is `a`, 1 is `b`).
    pub fn point_at(&self, s: f64) -> Vec3 {
        self.a + (self.b - self.a) * s
    }
}

/// A capsule: every point within `radius` (m) of `segment`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Capsule {
    /// Axis segment (m).
    pub segment: Segment,
    /// Radius (m), non-negative.
    pub radius: f64,
}

impl Capsule {
    /// Capsule from axis endpoints and radius.
    pub fn new(a: Vec3, b: Vec3, radius: f64) -> Self {
        Self {
            segment: Segment::new(a, b),
            radius,
        }
    }

    /// Sphere of `radius` around `center`: a capsule of zero length.
    pub fn sphere(center: Vec3, radius: f64) -> Self {
        Self::new(center, center, radius)
    }
}
