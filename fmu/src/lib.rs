//! rmc-fmu: the FMI 2.0 co-simulation FMUs of the rmc controller and arm plant, from one cdylib.
//!
//! The description side: [`variables`] (the one table of FMU variables), [`settings`] (the settings file
//! in `resources/`), [`guid`], [`description`] (`modelDescription.xml`) and [`package`] (the `.fmu`,
//! `rmc fmu controller|plant`). The runtime: [`ffi`] (every FMI 2.0 common and co-simulation function,
//! exported with the C ABI, and nothing else), [`state_machine`], [`logger`], [`resources`], [`clock`],
//! [`controller_instance`] and [`plant_instance`] (the two kinds), [`snapshot`] (FMU states).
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
#![warn(missing_docs)]
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

pub mod clock;
pub mod controller_instance;
pub mod description;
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
