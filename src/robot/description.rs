//! The serde robot description: what a user writes to package a robot of their own.
//!
//! Unknown JSON fields are rejected: a misspelt optional field (say `bse` for `base`) would
//! otherwise silently fall back to its default.

use serde::{Deserialize, Serialize};

use super::{RobotError, MAX_DOF};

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

/// A capsule fixed in a link frame.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkCapsule {
    /// Frame the endpoints are given in: 1..=dof (frame i is after joint i); 0 is the base.
    pub link: usize,
    /// First axis endpoint in the link frame (m).
    pub p1: [f64; 3],
    /// Second axis endpoint in the link frame (m); equal to `p1` for a sphere.
    pub p2: [f64; 3],
    /// Radius (m).
    pub radius: f64,
}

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

/// `Err(Invalid)` naming `field` unless `value` is finite.
fn finite(field: &str, value: f64) -> Result<(), RobotError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(invalid(format!("{field} = {value} is not a finite number")))
    }
}

/// `Err(Invalid)` naming `field` unless every entry is finite.
fn all_finite(field: &str, values: &[f64]) -> Result<(), RobotError> {
    values
        .iter()
        .enumerate()
        .try_for_each(|(k, v)| finite(&format!("{field}[{k}]"), *v))
}

/// Shorthand for an `Invalid` error.
fn invalid(text: String) -> RobotError {
    RobotError::Invalid(text)
}

impl RobotDescription {
    /// Check every rule a usable robot must satisfy; the error text names the offending field.
    pub fn validate(&self) -> Result<(), RobotError> {
        self.validate_name()?;
        self.validate_joints()?;
        self.validate_capsules()?;
        self.validate_home()?;
        all_finite("base", &self.base)?;
        all_finite("tool", &self.tool)?;
        finite("sample_time", self.sample_time)?;
        if self.sample_time <= 0.0 {
            return Err(invalid(format!(
                "sample_time = {} s must be > 0",
                self.sample_time
            )));
        }
        self.validate_dynamics()
    }

    /// The name becomes part of FMI model identifiers, which must be C identifiers.
    fn validate_name(&self) -> Result<(), RobotError> {
        let valid_chars = self
            .name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_');
        if self.name.is_empty() || !valid_chars {
            return Err(invalid(format!(
                "name '{}' must be non-empty and use only ASCII letters, digits and '_' \
                 (it becomes part of the FMU model identifier)",
                self.name
            )));
        }
        Ok(())
    }

    /// Joint count, finiteness and limits of every joint.
    fn validate_joints(&self) -> Result<(), RobotError> {
        let dof = self.joints.len();
        if dof == 0 || dof > MAX_DOF {
            return Err(invalid(format!(
                "joints: {dof} joints given, 1..={MAX_DOF} supported"
            )));
        }
        for (k, joint) in self.joints.iter().enumerate() {
            let field = |name: &str| format!("joints[{k}].{name}");
            validate_geometry(&joint.geometry, &field)?;
            finite(&field("q_min"), joint.q_min)?;
            finite(&field("q_max"), joint.q_max)?;
            finite(&field("dq_max"), joint.dq_max)?;
            finite(&field("u_max"), joint.u_max)?;
            if joint.q_min >= joint.q_max {
                return Err(invalid(format!(
                    "joints[{k}]: q_min = {} rad must be < q_max = {} rad",
                    joint.q_min, joint.q_max
                )));
            }
            if joint.dq_max <= 0.0 {
                return Err(invalid(format!(
                    "joints[{k}].dq_max = {} rad/s must be > 0",
                    joint.dq_max
                )));
            }
            if joint.u_max <= 0.0 {
                return Err(invalid(format!(
                    "joints[{k}].u_max = {} must be > 0",
                    joint.u_max
                )));
            }
        }
        Ok(())
    }

    /// At least one capsule; frames that exist; finite endpoints; non-negative radii.
    fn validate_capsules(&self) -> Result<(), RobotError> {
        if self.capsules.is_empty() {
            return Err(invalid(
                "capsules: at least one capsule is required (the robot would be invisible \
                 to the safety controller)"
                    .to_string(),
            ));
        }
        let dof = self.joints.len();
        for (k, capsule) in self.capsules.iter().enumerate() {
            if capsule.link > dof {
                return Err(invalid(format!(
                    "capsules[{k}].link = {} but the robot has frames 0..={dof}",
                    capsule.link
                )));
            }
            all_finite(&format!("capsules[{k}].p1"), &capsule.p1)?;
            all_finite(&format!("capsules[{k}].p2"), &capsule.p2)?;
            finite(&format!("capsules[{k}].radius"), capsule.radius)?;
            if capsule.radius < 0.0 {
                return Err(invalid(format!(
                    "capsules[{k}].radius = {} m must be >= 0",
                    capsule.radius
                )));
            }
        }
        Ok(())
    }

    /// One finite home angle per joint, inside its limits.
    fn validate_home(&self) -> Result<(), RobotError> {
        if self.home.len() != self.joints.len() {
            return Err(invalid(format!(
                "home has {} entries but the robot has {} joints",
                self.home.len(),
                self.joints.len()
            )));
        }
        all_finite("home", &self.home)?;
        for (k, (q, joint)) in self.home.iter().zip(&self.joints).enumerate() {
            if *q < joint.q_min || *q > joint.q_max {
                return Err(invalid(format!(
                    "home[{k}] = {q} rad is outside joints[{k}] limits [{}, {}]",
                    joint.q_min, joint.q_max
                )));
            }
        }
        Ok(())
    }

    /// Torque input needs consistent planar dynamics; acceleration input must not carry any.
    fn validate_dynamics(&self) -> Result<(), RobotError> {
        match (self.input, &self.dynamics) {
            (InputKind::Acceleration, None) => Ok(()),
            (InputKind::Acceleration, Some(_)) => Err(invalid(
                "dynamics: given for an acceleration-input robot, where they would be silently \
                 ignored; remove them or set input to torque"
                    .to_string(),
            )),
            (InputKind::Torque, None) => Err(invalid(
                "dynamics: required when input is torque".to_string(),
            )),
            (InputKind::Torque, Some(Dynamics::Planar2(dynamics))) => {
                self.validate_planar2(dynamics)
            }
            (InputKind::Torque, Some(Dynamics::RigidBody(dynamics))) => {
                self.validate_rigid_body(dynamics)
            }
        }
    }

    /// The planar 2-link model only describes a 2-joint chain with parallel axes.
    fn validate_planar2(&self, dynamics: &Planar2Dynamics) -> Result<(), RobotError> {
        all_finite("dynamics.link_lengths", &dynamics.link_lengths)?;
        all_finite("dynamics.link_masses", &dynamics.link_masses)?;
        all_finite("dynamics.link_inertias", &dynamics.link_inertias)?;
        all_finite("dynamics.motor_masses", &dynamics.motor_masses)?;
        if self.joints.len() != 2 {
            return Err(invalid(format!(
                "dynamics: the planar 2-link model needs exactly 2 joints, got {}",
                self.joints.len()
            )));
        }
        for (k, joint) in self.joints.iter().enumerate() {
            let JointGeometry::Dh { a, alpha, .. } = joint.geometry else {
                return Err(invalid(format!(
                    "joints[{k}]: the planar 2-link dynamics need DH joints (d, a, alpha)"
                )));
            };
            if alpha != 0.0 {
                return Err(invalid(format!(
                    "joints[{k}].alpha = {alpha} rad must be 0 for the planar 2-link dynamics"
                )));
            }
            if a != dynamics.link_lengths[k] {
                return Err(invalid(format!(
                    "joints[{k}].a = {a} m must equal dynamics.link_lengths[{k}] = {} m",
                    dynamics.link_lengths[k]
                )));
            }
        }
        let fields = [
            ("link_lengths", dynamics.link_lengths),
            ("link_masses", dynamics.link_masses),
            ("link_inertias", dynamics.link_inertias),
            ("motor_masses", dynamics.motor_masses),
        ];
        for (name, values) in fields {
            if let Some(k) = values.iter().position(|v| *v < 0.0) {
                return Err(invalid(format!(
                    "dynamics.{name}[{k}] = {} must be >= 0",
                    values[k]
                )));
            }
        }
        // det M = p1 p2 - p2^2 - p3^2 cos^2 q2 is smallest at cos^2 q2 = 1.
        let [p1, p2, p3] = dynamics.inertia_parameters();
        let min_det = p1 * p2 - p2 * p2 - p3 * p3;
        if p2 <= 0.0 || min_det <= 0.0 {
            return Err(invalid(format!(
                "dynamics: the mass matrix is singular for some posture \
                 (p2 = {p2}, min det = {min_det}); give the links mass or inertia"
            )));
        }
        Ok(())
    }

    /// One finite inertial per joint, non-negative masses, physically possible inertias.
    fn validate_rigid_body(&self, dynamics: &RigidBodyDynamics) -> Result<(), RobotError> {
        all_finite("dynamics.gravity", &dynamics.gravity)?;
        if dynamics.links.len() != self.joints.len() {
            return Err(invalid(format!(
                "dynamics.links has {} entries but the robot has {} joints",
                dynamics.links.len(),
                self.joints.len()
            )));
        }
        for (k, link) in dynamics.links.iter().enumerate() {
            let field = |name: &str| format!("dynamics.links[{k}].{name}");
            finite(&field("mass"), link.mass)?;
            all_finite(&field("com"), &link.com)?;
            all_finite(&field("inertia"), &link.inertia)?;
            if link.mass < 0.0 {
                return Err(invalid(format!(
                    "{} = {} kg must be >= 0",
                    field("mass"),
                    link.mass
                )));
            }
            let [ixx, _, _, iyy, _, izz] = link.inertia;
            // Principal moments of a real body obey the triangle inequality; the diagonal
            // moments are a cheap necessary check of it.
            let slack = 1e-12 * (ixx.abs() + iyy.abs() + izz.abs());
            let possible = ixx >= 0.0
                && iyy >= 0.0
                && izz >= 0.0
                && ixx + iyy + slack >= izz
                && iyy + izz + slack >= ixx
                && izz + ixx + slack >= iyy;
            if !possible {
                return Err(invalid(format!(
                    "{} = {:?} kg m^2 is not the inertia of a real body",
                    field("inertia"),
                    link.inertia
                )));
            }
        }
        Ok(())
    }
}

/// Finite geometry, and a non-zero axis for a URDF-style joint.
fn validate_geometry(
    geometry: &JointGeometry,
    field: &dyn Fn(&str) -> String,
) -> Result<(), RobotError> {
    match geometry {
        JointGeometry::Dh { d, a, alpha } => {
            finite(&field("d"), *d)?;
            finite(&field("a"), *a)?;
            finite(&field("alpha"), *alpha)
        }
        JointGeometry::Origin { xyz, rpy, axis } => {
            all_finite(&field("xyz"), xyz)?;
            all_finite(&field("rpy"), rpy)?;
            all_finite(&field("axis"), axis)?;
            let length = axis.iter().map(|v| v * v).sum::<f64>().sqrt();
            if length < 1e-9 {
                return Err(invalid(format!(
                    "{} = {axis:?} is not a direction",
                    field("axis")
                )));
            }
            Ok(())
        }
    }
}
