//! The FMI 2.0 co-simulation C ABI: the only module with `unsafe` code.
//!
//! Layout: `exports` holds the `#[no_mangle]` functions, each a thin pointer-to-slice shim
//! around one guarded call; `guard` is the single entry-point guard (NULL instance,
//! call-sequence state machine, panic boundary, logging, status merging); `instance` is the safe
//! Rust instance driving any [`crate::models::FmuModel`]; `fmu_state` the serializable FMU
//! state; `instantiate` the configuration lookup. What the fmi3 layer shares with this one (panic
//! boundary, statuses, logger core, saved-state format, `file:` URI decoding) is in
//! [`crate::fmi_common`].
//!
//! Policy, where the standard leaves a choice:
//! - A call refused for its arguments or its place in the call sequence answers fmi2Error,
//!   logs why and changes nothing, so an importer may correct itself (as the Reference FMUs
//!   do); a setter refused at one value of its array keeps the values before it, as if they
//!   had been set one by one. A model failure in `fmi2ExitInitializationMode` or `fmi2DoStep` moves the instance
//!   to state `error`; from there only getters, `fmi2SetFMUstate`, `fmi2Reset` and
//!   `fmi2FreeInstance` work.
//! - A panic becomes fmi2Fatal and state `fatal`; it never unwinds into the importer and is
//!   reported through the logger, not stderr.
//! - Errors are logged (category `logStatusError`) even with `loggingOn = false`, like the
//!   Reference FMUs; `fmi2SetDebugLogging` can switch them off.
//! - No global mutable state: instances are independent and may live in different threads.
//!   The only process-wide item is a panic hook installed once, which silences panics inside
//!   guarded calls and forwards all others to the previous hook.
#![deny(unsafe_op_in_unsafe_fn)]
// The C names (functions, types, enum constants) are the standard's.
#![allow(non_snake_case, non_upper_case_globals, non_camel_case_types)]

mod c_types;
mod call_state;
mod exports;
mod fmu_state;
mod guard;
mod instance;
mod instantiate;
mod logging;

pub use crate::fmi_common::logging::Category;
pub use crate::fmi_common::resource::{resource_dir_from_uri, ResourceUriError};
pub use crate::fmi_common::saved_state::StateBlobError;
pub use c_types::*;
pub use exports::*;
pub use instantiate::instantiate_with_model;
