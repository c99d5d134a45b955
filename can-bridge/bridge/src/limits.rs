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

#[cfg(test)]
mod tests {
    use crate::{Master, MasterOptions, Reference};
    use rmc_core::control::{setup::ControllerSetup, LawKind};
    use rmc_core::{LoadOptions, Model};
    use std::f64::consts::PI;

    fn master() -> Master {
        let model = Model::from_urdf_str(rmc_core::robots::PLANAR2_URDF, &LoadOptions::default()).unwrap();
        let cfg = rmc_can::BridgeConfig::from_toml_str(rmc_can_fixtures::PLANAR_CIA).unwrap();
        let c = ControllerSetup::new(LawKind::PdGravity, 1000.0).build(&model, None).unwrap();
        Master::new(&cfg, &model, c, Reference::Hold, MasterOptions::default()).unwrap()
    }

    fn limited(m: &mut Master, q: [f64; 2], qd: [f64; 2], tau: [f64; 2]) -> Result<[f64; 2], crate::StopCause> {
        m.q.copy_from_slice(&q);
        m.qd.copy_from_slice(&qd);
        m.record.tau_controller.copy_from_slice(&tau);
        m.apply_limits().map(|()| [m.tau_cmd[0], m.tau_cmd[1]])
    }

    #[test]
    fn soft_stops_damp_outward_motion_only() {
        let mut m = master();
        let soft = PI - 0.05 + 0.01; // beyond joint 1's soft limit, inside the URDF limit
                                     // inside the band: untouched
        assert_eq!(limited(&mut m, [0.0, 0.0], [1.0, -1.0], [3.0, -2.0]).unwrap(), [3.0, -2.0]);
        // beyond, moving out: −d q̇ (d = 2)
        assert_eq!(limited(&mut m, [soft, 0.0], [0.5, 0.0], [3.0, 0.0]).unwrap(), [2.0, 0.0]);
        assert_eq!(limited(&mut m, [-soft, 0.0], [-0.5, 0.0], [3.0, 0.0]).unwrap(), [4.0, 0.0]);
        // beyond, moving back in or at rest: untouched (a joint resting there is not pushed)
        assert_eq!(limited(&mut m, [soft, 0.0], [-0.5, 0.0], [3.0, 0.0]).unwrap(), [3.0, 0.0]);
        assert_eq!(limited(&mut m, [soft, 0.0], [0.0, 0.0], [3.0, 0.0]).unwrap(), [3.0, 0.0]);
    }

    #[test]
    fn torque_clamp_and_stops() {
        let mut m = master();
        // min(URDF effort 100 / 50, max_torque_nm 100 / 50)
        assert_eq!(limited(&mut m, [0.0; 2], [0.0; 2], [500.0, -500.0]).unwrap(), [100.0, -50.0]);
        assert!(matches!(
            limited(&mut m, [0.0; 2], [0.0, 2.5], [0.0; 2]),
            Err(crate::StopCause::VelocityLimit { joint: 1, .. })
        ));
        assert!(matches!(
            limited(&mut m, [PI + 0.01, 0.0], [0.0; 2], [0.0; 2]),
            Err(crate::StopCause::PositionLimit { joint: 0, .. })
        ));
        assert!(matches!(
            limited(&mut m, [0.0; 2], [0.0; 2], [f64::NAN, 0.0]),
            Err(crate::StopCause::Controller { joint: Some(0) })
        ));
        assert!(matches!(
            limited(&mut m, [0.0; 2], [f64::NAN, 0.0], [0.0; 2]),
            Err(crate::StopCause::VelocityLimit { joint: 0, .. })
        ));
    }
}
