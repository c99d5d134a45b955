//! What the simulator hands back: frames to send, each with its bus, and events for a log.

use crate::event::SimEvent;

/// A frame to send on bus `bus`.
#[derive(Debug, Clone, PartialEq)]
pub struct Outgoing<F> {
    /// Bus index (order of the configuration's `[[bus]]` tables).
    pub bus: usize,
    /// The frame.
    pub frame: F,
}

/// What one call of the simulator produced. Reuse it (clear it after sending) to avoid
/// allocations.
#[derive(Debug, Clone, PartialEq)]
pub struct Output<F> {
    /// Frames to send, in order.
    pub frames: Vec<Outgoing<F>>,
    /// Events for the log, in order.
    pub events: Vec<SimEvent>,
}

impl<F> Default for Output<F> {
    fn default() -> Self {
        Self { frames: Vec::new(), events: Vec::new() }
    }
}

impl<F> Output<F> {
    /// Empty.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Removes everything.
    pub fn clear(&mut self) {
        self.frames.clear();
        self.events.clear();
    }
}
