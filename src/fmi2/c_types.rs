//! The C types of the FMI 2.0 headers (`fmi2TypesPlatform.h`, `fmi2FunctionTypes.h`), written
//! out here rather than taken from `fmi-sys`: that crate also exports a `#[no_mangle]`
//! `callback_log`, which would end up among the FMU's exported symbols, and its bindgen build
//! needs libclang for every cross target. `tests/fmi2_header_types.rs` checks every type and
//! every exported function signature against fmi-sys's bindings of the official headers.

use std::ffi::{c_char, c_int, c_uint, c_void};

/// `fmi2Component`: the instance handle.
pub type fmi2Component = *mut c_void;
/// `fmi2ComponentEnvironment`: the importer's pointer passed back to its callbacks.
pub type fmi2ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`: a saved FMU state.
pub type fmi2FMUstate = *mut c_void;
/// `fmi2ValueReference`.
pub type fmi2ValueReference = c_uint;
/// `fmi2Real`.
pub type fmi2Real = f64;
/// `fmi2Integer`.
pub type fmi2Integer = c_int;
/// `fmi2Boolean` (`fmi2True` = 1, `fmi2False` = 0).
pub type fmi2Boolean = c_int;
/// `fmi2Char`.
pub type fmi2Char = c_char;
/// `fmi2String`: a NUL-terminated string.
pub type fmi2String = *const fmi2Char;
/// `fmi2Byte`: an element of a serialized FMU state.
pub type fmi2Byte = c_char;

/// `fmi2Status` (a C enum).
pub type fmi2Status = c_uint;
/// `fmi2OK`.
pub const fmi2Status_fmi2OK: fmi2Status = 0;
/// `fmi2Warning`.
pub const fmi2Status_fmi2Warning: fmi2Status = 1;
/// `fmi2Discard`.
pub const fmi2Status_fmi2Discard: fmi2Status = 2;
/// `fmi2Error`.
pub const fmi2Status_fmi2Error: fmi2Status = 3;
/// `fmi2Fatal`.
pub const fmi2Status_fmi2Fatal: fmi2Status = 4;
/// `fmi2Pending`.
pub const fmi2Status_fmi2Pending: fmi2Status = 5;

/// `fmi2Type` (a C enum): model exchange or co-simulation.
pub type fmi2Type = c_uint;
/// `fmi2ModelExchange`.
pub const fmi2Type_fmi2ModelExchange: fmi2Type = 0;
/// `fmi2CoSimulation`.
pub const fmi2Type_fmi2CoSimulation: fmi2Type = 1;

/// `fmi2StatusKind` (a C enum): what `fmi2Get*Status` asks about.
pub type fmi2StatusKind = c_uint;
/// `fmi2DoStepStatus`.
pub const fmi2StatusKind_fmi2DoStepStatus: fmi2StatusKind = 0;
/// `fmi2PendingStatus`.
pub const fmi2StatusKind_fmi2PendingStatus: fmi2StatusKind = 1;
/// `fmi2LastSuccessfulTime`.
pub const fmi2StatusKind_fmi2LastSuccessfulTime: fmi2StatusKind = 2;
/// `fmi2Terminated`.
pub const fmi2StatusKind_fmi2Terminated: fmi2StatusKind = 3;

/// `fmi2CallbackLogger`: the importer's printf-style logger.
pub type fmi2CallbackLogger = Option<
    unsafe extern "C" fn(
        componentEnvironment: fmi2ComponentEnvironment,
        instanceName: fmi2String,
        status: fmi2Status,
        category: fmi2String,
        message: fmi2String,
        ...
    ),
>;
/// `fmi2CallbackAllocateMemory` (calloc-like).
pub type fmi2CallbackAllocateMemory =
    Option<unsafe extern "C" fn(nobj: usize, size: usize) -> *mut c_void>;
/// `fmi2CallbackFreeMemory`.
pub type fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(obj: *mut c_void)>;
/// `fmi2StepFinished`: completion callback of an asynchronous `fmi2DoStep`.
pub type fmi2StepFinished = Option<
    unsafe extern "C" fn(componentEnvironment: fmi2ComponentEnvironment, status: fmi2Status),
>;

/// `fmi2CallbackFunctions`: the callbacks passed to `fmi2Instantiate`.
#[repr(C)]
#[derive(Debug, Copy, Clone)]
pub struct fmi2CallbackFunctions {
    /// Logger (may be NULL).
    pub logger: fmi2CallbackLogger,
    /// Memory allocation (unused: canNotUseMemoryManagementFunctions).
    pub allocateMemory: fmi2CallbackAllocateMemory,
    /// Memory release (unused).
    pub freeMemory: fmi2CallbackFreeMemory,
    /// Asynchronous step completion (unused: no asynchronous steps).
    pub stepFinished: fmi2StepFinished,
    /// Passed back to `logger`.
    pub componentEnvironment: fmi2ComponentEnvironment,
}
