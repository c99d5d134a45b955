//! The bit layout of every frame the crate encodes, declared once: the DBC ([`crate::dbc`]) is
//! generated from these tables, and the codecs ([`crate::cia402`], [`crate::mit`]) are tested
//! against them (`tests/codec_layout.rs`: encoding puts each field's raw value where its
//! [`Field`] says, decoding reads it from there, value tables name the codes the codecs use).
//!
//! Bit numbering is DBC's, `8·byte + bit` with bit 0 the LSB of a byte: a little-endian (Intel,
//! DBC `@1`) field starts at its least significant bit and counts up; a big-endian (Motorola,
//! `@0`) field starts at its most significant bit and counts down within a byte, then on to bit
//! 7 of the next byte — so the MIT 12-bit velocity `b2 = v[11:4], b3[7:4] = v[3:0]` starts at
//! bit 23 and the 12-bit Kp `b3[3:0] = kp[11:8], b4 = kp[7:0]` at bit 27.
//!
//! | frame | DLC | fields (start\|length, order, sign) |
//! |---|---|---|
//! | [`NMT`] | 2 | `Command` 0\|8, `NodeId` 8\|8 |
//! | [`HEARTBEAT`] | 1 | `NMTState` 0\|8 |
//! | [`EMCY`] | 8 | `ErrorCode` 0\|16, `ErrorRegister` 16\|8, `VendorError` 24\|40 |
//! | [`RPDO1`] | 4 | `Controlword` 0\|16, `TargetTorque` 16\|16 signed |
//! | [`TPDO1`] | 4 | `Statusword` 0\|16, `TorqueActual` 16\|16 signed |
//! | [`TPDO2`] | 8 | `PositionActual` 0\|32 signed, `VelocityActual` 32\|32 signed |
//! | [`SDO_REQUEST`], [`SDO_RESPONSE`] | 8 | `Command` 0\|8, `Index` 8\|16, `Subindex` 24\|8, `Data` 32\|32 |
//! | [`MIT_COMMAND`] | 8 | `Position` 7\|16, `Velocity` 23\|12, `Kp` 27\|12, `Kd` 47\|12, `Torque` 51\|12, all big-endian |
//! | [`MIT_REPLY`] | 6–8 | `MotorId` 0\|8, `Position` 15\|16, `Velocity` 31\|12, `Torque` 35\|12 (big-endian), `Temperature` 48\|8, `Error` 56\|8 |
//!
//! Little-endian unless marked; unsigned unless marked.

/// Byte order of a field.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ByteOrder {
    /// Intel (DBC `@1`): the start bit is the least significant bit.
    LittleEndian,
    /// Motorola (DBC `@0`): the start bit is the most significant bit.
    BigEndian,
}

/// One field of a frame's data bytes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Field {
    /// Name (the DBC signal name, a C identifier).
    pub name: &'static str,
    /// Start bit (see the module documentation).
    pub start_bit: u32,
    /// Length, bits (1..=64).
    pub length: u32,
    /// Byte order.
    pub order: ByteOrder,
    /// Two's complement raw value.
    pub signed: bool,
    /// Names of raw values (the codes of a command byte, a state byte).
    pub values: &'static [(u32, &'static str)],
}

/// The layout of one frame with `N` fields.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Layout<const N: usize> {
    /// Data length, bytes (the largest a frame of this kind has).
    pub dlc: u8,
    /// Its fields, in the order of their first bit.
    pub fields: [Field; N],
}

impl<const N: usize> Layout<N> {
    /// The field named `name`.
    #[must_use]
    pub fn field(&self, name: &str) -> Option<&Field> {
        self.fields.iter().find(|f| f.name == name)
    }
}

impl Field {
    /// An unsigned little-endian field without value names.
    const fn le(name: &'static str, start_bit: u32, length: u32) -> Self {
        Self { name, start_bit, length, order: ByteOrder::LittleEndian, signed: false, values: &[] }
    }

    /// A signed little-endian field.
    const fn le_signed(name: &'static str, start_bit: u32, length: u32) -> Self {
        Self { signed: true, ..Self::le(name, start_bit, length) }
    }

    /// An unsigned big-endian field.
    const fn be(name: &'static str, start_bit: u32, length: u32) -> Self {
        Self { order: ByteOrder::BigEndian, ..Self::le(name, start_bit, length) }
    }

    /// The same field with value names.
    const fn with_values(self, values: &'static [(u32, &'static str)]) -> Self {
        Self { values, ..self }
    }

    /// The data bits of the field from its most to its least significant bit, as `8·byte + bit`.
    fn bits(&self) -> impl Iterator<Item = u32> + '_ {
        let mut pos = self.start_bit;
        (0..self.length).map(move |k| match self.order {
            ByteOrder::LittleEndian => self.start_bit + self.length - 1 - k,
            ByteOrder::BigEndian => {
                let here = pos;
                pos = if pos & 7 == 0 { pos + 15 } else { pos - 1 };
                here
            }
        })
    }

    /// The field's raw (unscaled, unsigned) bits in `data`. Bits past the end read as 0.
    #[must_use]
    pub fn extract(&self, data: &[u8]) -> u64 {
        let bit = |i: u32| data.get((i / 8) as usize).map_or(0, |b| (b >> (i % 8)) & 1);
        self.bits().fold(0u64, |v, i| (v << 1) | u64::from(bit(i)))
    }

    /// Writes the low `length` bits of `raw` into the field's bits of `data` (bits past the end
    /// of `data` are dropped).
    pub fn insert(&self, data: &mut [u8], raw: u64) {
        for (k, i) in self.bits().enumerate() {
            let b = (raw >> (self.length - 1 - k as u32)) & 1;
            if let Some(byte) = data.get_mut((i / 8) as usize) {
                let mask = 1u8 << (i % 8);
                *byte = (*byte & !mask) | if b == 1 { mask } else { 0 };
            }
        }
    }

    /// The raw value `x` as the field holds it: the low `length` bits of its two's complement.
    #[must_use]
    pub fn raw_of(&self, x: i64) -> u64 {
        if self.length >= 64 {
            x as u64
        } else {
            (x as u64) & ((1u64 << self.length) - 1)
        }
    }
}

/// NMT command specifiers (CiA 301), as [`crate::cia402::NmtCommand::code`] writes them.
pub const NMT_COMMANDS: &[(u32, &str)] = &[
    (0x01, "Start"),
    (0x02, "Stop"),
    (0x80, "EnterPreOperational"),
    (0x81, "ResetNode"),
    (0x82, "ResetCommunication"),
];

/// NMT states in a heartbeat, as [`crate::cia402::NodeState::code`] writes them.
pub const NMT_STATES: &[(u32, &str)] =
    &[(0x00, "BootUp"), (0x04, "Stopped"), (0x05, "Operational"), (0x7F, "PreOperational")];

/// SDO client command specifiers of expedited transfers ([`crate::cia402::SdoRequest`]).
pub const SDO_REQUEST_COMMANDS: &[(u32, &str)] =
    &[(0x23, "Write4"), (0x27, "Write3"), (0x2B, "Write2"), (0x2F, "Write1"), (0x40, "Read"), (0x80, "Abort")];

/// SDO server command specifiers of expedited transfers ([`crate::cia402::SdoResponse`]).
pub const SDO_RESPONSE_COMMANDS: &[(u32, &str)] =
    &[(0x43, "Reply4"), (0x47, "Reply3"), (0x4B, "Reply2"), (0x4F, "Reply1"), (0x60, "WriteAck"), (0x80, "Abort")];

/// NMT node control, 0x000 ([`crate::cia402::Nmt`]).
pub const NMT: Layout<2> =
    Layout { dlc: 2, fields: [Field::le("Command", 0, 8).with_values(NMT_COMMANDS), Field::le("NodeId", 8, 8)] };

/// Heartbeat / boot-up, 0x700 + node ([`crate::cia402::Heartbeat`]).
pub const HEARTBEAT: Layout<1> = Layout { dlc: 1, fields: [Field::le("NMTState", 0, 8).with_values(NMT_STATES)] };

/// Emergency, 0x080 + node ([`crate::cia402::Emcy`]).
pub const EMCY: Layout<3> = Layout {
    dlc: 8,
    fields: [Field::le("ErrorCode", 0, 16), Field::le("ErrorRegister", 16, 8), Field::le("VendorError", 24, 40)],
};

/// RPDO1, 0x200 + node ([`crate::cia402::Rpdo1`]).
pub const RPDO1: Layout<2> =
    Layout { dlc: 4, fields: [Field::le("Controlword", 0, 16), Field::le_signed("TargetTorque", 16, 16)] };

/// TPDO1, 0x180 + node ([`crate::cia402::Tpdo1`]).
pub const TPDO1: Layout<2> =
    Layout { dlc: 4, fields: [Field::le("Statusword", 0, 16), Field::le_signed("TorqueActual", 16, 16)] };

/// TPDO2, 0x280 + node ([`crate::cia402::Tpdo2`]).
pub const TPDO2: Layout<2> =
    Layout { dlc: 8, fields: [Field::le_signed("PositionActual", 0, 32), Field::le_signed("VelocityActual", 32, 32)] };

/// Expedited SDO request, 0x600 + node ([`crate::cia402::SdoRequest`]).
pub const SDO_REQUEST: Layout<4> = Layout {
    dlc: 8,
    fields: [
        Field::le("Command", 0, 8).with_values(SDO_REQUEST_COMMANDS),
        Field::le("Index", 8, 16),
        Field::le("Subindex", 24, 8),
        Field::le("Data", 32, 32),
    ],
};

/// Expedited SDO response, 0x580 + node ([`crate::cia402::SdoResponse`]).
pub const SDO_RESPONSE: Layout<4> = Layout {
    dlc: 8,
    fields: [
        Field::le("Command", 0, 8).with_values(SDO_RESPONSE_COMMANDS),
        Field::le("Index", 8, 16),
        Field::le("Subindex", 24, 8),
        Field::le("Data", 32, 32),
    ],
};

/// MIT command, CAN id = motor id ([`crate::mit::MitCommandRaw`]).
pub const MIT_COMMAND: Layout<5> = Layout {
    dlc: 8,
    fields: [
        Field::be("Position", 7, 16),
        Field::be("Velocity", 23, 12),
        Field::be("Kp", 27, 12),
        Field::be("Kd", 47, 12),
        Field::be("Torque", 51, 12),
    ],
};

/// MIT reply, CAN id = master id ([`crate::mit::MitReplyRaw`]; bytes 6 and 7 are model
/// specific and optional).
pub const MIT_REPLY: Layout<6> = Layout {
    dlc: 8,
    fields: [
        Field::le("MotorId", 0, 8),
        Field::be("Position", 15, 16),
        Field::be("Velocity", 31, 12),
        Field::be("Torque", 35, 12),
        Field::le("Temperature", 48, 8),
        Field::le("Error", 56, 8),
    ],
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn insert_then_extract_is_the_identity_on_every_field() {
        let all: [(&[Field], u8); 10] = [
            (&NMT.fields, NMT.dlc),
            (&HEARTBEAT.fields, HEARTBEAT.dlc),
            (&EMCY.fields, EMCY.dlc),
            (&RPDO1.fields, RPDO1.dlc),
            (&TPDO1.fields, TPDO1.dlc),
            (&TPDO2.fields, TPDO2.dlc),
            (&SDO_REQUEST.fields, SDO_REQUEST.dlc),
            (&SDO_RESPONSE.fields, SDO_RESPONSE.dlc),
            (&MIT_COMMAND.fields, MIT_COMMAND.dlc),
            (&MIT_REPLY.fields, MIT_REPLY.dlc),
        ];
        for (fields, dlc) in all {
            let mut d = [0u8; 8];
            let mut used = 0u32;
            for (k, f) in fields.iter().enumerate() {
                let v = 0xA5C3_96E1_7B2D_F048u64.rotate_left(7 * k as u32) & f.raw_of(-1);
                f.insert(&mut d, v);
                assert_eq!(f.extract(&d), v, "{}", f.name);
                used += f.length;
            }
            for f in fields {
                assert!(f.extract(&d) <= f.raw_of(-1), "{}", f.name);
            }
            assert!(used <= 8 * u32::from(dlc), "fields fit the DLC");
        }
    }

    #[test]
    fn big_endian_fields_follow_the_dbc_sawtooth() {
        // 12-bit velocity: b2 = v[11:4], b3[7:4] = v[3:0]
        let mut d = [0u8; 8];
        MIT_COMMAND.fields[1].insert(&mut d, 0xABC);
        assert_eq!(d, [0, 0, 0xAB, 0xC0, 0, 0, 0, 0]);
        // 12-bit Kp: b3[3:0] = kp[11:8], b4 = kp[7:0]
        let mut d = [0u8; 8];
        MIT_COMMAND.fields[2].insert(&mut d, 0xABC);
        assert_eq!(d, [0, 0, 0, 0x0A, 0xBC, 0, 0, 0]);
        assert_eq!(TPDO2.fields[1].raw_of(-2), 0xFFFF_FFFE);
    }
}
