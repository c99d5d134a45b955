//! The telemetry rings and their writer thread.
//!
//! Two single-producer single-consumer rings (`rtrb`, wait-free push and pop): one of [`CycleSample`]s,
//! one of [`FrameSample`]s. The loop owns the [`TelemetrySink`] (the producers): a push copies into a
//! preallocated slot, or, when the ring is full, drops the sample and counts it — the loop never waits
//! for the disk. The writer thread owns the consumers: every [`TelemetryConfig::drain_every`] it drains
//! both rings, encodes the cycles into the binary log and the frames into the candump log, and hands
//! each file's new bytes to the kernel in one write (a chunk), so a killed process loses at most the
//! last drain interval. [`TelemetryWriter::finish`] drains what is left and closes the files.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::Duration;

use super::binlog::{LogEncoder, LogHeader};
use super::candump::write_line;
use super::sample::{CycleSample, FrameSample};
use super::{TelemetryError, CYCLE_LOG_FILE, FRAME_LOG_FILE};

/// Where and how to write.
#[derive(Debug, Clone)]
pub struct TelemetryConfig {
    /// Directory of the two files (created if missing).
    pub dir: PathBuf,
    /// Header of the binary log.
    pub header: LogHeader,
    /// Interface name of each bus index (for the candump lines).
    pub interfaces: Vec<String>,
    /// Wall-clock minus monotonic time, ns (turns [`FrameSample::t_ns`] into candump time).
    pub realtime_offset_ns: i128,
    /// Cycle samples the ring holds (default 4096: 4 s at 1 kHz).
    pub cycle_capacity: usize,
    /// Frame samples the ring holds (default 65536).
    pub frame_capacity: usize,
    /// Time between drains (default 10 ms).
    pub drain_every: Duration,
}

impl TelemetryConfig {
    /// Defaults for `dir` with `header` and the buses' interface names.
    #[must_use]
    pub fn new(dir: &Path, header: LogHeader, interfaces: Vec<String>) -> Self {
        Self {
            dir: dir.to_path_buf(),
            header,
            interfaces,
            realtime_offset_ns: i128::from(crate::rt::realtime_ns()) - i128::from(crate::rt::monotonic_ns()),
            cycle_capacity: 4096,
            frame_capacity: 65536,
            drain_every: Duration::from_millis(10),
        }
    }
}

/// The loop's end of the rings.
#[derive(Debug)]
pub struct TelemetrySink {
    cycles: rtrb::Producer<CycleSample>,
    frames: rtrb::Producer<FrameSample>,
    cycles_lost: u64,
    frames_lost: u64,
}

impl TelemetrySink {
    /// Queues a cycle; `false` (and counted) when the ring is full. Real-time: allocation-free, wait-free.
    pub fn push_cycle(&mut self, s: &CycleSample) -> bool {
        let ok = self.cycles.push(*s).is_ok();
        self.cycles_lost += u64::from(!ok);
        ok
    }

    /// Queues a frame; `false` (and counted) when the ring is full. Real-time: allocation-free, wait-free.
    pub fn push_frame(&mut self, f: FrameSample) -> bool {
        let ok = self.frames.push(f).is_ok();
        self.frames_lost += u64::from(!ok);
        ok
    }

    /// Queues a cycle, waiting (sleeping 0.5 ms at a time) while the ring is full, so that none is dropped;
    /// `false` (and counted) only when the writer thread is gone. Not real-time: for a loop on simulated
    /// time (`crate::lockstep`), which may outrun the disk.
    pub fn push_cycle_waiting(&mut self, s: &CycleSample) -> bool {
        let mut s = *s;
        loop {
            match self.cycles.push(s) {
                Ok(()) => return true,
                Err(rtrb::PushError::Full(back)) if !self.cycles.is_abandoned() => {
                    s = back;
                    std::thread::sleep(Duration::from_micros(500));
                }
                Err(_) => {
                    self.cycles_lost += 1;
                    return false;
                }
            }
        }
    }

    /// [`Self::push_cycle_waiting`] for a frame.
    pub fn push_frame_waiting(&mut self, f: FrameSample) -> bool {
        let mut f = f;
        loop {
            match self.frames.push(f) {
                Ok(()) => return true,
                Err(rtrb::PushError::Full(back)) if !self.frames.is_abandoned() => {
                    f = back;
                    std::thread::sleep(Duration::from_micros(500));
                }
                Err(_) => {
                    self.frames_lost += 1;
                    return false;
                }
            }
        }
    }

    /// Cycle samples dropped so far (ring full).
    #[must_use]
    pub const fn cycles_lost(&self) -> u64 {
        self.cycles_lost
    }

    /// Frame samples dropped so far (ring full).
    #[must_use]
    pub const fn frames_lost(&self) -> u64 {
        self.frames_lost
    }
}

/// What the writer thread wrote.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct WriterReport {
    /// Cycle records written.
    pub cycles: u64,
    /// Frame lines written.
    pub frames: u64,
    /// Chunks (drains with something to write).
    pub chunks: u64,
}

/// The writer thread.
#[derive(Debug)]
pub struct TelemetryWriter {
    stop: Arc<AtomicBool>,
    handle: Option<JoinHandle<Result<WriterReport, TelemetryError>>>,
    cycle_path: PathBuf,
    frame_path: PathBuf,
}

impl TelemetryWriter {
    /// Path of the binary cycle log.
    #[must_use]
    pub fn cycle_path(&self) -> &Path {
        &self.cycle_path
    }

    /// Path of the candump frame log.
    #[must_use]
    pub fn frame_path(&self) -> &Path {
        &self.frame_path
    }

    /// Stops the thread after a last drain and returns what it wrote (or its first I/O error).
    pub fn finish(mut self) -> Result<WriterReport, TelemetryError> {
        self.stop.store(true, Ordering::Release);
        match self.handle.take().map(JoinHandle::join) {
            Some(Ok(r)) => r,
            Some(Err(_)) => Err(TelemetryError::Thread { reason: "it panicked".into() }),
            None => Ok(WriterReport::default()),
        }
    }
}

impl Drop for TelemetryWriter {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Release);
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}

struct Drain {
    cycles: rtrb::Consumer<CycleSample>,
    frames: rtrb::Consumer<FrameSample>,
    log: LogEncoder<BufWriter<File>>,
    dump: BufWriter<File>,
    interfaces: Vec<String>,
    offset: i128,
    report: WriterReport,
    cycle_path: PathBuf,
    frame_path: PathBuf,
}

impl Drain {
    /// Moves everything queued into the files; `true` if there was anything.
    fn once(&mut self) -> Result<bool, TelemetryError> {
        let mut any = false;
        while let Ok(s) = self.cycles.pop() {
            self.log.record(&s).map_err(|e| self.at_cycle_path(e))?;
            self.report.cycles += 1;
            any = true;
        }
        while let Ok(f) = self.frames.pop() {
            let t = (i128::from(f.t_ns) + self.offset).max(0) as u64;
            let iface = self.interfaces.get(usize::from(f.bus)).map_or("can?", String::as_str);
            write_line(&mut self.dump, t, iface, &f.frame).map_err(|e| TelemetryError::io(&self.frame_path, e))?;
            self.report.frames += 1;
            any = true;
        }
        if any {
            self.log.get_mut().flush().map_err(|e| TelemetryError::io(&self.cycle_path, e))?;
            self.dump.flush().map_err(|e| TelemetryError::io(&self.frame_path, e))?;
            self.report.chunks += 1;
        }
        Ok(any)
    }

    fn at_cycle_path(&self, e: TelemetryError) -> TelemetryError {
        match e {
            TelemetryError::Io { source, .. } => TelemetryError::io(&self.cycle_path, source),
            e => e,
        }
    }
}

/// Creates the files (the binary log's header is written at once), the rings and the writer thread.
/// Not real-time (call before the loop).
pub fn spawn(cfg: TelemetryConfig) -> Result<(TelemetrySink, TelemetryWriter), TelemetryError> {
    std::fs::create_dir_all(&cfg.dir).map_err(|e| TelemetryError::io(&cfg.dir, e))?;
    let cycle_path = cfg.dir.join(CYCLE_LOG_FILE);
    let frame_path = cfg.dir.join(FRAME_LOG_FILE);
    let f = File::create(&cycle_path).map_err(|e| TelemetryError::io(&cycle_path, e))?;
    let mut log = LogEncoder::new(BufWriter::with_capacity(1 << 16, f), &cfg.header).map_err(|e| match e {
        TelemetryError::Io { source, .. } => TelemetryError::io(&cycle_path, source),
        e => e,
    })?;
    log.get_mut().flush().map_err(|e| TelemetryError::io(&cycle_path, e))?;
    let d = File::create(&frame_path).map_err(|e| TelemetryError::io(&frame_path, e))?;
    let (cp, cc) = rtrb::RingBuffer::new(cfg.cycle_capacity.max(1));
    let (fp, fc) = rtrb::RingBuffer::new(cfg.frame_capacity.max(1));
    let mut drain = Drain {
        cycles: cc,
        frames: fc,
        log,
        dump: BufWriter::with_capacity(1 << 16, d),
        interfaces: cfg.interfaces,
        offset: cfg.realtime_offset_ns,
        report: WriterReport::default(),
        cycle_path: cycle_path.clone(),
        frame_path: frame_path.clone(),
    };
    let stop = Arc::new(AtomicBool::new(false));
    let stop2 = Arc::clone(&stop);
    let every = cfg.drain_every;
    let handle = std::thread::Builder::new()
        .name("rmc-telemetry".into())
        .spawn(move || {
            loop {
                let stopping = stop2.load(Ordering::Acquire);
                drain.once()?;
                if stopping {
                    // one more pass after seeing the flag: everything pushed before it is written
                    drain.once()?;
                    return Ok(drain.report);
                }
                std::thread::sleep(every);
            }
        })
        .map_err(|e| TelemetryError::Thread { reason: e.to_string() })?;
    let sink = TelemetrySink { cycles: cp, frames: fp, cycles_lost: 0, frames_lost: 0 };
    Ok((sink, TelemetryWriter { stop, handle: Some(handle), cycle_path, frame_path }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::telemetry::{candump, read_log, LoggedFrame};

    #[test]
    fn everything_pushed_before_finish_is_written_in_order() {
        let dir = tempfile::tempdir().unwrap();
        let header = LogHeader { rate_hz: 1000.0, joints: vec!["a".into(), "b".into()], ..LogHeader::default() };
        let mut cfg = TelemetryConfig::new(dir.path(), header, vec!["vcan0".into(), "vcan1".into()]);
        cfg.realtime_offset_ns = 1_000_000_000_000;
        cfg.drain_every = Duration::from_millis(1);
        let (mut sink, writer) = spawn(cfg).unwrap();
        let mut s = CycleSample::new(2).unwrap();
        let mut pushed = 0;
        for k in 0..3000u64 {
            s.cycle = k;
            s.q[1] = k as f64;
            // a full ring drops (and counts); the writer catches up while we yield
            while !sink.push_cycle(&s) {
                std::thread::yield_now();
            }
            let mut frame = LoggedFrame { id: 0x181, len: 2, ..LoggedFrame::default() };
            frame.data[..2].copy_from_slice(&(k as u16).to_le_bytes());
            while !sink.push_frame(FrameSample { t_ns: k * 1000, bus: (k % 2) as u8, frame }) {
                std::thread::yield_now();
            }
            pushed += 1;
        }
        let report = writer.finish().unwrap();
        assert_eq!((report.cycles, report.frames), (pushed, pushed));
        let log = read_log(&dir.path().join(CYCLE_LOG_FILE)).unwrap();
        assert_eq!(log.records.len(), 3000);
        assert!(log.records.iter().enumerate().all(|(k, r)| r.cycle == k as u64 && r.q[1] == k as f64));
        assert_eq!(log.torn_tail, None);
        let dump =
            candump::read(std::io::BufReader::new(File::open(dir.path().join(FRAME_LOG_FILE)).unwrap())).unwrap();
        assert_eq!(dump.len(), 3000);
        assert_eq!(dump[1].interface, "vcan1");
        assert_eq!(dump[1].t_us, 1_000_000_000 + 1);
        assert_eq!(dump[2999].frame.payload(), &2999u16.to_le_bytes());
    }
}
