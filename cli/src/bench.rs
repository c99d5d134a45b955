//! `rmc bench`: what each algorithm costs per call for an arm (median ns over repeats).

use crate::arm::ArmArgs;
use crate::CliError;
use clap::Args;
use rand::{Rng, SeedableRng};
use rmc_core::{aba, coriolis, crba, gravity, nle, regressor, rnea, FrictionColumns, Workspace};
use std::time::Instant;

/// Arguments of `rmc bench`.
#[derive(Args, Debug)]
pub struct BenchArgs {
    #[command(flatten)]
    arm: ArmArgs,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
    /// Calls per repeat.
    #[arg(long, default_value_t = 100_000)]
    calls: usize,
    /// Repeats (the median is reported).
    #[arg(long, default_value_t = 7)]
    repeats: usize,
}

struct State {
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    tau: Vec<f64>,
}

fn median_ns(calls: usize, repeats: usize, mut f: impl FnMut(usize)) -> f64 {
    // warm-up
    for i in 0..calls.min(10_000) {
        f(i);
    }
    let mut t: Vec<f64> = (0..repeats)
        .map(|_| {
            let start = Instant::now();
            for i in 0..calls {
                f(i);
            }
            start.elapsed().as_nanos() as f64 / calls as f64
        })
        .collect();
    t.sort_by(|a, b| a.total_cmp(b));
    t[t.len() / 2]
}

/// Runs the benchmark and prints the result.
pub fn run(args: &BenchArgs) -> Result<(), CliError> {
    if args.calls == 0 || args.repeats == 0 {
        return Err(CliError::Input("--calls and --repeats must be ≥ 1".into()));
    }
    let model = args.arm.load()?;
    let n = model.nv();
    let mut rng = rand::rngs::StdRng::seed_from_u64(1);
    let mut ws = Workspace::new(&model);
    let states: Vec<State> = (0..1024)
        .map(|_| {
            let q: Vec<f64> = model
                .joints()
                .iter()
                .map(|j| {
                    let (lo, hi) = if j.limits().lower.is_finite() && j.limits().upper.is_finite() {
                        (j.limits().lower, j.limits().upper)
                    } else {
                        (-std::f64::consts::PI, std::f64::consts::PI)
                    };
                    rng.gen_range(lo..=hi)
                })
                .collect();
            let v: Vec<f64> = (0..n).map(|_| rng.gen_range(-2.0..2.0)).collect();
            let a: Vec<f64> = (0..n).map(|_| rng.gen_range(-2.0..2.0)).collect();
            State { q, v, a, tau: vec![0.0; n] }
        })
        .collect::<Vec<_>>()
        .into_iter()
        .map(|mut s| {
            s.tau = rnea(&model, &mut ws, &s.q, &s.v, &s.a).map(|t| t.as_slice().to_vec()).unwrap_or(s.tau);
            s
        })
        .collect();
    let m = states.len();
    let (c, r) = (args.calls, args.repeats);
    let bb = std::hint::black_box;
    let results = [
        (
            "rnea",
            median_ns(c, r, |i| {
                let s = &states[i % m];
                bb(rnea(&model, &mut ws, &s.q, &s.v, &s.a).map(|x| x[0]).ok());
            }),
        ),
        (
            "crba",
            median_ns(c, r, |i| {
                let s = &states[i % m];
                bb(crba(&model, &mut ws, &s.q).map(|x| x[(0, 0)]).ok());
            }),
        ),
        (
            "gravity",
            median_ns(c, r, |i| {
                let s = &states[i % m];
                bb(gravity(&model, &mut ws, &s.q).map(|x| x[0]).ok());
            }),
        ),
        (
            "nle",
            median_ns(c, r, |i| {
                let s = &states[i % m];
                bb(nle(&model, &mut ws, &s.q, &s.v).map(|x| x[0]).ok());
            }),
        ),
        (
            "aba",
            median_ns(c, r, |i| {
                let s = &states[i % m];
                bb(aba(&model, &mut ws, &s.q, &s.v, &s.tau).map(|x| x[0]).ok());
            }),
        ),
        (
            "coriolis",
            median_ns(c, r, |i| {
                let s = &states[i % m];
                bb(coriolis(&model, &mut ws, &s.q, &s.v).map(|x| x[(0, 0)]).ok());
            }),
        ),
        (
            "regressor",
            median_ns(c, r, |i| {
                let s = &states[i % m];
                bb(regressor(&model, &mut ws, &s.q, &s.v, &s.v, &s.a, FrictionColumns::None).map(|x| x[(0, 0)]).ok());
            }),
        ),
    ];
    if args.json {
        let obj: serde_json::Map<String, serde_json::Value> =
            results.iter().map(|(k, v)| (format!("{k}_ns"), serde_json::json!((v * 10.0).round() / 10.0))).collect();
        println!("{}", serde_json::Value::Object(obj));
    } else {
        println!("{} ({} DOF), median of {} × {} calls on random states within the limits:", model.name(), n, r, c);
        for (k, v) in &results {
            println!("  {k:<10} {v:>9.1} ns");
        }
    }
    Ok(())
}
