//! The layout of `π` and the regressor `Y` of the adaptive law.

use crate::error::{Error, Result};
use crate::model::Model;
use crate::workspace::{Workspace, PARAMS_PER_BODY};
use crate::{dynamic_params, regressor, FrictionColumns};
use nalgebra::DMatrix;

/// The layout of the parameter vector `π`: `10n` body parameters, then `n` viscous and `n` Coulomb
/// coefficients (with friction), then `n` armatures (with armature columns).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ParamLayout {
    /// Joints.
    pub n: usize,
    /// Whether `F_v`, `F_c` are estimated.
    pub friction: bool,
    /// Whether the armatures are estimated.
    pub armature: bool,
}

impl ParamLayout {
    /// Number of parameters `p`.
    pub fn len(&self) -> usize {
        PARAMS_PER_BODY * self.n + if self.friction { 2 * self.n } else { 0 } + if self.armature { self.n } else { 0 }
    }

    /// Whether there are no parameters (never for an arm).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Index of `F_v` of joint 0 (`F_c` follows `n` later), if estimated.
    pub fn friction_offset(&self) -> Option<usize> {
        self.friction.then_some(PARAMS_PER_BODY * self.n)
    }

    /// Index of the armature of joint 0, if estimated.
    pub fn armature_offset(&self) -> Option<usize> {
        self.armature.then_some(PARAMS_PER_BODY * self.n + if self.friction { 2 * self.n } else { 0 })
    }

    /// The regressor's friction columns.
    pub fn friction_columns(&self) -> FrictionColumns {
        if self.friction {
            FrictionColumns::ViscousCoulomb
        } else {
            FrictionColumns::None
        }
    }

    /// A name per parameter (`body3.m`, `body3.h_x`, `body3.I_xy`, `joint2.F_v`, `joint2.F_c`,
    /// `joint2.armature`; 1-based), for FMU outputs and logs.
    pub fn names(&self) -> Vec<String> {
        const BODY: [&str; PARAMS_PER_BODY] =
            ["m", "h_x", "h_y", "h_z", "I_xx", "I_xy", "I_yy", "I_xz", "I_yz", "I_zz"];
        let mut out: Vec<String> =
            (0..self.n).flat_map(|i| BODY.iter().map(move |b| format!("body{}.{b}", i + 1))).collect();
        if self.friction {
            out.extend((0..self.n).map(|i| format!("joint{}.F_v", i + 1)));
            out.extend((0..self.n).map(|i| format!("joint{}.F_c", i + 1)));
        }
        if self.armature {
            out.extend((0..self.n).map(|i| format!("joint{}.armature", i + 1)));
        }
        out
    }

    /// The parameters of `model` in this layout (what `π̂` starts from).
    pub fn params_of(&self, model: &Model) -> Vec<f64> {
        let mut pi = dynamic_params(model, self.friction_columns()).as_slice().to_vec();
        if self.armature {
            pi.extend(model.joints().iter().map(|j| j.drive().armature));
        }
        pi
    }
}

/// What the Slotine–Li regressor is evaluated at.
#[derive(Clone, Copy, Debug)]
pub struct RegressorInput<'a> {
    /// `q` (rad).
    pub q: &'a [f64],
    /// `q̇` (rad/s; the friction columns use it).
    pub qd: &'a [f64],
    /// `q̇_r` (rad/s).
    pub qd_r: &'a [f64],
    /// `q̈_r` (rad/s²).
    pub qdd_r: &'a [f64],
}

impl ParamLayout {
    /// The full regressor `Y` (`n × p`: body, friction and armature columns) into `y`, so that `Y π` is
    /// `M q̈_r + C q̇_r + g + F_v q̇ + F_c σ(q̇) + diag(armature) q̈_r` (the armature columns are
    /// `diag(q̈_r)`; entries off their diagonal stay as they are, zero in a matrix made for this).
    ///
    /// Real-time: allocation-free.
    pub fn regressor_into(
        &self,
        model: &Model,
        ws: &mut Workspace,
        x: &RegressorInput,
        y: &mut DMatrix<f64>,
    ) -> Result<()> {
        if y.nrows() != self.n || y.ncols() != self.len() {
            return Err(Error::SizeMismatch {
                what: "adaptive regressor columns",
                expected: self.len(),
                actual: y.ncols(),
            });
        }
        let yr = regressor(model, ws, x.q, x.qd, x.qd_r, x.qdd_r, self.friction_columns())?;
        let c = yr.ncols();
        y.columns_mut(0, c).copy_from(&yr);
        if let Some(off) = self.armature_offset() {
            for (i, a) in x.qdd_r.iter().enumerate() {
                y[(i, off + i)] = *a;
            }
        }
        Ok(())
    }
}
