//! Articulated-body algorithm (Featherstone §7.3, Table 7.1): forward dynamics in O(n).
//!
//! `q̈ = (M(q) + diag(armature))⁻¹ (τ − C(q, q̇) q̇ − g(q))`, gravity entering as `a₀ = −g`:
//!
//! 1. forward: `v_i`, bias `c_i = v_i × S_i q̇_i`, `I^A_i = I_i`, `p^A_i = v_i ×* I_i v_i`;
//! 2. backward: `U_i = I^A_i S_i`, `D_i = S_iᵀ U_i + armature_i`, `u_i = τ_i − S_iᵀ p^A_i`,
//!    `I^a = I^A_i − U_i U_iᵀ / D_i`, `p^a = p^A_i + I^a c_i + U_i u_i / D_i`,
//!    `I^A_λ += ^λX_i* I^a ⁱX_λ`, `p^A_λ += ^λX_i* p^a`;
//! 3. forward: `a'_i = ⁱX_λ a_λ + c_i`, `q̈_i = (u_i − U_iᵀ a'_i) / D_i`, `a_i = a'_i + S_i q̈_i`.
//!
//! The armature (reflected rotor inertia) is the model's drive armature, as in Pinocchio; rigid-body
//! comparisons use a model whose armature is zero.

use super::check;
use crate::error::Result;
use crate::model::Model;
use crate::spatial::{skew, Force, Motion, Se3};
use crate::workspace::Workspace;
use nalgebra::{DVector, Matrix3, Matrix6};

/// Forward dynamics `q̈` for torques `tau` into `ws.qdd` (no friction; see
/// [`forward_dynamics`](crate::forward_dynamics) for the plant's full model).
///
/// Real-time: allocation-free.
pub fn aba<'w>(model: &Model, ws: &'w mut Workspace, q: &[f64], qd: &[f64], tau: &[f64]) -> Result<&'w DVector<f64>> {
    check(model, ws, &[("q", q), ("qd", qd), ("tau", tau)])?;
    let n = model.nv();
    let joints = &model.joints()[..n];
    let bodies = &model.bodies()[..n];
    let li_m_i = &mut ws.li_m_i[..n];
    let v = &mut ws.v[..n];
    let bias = &mut ws.bias[..n];
    let ia = &mut ws.mat6_a[..n];
    let pa = &mut ws.pa[..n];
    let uu = &mut ws.vec6[..n];
    let d = &mut ws.d[..n];
    let u = &mut ws.u[..n];
    let a = &mut ws.a[..n];
    let qdd = &mut ws.qdd.as_mut_slice()[..n];

    // 1. velocities, bias accelerations, rigid-body inertias and bias forces
    let mut v_parent = Motion::zero();
    for i in 0..n {
        let joint = &joints[i];
        let x = joint.local_placement(q[i]);
        let vj = joint.motion(qd[i]);
        let vi = x.act_inv_motion(&v_parent) + vj;
        bias[i] = vi.cross(&vj);
        let inertia = &bodies[i];
        ia[i] = inertia.matrix();
        pa[i] = vi.cross_force(&inertia.apply(&vi));
        li_m_i[i] = x;
        v[i] = vi;
        v_parent = vi;
    }
    // 2. articulated inertias, backward
    for i in (0..n).rev() {
        let joint = &joints[i];
        let s = joint.subspace().to_vector();
        let ui = ia[i] * s;
        let di = s.dot(&ui) + joint.drive().armature;
        let u_i = tau[i] - s.dot(&pa[i].to_vector());
        uu[i] = ui;
        d[i] = di;
        u[i] = u_i;
        if i > 0 {
            let inv_d = 1.0 / di;
            let i_a = ia[i] - ui * ui.transpose() * inv_d;
            let p_a = pa[i].to_vector() + i_a * bias[i].to_vector() + ui * (u_i * inv_d);
            let x = &li_m_i[i];
            let to_parent = congruence_to_parent(x, &i_a);
            ia[i - 1] += to_parent;
            let fp = x.act_force(&Force::from_vector(&p_a));
            pa[i - 1] += fp;
        }
    }
    // 3. accelerations, forward
    let mut a_parent = Motion::new(-model.gravity(), nalgebra::Vector3::zeros());
    for i in 0..n {
        let joint = &joints[i];
        let ai = li_m_i[i].act_inv_motion(&a_parent) + bias[i];
        let qddi = (u[i] - uu[i].dot(&ai.to_vector())) / d[i];
        let ai = ai + joint.motion(qddi);
        qdd[i] = qddi;
        a[i] = ai;
        a_parent = ai;
    }
    Ok(&ws.qdd)
}

/// `^λX_i* I ⁱX_λ` for a symmetric 6×6 inertia `I = [[A, B], [Bᵀ, C]]` (linear rows first), computed
/// by blocks: with `A' = R A Rᵀ`, `B' = R B Rᵀ`, `C' = R C Rᵀ` and `P = [p]×`,
/// the result is `[[A', B' − A'P], [·, C' − P A' P + P B' + (P B')ᵀ]]`.
#[inline(always)]
pub(crate) fn congruence_to_parent(x: &Se3, m: &Matrix6<f64>) -> Matrix6<f64> {
    let r = &x.rotation;
    let a: Matrix3<f64> = m.fixed_view::<3, 3>(0, 0).into_owned();
    let b: Matrix3<f64> = m.fixed_view::<3, 3>(0, 3).into_owned();
    let c: Matrix3<f64> = m.fixed_view::<3, 3>(3, 3).into_owned();
    let a1 = r * a * r.transpose();
    let b1 = r * b * r.transpose();
    let c1 = r * c * r.transpose();
    let p = skew(&x.translation);
    let ap = a1 * p;
    let nb = b1 - ap;
    let pb = p * b1;
    let nc = c1 - p * ap + pb + pb.transpose();
    let mut out = Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&a1);
    out.fixed_view_mut::<3, 3>(0, 3).copy_from(&nb);
    out.fixed_view_mut::<3, 3>(3, 0).copy_from(&nb.transpose());
    out.fixed_view_mut::<3, 3>(3, 3).copy_from(&nc);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn block_congruence_equals_matrix_product() {
        let x = Se3::from_xyz_rpy([0.3, -0.7, 0.2], [0.5, 0.1, -1.2]);
        let base = Matrix6::from_fn(|i, j| ((i * 7 + j * 3) % 11) as f64 * 0.1 + if i == j { 3.0 } else { 0.0 });
        let sym = base + base.transpose();
        // force transform X* = (motion transform of x⁻¹)ᵀ
        let xf = x.inverse().motion_matrix().transpose();
        let expected = xf * sym * xf.transpose();
        assert_relative_eq!(congruence_to_parent(&x, &sym), expected, epsilon = 1e-12);
    }
}
