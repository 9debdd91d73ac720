//! The one guard around every fmi3 entry point: NULL instance, call-sequence check, panic
//! boundary, failure logging, model log draining and status merging.

use super::c_types::{fmi3Instance, fmi3Status, fmi3Status_fmi3Error};

use super::call_state::{Allowed, CallState};
use super::instance::Instance;
use crate::fmi_common::guard::{run_guarded, GuardedInstance};
use crate::fmi_common::status::{CallResult, Failure, Status};

/// The guard. `function` names the entry point in log messages; `allowed` are the call states
/// it accepts; `body` does the work on the instance.
///
/// # Safety
/// `instance` must be NULL or a pointer returned by an fmi3 instantiate function, not freed.
pub unsafe fn guarded(
    instance: fmi3Instance,
    function: &'static str,
    allowed: Allowed,
    body: impl FnOnce(&mut Instance) -> CallResult,
) -> fmi3Status {
    if instance.is_null() {
        // No instance, so no logger to say why.
        return fmi3Status_fmi3Error;
    }
    // SAFETY: per the caller's contract this is a live `Box<Instance>` from instantiation,
    // and FMI forbids concurrent calls on one instance, so this is the only reference.
    let instance = unsafe { &mut *instance.cast::<Instance>() };
    let permitted = if allowed.contains(instance.state) {
        Ok(())
    } else {
        Err(allowed.names())
    };
    run_guarded(instance, function, permitted, body).to_fmi()
}

impl GuardedInstance for Instance {
    fn state_name(&self) -> &'static str {
        self.state.name()
    }

    fn enter_fatal(&mut self) {
        // Only fmi3FreeInstance is accepted from now on.
        self.state = CallState::Fatal;
    }

    fn drain_model_log(&mut self) -> Status {
        Instance::drain_model_log(self)
    }

    fn log_failure(&self, function: &str, failure: &Failure) {
        self.logger.log_failure(function, failure);
    }
}
