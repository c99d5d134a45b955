//! Time, ticks and feedthrough of the controller FMU, and the plant FMU's integration, discard and
//! status, through the exported C functions.

mod common;

use common::{Arm, Fmu, Resources};
use rmc_core::plant::{Plant, PlantConfig};
use rmc_core::trajectory::DefaultRun;
use rmc_fmu::ffi::types::Fmi2Status;
use rmc_fmu::settings::{FmuKind, TrajectorySource};

fn bits(a: &[f64]) -> Vec<u64> {
    a.iter().map(|x| x.to_bits()).collect()
}

/// A controller FMU on the planar arm with the built-in quintic and its measured q set off the
/// reference, so that tau depends on the inputs.
fn controller(law: &str) -> (Resources, Fmu) {
    let res = Resources::new(FmuKind::Controller, Arm::Planar2, |s| {
        s.controller.law = law.into();
        s.controller.trajectory = TrajectorySource::Quintic;
    });
    let f = Fmu::new(&res, "c");
    (res, f)
}

#[test]
fn tau_is_direct_feedthrough_and_reading_it_changes_nothing() {
    let (res, f) = controller("pid");
    f.init(0.0, None);
    let (q, tau) = (res.vrs("q", 2), res.vrs("tau", 2));
    let t0 = f.reals(&tau);
    assert_eq!(f.set_reals(&q, &[0.3, -0.2]), Fmi2Status::Ok);
    let t1 = f.reals(&tau);
    assert_ne!(bits(&t0), bits(&t1), "tau follows q at once");
    // read many times, then back to the first inputs: the first torque again, bit for bit
    for _ in 0..5 {
        assert_eq!(bits(&f.reals(&tau)), bits(&t1));
    }
    let q0 = DefaultRun::from_model(&res.settings.load_model(&res.dir).unwrap()).unwrap().q_start;
    assert_eq!(f.set_reals(&q, &q0), Fmi2Status::Ok);
    assert_eq!(bits(&f.reals(&tau)), bits(&t0));
    // and the step commits what the last read showed: a twin that never read tau gives the same next tau
    let (_, twin) = controller("pid");
    twin.init(0.0, None);
    assert_eq!(f.step(0.0, 1e-3), Fmi2Status::Ok);
    assert_eq!(twin.step(0.0, 1e-3), Fmi2Status::Ok);
    assert_eq!(bits(&f.reals(&tau)), bits(&twin.reals(&tau)));
}

/// Steps that are not a multiple of `T_c`: the ticks fall on the grid `t0 + k T_c`, so with constant
/// inputs any sequence of steps reaching the same grid point gives the same torque there (bits).
#[test]
fn any_step_size_runs_the_grid_ticks_inside_it() {
    let (res, reference) = controller("pid");
    let tau = res.vrs("tau", 2);
    let q = res.vrs("q", 2);
    let inputs = [0.1, 0.2];
    reference.init(0.25, None);
    assert_eq!(reference.set_reals(&q, &inputs), Fmi2Status::Ok);
    let mut t = 0.25;
    for _ in 0..20 {
        assert_eq!(reference.step(t, 1e-3), Fmi2Status::Ok);
        t += 1e-3;
    }
    let want = reference.reals(&tau);
    for h in [2.5e-4f64, 7e-4, 2.5e-3, 4e-3, 2e-2] {
        let (_, f) = controller("pid");
        f.init(0.25, None);
        assert_eq!(f.set_reals(&q, &inputs), Fmi2Status::Ok);
        let mut t = 0.25;
        let end = 0.25 + 0.02;
        while t < end - 1e-12 {
            let step = h.min(end - t);
            assert_eq!(f.step(t, step), Fmi2Status::Ok, "h = {h}: {:?}", f.log.all());
            t += step;
        }
        assert_eq!(bits(&f.reals(&tau)), bits(&want), "h = {h}");
    }
}

/// Between grid points the command is the one the last tick computed (a drive holds it): it does not
/// follow the inputs until the next grid point.
#[test]
fn off_the_grid_the_last_command_is_held() {
    let (res, f) = controller("computed-torque");
    let (q, tau) = (res.vrs("q", 2), res.vrs("tau", 2));
    f.init(0.0, None);
    let at_zero = f.reals(&tau);
    assert_eq!(f.step(0.0, 2.5e-3), Fmi2Status::Ok);
    let held = f.reals(&tau);
    assert_eq!(f.set_reals(&q, &[0.4, 0.4]), Fmi2Status::Ok);
    assert_eq!(bits(&f.reals(&tau)), bits(&held), "held between grid points");
    assert_ne!(bits(&held), bits(&at_zero), "ticks 1 and 2 ran with the quintic moving on");
    // the next step ends on the grid (t = 5 ms): the tick due there follows the inputs again
    assert_eq!(f.step(2.5e-3, 2.5e-3), Fmi2Status::Ok);
    let on_grid = f.reals(&tau);
    assert_eq!(f.set_reals(&q, &[0.0, 0.0]), Fmi2Status::Ok);
    assert_ne!(bits(&f.reals(&tau)), bits(&on_grid));
}

fn plant(edit: impl FnOnce(&mut rmc_fmu::settings::Settings)) -> (Resources, Fmu) {
    let res = Resources::new(FmuKind::Plant, Arm::Planar2, edit);
    let f = Fmu::new(&res, "plant");
    (res, f)
}

/// One step of `h = T_p` is core's `Plant::step(tau, h)`; a longer step is `⌈h/T_p⌉` chunks of it.
#[test]
fn plant_steps_are_core_plant_steps() {
    let (res, f) = plant(|s| s.plant.substeps = 2);
    let model = res.settings.load_model(&res.dir).unwrap();
    let q0 = DefaultRun::from_model(&model).unwrap().q_start;
    let cfg = PlantConfig { substeps: 2, ..PlantConfig::default() };
    let mut core = Plant::new(&model, cfg, &q0).unwrap();
    f.init(0.0, None);
    let (tau, q, qd) = (res.vrs("tau", 2), res.vrs("q", 2), res.vrs("qd", 2));
    assert_eq!(bits(&f.reals(&q)), bits(&q0), "q at t0 is q0");
    let torque = [3.0, -1.5];
    assert_eq!(f.set_reals(&tau, &torque), Fmi2Status::Ok);
    let mut t = 0.0;
    for _ in 0..50 {
        assert_eq!(f.step(t, 1e-3), Fmi2Status::Ok);
        core.step(&torque, 1e-3).unwrap();
        t += 1e-3;
        assert_eq!(bits(&f.reals(&q)), bits(&core.state().q));
        assert_eq!(bits(&f.reals(&qd)), bits(&core.state().qd));
    }
    // 2.5 ms: three chunks of 2.5/3 ms
    assert_eq!(f.step(t, 2.5e-3), Fmi2Status::Ok);
    for _ in 0..3 {
        core.step(&torque, 2.5e-3 / 3.0).unwrap();
    }
    assert_eq!(bits(&f.reals(&q)), bits(&core.state().q));
    // the outputs do not change when read, nor the tip (the forward kinematics of the true state)
    let x = f.reals(&res.vrs("x_tip", 3));
    assert_eq!(bits(&f.reals(&res.vrs("x_tip", 3))), bits(&x));
    assert!(x.iter().all(|v| v.is_finite()));
}

/// A torque far beyond what the arm can hold drives it out of its limits: fmi2Discard, the state kept
/// at the end of the last good chunk, fmi2LastSuccessfulTime there and fmi2Terminated true.
#[test]
fn plant_leaving_its_limits_is_discarded_with_real_status() {
    let (res, f) = plant(|_| {});
    let n = res.table.n();
    f.init(0.0, None);
    let tau = res.vrs("tau", n);
    assert_eq!(f.set_reals(&tau, &vec![1e4; n]), Fmi2Status::Ok);
    let (q, qd) = (res.vrs("q", n), res.vrs("qd", n));
    let h = 0.5; // 500 chunks of 1 ms
    let status = f.step(0.0, h);
    assert_eq!(status, Fmi2Status::Discard, "{:?}", f.log.all());
    assert!(f.log.has(Fmi2Status::Discard, "left its limits"), "{:?}", f.log.all());
    let t_last = f.last_successful_time();
    assert!(t_last > 0.0 && t_last < h, "{t_last}");
    assert!((t_last / 1e-3 - (t_last / 1e-3).round()).abs() < 1e-9, "at a chunk boundary: {t_last}");
    assert!(f.terminated());
    let (qv, qdv) = (f.reals(&q), f.reals(&qd));
    assert!(qv.iter().chain(&qdv).all(|v| v.is_finite()), "the state kept is the last good one");
    // StepFailed: no more steps; reset starts again
    assert_eq!(f.step(t_last, 1e-3), Fmi2Status::Error);
    assert_eq!(f.reset(), Fmi2Status::Ok);
    f.init(0.0, None);
    assert!(!f.terminated());
    assert_eq!(f.step(0.0, 1e-3), Fmi2Status::Ok);
    assert_eq!(f.last_successful_time(), 1e-3);
}

/// The discard thresholds are the fixed parameters `limit_margin` and `velocity_factor` (defaults 10 % of
/// the range and 10× the velocity limit); the message logged at logStatusDiscard names the joint, its
/// value and the threshold.
#[test]
fn discard_thresholds_are_parameters_and_the_message_names_the_joint() {
    let (res, f) = plant(|_| {});
    let n = res.table.n();
    let (margin, factor) = (res.vr("limit_margin"), res.vr("velocity_factor"));
    let start = |name: &str| res.table.by_name(name).and_then(|v| v.start.clone());
    assert_eq!(start("limit_margin"), Some(rmc_fmu::variables::Start::Real(0.1)), "the documented default");
    assert_eq!(start("velocity_factor"), Some(rmc_fmu::variables::Start::Real(10.0)), "the documented default");
    let tau = res.vrs("tau", n);
    let run = |edit: &dyn Fn(&Fmu)| -> (Fmi2Status, f64, String) {
        assert_eq!(f.reset(), Fmi2Status::Ok);
        f.log.clear();
        edit(&f);
        f.init(0.0, None);
        assert_eq!(f.set_reals(&tau, &vec![50.0; n]), Fmi2Status::Ok);
        let status = f.step(0.0, 0.5);
        let msg = f.log.all().iter().filter(|m| m.status == Fmi2Status::Discard).map(|m| m.message.clone()).collect();
        (status, f.last_successful_time(), msg)
    };
    // defaults: a constant 50 N.m drives the planar arm out within 0.5 s
    let (status, t_default, msg) = run(&|_| {});
    assert_eq!(status, Fmi2Status::Discard, "{msg}");
    assert!(msg.contains("joint ") && (msg.contains("at q = ") || msg.contains("at q̇ = ")), "{msg}");
    assert!(msg.contains("limit_margin = 0.1") || msg.contains("velocity_factor = 10"), "{msg}");
    // a tiny velocity factor discards in the first chunk, naming it and the velocity
    let (status, t_tight, msg) = run(&|f| assert_eq!(f.set_reals(&[factor], &[1e-6]), Fmi2Status::Ok));
    assert_eq!((status, t_tight), (Fmi2Status::Discard, 0.0), "{msg}");
    assert!(msg.contains("velocity_factor = 0.000001") && msg.contains("at q̇ = "), "{msg}");
    // looser thresholds let the same run go on longer (a chunk boundary later, or to the end)
    let loose = |f: &Fmu| assert_eq!(f.set_reals(&[margin, factor], &[10.0, 1e3]), Fmi2Status::Ok);
    let (_, t_loose, msg) = run(&loose);
    assert!(t_loose > t_default, "{t_loose} > {t_default}: {msg}");
    // fixed after initialization; out of range refused (velocity_factor must be > 0: at initialization)
    assert_eq!(f.set_reals(&[margin], &[0.2]), Fmi2Status::Error);
    assert_eq!(f.reset(), Fmi2Status::Ok);
    assert_eq!(f.set_reals(&[margin], &[-0.1]), Fmi2Status::Error, "below min = 0");
    assert_eq!(f.reset(), Fmi2Status::Ok, "after fmi2Error only reset (and restore, free)");
    assert_eq!(f.set_reals(&[factor], &[0.0]), Fmi2Status::Ok);
    assert_eq!(f.setup(0.0, None), Fmi2Status::Ok);
    assert_eq!(f.enter_init(), Fmi2Status::Ok);
    assert_eq!(f.exit_init(), Fmi2Status::Error);
    assert!(f.log.has(Fmi2Status::Error, "velocity_factor = 0 must be finite and > 0"), "{:?}", f.log.all());
}

#[test]
fn plant_parameters_apply_at_initialization() {
    let (res, f) = plant(|_| {});
    let n = res.table.n();
    let q0 = vec![0.1; n];
    assert_eq!(f.set_reals(&res.vrs("q0", n), &q0), Fmi2Status::Ok);
    assert_eq!(f.set_integer(res.vr("counts_per_rev"), 4096), Fmi2Status::Ok);
    assert_eq!(f.set_integer(res.vr("integrator"), 2), Fmi2Status::Ok);
    assert_eq!(f.set_integer(res.vr("substeps"), -1), Fmi2Status::Error, "substeps ≥ 0 (0: auto)");
    assert_eq!(f.reset(), Fmi2Status::Ok);
    assert_eq!(f.set_reals(&res.vrs("q0", n), &q0), Fmi2Status::Ok);
    assert_eq!(f.set_integer(res.vr("counts_per_rev"), 4096), Fmi2Status::Ok);
    f.init(0.0, None);
    let c = 4096.0 / (2.0 * std::f64::consts::PI);
    let q = f.reals(&res.vrs("q", n));
    for (m, t) in q.iter().zip(&q0) {
        assert_eq!(*m, (t * c).round() / c, "quantized to the encoder");
    }
    assert_eq!(f.set_reals(&res.vrs("q0", n), &q0), Fmi2Status::Error, "q0 is fixed after initialization");
}

/// `pi_hat[j]` is the adaptive law's estimate in the full layout: after one tick the body masses are
/// still within 1 % of the controller's model (20 % heavier than the arm), and other laws read 0.
#[test]
fn pi_hat_reads_the_adaptive_estimate_in_the_full_layout() {
    for (law, adaptive) in [("adaptive", true), ("pid", false)] {
        let res = Resources::new(FmuKind::Controller, Arm::Planar2, |s| {
            s.controller.law = law.into();
            s.controller.model_error = 0.2;
            s.controller.trajectory = TrajectorySource::Quintic;
        });
        let f = Fmu::new(&res, "a");
        f.init(0.0, None);
        assert_eq!(f.step(0.0, 1e-3), Fmi2Status::Ok);
        let model = res.settings.load_model(&res.dir).unwrap();
        let n = model.nv();
        let pi = f.reals(&res.vrs("pi_hat", 13 * n));
        for (b, body) in model.bodies().iter().enumerate() {
            let m = pi[10 * b];
            if adaptive {
                let want = 1.2 * body.mass;
                assert!((m - want).abs() <= 0.01 * want, "body {b}: {m} vs {want}");
            } else {
                assert_eq!(m, 0.0);
            }
        }
    }
}

/// With `use_x_ref` a task-space law follows the `x_ref` inputs (feedthrough); without it they are
/// ignored (the reference is the forward kinematics of the joint reference).
#[test]
fn task_space_laws_follow_x_ref_only_when_selected() {
    for use_x_ref in [false, true] {
        let res = Resources::new(FmuKind::Controller, Arm::Panda, |s| {
            s.controller.law = "task-space-id".into();
            s.controller.trajectory = TrajectorySource::External;
        });
        let f = Fmu::new(&res, "x");
        assert_eq!(f.set_boolean(res.vr("use_x_ref"), use_x_ref), Fmi2Status::Ok);
        f.init(0.0, None);
        let n = res.table.n();
        let tau = res.vrs("tau", n);
        let before = f.reals(&tau);
        let x = res.vrs("x_ref", 3);
        let moved: Vec<f64> = f.reals(&x).iter().map(|v| v + 0.01).collect();
        assert_eq!(f.set_reals(&x, &moved), Fmi2Status::Ok);
        let after = f.reals(&tau);
        assert_eq!(bits(&before) != bits(&after), use_x_ref, "use_x_ref = {use_x_ref}");
    }
}

/// Outputs can be read in Initialization Mode (an importer solving its initial values asks there):
/// `tau` then equals what it is after fmi2ExitInitializationMode, and a parameter set after that read
/// still takes effect.
#[test]
fn outputs_are_readable_in_initialization_mode() {
    let (res, f) = controller("computed-torque");
    let tau = res.vrs("tau", 2);
    assert_eq!(f.setup(0.0, None), Fmi2Status::Ok);
    assert_eq!(f.enter_init(), Fmi2Status::Ok);
    let in_init = f.reals(&tau);
    assert_eq!(f.exit_init(), Fmi2Status::Ok);
    assert_eq!(bits(&f.reals(&tau)), bits(&in_init));
    // read, then change the law: the law set last is the one configured
    let (res2, g) = controller("computed-torque");
    assert_eq!(g.setup(0.0, None), Fmi2Status::Ok);
    assert_eq!(g.enter_init(), Fmi2Status::Ok);
    let _ = g.reals(&tau);
    assert_eq!(g.set_integer(res2.vr("controller"), 1), Fmi2Status::Ok, "pd-gravity");
    assert_eq!(g.set_reals(&res2.vrs("q", 2), &[0.2, 0.1]), Fmi2Status::Ok);
    assert_eq!(g.exit_init(), Fmi2Status::Ok);
    let (_, pd) = controller("pd-gravity");
    pd.init(0.0, None);
    assert_eq!(pd.set_reals(&res2.vrs("q", 2), &[0.2, 0.1]), Fmi2Status::Ok);
    assert_eq!(bits(&g.reals(&tau)), bits(&pd.reals(&tau)));
    // the plant's tip in Initialization Mode is that of q0
    let (pres, p) = plant(|_| {});
    assert_eq!(p.setup(0.0, None), Fmi2Status::Ok);
    assert_eq!(p.enter_init(), Fmi2Status::Ok);
    let x0 = p.reals(&pres.vrs("x_tip", 3));
    assert_eq!(p.exit_init(), Fmi2Status::Ok);
    assert_eq!(bits(&p.reals(&pres.vrs("x_tip", 3))), bits(&x0));
}

/// A choice parameter set through fmi2SetInteger (`common.velocity_estimator` = differentiator) configures
/// the controller as the same choice in a gains file does (bits), and differs from the default.
#[test]
fn enumeration_gains_set_by_the_importer_equal_the_gains_file() {
    let run = |f: &Fmu, res: &Resources| -> Vec<u64> {
        f.init(0.0, None);
        let (q, tau) = (res.vrs("q", 2), res.vrs("tau", 2));
        let mut out = Vec::new();
        let mut t = 0.0;
        for k in 0..50 {
            let x = 0.01 * k as f64;
            assert_eq!(f.set_reals(&q, &[0.1 + x * x, -0.2 + x]), Fmi2Status::Ok);
            out.extend(bits(&f.reals(&tau)));
            assert_eq!(f.step(t, 1e-3), Fmi2Status::Ok);
            t += 1e-3;
        }
        out
    };
    let edit = |s: &mut rmc_fmu::settings::Settings| {
        s.controller.law = "pd-gravity".into();
        s.controller.trajectory = TrajectorySource::Quintic;
    };
    let plain = Resources::new(FmuKind::Controller, Arm::Planar2, edit);
    let set = Fmu::new(&plain, "set");
    let vr = plain.vr("common.velocity_estimator");
    assert_eq!(set.set_integer(vr, 2), Fmi2Status::Ok);
    let by_set = run(&set, &plain);
    assert_eq!(set.get_integer(vr), (Fmi2Status::Ok, 2));
    let filed = Resources::with_gains(
        FmuKind::Controller,
        Arm::Planar2,
        Some("[common]\nvelocity_estimator = \"differentiator\"\n"),
        edit,
    );
    let by_file = run(&Fmu::new(&filed, "file"), &filed);
    assert_eq!(by_set, by_file);
    let default = run(&Fmu::new(&plain, "default"), &plain);
    assert_ne!(by_set, default);
}
