//! Hold: `q(t) = q₀`, `q̇ = q̈ = 0` on `[0, T]`.

use super::check_vector;
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// A constant position `q` for `duration` seconds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "HoldSpec", into = "HoldSpec")]
pub struct Hold {
    spec: HoldSpec,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct HoldSpec {
    q: Vec<f64>,
    duration: f64,
}

impl TryFrom<HoldSpec> for Hold {
    type Error = Error;
    fn try_from(s: HoldSpec) -> Result<Self> {
        Hold::new(&s.q, s.duration)
    }
}

impl From<Hold> for HoldSpec {
    fn from(x: Hold) -> Self {
        x.spec
    }
}

impl Hold {
    /// Holds `q` (finite; rad or m) for `duration ≥ 0` (s).
    pub fn new(q: &[f64], duration: f64) -> Result<Self> {
        check_vector("q", q, q.len())?;
        if !(duration >= 0.0 && duration.is_finite()) {
            return Err(Error::InvalidParameter {
                name: "duration".into(),
                value: duration,
                reason: "must be finite and ≥ 0".into(),
            });
        }
        Ok(Self::from_parts(q.to_vec(), duration))
    }

    /// Without validation.
    pub(crate) fn from_parts(q: Vec<f64>, duration: f64) -> Self {
        Self { spec: HoldSpec { q, duration } }
    }

    /// Number of joints.
    pub fn n(&self) -> usize {
        self.spec.q.len()
    }

    /// Duration (s).
    pub fn duration(&self) -> f64 {
        self.spec.duration
    }

    /// The held position (rad or m).
    pub fn q(&self) -> &[f64] {
        &self.spec.q
    }

    /// Real-time: allocation-free.
    pub(crate) fn eval(&self, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        q.copy_from_slice(&self.spec.q);
        qd.fill(0.0);
        qdd.fill(0.0);
    }
}
