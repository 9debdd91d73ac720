//! Stage 1 of a step: the validated inputs' kinematics and dynamics, computed once for every
//! later stage. Invalid input or a singular mass matrix ends the step here.

use crate::robot::{JointVector, Kinematics, Robot};

use super::control_map::Dynamics;
use super::io::{ControllerInputs, InvalidInput};
use super::settings::SafetySettings;
use super::validation::validate;

/// Why a step ends in a safe stop before any pair is looked at.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum StopReason {
    /// An input is not a physical state (status 4).
    InvalidInput(InvalidInput),
    /// The mass matrix cannot be computed or inverted at `q` (status 3).
    SingularMassMatrix,
}

/// The robot's state of one sample as every later stage reads it.
pub(super) struct Frame {
    /// Frames, joint axes and origins at `q`.
    pub kin: Kinematics,
    /// Control map and inertia at (`q`, `dq`), from one evaluation of `M(q)`.
    pub dynamics: Dynamics,
    /// The joint accelerations of the baseline control, `A u_ref + b` (rad/s^2).
    pub ddq_ref: JointVector,
}

impl Frame {
    /// A frame of `robot` at its home posture, to be written by [`Frame::update`].
    pub fn new(robot: &Robot) -> Self {
        Self {
            kin: robot.forward_kinematics(&robot.home()),
            dynamics: Dynamics::identity(robot.dof()),
            ddq_ref: JointVector::zeros(),
        }
    }

    /// Validate `inputs` and write their kinematics and dynamics.
    #[inline(always)]
    pub fn update(
        &mut self,
        robot: &Robot,
        settings: &SafetySettings,
        inputs: &ControllerInputs,
    ) -> Result<(), StopReason> {
        validate(robot, settings, inputs).map_err(StopReason::InvalidInput)?;
        robot.forward_kinematics_into(&inputs.q, &mut self.kin);
        if !self.dynamics.update(robot, &inputs.q, &inputs.dq) {
            return Err(StopReason::SingularMassMatrix);
        }
        let map = &self.dynamics.map;
        self.ddq_ref = map.input_acceleration(&inputs.u_ref) + map.b;
        Ok(())
    }
}
