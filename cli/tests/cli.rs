//! `rmc dynamics` end to end: agreement with the Pinocchio oracle through the CLI, and clear errors.

use serde_json::{json, Value};
use std::process::Command;

const PANDA_ORACLE: &str = include_str!("../../core/tests/data/panda.json");
const UR5_ORACLE: &str = include_str!("../../core/tests/data/ur5.json");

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

fn flat(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(a) => a.iter().flat_map(flat).collect(),
        Value::Number(n) => vec![n.as_f64().unwrap()],
        other => panic!("not numeric: {other}"),
    }
}

fn rel(got: &Value, want: &Value) -> f64 {
    let (g, w) = (flat(got), flat(want));
    assert_eq!(g.len(), w.len());
    let scale = w.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(1e-300);
    g.iter().zip(&w).fold(0.0f64, |m, (a, b)| m.max((a - b).abs())) / scale
}

fn oracle_through_cli(oracle: &str, urdf: &str, extra: &[&str]) {
    let d: Value = serde_json::from_str(oracle).unwrap();
    let samples: Vec<Value> = d["samples"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| json!({"q": s["q"], "v": s["v"], "a": s["a"], "tau": s["aba_tau"]}))
        .collect();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("samples.json");
    std::fs::write(&path, json!({ "samples": samples }).to_string()).unwrap();
    let frames: Vec<String> = d["frames"].as_object().unwrap().keys().cloned().collect();
    let urdf_path = robots().join(urdf);
    let frames_arg = frames.join(",");
    let mut args = vec![
        "dynamics",
        "--urdf",
        urdf_path.to_str().unwrap(),
        "--frames",
        &frames_arg,
        "--samples",
        path.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let (ok, out, err) = rmc(&args);
    assert!(ok, "rmc failed: {err}");
    let o: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(o["joint_names"], d["joint_names"]);
    assert!(rel(&o["dynamic_params"], &d["dynamic_params"]) <= 1e-9);
    for (got, want) in o["samples"].as_array().unwrap().iter().zip(d["samples"].as_array().unwrap()) {
        for field in ["rnea", "M", "nle", "g", "regressor", "aba"] {
            let e = rel(&got[field], &want[field]);
            assert!(e <= 1e-9, "{field}: {e}");
        }
        for f in &frames {
            for field in ["placement", "jacobian_lwa"] {
                let e = rel(&got["frames"][f][field], &want["frames"][f][field]);
                assert!(e <= 1e-9, "{f}.{field}: {e}");
            }
        }
        let n = got["C"].as_array().unwrap().len();
        assert_eq!(n, got["rnea"].as_array().unwrap().len());
    }
}

#[test]
fn panda_dynamics_through_the_cli_match_pinocchio() {
    oracle_through_cli(
        PANDA_ORACLE,
        "panda.urdf",
        &["--lock", "panda_finger_joint1=0", "--lock", "panda_finger_joint2=0"],
    );
}

#[test]
fn ur5_dynamics_through_the_cli_match_pinocchio() {
    oracle_through_cli(UR5_ORACLE, "ur5.urdf", &[]);
}

fn error_for(samples: &str, extra: &[&str]) -> String {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.json");
    std::fs::write(&path, samples).unwrap();
    let urdf = robots().join("ur5.urdf");
    let mut args = vec!["dynamics", "--urdf", urdf.to_str().unwrap(), "--samples", path.to_str().unwrap()];
    args.extend_from_slice(extra);
    let (ok, out, err) = rmc(&args);
    assert!(!ok, "must fail; stdout: {out}");
    assert!(out.is_empty(), "no partial output on failure");
    err
}

#[test]
fn bad_input_is_a_clear_error_with_nonzero_exit() {
    let good = r#"{"samples": [{"q": [0,0,0,0,0,0], "v": [0,0,0,0,0,0], "a": [0,0,0,0,0,0]}]}"#;
    let e = error_for(r#"{"samples": [{"q": [0,0,0], "v": [0,0,0,0,0,0], "a": [0,0,0,0,0,0]}]}"#, &[]);
    assert!(e.contains("samples[0].q") && e.contains("expected 6"), "{e}");
    let e = error_for(r#"{"samples": [{"q": [NaN,0,0,0,0,0], "v": [0,0,0,0,0,0], "a": [0,0,0,0,0,0]}]}"#, &[]);
    assert!(e.starts_with("error:"), "{e}");
    let e = error_for(r#"{"samples": [{"q": [1e999,0,0,0,0,0], "v": [0,0,0,0,0,0], "a": [0,0,0,0,0,0]}]}"#, &[]);
    assert!(e.starts_with("error:"), "{e}");
    let e = error_for(&good[..good.len() - 5], &[]);
    assert!(e.contains("EOF") || e.contains("line"), "truncated JSON: {e}");
    let e = error_for(good, &["--frames", "no_such_frame"]);
    assert!(e.contains("no_such_frame"), "{e}");
    let e =
        error_for(r#"{"samples": [{"q": [0,0,0,0,0,0], "v": [0,0,0,0,0,0], "a": [0,0,0,0,0,0], "qdd": [1]}]}"#, &[]);
    assert!(e.contains("qdd"), "unknown key named: {e}");
    let e = error_for(good, &["--lock", "elbow_joint"]);
    assert!(e.contains("JOINT=VALUE"), "{e}");
    let e = error_for(good, &["--robot", "/no/such/robot.toml"]);
    assert!(e.contains("/no/such/robot.toml"), "{e}");
    // Panda without locked fingers: the error names the joint
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.json");
    std::fs::write(&path, good).unwrap();
    let urdf = robots().join("panda.urdf");
    let (ok, _, err) = rmc(&["dynamics", "--urdf", urdf.to_str().unwrap(), "--samples", path.to_str().unwrap()]);
    assert!(!ok && err.contains("panda_finger_joint"), "{err}");
}

#[test]
fn bench_json_reports_every_algorithm() {
    let urdf = robots().join("ur5.urdf");
    let (ok, out, err) =
        rmc(&["bench", "--urdf", urdf.to_str().unwrap(), "--json", "--calls", "200", "--repeats", "3"]);
    assert!(ok, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    for k in ["rnea_ns", "crba_ns", "gravity_ns", "nle_ns", "aba_ns", "coriolis_ns", "regressor_ns"] {
        let t = v[k].as_f64().unwrap_or(-1.0);
        assert!(t > 0.0 && t.is_finite(), "{k} = {t}");
    }
}
