//! The vocabulary of an object dictionary description (CiA 306 §4.6): object types, data types,
//! access types, values, variables and objects, and the device's own sections.

use std::collections::{BTreeMap, BTreeSet};

/// CiA 301 object code (`ObjectType=`, CiA 301 Table 42).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ObjectType {
    /// 0x0 NULL: an object with no data fields.
    Null,
    /// 0x2 DOMAIN: a large variable amount of data.
    Domain,
    /// 0x5 DEFTYPE: a data type definition (0x0001..=0x001F).
    DefType,
    /// 0x6 DEFSTRUCT: a record type definition (0x0020..=0x025F).
    DefStruct,
    /// 0x7 VAR: a single value (the default when `ObjectType` is absent, CiA 306 §4.6.3).
    Var,
    /// 0x8 ARRAY: sub-indices of one data type.
    Array,
    /// 0x9 RECORD: sub-indices of any data types.
    Record,
}

impl ObjectType {
    /// The object code.
    #[must_use]
    pub const fn code(self) -> u8 {
        match self {
            Self::Null => 0x0,
            Self::Domain => 0x2,
            Self::DefType => 0x5,
            Self::DefStruct => 0x6,
            Self::Var => 0x7,
            Self::Array => 0x8,
            Self::Record => 0x9,
        }
    }

    /// The type of object code `code`, if CiA 301 defines it.
    #[must_use]
    pub const fn from_code(code: u32) -> Option<Self> {
        Some(match code {
            0x0 => Self::Null,
            0x2 => Self::Domain,
            0x5 => Self::DefType,
            0x6 => Self::DefStruct,
            0x7 => Self::Var,
            0x8 => Self::Array,
            0x9 => Self::Record,
            _ => return None,
        })
    }

    /// Whether the object is one value at sub-index 0 (NULL, DOMAIN, DEFTYPE, VAR) rather than
    /// a list of sub-indices (DEFSTRUCT, ARRAY, RECORD).
    #[must_use]
    pub const fn is_single(self) -> bool {
        matches!(self, Self::Null | Self::Domain | Self::DefType | Self::Var)
    }
}

/// A CiA 301 data type (`DataType=`, CiA 301 Table 44), or another index (a manufacturer's
/// complex type, 0x0040..=0x005F, or a record type 0x0020..=0x0023) kept by its number.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[allow(missing_docs)] // the variants are the standard's names
pub enum DataType {
    Boolean,
    Integer8,
    Integer16,
    Integer24,
    Integer32,
    Integer40,
    Integer48,
    Integer56,
    Integer64,
    Unsigned8,
    Unsigned16,
    Unsigned24,
    Unsigned32,
    Unsigned40,
    Unsigned48,
    Unsigned56,
    Unsigned64,
    Real32,
    Real64,
    VisibleString,
    OctetString,
    UnicodeString,
    TimeOfDay,
    TimeDifference,
    Domain,
    /// Any other data type index; its values are kept as written ([`Value::Raw`]).
    Other(u16),
}

/// How a data type's values are written: its class and, for integers, the bit length.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ValueClass {
    /// Two's-complement or unsigned integer (BOOLEAN is an unsigned 1-bit integer).
    Integer {
        /// Signed.
        signed: bool,
        /// Bit length.
        bits: u32,
    },
    /// IEEE 754 float of that many bits.
    Real {
        /// Bit length.
        bits: u32,
    },
    /// VISIBLE_STRING, UNICODE_STRING: the text as written.
    Text,
    /// OCTET_STRING, DOMAIN: hexadecimal bytes.
    Bytes,
    /// TIME_OF_DAY, TIME_DIFFERENCE and unknown types: kept as written.
    Opaque,
}

/// The data types CiA 301 Table 44 defines: type, index, name, class. Declared once; the
/// parser, the writer and the PDO length checks read it.
const DATA_TYPES: [(DataType, u16, &str, ValueClass); 25] = {
    use DataType as D;
    use ValueClass::{Bytes, Opaque, Text};
    const fn int(signed: bool, bits: u32) -> ValueClass {
        ValueClass::Integer { signed, bits }
    }
    [
        (D::Boolean, 0x0001, "BOOLEAN", int(false, 1)),
        (D::Integer8, 0x0002, "INTEGER8", int(true, 8)),
        (D::Integer16, 0x0003, "INTEGER16", int(true, 16)),
        (D::Integer32, 0x0004, "INTEGER32", int(true, 32)),
        (D::Unsigned8, 0x0005, "UNSIGNED8", int(false, 8)),
        (D::Unsigned16, 0x0006, "UNSIGNED16", int(false, 16)),
        (D::Unsigned32, 0x0007, "UNSIGNED32", int(false, 32)),
        (D::Real32, 0x0008, "REAL32", ValueClass::Real { bits: 32 }),
        (D::VisibleString, 0x0009, "VISIBLE_STRING", Text),
        (D::OctetString, 0x000A, "OCTET_STRING", Bytes),
        (D::UnicodeString, 0x000B, "UNICODE_STRING", Text),
        (D::TimeOfDay, 0x000C, "TIME_OF_DAY", Opaque),
        (D::TimeDifference, 0x000D, "TIME_DIFFERENCE", Opaque),
        (D::Domain, 0x000F, "DOMAIN", Bytes),
        (D::Integer24, 0x0010, "INTEGER24", int(true, 24)),
        (D::Real64, 0x0011, "REAL64", ValueClass::Real { bits: 64 }),
        (D::Integer40, 0x0012, "INTEGER40", int(true, 40)),
        (D::Integer48, 0x0013, "INTEGER48", int(true, 48)),
        (D::Integer56, 0x0014, "INTEGER56", int(true, 56)),
        (D::Integer64, 0x0015, "INTEGER64", int(true, 64)),
        (D::Unsigned24, 0x0016, "UNSIGNED24", int(false, 24)),
        (D::Unsigned40, 0x0018, "UNSIGNED40", int(false, 40)),
        (D::Unsigned48, 0x0019, "UNSIGNED48", int(false, 48)),
        (D::Unsigned56, 0x001A, "UNSIGNED56", int(false, 56)),
        (D::Unsigned64, 0x001B, "UNSIGNED64", int(false, 64)),
    ]
};

impl DataType {
    /// Every standard data type (not [`DataType::Other`]).
    pub fn standard() -> impl Iterator<Item = Self> {
        DATA_TYPES.iter().map(|t| t.0)
    }

    fn row(self) -> Option<&'static (DataType, u16, &'static str, ValueClass)> {
        DATA_TYPES.iter().find(|t| t.0 == self)
    }

    /// The data type index (`DataType=`).
    #[must_use]
    pub fn code(self) -> u16 {
        match self {
            Self::Other(c) => c,
            t => t.row().map_or(0, |r| r.1),
        }
    }

    /// The type of index `code` ([`DataType::Other`] for one CiA 301 does not define).
    #[must_use]
    pub fn from_code(code: u16) -> Self {
        DATA_TYPES.iter().find(|t| t.1 == code).map_or(Self::Other(code), |t| t.0)
    }

    /// The standard's name (`UNSIGNED16`), or `0x0040` for another type.
    #[must_use]
    pub fn name(self) -> String {
        self.row().map_or_else(|| format!("0x{:04X}", self.code()), |r| r.2.to_string())
    }

    /// How values of the type are written.
    #[must_use]
    pub fn class(self) -> ValueClass {
        self.row().map_or(ValueClass::Opaque, |r| r.3)
    }

    /// Bit length of a value of fixed size (integers, reals; TIME_OF_DAY and TIME_DIFFERENCE
    /// are 48 bits), `None` for strings, domains and unknown types.
    #[must_use]
    pub fn bits(self) -> Option<u32> {
        match self.class() {
            ValueClass::Integer { bits, .. } | ValueClass::Real { bits } => Some(bits),
            _ if matches!(self, Self::TimeOfDay | Self::TimeDifference) => Some(48),
            _ => None,
        }
    }

    /// The inclusive range of an integer type.
    #[must_use]
    pub fn integer_bounds(self) -> Option<(i128, i128)> {
        match self.class() {
            ValueClass::Integer { signed: true, bits } => Some((-(1i128 << (bits - 1)), (1i128 << (bits - 1)) - 1)),
            ValueClass::Integer { signed: false, bits } => Some((0, (1i128 << bits) - 1)),
            _ => None,
        }
    }
}

/// SDO access and PDO direction of a variable (`AccessType=`, CiA 306 §4.6.3 Table 3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum AccessType {
    /// `ro`: read only (the device may change it).
    Ro,
    /// `wo`: write only.
    Wo,
    /// `rw`: read and write.
    Rw,
    /// `rwr`: read and write, on process input (mappable into a TPDO).
    Rwr,
    /// `rww`: read and write, on process output (mappable into an RPDO).
    Rww,
    /// `const`: read only, never changes.
    Const,
}

impl AccessType {
    /// The keyword as CiA 306 writes it.
    #[must_use]
    pub const fn keyword(self) -> &'static str {
        match self {
            Self::Ro => "ro",
            Self::Wo => "wo",
            Self::Rw => "rw",
            Self::Rwr => "rwr",
            Self::Rww => "rww",
            Self::Const => "const",
        }
    }

    /// The access type of keyword `s` (case-insensitive).
    #[must_use]
    pub fn from_keyword(s: &str) -> Option<Self> {
        [Self::Ro, Self::Wo, Self::Rw, Self::Rwr, Self::Rww, Self::Const]
            .into_iter()
            .find(|a| a.keyword().eq_ignore_ascii_case(s))
    }

    /// Readable over SDO.
    #[must_use]
    pub const fn readable(self) -> bool {
        !matches!(self, Self::Wo)
    }

    /// Writable over SDO.
    #[must_use]
    pub const fn writable(self) -> bool {
        matches!(self, Self::Wo | Self::Rw | Self::Rwr | Self::Rww)
    }

    /// Whether a variable of this access with `PDOMapping=1` may be mapped into an RPDO
    /// (written by the master): `wo`, `rw`, `rww`.
    #[must_use]
    pub const fn receive_mappable(self) -> bool {
        matches!(self, Self::Wo | Self::Rw | Self::Rww)
    }

    /// Whether a variable of this access with `PDOMapping=1` may be mapped into a TPDO (sent
    /// by the device): `ro`, `const`, `rw`, `rwr`.
    #[must_use]
    pub const fn transmit_mappable(self) -> bool {
        matches!(self, Self::Ro | Self::Const | Self::Rw | Self::Rwr)
    }
}

/// A value (`DefaultValue=`, `ParameterValue=`, `LowLimit=`, `HighLimit=`), typed by the
/// variable's data type (CiA 306 §4.6.3).
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// An integer, in the data type's range (hexadecimal values of signed types are read as
    /// two's complement: `0xFFFF` of an INTEGER16 is −1).
    Integer(i128),
    /// `$NODEID+offset`: the node id plus `offset` (COB-IDs of a generic EDS).
    NodeIdPlus(i128),
    /// A REAL32 / REAL64.
    Real(f64),
    /// A VISIBLE_STRING / UNICODE_STRING.
    Text(String),
    /// An OCTET_STRING / DOMAIN (hexadecimal digits in the file).
    Bytes(Vec<u8>),
    /// A value of a type this crate does not interpret, as written.
    Raw(String),
}

impl Value {
    /// The integer this value stands for on node `node_id`.
    #[must_use]
    pub fn resolve(&self, node_id: u8) -> Option<i128> {
        match *self {
            Self::Integer(v) => Some(v),
            Self::NodeIdPlus(offset) => Some(offset + i128::from(node_id)),
            _ => None,
        }
    }
}

/// One variable: a VAR object, or one sub-index of an ARRAY or RECORD.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// `ParameterName`.
    pub name: String,
    /// `DataType`.
    pub data_type: DataType,
    /// `AccessType`.
    pub access: AccessType,
    /// `PDOMapping=1`: may be mapped into a PDO (of the direction its access allows).
    pub pdo_mapping: bool,
    /// `DefaultValue`: the value after a reset.
    pub default: Option<Value>,
    /// `ParameterValue` (DCF): the value configured for this device.
    pub parameter: Option<Value>,
    /// `LowLimit`.
    pub low_limit: Option<Value>,
    /// `HighLimit`.
    pub high_limit: Option<Value>,
}

impl Variable {
    /// A variable with no value, no limits, not PDO-mappable.
    #[must_use]
    pub fn new(name: impl Into<String>, data_type: DataType, access: AccessType) -> Self {
        Self {
            name: name.into(),
            data_type,
            access,
            pdo_mapping: false,
            default: None,
            parameter: None,
            low_limit: None,
            high_limit: None,
        }
    }

    /// The same with `DefaultValue` `v`.
    #[must_use]
    pub fn with_default(mut self, v: Value) -> Self {
        self.default = Some(v);
        self
    }

    /// The same with `PDOMapping` `mappable`.
    #[must_use]
    pub fn with_pdo_mapping(mut self, mappable: bool) -> Self {
        self.pdo_mapping = mappable;
        self
    }

    /// The value the device holds: `ParameterValue` if the file gives one, else `DefaultValue`.
    #[must_use]
    pub fn value(&self) -> Option<&Value> {
        self.parameter.as_ref().or(self.default.as_ref())
    }
}

/// Which object list of the file names an object (CiA 306 §4.5.2.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ObjectCategory {
    /// `[MandatoryObjects]`: 0x1000, 0x1001, 0x1018 (CiA 301).
    Mandatory,
    /// `[OptionalObjects]`: the others of 0x1000..=0x1FFF and 0x6000..=0xFFFF (and data types).
    Optional,
    /// `[ManufacturerObjects]`: 0x2000..=0x5FFF.
    Manufacturer,
}

impl ObjectCategory {
    /// The list CiA 301 / CiA 306 put object `index` in.
    #[must_use]
    pub const fn of_index(index: u16) -> Self {
        match index {
            0x1000 | 0x1001 | 0x1018 => Self::Mandatory,
            0x2000..=0x5FFF => Self::Manufacturer,
            _ => Self::Optional,
        }
    }

    /// The section name.
    #[must_use]
    pub const fn section(self) -> &'static str {
        match self {
            Self::Mandatory => "MandatoryObjects",
            Self::Optional => "OptionalObjects",
            Self::Manufacturer => "ManufacturerObjects",
        }
    }

    /// The three lists, in file order.
    pub const ALL: [Self; 3] = [Self::Mandatory, Self::Optional, Self::Manufacturer];
}

/// One object (one index).
#[derive(Debug, Clone, PartialEq)]
pub struct Object {
    /// `ParameterName` of the object.
    pub name: String,
    /// `ObjectType`.
    pub object_type: ObjectType,
    /// The list the file names it in.
    pub category: ObjectCategory,
    /// The variables by sub-index. A single-value object ([`ObjectType::is_single`]) holds its
    /// value at sub-index 0 only (whose name is the object's).
    pub subs: BTreeMap<u8, Variable>,
}

impl Object {
    /// A VAR object.
    #[must_use]
    pub fn var(index: u16, var: Variable) -> Self {
        Self {
            name: var.name.clone(),
            object_type: ObjectType::Var,
            category: ObjectCategory::of_index(index),
            subs: BTreeMap::from([(0, var)]),
        }
    }

    /// An ARRAY or RECORD object with sub-indices `subs`.
    #[must_use]
    pub fn compound(
        index: u16,
        name: impl Into<String>,
        object_type: ObjectType,
        subs: BTreeMap<u8, Variable>,
    ) -> Self {
        Self { name: name.into(), object_type, category: ObjectCategory::of_index(index), subs }
    }
}

/// `[FileInfo]` (CiA 306 §4.5.1.1): every key as written.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
#[allow(missing_docs)] // the fields are the keys
pub struct FileInfo {
    pub file_name: Option<String>,
    pub file_version: Option<String>,
    pub file_revision: Option<String>,
    pub eds_version: Option<String>,
    pub description: Option<String>,
    pub creation_time: Option<String>,
    pub creation_date: Option<String>,
    pub created_by: Option<String>,
    pub modification_time: Option<String>,
    pub modification_date: Option<String>,
    pub modified_by: Option<String>,
    /// DCF only: the EDS this DCF was made from.
    pub last_eds: Option<String>,
}

impl FileInfo {
    /// The keys in file order, with their fields: one table for the parser and the writer.
    pub(crate) fn keys(&mut self) -> [(&'static str, &mut Option<String>); 12] {
        [
            ("FileName", &mut self.file_name),
            ("FileVersion", &mut self.file_version),
            ("FileRevision", &mut self.file_revision),
            ("EDSVersion", &mut self.eds_version),
            ("Description", &mut self.description),
            ("CreationTime", &mut self.creation_time),
            ("CreationDate", &mut self.creation_date),
            ("CreatedBy", &mut self.created_by),
            ("ModificationTime", &mut self.modification_time),
            ("ModificationDate", &mut self.modification_date),
            ("ModifiedBy", &mut self.modified_by),
            ("LastEDS", &mut self.last_eds),
        ]
    }
}

/// The bit rates `BaudRate_<kbit/s>` can name (CiA 306 §4.5.1.2), kbit/s.
pub const BAUD_RATES_KBIT: [u16; 8] = [10, 20, 50, 125, 250, 500, 800, 1000];

/// `[DeviceInfo]` (CiA 306 §4.5.1.2).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct DeviceInfo {
    /// `VendorName`.
    pub vendor_name: Option<String>,
    /// `VendorNumber`: the CiA vendor id (0x1018:1).
    pub vendor_number: Option<u32>,
    /// `ProductName`.
    pub product_name: Option<String>,
    /// `ProductNumber`: the product code (0x1018:2).
    pub product_number: Option<u32>,
    /// `RevisionNumber` (0x1018:3).
    pub revision_number: Option<u32>,
    /// `OrderCode`.
    pub order_code: Option<String>,
    /// The bit rates with `BaudRate_<kbit/s>=1`, kbit/s (of [`BAUD_RATES_KBIT`]).
    pub baud_rates_kbit: BTreeSet<u16>,
    /// `SimpleBootUpMaster`.
    pub simple_boot_up_master: bool,
    /// `SimpleBootUpSlave`.
    pub simple_boot_up_slave: bool,
    /// `Granularity`: 0 = the PDO mapping cannot be changed, 1..=64 its granularity, bits.
    pub granularity: Option<u8>,
    /// `DynamicChannelsSupported`.
    pub dynamic_channels_supported: Option<u8>,
    /// `GroupMessaging`.
    pub group_messaging: bool,
    /// `NrOfRXPDO`: receive PDOs.
    pub nr_of_rx_pdo: Option<u16>,
    /// `NrOfTXPDO`: transmit PDOs.
    pub nr_of_tx_pdo: Option<u16>,
    /// `LSS_Supported`.
    pub lss_supported: bool,
    /// `CompactPDO`.
    pub compact_pdo: Option<u8>,
}

/// `[DeviceComissioning]` of a DCF (CiA 306 §4.7.1; the standard spells it with one `m`).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Commissioning {
    /// `NodeID`.
    pub node_id: Option<u8>,
    /// `NodeName`.
    pub node_name: Option<String>,
    /// `Baudrate`, kbit/s.
    pub baud_rate_kbit: Option<u32>,
    /// `NetNumber`.
    pub net_number: Option<u32>,
    /// `NetworkName`.
    pub network_name: Option<String>,
    /// `CANopenManager`.
    pub canopen_manager: Option<bool>,
    /// `LSS_SerialNumber`.
    pub lss_serial_number: Option<u32>,
}
