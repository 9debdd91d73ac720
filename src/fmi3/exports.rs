//! The exported FMI 3.0 functions of the life cycle: version, logging, instantiation, modes,
//! stepping. Each turns its pointers into slices or references ([`super::slices`]) and runs
//! the instance method through [`super::guard::guarded`].
//!
//! Safety contract of every function, from the FMI 3.0 standard: `instance` is NULL or a live
//! instance from `fmi3InstantiateCoSimulation`, not used concurrently from another thread;
//! arrays hold at least the given number of properly aligned elements; strings are
//! NUL-terminated.

use std::ffi::{c_char, CStr};

use super::c_types::{
    fmi3Boolean, fmi3ClockUpdateCallback, fmi3Float64, fmi3Instance, fmi3InstanceEnvironment,
    fmi3IntermediateUpdateCallback, fmi3LockPreemptionCallback, fmi3LogMessageCallback, fmi3String,
    fmi3UnlockPreemptionCallback, fmi3ValueReference,
};

use super::instance::Instance;
use super::instantiate::{instantiate, into_instance, InstantiateRequest};
use super::logging::{c_string_arg, new_logger};
use super::model::Fmi3Model;
use super::slices::{input, out_value};
use crate::fmi_common::panic::{catch_panic, install_panic_hook};
use crate::fmi_common::status::{Failure, Status};

/// `"3.0"`.
///
/// # Safety
/// None: no arguments; the string is static.
#[cfg_attr(feature = "fmi3", no_mangle)]
pub unsafe extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

guarded_exports! {
    /// Switch log categories; no categories means all of them.
    pub unsafe extern "C" fn fmi3SetDebugLogging(
        logging_on: fmi3Boolean,
        n_categories: usize,
        categories: *const fmi3String,
    ) in ALIVE => |inst| {
        let names = input(categories, n_categories, "categories[]")?;
        let names: Vec<_> = names.iter().map(|&p| c_string_arg(p)).collect();
        inst.set_debug_logging(logging_on, &names)
    };
}

/// Wrap any model as an FMI 3.0 co-simulation instance, bypassing the configuration lookup:
/// what `fmi3InstantiateCoSimulation` does once it has built the model, usable from Rust for
/// tests. Never NULL; release it with `fmi3FreeInstance`.
///
/// # Safety
/// `log_message`, if any, must stay callable with `environment` for the instance's lifetime.
pub unsafe fn instantiate_with_model(
    model: Box<dyn Fmi3Model>,
    token: &str,
    environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    logging_on: bool,
    event_mode_used: bool,
) -> fmi3Instance {
    install_panic_hook();
    // SAFETY: forwarded from this function's contract.
    let logger = unsafe { new_logger(log_message, environment, logging_on) };
    into_instance(Instance::new(
        model,
        token.to_owned(),
        logger,
        event_mode_used,
    ))
}

/// Create a co-simulation instance; NULL (with a logged reason) on refusal.
/// `earlyReturnAllowed` and the required intermediate variables are accepted and not used:
/// this FMU never returns early and never calls `intermediateUpdate`.
///
/// # Safety
/// Strings NULL or NUL-terminated; `log_message`, if any, callable with `instance_environment`
/// for the instance's lifetime.
#[cfg_attr(feature = "fmi3", no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    _early_return_allowed: fmi3Boolean,
    _required_intermediate_variables: *const fmi3ValueReference,
    _n_required_intermediate_variables: usize,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    _intermediate_update: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    install_panic_hook();
    let outcome = catch_panic(|| {
        // SAFETY: see the function's contract; everything is copied before use.
        let (name, token, path) = unsafe {
            (
                c_string_arg(instance_name),
                c_string_arg(instantiation_token),
                c_string_arg(resource_path),
            )
        };
        // SAFETY: the importer's callback, per the function's contract.
        let logger = unsafe { new_logger(log_message, instance_environment, logging_on) };
        let refuse = |why: &str| {
            logger.log_failure("fmi3InstantiateCoSimulation", &Failure::error(why));
            std::ptr::null_mut()
        };
        if name.is_none() {
            return refuse("instanceName is NULL");
        }
        let token = match token.map(CStr::to_str) {
            Some(Err(_)) => return refuse("instantiationToken is not UTF-8"),
            Some(Ok(t)) => Some(t),
            None => None,
        };
        let path = path.and_then(|p| p.to_str().ok()).filter(|p| !p.is_empty());
        let request = InstantiateRequest {
            token,
            resource_path: path,
            event_mode_used,
        };
        instantiate(&request, logger)
    });
    outcome.unwrap_or(std::ptr::null_mut())
}

/// Log why an interface type other than co-simulation is refused; NULL.
///
/// # Safety
/// As [`fmi3InstantiateCoSimulation`].
unsafe fn refuse_interface(
    function: &str,
    environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    install_panic_hook();
    let _ = catch_panic(|| {
        // SAFETY: forwarded from the caller's contract.
        let logger = unsafe { new_logger(log_message, environment, false) };
        let why = "not supported: this FMU implements co-simulation only \
                   (use fmi3InstantiateCoSimulation)";
        logger.log_failure(function, &Failure::error(why));
    });
    std::ptr::null_mut()
}

/// Not supported (co-simulation only): NULL, with the reason logged.
///
/// # Safety
/// As [`fmi3InstantiateCoSimulation`].
#[cfg_attr(feature = "fmi3", no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    _instance_name: fmi3String,
    _instantiation_token: fmi3String,
    _resource_path: fmi3String,
    _visible: fmi3Boolean,
    _logging_on: fmi3Boolean,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    // SAFETY: forwarded from this function's contract.
    unsafe {
        refuse_interface(
            "fmi3InstantiateModelExchange",
            instance_environment,
            log_message,
        )
    }
}

/// Not supported (co-simulation only): NULL, with the reason logged.
///
/// # Safety
/// As [`fmi3InstantiateCoSimulation`].
#[cfg_attr(feature = "fmi3", no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    _instance_name: fmi3String,
    _instantiation_token: fmi3String,
    _resource_path: fmi3String,
    _visible: fmi3Boolean,
    _logging_on: fmi3Boolean,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    _clock_update: fmi3ClockUpdateCallback,
    _lock_preemption: fmi3LockPreemptionCallback,
    _unlock_preemption: fmi3UnlockPreemptionCallback,
) -> fmi3Instance {
    // SAFETY: forwarded from this function's contract.
    unsafe {
        refuse_interface(
            "fmi3InstantiateScheduledExecution",
            instance_environment,
            log_message,
        )
    }
}

/// Release an instance, its FMU states and its strings; accepted in every state, Fatal
/// included (nothing else frees the memory then); NULL is ignored.
///
/// # Safety
/// `instance` NULL or a live instance; it must not be used afterwards.
#[cfg_attr(feature = "fmi3", no_mangle)]
pub unsafe extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
    if instance.is_null() {
        return;
    }
    // SAFETY: the pointer came from Box::into_raw at instantiation and is freed exactly once.
    let instance = unsafe { Box::from_raw(instance.cast::<Instance>()) };
    // A model left inconsistent by a panic could panic again while dropping.
    let _ = catch_panic(move || drop(instance));
}

guarded_exports! {
    /// Enter Initialization Mode at `start_time` (s); tolerance and stop time are checked
    /// and not used.
    pub unsafe extern "C" fn fmi3EnterInitializationMode(
        _tolerance_defined: fmi3Boolean,
        _tolerance: fmi3Float64,
        start_time: fmi3Float64,
        stop_time_defined: fmi3Boolean,
        stop_time: fmi3Float64,
    ) in INSTANTIATED => |inst| {
        inst.enter_initialization(start_time, stop_time_defined.then_some(stop_time))
    };
    /// Leave Initialization Mode (to Event Mode with `eventModeUsed`, else Step Mode).
    pub unsafe extern "C" fn fmi3ExitInitializationMode() in INITIALIZATION
        => Instance::exit_initialization;
    /// Enter Event Mode from Step Mode (only with `eventModeUsed`).
    pub unsafe extern "C" fn fmi3EnterEventMode() in STEP => Instance::enter_event_mode;
    /// End the simulation run.
    pub unsafe extern "C" fn fmi3Terminate() in TERMINATE => Instance::terminate;
    /// Back to the state right after instantiation.
    pub unsafe extern "C" fn fmi3Reset() in ALIVE => Instance::reset;
    /// Enter Configuration Mode from Instantiated (no reconfiguration: no tunable structural
    /// parameters).
    pub unsafe extern "C" fn fmi3EnterConfigurationMode() in ENTER_CONFIGURATION
        => Instance::enter_configuration;
    /// Leave Configuration Mode.
    pub unsafe extern "C" fn fmi3ExitConfigurationMode() in CONFIGURATION
        => Instance::exit_configuration;
    /// Leave Event Mode for Step Mode.
    pub unsafe extern "C" fn fmi3EnterStepMode() in EVENT => Instance::enter_step_mode;
    /// Update the discrete states in Event Mode; every out pointer is checked first.
    pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
        discrete_states_need_update: *mut fmi3Boolean,
        terminate_simulation: *mut fmi3Boolean,
        nominals_of_continuous_states_changed: *mut fmi3Boolean,
        values_of_continuous_states_changed: *mut fmi3Boolean,
        next_event_time_defined: *mut fmi3Boolean,
        next_event_time: *mut fmi3Float64,
    ) in EVENT => |inst| {
        let need = out_value(discrete_states_need_update, "discreteStatesNeedUpdate")?;
        let terminate = out_value(terminate_simulation, "terminateSimulation")?;
        let nominals = out_value(nominals_of_continuous_states_changed, "nominalsOfContinuousStatesChanged")?;
        let values = out_value(values_of_continuous_states_changed, "valuesOfContinuousStatesChanged")?;
        let defined = out_value(next_event_time_defined, "nextEventTimeDefined")?;
        let time = out_value(next_event_time, "nextEventTime")?;
        let update = inst.update_discrete_states()?;
        *need = update.discrete_states_need_update;
        *terminate = update.terminate_simulation;
        *nominals = update.nominals_changed;
        *values = update.values_changed;
        *defined = update.next_event_time.is_some();
        *time = update.next_event_time.unwrap_or(0.0);
        Ok(Status::Ok)
    };
    /// Advance from `current_communication_point` (s) by `communication_step_size` (s);
    /// never asks for event handling, never terminates, never returns early.
    pub unsafe extern "C" fn fmi3DoStep(
        current_communication_point: fmi3Float64,
        communication_step_size: fmi3Float64,
        _no_set_fmu_state_prior_to_current_point: fmi3Boolean,
        event_handling_needed: *mut fmi3Boolean,
        terminate_simulation: *mut fmi3Boolean,
        early_return: *mut fmi3Boolean,
        last_successful_time: *mut fmi3Float64,
    ) in STEP => |inst| {
        let event = out_value(event_handling_needed, "eventHandlingNeeded")?;
        let terminate = out_value(terminate_simulation, "terminateSimulation")?;
        let early = out_value(early_return, "earlyReturn")?;
        let last = out_value(last_successful_time, "lastSuccessfulTime")?;
        (*event, *terminate, *early) = (false, false, false);
        let reached = inst.do_step(current_communication_point, communication_step_size);
        *last = inst.time();
        reached.map(|_| Status::Ok)
    };
}
