//! Computed torque (inverse dynamics control; Siciliano et al., *Robotics*, §8.5.3, eqs. 8.57–8.59):
//!
//! `τ = M̂(q) y + n̂(q, q̇)`, `y = q̈_d + K_D q̃̇ + K_P q̃`, `q̃ = q_d − q`,
//!
//! evaluated as one RNEA call, `τ = rneâ(q, q̇, y) + diag(armature) y` (not CRBA and a matrix product).
//! With the exact model the closed loop is `q̃̈ + K_D q̃̇ + K_P q̃ = 0` per joint (decoupled, linear);
//! `V = ½ q̃̇ᵀ q̃̇ + ½ q̃ᵀ K_P q̃` has `V̇ = −q̃̇ᵀ K_D q̃̇`. With model error the residual
//! `M̂⁻¹((M̂ − M) q̈ + n̂ − n)` drives the error, which stays bounded, not zero.
//!
//! Defaults (unit-mass error dynamics, [`defaults`](super::defaults)): `K_P = ω²`, `K_D = 2ζω`.

use super::defaults::{unit_mass_omega, OMEGA_MAX, ZETA};
use super::params::{Constraint, ParamSet, ParamSpec};
use super::{ControlLaw, Ctx, Input, Output, Setup, Space};
use crate::error::Result;
use crate::rnea;
use nalgebra::DVector;
use serde::{Deserialize, Serialize};

/// Computed torque.
#[derive(Clone, Debug)]
pub struct ComputedTorque {
    /// `K_P` (1/s²).
    pub kp: DVector<f64>,
    /// `K_D` (1/s).
    pub kd: DVector<f64>,
    y: DVector<f64>,
}

/// Computed torque has no evolving state.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ComputedTorqueState {}

/// Parameters shared by the unit-mass laws.
pub(crate) const UNIT_MASS_PARAMS: [ParamSpec; 4] = [
    ParamSpec::joint(
        "omega_n",
        "rad/s",
        Constraint::Positive,
        "natural frequency of the error dynamics (default: from the sample time, ≤ 25 rad/s)",
    ),
    ParamSpec::joint("zeta", "1", Constraint::Positive, "damping ratio (default 1)"),
    ParamSpec::joint("Kp", "1/s2", Constraint::Positive, "position gain K_P (default ω²)"),
    ParamSpec::joint("Kd", "1/s", Constraint::Positive, "velocity gain K_D (default 2 ζ ω)"),
];

/// Resolves `omega_n`, `zeta`, `Kp`, `Kd` of a unit-mass law: `(kp, kd)`.
pub(crate) fn unit_mass_gains(setup: &Setup, p: &mut ParamSet) -> Result<(DVector<f64>, DVector<f64>)> {
    let n = setup.model.nv();
    let zeta = p.joint("zeta", || vec![ZETA; n])?;
    let omega = p.joint("omega_n", || unit_mass_omega(setup.period, zeta.as_slice(), OMEGA_MAX))?;
    let kp = p.joint("Kp", || omega.iter().map(|w| w * w).collect())?;
    let kd = p.joint("Kd", || (0..n).map(|i| 2.0 * zeta[i] * omega[i]).collect())?;
    Ok((kp, kd))
}

impl ControlLaw for ComputedTorque {
    type State = ComputedTorqueState;
    const NAME: &'static str = "computed-torque";
    const TABLE: &'static str = "computed_torque";
    const PARAMS: &'static [ParamSpec] = &UNIT_MASS_PARAMS;
    const SPACE: Space = Space::Joint;
    const SUMMARY: &'static str = "τ = M̂(q)(q̈_d + K_D q̃̇ + K_P q̃) + n̂(q, q̇), one RNEA call";

    fn configure(setup: &Setup, params: &mut ParamSet) -> Result<Self> {
        let (kp, kd) = unit_mass_gains(setup, params)?;
        Ok(Self { kp, kd, y: DVector::zeros(setup.model.nv()) })
    }

    fn activate(&mut self, _ctx: &mut Ctx, _input: &Input, _qd: &DVector<f64>) -> Result<Self::State> {
        Ok(ComputedTorqueState {})
    }

    /// Real-time: allocation-free.
    fn output(&mut self, ctx: &mut Ctx, _state: &Self::State, input: &Input, out: &mut Output) -> Result<()> {
        let n = self.y.len();
        let (mut e2, mut v) = (0.0, 0.0);
        for i in 0..n {
            let e = input.q_ref[i] - input.q[i];
            let ed = input.qd_ref[i] - out.qd[i];
            self.y[i] = input.qdd_ref[i] + self.kd[i] * ed + self.kp[i] * e;
            e2 += e * e;
            v += 0.5 * (ed * ed + self.kp[i] * e * e);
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
