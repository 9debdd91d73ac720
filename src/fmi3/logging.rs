//! Logging through the importer's `fmi3LogMessageCallback`: the fmi3 sink of the shared logger.
//! FMI 3.0's callback takes the finished message (no format string, no instance name).

use std::ffi::{c_char, CStr};

use super::c_types::{fmi3InstanceEnvironment, fmi3LogMessageCallback, fmi3Status, fmi3String};

use crate::fmi_common::logging::LogSink;
use crate::fmi_common::status::Status;

/// The importer's log callback with the environment it is called with.
pub struct Fmi3Sink {
    callback: unsafe extern "C" fn(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String),
    environment: fmi3InstanceEnvironment,
}

/// The fmi3 logger of one instance.
pub type Logger = crate::fmi_common::logging::Logger<Fmi3Sink>;

/// A logger for one instance (see [`crate::fmi_common::logging::Logger::new`]).
///
/// # Safety
/// `callback`, if any, must be callable with `environment` for the instance's lifetime, as the
/// instantiate functions' contract says.
pub unsafe fn new_logger(
    callback: fmi3LogMessageCallback,
    environment: fmi3InstanceEnvironment,
    logging_on: bool,
) -> Logger {
    let sink = callback.map(|callback| Fmi3Sink {
        callback,
        environment,
    });
    Logger::new(sink, logging_on)
}

impl LogSink for Fmi3Sink {
    fn send(&self, status: Status, category: &CStr, message: &CStr) {
        // SAFETY: the importer guaranteed the callback for the instance's lifetime (see
        // `new_logger`); both strings are NUL-terminated and outlive the call.
        unsafe {
            (self.callback)(
                self.environment,
                status.to_fmi(),
                category.as_ptr(),
                message.as_ptr(),
            );
        }
    }
}

/// Borrow a C string that the importer passed, `None` for NULL.
///
/// # Safety
/// `ptr` must be NULL or point to a NUL-terminated string valid for the call.
pub unsafe fn c_string_arg<'a>(ptr: *const c_char) -> Option<&'a CStr> {
    if ptr.is_null() {
        None
    } else {
        // SAFETY: non-NULL and NUL-terminated per the caller's contract.
        Some(unsafe { CStr::from_ptr(ptr) })
    }
}
