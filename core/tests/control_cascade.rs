//! Evidence for independent joint control (`pid-cascade`, core/src/control/pid_cascade.rs): the
//! disturbance rejection factor, the effect of the gear ratio, anti-windup, multi-rate determinism and
//! allocation-free output/commit.
use nalgebra::{Matrix3, Vector3};
use rmc_core::control::defaults::mean_inertia_diagonal;
use rmc_core::control::pid_cascade::{default_gains, PidCascade, Structure};
use rmc_core::control::{ControlLaw, Controller, ControllerConfig, ControllerState, Input, LawKind, Setup};
use rmc_core::plant::{Plant, PlantConfig};
use rmc_core::simulation::ReferenceSource;
use rmc_core::*;

mod common;
use common::{quintic, ur5};

#[global_allocator]
static GLOBAL: rmc_test_support::Counting = rmc_test_support::Counting;
use rmc_test_support::allocations;

const STRUCTURES: [&str; 4] = ["pi", "p-pi", "p-p-pi", "pi-pi-pi"];

/// One joint about the vertical axis (gravity plays no part), rotor `i_m` behind gear `kr`.
fn one_joint(link_inertia: f64, effort: f64, kr: f64, i_m: f64) -> Model {
    let body = Inertia::from_com(1.0, Vector3::zeros(), Matrix3::from_diagonal(&Vector3::repeat(link_inertia)));
    ModelBuilder::new("one")
        .gravity(Vector3::zeros())
        .joint("j", JointKind::Revolute, Vector3::z(), Se3::identity(), body)
        .unwrap()
        .limits(JointLimits { lower: -10.0, upper: 10.0, velocity: 100.0, effort })
        .drive(Drive {
            gear_ratio: kr,
            rotor_inertia: i_m,
            armature: kr * kr * i_m,
            torque_constant: 0.0,
            ..Drive::default()
        })
        .build()
        .unwrap()
}

fn config(law: LawKind, n: usize, set: &[(&str, &[f64])]) -> ControllerConfig {
    let mut c = ControllerConfig::new(law, n, 1000.0);
    for (k, v) in set {
        c.params.set(k, v).unwrap();
    }
    c
}

/// What a run recorded per tick.
struct Trace {
    q: Vec<Vec<f64>>,
    error: Vec<f64>,
    tau: Vec<Vec<f64>>,
    saturated: usize,
}

/// A closed loop like `ClosedLoop`'s, with a disturbance torque `d(t)` added at the plant input.
fn simulate(
    model: &Model,
    ctrl: &mut Controller,
    q0: &[f64],
    reference: &dyn ReferenceSource,
    ticks: usize,
    disturbance: &dyn Fn(f64, &mut [f64]),
) -> Trace {
    let n = model.nv();
    let mut plant = Plant::new(model, PlantConfig::default(), q0).unwrap();
    let (mut q, mut qd, mut qr, mut qdr, mut qddr, mut d) =
        (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut trace = Trace { q: vec![], error: vec![], tau: vec![], saturated: 0 };
    for k in 0..ticks {
        let t = k as f64 * ctrl.period();
        plant.measure_into(&mut q, &mut qd).unwrap();
        reference.sample(t, &mut qr, &mut qdr, &mut qddr);
        let input = Input { q: &q, qd: &qd, q_ref: &qr, qd_ref: &qdr, qdd_ref: &qddr, task: None };
        if k == 0 {
            ctrl.activate(&input).unwrap();
        }
        let out = ctrl.step(&input).unwrap();
        trace.saturated += (out.saturated_count > 0) as usize;
        disturbance(t, &mut d);
        let tau: Vec<f64> = (0..n).map(|i| out.tau[i] + d[i]).collect();
        trace.error.push(q.iter().zip(&qr).map(|(a, b)| (a - b) * (a - b)).sum::<f64>().sqrt());
        trace.q.push(q.clone());
        trace.tau.push(out.tau.as_slice().to_vec());
        plant.step(&tau, ctrl.period()).unwrap();
    }
    trace
}

fn hold(q: Vec<f64>) -> impl Fn(f64, &mut [f64], &mut [f64], &mut [f64]) {
    move |_, qr, qdr, qddr| {
        qr.copy_from_slice(&q);
        qdr.fill(0.0);
        qddr.fill(0.0);
    }
}

fn x_r(model: &Model, set: &[(&str, &[f64])]) -> f64 {
    let cfg = config(LawKind::PidCascade, model.nv(), set);
    let mut params = cfg.params.clone();
    let law =
        PidCascade::configure(&Setup { model, period: 1e-3, trajectory: None, gain_scheduling: false }, &mut params)
            .unwrap();
    law.disturbance_rejection()[0]
}

#[test]
fn ramp_disturbance_leaves_the_error_the_rejection_factor_predicts() {
    // Low-frequency disturbance-to-error transfer sᵐ/X_R, motor side: a joint-side ramp d = ḋ t
    // (motor side ḋ/k_r) leaves θ_m = ḋ/(k_r X_R), i.e. θ = ḋ/(k_r² X_R) at the joint, for the structures
    // with one integrator; pi-pi-pi (three) rejects ramps and parabolas and a cubic d = c t³/6 leaves
    // θ = c/(k_r² X_R). In discrete time the steady state is exact for the one-integrator structures
    // (each tick the integral grows by h x, which must match the disturbance's increment ḋ h), so after
    // 8 s (the slowest pole ρω = 6 rad/s has decayed by e⁻⁴⁸) the tolerance is 1e-9 relative (measured
    // 1e-12: rounding); pi-pi-pi's is 1e-6 (measured 1.5e-10: its Tustin integrals of a cubic carry O(h³)
    // terms in the steady state, and its slowest poles at ω = 25 rad/s leave e⁻²⁰⁰).
    for kr in [1.0, 10.0] {
        let model = one_joint(0.2, 1e6, kr, 1e-3);
        for (k, name) in STRUCTURES.iter().enumerate() {
            let set: &[(&str, &[f64])] = &[("structure", &[k as f64]), ("gravity", &[0.0])];
            let xr = x_r(&model, set);
            let mut ctrl = Controller::configure(&model, &config(LawKind::PidCascade, 1, set)).unwrap();
            let rate = 2.0;
            let cubic = *name == "pi-pi-pi";
            let d = move |t: f64, d: &mut [f64]| d[0] = if cubic { rate * t * t * t / 6.0 } else { rate * t };
            let trace = simulate(&model, &mut ctrl, &[0.0], &hold(vec![0.0]), 8000, &d);
            let theta = trace.q.last().unwrap()[0];
            let expected = rate / (kr * kr * xr);
            let tol = if cubic { 1e-6 } else { 1e-9 };
            eprintln!("{name} k_r {kr}: θ = {theta:e}, predicted {expected:e}");
            assert!(
                (theta - expected).abs() <= tol * expected,
                "{name} k_r {kr}: θ = {theta:e}, ḋ/(k_r² X_R) = {expected:e}"
            );
        }
    }
}

#[test]
fn tracking_error_shrinks_as_the_gear_ratio_grows() {
    // The UR5 behind gears k_r = 25, 50, 100 with the same rotor (I_m = 1e-4 kg·m², armature k_r² I_m),
    // the same motor torque limit (5 N·m, joint effort 5 k_r) and the same motor-side p-pi gains (the
    // default pole placement at ω = 10 rad/s for the motor-side inertia at k_r = 25, the largest, so the
    // loops stay stable as the inertia shrinks); purely decentralized (no gravity feedforward), along a
    // fast quintic (0.5 rad in 0.5 s on every joint). The disturbance d/k_r and the variation of the
    // reflected inertia M(q)/k_r² shrink with k_r; the joint error is the motor error over k_r.
    let base = ur5();
    let n = base.nv();
    let (i_m, tau_m_max, kr_min) = (1e-4, 5.0, 25.0);
    let mbar = mean_inertia_diagonal(&base).unwrap();
    let gains: Vec<_> =
        (0..n).map(|i| default_gains(Structure::PPi, i_m + mbar[i] / (kr_min * kr_min), 10.0, 1.0).unwrap()).collect();
    let (kp, kv, tv): (Vec<f64>, Vec<f64>, Vec<f64>) = (
        gains.iter().map(|g| g.kp).collect(),
        gains.iter().map(|g| g.kv).collect(),
        gains.iter().map(|g| g.tv).collect(),
    );
    let q0 = vec![0.0, -1.0, 1.0, -1.0, 0.5, 0.0];
    let q1: Vec<f64> = q0.iter().map(|q| q + 0.5).collect();
    let reference = quintic(q0.clone(), q1, 0.5);
    let mut rms = vec![];
    for kr in [kr_min, 50.0, 100.0] {
        let mut edit = base.edit();
        for i in 0..n {
            *edit.drive_mut(i) = Drive {
                gear_ratio: kr,
                rotor_inertia: i_m,
                armature: kr * kr * i_m,
                torque_constant: 0.0,
                ..Drive::default()
            };
            edit.limits_mut(i).effort = kr * tau_m_max;
        }
        let model = edit.finish().unwrap();
        let set: &[(&str, &[f64])] =
            &[("structure", &[1.0]), ("gravity", &[0.0]), ("Kp", &kp), ("Kv", &kv), ("Tv", &tv)];
        let mut ctrl = Controller::configure(&model, &config(LawKind::PidCascade, n, set)).unwrap();
        let trace = simulate(&model, &mut ctrl, &q0, &reference, 1000, &|_, _| {});
        let r = (trace.error.iter().map(|e| e * e).sum::<f64>() / trace.error.len() as f64).sqrt();
        eprintln!(
            "k_r {kr}: rms error {r:.3e} rad, max {:.3e}, saturated ticks {}",
            trace.error.iter().copied().fold(0.0, f64::max),
            trace.saturated
        );
        assert_eq!(trace.saturated, 0, "the motor torque limit must not be what differs");
        rms.push(r);
    }
    // each doubling of k_r at least halves the rms error (the reflected disturbance alone falls as 1/k_r²)
    for w in rms.windows(2) {
        assert!(w[1] < 0.5 * w[0], "rms errors {rms:?}");
    }
}

/// A step of 1 rad on one joint (0.2 kg·m²) with a motor torque limit of 2 N·m: the loops saturate.
fn step_overshoot(structure: usize, anti_windup: usize) -> (f64, f64) {
    let model = one_joint(0.2, 2.0, 1.0, 0.0);
    let set: &[(&str, &[f64])] =
        &[("structure", &[structure as f64]), ("anti_windup", &[anti_windup as f64]), ("gravity", &[0.0])];
    let mut ctrl = Controller::configure(&model, &config(LawKind::PidCascade, 1, set)).unwrap();
    let trace = simulate(&model, &mut ctrl, &[0.0], &hold(vec![1.0]), 4000, &|_, _| {});
    let overshoot = trace.q.iter().map(|q| q[0] - 1.0).fold(0.0, f64::max);
    (overshoot, trace.saturated as f64)
}

#[test]
fn anti_windup_cuts_the_overshoot_after_saturation() {
    // With the integral winding up during the saturated acceleration, the step overshoots by its wound-up
    // excess; each anti-windup scheme must cut the overshoot at least in half (the margins measured are
    // larger, see the printout) for every structure.
    for (s, name) in STRUCTURES.iter().enumerate() {
        let (none, sat) = step_overshoot(s, 3);
        assert!(sat > 50.0, "{name}: the step must saturate ({sat} ticks)");
        for aw in 0..3 {
            let (o, _) = step_overshoot(s, aw);
            eprintln!(
                "{name}: overshoot {o:.4} rad with {}, {none:.4} rad without",
                ["back-calculation", "clamping", "conditional"][aw]
            );
            assert!(o < 0.5 * none, "{name}, anti_windup {aw}: {o} vs {none} without");
        }
    }
}

#[test]
fn multi_rate_runs_are_deterministic_across_save_and_restore() {
    // outer_divider = 2 (position loop at 500 Hz, inner loops at 1 kHz): a run saved at an odd tick (the
    // position output held in the state) and restored into a fresh controller continues bit for bit.
    let model = ur5();
    let n = model.nv();
    let q0 = vec![0.0, -1.0, 1.0, -1.0, 0.5, 0.0];
    let reference = quintic(q0.clone(), q0.iter().map(|q| q + 0.3).collect(), 1.0);
    for (k, _) in STRUCTURES.iter().enumerate() {
        let set: &[(&str, &[f64])] = &[("structure", &[k as f64]), ("outer_divider", &[2.0])];
        let cfg = config(LawKind::PidCascade, n, set);
        let mut whole = Controller::configure(&model, &cfg).unwrap();
        let mut plant = Plant::new(&model, PlantConfig::default(), &q0).unwrap();
        let (mut q, mut qd, mut qr, mut qdr, mut qddr) =
            (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut saved: Option<(Vec<u8>, rmc_core::plant::PlantState)> = None;
        let mut taus = vec![];
        for tick in 0..1200 {
            plant.measure_into(&mut q, &mut qd).unwrap();
            reference(tick as f64 * 1e-3, &mut qr, &mut qdr, &mut qddr);
            let input = Input { q: &q, qd: &qd, q_ref: &qr, qd_ref: &qdr, qdd_ref: &qddr, task: None };
            if tick == 0 {
                whole.activate(&input).unwrap();
            }
            if tick == 701 {
                saved = Some((
                    bincode::serde::encode_to_vec(whole.state(), bincode::config::standard()).unwrap(),
                    plant.state().clone(),
                ));
            }
            let tau = whole.step(&input).unwrap().tau.as_slice().to_vec();
            plant.step(&tau, 1e-3).unwrap();
            taus.push(tau);
        }
        let (bytes, plant_state) = saved.unwrap();
        let (state, _): (ControllerState, usize) =
            bincode::serde::decode_from_slice(&bytes, bincode::config::standard()).unwrap();
        let mut resumed = Controller::configure(&model, &cfg).unwrap();
        resumed.restore(state).unwrap();
        plant.set_state(plant_state).unwrap();
        for (tick, expected) in taus.iter().enumerate().skip(701) {
            plant.measure_into(&mut q, &mut qd).unwrap();
            reference(tick as f64 * 1e-3, &mut qr, &mut qdr, &mut qddr);
            let input = Input { q: &q, qd: &qd, q_ref: &qr, qd_ref: &qdr, qdd_ref: &qddr, task: None };
            let tau = resumed.step(&input).unwrap().tau.as_slice().to_vec();
            assert_eq!(&tau, expected, "structure {}, tick {tick}", STRUCTURES[k]);
            plant.step(&tau, 1e-3).unwrap();
        }
    }
}

#[test]
fn the_position_loop_output_is_held_between_outer_ticks() {
    // With outer_divider = 3 the held position output in the state changes only on ticks 0, 3, 6, ...
    let model = ur5();
    let n = model.nv();
    let q0 = vec![0.0, -1.0, 1.0, -1.0, 0.5, 0.0];
    let reference = quintic(q0.clone(), q0.iter().map(|q| q + 0.3).collect(), 1.0);
    let mut ctrl =
        Controller::configure(&model, &config(LawKind::PidCascade, n, &[("outer_divider", &[3.0])])).unwrap();
    let mut plant = Plant::new(&model, PlantConfig::default(), &q0).unwrap();
    let (mut q, mut qd, mut qr, mut qdr, mut qddr) =
        (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let held = |c: &Controller| match &c.state().law {
        Some(rmc_core::control::LawState::PidCascade(s)) => s.held.clone(),
        other => panic!("{other:?}"),
    };
    let mut before = vec![];
    for tick in 0..300u64 {
        plant.measure_into(&mut q, &mut qd).unwrap();
        reference(tick as f64 * 1e-3, &mut qr, &mut qdr, &mut qddr);
        let input = Input { q: &q, qd: &qd, q_ref: &qr, qd_ref: &qdr, qdd_ref: &qddr, task: None };
        if tick == 0 {
            ctrl.activate(&input).unwrap();
            before = held(&ctrl);
        }
        let tau = ctrl.step(&input).unwrap().tau.as_slice().to_vec();
        let after = held(&ctrl);
        if tick % 3 != 0 {
            assert_eq!(after, before, "tick {tick}");
        } else if tick > 0 {
            assert_ne!(after, before, "tick {tick}: the reference moves, so the position loop output must");
        }
        before = after;
        plant.step(&tau, 1e-3).unwrap();
    }
}

#[test]
fn output_and_commit_do_not_allocate() {
    let model = ur5();
    let n = model.nv();
    let q: Vec<f64> = (0..n).map(|i| 0.1 * i as f64 - 0.3).collect();
    let qd: Vec<f64> = (0..n).map(|i| 0.2 - 0.05 * i as f64).collect();
    let qr: Vec<f64> = q.iter().map(|x| x + 0.05).collect();
    let input = Input { q: &q, qd: &qd, q_ref: &qr, qd_ref: &qd, qdd_ref: &qd, task: None };
    for (k, name) in STRUCTURES.iter().enumerate() {
        for gravity in [0.0, 1.0] {
            let set: &[(&str, &[f64])] =
                &[("structure", &[k as f64]), ("outer_divider", &[2.0]), ("gravity", &[gravity])];
            let mut ctrl = Controller::configure(&model, &config(LawKind::PidCascade, n, set)).unwrap();
            ctrl.activate(&input).unwrap();
            for _ in 0..3 {
                assert_eq!(allocations(|| ctrl.output(&input).map(|_| ())), 0, "{name}: output");
                assert_eq!(allocations(|| ctrl.commit(&input)), 0, "{name}: commit");
                assert_eq!(allocations(|| ctrl.step(&input).map(|_| ())), 0, "{name}: step");
            }
        }
    }
    assert!(allocations(|| vec![1u8; 16]) >= 1);
}
