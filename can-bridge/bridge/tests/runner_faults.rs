//! The runner surfaces transport trouble to the master: a bus-off error frame and a full transmit queue
//! (ENOBUFS) each stop the arm (exit status 1, the bus named), the SIGINT/SIGTERM flag stops it in order
//! (exit 0). Master + runner against `rmc_drive_sim::DriveSim` on the in-memory bus; the checks count
//! cycles.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use rmc_bridge::runner::{self, RunOutcome, RunnerOptions, Waiter};
use rmc_bridge::{Master, MasterOptions, Reference, StopCause, StopReason};
use rmc_can::transport::{BusErrorReport, BusState, Event, Filter, MemoryBus, MemoryEndpoint, PollSet, Transport};
use rmc_can::{BridgeConfig, ClassicFrame, TransportError};
use rmc_core::control::setup::ControllerSetup;
use rmc_core::control::LawKind;
use rmc_core::{LoadOptions, Model};
use rmc_drive_sim::runner::RunOptions;
use rmc_drive_sim::{DriveSim, SimOptions};

/// An endpoint whose transmit queue is "full" (ENOBUFS) from the `fail_from`-th frame on, for `fails`
/// frames.
struct Flaky {
    inner: MemoryEndpoint,
    sent: u64,
    fail_from: u64,
    fails: u64,
}

impl Transport for Flaky {
    type Frame = ClassicFrame;
    type Error = TransportError;
    fn send(&mut self, frame: &ClassicFrame) -> Result<(), TransportError> {
        self.sent += 1;
        if self.sent >= self.fail_from && self.sent < self.fail_from + self.fails {
            return Err(TransportError::TxQueueFull { interface: "can0".into() });
        }
        self.inner.send(frame)
    }
    fn receive(&mut self, timeout: Duration) -> Result<Option<Event<ClassicFrame>>, TransportError> {
        self.inner.receive(timeout)
    }
    fn set_filters(&mut self, filters: &[Filter]) -> Result<(), TransportError> {
        self.inner.set_filters(filters)
    }
}

struct FlakyWaiter;

impl Waiter<Flaky> for FlakyWaiter {
    fn wait(&mut self, buses: &mut [Flaky], timeout: Duration) -> Result<(), TransportError> {
        // one bus in these tests
        match buses.first_mut() {
            Some(b) => MemoryEndpoint::wait_any(std::slice::from_mut(&mut b.inner), timeout),
            None => Ok(()),
        }
    }
}

struct Setup {
    master: Master,
    bus: MemoryBus,
    stop_sim: Arc<AtomicBool>,
    drives: std::thread::JoinHandle<()>,
}

fn setup() -> Setup {
    // a timeout of 10 cycles and a wide feedback window: a loaded host that starves the drives' thread
    // for a few ms must not stop the arm
    let text = rmc_can_fixtures::PLANAR_CIA.replace("rate_hz = 1000", "rate_hz = 250")
        + "\n[safety]\nfeedback_timeout_cycles = 10\n";
    let cfg = BridgeConfig::from_toml_str(&text).expect("config");
    let model = Model::from_urdf_str(rmc_core::robots::PLANAR2_URDF, &LoadOptions::default()).expect("model");
    let controller =
        ControllerSetup::new(LawKind::from_name("pd-gravity").unwrap(), 250.0).build(&model, None).unwrap();
    let master = Master::new(
        &cfg,
        &model,
        controller,
        Reference::Hold,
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
    while bus.frames_sent().unwrap() < 2 {
        std::thread::yield_now();
    }
    Setup { master, bus, stop_sim, drives }
}

impl Setup {
    fn finish(self) {
        self.stop_sim.store(true, Ordering::SeqCst);
        self.drives.join().unwrap();
    }
}

fn opts(duration_s: Option<f64>) -> RunnerOptions {
    RunnerOptions { rt: rmc_bridge::rt::RtOptions::none(), duration_s, ..RunnerOptions::default() }
}

#[test]
fn bus_off_stops_the_arm() {
    let mut s = setup();
    let mut ours = vec![s.bus.endpoint().unwrap()];
    let bus = s.bus.clone();
    let injector = std::thread::spawn(move || {
        // once the arm runs (frames keep flowing), the controller goes bus-off
        while bus.frames_sent().unwrap() < 400 {
            std::thread::sleep(Duration::from_millis(1));
        }
        let report = BusErrorReport { class: 0x40, state: Some(BusState::BusOff), ..BusErrorReport::default() };
        bus.inject_error(report).unwrap();
    });
    let stop = AtomicBool::new(false);
    let o: RunOutcome = runner::run(&mut s.master, &mut ours, &stop, &opts(Some(10.0)), None).unwrap();
    injector.join().unwrap();
    s.finish();
    assert_eq!(o.exit_code(), 1, "{}", o.report);
    assert!(matches!(o.report.cause, StopCause::BusOff { bus: 0 }), "{:?}", o.report.cause);
    assert!(o.stats.bus_errors >= 1);
    // stopped long before the 10 s (2500 cycles)
    assert!(o.report.counters.cycles < 1500, "{} cycles", o.report.counters.cycles);
}

#[test]
fn a_full_transmit_queue_stops_the_arm_and_is_counted() {
    let mut s = setup();
    let mut ours = vec![Flaky { inner: s.bus.endpoint().unwrap(), sent: 0, fail_from: 300, fails: 3 }];
    let stop = AtomicBool::new(false);
    let o = runner::run_with(&mut s.master, &mut ours, FlakyWaiter, &stop, &opts(Some(10.0)), None).unwrap();
    s.finish();
    assert_eq!(o.exit_code(), 1, "{}", o.report);
    assert!(matches!(o.report.cause, StopCause::TxQueueFull { bus: 0 }), "{:?}", o.report.cause);
    assert!(o.stats.frames_lost >= 3, "{} frames lost", o.stats.frames_lost);
    assert_eq!(o.transport_error, None, "ENOBUFS is not fatal to the runner");
}

#[test]
fn the_stop_flag_stops_in_order() {
    let mut s = setup();
    let mut ours = vec![s.bus.endpoint().unwrap()];
    let stop = Arc::new(AtomicBool::new(false));
    let (stop2, bus) = (Arc::clone(&stop), s.bus.clone());
    let setter = std::thread::spawn(move || {
        while bus.frames_sent().unwrap() < 400 {
            std::thread::sleep(Duration::from_millis(1));
        }
        stop2.store(true, Ordering::SeqCst);
    });
    let o = runner::run(&mut s.master, &mut ours, &stop, &opts(None), None).unwrap();
    setter.join().unwrap();
    s.finish();
    assert_eq!(o.exit_code(), 0, "{}", o.report);
    assert!(matches!(o.report.cause, StopCause::Requested(StopReason::Interrupted)), "{:?}", o.report.cause);
}
