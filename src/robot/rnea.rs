//! Inverse dynamics tau = M(q) q'' + N(q, q') by recursive Newton-Euler, in world coordinates.
//!
//! Gravity enters as an upward acceleration of the base. The forward pass carries each link's
//! angular velocity and acceleration and the acceleration of each joint point (a point fixed
//! in both links a joint connects); the backward pass sums forces and their moments about the
//! joint points and projects them on the joint axes.

use super::kinematics::Kinematics;
use super::rigid_body::WorldMasses;
use super::{JointVector, MAX_DOF};
use crate::geometry::Vec3;

/// Joint torques (N.m) that give accelerations `ddq` (rad/s^2) at speeds `dq` (rad/s) under
/// `gravity` (m/s^2, world), with the link masses `masses` at the posture of `kin`.
pub(crate) fn inverse_dynamics(
    kin: &Kinematics,
    masses: &WorldMasses,
    gravity: &Vec3,
    dq: &JointVector,
    ddq: &JointVector,
) -> JointVector {
    let dof = kin.dof;
    // Index b: link b+1, moved by joint b (0-based); its reference point is joint point b.
    let mut angular = [Vec3::zeros(); MAX_DOF];
    let mut angular_acc = [Vec3::zeros(); MAX_DOF];
    let mut point_acc = [Vec3::zeros(); MAX_DOF];
    let mut com_acc = [Vec3::zeros(); MAX_DOF];
    let (mut w, mut dw, mut acc) = (Vec3::zeros(), Vec3::zeros(), -gravity);
    for b in 0..dof {
        let axis = kin.joint_axis(b);
        if b > 0 {
            // Joint points b-1 and b are both fixed in link b (the previous index's link).
            let lever = kin.joint_origin(b) - kin.joint_origin(b - 1);
            acc += dw.cross(&lever) + w.cross(&w.cross(&lever));
        }
        let w_next = w + axis * dq[b];
        dw += axis * ddq[b] + w.cross(&axis) * dq[b];
        w = w_next;
        angular[b] = w;
        angular_acc[b] = dw;
        point_acc[b] = acc;
        let r = masses.com[b] - kin.joint_origin(b);
        com_acc[b] = acc + dw.cross(&r) + w.cross(&w.cross(&r));
    }
    let mut tau = JointVector::zeros();
    let (mut force, mut moment) = (Vec3::zeros(), Vec3::zeros());
    for b in (0..dof).rev() {
        let origin = kin.joint_origin(b);
        // `moment` is still about the next joint point: move it to this one.
        if b + 1 < dof {
            moment += (kin.joint_origin(b + 1) - origin).cross(&force);
        }
        let inertial_force = com_acc[b] * masses.mass[b];
        let inertia = &masses.inertia[b];
        moment += inertia * angular_acc[b]
            + angular[b].cross(&(inertia * angular[b]))
            + (masses.com[b] - origin).cross(&inertial_force);
        force += inertial_force;
        tau[b] = kin.joint_axis(b).dot(&moment);
    }
    tau
}
