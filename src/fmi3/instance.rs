//! One FMI 3.0 co-simulation instance: a model, its place in the call sequence, its time, its
//! logger and its FMU states ([`super::fmu_state`]).
//!
//! Every method here is safe Rust working on slices; the C boundary ([`super::exports`]) turns
//! pointers into slices and calls these through the guard ([`super::guard`]).

use std::ffi::{c_char, CStr, CString};

use crate::models::array_model::{DiscreteStates, Mode};

use super::call_state::{CallState, FmuStates};
use super::logging::Logger;
use super::model::Fmi3Model;
use crate::fmi_common::logging::Category;
use crate::fmi_common::status::{CallResult, Failure, Status};

/// Relative tolerance on `currentCommunicationPoint` (times max(1, |t|)).
const TIME_TOLERANCE_REL: f64 = 1e-9;
/// Absolute tolerance on `currentCommunicationPoint` (s).
const TIME_TOLERANCE_ABS: f64 = 1e-12;

/// An FMI 3.0 co-simulation instance around one model.
pub struct Instance {
    pub(super) model: Box<dyn Fmi3Model>,
    /// Where the instance is in the call sequence; the guard reads it, panics set `Fatal`.
    pub(super) state: CallState,
    /// `eventModeUsed` of the instantiation: whether Event Mode exists for this instance.
    pub(super) event_mode_used: bool,
    pub(super) time: f64,
    pub(super) start_time: f64,
    /// Logging through the importer's callback.
    pub(super) logger: Logger,
    /// The FMU states handed out, serialized with the instantiation token.
    pub(super) saved: FmuStates,
    /// Strings handed out by the last `fmi3GetString`, kept alive until the next one.
    strings: Vec<CString>,
}

impl Instance {
    /// A fresh instance in state `Instantiated`.
    pub fn new(
        model: Box<dyn Fmi3Model>,
        token: String,
        logger: Logger,
        event_mode_used: bool,
    ) -> Instance {
        let mut instance = Instance {
            model,
            state: CallState::Instantiated,
            event_mode_used,
            time: 0.0,
            start_time: 0.0,
            logger,
            saved: FmuStates::new(token, "fmi3SerializedFMUStateSize"),
            strings: Vec::new(),
        };
        instance.tell_model_the_log_categories();
        instance
    }

    /// Forward the model's pending log messages; answers Warning if one was a warning or an
    /// error (a model message alone never fails a call: only a model `Err` does).
    pub fn drain_model_log(&mut self) -> Status {
        let logger = &self.logger;
        let mut status = Status::Ok;
        self.model.drain_log(&mut |category, message| {
            let (category, level) = Category::of_model(category);
            if level >= Status::Warning {
                status = Status::Warning;
            }
            logger.log(level, category, message);
        });
        status
    }

    /// `fmi3SetDebugLogging`.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[Option<&CStr>]) -> CallResult {
        self.logger
            .set_debug_logging(on, categories)
            .map_err(Failure::error)?;
        self.tell_model_the_log_categories();
        Ok(Status::Ok)
    }

    /// The model formats only the lines the logger would pass on.
    fn tell_model_the_log_categories(&mut self) {
        let logger = &self.logger;
        self.model
            .set_log_categories(&|c| logger.is_enabled(Category::of_model(c).0));
    }

    /// `fmi3EnterInitializationMode`: remember the start time; tolerance and stop time are
    /// checked and not used.
    pub fn enter_initialization(&mut self, start: f64, stop: Option<f64>) -> CallResult {
        if !start.is_finite() {
            return Err(Failure::error(format!("startTime {start} is not finite")));
        }
        if let Some(stop) = stop {
            if stop.is_nan() || stop < start {
                return Err(Failure::error(format!(
                    "stopTime {stop} is before startTime {start}"
                )));
            }
        }
        self.start_time = start;
        self.time = start;
        self.state = CallState::InitializationMode;
        Ok(Status::Ok)
    }

    /// `fmi3ExitInitializationMode`: to Event Mode if the importer uses it, else Step Mode; a
    /// model refusal leaves the instance in state Error.
    pub fn exit_initialization(&mut self) -> CallResult {
        match self
            .model
            .exit_initialization(self.start_time, self.event_mode_used)
        {
            Ok(()) => {
                self.state = if self.event_mode_used {
                    CallState::EventMode
                } else {
                    CallState::StepMode
                };
                Ok(Status::Ok)
            }
            Err(e) => {
                self.state = CallState::Error;
                Err(Failure::error(format!("initialization failed: {e}")))
            }
        }
    }

    /// `fmi3EnterEventMode`, only for an instance instantiated with `eventModeUsed`.
    pub fn enter_event_mode(&mut self) -> CallResult {
        if !self.event_mode_used {
            return Err(Failure::error(
                "Event Mode is not available: the instance was instantiated with eventModeUsed = false",
            ));
        }
        self.model.enter_event_mode();
        self.state = CallState::EventMode;
        Ok(Status::Ok)
    }

    /// `fmi3EnterStepMode` from Event Mode.
    pub fn enter_step_mode(&mut self) -> CallResult {
        self.model.enter_step_mode();
        self.state = CallState::StepMode;
        Ok(Status::Ok)
    }

    /// `fmi3UpdateDiscreteStates`; a model refusal leaves the instance in state Error.
    pub fn update_discrete_states(&mut self) -> Result<DiscreteStates, Failure> {
        self.model.update_discrete_states().map_err(|e| {
            self.state = CallState::Error;
            Failure::error(format!("discrete-state update failed: {e}"))
        })
    }

    /// `fmi3EnterConfigurationMode`: from Instantiated only, as there are no tunable
    /// structural parameters to reconfigure.
    pub fn enter_configuration(&mut self) -> CallResult {
        if self.state != CallState::Instantiated {
            return Err(Failure::error(format!(
                "Reconfiguration Mode is not available from {}: this FMU has no tunable structural parameters",
                self.state.name()
            )));
        }
        self.state = CallState::ConfigurationMode;
        Ok(Status::Ok)
    }

    /// `fmi3ExitConfigurationMode`: back to where configuration was entered from.
    pub fn exit_configuration(&mut self) -> CallResult {
        self.state = match self.state {
            CallState::ReconfigurationMode if self.event_mode_used => CallState::EventMode,
            CallState::ReconfigurationMode => CallState::StepMode,
            _ => CallState::Instantiated,
        };
        Ok(Status::Ok)
    }

    /// `fmi3DoStep` from `t` (s) by `h` (s); the time reached (s) on success.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<f64, Failure> {
        if !(h > 0.0 && h.is_finite()) {
            return Err(Failure::error(format!(
                "communicationStepSize must be positive and finite, got {h}"
            )));
        }
        let tolerance = TIME_TOLERANCE_REL * self.time.abs().max(1.0) + TIME_TOLERANCE_ABS;
        if !t.is_finite() || (t - self.time).abs() > tolerance {
            return Err(Failure::error(format!(
                "currentCommunicationPoint {t} differs from the instance time {} (tolerance {tolerance:e} s); \
                 to go back in time, restore an FMU state first",
                self.time
            )));
        }
        if !(t + h).is_finite() {
            return Err(Failure::error(format!(
                "the step from t = {t} s by {h} s ends at a time that is not finite"
            )));
        }
        match self.model.do_step(t, h) {
            Ok(()) => {
                // The importer's own clock is the reference, so no rounding drift accumulates.
                self.time = t + h;
                Ok(self.time)
            }
            Err(e) => {
                self.state = CallState::Error;
                Err(Failure::error(format!(
                    "step from t = {t} s by {h} s failed: {e}"
                )))
            }
        }
    }

    /// `fmi3Terminate`.
    pub fn terminate(&mut self) -> CallResult {
        self.state = CallState::Terminated;
        Ok(Status::Ok)
    }

    /// `fmi3Reset`: back to the state after instantiation (FMU states stay allocated).
    pub fn reset(&mut self) -> CallResult {
        self.model.reset();
        self.state = CallState::Instantiated;
        self.time = 0.0;
        self.start_time = 0.0;
        self.strings.clear();
        Ok(Status::Ok)
    }

    /// Current communication point (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The mode setters tell the model.
    pub fn mode(&self) -> Mode {
        self.state
            .mode()
            .expect("setters are only allowed where a mode exists")
    }

    /// The model, for the value accessors.
    pub fn model(&mut self) -> &mut dyn Fmi3Model {
        self.model.as_mut()
    }

    /// `fmi3GetString`: the pointers stay valid until the next `fmi3GetString`, `fmi3Reset` or
    /// `fmi3FreeInstance` of this instance.
    pub fn get_string(&mut self, vrs: &[u32], out: &mut [*const c_char]) -> CallResult {
        let texts = self.model.get_string(vrs)?;
        if texts.len() != out.len() {
            return Err(Failure::error(format!(
                "nValues is {} but the variables have {} elements",
                out.len(),
                texts.len()
            )));
        }
        let mut strings = Vec::with_capacity(texts.len());
        for (i, text) in texts.into_iter().enumerate() {
            let text = CString::new(text)
                .map_err(|_| Failure::error(format!("String element {i} contains a NUL byte")))?;
            strings.push(text);
        }
        for (slot, text) in out.iter_mut().zip(&strings) {
            *slot = text.as_ptr();
        }
        self.strings = strings;
        Ok(Status::Ok)
    }
}
