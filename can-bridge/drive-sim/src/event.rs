//! What the simulator reports besides frames: state changes and faults, for a log.

use std::fmt;

use crate::fault::FaultSpec;
use crate::stop::{StopCause, StopReaction};
use rmc_can::cia402::{DriveState, Emcy, NodeState};

/// Something that happened to one simulated drive.
#[derive(Debug, Clone, PartialEq)]
pub struct SimEvent {
    /// Simulated time, s.
    pub t_s: f64,
    /// Bus index (order of the configuration's `[[bus]]` tables).
    pub bus: usize,
    /// Bus interface name.
    pub interface: String,
    /// Node id (CiA 402) or motor id (MIT).
    pub node: u8,
    /// Joint name.
    pub joint: String,
    /// What happened.
    pub kind: EventKind,
}

/// The kinds of [`SimEvent`].
#[derive(Debug, Clone, PartialEq)]
pub enum EventKind {
    /// Boot-up frame sent; the node is now pre-operational.
    BootUp,
    /// NMT state change.
    Nmt {
        /// Before.
        from: NodeState,
        /// After.
        to: NodeState,
    },
    /// CiA 402 power state change.
    DriveState {
        /// Before.
        from: DriveState,
        /// After.
        to: DriveState,
    },
    /// A scheduled fault took effect on this node.
    FaultInjected {
        /// The fault.
        spec: FaultSpec,
    },
    /// A scheduled fault does not apply to this node's protocol.
    FaultIgnored {
        /// The fault.
        spec: FaultSpec,
        /// Why.
        reason: &'static str,
    },
    /// An EMCY was sent (code 0x0000: errors reset).
    EmcySent {
        /// Error code.
        code: u16,
        /// Error register 0x1001.
        register: u8,
    },
    /// The consumed heartbeat of `master` stopped for longer than `timeout_ms` (simulated time
    /// plus the wall-clock time without cycles).
    HeartbeatLost {
        /// Monitored node.
        master: u8,
        /// Consumer time 0x1016, ms.
        timeout_ms: u16,
    },
    /// The consumed heartbeat is back.
    HeartbeatResumed {
        /// Monitored node.
        master: u8,
    },
    /// MIT motor mode entered or left.
    MotorMode {
        /// Now in motor mode.
        on: bool,
    },
    /// MIT set-zero: the current position now reads 0.
    ZeroSet,
    /// MIT command timeout: torque zeroed.
    CommandTimeout {
        /// Control periods without a command (cycles plus wall-clock time without cycles,
        /// rounded down).
        cycles: u32,
    },
    /// MIT commands arrive again after a timeout.
    CommandsResumed,
    /// The node rebooted (fault injection); silent for `offline_ms` before its boot-up.
    Rebooted {
        /// Time off line, ms (simulated).
        offline_ms: u64,
    },
    /// A CiA 402 stop reaction started ([`crate::stop`]).
    StopReaction {
        /// Why.
        cause: StopCause,
        /// What the power stage does.
        reaction: StopReaction,
    },
    /// The holding brake engaged (holds) or released, after its delay.
    Brake {
        /// Now holding.
        engaged: bool,
    },
}

/// A lower-case name of a CiA 402 state.
#[must_use]
pub fn drive_state_name(s: DriveState) -> &'static str {
    match s {
        DriveState::NotReadyToSwitchOn => "not ready to switch on",
        DriveState::SwitchOnDisabled => "switch on disabled",
        DriveState::ReadyToSwitchOn => "ready to switch on",
        DriveState::SwitchedOn => "switched on",
        DriveState::OperationEnabled => "operation enabled",
        DriveState::QuickStopActive => "quick stop active",
        DriveState::FaultReactionActive => "fault reaction active",
        DriveState::Fault => "fault",
    }
}

/// A lower-case name of an NMT state.
#[must_use]
pub fn nmt_state_name(s: NodeState) -> &'static str {
    match s {
        NodeState::BootUp => "boot-up",
        NodeState::Stopped => "stopped",
        NodeState::Operational => "operational",
        NodeState::PreOperational => "pre-operational",
    }
}

impl fmt::Display for EventKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::BootUp => f.write_str("boot-up sent, pre-operational"),
            Self::Nmt { from, to } => {
                write!(f, "NMT {} -> {}", nmt_state_name(*from), nmt_state_name(*to))
            }
            Self::DriveState { from, to } => write!(f, "{} -> {}", drive_state_name(*from), drive_state_name(*to)),
            Self::FaultInjected { spec } => write!(f, "fault {spec} injected"),
            Self::FaultIgnored { spec, reason } => write!(f, "fault {spec} ignored: {reason}"),
            Self::EmcySent { code, register } => {
                write!(f, "EMCY 0x{code:04X} ({}), error register 0x{register:02X}", Emcy::description(*code))
            }
            Self::HeartbeatLost { master, timeout_ms } => {
                write!(f, "heartbeat of node {master} lost (> {timeout_ms} ms): EMCY 0x8130, 0x6007 / 0x1029 reactions")
            }
            Self::HeartbeatResumed { master } => write!(f, "heartbeat of node {master} back"),
            Self::MotorMode { on: true } => f.write_str("MIT motor mode on"),
            Self::MotorMode { on: false } => f.write_str("MIT motor mode off (brake)"),
            Self::ZeroSet => f.write_str("MIT zero set at the current position"),
            Self::CommandTimeout { cycles } => {
                write!(f, "no MIT command for {cycles} cycles: torque zeroed")
            }
            Self::CommandsResumed => f.write_str("MIT commands resumed"),
            Self::Rebooted { offline_ms } => write!(f, "rebooted (off line for {offline_ms} ms)"),
            Self::StopReaction { cause, reaction } => write!(f, "{}: {}", cause.name(), reaction.name()),
            Self::Brake { engaged: true } => f.write_str("brake engaged"),
            Self::Brake { engaged: false } => f.write_str("brake released"),
        }
    }
}

impl fmt::Display for SimEvent {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "t={:.3} s {} node {} ({}): {}", self.t_s, self.interface, self.node, self.joint, self.kind)
    }
}
