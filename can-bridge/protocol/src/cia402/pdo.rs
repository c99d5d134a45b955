//! The default CST process data objects (little-endian, transmission type 1 = every SYNC).
//!
//! | PDO   | COB-ID       | DLC | content                                           |
//! |-------|--------------|-----|---------------------------------------------------|
//! | RPDO1 | 0x200 + node | 4   | controlword 0x6040 u16, target torque 0x6071 i16 (‰) |
//! | TPDO1 | 0x180 + node | 4   | statusword 0x6041 u16, torque actual 0x6077 i16 (‰)  |
//! | TPDO2 | 0x280 + node | 8   | position actual 0x6064 i32 (counts), velocity actual 0x606C i32 (counts/s) |
//!
//! The layouts are declared once in [`crate::layout`] ([`RPDO1`](crate::layout::RPDO1),
//! [`TPDO1`](crate::layout::TPDO1), [`TPDO2`](crate::layout::TPDO2)), which this codec is tested
//! against. Real-time: allocation-free.

use embedded_can::Frame;

use super::objects::{self, mapping_entry};
use super::state::{Controlword, Statusword};
use crate::error::CodecError;
use crate::frame::{build, check_node_id, expect};

/// Base COB-ID of RPDO1.
pub const RPDO1_BASE: u16 = 0x200;
/// Base COB-ID of TPDO1.
pub const TPDO1_BASE: u16 = 0x180;
/// Base COB-ID of TPDO2.
pub const TPDO2_BASE: u16 = 0x280;
/// Transmission type of all three PDOs: synchronous, every SYNC.
pub const TRANSMISSION_TYPE: u8 = 1;

/// Default mapping of RPDO1 (entries of object 0x1600).
pub const RPDO1_MAPPING: [u32; 2] =
    [mapping_entry(objects::CONTROLWORD, 0, 16), mapping_entry(objects::TARGET_TORQUE, 0, 16)];
/// Default mapping of TPDO1 (entries of object 0x1A00).
pub const TPDO1_MAPPING: [u32; 2] =
    [mapping_entry(objects::STATUSWORD, 0, 16), mapping_entry(objects::TORQUE_ACTUAL, 0, 16)];
/// Default mapping of TPDO2 (entries of object 0x1A01).
pub const TPDO2_MAPPING: [u32; 2] =
    [mapping_entry(objects::POSITION_ACTUAL, 0, 32), mapping_entry(objects::VELOCITY_ACTUAL, 0, 32)];

/// RPDO1, master → drive: controlword and target torque.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Rpdo1 {
    /// Controlword 0x6040.
    pub controlword: Controlword,
    /// Target torque 0x6071, per mille of rated torque (motor side).
    pub target_torque: i16,
}

/// TPDO1, drive → master: statusword and torque actual.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Tpdo1 {
    /// Statusword 0x6041.
    pub statusword: Statusword,
    /// Torque actual 0x6077, per mille of rated torque (motor side).
    pub torque_actual: i16,
}

/// TPDO2, drive → master: position and velocity actual.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Tpdo2 {
    /// Position actual 0x6064, encoder counts (motor side).
    pub position_actual: i32,
    /// Velocity actual 0x606C, counts/s (motor side).
    pub velocity_actual: i32,
}

fn le16(a: u16, b: u16) -> [u8; 4] {
    let a = a.to_le_bytes();
    let b = b.to_le_bytes();
    [a[0], a[1], b[0], b[1]]
}

impl Rpdo1 {
    /// Encodes for drive `node_id` (0x200 + node, DLC 4).
    pub fn encode<F: Frame>(&self, node_id: u8) -> Result<F, CodecError> {
        let n = check_node_id(node_id)?;
        build(RPDO1_BASE + u16::from(n), &le16(self.controlword.0, self.target_torque as u16))
    }
    /// Decodes the RPDO1 of drive `node_id`.
    pub fn decode<F: Frame>(node_id: u8, frame: &F) -> Result<Self, CodecError> {
        let n = check_node_id(node_id)?;
        let d = expect(frame, RPDO1_BASE + u16::from(n), 4, 4)?;
        Ok(Self {
            controlword: Controlword(u16::from_le_bytes([d[0], d[1]])),
            target_torque: i16::from_le_bytes([d[2], d[3]]),
        })
    }
}

impl Tpdo1 {
    /// Encodes for drive `node_id` (0x180 + node, DLC 4).
    pub fn encode<F: Frame>(&self, node_id: u8) -> Result<F, CodecError> {
        let n = check_node_id(node_id)?;
        build(TPDO1_BASE + u16::from(n), &le16(self.statusword.0, self.torque_actual as u16))
    }
    /// Decodes the TPDO1 of drive `node_id`.
    pub fn decode<F: Frame>(node_id: u8, frame: &F) -> Result<Self, CodecError> {
        let n = check_node_id(node_id)?;
        let d = expect(frame, TPDO1_BASE + u16::from(n), 4, 4)?;
        Ok(Self {
            statusword: Statusword(u16::from_le_bytes([d[0], d[1]])),
            torque_actual: i16::from_le_bytes([d[2], d[3]]),
        })
    }
}

impl Tpdo2 {
    /// Encodes for drive `node_id` (0x280 + node, DLC 8).
    pub fn encode<F: Frame>(&self, node_id: u8) -> Result<F, CodecError> {
        let n = check_node_id(node_id)?;
        let p = self.position_actual.to_le_bytes();
        let v = self.velocity_actual.to_le_bytes();
        build(TPDO2_BASE + u16::from(n), &[p[0], p[1], p[2], p[3], v[0], v[1], v[2], v[3]])
    }
    /// Decodes the TPDO2 of drive `node_id`.
    pub fn decode<F: Frame>(node_id: u8, frame: &F) -> Result<Self, CodecError> {
        let n = check_node_id(node_id)?;
        let d = expect(frame, TPDO2_BASE + u16::from(n), 8, 8)?;
        Ok(Self {
            position_actual: i32::from_le_bytes([d[0], d[1], d[2], d[3]]),
            velocity_actual: i32::from_le_bytes([d[4], d[5], d[6], d[7]]),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::CodecError;
    use crate::frame::ClassicFrame;

    #[test]
    fn pdo_bytes() {
        let f: ClassicFrame = Rpdo1 { controlword: Controlword(0x000F), target_torque: -100 }.encode(3).unwrap();
        assert_eq!(f.raw_id(), 0x203);
        assert_eq!(f.data(), &[0x0F, 0x00, 0x9C, 0xFF]);
        let f: ClassicFrame = Tpdo1 { statusword: Statusword(0x1637), torque_actual: 500 }.encode(3).unwrap();
        assert_eq!(f.raw_id(), 0x183);
        assert_eq!(f.data(), &[0x37, 0x16, 0xF4, 0x01]);
        let f: ClassicFrame = Tpdo2 { position_actual: 0x0102_0304, velocity_actual: -2 }.encode(3).unwrap();
        assert_eq!(f.raw_id(), 0x283);
        assert_eq!(f.data(), &[4, 3, 2, 1, 0xFE, 0xFF, 0xFF, 0xFF]);
        assert_eq!(Tpdo2::decode(3, &f).unwrap().velocity_actual, -2);
        assert!(matches!(Tpdo2::decode(4, &f), Err(CodecError::WrongId { .. })));
        let short = ClassicFrame::standard(0x183, &[0; 3]).unwrap();
        assert!(matches!(Tpdo1::decode(3, &short), Err(CodecError::WrongDlc { dlc: 3, .. })));
        assert!(matches!(Rpdo1::default().encode::<ClassicFrame>(0), Err(CodecError::InvalidNodeId { node_id: 0 })));
    }
}
