//! The cycle is allocation-free: with the counting allocator installed, the master's calls
//! (`poll`, `on_frame`, `next_deadline_ns`) make no allocation over hundreds of running cycles
//! of the mixed Panda (SYNC, 4 CiA 402 drives' TPDOs, 3 MIT replies, controller, commands), for
//! pure-torque and impedance MIT commands. Start-up and the controller's activation may allocate
//! and are not counted; neither is the rig (buses, simulator).

mod common;

use common::*;
use rmc_bridge::{MasterOptions, MitCommandMode, Phase, Reference};
use rmc_can::BridgeConfig;
use rmc_core::control::LawKind;

#[global_allocator]
static GLOBAL: rmc_test_support::Counting = rmc_test_support::Counting;

fn running_allocations(law: LawKind, opts: MasterOptions) -> (usize, u64) {
    let model = panda();
    let cfg = BridgeConfig::from_toml_str(PANDA_BRIDGE).unwrap();
    let mut rig = Rig::with_configs(
        &model,
        &cfg,
        &cfg,
        controller(&model, &cfg, law),
        Reference::Quintic,
        opts,
        sim_options(Some(PANDA_READY.to_vec())),
    );
    rig.log = false;
    rig.start();
    rig.run_cycles(5);
    let before = (rig.master_allocs, rig.master.counters().cycles);
    rig.run_cycles(500);
    assert_eq!(rig.master.phase(), Phase::Running);
    (rig.master_allocs - before.0, rig.master.counters().cycles - before.1)
}

#[test]
fn running_cycles_do_not_allocate() {
    let (allocs, cycles) = running_allocations(LawKind::ComputedTorque, MasterOptions::default());
    assert_eq!(cycles, 500);
    assert_eq!(allocs, 0, "{allocs} allocations in {cycles} cycles");
}

#[test]
fn impedance_mit_commands_and_pid_do_not_allocate() {
    let opts = MasterOptions {
        mit_mode: MitCommandMode::Impedance { kp: vec![20.0; 7], kd: vec![0.5; 7] },
        ..MasterOptions::default()
    };
    let (allocs, cycles) = running_allocations(LawKind::Pid, opts);
    assert_eq!(cycles, 500);
    assert_eq!(allocs, 0, "{allocs} allocations in {cycles} cycles");
}

#[test]
fn the_counter_counts() {
    // the counting allocator is installed: an allocation is seen
    assert!(rmc_test_support::allocations(|| vec![1u8; 16]) >= 1);
}
