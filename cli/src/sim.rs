//! `rmc sim`: a controller against the simulated arm, closed loop at the control rate.

use crate::arm::ArmArgs;
use crate::CliError;
use clap::Args;
use rmc_core::control::params::GainsFile;
use rmc_core::control::setup::{tip_payload, ControllerSetup};
use rmc_core::control::{check_gains_file, KnownTrajectory, LawKind};
use rmc_core::plant::{Integrator, Plant, PlantConfig, Substeps};
use rmc_core::simulation::{ClosedLoop, Record, ReferenceSource, Summary};
use rmc_core::trajectory::{check_within_limits, DefaultRun, JointTrajectory, Spline};
use rmc_core::Model;
use std::io::{IsTerminal, Write};
use std::path::PathBuf;

/// Arguments of `rmc sim`.
#[derive(Args, Debug)]
#[command(override_usage = concat!(
    "rmc sim --urdf <FILE> [--controller <NAME>, default ",
    crate::default_controller!(),
    "] [OPTIONS]\n       rmc sim --list"
))]
pub struct SimArgs {
    /// The arm (absent only with --list).
    #[command(flatten)]
    arm: Option<ArmArgs>,
    /// Control law (see `rmc sim --list`); the same default as `rmc fmu controller`.
    #[arg(long, value_name = "NAME", default_value = crate::DEFAULT_CONTROLLER)]
    controller: String,
    /// List the control laws and their parameters, then exit.
    #[arg(long)]
    list: bool,
    /// Gains file (TOML): one [<controller>] table per law and a [common] table.
    #[arg(long, value_name = "FILE.toml")]
    gains: Option<PathBuf>,
    /// Reference: quintic (q_start → q_goal in 2 s, hold 1 s), sine (10 s), excite (multi-sine, 10 s) or a CSV file `t,q_1..q_n`. The built-in runs are scaled down (with a note) so that the model's torque stays within 80 % of every effort limit and the velocity within 80 % of every velocity limit.
    #[arg(long, value_name = "quintic|sine|excite|FILE.csv", default_value = "quintic")]
    trajectory: String,
    /// Move the tip along a straight line instead: the quintic between the tip poses at q_start and q_goal
    /// (position and orientation, slerp), turned into a joint reference by inverse kinematics (damped least
    /// squares, joint limits respected) for a joint-space controller.
    #[arg(long)]
    ik: bool,
    /// Simulated time (s); default: the trajectory's own duration.
    #[arg(long, value_name = "S")]
    duration: Option<f64>,
    /// Control rate (Hz).
    #[arg(long, value_name = "HZ", default_value_t = 1000.0)]
    rate: f64,
    /// Delay the torque by whole control periods (as a CAN bus does).
    #[arg(long, value_name = "N", default_value_t = 0)]
    delay_cycles: usize,
    /// Give the controller a model whose inertial parameters per body are scaled by 1 + FRACTION.
    #[arg(long, value_name = "FRACTION", default_value_t = 0.0, allow_hyphen_values = true)]
    model_error: f64,
    /// Unknown point mass (kg) at the tip frame's origin, in the plant only.
    #[arg(long, value_name = "KG", default_value_t = 0.0)]
    payload: f64,
    /// Encoder noise, standard deviation in counts (quantization at --counts-per-rev is on whenever noise is).
    #[arg(long, value_name = "COUNTS", default_value_t = 0.0)]
    noise: f64,
    /// Encoder resolution (counts per joint revolution); default 2^17 with --noise, none otherwise.
    #[arg(long, value_name = "N")]
    counts_per_rev: Option<f64>,
    /// Seed of the noise generator.
    #[arg(long, value_name = "N", default_value_t = 0)]
    seed: u64,
    /// Plant integrator.
    #[arg(long, value_name = "rk4|semi-implicit-euler", default_value = "rk4")]
    integrator: String,
    /// Plant integration steps per control period: a number, or auto (the fewest that resolve the plant's
    /// fastest explicitly integrated mode at the start pose; the choice is noted on stderr when it matters)
    #[arg(long, value_name = "auto|N", default_value = "auto")]
    substeps: Substeps,
    /// Write a CSV time series and PNG plots into this directory.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Print one JSON summary object (`saturated_steps_per_joint` and `final_error_per_coordinate` are
    /// objects keyed by joint name, or by x, y, z for a task-space law's error; `warning` is null or the
    /// warning text).
    #[arg(long)]
    json: bool,
}

fn input(msg: impl Into<String>) -> CliError {
    CliError::Input(msg.into())
}

/// The names `--trajectory` takes besides a file.
const BUILT_IN_TRAJECTORIES: [&str; 3] = ["quintic", "sine", "excite"];

/// The reference the run follows.
fn trajectory(args: &SimArgs, model: &Model) -> Result<(JointTrajectory, DefaultRun), CliError> {
    let run = DefaultRun::from_model(model)?;
    // the built-in runs scaled down to the effort and velocity limits, with a note on stderr when they are
    let fitted = |fit: rmc_core::trajectory::Fit| {
        for note in fit.notes(&format!("--trajectory {}", args.trajectory), model) {
            eprintln!("note: {note}");
        }
        fit.trajectory
    };
    let traj = match args.trajectory.as_str() {
        "quintic" => fitted(run.quintic_within_limits(model)?),
        "sine" => fitted(run.sine_within_limits(model)?),
        "excite" => fitted(run.excite_within_limits(model)?),
        file if !std::path::Path::new(file).exists() => {
            return Err(input(format!(
                "--trajectory {file}: no such file; the built-in references are {} (or give a CSV file `t,q_1..q_n`)",
                BUILT_IN_TRAJECTORIES.join(", ")
            )))
        }
        file => JointTrajectory::from(Spline::from_csv_file(file, Some(model.nv()))?),
    };
    let limits: Vec<_> = model.joints().iter().map(|j| *j.limits()).collect();
    check_within_limits(&traj, &limits, 1.0 / args.rate)?;
    Ok((traj, run))
}

/// `--ik`: the tip's straight-line quintic from its pose at `q_start` to its pose at `q_goal` in 2 s, then
/// held, as a joint trajectory by second-order closed-loop IK (position and orientation, the joint
/// quintic as the null-space posture; see `rmc_core::ik::Clik`). Where the line cannot be followed from
/// `q_start` (a singular start, a joint limit in the way) the tip leaves it smoothly and a warning says by
/// how much.
fn ik_reference(
    args: &SimArgs,
    model: &Model,
    run: &DefaultRun,
    period: f64,
    ticks: u64,
) -> Result<rmc_core::ik::JointTrajectory, CliError> {
    use rmc_core::control::{OrientationReference, TaskReference};
    use rmc_core::ik::{PathConfig, Ticks};
    if args.trajectory != "quintic" {
        return Err(input("--ik moves the tip on the quintic of the default run: use it with --trajectory quintic"));
    }
    let mut ws = rmc_core::Workspace::new(model);
    let tip = model.tip_frame();
    let mut pose = |q: &[f64]| -> Result<nalgebra::Isometry3<f64>, CliError> {
        rmc_core::forward_kinematics(model, &mut ws, q)?;
        let x = ws.o_m_f[tip];
        let r = rmc_core::control::task::rotation_to_quaternion(&x.rotation);
        Ok(nalgebra::Isometry3::from_parts(nalgebra::Translation3::from(x.translation), r))
    };
    let (start, goal) = (pose(&run.q_start)?, pose(&run.q_goal)?);
    let path = rmc_core::trajectory::TaskTrajectory::quintic(&start, &goal, DefaultRun::QUINTIC_MOTION)?;
    // any deviation is accepted here and reported below
    let config = PathConfig {
        kind: rmc_core::control::task::TaskKind::Pose,
        max_deviation: f64::INFINITY,
        max_orientation_deviation: f64::INFINITY,
        ..PathConfig::default()
    };
    let sample = |t: f64| {
        let s = path.sample(t);
        TaskReference {
            x: s.x,
            xd: s.xd,
            xdd: s.xdd,
            orientation: Some(OrientationReference {
                rotation: s.rot,
                angular_velocity: s.w,
                angular_acceleration: s.wd,
            }),
        }
    };
    // the null space follows the joint-space quintic between the same configurations
    let quintic = run.quintic();
    let posture = |t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]| quintic.sample_into(t, q, qd, qdd);
    let traj = rmc_core::ik::joint_trajectory_with_posture(
        model,
        &config,
        &run.q_start,
        Ticks { t0: 0.0, dt: period, count: ticks as usize + 1 },
        sample,
        &posture,
    )?;
    let d = traj.deviation();
    if d.position > 1e-6 || d.orientation > 1e-5 {
        let sigma = rmc_core::frame_jacobian(model, &mut rmc_core::Workspace::new(model), &run.q_start, tip)?
            .singular_values()
            .min();
        let why = if sigma < 1e-6 {
            format!("J(q_start) is singular: smallest singular value {sigma:.1e}")
        } else {
            "a singularity or a joint limit (5 % margin) is in the way".to_string()
        };
        // where the last sample is
        let (t_end, q_end) = (traj.t()[traj.t().len() - 1], &traj.q()[traj.q().len() - 1]);
        let end = pose(q_end)?;
        let target = path.sample(t_end);
        let (p_end, o_end) =
            ((end.translation.vector - target.x).norm(), (target.rot * end.rotation.inverse()).angle());
        let then = if p_end <= 1e-6 && o_end <= 1e-5 {
            "then returns to it".to_string()
        } else {
            format!("and ends {p_end:.1e} m, {o_end:.1e} rad off it")
        };
        eprintln!(
            "warning: --ik: the tip cannot follow the straight line from q_start ({why}): it leaves it by up to {:.1} mm (t = {:.3} s) and {:.1e} rad (t = {:.3} s), {then}",
            1e3 * d.position, d.position_t, d.orientation, d.orientation_t
        );
    }
    if d.limit > 0.0 {
        eprintln!("warning: --ik: the joint reference passes a joint limit by {:.2e}", d.limit);
    }
    Ok(traj)
}

fn list() {
    for &k in LawKind::ALL {
        println!("{:<30} {}", k.name(), k.summary());
        for p in k.params() {
            println!("    [{}] {:<20} {:<10} {}", k.table(), p.key, p.unit, p.description);
        }
    }
    println!("common (every law):");
    for p in rmc_core::control::common::COMMON_PARAMS {
        println!("    [common] {:<20} {:<10} {}", p.key, p.unit, p.description);
    }
}

/// Runs `rmc sim`.
pub fn run(args: &SimArgs) -> Result<(), CliError> {
    if args.list {
        list();
        return Ok(());
    }
    let law = LawKind::from_name(&args.controller)?;
    if args.ik && law.space() == rmc_core::control::Space::Task {
        return Err(input(format!("--ik turns a task-space move into a joint reference for a joint-space controller; {} tracks the task space itself", law.name())));
    }
    let arm = args.arm.as_ref().ok_or_else(|| input("--urdf FILE is required (only --list works without an arm)"))?;
    let model = arm.load()?;
    let n = model.nv();
    if !(args.rate > 0.0 && args.rate.is_finite()) {
        return Err(input(format!("--rate {} must be a positive number of Hz", args.rate)));
    }
    if !(args.model_error > -1.0 && args.model_error.is_finite()) {
        return Err(input(format!("--model-error {} must be > -1 (a fraction: 0.2 = 20 % heavier)", args.model_error)));
    }
    if !(args.payload >= 0.0 && args.payload.is_finite()) {
        return Err(input(format!("--payload {} must be ≥ 0 kg", args.payload)));
    }
    if !(args.noise >= 0.0 && args.noise.is_finite()) {
        return Err(input(format!("--noise {} must be ≥ 0 counts", args.noise)));
    }
    let (traj, run) = trajectory(args, &model)?;
    let duration = args.duration.unwrap_or(traj.duration());
    if !(duration > 0.0 && duration.is_finite()) {
        return Err(input(format!("--duration {duration} must be > 0 s")));
    }
    let period = 1.0 / args.rate;
    let ticks = (duration / period).round() as u64;

    let mut setup = ControllerSetup::new(law, args.rate);
    (setup.model_error, setup.payload_estimate) = (args.model_error, 0.0);
    if let Some(path) = &args.gains {
        let gains = GainsFile::from_file(path)?;
        check_gains_file(&gains)?;
        for other in gains.table_names() {
            if other != "common" && LawKind::from_name(other).is_ok_and(|k| k != law) {
                eprintln!("note: [{other}] in {} is not used by {}", path.display(), law.name());
            }
        }
        setup.gains = Some(gains);
    }
    let reference: Box<dyn ReferenceSource + '_> = if args.ik {
        Box::new(ik_reference(args, &model, &run, period, ticks)?)
    } else {
        Box::new(move |t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]| traj.sample_into(t, q, qd, qdd))
    };
    // the whole trajectory is known in advance: laws that precompute along it may
    let mut known = KnownTrajectory::default();
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for k in 0..=ticks {
        reference.sample(k as f64 * period, &mut q, &mut qd, &mut qdd);
        known.q.push(q.clone());
        known.qd.push(qd.clone());
        known.qdd.push(qdd.clone());
    }
    let q0 = known.q[0].clone();
    let controller = setup.build(&model, Some(known))?;

    let integrator = match args.integrator.as_str() {
        "rk4" => Integrator::Rk4,
        "semi-implicit-euler" => Integrator::SemiImplicitEuler,
        other => return Err(input(format!("--integrator {other}: expected rk4 or semi-implicit-euler"))),
    };
    let counts_per_rad = match (args.counts_per_rev, args.noise > 0.0) {
        (Some(c), _) if !(c > 0.0 && c.is_finite()) => return Err(input(format!("--counts-per-rev {c} must be > 0"))),
        (Some(c), _) => Some(c / (2.0 * std::f64::consts::PI)),
        (None, true) => Some(131072.0 / (2.0 * std::f64::consts::PI)),
        (None, false) => None,
    };
    let payload = (args.payload > 0.0).then(|| tip_payload(&model, args.payload));
    let plant_cfg = PlantConfig {
        integrator,
        counts_per_rad,
        position_noise: counts_per_rad.map_or(0.0, |c| args.noise / c),
        seed: args.seed,
        payload,
        ..PlantConfig::default()
    };
    // the plant starts at rest where the reference starts (q_start for the default runs, a CSV's first row)
    let mut plant = Plant::new(&model, plant_cfg, &q0)?;
    if let Some(note) = plant.apply_substeps(args.substeps, period)?.note {
        eprintln!("note: {note}");
    }
    let mut cl = ClosedLoop::new(plant, controller, reference.as_ref(), args.delay_cycles)?;

    let mut records: Vec<Record> = Vec::new();
    let keep = args.out.is_some();
    let bar = (std::io::stderr().is_terminal() && ticks >= 20_000).then(|| {
        let b = indicatif::ProgressBar::new(ticks);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} ticks ({eta})")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    });
    let summary = cl.run(ticks, |r| {
        if keep {
            records.push(r.clone());
        }
        if let Some(b) = &bar {
            if r.t * args.rate % 1000.0 < 1.0 {
                b.set_position((r.t * args.rate) as u64);
            }
        }
    })?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    if let Some(dir) = &args.out {
        write_outputs(dir, &model, law, &records, &summary)?;
    }
    print_summary(&summary, args.json, law)
}

/// The summary on stdout (text, or one JSON object with `--json`), and on stderr a `warning:` naming the
/// worst joint (task-space laws: coordinate) and the likely cause when the final error exceeds 1e-2 rad
/// (m) ([`rmc_core::simulation::Diagnosis`]). The exit status stays 0: a run that does not converge is a
/// result, not an error.
fn print_summary(s: &Summary, json: bool, law: LawKind) -> Result<(), CliError> {
    if let Some(d) = &s.diagnosis {
        eprintln!("warning: {d}");
    }
    if json {
        println!("{}", serde_json::to_string(s).map_err(|e| input(e.to_string()))?);
        return Ok(());
    }
    let unit = if law.space() == rmc_core::control::Space::Task { "m" } else { "rad" };
    println!("controller      {}", s.controller);
    println!("rms error       {:.3e} {unit}", s.rms_error);
    println!("max error       {:.3e} {unit}", s.max_error);
    println!("final error     {:.3e} {unit}", s.final_error);
    println!("max |tau|       {:.3} N.m", s.max_torque);
    println!("saturated steps {}", s.saturated_steps);
    let per: Vec<String> = s
        .joints
        .iter()
        .zip(&s.saturated_steps_per_joint)
        .filter(|(_, k)| **k > 0)
        .map(|(name, k)| format!("{name} {k}"))
        .collect();
    if !per.is_empty() {
        println!("  per joint     {}", per.join(", "));
    }
    println!(
        "simulated       {:.3} s in {:.3} s wall ({:.0}x real time)",
        s.sim_time_s,
        s.wall_time_s,
        s.sim_time_s / s.wall_time_s.max(1e-9)
    );
    Ok(())
}

/// The per-tick columns of `timeseries.csv` (conventions: [`crate::csv`]): `t [s]`, `q_<joint>`, `q_ref_<joint>`,
/// `tau_<joint>`; for a task-space law the tip position `x_x..x_z [m]` and its reference `x_ref_x..x_ref_z [m]`
/// (forward kinematics of q and of q_ref: the task reference the laws track); `error` (the true tracking
/// error, rad or m), `e_norm` (the controller's own error norm, from the measured state), `lyapunov`,
/// `saturated` (joints at their effort limit).
fn csv_header(model: &Model, task_space: bool) -> Vec<String> {
    use crate::csv::{joint_columns, Quantity};
    let joints: Vec<(String, rmc_core::JointKind)> =
        model.joints().iter().map(|j| (j.name().to_string(), j.kind())).collect();
    let mut header = vec!["t [s]".to_string()];
    header.extend(joint_columns("q", Quantity::Position, &joints));
    header.extend(joint_columns("q_ref", Quantity::Position, &joints));
    header.extend(joint_columns("tau", Quantity::Effort, &joints));
    if task_space {
        for prefix in ["x", "x_ref"] {
            header.extend(["x", "y", "z"].map(|c| format!("{prefix}_{c} [m]")));
        }
    }
    let unit = if task_space { "m" } else { "rad" };
    header.extend([format!("error [{unit}]"), format!("e_norm [{unit}]"), "lyapunov".into(), "saturated".into()]);
    header
}

fn write_outputs(
    dir: &std::path::Path,
    model: &Model,
    law: LawKind,
    records: &[Record],
    summary: &Summary,
) -> Result<(), CliError> {
    use crate::csv::float;
    std::fs::create_dir_all(dir).map_err(|e| input(format!("cannot create {}: {e}", dir.display())))?;
    let path = dir.join("timeseries.csv");
    let file = std::fs::File::create(&path).map_err(|e| input(format!("cannot write {}: {e}", path.display())))?;
    let mut w = std::io::BufWriter::new(file);
    let task_space = law.space() == rmc_core::control::Space::Task;
    let io = |e: std::io::Error| input(format!("cannot write {}: {e}", path.display()));
    writeln!(w, "{}", csv_header(model, task_space).join(",")).map_err(io)?;
    let (mut ws, tip) = (rmc_core::Workspace::new(model), model.tip_frame());
    let mut tip_position = |q: &[f64]| -> Result<[f64; 3], CliError> {
        rmc_core::forward_kinematics(model, &mut ws, q)?;
        let p = ws.o_m_f[tip].translation;
        Ok([p.x, p.y, p.z])
    };
    for r in records {
        let mut row = vec![float(r.t)];
        row.extend(r.q.iter().chain(&r.q_ref).chain(&r.tau).map(|v| float(*v)));
        if task_space {
            let (x, x_ref) = (tip_position(&r.q)?, tip_position(&r.q_ref)?);
            row.extend(x.iter().chain(&x_ref).map(|v| float(*v)));
        }
        row.extend([float(r.error), float(r.e_norm), float(r.lyapunov), r.saturated.to_string()]);
        writeln!(w, "{}", row.join(",")).map_err(io)?;
    }
    w.flush().map_err(io)?;
    crate::plot::error_and_torque(dir, model, records, summary).map_err(|e| input(format!("plot: {e}")))?;
    Ok(())
}
