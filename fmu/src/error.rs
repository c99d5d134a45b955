//! The error type of rmc-fmu: building the variable table, reading the settings, writing the description
//! and the `.fmu` archive (and, added by the runtime, what its FMI entry points report).

use thiserror::Error;

/// Everything that can go wrong in rmc-fmu; each variant names what was wrong.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum FmuError {
    /// From the dynamics core (URDF, robot file, gains file, controller configuration).
    #[error(transparent)]
    Core(#[from] rmc_core::Error),
    /// The settings file (`resources/settings.toml`) is malformed, of another version or inconsistent.
    #[error("FMU settings: {message}")]
    Settings {
        /// What was wrong.
        message: String,
    },
    /// A file could not be read or written.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The OS error.
        message: String,
    },
    /// The model cannot be described as an FMU (no joints, a name the structured grammar refuses, ...).
    #[error("cannot describe the FMU: {message}")]
    Describe {
        /// What was wrong.
        message: String,
    },
    /// Writing `modelDescription.xml` failed.
    #[error("modelDescription.xml: {message}")]
    Xml {
        /// What the XML writer said.
        message: String,
    },
    /// The compiled rmc-fmu library was not found (the message says where `rmc fmu` looked and how to
    /// build it).
    #[error("FMU library: {message}")]
    Library {
        /// Where it looked, and the build command.
        message: String,
    },
    /// Writing the `.fmu` archive failed.
    #[error("writing {path}: {message}")]
    Package {
        /// The archive.
        path: String,
        /// What the zip writer said.
        message: String,
    },
}

impl FmuError {
    /// An I/O error about `path`.
    pub fn io(path: &std::path::Path, e: impl std::fmt::Display) -> Self {
        Self::Io { path: path.display().to_string(), message: e.to_string() }
    }
}

/// The result type of rmc-fmu.
pub type Result<T, E = FmuError> = std::result::Result<T, E>;
