//! Agreement with Pinocchio 4.1.0 (data in tests/data, copied from the shared oracle): every field
//! ≤ 1e-9 relative (max-abs error over max-abs value).

use rmc_core::*;
use serde_json::Value;

const TOL: f64 = 1e-9;

fn mat(v: &Value) -> Vec<Vec<f64>> {
    v.as_array().unwrap().iter().map(|r| r.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()).collect()
}
fn vecf(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

fn rel_err(got: &[f64], want: &[f64]) -> f64 {
    assert_eq!(got.len(), want.len());
    let scale = want.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(1e-300);
    got.iter().zip(want).fold(0.0f64, |m, (a, b)| m.max((a - b).abs())) / scale
}

fn check(field: &str, arm: &str, k: usize, got: &[f64], want: &[f64], worst: &mut f64) {
    let e = rel_err(got, want);
    *worst = worst.max(e);
    assert!(e <= TOL, "{arm} sample {k} {field}: relative error {e:e}");
}

fn run(arm: &str, urdf: &str, data: &str, opts: LoadOptions) {
    let d: Value = serde_json::from_str(data).unwrap();
    let model = Model::from_urdf_str(urdf, &opts).unwrap();
    let names: Vec<String> =
        d["joint_names"].as_array().unwrap().iter().map(|s| s.as_str().unwrap().to_string()).collect();
    assert_eq!(model.joint_names(), names);
    assert_eq!(model.lower_limits(), vecf(&d["lower"]));
    assert_eq!(model.upper_limits(), vecf(&d["upper"]));
    let vel: Vec<f64> = model.joints().iter().map(|j| j.limits().velocity).collect();
    let eff: Vec<f64> = model.joints().iter().map(|j| j.limits().effort).collect();
    assert_eq!(vel, vecf(&d["velocity_limit"]));
    assert_eq!(eff, vecf(&d["effort_limit"]));
    let damping: Vec<f64> = model.joints().iter().map(|j| j.urdf_damping()).collect();
    assert_eq!(damping, vecf(&d["urdf_damping"]));
    let mut worst = 0.0;
    let pi = dynamic_params(&model, FrictionColumns::None);
    check("dynamic_params", arm, 0, pi.as_slice(), &vecf(&d["dynamic_params"]), &mut worst);
    let mut ws = Workspace::new(&model);
    let n = model.nv();
    let frame_names: Vec<String> = d["frames"].as_object().unwrap().keys().cloned().collect();
    for (k, s) in d["samples"].as_array().unwrap().iter().enumerate() {
        let (q, v, a) = (vecf(&s["q"]), vecf(&s["v"]), vecf(&s["a"]));
        check("rnea", arm, k, rnea(&model, &mut ws, &q, &v, &a).unwrap().as_slice(), &vecf(&s["rnea"]), &mut worst);
        check("nle", arm, k, nle(&model, &mut ws, &q, &v).unwrap().as_slice(), &vecf(&s["nle"]), &mut worst);
        check("g", arm, k, gravity(&model, &mut ws, &q).unwrap().as_slice(), &vecf(&s["g"]), &mut worst);
        let m_want: Vec<f64> = mat(&s["M"]).concat();
        let m = crba(&model, &mut ws, &q).unwrap();
        let m_got: Vec<f64> = (0..n).flat_map(|i| (0..n).map(move |j| (i, j))).map(|(i, j)| m[(i, j)]).collect();
        check("M", arm, k, &m_got, &m_want, &mut worst);
        check(
            "aba",
            arm,
            k,
            aba(&model, &mut ws, &q, &v, &vecf(&s["aba_tau"])).unwrap().as_slice(),
            &vecf(&s["aba"]),
            &mut worst,
        );
        let y_want = mat(&s["regressor"]).concat();
        let y = regressor(&model, &mut ws, &q, &v, &v, &a, FrictionColumns::None).unwrap();
        assert_eq!((y.nrows(), y.ncols()), (n, 10 * n));
        let y_got: Vec<f64> = (0..n).flat_map(|i| (0..10 * n).map(move |j| (i, j))).map(|(i, j)| y[(i, j)]).collect();
        check("regressor", arm, k, &y_got, &y_want, &mut worst);
        // C q̇ + g = nle (C itself is not in the oracle; its properties are tested in properties.rs)
        let c = coriolis(&model, &mut ws, &q, &v).unwrap().clone();
        let cv = &c * nalgebra::DVector::from_column_slice(&v);
        let g = gravity(&model, &mut ws, &q).unwrap().clone();
        check("C v + g", arm, k, (cv + g).as_slice(), &vecf(&s["nle"]), &mut worst);
        forward_kinematics(&model, &mut ws, &q).unwrap();
        for name in &frame_names {
            let fid = model.frame_index(name).unwrap();
            let pl = ws.o_m_f[fid].to_homogeneous_rows().concat();
            check(
                &format!("frame {name} placement"),
                arm,
                k,
                &pl,
                &mat(&s["frames"][name]["placement"]).concat(),
                &mut worst,
            );
            let j = frame_jacobian(&model, &mut ws, &q, fid).unwrap();
            let j_got: Vec<f64> = (0..6).flat_map(|r| (0..n).map(move |c| (r, c))).map(|(r, c)| j[(r, c)]).collect();
            check(
                &format!("frame {name} jacobian"),
                arm,
                k,
                &j_got,
                &mat(&s["frames"][name]["jacobian_lwa"]).concat(),
                &mut worst,
            );
        }
    }
    eprintln!("{arm}: worst relative error over all fields {worst:e}");
}

#[test]
fn panda_matches_pinocchio() {
    run(
        "panda",
        robots::PANDA_URDF,
        include_str!("data/panda.json"),
        LoadOptions::default().lock("panda_finger_joint1", 0.0).lock("panda_finger_joint2", 0.0),
    );
}

#[test]
fn ur5_matches_pinocchio() {
    run("ur5", robots::UR5_URDF, include_str!("data/ur5.json"), LoadOptions::default());
}
