//! CiA 301 network management: NMT commands, SYNC, heartbeat and EMCY frames, and the NMT
//! state machine of a node.
//!
//! | message   | COB-ID        | DLC | layout                                                    |
//! |-----------|---------------|-----|-----------------------------------------------------------|
//! | NMT       | 0x000         | 2   | b0 command (0x01/0x02/0x80/0x81/0x82), b1 node id (0 = all) |
//! | SYNC      | 0x080         | 0/1 | optional counter 1..=240                                  |
//! | EMCY      | 0x080 + node  | 8   | error code u16 LE, error register u8, 5 vendor bytes       |
//! | heartbeat | 0x700 + node  | 1   | NMT state (0x00, 0x04, 0x05, 0x7F)                         |
//!
//! The layouts are declared once in [`crate::layout`], which these codecs are tested against.
//! All functions here are pure. Real-time: allocation-free.

use embedded_can::Frame;

use crate::error::CodecError;
use crate::frame::{build, check_node_id, expect};

/// COB-ID of NMT commands.
pub const NMT_ID: u16 = 0x000;
/// COB-ID of SYNC.
pub const SYNC_ID: u16 = 0x080;
/// Base COB-ID of EMCY (plus node id).
pub const EMCY_BASE: u16 = 0x080;
/// Base COB-ID of heartbeat / boot-up (plus node id).
pub const HEARTBEAT_BASE: u16 = 0x700;
/// Largest SYNC counter value (CiA 301 object 0x1019).
pub const SYNC_COUNTER_MAX: u8 = 240;

/// An NMT command specifier.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum NmtCommand {
    /// 0x01: start remote node (→ operational).
    Start,
    /// 0x02: stop remote node (→ stopped).
    Stop,
    /// 0x80: enter pre-operational.
    EnterPreOperational,
    /// 0x81: reset node (application and communication).
    ResetNode,
    /// 0x82: reset communication.
    ResetCommunication,
}

impl NmtCommand {
    /// The command byte.
    #[must_use]
    pub const fn code(self) -> u8 {
        match self {
            Self::Start => 0x01,
            Self::Stop => 0x02,
            Self::EnterPreOperational => 0x80,
            Self::ResetNode => 0x81,
            Self::ResetCommunication => 0x82,
        }
    }

    /// The command for a byte, if any.
    #[must_use]
    pub const fn from_code(code: u8) -> Option<Self> {
        match code {
            0x01 => Some(Self::Start),
            0x02 => Some(Self::Stop),
            0x80 => Some(Self::EnterPreOperational),
            0x81 => Some(Self::ResetNode),
            0x82 => Some(Self::ResetCommunication),
            _ => None,
        }
    }
}

/// An NMT frame: a command for one node (1..=127) or for all (`node_id == 0`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Nmt {
    /// The command.
    pub command: NmtCommand,
    /// Addressed node, 0 = all nodes.
    pub node_id: u8,
}

impl Nmt {
    /// Whether this command addresses node `node_id`.
    #[must_use]
    pub fn addresses(&self, node_id: u8) -> bool {
        self.node_id == 0 || self.node_id == node_id
    }

    /// Encodes the frame (id 0x000, DLC 2).
    pub fn encode<F: Frame>(&self) -> Result<F, CodecError> {
        if self.node_id != 0 {
            check_node_id(self.node_id)?;
        }
        build(NMT_ID, &[self.command.code(), self.node_id])
    }

    /// Decodes an NMT frame.
    pub fn decode<F: Frame>(frame: &F) -> Result<Self, CodecError> {
        let d = expect(frame, NMT_ID, 2, 2)?;
        let command = NmtCommand::from_code(d[0]).ok_or(CodecError::UnknownCommand {
            what: "NMT command",
            value: d[0],
            id: u32::from(NMT_ID),
        })?;
        if d[1] > 127 {
            return Err(CodecError::InvalidNodeId { node_id: d[1] });
        }
        Ok(Self { command, node_id: d[1] })
    }
}

/// A SYNC frame, optionally with a counter (1..=240).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Sync {
    /// The SYNC counter, if the producer sends one (DLC 1).
    pub counter: Option<u8>,
}

impl Sync {
    /// Encodes the frame (id 0x080, DLC 0 or 1).
    pub fn encode<F: Frame>(&self) -> Result<F, CodecError> {
        match self.counter {
            None => build(SYNC_ID, &[]),
            Some(c) => build(SYNC_ID, &[check_sync_counter(c)?]),
        }
    }

    /// Decodes a SYNC frame.
    pub fn decode<F: Frame>(frame: &F) -> Result<Self, CodecError> {
        let d = expect(frame, SYNC_ID, 0, 1)?;
        Ok(Self {
            counter: match d.first() {
                None => None,
                Some(&c) => Some(check_sync_counter(c)?),
            },
        })
    }
}

fn check_sync_counter(c: u8) -> Result<u8, CodecError> {
    if (1..=SYNC_COUNTER_MAX).contains(&c) {
        Ok(c)
    } else {
        Err(CodecError::FieldOutOfRange {
            field: "SYNC counter",
            value: i64::from(c),
            min: 1,
            max: i64::from(SYNC_COUNTER_MAX),
        })
    }
}

/// NMT state of a node, as reported in its heartbeat.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum NodeState {
    /// 0x00: boot-up (sent once after initialisation).
    BootUp,
    /// 0x04: stopped.
    Stopped,
    /// 0x05: operational (PDOs active).
    Operational,
    /// 0x7F: pre-operational (SDO only).
    PreOperational,
}

impl NodeState {
    /// The heartbeat state byte.
    #[must_use]
    pub const fn code(self) -> u8 {
        match self {
            Self::BootUp => 0x00,
            Self::Stopped => 0x04,
            Self::Operational => 0x05,
            Self::PreOperational => 0x7F,
        }
    }

    /// The state for a heartbeat byte, if any.
    #[must_use]
    pub const fn from_code(code: u8) -> Option<Self> {
        match code {
            0x00 => Some(Self::BootUp),
            0x04 => Some(Self::Stopped),
            0x05 => Some(Self::Operational),
            0x7F => Some(Self::PreOperational),
            _ => None,
        }
    }

    /// The NMT state machine of a node (CiA 301 §7.3.2): the state after `command`.
    ///
    /// Boot-up is the transient state after initialisation; a node in `BootUp` enters
    /// pre-operational by itself ([`NodeState::after_boot`]). Reset node / reset communication
    /// return to `BootUp` (the node then sends its boot-up frame again).
    #[must_use]
    pub const fn on_command(self, command: NmtCommand) -> Self {
        match command {
            NmtCommand::Start => Self::Operational,
            NmtCommand::Stop => Self::Stopped,
            NmtCommand::EnterPreOperational => Self::PreOperational,
            NmtCommand::ResetNode | NmtCommand::ResetCommunication => Self::BootUp,
        }
    }

    /// The automatic transition after the boot-up frame was sent.
    #[must_use]
    pub const fn after_boot(self) -> Self {
        match self {
            Self::BootUp => Self::PreOperational,
            s => s,
        }
    }

    /// Whether PDOs are exchanged in this state.
    #[must_use]
    pub const fn pdo_active(self) -> bool {
        matches!(self, Self::Operational)
    }

    /// Whether SDOs are served in this state.
    #[must_use]
    pub const fn sdo_active(self) -> bool {
        matches!(self, Self::Operational | Self::PreOperational)
    }
}

/// A heartbeat (or boot-up, state 0x00) frame of a node.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Heartbeat {
    /// Producing node, 1..=127.
    pub node_id: u8,
    /// Its NMT state.
    pub state: NodeState,
}

impl Heartbeat {
    /// Encodes the frame (id 0x700 + node, DLC 1).
    pub fn encode<F: Frame>(&self) -> Result<F, CodecError> {
        let n = check_node_id(self.node_id)?;
        build(HEARTBEAT_BASE + u16::from(n), &[self.state.code()])
    }

    /// Decodes the heartbeat of node `node_id`.
    pub fn decode<F: Frame>(node_id: u8, frame: &F) -> Result<Self, CodecError> {
        let n = check_node_id(node_id)?;
        let id = HEARTBEAT_BASE + u16::from(n);
        let d = expect(frame, id, 1, 1)?;
        let state = NodeState::from_code(d[0]).ok_or(CodecError::UnknownCommand {
            what: "heartbeat state",
            value: d[0],
            id: u32::from(id),
        })?;
        Ok(Self { node_id: n, state })
    }
}

/// CiA 301 emergency message.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Emcy {
    /// Producing node, 1..=127.
    pub node_id: u8,
    /// Emergency error code (CiA 301 table 21 / CiA 402); 0x0000 = error reset / no error.
    pub error_code: u16,
    /// Error register (object 0x1001).
    pub error_register: u8,
    /// Manufacturer-specific error field.
    pub vendor: [u8; 5],
}

impl Emcy {
    /// 0x0000: error reset or no error.
    pub const ERROR_RESET: u16 = 0x0000;
    /// 0x1000: generic error.
    pub const GENERIC: u16 = 0x1000;
    /// 0x2310: continuous over-current (CiA 402).
    pub const OVER_CURRENT: u16 = 0x2310;
    /// 0x3210: DC link over-voltage.
    pub const OVER_VOLTAGE: u16 = 0x3210;
    /// 0x3220: DC link under-voltage.
    pub const UNDER_VOLTAGE: u16 = 0x3220;
    /// 0x4200: device temperature.
    pub const TEMPERATURE: u16 = 0x4200;
    /// 0x7305: incremental sensor 1 fault (encoder).
    pub const ENCODER: u16 = 0x7305;
    /// 0x8130: heartbeat / life guard error.
    pub const HEARTBEAT: u16 = 0x8130;
    /// 0x8611: following error.
    pub const FOLLOWING_ERROR: u16 = 0x8611;

    /// Whether this EMCY reports that the errors were reset (code 0x0000).
    #[must_use]
    pub fn is_reset(&self) -> bool {
        self.error_code == Self::ERROR_RESET
    }

    /// A short description of well-known error codes.
    #[must_use]
    pub fn description(code: u16) -> &'static str {
        match code {
            0x0000 => "error reset or no error",
            0x1000 => "generic error",
            0x2310 => "continuous over-current",
            0x2320 => "short circuit / earth leakage",
            0x3210 => "DC link over-voltage",
            0x3220 => "DC link under-voltage",
            0x4200 | 0x4210 => "excess temperature device",
            0x4310 => "excess temperature drive",
            0x5530 => "data storage (EEPROM)",
            0x7305 => "incremental sensor 1 fault",
            0x8130 => "life guard or heartbeat error",
            0x8611 => "following error",
            0xFF00..=0xFFFF => "device specific",
            _ => match code & 0xF000 {
                0x2000 => "current",
                0x3000 => "voltage",
                0x4000 => "temperature",
                0x5000 => "device hardware",
                0x6000 => "device software",
                0x7000 => "additional modules",
                0x8000 => "monitoring / communication",
                0x9000 => "external error",
                _ => "unknown",
            },
        }
    }

    /// Encodes the frame (id 0x080 + node, DLC 8).
    pub fn encode<F: Frame>(&self) -> Result<F, CodecError> {
        let n = check_node_id(self.node_id)?;
        let c = self.error_code.to_le_bytes();
        let v = self.vendor;
        build(EMCY_BASE + u16::from(n), &[c[0], c[1], self.error_register, v[0], v[1], v[2], v[3], v[4]])
    }

    /// Decodes the EMCY of node `node_id`.
    pub fn decode<F: Frame>(node_id: u8, frame: &F) -> Result<Self, CodecError> {
        let n = check_node_id(node_id)?;
        let d = expect(frame, EMCY_BASE + u16::from(n), 8, 8)?;
        Ok(Self {
            node_id: n,
            error_code: u16::from_le_bytes([d[0], d[1]]),
            error_register: d[2],
            vendor: [d[3], d[4], d[5], d[6], d[7]],
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::ClassicFrame;

    #[test]
    fn nmt_bytes() {
        let f: ClassicFrame = Nmt { command: NmtCommand::Start, node_id: 0 }.encode().unwrap();
        assert_eq!(f.raw_id(), 0);
        assert_eq!(f.data(), &[0x01, 0x00]);
        let f: ClassicFrame = Nmt { command: NmtCommand::ResetCommunication, node_id: 5 }.encode().unwrap();
        assert_eq!(f.data(), &[0x82, 0x05]);
        let bad = ClassicFrame::standard(0, &[0x03, 1]).unwrap();
        assert!(matches!(Nmt::decode(&bad), Err(CodecError::UnknownCommand { value: 3, .. })));
        let bad = ClassicFrame::standard(0, &[0x01, 200]).unwrap();
        assert!(matches!(Nmt::decode(&bad), Err(CodecError::InvalidNodeId { node_id: 200 })));
    }

    #[test]
    fn sync_with_and_without_counter() {
        let f: ClassicFrame = Sync::default().encode().unwrap();
        assert_eq!((f.raw_id(), f.dlc()), (0x80, 0));
        assert_eq!(Sync::decode(&f).unwrap(), Sync::default());
        let f: ClassicFrame = Sync { counter: Some(7) }.encode().unwrap();
        assert_eq!(f.data(), &[7]);
        assert_eq!(Sync::decode(&f).unwrap().counter, Some(7));
        let bad = ClassicFrame::standard(0x80, &[241]).unwrap();
        assert!(matches!(Sync::decode(&bad), Err(CodecError::FieldOutOfRange { .. })));
        let bad = ClassicFrame::standard(0x80, &[1, 2]).unwrap();
        assert!(matches!(Sync::decode(&bad), Err(CodecError::WrongDlc { .. })));
    }

    #[test]
    fn heartbeat_and_emcy_bytes() {
        let f: ClassicFrame = Heartbeat { node_id: 3, state: NodeState::PreOperational }.encode().unwrap();
        assert_eq!((f.raw_id(), f.data()), (0x703, &[0x7F][..]));
        assert!(Heartbeat::decode(4, &f).is_err());
        let e = Emcy { node_id: 3, error_code: Emcy::OVER_CURRENT, error_register: 0x03, vendor: [1, 2, 3, 4, 5] };
        let f: ClassicFrame = e.encode().unwrap();
        assert_eq!(f.raw_id(), 0x83);
        assert_eq!(f.data(), &[0x10, 0x23, 0x03, 1, 2, 3, 4, 5]);
        assert_eq!(Emcy::decode(3, &f).unwrap(), e);
        assert!(!e.is_reset());
    }

    #[test]
    fn nmt_state_machine() {
        let s = NodeState::BootUp.after_boot();
        assert_eq!(s, NodeState::PreOperational);
        let s = s.on_command(NmtCommand::Start);
        assert!(s.pdo_active());
        let s = s.on_command(NmtCommand::Stop);
        assert!(!s.sdo_active());
        assert_eq!(s.on_command(NmtCommand::ResetNode), NodeState::BootUp);
    }
}
