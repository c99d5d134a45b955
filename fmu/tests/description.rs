//! The description side of the FMUs for the bundled Panda: the committed `modelDescription/` files equal
//! a regeneration byte for byte, and properties of the variable table (unique value references, the
//! structured name grammar, legal causality/variability/initial combinations, enumeration starts within
//! their items, honest ModelStructure, a GUID that follows the arm and the gains and nothing else), the
//! settings file and the archive.
//!
//! Regenerate the committed descriptions with `RMC_BLESS=1 cargo test -p rmc-fmu --test description`
//! (or `rmc fmu controller|plant --urdf core/robots/panda.urdf --lock panda_finger_joint1=0 --lock
//! panda_finger_joint2=0 --describe modelDescription`).

use rmc_core::control::params::{GainsFile, ParamSet};
use rmc_core::control::setup::ControllerSetup;
use rmc_core::control::LawKind;
use rmc_core::trajectory::DefaultRun;
use rmc_core::{LoadOptions, Model};
use rmc_fmu::description::{model_description, units};
use rmc_fmu::package::{entries, find_library, read_library, write_fmu, Library, Resource, BUILD_COMMAND};
use rmc_fmu::settings::{FmuKind, Lock, Settings, TrajectorySource};
use rmc_fmu::variables::{
    enum_index, Binding, Causality, Dependencies, Initial, Start, VarType, Variability, VariableTable, REAL_TYPES,
};
use std::collections::HashSet;
use std::path::{Path, PathBuf};

const PANDA: &str = rmc_core::robots::PANDA_URDF;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap().to_path_buf()
}

/// The settings `rmc fmu <kind> --urdf core/robots/panda.urdf --lock panda_finger_joint1=0 --lock
/// panda_finger_joint2=0` writes.
fn panda_settings(kind: FmuKind, urdf: &str) -> Settings {
    let mut s = Settings::new(kind, "panda.urdf", urdf.as_bytes());
    s.arm.locks = vec![
        Lock { joint: "panda_finger_joint1".into(), value: 0.0 },
        Lock { joint: "panda_finger_joint2".into(), value: 0.0 },
    ];
    s
}

fn load(urdf: &str) -> Model {
    let opts = LoadOptions::default().lock("panda_finger_joint1", 0.0).lock("panda_finger_joint2", 0.0);
    Model::from_urdf_str(urdf, &opts).unwrap()
}

/// The table as the runtime builds it: resources written to a directory and read back.
fn from_resources(settings: &Settings, files: &[(&str, &[u8])]) -> VariableTable {
    let dir = tempfile::tempdir().unwrap();
    for (name, bytes) in files {
        std::fs::write(dir.path().join(name), bytes).unwrap();
    }
    std::fs::write(dir.path().join("settings.toml"), settings.to_toml().unwrap()).unwrap();
    let read = Settings::read(dir.path()).unwrap();
    assert_eq!(&read, settings, "settings survive the TOML round trip");
    read.verify_resources(dir.path()).unwrap();
    VariableTable::from_resources(&read, dir.path()).unwrap().1
}

fn panda_tables() -> [VariableTable; 2] {
    [FmuKind::Controller, FmuKind::Plant]
        .map(|k| from_resources(&panda_settings(k, PANDA), &[("panda.urdf", PANDA.as_bytes())]))
}

#[test]
fn committed_descriptions_equal_a_regeneration() {
    let bless = std::env::var_os("RMC_BLESS").is_some();
    for table in panda_tables() {
        let id = table.kind().model_identifier();
        let path = root().join("modelDescription").join(format!("{id}.xml"));
        let xml = model_description(&table).unwrap();
        if bless {
            std::fs::write(&path, &xml).unwrap();
            continue;
        }
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            committed == xml,
            "{} differs from the regenerated description (first difference at line {}); regenerate with \
             `RMC_BLESS=1 cargo test -p rmc-fmu --test description` and commit it",
            path.display(),
            committed.lines().zip(xml.lines()).position(|(a, b)| a != b).map_or(0, |l| l + 1)
        );
    }
}

#[test]
fn generation_is_deterministic_and_matches_the_direct_model() {
    // the runtime's route (files in resources/) and a model built in memory give the same table
    let s = panda_settings(FmuKind::Controller, PANDA);
    let direct = VariableTable::controller(&load(PANDA), &s, None).unwrap();
    let [c, _] = panda_tables();
    assert_eq!(direct.guid(), c.guid());
    assert_eq!(model_description(&direct).unwrap(), model_description(&c).unwrap());
}

#[test]
fn value_references_are_the_indices_and_names_are_unique() {
    for t in panda_tables() {
        let mut names = HashSet::new();
        for (i, v) in t.vars().iter().enumerate() {
            assert_eq!(v.vr as usize, i, "{}", v.name);
            assert_eq!(t.by_vr(v.vr).map(|x| &x.name), Some(&v.name));
            assert!(names.insert(v.name.clone()), "duplicate name {}", v.name);
            assert!(!v.description.is_empty(), "{} has no description", v.name);
        }
        assert!(t.by_vr(t.vars().len() as u32).is_none());
    }
}

/// FMI 2.0 §2.2.9 structured names, the subset rmc uses: `bname ('[' int (',' int)* ']')? ('.' ...)*`
/// with `bname = nondigit (nondigit | digit)*`; indices start at 1.
fn structured(name: &str) -> bool {
    name.split('.').all(|part| {
        let (base, index) = match part.split_once('[') {
            Some((b, rest)) => (b, Some(rest)),
            None => (part, None),
        };
        let mut chars = base.chars();
        let first_ok = chars.next().is_some_and(|c| c == '_' || c.is_ascii_alphabetic());
        let rest_ok = chars.all(|c| c == '_' || c.is_ascii_alphanumeric());
        let index_ok = index.is_none_or(|r| {
            r.strip_suffix(']').is_some_and(|ints| {
                ints.split(',').all(|d| !d.is_empty() && d.bytes().all(|b| b.is_ascii_digit()) && !d.starts_with('0'))
            })
        });
        first_ok && rest_ok && index_ok
    })
}

#[test]
fn names_follow_the_structured_grammar() {
    assert!(structured("computed_torque.Kp[3]") && structured("q[1]") && structured("trajectory.source"));
    assert!(!structured("q[0]") && !structured("1q") && !structured("q[]") && !structured("pd-gravity.Kp"));
    for t in panda_tables() {
        for v in t.vars() {
            assert!(structured(&v.name), "{} is not a structured name", v.name);
        }
    }
}

#[test]
fn causality_variability_initial_and_starts_are_legal() {
    // FMI 2.0 §2.2.7, the table of allowed combinations, and the start rules (start required for
    // initial exact/approx and inputs, forbidden for calculated)
    for t in panda_tables() {
        for v in t.vars() {
            let ok = match (v.causality, v.variability) {
                (Causality::Parameter, Variability::Fixed | Variability::Tunable) => v.initial == Some(Initial::Exact),
                (Causality::Input, Variability::Discrete | Variability::Continuous) => v.initial.is_none(),
                (Causality::Output, Variability::Discrete | Variability::Continuous) => {
                    matches!(v.initial, None | Some(Initial::Calculated | Initial::Exact | Initial::Approx))
                }
                _ => false,
            };
            assert!(ok, "{}: {:?} {:?} {:?}", v.name, v.causality, v.variability, v.initial);
            let needs_start =
                v.causality == Causality::Input || matches!(v.initial, Some(Initial::Exact | Initial::Approx));
            assert_eq!(v.start.is_some(), needs_start, "{} start", v.name);
            if v.ty != VarType::Real {
                assert_ne!(v.variability, Variability::Continuous, "{} is not Real", v.name);
            }
            let start_type_ok = match (&v.start, v.ty) {
                (None, _) => true,
                (Some(Start::Real(x)), VarType::Real) => x.is_finite(),
                (Some(Start::Integer(_)), VarType::Integer | VarType::Enumeration(_)) => true,
                (Some(Start::Boolean(_)), VarType::Boolean) => true,
                _ => false,
            };
            assert!(start_type_ok, "{}: start {:?} for {:?}", v.name, v.start, v.ty);
            if let (Some(Start::Real(x)), Some(lo)) = (&v.start, v.min) {
                assert!(*x >= lo, "{} start {x} below min {lo}", v.name);
            }
            if let (Some(Start::Real(x)), Some(hi)) = (&v.start, v.max) {
                assert!(*x <= hi, "{} start {x} above max {hi}", v.name);
            }
        }
    }
}

#[test]
fn enumeration_starts_are_items() {
    for t in panda_tables() {
        for v in t.vars() {
            if let VarType::Enumeration(k) = v.ty {
                let items = &t.enum_types()[k].items;
                let Some(Start::Integer(value)) = v.start else { panic!("{} has no integer start", v.name) };
                assert!(enum_index(value, items.len()).is_some(), "{} start {value} not among {items:?}", v.name);
            }
        }
    }
    let [c, _] = panda_tables();
    let law = c.by_name("controller").unwrap();
    let VarType::Enumeration(k) = law.ty else { panic!("controller is an enumeration") };
    let names: Vec<&str> = LawKind::ALL.iter().map(|l| l.name()).collect();
    assert_eq!(c.enum_types()[k].items, names, "items are the CLI names in LawKind::ALL order");
    assert_eq!(law.start, Some(Start::Integer(2)), "computed-torque, the second law, is the default");
}

#[test]
fn model_structure_is_honest() {
    let [c, p] = panda_tables();
    let inputs: Vec<u32> = c.inputs().map(|v| v.vr).collect();
    assert_eq!(inputs.len(), 5 * 7 + 9, "q, qd, q_ref, qd_ref, qdd_ref per joint, x_ref, xd_ref, xdd_ref");
    for o in c.outputs() {
        let Some(Dependencies::On(deps)) = c.dependencies(o.vr) else { panic!("{} has dependencies", o.name) };
        for d in &deps {
            assert_eq!(c.by_vr(*d).map(|v| v.causality), Some(Causality::Input), "{} depends on a non-input", o.name);
        }
        match o.binding {
            // tau is direct feedthrough of every input
            Binding::Tau(_) => assert_eq!(deps, inputs, "{}", o.name),
            Binding::PiHat(_) => assert!(deps.is_empty(), "{} changes only in fmi2DoStep", o.name),
            _ => {}
        }
    }
    assert_eq!(c.outputs().filter(|v| matches!(v.binding, Binding::Tau(_))).count(), 7);
    assert_eq!(c.outputs().filter(|v| matches!(v.binding, Binding::PiHat(_))).count(), 13 * 7, "full layout");
    for o in p.outputs() {
        assert_eq!(p.dependencies(o.vr), Some(Dependencies::On(vec![])), "{}: the plant has no feedthrough", o.name);
    }
    // every output is an initial unknown (all are calculated), as fmpy's check expects
    for t in [&c, &p] {
        assert_eq!(t.initial_unknowns().count(), t.outputs().count());
    }
    assert!(c.dependencies(0).is_none(), "q[1] is an input, not an output");
}

#[test]
fn units_and_types_are_defined() {
    for t in panda_tables() {
        for v in t.vars() {
            if let Some(d) = v.declared_type {
                assert!(REAL_TYPES.iter().any(|r| r.name == d), "{}: type {d}", v.name);
                assert!(v.unit.is_none(), "{}: a unit and a declared type", v.name);
            }
            if let Some(u) = &v.unit {
                units::parse(u).unwrap_or_else(|e| panic!("{}: {e}", v.name));
            }
        }
    }
    for r in REAL_TYPES {
        units::parse(r.unit).unwrap();
    }
}

#[test]
fn gain_starts_are_the_values_in_use() {
    let model = load(PANDA);
    let [c, _] = panda_tables();
    let kp = |name: &str| match c.by_name(name).and_then(|v| v.start.clone()) {
        Some(Start::Real(x)) => x,
        other => panic!("{name}: {other:?}"),
    };
    // computed torque's unit-mass default at 1 kHz: ω = min(25, 0.5/(2·1·1e-3)) = 25, K_P = ω² (exact)
    assert_eq!(kp("computed_torque.Kp[1]"), 625.0);
    assert_eq!(kp("computed_torque.Kd[7]"), 50.0);
    assert_eq!(kp("T_c"), 1e-3);
    // every law's starts equal what ControllerSetup resolves (the same computation: exact equality)
    for &law in LawKind::ALL {
        let ctl = ControllerSetup::new(law, 1000.0).build(&model, None).unwrap();
        check_resolved(&c, law.table(), ctl.params());
    }
    let ct = ControllerSetup::new(LawKind::ComputedTorque, 1000.0).build(&model, None).unwrap();
    check_resolved(&c, "common", ct.common_params());
    // a gains file's explicit value is the start
    let gains = "[pd_gravity]\nKp = 111.0\n[common]\nvelocity_estimator = \"observer\"\n";
    let s = panda_settings(FmuKind::Controller, PANDA).with_gains("gains.toml", gains.as_bytes());
    let g = from_resources(&s, &[("panda.urdf", PANDA.as_bytes()), ("gains.toml", gains.as_bytes())]);
    assert_eq!(g.by_name("pd_gravity.Kp[4]").unwrap().start, Some(Start::Real(111.0)));
    assert_eq!(g.by_name("common.velocity_estimator").unwrap().start, Some(Start::Integer(3)));
    let direct = VariableTable::controller(&model, &s, Some(&GainsFile::from_toml(gains).unwrap())).unwrap();
    assert_eq!(direct.guid(), g.guid());
}

/// For every law, the first real gain it reads with the defaults, with its default resolved value.
fn first_real_gain(model: &Model, law: LawKind) -> (&'static str, f64) {
    let ctl = ControllerSetup::new(law, 1000.0).build(model, None).unwrap();
    let pick = ctl
        .params()
        .resolved()
        .find_map(|(spec, v)| {
            let ok = spec.kind == rmc_core::control::params::Kind::Real
                && spec.constraint == rmc_core::control::params::Constraint::Positive;
            v.filter(|_| ok).map(|v| (spec.key, v[0]))
        })
        .unwrap_or_else(|| panic!("{}: no positive real gain", law.name()));
    pick
}

#[test]
fn every_laws_table_in_the_gains_file_gives_its_starts() {
    // one gains file with a table for every law, each scaling its first positive gain by 1.5 (a value no
    // default rule gives, and still valid): the starts of every law, not only the default's, are the file's
    let model = load(PANDA);
    let picks: Vec<(LawKind, &str, f64)> = LawKind::ALL
        .iter()
        .map(|&law| {
            let (key, v) = first_real_gain(&model, law);
            (law, key, 1.5 * v)
        })
        .collect();
    let gains: String = picks.iter().map(|(law, key, v)| format!("[{}]\n{key} = {v:?}\n", law.table())).collect();
    let s = panda_settings(FmuKind::Controller, PANDA).with_gains("gains.toml", gains.as_bytes());
    let t = from_resources(&s, &[("panda.urdf", PANDA.as_bytes()), ("gains.toml", gains.as_bytes())]);
    let file = GainsFile::from_toml(&gains).unwrap();
    for (law, key, v) in &picks {
        let name = format!("{}.{key}[1]", law.table());
        let var = t.by_name(&name).or_else(|| t.by_name(&format!("{}.{key}", law.table()))).unwrap();
        assert_eq!(var.start, Some(Start::Real(*v)), "{}: the file's value (exact: it is copied)", var.name);
        assert!(!var.description.contains("placeholder"), "{}: {}", var.name, var.description);
        // and every other gain of that law is what `rmc sim --controller <law> --gains FILE` resolves
        let ctl = ControllerSetup { gains: Some(file.clone()), ..ControllerSetup::new(*law, 1000.0) };
        check_resolved(&t, law.table(), ctl.build(&model, None).unwrap().params());
    }
}

#[test]
fn a_bad_value_in_any_laws_table_is_refused_naming_the_key() {
    // the FMU carries every law: a table of a law other than the default must be checked when the table is
    // built (rmc fmu), not at fmi2ExitInitializationMode after selecting it
    let model = load(PANDA);
    for &law in LawKind::ALL {
        let (key, _) = first_real_gain(&model, law);
        for (bad, what) in [("nan", "NaN"), ("-5.0", "-5")] {
            let gains = format!("[{}]\n{key} = {bad}\n", law.table());
            let file = GainsFile::from_toml(&gains).unwrap();
            let s = panda_settings(FmuKind::Controller, PANDA).with_gains("gains.toml", gains.as_bytes());
            let err = VariableTable::controller(&model, &s, Some(&file)).unwrap_err().to_string();
            assert!(err.contains(&format!("{}.{key}", law.table())) && err.contains(what), "{}: {err}", law.name());
        }
        // an unknown key in a non-default table too
        let gains = format!("[{}]\nno_such_gain = 1.0\n", law.table());
        let s = panda_settings(FmuKind::Controller, PANDA).with_gains("gains.toml", gains.as_bytes());
        let err = VariableTable::controller(&model, &s, Some(&GainsFile::from_toml(&gains).unwrap()))
            .unwrap_err()
            .to_string();
        assert!(err.contains("no_such_gain"), "{}: {err}", law.name());
    }
}

fn check_resolved(t: &VariableTable, table: &str, set: &ParamSet) {
    for (spec, values) in set.resolved() {
        let Some(values) = values else { continue };
        for (i, v) in values.iter().enumerate() {
            let name = if values.len() == 1 && spec.shape == rmc_core::control::params::Shape::Scalar {
                format!("{table}.{}", spec.key)
            } else {
                format!("{table}.{}[{}]", spec.key, i + 1)
            };
            let var = t.by_name(&name).unwrap_or_else(|| panic!("{name} missing"));
            let start = match var.start {
                Some(Start::Real(x)) => x,
                Some(Start::Boolean(b)) => f64::from(u8::from(b)),
                Some(Start::Integer(k)) if matches!(var.ty, VarType::Enumeration(_)) => f64::from(k - 1),
                Some(Start::Integer(k)) => f64::from(k),
                ref other => panic!("{name}: {other:?}"),
            };
            assert_eq!(start, *v, "{name}");
        }
    }
}

#[test]
fn plant_and_trajectory_starts_are_the_default_run() {
    let model = load(PANDA);
    let run = DefaultRun::from_model(&model).unwrap();
    let [c, p] = panda_tables();
    for i in 0..7 {
        assert_eq!(p.by_name(&format!("q0[{}]", i + 1)).unwrap().start, Some(Start::Real(run.q_start[i])));
        assert_eq!(p.by_name(&format!("qd0[{}]", i + 1)).unwrap().start, Some(Start::Real(0.0)));
        assert_eq!(
            c.by_name(&format!("trajectory.q_goal[{}]", i + 1)).unwrap().start,
            Some(Start::Real(run.q_goal[i]))
        );
    }
    let e = c.default_experiment();
    assert_eq!((e.step_size, e.stop_time), (1e-3, 3.0), "T_c and the quintic run's 2 s + 1 s");
    let source = c.by_name("trajectory.source").unwrap();
    assert_eq!(source.start, Some(Start::Integer(1)), "external: the declared inputs are the interface");
    assert_eq!(TrajectorySource::ALL[0], TrajectorySource::External);
}

#[test]
fn guid_follows_the_arm_and_the_gains_and_nothing_else() {
    let model = load(PANDA);
    let s = panda_settings(FmuKind::Controller, PANDA);
    let base = VariableTable::controller(&model, &s, None).unwrap().guid();
    assert_eq!(VariableTable::controller(&model, &s, None).unwrap().guid(), base, "rebuilt: same GUID");
    assert!(base.starts_with('{') && base.ends_with('}') && base.len() == 38, "{base}");
    // another URDF: one link 10 % heavier (the first mass attribute of the text)
    let heavier = {
        let at = PANDA.find("mass value=\"").unwrap() + "mass value=\"".len();
        let end = at + PANDA[at..].find('"').unwrap();
        let m: f64 = PANDA[at..end].parse().unwrap();
        format!("{}{}{}", &PANDA[..at], m * 1.1, &PANDA[end..])
    };
    let s2 = panda_settings(FmuKind::Controller, &heavier);
    assert_ne!(VariableTable::controller(&load(&heavier), &s2, None).unwrap().guid(), base, "URDF changed");
    // a gains file
    let gains = "[computed_torque]\nomega_n = 20.0\n";
    let s3 = s.clone().with_gains("gains.toml", gains.as_bytes());
    let g = GainsFile::from_toml(gains).unwrap();
    assert_ne!(VariableTable::controller(&model, &s3, Some(&g)).unwrap().guid(), base, "gains changed");
    // the plant has its own GUID
    let p = VariableTable::plant(&model, &panda_settings(FmuKind::Plant, PANDA)).unwrap();
    assert_ne!(p.guid(), base);
}

#[test]
fn bad_settings_are_refused_with_the_field() {
    let s = panda_settings(FmuKind::Controller, PANDA);
    let text = s.to_toml().unwrap();
    let err = |t: &str| Settings::from_toml(t).unwrap_err().to_string();
    assert!(err(&text.replace("format = 1", "format = 9")).contains("format 9"));
    assert!(err(&text.replace("computed-torque", "pd-magic")).contains("pd-magic"));
    assert!(err(&text.replace("\"panda.urdf\"", "\"../panda.urdf\"")).contains("plain file name"));
    assert!(err(&text.replace("rate_hz = 1000.0", "rate_hz = -1.0")).contains("rate_hz"));
    assert!(err("kind = 3").contains("settings"));
    // the plant implements no fmi2GetDirectionalDerivative: its description must not claim one
    let plant = panda_settings(FmuKind::Plant, PANDA).to_toml().unwrap();
    let lie = plant.replace("provides_directional_derivative = false", "provides_directional_derivative = true");
    assert_ne!(lie, plant);
    assert!(err(&lie).contains("plant.provides_directional_derivative"), "{}", err(&lie));
    // a resource changed after packaging is named
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("panda.urdf"), format!("{PANDA} ")).unwrap();
    assert!(s.verify_resources(dir.path()).unwrap_err().to_string().contains("panda.urdf"));
}

#[test]
fn substeps_says_how_the_plant_splits_a_communication_step() {
    // plant_instance: h is integrated in ⌈h / T_p⌉ chunks of h / j, each one Plant::step of `substeps` steps
    let [_, p] = panda_tables();
    let d = &p.by_name("substeps").unwrap().description;
    assert!(d.contains("⌈h / T_p⌉") && d.contains("T_p = 0.001 s") && d.contains("each in substeps steps"), "{d}");
}

#[test]
fn directional_derivatives_are_declared_by_the_controller_only() {
    // the controller implements fmi2GetDirectionalDerivative (tests/directional.rs), the plant does not;
    // the committed descriptions say so
    for (id, flag) in [("rmc_controller", "true"), ("rmc_plant", "false")] {
        let xml = std::fs::read_to_string(root().join("modelDescription").join(format!("{id}.xml"))).unwrap();
        assert!(xml.contains(&format!("providesDirectionalDerivative=\"{flag}\"")), "{id}");
    }
    let [c, p] = panda_tables();
    assert!(c.provides_directional_derivative() && !p.provides_directional_derivative());
}

#[test]
fn the_archive_has_the_fmi_layout_and_is_reproducible() {
    let [c, _] = panda_tables();
    let urdf = Resource { name: "panda.urdf".into(), bytes: PANDA.as_bytes().to_vec() };
    let names: Vec<String> =
        entries(&c, b"ELF", std::slice::from_ref(&urdf)).unwrap().into_iter().map(|e| e.0).collect();
    assert_eq!(
        names,
        [
            "modelDescription.xml",
            "binaries/linux64/rmc_controller.so",
            "resources/settings.toml",
            "resources/panda.urdf"
        ]
    );
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.fmu"), dir.path().join("b.fmu"));
    write_fmu(&a, &c, b"ELF", std::slice::from_ref(&urdf)).unwrap();
    write_fmu(&b, &c, b"ELF", std::slice::from_ref(&urdf)).unwrap();
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap(), "same inputs, same bytes");
    let bad = Resource { name: "settings.toml".into(), bytes: vec![] };
    assert!(entries(&c, b"ELF", &[bad]).is_err(), "settings.toml is reserved");
    assert!(entries(&c, b"ELF", &[urdf.clone(), urdf.clone()]).is_err(), "two resources of one name");
    let missing = find_library(Some(Path::new("/nonexistent/librmc_fmu.so"))).unwrap_err().to_string();
    assert!(missing.contains("--lib"), "{missing}");
}

#[test]
fn only_a_shared_object_exporting_fmi2_instantiate_is_packed() {
    // the cdylib cargo built beside this test binary passes, and exports every FMI 2.0 function we ship
    let lib = find_library(None).expect("cargo builds librmc_fmu.so with the rmc-fmu tests (target/<profile>/deps/)");
    let bytes = std::fs::read(&lib).unwrap();
    for f in ["fmi2Instantiate", "fmi2DoStep", "fmi2GetReal", "fmi2GetDirectionalDerivative", "fmi2FreeInstance"] {
        assert_eq!(rmc_fmu::elf::check_exports(&bytes, f), Ok(()), "{f}");
    }
    let dir = tempfile::tempdir().unwrap();
    let refused = |name: &str, bytes: &[u8], why: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, bytes).unwrap();
        let e = find_library(Some(&p)).unwrap_err().to_string();
        assert!(e.contains(&p.display().to_string()) && e.contains(BUILD_COMMAND) && e.contains(why), "{name}: {e}");
    };
    // a URDF (what `--lib some.urdf` gave), an empty file
    refused("panda.urdf", PANDA.as_bytes(), "not an ELF file");
    refused("empty.so", b"", "not an ELF file");
    // the real library with its exported name spoiled (every occurrence, so .dynstr no longer has it)
    let spoiled = replace_all(&bytes, b"fmi2Instantiate", b"fmi2Instantiatx");
    refused("spoiled.so", &spoiled, "does not export `fmi2Instantiate`");
    // an executable (e_type 2) is not a shared object
    let mut exec = bytes.clone();
    exec[16] = 2;
    exec[17] = 0;
    refused("exec.so", &exec, "not a shared object");
    // a truncated copy
    refused("cut.so", &bytes[..bytes.len() / 2], "truncated");
}

#[test]
fn the_packed_library_loses_its_debug_sections_only() {
    let lib = find_library(None).expect("cargo builds librmc_fmu.so with the rmc-fmu tests (target/<profile>/deps/)");
    let original = std::fs::read(&lib).unwrap();
    let kept = read_library(&lib, false).unwrap();
    assert_eq!(kept, Library::AsIs { bytes: original.clone(), reason: "--keep-debug".into() });
    let objcopy = std::process::Command::new("objcopy").arg("--version").output().is_ok_and(|o| o.status.success());
    match read_library(&lib, true).unwrap() {
        Library::Stripped(bytes) => {
            assert!(objcopy);
            // smaller (the test build carries debug info), and still exporting the FMI functions
            assert!(bytes.len() < original.len(), "{} < {}", bytes.len(), original.len());
            for f in ["fmi2Instantiate", "fmi2DoStep", "fmi2GetVersion"] {
                assert_eq!(rmc_fmu::elf::check_exports(&bytes, f), Ok(()), "{f}");
            }
        }
        Library::AsIs { bytes, reason } => {
            assert!(!objcopy, "objcopy is installed but: {reason}");
            assert_eq!(bytes, original);
        }
    }
    let urdf = root().join("core/robots/panda.urdf");
    assert!(read_library(&urdf, true).unwrap_err().to_string().contains("not an ELF file"));
}

fn replace_all(hay: &[u8], from: &[u8], to: &[u8]) -> Vec<u8> {
    let mut out = hay.to_vec();
    let mut k = 0;
    while k + from.len() <= out.len() {
        if &out[k..k + from.len()] == from {
            out[k..k + from.len()].copy_from_slice(to);
            k += from.len();
        } else {
            k += 1;
        }
    }
    out
}

/// A revolute joint then a prismatic one (vertical slider on a rotating arm).
const RP_URDF: &str = r#"<robot name="rp">
  <link name="base"/>
  <link name="arm"><inertial><origin xyz="0.2 0 0"/><mass value="2"/><inertia ixx="0.01" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="slider"><inertial><origin xyz="0 0 0"/><mass value="1"/><inertia ixx="0.005" iyy="0.005" izz="0.005" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="2"/></joint>
  <joint name="lift" type="prismatic"><parent link="arm"/><child link="slider"/><origin xyz="0.4 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.3" upper="0.3" effort="100" velocity="0.5"/></joint>
</robot>"#;

#[test]
fn a_prismatic_joint_reads_in_newtons_and_metres() {
    let model = Model::from_urdf_str(RP_URDF, &LoadOptions::default()).unwrap();
    let s = Settings::new(FmuKind::Controller, "rp.urdf", RP_URDF.as_bytes());
    let c = VariableTable::controller(&model, &s, None).unwrap();
    let ty = |name: &str| c.by_name(name).unwrap_or_else(|| panic!("{name}")).declared_type;
    let unit = |name: &str| c.by_name(name).unwrap_or_else(|| panic!("{name}")).unit.clone();
    assert_eq!((ty("tau[1]"), ty("tau[2]")), (Some("Torque"), Some("Force")));
    assert_eq!(
        (ty("q[1]"), ty("q[2]"), ty("qd[2]"), ty("qdd_ref[2]")),
        (Some("Angle"), Some("Length"), Some("Velocity"), Some("Acceleration"))
    );
    assert_eq!(unit("pd_gravity.Kp[1]").as_deref(), Some("N.m/rad"));
    assert_eq!(unit("pd_gravity.Kp[2]").as_deref(), Some("N/m"));
    assert_eq!(unit("pd_gravity.Kd[2]").as_deref(), Some("N.s/m"));
    assert_eq!(unit("common.torque_limit[2]").as_deref(), Some("N"));
    // a natural frequency stays a frequency
    assert_eq!(unit("pd_gravity.omega_n[2]").as_deref(), Some("rad/s"));
    let xml = model_description(&c).unwrap();
    assert!(!xml.contains("cannot be configured"), "every law configures on this arm");
    assert!(xml.contains("<Unit name=\"N/m\">") && xml.contains("<SimpleType name=\"Force\">"));
    for v in c.vars() {
        assert!(structured(&v.name), "{}", v.name);
    }
    let p = VariableTable::plant(&model, &Settings::new(FmuKind::Plant, "rp.urdf", RP_URDF.as_bytes())).unwrap();
    assert_eq!(p.by_name("tau[2]").unwrap().declared_type, Some("Force"));
    assert_eq!(p.by_name("q0[2]").unwrap().declared_type, Some("Length"));
}
