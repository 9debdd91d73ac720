//! Tests of `distance_rate`.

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
