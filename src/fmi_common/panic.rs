//! The panic boundary of every exported function: a panic inside a guarded call is caught,
//! its message kept for the FMI logger, and never printed or unwound into the importer.

use std::cell::{Cell, RefCell};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::Once;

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_panic_becomes_its_message_and_the_depth_is_restored() {
        install_panic_hook();
        assert_eq!(catch_panic(|| 7), Ok(7));
        let err = catch_panic(|| -> u8 { panic!("inner {}", 42) }).unwrap_err();
        assert!(err.contains("inner 42"), "{err}");
        assert_eq!(GUARD_DEPTH.with(Cell::get), 0);
        // Nested guards unwind to the innermost one only.
        let outer = catch_panic(|| catch_panic(|| panic!("deep")).is_err());
        assert_eq!(outer, Ok(true));
        assert_eq!(GUARD_DEPTH.with(Cell::get), 0);
    }
}
