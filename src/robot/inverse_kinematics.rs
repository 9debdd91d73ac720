//! Inverse kinematics of the tool point: damped least squares with joint limits and a pull
//! toward the home posture.

use nalgebra::Matrix3;

use super::{JointVector, Robot, RobotError};
use crate::geometry::Vec3;

/// Iterations allowed per IK sample.
const IK_MAX_ITERATIONS: usize = 500;
/// Damping of the least-squares IK (m).
const IK_DAMPING: f64 = 1e-4;
/// Fraction of the posture error toward home removed per IK iteration (null space).
const IK_POSTURE_GAIN: f64 = 0.5;
/// Largest Cartesian correction per IK iteration (m).
const IK_MAX_STEP: f64 = 0.05;

impl Robot {
    /// Joint angles putting the tool point at `target` (m), starting from `start`: damped
    /// least squares on the tool Jacobian, with the redundancy pulled toward the home posture;
    /// a joint that a step would push past its limit is locked for that step. The solution is
    /// a function of the target, so a closed path gives a closed joint path.
    pub fn solve_tool_point(
        &self,
        start: &JointVector,
        target: &Vec3,
    ) -> Result<JointVector, RobotError> {
        let robot = self;
        let n = robot.dof();
        let (q_min, q_max) = (robot.q_min(), robot.q_max());
        let mut q = *start;
        for _ in 0..IK_MAX_ITERATIONS {
            let step = ik_step(robot, &q, target);
            let next = q + step;
            let mut clamped = next;
            for j in 0..n {
                clamped[j] = next[j].clamp(q_min[j], q_max[j]);
            }
            let moved = (clamped - q).amax();
            q = clamped;
            if moved < 1e-13 {
                break;
            }
        }
        let residual = (target - robot.tool_point(&robot.forward_kinematics(&q))).norm();
        if residual > 1e-6 {
            return Err(RobotError::Unreachable {
                residual,
                target: [target.x, target.y, target.z],
            });
        }
        Ok(q)
    }
}

/// One IK step from `q`. A joint the step would push past a limit is moved exactly onto the
/// limit and the other joints are solved again for the remaining error.
fn ik_step(robot: &Robot, q: &JointVector, target: &Vec3) -> JointVector {
    let n = robot.dof();
    let (q_min, q_max, home) = (robot.q_min(), robot.q_max(), robot.home());
    let kin = robot.forward_kinematics(q);
    let tool = robot.tool_point(&kin);
    let mut error = target - tool;
    if error.norm() > IK_MAX_STEP {
        error *= IK_MAX_STEP / error.norm();
    }
    let full_jacobian = robot.point_jacobian(&kin, n, &tool);
    // Steps of the joints locked on a limit (NaN: the joint is free).
    let mut locked = JointVector::repeat(f64::NAN);
    let mut step = JointVector::zeros();
    for _ in 0..=n {
        let mut jac = full_jacobian;
        let mut posture = (home - q) * IK_POSTURE_GAIN;
        let mut remaining = error;
        for j in (0..n).filter(|&j| !locked[j].is_nan()) {
            remaining -= full_jacobian.column(j) * locked[j];
            jac.column_mut(j).fill(0.0);
            posture[j] = 0.0;
        }
        let gram = jac * jac.transpose() + Matrix3::identity() * (IK_DAMPING * IK_DAMPING);
        let Some(gram_inv) = gram.try_inverse() else {
            return JointVector::zeros();
        };
        let pinv = jac.transpose() * gram_inv;
        step = pinv * remaining + posture - pinv * (jac * posture);
        for j in (0..n).filter(|&j| !locked[j].is_nan()) {
            step[j] = locked[j];
        }
        let outside = (0..n)
            .filter(|&j| locked[j].is_nan())
            .find(|&j| q[j] + step[j] < q_min[j] || q[j] + step[j] > q_max[j]);
        match outside {
            Some(j) => locked[j] = (q[j] + step[j]).clamp(q_min[j], q_max[j]) - q[j],
            None => break,
        }
    }
    step
}
