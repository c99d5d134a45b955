//! Joint friction torques of the whole arm: `τ_f,i(q̇_i) = F_v q̇_i + (F_c + (F_s − F_c) exp(−(q̇_i/v_s)²)) σ(q̇_i)`
//! per joint, the law of [`Friction::torque`](crate::Friction::torque) with each joint's data (URDF
//! `<dynamics>` or the robot file). The plant is `M q̈ + C q̇ + g + τ_f(q̇) = τ`
//! ([`forward_dynamics`](crate::forward_dynamics) uses this function).

use super::check;
use crate::error::Result;
use crate::model::Model;
use crate::workspace::Workspace;
use nalgebra::DVector;

/// `τ_f(q̇)` of every joint into `ws.tau_f`.
///
/// Real-time: allocation-free.
pub fn friction_torque<'w>(model: &Model, ws: &'w mut Workspace, qd: &[f64]) -> Result<&'w DVector<f64>> {
    check(model, ws, &[("qd", qd)])?;
    for ((o, j), &v) in ws.tau_f.iter_mut().zip(model.joints()).zip(qd) {
        *o = j.friction().torque(v);
    }
    Ok(&ws.tau_f)
}
