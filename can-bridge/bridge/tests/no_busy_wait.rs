//! No busy wait: the real-time runner against two drives on the in-memory bus (each side in its own
//! thread), node 1 answering SDOs at once and node 2 20 ms after each request
//! (`rmc_drive_sim::runner::RunOptions::sdo_delay`, wall clock). Node 1 is configured within
//! milliseconds; the start-up then waits ~30 × 20 ms for node 2, and the runner's thread must block in
//! that time (on the buses until an answer or the next SDO timeout), so its CPU time
//! (`CLOCK_THREAD_CPUTIME_ID`) stays ≤ 10 % of the start-up's wall time.
//!
//! Before the fix, a drive whose configuration was done while another's transfer was outstanding made the
//! master's next deadline 0 and the loop returned at once: it spun for the whole wait (the bridge at
//! `SCHED_FIFO` 80 starves the kernel's softirq thread on a one-core guest). Measured with this test on the
//! 2-core development host at load ≈ 16: 37.5 % CPU before the fix (the spinning thread shared the cores
//! with 16 others), 0.2 % after.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use rmc_bridge::runner::{self, RunnerOptions};
use rmc_bridge::{Master, MasterOptions, Reference};
use rmc_can::transport::MemoryBus;
use rmc_can::{BridgeConfig, ClassicFrame};
use rmc_core::control::setup::ControllerSetup;
use rmc_core::control::LawKind;
use rmc_core::{LoadOptions, Model};
use rmc_drive_sim::runner::RunOptions;
use rmc_drive_sim::{DriveSim, SimOptions};

/// Runs the planar CiA 402 arm against drives answering SDOs after `sdo_delay`; the outcome.
fn run(sdo_delay: Duration, master_cfg: &str, sim_cfg: &str) -> runner::RunOutcome {
    let cfg = BridgeConfig::from_toml_str(master_cfg).expect("config");
    let sim_cfg = BridgeConfig::from_toml_str(sim_cfg).expect("config");
    let model = Model::from_urdf_str(rmc_core::robots::PLANAR2_URDF, &LoadOptions::default()).expect("model");
    let rate = f64::from(cfg.master.rate_hz);
    let controller = ControllerSetup::new(LawKind::from_name("pd-gravity").unwrap(), rate).build(&model, None).unwrap();
    let opts = MasterOptions { feedback_window: 0.9, sdo_timeout_ms: 2000, ..MasterOptions::default() };
    let mut master = Master::new(&cfg, &model, controller, Reference::Hold, opts).unwrap();
    let mut sim: DriveSim<ClassicFrame> = DriveSim::new(&model, &sim_cfg, &SimOptions::default()).unwrap();
    let bus = MemoryBus::new();
    let mut theirs = vec![bus.endpoint().unwrap()];
    let stop_sim = Arc::new(AtomicBool::new(false));
    let s2 = Arc::clone(&stop_sim);
    let drives = std::thread::spawn(move || {
        let opts = RunOptions { sdo_delay, sdo_delay_nodes: 1 << 2, ..RunOptions::default() };
        rmc_drive_sim::runner::run(&mut sim, &mut theirs, &s2, opts, &mut |_| {}).map(|_| ())
    });
    while bus.frames_sent().unwrap() < 2 {
        std::thread::sleep(Duration::from_millis(1));
    }
    let mut ours = vec![bus.endpoint().unwrap()];
    let stop = AtomicBool::new(false);
    let opts =
        RunnerOptions { rt: rmc_bridge::rt::RtOptions::none(), duration_s: Some(0.2), ..RunnerOptions::default() };
    let outcome = runner::run(&mut master, &mut ours, &stop, &opts, None).unwrap();
    stop_sim.store(true, Ordering::SeqCst);
    drives.join().unwrap().unwrap();
    outcome
}

#[test]
fn the_start_up_blocks_while_a_slow_drive_answers() {
    let cfg = rmc_can_fixtures::PLANAR_CIA.replace("rate_hz = 1000", "rate_hz = 250")
        + "\n[safety]\nfeedback_timeout_cycles = 10\n";
    let outcome = run(Duration::from_millis(20), &cfg, &cfg);
    assert_eq!(outcome.exit_code(), 0, "{}", outcome.report);
    let s = outcome.startup.expect("the start-up ended");
    eprintln!("start-up: {s} ({} ns CPU of {} ns)", s.cpu_ns, s.wall_ns);
    // ≥ 30 transfers of node 2 at 20 ms each: the start-up really waited on it
    assert!(s.wall_ns >= 600_000_000, "start-up took only {s}: the SDO delay did not act");
    assert!(s.cpu_ns > 0, "no CPU time measured: the check would pass vacuously");
    assert!(s.cpu_share() <= 0.10, "the runner's thread used {s} while waiting for the drives");
}
