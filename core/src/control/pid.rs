//! PID control in joint space (Siciliano et al., *Robotics*, §8.3.1 and §8.5.2; Åström & Hägglund,
//! *Advanced PID Control*, 2006, ch. 3):
//!
//! `τ = K_P q̃ + K_I ∫q̃ dt + K_D q̃̇ (+ ĝ(q))`, `q̃ = q_d − q`, `q̃̇ = q̇_d − q̇`,
//!
//! per joint, with the integral discretized by Tustin's rule and protected by the anti-windup of
//! [`antiwindup`](super::antiwindup) (`anti_windup`, default back-calculation with `T_t = √(T_i T_d)`,
//! `T_i = K_P/K_I`, `T_d = K_D/K_P`); the saturation is the controller's torque limit (`out.tau` against
//! `out.tau_law`).
//!
//! - `gravity = false`: model-free; at a constant `q_d` the integral converges to the gravity torque
//!   `g(q_d)` (any constant disturbance), so `q → q_d` with gravity unknown. The integral is preloaded at
//!   activation with `ĝ(q)` from the controller's model, so that the first command is the gravity-holding
//!   torque plus the feedback of the initial error (bumpless, as the CAN bridge needs).
//! - `gravity = true` (the default): `ĝ(q)` is added and the integral starts at zero, removing only the
//!   model's error. The default is `true` because the Panda's joints 1 and 3 get `ω ≈ 2.9 rad/s` from
//!   the sampled bound (the `q1 − q3` mode at `q2 ≈ 0`, see [`defaults`](super::defaults)): there the
//!   integral alone cannot follow the gravity torque of joint 3 (0 → 2.8 N·m along the default move)
//!   and the error 1 s after the move is 0.15 rad, not the 1e-2 rad the defaults must reach (on the UR5
//!   the model-free default ends within 1.5e-4 rad). With the gravity model the default integral is a
//!   slow trim (`K_I = K_P ω/27`): the critically damped one adds a tail of 1.06e-2 rad on the Panda's
//!   joints 1 and 3 after the default move, against 7.1e-3 rad with the trim and 5.5e-3 rad with PD +
//!   gravity. (These numbers are for the unscheduled gains, `[common] gain_scheduling = false`. With the
//!   default scheduling, which lets joints 1 and 3 keep `ω ≈ 11 rad/s`, the model-free default ends the
//!   default move within 4.9e-3 rad and the default with the gravity model within 1.4e-3 rad; model-free it
//!   also reaches the default goal on the UR5 (1.5e-4), the iiwa (1.9e-3), the Jaco 2 (4.1e-3) and the UR10
//!   (2.8e-3), but holding the Jaco's candle pose, where the schedule leaves joints 1 and 4 a few percent of
//!   their gains, the model-free integral drifts to 2.4 × the initial offset in 2 s: so the default keeps
//!   the gravity model.)
//!
//! Defaults (PD-type, [`defaults`](super::defaults)): `K_P = M̄ ω²`, `K_D = 2ζω M̄`, and with
//! `ω = √(K_P/M̄)`: `K_I = (4/27) K_P ω` without the gravity model — for `ζ = 1` the largest `K_I` for
//! which `M̄ s³ + K_D s² + K_P s + K_I` keeps real roots (the integral pole meets the slower PD pole:
//! poles `−ω/3` (double) and `−4ω/3`), `T_i = 6.75/ω` — and `K_I = K_P ω/27` (`T_i = 27/ω`, the integral
//! pole near `−ω/27`, the PD poles nearly unchanged) with it. With `[common] gain_scheduling` (the
//! default) `K_P`, `K_I` and `K_D` are multiplied by `s_i(q)` ([`scheduling`](super::scheduling)): the
//! integrand is `s_i K_I q̃_i`, so the integral keeps its value where the schedule changes.

use super::antiwindup::{AntiWindup, Integrator};
use super::params::{Constraint, ParamSet, ParamSpec};
use super::pd_gravity::{pd_gains, PD_PARAMS};
use super::{ControlLaw, Ctx, Input, Output, Setup, Space};
use crate::error::{Error, Result};
use crate::gravity;
use nalgebra::DVector;
use serde::{Deserialize, Serialize};

/// Whether the PID laws add `ĝ` by default (see the module docs for why it is on).
pub(crate) const GRAVITY_DEFAULT: bool = true;

/// Default `K_I = KI_FACTOR · K_P ω` without the gravity model: the critically damped integral for `ζ = 1`.
pub const KI_FACTOR: f64 = 4.0 / 27.0;
/// Default `K_I = KI_FACTOR_TRIM · K_P ω` with the gravity model: a slow trim of the model error.
pub const KI_FACTOR_TRIM: f64 = 1.0 / 27.0;

/// PID with anti-windup.
#[derive(Clone, Debug)]
pub struct Pid {
    /// `K_P` (N·m/rad).
    pub kp: DVector<f64>,
    /// `K_I` (N·m/(rad·s)).
    pub ki: DVector<f64>,
    /// `K_D` (N·m·s/rad).
    pub kd: DVector<f64>,
    /// Tracking time constant of back-calculation `T_t` (s).
    pub tt: DVector<f64>,
    /// Anti-windup scheme.
    pub anti_windup: AntiWindup,
    /// Add `ĝ(q)`.
    pub gravity: bool,
}

/// The integral of each joint.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PidState {
    /// `K_I ∫q̃` per joint (N·m).
    pub integral: Vec<Integrator>,
}

/// The state must belong to a controller of `n` joints (a restored state may not).
fn check_state(state: &PidState, n: usize) -> Result<()> {
    match state.integral.len() {
        len if len == n => Ok(()),
        actual => Err(Error::SizeMismatch { what: "pid state integral", expected: n, actual }),
    }
}

impl ControlLaw for Pid {
    type State = PidState;
    const NAME: &'static str = "pid";
    const TABLE: &'static str = "pid";
    const PARAMS: &'static [ParamSpec] = &[
        PD_PARAMS[0],
        PD_PARAMS[1],
        PD_PARAMS[2],
        PD_PARAMS[3],
        ParamSpec::joint("Ki", "N.m/(rad.s)", Constraint::NonNegative, "integral gain K_I (default K_P ω · 4/27 without gravity, critically damped for ζ = 1; K_P ω/27 with gravity; ω = √(K_P/M̄))"),
        ParamSpec::switch("gravity", "add ĝ(q) (default true); false: model-free, the integral (preloaded with ĝ(q) at activation) removes the gravity error"),
        ParamSpec::choice("anti_windup", AntiWindup::NAMES, "anti-windup of the integral under the torque limit (default back-calculation)"),
        ParamSpec::joint("Tt", "s", Constraint::Positive, "tracking time constant of back-calculation (default √(T_i T_d) = √(K_D/K_I), at least the period)"),
    ];
    const SPACE: Space = Space::Joint;
    const SUMMARY: &'static str = "τ = K_P q̃ + K_I ∫q̃ + K_D q̃̇ (+ ĝ(q)), Tustin integral with anti-windup";

    fn configure(setup: &Setup, params: &mut ParamSet) -> Result<Self> {
        let (kp, kd, mbar) = pd_gains(setup, params)?;
        let n = setup.model.nv();
        let gravity = params.flag("gravity", GRAVITY_DEFAULT)?;
        let factor = if gravity { KI_FACTOR_TRIM } else { KI_FACTOR };
        let ki = params.joint("Ki", || (0..n).map(|i| factor * kp[i] * (kp[i] / mbar[i]).sqrt()).collect())?;
        let anti_windup = AntiWindup::from_index(params.choice("anti_windup", 0)?);
        let period = setup.period;
        let tt = params.joint("Tt", || {
            (0..n).map(|i| if ki[i] > 0.0 { (kd[i] / ki[i]).sqrt().max(period) } else { 1.0 }).collect()
        })?;
        if let Some(i) = (0..n).find(|&i| tt[i] < period) {
            return Err(Error::InvalidParameter {
                name: format!("pid.Tt[{}]", i + 1),
                value: tt[i],
                reason: format!("must be ≥ the period {period} s"),
            });
        }
        Ok(Self { kp, ki, kd, tt, anti_windup, gravity })
    }

    fn activate(&mut self, ctx: &mut Ctx, input: &Input, _qd: &DVector<f64>) -> Result<Self::State> {
        let integral = if self.gravity {
            vec![Integrator::default(); self.kp.len()]
        } else {
            gravity(ctx.model, ctx.ws, input.q)?.iter().map(|g| Integrator::new(*g)).collect()
        };
        Ok(PidState { integral })
    }

    /// Real-time: allocation-free.
    fn output(&mut self, ctx: &mut Ctx, state: &Self::State, input: &Input, out: &mut Output) -> Result<()> {
        let n = self.kp.len();
        check_state(state, n)?;
        if self.gravity {
            out.tau_law.copy_from(gravity(ctx.model, ctx.ws, input.q)?);
        } else {
            out.tau_law.fill(0.0);
        }
        let mut e2 = 0.0;
        for i in 0..n {
            let e = input.q_ref[i] - input.q[i];
            let ed = input.qd_ref[i] - out.qd[i];
            // [common] gain_scheduling: K_P, K_I, K_D scaled by s_i(q)
            let s = ctx.schedule.map_or(1.0, |s| s[i]);
            out.tau_law[i] +=
                s * (self.kp[i] * e + self.kd[i] * ed) + state.integral[i].output(s * self.ki[i] * e, ctx.period);
            e2 += e * e;
        }
        out.e_norm = e2.sqrt();
        Ok(())
    }

    /// Real-time: allocation-free.
    fn commit(&mut self, ctx: &mut Ctx, state: &mut Self::State, input: &Input, out: &Output) -> Result<()> {
        check_state(state, self.kp.len())?;
        for (i, integral) in state.integral.iter_mut().enumerate() {
            let e = input.q_ref[i] - input.q[i];
            let excess = out.tau[i] - out.tau_law[i];
            let s = ctx.schedule.map_or(1.0, |s| s[i]);
            integral.advance(s * self.ki[i] * e, ctx.period, excess, self.anti_windup, self.tt[i]);
        }
        Ok(())
    }
}
