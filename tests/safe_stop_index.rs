//! The safety index a safe stop reports before any pair is evaluated: that of a pair at
//! contact and at rest (`d = 0`, `d' = 0`) for the configured index form, from the paper's
//! formulas evaluated here (eq. 7: `D - d^2 - k_d d'` with `D = dmin^2 (1 + gamma)`, and
//! `1 + gamma - (d / dmin)^c - k1 d' / dmin`).

use corobot_safety::geometry::Vec3;
use corobot_safety::robot::Robot;
use corobot_safety::safety::{Controller, ControllerInputs, SafetyIndex, SafetySettings, Status};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

/// The index at contact and at rest, written from the formulas, with the largest capsule
/// minimum distance `dmin`.
fn index_at_contact(index: SafetyIndex, dmin: f64, gamma: f64) -> f64 {
    match index {
        SafetyIndex::Quadratic { .. } => dmin * dmin * (1.0 + gamma),
        SafetyIndex::General { .. } => 1.0 + gamma,
    }
}

/// Regression: a stop on invalid input reported `dmin^2 (1 + gamma)`, the quadratic index at
/// contact, whatever the configured form; for the general form the index at contact is
/// `1 + gamma`. Over both robots, random gains, margins and per-capsule distances, and every
/// kind of invalid input the step refuses.
#[test]
fn a_general_index_stop_reported_the_quadratic_contact_value() {
    let mut rng = StdRng::seed_from_u64(7);
    let mut checked = [0usize; 2];
    for (name, capsules) in [("m16ib", 10), ("planar2", 1)] {
        let robot = Robot::builtin(name).unwrap();
        for k in 0..40 {
            let general = k % 2 == 1;
            let index = if general {
                SafetyIndex::General {
                    c: rng.gen_range(1.1..4.0),
                    k1: rng.gen_range(0.1..3.0),
                }
            } else {
                SafetyIndex::Quadratic {
                    k_d: rng.gen_range(0.1..3.0),
                }
            };
            let gamma = rng.gen_range(0.01..2.0);
            let min_distance: Vec<f64> = (0..capsules).map(|_| rng.gen_range(0.05..0.5)).collect();
            let dmin = min_distance.iter().copied().fold(0.0, f64::max);
            let settings = SafetySettings::new(vec![0.1; capsules], min_distance, 0.05)
                .index(index)
                .gamma(gamma);
            let mut controller = Controller::new(robot.clone(), settings).unwrap();
            let mut inputs = ControllerInputs::new(capsules);
            let bad = rng.gen_range(0..3);
            match bad {
                0 => inputs.q[0] = f64::NAN,
                1 => inputs.dq[0] = 1e6,
                _ => inputs.human[0].va = Vec3::new(1e3, 0.0, 0.0),
            }
            let out = controller.step(&inputs);
            assert_eq!(out.status, Status::InvalidInput, "{name}, case {bad}");
            let expected = index_at_contact(index, dmin, gamma);
            assert!(
                (out.phi - expected).abs() <= 1e-12 * expected.abs(),
                "{name} {index:?}: phi {} at contact, expected {expected}",
                out.phi
            );
            assert_eq!((out.d, out.d_dot), (0.0, 0.0));
            assert!(out.u.iter().all(|x| x.is_finite()));
            checked[usize::from(general)] += 1;
        }
    }
    assert_eq!(checked, [40, 40]);
}
