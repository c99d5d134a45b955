//! The frame log is read by can-utils: `log2long` parses each line with the same `parse_canframe` of
//! can-utils' `lib.c` that `canplayer` uses (canplayer itself needs CAN sockets to run). Skipped, with
//! a note, when can-utils is not installed (`.ci/run` installs it).

use std::io::Write;
use std::process::{Command, Stdio};

use rmc_bridge::telemetry::candump::write_line;
use rmc_bridge::telemetry::LoggedFrame;

fn frames() -> Vec<(u64, &'static str, LoggedFrame)> {
    let mut out = Vec::new();
    let mut seed = 0x1234_5678_9abc_def0u64;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        seed
    };
    for k in 0..200u64 {
        let r = next();
        let len = (r % 9) as u8;
        let extended = r & 0x100 != 0;
        let remote = r & 0x200 != 0 && r & 0x400 != 0;
        let mut f = LoggedFrame {
            id: if extended { (r >> 20) as u32 & 0x1FFF_FFFF } else { (r >> 20) as u32 & 0x7FF },
            extended,
            remote,
            len,
            ..LoggedFrame::default()
        };
        if !remote {
            f.data[..usize::from(len)].copy_from_slice(&next().to_le_bytes()[..usize::from(len)]);
        }
        out.push((1_718_000_000_000_000_000 + k * 1_000_123, ["can0", "vcan1"][(k % 2) as usize], f));
    }
    out
}

#[test]
fn log2long_reads_every_line_as_written() {
    let mut child = match Command::new("log2long").stdin(Stdio::piped()).stdout(Stdio::piped()).spawn() {
        Ok(c) => c,
        Err(e) => {
            eprintln!("note: log2long (can-utils) not available ({e}): skipped");
            return;
        }
    };
    let frames = frames();
    let mut text = Vec::new();
    for (t, iface, f) in &frames {
        write_line(&mut text, *t, iface, f).unwrap();
    }
    child.stdin.take().unwrap().write_all(&text).unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success());
    let out = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), frames.len(), "one output line per input line");
    for ((t, iface, f), line) in frames.iter().zip(&lines) {
        // `(sec.usec)  iface  ID   [len]  XX XX ...` or `remote request`
        let mut p = line.split_whitespace();
        let us = t / 1000;
        assert_eq!(p.next().unwrap(), format!("({}.{:06})", us / 1_000_000, us % 1_000_000), "{line}");
        assert_eq!(p.next().unwrap(), *iface, "{line}");
        let id = u32::from_str_radix(p.next().unwrap(), 16).unwrap();
        assert_eq!(id, f.id, "{line}");
        assert_eq!(p.next().unwrap(), format!("[{}]", f.len), "{line}");
        if f.remote {
            assert!(line.contains("remote request"), "{line}");
        } else {
            let bytes: Vec<u8> = p.take(usize::from(f.len)).map(|b| u8::from_str_radix(b, 16).unwrap()).collect();
            assert_eq!(bytes, f.payload(), "{line}");
        }
        // can-utils prints a 29-bit id as 8 digits, an 11-bit one as 3: the id kind survives
        let printed = line.split_whitespace().nth(2).unwrap();
        assert_eq!(printed.len(), if f.extended { 8 } else { 3 }, "{line}");
    }
}
