//! Parsing the TOML text into [`BridgeConfig`]: unknown keys are errors (with the line), keys
//! of the other protocol are refused and required ones named, per joint.

use serde::Deserialize;

use super::types::{
    BridgeConfig, BusConfig, Cia402Params, Direction, JointConfig, JointProtocol, MasterConfig, MitParams, Protocol,
    SafetyConfig,
};
use crate::error::ConfigError;

/// Default MIT Kp range upper end, N·m/rad.
pub const DEFAULT_KP_MAX: f64 = 500.0;
/// Default MIT Kd range upper end, N·m·s/rad.
pub const DEFAULT_KD_MAX: f64 = 5.0;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawConfig {
    #[serde(default)]
    bus: Vec<BusConfig>,
    #[serde(default)]
    joint: Vec<RawJoint>,
    #[serde(default)]
    master: MasterConfig,
    #[serde(default)]
    safety: SafetyConfig,
    /// The drive simulator's `[[fault]]` tables: not the bridge's, skipped.
    #[serde(default, rename = "fault")]
    _simulator_faults: serde::de::IgnoredAny,
}

fn default_gear() -> f64 {
    1.0
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawJoint {
    name: String,
    bus: String,
    protocol: Protocol,
    node_id: u8,
    #[serde(default = "default_gear")]
    gear_ratio: f64,
    #[serde(default)]
    direction: Direction,
    #[serde(default)]
    offset_counts: i32,
    max_torque_nm: f64,
    rated_torque_mnm: Option<u32>,
    counts_per_rad: Option<f64>,
    velocity_counts_per_rad_s: Option<f64>,
    p_max: Option<f64>,
    v_max: Option<f64>,
    t_max: Option<f64>,
    t_max_reply: Option<f64>,
    kp_max: Option<f64>,
    kd_max: Option<f64>,
    master_id: Option<u16>,
    command_timeout_ms: Option<u32>,
}

impl RawJoint {
    fn into_joint(self) -> Result<JointConfig, ConfigError> {
        let joint = self.name.clone();
        let protocol = self.protocol.name();
        let missing = |key| ConfigError::MissingKey { joint: joint.clone(), protocol, key };
        let forbid = |key: &'static str, present: bool| {
            if present {
                Err(ConfigError::ForbiddenKey { joint: joint.clone(), protocol, key })
            } else {
                Ok(())
            }
        };
        let params = match self.protocol {
            Protocol::Cia402 => {
                forbid("p_max", self.p_max.is_some())?;
                forbid("v_max", self.v_max.is_some())?;
                forbid("t_max", self.t_max.is_some())?;
                forbid("t_max_reply", self.t_max_reply.is_some())?;
                forbid("kp_max", self.kp_max.is_some())?;
                forbid("kd_max", self.kd_max.is_some())?;
                forbid("master_id", self.master_id.is_some())?;
                forbid("command_timeout_ms", self.command_timeout_ms.is_some())?;
                let counts_per_rad = self.counts_per_rad.ok_or_else(|| missing("counts_per_rad"))?;
                JointProtocol::Cia402(Cia402Params {
                    rated_torque_mnm: self.rated_torque_mnm.ok_or_else(|| missing("rated_torque_mnm"))?,
                    counts_per_rad,
                    velocity_counts_per_rad_s: self.velocity_counts_per_rad_s.unwrap_or(counts_per_rad),
                })
            }
            Protocol::Mit => {
                forbid("rated_torque_mnm", self.rated_torque_mnm.is_some())?;
                forbid("counts_per_rad", self.counts_per_rad.is_some())?;
                forbid("velocity_counts_per_rad_s", self.velocity_counts_per_rad_s.is_some())?;
                let t_max = self.t_max.ok_or_else(|| missing("t_max"))?;
                JointProtocol::Mit(MitParams {
                    p_max: self.p_max.ok_or_else(|| missing("p_max"))?,
                    v_max: self.v_max.ok_or_else(|| missing("v_max"))?,
                    t_max,
                    t_max_reply: self.t_max_reply.unwrap_or(t_max),
                    kp_max: self.kp_max.unwrap_or(DEFAULT_KP_MAX),
                    kd_max: self.kd_max.unwrap_or(DEFAULT_KD_MAX),
                    master_id: self.master_id.unwrap_or(0),
                    command_timeout_ms: self.command_timeout_ms,
                })
            }
        };
        Ok(JointConfig {
            name: self.name,
            bus: self.bus,
            node_id: self.node_id,
            gear_ratio: self.gear_ratio,
            direction: self.direction,
            offset_counts: self.offset_counts,
            max_torque_nm: self.max_torque_nm,
            protocol: params,
        })
    }
}

impl BridgeConfig {
    /// Parses a TOML text. Unknown keys, keys of the other protocol and missing required keys
    /// are errors that name the key (and joint). Does not run [`BridgeConfig::validate`].
    pub fn from_toml_str(text: &str) -> Result<Self, ConfigError> {
        let raw: RawConfig = toml::from_str(text)?;
        let joints = raw.joint.into_iter().map(RawJoint::into_joint).collect::<Result<Vec<_>, ConfigError>>()?;
        Ok(Self { buses: raw.bus, joints, master: raw.master, safety: raw.safety })
    }

    /// Reads and parses a TOML file.
    pub fn from_file(path: impl AsRef<std::path::Path>) -> Result<Self, ConfigError> {
        Self::from_toml_str(&std::fs::read_to_string(path)?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rmc_can_fixtures::{names, CIA402_AND_MIT as BASE};

    #[test]
    fn parses_with_defaults() {
        let c = BridgeConfig::from_toml_str(BASE).unwrap();
        assert_eq!(c.buses[0].bitrate, 1_000_000);
        assert_eq!(c.master, MasterConfig::default());
        assert_eq!(c.safety, SafetyConfig::default());
        let a = &c.joints[0];
        assert_eq!(a.direction, Direction::Positive);
        assert_eq!(a.cia402_scaling().unwrap().velocity_counts_per_rad_s, 20000.0);
        let JointProtocol::Mit(p) = c.joints[1].protocol else { panic!() };
        assert_eq!((p.t_max_reply, p.kp_max, p.kd_max, p.master_id), (18.0, 500.0, 5.0, 0x7F));
        assert_eq!(c.joints[1].gear_ratio, 1.0);
        c.validate(&names(&["a", "b"])).unwrap();
    }

    #[test]
    fn protocol_keys_required_and_forbidden() {
        let t = BASE.replace("counts_per_rad = 20000.0", "");
        let e = BridgeConfig::from_toml_str(&t).unwrap_err();
        assert!(matches!(&e, ConfigError::MissingKey { joint, key: "counts_per_rad", .. } if joint == "a"), "{e}");
        let t = BASE.replace("rated_torque_mnm = 1000", "rated_torque_mnm = 1000\nmaster_id = 3");
        let e = BridgeConfig::from_toml_str(&t).unwrap_err();
        assert!(matches!(&e, ConfigError::ForbiddenKey { joint, key: "master_id", .. } if joint == "a"), "{e}");
        let t = BASE.replace("t_max = 18", "t_max = 18\ncounts_per_rad = 3.0");
        let e = BridgeConfig::from_toml_str(&t).unwrap_err();
        assert!(e.to_string().contains("counts_per_rad") && e.to_string().contains("`b`"), "{e}");
        let t = BASE.replace("p_max = 12.5", "");
        assert!(matches!(BridgeConfig::from_toml_str(&t), Err(ConfigError::MissingKey { key: "p_max", .. })));
    }

    #[test]
    fn unknown_keys_and_bad_enums() {
        let t = BASE.replace("gear_ratio = 100", "gear_ratio = 100\ngear = 3");
        let e = BridgeConfig::from_toml_str(&t).unwrap_err();
        assert!(e.to_string().contains("gear"), "{e}");
        let t = BASE.replace("gear_ratio = 100", "direction = 2");
        let e = BridgeConfig::from_toml_str(&t).unwrap_err();
        assert!(e.to_string().contains("direction"), "{e}");
        let t = format!("{BASE}\n[safety]\nstop = \"brake\"\n");
        assert!(BridgeConfig::from_toml_str(&t).is_err());
        let t = format!("{BASE}\n[master]\nrate = 5\n");
        assert!(BridgeConfig::from_toml_str(&t).unwrap_err().to_string().contains("rate"));
    }

    #[test]
    fn the_simulators_fault_tables_are_skipped() {
        let t = format!("{BASE}\n[[fault]]\nnode = 9\nkind = \"boom\"\nat = 2\n");
        let c = BridgeConfig::from_toml_str(&t).unwrap();
        assert_eq!(c, BridgeConfig::from_toml_str(BASE).unwrap());
        c.validate(&names(&["a", "b"])).unwrap();
    }
}
