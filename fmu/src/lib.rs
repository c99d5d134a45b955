//! rmc-fmu: the FMI 2.0 co-simulation FMUs of the rmc controller and arm plant, from one cdylib.
//!
//! The description side: [`variables`] (the one table of FMU variables), [`settings`] (the settings file
//! in `resources/`), [`guid`], [`description`] (`modelDescription.xml`) and [`package`] (the `.fmu`,
//! `rmc fmu controller|plant`; [`elf`] checks the library it packs). The runtime: [`ffi`] (every FMI 2.0
//! common and co-simulation function, exported with the C ABI, and nothing else), [`state_machine`],
//! [`logger`], [`resources`], [`clock`], [`controller_instance`] and [`plant_instance`] (the two kinds),
//! [`snapshot`] (FMU states).
//!
//! # Building the FMUs
//! ```text
//! cargo build -p rmc-fmu -p rmc-cli          # target/debug/librmc_fmu.so and rmc
//! target/debug/rmc fmu controller --urdf core/robots/panda.urdf --lock panda_finger_joint1=0 \
//!     --lock panda_finger_joint2=0 -o Controller.fmu
//! ```
//! The one library serves both FMUs (`binaries/linux64/rmc_controller.so` and `rmc_plant.so` are copies
//! of it); `resources/settings.toml` says which one an instance is. `fmi2Instantiate` rebuilds the
//! variable table from `resources/` and refuses a GUID other than the one it computes.
//! `rmc fmu` packs the library with its debug sections removed (`objcopy --strip-debug`, when objcopy is
//! installed; `--keep-debug` packs it as is): the debug builds measured here shrink from 33 MB to 4–6 MB.
//! The library links against the glibc of the machine that built it: built on Debian 12 it needs
//! glibc ≥ 2.34 (`objdump -T librmc_fmu.so | grep GLIBC_`), so build on the oldest Linux it must run on.
//!
//! # Conventions of the runtime
//! - **Steps and ticks.** `fmi2DoStep(t, h)` accepts any `h > 0`; the controller runs its ticks on the
//!   grid `t0 + k·T_c` that falls in `[t, t + h)`, each with the inputs set before the step (zero-order
//!   hold). Time is `t0 + k·T_c` on the grid, never accumulated ([`clock`]). With `h = T_c` the closed
//!   loop equals `rmc sim` bit for bit (`fmu/tests/closed_loop.rs`).
//! - **Feedthrough.** `tau` is [`Controller::output`](rmc_core::control::Controller::output) of the tick
//!   due at the FMU's time for the current inputs (cached, changes nothing); between grid points the last
//!   tick's command is held. `fmi2DoStep` commits.
//! - **Directional derivatives** (`providesDirectionalDerivative="true"` for the controller, `"false"`
//!   for the plant): numerical, a central difference of the pure `output` along the requested direction
//!   with the step `∛ε_f64 · max(1, ‖u‖∞) / ‖d‖∞`
//!   ([`ControllerInstance::directional_derivative`](controller_instance::ControllerInstance::directional_derivative)).
//!   Tested against computed torque's exact Jacobian in `q̈_d`, `q_d`, `q̇_d` (within 1e-7 of
//!   `‖M̂‖ max K_P`; measured 4e-13) and against an independent finite difference through
//!   `fmi2SetReal`/`fmi2GetReal` for `∂τ/∂q` (within 1e-5 relative; measured 4e-8). Where the command is
//!   not differentiable (a saturated joint, a soft stop, Coulomb friction's sign at `q̇_d = 0`) it is the
//!   mean slope over `±ε`.
//! - **Discard.** `fmi2SetReal` of a NaN or infinite input answers `fmi2Discard` and keeps the old
//!   value; the plant's `fmi2DoStep` answers `fmi2Discard` when its state goes non-finite, a joint goes
//!   beyond a finite position limit by more than `limit_margin` of its range (default 0.1) or faster than
//!   `velocity_factor` times a finite velocity limit (default 10), two fixed parameters; the message at
//!   `logStatusDiscard` names the joint and its value ([`plant_instance`]).
#![warn(missing_docs)]
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

pub mod clock;
pub mod controller_instance;
pub mod description;
pub mod elf;
pub mod error;
pub mod ffi;
pub mod guid;
pub mod logger;
pub mod package;
pub mod plant_instance;
pub mod resources;
pub mod settings;
pub mod snapshot;
pub mod state_machine;
pub mod variables;

pub use error::{FmuError, Result};
