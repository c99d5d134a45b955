//! `rmc info`: a summary of the loaded arm.

use crate::arm::ArmArgs;
use crate::CliError;
use clap::Args;
use rmc_core::{crba, gravity, Workspace};

/// Arguments of `rmc info`.
#[derive(Args, Debug)]
pub struct InfoArgs {
    #[command(flatten)]
    arm: ArmArgs,
}

/// A coefficient as a person reads it: `0` for zero, 4 significant digits in plain notation from 0.01 up,
/// scientific notation below (`1.25e-4`).
fn small(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if v.abs() >= 0.01 && v.abs() < 1e5 {
        format!("{v:.4}").trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        format!("{v:.2e}")
    }
}

/// The laws that read a joint's effort limit (the `[common] torque_limit` default) beyond clamping the
/// command, and what for.
const LAWS_NEEDING_EFFORT: [(&str, &str); 3] = [
    ("pid", "its anti-windup acts at the torque limit"),
    ("pid-cascade", "its anti-windup acts at the torque limit"),
    ("adaptive", "its friction parameters are bounded by a fraction of it"),
];

/// The warning for joints whose URDF gives no effort limit.
fn unbounded_effort_warning(joints: &[&str]) -> String {
    let laws: Vec<String> = LAWS_NEEDING_EFFORT.iter().map(|(law, why)| format!("{law} ({why})")).collect();
    format!(
        "warning: no effort limit in the URDF for {}: the torque is unbounded there; {} need one: set [common] \
         torque_limit in a --gains file",
        joints.iter().map(|j| format!("`{j}`")).collect::<Vec<_>>().join(", "),
        laws.join(", ")
    )
}

/// Prints joints, limits, damping and friction, bodies and the gravity torques at the middle of the limits;
/// warns on stderr about joints without an effort limit.
pub fn run(args: &InfoArgs) -> Result<(), CliError> {
    let model = args.arm.load()?;
    println!(
        "{}: {} DOF, base `{}`, tip `{}`, {:.3} kg moving, gravity {:?} m/s²",
        model.name(),
        model.nv(),
        model.base_link(),
        model.tip_link(),
        model.total_mass(),
        model.gravity().as_slice()
    );
    for (name, v) in model.locked() {
        println!("  locked {name} = {v}");
    }
    println!(
        "  {:<22} {:>9} {:>9} {:>10} {:>8} {:>8} {:>10} {:>10} {:>9}  merged links",
        "joint", "lower", "upper", "vel", "effort", "mass", "armature", "damping", "friction"
    );
    println!(
        "  {:<22} {:>9} {:>9} {:>10} {:>8} {:>8} {:>10} {:>10} {:>9}",
        "", "[rad|m]", "[rad|m]", "[rad|m/s]", "[N·m|N]", "[kg]", "[kg·m²]", "[N·m·s]", "[N·m|N]"
    );
    for (i, j) in model.joints().iter().enumerate() {
        let l = j.limits();
        let effort = if l.effort.is_finite() { format!("{:.2}", l.effort) } else { "none".to_string() };
        println!(
            "  {:<22} {:>9.4} {:>9.4} {:>10.3} {:>8} {:>8.3} {:>10} {:>10} {:>9}  {}",
            j.name(),
            l.lower,
            l.upper,
            l.velocity,
            effort,
            model.bodies()[i].mass,
            small(j.drive().armature),
            small(j.friction().viscous),
            small(j.friction().coulomb),
            model.body_links()[i].join(", ")
        );
    }
    let unbounded: Vec<&str> =
        model.joints().iter().filter(|j| !j.limits().effort.is_finite()).map(|j| j.name()).collect();
    if !unbounded.is_empty() {
        eprintln!("{}", unbounded_effort_warning(&unbounded));
    }
    let q: Vec<f64> = model
        .joints()
        .iter()
        .map(|j| {
            if j.limits().lower.is_finite() && j.limits().upper.is_finite() {
                0.5 * (j.limits().lower + j.limits().upper)
            } else {
                0.0
            }
        })
        .collect();
    let mut ws = Workspace::new(&model);
    let g = gravity(&model, &mut ws, &q)?.clone();
    let m = crba(&model, &mut ws, &q)?.clone();
    println!("  at mid-range q = {:.3?}:", q);
    println!("    g(q) = {:.3?} N·m", g.as_slice());
    println!("    diag M(q) = {:.4?} kg·m²", m.diagonal().as_slice());
    Ok(())
}
