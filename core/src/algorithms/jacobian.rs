//! Geometric Jacobian of a frame and the drift term `J̇(q, q̇) q̇`, world-aligned at the frame origin
//! (Pinocchio's LOCAL_WORLD_ALIGNED), linear rows first.
//!
//! Column `j ⪯ i(f)`: `J_j = [a_j × (p_f − p_j); a_j]` for a revolute joint with world axis `a_j` at
//! `p_j`, `[a_j; 0]` for a prismatic one, so `[ṗ_f; ω_f] = J(q) q̇`. `J̇ q̇ = [p̈_f; ω̇_f]` at `q̈ = 0`:
//! with the body's spatial acceleration `a_b` (no gravity, `q̈ = 0`) and velocity `v_b` in body
//! coordinates and `r` the frame origin in the body, `p̈_f = R_b (a_b,lin + a_b,ang × r + ω_b × ṗ_r)`.

use super::check;
use super::kinematics::body_placements;
use crate::error::{Error, Result};
use crate::model::Model;
use crate::spatial::Motion;
use crate::workspace::Workspace;
use nalgebra::{DMatrix, Vector3, Vector6};

fn frame_checked(model: &Model, frame: usize) -> Result<()> {
    if frame < model.frames().len() {
        Ok(())
    } else {
        Err(Error::UnknownFrame { frame: format!("#{frame}") })
    }
}

/// Frame Jacobian (6 × n) into `ws.jacobian`; also fills `ws.o_m_i`.
///
/// Real-time: allocation-free.
pub fn frame_jacobian<'w>(model: &Model, ws: &'w mut Workspace, q: &[f64], frame: usize) -> Result<&'w DMatrix<f64>> {
    check(model, ws, &[("q", q)])?;
    frame_checked(model, frame)?;
    body_placements(model, ws, q);
    let f = &model.frames()[frame];
    let jac = &mut ws.jacobian;
    jac.fill(0.0);
    if let Some(b) = f.parent() {
        let p_f = ws.o_m_i[b].transform_point(&f.placement().translation);
        for j in 0..=b {
            let s = model.joints()[j].subspace_in(&ws.o_m_i[j]);
            // velocity of the point p_f: v_O + ω × p_f
            let lin = s.lin + s.ang.cross(&p_f);
            jac.fixed_view_mut::<3, 1>(0, j).copy_from(&lin);
            jac.fixed_view_mut::<3, 1>(3, j).copy_from(&s.ang);
        }
    }
    Ok(&ws.jacobian)
}

/// `J̇(q, q̇) q̇` of a frame (world-aligned, linear first) into `ws.jdot_qd`.
///
/// Real-time: allocation-free.
pub fn frame_jacobian_dot_qd<'w>(
    model: &Model,
    ws: &'w mut Workspace,
    q: &[f64],
    qd: &[f64],
    frame: usize,
) -> Result<&'w Vector6<f64>> {
    check(model, ws, &[("q", q), ("qd", qd)])?;
    frame_checked(model, frame)?;
    body_placements(model, ws, q);
    let f = &model.frames()[frame];
    let Some(b) = f.parent() else {
        ws.jdot_qd = Vector6::zeros();
        return Ok(&ws.jdot_qd);
    };
    let mut v_p = Motion::zero();
    let mut a_p = Motion::zero();
    for i in 0..=b {
        let joint = &model.joints()[i];
        let x = &ws.li_m_i[i];
        let vj = joint.motion(qd[i]);
        let vi = x.act_inv_motion(&v_p) + vj;
        let ai = x.act_inv_motion(&a_p) + vi.cross(&vj);
        v_p = vi;
        a_p = ai;
    }
    let r: &Vector3<f64> = &f.placement().translation;
    let v_pt = v_p.lin + v_p.ang.cross(r);
    let acc = a_p.lin + a_p.ang.cross(r) + v_p.ang.cross(&v_pt);
    let rot = &ws.o_m_i[b].rotation;
    let lin = rot * acc;
    let ang = rot * a_p.ang;
    ws.jdot_qd = Vector6::new(lin.x, lin.y, lin.z, ang.x, ang.y, ang.z);
    Ok(&ws.jdot_qd)
}
