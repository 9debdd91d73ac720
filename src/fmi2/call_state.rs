//! The FMI 2.0 co-simulation call sequence: the states of an instance and, per function, the
//! states in which it may be called (standard section 4.2.4, as in the Reference FMUs' masks).

use crate::models::Phase;

/// Where an instance is in the FMI 2.0 co-simulation call sequence.
///
/// `stepInProgress`, `stepFailed` and `stepCanceled` are not represented: `fmi2DoStep` here never
/// answers `fmi2Pending` or `fmi2Discard`, so those states cannot be reached.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CallState {
    /// After `fmi2Instantiate` or `fmi2Reset`: parameters and start values may be set.
    Instantiated,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    InitializationMode,
    /// Initialized, ready for `fmi2DoStep` (the standard's `slaveInitialized`/`stepComplete`).
    StepComplete,
    /// After `fmi2Terminate`: outputs may still be read.
    Terminated,
    /// A call failed with `fmi2Error`: only reading, state restore, reset and free remain.
    Error,
    /// A panic was caught: nothing but `fmi2FreeInstance` is accepted.
    Fatal,
}

impl CallState {
    /// Every state, in declaration order (the order of the bits in [`Allowed`]).
    const ALL: [CallState; 6] = [
        CallState::Instantiated,
        CallState::InitializationMode,
        CallState::StepComplete,
        CallState::Terminated,
        CallState::Error,
        CallState::Fatal,
    ];

    /// The state's name as the standard spells it, for log messages.
    pub fn name(self) -> &'static str {
        match self {
            CallState::Instantiated => "instantiated",
            CallState::InitializationMode => "initializationMode",
            CallState::StepComplete => "stepComplete",
            CallState::Terminated => "terminated",
            CallState::Error => "error",
            CallState::Fatal => "fatal",
        }
    }

    /// The phase a model is told about when a variable is set; `None` where setting is refused.
    pub fn phase(self) -> Option<Phase> {
        match self {
            CallState::Instantiated => Some(Phase::Instantiated),
            CallState::InitializationMode => Some(Phase::Initialization),
            CallState::StepComplete => Some(Phase::Running),
            CallState::Terminated | CallState::Error | CallState::Fatal => None,
        }
    }

    /// One-byte code used in serialized FMU states.
    pub fn code(self) -> u8 {
        self as u8
    }

    /// Inverse of [`CallState::code`]; `Fatal` is never stored, so it is rejected too.
    pub fn from_code(code: u8) -> Option<CallState> {
        CallState::ALL
            .into_iter()
            .find(|s| s.code() == code && *s != CallState::Fatal)
    }
}

crate::fmi_common::call_states::call_state_set!(CallState);

use CallState::{Error, InitializationMode, Instantiated, StepComplete, Terminated};

/// Every state but `fatal`: logging control, reset, FMU state functions, unsupported functions
/// (which then answer with their own reason).
pub const ALIVE: Allowed = Allowed::of(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    Terminated,
    Error,
]);
/// `fmi2SetupExperiment` and `fmi2EnterInitializationMode`.
pub const INSTANTIATED: Allowed = Allowed::of(&[Instantiated]);
/// `fmi2ExitInitializationMode`.
pub const INITIALIZATION: Allowed = Allowed::of(&[InitializationMode]);
/// `fmi2DoStep` and `fmi2Terminate` (stepFailed, the other state allowing terminate, is
/// unreachable).
pub const STEPPING: Allowed = Allowed::of(&[StepComplete]);
/// `fmi2GetReal` and the other getters, `fmi2GetDirectionalDerivative`.
pub const GET_VALUES: Allowed = Allowed::of(&[InitializationMode, StepComplete, Terminated, Error]);
/// `fmi2SetReal` and the other setters, `fmi2SetRealInputDerivatives`.
pub const SET_VALUES: Allowed = Allowed::of(&[Instantiated, InitializationMode, StepComplete]);
/// `fmi2GetRealOutputDerivatives`.
pub const OUTPUT_DERIVATIVES: Allowed = Allowed::of(&[StepComplete, Terminated, Error]);
/// `fmi2GetStatus` and its typed variants.
pub const STATUS: Allowed = Allowed::of(&[StepComplete, Terminated]);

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
        // FMI 2.0 section 4.2.4: doStep only when initialized; getters not before
        // initialization mode; setters not after termination; nothing in fatal.
        assert!(STEPPING.contains(CallState::StepComplete));
        assert!(!STEPPING.contains(CallState::Instantiated));
        assert!(!GET_VALUES.contains(CallState::Instantiated));
        assert!(GET_VALUES.contains(CallState::Error));
        assert!(!SET_VALUES.contains(CallState::Terminated));
        for mask in [
            ALIVE,
            INSTANTIATED,
            INITIALIZATION,
            STEPPING,
            GET_VALUES,
            SET_VALUES,
            STATUS,
        ] {
            assert!(!mask.contains(CallState::Fatal));
        }
        assert_eq!(INSTANTIATED.names(), "instantiated");
        assert_eq!(Allowed::of(&[]).names(), "none");
    }
}
