//! The C types of the FMI 3.0 headers (`fmi3PlatformTypes.h`, `fmi3FunctionTypes.h`), written
//! out here rather than taken from `fmi-sys`, for the reasons given in the fmi2 layer's
//! `c_types`. `tests/fmi3_header_types.rs` checks every type, constant and exported function
//! signature against fmi-sys's bindings of the official headers.

use std::ffi::{c_char, c_uint, c_void};

/// `fmi3Instance`: the instance handle.
pub type fmi3Instance = *mut c_void;
/// `fmi3InstanceEnvironment`: the importer's pointer passed back to its callbacks.
pub type fmi3InstanceEnvironment = *mut c_void;
/// `fmi3FMUState`: a saved FMU state.
pub type fmi3FMUState = *mut c_void;
/// `fmi3ValueReference`.
pub type fmi3ValueReference = u32;
/// `fmi3Float32`.
pub type fmi3Float32 = f32;
/// `fmi3Float64`.
pub type fmi3Float64 = f64;
/// `fmi3Int8`.
pub type fmi3Int8 = i8;
/// `fmi3UInt8`.
pub type fmi3UInt8 = u8;
/// `fmi3Int16`.
pub type fmi3Int16 = i16;
/// `fmi3UInt16`.
pub type fmi3UInt16 = u16;
/// `fmi3Int32`.
pub type fmi3Int32 = i32;
/// `fmi3UInt32`.
pub type fmi3UInt32 = u32;
/// `fmi3Int64`.
pub type fmi3Int64 = i64;
/// `fmi3UInt64`.
pub type fmi3UInt64 = u64;
/// `fmi3Boolean`: C `bool`.
pub type fmi3Boolean = bool;
/// `fmi3Char`.
pub type fmi3Char = c_char;
/// `fmi3String`: a NUL-terminated string.
pub type fmi3String = *const fmi3Char;
/// `fmi3Byte`.
pub type fmi3Byte = u8;
/// `fmi3Binary`: a pointer to bytes.
pub type fmi3Binary = *const fmi3Byte;
/// `fmi3Clock`: C `bool`, true when the clock ticks.
pub type fmi3Clock = bool;

/// `fmi3Status` (a C enum).
pub type fmi3Status = c_uint;
/// `fmi3OK`.
pub const fmi3Status_fmi3OK: fmi3Status = 0;
/// `fmi3Warning`.
pub const fmi3Status_fmi3Warning: fmi3Status = 1;
/// `fmi3Discard`.
pub const fmi3Status_fmi3Discard: fmi3Status = 2;
/// `fmi3Error`.
pub const fmi3Status_fmi3Error: fmi3Status = 3;
/// `fmi3Fatal`.
pub const fmi3Status_fmi3Fatal: fmi3Status = 4;

/// `fmi3DependencyKind` (a C enum).
pub type fmi3DependencyKind = c_uint;
/// `fmi3Independent`.
pub const fmi3DependencyKind_fmi3Independent: fmi3DependencyKind = 0;
/// `fmi3Constant`.
pub const fmi3DependencyKind_fmi3Constant: fmi3DependencyKind = 1;
/// `fmi3Fixed`.
pub const fmi3DependencyKind_fmi3Fixed: fmi3DependencyKind = 2;
/// `fmi3Tunable`.
pub const fmi3DependencyKind_fmi3Tunable: fmi3DependencyKind = 3;
/// `fmi3Discrete`.
pub const fmi3DependencyKind_fmi3Discrete: fmi3DependencyKind = 4;
/// `fmi3Dependent`.
pub const fmi3DependencyKind_fmi3Dependent: fmi3DependencyKind = 5;

/// `fmi3IntervalQualifier` (a C enum).
pub type fmi3IntervalQualifier = c_uint;
/// `fmi3IntervalNotYetKnown`.
pub const fmi3IntervalQualifier_fmi3IntervalNotYetKnown: fmi3IntervalQualifier = 0;
/// `fmi3IntervalUnchanged`.
pub const fmi3IntervalQualifier_fmi3IntervalUnchanged: fmi3IntervalQualifier = 1;
/// `fmi3IntervalChanged`.
pub const fmi3IntervalQualifier_fmi3IntervalChanged: fmi3IntervalQualifier = 2;

/// `fmi3LogMessageCallback`: the importer's logger (not variadic in FMI 3.0).
pub type fmi3LogMessageCallback = Option<
    unsafe extern "C" fn(
        instanceEnvironment: fmi3InstanceEnvironment,
        status: fmi3Status,
        category: fmi3String,
        message: fmi3String,
    ),
>;
/// `fmi3ClockUpdateCallback` (scheduled execution).
pub type fmi3ClockUpdateCallback =
    Option<unsafe extern "C" fn(instanceEnvironment: fmi3InstanceEnvironment)>;
/// `fmi3IntermediateUpdateCallback` (co-simulation; never called here).
pub type fmi3IntermediateUpdateCallback = Option<
    unsafe extern "C" fn(
        instanceEnvironment: fmi3InstanceEnvironment,
        intermediateUpdateTime: fmi3Float64,
        intermediateVariableSetRequested: fmi3Boolean,
        intermediateVariableGetAllowed: fmi3Boolean,
        intermediateStepFinished: fmi3Boolean,
        canReturnEarly: fmi3Boolean,
        earlyReturnRequested: *mut fmi3Boolean,
        earlyReturnTime: *mut fmi3Float64,
    ),
>;
/// `fmi3LockPreemptionCallback` (scheduled execution).
pub type fmi3LockPreemptionCallback = Option<unsafe extern "C" fn()>;
/// `fmi3UnlockPreemptionCallback` (scheduled execution).
pub type fmi3UnlockPreemptionCallback = Option<unsafe extern "C" fn()>;
