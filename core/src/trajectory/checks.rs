//! Checks a caller runs before starting a trajectory: inside the joint limits, starting near the
//! measured position.

use super::JointTrajectory;
use crate::error::{check_finite, check_len, Error, Result};
use crate::model::JointLimits;

/// Checks `lower_i ≤ q_i(t) ≤ upper_i` for every joint at `t = k·dt`, `k = 0, 1, ...`, and at `t = T`.
///
/// A sampling check: between samples a trajectory can exceed a limit by at most `max|q̇| · dt / 2`
/// (choose `dt` accordingly; the trajectory's own bounds, e.g. [`MultiSine::bounds`](super::MultiSine::bounds),
/// are exact). Velocity limits are not checked. Returns the first violation found, as
/// [`Error::TrajectoryOutsideLimits`]. Allocates (not for the control loop).
pub fn check_within_limits(trajectory: &JointTrajectory, limits: &[JointLimits], dt: f64) -> Result<()> {
    let n = trajectory.n();
    if limits.len() != n {
        return Err(Error::SizeMismatch { what: "limits", expected: n, actual: limits.len() });
    }
    super::check_positive("dt", dt)?;
    let duration = trajectory.duration();
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let steps = (duration / dt).ceil() as usize;
    for k in 0..=steps {
        // time as k·dt (never accumulated), the last sample exactly at T
        let t = (k as f64 * dt).min(duration);
        trajectory.sample_into(t, &mut q, &mut qd, &mut qdd);
        for (joint, (&q, l)) in q.iter().zip(limits).enumerate() {
            if !(q >= l.lower && q <= l.upper) {
                return Err(Error::TrajectoryOutsideLimits { joint, t, q, lower: l.lower, upper: l.upper });
            }
        }
    }
    Ok(())
}

/// Checks `|q_i(0) − measured_i| ≤ tolerance` for every joint (rad or m): a trajectory (typically one
/// read from a file) must start where the arm is. Returns the first joint too far as
/// [`Error::TrajectoryStartFar`].
pub fn check_start_near(trajectory: &JointTrajectory, measured: &[f64], tolerance: f64) -> Result<()> {
    let n = trajectory.n();
    check_len("measured", measured, n)?;
    check_finite("measured", measured)?;
    if tolerance.is_nan() || tolerance < 0.0 {
        return Err(Error::InvalidParameter {
            name: "tolerance".into(),
            value: tolerance,
            reason: "must be ≥ 0".into(),
        });
    }
    let start = trajectory.position(0.0);
    for (joint, (&start, &measured)) in start.iter().zip(measured).enumerate() {
        // both finite (the trajectory's by construction)
        if (start - measured).abs() > tolerance {
            return Err(Error::TrajectoryStartFar { joint, start, measured, tolerance });
        }
    }
    Ok(())
}
