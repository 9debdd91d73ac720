//! The one guard around every fmi3 entry point: NULL instance, call-sequence check, panic
//! boundary, failure logging, model log draining and status merging.

use super::c_types::{fmi3Instance, fmi3Status, fmi3Status_fmi3Error};

use super::call_state::{Allowed, CallState};
use super::instance::Instance;
use crate::fmi_common::panic::catch_panic;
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
    if !allowed.contains(instance.state) {
        let failure = Failure::error(format!(
            "not allowed in state {} (allowed in: {})",
            instance.state.name(),
            allowed.names()
        ));
        instance.logger.log_failure(function, &failure);
        return failure.status.to_fmi();
    }
    let outcome = catch_panic(|| {
        let result = body(instance);
        let log_status = instance.drain_model_log();
        (result, log_status)
    });
    let status = match outcome {
        Ok((Ok(status), log_status)) => status.merge(log_status),
        Ok((Err(failure), log_status)) => {
            instance.logger.log_failure(function, &failure);
            failure.status.merge(log_status)
        }
        Err(panic) => {
            // The model may be half-updated: only fmi3FreeInstance is accepted from now on.
            instance.state = CallState::Fatal;
            let failure = Failure {
                status: Status::Fatal,
                message: format!("internal error, the instance is unusable: {panic}"),
            };
            instance.logger.log_failure(function, &failure);
            Status::Fatal
        }
    };
    status.to_fmi()
}
