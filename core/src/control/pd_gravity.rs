//! PD control with gravity compensation (Siciliano et al., *Robotics*, §8.5.2; Takegaki & Arimoto 1981):
//!
//! `τ = ĝ(q) + K_P q̃ − K_D q̇`, `q̃ = q_d − q`,
//!
//! or, with `velocity_reference = true` (the default), `τ = ĝ(q) + K_P q̃ + K_D (q̇_d − q̇)`: the same law
//! for a constant `q_d` (where the theory below holds), and without the lag `2ζ/ω · q̇_d` that the
//! regulation form has along a moving reference (on the Panda the coupling bound leaves joints 1 and 3
//! at `ω ≈ 3 rad/s` without gain scheduling, 11 with it: a lag of 0.3 rad, resp. 0.09, on the default
//! quintic).
//!
//! with `ĝ` from the controller's model. For a constant `q_d` and exact gravity, `V = ½ q̇ᵀ M(q) q̇ +
//! ½ q̃ᵀ K_P q̃` has `V̇ = −q̇ᵀ K_D q̇ ≤ 0` and LaSalle gives `q → q_d` (reported as the Lyapunov value,
//! with `M` including the armature). With `ĝ ≠ g` the equilibrium satisfies `K_P q̃ = g(q) − ĝ(q)`, unique
//! when `K_P` exceeds the gravity gradient bound `‖∂(g − ĝ)/∂q‖`.
//!
//! Defaults (PD-type, [`defaults`](super::defaults)): `K_P = M̄ ω²`, `K_D = 2ζω M̄`. With `[common]
//! gain_scheduling` (the default) both are multiplied by `s_i(q) = min(1, c m_i(q)/M̄_ii)`
//! ([`scheduling`](super::scheduling)), lowering them where the joint's apparent inertia `m_i` is too
//! small for them at the sample time, and `ω` is checked on that scheduled loop; the Lyapunov value then
//! uses `s(q) K_P` (for a constant `q_d` and a `q`-dependent `K_D(q) > 0` the argument above still gives
//! `V̇ = −q̇ᵀ K_D(q) q̇ ≤ 0` with a constant `K_P`; with `K_P(q)` it is the frozen-configuration value).

use super::defaults::{joint_inertia, mean_inertia_diagonal, pd_omega_with, OMEGA_MAX, ZETA};
use super::params::{Constraint, ParamSet, ParamSpec};
use super::{quadratic_form, ControlLaw, Ctx, Input, Output, Setup, Space};
use crate::error::Result;
use crate::gravity;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// PD + gravity compensation.
#[derive(Clone, Debug)]
pub struct PdGravity {
    /// `K_P` (N·m/rad).
    pub kp: DVector<f64>,
    /// `K_D` (N·m·s/rad).
    pub kd: DVector<f64>,
    /// Damp `q̇_d − q̇` instead of `q̇`.
    pub velocity_reference: bool,
    m: DMatrix<f64>,
}

/// PD + gravity has no evolving state.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PdGravityState {}

/// Parameters shared by the PD-type laws.
pub(crate) const PD_PARAMS: [ParamSpec; 4] = [
    ParamSpec::joint(
        "omega_n",
        "rad/s",
        Constraint::Positive,
        "natural frequency from which K_P, K_D derive (default: from the sample time, ≤ 25 rad/s)",
    ),
    ParamSpec::joint("zeta", "1", Constraint::Positive, "damping ratio (default 1)"),
    ParamSpec::joint("Kp", "N.m/rad", Constraint::Positive, "position gain K_P (default M̄ ω²)"),
    ParamSpec::joint("Kd", "N.m.s/rad", Constraint::Positive, "damping gain K_D (default 2 ζ ω M̄)"),
];

/// Resolves `omega_n`, `zeta`, `Kp`, `Kd` of a PD-type law: `(kp, kd, mbar)`; the default `ω` is checked
/// against the scheduled loop when `setup.gain_scheduling` (the law must then apply `ctx.schedule`).
pub(crate) fn pd_gains(setup: &Setup, p: &mut ParamSet) -> Result<(DVector<f64>, DVector<f64>, Vec<f64>)> {
    let n = setup.model.nv();
    let mbar = mean_inertia_diagonal(setup.model)?;
    let zeta = p.joint("zeta", || vec![ZETA; n])?;
    let omega = if p.is_set("omega_n") {
        p.joint("omega_n", Vec::new)?
    } else {
        let w = pd_omega_with(setup.model, setup.period, zeta.as_slice(), &mbar, OMEGA_MAX, setup.gain_scheduling)?;
        p.joint("omega_n", move || w)?
    };
    let kp = p.joint("Kp", || (0..n).map(|i| mbar[i] * omega[i] * omega[i]).collect())?;
    let kd = p.joint("Kd", || (0..n).map(|i| 2.0 * zeta[i] * omega[i] * mbar[i]).collect())?;
    Ok((kp, kd, mbar))
}

impl ControlLaw for PdGravity {
    type State = PdGravityState;
    const NAME: &'static str = "pd-gravity";
    const TABLE: &'static str = "pd_gravity";
    const PARAMS: &'static [ParamSpec] = &[
        PD_PARAMS[0],
        PD_PARAMS[1],
        PD_PARAMS[2],
        PD_PARAMS[3],
        ParamSpec::switch("velocity_reference", "damp q̇_d − q̇ instead of q̇ (default true; equal for a constant q_d)"),
    ];
    const SPACE: Space = Space::Joint;
    const SUMMARY: &'static str = "τ = ĝ(q) + K_P q̃ − K_D q̇ (regulation; Lyapunov ½q̇ᵀMq̇ + ½q̃ᵀK_Pq̃)";

    fn configure(setup: &Setup, params: &mut ParamSet) -> Result<Self> {
        let (kp, kd, _) = pd_gains(setup, params)?;
        let velocity_reference = params.flag("velocity_reference", true)?;
        let n = setup.model.nv();
        Ok(Self { kp, kd, velocity_reference, m: DMatrix::zeros(n, n) })
    }

    fn activate(&mut self, _ctx: &mut Ctx, _input: &Input, _qd: &DVector<f64>) -> Result<Self::State> {
        Ok(PdGravityState {})
    }

    /// Real-time: allocation-free.
    fn output(&mut self, ctx: &mut Ctx, _state: &Self::State, input: &Input, out: &mut Output) -> Result<()> {
        let g = gravity(ctx.model, ctx.ws, input.q)?;
        let (mut e2, mut vp) = (0.0, 0.0);
        for i in 0..g.len() {
            let e = input.q_ref[i] - input.q[i];
            let qd_d = if self.velocity_reference { input.qd_ref[i] } else { 0.0 };
            // [common] gain_scheduling: K_P, K_D scaled by s_i(q) = M_ii(q)/M̄_ii
            let s = ctx.schedule.map_or(1.0, |s| s[i]);
            out.tau_law[i] = g[i] + s * (self.kp[i] * e + self.kd[i] * (qd_d - out.qd[i]));
            e2 += e * e;
            vp += 0.5 * s * self.kp[i] * e * e;
        }
        out.e_norm = e2.sqrt();
        joint_inertia(ctx.model, ctx.ws, input.q, &mut self.m)?;
        out.lyapunov = vp + 0.5 * quadratic_form(&self.m, &out.qd);
        Ok(())
    }

    fn commit(&mut self, _ctx: &mut Ctx, _state: &mut Self::State, _input: &Input, _out: &Output) -> Result<()> {
        Ok(())
    }
}
