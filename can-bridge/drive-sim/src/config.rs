//! A configuration file as the simulator reads it: the bridge's tables (`[[bus]]`, `[[joint]]`,
//! `[master]`, `[safety]`, parsed by `rmc-can`) and the simulator's own `[[fault]]` tables
//! ([`crate::fault`]).

use std::path::Path;

use rmc_can::BridgeConfig;

use crate::error::Error;
use crate::fault::FaultSpec;

/// The bridge configuration and the faults of one file.
#[derive(Debug, Clone, PartialEq)]
pub struct SimConfig {
    /// The bridge's tables.
    pub bridge: BridgeConfig,
    /// The `[[fault]]` tables, in file order.
    pub faults: Vec<FaultSpec>,
}

impl SimConfig {
    /// Parses a TOML text: the bridge's tables first, then the `[[fault]]` tables.
    pub fn from_toml_str(text: &str) -> Result<Self, Error> {
        Ok(Self {
            bridge: BridgeConfig::from_toml_str(text).map_err(Error::ConfigFile)?,
            faults: FaultSpec::from_toml_tables(text)?,
        })
    }

    /// Reads and parses a TOML file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, Error> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::ConfigFile(rmc_can::ConfigError::Io(e)))?;
        Self::from_toml_str(&text)
    }
}
