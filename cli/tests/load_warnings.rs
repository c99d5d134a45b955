//! Load warnings through the CLI: printed on stderr as `warning: ...`, turned into errors by
//! `--strict-inertia`; the bundled third-party arms of tests/data/urdf load.

use std::path::PathBuf;
use std::process::Command;

fn data(file: &str) -> PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data/urdf").join(file)
}

fn rmc(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_rmc")).args(args).output().expect("run rmc");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// `rmc info` on the handmade arm carrying TALOS' CAD gripper inertial (tests/data/urdf/README.md), plus `extra`.
fn talos_info(extra: &[&str]) -> (bool, String, String) {
    let urdf = data("cad_gripper_arm.urdf");
    let mut args = vec!["info", "--urdf", urdf.to_str().unwrap()];
    args.extend_from_slice(extra);
    rmc(&args)
}

#[test]
fn a_cad_inertia_loads_with_one_warning_naming_the_link() {
    let (ok, out, err) = talos_info(&[]);
    assert!(ok, "rmc failed: {err}");
    assert!(out.starts_with("cad_gripper: 2 DOF"), "{out}");
    let warnings: Vec<&str> = err.lines().filter(|l| l.starts_with("warning: ")).collect();
    assert_eq!(warnings.len(), 1, "{err}");
    assert!(
        warnings[0].contains("`gripper_left_motor_single_link`") && warnings[0].contains("triangle inequality"),
        "{}",
        warnings[0]
    );
    // the principal moments, as the loader prints them (6 significant digits)
    for moment in ["7.862699e-5", "1.474973e-4", "2.318757e-4"] {
        assert!(warnings[0].contains(moment), "{moment} in {}", warnings[0]);
    }
}

#[test]
fn strict_inertia_refuses_it() {
    let (ok, out, err) = talos_info(&["--strict-inertia"]);
    assert!(!ok, "must fail: {out}");
    assert!(
        err.contains("error:") && err.contains("gripper_left_motor_single_link") && err.contains("triangle"),
        "{err}"
    );
    assert!(!err.contains("warning:"), "{err}");
}

#[test]
fn the_other_bundled_arms_and_the_oracle_arms_load_without_warnings() {
    let robots = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../core/robots");
    let cases: [(PathBuf, &[&str], &str); 5] = [
        (data("kuka_iiwa.urdf"), &[], "lbr_iiwa: 7 DOF"),
        (data("kinova_j2s6s200.urdf"), &[], "kinova: 6 DOF"),
        (data("ur10.urdf"), &[], "ur10: 6 DOF"),
        (
            robots.join("panda.urdf"),
            &["--lock", "panda_finger_joint1=0", "--lock", "panda_finger_joint2=0"],
            "panda: 7 DOF",
        ),
        (robots.join("ur5.urdf"), &[], "ur5: 6 DOF"),
    ];
    for (urdf, extra, head) in &cases {
        let mut args = vec!["info", "--urdf", urdf.to_str().unwrap(), "--strict-inertia"];
        args.extend_from_slice(extra);
        let (ok, out, err) = rmc(&args);
        assert!(ok, "{}: {err}", urdf.display());
        assert!(out.starts_with(head), "{}: {out}", urdf.display());
        assert!(err.is_empty(), "{}: {err}", urdf.display());
    }
}
