//! `rmc`: robot motion control from the command line.
// The doc comments of the argument structs are clap's --help text, written for a terminal, not rustdoc.
#![allow(rustdoc::broken_intra_doc_links, rustdoc::invalid_html_tags)]

mod arm;
mod bench;
mod bridge;
mod csv;
mod dbc;
mod drive_sim;
mod dynamics;
mod fmu;
mod info;
mod log;
mod plot;
mod sim;

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};
use std::process::ExitCode;

/// The control law `rmc sim` runs and `rmc fmu controller` starts with when `--controller` is not given, as a
/// literal for `concat!` (usage lines).
#[macro_export]
macro_rules! default_controller {
    () => {
        "computed-torque"
    };
}

/// The default control law of `rmc sim` and `rmc fmu controller`.
pub const DEFAULT_CONTROLLER: &str = default_controller!();

/// Errors of the command-line tool.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// From the dynamics core (URDF, robot file, sizes).
    #[error(transparent)]
    Core(#[from] rmc_core::Error),
    /// Bad input files or arguments.
    #[error("{0}")]
    Input(String),
    /// From the CAN protocol layer (configuration, DBC, transports).
    #[error(transparent)]
    Can(#[from] rmc_can::Error),
    /// From the FMU description and packaging.
    #[error(transparent)]
    Fmu(#[from] rmc_fmu::FmuError),
    /// From the drive simulator.
    #[error(transparent)]
    DriveSim(#[from] rmc_drive_sim::Error),
    /// From the bridge's telemetry files (cycle log, candump log).
    #[error(transparent)]
    Telemetry(#[from] rmc_bridge::telemetry::TelemetryError),
    /// The bridge's master cannot be built (configuration against the arm, controller, options).
    #[error(transparent)]
    Bridge(#[from] rmc_bridge::BridgeError),
    /// The bridge ran and stopped on a fault or failed to start: its report is printed; `code` is the exit status.
    #[error("bridge stopped: {message}")]
    BridgeStopped {
        /// Process exit status (1: stop on a fault, 2: start-up failed).
        code: u8,
        /// The master's one-line summary.
        message: String,
    },
    /// An error about one input file: the file, then the error.
    #[error("{}: {source}", path.display())]
    InFile {
        /// The file.
        path: std::path::PathBuf,
        /// What is wrong with it.
        source: Box<CliError>,
    },
    /// A bridge configuration with problems: every one of them, one per line.
    #[error("invalid configuration:\n{}", indented(problems))]
    InvalidConfig {
        /// The problems, in the order found.
        problems: Vec<rmc_can::ConfigError>,
    },
    /// An output that cannot be written.
    #[error("cannot write {target}: {source}")]
    Write {
        /// The file, or `to stdout`.
        target: String,
        /// The I/O error.
        source: std::io::Error,
    },
}

impl CliError {
    /// `source` about the file `path`.
    pub fn in_file(path: &std::path::Path, source: impl Into<CliError>) -> Self {
        Self::InFile { path: path.to_path_buf(), source: Box::new(source.into()) }
    }
}

/// One item per line, indented by two spaces.
fn indented(items: &[impl std::fmt::Display]) -> String {
    items.iter().map(|p| format!("  {p}")).collect::<Vec<_>>().join("\n")
}

#[derive(Parser)]
#[command(
    name = "rmc",
    version,
    about = "Robot motion control: dynamics, controllers, FMUs and CAN drives for serial arms"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Closed-loop simulation: a controller against the simulated arm.
    Sim(sim::SimArgs),
    /// Rigid-body dynamics (RNEA, M, C, g, regressor, ABA, frames) at given states, as JSON.
    Dynamics(dynamics::DynamicsArgs),
    /// Summary of an arm: joints, limits, merged bodies, gravity torques.
    Info(info::InfoArgs),
    /// Time each dynamics algorithm for an arm (median ns per call).
    Bench(bench::BenchArgs),
    /// Simulated servo drives (CiA 402, MIT) for every joint of a bridge configuration, on its SocketCAN buses, moving as one arm.
    DriveSim(drive_sim::DriveSimArgs),
    /// The DBC database of a bridge configuration (stdout by default).
    Dbc(dbc::DbcArgs),
    /// FMI 2.0 co-simulation FMUs of the controller and of the arm, for fmpy and other FMI tools.
    Fmu(fmu::FmuArgs),
    /// Drive CAN-connected servo drives (CiA 402, MIT) with a controller in real time: the bridge's master.
    Bridge(bridge::BridgeArgs),
    /// Read the telemetry of `rmc bridge --log DIR`: a summary, CSV or a PNG plot of the cycle log; a summary of the frame log.
    Log(log::LogArgs),
}

/// The command line, parsed: every (sub)command takes a negative number as a value (`--duration -1` is the
/// value -1, refused by the command with its own message, not an unknown option `-1`).
fn parse() -> Cli {
    fn negative_numbers_are_values(cmd: clap::Command) -> clap::Command {
        let names: Vec<String> = cmd.get_subcommands().map(|c| c.get_name().to_string()).collect();
        names
            .iter()
            .fold(cmd.allow_negative_numbers(true), |cmd, name| cmd.mut_subcommand(name, negative_numbers_are_values))
    }
    // `rmc sim --list` needs no arm
    let cmd = Cli::command()
        .mut_subcommand("sim", |c| c.mut_arg("urdf", |a| a.required(false).required_unless_present("list")));
    let mut matches = negative_numbers_are_values(cmd).get_matches();
    Cli::from_arg_matches_mut(&mut matches).unwrap_or_else(|e| e.exit())
}

/// A reader that stops reading (`rmc info ... | head -1`) ends the command quietly: the default action of
/// SIGPIPE (the process ends, as `cat` and `grep` do; the shell sees status 141) instead of Rust's default
/// (the signal ignored, every later `println!` a panic "failed printing to stdout: Broken pipe").
///
/// Not for `rmc bridge`: a master that drives an arm must not die because a pipe on its stderr closed
/// mid-run; it prints its report at the end with [`print_report_line`], which drops the line on a closed
/// stdout.
fn quiet_on_closed_pipe(command: &Command) {
    #[cfg(target_os = "linux")]
    if !matches!(command, Command::Bridge(_)) {
        // SAFETY: restoring a signal's default disposition before any other thread exists.
        unsafe {
            libc::signal(libc::SIGPIPE, libc::SIG_DFL);
        }
    }
    #[cfg(not(target_os = "linux"))]
    let _ = command;
}

/// Prints one line on stdout for a command that keeps SIGPIPE ignored (`rmc bridge`): a closed stdout drops
/// the line quietly; another write error is reported on stderr.
pub fn print_report_line(line: std::fmt::Arguments<'_>) {
    use std::io::Write;
    if let Err(e) = writeln!(std::io::stdout(), "{line}") {
        if e.kind() != std::io::ErrorKind::BrokenPipe {
            eprintln!("error: cannot write to stdout: {e}");
        }
    }
}

fn main() -> ExitCode {
    let cli = parse();
    quiet_on_closed_pipe(&cli.command);
    let result = match &cli.command {
        Command::Sim(a) => sim::run(a),
        Command::Dynamics(a) => dynamics::run(a),
        Command::Bench(a) => bench::run(a),
        Command::Info(a) => info::run(a),
        Command::DriveSim(a) => drive_sim::run(a),
        Command::Dbc(a) => dbc::run(a),
        Command::Fmu(a) => fmu::run(a),
        Command::Log(a) => log::run(a),
        Command::Bridge(a) => bridge::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        // the reader went away (SIGPIPE ignored, or a write that raced it): nothing to say
        Err(CliError::Write { source, .. }) if source.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Err(CliError::BridgeStopped { code, message }) => {
            eprintln!("error: bridge stopped: {message}");
            ExitCode::from(code)
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
