//! CiA 301 expedited SDO transfers (client and server side).
//!
//! Request (client → server) on 0x600 + node, response (server → client) on 0x580 + node, DLC 8:
//! `b0` command, `b1..2` index u16 LE, `b3` subindex, `b4..7` data (LE, unused bytes 0).
//!
//! | command | direction | meaning                                  |
//! |---------|-----------|------------------------------------------|
//! | 0x2F / 0x2B / 0x27 / 0x23 | request | expedited download (write) of 1 / 2 / 3 / 4 bytes |
//! | 0x40    | request   | initiate upload (read)                   |
//! | 0x60    | response  | download acknowledged                    |
//! | 0x4F / 0x4B / 0x47 / 0x43 | response | expedited upload reply of 1 / 2 / 3 / 4 bytes |
//! | 0x80    | both      | abort transfer, `b4..7` = abort code u32 LE |
//!
//! Segmented and block transfers are not supported (their command bytes decode to
//! [`CodecError::UnknownCommand`]; a server answers them with abort 0x05040001).
//! All functions are pure. Real-time: allocation-free.

use embedded_can::Frame;

pub use super::abort::AbortCode;
use crate::error::CodecError;
use crate::frame::{build, check_node_id, expect};

/// Base COB-ID of SDO requests, client → server (plus node id).
pub const REQUEST_BASE: u16 = 0x600;
/// Base COB-ID of SDO responses, server → client (plus node id).
pub const RESPONSE_BASE: u16 = 0x580;

const CMD_DOWNLOAD: [u8; 4] = [0x2F, 0x2B, 0x27, 0x23];
const CMD_UPLOAD_REPLY: [u8; 4] = [0x4F, 0x4B, 0x47, 0x43];
const CMD_UPLOAD: u8 = 0x40;
const CMD_DOWNLOAD_ACK: u8 = 0x60;
const CMD_ABORT: u8 = 0x80;

/// The 1–4 data bytes of an expedited transfer (little-endian value).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct SdoData {
    len: u8,
    bytes: [u8; 4],
}

impl SdoData {
    /// `len` bytes of `bytes` (`len` in 1..=4; the rest are zeroed).
    pub fn new(len: usize, bytes: [u8; 4]) -> Result<Self, CodecError> {
        if !(1..=4).contains(&len) {
            return Err(CodecError::FieldOutOfRange {
                field: "SDO expedited data length",
                value: len as i64,
                min: 1,
                max: 4,
            });
        }
        let mut b = [0u8; 4];
        b[..len].copy_from_slice(&bytes[..len]);
        Ok(Self { len: len as u8, bytes: b })
    }
    /// One byte.
    #[must_use]
    pub fn u8(v: u8) -> Self {
        Self { len: 1, bytes: [v, 0, 0, 0] }
    }
    /// One signed byte.
    #[must_use]
    pub fn i8(v: i8) -> Self {
        Self::u8(v as u8)
    }
    /// Two bytes LE.
    #[must_use]
    pub fn u16(v: u16) -> Self {
        let b = v.to_le_bytes();
        Self { len: 2, bytes: [b[0], b[1], 0, 0] }
    }
    /// Two bytes LE, signed.
    #[must_use]
    pub fn i16(v: i16) -> Self {
        Self::u16(v as u16)
    }
    /// Four bytes LE.
    #[must_use]
    pub fn u32(v: u32) -> Self {
        Self { len: 4, bytes: v.to_le_bytes() }
    }
    /// Four bytes LE, signed.
    #[must_use]
    pub fn i32(v: i32) -> Self {
        Self::u32(v as u32)
    }
    /// Number of valid bytes, 1..=4.
    #[must_use]
    pub fn len(&self) -> usize {
        usize::from(self.len)
    }
    /// Always `false` (an expedited transfer carries at least one byte).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
    /// The valid bytes.
    #[must_use]
    pub fn bytes(&self) -> &[u8] {
        &self.bytes[..self.len()]
    }
    /// The value zero-extended to u32.
    #[must_use]
    pub fn as_u32(&self) -> u32 {
        u32::from_le_bytes(self.bytes)
    }
    /// The value sign-extended from its length to i64.
    #[must_use]
    pub fn as_i64_signed(&self) -> i64 {
        let bits = 8 * self.len();
        let raw = i64::from(self.as_u32());
        let shift = 64 - bits;
        (raw << shift) >> shift
    }
    fn expect_len(&self, n: usize) -> Result<(), CodecError> {
        if self.len() == n {
            Ok(())
        } else {
            Err(CodecError::SdoSize { expected: n, actual: self.len() })
        }
    }
    /// The value as u8 (exactly 1 byte).
    pub fn to_u8(&self) -> Result<u8, CodecError> {
        self.expect_len(1).map(|()| self.bytes[0])
    }
    /// The value as i8 (exactly 1 byte).
    pub fn to_i8(&self) -> Result<i8, CodecError> {
        self.to_u8().map(|v| v as i8)
    }
    /// The value as u16 (exactly 2 bytes).
    pub fn to_u16(&self) -> Result<u16, CodecError> {
        self.expect_len(2).map(|()| u16::from_le_bytes([self.bytes[0], self.bytes[1]]))
    }
    /// The value as i16 (exactly 2 bytes).
    pub fn to_i16(&self) -> Result<i16, CodecError> {
        self.to_u16().map(|v| v as i16)
    }
    /// The value as u32 (exactly 4 bytes).
    pub fn to_u32(&self) -> Result<u32, CodecError> {
        self.expect_len(4).map(|()| self.as_u32())
    }
    /// The value as i32 (exactly 4 bytes).
    pub fn to_i32(&self) -> Result<i32, CodecError> {
        self.to_u32().map(|v| v as i32)
    }
}

/// Address of an object dictionary entry.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ObjectAddress {
    /// Object index.
    pub index: u16,
    /// Subindex.
    pub subindex: u8,
}

impl ObjectAddress {
    /// `index:subindex`.
    #[must_use]
    pub const fn new(index: u16, subindex: u8) -> Self {
        Self { index, subindex }
    }
}

/// An SDO request (client → server, COB-ID 0x600 + node).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SdoRequest {
    /// Expedited download: write `data` to `address`.
    Write {
        /// The object.
        address: ObjectAddress,
        /// The value.
        data: SdoData,
    },
    /// Initiate upload: read `address`.
    Read {
        /// The object.
        address: ObjectAddress,
    },
    /// Abort by the client.
    Abort {
        /// The object.
        address: ObjectAddress,
        /// Reason.
        code: AbortCode,
    },
}

/// An SDO response (server → client, COB-ID 0x580 + node).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SdoResponse {
    /// Download acknowledged.
    WriteAck {
        /// The object.
        address: ObjectAddress,
    },
    /// Expedited upload reply.
    ReadReply {
        /// The object.
        address: ObjectAddress,
        /// The value.
        data: SdoData,
    },
    /// Abort by the server.
    Abort {
        /// The object.
        address: ObjectAddress,
        /// Reason.
        code: AbortCode,
    },
}

fn put_address(b: &mut [u8; 8], a: ObjectAddress) {
    let i = a.index.to_le_bytes();
    b[1] = i[0];
    b[2] = i[1];
    b[3] = a.subindex;
}

fn get_address(d: &[u8]) -> ObjectAddress {
    ObjectAddress::new(u16::from_le_bytes([d[1], d[2]]), d[3])
}

fn expedited(cmds: &[u8; 4], data: SdoData) -> u8 {
    cmds[data.len() - 1]
}

fn expedited_len(cmds: &[u8; 4], cmd: u8) -> Option<usize> {
    cmds.iter().position(|&c| c == cmd).map(|p| p + 1)
}

fn data_of(d: &[u8], len: usize) -> SdoData {
    SdoData {
        len: len as u8,
        bytes: {
            let mut b = [0u8; 4];
            b[..len].copy_from_slice(&d[4..4 + len]);
            b
        },
    }
}

impl SdoRequest {
    /// The object concerned.
    #[must_use]
    pub fn address(&self) -> ObjectAddress {
        match *self {
            Self::Write { address, .. } | Self::Read { address } | Self::Abort { address, .. } => address,
        }
    }

    /// The 8 data bytes.
    #[must_use]
    pub fn to_bytes(&self) -> [u8; 8] {
        let mut b = [0u8; 8];
        put_address(&mut b, self.address());
        match *self {
            Self::Write { data, .. } => {
                b[0] = expedited(&CMD_DOWNLOAD, data);
                b[4..8].copy_from_slice(&data.bytes);
            }
            Self::Read { .. } => b[0] = CMD_UPLOAD,
            Self::Abort { code, .. } => {
                b[0] = CMD_ABORT;
                b[4..8].copy_from_slice(&code.0.to_le_bytes());
            }
        }
        b
    }

    /// Encodes the request to server `node_id` (id 0x600 + node, DLC 8).
    pub fn encode<F: Frame>(&self, node_id: u8) -> Result<F, CodecError> {
        let n = check_node_id(node_id)?;
        build(REQUEST_BASE + u16::from(n), &self.to_bytes())
    }

    /// Decodes a request to server `node_id` (server side).
    pub fn decode<F: Frame>(node_id: u8, frame: &F) -> Result<Self, CodecError> {
        let n = check_node_id(node_id)?;
        let id = REQUEST_BASE + u16::from(n);
        let d = expect(frame, id, 8, 8)?;
        let address = get_address(d);
        match d[0] {
            CMD_UPLOAD => Ok(Self::Read { address }),
            CMD_ABORT => Ok(Self::Abort { address, code: AbortCode(u32::from_le_bytes([d[4], d[5], d[6], d[7]])) }),
            c => match expedited_len(&CMD_DOWNLOAD, c) {
                Some(len) => Ok(Self::Write { address, data: data_of(d, len) }),
                None => Err(CodecError::UnknownCommand { what: "SDO client command", value: c, id: u32::from(id) }),
            },
        }
    }
}

impl SdoResponse {
    /// The object concerned.
    #[must_use]
    pub fn address(&self) -> ObjectAddress {
        match *self {
            Self::WriteAck { address } | Self::ReadReply { address, .. } | Self::Abort { address, .. } => address,
        }
    }

    /// The 8 data bytes.
    #[must_use]
    pub fn to_bytes(&self) -> [u8; 8] {
        let mut b = [0u8; 8];
        put_address(&mut b, self.address());
        match *self {
            Self::WriteAck { .. } => b[0] = CMD_DOWNLOAD_ACK,
            Self::ReadReply { data, .. } => {
                b[0] = expedited(&CMD_UPLOAD_REPLY, data);
                b[4..8].copy_from_slice(&data.bytes);
            }
            Self::Abort { code, .. } => {
                b[0] = CMD_ABORT;
                b[4..8].copy_from_slice(&code.0.to_le_bytes());
            }
        }
        b
    }

    /// Encodes the response of server `node_id` (id 0x580 + node, DLC 8).
    pub fn encode<F: Frame>(&self, node_id: u8) -> Result<F, CodecError> {
        let n = check_node_id(node_id)?;
        build(RESPONSE_BASE + u16::from(n), &self.to_bytes())
    }

    /// Decodes a response of server `node_id` (client side).
    pub fn decode<F: Frame>(node_id: u8, frame: &F) -> Result<Self, CodecError> {
        let n = check_node_id(node_id)?;
        let id = RESPONSE_BASE + u16::from(n);
        let d = expect(frame, id, 8, 8)?;
        let address = get_address(d);
        match d[0] {
            CMD_DOWNLOAD_ACK => Ok(Self::WriteAck { address }),
            CMD_ABORT => Ok(Self::Abort { address, code: AbortCode(u32::from_le_bytes([d[4], d[5], d[6], d[7]])) }),
            c => match expedited_len(&CMD_UPLOAD_REPLY, c) {
                Some(len) => Ok(Self::ReadReply { address, data: data_of(d, len) }),
                None => Err(CodecError::UnknownCommand { what: "SDO server command", value: c, id: u32::from(id) }),
            },
        }
    }

    /// Client side: checks that this response answers `request` and turns an abort into
    /// [`CodecError::SdoAbort`]. Returns the value read (`Some`) or `None` for a write
    /// acknowledgement.
    pub fn answer_to(&self, request: &SdoRequest) -> Result<Option<SdoData>, CodecError> {
        let want = request.address();
        let got = self.address();
        let mismatch = CodecError::SdoMismatch {
            index: got.index,
            subindex: got.subindex,
            expected_index: want.index,
            expected_subindex: want.subindex,
        };
        if got != want {
            return Err(mismatch);
        }
        match (*self, request) {
            (Self::Abort { code, .. }, _) => {
                Err(CodecError::SdoAbort { index: got.index, subindex: got.subindex, code })
            }
            (Self::WriteAck { .. }, SdoRequest::Write { .. }) => Ok(None),
            (Self::ReadReply { data, .. }, SdoRequest::Read { .. }) => Ok(Some(data)),
            _ => Err(mismatch),
        }
    }
}

/// CiA 301 object 0x1016 subindex 1.. value: consumer heartbeat of `node_id` expected every
/// `time_ms` ms, `(node_id << 16) | time_ms`.
#[must_use]
pub fn heartbeat_consumer_entry(node_id: u8, time_ms: u16) -> u32 {
    (u32::from(node_id) << 16) | u32::from(time_ms)
}

/// Inverse of [`heartbeat_consumer_entry`]: `(node_id, time_ms)`; bits 24..31 are reserved
/// and must be zero.
pub fn parse_heartbeat_consumer_entry(value: u32) -> Result<(u8, u16), CodecError> {
    if value >> 24 != 0 {
        return Err(CodecError::FieldOutOfRange {
            field: "0x1016 reserved bits 24..31",
            value: i64::from(value >> 24),
            min: 0,
            max: 0,
        });
    }
    Ok(((value >> 16) as u8, value as u16))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::ClassicFrame;

    #[test]
    fn write_request_bytes() {
        let r = SdoRequest::Write { address: ObjectAddress::new(0x6060, 0), data: SdoData::i8(10) };
        let f: ClassicFrame = r.encode(2).unwrap();
        assert_eq!(f.raw_id(), 0x602);
        assert_eq!(f.data(), &[0x2F, 0x60, 0x60, 0x00, 0x0A, 0, 0, 0]);
        assert_eq!(SdoRequest::decode(2, &f).unwrap(), r);

        let r = SdoRequest::Write { address: ObjectAddress::new(0x1017, 0), data: SdoData::u16(100) };
        assert_eq!(r.to_bytes(), [0x2B, 0x17, 0x10, 0, 100, 0, 0, 0]);
        let r = SdoRequest::Write {
            address: ObjectAddress::new(0x1016, 1),
            data: SdoData::u32(heartbeat_consumer_entry(127, 150)),
        };
        assert_eq!(r.to_bytes(), [0x23, 0x16, 0x10, 1, 150, 0, 127, 0]);
        let three = SdoData::new(3, [1, 2, 3, 4]).unwrap();
        assert_eq!(
            SdoRequest::Write { address: ObjectAddress::new(0x2000, 1), data: three }.to_bytes(),
            [0x27, 0x00, 0x20, 1, 1, 2, 3, 0]
        );
    }

    #[test]
    fn responses() {
        let a = ObjectAddress::new(0x6041, 0);
        let f: ClassicFrame = SdoResponse::ReadReply { address: a, data: SdoData::u16(0x0237) }.encode(1).unwrap();
        assert_eq!(f.raw_id(), 0x581);
        assert_eq!(f.data(), &[0x4B, 0x41, 0x60, 0, 0x37, 0x02, 0, 0]);
        let resp = SdoResponse::decode(1, &f).unwrap();
        assert_eq!(resp.answer_to(&SdoRequest::Read { address: a }).unwrap().unwrap().to_u16().unwrap(), 0x0237);
        let abort = SdoResponse::Abort { address: a, code: AbortCode::READ_ONLY };
        assert_eq!(abort.to_bytes(), [0x80, 0x41, 0x60, 0, 0x02, 0x00, 0x01, 0x06]);
        assert!(matches!(
            abort.answer_to(&SdoRequest::Write { address: a, data: SdoData::u16(1) }),
            Err(CodecError::SdoAbort { code: AbortCode::READ_ONLY, .. })
        ));
        let ack = SdoResponse::WriteAck { address: ObjectAddress::new(0x6040, 0) };
        assert_eq!(ack.to_bytes()[0], 0x60);
        assert!(matches!(ack.answer_to(&SdoRequest::Read { address: a }), Err(CodecError::SdoMismatch { .. })));
        let seg = ClassicFrame::standard(0x581, &[0x41, 0, 0x10, 0, 0, 0, 0, 0]).unwrap();
        assert!(matches!(SdoResponse::decode(1, &seg), Err(CodecError::UnknownCommand { value: 0x41, .. })));
    }

    #[test]
    fn signed_views() {
        assert_eq!(SdoData::i16(-5).as_i64_signed(), -5);
        assert_eq!(SdoData::i8(-1).as_i64_signed(), -1);
        assert_eq!(SdoData::u32(0xFFFF_FFFF).as_i64_signed(), -1);
        assert!(SdoData::u16(3).to_u32().is_err());
        assert_eq!(parse_heartbeat_consumer_entry(0x007F_0096).unwrap(), (127, 150));
        assert!(parse_heartbeat_consumer_entry(0x0100_0000).is_err());
    }
}
