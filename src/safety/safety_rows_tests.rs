//! Tests of the safety rows and of the no-approach rows' braking allowance.

use super::*;
use crate::geometry::{capsule_distance, Capsule};
use crate::math::SplitMix64;
use crate::robot::JointMatrix;
use crate::safety::no_approach::braking_allowance;

/// A random 3-vector with entries in `[-scale, scale]`.
fn vec3(rng: &mut SplitMix64, scale: f64) -> Vec3 {
    Vec3::from_fn(|_, _| rng.uniform(-scale, scale))
}

/// A refined robot capsule with random endpoint Jacobians, a control map whose entries span
/// six decades (so that sums cancel), a baseline control, and the joint count.
fn random_jacobians_and_map(
    rng: &mut SplitMix64,
) -> (RobotCapsuleState, JointMatrix, JointVector, usize) {
    let dof = 1 + (rng.next_u64() % 8) as usize;
    let spread = 10f64.powf(rng.uniform(-3.0, 3.0));
    let mut state = RobotCapsuleState {
        moving: true,
        refined: true,
        ..RobotCapsuleState::at_rest()
    };
    let mut a = JointMatrix::zeros();
    let mut u_ref = JointVector::zeros();
    for j in 0..dof {
        for r in 0..3 {
            state.jac_a[(r, j)] = rng.uniform(-2.0, 2.0);
            state.jac_b[(r, j)] = rng.uniform(-2.0, 2.0);
        }
        for k in 0..dof {
            a[(k, j)] = rng.uniform(-1.0, 1.0) * spread.powf(rng.uniform(-1.0, 1.0));
        }
        u_ref[j] = rng.uniform(-100.0, 100.0);
    }
    (state, a, u_ref, dof)
}

/// The forward test before the gain is built never skips a pair whose row the exact sum
/// `phi + h (c + a^T u_ref)` (+ worst case) asks for, with that sum put at zero to the
/// last few ulps, over random Jacobians, control maps (entries over six decades, so that
/// the sum cancels), inputs, contacts, gains and horizons; and it skips the pairs below
/// zero by a millionth of their scale (not vacuous).
#[test]
fn forward_test_before_the_gain_never_skips_a_needed_row() {
    let mut rng = SplitMix64::new(31);
    let (mut kept_at_zero, mut skipped_below) = (0, 0);
    let cases = 20000;
    for case in 0..cases {
        let (state, a, u_ref, dof) = random_jacobians_and_map(&mut rng);
        let robot = Capsule::new(vec3(&mut rng, 1.0), vec3(&mut rng, 1.0), 0.1);
        let human = Capsule::new(vec3(&mut rng, 2.0), vec3(&mut rng, 2.0), 0.1);
        let contact = capsule_distance(&robot, &human);
        let kappa = rng.uniform(0.01, 20.0);
        let map = ControlMap::general(a, JointVector::zeros(), dof);
        let (_, gain) = gain_along_normal(&state, &contact, &map);
        let exact_input = (gain * kappa).dot(&u_ref);
        let input = EndpointInput::of(&state, &(a * u_ref), &(a.abs() * u_ref.abs()));
        let (input_rate, input_bound) = input.along(&contact, kappa);
        let horizon = rng.uniform(0.001, 1.0);
        let rate_offset = rng.uniform(-10.0, 10.0);
        let dev = if case % 2 == 0 {
            0.0
        } else {
            rng.uniform(0.0, 1.0)
        };
        let zero_phi = -(horizon * (rate_offset + exact_input)) - dev;
        let terms = |phi: f64| PairTerms {
            phi,
            rate_offset,
            dphi_ddot: -kappa,
            input_rate,
            input_bound,
            uncertainty: Uncertainty {
                next: dev,
                ..Uncertainty::default()
            },
        };
        for ulps in -4i64..=4 {
            let phi = f64::from_bits((zero_phi.to_bits() as i64 + ulps) as u64);
            let exact = phi + horizon * (rate_offset + exact_input) + dev;
            if exact >= 0.0 {
                kept_at_zero += 1;
                assert!(
                    terms(phi).forward_may_reach_zero(horizon),
                    "case {case}: exact {exact:e} >= 0 skipped"
                );
            }
        }
        let scale = zero_phi.abs() + horizon * (rate_offset.abs() + input_bound) + dev;
        let below = zero_phi - 1e-6 * scale;
        skipped_below += !terms(below).forward_may_reach_zero(horizon) as usize;
    }
    assert!(kept_at_zero > cases, "only {kept_at_zero} cases at zero");
    assert_eq!(skipped_below, cases, "cases below zero kept");
}

/// The acceleration robots' gain, formed column by column, is the general path's
/// `A^T J_c^T n` with `A` the identity (equal values, zero signs aside) for random
/// Jacobians on 1 to 8 joints and random contacts; both add no drift.
#[test]
fn identity_gain_is_the_matrix_product() {
    let mut rng = SplitMix64::new(37);
    let robot = crate::robot::Robot::builtin("m16ib").unwrap();
    let posture = robot.home();
    for case in 0..2000 {
        let dof = if case % 4 == 0 {
            6
        } else {
            1 + (rng.next_u64() % 8) as usize
        };
        let mut state = RobotCapsuleState {
            moving: true,
            refined: true,
            ..RobotCapsuleState::at_rest()
        };
        for j in 0..dof {
            for r in 0..3 {
                state.jac_a[(r, j)] = rng.uniform(-2.0, 2.0);
                state.jac_b[(r, j)] = rng.uniform(-2.0, 2.0);
            }
        }
        let robot_capsule = Capsule::new(vec3(&mut rng, 1.0), vec3(&mut rng, 1.0), 0.1);
        let human = Capsule::new(vec3(&mut rng, 2.0), vec3(&mut rng, 2.0), 0.1);
        let contact = capsule_distance(&robot_capsule, &human);
        let mut a = JointMatrix::zeros();
        for j in 0..dof {
            a[(j, j)] = 1.0;
        }
        let general = ControlMap::general(a, JointVector::zeros(), dof);
        let (drift, expected) = gain_along_normal(&state, &contact, &general);
        let identity = if dof == 6 {
            ControlMap::new(&robot, &posture, &JointVector::zeros()).unwrap()
        } else {
            ControlMap::identity(dof)
        };
        assert!(identity.is_identity());
        let (none, gain) = gain_along_normal(&state, &contact, &identity);
        assert_eq!(gain, expected, "case {case}, {dof} joints");
        assert_eq!((drift, none), (Vec3::zeros(), Vec3::zeros()));
    }
}

/// Whether a robot closing at `now` (m/s) and at `v0` after this sample, on a human
/// approaching at `human` (m/s), stops closing before the `gap` (m) is used up, braking at
/// `decel` from the next sample of `dt` on: the discrete motion itself, step by step, this
/// sample at constant acceleration from `now` to `v0`, or at `v0` throughout where that
/// covers more (the linear model of the sample does not know how the speed gets there).
fn stops_within(v0: f64, gap: f64, decel: f64, human: f64, now: f64, dt: f64) -> bool {
    let (mut v, mut left) = (v0, gap - dt * (v0.max(0.5 * (now + v0)) + human));
    while v > 0.0 {
        let next = (v - decel * dt).max(0.0);
        // Exact distance over the sample at constant deceleration.
        let t_stop = (v / decel).min(dt);
        left -= v * t_stop - 0.5 * decel * t_stop * t_stop + human * t_stop;
        v = next;
    }
    left >= -1e-9
}

/// The allowance is the braking curve: a robot at it stops within the gap while the
/// human keeps coming, and one a little faster does not (simulated, over a family of
/// gaps, decelerations, human speeds, closing speeds now and samples).
#[test]
fn the_braking_allowance_is_the_largest_speed_that_stops_within_the_gap() {
    for dt in [0.001, 0.01, 0.05] {
        for decel in [0.5, 2.0, 10.0] {
            for human in [0.0, 0.5, 1.6] {
                for now in [0.0, 0.1, 0.4] {
                    for gap in [0.0, 0.002, 0.01, 0.1, 0.5] {
                        check_braking_allowance(gap, decel, human, now, dt);
                    }
                }
            }
        }
    }
    assert_eq!(braking_allowance(0.0, 3.0, 0.0, 0.0, 0.01), 0.0);
    assert_eq!(braking_allowance(0.2, 0.0, 0.0, 0.0, 0.01), 0.0);
    // A separating arm is counted as still: its allowance is that of one at rest.
    let still = braking_allowance(0.05, 3.0, 0.2, 0.0, 0.01);
    assert_eq!(braking_allowance(0.05, 3.0, 0.2, -0.3, 0.01), still);
}

/// One case of the braking-allowance family: at the allowance the arm stops within the gap
/// (zero where this sample alone uses it up), a little over it does not, and the human's
/// approach and the arm's closing speed now only ever take allowance away.
fn check_braking_allowance(gap: f64, decel: f64, human: f64, now: f64, dt: f64) {
    let v = braking_allowance(gap, decel, human, now, dt);
    let case = format!("dt {dt} a {decel} human {human} now {now} gap {gap}: {v}");
    let this_sample = dt * (human + 0.5 * now);
    if gap >= this_sample {
        assert!(stops_within(v, gap, decel, human, now, dt), "{case}");
    } else {
        assert_eq!(v, 0.0, "{case}");
    }
    let over = v * 1.05 + 0.02;
    if v > 0.0 || gap > this_sample + 0.01 {
        assert!(!stops_within(over, gap, decel, human, now, dt), "{case}");
    }
    assert!(
        v <= braking_allowance(gap, decel, 0.0, now, dt) + 1e-12,
        "{case}"
    );
    assert!(
        v <= braking_allowance(gap, decel, human, 0.0, dt) + 1e-12,
        "{case}"
    );
}
