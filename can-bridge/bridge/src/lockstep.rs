//! Lockstep: the [`Master`] and simulated drives in one thread on simulated time (`rmc bridge --sim`).
//!
//! Both sides are pure state machines (frames and time in, frames out), so they need no threads, no
//! buses and no clock between them: the loop polls the master at the simulated time `t`, hands each
//! frame it sends to the drives ([`SimulatedDrives::on_master_frame`]) and each of their answers back
//! to the master ([`Master::on_frame`] at the same `t`), until neither has anything more to say; then it
//! moves `t` to the master's next deadline ([`Master::next_deadline_ns`]: the next SYNC, a feedback
//! window's end, an SDO or boot-up timeout) and repeats. The drives' time advances one period per SYNC
//! (CiA 402) or per MIT round, as on a bus; before the first SYNC they are told the simulated time that
//! passed ([`SimulatedDrives::idle`]: their heartbeat producers and consumers).
//!
//! What that gives, against running the drives in a thread on the wall clock (`--sim-wall-clock`):
//!
//! * **deterministic**: the same inputs give the same frames at the same simulated instants and a
//!   bit-identical cycle log, whatever the host does;
//! * **no lost frame**: every frame is delivered before the master's next deadline, so a feedback timeout
//!   or a missed deadline can only come from the drives (a fault injected) or the master, never from the
//!   host's scheduler;
//! * **as fast as the CPU allows**: nothing sleeps; a second of a 500 Hz arm takes as long as 500 cycles
//!   of master and plant computation.
//!
//! What it does not show: the bridge's real-time behaviour (wake-up latency, the feedback window against
//! late frames, a full transmit queue). Every frame arrives at the instant it was sent, so the feedback of
//! a SYNC is complete at the SYNC: the cycle's loop delay (one period, as `rmc sim --delay-cycles 1`) is
//! the protocol's, not the bus's.

use std::sync::atomic::AtomicBool;
use std::time::Instant;

use rmc_can::ClassicFrame;

use crate::runner::{stop_reason, CycleLog, RunOutcome, StartupTime};
use crate::stats::LoopStats;
use crate::telemetry::{CycleSample, FrameSample, LoggedFrame, TelemetrySink, MAX_JOINTS};
use crate::{BridgeError, BusFrames, Master, Phase};

/// Most exchanges between the master and the drives at one instant before the loop gives up (a master and
/// drives that keep answering each other for ever are a bug, reported, not a hang).
pub const MAX_EXCHANGES: usize = 10_000;

/// Frames the drives send, with the index of their bus.
pub type DriveFrames = Vec<(usize, ClassicFrame)>;

/// The simulated drives, as the lockstep loop drives them.
pub trait SimulatedDrives {
    /// A frame the master sent on bus `bus`; the drives' answers (and any frames they send on their own
    /// at that instant) go into `out`. An error (the plant failed) ends the run.
    fn on_master_frame(&mut self, bus: usize, frame: &ClassicFrame, out: &mut DriveFrames) -> Result<(), String>;
    /// `dt_ns` of simulated time passed before any SYNC: what the drives run on their own clock
    /// (heartbeats) goes into `out`.
    fn idle(&mut self, dt_ns: u64, out: &mut DriveFrames);
    /// Whether their time is driven by the master's SYNC (or MIT rounds) now; then [`Self::idle`] is no
    /// longer called.
    fn sync_driven(&self) -> bool;
}

/// Settings of [`run`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LockstepOptions {
    /// Run time once the arm is enabled (phase running), s of simulated time (control cycles × period);
    /// `None`: until `stop`.
    pub duration_s: Option<f64>,
}

/// Runs `master` against `drives` in lockstep on simulated time until the master is done (see the module
/// documentation). `telemetry` receives every frame (stamped with the simulated time, ns from 0) and every
/// cycle (wake-up latency and cycle time 0, so that two runs give the same records bit for bit; the wall
/// time each instant's computation took goes to the statistics' cycle time). `stop` (Ctrl-C) asks for an
/// orderly stop.
pub fn run(
    master: &mut Master,
    drives: &mut impl SimulatedDrives,
    stop: &AtomicBool,
    opts: &LockstepOptions,
    mut telemetry: Option<&mut TelemetrySink>,
) -> Result<RunOutcome, BridgeError> {
    let n = master.last_cycle().q.len();
    let mut sample = CycleSample::new(n.min(MAX_JOINTS))
        .map_err(|e| BridgeError::Joint { joint: format!("{n} joints"), reason: e.to_string() })?;
    let duration_ns = opts.duration_s.map(|d| (d.max(0.0) * 1e9) as u64);
    let mut out = BusFrames::new(master.buses().max(1), BusFrames::DEFAULT_CAPACITY);
    let mut answers = DriveFrames::new();
    let mut stats = LoopStats::new();
    let mut logged_cycle = None;
    let mut running_since = None;
    let mut stop_asked = false;
    let mut startup = None;
    let mut drive_error = None;
    let wall0 = Instant::now();
    let cpu0 = crate::rt::thread_cpu_ns();
    let mut now = 0u64;
    master.poll(now, &mut out);
    loop {
        let woke = Instant::now();
        // every frame of this instant, both ways, until both sides are quiet
        let mut exchanges = 0;
        let phase = loop {
            let mut moved = false;
            for (b, f) in out.iter() {
                stats.frames_sent += 1;
                log_frame(&mut telemetry, now, b, f);
                if let Err(e) = drives.on_master_frame(b, f, &mut answers) {
                    drive_error.get_or_insert(e);
                }
            }
            out.clear();
            for (b, f) in answers.drain(..) {
                stats.frames_received += 1;
                log_frame(&mut telemetry, now, b, &f);
                master.on_frame(b, &f, now);
                moved = true;
            }
            if drive_error.is_some() && !stop_asked {
                stop_asked = true;
                master.request_stop(crate::StopReason::Runner);
            }
            let phase = master.poll(now, &mut out);
            if !moved && out.is_empty() {
                break phase;
            }
            exchanges += 1;
            if exchanges >= MAX_EXCHANGES {
                return Err(BridgeError::Option {
                    name: "lockstep",
                    value: now as f64 * 1e-9,
                    reason: "the master and the simulated drives never went quiet at one instant",
                });
            }
        };
        let cycle_time = u64::try_from(woke.elapsed().as_nanos()).unwrap_or(u64::MAX);
        if phase == Phase::Running && running_since.is_none() {
            running_since = Some(master.counters().cycles);
        }
        if startup.is_none() && !matches!(phase, Phase::Booting | Phase::Configuring) {
            let wall_ns = u64::try_from(wall0.elapsed().as_nanos()).unwrap_or(u64::MAX);
            startup = Some(StartupTime { wall_ns, cpu_ns: crate::rt::thread_cpu_ns().saturating_sub(cpu0) });
        }
        if logged_cycle != Some(master.counters().cycles) && master.counters().cycles > 0 {
            stats.record_cycle(0, cycle_time, 0);
        }
        if let Some(t) = telemetry.as_deref_mut() {
            CycleLog { sample: &mut sample, logged_cycle: &mut logged_cycle, stats: &mut stats, waiting: true }
                .push(master, t, 0, 0);
        } else {
            logged_cycle = Some(master.counters().cycles);
        }
        if phase.is_done() {
            break;
        }
        if !stop_asked {
            if let Some(r) = stop_reason(master, stop, duration_ns, running_since) {
                stop_asked = true;
                master.request_stop(r);
            }
        }
        let next = master.next_deadline_ns();
        if next == u64::MAX {
            break;
        }
        let next = next.max(now + 1);
        if !drives.sync_driven() {
            drives.idle(next - now, &mut answers);
        }
        now = next;
        master.poll(now, &mut out);
    }
    crate::runner::outcome(
        master,
        &mut stats,
        telemetry.as_deref(),
        crate::rt::RtReport::default(),
        drive_error.map(|e| format!("simulated drives: {e}")),
        startup,
    )
}

/// One frame into the frame log, stamped with the simulated time.
fn log_frame(telemetry: &mut Option<&mut TelemetrySink>, now: u64, bus: usize, frame: &ClassicFrame) {
    if let Some(t) = telemetry.as_deref_mut() {
        t.push_frame_waiting(FrameSample { t_ns: now, bus: bus as u8, frame: LoggedFrame::from_frame(frame) });
    }
}
