//! Host benchmark of the real-time loop's timing (not a CI gate): a 1 kHz absolute-deadline loop
//! ([`rmc_bridge::rt::Ticker`], `clock_nanosleep(TIMER_ABSTIME)`) on the in-memory bus, each cycle
//! sending a SYNC and 7 command frames and collecting the 7 replies of an echo "drive" thread, with the
//! wake-up latency and cycle time histograms ([`rmc_bridge::stats`]) and the missed deadlines — once
//! under `SCHED_FIFO` (+ `mlockall`) when permitted, once under the normal scheduler with a 1 ns timer
//! slack.
//!
//! ```sh
//! cargo run --release -p rmc-bridge --example loop_latency -- [SECONDS=60] [RATE_HZ=1000]
//! ```

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use embedded_can::Frame as _;
use rmc_bridge::rt::{self, monotonic_ns, RtOptions, Ticker};
use rmc_bridge::stats::LoopStats;
use rmc_can::transport::{Event, MemoryBus, Transport};
use rmc_can::ClassicFrame;

const JOINTS: u16 = 7;

fn echo(bus: &MemoryBus, stop: Arc<AtomicBool>) -> std::thread::JoinHandle<()> {
    let mut ep = bus.endpoint().expect("endpoint");
    std::thread::spawn(move || {
        while !stop.load(Ordering::Relaxed) {
            if let Ok(Some(Event::Frame { frame, .. })) = ep.receive(Duration::from_millis(5)) {
                let id = frame.raw_id();
                if (0x201..0x201 + u32::from(JOINTS)).contains(&id) {
                    if let Some(reply) = ClassicFrame::standard((id - 0x201 + 0x181) as u16, frame.data()) {
                        let _ = ep.send(&reply);
                    }
                }
            }
        }
    })
}

fn run(seconds: f64, rate: f64, opts: RtOptions) -> (String, LoopStats) {
    let bus = MemoryBus::new();
    let mut ep = bus.endpoint().expect("endpoint");
    let stop = Arc::new(AtomicBool::new(false));
    let drive = echo(&bus, Arc::clone(&stop));
    let handle = std::thread::spawn(move || {
        let report = rt::setup(&opts);
        for w in &report.warnings {
            eprintln!("warning: {w}");
        }
        let period = (1e9 / rate).round() as u64;
        let cycles = (seconds * rate) as u64;
        let mut stats = LoopStats::new();
        let mut ticker = Ticker::new(monotonic_ns() + 10 * period, period);
        let sync = ClassicFrame::standard(0x080, &[]).expect("sync");
        let mut k = 0u64;
        while k < cycles {
            let Some(tick) = ticker.wait() else { continue };
            // the replies of the previous cycle
            while let Ok(Some(_)) = ep.receive(Duration::ZERO) {
                stats.frames_received += 1;
            }
            let _ = ep.send(&sync);
            for j in 0..JOINTS {
                let cmd = ClassicFrame::standard(0x201 + j, &k.to_le_bytes()[..6]).expect("cmd");
                let _ = ep.send(&cmd);
            }
            stats.frames_sent += 1 + u64::from(JOINTS);
            let done = monotonic_ns();
            stats.record_cycle(tick.latency_ns(), done - tick.woke_ns, tick.skipped);
            k += 1;
        }
        // every command but the last cycle's is answered before the next wake-up unless it was lost
        stats.frames_lost = (u64::from(JOINTS) * k.saturating_sub(1)).saturating_sub(stats.frames_received);
        (report.to_string(), stats)
    });
    let out = handle.join().expect("loop thread");
    stop.store(true, Ordering::Relaxed);
    let _ = drive.join();
    out
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let seconds: f64 = args.first().and_then(|s| s.parse().ok()).unwrap_or(60.0);
    let rate: f64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(1000.0);
    println!(
        "loop_latency: {seconds} s at {rate} Hz per mode, in-memory bus, {JOINTS} joints echoed by a drive thread"
    );
    for (name, opts) in [("SCHED_FIFO", RtOptions::realtime()), ("SCHED_OTHER", RtOptions::none())] {
        let (achieved, stats) = run(seconds, rate, opts);
        println!("--- asked for {name}: got {achieved}");
        println!("{}", stats.summary());
    }
}
