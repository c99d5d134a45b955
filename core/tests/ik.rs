//! Inverse kinematics. One pose (Newton): FK(IK(x)) = x for reachable targets, joint limits respected,
//! quadratic convergence, the stall at a singular start. A path (second-order CLIK): FK of the joint
//! trajectory on a straight line within 1e-6 m / 1e-5 rad at every tick, `q̇` and `q̈` consistent with the
//! finite differences of `q`, `J q̇ = ẋ`, joint limits kept, smooth through what it cannot follow, the
//! first sample off the path named; no allocation per solve or per CLIK evaluation.

use nalgebra::{Isometry3, Translation3, Vector3};
use rand::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use rmc_core::control::task::{orientation_error, rotation_to_quaternion, TaskKind};
use rmc_core::control::{OrientationReference, TaskReference};
use rmc_core::ik::{
    frame_jacobian_dot, joint_trajectory, joint_trajectory_with_posture, Clik, IkConfig, IkSolver, JointTrajectory,
    PathConfig, Ticks,
};
use rmc_core::simulation::ReferenceSource;
use rmc_core::trajectory::{DefaultRun, TaskTrajectory};
use rmc_core::*;

mod common;
use common::{panda, planar, reference_of, ur5};

#[global_allocator]
static GLOBAL: rmc_test_support::Counting = rmc_test_support::Counting;
use rmc_test_support::allocations;

fn kinova() -> Model {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/data/urdf/kinova_j2s6s200.urdf");
    Model::from_urdf_file(std::path::Path::new(path), &LoadOptions::default()).unwrap()
}

/// A random configuration inside the limits (continuous joints: [−π, π]), `margin` of each range away
/// from the limits.
fn random_q(model: &Model, rng: &mut impl Rng, margin: f64) -> Vec<f64> {
    (0..model.nv())
        .map(|i| {
            let (lo, hi) = rmc_core::control::defaults::sampling_range(model, i);
            let r = hi - lo;
            rng.gen_range(lo + margin * r..=hi - margin * r)
        })
        .collect()
}

/// Tip position and orientation error of `q` against `target`.
fn residual(model: &Model, q: &[f64], target: &TaskReference) -> (f64, f64) {
    let mut ws = Workspace::new(model);
    forward_kinematics(model, &mut ws, q).unwrap();
    let x = ws.o_m_f[model.tip_frame()];
    let eo = target.orientation.map_or(0.0, |o| orientation_error(&x.rotation, &o.rotation).0.norm());
    ((x.translation - target.x).norm(), eo)
}

fn within_limits(model: &Model, q: &[f64]) -> bool {
    q.iter().zip(model.joints()).all(|(v, j)| *v >= j.limits().lower && *v <= j.limits().upper)
}

/// `J̇` against central differences of `J` along `q̇` (h = 1e-6: truncation O(h²) ≈ 1e-12, rounding
/// ≈ ε/h ≈ 1e-10, so 1e-7 absolute per entry is loose), and `J̇ q̇` against `frame_jacobian_dot_qd`
/// (the same quantity by another recursion: 1e-12).
#[test]
fn jacobian_dot_matches_finite_differences() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(5);
    for model in [panda(), ur5(), planar()] {
        let n = model.nv();
        let f = model.tip_frame();
        let mut ws = Workspace::new(&model);
        let mut jd = nalgebra::DMatrix::zeros(6, n);
        for _ in 0..10 {
            let q = random_q(&model, &mut rng, 0.0);
            let qd: Vec<f64> = (0..n).map(|_| rng.gen_range(-2.0..2.0)).collect();
            frame_jacobian_dot(&model, &mut ws, &q, &qd, f, &mut jd).unwrap();
            let h = 1e-6;
            let shifted = |s: f64, ws: &mut Workspace| {
                let qs: Vec<f64> = (0..n).map(|i| q[i] + s * qd[i]).collect();
                frame_jacobian(&model, ws, &qs, f).unwrap().clone()
            };
            let fd = (shifted(h, &mut ws) - shifted(-h, &mut ws)) / (2.0 * h);
            let err = (&fd - &jd).amax();
            assert!(err < 1e-7, "{}: |J̇ − FD| = {err}", model.name());
            let jdqd = &jd * nalgebra::DVector::from_column_slice(&qd);
            let reference = *frame_jacobian_dot_qd(&model, &mut ws, &q, &qd, f).unwrap();
            assert!((jdqd - reference).amax() < 1e-12 * (1.0 + reference.amax()), "{}", model.name());
        }
    }
}

/// FK(IK(x)) = x for 40 random reachable targets (FK of random q) per arm and task, starting 0.5 rad
/// (per joint, uniform) away from the configuration that made the target. Tolerance: the solver's own
/// 1e-6 m / 1e-6 rad, which a converged Newton iteration meets by construction; the check is that it
/// converges (and within the limits).
#[test]
fn fk_of_ik_recovers_random_targets() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(7);
    for (model, kind) in [
        (panda(), TaskKind::Position),
        (panda(), TaskKind::Pose),
        (ur5(), TaskKind::Position),
        (ur5(), TaskKind::Pose),
        (planar(), TaskKind::Position),
    ] {
        let mut solver = IkSolver::new(&model, IkConfig { kind, ..Default::default() }).unwrap();
        let mut iterations = 0;
        for k in 0..40 {
            let qt = random_q(&model, &mut rng, 0.05);
            let mut target = reference_of(&model, &qt, &vec![0.0; model.nv()], &vec![0.0; model.nv()]);
            if kind == TaskKind::Position {
                target.orientation = None;
            }
            let mut q: Vec<f64> = qt.iter().map(|v| v + rng.gen_range(-0.5..0.5)).collect();
            let r = solver.solve(&target, &mut q).unwrap();
            assert!(r.converged, "{} {kind:?} target {k}: {r:?}", model.name());
            let (ep, eo) = residual(&model, &q, &target);
            assert!(ep <= 1e-6 && eo <= 1e-6, "{} {kind:?} target {k}: {ep} m {eo} rad", model.name());
            assert!(within_limits(&model, &q), "{} {kind:?} target {k}: {q:?}", model.name());
            iterations += r.iterations;
        }
        eprintln!("{} {kind:?}: mean iterations {:.1}", model.name(), iterations as f64 / 40.0);
    }
}

/// Targets made by configurations at the joint limits, solved from the middle of the ranges: the result
/// respects every limit exactly (clamping/projection, not a tolerance) and still reaches the target.
#[test]
fn joint_limits_are_respected() {
    let model = panda();
    let n = model.nv();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(3);
    let mut solver = IkSolver::new(&model, IkConfig::default()).unwrap();
    let mid: Vec<f64> =
        (0..n).map(|i| 0.5 * (model.joints()[i].limits().lower + model.joints()[i].limits().upper)).collect();
    let mut at_limit = 0;
    for _ in 0..20 {
        // about a third of the joints at a limit
        let mut qt = random_q(&model, &mut rng, 0.05);
        for (qi, j) in qt.iter_mut().zip(model.joints()) {
            if rng.gen_bool(0.35) {
                let l = &j.limits();
                *qi = if rng.gen_bool(0.5) { l.lower } else { l.upper };
            }
        }
        let target = TaskReference { orientation: None, ..reference_of(&model, &qt, &vec![0.0; n], &vec![0.0; n]) };
        let mut q = mid.clone();
        let r = solver.solve(&target, &mut q).unwrap();
        assert!(within_limits(&model, &q), "{q:?}");
        assert!(r.converged, "{r:?}");
        at_limit +=
            q.iter().zip(model.joints()).filter(|(v, j)| **v == j.limits().lower || **v == j.limits().upper).count();
    }
    // the projection was exercised: some solutions end with a joint held at its limit
    eprintln!("joints ending at a limit: {at_limit}");
    assert!(at_limit > 0);
}

/// Newton on the pose converges quadratically from 0.05 rad away (per joint) on the UR5 and the Panda:
/// `r_{k+1} ≤ C r_k²` with `r = ‖x̃‖ + ‖e_O‖`, checked while `r_k > 1e-7` (below, rounding and the damping
/// floor `λ̄² = 1e-8` take over) with `C = 10` (`C` is about the curvature of FK over the smallest
/// singular value; measured at most 5). Linear convergence, as a wrong sign or frame of `e_O` against
/// the angular rows of `J` would give, fails this at once.
#[test]
fn newton_converges_quadratically() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(13);
    let mut worst: f64 = 0.0;
    for model in [ur5(), panda()] {
        let n = model.nv();
        for _ in 0..10 {
            let qt = random_q(&model, &mut rng, 0.1);
            let mut ws = Workspace::new(&model);
            let jac = frame_jacobian(&model, &mut ws, &qt, model.tip_frame()).unwrap();
            if jac.singular_values().min() < 0.1 {
                continue;
            }
            let target = reference_of(&model, &qt, &vec![0.0; n], &vec![0.0; n]);
            let q0: Vec<f64> = qt.iter().map(|v| v + rng.gen_range(-0.05..0.05)).collect();
            let mut residuals = vec![];
            for k in 0..6 {
                let mut solver = IkSolver::new(
                    &model,
                    IkConfig {
                        kind: TaskKind::Pose,
                        max_iterations: k,
                        tolerance: 1e-15,
                        orientation_tolerance: 1e-15,
                        ..Default::default()
                    },
                )
                .unwrap();
                let mut q = q0.clone();
                let r = solver.solve(&target, &mut q).unwrap();
                residuals.push(r.position + r.orientation);
            }
            for w in residuals.windows(2) {
                if w[0] > 1e-7 {
                    worst = worst.max(w[1] / (w[0] * w[0]));
                    assert!(w[1] <= 10.0 * w[0] * w[0], "{}: residuals {residuals:?}", model.name());
                }
            }
            assert!(residuals[5] < 1e-10, "{}: {residuals:?}", model.name());
        }
    }
    eprintln!("largest r_(k+1) / r_k²: {worst:.2}");
}

/// The tip pose of `q` as an isometry.
fn pose(model: &Model, q: &[f64]) -> Isometry3<f64> {
    let mut ws = Workspace::new(model);
    forward_kinematics(model, &mut ws, q).unwrap();
    let x = ws.o_m_f[model.tip_frame()];
    Isometry3::from_parts(Translation3::from(x.translation), rotation_to_quaternion(&x.rotation))
}

/// The straight-line quintic (slerp orientation) from the tip pose at `qa` to that at `qb` in 2 s.
fn line(model: &Model, qa: &[f64], qb: &[f64]) -> impl Fn(f64) -> TaskReference {
    let path = TaskTrajectory::quintic(&pose(model, qa), &pose(model, qb), 2.0).unwrap();
    move |t| {
        let s = path.sample(t);
        TaskReference {
            x: s.x,
            xd: s.xd,
            xdd: s.xdd,
            orientation: Some(OrientationReference {
                rotation: s.rot,
                angular_velocity: s.w,
                angular_acceleration: s.wd,
            }),
        }
    }
}

/// `(worst |Δq/Δt − q̇|, its Taylor bound, worst |Δq̇/Δt − q̈|, its bound)` over the interior samples,
/// central differences. The bounds are `Δt²/6 · max|q⃛|` and `Δt²/6 · max|q⁗|` (the leading error of a
/// central difference), with `q⃛`, `q⁗` estimated from the differences of the sampled `q̈`, doubled for
/// the estimate and the next Taylor term, plus 1e-9 for rounding (`ε |q| / Δt` ≈ 1e-12 here).
fn consistency(traj: &JointTrajectory) -> (f64, f64, f64, f64) {
    let (t, q, qd, qdd) = (traj.t(), traj.q(), traj.qd(), traj.qdd());
    let h = t[1] - t[0];
    let (mut fd1, mut fd2, mut jerk, mut snap): (f64, f64, f64, f64) = (0.0, 0.0, 0.0, 0.0);
    for k in 1..t.len() - 1 {
        for i in 0..q[k].len() {
            fd1 = fd1.max(((q[k + 1][i] - q[k - 1][i]) / (2.0 * h) - qd[k][i]).abs());
            fd2 = fd2.max(((qd[k + 1][i] - qd[k - 1][i]) / (2.0 * h) - qdd[k][i]).abs());
            jerk = jerk.max((qdd[k + 1][i] - qdd[k][i]).abs() / h);
            snap = snap.max((qdd[k + 1][i] - 2.0 * qdd[k][i] + qdd[k - 1][i]).abs() / (h * h));
        }
    }
    let bound = |d: f64| 2.0 * h * h / 6.0 * d + 1e-9;
    (fd1, bound(jerk), fd2, bound(snap))
}

/// Straight lines between well-conditioned poses (singular values of `J` above `ε` all along) on the
/// UR5, the Panda and the Kinova, through [`joint_trajectory`] at 1 kHz with its defaults (strict:
/// 1e-6 m, 1e-5 rad): FK of every sample lies on the path within 1e-6 m / 1e-5 rad, so within 1e-6 m of
/// the straight segment (measured ≤ 2e-13 m: the RK4 error of a 1 ms step, fed back with `ω = 10`);
/// `J q̇ = ẋ_d` (1e-6 relative: the task velocity error `ė` the CLIK leaves, measured ≤ 2e-8); `q̇`, `q̈`
/// agree with the central differences of `q`, `q̇` within their Taylor bound (see [`consistency`]; measured
/// at half of it, i.e. the leading Taylor term itself) and within the absolute tolerances 1e-5 rad/s and
/// 1e-3 rad/s² (measured ≤ 7e-7 and 2e-6); the interpolated reference hits the samples.
#[test]
fn straight_line_is_followed_at_every_tick() {
    let cases = [
        (ur5(), vec![0.3, -1.2, 1.4, -0.6, 0.9, 0.2], vec![0.3, 0.2, -0.3, 0.2, 0.2, 0.3]),
        (panda(), vec![0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8], vec![0.2, 0.2, -0.2, 0.3, 0.2, -0.2, 0.2]),
        (kinova(), vec![0.0, 2.0, 1.5, 0.0, 2.0, 0.0], vec![0.3, 0.3, 0.3, 0.3, 0.3, 0.3]),
    ];
    for (model, qa, step) in cases {
        let n = model.nv();
        let qb: Vec<f64> = qa.iter().zip(&step).map(|(a, s)| a + s).collect();
        let path = line(&model, &qa, &qb);
        let cfg = PathConfig { kind: TaskKind::Pose, ..Default::default() };
        let ticks = Ticks { t0: 0.0, dt: 1e-3, count: 2001 };
        let traj = joint_trajectory(&model, &cfg, &qa, ticks, &path).unwrap();
        assert_eq!(traj.t().len(), 2001);
        let (a, b) = (pose(&model, &qa).translation.vector, pose(&model, &qb).translation.vector);
        let (mut worst_line, mut worst_v): (f64, f64) = (0.0, 0.0);
        for k in 0..traj.t().len() {
            let target = path(traj.t()[k]);
            let (ep, eo) = residual(&model, &traj.q()[k], &target);
            assert!(ep <= 1e-6 && eo <= 1e-5, "{} sample {k}: {ep} m {eo} rad", model.name());
            let p = pose(&model, &traj.q()[k]).translation.vector;
            let s = ((p - a).dot(&(b - a)) / (b - a).norm_squared()).clamp(0.0, 1.0);
            worst_line = worst_line.max((p - (a + s * (b - a))).norm());
            let back = reference_of(&model, &traj.q()[k], &traj.qd()[k], &traj.qdd()[k]);
            let w = |r: &TaskReference| r.orientation.unwrap().angular_velocity;
            let v_err = (back.xd - target.xd).norm() + (w(&back) - w(&target)).norm();
            worst_v = worst_v.max(v_err / (target.xd.norm() + w(&target).norm()).max(1e-3));
        }
        assert!(worst_line <= 1e-6, "{}: {worst_line} m off the line", model.name());
        assert!(worst_v <= 1e-6, "{}: J q̇ − ẋ relative {worst_v}", model.name());
        let (fd1, b1, fd2, b2) = consistency(&traj);
        eprintln!(
            "{}: off the line {worst_line:.1e} m, |J q̇ − ẋ| {worst_v:.1e}, |Δq/Δt − q̇| {fd1:.1e} (bound {b1:.1e}), |Δq̇/Δt − q̈| {fd2:.1e} (bound {b2:.1e}), deviation {:?}",
            model.name(),
            traj.deviation()
        );
        assert!(fd1 <= b1 && fd1 < 1e-5, "{}: {fd1} > {b1}", model.name());
        assert!(fd2 <= b2 && fd2 < 1e-3, "{}: {fd2} > {b2}", model.name());
        // the interpolated reference hits the samples and stays on the chord between them
        let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        traj.sample(traj.t()[500], &mut q, &mut qd, &mut qdd);
        assert_eq!((&q, &qd), (&traj.q()[500], &traj.qd()[500]));
        traj.sample(0.5 * (traj.t()[500] + traj.t()[501]), &mut q, &mut qd, &mut qdd);
        let gap = (0..n).map(|i| (q[i] - 0.5 * (traj.q()[500][i] + traj.q()[501][i])).abs()).fold(0.0, f64::max);
        assert!(gap < 1e-6, "midpoint off the chord by {gap}");
    }
}

/// A circle (r = 10 cm, 2 s per lap, orientation held, moving at t = 0) on the Panda for three laps: the
/// trajectory starts with the matching `q̇₀ = J^# ẋ_d(0)`, every sample is on the circle within the strict
/// defaults, `q̇`, `q̈` are consistent (Taylor bounds), and the redundant arm's null space does not drift:
/// the configuration after lap 3 is within 1e-4 rad of that after lap 2 (a periodic orbit, the posture
/// spring toward `q_start`; measured 9e-11), whereas the minimum-norm motion (`ω_p = 0`) keeps moving along
/// the self-motion (measured 0.7 rad per lap).
#[test]
fn circle_on_the_redundant_arm_is_periodic() {
    let model = panda();
    let n = model.nv();
    let q_start = vec![0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8];
    let start = reference_of(&model, &q_start, &vec![0.0; n], &vec![0.0; n]);
    let (c, r, w) = (start.x - Vector3::new(0.1, 0.0, 0.0), 0.1, std::f64::consts::PI);
    let circle = |t: f64| {
        let (s, co) = (w * t).sin_cos();
        TaskReference {
            x: c + r * Vector3::new(co, s, 0.0),
            xd: r * w * Vector3::new(-s, co, 0.0),
            xdd: -r * w * w * Vector3::new(co, s, 0.0),
            orientation: Some(OrientationReference {
                angular_velocity: Vector3::zeros(),
                angular_acceleration: Vector3::zeros(),
                ..start.orientation.unwrap()
            }),
        }
    };
    let ticks = Ticks { t0: 0.0, dt: 1e-3, count: 6001 };
    let lap_drift = |traj: &JointTrajectory| {
        let (a, b) = (&traj.q()[4000], &traj.q()[6000]);
        (0..n).map(|i| (a[i] - b[i]).abs()).fold(0.0, f64::max)
    };
    let cfg = PathConfig { kind: TaskKind::Pose, ..Default::default() };
    let traj = joint_trajectory(&model, &cfg, &q_start, ticks, circle).unwrap();
    let d = traj.deviation();
    assert!(d.position <= 1e-6 && d.orientation <= 1e-5, "{d:?}");
    let (fd1, b1, fd2, b2) = consistency(&traj);
    let minimum_norm = PathConfig { posture_omega: 0.0, ..cfg };
    let free = joint_trajectory(&model, &minimum_norm, &q_start, ticks, circle).unwrap();
    let (drift, free_drift) = (lap_drift(&traj), lap_drift(&free));
    eprintln!(
        "circle: {d:?}; |Δq/Δt − q̇| {fd1:.1e} (bound {b1:.1e}), |Δq̇/Δt − q̈| {fd2:.1e} (bound {b2:.1e}); drift per lap {drift:.1e} rad (ω_p = 0: {free_drift:.1e})"
    );
    assert!(fd1 <= b1 && fd2 <= b2, "{fd1} {b1} {fd2} {b2}");
    assert!(drift < 1e-4 && free_drift > 10.0 * drift, "{drift} {free_drift}");
}

/// The UR5's default run starts at `q = 0`: wrist joints 4 and 6 aligned, `J` singular (smallest singular
/// value < 1e-12), and the straight line to the goal's tip pose leaves along the lost direction (its
/// twist has a component of 0.36 of its norm there). So no continuous joint path from `q_start` follows it:
/// Newton from `q_start` stalls at that component of the error (`Jᵀ e = 0`: measured 1.2e-6 rad at
/// t = 11 ms, the stall `rmc sim --ik` used to report), the strict trajectory stops at an early sample,
/// and the lenient one (with the joint quintic as the posture, as `rmc sim --ik` runs it) leaves the line
/// smoothly (joint accelerations < 50 rad/s², measured 9.6; limits kept; consistent within the Taylor
/// bounds) and is back on the path within 1e-6 m / 1e-5 rad at the end of the hold.
#[test]
fn singular_start_leaves_the_line_smoothly_and_returns() {
    let model = ur5();
    let n = model.nv();
    let run = DefaultRun::from_model(&model).unwrap();
    let path = line(&model, &run.q_start, &run.q_goal);
    let mut ws = Workspace::new(&model);
    let jac = frame_jacobian(&model, &mut ws, &run.q_start, model.tip_frame()).unwrap().clone();
    let svd = jac.svd(true, false);
    let (k_min, s_min) =
        svd.singular_values.iter().enumerate().fold((0, f64::INFINITY), |b, (k, s)| if *s < b.1 { (k, *s) } else { b });
    assert!(s_min < 1e-12, "{s_min}");
    let mid = path(1.0);
    let twist = nalgebra::DVector::from_iterator(
        6,
        mid.xd.iter().chain(mid.orientation.unwrap().angular_velocity.iter()).copied(),
    );
    let lost = svd.u.unwrap().column(k_min).dot(&twist).abs() / twist.norm();
    assert!(lost > 0.3, "component along the lost direction {lost}");
    // Newton stalls at the singularity
    let mut solver =
        IkSolver::new(&model, IkConfig { kind: TaskKind::Pose, max_iterations: 400, ..Default::default() }).unwrap();
    let mut q = run.q_start.clone();
    let r = solver.solve(&path(0.011), &mut q).unwrap();
    assert!(!r.converged && r.orientation > 1e-6, "{r:?}");
    // strict: an error at an early sample
    let ticks = Ticks { t0: 0.0, dt: 1e-3, count: 3001 };
    let strict = PathConfig { kind: TaskKind::Pose, ..Default::default() };
    match joint_trajectory(&model, &strict, &run.q_start, ticks, &path) {
        Err(Error::IkUnreachable { sample, t, .. }) => {
            assert!(sample > 0 && t < 0.2, "{sample} {t}")
        }
        other => panic!("expected IkUnreachable, got {other:?}"),
    }
    let lenient = PathConfig { max_deviation: f64::INFINITY, max_orientation_deviation: f64::INFINITY, ..strict };
    let quintic = run.quintic();
    let posture = |t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]| quintic.sample_into(t, q, qd, qdd);
    let traj = joint_trajectory_with_posture(&model, &lenient, &run.q_start, ticks, &path, &posture).unwrap();
    let d = *traj.deviation();
    eprintln!("UR5 default run: {d:?}");
    assert!(d.position > 1e-3 && d.limit == 0.0, "{d:?}");
    let amax = traj.qdd().iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(amax < 50.0, "max |q̈| {amax}");
    let (ep, eo) = residual(&model, traj.q().last().unwrap(), &path(3.0));
    assert!(ep < 1e-6 && eo < 1e-5, "end: {ep} m {eo} rad");
    let (fd1, b1, fd2, b2) = consistency(&traj);
    eprintln!("UR5: |Δq/Δt − q̇| {fd1:.1e} (bound {b1:.1e}), |Δq̇/Δt − q̈| {fd2:.1e} (bound {b2:.1e})");
    assert!(fd1 <= b1 && fd2 <= b2, "{fd1} {b1} {fd2} {b2}");
    assert_eq!(traj.q()[0], run.q_start);
    assert!(traj.qd()[0].iter().all(|v| *v == 0.0) && n == 6);
}

/// The Panda's default run: its straight line needs the elbow (joint 4, starting at the edge of its
/// band `upper − 5 %`) to open past the band, which no self-motion avoids (the null space near `q_start`
/// is joint 1 against joint 3). The trajectory keeps every joint inside `[lower + 5 %, upper − 5 %]`
/// (the default `limit_margin`) within `a_s / ω_L² = 5e-4` rad (a joint is faded out of the task while
/// `q̈_i` passes its bound by up to `a_s` = 0.2 rad/s², so it may go a little past: measured 5e-5 rad),
/// has no jump (largest step per tick below 5 mrad, measured 1 mrad), stays consistent (Taylor bounds),
/// and, with the joint quintic as the posture, is back on the path at the end of the 1 s hold within
/// 1e-5 m / 1e-4 rad (measured 1.1e-6 m, still converging at `ω = 10`; with `q_start` held as the posture
/// the self-motion ends on a branch where the goal pose needs the elbow past the band: 4.5 mm off).
#[test]
fn joint_limits_bound_the_trajectory_of_a_redundant_arm() {
    let model = panda();
    let run = DefaultRun::from_model(&model).unwrap();
    let path = line(&model, &run.q_start, &run.q_goal);
    let cfg = PathConfig {
        kind: TaskKind::Pose,
        max_deviation: f64::INFINITY,
        max_orientation_deviation: f64::INFINITY,
        ..Default::default()
    };
    let ticks = Ticks { t0: 0.0, dt: 1e-3, count: 3001 };
    let quintic = run.quintic();
    let posture = |t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]| quintic.sample_into(t, q, qd, qdd);
    let traj = joint_trajectory_with_posture(&model, &cfg, &run.q_start, ticks, &path, &posture).unwrap();
    let mut at_band = 0;
    for q in traj.q() {
        for (i, v) in q.iter().enumerate() {
            assert!(
                *v >= run.band_lo[i] - 5e-4 && *v <= run.band_hi[i] + 5e-4,
                "joint {i}: {v} outside [{}, {}]",
                run.band_lo[i],
                run.band_hi[i]
            );
            if (run.band_hi[i] - v).abs() < 1e-3 || (v - run.band_lo[i]).abs() < 1e-3 {
                at_band += 1;
            }
        }
    }
    assert!(at_band > 100, "the bound was exercised: {at_band} samples at the band edge");
    let step = traj.q().windows(2).flat_map(|w| w[0].iter().zip(&w[1]).map(|(a, b)| (a - b).abs())).fold(0.0, f64::max);
    assert!(step < 5e-3, "largest step per tick {step} rad");
    let (fd1, b1, fd2, b2) = consistency(&traj);
    eprintln!(
        "Panda default run: {:?}; step {step:.1e}; |Δq/Δt − q̇| {fd1:.1e} (bound {b1:.1e}), |Δq̇/Δt − q̈| {fd2:.1e} (bound {b2:.1e})",
        traj.deviation()
    );
    assert!(fd1 <= b1 && fd2 <= b2, "{fd1} {b1} {fd2} {b2}");
    let (ep, eo) = residual(&model, traj.q().last().unwrap(), &path(3.0));
    assert!(ep < 1e-5 && eo < 1e-4, "end: {ep} m {eo} rad");
}

/// A path leaving the workspace (the Panda's tip pushed away from the base at 0.5 m/s for 2 s) is an error
/// naming the first sample off it and its time; the trajectory up to the sample before is fine.
#[test]
fn unreachable_target_names_the_sample() {
    let model = panda();
    let n = model.nv();
    let q0 = vec![0.0, 0.0, 0.0, -1.5, 0.0, 1.5, 0.0];
    let start = reference_of(&model, &q0, &vec![0.0; n], &vec![0.0; n]);
    let push = move |t: f64| TaskReference {
        x: start.x + Vector3::new(0.5 * t, 0.0, 0.0),
        xd: Vector3::new(0.5, 0.0, 0.0),
        xdd: Vector3::zeros(),
        orientation: None,
    };
    let ticks = Ticks { t0: 0.0, dt: 1e-3, count: 2001 };
    let err = joint_trajectory(&model, &PathConfig::default(), &q0, ticks, push).unwrap_err();
    match err {
        Error::IkUnreachable { sample, t, position, .. } => {
            // the Panda reaches about 0.86 m from its shoulder: the tip leaves the workspace within 1 m
            assert!(sample > 0 && sample < 2001, "{sample}");
            assert_eq!(t, sample as f64 * 1e-3);
            assert!(position > 1e-6);
            let before = Ticks { count: sample, ..ticks };
            let ok = joint_trajectory(&model, &PathConfig::default(), &q0, before, push);
            assert!(ok.is_ok(), "{ok:?}");
            let msg = err.to_string();
            assert!(msg.contains(&format!("target {sample}")) && msg.contains(&format!("t = {t}")), "{msg}");
        }
        other => panic!("expected IkUnreachable, got {other:?}"),
    }
}

/// Settings out of range are errors naming the setting.
#[test]
fn bad_settings_are_named() {
    let model = ur5();
    let q = vec![0.1; 6];
    let hold = |_: f64| reference_of(&model, &q, &[0.0; 6], &[0.0; 6]);
    let ticks = Ticks { t0: 0.0, dt: 1e-3, count: 3 };
    for (cfg, ticks, name) in [
        (PathConfig { omega: 0.0, ..Default::default() }, ticks, "ik.omega"),
        (PathConfig { limit_margin: 0.5, ..Default::default() }, ticks, "ik.limit_margin"),
        (PathConfig { lambda_max: Some(f64::NAN), ..Default::default() }, ticks, "ik.lambda_max"),
        (PathConfig { max_deviation: 0.0, ..Default::default() }, ticks, "ik.max_deviation"),
        (PathConfig::default(), Ticks { dt: 0.0, ..ticks }, "ik.dt"),
    ] {
        match joint_trajectory(&model, &cfg, &q, ticks, hold) {
            Err(Error::InvalidParameter { name: got, .. }) => assert_eq!(got, name),
            other => panic!("{name}: expected InvalidParameter, got {other:?}"),
        }
    }
}

/// One IK solve and one CLIK evaluation allocate nothing (after construction).
#[test]
fn solve_and_clik_do_not_allocate() {
    let model = ur5();
    let n = model.nv();
    let mut solver = IkSolver::new(&model, IkConfig { kind: TaskKind::Pose, ..Default::default() }).unwrap();
    let qt = vec![0.3, -1.2, 1.4, -0.6, 0.9, 0.2];
    let target = reference_of(&model, &qt, &[0.1; 6], &[0.2; 6]);
    let mut q: Vec<f64> = qt.iter().map(|v| v + 0.3).collect();
    let a = allocations(|| solver.solve(&target, &mut q).map(|r| assert!(r.converged, "{r:?}")));
    let cfg = PathConfig { kind: TaskKind::Pose, ..Default::default() };
    let mut clik = Clik::new(&model, &cfg, &qt).unwrap();
    let (qd, mut qdd) = (vec![0.1; n], vec![0.0; n]);
    // at a limit too: the saturation pass
    let mut q_edge = qt.clone();
    q_edge[2] = model.joints()[2].limits().upper - 0.05 * 2.0 * std::f64::consts::PI;
    let b = allocations(|| {
        clik.acceleration(&target, &qt, &qd, &mut qdd).unwrap();
        clik.acceleration(&target, &q_edge, &qd, &mut qdd).unwrap();
        clik.velocity(&target, &qt, &mut qdd)
    });
    assert_eq!((a, b), (0, 0));
    assert!(allocations(|| vec![0u8; 8]) > 0);
}
