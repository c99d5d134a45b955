//! What an EDS/DCF file can be refused for, and what is only worth a warning.
//!
//! [`EdsError`] says where (the file, and the line when there is one) and wraps an
//! [`EdsProblem`], which says what. [`EdsWarning`]s are inconsistencies a reader can go on
//! from (an object list that misses an object, a `SubNumber` that does not count the
//! sub-indices); python-canopen reads such files too.

use std::io;
use std::path::PathBuf;

use super::types::DataType;

/// An EDS/DCF file that cannot be read or is refused.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum EdsError {
    /// The file cannot be read.
    #[error("{}: {source}", file.display())]
    Io {
        /// The file.
        file: PathBuf,
        /// What the operating system said.
        source: io::Error,
    },
    /// A problem at a line of the file.
    #[error("{file}:{line}: {problem}")]
    Line {
        /// The file as the caller named it.
        file: String,
        /// Line number, from 1.
        line: usize,
        /// What is wrong.
        problem: Box<EdsProblem>,
    },
    /// A problem of the file as a whole (a section it lacks).
    #[error("{file}: {problem}")]
    File {
        /// The file as the caller named it.
        file: String,
        /// What is wrong.
        problem: Box<EdsProblem>,
    },
}

impl EdsError {
    /// The problem, unless the file could not be read.
    #[must_use]
    pub fn problem(&self) -> Option<&EdsProblem> {
        match self {
            Self::Io { .. } => None,
            Self::Line { problem, .. } | Self::File { problem, .. } => Some(problem.as_ref()),
        }
    }

    /// The line at fault, if there is one.
    #[must_use]
    pub fn line(&self) -> Option<usize> {
        match self {
            Self::Line { line, .. } => Some(*line),
            _ => None,
        }
    }
}

/// What is wrong in an EDS/DCF file. Sections are named as in the file (`[1018sub1]`).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum EdsProblem {
    /// A line that is no `[section]`, `key=value`, `;` comment or blank line.
    #[error("`{text}` is no [section], key=value or ; comment")]
    Malformed {
        /// The line.
        text: String,
    },
    /// A `key=value` before the first section.
    #[error("`{key}` stands before the first [section]")]
    KeyOutsideSection {
        /// The key.
        key: String,
    },
    /// A section given twice.
    #[error("[{section}] again (first at line {first_line})")]
    DuplicateSection {
        /// The section.
        section: String,
        /// Where it was first.
        first_line: usize,
    },
    /// A key given twice in one section.
    #[error("[{section}] {key} again (first at line {first_line})")]
    DuplicateKey {
        /// The section.
        section: String,
        /// The key.
        key: String,
        /// Where it was first.
        first_line: usize,
    },
    /// A section the standard requires is missing.
    #[error("no [{section}] section")]
    MissingSection {
        /// The section.
        section: &'static str,
    },
    /// A key the section requires is missing.
    #[error("[{section}] has no {key}")]
    MissingKey {
        /// The section.
        section: String,
        /// The key.
        key: &'static str,
    },
    /// A value that is not a number where one is required.
    #[error("[{section}] {key}={value}: not an integer (decimal, 0x hexadecimal or 0 octal)")]
    NotANumber {
        /// The section.
        section: String,
        /// The key.
        key: String,
        /// The value as written.
        value: String,
    },
    /// A number outside the range of its field or data type.
    #[error("[{section}] {key}={value}: outside {min}..={max} ({what})")]
    OutOfRange {
        /// The section.
        section: String,
        /// The key.
        key: String,
        /// The value as written.
        value: String,
        /// Smallest allowed.
        min: i128,
        /// Largest allowed.
        max: i128,
        /// The data type or field whose range this is.
        what: String,
    },
    /// A value its data type cannot hold (a real, bytes, `$NODEID` in a non-integer).
    #[error("[{section}] {key}={value}: {reason} for {}", data_type.name())]
    InvalidValue {
        /// The section.
        section: String,
        /// The key.
        key: String,
        /// The value as written.
        value: String,
        /// Its data type.
        data_type: DataType,
        /// What is wrong.
        reason: &'static str,
    },
    /// An `AccessType` that is none of ro, wo, rw, rwr, rww, const.
    #[error("[{section}] AccessType={value}: not ro, wo, rw, rwr, rww or const")]
    UnknownAccessType {
        /// The section.
        section: String,
        /// The value as written.
        value: String,
    },
    /// An `ObjectType` CiA 301 does not define.
    #[error("[{section}] ObjectType=0x{code:X}: not NULL 0x0, DOMAIN 0x2, DEFTYPE 0x5, DEFSTRUCT 0x6, VAR 0x7, ARRAY 0x8 or RECORD 0x9")]
    UnknownObjectType {
        /// The section.
        section: String,
        /// The object code.
        code: u32,
    },
    /// A sub-index section of an object that has no section.
    #[error("[{section}] is a sub-index of object 0x{index:04X}, which has no [{index:04X}] section")]
    SubIndexWithoutObject {
        /// The section.
        section: String,
        /// The object.
        index: u16,
    },
    /// A sub-index section of an object that is a single value.
    #[error(
        "[{section}]: object 0x{index:04X} is a single value (ObjectType 0x{object_type:X}) and has no sub-indices"
    )]
    SubIndexOfSingleValue {
        /// The section.
        section: String,
        /// The object.
        index: u16,
        /// Its object code.
        object_type: u8,
    },
    /// `CompactSubObj` in an object that is not an ARRAY.
    #[error("[{section}] CompactSubObj: only an ARRAY (ObjectType 0x8) may have it")]
    CompactNotArray {
        /// The section.
        section: String,
    },
    /// `LowLimit` above `HighLimit`.
    #[error("[{section}] LowLimit={low} is above HighLimit={high}")]
    LimitsReversed {
        /// The section.
        section: String,
        /// LowLimit as written.
        low: String,
        /// HighLimit as written.
        high: String,
    },
    /// A default PDO whose mapping objects say something impossible.
    #[error("object 0x{index:04X}:{subindex}: {reason}")]
    PdoDefault {
        /// The object.
        index: u16,
        /// The sub-index.
        subindex: u8,
        /// What is wrong.
        reason: String,
    },
}

/// An inconsistency of an EDS/DCF file that does not stop it being read.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{}{kind}", line.map(|l| format!("line {l}: ")).unwrap_or_default())]
pub struct EdsWarning {
    /// The line, if there is one.
    pub line: Option<usize>,
    /// What.
    pub kind: EdsWarningKind,
}

/// What an [`EdsWarning`] is about.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum EdsWarningKind {
    /// An object with a section that no object list names.
    #[error("object 0x{index:04X} is in no object list")]
    NotListed {
        /// The object.
        index: u16,
    },
    /// An object list names an object that has no section.
    #[error("[{list}] names 0x{index:04X}, which has no section")]
    ListedWithoutSection {
        /// The list.
        list: &'static str,
        /// The object.
        index: u16,
    },
    /// A list's or object's count (`SupportedObjects`, `SubNumber`, `Lines`, `NrOfEntries`)
    /// differs from what follows.
    #[error("[{section}] {key}={declared}, but {found} found")]
    CountMismatch {
        /// The section.
        section: String,
        /// The key.
        key: &'static str,
        /// The count it declares.
        declared: u32,
        /// The count found.
        found: u32,
    },
    /// A section this reader does not interpret (tools, modular devices, ...).
    #[error("[{section}] is not interpreted")]
    Ignored {
        /// The section.
        section: String,
    },
    /// A data type CiA 301 does not define: its values are kept as written.
    #[error("[{section}] DataType=0x{code:04X} is no CiA 301 data type: values kept as written")]
    UnknownDataType {
        /// The section.
        section: String,
        /// The type index.
        code: u16,
    },
    /// `DefaultValue` or `ParameterValue` outside `LowLimit..=HighLimit`.
    #[error("[{section}] {key} is outside LowLimit..=HighLimit")]
    OutsideLimits {
        /// The section.
        section: String,
        /// The key.
        key: &'static str,
    },
    /// `NrOfRXPDO` / `NrOfTXPDO` differs from the communication objects present.
    #[error("[DeviceInfo] {key}={declared}, but {found} PDO communication objects exist")]
    PdoCount {
        /// The key.
        key: &'static str,
        /// The count it declares.
        declared: u16,
        /// Communication objects found.
        found: u16,
    },
}
