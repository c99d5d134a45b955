//! Replay: the feedback the bridge recorded, run through a fresh controller built by the same
//! set-up (`ControllerSetup`) and stepped as `ClosedLoop::tick` steps it, reproduces the
//! bridge's controller torques bit for bit — for the mixed CiA 402 + MIT Panda following the
//! quintic, with a stateless law and with one with integrators.

mod common;

use common::*;
use rmc_bridge::{CycleRecord, MasterOptions, Reference};
use rmc_can::BridgeConfig;
use rmc_core::control::{Input, LawKind};

fn record_run(law: LawKind, cycles: u64) -> (Vec<CycleRecord>, BridgeConfig) {
    let model = panda();
    let cfg = BridgeConfig::from_toml_str(PANDA_BRIDGE).unwrap();
    let mut rig = Rig::with_configs(
        &model,
        &cfg,
        &cfg,
        controller(&model, &cfg, law),
        Reference::Quintic,
        MasterOptions::default(),
        sim_options(Some(PANDA_READY.to_vec())),
    );
    rig.log = false;
    rig.start();
    let mut log = Vec::new();
    // the first controller tick ran in the cycle that reached Running
    log.push(rig.master.last_cycle().clone());
    rig.each_cycle(cycles, |r| log.push(r.master.last_cycle().clone()));
    (log.into_iter().filter(|c| c.tick.is_some()).collect(), cfg)
}

fn replay(law: LawKind) {
    let (log, cfg) = record_run(law, 1500);
    assert_eq!(log.len(), 1501);
    assert!(log[0].activated && log[0].tick == Some(0));
    let model = panda();
    let mut c = controller(&model, &cfg, law);
    let mut moved = 0.0f64;
    for (k, r) in log.iter().enumerate() {
        assert_eq!(r.tick, Some(k as u64));
        let input = Input { q: &r.q, qd: &r.qd, q_ref: &r.q_ref, qd_ref: &r.qd_ref, qdd_ref: &r.qdd_ref, task: None };
        if r.activated {
            c.activate(&input).unwrap();
        }
        let tau = c.step(&input).unwrap().tau.clone();
        for i in 0..7 {
            assert_eq!(tau[i].to_bits(), r.tau_controller[i].to_bits(), "{law:?} tick {k} joint {i}");
        }
        moved = moved.max((r.q[0] - log[0].q[0]).abs());
    }
    // the run moved (the quintic is under way), so the replay covers real feedback
    assert!(moved > 0.1, "{moved}");
}

#[test]
fn computed_torque_replays_bit_for_bit() {
    replay(LawKind::ComputedTorque);
}

#[test]
fn pid_replays_bit_for_bit() {
    replay(LawKind::Pid);
}
