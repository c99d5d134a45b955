//! PDOs as an EDS describes them (CiA 301 §7.5.2.35–38): how many there are, their default
//! communication parameters and mappings, and whether a mapping a master wants is allowed.
//!
//! RPDO n (n from 0) has its communication parameters at 0x1400 + n and its mapping at
//! 0x1600 + n; TPDO n at 0x1800 + n and 0x1A00 + n. A mapping entry is the UNSIGNED32
//! `index << 16 | subindex << 8 | bit length`. An object may be mapped into a PDO when it has
//! `PDOMapping=1` and its access allows the direction (CiA 306 §4.6.3: `rww`, `rw`, `wo` into
//! an RPDO; `rwr`, `rw`, `ro`, `const` into a TPDO), with its data type's bit length; a dummy
//! entry (index 0x0001..=0x0007) needs the type in `[DummyUsage]`. The entries of one PDO fit in
//! 64 bits (classic CAN).

use super::error::{EdsError, EdsProblem};
use super::types::{Value, Variable};
use super::ObjectDictionaryDescription;

/// Bits a classic CAN PDO can carry.
pub const PDO_MAX_BITS: u32 = 64;

/// Receive PDOs (the master writes, the device receives) or transmit PDOs (the device sends).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PdoDirection {
    /// RPDO: 0x1400.. communication, 0x1600.. mapping.
    Receive,
    /// TPDO: 0x1800.. communication, 0x1A00.. mapping.
    Transmit,
}

impl PdoDirection {
    /// Communication parameter object of PDO `n` (from 0).
    #[must_use]
    pub const fn communication_index(self, n: u16) -> u16 {
        match self {
            Self::Receive => 0x1400 + n,
            Self::Transmit => 0x1800 + n,
        }
    }

    /// Mapping parameter object of PDO `n` (from 0).
    #[must_use]
    pub const fn mapping_index(self, n: u16) -> u16 {
        self.communication_index(n) + 0x200
    }

    /// Whether a variable may be mapped in this direction (`PDOMapping=1` and the access).
    #[must_use]
    pub fn allows(self, v: &Variable) -> bool {
        v.pdo_mapping
            && match self {
                Self::Receive => v.access.receive_mappable(),
                Self::Transmit => v.access.transmit_mappable(),
            }
    }

    /// `RPDO` or `TPDO`.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::Receive => "RPDO",
            Self::Transmit => "TPDO",
        }
    }
}

/// One mapping entry.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct MappedObject {
    /// Object index.
    pub index: u16,
    /// Sub-index.
    pub subindex: u8,
    /// Bit length.
    pub bits: u8,
}

impl MappedObject {
    /// The entry of mapping value `v` (`index << 16 | subindex << 8 | bits`).
    #[must_use]
    pub const fn from_u32(v: u32) -> Self {
        Self { index: (v >> 16) as u16, subindex: (v >> 8) as u8, bits: v as u8 }
    }

    /// The mapping value.
    #[must_use]
    pub const fn to_u32(self) -> u32 {
        (self.index as u32) << 16 | (self.subindex as u32) << 8 | self.bits as u32
    }
}

/// A PDO's defaults as the EDS gives them.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PdoDefault {
    /// Direction.
    pub direction: PdoDirection,
    /// Number, from 0 (RPDO1 is 0).
    pub number: u16,
    /// Default COB-ID (sub 1) on the node, `$NODEID` resolved; bit 31 set: not valid.
    pub cob_id: Option<u32>,
    /// Default transmission type (sub 2).
    pub transmission_type: Option<u8>,
    /// Default inhibit time (sub 3), 100 µs.
    pub inhibit_time: Option<u16>,
    /// Default event timer (sub 5), ms.
    pub event_timer: Option<u16>,
    /// Default mapping: sub 0's count of entries 1.., in order.
    pub mapping: Vec<MappedObject>,
}

/// Why a mapping is refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum MappingRefusal {
    /// The object is not in the dictionary.
    #[error("0x{index:04X}:{subindex} is not in the EDS")]
    NotInDictionary {
        /// Object index.
        index: u16,
        /// Sub-index.
        subindex: u8,
    },
    /// The object may not be mapped in that direction.
    #[error("0x{index:04X}:{subindex} ({name}) may not be mapped into a {}", direction.name())]
    NotMappable {
        /// Object index.
        index: u16,
        /// Sub-index.
        subindex: u8,
        /// `ParameterName`.
        name: String,
        /// The direction asked for.
        direction: PdoDirection,
    },
    /// The entry's bit length is not the object's.
    #[error("0x{index:04X}:{subindex} is {expected} bits, the entry says {bits}")]
    WrongLength {
        /// Object index.
        index: u16,
        /// Sub-index.
        subindex: u8,
        /// Bit length of the entry.
        bits: u8,
        /// Bit length of the object's data type.
        expected: u32,
    },
    /// More than 64 bits in one PDO.
    #[error("{bits} bits do not fit in a PDO ({PDO_MAX_BITS} at most)")]
    TooLong {
        /// Sum of the entries' bit lengths.
        bits: u32,
    },
}

impl ObjectDictionaryDescription {
    /// PDO communication objects present in `direction`, by number (from 0).
    pub fn pdo_numbers(&self, direction: PdoDirection) -> impl Iterator<Item = u16> + '_ {
        let first = direction.communication_index(0);
        self.objects.range(first..=first + 0x1FF).map(move |(&i, _)| i - first)
    }

    /// The number of PDOs in `direction`: `NrOfRXPDO` / `NrOfTXPDO`, or the communication
    /// objects present when the file does not say.
    #[must_use]
    pub fn pdo_count(&self, direction: PdoDirection) -> u16 {
        let declared = match direction {
            PdoDirection::Receive => self.device_info.nr_of_rx_pdo,
            PdoDirection::Transmit => self.device_info.nr_of_tx_pdo,
        };
        declared.unwrap_or_else(|| self.pdo_numbers(direction).count() as u16)
    }

    /// Whether `index`:`subindex` may be mapped into a PDO of `direction`.
    #[must_use]
    pub fn is_mappable(&self, direction: PdoDirection, index: u16, subindex: u8) -> bool {
        self.variable(index, subindex).is_some_and(|v| direction.allows(v))
    }

    /// The defaults (`DefaultValue`: what the device holds after a reset) of PDO `number` (from
    /// 0) of `direction` on node `node_id`; `Ok(None)` if the EDS has no communication object
    /// for it. Refused: a default that does not fit its field, a count (sub 0) beyond the
    /// entries that have a default.
    pub fn default_pdo(
        &self,
        direction: PdoDirection,
        number: u16,
        node_id: u8,
    ) -> Result<Option<PdoDefault>, EdsError> {
        self.pdo_values(direction, number, node_id, |v| v.default.as_ref())
    }

    /// The same from a DCF's configuration: `ParameterValue` where the file gives one,
    /// `DefaultValue` otherwise.
    pub fn configured_pdo(
        &self,
        direction: PdoDirection,
        number: u16,
        node_id: u8,
    ) -> Result<Option<PdoDefault>, EdsError> {
        self.pdo_values(direction, number, node_id, Variable::value)
    }

    fn pdo_values(
        &self,
        direction: PdoDirection,
        number: u16,
        node_id: u8,
        pick: impl Fn(&Variable) -> Option<&Value>,
    ) -> Result<Option<PdoDefault>, EdsError> {
        let comm = direction.communication_index(number);
        if !self.objects.contains_key(&comm) {
            return Ok(None);
        }
        let map = direction.mapping_index(number);
        let int = |index: u16, sub: u8, max: i128| -> Result<Option<i128>, EdsError> {
            let Some(v) = self.variable(index, sub).and_then(&pick) else { return Ok(None) };
            match v.resolve(node_id) {
                Some(n) if (0..=max).contains(&n) => Ok(Some(n)),
                _ => Err(self.error_at(
                    index,
                    sub,
                    EdsProblem::PdoDefault {
                        index,
                        subindex: sub,
                        reason: format!("default {} is no value in 0..={max}", show(v)),
                    },
                )),
            }
        };
        let count = int(map, 0, 64)?.unwrap_or(0) as u8;
        let mut mapping = Vec::with_capacity(usize::from(count));
        for sub in 1..=count {
            let Some(v) = int(map, sub, i128::from(u32::MAX))? else {
                let reason = format!("sub 0 counts {count} entries, but entry {sub} has no default");
                return Err(self.error_at(map, 0, EdsProblem::PdoDefault { index: map, subindex: 0, reason }));
            };
            mapping.push(MappedObject::from_u32(v as u32));
        }
        Ok(Some(PdoDefault {
            direction,
            number,
            cob_id: int(comm, 1, i128::from(u32::MAX))?.map(|v| v as u32),
            transmission_type: int(comm, 2, 255)?.map(|v| v as u8),
            inhibit_time: int(comm, 3, 0xFFFF)?.map(|v| v as u16),
            event_timer: int(comm, 5, 0xFFFF)?.map(|v| v as u16),
            mapping,
        }))
    }

    /// Checks a mapping a master wants for a PDO of `direction`: every entry an object the
    /// EDS allows in that direction with its data type's bit length (or an allowed dummy),
    /// at most 64 bits in all.
    pub fn check_mapping(&self, direction: PdoDirection, entries: &[MappedObject]) -> Result<(), MappingRefusal> {
        let mut total = 0u32;
        for e in entries {
            let (index, subindex) = (e.index, e.subindex);
            let expected = if (1..=7).contains(&index) && self.dummy_usage.contains(&index) {
                super::DataType::from_code(index).bits()
            } else {
                let v = self.variable(index, subindex).ok_or(MappingRefusal::NotInDictionary { index, subindex })?;
                if !direction.allows(v) {
                    return Err(MappingRefusal::NotMappable { index, subindex, name: v.name.clone(), direction });
                }
                v.data_type.bits()
            };
            match expected {
                Some(b) if b == u32::from(e.bits) => {}
                _ => {
                    let expected = expected.unwrap_or(0);
                    return Err(MappingRefusal::WrongLength { index, subindex, bits: e.bits, expected });
                }
            }
            total += u32::from(e.bits);
        }
        if total > PDO_MAX_BITS {
            return Err(MappingRefusal::TooLong { bits: total });
        }
        Ok(())
    }
}

fn show(v: &Value) -> String {
    match v {
        Value::Integer(n) => n.to_string(),
        Value::NodeIdPlus(n) => format!("$NODEID+{n}"),
        other => format!("{other:?}"),
    }
}
