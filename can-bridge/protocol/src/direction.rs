//! The sign between a motor's and its joint's motion: `direction = +1 | -1` of a `[[joint]]`
//! ([`crate::config`]), applied by both protocols' unit conversions ([`crate::cia402::units`],
//! [`crate::mit::units`]). A leaf module, so that the configuration and the conversions do not
//! import each other.

use serde::{Deserialize, Serialize};

/// Sign between motor and joint motion (`+1` or `-1` in TOML).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(try_from = "i64", into = "i64")]
pub enum Direction {
    /// +1: motor and joint turn the same way.
    #[default]
    Positive,
    /// −1: opposite.
    Negative,
}

impl Direction {
    /// `+1.0` or `-1.0`.
    #[must_use]
    pub const fn sign(self) -> f64 {
        match self {
            Self::Positive => 1.0,
            Self::Negative => -1.0,
        }
    }
}

impl TryFrom<i64> for Direction {
    type Error = String;
    fn try_from(v: i64) -> Result<Self, String> {
        match v {
            1 => Ok(Self::Positive),
            -1 => Ok(Self::Negative),
            v => Err(format!("direction must be 1 or -1, not {v}")),
        }
    }
}

impl From<Direction> for i64 {
    fn from(d: Direction) -> i64 {
        match d {
            Direction::Positive => 1,
            Direction::Negative => -1,
        }
    }
}
