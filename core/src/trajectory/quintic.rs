//! Quintic point-to-point: `q(t) = q₀ + (q₁ − q₀) s(t/T)`, `s(τ) = 10τ³ − 15τ⁴ + 6τ⁵`.
//!
//! `s` is the unique quintic with `s(0) = 0`, `s(1) = 1` and zero first and second derivatives at both
//! ends (Lynch & Park, *Modern Robotics*, 2017, §9.2.2.1; Siciliano et al., *Robotics: Modelling,
//! Planning and Control*, 2009, §4.2.1): `ds/dτ = 30τ²(1 − τ)²`, `d²s/dτ² = 60τ(1 − τ)(1 − 2τ)`. Peak
//! velocity `15/8 |q₁ − q₀| / T` at `τ = 1/2`, peak acceleration `10/√3 |q₁ − q₀| / T²` at
//! `τ = 1/2 ∓ √3/6`. `s(τ) + s(1 − τ) = 1`, which makes the endpoints exact (see `blend`).

use super::{blend, check_positive, check_vector};
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// The quintic time scaling `[s, ds/dτ, d²s/dτ²]` at `τ ∈ [0, 1]` (not clamped).
///
/// Real-time: allocation-free.
#[inline]
pub fn quintic_scaling(tau: f64) -> [f64; 3] {
    let u = 1.0 - tau;
    [s(tau), 30.0 * tau * tau * u * u, 60.0 * tau * u * (1.0 - 2.0 * tau)]
}

/// `s(τ) = τ³ (10 − 15τ + 6τ²)`.
#[inline(always)]
pub(crate) fn s(tau: f64) -> f64 {
    tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau))
}

/// Rest-to-rest quintic from `q0` to `q1` in `duration` (every joint on the same time scaling).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "QuinticSpec", into = "QuinticSpec")]
pub struct Quintic {
    q0: Vec<f64>,
    q1: Vec<f64>,
    duration: f64,
}

#[derive(Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct QuinticSpec {
    q0: Vec<f64>,
    q1: Vec<f64>,
    duration: f64,
}

impl TryFrom<QuinticSpec> for Quintic {
    type Error = Error;
    fn try_from(s: QuinticSpec) -> Result<Self> {
        Quintic::new(&s.q0, &s.q1, s.duration)
    }
}

impl From<Quintic> for QuinticSpec {
    fn from(x: Quintic) -> Self {
        QuinticSpec { q0: x.q0, q1: x.q1, duration: x.duration }
    }
}

impl Quintic {
    /// From `q0` to `q1` (same length, finite; rad or m) in `duration > 0` (s).
    pub fn new(q0: &[f64], q1: &[f64], duration: f64) -> Result<Self> {
        check_vector("q0", q0, q0.len())?;
        check_vector("q1", q1, q0.len())?;
        check_positive("duration", duration)?;
        Ok(Self::from_parts(q0.to_vec(), q1.to_vec(), duration))
    }

    /// Without validation (the caller guarantees what [`new`](Self::new) checks).
    pub(crate) fn from_parts(q0: Vec<f64>, q1: Vec<f64>, duration: f64) -> Self {
        Self { q0, q1, duration }
    }

    /// Number of joints.
    pub fn n(&self) -> usize {
        self.q0.len()
    }

    /// Duration `T` (s).
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// Start position (rad or m).
    pub fn q0(&self) -> &[f64] {
        &self.q0
    }

    /// Goal position (rad or m).
    pub fn q1(&self) -> &[f64] {
        &self.q1
    }

    /// Real-time: allocation-free. `t ∈ [0, T]`.
    pub(crate) fn eval(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        let big_t = self.duration;
        let tau = t / big_t;
        let [_, ds, dds] = quintic_scaling(tau);
        for i in 0..self.q0.len() {
            let (a, b) = (self.q0[i], self.q1[i]);
            q[i] = blend(a, b, tau, s);
            qd[i] = (b - a) * ds / big_t;
            qdd[i] = (b - a) * dds / (big_t * big_t);
        }
    }
}
