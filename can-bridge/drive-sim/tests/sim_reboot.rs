//! Drives that lose power or are reset: the `reboot` fault mid-run (torque off, brake, silent
//! for its time, then boot-up, pre-operational, defaults restored, PDOs only after NMT start),
//! for a CiA 402 drive and an MIT motor; NMT reset node / reset communication while enabled.

mod common;

use common::*;
use rmc_can::cia402::{NmtCommand, NodeState, SdoData};
use rmc_can::mit::{MitCommand, MitSpecial};
use rmc_can::BridgeConfig;
use rmc_drive_sim::{EventKind, FaultSpec, SimOptions, StopCause, StopReaction};

fn with_faults(cfg: &str, faults: &[&str]) -> Bench {
    let cfg = BridgeConfig::from_toml_str(cfg).unwrap();
    let opts =
        SimOptions { faults: faults.iter().map(|f| FaultSpec::parse(f).unwrap()).collect(), ..SimOptions::default() };
    let mut b = Bench::from_config(&planar2(), &cfg, opts);
    b.recv(0);
    b
}

#[test]
fn a_cia402_drive_reboots_mid_run() {
    let mut b = with_faults(PLANAR_CIA, &["1:reboot@0.100:150"]);
    b.sdo_write(0, 1, 0x605A, 0, SdoData::i16(6)).unwrap();
    b.sdo_write(0, 1, 0x1A00, 0, SdoData::u8(0)).unwrap_err(); // valid PDO: refused, mapping kept
    b.enable(0, &[1, 2]);
    while b.sim.cycles() < 99 {
        b.cycle(0, &[(1, 0x0F, 800), (2, 0x0F, 0)]);
    }
    assert!(!b.braked("joint1") && b.sim.drive("joint1").unwrap().sample.qd.abs() > 0.1, "moving");
    // Cycle 100: power lost. Nothing from node 1 for 150 ms; the brake holds from 130 on.
    let mut silent = 0;
    let mut braked_at = None;
    while b.sim.cycles() < 249 {
        let f = b.cycle(0, &[(1, 0x0F, 800), (2, 0x0F, 0)]);
        assert!(f.0.iter().all(|fr| rmc_can::frame::raw_id(fr.id()) & 0x7F != 1), "cycle {}", b.sim.cycles());
        silent += 1;
        if braked_at.is_none() && b.braked("joint1") {
            braked_at = Some(b.sim.cycles());
        }
    }
    assert_eq!(silent, 150);
    assert_eq!(braked_at, Some(130), "engage delay 30 ms after the power loss");
    let f = b.cycle(0, &[(1, 0x0F, 800), (2, 0x0F, 0)]);
    assert_eq!((b.sim.cycles(), f.heartbeats(1)), (250, vec![NodeState::BootUp]), "boot-up at 250 ms");
    assert_eq!(f.with_id(0x700 + 1)[0].data(), &[0x00]);
    // Pre-operational: SYNC gives no PDO; defaults restored.
    let f = b.cycle(0, &[(1, 0x0F, 800), (2, 0x0F, 0)]);
    assert!(f.tpdo1(1).is_none() && f.tpdo1(2).is_some());
    assert_eq!(b.sdo_read(0, 1, 0x605A, 0).unwrap().to_i16().unwrap(), 2, "0x605A back to its default");
    assert_eq!(b.sdo_read(0, 1, 0x6060, 0).unwrap().to_i8().unwrap(), 0);
    let want = [
        EventKind::FaultInjected { spec: FaultSpec::parse("1:reboot@0.1:150").unwrap() },
        EventKind::StopReaction { cause: StopCause::PowerLoss, reaction: StopReaction::Coast },
    ];
    let got: Vec<&EventKind> = b.events.iter().filter(|e| e.node == 1).map(|e| &e.kind).collect();
    for w in &want {
        assert!(got.contains(&w), "{w:?} in {got:?}");
    }
    assert!(got.contains(&&EventKind::Rebooted { offline_ms: 150 }));
    assert!(b.enable(0, &[1]) <= 4, "can be brought up again");
}

#[test]
fn an_mit_motor_reboots_mid_run() {
    let cfg = BridgeConfig::from_toml_str(PLANAR_MIXED).unwrap();
    let r = cfg.joint("joint2").unwrap().mit_ranges().unwrap();
    let opts = SimOptions { faults: vec![FaultSpec::parse("2:reboot@0.010:20").unwrap()], ..SimOptions::default() };
    let mut b = Bench::from_config(&planar2(), &cfg, opts);
    b.recv(0);
    b.mit(1, special(MitSpecial::EnterMotorMode, 2), 2, 0x7E, &r);
    let mut replies = Vec::new();
    for _ in 0..40 {
        let (rep, _) = b.mit(1, mit_cmd(MitCommand::default(), 2, &r), 2, 0x7E, &r);
        replies.push(rep.len());
        b.cycle(0, &[]);
    }
    // Cycles 1..=9 answered, then 20 ms without any reply, then answered again.
    let silent: Vec<usize> = (0..40).filter(|&k| replies[k] == 0).collect();
    assert_eq!(silent.len(), 20, "{replies:?}");
    assert!(silent.windows(2).all(|w| w[1] == w[0] + 1), "{replies:?}");
    match b.view("joint2") {
        rmc_drive_sim::DriveView::Mit { motor_mode, .. } => assert!(!motor_mode, "out of motor mode after the reboot"),
        v => panic!("{v:?}"),
    }
    assert!(b.braked("joint2"));
}

#[test]
fn nmt_resets_while_enabled_boot_up_and_stop_the_power_stage() {
    let mut b = with_faults(PLANAR_CIA, &[]);
    b.enable(0, &[1, 2]);
    b.sdo_write(0, 1, 0x1029, 1, SdoData::u8(2)).unwrap();
    b.sdo_write(0, 1, 0x6007, 0, SdoData::i16(2)).unwrap();
    b.nmt(0, NmtCommand::ResetCommunication, 1);
    let f = b.recv(0);
    assert_eq!((f.heartbeats(1), f.with_id(0x701)[0].data()), (vec![NodeState::BootUp], &[0u8][..]));
    // The abort connection reaction (0x6007 = 2: disable voltage) ran, then 0x1029 came back to 1
    // (communication object) while 0x6007 (application object) stayed.
    let r: Vec<_> = b
        .events
        .iter()
        .filter(|e| e.node == 1)
        .filter_map(|e| match e.kind {
            EventKind::StopReaction { cause, reaction } => Some((cause, reaction)),
            _ => None,
        })
        .collect();
    assert_eq!(r, vec![(StopCause::ConnectionAbort, StopReaction::Coast)]);
    assert_eq!(b.sdo_read(0, 1, 0x1029, 1).unwrap().to_u8().unwrap(), 1);
    assert_eq!(b.sdo_read(0, 1, 0x6007, 0).unwrap().to_i16().unwrap(), 2);
    // Reset node of the enabled node 2: power loss, boot-up, everything back to defaults.
    b.nmt(0, NmtCommand::ResetNode, 2);
    assert_eq!(b.recv(0).heartbeats(2), vec![NodeState::BootUp]);
    let lost = b.events.iter().any(|e| {
        e.node == 2 && e.kind == EventKind::StopReaction { cause: StopCause::PowerLoss, reaction: StopReaction::Coast }
    });
    assert!(lost);
    b.sync(0);
    assert!(b.recv(0).is_empty(), "pre-operational: no PDOs");
}
