//! The settings file that travels inside every rmc FMU as `resources/settings.toml`: which FMU it is
//! (controller or plant), how to load the arm from the files beside it (URDF, locks, robot file), the
//! gains file, and the defaults `rmc fmu` was given (law, rate, trajectory, plant options). `rmc fmu`
//! writes it ([`Settings::to_toml`]); the runtime reads it at `fmi2Instantiate` ([`Settings::read`]),
//! loads the model with [`Settings::load_model`], builds the same
//! [`VariableTable`](crate::variables::VariableTable) and so reproduces the GUID of the description it was
//! shipped with.
//!
//! The SHA-256 digests of the resource files are recorded ([`ResourceDigests`]) so that the GUID covers
//! the arm and the gains (a different URDF gives a different GUID) and the runtime can say which resource
//! file was changed after packaging ([`Settings::verify_resources`]).
//!
//! ```toml
//! format = 1
//! kind = "controller"
//! generation_tool = "rmc 0.1.0"
//! [arm]
//! urdf = "panda.urdf"
//! locks = [{ joint = "panda_finger_joint1", value = 0.0 }, { joint = "panda_finger_joint2", value = 0.0 }]
//! gravity = [0.0, 0.0, -9.81]
//! [controller]
//! law = "computed-torque"
//! rate_hz = 1000.0
//! ...
//! ```

use crate::error::{FmuError, Result};
use rmc_core::control::params::GainsFile;
use rmc_core::control::LawKind;
use rmc_core::{LoadOptions, Model, RobotFile};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Version of the settings format; a file of another version is refused.
pub const SETTINGS_FORMAT: u32 = 1;
/// File name of the settings inside `resources/`.
pub const SETTINGS_FILE: &str = "settings.toml";

/// Which of the two FMUs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FmuKind {
    /// The control core: joint measurements and references in, `tau` out.
    Controller,
    /// The simulated arm: `tau` in, joint state and tip position out.
    Plant,
}

impl FmuKind {
    /// `modelIdentifier` (and the shared library's file name without `.so`).
    pub fn model_identifier(self) -> &'static str {
        match self {
            FmuKind::Controller => "rmc_controller",
            FmuKind::Plant => "rmc_plant",
        }
    }

    /// The `rmc fmu` subcommand name.
    pub fn name(self) -> &'static str {
        match self {
            FmuKind::Controller => "controller",
            FmuKind::Plant => "plant",
        }
    }
}

/// A joint locked at a value when loading the URDF.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Lock {
    /// Joint name in the URDF.
    pub joint: String,
    /// Value (rad or m).
    pub value: f64,
}

/// How to load the arm from the files in `resources/` (the options of `rmc`'s `--urdf`, `--lock`, ...).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ArmSettings {
    /// URDF file name inside `resources/`.
    pub urdf: String,
    /// Base link; `None`: the URDF root.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base: Option<String>,
    /// Tip link; `None`: the end of the only movable chain.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tip: Option<String>,
    /// Locked joints.
    #[serde(default)]
    pub locks: Vec<Lock>,
    /// Gravity in the base frame (m/s²).
    pub gravity: [f64; 3],
    /// Refuse links whose principal moments violate the triangle inequality.
    #[serde(default)]
    pub strict_inertia: bool,
    /// Robot file (TOML, drive data) name inside `resources/`, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robot: Option<String>,
}

/// The built-in reference of the controller FMU.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TrajectorySource {
    /// The inputs `q_ref`, `qd_ref`, `qdd_ref` (and `x_ref`, ... when `use_x_ref`).
    External,
    /// The default run's rest-to-rest quintic `q_start → q_goal`, then a hold.
    Quintic,
    /// The default run's `q_start + A (1 − cos 2πft)`.
    Sine,
}

impl TrajectorySource {
    /// Every source, in the order of the `trajectory.source` enumeration's items.
    pub const ALL: [TrajectorySource; 3] =
        [TrajectorySource::External, TrajectorySource::Quintic, TrajectorySource::Sine];

    /// Name as an enumeration item and in the settings file.
    pub fn name(self) -> &'static str {
        match self {
            TrajectorySource::External => "external",
            TrajectorySource::Quintic => "quintic",
            TrajectorySource::Sine => "sine",
        }
    }
}

/// Defaults of the controller FMU (its parameters' start values come from them).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControllerSettings {
    /// Default law, by CLI name (`computed-torque`).
    pub law: String,
    /// Control rate (Hz); `T_c = 1 / rate_hz` and DefaultExperiment stepSize.
    pub rate_hz: f64,
    /// Gains file name inside `resources/`, if any (its `[<law>]` and `[common]` tables are explicit
    /// values; the start values of the gain parameters are what it gives or what derives).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gains: Option<String>,
    /// Relative error of the controller's inertial parameters (0.2: 20 % heavier).
    pub model_error: f64,
    /// Payload mass the controller assumes at the tip (kg).
    pub payload_estimate: f64,
    /// Default reference source, start of `trajectory.source` (default `external`: the reference
    /// inputs; `rmc fmu controller --trajectory quintic|sine` for a built-in one).
    pub trajectory: TrajectorySource,
    /// Whether `modelDescription.xml` declares `providesDirectionalDerivative` (default true: the runtime
    /// implements `fmi2GetDirectionalDerivative` of `tau` with respect to the inputs; false only hides it).
    pub provides_directional_derivative: bool,
}

impl Default for ControllerSettings {
    fn default() -> Self {
        Self {
            law: LawKind::ComputedTorque.name().to_string(),
            rate_hz: 1000.0,
            gains: None,
            model_error: 0.0,
            payload_estimate: 0.0,
            // the declared inputs are the interface: a built-in reference only when asked for
            trajectory: TrajectorySource::External,
            // the runtime implements fmi2GetDirectionalDerivative of tau (controller_instance/derivative.rs)
            provides_directional_derivative: true,
        }
    }
}

/// Defaults of the plant FMU.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlantSettings {
    /// Communication step of the DefaultExperiment (s).
    pub step_size: f64,
    /// Payload at the tip (kg), start of `payload`.
    pub payload: f64,
    /// Scale of the model's friction, start of `friction` (1: as in the model, 0: none).
    pub friction: f64,
    /// Encoder counts per joint revolution, start of `counts_per_rev` (0: ideal measurement).
    pub counts_per_rev: i32,
    /// Integrator, `rk4` or `semi-implicit-euler`, start of `integrator`.
    pub integrator: String,
    /// Integration steps per communication step, start of `substeps` (≥ 1; 0: auto).
    pub substeps: i32,
    /// Discard threshold beyond a finite position limit, a fraction of the range, start of `limit_margin`.
    #[serde(default = "default_limit_margin")]
    pub limit_margin: f64,
    /// Discard threshold of speed, a multiple of the finite velocity limit, start of `velocity_factor`.
    #[serde(default = "default_velocity_factor")]
    pub velocity_factor: f64,
    /// Whether `modelDescription.xml` declares `providesDirectionalDerivative`: always false, the plant has
    /// none ([`Settings::check`] refuses true).
    pub provides_directional_derivative: bool,
}

impl Default for PlantSettings {
    fn default() -> Self {
        Self {
            step_size: 1e-3,
            payload: 0.0,
            friction: 1.0,
            counts_per_rev: 0,
            integrator: "rk4".to_string(),
            substeps: 0,
            limit_margin: default_limit_margin(),
            velocity_factor: default_velocity_factor(),
            provides_directional_derivative: false,
        }
    }
}

fn default_limit_margin() -> f64 {
    crate::plant_instance::LIMIT_MARGIN
}

fn default_velocity_factor() -> f64 {
    crate::plant_instance::VELOCITY_FACTOR
}

/// SHA-256 (lowercase hex) of the resource files, as packaged.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ResourceDigests {
    /// Of the URDF.
    pub urdf: String,
    /// Of the robot file, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robot: Option<String>,
    /// Of the gains file, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gains: Option<String>,
}

/// The settings file of one FMU (see the module doc).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Settings {
    /// [`SETTINGS_FORMAT`].
    pub format: u32,
    /// Controller or plant.
    pub kind: FmuKind,
    /// `rmc <version>` that generated the FMU (`generationTool` of the description; part of the GUID).
    pub generation_tool: String,
    /// How to load the arm.
    pub arm: ArmSettings,
    /// Controller defaults (read by the controller FMU only).
    #[serde(default)]
    pub controller: ControllerSettings,
    /// Plant defaults (read by the plant FMU only).
    #[serde(default)]
    pub plant: PlantSettings,
    /// Digests of the resource files.
    pub digests: ResourceDigests,
}

/// The `generationTool` of this build: `rmc <crate version>`.
pub fn generation_tool() -> String {
    format!("rmc {}", env!("CARGO_PKG_VERSION"))
}

impl Settings {
    /// Settings for `kind` with default controller and plant options, for the URDF named `urdf` inside
    /// `resources/` whose bytes are `urdf_bytes`.
    pub fn new(kind: FmuKind, urdf: &str, urdf_bytes: &[u8]) -> Self {
        Self {
            format: SETTINGS_FORMAT,
            kind,
            generation_tool: generation_tool(),
            arm: ArmSettings {
                urdf: urdf.to_string(),
                base: None,
                tip: None,
                locks: Vec::new(),
                gravity: [0.0, 0.0, -9.81],
                strict_inertia: false,
                robot: None,
            },
            controller: ControllerSettings::default(),
            plant: PlantSettings::default(),
            digests: ResourceDigests { urdf: crate::guid::sha256_hex(urdf_bytes), robot: None, gains: None },
        }
    }

    /// Records the robot file named `name` inside `resources/` with its bytes.
    pub fn with_robot(mut self, name: &str, bytes: &[u8]) -> Self {
        self.arm.robot = Some(name.to_string());
        self.digests.robot = Some(crate::guid::sha256_hex(bytes));
        self
    }

    /// Records the gains file named `name` inside `resources/` with its bytes.
    pub fn with_gains(mut self, name: &str, bytes: &[u8]) -> Self {
        self.controller.gains = Some(name.to_string());
        self.digests.gains = Some(crate::guid::sha256_hex(bytes));
        self
    }

    /// The settings as TOML text (deterministic: field order is declaration order).
    pub fn to_toml(&self) -> Result<String> {
        toml::to_string(self).map_err(|e| FmuError::Settings { message: e.to_string() })
    }

    /// Parses and checks TOML text.
    pub fn from_toml(text: &str) -> Result<Self> {
        let s: Settings = toml::from_str(text).map_err(|e| FmuError::Settings { message: e.to_string() })?;
        if s.format != SETTINGS_FORMAT {
            return Err(FmuError::Settings {
                message: format!("format {} (this build reads format {SETTINGS_FORMAT})", s.format),
            });
        }
        s.check()?;
        Ok(s)
    }

    /// Reads `resources/settings.toml` from the resources directory `resources`.
    pub fn read(resources: &Path) -> Result<Self> {
        let path = resources.join(SETTINGS_FILE);
        let text = std::fs::read_to_string(&path).map_err(|e| FmuError::io(&path, e))?;
        Self::from_toml(&text)
    }

    /// Checks the numbers and names (rate, law, integrator, substeps, file names without directories).
    pub fn check(&self) -> Result<()> {
        let bad = |message: String| Err(FmuError::Settings { message });
        let c = &self.controller;
        if !(c.rate_hz > 0.0 && c.rate_hz.is_finite()) {
            return bad(format!("controller.rate_hz = {} must be finite and > 0", c.rate_hz));
        }
        if LawKind::from_name(&c.law).is_err() {
            return bad(format!(
                "controller.law = `{}` is not a controller (known: {})",
                c.law,
                LawKind::ALL.iter().map(|k| k.name()).collect::<Vec<_>>().join(", ")
            ));
        }
        if !(c.model_error > -1.0 && c.model_error.is_finite()) {
            return bad(format!("controller.model_error = {} must be > -1", c.model_error));
        }
        if !(c.payload_estimate >= 0.0 && c.payload_estimate.is_finite()) {
            return bad(format!("controller.payload_estimate = {} must be ≥ 0 kg", c.payload_estimate));
        }
        let p = &self.plant;
        if !(p.step_size > 0.0 && p.step_size.is_finite()) {
            return bad(format!("plant.step_size = {} must be finite and > 0", p.step_size));
        }
        if !(p.payload >= 0.0 && p.payload.is_finite()) {
            return bad(format!("plant.payload = {} must be ≥ 0 kg", p.payload));
        }
        if !(p.friction >= 0.0 && p.friction.is_finite()) {
            return bad(format!("plant.friction = {} must be ≥ 0", p.friction));
        }
        if p.counts_per_rev < 0 {
            return bad(format!("plant.counts_per_rev = {} must be ≥ 0", p.counts_per_rev));
        }
        if p.provides_directional_derivative {
            return bad(
                "plant.provides_directional_derivative = true: the plant FMU has no directional derivatives".into()
            );
        }
        if p.substeps < 0 {
            return bad(format!("plant.substeps = {} must be ≥ 1, or 0 for auto", p.substeps));
        }
        if !(p.limit_margin >= 0.0 && p.limit_margin.is_finite()) {
            return bad(format!("plant.limit_margin = {} must be finite and ≥ 0", p.limit_margin));
        }
        if !(p.velocity_factor > 0.0 && p.velocity_factor.is_finite()) {
            return bad(format!("plant.velocity_factor = {} must be finite and > 0", p.velocity_factor));
        }
        if !crate::variables::INTEGRATOR_NAMES.contains(&p.integrator.as_str()) {
            return bad(format!(
                "plant.integrator = `{}` (known: {})",
                p.integrator,
                crate::variables::INTEGRATOR_NAMES.join(", ")
            ));
        }
        for name in
            [Some(&self.arm.urdf), self.arm.robot.as_ref(), self.controller.gains.as_ref()].into_iter().flatten()
        {
            if name.is_empty() || name.contains('/') || name.contains('\\') || name == "." || name == ".." {
                return bad(format!("resource file name `{name}` must be a plain file name inside resources/"));
            }
        }
        Ok(())
    }

    /// The default law.
    pub fn law(&self) -> Result<LawKind> {
        Ok(LawKind::from_name(&self.controller.law)?)
    }

    /// The control period `T_c = 1 / rate_hz` (s).
    pub fn period(&self) -> f64 {
        1.0 / self.controller.rate_hz
    }

    /// The load options of the arm, reading the robot file from `resources`.
    pub fn load_options(&self, resources: &Path) -> Result<LoadOptions> {
        let robot_file = match &self.arm.robot {
            Some(name) => Some(RobotFile::from_file(&resources.join(name))?),
            None => None,
        };
        Ok(LoadOptions {
            base: self.arm.base.clone(),
            tip: self.arm.tip.clone(),
            locks: self.arm.locks.iter().map(|l| (l.joint.clone(), l.value)).collect(),
            gravity: nalgebra::Vector3::from(self.arm.gravity),
            robot_file,
            strict_inertia: self.arm.strict_inertia,
        })
    }

    /// Loads the arm from the files in `resources` (load warnings are dropped: `rmc fmu` printed them).
    pub fn load_model(&self, resources: &Path) -> Result<Model> {
        let opts = self.load_options(resources)?;
        Ok(Model::from_urdf_file(&resources.join(&self.arm.urdf), &opts)?)
    }

    /// The gains file from `resources`, if the settings name one.
    pub fn load_gains(&self, resources: &Path) -> Result<Option<GainsFile>> {
        match &self.controller.gains {
            Some(name) => Ok(Some(GainsFile::from_file(&resources.join(name))?)),
            None => Ok(None),
        }
    }

    /// Checks that the resource files in `resources` are those packaged (their digests); the error names
    /// the first file that differs.
    pub fn verify_resources(&self, resources: &Path) -> Result<()> {
        let check = |name: &str, digest: &str| -> Result<()> {
            let path = resources.join(name);
            let bytes = std::fs::read(&path).map_err(|e| FmuError::io(&path, e))?;
            if crate::guid::sha256_hex(&bytes) != digest {
                return Err(FmuError::Settings {
                    message: format!("resources/{name} was changed after packaging (its SHA-256 differs)"),
                });
            }
            Ok(())
        };
        check(&self.arm.urdf, &self.digests.urdf)?;
        if let (Some(n), Some(d)) = (&self.arm.robot, &self.digests.robot) {
            check(n, d)?;
        }
        if let (Some(n), Some(d)) = (&self.controller.gains, &self.digests.gains) {
            check(n, d)?;
        }
        Ok(())
    }
}
