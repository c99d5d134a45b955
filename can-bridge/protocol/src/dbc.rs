//! DBC generation: a Vector CANdb++ database describing every frame of a configuration.
//!
//! Signals carry the raw drive values with factor/offset so that their physical values are
//! joint-side SI quantities (N·m, rad, rad/s, N·m/rad, N·m·s/rad), with the joint's gear ratio,
//! direction and offset folded in (see [`crate::cia402::units`] and [`crate::mit::units`]).
//! Units are written in ASCII (`Nm`, `rad`, `rad/s`, `Nm/rad`, `Nms/rad`) as DBC files are
//! read as cp1252.
//!
//! Messages and signals (`<J>` = joint name made a C identifier by [`sanitize`]):
//!
//! | message            | id              | signals                                                 |
//! |--------------------|-----------------|---------------------------------------------------------|
//! | `NMT`              | 0x000           | `Command`, `NodeId`                                      |
//! | `SYNC`             | 0x080           | (none, DLC 0)                                           |
//! | `Master_Heartbeat` | 0x700 + master  | `NMTState`                                              |
//! | `<J>_EMCY`         | 0x080 + n       | `ErrorCode`, `ErrorRegister`, `VendorError`              |
//! | `<J>_TPDO1`        | 0x180 + n       | `Statusword`, `TorqueActual` (Nm)                        |
//! | `<J>_RPDO1`        | 0x200 + n       | `Controlword`, `TargetTorque` (Nm)                       |
//! | `<J>_TPDO2`        | 0x280 + n       | `PositionActual` (rad), `VelocityActual` (rad/s)         |
//! | `<J>_SDO_Resp`     | 0x580 + n       | `Command`, `Index`, `Subindex`, `Data`                   |
//! | `<J>_SDO_Req`      | 0x600 + n       | `Command`, `Index`, `Subindex`, `Data`                   |
//! | `<J>_Heartbeat`    | 0x700 + n       | `NMTState`                                              |
//! | `<J>_MIT_Cmd`      | motor id        | `Position` (rad), `Velocity` (rad/s), `Kp` (Nm/rad), `Kd` (Nms/rad), `Torque` (Nm) |
//! | `MIT_Reply_<id>`   | master id       | `MotorId` (multiplexor), per motor `m<id>`: `<J>_Position`, `<J>_Velocity`, `<J>_Torque`, `<J>_Temperature`, `<J>_Error` |
//!
//! MIT fields are big-endian (Motorola, `@0`). DBC numbers Motorola signals by the bit index
//! of their most significant bit, counting `8·byte + bit` with bit 7 the MSB of a byte, so the
//! 12-bit velocity `b2 = v[11:4], b3[7:4] = v[3:0]` starts at bit 23 and the 12-bit Kp
//! `b3[3:0] = kp[11:8], b4 = kp[7:0]` at bit 27.
//!
//! MIT motors that share a master id share one reply message, multiplexed by byte 0 (the motor
//! id). [`generate`] describes all buses in one file and fails if two buses use one CAN id for
//! different frames; [`generate_for_bus`] describes one bus.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use crate::cia402::{nmt, pdo, sdo};
use crate::config::{BridgeConfig, JointConfig, JointProtocol};
use crate::error::ConfigError;
use crate::mit::{self, MitRanges};

/// The node name of the bridge.
pub const MASTER_NODE: &str = "Master";

/// Multiplexing role of a signal.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mux {
    /// Plain signal.
    None,
    /// The multiplexor switch (`M`).
    Switch,
    /// Present when the switch equals this value (`m<v>`).
    Value(u32),
}

/// One DBC signal.
#[derive(Debug, Clone, PartialEq)]
pub struct Signal {
    /// Name (C identifier).
    pub name: String,
    /// DBC start bit (LSB for Intel, MSB in sawtooth numbering for Motorola).
    pub start_bit: u32,
    /// Length, bits.
    pub length: u32,
    /// Motorola (`@0`) if true, Intel (`@1`) otherwise.
    pub big_endian: bool,
    /// Two's complement raw value.
    pub signed: bool,
    /// physical = raw · factor + offset.
    pub factor: f64,
    /// See `factor`.
    pub offset: f64,
    /// Unit (ASCII).
    pub unit: &'static str,
    /// Multiplexing.
    pub mux: Mux,
    /// Receiving nodes.
    pub receivers: Vec<String>,
    /// Value descriptions.
    pub values: &'static [(u32, &'static str)],
    /// Comment.
    pub comment: String,
}

impl Signal {
    /// The signal's raw (unscaled, unsigned) bits in `data`, as DBC defines them: Intel = LSB at the
    /// start bit counting up; Motorola = MSB at the start bit, counting down within a byte, then on to
    /// bit 7 of the next byte. Bits past the end of `data` read as 0.
    pub fn extract_raw(&self, data: &[u8; 8]) -> u64 {
        let bit = |i: u32| data.get((i / 8) as usize).map_or(0, |b| (b >> (i % 8)) & 1);
        let mut v = 0u64;
        if self.big_endian {
            let mut pos = self.start_bit;
            for _ in 0..self.length {
                v = (v << 1) | u64::from(bit(pos));
                pos = if pos & 7 == 0 { pos + 15 } else { pos - 1 };
            }
        } else {
            for k in (0..self.length).rev() {
                v = (v << 1) | u64::from(bit(self.start_bit + k));
            }
        }
        v
    }
}

/// One DBC message.
#[derive(Debug, Clone, PartialEq)]
pub struct Message {
    /// 11-bit id.
    pub id: u16,
    /// Name.
    pub name: String,
    /// Data length, bytes.
    pub dlc: u8,
    /// Sending node (the first, if several).
    pub sender: String,
    /// Further sending nodes (`BO_TX_BU_`), e.g. the motors sharing an MIT reply id.
    pub other_senders: Vec<String>,
    /// Signals.
    pub signals: Vec<Signal>,
    /// Cycle time, ms (0 = not cyclic).
    pub cycle_ms: u32,
    /// Comment.
    pub comment: String,
}

/// A DBC identifier from a name: characters other than `[A-Za-z0-9_]` become `_`, and a
/// leading digit gets a `J` prefix.
#[must_use]
pub fn sanitize(name: &str) -> String {
    let mut s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() || s.starts_with(|c: char| c.is_ascii_digit()) {
        s.insert(0, 'J');
    }
    s
}

const NMT_VALUES: &[(u32, &str)] = &[
    (0x01, "Start"),
    (0x02, "Stop"),
    (0x80, "EnterPreOperational"),
    (0x81, "ResetNode"),
    (0x82, "ResetCommunication"),
];
const STATE_VALUES: &[(u32, &str)] = &[
    (0x00, "BootUp"),
    (0x04, "Stopped"),
    (0x05, "Operational"),
    (0x7F, "PreOperational"),
];
const SDO_REQ_VALUES: &[(u32, &str)] = &[
    (0x23, "Write4"),
    (0x27, "Write3"),
    (0x2B, "Write2"),
    (0x2F, "Write1"),
    (0x40, "Read"),
    (0x80, "Abort"),
];
const SDO_RESP_VALUES: &[(u32, &str)] = &[
    (0x43, "Reply4"),
    (0x47, "Reply3"),
    (0x4B, "Reply2"),
    (0x4F, "Reply1"),
    (0x60, "WriteAck"),
    (0x80, "Abort"),
];

#[allow(clippy::too_many_arguments)]
fn sig(
    name: impl Into<String>,
    start_bit: u32,
    length: u32,
    big_endian: bool,
    signed: bool,
    factor: f64,
    offset: f64,
    unit: &'static str,
    receivers: &[String],
    comment: impl Into<String>,
) -> Signal {
    Signal {
        name: name.into(),
        start_bit,
        length,
        big_endian,
        signed,
        factor,
        offset,
        unit,
        mux: Mux::None,
        receivers: receivers.to_vec(),
        values: &[],
        comment: comment.into(),
    }
}

fn raw_int(name: &str, start: u32, len: u32, receivers: &[String], comment: &str) -> Signal {
    sig(
        name, start, len, false, false, 1.0, 0.0, "", receivers, comment,
    )
}

fn period_ms(rate_hz: u32) -> u32 {
    ((1000.0 / f64::from(rate_hz.max(1))).round() as u32).max(1)
}

struct Builder<'a> {
    cfg: &'a BridgeConfig,
    joints: Vec<&'a JointConfig>,
    /// (message, bus of origin)
    messages: BTreeMap<u16, (Message, String)>,
}

impl<'a> Builder<'a> {
    fn add(&mut self, m: Message, bus: &str) -> Result<(), ConfigError> {
        if let Some((old, old_bus)) = self.messages.get(&m.id) {
            return Err(ConfigError::CobIdCollision {
                bus: if old_bus == bus {
                    bus.to_string()
                } else {
                    format!("{old_bus} + {bus} (one DBC)")
                },
                id: u32::from(m.id),
                first: old.name.clone(),
                second: m.name,
            });
        }
        self.messages.insert(m.id, (m, bus.to_string()));
        Ok(())
    }

    fn cia_nodes(&self) -> Vec<String> {
        let v: Vec<String> = self
            .joints
            .iter()
            .filter(|j| matches!(j.protocol, JointProtocol::Cia402(_)))
            .map(|j| sanitize(&j.name))
            .collect();
        if v.is_empty() {
            vec!["Vector__XXX".into()]
        } else {
            v
        }
    }

    fn build(mut self) -> Result<Vec<Message>, ConfigError> {
        let master = vec![MASTER_NODE.to_string()];
        let cyc = period_ms(self.cfg.master.rate_hz);
        let hb = u32::from(self.cfg.master.heartbeat_ms);
        let cia_buses: Vec<&str> = self
            .joints
            .iter()
            .filter(|j| matches!(j.protocol, JointProtocol::Cia402(_)))
            .map(|j| j.bus.as_str())
            .collect();
        if let Some(&bus) = cia_buses.first() {
            let all = self.cia_nodes();
            let mut cmd = raw_int("Command", 0, 8, &all, "NMT command specifier");
            cmd.values = NMT_VALUES;
            self.add(
                Message {
                    id: nmt::NMT_ID,
                    name: "NMT".into(),
                    dlc: 2,
                    sender: MASTER_NODE.into(),
                    other_senders: vec![],
                    signals: vec![
                        cmd,
                        raw_int("NodeId", 8, 8, &all, "addressed node, 0 = all"),
                    ],
                    cycle_ms: 0,
                    comment: "CiA 301 NMT node control".into(),
                },
                bus,
            )?;
            self.add(
                Message {
                    id: nmt::SYNC_ID,
                    name: "SYNC".into(),
                    dlc: 0,
                    sender: MASTER_NODE.into(),
                other_senders: vec![],
                    signals: vec![],
                    cycle_ms: cyc,
                    comment: "CiA 301 SYNC without counter; every PDO is sent or applied on each SYNC (transmission type 1)".into(),
                },
                bus,
            )?;
            let mut st = raw_int("NMTState", 0, 8, &all, "NMT state of the master");
            st.values = STATE_VALUES;
            self.add(
                Message {
                    id: nmt::HEARTBEAT_BASE + u16::from(self.cfg.master.node_id),
                    name: "Master_Heartbeat".into(),
                    dlc: 1,
                    sender: MASTER_NODE.into(),
                    other_senders: vec![],
                    signals: vec![st],
                    cycle_ms: hb,
                    comment: format!("heartbeat of the bridge, node {}", self.cfg.master.node_id),
                },
                bus,
            )?;
        }
        let mut replies: BTreeMap<u16, (Message, String)> = BTreeMap::new();
        let joints = self.joints.clone();
        for j in joints {
            match j.protocol {
                JointProtocol::Cia402(_) => self.cia402_joint(j, &master, cyc, hb)?,
                JointProtocol::Mit(p) => {
                    let ranges = p.ranges().map_err(|source| ConfigError::Codec {
                        joint: j.name.clone(),
                        source,
                    })?;
                    self.mit_command(j, &ranges, cyc)?;
                    let entry = replies.entry(p.master_id).or_insert_with(|| {
                        let mut motor = raw_int("MotorId", 0, 8, &master, "motor id (byte 0), selects the motor");
                        motor.mux = Mux::Switch;
                        (
                            Message {
                                id: p.master_id,
                                name: format!("MIT_Reply_{:03X}", p.master_id),
                                dlc: 8,
                                sender: sanitize(&j.name),
                                other_senders: vec![],
                                signals: vec![motor],
                                cycle_ms: cyc,
                                comment: "MIT-mode replies of the motors with this master id (DLC 6 to 8: bytes 6 and 7 are model specific and optional)".into(),
                            },
                            j.bus.clone(),
                        )
                    });
                    let m = &mut entry.0;
                    let id = u32::from(j.node_id);
                    let me = sanitize(&j.name);
                    if m.sender != me && !m.other_senders.contains(&me) {
                        m.other_senders.push(me);
                    }
                    if m.signals.iter().any(|s| s.mux == Mux::Value(id)) {
                        return Err(ConfigError::CobIdCollision {
                            bus: format!("{} (one DBC)", j.bus),
                            id: u32::from(p.master_id),
                            first: format!("another MIT motor {id} replying on this master id"),
                            second: format!("MIT reply of `{}`", j.name),
                        });
                    }
                    for mut s in mit_reply_signals(j, &ranges, &master) {
                        s.mux = Mux::Value(id);
                        m.signals.push(s);
                    }
                }
            }
        }
        for (_, (m, bus)) in replies {
            self.add(m, &bus)?;
        }
        Ok(self.messages.into_values().map(|(m, _)| m).collect())
    }

    fn cia402_joint(
        &mut self,
        j: &JointConfig,
        master: &[String],
        cyc: u32,
        hb: u32,
    ) -> Result<(), ConfigError> {
        let Some(s) = j.cia402_scaling() else {
            return Ok(());
        };
        let n = u16::from(j.node_id);
        let jn = sanitize(&j.name);
        let me = vec![jn.clone()];
        let d = j.direction.sign();
        let t_f = d * s.torque_step_nm();
        let p_f = d * s.position_step_rad();
        let p_o = -f64::from(s.offset_counts) * p_f;
        let v_f = d * s.velocity_step_rad_s();
        let ctx = format!("joint {} on {}, node {}", j.name, j.bus, j.node_id);
        self.add(
            Message {
                id: pdo::RPDO1_BASE + n,
                name: format!("{jn}_RPDO1"),
                dlc: 4,
                sender: MASTER_NODE.into(),
                other_senders: vec![],
                signals: vec![
                    raw_int("Controlword", 0, 16, &me, "0x6040 controlword"),
                    sig("TargetTorque", 16, 16, false, true, t_f, 0.0, "Nm", &me,
                        format!("0x6071 target torque, per mille of rated motor torque {} mNm, as joint torque (gear ratio {})", s.rated_torque_mnm, s.gear_ratio)),
                ],
                cycle_ms: cyc,
                comment: format!("RPDO1 of {ctx}"),
            },
            &j.bus,
        )?;
        self.add(
            Message {
                id: pdo::TPDO1_BASE + n,
                name: format!("{jn}_TPDO1"),
                dlc: 4,
                sender: jn.clone(),
                other_senders: vec![],
                signals: vec![
                    raw_int("Statusword", 0, 16, master, "0x6041 statusword"),
                    sig(
                        "TorqueActual",
                        16,
                        16,
                        false,
                        true,
                        t_f,
                        0.0,
                        "Nm",
                        master,
                        "0x6077 torque actual value as joint torque",
                    ),
                ],
                cycle_ms: cyc,
                comment: format!("TPDO1 of {ctx}"),
            },
            &j.bus,
        )?;
        self.add(
            Message {
                id: pdo::TPDO2_BASE + n,
                name: format!("{jn}_TPDO2"),
                dlc: 8,
                sender: jn.clone(),
                other_senders: vec![],
                signals: vec![
                    sig("PositionActual", 0, 32, false, true, p_f, p_o, "rad", master,
                        format!("0x6064 position actual value as joint position ({} counts per motor rad, offset {} counts)", s.counts_per_rad, s.offset_counts)),
                    sig("VelocityActual", 32, 32, false, true, v_f, 0.0, "rad/s", master,
                        format!("0x606C velocity actual value as joint velocity ({} counts/s per motor rad/s)", s.velocity_counts_per_rad_s)),
                ],
                cycle_ms: cyc,
                comment: format!("TPDO2 of {ctx}"),
            },
            &j.bus,
        )?;
        self.add(
            Message {
                id: nmt::EMCY_BASE + n,
                name: format!("{jn}_EMCY"),
                dlc: 8,
                sender: jn.clone(),
                other_senders: vec![],
                signals: vec![
                    raw_int(
                        "ErrorCode",
                        0,
                        16,
                        master,
                        "emergency error code, 0 = error reset",
                    ),
                    raw_int("ErrorRegister", 16, 8, master, "0x1001 error register"),
                    raw_int(
                        "VendorError",
                        24,
                        40,
                        master,
                        "manufacturer-specific error field",
                    ),
                ],
                cycle_ms: 0,
                comment: format!("EMCY of {ctx}"),
            },
            &j.bus,
        )?;
        let sdo_signals = |rx: &[String], values: &'static [(u32, &'static str)]| {
            let mut c = raw_int("Command", 0, 8, rx, "SDO command specifier");
            c.values = values;
            vec![
                c,
                raw_int("Index", 8, 16, rx, "object index"),
                raw_int("Subindex", 24, 8, rx, "object subindex"),
                raw_int(
                    "Data",
                    32,
                    32,
                    rx,
                    "expedited data (little-endian) or abort code",
                ),
            ]
        };
        self.add(
            Message {
                id: sdo::RESPONSE_BASE + n,
                name: format!("{jn}_SDO_Resp"),
                dlc: 8,
                sender: jn.clone(),
                other_senders: vec![],
                signals: sdo_signals(master, SDO_RESP_VALUES),
                cycle_ms: 0,
                comment: format!("SDO server to client, {ctx}"),
            },
            &j.bus,
        )?;
        self.add(
            Message {
                id: sdo::REQUEST_BASE + n,
                name: format!("{jn}_SDO_Req"),
                dlc: 8,
                sender: MASTER_NODE.into(),
                other_senders: vec![],
                signals: sdo_signals(&me, SDO_REQ_VALUES),
                cycle_ms: 0,
                comment: format!("SDO client to server, {ctx}"),
            },
            &j.bus,
        )?;
        let mut st = raw_int("NMTState", 0, 8, master, "NMT state (0 = boot-up)");
        st.values = STATE_VALUES;
        self.add(
            Message {
                id: nmt::HEARTBEAT_BASE + n,
                name: format!("{jn}_Heartbeat"),
                dlc: 1,
                sender: jn,
                other_senders: vec![],
                signals: vec![st],
                cycle_ms: hb,
                comment: format!("heartbeat / boot-up of {ctx}"),
            },
            &j.bus,
        )
    }

    fn mit_command(&mut self, j: &JointConfig, r: &MitRanges, cyc: u32) -> Result<(), ConfigError> {
        let jn = sanitize(&j.name);
        let me = vec![jn.clone()];
        let (pf, po) = mit_position(j, r);
        let (vf, vo) = mit_scaled(j, r.v, mit::V_BITS, 1.0 / j.gear_ratio, true);
        let n2 = j.gear_ratio * j.gear_ratio;
        let (kpf, kpo) = mit_scaled(j, r.kp, mit::KP_BITS, n2, false);
        let (kdf, kdo) = mit_scaled(j, r.kd, mit::KD_BITS, n2, false);
        let (tf, to) = mit_scaled(j, r.t, mit::T_BITS, j.gear_ratio, true);
        self.add(
            Message {
                id: u16::from(j.node_id),
                name: format!("{jn}_MIT_Cmd"),
                dlc: 8,
                sender: MASTER_NODE.into(),
                other_senders: vec![],
                signals: vec![
                    sig("Position", 7, 16, true, false, pf, po, "rad", &me, "position set-point as joint position"),
                    sig("Velocity", 23, 12, true, false, vf, vo, "rad/s", &me, "velocity set-point as joint velocity"),
                    sig("Kp", 27, 12, true, false, kpf, kpo, "Nm/rad", &me, "stiffness as joint stiffness"),
                    sig("Kd", 47, 12, true, false, kdf, kdo, "Nms/rad", &me, "damping as joint damping"),
                    sig("Torque", 51, 12, true, false, tf, to, "Nm", &me, "feed-forward torque as joint torque"),
                ],
                cycle_ms: cyc,
                comment: format!(
                    "MIT-mode command to joint {} on {}, motor {} (special frames FF FF FF FF FF FF FF FC/FD/FE: enter/exit motor mode, set zero)",
                    j.name, j.bus, j.node_id
                ),
            },
            &j.bus,
        )
    }
}

/// Factor and offset of an MIT position field as joint position:
/// `q = d·(raw·Δp + p_min − o·Δp)/N`.
fn mit_position(j: &JointConfig, r: &MitRanges) -> (f64, f64) {
    let step = r.p.step(mit::P_BITS);
    let d = j.direction.sign();
    let off = f64::from(j.offset_counts) * step;
    (d * step / j.gear_ratio, d * (r.p.min - off) / j.gear_ratio)
}

/// Factor and offset of another MIT field scaled by `scale` (and the direction if `signed`).
fn mit_scaled(
    j: &JointConfig,
    range: mit::Range,
    bits: u32,
    scale: f64,
    directed: bool,
) -> (f64, f64) {
    let d = if directed { j.direction.sign() } else { 1.0 };
    (d * range.step(bits) * scale, d * range.min * scale)
}

fn mit_reply_signals(j: &JointConfig, r: &MitRanges, master: &[String]) -> Vec<Signal> {
    let jn = sanitize(&j.name);
    let (pf, po) = mit_position(j, r);
    let (vf, vo) = mit_scaled(j, r.v, mit::V_BITS, 1.0 / j.gear_ratio, true);
    let (tf, to) = mit_scaled(j, r.t_reply, mit::T_BITS, j.gear_ratio, true);
    vec![
        sig(
            format!("{jn}_Position"),
            15,
            16,
            true,
            false,
            pf,
            po,
            "rad",
            master,
            format!("position of joint {}", j.name),
        ),
        sig(
            format!("{jn}_Velocity"),
            31,
            12,
            true,
            false,
            vf,
            vo,
            "rad/s",
            master,
            format!("velocity of joint {}", j.name),
        ),
        sig(
            format!("{jn}_Torque"),
            35,
            12,
            true,
            false,
            tf,
            to,
            "Nm",
            master,
            format!("torque of joint {} (reply range)", j.name),
        ),
        sig(
            format!("{jn}_Temperature"),
            48,
            8,
            false,
            false,
            1.0,
            0.0,
            "degC",
            master,
            "byte 6 if sent (model specific: temperature)",
        ),
        sig(
            format!("{jn}_Error"),
            56,
            8,
            false,
            false,
            1.0,
            0.0,
            "",
            master,
            "byte 7 if sent (model specific: error code)",
        ),
    ]
}

/// The messages of all buses of `cfg`, sorted by id.
pub fn messages(cfg: &BridgeConfig) -> Result<Vec<Message>, ConfigError> {
    Builder {
        cfg,
        joints: cfg.joints.iter().collect(),
        messages: BTreeMap::new(),
    }
    .build()
}

/// The messages of bus `interface`, sorted by id.
pub fn messages_for_bus(cfg: &BridgeConfig, interface: &str) -> Result<Vec<Message>, ConfigError> {
    Builder {
        cfg,
        joints: cfg.joints_on(interface).collect(),
        messages: BTreeMap::new(),
    }
    .build()
}

/// A DBC file describing every frame of every bus of `cfg`. Fails with
/// [`ConfigError::CobIdCollision`] if two buses use one id for different frames (then generate one
/// file per bus with [`generate_for_bus`]).
pub fn generate(cfg: &BridgeConfig) -> Result<String, ConfigError> {
    Ok(render(cfg, &messages(cfg)?, "all buses"))
}

/// A DBC file describing the frames of bus `interface`.
pub fn generate_for_bus(cfg: &BridgeConfig, interface: &str) -> Result<String, ConfigError> {
    Ok(render(cfg, &messages_for_bus(cfg, interface)?, interface))
}

fn num(x: f64) -> String {
    let x = if x == 0.0 { 0.0 } else { x };
    format!("{x}")
}

fn quote(s: &str) -> String {
    s.replace('"', "'")
}

fn phys_range(s: &Signal) -> (f64, f64) {
    let (lo, hi) = if s.signed {
        (
            -(2f64.powi(s.length as i32 - 1)),
            2f64.powi(s.length as i32 - 1) - 1.0,
        )
    } else {
        (0.0, 2f64.powi(s.length as i32) - 1.0)
    };
    let a = lo * s.factor + s.offset;
    let b = hi * s.factor + s.offset;
    (a.min(b), a.max(b))
}

fn render(cfg: &BridgeConfig, msgs: &[Message], scope: &str) -> String {
    const NS: &[&str] = &[
        "NS_DESC_",
        "CM_",
        "BA_DEF_",
        "BA_",
        "VAL_",
        "CAT_DEF_",
        "CAT_",
        "FILTER",
        "BA_DEF_DEF_",
        "EV_DATA_",
        "ENVVAR_DATA_",
        "SGTYPE_",
        "SGTYPE_VAL_",
        "BA_DEF_SGTYPE_",
        "BA_SGTYPE_",
        "SIG_TYPE_REF_",
        "VAL_TABLE_",
        "SIG_GROUP_",
        "SIG_VALTYPE_",
        "SIGTYPE_VALTYPE_",
        "BO_TX_BU_",
        "BA_DEF_REL_",
        "BA_REL_",
        "BU_SG_REL_",
        "BU_EV_REL_",
        "BU_BO_REL_",
        "SG_MUL_VAL_",
    ];
    let mut o = String::new();
    o.push_str("VERSION \"\"\n\n\nNS_ :\n");
    for n in NS {
        let _ = writeln!(o, "\t{n}");
    }
    o.push_str("\nBS_:\n\n");
    let mut nodes = vec![MASTER_NODE.to_string()];
    for j in &cfg.joints {
        let n = sanitize(&j.name);
        if msgs.iter().any(|m| {
            m.sender == n
                || m.other_senders.contains(&n)
                || m.signals.iter().any(|s| s.receivers.contains(&n))
        }) && !nodes.contains(&n)
        {
            nodes.push(n);
        }
    }
    let _ = writeln!(o, "BU_: {}\n\n", nodes.join(" "));
    for m in msgs {
        let _ = writeln!(o, "BO_ {} {}: {} {}", m.id, m.name, m.dlc, m.sender);
        for s in &m.signals {
            let mux = match s.mux {
                Mux::None => String::new(),
                Mux::Switch => " M".into(),
                Mux::Value(v) => format!(" m{v}"),
            };
            let (lo, hi) = phys_range(s);
            let _ = writeln!(
                o,
                " SG_ {}{} : {}|{}@{}{} ({},{}) [{}|{}] \"{}\" {}",
                s.name,
                mux,
                s.start_bit,
                s.length,
                if s.big_endian { 0 } else { 1 },
                if s.signed { '-' } else { '+' },
                num(s.factor),
                num(s.offset),
                num(lo),
                num(hi),
                s.unit,
                s.receivers.join(",")
            );
        }
        o.push('\n');
    }
    o.push('\n');
    let _ = writeln!(
        o,
        "CM_ \"rmc-can bridge database ({scope}): {} joint(s), {} Hz, generated from the bridge configuration\";",
        cfg.joints.len(),
        cfg.master.rate_hz
    );
    let _ = writeln!(
        o,
        "CM_ BU_ {MASTER_NODE} \"the bridge (CANopen master node {})\";",
        cfg.master.node_id
    );
    for j in &cfg.joints {
        let n = sanitize(&j.name);
        if nodes.contains(&n) {
            let _ = writeln!(
                o,
                "CM_ BU_ {n} \"joint {} on {}: {} node {}\";",
                quote(&j.name),
                quote(&j.bus),
                j.protocol_kind(),
                j.node_id
            );
        }
    }
    for m in msgs {
        let _ = writeln!(o, "CM_ BO_ {} \"{}\";", m.id, quote(&m.comment));
        for s in &m.signals {
            if !s.comment.is_empty() {
                let _ = writeln!(o, "CM_ SG_ {} {} \"{}\";", m.id, s.name, quote(&s.comment));
            }
        }
    }
    o.push_str("BA_DEF_  \"BusType\" STRING ;\n");
    o.push_str("BA_DEF_ BO_  \"GenMsgCycleTime\" INT 0 65535;\n");
    o.push_str("BA_DEF_DEF_  \"BusType\" \"CAN\";\n");
    o.push_str("BA_DEF_DEF_  \"GenMsgCycleTime\" 0;\n");
    o.push_str("BA_ \"BusType\" \"CAN\";\n");
    for m in msgs {
        if m.cycle_ms > 0 {
            let _ = writeln!(o, "BA_ \"GenMsgCycleTime\" BO_ {} {};", m.id, m.cycle_ms);
        }
    }
    for m in msgs {
        if !m.other_senders.is_empty() {
            let _ = writeln!(
                o,
                "BO_TX_BU_ {} : {},{};",
                m.id,
                m.sender,
                m.other_senders.join(",")
            );
        }
    }
    for m in msgs {
        for s in &m.signals {
            if !s.values.is_empty() {
                let _ = write!(o, "VAL_ {} {}", m.id, s.name);
                for (v, d) in s.values {
                    let _ = write!(o, " {v} \"{d}\"");
                }
                o.push_str(" ;\n");
            }
        }
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn motorola_start_bits_match_the_mit_layout() {
        let cfg = BridgeConfig::from_toml_str(rmc_can_fixtures::ONE_MIT_JOINT).unwrap();
        let msgs = messages(&cfg).unwrap();
        let cmd = msgs.iter().find(|m| m.name == "m_MIT_Cmd").unwrap();
        let raw = mit::MitCommandRaw {
            p: 0xABCD,
            v: 0x123,
            kp: 0x456,
            kd: 0x789,
            t: 0xABC,
        };
        let bytes = raw.to_bytes();
        let got: Vec<u64> = cmd.signals.iter().map(|s| s.extract_raw(&bytes)).collect();
        assert_eq!(got, vec![0xABCD, 0x123, 0x456, 0x789, 0xABC]);
        let rep = msgs.iter().find(|m| m.name == "MIT_Reply_020").unwrap();
        let head = mit::MitReplyRaw {
            motor_id: 9,
            p: 0x1234,
            v: 0xFED,
            t: 0x0A5,
        }
        .to_bytes();
        let mut b = [0u8; 8];
        b[..6].copy_from_slice(&head);
        b[6] = 33;
        b[7] = 7;
        let got: Vec<u64> = rep.signals.iter().map(|s| s.extract_raw(&b)).collect();
        assert_eq!(got, vec![9, 0x1234, 0xFED, 0x0A5, 33, 7]);
    }

    #[test]
    fn sanitizes_names() {
        assert_eq!(sanitize("panda_joint1"), "panda_joint1");
        assert_eq!(sanitize("arm/elbow-joint"), "arm_elbow_joint");
        assert_eq!(sanitize("1st"), "J1st");
    }

    #[test]
    fn collisions_between_buses_are_reported() {
        let cfg = BridgeConfig::from_toml_str(rmc_can_fixtures::TWO_BUSES_ONE_NODE_ID).unwrap();
        assert!(matches!(
            generate(&cfg),
            Err(ConfigError::CobIdCollision { .. })
        ));
        let d0 = generate_for_bus(&cfg, "can0").unwrap();
        assert!(d0.contains("BO_ 513 joint1_RPDO1: 4 Master") && !d0.contains("joint2_RPDO1"));
    }
}
