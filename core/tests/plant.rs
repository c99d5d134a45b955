//! The simulated arm: energy conservation, saturation, quantization, noise, payload, snapshots.

use approx::assert_relative_eq;
use rmc_core::plant::{Integrator, Plant, PlantConfig, PlantState};
use rmc_core::*;

/// Counts this thread's allocations (for the elastic plant's allocation check; see also `alloc.rs`).
#[global_allocator]
static GLOBAL: rmc_test_support::Counting = rmc_test_support::Counting;
use rmc_test_support::allocations;

fn frictionless_panda() -> Model {
    let opts = LoadOptions::default().lock("panda_finger_joint1", 0.0).lock("panda_finger_joint2", 0.0);
    let m = Model::from_urdf_str(robots::PANDA_URDF, &opts).unwrap();
    let mut edit = m.edit();
    for i in 0..m.nv() {
        *edit.friction_mut(i) = Friction::default();
        edit.limits_mut(i).effort = f64::INFINITY;
    }
    edit.finish().unwrap()
}

/// Max |E(t) − E(0)| over a free, frictionless, unactuated swing of 10 s.
fn energy_drift(model: &Model, integrator: Integrator, h: f64, seconds: f64) -> f64 {
    let q0 = [0.3, -0.5, 0.2, -1.8, 0.4, 1.2, -0.3];
    let mut p = Plant::new(model, PlantConfig { integrator, saturate: false, ..Default::default() }, &q0).unwrap();
    p.set_joint_state(&q0, &[0.5, -0.3, 0.8, 0.2, -0.6, 0.4, 1.0]).unwrap();
    let (t0, u0) = p.energy().unwrap();
    let e0 = t0 + u0;
    let steps = (seconds / h).round() as usize;
    let zero = [0.0; 7];
    let mut worst: f64 = 0.0;
    for _ in 0..steps {
        p.step(&zero, h).unwrap();
        let (t, u) = p.energy().unwrap();
        worst = worst.max((t + u - e0).abs());
    }
    assert_relative_eq!(p.time(), seconds, epsilon = 1e-9);
    worst
}

#[test]
fn rk4_conserves_energy_with_fourth_order_convergence() {
    let m = frictionless_panda();
    let coarse = energy_drift(&m, Integrator::Rk4, 2e-3, 10.0);
    let fine = energy_drift(&m, Integrator::Rk4, 1e-3, 10.0);
    eprintln!("RK4 energy drift over 10 s: h = 2 ms {coarse:.3e} J, h = 1 ms {fine:.3e} J, ratio {:.1}", coarse / fine);
    assert!(coarse < 5e-3, "drift {coarse} J");
    assert!(fine < coarse / 8.0, "halving h must shrink drift ~16×: {coarse} → {fine}");
}

#[test]
fn semi_implicit_euler_converges_at_first_order() {
    let m = frictionless_panda();
    let coarse = energy_drift(&m, Integrator::SemiImplicitEuler, 1e-3, 1.0);
    let fine = energy_drift(&m, Integrator::SemiImplicitEuler, 2.5e-4, 1.0);
    eprintln!("semi-implicit Euler energy error over 1 s: h = 1 ms {coarse:.3e} J, h = 0.25 ms {fine:.3e} J");
    assert!(fine < coarse / 2.0, "{coarse} → {fine}");
}

#[test]
fn friction_dissipates_energy() {
    let mut edit = frictionless_panda().edit();
    for i in 0..edit.nv() {
        *edit.friction_mut(i) =
            Friction { viscous: 0.5, coulomb: 0.1, stribeck: None, sign: SignModel::Smooth { velocity: 0.01 } };
    }
    let m = edit.finish().unwrap();
    let q0 = [0.0, 0.0, 0.0, -1.5, 0.0, 1.5, 0.0];
    let mut p = Plant::new(&m, PlantConfig::default(), &q0).unwrap();
    p.set_joint_state(&q0, &[1.0; 7]).unwrap();
    let mut last = {
        let (t, u) = p.energy().unwrap();
        t + u
    };
    // hold gravity so only friction acts
    let mut ws = Workspace::new(&m);
    for _ in 0..500 {
        let g = gravity(&m, &mut ws, &p.state().q.clone()).unwrap().clone();
        p.step(g.as_slice(), 1e-3).unwrap();
        let (t, _) = p.energy().unwrap();
        assert!(t <= last + 1e-9);
        last = t;
    }
}

#[test]
fn torques_saturate_at_the_effort_limit() {
    let m = Model::from_urdf_str(robots::PLANAR2_URDF, &LoadOptions::default()).unwrap();
    let mut p = Plant::new(&m, PlantConfig::default(), &[0.0, 0.0]).unwrap();
    p.step(&[1e6, -1e6], 1e-3).unwrap();
    assert_eq!(p.state().tau_applied, vec![100.0, -50.0]);
    assert!(p.step(&[f64::NAN, 0.0], 1e-3).is_err());
    assert!(p.step(&[0.0], 1e-3).is_err());
    assert!(p.step(&[0.0, 0.0], -1.0).is_err());
    assert_eq!(p.state().tau_applied, vec![100.0, -50.0], "a rejected step changes nothing");
}

#[test]
fn substeps_sample_and_hold_and_converge() {
    let m = Model::from_urdf_str(robots::PLANAR2_URDF, &LoadOptions::default()).unwrap();
    let run = |substeps: u32| {
        let mut p = Plant::new(&m, PlantConfig { substeps, ..Default::default() }, &[0.2, -0.4]).unwrap();
        for k in 0..100 {
            p.step(&[(k as f64 * 0.1).sin() * 5.0, 1.0], 1e-2).unwrap();
        }
        assert_relative_eq!(p.time(), 1.0, epsilon = 1e-12);
        p.state().q.clone()
    };
    let (a, b, c) = (run(1), run(4), run(16));
    let d1 = (a[0] - c[0]).abs() + (a[1] - c[1]).abs();
    let d2 = (b[0] - c[0]).abs() + (b[1] - c[1]).abs();
    assert!(d2 < d1, "more substeps converge: {d1} vs {d2}");
}

#[test]
fn encoder_quantization_and_seeded_noise() {
    let m = Model::from_urdf_str(robots::PLANAR2_URDF, &LoadOptions::default()).unwrap();
    let counts = 4096.0 / (2.0 * std::f64::consts::PI);
    let mut p =
        Plant::new(&m, PlantConfig { counts_per_rad: Some(counts), ..Default::default() }, &[0.123456, -0.654321])
            .unwrap();
    let meas = p.measure();
    for (mq, q) in meas.q.iter().zip(&p.state().q) {
        assert!((mq * counts - (mq * counts).round()).abs() < 1e-9, "a whole number of counts");
        assert!((mq - q).abs() <= 0.5 / counts + 1e-12);
    }
    let cfg = PlantConfig { position_noise: 1e-3, seed: 7, ..Default::default() };
    let mut a = Plant::new(&m, cfg.clone(), &[0.0, 0.0]).unwrap();
    let mut b = Plant::new(&m, cfg, &[0.0, 0.0]).unwrap();
    let samples: Vec<f64> = (0..2000).map(|_| a.measure().q[0]).collect();
    assert_eq!(samples[..10], (0..10).map(|_| b.measure().q[0]).collect::<Vec<_>>()[..], "same seed, same noise");
    let mean = samples.iter().sum::<f64>() / samples.len() as f64;
    let std = (samples.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / samples.len() as f64).sqrt();
    assert!(mean.abs() < 1e-4 && (std - 1e-3).abs() < 1e-4, "mean {mean}, std {std}");
}

#[test]
fn unknown_payload_changes_the_plant_not_the_model() {
    let m = Model::from_urdf_str(robots::PLANAR2_URDF, &LoadOptions::default()).unwrap();
    let payload = Inertia::from_com(2.0, nalgebra::Vector3::new(1.0, 0.0, 0.0), nalgebra::Matrix3::zeros());
    let p = Plant::new(&m, PlantConfig { payload: Some(payload), ..Default::default() }, &[0.0, 0.0]).unwrap();
    assert_relative_eq!(p.model().total_mass(), m.total_mass() + 2.0, epsilon = 1e-12);
    let mut ws = Workspace::new(p.model());
    // horizontal arm: the payload at the tip adds 2 kg × 9.81 × 2 m to joint 1's gravity torque
    let g_plant = gravity(p.model(), &mut ws, &[0.0, 0.0]).unwrap()[0];
    let mut ws0 = Workspace::new(&m);
    let g_model = gravity(&m, &mut ws0, &[0.0, 0.0]).unwrap()[0];
    assert_relative_eq!((g_plant - g_model).abs(), 2.0 * 9.81 * 2.0, epsilon = 1e-9);
}

#[test]
fn state_snapshot_round_trips_through_bincode() {
    let m = Model::from_urdf_str(robots::PLANAR2_URDF, &LoadOptions::default()).unwrap();
    let cfg = PlantConfig { position_noise: 1e-3, substeps: 3, seed: 42, ..Default::default() };
    let mut p = Plant::new(&m, cfg, &[0.3, 0.1]).unwrap();
    for _ in 0..10 {
        p.step(&[1.0, -0.5], 1e-3).unwrap();
        p.measure();
    }
    let bytes = bincode::serde::encode_to_vec(p.state(), bincode::config::standard()).unwrap();
    let mut copy = p.clone();
    let run = |pl: &mut Plant| -> Vec<f64> {
        let mut out = Vec::new();
        for _ in 0..20 {
            pl.step(&[0.5, 0.2], 1e-3).unwrap();
            out.extend(pl.measure().q);
        }
        out
    };
    let first = run(&mut p);
    let (state, _): (PlantState, usize) =
        bincode::serde::decode_from_slice(&bytes, bincode::config::standard()).unwrap();
    copy.set_state(state).unwrap();
    assert_eq!(run(&mut copy), first, "restored plant continues identically");
    let mut bad = p.state().clone();
    bad.q.push(0.0);
    assert!(p.set_state(bad).is_err());
}

// ---------------------------------------------------------------------------------------------------------
// Elastic joints (two-mass model, backlash)

/// `m` with every joint elastic: rotor inertia `b` (kg·m², joint side), stiffness `k`, damping `d` and
/// backlash half width `delta`.
fn make_elastic(m: &Model, b: f64, k: f64, d: f64, delta: f64) -> Model {
    let mut edit = m.edit();
    for i in 0..m.nv() {
        let drive = edit.drive_mut(i);
        drive.armature = b;
        drive.joint_stiffness = Some(k);
        drive.joint_damping = d;
        drive.backlash = delta;
    }
    edit.finish().unwrap()
}

/// One revolute joint about z without gravity: a link of inertia `link_inertia` (kg·m²) about the axis
/// (centre of mass on the axis, so no bias forces) behind a rotor `b`, elastic with `k`, `d`, `delta`.
fn one_joint_arm(link_inertia: f64, b: f64, k: f64, d: f64, delta: f64) -> Model {
    let body = Inertia::from_com(
        1.0,
        nalgebra::Vector3::zeros(),
        nalgebra::Matrix3::from_diagonal(&nalgebra::Vector3::new(0.1, 0.1, link_inertia)),
    );
    let limits =
        JointLimits { lower: f64::NEG_INFINITY, upper: f64::INFINITY, velocity: f64::INFINITY, effort: f64::INFINITY };
    let m = ModelBuilder::new("one")
        .gravity(nalgebra::Vector3::zeros())
        .joint("j1", JointKind::Revolute, nalgebra::Vector3::z(), Se3::identity(), body)
        .unwrap()
        .limits(limits)
        .build()
        .unwrap();
    make_elastic(&m, b, k, d, delta)
}

#[test]
fn elastic_plant_converges_to_the_rigid_plant_with_armature_as_stiffness_grows() {
    // Rigid: (M + B) q̈ + C q̇ + g + τ_f(q̇) = τ. Elastic: M q̈ + C q̇ + g = τ_J, B θ̈ + τ_f(θ̇) + τ_J = τ.
    // Adding the two, the difference is B (θ̈ − q̈) + τ_f(θ̇) − τ_f(q̇) with θ − q = O(τ_J / K): the
    // trajectories differ by O(1/K). Same open-loop torque (gravity at q0 plus sines), 0.5 s, dt = 1 ms.
    let mut edit = frictionless_panda().edit();
    for i in 0..edit.nv() {
        edit.drive_mut(i).armature = 0.1;
        *edit.friction_mut(i) =
            Friction { viscous: 0.2, coulomb: 0.3, stribeck: None, sign: SignModel::Smooth { velocity: 0.05 } };
    }
    let rigid = edit.finish().unwrap();
    let q0 = [0.3, -0.5, 0.2, -1.8, 0.4, 1.2, -0.3];
    let mut ws = Workspace::new(&rigid);
    let g0 = gravity(&rigid, &mut ws, &q0).unwrap().clone();
    let tau = |k: usize| -> Vec<f64> {
        (0..7)
            .map(|i| g0[i] + 2.0 * (2.0 * std::f64::consts::PI * (1.0 + 0.3 * i as f64) * k as f64 * 1e-3).sin())
            .collect()
    };
    let stiffest = {
        let m = make_elastic(&rigid, 0.1, 1e6, 0.0, 0.0);
        Plant::new(&m, PlantConfig::default(), &q0).unwrap().fastest_mode().unwrap().1
    };
    let substeps = (1e-3 * stiffest / 0.5).ceil() as u32; // h·ω ≤ 0.5 for the stiffest plant
    let run = |model: &Model| -> Vec<Vec<f64>> {
        let mut p = Plant::new(model, PlantConfig { substeps, ..Default::default() }, &q0).unwrap();
        (0..500)
            .map(|k| {
                p.step(&tau(k), 1e-3).unwrap();
                p.state().q.clone()
            })
            .collect()
    };
    let reference = run(&rigid);
    let mut errors = Vec::new();
    for k in [1e4, 1e5, 1e6] {
        let m = make_elastic(&rigid, 0.1, k, 0.0, 0.0);
        let traj = run(&m);
        let err = traj
            .iter()
            .zip(&reference)
            .flat_map(|(a, b)| a.iter().zip(b).map(|(x, y)| (x - y).abs()))
            .fold(0.0, f64::max);
        errors.push(err);
    }
    eprintln!(
        "max |q_elastic − q_rigid| over 0.5 s ({substeps} substeps, ω_max {stiffest:.0} rad/s): K = 1e4 {:.3e}, 1e5 {:.3e}, 1e6 {:.3e} rad",
        errors[0], errors[1], errors[2]
    );
    // O(1/K): each decade of stiffness shrinks the difference about tenfold
    assert!(errors[0] / errors[1] > 5.0 && errors[1] / errors[2] > 5.0, "{errors:?}");
    assert!(errors[2] < 1e-4, "K = 1e6 N·m/rad: {} rad", errors[2]);
}

/// Max |E(t) − E(0)| (J) of the free, frictionless, undamped elastic Panda over `seconds` at step `h`.
fn elastic_energy_drift(h: f64, seconds: f64) -> (f64, f64) {
    let m = make_elastic(&frictionless_panda(), 0.1, 2e3, 0.0, 0.0);
    let q0 = [0.3, -0.5, 0.2, -1.8, 0.4, 1.2, -0.3];
    let mut p = Plant::new(&m, PlantConfig { saturate: false, ..Default::default() }, &q0).unwrap();
    let qd0 = [0.5, -0.3, 0.8, 0.2, -0.6, 0.4, 1.0];
    p.set_joint_state(&q0, &qd0).unwrap();
    let theta: Vec<f64> = q0.iter().enumerate().map(|(i, q)| q + 0.01 * (i as f64 - 3.0)).collect();
    let thetad: Vec<f64> = qd0.iter().map(|v| -0.5 * v).collect();
    p.set_motor_state(&theta, &thetad).unwrap();
    let (t0, u0) = p.energy().unwrap();
    let e0 = t0 + u0;
    let mut worst: f64 = 0.0;
    for _ in 0..(seconds / h).round() as usize {
        p.step(&[0.0; 7], h).unwrap();
        let (t, u) = p.energy().unwrap();
        worst = worst.max((t + u - e0).abs());
    }
    (worst, p.fastest_mode().unwrap().1)
}

#[test]
fn free_elastic_arm_conserves_link_rotor_gravity_and_spring_energy() {
    // E = T_link + ½ θ̇ᵀ B θ̇ + U_g + Σ ½ K (θ − q)² is constant without torque, friction and damping;
    // RK4's error in E shrinks at least as h⁴ (h⁶ for the linear spring modes).
    let (coarse, lambda) = elastic_energy_drift(2e-4, 1.0);
    let (fine, _) = elastic_energy_drift(1e-4, 1.0);
    eprintln!("elastic Panda (K = 2e3, B = 0.1), ω_max = {lambda:.0} rad/s, energy drift over 1 s: h = 0.2 ms (hω = {:.3}) {coarse:.3e} J, h = 0.1 ms {fine:.3e} J, ratio {:.1}", 2e-4 * lambda, coarse / fine);
    assert!(coarse < 1e-3, "drift {coarse} J");
    assert!(fine < coarse / 12.0, "halving h must shrink the drift ≥ 16× (4th order): {coarse} → {fine}");
}

/// Times of the upward zero crossings of a sampled signal (linear interpolation between samples).
fn upward_crossings(samples: &[(f64, f64)]) -> Vec<f64> {
    samples
        .windows(2)
        .filter(|w| w[0].1 < 0.0 && w[1].1 >= 0.0)
        .map(|w| w[0].0 + (w[1].0 - w[0].0) * (-w[0].1) / (w[1].1 - w[0].1))
        .collect()
}

#[test]
fn natural_frequency_of_one_elastic_joint_is_sqrt_k_over_the_reduced_inertia() {
    // Free two-mass system: the deflection x = θ − q obeys ẍ = −K (1/B + 1/I) x, so ω = √(K (1/B + 1/I)).
    let (i_link, b, k): (f64, f64, f64) = (0.5, 0.1, 1000.0);
    let omega = (k * (1.0 / b + 1.0 / i_link)).sqrt();
    let m = one_joint_arm(i_link, b, k, 0.0, 0.0);
    let mut p = Plant::new(&m, PlantConfig::default(), &[0.0]).unwrap();
    assert_relative_eq!(p.natural_frequency(0).unwrap(), omega, max_relative = 1e-12);
    p.set_motor_state(&[0.01], &[0.0]).unwrap();
    let h = 1e-4; // h ω = 0.011
    let mut samples = vec![(0.0, 0.01)];
    for _ in 0..6000 {
        p.step(&[0.0], h).unwrap();
        let s = p.state();
        samples.push((p.time(), s.theta[0] - s.q[0]));
    }
    let up = upward_crossings(&samples);
    let period = (up[up.len() - 1] - up[0]) / (up.len() - 1) as f64;
    let expected = 2.0 * std::f64::consts::PI / omega;
    eprintln!(
        "one elastic joint: ω = {omega:.4} rad/s, period {:.9} s measured over {} periods, expected {expected:.9} s, relative error {:.2e}",
        period,
        up.len() - 1,
        (period / expected - 1.0).abs()
    );
    // RK4 phase error (hω)⁴/120 ≈ 1e-10 and interpolation O((hω)² h): far below 1e-6
    assert!(up.len() >= 9);
    assert_relative_eq!(period, expected, max_relative = 1e-6);
}

#[test]
fn backlash_transmits_no_torque_until_the_gap_closes() {
    // δ = 0.01 rad, motor and link centred in the gap; the link spins at 0.5 rad/s, the motor is at rest,
    // no torque: the link moves freely (q̇ exactly constant, the motor exactly still) until θ − q = −δ at
    // t = δ / 0.5 = 20 ms; then they collide and the momentum I q̇ + B θ̇ (a linear invariant, which RK4
    // keeps to rounding) is shared.
    let (i_link, b, delta) = (0.5, 0.1, 0.01);
    let m = one_joint_arm(i_link, b, 1000.0, 2.0, delta);
    let mut p = Plant::new(&m, PlantConfig::default(), &[0.0]).unwrap();
    p.set_joint_state(&[0.0], &[0.5]).unwrap();
    p.set_motor_state(&[0.0], &[0.0]).unwrap();
    let h = 1e-4;
    let mut contact = None;
    for _ in 0..1000 {
        p.step(&[0.0], h).unwrap();
        let s = p.state().clone();
        let momentum = i_link * s.qd[0] + b * s.thetad[0];
        assert!((momentum - 0.25).abs() < 1e-12, "momentum {momentum}");
        if contact.is_none() {
            if s.qd[0] == 0.5 {
                assert_eq!((s.theta[0], s.thetad[0]), (0.0, 0.0), "free link: nothing reaches the motor");
                assert_eq!(p.transmission_torque(0), Some(0.0));
                assert!((s.theta[0] - s.q[0]).abs() <= delta);
            } else {
                contact = Some(p.time());
            }
        }
    }
    let t_contact = contact.expect("the gap closes");
    // the first step that feels the contact is the one containing t = 20 ms
    assert!(t_contact > 0.02 - 1e-12 && t_contact <= 0.02 + h + 1e-12, "contact at {t_contact} s");
    assert!(p.state().thetad[0] > 0.0, "the link pushed the motor");

    // The motor driven through the gap: the link stays exactly at rest until θ − q = δ, at
    // t = √(2 δ B / τ) = 44.7 ms for τ = 1 N·m.
    let mut p = Plant::new(&m, PlantConfig::default(), &[0.0]).unwrap();
    let t_gap = (2.0 * delta * b / 1.0f64).sqrt();
    while p.time() < t_gap - h {
        p.step(&[1.0], h).unwrap();
        assert_eq!((p.state().q[0], p.state().qd[0]), (0.0, 0.0), "t = {}", p.time());
    }
    for _ in 0..20 {
        p.step(&[1.0], h).unwrap();
    }
    assert!(p.state().qd[0] > 0.0, "past the gap the link is driven");
}

#[test]
fn measurement_is_link_side_by_default_and_motor_side_on_request() {
    // Planar arm under gravity, joint 1 elastic: at rest its spring is deflected by g₁(q0)/K. (No
    // friction: exact-sign Coulomb friction chatters on rounding-level velocities, elastic or not.)
    let planar = Model::from_urdf_str(robots::PLANAR2_URDF, &LoadOptions::default()).unwrap();
    let mut edit = planar.edit();
    for i in 0..planar.nv() {
        *edit.friction_mut(i) = Friction::default();
    }
    edit.drive_mut(0).armature = 0.05;
    edit.drive_mut(0).joint_stiffness = Some(500.0);
    let m = edit.finish().unwrap();
    let q0 = [0.3, 0.1];
    let mut ws = Workspace::new(&m);
    let g = gravity(&m, &mut ws, &q0).unwrap().clone();
    let mut link = Plant::new(&m, PlantConfig::default(), &q0).unwrap();
    let mut motor = Plant::new(&m, PlantConfig { measure_motor_side: true, ..Default::default() }, &q0).unwrap();
    assert_relative_eq!(link.state().theta[0] - q0[0], g[0] / 500.0, max_relative = 1e-12);
    assert_eq!(link.state().theta[1], q0[1], "a rigid joint's motor is its link");
    assert_eq!(link.measure().q, q0.to_vec());
    assert_eq!(motor.measure().q, vec![q0[0] + g[0] / 500.0, q0[1]]);
    // holding τ = g(q0) keeps the preloaded elastic arm at rest (to rounding)
    for _ in 0..100 {
        link.step(g.as_slice(), 1e-3).unwrap();
    }
    assert!(link.state().q.iter().zip(&q0).all(|(a, b)| (a - b).abs() < 1e-12), "{:?}", link.state().q);
    assert!(link.state().qd.iter().all(|v| v.abs() < 1e-10));
}

#[test]
fn elastic_state_snapshot_continues_bit_for_bit() {
    let mut edit = Model::from_urdf_str(robots::PLANAR2_URDF, &LoadOptions::default()).unwrap().edit();
    let drive = edit.drive_mut(0);
    drive.armature = 0.05;
    drive.joint_stiffness = Some(500.0);
    drive.joint_damping = 1.0;
    drive.backlash = 2e-3;
    let m = edit.finish().unwrap();
    let cfg =
        PlantConfig { position_noise: 1e-3, substeps: 3, seed: 42, measure_motor_side: true, ..Default::default() };
    let mut p = Plant::new(&m, cfg, &[0.3, 0.1]).unwrap();
    for _ in 0..10 {
        p.step(&[1.0, -0.5], 1e-3).unwrap();
        p.measure();
    }
    assert!(p.state().theta[0] != p.state().q[0]);
    assert_eq!((p.state().theta[1], p.state().thetad[1]), (p.state().q[1], p.state().qd[1]), "rigid joint: θ = q");
    let bytes = bincode::serde::encode_to_vec(p.state(), bincode::config::standard()).unwrap();
    let mut copy = p.clone();
    let run = |pl: &mut Plant| -> Vec<u64> {
        let mut out = Vec::new();
        for _ in 0..50 {
            pl.step(&[0.5, 0.2], 1e-3).unwrap();
            let meas = pl.measure();
            out.extend(
                meas.q.iter().chain(&meas.qd).chain(&pl.state().theta).chain(&pl.state().thetad).map(|x| x.to_bits()),
            );
        }
        out
    };
    let first = run(&mut p);
    let (state, _): (PlantState, usize) =
        bincode::serde::decode_from_slice(&bytes, bincode::config::standard()).unwrap();
    copy.set_state(state).unwrap();
    assert_eq!(run(&mut copy), first, "restored elastic plant continues bit for bit");
    let mut bad = p.state().clone();
    bad.theta.pop();
    assert!(matches!(p.set_state(bad), Err(Error::SizeMismatch { what: "state.theta", .. })));
    // a snapshot without motor state (from before elastic joints, in a self-describing format) restores
    // with θ = q
    let mut old = serde_json::to_value(p.state()).unwrap();
    old.as_object_mut().unwrap().remove("theta");
    old.as_object_mut().unwrap().remove("thetad");
    let old: PlantState = serde_json::from_value(old).unwrap();
    p.set_state(old).unwrap();
    assert_eq!(p.state().theta, p.state().q);
}

#[test]
fn a_step_too_long_for_the_stiffest_joint_is_refused_with_the_substeps_needed() {
    // ω = √(1e6 (1/0.1 + 1/0.5)) = 3464 rad/s: h = 1 ms gives hω = 3.46 > 2.5 (RK4 is unstable past 2.83)
    let m = one_joint_arm(0.5, 0.1, 1e6, 0.0, 0.0);
    let mut p = Plant::new(&m, PlantConfig::default(), &[0.0]).unwrap();
    p.set_motor_state(&[1e-3], &[0.0]).unwrap();
    let before = p.state().clone();
    let e = p.step(&[1.0], 1e-3).unwrap_err();
    assert!(matches!(e, Error::StiffJoint { ref joint, substeps: 2, .. } if joint == "j1"), "{e}");
    assert!(e.to_string().contains("at least 2 substeps"), "{e}");
    assert_eq!(p.state(), &before, "a refused step changes nothing");
    for integrator in [Integrator::Rk4, Integrator::SemiImplicitEuler] {
        let mut p = Plant::new(&m, PlantConfig { substeps: 2, integrator, ..Default::default() }, &[0.0]).unwrap();
        p.set_motor_state(&[1e-3], &[0.0]).unwrap();
        // E(0) = ½ K x² = 0.5 J. RK4 damps the mode at hω = 1.73 (|R| < 1); semi-implicit Euler
        // conserves the shadow energy ½ (v² + ω² x² − h ω² x v), so E ≤ E(0) / (1 − hω/2) = 3.7 J
        let h_omega = 0.5e-3 * p.fastest_mode().unwrap().1;
        let bound = if integrator == Integrator::Rk4 {
            0.5 * (1.0 + 1e-12)
        } else {
            0.5 / (1.0 - 0.5 * h_omega) * (1.0 + 1e-9)
        };
        let mut worst: f64 = 0.0;
        for _ in 0..1000 {
            p.step(&[0.0], 1e-3).unwrap();
            let (t, u) = p.energy().unwrap();
            worst = worst.max(t + u);
        }
        assert!(worst <= bound, "{integrator:?} stays bounded at hω = {h_omega:.2}: max E = {worst} J > {bound}");
    }
}

#[test]
fn robot_file_elastic_keys_and_their_errors() {
    let load = |toml: &str| {
        RobotFile::from_toml(toml).and_then(|rf| {
            Model::from_urdf_str(robots::PLANAR2_URDF, &LoadOptions { robot_file: Some(rf), ..Default::default() })
        })
    };
    let m = load(
        "[joints.joint1]\ngear_ratio = 50.0\nrotor_inertia = 4.0e-5\njoint_stiffness = 2.0e4\njoint_damping = 3.0\nbacklash = 1.0e-3\n",
    )
    .unwrap();
    let d = m.joints()[0].drive();
    assert_eq!((d.joint_stiffness, d.joint_damping, d.backlash), (Some(2.0e4), 3.0, 1.0e-3));
    assert_relative_eq!(d.armature, 0.1, max_relative = 1e-12);
    assert_eq!(m.joints()[1].drive().joint_stiffness, None, "off by default");
    let p = Plant::new(&m, PlantConfig::default(), &[0.0, 0.0]).unwrap();
    assert!(p.is_elastic() && p.transmission(0).is_some() && p.transmission(1).is_none());
    let name_of = |e: Error| match e {
        Error::InvalidParameter { name, .. } => name,
        other => panic!("{other}"),
    };
    // elastic without a rotor
    assert_eq!(name_of(load("[joints.joint1]\njoint_stiffness = 100.0\n").unwrap_err()), "joints.joint1.armature");
    // negative or zero stiffness
    assert_eq!(
        name_of(load("[joints.joint2]\narmature = 0.1\njoint_stiffness = -5.0\n").unwrap_err()),
        "joints.joint2.joint_stiffness"
    );
    assert_eq!(
        name_of(load("[joints.joint2]\narmature = 0.1\njoint_stiffness = 0.0\n").unwrap_err()),
        "joints.joint2.joint_stiffness"
    );
    assert_eq!(
        name_of(load("[joints.joint2]\narmature = 0.1\njoint_stiffness = 1.0\nbacklash = -1e-3\n").unwrap_err()),
        "joints.joint2.backlash"
    );
    // damping or backlash on a rigid joint
    assert_eq!(name_of(load("[joints.joint1]\nbacklash = 0.01\n").unwrap_err()), "joints.joint1.backlash");
    assert_eq!(name_of(load("[joints.joint1]\njoint_damping = 1.0\n").unwrap_err()), "joints.joint1.joint_damping");
    // unknown key
    let e = load("[joints.joint1]\njoint_stifness = 100.0\n").unwrap_err();
    assert!(matches!(e, Error::RobotFile { ref message } if message.contains("joint_stifness")), "{e}");
    // a modified copy is checked in the same way
    let planar = Model::from_urdf_str(robots::PLANAR2_URDF, &LoadOptions::default()).unwrap();
    let mut edit = planar.edit();
    edit.drive_mut(1).joint_stiffness = Some(100.0);
    assert_eq!(name_of(edit.finish().unwrap_err()), "joints.joint2.armature");
    // and a model built in code by the plant
    let body = Inertia::from_com(1.0, nalgebra::Vector3::new(0.1, 0.0, 0.0), nalgebra::Matrix3::identity() * 0.01);
    let m = ModelBuilder::new("one")
        .joint("joint2", JointKind::Revolute, nalgebra::Vector3::z(), Se3::identity(), body)
        .unwrap()
        .drive(Drive { joint_stiffness: Some(100.0), ..Drive::default() })
        .build()
        .unwrap();
    assert_eq!(name_of(Plant::new(&m, PlantConfig::default(), &[0.0]).unwrap_err()), "joints.joint2.armature");
}

#[test]
fn rigid_pd_faster_than_the_joint_frequency_destabilises_the_elastic_arm() {
    // The seed's warning. One joint, I = B = 1 kg·m², K = 1000 N·m/rad, D = 4.5 N·m·s/rad (ζ = 0.1):
    // ω_J = √(K (1/B + 1/I)) = 44.7 rad/s. A PD on the link encoder designed on the rigid model
    // (I + B) q̈ = τ with bandwidth ω_c: kp = ω_c² (I + B), kd = 1.4 ω_c (I + B). The closed loop's
    // characteristic polynomial I B s⁴ + D (I + B) s³ + (K (I + B) + kd D) s² + (kd K + kp D) s + kp K
    // passes Routh's test for ω_c = 5 rad/s and fails it for ω_c = 60 rad/s > ω_J; the rigid plant is stable
    // for both.
    let (i_link, b) = (1.0, 1.0);
    let elastic = one_joint_arm(i_link, b, 1000.0, 4.5, 0.0);
    let mut edit = elastic.edit();
    edit.drive_mut(0).joint_stiffness = None;
    edit.drive_mut(0).joint_damping = 0.0;
    let rigid = edit.finish().unwrap();
    let settle = |model: &Model, omega_c: f64| -> f64 {
        let (kp, kd) = (omega_c * omega_c * (i_link + b), 1.4 * omega_c * (i_link + b));
        let mut p = Plant::new(model, PlantConfig { substeps: 10, ..Default::default() }, &[0.0]).unwrap();
        let mut err: f64 = 0.0;
        for k in 0..3000 {
            let meas = p.measure();
            let tau = kp * (0.1 - meas.q[0]) - kd * meas.qd[0];
            if p.step(&[tau], 1e-3).is_err() {
                return f64::INFINITY;
            }
            if k >= 2000 {
                err = err.max((p.state().q[0] - 0.1).abs());
            }
        }
        err
    };
    let (rigid_slow, rigid_fast) = (settle(&rigid, 5.0), settle(&rigid, 60.0));
    let (elastic_slow, elastic_fast) = (settle(&elastic, 5.0), settle(&elastic, 60.0));
    eprintln!("|q − q_ref| over t ∈ [2, 3] s: rigid ω_c = 5 {rigid_slow:.2e}, 60 {rigid_fast:.2e}; elastic (ω_J = 44.7) ω_c = 5 {elastic_slow:.2e}, 60 {elastic_fast:.2e} rad");
    assert!(rigid_slow < 1e-3 && rigid_fast < 1e-3 && elastic_slow < 1e-3, "stable loops settle");
    assert!(elastic_fast > 1.0, "bandwidth beyond the joint frequency: unstable, {elastic_fast}");
}

#[test]
fn elastic_step_measure_and_energy_do_not_allocate() {
    let mut edit = make_elastic(&frictionless_panda(), 0.1, 2e3, 1.0, 1e-3).edit();
    let drive = edit.drive_mut(3); // a mixed arm: one rigid joint
    drive.joint_stiffness = None;
    drive.joint_damping = 0.0;
    drive.backlash = 0.0;
    let m = edit.finish().unwrap();
    let q0 = [0.3, -0.5, 0.2, -1.8, 0.4, 1.2, -0.3];
    let tau = [1.0, -2.0, 0.5, 3.0, 0.1, -0.2, 0.3];
    let (mut mq, mut mv) = ([0.0; 7], [0.0; 7]);
    for integrator in [Integrator::Rk4, Integrator::SemiImplicitEuler] {
        let cfg = PlantConfig {
            integrator,
            substeps: 4,
            measure_motor_side: true,
            position_noise: 1e-4,
            counts_per_rad: Some(1e5),
            ..Default::default()
        };
        let mut p = Plant::new(&m, cfg, &q0).unwrap();
        let counts = [
            ("step", allocations(|| p.step(&tau, 1e-3).map(|_| ()))),
            ("measure_into", allocations(|| p.measure_into(&mut mq, &mut mv))),
            ("energy", allocations(|| p.energy().map(|_| ()))),
            ("transmission_torque", allocations(|| p.transmission_torque(0))),
        ];
        assert!(p.step(&tau, 1e-3).is_ok() && p.energy().is_ok(), "the calls above succeed");
        assert!(counts.iter().all(|(_, c)| *c == 0), "{integrator:?}: allocating calls {counts:?}");
    }
    assert!(allocations(|| vec![1u8; 16]) >= 1, "the counter works");
}
