//! The inertial checks of a URDF link (see the module doc of [`super`]).

use super::{pose, LoadWarning};
use crate::error::{Error, Result};
use crate::spatial::Inertia;
use nalgebra::{Matrix3, SymmetricEigen};

/// A link's `<inertial>` as written: mass (kg) and rotational inertia about the COM in the inertial frame
/// (kg·m²); every value must be finite.
pub(super) fn raw_inertial(link: &urdf_rs::Link) -> Result<(f64, Matrix3<f64>)> {
    let inertial = &link.inertial;
    let m = inertial.mass.value;
    let i = &inertial.inertia;
    let vals = [m, i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz];
    if let Some(bad) = vals.iter().find(|v| !v.is_finite()) {
        return Err(Error::InvalidInertia { link: link.name.clone(), reason: format!("non-finite value {bad}") });
    }
    Ok((m, Matrix3::new(i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz)))
}

/// Validates the `<inertial>` of a moving link; `None` when it has none (all zero).
///
/// Refused: a negative mass, a principal moment below `-tol`, and (under `strict`) a triangle-inequality
/// violation beyond `tol`, with `tol = 1e-9 Σ|I_k|` (rounding of the printed values). Accepted: zero mass
/// with a rotational inertia; a triangle violation without `strict` adds a warning.
pub(super) fn moving_link_inertia(
    link: &urdf_rs::Link,
    strict: bool,
    warnings: &mut Vec<LoadWarning>,
) -> Result<Option<Inertia>> {
    let (m, i_c) = raw_inertial(link)?;
    if m == 0.0 && i_c.iter().all(|v| *v == 0.0) {
        return Ok(None);
    }
    if m < 0.0 {
        return Err(Error::NonPositiveMass { link: link.name.clone(), mass: m });
    }
    let mut eig: Vec<f64> = SymmetricEigen::new(i_c).eigenvalues.iter().copied().collect();
    eig.sort_by(f64::total_cmp);
    let tol = 1e-9 * eig.iter().map(|v| v.abs()).sum::<f64>().max(1e-300);
    let (a, b, c) = (eig[0], eig[1], eig[2]);
    if a < -tol {
        return Err(Error::InvalidInertia {
            link: link.name.clone(),
            reason: format!("principal moments ({a:.6e}, {b:.6e}, {c:.6e}) must be ≥ 0"),
        });
    }
    if c > a + b + tol {
        if strict {
            return Err(Error::InvalidInertia {
                link: link.name.clone(),
                reason: format!("principal moments ({a:.6e}, {b:.6e}, {c:.6e}) violate the triangle inequality (refused under --strict-inertia)"),
            });
        }
        warnings.push(LoadWarning::TriangleInequality { link: link.name.clone(), moments: [a, b, c] });
    }
    let com_frame = pose(&link.inertial.origin);
    // Inertia given about the COM in the inertial frame: rotate into the link frame.
    let r = com_frame.rotation;
    Ok(Some(Inertia::from_com(m, com_frame.translation, r * i_c * r.transpose())))
}
