//! `rmc`: robot motion control from the command line.

mod arm;
mod bench;
mod dbc;
mod drive_sim;
mod dynamics;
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
}

#[derive(Parser)]
#[command(name = "rmc", version, about = "Robot motion control: dynamics, controllers, FMUs and CAN drives for serial arms")]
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
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
