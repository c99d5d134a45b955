//! Enabling (CiA 402 §6.3 power state machine, driven from the master side): after NMT start
//! every cycle sends SYNC, and the drives step together, each step only once every statusword
//! confirms the state before it:
//!
//! 1. first feedback: TPDO1 + TPDO2 of every CiA 402 drive, a reply of every MIT motor (which is
//!    sent exit-motor-mode each cycle until then: off, but answering);
//! 2. fault reset: a drive in Fault gets controlword 0x00 then 0x80 (the rising edge of bit 7);
//! 3. shutdown 0x06 until ready to switch on; 4. switch on 0x07 until switched on (brakes still
//!    applied, no torque);
//! 5. the reference is built from the measured position (a trajectory that starts too far away is
//!    refused here, nothing enabled), MIT motors enter motor mode right after the next SYNC;
//! 6. in that cycle: the RPDO carrying 0x0F carries `clamp(ĝ(q))` (enabling releases the brake:
//!    the arm must be held from the first period), the MIT motors' first command is `kp = 0`,
//!    `kd > 0`, `τ = ĝ(q)`; repeated until every drive reports operation enabled — then the
//!    controller is activated (bumpless: its integrators preloaded by `Controller::activate`)
//!    and the arm runs.
//!
//! A step that takes more than `enable_timeout_cycles` fails the start-up naming the drive and
//! the step.

use rmc_can::cia402::{Controlword, DriveState};
use rmc_can::mit::MitSpecial;

use crate::commands::MitSet;
use crate::master::Master;
use crate::report::{NoticeKind, Phase, Refusal, StartupStep, StopCause};
use crate::sink::FrameSink;

/// The step of the enable sequence.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum EnableStep {
    FirstFeedback,
    FaultReset,
    Shutdown,
    SwitchOn,
    /// MIT motors enter motor mode after the next SYNC; 0x0F goes out in that cycle.
    EnterMotorMode,
    /// 0x0F sent; waiting for operation enabled.
    Enable,
}

impl EnableStep {
    fn startup_step(self) -> StartupStep {
        match self {
            Self::FirstFeedback => StartupStep::FirstFeedback,
            Self::FaultReset => StartupStep::FaultReset,
            Self::Shutdown => StartupStep::Shutdown,
            Self::SwitchOn => StartupStep::SwitchOn,
            Self::EnterMotorMode | Self::Enable => StartupStep::EnableOperation,
        }
    }
}

fn in_fault(s: Option<DriveState>) -> bool {
    matches!(s, Some(DriveState::Fault | DriveState::FaultReactionActive))
}

impl Master {
    /// One enable step, after this cycle's feedback was collected. Real-time: allocation-free
    /// except when the reference is built (once).
    pub(crate) fn enable_step(&mut self, out: &mut impl FrameSink) {
        self.enable_cycles += 1;
        let step = self.enable;
        let next = match step {
            EnableStep::FirstFeedback => self.drives.iter().all(|d| d.fb.ever).then(|| {
                for d in &mut self.drives {
                    d.fault_reset = in_fault(d.state()).then_some(0);
                }
                EnableStep::FaultReset
            }),
            EnableStep::FaultReset => {
                let done = self.drives.iter().all(|d| !d.is_cia402() || !in_fault(d.state()));
                if done {
                    for k in 0..self.drives.len() {
                        if self.drives[k].fault_reset.take().is_some() {
                            self.notice(k, NoticeKind::FaultReset);
                        }
                    }
                }
                done.then_some(EnableStep::Shutdown)
            }
            EnableStep::Shutdown => self.all_cia_in(DriveState::ReadyToSwitchOn).then_some(EnableStep::SwitchOn),
            EnableStep::SwitchOn => {
                if self.all_cia_in(DriveState::SwitchedOn) {
                    if let Err((drive, refusal)) = self.build_reference() {
                        self.raise(StopCause::Startup { drive, step: StartupStep::Reference, refusal });
                        return;
                    }
                    Some(EnableStep::EnterMotorMode)
                } else {
                    None
                }
            }
            EnableStep::EnterMotorMode => Some(EnableStep::Enable),
            EnableStep::Enable => {
                if self.all_cia_in(DriveState::OperationEnabled) {
                    self.phase = Phase::Running;
                    self.control_step(out);
                    return;
                }
                None
            }
        };
        if let Some(s) = next {
            self.enable = s;
            self.enable_cycles = 0;
        } else if self.enable_cycles > self.opts.enable_timeout_cycles {
            let k = self.first_unconfirmed(step);
            let statusword = self.drives[k].fb.statusword;
            let refusal = if self.drives[k].fb.ever && self.drives[k].is_cia402() && step != EnableStep::FirstFeedback {
                Refusal::State { statusword }
            } else {
                Refusal::Timeout
            };
            self.raise(StopCause::Startup { drive: k, step: step.startup_step(), refusal });
            return;
        }
        self.enable_commands(out);
    }

    fn all_cia_in(&self, state: DriveState) -> bool {
        self.drives.iter().all(|d| !d.is_cia402() || d.state() == Some(state))
    }

    fn first_unconfirmed(&self, step: EnableStep) -> usize {
        let want = match step {
            EnableStep::Shutdown => Some(DriveState::ReadyToSwitchOn),
            EnableStep::SwitchOn => Some(DriveState::SwitchedOn),
            EnableStep::Enable | EnableStep::EnterMotorMode => Some(DriveState::OperationEnabled),
            _ => None,
        };
        self.drives
            .iter()
            .position(|d| match step {
                EnableStep::FirstFeedback => !d.fb.ever,
                EnableStep::FaultReset => d.is_cia402() && in_fault(d.state()),
                _ => d.is_cia402() && d.state() != want,
            })
            .unwrap_or(0)
    }

    /// The commands of the current enable step (after the step may have advanced).
    fn enable_commands(&mut self, out: &mut impl FrameSink) {
        let step = self.enable;
        if step >= EnableStep::EnterMotorMode {
            self.hold_torque(0.0);
        }
        for k in 0..self.drives.len() {
            if self.drives[k].is_cia402() {
                let cw = match step {
                    EnableStep::FirstFeedback => Controlword::DISABLE_VOLTAGE,
                    EnableStep::FaultReset => match self.drives[k].fault_reset.as_mut() {
                        Some(c) => {
                            *c += 1;
                            if *c == 1 {
                                Controlword::DISABLE_VOLTAGE
                            } else {
                                Controlword::FAULT_RESET_CMD
                            }
                        }
                        None => Controlword::DISABLE_VOLTAGE,
                    },
                    EnableStep::Shutdown => Controlword::SHUTDOWN,
                    EnableStep::SwitchOn => Controlword::SWITCH_ON,
                    EnableStep::EnterMotorMode | EnableStep::Enable => Controlword::ENABLE_OPERATION,
                };
                let tau = if step >= EnableStep::EnterMotorMode { self.tau_hold[self.drives[k].joint] } else { 0.0 };
                // EnterMotorMode was entered at the end of the previous cycle: 0x07 once more, so
                // that 0x0F goes out in the cycle of the MIT motors' first command
                let cw = if step == EnableStep::EnterMotorMode { Controlword::SWITCH_ON } else { cw };
                self.send_rpdo(k, cw, if step == EnableStep::Enable { tau } else { 0.0 }, out);
            } else if step == EnableStep::Enable {
                let j = self.drives[k].joint;
                let set = MitSet { q: 0.0, qd: 0.0, kp: 0.0, kd: self.opts.stop_damping, tau: self.tau_hold[j] };
                self.send_mit(k, set, out);
            } else if step < EnableStep::EnterMotorMode {
                self.send_mit_special(k, MitSpecial::ExitMotorMode, out);
            }
        }
    }

    /// Sent right after SYNC: enter motor mode in the cycle whose end sends the first commands.
    pub(crate) fn enable_after_sync(&mut self, out: &mut impl FrameSink) {
        if self.phase == Phase::Enabling && self.enable == EnableStep::EnterMotorMode {
            for k in 0..self.drives.len() {
                if !self.drives[k].is_cia402() {
                    self.send_mit_special(k, MitSpecial::EnterMotorMode, out);
                }
            }
        }
    }
}
