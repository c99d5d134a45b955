//! Start-up as a CANopen master (CiA 301 §7.2.8 NMT, §7.2.4 SDO): NMT reset communication on
//! every bus with a CiA 402 drive and the wait for every boot-up (an MIT motor instead answers
//! exit-motor-mode, sent to check that it is there and off); then the SDO configuration of every
//! CiA 402 drive, all drives in parallel, one transfer outstanding per drive ([`crate::sdo_script`]);
//! then NMT start, from which SYNC runs (enabling, `enable.rs`).
//!
//! A drive that does not answer in time, aborts a transfer or reads back another value fails the
//! start-up with an error naming the drive and the step; nothing has been enabled (the drives are
//! pre-operational, the MIT motors out of motor mode).

use rmc_can::cia402::{Emcy, NmtCommand, SdoResponse};
use rmc_can::mit::MitSpecial;

use crate::drive::DriveKind;
use crate::enable::EnableStep;
use crate::master::{Master, Stage};
use crate::report::{NoticeKind, Phase, Refusal, StartupStep, StopCause};
use crate::sink::FrameSink;

const NS_PER_MS: u64 = 1_000_000;

impl Master {
    /// One step of booting or configuring; `true` if something changed.
    pub(crate) fn poll_startup(&mut self, now: u64, out: &mut impl FrameSink) -> bool {
        if !self.started {
            self.started = true;
            self.send_nmt_all(NmtCommand::ResetCommunication, out);
            for k in 0..self.drives.len() {
                if !self.drives[k].is_cia402() {
                    self.send_mit_special(k, MitSpecial::ExitMotorMode, out);
                }
            }
            self.phase_deadline_ns = now.saturating_add(u64::from(self.opts.boot_timeout_ms) * NS_PER_MS);
            return true;
        }
        if let Some(cause) = self.cause {
            self.fail(cause, out);
            return true;
        }
        match self.phase {
            Phase::Booting => self.poll_booting(now),
            Phase::Configuring => self.poll_configuring(now, out),
            _ => false,
        }
    }

    fn poll_booting(&mut self, now: u64) -> bool {
        if self.drives.iter().all(|d| d.booted) {
            self.phase = Phase::Configuring;
            return true;
        }
        if now >= self.phase_deadline_ns {
            if let Some(k) = self.drives.iter().position(|d| !d.booted) {
                let step = if self.drives[k].is_cia402() { StartupStep::BootUp } else { StartupStep::MitReply };
                self.raise(StopCause::Startup { drive: k, step, refusal: Refusal::Timeout });
                return true;
            }
        }
        false
    }

    fn poll_configuring(&mut self, now: u64, out: &mut impl FrameSink) -> bool {
        let deadline = now.saturating_add(u64::from(self.opts.sdo_timeout_ms) * NS_PER_MS);
        let mut progressed = false;
        for k in 0..self.drives.len() {
            let (bus, node) = (self.drives[k].bus, self.drives[k].node);
            let DriveKind::Cia402 { sdo, .. } = &mut self.drives[k].kind else { continue };
            if let Some(step) = sdo.timed_out(now) {
                self.raise(StopCause::Startup { drive: k, step, refusal: Refusal::Timeout });
                return true;
            }
            if let Some(req) = sdo.next_request(deadline) {
                self.push(bus, req.encode(node), out);
                progressed = true;
            }
        }
        let done = self.drives.iter().all(|d| match &d.kind {
            DriveKind::Cia402 { sdo, .. } => sdo.done(),
            DriveKind::Mit { .. } => true,
        });
        if done {
            self.send_nmt_all(NmtCommand::Start, out);
            for d in &mut self.drives {
                d.last_heartbeat = 0;
            }
            self.t0_ns = now;
            self.k = 0;
            self.stage = Stage::AwaitSync;
            self.enable = EnableStep::FirstFeedback;
            self.enable_cycles = 0;
            self.phase = Phase::Enabling;
            return true;
        }
        progressed
    }

    /// The next instant start-up wants a poll: 0 (at once) only when a poll would do something now
    /// (the first poll, a cause to act on, every drive booted, a request to send, every drive
    /// configured); otherwise the earliest real deadline (the boot-up timeout, the outstanding SDO
    /// transfers' timeouts). A drive already configured has no deadline and never makes the loop
    /// poll at once while another drive's transfer is outstanding: the runner then blocks on the
    /// buses until an answer or that deadline (no busy wait, whatever the thread's priority).
    pub(crate) fn startup_deadline_ns(&self) -> u64 {
        if !self.started || self.cause.is_some() {
            return 0;
        }
        match self.phase {
            Phase::Booting => {
                if self.drives.iter().all(|d| d.booted) {
                    0
                } else {
                    self.phase_deadline_ns
                }
            }
            Phase::Configuring => {
                let mut t = u64::MAX;
                let mut all_done = true;
                for d in &self.drives {
                    if let DriveKind::Cia402 { sdo, .. } = &d.kind {
                        if sdo.done() {
                            continue;
                        }
                        all_done = false;
                        match sdo.deadline_ns() {
                            Some(x) => t = t.min(x),
                            None => return 0, // a request to send
                        }
                    }
                }
                if all_done {
                    0 // NMT start
                } else {
                    t
                }
            }
            _ => 0,
        }
    }

    /// An SDO response of drive `k`.
    pub(crate) fn on_sdo_response(&mut self, k: usize, r: &SdoResponse) {
        if self.phase != Phase::Configuring {
            self.counters.ignored += 1;
            return;
        }
        let DriveKind::Cia402 { sdo, .. } = &mut self.drives[k].kind else { return };
        match sdo.on_response(r) {
            Ok(true) => {}
            Ok(false) => self.counters.ignored += 1,
            Err((step, refusal)) => self.raise(StopCause::Startup { drive: k, step, refusal }),
        }
    }

    /// An EMCY of drive `k`: 0x0000 (error reset) is reported; an error code stops the arm once
    /// a drive may be enabled, and is reported before (a drive found in Fault is reset at enable).
    pub(crate) fn on_emcy(&mut self, k: usize, e: &Emcy) {
        if e.is_reset() {
            self.notice(k, NoticeKind::EmcyReset { register: e.error_register });
            return;
        }
        let may_be_enabled = match self.phase {
            Phase::Running | Phase::Stopping => true,
            Phase::Enabling => self.enable >= EnableStep::EnterMotorMode,
            _ => false,
        };
        if may_be_enabled {
            self.raise(StopCause::Emcy { drive: k, code: e.error_code, register: e.error_register });
        } else {
            self.notice(k, NoticeKind::Emcy { code: e.error_code, register: e.error_register });
        }
    }
}
