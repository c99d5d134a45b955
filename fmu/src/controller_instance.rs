//! The controller FMU's instance: the control core of `rmc sim` behind FMI 2.0 co-simulation.
//!
//! The controller is built as `rmc sim` builds it ([`ControllerSetup::config`] with the gains file from
//! `resources/`, then every gain parameter the importer set through [`ParamSet::set_entry`](rmc_core::control::params::ParamSet::set_entry), then
//! [`Controller::configure`] on [`controller_model`]), at `fmi2ExitInitializationMode` (or at the first
//! output read in Initialization Mode, and again if a parameter changes after it). Each control tick
//! runs [`ClosedLoop::tick`](rmc_core::simulation::ClosedLoop::tick)'s sequence: the measured `q`, `q̇`
//! (inputs), the reference at `t_k` (inputs, or the built-in trajectory sampled at `t_k − t0`), for
//! task-space laws the task reference ([`task_reference_from_joints`] of the joint reference unless
//! `use_x_ref` selects the `x_ref`, `xd_ref`, `xdd_ref` inputs), [`Controller::activate`] at the first
//! tick, then [`Controller::step`] (output and commit). So with `h = T_c` and the same settings the
//! torques equal `rmc sim`'s bit for bit.
//!
//! Time and ticks ([`Clock`]): `fmi2DoStep(t, h)` runs the ticks on the grid `t0 + k·T_c` that fall in
//! `[t, t + h)`, every one with the inputs set before the step (zero-order hold). `tau` is direct
//! feedthrough: when the FMU's time is a grid point, `fmi2GetReal(tau)` is [`Controller::output`] of the
//! tick due now for the current inputs (the state is not changed; the result is cached until an input
//! changes); between grid points (a step that was not a multiple of `T_c`) the command is the one the last
//! tick computed, held as a drive holds it. Before the first tick the controller is activated for the
//! preview and put back inactive, so the first tick activates from the inputs it runs with.

mod bindings;
mod derivative;

pub use derivative::FD_STEP;

use crate::clock::Clock;
use crate::ffi::refusal::{Answer, Refusal};
use crate::settings::TrajectorySource;
use crate::variables::{enum_index, Binding, Start, VariableTable};
use nalgebra::Vector3;
use rmc_core::control::common::COMMON_TABLE;
use rmc_core::control::params::GainsFile;
use rmc_core::control::setup::{controller_model, ControllerSetup};
use rmc_core::control::task::task_reference_from_joints;
use rmc_core::control::{Controller, ControllerState, Input, LawKind, Space, TaskReference};
use rmc_core::trajectory::{Hold, JointTrajectory, Quintic, Sequence, Sine};
use rmc_core::{Model, Workspace};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// A measured or reference input of the controller, one value per joint (or per task coordinate).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Signal {
    /// Measured `q` (rad / m).
    Q,
    /// Measured `q̇` (rad/s / m/s).
    Qd,
    /// `q_d`.
    QRef,
    /// `q̇_d`.
    QdRef,
    /// `q̈_d`.
    QddRef,
    /// `x_d` of the tip (m), 3 values.
    XRef,
    /// `ẋ_d` (m/s), 3 values.
    XdRef,
    /// `ẍ_d` (m/s²), 3 values.
    XddRef,
}

impl Signal {
    /// The input's name (the base of its structured variable name).
    pub fn name(self) -> &'static str {
        match self {
            Signal::Q => "q",
            Signal::Qd => "qd",
            Signal::QRef => "q_ref",
            Signal::QdRef => "qd_ref",
            Signal::QddRef => "qdd_ref",
            Signal::XRef => "x_ref",
            Signal::XdRef => "xd_ref",
            Signal::XddRef => "xdd_ref",
        }
    }

    const ALL: [Signal; 8] = [
        Signal::Q,
        Signal::Qd,
        Signal::QRef,
        Signal::QdRef,
        Signal::QddRef,
        Signal::XRef,
        Signal::XdRef,
        Signal::XddRef,
    ];

    fn slot(self) -> usize {
        self as usize
    }
}

/// A gain or option of a law's (or the common layer's) parameter table: table name, key, entry.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub struct GainEntry {
    /// Table (`computed_torque`, `common`).
    pub table: String,
    /// Key (`Kp`).
    pub key: String,
    /// Entry, 0-based (0 for a scalar).
    pub index: usize,
}

/// The built-in reference's parameters (`trajectory.*`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrajectoryParameters {
    /// Where the reference comes from.
    pub source: TrajectorySource,
    /// Start of the quintic and the sine (rad / m).
    pub q_start: Vec<f64>,
    /// Goal of the quintic (rad / m).
    pub q_goal: Vec<f64>,
    /// Duration of the quintic motion (s).
    pub motion_time: f64,
    /// Hold at the goal after it (s).
    pub hold_time: f64,
    /// Signed sine amplitudes (rad / m).
    pub amplitude: Vec<f64>,
    /// Sine frequency (Hz).
    pub frequency: f64,
    /// Sine duration (s).
    pub duration: f64,
}

/// What the importer may set before initialization (the FMU's parameters).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControllerParameters {
    /// The law.
    pub law: LawKind,
    /// Control period `T_c` (s).
    pub period: f64,
    /// Relative error of the controller's inertial parameters.
    pub model_error: f64,
    /// Payload estimate at the tip (kg).
    pub payload_estimate: f64,
    /// Track the `x_ref`, `xd_ref`, `xdd_ref` inputs (task-space laws, external source) instead of the
    /// forward kinematics of the joint reference.
    pub use_x_ref: bool,
    /// The reference.
    pub trajectory: TrajectoryParameters,
    /// Gain entries set explicitly (to a value whose bits differ from the start), in the tables' units.
    pub gains: BTreeMap<GainEntry, f64>,
}

/// What the instance computed for the tick due (or held between grid points).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Outputs {
    /// `τ` after the limits (N·m / N).
    pub tau: Vec<f64>,
    /// Tracking error norm (rad or m).
    pub e_norm: f64,
    /// Lyapunov value (NaN where undefined).
    pub lyapunov: f64,
    /// Joints saturated.
    pub saturated: usize,
}

/// Everything that evolves, saved and restored as the FMU state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControllerSnapshot {
    /// Parameters (a state restored into an instance configured otherwise reconfigures it).
    pub params: ControllerParameters,
    /// Input values.
    pub inputs: Vec<Vec<f64>>,
    /// Clock.
    pub clock: Clock,
    /// Whether the controller is configured (after `fmi2ExitInitializationMode`).
    pub configured: bool,
    /// The controller's state.
    pub controller: Option<ControllerState>,
    /// The command held since the last tick.
    pub held: Outputs,
    /// Whether a tick has run.
    pub started: bool,
}

/// An instance of the controller FMU.
#[derive(Debug)]
pub struct ControllerInstance {
    model: Model,
    gains_file: Option<GainsFile>,
    /// The settings' rate (Hz), used as it is while `T_c` keeps its start (so `1/(1/rate)` rounding never
    /// changes the period `rmc sim --rate` would use).
    start_rate_hz: f64,
    start: ControllerParameters,
    params: ControllerParameters,
    inputs: Vec<Vec<f64>>,
    start_inputs: Vec<Vec<f64>>,
    clock: Clock,
    controller: Option<Controller>,
    trajectory: Option<JointTrajectory>,
    kin_ws: Workspace,
    tip: usize,
    task: TaskReference,
    q_ref: Vec<f64>,
    qd_ref: Vec<f64>,
    qdd_ref: Vec<f64>,
    preview_valid: bool,
    preview: Outputs,
    held: Outputs,
    started: bool,
    /// The parameters changed since the controller was configured (or it never was).
    stale: bool,
}

fn zero_outputs(n: usize) -> Outputs {
    Outputs { tau: vec![0.0; n], lyapunov: f64::NAN, ..Outputs::default() }
}

impl ControllerInstance {
    /// An instance for `model` (the arm, loaded from the resources) with the start values of `table` (the
    /// controller FMU's variables), the gains file and the settings' rate.
    pub fn new(model: Model, table: &VariableTable, gains_file: Option<GainsFile>, rate_hz: f64) -> Answer<Self> {
        let n = model.nv();
        let mut start_inputs: Vec<Vec<f64>> =
            Signal::ALL.iter().map(|s| vec![0.0; if s.slot() >= Signal::XRef.slot() { 3 } else { n }]).collect();
        let mut start = ControllerParameters {
            law: LawKind::ComputedTorque,
            period: 1.0 / rate_hz,
            model_error: 0.0,
            payload_estimate: 0.0,
            use_x_ref: false,
            trajectory: TrajectoryParameters {
                source: TrajectorySource::External,
                q_start: vec![0.0; n],
                q_goal: vec![0.0; n],
                motion_time: 0.0,
                hold_time: 0.0,
                amplitude: vec![0.0; n],
                frequency: 0.0,
                duration: 0.0,
            },
            gains: BTreeMap::new(),
        };
        for v in table.vars() {
            let Some(st) = &v.start else { continue };
            let real = match st {
                Start::Real(x) => *x,
                Start::Integer(i) => *i as f64,
                Start::Boolean(b) => *b as u8 as f64,
                Start::String(_) => continue,
            };
            let t = &mut start.trajectory;
            match v.binding {
                Binding::Q(i) => start_inputs[Signal::Q.slot()][i] = real,
                Binding::Qd(i) => start_inputs[Signal::Qd.slot()][i] = real,
                Binding::QRef(i) => start_inputs[Signal::QRef.slot()][i] = real,
                Binding::QdRef(i) => start_inputs[Signal::QdRef.slot()][i] = real,
                Binding::QddRef(i) => start_inputs[Signal::QddRef.slot()][i] = real,
                Binding::XRef(k) => start_inputs[Signal::XRef.slot()][k] = real,
                Binding::XdRef(k) => start_inputs[Signal::XdRef.slot()][k] = real,
                Binding::XddRef(k) => start_inputs[Signal::XddRef.slot()][k] = real,
                Binding::Controller => start.law = law_of(real as i32).ok_or_else(|| bad_start(&v.name))?,
                Binding::ControlPeriod => start.period = real,
                Binding::ModelError => start.model_error = real,
                Binding::PayloadEstimate => start.payload_estimate = real,
                Binding::UseXRef => start.use_x_ref = real != 0.0,
                Binding::TrajectorySource => t.source = source_of(real as i32).ok_or_else(|| bad_start(&v.name))?,
                Binding::TrajectoryQStart(i) => t.q_start[i] = real,
                Binding::TrajectoryQGoal(i) => t.q_goal[i] = real,
                Binding::TrajectoryMotionTime => t.motion_time = real,
                Binding::TrajectoryHoldTime => t.hold_time = real,
                Binding::TrajectoryAmplitude(i) => t.amplitude[i] = real,
                Binding::TrajectoryFrequency => t.frequency = real,
                Binding::TrajectoryDuration => t.duration = real,
                _ => {}
            }
        }
        let kin_ws = Workspace::new(&model);
        let tip = model.tip_frame();
        let task =
            TaskReference { x: Vector3::zeros(), xd: Vector3::zeros(), xdd: Vector3::zeros(), orientation: None };
        let z = vec![0.0; n];
        Ok(Self {
            gains_file,
            start_rate_hz: rate_hz,
            params: start.clone(),
            clock: Clock::new(start.period),
            start,
            inputs: start_inputs.clone(),
            start_inputs,
            controller: None,
            trajectory: None,
            kin_ws,
            tip,
            task,
            q_ref: z.clone(),
            qd_ref: z.clone(),
            qdd_ref: z,
            preview_valid: false,
            preview: zero_outputs(n),
            held: zero_outputs(n),
            started: false,
            stale: true,
            model,
        })
    }

    /// Joints.
    pub fn n(&self) -> usize {
        self.model.nv()
    }

    /// The arm's model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The parameters as set.
    pub fn params(&self) -> &ControllerParameters {
        &self.params
    }

    /// The configured controller (after initialization).
    pub fn controller(&self) -> Option<&Controller> {
        self.controller.as_ref()
    }

    /// The clock.
    pub fn clock(&self) -> &Clock {
        &self.clock
    }

    /// `fmi2SetupExperiment`.
    pub fn setup_experiment(&mut self, t0: f64, stop: Option<f64>) -> Answer {
        self.clock.setup(t0, stop)
    }

    /// The control rate the controller is configured with (Hz).
    fn rate_hz(&self) -> f64 {
        if self.params.period.to_bits() == self.start.period.to_bits() {
            self.start_rate_hz
        } else {
            1.0 / self.params.period
        }
    }

    /// `fmi2ExitInitializationMode`: configures the controller from the parameters (may allocate):
    /// [`ControllerSetup::config`] (defaults, then the gains file), the gain entries set through
    /// [`ParamSet::set_entry`](rmc_core::control::params::ParamSet::set_entry), then [`Controller::configure`] on [`controller_model`], as
    /// [`ControllerSetup::build`] does.
    pub fn exit_initialization(&mut self) -> Answer {
        if self.stale || self.controller.is_none() {
            self.configure()?;
        }
        Ok(())
    }

    /// Configures the controller from the current parameters (see
    /// [`exit_initialization`](Self::exit_initialization)); also run when an output is read in
    /// Initialization Mode, so that `tau` is there for an importer that asks before leaving it.
    fn configure(&mut self) -> Answer {
        let n = self.n();
        let p = &self.params;
        let mut setup = ControllerSetup::new(p.law, self.rate_hz());
        (setup.model_error, setup.payload_estimate, setup.gains) =
            (p.model_error, p.payload_estimate, self.gains_file.clone());
        let mut config = setup.config(n, None)?;
        for (e, v) in &p.gains {
            if e.table == COMMON_TABLE {
                config.common.set_entry(&e.key, e.index, *v)?;
            } else if e.table == p.law.table() {
                config.params.set_entry(&e.key, e.index, *v)?;
            }
        }
        let controller =
            Controller::configure(&controller_model(&self.model, p.model_error, p.payload_estimate)?, &config)?;
        let t = &p.trajectory;
        self.trajectory = match t.source {
            TrajectorySource::External => None,
            TrajectorySource::Quintic => Some(
                Sequence::new(vec![
                    Quintic::new(&t.q_start, &t.q_goal, t.motion_time)?.into(),
                    Hold::new(&t.q_goal, t.hold_time)?.into(),
                ])?
                .into(),
            ),
            TrajectorySource::Sine => Some(Sine::new(&t.q_start, &t.amplitude, t.frequency, t.duration)?.into()),
        };
        self.kin_ws = Workspace::new(controller.model());
        self.tip = controller.model().tip_frame();
        let period = controller.period();
        self.controller = Some(controller);
        if self.clock.period.to_bits() != period.to_bits() {
            let (t0, stop) = (self.clock.t0, self.clock.stop);
            self.clock = Clock::new(period);
            self.clock.setup(t0, stop)?;
        }
        self.preview_valid = false;
        self.started = false;
        self.stale = false;
        Ok(())
    }

    /// The reference of tick `k` into `q_ref`, `qd_ref`, `qdd_ref` (and the task reference).
    fn reference(&mut self, k: u64) -> Answer {
        match &self.trajectory {
            Some(traj) => {
                let period = self.clock.period;
                traj.sample_into(k as f64 * period, &mut self.q_ref, &mut self.qd_ref, &mut self.qdd_ref);
            }
            None => {
                self.q_ref.copy_from_slice(&self.inputs[Signal::QRef.slot()]);
                self.qd_ref.copy_from_slice(&self.inputs[Signal::QdRef.slot()]);
                self.qdd_ref.copy_from_slice(&self.inputs[Signal::QddRef.slot()]);
            }
        }
        let controller = self.controller.as_ref().ok_or_else(|| Refusal::error("the controller is not configured"))?;
        if controller.kind().space() == Space::Task {
            if self.params.use_x_ref && self.trajectory.is_none() {
                let v = |s: Signal| Vector3::from_column_slice(&self.inputs[s.slot()]);
                self.task.x = v(Signal::XRef);
                self.task.xd = v(Signal::XdRef);
                self.task.xdd = v(Signal::XddRef);
                self.task.orientation = None;
            } else {
                task_reference_from_joints(
                    controller.model(),
                    &mut self.kin_ws,
                    self.tip,
                    &self.q_ref,
                    &self.qd_ref,
                    &self.qdd_ref,
                    &mut self.task,
                )?;
            }
        }
        Ok(())
    }

    /// Runs tick `k`: with `commit`, [`Controller::step`] into the held command; else
    /// [`Controller::output`] into the preview, the controller's state unchanged (before the first tick the
    /// preview's activation is undone).
    ///
    /// Real-time: allocation-free from the second tick on (activation may allocate).
    fn tick(&mut self, k: u64, commit: bool) -> Answer {
        self.reference(k)?;
        let controller = self.controller.as_mut().ok_or_else(|| Refusal::error("the controller is not configured"))?;
        let task_space = controller.kind().space() == Space::Task;
        let input = Input {
            q: &self.inputs[Signal::Q.slot()],
            qd: &self.inputs[Signal::Qd.slot()],
            q_ref: &self.q_ref,
            qd_ref: &self.qd_ref,
            qdd_ref: &self.qdd_ref,
            task: if task_space { Some(&self.task) } else { None },
        };
        let before = (!self.started && !commit).then(|| controller.state().clone());
        if !self.started {
            controller.activate(&input)?;
        }
        let out = if commit { controller.step(&input)? } else { controller.output(&input)? };
        let dst = if commit { &mut self.held } else { &mut self.preview };
        dst.tau.copy_from_slice(out.tau.as_slice());
        (dst.e_norm, dst.lyapunov, dst.saturated) = (out.e_norm, out.lyapunov, out.saturated_count);
        if let Some(s) = before {
            controller.restore(s)?;
        }
        if commit {
            self.started = true;
        }
        Ok(())
    }

    /// The outputs at the FMU's time: the tick due now (computed once per input change), or the held
    /// command between grid points.
    pub fn outputs(&mut self) -> Answer<&Outputs> {
        if self.stale || self.controller.is_none() {
            self.configure()?;
        }
        if !self.clock.on_grid() {
            return Ok(&self.held);
        }
        if !self.preview_valid {
            self.tick(self.clock.next_tick, false)?;
            self.preview_valid = true;
        }
        Ok(&self.preview)
    }

    /// `fmi2DoStep(t, h)`: runs the grid ticks in `[t, t + h)` with the inputs held.
    ///
    /// Real-time: allocation-free from the second tick on.
    pub fn do_step(&mut self, t: f64, h: f64) -> Answer {
        self.clock.check_step(t, h)?;
        let ticks = self.clock.ticks_in(t, h);
        let first = self.clock.next_tick;
        for k in first..first + ticks {
            if let Err(e) = self.tick(k, true) {
                // the ticks before this one are committed; time stops at this grid point
                self.clock.advance(k - first, self.clock.grid(k));
                self.preview_valid = false;
                return Err(Refusal::error(format!("tick at t = {}: {}", self.clock.grid(k), e.message)));
            }
        }
        self.clock.advance(ticks, t + h);
        self.preview_valid = false;
        Ok(())
    }

    /// `fmi2Reset`: the start values, no controller.
    pub fn reset(&mut self) {
        self.stale = true;
        self.params = self.start.clone();
        self.inputs = self.start_inputs.clone();
        self.clock = Clock::new(self.start.period);
        self.controller = None;
        self.trajectory = None;
        self.preview_valid = false;
        self.held = zero_outputs(self.n());
        self.started = false;
    }

    /// The FMU state.
    pub fn snapshot(&self) -> ControllerSnapshot {
        ControllerSnapshot {
            params: self.params.clone(),
            inputs: self.inputs.clone(),
            clock: self.clock.clone(),
            configured: self.controller.is_some(),
            controller: self.controller.as_ref().map(|c| c.state().clone()),
            held: self.held.clone(),
            started: self.started,
        }
    }

    /// Restores an FMU state (reconfiguring when it was taken with other parameters).
    pub fn restore(&mut self, s: ControllerSnapshot) -> Answer {
        let n = self.n();
        if s.inputs.len() != Signal::ALL.len()
            || s.inputs.iter().zip(&self.start_inputs).any(|(a, b)| a.len() != b.len())
            || s.held.tau.len() != n
        {
            return Err(Refusal::error("FMU state of another arm (sizes differ)"));
        }
        let reconfigure = s.configured && (self.controller.is_none() || self.stale || s.params != self.params);
        let old = std::mem::replace(&mut self.params, s.params);
        if reconfigure {
            if let Err(e) = self.configure() {
                self.params = old;
                self.stale = true;
                return Err(e);
            }
        } else if !s.configured {
            self.controller = None;
            self.trajectory = None;
            self.stale = true;
        }
        if let (Some(c), Some(state)) = (self.controller.as_mut(), s.controller) {
            c.restore(state)?;
        }
        self.inputs = s.inputs;
        self.clock = s.clock;
        self.held = s.held;
        self.started = s.started;
        self.preview_valid = false;
        Ok(())
    }
}

fn law_of(value: i32) -> Option<LawKind> {
    enum_index(value, LawKind::ALL.len()).map(|k| LawKind::ALL[k])
}

fn source_of(value: i32) -> Option<TrajectorySource> {
    enum_index(value, TrajectorySource::ALL.len()).map(|k| TrajectorySource::ALL[k])
}

fn bad_start(name: &str) -> Refusal {
    Refusal::error(format!("{name}: the start value is not an item of its enumeration"))
}
