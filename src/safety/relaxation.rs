//! The relaxation ladder: solve the QP with the full margin, then relax the safety rows level
//! by level until some input in the box meets them, and last keep only the closest pair.

use crate::robot::{JointMatrix, JointVector, MAX_DOF};

use super::control_map::InputBox;
use super::qp::{LinearConstraint, QpError, QpPath, QpProblem, SafeControlQp, MAX_QP_ROWS};
use super::row_set::{RowSet, SafetyRow};
use super::settings::SafetySettings;
use super::tolerances::{ANSWER_SLACK, BEST_EFFORT_SLACK};

/// Whether `u` keeps every row (`a^T u <= b`, measured along the unit direction of `a`) and
/// the box up to [`ANSWER_SLACK`]: a QP answer is only used when it does.
pub(super) fn answer_keeps(u: &JointVector, rows: &[LinearConstraint], bounds: &InputBox) -> bool {
    answer_keeps_measured(u, rows, bounds, |r, _| r.a.norm())
}

/// [`answer_keeps`] with the norm of row `i` given by `norm(row, i)` (the same value,
/// computed once per row set by the ladder).
fn answer_keeps_measured(
    u: &JointVector,
    rows: &[LinearConstraint],
    bounds: &InputBox,
    norm: impl Fn(&LinearConstraint, usize) -> f64,
) -> bool {
    let slack = |bound: f64| ANSWER_SLACK * (1.0 + bound.abs());
    let in_box = (0..MAX_DOF).all(|j| {
        u[j] >= bounds.lo[j] - slack(bounds.lo[j]) && u[j] <= bounds.hi[j] + slack(bounds.hi[j])
    });
    in_box
        && rows.iter().enumerate().all(|(i, r)| {
            let norm = norm(r, i);
            norm == 0.0 || (r.a.dot(u) - r.b) / norm <= slack(r.b / norm)
        })
}

/// How a step's QP was solved (diagnostics).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SolveRecord {
    /// Path of the last successful solve; `None`: no QP solved, e.g. a safe stop.
    pub path: Option<QpPath>,
    /// How many solves the margin relaxation took, at most
    /// `2 (2 + ceil(log2(eta_relaxations + 1)))`: the strict level, "no worse" and a
    /// bisection between them, over all rows and then over the critical pair's.
    pub solves: u32,
    /// How many levels were found infeasible without a solve: the certificate of an earlier
    /// infeasible level still proved them so (not counted in `solves`).
    pub proven_infeasible: u32,
    /// How many of them stopped at the dual active set's step cap or at the ladder's step
    /// budget ([`LADDER_STEP_BUDGET`](super::qp::LADDER_STEP_BUDGET) unless the QP settings
    /// lower it; a level counted as not solved); a level left unsolved because the budget was spent counts
    /// here too.
    pub capped: u32,
    /// Dual active-set steps of all solves together, at most the ladder's step budget.
    pub total_steps: u32,
    /// Most dual active-set steps any of them took.
    pub most_steps: u32,
}

/// The fixed terms of one step's QP: weight, baseline control and input box.
#[derive(Clone, Copy)]
pub(super) struct QpTerms<'a> {
    /// Hessian of the cost.
    pub weight: &'a JointMatrix,
    /// Baseline control.
    pub u_ref: &'a JointVector,
    /// Input box.
    pub bounds: &'a InputBox,
}

/// A safe control found by the ladder.
#[derive(Clone, Copy, Debug)]
pub(super) struct SafeControl {
    /// The control.
    pub u: JointVector,
    /// Whether any margin was relaxed or rows dropped to find it.
    pub relaxed: bool,
}

/// A safety row's right-hand side and whether it is a relaxation.
struct RowBound {
    b: f64,
    relaxed: bool,
}

/// Solve with the full margin first (status 1), then relax it level by level (status 2):
/// reactive rows ask `phi' <= -eta / 2^L`, forward-looking rows `phi(t + h) <= rho_L phi`
/// with `rho_L = 1 - 2^-L` (a pair already inside the unsafe set must still get better),
/// and last only that no pair gets worse. Each row takes the strictest of these, from the
/// current level on, that some input in the box meets, so one pair the robot cannot help
/// does not relax the others. Where the rows still contradict each other, the critical
/// pair's rows alone (the single constraint of the paper). Joint limits are never dropped:
/// a drive cannot exceed them. `None`: brake (status 3). The two attempts of
/// [`Ladder::all_rows`] and [`Ladder::closest_pair`] in order.
#[cfg(test)]
pub(super) fn solve_relaxing(
    qp: &mut SafeControlQp,
    rows: &mut RowSet,
    settings: &SafetySettings,
    terms: QpTerms,
    record: &mut SolveRecord,
) -> Option<SafeControl> {
    let mut ladder = Ladder::new(qp, rows, settings, terms, record);
    ladder.all_rows().or_else(|| ladder.closest_pair())
}

/// One step's relaxation: the QP, its rows and what stays fixed while the levels change.
/// Dropping it lifts the QP's step limit for the solves that follow (the brakes').
pub(super) struct Ladder<'a> {
    qp: &'a mut SafeControlQp,
    rows: &'a mut RowSet,
    settings: &'a SafetySettings,
    terms: QpTerms<'a>,
    record: &'a mut SolveRecord,
    /// Per row of the current row set (its `a` stays while the levels change only `b`):
    /// the least `a^T u` over the box, and `|a|`.
    lowest: [f64; MAX_QP_ROWS],
    norm: [f64; MAX_QP_ROWS],
}

impl Drop for Ladder<'_> {
    fn drop(&mut self) {
        self.qp.set_step_limit(None);
    }
}

impl<'a> Ladder<'a> {
    /// A ladder over `rows` with the fixed `terms`; `record` starts anew.
    pub fn new(
        qp: &'a mut SafeControlQp,
        rows: &'a mut RowSet,
        settings: &'a SafetySettings,
        terms: QpTerms<'a>,
        record: &'a mut SolveRecord,
    ) -> Self {
        *record = SolveRecord::default();
        Self {
            qp,
            rows,
            settings,
            terms,
            record,
            lowest: [0.0; MAX_QP_ROWS],
            norm: [0.0; MAX_QP_ROWS],
        }
    }

    /// The levels over every row (status 1, or 2 where relaxed).
    pub fn all_rows(&mut self) -> Option<SafeControl> {
        self.climb()
    }

    /// The levels over the closest pair's safety rows and the hard rows (status 2).
    pub fn closest_pair(&mut self) -> Option<SafeControl> {
        self.rows.keep_closest_pair_rows();
        self.climb().map(|found| SafeControl {
            relaxed: true,
            ..found
        })
    }
}

impl Ladder<'_> {
    /// The levels of the ladder over the current safety rows.
    fn climb(&mut self) -> Option<SafeControl> {
        // The controller sizes its row set to the QP's capacity, at most MAX_QP_ROWS.
        debug_assert!(self.rows.rows().len() <= MAX_QP_ROWS);
        for (i, row) in self.rows.rows().iter().enumerate() {
            self.lowest[i] = self.terms.bounds.lowest(&row.a);
            self.norm[i] = row.a.norm();
        }
        // Joint-limit rows (after the safety rows) are fixed: if no input in the box meets
        // one, no level helps.
        let bounds = self.terms.bounds;
        if self
            .rows
            .hard_rows()
            .iter()
            .any(|r| bounds.lowest(&r.a) > r.b)
        {
            return None;
        }
        let closest = self.rows.closest_closeness();
        // The closest pair beyond help is held to the least growth the box allows, a corner of
        // the box that leaves no room for other rows: go straight to that pair alone.
        let mut closest_hopeless = false;
        let mut others = false;
        for r in 0..self.rows.safety_count() {
            let is_closest = self.rows.request(r).closeness <= closest;
            closest_hopeless |= is_closest && self.beyond_help(r);
            others |= !is_closest;
        }
        if closest_hopeless && others {
            return None;
        }
        // Feasibility only grows with the level: strict first, then "no worse", then bisect
        // for the strictest level in between, so contradictory rows cost two solves, not six.
        if let Some(found) = self.solve_level(0, closest) {
            return Some(found);
        }
        let mut best = self.solve_level(self.no_worse_level(), closest)?;
        let (mut infeasible, mut feasible) = (0, self.no_worse_level());
        while feasible - infeasible > 1 {
            let mid = (infeasible + feasible) / 2;
            match self.solve_level(mid, closest) {
                Some(found) => (best, feasible) = (found, mid),
                None => infeasible = mid,
            }
        }
        Some(best)
    }

    /// One solve with every safety row at its strictest reachable level from `level` on.
    fn solve_level(&mut self, level: i32, closest: f64) -> Option<SafeControl> {
        let mut relaxed = level > 0;
        for r in 0..self.rows.safety_count() {
            let bound = self.row_bound(r, level, closest);
            self.rows.set_safety_bound(r, bound.b);
            relaxed |= bound.relaxed;
        }
        self.solve_rows(relaxed)
    }

    /// Whether no input in the box keeps the pair of safety row `r` from getting worse.
    fn beyond_help(&self, r: usize) -> bool {
        self.lowest[r] > self.level_bound(r, self.no_worse_level())
    }

    /// The last relaxation level: no pair gets worse.
    fn no_worse_level(&self) -> i32 {
        self.settings.eta_relaxations as i32 + 1
    }

    /// Right-hand side of safety row `r` at relaxation `level`.
    fn level_bound(&self, r: usize, level: i32) -> f64 {
        let (eta, horizon) = (self.settings.eta, self.settings.look_ahead());
        let no_worse = level >= self.no_worse_level();
        let margin = if no_worse {
            0.0
        } else {
            eta * 0.5f64.powi(level)
        };
        let rho = if no_worse {
            1.0
        } else {
            1.0 - 0.5f64.powi(level)
        };
        match self.rows.request(r).row {
            // Beyond the paper's `phi' <= -eta`: phi also returns to zero within the horizon
            // (relaxed with the levels like the forward row's target), since `eta` alone lets
            // an unsafe pair stay unsafe for as long as `phi / eta`.
            SafetyRow::Reactive { rate_offset, phi } => {
                -rate_offset - margin - (1.0 - rho) * phi.max(0.0) / horizon
            }
            SafetyRow::Forward { phi, rate_offset } => {
                let target = if level == 0 { 0.0 } else { rho * phi.max(0.0) };
                (target - phi) / horizon - rate_offset - margin
            }
        }
    }

    /// Right-hand side of safety row `r`: the strictest level from `level` on that some input
    /// in the box meets, and whether that is a relaxation. Where even "no worse" is out of
    /// reach, the pair closest to the human (`closeness <= closest`) asks the least growth of
    /// phi the box allows; any other pair only that the modification not make it worse than
    /// `u_ref` would.
    fn row_bound(&self, r: usize, level: i32, closest: f64) -> RowBound {
        let row = self.rows.safety_row(r);
        let lowest = self.lowest[r];
        for l in level..=self.no_worse_level() {
            let b = self.level_bound(r, l);
            if lowest <= b {
                return RowBound { b, relaxed: l > 0 };
            }
        }
        let least = if self.rows.request(r).closeness <= closest {
            lowest
        } else {
            row.a.dot(self.terms.u_ref).max(lowest)
        };
        RowBound {
            b: least + BEST_EFFORT_SLACK,
            relaxed: true,
        }
    }

    /// One QP solve of the current rows; counts the solve. A solve that reaches the step cap
    /// (or whose working set rounding broke) counts as not solved, like an infeasible one: the
    /// ladder goes on to a weaker level, and in the end to the safe stop.
    fn solve_rows(&mut self, relaxed: bool) -> Option<SafeControl> {
        let terms = self.terms;
        // A stricter level's contradiction that persists at this level's bounds: the solve
        // could only fail or answer a control that `answer_keeps` rejects.
        let (u_ref, lo, hi) = (terms.u_ref, &terms.bounds.lo, &terms.bounds.hi);
        if self
            .qp
            .proves_infeasible(u_ref, self.rows.rows(), lo, hi, ANSWER_SLACK)
        {
            self.record.proven_infeasible += 1;
            return None;
        }
        let budget = self.qp.ladder_step_budget() - self.record.total_steps;
        if budget == 0 {
            self.record.capped += 1;
            return None;
        }
        self.record.solves += 1;
        self.qp.set_step_limit(Some(budget));
        let solved = self.qp.solve_control(&QpProblem {
            weight: terms.weight,
            u_ref: terms.u_ref,
            rows: self.rows.rows(),
            lo: &terms.bounds.lo,
            hi: &terms.bounds.hi,
        });
        self.record.total_steps += self.qp.last_active_set_steps().min(budget);
        let solution = match solved {
            Ok(solution) => solution,
            Err(QpError::StepCapReached(cap)) => {
                self.record.capped += 1;
                self.record.most_steps = self.record.most_steps.max(cap);
                return None;
            }
            Err(_) => return None,
        };
        if solution.path == QpPath::ActiveSet {
            self.record.most_steps = self.record.most_steps.max(solution.iterations);
        }
        // The dual active set can answer outside the box it was given (seen at short
        // samples, a joint then passes its speed limit): such an answer is not a solution.
        let norm = |_: &LinearConstraint, i: usize| self.norm[i];
        if !answer_keeps_measured(&solution.u, self.rows.rows(), terms.bounds, norm) {
            return None;
        }
        self.record.path = Some(solution.path);
        Some(SafeControl {
            u: solution.u,
            relaxed,
        })
    }
}
