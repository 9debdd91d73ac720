//! The one guard around every entry point: NULL instance, call-sequence check, panic boundary,
//! failure logging, model log draining and status merging, written once.

use std::cell::{Cell, RefCell};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::Once;

use super::c_types::{fmi2Component, fmi2Status, fmi2Status_fmi2Error};

use super::call_state::{Allowed, CallState};
use super::instance::{CallResult, Failure, Instance};
use super::logging::{Category, Logger, Status};

thread_local! {
    /// How many guarded calls are running on this thread (their panics are reported through
    /// the FMI logger, not the default hook's stderr output).
    static GUARD_DEPTH: Cell<u32> = const { Cell::new(0) };
    /// The last panic message caught inside a guarded call on this thread.
    static PANIC_TEXT: RefCell<Option<String>> = const { RefCell::new(None) };
}

/// Install, once per process, a panic hook that keeps panics inside guarded calls off stderr
/// (an FMU must not print) and records their message for the FMI logger; panics elsewhere go
/// to the previous hook unchanged.
pub fn install_panic_hook() {
    static INSTALL: Once = Once::new();
    INSTALL.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if GUARD_DEPTH.with(Cell::get) > 0 {
                PANIC_TEXT.with(|t| *t.borrow_mut() = Some(info.to_string()));
            } else {
                previous(info);
            }
        }));
    });
}

/// Run `f`, turning a panic into `Err(message)`; never unwinds.
pub fn catch_panic<T>(f: impl FnOnce() -> T) -> Result<T, String> {
    GUARD_DEPTH.with(|d| d.set(d.get() + 1));
    let result = catch_unwind(AssertUnwindSafe(f));
    GUARD_DEPTH.with(|d| d.set(d.get() - 1));
    result.map_err(|payload| {
        PANIC_TEXT
            .with(|t| t.borrow_mut().take())
            .or_else(|| payload.downcast_ref::<&str>().map(|s| (*s).to_owned()))
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "panic with a non-text payload".to_owned())
    })
}

/// Log a refused call as `"<function>: <reason>"`.
pub fn log_failure(logger: &Logger, function: &str, failure: &Failure) {
    let category = Category::of_status(failure.status);
    if logger.is_enabled(category) {
        logger.log(
            failure.status,
            category,
            &format!("{function}: {}", failure.message),
        );
    }
}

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
        log_failure(&instance.logger, function, &failure);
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
            log_failure(&instance.logger, function, &failure);
            failure.status.merge(log_status)
        }
        Err(panic) => {
            // The model may be half-updated: only fmi2FreeInstance is accepted from now on.
            instance.state = CallState::Fatal;
            let failure = Failure {
                status: Status::Fatal,
                message: format!("internal error, the instance is unusable: {panic}"),
            };
            log_failure(&instance.logger, function, &failure);
            Status::Fatal
        }
    };
    status.to_fmi()
}
