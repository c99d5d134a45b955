//! Criterion benchmarks of the dynamics algorithms on the bundled Panda (fingers locked) and UR5, on
//! random states within the joint limits prepared beforehand. `cargo bench -p rmc-core`.

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use rand::{Rng, SeedableRng};
use rmc_core::*;

struct State {
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    tau: Vec<f64>,
}

fn arms() -> Vec<(&'static str, Model)> {
    let panda = Model::from_urdf_str(
        robots::PANDA_URDF,
        &LoadOptions::default().lock("panda_finger_joint1", 0.0).lock("panda_finger_joint2", 0.0),
    )
    .expect("panda");
    let ur5 = Model::from_urdf_str(robots::UR5_URDF, &LoadOptions::default()).expect("ur5");
    vec![("panda", panda), ("ur5", ur5)]
}

fn states(model: &Model) -> Vec<State> {
    let mut rng = rand::rngs::StdRng::seed_from_u64(7);
    let mut ws = Workspace::new(model);
    (0..256)
        .map(|_| {
            let q: Vec<f64> = model
                .joints()
                .iter()
                .map(|j| {
                    rng.gen_range(
                        j.limits().lower.max(-std::f64::consts::PI)..=j.limits().upper.min(std::f64::consts::PI),
                    )
                })
                .collect();
            let v: Vec<f64> = (0..model.nv()).map(|_| rng.gen_range(-2.0..2.0)).collect();
            let a: Vec<f64> = (0..model.nv()).map(|_| rng.gen_range(-2.0..2.0)).collect();
            let tau = rnea(model, &mut ws, &q, &v, &a).expect("sizes").as_slice().to_vec();
            State { q, v, a, tau }
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    for (name, model) in arms() {
        let st = states(&model);
        let mut ws = Workspace::new(&model);
        let mut g = c.benchmark_group(name);
        let mut i = 0usize;
        let mut next = || {
            i = (i + 1) % st.len();
            &st[i]
        };
        g.bench_function(BenchmarkId::from_parameter("rnea"), |b| {
            b.iter(|| {
                let s = next();
                black_box(rnea(&model, &mut ws, &s.q, &s.v, &s.a).map(|t| t[0]).ok())
            })
        });
        g.bench_function(BenchmarkId::from_parameter("crba"), |b| {
            b.iter(|| {
                let s = next();
                black_box(crba(&model, &mut ws, &s.q).map(|m| m[(0, 0)]).ok())
            })
        });
        g.bench_function(BenchmarkId::from_parameter("gravity"), |b| {
            b.iter(|| {
                let s = next();
                black_box(gravity(&model, &mut ws, &s.q).map(|t| t[0]).ok())
            })
        });
        g.bench_function(BenchmarkId::from_parameter("nle"), |b| {
            b.iter(|| {
                let s = next();
                black_box(nle(&model, &mut ws, &s.q, &s.v).map(|t| t[0]).ok())
            })
        });
        g.bench_function(BenchmarkId::from_parameter("aba"), |b| {
            b.iter(|| {
                let s = next();
                black_box(aba(&model, &mut ws, &s.q, &s.v, &s.tau).map(|t| t[0]).ok())
            })
        });
        g.bench_function(BenchmarkId::from_parameter("coriolis"), |b| {
            b.iter(|| {
                let s = next();
                black_box(coriolis(&model, &mut ws, &s.q, &s.v).map(|m| m[(0, 0)]).ok())
            })
        });
        g.bench_function(BenchmarkId::from_parameter("regressor"), |b| {
            b.iter(|| {
                let s = next();
                black_box(
                    regressor(&model, &mut ws, &s.q, &s.v, &s.v, &s.a, FrictionColumns::None).map(|y| y[(0, 0)]).ok(),
                )
            })
        });
        g.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
