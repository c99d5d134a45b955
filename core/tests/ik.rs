//! Inverse kinematics: FK(IK(x)) = x for reachable targets, joint limits respected, rate consistency
//! `J q̇ = ẋ`, `J q̈ + J̇ q̇ = ẍ`, trajectories, unreachable targets named, and no allocation in a solve.

use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use rmc_core::control::task::{orientation_error, task_reference_from_joints, TaskKind};
use rmc_core::control::TaskReference;
use rmc_core::ik::{
    frame_jacobian_dot, joint_trajectory, joint_trajectory_fn, IkConfig, IkSolver, TaskSample,
};
use rmc_core::simulation::ReferenceSource;
use rmc_core::*;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCS.with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCS.with(|c| c.set(c.get() + 1));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations<R>(f: impl FnOnce() -> R) -> usize {
    let before = ALLOCS.with(|c| c.get());
    std::hint::black_box(f());
    ALLOCS.with(|c| c.get()) - before
}

fn panda() -> Model {
    Model::from_urdf_str(
        robots::PANDA_URDF,
        &LoadOptions::default()
            .lock("panda_finger_joint1", 0.0)
            .lock("panda_finger_joint2", 0.0),
    )
    .unwrap()
}

fn ur5() -> Model {
    Model::from_urdf_str(robots::UR5_URDF, &LoadOptions::default()).unwrap()
}

/// The planar arm with its tool frame as the tip: a 3 × 2 position task.
fn planar() -> Model {
    Model::from_urdf_str(
        robots::PLANAR2_URDF,
        &LoadOptions {
            tip: Some("tool".into()),
            ..Default::default()
        },
    )
    .unwrap()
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

fn reference_of(model: &Model, q: &[f64], qd: &[f64], qdd: &[f64]) -> TaskReference {
    let mut ws = Workspace::new(model);
    let mut r = TaskReference {
        x: Vector3::zeros(),
        xd: Vector3::zeros(),
        xdd: Vector3::zeros(),
        orientation: None,
    };
    task_reference_from_joints(model, &mut ws, model.tip_frame(), q, qd, qdd, &mut r).unwrap();
    r
}

/// Tip position and orientation error of `q` against `target`.
fn residual(model: &Model, q: &[f64], target: &TaskReference) -> (f64, f64) {
    let mut ws = Workspace::new(model);
    forward_kinematics(model, &mut ws, q).unwrap();
    let x = ws.o_m_f[model.tip_frame()];
    let eo = target.orientation.map_or(0.0, |o| {
        orientation_error(&x.rotation, &o.rotation).0.norm()
    });
    ((x.translation - target.x).norm(), eo)
}

fn within_limits(model: &Model, q: &[f64]) -> bool {
    q.iter()
        .zip(&model.joints)
        .all(|(v, j)| *v >= j.limits.lower && *v <= j.limits.upper)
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
            assert!(err < 1e-7, "{}: |J̇ − FD| = {err}", model.name);
            let jdqd = &jd * nalgebra::DVector::from_column_slice(&qd);
            let reference = *frame_jacobian_dot_qd(&model, &mut ws, &q, &qd, f).unwrap();
            assert!(
                (jdqd - reference).amax() < 1e-12 * (1.0 + reference.amax()),
                "{}",
                model.name
            );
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
        let mut solver = IkSolver::new(
            &model,
            IkConfig {
                kind,
                ..Default::default()
            },
        )
        .unwrap();
        let mut iterations = 0;
        for k in 0..40 {
            let qt = random_q(&model, &mut rng, 0.05);
            let mut target =
                reference_of(&model, &qt, &vec![0.0; model.nv()], &vec![0.0; model.nv()]);
            if kind == TaskKind::Position {
                target.orientation = None;
            }
            let mut q: Vec<f64> = qt.iter().map(|v| v + rng.gen_range(-0.5..0.5)).collect();
            let r = solver.solve(&target, &mut q).unwrap();
            assert!(r.converged, "{} {kind:?} target {k}: {r:?}", model.name);
            let (ep, eo) = residual(&model, &q, &target);
            assert!(
                ep <= 1e-6 && eo <= 1e-6,
                "{} {kind:?} target {k}: {ep} m {eo} rad",
                model.name
            );
            assert!(
                within_limits(&model, &q),
                "{} {kind:?} target {k}: {q:?}",
                model.name
            );
            iterations += r.iterations;
        }
        eprintln!(
            "{} {kind:?}: mean iterations {:.1}",
            model.name,
            iterations as f64 / 40.0
        );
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
    let mid: Vec<f64> = (0..n)
        .map(|i| 0.5 * (model.joints[i].limits.lower + model.joints[i].limits.upper))
        .collect();
    let mut at_limit = 0;
    for _ in 0..20 {
        // about a third of the joints at a limit
        let mut qt = random_q(&model, &mut rng, 0.05);
        for (qi, j) in qt.iter_mut().zip(&model.joints) {
            if rng.gen_bool(0.35) {
                let l = &j.limits;
                *qi = if rng.gen_bool(0.5) { l.lower } else { l.upper };
            }
        }
        let target = TaskReference {
            orientation: None,
            ..reference_of(&model, &qt, &vec![0.0; n], &vec![0.0; n])
        };
        let mut q = mid.clone();
        let r = solver.solve(&target, &mut q).unwrap();
        assert!(within_limits(&model, &q), "{q:?}");
        assert!(r.converged, "{r:?}");
        at_limit += q
            .iter()
            .zip(&model.joints)
            .filter(|(v, j)| **v == j.limits.lower || **v == j.limits.upper)
            .count();
    }
    // the projection was exercised: some solutions end with a joint held at its limit
    eprintln!("joints ending at a limit: {at_limit}");
    assert!(at_limit > 0);
}

/// `q̇ = J^# ẋ` and `q̈ = J^# (ẍ − J̇ q̇)` reproduce `ẋ` and `ẍ` exactly away from singularities (no damping
/// there): relative error ≤ 1e-9 (a few Cholesky solves of a well-conditioned 3 × 3 or 6 × 6 system).
#[test]
fn rates_reproduce_task_velocity_and_acceleration() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(11);
    for (model, kind) in [
        (panda(), TaskKind::Position),
        (panda(), TaskKind::Pose),
        (ur5(), TaskKind::Pose),
        (planar(), TaskKind::Position),
    ] {
        let n = model.nv();
        let mut solver = IkSolver::new(
            &model,
            IkConfig {
                kind,
                ..Default::default()
            },
        )
        .unwrap();
        let mut checked = 0;
        for _ in 0..30 {
            let q = random_q(&model, &mut rng, 0.05);
            let qd0: Vec<f64> = (0..n).map(|_| rng.gen_range(-1.0..1.0)).collect();
            let qdd0: Vec<f64> = (0..n).map(|_| rng.gen_range(-1.0..1.0)).collect();
            let target = reference_of(&model, &q, &qd0, &qdd0);
            let (mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n]);
            solver.rates(&target, &q, &mut qd, &mut qdd).unwrap();
            let back = reference_of(&model, &q, &qd, &qdd);
            let o = |r: &TaskReference| r.orientation.unwrap();
            let (v, vb) = (target.xd, back.xd);
            let (a, ab) = (target.xdd, back.xdd);
            let mut err =
                ((v - vb).norm() / v.norm().max(1e-3)).max((a - ab).norm() / a.norm().max(1e-3));
            if kind == TaskKind::Pose {
                err = err.max(
                    (o(&target).angular_velocity - o(&back).angular_velocity).norm()
                        / o(&target).angular_velocity.norm().max(1e-3),
                );
                err = err.max(
                    (o(&target).angular_acceleration - o(&back).angular_acceleration).norm()
                        / o(&target).angular_acceleration.norm().max(1e-3),
                );
            }
            // skip configurations near a singularity, where the damping may be active
            let mut ws = Workspace::new(&model);
            let jac = frame_jacobian(&model, &mut ws, &q, model.tip_frame()).unwrap();
            let jt = jac.rows(0, kind.rows()).into_owned();
            if jt.singular_values().min() < 0.05 {
                continue;
            }
            assert!(err < 1e-9, "{} {kind:?}: relative error {err}", model.name);
            checked += 1;
        }
        assert!(
            checked >= 15,
            "{} {kind:?}: only {checked} well-conditioned samples",
            model.name
        );
    }
}

/// A task-space circle (r = 10 cm, 2 s, orientation held) through IK on the Panda at 1 kHz (Newton tolerance
/// 1e-10 here, so that what is measured is the consistency of the rates, not the stopping rule): every
/// sample is reached, `J q̇ = ẋ` (1e-9 relative), and positions, velocities and accelerations are
/// consistent: the central differences of `q` and `q̇` match `q̇` and `q̈` within 1e-5 rad/s and 1e-4 rad/s²
/// (their O(Δt²) error, `q⃛ Δt²/6` ≈ 1e-6 here; measured 2.0e-6 and 1.3e-5; with the minimum-norm `q̈`
/// alone, without `N J̇ᵀ y`, the positions drift along the null space: 6.4e-5 rad/s). The interpolated
/// reference reproduces the samples at the sample times.
#[test]
fn task_trajectory_to_joint_trajectory() {
    let model = panda();
    let n = model.nv();
    let q_start = vec![0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8];
    let start = reference_of(&model, &q_start, &vec![0.0; n], &vec![0.0; n]);
    let (c, r, w) = (
        start.x - Vector3::new(0.1, 0.0, 0.0),
        0.1,
        std::f64::consts::PI,
    );
    let circle = |t: f64| {
        let (s, co) = (w * t).sin_cos();
        TaskReference {
            x: c + r * Vector3::new(co, s, 0.0),
            xd: r * w * Vector3::new(-s, co, 0.0),
            xdd: -r * w * w * Vector3::new(co, s, 0.0),
            orientation: Some(rmc_core::control::OrientationReference {
                angular_velocity: Vector3::zeros(),
                angular_acceleration: Vector3::zeros(),
                ..start.orientation.unwrap()
            }),
        }
    };
    let dt = 1e-3;
    let cfg = IkConfig {
        kind: TaskKind::Pose,
        tolerance: 1e-10,
        orientation_tolerance: 1e-10,
        ..Default::default()
    };
    let traj = joint_trajectory_fn(&model, cfg, &q_start, 0.0, dt, 2001, circle).unwrap();
    assert_eq!(traj.t().len(), 2001);
    let (mut worst_fd, mut worst_fdd): (f64, f64) = (0.0, 0.0);
    for k in 0..traj.t().len() {
        let target = circle(traj.t()[k]);
        let (ep, eo) = residual(&model, &traj.q()[k], &target);
        assert!(ep <= 1e-6 && eo <= 1e-6, "sample {k}: {ep} m {eo} rad");
        let back = reference_of(&model, &traj.q()[k], &traj.qd()[k], &traj.qdd()[k]);
        assert!(
            (back.xd - target.xd).norm() <= 1e-9 * target.xd.norm().max(1e-3),
            "sample {k}: J q̇ = {:?}, ẋ = {:?}",
            back.xd,
            target.xd
        );
        if k > 0 && k + 1 < traj.t().len() {
            for i in 0..n {
                let fd = (traj.q()[k + 1][i] - traj.q()[k - 1][i]) / (2.0 * dt);
                worst_fd = worst_fd.max((fd - traj.qd()[k][i]).abs());
                let fdd = (traj.qd()[k + 1][i] - traj.qd()[k - 1][i]) / (2.0 * dt);
                worst_fdd = worst_fdd.max((fdd - traj.qdd()[k][i]).abs());
            }
        }
    }
    eprintln!("worst |Δq/Δt − q̇| = {worst_fd:.3e} rad/s, |Δq̇/Δt − q̈| = {worst_fdd:.3e} rad/s²");
    assert!(
        worst_fd < 1e-5 && worst_fdd < 1e-4,
        "{worst_fd} {worst_fdd}"
    );
    // the interpolation hits the samples and is continuous between them
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    traj.sample(traj.t()[500], &mut q, &mut qd, &mut qdd);
    assert_eq!((&q, &qd), (&traj.q()[500], &traj.qd()[500]));
    traj.sample(
        0.5 * (traj.t()[500] + traj.t()[501]),
        &mut q,
        &mut qd,
        &mut qdd,
    );
    let gap = (0..n)
        .map(|i| (q[i] - 0.5 * (traj.q()[500][i] + traj.q()[501][i])).abs())
        .fold(0.0, f64::max);
    assert!(gap < 1e-6, "midpoint off the chord by {gap}");
}

/// A target path leaving the workspace (the Panda's tip pushed 2 m away from the base) is an error naming
/// the first sample it could not reach and its time; the samples before it were reachable.
#[test]
fn unreachable_target_names_the_sample() {
    let model = panda();
    let n = model.nv();
    let q0 = vec![0.0, 0.0, 0.0, -1.5, 0.0, 1.5, 0.0];
    let start = reference_of(&model, &q0, &vec![0.0; n], &vec![0.0; n]);
    let samples: Vec<TaskSample> = (0..40)
        .map(|k| {
            let t = k as f64 * 0.05;
            let x = start.x + Vector3::new(0.05 * k as f64, 0.0, 0.0);
            TaskSample {
                t,
                reference: TaskReference {
                    x,
                    xd: Vector3::zeros(),
                    xdd: Vector3::zeros(),
                    orientation: None,
                },
            }
        })
        .collect();
    let err = joint_trajectory(&model, IkConfig::default(), &q0, &samples).unwrap_err();
    match err {
        Error::IkUnreachable {
            sample,
            t,
            position,
            ..
        } => {
            // the Panda reaches about 0.86 m from its shoulder: the tip leaves the workspace within these 2 m
            assert!(sample > 0 && sample < 40, "{sample}");
            assert_eq!(t, samples[sample].t);
            assert!(position > 1e-6);
            // the sample before was reachable from its predecessor
            let ok = joint_trajectory(&model, IkConfig::default(), &q0, &samples[..sample]);
            assert!(ok.is_ok(), "{ok:?}");
            let msg = Error::IkUnreachable {
                sample,
                t,
                position,
                orientation: 0.0,
            }
            .to_string();
            assert!(
                msg.contains(&format!("target {sample}")) && msg.contains(&format!("t = {t}")),
                "{msg}"
            );
        }
        other => panic!("expected IkUnreachable, got {other:?}"),
    }
}

/// One IK solve and one rates evaluation allocate nothing (after construction).
#[test]
fn solve_does_not_allocate() {
    let model = ur5();
    let n = model.nv();
    let mut solver = IkSolver::new(
        &model,
        IkConfig {
            kind: TaskKind::Pose,
            ..Default::default()
        },
    )
    .unwrap();
    let qt = vec![0.3, -1.2, 1.4, -0.6, 0.9, 0.2];
    let target = reference_of(&model, &qt, &[0.1; 6], &[0.2; 6]);
    let mut q: Vec<f64> = qt.iter().map(|v| v + 0.3).collect();
    let (mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n]);
    let a = allocations(|| {
        solver
            .solve(&target, &mut q)
            .map(|r| assert!(r.converged, "{r:?}"))
    });
    let b = allocations(|| solver.rates(&target, &q, &mut qd, &mut qdd));
    assert_eq!((a, b), (0, 0));
    assert!(allocations(|| vec![0u8; 8]) > 0);
}
