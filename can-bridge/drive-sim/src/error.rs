//! Errors of the drive simulator.
//!
//! The simulator sits on both crates — the CAN layer (`rmc-can`) and the dynamics core
//! (`rmc-core`, for the plant) — so it has its own enum that wraps the two and adds what only
//! the simulator can get wrong (options, the mapping of configured joints onto the model, bus
//! interfaces that cannot be opened).

/// Everything that can go wrong when building or running a [`DriveSim`](crate::DriveSim).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The bridge configuration does not fit the arm (or is invalid in itself).
    #[error("configuration: {source}")]
    Config {
        /// The first problem found by [`BridgeConfig::validate`](rmc_can::BridgeConfig::validate).
        source: rmc_can::ConfigError,
    },
    /// The configuration file cannot be read or does not parse (the bridge's tables or the
    /// simulator's `[[fault]]` tables).
    #[error(transparent)]
    ConfigFile(rmc_can::ConfigError),
    /// A fault entry (`[[fault]]` table or `NODE:KIND@T[:ARG]`) is malformed.
    #[error("fault `{spec}`: {reason}")]
    InvalidFault {
        /// The entry as written.
        spec: String,
        /// What is wrong.
        reason: String,
    },
    /// A scheduled fault that does not fit the configuration (no drive has its node id, an
    /// EMCY for an MIT motor).
    #[error("configuration: fault `{spec}`: {reason}")]
    FaultTarget {
        /// The fault, in the CLI form.
        spec: String,
        /// What is wrong.
        reason: String,
    },
    /// A configured joint cannot be simulated.
    #[error("joint `{joint}`: {reason}")]
    Joint {
        /// Joint name.
        joint: String,
        /// What is wrong.
        reason: String,
    },
    /// A simulator option is out of range.
    #[error("simulator option `{name}` = {value}: {reason}")]
    InvalidOption {
        /// Option name (as on the command line).
        name: &'static str,
        /// The value given.
        value: f64,
        /// The allowed range.
        reason: &'static str,
    },
    /// The initial joint positions do not match the arm.
    #[error("initial positions: {actual} values given, the arm has {expected} joints")]
    InitialPositions {
        /// Number of movable joints of the model.
        expected: usize,
        /// Number of values given.
        actual: usize,
    },
    /// The plant (rigid-body simulation) failed, e.g. its state became non-finite.
    #[error("plant: {source}")]
    Plant {
        /// The dynamics core's error.
        #[from]
        source: rmc_core::Error,
    },
    /// A CAN bus interface could not be opened.
    #[error(
        "cannot open CAN interface `{interface}` (bus of {joints}): {source}; is it up? \
         (e.g. `ip link add dev {interface} type vcan && ip link set up {interface}`)"
    )]
    OpenBus {
        /// Interface name.
        interface: String,
        /// The joints configured on it, for the message.
        joints: String,
        /// The transport's error.
        source: rmc_can::TransportError,
    },
    /// A CAN transport failed while running (receive, send, poll).
    #[error("CAN: {source}")]
    Can {
        /// The transport's error.
        #[from]
        source: rmc_can::TransportError,
    },
}

/// Result alias of this crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;
