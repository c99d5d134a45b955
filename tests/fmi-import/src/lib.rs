//! rmc-fmi-import: a second, independent FMI 2.0 importer for rmc's FMUs, the `fmi` crate (0.8).
//!
//! The integration tests (`tests/closed_loop.rs`) load the controller and plant FMUs of the bundled Panda
//! that `rmc fmu controller|plant` writes and check the closed loop against `rmc sim`, FMU state
//! serialization and the error paths; the criterion bench `benches/do_step.rs` times fmi2DoStep of the
//! controller FMU. This library only builds the FMUs: it finds the `rmc` binary (`RMC_BIN`, else
//! `target/release/rmc`, else `target/debug/rmc`, under `CARGO_TARGET_DIR` when set) and runs it.

#![warn(missing_docs)]

use std::path::{Path, PathBuf};
use std::process::Command;

/// Why an FMU could not be built.
#[derive(Debug, thiserror::Error)]
pub enum BuildError {
    /// No `rmc` executable was found.
    #[error("no rmc binary under {target}: run `cargo build --release -p rmc-cli -p rmc-fmu` first")]
    NoBinary {
        /// The target directory searched.
        target: PathBuf,
    },
    /// `rmc` could not be started.
    #[error("cannot run {binary}: {source}")]
    Spawn {
        /// The executable.
        binary: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// `rmc` exited with an error.
    #[error("`rmc {args}` failed: {stderr}")]
    Failed {
        /// The arguments, space-separated.
        args: String,
        /// What it printed on stderr.
        stderr: String,
    },
}

/// The workspace root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join("..")
}

/// The cargo target directory (`CARGO_TARGET_DIR` or `<root>/target`).
pub fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|| root().join("target"))
}

/// The `rmc` executable: `RMC_BIN`, else the release build, else the debug build.
pub fn rmc_binary() -> Result<PathBuf, BuildError> {
    if let Some(p) = std::env::var_os("RMC_BIN") {
        return Ok(PathBuf::from(p));
    }
    let target = target_dir();
    ["release", "debug"]
        .iter()
        .map(|p| target.join(p).join("rmc"))
        .find(|p| p.exists())
        .ok_or(BuildError::NoBinary { target })
}

/// Runs `rmc ARGS` in the workspace root; returns its stdout.
pub fn run_rmc(args: &[&str]) -> Result<String, BuildError> {
    let binary = rmc_binary()?;
    let out = Command::new(&binary)
        .args(args)
        .current_dir(root())
        .output()
        .map_err(|source| BuildError::Spawn { binary: binary.clone(), source })?;
    if !out.status.success() {
        return Err(BuildError::Failed {
            args: args.join(" "),
            stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
        });
    }
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

/// The arguments that load the bundled Panda with its fingers locked.
pub const PANDA: [&str; 6] =
    ["--urdf", "core/robots/panda.urdf", "--lock", "panda_finger_joint1=0", "--lock", "panda_finger_joint2=0"];

/// Builds the `kind` ("controller" or "plant") FMU of the Panda into `<target>/fmi-import/` under a
/// name unique to `tag` (tests run in parallel), and returns its path.
pub fn build_panda_fmu(kind: &str, tag: &str) -> Result<PathBuf, BuildError> {
    let dir = target_dir().join("fmi-import");
    std::fs::create_dir_all(&dir).map_err(|source| BuildError::Spawn { binary: dir.clone(), source })?;
    let out = dir.join(format!("panda_{kind}_{tag}.fmu"));
    let out_s = out.to_string_lossy().into_owned();
    let mut args = vec!["fmu", kind];
    args.extend(PANDA);
    args.extend(["-o", out_s.as_str()]);
    run_rmc(&args)?;
    Ok(out)
}
