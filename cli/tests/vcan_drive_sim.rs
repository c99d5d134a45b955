//! `rmc drive-sim` on real SocketCAN buses (kernel vcan), driven by an independent test master
//! written here on `rmc_can`'s SocketCAN transport.
//!
//! Ignored by default; `tests/vcan/run-suite.sh` runs it where vcan0..vcan3 are up (a QEMU
//! guest if the host kernel has no vcan). It starts the `rmc` binary as a child process
//! (`CARGO_BIN_EXE_rmc`: cargo builds it with this test, in the same target dir and profile).
//!
//! Buses: the 3rd and 4th of `RMC_VCAN_IFACES` (default vcan2 = CiA 402 node 10, vcan3 = MIT
//! motor 11), away from the smoke tests; exact receive filters on the drive's ids.
//!
//! The master counts SYNC cycles, never milliseconds: the simulator's time is one period per
//! SYNC, so the checks hold however slow the (emulated) host is. Waits are bounded by a number of
//! poll attempts of generous length.
#![cfg(target_os = "linux")]
// `u64::is_multiple_of` needs Rust 1.87; the workspace supports 1.85.
#![allow(clippy::manual_is_multiple_of)]

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use embedded_can::Frame as _;
use rmc_can::cia402::{
    sdo, Controlword, Emcy, Heartbeat, Nmt, NmtCommand, NodeState, ObjectAddress, Rpdo1, SdoData, SdoRequest,
    SdoResponse, Statusword, Sync, Tpdo1, Tpdo2,
};
use rmc_can::frame::raw_id;
use rmc_can::mit::{MitCommand, MitRanges, MitReply, MitScaling, MitSpecial};
use rmc_can::transport::socketcan::SocketCanTransport;
use rmc_can::transport::{Event, Filter, Transport};
use rmc_can::BridgeConfig;

type F = <SocketCanTransport as Transport>::Frame;

const NODE: u8 = 10;
const MOTOR: u8 = 11;
const MIT_MASTER_ID: u16 = 0x7E;
const MASTER_NODE: u8 = 127;
/// The master's heartbeat period, in cycles (50 ms at 1 kHz).
const HB_CYCLES: u64 = 50;
/// The EMCY fault: simulated time 0.55 s = cycle 550.
const EMCY_CYCLE: u64 = 550;
/// One receive poll.
const POLL: Duration = Duration::from_millis(250);
/// Polls without any frame before giving up on an expected one (~25 s; the guest is slow).
const MAX_EMPTY_POLLS: u32 = 100;
/// Polls for the child's boot-up and exit (process start costs up to 2 s in the guest).
const START_POLLS: u32 = 240;

fn buses() -> (String, String) {
    let list = std::env::var("RMC_VCAN_IFACES").unwrap_or_else(|_| "vcan0 vcan1 vcan2 vcan3".into());
    let v: Vec<&str> = list.split_whitespace().collect();
    match v.len() {
        0 => ("vcan2".into(), "vcan3".into()),
        1 => (v[0].into(), v[0].into()),
        2 | 3 => (v[0].into(), v[1].into()),
        _ => (v[2].into(), v[3].into()),
    }
}

fn config(bus_a: &str, bus_b: &str) -> String {
    format!(
        r#"
[master]
node_id = {MASTER_NODE}
heartbeat_ms = 50
rate_hz = 1000

[safety]
feedback_timeout_cycles = 3

[[bus]]
interface = "{bus_a}"

[[bus]]
interface = "{bus_b}"

[[joint]]
name = "joint1"
bus = "{bus_a}"
protocol = "cia402"
node_id = {NODE}
gear_ratio = 50.0
max_torque_nm = 100.0
rated_torque_mnm = 1000
counts_per_rad = 651.8986469044033

[[joint]]
name = "joint2"
bus = "{bus_b}"
protocol = "mit"
node_id = {MOTOR}
gear_ratio = 2.0
direction = -1
max_torque_nm = 50.0
p_max = 12.5
v_max = 50.0
t_max = 30.0
master_id = 0x{MIT_MASTER_ID:X}
"#
    )
}

/// The drive-sim child: killed if the test fails, its stderr collected.
struct DriveSim {
    child: Child,
    log: Arc<Mutex<Vec<String>>>,
}

impl DriveSim {
    fn spawn(config: &Path, faults: &[&str]) -> Self {
        let urdf = Path::new(env!("CARGO_MANIFEST_DIR")).join("../core/robots/planar2.urdf");
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_rmc"));
        cmd.arg("drive-sim").arg("--config").arg(config).arg("--urdf").arg(&urdf);
        // 2 sub-steps of 0.5 ms instead of 4: the debug-built physics costs ~0.5 ms a cycle on
        // the host and ~25 times that in the TCG guest.
        cmd.args(["--substeps", "2"]);
        // No brake delays: the phases below time the brake model itself (the delays and the
        // stop reactions are tested on the in-memory bus, can-bridge/drive-sim/tests/).
        cmd.args(["--brake-release-ms", "0", "--brake-engage-ms", "0"]);
        for f in faults {
            cmd.arg("--fault").arg(f);
        }
        let mut child = cmd
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap_or_else(|e| panic!("cannot start {:?}: {e}", cmd.get_program()));
        let log = Arc::new(Mutex::new(Vec::new()));
        if let Some(err) = child.stderr.take() {
            let log = Arc::clone(&log);
            std::thread::spawn(move || {
                for line in BufReader::new(err).lines().map_while(Result::ok) {
                    if let Ok(mut l) = log.lock() {
                        l.push(line);
                    }
                }
            });
        }
        Self { child, log }
    }

    fn log(&self) -> String {
        self.log.lock().map(|l| l.join("\n")).unwrap_or_default()
    }

    /// SIGTERM, then waits (bounded) for the exit; returns the exit code.
    fn terminate(&mut self) -> Option<i32> {
        let pid = libc::pid_t::try_from(self.child.id()).expect("pid");
        // SAFETY: sending a signal to our own child process.
        unsafe { libc::kill(pid, libc::SIGTERM) };
        for _ in 0..START_POLLS {
            if let Ok(Some(status)) = self.child.try_wait() {
                return status.code();
            }
            std::thread::sleep(POLL);
        }
        None
    }
}

impl Drop for DriveSim {
    fn drop(&mut self) {
        if let Ok(None) = self.child.try_wait() {
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
    }
}

/// What the master received in one SYNC cycle.
#[derive(Debug, Default)]
struct Cycle {
    n: u64,
    t1: Tpdo1,
    t2: Tpdo2,
    emcy: Vec<Emcy>,
    hb: Vec<NodeState>,
}

/// The test master.
struct Master {
    cia: SocketCanTransport,
    mit: SocketCanTransport,
    ranges: MitRanges,
    scaling: MitScaling,
    /// SYNCs sent = the simulator's cycles.
    n: u64,
    heartbeat: bool,
    hb_cycles: Vec<u64>,
    sim: DriveSim,
}

impl Master {
    fn fail(&self, what: &str) -> ! {
        panic!("{what} (after {} SYNC cycles)\n--- rmc drive-sim stderr ---\n{}", self.n, self.sim.log())
    }

    fn send_cia(&mut self, f: Result<F, rmc_can::CodecError>) {
        let f = f.unwrap_or_else(|e| self.fail(&format!("encode: {e}")));
        if let Err(e) = self.cia.send(&f) {
            self.fail(&format!("send: {e}"));
        }
    }

    /// Next frame on the CiA bus, bounded.
    fn next_cia(&mut self, what: &str) -> F {
        for _ in 0..MAX_EMPTY_POLLS {
            match self.cia.receive(POLL) {
                Ok(Some(Event::Frame { frame, .. })) => return frame,
                Ok(_) => {}
                Err(e) => self.fail(&format!("receive: {e}")),
            }
        }
        self.fail(&format!("no frame while waiting for {what}"))
    }

    fn sdo(&mut self, req: SdoRequest) -> Result<Option<SdoData>, String> {
        self.send_cia(req.encode(NODE));
        loop {
            let f = self.next_cia("an SDO response");
            if raw_id(f.id()) == 0x580 + u32::from(NODE) {
                let r = SdoResponse::decode(NODE, &f).map_err(|e| e.to_string())?;
                return r.answer_to(&req).map_err(|e| e.to_string());
            }
        }
    }

    fn sdo_read(&mut self, index: u16, sub: u8) -> SdoData {
        let r = self.sdo(SdoRequest::Read { address: ObjectAddress::new(index, sub) });
        match r {
            Ok(Some(d)) => d,
            other => self.fail(&format!("SDO read 0x{index:04X}:{sub}: {other:?}")),
        }
    }

    fn sdo_write(&mut self, index: u16, sub: u8, data: SdoData) -> Result<(), String> {
        self.sdo(SdoRequest::Write { address: ObjectAddress::new(index, sub), data }).map(|_| ())
    }

    /// RPDO1 + SYNC (and the master heartbeat every HB_CYCLES), then TPDO1 + TPDO2.
    fn cycle(&mut self, cw: u16, torque_pm: i16) -> Cycle {
        if self.heartbeat && self.n % HB_CYCLES == 0 {
            self.send_cia(Heartbeat { node_id: MASTER_NODE, state: NodeState::Operational }.encode());
        }
        self.send_cia(Rpdo1 { controlword: Controlword(cw), target_torque: torque_pm }.encode(NODE));
        self.send_cia(Sync::default().encode());
        self.n += 1;
        let mut c = Cycle { n: self.n, ..Cycle::default() };
        let (mut t1, mut t2) = (None, None);
        while t1.is_none() || t2.is_none() {
            let f = self.next_cia("TPDO1 and TPDO2");
            let id = raw_id(f.id());
            let node = u32::from(NODE);
            if id == 0x180 + node {
                t1 = Some(Tpdo1::decode(NODE, &f).unwrap_or_else(|e| self.fail(&format!("TPDO1: {e}"))));
            } else if id == 0x280 + node {
                t2 = Some(Tpdo2::decode(NODE, &f).unwrap_or_else(|e| self.fail(&format!("TPDO2: {e}"))));
            } else if id == 0x80 + node {
                c.emcy.push(Emcy::decode(NODE, &f).unwrap_or_else(|e| self.fail(&format!("EMCY: {e}"))));
            } else if id == 0x700 + node {
                let h = Heartbeat::decode(NODE, &f).unwrap_or_else(|e| self.fail(&format!("heartbeat: {e}")));
                c.hb.push(h.state);
                self.hb_cycles.push(self.n);
            } else {
                self.fail(&format!("unexpected frame 0x{id:03X} {:02X?}", f.data()));
            }
            if t1.is_some() && t2.is_none() && id == 0x280 + node {
                self.fail("TPDO2 before TPDO1");
            }
        }
        c.t1 = t1.unwrap_or_default();
        c.t2 = t2.unwrap_or_default();
        c
    }

    /// Walks the drive to operation enabled (own controlword sequence); returns the cycles.
    fn enable(&mut self) -> u64 {
        let mut cw = 0u16;
        for k in 1..=8 {
            let c = self.cycle(cw, 0);
            let s = state(c.t1.statusword);
            if s == "enabled" {
                return k;
            }
            cw = match s {
                "switch on disabled" => 0x06,
                "ready" => 0x07,
                "switched on" => 0x0F,
                "fault" if cw & 0x80 == 0 => 0x80,
                _ => 0x00,
            };
        }
        self.fail("the drive did not reach operation enabled in 8 cycles")
    }

    /// An MIT frame to the motor and its reply.
    fn mit(&mut self, f: Result<F, rmc_can::CodecError>) -> MitReply {
        let f = f.unwrap_or_else(|e| self.fail(&format!("encode: {e}")));
        if let Err(e) = self.mit.send(&f) {
            self.fail(&format!("send: {e}"));
        }
        for _ in 0..MAX_EMPTY_POLLS {
            match self.mit.receive(POLL) {
                Ok(Some(Event::Frame { frame, .. })) => {
                    return MitReply::decode(MOTOR, MIT_MASTER_ID, &frame, &self.ranges)
                        .unwrap_or_else(|e| self.fail(&format!("MIT reply: {e}")));
                }
                Ok(_) => {}
                Err(e) => self.fail(&format!("receive: {e}")),
            }
        }
        self.fail("no MIT reply")
    }

    fn mit_torque(&mut self, motor_nm: f64) -> MitReply {
        let c = MitCommand { torque: motor_nm, ..MitCommand::default() };
        let r = self.ranges;
        self.mit(c.encode(MOTOR, &r))
    }
}

/// The CiA 402 state of a statusword, by the master's own table.
fn state(sw: Statusword) -> &'static str {
    match (sw.0 & 0x4F, sw.0 & 0x6F) {
        (0x40, _) => "switch on disabled",
        (_, 0x21) => "ready",
        (_, 0x23) => "switched on",
        (_, 0x27) => "enabled",
        (_, 0x07) => "quick stop",
        (0x0F, _) => "fault reaction",
        (0x08, _) => "fault",
        _ => "other",
    }
}

fn open(iface: &str, filters: &[Filter]) -> SocketCanTransport {
    let mut t = SocketCanTransport::open(iface)
        .unwrap_or_else(|e| panic!("cannot open {iface}: {e} (needs vcan; run by tests/vcan/run-suite.sh)"));
    t.set_filters(filters).unwrap();
    t
}

#[test]
#[ignore = "needs vcan; run by tests/vcan/run-suite.sh"]
fn drive_sim_answers_a_master_like_real_drives() {
    let (bus_a, bus_b) = buses();
    let n = u16::from(NODE);
    let cia = open(&bus_a, &[0x80 + n, 0x180 + n, 0x280 + n, 0x580 + n, 0x700 + n].map(Filter::exact));
    let mit = open(&bus_b, &[Filter::exact(MIT_MASTER_ID)]);
    let dir = std::env::temp_dir().join(format!("rmc-vcan-drive-sim-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cfg_path = dir.join("bridge.toml");
    let cfg_text = config(&bus_a, &bus_b);
    std::fs::write(&cfg_path, &cfg_text).unwrap();
    let cfg = BridgeConfig::from_toml_str(&cfg_text).unwrap();
    let j2 = cfg.joint("joint2").unwrap();
    let cia_scaling = cfg.joint("joint1").unwrap().cia402_scaling().unwrap();
    let emcy_fault = format!("{NODE}:emcy@{}:0x2310", EMCY_CYCLE as f64 / 1000.0);
    let sim = DriveSim::spawn(&cfg_path, &[&emcy_fault]);
    let mut m = Master {
        cia,
        mit,
        ranges: j2.mit_ranges().unwrap(),
        scaling: j2.mit_scaling().unwrap(),
        n: 0,
        heartbeat: true,
        hb_cycles: Vec::new(),
        sim,
    };

    // ---- boot-up, then SDO in pre-operational ----
    let mut boot = None;
    for _ in 0..START_POLLS {
        if let Ok(Some(Event::Frame { frame, .. })) = m.cia.receive(POLL) {
            boot = Some(frame);
            break;
        }
        if let Ok(Some(status)) = m.sim.child.try_wait() {
            m.fail(&format!("rmc drive-sim exited: {status}"));
        }
    }
    let boot = boot.unwrap_or_else(|| m.fail("no boot-up frame"));
    assert_eq!((raw_id(boot.id()), boot.data()), (0x700 + u32::from(NODE), &[0u8][..]), "boot-up");
    assert_eq!(m.sdo_read(0x6076, 0).to_u32().unwrap(), 1000, "rated torque");
    assert_eq!(m.sdo_read(0x1000, 0).to_u32().unwrap(), 0x0002_0192);
    assert_eq!(state(Statusword(m.sdo_read(0x6041, 0).to_u16().unwrap())), "switch on disabled");
    m.sdo_write(0x1017, 0, SdoData::u16(50)).unwrap();
    assert_eq!(m.sdo_read(0x1017, 0).to_u16().unwrap(), 50);
    m.sdo_write(0x6060, 0, SdoData::i8(10)).unwrap();
    assert_eq!(m.sdo_read(0x6061, 0).to_i8().unwrap(), 10, "0x6061 echoes 0x6060");
    let e = m.sdo_write(0x6041, 0, SdoData::u16(0)).unwrap_err();
    assert!(e.contains("0x06010002"), "{e}");
    let e = m.sdo_write(0x605A, 0, SdoData::i16(9)).unwrap_err();
    assert!(e.contains("0x06090030"), "quick stop option 9 refused: {e}");
    // Fault reaction "disable drive function": the fault below comes one cycle after the EMCY
    // and the brake alone stops the joint (the ramp reactions are tested in memory).
    m.sdo_write(0x605E, 0, SdoData::i16(0)).unwrap();
    let entry = sdo::heartbeat_consumer_entry(MASTER_NODE, 150);
    m.sdo_write(0x1016, 1, SdoData::u32(entry)).unwrap();
    let start = Nmt { command: NmtCommand::Start, node_id: NODE };
    m.send_cia(start.encode());

    // ---- disabled: TPDOs at every SYNC, the brake holds the arm against gravity ----
    let mut held = Vec::new();
    for _ in 0..40 {
        let c = m.cycle(0x00, 0);
        assert_eq!(state(c.t1.statusword), "switch on disabled");
        held.push(c.t2.position_actual);
    }
    // The stiff stick spring deflects a little under gravity (< 1 mrad), then holds.
    assert!((held[39] - held[0]).abs() <= 32, "braked joint sagged: {held:?}");
    assert!((held[39] - held[25]).abs() <= 2, "braked joint drifts: {held:?}");

    // ---- enable, then torque moves the joint both ways ----
    assert!(m.enable() <= 5);
    let mut p = Vec::new();
    let mut torque_seen = Vec::new();
    for k in 0..200 {
        // +40 N·m, then −80 N·m at the joint (gravity pulls with up to ~20 N·m).
        let pm = if k < 60 { 800 } else { -1600 };
        let c = m.cycle(0x0F, pm);
        assert_eq!(state(c.t1.statusword), "enabled");
        p.push(c.t2.position_actual);
        torque_seen.push(c.t1.torque_actual);
    }
    assert_eq!(torque_seen[0], 0, "torque applied from the next SYNC (one-cycle latency)");
    assert!((i32::from(torque_seen[50]) - 800).abs() <= 2, "{torque_seen:?}");
    assert!((i32::from(torque_seen[150]) + 1600).abs() <= 2, "{torque_seen:?}");
    assert!(p[59] - p[10] > 500, "+40 N·m moves the joint one way: {} → {}", p[10], p[59]);
    assert!(p[199] - p[190] < -200, "−80 N·m moves it back: {:?}", &p[190..]);
    let q = cia_scaling.counts_to_rad(p[199]);
    assert!(q.abs() < 1.0, "{q}");

    // ---- disabled again: the brake stops and holds the joint ----
    let mut held = Vec::new();
    for _ in 0..80 {
        let c = m.cycle(0x06, 0);
        assert_eq!(state(c.t1.statusword), "ready");
        held.push(c.t2.position_actual);
    }
    // From −1.7 rad/s the brake slips at its holding torque, sticks, and holds: after the
    // elastic settling of its stick spring under gravity (1 count = 31 µrad; k = 9·10⁴ N·m/rad
    // at 2 sub-steps: ~7 counts), nothing moves.
    assert!(held[..40].windows(2).all(|w| w[1] <= w[0]), "decelerates one way: {held:?}");
    assert!((held[79] - held[40]).abs() <= 16, "brake holds: {:?}", &held[40..]);
    assert!((held[79] - held[69]).abs() <= 1, "brake holds: {:?}", &held[40..]);

    // ---- MIT motor on the other bus: one reply per frame, modes, torque, timeout ----
    let r0 = m.mit_torque(-10.0);
    let q0 = m.scaling.feedback(&r0).q;
    for _ in 0..10 {
        m.cycle(0x06, 0);
    }
    let r = m.mit_torque(-10.0);
    assert!((m.scaling.feedback(&r).q - q0).abs() < 1e-3, "out of motor mode: ignored, braked");
    m.mit(MitSpecial::EnterMotorMode.encode(MOTOR));
    for _ in 0..30 {
        m.mit_torque(-10.0); // +20 N·m at the joint (gear 2, direction −1)
        m.cycle(0x06, 0);
    }
    let r = m.mit_torque(-10.0);
    let fb = m.scaling.feedback(&r);
    assert!(fb.q - q0 > 0.005, "the MIT joint moved: {q0} → {}", fb.q);
    assert!((fb.tau - 20.0).abs() < 0.1, "{}", fb.tau);
    for _ in 0..8 {
        m.cycle(0x06, 0); // no MIT command: timeout after 4 > 3 cycles, then the lag decays
    }
    let r = m.mit(MitSpecial::EnterMotorMode.encode(MOTOR));
    assert!(r.torque.abs() <= 2.0 * m.ranges.t_reply.step(12), "timeout zeroed the torque: {}", r.torque);
    m.mit(MitSpecial::ExitMotorMode.encode(MOTOR));
    // The brake catches the falling link; its reaction may make joint 1's brake slip for a
    // while (coupled arm, limited holding torques): let everything come to rest.
    for _ in 0..80 {
        m.cycle(0x06, 0);
    }
    let r = m.mit_torque(0.0);
    let a = m.scaling.feedback(&r).q;
    for _ in 0..20 {
        m.cycle(0x06, 0);
    }
    let r = m.mit_torque(0.0);
    let b = m.scaling.feedback(&r).q;
    assert!((a - b).abs() <= m.ranges.p.step(16), "MIT joint braked out of motor mode: {a} {b}");

    // ---- the injected EMCY fault at cycle 550, and its reset ----
    assert!(m.n + 10 < EMCY_CYCLE, "the phases before the fault took {} cycles", m.n);
    assert!(m.enable() <= 5);
    let mut fault_at = None;
    while m.n < EMCY_CYCLE + 5 {
        let c = m.cycle(0x0F, 0);
        if let Some(e) = c.emcy.first() {
            assert_eq!((e.error_code, e.error_register), (Emcy::OVER_CURRENT, 0x03));
            assert_eq!(state(c.t1.statusword), "fault reaction");
            fault_at = Some(c.n);
        }
        if fault_at.is_some_and(|f| c.n > f) {
            assert_eq!(state(c.t1.statusword), "fault");
        }
    }
    assert_eq!(fault_at, Some(EMCY_CYCLE), "fault at simulated 0.55 s");
    assert_eq!(m.sdo_read(0x603F, 0).to_u16().unwrap(), 0x2310);
    // No reset without the bit-7 edge; the brake stops the falling joint and holds it.
    let mut held = Vec::new();
    for _ in 0..40 {
        let c = m.cycle(0x0F, 0);
        assert_eq!(state(c.t1.statusword), "fault", "no reset without bit 7");
        held.push(c.t2.position_actual);
    }
    assert!((held[39] - held[29]).abs() <= 1, "braked in fault: {held:?}");
    let c = m.cycle(0x80, 0);
    assert_eq!(state(c.t1.statusword), "switch on disabled", "reset on the rising edge");
    assert!(c.emcy.len() == 1 && c.emcy[0].is_reset(), "{:?}", c.emcy);
    assert!(m.enable() <= 5);

    // ---- drive heartbeats every 50 SYNC periods ----
    let hb = m.hb_cycles.clone();
    assert!(hb.len() >= 8, "{hb:?}");
    assert!(hb.windows(2).all(|w| w[1] - w[0] == 50), "heartbeat every 50 cycles: {hb:?}");

    // ---- master heartbeat lost: quick stop + EMCY 0x8130; back: EMCY 0x0000 ----
    while m.n % HB_CYCLES != 0 {
        m.cycle(0x0F, 0);
    }
    m.cycle(0x0F, 0); // sends the last heartbeat
    let last_hb = m.n - 1;
    m.heartbeat = false;
    let (mut lost_at, mut stopped_at) = (None, None);
    let mut cw = 0x0F;
    for _ in 0..400 {
        let c = m.cycle(cw, 0);
        let s = state(c.t1.statusword);
        if let Some(e) = c.emcy.first() {
            assert_eq!((e.error_code, e.error_register), (Emcy::HEARTBEAT, 0x11));
            assert_eq!(s, "quick stop");
            lost_at = Some(c.n);
        }
        if lost_at.is_some() && stopped_at.is_none() && s != "quick stop" {
            stopped_at = Some(c.n); // the joint stopped (brake) and >= 10 ms passed
        }
        if let Some(t) = stopped_at {
            assert_eq!(s, "switch on disabled", "stays disabled while the heartbeat is lost");
            cw = 0x06; // the master tries to re-enable: refused
            if c.n > t + 20 {
                break;
            }
        }
    }
    let stopped_at = stopped_at.unwrap_or_else(|| m.fail("the quick stop never ended"));
    assert_eq!(lost_at, Some(last_hb + 151), "lost after > 150 ms simulated");
    assert!(stopped_at >= last_hb + 151 + 10, "quick stop lasts >= 10 ms");
    m.heartbeat = true; // sent again at the next multiple of 50 cycles
    let mut back = None;
    for _ in 0..HB_CYCLES {
        let c = m.cycle(0x06, 0);
        if let Some(e) = c.emcy.first() {
            assert!(e.is_reset() && e.error_register == 0, "{e:?}");
            back = Some(c.n);
            break;
        }
    }
    assert_eq!(back.map(|n| (n - 1) % HB_CYCLES), Some(0), "EMCY 0x0000 when the heartbeat returns");
    assert!(m.enable() <= 5, "enabled again");

    // ---- SIGTERM: clean exit 0 ----
    let cycles = m.n;
    let code = m.sim.terminate();
    let log = m.sim.log();
    assert_eq!(code, Some(0), "exit status\n{log}");
    for want in [
        "boot-up sent",
        "switch on disabled -> ready to switch on",
        &format!("fault {emcy_fault} injected"),
        "EMCY 0x2310",
        "heartbeat of node 127 lost",
        "MIT motor mode on",
        "no MIT command for 4 cycles",
        &format!("stopped after {cycles} cycles"),
    ] {
        assert!(log.contains(want), "stderr lacks `{want}`:\n{log}");
    }
    let _ = std::fs::remove_dir_all(&dir);
    eprintln!("vcan_drive_sim: {cycles} SYNC cycles; rmc drive-sim stderr:\n{log}");
}
