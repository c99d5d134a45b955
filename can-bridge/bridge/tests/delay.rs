//! The loop delay of each protocol through the bridge and the simulated drives, measured in
//! cycles with a torque step: a reference step of one joint at tick `k` steps the PD + gravity
//! controller's torque at tick `k`; the master then sees the drive apply it (its reported torque:
//! CiA 402 torque actual 0x6077, MIT reply torque) at tick `k + 1 + delay`. `delay = 0` would be a
//! command acting at once and measured at the next cycle.
//!
//! * CiA 402: the RPDO of tick `k` is latched at SYNC `k + 1` and acts over the period after it;
//!   TPDO1 at SYNC `k + 2` reports it: delay 1 (`rmc sim --delay-cycles 1`).
//! * MIT: the command of tick `k` acts at once, but its state is reported only in the reply to
//!   the next command (tick `k + 1`), which the master uses at tick `k + 2`: delay 1 as well — the
//!   measurement, not the command, is one period old.

mod common;

use common::*;
use rmc_bridge::{MasterOptions, Reference};
use rmc_can::BridgeConfig;
use rmc_core::control::LawKind;
use rmc_core::trajectory::{Hold, JointTrajectory, Quintic, Sequence};
use rmc_drive_sim::SimOptions;

const Q0: [f64; 2] = [0.3, -0.4];
/// The tick at which the reference steps.
const K_STEP: u64 = 50;
const RATE_HZ: f64 = 1000.0;

/// Runs the mixed planar arm (joint 1 CiA 402, joint 2 MIT) holding `Q0`, with joint `j`'s
/// reference stepping by `delta` between ticks `K_STEP − 1` and `K_STEP`; returns the tick of the
/// commanded torque step and the tick at which the master first sees the drive's torque follow.
fn torque_step(j: usize, delta: f64) -> (u64, u64) {
    let model = planar2();
    let text = PLANAR_MIXED.replace("master_id = 0x7E", "command_timeout_ms = 20\nmaster_id = 0x7E");
    let cfg = BridgeConfig::from_toml_str(&text).unwrap();
    let dt = 1.0 / RATE_HZ;
    let mut q1 = Q0.to_vec();
    q1[j] += delta;
    // hold until half a period before tick K_STEP, then a quintic over half a period: the
    // reference is Q0 at tick K_STEP − 1 and Q0 + δ from tick K_STEP on
    let trajectory = JointTrajectory::Sequence(
        Sequence::new(vec![
            JointTrajectory::Hold(Hold::new(&Q0, (K_STEP as f64 - 0.5) * dt).unwrap()),
            JointTrajectory::Quintic(Quintic::new(&Q0, &q1, 0.5 * dt).unwrap()),
            JointTrajectory::Hold(Hold::new(&q1, 1.0).unwrap()),
        ])
        .unwrap(),
    );
    let reference = Reference::Trajectory { trajectory, tolerance: 0.01 };
    let c = controller(&model, &cfg, LawKind::PdGravity);
    let sim_opts = SimOptions { torque_lag_s: 0.0, ..sim_options(Some(Q0.to_vec())) };
    let mut rig = Rig::with_configs(&model, &cfg, &cfg, c, reference, MasterOptions::default(), sim_opts);
    rig.log = false;
    rig.start();
    let mut rows = Vec::new();
    rig.each_cycle(K_STEP + 20, |r| {
        let c = r.master.last_cycle();
        if let Some(t) = c.tick {
            rows.push((t, c.tau_cmd[j], c.tau_measured[j]));
        }
    });
    assert!(rows.len() as u64 > K_STEP + 10, "{} ticks", rows.len());
    // the commanded step: the first tick after the start-up transient (brake release, 10 ticks)
    // whose command differs from the previous one by more than 1 N·m (the hold before it changes by
    // quantization only: < 0.02 N·m)
    let at = |k: u64| rows.iter().find(|r| r.0 == k).copied().unwrap();
    let k_cmd = rows.windows(2).find(|w| w[1].0 > 10 && (w[1].1 - w[0].1).abs() > 1.0).map(|w| w[1].0).unwrap();
    let (before, target) = (at(k_cmd - 1).1, at(k_cmd).1);
    // the drive's reported torque: the first tick it is within a quarter of the step of the new
    // command (torque quantization: 0.05 N·m CiA 402 ‰ steps, ~0.03 N·m MIT 12-bit steps, both far
    // below the step)
    let k_meas = rows
        .iter()
        .find(|r| r.0 > k_cmd && (r.2 - target).abs() < 0.25 * (target - before).abs())
        .map(|r| r.0)
        .unwrap_or_else(|| panic!("joint {j}: the drive never reported the new torque {target}: {rows:?}"));
    eprintln!("joint {j}: torque step {:.3} N·m at tick {k_cmd}, reported at tick {k_meas}", target - before);
    (k_cmd, k_meas)
}

#[test]
fn cia402_and_mit_joints_both_have_one_cycle_of_loop_delay() {
    for (j, protocol) in [(0, "CiA 402"), (1, "MIT")] {
        let (k_cmd, k_meas) = torque_step(j, 0.05);
        assert_eq!(k_cmd, K_STEP, "{protocol}: the command steps with the reference");
        let delay = k_meas - k_cmd - 1;
        assert_eq!(delay, 1, "{protocol}: measured {delay} cycles of delay");
    }
}
