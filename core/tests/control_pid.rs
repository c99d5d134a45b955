//! Evidence for PID (`pid`, core/src/control/pid.rs) and its anti-windup (core/src/control/antiwindup.rs):
//! the integral removes an unknown gravity torque, bumpless activation, every anti-windup scheme bounds
//! the integral under a saturation that persists and cuts the overshoot after one that ends, and
//! allocation-free output/commit.
use nalgebra::{Matrix3, Vector3};
use rmc_core::control::{Controller, ControllerConfig, Input, LawKind, LawState};
use rmc_core::plant::{Plant, PlantConfig};
use rmc_core::*;

mod common;
use common::ur5;

#[global_allocator]
static GLOBAL: rmc_test_support::Counting = rmc_test_support::Counting;
use rmc_test_support::allocations;

const SCHEMES: [&str; 4] = ["back-calculation", "clamping", "conditional", "none"];

/// One joint about `axis`, a 1 kg point-like link 0.5 m out along x, under `gravity`, with viscous
/// friction `viscous` (N·m·s/rad).
fn one_joint(axis: Vector3<f64>, gravity: Vector3<f64>, effort: f64, viscous: f64) -> Model {
    let body = Inertia::from_com(1.0, Vector3::new(0.5, 0.0, 0.0), Matrix3::from_diagonal(&Vector3::repeat(1e-3)));
    ModelBuilder::new("one")
        .gravity(gravity)
        .joint("j", JointKind::Revolute, axis, Se3::identity(), body)
        .unwrap()
        .limits(JointLimits { lower: -10.0, upper: 10.0, velocity: 100.0, effort })
        .friction(Friction { viscous, ..Default::default() })
        .build()
        .unwrap()
}

fn config(n: usize, set: &[(&str, &[f64])]) -> ControllerConfig {
    let mut c = ControllerConfig::new(LawKind::Pid, n, 1000.0);
    for (k, v) in set {
        c.params.set(k, v).unwrap();
    }
    c
}

fn integral(c: &Controller) -> Vec<f64> {
    match &c.state().law {
        Some(LawState::Pid(s)) => s.integral.iter().map(|i| i.s).collect(),
        other => panic!("{other:?}"),
    }
}

/// Regulation to `q_ref` from rest at `q0` against the plant `plant_model`; returns the positions and the
/// integral states per tick.
fn regulate(
    plant_model: &Model,
    ctrl: &mut Controller,
    q0: &[f64],
    q_ref: &[f64],
    ticks: usize,
) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let n = plant_model.nv();
    let mut plant = Plant::new(plant_model, PlantConfig::default(), q0).unwrap();
    let (mut q, mut qd, z) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let (mut qs, mut integrals) = (vec![], vec![]);
    for k in 0..ticks {
        plant.measure_into(&mut q, &mut qd).unwrap();
        let input = Input { q: &q, qd: &qd, q_ref, qd_ref: &z, qdd_ref: &z, task: None };
        if k == 0 {
            ctrl.activate(&input).unwrap();
        }
        let tau = ctrl.step(&input).unwrap().tau.as_slice().to_vec();
        qs.push(q.clone());
        integrals.push(integral(ctrl));
        plant.step(&tau, ctrl.period()).unwrap();
    }
    (qs, integrals)
}

#[test]
fn model_free_pid_removes_an_unknown_gravity_error() {
    // The controller's model has no gravity at all (ĝ ≡ 0, so even the preload is zero): the UR5 held at
    // q_d from rest sags, and the integral has to learn the whole gravity torque. PD (K_I = 0) settles
    // where K_P q̃ = g(q) (the static balance, checked to 1e-6 relative after 6 s: its slowest pole is
    // ≥ 10 rad/s); PID returns to q_d, within 1e-6 rad after 6 s (its slowest poles, ω/3 ≈ 7 rad/s, have
    // decayed by e⁻⁴⁰ from a sag of 0.04 rad; measured 3e-14).
    let plant_model = ur5();
    let mut edit = plant_model.edit();
    edit.set_gravity(Vector3::zeros());
    let blind = edit.finish().unwrap();
    let n = plant_model.nv();
    let q_d = vec![0.0, -1.0, 1.0, -1.0, 0.5, 0.0];
    let mut pid = Controller::configure(&blind, &config(n, &[("gravity", &[0.0])])).unwrap();
    let (qs, _) = regulate(&plant_model, &mut pid, &q_d, &q_d, 6000);
    let last = qs.last().unwrap();
    let sag = qs.iter().map(|q| (0..n).map(|i| (q[i] - q_d[i]).abs()).fold(0.0, f64::max)).fold(0.0, f64::max);
    let err = (0..n).map(|i| (last[i] - q_d[i]).abs()).fold(0.0, f64::max);
    eprintln!("PID, gravity unknown: largest sag {sag:.3e} rad, final error {err:.3e} rad");
    assert!(sag > 1e-2, "gravity must pull the arm away first ({sag})");
    assert!(err < 1e-6, "{err}");

    let mut pd = Controller::configure(&blind, &config(n, &[("gravity", &[0.0]), ("Ki", &[0.0])])).unwrap();
    let (qs, _) = regulate(&plant_model, &mut pd, &q_d, &q_d, 6000);
    let last = qs.last().unwrap();
    let kp: Vec<f64> = pd.params().resolved().find(|(s, _)| s.key == "Kp").and_then(|(_, v)| v).unwrap().to_vec();
    let mut ws = Workspace::new(&plant_model);
    let g = gravity(&plant_model, &mut ws, last).unwrap();
    let pd_err = (0..n).map(|i| (last[i] - q_d[i]).abs()).fold(0.0, f64::max);
    for i in 0..n {
        let balance = kp[i] * (q_d[i] - last[i]);
        assert!((balance - g[i]).abs() <= 1e-6 * g.amax().max(1.0), "joint {}: K_P q̃ = {balance}, g = {}", i + 1, g[i]);
    }
    eprintln!("PD, gravity unknown: static error {pd_err:.3e} rad");
    assert!(pd_err > 1e3 * err);
}

#[test]
fn activation_is_bumpless() {
    // At rest on the reference, the first command is ĝ(q) exactly (bit for bit: the feedback terms are
    // zero and the preloaded integral is ĝ(q)), with or without the gravity model.
    let model = ur5();
    let n = model.nv();
    let q = vec![0.3, -1.0, 1.2, -0.7, 0.5, 0.1];
    let z = vec![0.0; n];
    let mut ws = Workspace::new(&model);
    let g = gravity(&model, &mut ws, &q).unwrap().clone();
    for gravity in [0.0, 1.0] {
        let mut c = Controller::configure(&model, &config(n, &[("gravity", &[gravity])])).unwrap();
        let input = Input { q: &q, qd: &z, q_ref: &q, qd_ref: &z, qdd_ref: &z, task: None };
        c.activate(&input).unwrap();
        assert_eq!(c.output(&input).unwrap().tau_law, g, "gravity = {gravity}");
    }
}

#[test]
fn each_anti_windup_scheme_bounds_the_integral_under_saturation() {
    // A pendulum (1 kg at 0.5 m, gravity torque up to 4.9 N·m, viscous friction 1 N·m·s/rad so that it
    // comes to rest) asked to hold the link horizontal with a 2 N·m torque limit: it cannot, it settles
    // where gravity balances the limit, the command stays saturated and the error stays large. Model-free
    // PID: without anti-windup the integral grows by K_I q̃ per second without end; with each scheme it
    // stops (clamping, conditional: held exactly; back-calculation: at its fixed point
    // s* = u_sat − K_P q̃ + T_t K_I q̃, which follows the pendulum's last creep towards rest, e^{−ζω t} with
    // ζω ≈ 2/s: its change between 8 s and 12 s is below 1e-4 N·m, against 2300 N·m without anti-windup).
    let model = one_joint(Vector3::y(), Vector3::new(0.0, 0.0, -9.81), 2.0, 1.0);
    let (q0, q_d) = ([std::f64::consts::FRAC_PI_2], [0.0]);
    for (k, name) in SCHEMES.iter().enumerate() {
        let mut c =
            Controller::configure(&model, &config(1, &[("gravity", &[0.0]), ("anti_windup", &[k as f64])])).unwrap();
        let (qs, integrals) = regulate(&model, &mut c, &q0, &q_d, 12001);
        let (mid, end) = (integrals[8000][0], integrals[12000][0]);
        let e = q_d[0] - qs[12000][0];
        eprintln!("{name}: integral {mid:.6} N·m at 8 s, {end:.6} N·m at 12 s, error {e:.4} rad");
        assert!(e.abs() > 0.5, "{name}: the pendulum must stay stuck");
        let param = |key: &str| c.params().resolved().find(|(s, _)| s.key == key).and_then(|(_, v)| v).unwrap()[0];
        let (kp, ki, tt) = (param("Kp"), param("Ki"), param("Tt"));
        match *name {
            "none" => {
                // grows at K_I q̃ per second (to 1e-6 relative: q̃ is constant at rest)
                let rate = (end - mid) / 4.0;
                assert!((rate - ki * e).abs() < 1e-6 * (ki * e).abs(), "rate {rate} vs K_I q̃ = {}", ki * e);
            }
            "back-calculation" => {
                // u = K_P q̃ + s + (h/2) K_I q̃ saturated at −2 N·m: x + Δ/T_t = 0 at s*
                let fixed = -2.0 - kp * e - 0.5e-3 * ki * e + tt * ki * e;
                assert!((end - mid).abs() < 1e-4, "{name}: {mid} → {end}");
                assert!((end - fixed).abs() < 1e-4, "{name}: {end} vs s* = {fixed}");
            }
            _ => {
                // saturated from the first tick on: the preload ĝ(q0) is never changed
                assert!(integrals.iter().all(|s| s[0] == integrals[0][0]), "{name}: {} → {end}", integrals[0][0]);
            }
        }
    }
}

#[test]
fn anti_windup_cuts_the_overshoot_after_saturation() {
    // A 1 rad step of a joint about the vertical axis (inertia 0.251 kg·m²) with a 2 N·m torque limit: the
    // integral winds up while the command is saturated and, without anti-windup, throws the joint past
    // the target. Each scheme must at least halve the overshoot (measured margins are larger, printed).
    let model = one_joint(Vector3::z(), Vector3::new(0.0, 0.0, -9.81), 2.0, 0.0);
    let overshoot = |k: usize| {
        let mut c =
            Controller::configure(&model, &config(1, &[("gravity", &[0.0]), ("anti_windup", &[k as f64])])).unwrap();
        let (qs, _) = regulate(&model, &mut c, &[0.0], &[1.0], 4000);
        qs.iter().map(|q| q[0] - 1.0).fold(0.0, f64::max)
    };
    let none = overshoot(3);
    assert!(none > 1e-2, "{none}");
    for (k, name) in SCHEMES.iter().enumerate().take(3) {
        let o = overshoot(k);
        eprintln!("{name}: overshoot {o:.4} rad, {none:.4} rad without");
        assert!(o < 0.5 * none, "{name}: {o} vs {none}");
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
    for gravity in [0.0, 1.0] {
        for k in 0..SCHEMES.len() {
            let mut c =
                Controller::configure(&model, &config(n, &[("gravity", &[gravity]), ("anti_windup", &[k as f64])]))
                    .unwrap();
            c.activate(&input).unwrap();
            for _ in 0..3 {
                assert_eq!(allocations(|| c.output(&input).map(|_| ())), 0, "output");
                assert_eq!(allocations(|| c.commit(&input)), 0, "commit");
                assert_eq!(allocations(|| c.step(&input).map(|_| ())), 0, "step");
            }
        }
    }
    assert!(allocations(|| vec![1u8; 16]) >= 1);
}
