//! A simulated drive node: one process that answers for every joint of a bridge
//! configuration, on its buses, as real CiA 402 drives and MIT motors would, with the joints
//! moving as one arm.
//!
//! [`DriveSim`] is a pure, I/O-free state machine: its inputs are received frames (with the
//! index of the bus they came from) and, while no control cycles run, the wall-clock time that
//! passed ([`DriveSim::idle`]); its outputs are frames to send (with their bus) and
//! [`SimEvent`]s for a log. [`runner`] is the thin I/O loop over [`Transport`](rmc_can::transport::Transport)s
//! (SocketCAN in `rmc drive-sim`, the in-memory bus in tests).
//!
//! The crate sits on the protocol layer (`rmc-can`: codecs, transports, the bridge
//! configuration) and the dynamics core (`rmc-core`: the plant). It reads the configuration file
//! as the bridge does, plus its own `[[fault]]` tables ([`SimConfig`], [`fault`]).
//!
//! # Time
//!
//! Simulated time is `t = n · Δt` with `Δt = 1 / [master] rate_hz` and `n` the number of
//! control cycles so far (never accumulated, never read from a clock). A cycle is:
//!
//! * **SYNC-driven** (as soon as a SYNC was seen on any bus, for ever after): each SYNC that
//!   is the first of its cycle advances the arm one period. With several buses the master sends
//!   one SYNC per bus per cycle: the arm advances when a bus's SYNC count exceeds the cycle
//!   count, so n = max over buses of the SYNCs received. A slow host (an emulated guest)
//!   therefore slows the simulation down instead of falsifying it.
//! * **MIT rounds** (no SYNC seen yet, e.g. an MIT-only arm): a cycle ends when every MIT motor
//!   has received a frame since the last cycle, or — if the master skips a motor — when a motor
//!   receives its second frame (the cycle ends before that frame is handled).
//!
//! Everything timed runs on simulated time: the plant, torque lags, fault times `T` and
//! durations, EMCY/SDO/PDO behaviour, the heartbeat consumer, delayed frames, quick stops.
//! The only exception is the heartbeat producer, which also runs on wall-clock time while no
//! cycles run ([`DriveSim::idle`]), so that a master sees heartbeats before it starts SYNC.
//!
//! # One cycle
//!
//! 1. Each drive's actuation (CiA 402: the torque latched at the previous SYNC; MIT: the
//!    impedance law of its last command) and brake state are handed to the [`Arm`], which
//!    advances `Δt` (torque lag, brake, plant; see [`arm`](Arm)).
//! 2. Frames whose delay fault expires are sent; each drive samples its joint (position,
//!    velocity, lagged motor torque) unless its feedback is frozen; faults due at `t` fire;
//!    heartbeat producers/consumers and MIT command timeouts run.
//! 3. (SYNC) every CiA 402 drive on that bus steps its state machine, latches its target
//!    torque for the next period and sends TPDO1 + TPDO2 with the sampled values.
//!
//! The drives: [`cia402_node`] (CiA 301/402 CST drive) and [`mit_node`] (MIT motor); the fault
//! injection on the transmit side: [`faults`].
//!
//! Not real-time: the simulator stands in for hardware on a test bench, so it allocates where
//! convenient (events, the inertia matrix once per cycle); it never panics on any input frame.

#![warn(missing_docs)]

pub mod arm;
pub mod cia402_node;
mod config;
mod error;
mod event;
pub mod fault;
pub mod faults;
pub mod mit_node;
mod options;
pub mod runner;

use std::time::Duration;

use embedded_can::Frame;
use rmc_core::Model;

use rmc_can::cia402::{nmt, pdo, sdo, DriveState, Nmt, NodeState, ObjectDictionary, Sync};
use rmc_can::config::{BridgeConfig, JointProtocol, Protocol};
use rmc_can::frame::standard_id;

pub use arm::{Actuation, Arm, Brake, BRAKE_OMEGA_STEP};
pub use cia402_node::{error_register_bits, ERROR_CODE, QUICK_STOP_MIN_NS, STOPPED_VELOCITY};
pub use config::SimConfig;
pub use error::{Error, Result};
pub use event::{drive_state_name, nmt_state_name, EventKind, SimEvent};
pub use fault::{FaultKind, FaultKindName, FaultSpec};
pub use options::{
    SimOptions, DEFAULT_BRAKE_TORQUE_RATIO, DEFAULT_MAX_STEP_S, DEFAULT_TORQUE_LAG_S,
};

use cia402_node::Cia402Node;
use faults::{with_dlc, Route, TxFaults};
use mit_node::MitNode;

/// A frame to send on bus `bus`.
#[derive(Debug, Clone, PartialEq)]
pub struct Outgoing<F> {
    /// Bus index (order of the configuration's `[[bus]]` tables).
    pub bus: usize,
    /// The frame.
    pub frame: F,
}

/// What one call of the simulator produced. Reuse it (clear it after sending) to avoid
/// allocations.
#[derive(Debug, Clone, PartialEq)]
pub struct Output<F> {
    /// Frames to send, in order.
    pub frames: Vec<Outgoing<F>>,
    /// Events for the log, in order.
    pub events: Vec<SimEvent>,
}

impl<F> Default for Output<F> {
    fn default() -> Self {
        Self {
            frames: Vec::new(),
            events: Vec::new(),
        }
    }
}

impl<F> Output<F> {
    /// Empty.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Removes everything.
    pub fn clear(&mut self) {
        self.frames.clear();
        self.events.clear();
    }
}

/// The simulated clock at one point: cycle count and time `cycle · Δt`, ns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Clock {
    /// Control cycles so far.
    pub cycle: u64,
    /// Simulated time, ns.
    pub now_ns: u64,
}

/// A joint's sampled state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct JointSample {
    /// Position, rad.
    pub q: f64,
    /// Velocity, rad/s.
    pub qd: f64,
    /// Motor torque after the lag (no brake), N·m.
    pub tau: f64,
}

/// A frame a node wants to send; `feedback` marks TPDO1/TPDO2/MIT replies (for `wrong-dlc`).
#[derive(Debug, Clone)]
pub(crate) struct Tx<F> {
    frame: F,
    feedback: bool,
}

/// Scratch output of one node call.
#[derive(Debug, Clone)]
pub(crate) struct NodeOut<F> {
    tx: Vec<Tx<F>>,
    ev: Vec<EventKind>,
}

impl<F> NodeOut<F> {
    fn new() -> Self {
        Self {
            tx: Vec::new(),
            ev: Vec::new(),
        }
    }

    /// Queues a frame (encoding errors cannot happen for the validated node ids; they are
    /// dropped rather than panicking).
    pub(crate) fn send(&mut self, frame: Result<F, rmc_can::CodecError>) {
        if let Ok(frame) = frame {
            self.tx.push(Tx {
                frame,
                feedback: false,
            });
        }
    }

    /// Queues a feedback frame.
    pub(crate) fn feedback(&mut self, frame: Result<F, rmc_can::CodecError>) {
        if let Ok(frame) = frame {
            self.tx.push(Tx {
                frame,
                feedback: true,
            });
        }
    }
}

#[derive(Debug, Clone)]
enum Node {
    Cia402(Cia402Node),
    Mit(MitNode),
}

impl Node {
    fn node_id(&self) -> u8 {
        match self {
            Self::Cia402(c) => c.node_id,
            Self::Mit(m) => m.node_id,
        }
    }

    fn actuation(&self) -> Actuation {
        match self {
            Self::Cia402(c) => Actuation::Torque(c.torque_command()),
            Self::Mit(m) => m.actuation(),
        }
    }

    fn braked(&self) -> bool {
        match self {
            Self::Cia402(c) => c.braked(),
            Self::Mit(m) => m.braked(),
        }
    }
}

#[derive(Debug, Clone)]
struct Drive {
    name: String,
    bus: usize,
    joint: usize,
    node: Node,
    tx: TxFaults,
}

#[derive(Debug, Clone, Copy)]
struct Scheduled {
    spec: FaultSpec,
    at_ns: u64,
    fired: bool,
}

#[derive(Debug, Clone)]
struct Delayed<F> {
    at_ns: u64,
    bus: usize,
    frame: F,
}

/// Checks that every fault targets a configured node, and EMCY faults a CiA 402 node.
fn check_faults(cfg: &BridgeConfig, faults: &[FaultSpec]) -> Result<(), Error> {
    for f in faults {
        if !cfg.joints.iter().any(|j| j.node_id == f.node) {
            return Err(Error::FaultTarget {
                spec: f.to_string(),
                reason: format!("no joint has node id {}", f.node),
            });
        }
        if matches!(f.kind, FaultKind::Emcy { .. })
            && !cfg
                .joints
                .iter()
                .any(|j| j.node_id == f.node && j.protocol_kind() == Protocol::Cia402)
        {
            return Err(Error::FaultTarget {
                spec: f.to_string(),
                reason: "EMCY needs a CiA 402 node".into(),
            });
        }
    }
    Ok(())
}

/// The protocol-specific view of a simulated drive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DriveView<'a> {
    /// A CiA 402 drive.
    Cia402 {
        /// NMT state.
        nmt: NodeState,
        /// Power state.
        state: DriveState,
        /// Whether the consumed heartbeat is lost.
        heartbeat_lost: bool,
        /// Its object dictionary.
        od: &'a ObjectDictionary,
    },
    /// An MIT motor.
    Mit {
        /// In motor mode.
        motor_mode: bool,
        /// Command timed out.
        timed_out: bool,
        /// Position offset, 16-bit steps (changes with set-zero).
        offset_counts: i32,
    },
}

/// One simulated drive, for inspection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveInfo<'a> {
    /// Joint name.
    pub joint: &'a str,
    /// Index of the joint in the model.
    pub joint_index: usize,
    /// Bus index.
    pub bus: usize,
    /// Bus interface.
    pub interface: &'a str,
    /// Node id / motor id.
    pub node: u8,
    /// Joint state now.
    pub sample: JointSample,
    /// Whether the joint's brake is applied (as of the next cycle).
    pub braked: bool,
    /// Frames not sent because of `drop` / `silent` faults.
    pub suppressed: u64,
    /// Protocol state.
    pub view: DriveView<'a>,
}

/// The simulator of every drive of a configuration, generic over the frame type.
#[derive(Debug, Clone)]
pub struct DriveSim<F> {
    interfaces: Vec<String>,
    period_ns: u64,
    dt: f64,
    cycles: u64,
    sync_mode: bool,
    bus_syncs: Vec<u64>,
    arm: Arm,
    drives: Vec<Drive>,
    lookup: Vec<Vec<Option<usize>>>,
    on_bus: Vec<Vec<usize>>,
    faults: Vec<Scheduled>,
    delayed: Vec<Delayed<F>>,
    round: Vec<bool>,
    mit_timeout: u32,
    started: bool,
    act: Vec<Actuation>,
    braked: Vec<bool>,
    scratch: NodeOut<F>,
    ignored: u64,
}

impl<F: Frame + Clone> DriveSim<F> {
    /// The simulator of `cfg` on arm `model`, with the faults of `opts`. Validates `cfg`
    /// against the model's movable joints and the faults against `cfg`; every configured joint
    /// drives the model joint of its name.
    pub fn new(model: &Model, cfg: &BridgeConfig, opts: &SimOptions) -> Result<Self, Error> {
        opts.check()?;
        let names = model.joint_names();
        cfg.validate(&names)
            .map_err(|source| Error::Config { source })?;
        check_faults(cfg, &opts.faults)?;
        let n = model.nv();
        let period_ns = (1e9 / f64::from(cfg.master.rate_hz)).round().max(1.0) as u64;
        let dt = period_ns as f64 * 1e-9;
        let q0 = match &opts.q0 {
            Some(q0) if q0.len() != n => {
                return Err(Error::InitialPositions {
                    expected: n,
                    actual: q0.len(),
                })
            }
            Some(q0) => q0.clone(),
            None => model
                .joints
                .iter()
                .map(|j| {
                    let (lo, hi) = (j.limits.lower, j.limits.upper);
                    if lo.is_finite() && hi.is_finite() && lo <= hi {
                        0.0f64.clamp(lo, hi)
                    } else {
                        0.0
                    }
                })
                .collect(),
        };
        let mut hold = vec![0.0; n];
        let interfaces: Vec<String> = cfg.buses.iter().map(|b| b.interface.clone()).collect();
        let mut drives = Vec::with_capacity(cfg.joints.len());
        for j in &cfg.joints {
            let joint = names
                .iter()
                .position(|m| m == &j.name)
                .ok_or_else(|| Error::Joint {
                    joint: j.name.clone(),
                    reason: "not a movable joint of the model".into(),
                })?;
            let bus = interfaces
                .iter()
                .position(|i| i == &j.bus)
                .ok_or_else(|| Error::Joint {
                    joint: j.name.clone(),
                    reason: format!("bus `{}` is not declared", j.bus),
                })?;
            hold[joint] = opts.brake_torque_ratio * j.max_torque_nm;
            let node = match j.protocol {
                JointProtocol::Cia402(_) => {
                    let s = j.cia402_scaling().ok_or_else(|| Error::Joint {
                        joint: j.name.clone(),
                        reason: "no CiA 402 scaling".into(),
                    })?;
                    Node::Cia402(Cia402Node::new(j.node_id, s))
                }
                JointProtocol::Mit(p) => {
                    let s = j.mit_scaling().ok_or_else(|| Error::Joint {
                        joint: j.name.clone(),
                        reason: "invalid MIT ranges".into(),
                    })?;
                    Node::Mit(MitNode::new(j.node_id, p.master_id, s))
                }
            };
            drives.push(Drive {
                name: j.name.clone(),
                bus,
                joint,
                node,
                tx: TxFaults::default(),
            });
        }
        let substeps = opts.substeps_for(dt);
        let arm = Arm::new(
            model,
            opts.integrator,
            &q0,
            opts.torque_lag_s,
            substeps,
            &hold,
        )?;
        let mut lookup = vec![vec![None; 128]; interfaces.len()];
        let mut on_bus = vec![Vec::new(); interfaces.len()];
        for (k, d) in drives.iter().enumerate() {
            lookup[d.bus][usize::from(d.node.node_id() & 0x7F)] = Some(k);
            on_bus[d.bus].push(k);
        }
        let faults = opts
            .faults
            .iter()
            .map(|&spec| Scheduled {
                spec,
                at_ns: (spec.at_s * 1e9).round().max(0.0) as u64,
                fired: false,
            })
            .collect();
        Ok(Self {
            bus_syncs: vec![0; interfaces.len()],
            interfaces,
            period_ns,
            dt,
            cycles: 0,
            sync_mode: false,
            arm,
            round: vec![false; drives.len()],
            drives,
            lookup,
            on_bus,
            faults,
            delayed: Vec::new(),
            mit_timeout: opts
                .mit_timeout_cycles
                .unwrap_or(cfg.safety.feedback_timeout_cycles)
                .max(1),
            started: false,
            act: vec![Actuation::Torque(0.0); n],
            braked: vec![true; n],
            scratch: NodeOut::new(),
            ignored: 0,
        })
    }

    /// Bus interfaces, in configuration order.
    #[must_use]
    pub fn interfaces(&self) -> &[String] {
        &self.interfaces
    }

    /// Index of bus `interface`.
    #[must_use]
    pub fn bus_index(&self, interface: &str) -> Option<usize> {
        self.interfaces.iter().position(|i| i == interface)
    }

    /// Control period Δt, s.
    #[must_use]
    pub fn period_s(&self) -> f64 {
        self.dt
    }

    /// Control cycles so far.
    #[must_use]
    pub fn cycles(&self) -> u64 {
        self.cycles
    }

    /// Simulated time, s (`cycles · Δt`).
    #[must_use]
    pub fn time_s(&self) -> f64 {
        self.now_ns() as f64 * 1e-9
    }

    /// Whether cycles are driven by SYNC (a SYNC was seen) rather than by MIT rounds.
    #[must_use]
    pub fn sync_driven(&self) -> bool {
        self.sync_mode
    }

    /// Frames received that no simulated node uses (other ids, malformed, other bus index).
    #[must_use]
    pub fn ignored_frames(&self) -> u64 {
        self.ignored
    }

    /// The arm.
    #[must_use]
    pub fn arm(&self) -> &Arm {
        &self.arm
    }

    /// The command timeout of the MIT motors, cycles.
    #[must_use]
    pub fn mit_timeout_cycles(&self) -> u32 {
        self.mit_timeout
    }

    fn now_ns(&self) -> u64 {
        self.cycles.saturating_mul(self.period_ns)
    }

    fn clock(&self) -> Clock {
        Clock {
            cycle: self.cycles,
            now_ns: self.now_ns(),
        }
    }

    fn sample(&self, joint: usize) -> JointSample {
        JointSample {
            q: self.arm.q()[joint],
            qd: self.arm.qd()[joint],
            tau: self.arm.tau_motor()[joint],
        }
    }

    fn info<'a>(&'a self, d: &'a Drive) -> DriveInfo<'a> {
        DriveInfo {
            joint: &d.name,
            joint_index: d.joint,
            bus: d.bus,
            interface: &self.interfaces[d.bus],
            node: d.node.node_id(),
            sample: self.sample(d.joint),
            braked: d.node.braked(),
            suppressed: d.tx.suppressed,
            view: match &d.node {
                Node::Cia402(c) => DriveView::Cia402 {
                    nmt: c.nmt(),
                    state: c.state(),
                    heartbeat_lost: c.heartbeat_lost(),
                    od: c.od(),
                },
                Node::Mit(m) => DriveView::Mit {
                    motor_mode: m.motor_mode(),
                    timed_out: m.timed_out(),
                    offset_counts: m.offset_counts(),
                },
            },
        }
    }

    /// Every drive, in configuration order.
    pub fn drives(&self) -> impl Iterator<Item = DriveInfo<'_>> + '_ {
        self.drives.iter().map(|d| self.info(d))
    }

    /// The drive of joint `name`.
    #[must_use]
    pub fn drive(&self, name: &str) -> Option<DriveInfo<'_>> {
        self.drives
            .iter()
            .find(|d| d.name == name)
            .map(|d| self.info(d))
    }

    /// Starts the simulation at t = 0: faults due at 0 fire, then every CiA 402 drive sends
    /// its boot-up frame. Called by the first [`DriveSim::handle`] if not before; later calls
    /// do nothing.
    pub fn start(&mut self, out: &mut Output<F>) {
        if self.started {
            return;
        }
        self.started = true;
        let clock = self.clock();
        for k in 0..self.drives.len() {
            self.update_feedback(k, clock.now_ns);
        }
        self.fire_faults(clock, out);
        for k in 0..self.drives.len() {
            if let Node::Cia402(c) = &mut self.drives[k].node {
                c.boot(&mut self.scratch);
            }
            self.route(k, out);
        }
    }

    /// Handles one frame received on bus `bus`. Frames that are not for a simulated node, or do
    /// not decode, are ignored. Errors only if the plant fails.
    pub fn handle(&mut self, bus: usize, frame: &F, out: &mut Output<F>) -> Result<(), Error> {
        self.start(out);
        if bus >= self.interfaces.len() {
            self.ignored += 1;
            return Ok(());
        }
        let Ok(id) = standard_id(frame) else {
            self.ignored += 1;
            return Ok(());
        };
        match id {
            nmt::NMT_ID => self.on_nmt(bus, frame, out),
            nmt::SYNC_ID => return self.on_sync(bus, frame, out),
            1..=0x7F => match self.lookup[bus][usize::from(id)] {
                Some(k) if matches!(self.drives[k].node, Node::Mit(_)) => {
                    return self.on_mit(k, frame, out)
                }
                _ => self.ignored += 1,
            },
            _ => {
                let node = (id & 0x7F) as u8;
                let base = id & 0x780;
                let cia = self.lookup[bus][usize::from(node)]
                    .filter(|&k| matches!(self.drives[k].node, Node::Cia402(_)));
                let clock = self.clock();
                match (base, cia) {
                    (pdo::RPDO1_BASE, Some(k)) => {
                        if let Node::Cia402(c) = &mut self.drives[k].node {
                            c.on_rpdo(frame);
                        }
                    }
                    (sdo::REQUEST_BASE, Some(k)) => {
                        if let Node::Cia402(c) = &mut self.drives[k].node {
                            c.on_sdo(frame, clock, &mut self.scratch);
                        }
                        self.route(k, out);
                    }
                    (nmt::HEARTBEAT_BASE, _) if node != 0 && frame.data().len() == 1 => {
                        for i in 0..self.on_bus[bus].len() {
                            let k = self.on_bus[bus][i];
                            if let Node::Cia402(c) = &mut self.drives[k].node {
                                c.on_heartbeat(node, clock, &mut self.scratch);
                            }
                            self.route(k, out);
                        }
                    }
                    _ => self.ignored += 1,
                }
            }
        }
        Ok(())
    }

    /// Wall-clock time `elapsed` passed without control cycles: runs the heartbeat producers
    /// only (see the module documentation).
    pub fn idle(&mut self, elapsed: Duration, out: &mut Output<F>) {
        self.start(out);
        let ns = u64::try_from(elapsed.as_nanos()).unwrap_or(u64::MAX);
        for k in 0..self.drives.len() {
            if let Node::Cia402(c) = &mut self.drives[k].node {
                c.on_idle(ns, &mut self.scratch);
            }
            self.route(k, out);
        }
    }

    fn on_nmt(&mut self, bus: usize, frame: &F, out: &mut Output<F>) {
        let Ok(cmd) = Nmt::decode(frame) else {
            self.ignored += 1;
            return;
        };
        let clock = self.clock();
        for i in 0..self.on_bus[bus].len() {
            let k = self.on_bus[bus][i];
            if let Node::Cia402(c) = &mut self.drives[k].node {
                if cmd.addresses(c.node_id) {
                    c.on_nmt(cmd.command, clock, &mut self.scratch);
                }
            }
            self.route(k, out);
        }
    }

    fn on_sync(&mut self, bus: usize, frame: &F, out: &mut Output<F>) -> Result<(), Error> {
        if Sync::decode(frame).is_err() {
            self.ignored += 1;
            return Ok(());
        }
        if !self.sync_mode {
            // From now on SYNC drives the cycles; the cycles of MIT rounds so far count as done.
            self.sync_mode = true;
            self.round.iter_mut().for_each(|r| *r = false);
            let n = self.cycles;
            self.bus_syncs.iter_mut().for_each(|s| *s = n);
        }
        self.bus_syncs[bus] += 1;
        if self.bus_syncs[bus] > self.cycles {
            self.advance_cycle(out)?;
        }
        let clock = self.clock();
        for i in 0..self.on_bus[bus].len() {
            let k = self.on_bus[bus][i];
            if let Node::Cia402(c) = &mut self.drives[k].node {
                c.on_sync(clock, &mut self.scratch);
            }
            self.route(k, out);
        }
        Ok(())
    }

    fn on_mit(&mut self, k: usize, frame: &F, out: &mut Output<F>) -> Result<(), Error> {
        if frame.data().len() != 8 {
            self.ignored += 1;
            return Ok(());
        }
        if !self.sync_mode && self.round[k] {
            self.advance_cycle(out)?;
            self.round.iter_mut().for_each(|r| *r = false);
        }
        if let Node::Mit(m) = &mut self.drives[k].node {
            m.on_frame(frame, &mut self.scratch);
        }
        self.route(k, out);
        if !self.sync_mode {
            self.round[k] = true;
            let complete = self
                .drives
                .iter()
                .zip(&self.round)
                .all(|(d, &r)| r || !matches!(d.node, Node::Mit(_)));
            if complete {
                self.advance_cycle(out)?;
                self.round.iter_mut().for_each(|r| *r = false);
            }
        }
        Ok(())
    }

    fn update_feedback(&mut self, k: usize, now_ns: u64) {
        let sample = self.sample(self.drives[k].joint);
        let d = &mut self.drives[k];
        let frozen = d.tx.frozen(now_ns);
        match &mut d.node {
            Node::Cia402(c) => c.update_feedback(sample, frozen),
            Node::Mit(m) => m.update_feedback(sample, frozen),
        }
    }

    fn advance_cycle(&mut self, out: &mut Output<F>) -> Result<(), Error> {
        for d in &self.drives {
            self.act[d.joint] = d.node.actuation();
            self.braked[d.joint] = d.node.braked();
        }
        self.arm.advance(self.dt, &self.act, &self.braked)?;
        self.cycles += 1;
        let clock = self.clock();
        self.delayed.retain(|x| {
            if x.at_ns <= clock.now_ns {
                out.frames.push(Outgoing {
                    bus: x.bus,
                    frame: x.frame.clone(),
                });
                false
            } else {
                true
            }
        });
        for k in 0..self.drives.len() {
            self.update_feedback(k, clock.now_ns);
        }
        self.fire_faults(clock, out);
        for k in 0..self.drives.len() {
            match &mut self.drives[k].node {
                Node::Cia402(c) => c.on_cycle(clock, self.period_ns, &mut self.scratch),
                Node::Mit(m) => m.on_cycle(self.mit_timeout, &mut self.scratch),
            }
            self.route(k, out);
        }
        Ok(())
    }

    fn fire_faults(&mut self, clock: Clock, out: &mut Output<F>) {
        for f in 0..self.faults.len() {
            let s = self.faults[f];
            if s.fired || s.at_ns > clock.now_ns {
                continue;
            }
            self.faults[f].fired = true;
            for k in 0..self.drives.len() {
                if self.drives[k].node.node_id() != s.spec.node {
                    continue;
                }
                self.apply_fault(k, s.spec, clock);
                self.route(k, out);
            }
        }
    }

    fn apply_fault(&mut self, k: usize, spec: FaultSpec, clock: Clock) {
        let o = &mut self.scratch;
        let d = &mut self.drives[k];
        if d.tx.apply(spec.kind, clock.now_ns) {
            o.ev.push(EventKind::FaultInjected { spec });
            return;
        }
        match (spec.kind, &mut d.node) {
            (FaultKind::Emcy { code }, Node::Cia402(c)) => {
                o.ev.push(EventKind::FaultInjected { spec });
                c.inject_emcy(code, clock, o);
            }
            (FaultKind::Emcy { .. }, Node::Mit(_)) => o.ev.push(EventKind::FaultIgnored {
                spec,
                reason: "EMCY needs a CiA 402 node",
            }),
            (FaultKind::Reboot, Node::Cia402(c)) => {
                o.ev.push(EventKind::FaultInjected { spec });
                c.reboot(o);
            }
            (FaultKind::Reboot, Node::Mit(m)) => {
                o.ev.push(EventKind::FaultInjected { spec });
                m.reboot(o);
            }
            _ => {}
        }
    }

    /// Sends drive `k`'s scratch frames through its transmit faults and its events to `out`.
    fn route(&mut self, k: usize, out: &mut Output<F>) {
        let now = self.now_ns();
        let t_s = self.time_s();
        let d = &mut self.drives[k];
        for tx in self.scratch.tx.drain(..) {
            let r = d.tx.route(now);
            if r == Route::Drop {
                continue;
            }
            let frame = match (
                tx.feedback,
                tx.feedback.then(|| d.tx.take_wrong_dlc()).flatten(),
            ) {
                (true, Some(dlc)) => with_dlc(&tx.frame, dlc).unwrap_or(tx.frame),
                _ => tx.frame,
            };
            match r {
                Route::Send => out.frames.push(Outgoing { bus: d.bus, frame }),
                Route::Delay(at_ns) => self.delayed.push(Delayed {
                    at_ns,
                    bus: d.bus,
                    frame,
                }),
                Route::Drop => {}
            }
        }
        for kind in self.scratch.ev.drain(..) {
            out.events.push(SimEvent {
                t_s,
                bus: d.bus,
                interface: self.interfaces[d.bus].clone(),
                node: d.node.node_id(),
                joint: d.name.clone(),
                kind,
            });
        }
    }
}
