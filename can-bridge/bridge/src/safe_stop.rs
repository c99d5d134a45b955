//! The stop on any cause ([`StopCause`]), which must not drop a gravity-loaded arm (CiA 402
//! §6.3 transitions 11 and 5, CiA 301 §7.2.8 NMT):
//!
//! * the drive the cause names (silent, faulted, rebooted) is quick-stopped at once (controlword
//!   0x0002; its own 0x605A reaction, brake);
//! * the others by `[safety] stop`: `"hold"` keeps commanding `τ = ĝ(q) − d q̇` (gravity of the
//!   controller's model at the last good measured state, damping `stop_damping`) for `hold_ms`,
//!   then disables (0x07, disable operation: the holding brakes engage by 0x605C); `"quick-stop"`
//!   hands the stop to the drives (0x0002, with the hold torque as target);
//! * MIT motors get `kp = 0`, `kd = stop_damping`, `τ = ĝ(q)` for `hold_ms` (never a limp
//!   zero), then exit motor mode;
//! * once every drive confirms (statusword out of operation enabled / quick stop finished) or
//!   `stop_timeout_ms` has passed: NMT enter pre-operational, and the [`ExitReport`].
//!
//! A start-up that fails before any brake was released leaves every drive disabled (0x0000, NMT
//! pre-operational, MIT motors out of motor mode) without a stop.

use rmc_can::cia402::{Controlword, DriveState, NmtCommand};
use rmc_can::mit::MitSpecial;

use crate::drive::DriveKind;
use crate::enable::EnableStep;
use crate::master::Master;
use crate::report::{ExitReport, Phase, StopCause, StopReason};
use crate::sink::FrameSink;

impl Master {
    /// Acts on the cause just raised (enabling or running).
    pub(crate) fn on_cause(&mut self, out: &mut impl FrameSink) {
        let Some(cause) = self.cause else { return };
        match self.phase {
            Phase::Enabling if self.enable < EnableStep::Enable => self.fail(cause, out),
            Phase::Enabling | Phase::Running => {
                self.phase = Phase::Stopping;
                self.stop_started = Some(self.counters.cycles);
                self.stop_step(out);
            }
            _ => {}
        }
    }

    /// A start-up failure before any brake was released: every drive left disabled.
    pub(crate) fn fail(&mut self, cause: StopCause, out: &mut impl FrameSink) {
        let operational = self.phase == Phase::Enabling;
        for k in 0..self.drives.len() {
            if self.drives[k].is_cia402() {
                if operational {
                    self.send_rpdo(k, Controlword::DISABLE_VOLTAGE, 0.0, out);
                }
            } else {
                self.send_mit_special(k, MitSpecial::ExitMotorMode, out);
            }
        }
        if operational {
            self.send_nmt_all(NmtCommand::EnterPreOperational, out);
        }
        self.cause = Some(cause);
        self.finish(Phase::Failed);
    }

    fn cycles_of_ms(&self, ms: u32) -> u64 {
        ((f64::from(ms) * 1e6) / self.period_ns as f64).ceil() as u64
    }

    /// One cycle of the stop.
    pub(crate) fn stop_step(&mut self, out: &mut impl FrameSink) {
        let c = self.counters.cycles - self.stop_started.unwrap_or(self.counters.cycles);
        self.hold_torque(self.opts.stop_damping);
        let failing = self.cause.and_then(|x| x.drive());
        let hold = self.stop_mode == rmc_can::StopMode::Hold;
        for k in 0..self.drives.len() {
            if self.drives[k].stopped {
                continue;
            }
            let j = self.drives[k].joint;
            let done = if self.drives[k].is_cia402() {
                let fresh = self.drives[k].fresh();
                let state = self.drives[k].state();
                if failing == Some(k) || !hold {
                    self.send_rpdo(k, Controlword::QUICK_STOP, self.tau_hold[j], out);
                    fresh
                        && match state {
                            Some(DriveState::OperationEnabled) | None => false,
                            Some(DriveState::QuickStopActive) => self.quick_stop_stays,
                            Some(_) => true,
                        }
                } else if c < self.hold_cycles {
                    self.send_hold(k, Controlword::ENABLE_OPERATION, out);
                    false
                } else {
                    self.send_rpdo(k, Controlword::DISABLE_OPERATION, self.tau_hold[j], out);
                    fresh && !matches!(state, Some(DriveState::OperationEnabled) | None)
                }
            } else if c < self.hold_cycles {
                self.send_hold(k, Controlword(0), out);
                false
            } else {
                self.send_mit_special(k, MitSpecial::ExitMotorMode, out);
                true
            };
            self.drives[k].stopped = done;
        }
        let timeout = self.hold_cycles + self.cycles_of_ms(self.opts.stop_timeout_ms);
        if self.drives.iter().all(|d| d.stopped) || c >= timeout {
            for k in 0..self.drives.len() {
                if !self.drives[k].stopped && !self.drives[k].is_cia402() {
                    self.send_mit_special(k, MitSpecial::ExitMotorMode, out);
                }
            }
            self.send_nmt_all(NmtCommand::EnterPreOperational, out);
            let end =
                if matches!(self.cause, Some(StopCause::Startup { .. })) { Phase::Failed } else { Phase::Stopped };
            self.finish(end);
        }
    }

    /// Ends in `phase` with the report (allocates, once).
    pub(crate) fn finish(&mut self, phase: Phase) {
        let cause = self.cause.unwrap_or(StopCause::Requested(StopReason::Runner));
        let message = self.describe(&cause, phase);
        let drives = (0..self.drives.len()).map(|k| self.drive_line(k)).collect();
        self.report =
            Some(ExitReport { cause, message, drives, counters: self.counters, notices: self.notices.clone() });
        self.phase = phase;
    }

    /// `joint `x` (can0 node 3)`.
    pub(crate) fn drive_name(&self, k: usize) -> String {
        let d = &self.drives[k];
        let what = if d.is_cia402() { "node" } else { "motor" };
        format!("joint `{}` ({} {what} {})", d.name, self.interfaces[d.bus], d.node)
    }

    fn joint_name(&self, j: usize) -> String {
        self.of_joint.get(j).map_or_else(|| format!("joint {}", j + 1), |&k| self.drive_name(k))
    }

    fn drive_line(&self, k: usize) -> String {
        let d = &self.drives[k];
        let state = match &d.kind {
            DriveKind::Cia402 { .. } => match d.state() {
                Some(s) => format!("{s:?} (statusword 0x{:04X})", d.fb.statusword),
                None if d.fb.ever => format!("statusword 0x{:04X}", d.fb.statusword),
                None => "no feedback".to_string(),
            },
            DriveKind::Mit { .. } => {
                if d.fb.ever {
                    "MIT, last reply received".to_string()
                } else {
                    "MIT, no reply".to_string()
                }
            }
        };
        format!("{}: {state}, q = {:.4}, missing {} cycles", self.drive_name(k), d.fb.q, d.fb.missing)
    }

    fn describe(&self, cause: &StopCause, phase: Phase) -> String {
        let what = match *cause {
            StopCause::Requested(r) => {
                let why = match r {
                    StopReason::Interrupted => "interrupted",
                    StopReason::DurationElapsed => "end of --duration",
                    StopReason::Runner => "asked by the runner",
                };
                format!("orderly stop ({why})")
            }
            StopCause::Startup { drive, step, refusal } => {
                format!("start-up failed at {}: {step}: {refusal}", self.drive_name(drive))
            }
            StopCause::FeedbackTimeout { drive, cycles } => {
                format!("no feedback from {} for {cycles} cycles", self.drive_name(drive))
            }
            StopCause::Emcy { drive, code, register } => format!(
                "EMCY 0x{code:04X} ({}), error register 0x{register:02X}, from {}",
                rmc_can::cia402::Emcy::description(code),
                self.drive_name(drive)
            ),
            StopCause::DriveFault { drive, statusword } => {
                format!("{} reports a fault (statusword 0x{statusword:04X})", self.drive_name(drive))
            }
            StopCause::DriveDisabled { drive, statusword } => {
                format!("{} left operation enabled by itself (statusword 0x{statusword:04X})", self.drive_name(drive))
            }
            StopCause::Rebooted { drive } => format!("{} rebooted (boot-up frame)", self.drive_name(drive)),
            StopCause::NmtState { drive, state } => {
                format!("{} left NMT operational (heartbeat: {state:?})", self.drive_name(drive))
            }
            StopCause::HeartbeatLost { drive, ms } => {
                format!("no heartbeat from {} for {ms} ms", self.drive_name(drive))
            }
            StopCause::BusOff { bus } => format!("bus {} went bus-off", self.interfaces[bus]),
            StopCause::TxQueueFull { bus } => {
                format!("bus {}: transmit queue full (ENOBUFS), commands not going out", self.interfaces[bus])
            }
            StopCause::Controller { joint: Some(j) } => {
                format!("the controller gave a non-finite torque for {}: the hold torque was sent", self.joint_name(j))
            }
            StopCause::Controller { joint: None } => "the controller failed: the hold torque was sent".to_string(),
            StopCause::VelocityLimit { joint, qd } => format!(
                "{} at {qd:.3} rad/s exceeds its velocity limit {:.3} rad/s",
                self.joint_name(joint),
                self.qd_max[joint]
            ),
            StopCause::PositionLimit { joint, q } => format!(
                "{} at {q:.4} rad is outside its URDF limits [{:.4}, {:.4}]",
                self.joint_name(joint),
                self.q_lo[joint],
                self.q_hi[joint]
            ),
        };
        let end = match phase {
            Phase::Failed if self.enable < EnableStep::Enable => "; nothing enabled, every drive left disabled",
            Phase::Failed => "; stopped, every drive left disabled",
            _ if cause.is_requested() => "; every drive disabled, NMT pre-operational",
            _ => "; arm stopped, every drive disabled, NMT pre-operational",
        };
        format!("{what}{end}")
    }
}
