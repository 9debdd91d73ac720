//! The modification QP against KKT conditions and an independent brute-force active-set oracle.

use corobot_safety::robot::{JointMatrix, JointVector};
use corobot_safety::safety::qp::{
    LinearConstraint, QpError, QpMethod, QpPath, QpSettings, QpSolution, SafeControlQp,
};
use nalgebra::{DMatrix, DVector};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

const KKT_TOL: f64 = 1e-8;

/// One random problem, with a known feasible point so it is feasible by construction.
struct Problem {
    n: usize,
    q: JointMatrix,
    u_ref: JointVector,
    rows: Vec<LinearConstraint>,
    lo: JointVector,
    hi: JointVector,
}

fn random_spd(rng: &mut StdRng, n: usize) -> JointMatrix {
    let mut b = JointMatrix::zeros();
    for i in 0..n {
        for j in 0..n {
            b[(i, j)] = rng.gen_range(-1.0..1.0);
        }
    }
    let mut q = b * b.transpose();
    for i in 0..n {
        q[(i, i)] += rng.gen_range(0.05..1.0);
    }
    q
}

fn random_problem(rng: &mut StdRng) -> Problem {
    let n = rng.gen_range(1..=6);
    let q = random_spd(rng, n);
    let mut lo = JointVector::zeros();
    let mut hi = JointVector::zeros();
    let mut inside = JointVector::zeros();
    let mut u_ref = JointVector::zeros();
    for j in 0..n {
        lo[j] = rng.gen_range(-3.0..-0.5);
        hi[j] = rng.gen_range(0.5..3.0);
        inside[j] = rng.gen_range(lo[j] * 0.5..hi[j] * 0.5);
        u_ref[j] = rng.gen_range(-4.0..4.0);
    }
    let row_count = rng.gen_range(1..=6);
    let rows = (0..row_count)
        .map(|_| {
            let mut a = JointVector::zeros();
            for j in 0..n {
                a[j] = rng.gen_range(-2.0..2.0);
            }
            let b = a.dot(&inside) + rng.gen_range(0.01..2.0);
            LinearConstraint::new(a, b)
        })
        .collect();
    Problem {
        n,
        q,
        u_ref,
        rows,
        lo,
        hi,
    }
}

impl Problem {
    fn cost(&self, u: &JointVector) -> f64 {
        let d = (u - self.u_ref).rows(0, self.n).into_owned();
        let qn = self.q.view((0, 0), (self.n, self.n));
        (d.transpose() * qn * &d)[(0, 0)]
    }

    /// Every constraint (rows, upper bounds, lower bounds) as (a, b) with a^T u <= b.
    fn all_constraints(&self) -> Vec<(DVector<f64>, f64)> {
        let n = self.n;
        let mut out: Vec<(DVector<f64>, f64)> = self
            .rows
            .iter()
            .map(|r| (DVector::from_iterator(n, r.a.iter().take(n).copied()), r.b))
            .collect();
        for j in 0..n {
            out.push((
                DVector::from_fn(n, |k, _| if k == j { 1.0 } else { 0.0 }),
                self.hi[j],
            ));
        }
        for j in 0..n {
            out.push((
                DVector::from_fn(n, |k, _| if k == j { -1.0 } else { 0.0 }),
                -self.lo[j],
            ));
        }
        out
    }

    fn solve(&self, settings: QpSettings) -> Result<QpSolution, QpError> {
        let mut qp = SafeControlQp::new(self.n, self.rows.len().max(8), settings).unwrap();
        qp.solve(&self.q, &self.u_ref, &self.rows, &self.lo, &self.hi)
    }
}

/// Brute force: subsets of constraints as equalities, by increasing size; the KKT point of the
/// equality-constrained problem that is feasible, has non-negative multipliers and the lowest
/// cost. The QP is strictly convex, so any such point is the global optimum: the search stops
/// after the first size that has one. Returns (u, active set size).
///
/// On a set W the KKT system is solved through its Schur complement:
/// `(A_W Q^-1 A_W^T) lambda = A_W u_ref - b_W`, `u = u_ref - Q^-1 A_W^T lambda`.
fn oracle(p: &Problem) -> (DVector<f64>, usize) {
    let n = p.n;
    let cons = p.all_constraints();
    let qn = DMatrix::from_fn(n, n, |i, j| p.q[(i, j)]);
    let q_inv = qn.clone().try_inverse().expect("Q is SPD");
    let uref = DVector::from_iterator(n, p.u_ref.iter().take(n).copied());
    let steps: Vec<DVector<f64>> = cons.iter().map(|(a, _)| &q_inv * a).collect();
    let gram = DMatrix::from_fn(cons.len(), cons.len(), |i, j| cons[i].0.dot(&steps[j]));
    let excess: Vec<f64> = cons.iter().map(|(a, b)| a.dot(&uref) - b).collect();
    let bound_joint = |i: usize| (i >= p.rows.len()).then(|| (i - p.rows.len()) % n);
    for size in 0..=n {
        let mut best: Option<(f64, DVector<f64>)> = None;
        for_each_subset(cons.len(), size, &mut Vec::new(), 0, &mut |set| {
            // Both bounds of one joint cannot be active (lo < hi).
            let joints: Vec<usize> = set.iter().filter_map(|&i| bound_joint(i)).collect();
            if (1..joints.len()).any(|k| joints[..k].contains(&joints[k])) {
                return;
            }
            let Some(lambda) = solve_small(&gram, &excess, set) else {
                return;
            };
            if lambda.iter().any(|&l| l < -1e-9) {
                return;
            }
            let mut u = uref.clone();
            for (r, &i) in set.iter().enumerate() {
                u -= &steps[i] * lambda[r];
            }
            if cons.iter().any(|(a, b)| a.dot(&u) - b > 1e-9) {
                return;
            }
            let d = &u - &uref;
            let cost = d.dot(&(&qn * &d));
            if best.as_ref().is_none_or(|(c, _)| cost < *c) {
                best = Some((cost, u));
            }
        });
        if let Some((_, u)) = best {
            return (u, size);
        }
    }
    panic!("feasible problem without a KKT point");
}

/// Calls `f` on every subset of 0..m of the given size (increasing indices).
fn for_each_subset(
    m: usize,
    size: usize,
    set: &mut Vec<usize>,
    from: usize,
    f: &mut dyn FnMut(&[usize]),
) {
    if set.len() == size {
        f(set);
        return;
    }
    for i in from..m {
        set.push(i);
        for_each_subset(m, size, set, i + 1, f);
        set.pop();
    }
}

/// Solves `gram[W, W] x = excess[W]` by Gaussian elimination with partial pivoting; `None` when
/// (numerically) singular.
fn solve_small(gram: &DMatrix<f64>, excess: &[f64], set: &[usize]) -> Option<[f64; 8]> {
    let k = set.len();
    let mut m = [[0.0f64; 9]; 8];
    for (r, &i) in set.iter().enumerate() {
        for (c, &j) in set.iter().enumerate() {
            m[r][c] = gram[(i, j)];
        }
        m[r][8] = excess[i];
    }
    for col in 0..k {
        let pivot = (col..k).max_by(|&a, &b| m[a][col].abs().total_cmp(&m[b][col].abs()))?;
        if m[pivot][col].abs() < 1e-10 {
            return None;
        }
        m.swap(col, pivot);
        for r in col + 1..k {
            let f = m[r][col] / m[col][col];
            let pivot_row = m[col];
            for (x, p) in m[r].iter_mut().zip(pivot_row).skip(col) {
                *x -= f * p;
            }
        }
    }
    let mut x = [0.0; 8];
    for r in (0..k).rev() {
        let tail: f64 = (r + 1..k).map(|c| m[r][c] * x[c]).sum();
        x[r] = (m[r][8] - tail) / m[r][r];
    }
    Some(x)
}

/// Primal feasibility, dual feasibility, stationarity and complementarity, all to KKT_TOL.
fn assert_kkt(p: &Problem, s: &QpSolution) {
    let n = p.n;
    let u = &s.u;
    let mut grad = p.q * (u - p.u_ref);
    assert_eq!(
        s.row_multipliers().len(),
        p.rows.len(),
        "one multiplier per row"
    );
    for (r, &lambda) in p.rows.iter().zip(s.row_multipliers()) {
        let slack = r.b - r.a.rows(0, n).dot(&u.rows(0, n));
        let scale = r.a.rows(0, n).norm().max(1.0);
        assert!(slack >= -KKT_TOL * scale, "row violated by {slack}");
        assert!(lambda >= 0.0, "negative row multiplier {lambda}");
        assert!(
            lambda * slack.abs() <= KKT_TOL * scale,
            "complementarity {lambda} * {slack}"
        );
        grad += r.a * lambda;
    }
    for j in 0..n {
        let (mu_hi, mu_lo) = (s.upper_multipliers[j], s.lower_multipliers[j]);
        assert!(
            u[j] <= p.hi[j] + KKT_TOL && u[j] >= p.lo[j] - KKT_TOL,
            "bound {j} violated"
        );
        assert!(mu_hi >= 0.0 && mu_lo >= 0.0, "negative bound multiplier");
        assert!(
            mu_hi * (p.hi[j] - u[j]).abs() <= KKT_TOL,
            "upper complementarity"
        );
        assert!(
            mu_lo * (u[j] - p.lo[j]).abs() <= KKT_TOL,
            "lower complementarity"
        );
        grad[j] += mu_hi - mu_lo;
    }
    let scale = (p.q * (u - p.u_ref)).norm().max(1.0);
    assert!(
        grad.rows(0, n).norm() <= KKT_TOL * scale,
        "stationarity residual {}",
        grad.norm()
    );
    assert!(
        u.rows(n, 8 - n).iter().all(|&x| x == 0.0),
        "padding must stay zero"
    );
}

#[test]
fn random_problems_satisfy_kkt_and_match_the_brute_force_oracle() {
    let mut rng = StdRng::seed_from_u64(7);
    let mut paths = [0usize; 4];
    for _ in 0..600 {
        let p = random_problem(&mut rng);
        let s = p
            .solve(QpSettings::default())
            .expect("feasible by construction");
        assert_kkt(&p, &s);
        // The interior-point solver alone must satisfy KKT on every problem too.
        let ipm = p
            .solve(QpSettings::default().method(QpMethod::InteriorPointOnly))
            .expect("feasible by construction");
        assert_kkt(&p, &ipm);
        let (u_oracle, active) = oracle(&p);
        let mut u_best = JointVector::zeros();
        u_best.rows_mut(0, p.n).copy_from(&u_oracle);
        let (c_ours, c_oracle) = (p.cost(&s.u), p.cost(&u_best));
        assert!(
            (c_ours - c_oracle).abs() <= KKT_TOL * c_oracle.max(1.0),
            "cost {c_ours} vs oracle {c_oracle}"
        );
        assert!(
            (s.u - u_best).norm() <= 1e-6,
            "argmin differs from the oracle"
        );
        if active == 1 {
            assert_eq!(
                s.path,
                QpPath::ClosedForm,
                "one active constraint takes the closed form"
            );
        }
        paths[s.path as usize] += 1;
    }
    eprintln!("paths (unconstrained, closed form, active set, interior point): {paths:?}");
    // The sample must exercise every fast path, or the test says little (the interior-point
    // solver is checked on every problem above).
    assert!(paths[..3].iter().all(|&c| c >= 20), "path counts {paths:?}");
}

#[test]
fn closed_form_equals_the_interior_point_answer() {
    let mut rng = StdRng::seed_from_u64(11);
    let mut compared = 0;
    for _ in 0..400 {
        let p = random_problem(&mut rng);
        let closed = p.solve(QpSettings::default()).unwrap();
        if closed.path != QpPath::ClosedForm {
            continue;
        }
        let ipm = p
            .solve(QpSettings::default().method(QpMethod::InteriorPointOnly))
            .unwrap();
        assert_eq!(ipm.path, QpPath::InteriorPoint);
        assert!(
            (closed.u - ipm.u).norm() <= 1e-8,
            "{} vs {}",
            closed.u,
            ipm.u
        );
        for (a, b) in closed.row_multipliers().iter().zip(ipm.row_multipliers()) {
            assert!((a - b).abs() <= 1e-7 * a.abs().max(1.0));
        }
        compared += 1;
    }
    assert!(compared >= 30, "only {compared} closed-form cases");
}

#[test]
fn unpolished_interior_point_is_still_kkt_to_tolerance() {
    let mut rng = StdRng::seed_from_u64(13);
    for _ in 0..100 {
        let p = random_problem(&mut rng);
        let settings = QpSettings::default()
            .method(QpMethod::InteriorPointOnly)
            .polish(false);
        let s = p.solve(settings).unwrap();
        let (u_oracle, _) = oracle(&p);
        let err = (s.u.rows(0, p.n) - u_oracle).norm();
        assert!(err <= 1e-6, "unpolished answer off by {err}");
    }
}

#[test]
fn single_violated_row_with_free_bounds_takes_the_closed_form() {
    let mut rng = StdRng::seed_from_u64(3);
    for n in 1..=8 {
        let q = random_spd(&mut rng, n);
        let mut a = JointVector::zeros();
        let mut u_ref = JointVector::zeros();
        for j in 0..n {
            a[j] = rng.gen_range(-1.0..1.0);
            u_ref[j] = rng.gen_range(-1.0..1.0);
        }
        let b = a.dot(&u_ref) - 0.5;
        let rows = [LinearConstraint::new(a, b)];
        let (lo, hi) = (JointVector::repeat(-1e3), JointVector::repeat(1e3));
        let mut qp = SafeControlQp::new(n, 4, QpSettings::default()).unwrap();
        let s = qp.solve(&q, &u_ref, &rows, &lo, &hi).unwrap();
        assert_eq!(s.path, QpPath::ClosedForm);
        assert_eq!(s.iterations, 0);
        // The constraint is active and the step is along Q^-1 a (Lagrange condition).
        assert!((a.dot(&s.u) - b).abs() < 1e-12);
        let step = q * (s.u - u_ref);
        assert!((step + a * s.row_multipliers()[0]).norm() < 1e-10);
    }
}

#[test]
fn feasible_reference_is_returned_unchanged() {
    let n = 3;
    let mut a = JointVector::zeros();
    a[0] = 1.0;
    let rows = [LinearConstraint::new(a, 1.0)];
    let u_ref = JointVector::from_column_slice(&[0.5, -2.0, 3.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    let (lo, hi) = (JointVector::repeat(-5.0), JointVector::repeat(5.0));
    let mut qp = SafeControlQp::new(n, 2, QpSettings::default()).unwrap();
    let s = qp
        .solve(&JointMatrix::identity(), &u_ref, &rows, &lo, &hi)
        .unwrap();
    assert_eq!(s.path, QpPath::Unconstrained);
    assert_eq!(s.u, u_ref);
    assert!(!s.is_modified());
    assert_eq!(s.row_multipliers(), &[0.0]);
}

#[test]
fn reused_solver_gives_the_same_answer_as_a_fresh_one() {
    let mut rng = StdRng::seed_from_u64(21);
    let problems: Vec<Problem> = (0..40).map(|_| random_problem(&mut rng)).collect();
    let mut reused: Vec<SafeControlQp> = (1..=6)
        .map(|n| {
            SafeControlQp::new(
                n,
                8,
                QpSettings::default().method(QpMethod::InteriorPointOnly),
            )
            .unwrap()
        })
        .collect();
    for p in problems.iter().chain(problems.iter().rev()) {
        let qp = &mut reused[p.n - 1];
        let s = qp.solve(&p.q, &p.u_ref, &p.rows, &p.lo, &p.hi).unwrap();
        let fresh = p
            .solve(QpSettings::default().method(QpMethod::InteriorPointOnly))
            .unwrap();
        assert!((s.u - fresh.u).norm() <= 1e-9);
    }
}

#[test]
fn infinite_bounds_mean_no_bound() {
    let mut a = JointVector::zeros();
    a[0] = 1.0;
    a[1] = 1.0;
    let rows = [LinearConstraint::new(a, -10.0)];
    let lo = JointVector::repeat(f64::NEG_INFINITY);
    let hi = JointVector::repeat(f64::INFINITY);
    let mut qp = SafeControlQp::new(2, 1, QpSettings::default()).unwrap();
    let s = qp
        .solve(
            &JointMatrix::identity(),
            &JointVector::zeros(),
            &rows,
            &lo,
            &hi,
        )
        .unwrap();
    assert!((s.u[0] + 5.0).abs() < 1e-12 && (s.u[1] + 5.0).abs() < 1e-12);
}

/// A random joint count in 1..=6 and a row normal with entries drawn from `range`.
fn random_row(rng: &mut StdRng, range: std::ops::Range<f64>) -> (usize, JointVector) {
    let n = rng.gen_range(1..=6);
    let mut a = JointVector::zeros();
    for j in 0..n {
        a[j] = rng.gen_range(range.clone());
    }
    (n, a)
}

/// Minimising `u^T q u` (u_ref = 0) under `rows` in the box `[-limit, limit]^n` is infeasible.
fn assert_infeasible(
    n: usize,
    max_rows: usize,
    q: &JointMatrix,
    rows: &[LinearConstraint],
    limit: f64,
) {
    let (lo, hi) = (JointVector::repeat(-limit), JointVector::repeat(limit));
    let mut qp = SafeControlQp::new(n, max_rows, QpSettings::default()).unwrap();
    let r = qp.solve(q, &JointVector::zeros(), rows, &lo, &hi);
    assert_eq!(r.unwrap_err(), QpError::Infeasible);
}

#[test]
fn contradictory_rows_are_infeasible() {
    let mut rng = StdRng::seed_from_u64(5);
    for _ in 0..20 {
        let (n, a) = random_row(&mut rng, 0.1..1.0);
        // a^T u <= -1 and a^T u >= 1.
        let rows = [
            LinearConstraint::new(a, -1.0),
            LinearConstraint::new(-a, -1.0),
        ];
        assert_infeasible(n, 4, &random_spd(&mut rng, n), &rows, 100.0);
    }
}

#[test]
fn row_outside_the_box_is_infeasible() {
    let mut rng = StdRng::seed_from_u64(6);
    for _ in 0..20 {
        let (n, a) = random_row(&mut rng, -1.0..1.0);
        // min of a^T u over the box [-1, 1]^n is -sum |a_j|; ask for less.
        let b = -a.abs().sum() - 0.1;
        let rows = [LinearConstraint::new(a, b)];
        assert_infeasible(n, 1, &JointMatrix::identity(), &rows, 1.0);
    }
}

#[test]
fn crossed_bounds_and_impossible_zero_rows_are_infeasible() {
    let mut qp = SafeControlQp::new(2, 1, QpSettings::default()).unwrap();
    let (q, u) = (JointMatrix::identity(), JointVector::zeros());
    let (lo, hi) = (JointVector::repeat(1.0), JointVector::repeat(-1.0));
    assert_eq!(
        qp.solve(&q, &u, &[], &lo, &hi).unwrap_err(),
        QpError::Infeasible
    );
    let zero_row = [LinearConstraint::new(JointVector::zeros(), -1.0)];
    let (lo, hi) = (JointVector::repeat(-1.0), JointVector::repeat(1.0));
    assert_eq!(
        qp.solve(&q, &u, &zero_row, &lo, &hi).unwrap_err(),
        QpError::Infeasible
    );
    let harmless = [LinearConstraint::new(JointVector::zeros(), 1.0)];
    assert_eq!(
        qp.solve(&q, &u, &harmless, &lo, &hi).unwrap().path,
        QpPath::Unconstrained
    );
}

#[test]
fn invalid_problems_are_rejected() {
    assert!(matches!(
        SafeControlQp::new(0, 4, QpSettings::default()),
        Err(QpError::InvalidProblem(_))
    ));
    assert!(matches!(
        SafeControlQp::new(9, 4, QpSettings::default()),
        Err(QpError::InvalidProblem(_))
    ));
    assert!(matches!(
        SafeControlQp::new(2, 4, QpSettings::default().tolerance(-1.0)),
        Err(QpError::InvalidProblem(_))
    ));
    let mut qp = SafeControlQp::new(2, 1, QpSettings::default()).unwrap();
    let (lo, hi) = (JointVector::repeat(-1.0), JointVector::repeat(1.0));
    let u = JointVector::zeros();
    let mut indefinite = JointMatrix::identity();
    indefinite[(1, 1)] = -1.0;
    let mut asymmetric = JointMatrix::identity();
    asymmetric[(0, 1)] = 0.5;
    for q in [indefinite, asymmetric] {
        assert!(matches!(
            qp.solve(&q, &u, &[], &lo, &hi),
            Err(QpError::InvalidProblem(_))
        ));
    }
    let mut nan_ref = u;
    nan_ref[1] = f64::NAN;
    let q = JointMatrix::identity();
    assert!(matches!(
        qp.solve(&q, &nan_ref, &[], &lo, &hi),
        Err(QpError::InvalidProblem(_))
    ));
    let row = LinearConstraint::new(JointVector::zeros(), 1.0);
    let too_many = [row, row];
    assert!(matches!(
        qp.solve(&q, &u, &too_many, &lo, &hi),
        Err(QpError::InvalidProblem(_))
    ));
}

/// Random problems with up to 20 rows, duplicated directions (as a pair's reactive and
/// forward-looking rows are) and right-hand sides that may contradict each other or the box.
fn random_maybe_infeasible_problem(rng: &mut StdRng) -> Problem {
    let mut p = random_problem(rng);
    let n = p.n;
    let count = rng.gen_range(1..=20);
    p.rows = (0..count)
        .map(|_| {
            let mut a = JointVector::zeros();
            for j in 0..n {
                a[j] = rng.gen_range(-2.0..2.0);
            }
            LinearConstraint::new(a, rng.gen_range(-3.0..1.0))
        })
        .collect();
    for k in 0..count / 3 {
        let twin = LinearConstraint::new(p.rows[k].a, p.rows[k].b + rng.gen_range(-0.5..0.5));
        p.rows.push(twin);
    }
    p
}

/// The dual active set proves infeasibility itself (no interior-point solve): its verdict must
/// be the interior-point solver's, and where both solve, the answers must agree and be KKT.
#[test]
fn dual_active_set_agrees_with_the_interior_point_solver_on_feasibility() {
    let mut rng = StdRng::seed_from_u64(17);
    let (mut infeasible, mut solved, mut stuck) = (0, 0, 0);
    for _ in 0..1500 {
        let p = random_maybe_infeasible_problem(&mut rng);
        let fast = p.solve(QpSettings::default());
        let ipm = p.solve(QpSettings::default().method(QpMethod::InteriorPointOnly));
        match (&fast, &ipm) {
            (Err(QpError::Infeasible), Err(QpError::Infeasible)) => infeasible += 1,
            (Ok(a), Ok(b)) => {
                assert_kkt(&p, a);
                assert!((a.u - b.u).norm() <= 1e-6, "{} vs {}", a.u, b.u);
                solved += 1;
            }
            // Clarabel may stop short of a verdict on a nearly degenerate problem.
            (_, Err(QpError::SolverFailed(_))) => {}
            // Rounding may break the dual active set's working set; it then says so (no
            // answer) and the controller treats the level as unsolved.
            (Err(QpError::NumericallyStuck), _) => stuck += 1,
            _ => panic!("verdicts differ: {fast:?} vs {ipm:?}"),
        }
    }
    assert!(
        infeasible > 200 && solved > 200 && stuck <= 3,
        "{infeasible} infeasible, {solved} solved, {stuck} stuck"
    );
}

/// The configured tolerance reaches the interior-point solver: a loose one stops it earlier
/// and further from the oracle's argmin than a tight one, on the same problems.
#[test]
fn interior_point_solver_honours_the_configured_tolerance() {
    let mut rng = StdRng::seed_from_u64(29);
    let ipm = |tolerance| {
        QpSettings::default()
            .method(QpMethod::InteriorPointOnly)
            .polish(false)
            .tolerance(tolerance)
    };
    let (mut loose_iterations, mut tight_iterations) = (0, 0);
    let (mut loose_error, mut tight_error) = (0.0, 0.0);
    for _ in 0..100 {
        let p = random_problem(&mut rng);
        let (u_oracle, _) = oracle(&p);
        let error = |s: &QpSolution| (s.u.rows(0, p.n) - &u_oracle).norm();
        let (Ok(loose), Ok(tight)) = (p.solve(ipm(1e-3)), p.solve(ipm(1e-10))) else {
            panic!("feasible by construction");
        };
        if loose.path == QpPath::Unconstrained {
            continue;
        }
        assert!(loose.iterations <= tight.iterations);
        loose_iterations += loose.iterations;
        tight_iterations += tight.iterations;
        loose_error += error(&loose);
        tight_error += error(&tight);
    }
    assert!(
        loose_iterations < tight_iterations,
        "iterations {loose_iterations} (loose) vs {tight_iterations} (tight)"
    );
    assert!(
        tight_error < loose_error,
        "argmin error {tight_error} (tight) vs {loose_error} (loose)"
    );
}

/// Every general row of `p` and its box, evaluated directly: the largest violation (units of
/// `a^T u`, relative to the row norm).
fn worst_violation(p: &Problem, u: &JointVector) -> f64 {
    p.all_constraints()
        .iter()
        .map(|(a, b)| {
            let au: f64 = (0..p.n).map(|j| a[j] * u[j]).sum();
            (au - b) / a.norm().max(1.0)
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Rows as the controller writes them for many pairs near at once: up to 128 rows whose
/// directions cluster around a few gradients (pairs of one robot capsule with the capsules of
/// one human, reactive and forward-looking twins), right-hand sides that may contradict.
fn crowded_problem(rng: &mut StdRng) -> Problem {
    let mut p = random_problem(rng);
    let n = 6;
    p.n = n;
    p.q = random_spd(rng, n);
    for j in 0..n {
        p.lo[j] = rng.gen_range(-3.0..-0.5);
        p.hi[j] = rng.gen_range(0.5..3.0);
        p.u_ref[j] = rng.gen_range(-4.0..4.0);
    }
    let clusters = rng.gen_range(1..=12);
    let centres: Vec<JointVector> = (0..clusters)
        .map(|_| JointVector::from_fn(|j, _| if j < n { rng.gen_range(-2.0..2.0) } else { 0.0 }))
        .collect();
    let count = rng.gen_range(20..=128);
    p.rows = (0..count)
        .map(|k| {
            let spread = rng.gen_range(0.0..0.3);
            let a = centres[k % clusters]
                + JointVector::from_fn(|j, _| {
                    if j < n {
                        rng.gen_range(-spread..spread)
                    } else {
                        0.0
                    }
                });
            let b = a.dot(&p.u_ref) - rng.gen_range(-1.0..3.0);
            LinearConstraint::new(a, b)
        })
        .collect();
    p
}

/// One solve with a QP sized for its rows and the given step cap (`None`: the default).
fn solve_capped(p: &Problem, cap: Option<u32>) -> Result<QpSolution, QpError> {
    let settings = QpSettings::default().max_active_set_steps(cap);
    let mut qp = SafeControlQp::new(p.n, p.rows.len().max(8), settings).unwrap();
    qp.solve(&p.q, &p.u_ref, &p.rows, &p.lo, &p.hi)
}

/// The default cap is never the binding limit on generated problems: the most steps any solve
/// takes, over families of few rows, contradictory rows and crowds of up to 128 rows, stays
/// well below `4 (rows + 2 n) + 10`. The worst case observed is printed (it justifies the cap
/// in the README). Every answer of the capped method is feasible by direct evaluation and,
/// where Clarabel solves too, the same.
#[test]
fn dual_active_set_steps_stay_below_the_default_cap_and_agree_with_clarabel() {
    let mut rng = StdRng::seed_from_u64(41);
    type Family = fn(&mut StdRng) -> Problem;
    let families: [(&str, Family, usize); 3] = [
        ("few rows", random_problem, 1500),
        ("contradictory", random_maybe_infeasible_problem, 1500),
        ("crowded, up to 128 rows", crowded_problem, 400),
    ];
    for (name, family, count) in families {
        let (mut most_steps, mut worst_share, mut compared, mut stuck) = (0, 0.0f64, 0, 0);
        for _ in 0..count {
            let p = family(&mut rng);
            let cap = corobot_safety::safety::qp::default_step_cap(p.rows.len(), p.n);
            match solve_capped(&p, None) {
                Ok(s) => {
                    assert!(
                        worst_violation(&p, &s.u) <= 1e-8,
                        "{name}: infeasible answer"
                    );
                    if s.path == QpPath::ActiveSet {
                        most_steps = most_steps.max(s.iterations);
                        worst_share = worst_share.max(f64::from(s.iterations) / f64::from(cap));
                    }
                    let ipm = p.solve(QpSettings::default().method(QpMethod::InteriorPointOnly));
                    if let Ok(ipm) = ipm {
                        let scale = ipm.u.norm().max(1.0);
                        assert!(
                            (s.u - ipm.u).norm() <= 1e-6 * scale,
                            "{name}: {} vs {}",
                            s.u,
                            ipm.u
                        );
                        compared += 1;
                    }
                }
                Err(QpError::Infeasible) => {}
                Err(QpError::NumericallyStuck) => stuck += 1,
                Err(e) => panic!("{name}: {e}"),
            }
        }
        eprintln!(
            "{name}: most steps {most_steps}, at most {:.0}% of the cap; {compared} compared with Clarabel, {stuck} stuck",
            100.0 * worst_share
        );
        assert!(
            worst_share < 0.5,
            "{name}: a solve used {worst_share} of the cap"
        );
        assert!(compared >= count / 10, "{name}: only {compared} compared");
        assert!(stuck * 100 <= count, "{name}: {stuck} stuck");
    }
}

/// A tighter cap is exact or an error, never a wrong answer: a problem the uncapped method
/// solves in `k` steps is solved identically under any cap `>= k` and is
/// [`QpError::StepCapReached`] under any cap below `k`.
#[test]
fn a_solve_that_reaches_the_step_cap_is_an_error_never_an_answer() {
    let mut rng = StdRng::seed_from_u64(43);
    let (mut capped, mut exact) = (0, 0);
    for _ in 0..400 {
        let p = crowded_problem(&mut rng);
        let Ok(full) = solve_capped(&p, None) else {
            continue;
        };
        if full.path != QpPath::ActiveSet {
            continue;
        }
        let cap = rng.gen_range(1..=full.iterations + 2);
        match solve_capped(&p, Some(cap)) {
            Ok(s) => {
                assert!(
                    cap >= full.iterations,
                    "answer under cap {cap} < {}",
                    full.iterations
                );
                assert_eq!(s.u, full.u);
                exact += 1;
            }
            Err(QpError::StepCapReached(c)) => {
                assert_eq!(c, cap);
                assert!(
                    cap < full.iterations,
                    "cap {cap} reached by a {}-step solve",
                    full.iterations
                );
                capped += 1;
            }
            Err(e) => panic!("{e}"),
        }
    }
    assert!(
        capped >= 30 && exact >= 10,
        "{capped} capped, {exact} exact"
    );
}

#[test]
fn a_zero_step_cap_is_rejected() {
    let settings = QpSettings::default().max_active_set_steps(Some(0));
    assert!(matches!(
        SafeControlQp::new(2, 4, settings),
        Err(QpError::InvalidProblem(_))
    ));
}

/// The QP's input checks reject every non-finite entry of `Q`'s leading block and of a row
/// (each position, each of NaN, +inf and -inf, also in a row after finite ones) and an
/// asymmetry in either triangle, and pass the same problems when finite and symmetric;
/// entries past the joints are not looked at. Both for a general weight and for the exact
/// identity (an acceleration robot's), whose factorisation skips the symmetry check: an
/// identity with one entry broken is no identity.
#[test]
fn every_non_finite_or_asymmetric_entry_is_rejected() {
    let n = 4;
    let mut general = JointMatrix::identity();
    for i in 0..n {
        for j in 0..i {
            general[(i, j)] = 0.1 * (i + j) as f64;
            general[(j, i)] = general[(i, j)];
        }
    }
    for q in [general, JointMatrix::identity()] {
        assert_invalid_entries_rejected(&q, n);
    }
}

/// [`every_non_finite_or_asymmetric_entry_is_rejected`] for the valid weight `q`.
fn assert_invalid_entries_rejected(q: &JointMatrix, n: usize) {
    let mut qp = SafeControlQp::new(n, 3, QpSettings::default()).unwrap();
    let (lo, hi) = (JointVector::repeat(-1.0), JointVector::repeat(1.0));
    let u = JointVector::zeros();
    let q = *q;
    let row = LinearConstraint::new(JointVector::from_fn(|j, _| 1.0 - 0.3 * j as f64), 2.0);
    let invalid = |r: Result<_, QpError>| matches!(r, Err(QpError::InvalidProblem(_)));
    assert!(qp.solve(&q, &u, &[row, row], &lo, &hi).is_ok());
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        for i in 0..n {
            for j in 0..n {
                let mut broken = q;
                broken[(i, j)] = bad;
                assert!(
                    invalid(qp.solve(&broken, &u, &[row], &lo, &hi)),
                    "Q[{i},{j}] = {bad}"
                );
            }
            let mut broken = row;
            broken.a[i] = bad;
            assert!(
                invalid(qp.solve(&q, &u, &[row, broken], &lo, &hi)),
                "a[{i}] = {bad}"
            );
        }
        let mut broken = row;
        broken.b = bad;
        assert!(
            invalid(qp.solve(&q, &u, &[row, broken], &lo, &hi)),
            "b = {bad}"
        );
        // Past the joints nothing is read.
        let (mut past_q, mut past_row) = (q, row);
        past_q[(n, n + 1)] = bad;
        past_row.a[n] = bad;
        assert!(qp.solve(&past_q, &u, &[past_row], &lo, &hi).is_ok());
    }
    for (i, j) in [(0, 3), (3, 0), (1, 2), (2, 1)] {
        let mut asymmetric = q;
        asymmetric[(i, j)] += 1e-3;
        assert!(
            invalid(qp.solve(&asymmetric, &u, &[row], &lo, &hi)),
            "asymmetric at {i},{j}"
        );
    }
}
