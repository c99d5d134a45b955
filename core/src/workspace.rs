//! The preallocated workspace every algorithm writes into (Pinocchio's `Data`).

use crate::model::Model;
use crate::spatial::{Force, Inertia, Motion, Se3};
use nalgebra::{DMatrix, DVector, Matrix6, SMatrix, Vector6};

/// Number of inertial parameters per body.
pub const PARAMS_PER_BODY: usize = 10;

/// Scratch space and results for one [`Model`]. Create once with [`Workspace::new`] (allocates);
/// every algorithm afterwards is allocation-free and writes its result into a named field.
#[derive(Clone, Debug)]
pub struct Workspace {
    pub(crate) n: usize,
    /// `parent_M_i(q)` of each body (from the last algorithm that ran a forward pass).
    pub li_m_i: Vec<Se3>,
    /// `world_M_i(q)` of each body (kinematics, CRBA, Coriolis, regressor, Jacobians).
    pub o_m_i: Vec<Se3>,
    /// `world_M_f(q)` of each frame ([`forward_kinematics`](crate::forward_kinematics)).
    pub o_m_f: Vec<Se3>,
    /// Body spatial velocities in body frames.
    pub v: Vec<Motion>,
    /// Body spatial accelerations in body frames.
    pub a: Vec<Motion>,
    /// Body spatial forces in body frames.
    pub f: Vec<Force>,
    /// Joint torques of [`rnea`](crate::rnea) (N·m / N).
    pub tau: DVector<f64>,
    /// Gravity torques `g(q)` of [`gravity`](crate::gravity).
    pub g: DVector<f64>,
    /// Nonlinear effects `C(q, q̇) q̇ + g(q)` of [`nle`](crate::nle).
    pub nle: DVector<f64>,
    /// Joint accelerations of [`aba`](crate::aba) / [`forward_dynamics`](crate::forward_dynamics).
    pub qdd: DVector<f64>,
    /// Joint-space inertia matrix `M(q)` of [`crba`](crate::crba), full and symmetric.
    pub m: DMatrix<f64>,
    /// Coriolis matrix `C(q, q̇)` of [`coriolis`](crate::coriolis).
    pub c: DMatrix<f64>,
    /// Regressor `Y` of [`regressor`](crate::regressor): `n × (10 n + 2 n)` (rigid body, then viscous and
    /// Coulomb columns).
    pub y: DMatrix<f64>,
    /// Frame Jacobian of [`frame_jacobian`](crate::frame_jacobian), `6 × n`, linear rows first.
    pub jacobian: DMatrix<f64>,
    /// `J̇(q, q̇) q̇` of [`frame_jacobian_dot_qd`](crate::frame_jacobian_dot_qd), linear first.
    pub jdot_qd: Vector6<f64>,
    /// Friction torques scratch.
    pub tau_f: DVector<f64>,
    pub(crate) s_world: Vec<Motion>,
    pub(crate) sdot_world: Vec<Motion>,
    pub(crate) ic: Vec<Inertia>,
    pub(crate) mat6_a: Vec<Matrix6<f64>>,
    pub(crate) mat3: Vec<nalgebra::Matrix3<f64>>,
    pub(crate) vec6: Vec<Vector6<f64>>,
    pub(crate) bias: Vec<Motion>,
    pub(crate) pa: Vec<Force>,
    pub(crate) d: Vec<f64>,
    pub(crate) u: Vec<f64>,
    pub(crate) phi: Vec<SMatrix<f64, 6, PARAMS_PER_BODY>>,
    pub(crate) h_sub: Vec<nalgebra::Vector3<f64>>,
    pub(crate) m_sub: Vec<f64>,
    pub(crate) g_local: Vec<nalgebra::Vector3<f64>>,
    pub(crate) scratch_n2: DVector<f64>,
}

impl Workspace {
    /// Allocates everything the algorithms need for `model`.
    pub fn new(model: &Model) -> Self {
        let n = model.nv();
        let nf = model.frames().len();
        Self {
            n,
            li_m_i: vec![Se3::identity(); n],
            o_m_i: vec![Se3::identity(); n],
            o_m_f: vec![Se3::identity(); nf],
            v: vec![Motion::zero(); n],
            a: vec![Motion::zero(); n],
            f: vec![Force::zero(); n],
            tau: DVector::zeros(n),
            g: DVector::zeros(n),
            nle: DVector::zeros(n),
            qdd: DVector::zeros(n),
            m: DMatrix::zeros(n, n),
            c: DMatrix::zeros(n, n),
            y: DMatrix::zeros(n, PARAMS_PER_BODY * n + 2 * n),
            jacobian: DMatrix::zeros(6, n),
            jdot_qd: Vector6::zeros(),
            tau_f: DVector::zeros(n),
            s_world: vec![Motion::zero(); n],
            sdot_world: vec![Motion::zero(); n],
            ic: vec![Inertia::zero(); n],
            mat6_a: vec![Matrix6::zeros(); n],
            mat3: vec![nalgebra::Matrix3::zeros(); n],
            vec6: vec![Vector6::zeros(); n],
            bias: vec![Motion::zero(); n],
            pa: vec![Force::zero(); n],
            d: vec![0.0; n],
            u: vec![0.0; n],
            phi: vec![SMatrix::zeros(); n],
            h_sub: vec![nalgebra::Vector3::zeros(); n],
            m_sub: vec![0.0; n],
            g_local: vec![nalgebra::Vector3::zeros(); n],
            scratch_n2: DVector::zeros(n),
        }
    }

    /// Degrees of freedom this workspace was made for.
    pub fn nv(&self) -> usize {
        self.n
    }

    /// Whether this workspace fits `model` (same size and frame count).
    pub fn fits(&self, model: &Model) -> bool {
        self.n == model.nv() && self.o_m_f.len() == model.frames().len()
    }
}
