//! The continuous Lyapunov equation `AᵀQ + QA = −P` (Siciliano et al., *Robotics*, §C.3 and §8.5.3, the
//! `Q` of the robust sliding-mode law), solved two ways:
//!
//! - [`solve_lyapunov`]: dense, for any small `A` (N ≲ 30), through the Kronecker form
//!   `(I ⊗ Aᵀ + Aᵀ ⊗ I) vec(Q) = −vec(P)` (`vec` stacks columns), an LU solve of the `N² × N²` system
//!   and one step of iterative refinement (the residual `−P − AᵀQ − QA` solved again and added), then
//!   symmetrized. For Hurwitz `A` the operator is nonsingular (its eigenvalues are `λ_i + λ_j ≠ 0`) and,
//!   with `P ≻ 0`, `Q = ∫₀^∞ e^{Aᵀt} P e^{At} dt ≻ 0` (Lyapunov's theorem).
//! - [`solve_lyapunov_decoupled`]: the error dynamics `H̃ = [[0, I], [−K_P, −K_D]]` of `ξ = [q̃; q̃̇]` with
//!   diagonal gains and a `P` made of per-joint `2 × 2` blocks decouple into `n` equations
//!   `H_iᵀQ_i + Q_iH_i = −P_i` with `H_i = [[0, 1], [−k_p, −k_d]]`, each three linear equations in
//!   `Q_i = [[x, y], [y, w]]` ([`solve_lyapunov_2x2`]). For `P_i = diag(p_q, p_v)`:
//!   `y = p_q / (2 k_p)`, `w = (p_v + 2y) / (2 k_d)`, `x = k_p w + k_d y`.
//!
//! Configure-time code: both allocate.

use crate::error::{Error, Result};
use nalgebra::{DMatrix, DVector, Matrix2, Matrix3, Vector3};

/// `H̃ = [[0, I], [−K_P, −K_D]]` (`2n × 2n`): `ξ̇ = H̃ ξ` for `ξ = [q̃; q̃̇]` under `q̃̈ + K_D q̃̇ + K_P q̃ = 0`.
pub fn error_dynamics(kp: &[f64], kd: &[f64]) -> DMatrix<f64> {
    let n = kp.len();
    let mut h = DMatrix::zeros(2 * n, 2 * n);
    for i in 0..n {
        h[(i, n + i)] = 1.0;
        h[(n + i, i)] = -kp[i];
        h[(n + i, n + i)] = -kd[i];
    }
    h
}

/// `AᵀQ + QA + P` (the residual of a candidate `Q`).
pub fn lyapunov_residual(a: &DMatrix<f64>, p: &DMatrix<f64>, q: &DMatrix<f64>) -> DMatrix<f64> {
    a.transpose() * q + q * a + p
}

fn check_square(what: &'static str, m: &DMatrix<f64>, n: usize) -> Result<()> {
    if m.nrows() != n || m.ncols() != n {
        return Err(Error::SizeMismatch {
            what,
            expected: n,
            actual: if m.nrows() != n { m.nrows() } else { m.ncols() },
        });
    }
    if let Some(i) = m.iter().position(|v| !v.is_finite()) {
        return Err(Error::NotFinite { what, index: i, value: m[i] });
    }
    Ok(())
}

/// Checks that every eigenvalue of `a` has a negative real part.
fn check_hurwitz(a: &DMatrix<f64>) -> Result<()> {
    let worst = a.complex_eigenvalues().iter().map(|c| c.re).fold(f64::NEG_INFINITY, f64::max);
    if worst < 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidParameter {
            name: "A of AᵀQ + QA = −P".into(),
            value: worst,
            reason: "must be Hurwitz (this is its largest eigenvalue real part; K_P, K_D > 0 make H̃ Hurwitz)".into(),
        })
    }
}

/// Checks that `p` is symmetric positive definite.
fn check_spd(p: &DMatrix<f64>) -> Result<()> {
    let asym = (p - p.transpose()).amax();
    if asym > 1e-12 * p.amax().max(f64::MIN_POSITIVE) || p.clone().cholesky().is_none() {
        return Err(Error::NotPositiveDefinite {
            what: "P of AᵀQ + QA = −P (must be symmetric positive definite)"
        });
    }
    Ok(())
}

/// Solves `AᵀQ + QA = −P` for `Q` (dense `N × N`, Kronecker form with one refinement step; cost
/// `O(N⁶)`, meant for the `2n × 2n` of an arm). `A` must be Hurwitz and `P` symmetric positive definite;
/// then `Q` is symmetric positive definite.
pub fn solve_lyapunov(a: &DMatrix<f64>, p: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let n = a.nrows();
    check_square("A", a, n)?;
    check_square("P", p, n)?;
    check_hurwitz(a)?;
    check_spd(p)?;
    // L vec(Q) = vec(AᵀQ + QA): column j of Q contributes Aᵀ Q_j to column j (block diagonal I ⊗ Aᵀ) and
    // Σ_k Q_k A_kj to column j (Aᵀ ⊗ I)
    let mut l = DMatrix::zeros(n * n, n * n);
    for j in 0..n {
        for r in 0..n {
            for c in 0..n {
                l[(j * n + r, j * n + c)] += a[(c, r)];
            }
        }
        for k in 0..n {
            let akj = a[(k, j)];
            if akj != 0.0 {
                for r in 0..n {
                    l[(j * n + r, k * n + r)] += akj;
                }
            }
        }
    }
    let lu = l.lu();
    let rhs = DVector::from_iterator(n * n, p.iter().map(|v| -v));
    let singular = || Error::NotPositiveDefinite { what: "Kronecker operator of AᵀQ + QA (numerically singular)" };
    let mut x = lu.solve(&rhs).ok_or_else(singular)?;
    let mut q = DMatrix::from_column_slice(n, n, x.as_slice());
    // one step of iterative refinement
    let r = -lyapunov_residual(a, p, &q);
    let dx = lu.solve(&DVector::from_column_slice(r.as_slice())).ok_or_else(singular)?;
    x += dx;
    q.copy_from_slice(x.as_slice());
    let q = (&q + q.transpose()) * 0.5;
    if q.clone().cholesky().is_none() {
        return Err(Error::NotPositiveDefinite { what: "Lyapunov solution Q (ill-conditioned A)" });
    }
    Ok(q)
}

/// Solves the `2 × 2` equation `AᵀQ + QA = −P` (symmetric `P`) for the symmetric `Q = [[x, y], [y, w]]`:
/// `[[2a₁₁, 2a₂₁, 0], [a₁₂, a₁₁ + a₂₂, a₂₁], [0, 2a₁₂, 2a₂₂]] [x; y; w] = −[p₁₁; p₁₂; p₂₂]`.
pub fn solve_lyapunov_2x2(a: &Matrix2<f64>, p: &Matrix2<f64>) -> Result<Matrix2<f64>> {
    let m = Matrix3::new(
        2.0 * a[(0, 0)],
        2.0 * a[(1, 0)],
        0.0,
        a[(0, 1)],
        a[(0, 0)] + a[(1, 1)],
        a[(1, 0)],
        0.0,
        2.0 * a[(0, 1)],
        2.0 * a[(1, 1)],
    );
    let rhs = Vector3::new(-p[(0, 0)], -0.5 * (p[(0, 1)] + p[(1, 0)]), -p[(1, 1)]);
    let s = m.lu().solve(&rhs).ok_or(Error::NotPositiveDefinite {
        what: "2 × 2 Lyapunov operator (singular: A has eigenvalues λ_i + λ_j = 0)",
    })?;
    Ok(Matrix2::new(s[0], s[1], s[1], s[2]))
}

/// `Q` of `H̃ᵀQ + QH̃ = −P` for [`error_dynamics`] with diagonal gains and `P` built from the per-joint
/// blocks `P_i = diag(p_q[i], p_v[i])` (in the `[q̃_i, q̃̇_i]` coordinates): the `n` blocks `Q_i` of `Q`
/// (see [`assemble_blocks`]). Every gain and weight must be positive; then each `Q_i ≻ 0`.
pub fn solve_lyapunov_decoupled(kp: &[f64], kd: &[f64], p_q: &[f64], p_v: &[f64]) -> Result<Vec<Matrix2<f64>>> {
    let n = kp.len();
    for (what, v) in [("kd", kd), ("p_q", p_q), ("p_v", p_v)] {
        crate::error::check_len(what, v, n)?;
    }
    (0..n)
        .map(|i| {
            for (name, v) in
                [("Kp", kp[i]), ("Kd", kd[i]), ("P (position weight)", p_q[i]), ("P (velocity weight)", p_v[i])]
            {
                if !(v > 0.0 && v.is_finite()) {
                    return Err(Error::InvalidParameter {
                        name: format!("{name}[{}]", i + 1),
                        value: v,
                        reason: "must be finite and > 0".into(),
                    });
                }
            }
            let a = Matrix2::new(0.0, 1.0, -kp[i], -kd[i]);
            solve_lyapunov_2x2(&a, &Matrix2::new(p_q[i], 0.0, 0.0, p_v[i]))
        })
        .collect()
}

/// The `2n × 2n` matrix in the `ξ = [q̃; q̃̇]` layout from per-joint `2 × 2` blocks in `[q̃_i, q̃̇_i]`
/// coordinates: entries `(i, i)`, `(i, n+i)`, `(n+i, i)`, `(n+i, n+i)`.
pub fn assemble_blocks(blocks: &[Matrix2<f64>]) -> DMatrix<f64> {
    let n = blocks.len();
    let mut q = DMatrix::zeros(2 * n, 2 * n);
    for (i, b) in blocks.iter().enumerate() {
        q[(i, i)] = b[(0, 0)];
        q[(i, n + i)] = b[(0, 1)];
        q[(n + i, i)] = b[(1, 0)];
        q[(n + i, n + i)] = b[(1, 1)];
    }
    q
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel_residual(a: &DMatrix<f64>, p: &DMatrix<f64>, q: &DMatrix<f64>) -> f64 {
        lyapunov_residual(a, p, q).norm() / p.norm()
    }

    #[test]
    fn closed_form_block_matches_the_equation() {
        // y = p_q / (2 k_p), w = (p_v + 2y) / (2 k_d), x = k_p w + k_d y
        let (kp, kd, pq, pv) = (625.0, 50.0, 3.0, 0.5);
        let q = solve_lyapunov_decoupled(&[kp], &[kd], &[pq], &[pv]).unwrap()[0];
        let y = pq / (2.0 * kp);
        let w = (pv + 2.0 * y) / (2.0 * kd);
        let x = kp * w + kd * y;
        // three entries from a 3×3 LU on O(1e3) coefficients: 1e-13 relative
        for (got, want) in [(q[(0, 1)], y), (q[(1, 1)], w), (q[(0, 0)], x)] {
            assert!((got - want).abs() <= 1e-13 * want.abs(), "{got} vs {want}");
        }
    }

    #[test]
    fn dense_solver_on_a_non_normal_matrix() {
        // a non-symmetric Hurwitz matrix with complex eigenvalues
        let a = DMatrix::from_row_slice(3, 3, &[-1.0, 4.0, 0.5, -3.0, -0.5, 1.0, 0.2, 0.0, -2.0]);
        let p = DMatrix::from_row_slice(3, 3, &[2.0, 0.3, 0.0, 0.3, 1.0, 0.1, 0.0, 0.1, 0.5]);
        let q = solve_lyapunov(&a, &p).unwrap();
        assert!(rel_residual(&a, &p, &q) <= 1e-13, "{}", rel_residual(&a, &p, &q));
        assert!(solve_lyapunov(&(-a), &p).is_err(), "an unstable A has no positive definite Q");
    }
}
