//! The FMI 3.0 co-simulation C ABI: with [`crate::fmi2`], the only module with `unsafe` code.
//!
//! Layout as in the fmi2 layer: `exports`, `exports_values` and `exports_other` hold the
//! exported functions (every function of `fmi3Functions.h`), each a thin pointer-to-slice shim
//! (`slices`) around one guarded call; `guard` is the single entry-point guard; `instance` and
//! `fmu_state` the safe Rust instance driving any [`Fmi3Model`] (in the FMU, an
//! [`crate::models::array_model::ArrayModel`]); `instantiate` the configuration lookup;
//! `call_state` the co-simulation state machine. The boilerplate both layers share is in
//! [`crate::fmi_common`].
//!
//! Policy, as in the fmi2 layer: a call refused for its arguments or its place in the call
//! sequence answers fmi3Error, logs `"<function>: <reason>"` and changes nothing (a setter
//! refused at one value keeps the values before it, as if set one by one); a model
//! failure in `fmi3ExitInitializationMode`, `fmi3DoStep` or `fmi3UpdateDiscreteStates` moves
//! the instance to state Error; a panic becomes fmi3Fatal and state Fatal and never unwinds.
//! Functions of model exchange and scheduled execution, and the value types this FMU has no
//! variables of, answer fmi3Error with the reason logged (instantiation: NULL).
//!
//! The `#[no_mangle]` of these functions is on with the Cargo feature `fmi3` only, so a cdylib
//! built without it exports no `fmi3*` symbol; the rlib always has the functions.
#![deny(unsafe_op_in_unsafe_fn)]
// The C names (functions, types, enum constants) are the standard's.
#![allow(non_snake_case, non_upper_case_globals, non_camel_case_types)]

/// Exported functions whose body runs through [`guard::guarded`]: under the function's own
/// name, in the call states `call_state::$states`, on the instance behind its first argument.
macro_rules! guarded_exports {
    ($(
        $(#[$doc:meta])*
        pub unsafe extern "C" fn $name:ident($($arg:ident: $ty:ty),* $(,)?) in $states:ident
            => $body:expr;
    )+) => {$(
        $(#[$doc])*
        ///
        /// # Safety
        /// See the module documentation of `exports`.
        #[cfg_attr(feature = "fmi3", no_mangle)]
        pub unsafe extern "C" fn $name(
            instance: $crate::fmi3::c_types::fmi3Instance,
            $($arg: $ty),*
        ) -> $crate::fmi3::c_types::fmi3Status {
            // SAFETY: see the module documentation of `exports`.
            unsafe {
                $crate::fmi3::guard::guarded(
                    instance,
                    stringify!($name),
                    $crate::fmi3::call_state::$states,
                    $body,
                )
            }
        }
    )+};
}

mod c_types;
mod call_state;
mod exports;
mod exports_other;
mod exports_values;
mod fmu_state;
mod guard;
mod instance;
mod instantiate;
mod logging;
mod model;
mod slices;

pub use c_types::*;
pub use exports::*;
pub use exports_other::*;
pub use exports_values::*;
pub use model::Fmi3Model;
