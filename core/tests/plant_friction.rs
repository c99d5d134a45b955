//! The plant with URDF friction: implicit joint damping, Coulomb friction as stiction, the stiffness check
//! and auto substeps, and the non-finite report (see `rmc_core::plant::dissipation` for the scheme and the
//! error bounds tested here).

mod common;

use approx::assert_relative_eq;
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;
use rmc_core::plant::{Integrator, Plant, PlantConfig, Substeps};
use rmc_core::*;

const H: f64 = 1e-3;
const INTEGRATORS: [Integrator; 2] = [Integrator::Rk4, Integrator::SemiImplicitEuler];

fn free_limits() -> JointLimits {
    JointLimits { lower: f64::NEG_INFINITY, upper: f64::INFINITY, velocity: f64::INFINITY, effort: f64::INFINITY }
}

/// One revolute joint about z, centre of mass on the axis (no bias forces): inertia `inertia` (kg·m²)
/// about the axis, no gravity, friction `f`.
fn spinner(inertia: f64, f: Friction) -> Model {
    let body = Inertia::from_com(1.0, Vector3::zeros(), Matrix3::from_diagonal(&Vector3::new(0.1, 0.1, inertia)));
    one_joint("spinner", Vector3::zeros(), "j1", Vector3::z(), body, f)
}

/// A one-revolute-joint model about `axis` under `gravity`, with free limits and friction `f`.
fn one_joint(name: &str, gravity: Vector3<f64>, joint: &str, axis: Vector3<f64>, body: Inertia, f: Friction) -> Model {
    let m = ModelBuilder::new(name)
        .gravity(gravity)
        .joint(joint, JointKind::Revolute, axis, Se3::identity(), body)
        .unwrap()
        .limits(free_limits())
        .build()
        .unwrap();
    let mut edit = m.edit();
    *edit.friction_mut(0) = f;
    edit.finish().unwrap()
}

/// A pendulum about x under gravity −z: a point-like mass `mass` at `length` along y, so that at q = 0 it
/// is horizontal and gravity pulls with `m g l` (N·m). Joint inertia about the axis `m l² + 1e-3`.
fn pendulum(mass: f64, length: f64, f: Friction) -> Model {
    let body = Inertia::from_com(mass, Vector3::new(0.0, length, 0.0), Matrix3::from_diagonal_element(1e-3));
    one_joint("pendulum", Vector3::new(0.0, 0.0, -9.81), "hinge", Vector3::x(), body, f)
}

fn viscous(d: f64) -> Friction {
    Friction { viscous: d, ..Friction::default() }
}

fn coulomb(fc: f64) -> Friction {
    Friction { coulomb: fc, ..Friction::default() }
}

fn total_energy(p: &mut Plant) -> f64 {
    let (t, u) = p.energy().unwrap();
    t + u
}

/// How much the energy may rise in a step from `v` to `v⁺` without input torque: the dissipative torque
/// `|τ_d,i| ≤ d_i |v⁺_i| + F_i`, which opposes `v⁺`, is held over the step, so on a joint whose velocity
/// reverses within it (`v_i v⁺_i < 0`) it pushes along `v_i` until the reversal, work at most
/// `h |τ_d,i| |v_i| / 2` (the velocity ramps from `v_i` through 0 to `v⁺_i`); elsewhere it only
/// dissipates (`dissipation`'s module doc). Plus RK4's conservative round-off, `1e-10` of the energy scale.
fn rise_allowance(model: &Model, v: &[f64], v_plus: &[f64], scale: f64) -> f64 {
    let held: f64 = model
        .joints()
        .iter()
        .zip(v.iter().zip(v_plus))
        .filter(|(_, (a, b))| *a * *b < 0.0)
        .map(|(j, (a, b))| {
            let f = j.friction();
            let level = f.coulomb.max(f.stribeck.map_or(0.0, |s| s.static_torque));
            0.5 * H * (f.viscous * b.abs() + level) * a.abs()
        })
        .sum();
    held + 1e-10 * scale
}

#[test]
fn free_decay_of_a_damped_joint_is_the_schemes_closed_form_within_the_derived_bound() {
    // M v̇ = −d v: exact v(t) = v0 e^{−λt}, λ = d/M. One implicit step maps v ↦ v/(1 + hλ), so
    // v_n = v0 (1 + hλ)^{−n} to round-off; ln(v_n / v(t_n)) = n (hλ − ln(1 + hλ)) ∈ [0, λ² h t_n / 2].
    // Displacement: RK4 integrates the held −λ v_{n+1} exactly, Σ = v0/λ + h v0/2; Euler gives v0/λ.
    let (inertia, v0) = (0.01, 1.0);
    for lambda in [1e1, 1e2, 1e3, 1e4, 1e5, 1e6] {
        for integrator in INTEGRATORS {
            let m = spinner(inertia, viscous(lambda * inertia));
            let mut p = Plant::new(&m, PlantConfig { integrator, ..Default::default() }, &[0.0]).unwrap();
            p.set_joint_state(&[0.0], &[v0]).unwrap();
            let x = H * lambda;
            let mut worst_scheme: f64 = 0.0;
            for n in 1..=1000 {
                p.step(&[0.0], H).unwrap();
                let v = p.state().qd[0];
                let t = n as f64 * H;
                let discrete = v0 * (1.0 + x).powi(-n);
                let exact = v0 * (-lambda * t).exp();
                if discrete > 1e-250 {
                    worst_scheme = worst_scheme.max((v / discrete - 1.0).abs());
                }
                // the bound on the scheme's error against the closed form
                if exact > 1e-250 && discrete > 1e-250 {
                    let log_err = (discrete / exact).ln();
                    assert!(log_err >= -1e-12 && log_err <= 0.5 * lambda * lambda * H * t * (1.0 + 1e-9), "λ {lambda}");
                }
                assert!(
                    v >= -1e-200 && v <= v0 / (1.0 + x) * (1.0 + 1e-12),
                    "monotone, no sign flip: λ {lambda} v {v:e}"
                );
                assert!((v - exact).abs() <= v0 / (1.0 + x) + 1e-15);
            }
            assert!(worst_scheme < 1e-10, "λ {lambda}: v_n off (1 + hλ)^-n by {worst_scheme:e}");
            let q = p.state().q[0];
            let expected = match integrator {
                Integrator::Rk4 => v0 / lambda + 0.5 * H * v0,
                Integrator::SemiImplicitEuler => v0 / lambda,
            };
            // after 1 s the remaining (1+hλ)^-1000 is below 1e-4 of the displacement even at λ = 10
            assert_relative_eq!(q, expected, max_relative = 1e-4 + (1.0 + x).powi(-1000) * 1e2);
            if lambda == 1e1 {
                // the stated accuracy at the slowest decay: 1 s, λ² h t / 2 = 5 %
                let rel = p.state().qd[0] / (v0 * (-lambda).exp()) - 1.0;
                eprintln!("{integrator:?} λ = 10 1/s, h = 1 ms: v(1 s) is {:.3} % above e^(-λt)", 100.0 * rel);
                assert!(rel > 0.0 && rel <= (0.5 * lambda * lambda * H * 1.0f64).exp_m1(), "{rel}");
            }
        }
    }
}

/// A deterministic 4-joint arm (three revolute, one prismatic, with gravity) for the stiff-damping sweep.
fn arm4() -> Model {
    let specs = [
        ([0.0, 0.0, 1.0], [0.0, 0.0, 0.1], [0.0, 0.0, 0.0], 2.0, [0.0, 0.05, 0.1], [0.02, 0.03, 0.04]),
        ([0.0, 1.0, 0.0], [0.0, 0.0, 0.3], [0.1, 0.0, 0.0], 1.5, [0.2, 0.0, 0.0], [0.01, 0.02, 0.02]),
        ([0.0, 1.0, 0.0], [0.3, 0.0, 0.0], [0.0, 0.2, 0.0], 0.5, [0.1, 0.0, 0.02], [0.005, 0.004, 0.006]),
        ([1.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, 0.0, 0.3], 0.05, [0.02, 0.0, 0.0], [2e-5, 3e-5, 4e-5]),
    ];
    let mut b = ModelBuilder::new("arm4");
    for (i, (axis, xyz, rpy, mass, com, moments)) in specs.into_iter().enumerate() {
        let kind = if i == 3 { JointKind::Prismatic } else { JointKind::Revolute };
        let body = Inertia::from_com(mass, Vector3::from(com), Matrix3::from_diagonal(&Vector3::from(moments)));
        b = b.joint(&format!("j{i}"), kind, Vector3::from(axis), Se3::from_xyz_rpy(xyz, rpy), body).unwrap();
        b = b.limits(free_limits());
    }
    b.build().unwrap()
}

/// `model` with damping `d_i = ratio · M̄_ii(q0)` on every joint (so `d/M_ii = ratio`) and Coulomb `fc`.
fn with_damping_ratio(model: &Model, q0: &[f64], ratio: f64, fc: f64) -> Model {
    let mut ws = Workspace::new(model);
    let m = crba(model, &mut ws, q0).unwrap().clone();
    let mut edit = model.edit();
    for i in 0..model.nv() {
        *edit.friction_mut(i) = Friction { viscous: ratio * m[(i, i)], coulomb: fc, ..Friction::default() };
    }
    edit.finish().unwrap()
}

#[test]
fn stiff_damping_from_1e1_to_1e6_per_second_is_stable_at_1_khz_with_default_substeps() {
    let q0 = [0.3, -0.7, 1.1, 0.05];
    let v0 = [2.0, -1.5, 3.0, 0.5];
    for ratio in [1e1, 1e2, 1e3, 1e4, 1e5, 1e6] {
        for fc in [0.0, 0.05] {
            for integrator in INTEGRATORS {
                let m = with_damping_ratio(&arm4(), &q0, ratio, fc);
                let cfg = PlantConfig { integrator, ..Default::default() };
                let mut p = Plant::new(&m, cfg, &q0).unwrap();
                let choice = p.apply_substeps(Substeps::Auto, H).unwrap();
                assert_eq!(choice.substeps, 1, "damping never raises the substeps: {choice:?}");
                if ratio * H > 1.0 {
                    let note = choice.note.as_deref().unwrap_or_default();
                    assert!(note.contains("integrated implicitly"), "{note}");
                }
                p.set_joint_state(&q0, &v0).unwrap();
                let mut e_last = total_energy(&mut p);
                let scale = e_last.abs().max(1.0);
                for _ in 0..2000 {
                    let v = p.state().qd.clone();
                    p.step(&[0.0; 4], H).unwrap();
                    let e = total_energy(&mut p);
                    let allow = rise_allowance(&m, &v, &p.state().qd, scale);
                    assert!(e <= e_last + allow, "ratio {ratio}: energy rose {e_last} → {e} (allowed {allow:e})");
                    e_last = e;
                }
                let s = p.state();
                assert!(s.q.iter().chain(&s.qd).all(|x| x.is_finite()));
                // heavily damped: the arm creeps towards its rest pose at speeds ~ gravity / damping
                let speed = s.qd.iter().fold(0.0f64, |a, v| a.max(v.abs()));
                assert!(speed < 50.0 / ratio + 1e-3, "ratio {ratio}: still moving at {speed}");
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Random arms with random stiff damping and Coulomb friction, no input torque: the mechanical energy
    /// never rises except by the held torque's bounded work at a velocity reversal ([`rise_allowance`]),
    /// and the state stays finite, at 1 kHz with auto substeps.
    #[test]
    fn energy_only_decreases_without_input_torque(
        (model, q0, v0, _a) in common::arm_and_state(),
        log_ratio in 1.0f64..6.0,
        fc in 0.0f64..0.5,
        euler in any::<bool>(),
    ) {
        let model = with_damping_ratio(&model, &q0, 10f64.powf(log_ratio), fc);
        let integrator = if euler { Integrator::SemiImplicitEuler } else { Integrator::Rk4 };
        let mut p = Plant::new(&model, PlantConfig { integrator, saturate: false, ..Default::default() }, &q0).unwrap();
        p.apply_substeps(Substeps::Auto, H).unwrap();
        p.set_joint_state(&q0, &v0).unwrap();
        let n = model.nv();
        let zero = vec![0.0; n];
        let mut e_last = total_energy(&mut p);
        let scale = e_last.abs().max(1.0);
        for _ in 0..500 {
            let v = p.state().qd.clone();
            p.step(&zero, H).unwrap();
            let e = total_energy(&mut p);
            let allow = rise_allowance(&model, &v, &p.state().qd, scale);
            prop_assert!(e <= e_last + allow, "energy rose {} → {} (allowed {:e})", e_last, e, allow);
            e_last = e;
        }
    }
}

#[test]
fn coulomb_friction_larger_than_gravity_holds_the_joint_and_a_smaller_one_lets_it_go() {
    let (mass, length) = (1.0, 0.5);
    let pull = mass * 9.81 * length; // m g l at the horizontal pose q = 0
    let inertia = mass * length * length + 1e-3;
    for integrator in INTEGRATORS {
        // held: Coulomb 1.2 × gravity's pull, and Stribeck breakaway 1.2 × above a Coulomb level of 0.8 ×
        let stribeck = Friction {
            coulomb: 0.8 * pull,
            stribeck: Some(Stribeck { static_torque: 1.2 * pull, velocity: 0.01 }),
            ..Friction::default()
        };
        for f in [coulomb(1.2 * pull), stribeck] {
            let mut p =
                Plant::new(&pendulum(mass, length, f), PlantConfig { integrator, ..Default::default() }, &[0.0])
                    .unwrap();
            for _ in 0..3000 {
                p.step(&[0.0], H).unwrap();
            }
            let s = p.state();
            assert!(s.q[0].abs() < 1e-12 && s.qd[0].abs() < 1e-12, "{integrator:?} {f:?}: slipped to {s:?}");
            // a torque that helps gravity past the breakaway level starts it
            p.step(&[-0.5 * pull], H).unwrap();
            p.step(&[-0.5 * pull], H).unwrap();
            assert!(p.state().qd[0] < -1e-3, "{integrator:?} {f:?}: did not break away");
        }
        // released: Coulomb 0.8 × the pull: the joint falls with (pull − F_c)/I at first
        let mut p = Plant::new(
            &pendulum(mass, length, coulomb(0.8 * pull)),
            PlantConfig { integrator, ..Default::default() },
            &[0.0],
        )
        .unwrap();
        for _ in 0..20 {
            p.step(&[0.0], H).unwrap();
        }
        let t: f64 = 0.02;
        let expected = -0.5 * (0.2 * pull / inertia) * t * t;
        assert_relative_eq!(p.state().q[0], expected, max_relative = 0.05);
    }
}

#[test]
fn a_swinging_pendulum_with_coulomb_friction_stops_and_stays() {
    let (mass, length) = (1.0, 0.5);
    let f = Friction { viscous: 0.01, coulomb: 0.05, ..Friction::default() };
    let mut p = Plant::new(&pendulum(mass, length, f), PlantConfig::default(), &[-1.2]).unwrap();
    let mut e_last = total_energy(&mut p);
    let m = p.model().clone();
    let mut stopped_at = None;
    for k in 0..40_000 {
        let v = p.state().qd.clone();
        p.step(&[0.0], H).unwrap();
        let e = total_energy(&mut p);
        let allow = rise_allowance(&m, &v, &p.state().qd, 1.0);
        assert!(e <= e_last + allow, "step {k}: energy rose {e_last} → {e} (allowed {allow:e})");
        e_last = e;
        if p.state().qd[0].abs() < 1e-12 && stopped_at.is_none() {
            stopped_at = Some((k, p.state().q[0]));
        }
    }
    let (k, q_stop) = stopped_at.expect("Coulomb friction stops the swing");
    // at rest where gravity's pull m g l |cos q| is below F_c (q near −π/2, hanging down)
    let q = p.state().q[0];
    eprintln!("stopped at step {k}, q = {q_stop}; after 40 s q = {q}, q̇ = {:e}", p.state().qd[0]);
    assert!((q - q_stop).abs() < 1e-9 && p.state().qd[0].abs() < 1e-12, "stays where it stopped (step {k})");
    assert!(mass * 9.81 * length * q.cos().abs() <= 0.05 + 1e-9, "rests at q = {q}");
}

#[test]
fn results_do_not_depend_on_substeps_beyond_the_schemes_order() {
    // stiff damping (h·d/M up to 1e3 per control period): 1, 4 and 16 substeps agree to the first-order
    // error of the damping, not diverge or drift as explicit RK4 did
    let q0 = [0.3, -0.7, 1.1, 0.05];
    let m = with_damping_ratio(&arm4(), &q0, 1e4, 0.02);
    let run = |substeps: u32| {
        let mut p = Plant::new(&m, PlantConfig { substeps, ..Default::default() }, &q0).unwrap();
        let mut ws = Workspace::new(&m);
        for k in 0..1000 {
            // gravity compensation plus a slow push
            let g = gravity(&m, &mut ws, &p.state().q.clone()).unwrap().clone();
            let tau: Vec<f64> = g.iter().map(|g| g + 0.5 * (k as f64 * 1e-2).sin()).collect();
            p.step(&tau, H).unwrap();
        }
        p.state().q.clone()
    };
    let (a, b, c) = (run(1), run(4), run(16));
    let d = |x: &[f64], y: &[f64]| x.iter().zip(y).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    eprintln!("max |q(1) − q(16)| = {:.3e}, |q(4) − q(16)| = {:.3e} rad", d(&a, &c), d(&b, &c));
    assert!(d(&a, &c) < 1e-3 && d(&b, &c) < d(&a, &c));
}

#[test]
fn a_diverging_plant_names_the_joint_its_state_and_the_cause_and_auto_substeps_prevent_it() {
    // a pendulum under 1e8 m/s²: gravity stiffness ω = √(m g l / I) ≈ 1.4e4 rad/s, h·ω ≈ 14 > RK4's 2.785
    let body = Inertia::from_com(1.0, Vector3::new(0.0, 0.5, 0.0), Matrix3::from_diagonal_element(1e-3));
    let m = ModelBuilder::new("heavy")
        .gravity(Vector3::new(0.0, 0.0, -1e8))
        .joint("hinge", JointKind::Revolute, Vector3::x(), Se3::identity(), body)
        .unwrap()
        .limits(free_limits())
        .build()
        .unwrap();
    let q0 = [-1.5];
    let mut p = Plant::new(&m, PlantConfig::default(), &q0).unwrap();
    let choice = p.choose_substeps(H);
    let omega = p.stiffness().gravity.as_ref().unwrap().lambda;
    assert!(H * omega > 2.785, "gravity mode {omega}");
    assert_eq!(choice.substeps, (H * omega / 0.5).ceil() as u32);
    let note = choice.note.unwrap();
    assert!(note.contains("gravity stiffness") && note.contains("`hinge`"), "{note}");
    // one substep: the small swing is unstable (|R(14i)| ≫ 1) and turns into a spin that gravity's bounded
    // torque keeps finite but absurd; auto substeps keep the swing
    let mut fast: f64 = 0.0;
    for _ in 0..200 {
        p.step(&[0.0], H).unwrap();
        fast = fast.max(p.state().qd[0].abs());
    }
    let mut p_auto = Plant::new(&m, PlantConfig::default(), &q0).unwrap();
    p_auto.apply_substeps(Substeps::Auto, H).unwrap();
    let mut slow: f64 = 0.0;
    for _ in 0..200 {
        p_auto.step(&[0.0], H).unwrap();
        slow = slow.max(p_auto.state().qd[0].abs());
    }
    // the swing's amplitude 0.07 rad at ω ≈ 1.4e4 rad/s: |q̇| ≤ 0.07 ω ≈ 1e3 rad/s
    eprintln!("max |q̇| over 0.2 s: 1 substep {fast:.3e} rad/s, auto {slow:.3e} rad/s");
    assert!(slow <= 0.071 * omega * 1.01 && fast > 100.0 * slow, "{fast} vs {slow}");
    // what a diverged state reports (the closed loop names it when the controller's torque overflows)
    let err = p.divergence(0, H, "its state is not finite after the step");
    let Error::PlantDiverged { ref joint, q, cause: ref c, .. } = err else { panic!("{err}") };
    assert_eq!(joint, "hinge");
    assert!(q.is_finite(), "the state before the step is reported");
    assert!(c.contains("|λ|") && c.contains("--substeps"), "{c}");
    let text = err.to_string();
    assert!(text.contains("joint `hinge`") && text.contains("q̇ = ") && text.contains("not finite"), "{text}");
}

#[test]
fn substeps_parse_and_display() {
    assert_eq!("auto".parse::<Substeps>(), Ok(Substeps::Auto));
    assert_eq!("4".parse::<Substeps>(), Ok(Substeps::Fixed(4)));
    assert!("0".parse::<Substeps>().unwrap_err().contains("`auto` or an integer ≥ 1"));
    assert!("x".parse::<Substeps>().is_err());
    assert_eq!(Substeps::Auto.to_string(), "auto");
    assert_eq!(Substeps::Fixed(3).to_string(), "3");
}

#[test]
fn an_elastic_arm_gets_the_substeps_its_transmission_needs() {
    // one elastic joint: ω = √(K (1/B + 1/I)); auto takes ⌈h ω / 0.5⌉ and the step is accepted
    let m = spinner(0.01, Friction { viscous: 1.0, coulomb: 0.1, ..Friction::default() });
    let mut edit = m.edit();
    let d = edit.drive_mut(0);
    (d.armature, d.joint_stiffness) = (0.01, Some(1e5));
    let m = edit.finish().unwrap();
    let mut p = Plant::new(&m, PlantConfig::default(), &[0.0]).unwrap();
    let omega = (1e5f64 * (1.0 / 0.01 + 1.0 / 0.01)).sqrt();
    let choice = p.apply_substeps(Substeps::Auto, H).unwrap();
    assert_eq!(choice.substeps, (H * omega / 0.5).ceil() as u32, "{choice:?}");
    assert!(choice.note.unwrap().contains("elastic transmission of joint `j1`"));
    // the motor's Coulomb friction holds it against a torque below F_c
    for _ in 0..500 {
        p.step(&[0.05], H).unwrap();
    }
    assert!(p.state().thetad[0].abs() < 1e-9 && p.state().qd[0].abs() < 1e-6, "{:?}", p.state());
}
