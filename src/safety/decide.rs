//! Stage 4 of a step: the control. One ordered list of attempts, [`ATTEMPTS`]; the first that
//! answers decides `u`, and the status follows from which one it was.

use crate::robot::{InputKind, JointVector};

use super::assemble::{Assembly, BrakingReference, Problem, ReferenceInputs};
use super::braking::{brake, Brake, HardRows};
use super::io::Status;
use super::qp::{unconstrained_answer, QpPath, SafeControlQp};
use super::relaxation::{Ladder, QpTerms, SolveRecord};
use super::row_set::RowKind;

/// One way a step can find its control, as [`ATTEMPTS`] orders them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Attempt {
    /// No row at all and `u_ref` inside the box of an acceleration robot: `u_ref` itself, the
    /// QP's unconstrained answer without a solve.
    PassThrough,
    /// The relaxation ladder over every row: the strict level, "no worse", then bisection
    /// between them, each row at its strictest reachable level (status 1, or 2 if relaxed).
    AllRows,
    /// The ladder again over the closest pair's safety rows and the hard rows (status 2).
    ClosestPair,
    /// No safe control: the first brake of
    /// [`SAFE_STOP_BRAKES`](super::braking::SAFE_STOP_BRAKES) that answers (status 3).
    SafeStop,
}

/// The attempts of a step, in the order they are tried.
pub const ATTEMPTS: [Attempt; 4] = [
    Attempt::PassThrough,
    Attempt::AllRows,
    Attempt::ClosestPair,
    Attempt::SafeStop,
];

/// The control of a step and how it was found.
#[derive(Clone, Copy, Debug)]
pub(super) struct Decision {
    /// The control to apply.
    pub u: JointVector,
    /// The attempt that answered.
    pub attempt: Attempt,
    /// Whether a margin was relaxed or rows were dropped to find it.
    pub relaxed: bool,
    /// The brake of a safe stop.
    pub brake: Option<Brake>,
}

impl Decision {
    /// The status of this decision, `u` differing from `u_ref` where `active`.
    pub fn status(&self, active: bool) -> Status {
        match (self.attempt, active, self.relaxed) {
            (Attempt::SafeStop, _, _) => Status::NoFeasible,
            (_, false, _) => Status::PassThrough,
            (_, true, false) => Status::Modified,
            (_, true, true) => Status::Relaxed,
        }
    }
}

impl Assembly<'_> {
    /// The first attempt of [`ATTEMPTS`] that answers `problem`; `record` says how its QP was
    /// solved.
    pub(super) fn decide(
        &self,
        problem: &mut Problem,
        qp: &mut SafeControlQp,
        record: &mut SolveRecord,
    ) -> Decision {
        let found = |u, attempt, relaxed| Decision {
            u,
            attempt,
            relaxed,
            brake: None,
        };
        if let Some(u) = self.pass_through(problem) {
            *record = SolveRecord {
                path: Some(QpPath::Unconstrained),
                solves: 1,
                ..SolveRecord::default()
            };
            return found(u, Attempt::PassThrough, false);
        }
        let terms = QpTerms {
            weight: self.dynamics.qp_weight(),
            u_ref: &self.inputs.u_ref,
            bounds: &problem.bounds,
        };
        let settings = self.sources.settings;
        let mut ladder = Ladder::new(qp, &mut problem.rows, settings, terms, record);
        if let Some(control) = ladder.all_rows() {
            return found(control.u, Attempt::AllRows, control.relaxed);
        }
        if let Some(control) = ladder.closest_pair() {
            return found(control.u, Attempt::ClosestPair, control.relaxed);
        }
        drop(ladder);
        self.safe_stop(problem, qp)
    }

    /// [`Attempt::PassThrough`]: the QP's answer when it has nothing to do, no row at all and
    /// `u_ref` inside the box of an acceleration robot (weight `I`).
    #[inline]
    fn pass_through(&self, problem: &Problem) -> Option<JointVector> {
        let trivial =
            problem.rows.rows().is_empty() && self.robot.input_kind() == InputKind::Acceleration;
        let (u_ref, bounds) = (&self.inputs.u_ref, &problem.bounds);
        let n = self.robot.dof();
        trivial
            .then(|| unconstrained_answer(u_ref, &bounds.lo, &bounds.hi, n))
            .flatten()
    }

    /// [`Attempt::SafeStop`]: brake within every hard row, the no-approach rows' braking
    /// reference first (computed now where it was deferred).
    fn safe_stop(&self, problem: &Problem, qp: &mut SafeControlQp) -> Decision {
        // A stop brakes: a reference the rows were loosened for that drives a joint gives way
        // to the braking one.
        let reference = match problem.reference {
            BrakingReference::NotNeeded => None,
            BrakingReference::Known(u) if !self.speeds_a_joint_up(&u) => Some(u),
            BrakingReference::Known(_) | BrakingReference::Deferred => {
                let proportional = self.proportional_brake(problem);
                let stop = ReferenceInputs::ForStop;
                Some(self.braking_reference(problem, proportional, qp, stop))
            }
        };
        let hard = HardRows {
            rows: problem.rows.hard_rows(),
            joint_limits: problem.rows.rows_of(RowKind::JointLimit),
            bounds: &problem.bounds,
            reference,
        };
        self.stop_keeping(hard, qp)
    }

    /// A safe stop: the first brake of the list that keeps `hard`.
    pub(super) fn stop_keeping(&self, hard: HardRows, qp: &mut SafeControlQp) -> Decision {
        let (dq, dt) = (&self.inputs.dq, self.sources.settings.dt);
        let (u, by) = brake(self.dynamics, dq, dt, qp, Some(hard), self.robot);
        Decision {
            u,
            attempt: Attempt::SafeStop,
            relaxed: false,
            brake: Some(by),
        }
    }
}
