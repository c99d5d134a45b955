//! The example configurations are valid, within the bus-load limit, and the committed DBC of
//! `examples/bridge.toml` is exactly what the generator writes.

use rmc_can::{busload, dbc, BridgeConfig, ConfigError, Protocol};
use rmc_can_fixtures::{names, EXAMPLES_DIR as DIR, PANDA_JOINTS, UR5_JOINTS};

fn panda_joints() -> Vec<String> {
    names(&PANDA_JOINTS)
}

#[test]
fn committed_bridge_dbc_is_regenerated_byte_for_byte() {
    let cfg = BridgeConfig::from_file(format!("{DIR}/bridge.toml")).unwrap();
    let generated = dbc::generate(&cfg).unwrap();
    let committed = std::fs::read_to_string(format!("{DIR}/bridge.dbc")).unwrap();
    assert!(generated == committed, "examples/bridge.dbc is stale: regenerate it with\n  cargo run -p rmc-can --example encode_frames -- can-bridge/examples/bridge.toml --dbc can-bridge/examples/bridge.dbc");
    assert!(generated.is_ascii());
}

#[test]
fn panda_example_is_valid_and_fits() {
    let cfg = BridgeConfig::from_file(format!("{DIR}/bridge.toml")).unwrap();
    cfg.validate(&panda_joints()).unwrap();
    let loads = cfg.check_bus_load(busload::DEFAULT_LIMIT).unwrap();
    assert_eq!(loads.len(), 4);
    for l in &loads {
        assert!(l.load() <= 0.8, "{}: {}", l.interface, l.load());
    }
    assert!((loads[0].load() - 0.70695).abs() < 1e-4, "{}", loads[0].load());
    assert_eq!(cfg.joints.iter().filter(|j| j.protocol_kind() == Protocol::Cia402).count(), 4);
    // Missing a joint of the URDF is refused, naming it.
    let mut more = panda_joints();
    more.push("panda_finger_joint1".into());
    assert!(matches!(cfg.validate(&more), Err(ConfigError::MissingJoint { joint }) if joint == "panda_finger_joint1"));
    // All seven as CiA 402 on one bus: refused with advice.
    let one_bus = rmc_can_fixtures::PANDA_BRIDGE.replace("bus = \"can1\"", "bus = \"can0\"");
    let cfg = BridgeConfig::from_toml_str(&one_bus).unwrap();
    let e = cfg.validate(&panda_joints()).unwrap_err();
    assert!(matches!(e, ConfigError::BusOverloaded { .. }), "{e}");
    assert!(e.to_string().contains("split"), "{e}");
}

#[test]
fn ur5_example_is_valid_and_fits() {
    let cfg = BridgeConfig::from_file(format!("{DIR}/ur5.toml")).unwrap();
    let ur5 = names(&UR5_JOINTS);
    cfg.validate(&ur5).unwrap();
    assert_eq!(cfg.master.rate_hz, 500);
    for l in cfg.check_bus_load(busload::DEFAULT_LIMIT).unwrap() {
        assert!(l.load() < 0.6, "{}", l.load());
    }
    assert!(cfg.validate(&panda_joints()).is_err());
    let text = dbc::generate(&cfg).unwrap();
    assert!(text.contains("BO_ 385 shoulder_pan_joint_TPDO1: 4 shoulder_pan_joint"));
    assert!(text.contains("BA_ \"GenMsgCycleTime\" BO_ 128 2;"), "SYNC every 2 ms at 500 Hz");
    for bus in ["can0", "can1"] {
        let one = dbc::generate_for_bus(&cfg, bus).unwrap();
        assert!(one.contains("BO_ 0 NMT: 2 Master"));
    }
}

#[test]
fn dbc_signals_have_units_and_joint_scaling() {
    let cfg = BridgeConfig::from_file(format!("{DIR}/bridge.toml")).unwrap();
    let msgs = dbc::messages(&cfg).unwrap();
    let t = msgs.iter().find(|m| m.name == "panda_joint2_RPDO1").unwrap();
    let tq = t.signals.iter().find(|s| s.name == "TargetTorque").unwrap();
    // direction −1, gear 100, rated 450 mN·m: −0.045 N·m per per-mille step
    assert!((tq.factor + 0.045).abs() < 1e-15 && tq.unit == "Nm" && tq.field.signed);
    let p = msgs.iter().find(|m| m.name == "panda_joint2_TPDO2").unwrap();
    let pos = &p.signals[0];
    let s = cfg.joints[1].cia402_scaling().unwrap();
    assert!((pos.factor + s.position_step_rad()).abs() < 1e-18);
    assert!((pos.offset - 131072.0 * s.position_step_rad()).abs() < 1e-12);
    assert_eq!(pos.unit, "rad");
    let text = dbc::generate(&cfg).unwrap();
    assert!(text.contains("BO_TX_BU_ 127 : panda_joint5,panda_joint6,panda_joint7;"));
    assert!(text.contains(" SG_ MotorId M : 0|8@1+"));
    assert!(text.contains(" SG_ Velocity : 23|12@0+"));
    assert!(text.contains(" SG_ Kp : 27|12@0+"));
    assert!(text.contains(" SG_ Kd : 47|12@0+"));
    assert!(text.contains(" SG_ Torque : 51|12@0+"));
    assert!(text.contains(" SG_ panda_joint7_Torque m7 : 35|12@0+"));
}

#[test]
fn drive_and_master_heartbeats_keep_their_own_periods_in_the_dbc_and_the_plan() {
    let same = rmc_can_fixtures::PANDA_BRIDGE;
    let text = same.replace("drive_heartbeat_ms = 100", "drive_heartbeat_ms = 20");
    assert_ne!(text, same, "the example sets drive_heartbeat_ms");
    let cfg = BridgeConfig::from_toml_str(&text).unwrap();
    assert_eq!((cfg.master.heartbeat_ms, cfg.master.drive_heartbeat_ms()), (100, 20));
    let msgs = dbc::messages(&cfg).unwrap();
    let cycle = |name: &str| msgs.iter().find(|m| m.name == name).unwrap_or_else(|| panic!("{name}")).cycle_ms;
    assert_eq!(cycle("Master_Heartbeat"), 100, "the master's own period");
    for j in 1..=4 {
        assert_eq!(cycle(&format!("panda_joint{j}_Heartbeat")), 20, "joint {j}: the drives' period (0x1017)");
    }
    // the rest of the DBC is the example's: only the drives' heartbeat cycle times differ
    let base = dbc::generate(&BridgeConfig::from_toml_str(same).unwrap()).unwrap();
    let fast = dbc::generate(&cfg).unwrap();
    let differing: Vec<(&str, &str)> = base.lines().zip(fast.lines()).filter(|(a, b)| a != b).collect();
    assert_eq!(base.lines().count(), fast.lines().count());
    assert_eq!(differing.len(), 4, "{differing:#?}");
    assert!(differing.iter().all(|(a, b)| a.contains(" 100;") && b.contains(" 20;")), "{differing:#?}");
    // The plan counts each drive's heartbeat 5× as often, the master's as before: on can0 (two
    // CiA 402 drives) 2 · 65 bit · (1/0.02 − 1/0.1) s⁻¹ = 5.2 kbit/s more (worst case); can3 (MIT
    // only) carries no heartbeats.
    let before = BridgeConfig::from_toml_str(same).unwrap().bus_loads();
    let after = cfg.bus_loads();
    let more = after[0].bits_per_s_worst - before[0].bits_per_s_worst;
    assert!((more - 5200.0).abs() < 1e-6, "{more} bit/s (f64 rounding only)");
    assert_eq!(after[3].bits_per_s_worst, before[3].bits_per_s_worst);
    assert_eq!(after[0].heartbeats, busload::Heartbeats { master_ms: 100, drive_ms: 20 });
}
