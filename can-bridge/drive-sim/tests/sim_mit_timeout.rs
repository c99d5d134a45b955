//! Where an MIT motor's command timeout comes from: its joint's `command_timeout_ms` rounded up to
//! whole control periods, `--mit-timeout-cycles` ([`SimOptions::mit_timeout_cycles`]) over every
//! motor, `[safety] feedback_timeout_cycles` for a joint without one; and that the motor goes limp
//! after exactly that many periods without a command.

mod common;

use common::*;
use rmc_can::mit::{MitCommand, MitSpecial};
use rmc_can::BridgeConfig;
use rmc_drive_sim::{DriveView, SimOptions};

/// `PLANAR_MIT` (two MIT motors, `[safety] feedback_timeout_cycles = 4`) at `rate_hz` with
/// `command_timeout_ms` `t1` / `t2` on joint 1 / 2 (`None`: the key left out).
fn config(rate_hz: u32, t1: Option<u32>, t2: Option<u32>) -> BridgeConfig {
    let key = |t: Option<u32>| t.map(|ms| format!("\ncommand_timeout_ms = {ms}")).unwrap_or_default();
    let text = PLANAR_MIT
        .replace("rate_hz = 500", &format!("rate_hz = {rate_hz}"))
        .replace("max_torque_nm = 100.0", &format!("max_torque_nm = 100.0{}", key(t1)))
        .replace("max_torque_nm = 50.0", &format!("max_torque_nm = 50.0{}", key(t2)));
    let cfg = BridgeConfig::from_toml_str(&text).unwrap();
    for (j, t) in [("joint1", t1), ("joint2", t2)] {
        let p = match cfg.joint(j).unwrap().protocol {
            rmc_can::config::JointProtocol::Mit(p) => p,
            rmc_can::config::JointProtocol::Cia402(_) => panic!("{j} is MIT"),
        };
        assert_eq!(p.command_timeout_ms, t, "{j}: the key reached the configuration");
    }
    cfg
}

fn timeouts(b: &Bench) -> [u32; 2] {
    ["joint1", "joint2"].map(|j| match b.view(j) {
        DriveView::Mit { timeout_cycles, .. } => timeout_cycles,
        DriveView::Cia402 { .. } => panic!("{j} is MIT"),
    })
}

fn timed_out(b: &Bench, j: &str) -> bool {
    matches!(b.view(j), DriveView::Mit { timed_out: true, .. })
}

#[test]
fn command_timeout_ms_is_rounded_up_to_whole_periods_per_motor() {
    // Rates whose period is a whole number of ns, so that ⌈ms · rate / 1000⌉ in integers is the
    // exact expectation (no tolerance needed).
    for rate in [100u32, 125, 200, 250, 500, 1000] {
        for ms in [1u32, 2, 3, 5, 7, 10, 20, 33, 200] {
            let b = Bench::from_config(&planar2(), &config(rate, Some(ms), None), SimOptions::default());
            let expected = (ms * rate).div_ceil(1000).max(1);
            assert_eq!(timeouts(&b), [expected, 4], "{rate} Hz, {ms} ms; joint 2 without the key: [safety]");
            // the timeout in time is never shorter than configured, and less than one period longer
            let period_ms = 1000.0 / f64::from(rate);
            let t = f64::from(expected) * period_ms;
            assert!(t >= f64::from(ms) - 1e-9 && (t - f64::from(ms) < period_ms || expected == 1), "{rate} Hz {ms} ms");
        }
    }
    // The option overrides every motor's own.
    let opts = SimOptions { mit_timeout_cycles: Some(7), ..SimOptions::default() };
    let b = Bench::from_config(&planar2(), &config(500, Some(5), Some(20)), opts);
    assert_eq!(timeouts(&b), [7, 7]);
    let b = Bench::from_config(&planar2(), &config(500, None, None), SimOptions::default());
    assert_eq!(timeouts(&b), [4, 4], "no key: [safety] feedback_timeout_cycles");
}

#[test]
fn each_motor_goes_limp_after_its_own_timeout() {
    // 500 Hz (2 ms): joint 1 5 ms → 3 periods, joint 2 20 ms → 10 periods.
    let cfg = config(500, Some(5), Some(20));
    let r = cfg.joint("joint1").unwrap().mit_ranges().unwrap();
    let mut b = Bench::from_config(&planar2(), &cfg, SimOptions::default());
    assert_eq!(timeouts(&b), [3, 10]);
    b.sync(0); // SYNC-driven: cycles are counted in SYNCs, MIT frames do not end them
    let cmd = MitCommand { torque: 1.0, ..MitCommand::default() };
    for id in [1, 2] {
        b.mit(0, special(MitSpecial::EnterMotorMode, id), id, 0x7F, &r);
        b.mit(0, mit_cmd(cmd, id, &r), id, 0x7F, &r);
    }
    let mut at = [None; 2];
    for k in 1..=15u32 {
        b.sync(0);
        for (i, j) in ["joint1", "joint2"].iter().enumerate() {
            if timed_out(&b, j) && at[i].is_none() {
                at[i] = Some(k);
            }
        }
    }
    assert_eq!(at, [Some(4), Some(11)], "limp after more than 3 / 10 periods without a command");
}
