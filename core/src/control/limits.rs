//! The limits the common layer puts on every law's command, applied after the law (and the friction
//! feedforward) in this order:
//!
//! 1. **Position soft stops** (`soft_stop_margin`, 5 % of the range by default): within the margin `m_i`
//!    of a limit, with the penetration `p = q_i − (q_max,i − m_i) > 0`, the torque
//!    `τ_i = −K_s,i p − D_s,i max(q̇_i, 0)` is added (mirrored at the lower limit): a one-sided, finite-range
//!    version of the joint-limit potential of Khatib, "Real-time obstacle avoidance for manipulators and
//!    mobile robots", IJRR 5(1), 1986. The damper only resists motion into the stop, so leaving it is
//!    free; the spring is a function of `q` alone, outside any integrator. Continuous joints (and joints
//!    without finite limits) have none.
//! 2. **Velocity and acceleration limits**, as a bound on the model acceleration of the command: with
//!    the controller's model, `q̈ = FD(q, q̂̇, τ)` of the command so far is clamped per joint to
//!    `[lo_i, hi_i]`, `hi_i = min(a_max,i, max(−a_max,i, (v_max,i − q̂̇_i)/τ_v))` and
//!    `lo_i = max(−a_max,i, min(a_max,i, (−v_max,i − q̂̇_i)/τ_v))`, by adding
//!    `Δτ = (M(q) + diag(armature)) (clamp(q̈) − q̈)`. This is exact in the model, coupling included (`q̈`
//!    is affine in `τ` with slope `(M + diag(armature))⁻¹`, so `FD(q, q̂̇, τ + Δτ) = clamp(q̈)`; the joints
//!    within their bounds keep their acceleration). The velocity part lets `q̇_i` approach `v_max` no
//!    faster than a first-order lag of time constant `τ_v` (`velocity_limit_time`, default 10 T) and
//!    pulls it back beyond, whatever the law asks: a velocity limiter that overrides the law rather than a
//!    damper it can out-push. It is soft only through model error, the estimate `q̂̇` and the torque
//!    limit. The sampled loop `v_{k+1} = v_k + (T/τ_v)(v_max − v_k)` is stable for `τ_v > T/2`; 10 T
//!    leaves a factor 20 for model error. Far from the limit the bound is `≈ v_max/τ_v` (217 rad/s² for
//!    the Panda at 1 kHz, over ten times what its joints can do), so ordinary commands are untouched.
//! 3. **Torque limit** `τ_i = clamp(·, −τ_max,i, τ_max,i)` (`torque_limit`, default the URDF effort),
//!    flagged in `out.saturated`.
//!
//! Nothing here enters the law: `out.tau_law` is the law's command (plus the friction feedforward) and
//! `out.tau − out.tau_law` is everything the limits changed, which an anti-windup reads as saturation.
//!
//! Soft-stop defaults: `D_s = 2 ω_s M̄` with `ω_s` from the sample time by the coupling check of the PD
//! defaults ([`pd_omega`] with `ζ = 1`, capped at [`LIMIT_OMEGA_MAX`] = 4 × [`OMEGA_MAX`]):
//! `max_q T λ_max(M⁻¹ D_s) ≤ 0.5`, so the law's damping and the wall's together stay `≤ 1`, below the
//! sampled-loop bound 2. The stiffness is not tied to the damping by `ζ = 1` (on the Panda the coupling
//! of joints 1 and 3 leaves `ω_s ≈ 3 rad/s` there, and a critically damped wall would be no stiffer than
//! the law it must stop): `K_s = M̄ (ω_s / ζ_s)²` with [`SOFT_STOP_ZETA`] = ¼, a wall with damping ratio ¼
//! at `M̄` (more at the small effective inertias that limited `D_s`), lowered if needed so that
//! `max_q T² λ_max(M⁻¹ K_s) ≤ 0.25` (a sampled oscillation of at most 0.5 rad per tick).

use super::defaults::{joint_inertia, pd_omega, sampled_rate, OMEGA_MAX};
use super::params::ParamSet;
use super::Output;
use crate::error::{Error, Result};
use crate::forward_dynamics;
use crate::model::Model;
use crate::workspace::Workspace;
use nalgebra::{DMatrix, DVector};

/// The value that means "no limit" (`f64::MAX`): a default where the URDF gives none.
pub const NO_LIMIT: f64 = f64::MAX;
/// A velocity or acceleration limit at or above this (rad/s, rad/s²) is none: `velocity_limit = 1e300`
/// in a gains file switches the velocity limiter off (and saves its forward-dynamics call per tick).
pub const UNLIMITED: f64 = 1e300;
/// Cap on the default soft-stop bandwidth `ω_s` (rad/s).
pub const LIMIT_OMEGA_MAX: f64 = 4.0 * OMEGA_MAX;
/// Default soft-stop margin as a fraction of the joint range.
pub const SOFT_STOP_MARGIN: f64 = 0.05;
/// Damping ratio of the default soft stop at `M̄`.
pub const SOFT_STOP_ZETA: f64 = 0.25;
/// Default `τ_v` in control periods.
pub const VELOCITY_LIMIT_PERIODS: f64 = 10.0;
/// Bound on `max_q T² λ_max(M⁻¹ K_s)` for the default soft-stop stiffness.
pub const STIFFNESS_BOUND: f64 = 0.25;

/// A spring–damper wall inside each end of a joint's range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SoftStop {
    /// Lower limit `q_min` (rad / m).
    pub lower: f64,
    /// Upper limit `q_max` (rad / m).
    pub upper: f64,
    /// Margin `m` (rad / m): the wall starts at `q_min + m` and `q_max − m`.
    pub margin: f64,
    /// `K_s` (N·m/rad).
    pub stiffness: f64,
    /// `D_s` (N·m·s/rad).
    pub damping: f64,
}

impl SoftStop {
    /// The wall's torque at `q`, `q̇` (N·m): zero outside the margins.
    ///
    /// Real-time: allocation-free.
    #[inline]
    pub fn torque(&self, q: f64, qd: f64) -> f64 {
        let up = q - (self.upper - self.margin);
        let down = (self.lower + self.margin) - q;
        if up > 0.0 {
            -self.stiffness * up - self.damping * qd.max(0.0)
        } else if down > 0.0 {
            self.stiffness * down - self.damping * qd.min(0.0)
        } else {
            0.0
        }
    }
}

/// The bounds `(lo, hi)` on a joint's commanded acceleration (rad/s²) from its velocity `qd`, velocity
/// limit `v_max`, time constant `tau_v` and acceleration limit `a_max` (see the module doc).
///
/// Real-time: allocation-free.
#[inline]
pub fn acceleration_bounds(qd: f64, v_max: f64, tau_v: f64, a_max: f64) -> (f64, f64) {
    let hi = ((v_max - qd) / tau_v).clamp(-a_max, a_max);
    let lo = ((-v_max - qd) / tau_v).clamp(-a_max, a_max);
    (lo, hi)
}

/// The resolved limits with their scratch.
#[derive(Clone, Debug)]
pub struct Limits {
    /// `τ_max` per joint (N·m / N); [`NO_LIMIT`] for none.
    pub torque: DVector<f64>,
    /// `v_max` per joint (rad/s / m/s); [`NO_LIMIT`] for none.
    pub velocity: DVector<f64>,
    /// `τ_v` (s).
    pub velocity_time: f64,
    /// `a_max` per joint (rad/s² / m/s²); [`NO_LIMIT`] for none.
    pub acceleration: DVector<f64>,
    /// Soft stops per joint (`None`: continuous joint, infinite limits or zero margin).
    pub soft_stops: Vec<Option<SoftStop>>,
    bounds_on: bool,
    dqdd: DVector<f64>,
}

/// `ω_s` per joint for the default soft-stop damping (rad/s).
pub fn limit_omega(model: &Model, period: f64, mbar: &[f64]) -> Result<Vec<f64>> {
    pd_omega(model, period, &vec![1.0; model.nv()], mbar, LIMIT_OMEGA_MAX)
}

/// The default soft-stop stiffness `M̄ (ω_s/ζ_s)²`, scaled down to `max_q T² λ_max(M⁻¹ K_s) ≤`
/// [`STIFFNESS_BOUND`].
pub fn soft_stop_stiffness(model: &Model, period: f64, mbar: &[f64], omega: &[f64]) -> Result<Vec<f64>> {
    let k: Vec<f64> = mbar.iter().zip(omega).map(|(m, w)| m * (w / SOFT_STOP_ZETA).powi(2)).collect();
    // sampled_rate is max_q T λ_max(M⁻¹ K): one more T gives T² λ_max
    let (rate, _) = sampled_rate(model, period, &k)?;
    let scale = (STIFFNESS_BOUND / (period * rate)).min(1.0);
    Ok(k.iter().map(|k| k * scale).collect())
}

impl Limits {
    /// Resolves `torque_limit`, `velocity_limit`, `velocity_limit_time`, `acceleration_limit`,
    /// `soft_stop_margin`, `soft_stop_stiffness`, `soft_stop_damping` of the `[common]` table. May allocate.
    pub fn configure(model: &Model, period: f64, mbar: &[f64], p: &mut ParamSet) -> Result<Self> {
        let n = model.nv();
        let finite_or_none = |v: f64| {
            if v.is_finite() && v > 0.0 {
                v
            } else {
                NO_LIMIT
            }
        };
        let torque =
            p.joint("torque_limit", || model.joints().iter().map(|j| finite_or_none(j.limits().effort)).collect())?;
        // off by default: enforcing it costs one more mass matrix per tick, and the default references
        // stay well inside the URDF velocity limits
        let velocity = p.joint("velocity_limit", || vec![NO_LIMIT; n])?;
        let velocity_time = p.scalar("velocity_limit_time", VELOCITY_LIMIT_PERIODS * period)?;
        let acceleration = p.joint("acceleration_limit", || vec![NO_LIMIT; n])?;
        let has_range = |i: usize| {
            let (j, l) = (&model.joints()[i], &model.joints()[i].limits());
            !j.continuous() && l.lower.is_finite() && l.upper.is_finite() && l.lower < l.upper
        };
        let range = |i: usize| model.joints()[i].limits().upper - model.joints()[i].limits().lower;
        let margin = p.joint("soft_stop_margin", || {
            (0..n).map(|i| if has_range(i) { SOFT_STOP_MARGIN * range(i) } else { 0.0 }).collect()
        })?;
        let omega = limit_omega(model, period, mbar)?;
        let k_default = soft_stop_stiffness(model, period, mbar, &omega)?;
        let stiffness = p.joint("soft_stop_stiffness", move || k_default)?;
        let damping = p.joint("soft_stop_damping", || (0..n).map(|i| 2.0 * omega[i] * mbar[i]).collect())?;
        let mut soft_stops = Vec::with_capacity(n);
        for i in 0..n {
            let l = &model.joints()[i].limits();
            if has_range(i) && margin[i] > 0.5 * range(i) {
                return Err(Error::InvalidParameter {
                    name: format!("common.soft_stop_margin[{}]", i + 1),
                    value: margin[i],
                    reason: format!("must be ≤ half the joint range ({} rad)", 0.5 * range(i)),
                });
            }
            let on = has_range(i) && margin[i] > 0.0 && (stiffness[i] > 0.0 || damping[i] > 0.0);
            soft_stops.push(on.then_some(SoftStop {
                lower: l.lower,
                upper: l.upper,
                margin: margin[i],
                stiffness: stiffness[i],
                damping: damping[i],
            }));
        }
        let bounds_on = acceleration.iter().chain(velocity.iter()).any(|a| *a < UNLIMITED);
        Ok(Self { torque, velocity, velocity_time, acceleration, soft_stops, bounds_on, dqdd: DVector::zeros(n) })
    }

    /// Whether some joint has a velocity or acceleration limit (the command's model acceleration is then
    /// evaluated each tick).
    pub fn bounds_on(&self) -> bool {
        self.bounds_on
    }

    /// Adds the soft stops' torques at `q`, `q̇` to `out`.
    ///
    /// Real-time: allocation-free.
    pub fn add_soft_stops(&self, q: &[f64], qd: &[f64], out: &mut DVector<f64>) {
        for i in 0..q.len() {
            if let Some(s) = &self.soft_stops[i] {
                out[i] += s.torque(q[i], qd[i]);
            }
        }
    }

    /// Adds `Δτ` of the velocity and acceleration limits for the command `tau` at `q`, `q̇` to `out`.
    /// `m_q` is `M(q) + diag(armature)` when `m_ready`, else it is computed into `m_q` if a bound is
    /// active.
    ///
    /// Real-time: allocation-free.
    #[allow(clippy::too_many_arguments)]
    pub fn add_acceleration_correction(
        &mut self,
        model: &Model,
        ws: &mut Workspace,
        m_q: &mut DMatrix<f64>,
        m_ready: bool,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        out: &mut DVector<f64>,
    ) -> Result<()> {
        if !self.bounds_on {
            return Ok(());
        }
        let qdd = forward_dynamics(model, ws, q, qd, tau)?;
        let mut any = false;
        for i in 0..qdd.len() {
            let (lo, hi) = acceleration_bounds(qd[i], self.velocity[i], self.velocity_time, self.acceleration[i]);
            self.dqdd[i] = qdd[i].clamp(lo, hi) - qdd[i];
            any |= self.dqdd[i] != 0.0;
        }
        if any {
            if !m_ready {
                joint_inertia(model, ws, q, m_q)?;
            }
            out.gemv(1.0, m_q, &self.dqdd, 1.0);
        }
        Ok(())
    }

    /// `out.tau = clamp(out.tau_law + out.tau_soft, ±τ_max)` with the saturation flags and count.
    ///
    /// Real-time: allocation-free.
    pub fn clip(&self, out: &mut Output) {
        out.saturated_count = 0;
        for i in 0..out.tau.len() {
            let (t, l) = (out.tau_law[i] + out.tau_soft[i], self.torque[i]);
            let c = t.clamp(-l, l);
            out.saturated[i] = c != t;
            out.saturated_count += out.saturated[i] as usize;
            out.tau[i] = c;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn soft_stop_is_zero_inside_and_pushes_back_outside() {
        let s = SoftStop { lower: -1.0, upper: 2.0, margin: 0.1, stiffness: 100.0, damping: 10.0 };
        assert_eq!(s.torque(0.5, 3.0), 0.0);
        assert_eq!(s.torque(1.9, 3.0), 0.0);
        assert!((s.torque(1.95, 0.0) + 5.0).abs() < 1e-12);
        // damping only resists motion into the stop
        assert!((s.torque(1.95, 1.0) + 15.0).abs() < 1e-12);
        assert!((s.torque(1.95, -1.0) + 5.0).abs() < 1e-12);
        assert!((s.torque(-0.95, 0.0) - 5.0).abs() < 1e-12);
        assert!((s.torque(-0.95, -1.0) - 15.0).abs() < 1e-12);
    }

    #[test]
    fn acceleration_bounds_pull_the_velocity_to_its_limit() {
        // at rest: ±v_max/τ_v; at the limit: no further acceleration outward; beyond: deceleration
        assert_eq!(acceleration_bounds(0.0, 2.0, 0.01, NO_LIMIT), (-200.0, 200.0));
        assert_eq!(acceleration_bounds(2.0, 2.0, 0.01, NO_LIMIT).1, 0.0);
        assert!(acceleration_bounds(2.5, 2.0, 0.01, NO_LIMIT).1 < 0.0);
        // the acceleration limit wins over the velocity bound
        assert_eq!(acceleration_bounds(-10.0, 2.0, 0.01, 5.0), (5.0, 5.0));
        assert_eq!(acceleration_bounds(0.0, NO_LIMIT, 0.01, 5.0), (-5.0, 5.0));
        // the sampled loop v += T·hi(v) converges to v_max without overshoot for τ_v = 10 T
        let (t, mut v) = (1e-3, 0.0);
        for _ in 0..200 {
            v += t * acceleration_bounds(v, 2.0, 10.0 * t, NO_LIMIT).1;
            assert!(v <= 2.0);
        }
        assert!((v - 2.0).abs() < 1e-8);
    }
}
