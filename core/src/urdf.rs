//! Loading a [`Model`] from URDF (parsed by `urdf-rs`).
//!
//! Fixed joints, and joints locked at a value, merge their child link into the parent body (its inertia
//! moved into the parent body's frame, Pinocchio's convention); the movable joints left must form one chain
//! from the base link to the tip link. Every link and joint becomes a named [`Frame`].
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

use crate::error::{Error, Result};
use crate::friction::{Friction, SignModel};
use crate::model::{alignment_of, Drive, Frame, Joint, JointKind, JointLimits, Model};
use crate::robot_file::RobotFile;
use crate::spatial::{Inertia, Se3};
use crate::workspace::Workspace;
use nalgebra::{DMatrix, Matrix3, SymmetricEigen, Vector3};
use rand::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use std::collections::HashMap;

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
    /// Drive data.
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

/// A link's `<inertial>` as written: mass (kg) and rotational inertia about the COM in the inertial frame
/// (kg·m²); every value must be finite.
fn raw_inertial(link: &urdf_rs::Link) -> Result<(f64, Matrix3<f64>)> {
    let inertial = &link.inertial;
    let m = inertial.mass.value;
    let i = &inertial.inertia;
    let vals = [m, i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz];
    if let Some(bad) = vals.iter().find(|v| !v.is_finite()) {
        return Err(Error::InvalidInertia { link: link.name.clone(), reason: format!("non-finite value {bad}") });
    }
    Ok((m, Matrix3::new(i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz)))
}

/// Validates the `<inertial>` of a moving link; `None` when it has none (all zero).
///
/// Refused: a negative mass, a principal moment below `-tol`, and (under `strict`) a triangle-inequality
/// violation beyond `tol`, with `tol = 1e-9 Σ|I_k|` (rounding of the printed values). Accepted: zero mass
/// with a rotational inertia; a triangle violation without `strict` adds a warning.
fn moving_link_inertia(link: &urdf_rs::Link, strict: bool, warnings: &mut Vec<LoadWarning>) -> Result<Option<Inertia>> {
    let (m, i_c) = raw_inertial(link)?;
    if m == 0.0 && i_c.iter().all(|v| *v == 0.0) {
        return Ok(None);
    }
    if m < 0.0 {
        return Err(Error::NonPositiveMass { link: link.name.clone(), mass: m });
    }
    let mut eig: Vec<f64> = SymmetricEigen::new(i_c).eigenvalues.iter().copied().collect();
    eig.sort_by(f64::total_cmp);
    let tol = 1e-9 * eig.iter().map(|v| v.abs()).sum::<f64>().max(1e-300);
    let (a, b, c) = (eig[0], eig[1], eig[2]);
    if a < -tol {
        return Err(Error::InvalidInertia {
            link: link.name.clone(),
            reason: format!("principal moments ({a:.6e}, {b:.6e}, {c:.6e}) must be ≥ 0"),
        });
    }
    if c > a + b + tol {
        if strict {
            return Err(Error::InvalidInertia {
                link: link.name.clone(),
                reason: format!("principal moments ({a:.6e}, {b:.6e}, {c:.6e}) violate the triangle inequality (refused under --strict-inertia)"),
            });
        }
        warnings.push(LoadWarning::TriangleInequality { link: link.name.clone(), moments: [a, b, c] });
    }
    let com_frame = pose(&link.inertial.origin);
    // Inertia given about the COM in the inertial frame: rotate into the link frame.
    let r = com_frame.rotation;
    Ok(Some(Inertia::from_com(m, com_frame.translation, r * i_c * r.transpose())))
}

/// Number of pseudo-random configurations, besides `q = 0`, at which [`check_mass_matrix`] factors M.
const MASS_MATRIX_SAMPLES: usize = 4;

/// Relative size below which a Cholesky pivot of `M + diag(armature)` counts as zero: a pivot must exceed
/// `1e-12 · max_i (M + diag(armature))_ii`. The bundled arms (tests/data/urdf) keep their smallest eigenvalue
/// of M above 4e-5 of the largest over 1000 random configurations; rounding of a dependent column leaves a
/// pivot of ~1e-16 of the scale.
const PIVOT_TOLERANCE: f64 = 1e-12;

/// Refuses a model whose `M(q) + diag(armature)` is not positive definite at `q = 0` (clamped into the
/// limits) or at [`MASS_MATRIX_SAMPLES`] pseudo-random configurations uniform within the limits (`[-π, π]`
/// for continuous and unlimited joints; a fixed seed, so the same configurations on every load).
///
/// The first Cholesky pivot that vanishes names the joint: its column of M is zero (no inertia about or
/// along its axis below it) or a combination of the columns before it. When that joint is the chain end and
/// its body has no inertial at all, the error is [`Error::MissingInertial`] naming `end_link`.
fn check_mass_matrix(model: &Model, end_link: &str) -> Result<()> {
    let n = model.nv();
    let mut ws = Workspace::new(model);
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(0x726d_635f_6d61_7373);
    let mut q = vec![0.0; n];
    for sample in 0..=MASS_MATRIX_SAMPLES {
        for (qi, j) in q.iter_mut().zip(&model.joints) {
            let (lo, hi) = (j.limits.lower, j.limits.upper);
            let (lo, hi) = if lo.is_finite() && hi.is_finite() && lo <= hi {
                (lo, hi)
            } else {
                (-std::f64::consts::PI, std::f64::consts::PI)
            };
            *qi = if sample == 0 { 0.0f64.clamp(lo, hi) } else { lo + (hi - lo) * rng.gen::<f64>() };
        }
        let mut a = crate::algorithms::crba::crba(model, &mut ws, &q)?.clone();
        for (k, j) in model.joints.iter().enumerate() {
            a[(k, k)] += j.drive.armature;
        }
        if let Some(k) = first_vanishing_pivot(&mut a) {
            let body = &model.bodies[k];
            if k + 1 == n && body.mass <= 0.0 && body.i_o.iter().all(|v| *v == 0.0) {
                return Err(Error::MissingInertial { link: end_link.to_string() });
            }
            return Err(Error::SingularMassMatrix { joint: model.joints[k].name.clone() });
        }
    }
    Ok(())
}

/// Cholesky factorization `A = L Lᵀ` in place (lower triangle); the index of the first pivot that is not
/// above [`PIVOT_TOLERANCE`] times the largest diagonal entry, or `None` when `A` is positive definite.
fn first_vanishing_pivot(a: &mut DMatrix<f64>) -> Option<usize> {
    let n = a.nrows();
    let scale = (0..n).map(|i| a[(i, i)].abs()).fold(0.0, f64::max);
    let tol = PIVOT_TOLERANCE * scale;
    for k in 0..n {
        let d = a[(k, k)] - (0..k).map(|p| a[(k, p)] * a[(k, p)]).sum::<f64>();
        if d.is_nan() || d <= tol {
            return Some(k);
        }
        let l_kk = d.sqrt();
        a[(k, k)] = l_kk;
        for i in k + 1..n {
            let s = a[(i, k)] - (0..k).map(|p| a[(i, p)] * a[(k, p)]).sum::<f64>();
            a[(i, k)] = s / l_kk;
        }
    }
    None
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
    pub fn from_urdf_str_with_warnings(text: &str, opts: &LoadOptions) -> Result<(Model, Vec<LoadWarning>)> {
        let robot = urdf_rs::read_from_string(text).map_err(|e| Error::Urdf { message: e.to_string() })?;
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
    pub fn from_urdf_with_warnings(robot: &urdf_rs::Robot, opts: &LoadOptions) -> Result<(Model, Vec<LoadWarning>)> {
        let mut warnings = Vec::new();
        // ---- names and tree structure
        let mut link_idx: HashMap<&str, usize> = HashMap::new();
        for (i, l) in robot.links.iter().enumerate() {
            if link_idx.insert(l.name.as_str(), i).is_some() {
                return Err(Error::DuplicateName { kind: "link", name: l.name.clone() });
            }
        }
        let mut joint_idx: HashMap<&str, usize> = HashMap::new();
        for (i, j) in robot.joints.iter().enumerate() {
            if joint_idx.insert(j.name.as_str(), i).is_some() {
                return Err(Error::DuplicateName { kind: "joint", name: j.name.clone() });
            }
        }
        let nl = robot.links.len();
        // Frame names: a joint frame is skipped when a link has the same name (links win).
        let link_names: std::collections::HashSet<&str> = robot.links.iter().map(|l| l.name.as_str()).collect();
        if let Some(bad) = opts.gravity.iter().find(|g| !g.is_finite()) {
            return Err(Error::InvalidParameter {
                name: "gravity".into(),
                value: *bad,
                reason: "must be finite".into(),
            });
        }
        let mut parent_joint: Vec<Option<usize>> = vec![None; nl];
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); nl];
        for (ji, j) in robot.joints.iter().enumerate() {
            let p = *link_idx
                .get(j.parent.link.as_str())
                .ok_or_else(|| Error::UnknownLink { link: j.parent.link.clone() })?;
            let c = *link_idx
                .get(j.child.link.as_str())
                .ok_or_else(|| Error::UnknownLink { link: j.child.link.clone() })?;
            if let Some(other) = parent_joint[c] {
                return Err(Error::Structure {
                    message: format!(
                        "link `{}` is the child of both `{}` and `{}`",
                        j.child.link, robot.joints[other].name, j.name
                    ),
                });
            }
            parent_joint[c] = Some(ji);
            children[p].push(ji);
        }
        let roots: Vec<usize> = (0..nl).filter(|&l| parent_joint[l].is_none()).collect();
        if roots.len() != 1 {
            let names: Vec<&str> = roots.iter().map(|&l| robot.links[l].name.as_str()).collect();
            return Err(Error::Structure {
                message: format!("expected one root link, found {}: {:?}", names.len(), names),
            });
        }
        // ---- locks
        let mut locked: HashMap<usize, f64> = HashMap::new();
        for (name, value) in &opts.locks {
            let ji = *joint_idx
                .get(name.as_str())
                .ok_or_else(|| Error::UnknownJoint { joint: name.clone(), hint: " (--lock)".into() })?;
            let j = &robot.joints[ji];
            if !matches!(kind_of(&j.joint_type), Kind::Movable(_)) {
                return Err(Error::BadLock {
                    joint: name.clone(),
                    reason: "only revolute, continuous and prismatic joints can be locked".into(),
                });
            }
            if !value.is_finite() {
                return Err(Error::BadLock { joint: name.clone(), reason: format!("value {value} is not finite") });
            }
            let (lo, hi) = (j.limit.lower, j.limit.upper);
            let continuous = matches!(j.joint_type, urdf_rs::JointType::Continuous);
            if !continuous && lo < hi && (*value < lo || *value > hi) {
                return Err(Error::BadLock {
                    joint: name.clone(),
                    reason: format!("value {value} outside its limits [{lo}, {hi}]"),
                });
            }
            if locked.insert(ji, *value).is_some() {
                return Err(Error::BadLock { joint: name.clone(), reason: "locked twice".into() });
            }
        }
        // ---- base, subtree, chain
        let base = match &opts.base {
            Some(b) => *link_idx.get(b.as_str()).ok_or_else(|| Error::UnknownLink { link: b.clone() })?,
            None => roots[0],
        };
        let base_name = robot.links[base].name.clone();
        // depth-first order of the links below base
        let mut order = Vec::new();
        let mut stack = vec![base];
        while let Some(l) = stack.pop() {
            order.push(l);
            for &ji in children[l].iter().rev() {
                stack.push(link_idx[robot.joints[ji].child.link.as_str()]);
            }
        }
        let in_subtree: Vec<bool> = {
            let mut v = vec![false; nl];
            for &l in &order {
                v[l] = true;
            }
            v
        };
        let is_movable = |ji: usize| -> Result<bool> {
            let j = &robot.joints[ji];
            match kind_of(&j.joint_type) {
                Kind::Movable(_) => Ok(!locked.contains_key(&ji)),
                Kind::Fixed => Ok(false),
                Kind::Other(k) => Err(Error::UnsupportedJointType { joint: j.name.clone(), kind: k.to_string() }),
            }
        };
        // path of joints from base down to a link
        let path_to = |link: usize| -> Option<Vec<usize>> {
            let mut path = Vec::new();
            let mut l = link;
            while l != base {
                let ji = parent_joint[l]?;
                path.push(ji);
                l = link_idx[robot.joints[ji].parent.link.as_str()];
            }
            path.reverse();
            Some(path)
        };
        let mut movable_in_subtree = Vec::new();
        for &l in &order {
            for &ji in &children[l] {
                if is_movable(ji)? {
                    movable_in_subtree.push(ji);
                }
            }
        }
        let tip = match &opts.tip {
            Some(t) => {
                let tl = *link_idx.get(t.as_str()).ok_or_else(|| Error::UnknownLink { link: t.clone() })?;
                if !in_subtree[tl] {
                    return Err(Error::TipNotBelowBase { tip: t.clone(), base: base_name });
                }
                tl
            }
            None => {
                // the deepest movable joint; all others must lie on its path
                let deepest = movable_in_subtree
                    .iter()
                    .copied()
                    .max_by_key(|&ji| path_to(link_idx[robot.joints[ji].child.link.as_str()]).map_or(0, |p| p.len()))
                    .ok_or_else(|| Error::NoMovableJoint { base: base_name.clone() })?;
                link_idx[robot.joints[deepest].child.link.as_str()]
            }
        };
        let tip_name = robot.links[tip].name.clone();
        let path =
            path_to(tip).ok_or_else(|| Error::TipNotBelowBase { tip: tip_name.clone(), base: base_name.clone() })?;
        let mut chain = Vec::new();
        for &ji in &path {
            if is_movable(ji)? {
                chain.push(ji);
            }
        }
        for &ji in &movable_in_subtree {
            if !chain.contains(&ji) {
                return Err(Error::OffChainJoint {
                    joint: robot.joints[ji].name.clone(),
                    base: base_name,
                    tip: tip_name,
                });
            }
        }
        if chain.is_empty() {
            return Err(Error::NoMovableJoint { base: base_name });
        }
        for &ji in &chain {
            if robot.joints[ji].mimic.is_some() {
                return Err(Error::MimicJoint { joint: robot.joints[ji].name.clone() });
            }
        }
        let body_of_joint: HashMap<usize, usize> = chain.iter().enumerate().map(|(b, &ji)| (ji, b)).collect();

        // ---- walk the subtree: each link's body and placement in that body's frame
        let n = chain.len();
        let mut link_body: Vec<Option<usize>> = vec![None; nl];
        let mut link_place: Vec<Se3> = vec![Se3::identity(); nl];
        let mut joints: Vec<Option<Joint>> = vec![None; n];
        let mut frames = Vec::new();
        let mut bodies = vec![Inertia::zero(); n];
        let mut body_links: Vec<Vec<String>> = vec![Vec::new(); n];
        frames.push(Frame { name: base_name.clone(), parent: None, placement: Se3::identity() });
        for &l in &order {
            let link = &robot.links[l];
            match link_body[l] {
                Some(b) => {
                    if let Some(inertia) = moving_link_inertia(link, opts.strict_inertia, &mut warnings)? {
                        bodies[b] += inertia.transformed(&link_place[l]);
                    }
                    body_links[b].push(link.name.clone());
                }
                // fixed to the base: never moves, its inertia does not enter fixed-base dynamics
                None => {
                    raw_inertial(link)?;
                }
            }
            for &ji in &children[l] {
                let j = &robot.joints[ji];
                let c = link_idx[j.child.link.as_str()];
                let origin = link_place[l].compose(&pose(&j.origin));
                if let Some(&b) = body_of_joint.get(&ji) {
                    let kind = match kind_of(&j.joint_type) {
                        Kind::Movable(k) => k,
                        _ => unreachable!("chain joints are movable"),
                    };
                    let axis = Vector3::from(j.axis.xyz.0);
                    let norm = axis.norm();
                    if !(norm > 1e-12 && norm.is_finite()) {
                        return Err(Error::ZeroAxis { joint: j.name.clone() });
                    }
                    let axis = axis / norm;
                    let continuous = matches!(j.joint_type, urdf_rs::JointType::Continuous);
                    let lim = &j.limit;
                    let (lower, upper) =
                        if continuous || lim.lower.is_nan() || lim.upper.is_nan() || lim.lower >= lim.upper {
                            (f64::NEG_INFINITY, f64::INFINITY)
                        } else {
                            (lim.lower, lim.upper)
                        };
                    let positive_or_inf = |v: f64| if v > 0.0 { v } else { f64::INFINITY };
                    let (damping, friction) = j.dynamics.as_ref().map_or((0.0, 0.0), |d| (d.damping, d.friction));
                    joints[b] = Some(Joint {
                        name: j.name.clone(),
                        kind,
                        axis,
                        alignment: alignment_of(&axis),
                        placement: origin,
                        limits: JointLimits {
                            lower,
                            upper,
                            velocity: positive_or_inf(lim.velocity),
                            effort: positive_or_inf(lim.effort),
                        },
                        continuous,
                        urdf_damping: damping,
                        urdf_friction: friction,
                        drive: Drive::default(),
                        friction: Friction {
                            viscous: damping.max(0.0),
                            coulomb: friction.max(0.0),
                            stribeck: None,
                            sign: SignModel::Exact,
                        },
                    });
                    link_body[c] = Some(b);
                    link_place[c] = Se3::identity();
                    if !link_names.contains(j.name.as_str()) {
                        frames.push(Frame { name: j.name.clone(), parent: Some(b), placement: Se3::identity() });
                    }
                } else {
                    // fixed, or locked at a value: merge into the parent body
                    let place = match (kind_of(&j.joint_type), locked.get(&ji)) {
                        (Kind::Movable(kind), Some(&v)) => {
                            let axis = Vector3::from(j.axis.xyz.0);
                            let norm = axis.norm();
                            if !(norm > 1e-12 && norm.is_finite()) {
                                return Err(Error::ZeroAxis { joint: j.name.clone() });
                            }
                            let axis = axis / norm;
                            match kind {
                                JointKind::Revolute => {
                                    let r =
                                        nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_unchecked(axis), v);
                                    origin.compose(&Se3::new(*r.matrix(), Vector3::zeros()))
                                }
                                JointKind::Prismatic => origin.compose(&Se3::new(Matrix3::identity(), axis * v)),
                            }
                        }
                        _ => origin,
                    };
                    link_body[c] = link_body[l];
                    link_place[c] = place;
                    if !link_names.contains(j.name.as_str()) {
                        frames.push(Frame { name: j.name.clone(), parent: link_body[l], placement: place });
                    }
                }
                frames.push(Frame {
                    name: robot.links[c].name.clone(),
                    parent: link_body[c],
                    placement: link_place[c],
                });
            }
        }
        let joints: Vec<Joint> = joints.into_iter().map(|j| j.expect("every chain joint visited")).collect();
        let mut model = Model {
            name: robot.name.clone(),
            base_link: base_name,
            tip_link: tip_name,
            joints,
            bodies,
            body_links,
            frames,
            gravity: opts.gravity,
            locked: opts.locks.clone(),
        };
        if let Some(rf) = &opts.robot_file {
            rf.apply(&mut model)?;
        }
        check_mass_matrix(&model, &robot.joints[chain[n - 1]].child.link)?;
        Ok((model, warnings))
    }
}
