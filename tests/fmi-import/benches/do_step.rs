//! fmi2DoStep of the controller FMU for the Panda (7 joints, fingers locked) at a 1 ms communication step
//! with computed torque, through the `fmi` crate (target: ≤ 3 µs per step). The reference is the FMU's
//! built-in default quintic; the measured inputs are held at q_start (the law's arithmetic does not
//! depend on the values). Also the whole tick of a master: set q, qd → get tau → fmi2DoStep.
//!
//! `cargo bench -p rmc-fmi-import --bench do_step` (needs `cargo build --release -p rmc-cli -p rmc-fmu`).

#[path = "../tests/common/mod.rs"]
mod common;

use common::{init, Fmu};
use criterion::{criterion_group, criterion_main, Criterion};
use fmi::fmi2::instance::{CoSimulation, Common};
use std::time::Duration;

fn bench(cr: &mut Criterion) {
    let path = rmc_fmi_import::build_panda_fmu("controller", "bench").unwrap_or_else(|e| panic!("{e}"));
    let c = Fmu::load(&path);
    let (n, h) = (c.n(), 1e-3);
    let mut ctrl = c.instance("bench");
    let ints = [
        (c.vr("controller"), c.enum_value("rmc.Controller", "computed-torque")),
        (c.vr("trajectory.source"), c.enum_value("rmc.TrajectorySource", "quintic")),
    ];
    init(&mut ctrl, &ints, &[]);
    let (vq, vtau) = ([c.vrs("q", n), c.vrs("qd", n)].concat(), c.vrs("tau", n));
    let mut q = vec![0.0; 2 * n];
    ctrl.get_real(&c.vrs("trajectory.q_start", n), &mut q[..n]).expect("q_start");
    ctrl.set_real(&vq, &q).expect("inputs");
    let mut tau = vec![0.0; n];
    let mut k: u64 = 0;
    let mut g = cr.benchmark_group("panda_controller_fmu");
    g.measurement_time(Duration::from_secs(3)).warm_up_time(Duration::from_secs(1));
    g.bench_function("fmi2DoStep computed-torque h=1ms", |b| {
        b.iter(|| {
            ctrl.do_step(k as f64 * h, h, true).expect("step");
            k += 1;
        })
    });
    g.bench_function("tick: set q,qd + get tau + fmi2DoStep", |b| {
        b.iter(|| {
            ctrl.set_real(&vq, &q).expect("inputs");
            ctrl.get_real(&vtau, &mut tau).expect("tau");
            ctrl.do_step(k as f64 * h, h, true).expect("step");
            k += 1;
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
