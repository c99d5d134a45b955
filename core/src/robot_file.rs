//! The robot file (`--robot FILE.toml`): per-joint drive data that URDF lacks.
//!
//! ```toml
//! [joints.panda_joint1]
//! gear_ratio = 100.0        # k_r, motor turns per joint turn
//! rotor_inertia = 1.2e-5    # I_m, kg·m², motor side; armature = k_r² I_m
//! # armature = 0.12         # kg·m² at the joint; overrides k_r² I_m
//! viscous = 0.5             # F_v, N·m·s/rad at the joint (default: URDF damping)
//! coulomb = 0.8             # F_c, N·m at the joint (default: URDF friction)
//! stribeck_torque = 1.2     # F_s, N·m (needs stribeck_velocity)
//! stribeck_velocity = 0.02  # v_s, rad/s
//! sign = "smooth"           # "exact" (default) or "smooth"
//! smooth_velocity = 1e-3    # ε of tanh(q̇/ε), rad/s
//! torque_constant = 0.07    # N·m/A, motor side
//! joint_stiffness = 2.0e4   # K, N·m/rad at the joint (> 0); makes the joint elastic in the plant
//! joint_damping = 5.0       # D, N·m·s/rad at the joint (≥ 0, default 0; needs joint_stiffness)
//! backlash = 1.0e-3         # δ, rad at the joint: half width of the dead band (≥ 0, default 0; needs joint_stiffness)
//! ```
//! Unknown keys and unknown joints are errors.
//!
//! | key | symbol | unit | range | default |
//! |---|---|---|---|---|
//! | `gear_ratio` | `k_r` | motor turns per joint turn | > 0 | 1 |
//! | `rotor_inertia` | `I_m` | kg·m², motor side | ≥ 0 | 0 |
//! | `armature` | `B = k_r² I_m` | kg·m², joint side | ≥ 0 | `k_r² I_m` |
//! | `viscous` | `F_v` | N·m·s/rad | ≥ 0 | URDF damping |
//! | `coulomb` | `F_c` | N·m | ≥ 0 | URDF friction |
//! | `stribeck_torque`, `stribeck_velocity` | `F_s`, `v_s` | N·m, rad/s | ≥ 0, > 0 | none (both or neither) |
//! | `sign`, `smooth_velocity` | `σ`, `ε` | –, rad/s | `"exact"`/`"smooth"`, > 0 | exact, 1e-3 |
//! | `torque_constant` | `k_t` | N·m/A, motor side | ≥ 0 | 0 (unknown) |
//! | `joint_stiffness` | `K` | N·m/rad (N/m prismatic), joint side | > 0 | none: rigid joint |
//! | `joint_damping` | `D` | N·m·s/rad, joint side | ≥ 0 | 0 |
//! | `backlash` | `δ` | rad (m), joint side, half width | ≥ 0 | 0 |
//!
//! A joint with `joint_stiffness` is elastic (the two-mass model of [`plant`](crate::plant)): the armature
//! `B` is then the rotor's own mass behind the spring and must be > 0 (give `rotor_inertia` or
//! `armature`). `joint_damping` and `backlash` describe the spring and are errors without
//! `joint_stiffness`: a rigid joint has no backlash in this model.

use crate::error::{Error, Result};
use crate::friction::{Friction, SignModel, Stribeck};
use crate::model::{Drive, Joint};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Sign function choice in the robot file.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SignSpec {
    /// Exact sign.
    #[default]
    Exact,
    /// tanh(q̇/ε).
    Smooth,
}

/// Drive data of one joint; every field optional.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriveSpec {
    /// Gear ratio `k_r` (> 0).
    pub gear_ratio: Option<f64>,
    /// Rotor inertia (kg·m², motor side, ≥ 0).
    pub rotor_inertia: Option<f64>,
    /// Armature at the joint (kg·m², ≥ 0); overrides `k_r² I_m`.
    pub armature: Option<f64>,
    /// Viscous friction (N·m·s/rad, ≥ 0).
    pub viscous: Option<f64>,
    /// Coulomb friction (N·m, ≥ 0).
    pub coulomb: Option<f64>,
    /// Stribeck breakaway torque (N·m, ≥ 0).
    pub stribeck_torque: Option<f64>,
    /// Stribeck velocity (rad/s, > 0).
    pub stribeck_velocity: Option<f64>,
    /// Sign model.
    pub sign: Option<SignSpec>,
    /// Smooth-sign transition velocity (rad/s, > 0), default 1e-3.
    pub smooth_velocity: Option<f64>,
    /// Torque constant (N·m/A, ≥ 0).
    pub torque_constant: Option<f64>,
    /// Joint stiffness `K` (N·m/rad, > 0); its presence makes the joint elastic.
    pub joint_stiffness: Option<f64>,
    /// Joint damping `D` (N·m·s/rad, ≥ 0), default 0; only with `joint_stiffness`.
    pub joint_damping: Option<f64>,
    /// Backlash half width `δ` (rad, ≥ 0), default 0; only with `joint_stiffness`.
    pub backlash: Option<f64>,
}

/// The whole robot file.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotFile {
    /// Drive data by URDF joint name.
    #[serde(default)]
    pub joints: BTreeMap<String, DriveSpec>,
}

impl RobotFile {
    /// Parses TOML text.
    pub fn from_toml(text: &str) -> Result<Self> {
        toml::from_str(text).map_err(|e| Error::RobotFile { message: e.to_string() })
    }

    /// Reads and parses a file.
    pub fn from_file(path: &std::path::Path) -> Result<Self> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| Error::Io { path: path.display().to_string(), message: e.to_string() })?;
        Self::from_toml(&text).map_err(|e| match e {
            Error::RobotFile { message } => Error::RobotFile { message: format!("{}: {message}", path.display()) },
            other => other,
        })
    }

    /// The loading step that sets the drive data and friction of the chain's joints (before the model is
    /// assembled and its mass matrix checked, so the check sees the armature); a joint name the chain has no
    /// movable joint for is an error. Give the file to the loader in
    /// [`LoadOptions::robot_file`](crate::LoadOptions::robot_file).
    pub(crate) fn apply_to_joints(&self, joints: &mut [Joint]) -> Result<()> {
        for (name, spec) in &self.joints {
            let joint = joints.iter_mut().find(|j| j.name == *name).ok_or_else(|| Error::UnknownJoint {
                joint: name.clone(),
                hint: " in robot file (not a movable joint of the chain)".to_string(),
            })?;
            let field = |key: &str| format!("joints.{name}.{key}");
            let nonneg = |key: &str, v: Option<f64>| -> Result<Option<f64>> {
                match v {
                    Some(x) if !(x >= 0.0 && x.is_finite()) => Err(Error::InvalidParameter {
                        name: field(key),
                        value: x,
                        reason: "must be finite and ≥ 0".into(),
                    }),
                    other => Ok(other),
                }
            };
            let pos = |key: &str, v: Option<f64>| -> Result<Option<f64>> {
                match v {
                    Some(x) if !(x > 0.0 && x.is_finite()) => Err(Error::InvalidParameter {
                        name: field(key),
                        value: x,
                        reason: "must be finite and > 0".into(),
                    }),
                    other => Ok(other),
                }
            };
            let gear_ratio = pos("gear_ratio", spec.gear_ratio)?.unwrap_or(1.0);
            let rotor_inertia = nonneg("rotor_inertia", spec.rotor_inertia)?.unwrap_or(0.0);
            let armature = nonneg("armature", spec.armature)?.unwrap_or(gear_ratio * gear_ratio * rotor_inertia);
            let torque_constant = nonneg("torque_constant", spec.torque_constant)?.unwrap_or(0.0);
            let joint_stiffness = pos("joint_stiffness", spec.joint_stiffness)?;
            let joint_damping = nonneg("joint_damping", spec.joint_damping)?;
            let backlash = nonneg("backlash", spec.backlash)?;
            if joint_stiffness.is_none() {
                for (key, v) in [("joint_damping", joint_damping), ("backlash", backlash)] {
                    if let Some(v) = v {
                        return Err(Error::InvalidParameter {
                            name: field(key),
                            value: v,
                            reason: "only with joint_stiffness (an elastic joint)".into(),
                        });
                    }
                }
            } else if armature <= 0.0 {
                return Err(Error::InvalidParameter {
                    name: field("armature"),
                    value: armature,
                    reason:
                        "an elastic joint (joint_stiffness given) needs a rotor: give rotor_inertia > 0 or armature > 0"
                            .into(),
                });
            }
            joint.drive = Drive {
                gear_ratio,
                rotor_inertia,
                armature,
                torque_constant,
                joint_stiffness,
                joint_damping: joint_damping.unwrap_or(0.0),
                backlash: backlash.unwrap_or(0.0),
            };
            let viscous = nonneg("viscous", spec.viscous)?.unwrap_or(joint.friction.viscous);
            let coulomb = nonneg("coulomb", spec.coulomb)?.unwrap_or(joint.friction.coulomb);
            let stribeck = match (
                nonneg("stribeck_torque", spec.stribeck_torque)?,
                pos("stribeck_velocity", spec.stribeck_velocity)?,
            ) {
                (Some(static_torque), Some(velocity)) => Some(Stribeck { static_torque, velocity }),
                (None, None) => None,
                (Some(v), None) | (None, Some(v)) => {
                    return Err(Error::InvalidParameter {
                        name: field("stribeck_torque/stribeck_velocity"),
                        value: v,
                        reason: "give both stribeck_torque and stribeck_velocity".into(),
                    })
                }
            };
            let sign = match spec.sign.unwrap_or_default() {
                SignSpec::Exact => {
                    if let Some(v) = spec.smooth_velocity {
                        return Err(Error::InvalidParameter {
                            name: field("smooth_velocity"),
                            value: v,
                            reason: "only with sign = \"smooth\"".into(),
                        });
                    }
                    SignModel::Exact
                }
                SignSpec::Smooth => {
                    SignModel::Smooth { velocity: pos("smooth_velocity", spec.smooth_velocity)?.unwrap_or(1e-3) }
                }
            };
            joint.friction = Friction { viscous, coulomb, stribeck, sign };
        }
        Ok(())
    }
}
