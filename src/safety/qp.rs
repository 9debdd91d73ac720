//! The control modification QP of the safe set algorithm (paper eq. 10).
//!
//! ```text
//! minimize (u - u_ref)^T Q (u - u_ref)   subject to   A u <= b,   lo <= u <= hi
//! ```
//!
//! Solved in the modification `du = u - u_ref` (the paper's variable), by the cheapest exact
//! method that applies:
//! 1. `u_ref` already feasible: returned unchanged ([`QpPath::Unconstrained`]);
//! 2. exactly one constraint active at the optimum: the Q-metric projection onto that half-space
//!    in closed form ([`QpPath::ClosedForm`]);
//! 3. otherwise the dual active-set method of Goldfarb and Idnani ([`QpPath::ActiveSet`]), exact
//!    and finite for positive definite `Q`, which also proves infeasibility without a solver;
//! 4. should it run out of iterations, the interior-point solver Clarabel
//!    ([`QpPath::InteriorPoint`]), built once with a fixed dense sparsity pattern and only fed
//!    new data each solve, followed by an active-set polish that makes the KKT conditions hold
//!    to rounding error.
//!
//! Every row is normalised to a unit direction before solving, so the feasibility tolerance is a
//! distance in the units of `u`. Only the first `n` entries of every vector and the leading
//! `n x n` block of `Q` are read.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, SupportedConeT,
};
use nalgebra::Cholesky;
use thiserror::Error;

use crate::robot::{JointMatrix, JointVector, MAX_DOF};

/// Largest number of general rows (`A u <= b`) a [`SafeControlQp`] can be built for: two per
/// robot-human capsule pair plus the torque joint-limit rows, enough for a 7-DoF arm from URDF
/// with 17 capsules (the Panda with fingers) and the 10-capsule human.
pub const MAX_QP_ROWS: usize = 512;

/// Right-hand side of a placeholder row `0 <= 1`: an unused row with a comfortable slack.
const UNUSED_ROW_RHS: f64 = 1.0;

/// Relative asymmetry of `Q` above which the problem is rejected.
const SYMMETRY_TOLERANCE: f64 = 1e-9;

/// Settings of the modification QP; build with `QpSettings::default().tolerance(1e-10)...`.
#[derive(Clone, Debug, PartialEq)]
pub struct QpSettings {
    tolerance: f64,
    max_iter: u32,
    closed_form: bool,
    polish: bool,
}

impl Default for QpSettings {
    fn default() -> Self {
        Self {
            tolerance: 1e-9,
            max_iter: 100,
            closed_form: true,
            polish: true,
        }
    }
}

impl QpSettings {
    /// Feasibility and KKT tolerance, a distance in units of `u` (default 1e-9).
    pub fn tolerance(mut self, tolerance: f64) -> Self {
        self.tolerance = tolerance;
        self
    }

    /// Interior-point iteration limit (default 100).
    pub fn max_iter(mut self, max_iter: u32) -> Self {
        self.max_iter = max_iter;
        self
    }

    /// Whether the single-active-constraint closed form may be used (default true).
    pub fn closed_form(mut self, enabled: bool) -> Self {
        self.closed_form = enabled;
        self
    }

    /// Whether the interior-point answer is polished on its active set (default true).
    pub fn polish(mut self, enabled: bool) -> Self {
        self.polish = enabled;
        self
    }

    /// Feasibility and KKT tolerance (units of `u`).
    pub fn get_tolerance(&self) -> f64 {
        self.tolerance
    }

    /// Interior-point iteration limit.
    pub fn get_max_iter(&self) -> u32 {
        self.max_iter
    }

    /// Whether the closed form is enabled.
    pub fn get_closed_form(&self) -> bool {
        self.closed_form
    }

    /// Whether polishing is enabled.
    pub fn get_polish(&self) -> bool {
        self.polish
    }

    fn validate(&self) -> Result<(), QpError> {
        if !(self.tolerance.is_finite() && self.tolerance > 0.0) {
            return Err(QpError::InvalidProblem(format!(
                "tolerance must be positive and finite, got {}",
                self.tolerance
            )));
        }
        if self.max_iter == 0 {
            return Err(QpError::InvalidProblem(
                "max_iter must be at least 1".into(),
            ));
        }
        Ok(())
    }
}

/// One general constraint `a^T u <= b` (units of `a` times units of `u`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearConstraint {
    /// Row of `A`; entries past `n` are ignored.
    pub a: JointVector,
    /// Right-hand side.
    pub b: f64,
}

impl LinearConstraint {
    /// Constraint `a^T u <= b`.
    pub fn new(a: JointVector, b: f64) -> Self {
        Self { a, b }
    }

    /// `a^T u - b` over the first `n` entries: positive means violated.
    pub fn residual(&self, u: &JointVector, n: usize) -> f64 {
        dot_n(&self.a, u, n) - self.b
    }
}

/// Which method produced a [`QpSolution`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum QpPath {
    /// `u_ref` was feasible and is returned unchanged.
    Unconstrained,
    /// One active constraint: exact Q-metric projection.
    ClosedForm,
    /// Several active constraints: the dual active-set method (Goldfarb-Idnani).
    ActiveSet,
    /// Interior-point solve (Clarabel), polished on its active set when possible.
    InteriorPoint,
}

/// Optimal control and its KKT multipliers.
#[derive(Clone, Debug, PartialEq)]
pub struct QpSolution {
    /// Optimal control (entries past `n` are zero).
    pub u: JointVector,
    /// Method that produced it.
    pub path: QpPath,
    /// Interior-point iterations (0 for the other paths).
    pub iterations: u32,
    /// Multipliers of `u <= hi` (non-negative).
    pub upper_multipliers: JointVector,
    /// Multipliers of `lo <= u` (non-negative).
    pub lower_multipliers: JointVector,
    row_multipliers: [f64; MAX_QP_ROWS],
    row_count: usize,
}

impl QpSolution {
    /// Multipliers of the general rows, in the order given (non-negative).
    pub fn row_multipliers(&self) -> &[f64] {
        &self.row_multipliers[..self.row_count]
    }

    /// Whether the control differs from the reference.
    pub fn is_modified(&self) -> bool {
        self.path != QpPath::Unconstrained
    }
}

/// Why the QP has no answer.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum QpError {
    /// The constraints contradict each other (or the bounds).
    #[error("the safe-control QP is infeasible")]
    Infeasible,
    /// The solver stopped without a trustworthy answer; the text says why.
    #[error("QP solver failed: {0}")]
    SolverFailed(String),
    /// Dimensions, non-finite data or a Q that is not symmetric positive definite.
    #[error("invalid QP: {0}")]
    InvalidProblem(String),
}

/// The normalised rows of one problem in `du` coordinates: `dir_i^T du <= rhs_i`.
///
/// Layout: `max_rows` general rows, then `n` upper bounds, then `n` lower bounds. Unused rows
/// (missing general rows, infinite bounds, zero rows) have `dir = 0`, `rhs = 1`, `norm = 0`.
struct RowSet {
    dir: Vec<JointVector>,
    rhs: Vec<f64>,
    norm: Vec<f64>,
    multiplier: Vec<f64>,
}

impl RowSet {
    fn new(total: usize) -> Self {
        Self {
            dir: vec![JointVector::zeros(); total],
            rhs: vec![UNUSED_ROW_RHS; total],
            norm: vec![0.0; total],
            multiplier: vec![0.0; total],
        }
    }

    fn set_unused(&mut self, i: usize) {
        self.dir[i] = JointVector::zeros();
        self.rhs[i] = UNUSED_ROW_RHS;
        self.norm[i] = 0.0;
    }

    fn is_used(&self, i: usize) -> bool {
        self.norm[i] > 0.0
    }

    /// `dir_i^T du - rhs_i`: positive means violated (units of `u`).
    fn violation(&self, i: usize, du: &JointVector) -> f64 {
        self.dir[i].dot(du) - self.rhs[i]
    }
}

/// Relative size below which a row counts as depending on the working set (and a dual
/// direction entry as zero) in the dual active-set method.
const DEPENDENCE_TOLERANCE: f64 = 1e-12;

/// What the dual active-set method found.
enum DualOutcome {
    /// The optimal modification and the iterations it took.
    Solved(JointVector, u32),
    /// The rows contradict each other or the bounds.
    Infeasible,
    /// Out of iterations or numerically stuck: ask the interior-point solver.
    GaveUp,
}

/// The rows held active by the dual active-set method, with their multipliers (at most `n`:
/// a row joins only when independent of the others).
#[derive(Default)]
struct WorkingSet {
    rows: [usize; MAX_DOF],
    multiplier: [f64; MAX_DOF],
    count: usize,
}

impl WorkingSet {
    fn push(&mut self, row: usize, multiplier: f64) {
        self.rows[self.count] = row;
        self.multiplier[self.count] = multiplier;
        self.count += 1;
    }

    fn remove(&mut self, k: usize) {
        self.rows.copy_within(k + 1..self.count, k);
        self.multiplier.copy_within(k + 1..self.count, k);
        self.count -= 1;
    }
}

/// Factorised metric `Q` (leading `n x n` block, identity padding so the 8x8 factor exists).
struct Metric {
    chol: Cholesky<f64, nalgebra::Const<MAX_DOF>>,
}

impl Metric {
    fn solve(&self, v: &JointVector) -> JointVector {
        self.chol.solve(v)
    }
}

/// A prebuilt interior-point solver for up to `capacity` general rows plus the 2n bound rows.
struct SizedSolver {
    capacity: usize,
    solver: DefaultSolver<f64>,
    a_values: Vec<f64>,
    b_values: Vec<f64>,
}

/// General-row capacities of the prebuilt solvers below `max_rows`: the solver's cost grows
/// with its rows, and most problems have few.
const SOLVER_CAPACITIES: [usize; 2] = [4, 16];

/// The safe-control modification QP with prebuilt interior-point solvers and buffers.
pub struct SafeControlQp {
    n: usize,
    max_rows: usize,
    settings: QpSettings,
    rows: RowSet,
    /// General rows of the current problem.
    n_general: usize,
    /// Solvers by increasing capacity; the last one holds `max_rows`.
    solvers: Vec<SizedSolver>,
    /// Which solver the last interior-point solve used.
    current: usize,
    p_values: Vec<f64>,
}

impl std::fmt::Debug for SafeControlQp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SafeControlQp")
            .field("n", &self.n)
            .field("max_rows", &self.max_rows)
            .field("settings", &self.settings)
            .finish_non_exhaustive()
    }
}

impl SafeControlQp {
    /// QP with `n` variables (1..=MAX_DOF) and up to `max_rows` general rows (<= MAX_QP_ROWS).
    pub fn new(n: usize, max_rows: usize, settings: QpSettings) -> Result<Self, QpError> {
        if n == 0 || n > MAX_DOF {
            return Err(QpError::InvalidProblem(format!(
                "n = {n} must be in 1..={MAX_DOF}"
            )));
        }
        if max_rows > MAX_QP_ROWS {
            return Err(QpError::InvalidProblem(format!(
                "max_rows = {max_rows} exceeds {MAX_QP_ROWS}"
            )));
        }
        settings.validate()?;
        let total = max_rows + 2 * n;
        let p_values = identity_upper_values(n);
        let mut solvers = Vec::new();
        for capacity in SOLVER_CAPACITIES
            .into_iter()
            .filter(|&c| c < max_rows)
            .chain([max_rows])
        {
            let rows = capacity + 2 * n;
            solvers.push(SizedSolver {
                capacity,
                solver: build_solver(n, rows, &p_values, &settings)?,
                a_values: vec![0.0; rows * n],
                b_values: vec![UNUSED_ROW_RHS; rows],
            });
        }
        Ok(Self {
            n,
            max_rows,
            settings,
            rows: RowSet::new(total),
            n_general: 0,
            solvers,
            current: 0,
            p_values,
        })
    }

    /// Number of variables.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Capacity of general rows.
    pub fn max_rows(&self) -> usize {
        self.max_rows
    }

    /// Settings in use.
    pub fn settings(&self) -> &QpSettings {
        &self.settings
    }

    /// Closest control to `u_ref` in the `Q` metric that satisfies `rows` and `lo <= u <= hi`.
    ///
    /// Infinite bounds are allowed (no bound). `lo > hi` or contradictory rows give
    /// [`QpError::Infeasible`].
    pub fn solve(
        &mut self,
        q: &JointMatrix,
        u_ref: &JointVector,
        rows: &[LinearConstraint],
        lo: &JointVector,
        hi: &JointVector,
    ) -> Result<QpSolution, QpError> {
        self.validate_input(q, u_ref, rows, lo, hi)?;
        let metric = self.factor_metric(q)?;
        self.load_rows(u_ref, rows, lo, hi)?;
        let tol = self.settings.tolerance;
        let most_violated = self.violated_row_farthest_in_metric(&metric);
        let Some(candidate) = most_violated else {
            self.rows.multiplier.iter_mut().for_each(|m| *m = 0.0);
            return Ok(self.solution(u_ref, &JointVector::zeros(), QpPath::Unconstrained, 0));
        };
        if self.settings.closed_form {
            if let Some(du) = self.try_closed_form(&metric, candidate, tol) {
                return Ok(self.solution(u_ref, &du, QpPath::ClosedForm, 0));
            }
            match self.try_dual_active_set(&metric, tol) {
                DualOutcome::Solved(du, steps) => {
                    return Ok(self.solution(u_ref, &du, QpPath::ActiveSet, steps))
                }
                DualOutcome::Infeasible => return Err(QpError::Infeasible),
                DualOutcome::GaveUp => {}
            }
        }
        let (du, iterations) = self.solve_interior_point(q, &metric)?;
        Ok(self.solution(u_ref, &du, QpPath::InteriorPoint, iterations))
    }

    fn validate_input(
        &self,
        q: &JointMatrix,
        u_ref: &JointVector,
        rows: &[LinearConstraint],
        lo: &JointVector,
        hi: &JointVector,
    ) -> Result<(), QpError> {
        let n = self.n;
        if rows.len() > self.max_rows {
            return Err(QpError::InvalidProblem(format!(
                "{} rows exceed the capacity {}",
                rows.len(),
                self.max_rows
            )));
        }
        let finite_head = |v: &JointVector| v.iter().take(n).all(|x| x.is_finite());
        if !finite_head(u_ref) {
            return Err(QpError::InvalidProblem("u_ref is not finite".into()));
        }
        // An infinite bound means "no bound"; +inf as a lower (-inf as an upper) bound is nonsense.
        if (0..n).any(|j| {
            lo[j].is_nan() || hi[j].is_nan() || lo[j] == f64::INFINITY || hi[j] == f64::NEG_INFINITY
        }) {
            return Err(QpError::InvalidProblem(
                "bounds are NaN or infinite the wrong way".into(),
            ));
        }
        if rows.iter().any(|r| !finite_head(&r.a) || !r.b.is_finite()) {
            return Err(QpError::InvalidProblem(
                "a constraint row is not finite".into(),
            ));
        }
        let scale = (0..n).map(|j| q[(j, j)].abs()).fold(0.0, f64::max);
        for i in 0..n {
            for j in 0..n {
                let qij = q[(i, j)];
                if !qij.is_finite() || (qij - q[(j, i)]).abs() > SYMMETRY_TOLERANCE * scale {
                    return Err(QpError::InvalidProblem(
                        "Q is not finite and symmetric".into(),
                    ));
                }
            }
        }
        Ok(())
    }

    fn factor_metric(&self, q: &JointMatrix) -> Result<Metric, QpError> {
        let mut padded = JointMatrix::identity();
        padded
            .view_mut((0, 0), (self.n, self.n))
            .copy_from(&q.view((0, 0), (self.n, self.n)));
        Cholesky::new(padded)
            .map(|chol| Metric { chol })
            .ok_or_else(|| QpError::InvalidProblem("Q is not positive definite".into()))
    }

    /// Fills the normalised row set in `du` coordinates.
    fn load_rows(
        &mut self,
        u_ref: &JointVector,
        rows: &[LinearConstraint],
        lo: &JointVector,
        hi: &JointVector,
    ) -> Result<(), QpError> {
        let n = self.n;
        if (0..n).any(|j| lo[j] > hi[j]) {
            return Err(QpError::Infeasible);
        }
        let tol = self.settings.tolerance;
        // Only rows the previous problem used can be stale: clear those, load the new ones.
        let previous = self.n_general;
        self.n_general = rows.len();
        for i in rows.len()..previous.max(rows.len()) {
            self.rows.set_unused(i);
        }
        for (i, row) in rows.iter().enumerate() {
            self.load_general_row(i, row, u_ref, tol)?;
        }
        for j in 0..n {
            self.load_bound_row(self.max_rows + j, j, 1.0, hi[j] - u_ref[j]);
            self.load_bound_row(self.max_rows + n + j, j, -1.0, u_ref[j] - lo[j]);
        }
        Ok(())
    }

    fn load_general_row(
        &mut self,
        i: usize,
        row: &LinearConstraint,
        u_ref: &JointVector,
        tol: f64,
    ) -> Result<(), QpError> {
        let mut a = JointVector::zeros();
        a.rows_mut(0, self.n).copy_from(&row.a.rows(0, self.n));
        let norm = a.norm();
        let slack = row.b - dot_n(&a, u_ref, self.n);
        // A zero row is either always true or never true: no geometry to hand to a solver.
        if norm == 0.0 {
            self.rows.set_unused(i);
            return if slack >= -tol {
                Ok(())
            } else {
                Err(QpError::Infeasible)
            };
        }
        self.rows.dir[i] = a / norm;
        self.rows.rhs[i] = slack / norm;
        self.rows.norm[i] = norm;
        Ok(())
    }

    /// Bound row `sign * du_j <= slack`; an infinite slack means no bound.
    fn load_bound_row(&mut self, i: usize, j: usize, sign: f64, slack: f64) {
        if !slack.is_finite() {
            self.rows.set_unused(i);
            return;
        }
        let mut dir = JointVector::zeros();
        dir[j] = sign;
        self.rows.dir[i] = dir;
        self.rows.rhs[i] = slack;
        self.rows.norm[i] = 1.0;
    }

    /// Violated row with the largest Q-metric distance from `u_ref`, or `None` when feasible.
    ///
    /// If a single constraint is active at the optimum it must be this one: the projection onto
    /// the feasible set is at least as far as the projection onto every violated half-space.
    fn violated_row_farthest_in_metric(&self, metric: &Metric) -> Option<usize> {
        let tol = self.settings.tolerance;
        let mut best: Option<(usize, f64)> = None;
        for i in self.live_rows() {
            let violation = -self.rows.rhs[i];
            if !self.rows.is_used(i) || violation <= tol {
                continue;
            }
            let gain = self.rows.dir[i].dot(&metric.solve(&self.rows.dir[i]));
            let distance = violation / gain.sqrt();
            if best.is_none_or(|(_, d)| distance > d) {
                best = Some((i, distance));
            }
        }
        best.map(|(i, _)| i)
    }

    /// Projection onto row `i` alone; accepted only if every other row holds (then it is the KKT
    /// point: stationarity by construction, positive multiplier, others inactive).
    fn try_closed_form(&mut self, metric: &Metric, i: usize, tol: f64) -> Option<JointVector> {
        let w = metric.solve(&self.rows.dir[i]);
        let gain = self.rows.dir[i].dot(&w);
        let rhs = self.rows.rhs[i];
        let du = w * (rhs / gain);
        let feasible = self
            .live_rows()
            .all(|k| k == i || self.rows.violation(k, &du) <= tol);
        if !feasible {
            return None;
        }
        self.rows.multiplier.iter_mut().for_each(|m| *m = 0.0);
        self.rows.multiplier[i] = -rhs / gain;
        Some(du)
    }

    fn solve_interior_point(
        &mut self,
        q: &JointMatrix,
        metric: &Metric,
    ) -> Result<(JointVector, u32), QpError> {
        let q_scale = self.load_solver_data(q)?;
        let sized = &mut self.solvers[self.current];
        sized.solver.solve();
        let status = sized.solver.solution.status;
        let iterations = sized.solver.solution.iterations;
        match status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {}
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                return Err(QpError::Infeasible)
            }
            other => return Err(QpError::SolverFailed(format!("clarabel status {other:?}"))),
        }
        let mut du = JointVector::zeros();
        du.rows_mut(0, self.n)
            .copy_from_slice(&sized.solver.solution.x);
        self.rows.multiplier.iter_mut().for_each(|m| *m = 0.0);
        for r in 0..sized.b_values.len() {
            let i = self.row_of(r);
            // Clarabel solved with Q / q_scale: scale its duals back to the unit-row problem.
            let z = self.solvers[self.current].solver.solution.z[r].max(0.0) * q_scale;
            self.rows.multiplier[i] = if self.rows.is_used(i) { z } else { 0.0 };
        }
        if self.settings.polish {
            if let Some(polished) = self.polish(metric) {
                du = polished;
            }
        }
        self.clamp_to_bounds(&mut du);
        self.check_feasible(&du)?;
        Ok((du, iterations))
    }

    /// Writes `Q / q_scale` and the rows into the solver; returns `q_scale`.
    fn load_solver_data(&mut self, q: &JointMatrix) -> Result<f64, QpError> {
        let n = self.n;
        let q_scale = (0..n).map(|j| q[(j, j)]).fold(0.0, f64::max);
        let mut k = 0;
        for col in 0..n {
            for row in 0..=col {
                self.p_values[k] = q[(row, col)] / q_scale;
                k += 1;
            }
        }
        self.current = self
            .solvers
            .iter()
            .position(|sz| sz.capacity >= self.n_general)
            .unwrap_or(self.solvers.len() - 1);
        let rows_in_solver = self.solvers[self.current].b_values.len();
        for r in 0..rows_in_solver {
            let i = self.row_of(r);
            let sized = &mut self.solvers[self.current];
            sized.b_values[r] = self.rows.rhs[i];
            for col in 0..n {
                sized.a_values[col * rows_in_solver + r] = self.rows.dir[i][col];
            }
        }
        let update = |e: clarabel::solver::DataUpdateError| QpError::SolverFailed(e.to_string());
        let sized = &mut self.solvers[self.current];
        sized.solver.update_P(&self.p_values).map_err(update)?;
        sized.solver.update_A(&sized.a_values).map_err(update)?;
        sized.solver.update_b(&sized.b_values).map_err(update)?;
        Ok(q_scale)
    }

    /// Re-solves the KKT system exactly on the interior-point active set (`z_i > s_i`).
    ///
    /// Returns `None` (keep the interior-point answer) when the active set is larger than `n`,
    /// degenerate, has a negative multiplier or its solution violates another row.
    fn polish(&mut self, metric: &Metric) -> Option<JointVector> {
        let tol = self.settings.tolerance;
        let mut active = [0usize; MAX_DOF];
        let mut count = 0;
        let solution = &self.solvers[self.current].solver.solution;
        for r in 0..solution.z.len() {
            let i = self.row_of(r);
            if self.rows.is_used(i) && solution.z[r] > solution.s[r] {
                if count == self.n {
                    return None;
                }
                active[count] = i;
                count += 1;
            }
        }
        let active = &active[..count];
        let (du, lambda) = self.solve_working_set(metric, active)?;
        if lambda.iter().take(count).any(|&l| l < -tol) {
            return None;
        }
        if self.live_rows().any(|k| self.rows.violation(k, &du) > tol) {
            return None;
        }
        self.rows.multiplier.iter_mut().for_each(|m| *m = 0.0);
        for (r, &i) in active.iter().enumerate() {
            self.rows.multiplier[i] = lambda[r].max(0.0);
        }
        Some(du)
    }

    /// `w_i = Q^-1 a_i` of the rows of `active` and the factor of their Schur complement
    /// `S_ij = a_i^T Q^-1 a_j` (identity-padded; `None` when not positive definite).
    fn schur_complement(
        &self,
        metric: &Metric,
        active: &[usize],
    ) -> (
        [JointVector; MAX_DOF],
        Option<Cholesky<f64, nalgebra::Const<MAX_DOF>>>,
    ) {
        let mut w = [JointVector::zeros(); MAX_DOF];
        for (r, &i) in active.iter().enumerate() {
            w[r] = metric.solve(&self.rows.dir[i]);
        }
        let mut schur = JointMatrix::identity();
        for (r, &i) in active.iter().enumerate() {
            for (c, wc) in w.iter().enumerate().take(active.len()) {
                schur[(r, c)] = self.rows.dir[i].dot(wc);
            }
        }
        (w, Cholesky::new(schur))
    }

    /// Minimum of `du^T Q du` with the rows of `active` held as equalities: `du = -sum w_i l_i`,
    /// `w_i = Q^-1 a_i`, from the Schur complement `S l = -rhs`. `None` when `S` is singular.
    fn solve_working_set(
        &self,
        metric: &Metric,
        active: &[usize],
    ) -> Option<(JointVector, JointVector)> {
        let count = active.len();
        let mut rhs = JointVector::zeros();
        for (r, &i) in active.iter().enumerate() {
            rhs[r] = -self.rows.rhs[i];
        }
        let (w, schur) = self.schur_complement(metric, active);
        let lambda = schur?.solve(&rhs);
        let mut du = JointVector::zeros();
        for (r, wr) in w.iter().enumerate().take(count) {
            du -= wr * lambda[r];
        }
        // A nearly singular Schur complement (dependent or contradictory rows) solves to
        // multipliers that do not hold the rows: reject it.
        let tol = self.settings.tolerance;
        let holds = active
            .iter()
            .all(|&i| (self.rows.dir[i].dot(&du) - self.rows.rhs[i]).abs() <= tol);
        (holds && lambda.iter().all(|l| l.is_finite())).then_some((du, lambda))
    }

    /// Dual active set of Goldfarb and Idnani: from the unconstrained optimum `du = 0`, add the
    /// most violated row and step primal and dual together, dropping a row whose multiplier
    /// would turn negative, until no row is violated. Exact and finite for a positive definite
    /// `Q`, and it proves infeasibility: a violated row that depends on the working set with no
    /// positive multiplier to trade. [`DualOutcome::GaveUp`] (hand over to the interior-point
    /// solver) when the iteration budget runs out or rounding breaks the working set's
    /// independence.
    fn try_dual_active_set(&mut self, metric: &Metric, tol: f64) -> DualOutcome {
        let mut working = WorkingSet::default();
        let mut du = JointVector::zeros();
        let budget = 4 * (self.n_general + 2 * self.n) as u32 + 10;
        let mut steps = 0;
        while let Some(p) = self.most_violated_outside(&working, &du, tol) {
            let mut added = 0.0;
            let w_p = metric.solve(&self.rows.dir[p]);
            let p_gain = self.rows.dir[p].dot(&w_p);
            loop {
                steps += 1;
                if steps > budget {
                    return DualOutcome::GaveUp;
                }
                let Some((z, r)) = self.dual_step_directions(metric, &working, p, &w_p) else {
                    return DualOutcome::GaveUp;
                };
                // Largest dual step before an active multiplier reaches zero.
                let blocking = (0..working.count)
                    .filter(|&k| r[k] > DEPENDENCE_TOLERANCE)
                    .map(|k| (k, working.multiplier[k] / r[k]))
                    .min_by(|a, b| a.1.total_cmp(&b.1));
                let curvature = -self.rows.dir[p].dot(&z);
                let dependent = curvature <= DEPENDENCE_TOLERANCE * p_gain;
                let full = if dependent {
                    f64::INFINITY
                } else {
                    self.rows.violation(p, &du).max(0.0) / curvature
                };
                let partial = blocking.map_or(f64::INFINITY, |(_, t)| t);
                if dependent && blocking.is_none() {
                    return DualOutcome::Infeasible;
                }
                let t = full.min(partial);
                if !dependent {
                    du += z * t;
                }
                for k in 0..working.count {
                    working.multiplier[k] = (working.multiplier[k] - t * r[k]).max(0.0);
                }
                added += t;
                if full <= partial {
                    // Independent rows number at most n; one more means rounding hid a
                    // dependence.
                    if working.count == self.n {
                        return DualOutcome::GaveUp;
                    }
                    working.push(p, added);
                    break;
                }
                working.remove(blocking.map_or(0, |(k, _)| k));
            }
        }
        self.rows.multiplier.iter_mut().for_each(|m| *m = 0.0);
        for k in 0..working.count {
            self.rows.multiplier[working.rows[k]] = working.multiplier[k];
        }
        DualOutcome::Solved(du, steps)
    }

    /// The most violated live row not in the working set, if any is violated beyond `tol`.
    fn most_violated_outside(
        &self,
        working: &WorkingSet,
        du: &JointVector,
        tol: f64,
    ) -> Option<usize> {
        self.live_rows()
            .filter(|&i| self.rows.is_used(i) && !working.rows[..working.count].contains(&i))
            .map(|i| (i, self.rows.violation(i, du)))
            .filter(|&(_, v)| v > tol)
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(i, _)| i)
    }

    /// Primal direction `z` (the change of `du` per unit of row `p`'s multiplier, keeping the
    /// working rows active) and dual direction `r` (the change of the working multipliers);
    /// `w_p = Q^-1 a_p`.
    /// `None` when the working set's Schur complement is not positive definite.
    fn dual_step_directions(
        &self,
        metric: &Metric,
        working: &WorkingSet,
        p: usize,
        w_p: &JointVector,
    ) -> Option<(JointVector, JointVector)> {
        let count = working.count;
        let (w, schur) = self.schur_complement(metric, &working.rows[..count]);
        let mut coupling = JointVector::zeros();
        for (k, wk) in w.iter().enumerate().take(count) {
            coupling[k] = wk.dot(&self.rows.dir[p]);
        }
        let r = schur?.solve(&coupling);
        let mut z = -w_p;
        for (k, wk) in w.iter().enumerate().take(count) {
            z += wk * r[k];
        }
        Some((z, r))
    }

    /// The rows of the current problem: its general rows, then the 2n bound rows.
    fn live_rows(&self) -> impl Iterator<Item = usize> {
        (0..self.n_general).chain(self.max_rows..self.max_rows + 2 * self.n)
    }

    /// Row set index of row `r` of the current solver: its general rows, then the bound rows.
    fn row_of(&self, r: usize) -> usize {
        let capacity = self.solvers[self.current].capacity;
        if r < capacity {
            r
        } else {
            self.max_rows + (r - capacity)
        }
    }

    /// Moves tiny bound violations of the interior-point answer onto the bounds.
    fn clamp_to_bounds(&self, du: &mut JointVector) {
        for j in 0..self.n {
            for i in [self.max_rows + j, self.max_rows + self.n + j] {
                if self.rows.is_used(i) && self.rows.violation(i, du) > 0.0 {
                    du[j] = self.rows.dir[i][j] * self.rows.rhs[i];
                }
            }
        }
    }

    fn check_feasible(&self, du: &JointVector) -> Result<(), QpError> {
        let tol = self.settings.tolerance;
        let worst = self
            .live_rows()
            .map(|i| self.rows.violation(i, du))
            .fold(0.0, f64::max);
        if worst > tol {
            return Err(QpError::SolverFailed(format!(
                "interior-point answer violates a row by {worst:e} (tolerance {tol:e})"
            )));
        }
        Ok(())
    }

    /// Assembles the solution, converting unit-row multipliers to the caller's row scaling.
    fn solution(&self, u_ref: &JointVector, du: &JointVector, path: QpPath, it: u32) -> QpSolution {
        let n = self.n;
        let mut u = JointVector::zeros();
        for j in 0..n {
            u[j] = u_ref[j] + du[j];
        }
        let mut row_multipliers = [0.0; MAX_QP_ROWS];
        for (i, m) in row_multipliers.iter_mut().enumerate().take(self.max_rows) {
            if self.rows.is_used(i) {
                *m = self.rows.multiplier[i] / self.rows.norm[i];
            }
        }
        let mut upper_multipliers = JointVector::zeros();
        let mut lower_multipliers = JointVector::zeros();
        for j in 0..n {
            upper_multipliers[j] = self.rows.multiplier[self.max_rows + j];
            lower_multipliers[j] = self.rows.multiplier[self.max_rows + n + j];
        }
        QpSolution {
            u,
            path,
            iterations: it,
            upper_multipliers,
            lower_multipliers,
            row_multipliers,
            row_count: self.max_rows,
        }
    }
}

fn dot_n(a: &JointVector, b: &JointVector, n: usize) -> f64 {
    a.rows(0, n).dot(&b.rows(0, n))
}

/// Nonzeros of the dense upper triangle of the n x n identity, column by column.
fn identity_upper_values(n: usize) -> Vec<f64> {
    let mut values = Vec::with_capacity(n * (n + 1) / 2);
    for col in 0..n {
        for row in 0..=col {
            values.push(if row == col { 1.0 } else { 0.0 });
        }
    }
    values
}

/// Clarabel with the fixed pattern (dense upper-triangular P, dense A) and data updates allowed.
fn build_solver(
    n: usize,
    total_rows: usize,
    p_values: &[f64],
    settings: &QpSettings,
) -> Result<DefaultSolver<f64>, QpError> {
    let mut p_colptr = vec![0];
    let mut p_rowval = Vec::new();
    for col in 0..n {
        p_rowval.extend(0..=col);
        p_colptr.push(p_rowval.len());
    }
    let p = CscMatrix::new(n, n, p_colptr, p_rowval, p_values.to_vec());
    let a_colptr = (0..=n).map(|col| col * total_rows).collect();
    let a_rowval = (0..n).flat_map(|_| 0..total_rows).collect();
    let a = CscMatrix::new(total_rows, n, a_colptr, a_rowval, vec![0.0; total_rows * n]);
    let q = vec![0.0; n];
    let b = vec![UNUSED_ROW_RHS; total_rows];
    let cones: [SupportedConeT<f64>; 1] = [NonnegativeConeT(total_rows)];
    let solver_settings = DefaultSettings {
        verbose: false,
        max_iter: settings.max_iter,
        // Rows are normalised here; Clarabel's equilibration would be frozen at the placeholder
        // data of this set-up, and presolve / zero dropping forbid data updates.
        equilibrate_enable: false,
        presolve_enable: false,
        input_sparse_dropzeros: false,
        tol_feas: 1e-10,
        tol_gap_abs: 1e-10,
        tol_gap_rel: 1e-10,
        ..DefaultSettings::default()
    };
    let solver = DefaultSolver::new(&p, &q, &a, &b, &cones, solver_settings)
        .map_err(|e| QpError::SolverFailed(format!("clarabel set-up: {e}")))?;
    if !solver.is_data_update_allowed() {
        return Err(QpError::SolverFailed(
            "clarabel refuses data updates".into(),
        ));
    }
    Ok(solver)
}
