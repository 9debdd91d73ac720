//! The safety index, its gradients and the rate of a capsule pair's distance, against central
//! finite differences of the exact distance function.

use corobot_safety::geometry::{capsule_distance, Capsule, CapsuleMotion, Vec3};
use corobot_safety::robot::{JointVector, Robot};
use corobot_safety::safety::{
    distance_dot, pair_phi, pair_rate, phi_gradient, PairState, SafetyIndex, SegmentDirection,
};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

fn random_vec(rng: &mut StdRng, scale: f64) -> Vec3 {
    Vec3::new(
        rng.gen_range(-scale..scale),
        rng.gen_range(-scale..scale),
        rng.gen_range(-scale..scale),
    )
}

/// A random m16ib posture and a human capsule placed near a random robot capsule.
fn random_pair<'a>(rng: &mut StdRng, robot: &'a Robot) -> PairState<'a> {
    let mut q = JointVector::zeros();
    let mut dq = JointVector::zeros();
    for j in 0..robot.dof() {
        q[j] = rng.gen_range(robot.q_min()[j]..robot.q_max()[j]);
        dq[j] = rng.gen_range(-1.0..1.0);
    }
    let capsule = rng.gen_range(0..robot.capsule_count());
    let kin = robot.forward_kinematics(&q);
    let near = robot
        .capsule_world(&kin, capsule)
        .segment
        .point_at(rng.gen_range(0.0..1.0));
    let a = near + random_vec(rng, 0.8);
    let va = random_vec(rng, 1.5);
    // A sphere's two endpoints are one point: they move together.
    let (b, vb) = if rng.gen_bool(0.2) {
        (a, va)
    } else {
        (a + random_vec(rng, 0.4), random_vec(rng, 1.5))
    };
    let human = CapsuleMotion { a, b, va, vb };
    let index = if rng.gen_bool(0.5) {
        SafetyIndex::Quadratic {
            k_d: rng.gen_range(0.2..2.0),
        }
    } else {
        SafetyIndex::General {
            c: rng.gen_range(1.2..3.0),
            k1: rng.gen_range(0.2..2.0),
        }
    };
    PairState {
        robot,
        capsule,
        q,
        dq,
        human,
        human_radius: 0.1,
        index,
        dmin: 0.2,
        gamma: 0.1,
    }
}

fn central<F: Fn(f64) -> f64>(f: F, h: f64) -> f64 {
    (f(h) - f(-h)) / (2.0 * h)
}

/// Central difference (step `h`) of `pair_phi` along the motion `nudge` applies to a state.
fn phi_difference(state: &PairState, h: f64, nudge: impl Fn(&mut PairState, f64)) -> f64 {
    central(
        |e| {
            let mut moved = *state;
            nudge(&mut moved, e);
            pair_phi(&moved)
        },
        h,
    )
}

/// Relative-or-absolute closeness with a scale so that tiny gradients are compared absolutely.
fn assert_close(what: &str, analytic: f64, numeric: f64, scale: f64) {
    let err = (analytic - numeric).abs();
    assert!(
        err <= 2e-5 * scale.max(1.0),
        "{what}: analytic {analytic} vs finite difference {numeric}"
    );
}

#[test]
fn phi_gradient_matches_finite_differences_on_random_pairs() {
    let robot = Robot::builtin("m16ib").unwrap();
    let mut rng = StdRng::seed_from_u64(7);
    let h = 1e-6;
    let mut checked = 0;
    for _ in 0..400 {
        let state = random_pair(&mut rng, &robot);
        let contact = {
            let kin = robot.forward_kinematics(&state.q);
            let c = robot.capsule_world(&kin, state.capsule);
            capsule_distance(
                &c,
                &Capsule::new(state.human.a, state.human.b, state.human_radius),
            )
        };
        // Kinks of the distance function (overlapping axes, exactly parallel) have no gradient.
        if contact.axis_distance < 1e-3 {
            continue;
        }
        let grad = phi_gradient(&state);
        let scale = grad.q.abs().max() + grad.human_a.abs().max() + grad.human_b.abs().max();
        for j in 0..robot.dof() {
            let fq = phi_difference(&state, h, |moved, e| moved.q[j] += e);
            assert_close(&format!("dphi/dq[{j}]"), grad.q[j], fq, scale);
            let fdq = phi_difference(&state, h, |moved, e| moved.dq[j] += e);
            assert_close(&format!("dphi/ddq[{j}]"), grad.dq[j], fdq, scale);
        }
        for k in 0..3 {
            let e = Vec3::ith(k, 1.0);
            let fd = |which: usize| {
                central(
                    |x| {
                        let mut moved = state;
                        match which {
                            0 => moved.human.a += e * x,
                            1 => moved.human.b += e * x,
                            2 => moved.human.va += e * x,
                            3 => moved.human.vb += e * x,
                            4 => {
                                moved.human.a += e * x;
                                moved.human.b += e * x;
                            }
                            _ => {
                                moved.human.va += e * x;
                                moved.human.vb += e * x;
                            }
                        }
                        pair_phi(&moved)
                    },
                    h,
                )
            };
            if state.human.a == state.human.b {
                // A sphere's endpoints are one point: only their common motion has a gradient.
                assert_close(
                    "dphi/dcentre",
                    grad.human_a[k] + grad.human_b[k],
                    fd(4),
                    scale,
                );
                assert_close("dphi/dv", grad.human_va[k] + grad.human_vb[k], fd(5), scale);
            } else {
                assert_close("dphi/da", grad.human_a[k], fd(0), scale);
                assert_close("dphi/db", grad.human_b[k], fd(1), scale);
                assert_close("dphi/dva", grad.human_va[k], fd(2), scale);
                assert_close("dphi/dvb", grad.human_vb[k], fd(3), scale);
            }
        }
        checked += 1;
    }
    assert!(checked > 300, "only {checked} generic pairs checked");
}

/// Two free segments moving with constant accelerations: the rate of `d'` along the motion is
/// the second time derivative of the exact distance, sliding closest points included.
#[test]
fn pair_rate_is_the_time_derivative_of_the_exact_distance() {
    let mut rng = StdRng::seed_from_u64(11);
    let mut interior = 0;
    for _ in 0..2000 {
        let (p0, q0) = (
            CapsuleMotion {
                a: random_vec(&mut rng, 1.0),
                b: random_vec(&mut rng, 1.0),
                va: random_vec(&mut rng, 1.0),
                vb: random_vec(&mut rng, 1.0),
            },
            CapsuleMotion {
                a: random_vec(&mut rng, 1.0),
                b: random_vec(&mut rng, 1.0),
                va: random_vec(&mut rng, 1.0),
                vb: random_vec(&mut rng, 1.0),
            },
        );
        let (acc_p, acc_q) = (
            [random_vec(&mut rng, 1.0), random_vec(&mut rng, 1.0)],
            [random_vec(&mut rng, 1.0), random_vec(&mut rng, 1.0)],
        );
        let at = |m: &CapsuleMotion, acc: &[Vec3; 2], t: f64| CapsuleMotion {
            a: m.a + m.va * t + acc[0] * (0.5 * t * t),
            b: m.b + m.vb * t + acc[1] * (0.5 * t * t),
            va: m.va + acc[0] * t,
            vb: m.vb + acc[1] * t,
        };
        let eval = |t: f64| {
            let (p, q) = (at(&p0, &acc_p, t), at(&q0, &acc_q, t));
            let c = capsule_distance(&Capsule::new(p.a, p.b, 0.05), &Capsule::new(q.a, q.b, 0.07));
            (c.distance, distance_dot(&c, &p, &q), c)
        };
        let (_, d_dot, contact) = eval(0.0);
        if contact.axis_distance < 1e-2 {
            continue;
        }
        let h = 1e-5;
        let numeric_d = central(|t| eval(t).0, h);
        let numeric_dd = central(|t| eval(t).1, h);
        let dp = SegmentDirection {
            rho_a: p0.va,
            rho_b: p0.vb,
            alpha_a: acc_p[0],
            alpha_b: acc_p[1],
        };
        let dq = SegmentDirection {
            rho_a: q0.va,
            rho_b: q0.vb,
            alpha_a: acc_q[0],
            alpha_b: acc_q[1],
        };
        let rate = pair_rate(&contact, &p0, &q0, &dp, &dq);
        assert!((rate.d - d_dot).abs() < 1e-12, "rate of d must be d'");
        assert!(
            (numeric_d - d_dot).abs() < 1e-6,
            "d' {d_dot} vs finite difference {numeric_d}"
        );
        // Skip samples where the closest pair switches between features within the stencil.
        let (_, _, c_minus) = eval(-h);
        let (_, _, c_plus) = eval(h);
        let same_feature = |c: &corobot_safety::geometry::CapsuleContact| {
            (c.s > 0.0 && c.s < 1.0) == (contact.s > 0.0 && contact.s < 1.0)
                && (c.t > 0.0 && c.t < 1.0) == (contact.t > 0.0 && contact.t < 1.0)
        };
        if !(same_feature(&c_minus) && same_feature(&c_plus)) {
            continue;
        }
        if contact.s > 0.0 && contact.s < 1.0 && contact.t > 0.0 && contact.t < 1.0 {
            interior += 1;
        }
        assert!(
            (rate.d_dot - numeric_dd).abs() < 1e-4 * (1.0 + numeric_dd.abs()),
            "d'' {} vs finite difference {numeric_dd} (s {}, t {})",
            rate.d_dot,
            contact.s,
            contact.t
        );
    }
    assert!(
        interior > 50,
        "too few interior-interior samples: {interior}"
    );
}

/// Material-point formula (closest points held fixed) differs from the exact rate when the
/// closest points slide: the regression this module exists for.
#[test]
fn sliding_closest_points_change_the_rate_of_d_dot() {
    // A point moving parallel to a long segment at height 1: d stays constant, so d'' = 0,
    // while a fixed material point on the segment would see the distance grow.
    let p = CapsuleMotion {
        a: Vec3::new(-5.0, 0.0, 0.0),
        b: Vec3::new(5.0, 0.0, 0.0),
        ..Default::default()
    };
    let q = CapsuleMotion {
        a: Vec3::new(0.0, 0.0, 1.0),
        b: Vec3::new(0.0, 0.0, 1.0),
        va: Vec3::x(),
        vb: Vec3::x(),
    };
    let contact = capsule_distance(&Capsule::new(p.a, p.b, 0.0), &Capsule::new(q.a, q.b, 0.0));
    let dq = SegmentDirection {
        rho_a: q.va,
        rho_b: q.vb,
        ..Default::default()
    };
    let rate = pair_rate(&contact, &p, &q, &SegmentDirection::default(), &dq);
    assert!(rate.d.abs() < 1e-15);
    assert!(
        rate.d_dot.abs() < 1e-12,
        "d'' = {} for a parallel pass",
        rate.d_dot
    );
}

/// Regression: the quadratic index `D - d^2 - k_d d'` fell again once capsules overlapped
/// (d < 0), so a robot already touching the human could push deeper with the constraint met
/// (campaign case A, status 1 at d = -0.05 m with the arm closing in). Both forms must fall
/// monotonically in `d` through contact, with `dphi/dd` matching finite differences.
#[test]
fn index_keeps_growing_as_overlapping_capsules_go_deeper() {
    let (dmin, gamma, d_dot) = (0.2, 1.0, -0.3);
    for index in [
        SafetyIndex::Quadratic { k_d: 0.5 },
        SafetyIndex::General { c: 2.0, k1: 0.5 },
        SafetyIndex::General { c: 1.5, k1: 1.0 },
    ] {
        let phi = |d: f64| index.evaluate(d, d_dot, dmin, gamma).phi;
        let mut previous = phi(-0.3);
        for k in 1..=600 {
            let d = -0.3 + k as f64 * 1e-3;
            assert!(phi(d) < previous, "{index:?}: phi not falling at d = {d}");
            previous = phi(d);
            if d.abs() > 1e-3 {
                let numeric = central(|e| phi(d + e), 1e-7);
                let analytic = index.evaluate(d, d_dot, dmin, gamma).dphi_dd;
                assert!(
                    (analytic - numeric).abs() < 1e-6,
                    "{index:?} at d = {d}: dphi/dd {analytic} vs {numeric}"
                );
            }
        }
    }
}
