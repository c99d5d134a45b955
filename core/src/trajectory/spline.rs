//! Clamped cubic spline through `(t_k, y_k)`, `k = 0..m−1`, with zero velocity at both ends (so it starts
//! and ends at rest and joins a hold without a velocity jump); C².
//!
//! On `[t_k, t_{k+1}]`, `h = t_{k+1} − t_k`, `A = (t_{k+1} − t)/h`, `B = (t − t_k)/h`, with knot second
//! derivatives (moments) `M_k` (Press et al., *Numerical Recipes*, 3rd ed., 2007, §3.3):
//!
//! ```text
//! q   = A y_k + B y_{k+1} + ((A³ − A) M_k + (B³ − B) M_{k+1}) h²/6
//! q̇   = (y_{k+1} − y_k)/h − (3A² − 1) h M_k/6 + (3B² − 1) h M_{k+1}/6
//! q̈   = A M_k + B M_{k+1}
//! ```
//!
//! Continuity of `q̇` at the inner knots and `q̇(t₀) = q̇(t_{m−1}) = 0` give the tridiagonal system
//! (`d_k = (y_{k+1} − y_k)/h_k`)
//!
//! ```text
//! 2h₀ M₀ + h₀ M₁                                   = 6 d₀
//! h_{k−1} M_{k−1} + 2(h_{k−1} + h_k) M_k + h_k M_{k+1} = 6 (d_k − d_{k−1}),   0 < k < m−1
//! h_{m−2} M_{m−2} + 2h_{m−2} M_{m−1}                 = −6 d_{m−2}
//! ```
//!
//! strictly diagonally dominant, solved by the Thomas algorithm without pivoting. `A` and `B` are
//! computed separately so that `q(t_k) = y_k` exactly.

use super::{check_knots, csv};
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Clamped cubic spline through points (see the module doc).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "SplineSpec", into = "SplineSpec")]
pub struct Spline {
    /// Knot times shifted to start at 0 (s).
    times: Vec<f64>,
    /// The times as given.
    given_times: Vec<f64>,
    /// Points, row-major `m × n`.
    points: Vec<f64>,
    /// Moments `M_k` (second derivatives at the knots), row-major `m × n`.
    moments: Vec<f64>,
    n: usize,
}

#[derive(Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SplineSpec {
    times: Vec<f64>,
    points: Vec<Vec<f64>>,
}

impl TryFrom<SplineSpec> for Spline {
    type Error = Error;
    fn try_from(s: SplineSpec) -> Result<Self> {
        Spline::new(&s.times, &s.points)
    }
}

impl From<Spline> for SplineSpec {
    fn from(x: Spline) -> Self {
        let points = x.points.chunks(x.n).map(<[f64]>::to_vec).collect();
        SplineSpec { times: x.given_times, points }
    }
}

impl Spline {
    /// Through `points[k]` at `times[k]` (s; strictly increasing, at least 2 points of at least one
    /// joint). Time is measured from `times[0]`: the spline passes `points[k]` at `t = times[k] − times[0]`.
    pub fn new(times: &[f64], points: &[Vec<f64>]) -> Result<Self> {
        let n = check_knots(times, points)?;
        Ok(Self::from_flat(times.to_vec(), points.iter().flatten().copied().collect(), n))
    }

    /// Reads `t,q_1..q_n` rows (see [`from_csv_file`](Self::from_csv_file)) from `text`.
    pub fn from_csv_str(text: &str, n_expected: Option<usize>) -> Result<Self> {
        let (times, flat, n) = csv::parse(text, "(text)", n_expected)?;
        Ok(Self::from_flat(times, flat, n))
    }

    /// Reads a CSV file of rows `t,q_1,...,q_n` (s, rad or m): comma-separated, an optional header line
    /// first (recognized by a first field that is not a number), blank lines and lines starting with
    /// `#` skipped, `t` finite and strictly increasing, at least 2 rows, every value finite. With
    /// `n_expected = Some(n)` the rows must have `1 + n` columns. Errors name the file and the line.
    pub fn from_csv_file(path: impl AsRef<Path>, n_expected: Option<usize>) -> Result<Self> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path)
            .map_err(|e| Error::Io { path: path.display().to_string(), message: e.to_string() })?;
        let (times, flat, n) = csv::parse(&text, &path.display().to_string(), n_expected)?;
        Ok(Self::from_flat(times, flat, n))
    }

    /// Validated knots (times strictly increasing, `m ≥ 2`, `n ≥ 1`, all finite) → spline.
    fn from_flat(given_times: Vec<f64>, points: Vec<f64>, n: usize) -> Self {
        let times: Vec<f64> = given_times.iter().map(|t| t - given_times[0]).collect();
        let moments = clamped_moments(&times, &points, n);
        Self { times, given_times, points, moments, n }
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

    /// Knot `k` (rad or m, one per joint).
    pub fn point(&self, k: usize) -> &[f64] {
        &self.points[k * self.n..(k + 1) * self.n]
    }

    /// Real-time: allocation-free (binary search of the interval). `t ∈ [0, T]`.
    pub(crate) fn eval(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        let m = self.times.len();
        let k = self.times.partition_point(|&tk| tk <= t).saturating_sub(1).min(m - 2);
        let (t0, t1) = (self.times[k], self.times[k + 1]);
        let h = t1 - t0;
        let (a, b) = ((t1 - t).clamp(0.0, h) / h, (t - t0).clamp(0.0, h) / h);
        let n = self.n;
        for j in 0..n {
            let (y0, y1) = (self.points[k * n + j], self.points[(k + 1) * n + j]);
            let (m0, m1) = (self.moments[k * n + j], self.moments[(k + 1) * n + j]);
            q[j] = a * y0 + b * y1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0;
            qd[j] = (y1 - y0) / h - (3.0 * a * a - 1.0) * h * m0 / 6.0 + (3.0 * b * b - 1.0) * h * m1 / 6.0;
            qdd[j] = a * m0 + b * m1;
        }
    }
}

/// Moments of the clamped spline (zero end velocities), per joint by the Thomas algorithm.
fn clamped_moments(times: &[f64], points: &[f64], n: usize) -> Vec<f64> {
    let m = times.len();
    let h: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
    let mut moments = vec![0.0; m * n];
    let (mut c_prime, mut r_prime) = (vec![0.0; m], vec![0.0; m]);
    for j in 0..n {
        let y = |k: usize| points[k * n + j];
        let d = |k: usize| (y(k + 1) - y(k)) / h[k];
        // row k: sub a_k, diagonal b_k, super c_k, right-hand side r_k
        let row = |k: usize| -> (f64, f64, f64, f64) {
            if k == 0 {
                (0.0, 2.0 * h[0], h[0], 6.0 * d(0))
            } else if k == m - 1 {
                (h[m - 2], 2.0 * h[m - 2], 0.0, -6.0 * d(m - 2))
            } else {
                (h[k - 1], 2.0 * (h[k - 1] + h[k]), h[k], 6.0 * (d(k) - d(k - 1)))
            }
        };
        for k in 0..m {
            let (a, b, c, r) = row(k);
            let (cp, rp) = if k == 0 { (0.0, 0.0) } else { (c_prime[k - 1], r_prime[k - 1]) };
            let denom = b - a * cp;
            c_prime[k] = c / denom;
            r_prime[k] = (r - a * rp) / denom;
        }
        moments[(m - 1) * n + j] = r_prime[m - 1];
        for k in (0..m - 1).rev() {
            moments[k * n + j] = r_prime[k] - c_prime[k] * moments[(k + 1) * n + j];
        }
    }
    moments
}
