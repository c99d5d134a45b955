//! Forward dynamics of the plant: `q̈ = (M(q) + diag(armature))⁻¹ (τ − C(q, q̇) q̇ − g(q) − τ_f(q̇))`.
//!
//! Computed with the articulated-body algorithm ([`aba`](crate::aba)) on `τ − τ_f(q̇)` rather than by a
//! Cholesky factorization of `M`: ABA is O(n), needs neither `M` nor `C`, adds the armature exactly on
//! `D_i` (the same as `M + diag(armature)`), and for n = 6–7 it is faster than CRBA + RNEA + LLᵀ together.
//! Friction `τ_f` is [`friction_torque`](crate::friction_torque) (into `ws.tau_f`).

use super::check;
use crate::error::Result;
use crate::model::Model;
use crate::workspace::Workspace;
use nalgebra::DVector;

/// `q̈` of the full plant model (rigid body, armature, friction) into `ws.qdd`.
///
/// Real-time: allocation-free.
pub fn forward_dynamics<'w>(
    model: &Model,
    ws: &'w mut Workspace,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> Result<&'w DVector<f64>> {
    check(model, ws, &[("q", q), ("qd", qd), ("tau", tau)])?;
    super::friction::friction_torque(model, ws, qd)?;
    // τ − τ_f, in the scratch vector taken out of the workspace for the ABA call (no allocation)
    let mut net = std::mem::replace(&mut ws.scratch_n2, DVector::zeros(0));
    for (i, x) in net.iter_mut().enumerate() {
        *x = tau[i] - ws.tau_f[i];
    }
    let r = super::aba::aba(model, ws, q, qd, net.as_slice()).map(|_| ());
    ws.scratch_n2 = net;
    r?;
    Ok(&ws.qdd)
}
