//! `rmc-bridge`: the real-time CAN master of the bridge — the process that sits between the
//! control core (`rmc-core`) and the servo drives, sending each cycle's torques and reading back
//! the joints' positions, velocities and torques.
//!
//! It sits on `rmc-can` (codecs, transports, the bridge configuration) as the drive simulator
//! (`rmc-drive-sim`) does, and is tested against that simulator.
//!
//! # Module plan
//!
//! | module      | what it holds |
//! |-------------|-------------------|
//! | `master`    | the pure state machine of the master: received frames and the time (`n · Δt`) in, frames to send out, with no I/O, no clock and no allocation in the cycle — as `rmc_drive_sim::DriveSim` on the other side of the bus |
//! | `startup`   | bringing the buses up: NMT reset and boot-up wait, SDO configuration of every CiA 402 drive (mode 10 CST, heartbeat producer 0x1017 and consumer 0x1016, rated/max torque check), MIT enter-motor-mode and zero; the CiA 402 enable sequence (shutdown → switch on → enable operation) from the statusword |
//! | `cycle`     | the cyclic loop: per cycle SYNC, RPDO1 (controlword, target torque ‰) or MIT command per joint, the TPDO1/TPDO2 or MIT reply decoded into joint units; one frame set per bus |
//! | `watchdog`  | supervision: feedback timeouts (`[safety] feedback_timeout_cycles`), heartbeats of the drives, EMCY, velocity and soft position limits, bus-off |
//! | `safe_stop` | the stop on any watchdog event: CiA 402 quick stop or hold-then-disable (`[safety] stop`), MIT damping, and the return to a safe state |
//! | [`rt`]      | real time through libc: absolute-deadline sleeps on `CLOCK_MONOTONIC` with overrun skipping, `SCHED_FIFO`, `mlockall`, CPU affinity, timer slack |
//! | [`stats`]   | per-cycle wake-up latency and cycle time histograms (p50/p99/max), missed deadlines, frames lost |
//! | [`telemetry`] | lock-free rings drained by a writer thread into a binary cycle log (torn-tail safe) and a candump frame log; their readers |
//! | `runner`    | the thin I/O loop: one `rmc_can::transport::Transport` per bus, waited on together with `rmc_can::transport::PollSet`, feeding the state machine and sending what it returns |

#![warn(missing_docs)]

pub mod rt;
pub mod stats;
pub mod telemetry;
