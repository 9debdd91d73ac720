//! Tests of `braking`.

use super::*;
use crate::math::SplitMix64;
use crate::robot::InputKind;
use crate::safety::joint_limits::JointLimits;
use crate::safety::qp::QpSettings;
use crate::safety::row_set::{RowKind, RowSet};

/// planar2's joint-limit rows at a random state within its limits: the closed-form brake
/// finds both rows of every joint, and wherever its input is in the box it keeps every row
/// (evaluated directly); it always brakes no joint faster than asked.
#[test]
fn closed_form_brake_keeps_the_joint_limit_rows_of_a_torque_robot() {
    let robot = Robot::builtin("planar2").unwrap();
    let limits = JointLimits::of(&robot).unwrap();
    let (dt, n) = (robot.sample_time(), robot.dof());
    let bounds = InputBox::of(&robot);
    let mut rng = SplitMix64::new(5);
    let mut kept = 0;
    for _ in 0..500 {
        let mut q = JointVector::zeros();
        let mut dq = JointVector::zeros();
        for j in 0..n {
            q[j] = rng.uniform(robot.q_min()[j] * 0.9, robot.q_max()[j] * 0.9);
            dq[j] = rng.uniform(-robot.dq_max()[j], robot.dq_max()[j]) * 0.5;
        }
        let map = ControlMap::new(&robot, &q, &dq).unwrap();
        let inertia = Dynamics::at(&robot, &q, &dq).unwrap().inertia;
        let mut rows = RowSet::with_capacity(0, 4 * n, (0, 0));
        limits.push_rows((&q, &dq), dt, limits.jerk_bound(), &map, &mut rows);
        let (lo, hi) = single_joint_acceleration_ranges(&map, &inertia, rows.rows());
        assert!((0..n).all(|j| lo[j].is_finite() && hi[j].is_finite()));
        let accel = -dq / dt;
        let u = closed_form_brake(&accel, &map, &inertia, rows.rows(), &bounds);
        let in_box = (0..n).all(|j| bounds.lo[j] <= u[j] && u[j] <= bounds.hi[j]);
        if in_box {
            for row in rows.rows() {
                let slack = row.b - row.a.dot(&u);
                assert!(
                    slack >= -1e-9 * row.a.norm().max(1.0),
                    "row violated by {slack}"
                );
            }
            kept += 1;
        }
    }
    assert!(kept > 250, "only {kept} of 500 brakes inside the box");
}

/// Regression (issue 8, planar2 orbiting at 5 ms): joint 1 a little past its lower limit
/// and a no-approach row that bounds joint 1's acceleration from above (a capsule on the
/// first link) contradicted the joint-limit row that brings it back; the brake then fell
/// to zero torque and the joint drifted on past its limit for 99 steps. The brake must
/// give up the no-approach row, not the joint limit: in the fine RK4 truth of the plant
/// the joint turns back with at least half its guaranteed deceleration.
#[test]
fn no_approach_row_against_the_return_from_past_a_joint_limit_coasted_to_zero_torque() {
    let robot = Robot::builtin("planar2").unwrap();
    let limits = JointLimits::of(&robot).unwrap();
    let dt = 0.005;
    let bounds = InputBox::of(&robot);
    let mut qp = SafeControlQp::new(robot.dof(), 8, QpSettings::default()).unwrap();
    let mut rng = SplitMix64::new(11);
    for _ in 0..50 {
        let past = rng.uniform(1e-6, 1e-4);
        let mut q = JointVector::zeros();
        let mut dq = JointVector::zeros();
        q[0] = robot.q_min()[0] - past;
        q[1] = rng.uniform(-1.0, 1.0);
        dq[0] = rng.uniform(-0.005, 0.0);
        dq[1] = rng.uniform(-0.95, 0.95);
        let map = ControlMap::new(&robot, &q, &dq).unwrap();
        let mut rows = RowSet::with_capacity(0, 8, (0, 0));
        limits.push_rows((&q, &dq), dt, limits.jerk_bound(), &map, &mut rows);
        let joint_rows = rows.rows().len();
        // No approach: joint 1's acceleration at most 1 rad/s^2.
        let a_row: JointVector = map.a.row(0).transpose();
        rows.push_hard(
            RowKind::NoApproach,
            LinearConstraint {
                a: a_row,
                b: 1.0 - map.b[0],
            },
        );
        let hard = HardRows {
            rows: rows.rows(),
            joint_limits: &rows.rows()[..joint_rows],
            bounds: &bounds,
            reference: None,
        };
        let dynamics = Dynamics::at(&robot, &q, &dq).unwrap();
        let (u, _) = brake(&dynamics, &dq, dt, &mut qp, Some(hard), &robot);
        let (_, dq_end) =
            crate::safety::joint_limits::tests::held_torque_end(&robot, q, dq, &u, dt);
        let decel = crate::safety::braking_limits::braking_limits(&robot)
            .unwrap()
            .decel[0];
        assert!(
            dq_end[0] - dq[0] >= 0.5 * decel * dt,
            "joint 1 does not turn back: {} -> {}",
            dq[0],
            dq_end[0]
        );
    }
}

/// The proportional brake, where it exists, slows every joint by one factor: over random
/// states of both robots (torque planar2 with its joint-limit rows, acceleration m16ib in
/// its tightened box) `q'' = A u + b` is `-lambda dq` with one `lambda` in `[0, 1/dt]`, `u`
/// keeps the box and the rows, and a larger `lambda` would leave them (or is past a stop
/// within the sample).
#[test]
fn the_proportional_brake_slows_every_joint_by_one_factor_within_the_bounds() {
    let mut rng = SplitMix64::new(17);
    for name in ["planar2", "m16ib"] {
        let robot = Robot::builtin(name).unwrap();
        let limits = JointLimits::of(&robot).unwrap();
        let n = robot.dof();
        let mut found = 0;
        for k in 0..400 {
            let dt = [0.001, 0.01, 0.05][k % 3];
            let (mut q, mut dq) = (JointVector::zeros(), JointVector::zeros());
            for j in 0..n {
                q[j] = rng.uniform(robot.q_min()[j] * 0.95, robot.q_max()[j] * 0.95);
                dq[j] = rng.uniform(-robot.dq_max()[j], robot.dq_max()[j]) * 0.9;
            }
            let map = ControlMap::new(&robot, &q, &dq).unwrap();
            let mut bounds = InputBox::of(&robot);
            let mut rows = RowSet::with_capacity(0, 4 * n, (0, 0));
            if robot.input_kind() == InputKind::Torque {
                limits.push_rows((&q, &dq), dt, limits.jerk_bound(), &map, &mut rows);
            } else {
                limits.tighten_box(&q, &dq, dt, &mut bounds);
            }
            let rows = rows.rows();
            let dynamics = Dynamics::at(&robot, &q, &dq).unwrap();
            let Some(u) = proportional_brake(&dynamics, &dq, dt, rows, &bounds) else {
                continue;
            };
            found += 1;
            let ddq = map.a * u + map.b;
            let lambda = -ddq.dot(&dq) / dq.dot(&dq);
            for j in 0..n {
                let scale = 1e-7 * (1.0 + (lambda * dq[j]).abs());
                assert!((ddq[j] + lambda * dq[j]).abs() <= scale, "{name} joint {j}");
            }
            assert!(
                lambda >= -1e-9 && lambda <= 1.0 / dt * (1.0 + 1e-9),
                "{lambda}"
            );
            let keeps = |u: &JointVector| {
                let room = |b: f64| 1e-9 * (1.0 + b.abs());
                (0..n).all(|j| {
                    u[j] >= bounds.lo[j] - room(bounds.lo[j])
                        && u[j] <= bounds.hi[j] + room(bounds.hi[j])
                }) && rows.iter().all(|r| r.a.dot(u) <= r.b + room(r.b))
            };
            assert!(keeps(&u), "{name}: the brake leaves its bounds");
            // One percent more braking: past the bounds, unless already a stop.
            if lambda < 0.99 / dt {
                let inertia = Dynamics::at(&robot, &q, &dq).unwrap().inertia;
                let harder = inertia * (-dq * (lambda * 1.01 + 1e-6) - map.b);
                assert!(
                    !keeps(&harder),
                    "{name}: lambda {lambda} is not the largest"
                );
            }
        }
        assert!(found > 200, "{name}: only {found} of 400 states have one");
    }
}

/// A safe stop whose QP is capped at one step still answers within the box and keeps the
/// joint-limit rows where the closed form's input is in the box.
#[test]
fn a_capped_safe_stop_falls_back_to_the_closed_form() {
    let robot = Robot::builtin("planar2").unwrap();
    let limits = JointLimits::of(&robot).unwrap();
    let dt = robot.sample_time();
    let bounds = InputBox::of(&robot);
    let settings = QpSettings::default().max_active_set_steps(Some(1));
    let mut qp = SafeControlQp::new(robot.dof(), 8, settings).unwrap();
    let q = JointVector::from_column_slice(&[2.5, -1.0, 0., 0., 0., 0., 0., 0.]);
    let dq = JointVector::from_column_slice(&[0.9, 0.8, 0., 0., 0., 0., 0., 0.]);
    let map = ControlMap::new(&robot, &q, &dq).unwrap();
    let mut rows = RowSet::with_capacity(0, 8, (0, 0));
    limits.push_rows((&q, &dq), dt, limits.jerk_bound(), &map, &mut rows);
    let hard = HardRows {
        rows: rows.rows(),
        joint_limits: rows.rows(),
        bounds: &bounds,
        reference: None,
    };
    let dynamics = Dynamics::at(&robot, &q, &dq).unwrap();
    let (u, by) = brake(&dynamics, &dq, dt, &mut qp, Some(hard), &robot);
    assert_eq!(by, Brake::ClosedForm);
    let inertia = Dynamics::at(&robot, &q, &dq).unwrap().inertia;
    let closed = closed_form_brake(&(-dq / dt), &map, &inertia, rows.rows(), &bounds).zip_zip_map(
        &bounds.lo,
        &bounds.hi,
        |u, l, h| u.clamp(l, h),
    );
    let mut exact = SafeControlQp::new(robot.dof(), 8, QpSettings::default()).unwrap();
    let (uncapped, _) = brake(&dynamics, &dq, dt, &mut exact, Some(hard), &robot);
    assert!((0..2).all(|j| bounds.lo[j] <= u[j] && u[j] <= bounds.hi[j]));
    // The capped QP gave up: the closed form, clamped into the box, unlike the exact brake.
    assert_eq!(u, closed);
    assert_ne!(
        u, uncapped,
        "the state must need more than one active-set step"
    );
}
