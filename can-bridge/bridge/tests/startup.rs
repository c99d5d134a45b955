//! Start-up against the simulated drives: to operation enabled (2-joint CiA 402 arm, the 7-joint
//! mixed Panda), the gravity torque on the first 0x0F RPDO, and start-up failures that name the
//! node and the step with nothing enabled.

mod common;

use common::*;
use rmc_bridge::{MasterOptions, Phase, Reference, StartupStep, StopCause};
use rmc_can::cia402::{DriveState, Rpdo1};
use rmc_drive_sim::DriveView;

fn enabled(rig: &Rig) -> Vec<bool> {
    rig.sim
        .drives()
        .map(|d| match d.view {
            DriveView::Cia402 { state, .. } => state == DriveState::OperationEnabled,
            DriveView::Mit { motor_mode, .. } => motor_mode,
        })
        .collect()
}

#[test]
fn two_joint_cia402_arm_reaches_operation_enabled() {
    let model = planar2();
    let mut rig = Rig::new(&model, PLANAR_CIA, Reference::Hold, sim_options(Some(vec![0.3, -0.4])));
    rig.start();
    assert_eq!(enabled(&rig), [true, true]);
    // the whole start-up took few cycles: first feedback, 0x06, 0x07, motor-mode cycle, 0x0F
    let c = rig.master.counters().cycles;
    assert!(c <= 8, "{c} cycles to enable");
    rig.run_cycles(200);
    assert_eq!(rig.master.phase(), Phase::Running);
    assert_eq!(rig.master.counters().frames_lost, 0);
    assert_eq!(rig.master.counters().malformed, 0);
}

#[test]
fn panda_mixed_cia402_and_mit_reaches_operation_enabled() {
    let model = panda();
    let mut rig = Rig::new(&model, PANDA_BRIDGE, Reference::Hold, sim_options(Some(PANDA_READY.to_vec())));
    rig.start();
    assert_eq!(enabled(&rig), [true; 7]);
    rig.run_cycles(300);
    assert_eq!(rig.master.phase(), Phase::Running);
    // holding: no joint moved more than 5 mrad in 0.3 s (gravity compensated from the first period)
    for d in rig.sim.drives() {
        let q0 = PANDA_READY[d.joint_index];
        assert!((d.sample.q - q0).abs() < 5e-3, "{} moved from {q0} to {}", d.joint, d.sample.q);
    }
}

#[test]
fn the_first_enable_rpdo_carries_the_gravity_torque() {
    let model = panda();
    let mut rig = Rig::new(&model, PANDA_BRIDGE, Reference::Hold, sim_options(Some(PANDA_READY.to_vec())));
    rig.start();
    let mut ws = rmc_core::Workspace::new(&model);
    let g = rmc_core::gravity(&model, &mut ws, &PANDA_READY).unwrap().clone();
    for (k, j) in rig.cfg.joints.iter().enumerate().filter(|(_, j)| j.cia402_scaling().is_some()) {
        let s = j.cia402_scaling().unwrap();
        let first = rig
            .sent_with_id(0x200 + u32::from(j.node_id), 0)
            .into_iter()
            .filter_map(|x| Rpdo1::decode(j.node_id, &x.frame).ok())
            .find(|p| p.controlword.0 == 0x0F)
            .unwrap_or_else(|| panic!("no 0x0F RPDO for {}", j.name));
        let tau = s.permille_to_torque(first.target_torque);
        // one torque quantum plus the gravity change of the encoder quantisation
        let tol = s.torque_step_nm() + 1e-3;
        assert!((tau - g[k]).abs() <= tol, "{}: sent {tau}, g = {}", j.name, g[k]);
    }
    // joint 4 carries a real load in this pose (22 N·m), so the check is not vacuous
    assert!(g[3].abs() > 10.0, "{g}");
}

#[test]
fn a_drive_that_never_boots_fails_naming_node_and_step() {
    let model = planar2();
    let cfg = rmc_can::BridgeConfig::from_toml_str(PLANAR_CIA).unwrap();
    // the simulated drives: joint2 silent from t = 0 (never boots, never answers)
    let sim_opts =
        rmc_drive_sim::SimOptions { faults: vec!["2:silent@0".parse().unwrap()], ..sim_options(Some(vec![0.3, -0.4])) };
    let c = controller(&model, &cfg, rmc_core::control::LawKind::ComputedTorque);
    let mut rig = Rig::with_configs(&model, &cfg, &cfg, c, Reference::Hold, MasterOptions::default(), sim_opts);
    assert_eq!(rig.finish(), Phase::Failed);
    let r = rig.master.exit_report().unwrap();
    assert!(matches!(r.cause, StopCause::Startup { drive: 1, step: StartupStep::BootUp, .. }), "{r}");
    assert!(r.message.contains("joint2") && r.message.contains("node 2") && r.message.contains("boot-up"), "{r}");
    assert!(r.message.contains("nothing enabled"), "{r}");
    assert_ne!(r.exit_code(), 0);
    assert!(enabled(&rig).iter().all(|e| !e));
    // no RPDO, no SYNC ever went out
    assert!(rig.sent.iter().all(|s| s.frame.raw_id() != 0x80 && !(0x201..=0x27F).contains(&s.frame.raw_id())));
}

#[test]
fn a_wrong_rated_torque_is_refused_by_the_read_back() {
    let model = planar2();
    let cfg = rmc_can::BridgeConfig::from_toml_str(PLANAR_CIA).unwrap();
    let sim_cfg =
        rmc_can::BridgeConfig::from_toml_str(&PLANAR_CIA.replace("rated_torque_mnm = 500", "rated_torque_mnm = 400"))
            .unwrap();
    let c = controller(&model, &cfg, rmc_core::control::LawKind::ComputedTorque);
    let mut rig = Rig::with_configs(
        &model,
        &cfg,
        &sim_cfg,
        c,
        Reference::Hold,
        MasterOptions::default(),
        sim_options(Some(vec![0.3, -0.4])),
    );
    assert_eq!(rig.finish(), Phase::Failed);
    let r = rig.master.exit_report().unwrap();
    assert!(r.message.contains("0x6076") && r.message.contains("expected 500, read 400"), "{r}");
    assert!(r.message.contains("joint2"), "{r}");
    assert!(enabled(&rig).iter().all(|e| !e));
}

#[test]
fn a_drive_found_in_fault_is_reset_first() {
    let model = planar2();
    let cfg = rmc_can::BridgeConfig::from_toml_str(PLANAR_CIA).unwrap();
    let sim_opts = rmc_drive_sim::SimOptions {
        faults: vec!["1:emcy@0:0x2310".parse().unwrap()],
        ..sim_options(Some(vec![0.3, -0.4]))
    };
    let c = controller(&model, &cfg, rmc_core::control::LawKind::ComputedTorque);
    let mut rig = Rig::with_configs(&model, &cfg, &cfg, c, Reference::Hold, MasterOptions::default(), sim_opts);
    rig.start();
    assert_eq!(enabled(&rig), [true, true]);
    // controlwords to node 1: 0x00 then 0x80 before the first 0x06
    let cws: Vec<u16> = rig
        .sent_with_id(0x201, 0)
        .iter()
        .filter_map(|s| Rpdo1::decode(1, &s.frame).ok())
        .map(|p| p.controlword.0)
        .collect();
    let first_06 = cws.iter().position(|&c| c == 0x06).unwrap();
    let first_80 = cws.iter().position(|&c| c == 0x80).unwrap();
    assert!(first_80 < first_06 && first_80 > 0 && cws[first_80 - 1] == 0x00, "{cws:x?}");
    assert!(rig.master.notices().iter().any(|n| n.kind == rmc_bridge::NoticeKind::FaultReset));
    // the EMCY of the fault is reported before enabling, the error reset's EMCY 0x0000 after
    let n = rig.master.notices();
    assert!(n.iter().any(|n| matches!(n.kind, rmc_bridge::NoticeKind::Emcy { code: 0x2310, .. })), "{n:?}");
    assert!(n.iter().any(|n| matches!(n.kind, rmc_bridge::NoticeKind::EmcyReset { .. })), "{n:?}");
}

#[test]
fn a_trajectory_starting_far_away_is_refused_with_nothing_enabled() {
    let model = planar2();
    let far = rmc_core::trajectory::Hold::new(&[1.0, 1.0], 1.0).unwrap();
    let reference = Reference::Trajectory { trajectory: far.into(), tolerance: 0.05 };
    let mut rig = Rig::new(&model, PLANAR_CIA, reference, sim_options(Some(vec![0.3, -0.4])));
    assert_eq!(rig.finish(), Phase::Failed);
    let r = rig.master.exit_report().unwrap();
    assert!(r.message.contains("trajectory start") && r.message.contains("nothing enabled"), "{r}");
    assert!(enabled(&rig).iter().all(|e| !e));
}

#[test]
fn an_mit_joint_without_command_timeout_is_refused() {
    let model = panda();
    let text = PANDA_BRIDGE.replace("command_timeout_ms = 20", "");
    let cfg = rmc_can::BridgeConfig::from_toml_str(&text).unwrap();
    let c = controller(&model, &cfg, rmc_core::control::LawKind::ComputedTorque);
    let e = rmc_bridge::Master::new(&cfg, &model, c, Reference::Hold, MasterOptions::default()).unwrap_err();
    assert!(e.to_string().contains("panda_joint5") && e.to_string().contains("command_timeout_ms"), "{e}");
    // one shorter than two periods (1 ms at 1 kHz) is refused too
    let text = PANDA_BRIDGE.replace("command_timeout_ms = 20", "command_timeout_ms = 1");
    let cfg = rmc_can::BridgeConfig::from_toml_str(&text).unwrap();
    let c = controller(&model, &cfg, rmc_core::control::LawKind::ComputedTorque);
    let e = rmc_bridge::Master::new(&cfg, &model, c, Reference::Hold, MasterOptions::default()).unwrap_err();
    assert!(e.to_string().contains("two control periods"), "{e}");
}

#[test]
fn heartbeat_from_the_cycle_and_no_rpdo_before_nmt_start() {
    let model = panda();
    let mut rig = Rig::new(&model, PANDA_BRIDGE, Reference::Hold, sim_options(Some(PANDA_READY.to_vec())));
    rig.start();
    let start = rig.master.counters().cycles;
    rig.run_cycles(1000);
    // 100 ms at 1 kHz: one heartbeat (0x77F, operational) per 100 cycles on each CiA 402 bus
    let hb = rig.sent.iter().filter(|s| s.frame.raw_id() == 0x77F && s.cycle >= start && s.cycle < start + 1000);
    let per_bus: Vec<usize> = (0..4).map(|b| hb.clone().filter(|s| s.bus == b).count()).collect();
    assert_eq!(per_bus, [10, 10, 0, 0]);
    assert!(rig.sent.iter().filter(|s| s.frame.raw_id() == 0x77F).all(|s| s.frame.data() == [0x05]));
    // NMT start (0x000 [0x01, 0]) precedes the first RPDO and the first SYNC on each bus
    for b in 0..2 {
        let on_bus: Vec<&Sent> = rig.sent.iter().filter(|s| s.bus == b).collect();
        let start = on_bus.iter().position(|s| s.frame.raw_id() == 0 && s.frame.data() == [0x01, 0]).unwrap();
        let first_rpdo = on_bus.iter().position(|s| (0x201..=0x27F).contains(&s.frame.raw_id())).unwrap();
        let first_sync = on_bus.iter().position(|s| s.frame.raw_id() == 0x80).unwrap();
        assert!(start < first_rpdo && start < first_sync, "bus {b}");
    }
}

#[test]
fn mit_motors_start_with_kp_zero_damping_and_the_gravity_torque() {
    let model = panda();
    let mut rig = Rig::new(&model, PANDA_BRIDGE, Reference::Hold, sim_options(Some(PANDA_READY.to_vec())));
    rig.start();
    let mut ws = rmc_core::Workspace::new(&model);
    let g = rmc_core::gravity(&model, &mut ws, &PANDA_READY).unwrap().clone();
    for (k, j) in rig.cfg.joints.iter().enumerate().filter(|(_, j)| j.mit_scaling().is_some()) {
        let s = j.mit_scaling().unwrap();
        let frames: Vec<Sent> = rig.sent.iter().filter(|x| x.frame.raw_id() == u32::from(j.node_id)).copied().collect();
        let enter = frames.iter().position(|x| x.frame.data() == rmc_can::mit::MitSpecial::EnterMotorMode.to_bytes());
        let enter = enter.unwrap_or_else(|| panic!("{} never entered motor mode", j.name));
        let mut b = [0u8; 8];
        b.copy_from_slice(frames[enter + 1].frame.data());
        let c = rmc_can::mit::MitCommand::from_raw(&rmc_can::mit::MitCommandRaw::from_bytes(&b), &s.ranges);
        // kp = 0 exactly (its range starts at 0), kd > 0, τ = ĝ(q) within one 12-bit torque step
        assert_eq!(c.kp, 0.0, "{}", j.name);
        assert!(c.kd > 0.0, "{}", j.name);
        let tau = s.direction.sign() * s.gear_ratio * c.torque;
        let step = s.ranges.t.step(rmc_can::mit::T_BITS) * s.gear_ratio;
        assert!((tau - g[k]).abs() <= step + 1e-3, "{}: τ {tau} vs ĝ {}", j.name, g[k]);
    }
}

#[test]
fn mit_only_and_mixed_planar_arms_reach_running() {
    let model = planar2();
    for text in [PLANAR_MIT, PLANAR_MIXED] {
        let text = text.replace("master_id = 0x7", "command_timeout_ms = 20\nmaster_id = 0x7");
        let mut rig = Rig::new(&model, &text, Reference::Quintic, sim_options(Some(vec![0.3, -0.4])));
        rig.start();
        rig.run_cycles(500);
        assert_eq!(rig.master.phase(), Phase::Running, "{text}");
        assert_eq!(rig.master.counters().frames_lost, 0);
        // the quintic is under way: after 0.5 s of its 2 s it has covered 10 % of 0.5 rad
        let q = rig.sim.drive("joint1").unwrap().sample.q;
        assert!(q > 0.31, "joint1 at {q}");
    }
}

#[test]
fn sine_and_excite_start_at_the_measured_position() {
    let model = planar2();
    for reference in [Reference::Sine, Reference::Excite, Reference::Quintic] {
        let mut rig = Rig::new(&model, PLANAR_CIA, reference.clone(), sim_options(Some(vec![0.3, -0.4])));
        rig.log = false;
        rig.start();
        let t = rig.master.trajectory().unwrap().clone();
        let q_e = rig.master.last_cycle().q.clone();
        let start = t.position(0.0);
        for i in 0..2 {
            // the reference starts where the arm was measured when switched on, two cycles before
            // this first running cycle; braked, then held by the gravity torque, it moves far less
            // than the 1 mrad allowed in between
            assert!((start[i] - q_e[i]).abs() < 1e-3, "{reference:?} joint {i}: {} vs {}", start[i], q_e[i]);
        }
        rig.run_cycles(1000);
        assert_eq!(rig.master.phase(), Phase::Running, "{reference:?}");
        // and it moves the arm
        let q = rig.sim.drive("joint1").unwrap().sample.q;
        assert!((q - 0.3).abs() > 0.01, "{reference:?}: joint1 still at {q}");
    }
}

#[test]
fn an_overloaded_bus_is_refused_before_start() {
    let model = planar2();
    let text = PLANAR_CIA.replace("rate_hz = 1000", "rate_hz = 4000");
    let cfg = rmc_can::BridgeConfig::from_toml_str(&text).unwrap();
    let c = controller(&model, &cfg, rmc_core::control::LawKind::ComputedTorque);
    let e = rmc_bridge::Master::new(&cfg, &model, c, Reference::Hold, MasterOptions::default()).unwrap_err();
    assert!(e.to_string().contains("can0") && e.to_string().contains("rate_hz"), "{e}");
}

#[test]
fn each_enable_step_waits_for_the_statusword_of_the_one_before() {
    use rmc_can::cia402::{Statusword, Tpdo1};
    let model = panda();
    let mut rig = Rig::new(&model, PANDA_BRIDGE, Reference::Hold, sim_options(Some(PANDA_READY.to_vec())));
    rig.start();
    for j in rig.cfg.joints.iter().filter(|j| j.cia402_scaling().is_some()) {
        let node = j.node_id;
        let cws: Vec<(u64, u16)> = rig
            .sent_with_id(0x200 + u32::from(node), 0)
            .iter()
            .filter_map(|s| Rpdo1::decode(node, &s.frame).ok().map(|p| (s.cycle, p.controlword.0)))
            .collect();
        // the sequence only moves forward: 0x00… 0x06… 0x07… 0x0F…
        let rank = |cw: u16| [0x00, 0x80, 0x06, 0x07, 0x0F].iter().position(|&c| c == cw).unwrap();
        assert!(cws.windows(2).all(|w| rank(w[0].1) <= rank(w[1].1)), "{}: {cws:x?}", j.name);
        // and each step starts only after a statusword showing the state the previous one asked for
        let seen = |state: DriveState| {
            rig.received
                .iter()
                .filter(|s| s.frame.raw_id() == 0x180 + u32::from(node))
                .filter_map(|s| Tpdo1::decode(node, &s.frame).ok().map(|p| (s.cycle, p.statusword)))
                .find(|(_, sw): &(u64, Statusword)| sw.state().ok() == Some(state))
                .map(|(c, _)| c)
                .unwrap_or_else(|| panic!("{}: never {state:?}", j.name))
        };
        let first = |cw: u16| cws.iter().find(|x| x.1 == cw).map(|x| x.0).unwrap();
        assert!(first(0x07) > seen(DriveState::ReadyToSwitchOn), "{}", j.name);
        assert!(first(0x0F) > seen(DriveState::SwitchedOn), "{}", j.name);
        assert!(first(0x06) > seen(DriveState::SwitchOnDisabled), "{}", j.name);
    }
}
