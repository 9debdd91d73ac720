//! The capsule human model and scripted human motions.
//!
//! To the safety engine a human is only a list of input capsules; N humans (or another moving
//! robot) are N times as many capsules.
//!
//! - [`HumanDescription::body10`]: the paper's 10-capsule standing human (case B), posed by a
//!   planar [`HumanPose`] through [`body10_motion`].
//! - [`HumanDescription::disk`]: one sphere at z = 0 for the planar arm (case A), moved by
//!   [`disk_motion`].
//! - [`Scenario`]: scripted motions (the authors' ellipse, an approach-and-reach, random goals,
//!   CSV replay) that give a pose and its exact time derivative at any time.
//!
//! Every velocity here is the analytic time derivative of the matching position, never a finite
//! difference, so the safety controller's `d_dot` is exact.

mod body10;
mod checks;
mod disk;
mod motion;
mod profile;
mod random_goals;
mod replay;

pub use body10::{body10_capsules, body10_motion, BODY10_PARTS};
pub use disk::{disk_motion, DISK_DEFAULT_MIN_DISTANCE, DISK_DEFAULT_RADIUS};
pub use motion::{Approach, ApproachParams, EllipseParams, Scenario, ScenarioSpec};
pub use random_goals::{RandomGoals, RandomGoalsParams, DEFAULT_HORIZON_S, MAX_HORIZON_S};
pub use replay::{Trajectory, TrajectorySample};

/// The motion of one human capsule (the geometry type, named here for the human API).
pub use crate::geometry::CapsuleMotion;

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

/// Planar pose of a human: position on the floor, heading and how far the right arm reaches.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct HumanPose {
    /// Position of the body axis, world x (m).
    pub x: f64,
    /// Position of the body axis, world y (m).
    pub y: f64,
    /// Heading (rad): the body faces `(cos yaw, sin yaw)`; 0 faces world +x.
    pub yaw: f64,
    /// Right-arm reach in [0, 1]: 0 hanging (REFERENCE.md table), 1 raised horizontally forward.
    pub arm_reach: f64,
}

/// Time derivative of a [`HumanPose`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct HumanPoseRate {
    /// d x / dt (m/s).
    pub x: f64,
    /// d y / dt (m/s).
    pub y: f64,
    /// d yaw / dt (rad/s).
    pub yaw: f64,
    /// d arm_reach / dt (1/s).
    pub arm_reach: f64,
}

impl HumanPose {
    /// Pose with every field NaN: what an undefined time maps to, so downstream checks reject it.
    pub const NAN: HumanPose = HumanPose {
        x: f64::NAN,
        y: f64::NAN,
        yaw: f64::NAN,
        arm_reach: f64::NAN,
    };
}

impl HumanPoseRate {
    /// Planar speed of the body axis (m/s).
    pub fn planar_speed(&self) -> f64 {
        self.x.hypot(self.y)
    }

    /// Standing still.
    pub const ZERO: HumanPoseRate = HumanPoseRate {
        x: 0.0,
        y: 0.0,
        yaw: 0.0,
        arm_reach: 0.0,
    };
    /// Every field NaN (see [`HumanPose::NAN`]).
    pub const NAN: HumanPoseRate = HumanPoseRate {
        x: f64::NAN,
        y: f64::NAN,
        yaw: f64::NAN,
        arm_reach: f64::NAN,
    };
}

/// Errors of the human model: invalid scenario parameters and unreadable trajectories.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HumanError {
    /// A scenario parameter is out of its valid range.
    #[error("invalid scenario parameter `{name}` = {value}: {reason}")]
    InvalidParameter {
        /// Parameter name.
        name: &'static str,
        /// Offending value.
        value: f64,
        /// What it must satisfy.
        reason: &'static str,
    },
    /// The CSV text has no header line.
    #[error("trajectory CSV is empty: expected a header line `time,x,y,yaw[,arm_reach]`")]
    EmptyCsv,
    /// A required column is missing from the header.
    #[error("trajectory CSV line {line}: header lacks the required column `{column}`")]
    MissingColumn {
        /// 1-based line number of the header.
        line: usize,
        /// The missing column.
        column: &'static str,
    },
    /// The header names a column this reader does not know (likely a typo).
    #[error(
        "trajectory CSV line {line}: unknown column `{column}` (known: time, x, y, yaw, arm_reach)"
    )]
    UnknownColumn {
        /// 1-based line number of the header.
        line: usize,
        /// The unknown column name.
        column: String,
    },
    /// The header names a column twice.
    #[error("trajectory CSV line {line}: column `{column}` appears twice")]
    DuplicateColumn {
        /// 1-based line number of the header.
        line: usize,
        /// The repeated column name.
        column: String,
    },
    /// A data line has the wrong number of fields.
    #[error("trajectory CSV line {line}: expected {expected} fields, found {found}")]
    FieldCount {
        /// 1-based line number.
        line: usize,
        /// Number of header columns.
        expected: usize,
        /// Number of fields on the line.
        found: usize,
    },
    /// A field is not a number.
    #[error("trajectory CSV line {line}: column `{column}` is not a number: `{text}`")]
    NotANumber {
        /// 1-based line number.
        line: usize,
        /// Column name.
        column: &'static str,
        /// The field text.
        text: String,
    },
    /// A field is NaN or infinite.
    #[error("trajectory CSV line {line}: column `{column}` is {value}, not a finite number")]
    NonFinite {
        /// 1-based line number.
        line: usize,
        /// Column name.
        column: &'static str,
        /// The parsed value (NaN or +-inf).
        value: f64,
    },
    /// Time does not strictly increase.
    #[error("trajectory CSV line {line}: time {time} s does not increase (previous sample at {previous} s)")]
    NonMonotonicTime {
        /// 1-based line number.
        line: usize,
        /// Time on this line (s).
        time: f64,
        /// Time of the previous sample (s).
        previous: f64,
    },
    /// arm_reach outside [0, 1].
    #[error("trajectory CSV line {line}: arm_reach {value} is outside [0, 1]")]
    ArmReachOutOfRange {
        /// 1-based line number.
        line: usize,
        /// The value.
        value: f64,
    },
    /// Header but no data line.
    #[error("trajectory CSV has a header but no samples")]
    NoSamples,
}

impl HumanDescription {
    /// The paper's 10-capsule standing human (REFERENCE.md table), `d_min` = 0.2 m on every
    /// capsule as in case B.
    pub fn body10() -> HumanDescription {
        body10::description()
    }

    /// One sphere of `radius` (m) at z = 0 with clearance `min_distance` (m): the planar case.
    pub fn disk(radius: f64, min_distance: f64) -> HumanDescription {
        disk::description(radius, min_distance)
    }

    /// The disk with [`DISK_DEFAULT_RADIUS`] and [`DISK_DEFAULT_MIN_DISTANCE`].
    pub fn disk_default() -> HumanDescription {
        disk::description(DISK_DEFAULT_RADIUS, DISK_DEFAULT_MIN_DISTANCE)
    }
}
