//! Tests of `controller`.

use super::*;
use crate::math::SplitMix64;
use crate::safety::qp::{unconstrained_answer, QpPath};
use crate::safety::relaxation::{solve_relaxing, QpTerms};

/// The pass-through attempt answers what the relaxation ladder and the QP answer for the
/// same empty problem, bit for bit, with the same solve record; and it declines whenever
/// `u_ref` leaves the box (then the QP must work).
#[test]
fn pass_through_is_the_qp_answer_without_rows() {
    let robot = Robot::builtin("m16ib").unwrap();
    let settings = SafetySettings::new(vec![0.1], vec![0.3], 0.01);
    let mut controller = Controller::new(robot.clone(), settings.clone()).unwrap();
    let mut rng = SplitMix64::new(5);
    let (mut taken, mut declined) = (0, 0);
    for _ in 0..2000 {
        let mut bounds = InputBox::of(&robot);
        let mut u_ref = JointVector::zeros();
        for j in 0..robot.dof() {
            let (a, b) = (rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0));
            (bounds.lo[j], bounds.hi[j]) = (a.min(b), a.max(b));
            // Inside mostly, on a bound or outside now and then; -0.0 too.
            u_ref[j] = match rng.next_u64() % 8 {
                0 => bounds.lo[j],
                1 => bounds.hi[j] + 1e-3,
                2 => -0.0,
                _ => rng.uniform(bounds.lo[j], bounds.hi[j]),
            };
        }
        let work = &mut controller.work;
        work.problem.rows.clear();
        let shortcut = unconstrained_answer(&u_ref, &bounds.lo, &bounds.hi, robot.dof());
        let weight = *work.frame.dynamics.qp_weight();
        let terms = QpTerms {
            weight: &weight,
            u_ref: &u_ref,
            bounds: &bounds,
        };
        let mut record = SolveRecord::default();
        let (qp, rows) = (&mut work.qp, &mut work.problem.rows);
        let solved = solve_relaxing(qp, rows, &settings, terms, &mut record);
        match shortcut {
            Some(u) => {
                let solved = solved.expect("the QP solves an empty problem");
                let bits = |v: &JointVector| v.map(f64::to_bits);
                assert_eq!(bits(&u), bits(&solved.u));
                assert!(!solved.relaxed);
                assert_eq!(record.path, Some(QpPath::Unconstrained));
                assert_eq!(record.solves, 1);
                taken += 1;
            }
            None => declined += 1,
        }
    }
    assert!(
        taken > 100 && declined > 100,
        "{taken} taken, {declined} declined"
    );
}

/// Regression (issue 23, planar2 at a 200 ms communication step): the joint-limit rows moved
/// the speed limit in by the drift bound of a held torque, half of it at 200 ms, so the arm
/// never ran faster than half its limit. Now a step measures the drift of its own answer: from
/// random states and baseline torques (the human far), the answer held over the sample on a
/// fine integration of the dynamics (the test's own RK4) ends viable, and the joints still
/// reach most of their speed limit.
#[test]
fn planar2_at_long_samples_kept_only_half_its_speed_limit() {
    use super::super::joint_limits::tests::held_torque_end;
    let robot = Robot::builtin("planar2").unwrap();
    let mut rng = SplitMix64::new(23);
    for dt in [0.05, 0.1, 0.2] {
        let settings = SafetySettings::new(vec![0.1], vec![0.2], dt);
        let mut controller = Controller::new(robot.clone(), settings).unwrap();
        let limits = controller.model().limits.clone();
        let mut inputs = ControllerInputs::new(1);
        inputs.human[0].a = crate::geometry::Vec3::new(50.0, 50.0, 0.0);
        inputs.human[0].b = crate::geometry::Vec3::new(50.0, 50.0, 1.0);
        let mut fastest: f64 = 0.0;
        for _ in 0..400 {
            for j in 0..2 {
                let range = limits.range(j);
                inputs.q[j] = rng.uniform(range.q_min + 0.5, range.q_max - 0.5);
                inputs.dq[j] = rng.uniform(-range.dq_max, range.dq_max);
                inputs.u_ref[j] = robot.u_max()[j]
                    * if rng.next_u64().is_multiple_of(2) {
                        1.0
                    } else {
                        -1.0
                    };
            }
            if !(0..2).all(|j| {
                limits
                    .range(j)
                    .is_viable(inputs.q[j], inputs.dq[j], dt, 0.0)
            }) {
                continue;
            }
            let u = controller.step(&inputs).u;
            let (q_end, dq_end) = held_torque_end(&robot, inputs.q, inputs.dq, &u, dt);
            for j in 0..2 {
                let range = limits.range(j);
                assert!(
                    range.is_viable(q_end[j], dq_end[j], dt, 1e-6),
                    "dt {dt}, joint {j}: end ({}, {}) not viable",
                    q_end[j],
                    dq_end[j]
                );
                fastest = fastest.max(dq_end[j].abs() / range.dq_max);
            }
        }
        assert!(
            fastest > 0.9,
            "dt {dt}: fastest end speed {fastest} of the limit"
        );
    }
}
