//! Deadlines: a poll late by more than a period skips the missed cycles (counted as overruns)
//! and sends one SYNC, never a burst; the next deadline is the next one of the original grid.

mod common;

use common::*;
use rmc_bridge::{Phase, Reference};

#[test]
fn a_late_poll_skips_missed_deadlines_without_a_burst() {
    let model = planar2();
    let mut rig = Rig::new(&model, PLANAR_CIA, Reference::Hold, sim_options(Some(vec![0.3, -0.4])));
    rig.start();
    rig.run_cycles(20);
    let period = rig.master.period_ns();
    let due = rig.master.next_deadline_ns();
    assert!(due >= rig.now, "the rig stands at a deadline");
    let grid = due % period;
    let syncs_before = rig.sent.iter().filter(|s| s.frame.raw_id() == 0x80).count();
    let cycles = rig.master.counters().cycles;
    // 3.5 periods late
    rig.now = due + 3 * period + period / 2;
    rig.step();
    let c = rig.master.counters();
    assert_eq!(c.overruns, 3);
    assert_eq!(c.cycles, cycles + 1, "one cycle run, not four");
    let syncs = rig.sent.iter().filter(|s| s.frame.raw_id() == 0x80).count() - syncs_before;
    assert_eq!(syncs, 1);
    // the next deadline is on the original grid, after now
    let next = rig.master.next_deadline_ns();
    assert_eq!(next % period, grid);
    assert!(next > due + 3 * period);
    rig.run_cycles(50);
    assert_eq!(rig.master.phase(), Phase::Running);
}
