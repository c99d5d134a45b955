//! The controller FMU's variables (see the parent module for the conventions): inputs `q`, `qd`, `q_ref`,
//! `qd_ref`, `qdd_ref` per joint and `x_ref`, `xd_ref`, `xdd_ref` per task axis; outputs `tau`, `e_norm`,
//! `V`, `saturated`, `pi_hat`; parameters `controller`, `T_c`, `model_error`, `payload_estimate`,
//! `use_x_ref`, `trajectory.*`, `common.*` and every law's gains `<table>.<key>`.

use super::*;
use rmc_core::control::adaptive::ParamLayout;

const AXES: [&str; 3] = ["x", "y", "z"];

pub(super) fn build(model: &Model, settings: &Settings, gains: Option<&GainsFile>) -> Result<VariableTable> {
    let n = model.nv();
    if n == 0 {
        return Err(FmuError::Describe { message: "the arm has no movable joint".into() });
    }
    let run = default_run(model)?;
    let tip0 = tip_position(model, &run.q_start)?;
    let mut b = TableBuilder::default();
    inputs(&mut b, model, &run, tip0);
    outputs(&mut b, model);
    let (laws, common) = law_starts(model, settings, gains)?;
    parameters(&mut b, model, settings, &run)?;
    push_common(&mut b, model, &common)?;
    for (law, values) in &laws {
        let (values, note) = match values {
            Ok(v) => (v.clone(), DERIVED_NOTE.to_string()),
            Err(reason) => (BTreeMap::new(), format!(" [{} cannot be configured for this arm: {reason}]", law.name())),
        };
        let law = *law;
        push_specs(&mut b, model, law.table(), law.params(), &values, &note, move |key, index| Binding::Gain {
            law,
            key,
            index,
        })?;
    }
    let stop_time = match settings.controller.trajectory {
        TrajectorySource::Sine => DefaultRun::DURATION,
        TrajectorySource::External | TrajectorySource::Quintic => DefaultRun::QUINTIC_MOTION + DefaultRun::QUINTIC_HOLD,
    };
    let experiment = DefaultExperiment { start_time: 0.0, stop_time, step_size: settings.period() };
    Ok(VariableTable::new(FmuKind::Controller, model, settings, b, experiment))
}

fn inputs(b: &mut TableBuilder, model: &Model, run: &DefaultRun, tip0: [f64; 3]) {
    let n = model.nv();
    type Input = (&'static str, usize, &'static str, IndexBinding);
    let per_joint: [Input; 5] = [
        ("q", 0, "measured position of joint", Binding::Q),
        ("qd", 1, "measured velocity of joint", Binding::Qd),
        ("q_ref", 0, "reference position (trajectory.source = external) of joint", Binding::QRef),
        ("qd_ref", 1, "reference velocity (trajectory.source = external) of joint", Binding::QdRef),
        ("qdd_ref", 2, "reference acceleration (trajectory.source = external) of joint", Binding::QddRef),
    ];
    for (base, order, what, bind) in per_joint {
        for i in 0..n {
            let start = if order == 0 { run.q_start[i] } else { 0.0 };
            let j = model.joint(i);
            b.push(
                format!("{base}[{i}]", i = i + 1),
                Decl::input(
                    start,
                    Some(joint_types(model, i)[order]),
                    format!("{what} {} ({})", i + 1, j.name()),
                    bind(i),
                ),
            );
        }
    }
    let task: [(&'static str, &'static str, &'static str, IndexBinding); 3] = [
        ("x_ref", "Length", "task reference position", Binding::XRef),
        ("xd_ref", "Velocity", "task reference velocity", Binding::XdRef),
        ("xdd_ref", "Acceleration", "task reference acceleration", Binding::XddRef),
    ];
    for (k, (base, ty, what, bind)) in task.into_iter().enumerate() {
        for (a, axis) in AXES.iter().enumerate() {
            let start = if k == 0 { tip0[a] } else { 0.0 };
            let d = format!(
                "{what} {axis} of the tip frame `{}` in the world frame (used by the task-space laws when use_x_ref = true and trajectory.source = external)",
                model.tip_link()
            );
            b.push(format!("{base}[{}]", a + 1), Decl::input(start, Some(ty), d, bind(a)));
        }
    }
}

fn outputs(b: &mut TableBuilder, model: &Model) {
    let n = model.nv();
    for i in 0..n {
        let d = format!(
            "command of joint {} ({}) after the limits; direct feedthrough: computed from the current inputs",
            i + 1,
            model.joint(i).name()
        );
        b.push(
            format!("tau[{}]", i + 1),
            Decl::output(VarType::Real, Variability::Continuous, d, Binding::Tau(i)).typed(joint_types(model, i)[3]),
        );
    }
    b.push(
        "e_norm",
        Decl::output(
            VarType::Real,
            Variability::Continuous,
            "norm of the tracking error (rad/m for joint-space laws, m for task-space laws)".into(),
            Binding::ENorm,
        ),
    );
    b.push(
        "V",
        Decl::output(
            VarType::Real,
            Variability::Continuous,
            "Lyapunov function value where the law's theory gives one (its unit depends on the law); NaN elsewhere"
                .into(),
            Binding::Lyapunov,
        ),
    );
    b.push(
        "saturated",
        Decl::output(
            VarType::Integer,
            Variability::Discrete,
            "number of joints whose command the torque limit clipped (0: none)".into(),
            Binding::Saturated,
        ),
    );
    let full = ParamLayout { n, friction: true, armature: true };
    for (j, name) in full.names().into_iter().enumerate() {
        let unit = pi_unit(&name);
        let d = format!(
            "adaptive law's estimate of {name}; 0 when the law is not adaptive or its layout lacks the entry (friction_columns, armature_columns)"
        );
        b.push(
            format!("pi_hat[{}]", j + 1),
            Decl::output(VarType::Real, Variability::Discrete, d, Binding::PiHat(j)).unit(unit),
        );
    }
}

/// The unit of an adaptive parameter named by `ParamLayout::names` (`body3.h_x`, `joint2.F_v`).
fn pi_unit(name: &str) -> &'static str {
    let p = name.rsplit('.').next().unwrap_or("");
    match p {
        "m" => "kg",
        "h_x" | "h_y" | "h_z" => "kg.m",
        "F_v" => "N.m.s/rad",
        "F_c" => "N.m",
        _ => "kg.m2",
    }
}

fn parameters(b: &mut TableBuilder, model: &Model, settings: &Settings, run: &DefaultRun) -> Result<()> {
    let n = model.nv();
    let laws: Vec<&'static str> = LawKind::ALL.iter().map(|k| k.name()).collect();
    let law_type = b.enum_type("rmc.Controller", &laws, "the control laws of rmc (CLI names)")?;
    let law = settings.law()?;
    let law_index = LawKind::ALL.iter().position(|k| *k == law).unwrap_or(0);
    b.push(
        "controller",
        Decl::parameter(
            VarType::Enumeration(law_type),
            Start::Integer(enum_value(law_index)),
            "control law (set with fmi2SetInteger before initialization)",
            Binding::Controller,
        ),
    );
    let c = &settings.controller;
    b.push(
        "T_c",
        Decl::parameter(
            VarType::Real,
            Start::Real(settings.period()),
            "control period: the law runs on the grid t0 + k T_c inside each communication step (zero-order hold)",
            Binding::ControlPeriod,
        )
        .typed("Time")
        .bounds(Some(0.0), None),
    );
    b.push(
        "model_error",
        Decl::parameter(
            VarType::Real,
            Start::Real(c.model_error),
            "relative error of every inertial parameter of the controller's model (0.2: 20 % heavier); > -1",
            Binding::ModelError,
        )
        .bounds(Some(-1.0), None),
    );
    b.push(
        "payload_estimate",
        Decl::parameter(
            VarType::Real,
            Start::Real(c.payload_estimate),
            "payload mass the controller's model assumes at the tip link's origin",
            Binding::PayloadEstimate,
        )
        .typed("Mass")
        .bounds(Some(0.0), None),
    );
    b.push(
        "use_x_ref",
        Decl::parameter(
            VarType::Boolean,
            Start::Boolean(false),
            "task-space laws track the x_ref, xd_ref, xdd_ref inputs (true) or the forward kinematics of the joint reference (false)",
            Binding::UseXRef,
        ),
    );
    let sources = source_names();
    let source_type = b.enum_type("rmc.TrajectorySource", &sources, "where the reference comes from")?;
    let source_index = TrajectorySource::ALL.iter().position(|s| *s == c.trajectory).unwrap_or(0);
    b.push(
        "trajectory.source",
        Decl::parameter(
            VarType::Enumeration(source_type),
            Start::Integer(enum_value(source_index)),
            "reference: external (the q_ref, qd_ref, qdd_ref inputs), quintic (q_start → q_goal in motion_time, then hold_time) or sine (q_start + amplitude (1 − cos 2π frequency t) for duration)",
            Binding::TrajectorySource,
        ),
    );
    let joint_params: [(&str, &str, IndexBinding, &[f64]); 2] = [
        ("q_start", "start of the built-in quintic and sine, joint", Binding::TrajectoryQStart, &run.q_start),
        ("q_goal", "goal of the built-in quintic, joint", Binding::TrajectoryQGoal, &run.q_goal),
    ];
    for (key, what, bind, values) in joint_params {
        for i in 0..n {
            b.push(
                format!("trajectory.{key}[{}]", i + 1),
                Decl::parameter(VarType::Real, Start::Real(values[i]), format!("{what} {}", i + 1), bind(i))
                    .typed(joint_types(model, i)[0]),
            );
        }
    }
    let time = |b: &mut TableBuilder, key: &str, v: f64, what: &str, bind: Binding| {
        b.push(
            format!("trajectory.{key}"),
            Decl::parameter(VarType::Real, Start::Real(v), what, bind).typed("Time").bounds(Some(0.0), None),
        );
    };
    time(b, "motion_time", DefaultRun::QUINTIC_MOTION, "duration of the quintic motion", Binding::TrajectoryMotionTime);
    time(b, "hold_time", DefaultRun::QUINTIC_HOLD, "hold of q_goal after the quintic", Binding::TrajectoryHoldTime);
    for i in 0..n {
        let (sigma, _) = run.direction(i);
        b.push(
            format!("trajectory.amplitude[{}]", i + 1),
            Decl::parameter(
                VarType::Real,
                Start::Real(sigma * run.amplitude(i)),
                format!(
                    "signed amplitude of the built-in sine, joint {} (q stays within q_start + [0, 2 amplitude])",
                    i + 1
                ),
                Binding::TrajectoryAmplitude(i),
            )
            .typed(joint_types(model, i)[0]),
        );
    }
    b.push(
        "trajectory.frequency",
        Decl::parameter(
            VarType::Real,
            Start::Real(DefaultRun::SINE_FREQUENCY),
            "frequency of the built-in sine",
            Binding::TrajectoryFrequency,
        )
        .typed("Frequency")
        .bounds(Some(0.0), None),
    );
    time(
        b,
        "duration",
        DefaultRun::DURATION,
        "duration of the built-in sine (then held at rest)",
        Binding::TrajectoryDuration,
    );
    Ok(())
}
