//! Building a [`DriveSim`]: the configuration checked against the arm and the faults against
//! the configuration, one drive per configured joint, the arm, the bus lookup tables, the fault
//! schedule.

use embedded_can::Frame;
use rmc_can::config::{BridgeConfig, JointConfig, JointProtocol, MitParams, Protocol};
use rmc_core::{crba, Model, Workspace};

use super::{Drive, DriveSim, Node, Scheduled};
use crate::arm::{Actuation, Arm};
use crate::cia402_node::{Cia402Node, DriveParams};
use crate::clock::NS_PER_MS;
use crate::error::Error;
use crate::fault::{FaultKind, FaultSpec};
use crate::mit_node::MitNode;
use crate::node::NodeOut;
use crate::options::SimOptions;
use crate::tx_faults::TxFaults;

impl<F: Frame + Clone> DriveSim<F> {
    /// The simulator of `cfg` on arm `model`, with the faults of `opts`. Validates `cfg`
    /// against the model's movable joints and the faults against `cfg`; every configured joint
    /// drives the model joint of its name.
    pub fn new(model: &Model, cfg: &BridgeConfig, opts: &SimOptions) -> Result<Self, Error> {
        opts.check()?;
        let names = model.joint_names();
        cfg.validate(&names).map_err(|source| Error::Config { source })?;
        check_faults(cfg, &opts.faults)?;
        let n = model.nv();
        let period_ns = (1e9 / f64::from(cfg.master.rate_hz)).round().max(1.0) as u64;
        let dt = period_ns as f64 * 1e-9;
        let q0 = initial_positions(model, opts)?;
        let interfaces: Vec<String> = cfg.buses.iter().map(|b| b.interface.clone()).collect();
        let inertia = joint_inertias(model, &q0)?;
        let mit =
            MitTimeout { period_ns, option: opts.mit_timeout_cycles, fallback: cfg.safety.feedback_timeout_cycles };
        let drives = cfg
            .joints
            .iter()
            .map(|j| drive(j, &names, &interfaces, opts, &inertia, mit))
            .collect::<Result<Vec<_>, _>>()?;
        let mut hold = vec![0.0; n];
        for (j, d) in cfg.joints.iter().zip(&drives) {
            hold[d.joint] = opts.brake_torque_ratio * j.max_torque_nm;
        }
        let substeps = opts.substeps_for(dt);
        let arm = Arm::new(model, opts.integrator, &q0, opts.torque_lag_s, substeps, &hold)?;
        let (lookup, on_bus) = bus_tables(interfaces.len(), &drives);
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
            faults: schedule(&opts.faults),
            delayed: Vec::new(),
            started: false,
            act: vec![Actuation::Torque(0.0); n],
            braked: vec![true; n],
            scratch: NodeOut::new(),
            ignored: 0,
        })
    }
}

/// Checks that every fault targets a configured node, and EMCY faults a CiA 402 node.
fn check_faults(cfg: &BridgeConfig, faults: &[FaultSpec]) -> Result<(), Error> {
    for f in faults {
        if !cfg.joints.iter().any(|j| j.node_id == f.node) {
            return Err(Error::FaultTarget { spec: f.to_string(), reason: format!("no joint has node id {}", f.node) });
        }
        if matches!(f.kind, FaultKind::Emcy { .. })
            && !cfg.joints.iter().any(|j| j.node_id == f.node && j.protocol_kind() == Protocol::Cia402)
        {
            return Err(Error::FaultTarget { spec: f.to_string(), reason: "EMCY needs a CiA 402 node".into() });
        }
    }
    Ok(())
}

/// The initial joint positions: the options' (one per joint), or 0 clamped into each joint's
/// limits.
fn initial_positions(model: &Model, opts: &SimOptions) -> Result<Vec<f64>, Error> {
    let n = model.nv();
    Ok(match &opts.q0 {
        Some(q0) if q0.len() != n => return Err(Error::InitialPositions { expected: n, actual: q0.len() }),
        Some(q0) => q0.clone(),
        None => model
            .joints()
            .iter()
            .map(|j| {
                let (lo, hi) = (j.limits().lower, j.limits().upper);
                if lo.is_finite() && hi.is_finite() && lo <= hi {
                    0.0f64.clamp(lo, hi)
                } else {
                    0.0
                }
            })
            .collect(),
    })
}

/// The simulated drive of joint `j`: the model joint of its name (`names`), its bus index in
/// `interfaces`, its protocol node.
fn drive(
    j: &JointConfig,
    names: &[String],
    interfaces: &[String],
    opts: &SimOptions,
    inertia: &[f64],
    mit: MitTimeout,
) -> Result<Drive, Error> {
    let joint = names
        .iter()
        .position(|m| m == &j.name)
        .ok_or_else(|| Error::Joint { joint: j.name.clone(), reason: "not a movable joint of the model".into() })?;
    let bus = interfaces
        .iter()
        .position(|i| i == &j.bus)
        .ok_or_else(|| Error::Joint { joint: j.name.clone(), reason: format!("bus `{}` is not declared", j.bus) })?;
    let node = match j.protocol {
        JointProtocol::Cia402(_) => {
            let s = j
                .cia402_scaling()
                .ok_or_else(|| Error::Joint { joint: j.name.clone(), reason: "no CiA 402 scaling".into() })?;
            let p = DriveParams {
                brake_release_ns: (opts.brake_release_ms * 1e6).round() as u64,
                brake_engage_ns: (opts.brake_engage_ms * 1e6).round() as u64,
                inertia: inertia[joint],
                cst_stop: opts.cst_stop,
            };
            Node::Cia402(Cia402Node::new(j.node_id, s, p))
        }
        JointProtocol::Mit(p) => {
            let s = j
                .mit_scaling()
                .ok_or_else(|| Error::Joint { joint: j.name.clone(), reason: "invalid MIT ranges".into() })?;
            Node::Mit(MitNode::new(j.node_id, p.master_id, s, mit.cycles(&p)))
        }
    };
    Ok(Drive { name: j.name.clone(), bus, joint, node, tx: TxFaults::default() })
}

/// Where an MIT motor's command timeout comes from.
#[derive(Debug, Clone, Copy)]
struct MitTimeout {
    /// The control period, ns.
    period_ns: u64,
    /// `--mit-timeout-cycles` ([`SimOptions::mit_timeout_cycles`]): overrides everything.
    option: Option<u32>,
    /// `[safety] feedback_timeout_cycles`: for a joint without `command_timeout_ms`.
    fallback: u32,
}

impl MitTimeout {
    /// The command timeout of a motor with parameters `p`, control periods (≥ 1): the option,
    /// else ⌈command_timeout_ms / period⌉ (the motor times out at the first period boundary at
    /// or after its configured time), else the fallback.
    fn cycles(self, p: &MitParams) -> u32 {
        let from_ms = |ms: u32| {
            let periods = (u64::from(ms) * NS_PER_MS).div_ceil(self.period_ns.max(1));
            u32::try_from(periods).unwrap_or(u32::MAX)
        };
        self.option.or_else(|| p.command_timeout_ms.map(from_ms)).unwrap_or(self.fallback).max(1)
    }
}

/// Each joint's inertia at `q0` with the other joints held (the diagonal of the inertia matrix
/// plus armature), kg·m²: what a CiA 402 drive's stop controller is tuned for.
fn joint_inertias(model: &Model, q0: &[f64]) -> Result<Vec<f64>, Error> {
    let mut ws = Workspace::new(model);
    let m = crba(model, &mut ws, q0)?;
    Ok((0..model.nv()).map(|i| m[(i, i)] + model.joint(i).drive().armature).collect())
}

/// Per bus: the drive of each node id (`lookup[bus][node]`), and the drives on it in order.
fn bus_tables(buses: usize, drives: &[Drive]) -> (Vec<Vec<Option<usize>>>, Vec<Vec<usize>>) {
    let mut lookup = vec![vec![None; 128]; buses];
    let mut on_bus = vec![Vec::new(); buses];
    for (k, d) in drives.iter().enumerate() {
        lookup[d.bus][usize::from(d.node.node_id() & 0x7F)] = Some(k);
        on_bus[d.bus].push(k);
    }
    (lookup, on_bus)
}

/// The faults with their simulated firing times, ns.
fn schedule(faults: &[FaultSpec]) -> Vec<Scheduled> {
    faults
        .iter()
        .map(|&spec| Scheduled { spec, at_ns: (spec.at_s * 1e9).round().max(0.0) as u64, fired: false })
        .collect()
}
