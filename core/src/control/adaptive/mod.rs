//! Adaptive control of Slotine & Li ("On the adaptive control of robot manipulators", IJRR 6(3), 1987;
//! *Applied Nonlinear Control*, 1991, §9.2; Siciliano et al., *Robotics*, §8.5.4), with the bounded
//! adaptation of Ioannou & Sun (*Robust Adaptive Control*, 1996, §8.5: projection, switching σ):
//!
//! `q̇_r = q̇_d + Λ q̃`, `q̈_r = q̈_d + Λ q̃̇`, `s = q̇_r − q̇ = q̃̇ + Λ q̃` (`q̃ = q_d − q`),
//!
//! `τ = Y(q, q̇, q̇_r, q̈_r) π̂ + (1 + ρ / max(‖s‖, φ)) K_D(q) s`,
//!
//! `π̂̇ = K_π⁻¹ Yᵀ s − σ₀ w(|π̂ − π₀| / σ) (π̂ − π₀)` (per parameter), then the projection `P`,
//!
//! with `Y π = M(q) q̈_r + C(q, q̇) q̇_r + g(q) + F_v q̇ + F_c σ(q̇_d) + diag(armature) q̈_r` linear in
//! `π = [π_bodies (10n); F_v (n); F_c (n); armature (n)]` ([`regressor`] with the
//! Christoffel `C`, so `Ṁ − 2C` is skew; the friction block when `friction_columns`, the armature block
//! `y_arm = diag(q̈_r)` when `armature_columns`; the Coulomb column takes the sign of `q̇_d`
//! (`friction_velocity = "reference"`, as the common layer's friction feedforward), so an exact sign
//! does not chatter at rest: with it of the measured `q̇` the law switched ±F_c (1 N·m) on the TALOS
//! arm's joints from the first tick and pinned its 1 N·m gripper at its limit).
//!
//! **Derivation** (signs as used here). The plant is `M q̈ + C q̇ + g + τ_f(q̇) = τ` (`M` with the armature).
//! With `q̈ = q̈_r − ṡ` and `C q̇ = C q̇_r − C s`: `M ṡ + C s = Y π − τ`. With the law (no robust term),
//! `M ṡ + (C + K_D) s = −Y π̃`, where `π̃ = π̂ − π` (the residual is `−Y π̃`, not `+`). For
//! `V = ½ sᵀ M s + ½ π̃ᵀ K_π π̃`: `V̇ = sᵀ(−C s − K_D s − Y π̃) + ½ sᵀ Ṁ s + π̃ᵀ K_π π̂̇ = −sᵀ K_D s + π̃ᵀ(K_π π̂̇ −
//! Yᵀ s) = −sᵀ K_D s ≤ 0` with the gradient law. This holds for any symmetric positive definite `K_D`,
//! also one that varies with `q` (it does not enter `V`). So `s` and `π̃` stay bounded, `s ∈ L₂`, and
//! (Barbalat, bounded `ṡ` along a bounded reference) `s → 0`, hence `q̃ → 0` through the stable filter
//! `q̃̇ + Λq̃ = s`. `π̂ → π` needs persistent excitation; without it only `Y π̂ → Y π` along the trajectory.
//!
//! **Robustification** (what keeps the transient near computed torque's and `π̂` bounded):
//! - **Model damping** (the default): `K_D(q) = B^½ (M̂(q) + diag(armature)) B^½`, `B = diag(2ζω)`, with
//!   the controller's model (one CRBA per tick). Every joint's `s`-loop then decays at `2ζω` whatever
//!   its inertia, and at `π̂ = π₀` the law *is* computed torque with the same model: `τ = M̂(q̈_d + (Λ + B)
//!   q̃̇ + B Λ q̃) + Ĉ q̇_r + ĝ`, with `Λ = ω`, `B = 2ω` (`ζ = 1`) its gains `K_D = 3ω`, `K_P = 2ω²`. `ω`
//!   is computed torque's default (sample time, ≤ 25 rad/s: `T·2ζω ≤ 0.5`). The constant diagonal
//!   `K_D = 2ζω M̄` of before (set `Kd` to get it; `ω` then from the coupling bound [`pd_omega`]) must be
//!   low enough for the configuration where a joint moves least inertia: on the Kinova Jaco j2s6s200 that
//!   left joints 1, 4 and 6 at `ω ≈ 0.5–1.5 rad/s`, `½ sᵀ M s` of the initial parameter error flowed into
//!   joint 4 (`M_44 ≈ 1e-3 kg·m²`), and with `--model-error 0.2 --payload 1.5` the run ended 2.03 rad from
//!   the goal where computed torque ended 4.7e-2; with the model damping it ends 2.2e-3.
//! - **Switching σ-modification** (Ioannou & Sun §8.5.2, eq. 8.5.20, per parameter in the scaled
//!   `θ_j = (π̂_j − π₀_j)/σ_j`): `w(x) = 0` for `x ≤ M₀`, `x/M₀ − 1` up to `2M₀`, 1 beyond
//!   ([`leakage_weight`]); `σ₀ = ` [`LEAKAGE`] `= 1 s⁻¹`, `M₀ = ` [`LEAKAGE_BOUND`] `= 3` scales. With
//!   diagonal `K_π`, `π̃_j (π̂_j − π₀_j) ≥ 0` wherever `w > 0` if the true `π_j` lies within `M₀ σ_j` of
//!   `π₀_j`, so the leakage only lowers `V` there: the ideal law is unchanged inside the bound (a 20 %
//!   model error is 0.2σ, a payload of the arm's own last-body mass ≈ 1σ on its mass) and no estimate
//!   drifts beyond ≈ `2M₀ σ_j` (on noise, unmodelled dynamics, a saturated plant).
//! - **Robust term** `ρ K_D(q) s / max(‖s‖, φ)` (Slotine & Li 1991 §9.2's "small robust corrective term",
//!   as a unit vector in the `K_D` metric, so `sᵀ τ_r ≥ 0` and `V̇ ≤ −(1 + ρ/max(‖s‖, φ)) sᵀ K_D s`):
//!   `ρ = φ = 0.05 rad/s` ([`ROBUST_RHO`], [`ROBUST_PHI`]): inside the boundary layer it doubles the
//!   damping (`T·2ζω(1 + ρ/φ) ≤ 0.1` at 1 kHz; configure refuses a sum above 2), outside it adds the
//!   constant push `ρ K_D ŝ` against a bounded residual.
//! - **No gradient from a saturated joint**: where the torque limit clipped joint `i`, the plant did not
//!   get `(Y π̂ + K_D s)_i`, so `s_i` does not measure `π̃` (the adaptation would wind up): row `i` leaves
//!   `Yᵀ s` that tick (the TALOS arm's 1 N·m gripper, saturated on its sine: final error 0.42 → 0.11
//!   rad when the whole step was skipped).
//! - **Projection** `P` onto physically consistent `π̂`:
//!   - each body's pseudo-inertia `J = [[Σ, h], [hᵀ, m]]`, `Σ = ½ tr(I_o) 1 − I_o` (linear in its 10
//!     parameters), is clipped to `J ⪰ 0` by zeroing its negative eigenvalues (the nearest point in the
//!     Frobenius norm of `J`; `J ⪰ 0` ⇔ `m ≥ 0` and the rotational inertia about the centre of mass
//!     positive semidefinite with the triangle inequalities: Wensing, Kim & Slotine, IEEE RA-L 2018).
//!     Checked first by a 4 × 4 Cholesky, so a consistent estimate costs no eigen-decomposition;
//!   - `F_v, F_c, armature ≥ 0` (clamped: a box, the nearest point in any diagonal metric, so this part
//!     keeps `V̇ ≤ 0`).
//!
//!   The body projection is Euclidean in `J`, not in the `K_π` metric, so it may raise `½ π̃ᵀ K_π π̃`
//!   slightly when it acts; it is a safety net against estimates no body can have (switch `projection`
//!   off, `leakage = 0`, `rho = 0`, `friction_velocity = "measured"` to get the textbook law).
//!
//! **Discretization**: explicit Euler over one period, `π̂_{k+1} = P(π̂_k + T (K_π⁻¹ Y_kᵀ s_k − σ₀ w (π̂_k −
//! π₀)))` with the regressor and `s` of this tick (computed in `output`, applied in `commit`).
//!
//! **Adaptation gains**, scaled to the arm ([`default_adaptation_gains`]):
//! - `K_π⁻¹`: a preconditioned gradient law. In the quasi-static limit `s ≈ −K_D⁻¹ Y π̃`, so
//!   `π̃̇ ≈ −K_π⁻¹ Yᵀ K_D⁻¹ Y π̃`. With a single scalar gain the parameters would adapt at rates spread
//!   over orders of magnitude (a mass column is `g ℓ`, an inertia column `ℓ² q̈`: on the Panda at 20 % of
//!   its velocity limits the inertias would adapt 10³ times slower than the masses), so each parameter is
//!   normalized by its column's energy over a typical excitation ([`excitation_samples`]: the sampled
//!   configurations with 20 % of the velocity limits): `K_π⁻¹ = γ diag(σ_j² / (c_j + δ max_k c_k))`,
//!   `c_j = mean ‖W Y_j‖² σ_j²` with `Wᵀ W = (B^½ K_D(q) B^½)⁻¹` (Jacobi preconditioning in the relative
//!   parameters `θ_j = π_j/σ_j`). The floor `δ = ` [`PRECONDITIONER_FLOOR`] caps the gain of parameters
//!   excited `10³` times less than the best (they would drift on noise); unexcited ones (a zero column)
//!   never move. Scales per parameter type of body `i` ([`parameter_scales`]; model mass `m_i`, size
//!   `ℓ_i = max(√(tr I_o,i / 2m_i), 5 cm)`, the distance of a point mass from the joint frame origin):
//!   `σ_m = m_i + 0.1 m_total/n`, `σ_h = σ_m ℓ_i`, `σ_I = σ_m ℓ_i²` for every entry (an error in any entry
//!   is on the scale of the body, not of that entry's nominal value, which may be zero by symmetry);
//!   `σ_Fv = |F_v| + 0.1 K̄_D`, `σ_Fc = |F_c| + 0.02 τ_max`; `σ_a = |a| + 0.1 M̄`.
//! - `γ` makes the fastest quasi-static mode of `W Y K_π⁻¹ Yᵀ Wᵀ` at any sampled state equal to
//!   `adaptation_ratio` `κ = 0.5` ([`ADAPTATION_RATIO`]): the adaptation (an integral action on the
//!   torque) stays at half the bandwidth `2ζω` of the `s`-loop on every arm. With 20 % model error and a
//!   1.5 kg payload on the Panda, `Y π̂ − Y π` along a 0.5 Hz sine falls ≥ 5× within 30 s
//!   (`core/tests/control_adaptive.rs`).
//! - `friction_columns` on when the controller's model has friction; `armature_columns` and
//!   `projection` on.
//!
//! Measured (`rmc sim --model-error 0.2 --payload P`, 1 kHz, final error, computed torque → adaptive):
//! quintic: Jaco 4.7e-2 → 2.2e-3, UR3 0.31 → 1.2e-4, UR5 2.0e-2 → 1.5e-4, UR10 0.23 → 7.3e-4, Panda
//! 2.2e-2 → 1.9e-3 (P = 1.5 kg), SO-100 0.24 → 1.6e-3 (P = 0.1 kg); sine (RMS): Jaco 3.8e-2 → 4.5e-3, UR10
//! 0.21 → 1.1e-2, Panda 2.3e-2 → 2.6e-3.
//!
//! **Cost** (Panda, 91 parameters, release build, 2-vCPU VM under load, 2026-12, before the model
//! damping): one control step ≈ 2.0 µs without projection (the regressor with `q̇_r ≠ q̇` is 1.2 µs of it),
//! ≈ 4.5 µs in the run with 20 % model error and a payload, where the estimates of two or three bodies
//! press against the consistency constraint and each takes a 4 × 4 Jacobi eigen-decomposition (≈ 1 µs)
//! per tick. The model damping adds one CRBA and an `n × n` product.
//!
//! `π̂` starts at the controller's model's parameters ([`dynamic_params`](crate::dynamic_params) and the
//! armature) and stays in the state across deactivate/activate ([`ControlLaw::reactivate`]). Reported:
//! `out.sliding = s`, `out.lyapunov = ½ sᵀ (M̂(q) + diag(armature)) s` with the controller's model (the
//! true `M` is unknown to the controller).

mod gains;
mod layout;
mod projection;

pub use gains::{
    default_adaptation_gains, excitation_samples, parameter_scales, ADAPTATION_RATIO, PRECONDITIONER_FLOOR,
};
pub use layout::{ParamLayout, RegressorInput};
pub use projection::{leakage_weight, project, PSD_MARGIN};

use super::defaults::{
    joint_inertia, mean_inertia_diagonal, pd_omega, unit_mass_omega, OMEGA_MAX, SAMPLED_BOUND, ZETA,
};
use super::params::{Constraint, ParamSet, ParamSpec};
use super::{ControlLaw, Ctx, Input, Output, Setup, Space};
use crate::error::{Error, Result};
use crate::model::Model;
use crate::regressor;
use crate::workspace::Workspace;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// Default switching-σ bound `M₀` (in parameter scales `σ_j`, see the module docs).
pub const LEAKAGE_BOUND: f64 = 3.0;
/// Default switching-σ leakage rate `σ₀` (1/s).
pub const LEAKAGE: f64 = 1.0;
/// Default robust term `ρ` (rad/s) and its boundary layer `φ` (rad/s).
pub const ROBUST_RHO: f64 = 0.05;
/// Default boundary layer `φ` (rad/s) of the robust term.
pub const ROBUST_PHI: f64 = 0.05;

/// The damping `K_D` of the law.
#[derive(Clone, Debug, PartialEq)]
pub enum Damping {
    /// `K_D(q) = B^½ (M̂(q) + diag(armature)) B^½`, `B = diag(β)` (1/s), with the controller's model:
    /// every joint's `s`-loop decays at `β_i` whatever its inertia (the default).
    Model {
        /// `√β_i` (1/√s).
        beta_sqrt: DVector<f64>,
    },
    /// A constant diagonal `K_D` (N·m·s/rad): the `Kd` key.
    Diagonal(DVector<f64>),
}

/// Slotine–Li adaptive control.
#[derive(Clone, Debug)]
pub struct Adaptive {
    /// `Λ` (1/s).
    pub lambda: DVector<f64>,
    /// `K_D`: model-weighted or diagonal.
    pub damping: Damping,
    /// The diagonal of `K_π⁻¹` (one entry per parameter, in the units of `π_j² / J`).
    pub gamma: DVector<f64>,
    /// Robust term `ρ` (rad/s): `τ_r = ρ K_D s / max(‖s‖, φ)`.
    pub rho: f64,
    /// Boundary layer `φ` of the robust term (rad/s).
    pub phi: f64,
    /// Switching-σ leakage rate `σ₀` (1/s; 0: off).
    pub leakage: f64,
    /// Switching-σ bound `M₀` (in scales `σ_j`).
    pub leakage_bound: f64,
    /// The scales `σ_j` of the parameters ([`parameter_scales`]).
    pub sigma: DVector<f64>,
    /// Which parameters are estimated.
    pub layout: ParamLayout,
    /// Whether `π̂` is projected onto physically consistent values after each update.
    pub projection: bool,
    /// Whether the Coulomb column's sign is taken of `q̇_d` (`friction_velocity = "reference"`) rather
    /// than of the law's velocity.
    pub coulomb_on_reference: bool,
    /// `π̂` at the first activation: the controller's model's parameters.
    pub pi_0: Vec<f64>,
    qd_r: DVector<f64>,
    qdd_r: DVector<f64>,
    yts: DVector<f64>,
    m_hat: DMatrix<f64>,
    kd_s: DVector<f64>,
    y_body: DMatrix<f64>,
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

impl Adaptive {
    /// `K_D(q) s` into `self.kd_s` (the model damping's `M̂(q)` by CRBA, before the regressor's pass).
    ///
    /// Real-time: allocation-free.
    fn damping_times(&mut self, model: &Model, ws: &mut Workspace, q: &[f64], s: &DVector<f64>) -> Result<()> {
        match &self.damping {
            Damping::Diagonal(kd) => self.kd_s.zip_zip_apply(kd, s, |o, k, s| *o = k * s),
            Damping::Model { beta_sqrt } => {
                joint_inertia(model, ws, q, &mut self.m_hat)?;
                let n = s.len();
                for i in 0..n {
                    let mut acc = 0.0;
                    for j in 0..n {
                        acc += self.m_hat[(i, j)] * beta_sqrt[j] * s[j];
                    }
                    self.kd_s[i] = beta_sqrt[i] * acc;
                }
            }
        }
        Ok(())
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
            "natural frequency from which K_D and Λ derive (default: as computed torque's, from the sample time, ≤ 25 rad/s; with Kd set: from the coupling bound)",
        ),
        ParamSpec::joint("zeta", "1", Constraint::Positive, "damping ratio (default 1)"),
        ParamSpec::joint("Kd", "N.m.s/rad", Constraint::Positive, "a constant diagonal K_D instead of the model damping K_D(q) = B^½ M̂(q) B^½, B = diag(2ζω) (default: unset)"),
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
        ParamSpec::choice("friction_velocity", &["reference", "measured"], "the velocity whose sign the Coulomb column F_c σ(·) takes: q̇_d (default; no chatter at rest) or the law's velocity (the textbook regressor)"),
        ParamSpec::scalar("leakage", "1/s", Constraint::NonNegative, "switching σ-modification: π̂ leaks toward the model's π₀ at this rate where |π̂_j − π₀_j| > leakage_bound σ_j (default 1; 0: off)"),
        ParamSpec::scalar("leakage_bound", "1", Constraint::Positive, "M₀ of the switching σ-modification, in parameter scales σ_j (default 3)"),
        ParamSpec::scalar("rho", "rad/s", Constraint::NonNegative, "robust term ρ K_D s / max(‖s‖, φ) (default 0.05; 0: off)"),
        ParamSpec::scalar("phi", "rad/s", Constraint::Positive, "boundary layer φ of the robust term (default 0.05)"),
    ];
    const SPACE: Space = Space::Joint;
    const SUMMARY: &'static str =
        "τ = Y(q, q̇, q̇_r, q̈_r) π̂ + K_D(q) s, π̂̇ = K_π⁻¹ Yᵀ s − σ(π̂)(π̂ − π₀) (Slotine–Li; Lyapunov ½sᵀMs)";

    fn configure(setup: &Setup, params: &mut ParamSet) -> Result<Self> {
        let model = setup.model;
        let n = model.nv();
        let mbar = mean_inertia_diagonal(model)?;
        let zeta = params.joint("zeta", || vec![ZETA; n])?;
        let diagonal = params.is_set("Kd");
        let omega = if diagonal {
            let omega_default = pd_omega(model, setup.period, zeta.as_slice(), &mbar, OMEGA_MAX)?;
            params.joint("omega_n", move || omega_default)?
        } else {
            // T λ_max(M⁻¹ K_D) = T·2ζω with the exact model: the unit-mass bound of computed torque,
            // with room for the robust term's extra damping inside its boundary layer
            let z = zeta.as_slice().to_vec();
            params.joint("omega_n", move || unit_mass_omega(setup.period, &z, OMEGA_MAX))?
        };
        let bandwidth: Vec<f64> = (0..n).map(|i| 2.0 * zeta[i] * omega[i]).collect();
        let (damping, kd_mean) = if diagonal {
            let kd = params.joint("Kd", Vec::new)?;
            let mean = kd.as_slice().to_vec();
            (Damping::Diagonal(kd), mean)
        } else {
            let beta_sqrt = DVector::from_iterator(n, bandwidth.iter().map(|b| b.sqrt()));
            (Damping::Model { beta_sqrt }, (0..n).map(|i| bandwidth[i] * mbar[i]).collect())
        };
        let lambda = params.joint("Lambda", || omega.as_slice().to_vec())?;
        let has_friction = model.joints().iter().any(|j| !j.friction().is_zero());
        let layout = ParamLayout {
            n,
            friction: params.flag("friction_columns", has_friction)?,
            armature: params.flag("armature_columns", true)?,
        };
        let projection = params.flag("projection", true)?;
        let coulomb_on_reference = params.choice("friction_velocity", 0)? == 0;
        let leakage = params.scalar("leakage", LEAKAGE)?;
        let leakage_bound = params.scalar("leakage_bound", LEAKAGE_BOUND)?;
        let rho = params.scalar("rho", ROBUST_RHO)?;
        let phi = params.scalar("phi", ROBUST_PHI)?;
        // the robust term adds ρ/φ of K_D inside its boundary layer: the sampled loop must stay stable
        let peak = setup.period * bandwidth.iter().copied().fold(0.0, f64::max) * (1.0 + rho / phi);
        if !diagonal && peak > 4.0 * SAMPLED_BOUND {
            return Err(Error::Control {
                law: Self::NAME,
                reason: format!(
                    "T·2ζω·(1 + rho/phi) = {peak:.2} > {}: the damping would make the sampled loop unstable (lower omega_n or rho/phi)",
                    4.0 * SAMPLED_BOUND
                ),
            });
        }
        let p = layout.len();
        let sigma = parameter_scales(model, &layout, &kd_mean, &mbar);
        let gamma = if params.is_set("K_pi") {
            DVector::from_element(p, 1.0 / params.scalar("K_pi", 1.0)?)
        } else {
            let ratio = params.scalar("adaptation_ratio", ADAPTATION_RATIO)?;
            let explicit = if params.is_set("gamma") { Some(params.scalar("gamma", 1.0)?) } else { None };
            let (gains, g) = default_adaptation_gains(model, &layout, &damping, &bandwidth, &sigma, ratio, explicit)?;
            params.scalar("gamma", g)?;
            gains
        };
        Ok(Self {
            lambda,
            damping,
            gamma,
            rho,
            phi,
            leakage,
            leakage_bound,
            sigma: DVector::from_vec(sigma),
            layout,
            projection,
            coulomb_on_reference,
            pi_0: layout.params_of(model),
            qd_r: DVector::zeros(n),
            qdd_r: DVector::zeros(n),
            yts: DVector::zeros(p),
            m_hat: DMatrix::zeros(n, n),
            kd_s: DVector::zeros(n),
            y_body: DMatrix::zeros(n, crate::workspace::PARAMS_PER_BODY * n),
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
        // K_D(q) s first: the model damping's CRBA overwrites what the regressor's pass leaves in ws
        self.damping_times(ctx.model, ctx.ws, input.q, &out.sliding)?;
        // τ = Y π̂ and Yᵀ s (kept for commit) straight from the workspace's regressor, no copy
        let yr = regressor(
            ctx.model,
            ctx.ws,
            input.q,
            out.qd.as_slice(),
            self.qd_r.as_slice(),
            self.qdd_r.as_slice(),
            crate::FrictionColumns::None,
        )?;
        let c = yr.ncols();
        let pi = &state.pi_hat;
        out.tau_law.gemv(1.0, &yr, &nalgebra::DVectorView::from_slice(&pi[..c], c), 0.0);
        self.yts.rows_mut(0, c).gemv_tr(1.0, &yr, &out.sliding, 0.0);
        // kept for commit, which removes the rows of the joints the torque limit clips
        self.y_body.copy_from(&yr);
        // the friction columns: viscous on the law's velocity, Coulomb's sign on q̇_d (friction_velocity
        // = reference) or on the law's velocity (measured)
        if let Some(off) = self.layout.friction_offset() {
            for (i, joint) in ctx.model.joints().iter().enumerate() {
                let v = if self.coulomb_on_reference { input.qd_ref[i] } else { out.qd[i] };
                let (y_v, y_c) = (out.qd[i], joint.friction().sign.eval(v));
                out.tau_law[i] += pi[off + i] * y_v + pi[off + n + i] * y_c;
                self.yts[off + i] = y_v * out.sliding[i];
                self.yts[off + n + i] = y_c * out.sliding[i];
            }
        }
        if let Some(off) = self.layout.armature_offset() {
            for i in 0..n {
                out.tau_law[i] += pi[off + i] * self.qdd_r[i];
                self.yts[off + i] = self.qdd_r[i] * out.sliding[i];
            }
        }
        // K_D s + ρ K_D s / max(‖s‖, φ): the robust term is a unit vector in the K_D metric outside the
        // boundary layer, so sᵀ τ_r ≥ 0 (V̇ ≤ −(1 + ρ/max(‖s‖, φ)) sᵀ K_D s)
        let robust = 1.0 + self.rho / out.sliding.norm().max(self.phi);
        for i in 0..n {
            out.tau_law[i] += robust * self.kd_s[i];
        }
        out.e_norm = e2.sqrt();
        out.lyapunov = sliding_energy(ctx.model, ctx.ws, out.sliding.as_slice());
        Ok(())
    }

    /// `π̂ += T (K_π⁻¹ Yᵀ s − σ₀ w(|π̂ − π₀|/σ) (π̂ − π₀))` with the `Yᵀ s` that
    /// [`output`](ControlLaw::output) just computed for this input (kept in the law's scratch; not at a tick
    /// where the torque limit clipped the command), then the projection.
    ///
    /// Real-time: allocation-free.
    fn commit(&mut self, ctx: &mut Ctx, state: &mut Self::State, _input: &Input, out: &Output) -> Result<()> {
        let t = ctx.period;
        // where the torque limit clipped joint i, the plant did not get (Y π̂ + K_D s)_i and s_i no longer
        // measures the parameter error (adaptation would wind up): that joint's row leaves Yᵀ s
        if out.saturated_count > 0 {
            let n = self.qd_r.len();
            for i in (0..n).filter(|&i| out.saturated[i]) {
                let s_i = out.sliding[i];
                for (j, y) in self.y_body.row(i).iter().enumerate() {
                    self.yts[j] -= y * s_i;
                }
                for off in [self.layout.friction_offset(), self.layout.armature_offset()].into_iter().flatten() {
                    self.yts[off + i] = 0.0;
                }
                if let Some(off) = self.layout.friction_offset() {
                    self.yts[off + n + i] = 0.0;
                }
            }
        }
        for (j, p) in state.pi_hat.iter_mut().enumerate() {
            let mut dp = self.gamma[j] * self.yts[j];
            if self.leakage > 0.0 {
                let d = *p - self.pi_0[j];
                dp -= self.leakage * leakage_weight(d.abs() / self.sigma[j], self.leakage_bound) * d;
            }
            *p += t * dp;
        }
        if self.projection {
            project(&self.layout, &mut state.pi_hat);
        }
        Ok(())
    }
}
