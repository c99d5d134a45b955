//! `rmc bridge`: drives CAN-connected arms with the control core (see `rmc_bridge` for the master and
//! its runner): loads the arm and the bridge configuration, checks the configuration against the arm
//! and the bus load, builds the controller exactly as `rmc sim` does
//! (`rmc_core::control::setup::ControllerSetup`), runs the master on the SocketCAN buses until Ctrl-C,
//! `--duration` or a fault, then prints the loop statistics and the master's report.
//!
//! Exit status: 0 after an orderly stop (Ctrl-C / SIGTERM, end of `--duration`), 1 after a stop on a
//! fault (feedback timeout, EMCY, drive fault, reboot, bus-off, ...), 2 when the start-up failed or the
//! input is wrong.
//!
//! `--sim` runs the drives of the configuration in-process (`rmc_drive_sim::DriveSim`) instead of
//! opening SocketCAN, so the whole path runs on a host without CAN. By default in lockstep with the
//! master on simulated time (`rmc_bridge::lockstep`: one thread, deterministic, no lost frame whatever
//! the host's load, as fast as the CPU allows); with `--sim-wall-clock` the drives run in a thread on
//! an in-memory bus per `[[bus]]` and the master on its real-time loop, racing the wall clock as real
//! drives do (frames are lost when the host is busy).
//!
//! Every wait of the start-up and the stop has a flag (`--boot-timeout-ms`, `--sdo-timeout-ms`,
//! `--enable-timeout-cycles`, `--feedback-window`, `--stop-timeout-ms`), so that a slow host (an emulated
//! test guest) can be given room; the waits past NMT start count control cycles.

use crate::arm::ArmArgs;
use crate::CliError;
use clap::Args;
use rmc_bridge::runner::{self, RunOutcome, RunnerOptions};
use rmc_bridge::telemetry::{self, LogHeader, TelemetryConfig};
use rmc_bridge::{Master, MasterOptions, MitCommandMode, Reference};
use rmc_can::BridgeConfig;
use rmc_core::control::params::GainsFile;
use rmc_core::control::setup::ControllerSetup;
use rmc_core::control::{check_gains_file, LawKind};
use rmc_core::trajectory::{JointTrajectory, Spline};
use rmc_core::Model;
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;

/// Arguments of `rmc bridge`.
#[derive(Args, Debug)]
pub struct BridgeArgs {
    /// Bridge configuration (TOML): buses, joints, master rate and heartbeats, safety.
    #[arg(long, value_name = "FILE.toml")]
    config: PathBuf,
    #[command(flatten)]
    arm: ArmArgs,
    /// Control law (see `rmc sim --list`).
    #[arg(long, value_name = "NAME")]
    controller: String,
    /// Gains file (TOML): one [<controller>] table per law and a [common] table (as `rmc sim`).
    #[arg(long, value_name = "FILE.toml")]
    gains: Option<PathBuf>,
    /// Reference from the position measured at enable: quintic (+0.5 rad inside the limits in 2 s, then
    /// hold), sine, excite, or a CSV file `t,q_1..q_n` whose first point is within --start-tolerance.
    /// Default: hold the measured position.
    #[arg(long, value_name = "quintic|sine|excite|FILE.csv")]
    trajectory: Option<String>,
    /// Largest distance of a CSV trajectory's first point from the measured position, rad (m).
    #[arg(long, value_name = "RAD", default_value_t = 0.05)]
    start_tolerance: f64,
    /// Run time once every drive is enabled, s, counted in control cycles (cycles × period); default until Ctrl-C.
    #[arg(long, value_name = "S")]
    duration: Option<f64>,
    /// Write the telemetry into this directory: cycles.rmclog (read with `rmc log`) and frames.log (candump format).
    #[arg(long, value_name = "DIR")]
    log: Option<PathBuf>,
    /// MIT motors close a joint PD at their own rate (kp, kd from the default PD gains at the rate) with the
    /// model torque as feedforward, instead of pure torque commands.
    #[arg(long)]
    mit_pd: bool,
    /// No real-time settings (SCHED_FIFO, mlockall); the 1 ns timer slack is still set.
    #[arg(long)]
    no_rt: bool,
    /// SCHED_FIFO priority of the loop (1-99).
    #[arg(long, value_name = "P", default_value_t = 80)]
    priority: i32,
    /// Pin the loop to this CPU.
    #[arg(long, value_name = "N")]
    cpu: Option<usize>,
    /// How long one SDO transfer of the start-up may take, ms.
    #[arg(long, value_name = "MS", default_value_t = MasterOptions::default().sdo_timeout_ms)]
    sdo_timeout_ms: u32,
    /// How long to wait for every drive's boot-up after NMT reset communication, ms.
    #[arg(long, value_name = "MS", default_value_t = MasterOptions::default().boot_timeout_ms)]
    boot_timeout_ms: u32,
    /// How many control cycles each enable step may take after NMT start (first TPDO1/TPDO2, fault reset,
    /// 0x06, 0x07, 0x0F, MIT motor mode).
    #[arg(long, value_name = "CYCLES", default_value_t = MasterOptions::default().enable_timeout_cycles)]
    enable_timeout_cycles: u32,
    /// How long after SYNC the cycle waits for the feedback before computing with what it has, as a fraction of the period (0 < w < 1).
    #[arg(long, value_name = "W", default_value_t = MasterOptions::default().feedback_window)]
    feedback_window: f64,
    /// How long a stop waits for the drives to leave operation enabled before NMT pre-operational anyway, ms
    /// (counted in control cycles).
    #[arg(long, value_name = "MS", default_value_t = MasterOptions::default().stop_timeout_ms)]
    stop_timeout_ms: u32,
    /// Run against simulated drives in this process (those of `rmc drive-sim`, from the same configuration)
    /// instead of SocketCAN: no CAN interface needed. The master and the drives run in lockstep on simulated
    /// time: deterministic (two runs give the same cycle log), no frame ever lost, as fast as the CPU allows.
    #[arg(long)]
    sim: bool,
    /// With --sim: run the simulated drives in their own thread on in-memory buses and the master on its
    /// real-time loop, both on the wall clock (shows the loop's real timing; a busy host loses frames).
    #[arg(long, requires = "sim")]
    sim_wall_clock: bool,
    /// With --sim: inject a fault, NODE:KIND@T[:ARG] (as `rmc drive-sim --fault`). Repeatable.
    #[arg(long = "sim-fault", value_name = "NODE:KIND@T[:ARG]", requires = "sim")]
    sim_faults: Vec<String>,
    /// With --sim: initial joint positions, rad (model order); default 0 clamped into the limits.
    #[arg(long, value_name = "Q1,Q2,...", allow_hyphen_values = true, requires = "sim")]
    sim_q0: Option<String>,
}

fn input(msg: impl Into<String>) -> CliError {
    CliError::Input(msg.into())
}

/// The reference of `--trajectory`.
fn reference(args: &BridgeArgs, model: &Model) -> Result<Reference, CliError> {
    Ok(match args.trajectory.as_deref() {
        None | Some("hold") => Reference::Hold,
        Some("quintic") => Reference::Quintic,
        Some("sine") => Reference::Sine,
        Some("excite") => Reference::Excite,
        Some(file) => {
            if !(args.start_tolerance.is_finite() && args.start_tolerance >= 0.0) {
                return Err(input(format!("--start-tolerance {} must be ≥ 0", args.start_tolerance)));
            }
            let spline = Spline::from_csv_file(file, Some(model.nv()))
                .map_err(|e| CliError::in_file(std::path::Path::new(file), e))?;
            Reference::Trajectory { trajectory: JointTrajectory::from(spline), tolerance: args.start_tolerance }
        }
    })
}

/// `--mit-pd`: the default PD gains of the joint-space PD laws at the rate (`K_P = M̄ ω²`,
/// `K_D = 2ζω M̄`, ζ = 1, see `rmc_core::control::defaults`).
fn mit_pd_gains(model: &Model, rate_hz: f64) -> Result<MitCommandMode, CliError> {
    use rmc_core::control::defaults::{mean_inertia_diagonal, pd_omega, OMEGA_MAX};
    let n = model.nv();
    let mbar = mean_inertia_diagonal(model)?;
    let zeta = vec![1.0; n];
    let omega = pd_omega(model, 1.0 / rate_hz, &zeta, &mbar, OMEGA_MAX)?;
    let kp = (0..n).map(|i| mbar[i] * omega[i] * omega[i]).collect();
    let kd = (0..n).map(|i| 2.0 * zeta[i] * omega[i] * mbar[i]).collect();
    Ok(MitCommandMode::Impedance { kp, kd })
}

/// Everything built before any bus is opened.
struct Prepared {
    model: Model,
    config: BridgeConfig,
    master: Master,
    law: LawKind,
}

fn prepare(args: &BridgeArgs) -> Result<Prepared, CliError> {
    let model = args.arm.load()?;
    let config =
        crate::dbc::load_config(&args.config).map_err(|e| CliError::in_file(&args.config, rmc_can::Error::from(e)))?;
    let problems = config.validate_all(&model.joint_names());
    if !problems.is_empty() {
        return Err(CliError::in_file(&args.config, CliError::InvalidConfig { problems }));
    }
    // the bus-load check (validate_all refused an overload already): print the plan
    for l in config.bus_loads() {
        eprintln!(
            "bridge: {} {} CiA 402 + {} MIT joints at {} Hz: bus load {:.1} % worst case ({:.1} % nominal) of {} kbit/s",
            l.interface,
            l.cia402_joints,
            l.mit_joints,
            l.rate_hz,
            100.0 * l.load(),
            100.0 * l.load_nominal(),
            l.bitrate / 1000
        );
    }
    let law = LawKind::from_name(&args.controller)?;
    let rate = f64::from(config.master.rate_hz);
    let mut setup = ControllerSetup::new(law, rate);
    if let Some(path) = &args.gains {
        let gains = GainsFile::from_file(path)?;
        check_gains_file(&gains)?;
        setup.gains = Some(gains);
    }
    let controller = setup.build(&model, None)?;
    let reference = reference(args, &model)?;
    if let Some(d) = args.duration {
        if !(d.is_finite() && d > 0.0) {
            return Err(input(format!("--duration {d} must be > 0 s")));
        }
    }
    let options = MasterOptions {
        mit_mode: if args.mit_pd { mit_pd_gains(&model, rate)? } else { MitCommandMode::Torque },
        sdo_timeout_ms: args.sdo_timeout_ms,
        boot_timeout_ms: args.boot_timeout_ms,
        enable_timeout_cycles: args.enable_timeout_cycles,
        feedback_window: args.feedback_window,
        stop_timeout_ms: args.stop_timeout_ms,
        ..MasterOptions::default()
    };
    let master = Master::new(&config, &model, controller, reference, options)?;
    Ok(Prepared { model, config, master, law })
}

fn runner_options(args: &BridgeArgs) -> RunnerOptions {
    let rt = if args.no_rt {
        rmc_bridge::rt::RtOptions { cpu: args.cpu, ..rmc_bridge::rt::RtOptions::none() }
    } else {
        rmc_bridge::rt::RtOptions { fifo_priority: Some(args.priority), cpu: args.cpu, lock_memory: true }
    };
    RunnerOptions { rt, duration_s: args.duration, ..RunnerOptions::default() }
}

fn header(args: &BridgeArgs, p: &Prepared) -> LogHeader {
    let mut meta = vec![
        ("command".to_string(), std::env::args().collect::<Vec<_>>().join(" ")),
        ("config".to_string(), args.config.display().to_string()),
        ("urdf".to_string(), args.arm.urdf.display().to_string()),
        ("trajectory".to_string(), args.trajectory.clone().unwrap_or_else(|| "hold".into())),
    ];
    if let Some(g) = &args.gains {
        meta.push(("gains".to_string(), g.display().to_string()));
    }
    LogHeader {
        version: telemetry::FORMAT_VERSION,
        start_unix_ns: rmc_bridge::rt::realtime_ns(),
        rate_hz: f64::from(p.config.master.rate_hz),
        joints: p.model.joint_names(),
        controller: p.law.name().to_string(),
        meta,
    }
}

/// The telemetry of `--log`, if asked: the loop's sink and the writer thread.
fn telemetry_of(
    args: &BridgeArgs,
    p: &Prepared,
    simulated: bool,
) -> Result<(Option<telemetry::TelemetrySink>, Option<telemetry::TelemetryWriter>), CliError> {
    let Some(dir) = &args.log else {
        return Ok((None, None));
    };
    let interfaces = p.config.buses.iter().map(|b| b.interface.clone()).collect();
    let header = header(args, p);
    let mut cfg = TelemetryConfig::new(dir, header.clone(), interfaces);
    if simulated {
        // frames are stamped with the simulated time: the frame log's clock starts at the run's start
        cfg.realtime_offset_ns = i128::from(header.start_unix_ns);
    }
    let (s, w) = telemetry::spawn(cfg)?;
    Ok((Some(s), Some(w)))
}

/// Closes the telemetry and says where it is.
fn close_telemetry(writer: Option<telemetry::TelemetryWriter>) -> Result<(), CliError> {
    if let Some(w) = writer {
        let (cycle_path, frame_path) = (w.cycle_path().to_path_buf(), w.frame_path().to_path_buf());
        let r = w.finish()?;
        eprintln!(
            "bridge: telemetry: {} cycles in {}, {} frames in {}",
            r.cycles,
            cycle_path.display(),
            r.frames,
            frame_path.display()
        );
    }
    Ok(())
}

/// Runs the loop on `buses` with telemetry if asked, then reports.
fn run_on<T: runner::DefaultWaiter>(
    args: &BridgeArgs,
    p: &mut Prepared,
    buses: &mut [T],
    stop: &AtomicBool,
) -> Result<(), CliError> {
    let (mut sink, writer) = telemetry_of(args, p, false)?;
    let opts = runner_options(args);
    let outcome = runner::run(&mut p.master, buses, stop, &opts, sink.as_mut())?;
    close_telemetry(writer)?;
    finish(&outcome, false)
}

fn finish(o: &RunOutcome, lockstep: bool) -> Result<(), CliError> {
    for w in &o.rt.warnings {
        eprintln!("warning: {w}");
    }
    if lockstep {
        crate::print_report_line(format_args!(
            "real time         none: --sim runs in lockstep on simulated time (--sim-wall-clock for the real-time loop)"
        ));
    } else {
        crate::print_report_line(format_args!("real time         {}", o.rt));
    }
    if let Some(s) = &o.startup {
        crate::print_report_line(format_args!("start-up          {s}"));
    }
    crate::print_report_line(format_args!("{}", o.stats));
    crate::print_report_line(format_args!("{}", o.report));
    if let Some(e) = &o.transport_error {
        eprintln!("error: transport: {e}");
    }
    match o.exit_code() {
        0 => Ok(()),
        code => Err(CliError::BridgeStopped { code: code.clamp(1, 255) as u8, message: o.report.message.clone() }),
    }
}

/// Runs `rmc bridge`.
pub fn run(args: &BridgeArgs) -> Result<(), CliError> {
    let mut p = prepare(args)?;
    let stop = runner::install_signal_handlers().map_err(|e| input(format!("cannot install signal handlers: {e}")))?;
    if args.sim {
        return sim::run(args, &mut p, stop);
    }
    imp::run(args, &mut p, stop)
}

mod sim {
    use super::{close_telemetry, finish, input, run_on, telemetry_of, BridgeArgs, Prepared};
    use crate::CliError;
    use rmc_bridge::lockstep::{self, DriveFrames, LockstepOptions, SimulatedDrives};
    use rmc_can::transport::MemoryBus;
    use rmc_can::ClassicFrame;
    use rmc_drive_sim::runner::{self as sim_runner, RunOptions};
    use rmc_drive_sim::{DriveSim, FaultSpec, Output, SimConfig, SimOptions};
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::sync::Arc;
    use std::time::Duration;

    /// The simulated drives of the configuration.
    fn build(args: &BridgeArgs, p: &Prepared) -> Result<DriveSim<ClassicFrame>, CliError> {
        let file = SimConfig::from_file(&args.config).map_err(|e| CliError::in_file(&args.config, e))?;
        let mut faults = file.faults;
        for f in &args.sim_faults {
            faults.push(FaultSpec::parse(f).map_err(|e| input(format!("--sim-fault {f}: {e}")))?);
        }
        let q0 = match &args.sim_q0 {
            None => None,
            Some(s) => Some(
                s.split(',')
                    .map(|v| v.trim().parse::<f64>().map_err(|_| input(format!("--sim-q0: `{v}` is not a number"))))
                    .collect::<Result<Vec<f64>, CliError>>()?,
            ),
        };
        let opts = SimOptions { q0, faults, ..SimOptions::default() };
        Ok(DriveSim::new(&p.model, &file.bridge, &opts)?)
    }

    /// `--sim`: the drives and the master in lockstep on simulated time.
    pub(super) fn run(args: &BridgeArgs, p: &mut Prepared, stop: &AtomicBool) -> Result<(), CliError> {
        let sim = build(args, p)?;
        if args.sim_wall_clock {
            return wall_clock(args, p, sim, stop);
        }
        let mut drives = Drives { sim, out: Output::new() };
        let (mut sink, writer) = telemetry_of(args, p, true)?;
        let opts = LockstepOptions { duration_s: args.duration };
        let t0 = std::time::Instant::now();
        let outcome = lockstep::run(&mut p.master, &mut drives, stop, &opts, sink.as_mut())?;
        let wall = t0.elapsed().as_secs_f64();
        close_telemetry(writer)?;
        let simulated = outcome.report.counters.cycles as f64 / f64::from(p.config.master.rate_hz);
        eprintln!(
            "bridge: lockstep: {simulated:.3} s simulated ({} cycles) in {wall:.3} s wall ({:.1}× real time)",
            outcome.report.counters.cycles,
            if wall > 0.0 { simulated / wall } else { 0.0 }
        );
        finish(&outcome, true)
    }

    /// [`DriveSim`] as the lockstep loop drives it; its events go to stderr as `rmc drive-sim` logs them.
    struct Drives {
        sim: DriveSim<ClassicFrame>,
        out: Output<ClassicFrame>,
    }

    impl Drives {
        fn take(&mut self, out: &mut DriveFrames) {
            for e in self.out.events.drain(..) {
                eprintln!("drive-sim: {e}");
            }
            out.extend(self.out.frames.drain(..).map(|o| (o.bus, o.frame)));
        }
    }

    impl SimulatedDrives for Drives {
        fn on_master_frame(&mut self, bus: usize, frame: &ClassicFrame, out: &mut DriveFrames) -> Result<(), String> {
            let r = self.sim.handle(bus, frame, &mut self.out).map_err(|e| e.to_string());
            self.take(out);
            r
        }

        fn idle(&mut self, dt_ns: u64, out: &mut DriveFrames) {
            self.sim.idle(Duration::from_nanos(dt_ns), &mut self.out);
            self.take(out);
        }

        fn sync_driven(&self) -> bool {
            self.sim.sync_driven()
        }
    }

    /// `--sim --sim-wall-clock`: the drives in a thread of this process, one in-memory bus per `[[bus]]`,
    /// the master on its real-time loop.
    fn wall_clock(
        args: &BridgeArgs,
        p: &mut Prepared,
        mut sim: DriveSim<ClassicFrame>,
        stop: &AtomicBool,
    ) -> Result<(), CliError> {
        let buses: Vec<MemoryBus> = p.config.buses.iter().map(|_| MemoryBus::new()).collect();
        let mut theirs = Vec::new();
        for b in &buses {
            theirs.push(b.endpoint().map_err(rmc_can::Error::from)?);
        }
        // the drives' power-on boot-ups go out before the master listens (as on a real bus powered
        // earlier): wait for them (bounded), then connect the master
        let boot_ups: Vec<u64> = p
            .config
            .buses
            .iter()
            .map(|b| {
                p.config.joints_on(&b.interface).filter(|j| j.protocol_kind() == rmc_can::Protocol::Cia402).count()
                    as u64
            })
            .collect();
        let sim_stop = Arc::new(AtomicBool::new(false));
        let sim_stop2 = Arc::clone(&sim_stop);
        let handle = std::thread::Builder::new()
            .name("drive-sim".into())
            .spawn(move || {
                let mut log = |e: &rmc_drive_sim::SimEvent| eprintln!("drive-sim: {e}");
                sim_runner::run(&mut sim, &mut theirs, &sim_stop2, RunOptions::default(), &mut log)
            })
            .map_err(|e| input(format!("cannot start the simulated drives: {e}")))?;
        for _ in 0..400 {
            let sent: Result<Vec<u64>, _> = buses.iter().map(MemoryBus::frames_sent).collect();
            if sent.is_ok_and(|s| s.iter().zip(&boot_ups).all(|(s, b)| s >= b)) {
                break;
            }
            std::thread::sleep(Duration::from_millis(5));
        }
        let mut ours = Vec::new();
        for b in &buses {
            ours.push(b.endpoint().map_err(rmc_can::Error::from)?);
        }
        let result = run_on(args, p, &mut ours, stop);
        sim_stop.store(true, Ordering::SeqCst);
        match handle.join() {
            Ok(Ok(_)) => {}
            Ok(Err(e)) => eprintln!("warning: simulated drives: {e}"),
            Err(_) => eprintln!("warning: simulated drives: the thread panicked"),
        }
        result
    }
}

#[cfg(target_os = "linux")]
mod imp {
    use super::{run_on, BridgeArgs, Prepared};
    use crate::CliError;
    use rmc_can::transport::socketcan::SocketCanTransport;
    use std::sync::atomic::AtomicBool;

    pub(super) fn run(args: &BridgeArgs, p: &mut Prepared, stop: &AtomicBool) -> Result<(), CliError> {
        let mut buses = Vec::new();
        for b in &p.config.buses {
            let t = SocketCanTransport::open(&b.interface).map_err(|e| open_error(&b.interface, &e))?;
            buses.push(t);
        }
        run_on(args, p, &mut buses, stop)
    }

    /// The error of a bus that does not open; a missing interface says how to create a virtual one and that
    /// `--sim` needs none.
    fn open_error(interface: &str, e: &rmc_can::TransportError) -> CliError {
        let code = match e {
            rmc_can::TransportError::Io(io) => io.raw_os_error(),
            _ => None,
        };
        let create = format!(
            "for a virtual bus: `sudo ip link add dev {interface} type vcan && sudo ip link set up {interface}`; \
             or run against simulated drives in this process, no CAN needed, with --sim"
        );
        match code {
            Some(libc::ENODEV) | Some(libc::ENXIO) => {
                CliError::Input(format!("cannot open CAN interface {interface}: no such interface ({e}); {create}"))
            }
            Some(libc::EAFNOSUPPORT) | Some(libc::EPROTONOSUPPORT) => CliError::Input(format!(
                "cannot open CAN interface {interface}: this kernel has no SocketCAN ({e}: load it with \
                 `sudo modprobe can-raw vcan`, or use a kernel built with CONFIG_CAN); then {create}"
            )),
            _ => CliError::Input(format!("cannot open CAN interface {interface}: {e}; {create}")),
        }
    }
}

#[cfg(not(target_os = "linux"))]
mod imp {
    use super::{input, BridgeArgs, Prepared};
    use crate::CliError;
    use std::sync::atomic::AtomicBool;

    pub(super) fn run(_: &BridgeArgs, _: &mut Prepared, _: &AtomicBool) -> Result<(), CliError> {
        Err(input("rmc bridge needs SocketCAN (Linux); --sim runs it against simulated drives"))
    }
}
