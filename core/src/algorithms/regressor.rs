//! Joint-torque regressor of the Slotine–Li form, linear in the inertial parameters:
//! `Y(q, q̇, q̇_r, q̈_r) π = M(q) q̈_r + C(q, q̇) q̇_r + g(q) [+ F_v q̇ + F_c σ(q̇)]`.
//!
//! Slotine & Li, "On the Adaptive Control of Robot Manipulators" (IJRR 1987); the body-level form follows
//! Atkeson, An & Hollerbach (IJRR 1986) and Pinocchio's `computeJointTorqueRegressor`. For body `i`, with
//! `v_i`, `v_{r,i} = ⁱX_λ v_{r,λ} + S_i q̇_{r,i}` and `a_{r,i} = ⁱX_λ a_{r,λ} + S_i q̈_{r,i} + v_i × S_i q̇_{r,i}`
//! (`a_{r,0} = −g`), the body force `I_i a_{r,i} + B_i(v_i) v_{r,i}` with the Christoffel factor
//! `B(v) = ½ (v×* I − I v× + (I v)×̄)` of [`coriolis`](crate::coriolis) is `Φ_i π_i`, linear in
//! `π_i = [m, h_x, h_y, h_z, I_xx, I_xy, I_yy, I_xz, I_yz, I_zz]` (joint frame, inertia about its origin,
//! Pinocchio's convention); then `Y_{k,i} = S_kᵀ ^kX_i* Φ_i` for `k ⪯ i`. With `q̇_r = q̇` and `q̈_r = q̈`,
//! `Y π = rnea(q, q̇, q̈)`.
//!
//! Friction columns use the actual velocity (`F_v q̇`, `F_c σ(q̇)` with each joint's sign model), so the
//! law stays exactly linear in `[π; F_v; F_c]`.

use super::check;
use super::kinematics::body_placements;
use crate::error::Result;
use crate::model::Model;
use crate::spatial::{Force, Motion};
use crate::workspace::{Workspace, PARAMS_PER_BODY};
use nalgebra::{DMatrixView, DVector, SMatrix, Vector3};

/// Which friction columns to append to the rigid-body regressor.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrictionColumns {
    /// Rigid body only: `n × 10n`.
    None,
    /// Plus viscous: `n × 11n`.
    Viscous,
    /// Plus viscous and Coulomb: `n × 12n`.
    ViscousCoulomb,
}

/// `Φ_I(x)`: the 6×10 matrix with `I x = Φ_I(x) π` for `x = [v; ω]`.
#[inline(always)]
fn phi_inertia(x: &Motion) -> SMatrix<f64, 6, PARAMS_PER_BODY> {
    let (v, w) = (&x.lin, &x.ang);
    let mut p = SMatrix::<f64, 6, PARAMS_PER_BODY>::zeros();
    // f = m v + ω × h
    p[(0, 0)] = v.x;
    p[(1, 0)] = v.y;
    p[(2, 0)] = v.z;
    p[(0, 2)] = -w.z;
    p[(0, 3)] = w.y;
    p[(1, 1)] = w.z;
    p[(1, 3)] = -w.x;
    p[(2, 1)] = -w.y;
    p[(2, 2)] = w.x;
    // n = h × v + I_o ω  (h × v = −[v]× h)
    p[(3, 2)] = v.z;
    p[(3, 3)] = -v.y;
    p[(4, 1)] = -v.z;
    p[(4, 3)] = v.x;
    p[(5, 1)] = v.y;
    p[(5, 2)] = -v.x;
    // I_o ω with [Ixx, Ixy, Iyy, Ixz, Iyz, Izz]
    p[(3, 4)] = w.x;
    p[(3, 5)] = w.y;
    p[(4, 5)] = w.x;
    p[(4, 6)] = w.y;
    p[(3, 7)] = w.z;
    p[(5, 7)] = w.x;
    p[(4, 8)] = w.z;
    p[(5, 8)] = w.y;
    p[(5, 9)] = w.z;
    p
}

/// `Φ(a, v)` with `I a + v ×* (I v) = Φ π` in closed form (the case `q̇_r = q̇`). With `a = [a_v; α]`,
/// `v = [u; ω]`: mass column `[a_v + ω × u; 0]`; first-moment block `[[α]× + [ω]×²; [u × ω − a_v]×]`;
/// inertia block `[0; L(α) + [ω]× L(ω)]` where `I_o x = L(x) [I_xx, I_xy, I_yy, I_xz, I_yz, I_zz]`.
#[inline(always)]
fn phi_newton_euler(a: &Motion, v: &Motion) -> SMatrix<f64, 6, PARAMS_PER_BODY> {
    let (u, w) = (&v.lin, &v.ang);
    let alpha = &a.ang;
    let mut p = SMatrix::<f64, 6, PARAMS_PER_BODY>::zeros();
    let mcol = a.lin + w.cross(u);
    p.fixed_view_mut::<3, 1>(0, 0).copy_from(&mcol);
    let hl = crate::spatial::skew(alpha) + crate::spatial::skew(w) * crate::spatial::skew(w);
    let ha = crate::spatial::skew(&(u.cross(w) - a.lin));
    p.fixed_view_mut::<3, 3>(0, 1).copy_from(&hl);
    p.fixed_view_mut::<3, 3>(3, 1).copy_from(&ha);
    let l = |x: &Vector3<f64>| {
        nalgebra::SMatrix::<f64, 3, 6>::new(
            x.x, x.y, 0.0, x.z, 0.0, 0.0, 0.0, x.x, x.y, 0.0, x.z, 0.0, 0.0, 0.0, 0.0, x.x, x.y, x.z,
        )
    };
    let inert = l(alpha) + crate::spatial::skew(w) * l(w);
    p.fixed_view_mut::<3, 6>(3, 4).copy_from(&inert);
    p
}

/// Applies `m ×*` to each column of a 6×10 force matrix.
#[inline(always)]
fn cross_force_columns(m: &Motion, p: &SMatrix<f64, 6, PARAMS_PER_BODY>) -> SMatrix<f64, 6, PARAMS_PER_BODY> {
    let mut out = SMatrix::<f64, 6, PARAMS_PER_BODY>::zeros();
    for c in 0..PARAMS_PER_BODY {
        let f = Force {
            lin: Vector3::new(p[(0, c)], p[(1, c)], p[(2, c)]),
            ang: Vector3::new(p[(3, c)], p[(4, c)], p[(5, c)]),
        };
        let g = m.cross_force(&f);
        out.fixed_view_mut::<6, 1>(0, c).copy_from(&g.to_vector());
    }
    out
}

/// Slotine–Li regressor into `ws.y`; returns the view of the requested columns
/// (`n × 10n`, `n × 11n` or `n × 12n`).
///
/// Real-time: allocation-free.
pub fn regressor<'w>(
    model: &Model,
    ws: &'w mut Workspace,
    q: &[f64],
    qd: &[f64],
    qd_r: &[f64],
    qdd_r: &[f64],
    friction: FrictionColumns,
) -> Result<DMatrixView<'w, f64>> {
    check(model, ws, &[("q", q), ("qd", qd), ("qd_r", qd_r), ("qdd_r", qdd_r)])?;
    let n = model.nv();
    body_placements(model, ws, q);
    let joints = &model.joints()[..n];
    let li_m_i = &ws.li_m_i[..n];
    let o_m_i = &ws.o_m_i[..n];
    let s = &mut ws.s_world[..n];
    let phi = &mut ws.phi[..n];
    let same_reference = qd == qd_r;
    let mut v_p = Motion::zero();
    let mut vr_p = Motion::zero();
    let mut ar_p = Motion::new(-model.gravity(), Vector3::zeros());
    for i in 0..n {
        let joint = &joints[i];
        let x = &li_m_i[i];
        let vi = x.act_inv_motion(&v_p) + joint.motion(qd[i]);
        let vjr = joint.motion(qd_r[i]);
        let vri = x.act_inv_motion(&vr_p) + vjr;
        let ari = x.act_inv_motion(&ar_p) + joint.motion(qdd_r[i]) + vi.cross(&vjr);
        let local = if same_reference {
            // q̇_r = q̇: B(v) v = v ×* I v
            phi_newton_euler(&ari, &vi)
        } else {
            phi_inertia(&ari)
                + (cross_force_columns(&vi, &phi_inertia(&vri)) - phi_inertia(&vi.cross(&vri))
                    + cross_force_columns(&vri, &phi_inertia(&vi)))
                    * 0.5
        };
        phi[i] = local;
        let o = &o_m_i[i];
        s[i] = joint.subspace_in(o);
        v_p = vi;
        vr_p = vri;
        ar_p = ari;
    }
    let rows = ws.y.nrows();
    let y = ws.y.as_mut_slice(); // column-major, `rows` = n
    y.fill(0.0);
    for i in 0..n {
        let p: &[f64; 6 * PARAMS_PER_BODY] = phi[i].as_slice().try_into().expect("6 × 10");
        for k in 0..=i {
            // S_kᵀ ᵏX_i* Φ_i = (ⁱX_k S_k)ᵀ Φ_i: bring S_k into body i's frame
            let sk = o_m_i[i].act_inv_motion(&s[k]);
            let sk = [sk.lin.x, sk.lin.y, sk.lin.z, sk.ang.x, sk.ang.y, sk.ang.z];
            // mass and first-moment columns are full
            for c in 0..4 {
                let col = &p[6 * c..6 * c + 6];
                let dot =
                    sk[0] * col[0] + sk[1] * col[1] + sk[2] * col[2] + sk[3] * col[3] + sk[4] * col[4] + sk[5] * col[5];
                y[(PARAMS_PER_BODY * i + c) * rows + k] = dot;
            }
            // rotational-inertia columns have no linear part (I_o only enters the moment)
            for c in 4..PARAMS_PER_BODY {
                let col = &p[6 * c..6 * c + 6];
                y[(PARAMS_PER_BODY * i + c) * rows + k] = sk[3] * col[3] + sk[4] * col[4] + sk[5] * col[5];
            }
        }
    }
    let y = &mut ws.y;
    let base = PARAMS_PER_BODY * n;
    let cols = match friction {
        FrictionColumns::None => base,
        FrictionColumns::Viscous => base + n,
        FrictionColumns::ViscousCoulomb => base + 2 * n,
    };
    if cols > base {
        for k in 0..n {
            y[(k, base + k)] = qd[k];
        }
    }
    if cols > base + n {
        for k in 0..n {
            y[(k, base + n + k)] = joints[k].friction().sign.eval(qd[k]);
        }
    }
    Ok(ws.y.columns(0, cols))
}

/// The parameter vector `π` of a model: `10n` inertial parameters (Pinocchio's order per body), then
/// optionally `n` viscous and `n` Coulomb coefficients, matching [`regressor`]'s columns.
pub fn dynamic_params(model: &Model, friction: FrictionColumns) -> DVector<f64> {
    let n = model.nv();
    let extra = match friction {
        FrictionColumns::None => 0,
        FrictionColumns::Viscous => n,
        FrictionColumns::ViscousCoulomb => 2 * n,
    };
    let mut pi = DVector::zeros(PARAMS_PER_BODY * n + extra);
    for (i, b) in model.bodies().iter().enumerate() {
        pi.rows_mut(PARAMS_PER_BODY * i, PARAMS_PER_BODY).copy_from_slice(&b.to_dynamic_params());
    }
    if extra >= n {
        for (i, j) in model.joints().iter().enumerate() {
            pi[PARAMS_PER_BODY * n + i] = j.friction().viscous;
        }
    }
    if extra == 2 * n {
        for (i, j) in model.joints().iter().enumerate() {
            pi[PARAMS_PER_BODY * n + n + i] = j.friction().coulomb;
        }
    }
    pi
}

/// A copy of `model` holding the parameters `pi` (e.g. an adaptive controller's estimate). `pi` has
/// `10n`, `11n` or `12n` entries as produced by [`dynamic_params`]. The estimate need not be physically
/// consistent (no mass or inertia checks), but it must be finite.
pub fn model_with_params(model: &Model, pi: &[f64]) -> Result<Model> {
    let n = model.nv();
    let base = PARAMS_PER_BODY * n;
    if pi.len() != base && pi.len() != base + n && pi.len() != base + 2 * n {
        return Err(crate::Error::SizeMismatch { what: "pi (10n, 11n or 12n)", expected: base, actual: pi.len() });
    }
    crate::error::check_finite("pi", pi)?;
    let mut out = model.clone();
    for i in 0..n {
        let mut p = [0.0; PARAMS_PER_BODY];
        p.copy_from_slice(&pi[PARAMS_PER_BODY * i..PARAMS_PER_BODY * (i + 1)]);
        out.bodies[i] = crate::spatial::Inertia::from_dynamic_params(&p);
    }
    if pi.len() >= base + n {
        for i in 0..n {
            out.joints[i].friction.viscous = pi[base + i];
        }
    }
    if pi.len() == base + 2 * n {
        for i in 0..n {
            out.joints[i].friction.coulomb = pi[base + n + i];
        }
    }
    Ok(out)
}
