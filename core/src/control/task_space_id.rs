//! Task-space inverse dynamics control (Siciliano et al., *Robotics*, §8.6.2, eqs. 8.114–8.117):
//!
//! `τ = M̂(q) q̈* + n̂(q, q̇)`, `q̈* = J^# (y − J̇ q̇) + (I − J^# J) q̈_0`,
//! `y = ẍ_d + K_D (ẋ_d − ẋ_e) + K_P x̃`, `q̈_0 = K_P0 (q_0 − q) − K_D0 q̇`,
//!
//! evaluated as one RNEA call, `τ = rneâ(q, q̇, q̈*) + diag(armature) q̈*`, with `x̃ = x_d − x_e` of the tip
//! frame (position rows, `m = 3`; with `orientation = true` also the quaternion error `e_O`, `ω_d`, `ω̇_d`, see
//! [`task`](super::task)), `J̇ q̇` from [`frame_jacobian_dot_qd`](crate::frame_jacobian_dot_qd) and `J^#` the
//! damped least-squares inverse `Jᵀ (J Jᵀ + λ² I)⁻¹` (the seed's `J_A⁻¹` when `J` is square and far from
//! singular: `λ = 0` there) with the manipulability-based damping of Nakamura & Hanafusa: bounded `q̈*`
//! near a singularity at the price of a tracking error along the singular direction.
//!
//! With the exact model and `λ = 0`, `J q̈ = y − J̇ q̇` gives `x̃̈ + K_D x̃̇ + K_P x̃ = 0` per task coordinate
//! (for the orientation to first order in `e_O`); `V = ½ x̃̇ᵀ x̃̇ + ½ K_P ‖x̃‖²` (plus `4 K_P (1 − |Δη|)` for the
//! orientation) has `V̇ = −K_D ‖x̃̇‖²` for the position part (reported as the Lyapunov value). The posture
//! `q̈_0` toward `q_0`, the configuration measured at activation, acts in the null space (when `n ≠ m` and
//! `posture = true`), so the elbow of a redundant arm does not drift.
//!
//! Defaults (unit-mass error dynamics, [`defaults`](super::defaults)): `K_P = ω²`, `K_D = 2ζω` per task
//! coordinate, `ω = min(25 rad/s, 0.5/(2ζT))`; the posture the same, `K_P0 = ω²`, `K_D0 = 2ζω` per joint, so
//! the joint-space damping `J^# K_D J + N K_D0 = 2ζω I` (away from singularities) meets the sampled bound
//! `T·2ζω ≤ 0.5` too.

use super::defaults::{unit_mass_omega, OMEGA_MAX, ZETA};
use super::params::{Constraint, ParamSet, ParamSpec};
use super::task::{task_setup, TaskKinematics, TaskState, TASK_PARAMS};
use super::{ControlLaw, Ctx, Input, Output, Setup, Space};
use crate::error::{check_len, Result};
use crate::rnea;
use nalgebra::{DVector, Vector6};

/// Task-space inverse dynamics.
#[derive(Clone, Debug)]
pub struct TaskSpaceId {
    /// `K_P` per task coordinate (1/s²).
    pub kp: f64,
    /// `K_D` per task coordinate (1/s).
    pub kd: f64,
    /// `K_P0` of the posture (1/s²); empty when there is no posture task.
    pub kp_null: DVector<f64>,
    /// `K_D0` of the posture (1/s).
    pub kd_null: DVector<f64>,
    tk: TaskKinematics,
    qdd0: DVector<f64>,
    qdd: DVector<f64>,
}

impl ControlLaw for TaskSpaceId {
    type State = TaskState;
    const NAME: &'static str = "task-space-id";
    const TABLE: &'static str = "task_space_id";
    const PARAMS: &'static [ParamSpec] = &[
        ParamSpec::scalar(
            "omega_n",
            "rad/s",
            Constraint::Positive,
            "natural frequency of the task error dynamics (default: from the sample time, ≤ 25 rad/s)",
        ),
        ParamSpec::scalar("zeta", "1", Constraint::Positive, "damping ratio (default 1)"),
        ParamSpec::scalar("Kp", "1/s2", Constraint::Positive, "task position gain K_P (default ω²)"),
        ParamSpec::scalar("Kd", "1/s", Constraint::Positive, "task velocity gain K_D (default 2 ζ ω)"),
        ParamSpec::joint("Kp_null", "1/s2", Constraint::NonNegative, "posture gain K_P0 (default ω²)"),
        ParamSpec::joint("Kd_null", "1/s", Constraint::NonNegative, "posture damping K_D0 (default 2 ζ ω)"),
        TASK_PARAMS[0],
        TASK_PARAMS[1],
        TASK_PARAMS[2],
        TASK_PARAMS[3],
    ];
    const SPACE: Space = Space::Task;
    const SUMMARY: &'static str = "τ = M̂(q) q̈* + n̂, q̈* = J^#(ẍ_d + K_D x̃̇ + K_P x̃ − J̇q̇) + N q̈_0, one RNEA call";

    fn configure(setup: &Setup, params: &mut ParamSet) -> Result<Self> {
        let model = setup.model;
        let n = model.nv();
        let (kind, damping) = task_setup(model, params)?;
        let posture = params.flag("posture", true)? && kind.rows() != n;
        let zeta = params.scalar("zeta", ZETA)?;
        let omega = params.scalar("omega_n", unit_mass_omega(setup.period, &[zeta], OMEGA_MAX)[0])?;
        let kp = params.scalar("Kp", omega * omega)?;
        let kd = params.scalar("Kd", 2.0 * zeta * omega)?;
        let (kp_null, kd_null) = if posture {
            (params.joint("Kp_null", || vec![omega * omega])?, params.joint("Kd_null", || vec![2.0 * zeta * omega])?)
        } else {
            (DVector::zeros(0), DVector::zeros(0))
        };
        Ok(Self {
            kp,
            kd,
            kp_null,
            kd_null,
            tk: TaskKinematics::new(model, kind, damping),
            qdd0: DVector::zeros(n),
            qdd: DVector::zeros(n),
        })
    }

    fn activate(&mut self, ctx: &mut Ctx, input: &Input, _qd: &DVector<f64>) -> Result<Self::State> {
        TaskState::activate(ctx.model, ctx.ws, self.tk.frame, input.q)
    }

    /// Real-time: allocation-free.
    fn output(&mut self, ctx: &mut Ctx, state: &Self::State, input: &Input, out: &mut Output) -> Result<()> {
        check_len("q0 (law state)", &state.q0, input.q.len())?;
        let tk = &mut self.tk;
        tk.update(ctx.model, ctx.ws, input, &out.qd, &state.rotation0(), true)?;
        let n = self.qdd.len();
        let rows = tk.kind.rows();
        // r = y − J̇ q̇
        let mut r = Vector6::zeros();
        let mut v = 0.0;
        for i in 0..rows {
            let ed = tk.xd_d[i] - tk.xd_e[i];
            r[i] = tk.xdd_d[i] + self.kd * ed + self.kp * tk.e[i] - tk.jdot_qd[i];
            v += 0.5 * ed * ed;
        }
        if self.kp_null.is_empty() {
            tk.dls.solve(&r, &mut self.qdd);
        } else {
            // q̈* = q̈_0 + J^# (r − J q̈_0) = J^# r + (I − J^# J) q̈_0
            for i in 0..n {
                self.qdd0[i] = self.kp_null[i] * (state.q0[i] - input.q[i]) - self.kd_null[i] * out.qd[i];
            }
            r -= tk.dls.apply(&self.qdd0);
            tk.dls.solve(&r, &mut self.qdd);
            self.qdd += &self.qdd0;
        }
        let tau = rnea(ctx.model, ctx.ws, input.q, out.qd.as_slice(), self.qdd.as_slice())?;
        for i in 0..n {
            out.tau_law[i] = tau[i] + ctx.model.joints()[i].drive().armature * self.qdd[i];
        }
        let ep = tk.position_error();
        out.e_norm = ep;
        out.lyapunov = v + 0.5 * self.kp * ep * ep + 4.0 * if rows == 6 { self.kp * (1.0 - tk.eta) } else { 0.0 };
        Ok(())
    }

    fn commit(&mut self, _ctx: &mut Ctx, _state: &mut Self::State, _input: &Input, _out: &Output) -> Result<()> {
        Ok(())
    }
}
