//! Step 5 of loading a URDF, the final check: `M(q) + diag(armature)` positive definite.

use crate::error::{Error, Result};
use crate::model::Model;
use crate::workspace::Workspace;
use nalgebra::DMatrix;
use rand::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// Number of pseudo-random configurations, besides `q = 0`, at which [`check_mass_matrix`] factors M.
const MASS_MATRIX_SAMPLES: usize = 4;

/// Relative size below which a Cholesky pivot of `M + diag(armature)` counts as zero: a pivot must exceed
/// `1e-12 · max_i (M + diag(armature))_ii`. The bundled arms (tests/data/urdf) keep their smallest eigenvalue
/// of M above 4e-5 of the largest over 1000 random configurations; rounding of a dependent column leaves a
/// pivot of ~1e-16 of the scale.
const PIVOT_TOLERANCE: f64 = 1e-12;

/// Refuses a model whose `M(q) + diag(armature)` is not positive definite at `q = 0` (clamped into the
/// limits) or at [`MASS_MATRIX_SAMPLES`] pseudo-random configurations uniform within the limits (`[-π, π]`
/// for continuous and unlimited joints; a fixed seed, so the same configurations on every load).
///
/// The first Cholesky pivot that vanishes names the joint: its column of M is zero (no inertia about or
/// along its axis below it) or a combination of the columns before it. When that joint is the chain end and
/// its body has no inertial at all, the error is [`Error::MissingInertial`] naming `end_link`.
pub(crate) fn check_mass_matrix(model: &Model, end_link: &str) -> Result<()> {
    let n = model.nv();
    let mut ws = Workspace::new(model);
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(0x726d_635f_6d61_7373);
    let mut q = vec![0.0; n];
    for sample in 0..=MASS_MATRIX_SAMPLES {
        for (qi, j) in q.iter_mut().zip(model.joints()) {
            let (lo, hi) = (j.limits().lower, j.limits().upper);
            let (lo, hi) = if lo.is_finite() && hi.is_finite() && lo <= hi {
                (lo, hi)
            } else {
                (-std::f64::consts::PI, std::f64::consts::PI)
            };
            *qi = if sample == 0 { 0.0f64.clamp(lo, hi) } else { lo + (hi - lo) * rng.gen::<f64>() };
        }
        let mut a = crate::algorithms::crba::crba(model, &mut ws, &q)?.clone();
        for (k, j) in model.joints().iter().enumerate() {
            a[(k, k)] += j.drive().armature;
        }
        if let Some(k) = first_vanishing_pivot(&mut a) {
            let body = &model.bodies()[k];
            if k + 1 == n && body.mass <= 0.0 && body.i_o.iter().all(|v| *v == 0.0) {
                return Err(Error::MissingInertial { link: end_link.to_string() });
            }
            return Err(Error::SingularMassMatrix { joint: model.joints()[k].name().to_string() });
        }
    }
    Ok(())
}

/// Cholesky factorization `A = L Lᵀ` in place (lower triangle); the index of the first pivot that is not
/// above [`PIVOT_TOLERANCE`] times the largest diagonal entry, or `None` when `A` is positive definite.
fn first_vanishing_pivot(a: &mut DMatrix<f64>) -> Option<usize> {
    let n = a.nrows();
    let scale = (0..n).map(|i| a[(i, i)].abs()).fold(0.0, f64::max);
    let tol = PIVOT_TOLERANCE * scale;
    for k in 0..n {
        let d = a[(k, k)] - (0..k).map(|p| a[(k, p)] * a[(k, p)]).sum::<f64>();
        if d.is_nan() || d <= tol {
            return Some(k);
        }
        let l_kk = d.sqrt();
        a[(k, k)] = l_kk;
        for i in k + 1..n {
            let s = a[(i, k)] - (0..k).map(|p| a[(i, p)] * a[(k, p)]).sum::<f64>();
            a[(i, k)] = s / l_kk;
        }
    }
    None
}
