//! Simulator settings that are not part of the bridge configuration.

use rmc_core::plant::Integrator;

use crate::error::Error;
use crate::fault::FaultSpec;
use crate::stop::CstStop;

/// Default time constant of the torque lag (the drive's closed current loop), s: 0.5 ms, a
/// current-loop bandwidth of about 1 / (2π · 0.5 ms) ≈ 320 Hz.
pub const DEFAULT_TORQUE_LAG_S: f64 = 0.5e-3;
/// Longest integration step chosen by default, s: the control period is cut into
/// `⌈period / 0.25 ms⌉` sub-steps (4 at 1 kHz), so that the brake and MIT impedance torques,
/// re-evaluated every sub-step, stay well inside the integrator's stability region.
pub const DEFAULT_MAX_STEP_S: f64 = 0.25e-3;
/// Default brake holding torque, as a multiple of the joint's `max_torque_nm`.
pub const DEFAULT_BRAKE_TORQUE_RATIO: f64 = 1.0;
/// Default delay between a CiA 402 drive commanding its brake released (on entering operation
/// enabled) and the brake letting go, ms.
pub const DEFAULT_BRAKE_RELEASE_MS: f64 = 50.0;
/// Default delay between a CiA 402 drive applying its brake and the brake holding, ms.
pub const DEFAULT_BRAKE_ENGAGE_MS: f64 = 30.0;

/// Settings of a [`DriveSim`](crate::DriveSim) beyond the bridge configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct SimOptions {
    /// Time constant `T` of the first-order lag between the torque a drive is commanded and
    /// the torque it produces, `T · dτ/dt = τ_cmd − τ`, s. 0 = no lag. Default
    /// [`DEFAULT_TORQUE_LAG_S`].
    pub torque_lag_s: f64,
    /// Integration sub-steps per control period (each one plant step with the torques
    /// re-evaluated); `None` = `⌈period / DEFAULT_MAX_STEP_S⌉`.
    pub substeps: Option<u32>,
    /// Brake holding torque of each joint as a multiple of its `max_torque_nm` (> 0). Default
    /// [`DEFAULT_BRAKE_TORQUE_RATIO`].
    pub brake_torque_ratio: f64,
    /// Brake release delay of the CiA 402 drives, ms (≥ 0; simulated time, whole periods:
    /// the brake lets go at the first cycle at or after it). Default [`DEFAULT_BRAKE_RELEASE_MS`].
    pub brake_release_ms: f64,
    /// Brake engage delay of the CiA 402 drives, ms (≥ 0). Default [`DEFAULT_BRAKE_ENGAGE_MS`].
    pub brake_engage_ms: f64,
    /// How the CiA 402 drives implement a ramp stop (quick stop, slow down, fault reaction).
    /// Default [`CstStop::VelocityRamp`].
    pub cst_stop: CstStop,
    /// MIT command timeout, control cycles without an impedance command after which a motor
    /// in motor mode zeroes its torque, for every motor; `None` = each motor's own: its joint's
    /// `command_timeout_ms` rounded up to whole periods (⌈command_timeout_ms / period⌉), or the
    /// configuration's `[safety] feedback_timeout_cycles` for a joint without one.
    pub mit_timeout_cycles: Option<u32>,
    /// Initial joint positions in model order, rad (m); `None` = 0 clamped into each joint's
    /// limits.
    pub q0: Option<Vec<f64>>,
    /// Integration scheme of the plant. Default RK4.
    pub integrator: Integrator,
    /// Faults to inject (the configuration file's `[[fault]]` tables, `--fault`). Default none.
    pub faults: Vec<FaultSpec>,
}

impl Default for SimOptions {
    fn default() -> Self {
        Self {
            torque_lag_s: DEFAULT_TORQUE_LAG_S,
            substeps: None,
            brake_torque_ratio: DEFAULT_BRAKE_TORQUE_RATIO,
            brake_release_ms: DEFAULT_BRAKE_RELEASE_MS,
            brake_engage_ms: DEFAULT_BRAKE_ENGAGE_MS,
            cst_stop: CstStop::VelocityRamp,
            mit_timeout_cycles: None,
            q0: None,
            integrator: Integrator::Rk4,
            faults: Vec::new(),
        }
    }
}

impl SimOptions {
    /// Checks the ranges.
    pub fn check(&self) -> Result<(), Error> {
        if !(self.torque_lag_s.is_finite() && self.torque_lag_s >= 0.0) {
            return Err(Error::InvalidOption {
                name: "torque-lag",
                value: self.torque_lag_s,
                reason: "must be finite and >= 0 s",
            });
        }
        if let Some(0) = self.substeps {
            return Err(Error::InvalidOption { name: "substeps", value: 0.0, reason: "must be at least 1" });
        }
        if !(self.brake_torque_ratio.is_finite() && self.brake_torque_ratio > 0.0) {
            return Err(Error::InvalidOption {
                name: "brake-torque-ratio",
                value: self.brake_torque_ratio,
                reason: "must be finite and > 0",
            });
        }
        for (name, v) in [("brake-release-ms", self.brake_release_ms), ("brake-engage-ms", self.brake_engage_ms)] {
            if !(v.is_finite() && (0.0..=60_000.0).contains(&v)) {
                return Err(Error::InvalidOption { name, value: v, reason: "must be in 0..=60000 ms" });
            }
        }
        if let Some(0) = self.mit_timeout_cycles {
            return Err(Error::InvalidOption { name: "mit-timeout-cycles", value: 0.0, reason: "must be at least 1" });
        }
        if let Some(q0) = &self.q0 {
            if let Some(bad) = q0.iter().find(|v| !v.is_finite()) {
                return Err(Error::InvalidOption { name: "q0", value: *bad, reason: "must be finite" });
            }
        }
        Ok(())
    }

    /// Sub-steps for a control period of `period_s` seconds.
    #[must_use]
    pub fn substeps_for(&self, period_s: f64) -> u32 {
        self.substeps.unwrap_or_else(|| {
            let m = (period_s / DEFAULT_MAX_STEP_S - 1e-9).ceil();
            m.clamp(1.0, 10_000.0) as u32
        })
    }
}
