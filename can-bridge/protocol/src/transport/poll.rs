//! Waiting on several buses at once: the poll a multi-bus loop (the drive simulator's runner, the
//! bridge's master) blocks in between frames.
//!
//! [`PollSet::wait_any`] returns when a frame or error event may be ready on one of the buses, so
//! the loop then drains each bus with `receive(Duration::ZERO)`. SocketCAN: one `ppoll` over the
//! sockets; in-memory bus: blocks on the process-wide activity counter of the in-memory buses
//! ([`memory::wait_activity`](super::memory::wait_activity)), a condition variable every send
//! wakes. Neither polls nor spins: the thread sleeps in the kernel until a frame or the timeout.

use std::time::{Duration, Instant};

use super::memory::{activity, wait_activity};
use super::{MemoryEndpoint, Transport};
use crate::error::TransportError;

/// Transports that can be waited on together.
pub trait PollSet: Transport<Error = TransportError> + Sized {
    /// Waits until a frame or error event may be ready on one of `buses`, or `timeout`
    /// passes, or a signal interrupts the wait. Spurious returns are allowed.
    fn wait_any(buses: &mut [Self], timeout: Duration) -> Result<(), TransportError>;
}

#[cfg(target_os = "linux")]
impl PollSet for super::socketcan::SocketCanTransport {
    fn wait_any(buses: &mut [Self], timeout: Duration) -> Result<(), TransportError> {
        use std::os::fd::AsRawFd;
        let mut fds: Vec<libc::pollfd> = buses
            .iter()
            .map(|b| libc::pollfd { fd: b.socket().as_raw_fd(), events: libc::POLLIN, revents: 0 })
            .collect();
        let ts = libc::timespec {
            tv_sec: libc::time_t::try_from(timeout.as_secs()).unwrap_or(libc::time_t::MAX),
            tv_nsec: libc::c_long::from(i32::try_from(timeout.subsec_nanos()).unwrap_or(0)),
        };
        let nfds = libc::nfds_t::try_from(fds.len()).unwrap_or(0);
        // SAFETY: `fds` holds `nfds` valid pollfd entries, `ts` is a valid timespec, no
        // signal mask is given.
        let n = unsafe { libc::ppoll(fds.as_mut_ptr(), nfds, &ts, std::ptr::null()) };
        if n < 0 {
            let e = std::io::Error::last_os_error();
            if e.kind() != std::io::ErrorKind::Interrupted {
                return Err(TransportError::Io(e));
            }
        }
        Ok(())
    }
}

impl PollSet for MemoryEndpoint {
    fn wait_any(buses: &mut [Self], timeout: Duration) -> Result<(), TransportError> {
        let deadline = Instant::now() + timeout;
        loop {
            // read the counter before the queues: a frame sent after the check changes it
            let seen = activity();
            for b in buses.iter() {
                if b.pending()? > 0 {
                    return Ok(());
                }
            }
            let now = Instant::now();
            if now >= deadline {
                return Ok(());
            }
            wait_activity(seen, deadline - now);
        }
    }
}

#[cfg(all(test, target_os = "linux"))]
mod tests {
    use super::*;
    use crate::transport::MemoryBus;
    use crate::ClassicFrame;

    /// The wait blocks (the thread's CPU time stays a small part of the wall time) and returns as soon as a frame
    /// is sent on one of the buses from another thread.
    #[test]
    fn memory_wait_blocks_and_wakes_on_a_frame() {
        let (a, b) = (MemoryBus::new(), MemoryBus::new());
        let mut mine = vec![a.endpoint().unwrap(), b.endpoint().unwrap()];
        let mut theirs = b.endpoint().unwrap();
        let cpu0 = thread_cpu_ns();
        let t0 = Instant::now();
        MemoryEndpoint::wait_any(&mut mine, Duration::from_millis(100)).unwrap();
        let waited = t0.elapsed();
        let cpu = thread_cpu_ns() - cpu0;
        assert!(waited >= Duration::from_millis(100), "{waited:?}");
        assert!(cpu < 10_000_000, "{cpu} ns of CPU in a 100 ms wait");
        let sender = std::thread::spawn(move || {
            std::thread::sleep(Duration::from_millis(30));
            theirs.send(&ClassicFrame::standard(0x123, &[1]).unwrap()).unwrap();
        });
        let t0 = Instant::now();
        MemoryEndpoint::wait_any(&mut mine, Duration::from_secs(10)).unwrap();
        let waited = t0.elapsed();
        sender.join().unwrap();
        assert!(waited < Duration::from_secs(5), "woke after {waited:?}");
        assert_eq!(mine[1].pending().unwrap(), 1);
    }

    fn thread_cpu_ns() -> u64 {
        let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
        // SAFETY: a valid timespec; CLOCK_THREAD_CPUTIME_ID exists on Linux.
        unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
        (ts.tv_sec as u64) * 1_000_000_000 + ts.tv_nsec as u64
    }
}
