//! One simulated CiA 402 servo drive in cyclic synchronous torque mode (CST).
//!
//! * **NMT** (CiA 301): boot-up frame (heartbeat state 0x00) at start and after a reset, then
//!   pre-operational; start / stop / enter pre-operational / reset node / reset communication.
//!   SDOs are served in pre-operational and operational, PDOs only in operational. EMCYs are
//!   sent in pre-operational and operational (one raised during boot-up goes out right after the
//!   boot-up frame; in stopped they are not sent).
//! * **SDO server**: the object dictionary of [`ObjectDictionary::cia402_drive`] plus 0x603F
//!   error code. Writes with side effects: 0x6040 controlword (the state machine steps at once),
//!   0x6060 modes of operation (0x6061 display echoes it, also at every SYNC), 0x605A quick stop
//!   option, 0x1017 producer heartbeat time (timer restarts), 0x1016:1 consumer heartbeat
//!   (monitoring restarts, a lost-heartbeat condition clears), 0x6076 rated torque (the unit
//!   of the per-mille torques), 0x6072 max torque (clamps the target torque).
//! * **SYNC cycle** (synchronous PDOs, transmission type 1): a received RPDO1 only updates
//!   0x6040/0x6071; at the next SYNC the state machine steps with that controlword, the target
//!   torque is latched and applied over the following period (the one-cycle latency of a CST
//!   drive), and TPDO1 (statusword, torque actual) and TPDO2 (position, velocity actual) report
//!   the state sampled at that SYNC.
//! * **Power state machine**: [`DriveStateMachine`] (fault reset on the rising edge of bit 7).
//!   The fault reaction lasts one cycle (fault reaction active is reported in one TPDO1); a quick
//!   stop ends (with quick stop option 0–4, the default 2) when the joint has stopped
//!   (|q̇| < [`STOPPED_VELOCITY`]) and at least [`QUICK_STOP_MIN_NS`] have passed.
//! * **Torque and brake**: torque is produced only in operation enabled with mode 10 (CST);
//!   in every other state or mode the holding brake is applied.
//! * **Heartbeats**: producer every 0x1017 ms; consumer 0x1016:1 = `node << 16 | ms`, monitoring
//!   from the first heartbeat received. When it stops for longer than `ms`: EMCY 0x8130, error
//!   register bit 4, and a quick stop (operation enabled → quick stop active; ready to switch on
//!   / switched on → switch on disabled). Until the heartbeat returns the drive refuses to leave
//!   switch on disabled; when it returns: EMCY 0x0000. Leaving NMT operational while enabled
//!   causes the same quick stop (without EMCY).
//!
//! Time is simulated time ([`Clock`]); nothing here reads a clock. The node never panics on
//! any frame: frames that do not decode are ignored.

use embedded_can::Frame;

use crate::clock::{Clock, NS_PER_MS};
use crate::event::EventKind;
use crate::node::{JointSample, NodeOut};
use rmc_can::cia402::drive_dictionary::{Access, DataType};
use rmc_can::cia402::{
    objects as obj, sdo, Cia402Scaling, Controlword, DriveEvents, DriveState, DriveStateMachine, Emcy, Heartbeat,
    ModeOfOperation, NmtCommand, NodeState, ObjectDictionary, QuickStopOption, Rpdo1, SdoRequest, SdoResponse,
    Statusword,
};
use rmc_can::CodecError;

/// Shortest quick stop, ns of simulated time (the brake's engagement time): 10 ms.
pub const QUICK_STOP_MIN_NS: u64 = 10 * NS_PER_MS;
/// A joint slower than this has stopped (ends a quick stop), rad/s.
pub const STOPPED_VELOCITY: f64 = 0.01;

/// Error register bit 4: communication error.
const REG_COMMUNICATION: u8 = 0x10;
/// Error register bit 0: generic error.
const REG_GENERIC: u8 = 0x01;

/// Error register (0x1001) bits for an EMCY error code: bit 0 always, plus current (0x2xxx →
/// bit 1), voltage (0x3xxx → 2), temperature (0x4xxx → 3), communication (0x8xxx → 4), device
/// profile (0x6xxx → 5), manufacturer (0xFFxx → 7).
#[must_use]
pub fn error_register_bits(code: u16) -> u8 {
    let class = match code >> 12 {
        0x2 => 0x02,
        0x3 => 0x04,
        0x4 => 0x08,
        0x8 => REG_COMMUNICATION,
        0x6 => 0x20,
        0xF if code >= 0xFF00 => 0x80,
        _ => 0,
    };
    REG_GENERIC | class
}

fn dictionary(node_id: u8, scaling: &Cia402Scaling) -> ObjectDictionary {
    let mut od = ObjectDictionary::cia402_drive(node_id, scaling);
    od.add(obj::ERROR_CODE, 0, "error code", DataType::U16, Access::ReadOnly, 0);
    od
}

/// The drive.
#[derive(Debug, Clone)]
pub(crate) struct Cia402Node {
    pub(crate) node_id: u8,
    base: Cia402Scaling,
    od: ObjectDictionary,
    nmt: NodeState,
    sm: DriveStateMachine,
    entered: Clock,
    fault_cause: Option<u16>,
    emcy_pending: Option<u16>,
    comm_lost: bool,
    hb_elapsed_ns: u64,
    consumer_last_ns: Option<u64>,
    torque_cmd: f64,
    qd: f64,
}

impl Cia402Node {
    /// A drive that has just powered on (NMT boot-up; its state machine initialised to switch
    /// on disabled). Call [`Cia402Node::boot`] to send the boot-up frame.
    pub(crate) fn new(node_id: u8, base: Cia402Scaling) -> Self {
        let mut n = Self {
            node_id,
            base,
            od: dictionary(node_id, &base),
            nmt: NodeState::BootUp,
            sm: DriveStateMachine::default(),
            entered: Clock::default(),
            fault_cause: None,
            emcy_pending: None,
            comm_lost: false,
            hb_elapsed_ns: 0,
            consumer_last_ns: None,
            torque_cmd: 0.0,
            qd: 0.0,
        };
        n.init_state_machine();
        n
    }

    fn init_state_machine(&mut self) {
        self.sm = DriveStateMachine::default();
        let init = DriveEvents { initialised: true, ..DriveEvents::default() };
        self.sm.step(Controlword(0), init);
        self.od.set_statusword(Statusword::typical(self.sm.state));
    }

    /// NMT state.
    pub(crate) fn nmt(&self) -> NodeState {
        self.nmt
    }

    /// CiA 402 state.
    pub(crate) fn state(&self) -> DriveState {
        self.sm.state
    }

    /// The object dictionary.
    pub(crate) fn od(&self) -> &ObjectDictionary {
        &self.od
    }

    /// Whether the master's heartbeat is currently lost.
    pub(crate) fn heartbeat_lost(&self) -> bool {
        self.comm_lost
    }

    /// The scaling with the current rated torque (0x6076).
    fn scaling(&self) -> Cia402Scaling {
        let mut s = self.base;
        if let Some(r) = self.od.get(obj::RATED_TORQUE, 0) {
            s.rated_torque_mnm = u32::try_from(r).unwrap_or(s.rated_torque_mnm).max(1);
        }
        s
    }

    fn error_register(&self) -> u8 {
        self.od.get(obj::ERROR_REGISTER, 0).unwrap_or(0) as u8
    }

    fn set_error(&mut self, register: u8, code: u16) {
        self.od.set(obj::ERROR_REGISTER, 0, i64::from(register));
        self.od.set(obj::ERROR_CODE, 0, i64::from(code));
    }

    fn cst(&self) -> bool {
        self.od.mode_of_operation().ok() == Some(ModeOfOperation::CyclicSyncTorque)
    }

    /// Whether the power stage produces the commanded torque (operation enabled in CST).
    pub(crate) fn torque_enabled(&self) -> bool {
        self.sm.state == DriveState::OperationEnabled && self.cst()
    }

    /// Whether the holding brake is applied.
    pub(crate) fn braked(&self) -> bool {
        !self.torque_enabled()
    }

    /// The latched motor torque, joint side, N·m.
    pub(crate) fn torque_command(&self) -> f64 {
        self.torque_cmd
    }

    fn consumer(&self) -> (u8, u16) {
        let v = self.od.get(obj::CONSUMER_HEARTBEAT, 1).unwrap_or(0);
        u32::try_from(v).ok().and_then(|v| sdo::parse_heartbeat_consumer_entry(v).ok()).unwrap_or((0, 0))
    }

    fn echo_mode(&mut self) {
        let m = self.od.get(obj::MODES_OF_OPERATION, 0).unwrap_or(0);
        self.od.set(obj::MODES_OF_OPERATION_DISPLAY, 0, m);
    }

    fn send_emcy<F: Frame>(&mut self, code: u16, register: u8, o: &mut NodeOut<F>) {
        match self.nmt {
            NodeState::PreOperational | NodeState::Operational => {
                o.send(
                    Emcy { node_id: self.node_id, error_code: code, error_register: register, vendor: [0; 5] }.encode(),
                );
                o.ev.push(EventKind::EmcySent { code, register });
            }
            NodeState::BootUp => self.emcy_pending = Some(code),
            NodeState::Stopped => {}
        }
    }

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

    fn set_nmt<F: Frame>(&mut self, to: NodeState, clock: Clock, o: &mut NodeOut<F>) {
        let from = self.nmt;
        if from == to {
            return;
        }
        self.nmt = to;
        o.ev.push(EventKind::Nmt { from, to });
        if from == NodeState::Operational {
            self.quick_stop_reaction(clock, o);
        }
    }

    /// Handles an NMT command addressed to this node.
    pub(crate) fn on_nmt<F: Frame>(&mut self, cmd: NmtCommand, clock: Clock, o: &mut NodeOut<F>) {
        match cmd {
            NmtCommand::Start => self.set_nmt(NodeState::Operational, clock, o),
            NmtCommand::Stop => self.set_nmt(NodeState::Stopped, clock, o),
            NmtCommand::EnterPreOperational => self.set_nmt(NodeState::PreOperational, clock, o),
            NmtCommand::ResetNode => {
                let before = self.sm.state;
                self.reset_application();
                self.log_state(before, o);
                self.boot(o);
            }
            NmtCommand::ResetCommunication => {
                if self.nmt == NodeState::Operational {
                    self.quick_stop_reaction(clock, o);
                }
                self.reset_communication();
                self.boot(o);
            }
        }
    }

    fn log_state<F: Frame>(&self, before: DriveState, o: &mut NodeOut<F>) {
        if before != self.sm.state {
            o.ev.push(EventKind::DriveState { from: before, to: self.sm.state });
        }
    }

    /// Application reset (NMT reset node, reboot): a fresh dictionary (the feedback values
    /// kept: the encoder does not forget), state machine, errors, timers; NMT boot-up.
    fn reset_application(&mut self) {
        let keep = [obj::POSITION_ACTUAL, obj::VELOCITY_ACTUAL, obj::TORQUE_ACTUAL]
            .map(|i| (i, self.od.get(i, 0).unwrap_or(0)));
        self.od = dictionary(self.node_id, &self.base);
        for (i, v) in keep {
            self.od.set(i, 0, v);
        }
        self.init_state_machine();
        self.fault_cause = None;
        self.emcy_pending = None;
        self.comm_lost = false;
        self.hb_elapsed_ns = 0;
        self.consumer_last_ns = None;
        self.torque_cmd = 0.0;
        self.nmt = NodeState::BootUp;
    }

    /// Communication reset: heartbeat objects back to 0, NMT boot-up.
    fn reset_communication(&mut self) {
        self.od.set(obj::CONSUMER_HEARTBEAT, 1, 0);
        self.od.set(obj::PRODUCER_HEARTBEAT, 0, 0);
        self.consumer_last_ns = None;
        if self.comm_lost {
            self.comm_lost = false;
            let reg = self.error_register() & !REG_COMMUNICATION;
            let reg = if reg & !REG_GENERIC == 0 && self.sm.state != DriveState::Fault { 0 } else { reg };
            self.od.set(obj::ERROR_REGISTER, 0, i64::from(reg));
        }
        self.hb_elapsed_ns = 0;
        self.nmt = NodeState::BootUp;
    }

    /// The reboot fault: application reset, boot-up frame, pre-operational.
    pub(crate) fn reboot<F: Frame>(&mut self, o: &mut NodeOut<F>) {
        let before = self.sm.state;
        self.reset_application();
        o.ev.push(EventKind::Rebooted);
        self.log_state(before, o);
        self.boot(o);
    }

    fn force_state<F: Frame>(&mut self, to: DriveState, clock: Clock, o: &mut NodeOut<F>) {
        let before = self.sm.state;
        if before != to {
            self.sm.state = to;
            self.after_transition(before, to, clock, o);
        }
    }

    /// Reaction to a communication loss: a quick stop from operation enabled, disable voltage
    /// from ready to switch on / switched on.
    fn quick_stop_reaction<F: Frame>(&mut self, clock: Clock, o: &mut NodeOut<F>) {
        let to = match self.sm.state {
            DriveState::OperationEnabled => DriveState::QuickStopActive,
            DriveState::ReadyToSwitchOn | DriveState::SwitchedOn => DriveState::SwitchOnDisabled,
            s => s,
        };
        self.force_state(to, clock, o);
        self.torque_cmd = 0.0;
    }

    /// One step of the power state machine with the controlword in 0x6040.
    fn step<F: Frame>(&mut self, clock: Clock, o: &mut NodeOut<F>) {
        let before = self.sm.state;
        let cw = self.od.controlword();
        if self.comm_lost && before == DriveState::SwitchOnDisabled && self.fault_cause.is_none() {
            self.sm.previous = cw; // commands refused until the heartbeat returns
            return;
        }
        let events = DriveEvents {
            fault: self.fault_cause.is_some(),
            initialised: true,
            fault_reaction_done: before == DriveState::FaultReactionActive && clock.cycle > self.entered.cycle,
            quick_stop_done: before == DriveState::QuickStopActive
                && clock.now_ns >= self.entered.now_ns.saturating_add(QUICK_STOP_MIN_NS)
                && self.qd.abs() < STOPPED_VELOCITY,
        };
        let after = self.sm.step(cw, events);
        if after != before {
            self.after_transition(before, after, clock, o);
        }
    }

    fn after_transition<F: Frame>(&mut self, before: DriveState, after: DriveState, clock: Clock, o: &mut NodeOut<F>) {
        self.entered = clock;
        if after == DriveState::Fault {
            self.fault_cause = None; // the reaction is done; a fault reset may follow
        }
        self.od.set_statusword(Statusword::typical(after));
        if !self.torque_enabled() {
            self.torque_cmd = 0.0;
        }
        o.ev.push(EventKind::DriveState { from: before, to: after });
        if before == DriveState::Fault && after == DriveState::SwitchOnDisabled {
            let (reg, code) = if self.comm_lost {
                (REG_GENERIC | REG_COMMUNICATION, Emcy::HEARTBEAT)
            } else {
                (0, Emcy::ERROR_RESET)
            };
            self.set_error(reg, code);
            self.send_emcy(Emcy::ERROR_RESET, reg, o);
        }
    }

    /// Injects an EMCY fault: the EMCY frame, error register and 0x603F, then the fault
    /// reaction (fault reaction active now, fault one cycle later; a fault reset is needed).
    pub(crate) fn inject_emcy<F: Frame>(&mut self, code: u16, clock: Clock, o: &mut NodeOut<F>) {
        self.fault_cause = Some(code);
        let reg = self.error_register() | error_register_bits(code);
        self.set_error(reg, code);
        self.send_emcy(code, reg, o);
        self.step(clock, o);
    }

    /// Stores the sampled joint state into 0x6064 / 0x606C / 0x6077 (unless `frozen`).
    pub(crate) fn update_feedback(&mut self, sample: JointSample, frozen: bool) {
        self.qd = sample.qd;
        if frozen {
            return;
        }
        let s = self.scaling();
        let counts =
            s.rad_to_counts(sample.q).unwrap_or(if sample.q * s.direction.sign() > 0.0 { i32::MAX } else { i32::MIN });
        let v = s.rad_s_to_velocity_counts(sample.qd).unwrap_or(if sample.qd * s.direction.sign() > 0.0 {
            i32::MAX
        } else {
            i32::MIN
        });
        let t = s.torque_to_permille(sample.tau).unwrap_or(0);
        self.od.set(obj::POSITION_ACTUAL, 0, i64::from(counts));
        self.od.set(obj::VELOCITY_ACTUAL, 0, i64::from(v));
        self.od.set(obj::TORQUE_ACTUAL, 0, i64::from(t));
    }

    fn latch_torque(&mut self) {
        self.torque_cmd = if self.torque_enabled() {
            let max = self.od.get(obj::MAX_TORQUE, 0).unwrap_or(0);
            let pm = i64::from(self.od.target_torque()).clamp(-max, max) as i16;
            let s = self.scaling();
            s.permille_to_torque(pm).clamp(-s.max_torque_nm, s.max_torque_nm)
        } else {
            0.0
        };
    }

    /// A SYNC on this node's bus: state machine step, torque latch, TPDO1 + TPDO2 (in
    /// operational).
    pub(crate) fn on_sync<F: Frame>(&mut self, clock: Clock, o: &mut NodeOut<F>) {
        self.step(clock, o);
        self.latch_torque();
        self.echo_mode();
        if self.nmt.pdo_active() {
            o.feedback(self.od.tpdo1().encode(self.node_id));
            o.feedback(self.od.tpdo2().encode(self.node_id));
        }
    }

    /// An RPDO1 frame for this node (applied at the next SYNC).
    pub(crate) fn on_rpdo<F: Frame>(&mut self, frame: &F) {
        if !self.nmt.pdo_active() {
            return;
        }
        if let Ok(p) = Rpdo1::decode(self.node_id, frame) {
            self.od.apply_rpdo1(&p);
        }
    }

    /// An SDO request frame for this node.
    pub(crate) fn on_sdo<F: Frame>(&mut self, frame: &F, clock: Clock, o: &mut NodeOut<F>) {
        if !self.nmt.sdo_active() {
            return;
        }
        match SdoRequest::decode(self.node_id, frame) {
            Ok(req) => {
                if let Some(resp) = self.od.handle(&req) {
                    let written = matches!(resp, SdoResponse::WriteAck { .. });
                    o.send(resp.encode(self.node_id));
                    if written {
                        self.after_write(req.address().index, req.address().subindex, clock, o);
                    }
                }
            }
            Err(CodecError::UnknownCommand { .. }) => {
                if let Ok(Some(f)) = self.od.serve(self.node_id, frame) {
                    o.send(Ok(f));
                }
            }
            Err(_) => {}
        }
    }

    fn after_write<F: Frame>(&mut self, index: u16, sub: u8, clock: Clock, o: &mut NodeOut<F>) {
        match (index, sub) {
            (obj::CONTROLWORD, 0) => self.step(clock, o),
            (obj::MODES_OF_OPERATION, 0) => {
                self.echo_mode();
                if !self.torque_enabled() {
                    self.torque_cmd = 0.0;
                }
            }
            (obj::QUICK_STOP_OPTION, 0) => {
                let code = self.od.get(obj::QUICK_STOP_OPTION, 0).unwrap_or(2) as i16;
                self.sm.quick_stop = QuickStopOption::from_code(code);
            }
            (obj::PRODUCER_HEARTBEAT, 0) => self.hb_elapsed_ns = 0,
            (obj::CONSUMER_HEARTBEAT, 1) => {
                self.consumer_last_ns = None;
                if self.comm_lost {
                    self.comm_restored(o);
                }
            }
            _ => {}
        }
    }

    fn comm_restored<F: Frame>(&mut self, o: &mut NodeOut<F>) {
        self.comm_lost = false;
        let mut reg = self.error_register() & !REG_COMMUNICATION;
        if reg & !REG_GENERIC == 0 && self.sm.state != DriveState::Fault {
            reg = 0;
        }
        let code = if reg == 0 { Emcy::ERROR_RESET } else { self.od.get(obj::ERROR_CODE, 0).unwrap_or(0) as u16 };
        self.set_error(reg, code);
        let (master, _) = self.consumer();
        o.ev.push(EventKind::HeartbeatResumed { master });
        self.send_emcy(Emcy::ERROR_RESET, reg, o);
    }

    /// A heartbeat (or boot-up) of node `from` on this node's bus.
    pub(crate) fn on_heartbeat<F: Frame>(&mut self, from: u8, clock: Clock, o: &mut NodeOut<F>) {
        let (node, ms) = self.consumer();
        if ms == 0 || node != from {
            return;
        }
        self.consumer_last_ns = Some(clock.now_ns);
        if self.comm_lost {
            self.comm_restored(o);
        }
    }

    fn produce_heartbeat<F: Frame>(&mut self, elapsed_ns: u64, o: &mut NodeOut<F>) {
        let ms = self.od.heartbeat_producer_ms();
        if ms == 0 {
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

    /// One control cycle of `period_ns` passed: heartbeat producer and consumer.
    pub(crate) fn on_cycle<F: Frame>(&mut self, clock: Clock, period_ns: u64, o: &mut NodeOut<F>) {
        self.produce_heartbeat(period_ns, o);
        let (master, ms) = self.consumer();
        if ms == 0 || self.comm_lost {
            return;
        }
        let Some(last) = self.consumer_last_ns else {
            return;
        };
        if clock.now_ns.saturating_sub(last) > u64::from(ms) * NS_PER_MS {
            self.comm_lost = true;
            let reg = self.error_register() | REG_GENERIC | REG_COMMUNICATION;
            self.set_error(reg, Emcy::HEARTBEAT);
            o.ev.push(EventKind::HeartbeatLost { master, timeout_ms: ms });
            self.send_emcy(Emcy::HEARTBEAT, reg, o);
            self.quick_stop_reaction(clock, o);
        }
    }

    /// Wall-clock time passed without control cycles: only the heartbeat producer runs.
    pub(crate) fn on_idle<F: Frame>(&mut self, elapsed_ns: u64, o: &mut NodeOut<F>) {
        self.produce_heartbeat(elapsed_ns, o);
    }
}
