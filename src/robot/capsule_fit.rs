//! A bounding capsule of a point set (mesh vertices, box corners) that contains every point.
//!
//! For each candidate axis direction (the principal axes of the points and the axes of their
//! frame) the points are projected on the plane across the axis; the smallest circle holding
//! the projections gives the radius and the axis line, and the segment is the shortest along
//! that line that keeps every point within the radius. The candidate of least volume wins.

use nalgebra::{Matrix3, SymmetricEigen, Vector2};

use crate::geometry::Vec3;

/// A capsule: segment `p1`-`p2` (m) and `radius` (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FittedCapsule {
    /// First axis endpoint (m).
    pub p1: Vec3,
    /// Second axis endpoint (m).
    pub p2: Vec3,
    /// Radius (m).
    pub radius: f64,
}

impl FittedCapsule {
    /// Volume (m^3): a cylinder and a sphere.
    pub fn volume(&self) -> f64 {
        let r = self.radius;
        std::f64::consts::PI * r * r * ((self.p2 - self.p1).norm() + 4.0 / 3.0 * r)
    }

    /// Distance of `p` from the capsule's axis segment (m).
    pub fn axis_distance(&self, p: &Vec3) -> f64 {
        let axis = self.p2 - self.p1;
        let length2 = axis.norm_squared();
        let t = if length2 > 0.0 {
            ((p - self.p1).dot(&axis) / length2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (p - (self.p1 + axis * t)).norm()
    }
}

/// Margin added to every fitted radius (m): rounding must not leave a vertex a hair outside.
const CONTAINMENT_MARGIN: f64 = 1e-9;

/// The smallest-volume capsule over the candidate axes that contains every point; `None` for
/// no points or a non-finite one.
pub fn fit_capsule(points: &[Vec3]) -> Option<FittedCapsule> {
    if points.is_empty() || points.iter().any(|p| !p.iter().all(|c| c.is_finite())) {
        return None;
    }
    let points = distinct(points);
    candidate_axes(&points)
        .iter()
        .map(|axis| fit_along(&points, axis))
        .min_by(|a, b| a.volume().total_cmp(&b.volume()))
}

/// The points without repeats (an STL lists each vertex once per facet).
fn distinct(points: &[Vec3]) -> Vec<Vec3> {
    let mut keyed: Vec<([u64; 3], Vec3)> = points
        .iter()
        .map(|p| ([p.x.to_bits(), p.y.to_bits(), p.z.to_bits()], *p))
        .collect();
    keyed.sort_unstable_by_key(|k| k.0);
    keyed.dedup_by(|a, b| a.0 == b.0);
    keyed.into_iter().map(|(_, p)| p).collect()
}

/// Principal axes of the points (unit) and the frame's own x, y, z.
fn candidate_axes(points: &[Vec3]) -> Vec<Vec3> {
    let mean = points.iter().sum::<Vec3>() / points.len() as f64;
    let covariance = points
        .iter()
        .map(|p| (p - mean) * (p - mean).transpose())
        .sum::<Matrix3<f64>>();
    let eigen = SymmetricEigen::new(covariance);
    let mut axes: Vec<Vec3> = eigen
        .eigenvectors
        .column_iter()
        .map(|c| c.normalize())
        .collect();
    axes.retain(|a| a.iter().all(|c| c.is_finite()));
    axes.extend([Vec3::x(), Vec3::y(), Vec3::z()]);
    axes
}

/// The bounding capsule with its axis along the unit vector `axis`.
fn fit_along(points: &[Vec3], axis: &Vec3) -> FittedCapsule {
    let (e1, e2) = across(axis);
    let projected: Vec<Vector2<f64>> = points
        .iter()
        .map(|p| Vector2::new(p.dot(&e1), p.dot(&e2)))
        .collect();
    let (centre, radius) = enclosing_circle(&projected);
    // Along the axis, a point at radial distance rho is covered by the segment when it lies
    // within sqrt(r^2 - rho^2) of it.
    let (mut start, mut end) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut radial = Vec::with_capacity(points.len());
    for (p, q) in points.iter().zip(&projected) {
        let t = p.dot(axis);
        let rho = (q - centre).norm();
        let reach = (radius * radius - rho * rho).max(0.0).sqrt();
        start = start.min(t + reach);
        end = end.max(t - reach);
        radial.push((t, rho));
    }
    let on_axis = |t: f64| e1 * centre.x + e2 * centre.y + axis * t;
    if start <= end {
        // Every point is within `radius` of the segment, the cap points exactly so: the
        // margin goes on top.
        return FittedCapsule {
            p1: on_axis(start),
            p2: on_axis(end),
            radius: radius + CONTAINMENT_MARGIN,
        };
    }
    // Degenerate branch: the points are shorter along the axis than across it, so no segment
    // is needed; a sphere at the middle, grown to reach the farthest point.
    let middle = 0.5 * (start + end);
    let sphere_radius = radial
        .iter()
        .map(|(t, rho)| ((t - middle).powi(2) + rho * rho).sqrt())
        .fold(radius, f64::max)
        + CONTAINMENT_MARGIN;
    FittedCapsule {
        p1: on_axis(middle),
        p2: on_axis(middle),
        radius: sphere_radius,
    }
}

/// Two unit vectors that make a right-handed orthonormal frame with the unit `axis`.
fn across(axis: &Vec3) -> (Vec3, Vec3) {
    let helper = if axis.x.abs() < 0.9 {
        Vec3::x()
    } else {
        Vec3::y()
    };
    let e1 = axis.cross(&helper).normalize();
    (e1, axis.cross(&e1))
}

/// Smallest circle containing every point (Welzl's algorithm, iterative, in a fixed
/// pseudo-random order so the expected time is linear): centre and radius.
fn enclosing_circle(points: &[Vector2<f64>]) -> (Vector2<f64>, f64) {
    let mut order: Vec<Vector2<f64>> = points.to_vec();
    shuffle(&mut order);
    let inside =
        |c: &(Vector2<f64>, f64), p: &Vector2<f64>| (p - c.0).norm() <= c.1 * (1.0 + 1e-12);
    let mut circle = (order[0], 0.0);
    for i in 1..order.len() {
        if inside(&circle, &order[i]) {
            continue;
        }
        circle = (order[i], 0.0);
        for j in 0..i {
            if inside(&circle, &order[j]) {
                continue;
            }
            circle = diameter_circle(&order[i], &order[j]);
            for k in 0..j {
                if !inside(&circle, &order[k]) {
                    circle = circumcircle(&order[i], &order[j], &order[k]);
                }
            }
        }
    }
    // The tolerance above may leave a point a rounding error outside: reach it exactly.
    let radius = order
        .iter()
        .map(|p| (p - circle.0).norm())
        .fold(circle.1, f64::max);
    (circle.0, radius)
}

/// The circle with segment `a`-`b` as diameter.
fn diameter_circle(a: &Vector2<f64>, b: &Vector2<f64>) -> (Vector2<f64>, f64) {
    let centre = (a + b) * 0.5;
    (centre, (a - centre).norm())
}

/// The circle through `a`, `b`, `c`; for (nearly) collinear points, the smallest circle
/// holding all three, which has the farthest pair as diameter.
fn circumcircle(a: &Vector2<f64>, b: &Vector2<f64>, c: &Vector2<f64>) -> (Vector2<f64>, f64) {
    let (ab, ac) = (b - a, c - a);
    let det = 2.0 * (ab.x * ac.y - ab.y * ac.x);
    let scale = ab.norm_squared().max(ac.norm_squared());
    if det.abs() <= 1e-12 * scale {
        let pairs = [(a, b), (a, c), (b, c)];
        let (p, q) = pairs
            .into_iter()
            .max_by(|x, y| (x.0 - x.1).norm().total_cmp(&(y.0 - y.1).norm()))
            .expect("three pairs");
        return diameter_circle(p, q);
    }
    let (ab2, ac2) = (ab.norm_squared(), ac.norm_squared());
    let offset = Vector2::new(ac.y * ab2 - ab.y * ac2, ab.x * ac2 - ac.x * ab2) / det;
    (a + offset, offset.norm())
}

/// A fixed-seed Fisher-Yates shuffle (a small linear congruential generator).
fn shuffle<T>(items: &mut [T]) {
    let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
    for i in (1..items.len()).rev() {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        let j = (state >> 33) as usize % (i + 1);
        items.swap(i, j);
    }
}
