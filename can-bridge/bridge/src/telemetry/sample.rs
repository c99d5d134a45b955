//! The fixed-size samples the real-time loop pushes into the telemetry rings: plain `Copy` data, so a
//! push is a copy into a preallocated slot.

use embedded_can::{Frame, Id};

use super::candump::LoggedFrame;
use super::TelemetryError;

/// Most joints a [`CycleSample`] holds.
pub const MAX_JOINTS: usize = 16;

/// One cycle as the loop saw it (the binary log's [`super::LogRecord`] without the allocation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CycleSample {
    /// Cycle number since the first SYNC.
    pub cycle: u64,
    /// The controller's tick (from its activation), −1 when it did not step this cycle.
    pub tick: i64,
    /// Whether the controller was activated this cycle (before its first step).
    pub activated: bool,
    /// The controller's time, s (what the control core was given).
    pub t: f64,
    /// Joints in use (`≤ MAX_JOINTS`).
    pub n: u8,
    /// Measured positions, rad (model order).
    pub q: [f64; MAX_JOINTS],
    /// Measured velocities, rad/s.
    pub qd: [f64; MAX_JOINTS],
    /// Reference positions, rad.
    pub q_ref: [f64; MAX_JOINTS],
    /// Reference velocities, rad/s.
    pub qd_ref: [f64; MAX_JOINTS],
    /// Reference accelerations, rad/s².
    pub qdd_ref: [f64; MAX_JOINTS],
    /// The controller's output before the safety layer, N·m (zeros when it did not step).
    pub tau_ctrl: [f64; MAX_JOINTS],
    /// Commanded torques after the limits, N·m (what was sent).
    pub tau_cmd: [f64; MAX_JOINTS],
    /// Measured torques, N·m.
    pub tau_meas: [f64; MAX_JOINTS],
    /// CiA 402 statusword per joint (MIT joints: 0).
    pub statusword: [u16; MAX_JOINTS],
    /// Wake-up latency of this cycle, ns.
    pub wake_latency_ns: u32,
    /// Time from wake-up to the cycle's frames sent, ns.
    pub cycle_time_ns: u32,
    /// The master's phase (its own numbering).
    pub phase: u8,
}

impl CycleSample {
    /// A zeroed sample for `n` joints.
    pub fn new(n: usize) -> Result<Self, TelemetryError> {
        if n > MAX_JOINTS {
            return Err(TelemetryError::TooManyJoints { joints: n, max: MAX_JOINTS });
        }
        Ok(Self {
            cycle: 0,
            tick: -1,
            activated: false,
            t: 0.0,
            n: n as u8,
            q: [0.0; MAX_JOINTS],
            qd: [0.0; MAX_JOINTS],
            q_ref: [0.0; MAX_JOINTS],
            qd_ref: [0.0; MAX_JOINTS],
            qdd_ref: [0.0; MAX_JOINTS],
            tau_ctrl: [0.0; MAX_JOINTS],
            tau_cmd: [0.0; MAX_JOINTS],
            tau_meas: [0.0; MAX_JOINTS],
            statusword: [0; MAX_JOINTS],
            wake_latency_ns: 0,
            cycle_time_ns: 0,
            phase: 0,
        })
    }

    /// Joints in use.
    #[must_use]
    pub fn joints(&self) -> usize {
        usize::from(self.n).min(MAX_JOINTS)
    }

    /// Copies `src` into the first `n` entries of `dst` (shorter of the two). Real-time: allocation-free.
    pub fn fill(dst: &mut [f64; MAX_JOINTS], src: &[f64]) {
        for (d, s) in dst.iter_mut().zip(src) {
            *d = *s;
        }
    }
}

/// One frame sent or received, stamped with the loop's monotonic clock.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FrameSample {
    /// Monotonic time, ns (the writer turns it into wall-clock time).
    pub t_ns: u64,
    /// Bus index (the configuration's `[[bus]]` order).
    pub bus: u8,
    /// The frame.
    pub frame: LoggedFrame,
}

impl LoggedFrame {
    /// The loggable copy of any [`embedded_can::Frame`]. Real-time: allocation-free.
    pub fn from_frame<F: Frame>(f: &F) -> Self {
        let (id, extended) = match f.id() {
            Id::Standard(s) => (u32::from(s.as_raw()), false),
            Id::Extended(e) => (e.as_raw(), true),
        };
        let mut data = [0u8; 8];
        let d = f.data();
        let len = d.len().min(8);
        data[..len].copy_from_slice(&d[..len]);
        let len = if f.is_remote_frame() { f.dlc().min(8) } else { len };
        Self { id, extended, remote: f.is_remote_frame(), error: false, len: len as u8, data }
    }
}
