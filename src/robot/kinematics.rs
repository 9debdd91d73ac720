//! Forward kinematics and point Jacobians of a DH chain.

use nalgebra::Isometry3;

use super::MAX_DOF;

/// World poses of the base frame (index 0) and of every link frame (1..=dof).
#[derive(Clone, Copy, Debug)]
pub struct Kinematics {
    /// `frames[i]` is frame i in the world; only `0..=dof` are meaningful.
    pub frames: [Isometry3<f64>; MAX_DOF + 1],
    /// Number of joints.
    pub dof: usize,
}
