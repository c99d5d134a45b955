//! The binary cycle log: a versioned header and one record per cycle, each in its own length + CRC
//! frame, so that a file cut anywhere (the process killed mid-write, the disk full) still gives back
//! every record written before the cut.
//!
//! ```text
//! file   = MAGIC (8 bytes) · version (u32 LE) · frame(header) · frame(record)*
//! frame  = len (u32 LE) · crc32(payload) (u32 LE) · payload (len bytes)
//! header = bincode(LogHeader)            records = bincode(LogRecord)
//! ```
//!
//! bincode 2 with its `standard()` configuration (varint integers, little-endian IEEE 754 `f64`, so
//! the logged values are bit-exact). The writer thread encodes many records per wake-up and hands them
//! to the kernel in one write (a chunk); reading stops at the first frame that is incomplete or whose
//! CRC does not match — a torn tail — and reports where and how many bytes it ignored. A frame whose CRC
//! matches but which does not decode is an error (a format mismatch, not a torn write).

use std::io::{self, BufRead, Read, Write};
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::crc::crc32;
use super::sample::CycleSample;
use super::TelemetryError;

/// The first 8 bytes of a cycle log.
pub const MAGIC: [u8; 8] = *b"RMCBLOG\n";
/// The format version this code writes and reads.
pub const FORMAT_VERSION: u32 = 1;
/// Largest frame payload accepted on read, bytes (a garbage length is a torn tail, not an allocation).
pub const MAX_FRAME: usize = 1 << 20;

fn config() -> bincode::config::Configuration {
    bincode::config::standard()
}

/// What the log is of, written once at the start.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct LogHeader {
    /// [`FORMAT_VERSION`] of the writer.
    pub version: u32,
    /// Wall-clock time at the start of the run, ns since the Unix epoch.
    pub start_unix_ns: u64,
    /// Control rate, Hz.
    pub rate_hz: f64,
    /// Joint names, model order (the columns of every record).
    pub joints: Vec<String>,
    /// Control law name.
    pub controller: String,
    /// Free-form key/value pairs: the command line, the URDF and configuration paths, the trajectory.
    pub meta: Vec<(String, String)>,
}

/// One cycle, as read back (see [`CycleSample`] for the fields' meaning and units).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct LogRecord {
    /// Cycle number.
    pub cycle: u64,
    /// Controller tick, −1 when it did not step.
    pub tick: i64,
    /// Controller activated this cycle.
    pub activated: bool,
    /// Controller time, s.
    pub t: f64,
    /// Measured positions, rad.
    pub q: Vec<f64>,
    /// Measured velocities, rad/s.
    pub qd: Vec<f64>,
    /// Reference positions, rad.
    pub q_ref: Vec<f64>,
    /// Reference velocities, rad/s.
    pub qd_ref: Vec<f64>,
    /// Reference accelerations, rad/s².
    pub qdd_ref: Vec<f64>,
    /// Controller output before the safety layer, N·m.
    pub tau_ctrl: Vec<f64>,
    /// Commanded torques, N·m.
    pub tau_cmd: Vec<f64>,
    /// Measured torques, N·m.
    pub tau_meas: Vec<f64>,
    /// Statuswords.
    pub statusword: Vec<u16>,
    /// Wake-up latency, ns.
    pub wake_latency_ns: u32,
    /// Cycle time, ns.
    pub cycle_time_ns: u32,
    /// Master phase.
    pub phase: u8,
}

/// The borrowed form of [`LogRecord`] the writer encodes from a [`CycleSample`] (same field order, so
/// the same bytes), without allocating.
#[derive(Serialize)]
struct RecordRef<'a> {
    cycle: u64,
    tick: i64,
    activated: bool,
    t: f64,
    q: &'a [f64],
    qd: &'a [f64],
    q_ref: &'a [f64],
    qd_ref: &'a [f64],
    qdd_ref: &'a [f64],
    tau_ctrl: &'a [f64],
    tau_cmd: &'a [f64],
    tau_meas: &'a [f64],
    statusword: &'a [u16],
    wake_latency_ns: u32,
    cycle_time_ns: u32,
    phase: u8,
}

impl<'a> From<&'a CycleSample> for RecordRef<'a> {
    fn from(s: &'a CycleSample) -> Self {
        let n = s.joints();
        Self {
            cycle: s.cycle,
            tick: s.tick,
            activated: s.activated,
            t: s.t,
            q: &s.q[..n],
            qd: &s.qd[..n],
            q_ref: &s.q_ref[..n],
            qd_ref: &s.qd_ref[..n],
            qdd_ref: &s.qdd_ref[..n],
            tau_ctrl: &s.tau_ctrl[..n],
            tau_cmd: &s.tau_cmd[..n],
            tau_meas: &s.tau_meas[..n],
            statusword: &s.statusword[..n],
            wake_latency_ns: s.wake_latency_ns,
            cycle_time_ns: s.cycle_time_ns,
            phase: s.phase,
        }
    }
}

/// Largest encoded record: 9 sequences of [`super::MAX_JOINTS`] values and the scalars, with margin.
const RECORD_BUF: usize = 9 * (super::MAX_JOINTS * 9 + 9) + 64;

/// Encodes frames into a writer. Allocation-free after construction.
#[derive(Debug)]
pub struct LogEncoder<W: Write> {
    out: W,
    buf: Vec<u8>,
}

fn write_frame<W: Write>(out: &mut W, payload: &[u8]) -> io::Result<()> {
    let len = u32::try_from(payload.len()).map_err(|_| io::Error::other("frame too large"))?;
    out.write_all(&len.to_le_bytes())?;
    out.write_all(&crc32(payload).to_le_bytes())?;
    out.write_all(payload)
}

impl<W: Write> LogEncoder<W> {
    /// Writes the magic bytes, the version and the header frame.
    pub fn new(mut out: W, header: &LogHeader) -> Result<Self, TelemetryError> {
        let io = |e| TelemetryError::Io { path: "cycle log".into(), source: e };
        out.write_all(&MAGIC).map_err(io)?;
        out.write_all(&FORMAT_VERSION.to_le_bytes()).map_err(io)?;
        let h = LogHeader { version: FORMAT_VERSION, ..header.clone() };
        let payload =
            bincode::serde::encode_to_vec(&h, config()).map_err(|source| TelemetryError::Encode { source })?;
        write_frame(&mut out, &payload).map_err(io)?;
        Ok(Self { out, buf: vec![0; RECORD_BUF] })
    }

    /// Appends one record frame (buffered by `W`). Allocation-free.
    pub fn record(&mut self, s: &CycleSample) -> Result<(), TelemetryError> {
        let n = bincode::serde::encode_into_slice(RecordRef::from(s), &mut self.buf, config())
            .map_err(|source| TelemetryError::Encode { source })?;
        write_frame(&mut self.out, &self.buf[..n])
            .map_err(|e| TelemetryError::Io { path: "cycle log".into(), source: e })
    }

    /// The underlying writer.
    pub fn get_mut(&mut self) -> &mut W {
        &mut self.out
    }

    /// Gives the writer back.
    pub fn into_inner(self) -> W {
        self.out
    }
}

/// Where reading stopped early.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TornTail {
    /// File offset of the first frame not read.
    pub offset: u64,
    /// Bytes from there to the end of the file, ignored.
    pub ignored_bytes: u64,
}

/// A streaming reader of the record frames after the header.
#[derive(Debug)]
pub struct LogReader<R: BufRead> {
    input: R,
    header: LogHeader,
    offset: u64,
    torn: Option<TornTail>,
    payload: Vec<u8>,
}

/// Reads up to `buf.len()` bytes; fewer only at the end of input.
fn read_full<R: Read>(r: &mut R, buf: &mut [u8]) -> io::Result<usize> {
    let mut got = 0;
    while got < buf.len() {
        match r.read(&mut buf[got..]) {
            Ok(0) => break,
            Ok(n) => got += n,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(got)
}

enum FrameRead {
    Complete,
    /// Incomplete or bad checksum; `n` bytes consumed.
    Torn(u64),
}

fn read_frame<R: Read>(r: &mut R, payload: &mut Vec<u8>) -> io::Result<FrameRead> {
    let mut head = [0u8; 8];
    let got = read_full(r, &mut head)?;
    if got < 8 {
        return Ok(FrameRead::Torn(got as u64));
    }
    let len = u32::from_le_bytes([head[0], head[1], head[2], head[3]]) as usize;
    let crc = u32::from_le_bytes([head[4], head[5], head[6], head[7]]);
    if len > MAX_FRAME {
        return Ok(FrameRead::Torn(8));
    }
    payload.resize(len, 0);
    let got = read_full(r, payload)?;
    if got < len || crc32(payload) != crc {
        return Ok(FrameRead::Torn(8 + got as u64));
    }
    Ok(FrameRead::Complete)
}

impl<R: BufRead> LogReader<R> {
    /// Checks the magic bytes and the version and reads the header.
    pub fn new(mut input: R) -> Result<Self, TelemetryError> {
        let io = |e| TelemetryError::Io { path: "cycle log".into(), source: e };
        let mut start = [0u8; 12];
        let got = read_full(&mut input, &mut start).map_err(io)?;
        if got < 8 || start[..8] != MAGIC {
            return Err(TelemetryError::BadMagic);
        }
        if got < 12 {
            return Err(TelemetryError::NoHeader { reason: "the file ends inside the version" });
        }
        let found = u32::from_le_bytes([start[8], start[9], start[10], start[11]]);
        if found != FORMAT_VERSION {
            return Err(TelemetryError::UnsupportedVersion { found, supported: FORMAT_VERSION });
        }
        let mut payload = Vec::new();
        match read_frame(&mut input, &mut payload).map_err(io)? {
            FrameRead::Torn(_) => return Err(TelemetryError::NoHeader { reason: "torn or corrupt header frame" }),
            FrameRead::Complete => {}
        }
        let (header, _): (LogHeader, usize) = bincode::serde::decode_from_slice(&payload, config())
            .map_err(|source| TelemetryError::Decode { offset: 12, source })?;
        let offset = 12 + 8 + payload.len() as u64;
        Ok(Self { input, header, offset, torn: None, payload })
    }

    /// The header.
    #[must_use]
    pub fn header(&self) -> &LogHeader {
        &self.header
    }

    /// Where reading stopped on a torn tail (after the iterator returned `None`).
    #[must_use]
    pub fn torn_tail(&self) -> Option<TornTail> {
        self.torn
    }

    /// The next record; `Ok(None)` at the end of the file or at a torn tail.
    pub fn next_record(&mut self) -> Result<Option<LogRecord>, TelemetryError> {
        if self.torn.is_some() {
            return Ok(None);
        }
        let io = |e| TelemetryError::Io { path: "cycle log".into(), source: e };
        let at = self.offset;
        match read_frame(&mut self.input, &mut self.payload).map_err(io)? {
            FrameRead::Torn(0) => Ok(None),
            FrameRead::Torn(n) => {
                let mut rest = 0u64;
                let mut sink = [0u8; 4096];
                loop {
                    let k = self.input.read(&mut sink).map_err(io)?;
                    if k == 0 {
                        break;
                    }
                    rest += k as u64;
                }
                self.torn = Some(TornTail { offset: at, ignored_bytes: n + rest });
                Ok(None)
            }
            FrameRead::Complete => {
                let (r, _): (LogRecord, usize) = bincode::serde::decode_from_slice(&self.payload, config())
                    .map_err(|source| TelemetryError::Decode { offset: at, source })?;
                self.offset += 8 + self.payload.len() as u64;
                Ok(Some(r))
            }
        }
    }
}

impl<R: BufRead> Iterator for LogReader<R> {
    type Item = Result<LogRecord, TelemetryError>;
    fn next(&mut self) -> Option<Self::Item> {
        self.next_record().transpose()
    }
}

/// A whole cycle log.
#[derive(Debug, Clone, PartialEq)]
pub struct LogContents {
    /// The header.
    pub header: LogHeader,
    /// Every complete record.
    pub records: Vec<LogRecord>,
    /// Set when the file ends in a torn or corrupt frame.
    pub torn_tail: Option<TornTail>,
}

/// Reads a whole cycle log from `input`.
pub fn read_from<R: BufRead>(input: R) -> Result<LogContents, TelemetryError> {
    let mut r = LogReader::new(input)?;
    let mut records = Vec::new();
    while let Some(rec) = r.next_record()? {
        records.push(rec);
    }
    Ok(LogContents { header: r.header.clone(), records, torn_tail: r.torn })
}

/// Reads the cycle log at `path`.
pub fn read_log(path: &Path) -> Result<LogContents, TelemetryError> {
    let f = std::fs::File::open(path).map_err(|e| TelemetryError::io(path, e))?;
    read_from(io::BufReader::new(f)).map_err(|e| match e {
        TelemetryError::Io { source, .. } => TelemetryError::io(path, source),
        e => e,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn header() -> LogHeader {
        LogHeader {
            version: 0,
            start_unix_ns: 1_700_000_000_000_000_000,
            rate_hz: 250.0,
            joints: vec!["j1".into(), "j2".into(), "j3".into()],
            controller: "computed-torque".into(),
            meta: vec![("urdf".into(), "planar3.urdf".into())],
        }
    }

    fn sample(k: u64) -> CycleSample {
        let mut s = CycleSample::new(3).unwrap();
        s.cycle = k;
        s.tick = k as i64 - 2;
        s.activated = k == 2;
        s.t = k as f64 * 0.004;
        for i in 0..3 {
            let x = (k as f64 + i as f64).sin();
            s.q[i] = x;
            s.qd[i] = -x / 3.0;
            s.q_ref[i] = x + 1e-3;
            s.qd_ref[i] = x * 0.5;
            s.qdd_ref[i] = -x;
            s.tau_ctrl[i] = 1e3 * x + 1.0;
            s.tau_cmd[i] = 1e3 * x;
            s.tau_meas[i] = f64::from_bits(0x7FF0_0000_0000_0001 + k); // a NaN payload survives bit for bit
            s.statusword[i] = 0x0237 + i as u16;
        }
        s.wake_latency_ns = 1000 + k as u32;
        s.cycle_time_ns = 20_000;
        s.phase = 3;
        s
    }

    fn encoded(n: u64) -> (Vec<u8>, Vec<usize>) {
        let mut e = LogEncoder::new(Vec::new(), &header()).unwrap();
        let mut ends = vec![e.get_mut().len()];
        for k in 0..n {
            e.record(&sample(k)).unwrap();
            ends.push(e.get_mut().len());
        }
        (e.into_inner(), ends)
    }

    fn same(r: &LogRecord, s: &CycleSample) -> bool {
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        r.cycle == s.cycle
            && (r.tick, r.activated) == (s.tick, s.activated)
            && bits(&r.qd_ref) == bits(&s.qd_ref[..3])
            && bits(&r.qdd_ref) == bits(&s.qdd_ref[..3])
            && bits(&r.tau_ctrl) == bits(&s.tau_ctrl[..3])
            && r.t.to_bits() == s.t.to_bits()
            && bits(&r.q) == bits(&s.q[..3])
            && bits(&r.qd) == bits(&s.qd[..3])
            && bits(&r.q_ref) == bits(&s.q_ref[..3])
            && bits(&r.tau_cmd) == bits(&s.tau_cmd[..3])
            && bits(&r.tau_meas) == bits(&s.tau_meas[..3])
            && r.statusword == s.statusword[..3]
            && (r.wake_latency_ns, r.cycle_time_ns, r.phase) == (s.wake_latency_ns, s.cycle_time_ns, s.phase)
    }

    #[test]
    fn round_trip_is_bit_exact() {
        let (bytes, _) = encoded(50);
        let c = read_from(bytes.as_slice()).unwrap();
        assert_eq!(c.header.version, FORMAT_VERSION);
        assert_eq!(c.header.joints, header().joints);
        assert_eq!(c.torn_tail, None);
        assert_eq!(c.records.len(), 50);
        for (k, r) in c.records.iter().enumerate() {
            assert!(same(r, &sample(k as u64)), "record {k}");
        }
    }

    /// A kill can cut the file anywhere: at every byte offset inside the last two records the reader
    /// returns exactly the records that end at or before the cut, and reports the rest as a torn tail.
    #[test]
    fn truncated_anywhere_gives_every_complete_record() {
        let (bytes, ends) = encoded(6);
        let from = ends[ends.len() - 3];
        for cut in from..=bytes.len() {
            let c = read_from(&bytes[..cut]).unwrap();
            let complete = ends.iter().filter(|&&e| e <= cut).count() - 1;
            assert_eq!(c.records.len(), complete, "cut at {cut}");
            for (k, r) in c.records.iter().enumerate() {
                assert!(same(r, &sample(k as u64)));
            }
            let at_boundary = ends.contains(&cut);
            assert_eq!(c.torn_tail.is_some(), !at_boundary, "cut at {cut}");
            if let Some(t) = c.torn_tail {
                assert_eq!(t.offset as usize, ends[complete]);
                assert_eq!(t.offset + t.ignored_bytes, cut as u64);
            }
        }
    }

    #[test]
    fn a_flipped_byte_ends_the_log_there() {
        let (bytes, ends) = encoded(5);
        for pos in ends[2]..ends[3] {
            let mut b = bytes.clone();
            b[pos] ^= 0x5A;
            let c = read_from(b.as_slice()).unwrap();
            // the corrupted record and everything after it are ignored; records 0 and 1 survive
            assert_eq!(c.records.len(), 2, "byte {pos}");
            assert_eq!(c.torn_tail.map(|t| t.offset as usize), Some(ends[2]));
        }
    }

    #[test]
    fn header_problems_are_errors() {
        let (bytes, ends) = encoded(1);
        assert!(matches!(read_from(&b"RMCBLOX\n\x01\0\0\0"[..]), Err(TelemetryError::BadMagic)));
        let mut v = bytes.clone();
        v[8] = 9;
        assert!(matches!(read_from(v.as_slice()), Err(TelemetryError::UnsupportedVersion { found: 9, .. })));
        for cut in 12..ends[0] {
            assert!(matches!(read_from(&bytes[..cut]), Err(TelemetryError::NoHeader { .. })), "cut {cut}");
        }
    }

    #[test]
    fn sixteen_joints_fit_the_record_buffer() {
        let mut s = CycleSample::new(super::super::MAX_JOINTS).unwrap();
        s.cycle = u64::MAX;
        s.statusword = [u16::MAX; super::super::MAX_JOINTS];
        let mut e = LogEncoder::new(Vec::new(), &header()).unwrap();
        e.record(&s).unwrap();
        let c = read_from(e.into_inner().as_slice()).unwrap();
        assert_eq!(c.records[0].statusword.len(), super::super::MAX_JOINTS);
        assert!(CycleSample::new(17).is_err());
    }
}
