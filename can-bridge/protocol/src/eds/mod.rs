//! Electronic data sheets and device configuration files: CiA 306-1 (DS 306 v1.3 and
//! CiA 306-1 v1.4), read into a typed [`ObjectDictionaryDescription`] and written back.
//!
//! A CANopen device's EDS says which objects its dictionary holds, their data types, access,
//! PDO-mappability, defaults and limits, how many PDOs it has and their default mappings; a
//! DCF is an EDS of one configured device (node id, bit rate, a `ParameterValue` per object).
//! A master reads it to know what it may write and map before it talks to the device.
//!
//! # What is read (CiA 306-1 sections)
//!
//! | section | CiA 306-1 | into |
//! |---|---|---|
//! | `[FileInfo]` | §4.5.1.1 | [`FileInfo`] (every key as written; `LastEDS` of a DCF) |
//! | `[DeviceInfo]` (required) | §4.5.1.2 | [`DeviceInfo`]: vendor/product names and numbers, revision, order code, `BaudRate_*`, boot-up, `Granularity`, `NrOfRXPDO`/`NrOfTXPDO`, LSS |
//! | `[DummyUsage]` | §4.5.2.1 | [`ObjectDictionaryDescription::dummy_usage`] |
//! | `[Comments]` | §4.5.1.3 | [`ObjectDictionaryDescription::comments`] |
//! | `[MandatoryObjects]`, `[OptionalObjects]`, `[ManufacturerObjects]` | §4.5.2.2 | [`Object::category`]; a mismatch with the object sections is a warning |
//! | `[xxxx]` object, `[xxxxsubN]` sub-index | §4.5.2.3–4.6.3 | [`Object`] and its [`Variable`]s: `ParameterName`, `ObjectType`, `DataType`, `AccessType` (ro, wo, rw, rwr, rww, const), `DefaultValue`, `LowLimit`, `HighLimit`, `PDOMapping`, `SubNumber` |
//! | `CompactSubObj`, `[xxxxName]`, `[xxxxValue]` | §4.5.2.4 | the expanded sub-indices 0..=n of an ARRAY |
//! | `ParameterValue`, `[DeviceComissioning]` (DCF) | §4.7 | [`Variable::parameter`], [`Commissioning`] |
//!
//! Values follow §4.6.3: integers in decimal, `0x` hexadecimal or `0` octal (a hexadecimal
//! value of a signed type is its two's complement), `$NODEID+<integer>` expressions (either
//! order) kept as [`Value::NodeIdPlus`], reals in decimal, strings as written, OCTET_STRING and
//! DOMAIN values as hexadecimal digits. Keys and section names are compared without regard
//! to case. Not interpreted (a warning names them): modular devices (`[SupportedModules]`,
//! §4.8), `[Tools]`, `Denotation`, `ObjFlags`, `StorageLocation` and manufacturer keys.
//!
//! # Reading, step by step
//!
//! 1. `text.rs`: bytes to text (UTF-8, or Latin-1 for files from Windows tools; a BOM dropped).
//! 2. `ini.rs`: lines into sections with line numbers, by the `ini_core` crate (a streaming
//!    INI tokenizer that counts lines: an error can name its line), plus CiA 306 details.
//! 3. `parse.rs`: sections into the typed description; refusals are [`EdsError`]s naming the
//!    file, the line and what was wrong, inconsistencies [`EdsWarning`]s.
//!
//! The queries a master's start-up needs are methods of [`ObjectDictionaryDescription`]:
//! [`exists`](ObjectDictionaryDescription::exists),
//! [`is_writable`](ObjectDictionaryDescription::is_writable),
//! [`is_pdo_mappable`](ObjectDictionaryDescription::is_pdo_mappable), the PDO counts and
//! default mappings and a mapping check ([`pdo`]). [`ObjectDictionaryDescription::to_eds`]
//! (`write.rs`) writes the text back: it reads back equal (a property test), and
//! python-canopen's `import_od` reads it (`tests/python/test_eds.py`).

mod error;
mod ini;
mod parse;
pub mod pdo;
mod text;
mod types;
mod value;
mod write;

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::path::Path;

pub use error::{EdsError, EdsProblem, EdsWarning, EdsWarningKind};
pub use pdo::{MappedObject, MappingRefusal, PdoDefault, PdoDirection};
pub use types::{
    AccessType, Commissioning, DataType, DeviceInfo, FileInfo, Object, ObjectCategory, ObjectType, Value, ValueClass,
    Variable, BAUD_RATES_KBIT,
};

/// Where the objects of a description were read: file name and line numbers
/// ([`ObjectDictionaryDescription::locate`]).
#[derive(Debug, Clone, Default)]
pub struct SourceMap {
    pub(crate) file: String,
    /// Line of each object section.
    pub(crate) objects: HashMap<u16, usize>,
    /// Line of each variable's section.
    pub(crate) lines: HashMap<(u16, u8), usize>,
}

/// A device's object dictionary as an EDS or DCF describes it.
///
/// Two descriptions are equal when their contents are: where they were read from is not
/// compared.
#[derive(Debug, Clone, Default)]
pub struct ObjectDictionaryDescription {
    /// `[FileInfo]`.
    pub file_info: FileInfo,
    /// `[DeviceInfo]`.
    pub device_info: DeviceInfo,
    /// `[DummyUsage]`: the data types (0x0001..=0x0007) a PDO mapping may use as dummies.
    pub dummy_usage: BTreeSet<u16>,
    /// `[Comments]`, one string a line.
    pub comments: Vec<String>,
    /// `[DeviceComissioning]`: present in a DCF.
    pub commissioning: Option<Commissioning>,
    /// The objects by index.
    pub objects: BTreeMap<u16, Object>,
    /// Where it was read (`None` for a description built in code). Not compared.
    pub source: Option<SourceMap>,
}

impl PartialEq for ObjectDictionaryDescription {
    fn eq(&self, other: &Self) -> bool {
        self.file_info == other.file_info
            && self.device_info == other.device_info
            && self.dummy_usage == other.dummy_usage
            && self.comments == other.comments
            && self.commissioning == other.commissioning
            && self.objects == other.objects
    }
}

/// A file read: the description and what was inconsistent in it.
#[derive(Debug, Clone)]
pub struct ParsedEds {
    /// The description.
    pub description: ObjectDictionaryDescription,
    /// Inconsistencies that did not stop the reading, in file order of discovery.
    pub warnings: Vec<EdsWarning>,
}

impl ObjectDictionaryDescription {
    /// Reads an EDS/DCF text; `file` names it in errors and in [`locate`](Self::locate).
    pub fn parse_str(text: &str, file: &str) -> Result<ParsedEds, EdsError> {
        parse::parse(text, file)
    }

    /// Reads an EDS/DCF file's bytes (UTF-8, or Latin-1 as Windows tools write it).
    pub fn parse_bytes(bytes: &[u8], file: &str) -> Result<ParsedEds, EdsError> {
        parse::parse(&text::decode(bytes), file)
    }

    /// Reads the EDS/DCF file at `path`.
    pub fn from_file(path: &Path) -> Result<ParsedEds, EdsError> {
        let bytes = std::fs::read(path).map_err(|source| EdsError::Io { file: path.to_path_buf(), source })?;
        Self::parse_bytes(&bytes, &path.display().to_string())
    }

    /// The variable at `index`:`subindex` (a VAR object's value is at sub-index 0).
    #[must_use]
    pub fn variable(&self, index: u16, subindex: u8) -> Option<&Variable> {
        self.objects.get(&index)?.subs.get(&subindex)
    }

    /// Whether the dictionary holds `index`:`subindex`.
    #[must_use]
    pub fn exists(&self, index: u16, subindex: u8) -> bool {
        self.variable(index, subindex).is_some()
    }

    /// Whether `index`:`subindex` exists and may be written over SDO (wo, rw, rwr, rww).
    #[must_use]
    pub fn is_writable(&self, index: u16, subindex: u8) -> bool {
        self.variable(index, subindex).is_some_and(|v| v.access.writable())
    }

    /// Whether `index`:`subindex` exists and may be read over SDO (all but wo).
    #[must_use]
    pub fn is_readable(&self, index: u16, subindex: u8) -> bool {
        self.variable(index, subindex).is_some_and(|v| v.access.readable())
    }

    /// Whether `index`:`subindex` exists with `PDOMapping=1` (into a PDO of either direction
    /// its access allows; [`is_mappable`](Self::is_mappable) for one direction).
    #[must_use]
    pub fn is_pdo_mappable(&self, index: u16, subindex: u8) -> bool {
        self.variable(index, subindex).is_some_and(|v| v.pdo_mapping)
    }

    /// The value `index`:`subindex` holds on node `node_id` as an integer: its
    /// `ParameterValue` (DCF), else its `DefaultValue`, `$NODEID` resolved.
    #[must_use]
    pub fn integer_value(&self, index: u16, subindex: u8, node_id: u8) -> Option<i128> {
        self.variable(index, subindex)?.value()?.resolve(node_id)
    }

    /// Whether the file is a DCF (it has `[DeviceComissioning]`).
    #[must_use]
    pub fn is_dcf(&self) -> bool {
        self.commissioning.is_some()
    }

    /// The file and line where `index`:`subindex` (or, without it, the object) is described,
    /// for a description read from a file.
    #[must_use]
    pub fn locate(&self, index: u16, subindex: Option<u8>) -> Option<(&str, usize)> {
        let s = self.source.as_ref()?;
        let line = match subindex {
            Some(sub) => s.lines.get(&(index, sub)),
            None => s.objects.get(&index),
        }?;
        Some((s.file.as_str(), *line))
    }

    /// An [`EdsError`] about `index`:`subindex`, at its line if the description was read from a
    /// file (for the checks a master makes against the EDS).
    #[must_use]
    pub fn error_at(&self, index: u16, subindex: u8, problem: EdsProblem) -> EdsError {
        match (self.locate(index, Some(subindex)).or_else(|| self.locate(index, None)), &self.source) {
            (Some((file, line)), _) => EdsError::Line { file: file.into(), line, problem: Box::new(problem) },
            (None, Some(s)) => EdsError::File { file: s.file.clone(), problem: Box::new(problem) },
            (None, None) => EdsError::File { file: "(EDS)".into(), problem: Box::new(problem) },
        }
    }
}
