//! The dual active-set method of Goldfarb and Idnani, and the working-set KKT solve it shares
//! with the interior-point polish.
//!
//! From the unconstrained optimum `du = 0`: select the most violated row, compute the primal
//! and dual step directions, take the step length that either makes the row active (full step)
//! or drives a working multiplier to zero (partial step), then add the row or remove the
//! blocking one. Exact and finite for a positive definite `Q`, and it proves infeasibility: a
//! violated row that depends on the working set with no positive multiplier to trade.

use super::rows::{LeadingCholesky, LoadedRows, Metric};
use super::MAX_QP_ROWS;
use crate::robot::{JointMatrix, JointVector, MAX_DOF};

/// Relative size below which a row counts as depending on the working set (and a dual
/// direction entry as zero).
const DEPENDENCE_TOLERANCE: f64 = 1e-12;

/// What the dual active-set method found.
pub(super) enum DualOutcome {
    /// The optimal modification and the steps it took.
    Solved(JointVector, u32),
    /// The rows contradict each other or the bounds, as the certificate shows.
    Infeasible(Certificate),
    /// The step cap was reached before the optimum.
    CapReached,
    /// Rounding broke the working set's independence (its Schur complement is not positive
    /// definite).
    Stuck,
}

/// Farkas certificate of infeasibility: weights `y_i >= 0` on some rows with
/// `sum y_i dir_i = 0` (up to rounding) and `sum y_i rhs_i < 0`, so no `du` keeps them all.
/// It stays a proof for other right-hand sides of the same rows while that sum stays
/// negative enough (see `SafeControlQp::proves_infeasible`).
#[derive(Clone, Copy, Debug)]
pub(super) struct Certificate {
    /// Rows of the combination (the violated row and the working rows).
    pub(super) rows: [usize; MAX_DOF + 1],
    /// Their weights.
    pub(super) weight: [f64; MAX_DOF + 1],
    /// How many there are.
    pub(super) count: usize,
}

impl Certificate {
    /// The violated row `p`, dependent on the working rows with coefficients `r` of which
    /// none is positive: `a_p - sum r_k a_k = 0`.
    fn of_dependent_row(p: usize, working: &WorkingSet, r: &JointVector) -> Self {
        let mut certificate = Certificate {
            rows: [p; MAX_DOF + 1],
            weight: [0.0; MAX_DOF + 1],
            count: 1 + working.count,
        };
        certificate.weight[0] = 1.0;
        for k in 0..working.count {
            certificate.rows[1 + k] = working.rows[k];
            certificate.weight[1 + k] = (-r[k]).max(0.0);
        }
        certificate
    }
}

/// The rows held active, with their multipliers and their `Q^-1 a` (at most `n`: a row
/// joins only when independent of the others).
struct WorkingSet {
    rows: [usize; MAX_DOF],
    /// Per row of the set (general rows, then bound rows), whether it is working: the select
    /// asks this of every row at every step.
    working: [bool; MAX_QP_ROWS + 2 * MAX_DOF],
    multiplier: [f64; MAX_DOF],
    /// `Q^-1 a_i` of each working row, solved once when it joins.
    inverse_dir: [JointVector; MAX_DOF],
    /// Schur complement `S_ij = a_i^T Q^-1 a_j` of the working rows (leading block), kept as
    /// rows join and leave: the same dot products a rebuild would take.
    schur: JointMatrix,
    count: usize,
}

impl Default for WorkingSet {
    fn default() -> Self {
        Self {
            rows: [0; MAX_DOF],
            working: [false; MAX_QP_ROWS + 2 * MAX_DOF],
            multiplier: [0.0; MAX_DOF],
            inverse_dir: [JointVector::zeros(); MAX_DOF],
            schur: JointMatrix::zeros(),
            count: 0,
        }
    }
}

impl WorkingSet {
    fn push(&mut self, rows: &LoadedRows, row: usize, multiplier: f64, inverse_dir: JointVector) {
        let c = self.count;
        for k in 0..c {
            self.schur[(k, c)] = rows.dir[self.rows[k]].dot(&inverse_dir);
            self.schur[(c, k)] = rows.dir[row].dot(&self.inverse_dir[k]);
        }
        self.schur[(c, c)] = rows.dir[row].dot(&inverse_dir);
        self.working[row] = true;
        self.rows[self.count] = row;
        self.multiplier[self.count] = multiplier;
        self.inverse_dir[self.count] = inverse_dir;
        self.count += 1;
    }

    fn remove(&mut self, k: usize) {
        self.working[self.rows[k]] = false;
        for r in 0..self.count {
            for c in k..self.count - 1 {
                self.schur[(r, c)] = self.schur[(r, c + 1)];
            }
        }
        for r in k..self.count - 1 {
            for c in 0..self.count - 1 {
                self.schur[(r, c)] = self.schur[(r + 1, c)];
            }
        }
        self.rows.copy_within(k + 1..self.count, k);
        self.multiplier.copy_within(k + 1..self.count, k);
        self.inverse_dir.copy_within(k + 1..self.count, k);
        self.count -= 1;
    }

    /// Whether row `i` is working.
    fn holds(&self, i: usize) -> bool {
        self.working[i]
    }
}

/// Solves the problem in `rows`; on success the multipliers of `rows` hold the answer's.
///
/// At most `cap` steps (each one `O(n^3)` on the 8x8 blocks plus a scan of the rows):
/// [`DualOutcome::CapReached`] when they run out, [`DualOutcome::Stuck`] when rounding breaks
/// the working set's independence. `taken` receives the steps taken (at most `cap`).
pub(super) fn solve(
    rows: &mut LoadedRows,
    metric: &Metric,
    tol: f64,
    cap: u32,
    taken: &mut u32,
) -> DualOutcome {
    let mut steps = Steps {
        taken: 0,
        budget: cap,
    };
    let outcome = add_violated_rows(rows, metric, tol, &mut steps);
    *taken = steps.taken.min(cap);
    outcome
}

/// The dual active set's loop: add the most violated row until none is, within `steps`.
fn add_violated_rows(
    rows: &mut LoadedRows,
    metric: &Metric,
    tol: f64,
    steps: &mut Steps,
) -> DualOutcome {
    let mut working = WorkingSet::default();
    let mut du = JointVector::zeros();
    while let Some(p) = most_violated_outside(rows, &working, &du, tol) {
        if let Err(outcome) = add_row(rows, metric, &mut working, &mut du, p, steps) {
            return outcome;
        }
    }
    rows.clear_multipliers();
    for k in 0..working.count {
        rows.multiplier[working.rows[k]] = working.multiplier[k];
    }
    DualOutcome::Solved(du, steps.taken)
}

/// Steps taken and the most allowed.
struct Steps {
    taken: u32,
    budget: u32,
}

/// Select: the most violated live row not in the working set, if any is violated beyond `tol`.
fn most_violated_outside(
    rows: &LoadedRows,
    working: &WorkingSet,
    du: &JointVector,
    tol: f64,
) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    // A row whose slack exceeds |du| + tol is not violated: no dot product for it.
    let reach = LoadedRows::reach_of(du, tol);
    let mut consider = |i: usize, bound_row: bool| {
        if rows.clearly_holds(i, reach) || !rows.is_used(i) || working.holds(i) {
            return;
        }
        let v = if bound_row {
            rows.bound_violation(i, du)
        } else {
            rows.violation(i, du)
        };
        // The last of equally violated rows, as `Iterator::max_by` picks.
        if v > tol && best.is_none_or(|(_, b)| v.total_cmp(&b).is_ge()) {
            best = Some((i, v));
        }
    };
    // General rows, then bound rows (two loops: a chained iterator costs a branch a row).
    (0..rows.n_general).for_each(|i| consider(i, false));
    (rows.max_rows..rows.max_rows + 2 * rows.n).for_each(|i| consider(i, true));
    best.map(|(i, _)| i)
}

/// Steps primal and dual until violated row `p` joins the working set, removing the rows
/// whose multipliers reach zero on the way. `Err` carries the verdict when it cannot join.
// The verdict carries the certificate by value: boxing it would allocate on the hot path.
#[allow(clippy::result_large_err)]
fn add_row(
    rows: &LoadedRows,
    metric: &Metric,
    working: &mut WorkingSet,
    du: &mut JointVector,
    p: usize,
    steps: &mut Steps,
) -> Result<(), DualOutcome> {
    let mut added = 0.0;
    let w_p = metric.solve(&rows.dir[p]);
    let p_gain = rows.dir[p].dot(&w_p);
    loop {
        steps.taken += 1;
        if steps.taken > steps.budget {
            return Err(DualOutcome::CapReached);
        }
        let (z, r) = step_directions(rows, working, p, &w_p).ok_or(DualOutcome::Stuck)?;
        let length = step_length(rows, working, p, du, &z, &r, p_gain);
        if length.dependent && length.blocking.is_none() {
            return Err(DualOutcome::Infeasible(Certificate::of_dependent_row(
                p, working, &r,
            )));
        }
        let t = length.full.min(length.partial());
        if !length.dependent {
            *du += z * t;
        }
        for k in 0..working.count {
            working.multiplier[k] = (working.multiplier[k] - t * r[k]).max(0.0);
        }
        added += t;
        if length.full <= length.partial() {
            // Never with n rows working: `p` then counts as dependent, `full` is infinite.
            working.push(rows, p, added, w_p);
            return Ok(());
        }
        working.remove(length.blocking.map_or(0, |(k, _)| k));
    }
}

/// Primal direction `z` (the change of `du` per unit of row `p`'s multiplier, keeping the
/// working rows active) and dual direction `r` (the change of the working multipliers);
/// `w_p = Q^-1 a_p`. `None` when the working set's Schur complement is not positive definite.
fn step_directions(
    rows: &LoadedRows,
    working: &WorkingSet,
    p: usize,
    w_p: &JointVector,
) -> Option<(JointVector, JointVector)> {
    let count = working.count;
    let w = &working.inverse_dir;
    let schur = LeadingCholesky::new(working.schur, count);
    let mut coupling = JointVector::zeros();
    for (k, wk) in w.iter().enumerate().take(count) {
        coupling[k] = wk.dot(&rows.dir[p]);
    }
    let r = schur?.solve(&coupling);
    let mut z = -w_p;
    for (k, wk) in w.iter().enumerate().take(count) {
        z += wk * r[k];
    }
    Some((z, r))
}

/// The two candidate step lengths along the directions of [`step_directions`].
struct StepLength {
    /// Step that makes row `p` active (infinite when `p` depends on the working set).
    full: f64,
    /// Working-set position and step at which the first multiplier reaches zero.
    blocking: Option<(usize, f64)>,
    /// Row `p` depends on the working set: the primal direction is zero.
    dependent: bool,
}

impl StepLength {
    /// Largest dual step before a working multiplier reaches zero (infinite when none does).
    fn partial(&self) -> f64 {
        self.blocking.map_or(f64::INFINITY, |(_, t)| t)
    }
}

/// Step lengths for row `p` from `du` along `z` (primal) and `r` (dual); `p_gain = a_p^T Q^-1 a_p`.
fn step_length(
    rows: &LoadedRows,
    working: &WorkingSet,
    p: usize,
    du: &JointVector,
    z: &JointVector,
    r: &JointVector,
    p_gain: f64,
) -> StepLength {
    let blocking = (0..working.count)
        .filter(|&k| r[k] > DEPENDENCE_TOLERANCE)
        .map(|k| (k, working.multiplier[k] / r[k]))
        .min_by(|a, b| a.1.total_cmp(&b.1));
    let curvature = -rows.dir[p].dot(z);
    // With n independent rows working, every further row depends on them (`z` is zero but
    // for rounding).
    let dependent = working.count == rows.n || curvature <= DEPENDENCE_TOLERANCE * p_gain;
    let full = if dependent {
        f64::INFINITY
    } else {
        rows.violation(p, du).max(0.0) / curvature
    };
    StepLength {
        full,
        blocking,
        dependent,
    }
}

/// `w_i = Q^-1 a_i` of the rows of `active` and the factor of their Schur complement
/// `S_ij = a_i^T Q^-1 a_j` (identity-padded; `None` when not positive definite).
fn schur_complement(
    rows: &LoadedRows,
    metric: &Metric,
    active: &[usize],
) -> ([JointVector; MAX_DOF], Option<LeadingCholesky>) {
    let mut w = [JointVector::zeros(); MAX_DOF];
    for (r, &i) in active.iter().enumerate() {
        w[r] = metric.solve(&rows.dir[i]);
    }
    let schur = schur_factor(rows, active, &w);
    (w, schur)
}

/// The factor of the Schur complement `S_ij = a_i^T w_j` of the rows of `active`, with
/// `w_j = Q^-1 a_j` given (identity-padded; `None` when not positive definite).
fn schur_factor(
    rows: &LoadedRows,
    active: &[usize],
    w: &[JointVector; MAX_DOF],
) -> Option<LeadingCholesky> {
    let mut schur = JointMatrix::identity();
    for (r, &i) in active.iter().enumerate() {
        for (c, wc) in w.iter().enumerate().take(active.len()) {
            schur[(r, c)] = rows.dir[i].dot(wc);
        }
    }
    LeadingCholesky::new(schur, active.len())
}

/// Minimum of `du^T Q du` with the rows of `active` held as equalities: `du = -sum w_i l_i`,
/// `w_i = Q^-1 a_i`, from the Schur complement `S l = -rhs`. Returns `(du, l)`; `None` when `S`
/// is singular or its solution does not hold the rows to `tol`.
pub(super) fn solve_working_set(
    rows: &LoadedRows,
    metric: &Metric,
    active: &[usize],
    tol: f64,
) -> Option<(JointVector, JointVector)> {
    let count = active.len();
    let mut rhs = JointVector::zeros();
    for (r, &i) in active.iter().enumerate() {
        rhs[r] = -rows.rhs[i];
    }
    let (w, schur) = schur_complement(rows, metric, active);
    let lambda = schur?.solve(&rhs);
    let mut du = JointVector::zeros();
    for (r, wr) in w.iter().enumerate().take(count) {
        du -= wr * lambda[r];
    }
    // A nearly singular Schur complement (dependent or contradictory rows) solves to
    // multipliers that do not hold the rows: reject it.
    let holds = active
        .iter()
        .all(|&i| (rows.dir[i].dot(&du) - rows.rhs[i]).abs() <= tol);
    (holds && lambda.iter().all(|l| l.is_finite())).then_some((du, lambda))
}
