//! The drives' own clocks while no cycles run ([`DriveSim::idle`](rmc_drive_sim::DriveSim::idle)):
//! the CiA 402 heartbeat consumer and the MIT command timeout run on simulated time plus the
//! wall-clock time handed to `idle`, so a master that dies (no SYNC, no heartbeat, no command) is
//! noticed without anyone sending SYNC; while cycles run they count simulated time as before.
//! The wall-clock time is an input here (no clock is read): the tests are deterministic.

mod common;

use std::time::Duration;

use common::*;
use rmc_can::cia402::{sdo, DriveState, Emcy, NodeState, SdoData};
use rmc_can::mit::{MitCommand, MitSpecial};
use rmc_can::BridgeConfig;
use rmc_drive_sim::{DriveView, EventKind, SimOptions};

const MS: Duration = Duration::from_millis(1);

/// The CiA 402 planar arm (1 kHz: one cycle = 1 ms) with node 1 consuming node 127's heartbeat
/// with a 20 ms consumer time, both drives enabled, the master's heartbeat just received.
fn consuming() -> Bench {
    let mut b = Bench::new(&planar2(), PLANAR_CIA, SimOptions::default());
    let entry = sdo::heartbeat_consumer_entry(127, 20);
    b.sdo_write(0, 1, 0x1016, 1, SdoData::u32(entry)).unwrap();
    b.enable(0, &[1, 2]);
    b.heartbeat(0, 127, NodeState::Operational);
    b.recv(0);
    b
}

fn lost(b: &Bench) -> bool {
    matches!(b.view("joint1"), DriveView::Cia402 { heartbeat_lost: true, .. })
}

fn state(b: &Bench, joint: &str) -> DriveState {
    match b.view(joint) {
        DriveView::Cia402 { state, .. } => state,
        DriveView::Mit { .. } => panic!("{joint} is not CiA 402"),
    }
}

#[test]
fn consumer_counts_idle_time_like_simulated_time() {
    // Any split of the consumer time between cycles (simulated ms) and idle (wall-clock ms): not
    // lost at exactly 20 ms (the consumer reacts to "older than"), lost 1 ms later, whether that
    // last ms is a cycle or idle time. Exact: both clocks are integer nanoseconds.
    for cycles in [0u32, 1, 7, 19, 20] {
        for last_ms_idle in [true, false] {
            let mut b = consuming();
            let n0 = b.sim.cycles();
            for _ in 0..cycles {
                let f = b.cycle(0, &[(1, 0x0F, 0), (2, 0x0F, 0)]);
                assert!(f.emcys(1).is_empty(), "cycles {cycles}: no loss while cycles run within 20 ms");
            }
            b.idle(MS * (20 - cycles));
            let f = b.recv(0);
            assert!(f.emcys(1).is_empty() && !lost(&b), "cycles {cycles}: 20 ms is not more than 20 ms");
            assert_eq!(state(&b, "joint1"), DriveState::OperationEnabled);
            let f = if last_ms_idle {
                b.idle(MS);
                b.recv(0)
            } else {
                b.cycle(0, &[(1, 0x0F, 0), (2, 0x0F, 0)])
            };
            let e = f.emcys(1);
            assert_eq!(e.len(), 1, "cycles {cycles}, last ms idle {last_ms_idle}: one EMCY after 21 ms");
            assert_eq!((e[0].error_code, e[0].error_register), (Emcy::HEARTBEAT, 0x11));
            assert!(lost(&b));
            assert_eq!(state(&b, "joint1"), DriveState::QuickStopActive, "0x6007 default: quick stop");
            assert_eq!(state(&b, "joint2"), DriveState::OperationEnabled, "node 2 consumes no heartbeat");
            let extra = u64::from(!last_ms_idle);
            assert_eq!(b.sim.cycles(), n0 + u64::from(cycles) + extra, "idle time is not simulated time");
        }
    }
}

#[test]
fn a_dead_master_is_noticed_on_idle_time_alone_and_the_stop_runs_when_cycles_resume() {
    let mut b = consuming();
    let n0 = b.sim.cycles();
    // The runner's idle calls: every 50 ms poll after 100 ms without a cycle; the first one
    // already exceeds the 20 ms consumer time.
    b.idle(MS * 100);
    let e = b.recv(0).emcys(1);
    assert_eq!(e.len(), 1);
    assert_eq!(e[0].error_code, Emcy::HEARTBEAT);
    for _ in 0..10 {
        b.idle(MS * 50);
        assert!(b.recv(0).emcys(1).is_empty(), "one EMCY per loss");
    }
    assert_eq!(b.sim.cycles(), n0);
    let log = b.events_text().join("\n");
    assert!(log.contains("heartbeat of node 127 lost (> 20 ms)"), "{log}");
    // Simulated time stood still: the quick stop ramp has not run; it does with the next cycles.
    assert_eq!(state(&b, "joint1"), DriveState::QuickStopActive);
    let f = b.cycle(0, &[(1, 0x0F, 0), (2, 0x0F, 0)]);
    assert_eq!(seen(f.tpdo1(1).unwrap().statusword), Seen::QuickStop);
    assert!(f.emcys(1).is_empty(), "still one EMCY");
}

#[test]
fn a_heartbeat_during_idle_restarts_the_consumer() {
    let mut b = consuming();
    b.idle(MS * 15);
    b.heartbeat(0, 127, NodeState::Operational);
    b.idle(MS * 15);
    b.heartbeat(0, 127, NodeState::Operational);
    b.idle(MS * 20);
    assert!(b.recv(0).emcys(1).is_empty() && !lost(&b), "never more than 20 ms without a heartbeat");
    b.idle(Duration::from_nanos(1));
    assert_eq!(b.recv(0).emcys(1).len(), 1, "20 ms + 1 ns after the last heartbeat");
    // The heartbeat returns (while idle): EMCY 0x0000.
    b.heartbeat(0, 127, NodeState::Operational);
    let e = b.recv(0).emcys(1);
    assert!(e.len() == 1 && e[0].is_reset(), "{e:?}");
    assert!(!lost(&b));
}

#[test]
fn no_monitoring_before_the_first_heartbeat_even_when_idle() {
    // The consumer starts watching at the first heartbeat of its node (CiA 301): a master that
    // configures 0x1016 and is slow to start its cycles is not reported lost.
    let mut b = Bench::new(&planar2(), PLANAR_CIA, SimOptions::default());
    let entry = sdo::heartbeat_consumer_entry(127, 20);
    b.sdo_write(0, 1, 0x1016, 1, SdoData::u32(entry)).unwrap();
    for _ in 0..10 {
        b.idle(MS * 100);
    }
    assert!(b.recv(0).emcys(1).is_empty() && !lost(&b));
}

#[test]
fn mit_command_timeout_runs_on_idle_time() {
    // PLANAR_MIXED: 1 kHz, [safety] feedback_timeout_cycles = 3 → 3 ms without a command.
    let cfg = BridgeConfig::from_toml_str(PLANAR_MIXED).unwrap();
    let r = cfg.joint("joint2").unwrap().mit_ranges().unwrap();
    let mut b = Bench::from_config(&planar2(), &cfg, SimOptions::default());
    assert!(matches!(b.view("joint2"), DriveView::Mit { timeout_cycles: 3, .. }), "no command_timeout_ms: [safety]");
    b.sync(0); // SYNC-driven from here: MIT frames do not end cycles
    b.mit(1, special(MitSpecial::EnterMotorMode, 2), 2, 0x7E, &r);
    let cmd = MitCommand { torque: 1.0, ..MitCommand::default() };
    for cycles in [0u32, 1, 3] {
        b.mit(1, mit_cmd(cmd, 2, &r), 2, 0x7E, &r);
        for _ in 0..cycles {
            b.cycle(0, &[]);
        }
        b.idle(MS * (3 - cycles));
        assert!(
            matches!(b.view("joint2"), DriveView::Mit { timed_out: false, .. }),
            "{cycles} cycles + {} ms idle = 3 ms: not more than the timeout",
            3 - cycles
        );
        b.idle(Duration::from_nanos(1));
        assert!(matches!(b.view("joint2"), DriveView::Mit { timed_out: true, .. }), "{cycles} cycles");
        let timeouts = b.events.iter().filter(|e| matches!(e.kind, EventKind::CommandTimeout { cycles: 3 })).count();
        assert_eq!(timeouts as u32, [0u32, 1, 3].iter().position(|&c| c == cycles).unwrap() as u32 + 1);
    }
    // Limp: the reply's torque decays to 0 over the next cycles (torque lag 0.5 ms).
    for _ in 0..10 {
        b.cycle(0, &[]);
    }
    let (rep, _) = b.mit(1, special(MitSpecial::EnterMotorMode, 2), 2, 0x7E, &r);
    assert!(rep[0].torque.abs() <= r.t_reply.step(12), "{}", rep[0].torque);
}
