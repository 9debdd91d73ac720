//! The hand-written FMI 3.0 C types of `corobot_safety::fmi3` and the signatures of the exported
//! functions agree with fmi-sys's bindgen bindings of the official headers (the oracle): every
//! function of `fmi3Functions.h` exists under its name and coerces to the header's
//! function-pointer type, and every type and enum constant is the header's.

use std::ffi::CStr;
use std::marker::PhantomData;

use corobot_safety::fmi3 as ours;
use fmi_sys::fmi3 as h;

/// Compile-time check: each exported function has exactly the header's signature.
const _: () = {
    use ours::*;
    let _: h::fmi3GetVersionTYPE = Some(fmi3GetVersion);
    let _: h::fmi3SetDebugLoggingTYPE = Some(fmi3SetDebugLogging);
    let _: h::fmi3InstantiateModelExchangeTYPE = Some(fmi3InstantiateModelExchange);
    let _: h::fmi3InstantiateCoSimulationTYPE = Some(fmi3InstantiateCoSimulation);
    let _: h::fmi3InstantiateScheduledExecutionTYPE = Some(fmi3InstantiateScheduledExecution);
    let _: h::fmi3FreeInstanceTYPE = Some(fmi3FreeInstance);
    let _: h::fmi3EnterInitializationModeTYPE = Some(fmi3EnterInitializationMode);
    let _: h::fmi3ExitInitializationModeTYPE = Some(fmi3ExitInitializationMode);
    let _: h::fmi3EnterEventModeTYPE = Some(fmi3EnterEventMode);
    let _: h::fmi3TerminateTYPE = Some(fmi3Terminate);
    let _: h::fmi3ResetTYPE = Some(fmi3Reset);
    let _: h::fmi3GetFloat32TYPE = Some(fmi3GetFloat32);
    let _: h::fmi3GetFloat64TYPE = Some(fmi3GetFloat64);
    let _: h::fmi3GetInt8TYPE = Some(fmi3GetInt8);
    let _: h::fmi3GetUInt8TYPE = Some(fmi3GetUInt8);
    let _: h::fmi3GetInt16TYPE = Some(fmi3GetInt16);
    let _: h::fmi3GetUInt16TYPE = Some(fmi3GetUInt16);
    let _: h::fmi3GetInt32TYPE = Some(fmi3GetInt32);
    let _: h::fmi3GetUInt32TYPE = Some(fmi3GetUInt32);
    let _: h::fmi3GetInt64TYPE = Some(fmi3GetInt64);
    let _: h::fmi3GetUInt64TYPE = Some(fmi3GetUInt64);
    let _: h::fmi3GetBooleanTYPE = Some(fmi3GetBoolean);
    let _: h::fmi3GetStringTYPE = Some(fmi3GetString);
    let _: h::fmi3GetBinaryTYPE = Some(fmi3GetBinary);
    let _: h::fmi3GetClockTYPE = Some(fmi3GetClock);
    let _: h::fmi3SetFloat32TYPE = Some(fmi3SetFloat32);
    let _: h::fmi3SetFloat64TYPE = Some(fmi3SetFloat64);
    let _: h::fmi3SetInt8TYPE = Some(fmi3SetInt8);
    let _: h::fmi3SetUInt8TYPE = Some(fmi3SetUInt8);
    let _: h::fmi3SetInt16TYPE = Some(fmi3SetInt16);
    let _: h::fmi3SetUInt16TYPE = Some(fmi3SetUInt16);
    let _: h::fmi3SetInt32TYPE = Some(fmi3SetInt32);
    let _: h::fmi3SetUInt32TYPE = Some(fmi3SetUInt32);
    let _: h::fmi3SetInt64TYPE = Some(fmi3SetInt64);
    let _: h::fmi3SetUInt64TYPE = Some(fmi3SetUInt64);
    let _: h::fmi3SetBooleanTYPE = Some(fmi3SetBoolean);
    let _: h::fmi3SetStringTYPE = Some(fmi3SetString);
    let _: h::fmi3SetBinaryTYPE = Some(fmi3SetBinary);
    let _: h::fmi3SetClockTYPE = Some(fmi3SetClock);
    let _: h::fmi3GetNumberOfVariableDependenciesTYPE = Some(fmi3GetNumberOfVariableDependencies);
    let _: h::fmi3GetVariableDependenciesTYPE = Some(fmi3GetVariableDependencies);
    let _: h::fmi3GetFMUStateTYPE = Some(fmi3GetFMUState);
    let _: h::fmi3SetFMUStateTYPE = Some(fmi3SetFMUState);
    let _: h::fmi3FreeFMUStateTYPE = Some(fmi3FreeFMUState);
    let _: h::fmi3SerializedFMUStateSizeTYPE = Some(fmi3SerializedFMUStateSize);
    let _: h::fmi3SerializeFMUStateTYPE = Some(fmi3SerializeFMUState);
    let _: h::fmi3DeserializeFMUStateTYPE = Some(fmi3DeserializeFMUState);
    let _: h::fmi3GetDirectionalDerivativeTYPE = Some(fmi3GetDirectionalDerivative);
    let _: h::fmi3GetAdjointDerivativeTYPE = Some(fmi3GetAdjointDerivative);
    let _: h::fmi3EnterConfigurationModeTYPE = Some(fmi3EnterConfigurationMode);
    let _: h::fmi3ExitConfigurationModeTYPE = Some(fmi3ExitConfigurationMode);
    let _: h::fmi3GetIntervalDecimalTYPE = Some(fmi3GetIntervalDecimal);
    let _: h::fmi3GetIntervalFractionTYPE = Some(fmi3GetIntervalFraction);
    let _: h::fmi3GetShiftDecimalTYPE = Some(fmi3GetShiftDecimal);
    let _: h::fmi3GetShiftFractionTYPE = Some(fmi3GetShiftFraction);
    let _: h::fmi3SetIntervalDecimalTYPE = Some(fmi3SetIntervalDecimal);
    let _: h::fmi3SetIntervalFractionTYPE = Some(fmi3SetIntervalFraction);
    let _: h::fmi3SetShiftDecimalTYPE = Some(fmi3SetShiftDecimal);
    let _: h::fmi3SetShiftFractionTYPE = Some(fmi3SetShiftFraction);
    let _: h::fmi3EvaluateDiscreteStatesTYPE = Some(fmi3EvaluateDiscreteStates);
    let _: h::fmi3UpdateDiscreteStatesTYPE = Some(fmi3UpdateDiscreteStates);
    let _: h::fmi3EnterContinuousTimeModeTYPE = Some(fmi3EnterContinuousTimeMode);
    let _: h::fmi3CompletedIntegratorStepTYPE = Some(fmi3CompletedIntegratorStep);
    let _: h::fmi3SetTimeTYPE = Some(fmi3SetTime);
    let _: h::fmi3SetContinuousStatesTYPE = Some(fmi3SetContinuousStates);
    let _: h::fmi3GetContinuousStateDerivativesTYPE = Some(fmi3GetContinuousStateDerivatives);
    let _: h::fmi3GetEventIndicatorsTYPE = Some(fmi3GetEventIndicators);
    let _: h::fmi3GetContinuousStatesTYPE = Some(fmi3GetContinuousStates);
    let _: h::fmi3GetNominalsOfContinuousStatesTYPE = Some(fmi3GetNominalsOfContinuousStates);
    let _: h::fmi3GetNumberOfEventIndicatorsTYPE = Some(fmi3GetNumberOfEventIndicators);
    let _: h::fmi3GetNumberOfContinuousStatesTYPE = Some(fmi3GetNumberOfContinuousStates);
    let _: h::fmi3EnterStepModeTYPE = Some(fmi3EnterStepMode);
    let _: h::fmi3GetOutputDerivativesTYPE = Some(fmi3GetOutputDerivatives);
    let _: h::fmi3DoStepTYPE = Some(fmi3DoStep);
    let _: h::fmi3ActivateModelPartitionTYPE = Some(fmi3ActivateModelPartition);
};

/// The same type, not just the same size: this only compiles if both are one type.
fn same_type<T>(_: PhantomData<T>, _: PhantomData<T>) {}

#[test]
fn scalar_types_and_enum_values_are_the_headers() {
    same_type(
        PhantomData::<ours::fmi3Instance>,
        PhantomData::<h::fmi3Instance>,
    );
    same_type(
        PhantomData::<ours::fmi3InstanceEnvironment>,
        PhantomData::<h::fmi3InstanceEnvironment>,
    );
    same_type(
        PhantomData::<ours::fmi3FMUState>,
        PhantomData::<h::fmi3FMUState>,
    );
    same_type(
        PhantomData::<ours::fmi3ValueReference>,
        PhantomData::<h::fmi3ValueReference>,
    );
    same_type(
        PhantomData::<ours::fmi3Float32>,
        PhantomData::<h::fmi3Float32>,
    );
    same_type(
        PhantomData::<ours::fmi3Float64>,
        PhantomData::<h::fmi3Float64>,
    );
    same_type(PhantomData::<ours::fmi3Int8>, PhantomData::<h::fmi3Int8>);
    same_type(PhantomData::<ours::fmi3UInt8>, PhantomData::<h::fmi3UInt8>);
    same_type(PhantomData::<ours::fmi3Int16>, PhantomData::<h::fmi3Int16>);
    same_type(
        PhantomData::<ours::fmi3UInt16>,
        PhantomData::<h::fmi3UInt16>,
    );
    same_type(PhantomData::<ours::fmi3Int32>, PhantomData::<h::fmi3Int32>);
    same_type(
        PhantomData::<ours::fmi3UInt32>,
        PhantomData::<h::fmi3UInt32>,
    );
    same_type(PhantomData::<ours::fmi3Int64>, PhantomData::<h::fmi3Int64>);
    same_type(
        PhantomData::<ours::fmi3UInt64>,
        PhantomData::<h::fmi3UInt64>,
    );
    same_type(
        PhantomData::<ours::fmi3Boolean>,
        PhantomData::<h::fmi3Boolean>,
    );
    same_type(PhantomData::<ours::fmi3Char>, PhantomData::<h::fmi3Char>);
    same_type(
        PhantomData::<ours::fmi3String>,
        PhantomData::<h::fmi3String>,
    );
    same_type(PhantomData::<ours::fmi3Byte>, PhantomData::<h::fmi3Byte>);
    same_type(
        PhantomData::<ours::fmi3Binary>,
        PhantomData::<h::fmi3Binary>,
    );
    same_type(PhantomData::<ours::fmi3Clock>, PhantomData::<h::fmi3Clock>);
    same_type(
        PhantomData::<ours::fmi3Status>,
        PhantomData::<h::fmi3Status>,
    );
    same_type(
        PhantomData::<ours::fmi3DependencyKind>,
        PhantomData::<h::fmi3DependencyKind>,
    );
    same_type(
        PhantomData::<ours::fmi3IntervalQualifier>,
        PhantomData::<h::fmi3IntervalQualifier>,
    );
    same_type(
        PhantomData::<ours::fmi3LogMessageCallback>,
        PhantomData::<h::fmi3LogMessageCallback>,
    );
    same_type(
        PhantomData::<ours::fmi3ClockUpdateCallback>,
        PhantomData::<h::fmi3ClockUpdateCallback>,
    );
    same_type(
        PhantomData::<ours::fmi3IntermediateUpdateCallback>,
        PhantomData::<h::fmi3IntermediateUpdateCallback>,
    );
    same_type(
        PhantomData::<ours::fmi3LockPreemptionCallback>,
        PhantomData::<h::fmi3LockPreemptionCallback>,
    );
    same_type(
        PhantomData::<ours::fmi3UnlockPreemptionCallback>,
        PhantomData::<h::fmi3UnlockPreemptionCallback>,
    );
    assert_eq!(
        ours::fmi3Status_fmi3OK,
        h::fmi3Status_fmi3OK,
        "fmi3Status_fmi3OK"
    );
    assert_eq!(
        ours::fmi3Status_fmi3Warning,
        h::fmi3Status_fmi3Warning,
        "fmi3Status_fmi3Warning"
    );
    assert_eq!(
        ours::fmi3Status_fmi3Discard,
        h::fmi3Status_fmi3Discard,
        "fmi3Status_fmi3Discard"
    );
    assert_eq!(
        ours::fmi3Status_fmi3Error,
        h::fmi3Status_fmi3Error,
        "fmi3Status_fmi3Error"
    );
    assert_eq!(
        ours::fmi3Status_fmi3Fatal,
        h::fmi3Status_fmi3Fatal,
        "fmi3Status_fmi3Fatal"
    );
    assert_eq!(
        ours::fmi3DependencyKind_fmi3Independent,
        h::fmi3DependencyKind_fmi3Independent,
        "fmi3DependencyKind_fmi3Independent"
    );
    assert_eq!(
        ours::fmi3DependencyKind_fmi3Constant,
        h::fmi3DependencyKind_fmi3Constant,
        "fmi3DependencyKind_fmi3Constant"
    );
    assert_eq!(
        ours::fmi3DependencyKind_fmi3Fixed,
        h::fmi3DependencyKind_fmi3Fixed,
        "fmi3DependencyKind_fmi3Fixed"
    );
    assert_eq!(
        ours::fmi3DependencyKind_fmi3Tunable,
        h::fmi3DependencyKind_fmi3Tunable,
        "fmi3DependencyKind_fmi3Tunable"
    );
    assert_eq!(
        ours::fmi3DependencyKind_fmi3Discrete,
        h::fmi3DependencyKind_fmi3Discrete,
        "fmi3DependencyKind_fmi3Discrete"
    );
    assert_eq!(
        ours::fmi3DependencyKind_fmi3Dependent,
        h::fmi3DependencyKind_fmi3Dependent,
        "fmi3DependencyKind_fmi3Dependent"
    );
    assert_eq!(
        ours::fmi3IntervalQualifier_fmi3IntervalNotYetKnown,
        h::fmi3IntervalQualifier_fmi3IntervalNotYetKnown,
        "fmi3IntervalQualifier_fmi3IntervalNotYetKnown"
    );
    assert_eq!(
        ours::fmi3IntervalQualifier_fmi3IntervalUnchanged,
        h::fmi3IntervalQualifier_fmi3IntervalUnchanged,
        "fmi3IntervalQualifier_fmi3IntervalUnchanged"
    );
    assert_eq!(
        ours::fmi3IntervalQualifier_fmi3IntervalChanged,
        h::fmi3IntervalQualifier_fmi3IntervalChanged,
        "fmi3IntervalQualifier_fmi3IntervalChanged"
    );
}

#[test]
fn the_version_is_the_headers() {
    let ours = unsafe { CStr::from_ptr(ours::fmi3GetVersion()) };
    assert_eq!(ours.to_bytes_with_nul(), h::fmi3Version);
}
