//! The crate's errors, in three layers, and [`Error`], which wraps them.
//!
//! * [`CodecError`]: what the codecs refuse (ids, DLCs, field ranges, SDO answers). `Copy`, no
//!   allocation, so decoding on the real-time path never allocates even when it fails.
//! * [`ConfigError`]: what is wrong with a bridge configuration; names the key, joint or bus.
//! * [`TransportError`]: what a bus does (full transmit queue, I/O); a send cannot fail with a
//!   configuration problem.
//!
//! [`Error`] is any of the three (`?` converts each into it), for callers that mix the layers.

use std::io;

use crate::cia402::abort::AbortCode;

/// An error of the codecs: a frame or a value they refuse.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CodecError {
    /// A frame arrived with a CAN identifier other than the one the decoder expects.
    #[error("wrong CAN id 0x{actual:03X}, expected 0x{expected:03X}")]
    WrongId {
        /// Identifier the decoder expects.
        expected: u32,
        /// Identifier of the frame.
        actual: u32,
    },
    /// A 29-bit identifier where the protocol uses 11-bit identifiers only.
    #[error("extended CAN id 0x{id:08X} where the protocol uses 11-bit identifiers")]
    ExtendedId {
        /// The 29-bit identifier.
        id: u32,
    },
    /// A remote (RTR) frame where a data frame was expected.
    #[error("remote frame with id 0x{id:03X} where a data frame was expected")]
    RemoteFrame {
        /// Identifier of the frame.
        id: u32,
    },
    /// The frame's data length code is not allowed for this message.
    #[error("frame 0x{id:03X} has DLC {dlc}, expected {min}..={max}")]
    WrongDlc {
        /// Identifier of the frame.
        id: u32,
        /// Data length of the frame, bytes.
        dlc: usize,
        /// Smallest allowed data length, bytes.
        min: usize,
        /// Largest allowed data length, bytes.
        max: usize,
    },
    /// A field's value is outside the range the protocol (or the configuration) allows.
    #[error("{field} = {value} is out of range {min}..={max}")]
    FieldOutOfRange {
        /// Name of the field.
        field: &'static str,
        /// Value found.
        value: i64,
        /// Smallest allowed value.
        min: i64,
        /// Largest allowed value.
        max: i64,
    },
    /// A physical input is NaN or infinite.
    #[error("{field} is not finite ({value})")]
    NotFinite {
        /// Name of the input.
        field: &'static str,
        /// The value given.
        value: f64,
    },
    /// A range that is empty or not finite.
    #[error("range of {field} [{min}, {max}] is empty or not finite")]
    InvalidRange {
        /// Name of the range.
        field: &'static str,
        /// Lower end.
        min: f64,
        /// Upper end.
        max: f64,
    },
    /// A node id outside 1..=127.
    #[error("node id {node_id} is outside 1..=127")]
    InvalidNodeId {
        /// The node id given.
        node_id: u8,
    },
    /// A command byte that the protocol does not define (or this codec does not support).
    #[error("unknown {what} 0x{value:02X} in frame 0x{id:03X}")]
    UnknownCommand {
        /// Which byte this is ("NMT command", "SDO command", ...).
        what: &'static str,
        /// The byte found.
        value: u8,
        /// Identifier of the frame.
        id: u32,
    },
    /// An MIT reply from another motor than the one expected (byte 0).
    #[error("MIT reply from motor {actual}, expected motor {expected}")]
    WrongMotorId {
        /// Motor id expected.
        expected: u8,
        /// Motor id in byte 0 of the reply.
        actual: u8,
    },
    /// A statusword whose bits match no CiA 402 state.
    #[error("statusword 0x{statusword:04X} matches no CiA 402 state")]
    InvalidStatusword {
        /// The statusword.
        statusword: u16,
    },
    /// A CAN id that belongs to no message of the protocol.
    #[error("CAN id 0x{id:03X} belongs to no {protocol} message")]
    UnknownCobId {
        /// The identifier.
        id: u32,
        /// Protocol name.
        protocol: &'static str,
    },
    /// An SDO response that does not answer the request (other index/subindex or command).
    #[error(
        "SDO response for 0x{index:04X}:{subindex} does not answer the request for 0x{expected_index:04X}:{expected_subindex}"
    )]
    SdoMismatch {
        /// Index in the response.
        index: u16,
        /// Subindex in the response.
        subindex: u8,
        /// Index of the request.
        expected_index: u16,
        /// Subindex of the request.
        expected_subindex: u8,
    },
    /// The SDO server aborted the transfer.
    #[error("SDO abort 0x{:08X} ({}) for 0x{index:04X}:{subindex}", code.0, code.description())]
    SdoAbort {
        /// Object index.
        index: u16,
        /// Object subindex.
        subindex: u8,
        /// CiA 301 abort code.
        code: AbortCode,
    },
    /// An SDO reply carried a value of another size than the object's type.
    #[error("SDO value of {actual} bytes where {expected} were expected")]
    SdoSize {
        /// Bytes expected.
        expected: usize,
        /// Bytes received.
        actual: usize,
    },
    /// `embedded_can::Frame::new` refused the id/data (should not happen for classic frames).
    #[error("the frame type refused id 0x{id:03X} with {len} data bytes")]
    FrameConstruction {
        /// Identifier.
        id: u32,
        /// Data length.
        len: usize,
    },
    /// A socketcan error frame that is malformed.
    #[error("malformed error frame: {reason}")]
    MalformedErrorFrame {
        /// What is wrong.
        reason: &'static str,
    },
}

/// A problem of a bridge configuration (parsing, values, buses, joints, CAN ids, bus load).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ConfigError {
    /// The TOML text does not parse into the configuration schema.
    #[error("configuration: {0}")]
    Parse(#[from] toml::de::Error),
    /// The configuration file cannot be read.
    #[error("I/O: {0}")]
    Io(#[from] io::Error),
    /// A key the protocol of a joint requires is missing.
    #[error("joint `{joint}` (protocol {protocol}): missing key `{key}`")]
    MissingKey {
        /// Joint name.
        joint: String,
        /// Protocol of the joint.
        protocol: &'static str,
        /// The key.
        key: &'static str,
    },
    /// A key that does not belong to the protocol of a joint.
    #[error("joint `{joint}` (protocol {protocol}): key `{key}` is only for another protocol")]
    ForbiddenKey {
        /// Joint name.
        joint: String,
        /// Protocol of the joint.
        protocol: &'static str,
        /// The key.
        key: &'static str,
    },
    /// A value that is not allowed for a key.
    #[error("{context}: `{key}` = {value}: {reason}")]
    InvalidValue {
        /// Where (``joint `panda_joint1` ``, `[master]`, ``bus `can0` ``).
        context: String,
        /// The key.
        key: &'static str,
        /// The value, as written.
        value: String,
        /// Why it is refused.
        reason: &'static str,
    },
    /// Two `[[bus]]` entries with the same interface.
    #[error("bus `{interface}` is declared twice")]
    DuplicateBus {
        /// Interface name.
        interface: String,
    },
    /// A joint names a bus that no `[[bus]]` declares.
    #[error("joint `{joint}`: bus `{bus}` is not declared in a [[bus]] table")]
    UnknownBus {
        /// Joint name.
        joint: String,
        /// Bus named by the joint.
        bus: String,
    },
    /// A movable joint of the arm has no `[[joint]]` entry.
    #[error("movable joint `{joint}` of the arm has no [[joint]] entry")]
    MissingJoint {
        /// Joint name.
        joint: String,
    },
    /// A joint has two `[[joint]]` entries.
    #[error("joint `{joint}` has more than one [[joint]] entry")]
    DuplicateJoint {
        /// Joint name.
        joint: String,
    },
    /// A `[[joint]]` that is not a movable joint of the arm.
    #[error("joint `{joint}` is not a movable joint of the arm's URDF")]
    UnknownJoint {
        /// Joint name.
        joint: String,
    },
    /// Two joints on one bus with the same node id.
    #[error("bus `{bus}`: node id {node_id} is used by `{first}` and `{second}`")]
    DuplicateNodeId {
        /// Bus name.
        bus: String,
        /// The node id.
        node_id: u8,
        /// First joint.
        first: String,
        /// Second joint.
        second: String,
    },
    /// A joint whose protocol parameters the codecs refuse (an empty or non-finite MIT range).
    #[error("joint `{joint}`: {source}")]
    Codec {
        /// Joint name.
        joint: String,
        /// What the codec refused.
        source: CodecError,
    },
    /// Two frames on one bus would share a CAN identifier.
    #[error("bus `{bus}`: CAN id 0x{id:03X} is used by both {first} and {second}")]
    CobIdCollision {
        /// Bus name (or "DBC" when the collision is between buses in one DBC file).
        bus: String,
        /// The identifier.
        id: u32,
        /// First user.
        first: String,
        /// Second user.
        second: String,
    },
    /// The cyclic traffic of a bus exceeds the load limit.
    #[error("bus `{bus}` would be loaded {load_percent:.1} % (limit {limit_percent:.0} %) at {rate_hz} Hz: {advice}")]
    BusOverloaded {
        /// Bus name.
        bus: String,
        /// Worst-case load with bit stuffing, percent of the bitrate.
        load_percent: f64,
        /// Limit, percent.
        limit_percent: f64,
        /// Cycle rate, Hz.
        rate_hz: u32,
        /// What to change.
        advice: String,
    },
}

/// An error of a CAN transport.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TransportError {
    /// The kernel's transmit queue is full (ENOBUFS). Not fatal: retry in the next cycle.
    #[error("{interface}: transmit queue full (ENOBUFS), frame not sent")]
    TxQueueFull {
        /// Interface name.
        interface: String,
    },
    /// The in-memory bus this endpoint belonged to is gone.
    #[error("in-memory bus closed")]
    BusClosed,
    /// An operating-system I/O error.
    #[error("I/O: {0}")]
    Io(#[from] io::Error),
    /// A frame from the bus that does not decode (a malformed error frame).
    #[error(transparent)]
    Decode(#[from] CodecError),
}

impl TransportError {
    /// `false` for errors after which the caller can simply go on (a full transmit queue);
    /// `true` for everything else.
    #[must_use]
    pub fn is_fatal(&self) -> bool {
        !matches!(self, Self::TxQueueFull { .. })
    }
}

/// Any error of `rmc-can`.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// From a codec.
    #[error(transparent)]
    Codec(#[from] CodecError),
    /// From the configuration.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// From a transport.
    #[error(transparent)]
    Transport(#[from] TransportError),
}

impl Error {
    /// `false` for errors after which the caller can simply go on (a full transmit queue);
    /// `true` for everything else.
    #[must_use]
    pub fn is_fatal(&self) -> bool {
        match self {
            Self::Transport(e) => e.is_fatal(),
            Self::Codec(_) | Self::Config(_) => true,
        }
    }
}

/// Result alias of this crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;
