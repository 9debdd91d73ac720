//! The exported FMI 2.0 functions (common and co-simulation). Each one turns its pointers into
//! slices, checks them (NULL with a non-zero count is fmi2Error, NULL with zero is fine) and
//! runs the instance method through [`guarded`], the one guard.
//!
//! Safety contract of every function, from the FMI 2.0 standard: `c` is NULL or a live instance
//! from `fmi2Instantiate`, not used concurrently from another thread; arrays hold at least the
//! given number of properly aligned elements; strings are NUL-terminated.

use std::ffi::{c_char, CStr};

use super::c_types::{
    fmi2Boolean, fmi2Byte, fmi2CallbackFunctions, fmi2Component, fmi2FMUstate, fmi2Integer,
    fmi2Real, fmi2Status, fmi2StatusKind, fmi2StatusKind_fmi2DoStepStatus,
    fmi2StatusKind_fmi2LastSuccessfulTime, fmi2StatusKind_fmi2PendingStatus,
    fmi2StatusKind_fmi2Terminated, fmi2String, fmi2Type, fmi2ValueReference,
};

use super::call_state as allowed;
use super::guard::guarded;
use super::instance::Instance;
use super::instantiate::{instantiate, logger_for, InstantiateRequest};
use super::logging::c_string_arg;
use crate::fmi_common::panic::{catch_panic, install_panic_hook};
use crate::fmi_common::status::{CallResult, Failure, Status};

/// The slice behind an input array; empty for a zero count whatever the pointer.
///
/// # Safety
/// A non-NULL `ptr` must point to `n` valid, aligned elements for the call.
unsafe fn input<'a, T>(ptr: *const T, n: usize, what: &str) -> Result<&'a [T], Failure> {
    if n == 0 {
        return Ok(&[]);
    }
    check_array(ptr.is_null(), n, size_of::<T>(), what)?;
    // SAFETY: non-NULL, and the importer guarantees `n` elements (FMI contract).
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// The slice behind an output array; empty for a zero count whatever the pointer.
///
/// # Safety
/// A non-NULL `ptr` must point to `n` writable, aligned elements for the call.
unsafe fn output<'a, T>(ptr: *mut T, n: usize, what: &str) -> Result<&'a mut [T], Failure> {
    if n == 0 {
        return Ok(&mut []);
    }
    check_array(ptr.is_null(), n, size_of::<T>(), what)?;
    // SAFETY: non-NULL, and the importer guarantees `n` writable elements (FMI contract).
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

fn check_array(is_null: bool, n: usize, size: usize, what: &str) -> Result<(), Failure> {
    if is_null {
        return Err(Failure::error(format!(
            "{what} is NULL but its length is {n}"
        )));
    }
    if n > isize::MAX as usize / size.max(1) {
        return Err(Failure::error(format!(
            "{what} length {n} is impossibly large"
        )));
    }
    Ok(())
}

/// A single value the function writes through a pointer.
///
/// # Safety
/// A non-NULL `ptr` must be valid for writes of one `T`.
unsafe fn out_value<'a, T>(ptr: *mut T, what: &str) -> Result<&'a mut T, Failure> {
    // SAFETY: forwarded from the caller's contract.
    unsafe { ptr.as_mut() }.ok_or_else(|| Failure::error(format!("{what} is NULL")))
}

/// Write `value()` through the out pointer `ptr` (checked first): `Ok` once written.
///
/// # Safety
/// As [`out_value`].
unsafe fn write_out<T>(
    ptr: *mut T,
    what: &str,
    value: impl FnOnce() -> Result<T, Failure>,
) -> CallResult {
    // SAFETY: forwarded from the caller's contract.
    let slot = unsafe { out_value(ptr, what) }?;
    *slot = value()?;
    Ok(Status::Ok)
}

/// Replace the value behind the in-out pointer `ptr` (checked first) with `update` of it:
/// `Ok` once written.
///
/// # Safety
/// As [`out_value`], and `*ptr` initialised.
unsafe fn update_out<T: Copy>(
    ptr: *mut T,
    what: &str,
    update: impl FnOnce(T) -> Result<T, Failure>,
) -> CallResult {
    // SAFETY: forwarded from the caller's contract.
    let slot = unsafe { out_value(ptr, what) }?;
    *slot = update(*slot)?;
    Ok(Status::Ok)
}

fn not_supported(message: &str) -> CallResult {
    Err(Failure::error(message))
}

/// Exported functions whose body runs through [`guarded`]: under the function's own name, in
/// the call states `allowed::$states`, on the instance behind its first argument `c`.
macro_rules! guarded_exports {
    ($(
        $(#[$doc:meta])*
        pub unsafe extern "C" fn $name:ident($($arg:ident: $ty:ty),* $(,)?) in $states:ident
            => $body:expr;
    )+) => {$(
        $(#[$doc])*
        #[cfg_attr(feature = "fmi2", no_mangle)]
        pub unsafe extern "C" fn $name(c: fmi2Component, $($arg: $ty),*) -> fmi2Status {
            // SAFETY: see the module documentation.
            unsafe { guarded(c, stringify!($name), allowed::$states, $body) }
        }
    )+};
}

// ---------------------------------------------------------------------------------------------
// Common functions
// ---------------------------------------------------------------------------------------------

/// `"default"`: the standard platform types.
///
/// # Safety
/// None: no arguments; the string is static.
#[cfg_attr(feature = "fmi2", no_mangle)]
pub unsafe extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

/// `"2.0"`.
///
/// # Safety
/// None: no arguments; the string is static.
#[cfg_attr(feature = "fmi2", no_mangle)]
pub unsafe extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

guarded_exports! {
    /// Switch log categories; no categories means all of them.
    ///
    /// # Safety
    /// See the module documentation.
    pub unsafe extern "C" fn fmi2SetDebugLogging(
        logging_on: fmi2Boolean,
        n_categories: usize,
        categories: *const fmi2String,
    ) in ALIVE => |inst| {
        let names = input(categories, n_categories, "categories[]")?;
        let names: Vec<_> = names.iter().map(|&p| c_string_arg(p)).collect();
        inst.set_debug_logging(logging_on != 0, &names)
    };
}

/// Create an instance; NULL (with a logged reason) on refusal.
///
/// # Safety
/// Strings NULL or NUL-terminated; `functions` NULL or valid, its callbacks callable for the
/// instance's lifetime.
#[cfg_attr(feature = "fmi2", no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    fmu_resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    install_panic_hook();
    let outcome = catch_panic(|| {
        // SAFETY: see the function's contract; everything is copied before use.
        let (name, functions, guid, location) = unsafe {
            (
                c_string_arg(instance_name),
                functions.as_ref(),
                c_string_arg(fmu_guid),
                c_string_arg(fmu_resource_location),
            )
        };
        let name_for_log = name.map_or(c"(null)".into(), |n| n.to_owned());
        // SAFETY: the importer's callbacks, per the function's contract.
        let logger = unsafe { logger_for(functions, name_for_log, logging_on != 0) };
        let refuse = |why: &str| {
            logger.log_failure("fmi2Instantiate", &Failure::error(why));
            std::ptr::null_mut()
        };
        if name.is_none() {
            return refuse("instanceName is NULL");
        }
        let guid = match guid.map(CStr::to_str) {
            Some(Err(_)) => return refuse("fmuGUID is not UTF-8"),
            Some(Ok(g)) => Some(g),
            None => None,
        };
        let location = location
            .and_then(|l| l.to_str().ok())
            .filter(|l| !l.is_empty());
        let request = InstantiateRequest {
            fmu_type,
            guid,
            resource_location: location,
        };
        instantiate(&request, logger)
    });
    outcome.unwrap_or(std::ptr::null_mut())
}

/// Release an instance, its FMU states and its strings. Accepted in every state, `fatal`
/// included (nothing else frees the memory then); NULL is ignored.
///
/// # Safety
/// `c` NULL or a live instance; it must not be used afterwards.
#[cfg_attr(feature = "fmi2", no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    // SAFETY: `c` came from Box::into_raw in fmi2Instantiate and is freed exactly once.
    let instance = unsafe { Box::from_raw(c.cast::<Instance>()) };
    // A model left inconsistent by a panic could panic again while dropping.
    let _ = catch_panic(move || drop(instance));
}

guarded_exports! {
    /// Set the start time; tolerance and stop time are accepted and not used.
    ///
    /// # Safety
    /// See the module documentation.
    pub unsafe extern "C" fn fmi2SetupExperiment(
        _tolerance_defined: fmi2Boolean,
        _tolerance: fmi2Real,
        start_time: fmi2Real,
        stop_time_defined: fmi2Boolean,
        stop_time: fmi2Real,
    ) in INSTANTIATED => |inst| {
        inst.setup_experiment(start_time, (stop_time_defined != 0).then_some(stop_time))
    };
    /// Enter initialization mode.
    ///
    /// # Safety
    /// See the module documentation.
    pub unsafe extern "C" fn fmi2EnterInitializationMode() in INSTANTIATED
        => |inst| inst.enter_initialization();
    /// Leave initialization mode: the model checks its parameters.
    ///
    /// # Safety
    /// See the module documentation.
    pub unsafe extern "C" fn fmi2ExitInitializationMode() in INITIALIZATION
        => |inst| inst.exit_initialization();
    /// End the simulation run.
    ///
    /// # Safety
    /// See the module documentation.
    pub unsafe extern "C" fn fmi2Terminate() in STEPPING => Instance::terminate;
    /// Back to the state right after instantiation.
    ///
    /// # Safety
    /// See the module documentation.
    pub unsafe extern "C" fn fmi2Reset() in ALIVE => Instance::reset;
}

// ---------------------------------------------------------------------------------------------
// Getters and setters
// ---------------------------------------------------------------------------------------------

/// The exported functions of one family of value accessors: each one reads its `nvr` value
/// references and `nvr` values (`$slice`: `input` or `output`) and runs `$method` of the
/// instance through [`guarded`] in the states `allowed::$states`.
macro_rules! value_accessors {
    ($states:ident, $slice:ident; $(
        $(#[$doc:meta])*
        pub unsafe extern "C" fn $name:ident(value: $value:ty) => $method:ident;
    )+) => {$(
        $(#[$doc])*
        ///
        /// # Safety
        /// See the module documentation.
        #[cfg_attr(feature = "fmi2", no_mangle)]
        pub unsafe extern "C" fn $name(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: $value,
        ) -> fmi2Status {
            // SAFETY: see the module documentation.
            unsafe {
                guarded(c, stringify!($name), allowed::$states, |inst| {
                    inst.$method(input(vr, nvr, "vr[]")?, $slice(value, nvr, "value[]")?)
                })
            }
        }
    )+};
}

value_accessors! {
    GET_VALUES, output;
    /// Read Real variables.
    pub unsafe extern "C" fn fmi2GetReal(value: *mut fmi2Real) => get_real;
    /// Read Integer variables.
    pub unsafe extern "C" fn fmi2GetInteger(value: *mut fmi2Integer) => get_integer;
    /// Read Boolean variables.
    pub unsafe extern "C" fn fmi2GetBoolean(value: *mut fmi2Boolean) => get_boolean;
    /// Read String variables; the strings stay valid until the next `fmi2GetString`.
    pub unsafe extern "C" fn fmi2GetString(value: *mut fmi2String) => get_string;
}

value_accessors! {
    SET_VALUES, input;
    /// Write Real variables (inputs, parameters; the model decides what is settable when).
    pub unsafe extern "C" fn fmi2SetReal(value: *const fmi2Real) => set_real;
    /// Write Integer variables.
    pub unsafe extern "C" fn fmi2SetInteger(value: *const fmi2Integer) => set_integer;
    /// Write Boolean variables.
    pub unsafe extern "C" fn fmi2SetBoolean(value: *const fmi2Boolean) => set_boolean;
}

guarded_exports! {
    /// Write String variables (UTF-8; the text is copied).
    ///
    /// # Safety
    /// See the module documentation.
    pub unsafe extern "C" fn fmi2SetString(
        vr: *const fmi2ValueReference,
        nvr: usize,
        value: *const fmi2String,
    ) in SET_VALUES => |inst| {
        let vrs = input(vr, nvr, "vr[]")?;
        let pointers = input(value, nvr, "value[]")?;
        let mut texts = Vec::with_capacity(pointers.len());
        for (i, &p) in pointers.iter().enumerate() {
            let text =
                c_string_arg(p).ok_or_else(|| Failure::error(format!("value[{i}] is NULL")))?;
            let text = text
                .to_str()
                .map_err(|_| Failure::error(format!("value[{i}] is not UTF-8")))?;
            texts.push(text);
        }
        inst.set_string(vrs, &texts)
    };
}

// ---------------------------------------------------------------------------------------------
// FMU state
// ---------------------------------------------------------------------------------------------

guarded_exports! {
    /// Save the instance state into `*fmu_state` (a new handle if it is NULL, else overwritten).
    ///
    /// # Safety
    /// See the module documentation; `fmu_state` valid for reads and writes of one pointer.
    pub unsafe extern "C" fn fmi2GetFMUstate(
        fmu_state: *mut fmi2FMUstate,
    ) in ALIVE => |inst| {
        update_out(fmu_state, "FMUstate", |existing| inst.get_fmu_state(existing))
    };
    /// Restore a state saved by this instance.
    ///
    /// # Safety
    /// See the module documentation.
    pub unsafe extern "C" fn fmi2SetFMUstate(
        fmu_state: fmi2FMUstate,
    ) in ALIVE => |inst| {
        if fmu_state.is_null() {
            return Err(Failure::error("FMUstate is NULL"));
        }
        inst.set_fmu_state(fmu_state)
    };
    /// Free a state and set `*fmu_state` to NULL; a NULL state is ignored, an unknown one
    /// refused.
    ///
    /// # Safety
    /// See the module documentation; `fmu_state` NULL or valid for reads and writes of one
    /// pointer.
    pub unsafe extern "C" fn fmi2FreeFMUstate(
        fmu_state: *mut fmi2FMUstate,
    ) in ALIVE => |inst| {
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
    ///
    /// # Safety
    /// See the module documentation; `size` valid for a write.
    pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
        fmu_state: fmi2FMUstate,
        size: *mut usize,
    ) in ALIVE => |inst| write_out(size, "size", || inst.serialized_size(fmu_state));
    /// Copy a state into a byte buffer of at least `fmi2SerializedFMUstateSize` bytes.
    ///
    /// # Safety
    /// See the module documentation; `serialized_state` writable for `size` bytes.
    pub unsafe extern "C" fn fmi2SerializeFMUstate(
        fmu_state: fmi2FMUstate,
        serialized_state: *mut fmi2Byte,
        size: usize,
    ) in ALIVE => |inst| {
        let buffer = output(serialized_state.cast::<u8>(), size, "serializedState[]")?;
        inst.serialize(fmu_state, buffer)
    };
    /// Rebuild a state from bytes (magic, format version and GUID checked).
    ///
    /// # Safety
    /// See the module documentation; `serialized_state` readable for `size` bytes, `fmu_state`
    /// valid for reads and writes of one pointer.
    pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
        serialized_state: *const fmi2Byte,
        size: usize,
        fmu_state: *mut fmi2FMUstate,
    ) in ALIVE => |inst| {
        let bytes = input(serialized_state.cast::<u8>(), size, "serializedState[]")?;
        update_out(fmu_state, "FMUstate", |existing| inst.deserialize(bytes, existing))
    };
    /// Not supported (`providesDirectionalDerivative="false"`): fmi2Error.
    ///
    /// # Safety
    /// See the module documentation.
    pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
        _v_unknown_ref: *const fmi2ValueReference,
        _n_unknown: usize,
        _v_known_ref: *const fmi2ValueReference,
        _n_known: usize,
        _dv_known: *const fmi2Real,
        _dv_unknown: *mut fmi2Real,
    ) in GET_VALUES => |_| {
        not_supported(
            "not supported: this FMU declares providesDirectionalDerivative=\"false\"",
        )
    };
}

// ---------------------------------------------------------------------------------------------
// Co-simulation
// ---------------------------------------------------------------------------------------------

guarded_exports! {
    /// Not supported (`canInterpolateInputs="false"`): fmi2Error.
    ///
    /// # Safety
    /// See the module documentation.
    pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
        _vr: *const fmi2ValueReference,
        _nvr: usize,
        _order: *const fmi2Integer,
        _value: *const fmi2Real,
    ) in SET_VALUES => |_| {
        not_supported("not supported: this FMU declares canInterpolateInputs=\"false\"")
    };
    /// Not supported (`maxOutputDerivativeOrder="0"`): fmi2Error.
    ///
    /// # Safety
    /// See the module documentation.
    pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
        _vr: *const fmi2ValueReference,
        _nvr: usize,
        _order: *const fmi2Integer,
        _value: *mut fmi2Real,
    ) in OUTPUT_DERIVATIVES => |_| {
        not_supported("not supported: this FMU declares maxOutputDerivativeOrder=\"0\"")
    };
    /// Advance from `current_communication_point` (s) by `communication_step_size` (s).
    ///
    /// # Safety
    /// See the module documentation.
    pub unsafe extern "C" fn fmi2DoStep(
        current_communication_point: fmi2Real,
        communication_step_size: fmi2Real,
        _no_set_fmu_state_prior_to_current_point: fmi2Boolean,
    ) in STEPPING => |inst| {
        inst.do_step(current_communication_point, communication_step_size)
    };
    /// Not supported: fmi2DoStep never returns fmi2Pending (`canRunAsynchronuously="false"`).
    ///
    /// # Safety
    /// See the module documentation.
    pub unsafe extern "C" fn fmi2CancelStep() in ALIVE => |_| {
        not_supported(
            "nothing to cancel: fmi2DoStep never returns fmi2Pending (canRunAsynchronuously=\"false\")",
        )
    };
}

fn unknown_kind(kind: fmi2StatusKind) -> Failure {
    Failure::error(format!("unknown status kind {kind}"))
}

/// The standard's answer for a status kind that has no value of this type here.
fn no_such_status(kind: fmi2StatusKind) -> Failure {
    match kind {
        fmi2StatusKind_fmi2DoStepStatus | fmi2StatusKind_fmi2PendingStatus => Failure::discard(
            "only defined after fmi2DoStep returned fmi2Pending, which this FMU never does",
        ),
        fmi2StatusKind_fmi2LastSuccessfulTime | fmi2StatusKind_fmi2Terminated => {
            Failure::discard("this status kind has a value of another type")
        }
        _ => unknown_kind(kind),
    }
}

/// The guard of the status queries.
///
/// # Safety
/// As [`guarded`].
unsafe fn status_guard(
    c: fmi2Component,
    function: &'static str,
    body: impl FnOnce(&mut Instance) -> CallResult,
) -> fmi2Status {
    // SAFETY: forwarded from this function's contract.
    unsafe { guarded(c, function, allowed::STATUS, body) }
}

/// The status queries, one per value type: each checks its `value` pointer; the one kind
/// that has a value of that type here (if any) gets `$answer` of the instance, every other
/// kind the answer of [`no_such_status`].
macro_rules! status_queries {
    ($(
        $(#[$doc:meta])*
        pub unsafe extern "C" fn $name:ident(value: *mut $value:ty)
            $(=> $kind:ident: $answer:path)?;
    )+) => {$(
        $(#[$doc])*
        ///
        /// # Safety
        /// See the module documentation.
        #[cfg_attr(feature = "fmi2", no_mangle)]
        pub unsafe extern "C" fn $name(
            c: fmi2Component,
            kind: fmi2StatusKind,
            value: *mut $value,
        ) -> fmi2Status {
            // SAFETY: see the module documentation.
            unsafe {
                status_guard(c, stringify!($name), |instance| {
                    let value = out_value(value, "value")?;
                    $(
                        if kind == $kind {
                            *value = $answer(instance);
                            return Ok(Status::Ok);
                        }
                    )?
                    let _ = (instance, value);
                    Err(no_such_status(kind))
                })
            }
        }
    )+};
}

/// `fmi2Terminated`'s answer: false, this FMU never asks to stop.
fn never_terminated(_: &Instance) -> fmi2Boolean {
    0
}

status_queries! {
    /// No fmi2Status-valued status exists here (no asynchronous steps): fmi2Discard.
    pub unsafe extern "C" fn fmi2GetStatus(value: *mut fmi2Status);
    /// `fmi2LastSuccessfulTime`: the current communication point (s); other kinds fmi2Discard.
    pub unsafe extern "C" fn fmi2GetRealStatus(value: *mut fmi2Real)
        => fmi2StatusKind_fmi2LastSuccessfulTime: Instance::time;
    /// No Integer status exists in FMI 2.0: fmi2Discard.
    pub unsafe extern "C" fn fmi2GetIntegerStatus(value: *mut fmi2Integer);
    /// `fmi2Terminated`: false, this FMU never asks to stop; other kinds fmi2Discard.
    pub unsafe extern "C" fn fmi2GetBooleanStatus(value: *mut fmi2Boolean)
        => fmi2StatusKind_fmi2Terminated: never_terminated;
    /// No String status applies (no pending step): fmi2Discard.
    pub unsafe extern "C" fn fmi2GetStringStatus(value: *mut fmi2String);
}
