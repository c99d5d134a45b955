//! Task-space point-to-point: position by the quintic, orientation by slerp on the same time scaling.
//!
//! With `s(τ) = 10τ³ − 15τ⁴ + 6τ⁵`, `τ = t/T` (see [`quintic_scaling`](super::quintic_scaling)):
//!
//! ```text
//! x(t) = x₀ + (x₁ − x₀) s,            ẋ = (x₁ − x₀) ṡ,   ẍ = (x₁ − x₀) s̈
//! R(t) = R₀ exp(s φ̂),                 ω = (R₀ φ) ṡ,      ω̇ = (R₀ φ) s̈
//! ```
//!
//! where `φ = θ u` is the rotation vector of `R₀⁻¹ R₁` (shortest way, `θ ∈ [0, π]`), so that
//! `R(t) = exp(s (R₀φ)^) R₀` rotates about the fixed world axis `R₀ u`: `ω = u_world θ ṡ` in the world
//! frame and `ω̇` is its plain derivative (Lynch & Park, *Modern Robotics*, 2017, §9.2.1, decoupled
//! rotation and translation; Shoemake, "Animating rotation with quaternion curves", SIGGRAPH 1985). For
//! `τ ≥ 1/2` the pose is computed from the goal (`R = R₁ exp(−(1 − s) φ̂)`), so both ends are exact.

use super::{blend, check_positive, quintic};
use crate::error::{Error, Result};
use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// One task-space sample (world frame; m, rad, s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskSample {
    /// Position (m).
    pub x: Vector3<f64>,
    /// Linear velocity (m/s).
    pub xd: Vector3<f64>,
    /// Linear acceleration (m/s²).
    pub xdd: Vector3<f64>,
    /// Orientation.
    pub rot: UnitQuaternion<f64>,
    /// Angular velocity in the world frame (rad/s).
    pub w: Vector3<f64>,
    /// Angular acceleration in the world frame (rad/s²).
    pub wd: Vector3<f64>,
}

/// Rest-to-rest task-space motion between two poses (see the module doc).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "TaskSpec", into = "TaskSpec")]
pub struct TaskTrajectory {
    start: Isometry3<f64>,
    goal: Isometry3<f64>,
    duration: f64,
    /// Rotation vector `φ` of `R₀⁻¹ R₁` (in the start frame).
    phi: Vector3<f64>,
    /// `R₀ φ` (world frame).
    phi_world: Vector3<f64>,
}

#[derive(Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct TaskSpec {
    start: Isometry3<f64>,
    goal: Isometry3<f64>,
    duration: f64,
}

impl TryFrom<TaskSpec> for TaskTrajectory {
    type Error = Error;
    fn try_from(s: TaskSpec) -> Result<Self> {
        TaskTrajectory::quintic(&s.start, &s.goal, s.duration)
    }
}

impl From<TaskTrajectory> for TaskSpec {
    fn from(x: TaskTrajectory) -> Self {
        TaskSpec { start: x.start, goal: x.goal, duration: x.duration }
    }
}

impl TaskTrajectory {
    /// From pose `start` to pose `goal` (world frame, finite) in `duration > 0` (s).
    pub fn quintic(start: &Isometry3<f64>, goal: &Isometry3<f64>, duration: f64) -> Result<Self> {
        for (what, pose) in [("start", start), ("goal", goal)] {
            let entries = pose.translation.vector.iter().chain(pose.rotation.coords.iter());
            if let Some((index, &value)) = entries.enumerate().find(|(_, v)| !v.is_finite()) {
                return Err(Error::NotFinite { what, index, value });
            }
        }
        check_positive("duration", duration)?;
        let phi = (start.rotation.inverse() * goal.rotation).scaled_axis();
        Ok(Self { start: *start, goal: *goal, duration, phi, phi_world: start.rotation * phi })
    }

    /// Holds `pose` for `duration > 0` (s).
    pub fn hold(pose: &Isometry3<f64>, duration: f64) -> Result<Self> {
        Self::quintic(pose, pose, duration)
    }

    /// Duration `T` (s).
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// Start pose.
    pub fn start(&self) -> &Isometry3<f64> {
        &self.start
    }

    /// Goal pose.
    pub fn goal(&self) -> &Isometry3<f64> {
        &self.goal
    }

    /// The sample at `t`, clamped to `[0, T]` (outside: the end pose at rest; NaN counts as before 0).
    ///
    /// Real-time: allocation-free.
    pub fn sample(&self, t: f64) -> TaskSample {
        let inside = t >= 0.0 && t <= self.duration;
        let t = if t > self.duration {
            self.duration
        } else if inside {
            t
        } else {
            0.0
        };
        let tau = t / self.duration;
        let [s, ds, dds] = quintic::quintic_scaling(tau);
        let (ds, dds) = if inside { (ds / self.duration, dds / (self.duration * self.duration)) } else { (0.0, 0.0) };
        let (p0, p1) = (&self.start.translation.vector, &self.goal.translation.vector);
        let x = Vector3::from_fn(|i, _| blend(p0[i], p1[i], tau, quintic::s));
        let rot = if tau <= 0.5 {
            self.start.rotation * UnitQuaternion::from_scaled_axis(self.phi * s)
        } else {
            self.goal.rotation * UnitQuaternion::from_scaled_axis(self.phi * -quintic::s(1.0 - tau))
        };
        let dx = p1 - p0;
        TaskSample { x, xd: dx * ds, xdd: dx * dds, rot, w: self.phi_world * ds, wd: self.phi_world * dds }
    }
}
