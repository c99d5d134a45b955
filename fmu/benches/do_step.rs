//! `fmi2DoStep` of the controller FMU for the bundled Panda (computed torque, 1 ms communication step
//! = T_c, one control tick per step), called through the exported C function as an importer does, and
//! one whole closed-loop tick of the two FMUs (get q, q̇ → set inputs → get tau → set tau → both steps).

use criterion::{criterion_group, criterion_main, Criterion};
use rmc_fmu::ffi::common::*;
use rmc_fmu::ffi::cosim::fmi2DoStep;
use rmc_fmu::ffi::types::*;
use rmc_fmu::settings::{FmuKind, Lock, Settings, TrajectorySource};
use rmc_fmu::variables::VariableTable;
use std::ffi::CString;

struct Instance {
    c: Fmi2Component,
    table: VariableTable,
    _dir: tempfile::TempDir,
    _callbacks: Box<Fmi2CallbackFunctions>,
}

fn instance(kind: FmuKind) -> Instance {
    let dir = tempfile::tempdir().unwrap();
    let urdf = rmc_core::robots::PANDA_URDF;
    std::fs::write(dir.path().join("panda.urdf"), urdf).unwrap();
    let mut s = Settings::new(kind, "panda.urdf", urdf.as_bytes());
    s.arm.locks = ["panda_finger_joint1", "panda_finger_joint2"]
        .iter()
        .map(|j| Lock { joint: j.to_string(), value: 0.0 })
        .collect();
    s.controller.law = "computed-torque".into();
    s.controller.trajectory = TrajectorySource::Quintic;
    std::fs::write(dir.path().join("settings.toml"), s.to_toml().unwrap()).unwrap();
    let (_, table) = VariableTable::from_resources(&s, dir.path()).unwrap();
    let callbacks = Box::new(Fmi2CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut(),
    });
    let name = CString::new("bench").unwrap();
    let guid = CString::new(table.guid()).unwrap();
    let uri = CString::new(format!("file://{}", dir.path().display())).unwrap();
    let c = unsafe {
        fmi2Instantiate(name.as_ptr(), Fmi2Type::CoSimulation as i32, guid.as_ptr(), uri.as_ptr(), &*callbacks, 0, 0)
    };
    assert!(!c.is_null());
    unsafe {
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), Fmi2Status::Ok);
        assert_eq!(fmi2EnterInitializationMode(c), Fmi2Status::Ok);
        assert_eq!(fmi2ExitInitializationMode(c), Fmi2Status::Ok);
    }
    Instance { c, table, _dir: dir, _callbacks: callbacks }
}

fn vrs(t: &VariableTable, base: &str) -> Vec<u32> {
    (1..=t.n()).map(|i| t.by_name(&format!("{base}[{i}]")).unwrap().vr).collect()
}

fn bench(c: &mut Criterion) {
    let ctrl = instance(FmuKind::Controller);
    let mut t = 0.0;
    c.bench_function("fmi2DoStep controller panda computed-torque h=1ms", |b| {
        b.iter(|| {
            let s = unsafe { fmi2DoStep(ctrl.c, t, 1e-3, 1) };
            t += 1e-3;
            s
        })
    });
    let ctrl = instance(FmuKind::Controller);
    let plant = instance(FmuKind::Plant);
    let n = ctrl.table.n();
    let (pq, pqd, ptau) = (vrs(&plant.table, "q"), vrs(&plant.table, "qd"), vrs(&plant.table, "tau"));
    let (cq, cqd, ctau) = (vrs(&ctrl.table, "q"), vrs(&ctrl.table, "qd"), vrs(&ctrl.table, "tau"));
    let (mut q, mut qd, mut tau) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut t = 0.0;
    c.bench_function("closed-loop tick panda computed-torque (both FMUs, get/set/step)", |b| {
        b.iter(|| unsafe {
            fmi2GetReal(plant.c, pq.as_ptr(), n, q.as_mut_ptr());
            fmi2GetReal(plant.c, pqd.as_ptr(), n, qd.as_mut_ptr());
            fmi2SetReal(ctrl.c, cq.as_ptr(), n, q.as_ptr());
            fmi2SetReal(ctrl.c, cqd.as_ptr(), n, qd.as_ptr());
            fmi2GetReal(ctrl.c, ctau.as_ptr(), n, tau.as_mut_ptr());
            fmi2SetReal(plant.c, ptau.as_ptr(), n, tau.as_ptr());
            fmi2DoStep(ctrl.c, t, 1e-3, 1);
            let s = fmi2DoStep(plant.c, t, 1e-3, 1);
            t += 1e-3;
            s
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
