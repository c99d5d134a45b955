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

fn data(file: &str) -> String {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data/urdf").join(file).to_str().unwrap().to_string()
}

/// `(stderr lines starting with "warning: ", JSON summary)` of `rmc sim ARGS --json`.
fn warned_json(args: &[&str]) -> (Vec<String>, Value) {
    let (ok, out, err) = rmc(args);
    // a run that does not converge is a result, not an error: exit status 0
    assert!(ok, "{err}");
    let warnings = err.lines().filter(|l| l.starts_with("warning: ")).map(String::from).collect();
    (warnings, serde_json::from_str(out.trim()).unwrap_or_else(|e| panic!("{e}: {out}")))
}

/// The number in `line` right after `prefix` (up to the next space or parenthesis).
fn number_after(line: &str, prefix: &str) -> f64 {
    let rest = &line[line.find(prefix).unwrap_or_else(|| panic!("no `{prefix}` in {line}")) + prefix.len()..];
    let end = rest.find([' ', ')']).unwrap_or(rest.len());
    rest[..end].parse().unwrap_or_else(|e| panic!("{e}: `{}` in {line}", &rest[..end]))
}

/// A joint held at a torque limit too small for it: the warning names it, its limit and its count, the
/// worst joint and its error, with the numbers of the JSON summary; the JSON has the per-joint counts by
/// joint name.
#[test]
fn a_saturated_joint_is_named_in_the_warning_and_the_json() {
    let gains = tempfile::NamedTempFile::new().unwrap();
    std::fs::write(gains.path(), "[common]\ntorque_limit = [87, 5, 87, 87, 12, 12, 12]\n").unwrap();
    let mut args = vec!["sim".to_string()];
    args.extend(panda_args());
    args.extend(["--controller", "pd-gravity", "--json", "--gains", gains.path().to_str().unwrap()].map(String::from));
    let refs: Vec<&str> = args.iter().map(|s| s.as_str()).collect();
    let (warnings, s) = warned_json(&refs);
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    let w = &warnings[0];
    let sat = &s["saturated_steps_per_joint"];
    let steps = sat["panda_joint2"].as_u64().unwrap();
    assert!(steps > 0, "{s}");
    let worst = s["final_error_per_coordinate"].as_object().unwrap();
    let (worst_name, worst_error) = worst
        .iter()
        .map(|(k, v)| (k.clone(), v.as_f64().unwrap()))
        .fold((String::new(), -1.0), |b, (k, v)| if v > b.1 { (k, v) } else { b });
    let fe = s["final_error"].as_f64().unwrap();
    let expected = format!(
        "warning: final error {fe:.2e} rad exceeds 1e-2 rad: worst joint {worst_name} ({worst_error:.2e} rad); likely cause: joint panda_joint2 saturated at its effort limit 5 N.m in {steps} of 3000 steps"
    );
    assert_eq!(w, &expected);
    assert_eq!(s["warning"].as_str().unwrap(), w.trim_start_matches("warning: "));
    // one entry per joint, in chain order, summing to at least the ticks at which any joint saturated
    let names: Vec<&String> = sat.as_object().unwrap().keys().collect();
    assert_eq!(names.len(), 7, "{sat}");
    let total: u64 = sat.as_object().unwrap().values().map(|v| v.as_u64().unwrap()).sum();
    assert!(total >= s["saturated_steps"].as_u64().unwrap(), "{s}");
    assert!(number_after(w, "final error ") > 1e-2);
}

/// A converged run prints no warning, and its JSON says so (`"warning": null`).
#[test]
fn a_converged_run_has_no_warning() {
    let (ok, out, err) = sim(&["--controller", "computed-torque", "--json"]);
    assert!(ok, "{err}");
    assert!(!err.contains("warning:"), "{err}");
    let s: Value = serde_json::from_str(out.trim()).unwrap();
    assert!(s["warning"].is_null(), "{out}");
    assert_eq!(s["saturated_steps_per_joint"]["panda_joint1"], 0, "{out}");
}

/// Task space: the warning names the worst tip coordinate in m.
#[test]
fn a_task_space_warning_names_the_coordinate() {
    let gains = tempfile::NamedTempFile::new().unwrap();
    std::fs::write(gains.path(), "[common]\ntorque_limit = [87, 4, 87, 87, 12, 12, 12]\n").unwrap();
    let mut args = vec!["sim".to_string()];
    args.extend(panda_args());
    args.extend(
        ["--controller", "task-space-pd", "--json", "--gains", gains.path().to_str().unwrap()].map(String::from),
    );
    let refs: Vec<&str> = args.iter().map(|s| s.as_str()).collect();
    let (warnings, s) = warned_json(&refs);
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    let w = &warnings[0];
    let per = s["final_error_per_coordinate"].as_object().unwrap();
    assert_eq!(per.keys().collect::<Vec<_>>(), ["x", "y", "z"], "{s}");
    assert!(w.starts_with("warning: final error ") && w.contains(" m exceeds 1e-2 m: worst coordinate "), "{w}");
    assert!(["x (", "y (", "z ("].iter().any(|c| w.contains(&format!("worst coordinate {c}"))), "{w}");
    assert!(w.contains("likely cause: joint panda_joint2 saturated at its effort limit 4 N.m in "), "{w}");
}

/// The built-in sine respects the velocity limits: on the Kinova Jaco (0.628 rad/s on its first joints)
/// it is scaled down, with a note naming the joint, and then tracked.
#[test]
fn the_builtin_sine_is_scaled_to_the_limits_with_a_note() {
    let urdf = data("kinova_j2s6s200.urdf");
    let (ok, out, err) =
        rmc(&["sim", "--urdf", &urdf, "--controller", "computed-torque", "--trajectory", "sine", "--json"]);
    assert!(ok, "{err}");
    let notes: Vec<&str> = err.lines().filter(|l| l.starts_with("note: ")).collect();
    assert_eq!(
        notes,
        ["note: --trajectory sine: motion scaled to 53.3 % of the built-in run: at full size joint j2s6s200_joint_1 would reach 0.942 rad/s, more than 80 % of its velocity limit 0.628318530718 rad/s"],
        "{err}"
    );
    let s: Value = serde_json::from_str(out.trim()).unwrap();
    assert!(s["final_error"].as_f64().unwrap() < 1e-2, "{out}");
    // a run within every limit is not scaled and says nothing
    let (ok, _, err) = sim(&["--controller", "computed-torque", "--trajectory", "sine", "--duration", "0.1"]);
    assert!(ok && !err.contains("note:"), "{err}");
}
