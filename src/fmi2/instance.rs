//! One FMI instance: a model, its place in the call sequence, its logger and its FMU states.
//!
//! Every method here is safe Rust working on slices; the C boundary ([`super::exports`]) turns
//! pointers into slices and calls these through the guard ([`super::guard`]).

use std::ffi::{c_char, c_void, CString};

use crate::models::{FmuModel, ModelError, Phase};

use super::call_state::CallState;
use super::fmu_state::{FmuStates, SavedState};
use super::logging::Logger;
use crate::fmi_common::logging::Category;
use crate::fmi_common::status::{CallResult, Failure, Status};

/// Relative tolerance on `currentCommunicationPoint` (times max(1, |t|)).
const TIME_TOLERANCE_REL: f64 = 1e-9;
/// Absolute tolerance on `currentCommunicationPoint` (s).
const TIME_TOLERANCE_ABS: f64 = 1e-12;

/// An FMI 2.0 co-simulation slave around one model.
pub struct Instance {
    model: Box<dyn FmuModel>,
    /// Where the instance is in the call sequence; the guard reads it, panics set `Fatal`.
    pub(super) state: CallState,
    time: f64,
    start_time: f64,
    /// Logging through the importer's callback.
    pub(super) logger: Logger,
    /// The FMU states handed out, serialized with the GUID.
    saved: FmuStates,
    /// Strings handed out by the last `fmi2GetString`, kept alive until the next one.
    strings: Vec<CString>,
}

impl Instance {
    /// A fresh instance in state `instantiated`.
    pub fn new(model: Box<dyn FmuModel>, guid: String, logger: Logger) -> Instance {
        let mut instance = Instance {
            model,
            state: CallState::Instantiated,
            time: 0.0,
            start_time: 0.0,
            logger,
            saved: FmuStates::new(guid, "fmi2SerializedFMUstateSize"),
            strings: Vec::new(),
        };
        instance.tell_model_the_log_categories();
        instance
    }

    /// Forward the model's pending log messages; answers fmi2Warning if one was a warning or an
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

    /// `fmi2SetupExperiment`: remember the start time; tolerance and stop time are not used.
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> CallResult {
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
        Ok(Status::Ok)
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization(&mut self) -> CallResult {
        self.state = CallState::InitializationMode;
        self.time = self.start_time;
        Ok(Status::Ok)
    }

    /// `fmi2ExitInitializationMode`: the model validates its parameters; a refusal leaves the
    /// instance in state error (the standard's meaning of fmi2Error).
    pub fn exit_initialization(&mut self) -> CallResult {
        match self.model.exit_initialization(self.start_time) {
            Ok(()) => {
                self.state = CallState::StepComplete;
                Ok(Status::Ok)
            }
            Err(e) => {
                self.state = CallState::Error;
                Err(Failure::error(format!("initialization failed: {e}")))
            }
        }
    }

    /// `fmi2DoStep` from `t` (s) by `h` (s).
    pub fn do_step(&mut self, t: f64, h: f64) -> CallResult {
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
                // The master's own clock is the reference, so no rounding drift accumulates.
                self.time = t + h;
                Ok(Status::Ok)
            }
            Err(e) => {
                self.state = CallState::Error;
                Err(Failure::error(format!(
                    "step from t = {t} s by {h} s failed: {e}"
                )))
            }
        }
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> CallResult {
        self.state = CallState::Terminated;
        Ok(Status::Ok)
    }

    /// `fmi2Reset`: back to the state after instantiation (FMU states stay allocated).
    pub fn reset(&mut self) -> CallResult {
        self.model.reset();
        self.state = CallState::Instantiated;
        self.time = 0.0;
        self.start_time = 0.0;
        self.strings.clear();
        Ok(Status::Ok)
    }

    /// `fmi2SetDebugLogging`.
    pub fn set_debug_logging(
        &mut self,
        logging_on: bool,
        categories: &[Option<&std::ffi::CStr>],
    ) -> CallResult {
        self.logger
            .set_debug_logging(logging_on, categories)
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

    /// `fmi2GetReal`.
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> CallResult {
        get_each(vrs, out, |vr| self.model.get_real(vr))
    }

    /// `fmi2GetInteger`.
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> CallResult {
        get_each(vrs, out, |vr| self.model.get_integer(vr))
    }

    /// `fmi2GetBoolean` (fmi2True = 1, fmi2False = 0).
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [i32]) -> CallResult {
        get_each(vrs, out, |vr| self.model.get_boolean(vr).map(i32::from))
    }

    /// `fmi2GetString`: the pointers stay valid until the next `fmi2GetString`, `fmi2Reset` or
    /// `fmi2FreeInstance` of this instance.
    pub fn get_string(&mut self, vrs: &[u32], out: &mut [*const c_char]) -> CallResult {
        self.strings.clear();
        for (&vr, slot) in vrs.iter().zip(out.iter_mut()) {
            let text = self.model.get_string(vr)?;
            let text = CString::new(text)
                .map_err(|_| Failure::error(format!("String variable {vr} contains a NUL byte")))?;
            *slot = text.as_ptr();
            self.strings.push(text);
        }
        Ok(Status::Ok)
    }

    fn phase(&self) -> Phase {
        self.state
            .phase()
            .expect("setters are only allowed where a phase exists")
    }

    /// `fmi2SetReal`.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> CallResult {
        let phase = self.phase();
        self.model.set_reals(vrs, values, phase)?;
        Ok(Status::Ok)
    }

    /// `fmi2SetInteger`.
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> CallResult {
        let phase = self.phase();
        set_each(vrs, values, |vr, v| self.model.set_integer(vr, v, phase))
    }

    /// `fmi2SetBoolean`: any non-zero value is true, as C does.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> CallResult {
        let phase = self.phase();
        set_each(vrs, values, |vr, v| {
            self.model.set_boolean(vr, v != 0, phase)
        })
    }

    /// `fmi2SetString`, the values already checked to be UTF-8.
    pub fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> CallResult {
        let phase = self.phase();
        set_each(vrs, values, |vr, v| self.model.set_string(vr, v, phase))
    }

    fn snapshot(&self) -> SavedState {
        SavedState {
            call_state: self.state,
            time: self.time,
            start_time: self.start_time,
            model: self.model.save_state(),
        }
    }

    /// `fmi2GetFMUstate`: a new handle, or the given one overwritten.
    pub fn get_fmu_state(&mut self, existing: *mut c_void) -> Result<*mut c_void, Failure> {
        let snapshot = self.snapshot();
        self.saved.keep(existing, snapshot)
    }

    /// `fmi2SetFMUstate`: the model first, so a refused model state changes nothing.
    pub fn set_fmu_state(&mut self, handle: *const c_void) -> CallResult {
        let saved = self.saved.saved(handle)?;
        let (call_state, time, start_time) = (saved.call_state, saved.time, saved.start_time);
        self.model.load_state(&saved.model)?;
        self.state = call_state;
        self.time = time;
        self.start_time = start_time;
        Ok(Status::Ok)
    }

    /// `fmi2FreeFMUstate` of a non-NULL handle.
    pub fn free_fmu_state(&mut self, handle: *const c_void) -> CallResult {
        self.saved.free(handle)
    }

    /// `fmi2SerializedFMUstateSize` (bytes).
    pub fn serialized_size(&self, handle: *const c_void) -> Result<usize, Failure> {
        self.saved.serialized_size(handle)
    }

    /// `fmi2SerializeFMUstate` into a buffer of at least `fmi2SerializedFMUstateSize` bytes.
    pub fn serialize(&self, handle: *const c_void, out: &mut [u8]) -> CallResult {
        self.saved.serialize(handle, out)
    }

    /// `fmi2DeSerializeFMUstate`: a new handle, or the given one overwritten.
    pub fn deserialize(
        &mut self,
        bytes: &[u8],
        existing: *mut c_void,
    ) -> Result<*mut c_void, Failure> {
        self.saved.deserialize(bytes, existing)
    }

    /// Current communication point (s), for `fmi2GetRealStatus(fmi2LastSuccessfulTime)`.
    pub fn time(&self) -> f64 {
        self.time
    }
}

fn get_each<T>(
    vrs: &[u32],
    out: &mut [T],
    mut get: impl FnMut(u32) -> Result<T, ModelError>,
) -> CallResult {
    for (&vr, slot) in vrs.iter().zip(out.iter_mut()) {
        *slot = get(vr)?;
    }
    Ok(Status::Ok)
}

fn set_each<T: Copy>(
    vrs: &[u32],
    values: &[T],
    mut set: impl FnMut(u32, T) -> Result<(), ModelError>,
) -> CallResult {
    for (&vr, &value) in vrs.iter().zip(values) {
        set(vr, value)?;
    }
    Ok(Status::Ok)
}
