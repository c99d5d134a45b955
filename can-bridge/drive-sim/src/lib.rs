//! A simulated drive node: one process that answers for every joint of a bridge
//! configuration, on its buses, as real CiA 402 drives and MIT motors would, with the joints
//! moving as one arm.
//!
//! [`DriveSim`] is a pure, I/O-free state machine: its inputs are received frames (with the
//! index of the bus they came from) and, while no control cycles run, the wall-clock time that
//! passed ([`DriveSim::idle`]); its outputs are frames to send (with their bus) and
//! [`SimEvent`]s for a log. [`runner`] is the thin I/O loop over [`Transport`](rmc_can::transport::Transport)s
//! (SocketCAN in `rmc drive-sim`, the in-memory bus in tests).
//!
//! The crate sits on the protocol layer (`rmc-can`: codecs, transports, the bridge
//! configuration) and the dynamics core (`rmc-core`: the plant). It reads the configuration file
//! as the bridge does, plus its own `[[fault]]` tables ([`SimConfig`], [`fault`]).
//!
//! # Time
//!
//! Simulated time is `t = n · Δt` with `Δt = 1 / [master] rate_hz` and `n` the number of
//! control cycles so far (never accumulated, never read from a clock). A cycle is:
//!
//! * **SYNC-driven** (as soon as a SYNC was seen on any bus, for ever after): each SYNC that
//!   is the first of its cycle advances the arm one period. With several buses the master sends
//!   one SYNC per bus per cycle: the arm advances when a bus's SYNC count exceeds the cycle
//!   count, so n = max over buses of the SYNCs received. A slow host (an emulated guest)
//!   therefore slows the simulation down instead of falsifying it.
//! * **MIT rounds** (no SYNC seen yet, e.g. an MIT-only arm): a cycle ends when every MIT motor
//!   has received a frame since the last cycle, or — if the master skips a motor — when a motor
//!   receives its second frame (the cycle ends before that frame is handled).
//!
//! Everything timed runs on simulated time: the plant, torque lags, fault times `T` and
//! durations, EMCY/SDO/PDO behaviour, delayed frames, quick stops, brakes. The exceptions are
//! what a real drive runs on its own clock: the CiA 402 heartbeat producer and consumer and the
//! MIT command timeout also run on wall-clock time while no cycles run ([`DriveSim::idle`],
//! which the [`runner`] calls after 100 ms without a cycle). So a master sees heartbeats before
//! it starts SYNC, and a master that dies (no more SYNC, heartbeats or MIT commands) is noticed
//! by the drives by themselves: the consumer reacts (EMCY 0x8130, 0x6007 / 0x1029 reactions)
//! once the master's heartbeat is older than its consumer time on simulated plus idle time, and
//! an MIT motor goes limp once its timeout passed. While cycles run, these clocks advance with
//! simulated time exactly (one period per cycle), as before; the reactions a loss starts while
//! idle (stop ramps, brakes, the arm) wait for the next cycle.
//!
//! # One cycle
//!
//! 1. Each drive's actuation (CiA 402: the torque latched at the previous SYNC, or its stop
//!    controller during a stop reaction; MIT: the impedance law of its last command) and brake
//!    state are handed to the [`Arm`], which
//!    advances `Δt` (torque lag, brake, plant; see [`arm`](Arm)).
//! 2. Frames whose delay fault expires are sent; each drive samples its joint (position,
//!    velocity, lagged motor torque) unless its feedback is frozen; faults due at `t` fire;
//!    brakes follow their commands after their delays, stop controllers integrate, rebooting
//!    nodes come back, heartbeat producers/consumers and MIT command timeouts run.
//! 3. (SYNC) every CiA 402 drive on that bus steps its state machine, latches its target
//!    torque for the next period and sends TPDO1 + TPDO2 (with their COB-IDs, mappings and
//!    transmission types) with the sampled values.
//!
//! The MIT motor's command timeout is its joint's `command_timeout_ms` rounded up to whole periods
//! (`--mit-timeout-cycles` overrides it, `[safety] feedback_timeout_cycles` stands in for a joint
//! without one; `sim_mit_timeout.rs`), counted on cycles and idle time (`sim_idle.rs`).
//!
//! The drives: [`cia402_node`] (CiA 301/402 CST drive) and [`mit_node`] (MIT motor); the faults:
//! [`fault`] (what can be injected, one table) and `tx_faults.rs` (their transmit side).
//!
//! # What the CiA 402 drive does, as a real CiA 301/402 drive would
//!
//! | capability | objects / behaviour | where | tests |
//! |---|---|---|---|
//! | NMT, boot-up, resets | boot-up 0x700 + id data 0x00, pre-operational; reset node (all objects), reset communication (0x1000–0x1FFF); PDOs only in operational | [`cia402_node`] | `sim_drives.rs`, `sim_reboot.rs` |
//! | SDO server with ranges | every writable object declares its range: 0x06090030 / 31 / 32, 0x06010002, 0x06070010, 0x06020000, 0x06090011 | [`cia402_od`] | `sim_sdo_ranges.rs` |
//! | configured objects | 0x6060 (10 only) → 0x6061, 0x6072, 0x6076, 0x1017, 0x1016:1..=2 (monitoring from the first heartbeat), 0x60C2, 0x1006, 0x6084, 0x6085 | [`cia402_od`] | `sim_sdo_ranges.rs` |
//! | PDO re-mapping | 0x1400/0x1600, 0x1800/0x1A00, 0x1801/0x1A01 by the CiA 301 procedure (0x06040043, 0x06040041, 0x06040042); new COB-IDs, layouts, transmission types in use | [`cia402_od`] | `sim_pdo_mapping.rs` |
//! | stop reactions | 0x605A 0–8, 0x605B 0/1, 0x605C 0/1, 0x605E 0–4: coast or velocity-ramp stop of the drive's own controller, then brake, then off | [`stop`] | `sim_options.rs` |
//! | communication loss | 0x6007 0–3 on heartbeat loss or NMT leaving operational; 0x1029:1 0/1/2; the consumer also on idle wall-clock time | [`cia402_node`] | `sim_options.rs`, `sim_drives.rs`, `sim_idle.rs` |
//! | holding brake | released `brake_release_ms` (default 50) after operation enabled, holding `brake_engage_ms` (default 30) after being applied | [`stop`], [`arm`] | `sim_brake.rs`, `sim_arm.rs` |
//! | faults | EMCY → fault reaction, reboot (off line, then boot-up with defaults), transmit faults | [`fault`] | `sim_faults.rs`, `sim_reboot.rs` |
//! | robustness | malformed frames (wrong DLC, unknown COB-IDs) ignored and counted ([`DriveSim::ignored_frames`]), never a panic | `sim/receive.rs` | `sim_pdo_mapping.rs`, `sim_drives.rs` |
//!
//! | file | what |
//! |---|---|
//! | `sim/` | [`DriveSim`]: `mod.rs` the state and inspection, `setup.rs` building it, `receive.rs` frames in, `cycle.rs` one period and the routing of frames out |
//! | `arm.rs` | the arm behind the drives: plant, torque lags, brakes |
//! | `cia402_node/`, `mit_node.rs` | one simulated drive of each protocol; the CiA 402 drive in `mod.rs` (state, SDO, PDO, feedback), `power.rs` (state machine and stop reactions), `comm.rs` (NMT, resets, heartbeats, per-cycle timers) |
//! | `cia402_od.rs` | the CiA 402 drive's object dictionary: every writable object's range and abort code, PDO mapping procedure, PDO encode/decode |
//! | `stop.rs` | the CiA 402 stop reactions (option codes → coast / ramps) and the brake's release/engage delays |
//! | `node.rs`, `output.rs`, `clock.rs`, `event.rs` | what passes between them: joint samples and node output, frames and events out, simulated time |
//! | `fault.rs`, `tx_faults.rs`, `config.rs` | faults: their vocabulary and `[[fault]]` tables, their transmit side, the file as the simulator reads it |
//! | `options.rs`, `error.rs`, `runner.rs` | settings beyond the configuration, errors, the I/O loop |
//!
//! Not real-time: the simulator stands in for hardware on a test bench, so it allocates where
//! convenient (events, the inertia matrix once per cycle); it never panics on any input frame.

#![warn(missing_docs)]

pub mod arm;
pub mod cia402_node;
pub mod cia402_od;
mod clock;
mod config;
pub mod eds_export;
mod error;
mod event;
pub mod fault;
pub mod mit_node;
mod node;
mod options;
mod output;
pub mod runner;
mod sim;
pub mod stop;
mod tx_faults;

pub use arm::{Actuation, Arm, Brake, BRAKE_OMEGA_STEP};
pub use cia402_node::{error_register_bits, QUICK_STOP_MIN_NS, STOPPED_VELOCITY};
pub use cia402_od::{
    CONSUMER_ENTRIES, DEFAULT_QUICK_STOP_RAD_S2, DEFAULT_SLOW_DOWN_RAD_S2, DEFAULT_TORQUE_SLOPE_PM_S, MAX_MAPPED,
    PARAMETER_INCOMPATIBLE,
};
pub use clock::Clock;
pub use config::SimConfig;
pub use error::{Error, Result};
pub use event::{drive_state_name, nmt_state_name, EventKind, SimEvent};
pub use fault::{FaultKind, FaultKindName, FaultSpec, DEFAULT_REBOOT_OFFLINE_MS};
pub use node::JointSample;
pub use options::{
    SimOptions, DEFAULT_BRAKE_ENGAGE_MS, DEFAULT_BRAKE_RELEASE_MS, DEFAULT_BRAKE_TORQUE_RATIO, DEFAULT_MAX_STEP_S,
    DEFAULT_TORQUE_LAG_S,
};
pub use output::{Outgoing, Output};
pub use sim::{DriveInfo, DriveSim, DriveView};
pub use stop::{CstStop, StopCause, StopReaction, STOP_BANDWIDTH};
