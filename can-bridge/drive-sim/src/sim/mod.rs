//! [`DriveSim`]: the drives of a configuration and the arm they move, as one state machine.
//! Built in `setup.rs`, fed frames in `receive.rs`, advanced one period in `cycle.rs`;
//! inspected here.

mod cycle;
mod receive;
mod setup;

use embedded_can::Frame;
use rmc_can::cia402::{DriveState, NodeState, ObjectDictionary};

use crate::arm::{Actuation, Arm};
use crate::cia402_node::Cia402Node;
use crate::clock::Clock;
use crate::fault::FaultSpec;
use crate::mit_node::MitNode;
use crate::node::{JointSample, NodeOut};
use crate::tx_faults::TxFaults;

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
        /// Command timeout, control periods: the motor goes limp after more than this many
        /// periods without an impedance command.
        timeout_cycles: u32,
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
    started: bool,
    act: Vec<Actuation>,
    braked: Vec<bool>,
    scratch: NodeOut<F>,
    ignored: u64,
}

/// One simulated drive's protocol node.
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
            Self::Cia402(c) => c.actuation(),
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

/// One simulated drive: its joint, bus, protocol node and transmit-side faults.
#[derive(Debug, Clone)]
struct Drive {
    name: String,
    bus: usize,
    joint: usize,
    node: Node,
    tx: TxFaults,
}

/// A fault and when it fires.
#[derive(Debug, Clone, Copy)]
struct Scheduled {
    spec: FaultSpec,
    at_ns: u64,
    fired: bool,
}

/// A frame held back by a `delay` fault until `at_ns`.
#[derive(Debug, Clone)]
struct Delayed<F> {
    at_ns: u64,
    bus: usize,
    frame: F,
}

impl<F: Frame + Clone> DriveSim<F> {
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

    fn now_ns(&self) -> u64 {
        self.cycles.saturating_mul(self.period_ns)
    }

    fn clock(&self) -> Clock {
        Clock { cycle: self.cycles, now_ns: self.now_ns() }
    }

    fn sample(&self, joint: usize) -> JointSample {
        JointSample { q: self.arm.q()[joint], qd: self.arm.qd()[joint], tau: self.arm.tau_motor()[joint] }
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
                Node::Cia402(c) => {
                    DriveView::Cia402 { nmt: c.nmt(), state: c.state(), heartbeat_lost: c.heartbeat_lost(), od: c.od() }
                }
                Node::Mit(m) => DriveView::Mit {
                    motor_mode: m.motor_mode(),
                    timed_out: m.timed_out(),
                    offset_counts: m.offset_counts(),
                    timeout_cycles: m.timeout_cycles(),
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
        self.drives.iter().find(|d| d.name == name).map(|d| self.info(d))
    }
}
