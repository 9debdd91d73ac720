//! Tests of the joint limits and of the braking characterisation they take.

use super::*;
use crate::math::SplitMix64;
use crate::safety::braking_limits::braking_limits;

/// Integrate `q'' = f(q, q', u)` with the torque held over `dt` (fine RK4): the truth.
pub(in crate::safety) fn held_torque_end(
    robot: &Robot,
    q: JointVector,
    dq: JointVector,
    u: &JointVector,
    dt: f64,
) -> (JointVector, JointVector) {
    let steps = 200;
    let h = dt / steps as f64;
    let f = |q: &JointVector, dq: &JointVector| robot.forward_dynamics(q, dq, u).unwrap();
    let (mut q, mut dq) = (q, dq);
    for _ in 0..steps {
        let (k1q, k1v) = (dq, f(&q, &dq));
        let (k2q, k2v) = (
            dq + k1v * (h / 2.0),
            f(&(q + k1q * (h / 2.0)), &(dq + k1v * (h / 2.0))),
        );
        let (k3q, k3v) = (
            dq + k2v * (h / 2.0),
            f(&(q + k2q * (h / 2.0)), &(dq + k2v * (h / 2.0))),
        );
        let (k4q, k4v) = (dq + k3v * h, f(&(q + k3q * h), &(dq + k3v * h)));
        q += (k1q + k2q * 2.0 + k3q * 2.0 + k4q) * (h / 6.0);
        dq += (k1v + k2v * 2.0 + k3v * 2.0 + k4v) * (h / 6.0);
    }
    (q, dq)
}

/// Regression (issue 8, a 200 ms communication step on planar2): the speed rows held the
/// start-of-sample acceleration to the full speed limit, and under the held torque the
/// speed drifted past it by the end of the sample. A speed that the rows allow at the end
/// of the sample (predicted with the start acceleration) must be within the limit in the
/// fine RK4 truth of the plant, from random states up to the speed limit.
#[test]
fn held_torque_drift_past_the_speed_limit_within_one_long_sample() {
    let robot = Robot::builtin("planar2").unwrap();
    let limits = JointLimits::of(&robot).unwrap();
    let mut rng = SplitMix64::new(21);
    let mut checked = 0;
    for dt in [0.01, 0.05, 0.1, 0.2] {
        for _ in 0..2000 {
            let draw = |rng: &mut SplitMix64, m: f64| m * (2.0 * rng.next_f64() - 1.0);
            let q = JointVector::from_fn(|j, _| if j < 2 { draw(&mut rng, 3.0) } else { 0.0 });
            let dq = JointVector::from_fn(|j, _| {
                if j < 2 {
                    draw(&mut rng, limits.ranges[j].dq_max)
                } else {
                    0.0
                }
            });
            let u = JointVector::from_fn(|j, _| {
                if j < 2 {
                    robot.u_max()[j] * if rng.next_f64() < 0.5 { -1.0 } else { 1.0 }
                } else {
                    0.0
                }
            });
            let ddq = robot.forward_dynamics(&q, &dq, &u).unwrap();
            let (_, dq_end) = held_torque_end(&robot, q, dq, &u, dt);
            for j in 0..2 {
                let allowed = limits.drift_safe_range(j, dt, limits.jerk[j]).dq_max;
                if (dq[j] + ddq[j] * dt).abs() > allowed {
                    continue;
                }
                checked += 1;
                let limit = limits.ranges[j].dq_max;
                assert!(
                    dq_end[j].abs() <= limit + 1e-9,
                    "joint {j}, dt {dt}: end speed {} beyond {limit}",
                    dq_end[j]
                );
            }
        }
    }
    assert!(checked > 4000, "only {checked} samples within the rows");
}

/// The default look-ahead is the stop from the enforced speed limit at the input bound
/// alone: `dq_max / u_max` for an acceleration robot; for a torque robot no shorter than
/// that stop at the inertia of any sampled posture (`M_jj(q)`, by the CRBA) and no longer
/// than the stop at the guaranteed deceleration, which keeps a reserve for coupling.
#[test]
fn the_default_look_ahead_is_the_stop_at_the_input_bound() {
    let m16ib = Robot::builtin("m16ib").unwrap();
    let limits = JointLimits::of(&m16ib).unwrap();
    let direct = (0..m16ib.dof())
        .map(|j| m16ib.dq_max()[j] / m16ib.u_max()[j])
        .fold(0.0, f64::max);
    assert!((limits.nominal_stopping_time() - direct).abs() < 1e-12);
    let planar = Robot::builtin("planar2").unwrap();
    let limits = JointLimits::of(&planar).unwrap();
    let braking = braking_limits(&planar).unwrap();
    let mut rng = SplitMix64::new(3);
    for _ in 0..200 {
        let q = JointVector::from_fn(|j, _| if j < 2 { rng.uniform(-3.1, 3.1) } else { 0.0 });
        let m = planar.mass_matrix(&q).unwrap();
        for j in 0..2 {
            let stop = braking.dq_max[j] * m[(j, j)] / planar.u_max()[j];
            assert!(limits.nominal_stopping_time() >= stop * (1.0 - 1e-9));
        }
    }
    assert!(limits.nominal_stopping_time() < limits.stopping_time());
    println!(
        "planar2: {:.3} s at the input bound, {:.3} s at the guaranteed deceleration",
        limits.nominal_stopping_time(),
        limits.stopping_time()
    );
}

#[test]
fn the_drift_margin_covers_the_held_torque_plant_of_planar2() {
    let robot = Robot::builtin("planar2").unwrap();
    let limits = JointLimits::of(&robot).unwrap();
    let mut rng = SplitMix64::new(8);
    for dt in [0.01, 0.05, 0.1] {
        for _ in 0..300 {
            let draw = |rng: &mut SplitMix64, m: f64| m * (2.0 * rng.next_f64() - 1.0);
            let q = JointVector::from_fn(|j, _| if j < 2 { draw(&mut rng, 3.0) } else { 0.0 });
            let dq = JointVector::from_fn(|j, _| if j < 2 { draw(&mut rng, 1.0) } else { 0.0 });
            let u = JointVector::from_fn(|j, _| {
                if j < 2 {
                    draw(&mut rng, robot.u_max()[j])
                } else {
                    0.0
                }
            });
            let ddq = robot.forward_dynamics(&q, &dq, &u).unwrap();
            let (q_end, dq_end) = held_torque_end(&robot, q, dq, &u, dt);
            for j in 0..2 {
                let range = limits.ranges[j];
                // Error of q + S(v) at the end against the constant-acceleration prediction.
                let (q_pred, v_pred) = (
                    q[j] + dq[j] * dt + 0.5 * ddq[j] * dt * dt,
                    dq[j] + ddq[j] * dt,
                );
                let slope = range.dq_max / range.decel + 0.5 * dt;
                let error = (q_end[j] - q_pred).abs() + slope * (dq_end[j] - v_pred).abs();
                let margin = range.q_max - limits.drift_safe_range(j, dt, limits.jerk[j]).q_max;
                assert!(
                    error <= margin,
                    "joint {j}, dt {dt}: error {error} > margin {margin}"
                );
            }
        }
    }
}
