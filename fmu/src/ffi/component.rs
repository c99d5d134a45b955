//! The instance behind an `fmi2Component`: logger, state machine, GUID, the variable table and the
//! controller or plant, with the checks every get/set makes from the table (unknown value reference,
//! wrong type, causality, a fixed parameter after initialization, non-finite values) before the
//! instance's own code runs.

use super::refusal::{Answer, Refusal};
use super::types::{Fmi2Status, Fmi2ValueReference};
use crate::controller_instance::{ControllerInstance, ControllerSnapshot};
use crate::logger::{Category, Logger};
use crate::plant_instance::{PlantInstance, PlantParameters, PlantSnapshot, INTEGRATORS};
use crate::settings::{FmuKind, Settings, TrajectorySource};
use crate::snapshot::{self, Kind};
use crate::state_machine::{Function, State};
use crate::variables::{enum_index, Binding, Causality, Start, VarType, Variability, Variable, VariableTable};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Marks a live [`Component`] (checked on every call: a stale or foreign pointer is refused, not used).
pub const COMPONENT_MAGIC: u64 = 0x726d_635f_666d_7532; // "rmc_fmu2"

/// The two kinds of instance.
#[derive(Debug)]
pub enum Model {
    /// The controller FMU.
    Controller(Box<ControllerInstance>),
    /// The plant FMU.
    Plant(Box<PlantInstance>),
}

/// Everything saved in an FMU state besides the instance: the state machine's state.
#[derive(Serialize, Deserialize)]
struct Saved<S> {
    state: State,
    instance: S,
}

/// One instance.
#[derive(Debug)]
pub struct Component {
    /// [`COMPONENT_MAGIC`] while alive.
    pub magic: u64,
    /// The importer's logger.
    pub logger: Logger,
    /// Where the state machine is.
    pub state: State,
    /// The GUID of the FMU (from the resources).
    pub guid: String,
    /// The variables.
    pub table: VariableTable,
    /// Controller or plant.
    pub model: Model,
    /// Whether the warning "a reference input is ignored under a built-in trajectory source" was given
    /// (once per instance, again after `fmi2Reset`).
    pub warned_ignored_reference: bool,
}

/// Whether `b` is one of the controller's reference inputs (`q_ref`, `qd_ref`, `qdd_ref`, `x_ref`,
/// `xd_ref`, `xdd_ref`).
fn is_reference(b: Binding) -> bool {
    matches!(
        b,
        Binding::QRef(_)
            | Binding::QdRef(_)
            | Binding::QddRef(_)
            | Binding::XRef(_)
            | Binding::XdRef(_)
            | Binding::XddRef(_)
    )
}

impl Component {
    /// Builds the instance described by the resources in `resources` and checks `guid` against the one
    /// computed from its variable table.
    pub fn new(logger: Logger, guid: &str, resources: &Path) -> Result<Self, String> {
        let settings = Settings::read(resources).map_err(|e| e.to_string())?;
        settings.verify_resources(resources).map_err(|e| e.to_string())?;
        let (model, table) = VariableTable::from_resources(&settings, resources).map_err(|e| e.to_string())?;
        let own = table.guid();
        if own != guid {
            return Err(format!(
                "GUID mismatch: the importer passed {guid}, the resources in {} describe {own} (an FMU built from other files, or a modelDescription.xml of another FMU)",
                resources.display()
            ));
        }
        let instance = match settings.kind {
            FmuKind::Controller => {
                let gains = settings.load_gains(resources).map_err(|e| e.to_string())?;
                let c = ControllerInstance::new(model, &table, gains, settings.controller.rate_hz)
                    .map_err(|r| r.message)?;
                Model::Controller(Box::new(c))
            }
            FmuKind::Plant => {
                let p = PlantInstance::new(model, table.default_experiment().step_size, plant_start(&table)?)
                    .map_err(|r| r.message)?;
                Model::Plant(Box::new(p))
            }
        };
        Ok(Self {
            magic: COMPONENT_MAGIC,
            logger,
            state: State::Instantiated,
            guid: own,
            table,
            model: instance,
            warned_ignored_reference: false,
        })
    }

    /// Logs `message` in the events category.
    pub fn event(&self, message: &str) {
        self.logger.log_in(Category::Events, Fmi2Status::Ok, message);
    }

    fn variable(&self, vr: Fmi2ValueReference, function: Function) -> Answer<&Variable> {
        variable(&self.table, vr, function)
    }

    fn check_type(var: &Variable, wanted: &str, function: Function) -> Answer {
        let actual = type_name(var.ty);
        let ok = match wanted {
            "Integer" => matches!(var.ty, VarType::Integer | VarType::Enumeration(_)),
            w => w == actual,
        };
        if ok {
            Ok(())
        } else {
            Err(Refusal::error(format!(
                "{}: `{}` (vr {}) is {}, not {}",
                function.name(),
                var.name,
                var.vr,
                with_article(actual),
                with_article(wanted)
            )))
        }
    }

    fn check_settable(state: State, var: &Variable, function: Function) -> Answer {
        match var.causality {
            Causality::Parameter | Causality::Input => {}
            other => {
                return Err(Refusal::error(format!(
                    "{}: `{}` is {} and cannot be set",
                    function.name(),
                    var.name,
                    causality_name(other)
                )))
            }
        }
        let before_init = matches!(state, State::Instantiated | State::InitializationMode);
        if var.causality == Causality::Parameter && var.variability == Variability::Fixed && !before_init {
            return Err(Refusal::error(format!(
                "{}: `{}` is a fixed parameter: it can be set only before fmi2ExitInitializationMode (now {})",
                function.name(),
                var.name,
                state.name()
            )));
        }
        if var.variability == Variability::Constant {
            return Err(Refusal::error(format!("{}: `{}` is a constant", function.name(), var.name)));
        }
        Ok(())
    }

    /// `fmi2GetReal` of one value reference.
    pub fn get_real(&mut self, vr: Fmi2ValueReference) -> Answer<f64> {
        let var = variable(&self.table, vr, Function::GetReal)?;
        Self::check_type(var, "Real", Function::GetReal)?;
        let named = |r: Refusal| Refusal { message: format!("fmi2GetReal: `{}`: {}", var.name, r.message), ..r };
        match &mut self.model {
            Model::Controller(c) => c.get_real(var).map_err(named),
            Model::Plant(p) => p.get_real(var).map_err(named),
        }
    }

    /// `fmi2SetReal` of one value reference.
    pub fn set_real(&mut self, vr: Fmi2ValueReference, value: f64) -> Answer {
        let var = variable(&self.table, vr, Function::SetReal)?;
        Self::check_type(var, "Real", Function::SetReal)?;
        Self::check_settable(self.state, var, Function::SetReal)?;
        if !value.is_finite() {
            let msg = format!("fmi2SetReal: `{}` = {value}: a non-finite value is refused (not taken)", var.name);
            return Err(if var.causality == Causality::Input { Refusal::discard(msg) } else { Refusal::error(msg) });
        }
        if var.min.is_some_and(|m| value < m) || var.max.is_some_and(|m| value > m) {
            return Err(Refusal::error(format!(
                "fmi2SetReal: `{}` = {value} is outside [{}, {}]",
                var.name,
                var.min.map_or("-inf".into(), |m| m.to_string()),
                var.max.map_or("inf".into(), |m| m.to_string())
            )));
        }
        let named = |r: Refusal| Refusal { message: format!("fmi2SetReal: {}", r.message), ..r };
        match &mut self.model {
            Model::Controller(c) => {
                c.set_real(var, value).map_err(named)?;
                let source = c.params().trajectory.source;
                if source != TrajectorySource::External
                    && !self.warned_ignored_reference
                    && self.state == State::StepComplete
                    && is_reference(var.binding)
                    && var.start != Some(Start::Real(value))
                {
                    self.warned_ignored_reference = true;
                    self.logger.log(
                        Fmi2Status::Warning,
                        &format!(
                            "fmi2SetReal: `{}` = {value} is ignored: trajectory.source is `{}`, a built-in reference; set trajectory.source = external before initialization to track the reference inputs (said once per instance)",
                            var.name,
                            source.name()
                        ),
                    );
                }
                Ok(())
            }
            Model::Plant(p) => p.set_real(var, value).map_err(named),
        }
    }

    /// `fmi2GetInteger` of one value reference (Integers and Enumerations).
    pub fn get_integer(&mut self, vr: Fmi2ValueReference) -> Answer<i32> {
        let var = variable(&self.table, vr, Function::GetInteger)?;
        Self::check_type(var, "Integer", Function::GetInteger)?;
        let named = |r: Refusal| Refusal { message: format!("fmi2GetInteger: `{}`: {}", var.name, r.message), ..r };
        match &mut self.model {
            Model::Controller(c) => c.get_integer(var).map_err(named),
            Model::Plant(p) => p.get_integer(var).map_err(named),
        }
    }

    /// `fmi2SetInteger` of one value reference.
    pub fn set_integer(&mut self, vr: Fmi2ValueReference, value: i32) -> Answer {
        let var = variable(&self.table, vr, Function::SetInteger)?;
        Self::check_type(var, "Integer", Function::SetInteger)?;
        Self::check_settable(self.state, var, Function::SetInteger)?;
        if let VarType::Enumeration(t) = var.ty {
            let items = self.table.enum_types().get(t).map_or(0, |t| t.items.len());
            if enum_index(value, items).is_none() {
                return Err(Refusal::error(format!(
                    "fmi2SetInteger: `{}` = {value} is not an item of its enumeration (1..={items})",
                    var.name
                )));
            }
        } else if var.min.is_some_and(|m| (value as f64) < m) || var.max.is_some_and(|m| value as f64 > m) {
            return Err(Refusal::error(format!("fmi2SetInteger: `{}` = {value} is out of its range", var.name)));
        }
        let named = |r: Refusal| Refusal { message: format!("fmi2SetInteger: {}", r.message), ..r };
        match &mut self.model {
            Model::Controller(c) => c.set_integer(var, value).map_err(named),
            Model::Plant(p) => p.set_integer(var, value).map_err(named),
        }
    }

    /// `fmi2GetBoolean` of one value reference.
    pub fn get_boolean(&mut self, vr: Fmi2ValueReference) -> Answer<bool> {
        let var = variable(&self.table, vr, Function::GetBoolean)?;
        Self::check_type(var, "Boolean", Function::GetBoolean)?;
        match &mut self.model {
            Model::Controller(c) => c.get_boolean(var),
            Model::Plant(_) => Err(Refusal::error(format!("`{}`: not a Boolean of the plant", var.name))),
        }
    }

    /// `fmi2SetBoolean` of one value reference.
    pub fn set_boolean(&mut self, vr: Fmi2ValueReference, value: bool) -> Answer {
        let var = variable(&self.table, vr, Function::SetBoolean)?;
        Self::check_type(var, "Boolean", Function::SetBoolean)?;
        Self::check_settable(self.state, var, Function::SetBoolean)?;
        match &mut self.model {
            Model::Controller(c) => c.set_boolean(var, value),
            Model::Plant(_) => Err(Refusal::error(format!("`{}`: not a Boolean of the plant", var.name))),
        }
    }

    /// `fmi2GetString`/`fmi2SetString`: this FMU has no String variable; the answer names what `vr` is.
    pub fn string(&self, vr: Fmi2ValueReference, function: Function) -> Refusal {
        match self.variable(vr, function) {
            Ok(var) => match Self::check_type(var, "String", function) {
                Err(r) => r,
                Ok(()) => Refusal::error(format!("{}: `{}` is not bound", function.name(), var.name)),
            },
            Err(r) => r,
        }
    }

    /// `fmi2SetupExperiment`.
    pub fn setup_experiment(&mut self, t0: f64, stop: Option<f64>) -> Answer {
        match &mut self.model {
            Model::Controller(c) => c.setup_experiment(t0, stop),
            Model::Plant(p) => p.setup_experiment(t0, stop),
        }
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit_initialization(&mut self) -> Answer {
        match &mut self.model {
            Model::Controller(c) => c.exit_initialization(),
            Model::Plant(p) => p.exit_initialization(),
        }
    }

    /// `fmi2DoStep`.
    pub fn do_step(&mut self, t: f64, h: f64) -> Answer {
        match &mut self.model {
            Model::Controller(c) => c.do_step(t, h),
            Model::Plant(p) => p.do_step(t, h),
        }
    }

    /// `fmi2Reset`.
    pub fn reset(&mut self) {
        match &mut self.model {
            Model::Controller(c) => c.reset(),
            Model::Plant(p) => p.reset(),
        }
        self.state = State::Instantiated;
        self.warned_ignored_reference = false;
    }

    /// The FMU's time (s).
    pub fn time(&self) -> f64 {
        match &self.model {
            Model::Controller(c) => c.clock().time(),
            Model::Plant(p) => p.clock().time(),
        }
    }

    /// `fmi2LastSuccessfulTime`.
    pub fn last_successful_time(&self) -> f64 {
        match &self.model {
            Model::Controller(c) => c.clock().time(),
            Model::Plant(p) => p.last_successful_time(),
        }
    }

    /// `fmi2Terminated`: the plant after a discarded step.
    pub fn terminated(&self) -> bool {
        match &self.model {
            Model::Controller(_) => false,
            Model::Plant(p) => p.terminated(),
        }
    }

    /// The FMU state as bytes ([`snapshot`]).
    pub fn save(&self) -> Answer<Vec<u8>> {
        let state = self.state;
        Ok(match &self.model {
            Model::Controller(c) => {
                snapshot::encode(Kind::Controller, &self.guid, &Saved { state, instance: c.snapshot() })?
            }
            Model::Plant(p) => snapshot::encode(Kind::Plant, &self.guid, &Saved { state, instance: p.snapshot() })?,
        })
    }

    /// Checks a blob without restoring it (`fmi2DeSerializeFMUstate`).
    pub fn check_blob(&self, blob: &[u8]) -> Answer {
        match &self.model {
            Model::Controller(_) => {
                snapshot::decode::<Saved<ControllerSnapshot>>(Kind::Controller, &self.guid, blob).map(drop)?
            }
            Model::Plant(_) => snapshot::decode::<Saved<PlantSnapshot>>(Kind::Plant, &self.guid, blob).map(drop)?,
        }
        Ok(())
    }

    /// `fmi2GetDirectionalDerivative` of the controller's Real outputs with respect to its Real inputs
    /// ([`ControllerInstance::directional_derivative`]); the plant provides none.
    pub fn directional_derivative(
        &mut self,
        unknown: &[Fmi2ValueReference],
        known: &[Fmi2ValueReference],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> Answer {
        let f = Function::GetDirectionalDerivative;
        let lookup = |vrs: &[Fmi2ValueReference]| -> Answer<Vec<Variable>> {
            vrs.iter()
                .map(|vr| {
                    let v = self.variable(*vr, f)?;
                    Self::check_type(v, "Real", f)?;
                    Ok(v.clone())
                })
                .collect()
        };
        let (u, k) = (lookup(unknown)?, lookup(known)?);
        let named = |r: Refusal| Refusal { message: format!("{}: {}", f.name(), r.message), ..r };
        match &mut self.model {
            Model::Controller(c) => c
                .directional_derivative(
                    &u.iter().collect::<Vec<_>>(),
                    &k.iter().collect::<Vec<_>>(),
                    dv_known,
                    dv_unknown,
                )
                .map_err(named),
            Model::Plant(_) => Err(Refusal::error(format!(
                "{}: the plant FMU provides no directional derivatives (providesDirectionalDerivative=\"false\")",
                f.name()
            ))),
        }
    }

    /// Restores an FMU state from bytes (checked: magic, version, kind, GUID, length, hash, payload).
    pub fn restore(&mut self, blob: &[u8]) -> Answer {
        let state = match &mut self.model {
            Model::Controller(c) => {
                let s: Saved<ControllerSnapshot> = snapshot::decode(Kind::Controller, &self.guid, blob)?;
                c.restore(s.instance)?;
                s.state
            }
            Model::Plant(p) => {
                let s: Saved<PlantSnapshot> = snapshot::decode(Kind::Plant, &self.guid, blob)?;
                p.restore(s.instance)?;
                s.state
            }
        };
        self.state = state;
        Ok(())
    }
}

/// The variable with value reference `vr`, or an error naming it.
fn variable(table: &VariableTable, vr: Fmi2ValueReference, function: Function) -> Answer<&Variable> {
    table.by_vr(vr).ok_or_else(|| {
        Refusal::error(format!(
            "{}: unknown value reference {vr} ({})",
            function.name(),
            match table.vars().len() {
                0 => "this FMU has no variables".to_string(),
                len => format!("this FMU has 0 to {}", len - 1),
            }
        ))
    })
}

/// `a Real`, `an Integer`, `an Enumeration`: the type name with its indefinite article.
fn with_article(type_name: &str) -> String {
    let vowel = type_name.starts_with(['A', 'E', 'I', 'O', 'U']);
    format!("{} {type_name}", if vowel { "an" } else { "a" })
}

fn type_name(t: VarType) -> &'static str {
    match t {
        VarType::Real => "Real",
        VarType::Integer => "Integer",
        VarType::Boolean => "Boolean",
        VarType::Enumeration(_) => "Enumeration",
        VarType::String => "String",
    }
}

fn causality_name(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "a parameter",
        Causality::CalculatedParameter => "a calculated parameter",
        Causality::Input => "an input",
        Causality::Output => "an output",
        Causality::Local => "a local variable",
        Causality::Independent => "the independent variable",
    }
}

/// The plant's parameters from the table's start values.
fn plant_start(table: &VariableTable) -> Result<PlantParameters, String> {
    let n = table.n();
    let mut p = PlantParameters {
        q0: vec![0.0; n],
        qd0: vec![0.0; n],
        payload: 0.0,
        friction: 1.0,
        counts_per_rev: 0,
        integrator: INTEGRATORS[0],
        substeps: 1,
        limit_margin: crate::plant_instance::LIMIT_MARGIN,
        velocity_factor: crate::plant_instance::VELOCITY_FACTOR,
    };
    for v in table.vars() {
        match (&v.binding, &v.start) {
            (Binding::Q0(i), Some(Start::Real(x))) => p.q0[*i] = *x,
            (Binding::Qd0(i), Some(Start::Real(x))) => p.qd0[*i] = *x,
            (Binding::Payload, Some(Start::Real(x))) => p.payload = *x,
            (Binding::Friction, Some(Start::Real(x))) => p.friction = *x,
            (Binding::CountsPerRev, Some(Start::Integer(i))) => p.counts_per_rev = *i,
            (Binding::Substeps, Some(Start::Integer(i))) => p.substeps = *i,
            (Binding::LimitMargin, Some(Start::Real(x))) => p.limit_margin = *x,
            (Binding::VelocityFactor, Some(Start::Real(x))) => p.velocity_factor = *x,
            (Binding::Integrator, Some(Start::Integer(i))) => {
                p.integrator = enum_index(*i, INTEGRATORS.len())
                    .map(|k| INTEGRATORS[k])
                    .ok_or_else(|| format!("{}: start {i} is not an item", v.name))?
            }
            _ => {}
        }
    }
    Ok(p)
}
