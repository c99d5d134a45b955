//! Mechanical energy: kinetic `T = ½ q̇ᵀ (M(q) + diag(armature)) q̇` and potential
//! `U(q) = −Σ_i m_i gᵀ c_i(q)` (world centres of mass), so that `d(T + U)/dt = q̇ᵀ (τ − τ_f)`.

use super::check;
use super::kinematics::body_placements;
use crate::error::Result;
use crate::model::Model;
use crate::workspace::Workspace;

/// Kinetic energy (J) from body velocities: `T = Σ ½ v_iᵀ I_i v_i + ½ Σ armature_j q̇_j²`.
///
/// Real-time: allocation-free.
pub fn kinetic_energy(model: &Model, ws: &mut Workspace, q: &[f64], qd: &[f64]) -> Result<f64> {
    check(model, ws, &[("q", q), ("qd", qd)])?;
    let n = model.nv();
    let mut v_p = crate::spatial::Motion::zero();
    let mut t = 0.0;
    for i in 0..n {
        let joint = &model.joints()[i];
        let x = joint.local_placement(q[i]);
        let vi = x.act_inv_motion(&v_p) + joint.motion(qd[i]);
        t += 0.5 * vi.dot(&model.bodies()[i].apply(&vi)) + 0.5 * joint.drive().armature * qd[i] * qd[i];
        v_p = vi;
    }
    Ok(t)
}

/// Potential energy (J) in the gravity field, zero at the base origin.
///
/// Real-time: allocation-free.
pub fn potential_energy(model: &Model, ws: &mut Workspace, q: &[f64]) -> Result<f64> {
    check(model, ws, &[("q", q)])?;
    body_placements(model, ws, q);
    let mut u = 0.0;
    for (o, b) in ws.o_m_i.iter().zip(model.bodies()) {
        let first_moment = o.rotation * b.h + o.translation * b.mass;
        u -= model.gravity().dot(&first_moment);
    }
    Ok(u)
}
