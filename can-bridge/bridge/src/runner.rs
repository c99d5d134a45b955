//! The thin real-time I/O loop around a [`Master`]: one [`Transport`] per bus (index = the
//! configuration's `[[bus]]` order), the frames received handed to [`Master::on_frame`] with the
//! monotonic time, [`Master::poll`] called at [`Master::next_deadline_ns`] and after every batch of
//! frames, and what it queued sent at once.
//!
//! # Waiting
//!
//! While the cycles run (enabling, running, stopping) the loop waits for the next deadline `d` in two
//! steps: on the buses ([`Waiter`]: `ppoll` over the sockets, preallocated) until `d − guard`, so that
//! feedback is handed to the master as it arrives (the master computes as soon as every drive's
//! feedback is in); then, for the last [`RunnerOptions::guard_ns`], `clock_nanosleep(TIMER_ABSTIME, d)`
//! on `CLOCK_MONOTONIC` ([`rt::sleep_until_ns`]), so the deadline itself — the SYNC — is met by an
//! absolute timer, not by a relative timeout. The master owns the deadline grid: a `poll` later than a
//! whole period skips the missed deadlines (counted as overruns, never caught up in a burst). During
//! start-up (boot-up wait, SDO configuration) the loop only waits on the buses, until a frame or the
//! master's next real deadline (the boot-up timeout, the earliest outstanding SDO transfer's timeout):
//! the master asks for an immediate poll only when one would act (a request to send, NMT start), so the
//! loop never spins, whatever its priority — at `SCHED_FIFO` a spin would starve the kernel's network
//! softirq on the same core and the very frames it waits for (`tests/no_busy_wait.rs` measures the
//! thread's CPU time over a start-up against a slow drive). [`RunOutcome::startup`] reports the
//! start-up's wall and CPU time.
//!
//! # Per cycle, no allocation, no lock, no blocking I/O
//!
//! Frames are converted between the transport's frame type and [`ClassicFrame`] by value; the send
//! queues ([`BusFrames`]), the statistics ([`LoopStats`]) and the telemetry rings ([`TelemetrySink`])
//! are preallocated; a send that finds the transmit queue full (ENOBUFS, [`TransportError::TxQueueFull`])
//! is counted as a lost frame and reported to the master ([`BusEvent::TxQueueFull`]: it stops the arm);
//! an error frame goes to [`Master::bus_event`] ([`BusEvent::from_report`]: bus-off stops the arm).
//!
//! # Stop
//!
//! `stop` (an [`AtomicBool`] a SIGINT/SIGTERM handler sets, see [`install_signal_handlers`]) and the end
//! of [`RunnerOptions::duration_s`] ask the master for an orderly stop; the loop ends when the master
//! is done ([`Phase::is_done`]) and returns its [`ExitReport`] with the statistics. A fatal transport
//! error asks for a stop ([`StopReason::Runner`]) and is returned with the report.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use embedded_can::Frame;
use rmc_can::transport::{Event, MemoryEndpoint, PollSet, Transport};
use rmc_can::{ClassicFrame, TransportError};

use crate::rt::{self, monotonic_ns, RtOptions, RtReport};
use crate::stats::{LoopStats, StatsSummary};
use crate::telemetry::{CycleSample, FrameSample, LoggedFrame, TelemetrySink, MAX_JOINTS};
use crate::{BusEvent, BusFrames, ExitReport, Master, Phase, StopReason};

/// Loop settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunnerOptions {
    /// Real-time settings applied to the loop's thread at the start.
    pub rt: RtOptions,
    /// Run time once the arm is enabled (phase running), s, counted in control cycles (cycles × period:
    /// skipped deadlines do not count, so a run is as long in cycles, and in trajectory time, on a loaded
    /// host); `None`: until `stop`.
    pub duration_s: Option<f64>,
    /// The last stretch before a deadline slept with `clock_nanosleep`, ns. Default 300 µs.
    pub guard_ns: u64,
    /// Longest single wait on the buses (the stop flag is checked at least this often). Default 20 ms.
    pub max_wait: Duration,
    /// Frames taken from one bus before the next bus is served. Default 64.
    pub batch: usize,
}

impl Default for RunnerOptions {
    fn default() -> Self {
        Self {
            rt: RtOptions::realtime(),
            duration_s: None,
            guard_ns: 300_000,
            max_wait: Duration::from_millis(20),
            batch: 64,
        }
    }
}

/// What a run gives back.
#[derive(Debug, Clone)]
pub struct RunOutcome {
    /// The master's report (cause, message, drives, counters, notices).
    pub report: ExitReport,
    /// Loop statistics.
    pub stats: StatsSummary,
    /// What the real-time set-up achieved.
    pub rt: RtReport,
    /// The first fatal transport error, if one ended the run.
    pub transport_error: Option<String>,
    /// How long the start-up (boot-up wait and SDO configuration, up to NMT start or the failure) took and
    /// how much CPU the loop's thread used in it; `None` when it never ended.
    pub startup: Option<StartupTime>,
}

/// Wall and CPU time of the start-up.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct StartupTime {
    /// Wall time, ns (monotonic clock).
    pub wall_ns: u64,
    /// CPU time of the loop's thread, ns (`CLOCK_THREAD_CPUTIME_ID`).
    pub cpu_ns: u64,
}

impl StartupTime {
    /// CPU time over wall time (0 for an empty interval).
    #[must_use]
    pub fn cpu_share(&self) -> f64 {
        if self.wall_ns == 0 {
            0.0
        } else {
            self.cpu_ns as f64 / self.wall_ns as f64
        }
    }
}

impl std::fmt::Display for StartupTime {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:.3} s, CPU {:.1} % of it", self.wall_ns as f64 * 1e-9, 100.0 * self.cpu_share())
    }
}

impl RunOutcome {
    /// Process exit status: the master's ([`ExitReport::exit_code`]), or 1 after a transport error.
    #[must_use]
    pub fn exit_code(&self) -> i32 {
        match (self.report.exit_code(), &self.transport_error) {
            (0, Some(_)) => 1,
            (c, _) => c,
        }
    }
}

/// Waits on several buses at once.
pub trait Waiter<T> {
    /// Returns when a frame or error event may be ready on one of `buses`, after `timeout`, or on a
    /// signal. Spurious returns are allowed. Real-time: implementations used while cycles run must not
    /// allocate.
    fn wait(&mut self, buses: &mut [T], timeout: Duration) -> Result<(), TransportError>;
}

/// [`PollSet::wait_any`] (the in-memory bus: checks its queues every 200 µs).
#[derive(Debug, Clone, Copy, Default)]
pub struct PollSetWaiter;

impl<T: PollSet> Waiter<T> for PollSetWaiter {
    fn wait(&mut self, buses: &mut [T], timeout: Duration) -> Result<(), TransportError> {
        T::wait_any(buses, timeout)
    }
}

/// `ppoll` over the SocketCAN sockets with the `pollfd` array built once.
#[cfg(target_os = "linux")]
#[derive(Debug, Default)]
pub struct SocketWaiter {
    fds: Vec<libc::pollfd>,
}

#[cfg(target_os = "linux")]
impl Waiter<rmc_can::transport::socketcan::SocketCanTransport> for SocketWaiter {
    fn wait(
        &mut self,
        buses: &mut [rmc_can::transport::socketcan::SocketCanTransport],
        timeout: Duration,
    ) -> Result<(), TransportError> {
        use std::os::fd::AsRawFd;
        if self.fds.len() != buses.len() {
            // once, at the first call
            self.fds = buses
                .iter()
                .map(|b| libc::pollfd { fd: b.socket().as_raw_fd(), events: libc::POLLIN, revents: 0 })
                .collect();
        }
        let ts = libc::timespec {
            tv_sec: libc::time_t::try_from(timeout.as_secs()).unwrap_or(libc::time_t::MAX),
            tv_nsec: libc::c_long::from(i32::try_from(timeout.subsec_nanos()).unwrap_or(0)),
        };
        let nfds = libc::nfds_t::try_from(self.fds.len()).unwrap_or(0);
        // SAFETY: `fds` holds `nfds` valid pollfd entries, `ts` is a valid timespec, no signal mask.
        let n = unsafe { libc::ppoll(self.fds.as_mut_ptr(), nfds, &ts, std::ptr::null()) };
        if n < 0 {
            let e = std::io::Error::last_os_error();
            if e.kind() != std::io::ErrorKind::Interrupted {
                return Err(TransportError::Io(e));
            }
        }
        Ok(())
    }
}

/// The [`Waiter`] of a transport type.
pub trait DefaultWaiter: Transport<Error = TransportError> + Sized {
    /// Its waiter.
    type Waiter: Waiter<Self> + Default;
}

impl DefaultWaiter for MemoryEndpoint {
    type Waiter = PollSetWaiter;
}

#[cfg(target_os = "linux")]
impl DefaultWaiter for rmc_can::transport::socketcan::SocketCanTransport {
    type Waiter = SocketWaiter;
}

/// A frame of one type as another (same id, data, remote flag). Real-time: allocation-free.
fn convert<A: Frame, B: Frame>(f: &A) -> Option<B> {
    if f.is_remote_frame() {
        B::new_remote(f.id(), f.dlc())
    } else {
        B::new(f.id(), f.data())
    }
}

/// Error frame details as logged (the layout of `linux/can/error.h`).
fn error_frame(report: &rmc_can::transport::BusErrorReport) -> LoggedFrame {
    let mut data = [0u8; 8];
    data[0] = report.lost_arbitration_bit.unwrap_or(0);
    data[1] = report.controller;
    data[2] = report.protocol_type;
    data[3] = report.protocol_location;
    data[4] = report.transceiver;
    data[6] = report.tx_errors.unwrap_or(0);
    data[7] = report.rx_errors.unwrap_or(0);
    LoggedFrame { id: report.class, extended: false, remote: false, error: true, len: 8, data }
}

/// The cycle log's bookkeeping, shared by [`run`] and [`crate::lockstep`].
pub(crate) struct CycleLog<'a> {
    pub(crate) sample: &'a mut CycleSample,
    pub(crate) logged_cycle: &'a mut Option<u64>,
    pub(crate) stats: &'a mut LoopStats,
    /// Wait while the ring is full instead of dropping (simulated time only).
    pub(crate) waiting: bool,
}

impl CycleLog<'_> {
    /// Pushes the cycle `master` just finished (its counter moved) into `t`. Real-time: allocation-free.
    pub(crate) fn push(&mut self, master: &Master, t: &mut TelemetrySink, latency: u64, cycle_time: u64) {
        let done = master.counters().cycles;
        if done == 0 || *self.logged_cycle == Some(done) {
            return;
        }
        // the master finished more than one cycle in one poll (it came late): only the last is logged
        self.stats.records_lost += done - self.logged_cycle.unwrap_or(0) - 1;
        let r = master.last_cycle();
        *self.logged_cycle = Some(done);
        let s = &mut *self.sample;
        s.cycle = r.cycle;
        s.tick = r.tick.map_or(-1, |k| i64::try_from(k).unwrap_or(i64::MAX));
        s.activated = r.activated;
        s.t = r.t;
        CycleSample::fill(&mut s.qd_ref, &r.qd_ref);
        CycleSample::fill(&mut s.qdd_ref, &r.qdd_ref);
        CycleSample::fill(&mut s.tau_ctrl, &r.tau_controller);
        CycleSample::fill(&mut s.q, &r.q);
        CycleSample::fill(&mut s.qd, &r.qd);
        CycleSample::fill(&mut s.q_ref, &r.q_ref);
        CycleSample::fill(&mut s.tau_cmd, &r.tau_cmd);
        CycleSample::fill(&mut s.tau_meas, &r.tau_measured);
        for (d, v) in s.statusword.iter_mut().zip(&r.statusword) {
            *d = *v;
        }
        s.wake_latency_ns = latency.min(u64::from(u32::MAX)) as u32;
        s.cycle_time_ns = cycle_time.min(u64::from(u32::MAX)) as u32;
        s.phase = master.phase() as u8;
        if self.waiting {
            t.push_cycle_waiting(s);
        } else {
            t.push_cycle(s);
        }
    }
}

/// The stop the loop asks for: on the flag, or once the arm ran `duration_ns` in cycles since
/// `running_since` (the master's cycle count when it began running).
pub(crate) fn stop_reason(
    master: &Master,
    stop: &AtomicBool,
    duration_ns: Option<u64>,
    running_since: Option<u64>,
) -> Option<StopReason> {
    if stop.load(Ordering::SeqCst) {
        return Some(StopReason::Interrupted);
    }
    let ran_ns = |since: u64| (master.counters().cycles - since).saturating_mul(master.period_ns());
    match (duration_ns, running_since) {
        (Some(d), Some(since)) if ran_ns(since) >= d => Some(StopReason::DurationElapsed),
        _ => None,
    }
}

/// The loop's state between calls.
struct Loop<'a, T, W> {
    master: &'a mut Master,
    buses: &'a mut [T],
    waiter: W,
    out: BusFrames,
    stats: LoopStats,
    telemetry: Option<&'a mut TelemetrySink>,
    sample: CycleSample,
    t0: u64,
    logged_cycle: Option<u64>,
    /// The master's cycle count when the phase became running.
    running_since: Option<u64>,
    stop_asked: bool,
    transport_error: Option<String>,
    batch: usize,
    /// Thread CPU time at the loop's start; the start-up's times once it ended.
    cpu0: u64,
    startup: Option<StartupTime>,
}

impl<T, W> Loop<'_, T, W>
where
    T: Transport<Error = TransportError>,
    W: Waiter<T>,
{
    /// Monotonic time since the loop started, ns (the master's clock).
    fn now(&self) -> u64 {
        monotonic_ns().saturating_sub(self.t0)
    }

    fn fatal(&mut self, e: &TransportError) {
        if self.transport_error.is_none() {
            self.transport_error = Some(e.to_string());
        }
        self.master.request_stop(StopReason::Runner);
    }

    /// Hands every queued frame of every bus to the master. Real-time: allocation-free.
    fn drain(&mut self) {
        for b in 0..self.buses.len() {
            for _ in 0..self.batch {
                let ev = match self.buses[b].receive(Duration::ZERO) {
                    Ok(Some(ev)) => ev,
                    Ok(None) => break,
                    Err(e) => {
                        self.fatal(&e);
                        break;
                    }
                };
                let now = self.now();
                match ev {
                    Event::Frame { frame, .. } => {
                        self.stats.frames_received += 1;
                        self.master.on_frame(b, &frame, now);
                        if let Some(t) = self.telemetry.as_deref_mut() {
                            t.push_frame(FrameSample {
                                t_ns: now + self.t0,
                                bus: b as u8,
                                frame: LoggedFrame::from_frame(&frame),
                            });
                        }
                    }
                    Event::BusError { report, .. } => {
                        self.stats.bus_errors += 1;
                        self.master.bus_event(b, BusEvent::from_report(&report));
                        if let Some(t) = self.telemetry.as_deref_mut() {
                            t.push_frame(FrameSample {
                                t_ns: now + self.t0,
                                bus: b as u8,
                                frame: error_frame(&report),
                            });
                        }
                    }
                }
            }
        }
    }

    /// Sends what the master queued. Real-time: allocation-free.
    fn send(&mut self) {
        for b in 0..self.out.buses() {
            for i in 0..self.out.frames(b).len() {
                let frame = self.out.frames(b)[i];
                let Some(bus) = self.buses.get_mut(b) else {
                    continue;
                };
                let Some(f) = convert::<ClassicFrame, T::Frame>(&frame) else {
                    continue;
                };
                match bus.send(&f) {
                    Ok(()) => {
                        self.stats.frames_sent += 1;
                        if let Some(t) = self.telemetry.as_deref_mut() {
                            let t_ns = monotonic_ns();
                            t.push_frame(FrameSample { t_ns, bus: b as u8, frame: LoggedFrame::from_frame(&frame) });
                        }
                    }
                    Err(TransportError::TxQueueFull { .. }) => {
                        self.stats.frames_lost += 1;
                        self.master.bus_event(b, BusEvent::TxQueueFull);
                    }
                    Err(e) => {
                        self.stats.frames_lost += 1;
                        self.fatal(&e);
                    }
                }
            }
        }
        self.out.clear();
    }

    /// Polls the master and sends; logs a finished cycle. Real-time: allocation-free while cycles run.
    fn step(&mut self, wake_latency_ns: Option<u64>, woke: u64) -> Phase {
        let now = self.now();
        let phase = self.master.poll(now, &mut self.out);
        self.send();
        let cycle_time = self.now().saturating_sub(woke);
        if let Some(lat) = wake_latency_ns {
            self.stats.record_cycle(lat, cycle_time, 0);
        }
        if phase == Phase::Running && self.running_since.is_none() {
            self.running_since = Some(self.master.counters().cycles);
        }
        if self.startup.is_none() && !matches!(phase, Phase::Booting | Phase::Configuring) {
            self.startup =
                Some(StartupTime { wall_ns: self.now(), cpu_ns: rt::thread_cpu_ns().saturating_sub(self.cpu0) });
        }
        self.log_cycle(wake_latency_ns.unwrap_or(0), cycle_time);
        phase
    }

    /// Pushes the cycle the master just finished (its counter moved) into the telemetry ring.
    fn log_cycle(&mut self, latency: u64, cycle_time: u64) {
        let Some(t) = self.telemetry.as_deref_mut() else {
            return;
        };
        let mut c = CycleLog {
            sample: &mut self.sample,
            logged_cycle: &mut self.logged_cycle,
            stats: &mut self.stats,
            waiting: false,
        };
        c.push(self.master, t, latency, cycle_time);
    }

    /// Asks for a stop on the flag or at the end of the duration (once).
    fn check_stop(&mut self, stop: &AtomicBool, duration_ns: Option<u64>) {
        if self.stop_asked {
            return;
        }
        let reason = stop_reason(self.master, stop, duration_ns, self.running_since);
        if let Some(r) = reason {
            self.stop_asked = true;
            self.master.request_stop(r);
        }
    }

    /// Waits until `deadline` (master clock) or a frame; returns the wake-up latency (now − deadline)
    /// when the deadline was still ahead on entry and has been reached.
    fn wait(&mut self, deadline: u64, cyclic: bool, guard: u64, max_wait: Duration) -> Option<u64> {
        let now = self.now();
        if deadline <= now {
            return None;
        }
        let left = deadline - now;
        if !cyclic || left > guard {
            let on_bus = if cyclic { left - guard } else { left };
            let timeout = Duration::from_nanos(on_bus).min(max_wait);
            if let Err(e) = self.waiter.wait(self.buses, timeout) {
                self.fatal(&e);
            }
        } else if !rt::sleep_until_ns(deadline.saturating_add(self.t0)) {
            return None; // a signal: check the stop flag first
        }
        let woke = self.now();
        (cyclic && woke >= deadline).then(|| woke - deadline)
    }
}

/// Runs `master` on `buses` until it is done. `telemetry` receives every frame and every cycle.
/// Real-time settings ([`RunnerOptions::rt`]) are applied to the calling thread first.
pub fn run<T>(
    master: &mut Master,
    buses: &mut [T],
    stop: &AtomicBool,
    opts: &RunnerOptions,
    telemetry: Option<&mut TelemetrySink>,
) -> Result<RunOutcome, crate::BridgeError>
where
    T: DefaultWaiter,
{
    run_with(master, buses, T::Waiter::default(), stop, opts, telemetry)
}

/// [`run`] with a given [`Waiter`].
pub fn run_with<T, W>(
    master: &mut Master,
    buses: &mut [T],
    waiter: W,
    stop: &AtomicBool,
    opts: &RunnerOptions,
    telemetry: Option<&mut TelemetrySink>,
) -> Result<RunOutcome, crate::BridgeError>
where
    T: Transport<Error = TransportError>,
    W: Waiter<T>,
{
    let n = master.last_cycle().q.len();
    let sample = CycleSample::new(n.min(MAX_JOINTS))
        .map_err(|e| crate::BridgeError::Joint { joint: format!("{n} joints"), reason: e.to_string() })?;
    let rt_report = rt::setup(&opts.rt);
    let duration_ns = opts.duration_s.map(|d| (d.max(0.0) * 1e9) as u64);
    let buses_n = master.buses().max(buses.len());
    let mut lp = Loop {
        master,
        buses,
        waiter,
        out: BusFrames::new(buses_n, BusFrames::DEFAULT_CAPACITY),
        stats: LoopStats::new(),
        telemetry,
        sample,
        t0: monotonic_ns(),
        logged_cycle: None,
        running_since: None,
        stop_asked: false,
        transport_error: None,
        batch: opts.batch.max(1),
        cpu0: rt::thread_cpu_ns(),
        startup: None,
    };
    let mut phase = lp.step(None, 0);
    while !phase.is_done() {
        lp.check_stop(stop, duration_ns);
        let deadline = lp.master.next_deadline_ns();
        let latency = lp.wait(deadline, phase.cycles_run(), opts.guard_ns, opts.max_wait);
        let woke = lp.now();
        lp.drain();
        phase = lp.step(latency, woke);
    }
    outcome(lp.master, &mut lp.stats, lp.telemetry.as_deref(), rt_report, lp.transport_error, lp.startup)
}

/// The outcome of a finished loop (the real-time one here, the lockstep one in `lockstep.rs`): the master's
/// counters and the telemetry's losses added to the loop statistics, and the master's exit report.
pub(crate) fn outcome(
    master: &Master,
    stats: &mut LoopStats,
    telemetry: Option<&TelemetrySink>,
    rt: RtReport,
    transport_error: Option<String>,
    startup: Option<StartupTime>,
) -> Result<RunOutcome, crate::BridgeError> {
    let counters = *master.counters();
    stats.missed_deadlines = counters.overruns;
    stats.frames_lost += counters.frames_lost + counters.not_sent;
    if let Some(t) = telemetry {
        stats.records_lost += t.cycles_lost();
        stats.frames_lost += t.frames_lost();
    }
    let report = master.exit_report().cloned().ok_or(crate::BridgeError::Option {
        name: "phase",
        value: 0.0,
        reason: "the master ended without a report",
    })?;
    Ok(RunOutcome { report, stats: stats.summary(), rt, transport_error, startup })
}

static SIGNALLED: AtomicBool = AtomicBool::new(false);

extern "C" fn on_signal(_: libc::c_int) {
    SIGNALLED.store(true, Ordering::SeqCst);
}

/// Installs SIGINT and SIGTERM handlers (`sigaction`, no `SA_RESTART`, so a blocked `ppoll` or
/// `clock_nanosleep` returns at once) that set the returned flag; pass it to [`run`] as `stop`.
pub fn install_signal_handlers() -> std::io::Result<&'static AtomicBool> {
    for sig in [libc::SIGINT, libc::SIGTERM] {
        // SAFETY: a zeroed sigaction is valid; the handler only stores to an atomic, which is
        // async-signal-safe.
        let rc = unsafe {
            let mut sa: libc::sigaction = std::mem::zeroed();
            sa.sa_sigaction = on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t;
            libc::sigemptyset(&mut sa.sa_mask);
            libc::sigaction(sig, &sa, std::ptr::null_mut())
        };
        if rc != 0 {
            return Err(std::io::Error::last_os_error());
        }
    }
    Ok(&SIGNALLED)
}
