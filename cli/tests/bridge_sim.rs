//! `rmc bridge --sim` end to end on a host without CAN: the real `rmc` binary runs the master and the
//! telemetry writer against `rmc_drive_sim::DriveSim` in-process, by default in lockstep on simulated time
//! (`rmc_bridge::lockstep`), with `--sim-wall-clock` on the real-time runner and in-memory buses (one per
//! `[[bus]]`), so CI exercises the whole path without vcan.
//!
//! The checks count cycles, not milliseconds: the simulated drives advance one period per SYNC, so the
//! results do not depend on how loaded the host is (on the wall clock an overrun skips a deadline, which
//! only shortens the run in cycles). Each run is 250 Hz for ≤ 2.5 s, with a feedback timeout of 10 cycles
//! and a feedback window of 0.9 periods, so that a loaded host that starves the drives' thread for a few
//! milliseconds does not stop the wall-clock arm. Lockstep runs are checked to be bit-reproducible and to
//! lose no frame with the host's CPUs kept busy.

use rmc_bridge::telemetry::{candump, read_log, LogRecord};
use rmc_core::control::setup::ControllerSetup;
use rmc_core::control::{Input, LawKind};
use rmc_core::{LoadOptions, Model};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn planar2_urdf() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../core/robots/planar2.urdf")
}

/// The planar 2-link arm on one bus, two CiA 402 drives, 250 Hz.
const CIA: &str = r#"
[master]
node_id = 127
heartbeat_ms = 100
rate_hz = 250

[safety]
feedback_timeout_cycles = 10

[[bus]]
interface = "can0"

[[joint]]
name = "joint1"
bus = "can0"
protocol = "cia402"
node_id = 1
gear_ratio = 50.0
max_torque_nm = 100.0
rated_torque_mnm = 1000
counts_per_rad = 651.8986469044033

[[joint]]
name = "joint2"
bus = "can0"
protocol = "cia402"
node_id = 2
gear_ratio = 50.0
direction = -1
offset_counts = 1000
max_torque_nm = 50.0
rated_torque_mnm = 500
counts_per_rad = 651.8986469044033
"#;

/// joint1 CiA 402 on can0, joint2 an MIT motor on can1, 250 Hz.
const MIXED: &str = r#"
[master]
rate_hz = 250

[safety]
feedback_timeout_cycles = 10

[[bus]]
interface = "can0"

[[bus]]
interface = "can1"

[[joint]]
name = "joint1"
bus = "can0"
protocol = "cia402"
node_id = 1
gear_ratio = 50.0
max_torque_nm = 100.0
rated_torque_mnm = 1000
counts_per_rad = 651.8986469044033

[[joint]]
name = "joint2"
bus = "can1"
protocol = "mit"
node_id = 2
gear_ratio = 2.0
direction = -1
max_torque_nm = 50.0
p_max = 12.5
v_max = 50.0
t_max = 30.0
master_id = 0x7E
command_timeout_ms = 40
"#;

struct Run {
    out: Output,
    log: tempfile::TempDir,
}

impl Run {
    fn stdout(&self) -> String {
        String::from_utf8_lossy(&self.out.stdout).into_owned()
    }
    fn stderr(&self) -> String {
        String::from_utf8_lossy(&self.out.stderr).into_owned()
    }
    fn code(&self) -> Option<i32> {
        self.out.status.code()
    }
    fn records(&self) -> Vec<LogRecord> {
        let c = read_log(&self.log.path().join("cycles.rmclog")).unwrap();
        assert_eq!(c.torn_tail, None, "an orderly stop leaves no torn tail");
        c.records
    }
    /// `records lost` of the statistics (a late poll that finished two cycles at once leaves one record).
    fn records_lost(&self) -> u64 {
        let out = self.stdout();
        let line = out.lines().find(|l| l.starts_with("records lost")).unwrap();
        line.split_whitespace().last().unwrap().parse().unwrap()
    }
    /// The master's cycle count from its report line `  N cycles, ...`.
    fn master_cycles(&self) -> u64 {
        let out = self.stdout();
        let line = out.lines().find(|l| l.split_whitespace().nth(1) == Some("cycles,")).unwrap();
        line.split_whitespace().next().unwrap().parse().unwrap()
    }
}

fn bridge(config: &str, extra: &[&str]) -> Run {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("bridge.toml");
    std::fs::write(&cfg, config).unwrap();
    let log = tempfile::tempdir().unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_rmc"))
        .arg("bridge")
        .arg("--sim")
        .arg("--no-rt")
        .args(["--feedback-window", "0.9"])
        .arg("--config")
        .arg(&cfg)
        .arg("--urdf")
        .arg(planar2_urdf())
        .arg("--log")
        .arg(log.path())
        .args(extra)
        .output()
        .expect("run rmc bridge");
    Run { out, log }
}

/// The 12-bit kp field of an MIT command; `None` for the special frames (enter / exit motor mode,
/// zero: seven 0xFF bytes and a code).
fn kp_raw(d: &[u8]) -> Option<u16> {
    (d.len() == 8 && d[..7] != [0xFF; 7]).then(|| (u16::from(d[3] & 0xF) << 8) | u16::from(d[4]))
}

fn planar2() -> Model {
    Model::from_urdf_file(&planar2_urdf(), &LoadOptions::default()).unwrap()
}

/// Replays the logged controller inputs through a controller built as the bridge builds it
/// (`ControllerSetup` at the rate, default gains) and returns the number of steps compared; panics
/// on the first torque that is not bit-identical to the logged controller output.
fn replay(records: &[LogRecord], law: LawKind, rate: f64) -> usize {
    let model = planar2();
    let mut c = ControllerSetup::new(law, rate).build(&model, None).unwrap();
    let mut steps = 0;
    for r in records.iter().filter(|r| r.tick >= 0) {
        if r.tick != steps as i64 {
            break; // a lost record: the controller's state cannot be replayed past it
        }
        let input = Input { q: &r.q, qd: &r.qd, q_ref: &r.q_ref, qd_ref: &r.qd_ref, qdd_ref: &r.qdd_ref, task: None };
        if r.activated {
            c.activate(&input).unwrap();
        }
        let out = c.step(&input).unwrap();
        for (i, (a, b)) in out.tau.iter().zip(&r.tau_ctrl).enumerate() {
            assert_eq!(a.to_bits(), b.to_bits(), "cycle {} joint {i}: replay {a} vs logged {b}", r.cycle);
        }
        steps += 1;
    }
    steps
}

#[test]
fn quintic_run_logs_every_cycle_and_replays_bit_for_bit() {
    quintic_run(&[]);
}

#[test]
fn quintic_run_on_the_wall_clock_logs_every_cycle_and_replays_bit_for_bit() {
    quintic_run(&["--sim-wall-clock"]);
}

/// The quintic run's checks, in lockstep (`mode` empty) or on the wall clock.
fn quintic_run(mode: &[&str]) {
    let mut args = vec!["--controller", "computed-torque", "--trajectory", "quintic", "--duration", "2.5"];
    args.extend_from_slice(mode);
    let run = bridge(CIA, &args);
    assert_eq!(run.code(), Some(0), "stdout:\n{}\nstderr:\n{}", run.stdout(), run.stderr());
    let out = run.stdout();
    assert!(out.contains("orderly stop (end of --duration)"), "{out}");
    for key in ["wake-up latency", "cycle time", "missed deadlines", "frames lost"] {
        assert!(out.contains(key), "statistics line `{key}` missing:\n{out}");
    }
    assert!(run.stderr().contains("bus load"), "the bus-load plan is printed before start");
    // one record per master cycle, numbered without gaps
    let records = run.records();
    let cycles = run.master_cycles();
    // (the report is written inside the last cycle, before the master counts it; a late poll on a
    // loaded host can finish two cycles at once, whose first record is then counted as lost)
    let lost = run.records_lost();
    assert_eq!(
        records.len() as u64 + lost,
        cycles + 1,
        "one record per cycle: {} records, {cycles} cycles",
        records.len()
    );
    assert!(records.windows(2).all(|w| w[1].cycle > w[0].cycle));
    assert_eq!(records.last().unwrap().cycle, cycles);
    // running for 2.5 s at 250 Hz: at least 2 s of controller ticks even with skipped deadlines
    let ticks = records.iter().filter(|r| r.tick >= 0).count();
    assert!(ticks >= 500, "{ticks} controller ticks");
    // the quintic moves +0.5 rad from the measured start; computed torque tracks it within 10 mrad
    // (the CiA 402 command acts one period late and the encoder has 2^12 counts per motor turn)
    let running: Vec<&LogRecord> = records.iter().filter(|r| r.tick >= 0).collect();
    let moved = running.last().unwrap().q_ref[0] - running[0].q_ref[0];
    assert!((moved - 0.5).abs() < 1e-6, "quintic amplitude {moved}");
    let err = running.iter().flat_map(|r| r.q.iter().zip(&r.q_ref).map(|(a, b)| (a - b).abs())).fold(0.0, f64::max);
    assert!(err < 1e-2, "max tracking error {err} rad");
    // every logged torque command is finite and within the joints' limits
    assert!(records.iter().all(|r| r.tau_cmd[0].abs() <= 100.0 && r.tau_cmd[1].abs() <= 50.0));
    // replay through the core: bit for bit (every tick when none was lost)
    let replayed = replay(&records, LawKind::from_name("computed-torque").unwrap(), 250.0);
    // with feedback lost on the wall clock (a loaded host) the replay matches up to the first stale tick
    // (seen: 16 of 625 in a fresh-clone CI run); the lockstep test checks the bit-for-bit replay of a
    // whole run, which never loses a frame
    assert!(replayed == ticks || lost > 0 && replayed >= 1, "{replayed} of {ticks} ticks replayed ({lost} lost)");
    // the frame log: one SYNC (0x080) per cycle on can0, in time order
    let frames =
        candump::read(std::io::BufReader::new(std::fs::File::open(run.log.path().join("frames.log")).unwrap()))
            .unwrap();
    let syncs = frames.iter().filter(|e| e.frame.id == 0x080 && !e.frame.extended && e.interface == "can0").count();
    assert_eq!(syncs as u64, cycles + 1, "one SYNC per cycle");
    assert!(
        frames.windows(2).all(|w| w[0].t_us <= w[1].t_us + 1_000),
        "frame log in time order (1 ms slack between threads' stamps)"
    );
}

#[test]
fn silent_drive_stops_the_run_with_a_report_naming_it() {
    let run = bridge(CIA, &["--controller", "pd-gravity", "--duration", "2.5", "--sim-fault", "2:silent@0.5"]);
    assert_eq!(run.code(), Some(1), "stdout:\n{}\nstderr:\n{}", run.stdout(), run.stderr());
    let text = format!("{}{}", run.stdout(), run.stderr());
    assert!(text.contains("joint2") && text.contains("node 2"), "{text}");
    // stopped well before the 2.5 s of the duration (~125 cycles in at 250 Hz)
    let records = run.records();
    assert!((records.len() as u64) < 400, "{} cycles", records.len());
    assert_eq!(records.len() as u64 + run.records_lost(), run.master_cycles() + 1);
}

#[test]
fn mixed_cia402_and_mit_buses_hold_and_stop_in_order() {
    let run = bridge(MIXED, &["--controller", "pid", "--duration", "1"]);
    assert_eq!(run.code(), Some(0), "stdout:\n{}\nstderr:\n{}", run.stdout(), run.stderr());
    let records = run.records();
    // holding the measured position: within 20 mrad while running (MIT quantization 12.5/2^15 rad, a
    // gravity-loaded planar arm)
    let running: Vec<&LogRecord> = records.iter().filter(|r| r.tick >= 0).collect();
    assert!(running.len() >= 200, "{} ticks", running.len());
    let err = running.iter().flat_map(|r| r.q.iter().zip(&r.q_ref).map(|(a, b)| (a - b).abs())).fold(0.0, f64::max);
    assert!(err < 2e-2, "hold error {err} rad");
    let frames =
        candump::read(std::io::BufReader::new(std::fs::File::open(run.log.path().join("frames.log")).unwrap()))
            .unwrap();
    assert!(frames.iter().any(|e| e.interface == "can1" && e.frame.id == 0x002), "MIT commands on can1");
    // pure torque by default: kp = 0 in every MIT command (enable, run, stop)
    assert!(frames
        .iter()
        .filter(|e| e.interface == "can1" && e.frame.id == 0x002 && e.frame.len == 8)
        .all(|e| kp_raw(e.frame.payload()).unwrap_or(0) == 0));
    assert!(frames.iter().any(|e| e.interface == "can0" && e.frame.id == 0x201), "RPDO1 on can0");
}

#[test]
fn mit_pd_mode_sends_the_joint_pd_to_the_motor() {
    let run = bridge(MIXED, &["--controller", "pd-gravity", "--trajectory", "quintic", "--duration", "1", "--mit-pd"]);
    assert_eq!(run.code(), Some(0), "stdout:\n{}\nstderr:\n{}", run.stdout(), run.stderr());
    let frames =
        candump::read(std::io::BufReader::new(std::fs::File::open(run.log.path().join("frames.log")).unwrap()))
            .unwrap();
    // MIT command layout (rmc_can::mit): b3 = v[3:0] << 4 | kp[11:8], b4 = kp[7:0]
    let commands: Vec<&[u8]> = frames
        .iter()
        .filter(|e| e.interface == "can1" && e.frame.id == 0x002 && e.frame.len == 8)
        .map(|e| e.frame.payload())
        .collect();
    assert!(
        commands.iter().any(|d| kp_raw(d).is_some_and(|kp| kp > 0)),
        "some MIT command carries kp > 0 with --mit-pd"
    );
    let records = run.records();
    let err = records
        .iter()
        .filter(|r| r.tick >= 0)
        .flat_map(|r| r.q.iter().zip(&r.q_ref).map(|(a, b)| (a - b).abs()))
        .fold(0.0, f64::max);
    assert!(err < 5e-2, "max tracking error {err} rad");
}

#[test]
fn bad_inputs_fail_before_any_bus() {
    let run = bridge(CIA, &["--controller", "no-such-law"]);
    assert_eq!(run.code(), Some(2));
    let run = bridge(&CIA.replace("joint2", "elbow"), &["--controller", "pid"]);
    assert_eq!(run.code(), Some(2));
    assert!(run.stderr().contains("joint2") || run.stderr().contains("elbow"), "{}", run.stderr());
}

#[cfg(target_os = "linux")]
#[test]
fn sigint_stops_in_order_with_exit_zero_and_a_complete_log() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("bridge.toml");
    std::fs::write(&cfg, CIA).unwrap();
    let log = dir.path().join("log");
    let child = Command::new(env!("CARGO_BIN_EXE_rmc"))
        .args(["bridge", "--sim", "--no-rt", "--controller", "pd-gravity", "--config"])
        .arg(&cfg)
        .arg("--urdf")
        .arg(planar2_urdf())
        .arg("--log")
        .arg(&log)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // bounded wait (by attempts) for 50 controller ticks in the log
    let mut ready = false;
    for _ in 0..400 {
        if read_log(&log.join("cycles.rmclog")).is_ok_and(|c| c.records.iter().filter(|r| r.tick >= 0).count() >= 50) {
            ready = true;
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(25));
    }
    let pid = i32::try_from(child.id()).unwrap();
    // SAFETY: a signal to our own child.
    unsafe { libc::kill(pid, libc::SIGINT) };
    let out = child.wait_with_output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(ready, "no 50 ticks logged\n{stdout}");
    assert_eq!(out.status.code(), Some(0), "{stdout}\n{}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.contains("interrupted"), "{stdout}");
    assert!(stdout.contains("every drive disabled"), "{stdout}");
    let c = read_log(&log.join("cycles.rmclog")).unwrap();
    assert_eq!(c.torn_tail, None);
    assert!(c.records.windows(2).all(|w| w[1].cycle > w[0].cycle));
}

/// A logged frame: interface, id, data, µs since the first frame.
type Logged = (String, u32, Vec<u8>, u64);

/// The cycle records of a lockstep run with its header stripped, and its frames.
fn lockstep_run(config: &str, args: &[&str]) -> (Vec<LogRecord>, Vec<Logged>, Run) {
    let run = bridge(config, args);
    assert_eq!(run.code(), Some(0), "stdout:\n{}\nstderr:\n{}", run.stdout(), run.stderr());
    let records = run.records();
    let frames =
        candump::read(std::io::BufReader::new(std::fs::File::open(run.log.path().join("frames.log")).unwrap()))
            .unwrap();
    let t0 = frames.first().map_or(0, |e| e.t_us);
    let frames =
        frames.iter().map(|e| (e.interface.clone(), e.frame.id, e.frame.payload().to_vec(), e.t_us - t0)).collect();
    (records, frames, run)
}

#[test]
fn two_lockstep_runs_give_identical_cycle_and_frame_logs() {
    let args = ["--controller", "computed-torque", "--trajectory", "quintic", "--duration", "1"];
    let (r1, f1, run) = lockstep_run(CIA, &args);
    let (r2, f2, _) = lockstep_run(CIA, &args);
    assert!(r1.iter().filter(|r| r.tick >= 0).count() >= 250, "{} records", r1.len());
    assert_eq!(r1.len(), r2.len());
    for (a, b) in r1.iter().zip(&r2) {
        // Debug prints every f64 in its shortest round-trip form: equal text is equal bits
        assert_eq!(format!("{a:?}"), format!("{b:?}"), "cycle {} differs", a.cycle);
    }
    assert_eq!(f1, f2, "the frame logs differ");
    // the whole record stream, not only the numbers: the writer's bytes after the header are the same
    let out = run.stdout();
    assert!(out.contains("lockstep on simulated time"), "{out}");
    assert!(out.lines().any(|l| l.starts_with("missed deadlines") && l.ends_with(" 0")), "{out}");
}

/// Spins `n` threads until the returned flag is set: the host's CPUs kept busy.
fn busy_loops(n: usize) -> (std::sync::Arc<std::sync::atomic::AtomicBool>, Vec<std::thread::JoinHandle<u64>>) {
    use std::sync::atomic::{AtomicBool, Ordering};
    let stop = std::sync::Arc::new(AtomicBool::new(false));
    let handles = (0..n)
        .map(|_| {
            let s = std::sync::Arc::clone(&stop);
            std::thread::spawn(move || {
                let mut k = 0u64;
                while !s.load(Ordering::Relaxed) {
                    k = std::hint::black_box(k.wrapping_add(1));
                }
                k
            })
        })
        .collect();
    (stop, handles)
}

#[test]
fn the_ur5_example_under_sim_loses_no_frame_on_a_busy_host() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let config = std::fs::read_to_string(root.join("can-bridge/examples/ur5.toml")).unwrap();
    let (stop, loops) = busy_loops(2);
    let t0 = std::time::Instant::now();
    let log = tempfile::tempdir().unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_rmc"))
        .args(["bridge", "--sim", "--no-rt", "--controller", "pd-gravity", "--duration", "1", "--config"])
        .arg(root.join("can-bridge/examples/ur5.toml"))
        .arg("--urdf")
        .arg(root.join("core/robots/ur5.urdf"))
        .arg("--log")
        .arg(log.path())
        .output()
        .unwrap();
    let wall = t0.elapsed();
    stop.store(true, std::sync::atomic::Ordering::Relaxed);
    let spins: u64 = loops.into_iter().map(|h| h.join().unwrap()).sum();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    eprintln!("UR5 --sim, 1 s at 500 Hz with 2 busy loops: {wall:?} wall ({spins} spins)");
    assert!(spins > 0, "the busy loops did not run");
    assert_eq!(out.status.code(), Some(0), "stdout:\n{stdout}\nstderr:\n{stderr}");
    assert!(config.contains("rate_hz = 500"), "the example's rate changed: update the cycle count below");
    assert!(stdout.contains("orderly stop (end of --duration)"), "{stdout}");
    for line in ["frames lost       0", "missed deadlines  0", "records lost      0"] {
        assert!(stdout.lines().any(|l| l == line), "`{line}` missing:\n{stdout}");
    }
    assert!(stdout.contains(" 0 feedback frames lost"), "{stdout}");
    assert!(stdout.lines().all(|l| !l.contains("missing") || l.ends_with("missing 0 cycles")), "{stdout}");
    let c = read_log(&log.path().join("cycles.rmclog")).unwrap();
    assert!(c.records.iter().filter(|r| r.tick >= 0).count() >= 500, "{} records", c.records.len());
}

#[test]
fn sim_is_documented_and_a_missing_can_interface_says_what_to_do() {
    let help = Command::new(env!("CARGO_BIN_EXE_rmc")).args(["bridge", "--help"]).output().unwrap();
    let help = String::from_utf8_lossy(&help.stdout);
    assert!(help.lines().any(|l| l.trim() == "--sim"), "`--sim` not in --help:\n{help}");
    for flag in [
        "--sim-wall-clock",
        "--sim-fault",
        "--sdo-timeout-ms",
        "--boot-timeout-ms",
        "--enable-timeout-cycles",
        "--feedback-window",
        "--stop-timeout-ms",
    ] {
        assert!(help.contains(flag), "`{flag}` not in --help:\n{help}");
    }
    assert!(help.contains("lockstep on simulated time"), "{help}");
    // without --sim, an interface that does not exist (or a kernel without SocketCAN)
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("bridge.toml");
    std::fs::write(&cfg, CIA.replace("can0", "rmcnosuch0")).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_rmc"))
        .args(["bridge", "--no-rt", "--controller", "pd-gravity", "--config"])
        .arg(&cfg)
        .arg("--urdf")
        .arg(planar2_urdf())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("cannot open CAN interface rmcnosuch0"), "{stderr}");
    assert!(
        stderr.contains("`sudo ip link add dev rmcnosuch0 type vcan && sudo ip link set up rmcnosuch0`"),
        "{stderr}"
    );
    assert!(stderr.contains("--sim"), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}
