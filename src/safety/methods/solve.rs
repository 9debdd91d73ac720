//! What the methods share: their own rows beside the viability rows, the closest input to a
//! target that keeps them, and the safe stop of `ssa`'s brakes.

use crate::robot::{InputKind, JointVector};

use super::super::assemble::{Assembly, Problem};
use super::super::braking::{kept_answer, HardRows};
use super::super::control_map::InputBox;
use super::super::decide::{Attempt, Decision};
use super::super::qp::SafeControlQp;
use super::super::row_set::RowKind;

impl Assembly<'_> {
    /// The box and viability rows of `ssa` (the box tightened by the joint limits for
    /// acceleration input, joint-limit rows for torque input), written into `problem`, and
    /// the method rows started with them; returns the number of viability rows.
    pub(super) fn viability(&self, problem: &mut Problem) -> usize {
        self.input_box(problem, true);
        if self.robot.input_kind() == InputKind::Torque {
            let (q, dq, dt) = (&self.inputs.q, &self.inputs.dq, self.sources.settings.dt);
            let map = &self.dynamics.map;
            self.limits
                .push_rows((q, dq), dt, &self.jerk, map, &mut problem.rows);
        }
        let viability = problem.rows.rows_of(RowKind::JointLimit);
        problem.method_rows.start(viability);
        viability.len()
    }

    /// The robot's input box in `problem` (the paper's `Omega`), tightened by the joint limits
    /// for acceleration input where `viable`; no rows.
    pub(super) fn input_box(&self, problem: &mut Problem, viable: bool) {
        problem.rows.clear();
        problem.bounds = InputBox::of(self.robot);
        if viable && self.robot.input_kind() == InputKind::Acceleration {
            let (q, dq, dt) = (&self.inputs.q, &self.inputs.dq, self.sources.settings.dt);
            self.limits.tighten_box(q, dq, dt, &mut problem.bounds);
        }
        problem.method_rows.start(&[]);
    }

    /// The input closest to `target` in the QP's metric that keeps the method rows and the
    /// box; `None` when the QP finds none.
    pub(super) fn closest_keeping(
        &self,
        target: &JointVector,
        problem: &Problem,
        qp: &mut SafeControlQp,
    ) -> Option<JointVector> {
        let weight = self.dynamics.qp_weight();
        let rows = problem.method_rows.rows();
        kept_answer(qp, weight, target, rows, &problem.bounds)
    }

    /// The full brake of the state, keeping the joint-limit rows and the box.
    pub(super) fn full_brake(&self, problem: &Problem, qp: &mut SafeControlQp) -> Decision {
        let joint_limits = problem.rows.rows_of(RowKind::JointLimit);
        let hard = HardRows {
            rows: joint_limits,
            joint_limits,
            bounds: &problem.bounds,
            reference: None,
        };
        self.stop_keeping(hard, qp)
    }
}

/// A decision found by `attempt` (relaxed where a margin was given up).
pub(super) fn found(u: JointVector, attempt: Attempt, relaxed: bool) -> Decision {
    Decision {
        u,
        attempt,
        relaxed,
        brake: None,
    }
}
