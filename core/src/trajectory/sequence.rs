//! Sequence: parts played one after the other, `q(t) = q_k(t − t_k)` for `t_k ≤ t < t_{k+1}`,
//! `t_k = Σ_{j<k} T_j`.
//!
//! Construction checks that each part starts where the previous one ends (position within
//! `1e-9 · max(1, |q|)`); velocities are not checked: a part that ends moving followed by one that starts
//! at rest gives a velocity step. At a junction `t = t_{k+1}` the next part is sampled.

use super::JointTrajectory;
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// Several joint trajectories of the same `n`, one after the other.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "SequenceSpec", into = "SequenceSpec")]
pub struct Sequence {
    parts: Vec<JointTrajectory>,
    /// Start time of each part (s).
    starts: Vec<f64>,
    duration: f64,
}

#[derive(Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SequenceSpec {
    parts: Vec<JointTrajectory>,
}

impl TryFrom<SequenceSpec> for Sequence {
    type Error = Error;
    fn try_from(s: SequenceSpec) -> Result<Self> {
        Sequence::new(s.parts)
    }
}

impl From<Sequence> for SequenceSpec {
    fn from(x: Sequence) -> Self {
        SequenceSpec { parts: x.parts }
    }
}

impl Sequence {
    /// At least one part, all of the same `n`, each starting where the previous one ends.
    pub fn new(parts: Vec<JointTrajectory>) -> Result<Self> {
        let Some(first) = parts.first() else {
            return Err(Error::InvalidParameter {
                name: "parts.len()".into(),
                value: 0.0,
                reason: "need at least one part".into(),
            });
        };
        let n = first.n();
        for (k, part) in parts.iter().enumerate() {
            if part.n() != n {
                return Err(Error::InvalidParameter {
                    name: format!("parts[{k}].n()"),
                    value: part.n() as f64,
                    reason: format!("parts[0] has n = {n}"),
                });
            }
        }
        for k in 1..parts.len() {
            let end = parts[k - 1].position(parts[k - 1].duration());
            let start = parts[k].position(0.0);
            for j in 0..n {
                if (end[j] - start[j]).abs() > 1e-9 * end[j].abs().max(1.0) {
                    return Err(Error::InvalidParameter {
                        name: format!("parts[{k}] q_{j}(0)"),
                        value: start[j],
                        reason: format!("part {} ends at {}: parts must join in position", k - 1, end[j]),
                    });
                }
            }
        }
        Ok(Self::from_parts(parts))
    }

    /// Without the junction check (parts non-empty, same `n`).
    pub(crate) fn from_parts(parts: Vec<JointTrajectory>) -> Self {
        let mut starts = Vec::with_capacity(parts.len());
        let mut t = 0.0;
        for part in &parts {
            starts.push(t);
            t += part.duration();
        }
        Self { parts, starts, duration: t }
    }

    /// Number of joints.
    pub fn n(&self) -> usize {
        self.parts[0].n()
    }

    /// Sum of the parts' durations (s).
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// The parts.
    pub fn parts(&self) -> &[JointTrajectory] {
        &self.parts
    }

    /// Real-time: allocation-free (binary search of the part). `t ∈ [0, T]`.
    pub(crate) fn eval(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        let k = self.starts.partition_point(|&s| s <= t).saturating_sub(1);
        let part = &self.parts[k];
        let local = (t - self.starts[k]).clamp(0.0, part.duration());
        part.eval(local, q, qd, qdd);
    }
}
