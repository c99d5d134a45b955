//! Default gains from a natural frequency `ω_n` and damping ratio `ζ` per joint, with `ω_n` chosen from
//! the sample time so that the discrete loop is stable on an arm the controller has never seen.
//!
//! - Laws whose error dynamics have unit mass (computed torque, task-space inverse dynamics, sliding
//!   mode's nominal part): `K_P = ω²`, `K_D = 2ζω`. The explicit-Euler-like sampled loop
//!   `ë = −K_D ė − K_P e` needs `T·λ_max(K_D) < 2`; we keep `T·2ζω ≤ 0.5`.
//! - PD-type laws (PD + gravity, PID, partial and feedforward computed torque's feedback, adaptive's
//!   `K_D`): `K_P = M̄_ii ω²`, `K_D = 2ζω M̄_ii` with `M̄` the diagonal of `M(q) + diag(armature)`
//!   averaged over sampled configurations. Per-joint checks are not enough, coupling matters: on the
//!   Panda with `ζ = 1`, `T = 1 ms`, `max_q T·λ_max(M(q)⁻¹K_D)` is 1.28 already at `ω = 10 rad/s`
//!   (`q6 ≈ 0` aligns the axes of joints 5 and 7, leaving only link 6's small inertia in the direction
//!   `q5 − q7`). So `ω_i` starts at [`OMEGA_MAX`] and is lowered, joint by joint in proportion to each
//!   joint's share of the worst mode, until `max_q T·λ_max(M(q)⁻¹K_D) ≤ 0.5` over the sampled
//!   configurations ([`pd_omega`]): the joints that take part in the fast mode get slower, the others keep
//!   their bandwidth. Constant gains must then be slow for the worst sampled configuration everywhere
//!   (the Kinova Jaco's joint 1: 0.5 rad/s, for its straight pose); with `[common] gain_scheduling` (the
//!   default for the PD-type joint-space laws) the gains are lowered only where a joint's apparent
//!   inertia is small ([`scheduling`](super::scheduling)) and the check is made on that scheduled loop
//!   ([`pd_omega_with`]; the Jaco's joint 1 then keeps 12.6 rad/s).
//!
//! [`OMEGA_MAX`] caps the bandwidth where the sample time would allow more: beyond it encoder
//! quantization and noise, amplified by `K_D`, and the torques of the default gains grow faster than the
//! tracking improves, and the rigid-body model stops being valid against the joint elasticity a real arm
//! has (a few tens of rad/s on the Panda).

use super::scheduling::{inertia_schedule, schedule_ratio, ScheduleScratch};
use crate::algorithms::crba::crba;
use crate::error::Result;
use crate::model::Model;
use crate::workspace::Workspace;
use nalgebra::{DMatrix, DVector};

/// Upper bound on the default natural frequency (rad/s).
pub const OMEGA_MAX: f64 = 25.0;
/// Bound on `T·λ_max(M⁻¹K_D)` (and `T·2ζω` for unit-mass laws).
pub const SAMPLED_BOUND: f64 = 0.5;
/// Default damping ratio.
pub const ZETA: f64 = 1.0;
/// Configurations sampled for `M̄` and the coupling bound.
pub const SAMPLES: usize = 64;

/// The position range used for sampling a joint: its limits, or `[−π, π]` for a continuous joint
/// (and any infinite range).
pub fn sampling_range(model: &Model, i: usize) -> (f64, f64) {
    let l = &model.joints()[i].limits();
    if l.lower.is_finite() && l.upper.is_finite() && l.lower < l.upper {
        (l.lower, l.upper)
    } else {
        (-std::f64::consts::PI, std::f64::consts::PI)
    }
}

/// `count` deterministic configurations spread over the joint ranges (Halton sequence, one prime base
/// per joint; the first is the mid-range configuration).
pub fn sample_configurations(model: &Model, count: usize) -> Vec<Vec<f64>> {
    const PRIMES: [u64; 16] = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53];
    let n = model.nv();
    (0..count)
        .map(|k| {
            (0..n)
                .map(|i| {
                    let (lo, hi) = sampling_range(model, i);
                    let u = if k == 0 {
                        0.5
                    } else {
                        halton(k as u64, PRIMES[i % PRIMES.len()] + 2 * (i / PRIMES.len()) as u64 * 59)
                    };
                    lo + u * (hi - lo)
                })
                .collect()
        })
        .collect()
}

fn halton(mut k: u64, base: u64) -> f64 {
    let (mut f, mut r) = (1.0, 0.0);
    while k > 0 {
        f /= base as f64;
        r += f * (k % base) as f64;
        k /= base;
    }
    r
}

/// `M(q) + diag(armature)` into `out`.
pub fn joint_inertia(model: &Model, ws: &mut Workspace, q: &[f64], out: &mut DMatrix<f64>) -> Result<()> {
    out.copy_from(crba(model, ws, q)?);
    for (i, j) in model.joints().iter().enumerate() {
        out[(i, i)] += j.drive().armature;
    }
    Ok(())
}

/// `M̄`: the diagonal of `M(q) + diag(armature)` averaged over [`sample_configurations`].
pub fn mean_inertia_diagonal(model: &Model) -> Result<Vec<f64>> {
    let mut ws = Workspace::new(model);
    let n = model.nv();
    let mut m = DMatrix::zeros(n, n);
    let mut sum = vec![0.0; n];
    let qs = sample_configurations(model, SAMPLES);
    for q in &qs {
        joint_inertia(model, &mut ws, q, &mut m)?;
        for (s, i) in sum.iter_mut().zip(0..n) {
            *s += m[(i, i)];
        }
    }
    Ok(sum.into_iter().map(|s| s / qs.len() as f64).collect())
}

/// `λ_max(M⁻¹K)` for symmetric positive-definite `M` and symmetric `K`, with the eigenvector `u` of
/// `M⁻¹K` (normalized, joint coordinates). `None` when `M` is not positive definite.
pub fn max_generalized_eigen(m: &DMatrix<f64>, k: &DMatrix<f64>) -> Option<(f64, DVector<f64>)> {
    let chol = m.clone().cholesky()?;
    let l = chol.l();
    let linv = l.clone().try_inverse()?;
    let a = &linv * k * linv.transpose();
    let a = (&a + a.transpose()) * 0.5;
    let eig = a.symmetric_eigen();
    let (imax, lmax) =
        eig.eigenvalues
            .iter()
            .copied()
            .enumerate()
            .fold((0, f64::NEG_INFINITY), |b, (i, v)| if v > b.1 { (i, v) } else { b });
    let w = eig.eigenvectors.column(imax).into_owned();
    let mut u = linv.transpose() * w;
    let nrm = u.norm();
    if nrm > 0.0 {
        u /= nrm;
    }
    Some((lmax, u))
}

/// `max_q T·λ_max((M(q) + diag(armature))⁻¹ diag(kd))` over [`sample_configurations`], with the worst
/// mode's joint-space direction.
pub fn sampled_rate(model: &Model, period: f64, kd: &[f64]) -> Result<(f64, DVector<f64>)> {
    let (rate, u, _) = sampled_rate_with(model, period, kd, None)?;
    Ok((rate, u))
}

/// [`sampled_rate`] of the scheduled damping `K_D,i(q) = s_i(q) kd_i` when `schedule` is `Some(M̄)`
/// (`s(q)` of [`inertia_schedule`] for that `M̄` at this period; `None`: `K_D = diag(kd)`), with the worst
/// mode's direction and the `K_D(q)` diagonal at the worst configuration.
pub fn sampled_rate_with(
    model: &Model,
    period: f64,
    kd: &[f64],
    schedule: Option<&[f64]>,
) -> Result<(f64, DVector<f64>, Vec<f64>)> {
    let n = model.nv();
    let mut ws = Workspace::new(model);
    let mut m = DMatrix::zeros(n, n);
    let mut k = DMatrix::zeros(n, n);
    let mut s = DVector::from_element(n, 1.0);
    let mut scratch = ScheduleScratch::new(n);
    let mut worst = (0.0, DVector::zeros(n), kd.to_vec());
    for q in sample_configurations(model, SAMPLES) {
        joint_inertia(model, &mut ws, &q, &mut m)?;
        if let Some(mbar) = schedule {
            inertia_schedule(&m, mbar, schedule_ratio(period), &mut scratch, &mut s)?;
        }
        for i in 0..n {
            k[(i, i)] = kd[i] * s[i];
        }
        let (l, u) = max_generalized_eigen(&m, &k)
            .ok_or(crate::error::Error::NotPositiveDefinite { what: "M(q) + diag(armature)" })?;
        if period * l > worst.0 {
            worst = (period * l, u, (0..n).map(|i| k[(i, i)]).collect());
        }
    }
    Ok(worst)
}

/// Natural frequencies for a PD-type law (`K_D = 2ζω M̄`): start at `min(omega_max, ...)` and lower
/// the joints that take part in the worst sampled mode until `max_q T·λ_max(M⁻¹K_D) ≤`
/// [`SAMPLED_BOUND`]. The gains are not scheduled: [`pd_omega_with`] for a law that is.
pub fn pd_omega(model: &Model, period: f64, zeta: &[f64], mbar: &[f64], omega_max: f64) -> Result<Vec<f64>> {
    pd_omega_with(model, period, zeta, mbar, omega_max, false)
}

/// [`pd_omega`] for the loop the law will run: with `scheduled`, the check is on the scheduled damping
/// `K_D,i(q) = 2ζ_iω_i M̄_ii s_i(q)` of [`scheduling`](super::scheduling), which lowers a joint's gains
/// where its apparent inertia is small, so that only the coupling of several joints lowers `ω`.
pub fn pd_omega_with(
    model: &Model,
    period: f64,
    zeta: &[f64],
    mbar: &[f64],
    omega_max: f64,
    scheduled: bool,
) -> Result<Vec<f64>> {
    let n = model.nv();
    let schedule = scheduled.then_some(mbar);
    let mut omega: Vec<f64> = (0..n).map(|i| omega_max.min(SAMPLED_BOUND / (2.0 * zeta[i] * period))).collect();
    for _ in 0..200 {
        let kd: Vec<f64> = (0..n).map(|i| 2.0 * zeta[i] * omega[i] * mbar[i]).collect();
        let (rate, u, kd_q) = sampled_rate_with(model, period, &kd, schedule)?;
        if rate <= SAMPLED_BOUND * (1.0 + 1e-9) {
            return Ok(omega);
        }
        let factor = SAMPLED_BOUND / rate;
        // the share of joint i in the mode: its kinetic-energy-weighted amplitude
        let share: Vec<f64> = (0..n).map(|i| u[i] * u[i] * kd_q[i]).collect();
        let top = share.iter().copied().fold(0.0, f64::max).max(f64::MIN_POSITIVE);
        for i in 0..n {
            omega[i] *= factor.powf((share[i] / top).sqrt());
        }
    }
    // not converged (should not happen): fall back to scaling all joints together
    let kd: Vec<f64> = (0..n).map(|i| 2.0 * zeta[i] * omega[i] * mbar[i]).collect();
    let (rate, _, _) = sampled_rate_with(model, period, &kd, schedule)?;
    Ok(omega.iter().map(|w| w * (SAMPLED_BOUND / rate).min(1.0)).collect())
}

/// Natural frequency for a unit-mass law: `min(omega_max, SAMPLED_BOUND / (2ζT))` per joint.
pub fn unit_mass_omega(period: f64, zeta: &[f64], omega_max: f64) -> Vec<f64> {
    zeta.iter().map(|z| omega_max.min(SAMPLED_BOUND / (2.0 * z * period))).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::urdf::LoadOptions;

    fn panda() -> Model {
        let opts = LoadOptions::default().lock("panda_finger_joint1", 0.0).lock("panda_finger_joint2", 0.0);
        Model::from_urdf_str(crate::robots::PANDA_URDF, &opts).unwrap()
    }

    #[test]
    fn generalized_eigen_matches_dense() {
        let m = DMatrix::from_row_slice(2, 2, &[2.0, 0.5, 0.5, 1.0]);
        let k = DMatrix::from_diagonal(&DVector::from_column_slice(&[3.0, 1.0]));
        let (l, u) = max_generalized_eigen(&m, &k).unwrap();
        // M⁻¹K u = λ u
        let r = m.clone().try_inverse().unwrap() * &k * &u - &u * l;
        assert!(r.norm() < 1e-12, "residual {}", r.norm());
        let ev = (m.try_inverse().unwrap() * k).complex_eigenvalues();
        let lmax = ev.iter().map(|c| c.re).fold(f64::MIN, f64::max);
        assert!((l - lmax).abs() < 1e-12);
    }

    #[test]
    fn pd_omega_meets_the_sampled_bound_on_the_panda() {
        let model = panda();
        let mbar = mean_inertia_diagonal(&model).unwrap();
        let zeta = vec![1.0; 7];
        // the figure: uniform ω = 10 gives ≈ 1.28 on the Panda at 1 kHz
        let kd: Vec<f64> = mbar.iter().map(|m| 2.0 * 10.0 * m).collect();
        let (rate, _) = sampled_rate(&model, 1e-3, &kd).unwrap();
        assert!(rate > 1.0, "coupling makes ω = 10 too fast: {rate}");
        let omega = pd_omega(&model, 1e-3, &zeta, &mbar, OMEGA_MAX).unwrap();
        let kd: Vec<f64> = (0..7).map(|i| 2.0 * omega[i] * mbar[i]).collect();
        let (rate, _) = sampled_rate(&model, 1e-3, &kd).unwrap();
        assert!(rate <= SAMPLED_BOUND * (1.0 + 1e-6), "{rate}");
        assert!(omega.iter().all(|w| *w > 0.0 && *w <= OMEGA_MAX));
        // faster sampling allows at least as much bandwidth
        let omega_fast = pd_omega(&model, 2.5e-4, &zeta, &mbar, OMEGA_MAX).unwrap();
        assert!(omega_fast.iter().zip(&omega).all(|(f, s)| f >= &(s * 0.999)), "{omega_fast:?} vs {omega:?}");
    }
}
