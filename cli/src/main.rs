//! `rmc`: robot motion control from the command line.
// The doc comments of the argument structs are clap's --help text, written for a terminal, not rustdoc.
#![allow(rustdoc::broken_intra_doc_links, rustdoc::invalid_html_tags)]

mod arm;
mod bench;
mod dbc;
mod drive_sim;
mod dynamics;
mod fmu;
mod info;
mod plot;
mod sim;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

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
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Sim(a) => sim::run(a),
        Command::Dynamics(a) => dynamics::run(a),
        Command::Bench(a) => bench::run(a),
        Command::Info(a) => info::run(a),
        Command::DriveSim(a) => drive_sim::run(a),
        Command::Dbc(a) => dbc::run(a),
        Command::Fmu(a) => fmu::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
