//! The serde robot description: what a user writes to package a robot of their own.
//!
//! Unknown JSON fields are rejected: a misspelt optional field (say `bse` for `base`) would
//! otherwise silently fall back to its default.

use serde::{Deserialize, Serialize};

use super::{RobotError, MAX_DOF};

/// One revolute joint in DH form: the joint angle q is the DH theta (no offset).
/// Frame i = frame i-1 * [Rz(q) Rx(alpha), (a cos q, a sin q, d)].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DhJoint {
    /// Offset along the previous z axis (m).
    pub d: f64,
    /// Length along the new x axis (m).
    pub a: f64,
    /// Twist about the new x axis (rad).
    pub alpha: f64,
    /// Lower joint position limit (rad).
    pub q_min: f64,
    /// Upper joint position limit (rad).
    pub q_max: f64,
    /// Joint speed limit (rad/s), symmetric.
    pub dq_max: f64,
    /// Input bound (rad/s^2 or N.m), symmetric: |u| <= u_max.
    pub u_max: f64,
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

/// A serial robot: DH chain, capsules, limits, input kind and, for torque input, dynamics.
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
    pub dynamics: Option<Planar2Dynamics>,
    /// Home posture (rad): default initial state of the plant.
    pub home: Vec<f64>,
    /// Controller sample time (s).
    pub sample_time: f64,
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
            finite(&field("d"), joint.d)?;
            finite(&field("a"), joint.a)?;
            finite(&field("alpha"), joint.alpha)?;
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
            (InputKind::Torque, Some(dynamics)) => self.validate_planar2(dynamics),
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
            if joint.alpha != 0.0 {
                return Err(invalid(format!(
                    "joints[{k}].alpha = {} rad must be 0 for the planar 2-link dynamics",
                    joint.alpha
                )));
            }
            if joint.a != dynamics.link_lengths[k] {
                return Err(invalid(format!(
                    "joints[{k}].a = {} m must equal dynamics.link_lengths[{k}] = {} m",
                    joint.a, dynamics.link_lengths[k]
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
}
