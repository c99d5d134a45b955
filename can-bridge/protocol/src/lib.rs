//! `rmc-can`: CAN drive protocols for the robot motion control core — the protocol layer under
//! the drive simulator (`rmc-drive-sim`) and the bridge's real-time master (`rmc-bridge`). It
//! knows nothing of the dynamics: a configuration is checked against an arm's joint names.
//!
//! * [`cia402`] — CANopen CiA 301/402 in cyclic synchronous torque mode: NMT, SYNC, heartbeat,
//!   EMCY, expedited SDO (client and server, with an [`cia402::ObjectDictionary`]), the default
//!   PDOs, the power state machine (drive and master side) and unit conversions.
//! * [`mit`] — MIT mode (Mini Cheetah / CubeMars AK / Damiao): command/reply codecs, special
//!   frames, joint ↔ motor scaling.
//! * [`config`] — the bridge configuration (TOML), its validation and bus-load plan.
//! * [`busload`] — bits on the wire per frame and cycle, bus load with worst-case bit stuffing;
//!   [`dbc`] — DBC generation from [`layout`], where every frame's bits are declared once.
//! * [`frame`] — frame helpers and a plain classic frame; [`direction`] — the motor ↔ joint
//!   sign both protocols' unit conversions apply.
//! * [`transport`] — a transport trait with SocketCAN and in-memory implementations, and a poll
//!   over several buses.
//!
//! Codecs are pure functions generic over [`embedded_can::Frame`]; they allocate nothing and
//! never panic on any input (every id, DLC and payload is checked and refused with a typed
//! [`CodecError`]). Errors come in three layers — [`CodecError`], [`ConfigError`],
//! [`TransportError`] — which [`Error`] wraps.

#![warn(missing_docs)]

pub mod busload;
pub mod cia402;
pub mod config;
pub mod dbc;
pub mod direction;
pub mod eds;
pub mod error;
pub mod frame;
pub mod layout;
pub mod mit;
pub mod transport;

pub use config::{
    BridgeConfig, BusConfig, Direction, JointConfig, JointProtocol, MasterConfig, Protocol, SafetyConfig, StopMode,
};
pub use error::{CodecError, ConfigError, Error, Result, TransportError};
pub use frame::ClassicFrame;
