//! Balls around segments, capsules and groups of them: cheap bounds on how far apart what
//! they hold can be, and how far it reaches from a point.

use super::{Capsule, Vec3};

/// Added to or taken from a ball's bounds (m) so that they hold whatever the rounding of
/// the balls and of the bound itself (errors of a few ulps of the coordinates).
pub const BALL_SLACK: f64 = 1e-9;

/// A ball: centre and radius (m). The default is the point at the origin.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Ball {
    /// Centre (m).
    pub centre: Vec3,
    /// Radius (m), non-negative.
    pub radius: f64,
}

impl Ball {
    /// The ball around the segment `a`-`b`, centred at its midpoint (a point for `a == b`).
    pub fn around_segment(a: &Vec3, b: &Vec3) -> Self {
        Self {
            centre: (a + b) * 0.5,
            radius: (b - a).norm() * 0.5,
        }
    }

    /// The ball around `capsule`, centred at its segment's midpoint.
    pub fn around_capsule(capsule: &Capsule) -> Self {
        Self::around_segment(&capsule.segment.a, &capsule.segment.b).grown(capsule.radius)
    }

    /// This ball with `by` (m) added to its radius: around a segment, the ball around the
    /// capsule of radius `by`.
    pub fn grown(self, by: f64) -> Self {
        Self {
            centre: self.centre,
            radius: self.radius + by,
        }
    }

    /// The smallest ball holding both balls.
    pub fn union(self, other: Self) -> Self {
        let offset = other.centre - self.centre;
        let d = offset.norm();
        if d + other.radius <= self.radius {
            return self;
        }
        if d + self.radius <= other.radius {
            return other;
        }
        // Concentric balls hold one another, so d > 0 here.
        let radius = 0.5 * (d + self.radius + other.radius);
        Self {
            centre: self.centre + offset * ((radius - self.radius) / d),
            radius,
        }
    }

    /// A ball holding every ball of `balls`, centred at the middle of their centres' box
    /// (the point at the origin for none).
    pub fn enclosing(balls: &[Self]) -> Self {
        let Some(first) = balls.first() else {
            return Self::default();
        };
        let (mut lo, mut hi) = (first.centre, first.centre);
        for ball in balls {
            lo = lo.inf(&ball.centre);
            hi = hi.sup(&ball.centre);
        }
        let centre = (lo + hi) * 0.5;
        let radius = balls
            .iter()
            .map(|ball| (ball.centre - centre).norm() + ball.radius)
            .fold(0.0, f64::max);
        Self { centre, radius }
    }

    /// The distance of the centres less both radii (m): a lower bound of the distance
    /// between what the two balls hold, up to its rounding (negative when they overlap).
    pub fn gap(&self, other: &Self) -> f64 {
        (self.centre - other.centre).norm() - self.radius - other.radius
    }

    /// [`Ball::gap`] less [`BALL_SLACK`]: below the distance whatever the rounding (m).
    pub fn gap_bound(&self, other: &Self) -> f64 {
        self.gap(other) - BALL_SLACK
    }

    /// An upper bound of the distance from `point` to every point of the ball, with
    /// [`BALL_SLACK`] against the rounding (m).
    pub fn reach_from(&self, point: &Vec3) -> f64 {
        (self.centre - point).norm() + self.radius + BALL_SLACK
    }
}
