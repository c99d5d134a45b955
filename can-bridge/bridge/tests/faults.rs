//! Faults while running, against the simulated drives: a silent drive is stopped within 2 cycles
//! of the feedback timeout, EMCY / reboot / bus-off stop the arm with a report naming the drive,
//! lost and malformed frames are counted without a stop, a controller failure never sends a
//! non-finite torque.

mod common;

use common::*;
use rmc_bridge::{BusEvent, MasterOptions, NoticeKind, Phase, Reference, StopCause};
use rmc_can::cia402::{DriveState, Rpdo1};
use rmc_can::BridgeConfig;
use rmc_core::control::LawKind;
use rmc_drive_sim::{DriveView, SimOptions};

const Q0: [f64; 2] = [0.3, -0.4];

fn rig_with_faults(faults: &[&str], reference: Reference) -> Rig {
    let model = planar2();
    let cfg = BridgeConfig::from_toml_str(PLANAR_CIA).unwrap();
    let sim_opts =
        SimOptions { faults: faults.iter().map(|f| f.parse().unwrap()).collect(), ..sim_options(Some(Q0.to_vec())) };
    let c = controller(&model, &cfg, LawKind::ComputedTorque);
    Rig::with_configs(&model, &cfg, &cfg, c, reference, MasterOptions::default(), sim_opts)
}

fn state(rig: &Rig, joint: &str) -> DriveState {
    match rig.sim.drive(joint).unwrap().view {
        DriveView::Cia402 { state, .. } => state,
        DriveView::Mit { .. } => panic!("not CiA 402"),
    }
}

#[test]
fn a_silent_drive_is_stopped_within_two_cycles_of_the_timeout() {
    // silent from 0.3 s = sim cycle 300: its last TPDOs are those of SYNC 299
    let mut rig = rig_with_faults(&["2:silent@0.3"], Reference::Hold);
    rig.start();
    let timeout = u64::from(rig.cfg.safety.feedback_timeout_cycles);
    let fault_cycle = 300;
    rig.run_until(100_000, |r| r.sim.cycles() >= fault_cycle + timeout - 1);
    assert_eq!(state(&rig, "joint2"), DriveState::OperationEnabled, "stopped before the timeout");
    // the timeout is found at the end of the cycle of the `timeout`-th missing feedback; the
    // quick stop it sends acts at the next SYNC: at most 2 cycles later
    rig.run_until(100_000, |r| r.sim.cycles() >= fault_cycle + timeout + 2);
    let s = state(&rig, "joint2");
    assert_ne!(s, DriveState::OperationEnabled, "joint2 still enabled 2 cycles after the timeout");
    assert_eq!(rig.finish(), Phase::Stopped);
    let r = rig.master.exit_report().unwrap();
    assert!(matches!(r.cause, StopCause::FeedbackTimeout { drive: 1, .. }), "{r}");
    assert!(r.message.contains("joint2") && r.message.contains("node 2") && r.message.contains("no feedback"), "{r}");
    assert_eq!(r.exit_code(), 1);
    assert!(r.counters.frames_lost >= 2 * timeout);
    // every drive left out of operation enabled, NMT pre-operational
    for d in rig.sim.drives() {
        if let DriveView::Cia402 { state, nmt, .. } = d.view {
            assert_ne!(state, DriveState::OperationEnabled, "{}", d.joint);
            assert_eq!(nmt, rmc_can::cia402::NodeState::PreOperational, "{}", d.joint);
        }
    }
}

#[test]
fn an_emcy_stops_the_arm_and_names_the_drive() {
    let mut rig = rig_with_faults(&["1:emcy@0.2:0x2310"], Reference::Hold);
    rig.start();
    assert_eq!(rig.finish(), Phase::Stopped);
    let r = rig.master.exit_report().unwrap();
    assert!(matches!(r.cause, StopCause::Emcy { drive: 0, code: 0x2310, .. }), "{r}");
    assert!(r.message.contains("EMCY 0x2310") && r.message.contains("joint1"), "{r}");
    assert_eq!(r.exit_code(), 1);
    assert_ne!(state(&rig, "joint2"), DriveState::OperationEnabled);
}

#[test]
fn a_reboot_mid_run_stops_with_a_report() {
    // back on line at once: the boot-up frame itself is the cause
    let mut rig = rig_with_faults(&["2:reboot@0.2:0"], Reference::Hold);
    rig.start();
    assert_eq!(rig.finish(), Phase::Stopped);
    let r = rig.master.exit_report().unwrap();
    assert!(matches!(r.cause, StopCause::Rebooted { drive: 1 }), "{r}");
    assert!(r.message.contains("joint2") && r.message.contains("rebooted"), "{r}");
    assert_eq!(r.exit_code(), 1);
    // off line for the default time: the feedback timeout comes first, the boot-up is reported
    let mut rig = rig_with_faults(&["2:reboot@0.2"], Reference::Hold);
    rig.start();
    assert_eq!(rig.finish(), Phase::Stopped);
    let r = rig.master.exit_report().unwrap();
    assert!(matches!(r.cause, StopCause::FeedbackTimeout { drive: 1, .. } | StopCause::Rebooted { drive: 1 }), "{r}");
    assert_eq!(r.exit_code(), 1);
}

#[test]
fn bus_off_stops_the_arm() {
    let mut rig = rig_with_faults(&[], Reference::Hold);
    rig.start();
    rig.run_cycles(50);
    rig.bus_event(0, BusEvent::BusOff);
    assert_eq!(rig.finish(), Phase::Stopped);
    let r = rig.master.exit_report().unwrap();
    assert!(matches!(r.cause, StopCause::BusOff { bus: 0 }) && r.message.contains("can0"), "{r}");
    assert_eq!(r.exit_code(), 1);
    // ENOBUFS too
    let mut rig = rig_with_faults(&[], Reference::Hold);
    rig.start();
    rig.bus_event(0, BusEvent::TxQueueFull);
    rig.bus_event(0, BusEvent::ErrorPassive);
    assert_eq!(rig.finish(), Phase::Stopped);
    assert!(matches!(rig.master.exit_report().unwrap().cause, StopCause::TxQueueFull { bus: 0 }));
    assert_eq!(rig.master.counters().bus_errors, 1);
}

#[test]
fn lost_and_malformed_frames_are_counted_not_stops() {
    let mut rig = rig_with_faults(&["2:drop@0.2:2", "1:wrong-dlc@0.3"], Reference::Hold);
    rig.start();
    rig.run_cycles(500);
    assert_eq!(rig.master.phase(), Phase::Running);
    let c = rig.master.counters();
    assert_eq!(c.malformed, 1, "{c:?}");
    // the drop fault takes the next 2 frames the drive sends (its TPDOs, or one TPDO and its
    // heartbeat), plus the malformed TPDO: 2 or 3 feedback frames lost
    assert!((2..=3).contains(&c.frames_lost), "{c:?}");
    assert!(rig.master.notices().iter().any(|n| matches!(n.kind, NoticeKind::Malformed { .. })));
    rig.master.request_stop(rmc_bridge::StopReason::DurationElapsed);
    assert_eq!(rig.finish(), Phase::Stopped);
    assert_eq!(rig.master.exit_report().unwrap().exit_code(), 0);
}

#[test]
fn a_controller_failure_never_sends_a_non_finite_torque() {
    // a reference that holds the arm for 0.1 s, then heads for 1e308 rad: its acceleration
    // overflows to ∞ at the second tick of the motion, the controller refuses the non-finite
    // input and the master sends the hold torque and stops
    use rmc_core::trajectory::{Hold, JointTrajectory, Quintic, Sequence};
    let hold: JointTrajectory = Hold::new(&Q0, 0.1).unwrap().into();
    let boom: JointTrajectory = Quintic::new(&Q0, &[1e308, 1e308], 0.1).unwrap().into();
    let trajectory: JointTrajectory = Sequence::new(vec![hold, boom]).unwrap().into();
    let reference = Reference::Trajectory { trajectory, tolerance: 0.01 };
    let mut rig = rig_with_faults(&[], reference);
    rig.start();
    let enabled_at = rig.master.counters().cycles;
    assert_eq!(rig.finish(), Phase::Stopped);
    let r = rig.master.exit_report().unwrap();
    assert!(matches!(r.cause, StopCause::Controller { .. }), "{r}");
    assert_eq!(r.exit_code(), 1);
    // every torque sent after enabling decodes finite and within the joint's limit; those of the
    // stop equal the gravity hold torque within the damping of the stop's velocity (≤ 1 N·m here)
    let model = planar2();
    let mut ws = rmc_core::Workspace::new(&model);
    let g = rmc_core::gravity(&model, &mut ws, &Q0).unwrap().clone();
    let mut stop_frames = 0;
    for (k, j) in rig.cfg.joints.iter().enumerate() {
        let s = j.cia402_scaling().unwrap();
        for x in rig.sent_with_id(0x200 + u32::from(j.node_id), enabled_at) {
            let p = Rpdo1::decode(j.node_id, &x.frame).unwrap();
            let tau = s.permille_to_torque(p.target_torque);
            assert!(tau.is_finite() && tau.abs() <= j.max_torque_nm + s.torque_step_nm());
            if p.controlword.0 == 0x02 {
                stop_frames += 1;
                assert!((tau - g[k]).abs() < 1.0, "{}: stop torque {tau} vs g {}", j.name, g[k]);
            }
        }
    }
    assert!(stop_frames >= 2, "no quick-stop RPDO seen");
    // the failure came at the second tick of the motion (t = 0.101 s), not before
    assert!(rig.master.counters().cycles > enabled_at + 100);
}

#[test]
fn the_velocity_limit_stops_the_arm() {
    // the quintic peaks at 1.875 · 0.5 rad / 2 s = 0.47 rad/s; a 0.2 rad/s limit stops it
    let model = planar2();
    let text = format!("{PLANAR_CIA}\n[safety]\nmax_velocity = 0.2\n");
    let mut rig = Rig::new(&model, &text, Reference::Quintic, sim_options(Some(Q0.to_vec())));
    rig.start();
    assert_eq!(rig.finish(), Phase::Stopped);
    let r = rig.master.exit_report().unwrap();
    assert!(matches!(r.cause, StopCause::VelocityLimit { qd, .. } if qd.abs() > 0.2), "{r}");
    assert!(r.message.contains("velocity limit"), "{r}");
    // with the default 2 rad/s it runs through
    let mut rig = Rig::new(&model, PLANAR_CIA, Reference::Quintic, sim_options(Some(Q0.to_vec())));
    rig.start();
    rig.run_cycles(2500);
    assert_eq!(rig.master.phase(), Phase::Running);
}

#[test]
fn a_lost_drive_heartbeat_stops_the_arm() {
    use rmc_can::cia402::{ObjectAddress, SdoData, SdoRequest};
    let mut rig = rig_with_faults(&[], Reference::Hold);
    rig.log = false;
    rig.start();
    rig.run_cycles(50);
    assert_eq!(rig.master.phase(), Phase::Running);
    // someone else switches joint 1's heartbeat producer off (0x1017 = 0); its PDOs go on
    let off = SdoRequest::Write { address: ObjectAddress::new(0x1017, 0), data: SdoData::u16(0) };
    rig.send_to_sim(0, off.encode(1).unwrap());
    let at = rig.master.counters().cycles;
    assert_eq!(rig.finish(), Phase::Stopped);
    let r = rig.master.exit_report().unwrap();
    assert!(matches!(r.cause, StopCause::HeartbeatLost { drive: 0, .. }), "{r}");
    assert!(r.message.contains("no heartbeat from joint `joint1`"), "{r}");
    // three periods of 100 ms after its last heartbeat (at most 100 cycles before the switch-off)
    let stopped_at = rig.master.counters().cycles;
    assert!(stopped_at > at + 200 && stopped_at < at + 600, "{at} → {stopped_at}");
    assert_eq!(r.counters.frames_lost, 0);
}
