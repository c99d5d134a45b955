//! The `.fmu` archive (FMI 2.0 §2.4, "FMU Distribution"): a zip file with
//!
//! ```text
//! modelDescription.xml
//! binaries/<platform>/<modelIdentifier>.<ext>   the rmc-fmu cdylib (one library serves both FMUs)
//! resources/settings.toml                       what the runtime reads at fmi2Instantiate
//! resources/<urdf>, [<robot>.toml], [<gains>.toml]
//! ```
//!
//! Entries are deflated, in that order, with a fixed timestamp (1980-01-01) and permissions, so the same
//! inputs give the same bytes. `<platform>` is the build's (`linux64` on x86-64 Linux, `darwin64`,
//! `win64`): the archive holds the library of the machine that ran `rmc fmu`; build on each target
//! platform to get its binary.
//!
//! [`find_library`] finds the compiled cdylib beside the running executable, as cargo lays out
//! `target/<profile>/` (`rmc` and `librmc_fmu.so` side by side, the test binaries in `deps/`).

use crate::description::model_description;
use crate::error::{FmuError, Result};
use crate::settings::SETTINGS_FILE;
use crate::variables::VariableTable;
use std::io::Write;
use std::path::{Path, PathBuf};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

/// The FMI platform folder of this build (`binaries/<platform>/`).
pub const PLATFORM: &str = if cfg!(all(target_os = "linux", target_pointer_width = "64")) {
    "linux64"
} else if cfg!(all(target_os = "linux", target_pointer_width = "32")) {
    "linux32"
} else if cfg!(target_os = "macos") {
    "darwin64"
} else if cfg!(all(target_os = "windows", target_pointer_width = "64")) {
    "win64"
} else {
    "win32"
};

/// The shared-library extension of this platform (`so`, `dylib`, `dll`).
pub const LIBRARY_EXTENSION: &str = std::env::consts::DLL_EXTENSION;

/// The file name cargo gives the rmc-fmu cdylib on this platform (`librmc_fmu.so`).
pub fn library_file_name() -> String {
    format!("{}rmc_fmu{}", std::env::consts::DLL_PREFIX, std::env::consts::DLL_SUFFIX)
}

/// The command that builds the library.
pub const BUILD_COMMAND: &str = "cargo build --release -p rmc-fmu";

/// The symbol every FMI 2.0 library exports and [`check_library`] looks for.
pub const LIBRARY_SYMBOL: &str = "fmi2Instantiate";

/// Checks that `bytes`, read from `path`, is the rmc-fmu cdylib: on ELF platforms (Linux) an ELF shared
/// object whose dynamic symbol table defines [`LIBRARY_SYMBOL`] ([`crate::elf::check_exports`]); elsewhere
/// (no reader for Mach-O or PE here) only that it is not empty. The error names the file and gives
/// [`BUILD_COMMAND`].
pub fn check_library(path: &Path, bytes: &[u8]) -> Result<()> {
    let problem = if cfg!(any(target_os = "linux", target_os = "freebsd")) {
        crate::elf::check_exports(bytes, LIBRARY_SYMBOL).err().map(|e| e.to_string())
    } else {
        bytes.is_empty().then(|| "an empty file".to_string())
    };
    match problem {
        None => Ok(()),
        Some(what) => Err(FmuError::Library {
            message: format!(
                "{} is not the rmc-fmu library: {what}; build it with `{BUILD_COMMAND}` and pass target/release/{} (or run `rmc` from target/release/ without --lib)",
                path.display(),
                library_file_name()
            ),
        }),
    }
}

/// The compiled cdylib: `explicit` if given (it must exist), else the most recently modified
/// [`library_file_name`] in `<exe dir>/`, `<exe dir>/../` and `<exe dir>/deps/`; the error lists where it
/// looked and gives [`BUILD_COMMAND`]. Either way the file must pass [`check_library`].
pub fn find_library(explicit: Option<&Path>) -> Result<PathBuf> {
    let path = locate_library(explicit)?;
    let bytes = std::fs::read(&path).map_err(|e| FmuError::io(&path, e))?;
    check_library(&path, &bytes)?;
    Ok(path)
}

fn locate_library(explicit: Option<&Path>) -> Result<PathBuf> {
    if let Some(p) = explicit {
        return if p.is_file() {
            Ok(p.to_path_buf())
        } else {
            Err(FmuError::Library { message: format!("{} (given with --lib) does not exist", p.display()) })
        };
    }
    let exe = std::env::current_exe().map_err(|e| FmuError::Library {
        message: format!("cannot locate the running executable ({e}); pass --lib PATH"),
    })?;
    let dir = exe.parent().map(Path::to_path_buf).unwrap_or_default();
    let candidates: Vec<PathBuf> = [Some(dir.clone()), dir.parent().map(Path::to_path_buf), Some(dir.join("deps"))]
        .into_iter()
        .flatten()
        .map(|d| d.join(library_file_name()))
        .collect();
    // the newest: cargo rebuilds deps/ with every build of `rmc`, the uplifted copy only with `-p rmc-fmu`
    let modified = |p: &PathBuf| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    candidates.iter().filter(|p| p.is_file()).max_by_key(|p| modified(p)).cloned().ok_or_else(|| FmuError::Library {
        message: format!(
            "{} was not found (looked in {}); build it with `{BUILD_COMMAND}` (it lands beside `rmc` in target/release/), or pass --lib PATH",
            library_file_name(),
            candidates.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", ")
        ),
    })
}

/// The library's bytes to pack: [`Library::Stripped`] when `objcopy --strip-debug` ran (cargo's release
/// profile keeps debug sections: 26 MB of the Panda's 32 MB), else [`Library::AsIs`] with why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Library {
    /// Debug sections removed by `objcopy --strip-debug` (symbols and `.dynsym` kept).
    Stripped(Vec<u8>),
    /// The file's bytes unchanged.
    AsIs {
        /// The bytes.
        bytes: Vec<u8>,
        /// Why it was not stripped (no `objcopy`, it failed, or not asked).
        reason: String,
    },
}

impl Library {
    /// The bytes to pack.
    pub fn bytes(&self) -> &[u8] {
        match self {
            Library::Stripped(b) | Library::AsIs { bytes: b, .. } => b,
        }
    }
}

/// Reads the library at `path` for packing: with `strip`, through `objcopy --strip-debug` into a scratch
/// file (when `objcopy` is on `PATH` and succeeds), else as is. The result passes [`check_library`].
pub fn read_library(path: &Path, strip: bool) -> Result<Library> {
    let original = std::fs::read(path).map_err(|e| FmuError::io(path, e))?;
    check_library(path, &original)?;
    if !strip {
        return Ok(Library::AsIs { bytes: original, reason: "--keep-debug".into() });
    }
    let scratch = std::env::temp_dir().join(format!("rmc-fmu-strip-{}-{}", std::process::id(), library_file_name()));
    let run = std::process::Command::new("objcopy").arg("--strip-debug").arg(path).arg(&scratch).output();
    let stripped = match run {
        Ok(out) if out.status.success() => std::fs::read(&scratch).map_err(|e| e.to_string()),
        Ok(out) => Err(format!("objcopy --strip-debug failed: {}", String::from_utf8_lossy(&out.stderr).trim())),
        Err(e) => Err(format!("objcopy not found ({e})")),
    };
    let _ = std::fs::remove_file(&scratch);
    Ok(match stripped {
        Ok(bytes) if check_library(path, &bytes).is_ok() => Library::Stripped(bytes),
        Ok(_) => Library::AsIs { bytes: original, reason: "objcopy's output is not a valid library".into() },
        Err(reason) => Library::AsIs { bytes: original, reason },
    })
}

/// A file for `resources/`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Resource {
    /// Plain file name inside `resources/`.
    pub name: String,
    /// Contents.
    pub bytes: Vec<u8>,
}

/// Checks that every resource has a plain file name, none is `settings.toml` and no two share a name.
pub fn check_resources(resources: &[Resource]) -> Result<()> {
    for (k, r) in resources.iter().enumerate() {
        if r.name == SETTINGS_FILE || r.name.contains('/') || r.name.contains('\\') || r.name.is_empty() {
            return Err(FmuError::Package {
                path: r.name.clone(),
                message: "a resource must have a plain file name other than settings.toml".into(),
            });
        }
        if resources[..k].iter().any(|o| o.name == r.name) {
            return Err(FmuError::Package {
                path: r.name.clone(),
                message: "two resource files of this name (the URDF, robot and gains files must have different names)"
                    .into(),
            });
        }
    }
    Ok(())
}

/// The archive's entries: path inside the zip, contents, Unix mode.
pub fn entries(table: &VariableTable, library: &[u8], resources: &[Resource]) -> Result<Vec<(String, Vec<u8>, u32)>> {
    let mut out = vec![
        ("modelDescription.xml".to_string(), model_description(table)?.into_bytes(), 0o644),
        (
            format!("binaries/{PLATFORM}/{}.{LIBRARY_EXTENSION}", table.kind().model_identifier()),
            library.to_vec(),
            0o755,
        ),
        (format!("resources/{SETTINGS_FILE}"), table.settings().to_toml()?.into_bytes(), 0o644),
    ];
    check_resources(resources)?;
    out.extend(resources.iter().map(|r| (format!("resources/{}", r.name), r.bytes.clone(), 0o644)));
    Ok(out)
}

/// Writes the `.fmu` for `table` to `path`: its description, `library` (the cdylib's bytes) and the
/// settings and `resources`.
pub fn write_fmu(path: &Path, table: &VariableTable, library: &[u8], resources: &[Resource]) -> Result<()> {
    let err =
        |e: &dyn std::fmt::Display| FmuError::Package { path: path.display().to_string(), message: e.to_string() };
    let file = std::fs::File::create(path).map_err(|e| err(&e))?;
    let mut zip = ZipWriter::new(std::io::BufWriter::new(file));
    for (name, bytes, mode) in entries(table, library, resources)? {
        let options = SimpleFileOptions::default()
            .compression_method(CompressionMethod::Deflated)
            .last_modified_time(DateTime::default())
            .unix_permissions(mode);
        zip.start_file(name, options).map_err(|e| err(&e))?;
        zip.write_all(&bytes).map_err(|e| err(&e))?;
    }
    let mut inner = zip.finish().map_err(|e| err(&e))?;
    inner.flush().map_err(|e| err(&e))?;
    Ok(())
}

/// Writes only `modelDescription.xml` of `table` into `dir` (created if needed) as `<file_name>`;
/// returns the path.
pub fn write_description(dir: &Path, file_name: &str, table: &VariableTable) -> Result<PathBuf> {
    std::fs::create_dir_all(dir).map_err(|e| FmuError::io(dir, e))?;
    let path = dir.join(file_name);
    std::fs::write(&path, model_description(table)?).map_err(|e| FmuError::io(&path, e))?;
    Ok(path)
}
