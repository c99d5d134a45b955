//! Pure decoding of Linux SocketCAN error frames (`linux/can/error.h`).
//!
//! An error frame has `CAN_ERR_FLAG` (0x20000000) set in its id; the low 29 bits are the error
//! class, the 8 data bytes the details: `data[0]` arbitration-lost bit, `data[1]` controller
//! status, `data[2]` protocol violation type, `data[3]` its location, `data[4]` transceiver
//! status, `data[6]`/`data[7]` TX/RX error counters (with `CAN_ERR_CNT`).

use crate::error::CodecError;

/// `CAN_ERR_FLAG`: the id marks an error frame.
pub const CAN_ERR_FLAG: u32 = 0x2000_0000;
/// `CAN_ERR_MASK`: error class bits.
pub const CAN_ERR_MASK: u32 = 0x1FFF_FFFF;

/// Error class bits (`CAN_ERR_*`).
pub mod class {
    /// TX timeout (by netdevice driver).
    pub const TX_TIMEOUT: u32 = 0x0001;
    /// Lost arbitration, bit in `data[0]`.
    pub const LOST_ARBITRATION: u32 = 0x0002;
    /// Controller problems, `data[1]`.
    pub const CONTROLLER: u32 = 0x0004;
    /// Protocol violations, `data[2..4]`.
    pub const PROTOCOL: u32 = 0x0008;
    /// Transceiver status, `data[4]`.
    pub const TRANSCEIVER: u32 = 0x0010;
    /// No ACK on transmission.
    pub const NO_ACK: u32 = 0x0020;
    /// Bus off.
    pub const BUS_OFF: u32 = 0x0040;
    /// Bus error (may flood).
    pub const BUS_ERROR: u32 = 0x0080;
    /// Controller restarted.
    pub const RESTARTED: u32 = 0x0100;
    /// TX/RX error counters in `data[6..8]`.
    pub const COUNTERS: u32 = 0x0200;
}

/// Controller status bits (`CAN_ERR_CRTL_*`, `data[1]`).
pub mod controller {
    /// RX buffer overflow.
    pub const RX_OVERFLOW: u8 = 0x01;
    /// TX buffer overflow.
    pub const TX_OVERFLOW: u8 = 0x02;
    /// RX error warning level reached (REC ≥ 96).
    pub const RX_WARNING: u8 = 0x04;
    /// TX error warning level reached (TEC ≥ 96).
    pub const TX_WARNING: u8 = 0x08;
    /// RX error passive (REC ≥ 128).
    pub const RX_PASSIVE: u8 = 0x10;
    /// TX error passive (TEC ≥ 128).
    pub const TX_PASSIVE: u8 = 0x20;
    /// Back to error active.
    pub const ACTIVE: u8 = 0x40;
}

/// Fault confinement state of the controller (ISO 11898-1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum BusState {
    /// Error active: normal operation.
    Active,
    /// Error warning: an error counter reached 96.
    Warning,
    /// Error passive: an error counter reached 128; the node sends passive error flags.
    Passive,
    /// Bus off: TEC exceeded 255; the node takes no part in bus traffic.
    BusOff,
}

/// A decoded error frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct BusErrorReport {
    /// Error class bits (see [`class`]).
    pub class: u32,
    /// The bus state this frame reports, if it reports one (bus off, passive, warning, active
    /// or restarted); otherwise derived from the error counters if present.
    pub state: Option<BusState>,
    /// Bit position at which arbitration was lost (0 = unspecified).
    pub lost_arbitration_bit: Option<u8>,
    /// Controller status bits (see [`controller`]).
    pub controller: u8,
    /// Protocol violation type bits (`CAN_ERR_PROT_*`).
    pub protocol_type: u8,
    /// Protocol violation location (`CAN_ERR_PROT_LOC_*`).
    pub protocol_location: u8,
    /// Transceiver status (`CAN_ERR_TRX_*`).
    pub transceiver: u8,
    /// Transmit error counter.
    pub tx_errors: Option<u8>,
    /// Receive error counter.
    pub rx_errors: Option<u8>,
}

impl BusErrorReport {
    /// Whether the controller went bus off.
    #[must_use]
    pub fn is_bus_off(&self) -> bool {
        self.state == Some(BusState::BusOff)
    }

    /// Whether frames were lost in a controller buffer overflow.
    #[must_use]
    pub fn overflow(&self) -> bool {
        self.controller & (controller::RX_OVERFLOW | controller::TX_OVERFLOW) != 0
    }

    /// Whether no node acknowledged our frame (no other node on the bus, or wrong bitrate).
    #[must_use]
    pub fn no_ack(&self) -> bool {
        self.class & class::NO_ACK != 0
    }
}

/// Decodes an error frame from its id (with or without `CAN_ERR_FLAG`) and 8 data bytes.
/// Real-time: allocation-free.
pub fn decode_error_frame(can_id: u32, data: &[u8]) -> Result<BusErrorReport, CodecError> {
    if data.len() != 8 {
        return Err(CodecError::MalformedErrorFrame { reason: "error frames carry 8 data bytes" });
    }
    let class = can_id & CAN_ERR_MASK;
    if class == 0 {
        return Err(CodecError::MalformedErrorFrame { reason: "no error class bit set" });
    }
    let has = |bit: u32| class & bit != 0;
    let ctrl = if has(class::CONTROLLER) { data[1] } else { 0 };
    let (tx, rx) = if has(class::COUNTERS) { (Some(data[6]), Some(data[7])) } else { (None, None) };
    let state = if has(class::BUS_OFF) {
        Some(BusState::BusOff)
    } else if ctrl & (controller::RX_PASSIVE | controller::TX_PASSIVE) != 0 {
        Some(BusState::Passive)
    } else if ctrl & (controller::RX_WARNING | controller::TX_WARNING) != 0 {
        Some(BusState::Warning)
    } else if ctrl & controller::ACTIVE != 0 || has(class::RESTARTED) {
        Some(BusState::Active)
    } else {
        match (tx, rx) {
            (Some(t), Some(r)) => {
                let m = t.max(r);
                Some(if m >= 128 {
                    BusState::Passive
                } else if m >= 96 {
                    BusState::Warning
                } else {
                    BusState::Active
                })
            }
            _ => None,
        }
    };
    Ok(BusErrorReport {
        class,
        state,
        lost_arbitration_bit: has(class::LOST_ARBITRATION).then_some(data[0]),
        controller: ctrl,
        protocol_type: if has(class::PROTOCOL) { data[2] } else { 0 },
        protocol_location: if has(class::PROTOCOL) { data[3] } else { 0 },
        transceiver: if has(class::TRANSCEIVER) { data[4] } else { 0 },
        tx_errors: tx,
        rx_errors: rx,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bus_off() {
        let r = decode_error_frame(CAN_ERR_FLAG | class::BUS_OFF, &[0; 8]).unwrap();
        assert!(r.is_bus_off());
    }

    #[test]
    fn error_passive_and_warning() {
        let r = decode_error_frame(
            CAN_ERR_FLAG | class::CONTROLLER | class::COUNTERS,
            &[0, controller::TX_PASSIVE, 0, 0, 0, 0, 130, 5],
        )
        .unwrap();
        assert_eq!(r.state, Some(BusState::Passive));
        assert_eq!((r.tx_errors, r.rx_errors), (Some(130), Some(5)));
        let r = decode_error_frame(class::CONTROLLER, &[0, controller::RX_WARNING, 0, 0, 0, 0, 0, 0]).unwrap();
        assert_eq!(r.state, Some(BusState::Warning));
        let r = decode_error_frame(class::COUNTERS, &[0, 0, 0, 0, 0, 0, 100, 0]).unwrap();
        assert_eq!(r.state, Some(BusState::Warning));
        let r = decode_error_frame(class::RESTARTED, &[0; 8]).unwrap();
        assert_eq!(r.state, Some(BusState::Active));
    }

    #[test]
    fn details_and_malformed() {
        let r = decode_error_frame(
            CAN_ERR_FLAG | class::PROTOCOL | class::NO_ACK | class::LOST_ARBITRATION | class::CONTROLLER,
            &[7, controller::RX_OVERFLOW, 0x04, 0x0A, 0, 0, 0, 0],
        )
        .unwrap();
        assert_eq!(r.state, None);
        assert_eq!(r.lost_arbitration_bit, Some(7));
        assert_eq!((r.protocol_type, r.protocol_location), (0x04, 0x0A));
        assert!(r.overflow() && r.no_ack());
        assert!(decode_error_frame(CAN_ERR_FLAG, &[0; 8]).is_err());
        assert!(decode_error_frame(class::BUS_OFF, &[0; 7]).is_err());
    }
}
