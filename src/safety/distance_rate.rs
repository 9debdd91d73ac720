//! Exact first derivatives of a capsule pair's distance `d` and its rate `d'` along any
//! direction in state space.
//!
//! The closest points slide along the segments as the capsules move; the rates here include
//! that sliding (implicit differentiation of the closest-point conditions), so they equal the
//! derivative of the exact distance function, not of a fixed material point pair.

use crate::geometry::{CapsuleContact, CapsuleMotion, Vec3, TOLERANCE};

use super::tolerances::{FLOOR_ROUNDING, PARALLEL_AXES};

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
            if det.abs() <= PARALLEL_AXES * pp * qq {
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
#[path = "distance_rate_tests.rs"]
mod tests;
