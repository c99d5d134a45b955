//! The bridge's safety layer, independent of the controller (whose own `[common]` limits act
//! before it): per joint `i`, on the measured `q_i`, `q̇_i` and the controller's `τ_i`,
//!
//! * `|q̇_i| > min(URDF velocity, [safety] max_velocity)` → stop ([`StopCause::VelocityLimit`]);
//! * `q_i` outside the URDF limits → stop ([`StopCause::PositionLimit`]);
//! * a non-finite `τ_i` → stop, the hold torque sent instead ([`StopCause::Controller`]);
//! * soft stops `soft_limit_margin` inside the URDF limits: beyond one and moving further out,
//!   the damping `−d q̇_i` is added (`d` = `stop_damping`), so the joint is braked before the
//!   hard limit without being pushed when it rests there;
//! * `τ_i` clamped to `±min(URDF effort, max_torque_nm)`.
//!
//! Real-time: allocation-free.

use crate::master::Master;
use crate::report::StopCause;

impl Master {
    /// Writes `tau_cmd` from the controller's output in the record; the first violation found
    /// stops.
    pub(crate) fn apply_limits(&mut self) -> Result<(), StopCause> {
        let d = self.opts.stop_damping;
        for i in 0..self.n {
            let (q, qd) = (self.q[i], self.qd[i]);
            // written so that a NaN fails too
            let within_velocity = qd.abs() <= self.qd_max[i];
            if !within_velocity {
                return Err(StopCause::VelocityLimit { joint: i, qd });
            }
            let within_limits = q >= self.q_lo[i] && q <= self.q_hi[i];
            if !within_limits {
                return Err(StopCause::PositionLimit { joint: i, q });
            }
            let mut tau = self.record.tau_controller[i];
            if !tau.is_finite() {
                return Err(StopCause::Controller { joint: Some(i) });
            }
            if (q > self.soft_hi[i] && qd > 0.0) || (q < self.soft_lo[i] && qd < 0.0) {
                tau -= d * qd;
            }
            self.tau_cmd[i] = tau.clamp(-self.tau_max[i], self.tau_max[i]);
        }
        Ok(())
    }
}
