//! Conversions between joint-side SI values and CiA 402 drive units.
//!
//! With gear ratio `N` (motor turns per joint turn), direction `d = ±1`, rated motor torque
//! `T_r` (0x6076, mN·m), encoder resolution `c` (counts per **motor** radian — the drive's
//! encoder sits on the motor), velocity resolution `c_v` (0x606C counts/s per motor rad/s) and
//! position offset `o` (counts at joint zero):
//!
//! ```text
//! τ_motor = d · τ / N                      τ_‰   = round(τ_motor · 10⁶ / T_r)   (τ clamped to ±τ_max first)
//! q       = d · (counts − o) / (c · N)     counts = round(d · q · c · N) + o
//! q̇       = d · v / (c_v · N)              v      = round(d · q̇ · c_v · N)
//! ```
//!
//! (An ideal, lossless gear: τ_joint = N · τ_motor, q_motor = N · q_joint.) One quantisation
//! step is `N · T_r / 10⁶` N·m of joint torque, `1 / (c · N)` rad of joint position and
//! `1 / (c_v · N)` rad/s of joint velocity. All functions are pure. Real-time: allocation-free.

use crate::direction::Direction;
use crate::error::CodecError;
use crate::frame::finite;

/// Scaling of one CiA 402 joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cia402Scaling {
    /// Gear ratio N, motor revolutions per joint revolution (> 0).
    pub gear_ratio: f64,
    /// Sign between motor and joint motion.
    pub direction: Direction,
    /// Rated motor torque (0x6076), mN·m (> 0).
    pub rated_torque_mnm: u32,
    /// Encoder counts per motor radian (> 0).
    pub counts_per_rad: f64,
    /// 0x606C counts/s per motor rad/s (> 0).
    pub velocity_counts_per_rad_s: f64,
    /// Position counts at joint zero.
    pub offset_counts: i32,
    /// Joint torque limit, N·m (> 0); commands are clamped to ±this.
    pub max_torque_nm: f64,
}

fn to_i32(field: &'static str, x: f64) -> Result<i32, CodecError> {
    let r = x.round();
    if r >= f64::from(i32::MIN) && r <= f64::from(i32::MAX) {
        Ok(r as i32)
    } else {
        Err(CodecError::FieldOutOfRange {
            field,
            value: if r > 0.0 { i64::MAX } else { i64::MIN },
            min: i64::from(i32::MIN),
            max: i64::from(i32::MAX),
        })
    }
}

impl Cia402Scaling {
    fn sign(&self) -> f64 {
        self.direction.sign()
    }

    /// Joint torque of one per-mille step, N·m.
    #[must_use]
    pub fn torque_step_nm(&self) -> f64 {
        self.gear_ratio * f64::from(self.rated_torque_mnm) * 1e-6
    }

    /// Joint position of one count, rad.
    #[must_use]
    pub fn position_step_rad(&self) -> f64 {
        1.0 / (self.counts_per_rad * self.gear_ratio)
    }

    /// Joint velocity of one count/s, rad/s.
    #[must_use]
    pub fn velocity_step_rad_s(&self) -> f64 {
        1.0 / (self.velocity_counts_per_rad_s * self.gear_ratio)
    }

    /// Joint torque `tau` (N·m) → target torque (‰ of rated motor torque), clamped to
    /// ±`max_torque_nm` and to the i16 range. NaN/∞ is an error.
    pub fn torque_to_permille(&self, tau: f64) -> Result<i16, CodecError> {
        let tau = finite("joint torque", tau)?.clamp(-self.max_torque_nm, self.max_torque_nm);
        let pm = (self.sign() * tau / self.torque_step_nm()).round();
        Ok(pm.clamp(f64::from(i16::MIN), f64::from(i16::MAX)) as i16)
    }

    /// Torque (‰ of rated motor torque) → joint torque, N·m.
    #[must_use]
    pub fn permille_to_torque(&self, permille: i16) -> f64 {
        self.sign() * f64::from(permille) * self.torque_step_nm()
    }

    /// Encoder counts → joint position, rad.
    #[must_use]
    pub fn counts_to_rad(&self, counts: i32) -> f64 {
        let rel = i64::from(counts) - i64::from(self.offset_counts);
        self.sign() * rel as f64 * self.position_step_rad()
    }

    /// Joint position (rad) → encoder counts; an error when outside the i32 range.
    pub fn rad_to_counts(&self, q: f64) -> Result<i32, CodecError> {
        let q = finite("joint position", q)?;
        let rel = (self.sign() * q / self.position_step_rad()).round();
        to_i32("position counts", rel + f64::from(self.offset_counts))
    }

    /// Velocity (counts/s) → joint velocity, rad/s.
    #[must_use]
    pub fn velocity_counts_to_rad_s(&self, v: i32) -> f64 {
        self.sign() * f64::from(v) * self.velocity_step_rad_s()
    }

    /// Joint velocity (rad/s) → counts/s; an error when outside the i32 range.
    pub fn rad_s_to_velocity_counts(&self, qd: f64) -> Result<i32, CodecError> {
        let qd = finite("joint velocity", qd)?;
        to_i32("velocity counts", self.sign() * qd / self.velocity_step_rad_s())
    }

    /// Joint torque limit as 0x6072 max torque (‰ of rated motor torque, rounded up so the
    /// drive never clips below `max_torque_nm`, saturated at u16::MAX).
    #[must_use]
    pub fn max_torque_permille(&self) -> u16 {
        let x = self.max_torque_nm / self.torque_step_nm();
        let r = x.round();
        // An exact multiple (up to rounding noise) is not rounded up.
        let pm = if (x - r).abs() <= 1e-9 * r.abs().max(1.0) { r } else { x.ceil() };
        pm.clamp(0.0, f64::from(u16::MAX)) as u16
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(direction: Direction) -> Cia402Scaling {
        Cia402Scaling {
            gear_ratio: 100.0,
            direction,
            rated_torque_mnm: 1000,
            counts_per_rad: 131072.0 / std::f64::consts::TAU,
            velocity_counts_per_rad_s: 131072.0 / std::f64::consts::TAU,
            offset_counts: 1000,
            max_torque_nm: 87.0,
        }
    }

    #[test]
    fn torque_scaling_and_clamp() {
        let p = s(Direction::Positive);
        // 10 N·m at the joint → 0.1 N·m at the motor → 100 ‰ of 1 N·m.
        assert_eq!(p.torque_to_permille(10.0).unwrap(), 100);
        assert_eq!(p.torque_to_permille(1000.0).unwrap(), 870);
        assert_eq!(s(Direction::Negative).torque_to_permille(10.0).unwrap(), -100);
        assert!((p.permille_to_torque(-870) + 87.0).abs() < 1e-12);
        assert!(p.torque_to_permille(f64::NAN).is_err());
        assert_eq!(p.max_torque_permille(), 870);
    }

    #[test]
    fn position_scaling() {
        let p = s(Direction::Negative);
        assert_eq!(p.rad_to_counts(0.0).unwrap(), 1000);
        // one joint revolution = 100 motor revolutions = 100·2^17 counts
        assert_eq!(p.rad_to_counts(std::f64::consts::TAU).unwrap(), 1000 - 100 * 131072);
        assert!((p.counts_to_rad(1000 - 100 * 131072) - std::f64::consts::TAU).abs() < 1e-9);
        assert!(p.rad_to_counts(1e9).is_err());
        assert_eq!(p.rad_s_to_velocity_counts(0.0).unwrap(), 0);
    }
}
