//! Frame helpers shared by the codecs, and a plain classic CAN frame type.
//!
//! The codecs are generic over [`embedded_can::Frame`]; [`ClassicFrame`] is a dependency-free
//! implementation of that trait used by the in-memory bus and the tests (production uses
//! `socketcan::CanFrame`).

use embedded_can::{ExtendedId, Frame, Id, StandardId};

use crate::error::CodecError;

/// Largest data length of a classic CAN frame, bytes.
pub const MAX_DLC: usize = 8;
/// Largest 11-bit CAN identifier.
pub const MAX_STANDARD_ID: u16 = 0x7FF;

/// A classic CAN 2.0 frame (11- or 29-bit id, 0–8 data bytes, data or remote).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ClassicFrame {
    id: Id,
    dlc: u8,
    data: [u8; MAX_DLC],
    remote: bool,
}

impl ClassicFrame {
    /// A data frame with an 11-bit id; `None` if `id > 0x7FF` or `data.len() > 8`.
    #[must_use]
    pub fn standard(id: u16, data: &[u8]) -> Option<Self> {
        Self::new(StandardId::new(id)?, data)
    }

    /// The raw identifier (11 or 29 bits).
    #[must_use]
    pub fn raw_id(&self) -> u32 {
        raw_id(self.id)
    }
}

impl Frame for ClassicFrame {
    fn new(id: impl Into<Id>, data: &[u8]) -> Option<Self> {
        if data.len() > MAX_DLC {
            return None;
        }
        let mut buf = [0u8; MAX_DLC];
        buf[..data.len()].copy_from_slice(data);
        Some(Self { id: id.into(), dlc: data.len() as u8, data: buf, remote: false })
    }

    fn new_remote(id: impl Into<Id>, dlc: usize) -> Option<Self> {
        if dlc > MAX_DLC {
            return None;
        }
        Some(Self { id: id.into(), dlc: dlc as u8, data: [0; MAX_DLC], remote: true })
    }

    fn is_extended(&self) -> bool {
        matches!(self.id, Id::Extended(_))
    }

    fn is_remote_frame(&self) -> bool {
        self.remote
    }

    fn id(&self) -> Id {
        self.id
    }

    fn dlc(&self) -> usize {
        usize::from(self.dlc)
    }

    fn data(&self) -> &[u8] {
        if self.remote {
            &[]
        } else {
            &self.data[..usize::from(self.dlc)]
        }
    }
}

/// The raw value of an identifier (11 or 29 bits).
#[must_use]
pub fn raw_id(id: Id) -> u32 {
    match id {
        Id::Standard(s) => u32::from(s.as_raw()),
        Id::Extended(e) => e.as_raw(),
    }
}

/// Builds a data frame with an 11-bit identifier. Real-time: allocation-free.
pub fn build<F: Frame>(id: u16, data: &[u8]) -> Result<F, CodecError> {
    let sid = StandardId::new(id).ok_or(CodecError::FieldOutOfRange {
        field: "11-bit CAN id",
        value: i64::from(id),
        min: 0,
        max: i64::from(MAX_STANDARD_ID),
    })?;
    F::new(sid, data).ok_or(CodecError::FrameConstruction { id: u32::from(id), len: data.len() })
}

/// Builds a data frame with a 29-bit identifier. Real-time: allocation-free.
pub fn build_extended<F: Frame>(id: u32, data: &[u8]) -> Result<F, CodecError> {
    let eid = ExtendedId::new(id).ok_or(CodecError::FieldOutOfRange {
        field: "29-bit CAN id",
        value: i64::from(id),
        min: 0,
        max: 0x1FFF_FFFF,
    })?;
    F::new(eid, data).ok_or(CodecError::FrameConstruction { id, len: data.len() })
}

/// The 11-bit id of a data frame; errors for extended ids and remote frames.
pub fn standard_id<F: Frame>(frame: &F) -> Result<u16, CodecError> {
    match frame.id() {
        Id::Extended(e) => Err(CodecError::ExtendedId { id: e.as_raw() }),
        Id::Standard(s) => {
            if frame.is_remote_frame() {
                Err(CodecError::RemoteFrame { id: u32::from(s.as_raw()) })
            } else {
                Ok(s.as_raw())
            }
        }
    }
}

/// Checks that `frame` is a data frame with 11-bit id `expected_id` and a data length in
/// `min..=max`, and returns its data. Real-time: allocation-free.
pub fn expect<F: Frame>(frame: &F, expected_id: u16, min: usize, max: usize) -> Result<&[u8], CodecError> {
    let id = standard_id(frame)?;
    if id != expected_id {
        return Err(CodecError::WrongId { expected: u32::from(expected_id), actual: u32::from(id) });
    }
    expect_dlc(frame, min, max)
}

/// Checks only the data length of `frame` (`min..=max`), and returns its data.
pub fn expect_dlc<F: Frame>(frame: &F, min: usize, max: usize) -> Result<&[u8], CodecError> {
    let data = frame.data();
    if data.len() < min || data.len() > max || data.len() > MAX_DLC {
        return Err(CodecError::WrongDlc { id: raw_id(frame.id()), dlc: data.len(), min, max });
    }
    Ok(data)
}

/// Checks that `node_id` is a valid CANopen / MIT node id (1..=127).
pub fn check_node_id(node_id: u8) -> Result<u8, CodecError> {
    if (1..=127).contains(&node_id) {
        Ok(node_id)
    } else {
        Err(CodecError::InvalidNodeId { node_id })
    }
}

/// Checks that a physical input is finite.
pub(crate) fn finite(field: &'static str, value: f64) -> Result<f64, CodecError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(CodecError::NotFinite { field, value })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn classic_frame_basics() {
        let f = ClassicFrame::standard(0x123, &[1, 2, 3]).unwrap();
        assert_eq!(f.raw_id(), 0x123);
        assert_eq!(f.dlc(), 3);
        assert_eq!(f.data(), &[1, 2, 3]);
        assert!(f.is_standard() && f.is_data_frame());
        assert!(ClassicFrame::standard(0x800, &[]).is_none());
        assert!(ClassicFrame::standard(0x1, &[0; 9]).is_none());
        let r = ClassicFrame::new_remote(StandardId::new(5).unwrap(), 4).unwrap();
        assert!(r.is_remote_frame());
        assert!(r.data().is_empty());
        assert!(matches!(standard_id(&r), Err(CodecError::RemoteFrame { id: 5 })));
    }

    #[test]
    fn expect_checks_id_and_dlc() {
        let f: ClassicFrame = build(0x181, &[0; 4]).unwrap();
        assert!(expect(&f, 0x181, 4, 4).is_ok());
        assert!(matches!(expect(&f, 0x182, 4, 4), Err(CodecError::WrongId { expected: 0x182, actual: 0x181 })));
        assert!(matches!(expect(&f, 0x181, 8, 8), Err(CodecError::WrongDlc { dlc: 4, min: 8, max: 8, .. })));
        let e: ClassicFrame = build_extended(0x181, &[0; 4]).unwrap();
        assert!(matches!(expect(&e, 0x181, 4, 4), Err(CodecError::ExtendedId { .. })));
    }
}
