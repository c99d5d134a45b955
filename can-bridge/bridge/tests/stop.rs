//! Stops that must not drop a gravity-loaded arm: the Panda (example configuration, `stop =
//! "hold"`) holding its joint 2 during an orderly stop and during a stop on a fault, and an
//! orderly stop leaving every drive out of operation enabled, NMT pre-operational, exit 0.

mod common;

use common::*;
use rmc_bridge::{MasterOptions, Phase, Reference, StopReason};
use rmc_can::cia402::{DriveState, NodeState};
use rmc_can::BridgeConfig;
use rmc_core::control::LawKind;
use rmc_drive_sim::{DriveView, SimOptions};

/// A Panda pose leaning forward: joint 2 carries a large gravity torque.
const LEANING: [f64; 7] = [0.0, 0.6, 0.0, -1.2, 0.0, 1.8, 0.785];

/// Largest fall of joint 2 allowed during a stop, rad: 2 mrad (measured: 0.4 mrad for hold and
/// quick stop, from the stop's first period to the brakes holding). A zero-torque stop falls more
/// than twice that in the brakes' 30 ms engage delay alone (`a_limp_stop_would_drop_joint_2`:
/// 6.4 mrad), so the bound tells the two apart.
const MAX_FALL: f64 = 0.002;

fn panda_rig(text: &str, faults: &[&str], brake_engage_ms: f64) -> Rig {
    let model = panda();
    let cfg = BridgeConfig::from_toml_str(text).unwrap();
    let sim_opts = SimOptions {
        faults: faults.iter().map(|f| f.parse().unwrap()).collect(),
        brake_engage_ms,
        ..sim_options(Some(LEANING.to_vec()))
    };
    let c = controller(&model, &cfg, LawKind::ComputedTorque);
    Rig::with_configs(&model, &cfg, &cfg, c, Reference::Hold, MasterOptions::default(), sim_opts)
}

fn joint2(rig: &Rig) -> f64 {
    rig.sim.drive("panda_joint2").unwrap().sample.q
}

/// Runs the stop to its end; the largest |Δq₂| from `q_start`.
fn fall_during_stop(rig: &mut Rig, q_start: f64) -> f64 {
    let mut fall = 0.0f64;
    for _ in 0..100_000 {
        if rig.master.phase().is_done() {
            break;
        }
        rig.step();
        fall = fall.max((joint2(rig) - q_start).abs());
    }
    fall
}

#[test]
fn joint_2_is_loaded_in_the_test_pose() {
    let model = panda();
    let mut ws = rmc_core::Workspace::new(&model);
    let g = rmc_core::gravity(&model, &mut ws, &LEANING).unwrap();
    assert!(g[1].abs() > 20.0, "{g}");
}

#[test]
fn an_orderly_hold_stop_does_not_drop_joint_2() {
    let mut rig = panda_rig(PANDA_BRIDGE, &[], 30.0);
    rig.start();
    rig.run_cycles(200);
    let q2 = joint2(&rig);
    let stop_cycle = rig.master.counters().cycles;
    rig.master.request_stop(StopReason::Interrupted);
    let fall = fall_during_stop(&mut rig, q2);
    assert!(fall < MAX_FALL, "joint 2 fell {fall} rad");
    assert_eq!(rig.master.phase(), Phase::Stopped);
    // the MIT motors during the stop: kp = 0, kd > 0 and a torque (never a limp zero command),
    // for hold_ms, then exit motor mode
    for j in rig.cfg.joints.iter().filter(|j| j.mit_scaling().is_some()) {
        let s = j.mit_scaling().unwrap();
        let sent = rig.sent_with_id(u32::from(j.node_id), stop_cycle + 1);
        let exit = rmc_can::mit::MitSpecial::ExitMotorMode.to_bytes();
        let last = sent.iter().position(|x| x.frame.data() == exit).expect("exit motor mode");
        assert!(last >= 200, "{}: exit after {last} commands", j.name); // hold_ms = 200 at 1 kHz
        for x in &sent[..last] {
            let mut b = [0u8; 8];
            b.copy_from_slice(x.frame.data());
            let c = rmc_can::mit::MitCommand::from_raw(&rmc_can::mit::MitCommandRaw::from_bytes(&b), &s.ranges);
            assert!(c.kp == 0.0 && c.kd > 0.0, "{}: {c:?}", j.name);
        }
    }
    let r = rig.master.exit_report().unwrap();
    assert_eq!(r.exit_code(), 0, "{r}");
    for d in rig.sim.drives() {
        match d.view {
            DriveView::Cia402 { state, nmt, .. } => {
                assert_ne!(state, DriveState::OperationEnabled, "{}", d.joint);
                assert_eq!(nmt, NodeState::PreOperational, "{}", d.joint);
                assert!(d.braked, "{} brake not applied", d.joint);
            }
            DriveView::Mit { motor_mode, .. } => assert!(!motor_mode, "{}", d.joint),
        }
    }
}

#[test]
fn a_hold_stop_on_a_fault_does_not_drop_joint_2() {
    // the wrist drive's EMCY stops the arm; joint 2 is held by the hold stop
    let mut rig = panda_rig(PANDA_BRIDGE, &["3:emcy@0.3:0x4200"], 30.0);
    rig.start();
    let q2 = joint2(&rig);
    let fall = fall_during_stop(&mut rig, q2);
    assert!(fall < MAX_FALL, "joint 2 fell {fall} rad");
    let r = rig.master.exit_report().unwrap();
    assert_eq!(r.exit_code(), 1);
    assert!(r.message.contains("panda_joint3") && r.message.contains("0x4200"), "{r}");
}

#[test]
fn a_quick_stop_does_not_drop_joint_2_either() {
    let text = PANDA_BRIDGE.replace("stop = \"hold\"", "stop = \"quick-stop\"");
    let mut rig = panda_rig(&text, &[], 30.0);
    rig.start();
    rig.run_cycles(200);
    let q2 = joint2(&rig);
    rig.master.request_stop(StopReason::DurationElapsed);
    let fall = fall_during_stop(&mut rig, q2);
    assert!(fall < MAX_FALL, "joint 2 fell {fall} rad");
    assert_eq!(rig.master.exit_report().unwrap().exit_code(), 0);
}

#[test]
fn a_limp_stop_would_drop_joint_2() {
    // the reference for MAX_FALL: zero torque from rest for the 30 ms the brakes take to engage
    let model = panda();
    let mut plant = rmc_core::plant::Plant::new(&model, rmc_core::plant::PlantConfig::default(), &LEANING).unwrap();
    for _ in 0..30 {
        plant.step(&[0.0; 7], 1e-3).unwrap();
    }
    let fall = (plant.state().q[1] - LEANING[1]).abs();
    assert!(fall > 2.0 * MAX_FALL, "a limp joint 2 falls only {fall} rad in 30 ms");
}
