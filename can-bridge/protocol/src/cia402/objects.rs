//! Object dictionary indices of CiA 301 / CiA 402 used here, and the modes of operation: the
//! names both sides use (a master in its SDO requests, a drive in its dictionary,
//! [`super::drive_dictionary`]).

use crate::error::CodecError;

/// 0x1000 device type (u32, const).
pub const DEVICE_TYPE: u16 = 0x1000;
/// 0x1001 error register (u8, ro).
pub const ERROR_REGISTER: u16 = 0x1001;
/// 0x1016 consumer heartbeat time (array of u32 `node << 16 | ms`).
pub const CONSUMER_HEARTBEAT: u16 = 0x1016;
/// 0x1017 producer heartbeat time (u16, ms).
pub const PRODUCER_HEARTBEAT: u16 = 0x1017;
/// 0x1018 identity object.
pub const IDENTITY: u16 = 0x1018;
/// 0x1400 RPDO1 communication parameters.
pub const RPDO1_COMM: u16 = 0x1400;
/// 0x1600 RPDO1 mapping.
pub const RPDO1_MAPPING: u16 = 0x1600;
/// 0x1800 TPDO1 communication parameters.
pub const TPDO1_COMM: u16 = 0x1800;
/// 0x1801 TPDO2 communication parameters.
pub const TPDO2_COMM: u16 = 0x1801;
/// 0x1A00 TPDO1 mapping.
pub const TPDO1_MAPPING: u16 = 0x1A00;
/// 0x1A01 TPDO2 mapping.
pub const TPDO2_MAPPING: u16 = 0x1A01;
/// 0x603F error code (u16, ro): the last error's EMCY code, 0 after a reset.
pub const ERROR_CODE: u16 = 0x603F;
/// 0x6040 controlword (u16, rw).
pub const CONTROLWORD: u16 = 0x6040;
/// 0x6041 statusword (u16, ro).
pub const STATUSWORD: u16 = 0x6041;
/// 0x605A quick stop option code (i16, rw).
pub const QUICK_STOP_OPTION: u16 = 0x605A;
/// 0x6060 modes of operation (i8, rw).
pub const MODES_OF_OPERATION: u16 = 0x6060;
/// 0x6061 modes of operation display (i8, ro).
pub const MODES_OF_OPERATION_DISPLAY: u16 = 0x6061;
/// 0x6064 position actual value (i32, counts).
pub const POSITION_ACTUAL: u16 = 0x6064;
/// 0x606C velocity actual value (i32, counts/s).
pub const VELOCITY_ACTUAL: u16 = 0x606C;
/// 0x6071 target torque (i16, per mille of rated torque).
pub const TARGET_TORQUE: u16 = 0x6071;
/// 0x6072 max torque (u16, per mille of rated torque).
pub const MAX_TORQUE: u16 = 0x6072;
/// 0x6076 motor rated torque (u32, mN·m).
pub const RATED_TORQUE: u16 = 0x6076;
/// 0x6077 torque actual value (i16, per mille of rated torque).
pub const TORQUE_ACTUAL: u16 = 0x6077;
/// 0x6502 supported drive modes (u32 bit field).
pub const SUPPORTED_DRIVE_MODES: u16 = 0x6502;

/// CiA 402 device type value of a servo drive (profile 402, type "servo drive").
pub const DEVICE_TYPE_SERVO: u32 = 0x0002_0192;

/// PDO mapping entry `index << 16 | subindex << 8 | bit length`.
#[must_use]
pub const fn mapping_entry(index: u16, subindex: u8, bits: u8) -> u32 {
    ((index as u32) << 16) | ((subindex as u32) << 8) | bits as u32
}

/// CiA 402 modes of operation (object 0x6060 / 0x6061).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ModeOfOperation {
    /// 0: no mode.
    NoMode,
    /// 1: profile position.
    ProfilePosition,
    /// 3: profile velocity.
    ProfileVelocity,
    /// 4: profile torque.
    ProfileTorque,
    /// 6: homing.
    Homing,
    /// 7: interpolated position.
    InterpolatedPosition,
    /// 8: cyclic synchronous position (CSP).
    CyclicSyncPosition,
    /// 9: cyclic synchronous velocity (CSV).
    CyclicSyncVelocity,
    /// 10: cyclic synchronous torque (CST), the mode this crate drives.
    CyclicSyncTorque,
}

impl ModeOfOperation {
    /// The object value.
    #[must_use]
    pub const fn code(self) -> i8 {
        match self {
            Self::NoMode => 0,
            Self::ProfilePosition => 1,
            Self::ProfileVelocity => 3,
            Self::ProfileTorque => 4,
            Self::Homing => 6,
            Self::InterpolatedPosition => 7,
            Self::CyclicSyncPosition => 8,
            Self::CyclicSyncVelocity => 9,
            Self::CyclicSyncTorque => 10,
        }
    }

    /// The mode of an object value.
    pub fn from_code(code: i8) -> Result<Self, CodecError> {
        Ok(match code {
            0 => Self::NoMode,
            1 => Self::ProfilePosition,
            3 => Self::ProfileVelocity,
            4 => Self::ProfileTorque,
            6 => Self::Homing,
            7 => Self::InterpolatedPosition,
            8 => Self::CyclicSyncPosition,
            9 => Self::CyclicSyncVelocity,
            10 => Self::CyclicSyncTorque,
            c => {
                return Err(CodecError::FieldOutOfRange {
                    field: "mode of operation",
                    value: i64::from(c),
                    min: 0,
                    max: 10,
                })
            }
        })
    }

    /// Bit of this mode in 0x6502 supported drive modes (`None` for "no mode").
    #[must_use]
    pub const fn supported_bit(self) -> Option<u32> {
        match self {
            Self::NoMode => None,
            Self::ProfilePosition => Some(1 << 0),
            Self::ProfileVelocity => Some(1 << 2),
            Self::ProfileTorque => Some(1 << 3),
            Self::Homing => Some(1 << 5),
            Self::InterpolatedPosition => Some(1 << 6),
            Self::CyclicSyncPosition => Some(1 << 7),
            Self::CyclicSyncVelocity => Some(1 << 8),
            Self::CyclicSyncTorque => Some(1 << 9),
        }
    }
}

// ---- drive-sim: objects of the simulated drive's stop behaviour, timing and PDO procedure
// (appended by the drive simulator; keep this block together) ----

/// 0x1006 communication cycle period (u32, µs; 0 = not used).
pub const COMMUNICATION_CYCLE_PERIOD: u16 = 0x1006;
/// 0x1029 error behaviour (array of u8; sub 1 = communication error: 0 pre-operational, 1 no
/// state change, 2 stopped).
pub const ERROR_BEHAVIOUR: u16 = 0x1029;
/// 0x6007 abort connection option code (i16: 0 no action, 1 fault signal, 2 disable voltage,
/// 3 quick stop).
pub const ABORT_CONNECTION_OPTION: u16 = 0x6007;
/// 0x605B shutdown option code (i16: 0 disable drive function, 1 slow down ramp then disable).
pub const SHUTDOWN_OPTION: u16 = 0x605B;
/// 0x605C disable operation option code (i16: 0 disable drive function, 1 slow down ramp then
/// disable).
pub const DISABLE_OPERATION_OPTION: u16 = 0x605C;
/// 0x605E fault reaction option code (i16: 0 disable drive function, 1 slow down ramp, 2 quick
/// stop ramp, 3 current limit, 4 voltage limit).
pub const FAULT_REACTION_OPTION: u16 = 0x605E;
/// 0x6084 profile deceleration (u32, velocity units/s: counts/s²), the slow down ramp.
pub const PROFILE_DECELERATION: u16 = 0x6084;
/// 0x6085 quick stop deceleration (u32, counts/s²), the quick stop ramp.
pub const QUICK_STOP_DECELERATION: u16 = 0x6085;
/// 0x6087 torque slope (u32, ‰ of rated torque per s), the torque ramp of a torque-mode stop.
pub const TORQUE_SLOPE: u16 = 0x6087;
/// 0x60C2 interpolation time period (sub 1 value u8, sub 2 index i8: period = value · 10^index s).
pub const INTERPOLATION_TIME_PERIOD: u16 = 0x60C2;
/// 0x1400 RPDO1 / 0x1800 TPDO1 communication parameter sub 1: COB-ID bit 31 = PDO not valid.
pub const PDO_COB_ID_INVALID: u32 = 1 << 31;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn modes_round_trip() {
        for c in -128i8..=127 {
            if let Ok(m) = ModeOfOperation::from_code(c) {
                assert_eq!(m.code(), c);
            }
        }
        assert_eq!(ModeOfOperation::CyclicSyncTorque.code(), 10);
        assert_eq!(ModeOfOperation::CyclicSyncPosition.code(), 8);
        assert_eq!(ModeOfOperation::CyclicSyncVelocity.code(), 9);
        assert_eq!(mapping_entry(0x6040, 0, 16), 0x6040_0010);
    }
}
