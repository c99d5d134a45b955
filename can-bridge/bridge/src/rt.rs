//! Real time through libc: the periodic wake-up and the process settings a 1 kHz loop needs.
//!
//! * [`Ticker`]: absolute deadlines `t_k = t_0 + k·T` on `CLOCK_MONOTONIC`, slept to with
//!   `clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, ..)` (POSIX.1-2008 `clock_nanosleep`), so the
//!   period never drifts by the cycle's own duration. A cycle that ends after its next deadline is an
//!   **overrun**: the ticker skips to the first deadline still in the future ([`next_deadline`]) and
//!   counts the deadlines it skipped — it never runs a burst of late cycles to catch up.
//! * [`setup`]: `mlockall(MCL_CURRENT | MCL_FUTURE)` (no page fault in the loop), CPU affinity
//!   (`sched_setaffinity`), `SCHED_FIFO` (`sched_setscheduler`); each one only when permitted, with a
//!   warning naming what failed and why (usually `EPERM`: no `CAP_SYS_NICE` / `RLIMIT_RTPRIO`, or
//!   `RLIMIT_MEMLOCK`). Without `SCHED_FIFO` the timer slack is set to 1 ns
//!   (`prctl(PR_SET_TIMERSLACK, 1)`; the default 50 µs slack of a normal thread would otherwise delay
//!   every wake-up; real-time threads ignore slack).
//!
//! Everything here acts on the calling thread (the loop's): call [`setup`] from it.

use std::fmt;

/// Nanoseconds per second.
pub const NS_PER_S: u64 = 1_000_000_000;

/// What [`setup`] should try.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RtOptions {
    /// `SCHED_FIFO` priority (1..=99) to request; `None` leaves the normal scheduler.
    pub fifo_priority: Option<i32>,
    /// Pin the calling thread to this CPU.
    pub cpu: Option<usize>,
    /// `mlockall(MCL_CURRENT | MCL_FUTURE)`.
    pub lock_memory: bool,
}

impl RtOptions {
    /// The defaults of `rmc bridge`: `SCHED_FIFO` priority 80, memory locked, no pinning.
    #[must_use]
    pub const fn realtime() -> Self {
        Self { fifo_priority: Some(80), cpu: None, lock_memory: true }
    }

    /// Nothing real-time (`--no-rt`): only the 1 ns timer slack.
    #[must_use]
    pub const fn none() -> Self {
        Self { fifo_priority: None, cpu: None, lock_memory: false }
    }
}

impl Default for RtOptions {
    fn default() -> Self {
        Self::realtime()
    }
}

/// What [`setup`] achieved.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct RtReport {
    /// The thread runs under `SCHED_FIFO` at this priority.
    pub fifo_priority: Option<i32>,
    /// Memory is locked.
    pub memory_locked: bool,
    /// The thread is pinned to this CPU.
    pub cpu: Option<usize>,
    /// The timer slack was set to 1 ns.
    pub timer_slack_1ns: bool,
    /// One line per setting that was asked for and not granted (what, and the OS error).
    pub warnings: Vec<String>,
}

impl fmt::Display for RtReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.fifo_priority {
            Some(p) => write!(f, "SCHED_FIFO {p}")?,
            None => write!(f, "SCHED_OTHER")?,
        }
        if self.timer_slack_1ns {
            write!(f, ", timer slack 1 ns")?;
        }
        write!(f, ", memory {}", if self.memory_locked { "locked" } else { "not locked" })?;
        match self.cpu {
            Some(c) => write!(f, ", pinned to CPU {c}"),
            None => write!(f, ", not pinned"),
        }
    }
}

fn os_error() -> String {
    std::io::Error::last_os_error().to_string()
}

/// Applies `opts` to the calling thread, best effort: every setting that fails adds a warning to the
/// report and the others still apply. Not real-time (call once before the loop).
#[must_use]
pub fn setup(opts: &RtOptions) -> RtReport {
    let mut report = RtReport::default();
    imp::lock_memory(opts, &mut report);
    imp::pin(opts, &mut report);
    imp::fifo(opts, &mut report);
    if report.fifo_priority.is_none() {
        imp::timer_slack(&mut report);
    }
    report
}

#[cfg(target_os = "linux")]
mod imp {
    use super::{os_error, RtOptions, RtReport};

    pub(super) fn lock_memory(opts: &RtOptions, report: &mut RtReport) {
        if !opts.lock_memory {
            return;
        }
        // SAFETY: mlockall takes flags only.
        if unsafe { libc::mlockall(libc::MCL_CURRENT | libc::MCL_FUTURE) } == 0 {
            report.memory_locked = true;
        } else {
            report.warnings.push(format!(
                "mlockall(MCL_CURRENT | MCL_FUTURE) refused ({}): pages may fault in the loop (raise RLIMIT_MEMLOCK, `ulimit -l`)",
                os_error()
            ));
        }
    }

    pub(super) fn pin(opts: &RtOptions, report: &mut RtReport) {
        let Some(cpu) = opts.cpu else {
            return;
        };
        if cpu >= libc::CPU_SETSIZE as usize {
            report.warnings.push(format!("CPU {cpu} is out of range: not pinned"));
            return;
        }
        // SAFETY: a zeroed cpu_set_t is the empty set; CPU_SET writes inside it (cpu < CPU_SETSIZE);
        // pid 0 is the calling thread.
        let rc = unsafe {
            let mut set: libc::cpu_set_t = std::mem::zeroed();
            libc::CPU_SET(cpu, &mut set);
            libc::sched_setaffinity(0, std::mem::size_of::<libc::cpu_set_t>(), &set)
        };
        if rc == 0 {
            report.cpu = Some(cpu);
        } else {
            report.warnings.push(format!("sched_setaffinity(CPU {cpu}) refused ({}): not pinned", os_error()));
        }
    }

    pub(super) fn fifo(opts: &RtOptions, report: &mut RtReport) {
        let Some(prio) = opts.fifo_priority else {
            return;
        };
        // SAFETY: plain calls with a valid sched_param.
        let (lo, hi) =
            unsafe { (libc::sched_get_priority_min(libc::SCHED_FIFO), libc::sched_get_priority_max(libc::SCHED_FIFO)) };
        let prio = prio.clamp(lo.max(1), hi.max(1));
        let param = libc::sched_param { sched_priority: prio };
        // SAFETY: pid 0 is the calling thread; `param` is valid for the call.
        if unsafe { libc::sched_setscheduler(0, libc::SCHED_FIFO, &param) } == 0 {
            report.fifo_priority = Some(prio);
        } else {
            report.warnings.push(format!(
                "SCHED_FIFO {prio} refused ({}): running under the normal scheduler (needs CAP_SYS_NICE or RLIMIT_RTPRIO ≥ {prio})",
                os_error()
            ));
        }
    }

    pub(super) fn timer_slack(report: &mut RtReport) {
        // SAFETY: PR_SET_TIMERSLACK takes one unsigned long argument.
        if unsafe { libc::prctl(libc::PR_SET_TIMERSLACK, 1 as libc::c_ulong, 0, 0, 0) } == 0 {
            report.timer_slack_1ns = true;
        } else {
            report.warnings.push(format!("prctl(PR_SET_TIMERSLACK, 1) refused ({})", os_error()));
        }
    }

    /// `clock_gettime(CLOCK_MONOTONIC)` in ns.
    pub(super) fn monotonic_ns() -> u64 {
        let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
        // SAFETY: `ts` is a valid timespec; CLOCK_MONOTONIC always exists on Linux.
        unsafe { libc::clock_gettime(libc::CLOCK_MONOTONIC, &mut ts) };
        (ts.tv_sec as u64).wrapping_mul(super::NS_PER_S).wrapping_add(ts.tv_nsec as u64)
    }

    /// `clock_gettime(CLOCK_THREAD_CPUTIME_ID)` in ns.
    pub(super) fn thread_cpu_ns() -> u64 {
        let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
        // SAFETY: as above; CLOCK_THREAD_CPUTIME_ID always exists on Linux.
        unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
        (ts.tv_sec as u64).wrapping_mul(super::NS_PER_S).wrapping_add(ts.tv_nsec as u64)
    }

    /// `clock_gettime(CLOCK_REALTIME)` in ns since the Unix epoch.
    pub(super) fn realtime_ns() -> u64 {
        let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
        // SAFETY: as above.
        unsafe { libc::clock_gettime(libc::CLOCK_REALTIME, &mut ts) };
        (ts.tv_sec as u64).wrapping_mul(super::NS_PER_S).wrapping_add(ts.tv_nsec as u64)
    }

    /// One `clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, t)`; `false` if a signal interrupted it.
    pub(super) fn sleep_until_ns(t: u64) -> bool {
        let ts = libc::timespec {
            tv_sec: (t / super::NS_PER_S) as libc::time_t,
            tv_nsec: (t % super::NS_PER_S) as libc::c_long,
        };
        // SAFETY: `ts` is a valid timespec; no remainder is asked for with TIMER_ABSTIME.
        let rc =
            unsafe { libc::clock_nanosleep(libc::CLOCK_MONOTONIC, libc::TIMER_ABSTIME, &ts, std::ptr::null_mut()) };
        rc != libc::EINTR
    }
}

#[cfg(not(target_os = "linux"))]
mod imp {
    use super::{RtOptions, RtReport};
    use std::sync::OnceLock;
    use std::time::{Instant, SystemTime};

    fn origin() -> Instant {
        static O: OnceLock<Instant> = OnceLock::new();
        *O.get_or_init(Instant::now)
    }

    pub(super) fn lock_memory(opts: &RtOptions, report: &mut RtReport) {
        if opts.lock_memory {
            report.warnings.push("mlockall is only used on Linux".into());
        }
    }
    pub(super) fn pin(opts: &RtOptions, report: &mut RtReport) {
        if opts.cpu.is_some() {
            report.warnings.push("CPU pinning is only used on Linux".into());
        }
    }
    pub(super) fn fifo(opts: &RtOptions, report: &mut RtReport) {
        if opts.fifo_priority.is_some() {
            report.warnings.push("SCHED_FIFO is only used on Linux".into());
        }
    }
    pub(super) fn timer_slack(_: &mut RtReport) {}
    pub(super) fn monotonic_ns() -> u64 {
        origin().elapsed().as_nanos() as u64
    }
    pub(super) fn thread_cpu_ns() -> u64 {
        0
    }
    pub(super) fn realtime_ns() -> u64 {
        SystemTime::now().duration_since(SystemTime::UNIX_EPOCH).map_or(0, |d| d.as_nanos() as u64)
    }
    pub(super) fn sleep_until_ns(t: u64) -> bool {
        let now = monotonic_ns();
        if t > now {
            std::thread::sleep(std::time::Duration::from_nanos(t - now));
        }
        true
    }
}

/// The monotonic clock (`CLOCK_MONOTONIC`), ns. Real-time: allocation-free.
#[must_use]
pub fn monotonic_ns() -> u64 {
    imp::monotonic_ns()
}

/// CPU time the calling thread has used (`CLOCK_THREAD_CPUTIME_ID`), ns; 0 off Linux.
/// Real-time: allocation-free.
#[must_use]
pub fn thread_cpu_ns() -> u64 {
    imp::thread_cpu_ns()
}

/// The wall clock (`CLOCK_REALTIME`), ns since the Unix epoch. Real-time: allocation-free.
#[must_use]
pub fn realtime_ns() -> u64 {
    imp::realtime_ns()
}

/// Sleeps until the monotonic clock reads `t_ns` (absolute). Returns `false` when a signal
/// interrupted the sleep before then (the caller checks its stop flag and calls again).
/// Real-time: allocation-free.
pub fn sleep_until_ns(t_ns: u64) -> bool {
    imp::sleep_until_ns(t_ns)
}

/// The deadline after `deadline` for a cycle that ended at `now`, and the number of deadlines skipped.
///
/// With period `T`, the next deadline is normally `deadline + T` (0 skipped). When `now` is already at
/// or past it (an overrun), the result is the first `deadline + k·T` (k ≥ 2) strictly after `now`, and
/// `k − 1` deadlines are skipped: late cycles are dropped, never run back to back. `period_ns` 0 is
/// taken as 1. Real-time: allocation-free.
#[must_use]
pub const fn next_deadline(deadline: u64, now: u64, period_ns: u64) -> (u64, u64) {
    let t = if period_ns == 0 { 1 } else { period_ns };
    let next = deadline.saturating_add(t);
    if now < next {
        return (next, 0);
    }
    let k = (now - deadline) / t + 1;
    (deadline.saturating_add(k * t), k - 1)
}

/// One wake-up of the [`Ticker`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Tick {
    /// The deadline this wake-up was for, monotonic ns.
    pub deadline_ns: u64,
    /// When the thread actually woke, monotonic ns.
    pub woke_ns: u64,
    /// Deadlines skipped before this one (the previous cycle overran).
    pub skipped: u64,
}

impl Tick {
    /// Wake-up latency: how late the thread woke after its deadline, ns.
    #[must_use]
    pub const fn latency_ns(&self) -> u64 {
        self.woke_ns.saturating_sub(self.deadline_ns)
    }
}

/// Periodic absolute deadlines on `CLOCK_MONOTONIC`, with overrun skipping (see the module doc).
#[derive(Debug, Clone)]
pub struct Ticker {
    period_ns: u64,
    next_ns: u64,
    skipped: u64,
    ticks: u64,
}

impl Ticker {
    /// The first deadline at `start_ns`, then every `period_ns` (≥ 1).
    #[must_use]
    pub fn new(start_ns: u64, period_ns: u64) -> Self {
        Self { period_ns: period_ns.max(1), next_ns: start_ns, skipped: 0, ticks: 0 }
    }

    /// The period, ns.
    #[must_use]
    pub const fn period_ns(&self) -> u64 {
        self.period_ns
    }

    /// The deadline the next [`Ticker::wait`] sleeps to, monotonic ns.
    #[must_use]
    pub const fn next_ns(&self) -> u64 {
        self.next_ns
    }

    /// Deadlines skipped so far (missed deadlines).
    #[must_use]
    pub const fn skipped(&self) -> u64 {
        self.skipped
    }

    /// Wake-ups so far.
    #[must_use]
    pub const fn ticks(&self) -> u64 {
        self.ticks
    }

    /// Moves the next deadline to `earliest_ns` when that is sooner (an event, e.g. a master deadline
    /// within the cycle, that wants an earlier wake-up); never later than the periodic one.
    pub fn wake_no_later_than(&mut self, earliest_ns: u64) {
        self.next_ns = self.next_ns.min(earliest_ns);
    }

    /// Sleeps to the next deadline, then sets the one after it: `next_ns + T`, or, when the clock is
    /// already past that (the cycle overran), the first future deadline of the grid with the skipped ones
    /// counted. Returns `None` when a signal interrupted the sleep (the deadline stays; call again).
    /// Real-time: allocation-free.
    pub fn wait(&mut self) -> Option<Tick> {
        if !sleep_until_ns(self.next_ns) {
            return None;
        }
        let woke = monotonic_ns();
        if woke < self.next_ns {
            // spurious early return (non-Linux fallback): treat as interrupted
            return None;
        }
        let deadline = self.next_ns;
        let (next, skipped) = next_deadline(deadline, woke, self.period_ns);
        self.next_ns = next;
        self.skipped += skipped;
        self.ticks += 1;
        Some(Tick { deadline_ns: deadline, woke_ns: woke, skipped })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn next_deadline_on_time_and_overrun() {
        // on time: one period later, nothing skipped
        assert_eq!(next_deadline(1000, 1500, 1000), (2000, 0));
        // exactly at the next deadline: that one is already due, so it is skipped
        assert_eq!(next_deadline(1000, 2000, 1000), (3000, 1));
        // 3.5 periods late: 3 skipped, next on the grid
        assert_eq!(next_deadline(1000, 4500, 1000), (5000, 3));
        assert_eq!(next_deadline(0, 0, 0), (1, 0));
    }

    proptest! {
        /// The next deadline is on the grid t0 + k·T, strictly after `now` and after `deadline`,
        /// less than one period after max(now, deadline), and the skipped count is exactly the grid points
        /// passed over. Exact integer arithmetic: no tolerance.
        #[test]
        fn next_deadline_is_the_first_future_grid_point(
            deadline in 0u64..1_000_000_000_000,
            late in 0u64..10_000_000_000,
            period in 1u64..100_000_000,
        ) {
            let now = deadline + late;
            let (next, skipped) = next_deadline(deadline, now, period);
            prop_assert_eq!((next - deadline) % period, 0);
            prop_assert!(next > now);
            prop_assert!(next - now <= period);
            prop_assert_eq!(next, deadline + (skipped + 1) * period);
        }
    }

    #[test]
    fn setup_without_requests_warns_about_nothing_it_did_not_try() {
        // Only the timer slack is attempted; whatever the host grants, nothing else is reported.
        let r = setup(&RtOptions::none());
        assert_eq!(r.fifo_priority, None);
        assert!(!r.memory_locked);
        assert_eq!(r.cpu, None);
        assert!(r.warnings.iter().all(|w| w.contains("TIMERSLACK")), "{:?}", r.warnings);
    }

    #[test]
    fn ticker_deadlines_stay_on_the_grid() {
        // Sleeps of 10 µs: whatever the host's latency, each deadline is start + k·T with k counting
        // wake-ups plus skipped deadlines (the arithmetic is checked, not the timing).
        let period = 10_000;
        let start = monotonic_ns();
        let mut t = Ticker::new(start, period);
        for _ in 0..5 {
            let tick = loop {
                if let Some(tick) = t.wait() {
                    break tick;
                }
            };
            assert!(tick.woke_ns >= tick.deadline_ns);
            assert_eq!((tick.deadline_ns - start) % period, 0);
        }
        assert_eq!(t.next_ns(), start + (t.ticks() + t.skipped()) * period);
    }
}
