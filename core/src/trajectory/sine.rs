//! Sinusoids that start at rest: `Sine` `q_i(t) = q₀,i + a_i (1 − cos ωt)` and the excitation `MultiSine`
//! `q_i(t) = q₀,i + w(t) Σ_k a_ik (1 − cos ω_ik t)`, `ω = 2πf`.
//!
//! Each term `a (1 − cos ωt)` lies between 0 and `2a`, so `q_i − q₀,i` lies in
//! `[2 Σ_k min(a_ik, 0), 2 Σ_k max(a_ik, 0)]` (the amplitude-sum bound, [`MultiSine::bounds`]); the taper
//! `0 ≤ w ≤ 1` keeps it there because that interval holds 0. `q(0) = q₀`, `q̇(0) = 0`. The taper
//! `w(t) = s(t/T_w)` on `[0, T_w]`, 1 in the middle, `s((T − t)/T_w)` on `[T − T_w, T]` with the quintic
//! `s(τ) = 10τ³ − 15τ⁴ + 6τ⁵` makes the multi-sine also end at rest at `q₀` with `q̈ = 0` at both ends:
//! with `S = Σ a (1 − cos ωt)`, `q̇ = ẇS + wṠ` and `q̈ = ẅS + 2ẇṠ + wS̈`, all zero where `w = ẇ = ẅ = 0`.
//! Sums of sinusoids of distinct, pairwise incommensurate frequencies are persistently exciting
//! (Swevers, Ganseman, Tükel, De Schutter & Van Brussel, "Optimal robot excitation and identification",
//! IEEE Trans. Robot. Autom. 13(5), 1997, use finite Fourier series the same way).

use super::{check_positive, check_vector, quintic};
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// `q_i(t) = q0_i + amplitude_i (1 − cos 2π·frequency·t)` on `[0, duration]`: starts at rest at `q0`,
/// swings between `q0` and `q0 + 2 amplitude`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "SineSpec", into = "SineSpec")]
pub struct Sine {
    spec: SineSpec,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SineSpec {
    q0: Vec<f64>,
    amplitude: Vec<f64>,
    frequency: f64,
    duration: f64,
}

impl TryFrom<SineSpec> for Sine {
    type Error = Error;
    fn try_from(s: SineSpec) -> Result<Self> {
        Sine::new(&s.q0, &s.amplitude, s.frequency, s.duration)
    }
}

impl From<Sine> for SineSpec {
    fn from(x: Sine) -> Self {
        x.spec
    }
}

impl Sine {
    /// `q0`, `amplitude` (signed; rad or m) of the same length, `frequency > 0` (Hz), `duration > 0` (s).
    pub fn new(q0: &[f64], amplitude: &[f64], frequency: f64, duration: f64) -> Result<Self> {
        check_vector("q0", q0, q0.len())?;
        check_vector("amplitude", amplitude, q0.len())?;
        check_positive("frequency", frequency)?;
        check_positive("duration", duration)?;
        Ok(Self::from_parts(q0.to_vec(), amplitude.to_vec(), frequency, duration))
    }

    /// Without validation.
    pub(crate) fn from_parts(q0: Vec<f64>, amplitude: Vec<f64>, frequency: f64, duration: f64) -> Self {
        Self { spec: SineSpec { q0, amplitude, frequency, duration } }
    }

    /// Number of joints.
    pub fn n(&self) -> usize {
        self.spec.q0.len()
    }

    /// Duration (s).
    pub fn duration(&self) -> f64 {
        self.spec.duration
    }

    /// Start position `q0` (rad or m).
    pub fn q0(&self) -> &[f64] {
        &self.spec.q0
    }

    /// Range of joint `i`: `(min, max)` of `q0 + a (1 − cos)`, i.e. `q0` and `q0 + 2a` in order.
    pub fn bounds(&self, i: usize) -> (f64, f64) {
        let (q0, a) = (self.spec.q0[i], self.spec.amplitude[i]);
        (q0 + 2.0 * a.min(0.0), q0 + 2.0 * a.max(0.0))
    }

    /// Real-time: allocation-free. `t ∈ [0, T]`.
    pub(crate) fn eval(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        let omega = TAU * self.spec.frequency;
        let (sin, cos) = (omega * t).sin_cos();
        for i in 0..self.n() {
            let a = self.spec.amplitude[i];
            q[i] = self.spec.q0[i] + a * (1.0 - cos);
            qd[i] = a * omega * sin;
            qdd[i] = a * omega * omega * cos;
        }
    }
}

/// One term `amplitude (1 − cos 2π·frequency·t)` of a [`MultiSine`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SineTerm {
    /// Signed amplitude `a` (rad or m); the term swings between 0 and `2a`.
    pub amplitude: f64,
    /// Frequency `f > 0` (Hz).
    pub frequency: f64,
}

/// `q_i(t) = q0_i + w(t) Σ_k a_ik (1 − cos 2π f_ik t)` with a quintic taper `w` of `taper` seconds at each
/// end (see the module doc): starts and ends at rest at `q0`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "MultiSineSpec", into = "MultiSineSpec")]
pub struct MultiSine {
    spec: MultiSineSpec,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct MultiSineSpec {
    q0: Vec<f64>,
    terms: Vec<Vec<SineTerm>>,
    taper: f64,
    duration: f64,
}

impl TryFrom<MultiSineSpec> for MultiSine {
    type Error = Error;
    fn try_from(s: MultiSineSpec) -> Result<Self> {
        MultiSine::new(&s.q0, s.terms, s.taper, s.duration)
    }
}

impl From<MultiSine> for MultiSineSpec {
    fn from(x: MultiSine) -> Self {
        x.spec
    }
}

impl MultiSine {
    /// `terms[i]` are joint `i`'s terms (any number, amplitudes finite, frequencies `> 0` Hz);
    /// `0 ≤ taper ≤ duration / 2` (s; 0: no taper, the motion then ends wherever the sum is);
    /// `duration > 0` (s).
    pub fn new(q0: &[f64], terms: Vec<Vec<SineTerm>>, taper: f64, duration: f64) -> Result<Self> {
        check_vector("q0", q0, q0.len())?;
        if terms.len() != q0.len() {
            return Err(Error::SizeMismatch {
                what: "terms (one list per joint)",
                expected: q0.len(),
                actual: terms.len(),
            });
        }
        check_positive("duration", duration)?;
        for (i, list) in terms.iter().enumerate() {
            for (k, term) in list.iter().enumerate() {
                if !term.amplitude.is_finite() {
                    return Err(Error::InvalidParameter {
                        name: format!("terms[{i}][{k}].amplitude"),
                        value: term.amplitude,
                        reason: "must be finite".into(),
                    });
                }
                check_positive(&format!("terms[{i}][{k}].frequency"), term.frequency)?;
            }
        }
        if !(taper >= 0.0 && taper <= duration / 2.0) {
            return Err(Error::InvalidParameter {
                name: "taper".into(),
                value: taper,
                reason: format!("must be in [0, duration/2 = {}] s", duration / 2.0),
            });
        }
        Ok(Self::from_parts(q0.to_vec(), terms, taper, duration))
    }

    /// Without validation.
    pub(crate) fn from_parts(q0: Vec<f64>, terms: Vec<Vec<SineTerm>>, taper: f64, duration: f64) -> Self {
        Self { spec: MultiSineSpec { q0, terms, taper, duration } }
    }

    /// Number of joints.
    pub fn n(&self) -> usize {
        self.spec.q0.len()
    }

    /// Duration (s).
    pub fn duration(&self) -> f64 {
        self.spec.duration
    }

    /// Start (and, with a taper, end) position `q0` (rad or m).
    pub fn q0(&self) -> &[f64] {
        &self.spec.q0
    }

    /// Terms of joint `i`.
    pub fn terms(&self, i: usize) -> &[SineTerm] {
        &self.spec.terms[i]
    }

    /// Taper duration at each end (s).
    pub fn taper(&self) -> f64 {
        self.spec.taper
    }

    /// The amplitude-sum bound on joint `i`: `q0 + 2 Σ min(a, 0) ≤ q_i(t) ≤ q0 + 2 Σ max(a, 0)` for all `t`.
    pub fn bounds(&self, i: usize) -> (f64, f64) {
        let q0 = self.spec.q0[i];
        let terms = &self.spec.terms[i];
        (
            q0 + 2.0 * terms.iter().map(|x| x.amplitude.min(0.0)).sum::<f64>(),
            q0 + 2.0 * terms.iter().map(|x| x.amplitude.max(0.0)).sum::<f64>(),
        )
    }

    /// Taper `[w, ẇ, ẅ]` at `t`.
    fn window(&self, t: f64) -> [f64; 3] {
        let (tw, big_t) = (self.spec.taper, self.spec.duration);
        if tw > 0.0 && t < tw {
            let [w, dw, ddw] = quintic::quintic_scaling(t / tw);
            [w, dw / tw, ddw / (tw * tw)]
        } else if tw > 0.0 && t > big_t - tw {
            let [w, dw, ddw] = quintic::quintic_scaling(((big_t - t) / tw).max(0.0));
            [w, -dw / tw, ddw / (tw * tw)]
        } else {
            [1.0, 0.0, 0.0]
        }
    }

    /// Real-time: allocation-free. `t ∈ [0, T]`.
    pub(crate) fn eval(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        let [w, dw, ddw] = self.window(t);
        for i in 0..self.n() {
            let (mut s, mut ds, mut dds) = (0.0, 0.0, 0.0);
            for term in &self.spec.terms[i] {
                let omega = TAU * term.frequency;
                let (sin, cos) = (omega * t).sin_cos();
                s += term.amplitude * (1.0 - cos);
                ds += term.amplitude * omega * sin;
                dds += term.amplitude * omega * omega * cos;
            }
            q[i] = self.spec.q0[i] + w * s;
            qd[i] = dw * s + w * ds;
            qdd[i] = ddw * s + 2.0 * dw * ds + w * dds;
        }
    }
}
