//! What a new user meets first, message by message: a closed pipe, negative numbers, a mistyped
//! trajectory, `--list` without an arm, the defaults of a bridge configuration, the CSV and plot
//! conventions, `rmc info`'s friction and effort columns, and a broken URDF.

use rmc_bridge::telemetry::binlog::LogEncoder;
use rmc_bridge::telemetry::{CycleSample, LogHeader};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn root(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(p)
}

fn rmc(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_rmc")).args(args).output().expect("run rmc");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn ur5() -> String {
    root("core/robots/ur5.urdf").to_str().unwrap().to_string()
}

/// A two-joint cycle log like the bridge writes (joints `joint1`, `joint2`), `records` cycles.
fn cycle_log(dir: &Path, records: u64) -> PathBuf {
    let header = LogHeader {
        rate_hz: 250.0,
        joints: vec!["joint1".into(), "joint2".into()],
        controller: "pd-gravity".into(),
        ..LogHeader::default()
    };
    let mut e = LogEncoder::new(Vec::new(), &header).unwrap();
    for k in 0..records {
        let mut s = CycleSample::new(2).unwrap();
        s.cycle = k;
        s.t = k as f64 / 250.0;
        s.q[0] = (k as f64 * 0.1).sin();
        s.q_ref[0] = s.q[0] + 1e-3;
        e.record(&s).unwrap();
    }
    let path = dir.join("cycles.rmclog");
    std::fs::write(&path, e.into_inner()).unwrap();
    path
}

/// Runs `rmc args` with its stdout a pipe whose reading end is closed before `rmc` writes (as `| head -0`
/// would); returns how it ended and its stderr.
fn with_closed_stdout(args: &[&str]) -> (std::process::ExitStatus, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_rmc"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn rmc");
    drop(child.stdout.take());
    let out = child.wait_with_output().expect("wait for rmc");
    (out.status, String::from_utf8_lossy(&out.stderr).into_owned())
}

#[test]
fn a_closed_pipe_ends_every_printing_command_quietly() {
    use std::os::unix::process::ExitStatusExt;
    let dir = tempfile::tempdir().unwrap();
    let log = cycle_log(dir.path(), 5000);
    let (log, urdf) = (log.to_str().unwrap(), ur5());
    let config = root("can-bridge/examples/ur5.toml");
    let samples = dir.path().join("s.json");
    std::fs::write(&samples, r#"{"samples": [{"q": [0,0,0,0,0,0], "v": [0,0,0,0,0,0], "a": [0,0,0,0,0,0]}]}"#).unwrap();
    let cases: Vec<Vec<&str>> = vec![
        vec!["info", "--urdf", &urdf],
        vec!["sim", "--urdf", &urdf, "--duration", "0.05"],
        vec!["sim", "--urdf", &urdf, "--duration", "0.05", "--json"],
        vec!["sim", "--list"],
        vec!["dynamics", "--urdf", &urdf, "--samples", samples.to_str().unwrap()],
        vec!["bench", "--urdf", &urdf, "--calls", "10", "--repeats", "1"],
        vec!["dbc", "--config", config.to_str().unwrap()],
        vec!["log", log],
        vec!["log", log, "--csv"],
        vec!["--help"],
        vec!["sim", "--help"],
    ];
    for args in &cases {
        let (status, err) = with_closed_stdout(args);
        // SIGPIPE's default action (the shell shows 141), or a clean exit
        let quiet = status.success() || status.signal() == Some(libc::SIGPIPE);
        assert!(quiet, "rmc {}: {status:?}, stderr: {err}", args.join(" "));
        for noise in ["panicked", "backtrace", "Broken pipe", "error:"] {
            assert!(!err.contains(noise), "rmc {}: `{noise}` on stderr: {err}", args.join(" "));
        }
    }
}

#[test]
fn negative_numbers_are_values_with_the_commands_own_message() {
    let urdf = ur5();
    for (flag, value, message) in [
        ("--duration", "-1", "error: --duration -1 must be > 0 s\n"),
        ("--rate", "-5", "error: --rate -5 must be a positive number of Hz\n"),
        ("--payload", "-1.5", "error: --payload -1.5 must be ≥ 0 kg\n"),
        ("--noise", "-2", "error: --noise -2 must be ≥ 0 counts\n"),
    ] {
        for args in
            [vec!["sim", "--urdf", &urdf, flag, value], vec!["sim", "--urdf", &urdf, &format!("{flag}={value}")]]
        {
            let (ok, _, err) = rmc(&args);
            assert!(!ok);
            assert_eq!(err, message, "{args:?}");
        }
    }
}

#[test]
fn a_trajectory_that_is_no_file_lists_the_built_in_names() {
    let (ok, _, err) = rmc(&["sim", "--urdf", &ur5(), "--trajectory", "sin"]);
    assert!(!ok);
    assert_eq!(
        err,
        "error: --trajectory sin: no such file; the built-in references are quintic, sine, excite (or give a CSV \
         file `t,q_1..q_n`)\n"
    );
}

#[test]
fn list_needs_no_arm_and_the_controller_default_is_shown_and_shared() {
    let (ok, out, err) = rmc(&["sim", "--list"]);
    assert!(ok, "{err}");
    assert!(out.lines().any(|l| l.starts_with("computed-torque ")), "{out}");
    let (ok, _, err) = rmc(&["sim"]);
    assert!(!ok);
    assert!(
        err.contains("Usage: rmc sim --urdf <FILE> [--controller <NAME>, default computed-torque] [OPTIONS]"),
        "{err}"
    );
    // the same default in `rmc sim` and `rmc fmu controller`
    let default_of = |help: &str| {
        // the option's own entry, not the usage line
        let at = help.find("\n      --controller <NAME>").expect("--controller in help");
        let rest = &help[at..];
        let d = rest.find("[default: ").expect("a default") + "[default: ".len();
        rest[d..rest[d..].find(']').unwrap() + d].to_string()
    };
    let (_, sim_help, _) = rmc(&["sim", "--help"]);
    let (_, fmu_help, _) = rmc(&["fmu", "controller", "--help"]);
    assert_eq!(default_of(&sim_help), "computed-torque");
    assert_eq!(default_of(&fmu_help), default_of(&sim_help));
    // and it runs
    let (ok, out, err) = rmc(&["sim", "--urdf", &ur5(), "--duration", "0.01"]);
    assert!(ok && out.starts_with("controller      computed-torque\n"), "{out}{err}");
}

#[test]
fn a_bridge_configuration_names_every_default_it_takes() {
    let dir = tempfile::tempdir().unwrap();
    let config = dir.path().join("min.toml");
    std::fs::write(&config, rmc_can_fixtures::CIA402_AND_MIT).unwrap();
    let (ok, _, err) = rmc(&["dbc", "--config", config.to_str().unwrap()]);
    assert!(ok, "{err}");
    let c = config.display();
    let line = |table: &str| {
        err.lines()
            .find(|l| l.starts_with(&format!("note: {c}: not set, default used: {table}: ")))
            .unwrap_or_else(|| panic!("no note for {table}: {err}"))
            .to_string()
    };
    let master = line("[master]");
    assert!(master.contains("rate_hz = 1000") && master.contains("heartbeat_timeout_ms = 300"), "{master}");
    assert!(line("[safety]").contains("max_velocity = 2.0"));
    assert!(line("[[bus]] can0").contains("bitrate = 1000000"));
    assert!(line("[[joint]] a").contains("direction = 1"));
    // a file that sets everything gets no note; the bundled examples load
    let (ok, _, err) = rmc(&["dbc", "--config", root("can-bridge/examples/bridge.toml").to_str().unwrap()]);
    assert!(ok && err.is_empty(), "{err}");
    let (ok, _, err) = rmc(&["dbc", "--config", root("can-bridge/examples/ur5.toml").to_str().unwrap()]);
    assert!(ok, "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("[safety]: abort_connection_option = 3"), "{err}");
}

/// The shortest round-trip text of `v`, as the CSV writers print it.
fn shortest(v: f64) -> String {
    let (plain, exp) = (format!("{v}"), format!("{v:e}"));
    if exp.len() < plain.len() {
        exp
    } else {
        plain
    }
}

/// Header and rows of a CSV text.
fn parse_csv(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    (header, lines.map(|l| l.split(',').map(String::from).collect()).collect())
}

fn check_conventions(header: &[String], rows: &[Vec<String>]) {
    let names: std::collections::HashSet<&String> = header.iter().collect();
    assert_eq!(names.len(), header.len(), "a column twice: {header:?}");
    for row in rows {
        assert_eq!(row.len(), header.len());
        for field in row.iter().filter(|f| !f.starts_with("0x")) {
            let v: f64 = field.parse().unwrap_or_else(|_| panic!("`{field}` is not a number"));
            assert_eq!(*field, shortest(v), "not the shortest round-trip form");
        }
    }
}

#[test]
fn sim_and_log_csvs_share_units_names_and_number_format() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sim");
    let planar = root("core/robots/planar2.urdf");
    let (ok, _, err) =
        rmc(&["sim", "--urdf", planar.to_str().unwrap(), "--duration", "0.2", "--out", out.to_str().unwrap()]);
    assert!(ok, "{err}");
    let (header, rows) = parse_csv(&std::fs::read_to_string(out.join("timeseries.csv")).unwrap());
    assert_eq!(
        header.join(","),
        "t [s],q_joint1 [rad],q_joint2 [rad],q_ref_joint1 [rad],q_ref_joint2 [rad],tau_joint1 [N.m],tau_joint2 [N.m],\
         error [rad],e_norm [rad],lyapunov,saturated"
    );
    assert_eq!(rows.len(), 200);
    check_conventions(&header, &rows);

    let log = cycle_log(dir.path(), 50);
    let (ok, text, err) = rmc(&["log", log.to_str().unwrap(), "--csv"]);
    assert!(ok, "{err}");
    let (log_header, log_rows) = parse_csv(&text);
    check_conventions(&log_header, &log_rows);
    // the joint columns of both files are named alike
    for col in ["t [s]", "q_joint1 [rad]", "q_joint2 [rad]", "q_ref_joint1 [rad]", "q_ref_joint2 [rad]"] {
        assert!(log_header.iter().any(|h| h == col), "{col} in {log_header:?}");
    }
    assert!(log_header.iter().any(|h| h == "tau_cmd_joint2 [N.m]" || h == "qdd_ref_joint1 [rad/s2]"));
}

#[test]
fn a_task_space_run_has_the_tip_and_its_reference() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("task");
    let (ok, _, err) = rmc(&[
        "sim",
        "--urdf",
        &ur5(),
        "--controller",
        "task-space-pd",
        "--duration",
        "0.3",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let (header, rows) = parse_csv(&std::fs::read_to_string(out.join("timeseries.csv")).unwrap());
    check_conventions(&header, &rows);
    let col = |name: &str| header.iter().position(|h| h == name).unwrap_or_else(|| panic!("{name} in {header:?}"));
    let (x, x_ref, e) = (col("x_x [m]"), col("x_ref_x [m]"), col("error [m]"));
    for row in &rows {
        let v = |i: usize| row[i].parse::<f64>().unwrap();
        let d =
            ((v(x) - v(x_ref)).powi(2) + (v(x + 1) - v(x_ref + 1)).powi(2) + (v(x + 2) - v(x_ref + 2)).powi(2)).sqrt();
        // the error column is the tip position error |x − x_ref|
        assert!((d - v(e)).abs() <= 1e-12 * (1.0 + d), "{d} vs {}", v(e));
    }
}

#[test]
fn info_shows_damping_friction_and_the_joints_without_an_effort_limit() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(root("core/robots/planar2.urdf")).unwrap();
    // joint2 loses its effort limit
    let text = text.replace(r#"upper="3.14159" effort="50" velocity="5""#, r#"upper="3.14159" velocity="5""#);
    let urdf = dir.path().join("planar2_no_effort.urdf");
    std::fs::write(&urdf, text).unwrap();
    let (ok, out, err) = rmc(&["info", "--urdf", urdf.to_str().unwrap()]);
    assert!(ok, "{err}");
    let header = out.lines().nth(1).unwrap();
    for col in ["armature", "damping", "friction"] {
        assert!(header.contains(col), "{header}");
    }
    assert!(out.lines().nth(2).unwrap().contains("[kg·m²]"), "{out}");
    let joint2 = out.lines().find(|l| l.trim_start().starts_with("joint2")).unwrap();
    let cols: Vec<&str> = joint2.split_whitespace().collect();
    // name lower upper vel effort mass armature damping friction
    assert_eq!((cols[4], cols[7], cols[8]), ("none", "0.1", "0.2"), "{joint2}");
    assert_eq!(
        err,
        "warning: no effort limit in the URDF for `joint2`: the torque is unbounded there; pid (its anti-windup acts \
         at the torque limit), pid-cascade (its anti-windup acts at the torque limit), adaptive (its friction \
         parameters are bounded by a fraction of it) need one: set [common] torque_limit in a --gains file\n"
    );
    // the bundled arms all have effort limits: no warning
    let (ok, _, err) = rmc(&["info", "--urdf", &ur5()]);
    assert!(ok && err.is_empty(), "{err}");
}

#[test]
fn a_broken_urdf_names_the_file_the_line_and_what_was_expected() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(root("core/robots/ur5.urdf")).unwrap();
    // cut inside the 63rd line's `<limit>` attribute value: quick-xml points at the tag's `<`
    let cut = text.find(r#"<limit effort="150.0""#).unwrap() + r#"<limit effort="15"#.len();
    let truncated = dir.path().join("ur5_truncated.urdf");
    std::fs::write(&truncated, &text[..cut]).unwrap();
    let (ok, _, err) = rmc(&["info", "--urdf", truncated.to_str().unwrap()]);
    assert!(!ok);
    assert_eq!(
        err,
        format!(
            "error: URDF: {}: line 63, column 5: syntax error: attribute value not closed: `\"` not found before end \
             of input; is the file truncated?\n",
            truncated.display()
        )
    );
    // cut between two elements: the open tag is named, with where it was opened
    let cut = text.find("</joint>").unwrap();
    std::fs::write(&truncated, &text[..cut]).unwrap();
    let (_, _, err) = rmc(&["info", "--urdf", truncated.to_str().unwrap()]);
    assert!(err.contains(": unexpected end of file: expected `</joint>` (closing `<joint>` opened at line "), "{err}");
    assert!(err.contains("is the file truncated?"), "{err}");
    // a value that is not a number
    let bad = dir.path().join("ur5_bad.urdf");
    std::fs::write(&bad, text.replacen(r#"effort="150.0""#, r#"effort="15O""#, 1)).unwrap();
    let (_, _, err) = rmc(&["info", "--urdf", bad.to_str().unwrap()]);
    assert_eq!(
        err,
        format!("error: URDF: {}: line 63, column 12: `<limit effort=\"15O\">`: expected a number\n", bad.display())
    );
}
