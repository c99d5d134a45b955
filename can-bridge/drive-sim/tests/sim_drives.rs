//! The simulated drives' protocols, against the independent test master of `common/mod.rs` on
//! the in-memory bus: CiA 301 NMT / SDO / PDO / heartbeat behaviour, the CiA 402 state machine
//! and CST timing, MIT replies, modes, zero and timeout, how cycles advance (SYNC, MIT rounds,
//! several buses), the I/O loop, and robustness against arbitrary frames.

mod common;

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use common::*;
use embedded_can::{Frame, StandardId};
use proptest::prelude::*;
use rmc_can::cia402::{sdo, Emcy, NmtCommand, NodeState, SdoData, Statusword};
use rmc_can::mit::{MitCommand, MitReply, MitSpecial};
use rmc_can::transport::{Event, MemoryBus, Transport};
use rmc_can::{BridgeConfig, ClassicFrame};
use rmc_drive_sim::runner::{self, RunOptions};
use rmc_drive_sim::{DriveSim, DriveView, EventKind, SimOptions};

fn cia() -> Bench {
    Bench::new(&planar2(), PLANAR_CIA, SimOptions::default())
}

#[test]
fn boot_up_sdo_in_pre_operational_and_nmt_states() {
    let mut b = cia();
    // Boot-up of both nodes, nothing else.
    let f = b.recv(0);
    assert_eq!(f.ids(), vec![0x701, 0x702]);
    assert_eq!(f.heartbeats(1), vec![NodeState::BootUp]);
    // SDO in pre-operational.
    assert_eq!(b.sdo_read(0, 1, 0x6076, 0).unwrap().to_u32().unwrap(), 1000);
    assert_eq!(b.sdo_read(0, 2, 0x6076, 0).unwrap().to_u32().unwrap(), 500);
    assert_eq!(b.sdo_read(0, 1, 0x1000, 0).unwrap().to_u32().unwrap(), 0x0002_0192);
    let sw = Statusword(b.sdo_read(0, 1, 0x6041, 0).unwrap().to_u16().unwrap());
    assert_eq!((sw.0, seen(sw)), (0x0240, Seen::SwitchOnDisabled));
    b.sdo_write(0, 1, 0x6060, 0, SdoData::i8(10)).unwrap();
    assert_eq!(b.sdo_read(0, 1, 0x6061, 0).unwrap().to_i8().unwrap(), 10, "0x6061 echoes 0x6060");
    let e = b.sdo_write(0, 1, 0x6060, 0, SdoData::i8(1)).unwrap_err();
    assert!(e.contains("0x06090030"), "{e}");
    let e = b.sdo_write(0, 1, 0x6041, 0, SdoData::u16(0)).unwrap_err();
    assert!(e.contains("0x06010002"), "{e}");
    let e = b.sdo_read(0, 1, 0x2000, 0).unwrap_err();
    assert!(e.contains("0x06020000"), "{e}");
    // A segmented upload request is refused with 0x05040001.
    b.send(0, ClassicFrame::standard(0x601, &[0x60, 0, 0x10, 0, 0, 0, 0, 0]).unwrap());
    let r = b.recv(0).with_id(0x581);
    assert_eq!(r.len(), 1);
    assert_eq!(r[0].data(), &[0x80, 0x00, 0x10, 0x00, 0x01, 0x00, 0x04, 0x05]);
    // SYNC in pre-operational: time advances, no PDO.
    b.sync(0);
    assert!(b.recv(0).is_empty(), "no TPDO in pre-operational");
    assert_eq!(b.sim.cycles(), 1);
    // Start node 1 only.
    b.nmt(0, NmtCommand::Start, 1);
    b.sync(0);
    let f = b.recv(0);
    assert_eq!(f.ids(), vec![0x181, 0x281], "only the started node sends PDOs");
    b.nmt(0, NmtCommand::Start, 0);
    b.sync(0);
    assert_eq!(b.recv(0).ids(), vec![0x181, 0x281, 0x182, 0x282]);
    // Stopped: no SDO, no PDO, heartbeats go on with state 0x04.
    b.sdo_write(0, 2, 0x1017, 0, SdoData::u16(3)).unwrap();
    b.nmt(0, NmtCommand::Stop, 2);
    assert!(b.sdo_read(0, 2, 0x1017, 0).unwrap_err().contains("no SDO response"));
    let mut hb = Vec::new();
    for _ in 0..6 {
        b.sync(0);
        let f = b.recv(0);
        assert!(f.tpdo1(2).is_none());
        hb.extend(f.heartbeats(2));
    }
    assert_eq!(hb, vec![NodeState::Stopped, NodeState::Stopped]);
    // Pre-operational again: SDO yes, PDO no.
    b.nmt(0, NmtCommand::EnterPreOperational, 2);
    assert_eq!(b.sdo_read(0, 2, 0x1017, 0).unwrap().to_u16().unwrap(), 3);
    b.sync(0);
    assert!(b.recv(0).tpdo1(2).is_none());
    // Reset node: boot-up, application objects back to their defaults.
    b.sdo_write(0, 2, 0x6060, 0, SdoData::i8(10)).unwrap();
    b.nmt(0, NmtCommand::ResetNode, 2);
    assert_eq!(b.recv(0).heartbeats(2), vec![NodeState::BootUp]);
    assert_eq!(b.sdo_read(0, 2, 0x1017, 0).unwrap().to_u16().unwrap(), 0);
    assert_eq!(b.sdo_read(0, 2, 0x6060, 0).unwrap().to_i8().unwrap(), 0);
    // Reset communication: boot-up, heartbeat objects reset, 0x6060 kept.
    b.sdo_write(0, 1, 0x1017, 0, SdoData::u16(50)).unwrap();
    b.nmt(0, NmtCommand::ResetCommunication, 1);
    assert_eq!(b.recv(0).heartbeats(1), vec![NodeState::BootUp]);
    assert_eq!(b.sdo_read(0, 1, 0x1017, 0).unwrap().to_u16().unwrap(), 0);
    assert_eq!(b.sdo_read(0, 1, 0x6060, 0).unwrap().to_i8().unwrap(), 10);
    let log = b.events_text().join("\n");
    assert!(log.contains("can0 node 1 (joint1): boot-up sent"), "{log}");
    assert!(log.contains("NMT pre-operational -> operational"), "{log}");
    assert!(log.contains("NMT operational -> stopped"), "{log}");
}

#[test]
fn enable_sequence_brake_and_quick_stop() {
    let mut b = cia();
    assert!(b.braked("joint1") && b.braked("joint2"), "brakes applied at power-on");
    assert_eq!(b.enable(0, &[1, 2]), 4, "SOD, ready, switched on, enabled: one cycle each");
    let enabled_at = b.sim.cycles();
    // The brakes let go 50 ms (the default release delay) after operation enabled.
    while b.sim.cycles() < enabled_at + 49 {
        b.cycle(0, &[(1, 0x0F, 0), (2, 0x0F, 0)]);
        assert!(b.braked("joint1") && b.braked("joint2"), "cycle {}", b.sim.cycles());
    }
    let f = b.cycle(0, &[(1, 0x0F, 0), (2, 0x0F, 0)]);
    assert!(!b.braked("joint1") && !b.braked("joint2"), "released after 50 ms");
    assert_eq!(f.tpdo1(1).unwrap().statusword.0, 0x1237);
    match b.view("joint1") {
        DriveView::Cia402 { od, .. } => assert_eq!(od.get(0x6061, 0), Some(10)),
        v => panic!("{v:?}"),
    }
    // Quick stop (controlword 0x02, option 2): the drive's quick stop ramp brings the joint to
    // rest with the brake released, then applies the brake, holds 30 ms (the engage delay)
    // with the motor, and only then switches off: switch on disabled with the brake holding.
    let mut in_qs = 0;
    loop {
        let f = b.cycle(0, &[(1, 0x02, 0), (2, 0x0F, 0)]);
        match seen(f.tpdo1(1).unwrap().statusword) {
            Seen::QuickStop => in_qs += 1,
            Seen::SwitchOnDisabled => break,
            s => panic!("{s:?}"),
        }
        assert!(in_qs <= 200, "quick stop never ended");
    }
    assert!(b.braked("joint1"), "the brake holds when the quick stop ends");
    assert!(in_qs >= 30, "{in_qs} cycles in quick stop: at least the engage delay");
    assert!(b.sim.drive("joint1").unwrap().sample.qd.abs() < 0.01);
    assert_eq!(seen(b.cycle(0, &[(2, 0x0F, 0)]).tpdo1(2).unwrap().statusword), Seen::Enabled);
    // Only CST (10) is accepted as mode of operation.
    let e = b.sdo_write(0, 2, 0x6060, 0, SdoData::i8(8)).unwrap_err();
    assert!(e.contains("0x06090030"), "{e}");
    let log = b.events_text().join("\n");
    assert!(log.contains("node 1 (joint1): quick stop (0x605A): quick stop ramp"), "{log}");
}

#[test]
fn torque_is_applied_at_the_next_sync_and_clamped() {
    let opts = SimOptions { torque_lag_s: 0.0, ..SimOptions::default() };
    let mut b = Bench::new(&planar2(), PLANAR_CIA, opts);
    b.enable(0, &[1]);
    let mut seen_torque = Vec::new();
    for t in [500i16, 500, -200, -200, 3000, 3000] {
        let f = b.cycle(0, &[(1, 0x0F, t)]);
        seen_torque.push(f.tpdo1(1).unwrap().torque_actual);
    }
    // One cycle of latency; 3000 ‰ clamped to 0x6072 = 100 N·m / 0.05 N·m = 2000 ‰.
    assert_eq!(seen_torque, vec![0, 500, 500, -200, -200, 2000]);
    b.sdo_write(0, 1, 0x6072, 0, SdoData::u16(400)).unwrap();
    b.cycle(0, &[(1, 0x0F, 3000)]);
    assert_eq!(b.cycle(0, &[(1, 0x0F, 3000)]).tpdo1(1).unwrap().torque_actual, 400);
    // A new rated torque changes the unit: 2000 mN·m → 0.1 N·m per ‰, the limit 100 N·m is
    // then 1000 ‰ of the new unit (0x6072 stays 400).
    b.sdo_write(0, 1, 0x6076, 0, SdoData::u32(2000)).unwrap();
    b.cycle(0, &[(1, 0x0F, 300)]);
    let f = b.cycle(0, &[(1, 0x0F, 300)]);
    assert_eq!(f.tpdo1(1).unwrap().torque_actual, 300);
    let tau = b.sim.drive("joint1").unwrap().sample.tau;
    assert!((tau - 30.0).abs() < 1e-9, "{tau}");
}

#[test]
fn feedback_is_the_state_at_sync_in_encoder_counts() {
    let mut b = cia();
    b.enable(0, &[1, 2]);
    let c = 651.8986469044033 * 50.0; // counts per joint rad
    let mut q_first = None;
    for k in 0..60 {
        let t = if k < 30 { 800 } else { -800 };
        let f = b.cycle(0, &[(1, 0x0F, t), (2, 0x0F, -t)]);
        let s1 = b.sim.drive("joint1").unwrap().sample;
        let s2 = b.sim.drive("joint2").unwrap().sample;
        let p1 = f.tpdo2(1).unwrap();
        let p2 = f.tpdo2(2).unwrap();
        assert!((f64::from(p1.position_actual) - s1.q * c).abs() <= 0.5, "{k}");
        assert!((f64::from(p2.position_actual) - (1000.0 - s2.q * c)).abs() <= 0.5, "{k}");
        assert!((f64::from(p1.velocity_actual) - s1.qd * 1000.0 * 50.0).abs() <= 0.5);
        assert!((f64::from(p2.velocity_actual) + s2.qd * c).abs() <= 0.5);
        q_first.get_or_insert(s1.q);
    }
    let q = b.q("joint1");
    assert!((q - q_first.unwrap()).abs() > 1e-3, "the joint moved under torque: {q}");
}

#[test]
fn heartbeat_producer_counts_sync_periods_and_idles_on_wall_clock() {
    let mut b = cia();
    b.sdo_write(0, 1, 0x1017, 0, SdoData::u16(5)).unwrap();
    b.nmt(0, NmtCommand::Start, 1);
    b.recv(0);
    let mut at = Vec::new();
    for k in 1..=23 {
        b.sync(0);
        for s in b.recv(0).heartbeats(1) {
            assert_eq!(s, NodeState::Operational);
            at.push(k);
        }
    }
    assert_eq!(at, vec![5, 10, 15, 20], "every 5 SYNC periods of 1 ms");
    // Without SYNC the producer runs on the wall-clock time given to `idle`.
    b.idle(Duration::from_millis(4));
    b.idle(Duration::from_millis(4));
    assert_eq!(b.recv(0).heartbeats(1).len(), 2);
    assert_eq!(b.sim.cycles(), 23, "idle time is not simulated time");
}

#[test]
fn lost_master_heartbeat_quick_stops_and_blocks_until_it_returns() {
    let mut b = cia();
    let entry = sdo::heartbeat_consumer_entry(127, 20);
    b.sdo_write(0, 1, 0x1016, 1, SdoData::u32(entry)).unwrap();
    b.enable(0, &[1, 2]);
    let mut last_hb = 0;
    for k in 0..50 {
        if k % 10 == 0 {
            b.heartbeat(0, 127, NodeState::Operational);
            last_hb = b.sim.cycles();
        }
        let f = b.cycle(0, &[(1, 0x0F, 0), (2, 0x0F, 0)]);
        assert!(f.emcys(1).is_empty(), "heartbeat present: no EMCY");
        assert_eq!(seen(f.tpdo1(1).unwrap().statusword), Seen::Enabled);
    }
    // The master's heartbeat stops; 20 ms later (simulated) node 1 reacts, node 2 (no
    // consumer) does not.
    let mut lost_at = None;
    let (mut cw1, mut qs_seen) = (0x0Fu16, false);
    let mut sod_at = None;
    for _ in 0..80 {
        let f = b.cycle(0, &[(1, cw1, 0), (2, 0x0F, 0)]);
        let s1 = seen(f.tpdo1(1).unwrap().statusword);
        if let Some(e) = f.emcys(1).first() {
            assert_eq!((e.error_code, e.error_register), (Emcy::HEARTBEAT, 0x11));
            assert!(lost_at.is_none(), "one EMCY");
            lost_at = Some(b.sim.cycles());
            assert_eq!(s1, Seen::QuickStop);
        }
        qs_seen |= s1 == Seen::QuickStop;
        if lost_at.is_some() && s1 != Seen::QuickStop {
            assert_eq!(s1, Seen::SwitchOnDisabled, "refuses to be enabled");
            // The test master's 0x00 in quick stop active disables voltage: coast, the brake
            // holds after its 30 ms engage delay.
            let sod_at = *sod_at.get_or_insert(b.sim.cycles());
            if b.sim.cycles() >= sod_at + 30 {
                assert!(b.braked("joint1"));
            }
        }
        cw1 = toward_enabled(s1, cw1);
        assert_eq!(seen(f.tpdo1(2).unwrap().statusword), Seen::Enabled);
    }
    assert_eq!(lost_at, Some(last_hb + 21), "loss after > 20 ms of simulated time");
    assert!(qs_seen);
    assert_eq!(b.sdo_read(0, 1, 0x603F, 0).unwrap().to_u16().unwrap(), Emcy::HEARTBEAT);
    assert_eq!(b.sdo_read(0, 1, 0x1001, 0).unwrap().to_u8().unwrap(), 0x11);
    // The heartbeat is back: EMCY 0x0000, error register clear, enabling works again.
    b.heartbeat(0, 127, NodeState::Operational);
    let e = b.recv(0).emcys(1);
    assert_eq!(e.len(), 1);
    assert!(e[0].is_reset() && e[0].error_register == 0);
    assert!(b.enable(0, &[1]) <= 4);
    let log = b.events_text().join("\n");
    assert!(log.contains("heartbeat of node 127 lost (> 20 ms)"), "{log}");
    assert!(log.contains("node 1 (joint1): abort connection (0x6007): quick stop ramp"), "{log}");
}

#[test]
fn leaving_operational_quick_stops_an_enabled_drive() {
    let mut b = cia();
    b.enable(0, &[1]);
    b.nmt(0, NmtCommand::EnterPreOperational, 1);
    assert!(matches!(b.view("joint1"), DriveView::Cia402 { state: rmc_can::cia402::DriveState::QuickStopActive, .. }));
    assert!(b.braked("joint1"), "enabled 0 ms ago: the brake had not let go yet");
    for _ in 0..12 {
        b.sync(0);
    }
    let sw = Statusword(b.sdo_read(0, 1, 0x6041, 0).unwrap().to_u16().unwrap());
    assert_eq!(seen(sw), Seen::SwitchOnDisabled);
}

fn mixed() -> (Bench, rmc_can::mit::MitRanges, rmc_can::mit::MitScaling) {
    let cfg = BridgeConfig::from_toml_str(PLANAR_MIXED).unwrap();
    let j = cfg.joint("joint2").unwrap();
    let (r, s) = (j.mit_ranges().unwrap(), j.mit_scaling().unwrap());
    (Bench::from_config(&planar2(), &cfg, SimOptions::default()), r, s)
}

#[test]
fn mit_one_reply_per_frame_modes_zero_and_timeout() {
    let (mut b, r, s) = mixed();
    b.recv(0);
    let torque = |tau| MitCommand { torque: tau, ..MitCommand::default() };
    // Out of motor mode: commands are answered but ignored; the brake holds.
    let (rep, n) = b.mit(1, mit_cmd(torque(3.0), 2, &r), 2, 0x7E, &r);
    assert_eq!((rep.len(), n), (1, 1));
    assert!(b.braked("joint2"));
    assert_eq!(rep[0].dlc(), 6);
    // A frame with another DLC is not answered.
    b.send(1, ClassicFrame::standard(2, &[0xFF; 4]).unwrap());
    assert!(b.recv(1).is_empty());
    let (rep, _) = b.mit(1, special(MitSpecial::EnterMotorMode, 2), 2, 0x7E, &r);
    assert_eq!(rep.len(), 1);
    assert!(!b.braked("joint2"));
    // 10 N·m at the motor = −20 N·m at the joint (gear 2, direction −1), lagged.
    for _ in 0..20 {
        b.mit(1, mit_cmd(torque(10.0), 2, &r), 2, 0x7E, &r);
        b.cycle(0, &[]);
    }
    let (rep, _) = b.mit(1, mit_cmd(torque(10.0), 2, &r), 2, 0x7E, &r);
    let fb = s.feedback(&rep[0]);
    let smp = b.sim.drive("joint2").unwrap().sample;
    assert!((fb.tau + 20.0).abs() <= 2.0 * 2.0 * r.t_reply.step(12), "{}", fb.tau);
    assert!((fb.q - smp.q).abs() <= r.p.step(16) / 2.0, "{} vs {}", fb.q, smp.q);
    assert!(smp.q.abs() > 10.0 * r.p.step(16), "the joint moved: {}", smp.q);
    // Set zero: the position now reads 0.
    let (rep, _) = b.mit(1, special(MitSpecial::SetZero, 2), 2, 0x7E, &r);
    assert!(rep[0].position.abs() <= r.p.step(16), "{}", rep[0].position);
    // Timeout: 3 cycles ([safety] default) without a command, then the torque goes to zero.
    for _ in 0..4 {
        b.cycle(0, &[]);
    }
    assert!(b.events.iter().any(|e| matches!(e.kind, EventKind::CommandTimeout { cycles: 4 })));
    assert!(matches!(b.view("joint2"), DriveView::Mit { timed_out: true, .. }));
    for _ in 0..5 {
        b.cycle(0, &[]);
    }
    let (rep, _) = b.mit(1, special(MitSpecial::EnterMotorMode, 2), 2, 0x7E, &r);
    assert!(rep[0].torque.abs() <= r.t_reply.step(12), "{}", rep[0].torque);
    b.mit(1, mit_cmd(torque(1.0), 2, &r), 2, 0x7E, &r);
    assert!(b.events.iter().any(|e| e.kind == EventKind::CommandsResumed));
    b.mit(1, special(MitSpecial::ExitMotorMode, 2), 2, 0x7E, &r);
    assert!(b.braked("joint2"));
    let log = b.events_text().join("\n");
    assert!(log.contains("can1 node 2 (joint2): MIT motor mode on"), "{log}");
}

#[test]
fn mit_rounds_advance_time_until_a_sync_appears() {
    let cfg = BridgeConfig::from_toml_str(PLANAR_MIT).unwrap();
    let r = cfg.joint("joint1").unwrap().mit_ranges().unwrap();
    let mut b = Bench::from_config(&planar2(), &cfg, SimOptions::default());
    assert!(b.recv(0).is_empty(), "MIT motors send no boot-up");
    let send = |b: &mut Bench, id: u8, f: ClassicFrame| {
        let (rep, _) = b.mit(0, f, id, 0x7F, &r);
        assert_eq!(rep.len(), 1, "one reply per frame");
    };
    send(&mut b, 1, special(MitSpecial::EnterMotorMode, 1));
    assert_eq!(b.sim.cycles(), 0);
    send(&mut b, 2, special(MitSpecial::EnterMotorMode, 2));
    assert_eq!(b.sim.cycles(), 1, "a complete round is a cycle");
    for _ in 0..10 {
        send(&mut b, 1, mit_cmd(MitCommand::default(), 1, &r));
        send(&mut b, 2, mit_cmd(MitCommand::default(), 2, &r));
    }
    assert_eq!(b.sim.cycles(), 11);
    assert!((b.sim.time_s() - 11.0 * 0.002).abs() < 1e-12);
    // The master skips motor 2: each second frame to motor 1 starts a new round.
    for _ in 0..6 {
        send(&mut b, 1, mit_cmd(MitCommand::default(), 1, &r));
    }
    assert_eq!(b.sim.cycles(), 16);
    assert!(
        matches!(b.view("joint2"), DriveView::Mit { timed_out: true, .. }),
        "motor 2 timed out after 4 cycles without a command"
    );
    assert!(!b.sim.sync_driven());
    b.sync(0);
    assert!(b.sim.sync_driven());
    assert_eq!(b.sim.cycles(), 17);
    for _ in 0..5 {
        send(&mut b, 1, mit_cmd(MitCommand::default(), 1, &r));
        send(&mut b, 2, mit_cmd(MitCommand::default(), 2, &r));
    }
    assert_eq!(b.sim.cycles(), 17, "with SYNC present, only SYNC advances time");
}

#[test]
fn one_cycle_per_round_of_syncs_on_several_buses() {
    let mut b = Bench::new(&planar2(), TWO_BUSES_ONE_NODE_ID, SimOptions::default());
    assert_eq!(b.recv(0).heartbeats(1), vec![NodeState::BootUp]);
    assert_eq!(b.recv(1).heartbeats(1), vec![NodeState::BootUp]);
    for bus in 0..2 {
        b.nmt(bus, NmtCommand::Start, 0);
    }
    for k in 0..20 {
        b.sync(0);
        if k != 7 {
            b.sync(1); // one SYNC lost on can1
        }
        assert_eq!(b.recv(0).ids(), vec![0x181, 0x281]);
        assert_eq!(b.recv(1).ids().len(), if k == 7 { 0 } else { 2 });
    }
    assert_eq!(b.sim.cycles(), 20);
    // Same node id on two buses: an NMT on can0 leaves can1's node alone.
    b.nmt(0, NmtCommand::Stop, 1);
    b.sync(0);
    b.sync(1);
    assert!(b.recv(0).is_empty());
    assert_eq!(b.recv(1).ids(), vec![0x181, 0x281]);
}

#[test]
fn the_io_loop_runs_on_memory_transports_until_stopped() {
    let cfg = BridgeConfig::from_toml_str(PLANAR_CIA).unwrap();
    let mut sim: DriveSim<ClassicFrame> = DriveSim::new(&planar2(), &cfg, &SimOptions::default()).unwrap();
    let bus = MemoryBus::new();
    let mut master = bus.endpoint().unwrap();
    let mut sim_ep = vec![bus.endpoint().unwrap()];
    let stop = Arc::new(AtomicBool::new(false));
    let stop2 = Arc::clone(&stop);
    let t = std::thread::spawn(move || {
        let mut log = Vec::new();
        let r = runner::run(&mut sim, &mut sim_ep, &stop2, RunOptions::default(), &mut |e| log.push(e.to_string()));
        (r.map_err(|e| e.to_string()), log)
    });
    let wait_for = |m: &mut rmc_can::transport::MemoryEndpoint, id: u32| -> ClassicFrame {
        for _ in 0..100 {
            if let Some(Event::Frame { frame, .. }) = m.receive(Duration::from_millis(100)).unwrap() {
                if rmc_can::frame::raw_id(frame.id()) == id {
                    return frame;
                }
            }
        }
        panic!("no frame 0x{id:03X}");
    };
    wait_for(&mut master, 0x701);
    wait_for(&mut master, 0x702);
    let req = rmc_can::cia402::SdoRequest::Write {
        address: rmc_can::cia402::ObjectAddress::new(0x1017, 0),
        data: SdoData::u16(20),
    };
    master.send(&req.encode(1).unwrap()).unwrap();
    wait_for(&mut master, 0x581);
    // No SYNC yet: the heartbeat producer runs on wall clock.
    assert_eq!(wait_for(&mut master, 0x701).data(), &[0x7F]);
    let start = rmc_can::cia402::Nmt { command: NmtCommand::Start, node_id: 0 };
    master.send(&start.encode().unwrap()).unwrap();
    for _ in 0..5 {
        master.send(&rmc_can::cia402::Sync::default().encode().unwrap()).unwrap();
        wait_for(&mut master, 0x182);
        wait_for(&mut master, 0x282);
    }
    stop.store(true, Ordering::SeqCst);
    let (r, log) = t.join().unwrap();
    let stats = r.unwrap();
    assert_eq!(stats.cycles, 5);
    assert!(stats.received >= 7 && stats.sent >= 2 + 1 + 20, "{stats:?}");
    assert!(log.iter().any(|l| l.contains("NMT pre-operational -> operational")), "{log:?}");
}

fn frame_strategy() -> impl Strategy<Value = (usize, ClassicFrame)> {
    let ids = prop_oneof![
        Just(0x000u16),
        Just(0x080),
        Just(0x001),
        Just(0x002),
        Just(0x201),
        Just(0x202),
        Just(0x601),
        Just(0x602),
        Just(0x77F),
        0u16..0x800,
    ];
    (0usize..3, ids, prop::collection::vec(any::<u8>(), 0..=8)).prop_map(|(bus, id, data)| {
        let f = ClassicFrame::new(StandardId::new(id).unwrap(), &data).unwrap();
        (bus, f)
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// Any sequence of frames, on any bus index (2 = none), is handled without panic or error
    /// and leaves the arm in a finite state.
    #[test]
    fn arbitrary_frames_never_panic(frames in prop::collection::vec(frame_strategy(), 1..300)) {
        let cfg = BridgeConfig::from_toml_str(PLANAR_MIXED).unwrap();
        let mut sim: DriveSim<ClassicFrame> =
            DriveSim::new(&planar2(), &cfg, &SimOptions::default()).unwrap();
        let mut out = rmc_drive_sim::Output::new();
        for (bus, f) in &frames {
            prop_assert!(sim.handle(*bus, f, &mut out).is_ok());
            out.clear();
        }
        prop_assert!(sim.arm().q().iter().chain(sim.arm().qd()).all(|v| v.is_finite()));
        let _ = MitReply::default();
    }
}
