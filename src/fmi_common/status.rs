//! The status of an FMI call, its merging rule, and the refusal every layer logs and answers.

use std::ffi::c_uint;

use crate::models::ModelError;

/// An FMI status, ordered by severity so that merging is `max`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    /// fmi2OK / fmi3OK.
    Ok,
    /// fmi2Warning / fmi3Warning.
    Warning,
    /// fmi2Discard / fmi3Discard.
    Discard,
    /// fmi2Error / fmi3Error.
    Error,
    /// fmi2Fatal / fmi3Fatal.
    Fatal,
}

impl Status {
    /// The more severe of two statuses: the one status-merging rule of both layers.
    pub fn merge(self, other: Status) -> Status {
        self.max(other)
    }

    /// The C value, the same in `fmi2Status` and `fmi3Status` (OK 0 to Fatal 4; the header
    /// tests check both enums).
    pub fn to_fmi(self) -> c_uint {
        match self {
            Status::Ok => 0,
            Status::Warning => 1,
            Status::Discard => 2,
            Status::Error => 3,
            Status::Fatal => 4,
        }
    }
}

/// Why a call was refused: the status to answer and the reason to log.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    /// Error, or Discard for the fmi2 status queries.
    pub status: Status,
    /// The reason, without the function name (the guard prefixes it).
    pub message: String,
}

impl Failure {
    /// An Error with this reason.
    pub fn error(message: impl Into<String>) -> Failure {
        Failure {
            status: Status::Error,
            message: message.into(),
        }
    }

    /// A Discard with this reason.
    pub fn discard(message: impl Into<String>) -> Failure {
        Failure {
            status: Status::Discard,
            message: message.into(),
        }
    }
}

impl From<ModelError> for Failure {
    fn from(e: ModelError) -> Failure {
        Failure::error(e.to_string())
    }
}

/// What every instance method answers.
pub type CallResult = Result<Status, Failure>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn merge_takes_the_most_severe() {
        assert_eq!(Status::Ok.merge(Status::Warning), Status::Warning);
        assert_eq!(Status::Error.merge(Status::Warning), Status::Error);
        assert_eq!(Status::Fatal.merge(Status::Error), Status::Fatal);
        // Severity order equals the numeric order of the C enums.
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
}
