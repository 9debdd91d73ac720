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
