//! Recursive Newton–Euler algorithm (Featherstone, *Rigid Body Dynamics Algorithms*, §5.3, Table 5.1).
//!
//! `τ = M(q) q̈ + C(q, q̇) q̇ + g(q)` in O(n), gravity entering as the base acceleration `a₀ = −g`:
//!
//! forward, `i = 1..n`:  `v_i = ⁱX_λ v_λ + S_i q̇_i`,
//! `a_i = ⁱX_λ a_λ + S_i q̈_i + v_i × S_i q̇_i`,  `f_i = I_i a_i + v_i ×* I_i v_i`;
//!
//! backward, `i = n..1`:  `τ_i = S_iᵀ f_i`,  `f_λ += ^λX_i* f_i`.
//!
//! [`nle`] is `rnea(q, q̇, 0) = C(q, q̇) q̇ + g(q)`. Gravity alone has a cheaper algorithm in
//! [`gravity`](crate::gravity).

use super::check;
use crate::error::Result;
use crate::model::Model;
use crate::spatial::Motion;
use crate::workspace::Workspace;
use nalgebra::DVector;

/// Inverse dynamics `τ = M q̈ + C q̇ + g` into `ws.tau`.
///
/// Real-time: allocation-free.
pub fn rnea<'w>(model: &Model, ws: &'w mut Workspace, q: &[f64], qd: &[f64], qdd: &[f64]) -> Result<&'w DVector<f64>> {
    check(model, ws, &[("q", q), ("qd", qd), ("qdd", qdd)])?;
    forward_pass(model, ws, q, qd, Some(qdd));
    backward_pass(model, ws, false);
    Ok(&ws.tau)
}

/// Nonlinear effects `C(q, q̇) q̇ + g(q)` (= `rnea(q, q̇, 0)`) into `ws.nle`.
///
/// Real-time: allocation-free.
pub fn nle<'w>(model: &Model, ws: &'w mut Workspace, q: &[f64], qd: &[f64]) -> Result<&'w DVector<f64>> {
    check(model, ws, &[("q", q), ("qd", qd)])?;
    forward_pass(model, ws, q, qd, None);
    backward_pass(model, ws, true);
    Ok(&ws.nle)
}

/// Forward pass: placements, velocities, accelerations and body forces.
#[inline(always)]
fn forward_pass(model: &Model, ws: &mut Workspace, q: &[f64], qd: &[f64], qdd: Option<&[f64]>) {
    let n = model.nv();
    let joints = &model.joints()[..n];
    let bodies = &model.bodies()[..n];
    let (li_m_i, v, a, f) = (&mut ws.li_m_i[..n], &mut ws.v[..n], &mut ws.a[..n], &mut ws.f[..n]);
    let mut v_parent = Motion::zero();
    let mut a_parent = Motion::new(-model.gravity(), nalgebra::Vector3::zeros());
    for i in 0..n {
        let joint = &joints[i];
        let x = joint.local_placement(q[i]);
        let vj = joint.motion(qd[i]);
        let vi = x.act_inv_motion(&v_parent) + vj;
        let mut ai = x.act_inv_motion(&a_parent) + vi.cross(&vj);
        if let Some(qdd) = qdd {
            ai = ai + joint.motion(qdd[i]);
        }
        let inertia = &bodies[i];
        f[i] = inertia.apply(&ai) + vi.cross_force(&inertia.apply(&vi));
        li_m_i[i] = x;
        v[i] = vi;
        a[i] = ai;
        v_parent = vi;
        a_parent = ai;
    }
}

/// Backward pass: joint torques, accumulating body forces toward the base.
#[inline(always)]
fn backward_pass(model: &Model, ws: &mut Workspace, into_nle: bool) {
    let n = model.nv();
    let joints = &model.joints()[..n];
    let out = if into_nle { ws.nle.as_mut_slice() } else { ws.tau.as_mut_slice() };
    let (li_m_i, f) = (&ws.li_m_i[..n], &mut ws.f[..n]);
    let out = &mut out[..n];
    for i in (0..n).rev() {
        out[i] = joints[i].project(&f[i]);
        if i > 0 {
            let fp = li_m_i[i].act_force(&f[i]);
            f[i - 1] += fp;
        }
    }
}
