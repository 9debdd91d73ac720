//! The logger core of both layers: the declared log categories, which of them are enabled
//! (`fmi2SetDebugLogging` / `fmi3SetDebugLogging`), and the message text. Each layer supplies
//! a [`LogSink`] that calls its importer's callback, the one place with `unsafe`.
//!
//! Messages reach the sink as complete C strings; the fmi2 sink passes them as the argument of
//! a `"%s"` format, never as the format itself.

use std::ffi::CStr;
use std::ffi::CString;

use crate::fmi_common::status::{Failure, Status};
use crate::models::LogCategory;

/// The log categories declared in every modelDescription.xml.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    /// Messages logged with status Warning or Discard.
    StatusWarning,
    /// Messages logged with status Error or Fatal, including rejected calls.
    StatusError,
    /// Debug messages.
    All,
    /// The safety controller modified the control or changed its status.
    SafetyIntervention,
}

impl Category {
    /// Every category, in the order of the modelDescription's `<LogCategories>`.
    pub const ALL: [Category; 4] = [
        Category::StatusWarning,
        Category::StatusError,
        Category::All,
        Category::SafetyIntervention,
    ];

    /// The name used in the modelDescription and in `fmi2SetDebugLogging`.
    pub fn name(self) -> &'static str {
        self.c_name().to_str().expect("ASCII category name")
    }

    /// The description written to the modelDescription.
    pub fn description(self) -> &'static str {
        match self {
            Category::StatusWarning => "Warnings: the model continues but the user should look",
            Category::StatusError => "Errors: rejected calls, arguments and values",
            Category::All => "Everything else (debug)",
            Category::SafetyIntervention => {
                "The safety controller modified the control or changed its status"
            }
        }
    }

    /// The name as a C string, as the callbacks receive it.
    pub fn c_name(self) -> &'static CStr {
        match self {
            Category::StatusWarning => c"logStatusWarning",
            Category::StatusError => c"logStatusError",
            Category::All => c"logAll",
            Category::SafetyIntervention => c"logSafetyIntervention",
        }
    }

    fn from_name(name: &[u8]) -> Option<Category> {
        Category::ALL
            .into_iter()
            .find(|c| c.c_name().to_bytes() == name)
    }

    /// The category and logger status of a message a model produced.
    pub fn of_model(category: LogCategory) -> (Category, Status) {
        match category {
            LogCategory::Warning => (Category::StatusWarning, Status::Warning),
            LogCategory::Error => (Category::StatusError, Status::Error),
            LogCategory::SafetyIntervention => (Category::SafetyIntervention, Status::Ok),
            LogCategory::All => (Category::All, Status::Ok),
        }
    }

    /// The category a failure of the given status is logged in.
    pub fn of_status(status: Status) -> Category {
        if status >= Status::Error {
            Category::StatusError
        } else {
            Category::StatusWarning
        }
    }
}

/// Where a layer's messages go: the importer's callback, called with one finished message.
pub trait LogSink {
    /// Pass one message of this status and category to the importer.
    fn send(&self, status: Status, category: &CStr, message: &CStr);
}

/// A sink plus the enabled categories of one instance.
pub struct Logger<S> {
    sink: Option<S>,
    enabled: [bool; Category::ALL.len()],
}

impl<S: LogSink> Logger<S> {
    /// A logger for one instance. Like the Reference FMUs, errors are logged even when
    /// `logging_on` is false (they are not debug logging); the other categories follow
    /// `logging_on` until `SetDebugLogging` changes them.
    pub fn new(sink: Option<S>, logging_on: bool) -> Logger<S> {
        let mut enabled = [logging_on; Category::ALL.len()];
        enabled[Category::StatusError as usize] = true;
        Logger { sink, enabled }
    }

    /// A logger that never calls anything (no callback given).
    pub fn silent() -> Logger<S> {
        Logger::new(None, false)
    }

    /// Whether a message of this category reaches the importer.
    pub fn is_enabled(&self, category: Category) -> bool {
        self.sink.is_some() && self.enabled[category as usize]
    }

    /// Send one message; nothing is allocated when the category is off.
    pub fn log(&self, status: Status, category: Category, message: &str) {
        let Some(sink) = &self.sink else {
            return;
        };
        if !self.enabled[category as usize] {
            return;
        }
        sink.send(status, category.c_name(), &c_text(message));
    }

    /// Log a refused call as `"<function>: <reason>"`.
    pub fn log_failure(&self, function: &str, failure: &Failure) {
        let category = Category::of_status(failure.status);
        if self.is_enabled(category) {
            self.log(
                failure.status,
                category,
                &format!("{function}: {}", failure.message),
            );
        }
    }

    /// `SetDebugLogging`: no categories means all of them; all names are checked before any
    /// flag changes. `None` in `categories` stands for a NULL entry.
    pub fn set_debug_logging(
        &mut self,
        logging_on: bool,
        categories: &[Option<&CStr>],
    ) -> Result<(), String> {
        if categories.is_empty() {
            self.enabled = [logging_on; Category::ALL.len()];
            return Ok(());
        }
        let mut chosen = Vec::with_capacity(categories.len());
        for (i, name) in categories.iter().enumerate() {
            let Some(name) = name else {
                return Err(format!("categories[{i}] is NULL"));
            };
            let Some(category) = Category::from_name(name.to_bytes()) else {
                return Err(format!(
                    "unknown log category '{}' in categories[{i}] (known: {})",
                    name.to_string_lossy(),
                    Category::ALL.map(Category::name).join(", ")
                ));
            };
            chosen.push(category);
        }
        for category in chosen {
            self.enabled[category as usize] = logging_on;
        }
        Ok(())
    }
}

/// A C string of `message`, with interior NUL bytes (which would cut it short) shown as `?`.
pub fn c_text(message: &str) -> CString {
    CString::new(message.replace('\0', "?")).expect("NUL bytes were replaced")
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::RefCell;

    #[derive(Default)]
    struct Collect(RefCell<Vec<(Status, String, String)>>);

    impl LogSink for &Collect {
        fn send(&self, status: Status, category: &CStr, message: &CStr) {
            self.0.borrow_mut().push((
                status,
                category.to_string_lossy().into_owned(),
                message.to_string_lossy().into_owned(),
            ));
        }
    }

    #[test]
    fn set_debug_logging_checks_every_name_first() {
        let mut logger = Logger::<&Collect>::silent();
        logger.enabled = [false; 4];
        let err = logger
            .set_debug_logging(true, &[Some(c"logAll"), Some(c"logNope")])
            .unwrap_err();
        assert!(err.contains("logNope"), "{err}");
        assert_eq!(logger.enabled, [false; 4], "nothing changes on error");
        assert!(logger
            .set_debug_logging(true, &[Some(c"logAll"), None])
            .is_err());
        logger
            .set_debug_logging(true, &[Some(c"logSafetyIntervention")])
            .unwrap();
        assert_eq!(logger.enabled, [false, false, false, true]);
        logger.set_debug_logging(true, &[]).unwrap();
        assert_eq!(logger.enabled, [true; 4]);
        logger.set_debug_logging(false, &[]).unwrap();
        assert_eq!(logger.enabled, [false; 4]);
    }

    #[test]
    fn interior_nul_does_not_truncate() {
        assert_eq!(c_text("a\0b").as_bytes(), b"a?b");
    }

    #[test]
    fn errors_pass_with_logging_off_and_failures_name_the_function() {
        let collect = Collect::default();
        let logger = Logger::new(Some(&collect), false);
        logger.log(Status::Ok, Category::All, "debug, dropped");
        logger.log_failure("fmiXDoStep", &Failure::error("why"));
        let records = collect.0.take();
        assert_eq!(
            records,
            vec![(
                Status::Error,
                "logStatusError".to_owned(),
                "fmiXDoStep: why".to_owned()
            )]
        );
    }
}
