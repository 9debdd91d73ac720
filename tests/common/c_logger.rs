//! The FMI logger callback from a plain function of one `char*` argument (shared by the ABI
//! test and the FMI step benchmark).

use std::ffi::{c_char, c_void};

use corobot_safety::fmi2::{fmi2CallbackLogger, fmi2Status};

/// A logger that takes the first variadic argument (the text of a "%s" format) as a plain
/// sixth parameter.
pub type OneArgLogger = extern "C" fn(
    *mut c_void,
    *const c_char,
    fmi2Status,
    *const c_char,
    *const c_char,
    *const c_char,
);

/// `log` as the variadic FMI logger type.
pub fn variadic_logger(log: OneArgLogger) -> fmi2CallbackLogger {
    // SAFETY: on x86_64 System V and AArch64 Linux a variadic call passes its first pointer
    // arguments in the same registers as a non-variadic one, so the two types are
    // call-compatible for calls with exactly one extra `char*` argument.
    Some(unsafe {
        std::mem::transmute::<
            OneArgLogger,
            unsafe extern "C" fn(
                *mut c_void,
                *const c_char,
                fmi2Status,
                *const c_char,
                *const c_char,
                ...
            ),
        >(log)
    })
}
