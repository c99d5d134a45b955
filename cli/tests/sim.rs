//! `rmc sim` end to end: every law on the bundled arms through the CLI, outputs, and clear errors.

use serde_json::Value;
use std::process::Command;

fn robots() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../core/robots")
}

fn rmc(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_rmc")).args(args).output().expect("run rmc");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn panda_args() -> Vec<String> {
    let urdf = robots().join("panda.urdf");
    ["--urdf", urdf.to_str().unwrap(), "--lock", "panda_finger_joint1=0", "--lock", "panda_finger_joint2=0"]
        .iter()
        .map(|s| s.to_string())
        .collect()
}

fn sim(extra: &[&str]) -> (bool, String, String) {
    let mut a: Vec<String> = vec!["sim".into()];
    a.extend(panda_args());
    a.extend(extra.iter().map(|s| s.to_string()));
    let refs: Vec<&str> = a.iter().map(|s| s.as_str()).collect();
    rmc(&refs)
}

#[test]
fn every_controller_reaches_the_default_goal_through_the_cli() {
    let (ok, list, err) = rmc(&["sim", "--list", "--urdf", "x"]);
    assert!(ok, "{err}");
    let names: Vec<String> = list
        .lines()
        .filter(|l| !l.starts_with(' ') && !l.starts_with("common"))
        .map(|l| l.split_whitespace().next().unwrap().to_string())
        .collect();
    assert!(names.len() >= 2, "{list}");
    for name in &names {
        let (ok, out, err) = sim(&["--controller", name, "--json"]);
        assert!(ok, "{name}: {err}");
        let s: Value = serde_json::from_str(out.trim()).unwrap_or_else(|e| panic!("{name}: {e}: {out}"));
        for key in [
            "controller",
            "rms_error",
            "max_error",
            "final_error",
            "max_torque",
            "saturated_steps",
            "sim_time_s",
            "wall_time_s",
        ] {
            assert!(!s[key].is_null(), "{name}: no {key} in {out}");
        }
        assert_eq!(s["controller"], name.as_str());
        // the requirement of the default run: within 1e-2 rad (task space: 1e-2 m) at the end
        assert!(s["final_error"].as_f64().unwrap() < 1e-2, "{name}: {out}");
        assert!((s["sim_time_s"].as_f64().unwrap() - 3.0).abs() < 1e-9, "{out}");
    }
}

#[test]
fn out_dir_has_csv_and_plots() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().to_str().unwrap();
    let (ok, out, err) = sim(&["--controller", "computed-torque", "--duration", "0.5", "--out", d]);
    assert!(ok, "{err}");
    assert!(out.contains("final error"), "{out}");
    let csv = std::fs::read_to_string(dir.path().join("timeseries.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header.len(), 1 + 3 * 7 + 4, "{header:?}");
    assert_eq!(lines.count(), 500);
    for png in ["error.png", "torque.png"] {
        let bytes = std::fs::read(dir.path().join(png)).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{png} is a PNG");
    }
}

#[test]
fn bad_arguments_are_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let gains = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let unknown_key = gains("a.toml", "[computed_torque]\nKx = 3\n");
    let negative = gains("b.toml", "[computed_torque]\nKp = [1, 2, -3, 4, 5, 6, 7]\n");
    let wrong_len = gains("c.toml", "[computed_torque]\nKd = [1, 2]\n");
    let unknown_table = gains("d.toml", "[computed_torq]\nKd = 1\n");
    let nan = gains("e.toml", "[computed_torque]\nKd = nan\n");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["--controller", "no-such-law"], "unknown controller `no-such-law`"),
        (
            vec!["--controller", "computed-torque", "--gains", &unknown_key],
            "unknown parameter `Kx` in [computed_torque]",
        ),
        (vec!["--controller", "computed-torque", "--gains", &negative], "computed_torque.Kp[3]"),
        (vec!["--controller", "computed-torque", "--gains", &wrong_len], "expected 7 value(s)"),
        (vec!["--controller", "computed-torque", "--gains", &unknown_table], "unknown table [computed_torq]"),
        (vec!["--controller", "computed-torque", "--gains", &nan], "must be finite"),
        (vec!["--controller", "computed-torque", "--rate", "0"], "--rate"),
        (vec!["--controller", "computed-torque", "--trajectory", "/nonexistent.csv"], "/nonexistent.csv"),
    ];
    for (args, want) in cases {
        let (ok, _, err) = sim(&args);
        assert!(!ok, "{args:?} should fail");
        assert!(err.contains(want), "{args:?}: expected `{want}` in: {err}");
    }
}

#[test]
fn a_csv_reference_is_followed_from_its_first_point() {
    // a cubic-spline reference off the default start (joint 1 from 0.3 rad): the plant starts there at rest
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("ref.csv");
    let mut text = String::from("t,q1,q2,q3,q4,q5,q6,q7\n");
    for k in 0..=20 {
        let t = k as f64 * 0.1;
        let s = (std::f64::consts::PI * t / 2.0).sin();
        text += &format!("{t},{},{},0,-1.5,0,1.6,0\n", 0.3 + 0.2 * s, -0.3 * s);
    }
    std::fs::write(&path, text).unwrap();
    let (ok, out, err) = sim(&["--controller", "computed-torque", "--trajectory", path.to_str().unwrap(), "--json"]);
    assert!(ok, "{err}");
    let s: Value = serde_json::from_str(out.trim()).unwrap();
    assert!((s["sim_time_s"].as_f64().unwrap() - 2.0).abs() < 1e-9, "{out}");
    // started on the reference: the error never grows beyond the tracking error of a smooth move (1e-3 rad)
    assert!(s["max_error"].as_f64().unwrap() < 1e-3, "{out}");
    // a CSV with the wrong number of joints names the line
    std::fs::write(&path, "t,q1\n0,0\n1,0.1\n").unwrap();
    let (ok, _, err) = sim(&["--controller", "computed-torque", "--trajectory", path.to_str().unwrap()]);
    assert!(!ok && err.contains("line"), "{err}");
}
