//! Criterion benchmarks of one control step (`Controller::step`: output + commit) of every law on the
//! bundled Panda (fingers locked), replaying the inputs of a recorded closed-loop run (the default sine), and
//! of one closed-loop tick (control step + RK4 plant step) with computed torque.
//! `cargo bench -p rmc-core --bench control`.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use rmc_core::control::{Controller, ControllerConfig, Input, LawKind, Space, TaskReference};
use rmc_core::plant::{Plant, PlantConfig};
use rmc_core::*;

fn panda() -> Model {
    Model::from_urdf_str(
        robots::PANDA_URDF,
        &LoadOptions::default().lock("panda_finger_joint1", 0.0).lock("panda_finger_joint2", 0.0),
    )
    .expect("panda")
}

/// The inputs of a real closed-loop run: computed torque on the default sine (10 s at 1 kHz) of the Panda,
/// as (q, q̇, q_d, q̇_d, q̈_d) per tick. Replaying them in order is what a controller sees in `rmc sim`.
fn recorded_inputs(model: &Model) -> Vec<[Vec<f64>; 5]> {
    let n = model.nv();
    let run = rmc_core::trajectory::DefaultRun::from_model(model).expect("default run");
    let traj = run.sine();
    let mut plant = Plant::new(model, PlantConfig::default(), &run.q_start).expect("plant");
    let mut ctrl =
        Controller::configure(model, &ControllerConfig::new(LawKind::ComputedTorque, n, 1000.0)).expect("ct");
    let mut out = Vec::new();
    for k in 0..10_000 {
        let (mut q, mut qd, mut qr, mut qdr, mut qddr) =
            (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        plant.measure_into(&mut q, &mut qd).expect("measure");
        traj.sample_into(k as f64 * 1e-3, &mut qr, &mut qdr, &mut qddr);
        let input = Input { q: &q, qd: &qd, q_ref: &qr, qd_ref: &qdr, qdd_ref: &qddr, task: None };
        if k == 0 {
            ctrl.activate(&input).expect("activate");
        }
        let tau = ctrl.step(&input).expect("step").tau.clone();
        plant.step(tau.as_slice(), 1e-3).expect("plant");
        out.push([q, qd, qr, qdr, qddr]);
    }
    out
}

fn bench(c: &mut Criterion) {
    let model = panda();
    let n = model.nv();
    let inputs = recorded_inputs(&model);
    let mut ws = Workspace::new(&model);
    let mut tasks = Vec::with_capacity(inputs.len());
    for [_, _, qr, qdr, qddr] in &inputs {
        let mut t =
            TaskReference { x: Default::default(), xd: Default::default(), xdd: Default::default(), orientation: None };
        rmc_core::control::task::task_reference_from_joints(&model, &mut ws, model.tip_frame(), qr, qdr, qddr, &mut t)
            .expect("task");
        tasks.push(t);
    }
    let mut g = c.benchmark_group("control_step_panda");
    for &law in LawKind::ALL {
        let mut ctrl = Controller::configure(&model, &ControllerConfig::new(law, n, 1000.0)).expect("configure");
        let task = law.space() == Space::Task;
        let input = |k: usize| {
            let [q, qd, qr, qdr, qddr] = &inputs[k];
            Input { q, qd, q_ref: qr, qd_ref: qdr, qdd_ref: qddr, task: if task { Some(&tasks[k]) } else { None } }
        };
        ctrl.activate(&input(0)).expect("activate");
        let start = ctrl.state().clone();
        let mut k = 0usize;
        g.bench_function(law.name(), |b| {
            b.iter(|| {
                if k == inputs.len() {
                    // the run starts over from the state at activation (once per 10 000 steps)
                    ctrl.restore(start.clone()).expect("restore");
                    k = 0;
                }
                let out = ctrl.step(&input(k)).expect("step");
                k += 1;
                black_box(out.tau[0]);
            })
        });
    }
    g.finish();
    let q0 = inputs[0][0].clone();
    let zeros = vec![0.0; n];
    // one simulated millisecond of `rmc sim`: control step + RK4 plant step
    let mut ctrl =
        Controller::configure(&model, &ControllerConfig::new(LawKind::ComputedTorque, n, 1000.0)).expect("configure");
    let mut plant = Plant::new(&model, PlantConfig::default(), &q0).expect("plant");
    let (mut qm, mut qdm) = (vec![0.0; n], vec![0.0; n]);
    ctrl.activate(&Input { q: &q0, qd: &zeros, q_ref: &q0, qd_ref: &zeros, qdd_ref: &zeros, task: None })
        .expect("activate");
    c.bench_function("closed_loop_tick_panda_computed_torque_rk4", |b| {
        b.iter(|| {
            plant.measure_into(&mut qm, &mut qdm).expect("measure");
            let out = ctrl
                .step(&Input { q: &qm, qd: &qdm, q_ref: &q0, qd_ref: &zeros, qdd_ref: &zeros, task: None })
                .expect("step");
            plant.step(out.tau.as_slice(), 1e-3).expect("plant");
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
