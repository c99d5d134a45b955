//! Forward kinematics: `world_M_i = world_M_λ · λ_M_i(q_i)` for every body and
//! `world_M_f = world_M_i(f) · i_M_f` for every frame.

use super::check;
use crate::error::Result;
use crate::model::Model;
use crate::spatial::Se3;
use crate::workspace::Workspace;

/// Placements of every body (`ws.o_m_i`) and frame (`ws.o_m_f`) for configuration `q`.
///
/// Real-time: allocation-free.
pub fn forward_kinematics(model: &Model, ws: &mut Workspace, q: &[f64]) -> Result<()> {
    check(model, ws, &[("q", q)])?;
    body_placements(model, ws, q);
    for (o_m_f, frame) in ws.o_m_f.iter_mut().zip(model.frames()) {
        *o_m_f = match frame.parent() {
            Some(b) => ws.o_m_i[b].compose(frame.placement()),
            None => *frame.placement(),
        };
    }
    Ok(())
}

/// Body placements only (`ws.li_m_i`, `ws.o_m_i`); inputs already checked.
#[inline(always)]
pub(crate) fn body_placements(model: &Model, ws: &mut Workspace, q: &[f64]) {
    let n = model.nv();
    let joints = &model.joints()[..n];
    let (li, oi) = (&mut ws.li_m_i[..n], &mut ws.o_m_i[..n]);
    let mut parent = Se3::identity();
    for i in 0..n {
        let x = joints[i].local_placement(q[i]);
        let o = if i == 0 { x } else { parent.compose(&x) };
        li[i] = x;
        oi[i] = o;
        parent = o;
    }
}

/// World placement of one frame; needs [`forward_kinematics`] (or any algorithm that fills `ws.o_m_i`)
/// to have run for the same `q`.
pub fn frame_placement(model: &Model, ws: &Workspace, frame: usize) -> Se3 {
    let f = &model.frames()[frame];
    match f.parent() {
        Some(b) => ws.o_m_i[b].compose(f.placement()),
        None => *f.placement(),
    }
}
