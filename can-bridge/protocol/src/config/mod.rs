//! Bridge configuration (TOML): buses, joints, master, safety.
//!
//! ```toml
//! [master]                       # optional; defaults shown
//! node_id = 127                  # CANopen node id of the bridge (heartbeat 0x700 + id)
//! heartbeat_ms = 100             # the master's heartbeat period (0x700 + node_id), ms
//! drive_heartbeat_ms = 100       # the drives' producer heartbeat (0x1017), ms; default heartbeat_ms
//! heartbeat_timeout_ms = 300     # the drives' consumer time of the master's heartbeat (0x1016:1), ms;
//!                                # default and minimum 3 x heartbeat_ms
//! rate_hz = 1000                 # control / SYNC rate, Hz
//!
//! [safety]                       # optional; defaults shown
//! feedback_timeout_cycles = 3    # cycles without feedback before stopping
//! stop = "quick-stop"            # "quick-stop" (CiA 402 quick stop, MIT damping) | "hold"
//! hold_ms = 200                  # how long "hold" keeps the position before disabling, ms
//! max_velocity = 2.0             # joint velocity limit, rad/s
//! soft_limit_margin = 0.05       # margin inside the URDF position limits, rad
//! quick_stop_option = 2          # 0x605A, 1..=8 (0 coasts: refused)
//! disable_operation_option = 1   # 0x605C, 1 (0 coasts: refused)
//! fault_reaction_option = 2      # 0x605E, 1..=4 (0 coasts: refused)
//! abort_connection_option = 3    # 0x6007, 1 fault | 3 quick stop (0 no action, 2 coasts: refused)
//! error_behaviour = 0            # 0x1029:1, 0 pre-operational | 1 no change | 2 stopped
//!
//! [[bus]]
//! interface = "can0"
//! bitrate = 1000000              # bit/s; default 1 Mbit/s
//!
//! [[joint]]
//! name = "panda_joint1"          # URDF joint
//! bus = "can0"                   # a [[bus]] interface
//! protocol = "cia402"            # "cia402" | "mit"
//! node_id = 1                    # 1..=127
//! gear_ratio = 100.0             # motor turns per joint turn; default 1
//! direction = 1                  # +1 | -1; default +1
//! offset_counts = 0              # position counts at joint zero; default 0
//! max_torque_nm = 87.0           # joint torque limit, N·m
//! rated_torque_mnm = 1000        # cia402 only: 0x6076, mN·m
//! counts_per_rad = 20860.76      # cia402 only: encoder counts per MOTOR radian
//! velocity_counts_per_rad_s = 20860.76   # cia402 only: default = counts_per_rad
//! # mit only: p_max, v_max, t_max (required), t_max_reply (default t_max),
//! #           kp_max (default 500), kd_max (default 5), master_id (default 0)
//!
//! ```
//!
//! | file | what |
//! |---|---|
//! | `types.rs` | the parsed configuration: [`BridgeConfig`], [`JointConfig`] (with its CiA 402 / MIT unit conversions), [`BusConfig`], [`MasterConfig`], [`SafetyConfig`] |
//! | `parse.rs` | [`BridgeConfig::from_toml_str`]: unknown keys are errors; protocol-specific keys are required / forbidden per joint |
//! | `defaults.rs` | [`BridgeConfig::from_toml_str_with_defaults`]: which keys the file left out and the value each took, for the tools to print where they use them |
//! | `validate.rs` | [`BridgeConfig::validate`]: values, buses, node ids, CAN id collisions, the arm's movable joints, the bus-load plan ([`BridgeConfig::bus_loads`]) |
//!
//! `[[fault]]` tables belong to the drive simulator (`rmc-drive-sim`), which reads them from the
//! same file; the bridge skips them.

mod defaults;
mod parse;
mod types;
mod validate;

pub use defaults::DefaultsUsed;
pub use parse::{DEFAULT_KD_MAX, DEFAULT_KP_MAX};
pub use types::{
    BridgeConfig, BusConfig, Cia402Params, Direction, JointConfig, JointProtocol, MasterConfig, MitParams, Protocol,
    SafetyConfig, StopMode, DEFAULT_ABORT_CONNECTION_OPTION, DEFAULT_BITRATE, DEFAULT_DISABLE_OPERATION_OPTION,
    DEFAULT_ERROR_BEHAVIOUR, DEFAULT_FAULT_REACTION_OPTION, DEFAULT_HEARTBEAT_MS, DEFAULT_MASTER_NODE_ID,
    DEFAULT_QUICK_STOP_OPTION, DEFAULT_RATE_HZ, MIN_CONSUMER_PERIODS,
};
