//! Telemetry of the bridge: what each cycle measured and commanded, and every frame on the buses,
//! taken out of the real-time loop through lock-free rings and written by another thread.
//!
//! | file | what |
//! |---|---|
//! | `sample.rs` | the fixed-size samples the loop pushes ([`CycleSample`], [`FrameSample`]): copied, never allocated |
//! | `crc.rs` | CRC-32 (IEEE 802.3) of each binary-log frame |
//! | `binlog.rs` | the binary cycle log: versioned header, one length + CRC framed bincode record per cycle; a torn tail (a kill mid-write) is detected and ignored on read |
//! | `candump.rs` | the candump log format of can-utils (`(sec.usec) can0 123#DEADBEEF`), writer and reader |
//! | `writer.rs` | the SPSC rings (`rtrb`) and the thread that drains them into both files |
//!
//! Files of a run in `--log DIR`: [`CYCLE_LOG_FILE`] and [`FRAME_LOG_FILE`].

pub mod binlog;
pub mod candump;
pub mod crc;
pub mod sample;
pub mod writer;

pub use binlog::{read_log, LogContents, LogHeader, LogReader, LogRecord, FORMAT_VERSION, MAGIC};
pub use candump::{CandumpEntry, LoggedFrame};
pub use sample::{CycleSample, FrameSample, MAX_JOINTS};
pub use writer::{spawn, TelemetryConfig, TelemetrySink, TelemetryWriter, WriterReport};

/// File name of the binary cycle log in the log directory.
pub const CYCLE_LOG_FILE: &str = "cycles.rmclog";
/// File name of the candump frame log in the log directory.
pub const FRAME_LOG_FILE: &str = "frames.log";

/// Errors of the telemetry files.
#[derive(Debug, thiserror::Error)]
pub enum TelemetryError {
    /// Reading or writing a file.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// Not a binary cycle log (wrong magic bytes).
    #[error("not an rmc cycle log (the file does not start with the magic bytes)")]
    BadMagic,
    /// A format version this reader does not know.
    #[error("cycle log format version {found}; this reader knows version {supported}")]
    UnsupportedVersion {
        /// Version in the file.
        found: u32,
        /// Version of this reader.
        supported: u32,
    },
    /// The header frame is missing, torn or corrupt.
    #[error("cycle log has no complete header ({reason})")]
    NoHeader {
        /// What was found instead.
        reason: &'static str,
    },
    /// A frame whose checksum matches but whose content does not decode (a writer/reader mismatch,
    /// not a torn write).
    #[error("cycle log frame at byte {offset} does not decode: {source}")]
    Decode {
        /// File offset of the frame.
        offset: u64,
        /// The bincode error.
        source: bincode::error::DecodeError,
    },
    /// A record that does not encode (more data than a frame holds).
    #[error("cycle record does not encode: {source}")]
    Encode {
        /// The bincode error.
        source: bincode::error::EncodeError,
    },
    /// A candump line that does not parse.
    #[error("candump line {line}: {reason}: `{text}`")]
    CandumpLine {
        /// Line number (1-based).
        line: usize,
        /// What is wrong.
        reason: &'static str,
        /// The line.
        text: String,
    },
    /// A sample with more joints than [`MAX_JOINTS`].
    #[error("{joints} joints; telemetry holds at most {max}")]
    TooManyJoints {
        /// Joints asked for.
        joints: usize,
        /// [`MAX_JOINTS`].
        max: usize,
    },
    /// The writer thread could not be started or panicked.
    #[error("telemetry writer thread: {reason}")]
    Thread {
        /// What happened.
        reason: String,
    },
}

impl TelemetryError {
    pub(crate) fn io(path: &std::path::Path, source: std::io::Error) -> Self {
        Self::Io { path: path.display().to_string(), source }
    }
}
