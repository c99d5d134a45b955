//! [`Master`]: the CANopen / MIT master of the bridge as one pure state machine — received frames
//! and the time in, frames to send out, no I/O and no clock, as `rmc_drive_sim::DriveSim` is on
//! the other side of the bus. Built once (preallocated); `poll` and `on_frame` never allocate
//! while the arm runs.
//!
//! The phases ([`Phase`]) and the files that hold them:
//!
//! | phase | what | file |
//! |---|---|---|
//! | booting, configuring | NMT reset communication and boot-up wait, MIT presence, SDO configuration | `startup.rs`, `sdo_script.rs` |
//! | enabling | NMT start, SYNC, fault reset, 0x06 → 0x07 → 0x0F, MIT motor mode, the gravity torque at enable | `enable.rs` |
//! | running | SYNC → feedback → controller → safety limits → RPDO / MIT commands | `cycle.rs`, `limits.rs`, `commands.rs` |
//! | (all) | feedback timeouts, EMCY, statuswords, reboots, bus events | `watchdog.rs` |
//! | stopping | hold or quick stop, disable, NMT pre-operational | `safe_stop.rs` |
//!
//! # Time
//!
//! `now_ns` is any monotonic time in ns (the runner's `CLOCK_MONOTONIC` since start, or a test's
//! simulated time). Cycle `k` is due at `t₀ + k·Δt` with `t₀` the time of NMT start and
//! `Δt = round(1e9 / rate_hz)` ns; a `poll` later than a whole period skips the missed deadlines
//! (counted in [`Counters::overruns`]) and never catches up in a burst. The reference runs on the
//! controller's ticks (`t = tick · Δt`), as in `rmc sim`.
//!
//! # One cycle
//!
//! At its deadline: SYNC on every bus with a CiA 402 drive (TPDO1/TPDO2 answer it), the master
//! heartbeat every `heartbeat_ms` counted in cycles. Then, once every drive's feedback of the cycle
//! is in (or `feedback_window` of the period has passed): the watchdog, then by phase the enable
//! step, the controller (exactly `Controller::step` on `Input { q, q̇, q_d, q̇_d, q̈_d }`, as
//! `ClosedLoop::tick`), the safety layer and the commands (RPDO1, latched by the drives at the next
//! SYNC, and MIT commands — in an arm with a CiA 402 bus sent right after the next SYNC, so that their
//! replies, that cycle's MIT feedback, sample the TPDOs' instant; in an MIT-only arm sent at once,
//! their replies the feedback of the next cycle), or the stop step.
//! A CiA 402 joint's command thus acts one period after its measurement: `rmc sim --delay-cycles 1`.

use embedded_can::Frame;
use rmc_can::cia402::{nmt, pdo, sdo, Emcy, Heartbeat, NodeState, SdoResponse, Tpdo1, Tpdo2};
use rmc_can::config::StopMode;
use rmc_can::frame::standard_id;
use rmc_can::mit::MitReply;
use rmc_can::BridgeConfig;
use rmc_core::control::Controller;
use rmc_core::trajectory::JointTrajectory;
use rmc_core::{Model, Workspace};

use crate::build::{build_drive, check_core, BusTables};
use crate::commands::MitSet;
use crate::drive::{Drive, DriveKind};
use crate::error::BridgeError;
use crate::options::{MasterOptions, Reference};
use crate::record::CycleRecord;
use crate::report::{BusEvent, Counters, ExitReport, Notice, NoticeKind, Phase, StopCause, StopReason};
use crate::sink::FrameSink;

/// Notices kept (more are counted in [`Counters::notices_dropped`]).
pub const MAX_NOTICES: usize = 256;

/// Where a cycle is between two SYNCs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Stage {
    /// Waiting for the next SYNC deadline.
    AwaitSync,
    /// SYNC sent; collecting feedback until complete or the window closes.
    AwaitFeedback,
}

/// The master.
#[derive(Debug, Clone)]
pub struct Master {
    // ---- fixed at construction ----
    pub(crate) n: usize,
    pub(crate) buses: usize,
    pub(crate) interfaces: Vec<String>,
    pub(crate) cia_bus: Vec<bool>,
    pub(crate) lookup: Vec<Vec<Option<usize>>>,
    pub(crate) mit_ids: Vec<Vec<u16>>,
    pub(crate) drives: Vec<Drive>,
    pub(crate) of_joint: Vec<usize>,
    pub(crate) master_node: u8,
    pub(crate) period_ns: u64,
    pub(crate) dt: f64,
    pub(crate) heartbeat_cycles: u64,
    pub(crate) drive_heartbeat_cycles: u64,
    pub(crate) feedback_timeout: u32,
    pub(crate) stop_mode: StopMode,
    pub(crate) hold_cycles: u64,
    pub(crate) quick_stop_stays: bool,
    pub(crate) tau_max: Vec<f64>,
    pub(crate) q_lo: Vec<f64>,
    pub(crate) q_hi: Vec<f64>,
    pub(crate) soft_lo: Vec<f64>,
    pub(crate) soft_hi: Vec<f64>,
    pub(crate) qd_max: Vec<f64>,
    pub(crate) band_lo: Vec<f64>,
    pub(crate) band_hi: Vec<f64>,
    pub(crate) opts: MasterOptions,
    pub(crate) reference: Reference,
    // ---- the control core ----
    pub(crate) controller: Controller,
    pub(crate) gravity_model: Model,
    pub(crate) ws: Workspace,
    pub(crate) trajectory: Option<JointTrajectory>,
    // ---- state ----
    pub(crate) phase: Phase,
    pub(crate) started: bool,
    pub(crate) phase_deadline_ns: u64,
    pub(crate) t0_ns: u64,
    pub(crate) k: u64,
    pub(crate) stage: Stage,
    pub(crate) feedback_deadline_ns: u64,
    pub(crate) enable: crate::enable::EnableStep,
    pub(crate) enable_cycles: u32,
    pub(crate) ticks: u64,
    pub(crate) cause: Option<StopCause>,
    pub(crate) stop_requested: Option<StopReason>,
    pub(crate) stop_started: Option<u64>,
    pub(crate) report: Option<ExitReport>,
    pub(crate) counters: Counters,
    pub(crate) notices: Vec<Notice>,
    // ---- cycle buffers ----
    pub(crate) q: Vec<f64>,
    pub(crate) qd: Vec<f64>,
    pub(crate) tau_cmd: Vec<f64>,
    pub(crate) tau_hold: Vec<f64>,
    pub(crate) record: CycleRecord,
    /// Per drive: the MIT command of the last control tick, sent right after the next SYNC
    /// (arms with CiA 402 and MIT drives; see `cycle.rs`).
    pub(crate) mit_pending: Vec<Option<MitSet>>,
    /// Whether MIT commands of the control tick wait for the next SYNC (the arm has both a CiA 402
    /// bus and an MIT drive).
    pub(crate) defer_mit: bool,
}

impl Master {
    /// A master for `config` on arm `model` (the true arm: its URDF limits bound the safety layer),
    /// running `controller` (built with `rmc_core::control::setup::ControllerSetup`, at
    /// `[master] rate_hz`) towards `reference`. Validates the configuration against the model's
    /// movable joints, including the bus-load check; refuses an MIT joint without
    /// `command_timeout_ms`. Allocates everything the run needs.
    pub fn new(
        config: &BridgeConfig,
        model: &Model,
        controller: Controller,
        reference: Reference,
        options: MasterOptions,
    ) -> Result<Self, BridgeError> {
        let names = model.joint_names();
        config.validate(&names)?;
        let n = model.nv();
        options.check(n)?;
        check_core(config, n, &controller, &reference)?;
        let period_ns = config.master.period_ns();
        let interfaces: Vec<&str> = config.buses.iter().map(|b| b.interface.as_str()).collect();
        let drives =
            config.joints.iter().map(|j| build_drive(j, &names, &interfaces, config)).collect::<Result<Vec<_>, _>>()?;
        let buses = interfaces.len();
        let BusTables { lookup, mit_ids, cia_bus, of_joint } = BusTables::new(buses, n, &drives);
        let limits: Vec<_> = model.joints().iter().take(n).map(|j| *j.limits()).collect();
        let margin = config.safety.soft_limit_margin;
        let tau_max: Vec<f64> = (0..n)
            .map(|i| {
                let name = &drives[of_joint[i]].name;
                let max = config.joint(name).map_or(f64::INFINITY, |j| j.max_torque_nm);
                limits[i].effort.min(max)
            })
            .collect();
        let qd_max: Vec<f64> = limits.iter().map(|l| l.velocity.min(config.safety.max_velocity)).collect();
        let run = rmc_core::trajectory::DefaultRun::new(&limits)?;
        let gravity_model = controller.model().clone();
        let ws = Workspace::new(&gravity_model);
        let hb_ns = u64::from(config.master.heartbeat_ms) * 1_000_000;
        let heartbeat_cycles = (hb_ns as f64 / period_ns as f64).round().max(1.0) as u64;
        let drive_hb_ns = u64::from(config.master.drive_heartbeat_ms()) * 1_000_000;
        let drive_heartbeat_cycles = (drive_hb_ns as f64 / period_ns as f64).ceil().max(1.0) as u64;
        let hold_cycles = ((f64::from(config.safety.hold_ms) * 1e6) / period_ns as f64).ceil().max(1.0) as u64;
        let drive_count = drives.len();
        let defer_mit = cia_bus.iter().any(|&c| c) && drives.iter().any(|d| !d.is_cia402());
        Ok(Self {
            n,
            buses,
            interfaces: interfaces.iter().map(|s| s.to_string()).collect(),
            cia_bus,
            lookup,
            mit_ids,
            drives,
            of_joint,
            master_node: config.master.node_id,
            period_ns,
            dt: period_ns as f64 * 1e-9,
            heartbeat_cycles,
            drive_heartbeat_cycles,
            feedback_timeout: config.safety.feedback_timeout_cycles,
            stop_mode: config.safety.stop,
            hold_cycles,
            quick_stop_stays: config.safety.quick_stop_option >= 5,
            q_lo: limits.iter().map(|l| l.lower).collect(),
            q_hi: limits.iter().map(|l| l.upper).collect(),
            soft_lo: limits.iter().map(|l| l.lower + margin).collect(),
            soft_hi: limits.iter().map(|l| l.upper - margin).collect(),
            tau_max,
            qd_max,
            band_lo: run.band_lo,
            band_hi: run.band_hi,
            opts: options,
            reference,
            controller,
            gravity_model,
            ws,
            trajectory: None,
            phase: Phase::Booting,
            started: false,
            phase_deadline_ns: 0,
            t0_ns: 0,
            k: 0,
            stage: Stage::AwaitSync,
            feedback_deadline_ns: 0,
            enable: crate::enable::EnableStep::FirstFeedback,
            enable_cycles: 0,
            ticks: 0,
            cause: None,
            stop_requested: None,
            stop_started: None,
            report: None,
            counters: Counters::default(),
            notices: Vec::with_capacity(MAX_NOTICES),
            q: vec![0.0; n],
            qd: vec![0.0; n],
            tau_cmd: vec![0.0; n],
            tau_hold: vec![0.0; n],
            record: CycleRecord::new(n),
            mit_pending: vec![None; drive_count],
            defer_mit,
        })
    }

    /// Advances to `now_ns`: sends what is due into `out` (per bus) and returns the phase.
    /// Call it at [`Master::next_deadline_ns`] and after every received frame (or batch of
    /// frames); calling it more often does no harm. Never panics.
    ///
    /// Real-time: allocation-free while enabling and running (start-up and the final report
    /// allocate).
    pub fn poll(&mut self, now_ns: u64, out: &mut impl FrameSink) -> Phase {
        // each pass does one step (SYNC, computation, SDO round...); loop while one makes progress
        for _ in 0..4 {
            let progressed = match self.phase {
                Phase::Booting | Phase::Configuring => self.poll_startup(now_ns, out),
                Phase::Enabling | Phase::Running | Phase::Stopping => self.poll_cycle(now_ns, out),
                Phase::Stopped | Phase::Failed => false,
            };
            if !progressed {
                break;
            }
        }
        self.phase
    }

    /// A frame received on bus `bus` at `now_ns`. Never panics on any frame: frames of no
    /// configured node are counted as ignored, frames that do not decode as malformed.
    ///
    /// Real-time: allocation-free.
    pub fn on_frame<F: Frame>(&mut self, bus: usize, frame: &F, now_ns: u64) {
        let _ = now_ns;
        if bus >= self.buses {
            self.counters.ignored += 1;
            return;
        }
        let Ok(id) = standard_id(frame) else {
            self.counters.ignored += 1;
            return;
        };
        if self.mit_ids[bus].contains(&id) {
            self.on_mit_reply(bus, id, frame);
            return;
        }
        let node = (id & 0x7F) as u8;
        let Some(k) = self.lookup[bus][usize::from(node)].filter(|&k| self.drives[k].is_cia402()) else {
            self.counters.ignored += 1;
            return;
        };
        match id & 0x780 {
            pdo::TPDO1_BASE => match Tpdo1::decode(node, frame) {
                Ok(p) => {
                    let fb = &mut self.drives[k].fb;
                    fb.statusword = p.statusword.0;
                    fb.got_tpdo1 = true;
                    if let DriveKind::Cia402 { scaling, .. } = &self.drives[k].kind {
                        self.drives[k].fb.tau = scaling.permille_to_torque(p.torque_actual);
                    }
                }
                Err(_) => self.malformed(k, id),
            },
            pdo::TPDO2_BASE => match Tpdo2::decode(node, frame) {
                Ok(p) => {
                    if let DriveKind::Cia402 { scaling, .. } = &self.drives[k].kind {
                        let (q, qd) = (
                            scaling.counts_to_rad(p.position_actual),
                            scaling.velocity_counts_to_rad_s(p.velocity_actual),
                        );
                        let fb = &mut self.drives[k].fb;
                        (fb.q, fb.qd, fb.got_tpdo2) = (q, qd, true);
                    }
                }
                Err(_) => self.malformed(k, id),
            },
            nmt::EMCY_BASE => match Emcy::decode(node, frame) {
                Ok(e) => self.on_emcy(k, &e),
                Err(_) => self.malformed(k, id),
            },
            sdo::RESPONSE_BASE => match SdoResponse::decode(node, frame) {
                Ok(r) => self.on_sdo_response(k, &r),
                Err(_) => self.malformed(k, id),
            },
            nmt::HEARTBEAT_BASE => match Heartbeat::decode(node, frame) {
                Ok(h) => self.on_heartbeat(k, h.state),
                Err(_) => self.malformed(k, id),
            },
            _ => self.counters.ignored += 1,
        }
    }

    fn on_mit_reply<F: Frame>(&mut self, bus: usize, id: u16, frame: &F) {
        let Ok(motor) = MitReply::peek_motor_id(id, frame) else {
            self.counters.malformed += 1;
            return;
        };
        let Some(k) = self.lookup[bus][usize::from(motor & 0x7F)] else {
            self.counters.ignored += 1;
            return;
        };
        let DriveKind::Mit { scaling, master_id } = &self.drives[k].kind else {
            self.counters.ignored += 1;
            return;
        };
        if *master_id != id {
            self.counters.ignored += 1;
            return;
        }
        match MitReply::decode(motor, id, frame, &scaling.ranges) {
            Ok(r) => {
                let f = scaling.feedback(&r);
                let d = &mut self.drives[k];
                (d.fb.q, d.fb.qd, d.fb.tau, d.fb.got_reply) = (f.q, f.qd, f.tau, true);
                d.booted = true;
            }
            Err(_) => self.malformed(k, id),
        }
    }

    fn malformed(&mut self, drive: usize, id: u16) {
        self.counters.malformed += 1;
        self.notice(drive, NoticeKind::Malformed { id });
    }

    pub(crate) fn notice(&mut self, drive: usize, kind: NoticeKind) {
        if self.notices.len() < MAX_NOTICES {
            self.notices.push(Notice { cycle: self.counters.cycles, drive, kind });
        } else {
            self.counters.notices_dropped += 1;
        }
    }

    fn on_heartbeat(&mut self, k: usize, state: NodeState) {
        self.drives[k].last_heartbeat = self.counters.cycles;
        if state != NodeState::BootUp {
            if self.phase == Phase::Running && state != NodeState::Operational {
                self.raise(StopCause::NmtState { drive: k, state });
            }
            return;
        }
        match self.phase {
            Phase::Booting => self.drives[k].booted = true,
            Phase::Configuring | Phase::Enabling | Phase::Running | Phase::Stopping => {
                if self.cause.is_some() {
                    self.notice(k, NoticeKind::BootUp);
                }
                self.raise(StopCause::Rebooted { drive: k });
            }
            Phase::Stopped | Phase::Failed => {}
        }
    }

    /// The instant (ns, same clock as `now_ns`) at which `poll` next wants to be called: the
    /// next SYNC deadline or the end of the feedback window while cycles run, the earliest SDO /
    /// boot-up timeout during start-up; a time already past when there is work to do now;
    /// `u64::MAX` when done.
    #[must_use]
    pub fn next_deadline_ns(&self) -> u64 {
        match self.phase {
            Phase::Booting | Phase::Configuring => self.startup_deadline_ns(),
            Phase::Enabling | Phase::Running | Phase::Stopping => match self.stage {
                Stage::AwaitSync => self.sync_time_ns(self.k),
                Stage::AwaitFeedback => {
                    if self.feedback_complete() {
                        0
                    } else {
                        self.feedback_deadline_ns
                    }
                }
            },
            Phase::Stopped | Phase::Failed => u64::MAX,
        }
    }

    /// Asks for an orderly stop (Ctrl-C, the end of `--duration`): hold or quick stop by
    /// `[safety] stop`, disable, NMT pre-operational; exit status 0. During start-up: stops
    /// there, every drive left disabled. A stop already under way keeps its cause.
    pub fn request_stop(&mut self, reason: StopReason) {
        if self.stop_requested.is_none() {
            self.stop_requested = Some(reason);
        }
        self.raise(StopCause::Requested(reason));
    }

    /// A transport event on bus `bus`: bus-off and a full transmit queue (ENOBUFS) stop the arm;
    /// the others are counted.
    pub fn bus_event(&mut self, bus: usize, event: BusEvent) {
        match event {
            BusEvent::BusOff => self.raise(StopCause::BusOff { bus }),
            BusEvent::TxQueueFull => self.raise(StopCause::TxQueueFull { bus }),
            _ => self.counters.bus_errors += 1,
        }
    }

    /// The phase.
    #[must_use]
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// The last cycle (overwritten by the next), for telemetry.
    #[must_use]
    pub fn last_cycle(&self) -> &CycleRecord {
        &self.record
    }

    /// The report, once [`Phase::Stopped`] or [`Phase::Failed`].
    #[must_use]
    pub fn exit_report(&self) -> Option<&ExitReport> {
        self.report.as_ref()
    }

    /// Why the master is stopping or stopped, once known.
    #[must_use]
    pub fn stop_cause(&self) -> Option<StopCause> {
        self.cause
    }

    /// Counters so far.
    #[must_use]
    pub fn counters(&self) -> &Counters {
        &self.counters
    }

    /// Notices so far.
    #[must_use]
    pub fn notices(&self) -> &[Notice] {
        &self.notices
    }

    /// The controller (its model, parameters and state).
    #[must_use]
    pub fn controller(&self) -> &Controller {
        &self.controller
    }

    /// The reference trajectory in use, once built at enable.
    #[must_use]
    pub fn trajectory(&self) -> Option<&JointTrajectory> {
        self.trajectory.as_ref()
    }

    /// The control period, ns.
    #[must_use]
    pub fn period_ns(&self) -> u64 {
        self.period_ns
    }

    /// Number of buses (the configuration's `[[bus]]` order).
    #[must_use]
    pub fn buses(&self) -> usize {
        self.buses
    }

    /// The joint torque limit the safety layer applies, N·m per model joint
    /// (`min(URDF effort, max_torque_nm)`).
    #[must_use]
    pub fn torque_limits(&self) -> &[f64] {
        &self.tau_max
    }

    /// Time of SYNC `k`, ns.
    pub(crate) fn sync_time_ns(&self, k: u64) -> u64 {
        self.t0_ns.saturating_add(k.saturating_mul(self.period_ns))
    }

    /// Whether every drive's feedback of this cycle is in (drives already stopped, or silent for
    /// the feedback timeout, are not waited for: the cycle computes at once instead of at the
    /// end of the feedback window).
    pub(crate) fn feedback_complete(&self) -> bool {
        self.drives.iter().all(|d| d.fresh() || d.stopped || d.fb.missing >= self.feedback_timeout)
    }

    /// Records the first cause of a stop; the next step acts on it.
    pub(crate) fn raise(&mut self, cause: StopCause) {
        if self.phase.is_done() {
            return;
        }
        if self.cause.is_none() {
            self.cause = Some(cause);
        }
    }
}
