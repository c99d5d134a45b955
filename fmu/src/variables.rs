//! The one table of FMU variables (FMI 2.0 §2.2.7, `ModelVariables`): every variable of the controller
//! and the plant FMU is declared here once, with its value reference, type, causality, variability,
//! start value, unit, description and [`Binding`] (what it is bound to inside an instance). The
//! description ([`crate::description`]), the GUID ([`crate::guid`]) and the runtime's get/set dispatch are
//! all generated from it, so a value reference is never written twice.
//!
//! # Invariants the runtime can rely on
//! - `vr` is the variable's index in [`VariableTable::vars`] (0, 1, 2, ...): [`VariableTable::by_vr`] is
//!   an index, O(1). Value references are unique across all types.
//! - Names follow `variableNamingConvention="structured"`: `q[1]` ... `q[n]` in chain order (1-based),
//!   `computed_torque.Kp[3]`, `common.torque_limit[7]`, `trajectory.source`.
//! - Enumerations are read and written with `fmi2GetInteger`/`fmi2SetInteger`; item `k` (0-based
//!   position in [`EnumType::items`]) has the value `k + 1` ([`enum_value`], [`enum_index`]).
//!   Booleans with `fmi2GetBoolean`/`fmi2SetBoolean`; gains of [`Kind::Bool`] are passed to
//!   [`ParamSet::set_entry`](rmc_core::control::params::ParamSet::set_entry) as 1.0/0.0, of
//!   [`Kind::Choice`] as the item index, of [`Kind::Integer`] as the integer.
//!
//! # Gains: "unset means derived" (the legal FMI combination chosen)
//! In the FMI 2.0 table of causality × variability × initial, a `parameter` must have `initial="exact"`
//! and a start value; a `calculatedParameter` cannot be set by the importer. So every gain is
//! `causality="parameter" variability="fixed" initial="exact"`, and its **start value is the value in use
//! for the arm the FMU was generated for, with the generation-time settings** (the gains file's explicit
//! value, or the one derived from `omega_n`, `zeta`, `T_c`, the model error and the payload estimate):
//! an FMU used without any parameter set runs exactly `rmc sim`'s configuration. The runtime must treat
//! a gain as **explicit only when it was set to a value whose bits differ from its start**
//! ([`Variable::start`]); a gain never set, or set to its start (importers that write every start value
//! at initialization do that), is left to the configuration: derived again from the current `omega_n`,
//! `zeta`, `T_c`, `controller`, ... (or the gains file's explicit value). Consequence, documented in each
//! gain's description: setting a gain to exactly its start value does not pin it. Parameters a law does
//! not read with the generation-time settings (pid-cascade's `Tp` with the default structure) get a
//! placeholder start within their constraint (1 for `> 0`, else the lower bound or 0) and say so.
//! The common table (`common.<key>`) is configured for the generation-time `controller`; its defaults
//! that depend on the law (`friction_compensation`, `gain_scheduling`) are derived for the law selected
//! at run time by the same rule.
//!
//! # `pi_hat[j]`
//! The adaptive law's estimate `π̂` in the **full** layout of this model (`10 n` body parameters, `n`
//! viscous and `n` Coulomb coefficients, `n` armatures: [`ParamLayout`] with friction and armature on),
//! `j = 1..13 n`. [`pi_hat_index`] maps an entry to the configured layout; entries the configured layout
//! lacks, and every entry when the law is not `adaptive`, read 0.
//!
//! # Reference inputs
//! `trajectory.source` selects the reference: `external` reads `q_ref`, `qd_ref`, `qdd_ref` (and, for the
//! task-space laws, `x_ref`, `xd_ref`, `xdd_ref` when `use_x_ref` is true; otherwise their reference is
//! the forward kinematics of the joint reference); `quintic` and `sine` generate the default run of
//! `rmc sim` from the `trajectory.*` parameters, and the reference inputs are then ignored (a reference
//! input set after initialization to a value other than its start is logged once, at
//! `logStatusWarning`, which is on without debug logging). The start value is `external` (the declared
//! inputs are the interface) unless the FMU was built with `rmc fmu controller --trajectory quintic|sine`.

use crate::error::{FmuError, Result};
pub use crate::settings::FmuKind;
use crate::settings::{Settings, TrajectorySource};
use rmc_core::control::adaptive::ParamLayout;
use rmc_core::control::common::{COMMON_PARAMS, COMMON_TABLE};
use rmc_core::control::params::{Constraint, GainsFile, Kind, ParamSpec, Shape};
use rmc_core::control::setup::ControllerSetup;
use rmc_core::control::LawKind;
use rmc_core::trajectory::DefaultRun;
use rmc_core::{forward_kinematics, frame_placement, JointKind, Model, Workspace};
use std::collections::BTreeMap;

mod builder;
mod controller;
mod plant;

use builder::*;

/// Names of the plant's `integrator` enumeration items (the settings' spelling).
pub const INTEGRATOR_NAMES: &[&str] = &["rk4", "semi-implicit-euler"];

/// FMI base type of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum VarType {
    /// `<Real>`: `fmi2GetReal`/`fmi2SetReal`.
    Real,
    /// `<Integer>`.
    Integer,
    /// `<Boolean>`.
    Boolean,
    /// `<Enumeration declaredType=...>`, accessed as Integer; the index into
    /// [`VariableTable::enum_types`].
    Enumeration(usize),
    /// `<String>`.
    String,
}

/// FMI 2.0 causality.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Causality {
    /// Set by the importer before initialization.
    Parameter,
    /// Computed from parameters.
    CalculatedParameter,
    /// Set by the importer at every communication point.
    Input,
    /// Read by the importer.
    Output,
    /// Internal.
    Local,
    /// Time.
    Independent,
}

/// FMI 2.0 variability.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Variability {
    /// Never changes.
    Constant,
    /// Fixed after initialization.
    Fixed,
    /// Changes only at event instants by the importer.
    Tunable,
    /// Changes only at communication points or events.
    Discrete,
    /// Can change at any time.
    Continuous,
}

/// FMI 2.0 `initial`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Initial {
    /// The start value is the initial value.
    Exact,
    /// The start value is a guess.
    Approx,
    /// Computed during initialization; no start value.
    Calculated,
}

/// A start value.
#[derive(Clone, Debug, PartialEq)]
pub enum Start {
    /// Of a Real.
    Real(f64),
    /// Of an Integer or an Enumeration (the item value, [`enum_value`]).
    Integer(i32),
    /// Of a Boolean.
    Boolean(bool),
    /// Of a String.
    String(String),
}

/// What a variable is bound to inside an instance; indices are 0-based (joint `i`, task axis `k` of x,
/// y, z, parameter `j` of the full adaptive layout). The runtime dispatches get/set on this.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Binding {
    // ---- controller inputs
    /// Measured `q_i` (rad / m).
    Q(usize),
    /// Measured `q̇_i`.
    Qd(usize),
    /// `q_d,i`.
    QRef(usize),
    /// `q̇_d,i`.
    QdRef(usize),
    /// `q̈_d,i`.
    QddRef(usize),
    /// Task reference `x_d,k` (m, world).
    XRef(usize),
    /// `ẋ_d,k`.
    XdRef(usize),
    /// `ẍ_d,k`.
    XddRef(usize),
    // ---- controller outputs
    /// Command `τ_i` after the limits.
    Tau(usize),
    /// `out.e_norm`.
    ENorm,
    /// `out.lyapunov`.
    Lyapunov,
    /// `out.saturated_count`.
    Saturated,
    /// Entry `j` of `π̂` in the full layout ([`pi_hat_index`]).
    PiHat(usize),
    // ---- controller parameters
    /// The law, an index into [`LawKind::ALL`] (enumeration).
    Controller,
    /// A law's gain: `law.params()`'s `key`, entry `index` of a per-joint parameter (`None`: scalar).
    Gain {
        /// The law whose table it is.
        law: LawKind,
        /// The spec's key.
        key: &'static str,
        /// Joint for a per-joint parameter.
        index: Option<usize>,
    },
    /// A `[common]` parameter (`COMMON_PARAMS`'s `key`).
    Common {
        /// The spec's key.
        key: &'static str,
        /// Joint for a per-joint parameter.
        index: Option<usize>,
    },
    /// `T_c` (s).
    ControlPeriod,
    /// Relative inertial error of the controller's model.
    ModelError,
    /// Payload mass the controller assumes (kg).
    PayloadEstimate,
    /// Whether the `x_ref`, `xd_ref`, `xdd_ref` inputs are used.
    UseXRef,
    /// [`TrajectorySource`] (enumeration over [`TrajectorySource::ALL`]).
    TrajectorySource,
    /// Start of the built-in quintic and sine (rad / m).
    TrajectoryQStart(usize),
    /// Goal of the built-in quintic.
    TrajectoryQGoal(usize),
    /// Motion time of the quintic (s).
    TrajectoryMotionTime,
    /// Hold after the quintic (s).
    TrajectoryHoldTime,
    /// Signed sine amplitude `σ_i A_i`.
    TrajectoryAmplitude(usize),
    /// Sine frequency (Hz).
    TrajectoryFrequency,
    /// Sine duration (s); the reference holds its last value afterwards.
    TrajectoryDuration,
    // ---- plant
    /// Applied `τ_i` (input).
    PlantTau(usize),
    /// `q_i` (output, measured: quantized when `counts_per_rev > 0`).
    PlantQ(usize),
    /// `q̇_i` (output).
    PlantQd(usize),
    /// Tip position `x_k` (m, world).
    Tip(usize),
    /// Initial `q_i`.
    Q0(usize),
    /// Initial `q̇_i`.
    Qd0(usize),
    /// Payload at the tip (kg).
    Payload,
    /// Scale of the model's friction.
    Friction,
    /// Encoder counts per revolution (0: ideal).
    CountsPerRev,
    /// Integrator (enumeration over [`INTEGRATOR_NAMES`]).
    Integrator,
    /// Integration steps per chunk of a communication step.
    Substeps,
    /// Discard threshold beyond a finite position limit, a fraction of the joint's range.
    LimitMargin,
    /// Discard threshold of speed, a multiple of the finite velocity limit.
    VelocityFactor,
}

/// One FMU variable (a `<ScalarVariable>`).
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    /// Structured name (`q[1]`, `computed_torque.Kp[2]`).
    pub name: String,
    /// Value reference, equal to the index in the table.
    pub vr: u32,
    /// Base type.
    pub ty: VarType,
    /// Causality.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// `initial`, when written (`None`: the FMI default for the combination).
    pub initial: Option<Initial>,
    /// Start value (required for parameters and inputs; none for calculated outputs).
    pub start: Option<Start>,
    /// `declaredType` of a Real (a name of [`REAL_TYPES`]); an Enumeration names its type through `ty`.
    pub declared_type: Option<&'static str>,
    /// Unit of a Real without a declared type (`N.m/rad`); `None`: dimensionless or from the type.
    pub unit: Option<String>,
    /// Inclusive lower bound (Real, Integer).
    pub min: Option<f64>,
    /// Inclusive upper bound.
    pub max: Option<f64>,
    /// Description.
    pub description: String,
    /// What it is bound to.
    pub binding: Binding,
}

/// A Real `SimpleType` of the TypeDefinitions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RealType {
    /// Type name (`Angle`).
    pub name: &'static str,
    /// `quantity`.
    pub quantity: &'static str,
    /// `unit`.
    pub unit: &'static str,
    /// `displayUnit` and its factor (display = factor × value), if any.
    pub display: Option<(&'static str, f64)>,
}

/// The Real types variables may declare.
pub const REAL_TYPES: &[RealType] = &[
    RealType { name: "Angle", quantity: "Angle", unit: "rad", display: Some(("deg", DEG)) },
    RealType { name: "AngularVelocity", quantity: "AngularVelocity", unit: "rad/s", display: Some(("deg/s", DEG)) },
    RealType {
        name: "AngularAcceleration",
        quantity: "AngularAcceleration",
        unit: "rad/s2",
        display: Some(("deg/s2", DEG)),
    },
    RealType { name: "Torque", quantity: "Torque", unit: "N.m", display: None },
    RealType { name: "Length", quantity: "Length", unit: "m", display: None },
    RealType { name: "Velocity", quantity: "Velocity", unit: "m/s", display: None },
    RealType { name: "Acceleration", quantity: "Acceleration", unit: "m/s2", display: None },
    RealType { name: "Force", quantity: "Force", unit: "N", display: None },
    RealType { name: "Time", quantity: "Time", unit: "s", display: None },
    RealType { name: "Mass", quantity: "Mass", unit: "kg", display: None },
    RealType { name: "Frequency", quantity: "Frequency", unit: "Hz", display: None },
];

/// Degrees per radian.
pub const DEG: f64 = 180.0 / std::f64::consts::PI;

/// An Enumeration `SimpleType`.
#[derive(Clone, Debug, PartialEq)]
pub struct EnumType {
    /// Type name (`rmc.Controller`).
    pub name: String,
    /// Item names; item `k` has the value `k + 1`.
    pub items: Vec<&'static str>,
    /// Description of the type.
    pub description: String,
}

/// The value of enumeration item `index` (0-based): `index + 1`.
pub fn enum_value(index: usize) -> i32 {
    index as i32 + 1
}

/// The 0-based item index of the value `value` in an enumeration of `len` items, if valid.
pub fn enum_index(value: i32, len: usize) -> Option<usize> {
    let k = usize::try_from(value.checked_sub(1)?).ok()?;
    (k < len).then_some(k)
}

/// Where entry `full` of the full `π̂` layout of `n` joints (friction and armature columns on) lives in
/// the configured `layout`, if it has it.
pub fn pi_hat_index(full: usize, layout: &ParamLayout) -> Option<usize> {
    let n = layout.n;
    let body = rmc_core::workspace::PARAMS_PER_BODY * n;
    if full < body {
        Some(full)
    } else if full < body + 2 * n {
        layout.friction_offset().map(|o| o + (full - body))
    } else if full < body + 3 * n {
        layout.armature_offset().map(|o| o + (full - body - 2 * n))
    } else {
        None
    }
}

/// `DefaultExperiment` of the description.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DefaultExperiment {
    /// `startTime` (s).
    pub start_time: f64,
    /// `stopTime` (s).
    pub stop_time: f64,
    /// `stepSize` (s).
    pub step_size: f64,
}

/// Which outputs depend on which knowns (ModelStructure).
#[derive(Clone, Debug, PartialEq)]
pub enum Dependencies {
    /// On these variables (value references), each `dependenciesKind="dependent"`; empty: on none.
    On(Vec<u32>),
    /// On every known (the `dependencies` attribute is omitted).
    All,
}

/// Every variable of one FMU, with its types and structure.
#[derive(Clone, Debug)]
pub struct VariableTable {
    kind: FmuKind,
    model_name: String,
    n: usize,
    vars: Vec<Variable>,
    enum_types: Vec<EnumType>,
    settings: Settings,
    experiment: DefaultExperiment,
}

impl VariableTable {
    /// The controller FMU's table for `model` (the true arm; the controller's own model derives from it
    /// with the settings' model error and payload estimate) and `gains` (the settings' gains file, read).
    /// Configures every law once to find the start values of its gains (may take a second).
    pub fn controller(model: &Model, settings: &Settings, gains: Option<&GainsFile>) -> Result<Self> {
        controller::build(model, settings, gains)
    }

    /// The plant FMU's table for `model`.
    pub fn plant(model: &Model, settings: &Settings) -> Result<Self> {
        plant::build(model, settings)
    }

    /// The table for the FMU the settings in `resources` describe, with the model loaded from there.
    pub fn from_resources(settings: &Settings, resources: &std::path::Path) -> Result<(Model, Self)> {
        let model = settings.load_model(resources)?;
        let table = match settings.kind {
            FmuKind::Controller => Self::controller(&model, settings, settings.load_gains(resources)?.as_ref())?,
            FmuKind::Plant => Self::plant(&model, settings)?,
        };
        Ok((model, table))
    }

    pub(crate) fn new(
        kind: FmuKind,
        model: &Model,
        settings: &Settings,
        builder: TableBuilder,
        experiment: DefaultExperiment,
    ) -> Self {
        Self {
            kind,
            model_name: model.name().to_string(),
            n: model.nv(),
            vars: builder.vars,
            enum_types: builder.enum_types,
            settings: settings.clone(),
            experiment,
        }
    }

    /// Controller or plant.
    pub fn kind(&self) -> FmuKind {
        self.kind
    }

    /// Every variable, in value-reference order.
    pub fn vars(&self) -> &[Variable] {
        &self.vars
    }

    /// The variable with value reference `vr` (O(1)).
    pub fn by_vr(&self, vr: u32) -> Option<&Variable> {
        self.vars.get(vr as usize)
    }

    /// The variable named `name` (O(n); for tests and tools).
    pub fn by_name(&self, name: &str) -> Option<&Variable> {
        self.vars.iter().find(|v| v.name == name)
    }

    /// The enumeration types.
    pub fn enum_types(&self) -> &[EnumType] {
        &self.enum_types
    }

    /// The settings the table was built from.
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// The URDF robot name.
    pub fn model_name(&self) -> &str {
        &self.model_name
    }

    /// Number of joints.
    pub fn n(&self) -> usize {
        self.n
    }

    /// `DefaultExperiment`.
    pub fn default_experiment(&self) -> DefaultExperiment {
        self.experiment
    }

    /// Whether the description declares `providesDirectionalDerivative`.
    pub fn provides_directional_derivative(&self) -> bool {
        match self.kind {
            FmuKind::Controller => self.settings.controller.provides_directional_derivative,
            FmuKind::Plant => self.settings.plant.provides_directional_derivative,
        }
    }

    /// The outputs, in value-reference order.
    pub fn outputs(&self) -> impl Iterator<Item = &Variable> + '_ {
        self.vars.iter().filter(|v| v.causality == Causality::Output)
    }

    /// The inputs, in value-reference order.
    pub fn inputs(&self) -> impl Iterator<Item = &Variable> + '_ {
        self.vars.iter().filter(|v| v.causality == Causality::Input)
    }

    /// What output `output_vr` depends on at a communication point (ModelStructure `<Outputs>`): the
    /// controller's `tau` is direct feedthrough of every input (its torque is computed from the current
    /// inputs by `fmi2GetReal`), its diagnostics (`e_norm`, `V`, `saturated`) likewise; `pi_hat` and
    /// every plant output change only in `fmi2DoStep` (no feedthrough). `None` if `output_vr` is no
    /// output.
    pub fn dependencies(&self, output_vr: u32) -> Option<Dependencies> {
        let v = self.by_vr(output_vr)?;
        if v.causality != Causality::Output {
            return None;
        }
        Some(match v.binding {
            Binding::Tau(_) | Binding::ENorm | Binding::Lyapunov | Binding::Saturated => {
                Dependencies::On(self.inputs().map(|i| i.vr).collect())
            }
            _ => Dependencies::On(Vec::new()),
        })
    }

    /// The initial unknowns (ModelStructure `<InitialUnknowns>`): the outputs whose `initial` is
    /// `calculated` or `approx` (every output here); what each depends on is
    /// [`VariableTable::initial_dependencies`].
    pub fn initial_unknowns(&self) -> impl Iterator<Item = &Variable> + '_ {
        self.outputs().filter(|v| matches!(v.initial, None | Some(Initial::Calculated) | Some(Initial::Approx)))
    }

    /// What initial unknown `vr` depends on at the end of Initialization Mode (ModelStructure
    /// `<InitialUnknowns>`: FMI 2.0.4 §2.2.8, the knowns there are the inputs and the variables with
    /// `initial="exact"`, here the parameters). An omitted `dependencies` attribute means "on every
    /// known", so it is written only where that is true:
    /// - plant: `q[i]` is the measurement of the initial state, `q0[i]` quantized to `counts_per_rev`;
    ///   `qd[i]` is `qd0[i]`; `x_tip[k]` is the forward kinematics of `q0`. None depends on `tau` (the
    ///   arm is not stepped in Initialization Mode), so an importer sees no loop through `tau`;
    /// - controller: `tau`, `e_norm`, `V`, `saturated` on every known ([`Dependencies::All`]: the
    ///   measured and reference inputs and the law's parameters); `pi_hat` on nothing: it reads 0 until
    ///   the first tick activates the adaptive law (the estimate starts there, in `fmi2DoStep`).
    ///
    /// `None` if `vr` is no initial unknown. Checked by perturbation in `fmu/tests/structure.rs`.
    pub fn initial_dependencies(&self, vr: u32) -> Option<Dependencies> {
        let v = self.by_vr(vr)?;
        if !self.initial_unknowns().any(|u| u.vr == vr) {
            return None;
        }
        let on = |pick: &dyn Fn(&Binding) -> bool| {
            Dependencies::On(self.vars.iter().filter(|k| pick(&k.binding)).map(|k| k.vr).collect())
        };
        Some(match v.binding {
            Binding::PlantQ(i) => on(&|b| matches!(b, Binding::Q0(j) if *j == i) || *b == Binding::CountsPerRev),
            Binding::PlantQd(i) => on(&|b| matches!(b, Binding::Qd0(j) if *j == i)),
            Binding::Tip(_) => on(&|b| matches!(b, Binding::Q0(_))),
            Binding::PiHat(_) => Dependencies::On(Vec::new()),
            _ => Dependencies::All,
        })
    }

    /// The GUID: a hash of the table, the model's resource digests and the settings ([`crate::guid`]).
    pub fn guid(&self) -> String {
        crate::guid::of_table(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn enumeration_values_are_one_based() {
        for k in 0..5 {
            assert_eq!(enum_index(enum_value(k), 5), Some(k));
        }
        assert_eq!(enum_index(0, 5), None);
        assert_eq!(enum_index(6, 5), None);
        assert_eq!(enum_index(i32::MIN, 5), None);
    }

    #[test]
    fn pi_hat_maps_the_full_layout_onto_the_configured_one() {
        let n = 3;
        let body = rmc_core::workspace::PARAMS_PER_BODY * n;
        let full = ParamLayout { n, friction: true, armature: true };
        // the full layout maps onto itself
        assert!((0..full.len()).all(|j| pi_hat_index(j, &full) == Some(j)));
        assert_eq!(pi_hat_index(full.len(), &full), None);
        // without friction: body entries stay, friction entries vanish, armatures move down by 2n
        let no_friction = ParamLayout { n, friction: false, armature: true };
        assert_eq!(pi_hat_index(body - 1, &no_friction), Some(body - 1));
        assert_eq!(pi_hat_index(body, &no_friction), None);
        assert_eq!(pi_hat_index(body + 2 * n, &no_friction), Some(body));
        let bodies_only = ParamLayout { n, friction: false, armature: false };
        assert_eq!((0..full.len()).filter(|j| pi_hat_index(*j, &bodies_only).is_some()).count(), body);
    }

    #[test]
    fn placeholders_satisfy_their_constraint_and_bounds() {
        for c in [Constraint::Positive, Constraint::NonNegative, Constraint::Finite, Constraint::Range(1.0, 2.0)] {
            let v = placeholder(c);
            let (lo, hi) = constraint_bounds(c);
            assert!(lo.is_none_or(|lo| v >= lo) && hi.is_none_or(|hi| v <= hi), "{c:?}: {v}");
            let ok = match c {
                Constraint::Positive => v > 0.0,
                Constraint::NonNegative => v >= 0.0,
                Constraint::Finite => v.is_finite(),
                Constraint::Range(lo, hi) => (lo..=hi).contains(&v),
            };
            assert!(ok, "{c:?}: {v}");
        }
    }
}
