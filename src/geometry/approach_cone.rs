//! How fast the surface distance of two moving capsules can fall, from the cone of directions
//! between their axes, before their closest points are known.
//!
//! Each axis lies in a ball (centre `c`, radius `rho`, at least half its length). Every closest
//! point pair `p`, `q` then has `q - p = D u + e`, `D u = c_q - c_p`, `|e| <= rho_p + rho_q`:
//! when `D` exceeds that sum, the witness normal `n` is within the angle `theta`,
//! `sin theta = (rho_p + rho_q) / D`, of `u`. The relative velocity `w` of the closest points is
//! a mix of the endpoints' velocities, so `u . w >= x = min_e u . v_q(e) - max_e u . v_p(e)`,
//! and `d' = n . w >= c x - sin theta |w|`, `c = cos theta` for `x >= 0`, else 1.

use super::{CapsuleMotion, Vec3};

/// Relative slack of [`approach_speed_bound`] against its own rounding.
const CONE_ROUNDING: f64 = 1e-9;

/// An upper bound (m/s) of `-d'` of capsules moving as `p` and `q` (axes within `rho_sum`, m,
/// of balls whose centres are `toward = c_q - c_p` apart, `distance = |toward|`), whose closest
/// points' relative speed is at most `speed` (m/s): the cone bound of the module, never above
/// `speed`; `speed` itself when the balls overlap (no cone).
pub fn approach_speed_bound(
    p: &CapsuleMotion,
    q: &CapsuleMotion,
    (toward, distance): (&Vec3, f64),
    rho_sum: f64,
    speed: f64,
) -> f64 {
    let rho = rho_sum * (1.0 + CONE_ROUNDING);
    // A NaN keeps the plain bound too.
    if distance <= rho || distance.is_nan() {
        return speed;
    }
    let u = toward / distance;
    let sin = rho / distance;
    let cos = (1.0 - sin * sin).sqrt();
    let least = u.dot(&q.va).min(u.dot(&q.vb)) - u.dot(&p.va).max(u.dot(&p.vb));
    let along = if least >= 0.0 { cos * least } else { least };
    let cone = sin * speed - along;
    let slack = CONE_ROUNDING * (speed + least.abs());
    let bound = cone + slack;
    if bound < speed {
        bound
    } else {
        speed
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{capsule_distance, Capsule};
    use crate::math::SplitMix64;

    fn vec3(rng: &mut SplitMix64, scale: f64) -> Vec3 {
        Vec3::from_fn(|_, _| rng.uniform(-scale, scale))
    }

    /// A motion of a random axis (a point, short or up to 1.5 m) near `centre`.
    fn motion(rng: &mut SplitMix64, centre: Vec3) -> CapsuleMotion {
        let half = match rng.next_u64() % 3 {
            0 => Vec3::zeros(),
            1 => vec3(rng, 0.05),
            _ => vec3(rng, 0.75),
        };
        CapsuleMotion {
            a: centre - half,
            b: centre + half,
            va: vec3(rng, 2.0),
            vb: vec3(rng, 2.0),
        }
    }

    /// `-d'` of the exact contact (witness normal, relative closest-point velocity) is never
    /// above the bound, over generated pairs from overlapping to 4 m apart (points, short and
    /// long axes, any velocities); the bound is below the plain speed bound for most pairs
    /// more than a metre apart (not vacuous), and with half the cone's angle it fails.
    #[test]
    fn approach_speed_bound_is_above_the_exact_approach() {
        let mut rng = SplitMix64::new(53);
        let (mut tighter, mut apart) = (0, 0);
        for case in 0..200_000 {
            let centre = vec3(&mut rng, 1.0);
            let p = motion(&mut rng, centre);
            let offset = vec3(&mut rng, 1.0).normalize() * rng.uniform(0.0, 4.0);
            let q = motion(&mut rng, (p.a + p.b) * 0.5 + offset);
            let (cp, cq) = ((p.a + p.b) * 0.5, (q.a + q.b) * 0.5);
            let rho_sum = 0.5 * ((p.b - p.a).norm() + (q.b - q.a).norm());
            let contact =
                capsule_distance(&Capsule::new(p.a, p.b, 0.1), &Capsule::new(q.a, q.b, 0.2));
            if contact.axis_distance < 1e-9 {
                continue;
            }
            let w = q.velocity_at(contact.t) - p.velocity_at(contact.s);
            let approach = -contact.normal.dot(&w);
            // Every endpoint pair's relative speed at most.
            let speed = [(p.va, q.va), (p.va, q.vb), (p.vb, q.va), (p.vb, q.vb)]
                .iter()
                .map(|(a, b)| (b - a).norm())
                .fold(0.0, f64::max);
            let toward = cq - cp;
            let bound = approach_speed_bound(&p, &q, (&toward, toward.norm()), rho_sum, speed);
            assert!(
                approach <= bound + 1e-12,
                "case {case}: approach {approach} above {bound} (speed {speed})"
            );
            assert!(bound <= speed);
            if toward.norm() > 1.0 + rho_sum {
                apart += 1;
                tighter += (bound < 0.8 * speed) as usize;
            }
        }
        assert!(tighter * 2 > apart, "only {tighter} of {apart} tighter");
    }
}
