//! The ModelStructure against the variables' real dependencies, by perturbation through the exported C
//! functions (as an importer sees them):
//! - `<InitialUnknowns>`: for every parameter and input (the knowns of Initialization Mode), a fresh
//!   initialization with that one known changed; every initial unknown that moved must list it (or
//!   omit `dependencies`, "depends on every known"). For the plant the declaration is also exact: every
//!   declared dependency moves its unknown;
//! - `<Outputs>`: after initialization, each input changed alone; every output that moved at the same
//!   communication point (no `fmi2DoStep`) must list it. The plant's outputs move with no input (`tau`
//!   acts only through a step); the controller's `tau` moves with the measured and, with the external
//!   source, the reference inputs.

mod common;

use common::{Arm, Fmu, Resources};
use rmc_fmu::ffi::types::*;
use rmc_fmu::settings::{FmuKind, TrajectorySource};
use rmc_fmu::variables::{Causality, Dependencies, Start, VarType, Variable};
use std::collections::{BTreeMap, BTreeSet};

/// The values to try for `v` in place of its start, within its bounds, none with the start's bits (a
/// gain set to its start counts as unset).
fn perturbations(v: &Variable, n_items: impl Fn(usize) -> usize) -> Vec<Start> {
    let within = |x: f64| v.min.is_none_or(|lo| x >= lo) && v.max.is_none_or(|hi| x <= hi);
    match (&v.start, v.ty) {
        (Some(Start::Real(s)), _) => [s * 1.25 + 0.05, s * 0.8 - 0.05, s + 1e-3, s - 1e-3, s * 2.0]
            .into_iter()
            .filter(|x| within(*x) && x.to_bits() != s.to_bits())
            .map(Start::Real)
            .collect(),
        (Some(Start::Integer(s)), VarType::Enumeration(t)) => {
            (1..=n_items(t) as i32).filter(|k| k != s).map(Start::Integer).collect()
        }
        (Some(Start::Integer(s)), _) => {
            [s + 1, s - 1, s + 100].into_iter().filter(|k| within(*k as f64)).map(Start::Integer).collect()
        }
        (Some(Start::Boolean(b)), _) => vec![Start::Boolean(!b)],
        _ => Vec::new(),
    }
}

fn set(f: &Fmu, v: &Variable, value: &Start) -> Fmi2Status {
    match value {
        Start::Real(x) => f.set_reals(&[v.vr], &[*x]),
        Start::Integer(k) => f.set_integer(v.vr, *k),
        Start::Boolean(b) => f.set_boolean(v.vr, *b),
        Start::String(_) => Fmi2Status::Error,
    }
}

/// The bits of every variable in `vars` (Reals as `f64` bits, Integers widened).
fn read(f: &Fmu, vars: &[&Variable]) -> Vec<u64> {
    vars.iter()
        .map(|v| match v.ty {
            VarType::Real => f.real(v.vr).to_bits(),
            _ => {
                let (s, k) = f.get_integer(v.vr);
                assert_eq!(s, Fmi2Status::Ok, "{}", v.name);
                k as u64
            }
        })
        .collect()
}

/// For each initial unknown, the knowns whose perturbation moved it; and the knowns tried.
fn initial_sensitivity(res: &Resources) -> (BTreeMap<u32, BTreeSet<u32>>, usize) {
    let table = &res.table;
    let unknowns: Vec<&Variable> = table.initial_unknowns().collect();
    let f = Fmu::new(res, "init");
    f.init(0.0, None);
    let base = read(&f, &unknowns);
    let mut moved: BTreeMap<u32, BTreeSet<u32>> = BTreeMap::new();
    let mut tried = 0;
    let items = |t: usize| table.enum_types()[t].items.len();
    for known in table.vars().iter().filter(|v| matches!(v.causality, Causality::Parameter | Causality::Input)) {
        for value in perturbations(known, items) {
            assert_eq!(f.reset(), Fmi2Status::Ok);
            if set(&f, known, &value) != Fmi2Status::Ok {
                continue;
            }
            if f.setup(0.0, None) != Fmi2Status::Ok
                || f.enter_init() != Fmi2Status::Ok
                || f.exit_init() != Fmi2Status::Ok
            {
                continue; // a combination the configuration refuses: try the next value
            }
            tried += 1;
            for (u, (now, was)) in unknowns.iter().zip(read(&f, &unknowns).iter().zip(&base)) {
                if now != was {
                    moved.entry(u.vr).or_default().insert(known.vr);
                }
            }
        }
    }
    (moved, tried)
}

/// Every moved unknown declares what moved it; returns, per unknown with a declared list, the
/// declared knowns that did not move it.
fn check_initial(res: &Resources) -> BTreeMap<String, Vec<String>> {
    let table = &res.table;
    let (moved, tried) = initial_sensitivity(res);
    assert!(tried > 2 * table.n(), "only {tried} perturbations took effect");
    let name = |vr: u32| table.by_vr(vr).unwrap().name.clone();
    let mut unmoved = BTreeMap::new();
    for u in table.initial_unknowns() {
        let by = moved.get(&u.vr).cloned().unwrap_or_default();
        match table.initial_dependencies(u.vr).expect("an initial unknown has dependencies") {
            Dependencies::All => {}
            Dependencies::On(declared) => {
                let declared: BTreeSet<u32> = declared.into_iter().collect();
                let undeclared: Vec<String> = by.difference(&declared).map(|vr| name(*vr)).collect();
                assert!(undeclared.is_empty(), "`{}` moved with {undeclared:?}, which it does not declare", u.name);
                unmoved.insert(u.name.clone(), declared.difference(&by).map(|vr| name(*vr)).collect());
            }
        }
    }
    unmoved
}

#[test]
fn the_plant_initial_unknowns_depend_exactly_on_what_they_declare_and_never_on_tau() {
    // counts_per_rev's start is 0 (ideal): q0 off the encoder grid shows the quantization
    let res = Resources::new(FmuKind::Plant, Arm::Planar2, |_| {});
    let tau: BTreeSet<u32> = res.vrs("tau", res.table.n()).into_iter().collect();
    for u in res.table.initial_unknowns() {
        let Some(Dependencies::On(deps)) = res.table.initial_dependencies(u.vr) else {
            panic!("`{}` declares no dependency list (read as: on every known, tau included)", u.name)
        };
        assert!(deps.iter().all(|d| !tau.contains(d)), "`{}` depends on tau", u.name);
    }
    let unmoved = check_initial(&res);
    let n = res.table.n();
    let tip_unmoved: Vec<usize> =
        unmoved.iter().filter(|(u, _)| u.starts_with("x_tip")).map(|(_, d)| d.len()).collect();
    // x_tip declares every q0, a structural superset (the tip frame's origin lies on the last revolute
    // axis, a planar arm keeps one coordinate): some coordinate moves with some q0
    assert!(tip_unmoved.iter().any(|k| *k < n), "x_tip moved with no q0: {unmoved:?}");
    for (u, declared) in &unmoved {
        if u.starts_with("x_tip") {
            continue;
        }
        // q0 starts at 0 here, on every encoder grid: counts_per_rev shows below, off the grid
        let declared: Vec<&String> = declared.iter().filter(|d| *d != "counts_per_rev").collect();
        assert!(declared.is_empty(), "`{u}` declares {declared:?} but did not move with them");
    }
    let f = Fmu::new(&res, "grid");
    let (q, q0) = (res.vrs("q", 2), res.vrs("q0", 2));
    for counts in [0, 7] {
        assert_eq!(f.reset(), Fmi2Status::Ok);
        assert_eq!(f.set_reals(&q0, &[0.3, 0.3]), Fmi2Status::Ok);
        assert_eq!(f.set_integer(res.vr("counts_per_rev"), counts), Fmi2Status::Ok);
        f.init(0.0, None);
        let q = f.reals(&q);
        assert_eq!(q[0] == 0.3, counts == 0, "counts_per_rev = {counts}: q[1] = {}", q[0]);
    }
}

#[test]
fn the_controller_initial_unknowns_move_only_with_what_they_declare() {
    let res = Resources::new(FmuKind::Controller, Arm::Planar2, |s| {
        s.controller.law = "adaptive".into();
    });
    let unmoved = check_initial(&res);
    // pi_hat reads 0 until the first tick activates the law: it declares, and has, no dependency
    for u in res.table.outputs().filter(|v| v.name.starts_with("pi_hat")) {
        assert_eq!(res.table.initial_dependencies(u.vr), Some(Dependencies::On(Vec::new())), "`{}`", u.name);
        assert_eq!(unmoved.get(&u.name), Some(&Vec::new()), "`{}`", u.name);
    }
    // tau and the diagnostics declare every known (omitted dependencies)
    for name in ["tau[1]", "e_norm", "V", "saturated"] {
        let vr = res.vr(name);
        assert_eq!(res.table.initial_dependencies(vr), Some(Dependencies::All), "{name}");
    }
}

/// Which outputs each input moves at one communication point (no step in between).
fn feedthrough(res: &Resources) -> BTreeMap<u32, BTreeSet<u32>> {
    let outputs: Vec<&Variable> = res.table.outputs().collect();
    let f = Fmu::new(res, "outputs");
    f.init(0.0, None);
    assert_eq!(f.step(0.0, 1e-3), Fmi2Status::Ok, "{:?}", f.log.all());
    let base = read(&f, &outputs);
    let mut moved: BTreeMap<u32, BTreeSet<u32>> = BTreeMap::new();
    for input in res.table.inputs() {
        let Some(Start::Real(s)) = input.start else { panic!("{}", input.name) };
        assert_eq!(f.set_reals(&[input.vr], &[s + 0.05]), Fmi2Status::Ok, "{}", input.name);
        for (o, (now, was)) in outputs.iter().zip(read(&f, &outputs).iter().zip(&base)) {
            if now != was {
                moved.entry(o.vr).or_default().insert(input.vr);
            }
        }
        assert_eq!(f.set_reals(&[input.vr], &[s]), Fmi2Status::Ok);
        assert_eq!(read(&f, &outputs), base, "{}: restoring the input restores the outputs", input.name);
    }
    moved
}

fn check_outputs(res: &Resources) -> BTreeMap<u32, BTreeSet<u32>> {
    let moved = feedthrough(res);
    for o in res.table.outputs() {
        let by = moved.get(&o.vr).cloned().unwrap_or_default();
        match res.table.dependencies(o.vr).expect("an output") {
            Dependencies::All => {}
            Dependencies::On(declared) => {
                let declared: BTreeSet<u32> = declared.into_iter().collect();
                let undeclared: Vec<&str> =
                    by.difference(&declared).map(|vr| res.table.by_vr(*vr).unwrap().name.as_str()).collect();
                assert!(undeclared.is_empty(), "`{}` moved with {undeclared:?}, which it does not declare", o.name);
            }
        }
    }
    moved
}

#[test]
fn the_plant_outputs_do_not_move_with_tau_at_the_same_instant() {
    let res = Resources::new(FmuKind::Plant, Arm::Planar2, |_| {});
    for o in res.table.outputs() {
        assert_eq!(res.table.dependencies(o.vr), Some(Dependencies::On(Vec::new())), "{}", o.name);
    }
    assert!(check_outputs(&res).is_empty());
}

#[test]
fn the_controller_torque_moves_with_its_measured_and_reference_inputs_as_declared() {
    for law in ["computed-torque", "pd-gravity", "adaptive"] {
        let res = Resources::new(FmuKind::Controller, Arm::Planar2, |s| {
            s.controller.law = law.into();
            s.controller.trajectory = TrajectorySource::External;
        });
        let moved = check_outputs(&res);
        let n = res.table.n();
        let by_tau: BTreeSet<u32> =
            res.vrs("tau", n).iter().flat_map(|t| moved.get(t).cloned().unwrap_or_default()).collect();
        for base in ["q", "qd", "q_ref", "qd_ref"] {
            for vr in res.vrs(base, n) {
                assert!(by_tau.contains(&vr), "{law}: tau does not move with {base}");
            }
        }
        // pi_hat changes only in fmi2DoStep
        for o in res.table.outputs().filter(|o| o.name.starts_with("pi_hat")) {
            assert!(!moved.contains_key(&o.vr), "{law}: {} moved with an input", o.name);
        }
    }
}
