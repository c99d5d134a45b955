//! What the master is told beyond the configuration: the reference to follow ([`Reference`]),
//! how MIT motors are commanded ([`MitCommandMode`]) and the start-up / stop timing
//! ([`MasterOptions`]).

use rmc_core::trajectory::JointTrajectory;

use crate::error::BridgeError;

/// The reference the arm follows once enabled; every one starts from the position measured at
/// enable (`q_e`), so the arm does not jump.
#[derive(Debug, Clone, PartialEq)]
pub enum Reference {
    /// Hold `q_e` (the default: safe for a real arm).
    Hold,
    /// Rest-to-rest quintic from `q_e` to `clamp(q_e + 0.5 rad, band)` in 2 s, then hold; the band
    /// is `rmc sim`'s ([`rmc_core::trajectory::DefaultRun`]: 5 % of each range kept free).
    Quintic,
    /// `rmc sim`'s sine run with `q_start = q_e`.
    Sine,
    /// `rmc sim`'s excitation run with `q_start = q_e`.
    Excite,
    /// A given trajectory (e.g. a CSV file), refused at enable when its first point is farther
    /// than `tolerance` (rad or m) from `q_e` in any joint.
    Trajectory {
        /// The trajectory (model joint order).
        trajectory: JointTrajectory,
        /// Largest allowed `|q(0) − q_e|` per joint, rad (m).
        tolerance: f64,
    },
}

/// How MIT motors are commanded in the control cycle.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum MitCommandMode {
    /// Pure torque: `kp = kd = 0`, `τ_ff` = the controller's torque (the default).
    #[default]
    Torque,
    /// The motor closes a joint PD at its own rate: `p = q_d`, `v = q̇_d`, `kp`, `kd` as given
    /// (joint side, per model joint; MIT joints only read theirs) and
    /// `τ_ff = τ − kp (q_d − q) − kd (q̇_d − q̇)`, so that at the sample instant the motor produces
    /// the controller's torque `τ` and between samples its own PD acts.
    Impedance {
        /// Joint-side stiffness per model joint, N·m/rad.
        kp: Vec<f64>,
        /// Joint-side damping per model joint, N·m·s/rad.
        kd: Vec<f64>,
    },
}

/// Start-up, enable and stop settings.
#[derive(Debug, Clone, PartialEq)]
pub struct MasterOptions {
    /// How long to wait for every boot-up after NMT reset communication, ms. Default 2000.
    pub boot_timeout_ms: u32,
    /// How long one SDO transfer may take, ms. Default 100.
    pub sdo_timeout_ms: u32,
    /// How many cycles one enable step (fault reset, 0x06, 0x07, 0x0F, first feedback) may take.
    /// Default 200.
    pub enable_timeout_cycles: u32,
    /// How long after SYNC the cycle waits for feedback before computing with what it has, as a
    /// fraction of the period (0 < w < 1). Default 0.5.
    pub feedback_window: f64,
    /// How the MIT motors are commanded. Default pure torque.
    pub mit_mode: MitCommandMode,
    /// Joint-side damping of the MIT enable command and of every stop command
    /// (`kp = 0, kd = d, τ = ĝ(q)`), and of the hold stop of CiA 402 drives (`τ = ĝ(q) − d q̇`),
    /// N·m·s/rad (> 0). Default 2.
    pub stop_damping: f64,
    /// How long a stop waits for the drives to confirm (statusword out of operation enabled)
    /// before sending NMT pre-operational anyway, ms. Default 500.
    pub stop_timeout_ms: u32,
}

impl Default for MasterOptions {
    fn default() -> Self {
        Self {
            boot_timeout_ms: 2000,
            sdo_timeout_ms: 100,
            enable_timeout_cycles: 200,
            feedback_window: 0.5,
            mit_mode: MitCommandMode::Torque,
            stop_damping: 2.0,
            stop_timeout_ms: 500,
        }
    }
}

impl MasterOptions {
    /// Checks the ranges (for `n` model joints).
    pub fn check(&self, n: usize) -> Result<(), BridgeError> {
        let bad = |name, value: f64, reason| Err(BridgeError::Option { name, value, reason });
        if self.boot_timeout_ms == 0 {
            return bad("boot_timeout_ms", 0.0, "must be at least 1 ms");
        }
        if self.sdo_timeout_ms == 0 {
            return bad("sdo_timeout_ms", 0.0, "must be at least 1 ms");
        }
        if self.enable_timeout_cycles == 0 {
            return bad("enable_timeout_cycles", 0.0, "must be at least 1");
        }
        if !(self.feedback_window > 0.0 && self.feedback_window < 1.0) {
            return bad("feedback_window", self.feedback_window, "must be in (0, 1) periods");
        }
        if !(self.stop_damping.is_finite() && self.stop_damping > 0.0) {
            return bad("stop_damping", self.stop_damping, "must be finite and > 0 N·m·s/rad");
        }
        if let MitCommandMode::Impedance { kp, kd } = &self.mit_mode {
            if kp.len() != n || kd.len() != n {
                return bad("mit_mode", kp.len() as f64, "needs one kp and one kd per model joint");
            }
            if let Some(v) = kp.iter().chain(kd).find(|v| !(v.is_finite() && **v >= 0.0)) {
                return bad("mit_mode", *v, "kp and kd must be finite and >= 0");
            }
        }
        Ok(())
    }
}
