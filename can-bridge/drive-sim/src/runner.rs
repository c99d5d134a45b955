//! The I/O loop around a [`DriveSim`]: one [`Transport`](rmc_can::transport::Transport) per bus (index = the configuration's
//! bus order), all polled together ([`PollSet`]); every received frame is handed to the simulator and its
//! output sent at once. While no control cycle runs for [`RunOptions::idle_after`], the
//! simulator's heartbeat producers are kept going on wall-clock time ([`DriveSim::idle`]).
//!
//! [`RunOptions::sdo_delay`] makes the drives answer SDO requests late, on the wall clock (a slow
//! drive's SDO server, as many real drives are: tens of ms per transfer): each SDO response is held
//! that long after the request, then sent; the loop blocks on the buses until the first held
//! response is due.
//!
//! The loop ends when `stop` becomes true (checked at least every [`RunOptions::poll`]), e.g.
//! set by a SIGINT/SIGTERM handler, and returns what it did. A full transmit queue
//! ([`rmc_can::TransportError::TxQueueFull`]) drops that frame and is counted; any other transport error, or a
//! plant failure, ends the loop with an error.

use std::collections::VecDeque;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use embedded_can::Frame;
use rmc_can::frame::raw_id;
use rmc_can::transport::{Event, PollSet};

use crate::error::Error;
use crate::event::SimEvent;
use crate::output::Output;
use crate::sim::DriveSim;

/// Loop settings.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RunOptions {
    /// Longest wait for frames before `stop` is checked again. Default 50 ms.
    pub poll: Duration,
    /// Wall-clock time without control cycles after which the heartbeat producers run on wall
    /// clock ([`DriveSim::idle`]). Default 100 ms.
    pub idle_after: Duration,
    /// Frames taken from one bus before the next bus is served. Default 64.
    pub batch: usize,
    /// How long after a request each SDO response (COB-ID 0x581–0x5FF) is sent, wall clock. Default 0
    /// (at once).
    pub sdo_delay: Duration,
    /// The nodes [`Self::sdo_delay`] applies to: bit `n` set for node `n`; 0 (the default) for every node.
    pub sdo_delay_nodes: u128,
}

impl Default for RunOptions {
    fn default() -> Self {
        Self {
            poll: Duration::from_millis(50),
            idle_after: Duration::from_millis(100),
            batch: 64,
            sdo_delay: Duration::ZERO,
            sdo_delay_nodes: 0,
        }
    }
}

/// The node of an SDO response (server → client, 0x580 + node), if `frame` is one.
fn sdo_response_node<F: Frame>(frame: &F) -> Option<u32> {
    let id = raw_id(frame.id());
    (!frame.is_remote_frame() && (0x581..=0x5FF).contains(&id)).then(|| id - 0x580)
}

/// SDO responses held back by [`RunOptions::sdo_delay`], in due order.
struct Held<F> {
    delay: Duration,
    nodes: u128,
    frames: VecDeque<(Instant, usize, F)>,
}

impl<F: Frame> Held<F> {
    /// Takes the SDO responses out of `out` (when a delay is set), due `delay` from now.
    fn take(&mut self, out: &mut Output<F>) {
        if self.delay.is_zero() {
            return;
        }
        let due = Instant::now() + self.delay;
        let mut i = 0;
        while i < out.frames.len() {
            let slow =
                sdo_response_node(&out.frames[i].frame).is_some_and(|n| self.nodes == 0 || (self.nodes >> n) & 1 == 1);
            if slow {
                let o = out.frames.remove(i);
                self.frames.push_back((due, o.bus, o.frame));
            } else {
                i += 1;
            }
        }
    }

    /// How long the loop may block: `poll`, or less when a held response is due sooner.
    fn wait(&self, poll: Duration) -> Duration {
        self.frames.front().map_or(poll, |(due, _, _)| due.saturating_duration_since(Instant::now()).min(poll))
    }
}

/// What a run did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RunStats {
    /// Frames received (all buses).
    pub received: u64,
    /// Frames sent.
    pub sent: u64,
    /// Frames not sent because a transmit queue was full.
    pub tx_queue_full: u64,
    /// Controller error events received.
    pub bus_errors: u64,
    /// Control cycles simulated.
    pub cycles: u64,
}

fn flush<T: PollSet>(
    buses: &mut [T],
    out: &mut Output<T::Frame>,
    held: &mut Held<T::Frame>,
    stats: &mut RunStats,
    on_event: &mut dyn FnMut(&SimEvent),
) -> Result<(), Error> {
    held.take(out);
    let now = Instant::now();
    while held.frames.front().is_some_and(|(due, _, _)| *due <= now) {
        if let Some((_, bus, frame)) = held.frames.pop_front() {
            send(buses, bus, &frame, stats)?;
        }
    }
    for e in &out.events {
        on_event(e);
    }
    for o in &out.frames {
        send(buses, o.bus, &o.frame, stats)?;
    }
    out.clear();
    Ok(())
}

fn send<T: PollSet>(buses: &mut [T], bus: usize, frame: &T::Frame, stats: &mut RunStats) -> Result<(), Error> {
    let Some(bus) = buses.get_mut(bus) else {
        return Ok(());
    };
    match bus.send(frame) {
        Ok(()) => stats.sent += 1,
        Err(e) if !e.is_fatal() => stats.tx_queue_full += 1,
        Err(e) => return Err(Error::Can { source: e }),
    }
    Ok(())
}

/// Runs `sim` on `buses` (bus `i` = the configuration's `[[bus]]` number `i`) until `stop`.
/// `on_event` receives every [`SimEvent`] (state changes, faults) for the log.
pub fn run<T>(
    sim: &mut DriveSim<T::Frame>,
    buses: &mut [T],
    stop: &AtomicBool,
    opts: RunOptions,
    on_event: &mut dyn FnMut(&SimEvent),
) -> Result<RunStats, Error>
where
    T: PollSet,
    T::Frame: Clone,
{
    let mut stats = RunStats::default();
    let mut out = Output::new();
    let mut held = Held { delay: opts.sdo_delay, nodes: opts.sdo_delay_nodes, frames: VecDeque::new() };
    let start_cycles = sim.cycles();
    sim.start(&mut out);
    flush(buses, &mut out, &mut held, &mut stats, on_event)?;
    let mut last_cycles = sim.cycles();
    let mut last_progress = Instant::now();
    let mut last_idle = Instant::now();
    while !stop.load(Ordering::SeqCst) {
        T::wait_any(buses, held.wait(opts.poll))?;
        for b in 0..buses.len() {
            for _ in 0..opts.batch.max(1) {
                match buses[b].receive(Duration::ZERO)? {
                    None => break,
                    Some(Event::Frame { frame, .. }) => {
                        stats.received += 1;
                        sim.handle(b, &frame, &mut out)?;
                        flush(buses, &mut out, &mut held, &mut stats, on_event)?;
                    }
                    Some(Event::BusError { .. }) => stats.bus_errors += 1,
                }
            }
        }
        let now = Instant::now();
        if sim.cycles() != last_cycles {
            last_cycles = sim.cycles();
            last_progress = now;
            last_idle = now;
        } else if now.duration_since(last_progress) >= opts.idle_after {
            sim.idle(now.duration_since(last_idle), &mut out);
            last_idle = now;
        }
        flush(buses, &mut out, &mut held, &mut stats, on_event)?;
    }
    stats.cycles = sim.cycles() - start_cycles;
    Ok(stats)
}
