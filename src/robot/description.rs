//! The serde robot description: what a user writes to package a robot of their own.

use serde::{Deserialize, Serialize};

/// One revolute joint in DH form: the joint angle q is the DH theta (no offset).
/// Frame i = frame i-1 * [Rz(q) Rx(alpha), (a cos q, a sin q, d)].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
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
