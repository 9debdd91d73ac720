//! Settings of the modification QP: which methods may solve, the tolerance, and the caps on
//! the dual active set's steps per solve and per controller step.

use crate::builder::settings_with_setters;

use super::QpError;

/// Which methods may solve a problem whose `u_ref` is infeasible.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum QpMethod {
    /// Closed form for one active row, else the dual active set within its step cap (bounded
    /// work, no allocation); never the interior-point solver.
    Auto,
    /// The interior-point solver for every infeasible `u_ref` (a feasible one is still
    /// returned unchanged); a reference for the exact methods.
    InteriorPointOnly,
}

settings_with_setters! {
    /// Settings of the modification QP; build with `QpSettings::default().tolerance(1e-10)...`.
    #[derive(Clone, Debug, PartialEq)]
    pub struct QpSettings {
        /// Feasibility and KKT tolerance, a distance in units of `u` (default 1e-9); the
        /// interior-point solver is asked for a tenth of it.
        pub(super) tolerance: f64,
        /// Which methods may solve (default [`QpMethod::Auto`]).
        pub(super) method: QpMethod,
        /// Whether the interior-point answer is polished on its active set (default true).
        pub(super) polish: bool,
        /// Most dual active-set steps of one solve (`Some(k)`, k >= 1); `None` (default):
        /// [`default_step_cap`] of the problem's rows.
        pub(super) max_active_set_steps: Option<u32>,
        /// Most dual active-set steps that all solves of one controller step take together
        /// (default [`LADDER_STEP_BUDGET`], at least 1): read by the controller's relaxation
        /// ladder, not by a single solve. Lower it only to test what a spent budget does.
        pub(super) ladder_step_budget: u32,
    }
}

/// The default of [`QpSettings`]' `ladder_step_budget`: most dual active-set steps that all
/// solves of one step's relaxation ladder take together. With the per-solve cap
/// ([`default_step_cap`]) alone, ten solves of 128 rows could take thousands of steps; this
/// bounds the ladder's work per step at about 64 steps of at most 140 rows each plus ten row
/// loads. The closed loops of the benchmark take at most 37 (the arm's through-the-human
/// sequence, before any level is proven infeasible without a solve 48); ten humans standing
/// around the arm (`tests/step_caps.rs`, more pairs than the QP's rows) spend it at 37 of 300
/// steps. A solve that the budget stops counts as capped (not solved), like one that reaches
/// its own cap: the ladder goes on to weaker levels and in the end brakes (status 3).
pub const LADDER_STEP_BUDGET: u32 = 64;

/// The default cap on the dual active-set steps of one solve with `rows` general rows and `n`
/// variables: `4 (rows + 2 n) + 10`.
///
/// Every step adds the most violated row to the working set or drops one from it, so an
/// exact solve takes about as many steps as rows end up active, plus the drops. The most
/// steps observed on generated problems (`tests/qp.rs`: up to 128 clustered rows and 6
/// variables) and in the controller's closed loops (`tests/step_caps.rs`) stay below 20% of
/// this cap; it only has to stop a solve that rounding sends cycling.
pub fn default_step_cap(rows: usize, n: usize) -> u32 {
    4 * (rows + 2 * n) as u32 + 10
}

impl Default for QpSettings {
    fn default() -> Self {
        Self {
            tolerance: 1e-9,
            method: QpMethod::Auto,
            polish: true,
            max_active_set_steps: None,
            ladder_step_budget: LADDER_STEP_BUDGET,
        }
    }
}

impl QpSettings {
    /// Whether these settings solve with the interior-point solver
    /// ([`QpMethod::InteriorPointOnly`]): unbounded work that may allocate.
    pub fn uses_interior_point(&self) -> bool {
        self.method == QpMethod::InteriorPointOnly
    }

    /// Check the tolerance and the caps.
    pub(super) fn validate(&self) -> Result<(), QpError> {
        if !(self.tolerance.is_finite() && self.tolerance > 0.0) {
            return Err(QpError::InvalidProblem(format!(
                "tolerance must be positive and finite, got {}",
                self.tolerance
            )));
        }
        if self.max_active_set_steps == Some(0) {
            return Err(QpError::InvalidProblem(
                "max_active_set_steps must be at least 1".into(),
            ));
        }
        if self.ladder_step_budget == 0 {
            return Err(QpError::InvalidProblem(
                "ladder_step_budget must be at least 1".into(),
            ));
        }
        Ok(())
    }
}
