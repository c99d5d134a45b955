//! What the master tells its runner: the [`Phase`] it is in, why it stops ([`StopReason`] asked
//! for, [`StopCause`] found), what it noticed on the way ([`Notice`]), transport events in
//! ([`BusEvent`]), counters ([`Counters`]) and the final [`ExitReport`].
//!
//! Everything the cycle writes is `Copy` and refers to drives and joints by index, so that a fault
//! found in the cycle costs no allocation; names are resolved once, in the [`ExitReport`].

use std::fmt;

use rmc_can::cia402::ObjectAddress;
use rmc_can::transport::{BusErrorReport, BusState};

/// Where the master is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Phase {
    /// NMT reset communication sent; waiting for every CiA 402 drive's boot-up (and a reply of
    /// every MIT motor).
    Booting,
    /// SDO configuration of the CiA 402 drives (each write read back).
    Configuring,
    /// NMT start sent, SYNC running; fault resets, the enable sequence 0x06 → 0x07 → 0x0F, MIT
    /// motor mode.
    Enabling,
    /// Control cycles: the controller drives the arm.
    Running,
    /// A stop in progress (hold or quick stop, then disable, then NMT pre-operational).
    Stopping,
    /// Stopped after running (or after a stop during enabling); see [`crate::Master::exit_report`].
    Stopped,
    /// Start-up failed, nothing enabled, every drive left disabled; see
    /// [`crate::Master::exit_report`].
    Failed,
}

impl Phase {
    /// Whether the master is done ([`Phase::Stopped`] or [`Phase::Failed`]).
    #[must_use]
    pub const fn is_done(self) -> bool {
        matches!(self, Self::Stopped | Self::Failed)
    }

    /// Whether control cycles (SYNC) run: enabling, running, stopping.
    #[must_use]
    pub const fn cycles_run(self) -> bool {
        matches!(self, Self::Enabling | Self::Running | Self::Stopping)
    }

    /// Lower-case name.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::Booting => "booting",
            Self::Configuring => "configuring",
            Self::Enabling => "enabling",
            Self::Running => "running",
            Self::Stopping => "stopping",
            Self::Stopped => "stopped",
            Self::Failed => "failed",
        }
    }
}

/// Why the runner asks for an orderly stop ([`crate::Master::request_stop`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StopReason {
    /// Ctrl-C / SIGTERM.
    Interrupted,
    /// The end of `--duration`.
    DurationElapsed,
    /// The runner failed (I/O error, telemetry) and asks for a stop.
    Runner,
}

/// A step of the start-up, for the error that names the node and the step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StartupStep {
    /// Waiting for the boot-up frame after NMT reset communication.
    BootUp,
    /// Waiting for an MIT motor's reply (to exit-motor-mode, sent to check that it is there).
    MitReply,
    /// An SDO transfer of the configuration.
    Sdo {
        /// The object.
        object: ObjectAddress,
        /// Its name.
        what: &'static str,
        /// A write (`true`) or its read-back / a read (`false`).
        write: bool,
    },
    /// Waiting for the first TPDO1/TPDO2 after NMT start.
    FirstFeedback,
    /// Fault reset (controlword bit 7 rising edge) until the drive leaves Fault.
    FaultReset,
    /// Controlword 0x06 until ready to switch on.
    Shutdown,
    /// Controlword 0x07 until switched on.
    SwitchOn,
    /// Controlword 0x0F until operation enabled.
    EnableOperation,
    /// The reference (trajectory) checked against the measured position at enable.
    Reference,
}

impl fmt::Display for StartupStep {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::BootUp => f.write_str("boot-up after NMT reset communication"),
            Self::MitReply => f.write_str("MIT reply (motor present)"),
            Self::Sdo { object, what, write } => write!(
                f,
                "SDO {} 0x{:04X}:{} ({what})",
                if *write { "write" } else { "read" },
                object.index,
                object.subindex
            ),
            Self::FirstFeedback => f.write_str("first TPDO1/TPDO2 after NMT start"),
            Self::FaultReset => f.write_str("fault reset (controlword 0x00 then 0x80)"),
            Self::Shutdown => f.write_str("shutdown (controlword 0x06 → ready to switch on)"),
            Self::SwitchOn => f.write_str("switch on (controlword 0x07 → switched on)"),
            Self::EnableOperation => f.write_str("enable operation (controlword 0x0F → operation enabled)"),
            Self::Reference => f.write_str("trajectory start check"),
        }
    }
}

/// What a drive answered wrongly during start-up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Refusal {
    /// No answer in time.
    Timeout,
    /// The drive aborted the SDO transfer with this CiA 301 abort code.
    SdoAbort {
        /// Abort code.
        code: u32,
    },
    /// The value read back (or read) is not the one expected.
    Mismatch {
        /// Expected.
        expected: i64,
        /// Read.
        actual: i64,
    },
    /// The drive is in a state the step cannot leave (e.g. Fault again after a reset).
    State {
        /// Its statusword.
        statusword: u16,
    },
    /// The trajectory starts farther than the tolerance from the measured position.
    StartFar {
        /// Model joint index.
        joint: usize,
        /// The trajectory's first point, rad (m).
        start: f64,
        /// The measured position, rad (m).
        measured: f64,
        /// The tolerance, rad (m).
        tolerance: f64,
    },
}

impl fmt::Display for Refusal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Timeout => f.write_str("no answer in time"),
            Self::SdoAbort { code } => {
                write!(f, "SDO abort 0x{code:08X} ({})", rmc_can::cia402::AbortCode(*code).description())
            }
            Self::Mismatch { expected, actual } => write!(f, "expected {expected}, read {actual}"),
            Self::State { statusword } => write!(f, "statusword 0x{statusword:04X}"),
            Self::StartFar { joint, start, measured, tolerance } => write!(
                f,
                "joint {} starts at {start:.4} but is measured at {measured:.4} (more than {tolerance} away)",
                joint + 1
            ),
        }
    }
}

/// Why the master stopped (or failed); drives and joints by index (configuration order for
/// drives, model order for joints), named in the [`ExitReport`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StopCause {
    /// An orderly stop asked for.
    Requested(StopReason),
    /// A start-up step did not succeed on drive `drive`.
    Startup {
        /// Drive index.
        drive: usize,
        /// The step.
        step: StartupStep,
        /// What went wrong.
        refusal: Refusal,
    },
    /// No feedback from `drive` for `cycles` consecutive cycles.
    FeedbackTimeout {
        /// Drive index.
        drive: usize,
        /// Cycles without feedback.
        cycles: u32,
    },
    /// An EMCY with an error code from `drive`.
    Emcy {
        /// Drive index.
        drive: usize,
        /// Error code.
        code: u16,
        /// Error register.
        register: u8,
    },
    /// A statusword in Fault / fault reaction active.
    DriveFault {
        /// Drive index.
        drive: usize,
        /// The statusword.
        statusword: u16,
    },
    /// The drive left operation enabled without being told (e.g. its own quick stop on a lost
    /// heartbeat).
    DriveDisabled {
        /// Drive index.
        drive: usize,
        /// The statusword.
        statusword: u16,
    },
    /// A drive's heartbeat says it left NMT operational (pre-operational or stopped) while cycles
    /// run: its PDOs have stopped.
    NmtState {
        /// Drive index.
        drive: usize,
        /// The NMT state its heartbeat reports.
        state: rmc_can::cia402::NodeState,
    },
    /// No heartbeat from a CiA 402 drive for three of its producer periods (`drive_heartbeat_ms`)
    /// while cycles run.
    HeartbeatLost {
        /// Drive index.
        drive: usize,
        /// Time since its last heartbeat, ms.
        ms: u64,
    },
    /// A boot-up frame from a running drive: it rebooted.
    Rebooted {
        /// Drive index.
        drive: usize,
    },
    /// Bus `bus` went bus-off.
    BusOff {
        /// Bus index.
        bus: usize,
    },
    /// The transmit queue of bus `bus` is full (ENOBUFS): commands are not going out.
    TxQueueFull {
        /// Bus index.
        bus: usize,
    },
    /// The controller failed (a non-finite torque or an error); the hold torque was sent instead.
    Controller {
        /// Model joint index of the first non-finite torque, if that was the failure.
        joint: Option<usize>,
    },
    /// A joint faster than `[safety] max_velocity` (or its URDF velocity limit).
    VelocityLimit {
        /// Model joint index.
        joint: usize,
        /// Measured velocity, rad/s.
        qd: f64,
    },
    /// A joint beyond its URDF position limit.
    PositionLimit {
        /// Model joint index.
        joint: usize,
        /// Measured position, rad.
        q: f64,
    },
}

impl StopCause {
    /// Whether this is an orderly stop asked for (exit status 0).
    #[must_use]
    pub const fn is_requested(&self) -> bool {
        matches!(self, Self::Requested(_))
    }

    /// The drive concerned, if one.
    #[must_use]
    pub const fn drive(&self) -> Option<usize> {
        match self {
            Self::Startup { drive, .. }
            | Self::FeedbackTimeout { drive, .. }
            | Self::Emcy { drive, .. }
            | Self::DriveFault { drive, .. }
            | Self::DriveDisabled { drive, .. }
            | Self::NmtState { drive, .. }
            | Self::HeartbeatLost { drive, .. }
            | Self::Rebooted { drive } => Some(*drive),
            _ => None,
        }
    }
}

/// Something the master noticed that is reported, not a stop.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NoticeKind {
    /// EMCY 0x0000 (error reset / no error).
    EmcyReset {
        /// Error register.
        register: u8,
    },
    /// An EMCY with an error code before any drive was enabled (a drive found in Fault is reset
    /// at enable).
    Emcy {
        /// Error code.
        code: u16,
        /// Error register.
        register: u8,
    },
    /// The drive was in Fault at start-up and was reset.
    FaultReset,
    /// Statusword warning bit 7 set.
    Warning {
        /// The statusword.
        statusword: u16,
    },
    /// Statusword warning bit 7 cleared.
    WarningCleared,
    /// A boot-up frame (the drive rebooted) after the stop had begun for another cause.
    BootUp,
    /// A frame for this drive did not decode (wrong length); ignored.
    Malformed {
        /// CAN id.
        id: u16,
    },
}

/// A [`NoticeKind`] on a drive at a cycle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Notice {
    /// Control cycles since NMT start.
    pub cycle: u64,
    /// Drive index (configuration order).
    pub drive: usize,
    /// What.
    pub kind: NoticeKind,
}

/// Transport events the runner hands to [`crate::Master::bus_event`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BusEvent {
    /// The controller went bus-off: stop.
    BusOff,
    /// `send` returned ENOBUFS (the transmit queue is full): stop.
    TxQueueFull,
    /// Error passive (counted).
    ErrorPassive,
    /// Error warning (counted).
    ErrorWarning,
    /// Back to error active / restarted (counted).
    Active,
    /// A receive or transmit buffer overflowed: frames lost (counted).
    Overflow,
    /// Any other error frame (counted).
    Other,
}

impl BusEvent {
    /// The event of a decoded SocketCAN error frame.
    #[must_use]
    pub fn from_report(report: &BusErrorReport) -> Self {
        match report.state {
            Some(BusState::BusOff) => Self::BusOff,
            Some(BusState::Passive) => Self::ErrorPassive,
            Some(BusState::Warning) => Self::ErrorWarning,
            Some(BusState::Active) => Self::Active,
            None if report.overflow() => Self::Overflow,
            None => Self::Other,
        }
    }
}

/// Counters of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Counters {
    /// Control cycles run (SYNC periods since NMT start).
    pub cycles: u64,
    /// Deadlines skipped because `poll` came late by more than a period (never caught up).
    pub overruns: u64,
    /// Feedback frames expected in a cycle and not received (TPDO1, TPDO2, MIT reply).
    pub frames_lost: u64,
    /// Frames for a configured node that did not decode (wrong length, bad content); ignored.
    pub malformed: u64,
    /// Frames for no configured node, or of a kind the master does not use; ignored.
    pub ignored: u64,
    /// Frames the sink refused (full).
    pub not_sent: u64,
    /// Bus error events (passive, warning, overflow, other).
    pub bus_errors: u64,
    /// Notices dropped because the notice buffer was full.
    pub notices_dropped: u64,
}

/// The report of a finished run: why, when, what was counted and noticed, one line per drive.
#[derive(Debug, Clone, PartialEq)]
pub struct ExitReport {
    /// Why it ended.
    pub cause: StopCause,
    /// A human-readable sentence naming the drive (joint, bus, node) and step or fault.
    pub message: String,
    /// The drives' last known states, one line each (`joint (bus node N): state`).
    pub drives: Vec<String>,
    /// Counters.
    pub counters: Counters,
    /// Notices (EMCY 0x0000, warnings, fault resets, malformed frames), in order.
    pub notices: Vec<Notice>,
}

impl ExitReport {
    /// Process exit status: 0 for an orderly stop asked for, 1 for a stop on a fault, 2 for a
    /// failed start-up.
    #[must_use]
    pub fn exit_code(&self) -> i32 {
        match self.cause {
            StopCause::Requested(_) => 0,
            StopCause::Startup { .. } => 2,
            _ => 1,
        }
    }
}

impl fmt::Display for ExitReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "{}", self.message)?;
        for d in &self.drives {
            writeln!(f, "  {d}")?;
        }
        let c = &self.counters;
        write!(
            f,
            "  {} cycles, {} overruns, {} feedback frames lost, {} malformed, {} ignored, {} not sent, {} bus errors",
            c.cycles, c.overruns, c.frames_lost, c.malformed, c.ignored, c.not_sent, c.bus_errors
        )
    }
}
