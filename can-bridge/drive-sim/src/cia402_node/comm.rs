//! The drive's communication side (CiA 301): boot-up, NMT commands and resets, the reboot
//! fault, heartbeat producer and consumers with the communication-error reactions (0x6007,
//! 0x1029:1), and the per-cycle timers.

use embedded_can::Frame;

use super::{Cia402Node, ENTRIES, REG_COMMUNICATION, REG_GENERIC};
use crate::cia402_od::{self as cod, CONSUMER_ENTRIES};
use crate::clock::{Clock, NS_PER_MS};
use crate::event::EventKind;
use crate::node::NodeOut;
use crate::stop::{StopCause, StopReaction};
use rmc_can::cia402::{objects as obj, DriveState, Emcy, Heartbeat, NmtCommand, NodeState};

impl Cia402Node {
    /// Sends the boot-up frame and enters pre-operational.
    pub(crate) fn boot<F: Frame>(&mut self, o: &mut NodeOut<F>) {
        o.send(Heartbeat { node_id: self.node_id, state: NodeState::BootUp }.encode());
        self.nmt = NodeState::BootUp.after_boot();
        self.hb_elapsed_ns = 0;
        o.ev.push(EventKind::BootUp);
        if let Some(code) = self.emcy_pending.take() {
            let reg = self.error_register();
            self.send_emcy(code, reg, o);
        }
    }

    /// Enters NMT state `to`; leaving operational runs the abort connection reaction if `react`.
    pub(super) fn set_nmt<F: Frame>(&mut self, to: NodeState, react: bool, clock: Clock, o: &mut NodeOut<F>) {
        let from = self.nmt;
        if from == to {
            return;
        }
        self.nmt = to;
        o.ev.push(EventKind::Nmt { from, to });
        if to == NodeState::Operational {
            self.syncs = 0;
        }
        if from == NodeState::Operational && react {
            self.connection_abort(clock, o);
        }
    }

    /// Handles an NMT command addressed to this node.
    pub(crate) fn on_nmt<F: Frame>(&mut self, cmd: NmtCommand, clock: Clock, o: &mut NodeOut<F>) {
        if self.offline() {
            return;
        }
        match cmd {
            NmtCommand::Start => self.set_nmt(NodeState::Operational, true, clock, o),
            NmtCommand::Stop => self.set_nmt(NodeState::Stopped, true, clock, o),
            NmtCommand::EnterPreOperational => self.set_nmt(NodeState::PreOperational, true, clock, o),
            NmtCommand::ResetNode => {
                self.reset_application(o);
                self.boot(o);
            }
            NmtCommand::ResetCommunication => {
                if self.nmt == NodeState::Operational {
                    self.connection_abort(clock, o);
                }
                self.reset_communication();
                self.boot(o);
            }
        }
    }

    /// Application reset (NMT reset node, reboot): the power stage off (brake applied), a fresh
    /// dictionary (the feedback values kept: the encoder does not forget), state machine,
    /// errors, timers; NMT boot-up.
    pub(super) fn reset_application<F: Frame>(&mut self, o: &mut NodeOut<F>) {
        self.react(StopCause::PowerLoss, StopReaction::Coast, true, o);
        let before = self.sm.state;
        let keep = [obj::POSITION_ACTUAL, obj::VELOCITY_ACTUAL, obj::TORQUE_ACTUAL]
            .map(|i| (i, self.od.get(i, 0).unwrap_or(0)));
        self.od = cod::dictionary(self.node_id, &self.base);
        for (i, v) in keep {
            self.od.set(i, 0, v);
        }
        self.init_state_machine();
        if before != self.sm.state {
            o.ev.push(EventKind::DriveState { from: before, to: self.sm.state });
        }
        self.fault_cause = None;
        self.emcy_pending = None;
        self.comm_lost = None;
        self.hb_elapsed_ns = 0;
        self.consumer_last_ns = [None; ENTRIES];
        self.torque_cmd = 0.0;
        self.deferred = None;
        self.nmt = NodeState::BootUp;
    }

    /// Communication reset: the communication objects (0x1000–0x1FFF but 0x1001) back to their
    /// power-on values, NMT boot-up.
    pub(super) fn reset_communication(&mut self) {
        let fresh = cod::dictionary(self.node_id, &self.base);
        for e in fresh.entries() {
            let i = e.address.index;
            if (0x1000..=0x1FFF).contains(&i) && i != obj::ERROR_REGISTER {
                self.od.set(i, e.address.subindex, e.value);
            }
        }
        self.consumer_last_ns = [None; ENTRIES];
        if self.comm_lost.take().is_some() {
            let reg = self.error_register() & !REG_COMMUNICATION;
            let reg = if reg & !REG_GENERIC == 0 && self.sm.state != DriveState::Fault { 0 } else { reg };
            self.od.set(obj::ERROR_REGISTER, 0, i64::from(reg));
        }
        self.hb_elapsed_ns = 0;
        self.nmt = NodeState::BootUp;
    }

    /// The reboot fault: application reset, silent for `offline_ns`, then the boot-up frame and
    /// pre-operational.
    pub(crate) fn reboot<F: Frame>(&mut self, offline_ns: u64, clock: Clock, o: &mut NodeOut<F>) {
        self.now_ns = clock.now_ns;
        self.reset_application(o);
        o.ev.push(EventKind::Rebooted { offline_ms: offline_ns / NS_PER_MS });
        if offline_ns == 0 {
            self.boot(o);
        } else {
            self.offline_until_ns = Some(clock.now_ns.saturating_add(offline_ns));
        }
    }

    pub(super) fn comm_restored<F: Frame>(&mut self, sub: u8, o: &mut NodeOut<F>) {
        self.comm_lost = None;
        let mut reg = self.error_register() & !REG_COMMUNICATION;
        if reg & !REG_GENERIC == 0 && self.sm.state != DriveState::Fault {
            reg = 0;
        }
        let code = if reg == 0 { Emcy::ERROR_RESET } else { self.od.get(obj::ERROR_CODE, 0).unwrap_or(0) as u16 };
        self.set_error(reg, code);
        let (master, _) = self.consumer(sub);
        o.ev.push(EventKind::HeartbeatResumed { master });
        self.send_emcy(Emcy::ERROR_RESET, reg, o);
    }

    /// A heartbeat (or boot-up) of node `from` on this node's bus.
    pub(crate) fn on_heartbeat<F: Frame>(&mut self, from: u8, clock: Clock, o: &mut NodeOut<F>) {
        if self.offline() {
            return;
        }
        for sub in 1..=CONSUMER_ENTRIES {
            let (node, ms) = self.consumer(sub);
            if ms == 0 || node != from {
                continue;
            }
            self.consumer_last_ns[usize::from(sub - 1)] = Some(self.consumer_now_ns(clock));
            if self.comm_lost == Some(sub) {
                self.comm_restored(sub, o);
            }
        }
    }

    pub(super) fn produce_heartbeat<F: Frame>(&mut self, elapsed_ns: u64, o: &mut NodeOut<F>) {
        let ms = self.od.heartbeat_producer_ms();
        if ms == 0 || self.offline() {
            self.hb_elapsed_ns = 0;
            return;
        }
        let period = u64::from(ms) * NS_PER_MS;
        self.hb_elapsed_ns = self.hb_elapsed_ns.saturating_add(elapsed_ns);
        if self.hb_elapsed_ns >= period {
            o.send(Heartbeat { node_id: self.node_id, state: self.nmt }.encode());
            self.hb_elapsed_ns -= period;
            if self.hb_elapsed_ns >= period {
                self.hb_elapsed_ns = 0;
            }
        }
    }

    /// One control cycle of `period_ns` passed: brake, stop controller, reboot, heartbeat
    /// producer and consumers.
    pub(crate) fn on_cycle<F: Frame>(&mut self, clock: Clock, period_ns: u64, o: &mut NodeOut<F>) {
        self.now_ns = clock.now_ns;
        self.period_ns = period_ns.max(1);
        if let Some(engaged) = self.brake.update(clock.now_ns) {
            o.ev.push(EventKind::Brake { engaged });
        }
        if let Some(until) = self.offline_until_ns {
            if clock.now_ns < until {
                return;
            }
            self.offline_until_ns = None;
            self.boot(o);
        }
        self.run_stop(o);
        self.produce_heartbeat(period_ns, o);
        self.check_consumers(clock, o);
    }

    /// The consumer clock at simulated time `clock`: simulated time plus the idle wall-clock
    /// time so far, ns (monotonic, a real drive's own clock).
    pub(super) fn consumer_now_ns(&self, clock: Clock) -> u64 {
        clock.now_ns.saturating_add(self.idle_ns)
    }

    /// The heartbeat consumers: an entry whose node's heartbeat is older than its time on the
    /// consumer clock → EMCY 0x8130 and the 0x6007 / 0x1029:1 reactions (one entry at a time,
    /// until its heartbeat returns).
    fn check_consumers<F: Frame>(&mut self, clock: Clock, o: &mut NodeOut<F>) {
        if self.comm_lost.is_some() {
            return;
        }
        let now = self.consumer_now_ns(clock);
        for sub in 1..=CONSUMER_ENTRIES {
            let (master, ms) = self.consumer(sub);
            let Some(last) = self.consumer_last_ns[usize::from(sub - 1)] else {
                continue;
            };
            if ms == 0 || now.saturating_sub(last) <= u64::from(ms) * NS_PER_MS {
                continue;
            }
            self.comm_lost = Some(sub);
            let reg = self.error_register() | REG_GENERIC | REG_COMMUNICATION;
            self.set_error(reg, Emcy::HEARTBEAT);
            o.ev.push(EventKind::HeartbeatLost { master, timeout_ms: ms });
            self.send_emcy(Emcy::HEARTBEAT, reg, o);
            self.connection_abort(clock, o);
            match self.od.get(obj::ERROR_BEHAVIOUR, 1).unwrap_or(1) {
                0 if self.nmt == NodeState::Operational => self.set_nmt(NodeState::PreOperational, false, clock, o),
                2 => self.set_nmt(NodeState::Stopped, false, clock, o),
                _ => {}
            }
            return;
        }
    }

    /// Wall-clock time `elapsed_ns` passed without control cycles (simulated time stays at
    /// `clock`): the heartbeat producer and consumers run on it; nothing else does (the arm, the
    /// stop ramps and the brake wait for the next cycle). An off-line node does nothing.
    pub(crate) fn on_idle<F: Frame>(&mut self, elapsed_ns: u64, clock: Clock, o: &mut NodeOut<F>) {
        self.produce_heartbeat(elapsed_ns, o);
        if self.offline() {
            return;
        }
        self.idle_ns = self.idle_ns.saturating_add(elapsed_ns);
        self.check_consumers(clock, o);
    }
}
