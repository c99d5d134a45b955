//! The loop delay of each protocol through the bridge and the simulated drives, measured in
//! cycles with a torque step: a reference step of one joint at tick `k` steps the PD + gravity
//! controller's torque at tick `k`; the master then sees the drive apply it (its reported torque:
//! CiA 402 torque actual 0x6077, MIT reply torque) at tick `k + 1 + delay`. `delay = 0` would be a
//! command acting at once and measured at the next cycle.
//!
//! * CiA 402: the RPDO of tick `k` is latched at SYNC `k + 1` and acts over the period after it;
//!   TPDO1 at SYNC `k + 2` reports it: delay 1 (`rmc sim --delay-cycles 1`).
//! * MIT in an arm with a CiA 402 bus: the command of tick `k` goes out right after SYNC `k + 1`
//!   and acts from then; the reply to the command of tick `k + 1` (after SYNC `k + 2`) reports it:
//!   delay 1, the same as CiA 402, and the replies sample the same instant as the TPDOs.
//!
//! And the consequence: computed torque on the mixed arm at 100 Hz tracks as well as on the
//! all-CiA 402 arm (it went unstable while the MIT commands went out at once; see the crate
//! documentation).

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

/// Max |q − q_ref| (rad) and max |q̇| (rad/s) of the planar arm under computed torque along the
/// quintic at 100 Hz for 3 s, and whether it is still running.
fn computed_torque_at_100_hz(text: &str) -> (f64, f64, bool) {
    let model = planar2();
    let cfg = BridgeConfig::from_toml_str(text).unwrap();
    let c = controller(&model, &cfg, LawKind::ComputedTorque);
    let opts = MasterOptions::default();
    let mut rig = Rig::with_configs(&model, &cfg, &cfg, c, Reference::Quintic, opts, sim_options(Some(Q0.to_vec())));
    rig.log = false;
    rig.start();
    let (mut e, mut v) = (0.0f64, 0.0f64);
    rig.each_cycle(300, |r| {
        let c = r.master.last_cycle();
        for j in 0..2 {
            e = e.max((c.q[j] - c.q_ref[j]).abs());
            v = v.max(c.qd[j].abs());
        }
    });
    (e, v, rig.master.phase() == rmc_bridge::Phase::Running)
}

#[test]
fn computed_torque_on_the_mixed_arm_at_100_hz_tracks_like_the_cia402_arm() {
    let cia = PLANAR_CIA
        .replace("rate_hz = 1000", "rate_hz = 100")
        .replace("heartbeat_ms = 100", "heartbeat_ms = 100\nheartbeat_timeout_ms = 300");
    let mixed = PLANAR_MIXED
        .replace("rate_hz = 1000", "rate_hz = 100")
        .replace("master_id = 0x7E", "command_timeout_ms = 200\nmaster_id = 0x7E");
    let (e_cia, v_cia, run_cia) = computed_torque_at_100_hz(&cia);
    let (e_mixed, v_mixed, run_mixed) = computed_torque_at_100_hz(&mixed);
    eprintln!("100 Hz computed torque: max error CiA 402 {e_cia:.2e} rad, mixed {e_mixed:.2e} rad; max speed {v_cia:.3} / {v_mixed:.3} rad/s");
    assert!(run_cia && run_mixed, "both still running (no velocity-limit stop)");
    // Measured: 0.3 mrad all CiA 402, 0.5 mrad mixed (MIT commands sent at once: 0.16 rad and a
    // stop at the 2 rad/s limit). The quintic peaks at 0.47 rad/s; bounds: 2 mrad (about 10× the
    // quantization of the MIT reply, 0.19 mrad at the joint) and 0.6 rad/s.
    assert!(e_cia < 2e-3 && e_mixed < 2e-3, "{e_cia} {e_mixed}");
    assert!(v_mixed < 0.6, "{v_mixed}");
}
