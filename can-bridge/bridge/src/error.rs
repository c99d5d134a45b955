//! The crate's errors: what keeps a [`Master`](crate::Master) from being built. Failures at run
//! time (a drive that does not answer, a fault) are not errors but the
//! [`ExitReport`](crate::ExitReport) of [`Phase::Failed`](crate::Phase::Failed) or
//! [`Phase::Stopped`](crate::Phase::Stopped).

/// Why a [`Master`](crate::Master) cannot be built.
#[derive(Debug, thiserror::Error)]
pub enum BridgeError {
    /// The bridge configuration is invalid for this arm (values, coverage, CAN ids, bus load).
    #[error("bridge configuration: {source}")]
    Config {
        /// The problem.
        #[from]
        source: rmc_can::ConfigError,
    },
    /// A configuration value the master needs is missing or unusable.
    #[error("joint `{joint}`: {reason}")]
    Joint {
        /// The joint.
        joint: String,
        /// What is wrong.
        reason: String,
    },
    /// The controller, model or reference cannot be used (sizes, rate, trajectory).
    #[error("control core: {source}")]
    Core {
        /// The problem.
        #[from]
        source: rmc_core::Error,
    },
    /// An option of [`MasterOptions`](crate::MasterOptions) is out of range.
    #[error("option `{name}` = {value}: {reason}")]
    Option {
        /// The option.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The allowed range.
        reason: &'static str,
    },
}
