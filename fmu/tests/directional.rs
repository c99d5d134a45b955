//! `fmi2GetDirectionalDerivative` of the controller's `tau` with respect to its inputs, checked against
//! the exact Jacobian where computed torque makes it simple (τ is affine in `q̈_d`, `q_d`, `q̇_d`:
//! `∂τ/∂q̈_d = M̂(q)`, `∂τ/∂q_d = M̂(q) K_P`, `∂τ/∂q̇_d = M̂(q) K_D` plus the friction feedforward's
//! viscous term), and against an independent finite difference through fmi2SetReal/fmi2GetReal where it
//! is not (`∂τ/∂q` of computed torque and PD + gravity).

mod common;

use common::{Arm, Fmu, Resources};
use rmc_core::control::defaults::joint_inertia;
use rmc_core::control::setup::controller_model;
use rmc_core::Workspace;
use rmc_fmu::ffi::common::fmi2GetDirectionalDerivative;
use rmc_fmu::ffi::types::Fmi2Status;
use rmc_fmu::settings::{FmuKind, TrajectorySource};

fn ddx(f: &Fmu, unknown: &[u32], known: &[u32], dv: &[f64]) -> (Fmi2Status, Vec<f64>) {
    let mut out = vec![f64::NAN; unknown.len()];
    let s = unsafe {
        fmi2GetDirectionalDerivative(
            f.c,
            unknown.as_ptr(),
            unknown.len(),
            known.as_ptr(),
            known.len(),
            dv.as_ptr(),
            out.as_mut_ptr(),
        )
    };
    (s, out)
}

/// A controller FMU on the Panda, external reference, friction compensation off (its Coulomb sign is
/// not differentiable at q̇_d = 0), at a configuration inside the joint limits with a moving reference.
fn setup(law: &str) -> (Resources, Fmu, usize) {
    let res = Resources::new(FmuKind::Controller, Arm::Panda, |s| {
        s.controller.law = law.into();
        s.controller.model_error = 0.2;
        s.controller.trajectory = TrajectorySource::External;
    });
    let n = res.table.n();
    let f = Fmu::new(&res, "dd");
    assert_eq!(f.set_boolean(res.vr("common.friction_compensation"), false), Fmi2Status::Ok);
    f.init(0.0, None);
    // mid-range (no soft stop acts), joints not aligned
    let model = res.settings.load_model(&res.dir).unwrap();
    let q: Vec<f64> = (0..n)
        .map(|i| {
            let (lo, hi) = rmc_core::control::defaults::sampling_range(&model, i);
            0.5 * (lo + hi) + 0.1 - 0.03 * i as f64
        })
        .collect();
    let qd: Vec<f64> = (0..n).map(|i| 0.01 * i as f64).collect();
    assert_eq!(f.set_reals(&res.vrs("q", n), &q), Fmi2Status::Ok);
    assert_eq!(f.set_reals(&res.vrs("qd", n), &qd), Fmi2Status::Ok);
    let qr: Vec<f64> = q.iter().map(|x| x + 0.01).collect();
    assert_eq!(f.set_reals(&res.vrs("q_ref", n), &qr), Fmi2Status::Ok);
    assert_eq!(f.set_reals(&res.vrs("qd_ref", n), &vec![0.02; n]), Fmi2Status::Ok);
    assert_eq!(f.get_integer(res.vr("saturated")), (Fmi2Status::Ok, 0), "a test point where no joint saturates");
    (res, f, n)
}

/// The exact Jacobian of computed torque in `q̈_d`, `q_d`, `q̇_d`: every column within 1e-7 relative to
/// `max(1, ‖M̂‖)` (τ is affine in them, so the central difference's error is roundoff only:
/// `≈ 1e-16 |τ| / ε ≈ 1e-10`).
#[test]
fn computed_torque_matches_the_exact_jacobian_in_the_references() {
    let (res, f, n) = setup("computed-torque");
    let model = res.settings.load_model(&res.dir).unwrap();
    let cm = controller_model(&model, 0.2, 0.0).unwrap();
    let q = f.reals(&res.vrs("q", n));
    let mut m = nalgebra::DMatrix::zeros(n, n);
    joint_inertia(&cm, &mut Workspace::new(&cm), &q, &mut m).unwrap();
    let kp = f.reals(&res.vrs("computed_torque.Kp", n));
    let kd = f.reals(&res.vrs("computed_torque.Kd", n));
    let tau = res.vrs("tau", n);
    let scale = m.norm().max(1.0) * kp.iter().fold(1.0f64, |a, b| a.max(*b));
    let tau_before = f.reals(&tau);
    for (input, gain) in [("qdd_ref", vec![1.0; n]), ("q_ref", kp.clone()), ("qd_ref", kd.clone())] {
        let known = res.vrs(input, n);
        for j in 0..n {
            let mut dv = vec![0.0; n];
            dv[j] = 1.0;
            let (s, col) = ddx(&f, &tau, &known, &dv);
            assert_eq!(s, Fmi2Status::Ok, "{:?}", f.log.all());
            for i in 0..n {
                let exact = m[(i, j)] * gain[j];
                assert!((col[i] - exact).abs() <= 1e-7 * scale, "∂τ_{i}/∂{input}_{j}: {} vs {exact}", col[i]);
            }
        }
    }
    // nothing changed
    assert_eq!(f.reals(&tau), tau_before);
}

/// `∂τ/∂q` (nonlinear in q) against an independent central difference through the C API with another
/// step (1e-4 rad): agreement within 1e-5 · max(1, |J|), the test's own truncation error `O(1e-8 ·
/// |τ'''|)` being far smaller. Directions mix joints, as an importer's would.
#[test]
fn joint_derivatives_match_an_independent_finite_difference() {
    for law in ["computed-torque", "pd-gravity", "pid"] {
        let (res, f, n) = setup(law);
        let (tau, qv) = (res.vrs("tau", n), res.vrs("q", n));
        let q = f.reals(&qv);
        for d in [
            (0..n).map(|i| if i == 1 { 1.0 } else { 0.0 }).collect::<Vec<f64>>(),
            (0..n).map(|i| 0.5 - 0.1 * i as f64).collect(),
        ] {
            let (s, j) = ddx(&f, &tau, &qv, &d);
            assert_eq!(s, Fmi2Status::Ok, "{:?}", f.log.all());
            let h = 1e-4;
            let shifted = |sign: f64| {
                let qs: Vec<f64> = q.iter().zip(&d).map(|(a, b)| a + sign * h * b).collect();
                assert_eq!(f.set_reals(&qv, &qs), Fmi2Status::Ok);
                f.reals(&tau)
            };
            let (p, m) = (shifted(1.0), shifted(-1.0));
            assert_eq!(f.set_reals(&qv, &q), Fmi2Status::Ok);
            for i in 0..n {
                let fd = (p[i] - m[i]) / (2.0 * h);
                assert!((j[i] - fd).abs() <= 1e-5 * fd.abs().max(1.0), "{law}: joint {i}: {} vs {fd}", j[i]);
            }
        }
    }
}

#[test]
fn directional_derivative_refuses_what_it_does_not_provide() {
    let (res, f, n) = setup("computed-torque");
    let (tau, q) = (res.vrs("tau", n), res.vrs("q", n));
    assert_eq!(ddx(&f, &q, &q, &vec![1.0; n]).0, Fmi2Status::Error, "an input as unknown");
    assert!(f.log.has(Fmi2Status::Error, "`q[1]` is not a Real output"), "{:?}", f.log.all());
    assert_eq!(f.reset(), Fmi2Status::Ok);
    f.init(0.0, None);
    assert_eq!(ddx(&f, &tau, &[res.vr("model_error")], &[1.0]).0, Fmi2Status::Error, "a parameter as known");
    let pres = Resources::new(FmuKind::Plant, Arm::Planar2, |_| {});
    let p = Fmu::new(&pres, "p");
    p.init(0.0, None);
    assert_eq!(ddx(&p, &pres.vrs("q", 2), &pres.vrs("tau", 2), &[1.0, 0.0]).0, Fmi2Status::Error);
    assert!(p.log.has(Fmi2Status::Error, "provides no directional derivatives"));
    // zero direction: zero, exactly
    let (res, f, n) = setup("pid");
    let (s, z) = ddx(&f, &res.vrs("tau", n), &res.vrs("q", n), &vec![0.0; n]);
    assert_eq!(s, Fmi2Status::Ok);
    assert!(z.iter().all(|v| *v == 0.0));
}
