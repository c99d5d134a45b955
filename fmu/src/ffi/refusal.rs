//! What an instance answers when it does not do what a call asked: the FMI status and the message the
//! logger gets.

use super::types::Fmi2Status;

/// A call not carried out: `fmi2Discard` (the value or step was refused, the instance is unchanged and
/// usable), `fmi2Error` or `fmi2Fatal`, with the message to log.
#[derive(Clone, Debug, PartialEq)]
pub struct Refusal {
    /// The status to return.
    pub status: Fmi2Status,
    /// What to log (names the variable, the value, the rule).
    pub message: String,
}

impl Refusal {
    /// An `fmi2Error`.
    pub fn error(message: impl Into<String>) -> Self {
        Self { status: Fmi2Status::Error, message: message.into() }
    }

    /// An `fmi2Discard`.
    pub fn discard(message: impl Into<String>) -> Self {
        Self { status: Fmi2Status::Discard, message: message.into() }
    }
}

impl From<rmc_core::Error> for Refusal {
    fn from(e: rmc_core::Error) -> Self {
        Refusal::error(e.to_string())
    }
}

impl From<crate::snapshot::SnapshotError> for Refusal {
    fn from(e: crate::snapshot::SnapshotError) -> Self {
        Refusal::error(e.to_string())
    }
}

/// The result of an instance method.
pub type Answer<T = ()> = Result<T, Refusal>;
