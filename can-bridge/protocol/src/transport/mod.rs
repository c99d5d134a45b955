//! Transports: a small trait over CAN I/O with two implementations, SocketCAN (Linux) and an
//! in-memory bus for deterministic tests, and [`PollSet`] to wait on several buses at once.

pub mod errframe;
pub mod memory;
pub mod poll;
#[cfg(target_os = "linux")]
pub mod socketcan;

use std::time::Duration;

use embedded_can::Frame;

pub use errframe::{decode_error_frame, BusErrorReport, BusState};
pub use memory::{MemoryBus, MemoryEndpoint};
pub use poll::PollSet;

/// An acceptance filter: a frame with 11-bit id `id'` passes if `id' & mask == id & mask`.
/// Filters apply to 11-bit data frames; extended frames never pass.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Filter {
    /// Identifier to compare with.
    pub id: u16,
    /// Bits that must match (0x7FF = exact id).
    pub mask: u16,
}

impl Filter {
    /// Exactly `id`.
    #[must_use]
    pub const fn exact(id: u16) -> Self {
        Self { id, mask: 0x7FF }
    }

    /// Every 11-bit id.
    #[must_use]
    pub const fn all() -> Self {
        Self { id: 0, mask: 0 }
    }

    /// Function code `base` (e.g. 0x180) of every node: mask 0x780.
    #[must_use]
    pub const fn function(base: u16) -> Self {
        Self { id: base, mask: 0x780 }
    }

    /// Whether an 11-bit id passes.
    #[must_use]
    pub const fn matches(&self, id: u16) -> bool {
        id & self.mask & 0x7FF == self.id & self.mask & 0x7FF
    }
}

/// When a frame was received.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Timestamp {
    /// Kernel receive time (SO_TIMESTAMPNS), since the Unix epoch.
    Kernel(Duration),
    /// Virtual time of an in-memory bus.
    Virtual(Duration),
    /// Not available.
    None,
}

/// What a receive returns.
#[derive(Debug, Clone, PartialEq)]
pub enum Event<F> {
    /// A data or remote frame.
    Frame {
        /// The frame.
        frame: F,
        /// When it arrived.
        timestamp: Timestamp,
    },
    /// An error frame of the controller (bus state changes, protocol errors).
    BusError {
        /// Decoded error frame.
        report: BusErrorReport,
        /// When it arrived.
        timestamp: Timestamp,
    },
}

/// CAN I/O: send, receive with timeout, acceptance filters.
pub trait Transport {
    /// Frame type.
    type Frame: Frame;
    /// Error type.
    type Error: std::error::Error;

    /// Queues a frame for transmission.
    fn send(&mut self, frame: &Self::Frame) -> Result<(), Self::Error>;

    /// Waits up to `timeout` for the next frame or error event; `Ok(None)` on timeout.
    fn receive(&mut self, timeout: Duration) -> Result<Option<Event<Self::Frame>>, Self::Error>;

    /// Replaces the acceptance filters. An empty list receives no data frames (as SocketCAN);
    /// without a call every frame is received. Error events are always delivered.
    fn set_filters(&mut self, filters: &[Filter]) -> Result<(), Self::Error>;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn filters() {
        assert!(Filter::exact(0x181).matches(0x181));
        assert!(!Filter::exact(0x181).matches(0x182));
        assert!(Filter::function(0x180).matches(0x1FF));
        assert!(!Filter::function(0x180).matches(0x281));
        assert!(Filter::all().matches(0x7FF));
    }
}
