//! What the FMI 2.0 and FMI 3.0 export layers share, written once and in safe Rust: the panic
//! boundary, statuses and refusals, the logger core and its categories, the saved-state blob
//! and its registry, resource-directory decoding and the configuration lookup. The layers
//! ([`crate::fmi2`], [`crate::fmi3`]) keep only their C types, pointer handling and call
//! sequences.

pub mod call_states;
pub mod config_lookup;
pub mod fmu_states;
pub mod guard;
pub mod logging;
pub mod panic;
pub mod resource;
pub mod saved_state;
pub mod status;
