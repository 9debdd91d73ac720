//! Robot description (serde), forward kinematics, point Jacobians and rigid-body dynamics.
//!
//! Joint vectors are fixed-size ([`MAX_DOF`]) so the hot path never allocates; entries past
//! [`Robot::dof`] are zero and ignored.

mod builtin;
mod description;
mod dynamics;
mod kinematics;

pub use description::{DhJoint, InputKind, LinkCapsule, Planar2Dynamics, RobotDescription};
pub use kinematics::Kinematics;

use nalgebra::{SMatrix, SVector};
use thiserror::Error;

/// Largest number of joints a robot description may have.
pub const MAX_DOF: usize = 8;

/// Joint-space vector (rad, rad/s, rad/s^2 or N.m); entries past `dof` are zero.
pub type JointVector = SVector<f64, MAX_DOF>;

/// Joint-space matrix (e.g. the mass matrix); rows and columns past `dof` are zero.
pub type JointMatrix = SMatrix<f64, MAX_DOF, MAX_DOF>;

/// Translational Jacobian of a point: world velocity (m/s) per joint velocity (rad/s).
pub type PointJacobian = SMatrix<f64, 3, MAX_DOF>;

/// Why a robot description was rejected.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum RobotError {
    /// The description is inconsistent; the text says where.
    #[error("invalid robot description: {0}")]
    Invalid(String),
    /// No built-in robot of that name.
    #[error("unknown built-in robot '{0}' (known: m16ib, planar2)")]
    UnknownBuiltin(String),
    /// The JSON could not be parsed.
    #[error("robot description JSON: {0}")]
    Json(String),
    /// The robot has no dynamics (it is acceleration-driven).
    #[error("robot '{0}' has no rigid-body dynamics")]
    NoDynamics(String),
}

/// A validated robot: description plus what is precomputed from it.
#[derive(Clone, Debug)]
pub struct Robot {
    description: RobotDescription,
}
