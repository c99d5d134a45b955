//! Options shared by every command that loads an arm.

use crate::CliError;
use clap::Args;
use rmc_core::{LoadOptions, Model, RobotFile};
use std::path::PathBuf;

/// Which arm, cut how.
#[derive(Args, Debug, Clone)]
pub struct ArmArgs {
    /// URDF file of the arm.
    #[arg(long, value_name = "FILE")]
    pub urdf: PathBuf,
    /// Base link (world frame); default: the URDF root.
    #[arg(long, value_name = "LINK")]
    pub base: Option<String>,
    /// Tip link; default: the end of the only movable chain.
    #[arg(long, value_name = "LINK")]
    pub tip: Option<String>,
    /// Lock a joint at a value (rad or m), e.g. --lock panda_finger_joint1=0. Repeatable.
    #[arg(long = "lock", value_name = "JOINT=VALUE", value_parser = parse_lock)]
    pub locks: Vec<(String, f64)>,
    /// Gravity in the base frame, m/s².
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_vec3, default_value = "0,0,-9.81", allow_hyphen_values = true)]
    pub gravity: [f64; 3],
    /// Robot file (TOML) with drive data: gear ratios, rotor inertia, friction.
    #[arg(long, value_name = "FILE.toml")]
    pub robot: Option<PathBuf>,
    /// Refuse links whose principal moments of inertia violate the triangle inequality (by default they
    /// load, with a warning on stderr naming the link).
    #[arg(long)]
    pub strict_inertia: bool,
}

fn parse_lock(s: &str) -> Result<(String, f64), String> {
    let (name, value) = s.split_once('=').ok_or_else(|| format!("expected JOINT=VALUE, got `{s}`"))?;
    let v: f64 = value.trim().parse().map_err(|_| format!("lock value `{value}` of `{name}` is not a number"))?;
    if !v.is_finite() {
        return Err(format!("lock value of `{name}` must be finite"));
    }
    Ok((name.trim().to_string(), v))
}

fn parse_vec3(s: &str) -> Result<[f64; 3], String> {
    let parts: Vec<&str> = s.split(',').collect();
    if parts.len() != 3 {
        return Err(format!("expected X,Y,Z, got `{s}`"));
    }
    let mut out = [0.0f64; 3];
    for (o, p) in out.iter_mut().zip(parts) {
        *o = p.trim().parse().map_err(|_| format!("`{p}` is not a number"))?;
        if !o.is_finite() {
            return Err(format!("`{p}` is not finite"));
        }
    }
    Ok(out)
}

impl ArmArgs {
    /// Loads the model these options describe; load warnings go to stderr as `warning: ...`.
    pub fn load(&self) -> Result<Model, CliError> {
        let robot_file = match &self.robot {
            Some(p) => Some(RobotFile::from_file(p)?),
            None => None,
        };
        let opts = LoadOptions {
            base: self.base.clone(),
            tip: self.tip.clone(),
            locks: self.locks.clone(),
            gravity: nalgebra::Vector3::from(self.gravity),
            robot_file,
            strict_inertia: self.strict_inertia,
        };
        let (model, warnings) = Model::from_urdf_file_with_warnings(&self.urdf, &opts)?;
        for w in &warnings {
            eprintln!("warning: {w}");
        }
        Ok(model)
    }
}
