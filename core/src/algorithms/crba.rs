//! Composite-rigid-body algorithm for the joint-space inertia matrix `M(q)` (Featherstone §6.2), in the
//! world frame as Pinocchio does.
//!
//! With `S_i` and the composite inertia `I^c_i = Σ_{k ⪰ i} I_k` both in world coordinates,
//! `M_ji = M_ij = S_jᵀ I^c_i S_i` for every `j ⪯ i`. Column `i` equals `rnea(q, 0, e_i) − rnea(q, 0, 0)`.
//! The full symmetric matrix is returned (both triangles). Armature is not included: it belongs to the
//! drive, `M + diag(k_r² I_m)` is what [`forward_dynamics`](crate::forward_dynamics) inverts.

use super::check;
use super::kinematics::body_placements;
use crate::error::Result;
use crate::model::Model;
use crate::workspace::Workspace;
use nalgebra::DMatrix;

/// Mass matrix `M(q)` into `ws.m`.
///
/// Real-time: allocation-free.
pub fn crba<'w>(model: &Model, ws: &'w mut Workspace, q: &[f64]) -> Result<&'w DMatrix<f64>> {
    check(model, ws, &[("q", q)])?;
    let n = model.nv();
    body_placements(model, ws, q);
    let joints = &model.joints()[..n];
    let bodies = &model.bodies()[..n];
    let (o_m_i, s, ic) = (&ws.o_m_i[..n], &mut ws.s_world[..n], &mut ws.ic[..n]);
    for i in 0..n {
        s[i] = o_m_i[i].act_motion(&joints[i].subspace());
        ic[i] = bodies[i].transformed(&o_m_i[i]);
    }
    let m = &mut ws.m;
    for i in (0..n).rev() {
        if i + 1 < n {
            let child = ic[i + 1];
            ic[i] += child;
        }
        let f = ic[i].apply(&s[i]);
        for j in 0..=i {
            let mji = s[j].dot(&f);
            m[(j, i)] = mji;
            m[(i, j)] = mji;
        }
    }
    Ok(&ws.m)
}
