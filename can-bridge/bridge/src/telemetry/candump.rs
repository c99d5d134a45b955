//! The candump log format of can-utils (`candump -L`, read by `canplayer`, `log2asc`, `log2long` and
//! cantools' log reader), classic CAN frames only. One frame per line:
//!
//! ```text
//! (1718000000.123456) can0 123#DEADBEEF
//! (1718000000.123789) can1 18FF0102#01
//! (1718000000.124000) can0 701#R
//! (1718000000.124100) can0 20000040#0000000000000000
//! ```
//!
//! `(seconds.microseconds)` of the wall clock, the interface name, then can-utils' `lib.c`
//! `sprint_canframe` notation: an 11-bit id as 3 hex digits, a 29-bit id as 8, an error frame as 8 with
//! `CAN_ERR_FLAG` (0x20000000) set; after `#` the data bytes as upper-case hex pairs, or `R` and (if
//! non-zero) the DLC digit for a remote frame.

use std::fmt::Write as _;
use std::io::{self, BufRead, Write};

use super::TelemetryError;
use crate::rt::NS_PER_S;

/// `CAN_ERR_FLAG`: the id of an error frame.
const CAN_ERR_FLAG: u32 = 0x2000_0000;

/// One classic CAN frame as the log holds it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct LoggedFrame {
    /// Identifier (11 or 29 bits; for an error frame the error class bits, without `CAN_ERR_FLAG`).
    pub id: u32,
    /// 29-bit identifier.
    pub extended: bool,
    /// Remote frame (`len` is then its DLC).
    pub remote: bool,
    /// Error frame (controller error report).
    pub error: bool,
    /// Data length, bytes (0..=8).
    pub len: u8,
    /// Data (`len` bytes used).
    pub data: [u8; 8],
}

impl LoggedFrame {
    /// The data bytes in use.
    #[must_use]
    pub fn payload(&self) -> &[u8] {
        if self.remote {
            &[]
        } else {
            &self.data[..usize::from(self.len.min(8))]
        }
    }
}

/// One line of a candump log.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CandumpEntry {
    /// Wall-clock time, µs since the Unix epoch.
    pub t_us: u64,
    /// Interface name.
    pub interface: String,
    /// The frame.
    pub frame: LoggedFrame,
}

const HEX: &[u8; 16] = b"0123456789ABCDEF";

/// Writes one line for `frame` on `interface` at `t_unix_ns`. Allocation-free (the writer thread
/// calls it for every frame).
pub fn write_line<W: Write>(w: &mut W, t_unix_ns: u64, interface: &str, frame: &LoggedFrame) -> io::Result<()> {
    let us = t_unix_ns / 1000;
    write!(w, "({:010}.{:06}) {interface} ", us / 1_000_000, us % 1_000_000)?;
    if frame.error {
        write!(w, "{:08X}#", (frame.id & 0x1FFF_FFFF) | CAN_ERR_FLAG)?;
    } else if frame.extended {
        write!(w, "{:08X}#", frame.id & 0x1FFF_FFFF)?;
    } else {
        write!(w, "{:03X}#", frame.id & 0x7FF)?;
    }
    if frame.remote {
        w.write_all(b"R")?;
        if frame.len > 0 {
            w.write_all(&[HEX[usize::from(frame.len.min(8))]])?;
        }
    } else {
        let mut hex = [0u8; 16];
        let d = frame.payload();
        for (i, b) in d.iter().enumerate() {
            hex[2 * i] = HEX[usize::from(b >> 4)];
            hex[2 * i + 1] = HEX[usize::from(b & 0xF)];
        }
        w.write_all(&hex[..2 * d.len()])?;
    }
    w.write_all(b"\n")
}

/// The line [`write_line`] writes, as a string (without the newline).
#[must_use]
pub fn format_line(t_unix_ns: u64, interface: &str, frame: &LoggedFrame) -> String {
    let mut v = Vec::with_capacity(48);
    // writing into a Vec cannot fail
    let _ = write_line(&mut v, t_unix_ns, interface, frame);
    let mut s = String::from_utf8_lossy(&v).into_owned();
    s.pop();
    s
}

fn hex_digit(c: u8) -> Option<u8> {
    match c {
        b'0'..=b'9' => Some(c - b'0'),
        b'a'..=b'f' => Some(c - b'a' + 10),
        b'A'..=b'F' => Some(c - b'A' + 10),
        _ => None,
    }
}

fn hex_u32(s: &str) -> Option<u32> {
    if s.is_empty() || s.len() > 8 {
        return None;
    }
    s.bytes().try_fold(0u32, |a, c| Some(a << 4 | u32::from(hex_digit(c)?)))
}

/// Parses one line (without its newline). `line_no` names it in errors.
pub fn parse_line(text: &str, line_no: usize) -> Result<CandumpEntry, TelemetryError> {
    let err = |reason| TelemetryError::CandumpLine { line: line_no, reason, text: text.to_string() };
    let mut parts = text.split_whitespace();
    let (Some(ts), Some(iface), Some(frame)) = (parts.next(), parts.next(), parts.next()) else {
        return Err(err("expected `(sec.usec) interface id#data`"));
    };
    let ts = ts.strip_prefix('(').and_then(|t| t.strip_suffix(')')).ok_or_else(|| err("timestamp not in ( )"))?;
    let (sec, usec) = ts.split_once('.').ok_or_else(|| err("timestamp without `.`"))?;
    let sec: u64 = sec.parse().map_err(|_| err("timestamp seconds not a number"))?;
    if usec.len() != 6 {
        return Err(err("timestamp needs 6 digits of microseconds"));
    }
    let usec: u64 = usec.parse().map_err(|_| err("timestamp microseconds not a number"))?;
    let (id, data) = frame.split_once('#').ok_or_else(|| err("frame without `#`"))?;
    if data.starts_with('#') {
        return Err(err("CAN FD frames (`##`) are not supported"));
    }
    let raw = hex_u32(id).ok_or_else(|| err("id not 3 or 8 hex digits"))?;
    let mut f = LoggedFrame::default();
    match id.len() {
        3 if raw <= 0x7FF => f.id = raw,
        8 if raw & CAN_ERR_FLAG != 0 => {
            f.error = true;
            f.id = raw & 0x1FFF_FFFF;
        }
        8 if raw <= 0x1FFF_FFFF => {
            f.extended = true;
            f.id = raw;
        }
        _ => return Err(err("id not 3 or 8 hex digits")),
    }
    let bytes = data.as_bytes();
    if let Some(rest) = data.strip_prefix(['R', 'r']) {
        f.remote = true;
        f.len = match rest.as_bytes() {
            [] => 0,
            [d] => hex_digit(*d).filter(|&d| d <= 8).ok_or_else(|| err("remote frame DLC not 0..8"))?,
            _ => return Err(err("remote frame DLC not one digit")),
        };
    } else {
        let clean: Vec<u8> = bytes.iter().copied().filter(|&c| c != b'.').collect();
        if clean.len() & 1 != 0 || clean.len() > 16 {
            return Err(err("data not 0..8 hex byte pairs"));
        }
        for (i, pair) in clean.chunks(2).enumerate() {
            let (Some(h), Some(l)) = (hex_digit(pair[0]), hex_digit(pair[1])) else {
                return Err(err("data not hex"));
            };
            f.data[i] = h << 4 | l;
        }
        f.len = (clean.len() / 2) as u8;
    }
    Ok(CandumpEntry { t_us: sec * 1_000_000 + usec, interface: iface.to_string(), frame: f })
}

/// Reads every line of a candump log; empty lines are skipped. A last line without its newline that
/// does not parse (a torn tail) is ignored; any other bad line is an error.
pub fn read<R: BufRead>(r: R) -> Result<Vec<CandumpEntry>, TelemetryError> {
    let mut out = Vec::new();
    let mut text = String::new();
    let mut r = r;
    let mut line_no = 0;
    loop {
        text.clear();
        let n = r.read_line(&mut text).map_err(|source| TelemetryError::Io { path: "candump log".into(), source })?;
        if n == 0 {
            return Ok(out);
        }
        line_no += 1;
        let complete = text.ends_with('\n');
        let line = text.trim_end();
        if line.is_empty() {
            continue;
        }
        match parse_line(line, line_no) {
            Ok(e) => out.push(e),
            Err(_) if !complete => return Ok(out),
            Err(e) => return Err(e),
        }
    }
}

/// Seconds and microseconds of a wall-clock time in ns, as candump prints them (`1718000000.123456`).
#[must_use]
pub fn timestamp(t_unix_ns: u64) -> String {
    let mut s = String::new();
    let _ = write!(s, "{}.{:06}", t_unix_ns / NS_PER_S, (t_unix_ns % NS_PER_S) / 1000);
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn frame(id: u32, extended: bool, data: &[u8]) -> LoggedFrame {
        let mut f = LoggedFrame { id, extended, len: data.len() as u8, ..LoggedFrame::default() };
        f.data[..data.len()].copy_from_slice(data);
        f
    }

    #[test]
    fn lines_as_can_utils_prints_them() {
        let t = 1_718_000_000_123_456_789;
        assert_eq!(
            format_line(t, "can0", &frame(0x123, false, &[0xDE, 0xAD, 0xBE, 0xEF])),
            "(1718000000.123456) can0 123#DEADBEEF"
        );
        assert_eq!(format_line(t, "vcan1", &frame(0x18FF0102, true, &[1])), "(1718000000.123456) vcan1 18FF0102#01");
        assert_eq!(format_line(5_000, "can0", &frame(0x80, false, &[])), "(0000000000.000005) can0 080#");
        let rtr = LoggedFrame { id: 0x701, remote: true, len: 1, ..LoggedFrame::default() };
        assert_eq!(format_line(t, "can0", &rtr), "(1718000000.123456) can0 701#R1");
        let err = LoggedFrame { id: 0x40, error: true, len: 8, ..LoggedFrame::default() };
        assert_eq!(format_line(t, "can0", &err), "(1718000000.123456) can0 20000040#0000000000000000");
        assert_eq!(timestamp(t), "1718000000.123456");
    }

    proptest! {
        /// write → parse gives the same frame, interface and time (to the microsecond the format keeps).
        #[test]
        fn round_trip(
            id in 0u32..0x2000_0000, extended: bool, remote: bool, error: bool,
            data in proptest::collection::vec(any::<u8>(), 0..=8),
            t in 0u64..4_000_000_000_000_000_000, bus in 0usize..4,
        ) {
            let mut f = frame(if extended || error { id } else { id & 0x7FF }, extended && !error, &data);
            f.error = error;
            if remote && !error {
                f.remote = true;
                f.data = [0; 8];
            }
            let iface = ["can0", "can1", "vcan2", "my_bus3"][bus];
            let mut buf = Vec::new();
            write_line(&mut buf, t, iface, &f).unwrap();
            let e = read(buf.as_slice()).unwrap();
            prop_assert_eq!(e.len(), 1);
            prop_assert_eq!(&e[0].interface, iface);
            prop_assert_eq!(e[0].t_us, t / 1000);
            prop_assert_eq!(e[0].frame, f);
        }
    }

    #[test]
    fn torn_last_line_is_ignored_bad_lines_are_not() {
        let text = "(1.000001) can0 123#01\n(1.000002) can0 12";
        let e = read(text.as_bytes()).unwrap();
        assert_eq!(e.len(), 1);
        assert!(read("(1.000001) can0 123#0\n".as_bytes()).is_err());
        assert!(read("(1.000001) can0 1234#00\n".as_bytes()).is_err());
        assert!(read("(1.000001) can0 123##100\n".as_bytes()).is_err());
        assert!(read("1.000001 can0 123#00\n".as_bytes()).is_err());
        assert!(read("(1.000001) can0 123#001122334455667788\n".as_bytes()).is_err());
        // dots between bytes (`candump -L` does not print them, canplayer accepts them)
        assert_eq!(read("(1.000001) can0 123#01.02\n".as_bytes()).unwrap()[0].frame.payload(), &[1, 2]);
    }
}
