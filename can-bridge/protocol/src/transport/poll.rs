//! Waiting on several buses at once: the poll a multi-bus loop (the drive simulator's runner, the
//! bridge's master) blocks in between frames.
//!
//! [`PollSet::wait_any`] returns when a frame or error event may be ready on one of the buses, so
//! the loop then drains each bus with `receive(Duration::ZERO)`. SocketCAN: one `ppoll` over the
//! sockets; in-memory bus: checks the queues every 200 µs.

use std::time::{Duration, Instant};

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
            for b in buses.iter() {
                if b.pending()? > 0 {
                    return Ok(());
                }
            }
            if Instant::now() >= deadline {
                return Ok(());
            }
            std::thread::sleep(Duration::from_micros(200));
        }
    }
}
