//! FMU states (`fmi2GetFMUstate` ... `fmi2DeSerializeFMUstate`, FMI 2.0.2 §2.1.8) as bytes: a versioned
//! header, then the instance's state encoded with serde + bincode 2 (standard configuration).
//!
//! | bytes | field |
//! |---|---|
//! | 8 | magic `RMCFMUS\0` |
//! | 2 | format version, little endian ([`VERSION`]) |
//! | 1 | kind: 0 controller, 1 plant |
//! | 1 | GUID length `g` (≤ 255) |
//! | `g` | the GUID of the FMU that saved it (UTF-8) |
//! | 8 | payload length `p`, little endian |
//! | 8 | FNV-1a 64 hash of the payload, little endian |
//! | `p` | the payload (bincode) |
//!
//! [`decode`] refuses, with a [`SnapshotError`] saying why: another magic (a foreign blob), another
//! version, another kind or GUID (a state of another FMU), a length that does not match the blob (a
//! truncated or padded blob), a hash that does not match (garbage), and a payload bincode cannot read or
//! leaves bytes after. The in-memory FMU state of `fmi2GetFMUstate` is the same bytes, so a saved state and
//! a serialized one restore the same way.

use serde::de::DeserializeOwned;
use serde::Serialize;

/// The magic at the start of every FMU state.
pub const MAGIC: [u8; 8] = *b"RMCFMUS\0";
/// The format version this build writes and reads.
pub const VERSION: u16 = 1;

/// Which kind of instance saved a state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// The controller FMU.
    Controller = 0,
    /// The plant (arm) FMU.
    Plant = 1,
}

/// Why an FMU state was refused.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum SnapshotError {
    /// Not an rmc FMU state.
    #[error("not an rmc FMU state (magic {found:02x?})")]
    Magic {
        /// The first bytes found.
        found: Vec<u8>,
    },
    /// Written by another format version.
    #[error("FMU state format version {found}, this FMU reads version {expected}")]
    Version {
        /// Version in the blob.
        found: u16,
        /// Version this build reads.
        expected: u16,
    },
    /// A state of another FMU.
    #[error("FMU state of another FMU: {what} `{found}`, this instance is `{expected}`")]
    Foreign {
        /// `kind` or `GUID`.
        what: &'static str,
        /// What the blob says.
        found: String,
        /// What this instance is.
        expected: String,
    },
    /// Shorter or longer than its header says.
    #[error("FMU state of {actual} bytes, its header says {expected} (truncated or padded)")]
    Length {
        /// Bytes the header announces in all.
        expected: usize,
        /// Bytes given.
        actual: usize,
    },
    /// The payload's hash does not match.
    #[error("FMU state corrupted: payload hash {found:016x}, header says {expected:016x}")]
    Hash {
        /// Hash of the payload given.
        found: u64,
        /// Hash in the header.
        expected: u64,
    },
    /// The payload could not be encoded or decoded.
    #[error("FMU state payload: {message}")]
    Payload {
        /// What bincode said.
        message: String,
    },
}

const HEADER_FIXED: usize = 8 + 2 + 1 + 1;

/// FNV-1a, 64 bits (Fowler–Noll–Vo; offset basis 0xcbf29ce484222325, prime 0x100000001b3).
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, b| (h ^ *b as u64).wrapping_mul(0x0000_0100_0000_01b3))
}

/// The FMU state of `value`, saved by an instance of `kind` with `guid`.
pub fn encode<S: Serialize>(kind: Kind, guid: &str, value: &S) -> Result<Vec<u8>, SnapshotError> {
    let payload = bincode::serde::encode_to_vec(value, bincode::config::standard())
        .map_err(|e| SnapshotError::Payload { message: e.to_string() })?;
    let g = guid.as_bytes();
    if g.len() > 255 {
        return Err(SnapshotError::Payload { message: format!("GUID of {} bytes (at most 255)", g.len()) });
    }
    let mut out = Vec::with_capacity(HEADER_FIXED + g.len() + 16 + payload.len());
    out.extend_from_slice(&MAGIC);
    out.extend_from_slice(&VERSION.to_le_bytes());
    out.push(kind as u8);
    out.push(g.len() as u8);
    out.extend_from_slice(g);
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&fnv1a64(&payload).to_le_bytes());
    out.extend_from_slice(&payload);
    Ok(out)
}

/// The value in an FMU state, checked against the instance's `kind` and `guid`.
pub fn decode<S: DeserializeOwned>(kind: Kind, guid: &str, blob: &[u8]) -> Result<S, SnapshotError> {
    if blob.len() < MAGIC.len() || blob[..MAGIC.len()] != MAGIC {
        return Err(SnapshotError::Magic { found: blob.iter().take(MAGIC.len()).copied().collect() });
    }
    let short = |expected: usize| SnapshotError::Length { expected, actual: blob.len() };
    if blob.len() < HEADER_FIXED {
        return Err(short(HEADER_FIXED));
    }
    let version = u16::from_le_bytes([blob[8], blob[9]]);
    if version != VERSION {
        return Err(SnapshotError::Version { found: version, expected: VERSION });
    }
    let found_kind = blob[10];
    if found_kind != kind as u8 {
        let name = |k: u8| match k {
            0 => "controller".to_string(),
            1 => "plant".to_string(),
            other => format!("unknown ({other})"),
        };
        return Err(SnapshotError::Foreign { what: "kind", found: name(found_kind), expected: name(kind as u8) });
    }
    let g = blob[11] as usize;
    let after_guid = HEADER_FIXED + g;
    if blob.len() < after_guid + 16 {
        return Err(short(after_guid + 16));
    }
    let found_guid = String::from_utf8_lossy(&blob[HEADER_FIXED..after_guid]);
    if found_guid != guid {
        return Err(SnapshotError::Foreign {
            what: "GUID",
            found: found_guid.into_owned(),
            expected: guid.to_string(),
        });
    }
    let word = |at: usize| {
        let mut b = [0u8; 8];
        b.copy_from_slice(&blob[at..at + 8]);
        u64::from_le_bytes(b)
    };
    let len = word(after_guid);
    let hash = word(after_guid + 8);
    let start = after_guid + 16;
    let total = usize::try_from(len).ok().and_then(|l| l.checked_add(start)).unwrap_or(usize::MAX);
    if blob.len() != total {
        return Err(short(total));
    }
    let payload = &blob[start..];
    let found = fnv1a64(payload);
    if found != hash {
        return Err(SnapshotError::Hash { found, expected: hash });
    }
    let (value, used) = bincode::serde::decode_from_slice(payload, bincode::config::standard())
        .map_err(|e| SnapshotError::Payload { message: e.to_string() })?;
    if used != payload.len() {
        return Err(SnapshotError::Payload { message: format!("{} bytes left after the state", payload.len() - used) });
    }
    Ok(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, PartialEq, serde::Serialize, serde::Deserialize)]
    struct S {
        q: Vec<f64>,
        tick: u64,
        name: String,
    }

    fn sample() -> S {
        S { q: vec![0.1, -2.5e-300, f64::MAX, -0.0], tick: 12345, name: "x".into() }
    }

    #[test]
    fn round_trip_is_exact() {
        let blob = encode(Kind::Plant, "{guid}", &sample()).unwrap();
        let back: S = decode(Kind::Plant, "{guid}", &blob).unwrap();
        assert_eq!(back, sample());
        assert_eq!(back.q[3].to_bits(), (-0.0f64).to_bits(), "bits, not only values");
    }

    #[test]
    fn foreign_truncated_and_garbage_blobs_are_refused() {
        let blob = encode(Kind::Plant, "{guid}", &sample()).unwrap();
        assert!(matches!(
            decode::<S>(Kind::Controller, "{guid}", &blob),
            Err(SnapshotError::Foreign { what: "kind", .. })
        ));
        assert!(matches!(decode::<S>(Kind::Plant, "{other}", &blob), Err(SnapshotError::Foreign { what: "GUID", .. })));
        // every truncation is refused, never read
        for cut in 0..blob.len() {
            assert!(decode::<S>(Kind::Plant, "{guid}", &blob[..cut]).is_err(), "cut at {cut}");
        }
        let mut padded = blob.clone();
        padded.push(0);
        assert!(matches!(decode::<S>(Kind::Plant, "{guid}", &padded), Err(SnapshotError::Length { .. })));
        // every single-bit flip in the payload is caught by the hash
        let start = blob.len() - (blob.len() - (HEADER_FIXED + 6 + 16));
        for i in start..blob.len() {
            for bit in 0..8 {
                let mut b = blob.clone();
                b[i] ^= 1 << bit;
                assert!(decode::<S>(Kind::Plant, "{guid}", &b).is_err(), "flip byte {i} bit {bit}");
            }
        }
        let mut v = blob.clone();
        v[8] = 9;
        assert!(matches!(decode::<S>(Kind::Plant, "{guid}", &v), Err(SnapshotError::Version { found: 9, .. })));
        assert!(matches!(
            decode::<S>(Kind::Plant, "{guid}", b"garbage garbage garbage"),
            Err(SnapshotError::Magic { .. })
        ));
    }
}
