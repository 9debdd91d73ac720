//! The rules a usable robot description satisfies; every error names the offending field.

use super::RobotDescription;
use super::{Dynamics, InputKind, JointGeometry, Planar2Dynamics, RigidBodyDynamics};
use crate::robot::{RobotError, MAX_DOF};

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
