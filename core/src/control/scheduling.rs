//! Gain scheduling on the dominant (diagonal) entry of the joint-space inertia:
//!
//! `s_i(q) = clamp((M_ii(q) + armature_i) / M̄_ii, S_MIN, S_MAX)`,
//!
//! with `M̄` the diagonal of `M + diag(armature)` averaged over sampled configurations (the same `M̄`
//! the PD-type default gains are scaled by, [`mean_inertia_diagonal`]). A PD-type law with fixed
//! `K_P = M̄ ω²` has the per-joint natural frequency `√(K_P,ii / M_ii(q))`, which moves with the
//! configuration (over the configurations [`defaults`](super::defaults) samples, the UR5's `M_11` ranges
//! over 0.31–2.5 × `M̄_11`, the Panda's `M_11` and `M_33` over 0.10–2.3 ×); multiplying `K_P` and `K_D` by `s_i(q)` keeps `ω_n` and `ζ` of each joint's diagonal
//! model at their design values (Spong, Hutchinson & Vidyasagar, *Robot Modeling and Control*,
//! independent joint control with the effective inertia; gain scheduling in the sense of Rugh & Shamma,
//! "Research on gain scheduling", Automatica 36, 2000). It is a decentralized approximation: the
//! off-diagonal coupling is not scheduled. Measured over those configurations (core/tests/
//! control_practice.rs), the standard deviation of `ln λ_j(M(q)⁻¹ K_P(q))` averaged over the modes goes
//! from 0.39 to 0.37 on the Panda and from 0.23 to 0.16 on the UR5 with the default PD + gravity gains;
//! the worst single mode's `max_q λ / min_q λ` from 37 to 21 on the Panda, but from 4.8 to 5.1 on the UR5,
//! whose extreme configurations are coupling-dominated.
//!
//! The clamp `[S_MIN, S_MAX] = [0.25, 4]` bounds the gains at 4 × their design value, so a model error in
//! `M_ii` cannot raise them without bound, and keeps them at a quarter at least. The PD defaults are
//! sized without scheduling (their coupling check does not know `s(q)`), so where `M_ii(q) < M̄_ii` the
//! scheduled gains are lower than the check allows: on the Panda's default move, which starts where
//! `M_11`, `M_33` are 0.12 and 0.19 × `M̄`, PD + gravity ends 1.6e-2 rad from the goal at 3 s instead of
//! 5e-3 (4.5e-4 at 5 s).
//!
//! How a law uses it: when `[common] gain_scheduling = true`, the [`Controller`](super::Controller)
//! computes `s(q)` once per tick before the law and passes it as [`Ctx::schedule`](super::Ctx); a
//! PD-type law multiplies its feedback gains by `s_i` when it is `Some` (see `pd_gravity.rs`:
//! `τ_i = ĝ_i + s_i (K_P,i q̃_i + K_D,i (q̇_d,i − q̇_i))`). Laws whose gains act on unit-mass error
//! dynamics (computed torque, inverse dynamics in task space) already scale by the full `M(q)` and
//! ignore it.

use crate::error::Result;
use nalgebra::{DMatrix, DVector};

pub use super::defaults::mean_inertia_diagonal;

/// Lower clamp of `s_i`.
pub const S_MIN: f64 = 0.25;
/// Upper clamp of `s_i`.
pub const S_MAX: f64 = 4.0;

/// `s_i = clamp(m_q[(i, i)] / mbar[i], S_MIN, S_MAX)` into `out`, with `m_q = M(q) + diag(armature)`
/// ([`joint_inertia`](super::defaults::joint_inertia)) and `mbar` = `M̄` (kg·m² / kg).
///
/// Real-time: allocation-free.
pub fn inertia_schedule(m_q: &DMatrix<f64>, mbar: &[f64], out: &mut DVector<f64>) {
    for i in 0..out.len() {
        out[i] = (m_q[(i, i)] / mbar[i]).clamp(S_MIN, S_MAX);
    }
}

/// `M̄` for a model, checked positive (every joint must move some inertia).
pub fn checked_mean_inertia(model: &crate::model::Model) -> Result<Vec<f64>> {
    let mbar = mean_inertia_diagonal(model)?;
    if mbar.iter().any(|m| !(*m > 0.0 && m.is_finite())) {
        return Err(crate::error::Error::NotPositiveDefinite {
            what: "mean of M(q) + diag(armature) (a joint moves no inertia)",
        });
    }
    Ok(mbar)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn schedule_is_the_clamped_ratio() {
        let m = DMatrix::from_row_slice(3, 3, &[2.0, 0.1, 0.0, 0.1, 0.1, 0.0, 0.0, 0.0, 50.0]);
        let mut s = DVector::zeros(3);
        inertia_schedule(&m, &[1.0, 1.0, 1.0], &mut s);
        assert_eq!(s.as_slice(), &[2.0, S_MIN, S_MAX]);
    }
}
