//! Inverse kinematics of the tip frame.
//!
//! - One pose ([`IkSolver::solve`]): damped least squares (Siciliano et al., *Robotics*, §3.7; Wampler
//!   1986; Nakamura & Hanafusa 1986), Newton iterations on the task error
//!   `e(q) = [x_d − p(q); e_O(R_d, R(q))]`,
//!
//!   `Δq = Jᵀ (J Jᵀ + λ² I)⁻¹ e(q)`, `λ² = ‖e‖² + λ̄²`, `q ← Π(q + s Δq)`, `s = min(1, Δq_max / ‖Δq‖_∞)`,
//!
//!   with the error-dependent Levenberg–Marquardt damping of Sugihara (2011, *IEEE T-RO* 27(5)): large far
//!   from the target (robust steps, also near singularities and for unreachable targets), vanishing at it
//!   (quadratic convergence where `J` has full rank), `Π` the clamp onto the joint limits and `s` the step
//!   limit. A joint at a limit whose step points out of the range is removed from the step (its Jacobian
//!   column zeroed, the step recomputed: the projection of the Newton step onto the feasible directions),
//!   so the other joints still converge. Convergence: `‖x̃‖ ≤ tolerance` and
//!   `‖e_O‖ ≤ orientation_tolerance`. At a singular `q` with the target along the lost direction
//!   (`Jᵀ e = 0`: a UR arm at `q = 0`, wrist joints 4 and 6 aligned, asked to turn about the missing axis)
//!   no step leaves the singularity and the iteration stalls at that component of `e`.
//! - A task-space path ([`joint_trajectory`]): second-order closed-loop inverse kinematics with
//!   singularity-robust damping, a null-space posture and joint-limit braking, integrated in time, so that
//!   `q`, `q̇`, `q̈` are one consistent trajectory (see [`Clik`]).

mod trajectory;

pub use trajectory::{
    joint_trajectory, joint_trajectory_with_posture, Clik, JointTrajectory, PathConfig, PathDeviation, Ticks,
    SINGULAR_FRACTION,
};

use crate::control::task::{orientation_error, Damping, Dls, TaskKind};
use crate::control::TaskReference;
use crate::error::{check_finite, check_len, Error, Result};
use crate::model::Model;
use crate::spatial::Motion;
use crate::workspace::Workspace;
use crate::{frame_jacobian, frame_placement};
use nalgebra::{DMatrix, DVector, UnitQuaternion, Vector3, Vector6};

/// The iterations damp with their own `λ²` ([`Dls::factor_with`]), never with the manipulability rule.
const NO_RULE: Damping = Damping { lambda_max: 0.0, w0: 0.0 };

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
        let n = model.nv();
        Ok(Self {
            model: model.clone(),
            ws: Workspace::new(model),
            frame,
            config,
            dls: Dls::new(config.kind.rows(), n, NO_RULE),
            dq: DVector::zeros(n),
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
        self.dls.load(frame_jacobian(&self.model, &mut self.ws, q, self.frame)?);
        let x = frame_placement(&self.model, &self.ws, self.frame);
        let mut e = Vector6::zeros();
        e.fixed_rows_mut::<3>(0).copy_from(&(target.x - x.translation));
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
        let hold = crate::control::task::rotation_to_quaternion(&self.ws.o_m_f[self.frame].rotation);
        let mut iterations = 0;
        loop {
            let (e, ep, eo) = self.error(target, &hold, q)?;
            let converged = ep <= self.config.tolerance && eo <= self.config.orientation_tolerance;
            if converged || iterations == self.config.max_iterations {
                return Ok(IkReport { converged, iterations, position: ep, orientation: eo });
            }
            let lambda2 = ep * ep + eo * eo + self.config.lambda_floor * self.config.lambda_floor;
            self.projected_step(&e, q, lambda2)?;
            let big = self.dq.amax();
            let s = if big > self.config.max_step { self.config.max_step / big } else { 1.0 };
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
            for (i, j) in self.model.joints().iter().enumerate() {
                let out =
                    (q[i] >= j.limits().upper && self.dq[i] > 0.0) || (q[i] <= j.limits().lower && self.dq[i] < 0.0);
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
    let Some(b) = model.frames()[frame].parent() else {
        return Ok(());
    };
    let mut v = Motion::zero();
    for (j, joint) in model.joints().iter().enumerate().take(b + 1) {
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
    for (qi, j) in q.iter_mut().zip(model.joints()) {
        let l = &j.limits();
        if l.lower <= l.upper {
            *qi = qi.clamp(l.lower, l.upper);
        }
    }
}
