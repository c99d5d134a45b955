//! Scaling a built-in run down until the arm can follow it: the torque the model needs along the
//! trajectory within its effort limits, the velocity within its velocity limits.
//!
//! For a family `q_c(t)` of trajectories whose motion is scaled by `c ∈ [0, 1]` (the amplitude of the
//! sine and the excitation, the step of the quintic; [`DefaultRun::sine_scaled`] and the others), the
//! required torque is sampled every [`SAMPLE_STEP`] along `q_c`:
//!
//! `τ_req(t) = M(q) q̈ + C(q, q̇) q̇ + g(q) + diag(armature) q̈ + τ_f(q̇)` (one RNEA call plus the drive
//! terms the model has; `τ_f` the friction model of [`crate::Friction`]),
//!
//! and the ratios `r_i(c) = max_t max(|τ_req,i| / (μ τ_max,i), |q̇_i| / (μ v_max,i))` with the margin
//! `μ = ` [`LIMIT_MARGIN`] (the feedback needs the rest: model error, a payload, the transient). The
//! largest `c ≤ 1` with `max_i r_i(c) ≤ 1` is found by bisection (the ratios grow with `c`: the dynamic
//! terms as `c` and `c²`, gravity through the configuration's excursion), to 1e-4. A joint whose ratio
//! exceeds 1 already at `c = 0` (holding `q_start` against gravity needs more than `μ τ_max`) cannot be
//! helped by scaling: it is left out of the search and reported ([`Fit::unreachable`]), and the run will
//! saturate there. Joints without a finite limit take no part.
//!
//! Sampling: between samples `10 ms` apart the torque of the built-in runs (≤ 0.75 Hz) changes by at most
//! a few 0.1 % of its amplitude, inside the margin. The acceleration limits of a robot file are the
//! controller's (`[common] acceleration_limit`) and not checked here.

use super::{DefaultRun, JointTrajectory};
use crate::error::Result;
use crate::model::Model;
use crate::rnea;
use crate::workspace::Workspace;

/// Fraction `μ` of a joint's effort and velocity limits a built-in run may ask for.
pub const LIMIT_MARGIN: f64 = 0.8;
/// The smallest scale an effort limit may impose: a joint that would shrink the run further (its
/// budget is taken by holding itself against gravity, a gripper on a moving arm) is left to saturate.
pub const MIN_SCALE: f64 = 0.25;
/// Sample step of the required torque (s).
pub const SAMPLE_STEP: f64 = 0.01;

/// Which limit bounds a scaled run.
#[derive(Clone, Debug, PartialEq)]
pub enum Limit {
    /// `μ τ_max` (N·m or N).
    Effort {
        /// The required torque's peak at `c = 1` (N·m or N).
        required: f64,
        /// The effort limit `τ_max` (N·m or N).
        limit: f64,
    },
    /// `μ v_max` (rad/s or m/s).
    Velocity {
        /// The velocity's peak at `c = 1`.
        required: f64,
        /// The velocity limit `v_max`.
        limit: f64,
    },
}

/// A joint whose effort limit the run cannot respect at any scale.
#[derive(Clone, Debug, PartialEq)]
pub struct Unreachable {
    /// Joint index.
    pub joint: usize,
    /// `|τ_req|` at `c = 0` (holding the start against gravity; N·m or N); NaN when `at_rest` is false.
    pub required: f64,
    /// The effort limit `τ_max`.
    pub limit: f64,
    /// `true`: even holding the start needs more than `μ τ_max`; `false`: respecting it would shrink the
    /// run below [`MIN_SCALE`].
    pub at_rest: bool,
}

/// A built-in run fitted to the limits.
#[derive(Clone, Debug, PartialEq)]
pub struct Fit {
    /// The trajectory at the chosen scale.
    pub trajectory: JointTrajectory,
    /// The scale `c ∈ [0, 1]` (1: unchanged).
    pub scale: f64,
    /// The joint and limit that bound `c` when `c < 1`.
    pub limiting: Option<(usize, Limit)>,
    /// Joints that need more than `μ τ_max` even at rest at the start.
    pub unreachable: Vec<Unreachable>,
}

impl Fit {
    /// The `note:` lines the CLI prints (without the prefix), naming the joints with `names`; empty
    /// when the run is unchanged and every joint can hold it.
    pub fn notes(&self, what: &str, model: &Model) -> Vec<String> {
        let name = |i: usize| model.joints()[i].name().to_string();
        let unit = |i: usize| match model.joints()[i].kind() {
            crate::JointKind::Revolute => ("N.m", "rad/s"),
            crate::JointKind::Prismatic => ("N", "m/s"),
        };
        let mut notes = Vec::new();
        let pct = (100.0 * LIMIT_MARGIN).round();
        if let Some((j, limit)) = &self.limiting {
            let (tu, vu) = unit(*j);
            let why = match limit {
                Limit::Effort { required, limit } => format!(
                    "joint {} would need {required:.3} {tu} (sampled M(q) q̈ + C q̇ + g(q) + armature q̈ + friction), more than {pct} % of its effort limit {limit} {tu}",
                    name(*j)
                ),
                Limit::Velocity { required, limit } => format!(
                    "joint {} would reach {required:.3} {vu}, more than {pct} % of its velocity limit {limit} {vu}",
                    name(*j)
                ),
            };
            notes.push(format!(
                "{what}: motion scaled to {:.1} % of the built-in run: at full size {why}",
                100.0 * self.scale
            ));
        }
        for u in &self.unreachable {
            let (tu, _) = unit(u.joint);
            notes.push(if u.at_rest {
                format!(
                    "{what}: joint {} needs {:.3} {tu} to hold the start position against gravity, more than {pct} % of its effort limit {} {tu}: it will saturate whatever the motion",
                    name(u.joint),
                    u.required,
                    u.limit
                )
            } else {
                format!(
                    "{what}: within {pct} % of its effort limit {} {tu} joint {} would leave less than {:.0} % of the run: not scaled for it, it may saturate",
                    u.limit,
                    name(u.joint),
                    100.0 * MIN_SCALE
                )
            });
        }
        notes
    }
}

/// Per joint `max_t |τ_req,i| / τ_max,i` and `max_t |q̇_i| / v_max,i` along `traj` (0 where the limit is
/// infinite).
pub fn limit_ratios(model: &Model, traj: &JointTrajectory) -> Result<(Vec<f64>, Vec<f64>)> {
    let n = model.nv();
    let mut ws = Workspace::new(model);
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let (mut effort, mut velocity) = (vec![0.0f64; n], vec![0.0f64; n]);
    let steps = (traj.duration() / SAMPLE_STEP).ceil() as usize;
    for k in 0..=steps {
        let t = (k as f64 * SAMPLE_STEP).min(traj.duration());
        traj.sample_into(t, &mut q, &mut qd, &mut qdd);
        let tau = rnea(model, &mut ws, &q, &qd, &qdd)?;
        for (i, j) in model.joints().iter().enumerate() {
            let l = j.limits();
            let tau_i = tau[i] + j.drive().armature * qdd[i] + j.friction().torque(qd[i]);
            if l.effort.is_finite() {
                effort[i] = effort[i].max(tau_i.abs() / l.effort);
            }
            if l.velocity.is_finite() {
                velocity[i] = velocity[i].max(qd[i].abs() / l.velocity);
            }
        }
    }
    Ok((effort, velocity))
}

/// The largest scale `c ∈ [0, 1]` of `build(c)` within the limits (see the module docs).
pub fn fit_to_limits(model: &Model, build: impl Fn(f64) -> JointTrajectory) -> Result<Fit> {
    let n = model.nv();
    let (rest, _) = limit_ratios(model, &build(0.0))?;
    let mut excluded: Vec<bool> = rest.iter().map(|r| *r > LIMIT_MARGIN).collect();
    let mut unreachable: Vec<Unreachable> = (0..n)
        .filter(|&i| excluded[i])
        .map(|i| {
            let limit = model.joints()[i].limits().effort;
            Unreachable { joint: i, required: rest[i] * limit, limit, at_rest: true }
        })
        .collect();
    // the worst ratio over the joints that take part, with its joint and whether it is the effort
    let worst = |c: f64, excluded: &[bool]| -> Result<(f64, usize, bool)> {
        let (e, v) = limit_ratios(model, &build(c))?;
        let mut w = (0.0, 0, true);
        for i in 0..n {
            if !excluded[i] && e[i] / LIMIT_MARGIN > w.0 {
                w = (e[i] / LIMIT_MARGIN, i, true);
            }
            if v[i] / LIMIT_MARGIN > w.0 {
                w = (v[i] / LIMIT_MARGIN, i, false);
            }
        }
        Ok(w)
    };
    loop {
        if worst(1.0, &excluded)?.0 <= 1.0 {
            return Ok(Fit { trajectory: build(1.0), scale: 1.0, limiting: None, unreachable });
        }
        let (mut lo, mut hi) = (0.0, 1.0);
        while hi - lo > 1e-4 {
            let mid = 0.5 * (lo + hi);
            if worst(mid, &excluded)?.0 <= 1.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let (_, jc, effort_c) = worst(hi, &excluded)?;
        // a joint whose effort leaves less than MIN_SCALE of the run: it saturates instead
        if lo < MIN_SCALE && effort_c {
            excluded[jc] = true;
            let limit = model.joints()[jc].limits().effort;
            unreachable.push(Unreachable { joint: jc, required: f64::NAN, limit, at_rest: false });
            continue;
        }
        // what the binding joint would need at full size
        let (e1, v1) = limit_ratios(model, &build(1.0))?;
        let l = model.joints()[jc].limits();
        let limit = if effort_c {
            Limit::Effort { required: e1[jc] * l.effort, limit: l.effort }
        } else {
            Limit::Velocity { required: v1[jc] * l.velocity, limit: l.velocity }
        };
        return Ok(Fit { trajectory: build(lo), scale: lo, limiting: Some((jc, limit)), unreachable });
    }
}

impl DefaultRun {
    /// [`quintic`](Self::quintic) fitted to the effort and velocity limits of `model` (see
    /// [`fit_to_limits`]): the step `q_goal − q_start` scaled.
    pub fn quintic_within_limits(&self, model: &Model) -> Result<Fit> {
        fit_to_limits(model, |c| self.quintic_scaled(c))
    }

    /// [`sine`](Self::sine) fitted to the limits of `model`: the amplitude scaled.
    pub fn sine_within_limits(&self, model: &Model) -> Result<Fit> {
        fit_to_limits(model, |c| self.sine_scaled(c))
    }

    /// [`excite`](Self::excite) fitted to the limits of `model`: every amplitude scaled.
    pub fn excite_within_limits(&self, model: &Model) -> Result<Fit> {
        fit_to_limits(model, |c| self.excite_scaled(c))
    }
}
