//! Mathematical properties of the dynamics on random arms built in code (random axes, offsets, masses).

mod common;
use common::*;
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;
use rmc_core::*;

fn dv(x: &[f64]) -> DVector<f64> {
    DVector::from_column_slice(x)
}

fn shifted(q: &[f64], d: &[f64], eps: f64) -> Vec<f64> {
    q.iter().zip(d).map(|(a, b)| a + eps * b).collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    #[test]
    fn mass_matrix_is_symmetric_positive_definite((model, q, _v, _a) in arm_and_state()) {
        let mut ws = Workspace::new(&model);
        let m = crba(&model, &mut ws, &q).unwrap().clone();
        prop_assert_eq!(&m, &m.transpose());
        prop_assert!(m.clone().cholesky().is_some(), "M not positive definite: {}", m);
    }

    #[test]
    fn crba_columns_are_rnea_differences((model, q, _v, _a) in arm_and_state()) {
        let n = model.nv();
        let mut ws = Workspace::new(&model);
        let m = crba(&model, &mut ws, &q).unwrap().clone();
        let zero = vec![0.0; n];
        let g = rnea(&model, &mut ws, &q, &zero, &zero).unwrap().clone();
        for i in 0..n {
            let mut e = vec![0.0; n];
            e[i] = 1.0;
            let col = rnea(&model, &mut ws, &q, &zero, &e).unwrap() - &g;
            let err = max_abs((col - m.column(i)).iter().copied());
            prop_assert!(err <= 1e-10 * (1.0 + max_abs(m.iter().copied())), "column {i}: {err}");
        }
        let g2 = gravity(&model, &mut ws, &q).unwrap().clone();
        prop_assert!(max_abs((g2 - &g).iter().copied()) <= 1e-10 * (1.0 + max_abs(g.iter().copied())));
    }

    #[test]
    fn coriolis_is_christoffel_and_mdot_minus_2c_is_skew((model, q, v, _a) in arm_and_state()) {
        let n = model.nv();
        let mut ws = Workspace::new(&model);
        let c = coriolis(&model, &mut ws, &q, &v).unwrap().clone();
        let eps = 1e-6;
        // Ṁ along q̇ by central differences
        let mp = crba(&model, &mut ws, &shifted(&q, &v, eps)).unwrap().clone();
        let mm = crba(&model, &mut ws, &shifted(&q, &v, -eps)).unwrap().clone();
        let mdot = (mp - mm) / (2.0 * eps);
        let n_mat = &mdot - &c * 2.0;
        let scale = 1.0 + max_abs(mdot.iter().copied());
        let skew_err = max_abs((&n_mat + n_mat.transpose()).iter().copied());
        prop_assert!(skew_err <= 1e-6 * scale, "Ṁ − 2C not skew: {skew_err}");
        // Christoffel symbols from ∂M/∂q_k by central differences
        let mut dm: Vec<DMatrix<f64>> = Vec::new();
        for k in 0..n {
            let mut e = vec![0.0; n];
            e[k] = 1.0;
            let p = crba(&model, &mut ws, &shifted(&q, &e, eps)).unwrap().clone();
            let m = crba(&model, &mut ws, &shifted(&q, &e, -eps)).unwrap().clone();
            dm.push((p - m) / (2.0 * eps));
        }
        for i in 0..n {
            for j in 0..n {
                let cij: f64 = (0..n).map(|k| 0.5 * (dm[k][(i, j)] + dm[j][(i, k)] - dm[i][(j, k)]) * v[k]).sum();
                prop_assert!((cij - c[(i, j)]).abs() <= 1e-6 * scale, "C[{i},{j}] = {} vs Christoffel {cij}", c[(i, j)]);
            }
        }
        // C q̇ + g = nle
        let g = gravity(&model, &mut ws, &q).unwrap().clone();
        let nl = nle(&model, &mut ws, &q, &v).unwrap().clone();
        prop_assert!(max_abs((&c * dv(&v) + g - &nl).iter().copied()) <= 1e-10 * (1.0 + max_abs(nl.iter().copied())));
    }

    #[test]
    fn regressor_times_params_is_slotine_li_torque((model, q, v, a) in arm_and_state(), scale in 0.5f64..1.5) {
        let n = model.nv();
        let mut ws = Workspace::new(&model);
        let pi = dynamic_params(&model, FrictionColumns::None);
        let y = regressor(&model, &mut ws, &q, &v, &v, &a, FrictionColumns::None).unwrap().clone_owned();
        let tau = rnea(&model, &mut ws, &q, &v, &a).unwrap().clone();
        let tol = 1e-10 * (1.0 + max_abs(tau.iter().copied()));
        prop_assert!(max_abs((&y * &pi - &tau).iter().copied()) <= tol);
        // distinct reference velocity: Y(q, q̇, q̇_r, q̈_r) π = M q̈_r + C(q, q̇) q̇_r + g
        let qd_r: Vec<f64> = v.iter().map(|x| x * scale - 0.3).collect();
        let y = regressor(&model, &mut ws, &q, &v, &qd_r, &a, FrictionColumns::None).unwrap().clone_owned();
        let m = crba(&model, &mut ws, &q).unwrap().clone();
        let c = coriolis(&model, &mut ws, &q, &v).unwrap().clone();
        let g = gravity(&model, &mut ws, &q).unwrap().clone();
        let want = &m * dv(&a) + &c * dv(&qd_r) + g;
        prop_assert!(max_abs((&y * &pi - &want).iter().copied()) <= 1e-9 * (1.0 + max_abs(want.iter().copied())));
        // the model rebuilt from π gives the same torques
        let back = model_with_params(&model, pi.as_slice()).unwrap();
        let mut ws2 = Workspace::new(&back);
        let tau2 = rnea(&back, &mut ws2, &q, &v, &a).unwrap().clone();
        prop_assert!(max_abs((tau2 - &tau).iter().copied()) <= tol);
        prop_assert_eq!(y.ncols(), 10 * n);
    }

    #[test]
    fn forward_dynamics_inverts_rnea((model, q, v, a) in arm_and_state(), armature in 0.0f64..0.5) {
        let n = model.nv();
        let mut ws = Workspace::new(&model);
        let tau = rnea(&model, &mut ws, &q, &v, &a).unwrap().clone();
        let qdd = aba(&model, &mut ws, &q, &v, tau.as_slice()).unwrap().clone();
        prop_assert!(max_abs((qdd - dv(&a)).iter().copied()) <= 1e-8 * (1.0 + max_abs(a.iter().copied())));
        // with armature and friction: (M + diag(arm)) q̈ + nle + τ_f = τ
        let mut edit = model.edit();
        for i in 0..n {
            edit.drive_mut(i).armature = armature;
            *edit.friction_mut(i) = Friction { viscous: 0.3, coulomb: 0.2, stribeck: None, sign: SignModel::Smooth { velocity: 0.05 } };
        }
        let m2 = edit.finish().unwrap();
        let mut ws2 = Workspace::new(&m2);
        let tau = dv(&v) * 0.7;
        let qdd = forward_dynamics(&m2, &mut ws2, &q, &v, tau.as_slice()).unwrap().clone();
        let mm = crba(&m2, &mut ws2, &q).unwrap().clone() + DMatrix::identity(n, n) * armature;
        let nl = nle(&m2, &mut ws2, &q, &v).unwrap().clone();
        let tf = friction_torque(&m2, &mut ws2, &v).unwrap().clone();
        let resid = mm * qdd + nl + tf - tau;
        prop_assert!(max_abs(resid.iter().copied()) <= 1e-8 * (1.0 + max_abs(v.iter().copied())) * 10.0);
    }

    #[test]
    fn friction_columns_extend_the_regressor((model, q, v, a) in arm_and_state()) {
        let mut edit = model.edit();
        for i in 0..model.nv() {
            *edit.friction_mut(i) = Friction { viscous: 0.1 * (i + 1) as f64, coulomb: 0.05 * (i + 2) as f64, stribeck: None, sign: SignModel::Exact };
        }
        let m2 = edit.finish().unwrap();
        let n = m2.nv();
        let mut ws = Workspace::new(&m2);
        let pi = dynamic_params(&m2, FrictionColumns::ViscousCoulomb);
        prop_assert_eq!(pi.len(), 12 * n);
        let y = regressor(&m2, &mut ws, &q, &v, &v, &a, FrictionColumns::ViscousCoulomb).unwrap().clone_owned();
        let tf = friction_torque(&m2, &mut ws, &v).unwrap().clone();
        let want = rnea(&m2, &mut ws, &q, &v, &a).unwrap().clone() + tf;
        prop_assert!(max_abs((&y * &pi - &want).iter().copied()) <= 1e-10 * (1.0 + max_abs(want.iter().copied())));
    }

    #[test]
    fn jacobian_and_drift_match_finite_differences((model, q, v, _a) in arm_and_state()) {
        let mut ws = Workspace::new(&model);
        let f = model.frame_index("tcp").unwrap();
        let eps = 1e-6;
        let place = |ws: &mut Workspace, q: &[f64]| {
            forward_kinematics(&model, ws, q).unwrap();
            ws.o_m_f[f]
        };
        let p_plus = place(&mut ws, &shifted(&q, &v, eps));
        let p_minus = place(&mut ws, &shifted(&q, &v, -eps));
        let p0 = place(&mut ws, &q);
        let j = frame_jacobian(&model, &mut ws, &q, f).unwrap().clone();
        let twist = &j * dv(&v);
        let lin_fd = (p_plus.translation - p_minus.translation) / (2.0 * eps);
        // ω from Ṙ Rᵀ
        let rdot = (p_plus.rotation - p_minus.rotation) / (2.0 * eps);
        let w = rdot * p0.rotation.transpose();
        let ang_fd = nalgebra::Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]);
        let scale = 1.0 + max_abs(twist.iter().copied());
        prop_assert!(max_abs((twist.fixed_rows::<3>(0) - lin_fd).iter().copied()) <= 1e-6 * scale);
        prop_assert!(max_abs((twist.fixed_rows::<3>(3) - ang_fd).iter().copied()) <= 1e-6 * scale);
        // J̇ q̇ = d/dt (J q̇) at fixed q̇
        let jp = frame_jacobian(&model, &mut ws, &shifted(&q, &v, eps), f).unwrap() * dv(&v);
        let jm = frame_jacobian(&model, &mut ws, &shifted(&q, &v, -eps), f).unwrap() * dv(&v);
        let fd = (jp - jm) / (2.0 * eps);
        let jd = *frame_jacobian_dot_qd(&model, &mut ws, &q, &v, f).unwrap();
        prop_assert!(max_abs((fd - DVector::from_column_slice(jd.as_slice())).iter().copied()) <= 1e-5 * (1.0 + max_abs(jd.iter().copied())));
    }

    #[test]
    fn power_balance(( model, q, v, _a) in arm_and_state()) {
        // d(T + U)/dt = q̇ᵀ τ for the frictionless arm
        let n = model.nv();
        let mut ws = Workspace::new(&model);
        let tau: Vec<f64> = (0..n).map(|i| 0.5 - 0.2 * i as f64).collect();
        let qdd = aba(&model, &mut ws, &q, &v, &tau).unwrap().clone();
        let eps = 1e-6;
        let e = |ws: &mut Workspace, s: f64| {
            let qs: Vec<f64> = q.iter().zip(&v).map(|(a, b)| a + s * b).collect();
            let vs: Vec<f64> = v.iter().zip(qdd.iter()).map(|(a, b)| a + s * b).collect();
            kinetic_energy(&model, ws, &qs, &vs).unwrap() + potential_energy(&model, ws, &qs).unwrap()
        };
        let de = (e(&mut ws, eps) - e(&mut ws, -eps)) / (2.0 * eps);
        let p: f64 = v.iter().zip(&tau).map(|(a, b)| a * b).sum();
        prop_assert!((de - p).abs() <= 1e-5 * (1.0 + de.abs()), "dE/dt {de} vs power {p}");
    }
}
