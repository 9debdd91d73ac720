//! The hand-written FMI 2.0 C types of `corobot_safety::fmi2` and the signatures of the exported
//! functions agree with fmi-sys's bindgen bindings of the official headers (the oracle): every
//! function coerces to the header's function-pointer type, and the callback struct has the
//! header's layout and field types.

use std::marker::PhantomData;
use std::mem::{align_of, offset_of, size_of};

use corobot_safety::fmi2 as ours;
use fmi_sys::fmi2 as h;

/// Compile-time check: each exported function has exactly the header's signature. Only
/// fmi2Instantiate is left out: it takes our `fmi2CallbackFunctions`, a distinct Rust type of
/// the same layout, checked below.
const _: () = {
    use ours::*;
    let _: h::fmi2GetTypesPlatformTYPE = Some(fmi2GetTypesPlatform);
    let _: h::fmi2GetVersionTYPE = Some(fmi2GetVersion);
    let _: h::fmi2SetDebugLoggingTYPE = Some(fmi2SetDebugLogging);
    let _: h::fmi2FreeInstanceTYPE = Some(fmi2FreeInstance);
    let _: h::fmi2SetupExperimentTYPE = Some(fmi2SetupExperiment);
    let _: h::fmi2EnterInitializationModeTYPE = Some(fmi2EnterInitializationMode);
    let _: h::fmi2ExitInitializationModeTYPE = Some(fmi2ExitInitializationMode);
    let _: h::fmi2TerminateTYPE = Some(fmi2Terminate);
    let _: h::fmi2ResetTYPE = Some(fmi2Reset);
    let _: h::fmi2GetRealTYPE = Some(fmi2GetReal);
    let _: h::fmi2GetIntegerTYPE = Some(fmi2GetInteger);
    let _: h::fmi2GetBooleanTYPE = Some(fmi2GetBoolean);
    let _: h::fmi2GetStringTYPE = Some(fmi2GetString);
    let _: h::fmi2SetRealTYPE = Some(fmi2SetReal);
    let _: h::fmi2SetIntegerTYPE = Some(fmi2SetInteger);
    let _: h::fmi2SetBooleanTYPE = Some(fmi2SetBoolean);
    let _: h::fmi2SetStringTYPE = Some(fmi2SetString);
    let _: h::fmi2GetFMUstateTYPE = Some(fmi2GetFMUstate);
    let _: h::fmi2SetFMUstateTYPE = Some(fmi2SetFMUstate);
    let _: h::fmi2FreeFMUstateTYPE = Some(fmi2FreeFMUstate);
    let _: h::fmi2SerializedFMUstateSizeTYPE = Some(fmi2SerializedFMUstateSize);
    let _: h::fmi2SerializeFMUstateTYPE = Some(fmi2SerializeFMUstate);
    let _: h::fmi2DeSerializeFMUstateTYPE = Some(fmi2DeSerializeFMUstate);
    let _: h::fmi2GetDirectionalDerivativeTYPE = Some(fmi2GetDirectionalDerivative);
    let _: h::fmi2SetRealInputDerivativesTYPE = Some(fmi2SetRealInputDerivatives);
    let _: h::fmi2GetRealOutputDerivativesTYPE = Some(fmi2GetRealOutputDerivatives);
    let _: h::fmi2DoStepTYPE = Some(fmi2DoStep);
    let _: h::fmi2CancelStepTYPE = Some(fmi2CancelStep);
    let _: h::fmi2GetStatusTYPE = Some(fmi2GetStatus);
    let _: h::fmi2GetRealStatusTYPE = Some(fmi2GetRealStatus);
    let _: h::fmi2GetIntegerStatusTYPE = Some(fmi2GetIntegerStatus);
    let _: h::fmi2GetBooleanStatusTYPE = Some(fmi2GetBooleanStatus);
    let _: h::fmi2GetStringStatusTYPE = Some(fmi2GetStringStatus);
};

/// The same type, not just the same size: this only compiles if both are one type.
fn same_type<T>(_: PhantomData<T>, _: PhantomData<T>) {}

/// [`same_type`] of each named type of ours and the header's.
macro_rules! same_types {
    ($($name:ident),*) => {
        $(same_type(PhantomData::<ours::$name>, PhantomData::<h::$name>);)*
    };
}

/// Each named constant has the header's value.
macro_rules! same_values {
    ($($name:ident),+) => {
        $(assert_eq!(ours::$name, h::$name, stringify!($name));)+
    };
}

/// The function type of fmi2Instantiate with `$callbacks` as its callback-functions struct.
macro_rules! instantiate_with {
    ($callbacks:ty) => {
        unsafe extern "C" fn(
            h::fmi2String,
            h::fmi2Type,
            h::fmi2String,
            h::fmi2String,
            *const $callbacks,
            h::fmi2Boolean,
            h::fmi2Boolean,
        ) -> h::fmi2Component
    };
}

#[test]
fn scalar_types_and_enum_values_are_the_headers() {
    same_types!(
        fmi2Component,
        fmi2ComponentEnvironment,
        fmi2FMUstate,
        fmi2ValueReference,
        fmi2Real,
        fmi2Integer,
        fmi2Boolean,
        fmi2Char,
        fmi2String,
        fmi2Byte,
        fmi2Status,
        fmi2Type,
        fmi2StatusKind,
        fmi2CallbackLogger,
        fmi2CallbackAllocateMemory,
        fmi2CallbackFreeMemory,
        fmi2StepFinished
    );
    same_values!(
        fmi2Status_fmi2OK,
        fmi2Status_fmi2Warning,
        fmi2Status_fmi2Discard,
        fmi2Status_fmi2Error,
        fmi2Status_fmi2Fatal,
        fmi2Status_fmi2Pending,
        fmi2Type_fmi2ModelExchange,
        fmi2Type_fmi2CoSimulation,
        fmi2StatusKind_fmi2DoStepStatus,
        fmi2StatusKind_fmi2PendingStatus,
        fmi2StatusKind_fmi2LastSuccessfulTime,
        fmi2StatusKind_fmi2Terminated
    );
}

#[test]
fn callback_struct_has_the_header_layout() {
    type Ours = ours::fmi2CallbackFunctions;
    type Header = h::fmi2CallbackFunctions;
    assert_eq!(size_of::<Ours>(), size_of::<Header>());
    assert_eq!(align_of::<Ours>(), align_of::<Header>());
    assert_eq!(offset_of!(Ours, logger), offset_of!(Header, logger));
    assert_eq!(
        offset_of!(Ours, allocateMemory),
        offset_of!(Header, allocateMemory)
    );
    assert_eq!(offset_of!(Ours, freeMemory), offset_of!(Header, freeMemory));
    assert_eq!(
        offset_of!(Ours, stepFinished),
        offset_of!(Header, stepFinished)
    );
    assert_eq!(
        offset_of!(Ours, componentEnvironment),
        offset_of!(Header, componentEnvironment)
    );
    // fmi2Instantiate's signature with the header's struct substituted for ours.
    let _: instantiate_with!(Ours) = ours::fmi2Instantiate;
    let header: h::fmi2InstantiateTYPE = None;
    let _: Option<instantiate_with!(Header)> = header;
}
