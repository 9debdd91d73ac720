//! FMU models: one plain Rust type per FMU (safety controller, plant, baseline, human).
//!
//! A model knows its variable table and how to step; it knows nothing of the C ABI. The FMI
//! layer ([`crate::fmi2`]) drives any [`FmuModel`] through the standard's call sequence, and the
//! modelDescription.xml is generated from the same [`Variable`] table ([`description`]).

pub mod array_model;
pub mod array_table;
pub mod baseline;
pub mod config;
pub mod description;
pub mod description3;
mod description_common;
pub mod enumerations;
pub mod human_source;
mod model_core;
pub mod plant;
mod safety_controller;
pub(crate) mod state;
mod table_check;
pub mod terminals;
mod units;
pub mod variables;

pub use baseline::Baseline;
pub use config::{FmuConfig, ModelKind};
pub use human_source::HumanSource;
pub use plant::ArmPlant;
pub use variables::{Causality, Initial, ScalarType, Start, Variability, Variable, VariableTable};

use thiserror::Error;

use crate::human::HumanDescription;

/// Why a model call was refused. The FMI layer turns it into `fmi2Error` plus a log line.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ModelError {
    /// The value reference does not exist for this type.
    #[error("unknown value reference {vr} for type {ty}")]
    UnknownValueReference { vr: u32, ty: &'static str },
    /// The variable exists but may not be set now (e.g. an output, or a fixed parameter after
    /// initialization).
    #[error("variable '{name}' cannot be set: {why}")]
    NotSettable { name: String, why: &'static str },
    /// The value is outside what the variable accepts.
    #[error("invalid value {value} for '{name}': {why}")]
    InvalidValue {
        name: String,
        value: String,
        why: String,
    },
    /// The model could not be built or configured.
    #[error("configuration: {0}")]
    Config(String),
    /// A serialized state could not be restored.
    #[error("state: {0}")]
    State(String),
}

/// Log categories a model may use; the FMI layer maps them to the declared categories.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LogCategory {
    /// Something the user should look at, the model continues (fmi2Warning-level).
    Warning,
    /// An input or call was rejected (fmi2Error-level).
    Error,
    /// The safety controller modified the control or changed its status.
    SafetyIntervention,
    /// Everything else (debug).
    All,
}

impl LogCategory {
    /// How many categories there are.
    pub const COUNT: usize = 4;
    /// Every category, in declaration order.
    pub const ALL: [LogCategory; LogCategory::COUNT] = [
        LogCategory::Warning,
        LogCategory::Error,
        LogCategory::SafetyIntervention,
        LogCategory::All,
    ];
}

/// The phase of the FMI call sequence a model is told about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// After instantiation, before `fmi2EnterInitializationMode`.
    Instantiated,
    /// Between enter and exit of initialization mode.
    Initialization,
    /// After `fmi2ExitInitializationMode`: stepping.
    Running,
}

/// A model that an FMI 2.0 co-simulation slave can drive.
///
/// Getters take `&mut self` because outputs are direct feedthrough: they are recomputed lazily
/// from the inputs set since the last evaluation.
pub trait FmuModel: Send {
    /// The variable table: names, value references, causality, start values, units.
    fn variables(&self) -> &[Variable];

    /// Read a Real variable.
    fn get_real(&mut self, vr: u32) -> Result<f64, ModelError>;
    /// Write a Real variable (inputs, parameters) in the given phase.
    fn set_real(&mut self, vr: u32, value: f64, phase: Phase) -> Result<(), ModelError>;
    /// Write Real variables in order, as [`FmuModel::set_real`] of each; stops at the first
    /// refused value (the ones before it stay written).
    fn set_reals(&mut self, vrs: &[u32], values: &[f64], phase: Phase) -> Result<(), ModelError> {
        for (&vr, &value) in vrs.iter().zip(values) {
            self.set_real(vr, value, phase)?;
        }
        Ok(())
    }
    /// Read an Integer variable.
    fn get_integer(&mut self, vr: u32) -> Result<i32, ModelError>;
    /// Write an Integer variable.
    fn set_integer(&mut self, vr: u32, value: i32, phase: Phase) -> Result<(), ModelError>;
    /// Read a Boolean variable.
    fn get_boolean(&mut self, vr: u32) -> Result<bool, ModelError>;
    /// Write a Boolean variable.
    fn set_boolean(&mut self, vr: u32, value: bool, phase: Phase) -> Result<(), ModelError>;
    /// Read a String variable (models without strings answer UnknownValueReference).
    fn get_string(&mut self, vr: u32) -> Result<&str, ModelError>;
    /// Write a String variable (e.g. a replay file path parameter).
    fn set_string(&mut self, vr: u32, value: &str, phase: Phase) -> Result<(), ModelError>;

    /// Called at `fmi2ExitInitializationMode`: validate parameters, set the initial state.
    fn exit_initialization(&mut self, start_time: f64) -> Result<(), ModelError>;
    /// Commit the current sample and advance from `time` by `step` (s), `step > 0`.
    fn do_step(&mut self, time: f64, step: f64) -> Result<(), ModelError>;
    /// Back to the state right after construction (start values, no history).
    fn reset(&mut self);

    /// The complete mutable state as bytes (pointer-free; the FMI layer adds a versioned header).
    fn save_state(&self) -> Vec<u8>;
    /// Restore what `save_state` wrote; on error the model is unchanged.
    fn load_state(&mut self, bytes: &[u8]) -> Result<(), ModelError>;

    /// Which log categories are wanted: a model may then skip formatting the others' lines
    /// (the FMI logger drops them anyway), but never warnings and errors, from which the FMI
    /// layer derives a call's status. By default it keeps producing every line.
    fn set_log_categories(&mut self, wanted: &dyn Fn(LogCategory) -> bool) {
        let _ = wanted;
    }
    /// Hand over the log messages produced since the last call.
    fn drain_log(&mut self, sink: &mut dyn FnMut(LogCategory, &str));
}

/// The most humans one FMI 3.0 safety controller can be sized for (`humans`).
pub const MAX_HUMANS: usize = 16;

/// A communication step must be positive and finite (the FMI layer checks it too; a model used
/// directly from Rust gets the same answer).
pub(crate) fn check_step(step: f64) -> Result<(), ModelError> {
    if step > 0.0 && step.is_finite() {
        Ok(())
    } else {
        Err(ModelError::InvalidValue {
            name: "communication step".into(),
            value: step.to_string(),
            why: "must be positive and finite".into(),
        })
    }
}

/// The configurations of every FMU the project ships (robots m16ib and planar2, humans body10
/// and disk): for each robot a SafetyController, an ArmPlant and a Baseline, plus the two humans.
pub fn builtin_configs() -> Vec<FmuConfig> {
    let robot = |name: &str| {
        let robot = crate::robot::Robot::builtin(name).expect("built-in robot is valid");
        Some(robot.description().clone())
    };
    let body10 = Some(HumanDescription::body10());
    let disk = Some(HumanDescription::disk_default());
    let config = |kind, robot, human| FmuConfig { kind, robot, human };
    vec![
        config(ModelKind::SafetyController, robot("m16ib"), body10.clone()),
        config(ModelKind::ArmPlant, robot("m16ib"), None),
        config(ModelKind::Baseline, robot("m16ib"), None),
        config(ModelKind::SafetyController, robot("planar2"), disk.clone()),
        config(ModelKind::ArmPlant, robot("planar2"), None),
        config(ModelKind::Baseline, robot("planar2"), None),
        config(ModelKind::Human, None, body10),
        config(ModelKind::Human, None, disk),
    ]
}

/// Build the model a configuration describes.
fn build_model(config: &FmuConfig) -> Result<Box<dyn FmuModel>, ModelError> {
    match config.kind {
        ModelKind::SafetyController => safety_controller::build(config),
        ModelKind::ArmPlant => plant::build(config),
        ModelKind::Baseline => baseline::build(config),
        ModelKind::Human => human_source::build(config),
    }
}
