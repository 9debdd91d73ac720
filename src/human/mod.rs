//! The capsule human model and scripted human motions.
//!
//! To the safety engine a human is only a list of input capsules; N humans (or another moving
//! robot) are N times as many capsules.

use serde::{Deserialize, Serialize};

/// One capsule of a human model: its body part, radius and required clearance.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HumanCapsuleSpec {
    /// Body part, e.g. "head", "left forearm".
    pub part: String,
    /// Capsule radius (m).
    pub radius: f64,
    /// Minimum distance the robot must keep from this capsule, d_ij,min of eq. (6) (m).
    pub min_distance: f64,
}

/// A human (or any moving agent) as a list of capsules.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HumanDescription {
    /// Short identifier, used in FMU names (`Human_<name>`).
    pub name: String,
    /// The capsules, in the order of the `human[i]` FMU variables.
    pub capsules: Vec<HumanCapsuleSpec>,
}
