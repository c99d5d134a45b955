//! Project tasks: `cargo xtask demo` runs the main job, `cargo xtask test` runs every test suite.

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("xtask lives in the workspace").to_path_buf()
}

fn cargo() -> String {
    std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string())
}

/// Runs a command in the workspace root, echoing it; Ok(false) if it failed.
fn run(cmd: &mut Command) -> Result<bool, String> {
    eprintln!("xtask> {:?}", cmd);
    let status = cmd.current_dir(root()).status().map_err(|e| format!("cannot start {:?}: {e}", cmd.get_program()))?;
    Ok(status.success())
}

fn rmc_bin() -> PathBuf {
    target_dir().join("release").join("rmc")
}

/// The Debian packages `job` ("demo" or "test") needs (xtask/debian-packages.sh, the list `.ci/run` installs
/// too): installed when this runs as root on Debian, else an error naming them and the command that installs
/// them. Runs before anything is built.
fn debian_packages(job: &str) -> Result<(), String> {
    let script = root().join("xtask").join("debian-packages.sh");
    let missing = Command::new("bash")
        .arg(&script)
        .args(["check", job])
        .output()
        .map_err(|e| format!("cannot run {}: {e}", script.display()))?;
    let missing = String::from_utf8_lossy(&missing.stdout).trim().to_string();
    if missing.is_empty() {
        return Ok(());
    }
    // as root with apt-get the script installs them; otherwise it prints the one line naming them and fails
    if run(Command::new("bash").arg(&script).args(["install", job]))? {
        Ok(())
    } else {
        Err(format!(
            "missing Debian packages: {missing}; install them with `apt-get install -y --no-install-recommends {missing}` (as root), then run `cargo xtask {job}` again"
        ))
    }
}

fn demo() -> Result<bool, String> {
    debian_packages("demo")?;
    if !run(Command::new(cargo()).args(["build", "--release", "-p", "rmc-cli", "-p", "rmc-fmu"]))? {
        return Ok(false);
    }
    let rmc = rmc_bin();
    let panda =
        ["--urdf", "core/robots/panda.urdf", "--lock", "panda_finger_joint1=0", "--lock", "panda_finger_joint2=0"];
    println!("== The bundled Franka Panda, fingers locked ==");
    if !run(Command::new(&rmc).arg("info").args(panda))? {
        return Ok(false);
    }
    println!("\n== Dynamics at two states (rmc dynamics, summarized from its JSON) ==");
    let samples = root().join("target").join("demo-samples.json");
    std::fs::create_dir_all(samples.parent().unwrap_or(Path::new("."))).map_err(|e| e.to_string())?;
    std::fs::write(
        &samples,
        r#"{"samples": [
  {"q": [0, -0.785, 0, -2.356, 0, 1.571, 0.785], "v": [0,0,0,0,0,0,0], "a": [0,0,0,0,0,0,0]},
  {"q": [0.5, -0.3, 0.2, -1.9, 0.1, 1.8, -0.4], "v": [0.5,-0.4,0.3,0.6,-0.2,0.8,1.0], "a": [1,0,-1,0.5,0,0,2], "tau": [1,2,3,4,0.5,0.2,0.1]}
]}"#,
    )
    .map_err(|e| e.to_string())?;
    let out = Command::new(&rmc)
        .arg("dynamics")
        .args(panda)
        .args(["--frames", "panda_hand_tcp", "--samples"])
        .arg(&samples)
        .current_dir(root())
        .output()
        .map_err(|e| e.to_string())?;
    if !out.status.success() {
        eprintln!("{}", String::from_utf8_lossy(&out.stderr));
        return Ok(false);
    }
    let doc: serde_json::Value =
        serde_json::from_slice(&out.stdout).map_err(|e| format!("rmc dynamics printed bad JSON: {e}"))?;
    let names: Vec<&str> =
        doc["joint_names"].as_array().map(|a| a.iter().filter_map(|v| v.as_str()).collect()).unwrap_or_default();
    let fmt = |v: &serde_json::Value| -> String {
        v.as_array()
            .map(|a| a.iter().map(|x| format!("{:8.3}", x.as_f64().unwrap_or(f64::NAN))).collect::<Vec<_>>().join(" "))
            .unwrap_or_default()
    };
    println!("joints: {}", names.join(", "));
    for (k, s) in doc["samples"].as_array().into_iter().flatten().enumerate() {
        println!("sample {k}:");
        println!("  g(q)          [N·m] {}", fmt(&s["g"]));
        println!("  C(q,q̇)q̇+g(q)  [N·m] {}", fmt(&s["nle"]));
        println!("  τ = RNEA      [N·m] {}", fmt(&s["rnea"]));
        let m = &s["M"];
        let diag: Vec<serde_json::Value> = (0..names.len()).map(|i| m[i][i].clone()).collect();
        println!("  diag M(q)   [kg·m²] {}", fmt(&serde_json::Value::Array(diag)));
        if !s["aba"].is_null() {
            println!("  q̈ = ABA(τ) [rad/s²] {}", fmt(&s["aba"]));
        }
        let p = &s["frames"]["panda_hand_tcp"]["placement"];
        println!(
            "  TCP position    [m] {:8.4} {:8.4} {:8.4}",
            p[0][3].as_f64().unwrap_or(f64::NAN),
            p[1][3].as_f64().unwrap_or(f64::NAN),
            p[2][3].as_f64().unwrap_or(f64::NAN)
        );
    }
    println!("\n== What each algorithm costs per call (rmc bench, short run) ==");
    if !run(Command::new(&rmc).arg("bench").args(panda).args(["--calls", "20000", "--repeats", "5"]))? {
        return Ok(false);
    }
    cosim(&rmc, &panda)
}

/// The end of the demo: the controller and plant FMUs of the Panda, then every controller closed around
/// the plant in fmpy (tests/python/demo_cosim.py) with a 20 % model error and an unknown 1.5 kg payload;
/// the report (report.md, PNG plots) goes to `target/demo/<UTC time>/`.
fn cosim(rmc: &Path, panda: &[&str]) -> Result<bool, String> {
    let out = target_dir().join("demo").join(utc_stamp());
    std::fs::create_dir_all(&out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    println!("\n== FMI 2.0 co-simulation FMUs of the Panda (rmc fmu) ==");
    let (ctrl, plant) = (out.join("Controller.fmu"), out.join("Arm.fmu"));
    for (kind, path) in [("controller", &ctrl), ("plant", &plant)] {
        if !run(Command::new(rmc).args(["fmu", kind]).args(panda).arg("-o").arg(path))? {
            return Ok(false);
        }
    }
    println!("\n== Every controller FMU closed around the arm FMU in fmpy (20 % model error, 1.5 kg payload) ==");
    let Some(py) = python()? else {
        return Err("tests/requirements.txt is missing: the co-simulation needs its Python venv".into());
    };
    if !run(Command::new(&py)
        .arg("tests/python/demo_cosim.py")
        .arg("--controller-fmu")
        .arg(&ctrl)
        .arg("--plant-fmu")
        .arg(&plant)
        .arg(&out)
        .env("RMC_BIN", rmc))?
    {
        return Ok(false);
    }
    let report = out.join("report.md");
    if let Ok(text) = std::fs::read_to_string(&report) {
        for line in text.lines().filter(|l| l.starts_with('|')) {
            println!("{line}");
        }
    }
    println!("\nreport: {}", report.display());
    println!("plots:  {}", out.join("tracking_error.png").display());
    Ok(true)
}

fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|| root().join("target"))
}

/// The current UTC time as `YYYYMMDD-HHMMSS` (civil date from days since 1970, Hinnant's algorithm).
fn utc_stamp() -> String {
    let secs = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map(|d| d.as_secs()).unwrap_or(0);
    let (days, rem) = ((secs / 86_400) as i64, secs % 86_400);
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + (m <= 2) as i64;
    format!("{y:04}{m:02}{d:02}-{:02}{:02}{:02}", rem / 3600, rem / 60 % 60, rem % 60)
}

fn python() -> Result<Option<PathBuf>, String> {
    let venv = root().join("tests").join(".venv");
    let py = venv.join("bin").join("python");
    let req = root().join("tests").join("requirements.txt");
    if !req.exists() {
        return Ok(None);
    }
    let stamp = venv.join(".requirements");
    let wanted = std::fs::read_to_string(&req).map_err(|e| e.to_string())?;
    if std::fs::read_to_string(&stamp).ok().as_deref() != Some(wanted.as_str()) {
        let sys = std::env::var("PYTHON").unwrap_or_else(|_| "python3".into());
        if !py.exists() && !run(Command::new(&sys).args(["-m", "venv"]).arg(&venv))? {
            return Err("cannot create the Python venv (Debian: apt-get install python3-venv)".into());
        }
        if !run(Command::new(&py).args(["-m", "pip", "install", "-q", "-r"]).arg(&req))? {
            return Err("pip install -r tests/requirements.txt failed".into());
        }
        std::fs::write(&stamp, wanted).map_err(|e| e.to_string())?;
    }
    Ok(Some(py))
}

fn test() -> Result<bool, String> {
    debian_packages("test")?;
    let mut failed = Vec::new();
    // 0. the gates, first because they are fast: formatting, lints, docs
    if !run(Command::new(cargo()).args(["fmt", "--all", "--check"]))? {
        failed.push("cargo fmt --check (run `cargo fmt --all`)");
    }
    if !run(Command::new(cargo()).args(["clippy", "--workspace", "--all-targets", "--", "-D", "warnings"]))? {
        failed.push("clippy");
    }
    if !run(Command::new(cargo()).args(["doc", "--workspace", "--no-deps"]).env("RUSTDOCFLAGS", "-D warnings"))? {
        failed.push("cargo doc");
    }
    // 1. every Rust test of the workspace (rmc-fmi-import loads the release FMUs: after step 2's build)
    if !run(Command::new(cargo()).args(["test", "--workspace", "--all-targets", "--exclude", "rmc-fmi-import"]))? {
        failed.push("cargo tests");
    }
    // 2. Python suites (fmpy, cantools), when present
    let pydir = root().join("tests").join("python");
    if pydir.is_dir() {
        match python()? {
            Some(py) => {
                // the Python tests drive the release CLI and examples
                // same package selection as the tests' `cargo run --release -p rmc-can --example ...`
                if !run(Command::new(cargo()).args(["build", "--release", "-p", "rmc-can", "--examples"]))? {
                    failed.push("release build for Python tests");
                } else if !release_fmu_build()? {
                    failed.push("release build of rmc and the FMU library");
                } else if !run(Command::new(&py).args(["-m", "pytest", "-q", "tests/python"]))? {
                    failed.push("Python tests");
                }
            }
            None => failed.push("Python tests (tests/requirements.txt missing)"),
        }
    }
    // 2b. the second FMI importer (the fmi crate) on the release FMUs
    if !release_fmu_build()? {
        failed.push("release build of rmc and the FMU library");
    } else if !run(Command::new(cargo()).args(["test", "-p", "rmc-fmi-import", "--all-targets"]))? {
        failed.push("fmi-import tests");
    }
    // 3. vcan suite (a QEMU guest when the host kernel has no CAN)
    let vcan = root().join("tests").join("vcan").join("run-suite.sh");
    if vcan.exists() {
        // builds the vcan_* tests of rmc-can and rmc-cli (and with the latter the `rmc` binary
        // that vcan_drive_sim starts)
        if !run(Command::new("bash").arg(&vcan))? {
            failed.push("vcan suite");
        }
    }
    if failed.is_empty() {
        println!("xtask test: all suites passed");
        Ok(true)
    } else {
        println!("xtask test: FAILED: {}", failed.join(", "));
        Ok(false)
    }
}

/// `rmc` and the FMU cdylib in release, where `rmc fmu` finds the library (beside the executable).
fn release_fmu_build() -> Result<bool, String> {
    run(Command::new(cargo()).args(["build", "--release", "-p", "rmc-cli", "-p", "rmc-fmu"]))
}

/// `cargo xtask corpus [--jobs N] [corpus.py options]`: the corpus sweep over every arm of
/// tests/corpus/arms.toml (example-robot-data 6.0.0) × every law × three scenarios, with the release `rmc`;
/// the table goes to `target/corpus/corpus.md` and `.json`. The arguments go to tests/python/corpus.py
/// (`--jobs N` runs at a time, default 2; `--arms`, `--laws`, `--fast`, `--findings FILE`). Fails when any
/// run FAILED. `cargo xtask test` runs the `fast = true` arms only (tests/python/test_corpus.py).
fn corpus(args: &[String]) -> Result<bool, String> {
    if !run(Command::new(cargo()).args(["build", "--release", "-p", "rmc-cli"]))? {
        return Ok(false);
    }
    let Some(py) = python()? else {
        return Err("tests/requirements.txt is missing: the corpus sweep needs its Python venv".into());
    };
    run(Command::new(&py).arg("tests/python/corpus.py").args(args).env("RMC_BIN", rmc_bin()))
}

const KEYS: [&str; 7] = ["rnea_ns", "crba_ns", "gravity_ns", "nle_ns", "aba_ns", "coriolis_ns", "regressor_ns"];

/// Last JSON object line a command printed.
fn json_of(cmd: &mut Command) -> Result<serde_json::Value, String> {
    eprintln!("xtask> {:?}", cmd);
    let out = cmd.current_dir(root()).output().map_err(|e| e.to_string())?;
    if !out.status.success() {
        return Err(format!("{:?} failed: {}", cmd.get_program(), String::from_utf8_lossy(&out.stderr)));
    }
    let text = String::from_utf8_lossy(&out.stdout);
    let line = text.lines().rev().find(|l| l.trim_start().starts_with('{')).ok_or("no JSON printed")?;
    serde_json::from_str(line).map_err(|e| e.to_string())
}

/// `cargo xtask bench`: rmc against Pinocchio 4.1.0 (C++, both build modes of its PyPI wheel) in one
/// run, alternating, best of `rounds` for each; prints a Markdown table of ns per call and ratios.
fn bench() -> Result<bool, String> {
    if !run(Command::new(cargo()).args(["build", "--release", "-p", "rmc-cli"]))? {
        return Ok(false);
    }
    let rounds: usize = std::env::var("RMC_BENCH_ROUNDS").ok().and_then(|v| v.parse().ok()).unwrap_or(3);
    let arms: [(&str, &str, &[&str]); 2] = [
        (
            "Panda (7 DOF)",
            "core/robots/panda.urdf",
            &["--lock", "panda_finger_joint1=0", "--lock", "panda_finger_joint2=0"],
        ),
        ("UR5 (6 DOF)", "core/robots/ur5.urdf", &[]),
    ];
    let pin = root().join("tests/bench/pinocchio/run.sh");
    for (title, urdf, locks) in arms {
        let mut best: std::collections::BTreeMap<(&str, &str), f64> = Default::default();
        for _ in 0..rounds {
            let mut take = |who: &'static str, v: serde_json::Value| {
                for k in KEYS {
                    if let Some(x) = v[k].as_f64() {
                        let e = best.entry((who, k)).or_insert(f64::INFINITY);
                        *e = e.min(x);
                    }
                }
            };
            take(
                "rmc",
                json_of(
                    Command::new(rmc_bin())
                        .arg("bench")
                        .args(["--urdf", urdf])
                        .args(locks)
                        .args(["--json", "--calls", "200000"]),
                )?,
            );
            take("pin-lib", json_of(Command::new("bash").arg(&pin).arg(urdf))?);
            take("pin-header", json_of(Command::new("bash").arg(&pin).arg(urdf).env("RMC_PIN_HEADER_ONLY", "1"))?);
        }
        println!("\n{title}, best of {rounds} alternating runs, ns per call:\n");
        println!("| algorithm | rmc | Pinocchio (wheel lib) | Pinocchio (headers, g++ -O3) | Pinocchio best / rmc |");
        println!("|---|---:|---:|---:|---:|");
        for k in KEYS {
            let r = best.get(&("rmc", k)).copied().unwrap_or(f64::NAN);
            let l = best.get(&("pin-lib", k)).copied().unwrap_or(f64::NAN);
            let h = best.get(&("pin-header", k)).copied().unwrap_or(f64::NAN);
            println!("| {} | {:.0} | {:.0} | {:.0} | {:.2}× |", k.trim_end_matches("_ns"), r, l, h, l.min(h) / r);
        }
    }
    Ok(true)
}

fn main() -> ExitCode {
    let task = std::env::args().nth(1);
    let result = match task.as_deref() {
        Some("demo") => demo(),
        Some("test") => test(),
        Some("bench") => bench(),
        Some("corpus") => corpus(&std::env::args().skip(2).collect::<Vec<_>>()),
        _ => {
            eprintln!("usage: cargo xtask <demo|test|corpus|bench>\n  demo  the main job: the bundled Panda's dynamics and costs, then every controller FMU closed around the arm FMU in fmpy (report in target/demo/<time>/)\n  test  every test suite (Rust, Python, vcan)\n  corpus  every law on every arm of example-robot-data 6.0.0 (table in target/corpus/; [--jobs N])\n  bench rmc against Pinocchio's C++ (downloads the pin wheel; not part of CI)");
            return ExitCode::from(2);
        }
    };
    match result {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("xtask: {e}");
            ExitCode::FAILURE
        }
    }
}
