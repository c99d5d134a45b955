//! Robust control by sliding mode on an imperfect inverse dynamics (Siciliano et al., *Robotics*,
//! §8.5.3 "Robust control", eqs. 8.66–8.78):
//!
//! `τ = M̂(q) y + n̂(q, q̇)`, `y = q̈_d + K_D q̃̇ + K_P q̃ + w`, `q̃ = q_d − q`,
//!
//! `w = ρ z / ‖z‖` (`‖z‖ ≥ ε`), `w = ρ z / ε` (`‖z‖ < ε`, the boundary layer), `z = DᵀQξ`,
//!
//! with `ξ = [q̃; q̃̇]`, `D = [0; I]`, and `Q ≻ 0` solving `H̃ᵀQ + QH̃ = −P` for the nominal error dynamics
//! `H̃ = [[0, I], [−K_P, −K_D]]` ([`lyapunov`](super::lyapunov); the gains are diagonal, so `Q` is `n`
//! decoupled `2 × 2` blocks). Evaluated as one RNEA call with the controller's model, `τ = rneâ(q, q̇, y) +
//! diag(armature) y`, as computed torque is.
//!
//! **Why it works.** With `M⁻¹M̂ = I + E`, the closed loop is `ξ̇ = H̃ξ + D(η − w)`, where the uncertainty
//! `η = (I − M⁻¹M̂) y − M⁻¹ñ` (`ñ = n̂ − n`) depends on `w` itself through `y`. `V = ξᵀQξ` has
//! `V̇ = −ξᵀPξ + 2zᵀ(η − w)`; outside the layer `zᵀ(η − w) ≤ ‖z‖(‖η‖ − ρ) ≤ 0` as soon as `ρ ≥ ‖η‖`. The
//! theory (eq. 8.72) needs `‖M⁻¹M̂ − I‖ ≤ α < 1` for all `q` and then a bound that accounts for `‖w‖ = ρ`
//! inside `η`: `ρ ≥ (α Q_M + α ‖K‖ ‖ξ‖ + M_M Φ) / (1 − α)`, with `Q_M ≥ ‖q̈_d‖`, `‖K‖ = ‖[K_P K_D]‖`,
//! `M_M ≥ ‖M⁻¹‖` and `Φ ≥ ‖ñ‖`. Here `ρ = ρ₀ + ρ₁‖ξ‖ + ρ₂‖ξ‖²` (rad/s², an acceleration: `w` adds to
//! `y`). Inside the boundary layer `w = (ρ/ε) z` is a high-gain linear feedback instead of a switch: the
//! error no longer converges to zero but is ultimately bounded, with `‖z‖` of the order `ε ‖η‖ / ρ`, and
//! the command is continuous (no chattering in continuous time). As `ε → 0` the bound shrinks until the
//! sample time sets a floor: the layer's velocity gain `ρ Q₂₂/ε` makes the sampled loop oscillate once
//! `T ρ Q₂₂ / ε ≳ 1`, the switch then toggles every tick (discrete chattering, `‖q̃̇‖ ~ ρT`), and the
//! error stops decreasing while the torque's total variation keeps growing (`core/tests/control_sliding.rs`).
//!
//! **Defaults** (no gains file):
//! - `K_P = ω²`, `K_D = 2ζω` (unit-mass error dynamics, [`defaults`](super::defaults)).
//! - `P = blockdiag(K_P, I)` (`P = "scaled"`; `"identity"` gives `P = I`): then `Q_i = [[k_p/k_d + k_d/2,
//!   ½], [½, 1/k_d]]` and `z_i = ½ q̃_i + q̃̇_i / k_d,i` (rad), a sliding surface `q̃̇ = −(k_d/2) q̃` with the
//!   bandwidth `ζω` of the nominal loop. `P = I` gives `z_i = q̃_i/(2k_p) + (1 + 1/k_p) q̃̇_i/(2k_d)`, whose surface
//!   `q̃̇ = −(k_d/(k_p + 1)) q̃` is slow (0.08 rad/s at `ω = 25`).
//! - `rho_0 = 0.25 · max_q ‖M̂(q)⁻¹ ĝ(q)‖` over the sampled configurations: `α/(1 − α)` of the model's own
//!   gravity acceleration for `α = 0.2` (20 % parameter error); `rho_1 = rho_2 = 0`. The state-dependent
//!   terms the theory asks for (`α‖K‖/(1 − α)` ≈ 160 rad/s² per unit of `‖ξ‖` at `ω = 25`) are left to
//!   the user: inside the layer they raise its gain `ρ/ε` with `‖ξ‖` (which can be large on the sliding
//!   surface, where `z ≈ 0`) beyond what the sampled loop tolerates, and the nominal `K_P, K_D` already
//!   stabilize 20 % errors.
//! - `epsilon = 4 T ρ₀ max_i Q₂₂,i` (the units of `z`: rad with the default `P`): the layer's velocity gain
//!   then takes `T ρ₀ Q₂₂/ε ≤ 0.25` ([`SAMPLED_BOUND`]`/2`), on top of the
//!   nominal `T k_d ≤ 0.5`.
//!
//! On the Panda at 1 kHz with 20 % model error (`core/tests/control_sliding.rs`): the default gives
//! `ρ₀ ≈ 14.8 rad/s²`, `ε ≈ 1.2e-3 rad` and a steady error of 1.5e-3 rad along a 0.5 Hz sine (computed
//! torque's is 1.6e-2); shrinking `ε` lowers it to 3e-4 rad at `ε/5`, chattering starts between `ε/5`
//! and `ε/10` (`T ρ₀ Q₂₂/ε` between 1.25 and 2.5) with a floor of 2.5e-4 rad, halved at 2 kHz.
//!
//! Reported: `out.sliding = z`, `out.lyapunov = ξᵀQξ`.

use super::computed_torque::{unit_mass_gains, UNIT_MASS_PARAMS};
use super::defaults::{sample_configurations, SAMPLED_BOUND, SAMPLES};
use super::lyapunov::{assemble_blocks, error_dynamics, solve_lyapunov_decoupled};
use super::params::{Constraint, ParamSet, ParamSpec};
use super::{ControlLaw, Ctx, Input, Output, Setup, Space};
use crate::error::{Error, Result};
use crate::model::Model;
use crate::workspace::Workspace;
use crate::{crba, gravity, rnea};
use nalgebra::{DMatrix, DVector, Matrix2};
use serde::{Deserialize, Serialize};

/// The choices of `P` in `H̃ᵀQ + QH̃ = −P`.
pub const P_CHOICES: &[&str] = &["scaled", "identity"];

/// Robust sliding-mode control.
#[derive(Clone, Debug)]
pub struct SlidingMode {
    /// `K_P` (1/s²).
    pub kp: DVector<f64>,
    /// `K_D` (1/s).
    pub kd: DVector<f64>,
    /// `ρ₀` (rad/s²).
    pub rho_0: f64,
    /// `ρ₁` (rad/s² per unit of `‖ξ‖`).
    pub rho_1: f64,
    /// `ρ₂` (rad/s² per unit of `‖ξ‖²`).
    pub rho_2: f64,
    /// Boundary-layer width `ε` (units of `z`: rad with the default `P`).
    pub epsilon: f64,
    /// Per-joint blocks `P_i = diag(p_q, p_v)` of `P` in `[q̃_i, q̃̇_i]` coordinates.
    pub p_blocks: Vec<Matrix2<f64>>,
    /// Per-joint blocks `Q_i` of `Q` in `[q̃_i, q̃̇_i]` coordinates.
    pub q_blocks: Vec<Matrix2<f64>>,
    y: DVector<f64>,
}

/// Sliding mode has no evolving state.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SlidingModeState {}

impl SlidingMode {
    /// `H̃` (`2n × 2n`) of the configured gains.
    pub fn error_dynamics(&self) -> DMatrix<f64> {
        error_dynamics(self.kp.as_slice(), self.kd.as_slice())
    }

    /// `P` (`2n × 2n`, `ξ = [q̃; q̃̇]` layout).
    pub fn p_matrix(&self) -> DMatrix<f64> {
        assemble_blocks(&self.p_blocks)
    }

    /// `Q` (`2n × 2n`, `ξ = [q̃; q̃̇]` layout).
    pub fn q_matrix(&self) -> DMatrix<f64> {
        assemble_blocks(&self.q_blocks)
    }
}

/// `max_q ‖M̂(q)⁻¹ ĝ(q)‖` over the sampled configurations (rad/s²), with `M̂` including the armature.
fn max_gravity_acceleration(model: &Model) -> Result<f64> {
    let mut ws = Workspace::new(model);
    let mut worst = 0.0f64;
    for q in sample_configurations(model, SAMPLES) {
        let mut m = crba(model, &mut ws, &q)?.clone();
        for (i, j) in model.joints().iter().enumerate() {
            m[(i, i)] += j.drive().armature;
        }
        let g = gravity(model, &mut ws, &q)?.clone();
        let acc = m.cholesky().ok_or(Error::NotPositiveDefinite { what: "M(q) + diag(armature)" })?.solve(&g);
        worst = worst.max(acc.norm());
    }
    Ok(worst)
}

impl ControlLaw for SlidingMode {
    type State = SlidingModeState;
    const NAME: &'static str = "sliding-mode";
    const TABLE: &'static str = "sliding_mode";
    const PARAMS: &'static [ParamSpec] = &[
        UNIT_MASS_PARAMS[0],
        UNIT_MASS_PARAMS[1],
        UNIT_MASS_PARAMS[2],
        UNIT_MASS_PARAMS[3],
        ParamSpec::scalar(
            "rho_0",
            "rad/s2",
            Constraint::NonNegative,
            "constant part of the uncertainty bound ρ (default 0.25 max_q ‖M̂⁻¹ĝ‖)",
        ),
        ParamSpec::scalar(
            "rho_1",
            "1/s2",
            Constraint::NonNegative,
            "ρ per unit of ‖ξ‖, ξ = [q̃; q̃̇] (rad/s² per rad; default 0)",
        ),
        ParamSpec::scalar("rho_2", "1/(rad.s2)", Constraint::NonNegative, "ρ per unit of ‖ξ‖² (default 0)"),
        ParamSpec::scalar(
            "epsilon",
            "rad",
            Constraint::Positive,
            "boundary-layer width on ‖z‖ (default 4 T ρ₀ max Q₂₂: T ρ₀ Q₂₂/ε = 0.25)",
        ),
        ParamSpec::choice("P", P_CHOICES, "P of H̃ᵀQ + QH̃ = −P: \"scaled\" = blockdiag(K_P, I) (default), \"identity\""),
    ];
    const SPACE: Space = Space::Joint;
    const SUMMARY: &'static str =
        "τ = M̂(q)(q̈_d + K_D q̃̇ + K_P q̃ + w) + n̂, w = ρ z/max(‖z‖, ε), z = DᵀQξ (Lyapunov ξᵀQξ)";

    fn configure(setup: &Setup, params: &mut ParamSet) -> Result<Self> {
        let (kp, kd) = unit_mass_gains(setup, params)?;
        let n = setup.model.nv();
        let p_v = vec![1.0; n];
        let p_q = match params.choice("P", 0)? {
            0 => kp.as_slice().to_vec(),
            _ => vec![1.0; n],
        };
        let q_blocks = solve_lyapunov_decoupled(kp.as_slice(), kd.as_slice(), &p_q, &p_v)?;
        let p_blocks = (0..n).map(|i| Matrix2::new(p_q[i], 0.0, 0.0, p_v[i])).collect();
        let rho_0 = if params.is_set("rho_0") {
            params.scalar("rho_0", 0.0)?
        } else {
            params.scalar("rho_0", 0.25 * max_gravity_acceleration(setup.model)?)?
        };
        let rho_1 = params.scalar("rho_1", 0.0)?;
        let rho_2 = params.scalar("rho_2", 0.0)?;
        let q22 = q_blocks.iter().map(|b| b[(1, 1)]).fold(0.0, f64::max);
        let eps_default = (2.0 / SAMPLED_BOUND) * setup.period * rho_0 * q22;
        // ρ₀ = 0 (a user's choice) leaves no boundary layer to derive: a small positive width instead
        let epsilon = params.scalar("epsilon", if eps_default > 0.0 { eps_default } else { 1e-6 })?;
        Ok(Self { kp, kd, rho_0, rho_1, rho_2, epsilon, p_blocks, q_blocks, y: DVector::zeros(n) })
    }

    fn activate(&mut self, _ctx: &mut Ctx, _input: &Input, _qd: &DVector<f64>) -> Result<Self::State> {
        Ok(SlidingModeState {})
    }

    /// Real-time: allocation-free.
    fn output(&mut self, ctx: &mut Ctx, _state: &Self::State, input: &Input, out: &mut Output) -> Result<()> {
        let n = self.y.len();
        let (mut e2, mut xi2, mut z2, mut v) = (0.0, 0.0, 0.0, 0.0);
        for i in 0..n {
            let e = input.q_ref[i] - input.q[i];
            let ed = input.qd_ref[i] - out.qd[i];
            let q = &self.q_blocks[i];
            // z = DᵀQξ: the q̃̇ rows of Qξ
            let z = q[(1, 0)] * e + q[(1, 1)] * ed;
            out.sliding[i] = z;
            self.y[i] = input.qdd_ref[i] + self.kd[i] * ed + self.kp[i] * e;
            e2 += e * e;
            xi2 += e * e + ed * ed;
            z2 += z * z;
            v += q[(0, 0)] * e * e + 2.0 * q[(0, 1)] * e * ed + q[(1, 1)] * ed * ed;
        }
        let xi = xi2.sqrt();
        let rho = self.rho_0 + self.rho_1 * xi + self.rho_2 * xi2;
        let gain = rho / z2.sqrt().max(self.epsilon);
        for i in 0..n {
            self.y[i] += gain * out.sliding[i];
        }
        let tau = rnea(ctx.model, ctx.ws, input.q, out.qd.as_slice(), self.y.as_slice())?;
        for i in 0..n {
            out.tau_law[i] = tau[i] + ctx.model.joints()[i].drive().armature * self.y[i];
        }
        out.e_norm = e2.sqrt();
        out.lyapunov = v;
        Ok(())
    }

    fn commit(&mut self, _ctx: &mut Ctx, _state: &mut Self::State, _input: &Input, _out: &Output) -> Result<()> {
        Ok(())
    }
}
