//! Supervision, independent of the controller: each cycle the feedback that arrived is taken
//! into the measured state (a joint whose feedback is missing keeps its last value, the missing
//! frames are counted as lost), and
//!
//! * feedback missing from a drive for `[safety] feedback_timeout_cycles` consecutive cycles →
//!   stop ([`StopCause::FeedbackTimeout`]) — that drive quick-stopped at once, within the cycle
//!   the timeout is found (so the drive acts at the next SYNC), the others by `[safety] stop`;
//! * no heartbeat from a CiA 402 drive for three of its periods (`drive_heartbeat_ms`), or one
//!   saying it left NMT operational, while running → stop ([`StopCause::HeartbeatLost`],
//!   [`StopCause::NmtState`]);
//! * a statusword in Fault / fault reaction active while running → stop
//!   ([`StopCause::DriveFault`]); out of operation enabled without being told → stop
//!   ([`StopCause::DriveDisabled`]); the warning bit 7 is reported, not a stop;
//! * (in `master.rs` and `startup.rs`, as frames arrive) an EMCY with an error code, a boot-up
//!   frame while running (a reboot), bus-off and a full transmit queue → stop; EMCY 0x0000 is
//!   reported.
//!
//! Real-time: allocation-free.

use rmc_can::cia402::{DriveState, Statusword};

use crate::master::Master;
use crate::report::{NoticeKind, Phase, StopCause};

impl Master {
    /// Takes this cycle's feedback into `q`, `q̇`; counts, checks and raises.
    pub(crate) fn collect_feedback(&mut self) {
        let running = self.phase == Phase::Running;
        let supervised = running || self.enable >= crate::enable::EnableStep::FaultReset;
        for k in 0..self.drives.len() {
            let d = &mut self.drives[k];
            if d.fresh() {
                d.fb.ever = true;
                d.fb.missing = 0;
                self.q[d.joint] = d.fb.q;
                self.qd[d.joint] = d.fb.qd;
            } else {
                if d.fb.ever && !d.stopped {
                    self.counters.frames_lost += d.frames_missing();
                }
                d.fb.missing = d.fb.missing.saturating_add(1);
            }
            let (fresh, missing, ever) = (d.fresh(), d.fb.missing, d.fb.ever);
            if supervised && ever && missing >= self.feedback_timeout && self.phase != Phase::Stopping {
                self.raise(StopCause::FeedbackTimeout { drive: k, cycles: missing });
            }
            if !self.drives[k].is_cia402() {
                continue;
            }
            let silent = self.counters.cycles.saturating_sub(self.drives[k].last_heartbeat);
            if running && silent > 3 * self.drive_heartbeat_cycles {
                let ms = silent * self.period_ns / 1_000_000;
                self.raise(StopCause::HeartbeatLost { drive: k, ms });
            }
            if !fresh {
                continue;
            }
            let sw = Statusword(self.drives[k].fb.statusword);
            let warning = sw.has(Statusword::WARNING);
            if warning != self.drives[k].warning {
                self.drives[k].warning = warning;
                let kind = if warning { NoticeKind::Warning { statusword: sw.0 } } else { NoticeKind::WarningCleared };
                self.notice(k, kind);
            }
            if running {
                match sw.state() {
                    Ok(DriveState::OperationEnabled) => {}
                    Ok(DriveState::Fault | DriveState::FaultReactionActive) => {
                        self.raise(StopCause::DriveFault { drive: k, statusword: sw.0 });
                    }
                    _ => self.raise(StopCause::DriveDisabled { drive: k, statusword: sw.0 }),
                }
            }
        }
    }
}
