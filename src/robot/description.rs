//! The serde robot description: what a user writes to package a robot of their own.
//!
//! Unknown JSON fields are rejected: a misspelt optional field (say `bse` for `base`) would
//! otherwise silently fall back to its default.

use serde::{Deserialize, Serialize};

mod validation;

/// Where a revolute joint sits on the previous link and which way it turns.
#[derive(Clone, Debug, PartialEq)]
pub enum JointGeometry {
    /// Denavit-Hartenberg: the joint angle q is the DH theta (no offset), and
    /// frame i = frame i-1 * [Rz(q) Rx(alpha), (a cos q, a sin q, d)].
    Dh {
        /// Offset along the previous z axis (m).
        d: f64,
        /// Length along the new x axis (m).
        a: f64,
        /// Twist about the new x axis (rad).
        alpha: f64,
    },
    /// URDF style: frame i = frame i-1 * [R(rpy), xyz] * Rot(axis, q).
    Origin {
        /// Joint origin in the previous link frame (m).
        xyz: [f64; 3],
        /// Joint origin orientation, roll-pitch-yaw (rad): R = Rz(yaw) Ry(pitch) Rx(roll).
        rpy: [f64; 3],
        /// Rotation axis in the joint frame (any non-zero length; normalised on use).
        axis: [f64; 3],
    },
}

/// One revolute joint: its geometry and its limits.
///
/// In JSON the geometry is given inline, either as `d`, `a`, `alpha` (DH) or as `xyz`, `rpy`,
/// `axis` (URDF origin), never both.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "JointFields", into = "JointFields")]
pub struct DhJoint {
    /// Joint name (from the URDF; empty for DH tables).
    pub name: String,
    /// Placement and axis.
    pub geometry: JointGeometry,
    /// Lower joint position limit (rad).
    pub q_min: f64,
    /// Upper joint position limit (rad).
    pub q_max: f64,
    /// Joint speed limit (rad/s), symmetric.
    pub dq_max: f64,
    /// Input bound (rad/s^2 or N.m), symmetric: |u| <= u_max.
    pub u_max: f64,
}

/// Any joint: the name says that most robots are DH tables; URDF joints are the same type.
pub type JointDescription = DhJoint;

/// The JSON form of a joint: every geometry field optional, checked by `TryFrom`.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct JointFields {
    #[serde(default, skip_serializing_if = "String::is_empty")]
    name: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    d: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    a: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    alpha: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    xyz: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    rpy: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    axis: Option<[f64; 3]>,
    q_min: f64,
    q_max: f64,
    dq_max: f64,
    u_max: f64,
}

impl TryFrom<JointFields> for DhJoint {
    type Error = String;

    fn try_from(f: JointFields) -> Result<Self, String> {
        let geometry = match (f.d, f.a, f.alpha, f.xyz, f.rpy, f.axis) {
            (Some(d), Some(a), Some(alpha), None, None, None) => JointGeometry::Dh { d, a, alpha },
            (None, None, None, Some(xyz), Some(rpy), Some(axis)) => {
                JointGeometry::Origin { xyz, rpy, axis }
            }
            _ => {
                return Err(format!(
                    "joint '{}': give either d, a and alpha (DH) or xyz, rpy and axis \
                     (URDF origin), all three and not both",
                    f.name
                ))
            }
        };
        Ok(DhJoint {
            name: f.name,
            geometry,
            q_min: f.q_min,
            q_max: f.q_max,
            dq_max: f.dq_max,
            u_max: f.u_max,
        })
    }
}

impl From<DhJoint> for JointFields {
    fn from(j: DhJoint) -> Self {
        let (mut dh, mut origin) = (None, None);
        match j.geometry {
            JointGeometry::Dh { d, a, alpha } => dh = Some((d, a, alpha)),
            JointGeometry::Origin { xyz, rpy, axis } => origin = Some((xyz, rpy, axis)),
        }
        JointFields {
            name: j.name,
            d: dh.map(|g| g.0),
            a: dh.map(|g| g.1),
            alpha: dh.map(|g| g.2),
            xyz: origin.map(|g| g.0),
            rpy: origin.map(|g| g.1),
            axis: origin.map(|g| g.2),
            q_min: j.q_min,
            q_max: j.q_max,
            dq_max: j.dq_max,
            u_max: j.u_max,
        }
    }
}

impl DhJoint {
    /// A DH joint with limits `q_min`..`q_max` (rad), speed limit `dq_max` (rad/s) and input
    /// bound `u_max`.
    pub fn dh(d: f64, a: f64, alpha: f64, [q_min, q_max, dq_max, u_max]: [f64; 4]) -> Self {
        DhJoint {
            name: String::new(),
            geometry: JointGeometry::Dh { d, a, alpha },
            q_min,
            q_max,
            dq_max,
            u_max,
        }
    }
}

/// A capsule fixed in the frame of the link that `L` names: a frame number in a robot
/// description ([`LinkCapsule`]), a URDF link name in a capsule file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CapsuleOn<L> {
    /// The link the endpoints are given in.
    pub link: L,
    /// First axis endpoint in the link frame (m).
    pub p1: [f64; 3],
    /// Second axis endpoint in the link frame (m); equal to `p1` for a sphere.
    pub p2: [f64; 3],
    /// Radius (m).
    pub radius: f64,
}

/// A capsule fixed in a link frame: `link` in 1..=dof (frame i is after joint i); 0 is the base.
pub type LinkCapsule = CapsuleOn<usize>;

/// What the control input of the robot is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InputKind {
    /// u = joint acceleration (rad/s^2): a double integrator per joint.
    Acceleration,
    /// u = joint torque (N.m): M(q) q'' + N(q, q') = u.
    Torque,
}

/// Parameters of the planar two-link arm (REFERENCE.md, case A), no gravity.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Planar2Dynamics {
    /// Link lengths l1, l2 (m).
    pub link_lengths: [f64; 2],
    /// Link masses m1, m2 (kg).
    pub link_masses: [f64; 2],
    /// Link inertias I1, I2 about their centres (kg m^2).
    pub link_inertias: [f64; 2],
    /// Second motor and end-effector masses Mm1, Mm2 (kg).
    pub motor_masses: [f64; 2],
}

/// Mass properties of one link in its link frame (URDF `<inertial>`, rotated into link axes).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkInertial {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in the link frame (m).
    pub com: [f64; 3],
    /// Inertia about the centre of mass in link-frame axes (kg m^2):
    /// `[ixx, ixy, ixz, iyy, iyz, izz]`.
    pub inertia: [f64; 6],
}

/// Rigid-body parameters of a general chain: one inertial per moving link, and gravity.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RigidBodyDynamics {
    /// Gravitational acceleration in the world frame (m/s^2), e.g. `[0, 0, -9.81]`.
    pub gravity: [f64; 3],
    /// `links[k]` is the link moved by joint k+1, in frame k+1.
    pub links: Vec<LinkInertial>,
}

/// Dynamics of a torque-input robot: the closed-form planar arm or a general chain.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Dynamics {
    /// The planar 2-link arm of case A (closed form, no gravity).
    Planar2(Planar2Dynamics),
    /// Any chain: M(q) by the composite rigid-body algorithm, N(q, dq) by Newton-Euler.
    RigidBody(RigidBodyDynamics),
}

/// A serial robot: joint chain (DH or URDF origins), capsules, limits, input kind and, for torque input, dynamics.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotDescription {
    /// Short identifier, used in FMU names (`SafetyController_<name>`).
    pub name: String,
    /// Human-readable description.
    #[serde(default)]
    pub description: String,
    /// Base position in the world frame (m).
    #[serde(default)]
    pub base: [f64; 3],
    /// Joints from base to tool.
    pub joints: Vec<DhJoint>,
    /// Collision capsules bounding the links.
    pub capsules: Vec<LinkCapsule>,
    /// What u is.
    pub input: InputKind,
    /// Rigid-body parameters; required when `input` is `torque`.
    #[serde(default)]
    pub dynamics: Option<Dynamics>,
    /// Home posture (rad): default initial state of the plant.
    pub home: Vec<f64>,
    /// Controller sample time (s).
    pub sample_time: f64,
    /// Tool point in the last link frame (m); the origin of that frame when absent.
    #[serde(default, skip_serializing_if = "is_origin")]
    pub tool: [f64; 3],
}

/// Whether a point is the origin (the default tool point, left out of the JSON).
fn is_origin(p: &[f64; 3]) -> bool {
    *p == [0.0; 3]
}

impl Planar2Dynamics {
    /// The inertia parameters (p1, p2, p3) of REFERENCE.md case A (kg m^2).
    pub fn inertia_parameters(&self) -> [f64; 3] {
        let [l1, l2] = self.link_lengths;
        let [m1, m2] = self.link_masses;
        let [i1, i2] = self.link_inertias;
        let [mm1, mm2] = self.motor_masses;
        let p1 = i1
            + i2
            + (m1 / 4.0 + m2) * l1 * l1
            + m2 * l2 * l2 / 4.0
            + mm1 * l1 * l1
            + mm2 * (l1 * l1 + l2 * l2);
        let p2 = i2 + m2 * l2 * l2 / 4.0 + mm2 * l2 * l2;
        let p3 = m2 * l1 * l2 / 2.0 + mm2 * l1 * l2;
        [p1, p2, p3]
    }
}
