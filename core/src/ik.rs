//! Inverse kinematics by damped least squares (Siciliano et al., *Robotics*, §3.7; Wampler 1986;
//! Nakamura & Hanafusa 1986): Newton iterations on the task error `e(q) = [x_d − p(q); e_O(R_d, R(q))]`,
//!
//! `Δq = Jᵀ (J Jᵀ + λ² I)⁻¹ e(q)`, `λ² = ‖e‖² + λ̄²`, `q ← Π(q + s Δq)`, `s = min(1, Δq_max / ‖Δq‖_∞)`,
//!
//! with the error-dependent Levenberg–Marquardt damping of Sugihara (2011, *IEEE T-RO* 27(5)): large far
//! from the target (robust steps, also near singularities and for unreachable targets), vanishing at it
//! (quadratic convergence even where `J` is ill-conditioned, which a fixed or manipulability-based damping
//! would turn into slow linear convergence), `Π` the clamp onto the joint limits and `s` the step limit.
//! A joint at a limit whose step points out of the range is removed from the step (its Jacobian column
//! zeroed, the step recomputed: the projection of the Newton step onto the feasible directions), so the
//! other joints still converge.
//! Convergence: `‖x̃‖ ≤ tolerance` and `‖e_O‖ ≤ orientation_tolerance`.
//!
//! A task-space trajectory becomes a joint-space one ([`joint_trajectory`], [`joint_trajectory_fn`]) for
//! any joint-space controller: at each sample `q_k` is warm-started from the previous solution extrapolated
//! by its velocity and acceleration (`q_{k−1} + q̇_{k−1} Δt + ½ q̈_{k−1} Δt²`), then
//! `q̇_k = J^# ẋ_d = Jᵀ y`, `y = (J Jᵀ + λ² I)⁻¹ ẋ_d` (minimum-norm rates; `J^#` with the
//! manipulability-based damping of [`Dls`], zero away from singularities, so `J q̇ = ẋ` exactly there and
//! `q̇` stays bounded near them) and its exact time derivative (for a constant `λ`)
//! `q̈_k = J^# (ẍ_d − J̇ q̇_k) + (I − J^# J) J̇ᵀ y`: the minimum-norm acceleration `J^# (ẍ_d − J̇ q̇)` alone is
//! not the derivative of the minimum-norm velocity on a redundant arm, and the joint positions, warm-started
//! with it, would drift along the null space away from the integral of `q̇` (6e-5 rad/s of inconsistency on
//! a Panda circle at 1 kHz). `J̇` is [`frame_jacobian_dot`]. A sample not reached within the iteration
//! limit is an error naming it and its time.

use crate::control::task::{orientation_error, Damping, Dls, TaskKind};
use crate::control::{KnownTrajectory, TaskReference};
use crate::error::{check_finite, check_len, Error, Result};
use crate::model::Model;
use crate::simulation::ReferenceSource;
use crate::spatial::Motion;
use crate::workspace::Workspace;
use crate::{frame_jacobian, frame_placement};
use nalgebra::{DMatrix, DVector, UnitQuaternion, Vector3, Vector6};

/// Settings of the IK iteration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkConfig {
    /// Position, or position and orientation.
    pub kind: TaskKind,
    /// Position tolerance (m), default 1e-6.
    pub tolerance: f64,
    /// Orientation tolerance `‖e_O‖` (rad), default 1e-6.
    pub orientation_tolerance: f64,
    /// Newton iterations per target, default 100.
    pub max_iterations: usize,
    /// Largest joint step per iteration `Δq_max` (rad / m), default 0.2.
    pub max_step: f64,
    /// `λ̄`, the damping floor of the iterations (units of `J`), default 1e-4.
    pub lambda_floor: f64,
    /// Damping of the rates `q̇ = J^# ẋ`; `None`: [`Damping::from_samples`].
    pub damping: Option<Damping>,
}

impl Default for IkConfig {
    fn default() -> Self {
        Self {
            kind: TaskKind::Position,
            tolerance: 1e-6,
            orientation_tolerance: 1e-6,
            max_iterations: 100,
            max_step: 0.2,
            lambda_floor: 1e-4,
            damping: None,
        }
    }
}

/// What one [`IkSolver::solve`] did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkReport {
    /// Whether the tolerances were met.
    pub converged: bool,
    /// Newton iterations taken.
    pub iterations: usize,
    /// Final `‖x̃‖` (m).
    pub position: f64,
    /// Final `‖e_O‖` (rad; 0 for a position task).
    pub orientation: f64,
}

/// An IK solver for one model's tip frame, with preallocated storage.
#[derive(Clone, Debug)]
pub struct IkSolver {
    model: Model,
    ws: Workspace,
    frame: usize,
    config: IkConfig,
    dls: Dls,
    dq: DVector<f64>,
    v: DVector<f64>,
    z: DVector<f64>,
    jdot: DMatrix<f64>,
    blocked: Vec<bool>,
}

impl IkSolver {
    /// A solver for `model`'s tip frame. May allocate.
    pub fn new(model: &Model, config: IkConfig) -> Result<Self> {
        for (name, v) in [
            ("ik.tolerance", config.tolerance),
            ("ik.orientation_tolerance", config.orientation_tolerance),
            ("ik.max_step", config.max_step),
            ("ik.lambda_floor", config.lambda_floor),
        ] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(Error::InvalidParameter {
                    name: name.into(),
                    value: v,
                    reason: "must be finite and > 0".into(),
                });
            }
        }
        let frame = model.tip_frame();
        let damping = match config.damping {
            Some(d) => d,
            None => Damping::from_samples(model, frame, config.kind)?,
        };
        let n = model.nv();
        Ok(Self {
            model: model.clone(),
            ws: Workspace::new(model),
            frame,
            config,
            dls: Dls::new(config.kind.rows(), n, damping),
            dq: DVector::zeros(n),
            v: DVector::zeros(n),
            z: DVector::zeros(n),
            jdot: DMatrix::zeros(6, n),
            blocked: vec![false; n],
        })
    }

    /// The settings.
    pub fn config(&self) -> &IkConfig {
        &self.config
    }

    /// Task error `[x̃; e_O]` at `q` (orientation held at `hold` when the target has none); loads `J(q)`.
    fn error(
        &mut self,
        target: &TaskReference,
        hold: &UnitQuaternion<f64>,
        q: &[f64],
    ) -> Result<(Vector6<f64>, f64, f64)> {
        self.dls
            .load(frame_jacobian(&self.model, &mut self.ws, q, self.frame)?);
        let x = frame_placement(&self.model, &self.ws, self.frame);
        let mut e = Vector6::zeros();
        e.fixed_rows_mut::<3>(0)
            .copy_from(&(target.x - x.translation));
        let mut eo = 0.0;
        if self.config.kind == TaskKind::Pose {
            let rd = target.orientation.map_or(*hold, |o| o.rotation);
            let (v, _) = orientation_error(&x.rotation, &rd);
            e.fixed_rows_mut::<3>(3).copy_from(&v);
            eo = v.norm();
        }
        Ok((e, e.fixed_rows::<3>(0).norm(), eo))
    }

    /// Solves for `target` in place: `q` holds the initial guess (clamped onto the limits first) and
    /// receives the last iterate. A pose target without orientation holds the guess's orientation.
    ///
    /// Real-time: allocation-free.
    pub fn solve(&mut self, target: &TaskReference, q: &mut [f64]) -> Result<IkReport> {
        let n = self.model.nv();
        check_len("q", q, n)?;
        check_finite("q", q)?;
        check_finite("x_d", target.x.as_slice())?;
        clamp(&self.model, q);
        crate::forward_kinematics(&self.model, &mut self.ws, q)?;
        let hold =
            crate::control::task::rotation_to_quaternion(&self.ws.o_m_f[self.frame].rotation);
        let mut iterations = 0;
        loop {
            let (e, ep, eo) = self.error(target, &hold, q)?;
            let converged = ep <= self.config.tolerance && eo <= self.config.orientation_tolerance;
            if converged || iterations == self.config.max_iterations {
                return Ok(IkReport {
                    converged,
                    iterations,
                    position: ep,
                    orientation: eo,
                });
            }
            let lambda2 = ep * ep + eo * eo + self.config.lambda_floor * self.config.lambda_floor;
            self.projected_step(&e, q, lambda2)?;
            let big = self.dq.amax();
            let s = if big > self.config.max_step {
                self.config.max_step / big
            } else {
                1.0
            };
            for (qi, dqi) in q.iter_mut().zip(self.dq.iter()) {
                *qi += s * dqi;
            }
            clamp(&self.model, q);
            iterations += 1;
        }
    }

    /// `Δq = J^# e` with the joints at a limit that the step would push out removed (zeroed columns).
    fn projected_step(&mut self, e: &Vector6<f64>, q: &[f64], lambda2: f64) -> Result<()> {
        self.blocked.fill(false);
        for _ in 0..=q.len() {
            self.dls.factor_with(lambda2)?;
            self.dls.solve(e, &mut self.dq);
            let mut more = false;
            for (i, j) in self.model.joints.iter().enumerate() {
                let out = (q[i] >= j.limits.upper && self.dq[i] > 0.0)
                    || (q[i] <= j.limits.lower && self.dq[i] < 0.0);
                if out && !self.blocked[i] {
                    self.blocked[i] = true;
                    self.dls.zero_column(i);
                    more = true;
                }
            }
            if !more {
                break;
            }
        }
        for i in 0..q.len() {
            if self.blocked[i] {
                self.dq[i] = 0.0;
            }
        }
        Ok(())
    }

    /// The joint rates of a solution `q` of `target`: `q̇ = J^# ẋ_d`, `q̈ = J^# (ẍ_d − J̇ q̇) + (I − J^# J) J̇ᵀ y`
    /// (see the module doc; for a pose task with `ω_d`, `ω̇_d`, zero when the target has no orientation).
    ///
    /// Real-time: allocation-free.
    pub fn rates(
        &mut self,
        target: &TaskReference,
        q: &[f64],
        qd: &mut [f64],
        qdd: &mut [f64],
    ) -> Result<()> {
        let n = self.model.nv();
        for (what, v) in [("q", q), ("qd", &*qd), ("qdd", &*qdd)] {
            check_len(what, v, n)?;
        }
        let mut xd = Vector6::zeros();
        let mut xdd = Vector6::zeros();
        xd.fixed_rows_mut::<3>(0).copy_from(&target.xd);
        xdd.fixed_rows_mut::<3>(0).copy_from(&target.xdd);
        if let (TaskKind::Pose, Some(o)) = (self.config.kind, &target.orientation) {
            xd.fixed_rows_mut::<3>(3).copy_from(&o.angular_velocity);
            xdd.fixed_rows_mut::<3>(3)
                .copy_from(&o.angular_acceleration);
        }
        self.dls
            .load(frame_jacobian(&self.model, &mut self.ws, q, self.frame)?);
        self.dls.factor()?;
        self.dls.solve(&xd, &mut self.v);
        qd.copy_from_slice(self.v.as_slice());
        frame_jacobian_dot(&self.model, &mut self.ws, q, qd, self.frame, &mut self.jdot)?;
        let rows = self.config.kind.rows();
        for r in 0..rows {
            xdd[r] -= (0..n).map(|c| self.jdot[(r, c)] * qd[c]).sum::<f64>();
        }
        self.dls.solve(&xdd, &mut self.v);
        if let Some(y) = self.dls.gram_solve(&xd) {
            // the derivative of the minimum-norm velocity: + N J̇ᵀ y
            for c in 0..n {
                self.z[c] = (0..rows).map(|r| self.jdot[(r, c)] * y[r]).sum();
            }
            let z = std::mem::take(&mut self.z);
            self.dls.project_null(&z, &mut self.dq);
            self.z = z;
            self.v += &self.dq;
        }
        qdd.copy_from_slice(self.v.as_slice());
        Ok(())
    }
}

/// `J̇(q, q̇)` of a frame (6 × n, world-aligned, linear rows first, the time derivative of
/// [`frame_jacobian`]) into `out`. With the world spatial axes `S_j = (s_j, a_j)` (at the world origin) and
/// the body velocities `V_j = Σ_{i ≤ j} S_i q̇_i`: `Ṡ_j = V_j × S_j` (motion cross product) and, since column
/// `j` is `[s_j + a_j × p; a_j]` at the frame origin `p`, `J̇_j = [ṡ_j + ȧ_j × p + a_j × ṗ; ȧ_j]`. Also fills
/// `ws.o_m_i`; `J̇ q̇` equals [`frame_jacobian_dot_qd`](crate::frame_jacobian_dot_qd).
///
/// Real-time: allocation-free.
pub fn frame_jacobian_dot(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    frame: usize,
    out: &mut DMatrix<f64>,
) -> Result<()> {
    check_len("qd", qd, model.nv())?;
    let p = frame_jacobian(model, ws, q, frame)?;
    let pd = {
        let mut v = Vector3::zeros();
        for (c, qdc) in qd.iter().enumerate() {
            v += p.fixed_view::<3, 1>(0, c) * *qdc;
        }
        v
    };
    let x = frame_placement(model, ws, frame);
    out.fill(0.0);
    let Some(b) = model.frames[frame].parent else {
        return Ok(());
    };
    let mut v = Motion::zero();
    for (j, joint) in model.joints.iter().enumerate().take(b + 1) {
        let s = joint.subspace_in(&ws.o_m_i[j]);
        v = v.add_scaled(&s, qd[j]);
        let sd = v.cross(&s);
        let lin = sd.lin + sd.ang.cross(&x.translation) + s.ang.cross(&pd);
        out.fixed_view_mut::<3, 1>(0, j).copy_from(&lin);
        out.fixed_view_mut::<3, 1>(3, j).copy_from(&sd.ang);
    }
    Ok(())
}

/// Clamps `q` onto the finite joint limits.
fn clamp(model: &Model, q: &mut [f64]) {
    for (qi, j) in q.iter_mut().zip(&model.joints) {
        let l = &j.limits;
        if l.lower <= l.upper {
            *qi = qi.clamp(l.lower, l.upper);
        }
    }
}

/// One task-space target at time `t`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskSample {
    /// Time (s).
    pub t: f64,
    /// The target (position, velocity, acceleration; orientation for a pose task).
    pub reference: TaskReference,
}

/// A joint-space trajectory: `q`, `q̇`, `q̈` at times `t` (strictly increasing), as IK made it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct JointTrajectory {
    t: Vec<f64>,
    q: Vec<Vec<f64>>,
    qd: Vec<Vec<f64>>,
    qdd: Vec<Vec<f64>>,
}

impl JointTrajectory {
    /// Sample times (s).
    pub fn t(&self) -> &[f64] {
        &self.t
    }
    /// `q` per sample (rad / m).
    pub fn q(&self) -> &[Vec<f64>] {
        &self.q
    }
    /// `q̇` per sample.
    pub fn qd(&self) -> &[Vec<f64>] {
        &self.qd
    }
    /// `q̈` per sample.
    pub fn qdd(&self) -> &[Vec<f64>] {
        &self.qdd
    }

    /// The samples as a [`KnownTrajectory`] (meaningful when they are the control ticks `t_k = k T`).
    pub fn to_known(&self) -> KnownTrajectory {
        KnownTrajectory {
            q: self.q.clone(),
            qd: self.qd.clone(),
            qdd: self.qdd.clone(),
        }
    }
}

/// Between samples: cubic Hermite interpolation of `q` from `(q, q̇)` at both ends (its derivative for
/// `q̇`), linear interpolation of `q̈`; before the first and after the last sample its `q` is held at rest.
/// The output slices must have the model's length. Real-time: allocation-free (binary search).
impl ReferenceSource for JointTrajectory {
    fn sample(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        let Some(last) = self.t.len().checked_sub(1) else {
            return;
        };
        let at_rest = |k: usize, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]| {
            q.copy_from_slice(&self.q[k]);
            qd.fill(0.0);
            qdd.fill(0.0);
        };
        if t.is_nan() || t < self.t[0] {
            return at_rest(0, q, qd, qdd);
        }
        if t >= self.t[last] {
            if t == self.t[last] {
                q.copy_from_slice(&self.q[last]);
                qd.copy_from_slice(&self.qd[last]);
                qdd.copy_from_slice(&self.qdd[last]);
                return;
            }
            return at_rest(last, q, qd, qdd);
        }
        let k = self.t.partition_point(|tk| *tk <= t) - 1;
        let h = self.t[k + 1] - self.t[k];
        let s = (t - self.t[k]) / h;
        let (h00, h10, h01, h11) = (
            2.0 * s.powi(3) - 3.0 * s * s + 1.0,
            s.powi(3) - 2.0 * s * s + s,
            -2.0 * s.powi(3) + 3.0 * s * s,
            s.powi(3) - s * s,
        );
        let (d00, d10, d01, d11) = (
            6.0 * s * s - 6.0 * s,
            3.0 * s * s - 4.0 * s + 1.0,
            -6.0 * s * s + 6.0 * s,
            3.0 * s * s - 2.0 * s,
        );
        for i in 0..q.len() {
            let (q0, q1, v0, v1) = (
                self.q[k][i],
                self.q[k + 1][i],
                self.qd[k][i],
                self.qd[k + 1][i],
            );
            q[i] = h00 * q0 + h10 * h * v0 + h01 * q1 + h11 * h * v1;
            qd[i] = (d00 * q0 + d01 * q1) / h + d10 * v0 + d11 * v1;
            qdd[i] = (1.0 - s) * self.qdd[k][i] + s * self.qdd[k + 1][i];
        }
    }
}

/// Converts task-space samples (times strictly increasing) into a joint-space trajectory, starting the
/// first solve from `q_start`. Errors with [`Error::IkUnreachable`] at the first sample not reached. May
/// allocate (the result).
pub fn joint_trajectory(
    model: &Model,
    config: IkConfig,
    q_start: &[f64],
    samples: &[TaskSample],
) -> Result<JointTrajectory> {
    let mut solver = IkSolver::new(model, config)?;
    let n = model.nv();
    check_len("q_start", q_start, n)?;
    let mut out = JointTrajectory::default();
    let mut q = q_start.to_vec();
    let (mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n]);
    for (k, s) in samples.iter().enumerate() {
        if k > 0 {
            let dt = s.t - samples[k - 1].t;
            if dt.is_nan() || dt <= 0.0 {
                return Err(Error::InvalidParameter {
                    name: format!("ik sample {k} time"),
                    value: s.t,
                    reason: "times must increase strictly".into(),
                });
            }
            for i in 0..n {
                q[i] += qd[i] * dt + 0.5 * qdd[i] * dt * dt;
            }
        }
        let r = solver.solve(&s.reference, &mut q)?;
        if !r.converged {
            return Err(Error::IkUnreachable {
                sample: k,
                t: s.t,
                position: r.position,
                orientation: r.orientation,
            });
        }
        solver.rates(&s.reference, &q, &mut qd, &mut qdd)?;
        out.t.push(s.t);
        out.q.push(q.clone());
        out.qd.push(qd.clone());
        out.qdd.push(qdd.clone());
    }
    Ok(out)
}

/// [`joint_trajectory`] of a trajectory given as a function of time, sampled at `t_k = t_0 + k Δt`,
/// `k = 0 … count − 1` (time as `k Δt`, never accumulated).
pub fn joint_trajectory_fn(
    model: &Model,
    config: IkConfig,
    q_start: &[f64],
    t0: f64,
    dt: f64,
    count: usize,
    reference: impl Fn(f64) -> TaskReference,
) -> Result<JointTrajectory> {
    let samples: Vec<TaskSample> = (0..count)
        .map(|k| {
            let t = t0 + k as f64 * dt;
            TaskSample {
                t,
                reference: reference(t),
            }
        })
        .collect();
    joint_trajectory(model, config, q_start, &samples)
}
