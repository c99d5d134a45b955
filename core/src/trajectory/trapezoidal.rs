//! Trapezoidal velocity, synchronized: joint `i` accelerates at `a_max,i`, cruises at `v_i ≤ v_max,i`,
//! decelerates at `a_max,i`, and every joint arrives at the time of the slowest one.
//!
//! Alone, joint `i` moving `h_i = |q₁,i − q₀,i|` needs `T_i = h_i / v_max + v_max / a_max` when
//! `h_i ≥ v_max² / a_max` (trapezoid) and `T_i = 2 √(h_i / a_max)` when the distance is too short to reach
//! `v_max` (triangle). All joints take `T = max_i T_i`. Given `T` and `a = a_max,i`, the cruise velocity
//! solves `v² − aTv + ah = 0`; its smaller root, in the cancellation-free form
//! `v_i = 2ah / (aT + √(a²T² − 4ah))`, is real because `T ≥ T_i ≥ 2√(h/a)` and at most `v_max,i` because
//! it decreases with `T`. The ramps last `T_a,i = v_i / a` (Siciliano et al., *Robotics: Modelling,
//! Planning and Control*, 2009, §4.2.1; Biagiotti & Melchiorri, *Trajectory Planning for Automatic
//! Machines and Robots*, 2008, §3.2). With `σ = sign(q₁ − q₀)`:
//!
//! ```text
//! t < T_a:            q = q₀ + σ a t²/2,           q̇ = σ a t,        q̈ = σ a
//! T_a ≤ t ≤ T − T_a:  q = q₀ + σ (v t − v²/(2a)),  q̇ = σ v,          q̈ = 0
//! t > T − T_a:        q = q₁ − σ a (T − t)²/2,     q̇ = σ a (T − t),  q̈ = −σ a
//! ```
//!
//! `q` and `q̇` are continuous; `q̈` jumps at the phase changes (the profile's nature).

use super::check_vector;
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// The defining data of a [`Trapezoidal`] (also its serialized form).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrapezoidalSpec {
    /// Start position (rad or m).
    pub q0: Vec<f64>,
    /// Goal position (rad or m).
    pub q1: Vec<f64>,
    /// Velocity limit per joint, `> 0` (rad/s or m/s; `+∞` allowed: then the profile is a triangle).
    pub v_max: Vec<f64>,
    /// Acceleration limit per joint, finite and `> 0` (rad/s² or m/s²).
    pub a_max: Vec<f64>,
}

/// Synchronized trapezoidal velocity profiles (see the module doc).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "TrapezoidalSpec", into = "TrapezoidalSpec")]
pub struct Trapezoidal {
    spec: TrapezoidalSpec,
    /// Common duration `T` (s).
    duration: f64,
    /// Cruise speed `v_i ≥ 0` per joint.
    v: Vec<f64>,
}

impl TryFrom<TrapezoidalSpec> for Trapezoidal {
    type Error = Error;
    fn try_from(spec: TrapezoidalSpec) -> Result<Self> {
        Trapezoidal::new(spec)
    }
}

impl From<Trapezoidal> for TrapezoidalSpec {
    fn from(x: Trapezoidal) -> Self {
        x.spec
    }
}

impl Trapezoidal {
    /// Plans the profiles; all vectors have the same length, positions finite.
    pub fn new(spec: TrapezoidalSpec) -> Result<Self> {
        let n = spec.q0.len();
        check_vector("q0", &spec.q0, n)?;
        check_vector("q1", &spec.q1, n)?;
        crate::error::check_len("v_max", &spec.v_max, n)?;
        check_vector("a_max", &spec.a_max, n)?;
        for i in 0..n {
            if spec.v_max[i].is_nan() || spec.v_max[i] <= 0.0 {
                return Err(Error::InvalidParameter {
                    name: format!("v_max[{i}]"),
                    value: spec.v_max[i],
                    reason: "must be > 0".into(),
                });
            }
            if spec.a_max[i] <= 0.0 {
                return Err(Error::InvalidParameter {
                    name: format!("a_max[{i}]"),
                    value: spec.a_max[i],
                    reason: "must be finite and > 0".into(),
                });
            }
        }
        let alone = |i: usize| {
            let (h, v, a) = ((spec.q1[i] - spec.q0[i]).abs(), spec.v_max[i], spec.a_max[i]);
            if h >= v * v / a {
                h / v + v / a
            } else {
                2.0 * (h / a).sqrt()
            }
        };
        let duration = (0..n).map(alone).fold(0.0, f64::max);
        let v = (0..n)
            .map(|i| {
                let (h, a) = ((spec.q1[i] - spec.q0[i]).abs(), spec.a_max[i]);
                if h == 0.0 {
                    return 0.0;
                }
                let disc = (a * a * duration * duration - 4.0 * a * h).max(0.0);
                // the slowest joint reaches exactly v_max (or a/2·T in a triangle); rounding may overshoot
                (2.0 * a * h / (a * duration + disc.sqrt())).min(spec.v_max[i])
            })
            .collect();
        if !(duration.is_finite()) {
            return Err(Error::InvalidParameter {
                name: "duration".into(),
                value: duration,
                reason: "the profile's duration is not finite".into(),
            });
        }
        Ok(Self { spec, duration, v })
    }

    /// Number of joints.
    pub fn n(&self) -> usize {
        self.spec.q0.len()
    }

    /// Common duration `T = max_i T_i` (s); 0 when no joint moves.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// The defining data.
    pub fn spec(&self) -> &TrapezoidalSpec {
        &self.spec
    }

    /// Cruise speed `v_i` per joint (rad/s or m/s), `≤ v_max,i`.
    pub fn cruise_velocity(&self) -> &[f64] {
        &self.v
    }

    /// Real-time: allocation-free. `t ∈ [0, T]`.
    pub(crate) fn eval(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        let big_t = self.duration;
        for i in 0..self.n() {
            let (q0, q1, a, v) = (self.spec.q0[i], self.spec.q1[i], self.spec.a_max[i], self.v[i]);
            let sigma = if q1 >= q0 { 1.0 } else { -1.0 };
            let t_a = v / a;
            let (p, pd, pdd) = if v == 0.0 {
                (q0, 0.0, 0.0)
            } else if t < t_a {
                (q0 + sigma * a * t * t / 2.0, a * t, a)
            } else if t <= big_t - t_a {
                (q0 + sigma * (v * t - v * v / (2.0 * a)), v, 0.0)
            } else {
                let r = big_t - t;
                (q1 - sigma * a * r * r / 2.0, a * r, -a)
            };
            q[i] = p;
            qd[i] = sigma * pd;
            qdd[i] = sigma * pdd;
        }
    }
}
