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
use crate::spatial::{skew, Inertia, Motion};
use crate::workspace::Workspace;
use nalgebra::{DMatrix, Matrix3, Vector3};

/// Coriolis matrix `C(q, q̇)` into `ws.c`.
///
/// Real-time: allocation-free.
pub fn coriolis<'w>(model: &Model, ws: &'w mut Workspace, q: &[f64], qd: &[f64]) -> Result<&'w DMatrix<f64>> {
    check(model, ws, &[("q", q), ("qd", qd)])?;
    let n = model.nv();
    body_placements(model, ws, q);
    let joints = &model.joints()[..n];
    let bodies = &model.bodies()[..n];
    let o_m_i = &ws.o_m_i[..n];
    let s = &mut ws.s_world[..n];
    let sdot = &mut ws.sdot_world[..n];
    let ic = &mut ws.ic[..n];
    let b_lin = &mut ws.h_sub[..n];
    let b_ang = &mut ws.mat3[..n];
    // forward: world motion subspaces, velocities, their derivatives; body I_i and B_i(v_i)
    let mut v_parent = Motion::zero();
    for i in 0..n {
        let si = joints[i].subspace_in(&o_m_i[i]);
        let vi = v_parent.add_scaled(&si, qd[i]);
        s[i] = si;
        sdot[i] = vi.cross(&si);
        let inertia = bodies[i].transformed(&o_m_i[i]);
        let (blin, bang) = christoffel_factor(&inertia, &vi);
        ic[i] = inertia;
        b_lin[i] = blin;
        b_ang[i] = bang;
        v_parent = vi;
    }
    // backward: composites I^c and B^c
    for i in (0..n.saturating_sub(1)).rev() {
        let (child_i, child_bl, child_ba) = (ic[i + 1], b_lin[i + 1], b_ang[i + 1]);
        ic[i] += child_i;
        b_lin[i] += child_bl;
        b_ang[i] += child_ba;
    }
    let c = &mut ws.c;
    for m in 0..n {
        // F_m = I^c_m Ṡ_m + B^c_m S_m, with B^c S = [−f × S_ω; B₂₂ S_ω]
        let sm = &s[m];
        let f = ic[m].apply(&sdot[m]);
        let fm_lin = f.lin - b_lin[m].cross(&sm.ang);
        let fm_ang = f.ang + b_ang[m] * sm.ang;
        for k in 0..=m {
            c[(k, m)] = s[k].lin.dot(&fm_lin) + s[k].ang.dot(&fm_ang);
        }
        // row m left of the diagonal: C_mj = (I^c_m S_m)ᵀ Ṡ_j + (B^cᵀ_m S_m)ᵀ S_j, B^cᵀ S = [0; f × S_v + B₂₂ᵀ S_ω]
        let ics = ic[m].apply(sm);
        let bts_ang = b_lin[m].cross(&sm.lin) + b_ang[m].tr_mul(&sm.ang);
        for j in 0..m {
            c[(m, j)] = ics.lin.dot(&sdot[j].lin) + ics.ang.dot(&sdot[j].ang) + bts_ang.dot(&s[j].ang);
        }
    }
    Ok(&ws.c)
}

/// The Christoffel factor `B(v) = ½ (v×* I − I v× + (I v)×̄)` of one body in block form. With
/// `v = [u; ω]`, `I = (m, h, I_o)` and `f = m u + ω × h` (the linear momentum), it is
/// `B = [[0, −[f]×], [0, B₂₂]]` with `B₂₂ = ½ (−([u]×[h]× + [h]×[u]×) + [ω]× I_o − I_o [ω]× − [I_o ω + h × u]×)`.
/// Returns `(f, B₂₂)`.
#[inline(always)]
fn christoffel_factor(inertia: &Inertia, v: &Motion) -> (Vector3<f64>, Matrix3<f64>) {
    let (u, w) = (&v.lin, &v.ang);
    let h = &inertia.h;
    let io = &inertia.i_o;
    let momentum = inertia.apply(v);
    // [u]×[h]× + [h]×[u]× = u hᵀ + h uᵀ − 2 (u·h) 1
    let uh = u * h.transpose();
    let sym = uh + uh.transpose() - Matrix3::identity() * (2.0 * u.dot(h));
    let wx = skew(w);
    let wio = wx * io;
    // [ω]× I_o − I_o [ω]× = W + Wᵀ with W = [ω]× I_o (I_o symmetric, [ω]× skew)
    let b22 = (-sym + wio + wio.transpose() - skew(&momentum.ang)) * 0.5;
    (momentum.lin, b22)
}
