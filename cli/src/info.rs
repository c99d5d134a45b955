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

/// Prints joints, limits, bodies and the gravity torques at the middle of the limits.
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
        "  {:<22} {:>9} {:>9} {:>8} {:>8} {:>8} {:>9}  merged links",
        "joint", "lower", "upper", "vel", "effort", "mass", "armature"
    );
    for (i, j) in model.joints().iter().enumerate() {
        println!(
            "  {:<22} {:>9.4} {:>9.4} {:>8.3} {:>8.2} {:>8.3} {:>9.2e}  {}",
            j.name(),
            j.limits().lower,
            j.limits().upper,
            j.limits().velocity,
            j.limits().effort,
            model.bodies()[i].mass,
            j.drive().armature,
            model.body_links()[i].join(", ")
        );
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
