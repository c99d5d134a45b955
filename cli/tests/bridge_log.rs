//! `rmc log` on telemetry files written by the bridge's own writer: summary, CSV (every complete record,
//! bit-exact values), PNG plot, a torn tail reported and ignored, the candump summary.

use rmc_bridge::telemetry::binlog::LogEncoder;
use rmc_bridge::telemetry::candump::write_line;
use rmc_bridge::telemetry::{CycleSample, LogHeader, LoggedFrame};
use std::process::Command;

fn rmc(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_rmc")).args(args).output().expect("run rmc");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn sample(k: u64) -> CycleSample {
    let mut s = CycleSample::new(2).unwrap();
    s.cycle = k;
    s.t = k as f64 / 250.0;
    s.q = [0.0; 16];
    s.q[0] = (k as f64 * 0.1).sin();
    s.q[1] = 1.0 / 3.0 + k as f64;
    s.q_ref[0] = s.q[0] + 1e-3;
    s.q_ref[1] = s.q[1];
    s.tau_cmd[0] = 12.5 * s.q[0];
    s.tau_meas[0] = 12.0 * s.q[0];
    s.statusword = [0x0237; 16];
    s
}

#[test]
fn csv_plot_and_torn_tail() {
    let dir = tempfile::tempdir().unwrap();
    let header = LogHeader {
        rate_hz: 250.0,
        joints: vec!["joint1".into(), "joint2".into()],
        controller: "pd-gravity".into(),
        ..LogHeader::default()
    };
    let mut e = LogEncoder::new(Vec::new(), &header).unwrap();
    for k in 0..100 {
        e.record(&sample(k)).unwrap();
    }
    let mut bytes = e.into_inner();
    bytes.truncate(bytes.len() - 5); // a kill in the middle of the last record
    let path = dir.path().join("cycles.rmclog");
    std::fs::write(&path, &bytes).unwrap();
    let p = path.to_str().unwrap();

    let (ok, out, err) = rmc(&["log", p]);
    assert!(ok, "{err}");
    assert!(out.contains("records         99"), "{out}");
    assert!(out.contains("pd-gravity") && out.contains("joint1, joint2"), "{out}");
    assert!(err.contains("torn tail"), "{err}");

    let (ok, out, _) = rmc(&["log", p, "--csv"]);
    assert!(ok);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 1 + 99, "header + every complete record");
    assert!(lines[0].starts_with("cycle,tick,activated,t [s],q_joint1 [rad],q_joint2 [rad],"), "{}", lines[0]);
    // values printed by Rust's shortest round-trip formatting parse back bit for bit
    for (k, line) in lines[1..].iter().enumerate() {
        let cols: Vec<&str> = line.split(',').collect();
        assert_eq!(cols[0], k.to_string());
        let s = sample(k as u64);
        assert_eq!(cols[4].parse::<f64>().unwrap().to_bits(), s.q[0].to_bits());
        assert_eq!(cols[5].parse::<f64>().unwrap().to_bits(), s.q[1].to_bits());
    }

    let csv = dir.path().join("out.csv");
    let png = dir.path().join("plot.png");
    let (ok, _, err) = rmc(&["log", p, "--csv", csv.to_str().unwrap(), "--plot", png.to_str().unwrap()]);
    assert!(ok, "{err}");
    assert_eq!(std::fs::read_to_string(&csv).unwrap().lines().count(), 100);
    let png_bytes = std::fs::read(&png).unwrap();
    assert_eq!(&png_bytes[..8], b"\x89PNG\r\n\x1a\n");
}

#[test]
fn frame_log_summary_and_errors() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("frames.log");
    let mut text = Vec::new();
    for k in 0..10u64 {
        let f = LoggedFrame { id: 0x80 + (k % 2) as u32, len: 0, ..LoggedFrame::default() };
        write_line(&mut text, 1_718_000_000_000_000_000 + k * 4_000_000, "vcan0", &f).unwrap();
    }
    std::fs::write(&path, &text).unwrap();
    let (ok, out, err) = rmc(&["log", path.to_str().unwrap()]);
    assert!(ok, "{err}");
    assert!(out.contains("frames          10"), "{out}");
    assert!(out.contains("vcan0    0x080          5"), "{out}");
    assert!(out.contains("span            0.036000 s"), "{out}");
    let (ok, _, err) = rmc(&["log", path.to_str().unwrap(), "--csv"]);
    assert!(!ok && err.contains("not one"), "{err}");
    let (ok, _, err) = rmc(&["log", dir.path().join("missing").to_str().unwrap()]);
    assert!(!ok && err.contains("missing"), "{err}");
}
