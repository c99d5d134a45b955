//! Partial computed torque: inverse dynamics control with the constant diagonal inertia of the
//! decentralized model and the gravity term only (Siciliano et al., *Robotics*, §8.5, inverse dynamics control with
//! `M̂ = M̄`, `n̂ = ĝ`; `M̄` is the average inertia of §8.3's decentralized model):
//!
//! `τ = M̄ y + ĝ(q)`, `y = q̈_d + K_D' q̃̇ + K_P' q̃`, `q̃ = q_d − q`,
//!
//! with `M̄ = diag(M̄_ii)` the diagonal of `M(q) + diag(armature)` averaged over sampled configurations
//! ([`mean_inertia_diagonal`](super::defaults::mean_inertia_diagonal)). Written with joint-torque gains
//! `K_P = M̄ K_P'`, `K_D = M̄ K_D'`: `τ = M̄ q̈_d + K_P q̃ + K_D q̃̇ + ĝ(q)`. The neglected part
//! `(M(q) − M̄) q̈ + C(q, q̇) q̇` acts as a disturbance on the PD loop; for a constant `q_d` the law is PD +
//! gravity (with `K_D` acting on `q̇_d − q̇ = −q̇`), whose Lyapunov function
//! `V = ½ q̃̇ᵀ (M(q) + diag(armature)) q̃̇ + ½ q̃ᵀ K_P q̃` is reported (a Lyapunov function for regulation
//! only).
//!
//! Defaults (PD-type, [`defaults`](super::defaults)): `K_P = M̄ ω²`, `K_D = 2ζω M̄`, i.e. the `y`-gains
//! `ω²`, `2ζω`; `ω` from [`pd_omega_with`](super::defaults::pd_omega_with), so that the sampled bound
//! `max_q T·λ_max(M(q)⁻¹ K_D) ≤ 0.5` holds. With `[common] gain_scheduling` (the default) the feedback
//! gains are multiplied by `s_i(q)` ([`scheduling`](super::scheduling)) and the bound is checked for
//! `K_D s(q)`: `τ = M̄ q̈_d + s(q)(K_P q̃ + K_D q̃̇) + ĝ(q)` (the feedforward `M̄ q̈_d` is not feedback and
//! keeps `M̄`).

use super::defaults::joint_inertia;
use super::params::{ParamSet, ParamSpec};
use super::pd_gravity::{pd_gains, PD_PARAMS};
use super::{quadratic_form, ControlLaw, Ctx, Input, Output, Setup, Space};
use crate::error::Result;
use crate::gravity;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// Partial computed torque.
#[derive(Clone, Debug)]
pub struct PartialComputedTorque {
    /// `K_P = M̄ K_P'` (N·m/rad).
    pub kp: DVector<f64>,
    /// `K_D = M̄ K_D'` (N·m·s/rad).
    pub kd: DVector<f64>,
    /// `M̄_ii` (kg·m²).
    pub mbar: DVector<f64>,
    m: DMatrix<f64>,
    ed: DVector<f64>,
}

/// Partial computed torque has no evolving state.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PartialComputedTorqueState {}

impl ControlLaw for PartialComputedTorque {
    type State = PartialComputedTorqueState;
    const NAME: &'static str = "partial-computed-torque";
    const TABLE: &'static str = "partial_computed_torque";
    const PARAMS: &'static [ParamSpec] = &PD_PARAMS;
    const SPACE: Space = Space::Joint;
    const SUMMARY: &'static str = "τ = M̄(q̈_d + K_D' q̃̇ + K_P' q̃) + ĝ(q), M̄ the average diagonal inertia";

    fn configure(setup: &Setup, params: &mut ParamSet) -> Result<Self> {
        let (kp, kd, mbar) = pd_gains(setup, params)?;
        let n = setup.model.nv();
        Ok(Self { kp, kd, mbar: DVector::from_vec(mbar), m: DMatrix::zeros(n, n), ed: DVector::zeros(n) })
    }

    fn activate(&mut self, _ctx: &mut Ctx, _input: &Input, _qd: &DVector<f64>) -> Result<Self::State> {
        Ok(PartialComputedTorqueState {})
    }

    /// Real-time: allocation-free.
    fn output(&mut self, ctx: &mut Ctx, _state: &Self::State, input: &Input, out: &mut Output) -> Result<()> {
        let g = gravity(ctx.model, ctx.ws, input.q)?;
        let (mut e2, mut vp) = (0.0, 0.0);
        for i in 0..g.len() {
            let e = input.q_ref[i] - input.q[i];
            self.ed[i] = input.qd_ref[i] - out.qd[i];
            // [common] gain_scheduling: K_P, K_D scaled by s_i(q)
            let s = ctx.schedule.map_or(1.0, |s| s[i]);
            out.tau_law[i] = self.mbar[i] * input.qdd_ref[i] + s * (self.kp[i] * e + self.kd[i] * self.ed[i]) + g[i];
            e2 += e * e;
            vp += 0.5 * s * self.kp[i] * e * e;
        }
        out.e_norm = e2.sqrt();
        joint_inertia(ctx.model, ctx.ws, input.q, &mut self.m)?;
        out.lyapunov = vp + 0.5 * quadratic_form(&self.m, &self.ed);
        Ok(())
    }

    fn commit(&mut self, _ctx: &mut Ctx, _state: &mut Self::State, _input: &Input, _out: &Output) -> Result<()> {
        Ok(())
    }
}
