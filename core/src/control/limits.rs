//! The limits the common layer puts on every law's command, applied after the law in this order:
//!
//! 1. **Acceleration limit** (`acceleration_limit`, default none): the model's joint acceleration for the
//!    command, `q̈ = FD(q, q̇, τ)`, is clamped to `±a_max` by adding
//!    `Δτ = (M(q) + diag(armature)) (sat(q̈) − q̈)`. Exact in the controller's model, coupling included:
//!    `q̈` is affine in `τ` with slope `(M + diag(armature))⁻¹`, so `FD(q, q̇, τ + Δτ) = sat(q̈)`.
//! 2. **Soft limits**, torques added to the command (a virtual spring–damper wall; the joint-limit
//!    potential of Khatib, "Real-time obstacle avoidance for manipulators and mobile robots", IJRR 5(1),
//!    1986, §5, made one-sided and finite-range):
//!    - velocity: beyond `|q̇_i| > v_max,i`, `τ_i = −D_v,i (q̇_i − sign(q̇_i) v_max,i)`: only the excess is
//!      damped, nothing happens inside the limit;
//!    - position soft stops: within the margin `m_i` of a limit, with the penetration
//!      `p = q_i − (q_max,i − m_i) > 0`, `τ_i = −K_s,i p − D_s,i max(q̇_i, 0)` (mirrored at the lower
//!      limit); the damper only resists motion into the stop, so leaving it is free. Continuous joints
//!      (and joints without finite limits) have none.
//! 3. **Torque limit** `τ_i = clamp(·, −τ_max,i, τ_max,i)`, flagged in `out.saturated`.
//!
//! Nothing here enters the law: `out.tau_law` is the law's command (plus the friction feedforward) and
//! `out.tau − out.tau_law` is everything the limits changed, which an anti-windup reads as saturation; the
//! soft-stop spring is a function of `q` only, outside any integrator.
//!
//! They are soft: a law pushing harder than `K_s m` (a position error growing without bound, an
//! integrator) can cross the stop. Defaults: `K_s = M̄ ω_s²`, `D_s = D_v = 2 ω_s M̄` (`ζ = 1`), `ω_s` from
//! the sample time by the coupling check of the laws' PD defaults ([`pd_omega`], capped at
//! [`LIMIT_OMEGA_MAX`] = 4 × [`OMEGA_MAX`]): `max_q T λ_max(M⁻¹ D_s) ≤ 0.5`, so a law's damping and a
//! limit's together stay at `≤ 1`, below the sampled-loop bound 2. With the default law gains `K_s` is
//! about 16 × the law's `K_P`, so a reference `Δ` past the limit leaves the joint `≈ (Δ + m)/17` into the
//! margin.

use super::defaults::{pd_omega, OMEGA_MAX};
use super::params::ParamSet;
use super::Output;
use crate::error::{Error, Result};
use crate::forward_dynamics;
use crate::model::Model;
use crate::workspace::Workspace;
use nalgebra::{DMatrix, DVector};

/// The value that means "no limit" (`f64::MAX`): a default where the URDF gives none.
pub const NO_LIMIT: f64 = f64::MAX;
/// Cap on the default soft-limit bandwidth `ω_s` (rad/s).
pub const LIMIT_OMEGA_MAX: f64 = 4.0 * OMEGA_MAX;
/// Default soft-stop margin as a fraction of the joint range.
pub const SOFT_STOP_MARGIN: f64 = 0.05;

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

/// The velocity-limit damper's torque (N·m): `−D_v (q̇ − sign(q̇) v_max)` beyond `|q̇| > v_max`, else 0.
///
/// Real-time: allocation-free.
#[inline]
pub fn velocity_limit_torque(qd: f64, limit: f64, damping: f64) -> f64 {
    if qd > limit {
        -damping * (qd - limit)
    } else if qd < -limit {
        -damping * (qd + limit)
    } else {
        0.0
    }
}

/// The resolved limits with their scratch.
#[derive(Clone, Debug)]
pub struct Limits {
    /// `τ_max` per joint (N·m / N); [`NO_LIMIT`] for none.
    pub torque: DVector<f64>,
    /// `v_max` per joint (rad/s / m/s); [`NO_LIMIT`] for none.
    pub velocity: DVector<f64>,
    /// `D_v` per joint (N·m·s/rad); 0 disables the velocity limit.
    pub velocity_damping: DVector<f64>,
    /// `a_max` per joint (rad/s² / m/s²); [`NO_LIMIT`] for none.
    pub acceleration: DVector<f64>,
    /// Soft stops per joint (`None`: continuous joint, infinite limits or zero margin).
    pub soft_stops: Vec<Option<SoftStop>>,
    acceleration_on: bool,
    dqdd: DVector<f64>,
}

/// `ω_s` per joint for the default soft-limit gains (rad/s).
pub fn limit_omega(model: &Model, period: f64, mbar: &[f64]) -> Result<Vec<f64>> {
    pd_omega(model, period, &vec![1.0; model.nv()], mbar, LIMIT_OMEGA_MAX)
}

impl Limits {
    /// Resolves `torque_limit`, `velocity_limit`, `velocity_limit_damping`, `acceleration_limit`,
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
        let torque = p.joint("torque_limit", || {
            model
                .joints
                .iter()
                .map(|j| finite_or_none(j.limits.effort))
                .collect()
        })?;
        let velocity = p.joint("velocity_limit", || {
            model
                .joints
                .iter()
                .map(|j| finite_or_none(j.limits.velocity))
                .collect()
        })?;
        let acceleration = p.joint("acceleration_limit", || vec![NO_LIMIT; n])?;
        let omega = limit_omega(model, period, mbar)?;
        let velocity_damping = p.joint("velocity_limit_damping", || {
            (0..n).map(|i| 2.0 * omega[i] * mbar[i]).collect()
        })?;
        let has_range = |i: usize| {
            let (j, l) = (&model.joints[i], &model.joints[i].limits);
            !j.continuous && l.lower.is_finite() && l.upper.is_finite() && l.lower < l.upper
        };
        let margin = p.joint("soft_stop_margin", || {
            (0..n)
                .map(|i| {
                    if has_range(i) {
                        SOFT_STOP_MARGIN
                            * (model.joints[i].limits.upper - model.joints[i].limits.lower)
                    } else {
                        0.0
                    }
                })
                .collect()
        })?;
        let stiffness = p.joint("soft_stop_stiffness", || {
            (0..n).map(|i| mbar[i] * omega[i] * omega[i]).collect()
        })?;
        let damping = p.joint("soft_stop_damping", || {
            (0..n).map(|i| 2.0 * omega[i] * mbar[i]).collect()
        })?;
        let mut soft_stops = Vec::with_capacity(n);
        for i in 0..n {
            let l = &model.joints[i].limits;
            if has_range(i) && margin[i] > 0.5 * (l.upper - l.lower) {
                return Err(Error::InvalidParameter {
                    name: format!("common.soft_stop_margin[{}]", i + 1),
                    value: margin[i],
                    reason: format!(
                        "must be ≤ half the joint range ({} rad)",
                        0.5 * (l.upper - l.lower)
                    ),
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
        let acceleration_on = acceleration.iter().any(|a| *a < NO_LIMIT);
        Ok(Self {
            torque,
            velocity,
            velocity_damping,
            acceleration,
            soft_stops,
            acceleration_on,
            dqdd: DVector::zeros(n),
        })
    }

    /// Whether an acceleration limit is set on some joint (it needs `M(q)` each tick).
    pub fn acceleration_on(&self) -> bool {
        self.acceleration_on
    }

    /// `Δτ` of the acceleration limit for the command `tau` at `q`, `q̇` into `out` (zeros when the model's
    /// acceleration is within the limits); `m_q` is `M(q) + diag(armature)`.
    ///
    /// Real-time: allocation-free.
    #[allow(clippy::too_many_arguments)]
    pub fn acceleration_correction(
        &mut self,
        model: &Model,
        ws: &mut Workspace,
        m_q: &DMatrix<f64>,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        out: &mut DVector<f64>,
    ) -> Result<()> {
        out.fill(0.0);
        if !self.acceleration_on {
            return Ok(());
        }
        let qdd = forward_dynamics(model, ws, q, qd, tau)?;
        let mut any = false;
        for i in 0..qdd.len() {
            let a = self.acceleration[i];
            self.dqdd[i] = qdd[i].clamp(-a, a) - qdd[i];
            any |= self.dqdd[i] != 0.0;
        }
        if any {
            out.gemv(1.0, m_q, &self.dqdd, 0.0);
        }
        Ok(())
    }

    /// Adds the soft stops' and the velocity dampers' torques at `q`, `q̇` to `out`.
    ///
    /// Real-time: allocation-free.
    pub fn add_soft_torques(&self, q: &[f64], qd: &[f64], out: &mut DVector<f64>) {
        for i in 0..q.len() {
            let mut t = velocity_limit_torque(qd[i], self.velocity[i], self.velocity_damping[i]);
            if let Some(s) = &self.soft_stops[i] {
                t += s.torque(q[i], qd[i]);
            }
            out[i] += t;
        }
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
        let s = SoftStop {
            lower: -1.0,
            upper: 2.0,
            margin: 0.1,
            stiffness: 100.0,
            damping: 10.0,
        };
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
    fn velocity_damper_acts_on_the_excess_only() {
        assert_eq!(velocity_limit_torque(1.9, 2.0, 5.0), 0.0);
        assert!((velocity_limit_torque(2.5, 2.0, 5.0) + 2.5).abs() < 1e-12);
        assert!((velocity_limit_torque(-2.5, 2.0, 5.0) - 2.5).abs() < 1e-12);
        assert_eq!(velocity_limit_torque(1e300, NO_LIMIT, 5.0), 0.0);
    }
}
