//! An in-memory CAN bus: any number of endpoints on one shared bus; every endpoint receives the
//! frames the others send, in send order (not its own, as a SocketCAN socket). Deterministic
//! and usable from one thread (timeouts then return at once when nothing is queued) or several
//! (receive blocks up to the timeout).
//!
//! Frames carry [`Timestamp::Virtual`] bus time, which only moves by [`MemoryBus::advance`] /
//! [`MemoryBus::set_time`]. Each endpoint queues at most [`MemoryBus::DEFAULT_CAPACITY`]
//! events; more are dropped (and counted), as a full socket receive buffer drops frames.
//!
//! Waiting on several buses ([`PollSet`](super::PollSet)) blocks on one process-wide activity
//! counter ([`activity`] / [`wait_activity`]) that every send and error event bumps, so a
//! thread that waits for frames sleeps in the kernel (a condition variable) until one is sent
//! on any in-memory bus of the process or its timeout passes: no polling, no spinning.

use std::collections::VecDeque;
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::time::{Duration, Instant};

use embedded_can::{Frame, Id};

use super::{BusErrorReport, Event, Filter, Timestamp, Transport};
use crate::error::TransportError;
use crate::frame::ClassicFrame;

#[derive(Debug, Default)]
struct Queue {
    events: VecDeque<Event<ClassicFrame>>,
    filters: Option<Vec<Filter>>,
    dropped: u64,
}

#[derive(Debug, Default)]
struct State {
    endpoints: Vec<Option<Queue>>,
    time: Duration,
    capacity: usize,
    sent: u64,
}

#[derive(Debug, Default)]
struct Shared {
    state: Mutex<State>,
    arrived: Condvar,
}

/// The shared bus. Cloning gives another handle to the same bus.
#[derive(Debug, Clone)]
pub struct MemoryBus {
    shared: Arc<Shared>,
}

impl Default for MemoryBus {
    fn default() -> Self {
        Self::new()
    }
}

impl MemoryBus {
    /// Events each endpoint queues before dropping.
    pub const DEFAULT_CAPACITY: usize = 4096;

    /// A new, empty bus at time 0.
    #[must_use]
    pub fn new() -> Self {
        Self::with_capacity(Self::DEFAULT_CAPACITY)
    }

    /// A bus whose endpoints queue at most `capacity` events.
    #[must_use]
    pub fn with_capacity(capacity: usize) -> Self {
        let shared = Shared::default();
        if let Ok(mut s) = shared.state.lock() {
            s.capacity = capacity.max(1);
        }
        Self { shared: Arc::new(shared) }
    }

    fn lock(&self) -> Result<MutexGuard<'_, State>, TransportError> {
        self.shared.state.lock().map_err(|_| TransportError::BusClosed)
    }

    /// Connects a new endpoint (it receives every frame sent after this call).
    pub fn endpoint(&self) -> Result<MemoryEndpoint, TransportError> {
        let mut s = self.lock()?;
        let index = match s.endpoints.iter().position(Option::is_none) {
            Some(i) => {
                s.endpoints[i] = Some(Queue::default());
                i
            }
            None => {
                s.endpoints.push(Some(Queue::default()));
                s.endpoints.len() - 1
            }
        };
        Ok(MemoryEndpoint { shared: Arc::clone(&self.shared), index })
    }

    /// Current bus time.
    pub fn time(&self) -> Result<Duration, TransportError> {
        Ok(self.lock()?.time)
    }

    /// Sets the bus time (stamped on frames sent from now on).
    pub fn set_time(&self, t: Duration) -> Result<(), TransportError> {
        self.lock()?.time = t;
        Ok(())
    }

    /// Moves the bus time forward by `dt`.
    pub fn advance(&self, dt: Duration) -> Result<(), TransportError> {
        let mut s = self.lock()?;
        s.time += dt;
        Ok(())
    }

    /// Frames sent on the bus so far.
    pub fn frames_sent(&self) -> Result<u64, TransportError> {
        Ok(self.lock()?.sent)
    }

    /// Delivers an error event (as a controller's error frame) to every endpoint.
    pub fn inject_error(&self, report: BusErrorReport) -> Result<(), TransportError> {
        let mut s = self.lock()?;
        let timestamp = Timestamp::Virtual(s.time);
        let cap = s.capacity;
        for q in s.endpoints.iter_mut().flatten() {
            push(q, cap, Event::BusError { report, timestamp });
        }
        drop(s);
        self.shared.arrived.notify_all();
        Ok(())
    }
}

/// The process-wide activity counter: bumped (and its waiters woken) by every frame and error
/// event sent on any in-memory bus.
static ACTIVITY: Mutex<u64> = Mutex::new(0);
static ACTIVITY_CHANGED: Condvar = Condvar::new();

fn bump_activity() {
    if let Ok(mut a) = ACTIVITY.lock() {
        *a = a.wrapping_add(1);
    }
    ACTIVITY_CHANGED.notify_all();
}

/// The activity counter now: read it before checking the queues, then
/// [`wait_activity`] with it, so that a frame sent in between is never missed.
#[must_use]
pub fn activity() -> u64 {
    ACTIVITY.lock().map_or(0, |a| *a)
}

/// Blocks until the activity counter differs from `seen` (a frame or error event was sent on some
/// in-memory bus since `seen` was read) or `timeout` passes. Spurious returns are possible
/// (traffic on another bus of the process).
pub fn wait_activity(seen: u64, timeout: Duration) {
    let Ok(guard) = ACTIVITY.lock() else {
        return;
    };
    let _ = ACTIVITY_CHANGED.wait_timeout_while(guard, timeout, |a| *a == seen);
}

fn push(q: &mut Queue, capacity: usize, e: Event<ClassicFrame>) {
    if q.events.len() >= capacity {
        q.dropped += 1;
    } else {
        q.events.push_back(e);
    }
}

fn passes(filters: &Option<Vec<Filter>>, frame: &ClassicFrame) -> bool {
    match (filters, frame.id()) {
        (None, _) => true,
        (Some(_), Id::Extended(_)) => false,
        (Some(f), Id::Standard(id)) => f.iter().any(|f| f.matches(id.as_raw())),
    }
}

/// One node's connection to a [`MemoryBus`].
#[derive(Debug)]
pub struct MemoryEndpoint {
    shared: Arc<Shared>,
    index: usize,
}

impl MemoryEndpoint {
    fn lock(&self) -> Result<MutexGuard<'_, State>, TransportError> {
        self.shared.state.lock().map_err(|_| TransportError::BusClosed)
    }

    /// Events dropped because this endpoint's queue was full.
    pub fn dropped(&self) -> Result<u64, TransportError> {
        let s = self.lock()?;
        Ok(s.endpoints.get(self.index).and_then(Option::as_ref).map_or(0, |q| q.dropped))
    }

    /// Events waiting in this endpoint's queue.
    pub fn pending(&self) -> Result<usize, TransportError> {
        let s = self.lock()?;
        Ok(s.endpoints.get(self.index).and_then(Option::as_ref).map_or(0, |q| q.events.len()))
    }
}

impl Drop for MemoryEndpoint {
    fn drop(&mut self) {
        if let Ok(mut s) = self.shared.state.lock() {
            if let Some(slot) = s.endpoints.get_mut(self.index) {
                *slot = None;
            }
        }
    }
}

impl Transport for MemoryEndpoint {
    type Frame = ClassicFrame;
    type Error = TransportError;

    fn send(&mut self, frame: &ClassicFrame) -> Result<(), TransportError> {
        let mut s = self.lock()?;
        let timestamp = Timestamp::Virtual(s.time);
        let cap = s.capacity;
        s.sent += 1;
        for (i, q) in s.endpoints.iter_mut().enumerate() {
            if i == self.index {
                continue;
            }
            if let Some(q) = q {
                if passes(&q.filters, frame) {
                    push(q, cap, Event::Frame { frame: *frame, timestamp });
                }
            }
        }
        drop(s);
        self.shared.arrived.notify_all();
        bump_activity();
        Ok(())
    }

    fn receive(&mut self, timeout: Duration) -> Result<Option<Event<ClassicFrame>>, TransportError> {
        let deadline = Instant::now().checked_add(timeout);
        let mut s = self.lock()?;
        loop {
            let q = s.endpoints.get_mut(self.index).and_then(Option::as_mut).ok_or(TransportError::BusClosed)?;
            if let Some(e) = q.events.pop_front() {
                return Ok(Some(e));
            }
            let now = Instant::now();
            let left = match deadline {
                Some(d) if d > now => d - now,
                Some(_) => return Ok(None),
                None => Duration::from_secs(3600),
            };
            s = self.shared.arrived.wait_timeout(s, left).map_err(|_| TransportError::BusClosed)?.0;
        }
    }

    fn set_filters(&mut self, filters: &[Filter]) -> Result<(), TransportError> {
        let mut s = self.lock()?;
        let q = s.endpoints.get_mut(self.index).and_then(Option::as_mut).ok_or(TransportError::BusClosed)?;
        q.filters = Some(filters.to_vec());
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn f(id: u16, b: u8) -> ClassicFrame {
        ClassicFrame::standard(id, &[b]).unwrap()
    }

    fn recv_frame(e: &mut MemoryEndpoint) -> Option<ClassicFrame> {
        match e.receive(Duration::ZERO).unwrap() {
            Some(Event::Frame { frame, .. }) => Some(frame),
            _ => None,
        }
    }

    #[test]
    fn everyone_sees_the_others_in_order() {
        let bus = MemoryBus::new();
        let mut a = bus.endpoint().unwrap();
        let mut b = bus.endpoint().unwrap();
        let mut c = bus.endpoint().unwrap();
        a.send(&f(1, 1)).unwrap();
        b.send(&f(2, 2)).unwrap();
        a.send(&f(3, 3)).unwrap();
        assert_eq!(recv_frame(&mut c), Some(f(1, 1)));
        assert_eq!(recv_frame(&mut c), Some(f(2, 2)));
        assert_eq!(recv_frame(&mut c), Some(f(3, 3)));
        assert_eq!(recv_frame(&mut c), None);
        assert_eq!(recv_frame(&mut b), Some(f(1, 1)));
        assert_eq!(recv_frame(&mut b), Some(f(3, 3)));
        assert_eq!(recv_frame(&mut a), Some(f(2, 2)));
        assert_eq!(recv_frame(&mut a), None, "no echo of own frames");
        assert_eq!(bus.frames_sent().unwrap(), 3);
    }

    #[test]
    fn filters_time_and_errors() {
        let bus = MemoryBus::new();
        let mut a = bus.endpoint().unwrap();
        let mut b = bus.endpoint().unwrap();
        b.set_filters(&[Filter::function(0x180)]).unwrap();
        bus.set_time(Duration::from_millis(5)).unwrap();
        a.send(&f(0x181, 0)).unwrap();
        a.send(&f(0x281, 0)).unwrap();
        match b.receive(Duration::ZERO).unwrap() {
            Some(Event::Frame { frame, timestamp }) => {
                assert_eq!(frame.raw_id(), 0x181);
                assert_eq!(timestamp, Timestamp::Virtual(Duration::from_millis(5)));
            }
            e => panic!("{e:?}"),
        }
        assert!(b.receive(Duration::ZERO).unwrap().is_none());
        b.set_filters(&[]).unwrap();
        a.send(&f(0x181, 0)).unwrap();
        assert!(b.receive(Duration::ZERO).unwrap().is_none());
        bus.inject_error(BusErrorReport { state: Some(super::super::BusState::BusOff), ..Default::default() }).unwrap();
        assert!(
            matches!(b.receive(Duration::ZERO).unwrap(), Some(Event::BusError { report, .. }) if report.is_bus_off())
        );
    }

    #[test]
    fn capacity_drops_and_threads() {
        let bus = MemoryBus::with_capacity(2);
        let mut a = bus.endpoint().unwrap();
        let mut b = bus.endpoint().unwrap();
        for i in 0..5 {
            a.send(&f(1, i)).unwrap();
        }
        assert_eq!(b.pending().unwrap(), 2);
        assert_eq!(b.dropped().unwrap(), 3);
        while b.receive(Duration::ZERO).unwrap().is_some() {}
        let t = std::thread::spawn(move || {
            std::thread::sleep(Duration::from_millis(20));
            a.send(&f(7, 7)).unwrap();
        });
        let got = b.receive(Duration::from_secs(5)).unwrap();
        t.join().unwrap();
        assert!(matches!(got, Some(Event::Frame { frame, .. }) if frame.raw_id() == 7));
        assert!(b.receive(Duration::from_millis(10)).unwrap().is_none());
    }

    #[test]
    fn dropped_endpoint_slot_is_reused() {
        let bus = MemoryBus::new();
        let mut a = bus.endpoint().unwrap();
        drop(bus.endpoint().unwrap());
        let mut c = bus.endpoint().unwrap();
        a.send(&f(1, 1)).unwrap();
        assert!(recv_frame(&mut c).is_some());
    }
}
