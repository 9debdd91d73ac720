//! A torque robot's joint limits over a long sample. The joint-limit rows hold the
//! acceleration of the sample's start, but under a held torque it drifts. The characterised
//! bound on that drift holds for every state and input, and at long samples it takes up to
//! half of a speed limit; so a step first measures the drift of its own answer on the robot's
//! dynamics, and keeps the answer when the end of the sample is viable.

use crate::robot::{InputKind, JointVector};

use super::assemble::{Assembly, Problem};
use super::decide::Decision;
use super::qp::SafeControlQp;
use super::relaxation::SolveRecord;
use super::tolerances::{HELD_TORQUE_MARGIN, HELD_TORQUE_SLACK};

/// Decisions with a measured drift before the characterised bound is used.
const MEASURED_PASSES: usize = 3;
/// Factor on a measured drift for the next pass: the next answer drifts a little differently.
const DRIFT_SAFETY: f64 = 1.25;
/// Longest Runge-Kutta step (s) of the held-torque prediction: a plant integrates at least
/// this finely, so the prediction and the plant agree to rounding.
const PREDICTION_STEP: f64 = 1e-3;

/// What the robot's dynamics say of an input held over the sample.
enum HeldInput {
    /// The end of the sample is viable (or the start was not, and no drift is measured).
    Viable,
    /// It is not; the drift of each joint's acceleration (rad/s^3) that the rows missed.
    Drifts(JointVector),
}

impl Assembly<'_> {
    /// Assemble and decide. A torque robot whose drift bound matters at this sample decides
    /// first with the drift it measures on its own answers (none at first), then with the
    /// characterised bound should that not give a viable end of the sample.
    pub fn assemble_and_decide(
        &mut self,
        problem: &mut Problem,
        qp: &mut SafeControlQp,
        record: &mut SolveRecord,
    ) -> Decision {
        let dt = self.sources.settings.dt;
        let measured =
            self.robot.input_kind() == InputKind::Torque && self.limits.drift_matters(dt);
        if measured {
            let bound = self.jerk;
            self.jerk = JointVector::zeros();
            for _ in 0..MEASURED_PASSES {
                self.assemble(problem, qp);
                let decision = self.decide(problem, qp, record);
                match self.held_input(&decision.u) {
                    HeldInput::Viable => return decision,
                    HeldInput::Drifts(jerk) => {
                        self.jerk = self.jerk.zip_map(&jerk, |a, b| a.max(DRIFT_SAFETY * b));
                    }
                }
            }
            self.jerk = bound;
        }
        self.assemble(problem, qp);
        self.decide(problem, qp, record)
    }

    /// Hold `u` over the sample on the robot's dynamics: whether the end state is viable, else
    /// how fast each joint's acceleration drifted from the one the rows predicted, `2 |a_mean
    /// - a_start| / dt` (a linear drift `J t` moves the mean acceleration by `J dt / 2`).
    fn held_input(&self, u: &JointVector) -> HeldInput {
        let (q, dq, dt) = (&self.inputs.q, &self.inputs.dq, self.sources.settings.dt);
        let steps = (dt / PREDICTION_STEP).ceil().clamp(1.0, 1e4) as u32;
        let Ok((q_end, dq_end)) = self.robot.held_input_motion((q, dq), u, dt, steps) else {
            return HeldInput::Viable;
        };
        let map = &self.dynamics.map;
        let start = map.a * u + map.b;
        let mut jerk = JointVector::zeros();
        let mut viable = true;
        for j in 0..self.robot.dof() {
            let range = self.limits.range(j);
            let was = range.is_viable(q[j], dq[j], dt, HELD_TORQUE_SLACK);
            let is = range.is_viable(q_end[j], dq_end[j], dt, -HELD_TORQUE_MARGIN);
            viable &= is || !was;
            jerk[j] = 2.0 * ((dq_end[j] - dq[j]) / dt - start[j]).abs() / dt;
        }
        if viable {
            HeldInput::Viable
        } else {
            HeldInput::Drifts(jerk)
        }
    }
}
