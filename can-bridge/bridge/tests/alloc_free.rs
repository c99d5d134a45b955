//! The functions the real-time loop calls per cycle make no allocation (a counting global allocator).

#[global_allocator]
static GLOBAL: rmc_test_support::Counting = rmc_test_support::Counting;

use rmc_bridge::rt::{monotonic_ns, Ticker};
use rmc_bridge::stats::LoopStats;
use rmc_bridge::telemetry::binlog::LogEncoder;
use rmc_bridge::telemetry::candump::write_line;
use rmc_bridge::telemetry::{spawn, CycleSample, FrameSample, LogHeader, LoggedFrame, TelemetryConfig};
use rmc_test_support::allocations;

#[test]
fn per_cycle_calls_do_not_allocate() {
    let mut stats = LoopStats::new();
    assert_eq!(allocations(|| (0..1000).for_each(|k| stats.record_cycle(k * 37, k * 101, k % 2))), 0);

    let mut ticker = Ticker::new(monotonic_ns(), 20_000);
    assert_eq!(allocations(|| (0..5).filter_map(|_| ticker.wait()).count()), 0);

    let dir = tempfile::tempdir().unwrap();
    let header = LogHeader { joints: vec!["a".into(); 7], ..LogHeader::default() };
    let (mut sink, writer) = spawn(TelemetryConfig::new(dir.path(), header.clone(), vec!["can0".into()])).unwrap();
    let sample = CycleSample::new(7).unwrap();
    let frame = FrameSample { t_ns: 1, bus: 0, frame: LoggedFrame { id: 0x181, len: 8, ..LoggedFrame::default() } };
    assert_eq!(
        allocations(|| {
            for _ in 0..100 {
                sink.push_cycle(&sample);
                sink.push_frame(frame);
            }
        }),
        0
    );
    writer.finish().unwrap();

    // the writer thread's encoders, too, once their buffers are warm
    let mut enc = LogEncoder::new(Vec::with_capacity(1 << 20), &header).unwrap();
    let mut dump = Vec::with_capacity(1 << 16);
    assert_eq!(
        allocations(|| {
            for _ in 0..100 {
                enc.record(&sample).unwrap();
                write_line(&mut dump, 1_718_000_000_000_000_000, "can0", &frame.frame).unwrap();
            }
        }),
        0
    );
}
