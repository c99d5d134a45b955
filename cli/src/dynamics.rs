//! `rmc dynamics`: the rigid-body dynamics of an arm at given states, as JSON.

use crate::arm::ArmArgs;
use crate::CliError;
use clap::Args;
use rmc_core::{
    aba, coriolis, crba, dynamic_params, forward_kinematics, frame_jacobian, gravity, nle, regressor, rnea,
    FrictionColumns, Workspace,
};
use serde::Deserialize;
use serde_json::{json, Map, Value};
use std::path::PathBuf;

/// Arguments of `rmc dynamics`.
#[derive(Args, Debug)]
pub struct DynamicsArgs {
    #[command(flatten)]
    arm: ArmArgs,
    /// Frames whose placement and Jacobian to report (comma-separated names).
    #[arg(long, value_delimiter = ',', value_name = "NAME,NAME...")]
    frames: Vec<String>,
    /// JSON file: {"samples": [{"q": [...], "v": [...], "a": [...], "tau": [...]?}, ...]}.
    #[arg(long, value_name = "FILE.json")]
    samples: PathBuf,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Samples {
    samples: Vec<Sample>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Sample {
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    tau: Option<Vec<f64>>,
}

fn rows(m: &nalgebra::DMatrix<f64>) -> Value {
    json!((0..m.nrows()).map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect::<Vec<f64>>()).collect::<Vec<_>>())
}

fn check_vec(k: usize, field: &'static str, x: &[f64], n: usize) -> Result<(), CliError> {
    if x.len() != n {
        return Err(CliError::Input(format!("samples[{k}].{field}: expected {n} values, got {}", x.len())));
    }
    if let Some(i) = x.iter().position(|v| !v.is_finite()) {
        return Err(CliError::Input(format!("samples[{k}].{field}[{i}] is not finite")));
    }
    Ok(())
}

/// Runs the command: prints the JSON document on stdout.
pub fn run(args: &DynamicsArgs) -> Result<(), CliError> {
    // rigid body only: armature belongs to the drive, not to these fields
    let model = args.arm.load()?.without_armature();
    let text = std::fs::read_to_string(&args.samples)
        .map_err(|e| CliError::Input(format!("cannot read {}: {e}", args.samples.display())))?;
    let samples: Samples =
        serde_json::from_str(&text).map_err(|e| CliError::Input(format!("{}: {e}", args.samples.display())))?;
    let frames: Vec<(String, usize)> = args
        .frames
        .iter()
        .filter(|f| !f.is_empty())
        .map(|f| model.frame_index(f).map(|i| (f.clone(), i)))
        .collect::<Result<_, _>>()?;
    let n = model.nv();
    for (k, s) in samples.samples.iter().enumerate() {
        check_vec(k, "q", &s.q, n)?;
        check_vec(k, "v", &s.v, n)?;
        check_vec(k, "a", &s.a, n)?;
        if let Some(t) = &s.tau {
            check_vec(k, "tau", t, n)?;
        }
    }
    let mut ws = Workspace::new(&model);
    let mut out_samples = Vec::with_capacity(samples.samples.len());
    for s in &samples.samples {
        let mut o = Map::new();
        o.insert("rnea".into(), json!(rnea(&model, &mut ws, &s.q, &s.v, &s.a)?.as_slice()));
        o.insert("M".into(), rows(crba(&model, &mut ws, &s.q)?));
        o.insert("nle".into(), json!(nle(&model, &mut ws, &s.q, &s.v)?.as_slice()));
        o.insert("g".into(), json!(gravity(&model, &mut ws, &s.q)?.as_slice()));
        o.insert("C".into(), rows(coriolis(&model, &mut ws, &s.q, &s.v)?));
        o.insert(
            "regressor".into(),
            rows(&regressor(&model, &mut ws, &s.q, &s.v, &s.v, &s.a, FrictionColumns::None)?.clone_owned()),
        );
        if let Some(tau) = &s.tau {
            o.insert("aba".into(), json!(aba(&model, &mut ws, &s.q, &s.v, tau)?.as_slice()));
        }
        let mut fr = Map::new();
        forward_kinematics(&model, &mut ws, &s.q)?;
        for (name, id) in &frames {
            let placement = ws.o_m_f[*id].to_homogeneous_rows();
            let jac = rows(frame_jacobian(&model, &mut ws, &s.q, *id)?);
            fr.insert(name.clone(), json!({"placement": placement, "jacobian_lwa": jac}));
        }
        o.insert("frames".into(), Value::Object(fr));
        out_samples.push(Value::Object(o));
    }
    let doc = json!({
        "joint_names": model.joint_names(),
        "dynamic_params": dynamic_params(&model, FrictionColumns::None).as_slice(),
        "samples": out_samples,
    });
    println!("{}", serde_json::to_string(&doc).map_err(|e| CliError::Input(e.to_string()))?);
    Ok(())
}
