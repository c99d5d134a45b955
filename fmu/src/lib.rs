//! rmc-fmu: the FMI 2.0 co-simulation FMUs of the rmc controller and arm plant.
//!
//! The description side: [`variables`] (the one table of FMU variables), [`settings`] (the settings file
//! in `resources/`), [`guid`], [`description`] (`modelDescription.xml`) and [`package`] (the `.fmu`).
#![warn(missing_docs)]
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

pub mod description;
pub mod error;
pub mod guid;
pub mod package;
pub mod settings;
pub mod variables;

pub use error::{FmuError, Result};
