//! Tests of `qp`.

use super::*;
use crate::math::SplitMix64;

/// Random problems of `rows` rows in 6 variables, infeasible at first; then the same rows
/// with loosened right-hand sides. Wherever the first solve's certificate claims the
/// loosened problem infeasible, the interior-point solver (an independent method) finds it
/// infeasible too and the dual active set answers nothing; the claim is made for some of
/// the loosened problems and for none of those the dual active set solves.
#[test]
fn infeasibility_certificate_only_claims_infeasible_problems() {
    let n = 6;
    let mut rng = SplitMix64::new(23);
    let mut exact = SafeControlQp::new(n, 16, QpSettings::default()).unwrap();
    let reference_settings = QpSettings::default().method(QpMethod::InteriorPointOnly);
    let mut reference = SafeControlQp::new(n, 16, reference_settings).unwrap();
    let weight = JointMatrix::identity();
    let (lo, hi) = (JointVector::repeat(-1.0), JointVector::repeat(1.0));
    let random = |rng: &mut SplitMix64, scale: f64| {
        JointVector::from_fn(|j, _| {
            if j < n {
                rng.uniform(-scale, scale)
            } else {
                0.0
            }
        })
    };
    let (mut claimed, mut solved, mut infeasible_starts) = (0, 0, 0);
    for _ in 0..400 {
        let u_ref = random(&mut rng, 0.5);
        // Rows that ask a^T u <= -c with c large: often contradictory with the box.
        let mut rows: Vec<LinearConstraint> = (0..8)
            .map(|_| {
                let a = random(&mut rng, 1.0);
                let b = -rng.uniform(0.0, 2.0) * a.norm();
                LinearConstraint::new(a, b)
            })
            .collect();
        if exact.solve(&weight, &u_ref, &rows, &lo, &hi) != Err(QpError::Infeasible) {
            continue;
        }
        infeasible_starts += 1;
        for _ in 0..6 {
            let loosen = rng.uniform(0.0, 1.5);
            for row in rows.iter_mut() {
                row.b += loosen * rng.next_f64() * row.a.norm();
            }
            let claim = exact.proves_infeasible(&u_ref, &rows, &lo, &hi, 1e-8);
            let answer = exact.solve(&weight, &u_ref, &rows, &lo, &hi);
            if claim {
                claimed += 1;
                assert!(answer.is_err(), "claimed infeasible, solved: {answer:?}");
                let independent = reference.solve(&weight, &u_ref, &rows, &lo, &hi);
                assert_eq!(independent, Err(QpError::Infeasible));
            }
            if answer.is_ok() {
                solved += 1;
                break;
            }
        }
    }
    assert!(
        infeasible_starts > 50 && claimed > 20 && solved > 20,
        "{infeasible_starts} infeasible starts, {claimed} claims, {solved} solved"
    );
}

/// A reference control and 20 rows on `n` joints that a random control near it keeps,
/// most of them broken at the reference.
fn rows_kept_by_a_random_control(
    rng: &mut SplitMix64,
    n: usize,
) -> (JointVector, Vec<LinearConstraint>) {
    let mut random = |scale: f64| {
        JointVector::from_fn(|j, _| {
            if j < n {
                rng.uniform(-scale, scale)
            } else {
                0.0
            }
        })
    };
    let u_star = random(1.0);
    let u_ref = u_star + random(2.0);
    let rows: Vec<LinearConstraint> = (0..20)
        .map(|_| {
            let a = random(1.0);
            let b = a.dot(&u_star) + 0.1 * random(1.0)[0].abs();
            LinearConstraint::new(a, b)
        })
        .collect();
    (u_ref, rows)
}

/// A solve that needs `s` dual active-set steps reports them; with the step limit at
/// `s` it answers the same control bit for bit, at `s - 1` it stops at that cap (and
/// reports it as the steps taken); clearing the limit restores the settings' cap.
#[test]
fn step_limit_caps_each_solve_and_reports_its_steps() {
    let n = 6;
    let mut rng = SplitMix64::new(31);
    let mut qp = SafeControlQp::new(n, 24, QpSettings::default()).unwrap();
    let weight = JointMatrix::identity();
    let (lo, hi) = (JointVector::repeat(-5.0), JointVector::repeat(5.0));
    let mut limited = 0;
    for _ in 0..300 {
        let (u_ref, rows) = rows_kept_by_a_random_control(&mut rng, n);
        let problem = QpProblem {
            weight: &weight,
            u_ref: &u_ref,
            rows: &rows,
            lo: &lo,
            hi: &hi,
        };
        let Ok(free) = qp.solve_control(&problem) else {
            continue;
        };
        let steps = qp.last_active_set_steps();
        assert_eq!(
            steps,
            if free.path == QpPath::ActiveSet {
                free.iterations
            } else {
                0
            }
        );
        if steps < 2 {
            continue;
        }
        qp.set_step_limit(Some(steps));
        let same = qp.solve_control(&problem).unwrap();
        assert_eq!(same.u.map(f64::to_bits), free.u.map(f64::to_bits));
        qp.set_step_limit(Some(steps - 1));
        let capped = qp.solve_control(&problem);
        assert_eq!(capped, Err(QpError::StepCapReached(steps - 1)));
        assert_eq!(qp.last_active_set_steps(), steps - 1);
        qp.set_step_limit(None);
        assert!(qp.solve_control(&problem).is_ok());
        limited += 1;
    }
    assert!(limited > 50, "{limited} problems needed two steps or more");
}
