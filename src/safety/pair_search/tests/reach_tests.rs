//! The reach bound holds above the controller's phi and `phi + h phi'`, and the reach
//! limit skips only pairs that cannot reach zero.

use super::super::near_pairs::NearMost;
use super::super::reach::{
    axis_length, turning_bound, Closing, PairReach, Turning, NEAR_PAIR_FLOOR,
};
use super::*;
use crate::geometry::{approach_speed_bound, capsule_distance};
use crate::safety::tolerances::{HUMAN_ACCEL_INFLATION, REACH_LIMIT_INFLATION, REACH_LIMIT_SLACK};

/// A generated pair at rest-free motion: a short or long axis turning fast about a
/// point of it (`w` up to `turn` rad/s) and a human-like axis, near-parallel (a tilt of
/// 1e-6 to 0.1) when `parallel`, else in a random direction, from touching to metres
/// apart.
fn turning_pair(rng: &mut SplitMix64, turn: f64, parallel: bool) -> (CapsuleMotion, CapsuleMotion) {
    let a = direction(rng) * rng.uniform(0.0, 1.0);
    let e = direction(rng) * rng.uniform(0.05, 1.0);
    let spin = |rng: &mut SplitMix64, e: &Vec3| direction(rng).cross(e) * rng.uniform(0.0, turn);
    let va = direction(rng) * rng.uniform(0.0, 2.0);
    let p = CapsuleMotion {
        a,
        b: a + e,
        va,
        vb: va + spin(rng, &e),
    };
    let f = if parallel {
        let tilt = 10f64.powf(rng.uniform(-6.0, -1.0));
        (e.normalize() + direction(rng) * tilt) * rng.uniform(0.2, 1.0)
    } else {
        direction(rng) * rng.uniform(0.0, 0.6)
    };
    let qa = a + e * rng.uniform(-0.5, 1.0) + direction(rng) * rng.uniform(0.0, 4.0);
    let qv = direction(rng) * rng.uniform(0.0, 2.0);
    let q = CapsuleMotion {
        a: qa,
        b: qa + f,
        va: qv,
        vb: qv + spin(rng, &f),
    };
    (p, q)
}

/// The controller's phi and `phi + h phi'` of a pair (its own motion, accelerations
/// `alpha_p`, `alpha_q` at both ends) against [`PairReach::bound`] with the pair's exact
/// distance as the lower bound, the endpoint speeds, accelerations and turning rates:
/// `(bound - prediction, whether both closest points slide)` or `None` at the floor.
fn bound_margin(
    settings: &SafetySettings,
    (p, q): (&CapsuleMotion, &CapsuleMotion),
    (alpha_p, alpha_q): (Vec3, Vec3),
    radii: (f64, f64),
) -> Option<(f64, f64, bool)> {
    use crate::safety::distance_rate::{distance_dot, motion_rate, SegmentDirection};
    let contact = capsule_distance(&p.capsule(radii.0), &q.capsule(radii.1));
    if contact.distance <= NEAR_PAIR_FLOOR {
        return None;
    }
    let own = |alpha: Vec3| SegmentDirection {
        alpha_a: alpha,
        alpha_b: alpha,
        ..SegmentDirection::default()
    };
    let (d, d_dot) = (contact.distance, distance_dot(&contact, p, q));
    let d_ddot = motion_rate(&contact, p, q, &own(alpha_p), &own(alpha_q)).d_dot;
    let dmin = settings.capsule_dmin(0);
    let at = settings.index.evaluate(d, d_dot, dmin, settings.gamma);
    let next = at.phi + settings.look_ahead() * (at.dphi_dd * d_dot + at.dphi_ddot * d_ddot);
    let speed = |m: &CapsuleMotion| m.va.norm().max(m.vb.norm());
    let turning =
        |m: &CapsuleMotion| turning_bound((m.vb - m.va).norm(), axis_length(&m.capsule(0.0)));
    let turn = Turning {
        rate: turning(p) + turning(q),
        radii: radii.0 + radii.1,
    };
    let accel = (alpha_p.norm() + alpha_q.norm()) * HUMAN_ACCEL_INFLATION;
    let speed = speed(p) + speed(q);
    // The plain speed bound and the cone's (as the refined pass bounds a pair).
    let centre = |m: &CapsuleMotion| (m.a + m.b) * 0.5;
    let toward = centre(q) - centre(p);
    let rho = 0.5 * (axis_length(&p.capsule(0.0)) + axis_length(&q.capsule(0.0)));
    let approach = approach_speed_bound(p, q, (&toward, toward.norm()), rho, speed);
    let plain = PairReach {
        h: settings.look_ahead(),
        closing: Closing::at_most(speed),
        accel,
        turn,
        dmin,
    };
    let cone = PairReach {
        closing: Closing { approach, speed },
        ..plain
    };
    let (plain, cone) = (plain.bound(settings, d), cone.bound(settings, d));
    let both = contact.s > 0.0 && contact.s < 1.0 && contact.t > 0.0 && contact.t < 1.0;
    let bound = (plain.bound + 1e-9 * plain.scale).min(cone.bound + 1e-9 * plain.scale);
    Some((bound - at.phi.max(next), plain.scale, both))
}

/// A [`turning_pair`] at up to 8 rad/s (near-parallel three times in ten), the accelerations
/// of its two capsules and their radii (m).
fn turning_case(
    rng: &mut SplitMix64,
) -> ((CapsuleMotion, CapsuleMotion), (Vec3, Vec3), (f64, f64)) {
    let parallel = rng.uniform(0.0, 1.0) < 0.3;
    let pair = turning_pair(rng, 8.0, parallel);
    let alpha_p = direction(rng) * rng.uniform(0.0, 5.0);
    let alphas = (alpha_p, direction(rng) * rng.uniform(0.0, 5.0));
    (pair, alphas, (rng.uniform(0.0, 0.2), 0.1))
}

/// [`PairReach::bound`], with the plain speed bound and with the cone's
/// ([`approach_speed_bound`]), is above phi and the controller's `phi + h phi'` of every
/// pair whose closest points do not both slide, over generated pairs (axes turning at up to 8
/// rad/s, short and long, random and near-parallel directions, both index forms, every
/// look-ahead), and it is tight on some (not vacuous).
#[test]
fn reach_bound_holds_unless_both_closest_points_slide() {
    let mut rng = SplitMix64::new(31);
    // (margin, scale) of the pairs at their exact distance above the floor whose closest
    // points do not both slide.
    let margins: Vec<(f64, f64)> = (0..100_000)
        .filter_map(|_| {
            let settings = settings(&mut rng, 0.1);
            let (pair, alphas, radii) = turning_case(&mut rng);
            let (margin, scale, both) = bound_margin(&settings, (&pair.0, &pair.1), alphas, radii)?;
            let index = settings.index;
            let what = "bound below the prediction by";
            assert!(
                both || margin >= 0.0,
                "{what} {margin} ({scale}): {pair:?} {index:?}"
            );
            (!both).then_some((margin, scale))
        })
        .collect();
    let tight = margins.iter().filter(|(m, s)| *m < 0.05 * s).count();
    let checked = margins.len();
    assert!(
        checked > 30_000 && tight > 100,
        "{checked} checked, {tight} tight"
    );
}

/// A robot capsule's bounds (speed, acceleration, turning, radius) and, in `pairs`, the
/// near humans' largest bounds and the look-ahead of `settings`, at random.
fn random_bounds(
    rng: &mut SplitMix64,
    pairs: &mut NearPairs,
    settings: &SafetySettings,
) -> (f64, f64, f64, f64) {
    let robot = (
        rng.uniform(0.0, 3.0),
        rng.uniform(0.0, 30.0),
        rng.uniform(0.0, 10.0),
        rng.uniform(0.0, 0.3),
    );
    pairs.near_most = NearMost {
        speed: rng.uniform(0.0, 3.0),
        accel: rng.uniform(0.0, 20.0),
        turn: rng.uniform(0.0, 10.0),
        radius: rng.uniform(0.0, 0.3),
        dmin: settings.capsule_dmin(0) * rng.uniform(1.0, 2.0),
    };
    // As bound() reads it from the settings of the step.
    pairs.look_ahead = settings.look_ahead();
    robot
}

/// For a pair of the robot capsule bounds `robot` and a random share of the near humans'
/// largest `most`: its reach bound beyond `limit` is below zero and, with all of `most`,
/// just inside it not; whether it checked inside.
fn check_reach_limit(
    rng: &mut SplitMix64,
    settings: &SafetySettings,
    (robot, most): ((f64, f64, f64, f64), NearMost),
    limit: f64,
) -> bool {
    // The pair's own share of the near humans' largest bounds (all of them half the time).
    let share = if rng.uniform(0.0, 1.0) < 0.5 {
        1.0
    } else {
        rng.uniform(0.0, 1.0)
    };
    let turn = Turning {
        rate: robot.2 + share * most.turn,
        radii: robot.3 + share * most.radius,
    };
    let (closing, accel) = (robot.0 + share * most.speed, robot.1 + share * most.accel);
    let dmin = most.dmin * share.max(0.1);
    let pair = PairReach {
        h: settings.look_ahead(),
        closing: Closing::at_most(closing),
        accel,
        turn,
        dmin,
    };
    let bound_at = |lb: f64| pair.bound(settings, lb).bound;
    let lb = limit * rng.uniform(1.0, 3.0);
    let bound = bound_at(lb);
    assert!(
        bound < 0.0,
        "bound {bound} at {lb} m beyond the limit {limit} m"
    );
    if !(share == 1.0 && dmin == most.dmin && limit > NEAR_PAIR_FLOOR) {
        return false;
    }
    let root = (limit - REACH_LIMIT_SLACK) / REACH_LIMIT_INFLATION;
    let lb = root * (1.0 - 1e-3);
    let bound = bound_at(lb);
    assert!(
        bound >= 0.0,
        "bound {bound} at {lb} m inside the limit {limit} m"
    );
    true
}

/// Beyond [`NearPairs::pair_reach_limit`] (and `reach_limit`) the per-pair bound is below
/// zero for every pair whose bounds are at most the near humans' largest (generated:
/// quadratic index, every look-ahead, speeds, accelerations, turning rates, radii, `dmin`),
/// and just inside it the bound with the largest bounds is not (the limit is the root, not a
/// loose distance); the general form skips nothing.
#[test]
fn reach_limit_skips_only_pairs_that_cannot_reach_zero() {
    let mut rng = SplitMix64::new(33);
    let mut pairs = NearPairs::new(1, 1, PairCulling::Culled);
    let (mut beyond, mut inside) = (0, 0);
    for _ in 0..100_000 {
        let settings = settings(&mut rng, 0.1);
        let robot = random_bounds(&mut rng, &mut pairs, &settings);
        let limit = pairs.pair_reach_limit(&settings, robot);
        if !matches!(settings.index, SafetyIndex::Quadratic { .. }) {
            assert_eq!(limit, f64::INFINITY);
            continue;
        }
        let most = pairs.near_most;
        inside += check_reach_limit(&mut rng, &settings, (robot, most), limit) as usize;
        beyond += 1;
    }
    let counts = format!("{beyond} beyond, {inside} inside");
    assert!(beyond > 30_000 && inside > 10_000, "{counts}");
}

/// Known hole: when both closest points slide, the rate of `d'` holds `-W^2 ad / sin^2`
/// (`sin` of the axes' angle; the controller's 2x2 solve only stops at `sin^2 <= 1e-12`),
/// already twice the one-side term at 45 degrees and unbounded near parallel; the cull's
/// `W` without the `1 / sin` can drop a pair whose prediction the controller would give a
/// row. This family draws the axes at random angles, not near parallel.
#[test]
#[ignore = "open: both closest points sliding (any angle between the axes) is not bounded"]
fn reach_bound_holds_when_both_closest_points_slide() {
    let mut rng = SplitMix64::new(32);
    let mut checked = 0;
    for _ in 0..100_000 {
        let settings = settings(&mut rng, 0.1);
        let (p, q) = turning_pair(&mut rng, 8.0, false);
        let radii = (rng.uniform(0.0, 0.2), 0.1);
        let zero = (Vec3::zeros(), Vec3::zeros());
        let Some((margin, _, true)) = bound_margin(&settings, (&p, &q), zero, radii) else {
            continue;
        };
        checked += 1;
        assert!(margin >= 0.0, "bound below the prediction by {margin}");
    }
    assert!(checked > 1000, "{checked} checked");
}
