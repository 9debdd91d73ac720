//! Forward kinematics and point Jacobians of a DH chain.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use super::{JointVector, PointJacobian, MAX_DOF};
use crate::geometry::Vec3;

/// World poses of the base frame (index 0) and of every link frame (1..=dof).
#[derive(Clone, Copy, Debug)]
pub struct Kinematics {
    /// `frames[i]` is frame i in the world; only `0..=dof` are meaningful.
    pub frames: [Isometry3<f64>; MAX_DOF + 1],
    /// Number of joints.
    pub dof: usize,
}

impl Kinematics {
    /// Origin of frame `index` in the world (m).
    pub fn origin(&self, index: usize) -> Vec3 {
        self.frames[index].translation.vector
    }

    /// Unit z axis of frame `index` in the world: the axis of joint `index + 1` (1-based).
    pub fn z_axis(&self, index: usize) -> Vec3 {
        self.frames[index].rotation * Vec3::z()
    }
}

/// The constant part of one DH joint, precomputed for the hot path.
#[derive(Clone, Copy, Debug)]
pub(crate) struct DhConstants {
    /// Offset d along the previous z axis (m).
    pub d: f64,
    /// Length a along the new x axis (m).
    pub a: f64,
    /// Rx(alpha) as a unit quaternion.
    pub twist: UnitQuaternion<f64>,
}

impl DhConstants {
    /// Constants of one joint with length `a` (m), offset `d` (m) and twist `alpha` (rad).
    pub fn new(d: f64, a: f64, alpha: f64) -> Self {
        Self {
            d,
            a,
            twist: UnitQuaternion::from_axis_angle(&Vector3::x_axis(), alpha),
        }
    }

    /// Transform [Rz(q) Rx(alpha), (a cos q, a sin q, d)] from frame i-1 to frame i.
    fn transform(&self, q: f64) -> Isometry3<f64> {
        let (sin_q, cos_q) = q.sin_cos();
        let spin = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), q);
        let translation = Translation3::new(self.a * cos_q, self.a * sin_q, self.d);
        Isometry3::from_parts(translation, spin * self.twist)
    }
}

/// Frames of the chain `joints` on a base translated to `base` (m), at joint angles `q` (rad).
pub(crate) fn chain_frames(base: &Vec3, joints: &[DhConstants], q: &JointVector) -> Kinematics {
    let mut frames = [Isometry3::identity(); MAX_DOF + 1];
    frames[0] = Isometry3::from_parts(Translation3::from(*base), UnitQuaternion::identity());
    for (i, joint) in joints.iter().enumerate() {
        frames[i + 1] = frames[i] * joint.transform(q[i]);
    }
    Kinematics {
        frames,
        dof: joints.len(),
    }
}

/// Translational Jacobian of the point `p` fixed in frame `link` (see [`super::Robot::point_jacobian`]).
pub(crate) fn point_jacobian(kin: &Kinematics, link: usize, p: &Vec3) -> PointJacobian {
    assert!(
        link <= kin.dof,
        "frame {link} beyond the {} joints",
        kin.dof
    );
    let mut jacobian = PointJacobian::zeros();
    for i in 0..link {
        let column = kin.z_axis(i).cross(&(p - kin.origin(i)));
        jacobian.set_column(i, &column);
    }
    jacobian
}

/// Time derivative of [`point_jacobian`] along joint velocities `dq` (rad/s), same material point.
///
/// Column i is z_i x (p - o_i); its rate is (w_i x z_i) x (p - o_i) + z_i x (p' - o_i'), with
/// w_i the angular velocity of frame i and o_i', p' the velocities of the frame origin and of
/// the point. Both follow from the recursion o_i' = o_{i-1}' + w_i x (o_i - o_{i-1}), which holds
/// because o_i - o_{i-1} = R_{i-1} Rz(q_i) (a_i, 0, d_i) turns with frame i.
pub(crate) fn point_jacobian_dot(
    kin: &Kinematics,
    dq: &JointVector,
    link: usize,
    p: &Vec3,
) -> PointJacobian {
    assert!(
        link <= kin.dof,
        "frame {link} beyond the {} joints",
        kin.dof
    );
    let mut angular = [Vec3::zeros(); MAX_DOF + 1];
    let mut origin_velocity = [Vec3::zeros(); MAX_DOF + 1];
    for i in 1..=link {
        angular[i] = angular[i - 1] + kin.z_axis(i - 1) * dq[i - 1];
        origin_velocity[i] =
            origin_velocity[i - 1] + angular[i].cross(&(kin.origin(i) - kin.origin(i - 1)));
    }
    let point_velocity = origin_velocity[link] + angular[link].cross(&(p - kin.origin(link)));
    let mut jacobian_dot = PointJacobian::zeros();
    for i in 0..link {
        let axis = kin.z_axis(i);
        let axis_rate = angular[i].cross(&axis);
        let column = axis_rate.cross(&(p - kin.origin(i)))
            + axis.cross(&(point_velocity - origin_velocity[i]));
        jacobian_dot.set_column(i, &column);
    }
    jacobian_dot
}
