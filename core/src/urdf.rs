//! Loading a [`Model`] from URDF (parsed by `urdf-rs`).
//!
//! Fixed joints, and joints locked at a value, merge their child link into the parent body (its inertia
//! moved into the parent body's frame, Pinocchio's convention); the movable joints left must form one chain
//! from the base link to the tip link. Every link and joint becomes a named [`Frame`].

use crate::error::{Error, Result};
use crate::friction::{Friction, SignModel};
use crate::model::{alignment_of, Drive, Frame, Joint, JointKind, JointLimits, Model};
use crate::robot_file::RobotFile;
use crate::spatial::{Inertia, Se3};
use nalgebra::{Matrix3, SymmetricEigen, Vector3};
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
}

impl Default for LoadOptions {
    fn default() -> Self {
        Self {
            base: None,
            tip: None,
            locks: Vec::new(),
            gravity: Vector3::new(0.0, 0.0, -9.81),
            robot_file: None,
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
        urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
            Kind::Movable(JointKind::Revolute)
        }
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

/// Validates a link's `<inertial>`; `None` when the link has none (all zero).
fn link_inertia(link: &urdf_rs::Link) -> Result<Option<Inertia>> {
    let inertial = &link.inertial;
    let m = inertial.mass.value;
    let i = &inertial.inertia;
    let i_c = Matrix3::new(
        i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
    );
    let vals = [m, i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz];
    if let Some(bad) = vals.iter().find(|v| !v.is_finite()) {
        return Err(Error::InvalidInertia {
            link: link.name.clone(),
            reason: format!("non-finite value {bad}"),
        });
    }
    if m == 0.0 && i_c.iter().all(|v| *v == 0.0) {
        return Ok(None);
    }
    if !(m > 0.0) {
        return Err(Error::NonPositiveMass {
            link: link.name.clone(),
            mass: m,
        });
    }
    let eig = SymmetricEigen::new(i_c).eigenvalues;
    let tol = 1e-9 * eig.iter().map(|v| v.abs()).sum::<f64>().max(1e-300);
    let (a, b, c) = (eig[0], eig[1], eig[2]);
    if a < -tol || b < -tol || c < -tol {
        return Err(Error::InvalidInertia {
            link: link.name.clone(),
            reason: format!("principal moments ({a:.6e}, {b:.6e}, {c:.6e}) must be ≥ 0"),
        });
    }
    if a > b + c + tol || b > a + c + tol || c > a + b + tol {
        return Err(Error::InvalidInertia {
            link: link.name.clone(),
            reason: format!(
                "principal moments ({a:.6e}, {b:.6e}, {c:.6e}) violate the triangle inequality"
            ),
        });
    }
    let com_frame = pose(&inertial.origin);
    // Inertia given about the COM in the inertial frame: rotate into the link frame.
    let r = com_frame.rotation;
    Ok(Some(Inertia::from_com(
        m,
        com_frame.translation,
        r * i_c * r.transpose(),
    )))
}

impl Model {
    /// Loads a model from URDF text.
    pub fn from_urdf_str(text: &str, opts: &LoadOptions) -> Result<Model> {
        let robot = urdf_rs::read_from_string(text).map_err(|e| Error::Urdf {
            message: e.to_string(),
        })?;
        Self::from_urdf(&robot, opts)
    }

    /// Loads a model from a URDF file.
    pub fn from_urdf_file(path: &std::path::Path, opts: &LoadOptions) -> Result<Model> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        Self::from_urdf_str(&text, opts).map_err(|e| match e {
            Error::Urdf { message } => Error::Urdf {
                message: format!("{}: {message}", path.display()),
            },
            other => other,
        })
    }

    /// Builds a model from a parsed URDF.
    pub fn from_urdf(robot: &urdf_rs::Robot, opts: &LoadOptions) -> Result<Model> {
        // ---- names and tree structure
        let mut link_idx: HashMap<&str, usize> = HashMap::new();
        for (i, l) in robot.links.iter().enumerate() {
            if link_idx.insert(l.name.as_str(), i).is_some() {
                return Err(Error::DuplicateName {
                    kind: "link",
                    name: l.name.clone(),
                });
            }
        }
        let mut joint_idx: HashMap<&str, usize> = HashMap::new();
        for (i, j) in robot.joints.iter().enumerate() {
            if joint_idx.insert(j.name.as_str(), i).is_some() {
                return Err(Error::DuplicateName {
                    kind: "joint",
                    name: j.name.clone(),
                });
            }
        }
        let nl = robot.links.len();
        // Frame names: a joint frame is skipped when a link has the same name (links win).
        let link_names: std::collections::HashSet<&str> =
            robot.links.iter().map(|l| l.name.as_str()).collect();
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
                .ok_or_else(|| Error::UnknownLink {
                    link: j.parent.link.clone(),
                })?;
            let c = *link_idx
                .get(j.child.link.as_str())
                .ok_or_else(|| Error::UnknownLink {
                    link: j.child.link.clone(),
                })?;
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
            let names: Vec<&str> = roots
                .iter()
                .map(|&l| robot.links[l].name.as_str())
                .collect();
            return Err(Error::Structure {
                message: format!("expected one root link, found {}: {:?}", names.len(), names),
            });
        }
        // ---- locks
        let mut locked: HashMap<usize, f64> = HashMap::new();
        for (name, value) in &opts.locks {
            let ji = *joint_idx
                .get(name.as_str())
                .ok_or_else(|| Error::UnknownJoint {
                    joint: name.clone(),
                    hint: " (--lock)".into(),
                })?;
            let j = &robot.joints[ji];
            if !matches!(kind_of(&j.joint_type), Kind::Movable(_)) {
                return Err(Error::BadLock {
                    joint: name.clone(),
                    reason: "only revolute, continuous and prismatic joints can be locked".into(),
                });
            }
            if !value.is_finite() {
                return Err(Error::BadLock {
                    joint: name.clone(),
                    reason: format!("value {value} is not finite"),
                });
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
                return Err(Error::BadLock {
                    joint: name.clone(),
                    reason: "locked twice".into(),
                });
            }
        }
        // ---- base, subtree, chain
        let base = match &opts.base {
            Some(b) => *link_idx
                .get(b.as_str())
                .ok_or_else(|| Error::UnknownLink { link: b.clone() })?,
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
                Kind::Other(k) => Err(Error::UnsupportedJointType {
                    joint: j.name.clone(),
                    kind: k.to_string(),
                }),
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
                let tl = *link_idx
                    .get(t.as_str())
                    .ok_or_else(|| Error::UnknownLink { link: t.clone() })?;
                if !in_subtree[tl] {
                    return Err(Error::TipNotBelowBase {
                        tip: t.clone(),
                        base: base_name,
                    });
                }
                tl
            }
            None => {
                // the deepest movable joint; all others must lie on its path
                let deepest = movable_in_subtree
                    .iter()
                    .copied()
                    .max_by_key(|&ji| {
                        path_to(link_idx[robot.joints[ji].child.link.as_str()])
                            .map_or(0, |p| p.len())
                    })
                    .ok_or_else(|| Error::NoMovableJoint {
                        base: base_name.clone(),
                    })?;
                link_idx[robot.joints[deepest].child.link.as_str()]
            }
        };
        let tip_name = robot.links[tip].name.clone();
        let path = path_to(tip).ok_or_else(|| Error::TipNotBelowBase {
            tip: tip_name.clone(),
            base: base_name.clone(),
        })?;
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
                return Err(Error::MimicJoint {
                    joint: robot.joints[ji].name.clone(),
                });
            }
        }
        let body_of_joint: HashMap<usize, usize> =
            chain.iter().enumerate().map(|(b, &ji)| (ji, b)).collect();

        // ---- walk the subtree: each link's body and placement in that body's frame
        let n = chain.len();
        let mut link_body: Vec<Option<usize>> = vec![None; nl];
        let mut link_place: Vec<Se3> = vec![Se3::identity(); nl];
        let mut joints: Vec<Option<Joint>> = vec![None; n];
        let mut frames = Vec::new();
        let mut bodies = vec![Inertia::zero(); n];
        let mut body_links: Vec<Vec<String>> = vec![Vec::new(); n];
        frames.push(Frame {
            name: base_name.clone(),
            parent: None,
            placement: Se3::identity(),
        });
        for &l in &order {
            let link = &robot.links[l];
            if let Some(inertia) = link_inertia(link)? {
                if let Some(b) = link_body[l] {
                    bodies[b] += inertia.transformed(&link_place[l]);
                }
            }
            if let Some(b) = link_body[l] {
                body_links[b].push(link.name.clone());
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
                        return Err(Error::ZeroAxis {
                            joint: j.name.clone(),
                        });
                    }
                    let axis = axis / norm;
                    let continuous = matches!(j.joint_type, urdf_rs::JointType::Continuous);
                    let lim = &j.limit;
                    let (lower, upper) = if continuous || !(lim.lower < lim.upper) {
                        (f64::NEG_INFINITY, f64::INFINITY)
                    } else {
                        (lim.lower, lim.upper)
                    };
                    let positive_or_inf = |v: f64| if v > 0.0 { v } else { f64::INFINITY };
                    let (damping, friction) = j
                        .dynamics
                        .as_ref()
                        .map_or((0.0, 0.0), |d| (d.damping, d.friction));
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
                        frames.push(Frame {
                            name: j.name.clone(),
                            parent: Some(b),
                            placement: Se3::identity(),
                        });
                    }
                } else {
                    // fixed, or locked at a value: merge into the parent body
                    let place = match (kind_of(&j.joint_type), locked.get(&ji)) {
                        (Kind::Movable(kind), Some(&v)) => {
                            let axis = Vector3::from(j.axis.xyz.0);
                            let norm = axis.norm();
                            if !(norm > 1e-12 && norm.is_finite()) {
                                return Err(Error::ZeroAxis {
                                    joint: j.name.clone(),
                                });
                            }
                            let axis = axis / norm;
                            match kind {
                                JointKind::Revolute => {
                                    let r = nalgebra::Rotation3::from_axis_angle(
                                        &nalgebra::Unit::new_unchecked(axis),
                                        v,
                                    );
                                    origin.compose(&Se3::new(*r.matrix(), Vector3::zeros()))
                                }
                                JointKind::Prismatic => {
                                    origin.compose(&Se3::new(Matrix3::identity(), axis * v))
                                }
                            }
                        }
                        _ => origin,
                    };
                    link_body[c] = link_body[l];
                    link_place[c] = place;
                    if !link_names.contains(j.name.as_str()) {
                        frames.push(Frame {
                            name: j.name.clone(),
                            parent: link_body[l],
                            placement: place,
                        });
                    }
                }
                frames.push(Frame {
                    name: robot.links[c].name.clone(),
                    parent: link_body[c],
                    placement: link_place[c],
                });
            }
        }
        let joints: Vec<Joint> = joints
            .into_iter()
            .map(|j| j.expect("every chain joint visited"))
            .collect();
        // The chain end must carry mass, or M(q) is singular.
        if bodies[n - 1].mass <= 0.0 && bodies[n - 1].i_o.iter().all(|v| *v == 0.0) {
            return Err(Error::MissingInertial {
                link: robot.joints[chain[n - 1]].child.link.clone(),
            });
        }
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
        Ok(model)
    }
}
