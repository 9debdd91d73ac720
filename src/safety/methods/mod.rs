//! The safety methods a controller can run instead of the product's SSA, each from its
//! definition, on the same frame and pair search (every pair measured): the paper's SSA as
//! published ([`ssa_paper`]), a control barrier function ([`cbf`]), ISO/TS 15066 speed and
//! separation monitoring ([`ssm`]) and a potential field ([`pfm`]). The product's SSA is the
//! rest of this module's parent (`assemble.rs`, `decide.rs`).

mod cbf;
mod pair_motion;
pub(super) mod parameters;
mod pfm;
pub(super) mod rows;
mod solve;
mod ssa_paper;
mod ssm;

use super::assemble::{Assembly, Problem};
use super::decide::Decision;
use super::qp::SafeControlQp;
use super::relaxation::SolveRecord;

pub use cbf::{barrier_row, first_order_barrier};
pub use pair_motion::PairMotion;
pub use parameters::{CbfGains, Method, MethodSettings, PotentialField, SsmParameters};
pub use pfm::{repulsion, repulsive_acceleration, FIELD_FLOOR};
pub use ssa_paper::{paper_rows, project_then_clip};
pub use ssm::{allowed_approach_speed, protective_separation};

/// The control of a method other than [`Method::Ssa`] and its margin, which the controller
/// reports as `phi` (each method's margin is on its FMU page).
pub(super) struct MethodDecision {
    /// The control and how it was found.
    pub decision: Decision,
    /// The method's margin at the critical pair (>= 0: the method acts); `None`: the safety
    /// index of the critical pair, as for `ssa`.
    pub margin: Option<f64>,
}

impl Assembly<'_> {
    /// The control of `method` for this step: the product's SSA is [`Self::assemble_and_decide`].
    pub(super) fn decide_by(
        &mut self,
        method: &MethodSettings,
        problem: &mut Problem,
        qp: &mut SafeControlQp,
        record: &mut SolveRecord,
    ) -> MethodDecision {
        if method.method != Method::Ssa {
            *record = SolveRecord::default();
        }
        match method.method {
            Method::Ssa => MethodDecision {
                decision: self.assemble_and_decide(problem, qp, record),
                margin: None,
            },
            Method::SsaPaper => self.ssa_paper(problem),
            Method::Cbf => self.cbf(&method.cbf, problem, qp),
            Method::Ssm => self.ssm(&method.ssm, problem, qp),
            Method::Pfm => self.pfm(&method.pfm, problem),
        }
    }
}
