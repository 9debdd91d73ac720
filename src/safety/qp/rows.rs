//! The normalised rows of one problem in `du = u - u_ref` coordinates, and the factorised metric.

use nalgebra::Cholesky;

use super::{LinearConstraint, QpError};
use crate::robot::{JointMatrix, JointVector, MAX_DOF};

/// Right-hand side of a placeholder row `0 <= 1`: an unused row with a comfortable slack.
pub(super) const UNUSED_ROW_RHS: f64 = 1.0;

/// The normalised rows of one problem in `du` coordinates: `dir_i^T du <= rhs_i`.
///
/// Layout: `max_rows` general rows, then `n` upper bounds, then `n` lower bounds. Unused rows
/// (missing general rows, infinite bounds, zero rows) have `dir = 0`, `rhs = 1`, `norm = 0`.
pub(super) struct RowSet {
    /// Number of variables.
    pub(super) n: usize,
    /// Capacity of general rows; the bound rows start here.
    pub(super) max_rows: usize,
    /// General rows of the current problem.
    pub(super) n_general: usize,
    /// Unit row directions.
    pub(super) dir: Vec<JointVector>,
    /// Right-hand sides in `du` coordinates, divided by the row norm (units of `u`).
    pub(super) rhs: Vec<f64>,
    /// Norm of the caller's row (0 for an unused row).
    pub(super) norm: Vec<f64>,
    /// KKT multipliers of the unit rows, written by the method that solved.
    pub(super) multiplier: Vec<f64>,
}

impl RowSet {
    /// Row set for `n` variables and `max_rows` general rows, all unused.
    pub(super) fn new(n: usize, max_rows: usize) -> Self {
        let total = max_rows + 2 * n;
        Self {
            n,
            max_rows,
            n_general: 0,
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

    /// Whether row `i` constrains anything.
    pub(super) fn is_used(&self, i: usize) -> bool {
        self.norm[i] > 0.0
    }

    /// `dir_i^T du - rhs_i`: positive means violated (units of `u`).
    pub(super) fn violation(&self, i: usize, du: &JointVector) -> f64 {
        self.dir[i].dot(du) - self.rhs[i]
    }

    /// The rows of the current problem: its general rows, then the 2n bound rows.
    pub(super) fn live_rows(&self) -> impl Iterator<Item = usize> {
        (0..self.n_general).chain(self.max_rows..self.max_rows + 2 * self.n)
    }

    /// Index of the upper-bound row of variable `j`.
    pub(super) fn upper_bound_row(&self, j: usize) -> usize {
        self.max_rows + j
    }

    /// Index of the lower-bound row of variable `j`.
    pub(super) fn lower_bound_row(&self, j: usize) -> usize {
        self.max_rows + self.n + j
    }

    /// Sets every multiplier to zero (before a method writes its active ones).
    pub(super) fn clear_multipliers(&mut self) {
        self.multiplier.iter_mut().for_each(|m| *m = 0.0);
    }

    /// Fills the normalised rows of `A u <= b`, `lo <= u <= hi` in `du` coordinates.
    pub(super) fn load(
        &mut self,
        u_ref: &JointVector,
        rows: &[LinearConstraint],
        lo: &JointVector,
        hi: &JointVector,
        tol: f64,
    ) -> Result<(), QpError> {
        let n = self.n;
        if (0..n).any(|j| lo[j] > hi[j]) {
            return Err(QpError::Infeasible);
        }
        // Only rows the previous problem used can be stale: clear those, load the new ones.
        let previous = self.n_general;
        self.n_general = rows.len();
        for i in rows.len()..previous.max(rows.len()) {
            self.set_unused(i);
        }
        for (i, row) in rows.iter().enumerate() {
            self.load_general_row(i, row, u_ref, tol)?;
        }
        for j in 0..n {
            self.load_bound_row(self.upper_bound_row(j), j, 1.0, hi[j] - u_ref[j]);
            self.load_bound_row(self.lower_bound_row(j), j, -1.0, u_ref[j] - lo[j]);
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
        let slack = row.b - a.rows(0, self.n).dot(&u_ref.rows(0, self.n));
        // A zero row is either always true or never true: no geometry to hand to a solver.
        if norm == 0.0 {
            self.set_unused(i);
            return if slack >= -tol {
                Ok(())
            } else {
                Err(QpError::Infeasible)
            };
        }
        self.dir[i] = a / norm;
        self.rhs[i] = slack / norm;
        self.norm[i] = norm;
        Ok(())
    }

    /// Bound row `sign * du_j <= slack`; an infinite slack means no bound.
    fn load_bound_row(&mut self, i: usize, j: usize, sign: f64, slack: f64) {
        if !slack.is_finite() {
            self.set_unused(i);
            return;
        }
        let mut dir = JointVector::zeros();
        dir[j] = sign;
        self.dir[i] = dir;
        self.rhs[i] = slack;
        self.norm[i] = 1.0;
    }
}

/// Factor of a symmetric positive definite `n x n` block padded to 8x8.
pub(super) type PaddedCholesky = Cholesky<f64, nalgebra::Const<MAX_DOF>>;

/// Factorised metric `Q` (leading `n x n` block, identity padding so the 8x8 factor exists).
pub(super) struct Metric {
    chol: PaddedCholesky,
}

impl Metric {
    /// Factors the leading `n x n` block of `q`; an error when it is not positive definite.
    pub(super) fn factor(q: &JointMatrix, n: usize) -> Result<Self, QpError> {
        let mut padded = JointMatrix::identity();
        padded
            .view_mut((0, 0), (n, n))
            .copy_from(&q.view((0, 0), (n, n)));
        Cholesky::new(padded)
            .map(|chol| Metric { chol })
            .ok_or_else(|| QpError::InvalidProblem("Q is not positive definite".into()))
    }

    /// `Q^-1 v`.
    pub(super) fn solve(&self, v: &JointVector) -> JointVector {
        self.chol.solve(v)
    }
}
