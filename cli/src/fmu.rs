//! `rmc fmu controller|plant`: the FMI 2.0 co-simulation FMUs of the control core and of the simulated
//! arm, for any URDF arm (`-o FILE.fmu`), or only their `modelDescription.xml` (`--describe DIR`).
//!
//! The URDF, the robot file and the gains file are copied into the FMU's `resources/` with a settings file
//! ([`rmc_fmu::settings`]); the variable table is built from those copies exactly as the runtime builds
//! it at `fmi2Instantiate`, so both compute the same GUID. The library is the compiled `rmc-fmu` cdylib,
//! found beside `rmc` ([`rmc_fmu::package::find_library`]) or given with `--lib`; it must be an ELF shared
//! object exporting `fmi2Instantiate`, and is packed without its debug sections
//! ([`rmc_fmu::package::read_library`]). Every table of the gains file is checked by configuring its law
//! with the file, since the FMU carries every law; negative numbers reach the range checks.

use crate::arm::ArmArgs;
use crate::CliError;
use clap::{Args, Subcommand};
use rmc_core::control::params::GainsFile;
use rmc_core::control::setup::ControllerSetup;
use rmc_core::control::{check_gains_file, LawKind};
use rmc_core::Model;
use rmc_fmu::package::{check_resources, find_library, read_library, write_description, write_fmu, Library, Resource};
use rmc_fmu::settings::{FmuKind, Lock, Settings, TrajectorySource};
use rmc_fmu::variables::{VariableTable, INTEGRATOR_NAMES};
use std::path::{Path, PathBuf};

/// Arguments of `rmc fmu`.
#[derive(Args, Debug)]
pub struct FmuArgs {
    #[command(subcommand)]
    which: Which,
}

#[derive(Subcommand, Debug)]
enum Which {
    /// The controller FMU: q, qd, q_ref, qd_ref, qdd_ref in, tau out; every control law, chosen by the `controller` parameter.
    Controller(ControllerArgs),
    /// The plant FMU: tau in; q, qd and the tip position out.
    Plant(PlantArgs),
}

/// Where the FMU goes.
#[derive(Args, Debug)]
struct Output {
    /// The .fmu file to write.
    #[arg(short = 'o', long = "output", value_name = "FILE.fmu", required_unless_present = "describe")]
    output: Option<PathBuf>,
    /// Write only modelDescription.xml, as DIR/<modelIdentifier>.xml (rmc_controller.xml, rmc_plant.xml); no library needed.
    #[arg(long, value_name = "DIR", conflicts_with = "output")]
    describe: Option<PathBuf>,
    /// The compiled rmc-fmu library (librmc_fmu.so); default: beside the rmc executable.
    #[arg(long, value_name = "PATH")]
    lib: Option<PathBuf>,
    /// Pack the library as it is (default: its debug sections removed with `objcopy --strip-debug` when objcopy is installed).
    #[arg(long)]
    keep_debug: bool,
}

/// Arguments of `rmc fmu controller`.
#[derive(Args, Debug)]
struct ControllerArgs {
    #[command(flatten)]
    arm: ArmArgs,
    /// Gains file (TOML), copied into the FMU: its [<controller>] and [common] tables give the start values.
    #[arg(long, value_name = "FILE.toml")]
    gains: Option<PathBuf>,
    /// Default control law (start value of the `controller` parameter).
    #[arg(long, value_name = "NAME", default_value = "computed-torque")]
    controller: String,
    /// Control rate (Hz): T_c = 1/rate, the DefaultExperiment step size.
    #[arg(long, value_name = "HZ", default_value_t = 1000.0, allow_negative_numbers = true)]
    rate: f64,
    /// Default relative error of the controller's inertial parameters (start of `model_error`).
    #[arg(long, value_name = "FRACTION", default_value_t = 0.0, allow_negative_numbers = true)]
    model_error: f64,
    /// Default payload the controller assumes at the tip, kg (start of `payload_estimate`).
    #[arg(long, value_name = "KG", default_value_t = 0.0, allow_negative_numbers = true)]
    payload_estimate: f64,
    /// Default reference (start of `trajectory.source`): `external` tracks the q_ref/qd_ref/qdd_ref inputs (the FMU's interface); `quintic` or `sine` generate the default run inside the FMU and ignore those inputs.
    #[arg(long, value_name = "external|quintic|sine", default_value = "external")]
    trajectory: String,
    #[command(flatten)]
    out: Output,
}

/// Arguments of `rmc fmu plant`.
#[derive(Args, Debug)]
struct PlantArgs {
    #[command(flatten)]
    arm: ArmArgs,
    /// Default payload at the tip, kg (start of `payload`).
    #[arg(long, value_name = "KG", default_value_t = 0.0, allow_negative_numbers = true)]
    payload: f64,
    /// Default scale of the model's friction (start of `friction`).
    #[arg(long, value_name = "SCALE", default_value_t = 1.0, allow_negative_numbers = true)]
    friction: f64,
    /// Default encoder resolution, counts per revolution; 0: ideal (start of `counts_per_rev`).
    #[arg(long, value_name = "N", default_value_t = 0, allow_negative_numbers = true)]
    counts_per_rev: i32,
    /// Default integrator (start of `integrator`).
    #[arg(long, value_name = "rk4|semi-implicit-euler", default_value = "rk4")]
    integrator: String,
    /// Default integrator steps per chunk (start of `substeps`): fmi2DoStep(t, h) integrates h in ⌈h/step⌉ equal chunks, each in `substeps` steps; 0: auto (the plant's stiffness check).
    #[arg(long, value_name = "N", default_value_t = 0, allow_negative_numbers = true)]
    substeps: i32,
    /// Default discard threshold (start of `limit_margin`): fmi2DoStep answers fmi2Discard beyond a finite position limit by more than this fraction of the range.
    #[arg(long, value_name = "FRACTION", default_value_t = rmc_fmu::plant_instance::LIMIT_MARGIN, allow_negative_numbers = true)]
    limit_margin: f64,
    /// Default discard threshold (start of `velocity_factor`): fmi2DoStep answers fmi2Discard faster than this many times a finite velocity limit.
    #[arg(long, value_name = "FACTOR", default_value_t = rmc_fmu::plant_instance::VELOCITY_FACTOR, allow_negative_numbers = true)]
    velocity_factor: f64,
    /// DefaultExperiment step size and the plant's chunk length (s).
    #[arg(long, value_name = "S", default_value_t = 1e-3, allow_negative_numbers = true)]
    step: f64,
    #[command(flatten)]
    out: Output,
}

/// Runs `rmc fmu`.
pub fn run(args: &FmuArgs) -> Result<(), CliError> {
    match &args.which {
        Which::Controller(a) => controller(a),
        Which::Plant(a) => plant(a),
    }
}

fn read(path: &Path) -> Result<Vec<u8>, CliError> {
    std::fs::read(path).map_err(|e| CliError::Input(format!("cannot read {}: {e}", path.display())))
}

fn file_name(path: &Path) -> Result<String, CliError> {
    path.file_name()
        .and_then(|n| n.to_str())
        .map(str::to_string)
        .ok_or_else(|| CliError::Input(format!("{}: not a file name", path.display())))
}

/// The settings for the arm options, the resource files they name (URDF, robot file) and the model.
fn arm_settings(kind: FmuKind, arm: &ArmArgs) -> Result<(Settings, Vec<Resource>, Model), CliError> {
    // load once as `rmc sim` does: load errors and warnings name the user's files
    let model = arm.load()?;
    let urdf = Resource { name: file_name(&arm.urdf)?, bytes: read(&arm.urdf)? };
    let mut settings = Settings::new(kind, &urdf.name, &urdf.bytes);
    settings.arm.base = arm.base.clone();
    settings.arm.tip = arm.tip.clone();
    settings.arm.locks = arm.locks.iter().map(|(joint, value)| Lock { joint: joint.clone(), value: *value }).collect();
    settings.arm.gravity = arm.gravity;
    settings.arm.strict_inertia = arm.strict_inertia;
    let mut resources = vec![urdf];
    if let Some(p) = &arm.robot {
        let r = Resource { name: file_name(p)?, bytes: read(p)? };
        settings = settings.with_robot(&r.name, &r.bytes);
        resources.push(r);
    }
    Ok((settings, resources, model))
}

/// `--flag value: must be rule` unless `ok` (the range of a numeric option, before anything is loaded).
fn range(flag: &str, value: impl std::fmt::Display, ok: bool, rule: &str) -> Result<(), CliError> {
    if ok {
        Ok(())
    } else {
        Err(CliError::Input(format!("--{flag} {value}: must be {rule}")))
    }
}

fn controller(a: &ControllerArgs) -> Result<(), CliError> {
    range("rate", a.rate, a.rate > 0.0 && a.rate.is_finite(), "finite and > 0 Hz")?;
    range("model-error", a.model_error, a.model_error > -1.0 && a.model_error.is_finite(), "> -1 (0.2: 20 % heavier)")?;
    let kg = a.payload_estimate;
    range("payload-estimate", kg, kg >= 0.0 && kg.is_finite(), "finite and ≥ 0 kg")?;
    let (mut settings, mut resources, model) = arm_settings(FmuKind::Controller, &a.arm)?;
    let law = LawKind::from_name(&a.controller)?;
    settings.controller.law = law.name().to_string();
    settings.controller.rate_hz = a.rate;
    settings.controller.model_error = a.model_error;
    settings.controller.payload_estimate = a.payload_estimate;
    settings.controller.trajectory = TrajectorySource::ALL
        .into_iter()
        .find(|s| s.name() == a.trajectory)
        .ok_or_else(|| CliError::Input(format!("--trajectory {}: expected external, quintic or sine", a.trajectory)))?;
    if let Some(p) = &a.gains {
        let g = GainsFile::from_file(p)?;
        check_gains_file(&g).map_err(|e| CliError::in_file(p, e))?;
        check_gains_tables(&model, &settings, &g).map_err(|e| CliError::in_file(p, e))?;
        let r = Resource { name: file_name(p)?, bytes: read(p)? };
        settings = settings.with_gains(&r.name, &r.bytes);
        resources.push(r);
    }
    emit(settings, &resources, &a.out)
}

fn plant(a: &PlantArgs) -> Result<(), CliError> {
    range("payload", a.payload, a.payload >= 0.0 && a.payload.is_finite(), "finite and ≥ 0 kg")?;
    range("friction", a.friction, a.friction >= 0.0 && a.friction.is_finite(), "finite and ≥ 0 (1: as modelled)")?;
    range("counts-per-rev", a.counts_per_rev, a.counts_per_rev >= 0, "≥ 0 (0: ideal)")?;
    range("substeps", a.substeps, a.substeps >= 0, "≥ 1, or 0 for auto")?;
    range("step", a.step, a.step > 0.0 && a.step.is_finite(), "finite and > 0 s")?;
    let (m, v) = (a.limit_margin, a.velocity_factor);
    range("limit-margin", m, m >= 0.0 && m.is_finite(), "finite and ≥ 0 (a fraction of the range)")?;
    range("velocity-factor", v, v > 0.0 && v.is_finite(), "finite and > 0")?;
    let (mut settings, resources, _) = arm_settings(FmuKind::Plant, &a.arm)?;
    if !INTEGRATOR_NAMES.contains(&a.integrator.as_str()) {
        return Err(CliError::Input(format!(
            "--integrator {}: expected {}",
            a.integrator,
            INTEGRATOR_NAMES.join(" or ")
        )));
    }
    let p = &mut settings.plant;
    p.payload = a.payload;
    p.friction = a.friction;
    p.counts_per_rev = a.counts_per_rev;
    p.integrator = a.integrator.clone();
    p.substeps = a.substeps;
    p.step_size = a.step;
    p.limit_margin = a.limit_margin;
    p.velocity_factor = a.velocity_factor;
    emit(settings, &resources, &a.out)
}

/// Configures every law whose table the gains file has (and the default law, which reads `[common]`)
/// with the file, as `rmc sim --controller <law> --gains FILE` does: the FMU carries every law, so a bad
/// value in any table is refused now, naming the key, rather than at `fmi2ExitInitializationMode`.
fn check_gains_tables(model: &Model, settings: &Settings, gains: &GainsFile) -> Result<(), CliError> {
    let default = settings.law()?;
    for &law in LawKind::ALL {
        if law != default && !gains.table_names().any(|t| t == law.table()) {
            continue;
        }
        let setup = ControllerSetup {
            law,
            rate_hz: settings.controller.rate_hz,
            gains: Some(gains.clone()),
            model_error: settings.controller.model_error,
            payload_estimate: settings.controller.payload_estimate,
        };
        setup.build(model, None)?;
    }
    Ok(())
}

/// Builds the table from the resources as the runtime will, then writes the FMU or the description.
fn emit(settings: Settings, resources: &[Resource], out: &Output) -> Result<(), CliError> {
    settings.check()?;
    check_resources(resources)?;
    let table = table_from_resources(&settings, resources)?;
    let id = settings.kind.model_identifier();
    if let Some(dir) = &out.describe {
        let path = write_description(dir, &format!("{id}.xml"), &table)?;
        eprintln!("wrote {} ({} variables, guid {})", path.display(), table.vars().len(), table.guid());
        return Ok(());
    }
    let Some(output) = &out.output else {
        return Err(CliError::Input("give -o FILE.fmu or --describe DIR".into()));
    };
    let lib_path = find_library(out.lib.as_deref())?;
    let library = read_library(&lib_path, !out.keep_debug)?;
    write_fmu(output, &table, library.bytes(), resources)?;
    let mb = |n: usize| n as f64 / 1e6;
    let how = match &library {
        Library::Stripped(b) => format!("debug info stripped with objcopy, {:.1} MB", mb(b.len())),
        Library::AsIs { bytes, reason } => format!("as is, {:.1} MB: {reason}", mb(bytes.len())),
    };
    eprintln!(
        "wrote {} ({id}, {} variables, guid {}, library {} ({how}))",
        output.display(),
        table.vars().len(),
        table.guid(),
        lib_path.display()
    );
    Ok(())
}

/// The table the runtime will build: the resources are written to a scratch directory and loaded back
/// through [`Settings::load_model`] and [`Settings::load_gains`].
fn table_from_resources(settings: &Settings, resources: &[Resource]) -> Result<VariableTable, CliError> {
    let dir = std::env::temp_dir().join(format!("rmc-fmu-{}", std::process::id()));
    let result = (|| {
        std::fs::create_dir_all(&dir).map_err(|e| CliError::Input(format!("{}: {e}", dir.display())))?;
        for r in resources {
            let p = dir.join(&r.name);
            std::fs::write(&p, &r.bytes).map_err(|e| CliError::Input(format!("{}: {e}", p.display())))?;
        }
        settings.verify_resources(&dir)?;
        Ok::<_, CliError>(VariableTable::from_resources(settings, &dir)?.1)
    })();
    let _ = std::fs::remove_dir_all(&dir);
    result
}
