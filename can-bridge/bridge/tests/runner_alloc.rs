//! The runner's cycle allocates nothing: the runner thread's allocations (a counting global allocator,
//! per thread) do not grow with the number of cycles. Two runs of the same set-up against
//! `rmc_drive_sim::DriveSim` on the in-memory bus, 100 and 300 cycles at 250 Hz, with telemetry on:
//! start-up and the final report allocate alike in both, so any allocation per cycle would show as
//! ≥ 200 more in the longer run.

#[global_allocator]
static GLOBAL: rmc_test_support::Counting = rmc_test_support::Counting;

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use rmc_bridge::runner::{self, RunnerOptions};
use rmc_bridge::telemetry::{self, LogHeader, TelemetryConfig};
use rmc_bridge::{Master, MasterOptions, Reference};
use rmc_can::transport::MemoryBus;
use rmc_can::{BridgeConfig, ClassicFrame};
use rmc_core::control::setup::ControllerSetup;
use rmc_core::control::LawKind;
use rmc_core::{LoadOptions, Model};
use rmc_drive_sim::runner::RunOptions;
use rmc_drive_sim::{DriveSim, SimOptions};
use rmc_test_support::allocations;

/// Runs the planar arm for `seconds` of control cycles; returns (allocations of the runner thread,
/// cycles run).
fn run(seconds: f64) -> (usize, u64) {
    // a timeout of 10 cycles and a wide feedback window: a loaded host that starves the drives' thread
    // for a few ms must not stop the arm
    let text = rmc_can_fixtures::PLANAR_CIA.replace("rate_hz = 1000", "rate_hz = 250")
        + "\n[safety]\nfeedback_timeout_cycles = 10\n";
    let cfg = BridgeConfig::from_toml_str(&text).expect("config");
    let model = Model::from_urdf_str(rmc_core::robots::PLANAR2_URDF, &LoadOptions::default()).expect("model");
    let controller =
        ControllerSetup::new(LawKind::from_name("pd-gravity").unwrap(), 250.0).build(&model, None).unwrap();
    let mut master = Master::new(
        &cfg,
        &model,
        controller,
        Reference::Quintic,
        MasterOptions { feedback_window: 0.9, ..MasterOptions::default() },
    )
    .unwrap();
    let mut sim: DriveSim<ClassicFrame> = DriveSim::new(&model, &cfg, &SimOptions::default()).unwrap();
    let bus = MemoryBus::new();
    let mut theirs = vec![bus.endpoint().unwrap()];
    let stop_sim = Arc::new(AtomicBool::new(false));
    let s2 = Arc::clone(&stop_sim);
    let drives = std::thread::spawn(move || {
        let _ = rmc_drive_sim::runner::run(&mut sim, &mut theirs, &s2, RunOptions::default(), &mut |_| {});
    });
    // the drives' power-on boot-ups go out before the master listens
    while bus.frames_sent().unwrap() < 2 {
        std::thread::yield_now();
    }
    let mut ours = vec![bus.endpoint().unwrap()];
    let dir = tempfile::tempdir().unwrap();
    let header = LogHeader { joints: model.joint_names(), ..LogHeader::default() };
    let (mut sink, writer) = telemetry::spawn(TelemetryConfig::new(dir.path(), header, vec!["can0".into()])).unwrap();
    let stop = AtomicBool::new(false);
    let opts =
        RunnerOptions { rt: rmc_bridge::rt::RtOptions::none(), duration_s: Some(seconds), ..RunnerOptions::default() };
    let mut outcome = None;
    let n = allocations(|| {
        outcome = Some(runner::run(&mut master, &mut ours, &stop, &opts, Some(&mut sink)).unwrap());
    });
    stop_sim.store(true, Ordering::SeqCst);
    drives.join().unwrap();
    writer.finish().unwrap();
    let outcome = outcome.unwrap();
    assert_eq!(outcome.exit_code(), 0, "{}", outcome.report);
    (n, outcome.report.counters.cycles)
}

#[test]
fn allocations_do_not_grow_with_cycles() {
    let (short, short_cycles) = run(0.4);
    let (long, long_cycles) = run(1.2);
    eprintln!("runner thread: {short} allocations for {short_cycles} cycles, {long} for {long_cycles}");
    assert!(long_cycles >= short_cycles + 190, "{short_cycles} and {long_cycles} cycles");
    // slack 20: start-up retries and notices that depend on timing, not one per cycle
    assert!(long <= short + 20, "{short} allocations for {short_cycles} cycles, {long} for {long_cycles}");
}
