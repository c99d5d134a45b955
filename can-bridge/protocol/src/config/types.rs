//! The configuration's types: what `[[bus]]`, `[[joint]]`, `[master]` and `[safety]` hold once
//! parsed ([`super::parse`]) — plain data with the unit conversions a joint's drive needs.

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::cia402::Cia402Scaling;
pub use crate::direction::Direction;
use crate::error::CodecError;
use crate::mit::{MitRanges, MitScaling};

/// Default bus bitrate, bit/s.
pub const DEFAULT_BITRATE: u32 = 1_000_000;
/// Default master node id.
pub const DEFAULT_MASTER_NODE_ID: u8 = 127;
/// Default heartbeat period, ms.
pub const DEFAULT_HEARTBEAT_MS: u16 = 100;
/// The drives' consumer time of the master's heartbeat (0x1016) must be at least this many master
/// heartbeat periods (a single late heartbeat must not stop the arm).
pub const MIN_CONSUMER_PERIODS: u32 = 3;
/// Default control rate, Hz.
pub const DEFAULT_RATE_HZ: u32 = 1000;

/// One CAN bus.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BusConfig {
    /// SocketCAN interface name (`can0`, `vcan0`, ...).
    pub interface: String,
    /// Bitrate, bit/s (classic CAN: at most 1 000 000). Default 1 Mbit/s.
    #[serde(default = "default_bitrate")]
    pub bitrate: u32,
}

fn default_bitrate() -> u32 {
    DEFAULT_BITRATE
}

/// The bridge as a bus master.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MasterConfig {
    /// CANopen node id of the master (1..=127); its heartbeat is 0x700 + id. Default 127.
    pub node_id: u8,
    /// The master's own heartbeat (producer) period, ms: the bridge sends 0x700 + `node_id` every
    /// `heartbeat_ms`, counted in control cycles. Default 100.
    pub heartbeat_ms: u16,
    /// The drives' producer heartbeat period written to their 0x1017, ms; `None` (key absent) =
    /// `heartbeat_ms`. Read it with [`MasterConfig::drive_heartbeat_ms`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub drive_heartbeat_ms: Option<u16>,
    /// The drives' consumer time of the master's heartbeat written to their 0x1016:1, ms: a drive
    /// that hears no master heartbeat for this long stops by itself. `None` =
    /// [`MIN_CONSUMER_PERIODS`] × `heartbeat_ms`; at least that. Read it with
    /// [`MasterConfig::heartbeat_consumer_ms`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub heartbeat_timeout_ms: Option<u16>,
    /// Control cycle / SYNC rate, Hz. Default 1000.
    pub rate_hz: u32,
}

impl Default for MasterConfig {
    fn default() -> Self {
        Self {
            node_id: DEFAULT_MASTER_NODE_ID,
            heartbeat_ms: DEFAULT_HEARTBEAT_MS,
            drive_heartbeat_ms: None,
            heartbeat_timeout_ms: None,
            rate_hz: DEFAULT_RATE_HZ,
        }
    }
}

impl MasterConfig {
    /// The drives' producer heartbeat period (0x1017), ms.
    #[must_use]
    pub fn drive_heartbeat_ms(&self) -> u16 {
        self.drive_heartbeat_ms.unwrap_or(self.heartbeat_ms)
    }

    /// The drives' consumer time of the master's heartbeat (0x1016:1), ms (saturating at
    /// `u16::MAX`).
    #[must_use]
    pub fn heartbeat_consumer_ms(&self) -> u16 {
        self.heartbeat_timeout_ms
            .unwrap_or_else(|| u16::try_from(MIN_CONSUMER_PERIODS * u32::from(self.heartbeat_ms)).unwrap_or(u16::MAX))
    }

    /// The control period, ns (`round(1e9 / rate_hz)`, at least 1).
    #[must_use]
    pub fn period_ns(&self) -> u64 {
        (1e9 / f64::from(self.rate_hz.max(1))).round().max(1.0) as u64
    }
}

/// How joints are stopped on a safety event.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StopMode {
    /// CiA 402 quick stop (controlword 0x02, the drive's 0x605A reaction); MIT: kp = 0, kd > 0
    /// and the gravity torque (never a limp zero).
    #[default]
    QuickStop,
    /// Keep commanding gravity compensation from the last good state, with damping, for
    /// `hold_ms`, then disable (the holding brakes engage).
    Hold,
}

/// Default quick stop option code 0x605A: 2 (quick stop ramp, then switch on disabled).
pub const DEFAULT_QUICK_STOP_OPTION: i16 = 2;
/// Default disable operation option code 0x605C: 1 (slow down, then disable).
pub const DEFAULT_DISABLE_OPERATION_OPTION: i16 = 1;
/// Default fault reaction option code 0x605E: 2 (quick stop ramp).
pub const DEFAULT_FAULT_REACTION_OPTION: i16 = 2;
/// Default abort connection option code 0x6007: 3 (quick stop command).
pub const DEFAULT_ABORT_CONNECTION_OPTION: i16 = 3;
/// Default error behaviour 0x1029:1 (communication error): 0 (enter pre-operational).
pub const DEFAULT_ERROR_BEHAVIOUR: u8 = 0;

/// Safety supervision.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SafetyConfig {
    /// Consecutive cycles without feedback from a joint before stopping. Default 3.
    pub feedback_timeout_cycles: u32,
    /// Stop behaviour. Default quick stop.
    pub stop: StopMode,
    /// Holding time for [`StopMode::Hold`], ms. Default 200.
    pub hold_ms: u32,
    /// Joint velocity limit, rad/s. Default 2.0.
    pub max_velocity: f64,
    /// Distance kept from the URDF position limits, rad. Default 0.05.
    pub soft_limit_margin: f64,
    /// CiA 402 quick stop option code (0x605A) written to every drive: 1..=8 (0, "disable drive
    /// function", lets the axis coast and is refused). Default 2.
    pub quick_stop_option: i16,
    /// Disable operation option code (0x605C): 1 (0, "disable drive function", coasts: refused).
    /// Default 1.
    pub disable_operation_option: i16,
    /// Fault reaction option code (0x605E): 1..=4 (0 coasts: refused). Default 2.
    pub fault_reaction_option: i16,
    /// Abort connection option code (0x6007), the reaction to a lost heartbeat or bus-off: 1
    /// (fault) or 3 (quick stop); 0 (no action) does not stop and 2 (disable voltage) coasts.
    /// Default 3.
    pub abort_connection_option: i16,
    /// Error behaviour on a communication error (0x1029:1): 0 pre-operational, 1 no state change,
    /// 2 stopped (the motion reaction is 0x6007's). Default 0.
    pub error_behaviour: u8,
}

impl Default for SafetyConfig {
    fn default() -> Self {
        Self {
            feedback_timeout_cycles: 3,
            stop: StopMode::QuickStop,
            hold_ms: 200,
            max_velocity: 2.0,
            soft_limit_margin: 0.05,
            quick_stop_option: DEFAULT_QUICK_STOP_OPTION,
            disable_operation_option: DEFAULT_DISABLE_OPERATION_OPTION,
            fault_reaction_option: DEFAULT_FAULT_REACTION_OPTION,
            abort_connection_option: DEFAULT_ABORT_CONNECTION_OPTION,
            error_behaviour: DEFAULT_ERROR_BEHAVIOUR,
        }
    }
}

/// The drive protocol of a joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Protocol {
    /// CANopen CiA 402, cyclic synchronous torque.
    Cia402,
    /// MIT mode.
    Mit,
}

impl Protocol {
    /// TOML name.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::Cia402 => "cia402",
            Self::Mit => "mit",
        }
    }
}

impl fmt::Display for Protocol {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// CiA 402 parameters of a joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cia402Params {
    /// Rated motor torque (0x6076), mN·m.
    pub rated_torque_mnm: u32,
    /// Encoder counts per motor radian.
    pub counts_per_rad: f64,
    /// Velocity actual (0x606C) counts/s per motor rad/s.
    pub velocity_counts_per_rad_s: f64,
}

/// MIT parameters of a joint (all ranges symmetric except Kp/Kd, which start at 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MitParams {
    /// Position range ±p_max, rad.
    pub p_max: f64,
    /// Velocity range ±v_max, rad/s.
    pub v_max: f64,
    /// Command torque range ±t_max, N·m.
    pub t_max: f64,
    /// The motor's own command timeout, ms, as set in the motor (MIT has no heartbeat consumer:
    /// the motor stops by itself when commands stop). Optional in the file; the bridge refuses an
    /// MIT joint without it.
    pub command_timeout_ms: Option<u32>,
    /// Reply torque range ±t_max_reply, N·m.
    pub t_max_reply: f64,
    /// Kp range 0..kp_max, N·m/rad.
    pub kp_max: f64,
    /// Kd range 0..kd_max, N·m·s/rad.
    pub kd_max: f64,
    /// CAN id of the motor's replies (0..=0x7FF).
    pub master_id: u16,
}

impl MitParams {
    /// The field ranges these parameters give; an error for an empty or non-finite range.
    pub fn ranges(&self) -> Result<MitRanges, CodecError> {
        MitRanges::symmetric(self.p_max, self.v_max, self.t_max, self.t_max_reply, self.kp_max, self.kd_max)
    }
}

/// Protocol and protocol-specific parameters of a joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JointProtocol {
    /// CiA 402 drive.
    Cia402(Cia402Params),
    /// MIT-mode motor.
    Mit(MitParams),
}

/// One joint's drive.
#[derive(Debug, Clone, PartialEq)]
pub struct JointConfig {
    /// URDF joint name.
    pub name: String,
    /// Interface of the bus it is on.
    pub bus: String,
    /// Node id (CiA 402) or motor id (MIT), 1..=127.
    pub node_id: u8,
    /// Gear ratio between motor (MIT: motor output) and joint.
    pub gear_ratio: f64,
    /// Motor → joint sign.
    pub direction: Direction,
    /// Position offset, counts (CiA 402: 0x6064 counts; MIT: 16-bit position steps).
    pub offset_counts: i32,
    /// Joint torque limit, N·m.
    pub max_torque_nm: f64,
    /// Protocol parameters.
    pub protocol: JointProtocol,
}

impl JointConfig {
    /// The protocol.
    #[must_use]
    pub fn protocol_kind(&self) -> Protocol {
        match self.protocol {
            JointProtocol::Cia402(_) => Protocol::Cia402,
            JointProtocol::Mit(_) => Protocol::Mit,
        }
    }

    /// CiA 402 unit conversions (`None` for an MIT joint).
    #[must_use]
    pub fn cia402_scaling(&self) -> Option<Cia402Scaling> {
        match self.protocol {
            JointProtocol::Cia402(p) => Some(Cia402Scaling {
                gear_ratio: self.gear_ratio,
                direction: self.direction,
                rated_torque_mnm: p.rated_torque_mnm,
                counts_per_rad: p.counts_per_rad,
                velocity_counts_per_rad_s: p.velocity_counts_per_rad_s,
                offset_counts: self.offset_counts,
                max_torque_nm: self.max_torque_nm,
            }),
            JointProtocol::Mit(_) => None,
        }
    }

    /// MIT field ranges (`None` for a CiA 402 joint or invalid ranges).
    #[must_use]
    pub fn mit_ranges(&self) -> Option<MitRanges> {
        match self.protocol {
            JointProtocol::Mit(p) => p.ranges().ok(),
            JointProtocol::Cia402(_) => None,
        }
    }

    /// MIT unit conversions (`None` for a CiA 402 joint or invalid ranges).
    #[must_use]
    pub fn mit_scaling(&self) -> Option<MitScaling> {
        Some(MitScaling {
            gear_ratio: self.gear_ratio,
            direction: self.direction,
            offset_counts: self.offset_counts,
            max_torque_nm: self.max_torque_nm,
            ranges: self.mit_ranges()?,
        })
    }

    /// The MIT master id (`None` for CiA 402).
    #[must_use]
    pub fn mit_master_id(&self) -> Option<u16> {
        match self.protocol {
            JointProtocol::Mit(p) => Some(p.master_id),
            JointProtocol::Cia402(_) => None,
        }
    }
}

/// The whole bridge configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct BridgeConfig {
    /// `[[bus]]` tables.
    pub buses: Vec<BusConfig>,
    /// `[[joint]]` tables, in file order.
    pub joints: Vec<JointConfig>,
    /// `[master]`.
    pub master: MasterConfig,
    /// `[safety]`.
    pub safety: SafetyConfig,
}

impl BridgeConfig {
    /// The bus with `interface`.
    #[must_use]
    pub fn bus(&self, interface: &str) -> Option<&BusConfig> {
        self.buses.iter().find(|b| b.interface == interface)
    }

    /// The joints on bus `interface`, in file order.
    pub fn joints_on<'a>(&'a self, interface: &'a str) -> impl Iterator<Item = &'a JointConfig> + 'a {
        self.joints.iter().filter(move |j| j.bus == interface)
    }

    /// The joint named `name`.
    #[must_use]
    pub fn joint(&self, name: &str) -> Option<&JointConfig> {
        self.joints.iter().find(|j| j.name == name)
    }
}
