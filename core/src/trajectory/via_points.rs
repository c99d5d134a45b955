//! Multi-segment through via points: piecewise quintic Hermite interpolation with zero accelerations at
//! the via points and heuristic via velocities, C² (position, velocity, acceleration continuous).
//!
//! On segment `k` (`t_k ≤ t ≤ t_{k+1}`, `T_k = t_{k+1} − t_k`, `τ = (t − t_k)/T_k`, `h = p_{k+1} − p_k`):
//!
//! ```text
//! q(t) = p_k + h s(τ) + T_k (v_k G₀(τ) + v_{k+1} G₁(τ)),   s(τ) = 10τ³ − 15τ⁴ + 6τ⁵,
//! G₀(τ) = τ (1 − τ)³ (1 + 3τ),   G₁(τ) = −G₀(1 − τ) = −τ³ (1 − τ) (4 − 3τ),
//! ```
//!
//! the quintic with `q = p_k, p_{k+1}`, `q̇ = v_k, v_{k+1}` and `q̈ = 0` at its ends (Biagiotti &
//! Melchiorri, *Trajectory Planning for Automatic Machines and Robots*, 2008, ch. 2 and 4). The via
//! velocities follow the heuristic of Siciliano et al. (*Robotics*, 2009, §4.2.2): `v = 0` at the first
//! and last point and where the slopes `d_k = h/T_k` on both sides differ in sign (or one is zero),
//! otherwise their harmonic mean `v_k = 2 d_{k−1} d_k / (d_{k−1} + d_k)` (Fritsch & Butland, SIAM J. Sci.
//! Stat. Comput. 5(2), 1984) instead of Siciliano's arithmetic mean, because it makes every segment
//! monotone: with `α = v_k/d`, `β = v_{k+1}/d` both in `[0, 2]` (the harmonic mean is below twice either
//! slope), `q̇ T_k / h = s'(τ) + α G₀'(τ) + β G₁'(τ)` is linear in `(α, β)`, so its minimum is at a corner
//! of `[0, 2]²`: `s' ≥ 0`, `s' + 2G₀' = (1 − τ)²(2 + 4τ) ≥ 0`, its mirror, and
//! `s' + 2G₀' + 2G₁' = 2 − 30τ²(1 − τ)² ≥ 1/8`. Hence no overshoot: the trajectory stays between
//! consecutive via points, and inside any box that holds them all.

use super::{check_knots, quintic};
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// C² piecewise quintic through `(t_k, p_k)`, at rest at the first and last point (see the module doc).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "ViaPointsSpec", into = "ViaPointsSpec")]
pub struct ViaPoints {
    /// Knot times shifted to start at 0 (s).
    times: Vec<f64>,
    /// The times as given (for serialization).
    given_times: Vec<f64>,
    /// Points, row-major `m × n`.
    points: Vec<f64>,
    /// Via velocities, row-major `m × n`.
    velocities: Vec<f64>,
    n: usize,
}

#[derive(Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ViaPointsSpec {
    times: Vec<f64>,
    points: Vec<Vec<f64>>,
}

impl TryFrom<ViaPointsSpec> for ViaPoints {
    type Error = Error;
    fn try_from(s: ViaPointsSpec) -> Result<Self> {
        ViaPoints::new(&s.times, &s.points)
    }
}

impl From<ViaPoints> for ViaPointsSpec {
    fn from(x: ViaPoints) -> Self {
        let points = x.points.chunks(x.n.max(1)).map(<[f64]>::to_vec).collect();
        ViaPointsSpec { times: x.given_times, points }
    }
}

/// `G₀(τ) = τ − 6τ³ + 8τ⁴ − 3τ⁵` and its first two derivatives.
#[inline(always)]
fn g0(tau: f64) -> [f64; 3] {
    let t2 = tau * tau;
    [
        tau + t2 * tau * (-6.0 + tau * (8.0 - 3.0 * tau)),
        1.0 + t2 * (-18.0 + tau * (32.0 - 15.0 * tau)),
        tau * (-36.0 + tau * (96.0 - 60.0 * tau)),
    ]
}

/// `G₁(τ) = −4τ³ + 7τ⁴ − 3τ⁵` and its first two derivatives.
#[inline(always)]
fn g1(tau: f64) -> [f64; 3] {
    let t2 = tau * tau;
    [
        t2 * tau * (-4.0 + tau * (7.0 - 3.0 * tau)),
        t2 * (-12.0 + tau * (28.0 - 15.0 * tau)),
        tau * (-24.0 + tau * (84.0 - 60.0 * tau)),
    ]
}

impl ViaPoints {
    /// Through `points[k]` at `times[k]` (s; strictly increasing, at least 2). Time is measured from
    /// `times[0]`: the trajectory reaches `points[k]` at `t = times[k] − times[0]`.
    pub fn new(times: &[f64], points: &[Vec<f64>]) -> Result<Self> {
        let n = check_knots(times, points)?;
        let m = times.len();
        let shifted: Vec<f64> = times.iter().map(|t| t - times[0]).collect();
        let flat: Vec<f64> = points.iter().flatten().copied().collect();
        let mut velocities = vec![0.0; m * n];
        for k in 1..m - 1 {
            for j in 0..n {
                let d_before = (flat[k * n + j] - flat[(k - 1) * n + j]) / (shifted[k] - shifted[k - 1]);
                let d_after = (flat[(k + 1) * n + j] - flat[k * n + j]) / (shifted[k + 1] - shifted[k]);
                velocities[k * n + j] =
                    if d_before * d_after > 0.0 { 2.0 * d_before * d_after / (d_before + d_after) } else { 0.0 };
            }
        }
        Ok(Self { times: shifted, given_times: times.to_vec(), points: flat, velocities, n })
    }

    /// Number of joints.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Duration `t_last − t_first` (s).
    pub fn duration(&self) -> f64 {
        self.times[self.times.len() - 1]
    }

    /// Knot times from 0 (s).
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// Via velocity of joint `j` at knot `k` (rad/s or m/s).
    pub fn via_velocity(&self, k: usize, j: usize) -> f64 {
        self.velocities[k * self.n + j]
    }

    /// Real-time: allocation-free (binary search of the segment). `t ∈ [0, T]`.
    pub(crate) fn eval(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        let m = self.times.len();
        let k = self.times.partition_point(|&tk| tk <= t).saturating_sub(1).min(m - 2);
        let big_t = self.times[k + 1] - self.times[k];
        let tau = ((t - self.times[k]) / big_t).clamp(0.0, 1.0);
        let [_, ds, dds] = quintic::quintic_scaling(tau);
        let (a, b) = (g0(tau), g1(tau));
        let n = self.n;
        for j in 0..n {
            let (p0, p1) = (self.points[k * n + j], self.points[(k + 1) * n + j]);
            let (v0, v1) = (self.velocities[k * n + j], self.velocities[(k + 1) * n + j]);
            let h = p1 - p0;
            q[j] = super::blend(p0, p1, tau, quintic::s) + big_t * (v0 * a[0] + v1 * b[0]);
            qd[j] = h * ds / big_t + v0 * a[1] + v1 * b[1];
            qdd[j] = h * dds / (big_t * big_t) + (v0 * a[2] + v1 * b[2]) / big_t;
        }
    }
}
