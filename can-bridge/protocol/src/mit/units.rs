//! Joint-side SI values ↔ MIT motor units.
//!
//! MIT-mode motors report output-shaft values of their own (built-in) gear; `gear_ratio` `N`
//! is any further reduction between that shaft and the joint (1 if none), direction `d = ±1`,
//! and `offset_counts` `o` is the motor position at joint zero in steps of the 16-bit position
//! field (`Δp = (p_max − p_min) / 65535` rad each):
//!
//! ```text
//! p_motor  = d · N · q + o · Δp        q  = d · (p_motor − o · Δp) / N
//! v_motor  = d · N · q̇                 q̇  = d · v_motor / N
//! τ_motor  = d · τ / N                 τ  = d · N · τ_motor          (τ clamped to ±τ_max first)
//! kp_motor = kp / N²                   kd_motor = kd / N²            (stiffness seen through a gear)
//! ```
//!
//! Real-time: allocation-free.

use super::{MitCommand, MitRanges, MitReply, P_BITS};
use crate::direction::Direction;
use crate::error::CodecError;
use crate::frame::finite;

/// Scaling of one MIT joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MitScaling {
    /// Gear ratio N between the motor's output and the joint (> 0).
    pub gear_ratio: f64,
    /// Sign between motor and joint motion.
    pub direction: Direction,
    /// Motor position at joint zero, steps of the 16-bit position field.
    pub offset_counts: i32,
    /// Joint torque limit, N·m (> 0).
    pub max_torque_nm: f64,
    /// The motor's field ranges.
    pub ranges: MitRanges,
}

/// Joint-side feedback decoded from a reply.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MitFeedback {
    /// Joint position q, rad.
    pub q: f64,
    /// Joint velocity q̇, rad/s.
    pub qd: f64,
    /// Joint torque τ, N·m.
    pub tau: f64,
}

impl MitScaling {
    fn sign(&self) -> f64 {
        self.direction.sign()
    }

    /// Motor position offset, rad.
    #[must_use]
    pub fn offset_rad(&self) -> f64 {
        f64::from(self.offset_counts) * self.ranges.p.step(P_BITS)
    }

    /// The motor command for joint set-points: position `q` (rad), velocity `qd` (rad/s),
    /// stiffness `kp` (N·m/rad), damping `kd` (N·m·s/rad), feed-forward torque `tau` (N·m,
    /// clamped to ±`max_torque_nm`). The codec clamps further to the motor's ranges.
    pub fn command(&self, q: f64, qd: f64, kp: f64, kd: f64, tau: f64) -> Result<MitCommand, CodecError> {
        let n = self.gear_ratio;
        let tau = finite("joint torque", tau)?.clamp(-self.max_torque_nm, self.max_torque_nm);
        Ok(MitCommand {
            position: self.sign() * n * finite("joint position", q)? + self.offset_rad(),
            velocity: self.sign() * n * finite("joint velocity", qd)?,
            kp: finite("joint kp", kp)? / (n * n),
            kd: finite("joint kd", kd)? / (n * n),
            torque: self.sign() * tau / n,
        })
    }

    /// A pure torque command (Kp = Kd = 0, p = v = 0): the usual mode of a torque bridge.
    pub fn torque_command(&self, tau: f64) -> Result<MitCommand, CodecError> {
        let mut c = self.command(0.0, 0.0, 0.0, 0.0, tau)?;
        c.position = 0.0;
        Ok(c)
    }

    /// Joint values of a reply.
    #[must_use]
    pub fn feedback(&self, reply: &MitReply) -> MitFeedback {
        let n = self.gear_ratio;
        MitFeedback {
            q: self.sign() * (reply.position - self.offset_rad()) / n,
            qd: self.sign() * reply.velocity / n,
            tau: self.sign() * n * reply.torque,
        }
    }

    /// Motor reply values for joint values (simulator side; the codec clamps to the ranges).
    pub fn reply(&self, motor_id: u8, q: f64, qd: f64, tau: f64) -> Result<MitReply, CodecError> {
        let n = self.gear_ratio;
        Ok(MitReply {
            motor_id,
            position: self.sign() * n * finite("joint position", q)? + self.offset_rad(),
            velocity: self.sign() * n * finite("joint velocity", qd)?,
            torque: self.sign() * finite("joint torque", tau)? / n,
            temperature: None,
            error: None,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn joint_motor_round_trip() {
        let s = MitScaling {
            gear_ratio: 2.0,
            direction: Direction::Negative,
            offset_counts: 100,
            max_torque_nm: 20.0,
            ranges: MitRanges::AK80_9,
        };
        let c = s.command(0.5, 1.0, 40.0, 2.0, 30.0).unwrap();
        assert!((c.position - (-1.0 + 100.0 * 25.0 / 65535.0)).abs() < 1e-12);
        assert_eq!(c.velocity, -2.0);
        assert_eq!((c.kp, c.kd), (10.0, 0.5));
        assert_eq!(c.torque, -10.0); // clamped to 20 N·m at the joint, / N, negated
        let r = s.reply(1, 0.5, 1.0, 8.0).unwrap();
        let fb = s.feedback(&r);
        assert!((fb.q - 0.5).abs() < 1e-12 && (fb.qd - 1.0).abs() < 1e-12 && (fb.tau - 8.0).abs() < 1e-12);
    }
}
