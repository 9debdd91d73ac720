//! The entry-point guard of both layers once the instance is at hand: the call-sequence
//! refusal, the panic boundary, failure logging, model log draining and status merging.

use super::panic::catch_panic;
use super::status::{CallResult, Failure, Status};

/// What the guard needs of an instance of either layer.
pub trait GuardedInstance {
    /// The name of its call state, as the standard spells it.
    fn state_name(&self) -> &'static str;
    /// After a panic: only freeing the instance is accepted from now on.
    fn enter_fatal(&mut self);
    /// Forward the model's log lines; Warning if one was a warning or an error.
    fn drain_model_log(&mut self) -> Status;
    /// Log a refused call as `"<function>: <reason>"`.
    fn log_failure(&self, function: &str, failure: &Failure);
}

/// Run `body` on `instance`, unless `allowed` is the listing of the call states the function
/// accepts because the current one is not among them: then refuse, log and change nothing.
pub fn run_guarded<I: GuardedInstance>(
    instance: &mut I,
    function: &'static str,
    allowed: Result<(), String>,
    body: impl FnOnce(&mut I) -> CallResult,
) -> Status {
    if let Err(listing) = allowed {
        let failure = Failure::error(format!(
            "not allowed in state {} (allowed in: {listing})",
            instance.state_name()
        ));
        instance.log_failure(function, &failure);
        return failure.status;
    }
    let outcome = catch_panic(|| {
        let result = body(instance);
        let log_status = instance.drain_model_log();
        (result, log_status)
    });
    match outcome {
        Ok((Ok(status), log_status)) => status.merge(log_status),
        Ok((Err(failure), log_status)) => {
            instance.log_failure(function, &failure);
            failure.status.merge(log_status)
        }
        Err(panic) => {
            // The model may be half-updated.
            instance.enter_fatal();
            let failure = Failure {
                status: Status::Fatal,
                message: format!("internal error, the instance is unusable: {panic}"),
            };
            instance.log_failure(function, &failure);
            Status::Fatal
        }
    }
}
