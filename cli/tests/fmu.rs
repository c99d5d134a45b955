//! `rmc fmu controller|plant` end to end: the archive's FMI layout for the bundled UR5 and a URDF of
//! tests/data/urdf, a packed library that is a shared object exporting the FMI functions, and the
//! refusals a new user meets (a bad table of a law other than the default, `--lib` of a file that is not
//! the library, negative numbers, an unknown controller, a missing URDF), each naming what was wrong.
//!
//! The library: `rmc` finds it beside itself (cargo builds rmc-fmu's cdylib into target/<profile>/deps/
//! with this package, which depends on rmc-fmu); the tests check it is there and fail with the build
//! command otherwise.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap().to_path_buf()
}

fn ur5() -> String {
    root().join("core/robots/ur5.urdf").display().to_string()
}

fn kuka() -> String {
    root().join("tests/data/urdf/kuka_iiwa.urdf").display().to_string()
}

/// Runs `rmc` with `args`: (success, stderr).
fn rmc(args: &[&str]) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_rmc")).args(args).output().expect("run rmc");
    (out.status.success(), String::from_utf8_lossy(&out.stderr).into_owned())
}

/// The rmc-fmu library `rmc` will find beside itself (target/<profile>/ or its deps/); panics with the
/// build command when cargo did not build it.
fn library() -> PathBuf {
    let exe = PathBuf::from(env!("CARGO_BIN_EXE_rmc"));
    let dir = exe.parent().unwrap();
    [dir.join("librmc_fmu.so"), dir.join("deps/librmc_fmu.so")]
        .into_iter()
        .find(|p| p.is_file())
        .unwrap_or_else(|| panic!("librmc_fmu.so not found beside {}: run `cargo build -p rmc-fmu`", exe.display()))
}

/// The entries of the zip at `path`, name → bytes.
fn unzip(path: &Path) -> Vec<(String, Vec<u8>)> {
    let mut z = zip::ZipArchive::new(std::fs::File::open(path).unwrap()).unwrap();
    (0..z.len())
        .map(|k| {
            let mut f = z.by_index(k).unwrap();
            let mut bytes = Vec::new();
            f.read_to_end(&mut bytes).unwrap();
            (f.name().to_string(), bytes)
        })
        .collect()
}

#[test]
fn controller_and_plant_fmus_have_the_fmi_layout_for_two_arms() {
    assert!(library().is_file());
    let dir = tempfile::tempdir().unwrap();
    for (urdf, file) in [(ur5(), "ur5.urdf"), (kuka(), "kuka_iiwa.urdf")] {
        for kind in ["controller", "plant"] {
            let out = dir.path().join(format!("{kind}-{file}.fmu"));
            let (ok, err) = rmc(&["fmu", kind, "--urdf", &urdf, "-o", out.to_str().unwrap()]);
            assert!(ok, "{kind} {file}: {err}");
            let id = format!("rmc_{kind}");
            let entries = unzip(&out);
            let names: Vec<&str> = entries.iter().map(|(n, _)| n.as_str()).collect();
            let lib = format!("binaries/linux64/{id}.so");
            let want = ["modelDescription.xml", lib.as_str(), "resources/settings.toml", &format!("resources/{file}")];
            assert_eq!(names, want, "{kind} {file}");
            let text = |name: &str| String::from_utf8(entries.iter().find(|e| e.0 == name).unwrap().1.clone()).unwrap();
            let xml = text("modelDescription.xml");
            assert!(xml.contains(&format!("modelIdentifier=\"{id}\"")), "{kind} {file}");
            assert!(text("resources/settings.toml").contains(&format!("kind = \"{kind}\"")), "{kind} {file}");
            // the packed library is a shared object exporting the FMI entry points
            let so = &entries[1].1;
            for f in ["fmi2Instantiate", "fmi2DoStep", "fmi2GetReal"] {
                assert_eq!(rmc_fmu::elf::check_exports(so, f), Ok(()), "{kind} {file}: {f}");
            }
        }
    }
}

#[test]
fn a_bad_table_of_a_law_other_than_the_default_is_refused_naming_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("C.fmu");
    let cases = [
        ("[pd_gravity]\nKp = nan\n", "pd_gravity.Kp[1] = NaN"),
        ("[pd_gravity]\nKp = -5\n", "pd_gravity.Kp[1] = -5"),
        ("[sliding_mode]\nrho = 1.0\n", "unknown parameter `rho` in [sliding_mode]"),
        ("[no_such_law]\nKp = 1.0\n", "unknown table [no_such_law]"),
    ];
    for (k, (gains, key)) in cases.iter().enumerate() {
        let g = dir.path().join(format!("g{k}.toml"));
        std::fs::write(&g, gains).unwrap();
        // the default law is computed-torque: the table is of another law, which the FMU carries too
        let (ok, err) =
            rmc(&["fmu", "controller", "--urdf", &ur5(), "--gains", g.to_str().unwrap(), "-o", out.to_str().unwrap()]);
        assert!(!ok && err.contains(key) && err.contains(&g.display().to_string()), "{gains}: {err}");
        assert!(!out.exists(), "no FMU written for {gains}");
    }
    // a good value of a non-default law is the start of its parameter
    let g = dir.path().join("good.toml");
    std::fs::write(&g, "[pd_gravity]\nKp = 432.5\n").unwrap();
    let desc = dir.path().join("desc");
    let (ok, err) = rmc(&[
        "fmu",
        "controller",
        "--urdf",
        &ur5(),
        "--gains",
        g.to_str().unwrap(),
        "--describe",
        desc.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let xml = std::fs::read_to_string(desc.join("rmc_controller.xml")).unwrap();
    let at = xml.find("name=\"pd_gravity.Kp[1]\"").unwrap();
    assert!(xml[at..].split("</ScalarVariable>").next().unwrap().contains("start=\"432.5\""), "the file's value");
}

#[test]
fn a_lib_that_is_not_the_fmu_library_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("P.fmu");
    let empty = dir.path().join("empty.so");
    std::fs::write(&empty, b"").unwrap();
    let missing = dir.path().join("missing.so");
    for (lib, why) in [
        (ur5(), "not an ELF file"),
        (empty.display().to_string(), "not an ELF file"),
        (missing.display().to_string(), "does not exist"),
    ] {
        let (ok, err) = rmc(&["fmu", "plant", "--urdf", &ur5(), "--lib", &lib, "-o", out.to_str().unwrap()]);
        assert!(!ok && err.contains(&lib) && err.contains(why), "{lib}: {err}");
        assert!(!out.exists(), "no FMU written with --lib {lib}");
    }
    let (_, err) = rmc(&["fmu", "plant", "--urdf", &ur5(), "--lib", &ur5(), "-o", out.to_str().unwrap()]);
    assert!(err.contains("cargo build --release -p rmc-fmu"), "the build command: {err}");
    // the real library, given explicitly, is accepted
    let lib = library();
    let (ok, err) =
        rmc(&["fmu", "plant", "--urdf", &ur5(), "--lib", lib.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert!(ok && out.is_file(), "{err}");
}

#[test]
fn negative_numbers_reach_the_range_check() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("X.fmu");
    let o = out.to_str().unwrap();
    let cases: [(&str, &[&str], &str); 8] = [
        ("plant", &["--payload", "-1"], "--payload -1"),
        ("plant", &["--step", "-1"], "--step -1"),
        ("plant", &["--counts-per-rev", "-3"], "--counts-per-rev -3"),
        ("plant", &["--substeps", "-2"], "--substeps -2"),
        ("plant", &["--limit-margin", "-0.1"], "--limit-margin -0.1"),
        ("controller", &["--payload-estimate", "-1"], "--payload-estimate -1"),
        ("controller", &["--rate", "-1000"], "--rate -1000"),
        ("controller", &["--model-error", "-2"], "--model-error -2"),
    ];
    let urdf = ur5();
    for (kind, extra, want) in cases {
        let mut args = vec!["fmu", kind, "--urdf", &urdf, "-o", o];
        args.extend_from_slice(extra);
        let (ok, err) = rmc(&args);
        assert!(!ok && err.contains(want) && err.contains("must be"), "{kind} {extra:?}: {err}");
        assert!(!err.contains("unexpected argument"), "{kind} {extra:?}: {err}");
    }
}

#[test]
fn an_unknown_controller_and_a_missing_urdf_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("X.fmu");
    let o = out.to_str().unwrap();
    let (ok, err) = rmc(&["fmu", "controller", "--urdf", &ur5(), "--controller", "pd-magic", "-o", o]);
    assert!(!ok && err.contains("pd-magic") && err.contains("computed-torque"), "{err}");
    let (ok, err) = rmc(&["fmu", "controller", "--urdf", &ur5(), "--trajectory", "zigzag", "-o", o]);
    assert!(!ok && err.contains("zigzag"), "{err}");
    let missing = dir.path().join("nope.urdf");
    for kind in ["controller", "plant"] {
        let (ok, err) = rmc(&["fmu", kind, "--urdf", missing.to_str().unwrap(), "-o", o]);
        assert!(!ok && err.contains(&missing.display().to_string()), "{kind}: {err}");
    }
    assert!(!out.exists());
}

/// The start of `trajectory.source` is `external` (the declared reference inputs) unless
/// `--trajectory` asks for a built-in reference; `--controller` fixes the law's start (for importers
/// that cannot set an Enumeration).
#[test]
fn the_reference_source_is_external_unless_asked_and_the_law_is_fixed_at_build_time() {
    let dir = tempfile::tempdir().unwrap();
    let start_of = |xml: &str, name: &str| -> String {
        let at = xml.find(&format!("name=\"{name}\"")).unwrap_or_else(|| panic!("{name}"));
        let var = xml[at..].split("</ScalarVariable>").next().unwrap();
        var.split("start=\"").nth(1).and_then(|s| s.split('"').next()).unwrap().to_string()
    };
    let item = |xml: &str, ty: &str, item: &str| -> String {
        let at = xml.find(&format!("<SimpleType name=\"{ty}\"")).unwrap();
        let items = xml[at..].split("</SimpleType>").next().unwrap();
        let k = items.split("<Item ").skip(1).position(|i| i.contains(&format!("name=\"{item}\""))).unwrap();
        (k + 1).to_string()
    };
    for (args, source, law) in [
        (vec![], "external", "computed-torque"),
        (vec!["--trajectory", "quintic"], "quintic", "computed-torque"),
        (vec!["--trajectory", "sine", "--controller", "pd-gravity"], "sine", "pd-gravity"),
    ] {
        let (desc, urdf) = (dir.path().join(source), ur5());
        let mut cmd = vec!["fmu", "controller", "--urdf", &urdf, "--describe", desc.to_str().unwrap()];
        cmd.extend(args.iter());
        let (ok, err) = rmc(&cmd);
        assert!(ok, "{err}");
        let xml = std::fs::read_to_string(desc.join("rmc_controller.xml")).unwrap();
        assert_eq!(start_of(&xml, "trajectory.source"), item(&xml, "rmc.TrajectorySource", source), "{args:?}");
        assert_eq!(start_of(&xml, "controller"), item(&xml, "rmc.Controller", law), "{args:?}");
    }
}
