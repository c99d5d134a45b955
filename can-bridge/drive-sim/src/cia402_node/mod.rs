//! One simulated CiA 402 servo drive in cyclic synchronous torque mode (CST).
//!
//! * **NMT** (CiA 301): boot-up frame (heartbeat state 0x00) at start and after a reset, then
//!   pre-operational; start / stop / enter pre-operational / reset node / reset communication.
//!   SDOs are served in pre-operational and operational, PDOs only in operational. EMCYs are
//!   sent in pre-operational and operational (one raised during boot-up goes out right after the
//!   boot-up frame; in stopped they are not sent). Reset node restores every object; reset
//!   communication the communication objects 0x1000–0x1FFF (but the error register). A reboot
//!   (fault) resets the node and keeps it silent — deaf and mute — for its offline time first.
//! * **SDO server**: the dictionary and write rules of [`crate::cia402_od`] (every writable
//!   object declares its range; PDO re-mapping by the CiA 301 procedure). Writes with side
//!   effects: 0x6040 controlword (the state machine steps at once), 0x6060 (0x6061 echoes it,
//!   also at every SYNC), 0x605A (quick stop behaviour), 0x1017 (timer restarts), 0x1016:n
//!   (that entry's monitoring restarts, a lost-heartbeat condition of it clears), 0x6076 (the
//!   unit of the per-mille torques), 0x6072 (clamps the target torque).
//! * **SYNC cycle**: a received RPDO only updates its mapped objects; at the next SYNC the
//!   state machine steps with the controlword, the target torque is latched and applied over
//!   the following period (the one-cycle latency of a CST drive), and TPDO1/TPDO2 (every n-th
//!   SYNC per their transmission type, with their COB-IDs and mappings) report the state sampled
//!   at that SYNC.
//! * **Power state machine**: [`DriveStateMachine`] (fault reset on the rising edge of bit 7),
//!   with the stop reactions of [`crate::stop`]: 0x605A in quick stop active, 0x605E in fault
//!   reaction active, 0x605C / 0x605B on disable operation / shutdown from operation enabled
//!   (with code 1 the transition completes once the ramp stopped the joint and the brake holds;
//!   the statusword says operation enabled until then), coast on disable voltage. Quick stop
//!   active ends (0x605A 0–4) when the reaction finished and at least [`QUICK_STOP_MIN_NS`]
//!   passed; fault reaction active when it finished and at least one cycle passed.
//! * **Torque and brake**: the set-point torque is produced only in operation enabled with mode
//!   10 (CST); the brake is released [`SimOptions::brake_release_ms`](crate::SimOptions) after
//!   entering operation enabled and applied (holding after the engage delay) when the drive
//!   leaves it or ends a stop.
//! * **Heartbeats**: producer every 0x1017 ms; consumer 0x1016:n = `node << 16 | ms`, each entry
//!   monitoring from the first heartbeat of its node. When one stops for longer than its time:
//!   EMCY 0x8130, error register bit 4, then 0x6007 abort connection (0 nothing, 1 fault per
//!   0x605E, 2 disable voltage: coast, 3 quick stop per 0x605A; ready to switch on / switched
//!   on → switch on disabled) and 0x1029:1 error behaviour (0 NMT pre-operational, 1 no
//!   change, 2 NMT stopped). Until the heartbeat returns the drive refuses to leave switch on
//!   disabled; when it returns: EMCY 0x0000. Leaving NMT operational while enabled or in quick
//!   stop runs the same 0x6007 reaction (without EMCY).
//!
//! Time is simulated time ([`Clock`]); nothing here reads a clock. The one exception is the
//! heartbeat producer and consumer, which run as a real drive's do, on the drive's own clock:
//! simulated time plus the wall-clock time handed to `Cia402Node::on_idle` ([`DriveSim::idle`](crate::DriveSim::idle)) while no cycles run
//! (so the drive notices a dead master without anyone sending it SYNC). While cycles run the
//! consumer clock advances exactly with simulated time. The node never panics on
//! any frame: frames that do not decode are ignored (and counted by the simulator).

mod comm;
mod power;

use embedded_can::Frame;

use crate::arm::Actuation;
use crate::cia402_od::{self as cod, CONSUMER_ENTRIES, RPDO1, TPDO1, TPDO2};
use crate::clock::{Clock, NS_PER_MS};
use crate::event::EventKind;
use crate::node::{JointSample, NodeOut};
use crate::stop::{BrakeCtl, CstStop, RampStop, StopCause, StopGains};
use rmc_can::cia402::{
    objects as obj, sdo, Cia402Scaling, DriveEvents, DriveState, DriveStateMachine, Emcy, ModeOfOperation, NodeState,
    ObjectDictionary, QuickStopOption, SdoRequest, SdoResponse, Statusword,
};
use rmc_can::CodecError;

/// Shortest quick stop, ns of simulated time: 10 ms.
pub const QUICK_STOP_MIN_NS: u64 = 10 * NS_PER_MS;
/// A joint slower than this has stopped (ends a ramp stop), rad/s.
pub const STOPPED_VELOCITY: f64 = 0.01;

/// Error register bit 4: communication error.
const REG_COMMUNICATION: u8 = 0x10;
/// Error register bit 0: generic error.
const REG_GENERIC: u8 = 0x01;
const ENTRIES: usize = CONSUMER_ENTRIES as usize;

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

/// What the power stage does.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Power {
    /// Switched off: no torque.
    Off,
    /// Produces the latched set-point torque (operation enabled).
    Follow,
    /// Runs a ramp stop.
    Stop(RampStop),
}

/// Per-drive settings from the simulator options and the arm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct DriveParams {
    /// Brake release delay, ns.
    pub(crate) brake_release_ns: u64,
    /// Brake engage delay, ns.
    pub(crate) brake_engage_ns: u64,
    /// The joint inertia the drive's stop controller is tuned for, kg·m².
    pub(crate) inertia: f64,
    /// How a ramp stop is done.
    pub(crate) cst_stop: CstStop,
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
    /// The 0x1016 sub-index whose heartbeat is lost.
    comm_lost: Option<u8>,
    hb_elapsed_ns: u64,
    /// When each consumer entry last saw its heartbeat, on the consumer clock
    /// ([`Cia402Node::consumer_now_ns`]), ns.
    consumer_last_ns: [Option<u64>; ENTRIES],
    /// Wall-clock time that passed without control cycles so far ([`Cia402Node::on_idle`]), ns:
    /// what the consumer clock runs ahead of simulated time.
    idle_ns: u64,
    torque_cmd: f64,
    joint: JointSample,
    now_ns: u64,
    period_ns: u64,
    power: Power,
    /// A transition from operation enabled waiting for its slow-down reaction.
    deferred: Option<DriveState>,
    /// The cause to report for the reaction of the next transition (else from the transition).
    cause: Option<StopCause>,
    brake: BrakeCtl,
    gains: StopGains,
    inertia: f64,
    cst_stop: CstStop,
    offline_until_ns: Option<u64>,
    syncs: u32,
}

impl Cia402Node {
    /// A drive that has just powered on (NMT boot-up; its state machine initialised to switch
    /// on disabled, brake applied). Call [`Cia402Node::boot`] to send the boot-up frame.
    pub(crate) fn new(node_id: u8, base: Cia402Scaling, p: DriveParams) -> Self {
        let mut n = Self {
            node_id,
            base,
            od: cod::dictionary(node_id, &base),
            nmt: NodeState::BootUp,
            sm: DriveStateMachine::default(),
            entered: Clock::default(),
            fault_cause: None,
            emcy_pending: None,
            comm_lost: None,
            hb_elapsed_ns: 0,
            consumer_last_ns: [None; ENTRIES],
            idle_ns: 0,
            torque_cmd: 0.0,
            joint: JointSample::default(),
            now_ns: 0,
            period_ns: 1,
            power: Power::Off,
            deferred: None,
            cause: None,
            brake: BrakeCtl::new(p.brake_release_ns, p.brake_engage_ns),
            gains: StopGains::for_inertia(p.inertia),
            inertia: p.inertia,
            cst_stop: p.cst_stop,
            offline_until_ns: None,
            syncs: 0,
        };
        n.init_state_machine();
        n
    }

    pub(super) fn init_state_machine(&mut self) {
        self.sm = DriveStateMachine::default();
        let init = DriveEvents { initialised: true, ..DriveEvents::default() };
        self.sm.step(rmc_can::cia402::Controlword(0), init);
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

    /// Whether a consumed heartbeat is currently lost.
    pub(crate) fn heartbeat_lost(&self) -> bool {
        self.comm_lost.is_some()
    }

    /// Whether the node is off line (rebooting).
    pub(crate) fn offline(&self) -> bool {
        self.offline_until_ns.is_some()
    }

    /// The scaling with the current rated torque (0x6076).
    pub(super) fn scaling(&self) -> Cia402Scaling {
        let mut s = self.base;
        if let Some(r) = self.od.get(obj::RATED_TORQUE, 0) {
            s.rated_torque_mnm = u32::try_from(r).unwrap_or(s.rated_torque_mnm).max(1);
        }
        s
    }

    pub(super) fn error_register(&self) -> u8 {
        self.od.get(obj::ERROR_REGISTER, 0).unwrap_or(0) as u8
    }

    pub(super) fn set_error(&mut self, register: u8, code: u16) {
        self.od.set(obj::ERROR_REGISTER, 0, i64::from(register));
        self.od.set(obj::ERROR_CODE, 0, i64::from(code));
    }

    pub(super) fn cst(&self) -> bool {
        self.od.mode_of_operation().ok() == Some(ModeOfOperation::CyclicSyncTorque)
    }

    pub(super) fn code(&self, index: u16) -> i64 {
        self.od.get(index, 0).unwrap_or(0)
    }

    /// Whether the power stage produces the set-point torque (operation enabled in CST).
    pub(crate) fn torque_enabled(&self) -> bool {
        self.sm.state == DriveState::OperationEnabled && self.cst() && self.power == Power::Follow
    }

    /// Whether the holding brake holds.
    pub(crate) fn braked(&self) -> bool {
        self.brake.engaged()
    }

    /// The joint's torque limit: 0x6072 and `max_torque_nm`, N·m.
    pub(super) fn torque_limit(&self) -> f64 {
        let s = self.scaling();
        let pm = i16::try_from(self.code(obj::MAX_TORQUE)).unwrap_or(i16::MAX);
        s.permille_to_torque(pm).abs().min(s.max_torque_nm)
    }

    /// What the power stage applies over the next period (joint side).
    pub(crate) fn actuation(&self) -> Actuation {
        match self.power {
            Power::Off => Actuation::Torque(0.0),
            Power::Follow => Actuation::Torque(self.torque_cmd),
            Power::Stop(s) => s.actuation(self.now_ns, self.period_ns, self.gains, self.torque_limit()),
        }
    }

    pub(super) fn consumer(&self, sub: u8) -> (u8, u16) {
        let v = self.od.get(obj::CONSUMER_HEARTBEAT, sub).unwrap_or(0);
        u32::try_from(v).ok().and_then(|v| sdo::parse_heartbeat_consumer_entry(v).ok()).unwrap_or((0, 0))
    }

    pub(super) fn echo_mode(&mut self) {
        let m = self.od.get(obj::MODES_OF_OPERATION, 0).unwrap_or(0);
        self.od.set(obj::MODES_OF_OPERATION_DISPLAY, 0, m);
    }

    pub(super) fn send_emcy<F: Frame>(&mut self, code: u16, register: u8, o: &mut NodeOut<F>) {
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

    /// Stores the sampled joint state into 0x6064 / 0x606C / 0x6077 (unless `frozen`).
    pub(crate) fn update_feedback(&mut self, sample: JointSample, frozen: bool) {
        self.joint = sample;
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

    pub(super) fn latch_torque(&mut self) {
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
    /// operational, per their transmission types).
    pub(crate) fn on_sync<F: Frame>(&mut self, clock: Clock, o: &mut NodeOut<F>) {
        if self.offline() {
            return;
        }
        self.step(clock, o);
        self.latch_torque();
        self.echo_mode();
        if self.nmt.pdo_active() {
            self.syncs = self.syncs.wrapping_add(1);
            for slot in [TPDO1, TPDO2] {
                #[allow(clippy::manual_is_multiple_of)] // `is_multiple_of` needs Rust 1.87; MSRV is 1.85
                let due = self.syncs % u32::from(cod::transmission_type(&self.od, slot)) == 0;
                if due {
                    if let Some(f) = cod::encode_tpdo(&self.od, slot) {
                        o.feedback(f);
                    }
                }
            }
        }
    }

    /// The COB-ID this node receives its RPDO1 on (`None` while invalid or off line).
    pub(crate) fn rpdo_cob_id(&self) -> Option<u16> {
        if self.offline() {
            return None;
        }
        cod::cob_id(&self.od, RPDO1)
    }

    /// An RPDO1 frame for this node (applied at the next SYNC); `false` if not used (not
    /// operational, or not the mapped length).
    pub(crate) fn on_rpdo<F: Frame>(&mut self, frame: &F) -> bool {
        self.nmt.pdo_active() && !self.offline() && cod::decode_rpdo(&mut self.od, RPDO1, frame.data())
    }

    /// An SDO request frame for this node; `false` if not used.
    pub(crate) fn on_sdo<F: Frame>(&mut self, frame: &F, clock: Clock, o: &mut NodeOut<F>) -> bool {
        if !self.nmt.sdo_active() || self.offline() {
            return false;
        }
        match SdoRequest::decode(self.node_id, frame) {
            Ok(SdoRequest::Write { address, data }) => {
                let max_pm = self.scaling().max_torque_permille();
                let r = cod::check_write(&self.od, address, &data, max_pm).and_then(|()| self.od.write(address, data));
                let resp = match r {
                    Ok(()) => SdoResponse::WriteAck { address },
                    Err(code) => SdoResponse::Abort { address, code },
                };
                o.send(resp.encode(self.node_id));
                if r.is_ok() {
                    self.after_write(address.index, address.subindex, clock, o);
                }
                true
            }
            Ok(req) => {
                if let Some(resp) = self.od.handle(&req) {
                    o.send(resp.encode(self.node_id));
                }
                true
            }
            Err(CodecError::UnknownCommand { .. }) => {
                if let Ok(Some(f)) = self.od.serve(self.node_id, frame) {
                    o.send(Ok(f));
                }
                true
            }
            Err(_) => false,
        }
    }

    pub(super) fn after_write<F: Frame>(&mut self, index: u16, sub: u8, clock: Clock, o: &mut NodeOut<F>) {
        match (index, sub) {
            (obj::CONTROLWORD, 0) => self.step(clock, o),
            (obj::MODES_OF_OPERATION, 0) => {
                self.echo_mode();
                if self.power == Power::Follow {
                    let cst = self.cst();
                    self.brake_command(cst, o);
                }
            }
            (obj::QUICK_STOP_OPTION, 0) => {
                self.sm.quick_stop = QuickStopOption::from_code(self.code(obj::QUICK_STOP_OPTION) as i16);
            }
            (obj::PRODUCER_HEARTBEAT, 0) => self.hb_elapsed_ns = 0,
            (obj::CONSUMER_HEARTBEAT, s) if (1..=CONSUMER_ENTRIES).contains(&s) => {
                self.consumer_last_ns[usize::from(s - 1)] = None;
                if self.comm_lost == Some(s) {
                    self.comm_restored(s, o);
                }
            }
            _ => {}
        }
    }
}
