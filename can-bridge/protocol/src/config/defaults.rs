//! Which keys of a configuration file were not set and what value the parsed [`BridgeConfig`] took for them,
//! so that a tool can print the defaults where it uses them (a file without `rate_hz` runs at 1000 Hz: the
//! user must be able to see that). One rule for every defaulted key: `[master]`, `[safety]`, each
//! `[[bus]]` and each `[[joint]]`.
//!
//! The `[master]`, `[safety]` and `[[bus]]` keys are read from the structs' own `Serialize` (declared once, in
//! `types.rs`); a joint's optional keys are listed here with the value [`super::parse`] gave them.

use std::fmt;

use super::types::{BridgeConfig, JointProtocol};
use crate::error::ConfigError;

/// The keys of one table that the file did not set, with the values used.
#[derive(Debug, Clone, PartialEq)]
pub struct DefaultsUsed {
    /// The table, as the file would write it: `[master]`, `[safety]`, `[[bus]] can0`, `[[joint]] shoulder`.
    pub table: String,
    /// `(key, value used)`: a struct's keys in alphabetical order, then the derived ones.
    pub keys: Vec<(String, String)>,
}

impl fmt::Display for DefaultsUsed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let keys: Vec<String> = self.keys.iter().map(|(k, v)| format!("{k} = {v}")).collect();
        write!(f, "{}: {}", self.table, keys.join(", "))
    }
}

/// The absent keys of `table` among the fields of `value` (serialized the way the file would hold them).
fn absent<T: serde::Serialize>(name: String, file: Option<&toml::Table>, value: &T) -> Option<DefaultsUsed> {
    let toml::Value::Table(all) = toml::Value::try_from(value).ok()? else { return None };
    let keys: Vec<(String, String)> = all
        .into_iter()
        .filter(|(k, _)| !file.is_some_and(|t| t.contains_key(k)))
        .map(|(k, v)| (k, v.to_string()))
        .collect();
    (!keys.is_empty()).then_some(DefaultsUsed { table: name, keys })
}

/// The `i`-th table of an array of tables (`[[bus]]`, `[[joint]]`) in the file.
fn nth<'a>(file: &'a toml::Table, array: &str, i: usize) -> Option<&'a toml::Table> {
    file.get(array)?.as_array()?.get(i)?.as_table()
}

impl BridgeConfig {
    /// Parses a TOML text (as [`BridgeConfig::from_toml_str`]) and says which keys took their default, table
    /// by table (tables with every key set are left out).
    pub fn from_toml_str_with_defaults(text: &str) -> Result<(Self, Vec<DefaultsUsed>), ConfigError> {
        let cfg = Self::from_toml_str(text)?;
        let file: toml::Table = toml::from_str(text)?;
        let table = |name: &str| file.get(name).and_then(toml::Value::as_table);
        let mut used = Vec::new();
        let mut master = absent("[master]".into(), table("master"), &cfg.master);
        // the two derived keys are `Option`s, skipped by `Serialize`: their values come from the accessors
        for (key, value) in [
            ("drive_heartbeat_ms", cfg.master.drive_heartbeat_ms()),
            ("heartbeat_timeout_ms", cfg.master.heartbeat_consumer_ms()),
        ] {
            if !table("master").is_some_and(|t| t.contains_key(key)) {
                let m = master.get_or_insert_with(|| DefaultsUsed { table: "[master]".into(), keys: Vec::new() });
                m.keys.push((key.into(), value.to_string()));
            }
        }
        used.extend(master);
        used.extend(absent("[safety]".into(), table("safety"), &cfg.safety));
        for (i, bus) in cfg.buses.iter().enumerate() {
            used.extend(absent(format!("[[bus]] {}", bus.interface), nth(&file, "bus", i), bus));
        }
        for (i, j) in cfg.joints.iter().enumerate() {
            let mut keys: Vec<(&str, String)> = vec![
                ("gear_ratio", j.gear_ratio.to_string()),
                ("direction", i64::from(j.direction).to_string()),
                ("offset_counts", j.offset_counts.to_string()),
            ];
            match &j.protocol {
                JointProtocol::Cia402(p) => {
                    keys.push(("velocity_counts_per_rad_s", p.velocity_counts_per_rad_s.to_string()))
                }
                JointProtocol::Mit(p) => keys.extend([
                    ("t_max_reply", p.t_max_reply.to_string()),
                    ("kp_max", p.kp_max.to_string()),
                    ("kd_max", p.kd_max.to_string()),
                    ("master_id", p.master_id.to_string()),
                ]),
            }
            let set = nth(&file, "joint", i);
            let keys: Vec<(String, String)> = keys
                .into_iter()
                .filter(|(k, _)| !set.is_some_and(|t| t.contains_key(*k)))
                .map(|(k, v)| (k.to_string(), v))
                .collect();
            if !keys.is_empty() {
                used.push(DefaultsUsed { table: format!("[[joint]] {}", j.name), keys });
            }
        }
        Ok((cfg, used))
    }

    /// Reads a TOML file and parses it with [`BridgeConfig::from_toml_str_with_defaults`].
    pub fn from_file_with_defaults(
        path: impl AsRef<std::path::Path>,
    ) -> Result<(Self, Vec<DefaultsUsed>), ConfigError> {
        Self::from_toml_str_with_defaults(&std::fs::read_to_string(path)?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{MasterConfig, SafetyConfig, DEFAULT_RATE_HZ};
    use rmc_can_fixtures::CIA402_AND_MIT as BASE;

    #[test]
    fn every_absent_key_is_named_with_the_value_used() {
        let (cfg, used) = BridgeConfig::from_toml_str_with_defaults(BASE).unwrap();
        assert_eq!(cfg, BridgeConfig::from_toml_str(BASE).unwrap());
        let master = used.iter().find(|d| d.table == "[master]").expect("[master] defaults");
        assert!(master.keys.contains(&("rate_hz".into(), DEFAULT_RATE_HZ.to_string())), "{master}");
        // every field of [master] and [safety] is listed when the tables are absent
        let fields = |v: toml::Value| v.as_table().map_or(0, toml::Table::len);
        assert_eq!(master.keys.len(), fields(toml::Value::try_from(MasterConfig::default()).unwrap()) + 2, "{master}");
        let safety = used.iter().find(|d| d.table == "[safety]").expect("[safety] defaults");
        assert_eq!(safety.keys.len(), fields(toml::Value::try_from(SafetyConfig::default()).unwrap()), "{safety}");
        let text = safety.to_string();
        assert!(
            text.starts_with("[safety]: abort_connection_option = 3,") && text.contains("stop = \"quick-stop\""),
            "{text}"
        );
        // setting a key removes it, and only it
        let t = format!("{BASE}\n[master]\nrate_hz = 500\n");
        let (_, used) = BridgeConfig::from_toml_str_with_defaults(&t).unwrap();
        let master = used.iter().find(|d| d.table == "[master]").unwrap();
        assert!(!master.keys.iter().any(|(k, _)| k == "rate_hz"), "{master}");
        assert!(master.keys.iter().any(|(k, v)| k == "heartbeat_timeout_ms" && v == "300"), "{master}");
        // the MIT joint `b` takes its reply range and gain ranges from defaults
        let b = used.iter().find(|d| d.table == "[[joint]] b").expect("joint b");
        assert!(b.keys.iter().any(|(k, v)| k == "kp_max" && v == "500"), "{b}");
    }
}
