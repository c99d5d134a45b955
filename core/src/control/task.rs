//! Shared task-space helpers of the task-space laws and of inverse kinematics (Siciliano et al.,
//! *Robotics*, §3.5–3.7 and §8.6):
//!
//! - the task reference of a joint reference ([`task_reference_from_joints`]):
//!   `x_d = p(q_d)`, `ẋ_d = J_P(q_d) q̇_d`, `ẍ_d = J_P(q_d) q̈_d + J̇_P q̇_d`, and `R_d(q_d)`,
//!   `ω_d = J_O q̇_d`, `ω̇_d = J_O q̈_d + J̇_O q̇_d`;
//! - the task error `x̃ = x_d − x_e` and the orientation error ([`orientation_error`]) `e_O = 2 sgn(Δη) Δε`
//!   of the world-frame quaternion error `ΔQ = {Δη, Δε} = Q_d Q_e⁻¹` (§3.7.3, eq. 3.91 with the factor 2,
//!   so that `e_O ≈ θ r`, the rotation vector, for small errors and `ė_O ≈ ω_d − ω_e`);
//! - damped least squares ([`Dls`]): `J^# = Jᵀ (J Jᵀ + λ² I)⁻¹ = (Jᵀ J + λ² I)⁻¹ Jᵀ` (the push-through
//!   identity: the smaller Gram matrix of the two is factored, so a 3 × 2 planar task inverts a 2 × 2),
//!   with the manipulability-based damping of Nakamura & Hanafusa (1986):
//!   `λ² = λ_max² (1 − w/w₀)²` for `w < w₀`, else 0, `w = √det(G)` (Yoshikawa), `G` the smaller Gram matrix;
//! - the null-space projector `N = I − J^# J` ([`Dls::project_null`]). With the damped inverse above `J^# J`
//!   is symmetric, so `N = Nᵀ = I − Jᵀ J^#ᵀ`: the same matrix projects joint accelerations and torques.
//!
//! Task rows follow [`frame_jacobian`]: world-aligned, linear rows first; the
//! position task uses rows 0–2 (`m = 3`), position + orientation all six (`m = 6`). For the position part the
//! analytical Jacobian equals the geometric linear rows; for the orientation the geometric angular rows are
//! used with the quaternion error (no Euler-angle representation singularity).

use super::defaults::{sample_configurations, SAMPLES};
use super::params::{Constraint, ParamSet, ParamSpec};
use super::TaskReference;
use crate::error::{Error, Result};
use crate::model::Model;
use crate::workspace::Workspace;
use crate::{frame_jacobian, frame_jacobian_dot_qd, frame_placement};
use nalgebra::{
    Cholesky, DMatrix, DVector, Matrix3, Matrix6, Quaternion, Rotation3, UnitQuaternion, Vector3, Vector6, U6,
};
use serde::{Deserialize, Serialize};

/// Writes the task reference of the joint reference `(q_d, q̇_d, q̈_d)` at `frame` into `out` (position,
/// velocity, acceleration and orientation, world frame). Also leaves `J(q_d)` in `ws.jacobian`.
///
/// Real-time: allocation-free.
pub fn task_reference_from_joints(
    model: &Model,
    ws: &mut Workspace,
    frame: usize,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    out: &mut TaskReference,
) -> Result<()> {
    crate::error::check_len("qdd", qdd, model.nv())?;
    let jdqd = *frame_jacobian_dot_qd(model, ws, q, qd, frame)?;
    let jac = frame_jacobian(model, ws, q, frame)?;
    let mut v = jdqd;
    let mut w = Vector6::zeros();
    for j in 0..model.nv() {
        for r in 0..6 {
            w[r] += jac[(r, j)] * qd[j];
            v[r] += jac[(r, j)] * qdd[j];
        }
    }
    let x = frame_placement(model, ws, frame);
    out.x = x.translation;
    out.xd = w.fixed_rows::<3>(0).into_owned();
    out.xdd = v.fixed_rows::<3>(0).into_owned();
    out.orientation = Some(super::OrientationReference {
        rotation: rotation_to_quaternion(&x.rotation),
        angular_velocity: w.fixed_rows::<3>(3).into_owned(),
        angular_acceleration: v.fixed_rows::<3>(3).into_owned(),
    });
    Ok(())
}

/// The unit quaternion of a rotation matrix (Shepperd's method, no iteration).
///
/// Real-time: allocation-free.
#[inline]
pub fn rotation_to_quaternion(r: &Matrix3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*r))
}

/// `(e_O, |Δη|)`: the orientation error `e_O = 2 sgn(Δη) Δε` of `ΔQ = Q_d Q_e⁻¹` (world frame, rad for
/// small errors: `‖e_O‖ = 2 sin(θ/2)` for an error of angle `θ`), and the scalar part `|Δη| = cos(θ/2)`.
/// The sign makes `e_O` point along the shorter rotation (quaternion double cover).
///
/// Real-time: allocation-free.
pub fn orientation_error(r_e: &Matrix3<f64>, q_d: &UnitQuaternion<f64>) -> (Vector3<f64>, f64) {
    let q_e = rotation_to_quaternion(r_e);
    let dq = q_d * q_e.inverse();
    let s = if dq.w < 0.0 { -2.0 } else { 2.0 };
    (dq.imag() * s, dq.w.abs())
}

/// Which task coordinates a task-space law or IK controls.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TaskKind {
    /// Tip position, `m = 3`.
    Position,
    /// Tip position and orientation, `m = 6`.
    Pose,
}

impl TaskKind {
    /// `Pose` when `orientation`, else `Position`.
    pub fn from_orientation(orientation: bool) -> Self {
        if orientation {
            TaskKind::Pose
        } else {
            TaskKind::Position
        }
    }
    /// Number of task coordinates `m`.
    pub fn rows(self) -> usize {
        match self {
            TaskKind::Position => 3,
            TaskKind::Pose => 6,
        }
    }
}

/// Damping of [`Dls`]: `λ² = λ_max² (1 − w/w₀)²` for `w < w₀`, else 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Damping {
    /// `λ_max`, the damping at a singularity (units of `J`: m/rad for position rows).
    pub lambda_max: f64,
    /// `w₀`, the manipulability below which damping starts (units of `√det G`).
    pub w0: f64,
}

/// Fraction of the sampled mean manipulability below which damping starts (default `w₀`).
pub const W0_FRACTION: f64 = 0.1;
/// Fraction of the sampled RMS singular value used as the default `λ_max`.
pub const LAMBDA_FRACTION: f64 = 0.1;

impl Damping {
    /// Defaults for `model`'s `frame` and task: `w₀ =` [`W0_FRACTION`] `· w̄` and `λ_max =`
    /// [`LAMBDA_FRACTION`] `· σ̄`, with `w̄` the mean manipulability and `σ̄ = √(tr Ḡ / r)` the RMS singular
    /// value of `J` over [`sample_configurations`] (so the defaults scale with the arm). May allocate.
    pub fn from_samples(model: &Model, frame: usize, kind: TaskKind) -> Result<Self> {
        let mut ws = Workspace::new(model);
        let mut dls = Dls::new(kind.rows(), model.nv(), Damping { lambda_max: 0.0, w0: 0.0 });
        let qs = sample_configurations(model, SAMPLES);
        let (mut w_sum, mut s2_sum) = (0.0, 0.0);
        for q in &qs {
            dls.load(frame_jacobian(model, &mut ws, q, frame)?);
            let (w, trace) = dls.gram_measures();
            w_sum += w;
            s2_sum += trace / dls.rank_dim() as f64;
        }
        let k = qs.len() as f64;
        Ok(Self { lambda_max: LAMBDA_FRACTION * (s2_sum / k).sqrt(), w0: W0_FRACTION * w_sum / k })
    }
}

/// Damped least squares inverse `J^#` of an `m × n` task Jacobian (`m ≤ 6`), factored once per tick
/// into fixed-size storage: [`load`](Self::load) `J`, [`factor`](Self::factor), then
/// [`solve`](Self::solve) `J^# r`, [`project_null`](Self::project_null) `(I − J^# J) v`.
#[derive(Clone, Debug)]
pub struct Dls {
    m: usize,
    n: usize,
    /// The task Jacobian in the first `m` rows (`6 × n`).
    pub j: DMatrix<f64>,
    /// Damping rule.
    pub damping: Damping,
    /// `λ²` used by the last [`factor`](Self::factor).
    pub lambda2: f64,
    /// `w = √det G` of the last [`factor`](Self::factor).
    pub manipulability: f64,
    chol: Option<Cholesky<f64, U6>>,
    scratch: DVector<f64>,
}

impl Dls {
    /// A solver for `m` task rows and `n` joints. Allocates.
    pub fn new(m: usize, n: usize, damping: Damping) -> Self {
        Self {
            m,
            n,
            j: DMatrix::zeros(6, n),
            damping,
            lambda2: 0.0,
            manipulability: 0.0,
            chol: None,
            scratch: DVector::zeros(n),
        }
    }

    /// Task rows `m`.
    pub fn rows(&self) -> usize {
        self.m
    }

    /// Whether the `m × m` Gram matrix `J Jᵀ` is factored (`m ≤ n`), else the `n × n` one `Jᵀ J`.
    fn row_space(&self) -> bool {
        self.m <= self.n
    }

    fn rank_dim(&self) -> usize {
        self.m.min(self.n)
    }

    /// Copies the first `m` rows of a `6 × n` frame Jacobian.
    ///
    /// Real-time: allocation-free.
    pub fn load(&mut self, jacobian: &DMatrix<f64>) {
        for c in 0..self.n {
            for r in 0..self.m {
                self.j[(r, c)] = jacobian[(r, c)];
            }
        }
    }

    /// Zeroes column `c` of `J` (a joint held at a limit by IK).
    pub fn zero_column(&mut self, c: usize) {
        self.j.column_mut(c).fill(0.0);
    }

    /// The smaller Gram matrix `G` (`r × r`, `r = min(m, n)`) padded with the identity to 6 × 6.
    fn gram(&self) -> Matrix6<f64> {
        let mut g = Matrix6::identity();
        let r = self.rank_dim();
        for a in 0..r {
            for b in 0..=a {
                let mut s = 0.0;
                if self.row_space() {
                    for c in 0..self.n {
                        s += self.j[(a, c)] * self.j[(b, c)];
                    }
                } else {
                    for k in 0..self.m {
                        s += self.j[(k, a)] * self.j[(k, b)];
                    }
                }
                g[(a, b)] = s;
                g[(b, a)] = s;
            }
        }
        g
    }

    /// `(√det G, tr G)` of the loaded `J`.
    fn gram_measures(&self) -> (f64, f64) {
        let g = self.gram();
        let r = self.rank_dim();
        (g.determinant().max(0.0).sqrt(), (0..r).map(|i| g[(i, i)]).sum())
    }

    /// Factors `G + λ² I` with the damping for the loaded `J`; `λ² = λ_max²` is retried if `G + λ² I` is not
    /// numerically positive definite.
    ///
    /// Real-time: allocation-free.
    pub fn factor(&mut self) -> Result<()> {
        let g = self.gram();
        let r = self.rank_dim();
        let chol = g.cholesky();
        self.manipulability = chol.as_ref().map_or(0.0, |c| {
            let l = c.l_dirty();
            (0..r).map(|i| l[(i, i)]).product::<f64>()
        });
        let Damping { lambda_max, w0 } = self.damping;
        self.lambda2 =
            if self.manipulability < w0 { (lambda_max * (1.0 - self.manipulability / w0)).powi(2) } else { 0.0 };
        self.chol = if self.lambda2 == 0.0 { chol } else { Self::damped(g, r, self.lambda2) };
        if self.chol.is_none() {
            self.lambda2 = lambda_max * lambda_max;
            self.chol = Self::damped(g, r, self.lambda2);
        }
        if self.chol.is_none() {
            return Err(Error::Control {
                law: "damped least squares",
                reason: "J Jᵀ + λ² I is singular (set lambda_max > 0)".into(),
            });
        }
        Ok(())
    }

    /// Factors `G + λ² I` with a given `λ²` (IK's error-dependent damping), instead of the rule.
    ///
    /// Real-time: allocation-free.
    pub fn factor_with(&mut self, lambda2: f64) -> Result<()> {
        let g = self.gram();
        self.lambda2 = lambda2;
        self.chol = Self::damped(g, self.rank_dim(), lambda2);
        if self.chol.is_none() {
            return Err(Error::Control {
                law: "damped least squares",
                reason: "J Jᵀ + λ² I is singular (λ = 0)".into(),
            });
        }
        Ok(())
    }

    fn damped(mut g: Matrix6<f64>, r: usize, lambda2: f64) -> Option<Cholesky<f64, U6>> {
        for i in 0..r {
            g[(i, i)] += lambda2;
        }
        g.cholesky()
    }

    /// `out = J^# rhs` (`rhs`: the first `m` entries are used).
    ///
    /// Real-time: allocation-free.
    pub fn solve(&self, rhs: &Vector6<f64>, out: &mut DVector<f64>) {
        let Some(chol) = &self.chol else {
            out.fill(0.0);
            return;
        };
        if self.row_space() {
            let mut v = Vector6::zeros();
            v.rows_mut(0, self.m).copy_from(&rhs.rows(0, self.m));
            chol.solve_mut(&mut v);
            for c in 0..self.n {
                out[c] = (0..self.m).map(|r| self.j[(r, c)] * v[r]).sum();
            }
        } else {
            let mut u = Vector6::zeros();
            for c in 0..self.n {
                u[c] = (0..self.m).map(|r| self.j[(r, c)] * rhs[r]).sum();
            }
            chol.solve_mut(&mut u);
            for c in 0..self.n {
                out[c] = u[c];
            }
        }
    }

    /// `y = (J Jᵀ + λ² I)⁻¹ rhs` (first `m` entries) when `m ≤ n`, so that `J^# rhs = Jᵀ y`; `None` when
    /// `m > n` (the factored Gram matrix is then `Jᵀ J`) or nothing is factored.
    ///
    /// Real-time: allocation-free.
    pub fn gram_solve(&self, rhs: &Vector6<f64>) -> Option<Vector6<f64>> {
        let chol = self.chol.as_ref().filter(|_| self.row_space())?;
        let mut v = Vector6::zeros();
        v.rows_mut(0, self.m).copy_from(&rhs.rows(0, self.m));
        chol.solve_mut(&mut v);
        Some(v)
    }

    /// `J v` into the first `m` entries (the rest zero).
    ///
    /// Real-time: allocation-free.
    pub fn apply(&self, v: &DVector<f64>) -> Vector6<f64> {
        let mut out = Vector6::zeros();
        for r in 0..self.m {
            out[r] = (0..self.n).map(|c| self.j[(r, c)] * v[c]).sum();
        }
        out
    }

    /// `out = (I − J^# J) v`, the null-space projection (`N` symmetric: also `(I − Jᵀ J^#ᵀ) v`).
    ///
    /// Real-time: allocation-free.
    pub fn project_null(&mut self, v: &DVector<f64>, out: &mut DVector<f64>) {
        let jv = self.apply(v);
        let mut s = std::mem::take(&mut self.scratch);
        self.solve(&jv, &mut s);
        for i in 0..self.n {
            out[i] = v[i] - s[i];
        }
        self.scratch = s;
    }
}

/// The measured tip state and the task error for one tick, shared by the task-space laws.
#[derive(Clone, Debug)]
pub struct TaskKinematics {
    /// Tip frame index.
    pub frame: usize,
    /// Position or pose.
    pub kind: TaskKind,
    /// The reference in use this tick.
    pub reference: TaskReference,
    /// `J(q)` (task rows) and its damped inverse.
    pub dls: Dls,
    /// Task error `[x̃; e_O]` (m; rad), first `m` entries.
    pub e: Vector6<f64>,
    /// `ẋ_e = J q̇` of the tip, `[v; ω]`.
    pub xd_e: Vector6<f64>,
    /// `ẋ_d`, `[v_d; ω_d]`.
    pub xd_d: Vector6<f64>,
    /// `ẍ_d`, `[a_d; ω̇_d]`.
    pub xdd_d: Vector6<f64>,
    /// `J̇ q̇` of the tip (filled when asked for).
    pub jdot_qd: Vector6<f64>,
    /// `|Δη|` of the orientation error (1 for the position task).
    pub eta: f64,
}

impl TaskKinematics {
    /// For `model`'s tip frame. May allocate.
    pub fn new(model: &Model, kind: TaskKind, damping: Damping) -> Self {
        let zero =
            TaskReference { x: Vector3::zeros(), xd: Vector3::zeros(), xdd: Vector3::zeros(), orientation: None };
        Self {
            frame: model.tip_frame(),
            kind,
            reference: zero,
            dls: Dls::new(kind.rows(), model.nv(), damping),
            e: Vector6::zeros(),
            xd_e: Vector6::zeros(),
            xd_d: Vector6::zeros(),
            xdd_d: Vector6::zeros(),
            jdot_qd: Vector6::zeros(),
            eta: 1.0,
        }
    }

    /// Updates the reference (`task`, or the forward kinematics of the joint reference when `None`; a missing
    /// orientation holds `hold_rotation`), `J(q)` and its factorization, the errors and tip velocities,
    /// and `J̇ q̇` when `with_jdot`.
    ///
    /// Real-time: allocation-free.
    pub fn update(
        &mut self,
        model: &Model,
        ws: &mut Workspace,
        input: &super::Input,
        qd: &DVector<f64>,
        hold_rotation: &UnitQuaternion<f64>,
        with_jdot: bool,
    ) -> Result<()> {
        match input.task {
            Some(t) => self.reference = *t,
            None => task_reference_from_joints(
                model,
                ws,
                self.frame,
                input.q_ref,
                input.qd_ref,
                input.qdd_ref,
                &mut self.reference,
            )?,
        }
        if with_jdot {
            self.jdot_qd = *frame_jacobian_dot_qd(model, ws, input.q, qd.as_slice(), self.frame)?;
        }
        self.dls.load(frame_jacobian(model, ws, input.q, self.frame)?);
        let x = frame_placement(model, ws, self.frame);
        let r = &self.reference;
        self.e.fixed_rows_mut::<3>(0).copy_from(&(r.x - x.translation));
        self.xd_d.fixed_rows_mut::<3>(0).copy_from(&r.xd);
        self.xdd_d.fixed_rows_mut::<3>(0).copy_from(&r.xdd);
        self.eta = 1.0;
        if self.kind == TaskKind::Pose {
            let (rot, w, wd) = match &r.orientation {
                Some(o) => (o.rotation, o.angular_velocity, o.angular_acceleration),
                None => (*hold_rotation, Vector3::zeros(), Vector3::zeros()),
            };
            let (e_o, eta) = orientation_error(&x.rotation, &rot);
            self.e.fixed_rows_mut::<3>(3).copy_from(&e_o);
            self.xd_d.fixed_rows_mut::<3>(3).copy_from(&w);
            self.xdd_d.fixed_rows_mut::<3>(3).copy_from(&wd);
            self.eta = eta;
        }
        self.xd_e = self.dls.apply(qd);
        self.dls.factor()
    }

    /// `‖x̃‖`, the position error norm (m).
    pub fn position_error(&self) -> f64 {
        self.e.fixed_rows::<3>(0).norm()
    }
}

/// The evolving state of the task-space laws: what was measured at activation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TaskState {
    /// `q_0`, the configuration at activation: the null-space posture target (rad / m).
    pub q0: Vec<f64>,
    /// The tip orientation at activation as a unit quaternion `[w, x, y, z]`: held when the orientation
    /// task has no orientation reference.
    pub rotation0: [f64; 4],
}

impl TaskState {
    /// From the measured `q` at activation.
    pub fn activate(model: &Model, ws: &mut Workspace, frame: usize, q: &[f64]) -> Result<Self> {
        crate::forward_kinematics(model, ws, q)?;
        let r = rotation_to_quaternion(&ws.o_m_f[frame].rotation);
        Ok(Self { q0: q.to_vec(), rotation0: [r.w, r.i, r.j, r.k] })
    }

    /// `rotation0` as a unit quaternion.
    pub fn rotation0(&self) -> UnitQuaternion<f64> {
        let [w, x, y, z] = self.rotation0;
        UnitQuaternion::new_normalize(Quaternion::new(w, x, y, z))
    }
}

/// Parameters shared by the task-space laws.
pub(crate) const TASK_PARAMS: [ParamSpec; 4] = [
    ParamSpec::switch("orientation", "track position and orientation (6 task rows, quaternion error) instead of position only (3 rows; default false)"),
    ParamSpec::switch("posture", "null-space posture task toward the configuration at activation when n ≠ m (default true)"),
    ParamSpec::scalar("lambda_max", "1", Constraint::NonNegative, "DLS damping at a singularity, units of J (default 0.1 × RMS singular value of J over sampled configurations)"),
    ParamSpec::scalar("w_0", "1", Constraint::NonNegative, "manipulability √det(G) below which DLS damping starts (default 0.1 × its sampled mean)"),
];

/// Resolves `orientation`, `lambda_max`, `w_0`: the task kind and the damping.
pub(crate) fn task_setup(model: &Model, p: &mut ParamSet) -> Result<(TaskKind, Damping)> {
    let kind = TaskKind::from_orientation(p.flag("orientation", false)?);
    let d = Damping::from_samples(model, model.tip_frame(), kind)?;
    let lambda_max = p.scalar("lambda_max", d.lambda_max)?;
    let w0 = p.scalar("w_0", d.w0)?;
    Ok((kind, Damping { lambda_max, w0 }))
}
