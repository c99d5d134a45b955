//! rmc's FMUs through a second, independent importer (the `fmi` crate 0.8): the closed loop equals
//! `rmc sim`, FMU state replays bit-identically and survives serialization, bad blobs and bad calls are
//! refused with an error status (and the instance goes on after fmi2Reset).
//!
//! Needs the release (or debug) `rmc` binary and the FMU library beside it:
//! `cargo build --release -p rmc-cli -p rmc-fmu` (what `cargo xtask test` runs first).

mod common;

use common::{init, Fmu, Loop};
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::fmi2::Fmi2Error;
use fmi::traits::FmiStatus;
use rmc_fmi_import::{build_panda_fmu, run_rmc, target_dir, PANDA};

/// The pair of Panda FMUs, built under a per-test tag.
fn pair(tag: &str) -> (Fmu, Fmu) {
    let c = build_panda_fmu("controller", tag).unwrap_or_else(|e| panic!("{e}"));
    let p = build_panda_fmu("plant", tag).unwrap_or_else(|e| panic!("{e}"));
    (Fmu::load(&c), Fmu::load(&p))
}

/// `rmc sim --controller law` on the Panda: (q per tick, tau per tick) from its CSV.
fn rmc_sim(law: &str, n: usize) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let dir = target_dir().join("fmi-import").join(format!("sim-{law}"));
    let d = dir.to_string_lossy().into_owned();
    let mut args = vec!["sim"];
    args.extend(PANDA);
    args.extend(["--controller", law, "--out", d.as_str()]);
    run_rmc(&args).unwrap_or_else(|e| panic!("{e}"));
    let text = std::fs::read_to_string(dir.join("timeseries.csv")).expect("timeseries.csv");
    let (mut q, mut tau) = (Vec::new(), Vec::new());
    for line in text.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().expect("number")).collect();
        // t, q_1..n, q_ref_1..n, tau_1..n, ...
        q.push(v[1..1 + n].to_vec());
        tau.push(v[1 + 2 * n..1 + 3 * n].to_vec());
    }
    (q, tau)
}

/// Instantiated and initialized with law `law` and the built-in default quintic.
fn start(c: &Fmu, p: &Fmu, law: &str, tag: &str) -> (fmi::fmi2::instance::InstanceCS, fmi::fmi2::instance::InstanceCS) {
    let (mut ctrl, mut plant) = (c.instance(&format!("ctrl-{tag}")), p.instance(&format!("plant-{tag}")));
    let ints = [
        (c.vr("controller"), c.enum_value("rmc.Controller", law)),
        (c.vr("trajectory.source"), c.enum_value("rmc.TrajectorySource", "quintic")),
    ];
    init(&mut ctrl, &ints, &[]);
    init(&mut plant, &[], &[]);
    (ctrl, plant)
}

/// The closed loop through the fmi crate equals rmc sim to 1e-9 (rad; N·m relative to max(1, |τ|)):
/// the same rmc-core code on the same numbers, with the FMU's built-in default quintic as the reference
/// (the same samples at t = k T_c). 1e-9 is the bound; a one-tick shift shows at 1e-6.
#[test]
fn closed_loop_equals_rmc_sim() {
    let (c, p) = pair("loop");
    let n = c.n();
    let h = c.step_size();
    for law in ["computed-torque", "pd-gravity", "adaptive"] {
        let (q_sim, tau_sim) = rmc_sim(law, n);
        let (mut ctrl, mut plant) = start(&c, &p, law, law);
        let mut lp = Loop::new(&c, &p, n);
        let (mut dq, mut dtau) = (0.0f64, 0.0f64);
        for k in 0..q_sim.len() {
            lp.step(&mut ctrl, &mut plant, k as f64 * h, h);
            for i in 0..n {
                dq = dq.max((lp.y[i] - q_sim[k][i]).abs());
                dtau = dtau.max((lp.tau[i] - tau_sim[k][i]).abs() / tau_sim[k][i].abs().max(1.0));
            }
        }
        assert!(dq <= 1e-9, "{law}: |q - q_sim| = {dq:e} rad");
        assert!(dtau <= 1e-9, "{law}: |tau - tau_sim| / max(1, |tau|) = {dtau:e}");
    }
}

/// Save at 1 s, run to 1.5 s, disturb, restore, run again: bit-identical (no tolerance); and a fresh
/// instance pair restored from the serialized blobs replays the same.
#[test]
fn state_restore_and_serialization_replay_bit_identically() {
    let (c, p) = pair("state");
    let (n, h) = (c.n(), c.step_size());
    let (mut ctrl, mut plant) = start(&c, &p, "adaptive", "s1");
    let mut lp = Loop::new(&c, &p, n);
    for k in 0..1000 {
        lp.step(&mut ctrl, &mut plant, k as f64 * h, h);
    }
    let (sc, sp) = (ctrl.get_fmu_state().expect("get state"), plant.get_fmu_state().expect("get state"));
    let (bc, bp) =
        (ctrl.serialize_fmu_state(&sc).expect("serialize"), plant.serialize_fmu_state(&sp).expect("serialize"));
    let run =
        |ctrl: &mut fmi::fmi2::instance::InstanceCS, plant: &mut fmi::fmi2::instance::InstanceCS, lp: &mut Loop| {
            let mut out = Vec::new();
            for k in 1000..1500 {
                lp.step(ctrl, plant, k as f64 * h, h);
                out.extend_from_slice(&lp.y);
                out.extend_from_slice(&lp.tau);
            }
            out
        };
    let a = run(&mut ctrl, &mut plant, &mut lp);
    // disturb: a 0.5 N·m torque kick for 20 ms (10 N·m makes the light wrist leave its limits: Discard)
    for k in 1500..1520 {
        plant.set_real(&lp.p_tau, &vec![0.5; n]).expect("kick");
        plant.do_step(k as f64 * h, h, true).expect("step");
        ctrl.do_step(k as f64 * h, h, true).expect("step");
    }
    ctrl.set_fmu_state(&sc).ok().expect("restore controller");
    plant.set_fmu_state(&sp).ok().expect("restore plant");
    let b = run(&mut ctrl, &mut plant, &mut lp);
    assert!(a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()), "restored replay differs");
    let (mut ctrl2, mut plant2) = start(&c, &p, "adaptive", "s2");
    let (dc, dp) = (
        ctrl2.deserialize_fmu_state(&bc).expect("deserialize"),
        plant2.deserialize_fmu_state(&bp).expect("deserialize"),
    );
    ctrl2.set_fmu_state(&dc).ok().expect("restore the deserialized controller state");
    plant2.set_fmu_state(&dp).ok().expect("restore the deserialized plant state");
    let mut lp2 = Loop::new(&c, &p, n);
    let d = run(&mut ctrl2, &mut plant2, &mut lp2);
    assert!(a.iter().zip(&d).all(|(x, y)| x.to_bits() == y.to_bits()), "deserialized replay differs");
    // garbage: random, truncated, the other FMU's blob; each refused, the instance reset and usable again
    let mut garbage: Vec<Vec<u8>> = vec![vec![0u8; 1], bc[..bc.len() / 2].to_vec(), bp.clone()];
    garbage.push((0..bc.len()).map(|i| (i * 7919 % 251) as u8).collect());
    for (i, blob) in garbage.iter().enumerate() {
        assert!(ctrl2.deserialize_fmu_state(blob).is_err(), "garbage blob {i} accepted");
        ctrl2.reset().expect("reset after a refused blob");
        init(&mut ctrl2, &[(c.vr("controller"), c.enum_value("rmc.Controller", "adaptive"))], &[]);
    }
}

fn is_error(r: Result<fmi::fmi2::Fmi2Res, Fmi2Error>) -> bool {
    matches!(r, Err(Fmi2Error::Error) | Err(Fmi2Error::Discard))
}

/// NaN input, unknown value reference, a fixed parameter after initialization, a step h ≤ 0: each an
/// error status (Discard allowed for the NaN), never a crash; after fmi2Reset the instance runs again.
#[test]
fn bad_calls_are_refused() {
    let (c, _p) = pair("bad");
    let h = c.step_size();
    let law = c.enum_value("rmc.Controller", "computed-torque");
    let mut ctrl = c.instance("bad");
    init(&mut ctrl, &[(c.vr("controller"), law)], &[]);
    let reinit = |ctrl: &mut fmi::fmi2::instance::InstanceCS| {
        ctrl.reset().expect("reset");
        init(ctrl, &[(c.vr("controller"), law)], &[]);
    };
    let q1 = c.vr("q[1]");
    let mut before = [0.0];
    ctrl.get_real(&[q1], &mut before).expect("get");
    assert!(is_error(ctrl.set_real(&[q1], &[f64::NAN])), "NaN accepted");
    reinit(&mut ctrl);
    let mut after = [0.0];
    ctrl.get_real(&[q1], &mut after).expect("get");
    assert_eq!(before[0].to_bits(), after[0].to_bits(), "NaN was taken");
    assert!(is_error(ctrl.set_real(&[u32::MAX - 7], &[1.0])), "unknown vr accepted");
    reinit(&mut ctrl);
    assert!(is_error(ctrl.set_integer(&[c.vr("controller")], &[law])), "fixed parameter set after init");
    reinit(&mut ctrl);
    assert!(is_error(ctrl.do_step(0.0, 0.0, true)), "h = 0 accepted");
    reinit(&mut ctrl);
    assert!(is_error(ctrl.do_step(0.0, -h, true)), "h < 0 accepted");
    reinit(&mut ctrl);
    assert!(ctrl.do_step(0.0, h, true).is_ok(), "a good step after the errors");
}
