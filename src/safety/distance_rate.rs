//! Exact first derivatives of a capsule pair's distance `d` and its rate `d'` along any
//! direction in state space.
//!
//! The closest points slide along the segments as the capsules move; the rates here include
//! that sliding (implicit differentiation of the closest-point conditions), so they equal the
//! derivative of the exact distance function, not of a fixed material point pair.

use crate::geometry::{CapsuleContact, CapsuleMotion, Vec3, TOLERANCE};

/// A direction of change of a segment: rates of its endpoints (`rho`, m per unit) and of
/// their velocities (`alpha`, m/s per unit). Along the real motion, `rho` is the velocity and
/// `alpha` the acceleration.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SegmentDirection {
    /// Rate of endpoint `a`.
    pub rho_a: Vec3,
    /// Rate of endpoint `b`.
    pub rho_b: Vec3,
    /// Rate of the velocity of `a`.
    pub alpha_a: Vec3,
    /// Rate of the velocity of `b`.
    pub alpha_b: Vec3,
}

/// Derivatives of `d` and `d'` along a direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairRate {
    /// Rate of the surface distance `d`.
    pub d: f64,
    /// Rate of `d'`.
    pub d_dot: f64,
}

/// `d'`: rate of the surface distance (m/s) of capsules moving as `p` (capsule 1) and `q`.
pub fn distance_dot(contact: &CapsuleContact, p: &CapsuleMotion, q: &CapsuleMotion) -> f64 {
    contact
        .normal
        .dot(&(q.velocity_at(contact.t) - p.velocity_at(contact.s)))
}

/// Derivatives of `d` and `d'` along the directions `dp` (capsule 1) and `dq` (capsule 2).
pub fn pair_rate(
    contact: &CapsuleContact,
    p: &CapsuleMotion,
    q: &CapsuleMotion,
    dp: &SegmentDirection,
    dq: &SegmentDirection,
) -> PairRate {
    let (s, t) = (contact.s, contact.t);
    let rho_rel = lerp(&dq.rho_a, &dq.rho_b, t) - lerp(&dp.rho_a, &dp.rho_b, s);
    let w = q.velocity_at(t) - p.velocity_at(s);
    rate_given(contact, p, q, dp, dq, &rho_rel, &w)
}

/// [`pair_rate`] along the capsules' own motion: the endpoint rates are their velocities
/// (`rho` of `dp` and `dq` is ignored, only their accelerations `alpha` count), so `d` of
/// the result is [`distance_dot`] and the relative velocity is computed once.
pub fn motion_rate(
    contact: &CapsuleContact,
    p: &CapsuleMotion,
    q: &CapsuleMotion,
    dp: &SegmentDirection,
    dq: &SegmentDirection,
) -> PairRate {
    let w = q.velocity_at(contact.t) - p.velocity_at(contact.s);
    let own = |motion: &CapsuleMotion, d: &SegmentDirection| SegmentDirection {
        rho_a: motion.va,
        rho_b: motion.vb,
        ..*d
    };
    rate_given(contact, p, q, &own(p, dp), &own(q, dq), &w, &w)
}

/// [`pair_rate`] with the relative endpoint rate `rho_rel` and relative velocity `w` of the
/// closest points given.
fn rate_given(
    contact: &CapsuleContact,
    p: &CapsuleMotion,
    q: &CapsuleMotion,
    dp: &SegmentDirection,
    dq: &SegmentDirection,
    rho_rel: &Vec3,
    w: &Vec3,
) -> PairRate {
    let (s, t, n) = (contact.s, contact.t, contact.normal);
    let (s_rate, t_rate) = sliding_rates(contact, p, q, dp, dq, rho_rel);
    let alpha_rel = lerp(&dq.alpha_a, &dq.alpha_b, t) - lerp(&dp.alpha_a, &dp.alpha_b, s);
    let sliding_velocity = (q.vb - q.va) * t_rate - (p.vb - p.va) * s_rate;
    let normal_rate = if contact.axis_distance < TOLERANCE {
        // Touching axes: the witness direction is a convention, it has no rate.
        Vec3::zeros()
    } else {
        let c_rate = rho_rel + (q.b - q.a) * t_rate - (p.b - p.a) * s_rate;
        (c_rate - n * n.dot(&c_rate)) / contact.axis_distance
    };
    PairRate {
        d: n.dot(rho_rel),
        d_dot: normal_rate.dot(w) + n.dot(&(alpha_rel + sliding_velocity)),
    }
}

/// Relative slack of [`velocity_rate_floor`] against the rounding of the exact rate (a few
/// ulps of its largest intermediate term).
const FLOOR_ROUNDING: f64 = 1e-9;

/// A lower bound (m/s^2) of what the velocities alone add to the rate of `d'` that
/// [`motion_rate`] computes (the turning of the normal and the sliding of the closest points;
/// the accelerations add `n . alpha_rel` to it), for capsules moving as `p` (capsule 1) and
/// `q` with relative closest-point velocity `w`: `-(2 |w| W + ad W^2)`, `ad` the axis
/// distance and `W` the sum of the turning rates `|vb - va| / |b - a|` of the axes whose
/// closest point slides, over `sqrt(1 - |cos|)` of the angle between the axes when both
/// slide (the smallest eigenvalue of their unit Gram matrix). 0 when none slides; minus
/// infinity when the axes touch (the normal has no rate and the sliding no bound there).
pub fn velocity_rate_floor(
    contact: &CapsuleContact,
    p: &CapsuleMotion,
    q: &CapsuleMotion,
    w: &Vec3,
) -> f64 {
    let ad = contact.axis_distance;
    if ad < TOLERANCE || ad.is_nan() {
        return f64::NEG_INFINITY;
    }
    let (e_p, e_q) = (p.b - p.a, q.b - q.a);
    let (pp, qq) = (e_p.norm_squared(), e_q.norm_squared());
    let tol2 = TOLERANCE * TOLERANCE;
    // Exactly the classification of `sliding_rates`.
    let s_free = contact.s > 0.0 && contact.s < 1.0 && pp > tol2;
    let t_free = contact.t > 0.0 && contact.t < 1.0 && qq > tol2;
    let turning = |free: bool, m: &CapsuleMotion, length_sq: f64| {
        if free {
            ((m.vb - m.va).norm_squared() / length_sq).sqrt()
        } else {
            0.0
        }
    };
    let turn = turning(s_free, p, pp) + turning(t_free, q, qq);
    // Smallest eigenvalue of the unit Gram matrix of the sliding axes (1 for one axis).
    let gram_min = if s_free && t_free {
        1.0 - e_p.dot(&e_q).abs() / (pp * qq).sqrt()
    } else {
        1.0
    };
    if gram_min <= 0.0 || gram_min.is_nan() {
        return f64::NEG_INFINITY;
    }
    let w2 = w.norm_squared();
    let (speed, turn_sq) = (w2.sqrt(), turn * turn / gram_min);
    let fall = 2.0 * speed * turn / gram_min.sqrt() + ad * turn_sq;
    // The exact rate sums terms up to |w|^2 / (ad gram_min): its rounding is below this.
    -(fall + FLOOR_ROUNDING * (fall + w2 / (ad * gram_min)))
}

fn lerp(a: &Vec3, b: &Vec3, s: f64) -> Vec3 {
    a * (1.0 - s) + b * s
}

/// Rates of the closest-point parameters, from differentiating the optimality conditions
/// `c . e_p = 0` (s interior) and `c . e_q = 0` (t interior), `c = Q(t) - P(s)`.
fn sliding_rates(
    contact: &CapsuleContact,
    p: &CapsuleMotion,
    q: &CapsuleMotion,
    dp: &SegmentDirection,
    dq: &SegmentDirection,
    rho_rel: &Vec3,
) -> (f64, f64) {
    let e_p = p.b - p.a;
    let e_q = q.b - q.a;
    let tol2 = TOLERANCE * TOLERANCE;
    let s_free = contact.s > 0.0 && contact.s < 1.0 && e_p.norm_squared() > tol2;
    let t_free = contact.t > 0.0 && contact.t < 1.0 && e_q.norm_squared() > tol2;
    let c = contact.axis_point2 - contact.axis_point1;
    let r_p = rho_rel.dot(&e_p) + c.dot(&(dp.rho_b - dp.rho_a));
    let r_q = rho_rel.dot(&e_q) + c.dot(&(dq.rho_b - dq.rho_a));
    match (s_free, t_free) {
        (false, false) => (0.0, 0.0),
        (true, false) => (r_p / e_p.norm_squared(), 0.0),
        (false, true) => (0.0, -r_q / e_q.norm_squared()),
        (true, true) => {
            // -|e_p|^2 s' + (e_p.e_q) t' = -r_p ;  -(e_p.e_q) s' + |e_q|^2 t' = -r_q
            let (pp, qq, pq) = (e_p.norm_squared(), e_q.norm_squared(), e_p.dot(&e_q));
            let det = -pp * qq + pq * pq;
            if det.abs() <= 1e-12 * pp * qq {
                // Parallel: the closest pair is not unique and the distance does not depend
                // on where along the overlap it is taken.
                (0.0, 0.0)
            } else {
                let s_rate = (-r_p * qq + pq * r_q) / det;
                let t_rate = (pp * r_q - pq * r_p) / det;
                (s_rate, t_rate)
            }
        }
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

    fn motion(rng: &mut SplitMix64) -> CapsuleMotion {
        let a = vec3(rng, 1.0);
        // Some segments are points, some parallel to the x axis.
        let b = match rng.next_u64() % 4 {
            0 => a,
            1 => a + Vec3::x() * rng.uniform(0.1, 1.0),
            _ => vec3(rng, 1.0),
        };
        CapsuleMotion {
            a,
            b,
            va: vec3(rng, 2.0),
            vb: vec3(rng, 2.0),
        }
    }

    /// A pair of generated motions for the rate-floor check: random, short, near-parallel
    /// (the second segment a small rotation of the first, offset sideways) or turning fast
    /// about a point off the segment.
    fn floor_case(rng: &mut SplitMix64) -> (CapsuleMotion, CapsuleMotion) {
        let mut p = motion(rng);
        let mut q = motion(rng);
        match rng.next_u64() % 4 {
            0 => {
                // Short robot-like link turning fast.
                let e = vec3(rng, 0.15);
                let w = vec3(rng, 6.0);
                p.b = p.a + e;
                p.vb = p.va + w.cross(&e);
            }
            1 => {
                // Near-parallel pair, both closest points likely interior.
                let e = vec3(rng, 1.0);
                let size = 10f64.powf(rng.uniform(-6.0, -1.0));
                let tilt = vec3(rng, size);
                let side = vec3(rng, 1.0);
                q.a = p.a + side;
                q.b = q.a + e + tilt;
                p.b = p.a + e;
            }
            2 => {
                // Both segments rigidly turning about their own points.
                for m in [&mut p, &mut q] {
                    let w = vec3(rng, 4.0);
                    m.vb = m.va + w.cross(&(m.b - m.a));
                }
            }
            _ => {}
        }
        (p, q)
    }

    /// Two random motions: points, segments parallel to the x axis or any segments.
    fn random_pair(rng: &mut SplitMix64) -> (CapsuleMotion, CapsuleMotion) {
        (motion(rng), motion(rng))
    }

    /// A generated pair of capsules (radii 0.1 and 0.05 m) moving as `p` and `q`, with
    /// their contact and directions along their own motion with random accelerations.
    struct MovingPair {
        p: CapsuleMotion,
        q: CapsuleMotion,
        contact: CapsuleContact,
        dp: SegmentDirection,
        dq: SegmentDirection,
    }

    /// The motions `shape` draws, their contact, then accelerations of each endpoint up to
    /// 3 m/s^2 per axis.
    fn moving_pair(
        rng: &mut SplitMix64,
        shape: fn(&mut SplitMix64) -> (CapsuleMotion, CapsuleMotion),
    ) -> MovingPair {
        let (p, q) = shape(rng);
        let contact = capsule_distance(&Capsule::new(p.a, p.b, 0.1), &Capsule::new(q.a, q.b, 0.05));
        let mut direction = |m: &CapsuleMotion| SegmentDirection {
            rho_a: m.va,
            rho_b: m.vb,
            alpha_a: vec3(rng, 3.0),
            alpha_b: vec3(rng, 3.0),
        };
        let (dp, dq) = (direction(&p), direction(&q));
        MovingPair {
            p,
            q,
            contact,
            dp,
            dq,
        }
    }

    /// The floor of the `d'` rate that [`motion_rate`] computes, over generated pairs: with
    /// `A = |alpha_rel|`, `|w|` the closest points' relative speed, `W = |dv_p| / |e_p| +
    /// |dv_q| / |e_q|` (each counted only if its closest point is interior, the segments'
    /// turning rates), the rate is at least `-(A + 2 |w| W' + ad W'^2)` with `W' = W` when
    /// at most one closest point slides (or the code's parallel branch) and `W' = W / sin`
    /// (`sin` of the angle of the segments) when both do: the latter is unbounded near
    /// parallel, and the check that it is needed (some both-sliding pair below the
    /// one-sided floor) keeps that claim honest.
    #[test]
    fn d_dot_rate_is_above_the_turning_floor() {
        let mut rng = SplitMix64::new(43);
        let (mut one_sided, mut both_below) = (0, 0);
        for _ in 0..200_000 {
            let MovingPair {
                p,
                q,
                contact,
                dp,
                dq,
            } = moving_pair(&mut rng, floor_case);
            if contact.axis_distance < 1e-6 {
                continue;
            }
            let rate = motion_rate(&contact, &p, &q, &dp, &dq).d_dot;
            let (s, t) = (contact.s, contact.t);
            let alpha = lerp(&dq.alpha_a, &dq.alpha_b, t) - lerp(&dp.alpha_a, &dp.alpha_b, s);
            let w = q.velocity_at(t) - p.velocity_at(s);
            let (e_p, e_q) = (p.b - p.a, q.b - q.a);
            let turning = |free: bool, m: &CapsuleMotion, e: &Vec3| {
                if free && e.norm() > 1e-12 {
                    (m.vb - m.va).norm() / e.norm()
                } else {
                    0.0
                }
            };
            let (s_free, t_free) = (s > 0.0 && s < 1.0, t > 0.0 && t < 1.0);
            let turn = turning(s_free, &p, &e_p) + turning(t_free, &q, &e_q);
            let floor = |turn: f64| {
                -(alpha.norm() + 2.0 * w.norm() * turn + contact.axis_distance * turn * turn)
            };
            let scale = 1e-7 * (1.0 + alpha.norm() + w.norm_squared() + floor(turn).abs());
            let sin = e_p.cross(&e_q).norm() / (e_p.norm() * e_q.norm()).max(1e-300);
            if s_free && t_free && sin > 1e-6 {
                assert!(
                    rate >= floor(turn / sin) - scale / (sin * sin),
                    "both sliding: {rate} < {} (sin {sin})",
                    floor(turn / sin)
                );
                both_below += (rate < floor(turn) - scale) as usize;
            } else {
                assert!(
                    rate >= floor(turn) - scale,
                    "at most one sliding: {rate} < {}, s {s}, t {t}",
                    floor(turn)
                );
                one_sided += (s_free || t_free) as usize;
            }
        }
        assert!(one_sided > 10_000, "only {one_sided} one-sided pairs");
        assert!(
            both_below > 0,
            "no both-sliding pair below the one-sided floor"
        );
    }

    /// Along the capsules' own motion the rates are those of [`pair_rate`] with the
    /// velocities as endpoint rates, bit for bit, and `d` is `d'`, over random pairs (points,
    /// parallel and crossing segments) and accelerations.
    #[test]
    fn motion_rate_is_pair_rate_along_the_velocities() {
        let mut rng = SplitMix64::new(41);
        for _ in 0..5000 {
            let MovingPair {
                p,
                q,
                contact,
                dp,
                dq,
            } = moving_pair(&mut rng, random_pair);
            let general = pair_rate(&contact, &p, &q, &dp, &dq);
            // Its own rho fields are not read.
            let ignored = |d: &SegmentDirection| SegmentDirection {
                rho_a: Vec3::repeat(f64::NAN),
                ..*d
            };
            let own = motion_rate(&contact, &p, &q, &ignored(&dp), &ignored(&dq));
            assert_eq!(own.d.to_bits(), general.d.to_bits());
            assert_eq!(own.d_dot.to_bits(), general.d_dot.to_bits());
            assert_eq!(own.d.to_bits(), distance_dot(&contact, &p, &q).to_bits());
        }
    }

    /// [`velocity_rate_floor`] plus `n . alpha_rel` is below the rate of `d'` that
    /// [`motion_rate`] computes, over generated pairs (random, short fast-turning links,
    /// near-parallel pairs over five decades of angle, both segments turning) and
    /// accelerations; the both-sliding branch is needed (some such pair is below the
    /// one-sided floor), and the floor is close in the cases without sliding (not vacuous).
    /// Without the angle's factor it fails.
    #[test]
    fn velocity_rate_floor_is_below_the_exact_rate() {
        let mut rng = SplitMix64::new(47);
        let (mut both_needed, mut tight) = (0, 0);
        for case in 0..200_000 {
            let MovingPair {
                p,
                q,
                contact,
                dp,
                dq,
            } = moving_pair(&mut rng, floor_case);
            let rate = motion_rate(&contact, &p, &q, &dp, &dq).d_dot;
            let (s, t, n) = (contact.s, contact.t, contact.normal);
            let alpha = lerp(&dq.alpha_a, &dq.alpha_b, t) - lerp(&dp.alpha_a, &dp.alpha_b, s);
            let w = q.velocity_at(t) - p.velocity_at(s);
            let floor = velocity_rate_floor(&contact, &p, &q, &w);
            let slack = 1e-9 * alpha.abs().sum();
            assert!(
                rate >= n.dot(&alpha) + floor - slack,
                "case {case}: {rate} < {} + {floor}, s {s}, t {t}",
                n.dot(&alpha)
            );
            let (s_free, t_free) = (s > 0.0 && s < 1.0, t > 0.0 && t < 1.0);
            if s_free && t_free {
                // The one-sided floor: the turning without the angle's factor.
                let turn = (p.vb - p.va).norm() / (p.b - p.a).norm()
                    + (q.vb - q.va).norm() / (q.b - q.a).norm();
                let one_sided = -(2.0 * w.norm() * turn + contact.axis_distance * turn * turn);
                both_needed += (rate < n.dot(&alpha) + one_sided - 1e-6) as usize;
            } else if !s_free && !t_free {
                tight += (floor > -1e-6 * (1.0 + w.norm_squared())) as usize;
            }
        }
        assert!(
            both_needed > 0,
            "no both-sliding pair below the one-sided floor"
        );
        assert!(tight > 10_000, "only {tight} tight cases without sliding");
    }
}
