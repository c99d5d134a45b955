//! The simulated arm: energy conservation, saturation, quantization, noise, payload, snapshots.

use approx::assert_relative_eq;
use rmc_core::plant::{Integrator, Plant, PlantConfig, PlantState};
use rmc_core::*;

fn frictionless_panda() -> Model {
    let opts = LoadOptions::default().lock("panda_finger_joint1", 0.0).lock("panda_finger_joint2", 0.0);
    let mut m = Model::from_urdf_str(robots::PANDA_URDF, &opts).unwrap();
    for j in &mut m.joints {
        j.friction = Friction::default();
        j.limits.effort = f64::INFINITY;
    }
    m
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
    let mut m = frictionless_panda();
    for j in &mut m.joints {
        j.friction = Friction { viscous: 0.5, coulomb: 0.1, stribeck: None, sign: SignModel::Smooth { velocity: 0.01 } };
    }
    let q0 = [0.0, 0.0, 0.0, -1.5, 0.0, 1.5, 0.0];
    let mut p = Plant::new(&m, PlantConfig::default(), &q0).unwrap();
    p.set_joint_state(&q0, &[1.0; 7]).unwrap();
    let mut last = { let (t, u) = p.energy().unwrap(); t + u };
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
    let mut p = Plant::new(&m, PlantConfig { counts_per_rad: Some(counts), ..Default::default() }, &[0.123456, -0.654321]).unwrap();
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
    let (state, _): (PlantState, usize) = bincode::serde::decode_from_slice(&bytes, bincode::config::standard()).unwrap();
    copy.set_state(state).unwrap();
    assert_eq!(run(&mut copy), first, "restored plant continues identically");
    let mut bad = p.state().clone();
    bad.q.push(0.0);
    assert!(p.set_state(bad).is_err());
}
