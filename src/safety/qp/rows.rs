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
pub(super) struct LoadedRows {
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
    /// The caller's row `a` each general row was last normalised from, and `a^T u_ref` for
    /// [`LoadedRows::loaded_reference`]: a row loaded again with the same `a` and `u_ref` (the
    /// relaxation ladder changes only right-hand sides) reuses them, bit for bit.
    source: Vec<JointVector>,
    reference_dot: Vec<f64>,
    /// The `u_ref` of the last load (`None` before the first).
    loaded_reference: Option<JointVector>,
    /// Changes whenever a general row's direction does (an infeasibility certificate of
    /// these directions is only valid while it stays).
    pub(super) generation: u64,
}

impl LoadedRows {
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
            source: vec![JointVector::zeros(); max_rows],
            reference_dot: vec![0.0; max_rows],
            loaded_reference: None,
            generation: 0,
        }
    }

    fn set_unused(&mut self, i: usize) {
        self.dir[i] = JointVector::zeros();
        self.rhs[i] = UNUSED_ROW_RHS;
        self.norm[i] = 0.0;
        if i < self.max_rows {
            // A zero source never matches a used row again without normalising.
            self.source[i] = JointVector::zeros();
            self.generation += 1;
        }
    }

    /// Whether row `i` constrains anything.
    pub(super) fn is_used(&self, i: usize) -> bool {
        self.norm[i] > 0.0
    }

    /// `dir_i^T du - rhs_i`: positive means violated (units of `u`).
    #[inline]
    pub(super) fn violation(&self, i: usize, du: &JointVector) -> f64 {
        self.dir[i].dot(du) - self.rhs[i]
    }

    /// Whether unit row `i` holds to any `tol >= 0` without its dot product: its right-hand
    /// side exceeds `reach` ([`LoadedRows::reach_of`] of a `du` and `tol`), so
    /// `dir_i^T du <= |du| < rhs_i - tol`.
    #[inline]
    pub(super) fn clearly_holds(&self, i: usize, reach: f64) -> bool {
        self.rhs[i] > reach
    }

    /// The `reach` of [`LoadedRows::clearly_holds`] at `du` and `tol`: `|du| + tol`, with `|du|`
    /// inflated far beyond the rounding of the norm, of a unit direction and of the dot
    /// product (a few parts in 1e16). NaN (no row clearly holds) when `du` is not finite.
    pub(super) fn reach_of(du: &JointVector, tol: f64) -> f64 {
        du.norm() * (1.0 + 1e-9) + tol
    }

    /// [`LoadedRows::violation`] of bound row `i` (`max_rows <= i < max_rows + 2n`), whose
    /// direction is `+-e_j`: `+-du_j - rhs_i`, the same value without the eight products
    /// (the dot's other terms are zeros; only the sign of a zero result can differ).
    #[inline]
    pub(super) fn bound_violation(&self, i: usize, du: &JointVector) -> f64 {
        let k = i - self.max_rows;
        let v = if k < self.n {
            du[k] - self.rhs[i]
        } else {
            -du[k - self.n] - self.rhs[i]
        };
        debug_assert!(v == self.violation(i, du) || v.is_nan());
        v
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
        let same_reference = self.loaded_reference.is_some_and(|r| same_bits(&r, u_ref));
        self.loaded_reference = Some(*u_ref);
        for (i, row) in rows.iter().enumerate() {
            if same_reference && self.is_used(i) && same_bits(&self.source[i], &row.a) {
                // Only the right-hand side changed: the same division as below.
                self.rhs[i] = self.reloaded_rhs(i, row.b);
                continue;
            }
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
        let reference_dot = a.rows(0, self.n).dot(&u_ref.rows(0, self.n));
        let slack = row.b - reference_dot;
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
        self.source[i] = row.a;
        self.reference_dot[i] = reference_dot;
        self.generation += 1;
        Ok(())
    }

    /// Whether general row `i` was last loaded from `a` with `u_ref` (then only its
    /// right-hand side can differ in a new load).
    pub(super) fn loaded_from(&self, i: usize, a: &JointVector, u_ref: &JointVector) -> bool {
        self.is_used(i)
            && same_bits(&self.source[i], a)
            && self.loaded_reference.is_some_and(|r| same_bits(&r, u_ref))
    }

    /// Right-hand side in `du` coordinates that a load of general row `i` (see
    /// [`LoadedRows::loaded_from`]) with right-hand side `b` gives.
    pub(super) fn reloaded_rhs(&self, i: usize, b: f64) -> f64 {
        (b - self.reference_dot[i]) / self.norm[i]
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

/// Whether `x` and `y` hold the same bits in every entry (`-0.0` differs from `0.0`).
fn same_bits(x: &JointVector, y: &JointVector) -> bool {
    x.iter()
        .zip(y.iter())
        .all(|(a, b)| a.to_bits() == b.to_bits())
}

/// Factor of a symmetric positive definite `n x n` block padded to 8x8.
pub(super) type PaddedCholesky = Cholesky<f64, nalgebra::Const<MAX_DOF>>;

/// Cholesky factor of the leading `count x count` block of a symmetric matrix (the dual
/// active set's Schur complements, `count <= n`), factored and solved in nalgebra's order of
/// operations: the factor and every solve are those of [`PaddedCholesky`] on the
/// identity-padded matrix (up to the sign of an exact zero), without touching the padding.
pub(super) struct LeadingCholesky {
    /// Lower factor in the leading block (the rest is left as given).
    l: JointMatrix,
    count: usize,
}

impl LeadingCholesky {
    /// Factors the leading `count x count` block of `m` (only its lower triangle is read);
    /// `None` when it is not positive definite.
    pub(super) fn new(mut m: JointMatrix, count: usize) -> Option<Self> {
        for j in 0..count {
            for k in 0..j {
                let factor = -m[(j, k)];
                for i in j..count {
                    m[(i, j)] += factor * m[(i, k)];
                }
            }
            let diag = m[(j, j)];
            // As nalgebra: a zero, negative or NaN pivot is no factor.
            if diag == 0.0 || diag.is_nan() || diag < 0.0 {
                return None;
            }
            let denom = diag.sqrt();
            m[(j, j)] = denom;
            for i in j + 1..count {
                m[(i, j)] /= denom;
            }
        }
        Some(Self { l: m, count })
    }

    /// The solution `x` of `M x = b` in the first `count` entries; the others are `b`'s.
    pub(super) fn solve(&self, b: &JointVector) -> JointVector {
        let (l, count) = (&self.l, self.count);
        let mut x = *b;
        for i in 0..count {
            let coeff = x[i] / l[(i, i)];
            x[i] = coeff;
            for r in i + 1..count {
                x[r] += -coeff * l[(r, i)];
            }
        }
        for i in (0..count).rev() {
            let mut dot = 0.0;
            for r in i + 1..count {
                dot += l[(r, i)] * x[r];
            }
            x[i] = (x[i] - dot) / l[(i, i)];
        }
        x
    }
}

/// Relative asymmetry of `Q` above which the problem is rejected.
const SYMMETRY_TOLERANCE: f64 = 1e-9;

/// An error unless the leading `n x n` block of `q` is finite and symmetric to
/// [`SYMMETRY_TOLERANCE`] relative to its largest diagonal entry.
fn validate_symmetric(q: &JointMatrix, n: usize) -> Result<(), QpError> {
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

/// Factorised metric `Q` (leading `n x n` block, identity padding so the 8x8 factor exists).
///
/// An exact identity block (the weight of an acceleration robot) is not factored: its
/// Cholesky factor is the identity, whose solve returns `v` unchanged.
pub(super) struct Metric {
    /// `None`: `Q` is the identity.
    chol: Option<PaddedCholesky>,
}

impl Metric {
    /// Factors the leading `n x n` block of `q`; an error when it is not finite, symmetric
    /// and positive definite.
    pub(super) fn factor(q: &JointMatrix, n: usize) -> Result<Self, QpError> {
        // An exact identity is finite and symmetric: only another weight needs the check.
        let identity = (0..n).all(|i| (0..n).all(|j| q[(i, j)] == if i == j { 1.0 } else { 0.0 }));
        if identity {
            return Ok(Metric { chol: None });
        }
        validate_symmetric(q, n)?;
        let mut padded = JointMatrix::identity();
        padded
            .view_mut((0, 0), (n, n))
            .copy_from(&q.view((0, 0), (n, n)));
        Cholesky::new(padded)
            .map(|chol| Metric { chol: Some(chol) })
            .ok_or_else(|| QpError::InvalidProblem("Q is not positive definite".into()))
    }

    /// `Q^-1 v`.
    #[inline]
    pub(super) fn solve(&self, v: &JointVector) -> JointVector {
        match &self.chol {
            Some(chol) => chol.solve(v),
            None => *v,
        }
    }
}

#[cfg(test)]
#[path = "rows_tests.rs"]
mod tests;
