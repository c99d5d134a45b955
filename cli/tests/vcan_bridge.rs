//! `rmc bridge` against `rmc drive-sim` on real SocketCAN buses (kernel vcan), two processes of the
//! `rmc` binary: the drives in the loop of the real master, runner and telemetry.
//!
//! Ignored by default; `tests/vcan/run-suite.sh` runs it where vcan0..vcan3 are up (a QEMU guest if the
//! host kernel has no vcan). The guest is slow and its timing not representative: the runs are at
//! 100 Hz with `feedback_timeout_cycles = 30`, SDO and boot-up timeouts of seconds, enable steps of up
//! to 1000 cycles and a feedback window of 0.9 periods ([`GUEST`]), and every check counts cycles (SYNC frames, log
//! records), never milliseconds. The drive simulator's time advances one period per SYNC (its heartbeat
//! consumers and MIT command timeouts, like a real drive's, also run on wall-clock time while no SYNC
//! comes).
//!
//! The bridge's NMT and SYNC frames are broadcasts, so the tests of this file take a lock and run one at
//! a time; the buses are `RMC_VCAN_IFACES`' first two (the CiA 402 / MIT smoke test of `vcan_drive_sim`
//! uses the last two).
#![cfg(target_os = "linux")]

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use embedded_can::Frame as _;
use rmc_bridge::telemetry::{candump, read_log, CandumpEntry, LogRecord};
use rmc_can::frame::raw_id;
use rmc_can::transport::socketcan::SocketCanTransport;
use rmc_can::transport::{Event, Filter, Transport};
use rmc_core::control::setup::ControllerSetup;
use rmc_core::control::{Input, LawKind};
use rmc_core::{LoadOptions, Model};

static SERIAL: Mutex<()> = Mutex::new(());
/// Timeouts for the emulated guest, whose processes can stall for tens of ms.
/// Every wait of the bridge's start-up is given room (the enable steps count cycles: 1000 cycles are 10 s at
/// 100 Hz; a starved guest skips deadlines, which do not count). The stop's wait keeps its default (50
/// cycles here): the fault tests check that a stop on a rebooted drive ends within 300 cycles.
const GUEST: [&str; 8] = [
    "--sdo-timeout-ms",
    "2000",
    "--boot-timeout-ms",
    "10000",
    "--enable-timeout-cycles",
    "1000",
    "--feedback-window",
    "0.9",
];
/// One wait step.
const POLL: Duration = Duration::from_millis(250);
/// Wait steps for a process to start, exit or log (≈ 60 s: process starts cost up to 2 s in the guest).
const POLLS: u32 = 240;

fn buses() -> (String, String) {
    let list = std::env::var("RMC_VCAN_IFACES").unwrap_or_else(|_| "vcan0 vcan1 vcan2 vcan3".into());
    let v: Vec<&str> = list.split_whitespace().collect();
    match v.len() {
        0 => ("vcan0".into(), "vcan1".into()),
        1 => (v[0].into(), v[0].into()),
        _ => (v[0].into(), v[1].into()),
    }
}

fn robot(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../core/robots").join(name)
}

const MASTER: &str = r#"
[master]
node_id = 127
heartbeat_ms = 100
heartbeat_timeout_ms = 300
rate_hz = 100

[safety]
feedback_timeout_cycles = 30
"#;

/// The planar 2-link arm, two CiA 402 drives on bus A.
fn planar_cia(a: &str) -> String {
    format!(
        r#"{MASTER}
[[bus]]
interface = "{a}"

[[joint]]
name = "joint1"
bus = "{a}"
protocol = "cia402"
node_id = 1
gear_ratio = 50.0
max_torque_nm = 100.0
rated_torque_mnm = 1000
counts_per_rad = 651.8986469044033

[[joint]]
name = "joint2"
bus = "{a}"
protocol = "cia402"
node_id = 2
gear_ratio = 50.0
direction = -1
offset_counts = 1000
max_torque_nm = 50.0
rated_torque_mnm = 500
counts_per_rad = 651.8986469044033
"#
    )
}

/// The planar arm: joint1 CiA 402 on bus A, joint2 an MIT motor on bus B.
fn planar_mixed(a: &str, b: &str) -> String {
    format!(
        r#"{MASTER}
[[bus]]
interface = "{a}"

[[bus]]
interface = "{b}"

[[joint]]
name = "joint1"
bus = "{a}"
protocol = "cia402"
node_id = 1
gear_ratio = 50.0
max_torque_nm = 100.0
rated_torque_mnm = 1000
counts_per_rad = 651.8986469044033

[[joint]]
name = "joint2"
bus = "{b}"
protocol = "mit"
node_id = 2
gear_ratio = 2.0
direction = -1
max_torque_nm = 50.0
p_max = 12.5
v_max = 50.0
t_max = 30.0
master_id = 0x7E
command_timeout_ms = 200
"#
    )
}

/// The UR5 (6 CiA 402 joints, 3 per bus) of the committed example, at 100 Hz on buses A and B.
fn ur5(a: &str, b: &str) -> String {
    let text = rmc_can_fixtures::UR5_BRIDGE
        .replace("rate_hz = 500", "rate_hz = 100")
        .replace("feedback_timeout_cycles = 3", "feedback_timeout_cycles = 30")
        .replace("\"can0\"", &format!("\"{a}\""))
        .replace("\"can1\"", &format!("\"{b}\""));
    assert!(text.contains("rate_hz = 100") && text.contains(a), "the UR5 example changed: adapt this test");
    text
}

/// A child `rmc` process whose stderr is collected; killed when dropped.
struct Proc {
    child: Child,
    err: Arc<Mutex<Vec<String>>>,
    out: Arc<Mutex<Vec<String>>>,
}

fn collect(r: impl std::io::Read + Send + 'static) -> Arc<Mutex<Vec<String>>> {
    let log = Arc::new(Mutex::new(Vec::new()));
    let l = Arc::clone(&log);
    std::thread::spawn(move || {
        for line in BufReader::new(r).lines().map_while(Result::ok) {
            if let Ok(mut v) = l.lock() {
                v.push(line);
            }
        }
    });
    log
}

impl Proc {
    fn spawn(args: &[&str]) -> Self {
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_rmc"));
        cmd.args(args).stdin(Stdio::null()).stdout(Stdio::piped()).stderr(Stdio::piped());
        let mut child = cmd.spawn().unwrap_or_else(|e| panic!("cannot start rmc {args:?}: {e}"));
        let err = collect(child.stderr.take().expect("stderr"));
        let out = collect(child.stdout.take().expect("stdout"));
        Self { child, err, out }
    }

    fn text(&self) -> String {
        let o = self.out.lock().map(|l| l.join("\n")).unwrap_or_default();
        let e = self.err.lock().map(|l| l.join("\n")).unwrap_or_default();
        format!("--- stdout ---\n{o}\n--- stderr ---\n{e}")
    }

    fn wait_for_stderr(&self, needle: &str) -> bool {
        for _ in 0..POLLS {
            if self.err.lock().is_ok_and(|l| l.iter().any(|s| s.contains(needle))) {
                return true;
            }
            std::thread::sleep(POLL);
        }
        false
    }

    /// Waits (bounded) for the exit; the exit code.
    fn wait(&mut self) -> Option<i32> {
        for _ in 0..POLLS {
            if let Ok(Some(s)) = self.child.try_wait() {
                // let the reader threads take the last lines
                std::thread::sleep(Duration::from_millis(100));
                return s.code();
            }
            std::thread::sleep(POLL);
        }
        None
    }

    /// Whether the process has already exited (no wait).
    fn has_exited(&mut self) -> bool {
        matches!(self.child.try_wait(), Ok(Some(_)))
    }

    fn signal(&self, sig: libc::c_int) {
        let pid = libc::pid_t::try_from(self.child.id()).expect("pid");
        // SAFETY: a signal to our own child process.
        unsafe { libc::kill(pid, sig) };
    }
}

impl Drop for Proc {
    fn drop(&mut self) {
        if let Ok(None) = self.child.try_wait() {
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
    }
}

/// A bridge run against drive-sim: the configuration, the log directory, both processes.
struct Rig {
    dir: tempfile::TempDir,
    sim: Proc,
}

impl Rig {
    /// Writes `config` and starts `rmc drive-sim` with `faults`; returns once its buses are open.
    fn start(config: &str, urdf: &str, faults: &[&str]) -> Self {
        Self::start_with(config, urdf, faults, &[])
    }

    /// [`Rig::start`] with more `rmc drive-sim` arguments.
    fn start_with(config: &str, urdf: &str, faults: &[&str], extra: &[&str]) -> Self {
        let dir = tempfile::tempdir().expect("tempdir");
        let cfg = dir.path().join("bridge.toml");
        std::fs::write(&cfg, config).expect("write config");
        let urdf = robot(urdf);
        let mut args = vec!["drive-sim", "--config", cfg.to_str().unwrap(), "--urdf", urdf.to_str().unwrap()];
        args.extend(["--substeps", "2"]);
        for f in faults {
            args.extend(["--fault", f]);
        }
        args.extend_from_slice(extra);
        let sim = Proc::spawn(&args);
        assert!(sim.wait_for_stderr("sub-steps per period"), "drive-sim did not start\n{}", sim.text());
        Self { dir, sim }
    }

    fn log_dir(&self) -> PathBuf {
        self.dir.path().join("log")
    }

    fn bridge(&self, urdf: &str, extra: &[&str]) -> Proc {
        let cfg = self.dir.path().join("bridge.toml");
        let urdf = robot(urdf);
        let log = self.log_dir();
        let mut args = vec![
            "bridge",
            "--config",
            cfg.to_str().unwrap(),
            "--urdf",
            urdf.to_str().unwrap(),
            "--log",
            log.to_str().unwrap(),
        ];
        args.extend_from_slice(&GUEST);
        args.extend_from_slice(extra);
        Proc::spawn(&args)
    }

    fn records(&self) -> (Vec<LogRecord>, bool) {
        let c = read_log(&self.log_dir().join("cycles.rmclog")).expect("cycle log");
        (c.records, c.torn_tail.is_some())
    }

    fn frames(&self) -> Vec<CandumpEntry> {
        let f = std::fs::File::open(self.log_dir().join("frames.log")).expect("frame log");
        candump::read(BufReader::new(f)).expect("candump log parses")
    }
}

/// Runs the bridge to its exit; its code and output.
fn run_bridge(rig: &Rig, urdf: &str, extra: &[&str]) -> (Option<i32>, String) {
    let mut b = rig.bridge(urdf, extra);
    let code = b.wait();
    (code, format!("{}\n--- drive-sim ---\n{}", b.text(), rig.sim.text()))
}

/// A number in the bridge's output: the first field after `key` at the start of a line
/// (`missed deadlines  4`), or before `key` in the report's comma-separated counters
/// (`, 639 feedback frames lost`).
fn count(text: &str, key: &str) -> u64 {
    text.lines()
        .find_map(|l| {
            if let Some(rest) = l.strip_prefix(key) {
                return rest.split_whitespace().next()?.parse().ok();
            }
            l.split(", ").find(|p| p.ends_with(key)).and_then(|p| p.split_whitespace().next()?.parse().ok())
        })
        .unwrap_or(0)
}

/// Records a check that could not run: appended to `$RMC_VCAN_SKIP_LOG` (`tests/vcan/run-suite.sh` sets it
/// and counts every line as skipped, never as passed) as `test<TAB>check<TAB>reason`, and printed.
fn skipped(test: &str, check: &str, reason: &str) {
    eprintln!("SKIPPED {test}: {check}: {reason}");
    if let Some(path) = std::env::var_os("RMC_VCAN_SKIP_LOG") {
        use std::io::Write as _;
        let line = format!("{test}\t{check}\t{reason}\n");
        let ok = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(&path)
            .and_then(|mut f| f.write_all(line.as_bytes()));
        assert!(ok.is_ok(), "cannot append to the skip log {path:?}: {ok:?}");
    }
}

/// Whether the emulated guest kept the rate: at most 5 % of the deadlines missed and 5 % of the
/// feedback frames (`drives` per cycle) late or lost. When it did not (a loaded host starves the guest
/// for tens of ms), the master computed with stale feedback and the tracking checks say nothing about
/// the code: the tests then check only that the start-up completed and the run ended in an orderly or
/// safety stop, and record the tracking checks as skipped ([`skipped`]).
fn guest_kept_up(test: &str, text: &str, drives: u64) -> bool {
    let cycles = count(text, "cycles").max(1);
    let missed = count(text, "missed deadlines");
    let lost = count(text, " feedback frames lost");
    let ok = missed * 20 <= cycles && lost * 20 <= cycles * drives;
    if !ok {
        skipped(
            test,
            "tracking",
            &format!(
                "the guest did not keep the rate ({missed} of {cycles} deadlines missed, {lost} feedback frames lost)"
            ),
        );
    }
    ok
}

/// The start-up completed (every wait of it has room for the guest: a start-up failure is a failure, not a
/// slow guest), then an orderly stop (exit 0) or a stop of the safety layer (exit 1), with every drive left
/// disabled.
fn stopped_safely(code: Option<i32>, text: &str) {
    assert!(!text.contains("start-up failed"), "{text}");
    assert!(matches!(code, Some(0..=1)), "{text}");
    assert!(text.contains("every drive disabled") || text.contains("every drive left disabled"), "{text}");
}

/// RMS over the controller ticks of `‖q − q_ref‖` (rad), as `rmc sim` reports its `rms_error`.
fn rms_tracking_error(records: &[LogRecord]) -> f64 {
    let e2: Vec<f64> = records
        .iter()
        .filter(|r| r.tick >= 0)
        .map(|r| r.q.iter().zip(&r.q_ref).map(|(a, b)| (a - b) * (a - b)).sum::<f64>())
        .collect();
    (e2.iter().sum::<f64>() / e2.len().max(1) as f64).sqrt()
}

/// `rmc sim --rate RATE --delay-cycles 1 --json` on `urdf` with `law` along the quintic for `duration` s,
/// with the plant sub-steps of [`Rig::start`]'s drive-sim: its `rms_error`, rad.
fn rmc_sim_rms(urdf: &str, law: &str, rate: f64, duration: f64) -> f64 {
    let urdf = robot(urdf);
    let (rate, duration) = (rate.to_string(), duration.to_string());
    let out = Command::new(env!("CARGO_BIN_EXE_rmc"))
        .args(["sim", "--urdf", urdf.to_str().unwrap(), "--controller", law, "--trajectory", "quintic"])
        .args(["--rate", &rate, "--delay-cycles", "1", "--substeps", "2", "--duration", &duration, "--json"])
        .output()
        .expect("run rmc sim");
    assert!(out.status.success(), "rmc sim: {}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("rmc sim --json");
    v["rms_error"].as_f64().expect("rms_error")
}

fn max_tracking_error(records: &[LogRecord]) -> f64 {
    records
        .iter()
        .filter(|r| r.tick >= 0)
        .flat_map(|r| r.q.iter().zip(&r.q_ref).map(|(a, b)| (a - b).abs()))
        .fold(0.0, f64::max)
}

/// The logged controller inputs through a controller built as the bridge builds it: every torque
/// bit-identical to the logged controller output, up to the first missing tick (a late poll of the
/// stalled guest can finish two cycles at once; the controller's state then cannot be replayed past it).
/// Returns the steps compared.
fn replay(urdf: &str, records: &[LogRecord], law: &str, rate: f64) -> usize {
    let model = Model::from_urdf_file(&robot(urdf), &LoadOptions::default()).expect("model");
    let mut c = ControllerSetup::new(LawKind::from_name(law).unwrap(), rate).build(&model, None).unwrap();
    let mut steps = 0;
    for r in records.iter().filter(|r| r.tick >= 0) {
        if r.tick != steps as i64 {
            break;
        }
        let input = Input { q: &r.q, qd: &r.qd, q_ref: &r.q_ref, qd_ref: &r.qd_ref, qdd_ref: &r.qdd_ref, task: None };
        if r.activated {
            c.activate(&input).unwrap();
        }
        let out = c.step(&input).unwrap();
        for (i, (a, b)) in out.tau.iter().zip(&r.tau_ctrl).enumerate() {
            assert_eq!(a.to_bits(), b.to_bits(), "cycle {} joint {i}: replay {a}, logged {b}", r.cycle);
        }
        steps += 1;
    }
    steps
}

#[test]
#[ignore = "needs vcan; run by tests/vcan/run-suite.sh"]
fn planar_quintic_on_vcan_tracks_logs_and_replays_bit_for_bit() {
    let _g = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let (a, _) = buses();
    let rig = Rig::start(&planar_cia(&a), "planar2.urdf", &[]);
    // real-time settings on (root in the guest: SCHED_FIFO and mlockall are granted)
    let (code, text) = run_bridge(
        &rig,
        "planar2.urdf",
        &["--controller", "computed-torque", "--trajectory", "quintic", "--duration", "2.5"],
    );
    if !guest_kept_up("planar_quintic_on_vcan_tracks_logs_and_replays_bit_for_bit", &text, 2) {
        stopped_safely(code, &text);
        return;
    }
    assert_eq!(code, Some(0), "{text}");
    assert!(text.contains("orderly stop"), "{text}");
    let (records, torn) = rig.records();
    assert!(!torn, "an orderly stop leaves no torn tail");
    assert!(records.windows(2).all(|w| w[1].cycle > w[0].cycle), "records in cycle order");
    let ticks = records.iter().filter(|r| r.tick >= 0).count();
    assert!(ticks >= 200, "{ticks} controller ticks (2.5 s at 100 Hz, minus skipped deadlines)\n{text}");
    // the quintic (+0.5 rad in 2 s) tracked within 20 mrad at 100 Hz with the CiA 402 command one period
    // late: `rmc sim --rate 100 --delay-cycles 1` shows ~5 mrad with these default gains, the rest is the
    // 2^12-count encoder and the skipped deadlines of the emulated guest
    let err = max_tracking_error(&records);
    assert!(err < 2e-2, "max tracking error {err} rad\n{text}");
    // Against `rmc sim --rate 100 --delay-cycles 1` with the same URDF, law, reference and duration: in
    // process (`rmc bridge --sim`, same file) the bridge's RMS error is 1.9e-4 rad, rmc sim's 4.3e-4 rad.
    // rmc sim is worse by its start: its delay line holds zero torque for the first period (the arm sags
    // 0.6 mrad, max error 3.1 mrad), where the bridge enables with the gravity torque. So the bound is
    // one-sided: no worse than 1.5 × rmc sim, plus 10 encoder counts (3.1e-4 rad) for the quantized
    // positions and the guest's skipped deadlines (up to 5 %, each holding a command for two periods).
    // The comparison holds for a run the guest kept in step: a lost feedback frame makes the controller
    // compute on the previous measurement, one more cycle of delay than `--delay-cycles 1` models (in one
    // CI run 23 lost frames of 1192 tripled the RMS to 1.5e-3 rad while the max stayed under 20 mrad),
    // so with any loss the comparison is reported, not asserted.
    let rms = rms_tracking_error(&records);
    let sim_rms = rmc_sim_rms("planar2.urdf", "computed-torque", 100.0, 2.5);
    eprintln!("tracking RMS: bridge on vcan {rms:.3e} rad, rmc sim --delay-cycles 1 {sim_rms:.3e} rad");
    let (lost, missed) = (count(&text, " feedback frames lost"), count(&text, "missed deadlines"));
    if lost == 0 && missed <= 1 {
        assert!(rms <= 1.5 * sim_rms + 3.1e-4, "bridge RMS {rms} vs rmc sim {sim_rms}\n{text}");
    } else {
        skipped(
            "planar_quintic_on_vcan_tracks_logs_and_replays_bit_for_bit",
            "RMS against rmc sim",
            &format!("{lost} feedback frames lost, {missed} deadlines missed"),
        );
    }
    let replayed = replay("planar2.urdf", &records, "computed-torque", 100.0);
    assert!(replayed >= 100, "{replayed} of {ticks} ticks replayed bit for bit before a gap");
    // one SYNC per cycle in the frame log, and it replays (can-utils' format)
    let frames = rig.frames();
    let syncs = frames.iter().filter(|e| e.frame.id == 0x080 && e.interface == a).count();
    let last = records.last().map_or(0, |r| r.cycle as usize + 1);
    assert!(
        syncs >= records.len() && syncs <= last + 1,
        "{syncs} SYNCs for {} records up to cycle {last}",
        records.len()
    );
    assert!(frames.iter().any(|e| e.frame.id == 0x181) && frames.iter().any(|e| e.frame.id == 0x201));
}

#[test]
#[ignore = "needs vcan; run by tests/vcan/run-suite.sh"]
fn ur5_six_joints_on_two_buses_enable_hold_and_stop() {
    let _g = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let (a, b) = buses();
    let rig = Rig::start(&ur5(&a, &b), "ur5.urdf", &[]);
    let (code, text) = run_bridge(&rig, "ur5.urdf", &["--controller", "pd-gravity", "--duration", "1.5", "--no-rt"]);
    if !guest_kept_up("ur5_six_joints_on_two_buses_enable_hold_and_stop", &text, 6) {
        stopped_safely(code, &text);
        return;
    }
    assert_eq!(code, Some(0), "{text}");
    let (records, _) = rig.records();
    let running: Vec<&LogRecord> = records.iter().filter(|r| r.tick >= 0).collect();
    assert!(running.len() >= 100, "{} ticks\n{text}", running.len());
    // every drive operation enabled while running (statusword state bits 0x6F = 0x27)
    assert!(running.iter().all(|r| r.statusword.iter().all(|s| s & 0x6F == 0x27)), "{text}");
    let err = max_tracking_error(&records);
    assert!(err < 2e-2, "hold error {err} rad\n{text}");
    let replayed = replay("ur5.urdf", &records, "pd-gravity", 100.0);
    assert!(replayed >= 50, "{replayed} of {} ticks replayed bit for bit before a gap", running.len());
}

#[test]
#[ignore = "needs vcan; run by tests/vcan/run-suite.sh"]
fn mixed_cia402_and_mit_buses_track_the_quintic() {
    let _g = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let (a, b) = buses();
    let rig = Rig::start(&planar_mixed(&a, &b), "planar2.urdf", &[]);
    let (code, text) = run_bridge(
        &rig,
        "planar2.urdf",
        &["--controller", "pd-gravity", "--trajectory", "quintic", "--duration", "2.5", "--no-rt"],
    );
    if !guest_kept_up("mixed_cia402_and_mit_buses_track_the_quintic", &text, 2) {
        stopped_safely(code, &text);
        return;
    }
    assert_eq!(code, Some(0), "{text}");
    let (records, _) = rig.records();
    let err = max_tracking_error(&records);
    // PD + gravity lags the quintic: 0.08 rad in-process (`rmc bridge --sim`, same file). (Computed torque
    // at 100 Hz on this arm went past the MIT joint's velocity limit while the MIT commands were sent before
    // the next SYNC; see rmc-bridge's `tests/delay.rs`.)
    assert!(err < 0.15, "max tracking error {err} rad\n{text}");
    let frames = rig.frames();
    assert!(frames.iter().any(|e| e.interface == b && e.frame.id == 0x002), "MIT commands on {b}");
    assert!(frames.iter().any(|e| e.interface == a && e.frame.id == 0x201), "RPDO1 on {a}");
}

/// SYNC frames (id 0x080 on `bus`) strictly between two log positions.
fn syncs_between(frames: &[CandumpEntry], bus: &str, from: usize, to: usize) -> usize {
    frames[from + 1..to].iter().filter(|e| e.interface == bus && e.frame.id == 0x080).count()
}

#[test]
#[ignore = "needs vcan; run by tests/vcan/run-suite.sh"]
fn silent_drive_is_stopped_within_two_cycles_of_the_timeout() {
    let _g = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let (a, _) = buses();
    let rig = Rig::start(&planar_cia(&a), "planar2.urdf", &["2:silent@1"]);
    let (code, text) = run_bridge(&rig, "planar2.urdf", &["--controller", "pd-gravity", "--duration", "4", "--no-rt"]);
    assert_eq!(code, Some(1), "{text}");
    assert!(text.contains("joint2") && text.contains("node 2"), "the report names the drive\n{text}");
    let frames = rig.frames();
    // the last TPDO1 of node 2, then the first RPDO1 to it that is not enable operation (0x0F)
    let last_fb = frames.iter().rposition(|e| e.frame.id == 0x182).expect("node 2 sent TPDO1 before going silent");
    let stop = frames[last_fb..]
        .iter()
        .position(|e| e.frame.id == 0x202 && e.frame.payload().first().is_some_and(|cw| cw & 0x0F != 0x0F))
        .map(|p| p + last_fb)
        .expect("a stop command to node 2");
    let cycles = syncs_between(&frames, &a, last_fb, stop);
    // timeout of 30 cycles, then at most 2 more
    assert!(cycles <= 30 + 2, "node 2 stopped {cycles} SYNCs after its last feedback\n{text}");
    // (it may stop earlier: a silent drive's heartbeat stops too, and 3 missed heartbeat periods = 30
    // cycles can run out first, counted from its last heartbeat)
}

#[test]
#[ignore = "needs vcan; run by tests/vcan/run-suite.sh"]
fn emcy_and_reboot_stop_the_run_with_a_report() {
    let _g = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let (a, _) = buses();
    for (fault, words) in [("1:emcy@1:0x2310", ["EMCY", "joint1"]), ("2:reboot@1", ["reboot", "joint2"])] {
        let rig = Rig::start(&planar_cia(&a), "planar2.urdf", &[fault]);
        let (code, text) =
            run_bridge(&rig, "planar2.urdf", &["--controller", "pd-gravity", "--duration", "4", "--no-rt"]);
        assert_eq!(code, Some(1), "{fault}\n{text}");
        for w in words {
            assert!(text.to_lowercase().contains(&w.to_lowercase()), "{fault}: `{w}` not in the report\n{text}");
        }
        let (records, torn) = rig.records();
        assert!(!torn && records.len() < 300, "{fault}: stopped early ({} cycles)", records.len());
    }
}

#[test]
#[ignore = "needs vcan; run by tests/vcan/run-suite.sh"]
fn malformed_feedback_is_ignored_and_counted() {
    let _g = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let (a, _) = buses();
    let rig = Rig::start(&planar_cia(&a), "planar2.urdf", &["1:wrong-dlc@0.5:3", "2:wrong-dlc@0.8:0"]);
    let (code, text) =
        run_bridge(&rig, "planar2.urdf", &["--controller", "pd-gravity", "--duration", "1.5", "--no-rt"]);
    if code != Some(0) && !guest_kept_up("malformed_feedback_is_ignored_and_counted", &text, 2) {
        // a guest that missed its deadlines delivers the first TPDOs late: the check says nothing then
        skipped(
            "malformed_feedback_is_ignored_and_counted",
            "run goes on past malformed frames",
            "the run stopped on a starved guest (deadlines missed or feedback lost)",
        );
        return;
    }
    assert_eq!(code, Some(0), "a malformed frame alone does not stop the run\n{text}");
    let malformed: u64 = text
        .lines()
        .find_map(|l| {
            l.split(", ").find(|p| p.ends_with(" malformed")).and_then(|p| p.split_whitespace().next()?.parse().ok())
        })
        .expect("the report counts malformed frames");
    assert!(malformed >= 2, "{malformed} malformed\n{text}");
}

#[test]
#[ignore = "needs vcan; run by tests/vcan/run-suite.sh"]
fn killed_bridge_leaves_a_readable_log_and_the_drives_stop_on_their_heartbeat_consumer() {
    let _g = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let (a, _) = buses();
    let rig = Rig::start(&planar_cia(&a), "planar2.urdf", &[]);
    let mut bridge = rig.bridge("planar2.urdf", &["--controller", "pd-gravity", "--no-rt"]);
    // wait until the arm runs and the log holds 100 cycles, then SIGKILL
    let log = rig.log_dir().join("cycles.rmclog");
    let mut ready = false;
    for _ in 0..POLLS {
        if let Ok(c) = read_log(&log) {
            if c.records.iter().filter(|r| r.tick >= 0).count() >= 100 {
                ready = true;
                break;
            }
        }
        std::thread::sleep(POLL);
    }
    if !ready {
        // the bridge stopped by itself before 100 cycles: only a guest starved by its host may excuse that
        // (the drives' 300 ms heartbeat consumer then trips, as a real one would); a start-up failure never
        let text = bridge.text();
        assert!(!text.contains("start-up failed"), "{text}");
        let exited = bridge.wait().is_some();
        if exited
            && !guest_kept_up(
                "killed_bridge_leaves_a_readable_log_and_the_drives_stop_on_their_heartbeat_consumer",
                &text,
                2,
            )
        {
            skipped(
                "killed_bridge_leaves_a_readable_log_and_the_drives_stop_on_their_heartbeat_consumer",
                "kill after 100 cycles",
                "the bridge stopped before 100 cycles on a starved guest",
            );
            return;
        }
        panic!("the bridge did not run 100 cycles\n{text}");
    }
    // listen to the drives from before the kill, so that their EMCY cannot be missed
    let mut bus = SocketCanTransport::open(&a).expect("open bus");
    let ids = [0x081, 0x082, 0x181, 0x182, 0x701, 0x702];
    bus.set_filters(&ids.map(Filter::exact)).expect("filters");
    // a master that already stopped the drives itself (on a starved guest its feedback watchdog trips
    // first) leaves them stopped by the master, not by their heartbeat consumer: the check cannot run then
    let stopped_by_master = bridge.has_exited() || rig.sim.text().contains("operation enabled -> ");
    bridge.signal(libc::SIGKILL);
    let _ = bridge.wait();
    if stopped_by_master {
        skipped(
            "killed_bridge_leaves_a_readable_log_and_the_drives_stop_on_their_heartbeat_consumer",
            "drives stop on their heartbeat consumer",
            "the master stopped the drives itself before the kill (a starved guest)",
        );
        return;
    }
    // every complete record is readable, in cycle order; a torn tail is allowed (a record is missing
    // only where a late poll finished two cycles at once: the emulated guest stalls)
    let (records, _torn) = rig.records();
    assert!(records.len() >= 100);
    assert!(records.windows(2).all(|w| w[1].cycle > w[0].cycle), "records in cycle order");
    // Nothing on the bus from here but the drives: like real drives, the simulated ones run their
    // heartbeat consumer (300 ms) on their own clock while no SYNC comes, so they must notice the dead
    // master and leave operation enabled by themselves. A drive has stopped by itself when it reports
    // the heartbeat error (EMCY 0x8130), a statusword out of operation enabled, or a heartbeat out of
    // operational (error behaviour: pre-operational); the frames of before the kill say operation
    // enabled / operational. Wait up to 20 s (the guest is slow; no cycles run to count).
    let mut left_enabled = [false; 2];
    let deadline = std::time::Instant::now() + Duration::from_secs(20);
    while std::time::Instant::now() < deadline {
        match bus.receive(Duration::from_millis(100)) {
            Ok(Some(Event::Frame { frame, .. })) => {
                let id = raw_id(frame.id());
                let node = (id & 0x7F) as usize;
                let d = frame.data();
                let stopped = match id & 0x780 {
                    0x080 => d.len() >= 2 && u16::from_le_bytes([d[0], d[1]]) == 0x8130,
                    0x180 => d.len() >= 2 && u16::from_le_bytes([d[0], d[1]]) & 0x6F != 0x27,
                    0x700 => d.first().is_some_and(|&s| s != 0x05),
                    _ => false,
                };
                if stopped && (1..=2).contains(&node) {
                    left_enabled[node - 1] = true;
                }
            }
            Ok(_) => {}
            Err(e) => panic!("receive: {e}"),
        }
        if left_enabled.iter().all(|&x| x) {
            break;
        }
    }
    assert!(left_enabled.iter().all(|&x| x), "the drives stayed enabled without the master\n{}", rig.sim.text());
    assert!(rig.sim.text().contains("heartbeat of node 127 lost"), "{}", rig.sim.text());
}

/// The `start-up          1.234 s, CPU 5.6 % of it` line of the bridge's report: (wall s, CPU %).
fn startup_time(text: &str) -> Option<(f64, f64)> {
    let line = text.lines().find_map(|l| l.strip_prefix("start-up          "))?;
    let mut it = line.split_whitespace();
    let wall = it.next()?.parse().ok()?;
    let cpu = line.split("CPU ").nth(1)?.split_whitespace().next()?.parse().ok()?;
    Some((wall, cpu))
}

#[test]
#[ignore = "needs vcan; run by tests/vcan/run-suite.sh"]
fn slow_sdo_drive_starts_under_sched_fifo_without_starving_the_guest() {
    let _g = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let (a, _) = buses();
    // node 2 answers every SDO 20 ms late, node 1 at once: node 1 is configured long before node 2, the
    // case in which the start-up used to spin at SCHED_FIFO 80 and starve the guest's softirq thread (SDO
    // answers then came late or not at all, at a different object every run)
    let rig = Rig::start_with(&planar_cia(&a), "planar2.urdf", &[], &["--sdo-delay-ms", "20", "--sdo-delay-node", "2"]);
    // real-time settings on (root in the guest: SCHED_FIFO 80 is granted)
    let (code, text) = run_bridge(&rig, "planar2.urdf", &["--controller", "pd-gravity", "--duration", "1"]);
    assert!(text.contains("SCHED_FIFO 80"), "the test needs SCHED_FIFO\n{text}");
    stopped_safely(code, &text);
    let (wall, cpu) = startup_time(&text).unwrap_or_else(|| panic!("no start-up time in the report\n{text}"));
    eprintln!("slow-SDO start-up in the guest: {wall:.3} s, CPU {cpu:.1} % of it");
    // ~30 transfers of node 2 at ≥ 20 ms: the start-up waited on the drive
    assert!(wall >= 0.6, "start-up {wall} s: the SDO delay did not act\n{text}");
    // blocking, not spinning (a spin is ~100 %; the guest's emulated CPU makes each frame costlier than on
    // the host, where the in-memory test bounds it at 10 %)
    assert!(cpu <= 25.0, "the bridge used {cpu} % CPU while it waited for the drive\n{text}");
    if guest_kept_up("slow_sdo_drive_starts_under_sched_fifo_without_starving_the_guest", &text, 2) {
        assert_eq!(code, Some(0), "{text}");
        assert!(text.contains("orderly stop"), "{text}");
    }
}
