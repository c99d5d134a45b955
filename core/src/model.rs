//! The immutable robot model: a serial chain of 1-DOF joints with rigid bodies, drive data and frames.
//!
//! Joint `i` moves body `i`; body `i-1` (or the base for `i = 0`) is its parent. Each body's frame is its
//! joint's frame (the URDF child link frame), so `parent_M_i(q) = placement_i · X_J(q_i)`.

use crate::error::{Error, Result};
use crate::friction::Friction;
use crate::spatial::{Inertia, Motion, Se3};
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

mod edit;
pub use edit::ModelEdit;

/// The motion a joint allows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum JointKind {
    /// Rotation about the axis (rad); URDF `revolute` and `continuous`.
    Revolute,
    /// Translation along the axis (m).
    Prismatic,
}

/// Axis alignment, used to pick a cheap rotation (Pinocchio's RevoluteX/Y/Z specializations).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum AxisAlignment {
    /// `±e_k`: index `k` and sign.
    Aligned(usize, bool),
    /// Any other unit axis.
    General,
}

/// Joint limits from the URDF (SI units: rad or m, rad/s or m/s, N·m or N).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointLimits {
    /// Lower position limit (−∞ for continuous joints).
    pub lower: f64,
    /// Upper position limit (+∞ for continuous joints).
    pub upper: f64,
    /// Velocity limit (∞ when the URDF gives none).
    pub velocity: f64,
    /// Effort limit (∞ when the URDF gives none).
    pub effort: f64,
}

/// Drive data per joint that URDF lacks (from the robot file).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Drive {
    /// Gear ratio `k_r` (motor turns per joint turn).
    pub gear_ratio: f64,
    /// Rotor inertia `I_m` on the motor side (kg·m²).
    pub rotor_inertia: f64,
    /// Armature reflected to the joint, `k_r² I_m` unless given explicitly (kg·m²).
    pub armature: f64,
    /// Motor torque constant (N·m/A, motor side); 0 when unknown.
    pub torque_constant: f64,
    /// Joint (transmission) stiffness `K` between the rotor and the link, reflected to the joint side
    /// (N·m/rad, or N/m for a prismatic joint); `None`: a rigid joint. `Some(K)` makes the joint elastic in
    /// the [plant](crate::plant) (two-mass model, the armature becomes the separate rotor mass `B`).
    #[serde(default)]
    pub joint_stiffness: Option<f64>,
    /// Joint damping `D` in parallel with the stiffness (N·m·s/rad); only used by elastic joints.
    #[serde(default)]
    pub joint_damping: f64,
    /// Backlash half width `δ` of the transmission's dead band (rad, joint side; total gap `2δ`); only used
    /// by elastic joints.
    #[serde(default)]
    pub backlash: f64,
}

impl Default for Drive {
    fn default() -> Self {
        Self {
            gear_ratio: 1.0,
            rotor_inertia: 0.0,
            armature: 0.0,
            torque_constant: 0.0,
            joint_stiffness: None,
            joint_damping: 0.0,
            backlash: 0.0,
        }
    }
}

/// One movable joint of the chain.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Joint {
    /// URDF joint name.
    pub(crate) name: String,
    /// Revolute or prismatic.
    pub(crate) kind: JointKind,
    /// Unit axis in the joint frame (the alignment is derived from it).
    pub(crate) axis: Vector3<f64>,
    /// Alignment of `axis`, derived at build time.
    pub(crate) alignment: AxisAlignment,
    /// Joint frame at `q = 0` in the parent body's frame.
    pub(crate) placement: Se3,
    /// Limits.
    pub(crate) limits: JointLimits,
    /// Whether the URDF type was `continuous`.
    pub(crate) continuous: bool,
    /// URDF `<dynamics damping>` (N·m·s/rad); not part of rigid-body algorithms.
    pub(crate) urdf_damping: f64,
    /// URDF `<dynamics friction>` (N·m); not part of rigid-body algorithms.
    pub(crate) urdf_friction: f64,
    /// Drive data.
    pub(crate) drive: Drive,
    /// Friction model used by the plant and friction compensation.
    pub(crate) friction: Friction,
}

impl Joint {
    /// URDF joint name.
    #[inline(always)]
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Revolute or prismatic.
    #[inline(always)]
    pub fn kind(&self) -> JointKind {
        self.kind
    }

    /// Joint frame at `q = 0` in the parent body's frame.
    #[inline(always)]
    pub fn placement(&self) -> &Se3 {
        &self.placement
    }

    /// Position, velocity and effort limits (SI units).
    #[inline(always)]
    pub fn limits(&self) -> &JointLimits {
        &self.limits
    }

    /// Whether the URDF type was `continuous`.
    #[inline(always)]
    pub fn continuous(&self) -> bool {
        self.continuous
    }

    /// URDF `<dynamics damping>` (N·m·s/rad).
    #[inline(always)]
    pub fn urdf_damping(&self) -> f64 {
        self.urdf_damping
    }

    /// URDF `<dynamics friction>` (N·m).
    #[inline(always)]
    pub fn urdf_friction(&self) -> f64 {
        self.urdf_friction
    }

    /// Drive data (gear ratio, rotor inertia, armature, elasticity).
    #[inline(always)]
    pub fn drive(&self) -> &Drive {
        &self.drive
    }

    /// Friction model used by the plant and friction compensation.
    #[inline(always)]
    pub fn friction(&self) -> &Friction {
        &self.friction
    }

    /// Unit axis in the joint frame.
    #[inline(always)]
    pub fn axis(&self) -> &Vector3<f64> {
        &self.axis
    }

    /// Alignment of the axis with a coordinate axis (derived from it when the model was built).
    #[inline(always)]
    pub fn alignment(&self) -> AxisAlignment {
        self.alignment
    }

    /// Joint transform `X_J(q)` composed with the placement: `parent_M_i(q) = placement · X_J(q)`.
    ///
    /// Real-time: allocation-free.
    #[inline(always)]
    pub fn local_placement(&self, q: f64) -> Se3 {
        let p = &self.placement;
        match self.kind {
            JointKind::Prismatic => {
                Se3 { rotation: p.rotation, translation: p.translation + p.rotation * (self.axis * q) }
            }
            JointKind::Revolute => {
                let (s, c) = sin_cos(q);
                let r = &p.rotation;
                let rotation = match self.alignment {
                    AxisAlignment::Aligned(k, positive) => {
                        let s = if positive { s } else { -s };
                        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
                        let mut out = *r;
                        let ci = r.column(i);
                        let cj = r.column(j);
                        out.set_column(i, &(ci * c + cj * s));
                        out.set_column(j, &(cj * c - ci * s));
                        out
                    }
                    AxisAlignment::General => {
                        let a = &self.axis;
                        let rj = Matrix3::identity() * c + crate::spatial::skew(a) * s + a * a.transpose() * (1.0 - c);
                        r * rj
                    }
                };
                Se3 { rotation, translation: p.translation }
            }
        }
    }

    /// Motion subspace `S` in the joint frame: `[0; a]` (revolute) or `[a; 0]` (prismatic).
    #[inline(always)]
    pub fn subspace(&self) -> Motion {
        match self.kind {
            JointKind::Revolute => Motion::new(Vector3::zeros(), self.axis),
            JointKind::Prismatic => Motion::new(self.axis, Vector3::zeros()),
        }
    }

    /// `S` expressed in the frame `x` maps the joint frame into (e.g. world): `[p × R a; R a]` (revolute)
    /// or `[R a; 0]` (prismatic); for an aligned axis `R a` is a column of `R`.
    ///
    /// Real-time: allocation-free.
    #[inline(always)]
    pub fn subspace_in(&self, x: &Se3) -> Motion {
        let ra = match self.alignment {
            AxisAlignment::Aligned(k, true) => x.rotation.column(k).into_owned(),
            AxisAlignment::Aligned(k, false) => -x.rotation.column(k),
            AxisAlignment::General => x.rotation * self.axis,
        };
        match self.kind {
            JointKind::Revolute => Motion::new(x.translation.cross(&ra), ra),
            JointKind::Prismatic => Motion::new(ra, Vector3::zeros()),
        }
    }

    /// `S q̇` for a joint rate `qd`.
    #[inline(always)]
    pub fn motion(&self, qd: f64) -> Motion {
        match self.kind {
            JointKind::Revolute => Motion::new(Vector3::zeros(), self.axis * qd),
            JointKind::Prismatic => Motion::new(self.axis * qd, Vector3::zeros()),
        }
    }

    /// `Sᵀ f`: the joint's component of a spatial force.
    #[inline(always)]
    pub fn project(&self, f: &crate::spatial::Force) -> f64 {
        match self.kind {
            JointKind::Revolute => self.axis.dot(&f.ang),
            JointKind::Prismatic => self.axis.dot(&f.lin),
        }
    }
}

/// A named frame rigidly attached to a body (every URDF link and joint becomes one).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Frame {
    /// Link or joint name.
    pub(crate) name: String,
    /// Body it is attached to: `Some(i)` for body `i`, `None` for the base.
    pub(crate) parent: Option<usize>,
    /// Placement in the parent body's frame (or the base frame).
    pub(crate) placement: Se3,
}

impl Frame {
    /// Link or joint name.
    #[inline(always)]
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Body it is attached to: `Some(i)` for body `i`, `None` for the base.
    #[inline(always)]
    pub fn parent(&self) -> Option<usize> {
        self.parent
    }

    /// Placement in the parent body's frame (or the base frame).
    #[inline(always)]
    pub fn placement(&self) -> &Se3 {
        &self.placement
    }
}

/// The immutable model of a serial arm. Build it with [`Model::from_urdf_str`](crate::urdf) or
/// [`ModelBuilder`]; compute with a [`Workspace`](crate::Workspace).
///
/// Its fields, and those of [`Joint`] and [`Frame`], are private: read them with the accessors
/// ([`joints`](Model::joints), [`joint`](Model::joint), [`gravity`](Model::gravity), [`Joint::drive`], ...).
/// A built model never changes, so what was derived and checked while building (each axis's alignment, the
/// positive-definite `M(q) + diag(armature)`) stays true. A variant is a new model: [`Model::edit`] (drive,
/// friction, limits, gravity; checked again), [`Model::with_payload`], [`Model::without_armature`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Model {
    /// Robot name from the URDF.
    pub(crate) name: String,
    /// Base link (world frame).
    pub(crate) base_link: String,
    /// Tip link (end of the chain).
    pub(crate) tip_link: String,
    /// Movable joints, base to tip.
    pub(crate) joints: Vec<Joint>,
    /// Spatial inertia of each body in its joint frame.
    pub(crate) bodies: Vec<Inertia>,
    /// Names of the URDF links merged into each body.
    pub(crate) body_links: Vec<Vec<String>>,
    /// Named frames.
    pub(crate) frames: Vec<Frame>,
    /// Gravity in the base frame (m/s²).
    pub(crate) gravity: Vector3<f64>,
    /// Joints locked at load time, with their values.
    pub(crate) locked: Vec<(String, f64)>,
}

impl Model {
    /// Robot name from the URDF.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Base link (world frame).
    pub fn base_link(&self) -> &str {
        &self.base_link
    }

    /// Tip link (end of the chain).
    pub fn tip_link(&self) -> &str {
        &self.tip_link
    }

    /// Movable joints, base to tip.
    #[inline(always)]
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// Joint `i` (panics when `i >= nv()`, as slice indexing does).
    #[inline(always)]
    pub fn joint(&self, i: usize) -> &Joint {
        &self.joints[i]
    }

    /// Spatial inertia of each body in its joint frame.
    #[inline(always)]
    pub fn bodies(&self) -> &[Inertia] {
        &self.bodies
    }

    /// Names of the URDF links merged into each body.
    pub fn body_links(&self) -> &[Vec<String>] {
        &self.body_links
    }

    /// Named frames.
    #[inline(always)]
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }

    /// Gravity in the base frame (m/s²).
    #[inline(always)]
    pub fn gravity(&self) -> &Vector3<f64> {
        &self.gravity
    }

    /// Joints locked at load time, with their values.
    pub fn locked(&self) -> &[(String, f64)] {
        &self.locked
    }

    /// Number of degrees of freedom `n`.
    #[inline(always)]
    pub fn nv(&self) -> usize {
        self.joints.len()
    }

    /// Joint names in order.
    pub fn joint_names(&self) -> Vec<String> {
        self.joints.iter().map(|j| j.name.clone()).collect()
    }

    /// Index of a joint by name.
    pub fn joint_index(&self, name: &str) -> Result<usize> {
        self.joints
            .iter()
            .position(|j| j.name == name)
            .ok_or_else(|| Error::UnknownJoint { joint: name.to_string(), hint: String::new() })
    }

    /// Index of a frame by name.
    pub fn frame_index(&self, name: &str) -> Result<usize> {
        self.frames.iter().position(|f| f.name == name).ok_or_else(|| Error::UnknownFrame { frame: name.to_string() })
    }

    /// Index of the tip link's frame.
    pub fn tip_frame(&self) -> usize {
        self.frames.iter().position(|f| f.name == self.tip_link).unwrap_or(self.frames.len().saturating_sub(1))
    }

    /// Lower position limits.
    pub fn lower_limits(&self) -> Vec<f64> {
        self.joints.iter().map(|j| j.limits.lower).collect()
    }

    /// Upper position limits.
    pub fn upper_limits(&self) -> Vec<f64> {
        self.joints.iter().map(|j| j.limits.upper).collect()
    }

    /// Total mass of the moving bodies (kg).
    pub fn total_mass(&self) -> f64 {
        self.bodies.iter().map(|b| b.mass).sum()
    }

    /// A copy of the model with an extra rigid payload attached to the last body (mass kg, centre of mass
    /// and inertia about it in the tip body's frame).
    pub fn with_payload(&self, payload: &Inertia) -> Model {
        let mut m = self.clone();
        if let Some(last) = m.bodies.last_mut() {
            *last += *payload;
        }
        m
    }

    /// A copy with every joint's armature set to 0 (allocates): the rigid-body part of the model, for
    /// reporting rigid-body quantities (`rmc dynamics`). Not checked: where the armature is what made
    /// `M(q) + diag(armature)` positive definite, the copy's `M(q)` is singular, and an elastic joint loses
    /// its rotor mass; use it with the rigid-body algorithms only, not in a plant or a controller.
    pub fn without_armature(&self) -> Model {
        let mut m = self.clone();
        for j in &mut m.joints {
            j.drive.armature = 0.0;
        }
        m
    }
}

/// Builds a [`Model`] in code (tests, synthetic arms). Each `joint` call appends a joint and its body.
#[derive(Clone, Debug)]
pub struct ModelBuilder {
    model: Model,
}

impl ModelBuilder {
    /// An empty chain with gravity `[0, 0, −9.81]`.
    pub fn new(name: &str) -> Self {
        Self {
            model: Model {
                name: name.to_string(),
                base_link: "base".to_string(),
                tip_link: "base".to_string(),
                joints: Vec::new(),
                bodies: Vec::new(),
                body_links: Vec::new(),
                frames: vec![Frame { name: "base".to_string(), parent: None, placement: Se3::identity() }],
                gravity: Vector3::new(0.0, 0.0, -9.81),
                locked: Vec::new(),
            },
        }
    }

    /// Sets gravity (m/s², base frame).
    pub fn gravity(mut self, g: Vector3<f64>) -> Self {
        self.model.gravity = g;
        self
    }

    /// Appends a joint with its body (inertia in the joint frame).
    pub fn joint(
        mut self,
        name: &str,
        kind: JointKind,
        axis: Vector3<f64>,
        placement: Se3,
        body: Inertia,
    ) -> Result<Self> {
        let norm = axis.norm();
        if !(norm > 1e-12) || !norm.is_finite() {
            return Err(Error::ZeroAxis { joint: name.to_string() });
        }
        let axis = axis / norm;
        let link = format!("{name}_link");
        let i = self.model.joints.len();
        self.model.joints.push(Joint {
            name: name.to_string(),
            kind,
            axis,
            alignment: alignment_of(&axis),
            placement,
            limits: JointLimits {
                lower: -std::f64::consts::PI,
                upper: std::f64::consts::PI,
                velocity: 10.0,
                effort: 1000.0,
            },
            continuous: false,
            urdf_damping: 0.0,
            urdf_friction: 0.0,
            drive: Drive::default(),
            friction: Friction::default(),
        });
        self.model.bodies.push(body);
        self.model.body_links.push(vec![link.clone()]);
        self.model.frames.push(Frame { name: link.clone(), parent: Some(i), placement: Se3::identity() });
        self.model.tip_link = link;
        Ok(self)
    }

    /// Sets the limits of the last joint.
    pub fn limits(mut self, limits: JointLimits) -> Self {
        if let Some(j) = self.model.joints.last_mut() {
            j.limits = limits;
        }
        self
    }

    /// Sets the friction model of the last joint.
    pub fn friction(mut self, friction: Friction) -> Self {
        if let Some(j) = self.model.joints.last_mut() {
            j.friction = friction;
        }
        self
    }

    /// Sets the drive data of the last joint.
    pub fn drive(mut self, drive: Drive) -> Self {
        if let Some(j) = self.model.joints.last_mut() {
            j.drive = drive;
        }
        self
    }

    /// Adds a frame on the last body (or the base if there is none).
    pub fn frame(mut self, name: &str, placement: Se3) -> Self {
        let parent = self.model.joints.len().checked_sub(1);
        self.model.frames.push(Frame { name: name.to_string(), parent, placement });
        self
    }

    /// The finished model.
    pub fn build(self) -> Result<Model> {
        if self.model.joints.is_empty() {
            return Err(Error::NoMovableJoint { base: self.model.base_link });
        }
        Ok(self.model)
    }
}

/// `(sin x, cos x)`. On glibc one `sincos` call computes both (about half the cost of `sin` and `cos`
/// separately, which is what `f64::sin_cos` does); elsewhere the standard library.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        extern "C" {
            fn sincos(x: f64, s: *mut f64, c: *mut f64);
        }
        let (mut s, mut c) = (0.0f64, 0.0f64);
        // SAFETY: glibc's sincos writes one f64 through each valid, exclusive pointer and has no other effect.
        unsafe { sincos(x, &mut s, &mut c) };
        (s, c)
    }
    #[cfg(not(all(target_os = "linux", target_env = "gnu")))]
    {
        x.sin_cos()
    }
}

/// Classifies a unit axis as aligned with a coordinate axis (exactly) or general.
pub fn alignment_of(axis: &Vector3<f64>) -> AxisAlignment {
    for k in 0..3 {
        let others_zero = (0..3).filter(|&m| m != k).all(|m| axis[m] == 0.0);
        if others_zero && axis[k].abs() == 1.0 {
            return AxisAlignment::Aligned(k, axis[k] > 0.0);
        }
    }
    AxisAlignment::General
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn aligned_rotation_equals_general_rodrigues() {
        for (k, sign) in [(0, 1.0), (1, -1.0), (2, 1.0), (2, -1.0)] {
            let mut axis = Vector3::zeros();
            axis[k] = sign;
            let placement = Se3::from_xyz_rpy([0.1, 0.2, 0.3], [0.3, -0.4, 0.5]);
            let mut j = Joint {
                name: "j".into(),
                kind: JointKind::Revolute,
                axis,
                alignment: alignment_of(&axis),
                placement,
                limits: JointLimits { lower: -1.0, upper: 1.0, velocity: 1.0, effort: 1.0 },
                continuous: false,
                urdf_damping: 0.0,
                urdf_friction: 0.0,
                drive: Drive::default(),
                friction: Friction::default(),
            };
            assert!(matches!(j.alignment, AxisAlignment::Aligned(..)));
            let fast = j.local_placement(0.7);
            j.alignment = AxisAlignment::General;
            let general = j.local_placement(0.7);
            assert_relative_eq!(fast.rotation, general.rotation, epsilon = 1e-14);
        }
    }

    #[test]
    fn sin_cos_matches_std() {
        for i in -1000..1000 {
            let x = i as f64 * 0.0123;
            let (s, c) = sin_cos(x);
            assert!((s - x.sin()).abs() <= 1e-15 && (c - x.cos()).abs() <= 1e-15);
        }
    }
}
