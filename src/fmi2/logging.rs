//! Logging through the importer's `fmi2CallbackLogger`: the fmi2 sink of the shared logger.
//!
//! The message is always passed as the argument of a `"%s"` format, never as the format itself,
//! so a `%` in a variable name or an error text cannot be misread by the importer's `printf`.

use std::ffi::{c_char, CStr, CString};

use super::c_types::{fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Status, fmi2String};

use crate::fmi_common::logging::LogSink;
use crate::fmi_common::status::Status;

/// The importer's logger callback with what it is called with.
pub struct Fmi2Sink {
    callback: unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        ...
    ),
    environment: fmi2ComponentEnvironment,
    instance_name: CString,
}

/// The fmi2 logger of one instance.
pub type Logger = crate::fmi_common::logging::Logger<Fmi2Sink>;

/// A logger for one instance (see [`crate::fmi_common::logging::Logger::new`]).
///
/// # Safety
/// `callback`, if any, must be callable with `environment` for the instance's lifetime, as
/// fmi2Instantiate's contract says.
pub unsafe fn new_logger(
    callback: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
    instance_name: CString,
    logging_on: bool,
) -> Logger {
    let sink = callback.map(|callback| Fmi2Sink {
        callback,
        environment,
        instance_name,
    });
    Logger::new(sink, logging_on)
}

impl LogSink for Fmi2Sink {
    fn send(&self, status: Status, category: &CStr, message: &CStr) {
        // SAFETY: the importer guaranteed the callback for the instance's lifetime (see
        // `new_logger`); every pointer argument is a valid NUL-terminated string that outlives
        // the call, and the message goes through "%s" so the importer's printf reads exactly
        // one string argument.
        unsafe {
            (self.callback)(
                self.environment,
                self.instance_name.as_ptr(),
                status.to_fmi(),
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            );
        }
    }
}

/// Copy a C string that the importer passed, `None` for NULL.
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
