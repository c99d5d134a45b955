//! Adaptive control of Slotine & Li ("On the adaptive control of robot manipulators", IJRR 6(3), 1987;
//! Siciliano et al., *Robotics*, §8.5.4):
//!
//! `q̇_r = q̇_d + Λ q̃`, `q̈_r = q̈_d + Λ q̃̇`, `s = q̇_r − q̇ = q̃̇ + Λ q̃` (`q̃ = q_d − q`),
//!
//! `τ = Y(q, q̇, q̇_r, q̈_r) π̂ + K_D s [+ k_s sat(s/φ)]`, `π̂̇ = K_π⁻¹ Yᵀ s`,
//!
//! with `Y π = M(q) q̈_r + C(q, q̇) q̇_r + g(q) + F_v q̇ + F_c σ(q̇) + diag(armature) q̈_r` linear in
//! `π = [π_bodies (10n); F_v (n); F_c (n); armature (n)]` ([`regressor`] with the
//! Christoffel `C`, so `Ṁ − 2C` is skew; the friction block when `friction_columns`, the armature block
//! `y_arm = diag(q̈_r)` when `armature_columns`).
//!
//! **Derivation** (signs as used here). The plant is `M q̈ + C q̇ + g + τ_f(q̇) = τ` (`M` with the armature).
//! With `q̈ = q̈_r − ṡ` and `C q̇ = C q̇_r − C s`: `M ṡ + C s = Y π − τ`. With the law,
//! `M ṡ + (C + K_D) s = −Y π̃`, where `π̃ = π̂ − π` (the residual is `−Y π̃`, not `+`). For
//! `V = ½ sᵀ M s + ½ π̃ᵀ K_π π̃`: `V̇ = sᵀ(−C s − K_D s − Y π̃) + ½ sᵀ Ṁ s + π̃ᵀ K_π π̂̇ = −sᵀ K_D s + π̃ᵀ(K_π π̂̇ −
//! Yᵀ s) = −sᵀ K_D s ≤ 0` with the update law. So `s` and `π̃` stay bounded, `s ∈ L₂`, and (Barbalat,
//! bounded `ṡ` along a bounded reference) `s → 0`, hence `q̃ → 0` through the stable filter `q̃̇ + Λq̃ = s`.
//! `π̂ → π` needs persistent excitation; without it only `Y π̂ → Y π` along the trajectory is implied.
//!
//! **Discretization**: explicit Euler over one period, `π̂_{k+1} = P(π̂_k + T K_π⁻¹ Y_kᵀ s_k)` with the
//! regressor and `s` of this tick (computed in `output`, applied in `commit`), then the optional
//! projection `P`:
//! - each body's pseudo-inertia `J = [[Σ, h], [hᵀ, m]]`, `Σ = ½ tr(I_o) 1 − I_o` (linear in its 10
//!   parameters), is clipped to `J ⪰ 0` by zeroing its negative eigenvalues (the nearest point in the
//!   Frobenius norm of `J`; `J ⪰ 0` ⇔ `m ≥ 0` and the rotational inertia about the centre of mass positive
//!   semidefinite with the triangle inequalities: Wensing, Kim & Slotine, IEEE RA-L 2018). Checked first by
//!   a 4 × 4 Cholesky, so a consistent estimate costs no eigen-decomposition;
//! - `F_v, F_c, armature ≥ 0` (clamped).
//!
//! The body projection is Euclidean in `J`, not in the `K_π` metric, so it may raise `½ π̃ᵀ K_π π̃` slightly
//! when it acts; it is a safety net against estimates no body can have (switch `projection` off to get
//! the textbook law).
//!
//! **Defaults** (no gains file):
//! - `K_D = 2ζω M̄` (PD-type, [`defaults`](super::defaults), `ω` from [`pd_omega`]); `Λ = ω`, so that the
//!   `q̃`-filter `q̃̇ + Λq̃ = s` and the `s`-loop `M ṡ ≈ −K_D s` (`2ζω`) share the bandwidth; the implied
//!   stiffness is `Λ K_D = 2ζω² M̄`.
//! - `K_π⁻¹`: a preconditioned gradient law. In the quasi-static limit `s ≈ −K_D⁻¹ Y π̃`, so
//!   `π̃̇ ≈ −K_π⁻¹ Yᵀ K_D⁻¹ Y π̃`. With a single scalar gain the parameters would adapt at rates spread
//!   over orders of magnitude (a mass column is `g ℓ`, an inertia column `ℓ² q̈`: on the Panda at 20 % of
//!   its velocity limits the inertias would adapt 10³ times slower than the masses), so each parameter is normalized by its column's energy over a typical
//!   excitation ([`excitation_samples`]: the sampled configurations with 20 % of the velocity limits):
//!   `K_π⁻¹ = γ diag(σ_j² / (c_j + δ max_k c_k))`, `c_j = mean ‖B^{-½} K_D^{-½} Y_j‖² σ_j²` (Jacobi
//!   preconditioning in the relative parameters `θ_j = π_j/σ_j`, with `B = diag(2ζω)`). The floor
//!   `δ = ` [`PRECONDITIONER_FLOOR`] caps the gain of parameters excited `10³` times less than the best
//!   (they would drift on noise); unexcited ones (a zero column) never move. Scales per parameter type
//!   of body `i` ([`parameter_scales`]; model mass `m_i`, size `ℓ_i = max(√(tr I_o,i / 2m_i), 5 cm)`,
//!   the distance of a point mass from the joint frame origin): `σ_m = m_i + 0.1 m_total/n`, `σ_h = σ_m
//!   ℓ_i`, `σ_I = σ_m ℓ_i²` for every entry (an error in any entry is on the scale of the body, not of
//!   that entry's nominal value, which may be zero by symmetry); `σ_Fv = |F_v| + 0.1 K_D`, `σ_Fc = |F_c|
//!   + 0.02 τ_max`; `σ_a = |a| + 0.1 M̄`.
//!
//!   `γ` makes the fastest quasi-static mode of `B^{-½} K_D^{-½} Y K_π⁻¹ Yᵀ K_D^{-½} B^{-½}` at any
//!   sampled state equal to `adaptation_ratio` `κ = 0.5` ([`ADAPTATION_RATIO`]): on every joint the
//!   adaptation (an integral action on the torque) stays at half the bandwidth `2ζω_i` of its `s`-loop,
//!   which on the Panda differs by 7× between joints (the coupling bound leaves joints 1 and 3 at
//!   `ω ≈ 3 rad/s`). With 20 % model error and a 1.5 kg payload on the Panda, `Y π̂ − Y π` along a
//!   0.5 Hz sine falls from ≈ 3 N·m to ≈ 0.1 N·m within 10 s (`core/tests/control_adaptive.rs`); `κ`
//!   up to 4 stayed stable there.
//! - `k_s = 0` (no robust term), `φ = 0.05 rad/s`; `friction_columns` on when the controller's model has
//!   friction; `armature_columns` and `projection` on.
//!
//! **Cost** (Panda, 91 parameters, release build, 2-vCPU VM under load, 2026-12): one control step
//! ≈ 2.0 µs without projection (the regressor with `q̇_r ≠ q̇` is 1.2 µs of it), ≈ 4.5 µs in the run with
//! 20 % model error and a payload, where the estimates of two or three bodies press against the
//! consistency constraint and each takes a 4 × 4 Jacobi eigen-decomposition (≈ 1 µs) per tick.
//!
//! `π̂` starts at the controller's model's parameters ([`dynamic_params`] and the armature) and stays in
//! the state across deactivate/activate ([`ControlLaw::reactivate`]). Reported: `out.sliding = s`,
//! `out.lyapunov = ½ sᵀ (M̂(q) + diag(armature)) s` with the controller's model (the true `M` is unknown
//! to the controller).

use super::defaults::{mean_inertia_diagonal, pd_omega, sample_configurations, OMEGA_MAX, SAMPLES, ZETA};
use super::params::{Constraint, ParamSet, ParamSpec};
use super::{ControlLaw, Ctx, Input, Output, Setup, Space};
use crate::error::{Error, Result};
use crate::model::Model;
use crate::workspace::{Workspace, PARAMS_PER_BODY};
use crate::{dynamic_params, regressor, FrictionColumns};
use nalgebra::{DMatrix, DVector, Matrix3, Matrix4, Vector4};
use serde::{Deserialize, Serialize};

/// The layout of the parameter vector `π`: `10n` body parameters, then `n` viscous and `n` Coulomb
/// coefficients (with friction), then `n` armatures (with armature columns).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ParamLayout {
    /// Joints.
    pub n: usize,
    /// Whether `F_v`, `F_c` are estimated.
    pub friction: bool,
    /// Whether the armatures are estimated.
    pub armature: bool,
}

impl ParamLayout {
    /// Number of parameters `p`.
    pub fn len(&self) -> usize {
        PARAMS_PER_BODY * self.n + if self.friction { 2 * self.n } else { 0 } + if self.armature { self.n } else { 0 }
    }

    /// Whether there are no parameters (never for an arm).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Index of `F_v` of joint 0 (`F_c` follows `n` later), if estimated.
    pub fn friction_offset(&self) -> Option<usize> {
        self.friction.then_some(PARAMS_PER_BODY * self.n)
    }

    /// Index of the armature of joint 0, if estimated.
    pub fn armature_offset(&self) -> Option<usize> {
        self.armature.then_some(PARAMS_PER_BODY * self.n + if self.friction { 2 * self.n } else { 0 })
    }

    /// The regressor's friction columns.
    pub fn friction_columns(&self) -> FrictionColumns {
        if self.friction {
            FrictionColumns::ViscousCoulomb
        } else {
            FrictionColumns::None
        }
    }

    /// A name per parameter (`body3.m`, `body3.h_x`, `body3.I_xy`, `joint2.F_v`, `joint2.F_c`,
    /// `joint2.armature`; 1-based), for FMU outputs and logs.
    pub fn names(&self) -> Vec<String> {
        const BODY: [&str; PARAMS_PER_BODY] =
            ["m", "h_x", "h_y", "h_z", "I_xx", "I_xy", "I_yy", "I_xz", "I_yz", "I_zz"];
        let mut out: Vec<String> =
            (0..self.n).flat_map(|i| BODY.iter().map(move |b| format!("body{}.{b}", i + 1))).collect();
        if self.friction {
            out.extend((0..self.n).map(|i| format!("joint{}.F_v", i + 1)));
            out.extend((0..self.n).map(|i| format!("joint{}.F_c", i + 1)));
        }
        if self.armature {
            out.extend((0..self.n).map(|i| format!("joint{}.armature", i + 1)));
        }
        out
    }

    /// The parameters of `model` in this layout (what `π̂` starts from).
    pub fn params_of(&self, model: &Model) -> Vec<f64> {
        let mut pi = dynamic_params(model, self.friction_columns()).as_slice().to_vec();
        if self.armature {
            pi.extend(model.joints().iter().map(|j| j.drive().armature));
        }
        pi
    }
}

/// Slotine–Li adaptive control.
#[derive(Clone, Debug)]
pub struct Adaptive {
    /// `Λ` (1/s).
    pub lambda: DVector<f64>,
    /// `K_D` (N·m·s/rad).
    pub kd: DVector<f64>,
    /// The diagonal of `K_π⁻¹` (one entry per parameter, in the units of `π_j² / J`).
    pub gamma: DVector<f64>,
    /// Robust term gain `k_s` (N·m).
    pub k_s: DVector<f64>,
    /// Robust term boundary `φ` (rad/s).
    pub phi: DVector<f64>,
    /// Which parameters are estimated.
    pub layout: ParamLayout,
    /// Whether `π̂` is projected onto physically consistent values after each update.
    pub projection: bool,
    /// `π̂` at the first activation: the controller's model's parameters.
    pub pi_0: Vec<f64>,
    qd_r: DVector<f64>,
    qdd_r: DVector<f64>,
    yts: DVector<f64>,
}

/// The evolving state: the estimate `π̂`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct AdaptiveState {
    /// `π̂` in the law's [`ParamLayout`] (kg, kg·m, kg·m², N·m·s/rad, N·m, kg·m²).
    pub pi_hat: Vec<f64>,
}

impl AdaptiveState {
    /// `π̂` (for the FMU's `pi_hat` outputs).
    pub fn pi_hat(&self) -> &[f64] {
        &self.pi_hat
    }
}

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

/// What the Slotine–Li regressor is evaluated at.
#[derive(Clone, Copy, Debug)]
pub struct RegressorInput<'a> {
    /// `q` (rad).
    pub q: &'a [f64],
    /// `q̇` (rad/s; the friction columns use it).
    pub qd: &'a [f64],
    /// `q̇_r` (rad/s).
    pub qd_r: &'a [f64],
    /// `q̈_r` (rad/s²).
    pub qdd_r: &'a [f64],
}

impl ParamLayout {
    /// The full regressor `Y` (`n × p`: body, friction and armature columns) into `y`, so that `Y π` is
    /// `M q̈_r + C q̇_r + g + F_v q̇ + F_c σ(q̇) + diag(armature) q̈_r` (the armature columns are
    /// `diag(q̈_r)`; entries off their diagonal stay as they are, zero in a matrix made for this).
    ///
    /// Real-time: allocation-free.
    pub fn regressor_into(
        &self,
        model: &Model,
        ws: &mut Workspace,
        x: &RegressorInput,
        y: &mut DMatrix<f64>,
    ) -> Result<()> {
        if y.nrows() != self.n || y.ncols() != self.len() {
            return Err(Error::SizeMismatch {
                what: "adaptive regressor columns",
                expected: self.len(),
                actual: y.ncols(),
            });
        }
        let yr = regressor(model, ws, x.q, x.qd, x.qd_r, x.qdd_r, self.friction_columns())?;
        let c = yr.ncols();
        y.columns_mut(0, c).copy_from(&yr);
        if let Some(off) = self.armature_offset() {
            for (i, a) in x.qdd_r.iter().enumerate() {
                y[(i, off + i)] = *a;
            }
        }
        Ok(())
    }
}

/// Default `adaptation_ratio` (see the module docs).
pub const ADAPTATION_RATIO: f64 = 0.5;

/// The projection clips the eigenvalues of a body's pseudo-inertia `J` to `PSD_MARGIN · max |λ(J)|`, not
/// to 0: a body of a consistent but singular `J` (a point mass, a rod) would fail the Cholesky test at
/// every tick after.
pub const PSD_MARGIN: f64 = 1e-9;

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
        let (lo, hi) = super::defaults::sampling_range(model, i);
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

/// The diagonal of the default `K_π⁻¹` for `K_D` and the scales `σ` ([`parameter_scales`]), with `γ`
/// chosen so that the fastest quasi-static mode decays at `rate` (1/s), or `gamma` if given (see the
/// module docs).
pub fn default_adaptation_gains(
    model: &Model,
    layout: &ParamLayout,
    kd: &[f64],
    bandwidth: &[f64],
    sigma: &[f64],
    rate: f64,
    gamma: Option<f64>,
) -> Result<(DVector<f64>, f64)> {
    let n = model.nv();
    let p = layout.len();
    let mut ws = Workspace::new(model);
    let mut y = DMatrix::zeros(n, p);
    let samples = excitation_samples(model);
    // A_k = K_D^{-½} Y_k diag(σ), one per sample
    let mut a_k = Vec::with_capacity(samples.len());
    for (q, v, a) in &samples {
        layout.regressor_into(model, &mut ws, &RegressorInput { q, qd: v, qd_r: v, qdd_r: a }, &mut y)?;
        let mut m = y.clone();
        for j in 0..p {
            for i in 0..n {
                m[(i, j)] *= sigma[j] / (kd[i] * bandwidth[i]).sqrt();
            }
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
                    let f = pre[j].sqrt();
                    for i in 0..n {
                        m[(i, j)] *= f;
                    }
                }
                worst = worst.max((&*m * m.transpose()).symmetric_eigenvalues().max());
            }
            rate / worst
        }
    };
    Ok((DVector::from_iterator(p, (0..p).map(|j| gamma * sigma[j] * sigma[j] * pre[j])), gamma))
}

/// `½ sᵀ (M̂(q) + diag(armature)) s` of the controller's model, from the body placements the last
/// forward pass (the regressor's) left in `ws` (so no trigonometry again): `Σ_i ½ v_iᵀ I_i v_i +
/// ½ Σ_j a_j s_j²` with `v_i = ⁱX_λ v_λ + S_i s_i`.
///
/// Real-time: allocation-free.
fn sliding_energy(model: &Model, ws: &Workspace, s: &[f64]) -> f64 {
    let mut v_p = crate::spatial::Motion::zero();
    let mut t = 0.0;
    for (i, joint) in model.joints().iter().enumerate() {
        let vi = ws.li_m_i[i].act_inv_motion(&v_p) + joint.motion(s[i]);
        t += 0.5 * vi.dot(&model.bodies()[i].apply(&vi)) + 0.5 * joint.drive().armature * s[i] * s[i];
        v_p = vi;
    }
    t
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

impl ControlLaw for Adaptive {
    type State = AdaptiveState;
    const NAME: &'static str = "adaptive";
    const TABLE: &'static str = "adaptive";
    const PARAMS: &'static [ParamSpec] = &[
        ParamSpec::joint(
            "omega_n",
            "rad/s",
            Constraint::Positive,
            "natural frequency from which K_D and Λ derive (default: from the sample time and the coupling bound, ≤ 25 rad/s)",
        ),
        ParamSpec::joint("zeta", "1", Constraint::Positive, "damping ratio (default 1)"),
        ParamSpec::joint("Kd", "N.m.s/rad", Constraint::Positive, "gain on s, K_D (default 2 ζ ω M̄)"),
        ParamSpec::joint("Lambda", "1/s", Constraint::Positive, "Λ of s = q̃̇ + Λ q̃ (default ω)"),
        ParamSpec::scalar(
            "adaptation_ratio",
            "1",
            Constraint::Positive,
            "fastest quasi-static parameter mode over the s-loop bandwidth 2ζω, sets gamma (default 0.5)",
        ),
        ParamSpec::scalar("gamma", "1/J", Constraint::Positive, "scalar of K_π⁻¹ = gamma diag(σ²/(c + δ max c)) (default from adaptation_ratio)"),
        ParamSpec::scalar("K_pi", "1", Constraint::Positive, "uniform K_π = K_pi I instead of the scaled default (mixed units)"),
        ParamSpec::switch("friction_columns", "estimate viscous and Coulomb friction (default: on when the controller's model has friction)"),
        ParamSpec::switch("armature_columns", "estimate the armatures (default true)"),
        ParamSpec::switch("projection", "project π̂ onto physically consistent values after each update (default true)"),
        ParamSpec::joint("k_s", "N.m", Constraint::NonNegative, "robust term k_s sat(s/φ) (default 0: off)"),
        ParamSpec::joint("phi", "rad/s", Constraint::Positive, "boundary φ of the robust term (default 0.05 rad/s)"),
    ];
    const SPACE: Space = Space::Joint;
    const SUMMARY: &'static str = "τ = Y(q, q̇, q̇_r, q̈_r) π̂ + K_D s, π̂̇ = K_π⁻¹ Yᵀ s (Slotine–Li; Lyapunov ½sᵀMs)";

    fn configure(setup: &Setup, params: &mut ParamSet) -> Result<Self> {
        let model = setup.model;
        let n = model.nv();
        let mbar = mean_inertia_diagonal(model)?;
        let zeta = params.joint("zeta", || vec![ZETA; n])?;
        let omega_default = pd_omega(model, setup.period, zeta.as_slice(), &mbar, OMEGA_MAX)?;
        let omega = params.joint("omega_n", move || omega_default)?;
        let kd = params.joint("Kd", || (0..n).map(|i| 2.0 * zeta[i] * omega[i] * mbar[i]).collect())?;
        let lambda = params.joint("Lambda", || omega.as_slice().to_vec())?;
        let has_friction = model.joints().iter().any(|j| !j.friction().is_zero());
        let layout = ParamLayout {
            n,
            friction: params.flag("friction_columns", has_friction)?,
            armature: params.flag("armature_columns", true)?,
        };
        let projection = params.flag("projection", true)?;
        let k_s = params.joint("k_s", || vec![0.0; n])?;
        let phi = params.joint("phi", || vec![0.05; n])?;
        let p = layout.len();
        let gamma = if params.is_set("K_pi") {
            DVector::from_element(p, 1.0 / params.scalar("K_pi", 1.0)?)
        } else {
            let sigma = parameter_scales(model, &layout, kd.as_slice(), &mbar);
            let ratio = params.scalar("adaptation_ratio", ADAPTATION_RATIO)?;
            let bandwidth: Vec<f64> = (0..n).map(|i| 2.0 * zeta[i] * omega[i]).collect();
            let explicit = if params.is_set("gamma") { Some(params.scalar("gamma", 1.0)?) } else { None };
            let (gains, g) =
                default_adaptation_gains(model, &layout, kd.as_slice(), &bandwidth, &sigma, ratio, explicit)?;
            params.scalar("gamma", g)?;
            gains
        };
        Ok(Self {
            lambda,
            kd,
            gamma,
            k_s,
            phi,
            layout,
            projection,
            pi_0: layout.params_of(model),
            qd_r: DVector::zeros(n),
            qdd_r: DVector::zeros(n),
            yts: DVector::zeros(p),
        })
    }

    fn activate(&mut self, _ctx: &mut Ctx, _input: &Input, _qd: &DVector<f64>) -> Result<Self::State> {
        Ok(AdaptiveState { pi_hat: self.pi_0.clone() })
    }

    fn reactivate(
        &mut self,
        ctx: &mut Ctx,
        input: &Input,
        qd: &DVector<f64>,
        previous: Self::State,
    ) -> Result<Self::State> {
        if previous.pi_hat.len() == self.pi_0.len() && previous.pi_hat.iter().all(|v| v.is_finite()) {
            Ok(previous)
        } else {
            self.activate(ctx, input, qd)
        }
    }

    /// Real-time: allocation-free.
    fn output(&mut self, ctx: &mut Ctx, state: &Self::State, input: &Input, out: &mut Output) -> Result<()> {
        let n = self.qd_r.len();
        if state.pi_hat.len() != self.yts.len() {
            return Err(Error::SizeMismatch {
                what: "adaptive state pi_hat",
                expected: self.yts.len(),
                actual: state.pi_hat.len(),
            });
        }
        let mut e2 = 0.0;
        for i in 0..n {
            let e = input.q_ref[i] - input.q[i];
            let ed = input.qd_ref[i] - out.qd[i];
            self.qd_r[i] = input.qd_ref[i] + self.lambda[i] * e;
            self.qdd_r[i] = input.qdd_ref[i] + self.lambda[i] * ed;
            out.sliding[i] = ed + self.lambda[i] * e;
            e2 += e * e;
        }
        // τ = Y π̂ and Yᵀ s (kept for commit) straight from the workspace's regressor, no copy
        let yr = regressor(
            ctx.model,
            ctx.ws,
            input.q,
            out.qd.as_slice(),
            self.qd_r.as_slice(),
            self.qdd_r.as_slice(),
            self.layout.friction_columns(),
        )?;
        let c = yr.ncols();
        let pi = &state.pi_hat;
        out.tau_law.gemv(1.0, &yr, &nalgebra::DVectorView::from_slice(&pi[..c], c), 0.0);
        self.yts.rows_mut(0, c).gemv_tr(1.0, &yr, &out.sliding, 0.0);
        if let Some(off) = self.layout.armature_offset() {
            for i in 0..n {
                out.tau_law[i] += pi[off + i] * self.qdd_r[i];
                self.yts[off + i] = self.qdd_r[i] * out.sliding[i];
            }
        }
        for i in 0..n {
            let s = out.sliding[i];
            out.tau_law[i] += self.kd[i] * s;
            if self.k_s[i] > 0.0 {
                out.tau_law[i] += self.k_s[i] * (s / self.phi[i]).clamp(-1.0, 1.0);
            }
        }
        out.e_norm = e2.sqrt();
        out.lyapunov = sliding_energy(ctx.model, ctx.ws, out.sliding.as_slice());
        Ok(())
    }

    /// `π̂ += T K_π⁻¹ Yᵀ s` with the `Yᵀ s` that [`output`](ControlLaw::output) just computed for this
    /// input (kept in the law's scratch), then the projection.
    ///
    /// Real-time: allocation-free.
    fn commit(&mut self, ctx: &mut Ctx, state: &mut Self::State, _input: &Input, _out: &Output) -> Result<()> {
        for ((p, g), ys) in state.pi_hat.iter_mut().zip(self.gamma.iter()).zip(self.yts.iter()) {
            *p += ctx.period * g * ys;
        }
        if self.projection {
            project(&self.layout, &mut state.pi_hat);
        }
        Ok(())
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
