//! The compute part of one control cycle of the 7-DOF Panda (example configuration: 4 CiA 402
//! drives on 2 buses, 3 MIT motors on 2 buses) with computed torque: SYNC + heartbeat encode,
//! decoding the cycle's 11 feedback frames (4 × TPDO1 + TPDO2, 3 MIT replies), watchdog,
//! reference, `Controller::step`, safety layer, encoding 4 RPDO1 + 3 MIT commands. Target ≤ 10 µs;
//! measured 1.0 µs (2026-12-15, the shared 2-core build host, `cargo bench -p rmc-bridge`).
//!
//! The master is brought to running against the drive simulator first; one cycle's feedback is
//! captured and fed again every iteration (the arm holds still), time advancing one period each.

#[path = "../tests/common/mod.rs"]
#[allow(unused_imports)]
mod common;

use std::hint::black_box;

use common::*;
use criterion::{criterion_group, criterion_main, Criterion};
use rmc_bridge::{BusFrames, MasterOptions, Phase, Reference};
use rmc_can::BridgeConfig;
use rmc_core::control::LawKind;

fn cycle(c: &mut Criterion) {
    let model = panda();
    let cfg = BridgeConfig::from_toml_str(PANDA_BRIDGE).unwrap();
    let mut rig = Rig::with_configs(
        &model,
        &cfg,
        &cfg,
        controller(&model, &cfg, LawKind::ComputedTorque),
        Reference::Hold,
        MasterOptions::default(),
        sim_options(Some(PANDA_READY.to_vec())),
    );
    rig.start();
    rig.run_cycles(150); // past the drives' first heartbeats (100 ms)
    let last = rig.master.counters().cycles - 1;
    let feedback: Vec<(usize, rmc_can::ClassicFrame)> = rig
        .received
        .iter()
        .filter(|s| s.cycle == last && matches!(s.frame.raw_id(), 0x181..=0x2FF | 0x7F))
        .map(|s| (s.bus, s.frame))
        .collect();
    assert_eq!(feedback.len(), 11, "{feedback:?}");
    // the drives' heartbeats (every 100 ms = 100 cycles), fed at their rate
    let mut heartbeats: Vec<(usize, rmc_can::ClassicFrame)> = Vec::new();
    for s in rig.received.iter().filter(|s| matches!(s.frame.raw_id(), 0x701..=0x77E) && s.frame.data() == [0x05]) {
        if !heartbeats.iter().any(|h| h.1.raw_id() == s.frame.raw_id()) {
            heartbeats.push((s.bus, s.frame));
        }
    }
    assert_eq!(heartbeats.len(), 4, "{heartbeats:?}");
    let mut master = rig.master.clone();
    let mut out = BusFrames::for_config(&cfg);
    let period = master.period_ns();
    let mut now = master.next_deadline_ns();
    let mut i = 0u64;
    let tick0 = master.last_cycle().tick.unwrap();
    c.bench_function("panda_cycle_computed_torque", |b| {
        b.iter(|| {
            master.poll(now, &mut out); // SYNC, heartbeat
            for (bus, f) in &feedback {
                master.on_frame(*bus, f, now);
            }
            i += 1;
            if i.is_multiple_of(100) {
                for (bus, f) in &heartbeats {
                    master.on_frame(*bus, f, now);
                }
            }
            let phase = master.poll(now, &mut out); // feedback complete: the computation
            out.clear();
            now += period;
            black_box(phase)
        })
    });
    // every iteration ran the whole cycle: still running, one controller tick each, nothing lost
    assert_eq!(master.phase(), Phase::Running, "{:?}", master.stop_cause());
    assert_eq!(master.last_cycle().tick.unwrap() - tick0, i);
    assert_eq!(master.counters().frames_lost, rig.master.counters().frames_lost);
}

criterion_group!(benches, cycle);
criterion_main!(benches);
