//! The default adaptation gains `K_π⁻¹` (see the [module docs](super)).

use super::{Adaptive, Damping, ParamLayout, RegressorInput};
use crate::control::defaults::{joint_inertia, sample_configurations, sampling_range, SAMPLES};
use crate::control::ControlLaw;
use crate::error::{Error, Result};
use crate::model::Model;
use crate::workspace::Workspace;
use nalgebra::{DMatrix, DVector};

/// Per-parameter scales `σ_j` of the default `K_π` (see the module docs).
pub fn parameter_scales(model: &Model, layout: &ParamLayout, kd: &[f64], mbar: &[f64]) -> Vec<f64> {
    let n = model.nv();
    let m_floor = 0.1 * model.total_mass() / n as f64;
    let mut sigma = Vec::with_capacity(layout.len());
    for b in model.bodies() {
        let m = b.mass.max(0.0);
        let trace = b.i_o.trace();
        let len = if m > 0.0 && trace > 0.0 { (trace / (2.0 * m)).sqrt().max(0.05) } else { 0.05 };
        let sm = m + m_floor;
        sigma.push(sm);
        sigma.extend([sm * len; 3]);
        sigma.extend([sm * len * len; 6]);
    }
    if layout.friction {
        sigma.extend(model.joints().iter().zip(kd).map(|(j, k)| j.friction().viscous.abs() + 0.1 * k));
        sigma.extend(model.joints().iter().map(|j| {
            let e = j.limits().effort;
            j.friction().coulomb.abs() + if e.is_finite() && e > 0.0 { 0.02 * e } else { 1.0 }
        }));
    }
    if layout.armature {
        sigma.extend(model.joints().iter().zip(mbar).map(|(j, m)| j.drive().armature.abs() + 0.1 * m));
    }
    sigma
}

/// Default `adaptation_ratio` (see the module docs).
pub const ADAPTATION_RATIO: f64 = 0.5;

/// Relative floor `δ` of the preconditioner (see the module docs).
pub const PRECONDITIONER_FLOOR: f64 = 1e-3;

/// The excitation at which the default `K_π` is computed: `(q, q̇ = q̇_r, q̈_r)` per sampled
/// configuration, with `|q̇_i| = v̄_i = 0.2 × velocity limit` (1 rad/s without one), `|q̈_r,i| = 2 s⁻¹ · v̄_i`
/// and quasi-random signs (the side of mid-range of this and the next sampled configuration).
pub fn excitation_samples(model: &Model) -> Vec<(Vec<f64>, Vec<f64>, Vec<f64>)> {
    let n = model.nv();
    let qs = sample_configurations(model, SAMPLES + 1);
    let vbar: Vec<f64> =
        model
            .joints()
            .iter()
            .map(|j| {
                if j.limits().velocity.is_finite() && j.limits().velocity > 0.0 {
                    0.2 * j.limits().velocity
                } else {
                    1.0
                }
            })
            .collect();
    let side = |q: &[f64], i: usize| {
        let (lo, hi) = sampling_range(model, i);
        if q[i] >= 0.5 * (lo + hi) {
            1.0
        } else {
            -1.0
        }
    };
    (0..SAMPLES)
        .map(|k| {
            let v: Vec<f64> = (0..n).map(|i| vbar[i] * side(&qs[k], i)).collect();
            let a: Vec<f64> = (0..n).map(|i| 2.0 * vbar[i] * side(&qs[k + 1], i)).collect();
            (qs[k].clone(), v, a)
        })
        .collect()
}

/// The diagonal of the default `K_π⁻¹` for the damping `K_D` (with the `s`-loop bandwidths `β =
/// 2ζω`) and the scales `σ` ([`parameter_scales`]), with `γ` chosen so that the fastest quasi-static mode
/// of `Yᵀ K_D(q)⁻¹ Y K_π⁻¹` over the excitation samples is `rate` times the bandwidth, or `gamma` if given
/// (see the module docs).
///
/// Per sample `k` the weighted, scaled regressor `A_k = W_k Y_k diag(σ)` with `W_kᵀ W_k = (B^½ K_D(q_k)
/// B^½)⁻¹`: `W = diag(1/√(K_D,i β_i))` for a diagonal `K_D`, `W = L⁻¹ B⁻¹` for the model damping
/// `K_D(q) = B^½ M̂(q) B^½` (`M̂ = L Lᵀ`), so that `‖A_k θ‖²` is the quasi-static `sᵀ K_D s / β` a
/// parameter error `π̃ = diag(σ) θ` causes.
pub fn default_adaptation_gains(
    model: &Model,
    layout: &ParamLayout,
    damping: &Damping,
    bandwidth: &[f64],
    sigma: &[f64],
    rate: f64,
    gamma: Option<f64>,
) -> Result<(DVector<f64>, f64)> {
    let n = model.nv();
    let p = layout.len();
    let mut ws = Workspace::new(model);
    let mut y = DMatrix::zeros(n, p);
    let mut m_hat = DMatrix::zeros(n, n);
    let samples = excitation_samples(model);
    let mut a_k = Vec::with_capacity(samples.len());
    for (q, v, a) in &samples {
        layout.regressor_into(model, &mut ws, &RegressorInput { q, qd: v, qd_r: v, qdd_r: a }, &mut y)?;
        let mut m = match damping {
            Damping::Diagonal(kd) => {
                let mut m = y.clone();
                for i in 0..n {
                    m.row_mut(i).scale_mut(1.0 / (kd[i] * bandwidth[i]).sqrt());
                }
                m
            }
            Damping::Model { .. } => {
                joint_inertia(model, &mut ws, q, &mut m_hat)?;
                let chol = m_hat
                    .clone()
                    .cholesky()
                    .ok_or(Error::NotPositiveDefinite { what: "M(q) + diag(armature) of the adaptive law's model" })?;
                let mut b_inv_y = y.clone();
                for i in 0..n {
                    b_inv_y.row_mut(i).scale_mut(1.0 / bandwidth[i]);
                }
                chol.l()
                    .solve_lower_triangular(&b_inv_y)
                    .ok_or(Error::NotPositiveDefinite { what: "M(q) + diag(armature) of the adaptive law's model" })?
            }
        };
        for j in 0..p {
            m.column_mut(j).scale_mut(sigma[j]);
        }
        a_k.push(m);
    }
    // c_j: mean column energy; the preconditioner 1 / (c_j + δ max c)
    let c: Vec<f64> =
        (0..p).map(|j| a_k.iter().map(|m| m.column(j).norm_squared()).sum::<f64>() / a_k.len() as f64).collect();
    let c_max = c.iter().copied().fold(0.0, f64::max);
    if !(c_max > 0.0 && c_max.is_finite()) {
        return Err(Error::Control {
            law: Adaptive::NAME,
            reason: "the regressor vanishes at every sampled state: set gamma or K_pi".into(),
        });
    }
    let pre: Vec<f64> = c.iter().map(|cj| 1.0 / (cj + PRECONDITIONER_FLOOR * c_max)).collect();
    let gamma = match gamma {
        Some(g) => g,
        None => {
            let mut worst = 0.0f64;
            for m in &mut a_k {
                for j in 0..p {
                    m.column_mut(j).scale_mut(pre[j].sqrt());
                }
                worst = worst.max((&*m * m.transpose()).symmetric_eigenvalues().max());
            }
            rate / worst
        }
    };
    Ok((DVector::from_iterator(p, (0..p).map(|j| gamma * sigma[j] * sigma[j] * pre[j])), gamma))
}
