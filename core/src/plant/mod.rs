//! A simulated arm to test controllers against: fixed-step integration of
//! `(M(q) + diag(armature)) q̈ + C(q, q̇) q̇ + g(q) + τ_f(q̇) = sat(τ)` (see
//! [`forward_dynamics`](crate::forward_dynamics)).
//!
//! The commanded torque is held constant over one control period `dt` (sample-and-hold, as a drive does
//! between two SYNCs) and the plant takes `substeps` integration steps of `h = dt / substeps` with
//! classical RK4 or semi-implicit (symplectic) Euler. Torques saturate at each joint's effort limit.
//! Measurements are quantized to encoder counts and may carry Gaussian noise. An unknown payload can be
//! attached to the tip body (the controller's model does not know it). Time is `t = n_steps · h`, never
//! accumulated. The state (including the noise generator) serializes with serde.
//!
//! **Friction** (URDF `<dynamics damping friction>`, the robot file's viscous/Coulomb/Stribeck data) is
//! not integrated as the smooth right-hand side `τ_f(q̇)`: at the start of every integration step the
//! dissipative torque `τ_d = D v⁺ + τ_c` is solved implicitly, `(M̄ + hD) v⁺ = M̄ v + h(τ − b) − h τ_c`
//! with the Coulomb torque clamped to `±F_c` (`F_s` at rest with Stribeck data) so that it can hold a joint
//! at rest, and then held over the step while RK4 (or Euler) integrates the rest ([`dissipation`]: the
//! scheme, its unconditional stability in `h·d/M` and its first-order error). An arm without friction
//! runs plain RK4, bit for bit as before. The Coulomb law is set-valued for the exact sign (the default);
//! a robot file's smooth sign `tanh(q̇/ε)` is kept, linearized implicitly (stable for any `ε`).
//!
//! **Substeps.** [`Plant::choose_substeps`] checks what stays explicit at `q0` (elastic transmissions,
//! gravity stiffness: [`stiffness`]) against the integrator's limit and picks the fewest substeps that
//! resolve it, with a note saying why; the shells (`rmc sim`, the plant FMU, the drive simulator) use it
//! by default ([`Substeps::Auto`]). A state that turns non-finite is reported as
//! [`Error::PlantDiverged`] naming the joint, its state and torque, and the likely cause.
//!
//! Joints whose drive has a `joint_stiffness` are elastic ([`elastic`]: Spong's two-mass model with motor
//! positions `θ` behind a spring, damper and backlash dead band); the state then carries `θ, θ̇` too and
//! RK4 / semi-implicit Euler run on `[q, θ, q̇, θ̇]`. Off by default: with every joint rigid the plant runs
//! the rigid code path above unchanged. The encoder measures the link side (`q, q̇`) unless
//! [`PlantConfig::measure_motor_side`] is set.

pub mod dissipation;
pub mod elastic;
pub mod stiffness;

pub use stiffness::{Stiffness, SubstepChoice, Substeps};

use crate::error::{check_finite, check_len, Error, Result};
use crate::model::Model;
use crate::spatial::Inertia;
use crate::workspace::Workspace;
use crate::{aba, kinetic_energy, potential_energy};
use dissipation::Dissipation;
use nalgebra::DVector;
use rand::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};

/// Integration scheme.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Integrator {
    /// Classical 4th-order Runge–Kutta (global error O(h⁴)).
    Rk4,
    /// Semi-implicit Euler: `q̇ += h q̈(q, q̇)`, then `q += h q̇` (symplectic, O(h)).
    SemiImplicitEuler,
}

/// Plant settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlantConfig {
    /// Integration scheme.
    pub integrator: Integrator,
    /// Integration steps per control period (≥ 1).
    pub substeps: u32,
    /// Clamp torques at the effort limits.
    pub saturate: bool,
    /// Encoder resolution in counts per joint radian (or metre); `None`: no quantization.
    pub counts_per_rad: Option<f64>,
    /// Standard deviation of position measurement noise (rad).
    pub position_noise: f64,
    /// Standard deviation of velocity measurement noise (rad/s).
    pub velocity_noise: f64,
    /// Seed of the noise generator.
    pub seed: u64,
    /// Payload rigidly attached to the tip body, in its frame (unknown to controllers).
    pub payload: Option<Inertia>,
    /// Measure the motor side `θ, θ̇` (motor encoder over the gear ratio, as most industrial arms do)
    /// instead of the link side `q, q̇` of elastic joints; rigid joints measure `q, q̇` either way.
    #[serde(default)]
    pub measure_motor_side: bool,
}

impl Default for PlantConfig {
    fn default() -> Self {
        Self {
            integrator: Integrator::Rk4,
            substeps: 1,
            saturate: true,
            counts_per_rad: None,
            position_noise: 0.0,
            velocity_noise: 0.0,
            seed: 0,
            payload: None,
            measure_motor_side: false,
        }
    }
}

/// The plant's evolving state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlantState {
    /// Integration steps taken.
    pub steps: u64,
    /// Integration step `h` (s); set by the first [`Plant::step`].
    pub h: f64,
    /// Joint positions (rad / m).
    pub q: Vec<f64>,
    /// Joint velocities (rad/s / m/s).
    pub qd: Vec<f64>,
    /// Torque applied over the last period, after saturation (N·m / N).
    pub tau_applied: Vec<f64>,
    /// Noise generator.
    pub rng: Xoshiro256PlusPlus,
    /// Motor positions reflected to the joint side, `θ = θ_m / k_r` (rad / m); equal to `q` for rigid
    /// joints. Empty in snapshots from before elastic joints: [`Plant::set_state`] then takes `θ = q`.
    #[serde(default)]
    pub theta: Vec<f64>,
    /// Motor velocities reflected to the joint side (rad/s / m/s); equal to `q̇` for rigid joints.
    #[serde(default)]
    pub thetad: Vec<f64>,
}

/// Measured joint state.
#[derive(Clone, Debug, PartialEq)]
pub struct Measurement {
    /// Measured positions.
    pub q: Vec<f64>,
    /// Measured velocities.
    pub qd: Vec<f64>,
}

/// A simulated arm.
#[derive(Clone, Debug)]
pub struct Plant {
    model: Model,
    ws: Workspace,
    cfg: PlantConfig,
    state: PlantState,
    kq: [DVector<f64>; 4],
    kv: [DVector<f64>; 4],
    tq: DVector<f64>,
    tv: DVector<f64>,
    xq: DVector<f64>,
    xv: DVector<f64>,
    /// The friction step (`None`: no joint has friction).
    dissipation: Option<Dissipation>,
    /// Torque held over an integration step: `τ − τ_d` (rigid path).
    tau_net: DVector<f64>,
    elastic: Option<elastic::Elastic>,
    stiffness: Stiffness,
}

impl Plant {
    /// A plant of `model` (plus the configured payload) at rest at `q0`. Elastic joints start with their
    /// motors where they hold the links still against gravity (`K dz(θ − q0, δ) = g(q0)`, `θ̇ = 0`), so that
    /// `τ = g(q0)` keeps the arm at rest as it does a rigid one; [`Plant::set_motor_state`] overrides.
    /// Errors name the joint for invalid elastic data (see [`elastic::Transmission::of_joint`]).
    pub fn new(model: &Model, cfg: PlantConfig, q0: &[f64]) -> Result<Self> {
        let n = model.nv();
        check_len("q0", q0, n)?;
        check_finite("q0", q0)?;
        if cfg.substeps == 0 {
            return Err(Error::InvalidParameter {
                name: "substeps".into(), value: 0.0, reason: "must be ≥ 1".into()
            });
        }
        for (name, v) in [("position_noise", cfg.position_noise), ("velocity_noise", cfg.velocity_noise)] {
            if !(v >= 0.0 && v.is_finite()) {
                return Err(Error::InvalidParameter {
                    name: name.into(),
                    value: v,
                    reason: "must be finite and ≥ 0".into(),
                });
            }
        }
        if let Some(c) = cfg.counts_per_rad {
            if !(c > 0.0 && c.is_finite()) {
                return Err(Error::InvalidParameter {
                    name: "counts_per_rad".into(),
                    value: c,
                    reason: "must be finite and > 0".into(),
                });
            }
        }
        let model = match &cfg.payload {
            Some(p) => model.with_payload(p),
            None => model.clone(),
        };
        let mut ws = Workspace::new(&model);
        let elastic = elastic::Elastic::new(&model, &mut ws, q0)?;
        let mut state = PlantState {
            steps: 0,
            h: 0.0,
            q: q0.to_vec(),
            qd: vec![0.0; n],
            tau_applied: vec![0.0; n],
            rng: Xoshiro256PlusPlus::seed_from_u64(cfg.seed),
            theta: q0.to_vec(),
            thetad: vec![0.0; n],
        };
        if let Some(el) = &elastic {
            el.static_motor_positions(&mut ws, q0, &mut state.theta)?;
        }
        let stiffness = Stiffness::at(&model, &mut ws, q0, elastic.as_ref().map(elastic::Elastic::fastest))?;
        let dissipation = if elastic.is_some() { None } else { Dissipation::new(&model, |_| true) };
        let z = || DVector::zeros(n);
        Ok(Self {
            model,
            ws,
            cfg,
            state,
            kq: [z(), z(), z(), z()],
            kv: [z(), z(), z(), z()],
            tq: z(),
            tv: z(),
            xq: z(),
            xv: z(),
            dissipation,
            tau_net: z(),
            elastic,
            stiffness,
        })
    }

    /// Whether any joint is elastic.
    pub fn is_elastic(&self) -> bool {
        self.elastic.is_some()
    }

    /// Joint `i`'s elastic transmission (`None`: rigid joint or no such joint).
    pub fn transmission(&self, i: usize) -> Option<&elastic::Transmission> {
        self.elastic.as_ref().and_then(|e| e.transmission(i))
    }

    /// Undamped natural frequency `ω_i = √(K_i (1/B_i + (M⁻¹)_ii))` (rad/s) of elastic joint `i` at the
    /// initial configuration, the other joints free; `None` for a rigid joint. For one joint on a fixed
    /// base this is `√(K (1/B + 1/I))`: compare it with the controller's bandwidth.
    pub fn natural_frequency(&self, i: usize) -> Option<f64> {
        self.elastic.as_ref().and_then(|e| e.omega(i))
    }

    /// The elastic joint with the fastest transmission mode and its eigenvalue magnitude `|λ|` at the
    /// initial configuration (rad/s; `ω` when underdamped): [`Plant::step`] requires `h |λ|` below
    /// [`elastic::RK4_STABILITY_BOUND`] (or [`elastic::EULER_STABILITY_BOUND`]). `None` if all are rigid.
    pub fn fastest_mode(&self) -> Option<(usize, f64)> {
        self.elastic.as_ref().map(|e| e.fastest())
    }

    /// Transmission torque `τ_J = K dz(θ − q, δ) + D (θ̇ − q̇) [|θ − q| > δ]` (N·m) that elastic joint `i`
    /// applies to its link in the current state; `None` for a rigid joint.
    ///
    /// Real-time: allocation-free.
    pub fn transmission_torque(&self, i: usize) -> Option<f64> {
        let t = self.transmission(i)?;
        let s = &self.state;
        Some(t.torque(s.theta[i] - s.q[i], s.thetad[i] - s.qd[i]))
    }

    /// The plant's own model (with payload).
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Settings.
    pub fn config(&self) -> &PlantConfig {
        &self.cfg
    }

    /// Current state.
    pub fn state(&self) -> &PlantState {
        &self.state
    }

    /// Replaces the state (restore from a snapshot); sizes must match.
    pub fn set_state(&mut self, state: PlantState) -> Result<()> {
        let n = self.model.nv();
        check_len("state.q", &state.q, n)?;
        check_len("state.qd", &state.qd, n)?;
        check_len("state.tau_applied", &state.tau_applied, n)?;
        check_finite("state.q", &state.q)?;
        check_finite("state.qd", &state.qd)?;
        let mut state = state;
        if state.theta.is_empty() && state.thetad.is_empty() {
            state.theta.clone_from(&state.q);
            state.thetad.clone_from(&state.qd);
        }
        check_len("state.theta", &state.theta, n)?;
        check_len("state.thetad", &state.thetad, n)?;
        check_finite("state.theta", &state.theta)?;
        check_finite("state.thetad", &state.thetad)?;
        self.state = state;
        Ok(())
    }

    /// Sets position and velocity (e.g. initial conditions). Elastic joints' motors move with their
    /// links: `θ` where it holds the links against gravity at `q` (as in [`Plant::new`]), `θ̇ = q̇`.
    pub fn set_joint_state(&mut self, q: &[f64], qd: &[f64]) -> Result<()> {
        let n = self.model.nv();
        check_len("q", q, n)?;
        check_len("qd", qd, n)?;
        check_finite("q", q)?;
        check_finite("qd", qd)?;
        self.state.q.copy_from_slice(q);
        self.state.qd.copy_from_slice(qd);
        self.state.theta.copy_from_slice(q);
        self.state.thetad.copy_from_slice(qd);
        if let Some(el) = &self.elastic {
            el.static_motor_positions(&mut self.ws, q, &mut self.state.theta)?;
        }
        Ok(())
    }

    /// Sets the motor positions `θ` (rad) and velocities `θ̇` (rad/s) of the elastic joints (joint side);
    /// entries of rigid joints are ignored (their motor is their link: `θ = q`).
    pub fn set_motor_state(&mut self, theta: &[f64], thetad: &[f64]) -> Result<()> {
        let n = self.model.nv();
        check_len("theta", theta, n)?;
        check_len("thetad", thetad, n)?;
        check_finite("theta", theta)?;
        check_finite("thetad", thetad)?;
        for i in 0..n {
            if self.transmission(i).is_some() {
                self.state.theta[i] = theta[i];
                self.state.thetad[i] = thetad[i];
            }
        }
        Ok(())
    }

    /// Simulated time (s): steps × h.
    pub fn time(&self) -> f64 {
        self.state.steps as f64 * self.state.h
    }

    /// The stiffness analysis at the initial configuration (what bounds the step, what is implicit).
    pub fn stiffness(&self) -> &Stiffness {
        &self.stiffness
    }

    /// The fewest substeps per control period `dt` (s) that resolve the fastest explicit mode with the
    /// configured integrator, and why ([`stiffness`]). Does not change the plant.
    pub fn choose_substeps(&self, dt: f64) -> SubstepChoice {
        self.stiffness.choose(dt, self.cfg.integrator)
    }

    /// Sets the integration steps per control period (≥ 1).
    pub fn set_substeps(&mut self, substeps: u32) -> Result<()> {
        if substeps == 0 {
            return Err(Error::InvalidParameter {
                name: "substeps".into(), value: 0.0, reason: "must be ≥ 1".into()
            });
        }
        self.cfg.substeps = substeps;
        Ok(())
    }

    /// Applies `substeps` for the control period `dt` (s): a fixed number as given, or
    /// [`Substeps::Auto`] from [`Plant::choose_substeps`]. Returns the choice (its note says why).
    pub fn apply_substeps(&mut self, substeps: Substeps, dt: f64) -> Result<SubstepChoice> {
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(Error::InvalidParameter {
                name: "dt".into(),
                value: dt,
                reason: "must be finite and > 0".into(),
            });
        }
        let choice = match substeps {
            Substeps::Fixed(n) => SubstepChoice { substeps: n, note: None },
            Substeps::Auto => self.choose_substeps(dt),
        };
        self.set_substeps(choice.substeps)?;
        Ok(choice)
    }

    /// Holds `tau` (saturated at the effort limits) for one control period `dt` (s) of `substeps` steps.
    /// On error (bad input, or a state that became non-finite: [`Error::PlantDiverged`]) the state is
    /// left as it was. With elastic joints `tau` drives the motors, and a step too long for the stiffest
    /// joint is refused with [`Error::StiffJoint`] (which says how many substeps would do).
    ///
    /// Real-time: allocation-free (except on the error path).
    pub fn step(&mut self, tau: &[f64], dt: f64) -> Result<()> {
        let n = self.model.nv();
        check_len("tau", tau, n)?;
        check_finite("tau", tau)?;
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(Error::InvalidParameter {
                name: "dt".into(),
                value: dt,
                reason: "must be finite and > 0".into(),
            });
        }
        let h = dt / self.cfg.substeps as f64;
        if let Some(el) = &self.elastic {
            el.check_step(h, self.cfg.substeps, self.cfg.integrator)?;
        }
        if self.state.steps > 0 && (h - self.state.h).abs() > 1e-12 * self.state.h {
            // a new step size: restart the time base at the current time
            let t = self.time();
            self.state.steps = (t / h).round() as u64;
        }
        for (i, t) in tau.iter().enumerate() {
            let e = self.model.joints()[i].limits().effort;
            self.state.tau_applied[i] = if self.cfg.saturate && e.is_finite() { t.clamp(-e, e) } else { *t };
        }
        let bad = if let Some(el) = &mut self.elastic {
            el.integrate(&mut self.ws, self.cfg.integrator, self.cfg.substeps, h, &mut self.state)?
        } else {
            self.xq.copy_from_slice(&self.state.q);
            self.xv.copy_from_slice(&self.state.qd);
            for _ in 0..self.cfg.substeps {
                self.dissipative_torque(h)?;
                match self.cfg.integrator {
                    Integrator::Rk4 => self.rk4(h)?,
                    Integrator::SemiImplicitEuler => self.semi_implicit_euler(h)?,
                }
            }
            let bad = self.xq.iter().zip(self.xv.iter()).position(|(q, v)| !(q.is_finite() && v.is_finite()));
            if bad.is_none() {
                self.state.q.copy_from_slice(self.xq.as_slice());
                self.state.qd.copy_from_slice(self.xv.as_slice());
                self.state.theta.copy_from_slice(self.xq.as_slice());
                self.state.thetad.copy_from_slice(self.xv.as_slice());
            }
            bad
        };
        if let Some(i) = bad {
            return Err(self.divergence(i, dt, "its state is not finite after the step"));
        }
        self.state.h = h;
        self.state.steps += self.cfg.substeps as u64;
        Ok(())
    }

    /// The error for a plant that diverged at joint `i` over a control period `dt` (s), `what` saying
    /// what was seen; the state reported is the current one (before the failed step), the cause from the
    /// stiffness analysis. Allocates (error path).
    pub fn divergence(&self, i: usize, dt: f64, what: &str) -> Error {
        let h = dt / self.cfg.substeps as f64;
        let s = &self.state;
        let limit = match self.cfg.integrator {
            Integrator::Rk4 => stiffness::RK4_REAL_LIMIT,
            Integrator::SemiImplicitEuler => 2.0,
        };
        let explicit = [&self.stiffness.elastic, &self.stiffness.gravity]
            .into_iter()
            .flatten()
            .max_by(|a, b| a.lambda.total_cmp(&b.lambda));
        let e = self.model.joints()[i].limits().effort;
        let cause = match explicit {
            Some(m) if h * m.lambda > limit => format!(
                "a mode too fast for the step: joint `{}` has |λ| = {:.3e} rad/s, h·|λ| = {:.3} > {limit} (the \
                 integrator's stability limit); use --substeps auto or at least {}",
                m.joint,
                m.lambda,
                h * m.lambda,
                (self.cfg.substeps as f64 * h * m.lambda / stiffness::AUTO_TARGET).ceil()
            ),
            _ if !e.is_finite() && s.tau_applied[i].abs() > 1e6 => {
                format!("an unbounded torque |τ| = {:.3e} on a joint without an effort limit", s.tau_applied[i].abs())
            }
            _ => format!(
                "the state diverged in one control period although the stiffness check at q0 found h·|λ| within \
                 the limit {limit} (a stiffer configuration away from q0, or an implausible model: check the \
                 link inertias and the torque); try more --substeps"
            ),
        };
        Error::PlantDiverged {
            joint: self.model.joints()[i].name().to_string(),
            t: self.time(),
            what: what.to_string(),
            q: s.q[i],
            qd: s.qd[i],
            tau: s.tau_applied[i],
            cause,
        }
    }

    /// The torque to hold over the next integration step: `τ − τ_d` with the dissipative torque solved
    /// implicitly at `(xq, xv)` ([`dissipation`]); `τ` alone without friction.
    ///
    /// Real-time: allocation-free (except on the error path).
    fn dissipative_torque(&mut self, h: f64) -> Result<()> {
        let tau = &self.state.tau_applied;
        match &mut self.dissipation {
            Some(d) => {
                d.solve(&self.model, &mut self.ws, self.xq.as_slice(), self.xv.as_slice(), tau, h, &mut self.tau_net)?;
                for (t_net, t) in self.tau_net.iter_mut().zip(tau) {
                    *t_net = t - *t_net;
                }
            }
            None => self.tau_net.as_mut_slice().copy_from_slice(tau),
        }
        Ok(())
    }

    fn rk4(&mut self, h: f64) -> Result<()> {
        let (m, ws, tau) = (&self.model, &mut self.ws, &self.tau_net);
        let (q, v) = (&mut self.xq, &mut self.xv);
        let (kq, kv, tq, tv) = (&mut self.kq, &mut self.kv, &mut self.tq, &mut self.tv);
        kq[0].copy_from(v);
        accel(m, ws, tau, q, v, &mut kv[0])?;
        for stage in 1..4 {
            let c = if stage == 3 { h } else { 0.5 * h };
            tq.copy_from(q);
            tq.axpy(c, &kq[stage - 1], 1.0);
            tv.copy_from(v);
            tv.axpy(c, &kv[stage - 1], 1.0);
            kq[stage].copy_from(tv);
            accel(m, ws, tau, tq, tv, &mut kv[stage])?;
        }
        for (k, w) in [(0usize, 1.0), (1, 2.0), (2, 2.0), (3, 1.0)] {
            q.axpy(w * h / 6.0, &kq[k], 1.0);
            v.axpy(w * h / 6.0, &kv[k], 1.0);
        }
        Ok(())
    }

    /// `q̇ += h q̈`, `q += h q̇`. With friction `q̇ + h q̈` is the implicit step's `v⁺` itself (the module
    /// doc of [`dissipation`]: `M̄ (v⁺ − v) = h (τ − τ_d − b)`), without a second ABA.
    fn semi_implicit_euler(&mut self, h: f64) -> Result<()> {
        let (m, ws, tau) = (&self.model, &mut self.ws, &self.tau_net);
        let (q, v) = (&mut self.xq, &mut self.xv);
        match &self.dissipation {
            Some(d) => v.copy_from(d.v_plus()),
            None => {
                accel(m, ws, tau, q, v, &mut self.kv[0])?;
                v.axpy(h, &self.kv[0], 1.0);
            }
        }
        q.axpy(h, v, 1.0);
        Ok(())
    }

    /// Measured joint state: true state plus Gaussian noise, positions quantized to encoder counts
    /// (`round(q · counts_per_rad) / counts_per_rad`). Writes into `q_out`, `qd_out`. The true state is the
    /// link side `q, q̇`, or for elastic joints with [`PlantConfig::measure_motor_side`] the motor side
    /// `θ, θ̇`.
    ///
    /// Real-time: allocation-free.
    pub fn measure_into(&mut self, q_out: &mut [f64], qd_out: &mut [f64]) -> Result<()> {
        let n = self.model.nv();
        check_len("q_out", q_out, n)?;
        check_len("qd_out", qd_out, n)?;
        for i in 0..n {
            let motor = self.cfg.measure_motor_side && self.transmission(i).is_some();
            let (mut q, mut qd) =
                if motor { (self.state.theta[i], self.state.thetad[i]) } else { (self.state.q[i], self.state.qd[i]) };
            if self.cfg.position_noise > 0.0 {
                q += self.cfg.position_noise * gaussian(&mut self.state.rng);
            }
            if self.cfg.velocity_noise > 0.0 {
                qd += self.cfg.velocity_noise * gaussian(&mut self.state.rng);
            }
            if let Some(c) = self.cfg.counts_per_rad {
                q = (q * c).round() / c;
            }
            q_out[i] = q;
            qd_out[i] = qd;
        }
        Ok(())
    }

    /// [`Plant::measure_into`] into new vectors.
    pub fn measure(&mut self) -> Measurement {
        let n = self.model.nv();
        let mut m = Measurement { q: vec![0.0; n], qd: vec![0.0; n] };
        // sizes are right by construction
        let _ = self.measure_into(&mut m.q, &mut m.qd);
        m
    }

    /// Mechanical energy `(T, U)` of the true state (J). With elastic joints `T` includes the rotors'
    /// `½ B θ̇²` (and no armature term for those joints) and `U` the springs' `½ K dz(θ − q, δ)²`.
    pub fn energy(&mut self) -> Result<(f64, f64)> {
        if let Some(el) = &self.elastic {
            return el.energy(&mut self.ws, &self.state);
        }
        let t = kinetic_energy(&self.model, &mut self.ws, &self.state.q, &self.state.qd)?;
        let u = potential_energy(&self.model, &mut self.ws, &self.state.q)?;
        Ok((t, u))
    }
}

/// `q̈ = M̄⁻¹ (τ_net − b)`: the frictionless dynamics (friction is in the held `τ_net`).
fn accel(
    model: &Model,
    ws: &mut Workspace,
    tau: &DVector<f64>,
    q: &DVector<f64>,
    v: &DVector<f64>,
    out: &mut DVector<f64>,
) -> Result<()> {
    let qdd = aba(model, ws, q.as_slice(), v.as_slice(), tau.as_slice())?;
    out.copy_from(qdd);
    Ok(())
}

/// Standard normal sample (Box–Muller).
fn gaussian(rng: &mut Xoshiro256PlusPlus) -> f64 {
    let u1: f64 = rng.gen::<f64>().max(f64::MIN_POSITIVE);
    let u2: f64 = rng.gen::<f64>();
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}
