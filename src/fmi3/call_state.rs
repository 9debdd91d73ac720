//! The FMI 3.0 co-simulation call sequence: the states of an instance and, per function, the
//! states in which it may be called (standard section 4.3, as in the Reference FMUs' masks).

use crate::fmi_common::saved_state::LayerState;
use crate::models::array_model::Mode;

/// Where an instance is in the FMI 3.0 co-simulation call sequence.
///
/// `IntermediateUpdateMode` and `StepDiscarded` are not represented: this FMU never calls the
/// intermediate-update callback and `fmi3DoStep` never answers `fmi3Discard`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CallState {
    /// After instantiation or `fmi3Reset`.
    Instantiated,
    /// Between `fmi3EnterConfigurationMode` and `fmi3ExitConfigurationMode`: structural
    /// parameters may be set.
    ConfigurationMode,
    /// Between `fmi3EnterInitializationMode` and `fmi3ExitInitializationMode`.
    InitializationMode,
    /// Event mode (only with `eventModeUsed`): clocks tick, discrete states update.
    EventMode,
    /// Ready for `fmi3DoStep`.
    StepMode,
    /// Reconfiguration of tunable structural parameters; never entered (there are none).
    ReconfigurationMode,
    /// After `fmi3Terminate`: outputs may still be read.
    Terminated,
    /// A call failed with fmi3Error: only reading, state restore, reset and free remain.
    Error,
    /// A panic was caught: nothing but `fmi3FreeInstance` is accepted.
    Fatal,
}

impl CallState {
    /// Every state, in declaration order (the order of the bits in [`Allowed`]).
    pub const ALL: [CallState; 9] = [
        CallState::Instantiated,
        CallState::ConfigurationMode,
        CallState::InitializationMode,
        CallState::EventMode,
        CallState::StepMode,
        CallState::ReconfigurationMode,
        CallState::Terminated,
        CallState::Error,
        CallState::Fatal,
    ];

    /// The state's name as the standard spells it, for log messages.
    pub fn name(self) -> &'static str {
        match self {
            CallState::Instantiated => "Instantiated",
            CallState::ConfigurationMode => "Configuration Mode",
            CallState::InitializationMode => "Initialization Mode",
            CallState::EventMode => "Event Mode",
            CallState::StepMode => "Step Mode",
            CallState::ReconfigurationMode => "Reconfiguration Mode",
            CallState::Terminated => "Terminated",
            CallState::Error => "Error",
            CallState::Fatal => "Fatal",
        }
    }

    /// The mode a model is told about when a variable is set; `None` where setting is refused.
    pub fn mode(self) -> Option<Mode> {
        match self {
            CallState::Instantiated => Some(Mode::Instantiated),
            CallState::ConfigurationMode => Some(Mode::Configuration),
            CallState::InitializationMode => Some(Mode::Initialization),
            CallState::EventMode => Some(Mode::Event),
            CallState::StepMode => Some(Mode::Step),
            CallState::ReconfigurationMode
            | CallState::Terminated
            | CallState::Error
            | CallState::Fatal => None,
        }
    }
}

impl LayerState for CallState {
    const MAGIC: [u8; 8] = *b"CRBTSAF3";

    fn code(self) -> u8 {
        self as u8
    }

    /// `Fatal` is never stored, so it is rejected too.
    fn from_code(code: u8) -> Option<CallState> {
        CallState::ALL
            .into_iter()
            .find(|s| s.code() == code && *s != CallState::Fatal)
    }
}

/// A snapshot of one fmi3 instance (its call state stored as [`LayerState::code`]).
pub type SavedState = crate::fmi_common::saved_state::SavedState<CallState>;
/// The FMU states one fmi3 instance handed out.
pub type FmuStates = crate::fmi_common::fmu_states::FmuStates<CallState>;

crate::fmi_common::call_states::call_state_set!(CallState);

use CallState::{
    ConfigurationMode, Error, EventMode, InitializationMode, Instantiated, ReconfigurationMode,
    StepMode, Terminated,
};

/// Every state but `Fatal`: logging control, reset, FMU state functions, dependency queries,
/// unsupported functions (which then answer with their own reason).
pub const ALIVE: Allowed = Allowed::of(&[
    Instantiated,
    ConfigurationMode,
    InitializationMode,
    EventMode,
    StepMode,
    ReconfigurationMode,
    Terminated,
    Error,
]);
/// `fmi3EnterInitializationMode`.
pub const INSTANTIATED: Allowed = Allowed::of(&[Instantiated]);
/// `fmi3ExitInitializationMode`.
pub const INITIALIZATION: Allowed = Allowed::of(&[InitializationMode]);
/// `fmi3EnterConfigurationMode` (from Step or Event Mode it would be reconfiguration, which the
/// function refuses with its own reason).
pub const ENTER_CONFIGURATION: Allowed = Allowed::of(&[Instantiated, StepMode, EventMode]);
/// `fmi3ExitConfigurationMode`.
pub const CONFIGURATION: Allowed = Allowed::of(&[ConfigurationMode, ReconfigurationMode]);
/// `fmi3EnterStepMode`, `fmi3UpdateDiscreteStates`, `fmi3GetClock`, `fmi3SetClock`.
pub const EVENT: Allowed = Allowed::of(&[EventMode]);
/// `fmi3DoStep`, `fmi3EnterEventMode`.
pub const STEP: Allowed = Allowed::of(&[StepMode]);
/// `fmi3Terminate`.
pub const TERMINATE: Allowed = Allowed::of(&[EventMode, StepMode, ReconfigurationMode]);
/// The typed getters (structural parameters are readable in Configuration Mode).
pub const GET_VALUES: Allowed = Allowed::of(&[
    ConfigurationMode,
    InitializationMode,
    EventMode,
    StepMode,
    Terminated,
    Error,
]);
/// The typed setters (the model decides which variable is settable in which mode).
pub const SET_VALUES: Allowed = Allowed::of(&[
    Instantiated,
    ConfigurationMode,
    InitializationMode,
    EventMode,
    StepMode,
]);
/// `fmi3GetIntervalDecimal`, `fmi3GetIntervalFraction`, `fmi3GetShiftDecimal` and the other
/// clock-property functions.
pub const CLOCK_PROPERTIES: Allowed = Allowed::of(&[InitializationMode, EventMode, StepMode]);
/// `fmi3GetOutputDerivatives`.
pub const OUTPUT_DERIVATIVES: Allowed = Allowed::of(&[StepMode, Terminated, Error]);
/// `fmi3GetDirectionalDerivative`, `fmi3GetAdjointDerivative`.
pub const DERIVATIVES: Allowed =
    Allowed::of(&[InitializationMode, EventMode, StepMode, Terminated]);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_round_trip_except_fatal() {
        for state in CallState::ALL {
            let back = CallState::from_code(state.code());
            if state == CallState::Fatal {
                assert_eq!(back, None);
            } else {
                assert_eq!(back, Some(state));
            }
        }
        assert_eq!(CallState::from_code(200), None);
    }

    #[test]
    fn masks_match_the_standard_table() {
        assert!(STEP.contains(StepMode) && !STEP.contains(EventMode));
        assert!(EVENT.contains(EventMode) && !EVENT.contains(StepMode));
        assert!(!GET_VALUES.contains(Instantiated));
        assert!(GET_VALUES.contains(ConfigurationMode) && GET_VALUES.contains(Error));
        assert!(!SET_VALUES.contains(Terminated) && !SET_VALUES.contains(Error));
        assert!(!TERMINATE.contains(InitializationMode));
        for mask in [
            ALIVE,
            INSTANTIATED,
            INITIALIZATION,
            ENTER_CONFIGURATION,
            CONFIGURATION,
            EVENT,
            STEP,
            TERMINATE,
            GET_VALUES,
            SET_VALUES,
            CLOCK_PROPERTIES,
            OUTPUT_DERIVATIVES,
            DERIVATIVES,
        ] {
            assert!(!mask.contains(CallState::Fatal));
        }
        // Every setter mode has a model mode, and no other state has one.
        for state in CallState::ALL {
            assert_eq!(
                SET_VALUES.contains(state),
                state.mode().is_some(),
                "{state:?}"
            );
        }
        assert_eq!(INSTANTIATED.names(), "Instantiated");
    }
}
