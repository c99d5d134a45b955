//! CiA 301 SDO abort codes (§7.2.4.3.17) and their texts: what an SDO server answers a
//! transfer it refuses with, in bytes 4–7 of the abort frame ([`super::sdo`]).
//!
//! A leaf module (it depends on nothing in the crate), so that [`crate::error::CodecError`] can
//! carry a typed code.

/// A CiA 301 SDO abort code.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct AbortCode(pub u32);

impl AbortCode {
    /// 0x05030000 toggle bit not alternated.
    pub const TOGGLE_BIT: Self = Self(0x0503_0000);
    /// 0x05040000 SDO protocol timed out.
    pub const TIMEOUT: Self = Self(0x0504_0000);
    /// 0x05040001 client/server command specifier not valid or unknown.
    pub const INVALID_COMMAND: Self = Self(0x0504_0001);
    /// 0x06010000 unsupported access to an object.
    pub const UNSUPPORTED_ACCESS: Self = Self(0x0601_0000);
    /// 0x06010001 attempt to read a write-only object.
    pub const WRITE_ONLY: Self = Self(0x0601_0001);
    /// 0x06010002 attempt to write a read-only object.
    pub const READ_ONLY: Self = Self(0x0601_0002);
    /// 0x06020000 object does not exist in the object dictionary.
    pub const OBJECT_DOES_NOT_EXIST: Self = Self(0x0602_0000);
    /// 0x06040041 object cannot be mapped to the PDO.
    pub const NOT_MAPPABLE: Self = Self(0x0604_0041);
    /// 0x06070010 data type does not match, length of service parameter does not match.
    pub const LENGTH_MISMATCH: Self = Self(0x0607_0010);
    /// 0x06070012 length of service parameter too high.
    pub const LENGTH_TOO_HIGH: Self = Self(0x0607_0012);
    /// 0x06070013 length of service parameter too low.
    pub const LENGTH_TOO_LOW: Self = Self(0x0607_0013);
    /// 0x06090011 subindex does not exist.
    pub const SUBINDEX_DOES_NOT_EXIST: Self = Self(0x0609_0011);
    /// 0x06090030 invalid value for parameter / value range of parameter exceeded.
    pub const VALUE_RANGE_EXCEEDED: Self = Self(0x0609_0030);
    /// 0x06090031 value of parameter written too high.
    pub const VALUE_TOO_HIGH: Self = Self(0x0609_0031);
    /// 0x06090032 value of parameter written too low.
    pub const VALUE_TOO_LOW: Self = Self(0x0609_0032);
    /// 0x08000000 general error.
    pub const GENERAL: Self = Self(0x0800_0000);
    /// 0x08000020 data cannot be transferred or stored to the application.
    pub const CANNOT_TRANSFER: Self = Self(0x0800_0020);
    /// 0x08000022 ... because of the present device state.
    pub const DEVICE_STATE: Self = Self(0x0800_0022);

    /// CiA 301 text of the code.
    #[must_use]
    pub fn description(self) -> &'static str {
        match self.0 {
            0x0503_0000 => "toggle bit not alternated",
            0x0504_0000 => "SDO protocol timed out",
            0x0504_0001 => "command specifier not valid or unknown",
            0x0504_0005 => "out of memory",
            0x0601_0000 => "unsupported access to an object",
            0x0601_0001 => "attempt to read a write-only object",
            0x0601_0002 => "attempt to write a read-only object",
            0x0602_0000 => "object does not exist in the object dictionary",
            0x0604_0041 => "object cannot be mapped to the PDO",
            0x0604_0042 => "PDO length exceeded",
            0x0604_0047 => "general internal incompatibility in the device",
            0x0606_0000 => "access failed due to a hardware error",
            0x0607_0010 => "data type does not match, length of service parameter does not match",
            0x0607_0012 => "data type does not match, length of service parameter too high",
            0x0607_0013 => "data type does not match, length of service parameter too low",
            0x0609_0011 => "subindex does not exist",
            0x0609_0030 => "value range of parameter exceeded",
            0x0609_0031 => "value of parameter written too high",
            0x0609_0032 => "value of parameter written too low",
            0x0609_0036 => "maximum value is less than minimum value",
            0x0800_0000 => "general error",
            0x0800_0020 => "data cannot be transferred or stored to the application",
            0x0800_0021 => "data cannot be transferred because of local control",
            0x0800_0022 => "data cannot be transferred because of the present device state",
            0x0800_0023 => "object dictionary dynamic generation fails or no object dictionary",
            _ => "unknown abort code",
        }
    }
}
