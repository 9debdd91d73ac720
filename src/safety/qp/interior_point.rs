//! The interior-point reference solver (Clarabel, only for
//! [`super::QpMethod::InteriorPointOnly`]), built once with a fixed dense sparsity pattern and
//! only fed new data each solve, and the active-set polish of its answer.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DataUpdateError, DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
    SupportedConeT,
};

use super::dual_active_set::solve_working_set;
use super::rows::{LoadedRows, Metric, UNUSED_ROW_RHS};
use super::{QpError, QpSettings};
use crate::robot::{JointMatrix, JointVector, MAX_DOF};

/// General-row capacities of the prebuilt solvers below `max_rows`: the solver's cost grows
/// with its rows, and most problems have few.
const SOLVER_CAPACITIES: [usize; 2] = [4, 16];

/// Clarabel's gap and feasibility tolerances are this many times tighter than the QP's: they
/// are relative and on the scaled problem, and its answer must then pass the feasibility check
/// at the QP's tolerance.
const CLARABEL_TOLERANCE_DIVISOR: f64 = 10.0;

/// Clarabel's iteration limit.
const MAX_ITERATIONS: u32 = 100;

/// A prebuilt interior-point solver for up to `capacity` general rows plus the 2n bound rows.
struct SizedSolver {
    capacity: usize,
    solver: DefaultSolver<f64>,
    a_values: Vec<f64>,
    b_values: Vec<f64>,
}

/// Prebuilt Clarabel solvers of increasing row capacity and their data buffers.
pub(super) struct InteriorPoint {
    n: usize,
    tolerance: f64,
    polish: bool,
    /// Solvers by increasing capacity; the last one holds `max_rows`.
    solvers: Vec<SizedSolver>,
    /// Which solver the last solve used.
    current: usize,
    p_values: Vec<f64>,
}

impl InteriorPoint {
    /// Solvers for `n` variables and up to `max_rows` general rows.
    pub(super) fn new(n: usize, max_rows: usize, settings: &QpSettings) -> Result<Self, QpError> {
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
                solver: build_solver(n, rows, &p_values, settings.tolerance)?,
                a_values: vec![0.0; rows * n],
                b_values: vec![UNUSED_ROW_RHS; rows],
            });
        }
        Ok(Self {
            n,
            tolerance: settings.tolerance,
            polish: settings.polish,
            solvers,
            current: 0,
            p_values,
        })
    }

    /// Solves the problem in `rows` with metric `q`; returns `du` and Clarabel's iterations and
    /// writes the multipliers into `rows`.
    pub(super) fn solve(
        &mut self,
        q: &JointMatrix,
        metric: &Metric,
        rows: &mut LoadedRows,
    ) -> Result<(JointVector, u32), QpError> {
        let q_scale = self.load_data(q, rows)?;
        self.solvers[self.current].solver.solve();
        let solution = &self.solvers[self.current].solver.solution;
        match solution.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {}
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                return Err(QpError::Infeasible)
            }
            other => return Err(QpError::SolverFailed(format!("clarabel status {other:?}"))),
        }
        let iterations = solution.iterations;
        let mut du = JointVector::zeros();
        du.rows_mut(0, self.n).copy_from_slice(&solution.x);
        rows.clear_multipliers();
        for r in 0..solution.z.len() {
            let i = self.row_of(r, rows);
            // Clarabel solved with Q / q_scale: scale its duals back to the unit-row problem.
            let z = solution.z[r].max(0.0) * q_scale;
            rows.multiplier[i] = if rows.is_used(i) { z } else { 0.0 };
        }
        if self.polish {
            if let Some(polished) = self.polish(metric, rows) {
                du = polished;
            }
        }
        clamp_to_bounds(rows, &mut du);
        check_feasible(rows, &du, self.tolerance)?;
        Ok((du, iterations))
    }

    /// Writes `Q / q_scale` and the rows into the smallest solver that holds them; returns
    /// `q_scale`.
    fn load_data(&mut self, q: &JointMatrix, rows: &LoadedRows) -> Result<f64, QpError> {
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
            .position(|sz| sz.capacity >= rows.n_general)
            .unwrap_or(self.solvers.len() - 1);
        let rows_in_solver = self.solvers[self.current].b_values.len();
        for r in 0..rows_in_solver {
            let i = self.row_of(r, rows);
            let sized = &mut self.solvers[self.current];
            sized.b_values[r] = rows.rhs[i];
            for col in 0..n {
                sized.a_values[col * rows_in_solver + r] = rows.dir[i][col];
            }
        }
        let update = |e: DataUpdateError| QpError::SolverFailed(e.to_string());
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
    fn polish(&self, metric: &Metric, rows: &mut LoadedRows) -> Option<JointVector> {
        let tol = self.tolerance;
        let mut active = [0usize; MAX_DOF];
        let mut count = 0;
        let solution = &self.solvers[self.current].solver.solution;
        for r in 0..solution.z.len() {
            let i = self.row_of(r, rows);
            if rows.is_used(i) && solution.z[r] > solution.s[r] {
                if count == self.n {
                    return None;
                }
                active[count] = i;
                count += 1;
            }
        }
        let active = &active[..count];
        let (du, lambda) = solve_working_set(rows, metric, active, tol)?;
        if lambda.iter().take(count).any(|&l| l < -tol) {
            return None;
        }
        if rows.live_rows().any(|k| rows.violation(k, &du) > tol) {
            return None;
        }
        rows.clear_multipliers();
        for (r, &i) in active.iter().enumerate() {
            rows.multiplier[i] = lambda[r].max(0.0);
        }
        Some(du)
    }

    /// Row set index of row `r` of the current solver: its general rows, then the bound rows.
    fn row_of(&self, r: usize, rows: &LoadedRows) -> usize {
        let capacity = self.solvers[self.current].capacity;
        if r < capacity {
            r
        } else {
            rows.max_rows + (r - capacity)
        }
    }
}

/// Moves tiny bound violations of the interior-point answer onto the bounds.
fn clamp_to_bounds(rows: &LoadedRows, du: &mut JointVector) {
    for j in 0..rows.n {
        for i in [rows.upper_bound_row(j), rows.lower_bound_row(j)] {
            if rows.is_used(i) && rows.violation(i, du) > 0.0 {
                du[j] = rows.dir[i][j] * rows.rhs[i];
            }
        }
    }
}

/// An error when `du` violates a live row by more than `tol`.
fn check_feasible(rows: &LoadedRows, du: &JointVector, tol: f64) -> Result<(), QpError> {
    let worst = rows
        .live_rows()
        .map(|i| rows.violation(i, du))
        .fold(0.0, f64::max);
    if worst > tol {
        return Err(QpError::SolverFailed(format!(
            "interior-point answer violates a row by {worst:e} (tolerance {tol:e})"
        )));
    }
    Ok(())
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

/// Clarabel with the fixed pattern (dense upper-triangular P, dense A) and data updates allowed;
/// `tolerance` is the QP's (units of `u`).
fn build_solver(
    n: usize,
    total_rows: usize,
    p_values: &[f64],
    tolerance: f64,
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
    let clarabel_tolerance = tolerance / CLARABEL_TOLERANCE_DIVISOR;
    let solver_settings = DefaultSettings {
        verbose: false,
        max_iter: MAX_ITERATIONS,
        // Rows are normalised here; Clarabel's equilibration would be frozen at the placeholder
        // data of this set-up, and presolve / zero dropping forbid data updates.
        equilibrate_enable: false,
        presolve_enable: false,
        input_sparse_dropzeros: false,
        tol_feas: clarabel_tolerance,
        tol_gap_abs: clarabel_tolerance,
        tol_gap_rel: clarabel_tolerance,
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
