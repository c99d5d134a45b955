//! Gain scheduling on the apparent inertia of each joint, lowering a joint's gains where that inertia
//! is too small for them at the sample time:
//!
//! `s_i(q) = min(1, c m_i(q) / M̄_ii)`, `m_i(q) = 1 / ((M(q) + diag(armature))⁻¹)_ii`,
//! `c = b / (2 ζ ω_max T)`,
//!
//! multiplying a PD-type law's feedback gains `K_P,i`, `K_D,i` (not its feedforward), with `M̄` the
//! diagonal of `M + diag(armature)` averaged over sampled configurations (the `M̄` the PD-type default
//! gains are scaled by, [`mean_inertia_diagonal`]), `b` = [`SAMPLED_BOUND`] (0.5), `ζ` = [`ZETA`], `ω_max`
//! = [`OMEGA_MAX`]: `c = 10` at 1 kHz ([`schedule_ratio`]).
//!
//! `m_i` is the inertia joint `i` moves when the other joints are free: the inverse of the diagonal of
//! the mobility matrix `M⁻¹`, the Schur complement of `M` on joint `i` (`0 < m_i ≤ M_ii`). `T K_D,i / m_i`
//! is a lower bound on the sampled rate `T λ_max(M⁻¹ K_D)` that [`defaults`](super::defaults) bounds
//! (`λ_max(M⁻¹K) = λ_max(K^½M⁻¹K^½) ≥ K_i (M⁻¹)_ii`, a diagonal entry). For the fastest default design
//! (`K_D,i = 2ζω_max M̄_ii`) the schedule caps exactly that rate at `b` where `m_i < M̄_ii / c` and
//! leaves the gains alone elsewhere (`s_i = 1`); a design the coupling check made slower (`ω_i <
//! ω_max`) is capped at `b ω_i/ω_max`. The coupling of several joints can add such rates up (`λ_max ≤`
//! the trace), which the default `ω` checks over the sampled configurations on the scheduled loop
//! ([`pd_omega_with`](super::defaults::pd_omega_with)); since the cap scales with `ω`, lowering `ω`
//! always meets the check.
//!
//! **Why.** Where joint axes align (the Panda's joints 1 and 3 at `q2 = 0`; the Kinova Jaco's joints 1, 4
//! and 6 in its straight "candle" pose `q = (0, π, π, 0, π, 0)`, the middle of its joint ranges) the mode
//! `q_i − q_j` moves almost no inertia: in the candle pose the Jaco's `M_11` is 3.0e-3 kg·m² and `m_1` =
//! 1.8e-3 (`m_4` = 1.7e-4), against `M̄_11` = 0.47 kg·m². Constant gains must be low enough for that
//! pose everywhere: the coupling check of the unscheduled defaults leaves the Jaco's joint 1 at `ω = 0.5
//! rad/s` and joint 4 at 1.5, and constant gains with `ω = 5 rad/s` on them are unstable in the candle
//! pose (core/tests/control_arms.rs). Scheduled, `s = 1` along the Jaco's default run and `s_1` = 0.04,
//! `s_4` = 0.10 in the candle pose, and the check gives `ω` = 10.4–16.6 rad/s on the Jaco (joint 1: 12.6),
//! 11 instead of 3 on the Panda's joints 1 and 3 (`s_1` = 0.24, `s_3` = 0.29 at its start, `q2 = 0`), 13.5
//! and 14.3 instead of 4.5 and 7.6 on the KUKA iiwa's joints 1 and 3; the UR5's and UR10's apparent
//! inertias stay above `M̄/c` at every sampled configuration, so they are unscheduled in effect.
//!
//! Other schedules, measured on the default runs of the bundled arms and on a move of the Panda around
//! `q2 ≈ 0.35` (core/tests/control_ctvariants.rs's bent move, 5 s) while choosing this one:
//! `M_ii(q)/M̄_ii` (the inertia ratio, clamped to `[0.25, 4]` or unclamped below) keeps `M_ii` large
//! where a mode collapses, so the check still holds the Panda's joints 1 and 3 at `ω ≈ 3`, and it lowers
//! their gains at the Panda's start (`M_11 = 0.12 M̄_11`): PD + gravity ends the default run 2.4e-2 rad
//! from the goal. With this schedule the ratio `c` decides: at `c = 1` (`m_i/M̄_ii` wherever below 1) the
//! slow mode `q_1 + q_3` near `q2 = 0` is damped by the small `m_1 + m_3` only, and the Panda rings
//! (≈ 0.6 Hz): on the bent move PID ends 0.3 rad off and the cascade 0.18, the cascade's default run on
//! the Panda 1.9e-2; `c = 2` and 4 still leave the cascade 0.83 and 5.9e-2 rad off on the bent move;
//! `c = 8` and 10 bring every law within 4e-3 rad on both; at `c = 20` the Jaco's cascade ends its default
//! run 3.9e-2 rad off, and unscheduled (`c → ∞`) it diverges. The default `c` holds at other rates too
//! (`c` = 5, 20 and 40 at 500 Hz, 2 kHz and 4 kHz): every default run of every law within 9e-3 rad.
//!
//! How a law uses it: when `[common] gain_scheduling` is on (the default for the PD-type joint-space
//! laws; see [`common`](super::common)), the [`Controller`](super::Controller) computes `s(q)` once per
//! tick before the law and passes it as [`Ctx::schedule`](super::Ctx), and
//! [`Setup::gain_scheduling`](super::Setup) tells the law at configure time (its default `ω` is checked
//! against the scheduled loop). A PD-type law multiplies its feedback gains by `s_i` when it is `Some`
//! (see `pd_gravity.rs`: `τ_i = ĝ_i + s_i (K_P,i q̃_i + K_D,i (q̇_d,i − q̇_i))`). Laws whose gains act on
//! unit-mass error dynamics (computed torque, inverse dynamics in task space) already scale by the full
//! `M(q)` and ignore it.
//!
//! [`SAMPLED_BOUND`]: super::defaults::SAMPLED_BOUND
//! [`ZETA`]: super::defaults::ZETA
//! [`OMEGA_MAX`]: super::defaults::OMEGA_MAX

use super::defaults::{OMEGA_MAX, SAMPLED_BOUND, ZETA};
use crate::error::{Error, Result};
use nalgebra::{DMatrix, DVector};

pub use super::defaults::mean_inertia_diagonal;

/// Preallocated storage of [`apparent_inertia`] for `n` joints.
#[derive(Clone, Debug)]
pub struct ScheduleScratch {
    l: DMatrix<f64>,
    y: DVector<f64>,
}

impl ScheduleScratch {
    /// Storage for `n` joints.
    pub fn new(n: usize) -> Self {
        Self { l: DMatrix::zeros(n, n), y: DVector::zeros(n) }
    }
}

/// `m_i = 1 / (M⁻¹)_ii` of a symmetric positive-definite `m_q` (kg·m² / kg) into `out`: the Cholesky
/// factor `M = L Lᵀ` in `scratch`, then `(M⁻¹)_ii = ‖L⁻¹ e_i‖²` by forward substitution per column.
/// An error if `m_q` is not positive definite.
///
/// Real-time: allocation-free.
pub fn apparent_inertia(m_q: &DMatrix<f64>, scratch: &mut ScheduleScratch, out: &mut DVector<f64>) -> Result<()> {
    let n = out.len();
    let (l, y) = (&mut scratch.l, &mut scratch.y);
    for j in 0..n {
        let mut d = m_q[(j, j)];
        for k in 0..j {
            d -= l[(j, k)] * l[(j, k)];
        }
        if !(d > 0.0 && d.is_finite()) {
            return Err(Error::NotPositiveDefinite { what: "M(q) + diag(armature)" });
        }
        let ljj = d.sqrt();
        l[(j, j)] = ljj;
        for i in j + 1..n {
            let mut s = m_q[(i, j)];
            for k in 0..j {
                s -= l[(i, k)] * l[(j, k)];
            }
            l[(i, j)] = s / ljj;
        }
    }
    for i in 0..n {
        // y = L⁻¹ e_i: zero above row i
        let mut norm2 = 0.0;
        for r in i..n {
            let mut s = if r == i { 1.0 } else { 0.0 };
            for k in i..r {
                s -= l[(r, k)] * y[k];
            }
            y[r] = s / l[(r, r)];
            norm2 += y[r] * y[r];
        }
        out[i] = 1.0 / norm2;
    }
    Ok(())
}

/// The ratio `c = b / (2 ζ ω_max T)` of the schedule at the period `period` (s): `b` =
/// [`SAMPLED_BOUND`], `ζ` = [`ZETA`], `ω_max` = [`OMEGA_MAX`] (10 at 1 kHz).
pub fn schedule_ratio(period: f64) -> f64 {
    SAMPLED_BOUND / (2.0 * ZETA * OMEGA_MAX * period)
}

/// `s_i = min(1, c m_i / mbar[i])` into `out`, with `m_i` the [`apparent_inertia`] of `m_q = M(q) +
/// diag(armature)` ([`joint_inertia`](super::defaults::joint_inertia)), `mbar` = `M̄` (kg·m² / kg) and
/// `c` = [`schedule_ratio`].
///
/// Real-time: allocation-free.
pub fn inertia_schedule(
    m_q: &DMatrix<f64>,
    mbar: &[f64],
    c: f64,
    scratch: &mut ScheduleScratch,
    out: &mut DVector<f64>,
) -> Result<()> {
    apparent_inertia(m_q, scratch, out)?;
    for i in 0..out.len() {
        out[i] = (c * out[i] / mbar[i]).min(1.0);
    }
    Ok(())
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
    fn apparent_inertia_is_the_inverse_diagonal_of_the_inverse() {
        // against nalgebra's inverse, 1e-12 relative (a well-conditioned 3 × 3)
        let m = DMatrix::from_row_slice(3, 3, &[2.0, 0.3, 0.1, 0.3, 1.0, 0.2, 0.1, 0.2, 0.5]);
        let inv = m.clone().try_inverse().unwrap();
        let mut s = ScheduleScratch::new(3);
        let mut out = DVector::zeros(3);
        apparent_inertia(&m, &mut s, &mut out).unwrap();
        for i in 0..3 {
            let expected = 1.0 / inv[(i, i)];
            assert!((out[i] - expected).abs() < 1e-12 * expected, "{i}: {} vs {expected}", out[i]);
            // a Schur complement: positive and at most the diagonal
            assert!(out[i] > 0.0 && out[i] <= m[(i, i)]);
        }
        // not positive definite: an error, not a NaN
        let bad = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 1.0]);
        let mut s2 = ScheduleScratch::new(2);
        let mut o2 = DVector::zeros(2);
        assert!(apparent_inertia(&bad, &mut s2, &mut o2).is_err());
    }

    #[test]
    fn schedule_is_one_above_the_threshold_and_proportional_below() {
        // diagonal M: m_i = M_ii. With M̄ = 1 and c = 10: m = 2 and 0.1 are above M̄/c (s = 1), m = 0.01
        // is below (s = c m / M̄ = 0.1, to 1e-12 relative: a square root and its square per entry).
        let d = DMatrix::from_diagonal(&DVector::from_column_slice(&[2.0, 0.1, 0.01]));
        let mut s = ScheduleScratch::new(3);
        let mut out = DVector::zeros(3);
        inertia_schedule(&d, &[1.0; 3], 10.0, &mut s, &mut out).unwrap();
        assert_eq!(&out.as_slice()[..2], &[1.0, 1.0]);
        assert!((out[2] - 0.1).abs() <= 1e-12 * 0.1, "{}", out[2]);
        // c = b / (2 ζ ω_max T): 10 at 1 kHz with the defaults (0.5, 1, 25 rad/s)
        assert!((schedule_ratio(1e-3) - 10.0).abs() < 1e-12);
    }
}
