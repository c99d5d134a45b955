//! The [`Message`]s of a configuration: the master's (NMT, SYNC, heartbeat) when a CiA 402 drive
//! is there, each CiA 402 joint's seven, each MIT joint's command, and one reply message per MIT
//! master id, multiplexed by motor. Signals take their bits from [`crate::layout`] and add the
//! joint's scaling.

use std::collections::BTreeMap;

use super::{sanitize, Message, Mux, Signal, MASTER_NODE};
use crate::cia402::{nmt, pdo, sdo, Cia402Scaling};
use crate::config::{BridgeConfig, JointConfig, JointProtocol, MitParams};
use crate::error::ConfigError;
use crate::layout::{self, Layout};
use crate::mit::{self, MitRanges};

/// The messages of the joints `joints` of `cfg`, sorted by id.
pub(super) fn messages<'a>(cfg: &'a BridgeConfig, joints: Vec<&'a JointConfig>) -> Result<Vec<Message>, ConfigError> {
    let mut b = Builder {
        cfg,
        joints,
        master: vec![MASTER_NODE.to_string()],
        cycle_ms: period_ms(cfg.master.rate_hz),
        heartbeat_ms: u32::from(cfg.master.heartbeat_ms),
        drive_heartbeat_ms: u32::from(cfg.master.drive_heartbeat_ms()),
        messages: BTreeMap::new(),
    };
    b.master_messages()?;
    let mut replies = BTreeMap::new();
    for j in b.joints.clone() {
        match j.protocol {
            JointProtocol::Cia402(_) => b.cia402_joint(j)?,
            JointProtocol::Mit(p) => {
                let ranges = p.ranges().map_err(|source| ConfigError::Codec { joint: j.name.clone(), source })?;
                b.mit_command(j, &ranges)?;
                b.mit_reply(&mut replies, j, &p, &ranges)?;
            }
        }
    }
    for (_, (m, bus)) in replies {
        b.add(m, &bus)?;
    }
    Ok(b.messages.into_values().map(|(m, _)| m).collect())
}

/// The DBC cycle time of a rate: 1000 / rate_hz ms, rounded, at least 1.
fn period_ms(rate_hz: u32) -> u32 {
    ((1000.0 / f64::from(rate_hz.max(1))).round() as u32).max(1)
}

/// Replies per MIT master id: the message and the bus it is on.
type Replies = BTreeMap<u16, (Message, String)>;

struct Builder<'a> {
    cfg: &'a BridgeConfig,
    joints: Vec<&'a JointConfig>,
    /// The master as the only receiver.
    master: Vec<String>,
    /// DBC cycle time of the cyclic frames, ms.
    cycle_ms: u32,
    /// The master's heartbeat period (`[master] heartbeat_ms`), ms.
    heartbeat_ms: u32,
    /// The CiA 402 drives' heartbeat period (`[master] drive_heartbeat_ms()`, 0x1017), ms.
    drive_heartbeat_ms: u32,
    /// (message, bus of origin)
    messages: BTreeMap<u16, (Message, String)>,
}

/// A message the master sends (no other senders).
fn from_master(id: u16, name: String, dlc: u8, signals: Vec<Signal>) -> Message {
    Message {
        id,
        name,
        dlc,
        sender: MASTER_NODE.into(),
        other_senders: vec![],
        signals,
        cycle_ms: 0,
        comment: String::new(),
    }
}

/// A CiA 402 joint as its messages name it.
struct Drive<'a> {
    joint: &'a JointConfig,
    /// Its DBC node name.
    name: String,
    /// Itself as the only receiver.
    me: Vec<String>,
    /// Node id as a COB-ID offset.
    node: u16,
    /// "joint J on BUS, node N", for comments.
    context: String,
}

impl<'a> Drive<'a> {
    fn new(joint: &'a JointConfig) -> Self {
        let name = sanitize(&joint.name);
        Self {
            joint,
            me: vec![name.clone()],
            name,
            node: u16::from(joint.node_id),
            context: format!("joint {} on {}, node {}", joint.name, joint.bus, joint.node_id),
        }
    }

    /// A message this drive sends.
    fn sends(&self, id: u16, name: String, dlc: u8, signals: Vec<Signal>) -> Message {
        Message { sender: self.name.clone(), ..from_master(id, name, dlc, signals) }
    }
}

/// The four raw signals of an SDO request or response.
fn sdo_signals(layout: &Layout<4>, rx: &[String]) -> Vec<Signal> {
    let [command, index, subindex, data] = &layout.fields;
    vec![
        Signal::raw(command, rx, "SDO command specifier"),
        Signal::raw(index, rx, "object index"),
        Signal::raw(subindex, rx, "object subindex"),
        Signal::raw(data, rx, "expedited data (little-endian) or abort code"),
    ]
}

impl Builder<'_> {
    fn add(&mut self, m: Message, bus: &str) -> Result<(), ConfigError> {
        if let Some((old, old_bus)) = self.messages.get(&m.id) {
            return Err(ConfigError::CobIdCollision {
                bus: if old_bus == bus { bus.to_string() } else { format!("{old_bus} + {bus} (one DBC)") },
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

    /// NMT, SYNC and the master's heartbeat, on the bus of the first CiA 402 joint (none
    /// without one).
    fn master_messages(&mut self) -> Result<(), ConfigError> {
        let Some(bus) =
            self.joints.iter().find(|j| matches!(j.protocol, JointProtocol::Cia402(_))).map(|j| j.bus.clone())
        else {
            return Ok(());
        };
        let all = self.cia_nodes();
        let [command, node] = &layout::NMT.fields;
        self.add(
            Message {
                comment: "CiA 301 NMT node control".into(),
                ..from_master(
                    nmt::NMT_ID,
                    "NMT".into(),
                    layout::NMT.dlc,
                    vec![
                        Signal::raw(command, &all, "NMT command specifier"),
                        Signal::raw(node, &all, "addressed node, 0 = all"),
                    ],
                )
            },
            &bus,
        )?;
        self.add(
            Message {
                cycle_ms: self.cycle_ms,
                comment:
                    "CiA 301 SYNC without counter; every PDO is sent or applied on each SYNC (transmission type 1)"
                        .into(),
                ..from_master(nmt::SYNC_ID, "SYNC".into(), 0, vec![])
            },
            &bus,
        )?;
        let [state] = &layout::HEARTBEAT.fields;
        let id = self.cfg.master.node_id;
        self.add(
            Message {
                cycle_ms: self.heartbeat_ms,
                comment: format!("heartbeat of the bridge, node {id}"),
                ..from_master(
                    nmt::HEARTBEAT_BASE + u16::from(id),
                    "Master_Heartbeat".into(),
                    layout::HEARTBEAT.dlc,
                    vec![Signal::raw(state, &all, "NMT state of the master")],
                )
            },
            &bus,
        )
    }

    /// The seven messages of a CiA 402 joint: its PDOs, EMCY, SDO pair and heartbeat.
    fn cia402_joint(&mut self, j: &JointConfig) -> Result<(), ConfigError> {
        let Some(s) = j.cia402_scaling() else {
            return Ok(());
        };
        let drive = Drive::new(j);
        self.cia402_pdos(&drive, &s)?;
        self.cia402_services(&drive)
    }

    /// RPDO1, TPDO1 and TPDO2, their fields scaled to joint units.
    fn cia402_pdos(&mut self, drive: &Drive<'_>, s: &Cia402Scaling) -> Result<(), ConfigError> {
        let (jn, n, me, master) = (&drive.name, drive.node, &drive.me, &self.master);
        let d = drive.joint.direction.sign();
        let t_f = d * s.torque_step_nm();
        let p_f = d * s.position_step_rad();
        let p_o = -f64::from(s.offset_counts) * p_f;
        let v_f = d * s.velocity_step_rad_s();

        let [controlword, target_torque] = &layout::RPDO1.fields;
        let target_comment = format!(
            "0x6071 target torque, per mille of rated motor torque {} mNm, as joint torque (gear ratio {})",
            s.rated_torque_mnm, s.gear_ratio
        );
        let rpdo1 = vec![
            Signal::raw(controlword, me, "0x6040 controlword"),
            Signal { factor: t_f, unit: "Nm", ..Signal::raw(target_torque, me, target_comment) },
        ];
        let [statusword, torque_actual] = &layout::TPDO1.fields;
        let torque_comment = "0x6077 torque actual value as joint torque";
        let tpdo1 = vec![
            Signal::raw(statusword, master, "0x6041 statusword"),
            Signal { factor: t_f, unit: "Nm", ..Signal::raw(torque_actual, master, torque_comment) },
        ];
        let [position, velocity] = &layout::TPDO2.fields;
        let position_comment = format!(
            "0x6064 position actual value as joint position ({} counts per motor rad, offset {} counts)",
            s.counts_per_rad, s.offset_counts
        );
        let velocity_comment = format!(
            "0x606C velocity actual value as joint velocity ({} counts/s per motor rad/s)",
            s.velocity_counts_per_rad_s
        );
        let tpdo2 = vec![
            Signal { factor: p_f, offset: p_o, unit: "rad", ..Signal::raw(position, master, position_comment) },
            Signal { factor: v_f, unit: "rad/s", ..Signal::raw(velocity, master, velocity_comment) },
        ];
        let cyclic = |m: Message, what: &str| Message {
            cycle_ms: self.cycle_ms,
            comment: format!("{what} of {}", drive.context),
            ..m
        };
        let rpdo1 = from_master(pdo::RPDO1_BASE + n, format!("{jn}_RPDO1"), layout::RPDO1.dlc, rpdo1);
        let tpdo1 = drive.sends(pdo::TPDO1_BASE + n, format!("{jn}_TPDO1"), layout::TPDO1.dlc, tpdo1);
        let tpdo2 = drive.sends(pdo::TPDO2_BASE + n, format!("{jn}_TPDO2"), layout::TPDO2.dlc, tpdo2);
        let (rpdo1, tpdo1, tpdo2) = (cyclic(rpdo1, "RPDO1"), cyclic(tpdo1, "TPDO1"), cyclic(tpdo2, "TPDO2"));
        self.add(rpdo1, &drive.joint.bus)?;
        self.add(tpdo1, &drive.joint.bus)?;
        self.add(tpdo2, &drive.joint.bus)
    }

    /// EMCY, SDO response and request, heartbeat.
    fn cia402_services(&mut self, drive: &Drive<'_>) -> Result<(), ConfigError> {
        let (jn, n, me, master) = (&drive.name, drive.node, &drive.me, &self.master);
        let ctx = &drive.context;
        let [code, register, vendor] = &layout::EMCY.fields;
        let emcy = vec![
            Signal::raw(code, master, "emergency error code, 0 = error reset"),
            Signal::raw(register, master, "0x1001 error register"),
            Signal::raw(vendor, master, "manufacturer-specific error field"),
        ];
        let emcy = Message {
            comment: format!("EMCY of {ctx}"),
            ..drive.sends(nmt::EMCY_BASE + n, format!("{jn}_EMCY"), layout::EMCY.dlc, emcy)
        };
        let response = Message {
            comment: format!("SDO server to client, {ctx}"),
            ..drive.sends(
                sdo::RESPONSE_BASE + n,
                format!("{jn}_SDO_Resp"),
                layout::SDO_RESPONSE.dlc,
                sdo_signals(&layout::SDO_RESPONSE, master),
            )
        };
        let request = Message {
            comment: format!("SDO client to server, {ctx}"),
            ..from_master(
                sdo::REQUEST_BASE + n,
                format!("{jn}_SDO_Req"),
                layout::SDO_REQUEST.dlc,
                sdo_signals(&layout::SDO_REQUEST, me),
            )
        };
        let [state] = &layout::HEARTBEAT.fields;
        let heartbeat = Message {
            cycle_ms: self.drive_heartbeat_ms,
            comment: format!("heartbeat / boot-up of {ctx}"),
            ..drive.sends(
                nmt::HEARTBEAT_BASE + n,
                format!("{jn}_Heartbeat"),
                layout::HEARTBEAT.dlc,
                vec![Signal::raw(state, master, "NMT state (0 = boot-up)")],
            )
        };
        let bus = &drive.joint.bus;
        self.add(emcy, bus)?;
        self.add(response, bus)?;
        self.add(request, bus)?;
        self.add(heartbeat, bus)
    }

    /// The command message of an MIT joint, its fields scaled to joint units.
    fn mit_command(&mut self, j: &JointConfig, r: &MitRanges) -> Result<(), ConfigError> {
        let jn = sanitize(&j.name);
        let me = vec![jn.clone()];
        let n2 = j.gear_ratio * j.gear_ratio;
        let [p, v, kp, kd, t] = &layout::MIT_COMMAND.fields;
        let dir_v = mit_scaled(j, r.v, mit::V_BITS, 1.0 / j.gear_ratio, true);
        let (kp_s, kd_s) = (mit_scaled(j, r.kp, mit::KP_BITS, n2, false), mit_scaled(j, r.kd, mit::KD_BITS, n2, false));
        let dir_t = mit_scaled(j, r.t, mit::T_BITS, j.gear_ratio, true);
        let signals = vec![
            Signal {
                unit: "rad",
                ..Signal::raw(p, &me, "position set-point as joint position").scaled(mit_position(j, r))
            },
            Signal { unit: "rad/s", ..Signal::raw(v, &me, "velocity set-point as joint velocity").scaled(dir_v) },
            Signal { unit: "Nm/rad", ..Signal::raw(kp, &me, "stiffness as joint stiffness").scaled(kp_s) },
            Signal { unit: "Nms/rad", ..Signal::raw(kd, &me, "damping as joint damping").scaled(kd_s) },
            Signal { unit: "Nm", ..Signal::raw(t, &me, "feed-forward torque as joint torque").scaled(dir_t) },
        ];
        self.add(
            Message {
                cycle_ms: self.cycle_ms,
                comment: format!(
                    "MIT-mode command to joint {} on {}, motor {} (special frames FF FF FF FF FF FF FF FC/FD/FE: enter/exit motor mode, set zero)",
                    j.name, j.bus, j.node_id
                ),
                ..from_master(
                    u16::from(j.node_id),
                    format!("{jn}_MIT_Cmd"),
                    layout::MIT_COMMAND.dlc,
                    signals,
                )
            },
            &j.bus,
        )
    }

    /// Adds an MIT joint's reply signals (multiplexed by its motor id) to the reply message of
    /// its master id, creating that message for the first motor.
    fn mit_reply(
        &self,
        replies: &mut Replies,
        j: &JointConfig,
        p: &MitParams,
        r: &MitRanges,
    ) -> Result<(), ConfigError> {
        let me = sanitize(&j.name);
        let (m, _) = replies.entry(p.master_id).or_insert_with(|| {
            let motor = Signal {
                mux: Mux::Switch,
                ..Signal::raw(&layout::MIT_REPLY.fields[0], &self.master, "motor id (byte 0), selects the motor")
            };
            (
                Message {
                    id: p.master_id,
                    name: format!("MIT_Reply_{:03X}", p.master_id),
                    dlc: layout::MIT_REPLY.dlc,
                    sender: me.clone(),
                    other_senders: vec![],
                    signals: vec![motor],
                    cycle_ms: self.cycle_ms,
                    comment: "MIT-mode replies of the motors with this master id (DLC 6 to 8: bytes 6 and 7 are model specific and optional)".into(),
                },
                j.bus.clone(),
            )
        });
        let id = u32::from(j.node_id);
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
        m.signals
            .extend(mit_reply_signals(j, r, &self.master).into_iter().map(|s| Signal { mux: Mux::Value(id), ..s }));
        Ok(())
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

/// Factor and offset of another MIT field scaled by `scale` (and the direction if `directed`).
fn mit_scaled(j: &JointConfig, range: mit::Range, bits: u32, scale: f64, directed: bool) -> (f64, f64) {
    let d = if directed { j.direction.sign() } else { 1.0 };
    (d * range.step(bits) * scale, d * range.min * scale)
}

/// The reply signals of one MIT joint (not yet multiplexed), named `<joint>_<field>`.
fn mit_reply_signals(j: &JointConfig, r: &MitRanges, master: &[String]) -> Vec<Signal> {
    let jn = sanitize(&j.name);
    let [_, p, v, t, temperature, error] = &layout::MIT_REPLY.fields;
    let named = |s: Signal| Signal { name: format!("{jn}_{}", s.name), ..s };
    let dir_v = mit_scaled(j, r.v, mit::V_BITS, 1.0 / j.gear_ratio, true);
    let dir_t = mit_scaled(j, r.t_reply, mit::T_BITS, j.gear_ratio, true);
    let name = &j.name;
    vec![
        named(Signal {
            unit: "rad",
            ..Signal::raw(p, master, format!("position of joint {name}")).scaled(mit_position(j, r))
        }),
        named(Signal { unit: "rad/s", ..Signal::raw(v, master, format!("velocity of joint {name}")).scaled(dir_v) }),
        named(Signal {
            unit: "Nm",
            ..Signal::raw(t, master, format!("torque of joint {name} (reply range)")).scaled(dir_t)
        }),
        named(Signal {
            unit: "degC",
            ..Signal::raw(temperature, master, "byte 6 if sent (model specific: temperature)")
        }),
        named(Signal::raw(error, master, "byte 7 if sent (model specific: error code)")),
    ]
}
