//! What the FMI 3.0 layer needs of a model: the interface of
//! [`crate::models::array_model::ArrayModel`], as a trait so that tests can drive the layer with
//! a model of their own (one that panics, say) through [`super::instantiate_with_model`].

use crate::models::array_model::{ArrayModel, DiscreteStates, Mode};
use crate::models::{LogCategory, ModelError};

/// A model an FMI 3.0 co-simulation instance can drive. Array arguments are flat: `values`
/// holds every element of every variable in `vrs`, in order, and a model refuses a `values`
/// whose length is not that total.
pub trait Fmi3Model: Send {
    /// Read Float64 variables.
    fn get_float64(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), ModelError>;
    /// Write Float64 variables in `mode`.
    fn set_float64(&mut self, vrs: &[u32], values: &[f64], mode: Mode) -> Result<(), ModelError>;
    /// Read Int32 variables.
    fn get_int32(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<(), ModelError>;
    /// Write Int32 variables.
    fn set_int32(&mut self, vrs: &[u32], values: &[i32], mode: Mode) -> Result<(), ModelError>;
    /// Read Int64 variables (enumerations).
    fn get_int64(&mut self, vrs: &[u32], values: &mut [i64]) -> Result<(), ModelError>;
    /// Write Int64 variables.
    fn set_int64(&mut self, vrs: &[u32], values: &[i64], mode: Mode) -> Result<(), ModelError>;
    /// Read UInt64 variables (the structural parameter `humans`).
    fn get_uint64(&mut self, vrs: &[u32], values: &mut [u64]) -> Result<(), ModelError>;
    /// Write UInt64 variables.
    fn set_uint64(&mut self, vrs: &[u32], values: &[u64], mode: Mode) -> Result<(), ModelError>;
    /// Read Boolean variables.
    fn get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> Result<(), ModelError>;
    /// Write Boolean variables.
    fn set_boolean(&mut self, vrs: &[u32], values: &[bool], mode: Mode) -> Result<(), ModelError>;
    /// Read String variables, one string per element.
    fn get_string(&mut self, vrs: &[u32]) -> Result<Vec<String>, ModelError>;
    /// Write String variables.
    fn set_string(&mut self, vrs: &[u32], values: &[&str], mode: Mode) -> Result<(), ModelError>;
    /// Read clocks (true: ticking now).
    fn get_clock(&mut self, vrs: &[u32], values: &mut [bool]) -> Result<(), ModelError>;
    /// Tick (true) or untick input clocks.
    fn set_clock(&mut self, vrs: &[u32], values: &[bool], mode: Mode) -> Result<(), ModelError>;
    /// Clock intervals (s) and their `fmi3IntervalQualifier`s.
    fn get_interval_decimal(
        &mut self,
        vrs: &[u32],
        intervals: &mut [f64],
        qualifiers: &mut [i32],
    ) -> Result<(), ModelError>;
    /// Leave initialization mode at `start_time` (s): validate parameters, set the state.
    fn exit_initialization(
        &mut self,
        start_time: f64,
        event_mode_used: bool,
    ) -> Result<(), ModelError>;
    /// `fmi3UpdateDiscreteStates` in event mode.
    fn update_discrete_states(&mut self) -> Result<DiscreteStates, ModelError>;
    /// Event mode was entered from step mode.
    fn enter_event_mode(&mut self);
    /// Step mode was entered from event mode.
    fn enter_step_mode(&mut self);
    /// Advance from `time` by `step` (s), `step > 0`.
    fn do_step(&mut self, time: f64, step: f64) -> Result<(), ModelError>;
    /// Back to the state right after construction.
    fn reset(&mut self);
    /// The complete mutable state as bytes (the layer adds a versioned header).
    fn save_state(&self) -> Vec<u8>;
    /// Restore what `save_state` wrote; on error the model is unchanged.
    fn load_state(&mut self, bytes: &[u8]) -> Result<(), ModelError>;
    /// Which log categories are wanted (the others' lines need not be formatted).
    fn set_log_categories(&mut self, wanted: &dyn Fn(LogCategory) -> bool);
    /// Hand over the log messages produced since the last call.
    fn drain_log(&mut self, sink: &mut dyn FnMut(LogCategory, &str));
}

/// Forward each listed trait method to the inherent method of the same name.
macro_rules! forward {
    ($($name:ident(&mut self $(, $arg:ident: $ty:ty)*) -> $ret:ty;)+) => {$(
        fn $name(&mut self $(, $arg: $ty)*) -> $ret {
            ArrayModel::$name(self $(, $arg)*)
        }
    )+};
}

impl Fmi3Model for ArrayModel {
    forward! {
        get_float64(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), ModelError>;
        set_float64(&mut self, vrs: &[u32], values: &[f64], mode: Mode) -> Result<(), ModelError>;
        get_int32(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<(), ModelError>;
        set_int32(&mut self, vrs: &[u32], values: &[i32], mode: Mode) -> Result<(), ModelError>;
        get_int64(&mut self, vrs: &[u32], values: &mut [i64]) -> Result<(), ModelError>;
        set_int64(&mut self, vrs: &[u32], values: &[i64], mode: Mode) -> Result<(), ModelError>;
        get_uint64(&mut self, vrs: &[u32], values: &mut [u64]) -> Result<(), ModelError>;
        set_uint64(&mut self, vrs: &[u32], values: &[u64], mode: Mode) -> Result<(), ModelError>;
        get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> Result<(), ModelError>;
        set_boolean(&mut self, vrs: &[u32], values: &[bool], mode: Mode) -> Result<(), ModelError>;
        get_string(&mut self, vrs: &[u32]) -> Result<Vec<String>, ModelError>;
        set_string(&mut self, vrs: &[u32], values: &[&str], mode: Mode) -> Result<(), ModelError>;
        get_clock(&mut self, vrs: &[u32], values: &mut [bool]) -> Result<(), ModelError>;
        set_clock(&mut self, vrs: &[u32], values: &[bool], mode: Mode) -> Result<(), ModelError>;
        get_interval_decimal(
            &mut self,
            vrs: &[u32],
            intervals: &mut [f64],
            qualifiers: &mut [i32]
        ) -> Result<(), ModelError>;
        exit_initialization(&mut self, start_time: f64, event_mode_used: bool)
            -> Result<(), ModelError>;
        update_discrete_states(&mut self) -> Result<DiscreteStates, ModelError>;
        enter_event_mode(&mut self) -> ();
        enter_step_mode(&mut self) -> ();
        do_step(&mut self, time: f64, step: f64) -> Result<(), ModelError>;
        reset(&mut self) -> ();
        load_state(&mut self, bytes: &[u8]) -> Result<(), ModelError>;
        set_log_categories(&mut self, wanted: &dyn Fn(LogCategory) -> bool) -> ();
        drain_log(&mut self, sink: &mut dyn FnMut(LogCategory, &str)) -> ();
    }

    fn save_state(&self) -> Vec<u8> {
        ArrayModel::save_state(self)
    }
}
