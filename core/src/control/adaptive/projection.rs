//! What keeps `π̂` bounded (see the [module docs](super)): the projection onto physically consistent
//! values and the switching σ-modification toward the initial estimate.

use super::ParamLayout;
use crate::workspace::PARAMS_PER_BODY;
use nalgebra::{Matrix3, Matrix4, Vector4};

/// The projection clips the eigenvalues of a body's pseudo-inertia `J` to `PSD_MARGIN · max |λ(J)|`, not
/// to 0: a body of a consistent but singular `J` (a point mass, a rod) would fail the Cholesky test at
/// every tick after.
pub const PSD_MARGIN: f64 = 1e-9;

/// The weight `w(x)` of the switching σ-modification at `x = |π̂_j − π_0,j| / σ_j` (Ioannou & Sun,
/// *Robust Adaptive Control*, 1996, §8.5.2, eq. 8.5.20, per parameter): 0 within the bound `M₀`, rising
/// linearly to 1 at `2M₀`, 1 beyond. Continuous, so the leakage switches on without a jump.
#[inline]
pub fn leakage_weight(x: f64, bound: f64) -> f64 {
    if x <= bound {
        0.0
    } else if x <= 2.0 * bound {
        x / bound - 1.0
    } else {
        1.0
    }
}

/// Eigen-decomposition `A = V diag(λ) Vᵀ` of a symmetric 4 × 4 matrix by cyclic Jacobi rotations
/// (Golub & Van Loan §8.5; quadratic convergence; stops when the off-diagonal part is below 1e-16 of
/// the diagonal in norm; stack only).
///
/// Real-time: allocation-free.
fn symmetric_eigen4(mut a: Matrix4<f64>) -> (Vector4<f64>, Matrix4<f64>) {
    let mut v = Matrix4::identity();
    for _ in 0..12 {
        let mut off = 0.0;
        for p in 0..3 {
            for q in p + 1..4 {
                off += a[(p, q)] * a[(p, q)];
            }
        }
        let diag = (0..4).map(|k| a[(k, k)] * a[(k, k)]).sum::<f64>();
        if off <= 1e-32 * diag || off == 0.0 {
            break;
        }
        for p in 0..3 {
            for q in p + 1..4 {
                let apq = a[(p, q)];
                if apq == 0.0 {
                    continue;
                }
                // the rotation that zeroes a_pq: t = tan φ, the smaller root of t² + 2θt − 1 = 0
                let theta = (a[(q, q)] - a[(p, p)]) / (2.0 * apq);
                let t = if theta.abs() > 1e150 {
                    0.5 / theta
                } else {
                    theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt())
                };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..4 {
                    let (akp, akq) = (a[(k, p)], a[(k, q)]);
                    a[(k, p)] = c * akp - s * akq;
                    a[(k, q)] = s * akp + c * akq;
                }
                for k in 0..4 {
                    let (apk, aqk) = (a[(p, k)], a[(q, k)]);
                    a[(p, k)] = c * apk - s * aqk;
                    a[(q, k)] = s * apk + c * aqk;
                }
                for k in 0..4 {
                    let (vkp, vkq) = (v[(k, p)], v[(k, q)]);
                    v[(k, p)] = c * vkp - s * vkq;
                    v[(k, q)] = s * vkp + c * vkq;
                }
            }
        }
    }
    (Vector4::new(a[(0, 0)], a[(1, 1)], a[(2, 2)], a[(3, 3)]), v)
}

/// Projects one body's 10 parameters onto `J ⪰ 0` (see the module docs).
///
/// Real-time: allocation-free.
fn project_body(p: &mut [f64]) {
    let (m, h) = (p[0], [p[1], p[2], p[3]]);
    let i_o = Matrix3::new(p[4], p[5], p[7], p[5], p[6], p[8], p[7], p[8], p[9]);
    let sigma = Matrix3::identity() * (0.5 * i_o.trace()) - i_o;
    let mut j = Matrix4::zeros();
    j.fixed_view_mut::<3, 3>(0, 0).copy_from(&sigma);
    for r in 0..3 {
        j[(r, 3)] = h[r];
        j[(3, r)] = h[r];
    }
    j[(3, 3)] = m;
    if j.cholesky().is_some() {
        return;
    }
    let (lambda, vecs) = symmetric_eigen4(j);
    // clipped slightly inside the cone, so that the next ticks pass the Cholesky test unless the
    // estimate is pushed out again
    let floor = PSD_MARGIN * lambda.amax();
    let mut clipped = Matrix4::zeros();
    for k in 0..4 {
        let l = lambda[k].max(floor);
        if l > 0.0 {
            let v = vecs.column(k);
            clipped += v * v.transpose() * l;
        }
    }
    let s = clipped.fixed_view::<3, 3>(0, 0).into_owned();
    let s = (s + s.transpose()) * 0.5;
    let i_new = Matrix3::identity() * s.trace() - s;
    p[0] = clipped[(3, 3)];
    p[1] = 0.5 * (clipped[(0, 3)] + clipped[(3, 0)]);
    p[2] = 0.5 * (clipped[(1, 3)] + clipped[(3, 1)]);
    p[3] = 0.5 * (clipped[(2, 3)] + clipped[(3, 2)]);
    p[4] = i_new[(0, 0)];
    p[5] = i_new[(0, 1)];
    p[6] = i_new[(1, 1)];
    p[7] = i_new[(0, 2)];
    p[8] = i_new[(1, 2)];
    p[9] = i_new[(2, 2)];
}

/// Projects `π̂` onto physically consistent values: every body's pseudo-inertia `⪰ 0`, friction and
/// armature `≥ 0`.
///
/// Real-time: allocation-free.
pub fn project(layout: &ParamLayout, pi: &mut [f64]) {
    let n = layout.n;
    for body in pi[..PARAMS_PER_BODY * n].chunks_exact_mut(PARAMS_PER_BODY) {
        project_body(body);
    }
    for v in &mut pi[PARAMS_PER_BODY * n..] {
        *v = v.max(0.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobi_eigen_decomposes_symmetric_4x4() {
        let mut x = 0x1234_5678_9abc_def1u64;
        let mut rnd = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for case in 0..500 {
            let b = Matrix4::from_fn(|_, _| rnd());
            // include repeated and widely spread eigenvalues
            let a = match case % 3 {
                0 => b + b.transpose(),
                1 => Matrix4::from_diagonal(&Vector4::new(1.0, 1.0, -2.0, 1e-9)),
                _ => b * Matrix4::from_diagonal(&Vector4::new(1e3, 1.0, 1e-3, -1e-6)) * b.transpose(),
            };
            let (l, v) = symmetric_eigen4(a);
            let scale = a.norm();
            // V orthogonal and A = V Λ Vᵀ to 1e-13 of ‖A‖ (a few ulps per rotation)
            assert!((v.transpose() * v - Matrix4::identity()).norm() < 1e-13, "case {case}");
            assert!((v * Matrix4::from_diagonal(&l) * v.transpose() - a).norm() <= 1e-13 * scale, "case {case}");
            let mut mine: Vec<f64> = l.iter().copied().collect();
            let mut reference: Vec<f64> = a.symmetric_eigenvalues().iter().copied().collect();
            mine.sort_by(f64::total_cmp);
            reference.sort_by(f64::total_cmp);
            for (m, r) in mine.iter().zip(&reference) {
                assert!((m - r).abs() <= 1e-13 * scale, "case {case}: {mine:?} vs {reference:?}");
            }
        }
    }
}
