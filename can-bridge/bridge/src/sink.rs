//! Where [`Master::poll`](crate::Master::poll) puts the frames to send: a [`FrameSink`] the
//! caller provides (and preallocates), one queue per bus; [`BusFrames`] is a ready-made one.

use rmc_can::ClassicFrame;

/// Receives the frames to send, each with the index of its bus (the order of the configuration's
/// `[[bus]]` tables), in the order they must go out on that bus.
pub trait FrameSink {
    /// Queues `frame` for bus `bus`. Returns `false` when it cannot take it (full): the master
    /// counts the frame as not sent. Real-time: implementations must not allocate.
    fn push(&mut self, bus: usize, frame: ClassicFrame) -> bool;
}

/// A preallocated sink: one bounded queue per bus.
#[derive(Debug, Clone)]
pub struct BusFrames {
    queues: Vec<Vec<ClassicFrame>>,
    capacity: usize,
}

impl BusFrames {
    /// Frames per bus and call that a [`BusFrames::for_config`] sink holds: every node's command,
    /// SYNC, heartbeat, NMT and SDO at once, with room to spare.
    pub const DEFAULT_CAPACITY: usize = 256;

    /// `buses` queues of `capacity` frames each (allocates once).
    #[must_use]
    pub fn new(buses: usize, capacity: usize) -> Self {
        Self { queues: (0..buses).map(|_| Vec::with_capacity(capacity)).collect(), capacity }
    }

    /// One queue per bus of `config`, [`BusFrames::DEFAULT_CAPACITY`] each.
    #[must_use]
    pub fn for_config(config: &rmc_can::BridgeConfig) -> Self {
        Self::new(config.buses.len(), Self::DEFAULT_CAPACITY)
    }

    /// The frames queued for bus `bus` (empty for an unknown bus).
    #[must_use]
    pub fn frames(&self, bus: usize) -> &[ClassicFrame] {
        self.queues.get(bus).map_or(&[], Vec::as_slice)
    }

    /// Every queued frame as `(bus, frame)`, bus by bus.
    pub fn iter(&self) -> impl Iterator<Item = (usize, &ClassicFrame)> + '_ {
        self.queues.iter().enumerate().flat_map(|(b, q)| q.iter().map(move |f| (b, f)))
    }

    /// Number of buses.
    #[must_use]
    pub fn buses(&self) -> usize {
        self.queues.len()
    }

    /// Total frames queued.
    #[must_use]
    pub fn len(&self) -> usize {
        self.queues.iter().map(Vec::len).sum()
    }

    /// Whether nothing is queued.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.queues.iter().all(Vec::is_empty)
    }

    /// Empties every queue (keeps the memory). Real-time: allocation-free.
    pub fn clear(&mut self) {
        self.queues.iter_mut().for_each(Vec::clear);
    }
}

impl FrameSink for BusFrames {
    fn push(&mut self, bus: usize, frame: ClassicFrame) -> bool {
        match self.queues.get_mut(bus) {
            Some(q) if q.len() < self.capacity => {
                q.push(frame);
                true
            }
            _ => false,
        }
    }
}
