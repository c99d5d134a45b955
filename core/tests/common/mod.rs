//! Random arms built in code for property tests.
#![allow(dead_code)]

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use proptest::prelude::*;
use rmc_core::*;

/// Parameters of one random joint + body.
#[derive(Clone, Debug)]
pub struct JointSpec {
    pub prismatic: bool,
    pub axis: [f64; 3],
    pub xyz: [f64; 3],
    pub rpy: [f64; 3],
    pub mass: f64,
    pub com: [f64; 3],
    pub moments: [f64; 3],
    pub inertia_rpy: [f64; 3],
}

fn arr3(lo: f64, hi: f64) -> impl Strategy<Value = [f64; 3]> {
    [lo..hi, lo..hi, lo..hi]
}

pub fn joint_spec() -> impl Strategy<Value = JointSpec> {
    (
        prop::bool::weighted(0.2),
        arr3(-1.0, 1.0).prop_filter("axis non-zero", |a| a.iter().map(|x| x * x).sum::<f64>() > 0.05),
        arr3(-0.4, 0.4),
        arr3(-3.0, 3.0),
        0.2f64..5.0,
        arr3(-0.2, 0.2),
        // principal moments satisfying the triangle inequality: a = y + z, b = x + z, c = x + y
        arr3(0.005, 0.1),
        arr3(-3.0, 3.0),
    )
        .prop_map(|(prismatic, axis, xyz, rpy, mass, com, xyz_m, inertia_rpy)| JointSpec {
            prismatic,
            axis,
            xyz,
            rpy,
            mass,
            com,
            moments: [xyz_m[1] + xyz_m[2], xyz_m[0] + xyz_m[2], xyz_m[0] + xyz_m[1]],
            inertia_rpy,
        })
}

pub fn build_arm(specs: &[JointSpec]) -> Model {
    let mut b = ModelBuilder::new("random");
    for (i, s) in specs.iter().enumerate() {
        let r = Rotation3::from_euler_angles(s.inertia_rpy[0], s.inertia_rpy[1], s.inertia_rpy[2]);
        let i_c = r.matrix() * Matrix3::from_diagonal(&Vector3::from(s.moments)) * r.matrix().transpose();
        let body = Inertia::from_com(s.mass, Vector3::from(s.com), i_c);
        let kind = if s.prismatic { JointKind::Prismatic } else { JointKind::Revolute };
        b = b.joint(&format!("j{i}"), kind, Vector3::from(s.axis), Se3::from_xyz_rpy(s.xyz, s.rpy), body).unwrap();
    }
    b = b.frame("tcp", Se3::from_xyz_rpy([0.05, -0.1, 0.2], [0.1, 0.2, 0.3]));
    b.build().unwrap()
}

/// A random arm with 1..=7 joints and a state (q, v, a) of matching size.
pub fn arm_and_state() -> impl Strategy<Value = (Model, Vec<f64>, Vec<f64>, Vec<f64>)> {
    prop::collection::vec(joint_spec(), 1..=7).prop_flat_map(|specs| {
        let n = specs.len();
        let model = build_arm(&specs);
        (
            Just(model),
            prop::collection::vec(-2.0f64..2.0, n),
            prop::collection::vec(-2.0f64..2.0, n),
            prop::collection::vec(-2.0f64..2.0, n),
        )
    })
}

pub fn max_abs(m: impl IntoIterator<Item = f64>) -> f64 {
    m.into_iter().fold(0.0, |a: f64, b| a.max(b.abs()))
}

pub fn unit(v: [f64; 3]) -> Unit<Vector3<f64>> {
    Unit::new_normalize(Vector3::from(v))
}

// ------------------------------------------------------------ arms, bands and references of the control tests

use rmc_core::control::{Input, TaskReference};

/// The Panda with its two finger joints locked at 0 (7 joints), as core/robots/README.md.
pub fn panda() -> Model {
    Model::from_urdf_str(
        robots::PANDA_URDF,
        &LoadOptions::default().lock("panda_finger_joint1", 0.0).lock("panda_finger_joint2", 0.0),
    )
    .unwrap()
}

/// The UR5 with the default load options (6 joints).
pub fn ur5() -> Model {
    Model::from_urdf_str(robots::UR5_URDF, &LoadOptions::default()).unwrap()
}

/// The planar arm with its tool frame as the tip: a 3 × 2 position task.
pub fn planar() -> Model {
    Model::from_urdf_str(robots::PLANAR2_URDF, &LoadOptions { tip: Some("tool".into()), ..Default::default() }).unwrap()
}

/// The band of joint `i` the default runs stay in (rad or m): 5 % of the range inside each limit; a
/// continuous joint (infinite limits) takes the range [−π, π].
pub fn band(model: &Model, i: usize) -> (f64, f64) {
    let l = &model.joints()[i].limits();
    let (lo, hi) = if l.lower.is_finite() { (l.lower, l.upper) } else { (-std::f64::consts::PI, std::f64::consts::PI) };
    let r = hi - lo;
    (lo + 0.05 * r, hi - 0.05 * r)
}

/// The start of the default runs: 0 clamped into the joint band.
pub fn q_start(model: &Model) -> Vec<f64> {
    (0..model.nv()).map(|i| 0.0f64.clamp(band(model, i).0, band(model, i).1)).collect()
}

/// The start and goal of the default move (control_smoke.rs): `q0 = `[`q_start`] and `q0 + 0.5` rad
/// clamped into the joint band.
pub fn default_move(model: &Model) -> (Vec<f64>, Vec<f64>) {
    let q0 = q_start(model);
    let q1 = (0..model.nv()).map(|i| (q0[i] + 0.5).clamp(band(model, i).0, band(model, i).1)).collect();
    (q0, q1)
}

/// Quintic point-to-point from `q0` to `q1` in `tf` seconds (rest to rest: `s = 10τ³ − 15τ⁴ + 6τ⁵`,
/// `τ = t / tf`), then holding `q1`; a `ClosedLoop` reference `(t, q, q̇, q̈)`.
pub fn quintic(q0: Vec<f64>, q1: Vec<f64>, tf: f64) -> impl Fn(f64, &mut [f64], &mut [f64], &mut [f64]) {
    move |t, q, qd, qdd| {
        let s = (t / tf).clamp(0.0, 1.0);
        let (p, v, a) = (
            10.0 * s.powi(3) - 15.0 * s.powi(4) + 6.0 * s.powi(5),
            (30.0 * s.powi(2) - 60.0 * s.powi(3) + 30.0 * s.powi(4)) / tf,
            (60.0 * s - 180.0 * s.powi(2) + 120.0 * s.powi(3)) / (tf * tf),
        );
        for i in 0..q.len() {
            let d = q1[i] - q0[i];
            q[i] = q0[i] + d * p;
            qd[i] = d * v;
            qdd[i] = d * a;
        }
    }
}

/// `q_i(t) = q_start_i + σ_i A (1 − cos(2π f t))` (`A` rad, `f` Hz), `σ_i` toward the larger side of the
/// band; a `ClosedLoop` reference `(t, q, q̇, q̈)`.
pub fn sine(model: &Model, a: f64, f: f64) -> impl Fn(f64, &mut [f64], &mut [f64], &mut [f64]) {
    let q0 = q_start(model);
    let sign: Vec<f64> = (0..model.nv())
        .map(|i| if band(model, i).1 - q0[i] >= q0[i] - band(model, i).0 { 1.0 } else { -1.0 })
        .collect();
    let w = 2.0 * std::f64::consts::PI * f;
    move |t, q, qd, qdd| {
        for i in 0..q.len() {
            q[i] = q0[i] + sign[i] * a * (1.0 - (w * t).cos());
            qd[i] = sign[i] * a * w * (w * t).sin();
            qdd[i] = sign[i] * a * w * w * (w * t).cos();
        }
    }
}

/// The controller's model with every body's inertial parameters (and friction) scaled by `1 + err`.
pub fn wrong_model(model: &Model, err: f64) -> Model {
    let pi = dynamic_params(model, FrictionColumns::ViscousCoulomb) * (1.0 + err);
    model_with_params(model, pi.as_slice()).unwrap()
}

/// The payload of the evidence runs: a 1.5 kg point mass at the tip frame's origin, in the tip body's frame.
pub fn payload(model: &Model) -> Inertia {
    let f = &model.frames()[model.tip_frame()];
    assert_eq!(f.parent(), Some(model.nv() - 1), "the tip frame sits on the last body");
    Inertia::from_com(1.5, f.placement().translation, Matrix3::zeros())
}

/// The tip position task reference (m, m/s, m/s²; no orientation) of the joint state `(q, q̇, q̈)`.
pub fn reference_of(model: &Model, q: &[f64], qd: &[f64], qdd: &[f64]) -> TaskReference {
    let mut ws = Workspace::new(model);
    let mut r = TaskReference { x: Vector3::zeros(), xd: Vector3::zeros(), xdd: Vector3::zeros(), orientation: None };
    rmc_core::control::task::task_reference_from_joints(model, &mut ws, model.tip_frame(), q, qd, qdd, &mut r).unwrap();
    r
}

/// Deterministic inputs for the real-time and round-trip checks at tick `k` (1 ms): a moving reference
/// near [`q_start`], measured state off it; `[q, q̇, q_ref, q̇_ref, q̈_ref]`.
pub fn inputs(model: &Model, k: usize) -> [Vec<f64>; 5] {
    let q0 = q_start(model);
    let t = k as f64 * 1e-3;
    let n = model.nv();
    let f = |i: usize, a: f64, w: f64| a * (w * t + i as f64).sin();
    [
        (0..n).map(|i| q0[i] + f(i, 0.05, 3.0)).collect(),
        (0..n).map(|i| f(i, 0.3, 2.0)).collect(),
        (0..n).map(|i| q0[i] + f(i, 0.06, 2.5)).collect(),
        (0..n).map(|i| f(i, 0.2, 1.0)).collect(),
        (0..n).map(|i| f(i, 1.0, 1.5)).collect(),
    ]
}

/// The joint-space [`Input`] of [`inputs`] (no task reference).
pub fn input(x: &[Vec<f64>; 5]) -> Input<'_> {
    Input { q: &x[0], qd: &x[1], q_ref: &x[2], qd_ref: &x[3], qdd_ref: &x[4], task: None }
}
