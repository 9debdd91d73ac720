//! The exported FMI 3.0 FMU-state functions, and every function this co-simulation FMU does
//! not support (model exchange, scheduled execution, derivatives, clock properties it does not
//! have), which answer fmi3Error with the reason logged. Safety contract: see
//! [`super::exports`].

use super::c_types::{
    fmi3Boolean, fmi3Byte, fmi3DependencyKind, fmi3FMUState, fmi3Float64, fmi3Int32,
    fmi3IntervalQualifier, fmi3UInt64, fmi3ValueReference,
};

use super::slices::{input, out_value, output, update_out};
use crate::fmi_common::status::{CallResult, Failure, Status};

guarded_exports! {
    /// Save the instance state into `*fmu_state` (a new handle if it is NULL, else
    /// overwritten).
    pub unsafe extern "C" fn fmi3GetFMUState(fmu_state: *mut fmi3FMUState) in ALIVE => |inst| {
        update_out(fmu_state, "FMUState", |existing| inst.get_fmu_state(existing))
    };
    /// Restore a state saved by this instance.
    pub unsafe extern "C" fn fmi3SetFMUState(fmu_state: fmi3FMUState) in ALIVE => |inst| {
        if fmu_state.is_null() {
            return Err(Failure::error("FMUState is NULL"));
        }
        inst.set_fmu_state(fmu_state)
    };
    /// Free a state and set `*fmu_state` to NULL; a NULL state is ignored, an unknown one
    /// refused.
    pub unsafe extern "C" fn fmi3FreeFMUState(fmu_state: *mut fmi3FMUState) in ALIVE => |inst| {
        let Some(slot) = fmu_state.as_mut() else {
            return Ok(Status::Ok);
        };
        if slot.is_null() {
            return Ok(Status::Ok);
        }
        inst.free_fmu_state(*slot)?;
        *slot = std::ptr::null_mut();
        Ok(Status::Ok)
    };
    /// Size in bytes of the serialized form of a state.
    pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
        fmu_state: fmi3FMUState,
        size: *mut usize,
    ) in ALIVE => |inst| {
        let slot = out_value(size, "size")?;
        *slot = inst.serialized_size(fmu_state)?;
        Ok(Status::Ok)
    };
    /// Copy a state into a byte buffer of at least `fmi3SerializedFMUStateSize` bytes.
    pub unsafe extern "C" fn fmi3SerializeFMUState(
        fmu_state: fmi3FMUState,
        serialized_state: *mut fmi3Byte,
        size: usize,
    ) in ALIVE => |inst| {
        inst.serialize(fmu_state, output(serialized_state, size, "serializedState[]")?)
    };
    /// Rebuild a state from bytes (magic, format version and instantiation token checked).
    pub unsafe extern "C" fn fmi3DeserializeFMUState(
        serialized_state: *const fmi3Byte,
        size: usize,
        fmu_state: *mut fmi3FMUState,
    ) in ALIVE => |inst| {
        let bytes = input(serialized_state, size, "serializedState[]")?;
        update_out(fmu_state, "FMUState", |existing| inst.deserialize(bytes, existing))
    };
}

fn not_supported(why: &str) -> CallResult {
    Err(Failure::error(format!("not supported: {why}")))
}

const NO_DEPENDENCIES: &str =
    "the dependencies are the ones the modelDescription.xml declares in <ModelStructure>";
const NO_DERIVATIVES: &str = "this FMU declares providesDirectionalDerivatives and \
                              providesAdjointDerivatives false";
const CO_SIMULATION_ONLY: &str = "this FMU implements co-simulation only";
const DECIMAL_CLOCKS: &str =
    "the clocks' intervals are fixed and given as decimals (fmi3GetIntervalDecimal)";

guarded_exports! {
    /// Not supported: the modelDescription declares the dependencies.
    pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
        _vr: fmi3ValueReference,
        _n_dependencies: *mut usize,
    ) in ALIVE => |_| not_supported(NO_DEPENDENCIES);
    /// Not supported: the modelDescription declares the dependencies.
    pub unsafe extern "C" fn fmi3GetVariableDependencies(
        _dependent: fmi3ValueReference,
        _element_indices_of_dependent: *mut usize,
        _independents: *mut fmi3ValueReference,
        _element_indices_of_independents: *mut usize,
        _dependency_kinds: *mut fmi3DependencyKind,
        _n_dependencies: usize,
    ) in ALIVE => |_| not_supported(NO_DEPENDENCIES);
    /// Not supported (no directional derivatives).
    pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
        _unknowns: *const fmi3ValueReference,
        _n_unknowns: usize,
        _knowns: *const fmi3ValueReference,
        _n_knowns: usize,
        _seed: *const fmi3Float64,
        _n_seed: usize,
        _sensitivity: *mut fmi3Float64,
        _n_sensitivity: usize,
    ) in DERIVATIVES => |_| not_supported(NO_DERIVATIVES);
    /// Not supported (no adjoint derivatives).
    pub unsafe extern "C" fn fmi3GetAdjointDerivative(
        _unknowns: *const fmi3ValueReference,
        _n_unknowns: usize,
        _knowns: *const fmi3ValueReference,
        _n_knowns: usize,
        _seed: *const fmi3Float64,
        _n_seed: usize,
        _sensitivity: *mut fmi3Float64,
        _n_sensitivity: usize,
    ) in DERIVATIVES => |_| not_supported(NO_DERIVATIVES);
    /// Not supported (`maxOutputDerivativeOrder` 0).
    pub unsafe extern "C" fn fmi3GetOutputDerivatives(
        _vr: *const fmi3ValueReference,
        _n_vr: usize,
        _orders: *const fmi3Int32,
        _values: *mut fmi3Float64,
        _n_values: usize,
    ) in OUTPUT_DERIVATIVES => |_| not_supported("this FMU declares maxOutputDerivativeOrder 0");
    /// Not supported: intervals are decimals.
    pub unsafe extern "C" fn fmi3GetIntervalFraction(
        _vr: *const fmi3ValueReference,
        _n_vr: usize,
        _counters: *mut fmi3UInt64,
        _resolutions: *mut fmi3UInt64,
        _qualifiers: *mut fmi3IntervalQualifier,
    ) in ALIVE => |_| not_supported(DECIMAL_CLOCKS);
    /// Not supported: shifts are decimals (0).
    pub unsafe extern "C" fn fmi3GetShiftFraction(
        _vr: *const fmi3ValueReference,
        _n_vr: usize,
        _counters: *mut fmi3UInt64,
        _resolutions: *mut fmi3UInt64,
    ) in ALIVE => |_| not_supported(DECIMAL_CLOCKS);
    /// Not supported: the intervals are fixed.
    pub unsafe extern "C" fn fmi3SetIntervalDecimal(
        _vr: *const fmi3ValueReference,
        _n_vr: usize,
        _intervals: *const fmi3Float64,
    ) in ALIVE => |_| not_supported(DECIMAL_CLOCKS);
    /// Not supported: the intervals are fixed.
    pub unsafe extern "C" fn fmi3SetIntervalFraction(
        _vr: *const fmi3ValueReference,
        _n_vr: usize,
        _counters: *const fmi3UInt64,
        _resolutions: *const fmi3UInt64,
    ) in ALIVE => |_| not_supported(DECIMAL_CLOCKS);
    /// Not supported: the shifts are fixed.
    pub unsafe extern "C" fn fmi3SetShiftDecimal(
        _vr: *const fmi3ValueReference,
        _n_vr: usize,
        _shifts: *const fmi3Float64,
    ) in ALIVE => |_| not_supported(DECIMAL_CLOCKS);
    /// Not supported: the shifts are fixed.
    pub unsafe extern "C" fn fmi3SetShiftFraction(
        _vr: *const fmi3ValueReference,
        _n_vr: usize,
        _counters: *const fmi3UInt64,
        _resolutions: *const fmi3UInt64,
    ) in ALIVE => |_| not_supported(DECIMAL_CLOCKS);
    /// Not supported (model exchange).
    pub unsafe extern "C" fn fmi3EvaluateDiscreteStates() in ALIVE
        => |_| not_supported(CO_SIMULATION_ONLY);
    /// Not supported (model exchange).
    pub unsafe extern "C" fn fmi3EnterContinuousTimeMode() in ALIVE
        => |_| not_supported(CO_SIMULATION_ONLY);
    /// Not supported (model exchange).
    pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
        _no_set_fmu_state_prior_to_current_point: fmi3Boolean,
        _enter_event_mode: *mut fmi3Boolean,
        _terminate_simulation: *mut fmi3Boolean,
    ) in ALIVE => |_| not_supported(CO_SIMULATION_ONLY);
    /// Not supported (model exchange).
    pub unsafe extern "C" fn fmi3SetTime(_time: fmi3Float64) in ALIVE
        => |_| not_supported(CO_SIMULATION_ONLY);
    /// Not supported (model exchange).
    pub unsafe extern "C" fn fmi3SetContinuousStates(
        _states: *const fmi3Float64,
        _n: usize,
    ) in ALIVE => |_| not_supported(CO_SIMULATION_ONLY);
    /// Not supported (model exchange).
    pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
        _derivatives: *mut fmi3Float64,
        _n: usize,
    ) in ALIVE => |_| not_supported(CO_SIMULATION_ONLY);
    /// Not supported (model exchange).
    pub unsafe extern "C" fn fmi3GetEventIndicators(
        _indicators: *mut fmi3Float64,
        _n: usize,
    ) in ALIVE => |_| not_supported(CO_SIMULATION_ONLY);
    /// Not supported (model exchange).
    pub unsafe extern "C" fn fmi3GetContinuousStates(
        _states: *mut fmi3Float64,
        _n: usize,
    ) in ALIVE => |_| not_supported(CO_SIMULATION_ONLY);
    /// Not supported (model exchange).
    pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
        _nominals: *mut fmi3Float64,
        _n: usize,
    ) in ALIVE => |_| not_supported(CO_SIMULATION_ONLY);
    /// Not supported (model exchange).
    pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(_n: *mut usize) in ALIVE
        => |_| not_supported(CO_SIMULATION_ONLY);
    /// Not supported (model exchange).
    pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(_n: *mut usize) in ALIVE
        => |_| not_supported(CO_SIMULATION_ONLY);
    /// Not supported (scheduled execution).
    pub unsafe extern "C" fn fmi3ActivateModelPartition(
        _clock_reference: fmi3ValueReference,
        _activation_time: fmi3Float64,
    ) in ALIVE => |_| not_supported(CO_SIMULATION_ONLY);
}
