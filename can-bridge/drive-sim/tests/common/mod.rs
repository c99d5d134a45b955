//! The test master shared by the `sim_*` tests (`mod common;` in each).
//!
//! It is written here, independently of any bridge code: it builds frames with the codecs,
//! walks the CiA 402 state machine from the statusword bits by its own table, and talks to a
//! [`DriveSim`] over in-memory buses (one [`MemoryBus`] per configured interface), pumping
//! the simulator synchronously after every frame it sends — so every test is deterministic and
//! runs without threads or wall-clock waits.
#![allow(dead_code)]

use std::time::Duration;

use rmc_can::cia402::{
    Controlword, Emcy, Heartbeat, Nmt, NmtCommand, NodeState, ObjectAddress, Rpdo1, SdoData, SdoRequest, SdoResponse,
    Statusword, Sync, Tpdo1, Tpdo2,
};
use rmc_can::frame::raw_id;
use rmc_can::mit::{MitCommand, MitRanges, MitReply, MitSpecial};
use rmc_can::transport::{Event, MemoryBus, MemoryEndpoint, Transport};
use rmc_can::{BridgeConfig, ClassicFrame};
use rmc_core::{LoadOptions, Model};
use rmc_drive_sim::{DriveSim, DriveView, Output, SimEvent, SimOptions};

pub use embedded_can::Frame as _;

/// The bundled planar 2-link arm (joints `joint1`, `joint2`).
pub fn planar2() -> Model {
    Model::from_urdf_str(rmc_core::robots::PLANAR2_URDF, &LoadOptions::default()).unwrap()
}

/// The bundled Panda with the fingers locked (7 joints).
pub fn panda() -> Model {
    let opts = LoadOptions::default().lock("panda_finger_joint1", 0.0).lock("panda_finger_joint2", 0.0);
    Model::from_urdf_str(rmc_core::robots::PANDA_URDF, &opts).unwrap()
}

#[allow(unused_imports)] // each test binary uses some of them
pub use rmc_can_fixtures::{PLANAR_CIA, PLANAR_MIT, PLANAR_MIXED, TWO_BUSES_ONE_NODE_ID};

/// Frames the master received in one step.
#[derive(Debug, Clone, Default)]
pub struct Frames(pub Vec<ClassicFrame>);

impl Frames {
    pub fn ids(&self) -> Vec<u32> {
        self.0.iter().map(|f| raw_id(f.id())).collect()
    }
    pub fn with_id(&self, id: u16) -> Vec<ClassicFrame> {
        self.0.iter().filter(|f| raw_id(f.id()) == u32::from(id)).copied().collect()
    }
    pub fn tpdo1(&self, node: u8) -> Option<Tpdo1> {
        self.with_id(0x180 + u16::from(node)).first().and_then(|f| Tpdo1::decode(node, f).ok())
    }
    pub fn tpdo2(&self, node: u8) -> Option<Tpdo2> {
        self.with_id(0x280 + u16::from(node)).first().and_then(|f| Tpdo2::decode(node, f).ok())
    }
    pub fn emcys(&self, node: u8) -> Vec<Emcy> {
        self.with_id(0x80 + u16::from(node)).iter().filter_map(|f| Emcy::decode(node, f).ok()).collect()
    }
    pub fn heartbeats(&self, node: u8) -> Vec<NodeState> {
        self.with_id(0x700 + u16::from(node))
            .iter()
            .filter_map(|f| Heartbeat::decode(node, f).ok().map(|h| h.state))
            .collect()
    }
    pub fn mit_replies(&self, master_id: u16) -> Vec<ClassicFrame> {
        self.with_id(master_id)
    }
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

/// A CiA 402 state as the master reads it from statusword bits 0–3, 5, 6 (own table).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Seen {
    NotReady,
    SwitchOnDisabled,
    Ready,
    SwitchedOn,
    Enabled,
    QuickStop,
    FaultReaction,
    Fault,
    Unknown,
}

pub fn seen(sw: Statusword) -> Seen {
    let s = sw.0;
    match (s & 0x4F, s & 0x6F) {
        (0x00, _) => Seen::NotReady,
        (0x40, _) => Seen::SwitchOnDisabled,
        (_, 0x21) => Seen::Ready,
        (_, 0x23) => Seen::SwitchedOn,
        (_, 0x27) => Seen::Enabled,
        (_, 0x07) => Seen::QuickStop,
        (0x0F, _) => Seen::FaultReaction,
        (0x08, _) => Seen::Fault,
        _ => Seen::Unknown,
    }
}

/// The master's next controlword toward operation enabled (its own sequence: shutdown 0x06,
/// switch on 0x07, enable 0x0F; from fault 0x00 then the 0x80 edge; from quick stop 0x00).
pub fn toward_enabled(state: Seen, last: u16) -> u16 {
    match state {
        Seen::SwitchOnDisabled => 0x06,
        Seen::Ready => 0x07,
        Seen::SwitchedOn | Seen::Enabled => 0x0F,
        Seen::Fault if last & 0x80 == 0 => 0x80,
        _ => 0x00,
    }
}

/// The simulator on in-memory buses, and the master's endpoints.
pub struct Bench {
    pub sim: DriveSim<ClassicFrame>,
    buses: Vec<MemoryBus>,
    sim_eps: Vec<MemoryEndpoint>,
    pub master: Vec<MemoryEndpoint>,
    pub events: Vec<SimEvent>,
    out: Output<ClassicFrame>,
}

impl Bench {
    pub fn new(model: &Model, cfg: &str, opts: SimOptions) -> Self {
        let cfg = BridgeConfig::from_toml_str(cfg).unwrap();
        Self::from_config(model, &cfg, opts)
    }

    pub fn from_config(model: &Model, cfg: &BridgeConfig, opts: SimOptions) -> Self {
        let sim = DriveSim::new(model, cfg, &opts).unwrap();
        let buses: Vec<MemoryBus> = cfg.buses.iter().map(|_| MemoryBus::new()).collect();
        let sim_eps = buses.iter().map(|b| b.endpoint().unwrap()).collect();
        let master = buses.iter().map(|b| b.endpoint().unwrap()).collect();
        let mut b = Self { sim, buses, sim_eps, master, events: Vec::new(), out: Output::new() };
        b.sim.start(&mut b.out);
        b.flush();
        b
    }

    fn flush(&mut self) {
        for o in self.out.frames.drain(..) {
            self.sim_eps[o.bus].send(&o.frame).unwrap();
        }
        self.events.append(&mut self.out.events);
    }

    /// Delivers everything queued for the simulator, in order, bus by bus.
    pub fn pump(&mut self) {
        for b in 0..self.sim_eps.len() {
            while let Some(e) = self.sim_eps[b].receive(Duration::ZERO).unwrap() {
                if let Event::Frame { frame, .. } = e {
                    self.sim.handle(b, &frame, &mut self.out).unwrap();
                    self.flush();
                }
            }
        }
    }

    /// Sends a frame on bus `bus` and lets the simulator react.
    pub fn send(&mut self, bus: usize, f: ClassicFrame) {
        self.master[bus].send(&f).unwrap();
        self.pump();
    }

    /// Everything the master received on bus `bus` since the last call.
    pub fn recv(&mut self, bus: usize) -> Frames {
        let mut v = Vec::new();
        while let Some(e) = self.master[bus].receive(Duration::ZERO).unwrap() {
            if let Event::Frame { frame, .. } = e {
                v.push(frame);
            }
        }
        Frames(v)
    }

    /// Wall-clock idle time for the simulator (no cycles).
    pub fn idle(&mut self, d: Duration) {
        self.sim.idle(d, &mut self.out);
        self.flush();
    }

    pub fn events_text(&self) -> Vec<String> {
        self.events.iter().map(ToString::to_string).collect()
    }

    pub fn nmt(&mut self, bus: usize, command: NmtCommand, node: u8) {
        let f = Nmt { command, node_id: node }.encode().unwrap();
        self.send(bus, f);
    }

    pub fn sync(&mut self, bus: usize) {
        self.send(bus, Sync::default().encode().unwrap());
    }

    pub fn rpdo(&mut self, bus: usize, node: u8, cw: u16, torque_permille: i16) {
        let f = Rpdo1 { controlword: Controlword(cw), target_torque: torque_permille }.encode(node).unwrap();
        self.send(bus, f);
    }

    pub fn heartbeat(&mut self, bus: usize, node: u8, state: NodeState) {
        self.send(bus, Heartbeat { node_id: node, state }.encode().unwrap());
    }

    /// An expedited SDO transfer; `Err` for aborts and wrong answers, `Ok(None)` for a write.
    pub fn sdo(&mut self, bus: usize, node: u8, req: SdoRequest) -> Result<Option<SdoData>, String> {
        self.send(bus, req.encode(node).unwrap());
        let frames = self.recv(bus);
        let resp = frames
            .with_id(0x580 + u16::from(node))
            .first()
            .map(|f| SdoResponse::decode(node, f))
            .ok_or_else(|| "no SDO response".to_string())?
            .map_err(|e| e.to_string())?;
        resp.answer_to(&req).map_err(|e| e.to_string())
    }

    pub fn sdo_read(&mut self, bus: usize, node: u8, index: u16, sub: u8) -> Result<SdoData, String> {
        self.sdo(bus, node, SdoRequest::Read { address: ObjectAddress::new(index, sub) })?
            .ok_or_else(|| "write ack to a read".to_string())
    }

    pub fn sdo_write(&mut self, bus: usize, node: u8, index: u16, sub: u8, data: SdoData) -> Result<(), String> {
        self.sdo(bus, node, SdoRequest::Write { address: ObjectAddress::new(index, sub), data }).map(|_| ())
    }

    /// One CiA 402 cycle on bus `bus`: RPDO1 for each `(node, controlword, torque ‰)`, then
    /// SYNC; returns what came back.
    pub fn cycle(&mut self, bus: usize, rpdos: &[(u8, u16, i16)]) -> Frames {
        for &(node, cw, t) in rpdos {
            self.rpdo(bus, node, cw, t);
        }
        self.sync(bus);
        self.recv(bus)
    }

    /// Sets CST mode, NMT start, and walks the nodes to operation enabled (torque 0); returns
    /// the number of cycles it took. Panics after 10.
    pub fn enable(&mut self, bus: usize, nodes: &[u8]) -> usize {
        for &n in nodes {
            self.sdo_write(bus, n, 0x6060, 0, SdoData::i8(10)).unwrap();
        }
        self.nmt(bus, NmtCommand::Start, 0);
        self.recv(bus);
        let mut cws = vec![0u16; nodes.len()];
        let mut states = vec![Seen::Unknown; nodes.len()];
        for k in 0..10 {
            let rp: Vec<(u8, u16, i16)> = nodes.iter().zip(&cws).map(|(&n, &cw)| (n, cw, 0)).collect();
            let f = self.cycle(bus, &rp);
            for (i, &n) in nodes.iter().enumerate() {
                states[i] = seen(f.tpdo1(n).expect("TPDO1 at every SYNC").statusword);
                cws[i] = toward_enabled(states[i], cws[i]);
            }
            if states.iter().all(|&s| s == Seen::Enabled) {
                return k + 1;
            }
        }
        panic!("not enabled: {states:?}");
    }

    /// MIT: sends frame `f` on `bus`, returns the replies of motor `id` on `master_id`
    /// (decoded with `ranges`) and how many frames arrived in all.
    pub fn mit(
        &mut self,
        bus: usize,
        f: ClassicFrame,
        id: u8,
        master_id: u16,
        ranges: &MitRanges,
    ) -> (Vec<MitReply>, usize) {
        self.send(bus, f);
        let frames = self.recv(bus);
        let replies = frames
            .mit_replies(master_id)
            .iter()
            .filter_map(|f| MitReply::decode(id, master_id, f, ranges).ok())
            .collect();
        (replies, frames.0.len())
    }

    pub fn q(&self, joint: &str) -> f64 {
        self.sim.drive(joint).unwrap().sample.q
    }

    pub fn braked(&self, joint: &str) -> bool {
        self.sim.drive(joint).unwrap().braked
    }

    pub fn view(&self, joint: &str) -> DriveView<'_> {
        self.sim.drive(joint).unwrap().view
    }
}

/// An MIT special frame for motor `id`.
pub fn special(s: MitSpecial, id: u8) -> ClassicFrame {
    s.encode(id).unwrap()
}

/// An MIT command frame.
pub fn mit_cmd(c: MitCommand, id: u8, r: &MitRanges) -> ClassicFrame {
    c.encode(id, r).unwrap()
}
