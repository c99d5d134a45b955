//! # rmc-core: rigid-body dynamics and control for serial robot arms
//!
//! An immutable [`Model`] loaded from URDF ([`Model::from_urdf_file`]) and a preallocated [`Workspace`]:
//! every algorithm is `algo(&model, &mut ws, q, qd, ...)`, writes into a named field of the workspace,
//! returns a reference to it, and never allocates (checked by a counting-allocator test).
//!
//! | algorithm | equation | file |
//! |---|---|---|
//! | [`rnea`] | `τ = M(q) q̈ + C(q, q̇) q̇ + g(q)` | `algorithms/rnea.rs` |
//! | [`nle`] | `C(q, q̇) q̇ + g(q)` | `algorithms/rnea.rs` |
//! | [`gravity`] | `g(q)` | `algorithms/gravity.rs` |
//! | [`crba`] | `M(q)` | `algorithms/crba.rs` |
//! | [`coriolis`] | `C(q, q̇)`, Christoffel, `Ṁ − 2C` skew | `algorithms/coriolis.rs` |
//! | [`regressor`] | `Y π = M q̈_r + C q̇_r + g (+ friction)` | `algorithms/regressor.rs` |
//! | [`aba`] | `q̈ = (M + diag(armature))⁻¹ (τ − C q̇ − g)` | `algorithms/aba.rs` |
//! | [`forward_dynamics`] | `q̈ = (M + diag(armature))⁻¹ (τ − C q̇ − g − τ_f)` | `algorithms/forward_dynamics.rs` |
//! | [`forward_kinematics`] | `world_M_f(q)` | `algorithms/kinematics.rs` |
//! | [`frame_jacobian`], [`frame_jacobian_dot_qd`] | `J(q)`, `J̇ q̇` | `algorithms/jacobian.rs` |
//! | [`friction_torque`] | `τ_f(q̇)`: viscous + Coulomb + Stribeck | `algorithms/friction.rs` |
//!
//! Units are SI throughout (rad, m, s, kg, N·m). Conventions follow Pinocchio: spatial vectors linear
//! part first, joint frames at the URDF child link frames, inertial parameters per body
//! `[m, m c, I_xx, I_xy, I_yy, I_xz, I_yz, I_zz]` about the joint frame origin.
#![warn(missing_docs)]
// Comparisons written `!(x > 0.0)` reject NaN on purpose; numeric kernels index several arrays by joint.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

pub mod algorithms;
pub mod control;
pub mod error;
pub mod friction;
pub mod ik;
pub mod model;
pub mod plant;
pub mod robot_file;
pub mod simulation;
pub mod spatial;
pub mod trajectory;
pub mod urdf;
pub mod workspace;

pub use algorithms::aba::aba;
pub use algorithms::coriolis::coriolis;
pub use algorithms::crba::crba;
pub use algorithms::energy::{kinetic_energy, potential_energy};
pub use algorithms::forward_dynamics::forward_dynamics;
pub use algorithms::friction::friction_torque;
pub use algorithms::gravity::gravity;
pub use algorithms::jacobian::{frame_jacobian, frame_jacobian_dot_qd};
pub use algorithms::kinematics::{forward_kinematics, frame_placement};
pub use algorithms::regressor::{dynamic_params, model_with_params, regressor, FrictionColumns};
pub use algorithms::rnea::{nle, rnea};
pub use error::{Error, Result};
pub use friction::{Friction, SignModel, Stribeck};
pub use model::{Drive, Frame, Joint, JointKind, JointLimits, Model, ModelBuilder, ModelEdit};
pub use robot_file::RobotFile;
pub use spatial::{Force, Inertia, Motion, Se3};
pub use urdf::{LoadOptions, LoadWarning};
pub use workspace::Workspace;

/// The bundled arm models (URDF text), so tools and tests work without files on disk.
pub mod robots {
    /// Franka Emika Panda (example-robot-data 6.0.0, BSD-3-Clause). Lock the fingers.
    pub const PANDA_URDF: &str = include_str!("../robots/panda.urdf");
    /// Universal Robots UR5 (example-robot-data 6.0.0, BSD-3-Clause).
    pub const UR5_URDF: &str = include_str!("../robots/ur5.urdf");
    /// A 2-link planar arm for fast tests.
    pub const PLANAR2_URDF: &str = include_str!("../robots/planar2.urdf");
}
