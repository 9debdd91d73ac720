//! Safety index, criteria, safe-control constraints, the modification QP and the controller.
//!
//! The controller of the paper: for every robot/human capsule pair near the critical one it
//! writes the set of safe control (eq. 9) as a linear constraint on `u`, adds input bounds
//! (Omega) and joint limits (U_Gamma), and finds the minimally modified control (eq. 10).

mod assemble;
mod braking;
mod braking_limits;
mod control_map;
mod controller;
mod decide;
mod distance_rate;
mod frame;
mod gradient;
mod held_torque;
mod human_history;
mod index;
mod io;
mod joint_limits;
mod least_closing;
mod memory;
pub mod methods;
mod no_approach;
mod pair_search;
mod predictor_feed;
pub mod qp;
mod relaxation;
mod report;
mod row_set;
mod safety_rows;
mod settings;
mod tolerances;
mod validation;
mod viability;

pub use braking::{Brake, SAFE_STOP_BRAKES};
pub use braking_limits::{braking_limits, Braking};
pub use controller::{Controller, ControllerModel};
pub use decide::{Attempt, ATTEMPTS};
pub use distance_rate::{distance_dot, pair_rate, PairRate, SegmentDirection};
pub use gradient::{pair_phi, phi_gradient, PairState, PhiGradient};
pub use index::{IndexValue, SafetyIndex};
pub use io::{ControllerInputs, ControllerOutputs, InvalidInput, Signal, Status};
pub use methods::{Method, MethodSettings};
pub use pair_search::CriticalPair;
pub use predictor_feed::PENDING_SAMPLES;
pub use relaxation::SolveRecord;
pub use settings::{Criterion, SafetySettings, VelocitySource};
pub use validation::InputLimits;
pub use viability::JointRange;

// The rows name the pair search's parts by these paths.

use thiserror::Error;

/// Why a controller could not be built or reconfigured.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ControllerError {
    /// A setting is out of range; the text names it.
    #[error("invalid safety setting: {0}")]
    Settings(String),
    /// The QP could not be set up.
    #[error("QP set-up: {0}")]
    Qp(String),
    /// The predictor could not be set up.
    #[error("predictor set-up: {0}")]
    Predictor(String),
    /// A saved state does not fit this controller.
    #[error("controller state: {0}")]
    State(String),
}
