//! `rmc sim --ik` end to end: the tip's straight line from the start pose to the goal pose of the default
//! run, turned into a joint reference by closed-loop IK, tracked by joint-space laws on the Panda and the
//! UR5; task-space laws and other trajectories are clear errors.

use serde_json::Value;
use std::process::Command;

fn robots() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../core/robots")
}

fn rmc(args: &[String]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_rmc")).args(args).output().expect("run rmc");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// `rmc sim` on an arm (`panda` with its fingers locked, or `ur5`) with `extra` arguments.
fn sim(arm: &str, extra: &[&str]) -> (bool, String, String) {
    let mut a = vec!["sim".to_string(), "--urdf".to_string()];
    match arm {
        "panda" => {
            a.push(robots().join("panda.urdf").to_string_lossy().into_owned());
            for lock in ["panda_finger_joint1=0", "panda_finger_joint2=0"] {
                a.extend(["--lock".to_string(), lock.to_string()]);
            }
        }
        _ => a.push(robots().join("ur5.urdf").to_string_lossy().into_owned()),
    }
    a.extend(extra.iter().map(|s| s.to_string()));
    rmc(&a)
}

fn summary(arm: &str, extra: &[&str]) -> (Value, String) {
    let (ok, out, err) = sim(arm, extra);
    assert!(ok, "{arm} {extra:?}: {err}");
    let s: Value = serde_json::from_str(out.trim()).unwrap_or_else(|e| panic!("{e}: {out}"));
    (s, err)
}

fn num(s: &Value, key: &str) -> f64 {
    s[key].as_f64().unwrap_or_else(|| panic!("no {key} in {s}"))
}

/// With `--ik` (pose task) computed torque, PD + gravity and adaptive control bring the Panda and the UR5
/// to the end of the IK reference within the default run's 1e-2 rad. Computed torque (exact model) tracks
/// the IK reference about as well as the joint quintic: rms within 5× (measured: Panda 4.5e-4 vs 2.6e-4
/// rad, UR5 2.3e-5 vs 9.7e-6 rad; the IK reference's joint accelerations are larger where the tip is
/// steered around the singular start or the joint limit), and ends within 1e-5 rad of it (measured 2e-7).
#[test]
fn joint_space_laws_track_the_ik_reference() {
    for arm in ["panda", "ur5"] {
        for law in ["computed-torque", "pd-gravity", "adaptive"] {
            let (ik, _) = summary(arm, &["--controller", law, "--ik", "--json"]);
            assert_eq!(ik["controller"], law);
            assert!((num(&ik, "sim_time_s") - 3.0).abs() < 1e-9, "{ik}");
            assert!(num(&ik, "final_error") < 1e-2, "{arm} {law}: {ik}");
            if law == "computed-torque" {
                let (joint, _) = summary(arm, &["--controller", law, "--json"]);
                let (rms, rms_joint) = (num(&ik, "rms_error"), num(&joint, "rms_error"));
                eprintln!("{arm} {law}: rms {rms:.2e} rad with --ik, {rms_joint:.2e} without");
                assert!(rms <= 5.0 * rms_joint, "{arm}: {ik} vs {joint}");
                assert!(num(&ik, "final_error") < 1e-5, "{arm}: {ik}");
            }
        }
    }
}

/// Where the straight line cannot be followed from `q_start` the run still succeeds and says so on
/// stderr: the UR5 starts at `q = 0`, a singular configuration (wrist joints 4 and 6 aligned), and the
/// line leaves along the lost direction; the warning names the singularity and the largest deviation,
/// and that the tip is back on the line at the end.
#[test]
fn a_line_that_cannot_be_followed_is_a_warning() {
    let (_, err) = summary("ur5", &["--controller", "computed-torque", "--ik", "--json"]);
    assert!(
        err.contains("warning: --ik")
            && err.contains("singular")
            && err.contains("mm")
            && err.contains("returns to it"),
        "{err}"
    );
}

/// `--ik` feeds a joint-space controller: with a task-space law, or with a trajectory other than the
/// quintic, it is an error that says why.
#[test]
fn ik_with_a_task_space_law_or_another_trajectory_is_a_clear_error() {
    for law in ["task-space-pd", "task-space-id"] {
        let (ok, _, err) = sim("panda", &["--controller", law, "--ik"]);
        assert!(!ok, "{law} with --ik succeeded");
        assert!(err.contains("--ik") && err.contains("joint-space controller") && err.contains(law), "{law}: {err}");
    }
    let (ok, _, err) = sim("ur5", &["--controller", "computed-torque", "--ik", "--trajectory", "sine"]);
    assert!(!ok);
    assert!(err.contains("--trajectory quintic"), "{err}");
}
