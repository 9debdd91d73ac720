//! The one guard around every entry point: NULL instance, call-sequence check, panic boundary,
//! failure logging, model log draining and status merging, written once.

use super::c_types::{fmi2Component, fmi2Status, fmi2Status_fmi2Error};

use super::call_state::{Allowed, CallState};
use super::instance::Instance;
use crate::fmi_common::panic::catch_panic;
use crate::fmi_common::status::{CallResult, Failure, Status};

/// The guard. `function` names the entry point in log messages; `allowed` are the call states
/// it accepts; `body` does the work on the instance.
///
/// # Safety
/// `c` must be NULL or a pointer returned by `fmi2Instantiate` that was not freed.
pub unsafe fn guarded(
    c: fmi2Component,
    function: &'static str,
    allowed: Allowed,
    body: impl FnOnce(&mut Instance) -> CallResult,
) -> fmi2Status {
    if c.is_null() {
        // No instance, so no logger to say why.
        return fmi2Status_fmi2Error;
    }
    // SAFETY: per the caller's contract `c` is a live `Box<Instance>` from fmi2Instantiate, and
    // FMI forbids concurrent calls on one instance, so this is the only reference.
    let instance = unsafe { &mut *c.cast::<Instance>() };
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
            // The model may be half-updated: only fmi2FreeInstance is accepted from now on.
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
