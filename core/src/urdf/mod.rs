//! Loading a [`Model`] from URDF (parsed by `urdf-rs`).
//!
//! Fixed joints, and joints locked at a value, merge their child link into the parent body (its inertia
//! moved into the parent body's frame, Pinocchio's convention); the movable joints left must form one chain
//! from the base link to the tip link. Every link and joint becomes a named [`Frame`](crate::model::Frame).
//!
//! Inertial checks follow what fixed-base dynamics needs, not what a simulator file happens to hold:
//! - the base link, and every link fixed (or locked) to it, never moves, so its `<inertial>` is only checked
//!   for finite values (pybullet and Gazebo files give the world-fixed link `mass 0` with an inertia); links
//!   above `base` are not read at all;
//! - a moving link may have zero mass with a rotational inertia (an idealization Pinocchio accepts), never a
//!   negative mass or a principal moment below zero;
//! - principal moments that violate the triangle inequality `I_a ≤ I_b + I_c` (CAD exports often do, by a few
//!   percent) load with a [`LoadWarning`], or are refused under [`LoadOptions::strict_inertia`];
//! - finally `M(q) + diag(armature)` must be positive definite at `q = 0` and at a few pseudo-random
//!   configurations within the limits, or the joint that moves no inertia of its own is named
//!   ([`Error::SingularMassMatrix`]).

mod chain;
mod inertial;
mod locks;
mod mass_matrix;
mod merge;
mod prune;
mod syntax;
mod tree;

pub(crate) use mass_matrix::check_mass_matrix;

use crate::error::{Error, Result};
use crate::model::{JointKind, Model};
use crate::robot_file::RobotFile;
use crate::spatial::Se3;
use nalgebra::Vector3;

/// How to cut a model out of a URDF.
#[derive(Clone, Debug)]
pub struct LoadOptions {
    /// Base link (world frame); default: the URDF root link.
    pub base: Option<String>,
    /// Tip link; default: the end of the only movable chain.
    pub tip: Option<String>,
    /// Joints locked at a value (rad or m), merged like fixed joints.
    pub locks: Vec<(String, f64)>,
    /// Gravity in the base frame (m/s²).
    pub gravity: Vector3<f64>,
    /// Drive data and friction per joint, applied while loading (after the bodies are merged, before the
    /// final mass-matrix check, so that check sees the armature).
    pub robot_file: Option<RobotFile>,
    /// Refuse a moving link whose principal moments violate the triangle inequality (default `false`: load
    /// it and report a [`LoadWarning::TriangleInequality`]).
    pub strict_inertia: bool,
}

impl Default for LoadOptions {
    fn default() -> Self {
        Self {
            base: None,
            tip: None,
            locks: Vec::new(),
            gravity: Vector3::new(0.0, 0.0, -9.81),
            robot_file: None,
            strict_inertia: false,
        }
    }
}

impl LoadOptions {
    /// Locks a joint at a value.
    pub fn lock(mut self, joint: &str, value: f64) -> Self {
        self.locks.push((joint.to_string(), value));
        self
    }
}

enum Kind {
    Movable(JointKind),
    Fixed,
    Other(&'static str),
}

fn kind_of(t: &urdf_rs::JointType) -> Kind {
    match t {
        urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => Kind::Movable(JointKind::Revolute),
        urdf_rs::JointType::Prismatic => Kind::Movable(JointKind::Prismatic),
        urdf_rs::JointType::Fixed => Kind::Fixed,
        urdf_rs::JointType::Floating => Kind::Other("floating"),
        urdf_rs::JointType::Planar => Kind::Other("planar"),
        urdf_rs::JointType::Spherical => Kind::Other("spherical"),
    }
}

fn pose(p: &urdf_rs::Pose) -> Se3 {
    Se3::from_xyz_rpy(p.xyz.0, p.rpy.0)
}

/// Something the loader accepted as given but a careful user should know about.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum LoadWarning {
    /// A moving link whose principal moments of inertia (about its COM) violate the triangle inequality
    /// `I_3 ≤ I_1 + I_2` beyond rounding: no rigid body has them, but CAD exports often do by a few percent.
    /// Loaded as given; [`LoadOptions::strict_inertia`] refuses it.
    TriangleInequality {
        /// The link.
        link: String,
        /// Principal moments about the COM, ascending `[I_1, I_2, I_3]` (kg·m²).
        moments: [f64; 3],
    },
}

impl std::fmt::Display for LoadWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::TriangleInequality { link, moments: [a, b, c] } => write!(
                f,
                "link `{link}`: principal moments of inertia ({a:.6e}, {b:.6e}, {c:.6e}) kg·m² violate the triangle \
                 inequality ({c:.6e} > {a:.6e} + {b:.6e}, by {:.2} %); loaded as given (--strict-inertia refuses it)",
                100.0 * (c - a - b) / (a + b).max(f64::MIN_POSITIVE)
            ),
        }
    }
}

impl Model {
    /// Loads a model from URDF text; warnings (see [`LoadWarning`]) are dropped, use
    /// [`Model::from_urdf_str_with_warnings`] to see them.
    pub fn from_urdf_str(text: &str, opts: &LoadOptions) -> Result<Model> {
        Self::from_urdf_str_with_warnings(text, opts).map(|(model, _)| model)
    }

    /// Loads a model from a URDF file; warnings are dropped, use [`Model::from_urdf_file_with_warnings`]
    /// to see them.
    pub fn from_urdf_file(path: &std::path::Path, opts: &LoadOptions) -> Result<Model> {
        Self::from_urdf_file_with_warnings(path, opts).map(|(model, _)| model)
    }

    /// Builds a model from a parsed URDF; warnings are dropped, use [`Model::from_urdf_with_warnings`]
    /// to see them.
    pub fn from_urdf(robot: &urdf_rs::Robot, opts: &LoadOptions) -> Result<Model> {
        Self::from_urdf_with_warnings(robot, opts).map(|(model, _)| model)
    }

    /// Loads a model from URDF text, with what was accepted but questionable.
    ///
    /// The text is first checked as XML (`syntax::check`): a truncated or malformed file, a missing required
    /// attribute or a numeric attribute that is not a number is an [`Error::Urdf`] whose message starts with
    /// `line L, column C:` and says what was expected. Visual, collision and material elements are then cut
    /// out (`prune::dynamics_only`): the model uses none of them, and a malformed one cannot refuse an arm.
    pub fn from_urdf_str_with_warnings(text: &str, opts: &LoadOptions) -> Result<(Model, Vec<LoadWarning>)> {
        syntax::check(text)?;
        let robot = urdf_rs::read_from_string(&prune::dynamics_only(text))
            .map_err(|e| Error::Urdf { message: e.to_string() })?;
        Self::from_urdf_with_warnings(&robot, opts)
    }

    /// Loads a model from a URDF file, with what was accepted but questionable.
    pub fn from_urdf_file_with_warnings(
        path: &std::path::Path,
        opts: &LoadOptions,
    ) -> Result<(Model, Vec<LoadWarning>)> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| Error::Io { path: path.display().to_string(), message: e.to_string() })?;
        Self::from_urdf_str_with_warnings(&text, opts).map_err(|e| match e {
            Error::Urdf { message } => Error::Urdf { message: format!("{}: {message}", path.display()) },
            other => other,
        })
    }

    /// Builds a model from a parsed URDF, with what was accepted but questionable.
    ///
    /// The steps, each refusing what it checks (so the first problem in this order is the one reported):
    /// `tree::names` (duplicate names), `finite_gravity`, `tree::tree` (parent and child links, one
    /// root), `locks::locks`, `chain::chain` (base, tip, the movable joints between them),
    /// `merge::merged_bodies` (bodies, joints and frames), the robot file's drive data (`RobotFile::apply_to_joints`), and
    /// `mass_matrix::check_mass_matrix`.
    pub fn from_urdf_with_warnings(robot: &urdf_rs::Robot, opts: &LoadOptions) -> Result<(Model, Vec<LoadWarning>)> {
        let names = tree::names(robot)?;
        finite_gravity(&opts.gravity)?;
        let tree = tree::tree(robot, names)?;
        let locks = locks::locks(robot, &tree, opts)?;
        let chain = chain::chain(robot, &tree, &locks, opts)?;
        let merge::Merged { mut joints, bodies, body_links, frames, warnings } =
            merge::merged_bodies(robot, &tree, &chain, &locks, opts)?;
        if let Some(rf) = &opts.robot_file {
            rf.apply_to_joints(&mut joints)?;
        }
        let model = Model {
            name: robot.name.clone(),
            base_link: chain.base_name,
            tip_link: chain.tip_name,
            joints,
            bodies,
            body_links,
            frames,
            gravity: opts.gravity,
            locked: opts.locks.clone(),
        };
        mass_matrix::check_mass_matrix(&model, &robot.links[chain.end_link].name)?;
        Ok((model, warnings))
    }
}

/// Refuses a gravity vector with a component that is not finite ([`Error::InvalidParameter`]).
pub(crate) fn finite_gravity(gravity: &Vector3<f64>) -> Result<()> {
    if let Some(bad) = gravity.iter().find(|g| !g.is_finite()) {
        return Err(Error::InvalidParameter { name: "gravity".into(), value: *bad, reason: "must be finite".into() });
    }
    Ok(())
}
