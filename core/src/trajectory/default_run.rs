//! The default runs of `rmc sim`, a pure function of the joint limits.
//!
//! Per joint, with range `[lo, hi]` (`[−π, π]` when infinite, e.g. a continuous joint) and `r = hi − lo`:
//! the band `[lo + 0.05 r, hi − 0.05 r]`, `q_start = clamp(0, band)`, `q_goal = clamp(q_start + 0.5, band)`,
//! the direction `σ = ±1` toward the side of the band with more room from `q_start`, and `room` that
//! distance.
//!
//! - `quintic`: rest-to-rest quintic `q_start → q_goal` in 2 s, then hold 1 s (3 s).
//! - `sine`: `q = q_start + σ A (1 − cos(2π·0.5 t))` for 10 s, `A = min(0.3, room/2)`: starts at rest at
//!   `q_start`, stays in `q_start + σ[0, 2A] ⊂ band` (never clamped), ends at rest (5 periods).
//! - `excite`: multi-sine, per joint `K = 4` terms `a_k (1 − cos 2πf_k t)`, all of sign `σ` with
//!   `Σ|a_k| = A` (same `A`), so by the amplitude-sum bound `q ∈ q_start + σ[0, 2A] ⊂ band`; a 1 s
//!   quintic taper at both ends, for 10 s: starts and ends at rest at `q_start`. Term `k` of joint `i`
//!   has `f = 0.15 + 0.6 frac(√p) Hz` with `p` the `(Ki + k)`-th prime: in `[0.15, 0.75)` Hz, and pairwise
//!   incommensurate (`f = c + 0.6√p` with rational `c`, and `1, √p, √p'` are linearly independent over ℚ
//!   for distinct primes), so no two terms share a period: persistently exciting for adaptation and
//!   identification. `a_k ∝ 1/f_k` gives every term the same velocity amplitude.
//!
//! `rmc sim` runs them through [`fit_to_limits`](super::fit_to_limits) (`quintic_within_limits` and the
//! others): scaled down (the step, the amplitudes) until the torque the model needs stays within 80 % of
//! every effort limit and the velocity within 80 % of every velocity limit, with a note naming the joint
//! that limited it.

use super::{Hold, JointTrajectory, MultiSine, Quintic, Sequence, Sine, SineTerm};
use crate::error::{Error, Result};
use crate::model::{JointLimits, Model};
use std::f64::consts::PI;

/// Start, goal and band of the default runs (rad or m, one entry per joint; see the module doc).
#[derive(Clone, Debug, PartialEq)]
pub struct DefaultRun {
    /// `clamp(0, band)`.
    pub q_start: Vec<f64>,
    /// `clamp(q_start + 0.5, band)`.
    pub q_goal: Vec<f64>,
    /// Lower edge of the band, `lo + 0.05 r`.
    pub band_lo: Vec<f64>,
    /// Upper edge of the band, `hi − 0.05 r`.
    pub band_hi: Vec<f64>,
}

impl DefaultRun {
    /// Fraction of the range kept free at each end.
    pub const MARGIN: f64 = 0.05;
    /// Step from start to goal of the quintic run (rad or m).
    pub const GOAL_STEP: f64 = 0.5;
    /// Motion time of the quintic run (s).
    pub const QUINTIC_MOTION: f64 = 2.0;
    /// Hold after the quintic motion (s).
    pub const QUINTIC_HOLD: f64 = 1.0;
    /// Largest sine / excitation amplitude `A` (rad or m).
    pub const MAX_AMPLITUDE: f64 = 0.3;
    /// Frequency of the sine run (Hz).
    pub const SINE_FREQUENCY: f64 = 0.5;
    /// Duration of the sine and excitation runs (s).
    pub const DURATION: f64 = 10.0;
    /// Terms per joint of the excitation.
    pub const EXCITE_TERMS: usize = 4;
    /// Taper at each end of the excitation (s).
    pub const EXCITE_TAPER: f64 = 1.0;

    /// From the joint limits (one per joint); a NaN limit or `lower > upper` is an error. A one-sided
    /// infinite range keeps its finite side and spans 2π from it.
    pub fn new(limits: &[JointLimits]) -> Result<Self> {
        let n = limits.len();
        let (mut q_start, mut q_goal, mut band_lo, mut band_hi) =
            (Vec::with_capacity(n), Vec::with_capacity(n), Vec::with_capacity(n), Vec::with_capacity(n));
        for (i, l) in limits.iter().enumerate() {
            if l.lower.is_nan() || l.upper.is_nan() || l.lower > l.upper {
                return Err(Error::InvalidParameter {
                    name: format!("joint {i} lower limit"),
                    value: l.lower,
                    reason: format!("must be ≤ the upper limit {}", l.upper),
                });
            }
            let (lo, hi) = match (l.lower.is_finite(), l.upper.is_finite()) {
                (true, true) => (l.lower, l.upper),
                (false, false) => (-PI, PI),
                (true, false) => (l.lower, l.lower + 2.0 * PI),
                (false, true) => (l.upper - 2.0 * PI, l.upper),
            };
            let r = hi - lo;
            let (b_lo, b_hi) = (lo + Self::MARGIN * r, hi - Self::MARGIN * r);
            // max-then-min, not f64::clamp: it cannot panic if rounding left b_lo a hair above b_hi
            let clamp = |x: f64| x.max(b_lo).min(b_hi);
            let start = clamp(0.0);
            q_start.push(start);
            q_goal.push(clamp(start + Self::GOAL_STEP));
            band_lo.push(b_lo);
            band_hi.push(b_hi);
        }
        Ok(Self { q_start, q_goal, band_lo, band_hi })
    }

    /// From a model's joint limits.
    pub fn from_model(model: &Model) -> Result<Self> {
        let limits: Vec<JointLimits> = model.joints().iter().map(|j| *j.limits()).collect();
        Self::new(&limits)
    }

    /// Number of joints.
    pub fn n(&self) -> usize {
        self.q_start.len()
    }

    /// Direction `σ_i = ±1` toward the side with more room from `q_start`, and that room (≥ 0).
    pub fn direction(&self, i: usize) -> (f64, f64) {
        let (up, down) = (self.band_hi[i] - self.q_start[i], self.q_start[i] - self.band_lo[i]);
        if up >= down {
            (1.0, up.max(0.0))
        } else {
            (-1.0, down.max(0.0))
        }
    }

    /// Amplitude bound `A_i = min(0.3, room/2)` of the sine and excitation runs, so that `2A_i ≤ room`.
    pub fn amplitude(&self, i: usize) -> f64 {
        Self::MAX_AMPLITUDE.min(self.direction(i).1 / 2.0)
    }

    /// `q_start → q_goal` in 2 s (rest-to-rest quintic), then hold `q_goal` for 1 s: 3 s.
    pub fn quintic(&self) -> JointTrajectory {
        self.quintic_scaled(1.0)
    }

    /// [`quintic`](Self::quintic) with the step scaled: `q_start → q_start + c (q_goal − q_start)`.
    pub fn quintic_scaled(&self, c: f64) -> JointTrajectory {
        let goal: Vec<f64> = self.q_start.iter().zip(&self.q_goal).map(|(s, g)| s + c * (g - s)).collect();
        let motion = Quintic::from_parts(self.q_start.clone(), goal.clone(), Self::QUINTIC_MOTION);
        let hold = Hold::from_parts(goal, Self::QUINTIC_HOLD);
        Sequence::from_parts(vec![motion.into(), hold.into()]).into()
    }

    /// `q_i = q_start,i + σ_i A_i (1 − cos(2π·0.5·t))` for 10 s.
    pub fn sine(&self) -> JointTrajectory {
        self.sine_scaled(1.0)
    }

    /// [`sine`](Self::sine) with every amplitude scaled by `c`.
    pub fn sine_scaled(&self, c: f64) -> JointTrajectory {
        let amplitude = (0..self.n()).map(|i| c * self.direction(i).0 * self.amplitude(i)).collect();
        Sine::from_parts(self.q_start.clone(), amplitude, Self::SINE_FREQUENCY, Self::DURATION).into()
    }

    /// Multi-sine excitation for 10 s (see the module doc).
    pub fn excite(&self) -> JointTrajectory {
        self.excite_scaled(1.0)
    }

    /// [`excite`](Self::excite) with every amplitude scaled by `c`.
    pub fn excite_scaled(&self, c: f64) -> JointTrajectory {
        let k_terms = Self::EXCITE_TERMS;
        let primes = primes(k_terms * self.n());
        let terms = (0..self.n())
            .map(|i| {
                let frequencies: Vec<f64> =
                    (0..k_terms).map(|k| 0.15 + 0.6 * (primes[k_terms * i + k] as f64).sqrt().fract()).collect();
                let weight_sum: f64 = frequencies.iter().map(|f| 1.0 / f).sum();
                let a = c * self.direction(i).0 * self.amplitude(i);
                frequencies.iter().map(|&f| SineTerm { amplitude: a * (1.0 / f) / weight_sum, frequency: f }).collect()
            })
            .collect();
        MultiSine::from_parts(self.q_start.clone(), terms, Self::EXCITE_TAPER, Self::DURATION).into()
    }
}

/// The first `count` primes (trial division; count is a few dozen).
fn primes(count: usize) -> Vec<u64> {
    let mut found: Vec<u64> = Vec::with_capacity(count);
    let mut candidate = 2;
    while found.len() < count {
        if found.iter().take_while(|&&p| p * p <= candidate).all(|&p| candidate % p != 0) {
            found.push(candidate);
        }
        candidate += 1;
    }
    found
}
