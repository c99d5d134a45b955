//! Checked modified copies of a [`Model`]: [`Model::edit`] → change drive, friction, limits or gravity →
//! [`ModelEdit::finish`], which re-runs the checks a loaded model passed.
//!
//! A built model is never changed in place; a variant (a controller's model error, a rigid copy of an elastic
//! arm, a test arm with armature) is a new model. What it may differ in is what the robot file and the
//! load options supply: per-joint [`Drive`], [`Friction`] and [`JointLimits`], and gravity. The geometry, the
//! axes and their derived alignment, and the bodies stay those of the loaded model (a payload:
//! [`Model::with_payload`]; estimated parameters: [`model_with_params`](crate::model_with_params)).
//!
//! What [`ModelEdit::finish`] checks is listed there.

use super::{Drive, JointLimits, Model};
use crate::error::{Error, Result};
use crate::friction::{Friction, SignModel};
use nalgebra::Vector3;

/// A modified copy of a model being prepared; [`finish`](ModelEdit::finish) checks it and returns the new
/// [`Model`]. Made by [`Model::edit`].
///
/// It may differ from the original in what the robot file and the load options supply: per-joint [`Drive`],
/// [`Friction`] and [`JointLimits`], and gravity. Geometry, axes (and their derived alignment) and bodies stay
/// those of the original (a payload: [`Model::with_payload`]; estimated parameters:
/// [`model_with_params`](crate::model_with_params)).
#[derive(Clone, Debug)]
#[must_use = "a ModelEdit does nothing until `finish` returns the checked model"]
pub struct ModelEdit {
    model: Model,
}

impl Model {
    /// Starts a modified copy of this model (allocates: clones it). The model itself is not changed.
    ///
    /// ```
    /// # use rmc_core::{Model, ModelBuilder, JointKind, Inertia, Se3};
    /// # use nalgebra::{Matrix3, Vector3};
    /// # let model = ModelBuilder::new("arm")
    /// #     .joint("j1", JointKind::Revolute, Vector3::z(), Se3::identity(),
    /// #         Inertia::from_com(1.0, Vector3::new(0.1, 0.0, 0.0), Matrix3::identity() * 0.01)).unwrap()
    /// #     .build().unwrap();
    /// let mut edit = model.edit();
    /// for i in 0..model.nv() {
    ///     edit.drive_mut(i).armature = 0.05; // kg·m²
    /// }
    /// let with_armature = edit.finish().unwrap();
    /// assert_eq!(with_armature.joint(0).drive().armature, 0.05);
    /// assert_eq!(model.joint(0).drive().armature, 0.0);
    /// ```
    pub fn edit(&self) -> ModelEdit {
        ModelEdit { model: self.clone() }
    }
}

impl ModelEdit {
    /// Number of joints of the model being edited.
    pub fn nv(&self) -> usize {
        self.model.nv()
    }

    /// The model as edited so far (not yet checked).
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Drive data of joint `i` (panics when `i >= nv()`, as slice indexing does).
    pub fn drive_mut(&mut self, i: usize) -> &mut Drive {
        &mut self.model.joints[i].drive
    }

    /// Friction model of joint `i` (panics when `i >= nv()`).
    pub fn friction_mut(&mut self, i: usize) -> &mut Friction {
        &mut self.model.joints[i].friction
    }

    /// Limits of joint `i` (panics when `i >= nv()`).
    pub fn limits_mut(&mut self, i: usize) -> &mut JointLimits {
        &mut self.model.joints[i].limits
    }

    /// Sets gravity in the base frame (m/s²).
    pub fn set_gravity(&mut self, gravity: Vector3<f64>) -> &mut Self {
        self.model.gravity = gravity;
        self
    }

    /// The checked model, or the first check it fails. Allocates (a workspace for the mass-matrix check).
    ///
    /// Refuses, in this order (the first problem is the one reported):
    /// - gravity with a component that is not finite ([`Error::InvalidParameter`] `gravity`, as the loader);
    /// - per joint, base to tip, a value outside the range the robot file accepts ([`Error::InvalidParameter`]
    ///   named `joints.NAME.KEY` with the robot file's key, see [`robot_file`](crate::robot_file)): gear ratio,
    ///   joint stiffness and Stribeck or smooth-sign velocity finite and > 0; rotor inertia, armature, torque
    ///   constant, joint damping, backlash, viscous and Coulomb friction and Stribeck torque finite and ≥ 0;
    ///   joint damping or backlash on a rigid joint; an elastic joint without armature;
    /// - per joint, limits that are NaN, an empty range `lower ≥ upper`, or a velocity or effort limit not > 0
    ///   (`joints.NAME.limits.KEY`; ±∞ is allowed, as the loader gives it for "none");
    /// - `M(q) + diag(armature)` not positive definite ([`Error::SingularMassMatrix`] or
    ///   [`Error::MissingInertial`], the loader's final check, same configurations).
    pub fn finish(self) -> Result<Model> {
        let model = self.model;
        crate::urdf::finite_gravity(&model.gravity)?;
        for j in &model.joints {
            check_drive(&j.name, &j.drive)?;
            check_friction(&j.name, &j.friction)?;
            check_limits(&j.name, &j.limits)?;
        }
        let end_link = model.body_links.last().and_then(|links| links.first()).map_or("", String::as_str);
        crate::urdf::check_mass_matrix(&model, end_link)?;
        Ok(model)
    }
}

/// `Err(InvalidParameter)` named `joints.{joint}.{key}` unless `ok(value)`.
fn require(joint: &str, key: &str, value: f64, ok: bool, reason: &str) -> Result<()> {
    if ok {
        Ok(())
    } else {
        Err(Error::InvalidParameter { name: format!("joints.{joint}.{key}"), value, reason: reason.into() })
    }
}

fn nonneg(joint: &str, key: &str, v: f64) -> Result<()> {
    require(joint, key, v, v >= 0.0 && v.is_finite(), "must be finite and ≥ 0")
}

fn pos(joint: &str, key: &str, v: f64) -> Result<()> {
    require(joint, key, v, v > 0.0 && v.is_finite(), "must be finite and > 0")
}

/// The ranges [`RobotFile`](crate::RobotFile) accepts, with its keys and reasons.
fn check_drive(joint: &str, d: &Drive) -> Result<()> {
    pos(joint, "gear_ratio", d.gear_ratio)?;
    nonneg(joint, "rotor_inertia", d.rotor_inertia)?;
    nonneg(joint, "armature", d.armature)?;
    nonneg(joint, "torque_constant", d.torque_constant)?;
    if let Some(k) = d.joint_stiffness {
        pos(joint, "joint_stiffness", k)?;
    }
    nonneg(joint, "joint_damping", d.joint_damping)?;
    nonneg(joint, "backlash", d.backlash)?;
    match d.joint_stiffness {
        None => {
            for (key, v) in [("joint_damping", d.joint_damping), ("backlash", d.backlash)] {
                require(joint, key, v, v == 0.0, "only with joint_stiffness (an elastic joint)")?;
            }
            Ok(())
        }
        Some(_) => require(
            joint,
            "armature",
            d.armature,
            d.armature > 0.0,
            "an elastic joint (joint_stiffness given) needs a rotor: give rotor_inertia > 0 or armature > 0",
        ),
    }
}

/// The ranges [`RobotFile`](crate::RobotFile) accepts for friction, with its keys.
fn check_friction(joint: &str, f: &Friction) -> Result<()> {
    nonneg(joint, "viscous", f.viscous)?;
    nonneg(joint, "coulomb", f.coulomb)?;
    if let Some(s) = f.stribeck {
        nonneg(joint, "stribeck_torque", s.static_torque)?;
        pos(joint, "stribeck_velocity", s.velocity)?;
    }
    if let SignModel::Smooth { velocity } = f.sign {
        pos(joint, "smooth_velocity", velocity)?;
    }
    Ok(())
}

/// What the loader gives: a non-empty position range (±∞ for none), velocity and effort limits > 0 (∞ for
/// none).
fn check_limits(joint: &str, l: &JointLimits) -> Result<()> {
    require(joint, "limits.lower", l.lower, !l.lower.is_nan(), "must not be NaN")?;
    require(joint, "limits.upper", l.upper, !l.upper.is_nan() && l.upper > l.lower, "must be above limits.lower")?;
    require(joint, "limits.velocity", l.velocity, l.velocity > 0.0, "must be > 0 (∞ for none)")?;
    require(joint, "limits.effort", l.effort, l.effort > 0.0, "must be > 0 (∞ for none)")
}
