//! `rmc-bridge`: the CAN master of the bridge — the process between the control core
//! (`rmc-core`) and the servo drives, sending each cycle's torques and reading back the joints'
//! positions, velocities and torques, safely under faults.
//!
//! [`Master`] is a pure state machine, written as `rmc_drive_sim::DriveSim` is on the other side
//! of the bus: received frames ([`Master::on_frame`]) and the time ([`Master::poll`]) in, frames
//! to send out (into a caller's [`FrameSink`]), no I/O, no clock, no allocation in the cycle. The
//! controller is the very `rmc_core::control::Controller` of `rmc sim` and the FMU, stepped as
//! `ClosedLoop::tick` steps it, so a recorded run replays through the core bit for bit. A thin
//! real-time runner (threads, sockets, `clock_nanosleep`, telemetry) drives it.
//!
//! ```text
//! Booting ──► Configuring ──► Enabling ──► Running ──► Stopping ──► Stopped
//!    └──────────────┴─────────────┴─────► Failed (start-up error: nothing enabled)
//! ```
//!
//! | file | what |
//! |---|---|
//! | `master.rs`, `build.rs` | [`Master`]: construction (checks, drives, frame routing), the public calls, frames in |
//! | `startup.rs`, `sdo_script.rs` | NMT reset and boot-up, MIT presence, the SDO configuration of each CiA 402 drive (each write read back; PDO mapping verified / rewritten) |
//! | `enable.rs`, `reference.rs` | NMT start, SYNC, fault reset, 0x06 → 0x07 → 0x0F with the gravity torque, MIT motor mode; the reference from the measured position |
//! | `cycle.rs` | the control cycle: SYNC, feedback, controller, commands |
//! | `limits.rs` | the safety layer: torque clamp, velocity limit, soft and hard position limits, non-finite torques |
//! | `watchdog.rs` | feedback timeouts, drive heartbeats, statuswords, warnings |
//! | `safe_stop.rs` | hold / quick stop, disable, NMT pre-operational, the exit report |
//! | `commands.rs` | frames out, the gravity hold torque |
//! | `drive.rs` | one drive as the master sees it |
//! | `options.rs`, `report.rs`, `record.rs`, `sink.rs`, `error.rs` | what passes in and out |
//! | [`rt`] | real time through libc: absolute-deadline sleeps on `CLOCK_MONOTONIC` with overrun skipping, `SCHED_FIFO`, `mlockall`, CPU affinity, timer slack |
//! | [`stats`] | per-cycle wake-up latency and cycle time histograms (p50/p99/max), missed deadlines, frames lost |
//! | [`telemetry`] | lock-free rings drained by a writer thread into a binary cycle log (torn-tail safe) and a candump frame log; their readers |
//! | [`lockstep`] | the master and simulated drives in one thread on simulated time (`rmc bridge --sim`): deterministic, no lost frame, as fast as the CPU allows |
//! | [`runner`] | the thin real-time I/O loop: one `rmc_can::transport::Transport` per bus, feeding the master with frames and the monotonic time and sending what it returns; signals |
//!
//! # Loop delay per protocol, and mixing them
//!
//! Measured with a torque step against the simulated drives (`tests/delay.rs`: the command steps
//! at tick `k`, the drive's reported torque follows at tick `k + 2`), both protocols have one
//! cycle of loop delay, as `rmc sim --delay-cycles 1`:
//!
//! * CiA 402: the state is sampled at SYNC `k` (fresh at tick `k`), the RPDO of tick `k` is latched
//!   at SYNC `k + 1`: the command is one period late.
//! * MIT alone: a command acts at once, but the state comes only as the reply to a command (the
//!   protocol: no reply without a command), sent at the end of the previous tick: the measurement
//!   is one period old.
//!
//! Mixing the two that way put the CiA 402 joint's state at `t_k` and the MIT joint's at `t_{k−1}`
//! into one controller input, and their torques acted over different periods: through the inertia
//! coupling of a model-based law, cross terms of 0 and 2 periods of delay. Computed torque on the
//! mixed planar arm at 100 Hz went unstable (the MIT joint passed its 2 rad/s limit, max error
//! 0.16 rad, while all-CiA 402 and all-MIT arms tracked within 0.3 and 2.3 mrad). So in an arm with
//! both, the MIT commands of a tick go out right after the next SYNC (`cycle.rs`): their replies
//! sample the TPDOs' instant and both protocols delay the command by one period; the mixed arm at
//! 100 Hz then tracks within 0.5 mrad.

#![warn(missing_docs)]

mod build;
mod commands;
mod cycle;
mod drive;
mod enable;
mod error;
mod limits;
pub mod lockstep;
pub mod master;
mod options;
mod record;
mod reference;
mod report;
pub mod rt;
pub mod runner;
mod safe_stop;
pub mod sdo_script;
mod sink;
mod startup;
pub mod stats;
pub mod telemetry;
mod watchdog;

pub use error::BridgeError;
pub use master::{Master, MAX_NOTICES};
pub use options::{MasterOptions, MitCommandMode, Reference};
pub use record::CycleRecord;
pub use report::{
    BusEvent, Counters, ExitReport, Notice, NoticeKind, Phase, Refusal, StartupStep, StopCause, StopReason,
};
pub use sink::{BusFrames, FrameSink};
