//! Bridge configuration (TOML): buses, joints, master, safety.
//!
//! ```toml
//! [master]                       # optional; defaults shown
//! node_id = 127                  # CANopen node id of the bridge (heartbeat 0x700 + id)
//! heartbeat_ms = 100             # heartbeat period of master and drives (0x1017), ms
//! rate_hz = 1000                 # control / SYNC rate, Hz
//!
//! [safety]                       # optional; defaults shown
//! feedback_timeout_cycles = 3    # cycles without feedback before stopping
//! stop = "quick-stop"            # "quick-stop" (CiA 402 quick stop, MIT damping) | "hold"
//! hold_ms = 200                  # how long "hold" keeps the position before disabling, ms
//! max_velocity = 2.0             # joint velocity limit, rad/s
//! soft_limit_margin = 0.05       # margin inside the URDF position limits, rad
//!
//! [[bus]]
//! interface = "can0"
//! bitrate = 1000000              # bit/s; default 1 Mbit/s
//!
//! [[joint]]
//! name = "panda_joint1"          # URDF joint
//! bus = "can0"                   # a [[bus]] interface
//! protocol = "cia402"            # "cia402" | "mit"
//! node_id = 1                    # 1..=127
//! gear_ratio = 100.0             # motor turns per joint turn; default 1
//! direction = 1                  # +1 | -1; default +1
//! offset_counts = 0              # position counts at joint zero; default 0
//! max_torque_nm = 87.0           # joint torque limit, N·m
//! rated_torque_mnm = 1000        # cia402 only: 0x6076, mN·m
//! counts_per_rad = 20860.76      # cia402 only: encoder counts per MOTOR radian
//! velocity_counts_per_rad_s = 20860.76   # cia402 only: default = counts_per_rad
//! # mit only: p_max, v_max, t_max (required), t_max_reply (default t_max),
//! #           kp_max (default 500), kd_max (default 5), master_id (default 0)
//!
//! ```
//!
//! [`BridgeConfig::from_toml_str`] parses (unknown keys are errors; protocol-specific keys are
//! required / forbidden per joint); [`BridgeConfig::validate`] checks it against the arm's
//! movable joints and the bus load.
//!
//! `[[fault]]` tables belong to the drive simulator (`rmc-drive-sim`), which reads them from the
//! same file; the bridge skips them.

use std::collections::BTreeMap;
use std::fmt;

use serde::{Deserialize, Serialize};

use crate::busload;
use crate::cia402::{self, Cia402Scaling};
use crate::error::{CodecError, ConfigError};
use crate::mit::{MitRanges, MitScaling};

/// Default bus bitrate, bit/s.
pub const DEFAULT_BITRATE: u32 = 1_000_000;
/// Default master node id.
pub const DEFAULT_MASTER_NODE_ID: u8 = 127;
/// Default heartbeat period, ms.
pub const DEFAULT_HEARTBEAT_MS: u16 = 100;
/// Default control rate, Hz.
pub const DEFAULT_RATE_HZ: u32 = 1000;
/// Default MIT Kp range upper end, N·m/rad.
pub const DEFAULT_KP_MAX: f64 = 500.0;
/// Default MIT Kd range upper end, N·m·s/rad.
pub const DEFAULT_KD_MAX: f64 = 5.0;

/// Sign between motor and joint motion (`+1` or `-1` in TOML).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(try_from = "i64", into = "i64")]
pub enum Direction {
    /// +1: motor and joint turn the same way.
    #[default]
    Positive,
    /// −1: opposite.
    Negative,
}

impl Direction {
    /// `+1.0` or `-1.0`.
    #[must_use]
    pub const fn sign(self) -> f64 {
        match self {
            Self::Positive => 1.0,
            Self::Negative => -1.0,
        }
    }
}

impl TryFrom<i64> for Direction {
    type Error = String;
    fn try_from(v: i64) -> Result<Self, String> {
        match v {
            1 => Ok(Self::Positive),
            -1 => Ok(Self::Negative),
            v => Err(format!("direction must be 1 or -1, not {v}")),
        }
    }
}

impl From<Direction> for i64 {
    fn from(d: Direction) -> i64 {
        match d {
            Direction::Positive => 1,
            Direction::Negative => -1,
        }
    }
}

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
    /// Heartbeat period of the master, and producer time configured in the drives, ms.
    /// Default 100.
    pub heartbeat_ms: u16,
    /// Control cycle / SYNC rate, Hz. Default 1000.
    pub rate_hz: u32,
}

impl Default for MasterConfig {
    fn default() -> Self {
        Self {
            node_id: DEFAULT_MASTER_NODE_ID,
            heartbeat_ms: DEFAULT_HEARTBEAT_MS,
            rate_hz: DEFAULT_RATE_HZ,
        }
    }
}

/// How joints are stopped on a safety event.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StopMode {
    /// CiA 402 quick stop (controlword 0x02); MIT: zero torque with damping.
    #[default]
    QuickStop,
    /// Hold the current position for `hold_ms`, then disable.
    Hold,
}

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
}

impl Default for SafetyConfig {
    fn default() -> Self {
        Self {
            feedback_timeout_cycles: 3,
            stop: StopMode::QuickStop,
            hold_ms: 200,
            max_velocity: 2.0,
            soft_limit_margin: 0.05,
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
        MitRanges::symmetric(
            self.p_max,
            self.v_max,
            self.t_max,
            self.t_max_reply,
            self.kp_max,
            self.kd_max,
        )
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

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawConfig {
    #[serde(default)]
    bus: Vec<BusConfig>,
    #[serde(default)]
    joint: Vec<RawJoint>,
    #[serde(default)]
    master: MasterConfig,
    #[serde(default)]
    safety: SafetyConfig,
    /// The drive simulator's `[[fault]]` tables: not the bridge's, skipped.
    #[serde(default, rename = "fault")]
    _simulator_faults: serde::de::IgnoredAny,
}

fn default_gear() -> f64 {
    1.0
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawJoint {
    name: String,
    bus: String,
    protocol: Protocol,
    node_id: u8,
    #[serde(default = "default_gear")]
    gear_ratio: f64,
    #[serde(default)]
    direction: Direction,
    #[serde(default)]
    offset_counts: i32,
    max_torque_nm: f64,
    rated_torque_mnm: Option<u32>,
    counts_per_rad: Option<f64>,
    velocity_counts_per_rad_s: Option<f64>,
    p_max: Option<f64>,
    v_max: Option<f64>,
    t_max: Option<f64>,
    t_max_reply: Option<f64>,
    kp_max: Option<f64>,
    kd_max: Option<f64>,
    master_id: Option<u16>,
}

impl RawJoint {
    fn into_joint(self) -> Result<JointConfig, ConfigError> {
        let joint = self.name.clone();
        let protocol = self.protocol.name();
        let missing = |key| ConfigError::MissingKey {
            joint: joint.clone(),
            protocol,
            key,
        };
        let forbid = |key: &'static str, present: bool| {
            if present {
                Err(ConfigError::ForbiddenKey {
                    joint: joint.clone(),
                    protocol,
                    key,
                })
            } else {
                Ok(())
            }
        };
        let params = match self.protocol {
            Protocol::Cia402 => {
                forbid("p_max", self.p_max.is_some())?;
                forbid("v_max", self.v_max.is_some())?;
                forbid("t_max", self.t_max.is_some())?;
                forbid("t_max_reply", self.t_max_reply.is_some())?;
                forbid("kp_max", self.kp_max.is_some())?;
                forbid("kd_max", self.kd_max.is_some())?;
                forbid("master_id", self.master_id.is_some())?;
                let counts_per_rad = self
                    .counts_per_rad
                    .ok_or_else(|| missing("counts_per_rad"))?;
                JointProtocol::Cia402(Cia402Params {
                    rated_torque_mnm: self
                        .rated_torque_mnm
                        .ok_or_else(|| missing("rated_torque_mnm"))?,
                    counts_per_rad,
                    velocity_counts_per_rad_s: self
                        .velocity_counts_per_rad_s
                        .unwrap_or(counts_per_rad),
                })
            }
            Protocol::Mit => {
                forbid("rated_torque_mnm", self.rated_torque_mnm.is_some())?;
                forbid("counts_per_rad", self.counts_per_rad.is_some())?;
                forbid(
                    "velocity_counts_per_rad_s",
                    self.velocity_counts_per_rad_s.is_some(),
                )?;
                let t_max = self.t_max.ok_or_else(|| missing("t_max"))?;
                JointProtocol::Mit(MitParams {
                    p_max: self.p_max.ok_or_else(|| missing("p_max"))?,
                    v_max: self.v_max.ok_or_else(|| missing("v_max"))?,
                    t_max,
                    t_max_reply: self.t_max_reply.unwrap_or(t_max),
                    kp_max: self.kp_max.unwrap_or(DEFAULT_KP_MAX),
                    kd_max: self.kd_max.unwrap_or(DEFAULT_KD_MAX),
                    master_id: self.master_id.unwrap_or(0),
                })
            }
        };
        Ok(JointConfig {
            name: self.name,
            bus: self.bus,
            node_id: self.node_id,
            gear_ratio: self.gear_ratio,
            direction: self.direction,
            offset_counts: self.offset_counts,
            max_torque_nm: self.max_torque_nm,
            protocol: params,
        })
    }
}

fn invalid(
    context: String,
    key: &'static str,
    value: impl fmt::Display,
    reason: &'static str,
) -> ConfigError {
    ConfigError::InvalidValue {
        context,
        key,
        value: value.to_string(),
        reason,
    }
}

fn positive(out: &mut Vec<ConfigError>, context: &str, key: &'static str, v: f64) {
    if !(v.is_finite() && v > 0.0) {
        out.push(invalid(
            context.to_string(),
            key,
            v,
            "must be finite and > 0",
        ));
    }
}

fn node_range(out: &mut Vec<ConfigError>, context: &str, key: &'static str, v: u8) {
    if !(1..=127).contains(&v) {
        out.push(invalid(context.to_string(), key, v, "must be in 1..=127"));
    }
}

impl BridgeConfig {
    /// Parses a TOML text. Unknown keys, keys of the other protocol and missing required keys
    /// are errors that name the key (and joint). Does not run [`BridgeConfig::validate`].
    pub fn from_toml_str(text: &str) -> Result<Self, ConfigError> {
        let raw: RawConfig = toml::from_str(text)?;
        let joints = raw
            .joint
            .into_iter()
            .map(RawJoint::into_joint)
            .collect::<Result<Vec<_>, ConfigError>>()?;
        Ok(Self {
            buses: raw.bus,
            joints,
            master: raw.master,
            safety: raw.safety,
        })
    }

    /// Reads and parses a TOML file.
    pub fn from_file(path: impl AsRef<std::path::Path>) -> Result<Self, ConfigError> {
        Self::from_toml_str(&std::fs::read_to_string(path)?)
    }

    /// The bus with `interface`.
    #[must_use]
    pub fn bus(&self, interface: &str) -> Option<&BusConfig> {
        self.buses.iter().find(|b| b.interface == interface)
    }

    /// The joints on bus `interface`, in file order.
    pub fn joints_on<'a>(
        &'a self,
        interface: &'a str,
    ) -> impl Iterator<Item = &'a JointConfig> + 'a {
        self.joints.iter().filter(move |j| j.bus == interface)
    }

    /// The joint named `name`.
    #[must_use]
    pub fn joint(&self, name: &str) -> Option<&JointConfig> {
        self.joints.iter().find(|j| j.name == name)
    }

    /// Validates against the arm's movable (non-locked) joint names and the default bus-load
    /// limit ([`busload::DEFAULT_LIMIT`]); returns the first problem found.
    pub fn validate(&self, movable_joints: &[String]) -> Result<(), ConfigError> {
        match self.validate_all(movable_joints).into_iter().next() {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    /// Every problem found, in the order: values, buses, node ids, CAN id collisions, joint
    /// coverage, bus load (the bus load is checked only when nothing else is wrong).
    #[must_use]
    pub fn validate_all(&self, movable_joints: &[String]) -> Vec<ConfigError> {
        let mut out = self.structural_problems();
        // Coverage of the URDF's movable joints.
        let mut count: BTreeMap<&str, usize> = BTreeMap::new();
        for j in &self.joints {
            *count.entry(j.name.as_str()).or_default() += 1;
        }
        for m in movable_joints {
            if !count.contains_key(m.as_str()) {
                out.push(ConfigError::MissingJoint { joint: m.clone() });
            }
        }
        for j in &self.joints {
            if !movable_joints.iter().any(|m| m == &j.name) {
                out.push(ConfigError::UnknownJoint {
                    joint: j.name.clone(),
                });
            }
        }
        if out.is_empty() {
            if let Err(e) = busload::check(self, busload::DEFAULT_LIMIT) {
                out.push(e);
            }
        }
        out
    }

    /// Problems that do not depend on the URDF: values, buses, duplicate joints and node ids,
    /// CAN id collisions.
    #[must_use]
    pub fn structural_problems(&self) -> Vec<ConfigError> {
        let mut out = Vec::new();
        // [master], [safety]
        node_range(&mut out, "[master]", "node_id", self.master.node_id);
        if self.master.heartbeat_ms == 0 {
            out.push(invalid(
                "[master]".into(),
                "heartbeat_ms",
                0,
                "must be at least 1 ms",
            ));
        }
        if !(1..=100_000).contains(&self.master.rate_hz) {
            out.push(invalid(
                "[master]".into(),
                "rate_hz",
                self.master.rate_hz,
                "must be in 1..=100000 Hz",
            ));
        }
        let s = &self.safety;
        if s.feedback_timeout_cycles == 0 {
            out.push(invalid(
                "[safety]".into(),
                "feedback_timeout_cycles",
                0,
                "must be at least 1",
            ));
        }
        positive(&mut out, "[safety]", "max_velocity", s.max_velocity);
        if !(s.soft_limit_margin.is_finite() && s.soft_limit_margin >= 0.0) {
            out.push(invalid(
                "[safety]".into(),
                "soft_limit_margin",
                s.soft_limit_margin,
                "must be finite and >= 0",
            ));
        }
        // [[bus]]
        if self.buses.is_empty() {
            out.push(invalid(
                "configuration".into(),
                "bus",
                "[]",
                "at least one [[bus]] is needed",
            ));
        }
        for (i, b) in self.buses.iter().enumerate() {
            if self.buses[..i].iter().any(|o| o.interface == b.interface) {
                out.push(ConfigError::DuplicateBus {
                    interface: b.interface.clone(),
                });
            }
            if b.interface.is_empty() || b.interface.len() > 15 {
                out.push(invalid(
                    format!("bus `{}`", b.interface),
                    "interface",
                    &b.interface,
                    "must be 1 to 15 characters (IFNAMSIZ)",
                ));
            }
            if !(1..=1_000_000).contains(&b.bitrate) {
                out.push(invalid(
                    format!("bus `{}`", b.interface),
                    "bitrate",
                    b.bitrate,
                    "classic CAN runs at 1..=1000000 bit/s",
                ));
            }
        }
        // [[joint]]
        for (i, j) in self.joints.iter().enumerate() {
            let ctx = format!("joint `{}`", j.name);
            if self.joints[..i].iter().any(|o| o.name == j.name) {
                out.push(ConfigError::DuplicateJoint {
                    joint: j.name.clone(),
                });
            }
            if self.bus(&j.bus).is_none() {
                out.push(ConfigError::UnknownBus {
                    joint: j.name.clone(),
                    bus: j.bus.clone(),
                });
            }
            node_range(&mut out, &ctx, "node_id", j.node_id);
            positive(&mut out, &ctx, "gear_ratio", j.gear_ratio);
            positive(&mut out, &ctx, "max_torque_nm", j.max_torque_nm);
            match j.protocol {
                JointProtocol::Cia402(p) => {
                    if p.rated_torque_mnm == 0 {
                        out.push(invalid(ctx.clone(), "rated_torque_mnm", 0, "must be > 0"));
                    }
                    positive(&mut out, &ctx, "counts_per_rad", p.counts_per_rad);
                    positive(
                        &mut out,
                        &ctx,
                        "velocity_counts_per_rad_s",
                        p.velocity_counts_per_rad_s,
                    );
                }
                JointProtocol::Mit(p) => {
                    for (key, v) in [
                        ("p_max", p.p_max),
                        ("v_max", p.v_max),
                        ("t_max", p.t_max),
                        ("t_max_reply", p.t_max_reply),
                        ("kp_max", p.kp_max),
                        ("kd_max", p.kd_max),
                    ] {
                        positive(&mut out, &ctx, key, v);
                    }
                    if p.master_id > crate::mit::MAX_STD_ID {
                        out.push(invalid(
                            ctx.clone(),
                            "master_id",
                            p.master_id,
                            "must be an 11-bit CAN id (0..=0x7FF)",
                        ));
                    }
                }
            }
        }
        // node ids and CAN ids per bus
        for b in &self.buses {
            let on_bus: Vec<&JointConfig> = self.joints_on(&b.interface).collect();
            for (i, j) in on_bus.iter().enumerate() {
                if let Some(o) = on_bus[..i].iter().find(|o| o.node_id == j.node_id) {
                    out.push(ConfigError::DuplicateNodeId {
                        bus: b.interface.clone(),
                        node_id: j.node_id,
                        first: o.name.clone(),
                        second: j.name.clone(),
                    });
                }
            }
            out.extend(cob_id_collisions(
                &b.interface,
                &on_bus,
                self.master.node_id,
            ));
        }
        out
    }
}

/// CAN id collisions among the frames of the joints `on_bus` (and NMT/SYNC/master heartbeat
/// when a CiA 402 joint is there). MIT motors may share their reply (master) id.
fn cob_id_collisions(bus: &str, on_bus: &[&JointConfig], master_node: u8) -> Vec<ConfigError> {
    let mut users: Vec<(u16, String, bool)> = Vec::new(); // (id, user, is an MIT reply)
    if on_bus.iter().any(|j| j.protocol_kind() == Protocol::Cia402) {
        users.push((cia402::nmt::NMT_ID, "NMT".into(), false));
        users.push((cia402::nmt::SYNC_ID, "SYNC".into(), false));
        users.push((
            cia402::nmt::HEARTBEAT_BASE + u16::from(master_node),
            "the master's heartbeat".into(),
            false,
        ));
    }
    for (i, j) in on_bus.iter().enumerate() {
        if on_bus[..i].iter().any(|o| o.node_id == j.node_id) {
            continue; // reported as DuplicateNodeId
        }
        match j.protocol {
            JointProtocol::Cia402(_) => {
                for (id, what) in cia402::node_cob_ids(j.node_id) {
                    users.push((id, format!("{what} of `{}`", j.name), false));
                }
            }
            JointProtocol::Mit(p) => {
                users.push((
                    u16::from(j.node_id),
                    format!("MIT command of `{}`", j.name),
                    false,
                ));
                users.push((
                    p.master_id,
                    format!("MIT reply (master_id) of `{}`", j.name),
                    true,
                ));
            }
        }
    }
    users.sort_by_key(|u| u.0);
    let mut out = Vec::new();
    for w in users.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        if a.0 == b.0 && !(a.2 && b.2) {
            out.push(ConfigError::CobIdCollision {
                bus: bus.to_string(),
                id: u32::from(a.0),
                first: a.1.clone(),
                second: b.1.clone(),
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    use rmc_can_fixtures::{names, CIA402_AND_MIT as BASE};

    #[test]
    fn parses_with_defaults() {
        let c = BridgeConfig::from_toml_str(BASE).unwrap();
        assert_eq!(c.buses[0].bitrate, 1_000_000);
        assert_eq!(c.master, MasterConfig::default());
        assert_eq!(c.safety, SafetyConfig::default());
        let a = &c.joints[0];
        assert_eq!(a.direction, Direction::Positive);
        assert_eq!(
            a.cia402_scaling().unwrap().velocity_counts_per_rad_s,
            20000.0
        );
        let JointProtocol::Mit(p) = c.joints[1].protocol else {
            panic!()
        };
        assert_eq!(
            (p.t_max_reply, p.kp_max, p.kd_max, p.master_id),
            (18.0, 500.0, 5.0, 0x7F)
        );
        assert_eq!(c.joints[1].gear_ratio, 1.0);
        c.validate(&names(&["a", "b"])).unwrap();
    }

    #[test]
    fn protocol_keys_required_and_forbidden() {
        let t = BASE.replace("counts_per_rad = 20000.0", "");
        let e = BridgeConfig::from_toml_str(&t).unwrap_err();
        assert!(
            matches!(&e, ConfigError::MissingKey { joint, key: "counts_per_rad", .. } if joint == "a"),
            "{e}"
        );
        let t = BASE.replace(
            "rated_torque_mnm = 1000",
            "rated_torque_mnm = 1000\nmaster_id = 3",
        );
        let e = BridgeConfig::from_toml_str(&t).unwrap_err();
        assert!(
            matches!(&e, ConfigError::ForbiddenKey { joint, key: "master_id", .. } if joint == "a"),
            "{e}"
        );
        let t = BASE.replace("t_max = 18", "t_max = 18\ncounts_per_rad = 3.0");
        let e = BridgeConfig::from_toml_str(&t).unwrap_err();
        assert!(
            e.to_string().contains("counts_per_rad") && e.to_string().contains("`b`"),
            "{e}"
        );
        let t = BASE.replace("p_max = 12.5", "");
        assert!(matches!(
            BridgeConfig::from_toml_str(&t),
            Err(ConfigError::MissingKey { key: "p_max", .. })
        ));
    }

    #[test]
    fn unknown_keys_and_bad_enums() {
        let t = BASE.replace("gear_ratio = 100", "gear_ratio = 100\ngear = 3");
        let e = BridgeConfig::from_toml_str(&t).unwrap_err();
        assert!(e.to_string().contains("gear"), "{e}");
        let t = BASE.replace("gear_ratio = 100", "direction = 2");
        let e = BridgeConfig::from_toml_str(&t).unwrap_err();
        assert!(e.to_string().contains("direction"), "{e}");
        let t = format!("{BASE}\n[safety]\nstop = \"brake\"\n");
        assert!(BridgeConfig::from_toml_str(&t).is_err());
        let t = format!("{BASE}\n[master]\nrate = 5\n");
        assert!(BridgeConfig::from_toml_str(&t)
            .unwrap_err()
            .to_string()
            .contains("rate"));
    }

    #[test]
    fn validation_errors_name_joints() {
        let c = BridgeConfig::from_toml_str(BASE).unwrap();
        assert!(
            matches!(c.validate(&names(&["a", "b", "c"])), Err(ConfigError::MissingJoint { joint }) if joint == "c")
        );
        assert!(
            matches!(c.validate(&names(&["a"])), Err(ConfigError::UnknownJoint { joint }) if joint == "b")
        );

        let t = BASE.replace(
            "bus = \"can0\"\nprotocol = \"mit\"",
            "bus = \"can9\"\nprotocol = \"mit\"",
        );
        let c = BridgeConfig::from_toml_str(&t).unwrap();
        assert!(
            matches!(c.validate(&names(&["a", "b"])), Err(ConfigError::UnknownBus { joint, bus }) if joint == "b" && bus == "can9")
        );

        let t = BASE.replace("node_id = 2", "node_id = 1");
        let c = BridgeConfig::from_toml_str(&t).unwrap();
        let e = c.validate(&names(&["a", "b"])).unwrap_err();
        assert!(
            matches!(&e, ConfigError::DuplicateNodeId { node_id: 1, first, second, .. } if first == "a" && second == "b"),
            "{e}"
        );

        let t = BASE.replace("name = \"b\"", "name = \"a\"");
        let c = BridgeConfig::from_toml_str(&t).unwrap();
        assert!(
            matches!(c.validate(&names(&["a"])), Err(ConfigError::DuplicateJoint { joint }) if joint == "a")
        );

        // MIT master id 0 on a bus with CiA 402: collides with NMT.
        let t = BASE.replace("master_id = 0x7F", "master_id = 0");
        let c = BridgeConfig::from_toml_str(&t).unwrap();
        let e = c.validate(&names(&["a", "b"])).unwrap_err();
        assert!(
            matches!(&e, ConfigError::CobIdCollision { id: 0, .. }),
            "{e}"
        );

        let t = BASE.replace("gear_ratio = 100", "gear_ratio = -1");
        let c = BridgeConfig::from_toml_str(&t).unwrap();
        let e = c.validate(&names(&["a", "b"])).unwrap_err();
        assert!(
            e.to_string().contains("joint `a`") && e.to_string().contains("gear_ratio"),
            "{e}"
        );

        let t = format!("{BASE}\n[[bus]]\ninterface = \"can0\"\n");
        let c = BridgeConfig::from_toml_str(&t).unwrap();
        assert!(matches!(
            c.validate(&names(&["a", "b"])),
            Err(ConfigError::DuplicateBus { .. })
        ));
    }

    #[test]
    fn mit_motors_may_share_a_master_id() {
        let t = format!(
            "{BASE}\n[[joint]]\nname = \"c\"\nbus = \"can0\"\nprotocol = \"mit\"\nnode_id = 3\nmax_torque_nm = 5.0\np_max = 12.5\nv_max = 50\nt_max = 18\nmaster_id = 0x7F\n"
        );
        let c = BridgeConfig::from_toml_str(&t).unwrap();
        assert!(
            c.structural_problems().is_empty(),
            "{:?}",
            c.structural_problems()
        );
    }

    #[test]
    fn the_simulators_fault_tables_are_skipped() {
        let t = format!("{BASE}\n[[fault]]\nnode = 9\nkind = \"boom\"\nat = 2\n");
        let c = BridgeConfig::from_toml_str(&t).unwrap();
        assert_eq!(c, BridgeConfig::from_toml_str(BASE).unwrap());
        c.validate(&names(&["a", "b"])).unwrap();
    }
}
