//! A task-space path as a joint trajectory: second-order closed-loop inverse kinematics (CLIK;
//! Siciliano et al., *Robotics*, §3.7.2, second-order algorithms, and §3.5.3 for the null space),
//!
//! ```text
//! q̈ = (I − H) β + H [a₀ + (J H)^#_Λ (r − J ((I − H) β + H a₀))]
//! r  = ẍ_d − J̇ q̇ + K_D (ẋ_d − J q̇) + K_P e,   e = [x_d − p(q); e_O(R_d, R(q))],   K_P = ω², K_D = 2ω
//! a₀ = q̈_p + 2ω_p (q̇_p − q̇) + ω_p² (q_p − q)         (posture q_p(t), in the null space)
//! β_i^± = −2ω_L q̇_i − ω_L² (q_i − q_i^±)              (q̈_i ≥ β_i^− and q̈_i ≤ β_i^+: the joint limits)
//! (J H)^#_Λ = (J H)ᵀ Σ_k u_k u_kᵀ / (s_k² + λ_k²),   λ_k² = λ_max² (1 − s_k²/ε²) if s_k < ε, else 0
//! ```
//!
//! integrated from `(q_start, q̇₀ = J^#_Λ ẋ_d(t₀))` by the classical Runge–Kutta method, one step per
//! sample. The samples are therefore one trajectory: `q̇` is the derivative of `q` and `q̈` that of `q̇` up
//! to the RK4 error, and their central differences agree with them to `Δt² q⃛/6` (see the tests).
//!
//! - Where `H = I` and every `s_k ≥ ε` (`J` of full row rank, no joint at a bound) `(J H)^#_Λ` is the
//!   pseudo-inverse, `J q̈ = r`, so `ë + K_D ė + K_P e = 0` (exactly for the position, to first order for
//!   `e_O`, §3.7.3): the path is followed with the error it starts with, zero for a path starting at the
//!   tip pose of `q_start` (up to the integration error). The null-space motion `(I − J⁺J) a₀` tracks the
//!   posture `q_p(t)` (`q_start` held, or a joint trajectory, [`joint_trajectory_with_posture`]) as a
//!   critically damped spring, so a redundant arm does not drift along its self-motion and ends where
//!   the posture does if the task allows it. Where the task is damped (singular directions) `a₀` also
//!   decides how the arm moves.
//! - `(s_k², u_k)` are the eigenpairs of `J H² Jᵀ`: only the directions with a small singular value are
//!   damped (Maciejewski & Klein, 1988), with the rule of Chiaverini (1997, *IEEE T-RA* 13(3)), so `q̈`
//!   stays bounded through and near singularities, where the path cannot be followed and the tip leaves
//!   it; [`PathDeviation`] reports by how much.
//! - Joint limits `q_i^± = upper/lower ∓ limit_margin · (upper − lower)` (by default the control layer's
//!   soft-stop margin, so that the reference does not ask a controller to press into its soft stops) as
//!   bounds on `q̈` (saturation in the null space, Flacco, De Luca & Khatib, 2015, *IEEE T-RO* 31(3)): a
//!   joint whose `q̈_i` would pass its bound by `δ_i` is faded out of the task, `h_i = 1 − σ(δ_i / a_s)`
//!   (`σ(x) = 3x² − 2x³` on `[0, 1]`, `a_s` = `limit_softness`), and held at the bound instead; the others
//!   redo the task, and the passes repeat (at most `n + 1`, `h` never raised) until no bound is passed.
//!   Held (`h_i = 0`, `q̈_i = β_i`) the joint is a critically damped spring–damper on the limit, which it
//!   therefore does not pass from inside; fading instead of switching keeps `q̈` continuous in
//!   `(q, q̇, t)` (a switch would jump where the damping of the reduced task differs), at the price of a
//!   small excursion past the bound while `h_i` falls (`≈ a_s / ω_L²`, measured ≤ 5e-5 rad on the Panda).

use crate::control::defaults::{sample_configurations, SAMPLES};
use crate::control::limits::SOFT_STOP_MARGIN;
use crate::control::task::{orientation_error, rotation_to_quaternion, TaskKind};
use crate::control::{KnownTrajectory, TaskReference};
use crate::error::{check_finite, check_len, Error, Result};
use crate::model::Model;
use crate::simulation::ReferenceSource;
use crate::workspace::Workspace;
use crate::{forward_kinematics, frame_jacobian, frame_jacobian_dot_qd, frame_placement};
use nalgebra::{DMatrix, Matrix6, SymmetricEigen, UnitQuaternion, Vector6};

/// Default `ε` and `λ_max` as fractions of the RMS singular value `σ̄` of `J` over sampled configurations.
pub const SINGULAR_FRACTION: f64 = 0.1;

/// Settings of [`joint_trajectory`] and [`Clik`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathConfig {
    /// Position, or position and orientation.
    pub kind: TaskKind,
    /// `ω`, the bandwidth of the task error dynamics (rad/s), default 10.
    pub omega: f64,
    /// `ω_p`, the bandwidth of the null-space posture tracking (rad/s), default 5; 0: the minimum-norm
    /// motion (the null space then drifts).
    pub posture_omega: f64,
    /// `ε`, the singular value below which damping starts (units of `J`); `None`:
    /// [`SINGULAR_FRACTION`]` · σ̄`.
    pub epsilon: Option<f64>,
    /// `λ_max`, the damping at a singularity (units of `J`); `None`: [`SINGULAR_FRACTION`]` · σ̄`.
    pub lambda_max: Option<f64>,
    /// The joint limits kept, as a margin inside each finite range (fraction of the range, < 0.5),
    /// default the control layer's soft-stop margin, 0.05 (the default runs start inside).
    pub limit_margin: f64,
    /// `ω_L`, the bandwidth of the braking toward a limit (rad/s), default 20.
    pub limit_omega: f64,
    /// `a_s`, the excess of `q̈_i` over its bound across which joint `i` is faded out of the task
    /// (rad/s² or m/s²), default 0.2: `q̈` stays continuous where joints are held or released.
    pub limit_softness: f64,
    /// A sample farther than this from the path is an [`Error::IkUnreachable`] (m), default 1e-6;
    /// `f64::INFINITY` accepts any deviation (then read [`JointTrajectory::deviation`]).
    pub max_deviation: f64,
    /// The same for the orientation error `‖e_O‖` (rad), default 1e-5.
    pub max_orientation_deviation: f64,
}

impl Default for PathConfig {
    fn default() -> Self {
        Self {
            kind: TaskKind::Position,
            omega: 10.0,
            posture_omega: 5.0,
            epsilon: None,
            lambda_max: None,
            limit_margin: SOFT_STOP_MARGIN,
            limit_omega: 20.0,
            limit_softness: 0.2,
            max_deviation: 1e-6,
            max_orientation_deviation: 1e-5,
        }
    }
}

impl PathConfig {
    fn check(&self) -> Result<()> {
        let optional = |v: Option<f64>| v.unwrap_or(1.0);
        for (name, v, zero_ok) in [
            ("ik.omega", self.omega, false),
            ("ik.posture_omega", self.posture_omega, true),
            ("ik.epsilon", optional(self.epsilon), true),
            ("ik.lambda_max", optional(self.lambda_max), false),
            ("ik.limit_omega", self.limit_omega, false),
            ("ik.limit_softness", self.limit_softness, false),
        ] {
            if !(v.is_finite() && (v > 0.0 || (zero_ok && v == 0.0))) {
                return Err(Error::InvalidParameter {
                    name: name.into(),
                    value: v,
                    reason: if zero_ok { "must be finite and ≥ 0" } else { "must be finite and > 0" }.into(),
                });
            }
        }
        if !(0.0..0.5).contains(&self.limit_margin) {
            return Err(Error::InvalidParameter {
                name: "ik.limit_margin".into(),
                value: self.limit_margin,
                reason: "must be a fraction of the range in [0, 0.5)".into(),
            });
        }
        for (name, v) in
            [("ik.max_deviation", self.max_deviation), ("ik.max_orientation_deviation", self.max_orientation_deviation)]
        {
            if v.is_nan() || v <= 0.0 {
                return Err(Error::InvalidParameter {
                    name: name.into(),
                    value: v,
                    reason: "must be > 0 (f64::INFINITY: no limit)".into(),
                });
            }
        }
        Ok(())
    }
}

/// The sample times `t_k = t₀ + k Δt`, `k = 0 … count − 1` (time as `k Δt`, never accumulated).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ticks {
    /// `t₀` (s).
    pub t0: f64,
    /// `Δt` (s), > 0: also the integration step.
    pub dt: f64,
    /// Number of samples, ≥ 1.
    pub count: usize,
}

/// How far a [`JointTrajectory`]'s tip strayed from its path (at the samples) and past the joint limits.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PathDeviation {
    /// Largest `‖x_d − p(q)‖` (m).
    pub position: f64,
    /// Its time (s).
    pub position_t: f64,
    /// Largest `‖e_O‖` (rad; 0 for a position task).
    pub orientation: f64,
    /// Its time (s).
    pub orientation_t: f64,
    /// Largest excursion of a joint past a limit (rad or m; 0 when the limits were kept).
    pub limit: f64,
}

/// The CLIK law of the module doc for one model's tip frame, with preallocated storage: the joint
/// acceleration of a state `(q, q̇)` for a target.
#[derive(Clone, Debug)]
pub struct Clik {
    model: Model,
    ws: Workspace,
    frame: usize,
    kind: TaskKind,
    omega: f64,
    posture_omega: f64,
    epsilon: f64,
    lambda_max: f64,
    limit_omega: f64,
    /// `(q⁻, q⁺)` per joint (±∞ without finite limits).
    bounds: Vec<(f64, f64)>,
    posture: Vec<f64>,
    posture_qd: Vec<f64>,
    posture_qdd: Vec<f64>,
    hold: UnitQuaternion<f64>,
    j: DMatrix<f64>,
    jh: DMatrix<f64>,
    h: Vec<f64>,
    fixed: Vec<f64>,
    z: Vec<f64>,
    bound: Vec<(f64, f64)>,
    held: Vec<f64>,
    limit_softness: f64,
}

impl Clik {
    /// The law for `model`'s tip frame with the posture `q_p` (also the orientation held by a pose target
    /// without one: that of `q_p`). Resolves the default `ε`, `λ_max` by sampling. May allocate.
    pub fn new(model: &Model, config: &PathConfig, posture: &[f64]) -> Result<Self> {
        config.check()?;
        let n = model.nv();
        check_len("q_p", posture, n)?;
        check_finite("q_p", posture)?;
        let frame = model.tip_frame();
        let mut ws = Workspace::new(model);
        let sigma = match (config.epsilon, config.lambda_max) {
            (Some(_), Some(_)) => 0.0,
            _ => rms_singular_value(model, &mut ws, frame, config.kind)?,
        };
        forward_kinematics(model, &mut ws, posture)?;
        let hold = rotation_to_quaternion(&ws.o_m_f[frame].rotation);
        Ok(Self {
            model: model.clone(),
            ws,
            frame,
            kind: config.kind,
            omega: config.omega,
            posture_omega: config.posture_omega,
            epsilon: config.epsilon.unwrap_or(SINGULAR_FRACTION * sigma),
            lambda_max: config.lambda_max.unwrap_or(SINGULAR_FRACTION * sigma),
            limit_omega: config.limit_omega,
            bounds: model
                .joints()
                .iter()
                .map(|j| {
                    let (lo, hi) = (j.limits().lower, j.limits().upper);
                    let m = config.limit_margin * (hi - lo);
                    if m.is_finite() {
                        (lo + m, hi - m)
                    } else {
                        (lo, hi)
                    }
                })
                .collect(),
            posture: posture.to_vec(),
            posture_qd: vec![0.0; n],
            posture_qdd: vec![0.0; n],
            hold,
            j: DMatrix::zeros(6, n),
            jh: DMatrix::zeros(6, n),
            h: vec![1.0; n],
            fixed: vec![0.0; n],
            z: vec![0.0; n],
            bound: vec![(0.0, 0.0); n],
            held: vec![0.0; n],
            limit_softness: config.limit_softness,
        })
    }

    /// Sets the posture `(q_p, q̇_p, q̈_p)` (slices of the model's length).
    ///
    /// Real-time: allocation-free.
    pub fn set_posture(&mut self, q: &[f64], qd: &[f64], qdd: &[f64]) -> Result<()> {
        let n = self.model.nv();
        for (what, v) in [("q_p", q), ("qd_p", qd), ("qdd_p", qdd)] {
            check_len(what, v, n)?;
            check_finite(what, v)?;
        }
        self.posture.copy_from_slice(q);
        self.posture_qd.copy_from_slice(qd);
        self.posture_qdd.copy_from_slice(qdd);
        Ok(())
    }

    /// `(ε, λ_max)` in use (units of `J`).
    pub fn damping(&self) -> (f64, f64) {
        (self.epsilon, self.lambda_max)
    }

    /// `q̈` of the module doc at `(q, q̇)` for `target` into `qdd`; returns the task error
    /// `(‖x̃‖ (m), ‖e_O‖ (rad))` at `q`.
    ///
    /// Real-time: allocation-free.
    pub fn acceleration(
        &mut self,
        target: &TaskReference,
        q: &[f64],
        qd: &[f64],
        qdd: &mut [f64],
    ) -> Result<(f64, f64)> {
        let n = self.model.nv();
        for (what, v) in [("q", q), ("qd", qd), ("qdd", &*qdd)] {
            check_len(what, v, n)?;
        }
        check_finite("x_d", target.x.as_slice())?;
        let jdqd = *frame_jacobian_dot_qd(&self.model, &mut self.ws, q, qd, self.frame)?;
        let (e, xd, xdd) = self.load(target, q)?;
        let (kp, kd) = (self.omega * self.omega, 2.0 * self.omega);
        let mut r = Vector6::zeros();
        for a in 0..self.kind.rows() {
            let v: f64 = (0..n).map(|c| self.j[(a, c)] * qd[c]).sum();
            r[a] = xdd[a] - jdqd[a] + kd * (xd[a] - v) + kp * e[a];
        }
        self.bounds_at(q, qd);
        self.h.fill(1.0);
        // saturation in the null space, faded: h_i = 1 − σ(excess_i / softness), never raised
        for _ in 0..=n {
            self.solve_with_h(&r, q, qd, qdd);
            let mut lowered = false;
            for (i, a) in qdd.iter().enumerate() {
                let (lo, hi) = self.bound[i];
                let (excess, side) = if lo - a > a - hi { (lo - a, lo) } else { (a - hi, hi) };
                if excess > 0.0 {
                    let x = (excess / self.limit_softness).min(1.0);
                    let h = 1.0 - x * x * (3.0 - 2.0 * x);
                    if h < self.h[i] {
                        (self.h[i], self.held[i]) = (h, side);
                        lowered = true;
                    }
                }
            }
            if !lowered {
                break;
            }
        }
        check_finite("qdd", qdd)?;
        Ok((e.fixed_rows::<3>(0).norm(), e.fixed_rows::<3>(3).norm()))
    }

    /// `q̇ = J^#_Λ ẋ_d` (all joints active), the damped minimum-norm rates of `target`'s velocity at `q` (the
    /// initial state of [`joint_trajectory`]; joint limits are not checked here).
    ///
    /// Real-time: allocation-free.
    pub fn velocity(&mut self, target: &TaskReference, q: &[f64], qd: &mut [f64]) -> Result<()> {
        check_len("qd", qd, self.model.nv())?;
        let (_, xd, _) = self.load(target, q)?;
        self.h.fill(1.0);
        self.scale_columns();
        self.damped_solve(&xd);
        qd.copy_from_slice(&self.z);
        Ok(())
    }

    /// Loads the task rows of `J(q)` and returns `(e, ẋ_d, ẍ_d)` (linear first; angular rows zero for a
    /// position task).
    fn load(&mut self, target: &TaskReference, q: &[f64]) -> Result<(Vector6<f64>, Vector6<f64>, Vector6<f64>)> {
        let rows = self.kind.rows();
        let jac = frame_jacobian(&self.model, &mut self.ws, q, self.frame)?;
        for c in 0..self.model.nv() {
            for a in 0..6 {
                self.j[(a, c)] = if a < rows { jac[(a, c)] } else { 0.0 };
            }
        }
        let x = frame_placement(&self.model, &self.ws, self.frame);
        let (mut e, mut xd, mut xdd) = (Vector6::zeros(), Vector6::zeros(), Vector6::zeros());
        e.fixed_rows_mut::<3>(0).copy_from(&(target.x - x.translation));
        xd.fixed_rows_mut::<3>(0).copy_from(&target.xd);
        xdd.fixed_rows_mut::<3>(0).copy_from(&target.xdd);
        if self.kind == TaskKind::Pose {
            let rotation = match &target.orientation {
                Some(o) => {
                    xd.fixed_rows_mut::<3>(3).copy_from(&o.angular_velocity);
                    xdd.fixed_rows_mut::<3>(3).copy_from(&o.angular_acceleration);
                    o.rotation
                }
                None => self.hold,
            };
            e.fixed_rows_mut::<3>(3).copy_from(&orientation_error(&x.rotation, &rotation).0);
        }
        Ok((e, xd, xdd))
    }

    /// The acceleration bounds `[β⁻, β⁺]` of every joint at `(q, q̇)` (unbounded without finite limits).
    fn bounds_at(&mut self, q: &[f64], qd: &[f64]) {
        let wl = self.limit_omega;
        for (i, &(lo, hi)) in self.bounds.iter().enumerate() {
            let brake = |edge: f64| -2.0 * wl * qd[i] - wl * wl * (q[i] - edge);
            self.bound[i] = (
                if lo.is_finite() { brake(lo) } else { f64::NEG_INFINITY },
                if hi.is_finite() { brake(hi) } else { f64::INFINITY },
            );
        }
    }

    /// `J H` from the loaded `J` and `h`.
    fn scale_columns(&mut self) {
        for (c, h) in self.h.iter().enumerate() {
            for a in 0..6 {
                self.jh[(a, c)] = self.j[(a, c)] * h;
            }
        }
    }

    /// `q̈` of the module doc for the current `H` (held joints at the bound they pass).
    fn solve_with_h(&mut self, r: &Vector6<f64>, q: &[f64], qd: &[f64], qdd: &mut [f64]) {
        let wp = self.posture_omega;
        let n = self.model.nv();
        for i in 0..n {
            let a0 = self.posture_qdd[i] + 2.0 * wp * (self.posture_qd[i] - qd[i]) + wp * wp * (self.posture[i] - q[i]);
            let h = self.h[i];
            self.fixed[i] = if h < 1.0 { (1.0 - h) * self.held[i] + h * a0 } else { a0 };
        }
        self.scale_columns();
        let mut rr = *r;
        for a in 0..self.kind.rows() {
            rr[a] -= (0..n).map(|c| self.j[(a, c)] * self.fixed[c]).sum::<f64>();
        }
        self.damped_solve(&rr);
        for (i, a) in qdd.iter_mut().enumerate() {
            *a = self.fixed[i] + self.h[i] * self.z[i];
        }
    }

    /// `z = (J H)^#_Λ r` with the damping of the module doc, from the eigenpairs of `J H² Jᵀ`.
    fn damped_solve(&mut self, r: &Vector6<f64>) {
        let (rows, n) = (self.kind.rows(), self.model.nv());
        let mut g = Matrix6::zeros();
        for a in 0..rows {
            for b in 0..=a {
                let s: f64 = (0..n).map(|c| self.jh[(a, c)] * self.jh[(b, c)]).sum();
                g[(a, b)] = s;
                g[(b, a)] = s;
            }
        }
        let eig = SymmetricEigen::new(g);
        let (eps2, lmax2) = (self.epsilon * self.epsilon, self.lambda_max * self.lambda_max);
        let mut y = Vector6::zeros();
        for k in 0..6 {
            let s2 = eig.eigenvalues[k].max(0.0);
            let l2 = if s2 < eps2 { lmax2 * (1.0 - s2 / eps2) } else { 0.0 };
            if s2 + l2 > 0.0 {
                let u = eig.eigenvectors.column(k);
                y += u * (u.dot(r) / (s2 + l2));
            }
        }
        for c in 0..n {
            self.z[c] = (0..rows).map(|a| self.jh[(a, c)] * y[a]).sum();
        }
    }
}

/// `σ̄ = √(mean tr(J Jᵀ) / min(m, n))` over [`sample_configurations`]: the RMS singular value of the task
/// rows of `J`.
fn rms_singular_value(model: &Model, ws: &mut Workspace, frame: usize, kind: TaskKind) -> Result<f64> {
    let qs = sample_configurations(model, SAMPLES);
    let rows = kind.rows();
    let mut sum = 0.0;
    for q in &qs {
        let j = frame_jacobian(model, ws, q, frame)?;
        sum += j.rows(0, rows).norm_squared();
    }
    Ok((sum / (qs.len().max(1) * rows.min(model.nv()).max(1)) as f64).sqrt())
}

/// A joint-space trajectory: `q`, `q̇`, `q̈` at times `t` (strictly increasing), as IK made it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct JointTrajectory {
    t: Vec<f64>,
    q: Vec<Vec<f64>>,
    qd: Vec<Vec<f64>>,
    qdd: Vec<Vec<f64>>,
    deviation: PathDeviation,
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
    /// How far the tip strayed from the path at the samples, and past the joint limits.
    pub fn deviation(&self) -> &PathDeviation {
        &self.deviation
    }

    /// The samples as a [`KnownTrajectory`] (meaningful when they are the control ticks `t_k = k T`).
    pub fn to_known(&self) -> KnownTrajectory {
        KnownTrajectory { q: self.q.clone(), qd: self.qd.clone(), qdd: self.qdd.clone() }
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
        let (d00, d10, d01, d11) =
            (6.0 * s * s - 6.0 * s, 3.0 * s * s - 4.0 * s + 1.0, -6.0 * s * s + 6.0 * s, 3.0 * s * s - 2.0 * s);
        for i in 0..q.len() {
            let (q0, q1, v0, v1) = (self.q[k][i], self.q[k + 1][i], self.qd[k][i], self.qd[k + 1][i]);
            q[i] = h00 * q0 + h10 * h * v0 + h01 * q1 + h11 * h * v1;
            qd[i] = (d00 * q0 + d01 * q1) / h + d10 * v0 + d11 * v1;
            qdd[i] = (1.0 - s) * self.qdd[k][i] + s * self.qdd[k + 1][i];
        }
    }
}

/// The joint trajectory of the task-space path `reference(t)` at `ticks`, from `q_start` at the first
/// sample, with `q_start` held as the posture (see the module doc). The first sample farther from the
/// path than `config`'s `max_deviation` / `max_orientation_deviation` is an [`Error::IkUnreachable`]
/// naming it and its time. May allocate (the result).
pub fn joint_trajectory(
    model: &Model,
    config: &PathConfig,
    q_start: &[f64],
    ticks: Ticks,
    reference: impl Fn(f64) -> TaskReference,
) -> Result<JointTrajectory> {
    check_len("q_start", q_start, model.nv())?;
    let hold = |_: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]| {
        q.copy_from_slice(q_start);
        qd.fill(0.0);
        qdd.fill(0.0);
    };
    joint_trajectory_with_posture(model, config, q_start, ticks, reference, &hold)
}

/// [`joint_trajectory`] with the posture `q_p(t)` sampled from `posture` (for example the joint-space move
/// between the configurations at both ends of the path, so that a redundant arm ends where that move
/// ends when the task allows it). May allocate (the result).
pub fn joint_trajectory_with_posture(
    model: &Model,
    config: &PathConfig,
    q_start: &[f64],
    ticks: Ticks,
    reference: impl Fn(f64) -> TaskReference,
    posture: &dyn ReferenceSource,
) -> Result<JointTrajectory> {
    let Ticks { t0, dt, count } = ticks;
    for (name, value) in [("ik.t0", t0), ("ik.dt", dt)] {
        if !value.is_finite() || (name == "ik.dt" && value <= 0.0) {
            return Err(Error::InvalidParameter {
                name: name.into(), value, reason: "must be finite (Δt > 0)".into()
            });
        }
    }
    let mut clik = Clik::new(model, config, q_start)?;
    let n = model.nv();
    let mut out = JointTrajectory {
        t: Vec::with_capacity(count),
        q: Vec::with_capacity(count),
        qd: Vec::with_capacity(count),
        qdd: Vec::with_capacity(count),
        deviation: PathDeviation::default(),
    };
    let mut q = q_start.to_vec();
    let mut qd = vec![0.0; n];
    clik.velocity(&reference(t0), &q, &mut qd)?;
    let mut p = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
    // q̈ at time t with the posture sampled there
    let mut accel = |clik: &mut Clik, t: f64, q: &[f64], qd: &[f64], qdd: &mut [f64]| {
        let [pq, pqd, pqdd] = &mut p;
        posture.sample(t, pq, pqd, pqdd);
        clik.set_posture(pq, pqd, pqdd)?;
        clik.acceleration(&reference(t), q, qd, qdd)
    };
    // RK4 stages: accelerations a1..a4, stage velocities v2..v4, stage positions
    let (mut a1, mut a2, mut a3, mut a4) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let (mut v2, mut v3, mut v4, mut qs) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let stage = |x: &[f64], v: &[f64], s: f64, out: &mut [f64]| {
        for i in 0..n {
            out[i] = x[i] + s * v[i];
        }
    };
    for k in 0..count {
        let t = t0 + k as f64 * dt;
        let (position, orientation) = accel(&mut clik, t, &q, &qd, &mut a1)?;
        let d = &mut out.deviation;
        if position > d.position {
            (d.position, d.position_t) = (position, t);
        }
        if orientation > d.orientation {
            (d.orientation, d.orientation_t) = (orientation, t);
        }
        for (qi, joint) in q.iter().zip(model.joints()) {
            let l = &joint.limits();
            d.limit = d.limit.max(qi - l.upper).max(l.lower - qi);
        }
        if position > config.max_deviation || orientation > config.max_orientation_deviation {
            return Err(Error::IkUnreachable { sample: k, t, position, orientation });
        }
        out.t.push(t);
        out.q.push(q.clone());
        out.qd.push(qd.clone());
        out.qdd.push(a1.clone());
        if k + 1 == count {
            break;
        }
        let (half, next) = (t + 0.5 * dt, t0 + (k + 1) as f64 * dt);
        stage(&q, &qd, 0.5 * dt, &mut qs);
        stage(&qd, &a1, 0.5 * dt, &mut v2);
        accel(&mut clik, half, &qs, &v2, &mut a2)?;
        stage(&q, &v2, 0.5 * dt, &mut qs);
        stage(&qd, &a2, 0.5 * dt, &mut v3);
        accel(&mut clik, half, &qs, &v3, &mut a3)?;
        stage(&q, &v3, dt, &mut qs);
        stage(&qd, &a3, dt, &mut v4);
        accel(&mut clik, next, &qs, &v4, &mut a4)?;
        for i in 0..n {
            q[i] += dt / 6.0 * (qd[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i]);
            qd[i] += dt / 6.0 * (a1[i] + 2.0 * a2[i] + 2.0 * a3[i] + a4[i]);
        }
    }
    Ok(out)
}
