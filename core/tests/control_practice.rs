//! Evidence for the `[common]` layer around every law: velocity estimation, friction feedforward, limits,
//! soft stops and gain scheduling; its lifecycle (pure `output`, one-tick `commit`, serde round trip) and
//! that it does not allocate.
// loops over joint indices read several per-joint arrays at once
#![allow(clippy::needless_range_loop)]

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use rmc_core::control::defaults::{joint_inertia, sample_configurations, SAMPLES};
use rmc_core::control::estimator::VelocityEstimator;
use rmc_core::control::params::GainsFile;
use rmc_core::control::{Controller, ControllerConfig, ControllerState, Input, LawKind, Output};
use rmc_core::plant::{Plant, PlantConfig};
use rmc_core::*;

mod common;
use common::{default_move, panda, quintic, ur5};
use std::f64::consts::PI;

// ---------------------------------------------------------------------------------------------------
// counting allocator (copied from tests/alloc.rs)

#[global_allocator]
static GLOBAL: rmc_test_support::Counting = rmc_test_support::Counting;
use rmc_test_support::allocations;

// ---------------------------------------------------------------------------------------------------
// helpers

const RATE: f64 = 1000.0;
const T: f64 = 1.0 / RATE;
/// A 17-bit absolute encoder on the joint: 2^17 counts per revolution.
const COUNTS_PER_RAD: f64 = 131072.0 / (2.0 * PI);

fn config(model: &Model, law: LawKind, common: &str) -> ControllerConfig {
    let gains = GainsFile::from_toml(&format!("[common]\n{common}")).unwrap();
    ControllerConfig::new(law, model.nv(), RATE).with_gains(&gains).unwrap()
}

/// What one tick of [`run`] shows the observer closure.
struct Tick<'a> {
    k: usize,
    q_meas: &'a [f64],
    q_true: &'a [f64],
    qd_true: &'a [f64],
    q_ref: &'a [f64],
    out: &'a Output,
}

/// Runs `ticks` control ticks of `ctrl` against `plant` (activation at tick 0, no delay).
/// A joint reference `(t, q_d, q̇_d, q̈_d)`.
type Reference<'a> = &'a dyn Fn(f64, &mut [f64], &mut [f64], &mut [f64]);

fn run(plant: &mut Plant, ctrl: &mut Controller, reference: Reference, ticks: usize, mut each: impl FnMut(&Tick)) {
    let n = plant.model().nv();
    let z = || vec![0.0; n];
    let (mut qm, mut qdm, mut qr, mut qdr, mut qddr) = (z(), z(), z(), z(), z());
    for k in 0..ticks {
        let (q_true, qd_true) = (plant.state().q.clone(), plant.state().qd.clone());
        plant.measure_into(&mut qm, &mut qdm).unwrap();
        reference(k as f64 * T, &mut qr, &mut qdr, &mut qddr);
        let input = Input { q: &qm, qd: &qdm, q_ref: &qr, qd_ref: &qdr, qdd_ref: &qddr, task: None };
        if k == 0 {
            ctrl.activate(&input).unwrap();
        }
        let out = ctrl.step(&input).unwrap().clone();
        each(&Tick { k, q_meas: &qm, q_true: &q_true, qd_true: &qd_true, q_ref: &qr, out: &out });
        plant.step(out.tau.as_slice(), T).unwrap();
    }
}

fn rms(sum2: f64, count: usize) -> f64 {
    (sum2 / count as f64).sqrt()
}

// ---------------------------------------------------------------------------------------------------
// velocity estimation

/// On a 2^17 counts/rev encoder the raw backward difference has a quantization error of up to one count
/// per period (4.8e-5 rad / 1 ms = 0.048 rad/s). Used by PD + gravity in the loop along the default move,
/// the estimates must be more accurate against the plant's true velocity (RMS over joints and ticks) by
/// a factor 3.5 for the first-order differentiator at 50 Hz (lag ≈ 3 ms × the acceleration plus filtered
/// quantization noise, measured 4.4e-3 rad/s against 1.73e-2), 4 for the observer (measured 1.5e-3), and
/// 1.8 for the second-order differentiator, whose default cutoff (200 Hz, four times higher, for the
/// stability of the velocity loop; see estimator.rs) passes more of the noise (measured 9.3e-3 against
/// 1.81e-2). (The lag grew with the default loop: with gain scheduling, on by default, the Panda's joints
/// 1 and 3 get ω ≈ 11 rad/s instead of 3; unscheduled the first-order one measured 4e-3 and the
/// second-order one 8.4e-3 against 1.8e-2.)
#[test]
fn estimators_beat_the_backward_difference_on_a_quantized_encoder() {
    let model = panda();
    let n = model.nv();
    let (q0, q1) = default_move(&model);
    let reference = quintic(q0.clone(), q1.clone(), 2.0);
    let cases = [
        ("differentiator, order 1", "velocity_estimator = \"differentiator\"", 3.5),
        ("differentiator, order 2", "velocity_estimator = \"differentiator\"\ndifferentiator_order = 2", 1.8),
        ("observer", "velocity_estimator = \"observer\"", 4.0),
    ];
    for (name, common, factor) in cases {
        let cfg = PlantConfig { counts_per_rad: Some(COUNTS_PER_RAD), ..Default::default() };
        let mut plant = Plant::new(&model, cfg, &q0).unwrap();
        let mut ctrl = Controller::configure(&model, &config(&model, LawKind::PdGravity, common)).unwrap();
        let (mut est2, mut raw2, mut count) = (0.0, 0.0, 0);
        let mut prev = q0.clone();
        let mut final_error = 0.0;
        run(&mut plant, &mut ctrl, &reference, 3000, |t| {
            if t.k > 0 {
                for i in 0..n {
                    let raw = (t.q_meas[i] - prev[i]) / T;
                    est2 += (t.out.qd[i] - t.qd_true[i]).powi(2);
                    raw2 += (raw - t.qd_true[i]).powi(2);
                    count += 1;
                }
            }
            prev.copy_from_slice(t.q_meas);
            final_error = t.q_true.iter().zip(t.q_ref).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt();
        });
        let (est, raw) = (rms(est2, count), rms(raw2, count));
        eprintln!("{name}: RMS velocity error {est:.3e} rad/s vs backward difference {raw:.3e} rad/s; final error {final_error:.2e} rad");
        assert!(est < raw / factor, "{name}: {est} vs {raw}");
        assert!(final_error < 1e-2, "{name}: PD + gravity with the estimate reaches the goal: {final_error}");
    }
}

/// One joint about the vertical axis without gravity: the model acceleration with zero torque is zero, so
/// a constant true acceleration `a` is entirely unmodelled and the observer's velocity estimate lags by
/// the steady error `a T ((1 + p)/(1 − p) − ½)`, `p = exp(−ω_o T)`, that is `a (2/ω_o − T/2)` to
/// `O(a ω_o T²/6)`. Measured as the mean over the settled second half (quantization noise averages out):
/// within 1 % of the discrete formula and within 5 % of `a (2/ω_o − T/2)` (the neglected term is 3.4 %
/// at ω_o T = 0.6).
#[test]
fn observer_lags_an_unmodelled_acceleration_by_two_over_its_bandwidth() {
    let body = Inertia::from_com(2.0, Vector3::new(0.2, 0.0, 0.0), Matrix3::identity() * 0.01);
    let model = ModelBuilder::new("turntable")
        .gravity(Vector3::zeros())
        .joint("j", JointKind::Revolute, Vector3::z(), Se3::identity(), body)
        .unwrap()
        .build()
        .unwrap();
    let mut ws = Workspace::new(&model);
    let a = 20.0;
    for bandwidth in [100.0, 300.0, 600.0] {
        let mut est = VelocityEstimator::observer(1, bandwidth, T).unwrap();
        let mut state = est.activate(&model, &mut ws, &[0.0], &[0.0]).unwrap();
        let mut qd = DVector::zeros(1);
        let (mut sum, mut count) = (0.0, 0);
        let ticks = 2000;
        for k in 0..ticks {
            let t = k as f64 * T;
            let q = ((0.5 * a * t * t) * COUNTS_PER_RAD).round() / COUNTS_PER_RAD;
            est.output(&model, &mut ws, &state, &[q], &[0.0], &mut qd).unwrap();
            est.commit(&mut state, &[q], &[0.0]).unwrap();
            if k >= ticks / 2 {
                sum += a * t - qd[0];
                count += 1;
            }
        }
        let lag = sum / count as f64;
        let VelocityEstimator::Observer(o) = &est else { unreachable!() };
        let expected = o.steady_lag(a);
        eprintln!(
            "ω_o = {bandwidth} rad/s: velocity lag {lag:.5} rad/s, discrete theory {expected:.5}, 2a/ω_o = {:.5}",
            2.0 * a / bandwidth
        );
        assert!((lag - expected).abs() < 0.01 * expected, "ω_o = {bandwidth}: {lag} vs {expected}");
        let continuous = a * (2.0 / bandwidth - T / 2.0);
        assert!((lag - continuous).abs() < 0.05 * continuous, "ω_o = {bandwidth}: {lag} vs {continuous}");
    }
}

/// At activation the estimators start from the measured `q` and the given `q̇`: the first estimate, for
/// the same measurement, is that `q̇` (to rounding: 1e-12 rad/s), and along an exactly constant velocity
/// the differentiator stays there (its state is the filter's rest at `q̇`).
#[test]
fn estimators_start_bumpless() {
    let model = panda();
    let n = model.nv();
    let q0: Vec<f64> = (0..n).map(|i| 0.1 * i as f64 + 0.2).collect();
    let v: Vec<f64> = (0..n).map(|i| 0.3 - 0.07 * i as f64).collect();
    for common in ["velocity_estimator = \"differentiator\"", "velocity_estimator = \"observer\"", ""] {
        let mut ctrl = Controller::configure(&model, &config(&model, LawKind::PdGravity, common)).unwrap();
        for k in 0..5 {
            let q: Vec<f64> = (0..n).map(|i| q0[i] + v[i] * k as f64 * T).collect();
            let input = Input { q: &q, qd: &v, q_ref: &q, qd_ref: &v, qdd_ref: &vec![0.0; n], task: None };
            if k == 0 {
                ctrl.activate(&input).unwrap();
            }
            let out = ctrl.step(&input).unwrap();
            let err = out.qd.iter().zip(&v).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            if k == 0 || !common.contains("observer") {
                assert!(err < 1e-12, "{common:?} tick {k}: {err}");
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------------
// friction

/// The Panda with Coulomb friction (2 N·m on joints 1–4, 0.5 N·m on 5–7, exact sign) in the plant and in
/// the controller's model. Without the feedforward (off explicitly: it is on by default), PD + gravity's
/// gains leave errors of `F_c / K_P` (largest on joint 7, `M̄_77` small; RMS 0.13 rad measured); the
/// feedforward `τ_f(q̇_d)` removes most of it along the move (1.0e-2 rad at `q̇_d`, 2.0e-2 at the measured
/// velocity): the RMS tracking error must at least halve.
#[test]
fn friction_feedforward_lowers_the_tracking_error() {
    let mut edit = panda().edit();
    for i in 0..edit.nv() {
        edit.friction_mut(i).coulomb = if i < 4 { 2.0 } else { 0.5 };
    }
    let model = edit.finish().unwrap();
    let (q0, q1) = default_move(&model);
    let reference = quintic(q0.clone(), q1, 2.0);
    let mut results = Vec::new();
    for common in [
        "friction_compensation = false",
        "friction_compensation = true",
        "friction_compensation = true\nfriction_velocity = \"measured\"",
    ] {
        let mut plant = Plant::new(&model, PlantConfig::default(), &q0).unwrap();
        let mut ctrl = Controller::configure(&model, &config(&model, LawKind::PdGravity, common)).unwrap();
        let (mut e2, mut count) = (0.0, 0);
        let mut friction_seen = 0.0f64;
        run(&mut plant, &mut ctrl, &reference, 2000, |t| {
            e2 += t.q_true.iter().zip(t.q_ref).map(|(a, b)| (a - b).powi(2)).sum::<f64>();
            count += 1;
            friction_seen = friction_seen.max(t.out.tau_friction.amax());
        });
        let e = rms(e2, count);
        eprintln!("{common:?}: RMS tracking error over the move {e:.4e} rad (max feedforward {friction_seen:.2} N·m)");
        results.push((e, friction_seen));
    }
    assert_eq!(results[0].1, 0.0, "no feedforward when off");
    assert!(results[1].0 < 0.5 * results[0].0, "reference velocity: {:?}", results);
    assert!(results[2].0 < 0.5 * results[0].0, "measured velocity: {:?}", results);
}

// ---------------------------------------------------------------------------------------------------
// limits

/// The reference drives joint 1 of the Panda 0.5 rad past its upper limit and joint 6 0.4 rad past its
/// lower limit (the plant does not enforce limits). With the default soft stops both stay strictly inside
/// their limits at every tick; without them (margin 0) both cross, so the check has teeth.
#[test]
fn soft_stops_keep_joints_inside_their_limits() {
    let model = panda();
    let (q0, _) = default_move(&model);
    let (up, low) = (model.joints()[0].limits().upper, model.joints()[5].limits().lower);
    let mut q1 = q0.clone();
    q1[0] = up + 0.5;
    q1[5] = low - 0.4;
    let reference = quintic(q0.clone(), q1, 2.0);
    for (common, expect_inside) in [("", true), ("soft_stop_margin = 0", false)] {
        let mut plant = Plant::new(&model, PlantConfig::default(), &q0).unwrap();
        let mut ctrl = Controller::configure(&model, &config(&model, LawKind::PdGravity, common)).unwrap();
        let (mut q1_max, mut q6_min, mut soft_max) = (f64::MIN, f64::MAX, 0.0f64);
        run(&mut plant, &mut ctrl, &reference, 4000, |t| {
            q1_max = q1_max.max(t.q_true[0]);
            q6_min = q6_min.min(t.q_true[5]);
            soft_max = soft_max.max(t.out.tau_soft.amax());
        });
        eprintln!("{common:?}: max q1 = {q1_max:.4} (limit {up}), min q6 = {q6_min:.4} (limit {low}), max soft torque {soft_max:.1} N·m");
        if expect_inside {
            assert!(q1_max < up && q6_min > low, "soft stops: q1 max {q1_max}, q6 min {q6_min}");
        } else {
            assert!(q1_max > up && q6_min < low, "without soft stops the reference takes the joints past the limits");
        }
    }
}

/// Torque limits far below the effort limits and a fast move: `|τ_i| ≤ τ_max,i` at every tick (exactly:
/// a clamp), the flags say exactly where the command before the limit exceeded it, the count matches,
/// and saturation did happen. A zero limit is rejected, naming the entry.
#[test]
fn torque_limit_is_respected_and_flagged() {
    let model = panda();
    let n = model.nv();
    let (q0, _) = default_move(&model);
    let q1: Vec<f64> = q0.iter().enumerate().map(|(i, q)| if i == 3 || i == 5 { *q } else { q + 0.8 }).collect();
    let reference = quintic(q0.clone(), q1, 0.4);
    let limit = [30.0, 30.0, 30.0, 30.0, 4.0, 4.0, 4.0];
    let mut plant = Plant::new(&model, PlantConfig::default(), &q0).unwrap();
    let mut ctrl = Controller::configure(
        &model,
        &config(&model, LawKind::ComputedTorque, "torque_limit = [30, 30, 30, 30, 4, 4, 4]"),
    )
    .unwrap();
    let mut saturated_ticks = 0;
    run(&mut plant, &mut ctrl, &reference, 1500, |t| {
        let o = t.out;
        let mut count = 0;
        for i in 0..n {
            assert!(o.tau[i].abs() <= limit[i], "joint {i}: {}", o.tau[i]);
            let before = o.tau_law[i] + o.tau_soft[i];
            assert_eq!(o.saturated[i], before.abs() > limit[i]);
            count += o.saturated[i] as usize;
        }
        assert_eq!(o.saturated_count, count);
        saturated_ticks += (count > 0) as usize;
    });
    eprintln!("saturated at {saturated_ticks} of 1500 ticks");
    assert!(saturated_ticks > 10);
    let mut c = ControllerConfig::new(LawKind::PdGravity, n, RATE);
    c.common.set_entry("torque_limit", 0, 0.0).unwrap_err();
    let bad = config_result(&model, "torque_limit = 0");
    assert!(
        matches!(bad, Err(Error::InvalidParameter { ref name, .. }) if name == "common.torque_limit[1]"),
        "{bad:?}"
    );
}

fn config_result(model: &Model, common: &str) -> Result<ControllerConfig> {
    let gains = GainsFile::from_toml(&format!("[common]\n{common}"))?;
    ControllerConfig::new(LawKind::PdGravity, model.nv(), RATE).with_gains(&gains)
}

/// The acceleration limit in one tick: a large step error at rest, `a_max = 1 rad/s²`, no soft stops
/// and no torque limit: the model's acceleration for the final command, `FD(q, q̇, τ)`, is within
/// `±a_max` (1e-9: the correction is exact up to the rounding of ABA against CRBA), and the limit was
/// active (the law alone would accelerate far faster).
#[test]
fn acceleration_limit_bounds_the_model_acceleration_of_the_command() {
    let model = panda();
    let n = model.nv();
    let mut ws = Workspace::new(&model);
    let (q0, _) = default_move(&model);
    let q_ref: Vec<f64> = q0.iter().map(|q| q + 0.3).collect();
    let z = vec![0.0; n];
    let common = "acceleration_limit = 1.0\nsoft_stop_margin = 0\ntorque_limit = 1e6";
    let mut ctrl = Controller::configure(&model, &config(&model, LawKind::PdGravity, common)).unwrap();
    let input = Input { q: &q0, qd: &z, q_ref: &q_ref, qd_ref: &z, qdd_ref: &z, task: None };
    ctrl.activate(&input).unwrap();
    let out = ctrl.output(&input).unwrap().clone();
    let law_only = forward_dynamics(&model, &mut ws, &q0, &z, out.tau_law.as_slice()).unwrap().amax();
    let qdd = forward_dynamics(&model, &mut ws, &q0, &z, out.tau.as_slice()).unwrap().clone();
    eprintln!("max |q̈| of the law's command {law_only:.2} rad/s², after the limit {:.6}", qdd.amax());
    assert!(law_only > 5.0);
    assert!(qdd.amax() <= 1.0 + 1e-9, "{qdd}");
}

/// A reference 5× faster than a velocity limit of 0.5 rad/s on joints 1 and 2 (PD + gravity, default
/// velocity limits elsewhere). The limiter bounds the command's model acceleration so that `q̇`
/// approaches the limit as a first-order lag: with the plant equal to the model the peak stays within
/// 2 % of the limit (the margin covers the one-tick lag of the measurement, `T a ≈ 1e-3 × 5 rad/s²`, and
/// the exact-sign friction the ABA sees at `q̇ = 0`); without the limit (a huge one) it reaches 2.5 rad/s.
#[test]
fn velocity_limit_holds_the_velocity() {
    let model = panda();
    let (q0, _) = default_move(&model);
    let mut q1 = q0.clone();
    q1[0] += 2.0;
    q1[1] += 1.0;
    let reference = quintic(q0.clone(), q1, 1.5);
    let mut peaks = Vec::new();
    for common in ["velocity_limit = 1e3", "velocity_limit = [0.5, 0.5, 2.175, 2.175, 2.61, 2.61, 2.61]"] {
        let mut plant = Plant::new(&model, PlantConfig::default(), &q0).unwrap();
        let mut ctrl = Controller::configure(&model, &config(&model, LawKind::PdGravity, common)).unwrap();
        let mut peak = 0.0f64;
        run(&mut plant, &mut ctrl, &reference, 2500, |t| peak = peak.max(t.qd_true[0].abs()).max(t.qd_true[1].abs()));
        eprintln!("{common:?}: peak |q̇| of joints 1, 2: {peak:.4} rad/s");
        peaks.push(peak);
    }
    assert!(peaks[0] > 1.0, "the reference is fast: {peaks:?}");
    assert!(peaks[1] < 0.5 * 1.02, "{peaks:?}");
}

// ---------------------------------------------------------------------------------------------------
// gain scheduling

/// `λ(M(q)⁻¹ K_P)`, ascending.
fn generalized_eigenvalues(m: &DMatrix<f64>, k: &DVector<f64>) -> Vec<f64> {
    let l = m.clone().cholesky().unwrap().l();
    let li = l.try_inverse().unwrap();
    let a = &li * DMatrix::from_diagonal(k) * li.transpose();
    let mut ev: Vec<f64> = ((&a + a.transpose()) * 0.5).symmetric_eigen().eigenvalues.iter().copied().collect();
    ev.sort_by(|a, b| a.partial_cmp(b).unwrap());
    ev
}

/// Over the configurations the defaults sample, the spread of each mode's `ln λ_j(M(q)⁻¹ K_P(q))` (the
/// log of the squared closed-loop natural frequencies of PD + gravity, modes sorted by frequency): its
/// standard deviation over the configurations, averaged over the modes, must be smaller with scheduling
/// where the schedule acts, and unchanged where it does not. The schedule only lowers a joint's gains
/// where its apparent inertia falls below `M̄/c` (the fastest modes): it acts on the Panda (aligned axes
/// near `q2 = 0`, `q6 = 0`) and at no sampled configuration of the UR5, whose spreads are then equal (to
/// 1e-12 relative: the same numbers). (The worst single mode's `max_q λ_j / min_q λ_j` is printed too:
/// on the Panda it grows, as the schedule lowers the fast modes only where they occur.)
#[test]
fn gain_scheduling_narrows_the_spread_of_natural_frequencies() {
    for model in [panda(), ur5()] {
        let n = model.nv();
        let plain = Controller::configure(&model, &config(&model, LawKind::PdGravity, "")).unwrap();
        let kp = DVector::from_column_slice(plain.params().resolved().find(|(s, _)| s.key == "Kp").unwrap().1.unwrap());
        let mbar = plain.common().mbar.clone();
        let mut ws = Workspace::new(&model);
        let mut m = DMatrix::zeros(n, n);
        let mut scratch = rmc_core::control::scheduling::ScheduleScratch::new(n);
        // ln λ_j per configuration, without [0] and with [1] scheduling
        let mut logs: [Vec<Vec<f64>>; 2] = [Vec::new(), Vec::new()];
        let mut active = false;
        for q in sample_configurations(&model, SAMPLES) {
            joint_inertia(&model, &mut ws, &q, &mut m).unwrap();
            let mut s = DVector::zeros(n);
            rmc_core::control::scheduling::inertia_schedule(
                &m,
                &mbar,
                rmc_core::control::scheduling::schedule_ratio(1.0 / RATE),
                &mut scratch,
                &mut s,
            )
            .unwrap();
            active |= s.iter().any(|s| *s < 1.0);
            for (c, k) in [kp.clone(), kp.component_mul(&s)].iter().enumerate() {
                logs[c].push(generalized_eigenvalues(&m, k).iter().map(|l| l.ln()).collect());
            }
        }
        let stats = |c: usize| -> (f64, f64) {
            let count = logs[c].len() as f64;
            let (mut std_sum, mut worst) = (0.0, 0.0f64);
            for j in 0..n {
                let mean = logs[c].iter().map(|l| l[j]).sum::<f64>() / count;
                std_sum += (logs[c].iter().map(|l| (l[j] - mean).powi(2)).sum::<f64>() / count).sqrt();
                let (lo, hi) = logs[c].iter().fold((f64::MAX, f64::MIN), |(lo, hi), l| (lo.min(l[j]), hi.max(l[j])));
                worst = worst.max((hi - lo).exp());
            }
            (std_sum / n as f64, worst)
        };
        let (without, with) = (stats(0), stats(1));
        eprintln!(
            "{}: mean over modes of std_q ln λ_j: without {:.3}, with {:.3}; worst mode max/min λ: without {:.1}, with {:.1}",
            model.name(), without.0, with.0, without.1, with.1
        );
        assert_eq!(active, model.name() == "panda", "{}: schedule active", model.name());
        if active {
            assert!(with.0 < without.0, "{}: {with:?} vs {without:?}", model.name());
        } else {
            assert!((with.0 - without.0).abs() <= 1e-12 * without.0, "{}: {with:?} vs {without:?}", model.name());
        }
    }
}

/// With scheduling (the default for PD + gravity), the command is `ĝ + s(q) (K_P q̃ + K_D (q̇_d − q̇))`,
/// `s_i = min(m_i(q)/M̄_ii, 4)` with the apparent inertia `m_i = 1/(M⁻¹)_ii` (checked in one tick against
/// an independent evaluation through nalgebra's inverse, 1e-9 relative); and the law brings both arms to
/// the goal of the default move (1e-2 rad, as control_smoke.rs) at 3 s, and still at 5 s (the default
/// gains are sized for the scheduled loop).
#[test]
fn scheduled_pd_gravity_scales_its_gains_and_reaches_the_goal() {
    for model in [panda(), ur5()] {
        let n = model.nv();
        let (q0, q1) = default_move(&model);
        let mut ctrl =
            Controller::configure(&model, &config(&model, LawKind::PdGravity, "gain_scheduling = true")).unwrap();
        let resolved = |key: &str| {
            DVector::from_column_slice(ctrl.params().resolved().find(|(s, _)| s.key == key).unwrap().1.unwrap())
        };
        let (kp, kd) = (resolved("Kp"), resolved("Kd"));
        let mbar = ctrl.common().mbar.clone();
        let qd: Vec<f64> = (0..n).map(|i| 0.05 * i as f64).collect();
        let zero = vec![0.0; n];
        let input = Input { q: &q0, qd: &qd, q_ref: &q1, qd_ref: &zero, qdd_ref: &zero, task: None };
        ctrl.activate(&input).unwrap();
        let out = ctrl.output(&input).unwrap().clone();
        let mut ws = Workspace::new(&model);
        let mut m = DMatrix::zeros(n, n);
        joint_inertia(&model, &mut ws, &q0, &mut m).unwrap();
        let g = gravity(&model, &mut ws, &q0).unwrap().clone();
        let m_inv = m.clone().try_inverse().unwrap();
        for i in 0..n {
            let s = (10.0 / m_inv[(i, i)] / mbar[i]).min(1.0);
            let expected = g[i] + s * (kp[i] * (q1[i] - q0[i]) - kd[i] * qd[i]);
            assert!(
                (out.tau_law[i] - expected).abs() <= 1e-9 * expected.abs().max(1.0),
                "joint {i}: {} vs {expected}",
                out.tau_law[i]
            );
        }
        let reference = quintic(q0.clone(), q1, 2.0);
        let mut plant = Plant::new(&model, PlantConfig::default(), &q0).unwrap();
        let mut ctrl =
            Controller::configure(&model, &config(&model, LawKind::PdGravity, "gain_scheduling = true")).unwrap();
        let mut final_error = 0.0;
        let mut at_3s = 0.0;
        run(&mut plant, &mut ctrl, &reference, 5000, |t| {
            final_error = t.q_true.iter().zip(t.q_ref).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt();
            if t.k == 2999 {
                at_3s = final_error;
            }
        });
        eprintln!(
            "{}: scheduled PD + gravity error {at_3s:.2e} rad at 3 s, {final_error:.2e} rad at 5 s",
            model.name()
        );
        assert!(at_3s < 1e-2, "{} at 3 s: {at_3s}", model.name());
        assert!(final_error < 1e-2, "{}: {final_error}", model.name());
    }
}

// ---------------------------------------------------------------------------------------------------
// every estimator with every law; lifecycle; allocation; serde

const ESTIMATORS: [&str; 3] = ["", "velocity_estimator = \"differentiator\"", "velocity_estimator = \"observer\""];

/// Every option on: the given estimator, friction feedforward at the estimated velocity, an acceleration
/// limit, tight torque and velocity limits, gain scheduling (soft stops are on by default).
fn everything(estimator: &str) -> String {
    format!("{estimator}\nfriction_compensation = true\nfriction_velocity = \"measured\"\nacceleration_limit = 50\ntorque_limit = 8\nvelocity_limit = 0.2\ngain_scheduling = true")
}

/// Each estimator works with every law: on a quantized encoder the default move reaches its goal within
/// 1e-2 rad on the Panda and the UR5 (control_smoke.rs's requirement).
#[test]
fn every_estimator_works_with_every_law() {
    for model in [panda(), ur5()] {
        let (q0, q1) = default_move(&model);
        let reference = quintic(q0.clone(), q1, 2.0);
        for &law in LawKind::ALL {
            for common in ESTIMATORS {
                let cfg = PlantConfig { counts_per_rad: Some(COUNTS_PER_RAD), ..Default::default() };
                let mut plant = Plant::new(&model, cfg, &q0).unwrap();
                let mut ctrl = Controller::configure(&model, &config(&model, law, common)).unwrap();
                let mut final_error = 0.0;
                let (mut q_end, mut q_ref_end) = (vec![], vec![]);
                run(&mut plant, &mut ctrl, &reference, 3000, |t| {
                    final_error = t.q_true.iter().zip(t.q_ref).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt();
                    q_end = t.q_true.to_vec();
                    q_ref_end = t.q_ref.to_vec();
                });
                if law.space() == rmc_core::control::Space::Task {
                    // a task-space law tracks the tip (m), not the joints: a redundant arm may reach it
                    // in another configuration
                    let mut ws = Workspace::new(&model);
                    let tip = model.tip_frame();
                    forward_kinematics(&model, &mut ws, &q_end).unwrap();
                    let x = ws.o_m_f[tip].translation;
                    forward_kinematics(&model, &mut ws, &q_ref_end).unwrap();
                    final_error = (x - ws.o_m_f[tip].translation).norm();
                }
                assert!(final_error < 1e-2, "{} {law:?} {common:?}: {final_error}", model.name());
            }
        }
    }
}

/// A deterministic input sequence that moves fast into the upper soft stop of joint 1 and beyond the
/// velocity limits, so that every option acts.
fn inputs(model: &Model, k: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = model.nv();
    let t = k as f64 * T;
    let up = model.joints()[0].limits().upper;
    let mut q: Vec<f64> = (0..n).map(|i| 0.3 * (i as f64 + 1.0).sin() + 0.4 * (3.0 * t).sin()).collect();
    q[0] = up - 0.05 + 0.02 * (5.0 * t).sin();
    q[5] = 1.0 + 0.2 * t;
    let q = q.iter().map(|x| (x * COUNTS_PER_RAD).round() / COUNTS_PER_RAD).collect();
    let qd: Vec<f64> = (0..n).map(|i| 1.2 * (3.0 * t + i as f64).cos()).collect();
    let q_ref: Vec<f64> = (0..n).map(|i| 0.5 * (2.0 * t + i as f64).sin()).collect();
    (q, qd, q_ref)
}

/// `output` changes nothing (twice the same bits, the same state), `commit` advances one tick and
/// `step` equals `output` then `commit`, for every estimator with every option on.
#[test]
fn output_is_pure_and_step_is_output_then_commit() {
    let model = panda();
    let n = model.nv();
    let qdd = vec![0.1; n];
    for est in ESTIMATORS {
        let cfg = config(&model, LawKind::PdGravity, &everything(est));
        let (mut a, mut b) =
            (Controller::configure(&model, &cfg).unwrap(), Controller::configure(&model, &cfg).unwrap());
        for k in 0..40 {
            let (q, qd, q_ref) = inputs(&model, k);
            let input = Input { q: &q, qd: &qd, q_ref: &q_ref, qd_ref: &qd, qdd_ref: &qdd, task: None };
            if k == 0 {
                a.activate(&input).unwrap();
                b.activate(&input).unwrap();
            }
            let before = a.state().clone();
            let first = a.output(&input).unwrap().tau.clone();
            let second = a.output(&input).unwrap().tau.clone();
            assert_eq!(bits(&first), bits(&second));
            assert_eq!(a.state(), &before, "output changed the state");
            a.commit(&input).unwrap();
            assert_eq!(a.state().tick, before.tick + 1);
            let stepped = b.step(&input).unwrap().tau.clone();
            assert_eq!(bits(&first), bits(&stepped), "{est:?} tick {k}");
            assert_eq!(a.state(), b.state());
        }
    }
}

fn bits(v: &DVector<f64>) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// With every option on and the limits active, `output`, `commit` and `step` allocate nothing, for each
/// estimator.
#[test]
fn common_layer_does_not_allocate() {
    let model = panda();
    let n = model.nv();
    let qdd = vec![0.1; n];
    for est in ESTIMATORS {
        for law in LawKind::ALL {
            let mut ctrl = Controller::configure(&model, &config(&model, *law, &everything(est))).unwrap();
            let mut counts = Vec::new();
            let mut active = (0usize, 0.0f64, 0.0f64);
            for k in 0..30 {
                let (q, qd, q_ref) = inputs(&model, k);
                let input = Input { q: &q, qd: &qd, q_ref: &q_ref, qd_ref: &qd, qdd_ref: &qdd, task: None };
                if k == 0 {
                    ctrl.activate(&input).unwrap();
                    ctrl.step(&input).unwrap();
                    continue;
                }
                counts.push(allocations(|| ctrl.output(&input).map(|_| ())));
                counts.push(allocations(|| ctrl.commit(&input)));
                counts.push(allocations(|| ctrl.step(&input).map(|_| ())));
                let o = ctrl.last_output();
                active = (
                    active.0.max(o.saturated_count),
                    active.1.max(o.tau_soft.amax()),
                    active.2.max(o.tau_friction.amax()),
                );
            }
            assert!(counts.iter().all(|c| *c == 0), "{est:?} {law:?}: {counts:?}");
            assert!(
                active.0 > 0 && active.1 > 0.0 && active.2 > 0.0,
                "{est:?} {law:?}: every option acted: {active:?}"
            );
        }
    }
    assert!(allocations(|| vec![1u8; 16]) >= 1, "the counter works");
}

/// Save the state after 25 ticks (bincode 2, serde), restore it into a controller configured the same
/// way: both continue bit for bit for 25 more ticks, for every estimator with every option on.
#[test]
fn state_round_trips_and_continues_bit_for_bit() {
    let model = panda();
    let n = model.nv();
    let qdd = vec![0.1; n];
    for est in ESTIMATORS {
        let cfg = config(&model, LawKind::PdGravity, &everything(est));
        let mut a = Controller::configure(&model, &cfg).unwrap();
        let mut b = Controller::configure(&model, &cfg).unwrap();
        let input_at = |k: usize| inputs(&model, k);
        for k in 0..50 {
            let (q, qd, q_ref) = input_at(k);
            let input = Input { q: &q, qd: &qd, q_ref: &q_ref, qd_ref: &qd, qdd_ref: &qdd, task: None };
            if k == 0 {
                a.activate(&input).unwrap();
            }
            if k == 25 {
                let bytes = bincode::serde::encode_to_vec(a.state(), bincode::config::standard()).unwrap();
                let (state, _): (ControllerState, usize) =
                    bincode::serde::decode_from_slice(&bytes, bincode::config::standard()).unwrap();
                assert_eq!(&state, a.state());
                b.restore(state).unwrap();
            }
            let ta = a.step(&input).unwrap().tau.clone();
            if k >= 25 {
                let tb = b.step(&input).unwrap().tau.clone();
                assert_eq!(bits(&ta), bits(&tb), "{est:?} tick {k}");
            }
        }
        assert_eq!(a.state(), b.state());
    }
    // a state of another estimator is refused
    let mut obs =
        Controller::configure(&model, &config(&model, LawKind::PdGravity, "velocity_estimator = \"observer\""))
            .unwrap();
    let mut diff =
        Controller::configure(&model, &config(&model, LawKind::PdGravity, "velocity_estimator = \"differentiator\""))
            .unwrap();
    let (q, qd, q_ref) = inputs(&model, 0);
    let input = Input { q: &q, qd: &qd, q_ref: &q_ref, qd_ref: &qd, qdd_ref: &qdd, task: None };
    obs.activate(&input).unwrap();
    assert!(diff.restore(obs.state().clone()).is_err());
}

/// The `[common]` table is checked like a law's: unknown keys, a differentiator cutoff at or above the
/// Nyquist frequency and a soft-stop margin over half the range are errors naming the key; the defaults
/// in use are reported (cutoff = rate / 20 = 50 Hz, the Panda's effort limits, 5 % margins).
#[test]
fn common_table_is_validated_and_reports_its_defaults() {
    let model = panda();
    assert!(
        matches!(config_result(&model, "velocity_estimater = \"observer\""), Err(Error::UnknownParameter { ref key, .. }) if key == "velocity_estimater")
    );
    assert!(matches!(config_result(&model, "velocity_estimator = \"kalman\""), Err(Error::GainsFile { .. })));
    let at_nyquist =
        config_result(&model, "velocity_estimator = \"differentiator\"\nvelocity_cutoff_hz = 500").unwrap();
    assert!(
        matches!(Controller::configure(&model, &at_nyquist), Err(Error::InvalidParameter { ref name, .. }) if name == "common.velocity_cutoff_hz")
    );
    let wide = config_result(&model, "soft_stop_margin = 3.0").unwrap();
    assert!(
        matches!(Controller::configure(&model, &wide), Err(Error::InvalidParameter { ref name, .. }) if name == "common.soft_stop_margin[1]")
    );
    let ctrl = Controller::configure(&model, &ControllerConfig::new(LawKind::PdGravity, model.nv(), RATE)).unwrap();
    let used = |key: &str| ctrl.common_params().resolved().find(|(s, _)| s.key == key).unwrap().1.unwrap().to_vec();
    assert_eq!(used("velocity_cutoff_hz"), vec![50.0]);
    assert_eq!(used("torque_limit"), model.joints().iter().map(|j| j.limits().effort).collect::<Vec<_>>());
    let margin = used("soft_stop_margin");
    for (m, j) in margin.iter().zip(model.joints()) {
        assert!((m - 0.05 * (j.limits().upper - j.limits().lower)).abs() < 1e-12);
    }
    // model-based laws compensate the friction of their model, and PD-type laws are scheduled
    assert_eq!(used("friction_compensation"), vec![1.0]);
    assert_eq!(used("gain_scheduling"), vec![1.0]);
}
