//! The control modification QP of the safe set algorithm (paper eq. 10).
//!
//! ```text
//! minimize (u - u_ref)^T Q (u - u_ref)   subject to   A u <= b,   lo <= u <= hi
//! ```
//!
//! Solved in the modification `du = u - u_ref` (the paper's variable). With [`QpMethod::Auto`]
//! by the cheapest exact method that applies:
//! 1. `u_ref` already feasible: returned unchanged ([`QpPath::Unconstrained`]);
//! 2. exactly one constraint active at the optimum: the Q-metric projection onto that half-space
//!    in closed form ([`QpPath::ClosedForm`], `closed_form.rs`);
//! 3. otherwise the dual active-set method of Goldfarb and Idnani ([`QpPath::ActiveSet`],
//!    `dual_active_set.rs`), exact and finite for positive definite `Q`, which also proves
//!    infeasibility without a solver;
//!
//! Every solve of [`QpMethod::Auto`] is bounded: the dual active set takes at most
//! [`QpSettings::max_active_set_steps`] steps (default `4 (rows + 2 n) + 10`, see
//! [`default_step_cap`]); a problem that exhausts them is [`QpError::StepCapReached`], never an
//! open-ended solve. The interior-point solver Clarabel ([`QpPath::InteriorPoint`],
//! `interior_point.rs`, followed by an active-set polish that makes the KKT conditions hold to
//! rounding error) runs only with [`QpMethod::InteriorPointOnly`], a reference for the exact
//! methods (it may allocate and takes up to 100 iterations); its solvers are built only then.
//!
//! Every row is normalised to a unit direction before solving, so the feasibility tolerance is a
//! distance in the units of `u`. Only the first `n` entries of every vector and the leading
//! `n x n` block of `Q` are read.

mod closed_form;
mod dual_active_set;
mod interior_point;
mod rows;
mod settings;

use thiserror::Error;

use crate::robot::{JointMatrix, JointVector, MAX_DOF};
use dual_active_set::{Certificate, DualOutcome};
use interior_point::InteriorPoint;
use rows::{LoadedRows, Metric};
pub use settings::{default_step_cap, QpMethod, QpSettings, LADDER_STEP_BUDGET};

/// Largest number of general rows (`A u <= b`) a [`SafeControlQp`] can be built for; the
/// controller keeps the rows of the closest pairs when more would qualify (a 7-DoF arm from
/// URDF with 17 capsules and the 10-capsule human).
pub const MAX_QP_ROWS: usize = 128;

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
    /// Dual active-set steps or interior-point iterations (0 for the other paths).
    pub iterations: u32,
    /// Multipliers of `u <= hi` (non-negative).
    pub upper_multipliers: JointVector,
    /// Multipliers of `lo <= u` (non-negative).
    pub lower_multipliers: JointVector,
    row_multipliers: [f64; MAX_QP_ROWS],
    row_count: usize,
}

impl QpSolution {
    /// Multipliers of the general rows, one per row given to the solve, in order
    /// (non-negative, in the caller's row scaling).
    pub fn row_multipliers(&self) -> &[f64] {
        &self.row_multipliers[..self.row_count]
    }

    /// Whether the control differs from the reference.
    pub fn is_modified(&self) -> bool {
        self.path != QpPath::Unconstrained
    }
}

/// The control of a solve without its multipliers ([`SafeControlQp::solve_control`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QpControl {
    /// Optimal control (entries past `n` are zero).
    pub u: JointVector,
    /// Method that produced it.
    pub path: QpPath,
    /// Dual active-set steps or interior-point iterations (0 for the other paths).
    pub iterations: u32,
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
    /// The dual active set used all its steps (the cap given, see
    /// [`QpSettings::max_active_set_steps`]) without an answer.
    #[error("the dual active set reached its cap of {0} steps")]
    StepCapReached(u32),
    /// Rounding broke the independence of the dual active set's working rows.
    #[error("the dual active set lost the independence of its working rows")]
    NumericallyStuck,
    /// Dimensions, non-finite data or a Q that is not symmetric positive definite.
    #[error("invalid QP: {0}")]
    InvalidProblem(String),
}

/// One problem of [`SafeControlQp::solve_control`]: `min (u - u_ref)^T weight (u - u_ref)`
/// subject to `rows` and `lo <= u <= hi`.
#[derive(Clone, Copy)]
pub struct QpProblem<'a> {
    /// `Q`, symmetric positive definite on its leading block.
    pub weight: &'a JointMatrix,
    /// The reference control.
    pub u_ref: &'a JointVector,
    /// Rows `a^T u <= b`.
    pub rows: &'a [LinearConstraint],
    /// Lower bounds (may be infinite).
    pub lo: &'a JointVector,
    /// Upper bounds (may be infinite).
    pub hi: &'a JointVector,
}

/// The safe-control modification QP with its buffers (and, for
/// [`QpMethod::InteriorPointOnly`], prebuilt interior-point solvers).
pub struct SafeControlQp {
    n: usize,
    max_rows: usize,
    settings: QpSettings,
    rows: LoadedRows,
    /// Built only for [`QpMethod::InteriorPointOnly`].
    interior_point: Option<InteriorPoint>,
    /// The certificate of the last solve the dual active set found infeasible, with the
    /// generation of the row directions it holds for.
    infeasibility: Option<(Certificate, u64)>,
    /// A further cap on the dual active-set steps of each solve (see
    /// [`SafeControlQp::set_step_limit`]).
    step_limit: Option<u32>,
    /// Dual active-set steps of the last solve (0 when it took another path).
    last_steps: u32,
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
    /// QP with `n` variables (1..=MAX_DOF) and up to `max_rows` general rows (at most 128).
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
        let interior_point = match settings.method {
            QpMethod::Auto => None,
            QpMethod::InteriorPointOnly => Some(InteriorPoint::new(n, max_rows, &settings)?),
        };
        Ok(Self {
            n,
            max_rows,
            interior_point,
            settings,
            rows: LoadedRows::new(n, max_rows),
            infeasibility: None,
            step_limit: None,
            last_steps: 0,
        })
    }

    /// Closest control to `u_ref` in the `Q` metric that satisfies `rows` and `lo <= u <= hi`.
    ///
    /// Infinite bounds are allowed (no bound). `lo > hi` or contradictory rows give
    /// [`QpError::Infeasible`]; with [`QpMethod::Auto`] a problem the dual active set cannot
    /// finish within its cap gives [`QpError::StepCapReached`] (or
    /// [`QpError::NumericallyStuck`]), never an interior-point solve.
    pub fn solve(
        &mut self,
        q: &JointMatrix,
        u_ref: &JointVector,
        rows: &[LinearConstraint],
        lo: &JointVector,
        hi: &JointVector,
    ) -> Result<QpSolution, QpError> {
        let problem = QpProblem {
            weight: q,
            u_ref,
            rows,
            lo,
            hi,
        };
        let control = self.solve_control(&problem)?;
        Ok(self.solution(control))
    }

    /// [`SafeControlQp::solve`] without the multipliers: the control, the method and its
    /// iterations (what a caller that only applies the control needs, without assembling
    /// [`QpSolution`]'s multiplier arrays). `solve` is this plus the multipliers, so the
    /// control is the same, bit for bit.
    pub fn solve_control(&mut self, problem: &QpProblem) -> Result<QpControl, QpError> {
        let QpProblem {
            weight,
            u_ref,
            rows,
            lo,
            hi,
        } = *problem;
        let (du, path, iterations) = self.solve_modification(weight, u_ref, rows, lo, hi)?;
        Ok(QpControl {
            u: control(u_ref, &du, self.n),
            path,
            iterations,
        })
    }

    /// The modification `du`, the method and its iterations; the multipliers stay in `rows`.
    fn solve_modification(
        &mut self,
        q: &JointMatrix,
        u_ref: &JointVector,
        rows: &[LinearConstraint],
        lo: &JointVector,
        hi: &JointVector,
    ) -> Result<(JointVector, QpPath, u32), QpError> {
        self.last_steps = 0;
        self.validate_input(u_ref, rows, lo, hi)?;
        let metric = Metric::factor(q, self.n)?;
        let tol = self.settings.tolerance;
        self.rows.load(u_ref, rows, lo, hi, tol)?;
        let Some(candidate) = closed_form::farthest_violated_row(&self.rows, &metric, tol) else {
            self.rows.clear_multipliers();
            return Ok((JointVector::zeros(), QpPath::Unconstrained, 0));
        };
        let Some(interior_point) = self.interior_point.as_mut() else {
            return self.solve_exactly(&metric, candidate);
        };
        let (du, iterations) = interior_point.solve(q, &metric, &mut self.rows)?;
        Ok((du, QpPath::InteriorPoint, iterations))
    }

    /// The bounded methods of [`QpMethod::Auto`]: the closed form onto `candidate`, the
    /// farthest violated row, else the dual active set within its step cap.
    fn solve_exactly(
        &mut self,
        metric: &Metric,
        candidate: usize,
    ) -> Result<(JointVector, QpPath, u32), QpError> {
        let tol = self.settings.tolerance;
        if let Some(du) = closed_form::project_onto_row(&mut self.rows, metric, candidate, tol) {
            return Ok((du, QpPath::ClosedForm, 0));
        }
        let cap = self
            .settings
            .max_active_set_steps
            .unwrap_or_else(|| default_step_cap(self.rows.n_general, self.n))
            .min(self.step_limit.unwrap_or(u32::MAX))
            .max(1);
        let steps = &mut self.last_steps;
        match dual_active_set::solve(&mut self.rows, metric, tol, cap, steps) {
            DualOutcome::Solved(du, steps) => Ok((du, QpPath::ActiveSet, steps)),
            DualOutcome::Infeasible(certificate) => {
                self.infeasibility = Some((certificate, self.rows.generation));
                Err(QpError::Infeasible)
            }
            DualOutcome::CapReached => Err(QpError::StepCapReached(cap)),
            DualOutcome::Stuck => Err(QpError::NumericallyStuck),
        }
    }

    /// Caps the dual active-set steps of every following solve at `limit` as well (at least
    /// one step), until set again; `None`: only the settings' cap.
    pub fn set_step_limit(&mut self, limit: Option<u32>) {
        self.step_limit = limit;
    }

    /// Most dual active-set steps all solves of one controller step take together (the
    /// settings' `ladder_step_budget`).
    pub fn ladder_step_budget(&self) -> u32 {
        self.settings.ladder_step_budget
    }

    /// How many dual active-set steps the last solve took (0 on the other paths).
    pub fn last_active_set_steps(&self) -> u32 {
        self.last_steps
    }

    /// Whether the last infeasible solve's certificate proves that no `u` keeps `rows` (the
    /// rows of that solve, each with the same `a`; any right-hand sides), `lo <= u <= hi`
    /// and the same `u_ref`, even with each row and bound loosened by
    /// `relative_slack (1 + |bound|)` (the bound in units of `u`, a row measured along its
    /// unit direction): then [`SafeControlQp::solve`] can only fail or answer a `u` that
    /// breaks one of them by more, and need not run. Costs one pass over the certificate's
    /// at most `n + 1` rows; `false` whenever it cannot tell.
    pub fn proves_infeasible(
        &self,
        u_ref: &JointVector,
        rows: &[LinearConstraint],
        lo: &JointVector,
        hi: &JointVector,
        relative_slack: f64,
    ) -> bool {
        let Some((certificate, generation)) = &self.infeasibility else {
            return false;
        };
        let loaded = &self.rows;
        if *generation != loaded.generation || rows.len() != loaded.n_general {
            return false;
        }
        let (n, max_rows) = (self.n, loaded.max_rows);
        // gap = -sum y_i rhs_i; residual = sum y_i dir_i; allowed = sum y_i slack_i.
        let (mut gap, mut allowed) = (0.0, 0.0);
        let mut residual = JointVector::zeros();
        for (&i, &y) in certificate
            .rows
            .iter()
            .zip(&certificate.weight)
            .take(certificate.count)
        {
            let (rhs, bound) = if i < max_rows {
                if i >= rows.len() || !loaded.loaded_from(i, &rows[i].a, u_ref) {
                    return false;
                }
                let b = rows[i].b;
                (loaded.reloaded_rhs(i, b), b / loaded.norm[i])
            } else if i < max_rows + n {
                let j = i - max_rows;
                (hi[j] - u_ref[j], hi[j])
            } else {
                let j = i - max_rows - n;
                (u_ref[j] - lo[j], lo[j])
            };
            if !loaded.is_used(i) {
                return false;
            }
            gap -= y * rhs;
            allowed += y * relative_slack * (1.0 + bound.abs());
            residual += loaded.dir[i] * y;
        }
        // |residual^T du| over every u within its slack of the box.
        let reach = (0..n)
            .map(|j| {
                let widest = (hi[j] - u_ref[j]).abs().max((u_ref[j] - lo[j]).abs());
                let slack = relative_slack * (1.0 + lo[j].abs().max(hi[j].abs()));
                residual[j].abs() * (widest + slack)
            })
            .sum::<f64>();
        // Some row then misses by more than twice its slack: a margin for rounding.
        let proven = gap - reach > 2.0 * allowed;
        proven && gap.is_finite() && reach.is_finite()
    }

    fn validate_input(
        &self,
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
        Ok(())
    }

    /// `control` with the multipliers its solve left in `rows`, converted from unit rows to the
    /// caller's row scaling.
    fn solution(&self, control: QpControl) -> QpSolution {
        let QpControl {
            u,
            path,
            iterations,
        } = control;
        let n = self.n;
        let row_count = self.rows.n_general;
        let mut row_multipliers = [0.0; MAX_QP_ROWS];
        for (i, m) in row_multipliers.iter_mut().enumerate().take(row_count) {
            if self.rows.is_used(i) {
                *m = self.rows.multiplier[i] / self.rows.norm[i];
            }
        }
        let mut upper_multipliers = JointVector::zeros();
        let mut lower_multipliers = JointVector::zeros();
        for j in 0..n {
            upper_multipliers[j] = self.rows.multiplier[self.rows.upper_bound_row(j)];
            lower_multipliers[j] = self.rows.multiplier[self.rows.lower_bound_row(j)];
        }
        QpSolution {
            u,
            path,
            iterations,
            upper_multipliers,
            lower_multipliers,
            row_multipliers,
            row_count,
        }
    }
}

/// The answer to a problem without rows whose `u_ref` is inside the box `[lo, hi]`: the
/// unconstrained path (`u_ref + 0` on the `n` joints, zero past them) without a solve;
/// `None` when `u_ref` leaves the box. The weight does not matter.
#[inline]
pub fn unconstrained_answer(
    u_ref: &JointVector,
    lo: &JointVector,
    hi: &JointVector,
    n: usize,
) -> Option<JointVector> {
    let inside = (0..n).all(|j| lo[j] <= u_ref[j] && u_ref[j] <= hi[j]);
    // `u_ref + 0` as the solver's `u_ref + du` with `du = 0` forms it.
    inside.then(|| JointVector::from_fn(|j, _| if j < n { u_ref[j] + 0.0 } else { 0.0 }))
}

/// `u_ref + du` on the `n` joints, zero past them.
fn control(u_ref: &JointVector, du: &JointVector, n: usize) -> JointVector {
    let mut u = JointVector::zeros();
    for j in 0..n {
        u[j] = u_ref[j] + du[j];
    }
    u
}

#[cfg(test)]
mod tests;
