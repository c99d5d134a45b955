//! Operational-space PD control with gravity compensation (Siciliano et al., *Robotics*, §8.6.1,
//! eq. 8.110; Takegaki & Arimoto 1981):
//!
//! `τ = ĝ(q) + Jᵀ (K_P x̃ − K_D ẋ_e) + N τ_0`, `x̃ = x_d − x_e`, `ẋ_e = J(q) q̇`,
//!
//! of the tip frame ([`Model::tip_frame`](crate::Model::tip_frame)), with `J` the world-aligned frame
//! Jacobian's position rows (the analytical Jacobian of the position; `m = 3`), or all six rows with
//! `orientation = true` and the quaternion error `e_O` in place of `x̃`'s orientation part (the geometric
//! angular rows, no Euler-angle singularity; see [`task`](super::task)). With `velocity_reference = true`
//! (the default, as in [`pd_gravity`](super::pd_gravity)) the damping acts on `ẋ_d − ẋ_e`: the same law for
//! a constant `x_d`, without the lag `2ζ/ω · ẋ_d` along a moving one.
//!
//! For a constant `x_d`, exact gravity, no null-space term and `J` of full rank, `V = ½ q̇ᵀ M q̇ +
//! ½ x̃ᵀ K_P x̃` has `V̇ = −ẋ_eᵀ K_D ẋ_e ≤ 0` (reported as the Lyapunov value; for the orientation the
//! potential of the quaternion error, `4 k_P,o (1 − |Δη|) ≈ ½ k_P,o θ²`, replaces `½ e_Oᵀ K_P e_O`).
//!
//! **Null space** (when `n ≠ m` and `posture = true`): `τ_0 = K_P0 (q_0 − q) − K_D0 N q̇`, toward `q_0`, the
//! configuration measured at activation, projected by the simple projector `N = I − Jᵀ J^#ᵀ`, which for the
//! damped least-squares `J^#` equals `I − J^# J` (symmetric): cheaper than the dynamically consistent one
//! (no `M⁻¹`), and it leaves the equilibrium `x̃ = 0` unchanged (`J^#ᵀ N = 0` away from singularities), at the
//! price of a transient coupling into the task. Damping `N q̇` (not `q̇`) keeps the posture term passive:
//! `q̇ᵀ N K_D0 N q̇ ≥ 0`.
//!
//! **Defaults.** The task gains scale with the tip's effective mass (Khatib 1995) `m_u = (uᵀ J M⁻¹ Jᵀ u)⁻¹`
//! along the coordinate axes `u`: `Λ̄ = diag(λ̄_p I₃, λ̄_o I₃)`, `λ̄` the mean of `m_u` over the sampled
//! configurations and the axes the arm moves along, as `M̄` averages `M_ii` (a diagonal, isotropic per
//! block: kg for position, kg·m² for orientation; a planar arm's out-of-plane axis does not count; Panda
//! 5.0 kg and 0.031 kg·m², UR5 17 kg and 0.11 kg·m²; `m_u`, the mass felt with the other task coordinates
//! free, stays finite at singularities, unlike `Λ_ii`). `K_P = Λ̄ ω²`, `K_D = 2ζω Λ̄`. A direction of effective mass
//! `m_u` then has the frequency `ω √(λ̄/m_u)` and the damping ratio `ζ √(λ̄/m_u)`: constant gains cannot
//! match an inertia that varies 100-fold over the workspace (UR5: 3.4 to 380 kg), so heavy directions
//! settle slower and lighter ones faster, within the sampled-stability bound (the inverse dynamics law
//! has no such spread).
//! The posture gains are joint-space PD-type, `K_P0 = M̄ ω_0²`, `K_D0 = 2ζ ω_0 M̄` with `ω_0` from
//! [`pd_omega`] (the joint-space defaults), lowered joint by joint until the projected posture alone meets
//! half the sampled-stability bound, `max_q T·λ_max(M⁻¹ N K_D0 N) ≤ 0.25` ([`TaskSamples::posture_omega`]:
//! the projection couples joints of very different `M̄_ii`). Then `ω = min(25 rad/s, 0.5/(2ζT), ω*)`, `ω*` the
//! largest value (bisection) for which the whole bound `max_q T·λ_max(M(q)⁻¹ (Jᵀ K_D J + N K_D0 N)) ≤ 0.5`
//! holds over the sampled configurations.

use super::defaults::{
    joint_inertia, max_generalized_eigen, mean_inertia_diagonal, pd_omega, sample_configurations, OMEGA_MAX,
    SAMPLED_BOUND, SAMPLES, ZETA,
};
use super::params::{Constraint, ParamSet, ParamSpec};
use super::task::{task_setup, Damping, Dls, TaskKind, TaskKinematics, TaskState, TASK_PARAMS};
use super::{quadratic_form, ControlLaw, Ctx, Input, Output, Setup, Space};
use crate::error::{Error, Result};
use crate::model::Model;
use crate::workspace::Workspace;
use crate::{frame_jacobian, gravity};
use nalgebra::{DMatrix, DVector, Vector6};

/// Operational-space PD + gravity.
#[derive(Clone, Debug)]
pub struct TaskSpacePd {
    /// `K_P` of the position rows (N/m).
    pub kp: f64,
    /// `K_D` of the position rows (N·s/m).
    pub kd: f64,
    /// `K_P` of the orientation rows (N·m/rad; unused for the position task).
    pub kp_o: f64,
    /// `K_D` of the orientation rows (N·m·s/rad).
    pub kd_o: f64,
    /// `K_P0` of the posture (N·m/rad); empty when there is no posture task.
    pub kp_null: DVector<f64>,
    /// `K_D0` of the posture (N·m·s/rad).
    pub kd_null: DVector<f64>,
    /// Damp `ẋ_d − ẋ_e` instead of `−ẋ_e`.
    pub velocity_reference: bool,
    tk: TaskKinematics,
    m: DMatrix<f64>,
    nqd: DVector<f64>,
    tau0: DVector<f64>,
    ntau0: DVector<f64>,
}

/// An axis whose mobility `uᵀ J M⁻¹ Jᵀ u` is below this fraction of the most mobile axis of its block
/// (position or orientation) is one the arm does not move along, left out of [`effective_masses`]' mean.
pub const MOBILITY_RATIO: f64 = 1e-4;

/// The effective tip masses `(λ̄_p, λ̄_o)`: arithmetic means of `(uᵀ J M⁻¹ Jᵀ u)⁻¹` over sampled configurations
/// and the coordinate axes `u` the arm moves along. May allocate.
pub fn effective_masses(model: &Model) -> Result<(f64, f64)> {
    let n = model.nv();
    let frame = model.tip_frame();
    let mut ws = Workspace::new(model);
    let mut m = DMatrix::zeros(n, n);
    let (mut sum, mut count) = ([0.0; 2], [0usize; 2]);
    for q in sample_configurations(model, SAMPLES) {
        joint_inertia(model, &mut ws, &q, &mut m)?;
        let chol = m.clone().cholesky().ok_or(Error::NotPositiveDefinite { what: "M(q) + diag(armature)" })?;
        let jac = frame_jacobian(model, &mut ws, &q, frame)?.clone();
        let a: [f64; 6] = std::array::from_fn(|r| {
            let row = jac.row(r).transpose();
            row.dot(&chol.solve(&row))
        });
        for r in 0..6 {
            // an axis the arm moves along: its mobility `a = 1/m_u` not negligible against the block's most
            // mobile axis (a 2-DOF arm whose plane is tilted off the coordinate axes has an axis with
            // `a ≈ 1e-10`, a mass of 1e10 kg that would drive the mean and the gains to zero)
            let top = a[3 * (r / 3)..3 * (r / 3) + 3].iter().copied().fold(0.0, f64::max);
            if a[r] > 1e-12 && a[r] > MOBILITY_RATIO * top {
                sum[r / 3] += 1.0 / a[r];
                count[r / 3] += 1;
            }
        }
    }
    let mean = |b: usize| {
        if count[b] > 0 {
            sum[b] / count[b] as f64
        } else {
            1.0
        }
    };
    Ok((mean(0), mean(1)))
}

/// `M(q) + diag(armature)`, the task rows of `J(q)` and `N(q)` at [`sample_configurations`], from which
/// the default gains are checked against the sampled-stability bound.
#[derive(Clone, Debug)]
pub struct TaskSamples {
    m: Vec<DMatrix<f64>>,
    j: Vec<DMatrix<f64>>,
    n: Vec<DMatrix<f64>>,
}

impl TaskSamples {
    /// Samples `model`'s tip task of `kind` with `damping` for `N`; configurations where `J Jᵀ + λ² I` is
    /// singular (only possible with `lambda_max = 0`) are skipped. May allocate.
    pub fn new(model: &Model, kind: TaskKind, damping: Damping) -> Result<Self> {
        let n = model.nv();
        let frame = model.tip_frame();
        let mut ws = Workspace::new(model);
        let mut dls = Dls::new(kind.rows(), n, damping);
        let mut out = Self { m: Vec::new(), j: Vec::new(), n: Vec::new() };
        let (mut e, mut col) = (DVector::zeros(n), DVector::zeros(n));
        for q in sample_configurations(model, SAMPLES) {
            let mut m = DMatrix::zeros(n, n);
            joint_inertia(model, &mut ws, &q, &mut m)?;
            dls.load(frame_jacobian(model, &mut ws, &q, frame)?);
            if dls.factor().is_err() {
                continue;
            }
            let mut nm = DMatrix::zeros(n, n);
            for i in 0..n {
                e.fill(0.0);
                e[i] = 1.0;
                dls.project_null(&e, &mut col);
                nm.set_column(i, &col);
            }
            out.m.push(m);
            out.j.push(dls.j.rows(0, kind.rows()).into_owned());
            out.n.push(nm);
        }
        Ok(out)
    }

    /// `max_q T·λ_max(M⁻¹ (Jᵀ K_D J + N K_D0 N))` for task damping `kd_task` (per task row) and posture
    /// damping `kd_null` (`None`: no posture task), with the worst mode's joint-space direction. May
    /// allocate.
    pub fn rate(
        &self,
        period: f64,
        kd_task: &Vector6<f64>,
        kd_null: Option<&DVector<f64>>,
    ) -> Result<(f64, DVector<f64>)> {
        let mut worst = (0.0, DVector::zeros(self.m.first().map_or(0, |m| m.nrows())));
        for ((m, j), nm) in self.m.iter().zip(&self.j).zip(&self.n) {
            let kd =
                DMatrix::from_diagonal(&DVector::from_iterator(j.nrows(), kd_task.iter().copied().take(j.nrows())));
            let mut d = j.transpose() * kd * j;
            if let Some(kd0) = kd_null {
                d += nm * DMatrix::from_diagonal(kd0) * nm;
            }
            let (l, u) =
                max_generalized_eigen(m, &d).ok_or(Error::NotPositiveDefinite { what: "M(q) + diag(armature)" })?;
            if period * l > worst.0 {
                worst = (period * l, u);
            }
        }
        Ok(worst)
    }

    /// Posture frequencies `ω_0,i` (`K_D0 = 2ζ ω_0 M̄`) from `start`, lowered joint by joint in proportion to
    /// each joint's share of the worst projected mode (as [`pd_omega`] does unprojected) until the posture
    /// alone meets `bound`. May allocate.
    pub fn posture_omega(&self, period: f64, zeta: f64, mbar: &[f64], start: Vec<f64>, bound: f64) -> Result<Vec<f64>> {
        let n = mbar.len();
        let mut omega = start;
        let kd0 = |w: &[f64]| DVector::from_iterator(n, (0..n).map(|i| 2.0 * zeta * w[i] * mbar[i]));
        for _ in 0..200 {
            let kd = kd0(&omega);
            let (rate, u) = self.rate(period, &Vector6::zeros(), Some(&kd))?;
            if rate <= bound * (1.0 + 1e-9) {
                return Ok(omega);
            }
            let share: Vec<f64> = (0..n).map(|i| u[i] * u[i] * kd[i]).collect();
            let top = share.iter().copied().fold(0.0, f64::max).max(f64::MIN_POSITIVE);
            for i in 0..n {
                omega[i] *= (bound / rate).powf((share[i] / top).sqrt());
            }
        }
        let (rate, _) = self.rate(period, &Vector6::zeros(), Some(&kd0(&omega)))?;
        Ok(omega.iter().map(|w| w * (bound / rate).min(1.0)).collect())
    }
}

impl ControlLaw for TaskSpacePd {
    type State = TaskState;
    const NAME: &'static str = "task-space-pd";
    const TABLE: &'static str = "task_space_pd";
    const PARAMS: &'static [ParamSpec] = &[
        ParamSpec::scalar(
            "omega_n",
            "rad/s",
            Constraint::Positive,
            "natural frequency from which the gains derive (default: the sampled-stability bound, ≤ 25 rad/s)",
        ),
        ParamSpec::scalar("zeta", "1", Constraint::Positive, "damping ratio (default 1)"),
        ParamSpec::scalar(
            "Kp",
            "N/m",
            Constraint::Positive,
            "position stiffness K_P (default λ̄_p ω², λ̄_p the effective tip mass)",
        ),
        ParamSpec::scalar("Kd", "N.s/m", Constraint::Positive, "position damping K_D (default 2 ζ ω λ̄_p)"),
        ParamSpec::scalar("Kp_o", "N.m/rad", Constraint::Positive, "orientation stiffness (default λ̄_o ω²)"),
        ParamSpec::scalar("Kd_o", "N.m.s/rad", Constraint::Positive, "orientation damping (default 2 ζ ω λ̄_o)"),
        ParamSpec::joint("Kp_null", "N.m/rad", Constraint::NonNegative, "posture stiffness K_P0 (default M̄ ω²)"),
        ParamSpec::joint("Kd_null", "N.m.s/rad", Constraint::NonNegative, "posture damping K_D0 (default 2 ζ ω M̄)"),
        ParamSpec::switch(
            "velocity_reference",
            "damp ẋ_d − ẋ_e instead of −ẋ_e (default true; equal for a constant x_d)",
        ),
        TASK_PARAMS[0],
        TASK_PARAMS[1],
        TASK_PARAMS[2],
        TASK_PARAMS[3],
    ];
    const SPACE: Space = Space::Task;
    const SUMMARY: &'static str =
        "τ = ĝ(q) + Jᵀ(K_P x̃ − K_D ẋ_e) + N τ_0 (operational-space PD; Lyapunov ½q̇ᵀMq̇ + ½x̃ᵀK_Px̃)";

    fn configure(setup: &Setup, params: &mut ParamSet) -> Result<Self> {
        let model = setup.model;
        let n = model.nv();
        let (kind, damping) = task_setup(model, params)?;
        let posture = params.flag("posture", true)? && kind.rows() != n;
        let velocity_reference = params.flag("velocity_reference", true)?;
        let zeta = params.scalar("zeta", ZETA)?;
        let (lp, lo) = effective_masses(model)?;
        let mbar = mean_inertia_diagonal(model)?;
        let samples = TaskSamples::new(model, kind, damping)?;
        let (kp_null, kd_null) = if posture {
            let start = pd_omega(model, setup.period, &vec![zeta; n], &mbar, OMEGA_MAX)?;
            // the projection changes the modes: keep the posture within half the sampled bound
            let omega0 = samples.posture_omega(setup.period, zeta, &mbar, start, 0.5 * SAMPLED_BOUND)?;
            (
                params.joint("Kp_null", || (0..n).map(|i| mbar[i] * omega0[i] * omega0[i]).collect())?,
                params.joint("Kd_null", || (0..n).map(|i| 2.0 * zeta * omega0[i] * mbar[i]).collect())?,
            )
        } else {
            (DVector::zeros(0), DVector::zeros(0))
        };
        let omega = if params.is_set("omega_n") {
            params.scalar("omega_n", f64::NAN)?
        } else {
            let kd1 = Vector6::new(lp, lp, lp, lo, lo, lo) * (2.0 * zeta);
            let null = posture.then_some(&kd_null);
            let rate = |w: f64| samples.rate(setup.period, &(kd1 * w), null).map(|r| r.0);
            let mut hi = OMEGA_MAX.min(SAMPLED_BOUND / (2.0 * zeta * setup.period));
            if rate(hi)? > SAMPLED_BOUND {
                // the rate grows with ω (a positive semi-definite term more): bisect
                let mut lo_w = 0.0;
                for _ in 0..24 {
                    let mid = 0.5 * (lo_w + hi);
                    if rate(mid)? > SAMPLED_BOUND {
                        hi = mid;
                    } else {
                        lo_w = mid;
                    }
                }
                hi = lo_w;
            }
            params.scalar("omega_n", hi)?
        };
        let kp = params.scalar("Kp", lp * omega * omega)?;
        let kd = params.scalar("Kd", 2.0 * zeta * omega * lp)?;
        let (kp_o, kd_o) = if kind == TaskKind::Pose {
            (params.scalar("Kp_o", lo * omega * omega)?, params.scalar("Kd_o", 2.0 * zeta * omega * lo)?)
        } else {
            (0.0, 0.0)
        };
        Ok(Self {
            kp,
            kd,
            kp_o,
            kd_o,
            kp_null,
            kd_null,
            velocity_reference,
            tk: TaskKinematics::new(model, kind, damping),
            m: DMatrix::zeros(n, n),
            nqd: DVector::zeros(n),
            tau0: DVector::zeros(n),
            ntau0: DVector::zeros(n),
        })
    }

    fn activate(&mut self, ctx: &mut Ctx, input: &Input, _qd: &DVector<f64>) -> Result<Self::State> {
        TaskState::activate(ctx.model, ctx.ws, self.tk.frame, input.q)
    }

    /// Real-time: allocation-free.
    fn output(&mut self, ctx: &mut Ctx, state: &Self::State, input: &Input, out: &mut Output) -> Result<()> {
        crate::error::check_len("q0 (law state)", &state.q0, input.q.len())?;
        let tk = &mut self.tk;
        tk.update(ctx.model, ctx.ws, input, &out.qd, &state.rotation0(), false)?;
        out.tau_law.copy_from(gravity(ctx.model, ctx.ws, input.q)?);
        let rows = tk.kind.rows();
        let mut f = Vector6::zeros();
        for r in 0..rows {
            let (kp, kd) = if r < 3 { (self.kp, self.kd) } else { (self.kp_o, self.kd_o) };
            let vd = if self.velocity_reference { tk.xd_d[r] } else { 0.0 };
            f[r] = kp * tk.e[r] + kd * (vd - tk.xd_e[r]);
        }
        let n = out.tau_law.len();
        for c in 0..n {
            out.tau_law[c] += (0..rows).map(|r| tk.dls.j[(r, c)] * f[r]).sum::<f64>();
        }
        if !self.kp_null.is_empty() {
            tk.dls.project_null(&out.qd, &mut self.nqd);
            for i in 0..n {
                self.tau0[i] = self.kp_null[i] * (state.q0[i] - input.q[i]) - self.kd_null[i] * self.nqd[i];
            }
            tk.dls.project_null(&self.tau0, &mut self.ntau0);
            out.tau_law += &self.ntau0;
        }
        let ep = tk.position_error();
        out.e_norm = ep;
        joint_inertia(ctx.model, ctx.ws, input.q, &mut self.m)?;
        out.lyapunov =
            0.5 * quadratic_form(&self.m, &out.qd) + 0.5 * self.kp * ep * ep + 4.0 * self.kp_o * (1.0 - tk.eta);
        Ok(())
    }

    fn commit(&mut self, _ctx: &mut Ctx, _state: &mut Self::State, _input: &Input, _out: &Output) -> Result<()> {
        Ok(())
    }
}
