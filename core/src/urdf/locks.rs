//! Step 2 of loading a URDF: the joints locked at a value ([`LoadOptions::locks`]).

use super::tree::Tree;
use super::{kind_of, Kind, LoadOptions};
use crate::error::{Error, Result};
use std::collections::HashMap;

/// The locked joints: value (rad or m) by joint index. Refuses, lock by lock in the given order, an unknown
/// joint ([`Error::UnknownJoint`]), then ([`Error::BadLock`]) a joint that is not revolute, continuous or
/// prismatic, a value that is not finite or lies outside the joint's limits (continuous joints and joints
/// without a limit range take any value), and a joint locked twice.
pub(super) fn locks(robot: &urdf_rs::Robot, tree: &Tree, opts: &LoadOptions) -> Result<HashMap<usize, f64>> {
    let mut locked: HashMap<usize, f64> = HashMap::new();
    for (name, value) in &opts.locks {
        let ji = *tree
            .joint_idx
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
    Ok(locked)
}
