//! Coriolis matrix `C(q, q̇)` of the Christoffel-symbol factorization, in O(n²).
//!
//! `C_ij = Σ_k Γ_ijk q̇_k` with `Γ_ijk = ½ (∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i)`, computed without
//! differentiating `M` by the body-level factorization of Echeandia & Wensing, "Numerical Methods to
//! Compute the Coriolis Matrix and Christoffel Symbols for Rigid-Body Systems" (J. Comput. Nonlinear Dyn.,
//! 2021): `C = Σ_i J_iᵀ (I_i J̇_i + B_i(v_i) J_i)` with
//! `B(v) = ½ (v×* I − I v× + (I v)×̄)`. In world coordinates `Ṡ_j = v_j × S_j` and, with the composites
//! `I^c_m = Σ_{i ⪰ m} I_i`, `B^c_m = Σ_{i ⪰ m} B_i`, entry `C_kj = S_kᵀ (I^c_m Ṡ_j + B^c_m S_j)` where `m`
//! is the deeper of `k` and `j`. Hence `C q̇ + g = nle` and `Ṁ = C + Cᵀ` (`Ṁ − 2C` is skew-symmetric).

use super::check;
use super::kinematics::body_placements;
use crate::error::Result;
use crate::model::Model;
use crate::spatial::{force_cross_bar, force_cross_matrix, motion_cross_matrix, Motion};
use crate::workspace::Workspace;
use nalgebra::DMatrix;

/// Coriolis matrix `C(q, q̇)` into `ws.c`.
///
/// Real-time: allocation-free.
pub fn coriolis<'w>(model: &Model, ws: &'w mut Workspace, q: &[f64], qd: &[f64]) -> Result<&'w DMatrix<f64>> {
    check(model, ws, &[("q", q), ("qd", qd)])?;
    let n = model.nv();
    body_placements(model, ws, q);
    let joints = &model.joints[..n];
    let bodies = &model.bodies[..n];
    let o_m_i = &ws.o_m_i[..n];
    let s = &mut ws.s_world[..n];
    let sdot = &mut ws.sdot_world[..n];
    let ic = &mut ws.mat6_a[..n];
    let bc = &mut ws.mat6_b[..n];
    // forward: world motion subspaces, velocities, their derivatives; body I_i and B_i(v_i)
    let mut v_parent = Motion::zero();
    for i in 0..n {
        let si = o_m_i[i].act_motion(&joints[i].subspace());
        let vi = v_parent.add_scaled(&si, qd[i]);
        s[i] = si;
        sdot[i] = vi.cross(&si);
        let inertia = bodies[i].transformed(&o_m_i[i]);
        let im = inertia.matrix();
        let h = inertia.apply(&vi);
        ic[i] = im;
        bc[i] = (force_cross_matrix(&vi) * im - im * motion_cross_matrix(&vi) + force_cross_bar(&h)) * 0.5;
        v_parent = vi;
    }
    // backward: composites
    for i in (0..n.saturating_sub(1)).rev() {
        let (head, tail) = ic.split_at_mut(i + 1);
        head[i] += tail[0];
        let (head, tail) = bc.split_at_mut(i + 1);
        head[i] += tail[0];
    }
    let c = &mut ws.c;
    for m in 0..n {
        let sm = s[m].to_vector();
        let fm = ic[m] * sdot[m].to_vector() + bc[m] * sm;
        // column m above and on the diagonal: k ⪯ m
        for k in 0..=m {
            c[(k, m)] = s[k].to_vector().dot(&fm);
        }
        // row m left of the diagonal: j ≺ m, C_mj = (I^c_m S_m)ᵀ Ṡ_j + (B^cᵀ_m S_m)ᵀ S_j
        let ics = ic[m] * sm;
        let bts = bc[m].tr_mul(&sm);
        for j in 0..m {
            c[(m, j)] = ics.dot(&sdot[j].to_vector()) + bts.dot(&s[j].to_vector());
        }
    }
    Ok(&ws.c)
}
