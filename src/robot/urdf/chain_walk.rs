//! Walking the chain from base to tip: movable joints become chain joints, fixed joints fold
//! into the link before them, side branches hang off the chain link they start from.

use std::collections::BTreeSet;

use nalgebra::{Isometry3, Rotation3, Translation3, UnitQuaternion, Vector3};

use super::{LinkPlacement, Tree, UrdfError, UrdfOptions, CONTINUOUS_RANGE};
use crate::robot::description::{DhJoint, InputKind, JointGeometry};

pub(super) fn is_movable(joint: &urdf_rs::Joint) -> bool {
    !matches!(joint.joint_type, urdf_rs::JointType::Fixed)
}

/// Home angle: 0 when the range holds it, else the middle of the range (rad).
pub(super) fn home_angle(joint: &DhJoint) -> f64 {
    if joint.q_min <= 0.0 && 0.0 <= joint.q_max {
        0.0
    } else {
        0.5 * (joint.q_min + joint.q_max)
    }
}

/// A URDF pose as an isometry (R = Rz(yaw) Ry(pitch) Rx(roll)).
pub(crate) fn pose(p: &urdf_rs::Pose) -> Isometry3<f64> {
    let [roll, pitch, yaw] = p.rpy.0;
    Isometry3::from_parts(
        Translation3::from(Vector3::from(p.xyz.0)),
        UnitQuaternion::from_euler_angles(roll, pitch, yaw),
    )
}

/// Roll, pitch, yaw of a rotation, with pitch by atan2 so it stays accurate near +-pi/2.
fn rpy_of(rotation: &UnitQuaternion<f64>) -> [f64; 3] {
    let r: Rotation3<f64> = rotation.to_rotation_matrix();
    let m = r.matrix();
    let cos_pitch = m[(0, 0)].hypot(m[(1, 0)]);
    let pitch = (-m[(2, 0)]).atan2(cos_pitch);
    if cos_pitch > 1e-12 {
        [
            m[(2, 1)].atan2(m[(2, 2)]),
            pitch,
            m[(1, 0)].atan2(m[(0, 0)]),
        ]
    } else {
        // Gimbal lock: only roll - yaw (or roll + yaw) is defined; put it all in roll.
        [(-m[(1, 2)]).atan2(m[(1, 1)]), pitch, 0.0]
    }
}

/// The state of walking down the chain from the base.
pub(super) struct ChainWalk<'t, 'a> {
    tree: &'t Tree<'a>,
    options: &'t UrdfOptions,
    pub(super) joints: Vec<DhJoint>,
    pub(super) links: Vec<LinkPlacement>,
    pub(super) locked_joints: Vec<String>,
    /// Pose of the current link in the current chain link frame.
    offset: Isometry3<f64>,
    /// Whether `offset` is the identity as written (no fixed joint folded in yet).
    offset_is_identity: bool,
}

impl<'t, 'a> ChainWalk<'t, 'a> {
    pub(super) fn new(tree: &'t Tree<'a>, base: &str, options: &'t UrdfOptions) -> Self {
        ChainWalk {
            tree,
            options,
            joints: Vec::new(),
            links: vec![LinkPlacement {
                name: base.into(),
                body: 0,
                offset: Isometry3::identity(),
            }],
            locked_joints: Vec::new(),
            offset: Isometry3::identity(),
            offset_is_identity: true,
        }
    }

    /// Go down one joint of the chain.
    pub(super) fn step(&mut self, joint: &urdf_rs::Joint) -> Result<(), UrdfError> {
        let origin = pose(&joint.origin);
        if is_movable(joint) {
            let geometry = if self.offset_is_identity {
                // Keep the origin exactly as written.
                JointGeometry::Origin {
                    xyz: joint.origin.xyz.0,
                    rpy: joint.origin.rpy.0,
                    axis: joint.axis.xyz.0,
                }
            } else {
                let placement = self.offset * origin;
                JointGeometry::Origin {
                    xyz: placement.translation.vector.into(),
                    rpy: rpy_of(&placement.rotation),
                    axis: joint.axis.xyz.0,
                }
            };
            let (q_min, q_max, dq_max, u_max) = joint_limits(joint, self.options)?;
            self.joints.push(DhJoint {
                name: joint.name.clone(),
                geometry,
                q_min,
                q_max,
                dq_max,
                u_max,
            });
            self.offset = Isometry3::identity();
            self.offset_is_identity = true;
        } else {
            self.offset *= origin;
            self.offset_is_identity = false;
        }
        self.links.push(LinkPlacement {
            name: joint.child.link.clone(),
            body: self.joints.len(),
            offset: self.offset,
        });
        Ok(())
    }

    /// Attach every link off the chain to the chain link it hangs from.
    pub(super) fn hang_off_chain(&mut self, path: &[&urdf_rs::Joint]) {
        let on_chain: BTreeSet<&str> = path.iter().map(|j| j.name.as_str()).collect();
        let mut stack: Vec<LinkPlacement> = self.links.clone();
        while let Some(link) = stack.pop() {
            for joint in self.tree.children(&link.name) {
                if on_chain.contains(joint.name.as_str()) {
                    continue;
                }
                if is_movable(joint) {
                    self.locked_joints.push(joint.name.clone());
                }
                // A locked joint at 0 leaves its child at the joint origin.
                let placement = LinkPlacement {
                    name: joint.child.link.clone(),
                    body: link.body,
                    offset: link.offset * pose(&joint.origin),
                };
                self.links.push(placement.clone());
                stack.push(placement);
            }
        }
        self.locked_joints.sort();
    }
}

/// `(q_min, q_max, dq_max, u_max)` of a movable chain joint, or why it cannot be used.
fn joint_limits(
    joint: &urdf_rs::Joint,
    options: &UrdfOptions,
) -> Result<(f64, f64, f64, f64), UrdfError> {
    let error = |reason: String| UrdfError::Joint {
        joint: joint.name.clone(),
        reason,
    };
    let limit = &joint.limit;
    let (q_min, q_max) = match joint.joint_type {
        urdf_rs::JointType::Continuous => (-CONTINUOUS_RANGE, CONTINUOUS_RANGE),
        urdf_rs::JointType::Revolute => {
            let lower = if limit.lower.is_finite() {
                limit.lower
            } else {
                -CONTINUOUS_RANGE
            };
            let upper = if limit.upper.is_finite() {
                limit.upper
            } else {
                CONTINUOUS_RANGE
            };
            if lower >= upper {
                return Err(error(format!(
                    "<limit lower=\"{}\" upper=\"{}\"> is an empty range",
                    limit.lower, limit.upper
                )));
            }
            (lower, upper)
        }
        ref other => {
            return Err(error(format!(
                "type {other:?} on the chain is not supported (revolute, continuous, fixed are)"
            )))
        }
    };
    if !(limit.velocity.is_finite() && limit.velocity > 0.0) {
        return Err(error(format!(
            "<limit velocity=\"{}\"> must be a positive speed limit (rad/s)",
            limit.velocity
        )));
    }
    let u_max = match options.input {
        InputKind::Acceleration => options.accel_limit,
        InputKind::Torque => {
            if !(limit.effort.is_finite() && limit.effort > 0.0) {
                return Err(error(format!(
                    "<limit effort=\"{}\"> must be a positive torque bound (N.m) for torque input",
                    limit.effort
                )));
            }
            limit.effort
        }
    };
    Ok((q_min, q_max, limit.velocity, u_max))
}
