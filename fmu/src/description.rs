//! `modelDescription.xml` (FMI 2.0 §2.2, co-simulation §4.3.1) generated from the
//! [`VariableTable`] with quick-xml's writer, in the schema's element order:
//!
//! `fmiModelDescription` > `CoSimulation`, `UnitDefinitions`, `TypeDefinitions`, `LogCategories`,
//! `DefaultExperiment`, `ModelVariables`, `ModelStructure` (`Outputs`, `InitialUnknowns`).
//!
//! The output is deterministic (no `generationDateAndTime`; units and types in a fixed order; reals
//! written in Rust's shortest round-trip form, `0.001`, `1.7976931348623157e308`), so the committed
//! descriptions under `modelDescription/` can be compared byte for byte.

pub mod units;

use crate::error::{FmuError, Result};
use crate::settings::FmuKind;
use crate::variables::{
    Causality, Dependencies, Initial, Start, VarType, Variability, Variable, VariableTable, REAL_TYPES,
};
use quick_xml::events::{BytesDecl, Event};
use quick_xml::Writer;
use std::collections::{BTreeMap, BTreeSet};
use std::io;

/// The log categories of every rmc FMU (`fmi2SetDebugLogging` names), with descriptions.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    ("logEvents", "lifecycle: instantiation, initialization, reset, state save and restore"),
    ("logStatusWarning", "calls that returned fmi2Warning"),
    ("logStatusDiscard", "calls that returned fmi2Discard (a non-finite input, a plant state leaving its limits)"),
    ("logStatusError", "calls that returned fmi2Error (illegal call sequence, unknown value reference, bad value)"),
    ("logStatusFatal", "calls that returned fmi2Fatal"),
    ("logAll", "every call"),
];

type Attrs = Vec<(&'static str, String)>;

fn real(x: f64) -> Result<String> {
    if !x.is_finite() {
        return Err(FmuError::Xml { message: format!("non-finite number {x} in the description") });
    }
    Ok(format!("{x:?}"))
}

fn flag(b: bool) -> String {
    if b { "true" } else { "false" }.to_string()
}

fn io_err(e: io::Error) -> FmuError {
    FmuError::Xml { message: e.to_string() }
}

fn empty(w: &mut Writer<Vec<u8>>, name: &str, attrs: &Attrs) -> io::Result<()> {
    w.create_element(name).with_attributes(attrs.iter().map(|(k, v)| (*k, v.as_str()))).write_empty()?;
    Ok(())
}

/// `modelDescription.xml` of `table` as UTF-8 text, with its GUID ([`VariableTable::guid`]).
pub fn model_description(table: &VariableTable) -> Result<String> {
    let guid = table.guid();
    let units = used_units(table)?;
    let types = used_real_types(table);
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None))).map_err(io_err)?;
    let root = root_attributes(table, &guid);
    let vars = variables(table)?;
    let structure = model_structure(table);
    let experiment = table.default_experiment();
    let experiment: Attrs = vec![
        ("startTime", real(experiment.start_time)?),
        ("stopTime", real(experiment.stop_time)?),
        ("stepSize", real(experiment.step_size)?),
    ];
    let mut unit_elems = Vec::new();
    for (name, (base, display)) in &units {
        let mut b: Attrs = Vec::new();
        for (k, e) in units::BASE_NAMES.iter().zip(base.exponents) {
            if e != 0 {
                b.push((k, e.to_string()));
            }
        }
        if base.factor != 1.0 {
            b.push(("factor", real(base.factor)?));
        }
        let d = match display {
            Some((dn, f)) => Some(vec![("name", dn.to_string()), ("factor", real(*f)?)]),
            None => None,
        };
        unit_elems.push((name.clone(), b, d));
    }
    w.create_element("fmiModelDescription")
        .with_attributes(root.iter().map(|(k, v)| (*k, v.as_str())))
        .write_inner_content(|w| {
            empty(w, "CoSimulation", &co_simulation(table))?;
            w.create_element("UnitDefinitions").write_inner_content(|w| {
                for (name, base, display) in &unit_elems {
                    w.create_element("Unit").with_attribute(("name", name.as_str())).write_inner_content(|w| {
                        empty(w, "BaseUnit", base)?;
                        if let Some(d) = display {
                            empty(w, "DisplayUnit", d)?;
                        }
                        Ok(())
                    })?;
                }
                Ok(())
            })?;
            w.create_element("TypeDefinitions").write_inner_content(|w| {
                for t in &types {
                    let mut a: Attrs = vec![("quantity", t.quantity.to_string()), ("unit", t.unit.to_string())];
                    if let Some((d, _)) = t.display {
                        a.push(("displayUnit", d.to_string()));
                    }
                    w.create_element("SimpleType")
                        .with_attribute(("name", t.name))
                        .write_inner_content(|w| empty(w, "Real", &a))?;
                }
                for e in table.enum_types() {
                    w.create_element("SimpleType")
                        .with_attribute(("name", e.name.as_str()))
                        .with_attribute(("description", e.description.as_str()))
                        .write_inner_content(|w| {
                            w.create_element("Enumeration").write_inner_content(|w| {
                                for (k, item) in e.items.iter().enumerate() {
                                    let a: Attrs = vec![("name", item.to_string()), ("value", (k + 1).to_string())];
                                    empty(w, "Item", &a)?;
                                }
                                Ok(())
                            })?;
                            Ok(())
                        })?;
                }
                Ok(())
            })?;
            w.create_element("LogCategories").write_inner_content(|w| {
                for (name, description) in LOG_CATEGORIES {
                    let a: Attrs = vec![("name", name.to_string()), ("description", description.to_string())];
                    empty(w, "Category", &a)?;
                }
                Ok(())
            })?;
            empty(w, "DefaultExperiment", &experiment)?;
            w.create_element("ModelVariables").write_inner_content(|w| {
                for (index, (sv, (ty, attrs))) in vars.iter().enumerate() {
                    w.write_event(Event::Comment(quick_xml::events::BytesText::new(&format!(
                        " index {} ",
                        index + 1
                    ))))?;
                    w.create_element("ScalarVariable")
                        .with_attributes(sv.iter().map(|(k, v)| (*k, v.as_str())))
                        .write_inner_content(|w| empty(w, ty, attrs))?;
                }
                Ok(())
            })?;
            w.create_element("ModelStructure").write_inner_content(|w| {
                for (tag, unknowns) in [("Outputs", &structure.0), ("InitialUnknowns", &structure.1)] {
                    if unknowns.is_empty() {
                        continue;
                    }
                    w.create_element(tag).write_inner_content(|w| {
                        for a in unknowns {
                            empty(w, "Unknown", a)?;
                        }
                        Ok(())
                    })?;
                }
                Ok(())
            })?;
            Ok(())
        })
        .map_err(io_err)?;
    let mut text = String::from_utf8(w.into_inner()).map_err(|e| FmuError::Xml { message: e.to_string() })?;
    text.push('\n');
    Ok(text)
}

fn root_attributes(table: &VariableTable, guid: &str) -> Attrs {
    let s = table.settings();
    let description = match table.kind() {
        FmuKind::Controller => format!(
            "rmc controller for the arm `{}` ({} joints): every rmc control law (parameter `controller`, default {}) at T_c, tau direct feedthrough of the measured state and the reference",
            table.model_name(),
            table.n(),
            s.controller.law
        ),
        FmuKind::Plant => format!(
            "rmc plant: the rigid-body (or elastic-joint) arm `{}` ({} joints), tau in, joint state and tip position out",
            table.model_name(),
            table.n()
        ),
    };
    vec![
        ("fmiVersion", "2.0".to_string()),
        ("modelName", format!("{}_{}", table.kind().model_identifier(), table.model_name())),
        ("guid", guid.to_string()),
        ("description", description),
        ("generationTool", s.generation_tool.clone()),
        ("variableNamingConvention", "structured".to_string()),
        ("numberOfEventIndicators", "0".to_string()),
    ]
}

fn co_simulation(table: &VariableTable) -> Attrs {
    vec![
        ("modelIdentifier", table.kind().model_identifier().to_string()),
        ("needsExecutionTool", flag(false)),
        ("canHandleVariableCommunicationStepSize", flag(true)),
        ("canInterpolateInputs", flag(false)),
        ("maxOutputDerivativeOrder", "0".to_string()),
        ("canRunAsynchronuously", flag(false)),
        ("canBeInstantiatedOnlyOncePerProcess", flag(false)),
        ("canNotUseMemoryManagementFunctions", flag(true)),
        ("canGetAndSetFMUstate", flag(true)),
        ("canSerializeFMUstate", flag(true)),
        ("providesDirectionalDerivative", flag(table.provides_directional_derivative())),
    ]
}

/// Every unit the variables and their types use, with its base units and display unit, sorted by name.
type UnitTable = BTreeMap<String, (units::BaseUnit, Option<(&'static str, f64)>)>;

fn used_units(table: &VariableTable) -> Result<UnitTable> {
    let mut out = UnitTable::new();
    let types = used_real_types(table);
    for t in &types {
        out.insert(t.unit.to_string(), (units::parse(t.unit)?, t.display));
    }
    for v in table.vars() {
        if let Some(u) = &v.unit {
            if !out.contains_key(u) {
                out.insert(u.clone(), (units::parse(u)?, None));
            }
        }
    }
    Ok(out)
}

fn used_real_types(table: &VariableTable) -> Vec<crate::variables::RealType> {
    let used: BTreeSet<&str> = table.vars().iter().filter_map(|v| v.declared_type).collect();
    REAL_TYPES.iter().filter(|t| used.contains(t.name)).copied().collect()
}

fn causality(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
        Causality::Independent => "independent",
    }
}

fn variability(v: Variability) -> &'static str {
    match v {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

fn initial(i: Initial) -> &'static str {
    match i {
        Initial::Exact => "exact",
        Initial::Approx => "approx",
        Initial::Calculated => "calculated",
    }
}

/// Per variable: the `ScalarVariable` attributes, the type element's name and attributes.
fn variables(table: &VariableTable) -> Result<Vec<(Attrs, (&'static str, Attrs))>> {
    table.vars().iter().map(|v| Ok((scalar_variable(v), type_element(table, v)?))).collect()
}

fn scalar_variable(v: &Variable) -> Attrs {
    let mut a: Attrs = vec![
        ("name", v.name.clone()),
        ("valueReference", v.vr.to_string()),
        ("description", v.description.clone()),
        ("causality", causality(v.causality).to_string()),
        ("variability", variability(v.variability).to_string()),
    ];
    if let Some(i) = v.initial {
        a.push(("initial", initial(i).to_string()));
    }
    a
}

fn type_element(table: &VariableTable, v: &Variable) -> Result<(&'static str, Attrs)> {
    let mut a: Attrs = Vec::new();
    let name = match v.ty {
        VarType::Real => {
            if let Some(t) = v.declared_type {
                a.push(("declaredType", t.to_string()));
            }
            if let Some(u) = &v.unit {
                a.push(("unit", u.clone()));
            }
            "Real"
        }
        VarType::Integer => "Integer",
        VarType::Boolean => "Boolean",
        VarType::Enumeration(k) => {
            let t = table
                .enum_types()
                .get(k)
                .ok_or_else(|| FmuError::Xml { message: format!("{}: enumeration type {k} not declared", v.name) })?;
            a.push(("declaredType", t.name.clone()));
            "Enumeration"
        }
        VarType::String => "String",
    };
    let bound = |x: f64| if v.ty == VarType::Real { real(x) } else { Ok(format!("{}", x as i64)) };
    if let Some(m) = v.min {
        a.push(("min", bound(m)?));
    }
    if let Some(m) = v.max {
        a.push(("max", bound(m)?));
    }
    match &v.start {
        None => {}
        Some(Start::Real(x)) => a.push(("start", real(*x)?)),
        Some(Start::Integer(i)) => a.push(("start", i.to_string())),
        Some(Start::Boolean(b)) => a.push(("start", flag(*b))),
        Some(Start::String(s)) => a.push(("start", s.clone())),
    }
    Ok((name, a))
}

/// `<Outputs>` and `<InitialUnknowns>` entries (1-based indices into ModelVariables).
fn model_structure(table: &VariableTable) -> (Vec<Attrs>, Vec<Attrs>) {
    let index = |vr: u32| (vr + 1).to_string();
    let unknown = |v: &Variable, deps: Option<Dependencies>| {
        let mut a: Attrs = vec![("index", index(v.vr))];
        match deps {
            Some(Dependencies::On(deps)) => {
                a.push(("dependencies", deps.iter().map(|d| index(*d)).collect::<Vec<_>>().join(" ")));
                a.push(("dependenciesKind", vec!["dependent"; deps.len()].join(" ")));
            }
            Some(Dependencies::All) | None => {}
        }
        a
    };
    let outputs = table.outputs().map(|v| unknown(v, table.dependencies(v.vr))).collect();
    let initial = table.initial_unknowns().map(|v| unknown(v, table.initial_dependencies(v.vr))).collect();
    (outputs, initial)
}
