//! Stage 3 of a step: the QP problem. The input box, the safety rows of the pairs that meet
//! the criterion, the joint-limit rows and the no-approach rows, each row of its kind, and the
//! braking input the no-approach rows are loosened to keep.

use crate::robot::{InputKind, JointVector, Robot};

use super::braking::{brake, braking_corner, proportional_brake, HardRows};
use super::control_map::{Dynamics, InputBox};
use super::io::ControllerInputs;
use super::joint_limits::JointLimits;
use super::methods::rows::MethodRows;
use super::qp::SafeControlQp;
use super::row_set::{RowKind, RowSet};
use super::safety_rows::RowSources;
use super::tolerances::NO_APPROACH_SLACK;

/// The braking input that the no-approach rows keep (so that they never contradict each
/// other or the joint limits).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum BrakingReference {
    /// There is no no-approach row.
    NotNeeded,
    /// The rows were loosened for this input (a brake better than the proportional one).
    Known(JointVector),
    /// The proportional brake kept every row (they were loosened by the slack alone); the
    /// reference is computed only should a safe stop need it ([`Assembly::braking_reference`]).
    Deferred,
}

/// Which inputs a braking reference may be, for an acceleration robot (a torque robot's is
/// always within its torque box and joint-limit rows).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum ReferenceInputs {
    /// For the rows a decision keeps: also an input that drives a joint, where that closes
    /// clearly less.
    ForRows,
    /// For a safe stop: braking inputs only, no joint sped up.
    ForStop,
}

/// The problem a step hands to the decision: the box, the rows and the braking reference.
pub(super) struct Problem {
    /// Input bounds (Omega), tightened by the joint limits for an acceleration robot.
    pub bounds: InputBox,
    /// Safety, joint-limit and no-approach rows.
    pub rows: RowSet,
    /// The braking input the no-approach rows keep.
    pub reference: BrakingReference,
    /// The rows of a method other than `ssa` (its own and the viability rows).
    pub method_rows: MethodRows,
}

/// What assembling a problem reads: the constant robot and limits, this step's frame and
/// pairs (through `sources`) and its inputs.
pub(super) struct Assembly<'a> {
    /// The robot.
    pub robot: &'a Robot,
    /// Its joint limits.
    pub limits: &'a JointLimits,
    /// The step's dynamics.
    pub dynamics: &'a Dynamics,
    /// The step's pairs, settings and motion estimates.
    pub sources: RowSources<'a>,
    /// The step's inputs.
    pub inputs: &'a ControllerInputs,
    /// How fast a held torque's acceleration drifts over the sample (rad/s^3 per joint), which
    /// moves the joint-limit rows in: the characterised bound, or what this step measured.
    pub jerk: JointVector,
}

impl Assembly<'_> {
    /// Write the problem of this step into `problem` (the QP serves the braking reference).
    pub fn assemble(&self, problem: &mut Problem, qp: &mut SafeControlQp) {
        let (q, dq, dt) = (&self.inputs.q, &self.inputs.dq, self.sources.settings.dt);
        let rows = &mut problem.rows;
        rows.clear();
        problem.bounds = InputBox::of(self.robot);
        if self.robot.input_kind() == InputKind::Acceleration {
            self.limits.tighten_box(q, dq, dt, &mut problem.bounds);
        }
        if self.sources.pairs.critical().is_some() {
            self.sources.push_safety_rows(&self.inputs.u_ref, rows);
        }
        if self.robot.input_kind() == InputKind::Torque {
            let map = &self.dynamics.map;
            self.limits.push_rows((q, dq), dt, &self.jerk, map, rows);
        }
        problem.reference = BrakingReference::NotNeeded;
        if self.sources.settings.no_approach && self.sources.scene.any_refined() {
            self.sources
                .push_no_approach_rows(dt, &problem.bounds, rows);
            if !rows.rows_of(RowKind::NoApproach).is_empty() {
                problem.reference = self.loosen_no_approach_rows(problem, qp);
            }
        }
    }

    /// Loosen the no-approach rows for a braking input that keeps the joint limits: the
    /// proportional brake when it keeps them all (each row then loosened by the slack alone),
    /// else [`Self::braking_reference`].
    fn loosen_no_approach_rows(
        &self,
        problem: &mut Problem,
        qp: &mut SafeControlQp,
    ) -> BrakingReference {
        let proportional = self.proportional_brake(problem);
        let rows = &problem.rows;
        let keeping = proportional.filter(|p| rows.worst_no_approach_excess(p) <= 0.0);
        let u = keeping.unwrap_or_else(|| {
            self.braking_reference(problem, proportional, qp, ReferenceInputs::ForRows)
        });
        problem
            .rows
            .loosen_no_approach_rows_for(&u, NO_APPROACH_SLACK);
        match keeping {
            Some(_) => BrakingReference::Deferred,
            None => BrakingReference::Known(u),
        }
    }

    /// The proportional brake within the box and the joint-limit rows; `None` where none
    /// keeps them.
    pub fn proportional_brake(&self, problem: &Problem) -> Option<JointVector> {
        let (dq, dt) = (&self.inputs.dq, self.sources.settings.dt);
        let joint_limits = problem.rows.rows_of(RowKind::JointLimit);
        proportional_brake(self.dynamics, dq, dt, joint_limits, &problem.bounds)
    }

    /// The braking input that the no-approach rows are loosened to keep: of the proportional
    /// brake (every point slows along its path, `proportional`), the safe stop's brake within
    /// the joint-limit rows and, for an acceleration robot, the braking corner of the row the
    /// better of those closes most on, the one that closes least beyond the rows (at long
    /// samples the bias accelerations of a fast arm can make any one close on a pair); then
    /// the braking input that closes least on all of them at once
    /// ([`Self::least_closing_brake`]).
    pub fn braking_reference(
        &self,
        problem: &Problem,
        proportional: Option<JointVector>,
        qp: &mut SafeControlQp,
        inputs: ReferenceInputs,
    ) -> JointVector {
        let (dq, dt) = (&self.inputs.dq, self.sources.settings.dt);
        let (rows, bounds) = (&problem.rows, &problem.bounds);
        let joint_limits = rows.rows_of(RowKind::JointLimit);
        let hard = HardRows {
            rows: joint_limits,
            joint_limits,
            bounds,
            reference: None,
        };
        let (stop, _) = brake(self.dynamics, dq, dt, qp, Some(hard), self.robot);
        let excess = |u: &JointVector| rows.worst_no_approach_excess(u);
        let mut best = match proportional {
            Some(p) if excess(&p) <= excess(&stop) => p,
            _ => stop,
        };
        // An acceleration robot (its joint limits are in the box) may also take the braking
        // corner that serves the row it closes most on: what a single pair would get.
        if self.robot.input_kind() == InputKind::Acceleration {
            if let Some(worst) = rows.worst_no_approach_row(&best) {
                let corner = braking_corner(&worst.a, dq, dt, bounds);
                if excess(&corner) < excess(&best) {
                    best = corner;
                }
            }
        }
        self.least_closing_brake(problem, &best, qp, inputs)
            .unwrap_or(best)
    }
}
