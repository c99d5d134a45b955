//! SocketCAN transport (Linux): a raw CAN socket with error frames enabled and kernel receive
//! timestamps (SO_TIMESTAMPNS, read with `recvmsg` by the `socketcan` crate).
//!
//! * `send` reports ENOBUFS (the interface's transmit queue is full) as the non-fatal
//!   [`TransportError::TxQueueFull`]; other failures as [`TransportError::Io`].
//! * `receive` waits with `ppoll` (nanosecond timeout), returns data/remote frames as
//!   [`Event::Frame`] with [`Timestamp::Kernel`], and error frames decoded by
//!   [`decode_error_frame`] (bus off, error passive/warning, ...) as [`Event::BusError`].
//!
//! Not tested on this host (no CAN in its kernel); a vcan harness tests it elsewhere.

use std::os::fd::AsRawFd;
use std::time::{Duration, SystemTime};

use ::socketcan::{CanFilter, CanFrame, CanSocket, EmbeddedFrame, Socket, SocketOptions};

use super::{decode_error_frame, Event, Filter, Timestamp, Transport};
use crate::error::TransportError;

/// `CAN_EFF_FLAG`: set in a filter mask so that extended frames never match 11-bit filters.
const CAN_EFF_FLAG: u32 = 0x8000_0000;

/// A raw SocketCAN socket bound to one interface.
#[derive(Debug)]
pub struct SocketCanTransport {
    socket: CanSocket,
    interface: String,
}

impl SocketCanTransport {
    /// Opens `interface` (e.g. `can0`, `vcan0`): blocking raw socket, all error classes
    /// reported as error frames, SO_TIMESTAMPNS on.
    pub fn open(interface: &str) -> Result<Self, TransportError> {
        let socket = CanSocket::open(interface)?;
        socket.set_nonblocking(false)?;
        socket.set_error_filter_accept_all()?;
        socket.set_recv_timestamp(true)?;
        Ok(Self { socket, interface: interface.to_string() })
    }

    /// The interface name.
    #[must_use]
    pub fn interface(&self) -> &str {
        &self.interface
    }

    /// The underlying socket (for options this type does not wrap).
    #[must_use]
    pub fn socket(&self) -> &CanSocket {
        &self.socket
    }

    /// Waits until the socket is readable or `timeout` passes; `true` if readable.
    fn wait_readable(&self, timeout: Duration) -> Result<bool, TransportError> {
        let mut pfd = libc::pollfd { fd: self.socket.as_raw_fd(), events: libc::POLLIN, revents: 0 };
        let ts = libc::timespec {
            tv_sec: libc::time_t::try_from(timeout.as_secs()).unwrap_or(libc::time_t::MAX),
            tv_nsec: libc::c_long::from(i32::try_from(timeout.subsec_nanos()).unwrap_or(0)),
        };
        loop {
            // SAFETY: `pfd` is one valid pollfd, `ts` a valid timespec, no signal mask given.
            let n = unsafe { libc::ppoll(&mut pfd, 1, &ts, std::ptr::null()) };
            if n >= 0 {
                return Ok(n > 0);
            }
            let e = std::io::Error::last_os_error();
            if e.kind() != std::io::ErrorKind::Interrupted {
                return Err(TransportError::Io(e));
            }
        }
    }
}

fn kernel_time(t: SystemTime) -> Timestamp {
    match t.duration_since(SystemTime::UNIX_EPOCH) {
        Ok(d) => Timestamp::Kernel(d),
        Err(_) => Timestamp::None,
    }
}

impl Transport for SocketCanTransport {
    type Frame = CanFrame;
    type Error = TransportError;

    fn send(&mut self, frame: &CanFrame) -> Result<(), TransportError> {
        self.socket.write_frame(frame).map_err(|e| {
            if e.raw_os_error() == Some(libc::ENOBUFS) {
                TransportError::TxQueueFull { interface: self.interface.clone() }
            } else {
                TransportError::Io(e)
            }
        })
    }

    fn receive(&mut self, timeout: Duration) -> Result<Option<Event<CanFrame>>, TransportError> {
        if !self.wait_readable(timeout)? {
            return Ok(None);
        }
        let (frame, t) = match self.socket.read_frame_with_timestamp() {
            Ok(x) => x,
            Err(e) if matches!(e.kind(), std::io::ErrorKind::WouldBlock | std::io::ErrorKind::Interrupted) => {
                return Ok(None)
            }
            Err(e) => return Err(TransportError::Io(e)),
        };
        let timestamp = kernel_time(t);
        Ok(Some(match frame {
            CanFrame::Error(ef) => {
                Event::BusError { report: decode_error_frame(ef.error_bits(), ef.data())?, timestamp }
            }
            frame => Event::Frame { frame, timestamp },
        }))
    }

    fn set_filters(&mut self, filters: &[Filter]) -> Result<(), TransportError> {
        let f: Vec<CanFilter> = filters
            .iter()
            .map(|f| CanFilter::new(u32::from(f.id & 0x7FF), u32::from(f.mask & 0x7FF) | CAN_EFF_FLAG))
            .collect();
        self.socket.set_filters(&f)?;
        Ok(())
    }
}
