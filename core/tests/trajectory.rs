//! Trajectories tested alone: endpoints, continuity across knots, derivatives against finite differences,
//! limits, CSV errors, the default runs on the bundled arms, slerp angular velocity, no allocation.
//!
//! Finite-difference tolerances: the central difference `(f(t+h) − f(t−h))/2h` differs from `f'(t)` by
//! at most `h²/6 · max|f'''| + ε max|f| / h` (truncation + rounding, `ε = 2.2e-16`). With `h = 1e-5 T`
//! and trajectories whose derivatives scale as `Δq/T^k`, both terms are below `1e-8 (1 + |q|)/T^k`; the
//! tests allow `1e-6 (1 + |q|)/T^k`, far below the size of any real mistake (a wrong coefficient gives
//! errors of order `Δq/T^k`).
#![allow(clippy::needless_range_loop)]

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use rmc_core::trajectory::*;
use rmc_core::*;

mod common;
use common::{panda, ur5};
use std::f64::consts::PI;

#[global_allocator]
static GLOBAL: rmc_test_support::Counting = rmc_test_support::Counting;
use rmc_test_support::allocations;

/// `(q, q̇, q̈)` at `t`.
fn sample(traj: &JointTrajectory, t: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = traj.n();
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    traj.sample_into(t, &mut q, &mut qd, &mut qdd);
    (q, qd, qdd)
}

fn max_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0, |m, v| m.max(v.abs()))
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).fold(0.0, |m, (x, y)| m.max((x - y).abs()))
}

/// `q̇ = dq/dt` and `q̈ = dq̇/dt` by central differences at `t` (tolerance in the file doc; `time_scale`
/// is the trajectory's characteristic time `T`).
fn assert_derivatives(traj: &JointTrajectory, t: f64, time_scale: f64) {
    let h = 1e-5 * time_scale;
    let (q, qd, qdd) = sample(traj, t);
    let (qp, qdp, _) = sample(traj, t + h);
    let (qm, qdm, _) = sample(traj, t - h);
    let scale = 1.0 + max_abs(&q);
    for j in 0..traj.n() {
        let fd_v = (qp[j] - qm[j]) / (2.0 * h);
        let fd_a = (qdp[j] - qdm[j]) / (2.0 * h);
        let (tol_v, tol_a) = (1e-6 * scale / time_scale, 1e-6 * scale / (time_scale * time_scale));
        assert!((fd_v - qd[j]).abs() <= tol_v, "t = {t}, joint {j}: q̇ = {}, finite difference {fd_v}", qd[j]);
        assert!((fd_a - qdd[j]).abs() <= tol_a, "t = {t}, joint {j}: q̈ = {}, finite difference {fd_a}", qdd[j]);
    }
}

/// `q`, `q̇` (and `q̈` when `c2`) continuous across `t`, sampled at `t ± δ`, `δ = 1e-9 T`. A continuous
/// `f` changes over `2δ` by at most `2δ max|f'|`, so `q` may move by `4δ max|q̇(t ± δ)|`, `q̇` by
/// `4δ max|q̈(t ± δ)|` (factor 2 for the variation of `f'` itself), plus rounding (1e-12 relative); `q̈`
/// by `1e-6 (1 + |q|)/T²` (jerk below 500 (1 + |q|)/T³). A real jump is of the order of the value.
fn assert_continuous(traj: &JointTrajectory, t: f64, time_scale: f64, c2: bool) {
    let d = 1e-9 * time_scale;
    let (q0, qd0, qdd0) = sample(traj, t - d);
    let (q1, qd1, qdd1) = sample(traj, t + d);
    let scale = 1.0 + max_abs(&q0);
    let tol_q = 4.0 * d * max_abs(&qd0).max(max_abs(&qd1)) + 1e-12 * scale;
    let tol_qd = 4.0 * d * max_abs(&qdd0).max(max_abs(&qdd1)) + 1e-12 * scale / time_scale;
    assert!(max_diff(&q0, &q1) <= tol_q, "q jumps at t = {t}: {q0:?} → {q1:?}");
    assert!(max_diff(&qd0, &qd1) <= tol_qd, "q̇ jumps at t = {t}: {qd0:?} → {qd1:?}");
    if c2 {
        assert!(
            max_diff(&qdd0, &qdd1) <= 1e-6 * scale / (time_scale * time_scale),
            "q̈ jumps at t = {t}: {qdd0:?} → {qdd1:?}"
        );
    }
}

// ---------------------------------------------------------------- quintic

#[test]
fn quintic_endpoints_exact_and_peaks_as_stated() {
    let (q0, q1, big_t) = (vec![0.1, -0.7, 2.3], vec![1.3, -0.2, -1.9], 1.7);
    let traj: JointTrajectory = Quintic::new(&q0, &q1, big_t).unwrap().into();
    assert_eq!(traj.duration(), big_t);
    assert_eq!(sample(&traj, 0.0), (q0.clone(), vec![0.0; 3], vec![0.0; 3]));
    assert_eq!(sample(&traj, big_t), (q1.clone(), vec![0.0; 3], vec![0.0; 3]));
    // peak velocity 15/8 h/T at T/2, peak acceleration 10/√3 h/T² at τ = 1/2 − √3/6 (module doc); 1e-12
    // relative covers the rounding of a few polynomial operations
    let (_, qd, _) = sample(&traj, big_t / 2.0);
    let (_, _, qdd) = sample(&traj, big_t * (0.5 - 3f64.sqrt() / 6.0));
    for j in 0..3 {
        let h = q1[j] - q0[j];
        assert!((qd[j] - 15.0 / 8.0 * h / big_t).abs() <= 1e-12 * h.abs() / big_t);
        assert!((qdd[j] - 10.0 / 3f64.sqrt() * h / (big_t * big_t)).abs() <= 1e-12 * h.abs() / (big_t * big_t));
    }
}

#[test]
fn quintic_scaling_is_symmetric_and_rest_to_rest() {
    assert_eq!(quintic_scaling(0.0), [0.0, 0.0, 0.0]);
    assert_eq!(quintic_scaling(1.0), [1.0, 0.0, 0.0]);
    for k in 0..=100 {
        let tau = k as f64 / 100.0;
        let [s, ds, dds] = quintic_scaling(tau);
        let [s_m, ds_m, dds_m] = quintic_scaling(1.0 - tau);
        // s(τ) + s(1 − τ) = 1, s' even and s'' odd about 1/2; 1e-14: rounding of the polynomials
        assert!(
            (s + s_m - 1.0).abs() <= 1e-14 && (ds - ds_m).abs() <= 1e-13 && (dds + dds_m).abs() <= 1e-13,
            "τ = {tau}"
        );
        assert!((0.0..=1.0).contains(&s) && ds >= 0.0);
    }
}

#[test]
fn outside_the_time_range_the_trajectory_holds_at_rest() {
    // a sine has q̇, q̈ ≠ 0 inside, so the zeroing outside is visible
    let traj: JointTrajectory = Sine::new(&[0.2, -0.1], &[0.3, -0.2], 0.3, 4.0).unwrap().into();
    let (q_end, qd_end, _) = sample(&traj, 4.0);
    assert!(max_abs(&qd_end) > 0.1, "the test needs motion at the end");
    assert_eq!(sample(&traj, 4.5), (q_end, vec![0.0; 2], vec![0.0; 2]));
    assert_eq!(sample(&traj, -1.0), (vec![0.2, -0.1], vec![0.0; 2], vec![0.0; 2]));
    assert_eq!(sample(&traj, f64::NAN), sample(&traj, -1.0));
    let (_, _, qdd0) = sample(&traj, 0.0);
    assert!(max_abs(&qdd0) > 0.1, "at t = 0 exactly the trajectory's own q̈ (a ω² ≠ 0)");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, ..ProptestConfig::default() })]

    #[test]
    fn quintic_random_endpoints_and_durations(
        q0 in prop::collection::vec(-5.0..5.0f64, 1..8),
        q1_seed in prop::collection::vec(-5.0..5.0f64, 8),
        big_t in 0.05..20.0f64,
        taus in prop::collection::vec(0.01..0.99f64, 6),
    ) {
        let q1 = &q1_seed[..q0.len()];
        let traj: JointTrajectory = Quintic::new(&q0, q1, big_t).unwrap().into();
        prop_assert_eq!(sample(&traj, 0.0).0, q0.clone());
        prop_assert_eq!(sample(&traj, big_t).0, q1.to_vec());
        for &tau in &taus {
            let t = tau * big_t;
            assert_derivatives(&traj, t, big_t);
            // s is monotone: q stays between q0 and q1 (1e-12: rounding)
            let (q, _, _) = sample(&traj, t);
            for j in 0..q0.len() {
                let (lo, hi) = (q0[j].min(q1[j]), q0[j].max(q1[j]));
                prop_assert!(q[j] >= lo - 1e-12 && q[j] <= hi + 1e-12);
            }
        }
    }
}

// ---------------------------------------------------------------- trapezoidal

fn trapezoid(q0: &[f64], q1: &[f64], v_max: &[f64], a_max: &[f64]) -> Trapezoidal {
    Trapezoidal::new(TrapezoidalSpec { q0: q0.to_vec(), q1: q1.to_vec(), v_max: v_max.to_vec(), a_max: a_max.to_vec() })
        .unwrap()
}

/// Checks limits (sampled at T/2000), exact endpoints, continuity of q and q̇, derivatives between the
/// phase switches; returns the peak speeds.
fn check_trapezoid(x: &Trapezoidal) -> Vec<f64> {
    let spec = x.spec().clone();
    let traj: JointTrajectory = x.clone().into();
    let (n, big_t) = (traj.n(), traj.duration());
    assert_eq!(sample(&traj, 0.0).0, spec.q0);
    assert_eq!(sample(&traj, big_t), (spec.q1.clone(), vec![0.0; n], sample(&traj, big_t).2));
    let mut peak = vec![0.0f64; n];
    for k in 0..=2000 {
        let (_, qd, qdd) = sample(&traj, big_t * k as f64 / 2000.0);
        for j in 0..n {
            // limits hold up to rounding (1e-12 relative)
            assert!(qd[j].abs() <= spec.v_max[j] * (1.0 + 1e-12), "joint {j}: |q̇| = {} > v_max", qd[j].abs());
            assert!(qdd[j].abs() <= spec.a_max[j] * (1.0 + 1e-12), "joint {j}: |q̈| = {} > a_max", qdd[j].abs());
            peak[j] = peak[j].max(qd[j].abs());
        }
    }
    let switches: Vec<f64> = (0..n)
        .filter(|&j| x.cruise_velocity()[j] > 0.0)
        .flat_map(|j| [x.cruise_velocity()[j] / spec.a_max[j], big_t - x.cruise_velocity()[j] / spec.a_max[j]])
        .collect();
    for &t in &switches {
        assert_continuous(&traj, t, big_t, false);
    }
    for k in 1..40 {
        let t = big_t * k as f64 / 40.0;
        if switches.iter().all(|s| (s - t).abs() > 2e-5 * big_t) {
            assert_derivatives(&traj, t, big_t);
        }
    }
    peak
}

#[test]
fn trapezoid_respects_limits_and_synchronizes() {
    // joint 0: long move, reaches v_max (trapezoid); joint 1: short move (triangle alone); joint 2: still
    let (q0, q1, v_max, a_max) = ([0.0, 1.0, 0.5], [3.0, 0.9, 0.5], [1.0, 2.0, 1.0], [2.0, 1.0, 1.0]);
    let x = trapezoid(&q0, &q1, &v_max, &a_max);
    // alone: T_0 = h/v + v/a = 3 + 0.5 = 3.5 s; T_1 = 2√(0.1/1) = 0.632 s; all take the slowest
    assert!((x.duration() - 3.5).abs() <= 1e-12, "T = {}", x.duration());
    let peak = check_trapezoid(&x);
    // the slowest joint cruises at v_max; the others cruise at v solving v² − aTv + ah = 0 (1e-9: the
    // peak is read off samples of a flat cruise, exact up to rounding)
    assert!((peak[0] - 1.0).abs() <= 1e-9);
    let v1 = (3.5 - (3.5f64 * 3.5 - 4.0 * 0.1).sqrt()) / 2.0;
    assert!((peak[1] - v1).abs() <= 1e-9, "joint 1 cruises at {} ≠ {v1}", peak[1]);
    assert_eq!(peak[2], 0.0);
}

#[test]
fn trapezoid_triangle_when_the_distance_is_short() {
    // h = 0.5 < v²/a = 4: the profile never reaches v_max; T = 2√(h/a) = 1 s, peak speed √(ha) = 1 rad/s
    let x = trapezoid(&[0.0], &[-0.5], &[4.0], &[2.0]);
    assert!((x.duration() - 1.0).abs() <= 1e-12);
    let peak = check_trapezoid(&x);
    assert!((peak[0] - 1.0).abs() <= 1e-9 && peak[0] < 4.0);
    // infinite v_max is allowed (a triangle)
    let x = trapezoid(&[0.0, 0.0], &[1.0, 2.0], &[f64::INFINITY, 1.0], &[1.0, 1.0]);
    assert!((x.duration() - 3.0).abs() <= 1e-12, "joint 1 alone: 2/1 + 1/1 = 3 s, got {}", x.duration());
    check_trapezoid(&x);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn trapezoid_random(
        rows in prop::collection::vec((-3.0..3.0f64, -3.0..3.0f64, 0.2..4.0f64, 0.2..8.0f64), 1..6),
    ) {
        let q0: Vec<f64> = rows.iter().map(|r| r.0).collect();
        let q1: Vec<f64> = rows.iter().map(|r| r.1).collect();
        let v: Vec<f64> = rows.iter().map(|r| r.2).collect();
        let a: Vec<f64> = rows.iter().map(|r| r.3).collect();
        let x = trapezoid(&q0, &q1, &v, &a);
        let alone = (0..q0.len()).map(|j| {
            let h = (q1[j] - q0[j]).abs();
            if h >= v[j] * v[j] / a[j] { h / v[j] + v[j] / a[j] } else { 2.0 * (h / a[j]).sqrt() }
        }).fold(0.0, f64::max);
        prop_assert!((x.duration() - alone).abs() <= 1e-12 * alone);
        check_trapezoid(&x);
    }
}

// ---------------------------------------------------------------- via points

#[test]
fn via_points_pass_through_points_c2_at_rest_at_the_ends() {
    let times = [1.0, 2.0, 2.5, 4.0, 5.0];
    let points = vec![vec![0.0, 1.0], vec![1.0, 0.5], vec![1.5, 0.8], vec![0.5, 0.8], vec![0.4, -0.2]];
    let via = ViaPoints::new(&times, &points).unwrap();
    let traj: JointTrajectory = via.clone().into();
    assert_eq!(traj.duration(), 4.0);
    for (k, p) in points.iter().enumerate() {
        let (q, _, qdd) = sample(&traj, times[k] - times[0]);
        assert_eq!(&q, p, "knot {k}");
        assert_eq!(qdd, vec![0.0; 2], "zero accelerations at the via points (exact: the basis vanishes)");
    }
    assert_eq!(sample(&traj, 0.0).1, vec![0.0; 2]);
    assert_eq!(sample(&traj, 4.0).1, vec![0.0; 2]);
    // joint 0 turns at knot 2 (slopes +1, −2/3): zero velocity; joint 1 is flat on segment 2: zero
    assert_eq!(via.via_velocity(2, 0), 0.0);
    assert_eq!(via.via_velocity(2, 1), 0.0);
    // joint 0 at knot 1: slopes 1 and 1, harmonic mean 1
    assert!((via.via_velocity(1, 0) - 1.0).abs() <= 1e-15);
    for &t in &times[1..times.len() - 1] {
        assert_continuous(&traj, t - times[0], 1.0, true);
    }
    for k in 1..80 {
        assert_derivatives(&traj, 4.0 * k as f64 / 80.0 + 0.0123, 1.0);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn via_points_never_overshoot(
        steps in prop::collection::vec((0.05..3.0f64, -2.0..2.0f64, -2.0..2.0f64), 2..8),
    ) {
        let mut times = vec![0.0];
        let mut points = vec![vec![0.0, 0.0]];
        for (dt, a, b) in &steps {
            times.push(times.last().unwrap() + dt);
            points.push(vec![*a, *b]);
        }
        let traj: JointTrajectory = ViaPoints::new(&times, &points).unwrap().into();
        // every segment is monotone (module doc): q between its two via points, up to rounding 1e-12
        for k in 0..times.len() - 1 {
            for i in 0..=50 {
                let t = times[k] + (times[k + 1] - times[k]) * i as f64 / 50.0;
                let (q, _, _) = sample(&traj, t);
                for j in 0..2 {
                    let (lo, hi) = (points[k][j].min(points[k + 1][j]), points[k][j].max(points[k + 1][j]));
                    prop_assert!(q[j] >= lo - 1e-12 && q[j] <= hi + 1e-12, "segment {k}, joint {j}: {} outside [{lo}, {hi}]", q[j]);
                }
            }
        }
        for &t in &times[1..times.len() - 1] {
            let min_dt = steps.iter().map(|s| s.0).fold(f64::INFINITY, f64::min);
            assert_continuous(&traj, t, min_dt, true);
        }
    }
}

// ---------------------------------------------------------------- spline and CSV

const CSV: &str = "t,q_1,q_2\n0.0, 0.0, 1.0\n0.5, 0.3, 1.2\n# a comment\n\n1.25, 0.1, 0.9\n2.0, -0.4, 1.1\n";

#[test]
fn spline_passes_through_the_csv_points_c2_at_rest_at_the_ends() {
    let spline = Spline::from_csv_str(CSV, Some(2)).unwrap();
    let rows = [[0.0, 0.0, 1.0], [0.5, 0.3, 1.2], [1.25, 0.1, 0.9], [2.0, -0.4, 1.1]];
    let traj: JointTrajectory = spline.clone().into();
    assert_eq!((traj.n(), traj.duration()), (2, 2.0));
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(sample(&traj, row[0]).0, row[1..].to_vec(), "row {k}");
        assert_eq!(spline.point(k), &row[1..]);
    }
    // clamped: zero velocity at both ends, up to the rounding of the moment solve (1e-15)
    assert!(max_abs(&sample(&traj, 0.0).1) <= 1e-15 && max_abs(&sample(&traj, 2.0).1) <= 1e-15);
    for row in &rows[1..3] {
        assert_continuous(&traj, row[0], 1.0, true);
    }
    for k in 1..60 {
        assert_derivatives(&traj, 2.0 * k as f64 / 60.0 + 0.0071, 1.0);
    }
}

#[test]
fn spline_reproduces_a_cubic_with_zero_end_slopes() {
    // y = 3t² − 2t³ on [0, 1] has y'(0) = y'(1) = 0 and is cubic, so it is the unique clamped spline
    // through any of its samples: the spline equals it everywhere (1e-12: rounding of the solve)
    let times = [0.0, 0.13, 0.4, 0.45, 0.8, 1.0];
    let y = |t: f64| 3.0 * t * t - 2.0 * t * t * t;
    let points: Vec<Vec<f64>> = times.iter().map(|&t| vec![y(t)]).collect();
    let traj: JointTrajectory = Spline::new(&times, &points).unwrap().into();
    for k in 0..=200 {
        let t = k as f64 / 200.0;
        let (q, qd, qdd) = sample(&traj, t);
        assert!(
            (q[0] - y(t)).abs() <= 1e-12
                && (qd[0] - (6.0 * t - 6.0 * t * t)).abs() <= 1e-11
                && (qdd[0] - (6.0 - 12.0 * t)).abs() <= 1e-10,
            "t = {t}"
        );
    }
}

#[test]
fn csv_times_are_taken_from_the_first_row() {
    let spline = Spline::from_csv_str("10.0,1.0\n10.5,2.0\n11.0,1.5\n", None).unwrap();
    let traj: JointTrajectory = spline.into();
    assert_eq!(traj.duration(), 1.0);
    assert_eq!(sample(&traj, 0.5).0, vec![2.0]);
}

fn csv_error(text: &str, n: Option<usize>) -> (usize, String) {
    match Spline::from_csv_str(text, n) {
        Err(e @ Error::TrajectoryCsv { .. }) => {
            let Error::TrajectoryCsv { line, ref reason, .. } = e else { unreachable!() };
            assert!(e.to_string().contains(&format!("line {line}")), "message names the line: {e}");
            (line, reason.clone())
        }
        other => panic!("expected a CSV error for {text:?}, got {other:?}"),
    }
}

#[test]
fn csv_errors_name_the_line() {
    let (line, reason) = csv_error("t,q1\n0,0\n1,1\n1,2\n", None);
    assert_eq!(line, 4);
    assert!(reason.contains("increase strictly"), "{reason}");
    let (line, reason) = csv_error("t,q1\n0,0\n0.5,1\n0.2,2\n", None);
    assert_eq!(line, 4, "decreasing t: {reason}");
    let (line, reason) = csv_error("0,0,0\n1,1\n", None);
    assert_eq!(line, 2);
    assert!(reason.contains("2 columns") && reason.contains("first row (line 1) has 3"), "{reason}");
    let (line, reason) = csv_error("t,a,b\n0,0\n", None);
    assert_eq!(line, 2);
    assert!(reason.contains("header (line 1)"), "{reason}");
    let (line, reason) = csv_error("0,0\n1,NaN\n", None);
    assert_eq!(line, 2);
    assert!(reason.contains("q_1") && reason.contains("not finite"), "{reason}");
    let (line, reason) = csv_error("0,0\n1,abc\n", None);
    assert_eq!(line, 2);
    assert!(reason.contains("`abc` is not a number"), "{reason}");
    let (line, reason) = csv_error("", None);
    assert_eq!(line, 1);
    assert!(reason.contains("no data rows"), "{reason}");
    let (line, _) = csv_error("t,q1\n# nothing\n\n", None);
    assert_eq!(line, 3, "header only: the end of the text");
    let (line, reason) = csv_error("t,q\n\n0,1\n", None);
    assert_eq!(line, 3);
    assert!(reason.contains("only one data row"), "{reason}");
    let (line, reason) = csv_error("t,q1,q2\n0,0,0\n1,1,1\n", Some(7));
    assert_eq!(line, 1);
    assert!(reason.contains("expected 8"), "{reason}");
    let (line, reason) = csv_error("0\n1\n", None);
    assert_eq!(line, 1);
    assert!(reason.contains("at least one joint"), "{reason}");
}

#[test]
fn csv_file_reading() {
    let path = std::env::temp_dir().join(format!("rmc_trajectory_test_{}.csv", std::process::id()));
    std::fs::write(&path, "t,q1\n0,0\n1,1\n1,2\n").unwrap();
    let e = Spline::from_csv_file(&path, None).unwrap_err();
    assert!(matches!(&e, Error::TrajectoryCsv { file, line: 4, .. } if file == &path.display().to_string()), "{e}");
    std::fs::write(&path, CSV).unwrap();
    assert_eq!(Spline::from_csv_file(&path, Some(2)).unwrap(), Spline::from_csv_str(CSV, Some(2)).unwrap());
    std::fs::remove_file(&path).unwrap();
    assert!(matches!(Spline::from_csv_file(&path, None), Err(Error::Io { .. })));
}

// ---------------------------------------------------------------- sines, sequence, hold

#[test]
fn sines_match_finite_differences_and_their_bounds() {
    let sine: JointTrajectory = Sine::new(&[0.1, -0.3], &[0.2, -0.4], 0.7, 5.0).unwrap().into();
    let terms = vec![
        vec![SineTerm { amplitude: 0.1, frequency: 0.3 }, SineTerm { amplitude: -0.05, frequency: 1.1 }],
        vec![SineTerm { amplitude: 0.2, frequency: 0.45 }],
    ];
    let multi = MultiSine::new(&[0.0, 1.0], terms, 1.5, 6.0).unwrap();
    let traj: JointTrajectory = multi.clone().into();
    // (off the taper joins at 1.5 s and 4.5 s, where the jerk jumps and the central difference of q̇ errs
    // by about jump·h/4)
    for k in 1..100 {
        assert_derivatives(&sine, 5.0 * k as f64 / 100.0, 1.0);
        assert_derivatives(&traj, 6.0 * k as f64 / 100.0 + 0.0037, 1.0);
    }
    // the taper joins at 1.5 s and 4.5 s: C² there
    assert_continuous(&traj, 1.5, 1.0, true);
    assert_continuous(&traj, 4.5, 1.0, true);
    // starts and ends at rest at q0 (taper), q̈ = 0 at both ends (1e-15: w(1.0 − 1.0) is exact, 0·S)
    assert_eq!(sample(&traj, 0.0), (vec![0.0, 1.0], vec![0.0; 2], vec![0.0; 2]));
    let (q, qd, qdd) = sample(&traj, 6.0);
    assert!(max_diff(&q, &[0.0, 1.0]) <= 1e-15 && max_abs(&qd) <= 1e-15 && max_abs(&qdd) <= 1e-15);
    // the amplitude-sum bound holds at every sample
    assert_eq!(multi.bounds(0), (-0.1, 0.2));
    for k in 0..=6000 {
        let (q, _, _) = sample(&traj, k as f64 / 1000.0);
        for (j, &qj) in q.iter().enumerate() {
            let (lo, hi) = multi.bounds(j);
            assert!(qj >= lo - 1e-15 && qj <= hi + 1e-15);
        }
    }
}

#[test]
fn sequence_joins_parts_and_checks_the_junctions() {
    let a: JointTrajectory = Quintic::new(&[0.0], &[1.0], 2.0).unwrap().into();
    let b: JointTrajectory = Hold::new(&[1.0], 0.5).unwrap().into();
    let c: JointTrajectory = Quintic::new(&[1.0], &[-1.0], 1.0).unwrap().into();
    let seq: JointTrajectory = Sequence::new(vec![a, b.clone(), c]).unwrap().into();
    assert_eq!(seq.duration(), 3.5);
    assert_eq!(sample(&seq, 2.25).0, vec![1.0]);
    assert_eq!(sample(&seq, 3.5).0, vec![-1.0]);
    assert_eq!(sample(&seq, 3.0).0, vec![0.0], "midpoint of the last part");
    for t in [2.0, 2.5] {
        assert_continuous(&seq, t, 1.0, true);
    }
    let far: JointTrajectory = Hold::new(&[0.5], 1.0).unwrap().into();
    assert!(matches!(Sequence::new(vec![b.clone(), far]), Err(Error::InvalidParameter { .. })));
    let two: JointTrajectory = Hold::new(&[1.0, 1.0], 1.0).unwrap().into();
    assert!(Sequence::new(vec![b, two]).is_err());
    assert!(Sequence::new(vec![]).is_err());
}

#[test]
fn constructors_reject_bad_input() {
    assert!(matches!(
        Quintic::new(&[0.0, 1.0], &[1.0], 1.0),
        Err(Error::SizeMismatch { what: "q1", expected: 2, actual: 1 })
    ));
    assert!(matches!(Quintic::new(&[f64::NAN], &[1.0], 1.0), Err(Error::NotFinite { what: "q0", index: 0, .. })));
    for bad in [0.0, -1.0, f64::INFINITY, f64::NAN] {
        assert!(Quintic::new(&[0.0], &[1.0], bad).is_err(), "duration {bad}");
        assert!(Sine::new(&[0.0], &[1.0], bad, 1.0).is_err(), "frequency {bad}");
    }
    let spec = TrapezoidalSpec { q0: vec![0.0], q1: vec![1.0], v_max: vec![1.0], a_max: vec![0.0] };
    assert!(Trapezoidal::new(spec.clone()).is_err());
    assert!(Trapezoidal::new(TrapezoidalSpec { a_max: vec![f64::INFINITY], ..spec.clone() }).is_err());
    assert!(Trapezoidal::new(TrapezoidalSpec { v_max: vec![-1.0], a_max: vec![1.0], ..spec }).is_err());
    assert!(ViaPoints::new(&[0.0, 1.0, 1.0], &[vec![0.0], vec![1.0], vec![2.0]]).is_err());
    assert!(ViaPoints::new(&[0.0], &[vec![0.0]]).is_err());
    assert!(Spline::new(&[0.0, 1.0], &[vec![0.0], vec![1.0, 2.0]]).is_err());
    assert!(Spline::new(&[0.0, 1.0], &[vec![0.0]]).is_err());
    assert!(
        MultiSine::new(&[0.0], vec![vec![SineTerm { amplitude: 1.0, frequency: 1.0 }]], 0.6, 1.0).is_err(),
        "taper > T/2"
    );
    assert!(Hold::new(&[0.0], -1.0).is_err());
}

// ---------------------------------------------------------------- limits and start checks

#[test]
fn limit_and_start_checks() {
    let model = panda();
    let limits: Vec<JointLimits> = model.joints().iter().map(|j| *j.limits()).collect();
    let run = DefaultRun::new(&limits).unwrap();
    assert!(check_within_limits(&run.quintic(), &limits, 1e-3).is_ok());
    // a goal beyond joint 3's upper limit
    let mut goal = run.q_start.clone();
    goal[3] = limits[3].upper + 0.1;
    let traj: JointTrajectory = Quintic::new(&run.q_start, &goal, 2.0).unwrap().into();
    match check_within_limits(&traj, &limits, 1e-3) {
        Err(Error::TrajectoryOutsideLimits { joint: 3, q, upper, .. }) => assert!(q > upper),
        other => panic!("expected joint 3 outside its limits, got {other:?}"),
    }
    assert!(check_within_limits(&traj, &limits[..3], 1e-3).is_err());
    // a file that starts 0.2 rad away from the measured position on joint 1
    let csv = "t,q1,q2\n0,0.0,0.2\n1,0.1,0.3\n";
    let file: JointTrajectory = Spline::from_csv_str(csv, Some(2)).unwrap().into();
    assert!(check_start_near(&file, &[0.0, 0.19], 0.05).is_ok());
    match check_start_near(&file, &[0.0, 0.0], 0.05) {
        Err(e @ Error::TrajectoryStartFar { joint: 1, .. }) => {
            assert!(e.to_string().contains("0.05"))
        }
        other => panic!("expected joint 1 too far, got {other:?}"),
    }
    assert!(check_start_near(&file, &[0.0], 0.05).is_err());
    assert!(check_start_near(&file, &[0.0, f64::NAN], 0.05).is_err());
}

// ---------------------------------------------------------------- default runs

fn check_default_runs(model: &Model) {
    let limits: Vec<JointLimits> = model.joints().iter().map(|j| *j.limits()).collect();
    let run = DefaultRun::from_model(model).unwrap();
    let n = model.nv();
    for i in 0..n {
        let (lo, hi) = (limits[i].lower, limits[i].upper);
        let r = hi - lo;
        assert_eq!((run.band_lo[i], run.band_hi[i]), (lo + 0.05 * r, hi - 0.05 * r), "joint {i}");
        assert_eq!(run.q_start[i], 0.0f64.max(run.band_lo[i]).min(run.band_hi[i]));
        assert_eq!(run.q_goal[i], (run.q_start[i] + 0.5).max(run.band_lo[i]).min(run.band_hi[i]));
    }
    let (quintic, sine, excite) = (run.quintic(), run.sine(), run.excite());
    assert_eq!((quintic.duration(), sine.duration(), excite.duration()), (3.0, 10.0, 10.0));
    assert_eq!(sample(&quintic, 2.0).0, run.q_goal);
    assert_eq!(sample(&quintic, 3.0), (run.q_goal.clone(), vec![0.0; n], vec![0.0; n]));
    for traj in [&quintic, &sine, &excite] {
        // starts at rest at q_start
        let (q, qd, _) = sample(traj, 0.0);
        assert_eq!((q, qd), (run.q_start.clone(), vec![0.0; n]));
        // inside the band at every millisecond (1e-12: rounding of the amplitude sum), hence inside
        // the joint limits
        for k in 0..=(traj.duration() * 1000.0) as usize {
            let (q, _, _) = sample(traj, k as f64 * 1e-3);
            for i in 0..n {
                assert!(
                    q[i] >= run.band_lo[i] - 1e-12 && q[i] <= run.band_hi[i] + 1e-12,
                    "joint {i} at {} ms: {}",
                    k,
                    q[i]
                );
            }
        }
        assert!(check_within_limits(traj, &limits, 1e-3).is_ok());
    }
    // sine and excite end at rest (sine: 5 whole periods; excite: taper); 1e-12: cos(10π) rounding
    for traj in [&sine, &excite] {
        let (q, qd, _) = sample(traj, 10.0);
        assert!(max_diff(&q, &run.q_start) <= 1e-12 && max_abs(&qd) <= 1e-12);
    }
    // the sine amplitude is the stated one and the swing 2A fits the room toward σ
    for i in 0..n {
        let (sigma, room) = run.direction(i);
        let a = run.amplitude(i);
        assert!(a <= 0.3 && 2.0 * a <= room + 1e-15 && a > 0.0, "joint {i}: A = {a}, room {room}");
        let (q, _, _) = sample(&sine, 1.0); // 1 − cos(π) = 2: the far end of the swing
        assert!((q[i] - (run.q_start[i] + sigma * 2.0 * a)).abs() <= 1e-12);
    }
    // excitation: the amplitude-sum bound (exact) lies in the band, frequencies pairwise distinct, in
    // [0.15, 0.75) Hz; the motion is rich: every joint moves by more than half its swing
    let JointTrajectory::MultiSine(multi) = &excite else { panic!("excite is a multi-sine") };
    let mut all: Vec<f64> = Vec::new();
    for i in 0..n {
        let (lo, hi) = multi.bounds(i);
        assert!(lo >= run.band_lo[i] - 1e-12 && hi <= run.band_hi[i] + 1e-12);
        assert_eq!(multi.terms(i).len(), DefaultRun::EXCITE_TERMS);
        all.extend(multi.terms(i).iter().map(|t| t.frequency));
    }
    assert!(all.iter().all(|f| (0.15..0.75).contains(f)));
    for (a, fa) in all.iter().enumerate() {
        for fb in &all[a + 1..] {
            assert!((fa - fb).abs() > 1e-3, "frequencies {fa} and {fb} too close");
        }
    }
    for i in 0..n {
        let swing =
            (0..10000).map(|k| (sample(&excite, k as f64 * 1e-3).0[i] - run.q_start[i]).abs()).fold(0.0, f64::max);
        assert!(swing > run.amplitude(i), "joint {i} moves {swing}, less than A = {}", run.amplitude(i));
    }
}

#[test]
fn default_runs_stay_in_the_band_on_panda() {
    check_default_runs(&panda());
}

#[test]
fn default_runs_stay_in_the_band_on_ur5() {
    check_default_runs(&ur5());
}

#[test]
fn default_run_of_continuous_and_degenerate_joints() {
    let l = |lower, upper| JointLimits { lower, upper, velocity: 1.0, effort: 1.0 };
    let run = DefaultRun::new(&[l(f64::NEG_INFINITY, f64::INFINITY), l(1.0, 2.0), l(0.5, 0.5), l(-2.0, -1.0)]).unwrap();
    // continuous: [−π, π], band ±0.9π, start 0, goal 0.5
    assert!((run.band_hi[0] - 0.9 * PI).abs() <= 1e-15 && run.q_start[0] == 0.0 && run.q_goal[0] == 0.5);
    // range [1, 2]: band [1.05, 1.95], 0 clamps to 1.05, room 0.9 upward
    let (sigma, room) = run.direction(1);
    assert!((run.q_start[1] - 1.05).abs() <= 1e-15 && sigma == 1.0 && (room - 0.9).abs() <= 1e-15);
    // range [−2, −1]: start at the top of the band, goal clamped to it, the sine swings downward
    assert_eq!(run.q_start[3], run.q_goal[3]);
    assert_eq!(run.direction(3).0, -1.0);
    // a zero range holds still
    assert_eq!(run.amplitude(2), 0.0);
    let sine = run.sine();
    assert_eq!(sample(&sine, 1.0).0[2], 0.5);
    assert!(DefaultRun::new(&[l(1.0, 0.0)]).is_err());
    assert!(DefaultRun::new(&[l(f64::NAN, 0.0)]).is_err());
}

// ---------------------------------------------------------------- task space

fn poses() -> (Isometry3<f64>, Isometry3<f64>) {
    let start =
        Isometry3::from_parts(Translation3::new(0.3, -0.1, 0.5), UnitQuaternion::from_euler_angles(0.3, -0.2, 1.0));
    // 2.9 rad about a tilted axis, composed so that the quaternion product has w < 0 (the long way)
    let rel = UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(Vector3::new(1.0, 2.0, -0.5)), 2.9);
    let goal = Isometry3::from_parts(Translation3::new(-0.2, 0.4, 0.8), start.rotation * rel);
    (start, goal)
}

#[test]
fn task_endpoints_exact_and_rest_to_rest() {
    let (start, goal) = poses();
    let traj = TaskTrajectory::quintic(&start, &goal, 2.0).unwrap();
    let s0 = traj.sample(0.0);
    let s1 = traj.sample(2.0);
    assert_eq!((s0.x, s0.rot), (start.translation.vector, start.rotation));
    assert_eq!((s1.x, s1.rot), (goal.translation.vector, goal.rotation));
    for s in [s0, s1, traj.sample(-1.0), traj.sample(3.0)] {
        assert_eq!((s.xd, s.xdd, s.w, s.wd), (Vector3::zeros(), Vector3::zeros(), Vector3::zeros(), Vector3::zeros()));
    }
    assert_eq!(traj.sample(5.0).rot, goal.rotation);
    // the rotation goes the short way: total angle 2.9 rad (the relative rotation's angle, ≤ π)
    let total: f64 = (0..1000)
        .map(|k| (traj.sample((k + 1) as f64 * 2e-3).rot * traj.sample(k as f64 * 2e-3).rot.inverse()).angle())
        .sum();
    assert!((total - 2.9).abs() <= 1e-9, "rotated {total} rad");
}

#[test]
fn task_angular_velocity_is_the_quaternion_finite_difference() {
    let (start, goal) = poses();
    let big_t = 1.5;
    let traj = TaskTrajectory::quintic(&start, &goal, big_t).unwrap();
    let h = 1e-5 * big_t;
    for k in 1..50 {
        let t = big_t * k as f64 / 50.0;
        let (s, sp, sm) = (traj.sample(t), traj.sample(t + h), traj.sample(t - h));
        // R(t+h) R(t−h)ᵀ = exp(2h ω^) + O(h³): the rotation vector over 2h is ω; tolerance as in the file doc
        let w_fd = (sp.rot * sm.rot.inverse()).scaled_axis() / (2.0 * h);
        let tol = 1e-6 / big_t;
        assert!((w_fd - s.w).norm() <= tol, "t = {t}: ω = {:?}, finite difference {:?}", s.w, w_fd);
        assert!(((sp.w - sm.w) / (2.0 * h) - s.wd).norm() <= tol / big_t);
        assert!(((sp.x - sm.x) / (2.0 * h) - s.xd).norm() <= tol);
        assert!(((sp.xd - sm.xd) / (2.0 * h) - s.xdd).norm() <= tol / big_t);
        // continuity where the evaluation switches from the start to the goal side (τ = 1/2)
        let (a, b) = (traj.sample(big_t / 2.0 - 1e-12), traj.sample(big_t / 2.0 + 1e-12));
        assert!(a.rot.angle_to(&b.rot) <= 1e-9 && (a.x - b.x).norm() <= 1e-9);
    }
    assert!(TaskTrajectory::quintic(&start, &goal, 0.0).is_err());
    let bad = Isometry3::from_parts(Translation3::new(f64::NAN, 0.0, 0.0), start.rotation);
    assert!(matches!(TaskTrajectory::quintic(&bad, &goal, 1.0), Err(Error::NotFinite { what: "start", index: 0, .. })));
    // a hold: φ is the rotation vector of R R⁻¹, zero up to rounding (1e-15)
    let still = TaskTrajectory::hold(&goal, 1.0).unwrap().sample(0.4);
    assert!(still.x == goal.translation.vector && still.w.norm() <= 1e-15);
}

// ---------------------------------------------------------------- serde and real-time

fn every_kind() -> Vec<JointTrajectory> {
    let run = DefaultRun::from_model(&ur5()).unwrap();
    vec![
        Quintic::new(&[0.0, 1.0], &[1.0, -1.0], 2.0).unwrap().into(),
        trapezoid(&[0.0, 1.0], &[2.0, 0.0], &[1.0, 1.0], &[2.0, 2.0]).into(),
        ViaPoints::new(&[0.0, 1.0, 3.0], &[vec![0.0, 0.0], vec![1.0, 0.5], vec![0.0, 1.0]]).unwrap().into(),
        Sine::new(&[0.0, 1.0], &[0.1, 0.2], 0.5, 4.0).unwrap().into(),
        Spline::from_csv_str("0,0,0\n1,1,0.5\n2,0,1\n", Some(2)).unwrap().into(),
        Hold::new(&[0.3, 0.4], 1.0).unwrap().into(),
        run.quintic(),
        run.excite(),
    ]
}

#[test]
fn serde_round_trip_keeps_the_trajectory_and_validates() {
    // serde_json's float parser may be off by one ulp (no `float_roundtrip` feature): the samples of the
    // round-tripped trajectory agree to 1e-14
    for traj in every_kind() {
        let json = serde_json::to_string(&traj).unwrap();
        let back: JointTrajectory = serde_json::from_str(&json).unwrap();
        assert_eq!((back.n(), back.duration()), (traj.n(), traj.duration()), "{json}");
        for k in 0..=20 {
            let t = traj.duration() * k as f64 / 20.0;
            let (a, b) = (sample(&traj, t), sample(&back, t));
            assert!(
                max_diff(&a.0, &b.0) <= 1e-14 && max_diff(&a.1, &b.1) <= 1e-14 && max_diff(&a.2, &b.2) <= 1e-14,
                "{json}"
            );
        }
    }
    let task = TaskTrajectory::quintic(&poses().0, &poses().1, 1.0).unwrap();
    let back: TaskTrajectory = serde_json::from_str(&serde_json::to_string(&task).unwrap()).unwrap();
    assert!(
        (back.sample(0.3).x - task.sample(0.3).x).norm() <= 1e-14
            && back.sample(0.3).rot.angle_to(&task.sample(0.3).rot) <= 1e-14
    );
    // the serialized form is the defining data, and deserializing runs the constructor's checks
    let json = r#"{"kind":"quintic","q0":[0.0],"q1":[1.0],"duration":2.0}"#;
    assert_eq!(
        serde_json::from_str::<JointTrajectory>(json).unwrap(),
        Quintic::new(&[0.0], &[1.0], 2.0).unwrap().into()
    );
    assert!(
        serde_json::from_str::<JointTrajectory>(r#"{"kind":"quintic","q0":[0.0],"q1":[1.0],"duration":-2.0}"#).is_err()
    );
    assert!(serde_json::from_str::<JointTrajectory>(
        r#"{"kind":"quintic","q0":[0.0],"q1":[1.0],"duration":2.0,"extra":1}"#
    )
    .is_err());
    assert!(serde_json::from_str::<JointTrajectory>(r#"{"kind":"spline","times":[0.0,0.0],"points":[[0.0],[1.0]]}"#)
        .is_err());
}

#[test]
fn sampling_does_not_allocate() {
    let kinds = every_kind();
    let task = TaskTrajectory::quintic(&poses().0, &poses().1, 1.0).unwrap();
    let (mut q, mut qd, mut qdd) = (vec![0.0; 6], vec![0.0; 6], vec![0.0; 6]);
    for traj in &kinds {
        let n = traj.n();
        let count = allocations(|| {
            for k in -2..=40 {
                traj.sample_into(k as f64 * 0.11, &mut q[..n], &mut qd[..n], &mut qdd[..n]);
            }
        });
        assert_eq!(count, 0, "{traj:?} allocates");
    }
    assert_eq!(allocations(|| task.sample(0.3)), 0);
    assert!(allocations(|| vec![1u8; 16]) >= 1, "the counter works");
}

/// `max_t |τ_req,i(t)|` per joint along `traj`, sampled every `dt` (`τ_req = RNEA(q, q̇, q̈) + armature q̈
/// + friction`, the torque the model needs to follow it exactly).
fn peak_required_torque(model: &Model, traj: &JointTrajectory, dt: f64) -> Vec<f64> {
    let n = model.nv();
    let mut ws = Workspace::new(model);
    let mut peak = vec![0.0f64; n];
    let steps = (traj.duration() / dt).ceil() as usize;
    for k in 0..=steps {
        let (q, qd, qdd) = sample(traj, (k as f64 * dt).min(traj.duration()));
        let tau = rnea(model, &mut ws, &q, &qd, &qdd).unwrap();
        for (i, j) in model.joints().iter().enumerate() {
            let t = tau[i] + j.drive().armature * qdd[i] + j.friction().torque(qd[i]);
            peak[i] = peak[i].max(t.abs());
        }
    }
    peak
}

/// The arm with effort limits `factor_i ×` the torque its unscaled default run needs on joint `i`, and
/// velocity limits likewise.
fn with_limits(model: &Model, effort_factor: &[f64], velocity_factor: &[f64], full: &JointTrajectory) -> Model {
    let peak = peak_required_torque(model, full, 1e-2);
    let mut edit = model.edit();
    for i in 0..model.nv() {
        let vpeak =
            (0..=1000).map(|k| sample(full, k as f64 * full.duration() / 1000.0).1[i].abs()).fold(0.0, f64::max);
        let l = edit.limits_mut(i);
        l.effort = effort_factor[i] * peak[i].max(1e-3);
        l.velocity = velocity_factor[i] * vpeak.max(1e-3);
    }
    edit.finish().unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// On random arms with random effort and velocity limits, the fitted sine and quintic: the torque the
    /// model needs, sampled every 1 ms (10× finer than the fit samples), stays within `μ τ_max` (0.2 %
    /// for what the finer sampling finds between the fit's samples) on every joint that can hold its start;
    /// the velocity within `μ v_max`; the scale is 1 when the limits allow the whole run, and when it is
    /// below 1 the limiting joint is at its bound (the fit is not needlessly small).
    #[test]
    fn fitted_default_runs_stay_within_effort_and_velocity_limits(
        specs in prop::collection::vec(common::joint_spec(), 1..=6),
        factors in prop::collection::vec((0.2f64..3.0, 0.3f64..3.0), 6),
        sine in any::<bool>(),
    ) {
        let arm = common::build_arm(&specs);
        let n = arm.nv();
        // joint limits for a band: ±2 rad (±0.5 m)
        let mut edit = arm.edit();
        for i in 0..n {
            let l = edit.limits_mut(i);
            (l.lower, l.upper) = (-2.0, 2.0);
        }
        let arm = edit.finish().unwrap();
        let run = DefaultRun::from_model(&arm).unwrap();
        let full = if sine { run.sine() } else { run.quintic() };
        let (ef, vf): (Vec<f64>, Vec<f64>) = factors[..n].iter().copied().unzip();
        let model = with_limits(&arm, &ef, &vf, &full);
        let fit = if sine { run.sine_within_limits(&model) } else { run.quintic_within_limits(&model) }.unwrap();
        prop_assert!(fit.scale >= 0.0 && fit.scale <= 1.0);
        let peak = peak_required_torque(&model, &fit.trajectory, 1e-3);
        let skipped: Vec<usize> = fit.unreachable.iter().map(|u| u.joint).collect();
        for i in 0..n {
            let l = model.joints()[i].limits();
            if !skipped.contains(&i) {
                prop_assert!(peak[i] <= LIMIT_MARGIN * l.effort * 1.002,
                    "joint {i}: {} N.m > {} × {}", peak[i], LIMIT_MARGIN, l.effort);
            }
            let vpeak = (0..=10_000)
                .map(|k| sample(&fit.trajectory, k as f64 * fit.trajectory.duration() / 10_000.0).1[i].abs())
                .fold(0.0, f64::max);
            prop_assert!(vpeak <= LIMIT_MARGIN * l.velocity * 1.002, "joint {i}: {vpeak} rad/s > {}", l.velocity);
        }
        match &fit.limiting {
            None => prop_assert_eq!(fit.scale, 1.0),
            Some((j, limit)) => {
                prop_assert!(fit.scale < 1.0);
                // at the chosen scale the limiting joint uses ≥ 99 % of its budget (bisection to 1e-4)
                let l = model.joints()[*j].limits();
                let used = match limit {
                    Limit::Effort { .. } => peak_required_torque(&model, &fit.trajectory, 1e-2)[*j] / (LIMIT_MARGIN * l.effort),
                    Limit::Velocity { .. } => (0..=1000)
                        .map(|k| sample(&fit.trajectory, k as f64 * 1e-2).1[*j].abs())
                        .fold(0.0, f64::max) / (LIMIT_MARGIN * l.velocity),
                };
                prop_assert!(used >= 0.99 || fit.scale < MIN_SCALE * 1.01, "joint {j} uses {used} of its budget at scale {}", fit.scale);
                prop_assert!(!fit.notes("--trajectory x", &model).is_empty());
            }
        }
    }
}

/// The note names the joint that limited the run, and a run within every limit is unchanged.
#[test]
fn fitted_run_names_the_limiting_joint() {
    let model = ur5();
    let run = DefaultRun::from_model(&model).unwrap();
    let fit = run.sine_within_limits(&model).unwrap();
    assert_eq!(fit.scale, 1.0, "the UR5 can do its sine: {fit:?}");
    assert_eq!(fit.trajectory, run.sine());
    assert!(fit.notes("--trajectory sine", &model).is_empty());
    // the wrist's effort limit cut to a tenth of what the sine needs there
    let peak = peak_required_torque(&model, &run.sine(), 1e-2);
    let mut edit = model.edit();
    edit.limits_mut(4).effort = 0.5 * peak[4];
    let weak = edit.finish().unwrap();
    let fit = run.sine_within_limits(&weak).unwrap();
    assert!(fit.scale < 1.0 && fit.scale > 0.0, "{}", fit.scale);
    let notes = fit.notes("--trajectory sine", &weak);
    let name = weak.joints()[4].name();
    assert!(notes.iter().any(|n| n.contains(name) && n.contains("effort limit")), "{notes:?}");
    assert!(notes[0].starts_with("--trajectory sine: motion scaled to "), "{notes:?}");
}
