//! The drive's power side: the CiA 402 state machine steps with the controlword and the
//! drive's events, and the stop reactions and brake commands each transition brings
//! ([`crate::stop`]): 0x605A / 0x605B / 0x605C / 0x605E / 0x6007.

use embedded_can::Frame;

use super::{
    error_register_bits, Cia402Node, Power, QUICK_STOP_MIN_NS, REG_COMMUNICATION, REG_GENERIC, STOPPED_VELOCITY,
};
use crate::cia402_od as cod;
use crate::clock::Clock;
use crate::event::EventKind;
use crate::node::NodeOut;
use crate::stop::{CstStop, RampStop, StopCause, StopReaction};
use rmc_can::cia402::{objects as obj, DriveEvents, DriveState, Emcy, QuickStopOption, Statusword};

impl Cia402Node {
    pub(super) fn brake_command<F: Frame>(&mut self, release: bool, o: &mut NodeOut<F>) {
        if let Some(engaged) = self.brake.command(release, self.now_ns) {
            o.ev.push(EventKind::Brake { engaged });
        }
    }

    /// Starts a stop reaction (a ramp only while the power stage is on).
    pub(super) fn react<F: Frame>(
        &mut self,
        cause: StopCause,
        reaction: StopReaction,
        then_disable: bool,
        o: &mut NodeOut<F>,
    ) {
        if self.power == Power::Off {
            self.brake_command(false, o);
            return;
        }
        o.ev.push(EventKind::StopReaction { cause, reaction });
        let s = self.scaling();
        let decel = match reaction {
            StopReaction::Coast => {
                self.power = Power::Off;
                self.torque_cmd = 0.0;
                self.brake_command(false, o);
                return;
            }
            StopReaction::SlowDownRamp => cod::decel_rad_s2(&s, self.code(obj::PROFILE_DECELERATION)),
            StopReaction::QuickStopRamp => cod::decel_rad_s2(&s, self.code(obj::QUICK_STOP_DECELERATION)),
            StopReaction::TorqueLimitRamp => self.torque_limit() / self.inertia.max(f64::MIN_POSITIVE),
        };
        self.power = Power::Stop(match self.cst_stop {
            CstStop::VelocityRamp => RampStop::new(self.joint, self.now_ns, decel, then_disable),
            CstStop::TorqueRamp => {
                let slope = s.permille_to_torque(1).abs() * self.code(obj::TORQUE_SLOPE) as f64;
                RampStop::torque_ramp(self.joint, self.now_ns, slope, then_disable)
            }
        });
    }

    pub(super) fn force_state<F: Frame>(&mut self, to: DriveState, clock: Clock, o: &mut NodeOut<F>) {
        let before = self.sm.state;
        if before != to {
            self.sm.state = to;
            self.after_transition(before, to, clock, o);
        }
    }

    /// 0x6007 abort connection (communication lost, NMT operational left) from operation
    /// enabled / quick stop active; ready to switch on / switched on fall back to switch on
    /// disabled with codes 2 and 3.
    pub(super) fn connection_abort<F: Frame>(&mut self, clock: Clock, o: &mut NodeOut<F>) {
        use DriveState as S;
        let moving = matches!(self.sm.state, S::OperationEnabled | S::QuickStopActive);
        self.cause = Some(StopCause::ConnectionAbort);
        match self.code(obj::ABORT_CONNECTION_OPTION) {
            1 if moving => {
                self.fault_cause = Some(Emcy::HEARTBEAT);
                self.force_state(S::FaultReactionActive, clock, o);
            }
            2 if moving || matches!(self.sm.state, S::ReadyToSwitchOn | S::SwitchedOn) => {
                self.force_state(S::SwitchOnDisabled, clock, o)
            }
            3 => {
                let to = match self.sm.state {
                    S::OperationEnabled => S::QuickStopActive,
                    S::ReadyToSwitchOn | S::SwitchedOn => S::SwitchOnDisabled,
                    s => s,
                };
                self.force_state(to, clock, o);
            }
            _ => {}
        }
        self.cause = None;
    }

    /// One step of the power state machine with the controlword in 0x6040.
    pub(super) fn step<F: Frame>(&mut self, clock: Clock, o: &mut NodeOut<F>) {
        use DriveState as S;
        let before = self.sm.state;
        let cw = self.od.controlword();
        if self.comm_lost.is_some() && before == S::SwitchOnDisabled && self.fault_cause.is_none() {
            self.sm.previous = cw; // commands refused until the heartbeat returns
            return;
        }
        let finished = self.power == Power::Off;
        let events = DriveEvents {
            fault: self.fault_cause.is_some(),
            initialised: true,
            fault_reaction_done: before == S::FaultReactionActive && clock.cycle > self.entered.cycle && finished,
            quick_stop_done: before == S::QuickStopActive
                && clock.now_ns >= self.entered.now_ns.saturating_add(QUICK_STOP_MIN_NS)
                && finished,
        };
        let after = self.sm.step(cw, events);
        if before == S::OperationEnabled && matches!(after, S::SwitchedOn | S::ReadyToSwitchOn) {
            let (index, cause) = if after == S::SwitchedOn {
                (obj::DISABLE_OPERATION_OPTION, StopCause::DisableOperation)
            } else {
                (obj::SHUTDOWN_OPTION, StopCause::Shutdown)
            };
            let reaction = StopReaction::of_disable_code(self.code(index));
            if reaction != StopReaction::Coast && !finished {
                // Slow down first; the transition completes once stopped and braked.
                if self.deferred != Some(after) {
                    self.deferred = Some(after);
                    self.react(cause, reaction, true, o);
                }
                self.sm.state = before;
                return;
            }
        }
        if before == S::OperationEnabled && after == S::OperationEnabled && self.deferred.take().is_some() {
            self.power = Power::Follow; // enabled again before the slow-down ended
            self.brake_command(true, o);
        }
        if after != before {
            self.after_transition(before, after, clock, o);
        }
    }

    pub(super) fn after_transition<F: Frame>(
        &mut self,
        before: DriveState,
        after: DriveState,
        clock: Clock,
        o: &mut NodeOut<F>,
    ) {
        use DriveState as S;
        self.entered = clock;
        self.deferred = None;
        if after == S::Fault {
            self.fault_cause = None; // the reaction is done; a fault reset may follow
        }
        self.od.set_statusword(Statusword::typical(after));
        o.ev.push(EventKind::DriveState { from: before, to: after });
        let cause = self.cause.take();
        match after {
            S::OperationEnabled => {
                self.power = Power::Follow;
                let cst = self.cst(); // no torque, brake kept applied, in any other mode
                self.brake_command(cst, o);
            }
            S::QuickStopActive if before == S::OperationEnabled => {
                let code = self.code(obj::QUICK_STOP_OPTION);
                let stay = QuickStopOption::from_code(code as i16) == QuickStopOption::StayInQuickStop;
                self.react(cause.unwrap_or(StopCause::QuickStop), StopReaction::of_quick_stop_code(code), !stay, o);
            }
            S::FaultReactionActive => {
                let r = StopReaction::of_fault_code(self.code(obj::FAULT_REACTION_OPTION));
                self.react(cause.unwrap_or(StopCause::Fault), r, true, o);
            }
            S::QuickStopActive => {}
            _ => {
                let c = match after {
                    S::ReadyToSwitchOn => StopCause::Shutdown,
                    S::SwitchedOn => StopCause::DisableOperation,
                    S::Fault => StopCause::Fault,
                    _ => StopCause::DisableVoltage,
                };
                self.react(cause.unwrap_or(c), StopReaction::Coast, true, o);
            }
        }
        if !self.torque_enabled() {
            self.torque_cmd = 0.0;
        }
        if before == S::Fault && after == S::SwitchOnDisabled {
            let (reg, code) = if self.comm_lost.is_some() {
                (REG_GENERIC | REG_COMMUNICATION, Emcy::HEARTBEAT)
            } else {
                (0, Emcy::ERROR_RESET)
            };
            self.set_error(reg, code);
            self.send_emcy(Emcy::ERROR_RESET, reg, o);
        }
    }

    /// Injects an EMCY fault: the EMCY frame, error register and 0x603F, then the fault
    /// reaction (fault reaction active now, fault once the 0x605E reaction ended; a fault reset
    /// is needed).
    pub(crate) fn inject_emcy<F: Frame>(&mut self, code: u16, clock: Clock, o: &mut NodeOut<F>) {
        if self.offline() {
            return;
        }
        self.fault_cause = Some(code);
        let reg = self.error_register() | error_register_bits(code);
        self.set_error(reg, code);
        self.send_emcy(code, reg, o);
        self.step(clock, o);
    }

    /// The running stop: its integral term, and its end (standstill, then brake applied and
    /// holding, then power off) for the reactions that end disabled.
    pub(super) fn run_stop<F: Frame>(&mut self, o: &mut NodeOut<F>) {
        let Power::Stop(mut s) = self.power else {
            return;
        };
        let limit = self.torque_limit();
        s.integrate(self.joint.q, self.now_ns, self.period_ns as f64 * 1e-9, self.gains, limit);
        self.power = Power::Stop(s);
        let standing = !s.needs_standstill() || self.joint.qd.abs() < STOPPED_VELOCITY;
        if s.then_disable && s.ramp_done(self.now_ns) && standing {
            self.brake_command(false, o);
            if self.brake.applied_and_holding() {
                self.power = Power::Off;
            }
        }
    }
}
