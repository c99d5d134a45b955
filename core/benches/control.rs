//! Criterion benchmarks of one control step (`Controller::step`: output + commit) of every law on the
//! bundled Panda (fingers locked), and of one closed-loop tick (control step + RK4 plant step) with
//! computed torque. `cargo bench -p rmc-core --bench control`.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use rand::{Rng, SeedableRng};
use rmc_core::control::{Controller, ControllerConfig, Input, LawKind, Space, TaskReference};
use rmc_core::plant::{Plant, PlantConfig};
use rmc_core::*;

fn panda() -> Model {
    Model::from_urdf_str(robots::PANDA_URDF, &LoadOptions::default().lock("panda_finger_joint1", 0.0).lock("panda_finger_joint2", 0.0)).expect("panda")
}

fn bench(c: &mut Criterion) {
    let model = panda();
    let n = model.nv();
    let mut rng = rand::rngs::StdRng::seed_from_u64(3);
    let q0: Vec<f64> = model.joints.iter().map(|j| 0.5 * (j.limits.lower + j.limits.upper)).collect();
    let states: Vec<(Vec<f64>, Vec<f64>)> = (0..256)
        .map(|_| (q0.iter().map(|q| q + rng.gen_range(-0.2..0.2)).collect(), (0..n).map(|_| rng.gen_range(-0.5..0.5)).collect()))
        .collect();
    let zeros = vec![0.0; n];
    let mut ws = Workspace::new(&model);
    forward_kinematics(&model, &mut ws, &q0).expect("fk");
    let task = TaskReference { x: ws.o_m_f[model.tip_frame()].translation, xd: Default::default(), xdd: Default::default(), orientation: None };
    let mut g = c.benchmark_group("control_step_panda");
    for &law in LawKind::ALL {
        let mut ctrl = Controller::configure(&model, &ControllerConfig::new(law, n, 1000.0)).expect("configure");
        let t = if law.space() == Space::Task { Some(&task) } else { None };
        ctrl.activate(&Input { q: &q0, qd: &zeros, q_ref: &q0, qd_ref: &zeros, qdd_ref: &zeros, task: t }).expect("activate");
        let mut i = 0usize;
        g.bench_function(law.name(), |b| {
            b.iter(|| {
                let (q, qd) = &states[i % states.len()];
                i += 1;
                let out = ctrl.step(&Input { q, qd, q_ref: &q0, qd_ref: &zeros, qdd_ref: &zeros, task: t }).expect("step");
                black_box(out.tau[0]);
            })
        });
    }
    g.finish();
    // one simulated millisecond of `rmc sim`: control step + RK4 plant step
    let mut ctrl = Controller::configure(&model, &ControllerConfig::new(LawKind::ComputedTorque, n, 1000.0)).expect("configure");
    let mut plant = Plant::new(&model, PlantConfig::default(), &q0).expect("plant");
    let (mut qm, mut qdm) = (vec![0.0; n], vec![0.0; n]);
    ctrl.activate(&Input { q: &q0, qd: &zeros, q_ref: &q0, qd_ref: &zeros, qdd_ref: &zeros, task: None }).expect("activate");
    c.bench_function("closed_loop_tick_panda_computed_torque_rk4", |b| {
        b.iter(|| {
            plant.measure_into(&mut qm, &mut qdm).expect("measure");
            let out = ctrl.step(&Input { q: &qm, qd: &qdm, q_ref: &q0, qd_ref: &zeros, qdd_ref: &zeros, task: None }).expect("step");
            plant.step(out.tau.as_slice(), 1e-3).expect("plant");
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
