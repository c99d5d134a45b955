//! What the simulator and its drive nodes ([`crate::cia402_node`], [`crate::mit_node`]) pass
//! each other: the joint state a node samples, and the frames and events a node call produces.
//! (The nodes import this module, not the simulator.)

use crate::event::EventKind;

/// A joint's sampled state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct JointSample {
    /// Position, rad.
    pub q: f64,
    /// Velocity, rad/s.
    pub qd: f64,
    /// Motor torque after the lag (no brake), N·m.
    pub tau: f64,
}

/// A frame a node wants to send; `feedback` marks TPDO1/TPDO2/MIT replies (for `wrong-dlc`).
#[derive(Debug, Clone)]
pub(crate) struct Tx<F> {
    pub(crate) frame: F,
    pub(crate) feedback: bool,
}

/// Scratch output of one node call.
#[derive(Debug, Clone)]
pub(crate) struct NodeOut<F> {
    pub(crate) tx: Vec<Tx<F>>,
    pub(crate) ev: Vec<EventKind>,
}

impl<F> NodeOut<F> {
    pub(crate) fn new() -> Self {
        Self { tx: Vec::new(), ev: Vec::new() }
    }

    /// Queues a frame (encoding errors cannot happen for the validated node ids; they are
    /// dropped rather than panicking).
    pub(crate) fn send(&mut self, frame: Result<F, rmc_can::CodecError>) {
        if let Ok(frame) = frame {
            self.tx.push(Tx { frame, feedback: false });
        }
    }

    /// Queues a feedback frame.
    pub(crate) fn feedback(&mut self, frame: Result<F, rmc_can::CodecError>) {
        if let Ok(frame) = frame {
            self.tx.push(Tx { frame, feedback: true });
        }
    }
}
