//! Status values and logging through the importer's `fmi2CallbackLogger`.
//!
//! The message is always passed as the argument of a `"%s"` format, never as the format itself,
//! so a `%` in a variable name or an error text cannot be misread by the importer's `printf`.

use std::ffi::{c_char, CStr, CString};

use super::c_types::{
    fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Status, fmi2Status_fmi2Discard,
    fmi2Status_fmi2Error, fmi2Status_fmi2Fatal, fmi2Status_fmi2OK, fmi2Status_fmi2Warning,
};

use crate::models::LogCategory;

/// An FMI status, ordered by severity so that merging is `max`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    /// fmi2OK.
    Ok,
    /// fmi2Warning.
    Warning,
    /// fmi2Discard.
    Discard,
    /// fmi2Error.
    Error,
    /// fmi2Fatal.
    Fatal,
}

impl Status {
    /// The more severe of two statuses: the one status-merging rule of this layer.
    pub fn merge(self, other: Status) -> Status {
        self.max(other)
    }

    /// The C value.
    pub fn to_fmi(self) -> fmi2Status {
        match self {
            Status::Ok => fmi2Status_fmi2OK,
            Status::Warning => fmi2Status_fmi2Warning,
            Status::Discard => fmi2Status_fmi2Discard,
            Status::Error => fmi2Status_fmi2Error,
            Status::Fatal => fmi2Status_fmi2Fatal,
        }
    }
}

/// The log categories declared in every modelDescription.xml.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    /// Messages logged with status fmi2Warning or fmi2Discard.
    StatusWarning,
    /// Messages logged with status fmi2Error or fmi2Fatal, including rejected calls.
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

    fn c_name(self) -> &'static CStr {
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

/// The importer's logger plus what it needs: environment, instance name, enabled categories.
pub struct Logger {
    callback: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
    instance_name: CString,
    enabled: [bool; Category::ALL.len()],
}

impl Logger {
    /// A logger for one instance. Like the Reference FMUs, errors are logged even when
    /// `logging_on` is false (they are not debug logging); the other categories follow
    /// `logging_on` until `fmi2SetDebugLogging` changes them.
    ///
    /// # Safety
    /// `callback`, if any, must be callable with `environment` for the instance's lifetime, as
    /// fmi2Instantiate's contract says.
    pub unsafe fn new(
        callback: fmi2CallbackLogger,
        environment: fmi2ComponentEnvironment,
        instance_name: CString,
        logging_on: bool,
    ) -> Logger {
        let mut enabled = [logging_on; Category::ALL.len()];
        enabled[Category::StatusError as usize] = true;
        Logger {
            callback,
            environment,
            instance_name,
            enabled,
        }
    }

    /// A logger that never calls anything (no callback given).
    pub fn silent(instance_name: CString) -> Logger {
        // SAFETY: without a callback nothing is ever called.
        unsafe { Logger::new(None, std::ptr::null_mut(), instance_name, false) }
    }

    /// Whether a message of this category reaches the importer.
    pub fn is_enabled(&self, category: Category) -> bool {
        self.callback.is_some() && self.enabled[category as usize]
    }

    /// Send one message; nothing is allocated when the category is off.
    pub fn log(&self, status: Status, category: Category, message: &str) {
        let Some(callback) = self.callback else {
            return;
        };
        if !self.enabled[category as usize] {
            return;
        }
        let text = c_text(message);
        // SAFETY: the importer guaranteed the callback for the instance's lifetime (see `new`);
        // every pointer argument is a valid NUL-terminated string that outlives the call, and the
        // message goes through "%s" so the importer's printf reads exactly one string argument.
        unsafe {
            callback(
                self.environment,
                self.instance_name.as_ptr(),
                status.to_fmi(),
                category.c_name().as_ptr(),
                c"%s".as_ptr(),
                text.as_ptr(),
            );
        }
    }

    /// `fmi2SetDebugLogging`: no categories means all of them; all names are checked before any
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
fn c_text(message: &str) -> CString {
    CString::new(message.replace('\0', "?")).expect("NUL bytes were replaced")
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn merge_takes_the_most_severe() {
        assert_eq!(Status::Ok.merge(Status::Warning), Status::Warning);
        assert_eq!(Status::Error.merge(Status::Warning), Status::Error);
        assert_eq!(Status::Fatal.merge(Status::Error), Status::Fatal);
        // Severity order equals the numeric order of the C enum.
        let order = [
            Status::Ok,
            Status::Warning,
            Status::Discard,
            Status::Error,
            Status::Fatal,
        ];
        for pair in order.windows(2) {
            assert!(pair[0].to_fmi() < pair[1].to_fmi());
        }
    }

    #[test]
    fn set_debug_logging_checks_every_name_first() {
        let mut logger = Logger::silent(c"x".into());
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
}
