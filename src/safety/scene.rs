//! The moving capsules of one step: robot capsules with their Jacobians, human capsules with
//! the velocities the controller uses, and bounds on how fast each moves.

use crate::geometry::{Capsule, CapsuleMotion, Vec3};
use crate::predict::HumanPredictor;
use crate::robot::{JointVector, Kinematics, PointJacobian, Robot};

use super::io::ControllerInputs;
use super::settings::{SafetySettings, VelocitySource};

/// Robot capsule `i` at the current state: world capsule, endpoint Jacobians and the
/// endpoint accelerations at zero joint acceleration (`J' dq`).
#[derive(Clone, Copy, Debug)]
pub(super) struct RobotCapsuleState {
    /// World capsule.
    pub capsule: Capsule,
    /// Its endpoints and their velocities.
    pub motion: CapsuleMotion,
    /// Jacobian of endpoint `a`.
    pub jac_a: PointJacobian,
    /// Jacobian of endpoint `b`.
    pub jac_b: PointJacobian,
    /// Acceleration of `a` at zero joint acceleration (m/s^2).
    pub bias_a: Vec3,
    /// Acceleration of `b` at zero joint acceleration (m/s^2).
    pub bias_b: Vec3,
}

impl RobotCapsuleState {
    /// A zero-size capsule at the origin, at rest (before the first step).
    fn at_rest() -> Self {
        Self {
            capsule: Capsule::sphere(Vec3::zeros(), 0.0),
            motion: CapsuleMotion::default(),
            jac_a: PointJacobian::zeros(),
            jac_b: PointJacobian::zeros(),
            bias_a: Vec3::zeros(),
            bias_b: Vec3::zeros(),
        }
    }
}

/// Robot and human capsules of one step and bounds on their endpoint motion.
pub(super) struct Scene {
    /// Per robot capsule.
    pub robot: Vec<RobotCapsuleState>,
    /// Per human capsule, with measured or estimated velocities.
    pub human: Vec<CapsuleMotion>,
    /// Bound on the endpoint accelerations of each robot capsule under `u_ref` (m/s^2).
    pub robot_accel: Vec<f64>,
    /// Fastest endpoint of each robot capsule (m/s).
    pub robot_speed: Vec<f64>,
    /// Fastest endpoint of each human capsule, including the velocity uncertainty (m/s).
    pub human_speed: Vec<f64>,
}

impl Scene {
    /// `n_robot` robot and `n_human` human capsules, all at rest at the origin.
    pub fn new(n_robot: usize, n_human: usize) -> Self {
        Self {
            robot: vec![RobotCapsuleState::at_rest(); n_robot],
            human: vec![CapsuleMotion::default(); n_human],
            robot_accel: vec![0.0; n_robot],
            robot_speed: vec![0.0; n_robot],
            human_speed: vec![0.0; n_human],
        }
    }

    /// World capsules of the robot, their endpoint velocities, Jacobians and bias accelerations
    /// (`J' dq`), and a bound on their endpoint accelerations under the baseline control.
    pub fn update_robot(
        &mut self,
        robot: &Robot,
        kin: &Kinematics,
        dq: &JointVector,
        ddq_ref: &JointVector,
    ) {
        for i in 0..self.robot.len() {
            let capsule = robot.capsule_world(kin, i);
            let link = robot.capsule(i).link;
            let state = &mut self.robot[i];
            let (a, b) = (capsule.segment.a, capsule.segment.b);
            state.capsule = capsule;
            state.jac_a = robot.point_jacobian(kin, link, &a);
            state.jac_b = robot.point_jacobian(kin, link, &b);
            state.bias_a = robot.point_jacobian_dot(kin, dq, link, &a) * dq;
            state.bias_b = robot.point_jacobian_dot(kin, dq, link, &b) * dq;
            state.motion = CapsuleMotion {
                a,
                b,
                va: state.jac_a * dq,
                vb: state.jac_b * dq,
            };
            self.robot_speed[i] = state.motion.va.norm().max(state.motion.vb.norm());
            let accel_a = state.bias_a + state.jac_a * ddq_ref;
            let accel_b = state.bias_b + state.jac_b * ddq_ref;
            self.robot_accel[i] = accel_a.norm().max(accel_b.norm());
        }
    }

    /// Human capsules with the measured velocities or the predictor's estimates, and their
    /// fastest endpoints (with an estimate, plus the spread of its confidence set).
    pub fn update_human(
        &mut self,
        inputs: &ControllerInputs,
        settings: &SafetySettings,
        predictor: &HumanPredictor,
    ) {
        let estimated = settings.velocity_source == VelocitySource::Estimated;
        for (j, h) in inputs.human.iter().enumerate() {
            let (va, vb) = if estimated {
                (predictor.velocity(2 * j), predictor.velocity(2 * j + 1))
            } else {
                (h.va, h.vb)
            };
            self.human[j] = CapsuleMotion {
                a: h.a,
                b: h.b,
                va,
                vb,
            };
            let mut speed = va.norm().max(vb.norm());
            if estimated {
                // Largest deviation inside the confidence ellipsoid: scale * sqrt(largest
                // eigenvalue), bounded by the trace.
                let scale = HumanPredictor::confidence_scale(0.5 * settings.epsilon);
                let spread = |p: usize| predictor.velocity_covariance(p).trace().max(0.0).sqrt();
                speed += scale * spread(2 * j).max(spread(2 * j + 1));
            }
            self.human_speed[j] = speed;
        }
    }

    /// Human capsule `j` as a world capsule of `radius` (m).
    pub fn human_capsule(&self, j: usize, radius: f64) -> Capsule {
        self.human[j].capsule(radius)
    }
}
