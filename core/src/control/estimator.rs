//! Joint velocity estimation from (quantized) encoder positions, for the `q̇` every law reads.
//!
//! - `measured`: `q̂̇ = ` the measured `q̇` of the input.
//! - `differentiator` (filtered backward difference; Brown, Schneider & Mulligan, "Analysis of algorithms
//!   for velocity estimation from discrete position versus time data", IEEE Trans. Ind. Electron. 39(1),
//!   1992): `u_k = (q_k − q_{k−1}) / T`, `q̂̇ = F(z) u`, with `F` the first-order low-pass
//!   `ω_c / (s + ω_c)` or the second-order Butterworth `ω_c² / (s² + √2 ω_c s + ω_c²)`, discretized with
//!   Tustin's rule `s = (2/T)(z − 1)/(z + 1)` prewarped at `ω_c` (so the −3 dB point is exactly
//!   `velocity_cutoff_hz`). Tustin rather than a ZOH equivalent because it puts the filter's zeros at
//!   `z = −1`: the backward difference has its largest gain `2/T` at the Nyquist frequency, where the
//!   quantization noise of a slowly moving encoder lives, and Tustin's `F(−1) = 0` removes it. Low-frequency
//!   delay: `T/2 + 1/ω_c` (first order) or `T/2 + √2/ω_c` (second order). In a velocity loop of rate
//!   `λ = K_D/M` (a PD law's damping) the sampled single-mode loop `v⁺ = v − λT q̂̇` (ZOH) stays stable up
//!   to `λT ≈ 1.07` with the first-order filter at `rate/20`, but only to `0.31` with the Butterworth at
//!   `rate/20`, `0.51` at `rate/10` and `0.81` at `rate/5` (computed by iterating the loop; continuous
//!   Routh on `s³ + √2 ω_c s² + ω_c² s + λ ω_c²` gives the same trend, `λ < √2 ω_c`). The PD defaults
//!   allow `λT` up to 0.5 ([`defaults`](super::defaults)), so order 1 defaults to `rate/20` and order 2
//!   to `rate/5` (in the loop on the Panda, order 2 at `rate/20` is unstable and at `rate/10` rings).
//! - `observer` (Luenberger observer on the joint model, in predictor–corrector form; Luenberger, "An
//!   introduction to observers", IEEE TAC 16(6), 1971; Franklin, Powell & Workman, *Digital Control of
//!   Dynamic Systems*, §8.2 "current estimator"): with the controller's model acceleration
//!   `a = FD(q̂, q̂̇, τ_{k−1})` (rigid body, armature, friction: [`forward_dynamics`]) and the torque
//!   commanded at the last tick,
//!
//!   `q̄ = q̂ + T q̂̇ + ½ T² a`,  `q̄̇ = q̂̇ + T a`,  `r = q_k − q̄`,  `q̂ ← q̄ + l₁ r`,  `q̂̇ ← q̄̇ + (l₂/T) r`.
//!
//!   The error dynamics of the exact-model double integrator per joint have the characteristic polynomial
//!   `z² − (2 − l₁ − l₂) z + (1 − l₁)`; both poles are put at `p = exp(−ω_o T)` (the discrete image of a
//!   double pole at `−ω_o`, `ω_o = observer_bandwidth`): `l₁ = 1 − p²`, `l₂ = (1 − p)²` (the critically
//!   damped α–β gains). An acceleration `d` the model does not explain (model error, unknown load) leaves
//!   the steady velocity error `d T ((1 + p)/(1 − p) − ½) = d (2/ω_o − T/2 + O(ω_o T²))`: the velocity
//!   estimate lags by about `2/ω_o` (the time constant of its double pole, twice).
//!
//! Every estimator starts from the measured `q` and the given `q̇` (bumpless: its first estimate is that
//! `q̇`, see [`VelocityEstimator::activate`]), and its state serializes
//! ([`EstimatorState`]). [`VelocityEstimator::output`] computes the estimate for the current `q` from the
//! stored state without changing it; [`VelocityEstimator::commit`] then stores what `output` computed.

use crate::error::{check_len, Error, Result};
use crate::model::Model;
use crate::workspace::Workspace;
use crate::{forward_dynamics, rnea};
use nalgebra::DVector;
use serde::{Deserialize, Serialize};

/// The estimator's names in the `[common]` table (`velocity_estimator`).
pub const ESTIMATOR_NAMES: &[&str] = &["measured", "differentiator", "observer"];

/// A second-order section `y = (b₀ + b₁ z⁻¹ + b₂ z⁻²) / (1 + a₁ z⁻¹ + a₂ z⁻²) u` in transposed direct
/// form II (states `z₁`, `z₂`); a first-order filter has `b₂ = a₂ = 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Biquad {
    /// `b₀`.
    pub b0: f64,
    /// `b₁`.
    pub b1: f64,
    /// `b₂`.
    pub b2: f64,
    /// `a₁`.
    pub a1: f64,
    /// `a₂`.
    pub a2: f64,
}

impl Biquad {
    /// The Tustin (bilinear, prewarped) discretization of a unit-DC-gain low-pass of `order` 1
    /// (`ω_c/(s + ω_c)`) or 2 (Butterworth) with cutoff `cutoff_hz` (Hz) at the period `period` (s).
    /// The cutoff must be below the Nyquist frequency `1/(2T)`.
    pub fn low_pass(order: usize, cutoff_hz: f64, period: f64) -> Result<Self> {
        let nyquist = 0.5 / period;
        if !(cutoff_hz > 0.0 && cutoff_hz < nyquist) {
            return Err(Error::InvalidParameter {
                name: "common.velocity_cutoff_hz".into(),
                value: cutoff_hz,
                reason: format!("must be within (0, {nyquist}) Hz (below the Nyquist frequency of the control rate)"),
            });
        }
        let k = (std::f64::consts::PI * cutoff_hz * period).tan();
        match order {
            1 => {
                let b = k / (1.0 + k);
                Ok(Self { b0: b, b1: b, b2: 0.0, a1: (k - 1.0) / (k + 1.0), a2: 0.0 })
            }
            2 => {
                let r2 = std::f64::consts::SQRT_2;
                let d = 1.0 + r2 * k + k * k;
                let b = k * k / d;
                Ok(Self { b0: b, b1: 2.0 * b, b2: b, a1: 2.0 * (k * k - 1.0) / d, a2: (1.0 - r2 * k + k * k) / d })
            }
            _ => Err(Error::InvalidParameter {
                name: "common.differentiator_order".into(),
                value: order as f64,
                reason: "must be 1 or 2".into(),
            }),
        }
    }

    /// `F(z = 1)`.
    pub fn dc_gain(&self) -> f64 {
        (self.b0 + self.b1 + self.b2) / (1.0 + self.a1 + self.a2)
    }

    /// The states `(z₁, z₂)` of the filter at rest with constant input and output `y` (unit DC gain).
    pub fn steady_state(&self, y: f64) -> (f64, f64) {
        let z2 = (self.b2 - self.a2) * y;
        ((self.b1 - self.a1) * y + z2, z2)
    }

    /// One sample: `(y, z₁', z₂')` for the input `u` and the states `z₁`, `z₂`.
    ///
    /// Real-time: allocation-free.
    #[inline]
    pub fn step(&self, u: f64, z1: f64, z2: f64) -> (f64, f64, f64) {
        let y = self.b0 * u + z1;
        (y, self.b1 * u - self.a1 * y + z2, self.b2 * u - self.a2 * y)
    }
}

/// The filtered differentiator's parameters and scratch.
#[derive(Clone, Debug)]
pub struct Differentiator {
    /// The low-pass after the backward difference.
    pub filter: Biquad,
    period: f64,
    z1: Vec<f64>,
    z2: Vec<f64>,
}

/// The Luenberger observer's gains and scratch.
#[derive(Clone, Debug)]
pub struct Observer {
    /// Position correction gain `l₁` (1).
    pub l1: f64,
    /// Velocity correction gain `l₂` (1; the velocity is corrected by `(l₂/T) r`).
    pub l2: f64,
    period: f64,
    q_hat: Vec<f64>,
    qd_hat: Vec<f64>,
}

impl Observer {
    /// Gains for the double pole `exp(−ω_o T)` (`ω_o` in rad/s, `T` in s).
    pub fn gains(bandwidth: f64, period: f64) -> (f64, f64) {
        let p = (-bandwidth * period).exp();
        (1.0 - p * p, (1.0 - p) * (1.0 - p))
    }

    /// The steady velocity error (rad/s) under an unmodelled constant acceleration `d` (rad/s²):
    /// `d T ((1 + p)/(1 − p) − ½)`, `p = exp(−ω_o T)`.
    pub fn steady_lag(&self, d: f64) -> f64 {
        d * self.period * (self.l1 / self.l2 - 0.5)
    }
}

/// Which velocity the laws get, with its parameters and scratch.
#[derive(Clone, Debug)]
pub enum VelocityEstimator {
    /// The measured `q̇`.
    Measured,
    /// Filtered backward difference.
    Differentiator(Differentiator),
    /// Luenberger observer on the controller's model.
    Observer(Observer),
}

/// The serializable state of a [`VelocityEstimator`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum EstimatorState {
    /// No state.
    Measured,
    /// Differentiator.
    Differentiator {
        /// `q_{k−1}` (rad).
        q_prev: Vec<f64>,
        /// Filter state `z₁` (rad/s).
        z1: Vec<f64>,
        /// Filter state `z₂` (rad/s).
        z2: Vec<f64>,
    },
    /// Observer.
    Observer {
        /// `q̂` after the last correction (rad).
        q: Vec<f64>,
        /// `q̂̇` after the last correction (rad/s).
        qd: Vec<f64>,
        /// The torque commanded at the last tick (N·m), which drives the next prediction.
        tau: Vec<f64>,
    },
}

impl VelocityEstimator {
    /// The filtered differentiator of `order` 1 or 2 at `cutoff_hz` for `n` joints.
    pub fn differentiator(n: usize, order: usize, cutoff_hz: f64, period: f64) -> Result<Self> {
        let filter = Biquad::low_pass(order, cutoff_hz, period)?;
        Ok(Self::Differentiator(Differentiator { filter, period, z1: vec![0.0; n], z2: vec![0.0; n] }))
    }

    /// The observer with bandwidth `bandwidth` (rad/s, > 0) for `n` joints.
    pub fn observer(n: usize, bandwidth: f64, period: f64) -> Result<Self> {
        if !(bandwidth > 0.0 && bandwidth.is_finite()) {
            return Err(Error::InvalidParameter {
                name: "common.observer_bandwidth".into(),
                value: bandwidth,
                reason: "must be finite and > 0 rad/s".into(),
            });
        }
        let (l1, l2) = Observer::gains(bandwidth, period);
        Ok(Self::Observer(Observer { l1, l2, period, q_hat: vec![0.0; n], qd_hat: vec![0.0; n] }))
    }

    /// The name in [`ESTIMATOR_NAMES`].
    pub fn name(&self) -> &'static str {
        match self {
            Self::Measured => ESTIMATOR_NAMES[0],
            Self::Differentiator(_) => ESTIMATOR_NAMES[1],
            Self::Observer(_) => ESTIMATOR_NAMES[2],
        }
    }

    /// The state at activation from the measured `q` moving with `qd` (bumpless). The first
    /// [`output`](Self::output) after activation is for the same measurement (as the
    /// [`Controller`](super::Controller) does it), so the state is the one of the tick before, extrapolated
    /// back along `qd`: `q_{−1} = q − T q̇` and the filter at rest at `q̇` (differentiator); `q̂ = q − T q̇`,
    /// `q̂̇ = q̇` and the last torque `τ = C(q̂, q̇) q̇ + g(q̂) + τ_f(q̇)`, which the model turns into `q̈ = 0`
    /// (observer). The first estimate is then `q̇` exactly. May allocate.
    pub fn activate(&self, model: &Model, ws: &mut Workspace, q: &[f64], qd: &[f64]) -> Result<EstimatorState> {
        let back = |t: f64| -> Vec<f64> { q.iter().zip(qd).map(|(q, v)| q - t * v).collect() };
        Ok(match self {
            Self::Measured => EstimatorState::Measured,
            Self::Differentiator(d) => {
                let (z1, z2): (Vec<f64>, Vec<f64>) = qd.iter().map(|v| d.filter.steady_state(*v)).unzip();
                EstimatorState::Differentiator { q_prev: back(d.period), z1, z2 }
            }
            Self::Observer(o) => {
                let q_hat = back(o.period);
                let zero = vec![0.0; q.len()];
                let mut tau = rnea(model, ws, &q_hat, qd, &zero)?.as_slice().to_vec();
                for (t, (j, v)) in tau.iter_mut().zip(model.joints().iter().zip(qd)) {
                    *t += j.friction().torque(*v);
                }
                EstimatorState::Observer { q: q_hat, qd: qd.to_vec(), tau }
            }
        })
    }

    /// Checks that `state` belongs to this estimator and has `n` joints.
    pub fn check_state(&self, state: &EstimatorState, n: usize) -> Result<()> {
        let ok = match (self, state) {
            (Self::Measured, EstimatorState::Measured) => true,
            (Self::Differentiator(_), EstimatorState::Differentiator { q_prev, z1, z2 }) => {
                [q_prev, z1, z2].iter().all(|v| v.len() == n)
            }
            (Self::Observer(_), EstimatorState::Observer { q, qd, tau }) => [q, qd, tau].iter().all(|v| v.len() == n),
            _ => false,
        };
        if ok {
            Ok(())
        } else {
            Err(Error::Lifecycle {
                call: "restore",
                state: "given the state of another velocity estimator (or another arm)",
            })
        }
    }

    /// The velocity estimate for the measured `q` (and `qd_measured`, used by `measured` only) into
    /// `qd_out`, from `state`, which it does not change; what [`commit`](Self::commit) will store is kept
    /// in the estimator's scratch.
    ///
    /// Real-time: allocation-free.
    pub fn output(
        &mut self,
        model: &Model,
        ws: &mut Workspace,
        state: &EstimatorState,
        q: &[f64],
        qd_measured: &[f64],
        qd_out: &mut DVector<f64>,
    ) -> Result<()> {
        match (self, state) {
            (Self::Measured, EstimatorState::Measured) => qd_out.copy_from_slice(qd_measured),
            (Self::Differentiator(d), EstimatorState::Differentiator { q_prev, z1, z2 }) => {
                check_len("q", q, d.z1.len())?;
                check_len("qd_out", qd_out.as_slice(), d.z1.len())?;
                for i in 0..q.len() {
                    let u = (q[i] - q_prev[i]) / d.period;
                    let (y, a, b) = d.filter.step(u, z1[i], z2[i]);
                    d.z1[i] = a;
                    d.z2[i] = b;
                    qd_out[i] = y;
                }
            }
            (Self::Observer(o), EstimatorState::Observer { q: q_hat, qd: qd_hat, tau }) => {
                check_len("q", q, o.q_hat.len())?;
                check_len("qd_out", qd_out.as_slice(), o.q_hat.len())?;
                let acc = forward_dynamics(model, ws, q_hat, qd_hat, tau)?;
                let t = o.period;
                for i in 0..q.len() {
                    let q_bar = q_hat[i] + t * qd_hat[i] + 0.5 * t * t * acc[i];
                    let qd_bar = qd_hat[i] + t * acc[i];
                    let r = q[i] - q_bar;
                    o.q_hat[i] = q_bar + o.l1 * r;
                    o.qd_hat[i] = qd_bar + o.l2 / t * r;
                    qd_out[i] = o.qd_hat[i];
                }
            }
            _ => {
                return Err(Error::Lifecycle {
                    call: "output",
                    state: "holding the state of another velocity estimator",
                })
            }
        }
        Ok(())
    }

    /// Stores what the last [`output`](Self::output) computed for the same `q`, and `tau`, the torque
    /// commanded at this tick (N·m; the observer's next prediction uses it).
    ///
    /// Real-time: allocation-free.
    pub fn commit(&self, state: &mut EstimatorState, q: &[f64], tau: &[f64]) -> Result<()> {
        match (self, state) {
            (Self::Measured, EstimatorState::Measured) => {}
            (Self::Differentiator(d), EstimatorState::Differentiator { q_prev, z1, z2 }) => {
                q_prev.copy_from_slice(q);
                z1.copy_from_slice(&d.z1);
                z2.copy_from_slice(&d.z2);
            }
            (Self::Observer(o), EstimatorState::Observer { q: q_hat, qd: qd_hat, tau: tau_last }) => {
                q_hat.copy_from_slice(&o.q_hat);
                qd_hat.copy_from_slice(&o.qd_hat);
                tau_last.copy_from_slice(tau);
            }
            _ => {
                return Err(Error::Lifecycle {
                    call: "commit",
                    state: "holding the state of another velocity estimator",
                })
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn low_pass_has_unit_dc_gain_a_zero_at_nyquist_and_the_cutoff_at_minus_3_db() {
        let t = 1e-3;
        for order in [1, 2] {
            let f = Biquad::low_pass(order, 50.0, t).unwrap();
            assert!((f.dc_gain() - 1.0).abs() < 1e-12, "order {order}: {}", f.dc_gain());
            // F(z = −1): numerator b0 − b1 + b2 vanishes
            assert!((f.b0 - f.b1 + f.b2).abs() < 1e-15);
            // |F(e^{iωT})| at the cutoff is 1/√2 (prewarped Tustin maps the analog cutoff exactly)
            let w = 2.0 * std::f64::consts::PI * 50.0 * t;
            let z = nalgebra::Complex::new(w.cos(), -w.sin()); // z⁻¹
            let num = f.b0 + z * f.b1 + z * z * f.b2;
            let den = 1.0 + z * f.a1 + z * z * f.a2;
            assert!(((num / den).norm() - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-12, "order {order}");
        }
        assert!(Biquad::low_pass(1, 500.0, t).is_err(), "at Nyquist");
        assert!(Biquad::low_pass(3, 50.0, t).is_err());
    }

    #[test]
    fn steady_state_is_a_fixed_point() {
        let f = Biquad::low_pass(2, 30.0, 1e-3).unwrap();
        let (z1, z2) = f.steady_state(0.7);
        let (y, a, b) = f.step(0.7, z1, z2);
        assert!((y - 0.7).abs() < 1e-14 && (a - z1).abs() < 1e-14 && (b - z2).abs() < 1e-14);
    }

    #[test]
    fn observer_poles_are_the_requested_double_pole() {
        let (w, t) = (300.0, 1e-3);
        let (l1, l2) = Observer::gains(w, t);
        let p = (-w * t).exp();
        // z² − (2 − l1 − l2) z + (1 − l1) = (z − p)²
        assert!(((2.0 - l1 - l2) - 2.0 * p).abs() < 1e-14);
        assert!(((1.0 - l1) - p * p).abs() < 1e-14);
    }
}
