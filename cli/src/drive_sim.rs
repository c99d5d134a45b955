//! `rmc drive-sim`: simulated servo drives for every joint of a bridge configuration, on its
//! SocketCAN buses (see `rmc_drive_sim` for what the drives do and how time runs).
//!
//! Logs state changes and faults to stderr (not frames). SIGINT / SIGTERM stop it cleanly
//! (exit status 0).

use crate::arm::ArmArgs;
use crate::CliError;
use clap::Args;
use rmc_drive_sim::{
    CstStop, DriveSim, FaultSpec, SimConfig, SimOptions, DEFAULT_BRAKE_ENGAGE_MS, DEFAULT_BRAKE_RELEASE_MS,
    DEFAULT_BRAKE_TORQUE_RATIO, DEFAULT_TORQUE_LAG_S,
};
use std::path::PathBuf;

/// Arguments of `rmc drive-sim`.
#[derive(Args, Debug)]
pub struct DriveSimArgs {
    /// Bridge configuration (TOML): buses, joints, master rate, [[fault]] list.
    #[arg(long, value_name = "FILE.toml")]
    config: PathBuf,
    #[command(flatten)]
    arm: ArmArgs,
    /// Inject a fault, NODE:KIND@T[:ARG] (T in simulated seconds, e.g. 3:emcy@2.5:0x2310). Repeatable; added to the config's [[fault]] list.
    #[arg(long = "fault", value_name = "NODE:KIND@T[:ARG]", value_parser = parse_fault)]
    faults: Vec<FaultSpec>,
    /// Initial joint positions, rad (model order); default 0 clamped into the limits.
    #[arg(long, value_name = "Q1,Q2,...", value_parser = parse_list, allow_hyphen_values = true)]
    q0: Option<Positions>,
    /// Time constant of the drives' first-order torque lag, ms (0 = none).
    #[arg(long, value_name = "MS", default_value_t = DEFAULT_TORQUE_LAG_S * 1e3)]
    torque_lag_ms: f64,
    /// Integration sub-steps per control period; default ceil(period / 0.25 ms).
    #[arg(long, value_name = "N")]
    substeps: Option<u32>,
    /// Brake holding torque as a multiple of each joint's max_torque_nm.
    #[arg(long, value_name = "RATIO", default_value_t = DEFAULT_BRAKE_TORQUE_RATIO)]
    brake_torque_ratio: f64,
    /// CiA 402 brake release delay, ms (simulated): the brake lets go this long after operation enabled.
    #[arg(long, value_name = "MS", default_value_t = DEFAULT_BRAKE_RELEASE_MS)]
    brake_release_ms: f64,
    /// CiA 402 brake engage delay, ms (simulated): the brake holds this long after it is applied.
    #[arg(long, value_name = "MS", default_value_t = DEFAULT_BRAKE_ENGAGE_MS)]
    brake_engage_ms: f64,
    /// How the CiA 402 drives ramp in a stop: velocity-ramp (their own speed controller to standstill) or torque-ramp (torque to zero at 0x6087, a bare CST stop under which a loaded joint falls until the brake holds).
    #[arg(long, value_name = "MODEL", default_value = "velocity-ramp", value_parser = parse_cst_stop)]
    cst_stop: CstStop,
    /// MIT command timeout in control cycles, for every motor; default each joint's command_timeout_ms rounded up to whole periods, or [safety] feedback_timeout_cycles for a joint without one.
    #[arg(long, value_name = "CYCLES")]
    mit_timeout_cycles: Option<u32>,
    /// Answer every SDO request this long after it came, ms (wall clock): a drive with a slow SDO server, as many
    /// real drives are (tens of ms per transfer). Default 0: at once.
    #[arg(long, value_name = "MS", default_value_t = 0.0)]
    sdo_delay_ms: f64,
    /// With --sdo-delay-ms: only this node answers late (repeatable); default every node.
    #[arg(long, value_name = "NODE", value_parser = clap::value_parser!(u8).range(1..=127))]
    sdo_delay_node: Vec<u8>,
}

fn parse_cst_stop(s: &str) -> Result<CstStop, String> {
    match s {
        "velocity-ramp" => Ok(CstStop::VelocityRamp),
        "torque-ramp" => Ok(CstStop::TorqueRamp),
        _ => Err(format!("`{s}`: expected velocity-ramp or torque-ramp")),
    }
}

fn parse_fault(s: &str) -> Result<FaultSpec, String> {
    FaultSpec::parse(s).map_err(|e| e.to_string())
}

/// Joint positions given as one comma-separated value (a newtype, so that clap takes the
/// list as one value rather than as repeated values).
#[derive(Debug, Clone, PartialEq)]
struct Positions(Vec<f64>);

fn parse_list(s: &str) -> Result<Positions, String> {
    s.split(',')
        .map(|p| {
            let v: f64 = p.trim().parse().map_err(|_| format!("`{p}` is not a number"))?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(format!("`{p}` is not finite"))
            }
        })
        .collect::<Result<Vec<f64>, String>>()
        .map(Positions)
}

fn input(e: impl std::fmt::Display) -> CliError {
    CliError::Input(e.to_string())
}

/// Builds the simulator (model, configuration, options) without opening any bus.
fn build<F: embedded_can::Frame + Clone>(args: &DriveSimArgs) -> Result<DriveSim<F>, CliError> {
    let model = args.arm.load()?;
    let _ = crate::dbc::load_config(&args.config); // the defaults used, on stderr; SimConfig reports errors
    let file = SimConfig::from_file(&args.config).map_err(|e| CliError::in_file(&args.config, e))?;
    let mut faults = file.faults;
    faults.extend(args.faults.iter().copied());
    let opts = SimOptions {
        torque_lag_s: args.torque_lag_ms * 1e-3,
        substeps: args.substeps,
        brake_torque_ratio: args.brake_torque_ratio,
        brake_release_ms: args.brake_release_ms,
        brake_engage_ms: args.brake_engage_ms,
        cst_stop: args.cst_stop,
        mit_timeout_cycles: args.mit_timeout_cycles,
        q0: args.q0.as_ref().map(|p| p.0.clone()),
        faults,
        ..SimOptions::default()
    };
    Ok(DriveSim::new(&model, &file.bridge, &opts)?)
}

/// Runs the simulated drives until SIGINT / SIGTERM.
pub fn run(args: &DriveSimArgs) -> Result<(), CliError> {
    imp::run(args)
}

#[cfg(target_os = "linux")]
mod imp {
    use super::{build, input, DriveSimArgs};
    use crate::CliError;
    use rmc_can::transport::socketcan::SocketCanTransport;
    use rmc_can::transport::Transport;
    use rmc_drive_sim::runner::{self, RunOptions};
    use rmc_drive_sim::DriveView;
    use std::sync::atomic::{AtomicBool, Ordering};

    static STOP: AtomicBool = AtomicBool::new(false);

    extern "C" fn on_signal(_: libc::c_int) {
        STOP.store(true, Ordering::SeqCst);
    }

    /// SIGINT and SIGTERM set `STOP` (no SA_RESTART: a blocked ppoll returns at once).
    fn install_signal_handlers() -> Result<(), CliError> {
        for sig in [libc::SIGINT, libc::SIGTERM] {
            // SAFETY: a zeroed sigaction is valid; the handler only stores to an atomic, which
            // is async-signal-safe.
            let rc = unsafe {
                let mut sa: libc::sigaction = std::mem::zeroed();
                sa.sa_sigaction = on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t;
                libc::sigemptyset(&mut sa.sa_mask);
                libc::sigaction(sig, &sa, std::ptr::null_mut())
            };
            if rc != 0 {
                return Err(input(format!(
                    "cannot install a handler for signal {sig}: {}",
                    std::io::Error::last_os_error()
                )));
            }
        }
        Ok(())
    }

    pub(super) fn run(args: &DriveSimArgs) -> Result<(), CliError> {
        if !(args.sdo_delay_ms.is_finite() && (0.0..=60_000.0).contains(&args.sdo_delay_ms)) {
            return Err(input(format!("--sdo-delay-ms {} must be in 0..=60000 ms", args.sdo_delay_ms)));
        }
        let run_opts = RunOptions {
            sdo_delay: std::time::Duration::from_secs_f64(args.sdo_delay_ms * 1e-3),
            sdo_delay_nodes: args.sdo_delay_node.iter().fold(0u128, |m, n| m | (1u128 << n)),
            ..RunOptions::default()
        };
        type F = <SocketCanTransport as Transport>::Frame;
        let mut sim: rmc_drive_sim::DriveSim<F> = build(args)?;
        let mut buses = Vec::new();
        for iface in sim.interfaces() {
            let joints: Vec<String> =
                sim.drives().filter(|d| d.interface == iface).map(|d| format!("`{}`", d.joint)).collect();
            let joints = if joints.is_empty() { "no joint".to_string() } else { joints.join(", ") };
            let t = SocketCanTransport::open(iface).map_err(|source| rmc_drive_sim::Error::OpenBus {
                interface: iface.clone(),
                joints,
                source,
            })?;
            buses.push(t);
        }
        install_signal_handlers()?;
        eprintln!(
            "drive-sim: {} drives on {} ({:.0} Hz, {} sub-steps per period, brake release {} ms / engage {} ms, SDO answers after {} ms); time advances one period per SYNC",
            sim.drives().count(),
            sim.interfaces().join(", "),
            1.0 / sim.period_s(),
            sim.arm().substeps(),
            args.brake_release_ms,
            args.brake_engage_ms,
            args.sdo_delay_ms
        );
        for d in sim.drives() {
            let kind = match d.view {
                DriveView::Cia402 { .. } => "CiA 402".to_string(),
                DriveView::Mit { timeout_cycles, .. } => format!("MIT (command timeout {timeout_cycles} cycles)"),
            };
            eprintln!(
                "drive-sim:   {} node {} {kind}: joint `{}` at q = {:.4} rad",
                d.interface, d.node, d.joint, d.sample.q
            );
        }
        let mut log = |e: &rmc_drive_sim::SimEvent| eprintln!("drive-sim: {e}");
        let stats = runner::run(&mut sim, &mut buses, &STOP, run_opts, &mut log)?;
        eprintln!(
            "drive-sim: stopped after {} cycles ({:.3} s simulated): {} frames received, {} sent, {} not sent (tx queue full), {} bus error events",
            stats.cycles,
            sim.time_s(),
            stats.received,
            stats.sent,
            stats.tx_queue_full,
            stats.bus_errors
        );
        Ok(())
    }
}

#[cfg(not(target_os = "linux"))]
mod imp {
    use super::{build, input, DriveSimArgs};
    use crate::CliError;

    pub(super) fn run(args: &DriveSimArgs) -> Result<(), CliError> {
        let _sim: rmc_drive_sim::DriveSim<rmc_can::ClassicFrame> = build(args)?;
        Err(input("drive-sim needs SocketCAN (Linux)"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Cli {
        #[command(flatten)]
        args: DriveSimArgs,
    }

    fn root(p: &str) -> String {
        format!("{}/../{p}", env!("CARGO_MANIFEST_DIR"))
    }

    fn parse(extra: &[&str]) -> Result<DriveSimArgs, clap::Error> {
        let config = format!("{}/bridge.toml", rmc_can_fixtures::EXAMPLES_DIR);
        let urdf = root("core/robots/panda.urdf");
        let mut argv = vec![
            "drive-sim",
            "--config",
            &config,
            "--urdf",
            &urdf,
            "--lock",
            "panda_finger_joint1=0",
            "--lock",
            "panda_finger_joint2=0",
        ];
        argv.extend_from_slice(extra);
        Cli::try_parse_from(argv).map(|c| c.args)
    }

    #[test]
    fn builds_the_panda_drives_with_cli_faults_and_options() {
        let args = parse(&[
            "--fault",
            "3:emcy@2.5:0x2310",
            "--fault",
            "5:silent@1",
            "--torque-lag-ms",
            "1",
            "--substeps",
            "2",
            "--q0=0,-0.3,0,-2,0,1.8,0.8",
        ])
        .unwrap();
        let sim: DriveSim<rmc_can::ClassicFrame> = build(&args).unwrap();
        assert_eq!(sim.drives().count(), 7);
        assert_eq!(sim.interfaces(), ["can0", "can1", "can2", "can3"]);
        assert_eq!(sim.arm().substeps(), 2);
        assert!((sim.drive("panda_joint4").unwrap().sample.q + 2.0).abs() < 1e-12);
    }

    #[test]
    fn refuses_bad_faults_options_and_arms() {
        let e = parse(&["--fault", "3:boom@1"]).err().unwrap().to_string();
        assert!(e.contains("unknown KIND `boom`"), "{e}");
        // EMCY on an MIT node: refused by the configuration check.
        let args = parse(&["--fault", "5:emcy@1:0x2310"]).unwrap();
        let e = build::<rmc_can::ClassicFrame>(&args).err().unwrap().to_string();
        assert!(e.contains("EMCY needs a CiA 402 node"), "{e}");
        let args = parse(&["--q0", "0,1"]).unwrap();
        let e = build::<rmc_can::ClassicFrame>(&args).err().unwrap().to_string();
        assert!(e.contains("2 values given, the arm has 7 joints"), "{e}");
        let args = parse(&["--brake-torque-ratio", "0"]).unwrap();
        assert!(build::<rmc_can::ClassicFrame>(&args).is_err());
        let args = parse(&["--brake-release-ms=-1"]).unwrap();
        let e = build::<rmc_can::ClassicFrame>(&args).err().unwrap().to_string();
        assert!(e.contains("brake-release-ms"), "{e}");
        assert!(build::<rmc_can::ClassicFrame>(&parse(&["--brake-engage-ms", "0"]).unwrap()).is_ok());
        assert_eq!(parse(&["--cst-stop", "torque-ramp"]).unwrap().cst_stop, CstStop::TorqueRamp);
        assert!(parse(&["--cst-stop", "brake"]).err().unwrap().to_string().contains("velocity-ramp or torque-ramp"));
        // The fingers not locked: a movable joint without a [[joint]] entry.
        let config = format!("{}/bridge.toml", rmc_can_fixtures::EXAMPLES_DIR);
        let urdf = root("core/robots/panda.urdf");
        let args = Cli::try_parse_from(["drive-sim", "--config", &config, "--urdf", &urdf]).unwrap().args;
        let e = build::<rmc_can::ClassicFrame>(&args).err().unwrap().to_string();
        assert!(e.contains("panda_finger_joint1"), "{e}");
    }
}
