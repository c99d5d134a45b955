//! Generalized gravity `g(q)` (= `rnea(q, 0, 0)`) by composite centres of mass, O(n).
//!
//! With gravity `g_i` expressed in body frame `i` (`g_i = ⁱR_λ g_λ`) and the mass `m̄_i` and first moment
//! `h̄_i` of the subtree of body `i` (`m̄_λ += m̄_i`, `h̄_λ += ^λR_i h̄_i + m̄_i ^λp_i`), the torque holding
//! the subtree is `g_i(q) = a_iᵀ (h̄_i × (−g_i))` for a revolute joint with axis `a_i` and
//! `g_i(q) = a_iᵀ (−m̄_i g_i)` for a prismatic one. This needs no velocities nor inertia tensors, which
//! makes it cheaper than RNEA with `q̇ = q̈ = 0`.

use super::check;
use crate::error::Result;
use crate::model::{JointKind, Model};
use crate::workspace::Workspace;
use nalgebra::DVector;

/// Gravity torques `g(q)` into `ws.g`.
///
/// Real-time: allocation-free.
pub fn gravity<'w>(model: &Model, ws: &'w mut Workspace, q: &[f64]) -> Result<&'w DVector<f64>> {
    check(model, ws, &[("q", q)])?;
    let n = model.nv();
    let joints = &model.joints()[..n];
    let bodies = &model.bodies()[..n];
    let li_m_i = &mut ws.li_m_i[..n];
    let g_local = &mut ws.g_local[..n];
    let h_sub = &mut ws.h_sub[..n];
    let m_sub = &mut ws.m_sub[..n];
    let out = &mut ws.g.as_mut_slice()[..n];
    // forward: placements and gravity in each body frame
    let mut g_parent = *model.gravity();
    for i in 0..n {
        let x = joints[i].local_placement(q[i]);
        g_parent = x.rotation.tr_mul(&g_parent);
        g_local[i] = g_parent;
        li_m_i[i] = x;
        h_sub[i] = bodies[i].h;
        m_sub[i] = bodies[i].mass;
    }
    // backward: subtree mass and first moment, torques
    for i in (0..n).rev() {
        let joint = &joints[i];
        out[i] = match joint.kind() {
            JointKind::Revolute => -joint.axis().dot(&h_sub[i].cross(&g_local[i])),
            JointKind::Prismatic => -m_sub[i] * joint.axis().dot(&g_local[i]),
        };
        if i > 0 {
            let x = &li_m_i[i];
            let h = x.rotation * h_sub[i] + x.translation * m_sub[i];
            h_sub[i - 1] += h;
            m_sub[i - 1] += m_sub[i];
        }
    }
    Ok(&ws.g)
}
