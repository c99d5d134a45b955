//! Motion control laws for a serial arm, with the lifecycle of ros2_controllers.
//!
//! | law (CLI name) | equation | file |
//! |---|---|---|
//! | [`pd-gravity`](pd_gravity) | `τ = ĝ(q) + K_P q̃ − K_D q̇` | `pd_gravity.rs` |
//! | [`computed-torque`](computed_torque) | `τ = M̂(q) (q̈_d + K_D q̃̇ + K_P q̃) + n̂(q, q̇)` | `computed_torque.rs` |
//! | [`pid`] | `τ = K_P q̃ + K_I ∫q̃ + K_D q̃̇ (+ ĝ(q))`, anti-windup | `pid.rs`, `antiwindup.rs` |
//! | [`pid-cascade`](pid_cascade) | per joint, motor side: `τ_m = C_A(C_V(C_P(q̃_m) + q̇_md − q̇_m) + q̈_md − â_m) + I q̈_md + F_m q̇_md` | `pid_cascade.rs`, `antiwindup.rs` |
//! | [`partial-computed-torque`](partial_computed_torque) | `τ = M̄ (q̈_d + K_D' q̃̇ + K_P' q̃) + ĝ(q)`, `M̄` constant diagonal | `partial_computed_torque.rs` |
//! | [`feedforward-computed-torque`](feedforward_computed_torque) | `τ = M̂(q_d) q̈_d + Ĉ(q_d, q̇_d) q̇_d + ĝ(q_d) + K_P q̃ + K_D q̃̇` | `feedforward_computed_torque.rs` |
//! | [`task-space-pd`](task_space_pd) | `τ = ĝ(q) + Jᵀ (K_P x̃ − K_D ẋ_e) + N τ_0` | `task_space_pd.rs` |
//! | [`task-space-id`](task_space_id) | `τ = M̂ q̈* + n̂`, `q̈* = J^# (ẍ_d + K_D x̃̇ + K_P x̃ − J̇ q̇) + N q̈_0` | `task_space_id.rs` |
//! | [`sliding-mode`](sliding_mode) | `τ = M̂(q) (q̈_d + K_D q̃̇ + K_P q̃ + w) + n̂`, `w = ρ z / max(‖z‖, ε)`, `z = DᵀQξ` | `sliding_mode.rs` |
//! | [`adaptive`] | `τ = Y(q, q̇, q̇_r, q̈_r) π̂ + K_D s`, `π̂̇ = K_π⁻¹ Yᵀ s`, `s = q̃̇ + Λ q̃` | `adaptive.rs` |
//!
//! (`q̃ = q_d − q`; `x̃ = x_d − x_e` of the tip frame.) Every law runs inside one [`Controller`], which owns the controller's model (which
//! may be wrong on purpose: `--model-error`), a [`Workspace`], the law's configured parameters and the
//! serializable [`ControllerState`]:
//!
//! - [`Controller::configure`] (may allocate): the model, the rate, the parameters (explicit ones from a
//!   gains file or an FMU, the rest derived from `omega_n`, `zeta` and the sample time, see
//!   [`defaults`]).
//! - [`Controller::activate`] from the measured state: integrators, filters and observers start from it
//!   (bumpless).
//! - [`Controller::output`]: the command `τ` for the current inputs and state; changes no state (an FMU
//!   importer may read `τ` many times).
//! - [`Controller::commit`]: advances integrators, filters and estimates by exactly one control tick.
//!   [`Controller::step`] is `output` then `commit` in one call (the same numbers, computed once).
//! - [`Controller::deactivate`].
//!
//! `output`, `commit` and `step` are real-time: allocation-free, no locks, no I/O (checked by
//! `core/tests/control_alloc.rs` and, with every `[common]` option, `core/tests/control_practice.rs`).
//!
//! Around every law the controller runs the common layer ([`common`], the `[common]` table): velocity
//! estimation before the law ([`estimator`]), gain-scheduling factors for PD-type laws ([`scheduling`]),
//! friction feedforward, soft limits and the torque limit after it ([`limits`]).

pub mod adaptive;
pub mod antiwindup;
pub mod common;
pub mod computed_torque;
pub mod defaults;
pub mod estimator;
pub mod feedforward_computed_torque;
pub mod limits;
pub mod lyapunov;
pub mod params;
pub mod partial_computed_torque;
pub mod pd_gravity;
pub mod pid;
pub mod pid_cascade;
pub mod scheduling;
pub mod setup;
pub mod sliding_mode;
pub mod task;
pub mod task_space_id;
pub mod task_space_pd;

use crate::error::{check_finite, check_len, Error, Result};
use crate::model::Model;
use crate::workspace::Workspace;
use common::{Common, CommonState, COMMON_PARAMS, COMMON_TABLE};
use nalgebra::{DVector, UnitQuaternion, Vector3};
use params::{GainsFile, ParamSet, ParamSpec};
use serde::{Deserialize, Serialize};

/// `xᵀ A x` without allocating.
///
/// Real-time: allocation-free.
#[inline]
pub fn quadratic_form(a: &nalgebra::DMatrix<f64>, x: &DVector<f64>) -> f64 {
    let n = x.len();
    let mut s = 0.0;
    for j in 0..n {
        let mut col = 0.0;
        for i in 0..n {
            col += a[(i, j)] * x[i];
        }
        s += col * x[j];
    }
    s
}

/// Whether a law tracks a joint-space or a task-space reference.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Space {
    /// `(q_d, q̇_d, q̈_d)`.
    Joint,
    /// `(x_d, ẋ_d, ẍ_d)` of the tip frame (falls back to the forward kinematics of the joint reference).
    Task,
}

/// An orientation reference: attitude, angular velocity and acceleration in the world frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrientationReference {
    /// `R_d` as a unit quaternion.
    pub rotation: UnitQuaternion<f64>,
    /// `ω_d` (rad/s, world).
    pub angular_velocity: Vector3<f64>,
    /// `ω̇_d` (rad/s², world).
    pub angular_acceleration: Vector3<f64>,
}

/// A task-space reference of the tip frame (world coordinates).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskReference {
    /// `x_d` (m).
    pub x: Vector3<f64>,
    /// `ẋ_d` (m/s).
    pub xd: Vector3<f64>,
    /// `ẍ_d` (m/s²).
    pub xdd: Vector3<f64>,
    /// Orientation, used when the law tracks position and orientation.
    pub orientation: Option<OrientationReference>,
}

/// What a controller reads at one control tick.
#[derive(Clone, Copy, Debug)]
pub struct Input<'a> {
    /// Measured joint positions (rad / m).
    pub q: &'a [f64],
    /// Measured joint velocities (rad/s / m/s); when a velocity estimator is configured, used only as the
    /// estimate's initial value at activation (pass zeros when there is no measurement).
    pub qd: &'a [f64],
    /// `q_d`.
    pub q_ref: &'a [f64],
    /// `q̇_d`.
    pub qd_ref: &'a [f64],
    /// `q̈_d`.
    pub qdd_ref: &'a [f64],
    /// Task-space reference for the task-space laws; `None`: the forward kinematics of the joint
    /// reference.
    pub task: Option<&'a TaskReference>,
}

/// What a controller computes at one tick (preallocated inside the [`Controller`]).
#[derive(Clone, Debug)]
pub struct Output {
    /// The command after limits (N·m / N).
    pub tau: DVector<f64>,
    /// The command before the limits: the law's, plus the friction feedforward when the common layer adds
    /// it (`tau_friction`). `tau − tau_law` is everything the limits changed (acceleration limit, soft
    /// limits, torque limit): anti-windup reads it.
    pub tau_law: DVector<f64>,
    /// The friction feedforward included in `tau_law` (N·m / N; zeros when off).
    pub tau_friction: DVector<f64>,
    /// The soft limits' torques added to `tau_law` before the torque limit: soft stops and the
    /// velocity/acceleration-limit correction (N·m / N).
    pub tau_soft: DVector<f64>,
    /// The joint velocity the law used (measured or estimated).
    pub qd: DVector<f64>,
    /// Per joint: whether the torque limit clipped the command.
    pub saturated: Vec<bool>,
    /// Number of saturated joints.
    pub saturated_count: usize,
    /// Norm of the tracking error (rad for joint-space laws, m for task-space laws).
    pub e_norm: f64,
    /// Lyapunov function value where the theory gives one (NaN elsewhere).
    pub lyapunov: f64,
    /// A law's sliding variable or filtered error (`s` of Slotine–Li, `z` of sliding mode); zeros
    /// when the law has none.
    pub sliding: DVector<f64>,
}

impl Output {
    /// An output for `n` joints, all zero.
    pub fn new(n: usize) -> Self {
        Self {
            tau: DVector::zeros(n),
            tau_law: DVector::zeros(n),
            tau_friction: DVector::zeros(n),
            tau_soft: DVector::zeros(n),
            qd: DVector::zeros(n),
            saturated: vec![false; n],
            saturated_count: 0,
            e_norm: 0.0,
            lyapunov: f64::NAN,
            sliding: DVector::zeros(n),
        }
    }
}

/// What a law gets at configure time.
#[derive(Clone, Debug)]
pub struct Setup<'a> {
    /// The controller's model (the one it believes; may differ from the plant).
    pub model: &'a Model,
    /// Control period `T` (s).
    pub period: f64,
    /// A trajectory known in advance, for laws that precompute along it (feedforward computed torque).
    pub trajectory: Option<&'a crate::control::KnownTrajectory>,
    /// Whether the common layer hands the law the gain-scheduling factors [`Ctx::schedule`] (`[common]
    /// gain_scheduling`): a law that applies them sizes its default gains for the scheduled loop.
    pub gain_scheduling: bool,
}

/// A trajectory known in advance, sampled at every control tick `k` (`t = k T`): `q_d`, `q̇_d`, `q̈_d`
/// stacked by tick.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct KnownTrajectory {
    /// `q_d` per tick.
    pub q: Vec<Vec<f64>>,
    /// `q̇_d` per tick.
    pub qd: Vec<Vec<f64>>,
    /// `q̈_d` per tick.
    pub qdd: Vec<Vec<f64>>,
}

/// What a law gets at each tick besides its state and input.
pub struct Ctx<'a> {
    /// The controller's model.
    pub model: &'a Model,
    /// Scratch workspace for the dynamics algorithms.
    pub ws: &'a mut Workspace,
    /// Control period `T` (s).
    pub period: f64,
    /// Ticks committed since activation (`t − t_activate = tick · T`).
    pub tick: u64,
    /// Gain-scheduling factors `s_i(q) = min(1, c m_i(q)/M̄_ii)` of this tick ([`scheduling`]: `m_i` the
    /// apparent inertia) when `[common] gain_scheduling` is on, else `None`. PD-type laws multiply their
    /// `K_P`, `K_D` by them.
    pub schedule: Option<&'a DVector<f64>>,
}

/// One control law. Parameters are declared in [`ControlLaw::PARAMS`]; configuration resolves them
/// into the law's typed gains. The law's own evolving state is [`ControlLaw::State`] (serde), kept by the
/// [`Controller`]; the law struct itself holds only parameters and scratch.
pub trait ControlLaw: Sized + Clone + std::fmt::Debug + Send {
    /// Serializable evolving state (integrators, estimates).
    type State: Clone + std::fmt::Debug + PartialEq + Serialize + for<'de> Deserialize<'de> + Send;
    /// CLI name (`pd-gravity`).
    const NAME: &'static str;
    /// Gains-file table and FMU prefix (`pd_gravity`).
    const TABLE: &'static str;
    /// Declared parameters.
    const PARAMS: &'static [ParamSpec];
    /// Joint- or task-space reference.
    const SPACE: Space;
    /// One-line description.
    const SUMMARY: &'static str;

    /// Resolves the parameters (explicit or derived) and preallocates scratch. May allocate.
    fn configure(setup: &Setup, params: &mut ParamSet) -> Result<Self>;
    /// The state at activation from the measured state (bumpless). May allocate.
    fn activate(&mut self, ctx: &mut Ctx, input: &Input, qd: &DVector<f64>) -> Result<Self::State>;
    /// The state at a re-activation, given the law's state from before (kept across
    /// [`Controller::deactivate`], or restored with [`Controller::restore`]). Default: a fresh
    /// [`activate`](Self::activate) (integrators and filters restart bumpless); a law whose state is
    /// learned (an adaptive estimate) keeps it. May allocate.
    fn reactivate(
        &mut self,
        ctx: &mut Ctx,
        input: &Input,
        qd: &DVector<f64>,
        previous: Self::State,
    ) -> Result<Self::State> {
        let _ = previous;
        self.activate(ctx, input, qd)
    }
    /// Writes `out.tau_law` (and diagnostics) for the input; `qd` is the velocity to use (`out.qd`).
    /// Changes no state. Real-time: allocation-free.
    fn output(&mut self, ctx: &mut Ctx, state: &Self::State, input: &Input, out: &mut Output) -> Result<()>;
    /// Advances the state by one tick, given the output just computed for this input (its `tau` is
    /// after the limits). Real-time: allocation-free.
    fn commit(&mut self, ctx: &mut Ctx, state: &mut Self::State, input: &Input, out: &Output) -> Result<()>;
}

macro_rules! laws {
    ($($variant:ident => $ty:ty),* $(,)?) => {
        /// Every control law rmc has.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
        pub enum LawKind { $(
            #[doc = concat!("[`", stringify!($ty), "`]")]
            $variant
        ),* }

        impl LawKind {
            /// Every law, in the order of the docs.
            pub const ALL: &'static [LawKind] = &[$(LawKind::$variant),*];
            /// CLI name.
            pub fn name(self) -> &'static str { match self { $(LawKind::$variant => <$ty>::NAME),* } }
            /// Gains-file table.
            pub fn table(self) -> &'static str { match self { $(LawKind::$variant => <$ty>::TABLE),* } }
            /// Declared parameters.
            pub fn params(self) -> &'static [ParamSpec] { match self { $(LawKind::$variant => <$ty>::PARAMS),* } }
            /// Joint or task space.
            pub fn space(self) -> Space { match self { $(LawKind::$variant => <$ty>::SPACE),* } }
            /// One-line description.
            pub fn summary(self) -> &'static str { match self { $(LawKind::$variant => <$ty>::SUMMARY),* } }
        }

        #[derive(Clone, Debug)]
        enum Law { $($variant($ty)),* }

        /// The evolving state of the configured law.
        #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
        pub enum LawState { $(
            #[doc = concat!("State of [`", stringify!($ty), "`]")]
            $variant(<$ty as ControlLaw>::State)
        ),* }

        impl Law {
            fn configure(kind: LawKind, setup: &Setup, params: &mut ParamSet) -> Result<Self> {
                Ok(match kind { $(LawKind::$variant => Law::$variant(<$ty>::configure(setup, params)?)),* })
            }
            fn kind(&self) -> LawKind { match self { $(Law::$variant(_) => LawKind::$variant),* } }
            fn activate(&mut self, ctx: &mut Ctx, input: &Input, qd: &DVector<f64>, previous: Option<LawState>) -> Result<LawState> {
                Ok(match (self, previous) {
                    $((Law::$variant(l), Some(LawState::$variant(s))) => LawState::$variant(l.reactivate(ctx, input, qd, s)?),)*
                    $((Law::$variant(l), _) => LawState::$variant(l.activate(ctx, input, qd)?),)*
                })
            }
            fn output(&mut self, ctx: &mut Ctx, state: &LawState, input: &Input, out: &mut Output) -> Result<()> {
                match (self, state) {
                    $((Law::$variant(l), LawState::$variant(s)) => l.output(ctx, s, input, out),)*
                    #[allow(unreachable_patterns)]
                    _ => Err(Error::Lifecycle { call: "output", state: "holding the state of another law" }),
                }
            }
            fn commit(&mut self, ctx: &mut Ctx, state: &mut LawState, input: &Input, out: &Output) -> Result<()> {
                match (self, state) {
                    $((Law::$variant(l), LawState::$variant(s)) => l.commit(ctx, s, input, out),)*
                    #[allow(unreachable_patterns)]
                    _ => Err(Error::Lifecycle { call: "commit", state: "holding the state of another law" }),
                }
            }
        }
    };
}

laws! {
    PdGravity => pd_gravity::PdGravity,
    ComputedTorque => computed_torque::ComputedTorque,
    Pid => pid::Pid,
    PidCascade => pid_cascade::PidCascade,
    PartialComputedTorque => partial_computed_torque::PartialComputedTorque,
    FeedforwardComputedTorque => feedforward_computed_torque::FeedforwardComputedTorque,
    TaskSpacePd => task_space_pd::TaskSpacePd,
    TaskSpaceId => task_space_id::TaskSpaceId,
    SlidingMode => sliding_mode::SlidingMode,
    Adaptive => adaptive::Adaptive,
}

impl LawKind {
    /// The law with this CLI name (`computed-torque`) or table name (`computed_torque`).
    pub fn from_name(name: &str) -> Result<Self> {
        Self::ALL.iter().copied().find(|k| k.name() == name || k.table() == name).ok_or_else(|| {
            Error::UnknownController {
                name: name.to_string(),
                known: Self::ALL.iter().map(|k| k.name()).collect::<Vec<_>>().join(", "),
            }
        })
    }
}

/// The serializable state of a [`Controller`]: restore it with [`Controller::restore`] into a controller
/// configured the same way, and it continues bit for bit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControllerState {
    /// The law this state belongs to.
    pub law_kind: LawKind,
    /// Whether the controller is active.
    pub active: bool,
    /// Ticks committed since activation.
    pub tick: u64,
    /// The law's state (`None` before the first activation).
    pub law: Option<LawState>,
    /// The common layer's state (velocity estimator; `None` before the first activation).
    pub common: Option<CommonState>,
}

/// What to build a [`Controller`] from.
#[derive(Clone, Debug)]
pub struct ControllerConfig {
    /// Which law.
    pub law: LawKind,
    /// Control rate (Hz); `T = 1 / rate`.
    pub rate_hz: f64,
    /// The law's explicit parameters (the rest are derived).
    pub params: ParamSet,
    /// The explicit parameters of the common layer (the `[common]` table, [`COMMON_PARAMS`]).
    pub common: ParamSet,
    /// A trajectory known in advance (feedforward computed torque precomputes along it).
    pub trajectory: Option<KnownTrajectory>,
}

impl ControllerConfig {
    /// The defaults for `law` on an arm of `n` joints at `rate_hz`.
    pub fn new(law: LawKind, n: usize, rate_hz: f64) -> Self {
        Self {
            law,
            rate_hz,
            params: ParamSet::new(law.table(), law.params(), n),
            common: ParamSet::new(COMMON_TABLE, COMMON_PARAMS, n),
            trajectory: None,
        }
    }

    /// Reads the law's table and the `[common]` table of a gains file (other laws' tables are ignored
    /// here; see [`check_gains_file`]).
    pub fn with_gains(mut self, gains: &GainsFile) -> Result<Self> {
        if let Some(t) = gains.section(self.law.table()) {
            self.params.read_toml(t)?;
        }
        if let Some(t) = gains.section(COMMON_TABLE) {
            self.common.read_toml(t)?;
        }
        Ok(self)
    }
}

/// Every table of a gains file must name a law (or `common`).
pub fn check_gains_file(gains: &GainsFile) -> Result<()> {
    for name in gains.table_names() {
        if name != COMMON_TABLE && LawKind::from_name(name).is_err() {
            return Err(Error::GainsFile {
                message: format!(
                    "unknown table [{name}] (known: {}, common)",
                    LawKind::ALL.iter().map(|k| k.table()).collect::<Vec<_>>().join(", ")
                ),
            });
        }
    }
    Ok(())
}

/// A configured control law with its model, workspace and state.
#[derive(Clone, Debug)]
pub struct Controller {
    model: Model,
    ws: Workspace,
    law: Law,
    params: ParamSet,
    common: Common,
    common_params: ParamSet,
    period: f64,
    state: ControllerState,
    out: Output,
}

impl Controller {
    /// Configures `config.law` for `model` (the controller's model). May allocate.
    pub fn configure(model: &Model, config: &ControllerConfig) -> Result<Self> {
        if !(config.rate_hz > 0.0 && config.rate_hz.is_finite()) {
            return Err(Error::InvalidParameter {
                name: "rate".into(),
                value: config.rate_hz,
                reason: "must be finite and > 0 Hz".into(),
            });
        }
        let period = 1.0 / config.rate_hz;
        // the common layer first: the law's default gains depend on whether it is scheduled
        let mut common_params = config.common.clone();
        let common = Common::configure(model, period, config.law, &mut common_params)?;
        let mut params = config.params.clone();
        let setup =
            Setup { model, period, trajectory: config.trajectory.as_ref(), gain_scheduling: common.gain_scheduling };
        let law = Law::configure(config.law, &setup, &mut params)?;
        let n = model.nv();
        Ok(Self {
            model: model.clone(),
            ws: Workspace::new(model),
            law,
            params,
            common,
            common_params,
            period,
            state: ControllerState { law_kind: config.law, active: false, tick: 0, law: None, common: None },
            out: Output::new(n),
        })
    }

    /// Which law.
    pub fn kind(&self) -> LawKind {
        self.law.kind()
    }

    /// The controller's model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Control period (s).
    pub fn period(&self) -> f64 {
        self.period
    }

    /// The parameters with the values in use (explicit or derived).
    pub fn params(&self) -> &ParamSet {
        &self.params
    }

    /// The `[common]` parameters with the values in use (explicit or derived).
    pub fn common_params(&self) -> &ParamSet {
        &self.common_params
    }

    /// The configured common layer (estimator, friction feedforward, limits, scheduling).
    pub fn common(&self) -> &Common {
        &self.common
    }

    /// The state (serialize it to save the controller).
    pub fn state(&self) -> &ControllerState {
        &self.state
    }

    /// The last output computed.
    pub fn last_output(&self) -> &Output {
        &self.out
    }

    /// Restores a saved state (same law, same configuration); checked for kind.
    pub fn restore(&mut self, state: ControllerState) -> Result<()> {
        if state.law_kind != self.kind() {
            return Err(Error::Lifecycle { call: "restore", state: "given the state of another law" });
        }
        if state.active && (state.law.is_none() || state.common.is_none()) {
            return Err(Error::Lifecycle {
                call: "restore",
                state: "given an active state without law or common state",
            });
        }
        if let Some(c) = &state.common {
            self.common.check_state(c, self.model.nv())?;
        }
        self.state = state;
        Ok(())
    }

    fn check_input(&self, input: &Input) -> Result<()> {
        let n = self.model.nv();
        for (what, v) in [
            ("q", input.q),
            ("qd", input.qd),
            ("q_ref", input.q_ref),
            ("qd_ref", input.qd_ref),
            ("qdd_ref", input.qdd_ref),
        ] {
            check_len(what, v, n)?;
            check_finite(what, v)?;
        }
        if let Some(t) = input.task {
            for (what, v) in [("x_ref", &t.x), ("xd_ref", &t.xd), ("xdd_ref", &t.xdd)] {
                check_finite(what, v.as_slice())?;
            }
        }
        Ok(())
    }

    /// Starts the controller from the measured state (bumpless). A law state from before (an earlier
    /// activation, or [`restore`](Self::restore)) goes to the law's [`ControlLaw::reactivate`]. May
    /// allocate.
    pub fn activate(&mut self, input: &Input) -> Result<()> {
        self.check_input(input)?;
        // the estimate starts at the measured velocity: the law's activation sees what its first output will
        self.out.qd.copy_from_slice(input.qd);
        let c = self.common.activate(&self.model, &mut self.ws, input)?;
        let mut ctx = Ctx { model: &self.model, ws: &mut self.ws, period: self.period, tick: 0, schedule: None };
        let s = self.law.activate(&mut ctx, input, &self.out.qd, self.state.law.clone())?;
        self.state = ControllerState { law_kind: self.kind(), active: true, tick: 0, law: Some(s), common: Some(c) };
        Ok(())
    }

    /// Stops the controller; its state is kept for inspection.
    pub fn deactivate(&mut self) {
        self.state.active = false;
    }

    /// The command for `input` in the current state; changes no state.
    ///
    /// Real-time: allocation-free.
    pub fn output(&mut self, input: &Input) -> Result<&Output> {
        self.compute(input)?;
        Ok(&self.out)
    }

    fn compute(&mut self, input: &Input) -> Result<()> {
        if !self.state.active {
            return Err(Error::Lifecycle { call: "output", state: "inactive (call activate first)" });
        }
        self.check_input(input)?;
        let state = self.state.law.as_ref().ok_or(Error::Lifecycle { call: "output", state: "without law state" })?;
        let common =
            self.state.common.as_ref().ok_or(Error::Lifecycle { call: "output", state: "without common state" })?;
        self.out.lyapunov = f64::NAN;
        self.out.sliding.fill(0.0);
        self.common.before_law(&self.model, &mut self.ws, common, input, &mut self.out)?;
        let mut ctx = Ctx {
            model: &self.model,
            ws: &mut self.ws,
            period: self.period,
            tick: self.state.tick,
            schedule: self.common.schedule(),
        };
        self.law.output(&mut ctx, state, input, &mut self.out)?;
        if let Some(i) = self.out.tau_law.iter().position(|t| !t.is_finite()) {
            return Err(Error::Control {
                law: self.law.kind().name(),
                reason: format!("non-finite torque at joint {}", i + 1),
            });
        }
        self.common.after_law(&self.model, &mut self.ws, input, &mut self.out)?;
        if let Some(i) = self.out.tau.iter().position(|t| !t.is_finite()) {
            return Err(Error::Control {
                law: "common layer",
                reason: format!("non-finite torque at joint {} after the limits", i + 1),
            });
        }
        Ok(())
    }

    /// Advances integrators, filters and estimates by one tick for `input` (the output is recomputed
    /// from the same state and input, so it equals what [`output`](Self::output) returned).
    ///
    /// Real-time: allocation-free.
    pub fn commit(&mut self, input: &Input) -> Result<()> {
        self.compute(input)?;
        self.advance(input)
    }

    /// [`output`](Self::output) then [`commit`](Self::commit), computing once. Returns the output.
    ///
    /// Real-time: allocation-free.
    pub fn step(&mut self, input: &Input) -> Result<&Output> {
        self.compute(input)?;
        self.advance(input)?;
        Ok(&self.out)
    }

    fn advance(&mut self, input: &Input) -> Result<()> {
        let schedule = self.common.schedule();
        let mut ctx =
            Ctx { model: &self.model, ws: &mut self.ws, period: self.period, tick: self.state.tick, schedule };
        let state = self.state.law.as_mut().ok_or(Error::Lifecycle { call: "commit", state: "without law state" })?;
        let common =
            self.state.common.as_mut().ok_or(Error::Lifecycle { call: "commit", state: "without common state" })?;
        // The output for this input was computed just before, so a law's commit only integrates, and the
        // estimator stores the estimate computed for this input.
        self.law.commit(&mut ctx, state, input, &self.out)?;
        self.common.commit(common, input, &self.out)?;
        self.state.tick += 1;
        Ok(())
    }
}
