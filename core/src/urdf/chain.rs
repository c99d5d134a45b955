//! Step 3 of loading a URDF: the chain of movable joints from the base link to the tip link.

use super::tree::Tree;
use super::{kind_of, Kind, LoadOptions};
use crate::error::{Error, Result};
use std::collections::HashMap;

/// The cut of the tree the model covers.
pub(super) struct Chain {
    /// The base link's name (world frame).
    pub base_name: String,
    /// The tip link's name.
    pub tip_name: String,
    /// The links below the base (itself first), depth first.
    pub order: Vec<usize>,
    /// The movable (not locked) joints from base to tip, base first: joint `k` of the model is `joints[k]`.
    pub joints: Vec<usize>,
    /// The child link of the last chain joint.
    pub end_link: usize,
}

/// The chain from the base ([`LoadOptions::base`], default the root) to the tip ([`LoadOptions::tip`],
/// default the child of the deepest movable joint). Refuses, in this order: an unknown base; a joint below
/// the base of an unsupported type ([`Error::UnsupportedJointType`]); an unknown tip, or one not below the
/// base; no movable joint below the base ([`Error::NoMovableJoint`]); a movable joint below the base but off
/// the chain ([`Error::OffChainJoint`]); an empty chain; a mimic joint on the chain ([`Error::MimicJoint`]).
pub(super) fn chain(
    robot: &urdf_rs::Robot,
    tree: &Tree,
    locks: &HashMap<usize, f64>,
    opts: &LoadOptions,
) -> Result<Chain> {
    let base = match &opts.base {
        Some(b) => *tree.link_idx.get(b.as_str()).ok_or_else(|| Error::UnknownLink { link: b.clone() })?,
        None => tree.root,
    };
    let base_name = robot.links[base].name.clone();
    let order = tree.subtree(base);
    let mut movable_in_subtree = Vec::new();
    for &l in &order {
        for &ji in &tree.children[l] {
            if is_movable(robot, locks, ji)? {
                movable_in_subtree.push(ji);
            }
        }
    }
    let tip = tip_link(tree, opts, base, &base_name, &order, &movable_in_subtree)?;
    let tip_name = robot.links[tip].name.clone();
    let path = tree
        .path_to(base, tip)
        .ok_or_else(|| Error::TipNotBelowBase { tip: tip_name.clone(), base: base_name.clone() })?;
    let mut joints = Vec::new();
    for &ji in &path {
        if is_movable(robot, locks, ji)? {
            joints.push(ji);
        }
    }
    for &ji in &movable_in_subtree {
        if !joints.contains(&ji) {
            return Err(Error::OffChainJoint { joint: robot.joints[ji].name.clone(), base: base_name, tip: tip_name });
        }
    }
    let Some(&last) = joints.last() else {
        return Err(Error::NoMovableJoint { base: base_name });
    };
    for &ji in &joints {
        if robot.joints[ji].mimic.is_some() {
            return Err(Error::MimicJoint { joint: robot.joints[ji].name.clone() });
        }
    }
    Ok(Chain { base_name, tip_name, order, joints, end_link: tree.joint_child[last] })
}

/// Whether joint `ji` moves in the model: revolute, continuous or prismatic and not locked. Refuses a
/// floating, planar or spherical joint ([`Error::UnsupportedJointType`]).
fn is_movable(robot: &urdf_rs::Robot, locks: &HashMap<usize, f64>, ji: usize) -> Result<bool> {
    let j = &robot.joints[ji];
    match kind_of(&j.joint_type) {
        Kind::Movable(_) => Ok(!locks.contains_key(&ji)),
        Kind::Fixed => Ok(false),
        Kind::Other(k) => Err(Error::UnsupportedJointType { joint: j.name.clone(), kind: k.to_string() }),
    }
}

/// The tip link: [`LoadOptions::tip`], which must be known and in the subtree `order` of the base; by default
/// the child of the deepest of the `movable` joints (the last of the deepest, in `order`).
fn tip_link(
    tree: &Tree,
    opts: &LoadOptions,
    base: usize,
    base_name: &str,
    order: &[usize],
    movable: &[usize],
) -> Result<usize> {
    match &opts.tip {
        Some(t) => {
            let tl = *tree.link_idx.get(t.as_str()).ok_or_else(|| Error::UnknownLink { link: t.clone() })?;
            if !order.contains(&tl) {
                return Err(Error::TipNotBelowBase { tip: t.clone(), base: base_name.to_string() });
            }
            Ok(tl)
        }
        None => {
            // the deepest movable joint; all others must lie on its path
            let deepest = movable
                .iter()
                .copied()
                .max_by_key(|&ji| tree.path_to(base, tree.joint_child[ji]).map_or(0, |p| p.len()))
                .ok_or_else(|| Error::NoMovableJoint { base: base_name.to_string() })?;
            Ok(tree.joint_child[deepest])
        }
    }
}
