//! Building a [`VariableTable`]: consecutive value references, shared enumeration types, the
//! declarations of a law's parameter specs (`<table>.<key>[i]`) with their start values found by
//! configuring every law once ([`law_starts`]), and the per-joint types and units (revolute: rad, N.m;
//! prismatic: m, N).

use super::*;

/// A binding constructor of one index (`Binding::Q`).
pub(crate) type IndexBinding = fn(usize) -> Binding;

/// Collects variables with consecutive value references and deduplicated enumeration types.
#[derive(Debug, Default)]
pub(crate) struct TableBuilder {
    pub(crate) vars: Vec<Variable>,
    pub(crate) enum_types: Vec<EnumType>,
}

/// The parts of a variable besides its name and value reference.
pub(crate) struct Decl {
    pub ty: VarType,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    pub start: Option<Start>,
    pub declared_type: Option<&'static str>,
    pub unit: Option<String>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub description: String,
    pub binding: Binding,
}

impl Decl {
    /// A fixed parameter (`initial="exact"`) with a start.
    pub fn parameter(ty: VarType, start: Start, description: impl Into<String>, binding: Binding) -> Self {
        Self {
            ty,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            initial: Some(Initial::Exact),
            start: Some(start),
            declared_type: None,
            unit: None,
            min: None,
            max: None,
            description: description.into(),
            binding,
        }
    }

    /// A continuous Real input with a start.
    pub fn input(start: f64, declared_type: Option<&'static str>, description: String, binding: Binding) -> Self {
        Self {
            ty: VarType::Real,
            causality: Causality::Input,
            variability: Variability::Continuous,
            initial: None,
            start: Some(Start::Real(start)),
            declared_type,
            unit: None,
            min: None,
            max: None,
            description,
            binding,
        }
    }

    /// A calculated output (no start).
    pub fn output(ty: VarType, variability: Variability, description: String, binding: Binding) -> Self {
        Self {
            ty,
            causality: Causality::Output,
            variability,
            initial: Some(Initial::Calculated),
            start: None,
            declared_type: None,
            unit: None,
            min: None,
            max: None,
            description,
            binding,
        }
    }

    /// With a declared Real type.
    pub fn typed(mut self, t: &'static str) -> Self {
        self.declared_type = Some(t);
        self
    }

    /// With a unit (none for `1`).
    pub fn unit(mut self, u: &str) -> Self {
        self.unit = (u != "1" && !u.is_empty()).then(|| u.to_string());
        self
    }

    /// With bounds.
    pub fn bounds(mut self, min: Option<f64>, max: Option<f64>) -> Self {
        self.min = min;
        self.max = max;
        self
    }
}

impl TableBuilder {
    /// Appends a variable; its value reference is its index.
    pub fn push(&mut self, name: impl Into<String>, d: Decl) {
        let vr = self.vars.len() as u32;
        self.vars.push(Variable {
            name: name.into(),
            vr,
            ty: d.ty,
            causality: d.causality,
            variability: d.variability,
            initial: d.initial,
            start: d.start,
            declared_type: d.declared_type,
            unit: d.unit,
            min: d.min,
            max: d.max,
            description: d.description,
            binding: d.binding,
        });
    }

    /// The index of the enumeration type with these items, added under `name` if new (types with the same
    /// items are shared, so `pid.anti_windup` and `pid_cascade.anti_windup` have one type).
    pub fn enum_type(&mut self, name: &str, items: &[&'static str], description: &str) -> Result<usize> {
        if let Some(k) = self.enum_types.iter().position(|t| t.items == items) {
            return Ok(k);
        }
        if self.enum_types.iter().any(|t| t.name == name) {
            return Err(FmuError::Describe { message: format!("two enumeration types named `{name}`") });
        }
        self.enum_types.push(EnumType {
            name: name.to_string(),
            items: items.to_vec(),
            description: description.to_string(),
        });
        Ok(self.enum_types.len() - 1)
    }
}

/// The per-joint Real types of joint `i`: (position, velocity, acceleration, effort).
pub(crate) fn joint_types(model: &Model, i: usize) -> [&'static str; 4] {
    match model.joint(i).kind() {
        JointKind::Revolute => ["Angle", "AngularVelocity", "AngularAcceleration", "Torque"],
        JointKind::Prismatic => ["Length", "Velocity", "Acceleration", "Force"],
    }
}

/// The unit of a per-joint gain for joint `i`: as declared for a revolute joint; for a prismatic joint
/// `N.m` reads `N` and `rad` reads `m` (the joint coordinate), except in `omega_n` (a frequency).
pub(crate) fn joint_unit(model: &Model, i: usize, spec: &ParamSpec) -> String {
    if model.joint(i).kind() == JointKind::Revolute || spec.key == "omega_n" {
        return spec.unit.to_string();
    }
    spec.unit.replace("N.m", "N").replace("rad", "m")
}

/// `min`/`max` of a spec's constraint (`> 0` has no inclusive bound but 0 is refused at run time).
pub(crate) fn constraint_bounds(c: Constraint) -> (Option<f64>, Option<f64>) {
    match c {
        Constraint::Positive | Constraint::NonNegative => (Some(0.0), None),
        Constraint::Finite => (None, None),
        Constraint::Range(lo, hi) => (Some(lo), Some(hi)),
    }
}

/// A placeholder start within the constraint, for a parameter no law read.
pub(crate) fn placeholder(c: Constraint) -> f64 {
    match c {
        Constraint::Positive => 1.0,
        Constraint::NonNegative | Constraint::Finite => 0.0,
        Constraint::Range(lo, _) => lo,
    }
}

/// Declares the parameters of one spec table (`law.params()` or the common table) under `prefix`, with
/// start values `values` (key → the value in use, per joint or one) and `binding` per entry.
pub(crate) fn push_specs(
    b: &mut TableBuilder,
    model: &Model,
    prefix: &str,
    specs: &'static [ParamSpec],
    values: &BTreeMap<&'static str, Vec<f64>>,
    note: &str,
    binding: impl Fn(&'static str, Option<usize>) -> Binding,
) -> Result<()> {
    let n = model.nv();
    for spec in specs {
        let resolved = values.get(spec.key);
        let entries: Vec<Option<usize>> = match spec.shape {
            Shape::PerJoint => (0..n).map(Some).collect(),
            Shape::Scalar => vec![None],
        };
        for index in entries {
            let (name, unit) = match index {
                Some(i) => (format!("{prefix}.{}[{}]", spec.key, i + 1), joint_unit(model, i, spec)),
                None => (format!("{prefix}.{}", spec.key), spec.unit.to_string()),
            };
            let value = resolved.and_then(|v| v.get(index.unwrap_or(0)).copied());
            let mut description = spec.description.to_string();
            description.push_str(if value.is_none() && note == DERIVED_NOTE { PLACEHOLDER_NOTE } else { note });
            let v = value.unwrap_or_else(|| placeholder(spec.constraint));
            if !v.is_finite() {
                return Err(FmuError::Describe { message: format!("{name}: non-finite default {v}") });
            }
            let bind = binding(spec.key, index);
            let decl = match spec.kind {
                Kind::Real => {
                    let (lo, hi) = constraint_bounds(spec.constraint);
                    Decl::parameter(VarType::Real, Start::Real(v), description, bind).unit(&unit).bounds(lo, hi)
                }
                Kind::Bool => Decl::parameter(VarType::Boolean, Start::Boolean(v != 0.0), description, bind),
                Kind::Integer => {
                    let (lo, hi) = constraint_bounds(spec.constraint);
                    Decl::parameter(VarType::Integer, Start::Integer(v as i32), description, bind).bounds(lo, hi)
                }
                Kind::Choice(items) => {
                    let ty = b.enum_type(&format!("rmc.{}", spec.key), items, spec.description)?;
                    Decl::parameter(VarType::Enumeration(ty), Start::Integer(enum_value(v as usize)), description, bind)
                }
            };
            b.push(name, decl);
        }
    }
    Ok(())
}

/// Gains note appended to every gain's description.
pub(crate) const DERIVED_NOTE: &str =
    " [start: the value in use for this arm with the generation-time settings; left at its start the value is derived again from the current parameters]";

/// Note of a parameter the law did not read with the generation-time settings.
pub(crate) const PLACEHOLDER_NOTE: &str =
    " [not read with the generation-time settings: the start is a placeholder within the allowed range; left at its start the value is derived from the current parameters]";

/// The values in use of a configured controller's law and common tables.
pub(crate) fn resolved_values(set: &rmc_core::control::params::ParamSet) -> BTreeMap<&'static str, Vec<f64>> {
    set.resolved().filter_map(|(s, v)| v.map(|v| (s.key, v.to_vec()))).collect()
}

/// The table and common values in use for every law (`None` for a law that cannot be configured on this
/// arm, with the reason).
pub(crate) type LawStarts = Vec<(LawKind, std::result::Result<BTreeMap<&'static str, Vec<f64>>, String>)>;

/// Whether the gains file is why `setup` (which failed) cannot be configured: it has the law's table, or
/// the law configures without the file. A law that cannot run on this arm whatever the gains is left out
/// of the FMU's working laws (its gains get placeholders and say why); a gains file that breaks a law is
/// an error, whichever law is the default, since the FMU carries every law.
fn blames_gains(model: &Model, setup: &ControllerSetup, gains: &GainsFile) -> bool {
    gains.table_names().any(|t| t == setup.law.table())
        || ControllerSetup { gains: None, ..setup.clone() }.build(model, None).is_ok()
}

/// Configures every law with the settings' rate, gains, model error and payload estimate; returns the
/// law tables' values in use and the common table's for `settings`' law. An error of the default law, or
/// of any law the gains file breaks ([`blames_gains`]), is returned (it names the key).
pub(crate) fn law_starts(
    model: &Model,
    settings: &Settings,
    gains: Option<&GainsFile>,
) -> Result<(LawStarts, BTreeMap<&'static str, Vec<f64>>)> {
    let default_law = settings.law()?;
    let mut laws = Vec::new();
    let mut common = None;
    for &law in LawKind::ALL {
        let setup = ControllerSetup {
            law,
            rate_hz: settings.controller.rate_hz,
            gains: gains.cloned(),
            model_error: settings.controller.model_error,
            payload_estimate: settings.controller.payload_estimate,
        };
        match setup.build(model, None) {
            Ok(c) => {
                if law == default_law {
                    common = Some(resolved_values(c.common_params()));
                }
                laws.push((law, Ok(resolved_values(c.params()))));
            }
            Err(e) if law == default_law || gains.is_some_and(|g| blames_gains(model, &setup, g)) => {
                return Err(e.into())
            }
            Err(e) => laws.push((law, Err(e.to_string()))),
        }
    }
    let common = common.ok_or_else(|| FmuError::Describe { message: "default law not configured".into() })?;
    Ok((laws, common))
}

/// The default run and the tip's world position at `q`.
pub(crate) fn tip_position(model: &Model, q: &[f64]) -> Result<[f64; 3]> {
    let mut ws = Workspace::new(model);
    forward_kinematics(model, &mut ws, q)?;
    let p = frame_placement(model, &ws, model.tip_frame()).translation;
    Ok([p.x, p.y, p.z])
}

/// The default run of the model.
pub(crate) fn default_run(model: &Model) -> Result<DefaultRun> {
    Ok(DefaultRun::from_model(model)?)
}

/// `COMMON_PARAMS` under `common.`.
pub(crate) fn push_common(
    b: &mut TableBuilder,
    model: &Model,
    values: &BTreeMap<&'static str, Vec<f64>>,
) -> Result<()> {
    push_specs(b, model, COMMON_TABLE, COMMON_PARAMS, values, DERIVED_NOTE, |key, index| Binding::Common { key, index })
}

/// The source names, for the `trajectory.source` enumeration.
pub(crate) fn source_names() -> Vec<&'static str> {
    TrajectorySource::ALL.iter().map(|s| s.name()).collect()
}
