//! The test rig shared by the bridge's tests (`mod common;` in each): a [`Master`] and a
//! [`DriveSim`] joined by `rmc-can`'s in-memory buses (one [`MemoryBus`] per configured
//! interface), with simulated time. Every step polls the master at `now`, then pumps frames
//! both ways until the buses are quiet, then moves `now` to the master's next deadline — so
//! every test is deterministic, runs without threads or wall-clock waits, and counts cycles.
#![allow(dead_code)]

use std::time::Duration;

use rmc_bridge::{BusEvent, BusFrames, Master, MasterOptions, Phase, Reference};
use rmc_can::transport::{Event, MemoryBus, MemoryEndpoint, Transport};
use rmc_can::{BridgeConfig, ClassicFrame};
use rmc_core::control::setup::ControllerSetup;
use rmc_core::control::{Controller, LawKind};
use rmc_core::{LoadOptions, Model};
use rmc_drive_sim::{DriveSim, Output, SimEvent, SimOptions};

pub use embedded_can::Frame as _;
#[allow(unused_imports)]
pub use rmc_can_fixtures::{PANDA_BRIDGE, PLANAR_CIA, PLANAR_MIT, PLANAR_MIXED};

/// The bundled planar 2-link arm (joints `joint1`, `joint2`).
pub fn planar2() -> Model {
    Model::from_urdf_str(rmc_core::robots::PLANAR2_URDF, &LoadOptions::default()).unwrap()
}

/// The bundled Panda with the fingers locked (7 joints).
pub fn panda() -> Model {
    let opts = LoadOptions::default().lock("panda_finger_joint1", 0.0).lock("panda_finger_joint2", 0.0);
    Model::from_urdf_str(rmc_core::robots::PANDA_URDF, &opts).unwrap()
}

/// The Panda's "ready" pose: inside every soft limit, joint 2 loaded by gravity.
pub const PANDA_READY: [f64; 7] = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];

/// A controller of `law` at the configuration's rate, built as `rmc sim` builds it.
pub fn controller(model: &Model, cfg: &BridgeConfig, law: LawKind) -> Controller {
    setup(cfg, law).build(model, None).unwrap()
}

/// The set-up of [`controller`].
pub fn setup(cfg: &BridgeConfig, law: LawKind) -> ControllerSetup {
    ControllerSetup::new(law, f64::from(cfg.master.rate_hz))
}

/// Simulator options for tests: no torque lag unless asked, the given initial pose.
pub fn sim_options(q0: Option<Vec<f64>>) -> SimOptions {
    SimOptions { q0, ..SimOptions::default() }
}

/// A frame the master sent, with the cycle count at the time.
#[derive(Debug, Clone, Copy)]
pub struct Sent {
    /// Master cycles at the time.
    pub cycle: u64,
    /// Bus.
    pub bus: usize,
    /// The frame.
    pub frame: ClassicFrame,
}

/// Master + simulator on in-memory buses.
pub struct Rig {
    pub master: Master,
    pub sim: DriveSim<ClassicFrame>,
    pub cfg: BridgeConfig,
    buses: Vec<MemoryBus>,
    m_ep: Vec<MemoryEndpoint>,
    s_ep: Vec<MemoryEndpoint>,
    out: BusFrames,
    sim_out: Output<ClassicFrame>,
    /// Simulated time, ns.
    pub now: u64,
    /// Every frame the master sent (when `log` is on).
    pub sent: Vec<Sent>,
    /// The simulator's events.
    pub events: Vec<SimEvent>,
    /// Every frame the master received (when `log` is on).
    pub received: Vec<Sent>,
    /// Whether to log frames and events.
    pub log: bool,
    /// Steps so far.
    pub steps: u64,
    /// Allocations made inside the master's calls (`poll`, `on_frame`, `next_deadline_ns`), counted
    /// when the test binary installs `rmc_test_support::Counting`.
    pub master_allocs: usize,
}

impl Rig {
    /// A rig for `master_cfg` (the master's view) and `sim_cfg` (the simulated drives').
    pub fn with_configs(
        model: &Model,
        master_cfg: &BridgeConfig,
        sim_cfg: &BridgeConfig,
        controller: Controller,
        reference: Reference,
        opts: MasterOptions,
        sim_opts: SimOptions,
    ) -> Self {
        let master = Master::new(master_cfg, model, controller, reference, opts).unwrap();
        let sim = DriveSim::new(model, sim_cfg, &sim_opts).unwrap();
        let buses: Vec<MemoryBus> = master_cfg.buses.iter().map(|_| MemoryBus::new()).collect();
        let m_ep = buses.iter().map(|b| b.endpoint().unwrap()).collect();
        let s_ep = buses.iter().map(|b| b.endpoint().unwrap()).collect();
        Self {
            out: BusFrames::for_config(master_cfg),
            master,
            sim,
            cfg: master_cfg.clone(),
            buses,
            m_ep,
            s_ep,
            sim_out: Output::new(),
            now: 0,
            sent: Vec::new(),
            events: Vec::new(),
            received: Vec::new(),
            log: true,
            steps: 0,
            master_allocs: 0,
        }
    }

    /// A rig with one configuration for both sides and a computed-torque controller.
    pub fn new(model: &Model, cfg_text: &str, reference: Reference, sim_opts: SimOptions) -> Self {
        let cfg = BridgeConfig::from_toml_str(cfg_text).unwrap();
        let c = controller(model, &cfg, LawKind::ComputedTorque);
        Self::with_configs(model, &cfg, &cfg, c, reference, MasterOptions::default(), sim_opts)
    }

    /// Master frames out → simulator → its frames → master, and master polls, until quiet.
    pub fn pump(&mut self) {
        for _ in 0..1000 {
            let mut moved = false;
            for (b, f) in self.out.iter() {
                if self.log {
                    self.sent.push(Sent { cycle: self.master.counters().cycles, bus: b, frame: *f });
                }
                self.m_ep[b].send(f).unwrap();
            }
            self.out.clear();
            for b in 0..self.s_ep.len() {
                while let Some(ev) = self.s_ep[b].receive(Duration::ZERO).unwrap() {
                    if let Event::Frame { frame, .. } = ev {
                        self.sim.handle(b, &frame, &mut self.sim_out).unwrap();
                        moved = true;
                    }
                }
            }
            for o in self.sim_out.frames.drain(..) {
                self.s_ep[o.bus].send(&o.frame).unwrap();
            }
            if self.log {
                self.events.append(&mut self.sim_out.events);
            } else {
                self.sim_out.events.clear();
            }
            for b in 0..self.m_ep.len() {
                while let Some(ev) = self.m_ep[b].receive(Duration::ZERO).unwrap() {
                    if let (true, Event::Frame { frame, .. }) = (self.log, &ev) {
                        self.received.push(Sent { cycle: self.master.counters().cycles, bus: b, frame: *frame });
                    }
                    let (master, now) = (&mut self.master, self.now);
                    self.master_allocs += rmc_test_support::allocations(|| match ev {
                        Event::Frame { frame, .. } => master.on_frame(b, &frame, now),
                        Event::BusError { report, .. } => master.bus_event(b, BusEvent::from_report(&report)),
                    });
                    moved = true;
                }
            }
            self.poll_counted();
            if !moved && self.out.is_empty() {
                return;
            }
        }
        panic!("the buses never went quiet");
    }

    /// One step: poll at `now`, pump, then move `now` to the next deadline (the simulator's
    /// idle time while it is not SYNC-driven).
    pub fn step(&mut self) -> Phase {
        self.poll_counted();
        self.pump();
        self.steps += 1;
        let master = &self.master;
        let mut next = 0;
        self.master_allocs += rmc_test_support::allocations(|| next = master.next_deadline_ns());
        if next == u64::MAX {
            return self.master.phase();
        }
        let next = next.max(self.now + 1);
        if !self.sim.sync_driven() {
            self.sim.idle(Duration::from_nanos(next - self.now), &mut self.sim_out);
        }
        self.now = next;
        self.master.phase()
    }

    fn poll_counted(&mut self) {
        let (master, out, now) = (&mut self.master, &mut self.out, self.now);
        self.master_allocs += rmc_test_support::allocations(|| master.poll(now, out));
    }

    /// Runs `n` master cycles, calling `f` once after each (with the master's last cycle record
    /// and the simulator as they are then).
    pub fn each_cycle(&mut self, n: u64, mut f: impl FnMut(&Rig)) {
        let mut last = self.master.counters().cycles;
        let target = last + n;
        for _ in 0..(20 * n + 100) {
            if self.master.phase().is_done() || last >= target {
                return;
            }
            self.step();
            let c = self.master.counters().cycles;
            if c != last {
                last = c;
                f(self);
            }
        }
    }

    /// Steps until `until` holds (checked after every step) or the master is done; at most
    /// `max_steps`. Returns whether `until` held.
    pub fn run_until(&mut self, max_steps: u64, mut until: impl FnMut(&Rig) -> bool) -> bool {
        for _ in 0..max_steps {
            if until(self) {
                return true;
            }
            if self.master.phase().is_done() {
                return until(self);
            }
            self.step();
        }
        until(self)
    }

    /// Steps until `n` more master cycles have run (or the master is done).
    pub fn run_cycles(&mut self, n: u64) {
        let target = self.master.counters().cycles + n;
        self.run_until(20 * n + 100, |r| r.master.counters().cycles >= target);
    }

    /// Steps until running; panics with the report if the master fails.
    pub fn start(&mut self) {
        let ok = self.run_until(200_000, |r| r.master.phase() == Phase::Running);
        assert!(ok, "not running: {:?} {:?}", self.master.phase(), self.master.exit_report().map(|r| r.to_string()));
    }

    /// Steps until done.
    pub fn finish(&mut self) -> Phase {
        self.run_until(200_000, |r| r.master.phase().is_done());
        self.master.phase()
    }

    /// Hands `frame` to the simulated drives on bus `b` as if another node had sent it (their
    /// answers go to the master as usual).
    pub fn send_to_sim(&mut self, b: usize, frame: ClassicFrame) {
        self.sim.handle(b, &frame, &mut self.sim_out).unwrap();
        self.pump();
    }

    /// Injects a bus error event on bus `b` (as the transport would deliver it).
    pub fn bus_event(&mut self, b: usize, e: BusEvent) {
        self.master.bus_event(b, e);
    }

    /// The master's frames with raw id `id` sent at or after cycle `from`.
    pub fn sent_with_id(&self, id: u32, from: u64) -> Vec<Sent> {
        self.sent.iter().filter(|s| s.cycle >= from && s.frame.raw_id() == id).copied().collect()
    }
}
