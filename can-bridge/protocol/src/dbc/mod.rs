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
//! Where each signal sits (start bit, length, byte order, sign, value names) is not written
//! here: it comes from the frame layouts of [`crate::layout`], against which the codecs are
//! tested. MIT fields are big-endian (Motorola, `@0`).
//!
//! MIT motors that share a master id share one reply message, multiplexed by byte 0 (the motor
//! id). [`generate`] describes all buses in one file and fails if two buses use one CAN id for
//! different frames; [`generate_for_bus`] describes one bus.
//!
//! `build.rs` turns a configuration into [`Message`]s, `render.rs` writes them as DBC text.

mod build;
mod render;

use crate::config::BridgeConfig;
use crate::error::ConfigError;
use crate::layout::Field;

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

/// One DBC signal: a field of the frame's layout with its physical scaling.
#[derive(Debug, Clone, PartialEq)]
pub struct Signal {
    /// Name (C identifier): the field's, prefixed with the joint in a multiplexed MIT reply.
    pub name: String,
    /// Where the raw value sits: start bit, length, byte order, sign, value names.
    pub field: Field,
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
    /// Comment.
    pub comment: String,
}

impl Signal {
    /// `field` as a raw integer (factor 1, offset 0, no unit), not multiplexed, received by
    /// `receivers`. Scaled signals are built from it with struct update syntax.
    #[must_use]
    pub fn raw(field: &Field, receivers: &[String], comment: impl Into<String>) -> Self {
        Self {
            name: field.name.to_string(),
            field: *field,
            factor: 1.0,
            offset: 0.0,
            unit: "",
            mux: Mux::None,
            receivers: receivers.to_vec(),
            comment: comment.into(),
        }
    }

    /// The same signal with `physical = raw · factor + offset`, `(factor, offset)` given as a
    /// pair (the scaling helpers return one).
    #[must_use]
    pub fn scaled(self, (factor, offset): (f64, f64)) -> Self {
        Self { factor, offset, ..self }
    }

    /// The signal's raw (unscaled, unsigned) bits in `data`, as DBC defines them (see
    /// [`Field::extract`]).
    #[must_use]
    pub fn extract_raw(&self, data: &[u8; 8]) -> u64 {
        self.field.extract(data)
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
    let mut s: String = name.chars().map(|c| if c.is_ascii_alphanumeric() || c == '_' { c } else { '_' }).collect();
    if s.is_empty() || s.starts_with(|c: char| c.is_ascii_digit()) {
        s.insert(0, 'J');
    }
    s
}

/// The messages of all buses of `cfg`, sorted by id.
pub fn messages(cfg: &BridgeConfig) -> Result<Vec<Message>, ConfigError> {
    build::messages(cfg, cfg.joints.iter().collect())
}

/// The messages of bus `interface`, sorted by id.
pub fn messages_for_bus(cfg: &BridgeConfig, interface: &str) -> Result<Vec<Message>, ConfigError> {
    build::messages(cfg, cfg.joints_on(interface).collect())
}

/// A DBC file describing every frame of every bus of `cfg`. Fails with
/// [`ConfigError::CobIdCollision`] if two buses use one id for different frames (then generate one
/// file per bus with [`generate_for_bus`]).
pub fn generate(cfg: &BridgeConfig) -> Result<String, ConfigError> {
    Ok(render::render(cfg, &messages(cfg)?, "all buses"))
}

/// A DBC file describing the frames of bus `interface`.
pub fn generate_for_bus(cfg: &BridgeConfig, interface: &str) -> Result<String, ConfigError> {
    Ok(render::render(cfg, &messages_for_bus(cfg, interface)?, interface))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mit;

    #[test]
    fn motorola_start_bits_match_the_mit_layout() {
        let cfg = BridgeConfig::from_toml_str(rmc_can_fixtures::ONE_MIT_JOINT).unwrap();
        let msgs = messages(&cfg).unwrap();
        let cmd = msgs.iter().find(|m| m.name == "m_MIT_Cmd").unwrap();
        let raw = mit::MitCommandRaw { p: 0xABCD, v: 0x123, kp: 0x456, kd: 0x789, t: 0xABC };
        let bytes = raw.to_bytes();
        let got: Vec<u64> = cmd.signals.iter().map(|s| s.extract_raw(&bytes)).collect();
        assert_eq!(got, vec![0xABCD, 0x123, 0x456, 0x789, 0xABC]);
        let rep = msgs.iter().find(|m| m.name == "MIT_Reply_020").unwrap();
        let head = mit::MitReplyRaw { motor_id: 9, p: 0x1234, v: 0xFED, t: 0x0A5 }.to_bytes();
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
        assert!(matches!(generate(&cfg), Err(ConfigError::CobIdCollision { .. })));
        let d0 = generate_for_bus(&cfg, "can0").unwrap();
        assert!(d0.contains("BO_ 513 joint1_RPDO1: 4 Master") && !d0.contains("joint2_RPDO1"));
    }
}
