//! The CiA 402 drive's holding brake in time: released the release delay after operation
//! enabled (a torque before that acts against the brake), applied when the drive leaves
//! operation enabled and holding after the engage delay; delays configurable, in whole periods.

mod common;

use common::*;
use rmc_can::BridgeConfig;
use rmc_drive_sim::{EventKind, SimOptions, DEFAULT_BRAKE_ENGAGE_MS, DEFAULT_BRAKE_RELEASE_MS};

fn bench(release_ms: f64, engage_ms: f64) -> Bench {
    let cfg = BridgeConfig::from_toml_str(PLANAR_CIA).unwrap();
    let opts = SimOptions { brake_release_ms: release_ms, brake_engage_ms: engage_ms, ..SimOptions::default() };
    let mut b = Bench::from_config(&planar2(), &cfg, opts);
    b.recv(0);
    b
}

/// The cycles (simulated ms) at which joint 1's brake changed, from the event log.
fn brake_changes(b: &Bench) -> Vec<(u64, bool)> {
    b.events
        .iter()
        .filter(|e| e.node == 1)
        .filter_map(|e| match e.kind {
            EventKind::Brake { engaged } => Some(((e.t_s * 1e3).round() as u64, engaged)),
            _ => None,
        })
        .collect()
}

#[test]
fn brake_releases_and_engages_after_its_delays() {
    assert_eq!((DEFAULT_BRAKE_RELEASE_MS, DEFAULT_BRAKE_ENGAGE_MS), (50.0, 30.0));
    for (release, engage) in [(50.0, 30.0), (0.0, 0.0), (7.0, 12.0), (2.5, 0.4)] {
        let mut b = bench(release, engage);
        b.enable(0, &[1]);
        let enabled_at = b.sim.cycles();
        // 600 ‰ = 30 N·m at joint 1 against its 100 N·m brake: nothing moves until it lets go.
        let q0 = b.q("joint1");
        let mut released_at = (!b.braked("joint1")).then_some(enabled_at);
        for _ in 0..100 {
            b.cycle(0, &[(1, 0x0F, 600)]);
            if released_at.is_none() && !b.braked("joint1") {
                released_at = Some(b.sim.cycles());
            }
            if released_at.is_none() {
                assert!((b.q("joint1") - q0).abs() < 1e-4, "held against 30 N·m at cycle {}", b.sim.cycles());
            }
        }
        let released_at = released_at.unwrap();
        // Whole periods: the first cycle at or after the delay.
        assert_eq!(released_at - enabled_at, release.ceil() as u64, "release {release} ms");
        assert!((b.q("joint1") - q0).abs() > 0.01, "moves once released");
        // Disable voltage: torque off at once, the brake holds after the engage delay.
        let off_at = b.sim.cycles() + 1;
        let mut engaged_at = None;
        for _ in 0..60 {
            b.cycle(0, &[(1, 0x00, 0)]);
            if engaged_at.is_none() && b.braked("joint1") {
                engaged_at = Some(b.sim.cycles());
            }
        }
        assert_eq!(engaged_at.unwrap() - off_at, engage.ceil() as u64, "engage {engage} ms");
        assert_eq!(
            brake_changes(&b),
            vec![(released_at, false), (engaged_at.unwrap(), true)],
            "release {release} ms, engage {engage} ms"
        );
    }
}

#[test]
fn torque_before_the_release_acts_against_the_brake() {
    // 2400 ‰ = 120 N·m > the 100 N·m holding torque: the brake slips before it is released.
    let mut b = bench(50.0, 30.0);
    b.enable(0, &[1]);
    let q0 = b.q("joint1");
    for _ in 0..20 {
        b.cycle(0, &[(1, 0x0F, 2400)]);
    }
    assert!(b.braked("joint1"), "still within the release delay");
    assert!(b.q("joint1") - q0 > 1e-3, "slipping brake: moved {}", b.q("joint1") - q0);
    assert!(b.sim.drive("joint1").unwrap().sample.tau > 99.0, "the motor produces the torque meanwhile");
}

#[test]
fn a_disabled_drive_keeps_its_brake_and_reenabling_restarts_the_delay() {
    let mut b = bench(50.0, 30.0);
    b.enable(0, &[1]);
    for _ in 0..20 {
        b.cycle(0, &[(1, 0x0F, 0)]);
    }
    // Disabled 20 ms after enabling: the brake never let go.
    for _ in 0..100 {
        b.cycle(0, &[(1, 0x06, 0)]);
        assert!(b.braked("joint1"));
    }
    assert!(brake_changes(&b).is_empty(), "{:?}", brake_changes(&b));
    let n = b.enable(0, &[1]) as u64;
    let enabled_at = b.sim.cycles();
    while b.braked("joint1") {
        b.cycle(0, &[(1, 0x0F, 0)]);
        assert!(b.sim.cycles() <= enabled_at + 50, "released 50 ms after enabling again ({n} cycles)");
    }
    assert_eq!(b.sim.cycles(), enabled_at + 50);
}
