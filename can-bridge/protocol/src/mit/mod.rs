//! MIT mode (Mini Cheetah / CubeMars AK / Damiao class): impedance commands
//! `τ = kp·(p − q) + kd·(v − q̇) + τ_ff` packed into one classic frame, and the motor's reply.
//!
//! Command, CAN id = motor id, DLC 8 (big-endian bit fields):
//!
//! ```text
//! b0..1 = p[15:0]   b2 = v[11:4]   b3 = v[3:0]<<4 | kp[11:8]   b4 = kp[7:0]
//! b5 = kd[11:4]     b6 = kd[3:0]<<4 | t[11:8]     b7 = t[7:0]
//! ```
//!
//! Reply, CAN id = master id, DLC 6–8:
//!
//! ```text
//! b0 = motor id   b1..2 = p[15:0]   b3 = v[11:4]   b4 = v[3:0]<<4 | t[11:8]   b5 = t[7:0]
//! [b6 = temperature]   [b7 = error code]      (model specific, optional)
//! ```
//!
//! These bit fields are declared once, in [`crate::layout::MIT_COMMAND`] and
//! [`crate::layout::MIT_REPLY`] (the DBC is generated from them, this codec is tested against
//! them).
//!
//! Special frames to the motor: `FF FF FF FF FF FF FF FC` enter motor mode, `… FD` exit motor
//! mode, `… FE` set the current position as zero.
//!
//! Quantisation as in the reference firmware (Ben Katz, `math_ops.c`), truncating:
//! `u = (x − min) · (2^bits − 1) / (max − min)` and `x = u · (max − min) / (2^bits − 1) + min`,
//! each value clamped to its range first. One step is `(max − min) / (2^bits − 1)`.
//! All functions are pure. Real-time: allocation-free.

pub mod units;

use embedded_can::Frame;

use crate::error::CodecError;
use crate::frame::{build, check_node_id, expect, MAX_STANDARD_ID};

pub use units::{MitFeedback, MitScaling};

/// Bits of the position field.
pub const P_BITS: u32 = 16;
/// Bits of the velocity field.
pub const V_BITS: u32 = 12;
/// Bits of the Kp field.
pub const KP_BITS: u32 = 12;
/// Bits of the Kd field.
pub const KD_BITS: u32 = 12;
/// Bits of the torque field.
pub const T_BITS: u32 = 12;

/// `x ∈ [min, max]` → `bits`-bit unsigned: `⌊(x − min) · (2^bits − 1) / (max − min)⌋` after
/// clamping `x`, truncating as the reference firmware does.
///
/// Computed in `f64` (the firmware uses `f32`, which rounds differently only when the exact
/// quotient lies within about 10⁻³ of an integer), so that a round trip is always within one
/// step. NaN maps to 0.
#[must_use]
pub fn float_to_uint(x: f64, min: f64, max: f64, bits: u32) -> u16 {
    let span = max - min;
    let top = f64::from((1u32 << bits) - 1);
    let x = x.clamp(min, max);
    let u = (x - min) * top / span;
    (u as u32).min((1u32 << bits) - 1) as u16
}

/// `bits`-bit unsigned → `x ∈ [min, max]`: `u · (max − min) / (2^bits − 1) + min`, the inverse
/// of [`float_to_uint`].
#[must_use]
pub fn uint_to_float(u: u16, min: f64, max: f64, bits: u32) -> f64 {
    let span = max - min;
    let top = f64::from((1u32 << bits) - 1);
    f64::from(u) * span / top + min
}

/// One quantisation step of a `bits`-bit field over `[min, max]`.
#[must_use]
pub fn step(min: f64, max: f64, bits: u32) -> f64 {
    (max - min) / f64::from((1u32 << bits) - 1)
}

/// A closed interval `[min, max]`, `min < max`, both finite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// Lower end.
    pub min: f64,
    /// Upper end.
    pub max: f64,
}

impl Range {
    /// `[min, max]`; an error unless finite with `min < max`.
    pub fn new(field: &'static str, min: f64, max: f64) -> Result<Self, CodecError> {
        let ok = min.is_finite() && max.is_finite() && min < max;
        if ok {
            Ok(Self { min, max })
        } else {
            Err(CodecError::InvalidRange { field, min, max })
        }
    }

    /// `[-max, max]`.
    pub fn symmetric(field: &'static str, max: f64) -> Result<Self, CodecError> {
        Self::new(field, -max, max)
    }

    /// `[0, max]`.
    pub fn positive(field: &'static str, max: f64) -> Result<Self, CodecError> {
        Self::new(field, 0.0, max)
    }

    fn encode(&self, field: &'static str, x: f64, bits: u32) -> Result<u16, CodecError> {
        let x = crate::frame::finite(field, x)?;
        Ok(float_to_uint(x, self.min, self.max, bits))
    }

    fn decode(&self, u: u16, bits: u32) -> f64 {
        uint_to_float(u, self.min, self.max, bits)
    }

    /// One step of a `bits`-bit field over this range.
    #[must_use]
    pub fn step(&self, bits: u32) -> f64 {
        step(self.min, self.max, bits)
    }
}

/// The ranges a motor (model and firmware configuration) packs its fields over.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MitRanges {
    /// Position, rad.
    pub p: Range,
    /// Velocity, rad/s.
    pub v: Range,
    /// Stiffness Kp, N·m/rad.
    pub kp: Range,
    /// Damping Kd, N·m·s/rad.
    pub kd: Range,
    /// Feed-forward torque in commands, N·m.
    pub t: Range,
    /// Torque in replies, N·m (some firmwares use another range than for commands).
    pub t_reply: Range,
}

impl MitRanges {
    /// CubeMars AK80-9: p ±12.5 rad, v ±50 rad/s, t ±18 N·m, Kp 0–500, Kd 0–5.
    pub const AK80_9: Self = Self {
        p: Range { min: -12.5, max: 12.5 },
        v: Range { min: -50.0, max: 50.0 },
        kp: Range { min: 0.0, max: 500.0 },
        kd: Range { min: 0.0, max: 5.0 },
        t: Range { min: -18.0, max: 18.0 },
        t_reply: Range { min: -18.0, max: 18.0 },
    };

    /// Symmetric ranges as in the configuration: p ±`p_max`, v ±`v_max`, t ±`t_max`, reply
    /// torque ±`t_max_reply`, Kp 0–`kp_max`, Kd 0–`kd_max`.
    pub fn symmetric(
        p_max: f64,
        v_max: f64,
        t_max: f64,
        t_max_reply: f64,
        kp_max: f64,
        kd_max: f64,
    ) -> Result<Self, CodecError> {
        Ok(Self {
            p: Range::symmetric("p_max", p_max)?,
            v: Range::symmetric("v_max", v_max)?,
            kp: Range::positive("kp_max", kp_max)?,
            kd: Range::positive("kd_max", kd_max)?,
            t: Range::symmetric("t_max", t_max)?,
            t_reply: Range::symmetric("t_max_reply", t_max_reply)?,
        })
    }
}

/// An impedance command in motor units.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MitCommand {
    /// Position set-point p, rad.
    pub position: f64,
    /// Velocity set-point v, rad/s.
    pub velocity: f64,
    /// Stiffness Kp, N·m/rad.
    pub kp: f64,
    /// Damping Kd, N·m·s/rad.
    pub kd: f64,
    /// Feed-forward torque τ_ff, N·m.
    pub torque: f64,
}

/// The raw integer fields of a command.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct MitCommandRaw {
    /// 16-bit position.
    pub p: u16,
    /// 12-bit velocity.
    pub v: u16,
    /// 12-bit Kp.
    pub kp: u16,
    /// 12-bit Kd.
    pub kd: u16,
    /// 12-bit torque.
    pub t: u16,
}

impl MitCommandRaw {
    /// The 8 data bytes.
    #[must_use]
    pub fn to_bytes(&self) -> [u8; 8] {
        let (p, v, kp, kd, t) = (self.p, self.v & 0xFFF, self.kp & 0xFFF, self.kd & 0xFFF, self.t & 0xFFF);
        [
            (p >> 8) as u8,
            p as u8,
            (v >> 4) as u8,
            (((v & 0xF) << 4) | (kp >> 8)) as u8,
            kp as u8,
            (kd >> 4) as u8,
            (((kd & 0xF) << 4) | (t >> 8)) as u8,
            t as u8,
        ]
    }

    /// From the 8 data bytes.
    #[must_use]
    pub fn from_bytes(b: &[u8; 8]) -> Self {
        let b = b.map(u16::from);
        Self {
            p: (b[0] << 8) | b[1],
            v: (b[2] << 4) | (b[3] >> 4),
            kp: ((b[3] & 0xF) << 8) | b[4],
            kd: (b[5] << 4) | (b[6] >> 4),
            t: ((b[6] & 0xF) << 8) | b[7],
        }
    }
}

impl MitCommand {
    /// Quantises (after clamping every field to its range); NaN/∞ is an error.
    ///
    /// A command whose bytes would read `FF FF FF FF FF FF FF FC..FE` (every field at its
    /// maximum, torque raw 0xFFC–0xFFE) would be taken by the motor for a mode frame (exit motor
    /// mode, set zero); its torque is lowered to raw 0xFFB (at most 3 steps) instead.
    pub fn to_raw(&self, r: &MitRanges) -> Result<MitCommandRaw, CodecError> {
        let mut raw = MitCommandRaw {
            p: r.p.encode("MIT position", self.position, P_BITS)?,
            v: r.v.encode("MIT velocity", self.velocity, V_BITS)?,
            kp: r.kp.encode("MIT kp", self.kp, KP_BITS)?,
            kd: r.kd.encode("MIT kd", self.kd, KD_BITS)?,
            t: r.t.encode("MIT torque", self.torque, T_BITS)?,
        };
        if MitSpecial::from_bytes(&raw.to_bytes()).is_some() {
            raw.t = 0xFFB;
        }
        Ok(raw)
    }

    /// The values a raw command stands for.
    #[must_use]
    pub fn from_raw(raw: &MitCommandRaw, r: &MitRanges) -> Self {
        Self {
            position: r.p.decode(raw.p, P_BITS),
            velocity: r.v.decode(raw.v, V_BITS),
            kp: r.kp.decode(raw.kp, KP_BITS),
            kd: r.kd.decode(raw.kd, KD_BITS),
            torque: r.t.decode(raw.t, T_BITS),
        }
    }

    /// Encodes the command for motor `motor_id` (CAN id = motor id, DLC 8).
    pub fn encode<F: Frame>(&self, motor_id: u8, r: &MitRanges) -> Result<F, CodecError> {
        let id = check_node_id(motor_id)?;
        build(u16::from(id), &self.to_raw(r)?.to_bytes())
    }
}

/// A special (mode) frame to a motor.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MitSpecial {
    /// `FF×7 FC`: enter motor mode (enable).
    EnterMotorMode,
    /// `FF×7 FD`: exit motor mode (disable).
    ExitMotorMode,
    /// `FF×7 FE`: set the present position as zero.
    SetZero,
}

impl MitSpecial {
    /// The last byte.
    #[must_use]
    pub const fn code(self) -> u8 {
        match self {
            Self::EnterMotorMode => 0xFC,
            Self::ExitMotorMode => 0xFD,
            Self::SetZero => 0xFE,
        }
    }

    /// The 8 data bytes.
    #[must_use]
    pub const fn to_bytes(self) -> [u8; 8] {
        [0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, self.code()]
    }

    /// The special frame these bytes are, if any.
    #[must_use]
    pub fn from_bytes(b: &[u8]) -> Option<Self> {
        if b.len() != 8 || b[..7].iter().any(|&x| x != 0xFF) {
            return None;
        }
        match b[7] {
            0xFC => Some(Self::EnterMotorMode),
            0xFD => Some(Self::ExitMotorMode),
            0xFE => Some(Self::SetZero),
            _ => None,
        }
    }

    /// Encodes for motor `motor_id`.
    pub fn encode<F: Frame>(self, motor_id: u8) -> Result<F, CodecError> {
        let id = check_node_id(motor_id)?;
        build(u16::from(id), &self.to_bytes())
    }
}

/// What a frame to a motor carries (motor / simulator side).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MitCommandFrame {
    /// An impedance command.
    Command(MitCommand),
    /// A mode frame.
    Special(MitSpecial),
}

impl MitCommandFrame {
    /// Decodes a frame to motor `motor_id`: a special frame if its bytes are one (as the
    /// firmware checks first), otherwise an impedance command.
    pub fn decode<F: Frame>(motor_id: u8, frame: &F, r: &MitRanges) -> Result<Self, CodecError> {
        let id = check_node_id(motor_id)?;
        let d = expect(frame, u16::from(id), 8, 8)?;
        if let Some(s) = MitSpecial::from_bytes(d) {
            return Ok(Self::Special(s));
        }
        let mut b = [0u8; 8];
        b.copy_from_slice(d);
        Ok(Self::Command(MitCommand::from_raw(&MitCommandRaw::from_bytes(&b), r)))
    }
}

/// A motor's reply in motor units.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MitReply {
    /// Motor id (byte 0).
    pub motor_id: u8,
    /// Position, rad.
    pub position: f64,
    /// Velocity, rad/s.
    pub velocity: f64,
    /// Torque, N·m (over the reply torque range).
    pub torque: f64,
    /// Byte 6 if present (CubeMars AK: driver temperature, °C; Damiao: MOS temperature, °C).
    pub temperature: Option<u8>,
    /// Byte 7 if present (CubeMars AK: error code; Damiao: rotor temperature).
    pub error: Option<u8>,
}

/// The raw integer fields of a reply.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct MitReplyRaw {
    /// Motor id.
    pub motor_id: u8,
    /// 16-bit position.
    pub p: u16,
    /// 12-bit velocity.
    pub v: u16,
    /// 12-bit torque.
    pub t: u16,
}

impl MitReplyRaw {
    /// The first 6 data bytes.
    #[must_use]
    pub fn to_bytes(&self) -> [u8; 6] {
        let (p, v, t) = (self.p, self.v & 0xFFF, self.t & 0xFFF);
        [self.motor_id, (p >> 8) as u8, p as u8, (v >> 4) as u8, (((v & 0xF) << 4) | (t >> 8)) as u8, t as u8]
    }

    /// From the first 6 data bytes.
    #[must_use]
    pub fn from_bytes(b: &[u8; 6]) -> Self {
        let w = b.map(u16::from);
        Self { motor_id: b[0], p: (w[1] << 8) | w[2], v: (w[3] << 4) | (w[4] >> 4), t: ((w[4] & 0xF) << 8) | w[5] }
    }
}

fn check_master_id(master_id: u16) -> Result<u16, CodecError> {
    if master_id <= MAX_STANDARD_ID {
        Ok(master_id)
    } else {
        Err(CodecError::FieldOutOfRange {
            field: "MIT master id",
            value: i64::from(master_id),
            min: 0,
            max: i64::from(MAX_STANDARD_ID),
        })
    }
}

impl MitReply {
    /// Data length of the encoded reply: 6, 7 with a temperature, 8 with an error byte (the
    /// temperature byte is then 0 if absent).
    #[must_use]
    pub fn dlc(&self) -> usize {
        match (self.temperature, self.error) {
            (_, Some(_)) => 8,
            (Some(_), None) => 7,
            (None, None) => 6,
        }
    }

    /// Quantises (after clamping); NaN/∞ is an error.
    pub fn to_raw(&self, r: &MitRanges) -> Result<MitReplyRaw, CodecError> {
        Ok(MitReplyRaw {
            motor_id: self.motor_id,
            p: r.p.encode("MIT position", self.position, P_BITS)?,
            v: r.v.encode("MIT velocity", self.velocity, V_BITS)?,
            t: r.t_reply.encode("MIT torque", self.torque, T_BITS)?,
        })
    }

    /// Encodes the reply (simulator side) with CAN id `master_id`.
    pub fn encode<F: Frame>(&self, master_id: u16, r: &MitRanges) -> Result<F, CodecError> {
        let id = check_master_id(master_id)?;
        check_node_id(self.motor_id)?;
        let head = self.to_raw(r)?.to_bytes();
        let mut b = [0u8; 8];
        b[..6].copy_from_slice(&head);
        b[6] = self.temperature.unwrap_or(0);
        b[7] = self.error.unwrap_or(0);
        build(id, &b[..self.dlc()])
    }

    /// The motor id (byte 0) of a reply frame on `master_id`, to dispatch replies of motors
    /// that share one master id.
    pub fn peek_motor_id<F: Frame>(master_id: u16, frame: &F) -> Result<u8, CodecError> {
        let d = expect(frame, check_master_id(master_id)?, 6, 8)?;
        Ok(d[0])
    }

    /// Decodes the reply of motor `motor_id` sent on `master_id`.
    pub fn decode<F: Frame>(motor_id: u8, master_id: u16, frame: &F, r: &MitRanges) -> Result<Self, CodecError> {
        let motor_id = check_node_id(motor_id)?;
        let d = expect(frame, check_master_id(master_id)?, 6, 8)?;
        if d[0] != motor_id {
            return Err(CodecError::WrongMotorId { expected: motor_id, actual: d[0] });
        }
        let mut head = [0u8; 6];
        head.copy_from_slice(&d[..6]);
        let raw = MitReplyRaw::from_bytes(&head);
        Ok(Self {
            motor_id,
            position: r.p.decode(raw.p, P_BITS),
            velocity: r.v.decode(raw.v, V_BITS),
            torque: r.t_reply.decode(raw.t, T_BITS),
            temperature: d.get(6).copied(),
            error: d.get(7).copied(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::ClassicFrame;

    fn bytes(c: MitCommand) -> [u8; 8] {
        c.to_raw(&MitRanges::AK80_9).unwrap().to_bytes()
    }

    #[test]
    fn vector_zero_command() {
        assert_eq!(bytes(MitCommand::default()), [0x7F, 0xFF, 0x7F, 0xF0, 0x00, 0x00, 0x07, 0xFF]);
    }

    #[test]
    fn vector_p1_kp20_kd05_t15() {
        let c = MitCommand { position: 1.0, velocity: 0.0, kp: 20.0, kd: 0.5, torque: 1.5 };
        assert_eq!(bytes(c), [0x8A, 0x3C, 0x7F, 0xF0, 0xA3, 0x19, 0x98, 0xAA]);
        let f: ClassicFrame = c.encode(1, &MitRanges::AK80_9).unwrap();
        assert_eq!(f.raw_id(), 1);
        assert_eq!(f.data(), &[0x8A, 0x3C, 0x7F, 0xF0, 0xA3, 0x19, 0x98, 0xAA]);
    }

    #[test]
    fn clamps_before_packing() {
        let c = MitCommand { position: 100.0, velocity: -100.0, kp: 1e4, kd: -1.0, torque: 50.0 };
        let raw = c.to_raw(&MitRanges::AK80_9).unwrap();
        assert_eq!(raw, MitCommandRaw { p: 0xFFFF, v: 0, kp: 0xFFF, kd: 0, t: 0xFFF });
        let bad = MitCommand { torque: f64::NAN, ..MitCommand::default() };
        assert!(matches!(bad.to_raw(&MitRanges::AK80_9), Err(CodecError::NotFinite { .. })));
    }

    #[test]
    fn a_command_never_looks_like_a_mode_frame() {
        let r = MitRanges::AK80_9;
        for t_raw in 0xFF0u16..=0xFFF {
            let torque = uint_to_float(t_raw, -18.0, 18.0, T_BITS);
            // every field at its maximum
            let c = MitCommand { position: 12.5, velocity: 50.0, kp: 500.0, kd: 5.0, torque };
            let raw = c.to_raw(&r).unwrap();
            let b = raw.to_bytes();
            assert!(MitSpecial::from_bytes(&b).is_none(), "{b:02X?}");
            if (0xFFC..=0xFFE).contains(&t_raw) {
                assert_eq!(raw.t, 0xFFB);
            } else {
                assert_eq!(raw.t, t_raw);
            }
        }
    }

    #[test]
    fn special_frames() {
        let f: ClassicFrame = MitSpecial::EnterMotorMode.encode(3).unwrap();
        assert_eq!(f.data(), &[0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFC]);
        assert_eq!(
            MitCommandFrame::decode(3, &f, &MitRanges::AK80_9).unwrap(),
            MitCommandFrame::Special(MitSpecial::EnterMotorMode)
        );
        assert_eq!(MitSpecial::ExitMotorMode.to_bytes()[7], 0xFD);
        assert_eq!(MitSpecial::SetZero.to_bytes()[7], 0xFE);
    }

    #[test]
    fn reply_layout_and_ranges() {
        let mut r = MitRanges::AK80_9;
        r.t_reply = Range::symmetric("t", 36.0).unwrap();
        let reply =
            MitReply { motor_id: 5, position: 0.0, velocity: 0.0, torque: 0.0, temperature: Some(40), error: None };
        let f: ClassicFrame = reply.encode(0x7F, &r).unwrap();
        assert_eq!(f.raw_id(), 0x7F);
        assert_eq!(f.data(), &[5, 0x7F, 0xFF, 0x7F, 0xF7, 0xFF, 40]);
        let d = MitReply::decode(5, 0x7F, &f, &r).unwrap();
        assert_eq!(d.temperature, Some(40));
        assert_eq!(d.error, None);
        // torque 18 N·m over ±36 reads back as 18 over the reply range, not the command range
        let f: ClassicFrame = MitReply { torque: 18.0, ..reply }.encode(0x7F, &r).unwrap();
        let d = MitReply::decode(5, 0x7F, &f, &r).unwrap();
        assert!((d.torque - 18.0).abs() <= r.t_reply.step(T_BITS));
        assert!(matches!(MitReply::decode(6, 0x7F, &f, &r), Err(CodecError::WrongMotorId { expected: 6, actual: 5 })));
        assert_eq!(MitReply::peek_motor_id(0x7F, &f).unwrap(), 5);
        let short = ClassicFrame::standard(0x7F, &[5, 0, 0, 0, 0]).unwrap();
        assert!(matches!(
            MitReply::decode(5, 0x7F, &short, &r),
            Err(CodecError::WrongDlc { dlc: 5, min: 6, max: 8, .. })
        ));
    }
}
