//! The transmit side of a simulated node's faults, in simulated time: `drop`, `delay`,
//! `silent`, `wrong-dlc` and `frozen` of the fault table in [`crate::fault`] (`emcy` and
//! `reboot` act on the node itself). [`TxFaults`] holds what is in effect and decides where
//! each frame the node sends goes ([`Route`]).

use embedded_can::Frame;

use crate::clock::NS_PER_MS;
use crate::fault::FaultKind;
use rmc_can::frame::{build, standard_id};

/// End of a timed fault.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Until {
    /// Never ends.
    Forever,
    /// Ends at this simulated time, ns.
    At(u64),
}

impl Until {
    fn from_ms(now: u64, ms: Option<u32>) -> Self {
        match ms {
            None => Self::Forever,
            Some(ms) => Self::At(now.saturating_add(u64::from(ms) * NS_PER_MS)),
        }
    }

    fn active(self, now: u64) -> bool {
        match self {
            Self::Forever => true,
            Self::At(t) => now < t,
        }
    }
}

/// What to do with a frame a node sends.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Route {
    /// Send it now.
    Send,
    /// Do not send it.
    Drop,
    /// Send it at this simulated time, ns.
    Delay(u64),
}

/// The transmit-side faults of one node.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub(crate) struct TxFaults {
    drop_left: u32,
    delay_ns: u64,
    silent: Option<Until>,
    frozen: Option<Until>,
    wrong_dlc: Option<Option<u8>>,
    /// Frames not sent because of `drop` or `silent`.
    pub suppressed: u64,
}

impl TxFaults {
    /// Applies a transmit-side fault at simulated time `now` (ns); `false` if `kind` is none.
    pub(crate) fn apply(&mut self, kind: FaultKind, now: u64) -> bool {
        match kind {
            FaultKind::Drop { count } => self.drop_left = self.drop_left.saturating_add(count),
            FaultKind::Delay { delay_ms } => self.delay_ns = u64::from(delay_ms) * NS_PER_MS,
            FaultKind::Silent { duration_ms } => self.silent = Some(Until::from_ms(now, duration_ms)),
            FaultKind::Frozen { duration_ms } => {
                self.frozen = Some(Until::from_ms(now, duration_ms));
            }
            FaultKind::WrongDlc { dlc } => self.wrong_dlc = Some(dlc),
            FaultKind::Emcy { .. } | FaultKind::Reboot { .. } => return false,
        }
        true
    }

    /// Clears every transmit fault (a reboot does not: faults model the wiring and the
    /// firmware's bugs, not the node's state).
    #[cfg(test)]
    pub(crate) fn clear(&mut self) {
        *self = Self::default();
    }

    /// Where a frame sent at `now` goes.
    pub(crate) fn route(&mut self, now: u64) -> Route {
        if self.silent.is_some_and(|s| s.active(now)) {
            self.suppressed += 1;
            return Route::Drop;
        }
        if self.drop_left > 0 {
            self.drop_left -= 1;
            self.suppressed += 1;
            return Route::Drop;
        }
        if self.delay_ns > 0 {
            Route::Delay(now.saturating_add(self.delay_ns))
        } else {
            Route::Send
        }
    }

    /// Whether the feedback values are frozen at `now`.
    pub(crate) fn frozen(&self, now: u64) -> bool {
        self.frozen.is_some_and(|f| f.active(now))
    }

    /// The pending wrong DLC for the next feedback frame (taken once).
    pub(crate) fn take_wrong_dlc(&mut self) -> Option<Option<u8>> {
        self.wrong_dlc.take()
    }
}

/// `frame` with data length `dlc` (`None` = one less than its own), truncated or padded with
/// zeros; `None` if the frame has no 11-bit id or cannot be rebuilt.
pub(crate) fn with_dlc<F: Frame>(frame: &F, dlc: Option<u8>) -> Option<F> {
    let id = standard_id(frame).ok()?;
    let data = frame.data();
    let len = usize::from(dlc.unwrap_or_else(|| data.len().saturating_sub(1) as u8)).min(8);
    let mut buf = [0u8; 8];
    let k = len.min(data.len());
    buf[..k].copy_from_slice(&data[..k]);
    build(id, &buf[..len]).ok()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rmc_can::frame::ClassicFrame;

    #[test]
    fn routes_in_simulated_time() {
        let mut t = TxFaults::default();
        assert_eq!(t.route(0), Route::Send);
        t.apply(FaultKind::Drop { count: 2 }, 0);
        assert_eq!((t.route(1), t.route(2), t.route(3)), (Route::Drop, Route::Drop, Route::Send));
        t.apply(FaultKind::Silent { duration_ms: Some(2) }, 10);
        assert_eq!(t.route(10 + 2 * NS_PER_MS - 1), Route::Drop);
        assert_eq!(t.route(10 + 2 * NS_PER_MS), Route::Send);
        t.apply(FaultKind::Delay { delay_ms: 3 }, 0);
        assert_eq!(t.route(5 * NS_PER_MS), Route::Delay(8 * NS_PER_MS));
        assert_eq!(t.suppressed, 3);
        t.apply(FaultKind::Frozen { duration_ms: None }, 7);
        assert!(t.frozen(u64::MAX));
        assert!(!t.apply(FaultKind::Reboot { offline_ms: None }, 0));
        t.clear();
        assert_eq!(t, TxFaults::default());
    }

    #[test]
    fn wrong_dlc_truncates_or_pads() {
        let f = ClassicFrame::standard(0x181, &[1, 2, 3, 4]).unwrap();
        let g = with_dlc(&f, None).unwrap();
        assert_eq!((g.raw_id(), g.data()), (0x181, &[1, 2, 3][..]));
        let g = with_dlc(&f, Some(6)).unwrap();
        assert_eq!(g.data(), &[1, 2, 3, 4, 0, 0]);
        let g = with_dlc(&f, Some(0)).unwrap();
        assert!(g.data().is_empty());
    }
}
