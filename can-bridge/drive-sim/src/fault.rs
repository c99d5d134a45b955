//! Fault injection for the drive simulator: `[[fault]]` tables and the CLI form
//! `NODE:KIND@T[:ARG]` (e.g. `3:emcy@2.5:0x2310`, `2:drop@1:10`, `1:silent@0.5`).
//!
//! ```toml
//! [[fault]]          # in the bridge configuration file; the bridge skips these tables
//! node = 3
//! kind = "emcy"      # see the table below
//! at = 2.5           # s after start (simulated time)
//! arg = 0x2310
//! ```
//!
//! `T` is the time after start in seconds of simulated time (a suffix `s` or `ms` is accepted);
//! `ARG` is an integer (decimal or `0x` hex) whose meaning depends on the kind. Each fault acts
//! from the first cycle at which simulated time reaches `T`; durations are simulated time too.
//! This is the one table of the fault kinds: [`FaultKind`] has one variant per row, named as
//! the row.
//!
//! | kind        | ARG | effect | acts on |
//! |-------------|-----|--------|---------|
//! | `drop`      | frame count, default 1 | the node's next ARG frames are not sent | transmit side (`tx_faults.rs`) |
//! | `delay`     | ms, required | every later frame is held back ARG ms (released at the first cycle at or after its due time, so delays round up to whole periods) | transmit side |
//! | `silent`    | ms, default for ever | nothing is sent for ARG ms; the node keeps receiving and running | transmit side |
//! | `wrong-dlc` | DLC 0..=8, default one less than correct | the next feedback frame (TPDO1, MIT reply) is sent with DLC ARG, truncated or zero-padded | transmit side |
//! | `frozen`    | ms, default for ever | the feedback values (position, velocity, torque) stop changing; the statusword stays live | transmit side |
//! | `emcy`      | error code, required (0x2310 over-current, 0x4200 temperature, ...) | EMCY with this code, the drive enters fault (CiA 402 only) | the node ([`crate::cia402_node`]) |
//! | `reboot`    | ms off line, default [`DEFAULT_REBOOT_OFFLINE_MS`] | power lost: torque off (the brake applies after its engage delay), every object back to its default; the node is deaf and mute for ARG ms, then sends its boot-up frame and is NMT pre-operational, state machine from the start (MIT: out of motor mode, zero offset back to the configured one, no replies while off line) | the node ([`crate::cia402_node`], [`crate::mit_node`]) |

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// Default time a rebooting node stays silent before its boot-up frame, ms.
pub const DEFAULT_REBOOT_OFFLINE_MS: u32 = 200;

/// Kind names as written in TOML and on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FaultKindName {
    /// `drop`
    Drop,
    /// `delay`
    Delay,
    /// `silent`
    Silent,
    /// `emcy`
    Emcy,
    /// `reboot`
    Reboot,
    /// `wrong-dlc`
    WrongDlc,
    /// `frozen`
    Frozen,
}

impl FaultKindName {
    /// All kinds.
    pub const ALL: [Self; 7] =
        [Self::Drop, Self::Delay, Self::Silent, Self::Emcy, Self::Reboot, Self::WrongDlc, Self::Frozen];

    /// The name.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::Drop => "drop",
            Self::Delay => "delay",
            Self::Silent => "silent",
            Self::Emcy => "emcy",
            Self::Reboot => "reboot",
            Self::WrongDlc => "wrong-dlc",
            Self::Frozen => "frozen",
        }
    }

    fn parse(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == s)
    }
}

/// A fault kind (one row of the table in the module documentation) with its ARG.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FaultKind {
    /// Drop the next `count` frames.
    Drop {
        /// Frames to drop.
        count: u32,
    },
    /// Delay every frame by `delay_ms`.
    Delay {
        /// Delay, ms.
        delay_ms: u32,
    },
    /// Send nothing for `duration_ms` (`None` = for ever).
    Silent {
        /// Duration, ms.
        duration_ms: Option<u32>,
    },
    /// Send an EMCY with `code` and enter fault.
    Emcy {
        /// CiA 301/402 error code.
        code: u16,
    },
    /// Reboot: silent for `offline_ms` (`None` = [`DEFAULT_REBOOT_OFFLINE_MS`]), then boot-up
    /// frame, pre-operational, state machine from the start.
    Reboot {
        /// Time off line, ms.
        offline_ms: Option<u32>,
    },
    /// Send the next feedback frame with DLC `dlc` (`None` = one less than correct).
    WrongDlc {
        /// DLC to use.
        dlc: Option<u8>,
    },
    /// Freeze the feedback values for `duration_ms` (`None` = for ever).
    Frozen {
        /// Duration, ms.
        duration_ms: Option<u32>,
    },
}

impl FaultKind {
    /// The kind's name.
    #[must_use]
    pub const fn name(&self) -> FaultKindName {
        match self {
            Self::Drop { .. } => FaultKindName::Drop,
            Self::Delay { .. } => FaultKindName::Delay,
            Self::Silent { .. } => FaultKindName::Silent,
            Self::Emcy { .. } => FaultKindName::Emcy,
            Self::Reboot { .. } => FaultKindName::Reboot,
            Self::WrongDlc { .. } => FaultKindName::WrongDlc,
            Self::Frozen { .. } => FaultKindName::Frozen,
        }
    }

    /// The argument as written (`None` where absent).
    #[must_use]
    pub fn arg(&self) -> Option<i64> {
        match *self {
            Self::Drop { count } => Some(i64::from(count)),
            Self::Delay { delay_ms } => Some(i64::from(delay_ms)),
            Self::Silent { duration_ms } | Self::Frozen { duration_ms } => duration_ms.map(i64::from),
            Self::Reboot { offline_ms } => offline_ms.map(i64::from),
            Self::Emcy { code } => Some(i64::from(code)),
            Self::WrongDlc { dlc } => dlc.map(i64::from),
        }
    }
}

/// One scheduled fault.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaultSpec {
    /// Node id of the affected drive (on every bus where it exists).
    pub node: u8,
    /// Time after start, s.
    pub at_s: f64,
    /// What happens.
    pub kind: FaultKind,
}

fn bad(spec: &str, reason: impl Into<String>) -> Error {
    Error::InvalidFault { spec: spec.to_string(), reason: reason.into() }
}

fn parse_int(s: &str) -> Option<i64> {
    let s = s.trim();
    let (neg, body) = match s.strip_prefix('-') {
        Some(b) => (true, b),
        None => (false, s),
    };
    let v = match body.strip_prefix("0x").or_else(|| body.strip_prefix("0X")) {
        Some(h) => i64::from_str_radix(&h.replace('_', ""), 16).ok()?,
        None => body.replace('_', "").parse::<i64>().ok()?,
    };
    Some(if neg { -v } else { v })
}

fn parse_time(s: &str) -> Option<f64> {
    let s = s.trim();
    let (num, scale) = if let Some(n) = s.strip_suffix("ms") {
        (n, 1e-3)
    } else if let Some(n) = s.strip_suffix('s') {
        (n, 1.0)
    } else {
        (s, 1.0)
    };
    num.trim().parse::<f64>().ok().map(|t| t * scale)
}

impl FaultSpec {
    /// Builds a fault from the `[[fault]]` fields, checking the argument per kind.
    pub fn from_parts(node: u8, kind: FaultKindName, at_s: f64, arg: Option<i64>) -> Result<Self> {
        let shown = match arg {
            Some(a) => format!("{node}:{}@{at_s}:{a}", kind.name()),
            None => format!("{node}:{}@{at_s}", kind.name()),
        };
        if !(at_s.is_finite() && at_s >= 0.0) {
            return Err(bad(&shown, "time must be finite and >= 0 s"));
        }
        if !(1..=127).contains(&node) {
            return Err(bad(&shown, "node must be in 1..=127"));
        }
        let u32_arg = |what: &str| -> Result<Option<u32>> {
            match arg {
                None => Ok(None),
                Some(a) => {
                    u32::try_from(a).map(Some).map_err(|_| bad(&shown, format!("{what} must be in 0..=4294967295")))
                }
            }
        };
        let kind = match kind {
            FaultKindName::Drop => FaultKind::Drop { count: u32_arg("frame count")?.unwrap_or(1) },
            FaultKindName::Delay => FaultKind::Delay {
                delay_ms: u32_arg("delay")?.ok_or_else(|| bad(&shown, "delay needs ARG = delay in ms"))?,
            },
            FaultKindName::Silent => FaultKind::Silent { duration_ms: u32_arg("duration")? },
            FaultKindName::Frozen => FaultKind::Frozen { duration_ms: u32_arg("duration")? },
            FaultKindName::Emcy => {
                let a = arg.ok_or_else(|| bad(&shown, "emcy needs ARG = error code, e.g. 0x2310"))?;
                let code = u16::try_from(a).map_err(|_| bad(&shown, "error code must be in 0..=0xFFFF"))?;
                FaultKind::Emcy { code }
            }
            FaultKindName::Reboot => FaultKind::Reboot { offline_ms: u32_arg("time off line")? },
            FaultKindName::WrongDlc => FaultKind::WrongDlc {
                dlc: match arg {
                    None => None,
                    Some(a) if (0..=8).contains(&a) => Some(a as u8),
                    Some(_) => return Err(bad(&shown, "DLC must be in 0..=8")),
                },
            },
        };
        Ok(Self { node, at_s, kind })
    }

    /// Parses the CLI form `NODE:KIND@T[:ARG]`.
    pub fn parse(spec: &str) -> Result<Self> {
        let (node, rest) = spec.split_once(':').ok_or_else(|| bad(spec, "expected NODE:KIND@T[:ARG]"))?;
        let node = parse_int(node)
            .and_then(|n| u8::try_from(n).ok())
            .ok_or_else(|| bad(spec, "NODE must be a node id 1..=127"))?;
        let (kind, rest) = rest.split_once('@').ok_or_else(|| bad(spec, "expected @T after KIND"))?;
        let kind = FaultKindName::parse(kind.trim()).ok_or_else(|| {
            let names: Vec<&str> = FaultKindName::ALL.iter().map(|k| k.name()).collect();
            bad(spec, format!("unknown KIND `{kind}`, expected one of {}", names.join(", ")))
        })?;
        let (t, arg) = match rest.split_once(':') {
            Some((t, a)) => (t, Some(parse_int(a).ok_or_else(|| bad(spec, format!("ARG `{a}` is not an integer")))?)),
            None => (rest, None),
        };
        let at_s = parse_time(t).ok_or_else(|| bad(spec, format!("T `{t}` is not a time in s")))?;
        Self::from_parts(node, kind, at_s, arg).map_err(|e| match e {
            Error::InvalidFault { reason, .. } => bad(spec, reason),
            e => e,
        })
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFault {
    node: u8,
    kind: FaultKindName,
    at: f64,
    arg: Option<i64>,
}

/// The simulator's part of a configuration file; the bridge's tables are not looked at.
#[derive(Debug, Deserialize)]
struct FaultTables {
    #[serde(default)]
    fault: Vec<RawFault>,
}

impl FaultSpec {
    /// The `[[fault]]` tables of a configuration file's text, in file order.
    pub fn from_toml_tables(text: &str) -> Result<Vec<Self>> {
        let tables: FaultTables =
            toml::from_str(text).map_err(|e| Error::ConfigFile(rmc_can::ConfigError::Parse(e)))?;
        tables.fault.into_iter().map(|f| Self::from_parts(f.node, f.kind, f.at, f.arg)).collect()
    }
}

impl std::str::FromStr for FaultSpec {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        Self::parse(s)
    }
}

impl fmt::Display for FaultSpec {
    /// The CLI form; `emcy` codes in hex.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}@{}", self.node, self.kind.name().name(), self.at_s)?;
        match (self.kind, self.kind.arg()) {
            (FaultKind::Emcy { code }, _) => write!(f, ":0x{code:04X}"),
            (_, Some(a)) => write!(f, ":{a}"),
            (_, None) => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cli_forms() {
        let f = FaultSpec::parse("3:emcy@2.5:0x2310").unwrap();
        assert_eq!(f, FaultSpec { node: 3, at_s: 2.5, kind: FaultKind::Emcy { code: 0x2310 } });
        assert_eq!(f.to_string(), "3:emcy@2.5:0x2310");
        assert_eq!(FaultSpec::parse("2:drop@1").unwrap().kind, FaultKind::Drop { count: 1 });
        assert_eq!(FaultSpec::parse("2:drop@1:10").unwrap().kind, FaultKind::Drop { count: 10 });
        assert_eq!(FaultSpec::parse("1:silent@500ms").unwrap().at_s, 0.5);
        assert_eq!(FaultSpec::parse("1:silent@2s:300").unwrap().kind, FaultKind::Silent { duration_ms: Some(300) });
        assert_eq!(FaultSpec::parse("1:reboot@0").unwrap().kind, FaultKind::Reboot { offline_ms: None });
        assert_eq!(FaultSpec::parse("1:reboot@0:50").unwrap().kind, FaultKind::Reboot { offline_ms: Some(50) });
        assert_eq!(FaultSpec::parse("1:wrong-dlc@1:3").unwrap().kind, FaultKind::WrongDlc { dlc: Some(3) });
        assert_eq!(FaultSpec::parse("1:frozen@1").unwrap().kind, FaultKind::Frozen { duration_ms: None });
        assert_eq!(FaultSpec::parse("4:delay@1:5").unwrap().kind, FaultKind::Delay { delay_ms: 5 });
    }

    #[test]
    fn cli_errors_say_why() {
        for (s, why) in [
            ("3emcy@2", "NODE:KIND"),
            ("3:emcy2", "@T"),
            ("3:boom@2", "unknown KIND"),
            ("3:emcy@2", "needs ARG"),
            ("3:emcy@x:1", "not a time"),
            ("3:emcy@1:0x10000", "0..=0xFFFF"),
            ("3:reboot@1:-1", "time off line"),
            ("3:delay@1", "delay"),
            ("3:wrong-dlc@1:9", "DLC"),
            ("0:reboot@1", "1..=127"),
            ("3:drop@-1", "time"),
        ] {
            let e = FaultSpec::parse(s).unwrap_err();
            assert!(e.to_string().contains(why), "{s}: {e}");
        }
    }

    #[test]
    fn fault_tables() {
        let t = "[[bus]]\ninterface = \"can0\"\n[[fault]]\nnode = 1\nkind = \"emcy\"\nat = 2\narg = 0x2310\n";
        let f = FaultSpec::from_toml_tables(t).unwrap();
        assert_eq!(f[0].kind, FaultKind::Emcy { code: 0x2310 });
        assert_eq!(f[0].at_s, 2.0);
        let t = "[[fault]]\nnode = 1\nkind = \"emcy\"\nat = 2\n";
        assert!(matches!(FaultSpec::from_toml_tables(t), Err(Error::InvalidFault { .. })));
        let t = "[[fault]]\nnode = 1\nkind = \"emcy\"\nat = 2\nwhen = 3\n";
        let e = FaultSpec::from_toml_tables(t).unwrap_err().to_string();
        assert!(e.starts_with("configuration: TOML parse error") && e.contains("when"), "{e}");
    }

    #[test]
    fn display_round_trips() {
        for s in
            ["1:drop@0.25:4", "2:silent@3", "5:emcy@1:0x4200", "7:wrong-dlc@0.001", "1:frozen@2:100", "3:reboot@10"]
        {
            let f = FaultSpec::parse(s).unwrap();
            assert_eq!(FaultSpec::parse(&f.to_string()).unwrap(), f, "{s}");
        }
    }
}
