//! Fault injection in simulated time: drop, delay, silent, EMCY (fault, edge-triggered reset),
//! reboot, wrong DLC, frozen feedback — from `[[fault]]` tables and from the CLI form.

mod common;

use common::*;
use rmc_can::cia402::{Emcy, NodeState, ObjectAddress, SdoData, SdoRequest, Tpdo1};
use rmc_can::mit::{MitCommand, MitSpecial};
use rmc_can::{BridgeConfig, CodecError};
use rmc_drive_sim::{FaultSpec, SimConfig, SimOptions};

/// The planar CiA 402 bench with faults in the CLI form.
fn bench(faults: &[&str]) -> Bench {
    bench_with(faults, SimOptions::default())
}

/// The same with other options.
fn bench_with(faults: &[&str], opts: SimOptions) -> Bench {
    let cfg = BridgeConfig::from_toml_str(PLANAR_CIA).unwrap();
    let opts = SimOptions { faults: faults.iter().map(|f| FaultSpec::parse(f).unwrap()).collect(), ..opts };
    let mut b = Bench::from_config(&planar2(), &cfg, opts);
    b.recv(0);
    b
}

/// Runs the enabled nodes up to (and including) cycle `n` (time n ms).
fn run_to(b: &mut Bench, n: u64) -> Vec<Frames> {
    let mut v = Vec::new();
    while b.sim.cycles() < n {
        v.push(b.cycle(0, &[(1, 0x0F, 0), (2, 0x0F, 0)]));
    }
    v
}

#[test]
fn drop_removes_exactly_the_next_frames() {
    let mut b = bench(&["1:drop@10ms:3"]);
    b.enable(0, &[1, 2]);
    run_to(&mut b, 9);
    let f10 = b.cycle(0, &[(1, 0x0F, 0), (2, 0x0F, 0)]);
    let f11 = b.cycle(0, &[(1, 0x0F, 0), (2, 0x0F, 0)]);
    let f12 = b.cycle(0, &[(1, 0x0F, 0), (2, 0x0F, 0)]);
    assert_eq!(f10.ids(), vec![0x182, 0x282], "TPDO1 + TPDO2 of node 1 dropped");
    assert_eq!(f11.ids(), vec![0x281, 0x182, 0x282], "its next TPDO1 dropped");
    assert_eq!(f12.ids(), vec![0x181, 0x281, 0x182, 0x282]);
    assert_eq!(b.sim.drive("joint1").unwrap().suppressed, 3);
    assert!(b.events_text().iter().any(|e| e.contains("fault 1:drop@0.01:3 injected")));
}

#[test]
fn delay_holds_frames_back_in_simulated_time() {
    let mut b = bench(&["1:delay@0.010:3"]);
    b.enable(0, &[1, 2]);
    run_to(&mut b, 9);
    let mut q_at = std::collections::BTreeMap::new();
    for n in 10..=20u64 {
        let f = b.cycle(0, &[(1, 0x0F, 500), (2, 0x0F, 0)]);
        q_at.insert(n, b.sim.drive("joint1").unwrap().sample.q);
        assert!(f.tpdo1(2).is_some(), "node 2 on time");
        if n < 13 {
            assert!(f.tpdo1(1).is_none(), "cycle {n}");
        } else {
            // The frames of cycle n − 3 arrive before nothing else of node 1.
            let p = f.tpdo2(1).unwrap();
            let s = BridgeConfig::from_toml_str(PLANAR_CIA).unwrap().joints[0].cia402_scaling().unwrap();
            let q = s.counts_to_rad(p.position_actual);
            assert!((q - q_at[&(n - 3)]).abs() <= s.position_step_rad(), "cycle {n}");
            assert_eq!(f.with_id(0x181).len(), 1);
        }
    }
    // An SDO answer waits for the cycles too.
    b.send(0, SdoRequest::Read { address: ObjectAddress::new(0x6041, 0) }.encode(1).unwrap());
    assert!(b.recv(0).with_id(0x581).is_empty());
    let got: Vec<usize> = (0..3)
        .map(|_| {
            let next = b.sim.cycles() + 1;
            run_to(&mut b, next)[0].with_id(0x581).len()
        })
        .collect();
    assert_eq!(got, vec![0, 0, 1]);
}

#[test]
fn silent_node_keeps_running_and_speaks_again() {
    let mut b = bench(&["2:silent@5ms:10"]);
    b.enable(0, &[1, 2]);
    b.sdo_write(0, 2, 0x1017, 0, SdoData::u16(1)).unwrap();
    run_to(&mut b, 4);
    for n in 5..15 {
        // The master disables node 2 while it is silent: it still obeys.
        let f = b.cycle(0, &[(1, 0x0F, 0), (2, 0x06, 0)]);
        assert!(f.with_id(0x182).is_empty() && f.heartbeats(2).is_empty(), "cycle {n}: {:?}", f.ids());
        assert!(f.tpdo1(1).is_some());
    }
    let f = b.cycle(0, &[(1, 0x0F, 0), (2, 0x06, 0)]);
    assert_eq!(seen(f.tpdo1(2).unwrap().statusword), Seen::Ready);
    assert_eq!(f.heartbeats(2), vec![NodeState::Operational]);
}

#[test]
fn emcy_faults_need_an_edge_triggered_reset() {
    let mut b = bench(&["1:emcy@10ms:0x2310", "2:emcy@10ms:0x4200"]);
    b.enable(0, &[1, 2]);
    run_to(&mut b, 7);
    // Node 2's master holds bit 7 high from before the fault: no edge, no reset.
    run_to(&mut b, 7);
    b.cycle(0, &[(1, 0x0F, 0), (2, 0x80, 0)]);
    b.cycle(0, &[(1, 0x0F, 0), (2, 0x80, 0)]);
    let f10 = b.cycle(0, &[(1, 0x0F, 0), (2, 0x80, 0)]);
    assert_eq!(b.sim.cycles(), 10);
    let e1 = f10.emcys(1);
    let e2 = f10.emcys(2);
    assert_eq!((e1.len(), e1[0].error_code, e1[0].error_register), (1, Emcy::OVER_CURRENT, 0x03));
    assert_eq!((e2[0].error_code, e2[0].error_register), (Emcy::TEMPERATURE, 0x09));
    assert_eq!(seen(f10.tpdo1(1).unwrap().statusword), Seen::FaultReaction);
    assert!(b.braked("joint1") && b.braked("joint2"));
    for _ in 0..4 {
        let f = b.cycle(0, &[(1, 0x0F, 0), (2, 0x80, 0)]);
        assert_eq!(seen(f.tpdo1(1).unwrap().statusword), Seen::Fault);
        assert_eq!(seen(f.tpdo1(2).unwrap().statusword), Seen::Fault);
    }
    assert_eq!(b.sdo_read(0, 1, 0x603F, 0).unwrap().to_u16().unwrap(), 0x2310);
    assert_eq!(b.sdo_read(0, 1, 0x1001, 0).unwrap().to_u8().unwrap(), 0x03);
    // Rising edges: node 1 from 0x0F, node 2 after a 0x00.
    let f = b.cycle(0, &[(1, 0x80, 0), (2, 0x00, 0)]);
    assert_eq!(seen(f.tpdo1(1).unwrap().statusword), Seen::SwitchOnDisabled);
    assert_eq!(seen(f.tpdo1(2).unwrap().statusword), Seen::Fault);
    let reset = f.emcys(1);
    assert!(reset.len() == 1 && reset[0].is_reset() && reset[0].error_register == 0);
    let f = b.cycle(0, &[(1, 0x80, 0), (2, 0x80, 0)]);
    assert_eq!(seen(f.tpdo1(2).unwrap().statusword), Seen::SwitchOnDisabled);
    assert_eq!(b.sdo_read(0, 1, 0x603F, 0).unwrap().to_u16().unwrap(), 0);
    assert!(b.enable(0, &[1, 2]) <= 4, "enabled again after the reset");
}

#[test]
fn reboot_sends_boot_up_and_starts_over() {
    let mut b = bench(&["1:reboot@0.01"]);
    b.enable(0, &[1, 2]);
    b.sdo_write(0, 1, 0x1017, 0, SdoData::u16(5)).unwrap();
    run_to(&mut b, 9);
    // Off line for the default 200 ms: deaf (no SDO answer) and mute (no PDO, no heartbeat).
    while b.sim.cycles() < 209 {
        let f = b.cycle(0, &[(1, 0x0F, 0), (2, 0x0F, 0)]);
        assert!(f.with_id(0x181).is_empty() && f.with_id(0x701).is_empty(), "cycle {}", b.sim.cycles());
        assert!(f.tpdo1(2).is_some(), "node 2 unaffected");
    }
    assert!(b.sdo_read(0, 1, 0x6041, 0).unwrap_err().contains("no SDO response"));
    assert!(b.braked("joint1"), "power lost: the brake holds after its engage delay");
    let f = b.cycle(0, &[(1, 0x0F, 0), (2, 0x0F, 0)]);
    assert_eq!(b.sim.cycles(), 210);
    assert_eq!(f.heartbeats(1), vec![NodeState::BootUp], "boot-up 200 ms after the reboot");
    assert!(f.tpdo1(1).is_none(), "pre-operational after the reboot");
    assert_eq!(b.sdo_read(0, 1, 0x1017, 0).unwrap().to_u16().unwrap(), 0);
    assert_eq!(b.sdo_read(0, 1, 0x6060, 0).unwrap().to_i8().unwrap(), 0);
    assert_eq!(
        seen(rmc_can::cia402::Statusword(b.sdo_read(0, 1, 0x6041, 0).unwrap().to_u16().unwrap())),
        Seen::SwitchOnDisabled
    );
    let log = b.events_text().join("\n");
    assert!(log.contains("node 1 (joint1): rebooted (off line for 200 ms)"), "{log}");
    assert!(log.contains("node 1 (joint1): power loss: coast"), "{log}");
    assert!(b.enable(0, &[1]) <= 4);
    // With ARG 0 the boot-up comes at once.
    let mut b = bench(&["2:reboot@0.005:0"]);
    b.enable(0, &[1, 2]);
    let f = b.cycle(0, &[(1, 0x0F, 0), (2, 0x0F, 0)]);
    assert_eq!((b.sim.cycles(), f.heartbeats(2)), (5, vec![NodeState::BootUp]));
}

#[test]
fn wrong_dlc_hits_the_next_feedback_frame_once() {
    let mut b = bench(&["1:wrong-dlc@10ms", "2:wrong-dlc@10ms:6"]);
    b.enable(0, &[1, 2]);
    run_to(&mut b, 9);
    let f = b.cycle(0, &[(1, 0x0F, 0), (2, 0x0F, 0)]);
    let t1 = f.with_id(0x181);
    assert_eq!(t1[0].data().len(), 3);
    assert!(matches!(Tpdo1::decode(1, &t1[0]), Err(CodecError::WrongDlc { dlc: 3, .. })));
    assert_eq!(f.with_id(0x182)[0].data().len(), 6);
    assert!(f.tpdo2(1).is_some() && f.tpdo2(2).is_some());
    let f = b.cycle(0, &[(1, 0x0F, 0), (2, 0x0F, 0)]);
    assert!(f.tpdo1(1).is_some() && f.tpdo1(2).is_some());
    // MIT: the next reply is one byte short (5 < 6).
    let cfg = BridgeConfig::from_toml_str(PLANAR_MIXED).unwrap();
    let opts = SimOptions { faults: vec![FaultSpec::parse("2:wrong-dlc@0").unwrap()], ..SimOptions::default() };
    let r = cfg.joint("joint2").unwrap().mit_ranges().unwrap();
    let mut b = Bench::from_config(&planar2(), &cfg, opts);
    b.send(1, special(MitSpecial::EnterMotorMode, 2));
    assert_eq!(b.recv(1).with_id(0x7E)[0].data().len(), 5);
    let (rep, _) = b.mit(1, mit_cmd(MitCommand::default(), 2, &r), 2, 0x7E, &r);
    assert_eq!(rep.len(), 1);
}

#[test]
fn frozen_feedback_stops_changing_while_the_statusword_lives() {
    // No brake delays: the joint moves from the first enabled cycle.
    let no_delay = SimOptions { brake_release_ms: 0.0, brake_engage_ms: 0.0, ..SimOptions::default() };
    let mut b = bench_with(&["1:frozen@0.010:20"], no_delay);
    b.enable(0, &[1, 2]);
    run_to(&mut b, 9);
    let mut frozen = None;
    for n in 10..30 {
        let cw = if n < 20 { 0x0F } else { 0x06 };
        let f = b.cycle(0, &[(1, cw, 1000), (2, 0x0F, 0)]);
        let p = f.tpdo2(1).unwrap();
        let t = f.tpdo1(1).unwrap();
        let v = (p.position_actual, p.velocity_actual, t.torque_actual);
        assert_eq!(*frozen.get_or_insert(v), v, "cycle {n}");
        if n >= 20 {
            assert_eq!(seen(t.statusword), Seen::Ready, "statusword is live");
        }
    }
    let f = b.cycle(0, &[(1, 0x06, 0), (2, 0x0F, 0)]);
    let p = f.tpdo2(1).unwrap();
    assert_ne!(p.position_actual, frozen.unwrap().0, "the arm moved under 1000 ‰ meanwhile");
}

#[test]
fn silent_from_time_zero_swallows_the_boot_up() {
    let file =
        SimConfig::from_toml_str(&format!("{PLANAR_CIA}\n[[fault]]\nnode = 2\nkind = \"silent\"\nat = 0\n")).unwrap();
    let mut faults = file.faults;
    faults.push(FaultSpec::parse("1:drop@0:0").unwrap());
    let opts = SimOptions { faults, ..SimOptions::default() };
    let mut b = Bench::from_config(&planar2(), &file.bridge, opts);
    assert_eq!(b.recv(0).ids(), vec![0x701]);
    assert!(b.sdo_read(0, 2, 0x6041, 0).is_err(), "node 2 never answers");
}
