//! The plant FMU's variables (see the parent module for the conventions): input `tau` per joint; outputs
//! `q`, `qd` per joint and the tip position `x_tip[1..3]`; parameters `q0`, `qd0` per joint, `payload`,
//! `friction`, `counts_per_rev`, `integrator`, `substeps`, and the discard thresholds `limit_margin`,
//! `velocity_factor`.

use super::*;

pub(super) fn build(model: &Model, settings: &Settings) -> Result<VariableTable> {
    let n = model.nv();
    if n == 0 {
        return Err(FmuError::Describe { message: "the arm has no movable joint".into() });
    }
    let run = default_run(model)?;
    let p = &settings.plant;
    let mut b = TableBuilder::default();
    for i in 0..n {
        let d = format!("torque (force) applied at joint {} ({})", i + 1, model.joint(i).name());
        b.push(format!("tau[{}]", i + 1), Decl::input(0.0, Some(joint_types(model, i)[3]), d, Binding::PlantTau(i)));
    }
    let outs: [(&str, usize, &str, IndexBinding); 2] =
        [("q", 0, "position of joint", Binding::PlantQ), ("qd", 1, "velocity of joint", Binding::PlantQd)];
    for (base, order, what, bind) in outs {
        for i in 0..n {
            let d = format!(
                "{what} {} ({}), as measured (quantized when counts_per_rev > 0); changes only in fmi2DoStep, which answers fmi2Discard when a joint goes more than limit_margin of its range beyond a finite position limit or faster than velocity_factor times a finite velocity limit",
                i + 1,
                model.joint(i).name()
            );
            b.push(
                format!("{base}[{}]", i + 1),
                Decl::output(VarType::Real, Variability::Continuous, d, bind(i)).typed(joint_types(model, i)[order]),
            );
        }
    }
    for (k, axis) in ["x", "y", "z"].iter().enumerate() {
        let d = format!("{axis} of the tip frame `{}`'s origin in the world frame (true state)", model.tip_link());
        b.push(
            format!("x_tip[{}]", k + 1),
            Decl::output(VarType::Real, Variability::Continuous, d, Binding::Tip(k)).typed("Length"),
        );
    }
    for i in 0..n {
        let (lo, hi) = rmc_core::control::defaults::sampling_range(model, i);
        let limits = model.joint(i).limits();
        let bounds =
            if limits.lower.is_finite() && limits.upper.is_finite() { (Some(lo), Some(hi)) } else { (None, None) };
        b.push(
            format!("q0[{}]", i + 1),
            Decl::parameter(
                VarType::Real,
                Start::Real(run.q_start[i]),
                format!("initial position of joint {} (default: the default run's q_start)", i + 1),
                Binding::Q0(i),
            )
            .typed(joint_types(model, i)[0])
            .bounds(bounds.0, bounds.1),
        );
    }
    for i in 0..n {
        b.push(
            format!("qd0[{}]", i + 1),
            Decl::parameter(
                VarType::Real,
                Start::Real(0.0),
                format!("initial velocity of joint {}", i + 1),
                Binding::Qd0(i),
            )
            .typed(joint_types(model, i)[1]),
        );
    }
    b.push(
        "payload",
        Decl::parameter(
            VarType::Real,
            Start::Real(p.payload),
            "point mass rigidly attached at the tip link's origin, unknown to controllers",
            Binding::Payload,
        )
        .typed("Mass")
        .bounds(Some(0.0), None),
    );
    b.push(
        "friction",
        Decl::parameter(
            VarType::Real,
            Start::Real(p.friction),
            "scale of the model's joint friction (1: as in the model and robot file, 0: none)",
            Binding::Friction,
        )
        .bounds(Some(0.0), None),
    );
    b.push(
        "counts_per_rev",
        Decl::parameter(
            VarType::Integer,
            Start::Integer(p.counts_per_rev),
            "encoder resolution in counts per joint revolution (per metre for prismatic joints; 0: ideal measurement)",
            Binding::CountsPerRev,
        )
        .bounds(Some(0.0), None),
    );
    let ty = b.enum_type("rmc.Integrator", INTEGRATOR_NAMES, "integration scheme of the plant")?;
    let index = INTEGRATOR_NAMES.iter().position(|s| *s == p.integrator).unwrap_or(0);
    b.push(
        "integrator",
        Decl::parameter(
            VarType::Enumeration(ty),
            Start::Integer(enum_value(index)),
            "integrator: rk4 (classical Runge–Kutta) or semi-implicit-euler",
            Binding::Integrator,
        ),
    );
    b.push(
        "substeps",
        Decl::parameter(
            VarType::Integer,
            Start::Integer(p.substeps),
            format!(
                "integrator steps per chunk: fmi2DoStep(t, h) holds tau and integrates h in ⌈h / T_p⌉ equal chunks (T_p = {} s, the DefaultExperiment stepSize), each in substeps steps (0: auto, the fewest that resolve the plant's fastest explicitly integrated mode at q0; joint damping and friction are implicit)",
                p.step_size
            ),
            Binding::Substeps,
        )
        .bounds(Some(0.0), None),
    );
    b.push(
        "limit_margin",
        Decl::parameter(
            VarType::Real,
            Start::Real(p.limit_margin),
            "fmi2DoStep answers fmi2Discard (state kept at the last good chunk, Terminated) when a joint with finite position limits goes beyond them by more than this fraction of its range (0.1: 10 %)",
            Binding::LimitMargin,
        )
        .bounds(Some(0.0), None),
    );
    b.push(
        "velocity_factor",
        Decl::parameter(
            VarType::Real,
            Start::Real(p.velocity_factor),
            "fmi2DoStep answers fmi2Discard when a joint with a finite velocity limit moves faster than this many times it (> 0)",
            Binding::VelocityFactor,
        )
        .bounds(Some(0.0), None),
    );
    let experiment = DefaultExperiment {
        start_time: 0.0,
        stop_time: DefaultRun::QUINTIC_MOTION + DefaultRun::QUINTIC_HOLD,
        step_size: p.step_size,
    };
    Ok(VariableTable::new(FmuKind::Plant, model, settings, b, experiment))
}
