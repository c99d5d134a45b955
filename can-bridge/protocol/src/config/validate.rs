//! Validation of a [`BridgeConfig`]: its own values, buses, node ids and CAN ids
//! ([`BridgeConfig::structural_problems`]), its coverage of the arm's movable joints, and the
//! bus-load plan of every bus ([`BridgeConfig::bus_loads`], checked against a limit).

use std::collections::BTreeMap;
use std::fmt;

use super::types::{BridgeConfig, JointConfig, JointProtocol, Protocol, MIN_CONSUMER_PERIODS};
use crate::busload::{self, BusLoad, Heartbeats, Stuffing};
use crate::cia402;
use crate::error::ConfigError;
use crate::frame::MAX_STANDARD_ID;

fn invalid(context: String, key: &'static str, value: impl fmt::Display, reason: &'static str) -> ConfigError {
    ConfigError::InvalidValue { context, key, value: value.to_string(), reason }
}

fn positive(out: &mut Vec<ConfigError>, context: &str, key: &'static str, v: f64) {
    if !(v.is_finite() && v > 0.0) {
        out.push(invalid(context.to_string(), key, v, "must be finite and > 0"));
    }
}

fn node_range(out: &mut Vec<ConfigError>, context: &str, key: &'static str, v: u8) {
    if !(1..=127).contains(&v) {
        out.push(invalid(context.to_string(), key, v, "must be in 1..=127"));
    }
}

impl BridgeConfig {
    /// Validates against the arm's movable (non-locked) joint names and the default bus-load
    /// limit ([`busload::DEFAULT_LIMIT`]); returns the first problem found.
    pub fn validate(&self, movable_joints: &[String]) -> Result<(), ConfigError> {
        match self.validate_all(movable_joints).into_iter().next() {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    /// Every problem found, in the order: values, buses, node ids, CAN id collisions, joint
    /// coverage, bus load (the bus load is checked only when nothing else is wrong).
    #[must_use]
    pub fn validate_all(&self, movable_joints: &[String]) -> Vec<ConfigError> {
        let mut out = self.structural_problems();
        self.coverage_problems(movable_joints, &mut out);
        if out.is_empty() {
            if let Err(e) = self.check_bus_load(busload::DEFAULT_LIMIT) {
                out.push(e);
            }
        }
        out
    }

    /// Problems that do not depend on the URDF: values, buses, duplicate joints and node ids,
    /// CAN id collisions.
    #[must_use]
    pub fn structural_problems(&self) -> Vec<ConfigError> {
        let mut out = Vec::new();
        self.master_and_safety_problems(&mut out);
        self.bus_problems(&mut out);
        for (i, j) in self.joints.iter().enumerate() {
            if self.joints[..i].iter().any(|o| o.name == j.name) {
                out.push(ConfigError::DuplicateJoint { joint: j.name.clone() });
            }
            if self.bus(&j.bus).is_none() {
                out.push(ConfigError::UnknownBus { joint: j.name.clone(), bus: j.bus.clone() });
            }
            joint_value_problems(j, &mut out);
        }
        for b in &self.buses {
            let on_bus: Vec<&JointConfig> = self.joints_on(&b.interface).collect();
            out.extend(duplicate_node_ids(&b.interface, &on_bus));
            out.extend(cob_id_collisions(&b.interface, &on_bus, self.master.node_id));
        }
        out
    }

    /// The bus-load plan of every bus (in `[[bus]]` order): its CiA 402 and MIT joints, the
    /// cyclic bits per cycle and the traffic with and without stuff bits (see [`busload`]).
    #[must_use]
    pub fn bus_loads(&self) -> Vec<BusLoad> {
        let rate = self.master.rate_hz;
        let hb = Heartbeats { master_ms: self.master.heartbeat_ms, drive_ms: self.master.drive_heartbeat_ms() };
        self.buses
            .iter()
            .map(|b| {
                let (mut cia, mut mit) = (0u32, 0u32);
                for j in self.joints_on(&b.interface) {
                    match j.protocol {
                        JointProtocol::Cia402(_) => cia += 1,
                        JointProtocol::Mit(_) => mit += 1,
                    }
                }
                BusLoad::new(&b.interface, b.bitrate, rate, hb, cia, mit)
            })
            .collect()
    }

    /// Plans every bus and refuses the configuration if one exceeds `limit` (fraction of its
    /// bitrate, worst-case stuffing), with advice on what to change.
    pub fn check_bus_load(&self, limit: f64) -> Result<Vec<BusLoad>, ConfigError> {
        let loads = self.bus_loads();
        for l in &loads {
            if l.load() <= limit {
                continue;
            }
            return Err(overload(l, limit));
        }
        Ok(loads)
    }

    /// `[master]` and `[safety]` values.
    fn master_and_safety_problems(&self, out: &mut Vec<ConfigError>) {
        node_range(out, "[master]", "node_id", self.master.node_id);
        if self.master.heartbeat_ms == 0 {
            out.push(invalid("[master]".into(), "heartbeat_ms", 0, "must be at least 1 ms"));
        }
        if !(1..=100_000).contains(&self.master.rate_hz) {
            out.push(invalid("[master]".into(), "rate_hz", self.master.rate_hz, "must be in 1..=100000 Hz"));
        }
        if self.master.drive_heartbeat_ms == Some(0) {
            out.push(invalid("[master]".into(), "drive_heartbeat_ms", 0, "must be at least 1 ms"));
        }
        let consumer = u32::from(self.master.heartbeat_consumer_ms());
        if self.master.heartbeat_ms > 0 && consumer < MIN_CONSUMER_PERIODS * u32::from(self.master.heartbeat_ms) {
            out.push(invalid(
                "[master]".into(),
                "heartbeat_timeout_ms",
                consumer,
                "must be at least 3 x heartbeat_ms (the drives' consumer time of the master's heartbeat)",
            ));
        }
        self.stop_option_problems(out);
        let s = &self.safety;
        if s.feedback_timeout_cycles == 0 {
            out.push(invalid("[safety]".into(), "feedback_timeout_cycles", 0, "must be at least 1"));
        }
        positive(out, "[safety]", "max_velocity", s.max_velocity);
        if !(s.soft_limit_margin.is_finite() && s.soft_limit_margin >= 0.0) {
            out.push(invalid("[safety]".into(), "soft_limit_margin", s.soft_limit_margin, "must be finite and >= 0"));
        }
    }

    /// The `[safety]` option codes written to the CiA 402 drives: every code that lets an axis
    /// coast (power stage off without a controlled stop) is refused (CiA 402 §8.4.1–8.4.5,
    /// CiA 301 0x1029).
    fn stop_option_problems(&self, out: &mut Vec<ConfigError>) {
        let s = &self.safety;
        let ctx = || "[safety]".to_string();
        match s.quick_stop_option {
            1..=8 => {}
            0 => out.push(invalid(
                ctx(),
                "quick_stop_option",
                0,
                "0 (disable drive function) lets the axis coast; use 1..=8 (e.g. 2, quick stop ramp)",
            )),
            v => out.push(invalid(
                ctx(),
                "quick_stop_option",
                v,
                "must be 1..=8 (manufacturer codes are refused: their reaction is unknown)",
            )),
        }
        match s.disable_operation_option {
            1 => {}
            0 => out.push(invalid(
                ctx(),
                "disable_operation_option",
                0,
                "0 (disable drive function) lets the axis coast; use 1 (slow down, then disable)",
            )),
            v => out.push(invalid(ctx(), "disable_operation_option", v, "must be 1 (slow down, then disable)")),
        }
        match s.fault_reaction_option {
            1..=4 => {}
            0 => out.push(invalid(
                ctx(),
                "fault_reaction_option",
                0,
                "0 (disable drive, motor free to rotate) lets the axis coast; use 1..=4 (e.g. 2, quick stop ramp)",
            )),
            v => out.push(invalid(ctx(), "fault_reaction_option", v, "must be 1..=4")),
        }
        match s.abort_connection_option {
            1 | 3 => {}
            0 => out.push(invalid(
                ctx(),
                "abort_connection_option",
                0,
                "0 (no action) keeps the last torque when the master is lost; use 3 (quick stop) or 1 (fault)",
            )),
            2 => out.push(invalid(
                ctx(),
                "abort_connection_option",
                2,
                "2 (disable voltage) lets the axis coast; use 3 (quick stop) or 1 (fault)",
            )),
            v => out.push(invalid(ctx(), "abort_connection_option", v, "must be 1 (fault) or 3 (quick stop)")),
        }
        if s.error_behaviour > 2 {
            out.push(invalid(
                ctx(),
                "error_behaviour",
                s.error_behaviour,
                "must be 0 (pre-operational), 1 (no state change) or 2 (stopped)",
            ));
        }
    }

    /// `[[bus]]` tables: at least one, no duplicate, interface names and bitrates.
    fn bus_problems(&self, out: &mut Vec<ConfigError>) {
        if self.buses.is_empty() {
            out.push(invalid("configuration".into(), "bus", "[]", "at least one [[bus]] is needed"));
        }
        for (i, b) in self.buses.iter().enumerate() {
            if self.buses[..i].iter().any(|o| o.interface == b.interface) {
                out.push(ConfigError::DuplicateBus { interface: b.interface.clone() });
            }
            if b.interface.is_empty() || b.interface.len() > 15 {
                out.push(invalid(
                    format!("bus `{}`", b.interface),
                    "interface",
                    &b.interface,
                    "must be 1 to 15 characters (IFNAMSIZ)",
                ));
            }
            if !(1..=1_000_000).contains(&b.bitrate) {
                out.push(invalid(
                    format!("bus `{}`", b.interface),
                    "bitrate",
                    b.bitrate,
                    "classic CAN runs at 1..=1000000 bit/s",
                ));
            }
        }
    }

    /// Every movable joint of the arm has a `[[joint]]`, and every `[[joint]]` is one.
    fn coverage_problems(&self, movable_joints: &[String], out: &mut Vec<ConfigError>) {
        let mut count: BTreeMap<&str, usize> = BTreeMap::new();
        for j in &self.joints {
            *count.entry(j.name.as_str()).or_default() += 1;
        }
        for m in movable_joints {
            if !count.contains_key(m.as_str()) {
                out.push(ConfigError::MissingJoint { joint: m.clone() });
            }
        }
        for j in &self.joints {
            if !movable_joints.iter().any(|m| m == &j.name) {
                out.push(ConfigError::UnknownJoint { joint: j.name.clone() });
            }
        }
    }
}

/// The values of one `[[joint]]`: node id, gear ratio, torque limit, protocol parameters.
fn joint_value_problems(j: &JointConfig, out: &mut Vec<ConfigError>) {
    let ctx = format!("joint `{}`", j.name);
    node_range(out, &ctx, "node_id", j.node_id);
    positive(out, &ctx, "gear_ratio", j.gear_ratio);
    positive(out, &ctx, "max_torque_nm", j.max_torque_nm);
    match j.protocol {
        JointProtocol::Cia402(p) => {
            if p.rated_torque_mnm == 0 {
                out.push(invalid(ctx.clone(), "rated_torque_mnm", 0, "must be > 0"));
            }
            positive(out, &ctx, "counts_per_rad", p.counts_per_rad);
            positive(out, &ctx, "velocity_counts_per_rad_s", p.velocity_counts_per_rad_s);
        }
        JointProtocol::Mit(p) => {
            for (key, v) in [
                ("p_max", p.p_max),
                ("v_max", p.v_max),
                ("t_max", p.t_max),
                ("t_max_reply", p.t_max_reply),
                ("kp_max", p.kp_max),
                ("kd_max", p.kd_max),
            ] {
                positive(out, &ctx, key, v);
            }
            if p.command_timeout_ms == Some(0) {
                out.push(invalid(ctx.clone(), "command_timeout_ms", 0, "must be at least 1 ms"));
            }
            if p.master_id > MAX_STANDARD_ID {
                out.push(invalid(ctx, "master_id", p.master_id, "must be an 11-bit CAN id (0..=0x7FF)"));
            }
        }
    }
}

/// Two joints of one bus with the same node id.
fn duplicate_node_ids(bus: &str, on_bus: &[&JointConfig]) -> Vec<ConfigError> {
    let mut out = Vec::new();
    for (i, j) in on_bus.iter().enumerate() {
        if let Some(o) = on_bus[..i].iter().find(|o| o.node_id == j.node_id) {
            out.push(ConfigError::DuplicateNodeId {
                bus: bus.to_string(),
                node_id: j.node_id,
                first: o.name.clone(),
                second: j.name.clone(),
            });
        }
    }
    out
}

fn mbit(bps: f64) -> String {
    format!("{:.3} Mbit/s", bps / 1e6)
}

/// The error for bus `l` loaded beyond `limit`, with what to change: how many joints of each
/// protocol fit, and the highest rate at which these do.
fn overload(l: &BusLoad, limit: f64) -> ConfigError {
    let hb = l.heartbeats;
    let mut joints = Vec::new();
    if l.cia402_joints > 0 {
        joints.push(format!("{} CiA 402 joint(s)", l.cia402_joints));
    }
    if l.mit_joints > 0 {
        joints.push(format!("{} MIT joint(s)", l.mit_joints));
    }
    let fit_cia = busload::max_joints(true, l.rate_hz, hb, l.bitrate, limit);
    let fit_mit = busload::max_joints(false, l.rate_hz, hb, l.bitrate, limit);
    let hb_bps = busload::heartbeat_bits_per_s(l.cia402_joints, hb, Stuffing::WorstCase);
    let max_rate = ((limit * f64::from(l.bitrate) - hb_bps) / f64::from(l.cycle_bits_worst)).floor().max(0.0);
    let advice = format!(
        "{} need {} worst case ({} without stuff bits) of {}; split them over more buses or put fewer joints on this bus \
         (at {} Hz one bus carries at most {} CiA 402 or {} MIT joints), or lower [master] rate_hz to at most {} Hz",
        joints.join(" and "),
        mbit(l.bits_per_s_worst),
        mbit(l.bits_per_s_nominal),
        mbit(f64::from(l.bitrate)),
        l.rate_hz,
        fit_cia,
        fit_mit,
        max_rate
    );
    ConfigError::BusOverloaded {
        bus: l.interface.clone(),
        load_percent: 100.0 * l.load(),
        limit_percent: 100.0 * limit,
        rate_hz: l.rate_hz,
        advice,
    }
}

/// CAN id collisions among the frames of the joints `on_bus` (and NMT/SYNC/master heartbeat
/// when a CiA 402 joint is there). MIT motors may share their reply (master) id.
fn cob_id_collisions(bus: &str, on_bus: &[&JointConfig], master_node: u8) -> Vec<ConfigError> {
    let mut users: Vec<(u16, String, bool)> = Vec::new(); // (id, user, is an MIT reply)
    if on_bus.iter().any(|j| j.protocol_kind() == Protocol::Cia402) {
        users.push((cia402::nmt::NMT_ID, "NMT".into(), false));
        users.push((cia402::nmt::SYNC_ID, "SYNC".into(), false));
        users.push((cia402::nmt::HEARTBEAT_BASE + u16::from(master_node), "the master's heartbeat".into(), false));
    }
    for (i, j) in on_bus.iter().enumerate() {
        if on_bus[..i].iter().any(|o| o.node_id == j.node_id) {
            continue; // reported as DuplicateNodeId
        }
        match j.protocol {
            JointProtocol::Cia402(_) => {
                for (id, what) in cia402::node_cob_ids(j.node_id) {
                    users.push((id, format!("{what} of `{}`", j.name), false));
                }
            }
            JointProtocol::Mit(p) => {
                users.push((u16::from(j.node_id), format!("MIT command of `{}`", j.name), false));
                users.push((p.master_id, format!("MIT reply (master_id) of `{}`", j.name), true));
            }
        }
    }
    users.sort_by_key(|u| u.0);
    let mut out = Vec::new();
    for w in users.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        if a.0 == b.0 && !(a.2 && b.2) {
            out.push(ConfigError::CobIdCollision {
                bus: bus.to_string(),
                id: u32::from(a.0),
                first: a.1.clone(),
                second: b.1.clone(),
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use rmc_can_fixtures::{names, CIA402_AND_MIT as BASE};

    #[test]
    fn validation_errors_name_joints() {
        let c = BridgeConfig::from_toml_str(BASE).unwrap();
        assert!(
            matches!(c.validate(&names(&["a", "b", "c"])), Err(ConfigError::MissingJoint { joint }) if joint == "c")
        );
        assert!(matches!(c.validate(&names(&["a"])), Err(ConfigError::UnknownJoint { joint }) if joint == "b"));

        let t = BASE.replace("bus = \"can0\"\nprotocol = \"mit\"", "bus = \"can9\"\nprotocol = \"mit\"");
        let c = BridgeConfig::from_toml_str(&t).unwrap();
        assert!(
            matches!(c.validate(&names(&["a", "b"])), Err(ConfigError::UnknownBus { joint, bus }) if joint == "b" && bus == "can9")
        );

        let t = BASE.replace("node_id = 2", "node_id = 1");
        let c = BridgeConfig::from_toml_str(&t).unwrap();
        let e = c.validate(&names(&["a", "b"])).unwrap_err();
        assert!(
            matches!(&e, ConfigError::DuplicateNodeId { node_id: 1, first, second, .. } if first == "a" && second == "b"),
            "{e}"
        );

        let t = BASE.replace("name = \"b\"", "name = \"a\"");
        let c = BridgeConfig::from_toml_str(&t).unwrap();
        assert!(matches!(c.validate(&names(&["a"])), Err(ConfigError::DuplicateJoint { joint }) if joint == "a"));

        // MIT master id 0 on a bus with CiA 402: collides with NMT.
        let t = BASE.replace("master_id = 0x7F", "master_id = 0");
        let c = BridgeConfig::from_toml_str(&t).unwrap();
        let e = c.validate(&names(&["a", "b"])).unwrap_err();
        assert!(matches!(&e, ConfigError::CobIdCollision { id: 0, .. }), "{e}");

        let t = BASE.replace("gear_ratio = 100", "gear_ratio = -1");
        let c = BridgeConfig::from_toml_str(&t).unwrap();
        let e = c.validate(&names(&["a", "b"])).unwrap_err();
        assert!(e.to_string().contains("joint `a`") && e.to_string().contains("gear_ratio"), "{e}");

        let t = format!("{BASE}\n[[bus]]\ninterface = \"can0\"\n");
        let c = BridgeConfig::from_toml_str(&t).unwrap();
        assert!(matches!(c.validate(&names(&["a", "b"])), Err(ConfigError::DuplicateBus { .. })));
    }

    #[test]
    fn coasting_stop_codes_are_refused() {
        // every code of each object: allowed exactly when it stops the axis under control
        let cases: [(&str, i32, &[i32]); 5] = [
            ("quick_stop_option", 9, &[1, 2, 3, 4, 5, 6, 7, 8]),
            ("disable_operation_option", 2, &[1]),
            ("fault_reaction_option", 5, &[1, 2, 3, 4]),
            ("abort_connection_option", 4, &[1, 3]),
            ("error_behaviour", 3, &[0, 1, 2]),
        ];
        for (key, max, allowed) in cases {
            for v in -1..=max {
                if key == "error_behaviour" && v < 0 {
                    continue;
                }
                let t = format!("{BASE}\n[safety]\n{key} = {v}\n");
                let c = BridgeConfig::from_toml_str(&t).unwrap();
                let p = c.structural_problems();
                let refused = p.iter().any(|e| e.to_string().contains(key));
                assert_eq!(refused, !allowed.contains(&v), "{key} = {v}: {p:?}");
                if v == 0 && refused {
                    let m = p[0].to_string();
                    assert!(m.contains("coast") || m.contains("no action"), "{m}");
                }
            }
        }
    }

    #[test]
    fn heartbeat_keys() {
        let c = BridgeConfig::from_toml_str(BASE).unwrap();
        assert_eq!((c.master.drive_heartbeat_ms(), c.master.heartbeat_consumer_ms()), (100, 300));
        let t = format!("{BASE}\n[master]\nheartbeat_ms = 50\ndrive_heartbeat_ms = 20\nheartbeat_timeout_ms = 149\n");
        let c = BridgeConfig::from_toml_str(&t).unwrap();
        assert_eq!(c.master.drive_heartbeat_ms(), 20);
        let e = c.validate(&names(&["a", "b"])).unwrap_err();
        assert!(e.to_string().contains("heartbeat_timeout_ms") && e.to_string().contains("3 x"), "{e}");
        let c = BridgeConfig::from_toml_str(&t.replace("149", "150")).unwrap();
        c.validate(&names(&["a", "b"])).unwrap();
        let t = BASE.replace("master_id = 0x7F", "master_id = 0x7F\ncommand_timeout_ms = 0");
        let e = BridgeConfig::from_toml_str(&t).unwrap().validate(&names(&["a", "b"])).unwrap_err();
        assert!(e.to_string().contains("command_timeout_ms"), "{e}");
        let t = BASE.replace("rated_torque_mnm = 1000", "rated_torque_mnm = 1000\ncommand_timeout_ms = 5");
        assert!(matches!(
            BridgeConfig::from_toml_str(&t),
            Err(ConfigError::ForbiddenKey { key: "command_timeout_ms", .. })
        ));
    }

    #[test]
    fn mit_motors_may_share_a_master_id() {
        let t = format!(
            "{BASE}\n[[joint]]\nname = \"c\"\nbus = \"can0\"\nprotocol = \"mit\"\nnode_id = 3\nmax_torque_nm = 5.0\np_max = 12.5\nv_max = 50\nt_max = 18\nmaster_id = 0x7F\n"
        );
        let c = BridgeConfig::from_toml_str(&t).unwrap();
        assert!(c.structural_problems().is_empty(), "{:?}", c.structural_problems());
    }

    #[test]
    fn overload_message_says_what_to_change() {
        let cfg = BridgeConfig::from_toml_str(&rmc_can_fixtures::cia402_joints_on_one_bus(6)).unwrap();
        let e = cfg.check_bus_load(busload::DEFAULT_LIMIT).unwrap_err();
        let m = e.to_string();
        assert!(matches!(e, ConfigError::BusOverloaded { .. }));
        for needle in
            ["can0", "6 CiA 402", "2.010", "1.665", "split", "fewer joints", "at most 2 CiA 402", "rate_hz", "396 Hz"]
        {
            assert!(m.contains(needle), "`{needle}` missing in: {m}");
        }
        let names: Vec<String> = (1..=6).map(|i| format!("j{i}")).collect();
        assert!(matches!(cfg.validate(&names), Err(ConfigError::BusOverloaded { .. })));
        let l = &cfg.bus_loads()[0];
        assert!(l.load() > 2.0 && l.load_nominal() > 1.6);
    }
}
