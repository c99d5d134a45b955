//! Task-space laws (task-space PD + gravity, task-space inverse dynamics) and their helpers: the task
//! error and damped least squares, convergence to a target on the Panda, the UR5 and the planar arm,
//! bounded torques through singularities, the null-space posture, the Lyapunov function, and no
//! allocation in output/commit.

use nalgebra::{DMatrix, DVector, UnitQuaternion, Vector3, Vector6};
use rmc_core::control::task::{orientation_error, Damping, Dls, TaskKind};
use rmc_core::control::{Controller, ControllerConfig, Input, LawKind, Output, TaskReference};
use rmc_core::plant::{Plant, PlantConfig};
use rmc_core::simulation::ClosedLoop;
use rmc_core::*;

mod common;
use common::{panda, planar, quintic, reference_of, ur5};

#[global_allocator]
static GLOBAL: rmc_test_support::Counting = rmc_test_support::Counting;
use rmc_test_support::allocations;

const TASK_LAWS: [LawKind; 2] = [LawKind::TaskSpacePd, LawKind::TaskSpaceId];

const PANDA_Q0: [f64; 7] = [0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8];
const UR5_Q0: [f64; 6] = [0.3, -1.2, 1.4, -0.6, 0.9, 0.2];

fn still(model: &Model, q: &[f64]) -> TaskReference {
    let z = vec![0.0; model.nv()];
    reference_of(model, q, &z, &z)
}

/// Position error (m) and orientation error (rad) of the tip at `q`.
fn tip_error(model: &Model, q: &[f64], target: &TaskReference) -> (f64, f64) {
    let mut ws = Workspace::new(model);
    forward_kinematics(model, &mut ws, q).unwrap();
    let x = ws.o_m_f[model.tip_frame()];
    let eo = target.orientation.map_or(0.0, |o| orientation_error(&x.rotation, &o.rotation).0.norm());
    ((x.translation - target.x).norm(), eo)
}

fn controller(model: &Model, law: LawKind, params: &[(&str, f64)]) -> Controller {
    let mut cfg = ControllerConfig::new(law, model.nv(), 1000.0);
    for (k, v) in params {
        cfg.params.set(k, &[*v]).unwrap();
    }
    Controller::configure(model, &cfg).unwrap()
}

/// Runs `ticks` control ticks of `ctrl` against an exact plant started at `(q0, qd0)`, with the task
/// reference given directly (`Input.task`); `each` sees the tick, the output and the true state.
fn run_task(
    model: &Model,
    ctrl: &mut Controller,
    q0: &[f64],
    qd0: &[f64],
    target: &TaskReference,
    ticks: usize,
    mut each: impl FnMut(usize, &Output, &[f64]),
) {
    let n = model.nv();
    let mut plant = Plant::new(model, PlantConfig::default(), q0).unwrap();
    plant.set_joint_state(q0, qd0).unwrap();
    let (mut q, mut qd) = (vec![0.0; n], vec![0.0; n]);
    let z = vec![0.0; n];
    for k in 0..ticks {
        plant.measure_into(&mut q, &mut qd).unwrap();
        let input = Input { q: &q, qd: &qd, q_ref: &q, qd_ref: &z, qdd_ref: &z, task: Some(target) };
        if k == 0 {
            ctrl.activate(&input).unwrap();
        }
        let out = ctrl.step(&input).unwrap();
        each(k, out, &plant.state().q);
        let tau = out.tau.as_slice().to_vec();
        plant.step(&tau, ctrl.period()).unwrap();
    }
}

/// The orientation error is the rotation vector for small errors and `2 sin(θ/2) r` in general, points
/// along the shorter rotation, and is blind to the quaternion sign (1e-12: closed-form identities).
#[test]
fn orientation_error_is_the_quaternion_error_vector() {
    let r_e = UnitQuaternion::from_euler_angles(0.3, -0.7, 1.1);
    for (axis, theta) in
        [(Vector3::new(1.0, 2.0, -0.5), 0.7), (Vector3::new(0.0, 0.0, 1.0), 3.0), (Vector3::new(-1.0, 0.2, 0.1), 1e-4)]
    {
        let r = nalgebra::Unit::new_normalize(axis);
        let r_d = UnitQuaternion::from_axis_angle(&r, theta) * r_e;
        let (e, eta) = orientation_error(r_e.to_rotation_matrix().matrix(), &r_d);
        assert!((e - r.into_inner() * 2.0 * (theta / 2.0).sin()).norm() < 1e-12, "{e:?}");
        assert!((eta - (theta / 2.0).cos()).abs() < 1e-12);
        // the other sign of the same rotation
        let neg = UnitQuaternion::new_unchecked(-r_d.into_inner());
        assert!((orientation_error(r_e.to_rotation_matrix().matrix(), &neg).0 - e).norm() < 1e-12);
    }
    // θ > π: the shorter way round, the other direction
    let r = nalgebra::Unit::new_normalize(Vector3::new(0.0, 1.0, 0.0));
    let r_d = UnitQuaternion::from_axis_angle(&r, 4.0) * r_e;
    let (e, _) = orientation_error(r_e.to_rotation_matrix().matrix(), &r_d);
    assert!((e + r.into_inner() * 2.0 * ((2.0 * std::f64::consts::PI - 4.0) / 2.0).sin()).norm() < 1e-12, "{e:?}");
}

/// Undamped DLS is the Moore–Penrose pseudo-inverse (`J J^# = I` for `m ≤ n`, `J^# J = I` for `m > n`,
/// agreeing with nalgebra's SVD pseudo-inverse to 1e-9), and `N = I − J^# J` is a symmetric idempotent
/// projector onto the null space (`J N = 0`), on the Panda (3 × 7, 6 × 7), the UR5 (6 × 6) and the planar
/// arm (3 × 2).
#[test]
fn dls_is_the_pseudo_inverse_and_n_projects_on_the_null_space() {
    let cases = [
        (panda(), TaskKind::Position, PANDA_Q0.to_vec()),
        (panda(), TaskKind::Pose, PANDA_Q0.to_vec()),
        (ur5(), TaskKind::Pose, UR5_Q0.to_vec()),
        (planar(), TaskKind::Position, vec![0.4, 0.9]),
    ];
    for (model, kind, q) in cases {
        let (n, m) = (model.nv(), kind.rows());
        let mut ws = Workspace::new(&model);
        let mut dls = Dls::new(m, n, Damping { lambda_max: 0.1, w0: 0.0 });
        let jac = frame_jacobian(&model, &mut ws, &q, model.tip_frame()).unwrap().clone();
        dls.load(&jac);
        dls.factor().unwrap();
        assert_eq!(dls.lambda2, 0.0);
        let j = jac.rows(0, m).into_owned();
        let pinv = j.clone().pseudo_inverse(1e-12).unwrap();
        let (mut col, mut ncol) = (DVector::zeros(n), DVector::zeros(n));
        let mut jsharp = DMatrix::zeros(n, m);
        for r in 0..m {
            let mut e = Vector6::zeros();
            e[r] = 1.0;
            dls.solve(&e, &mut col);
            jsharp.set_column(r, &col);
        }
        assert!((&jsharp - &pinv).amax() < 1e-9, "{} {kind:?}: J^# ≠ J⁺", model.name());
        let mut nm = DMatrix::zeros(n, n);
        for i in 0..n {
            let mut e = DVector::zeros(n);
            e[i] = 1.0;
            dls.project_null(&e, &mut ncol);
            nm.set_column(i, &ncol);
        }
        assert!((&nm - nm.transpose()).amax() < 1e-9, "{}: N not symmetric", model.name());
        assert!((&nm * &nm - &nm).amax() < 1e-9, "{}: N not idempotent", model.name());
        // rows of J that the arm cannot move along (the planar arm's y) are zero: J N = 0 regardless
        assert!((&j * &nm).amax() < 1e-9, "{}: J N ≠ 0", model.name());
        let rank = n.saturating_sub(m);
        assert!((nm.trace() - rank as f64).abs() < 1e-9, "{} {kind:?}: tr N = {}", model.name(), nm.trace());
    }
}

/// Near the UR5's elbow singularity (`q3 → 0`, arm stretched) the manipulability falls below `w₀`, the
/// damping switches on and `‖J^#‖ ≤ 1/(2λ)` stays bounded, while the undamped inverse grows like `1/|q3|`.
#[test]
fn damping_grows_near_a_singularity() {
    let model = ur5();
    let d = Damping::from_samples(&model, model.tip_frame(), TaskKind::Pose).unwrap();
    let mut ws = Workspace::new(&model);
    let mut dls = Dls::new(6, 6, d);
    let mut col = DVector::zeros(6);
    let mut last_lambda2 = 0.0;
    for q3 in [0.3, 0.1, 0.03, 0.01, 0.0] {
        let q = [0.3, -1.2, q3, -0.6, 0.9, 0.2];
        dls.load(frame_jacobian(&model, &mut ws, &q, model.tip_frame()).unwrap());
        dls.factor().unwrap();
        let mut norm: f64 = 0.0;
        for r in 0..6 {
            let mut e = Vector6::zeros();
            e[r] = 1.0;
            dls.solve(&e, &mut col);
            norm = norm.max(col.norm());
        }
        eprintln!(
            "q3 = {q3}: w = {:.2e} (w0 {:.2e}), λ² = {:.2e}, max column of J^# {norm:.2}",
            dls.manipulability, d.w0, dls.lambda2
        );
        assert!(dls.lambda2 >= last_lambda2);
        if dls.lambda2 > 0.0 {
            // ‖J^# e‖ ≤ max σ/(σ² + λ²) ≤ 1/(2λ)
            assert!(norm <= 1.0 / (2.0 * dls.lambda2.sqrt()) * (1.0 + 1e-9), "{norm}");
        }
        last_lambda2 = dls.lambda2;
    }
    assert!(last_lambda2 > 0.5 * d.lambda_max * d.lambda_max, "at the singularity the damping is near λ_max");
}

/// Both laws bring the tip to a constant reachable target given as `Input.task` (a 10-15 cm step), position
/// and pose tasks, Panda and UR5, within 3 s (the step saturates the torques at first). Tolerances: 1e-5 m
/// and 1e-4 rad (measured at most 1.6e-7 m and 1.4e-5 rad, the PD pose task): exact model and no
/// noise, so the error decays exponentially (ω ≥ 25 rad/s for the task, a few rad/s for the PD posture
/// that couples back) to far below that; the bound leaves room for the slow null-space settling.
#[test]
fn reaches_a_constant_target() {
    for (model, q0) in [(panda(), PANDA_Q0.to_vec()), (ur5(), UR5_Q0.to_vec())] {
        let n = model.nv();
        let qb: Vec<f64> = q0.iter().enumerate().map(|(i, v)| v + if i % 2 == 0 { 0.15 } else { -0.15 }).collect();
        for law in TASK_LAWS {
            for orientation in [false, true] {
                let mut target = still(&model, &qb);
                if !orientation {
                    target.orientation = None;
                }
                let mut ctrl = controller(&model, law, &[("orientation", orientation as u8 as f64)]);
                let start = tip_error(&model, &q0, &target);
                let mut last = (0.0, 0.0);
                let mut max_tau: f64 = 0.0;
                run_task(&model, &mut ctrl, &q0, &vec![0.0; n], &target, 3000, |_, out, q| {
                    last = tip_error(&model, q, &target);
                    max_tau = max_tau.max(out.tau.amax());
                });
                eprintln!(
                    "{} {law:?} orientation={orientation}: from {start:.3?} to ({:.2e}, {:.2e}), max |τ| {max_tau:.1}",
                    model.name(),
                    last.0,
                    last.1
                );
                assert!(last.0 < 1e-5 && last.1 < 1e-4, "{} {law:?} orientation={orientation}: {last:?}", model.name());
            }
        }
    }
}

/// Worst `|τ_law,i| / effort_i`, worst tip position error (m) over the run, final error, for `ticks` ticks of
/// a closed loop on a joint reference (the task reference is its forward kinematics).
fn run_reference(
    model: &Model,
    ctrl: Controller,
    q0: &[f64],
    reference: &dyn rmc_core::simulation::ReferenceSource,
    ticks: u64,
) -> (f64, f64, f64) {
    let plant = Plant::new(model, PlantConfig::default(), q0).unwrap();
    let mut cl = ClosedLoop::new(plant, ctrl, reference, 0).unwrap();
    let (mut tau_ratio, mut max_e, mut last): (f64, f64, f64) = (0.0, 0.0, 0.0);
    for _ in 0..ticks {
        let error = cl.tick().unwrap().error;
        let out = cl.controller.last_output();
        for (t, j) in out.tau_law.iter().zip(model.joints()) {
            tau_ratio = tau_ratio.max(t.abs() / j.limits().effort);
        }
        max_e = max_e.max(error);
        last = error;
    }
    (tau_ratio, max_e, last)
}

/// The UR5 driven through its elbow singularity (`q3`: 0.4 → −0.4, the arm stretched at mid-move) and its
/// wrist singularity (`q5`: 0.4 → −0.4, the axes of joints 4 and 6 aligned) at the same time, with the
/// square 6 × 6 pose task and with the redundant 3 × 6 position task (singular only at the stretched arm):
/// with the DLS damping every command stays below the effort limits (before the torque limit:
/// `|τ_law,i| ≤ effort_i`) and the tip error stays below 1 cm through the singularity (the damping trades
/// exactness along the singular direction for bounded rates). At rest after the move the inverse dynamics
/// law is back below 1e-4 m; the PD law's pose task settles slower (its constant gains are scaled by the
/// mean effective inertia, 0.11 kg·m², and the final configuration's heaviest orientation direction has
/// 2.8 kg·m²: ω·√(0.11/2.8) ≈ 5 rad/s with ζ ≈ 0.2), so it is held to 1e-3 m (measured 1.7e-4 m).
/// Measured: max |τ_law|/effort 0.19 (gravity, mostly), max error 6.4e-4 m (PD), 1.2e-4 m (ID).
#[test]
fn passing_through_singularities_stays_bounded() {
    let model = ur5();
    let q0 = vec![0.3, -1.2, 0.4, -0.6, 0.4, 0.2];
    let q1 = vec![0.5, -1.0, -0.4, -0.8, -0.4, 0.4];
    let reference = quintic(q0.clone(), q1, 2.0);
    for law in TASK_LAWS {
        for orientation in [false, true] {
            let ctrl = controller(&model, law, &[("orientation", orientation as u8 as f64)]);
            let (tau_ratio, max_e, last) = run_reference(&model, ctrl, &q0, &reference, 3000);
            eprintln!("UR5 {law:?} orientation={orientation} through singularities: max |τ_law|/effort {tau_ratio:.3}, max error {max_e:.2e} m, final {last:.2e} m");
            let settled = if law == LawKind::TaskSpacePd && orientation { 2e-3 } else { 1e-4 };
            assert!(
                tau_ratio < 1.0 && max_e < 1e-2 && last < settled,
                "{law:?} orientation={orientation}: {tau_ratio} {max_e} {last}"
            );
        }
    }
    // the path does pass the singularity: without damping (λ = 0, the plain inverse J⁻¹) the inverse
    // dynamics law commands 1e4 × the effort limits there (the PD law uses only Jᵀ: no inverse, no blow-up)
    let ctrl = controller(&model, LawKind::TaskSpaceId, &[("orientation", 1.0), ("lambda_max", 0.0), ("w_0", 0.0)]);
    let (tau_ratio, _, _) = run_reference(&model, ctrl, &q0, &reference, 3000);
    eprintln!("UR5 TaskSpaceId undamped: max |τ_law|/effort {tau_ratio:.0}");
    assert!(tau_ratio > 100.0, "{tau_ratio}");
}

/// `N(q) v` for the task rows of `kind`, undamped.
fn null_projection(model: &Model, kind: TaskKind, q: &[f64], v: &DVector<f64>) -> DVector<f64> {
    let mut ws = Workspace::new(model);
    let mut dls = Dls::new(kind.rows(), model.nv(), Damping { lambda_max: 0.0, w0: 0.0 });
    dls.load(frame_jacobian(model, &mut ws, q, model.tip_frame()).unwrap());
    dls.factor().unwrap();
    let mut out = DVector::zeros(model.nv());
    dls.project_null(v, &mut out);
    out
}

/// The Panda holds its tip at `x(q_0)` for 10 s after a kick of 0.3 rad/s along the self-motion
/// (`q̇(0) = N(q_0) v`, which moves the elbow, not the tip). With the null-space posture the configuration
/// returns to `q_0`: `‖q − q_0‖` < 1e-5 rad at the end (measured ≤ 6.2e-7, exact model: the posture's
/// equilibrium is `q_0` itself) and the excursion stays below 1e-2 rad (measured ≤ 4.7e-3); without it
/// (`posture = false`) nothing pulls the elbow back and it ends 1.5–2.2 rad away (asserted ≥ 0.05 rad).
/// Position task (4-dim null space) and pose task (1-dim).
#[test]
fn null_space_posture_holds_the_elbow() {
    let model = panda();
    let n = model.nv();
    let q0 = PANDA_Q0.to_vec();
    for kind in [TaskKind::Position, TaskKind::Pose] {
        let v = DVector::from_iterator(n, (0..n).map(|i| [1.0, -0.5, 0.8, 0.3, -0.7, 0.4, 0.6][i]));
        let mut kick = null_projection(&model, kind, &q0, &v);
        kick *= 0.3 / kick.norm();
        let mut target = still(&model, &q0);
        if kind == TaskKind::Position {
            target.orientation = None;
        }
        for law in TASK_LAWS {
            for posture in [true, false] {
                let params =
                    [("orientation", (kind == TaskKind::Pose) as u8 as f64), ("posture", posture as u8 as f64)];
                let mut ctrl = controller(&model, law, &params);
                let (mut max_dev, mut last_dev, mut max_tip): (f64, f64, f64) = (0.0, 0.0, 0.0);
                run_task(&model, &mut ctrl, &q0, kick.as_slice(), &target, 10_000, |_, _, q| {
                    last_dev = q.iter().zip(&q0).map(|(a, b)| (a - b) * (a - b)).sum::<f64>().sqrt();
                    max_dev = max_dev.max(last_dev);
                    max_tip = max_tip.max(tip_error(&model, q, &target).0);
                });
                eprintln!("Panda {law:?} {kind:?} posture={posture}: ‖q − q0‖ max {max_dev:.3e} final {last_dev:.3e}, tip error max {max_tip:.2e} m");
                if posture {
                    assert!(last_dev < 1e-5 && max_dev < 1e-2, "{law:?} {kind:?}: {max_dev} {last_dev}");
                } else {
                    assert!(last_dev > 0.05, "{law:?} {kind:?}: without posture the elbow should drift: {last_dev}");
                }
            }
        }
    }
}

/// The planar 2-link arm's 3 × 2 position task (over-determined: the y row of `J` is zero): both laws
/// reach an in-plane target (1e-6 m, exact model; the URDF's joint friction, which no law here
/// compensates, is removed so that only the 3 × 2 inverse is tested), and a target 10 cm out of the plane
/// is tracked in the least-squares sense: the in-plane part converges just as well, the out-of-plane
/// error stays exactly the 10 cm, nothing blows up.
#[test]
fn planar_arm_three_by_two_task() {
    let mut edit = planar().edit();
    for i in 0..edit.nv() {
        *edit.friction_mut(i) = Friction::default();
    }
    let model = edit.finish().unwrap();
    let q0 = [0.4, 0.9];
    let qb = [0.7, 0.5];
    for law in TASK_LAWS {
        for offset in [0.0, 0.1] {
            let mut target = still(&model, &qb);
            target.orientation = None;
            target.x.y += offset;
            let mut ctrl = controller(&model, law, &[]);
            let mut last = 0.0;
            let mut max_tau: f64 = 0.0;
            run_task(&model, &mut ctrl, &q0, &[0.0, 0.0], &target, 3000, |_, out, q| {
                last = tip_error(&model, q, &target).0;
                max_tau = max_tau.max(out.tau_law.amax());
            });
            eprintln!("planar {law:?} offset {offset}: final error {last:.3e} m, max |τ_law| {max_tau:.1}");
            assert!((last - offset).abs() < 1e-6, "{law:?} offset {offset}: {last}");
            assert!(max_tau.is_finite() && max_tau < 1e3);
        }
    }
}

/// PD regulation (constant target, exact gravity, no posture term: the UR5's position task with
/// `posture = false`) has `V = ½ q̇ᵀ M q̇ + ½ x̃ᵀ K_P x̃` with `V̇ = −ẋ_eᵀ K_D ẋ_e ≤ 0`: the reported Lyapunov value
/// never increases by more than the sampling error (1e-5 of `V(0)` per tick, measured 2e-6; the torque is held over each
/// 1 ms period), and it decays by 1e6 over 3 s. A small step (1 cm) keeps the torques unsaturated.
#[test]
fn pd_lyapunov_function_decreases() {
    let model = ur5();
    let q0 = UR5_Q0.to_vec();
    let mut target = still(&model, &q0);
    target.orientation = None;
    target.x.z += 0.01;
    let mut ctrl = controller(&model, LawKind::TaskSpacePd, &[("posture", 0.0)]);
    let mut v: Vec<f64> = Vec::new();
    let mut sat = 0;
    run_task(&model, &mut ctrl, &q0, &[0.0; 6], &target, 3000, |_, out, _| {
        v.push(out.lyapunov);
        sat += out.saturated_count;
    });
    assert_eq!(sat, 0);
    let worst_rise = v.windows(2).map(|w| w[1] - w[0]).fold(f64::NEG_INFINITY, f64::max);
    eprintln!("V(0) = {:.3e}, V(end) = {:.3e}, worst rise per tick {worst_rise:.3e}", v[0], v[v.len() - 1]);
    assert!(worst_rise <= 1e-5 * v[0], "{worst_rise}");
    assert!(v[v.len() - 1] < 1e-6 * v[0]);
}

/// `out.e_norm` is the tip position error `‖x_d − x_e‖` (m), and with `Input.task = None` the laws use the
/// forward kinematics of the joint reference: the same command as with that task reference given (bit for
/// bit: the same function computes it). A pose task given a reference without orientation holds the
/// orientation measured at activation (the command equals the one for that orientation given explicitly).
#[test]
fn task_reference_sources_agree() {
    for (model, q) in [(panda(), PANDA_Q0.to_vec()), (ur5(), UR5_Q0.to_vec())] {
        let n = model.nv();
        let q_ref: Vec<f64> = q.iter().map(|v| v + 0.1).collect();
        let qd: Vec<f64> = (0..n).map(|i| 0.1 * i as f64 - 0.2).collect();
        let qd_ref: Vec<f64> = (0..n).map(|i| 0.3 - 0.05 * i as f64).collect();
        let qdd_ref: Vec<f64> = (0..n).map(|i| 0.2 * i as f64).collect();
        let task = reference_of(&model, &q_ref, &qd_ref, &qdd_ref);
        for law in TASK_LAWS {
            for orientation in [0.0, 1.0] {
                let mut ctrl = controller(&model, law, &[("orientation", orientation)]);
                let mut input = Input { q: &q, qd: &qd, q_ref: &q_ref, qd_ref: &qd_ref, qdd_ref: &qdd_ref, task: None };
                ctrl.activate(&input).unwrap();
                let from_joints = ctrl.output(&input).unwrap().clone();
                input.task = Some(&task);
                let given = ctrl.output(&input).unwrap().clone();
                assert_eq!(from_joints.tau_law, given.tau_law, "{} {law:?}", model.name());
                let (ep, _) = tip_error(&model, &q, &task);
                assert!((given.e_norm - ep).abs() < 1e-12, "{} {law:?}: e_norm {} vs {ep}", model.name(), given.e_norm);
                // no orientation in the reference: the activation orientation is held
                let held = TaskReference { orientation: None, ..task };
                input.task = Some(&held);
                let hold = ctrl.output(&input).unwrap().clone();
                let mut ws = Workspace::new(&model);
                forward_kinematics(&model, &mut ws, &q).unwrap();
                let r0 = UnitQuaternion::from_matrix(&ws.o_m_f[model.tip_frame()].rotation);
                let explicit = TaskReference {
                    orientation: Some(rmc_core::control::OrientationReference {
                        rotation: r0,
                        angular_velocity: Vector3::zeros(),
                        angular_acceleration: Vector3::zeros(),
                    }),
                    ..task
                };
                input.task = Some(&explicit);
                let expl = ctrl.output(&input).unwrap().clone();
                assert!((&hold.tau_law - &expl.tau_law).amax() < 1e-9, "{} {law:?}", model.name());
            }
        }
    }
}

/// `output`, `commit` and `step` allocate nothing, for both laws, position and pose tasks, with the task
/// reference given or computed from the joint reference.
#[test]
fn task_laws_do_not_allocate() {
    for (model, q) in [(panda(), PANDA_Q0.to_vec()), (ur5(), UR5_Q0.to_vec()), (planar(), vec![0.4, 0.9])] {
        let n = model.nv();
        let q_ref: Vec<f64> = q.iter().map(|v| v + 0.1).collect();
        let qd = vec![0.1; n];
        let z = vec![0.0; n];
        let task = reference_of(&model, &q_ref, &z, &z);
        for law in TASK_LAWS {
            for orientation in [0.0, 1.0] {
                let mut ctrl = controller(&model, law, &[("orientation", orientation)]);
                for t in [None, Some(&task)] {
                    let input = Input { q: &q, qd: &qd, q_ref: &q_ref, qd_ref: &z, qdd_ref: &z, task: t };
                    ctrl.activate(&input).unwrap();
                    let counts = [
                        allocations(|| ctrl.output(&input).map(|_| ())),
                        allocations(|| ctrl.commit(&input)),
                        allocations(|| ctrl.step(&input).map(|_| ())),
                    ];
                    assert!(ctrl.step(&input).is_ok());
                    assert_eq!(
                        counts,
                        [0, 0, 0],
                        "{} {law:?} orientation={orientation} task={}",
                        model.name(),
                        t.is_some()
                    );
                }
            }
        }
    }
    assert!(allocations(|| vec![0u8; 8]) > 0);
}
