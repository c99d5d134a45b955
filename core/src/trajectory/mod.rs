//! Reference trajectories: pure sampling functions `t ↦ (q, q̇, q̈)` in joint space, `t ↦ (x, ẋ, ẍ, R, ω, ω̇)`
//! in task space.
//!
//! | kind | law | continuity | file |
//! |---|---|---|---|
//! | [`Quintic`] | `q = q₀ + (q₁ − q₀) s(t/T)`, `s(τ) = 10τ³ − 15τ⁴ + 6τ⁵` | C² | `quintic.rs` |
//! | [`Trapezoidal`] | ramps at `a_max,i`, cruise `v_i ≤ v_max,i`, every joint ends at `T = max_i T_i` | C¹ | `trapezoidal.rs` |
//! | [`ViaPoints`] | piecewise quintic Hermite, harmonic-mean via velocities, zero via accelerations | C² | `via_points.rs` |
//! | [`Sine`] | `q = q₀ + a (1 − cos 2πf t)` | C^∞ | `sine.rs` |
//! | [`MultiSine`] | `q_i = q₀,i + w(t) Σ_k a_ik (1 − cos 2πf_ik t)`, taper `w` | C² | `sine.rs` |
//! | [`Spline`] | clamped cubic spline through `(t_k, q_k)`, from CSV `t,q_1..q_n` | C² | `spline.rs`, `csv.rs` |
//! | [`Hold`] | `q = q₀` | C^∞ | `hold.rs` |
//! | [`Sequence`] | parts one after the other | C⁰ checked | `sequence.rs` |
//! | [`TaskTrajectory`] | position quintic, orientation slerp on the same `s(t)` | C² | `task.rs` |
//! | [`DefaultRun`] | the default runs of `rmc sim`, from the joint limits | | `default_run.rs` |
//! | [`fit_to_limits`] | a default run scaled down to the effort and velocity limits | | `effort.rs` |
//!
//! Every trajectory runs on `t ∈ [0, T]`, `T =` [`JointTrajectory::duration`]. Outside it holds: for
//! `t < 0` the first position, for `t > T` the last, both with `q̇ = q̈ = 0`. Constructors validate their
//! input and may allocate; [`JointTrajectory::sample_into`] is real-time (allocation-free).
//! [`check_within_limits`] and [`check_start_near`] are the checks a caller runs before starting one.
//! Units: rad (or m for prismatic joints), s.

mod checks;
mod csv;
mod default_run;
mod effort;
mod hold;
mod quintic;
mod sequence;
mod sine;
mod spline;
mod task;
mod trapezoidal;
mod via_points;

pub use checks::{check_start_near, check_within_limits};
pub use default_run::DefaultRun;
pub use effort::{fit_to_limits, limit_ratios, Fit, Limit, Unreachable, LIMIT_MARGIN, MIN_SCALE, SAMPLE_STEP};
pub use hold::Hold;
pub use quintic::{quintic_scaling, Quintic};
pub use sequence::Sequence;
pub use sine::{MultiSine, Sine, SineTerm};
pub use spline::Spline;
pub use task::{TaskSample, TaskTrajectory};
pub use trapezoidal::{Trapezoidal, TrapezoidalSpec};
pub use via_points::ViaPoints;

use crate::error::{check_finite, check_len, Error, Result};
use serde::{Deserialize, Serialize};

/// A joint-space trajectory of `n` joints on `[0, duration]`.
///
/// Serializes with a `kind` tag (`{"kind": "quintic", "q0": [..], "q1": [..], "duration": 2.0}`); only
/// the defining data is stored, and deserializing validates it as the constructor does.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum JointTrajectory {
    /// Rest-to-rest quintic from `q0` to `q1`.
    Quintic(Quintic),
    /// Synchronized trapezoidal velocity profiles under velocity and acceleration limits.
    Trapezoidal(Trapezoidal),
    /// C² piecewise quintic through via points.
    ViaPoints(ViaPoints),
    /// One sinusoid per joint, starting at rest.
    Sine(Sine),
    /// A sum of sinusoids per joint (excitation), starting and ending at rest.
    MultiSine(MultiSine),
    /// Clamped cubic spline through points (e.g. read from CSV).
    Spline(Spline),
    /// A constant position.
    Hold(Hold),
    /// Several trajectories one after the other.
    Sequence(Sequence),
}

impl JointTrajectory {
    /// Number of joints `n`.
    pub fn n(&self) -> usize {
        match self {
            JointTrajectory::Quintic(x) => x.n(),
            JointTrajectory::Trapezoidal(x) => x.n(),
            JointTrajectory::ViaPoints(x) => x.n(),
            JointTrajectory::Sine(x) => x.n(),
            JointTrajectory::MultiSine(x) => x.n(),
            JointTrajectory::Spline(x) => x.n(),
            JointTrajectory::Hold(x) => x.n(),
            JointTrajectory::Sequence(x) => x.n(),
        }
    }

    /// Duration `T` (s); the trajectory is defined on `[0, T]` and holds outside.
    pub fn duration(&self) -> f64 {
        match self {
            JointTrajectory::Quintic(x) => x.duration(),
            JointTrajectory::Trapezoidal(x) => x.duration(),
            JointTrajectory::ViaPoints(x) => x.duration(),
            JointTrajectory::Sine(x) => x.duration(),
            JointTrajectory::MultiSine(x) => x.duration(),
            JointTrajectory::Spline(x) => x.duration(),
            JointTrajectory::Hold(x) => x.duration(),
            JointTrajectory::Sequence(x) => x.duration(),
        }
    }

    /// Writes `q(t)`, `q̇(t)`, `q̈(t)` (rad, rad/s, rad/s²; m for prismatic joints).
    ///
    /// `t` is clamped to `[0, T]`: before 0 the first position and after `T` the last, both with
    /// `q̇ = q̈ = 0` (a NaN `t` counts as before 0). At `t = 0` and `t = T` exactly the derivatives are the
    /// trajectory's own.
    ///
    /// Real-time: allocation-free.
    ///
    /// # Panics
    /// If `q`, `qd` or `qdd` does not have [`n`](Self::n) entries (a programming error, not an input one).
    pub fn sample_into(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        let n = self.n();
        assert!(q.len() == n && qd.len() == n && qdd.len() == n, "sample_into: slices must have n = {n} entries");
        let duration = self.duration();
        if t >= 0.0 && t <= duration {
            self.eval(t, q, qd, qdd);
        } else {
            self.eval(if t > duration { duration } else { 0.0 }, q, qd, qdd);
            qd.fill(0.0);
            qdd.fill(0.0);
        }
    }

    /// Sampling for `t ∈ [0, T]` (not checked).
    fn eval(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        match self {
            JointTrajectory::Quintic(x) => x.eval(t, q, qd, qdd),
            JointTrajectory::Trapezoidal(x) => x.eval(t, q, qd, qdd),
            JointTrajectory::ViaPoints(x) => x.eval(t, q, qd, qdd),
            JointTrajectory::Sine(x) => x.eval(t, q, qd, qdd),
            JointTrajectory::MultiSine(x) => x.eval(t, q, qd, qdd),
            JointTrajectory::Spline(x) => x.eval(t, q, qd, qdd),
            JointTrajectory::Hold(x) => x.eval(q, qd, qdd),
            JointTrajectory::Sequence(x) => x.eval(t, q, qd, qdd),
        }
    }

    /// `q(t)` only, into a new vector (convenience; allocates).
    pub fn position(&self, t: f64) -> Vec<f64> {
        let n = self.n();
        let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        self.sample_into(t, &mut q, &mut qd, &mut qdd);
        q
    }
}

macro_rules! from_kind {
    ($($kind:ident),*) => {$(
        impl From<$kind> for JointTrajectory {
            fn from(x: $kind) -> Self {
                JointTrajectory::$kind(x)
            }
        }
    )*};
}
from_kind!(Quintic, Trapezoidal, ViaPoints, Sine, MultiSine, Spline, Hold, Sequence);

/// `value` must be finite and `> 0`.
pub(crate) fn check_positive(name: &str, value: f64) -> Result<()> {
    if value > 0.0 && value.is_finite() {
        Ok(())
    } else {
        Err(Error::InvalidParameter { name: name.into(), value, reason: "must be finite and > 0".into() })
    }
}

/// `x` must have `n` finite entries.
pub(crate) fn check_vector(what: &'static str, x: &[f64], n: usize) -> Result<()> {
    check_len(what, x, n)?;
    check_finite(what, x)
}

/// Times strictly increasing and finite, at least 2; points `m × n` finite. Returns `n`.
pub(crate) fn check_knots(times: &[f64], points: &[Vec<f64>]) -> Result<usize> {
    if times.len() < 2 {
        return Err(Error::InvalidParameter {
            name: "times.len()".into(),
            value: times.len() as f64,
            reason: "need at least 2 points".into(),
        });
    }
    if points.len() != times.len() {
        return Err(Error::SizeMismatch { what: "points (one per time)", expected: times.len(), actual: points.len() });
    }
    check_finite("times", times)?;
    for k in 1..times.len() {
        if times[k] <= times[k - 1] {
            return Err(Error::InvalidParameter {
                name: format!("times[{k}]"),
                value: times[k],
                reason: format!("times must increase strictly (times[{}] = {})", k - 1, times[k - 1]),
            });
        }
    }
    let n = points[0].len();
    if n == 0 {
        return Err(Error::InvalidParameter {
            name: "points[0].len()".into(),
            value: 0.0,
            reason: "need at least one joint".into(),
        });
    }
    for (k, p) in points.iter().enumerate() {
        if p.len() != n {
            return Err(Error::InvalidParameter {
                name: format!("points[{k}].len()"),
                value: p.len() as f64,
                reason: format!("points[0] has {n} entries"),
            });
        }
        if let Some(j) = p.iter().position(|v| !v.is_finite()) {
            return Err(Error::InvalidParameter {
                name: format!("points[{k}][{j}]"),
                value: p[j],
                reason: "must be finite".into(),
            });
        }
    }
    Ok(n)
}

/// `a + (b − a) s` with `s = s(τ)`, computed from the nearer end so that it equals `a` at `τ = 0` and
/// `b` at `τ = 1` exactly (`1 − s(τ) = s(1 − τ)`, symmetric time scaling).
#[inline(always)]
pub(crate) fn blend(a: f64, b: f64, tau: f64, scaling: impl Fn(f64) -> f64) -> f64 {
    if tau <= 0.5 {
        a + (b - a) * scaling(tau)
    } else {
        b - (b - a) * scaling(1.0 - tau)
    }
}
