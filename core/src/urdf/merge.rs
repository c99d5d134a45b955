//! Step 4 of loading a URDF: the walk down the subtree that makes one body per chain joint, merging the links
//! fixed (or locked) to it, and a named frame per link and joint.

use super::chain::Chain;
use super::inertial::{moving_link_inertia, raw_inertial};
use super::tree::Tree;
use super::{kind_of, pose, Kind, LoadOptions, LoadWarning};
use crate::error::{Error, Result};
use crate::friction::{Friction, SignModel};
use crate::model::{alignment_of, Drive, Frame, Joint, JointKind, JointLimits};
use crate::spatial::{Inertia, Se3};
use nalgebra::{Matrix3, Vector3};
use std::collections::HashMap;

/// The parts of a [`crate::Model`] the walk produces.
pub(super) struct Merged {
    /// One joint per chain joint, base first.
    pub joints: Vec<Joint>,
    /// Body `k`'s inertia in joint `k`'s frame: its child link and every link fixed or locked to it.
    pub bodies: Vec<Inertia>,
    /// The links merged into each body.
    pub body_links: Vec<Vec<String>>,
    /// The base frame, then each joint's and child link's frame in walk order.
    pub frames: Vec<Frame>,
    /// What the inertial checks accepted but questioned.
    pub warnings: Vec<LoadWarning>,
}

/// Walks the links below the base in `chain.order`: a chain joint starts a body (its link at the identity in
/// the joint frame); a fixed joint, or one locked at its value, places its child in the parent's body (the
/// locked rotation or translation applied about or along its axis); links fixed to the base belong to no
/// body. Refuses, in walk order: an invalid `<inertial>` (of a moving link: see
/// [`moving_link_inertia`]; of a link fixed to the base: only non-finite values) and a chain or locked joint
/// with a zero or non-finite axis ([`Error::ZeroAxis`]).
pub(super) fn merged_bodies(
    robot: &urdf_rs::Robot,
    tree: &Tree,
    chain: &Chain,
    locks: &HashMap<usize, f64>,
    opts: &LoadOptions,
) -> Result<Merged> {
    let nl = robot.links.len();
    let n = chain.joints.len();
    let body_of_joint: HashMap<usize, usize> = chain.joints.iter().enumerate().map(|(b, &ji)| (ji, b)).collect();
    let mut warnings = Vec::new();
    let mut link_body: Vec<Option<usize>> = vec![None; nl];
    let mut link_place: Vec<Se3> = vec![Se3::identity(); nl];
    let mut joints: Vec<Option<Joint>> = vec![None; n];
    let mut frames = Vec::new();
    let mut bodies = vec![Inertia::zero(); n];
    let mut body_links: Vec<Vec<String>> = vec![Vec::new(); n];
    frames.push(Frame { name: chain.base_name.clone(), parent: None, placement: Se3::identity() });
    for &l in &chain.order {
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
        for &ji in &tree.children[l] {
            let j = &robot.joints[ji];
            let c = tree.joint_child[ji];
            let origin = link_place[l].compose(&pose(&j.origin));
            if let Some(&b) = body_of_joint.get(&ji) {
                let kind = match kind_of(&j.joint_type) {
                    Kind::Movable(k) => k,
                    _ => unreachable!("chain joints are movable"),
                };
                joints[b] = Some(chain_joint(j, kind, unit_axis(j)?, origin));
                link_body[c] = Some(b);
                link_place[c] = Se3::identity();
                if !tree.link_names.contains(j.name.as_str()) {
                    frames.push(Frame { name: j.name.clone(), parent: Some(b), placement: Se3::identity() });
                }
            } else {
                // fixed, or locked at a value: merge into the parent body
                let place = match (kind_of(&j.joint_type), locks.get(&ji)) {
                    (Kind::Movable(kind), Some(&v)) => locked_placement(&origin, kind, &unit_axis(j)?, v),
                    _ => origin,
                };
                link_body[c] = link_body[l];
                link_place[c] = place;
                if !tree.link_names.contains(j.name.as_str()) {
                    frames.push(Frame { name: j.name.clone(), parent: link_body[l], placement: place });
                }
            }
            frames.push(Frame { name: robot.links[c].name.clone(), parent: link_body[c], placement: link_place[c] });
        }
    }
    let joints: Vec<Joint> = joints.into_iter().map(|j| j.expect("every chain joint visited")).collect();
    Ok(Merged { joints, bodies, body_links, frames, warnings })
}

/// The joint's `<axis>` normalized; refuses a norm not above `1e-12` or not finite ([`Error::ZeroAxis`]).
fn unit_axis(j: &urdf_rs::Joint) -> Result<Vector3<f64>> {
    let axis = Vector3::from(j.axis.xyz.0);
    let norm = axis.norm();
    if !(norm > 1e-12 && norm.is_finite()) {
        return Err(Error::ZeroAxis { joint: j.name.clone() });
    }
    Ok(axis / norm)
}

/// A chain joint placed at `origin` in its parent body's frame. Limits: none (±∞) for a continuous joint and
/// for a missing, NaN or empty `lower..upper` range; a velocity or effort limit `≤ 0` means none (∞). URDF
/// `<dynamics>` damping and friction seed the viscous and Coulomb friction
/// (negative values clamped to 0).
fn chain_joint(j: &urdf_rs::Joint, kind: JointKind, axis: Vector3<f64>, origin: Se3) -> Joint {
    let continuous = matches!(j.joint_type, urdf_rs::JointType::Continuous);
    let lim = &j.limit;
    let (lower, upper) = if continuous || lim.lower.is_nan() || lim.upper.is_nan() || lim.lower >= lim.upper {
        (f64::NEG_INFINITY, f64::INFINITY)
    } else {
        (lim.lower, lim.upper)
    };
    let positive_or_inf = |v: f64| if v > 0.0 { v } else { f64::INFINITY };
    let (damping, friction) = j.dynamics.as_ref().map_or((0.0, 0.0), |d| (d.damping, d.friction));
    Joint {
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
    }
}

/// The child placement of a joint locked at `v`: `origin · exp(v·axis)`, a rotation by `v` rad about the unit
/// `axis` (revolute) or a translation by `v` m along it (prismatic).
fn locked_placement(origin: &Se3, kind: JointKind, axis: &Vector3<f64>, v: f64) -> Se3 {
    match kind {
        JointKind::Revolute => {
            let r = nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_unchecked(*axis), v);
            origin.compose(&Se3::new(*r.matrix(), Vector3::zeros()))
        }
        JointKind::Prismatic => origin.compose(&Se3::new(Matrix3::identity(), axis * v)),
    }
}
