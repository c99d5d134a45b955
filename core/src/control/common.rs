//! The layer around every law (the `[common]` table of the gains file; FMU parameters `common.<key>`):
//!
//! `q̂̇ = E(q, state)` → law → `τ_law = τ_law' + τ_f(v)` → `τ = sat_τ(τ_law + τ_stop(q, q̂̇) + Δτ_a)`.
//!
//! 1. **Velocity estimation** ([`estimator`](super::estimator)): the estimate `q̂̇` replaces the measured
//!    `q̇` for the law (`out.qd`), for the friction feedforward and for the soft limits.
//! 2. **Gain scheduling** ([`scheduling`](super::scheduling), on by default for the laws that apply it):
//!    `s_i(q) = min(1, c m_i(q)/M̄_ii)` with `m_i = 1/(M⁻¹)_ii` the apparent inertia, handed to the law
//!    as [`Ctx::schedule`](super::Ctx) (PD-type laws multiply `K_P`, `K_D` by it).
//! 3. The law writes `τ_law'`.
//! 4. **Friction feedforward** (`friction_compensation`, on by default except for `adaptive` and
//!    `pid-cascade`): `τ_f(v)` of the controller's model (`joints[i].friction`: viscous, Coulomb, Stribeck; Olsson et al., "Friction models and
//!    friction compensation", Eur. J. Control 4, 1998) evaluated at `v = q̇_d` (`friction_velocity =
//!    "reference"`, the default: a smooth signal, no chattering around `q̇ = 0` from noise on `q̂̇`) or at
//!    `v = q̂̇` (`"measured"`). It is a feedforward belonging to the command, so it is included in
//!    `out.tau_law` (and reported alone in `out.tau_friction`): `out.tau − out.tau_law` stays what the
//!    limits changed.
//! 5. **Limits** ([`limits`](super::limits)): soft stops `τ_stop`, then the velocity and acceleration
//!    limits as a bound on the command's model acceleration, `Δτ_a` (both in `out.tau_soft`), then the
//!    torque limit; `out.saturated[i]` says the torque limit clipped joint `i`.
//!
//! Only the estimator has state ([`CommonState`], inside [`ControllerState`](super::ControllerState)).
//!
//! | key | default |
//! |---|---|
//! | `velocity_estimator` | `"measured"` (`"differentiator"`, `"observer"`) |
//! | `velocity_cutoff_hz` | `rate / 20` (a tenth of the Nyquist frequency) for order 1, `rate / 5` for order 2 |
//! | `differentiator_order` | 1 (2: Butterworth) |
//! | `observer_bandwidth` | `2π · rate / 20` rad/s |
//! | `friction_compensation` | `true`, except for `adaptive` and `pid-cascade` ([`friction_compensation_default`]) |
//! | `friction_velocity` | `"reference"` (`"measured"`) |
//! | `torque_limit` | URDF effort (none if absent) |
//! | `velocity_limit` | none (the URDF velocity limits are a good value; costs one `M(q)` per tick) |
//! | `velocity_limit_time` | `τ_v = 10 T` |
//! | `acceleration_limit` | none |
//! | `soft_stop_margin` | 5 % of the range (0 disables; continuous joints have none) |
//! | `soft_stop_stiffness` | `16 M̄_ii ω_s²` (damping ratio ¼ at `M̄`), within `T² λ_max(M⁻¹K_s) ≤ ¼` |
//! | `soft_stop_damping` | `2 ω_s M̄_ii` |
//! | `gain_scheduling` | `true` for the PD-type joint-space laws, which apply it (`pd-gravity`, `pid`, `pid-cascade`, `partial-computed-torque`, `feedforward-computed-torque`); `false` for the others, which ignore it ([`gain_scheduling_default`]) |
//!
//! "None" is stored as [`NO_LIMIT`](super::limits::NO_LIMIT) (`f64::MAX`); a velocity or acceleration
//! limit of [`UNLIMITED`](super::limits::UNLIMITED) = 1e300 or more is none too (write `1e300` in a gains
//! file); `ω_s` is [`limit_omega`](super::limits::limit_omega).

use super::defaults::joint_inertia;
use super::estimator::{EstimatorState, VelocityEstimator, ESTIMATOR_NAMES};
use super::limits::Limits;
use super::params::{Constraint, ParamSet, ParamSpec};
use super::scheduling::{checked_mean_inertia, inertia_schedule, schedule_ratio, ScheduleScratch};
use super::{Input, LawKind, Output};
use crate::error::Result;
use crate::model::Model;
use crate::workspace::Workspace;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// Gains-file table and FMU prefix of the common layer.
pub const COMMON_TABLE: &str = "common";

/// Names of `friction_velocity`.
pub const FRICTION_VELOCITY_NAMES: &[&str] = &["reference", "measured"];

/// The declared parameters of the `[common]` table.
pub const COMMON_PARAMS: &[ParamSpec] = &[
    ParamSpec::choice("velocity_estimator", ESTIMATOR_NAMES, "velocity the laws use: \"measured\" q̇ (default), \"differentiator\" (low-passed backward difference of q) or \"observer\" (Luenberger observer on the model)"),
    ParamSpec::scalar("velocity_cutoff_hz", "Hz", Constraint::Positive, "differentiator cutoff, below rate/2 (default rate/20 for order 1, rate/5 for order 2)"),
    ParamSpec::integer("differentiator_order", Constraint::Range(1.0, 2.0), "differentiator low-pass order: 1 (default) or 2 (Butterworth)"),
    ParamSpec::scalar("observer_bandwidth", "rad/s", Constraint::Positive, "observer error-dynamics double pole ω_o (default 2π rate/20)"),
    ParamSpec::switch("friction_compensation", "add the model's friction τ_f(v) to the command (default true; false for adaptive, which estimates the friction itself, and pid-cascade, whose torque feedforward has the viscous friction)"),
    ParamSpec::choice("friction_velocity", FRICTION_VELOCITY_NAMES, "v of the friction feedforward: \"reference\" q̇_d (default) or \"measured\" (the velocity the law uses)"),
    ParamSpec::joint("torque_limit", "N.m", Constraint::Positive, "|τ| limit (default the URDF effort limit)"),
    ParamSpec::joint("velocity_limit", "rad/s", Constraint::Positive, "|q̇| limit, enforced through the command's model acceleration (default none; e.g. the URDF velocity limits)"),
    ParamSpec::scalar("velocity_limit_time", "s", Constraint::Positive, "time constant τ_v of the approach to the velocity limit (default 10 T)"),
    ParamSpec::joint("acceleration_limit", "rad/s2", Constraint::Positive, "|q̈| of the command in the model (default none)"),
    ParamSpec::joint("soft_stop_margin", "rad", Constraint::NonNegative, "soft stops act within this distance of a position limit (default 5 % of the range; 0 disables)"),
    ParamSpec::joint("soft_stop_stiffness", "N.m/rad", Constraint::NonNegative, "soft stop spring K_s (default 16 M̄ ω_s², within T² λ_max(M⁻¹K_s) ≤ 1/4)"),
    ParamSpec::joint("soft_stop_damping", "N.m.s/rad", Constraint::NonNegative, "soft stop damper D_s (default 2 ω_s M̄)"),
    ParamSpec::switch("gain_scheduling", "scale PD-type laws' feedback gains by min(1, c m_i(q)/M̄_ii), m_i = 1/(M⁻¹)_ii the apparent inertia, c = 0.5/(2 T ω_max) (default true for the PD-type joint-space laws, which apply it)"),
];

/// Whether `friction_compensation` is on by default for `law`: a model-based command compensates the
/// friction its model has, except where the law already accounts for it: [`adaptive`](super::adaptive)
/// estimates viscous and Coulomb friction through its regressor (`friction_columns`, on when the model
/// has friction; a feedforward of the model's friction on top would leave the estimate to learn the
/// model's error instead), and [`pid-cascade`](super::pid_cascade) has the viscous friction in its own
/// decentralized torque feedforward `F_m q̇_md` (the common layer's would count it twice: on the KUKA
/// iiwa, viscous 0.5 N·m·s/rad per joint, its default move then ends 1.6e-2 rad from the goal instead of
/// 8.4e-4; adaptive's ends 1.8e-3 instead of 6.3e-6).
pub fn friction_compensation_default(law: LawKind) -> bool {
    !matches!(law, LawKind::Adaptive | LawKind::PidCascade)
}

/// Whether `gain_scheduling` is on by default for `law`: for the PD-type joint-space laws, which multiply
/// their feedback gains by [`Ctx::schedule`](super::Ctx) and size their default `ω` for the scheduled
/// loop. Their constant gains must otherwise be low enough for the configurations where aligned axes
/// leave a mode with almost no inertia (see [`scheduling`](super::scheduling)): on the Kinova Jaco
/// (`M_11` from 0.003 to 1.1 kg·m²) that left joint 1 at `ω = 0.5 rad/s`, and PD + gravity ended the
/// default move 6.7e-2 rad from the goal (1e-2 required), feedforward computed torque and the cascade
/// diverged. The other laws ignore the factors, so computing them would only cost time.
pub fn gain_scheduling_default(law: LawKind) -> bool {
    matches!(
        law,
        LawKind::PdGravity
            | LawKind::Pid
            | LawKind::PidCascade
            | LawKind::PartialComputedTorque
            | LawKind::FeedforwardComputedTorque
    )
}

/// At which velocity the friction feedforward is evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrictionVelocity {
    /// `q̇_d`.
    Reference,
    /// The velocity the law uses (measured or estimated).
    Measured,
}

/// The common layer's evolving state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CommonState {
    /// The velocity estimator's state.
    pub estimator: EstimatorState,
}

/// The configured common layer with its scratch.
#[derive(Clone, Debug)]
pub struct Common {
    /// The velocity estimator.
    pub estimator: VelocityEstimator,
    /// Friction feedforward, when on.
    pub friction: Option<FrictionVelocity>,
    /// Torque, velocity, acceleration limits and soft stops.
    pub limits: Limits,
    /// Whether [`Ctx::schedule`](super::Ctx) is computed.
    pub gain_scheduling: bool,
    /// `M̄` (kg·m² / kg).
    pub mbar: Vec<f64>,
    /// Control period `T` (s).
    pub period: f64,
    m_q: DMatrix<f64>,
    schedule: DVector<f64>,
    schedule_scratch: ScheduleScratch,
}

impl Common {
    /// Resolves the `[common]` parameters for `model` at the period `period` (s). May allocate.
    pub fn configure(model: &Model, period: f64, law: LawKind, p: &mut ParamSet) -> Result<Self> {
        let n = model.nv();
        let rate = 1.0 / period;
        let mbar = checked_mean_inertia(model)?;
        let kind = p.choice("velocity_estimator", 0)?;
        let order = p.scalar("differentiator_order", 1.0)? as usize;
        // a second-order filter in a velocity loop needs more bandwidth (see estimator.rs)
        let cutoff = p.scalar("velocity_cutoff_hz", if order == 2 { rate / 5.0 } else { rate / 20.0 })?;
        let bandwidth = p.scalar("observer_bandwidth", 2.0 * std::f64::consts::PI * rate / 20.0)?;
        let estimator = match ESTIMATOR_NAMES[kind] {
            "differentiator" => VelocityEstimator::differentiator(n, order, cutoff, period)?,
            "observer" => VelocityEstimator::observer(n, bandwidth, period)?,
            _ => VelocityEstimator::Measured,
        };
        let compensate = p.flag("friction_compensation", friction_compensation_default(law))?;
        let fv = if p.choice("friction_velocity", 0)? == 0 {
            FrictionVelocity::Reference
        } else {
            FrictionVelocity::Measured
        };
        let limits = Limits::configure(model, period, &mbar, p)?;
        let gain_scheduling = p.flag("gain_scheduling", gain_scheduling_default(law))?;
        Ok(Self {
            estimator,
            friction: compensate.then_some(fv),
            limits,
            gain_scheduling,
            mbar,
            period,
            m_q: DMatrix::zeros(n, n),
            schedule: DVector::from_element(n, 1.0),
            schedule_scratch: ScheduleScratch::new(n),
        })
    }

    /// The state at activation from the measured `q` and `q̇` (bumpless). May allocate.
    pub fn activate(&self, model: &Model, ws: &mut Workspace, input: &Input) -> Result<CommonState> {
        Ok(CommonState { estimator: self.estimator.activate(model, ws, input.q, input.qd)? })
    }

    /// Checks that a restored state fits this configuration (`n` joints).
    pub fn check_state(&self, state: &CommonState, n: usize) -> Result<()> {
        self.estimator.check_state(&state.estimator, n)
    }

    /// Before the law: the velocity the law uses into `out.qd`, and `s(q)` when scheduling. Changes no
    /// state.
    ///
    /// Real-time: allocation-free.
    pub fn before_law(
        &mut self,
        model: &Model,
        ws: &mut Workspace,
        state: &CommonState,
        input: &Input,
        out: &mut Output,
    ) -> Result<()> {
        self.estimator.output(model, ws, &state.estimator, input.q, input.qd, &mut out.qd)?;
        if self.gain_scheduling {
            joint_inertia(model, ws, input.q, &mut self.m_q)?;
            inertia_schedule(
                &self.m_q,
                &self.mbar,
                schedule_ratio(self.period),
                &mut self.schedule_scratch,
                &mut self.schedule,
            )?;
        }
        Ok(())
    }

    /// `s(q)` of this tick for [`Ctx::schedule`](super::Ctx), when gain scheduling is on.
    pub fn schedule(&self) -> Option<&DVector<f64>> {
        self.gain_scheduling.then_some(&self.schedule)
    }

    /// After the law: friction feedforward into `out.tau_law` (and `out.tau_friction`), soft stops and the
    /// velocity and acceleration limits into `out.tau_soft`, the torque limit into `out.tau` and the
    /// saturation flags. Changes no state.
    ///
    /// Real-time: allocation-free.
    pub fn after_law(&mut self, model: &Model, ws: &mut Workspace, input: &Input, out: &mut Output) -> Result<()> {
        match self.friction {
            Some(fv) => {
                for (i, j) in model.joints().iter().enumerate() {
                    let v = if fv == FrictionVelocity::Reference { input.qd_ref[i] } else { out.qd[i] };
                    out.tau_friction[i] = j.friction().torque(v);
                    out.tau_law[i] += out.tau_friction[i];
                }
            }
            None => out.tau_friction.fill(0.0),
        }
        out.tau_soft.fill(0.0);
        self.limits.add_soft_stops(input.q, out.qd.as_slice(), &mut out.tau_soft);
        // the model acceleration of the command so far: law, friction feedforward and soft stops
        for i in 0..out.tau.len() {
            out.tau[i] = out.tau_law[i] + out.tau_soft[i];
        }
        let m_ready = self.gain_scheduling;
        self.limits.add_acceleration_correction(
            model,
            ws,
            &mut self.m_q,
            m_ready,
            input.q,
            out.qd.as_slice(),
            out.tau.as_slice(),
            &mut out.tau_soft,
        )?;
        self.limits.clip(out);
        Ok(())
    }

    /// Advances the estimator by one tick with the output just computed for `input`.
    ///
    /// Real-time: allocation-free.
    pub fn commit(&self, state: &mut CommonState, input: &Input, out: &Output) -> Result<()> {
        self.estimator.commit(&mut state.estimator, input.q, out.tau.as_slice())
    }
}
