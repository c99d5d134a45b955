//! CANopen CiA 301 / CiA 402 in cyclic synchronous torque mode (CST): pure codecs, a drive's
//! object dictionary (the SDO server side, [`drive_dictionary`]; the indices are in
//! [`objects`]), the power state machine and unit conversions.
//!
//! COB-IDs follow the CiA 301 predefined connection set (function code in bits 7–10, node id
//! 1..=127 in bits 0–6):
//!
//! | function    | COB-ID       | module              |
//! |-------------|--------------|---------------------|
//! | NMT         | 0x000        | [`nmt::Nmt`]        |
//! | SYNC        | 0x080        | [`nmt::Sync`]       |
//! | EMCY        | 0x080 + node | [`nmt::Emcy`]       |
//! | TPDO1       | 0x180 + node | [`pdo::Tpdo1`]      |
//! | RPDO1       | 0x200 + node | [`pdo::Rpdo1`]      |
//! | TPDO2       | 0x280 + node | [`pdo::Tpdo2`]      |
//! | SDO (tx)    | 0x580 + node | [`sdo::SdoResponse`] |
//! | SDO (rx)    | 0x600 + node | [`sdo::SdoRequest`] |
//! | heartbeat   | 0x700 + node | [`nmt::Heartbeat`]  |
//!
//! [`Message::decode`] dispatches any frame to the right decoder, for a drive simulator
//! (which handles NMT, SYNC, RPDO1, SDO requests) as well as for a master (TPDOs, EMCY,
//! heartbeats, SDO responses).

pub mod abort;
pub mod drive_dictionary;
pub mod nmt;
pub mod objects;
pub mod pdo;
pub mod sdo;
pub mod state;
pub mod units;

use embedded_can::Frame;

use crate::error::CodecError;
use crate::frame::standard_id;

pub use abort::AbortCode;
pub use drive_dictionary::ObjectDictionary;
pub use nmt::{Emcy, Heartbeat, Nmt, NmtCommand, NodeState, Sync};
pub use objects::ModeOfOperation;
pub use pdo::{Rpdo1, Tpdo1, Tpdo2};
pub use sdo::{ObjectAddress, SdoData, SdoRequest, SdoResponse};
pub use state::{
    drive_transition, master_controlword, Command, Controlword, DriveEvents, DriveState, DriveStateMachine,
    QuickStopOption, Statusword,
};
pub use units::Cia402Scaling;

/// Any CiA 301/402 message of the CST profile.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Message {
    /// NMT command.
    Nmt(Nmt),
    /// SYNC.
    Sync(Sync),
    /// Emergency.
    Emcy(Emcy),
    /// TPDO1 of `node_id`.
    Tpdo1 {
        /// Producer.
        node_id: u8,
        /// Content.
        pdo: Tpdo1,
    },
    /// RPDO1 for `node_id`.
    Rpdo1 {
        /// Consumer.
        node_id: u8,
        /// Content.
        pdo: Rpdo1,
    },
    /// TPDO2 of `node_id`.
    Tpdo2 {
        /// Producer.
        node_id: u8,
        /// Content.
        pdo: Tpdo2,
    },
    /// SDO response of server `node_id`.
    SdoResponse {
        /// Server.
        node_id: u8,
        /// Content.
        response: SdoResponse,
    },
    /// SDO request to server `node_id`.
    SdoRequest {
        /// Server.
        node_id: u8,
        /// Content.
        request: SdoRequest,
    },
    /// Heartbeat or boot-up.
    Heartbeat(Heartbeat),
}

impl Message {
    /// Decodes any frame of the profile by its COB-ID. Real-time: allocation-free.
    pub fn decode<F: Frame>(frame: &F) -> Result<Self, CodecError> {
        let id = standard_id(frame)?;
        if id == nmt::NMT_ID {
            return Nmt::decode(frame).map(Self::Nmt);
        }
        if id == nmt::SYNC_ID {
            return Sync::decode(frame).map(Self::Sync);
        }
        let node_id = (id & 0x7F) as u8;
        let unknown = CodecError::UnknownCobId { id: u32::from(id), protocol: "CiA 301/402" };
        if node_id == 0 {
            return Err(unknown);
        }
        Ok(match id & 0x780 {
            nmt::EMCY_BASE => Self::Emcy(Emcy::decode(node_id, frame)?),
            pdo::TPDO1_BASE => Self::Tpdo1 { node_id, pdo: Tpdo1::decode(node_id, frame)? },
            pdo::RPDO1_BASE => Self::Rpdo1 { node_id, pdo: Rpdo1::decode(node_id, frame)? },
            pdo::TPDO2_BASE => Self::Tpdo2 { node_id, pdo: Tpdo2::decode(node_id, frame)? },
            sdo::RESPONSE_BASE => Self::SdoResponse { node_id, response: SdoResponse::decode(node_id, frame)? },
            sdo::REQUEST_BASE => Self::SdoRequest { node_id, request: SdoRequest::decode(node_id, frame)? },
            nmt::HEARTBEAT_BASE => Self::Heartbeat(Heartbeat::decode(node_id, frame)?),
            _ => return Err(unknown),
        })
    }

    /// Encodes the message. Real-time: allocation-free.
    pub fn encode<F: Frame>(&self) -> Result<F, CodecError> {
        match self {
            Self::Nmt(m) => m.encode(),
            Self::Sync(m) => m.encode(),
            Self::Emcy(m) => m.encode(),
            Self::Tpdo1 { node_id, pdo } => pdo.encode(*node_id),
            Self::Rpdo1 { node_id, pdo } => pdo.encode(*node_id),
            Self::Tpdo2 { node_id, pdo } => pdo.encode(*node_id),
            Self::SdoResponse { node_id, response } => response.encode(*node_id),
            Self::SdoRequest { node_id, request } => request.encode(*node_id),
            Self::Heartbeat(m) => m.encode(),
        }
    }
}

/// COB-IDs that drive `node_id` uses (EMCY, TPDO1, RPDO1, TPDO2, SDO tx, SDO rx, heartbeat),
/// with names.
#[must_use]
pub fn node_cob_ids(node_id: u8) -> [(u16, &'static str); 7] {
    let n = u16::from(node_id);
    [
        (nmt::EMCY_BASE + n, "EMCY"),
        (pdo::TPDO1_BASE + n, "TPDO1"),
        (pdo::RPDO1_BASE + n, "RPDO1"),
        (pdo::TPDO2_BASE + n, "TPDO2"),
        (sdo::RESPONSE_BASE + n, "SDO response"),
        (sdo::REQUEST_BASE + n, "SDO request"),
        (nmt::HEARTBEAT_BASE + n, "heartbeat"),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::ClassicFrame;

    #[test]
    fn dispatch() {
        let msgs = [
            Message::Nmt(Nmt { command: NmtCommand::Start, node_id: 0 }),
            Message::Sync(Sync { counter: None }),
            Message::Emcy(Emcy { node_id: 9, error_code: 0x4200, error_register: 8, vendor: [0; 5] }),
            Message::Tpdo1 { node_id: 1, pdo: Tpdo1::default() },
            Message::Rpdo1 { node_id: 2, pdo: Rpdo1::default() },
            Message::Tpdo2 { node_id: 127, pdo: Tpdo2::default() },
            Message::SdoRequest { node_id: 4, request: SdoRequest::Read { address: ObjectAddress::new(0x6041, 0) } },
            Message::SdoResponse {
                node_id: 4,
                response: SdoResponse::WriteAck { address: ObjectAddress::new(0x6040, 0) },
            },
            Message::Heartbeat(Heartbeat { node_id: 5, state: NodeState::BootUp }),
        ];
        for m in msgs {
            let f: ClassicFrame = m.encode().unwrap();
            assert_eq!(Message::decode(&f).unwrap(), m);
        }
        let f = ClassicFrame::standard(0x300 + 1, &[0; 8]).unwrap();
        assert!(matches!(Message::decode(&f), Err(CodecError::UnknownCobId { id: 0x301, .. })));
        let f = ClassicFrame::standard(0x180, &[0; 4]).unwrap();
        assert!(matches!(Message::decode(&f), Err(CodecError::UnknownCobId { .. })));
    }
}
