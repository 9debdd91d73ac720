//! The one internal joint chain every robot description becomes, DH table or URDF alike.
//!
//! Joint i (1-based) sits at a fixed `placement` on link i-1, turns about a fixed `axis` of
//! that placement, and link i's frame is a fixed `link_offset` after the turn:
//! `F_i = F_{i-1} * placement_i * Rot(axis_i, q_i) * link_offset_i` (pinocchio's joint
//! placement, joint motion and body frame). A DH joint is `placement = I`, `axis = z`,
//! `link_offset = Tz(d) Tx(a) Rx(alpha)`; a URDF joint is `placement = origin`, `link_offset = I`.

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

use super::description::{JointGeometry, RobotDescription};
use super::kinematics::Kinematics;
use super::{JointVector, MAX_DOF};
use crate::geometry::Vec3;

/// The constant part of one revolute joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChainJoint {
    /// Joint frame (before the turn) in the previous link frame.
    pub placement: Isometry3<f64>,
    /// Unit rotation axis in the joint frame.
    pub axis: Unit<Vector3<f64>>,
    /// Link frame in the joint frame after the turn.
    pub link_offset: Isometry3<f64>,
}

impl ChainJoint {
    /// The joint of one description entry.
    pub fn new(geometry: &JointGeometry) -> Self {
        match *geometry {
            JointGeometry::Dh { d, a, alpha } => ChainJoint {
                placement: Isometry3::identity(),
                axis: Vector3::z_axis(),
                link_offset: Isometry3::from_parts(
                    Translation3::new(a, 0.0, d),
                    UnitQuaternion::from_axis_angle(&Vector3::x_axis(), alpha),
                ),
            },
            JointGeometry::Origin { xyz, rpy, axis } => ChainJoint {
                placement: Isometry3::from_parts(
                    Translation3::from(Vector3::from(xyz)),
                    UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
                ),
                axis: Unit::new_normalize(Vector3::from(axis)),
                link_offset: Isometry3::identity(),
            },
        }
    }
}

/// A serial chain of revolute joints on a fixed base.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    /// Base frame (link 0) in the world.
    base: Isometry3<f64>,
    /// Joints from base to tip.
    joints: Vec<ChainJoint>,
    /// Per joint, whether its placement and its link offset are the identity (a DH joint's
    /// placement, a URDF joint's link offset): forward kinematics skips those products,
    /// which could only change the sign of a zero.
    identity: Vec<[bool; 2]>,
}

impl Chain {
    /// The chain of a (validated) description: base translated to `base`, one joint per entry.
    pub fn new(description: &RobotDescription) -> Self {
        let joints: Vec<ChainJoint> = description
            .joints
            .iter()
            .map(|j| ChainJoint::new(&j.geometry))
            .collect();
        let one = Isometry3::identity();
        Chain {
            base: Isometry3::translation(
                description.base[0],
                description.base[1],
                description.base[2],
            ),
            identity: joints
                .iter()
                .map(|j| [j.placement == one, j.link_offset == one])
                .collect(),
            joints,
        }
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The joints, base to tip.
    pub fn joints(&self) -> &[ChainJoint] {
        &self.joints
    }

    /// World frames of every link, axes and origins of every joint, at joint angles `q` (rad).
    pub fn forward_kinematics(&self, q: &JointVector) -> Kinematics {
        let mut kin = Kinematics {
            frames: [Isometry3::identity(); MAX_DOF + 1],
            joint_axes: [Vec3::zeros(); MAX_DOF],
            joint_origins: [Vec3::zeros(); MAX_DOF],
            dof: self.joints.len(),
        };
        self.forward_kinematics_into(q, &mut kin);
        kin
    }

    /// [`Self::forward_kinematics`] written into `kin` (its entries past the joints kept): no
    /// fresh value to initialise and copy out, for the per-step path.
    pub fn forward_kinematics_into(&self, q: &JointVector, kin: &mut Kinematics) {
        kin.dof = self.joints.len();
        kin.frames[0] = self.base;
        for (i, (joint, &[fixed, offset])) in self.joints.iter().zip(&self.identity).enumerate() {
            let followed_by = |frame: Isometry3<f64>, next: &Isometry3<f64>, identity: bool| {
                if identity {
                    frame
                } else {
                    frame * next
                }
            };
            let joint_frame = followed_by(kin.frames[i], &joint.placement, fixed);
            let axis_world = joint_frame.rotation * joint.axis.into_inner();
            kin.joint_axes[i] = axis_world;
            kin.joint_origins[i] = joint_frame.translation.vector;
            let turn = UnitQuaternion::from_axis_angle(&joint.axis, q[i]);
            kin.frames[i + 1] = followed_by(joint_frame * turn, &joint.link_offset, offset);
        }
    }
}
