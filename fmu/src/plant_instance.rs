//! The plant FMU's instance: core's simulated arm ([`Plant`]) behind FMI 2.0 co-simulation.
//!
//! At `fmi2ExitInitializationMode` the plant is built as `rmc sim` builds it ([`PlantConfig`] with the
//! integrator, substeps, encoder resolution and a [`tip_payload`]) at rest at `q0` (then `q̇ = qd0`), and
//! measured once. `fmi2DoStep(t, h)` holds the input `tau` over `[t, t + h)` and integrates it in
//! `j = ⌈h / T_p⌉` chunks of `h / j` (`T_p`: the DefaultExperiment step size), each one
//! [`Plant::step`] of `substeps` integration steps (`0`: auto, chosen at initialization by the plant's
//! stiffness check for a chunk of `T_p`, as `rmc sim --substeps auto` does); with `h = T_p` that is
//! exactly `rmc sim`'s `plant.step(tau, T)`. Joint damping and Coulomb friction are integrated
//! implicitly by the plant, so any URDF friction is stable; a state that still turns non-finite is
//! discarded with the plant's message naming the joint, its state and torque, and the likely cause. The outputs `q`, `qd` are the measurement taken after the step (quantized to
//! the encoder when `counts_per_rev > 0`), computed once, so reading them changes nothing.
//!
//! `fmi2DoStep` answers `fmi2Discard` when a chunk leaves the state non-finite or outside its limits:
//! a joint with finite position limits more than `limit_margin` of its range beyond them (default
//! [`LIMIT_MARGIN`] = 10 %), or a joint faster than `velocity_factor` times its finite velocity limit
//! (default [`VELOCITY_FACTOR`] = 10×): a diverging loop, not a tracking error. Both are fixed
//! parameters of the FMU. The state is then the one at the end of the last good chunk, `fmi2GetRealStatus
//! (fmi2LastSuccessfulTime)` its time, `fmi2GetBooleanStatus(fmi2Terminated)` true (the arm cannot go
//! on: reset it or restore an FMU state), and the message logged at `logStatusDiscard` names the joint,
//! its value and the threshold.

use crate::clock::Clock;
use crate::ffi::refusal::{Answer, Refusal};
use crate::variables::{enum_index, Binding, Variable};
use rmc_core::control::setup::tip_payload;
use rmc_core::plant::{Integrator, Plant, PlantConfig, PlantState, Substeps};
use rmc_core::{dynamic_params, forward_kinematics, model_with_params, FrictionColumns, Model, Workspace};
use serde::{Deserialize, Serialize};

/// Default of the `limit_margin` parameter: how far beyond a finite position limit the state may go
/// before a step is discarded, as a fraction of the joint's range.
pub const LIMIT_MARGIN: f64 = 0.1;
/// Default of the `velocity_factor` parameter: how many times its finite velocity limit a joint may
/// move before a step is discarded.
pub const VELOCITY_FACTOR: f64 = 10.0;

/// The integrators, in the order of the `integrator` enumeration.
pub const INTEGRATORS: [Integrator; 2] = [Integrator::Rk4, Integrator::SemiImplicitEuler];

/// What the importer may set before initialization.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlantParameters {
    /// Initial positions (rad / m).
    pub q0: Vec<f64>,
    /// Initial velocities (rad/s / m/s).
    pub qd0: Vec<f64>,
    /// Payload at the tip (kg).
    pub payload: f64,
    /// Scale of the model's viscous and Coulomb friction (1: as modelled).
    pub friction: f64,
    /// Encoder counts per revolution (0: exact measurement).
    pub counts_per_rev: i32,
    /// Integrator.
    pub integrator: Integrator,
    /// Integration steps per chunk (≥ 1), or 0: auto (the plant's stiffness check at `q0` for a chunk
    /// of the DefaultExperiment step size, [`Substeps::Auto`]).
    pub substeps: i32,
    /// Discard beyond a finite position limit by more than this fraction of the range (≥ 0).
    pub limit_margin: f64,
    /// Discard faster than this multiple of a finite velocity limit (> 0).
    pub velocity_factor: f64,
}

/// Everything that evolves, saved and restored as the FMU state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlantSnapshot {
    /// Parameters.
    pub params: PlantParameters,
    /// The input `tau`.
    pub tau: Vec<f64>,
    /// Clock.
    pub clock: Clock,
    /// The plant's state (after initialization).
    pub plant: Option<PlantState>,
    /// Measured `q`, `q̇`.
    pub measured: (Vec<f64>, Vec<f64>),
    /// Whether the last step was discarded.
    pub terminated: bool,
    /// End of the last successful integration (s).
    pub last_successful_time: f64,
}

/// An instance of the plant FMU.
#[derive(Debug)]
pub struct PlantInstance {
    model: Model,
    step_size: f64,
    start: PlantParameters,
    params: PlantParameters,
    tau: Vec<f64>,
    clock: Clock,
    plant: Option<Plant>,
    saved: Option<PlantState>,
    q_meas: Vec<f64>,
    qd_meas: Vec<f64>,
    tip: [f64; 3],
    kin_ws: Workspace,
    terminated: bool,
    last_successful_time: f64,
}

impl PlantInstance {
    /// An instance for `model` with communication step `step_size` (s, the DefaultExperiment's) and the
    /// start values of the parameters.
    pub fn new(model: Model, step_size: f64, start: PlantParameters) -> Answer<Self> {
        let n = model.nv();
        if start.q0.len() != n || start.qd0.len() != n {
            return Err(Refusal::error(format!(
                "q0/qd0 have {}/{} values for {n} joints",
                start.q0.len(),
                start.qd0.len()
            )));
        }
        if !(step_size > 0.0 && step_size.is_finite()) {
            return Err(Refusal::error(format!("step size {step_size} must be finite and > 0")));
        }
        let kin_ws = Workspace::new(&model);
        Ok(Self {
            params: start.clone(),
            start,
            tau: vec![0.0; n],
            clock: Clock::new(step_size),
            plant: None,
            saved: None,
            q_meas: vec![0.0; n],
            qd_meas: vec![0.0; n],
            tip: [0.0; 3],
            kin_ws,
            model,
            step_size,
            terminated: false,
            last_successful_time: 0.0,
        })
    }

    /// Joints.
    pub fn n(&self) -> usize {
        self.model.nv()
    }

    /// The parameters.
    pub fn params(&self) -> &PlantParameters {
        &self.params
    }

    /// Mutable parameters (before initialization: the caller checks the variability).
    pub fn params_mut(&mut self) -> &mut PlantParameters {
        &mut self.params
    }

    /// The plant (after initialization).
    pub fn plant(&self) -> Option<&Plant> {
        self.plant.as_ref()
    }

    /// The clock.
    pub fn clock(&self) -> &Clock {
        &self.clock
    }

    /// `fmi2SetupExperiment`.
    pub fn setup_experiment(&mut self, t0: f64, stop: Option<f64>) -> Answer {
        self.clock.setup(t0, stop)?;
        self.last_successful_time = t0;
        Ok(())
    }

    /// Sets `tau[index]` (N·m / N); a non-finite value is refused with `fmi2Discard` and not taken.
    pub fn set_tau(&mut self, index: usize, value: f64, name: &str) -> Answer {
        if !value.is_finite() {
            return Err(Refusal::discard(format!("{name} = {value}: a non-finite input is refused (value not taken)")));
        }
        let slot = self.tau.get_mut(index).ok_or_else(|| Refusal::error(format!("{name}: no joint {}", index + 1)))?;
        *slot = value;
        Ok(())
    }

    /// `tau[index]`.
    pub fn tau(&self, index: usize) -> f64 {
        self.tau.get(index).copied().unwrap_or(f64::NAN)
    }

    /// Measured `q[index]` (before initialization: `q0`).
    pub fn q(&self, index: usize) -> f64 {
        if self.plant.is_none() {
            return self.params.q0.get(index).copied().unwrap_or(f64::NAN);
        }
        self.q_meas.get(index).copied().unwrap_or(f64::NAN)
    }

    /// Measured `q̇[index]` (before initialization: `qd0`).
    pub fn qd(&self, index: usize) -> f64 {
        if self.plant.is_none() {
            return self.params.qd0.get(index).copied().unwrap_or(f64::NAN);
        }
        self.qd_meas.get(index).copied().unwrap_or(f64::NAN)
    }

    /// Tip position coordinate `axis` (0..3) of the true state, world frame (m); before initialization,
    /// of `q0`.
    pub fn tip(&self, axis: usize) -> f64 {
        if self.plant.is_none() {
            let mut ws = Workspace::new(&self.model);
            return match forward_kinematics(&self.model, &mut ws, &self.params.q0) {
                Ok(()) => ws.o_m_f[self.model.tip_frame()].translation.get(axis).copied().unwrap_or(f64::NAN),
                Err(_) => f64::NAN,
            };
        }
        self.tip.get(axis).copied().unwrap_or(f64::NAN)
    }

    /// Whether the last step was discarded (the arm left its limits or went non-finite).
    pub fn terminated(&self) -> bool {
        self.terminated
    }

    /// The end of the last successful integration (s).
    pub fn last_successful_time(&self) -> f64 {
        self.last_successful_time
    }

    fn config(&self) -> Answer<PlantConfig> {
        let p = &self.params;
        if !(p.payload >= 0.0 && p.payload.is_finite()) {
            return Err(Refusal::error(format!("payload = {} must be ≥ 0 kg", p.payload)));
        }
        if p.counts_per_rev < 0 {
            return Err(Refusal::error(format!("counts_per_rev = {} must be ≥ 0", p.counts_per_rev)));
        }
        if p.substeps < 0 {
            return Err(Refusal::error(format!("substeps = {} must be ≥ 1, or 0 for auto", p.substeps)));
        }
        if !(p.limit_margin >= 0.0 && p.limit_margin.is_finite()) {
            return Err(Refusal::error(format!("limit_margin = {} must be finite and ≥ 0", p.limit_margin)));
        }
        if !(p.velocity_factor > 0.0 && p.velocity_factor.is_finite()) {
            return Err(Refusal::error(format!("velocity_factor = {} must be finite and > 0", p.velocity_factor)));
        }
        let counts_per_rad = (p.counts_per_rev > 0).then(|| p.counts_per_rev as f64 / (2.0 * std::f64::consts::PI));
        Ok(PlantConfig {
            integrator: p.integrator,
            substeps: p.substeps.max(1) as u32,
            counts_per_rad,
            payload: (p.payload > 0.0).then(|| tip_payload(&self.model, p.payload)),
            ..PlantConfig::default()
        })
    }

    /// The arm with its viscous and Coulomb friction scaled by `friction` (the model itself when 1;
    /// a Stribeck term, where the robot file gives one, is not scaled).
    fn plant_model(&self) -> Answer<Model> {
        let f = self.params.friction;
        if !(f >= 0.0 && f.is_finite()) {
            return Err(Refusal::error(format!("friction = {f} must be finite and ≥ 0")));
        }
        if f == 1.0 {
            return Ok(self.model.clone());
        }
        let n = self.n();
        let mut pi = dynamic_params(&self.model, FrictionColumns::ViscousCoulomb);
        let base = pi.len() - 2 * n;
        for v in pi.as_mut_slice()[base..].iter_mut() {
            *v *= f;
        }
        Ok(model_with_params(&self.model, pi.as_slice())?)
    }

    /// `fmi2ExitInitializationMode`: builds the plant at `q0`, `qd0` and measures it.
    pub fn exit_initialization(&mut self) -> Answer {
        let cfg = self.config()?;
        let model = self.plant_model()?;
        let mut plant = Plant::new(&model, cfg, &self.params.q0)?;
        if self.params.substeps == 0 {
            plant.apply_substeps(Substeps::Auto, self.step_size)?;
        }
        if self.params.qd0.iter().any(|v| *v != 0.0) {
            plant.set_joint_state(&self.params.q0, &self.params.qd0)?;
        }
        self.saved = Some(plant.state().clone());
        self.plant = Some(plant);
        self.terminated = false;
        self.last_successful_time = self.clock.time();
        self.measure()
    }

    fn measure(&mut self) -> Answer {
        let plant = self.plant.as_mut().ok_or_else(|| Refusal::error("the plant is not initialized"))?;
        plant.measure_into(&mut self.q_meas, &mut self.qd_meas)?;
        forward_kinematics(&self.model, &mut self.kin_ws, &plant.state().q)?;
        let x = self.kin_ws.o_m_f[self.model.tip_frame()].translation;
        self.tip = [x[0], x[1], x[2]];
        Ok(())
    }

    /// Which joint is outside its limits, and how (`None`: within).
    fn out_of_limits(&self, state: &PlantState) -> Option<String> {
        let (margin, factor) = (self.params.limit_margin, self.params.velocity_factor);
        for (i, j) in self.model.joints().iter().enumerate() {
            let l = j.limits();
            let (q, qd) = (state.q[i], state.qd[i]);
            if l.lower.is_finite() && l.upper.is_finite() && l.lower < l.upper && !j.continuous() {
                let m = margin * (l.upper - l.lower);
                if q < l.lower - m || q > l.upper + m {
                    return Some(format!(
                        "joint {} ({}) at q = {q} is beyond its limits [{}, {}] by more than limit_margin = {margin} of the range",
                        i + 1,
                        j.name(),
                        l.lower,
                        l.upper,
                    ));
                }
            }
            if l.velocity.is_finite() && l.velocity > 0.0 && qd.abs() > factor * l.velocity {
                return Some(format!(
                    "joint {} ({}) at q̇ = {qd} is faster than velocity_factor = {factor} × its velocity limit {}",
                    i + 1,
                    j.name(),
                    l.velocity
                ));
            }
        }
        None
    }

    /// `fmi2DoStep(t, h)`: integrates the held `tau` over `[t, t + h)`.
    ///
    /// Real-time: allocation-free (except on the discard path).
    pub fn do_step(&mut self, t: f64, h: f64) -> Answer {
        self.clock.check_step(t, h)?;
        let chunks = ((h / self.step_size) * (1.0 - 1e-9)).ceil().max(1.0) as u64;
        let dt = h / chunks as f64;
        let mut failure = None;
        for c in 0..chunks {
            let plant = self.plant.as_mut().ok_or_else(|| Refusal::error("the plant is not initialized"))?;
            let saved = self.saved.get_or_insert_with(|| plant.state().clone());
            copy_state(saved, plant.state());
            let why = match plant.step(&self.tau, dt) {
                Err(e) => Some(e.to_string()),
                Ok(()) => self
                    .out_of_limits(self.plant.as_ref().map(|p| p.state()).ok_or_else(|| Refusal::error("no plant"))?),
            };
            if let Some(why) = why {
                failure = Some((c, why));
                break;
            }
        }
        let ticks = self.clock.ticks_in(t, h);
        if let Some((c, why)) = failure {
            let state = self.saved.clone().ok_or_else(|| Refusal::error("no saved state"))?;
            if let Some(p) = self.plant.as_mut() {
                p.set_state(state)?;
            }
            let end = t + c as f64 * dt;
            self.clock.advance(self.clock.ticks_in(t, c as f64 * dt), end);
            self.last_successful_time = end;
            self.terminated = true;
            self.measure()?;
            return Err(Refusal::discard(format!(
                "fmi2DoStep: the arm's state left its limits in [{end}, {}]: {why}; the state is kept at t = {end}",
                end + dt
            )));
        }
        self.clock.advance(ticks, t + h);
        self.last_successful_time = self.clock.time();
        self.measure()
    }

    /// `fmi2Reset`: the start values, no plant.
    pub fn reset(&mut self) {
        self.params = self.start.clone();
        self.tau.fill(0.0);
        self.clock = Clock::new(self.step_size);
        self.plant = None;
        self.terminated = false;
        self.last_successful_time = 0.0;
    }

    /// The FMU state.
    pub fn snapshot(&self) -> PlantSnapshot {
        PlantSnapshot {
            params: self.params.clone(),
            tau: self.tau.clone(),
            clock: self.clock.clone(),
            plant: self.plant.as_ref().map(|p| p.state().clone()),
            measured: (self.q_meas.clone(), self.qd_meas.clone()),
            terminated: self.terminated,
            last_successful_time: self.last_successful_time,
        }
    }

    /// Restores an FMU state (rebuilding the plant when the parameters differ).
    pub fn restore(&mut self, s: PlantSnapshot) -> Answer {
        let n = self.n();
        if s.tau.len() != n || s.params.q0.len() != n || s.measured.0.len() != n || s.measured.1.len() != n {
            return Err(Refusal::error("FMU state of another arm (sizes differ)"));
        }
        let rebuild = s.plant.is_some() && (self.plant.is_none() || s.params != self.params);
        self.params = s.params;
        if rebuild {
            self.exit_initialization()?;
        }
        match (s.plant, self.plant.as_mut()) {
            (Some(state), Some(p)) => p.set_state(state)?,
            (None, _) => self.plant = None,
            (Some(_), None) => return Err(Refusal::error("the plant could not be rebuilt")),
        }
        self.tau = s.tau;
        self.clock = s.clock;
        (self.q_meas, self.qd_meas) = s.measured;
        self.terminated = s.terminated;
        self.last_successful_time = s.last_successful_time;
        if self.plant.is_some() {
            let q = self.plant.as_ref().map(|p| p.state().q.clone()).unwrap_or_default();
            forward_kinematics(&self.model, &mut self.kin_ws, &q)?;
            let x = self.kin_ws.o_m_f[self.model.tip_frame()].translation;
            self.tip = [x[0], x[1], x[2]];
        }
        Ok(())
    }
}

// ---- get and set by binding (the FFI layer has checked type, causality, variability and state)

impl PlantInstance {
    /// The Real value of `var`.
    pub fn get_real(&self, var: &Variable) -> Answer<f64> {
        let params = &self.params;
        Ok(match var.binding {
            Binding::PlantTau(i) => self.tau(i),
            Binding::PlantQ(i) => self.q(i),
            Binding::PlantQd(i) => self.qd(i),
            Binding::Tip(k) => self.tip(k),
            Binding::Q0(i) => params.q0[i],
            Binding::Qd0(i) => params.qd0[i],
            Binding::Payload => params.payload,
            Binding::Friction => params.friction,
            Binding::LimitMargin => params.limit_margin,
            Binding::VelocityFactor => params.velocity_factor,
            _ => return Err(not_bound(var)),
        })
    }

    /// Sets the Real `var` (finite: the FFI layer answered NaN and infinity for parameters).
    pub fn set_real(&mut self, var: &Variable, value: f64) -> Answer {
        if let Binding::PlantTau(i) = var.binding {
            return self.set_tau(i, value, &var.name);
        }
        let params = &mut self.params;
        match var.binding {
            Binding::Q0(i) => params.q0[i] = value,
            Binding::Qd0(i) => params.qd0[i] = value,
            Binding::Payload => params.payload = value,
            Binding::Friction => params.friction = value,
            Binding::LimitMargin => params.limit_margin = value,
            Binding::VelocityFactor => params.velocity_factor = value,
            _ => return Err(not_bound(var)),
        }
        Ok(())
    }

    /// The Integer (or Enumeration) value of `var`.
    pub fn get_integer(&self, var: &Variable) -> Answer<i32> {
        let params = &self.params;
        Ok(match var.binding {
            Binding::CountsPerRev => params.counts_per_rev,
            Binding::Substeps => params.substeps,
            Binding::Integrator => INTEGRATORS.iter().position(|i| *i == params.integrator).unwrap_or(0) as i32 + 1,
            _ => return Err(not_bound(var)),
        })
    }

    /// Sets the Integer (or Enumeration) `var`.
    pub fn set_integer(&mut self, var: &Variable, value: i32) -> Answer {
        let params = &mut self.params;
        match var.binding {
            Binding::CountsPerRev => params.counts_per_rev = value,
            Binding::Substeps => params.substeps = value,
            Binding::Integrator => {
                params.integrator = enum_index(value, INTEGRATORS.len())
                    .map(|k| INTEGRATORS[k])
                    .ok_or_else(|| Refusal::error(format!("`{}` = {value} is not an item", var.name)))?
            }
            _ => return Err(not_bound(var)),
        }
        Ok(())
    }
}

fn not_bound(var: &Variable) -> Refusal {
    Refusal::error(format!("`{}`: not a variable of this type in the plant FMU", var.name))
}

/// `dst = src` without allocating (same sizes).
fn copy_state(dst: &mut PlantState, src: &PlantState) {
    dst.steps = src.steps;
    dst.h = src.h;
    for (d, s) in [(&mut dst.q, &src.q), (&mut dst.qd, &src.qd), (&mut dst.tau_applied, &src.tau_applied)] {
        d.clone_from(s);
    }
    dst.theta.clone_from(&src.theta);
    dst.thetad.clone_from(&src.thetad);
    dst.rng = src.rng.clone();
}
