//! Slotine–Li adaptive control: evidence that the estimate does what the theory says.
use nalgebra::{DMatrix, DVector, Matrix3, Matrix4};
use rmc_core::control::adaptive::{project, Adaptive, ParamLayout, RegressorInput};
use rmc_core::control::{ControlLaw, Controller, ControllerConfig, ControllerState, LawKind, LawState, Setup};
use rmc_core::plant::{Plant, PlantConfig};
use rmc_core::simulation::{ClosedLoop, ReferenceSource};
use rmc_core::*;

mod common;
use common::{band, input, inputs, panda, payload, q_start, sine, wrong_model};

#[global_allocator]
static GLOBAL: rmc_test_support::Counting = rmc_test_support::Counting;
use rmc_test_support::allocations;

fn run(
    model: &Model,
    ctrl_model: &Model,
    law: LawKind,
    cfg: PlantConfig,
    reference: &dyn simulation::ReferenceSource,
    ticks: u64,
) -> simulation::Summary {
    let plant = Plant::new(model, cfg, &q_start(model)).unwrap();
    let ctrl = Controller::configure(ctrl_model, &ControllerConfig::new(law, model.nv(), 1000.0)).unwrap();
    let mut cl = ClosedLoop::new(plant, ctrl, reference, 0).unwrap();
    cl.run(ticks, |_| {}).unwrap()
}

fn pi_hat(ctrl: &Controller) -> Vec<f64> {
    match ctrl.state().law.as_ref() {
        Some(LawState::Adaptive(s)) => s.pi_hat().to_vec(),
        other => panic!("not an adaptive state: {other:?}"),
    }
}

/// The plant of the Lyapunov check: the Panda with smooth Coulomb friction, viscous friction and armature.
fn panda_with_drives() -> Model {
    let m = panda();
    let mut edit = m.edit();
    for i in 0..m.nv() {
        *edit.friction_mut(i) = Friction {
            viscous: 0.5 - 0.05 * i as f64,
            coulomb: 0.8 - 0.08 * i as f64,
            stribeck: None,
            sign: SignModel::Smooth { velocity: 0.05 },
        };
        edit.drive_mut(i).armature = 0.05 - 0.005 * i as f64;
    }
    edit.finish().unwrap()
}

/// `V_k = ½ s_kᵀ M(q_k) s_k + ½ π̃_kᵀ K_π π̃_k` along a run at `rate_hz` (true `M` with payload and
/// armature, `π̃_k` of the estimate used at tick `k`): `(V_0, V_end, Σ increases, largest increase / V)`.
fn lyapunov_run(rate_hz: f64) -> (f64, f64, f64, f64) {
    let model = panda_with_drives();
    let n = model.nv();
    let mut edit = wrong_model(&model, 0.2).edit();
    for i in 0..n {
        edit.drive_mut(i).armature *= 1.2;
    }
    let ctrl_model = edit.finish().unwrap();
    let reference = sine(&model, 0.3, 0.5);
    let mut c = ControllerConfig::new(LawKind::Adaptive, n, rate_hz);
    // the textbook law: the projection is not a step in the K_π metric
    c.params.set("projection", &[0.0]).unwrap();
    // the textbook regressor (the default takes the Coulomb column's sign of q̇_d) and no robust term
    // or leakage, which only lower V further but are not part of V̇ = −sᵀ K_D s
    c.params.set("friction_velocity", &[1.0]).unwrap();
    // nothing but the law: the soft stops of the [common] layer push with torques outside the theory
    c.common.set("soft_stop_margin", &[0.0]).unwrap();
    let mut params = c.params.clone();
    let law = Adaptive::configure(
        &Setup { model: &ctrl_model, period: 1.0 / rate_hz, trajectory: None, gain_scheduling: false },
        &mut params,
    )
    .unwrap();
    assert!(law.layout.friction && law.layout.armature, "friction and armature are estimated");
    let plant =
        Plant::new(&model, PlantConfig { payload: Some(payload(&model)), ..Default::default() }, &q_start(&model))
            .unwrap();
    let truth = plant.model().clone();
    let pi_true = law.layout.params_of(&truth);
    let mut cl = ClosedLoop::new(plant, Controller::configure(&ctrl_model, &c).unwrap(), &reference, 0).unwrap();
    let mut ws = Workspace::new(&truth);
    let mut pi_k = law.pi_0.clone();
    let (mut prev, mut v0, mut up, mut worst) = (f64::NAN, f64::NAN, 0.0, 0.0f64);
    for k in 0..(10.0 * rate_hz) as u64 {
        let q = cl.plant.state().q.clone();
        cl.tick().unwrap();
        let s = cl.controller.last_output().sliding.clone();
        let m = crba(&truth, &mut ws, &q).unwrap().clone();
        let mut v = 0.0;
        for i in 0..n {
            v += 0.5 * s[i] * s[i] * truth.joints()[i].drive().armature;
            for j in 0..n {
                v += 0.5 * s[i] * m[(i, j)] * s[j];
            }
        }
        v += (0..pi_true.len()).map(|j| 0.5 * (pi_k[j] - pi_true[j]).powi(2) / law.gamma[j]).sum::<f64>();
        if k == 0 {
            v0 = v;
        } else if v > prev {
            up += v - prev;
            worst = worst.max((v - prev) / prev);
        }
        prev = v;
        pi_k = pi_hat(&cl.controller);
    }
    (v0, prev, up, worst)
}

/// Slotine–Li's `V = ½ sᵀ M s + ½ π̃ᵀ K_π π̃` has `V̇ = −sᵀ K_D s ≤ 0`: sampled, it decreases up to
/// discretization (exact measurements, friction and armature in the regressor and in the plant).
#[test]
fn lyapunov_function_is_non_increasing_up_to_discretization() {
    let (v0, v_end, up, worst) = lyapunov_run(1000.0);
    let (_, _, up_fast, _) = lyapunov_run(2000.0);
    eprintln!(
        "V: {v0:.4e} → {v_end:.4e}; increases sum {up:.2e} (1 kHz), {up_fast:.2e} (2 kHz); largest {worst:.2e} V"
    );
    assert!(v_end < v0, "V decreased overall");
    // the increases are discretization: ≤ 1e-3 of the decrease (≈ 1.3e-4 seen), none above 1e-4 V
    // (≈ 6e-6 seen), and they shrink with the sample time
    assert!(up <= 1e-3 * (v0 - v_end), "{up:e} vs {:e}", v0 - v_end);
    assert!(worst <= 1e-4, "{worst:e}");
    assert!(up_fast < up, "{up_fast:e} vs {up:e}");
}

/// `q_i(t) = q_start_i + σ_i Σ_k a_k (1 − cos(2π f_ik t))`: three sines per joint at frequencies
/// distinct across joints (0.11 … 0.9 Hz), amplitude ≤ 0.3 rad in total.
fn multisine(model: &Model) -> impl Fn(f64, &mut [f64], &mut [f64], &mut [f64]) {
    let q0 = q_start(model);
    let n = model.nv();
    let sign: Vec<f64> =
        (0..n).map(|i| if band(model, i).1 - q0[i] >= q0[i] - band(model, i).0 { 1.0 } else { -1.0 }).collect();
    let comps: Vec<[(f64, f64); 3]> = (0..n)
        .map(|i| {
            let s = 1.0 + 0.13 * i as f64;
            [(0.15, 0.11 * s), (0.1, 0.29 * s), (0.05, 0.47 * s)]
        })
        .collect();
    move |t, q, qd, qdd| {
        for i in 0..q.len() {
            let (mut p, mut v, mut a) = (0.0, 0.0, 0.0);
            for (amp, f) in comps[i] {
                let w = 2.0 * std::f64::consts::PI * f;
                p += amp * (1.0 - (w * t).cos());
                v += amp * w * (w * t).sin();
                a += amp * w * w * (w * t).cos();
            }
            q[i] = q0[i] + sign[i] * p;
            qd[i] = sign[i] * v;
            qdd[i] = sign[i] * a;
        }
    }
}

/// `Y_stack` of the full parameter layout at `count` samples of `reference`, `dt` apart (`q̇_r = q̇_d`,
/// `q̈_r = q̈_d`: the torque the trajectory needs is `Y_stack π`).
fn regressor_stack(
    model: &Model,
    layout: &ParamLayout,
    reference: &dyn ReferenceSource,
    count: usize,
    t0: f64,
    dt: f64,
) -> DMatrix<f64> {
    let n = model.nv();
    let mut ws = Workspace::new(model);
    let mut y = DMatrix::zeros(n, layout.len());
    let mut stack = DMatrix::zeros(count * n, layout.len());
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for k in 0..count {
        reference.sample(t0 + dt * k as f64, &mut q, &mut qd, &mut qdd);
        layout
            .regressor_into(model, &mut ws, &RegressorInput { q: &q, qd: &qd, qd_r: &qd, qdd_r: &qdd }, &mut y)
            .unwrap();
        stack.rows_mut(k * n, n).copy_from(&y);
    }
    stack
}

/// `‖Y_stack (π̂ − π)‖ / ‖Y_stack π‖`.
fn torque_prediction_error(stack: &DMatrix<f64>, pi_hat: &[f64], pi: &[f64]) -> f64 {
    let d = DVector::from_iterator(pi.len(), pi_hat.iter().zip(pi).map(|(a, b)| a - b));
    (stack * d).norm() / (stack * DVector::from_column_slice(pi)).norm()
}

/// On a multi-sine that excites the arm, `π̂` converges in the directions the trajectory identifies
/// (`π̂ → π` itself is not identifiable: the base parameters are): the torque `Y_stack π̂` predicted over
/// the whole trajectory approaches `Y_stack π`.
#[test]
fn base_parameters_converge_on_an_exciting_trajectory() {
    let model = panda();
    let n = model.nv();
    let ctrl_model = wrong_model(&model, 0.2);
    let reference = multisine(&model);
    let plant =
        Plant::new(&model, PlantConfig { payload: Some(payload(&model)), ..Default::default() }, &q_start(&model))
            .unwrap();
    let pi = ParamLayout { n, friction: true, armature: true }.params_of(plant.model());
    let ctrl = Controller::configure(&ctrl_model, &ControllerConfig::new(LawKind::Adaptive, n, 1000.0)).unwrap();
    let layout = ParamLayout { n, friction: true, armature: true };
    // 400 samples 0.25 s apart: 100 s of the trajectory, longer than its slowest period (9 s)
    let stack = regressor_stack(&model, &layout, &reference, 400, 0.0, 0.25);
    let r0 = torque_prediction_error(&stack, &layout.params_of(&ctrl_model), &pi);
    let mut cl = ClosedLoop::new(plant, ctrl, &reference, 0).unwrap();
    let mut r = Vec::new();
    for _ in 0..4 {
        cl.run(10_000, |_| {}).unwrap();
        r.push(torque_prediction_error(&stack, &pi_hat(&cl.controller), &pi));
    }
    eprintln!("relative torque prediction error: {r0:.3e} at start, {r:?} at 10, 20, 30, 40 s");
    // 6.5 % → 0.34 % seen; bounds with 2× margin
    assert!(r[1] < 0.2 * r0 && r[3] < 0.1 * r0, "{r0:e} → {r:?}");
    assert!(r[3] < r[0], "still converging: {r:?}");
}

/// With 20 % model error and an unknown 1.5 kg payload, along a sine (no excitation needed): the tracking
/// error converges and the torque `Y π̂` approaches `Y π` along the trajectory.
#[test]
fn tracking_converges_with_model_error_and_payload() {
    let model = panda();
    let n = model.nv();
    let ctrl_model = wrong_model(&model, 0.2);
    let reference = sine(&model, 0.3, 0.5);
    let plant =
        Plant::new(&model, PlantConfig { payload: Some(payload(&model)), ..Default::default() }, &q_start(&model))
            .unwrap();
    let layout = ParamLayout { n, friction: true, armature: true };
    let pi = layout.params_of(plant.model());
    // one period (2 s) of the trajectory, 100 samples
    let stack = regressor_stack(&model, &layout, &reference, 100, 0.0, 0.02);
    let r0 = torque_prediction_error(&stack, &layout.params_of(&ctrl_model), &pi);
    let ctrl = Controller::configure(&ctrl_model, &ControllerConfig::new(LawKind::Adaptive, n, 1000.0)).unwrap();
    let mut cl = ClosedLoop::new(plant, ctrl, &reference, 0).unwrap();
    let mut window_max = vec![0.0f64; 15];
    cl.run(30_000, |rec| {
        let w = ((rec.t / 2.0) as usize).min(14);
        window_max[w] = window_max[w].max(rec.error);
    })
    .unwrap();
    let r_end = torque_prediction_error(&stack, &pi_hat(&cl.controller), &pi);
    eprintln!("max error per 2 s: {window_max:?}; torque prediction error {r0:.3e} → {r_end:.3e}");
    // the error shrinks in every period (2 s) and is ≈ 10× below the first period's after 30 s (bound
    // 0.15×); the tail is slow: what is left lies along weakly excited directions, mostly on joint 3,
    // whose default gains the coupling bound keeps low (ω ≈ 3 rad/s)
    for w in window_max.windows(2) {
        assert!(w[1] < w[0], "{window_max:?}");
    }
    assert!(window_max[14] < 0.15 * window_max[0], "{window_max:?}");
    // Y π̂ → Y π along the trajectory: ≥ 5× closer than at the start
    assert!(r_end < 0.2 * r0, "{r0:e} → {r_end:e}");
}

/// The sine run of the issue (`A = 0.3`, 0.5 Hz, 10 s, model error 0.2, payload 1.5 kg): adaptation beats
/// computed torque with the same wrong model.
#[test]
fn beats_computed_torque_with_the_same_wrong_model() {
    let model = panda();
    let ctrl_model = wrong_model(&model, 0.2);
    let cfg = PlantConfig { payload: Some(payload(&model)), ..Default::default() };
    let reference = sine(&model, 0.3, 0.5);
    let ct = run(&model, &ctrl_model, LawKind::ComputedTorque, cfg.clone(), &reference, 10_000);
    let ad = run(&model, &ctrl_model, LawKind::Adaptive, cfg, &reference, 10_000);
    eprintln!("rms error: computed torque {:.3e}, adaptive {:.3e}", ct.rms_error, ad.rms_error);
    // lower, with margin: half (≈ 0.2× seen)
    assert!(ad.rms_error < 0.5 * ct.rms_error, "adaptive {ad:?} vs computed torque {ct:?}");
    assert_eq!(ad.saturated_steps, 0);
}

/// The pseudo-inertia `J = [[½ tr(I_o) 1 − I_o, h], [hᵀ, m]]` of one body's 10 parameters.
fn pseudo_inertia(p: &[f64]) -> Matrix4<f64> {
    let i_o = Matrix3::new(p[4], p[5], p[7], p[5], p[6], p[8], p[7], p[8], p[9]);
    let sigma = Matrix3::identity() * (0.5 * i_o.trace()) - i_o;
    let mut j = Matrix4::zeros();
    j.fixed_view_mut::<3, 3>(0, 0).copy_from(&sigma);
    for r in 0..3 {
        j[(r, 3)] = p[1 + r];
        j[(3, r)] = p[1 + r];
    }
    j[(3, 3)] = p[0];
    j
}

#[test]
fn projection_makes_every_body_physically_consistent() {
    let model = panda();
    let n = model.nv();
    let layout = ParamLayout { n, friction: true, armature: true };
    let pi0 = layout.params_of(&model);
    // consistent parameters are left exactly as they are
    let mut same = pi0.clone();
    project(&layout, &mut same);
    assert_eq!(same, pi0);
    let mut x = 0x9e37_79b9_7f4a_7c15u64;
    let mut rnd = move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    for _ in 0..200 {
        // perturb every parameter by up to ±150 % of its body's scale: most bodies become inconsistent
        let mut pi = pi0.clone();
        for (b, body) in pi[..10 * n].chunks_exact_mut(10).enumerate() {
            let m = model.bodies()[b].mass;
            for (k, v) in body.iter_mut().enumerate() {
                let scale = [m, 0.1 * m, 0.01 * m][match k {
                    0 => 0,
                    1..=3 => 1,
                    _ => 2,
                }];
                *v += 1.5 * scale * rnd();
            }
        }
        for v in &mut pi[10 * n..] {
            *v = rnd();
        }
        let mut projected = pi.clone();
        let count = allocations(|| project(&layout, &mut projected));
        assert_eq!(count, 0, "project allocated");
        for b in 0..n {
            let j = pseudo_inertia(&projected[10 * b..10 * b + 10]);
            let lmin = j.symmetric_eigenvalues().min();
            // J ⪰ 0 up to rounding of the eigen-decomposition (1e-12 of its norm)
            assert!(lmin >= -1e-12 * j.norm(), "body {b}: λ_min(J) = {lmin:e}");
            assert!(projected[10 * b] >= -1e-12, "mass ≥ 0");
        }
        assert!(projected[10 * n..].iter().all(|v| *v >= 0.0), "friction and armature ≥ 0");
        // a projection: applying it again changes nothing beyond rounding (1e-9 of the body's scale)
        let mut twice = projected.clone();
        project(&layout, &mut twice);
        for (a, b) in twice.iter().zip(&projected) {
            assert!((a - b).abs() <= 1e-9 * (1.0 + b.abs()), "{a} vs {b}");
        }
    }
}

#[test]
fn output_and_commit_do_not_allocate() {
    let model = panda();
    let mut ctrl =
        Controller::configure(&wrong_model(&model, 0.2), &ControllerConfig::new(LawKind::Adaptive, model.nv(), 1000.0))
            .unwrap();
    let xs: Vec<[Vec<f64>; 5]> = (0..200).map(|k| inputs(&model, k)).collect();
    ctrl.activate(&input(&xs[0])).unwrap();
    let count = allocations(|| {
        for x in &xs {
            ctrl.output(&input(x)).unwrap();
            ctrl.commit(&input(x)).unwrap();
            ctrl.step(&input(x)).unwrap();
        }
    });
    assert_eq!(count, 0, "adaptive output/commit/step allocated");
    // also when the projection acts: a negative mass of the last body is repaired at every commit
    let mut state = ctrl.state().clone();
    if let Some(LawState::Adaptive(s)) = &mut state.law {
        s.pi_hat[10 * (model.nv() - 1)] = -1.0;
    }
    ctrl.restore(state).unwrap();
    let count = allocations(|| ctrl.step(&input(&xs[0])).map(|_| ()));
    assert_eq!(count, 0, "adaptive step with projection allocated");
    assert!(pi_hat(&ctrl)[10 * (model.nv() - 1)] >= 0.0, "the projection repaired the mass");
}

#[test]
fn estimate_round_trips_and_survives_reactivation() {
    let model = panda();
    let ctrl_model = wrong_model(&model, 0.2);
    let cfg = ControllerConfig::new(LawKind::Adaptive, model.nv(), 1000.0);
    let mut a = Controller::configure(&ctrl_model, &cfg).unwrap();
    let xs: Vec<[Vec<f64>; 5]> = (0..300).map(|k| inputs(&model, k)).collect();
    a.activate(&input(&xs[0])).unwrap();
    let pi_0 = pi_hat(&a);
    assert_eq!(
        pi_0,
        ParamLayout { n: model.nv(), friction: true, armature: true }.params_of(&ctrl_model),
        "π̂ starts at the model's parameters"
    );
    for x in &xs[..100] {
        a.step(&input(x)).unwrap();
    }
    let learned = pi_hat(&a);
    assert_ne!(learned, pi_0, "the estimate moved");
    // deactivate/activate keeps the estimate
    a.deactivate();
    a.activate(&input(&xs[100])).unwrap();
    assert_eq!(pi_hat(&a), learned);
    // serde (bincode 2) round trip, then both continue bit for bit
    let bytes = bincode::serde::encode_to_vec(a.state(), bincode::config::standard()).unwrap();
    let (state, _): (ControllerState, usize) =
        bincode::serde::decode_from_slice(&bytes, bincode::config::standard()).unwrap();
    assert_eq!(&state, a.state());
    let mut b = Controller::configure(&ctrl_model, &cfg).unwrap();
    b.restore(state).unwrap();
    for x in &xs[100..] {
        let ta = a.step(&input(x)).unwrap().tau.clone();
        let tb = b.step(&input(x)).unwrap().tau.clone();
        assert!(ta.iter().zip(tb.iter()).all(|(p, q)| p.to_bits() == q.to_bits()), "{ta} vs {tb}");
    }
    assert_eq!(a.state(), b.state());
    // a fresh controller starts from the model again
    let mut c = Controller::configure(&ctrl_model, &cfg).unwrap();
    c.activate(&input(&xs[0])).unwrap();
    assert_eq!(pi_hat(&c), pi_0);
}

/// An arm of tests/data/urdf (public URDFs the law was not developed on) or the Panda.
fn bundled(name: &str) -> Model {
    match name {
        "panda" => panda(),
        file => Model::from_urdf_file(
            &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data/urdf").join(format!("{file}.urdf")),
            &LoadOptions::default(),
        )
        .unwrap_or_else(|e| panic!("{name}: {e}")),
    }
}

/// `rmc sim --controller LAW --model-error 0.2 --payload KG [--trajectory sine]` as the CLI runs it: the
/// built-in run fitted to the limits, known in advance, the controller from [`ControllerSetup`].
fn cli_run(model: &Model, law: LawKind, sine: bool, payload_kg: f64) -> simulation::Summary {
    use rmc_core::control::setup::{tip_payload, ControllerSetup};
    use rmc_core::control::KnownTrajectory;
    use rmc_core::trajectory::DefaultRun;
    let run = DefaultRun::from_model(model).unwrap();
    let fit = if sine { run.sine_within_limits(model) } else { run.quintic_within_limits(model) }.unwrap();
    let traj = fit.trajectory;
    let ticks = (traj.duration() * 1000.0).round() as u64;
    let n = model.nv();
    let mut known = KnownTrajectory::default();
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for k in 0..=ticks {
        traj.sample_into(k as f64 * 1e-3, &mut q, &mut qd, &mut qdd);
        known.q.push(q.clone());
        known.qd.push(qd.clone());
        known.qdd.push(qdd.clone());
    }
    let mut setup = ControllerSetup::new(law, 1000.0);
    setup.model_error = 0.2;
    let ctrl = setup.build(model, Some(known)).unwrap();
    let cfg = PlantConfig { payload: Some(tip_payload(model, payload_kg)), ..Default::default() };
    let plant = Plant::new(model, cfg, &traj.position(0.0)).unwrap();
    let reference = move |t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]| traj.sample_into(t, q, qd, qdd);
    let mut cl = ClosedLoop::new(plant, ctrl, &reference, 0).unwrap();
    cl.run(ticks, |_| {}).unwrap()
}

/// The failure (the Kinova Jaco j2s6s200, `--model-error 0.2 --payload 1.5`: adaptive ended 2.0 rad
/// from the goal, joint 4 drifting, where computed torque ended 0.05) and its siblings: on public arms the
/// adaptive law, which starts as computed torque with the same wrong model (model damping `K_D(q) =
/// B^½ M̂(q) B^½`, `Λ = ω`), ends the quintic no worse than 2× computed torque's final error, and tracks
/// the sine better than computed torque (RMS; final error no worse than 2×: the iiwa's sine ends 1.2e-2
/// vs 9.4e-3, its RMS 1.1e-2 vs 5.7e-2).
#[test]
fn no_worse_than_computed_torque_on_public_arms_with_model_error_and_payload() {
    // payloads within each arm's class (Jaco 2.6 kg, UR10 10 kg, iiwa 7 kg, Panda 3 kg)
    for (name, kg) in [("kinova_j2s6s200", 1.5), ("ur10", 1.5), ("kuka_iiwa", 1.5), ("panda", 1.5)] {
        let model = bundled(name);
        let ct = cli_run(&model, LawKind::ComputedTorque, false, kg);
        let ad = cli_run(&model, LawKind::Adaptive, false, kg);
        let ct_sine = cli_run(&model, LawKind::ComputedTorque, true, kg);
        let ad_sine = cli_run(&model, LawKind::Adaptive, true, kg);
        eprintln!(
            "{name}: quintic final CT {:.2e} adaptive {:.2e}; sine RMS CT {:.2e} adaptive {:.2e}, final CT {:.2e} adaptive {:.2e}",
            ct.final_error,
            ad.final_error,
            ct_sine.rms_error,
            ad_sine.rms_error,
            ct_sine.final_error,
            ad_sine.final_error
        );
        // (Jaco: 2.2e-3 vs 4.7e-2 seen; before the model damping 2.03 rad)
        assert!(ad.final_error <= 2.0 * ct.final_error, "{name} quintic: {ad:?} vs {ct:?}");
        assert!(ad.final_error < 1e-2, "{name} quintic reaches the goal: {ad:?}");
        assert!(ad_sine.rms_error < ct_sine.rms_error, "{name} sine: {ad_sine:?} vs {ct_sine:?}");
        assert!(ad_sine.final_error <= 2.0 * ct_sine.final_error, "{name} sine: {ad_sine:?} vs {ct_sine:?}");
        assert!(ad.diagnosis.is_none(), "a converged run carries no warning: {ad:?}");
        assert_eq!(ad.saturated_steps_per_joint, vec![0; model.nv()]);
    }
}

/// The bounded adaptation: with the switching σ-modification an estimate pushed far from the model's
/// parameters (here an armature) (`|π̂_j − π₀_j| ≫ M₀ σ_j`) leaks back toward the bound, and within the bound it is untouched.
#[test]
fn leakage_pulls_an_estimate_back_to_its_bound_and_only_beyond_it() {
    use rmc_core::control::adaptive::leakage_weight;
    assert_eq!(leakage_weight(0.0, 3.0), 0.0);
    assert_eq!(leakage_weight(3.0, 3.0), 0.0);
    assert!((leakage_weight(4.5, 3.0) - 0.5).abs() < 1e-15);
    assert_eq!(leakage_weight(6.0, 3.0), 1.0);
    assert_eq!(leakage_weight(60.0, 3.0), 1.0);
    // continuous at both corners
    for x in [3.0, 6.0] {
        assert!((leakage_weight(x + 1e-9, 3.0) - leakage_weight(x - 1e-9, 3.0)).abs() < 1e-8);
    }
    // a controller at rest on its reference (s = 0: no gradient), one mass estimate 20 scales off
    let model = panda();
    let mut ctrl =
        Controller::configure(&model, &ControllerConfig::new(LawKind::Adaptive, model.nv(), 1000.0)).unwrap();
    let n = model.nv();
    let q = q_start(&model);
    let z = vec![0.0; n];
    let x: [Vec<f64>; 5] = [q.clone(), z.clone(), q, z.clone(), z];
    ctrl.activate(&input(&x)).unwrap();
    let ((sigma, sigma_h), bound, rate) = match ctrl.state().law.as_ref() {
        Some(LawState::Adaptive(_)) => {
            let mut p = ControllerConfig::new(LawKind::Adaptive, model.nv(), 1000.0).params;
            let law = Adaptive::configure(
                &Setup { model: &model, period: 1e-3, trajectory: None, gain_scheduling: false },
                &mut p,
            )
            .unwrap();
            ((law.sigma[10 * n], law.sigma[10 * n + 1]), law.leakage_bound, law.leakage)
        }
        other => panic!("{other:?}"),
    };
    let pi_0 = pi_hat(&ctrl);
    let mut state = ctrl.state().clone();
    if let Some(LawState::Adaptive(s)) = &mut state.law {
        // the armatures of joints 1 and 2: only clamped at 0 by the projection
        s.pi_hat[10 * n] += 20.0 * sigma;
        s.pi_hat[10 * n + 1] += 0.5 * bound * sigma_h;
    }
    ctrl.restore(state).unwrap();
    for _ in 0..5000 {
        ctrl.step(&input(&x)).unwrap();
    }
    let now = pi_hat(&ctrl);
    let off = (now[10 * n] - pi_0[10 * n]) / sigma;
    eprintln!("joint1.armature: 20 σ off → {off:.3} σ after 5 s (leakage {rate}/s, bound {bound} σ)");
    // pulled back close to the bound (the pull fades toward it), never inside it
    assert!(off > bound && off < 2.0 * bound, "{off}");
    // the estimate within the bound did not move (s = 0 and no leakage there): at most rounding
    let off_h = (now[10 * n + 1] - pi_0[10 * n + 1]) / sigma_h;
    assert!((off_h - 0.5 * bound).abs() < 1e-6, "{off_h}");
}
