//! The algorithms, one per file. Each writes into a [`Workspace`] and is
//! allocation-free.

pub mod aba;
pub mod coriolis;
pub mod crba;
pub mod energy;
pub mod forward_dynamics;
pub mod friction;
pub mod gravity;
pub mod jacobian;
pub mod kinematics;
pub mod regressor;
pub mod rnea;

use crate::error::{check_len, Error, Result};
use crate::model::Model;
use crate::workspace::Workspace;

/// Checks that the workspace was made for this model and that each named vector has length n.
#[inline]
pub(crate) fn check(model: &Model, ws: &Workspace, vectors: &[(&'static str, &[f64])]) -> Result<()> {
    if !ws.fits(model) {
        return Err(Error::SizeMismatch {
            what: "workspace (made for another model)",
            expected: model.nv(),
            actual: ws.nv(),
        });
    }
    for (what, x) in vectors {
        check_len(what, x, model.nv())?;
    }
    Ok(())
}
