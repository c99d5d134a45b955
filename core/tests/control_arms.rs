//! Issue 6: with the defaults, every law brings every bundled arm (the Panda and the UR5 of core/robots,
//! and the third-party arms of tests/data/urdf: KUKA iiwa, Kinova Jaco j2s6s200, UR10) to the goal of
//! the default run of `rmc sim` within 1e-2 rad (task-space laws: the tip within 1e-2 m), and the
//! evidence for the two causes that kept them from it: uncompensated model friction (the iiwa) and
//! constant PD gains on an arm whose apparent inertia collapses where axes align (the Jaco).

use rmc_core::control::{Controller, ControllerConfig, Input, KnownTrajectory, LawKind, Space};
use rmc_core::plant::{Plant, PlantConfig};
use rmc_core::simulation::{ClosedLoop, Summary};
use rmc_core::trajectory::DefaultRun;
use rmc_core::*;
use std::f64::consts::PI;

#[global_allocator]
static GLOBAL: rmc_test_support::Counting = rmc_test_support::Counting;
use rmc_test_support::allocations;

/// Control rate of the default run (Hz).
const RATE: f64 = 1000.0;
/// The requirement: rad for joint-space laws, m (tip position) for task-space laws.
const GOAL_TOLERANCE: f64 = 1e-2;

/// A bundled arm loaded with the options of tests/data/urdf/README.md (the Panda with its fingers locked
/// at 0, as core/robots/README.md).
fn arm(name: &str) -> Model {
    let opts = LoadOptions::default();
    match name {
        "panda" => Model::from_urdf_str(
            robots::PANDA_URDF,
            &opts.lock("panda_finger_joint1", 0.0).lock("panda_finger_joint2", 0.0),
        ),
        "ur5" => Model::from_urdf_str(robots::UR5_URDF, &opts),
        file => Model::from_urdf_file(
            &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data/urdf").join(format!("{file}.urdf")),
            &opts,
        ),
    }
    .unwrap_or_else(|e| panic!("{name}: {e}"))
}

const ARMS: [&str; 5] = ["panda", "ur5", "kuka_iiwa", "kinova_j2s6s200", "ur10"];

/// The Jaco's straight "candle" pose: every joint at the middle of its range (continuous joints at 0).
const CANDLE: [f64; 6] = [0.0, PI, PI, 0.0, PI, 0.0];

/// `rmc sim --urdf FILE --controller LAW` with `[common]` settings `common` and law parameters `params`:
/// the default quintic (`q_start → q_goal` in 2 s, hold 1 s), known in advance as the CLI gives it,
/// `PlantConfig::default()`, no delay, 3000 ticks at 1 kHz.
fn default_run(model: &Model, law: LawKind, common: &[(&str, &[f64])], params: &[(&str, &[f64])]) -> Summary {
    let n = model.nv();
    let run = DefaultRun::from_model(model).unwrap();
    let trajectory = run.quintic();
    let ticks = (trajectory.duration() * RATE).round() as u64;
    let mut known = KnownTrajectory::default();
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for k in 0..=ticks {
        trajectory.sample_into(k as f64 / RATE, &mut q, &mut qd, &mut qdd);
        known.q.push(q.clone());
        known.qd.push(qd.clone());
        known.qdd.push(qdd.clone());
    }
    let mut config = ControllerConfig::new(law, n, RATE);
    config.trajectory = Some(known);
    for (key, value) in common {
        config.common.set(key, value).unwrap();
    }
    for (key, value) in params {
        config.params.set(key, value).unwrap();
    }
    let controller = Controller::configure(model, &config).unwrap();
    let plant = Plant::new(model, PlantConfig::default(), &run.q_start).unwrap();
    let sampler = |t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]| trajectory.sample_into(t, q, qd, qdd);
    let mut cl = ClosedLoop::new(plant, controller, &sampler, 0).unwrap();
    cl.run(ticks, |_| {}).unwrap_or_else(|e| panic!("{} {}: {e}", model.name(), law.name()))
}

fn resolved(c: &Controller, key: &str) -> Vec<f64> {
    c.params().resolved().find(|(s, _)| s.key == key).and_then(|(_, v)| v).unwrap().to_vec()
}

/// The requirement of issue 6, for every bundled arm and every law, with the defaults only.
/// `Summary::final_error` is the joint error norm (rad) for joint-space laws and the tip position error
/// (m) for task-space laws; both within 1e-2.
#[test]
fn every_law_brings_every_bundled_arm_to_the_goal() {
    let mut failures = Vec::new();
    for name in ARMS {
        let model = arm(name);
        let mut line = format!("{name:>16}:");
        for &law in LawKind::ALL {
            let s = default_run(&model, law, &[], &[]);
            line += &format!(" {}={:.1e}", law.name(), s.final_error);
            if s.final_error.is_nan() || s.final_error >= GOAL_TOLERANCE {
                failures.push(format!("{name} {}: {s:?}", law.name()));
            }
        }
        eprintln!("{line}");
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// The iiwa's URDF gives every joint a viscous damping of 0.5 N·m·s/rad (in the model and the plant);
/// its joint 7 moves about 1e-3 kg·m², so the uncompensated friction is a time constant of 2 ms there:
/// without the friction feedforward computed torque misses the goal (measured 5.4e-2 rad), with it (the
/// default for every law but adaptive and the cascade) it reaches it. The default is reported on.
#[test]
fn the_iiwa_needs_the_friction_feedforward() {
    let model = arm("kuka_iiwa");
    assert!(model.joints().iter().all(|j| j.friction().viscous == 0.5));
    let off = default_run(&model, LawKind::ComputedTorque, &[("friction_compensation", &[0.0])], &[]);
    let on = default_run(&model, LawKind::ComputedTorque, &[], &[]);
    eprintln!(
        "iiwa computed torque: final error {:.2e} rad without the friction feedforward, {:.2e} with",
        off.final_error, on.final_error
    );
    assert!(off.final_error > GOAL_TOLERANCE, "{off:?}");
    assert!(on.final_error < GOAL_TOLERANCE, "{on:?}");
    for &law in LawKind::ALL {
        let c = Controller::configure(&model, &ControllerConfig::new(law, model.nv(), RATE)).unwrap();
        let on = c.common().friction.is_some();
        let expected = !matches!(law, LawKind::Adaptive | LawKind::PidCascade);
        assert_eq!(on, expected, "{}", law.name());
    }
}

/// The Jaco in its candle pose: joints 1, 4 and 6 share one vertical axis, and the mode `q_1 − q_4` moves
/// only links 2–3 about their own axis (`m_1 = 1/(M⁻¹)_11` below 1e-3 kg·m², against `M̄_11` = 0.47 kg·m²
/// averaged over the sampled configurations). Three facts, each measured:
/// - unscheduled, the coupling check of the defaults holds the slow joint 1 below 1 rad/s (0.5), and PD +
///   gravity misses the default goal (6.7e-2 rad);
/// - unscheduled constant gains at the bandwidth the default run needs on joints 1 and 4 (5 rad/s; the
///   others at their unscheduled defaults) are unstable in the candle pose: holding it from a 0.01 rad
///   offset per joint, the error grows past ten times the offset (0.73 rad measured);
/// - scheduled (the default) every joint keeps `ω ≥ 10 rad/s` (joint 1: 12.6), and every PD-type law
///   holds the candle: the error never exceeds the initial one (1e-9 relative) and ends below half of it
///   after 2 s.
#[test]
fn the_jaco_needs_scheduled_gains_in_its_candle_pose() {
    let model = arm("kinova_j2s6s200");
    let n = model.nv();
    let unscheduled = [("gain_scheduling", &[0.0][..])];
    let mut plain_config = ControllerConfig::new(LawKind::PdGravity, n, RATE);
    plain_config.common.set("gain_scheduling", &[0.0]).unwrap();
    let plain = Controller::configure(&model, &plain_config).unwrap();
    let omega = resolved(&plain, "omega_n");
    eprintln!("Jaco unscheduled default ω: {omega:.2?}");
    assert!(omega[0] < 1.0, "{omega:?}");
    let missed = default_run(&model, LawKind::PdGravity, &unscheduled, &[]);
    assert!(missed.final_error > GOAL_TOLERANCE, "{missed:?}");

    let scheduled = Controller::configure(&model, &ControllerConfig::new(LawKind::PdGravity, n, RATE)).unwrap();
    let omega_s = resolved(&scheduled, "omega_n");
    eprintln!("Jaco scheduled default ω: {omega_s:.2?}");
    assert!(omega_s.iter().all(|w| *w >= 10.0), "{omega_s:?}");

    // holding the candle from an offset of 0.01 rad on every joint
    let start: Vec<f64> = CANDLE.iter().map(|q| q + 0.01).collect();
    let hold = |q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]| {
        q.copy_from_slice(&CANDLE);
        qd.fill(0.0);
        qdd.fill(0.0);
    };
    let sampler = |_t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]| hold(q, qd, qdd);
    let hold_run = |config: &ControllerConfig| -> Summary {
        let plant = Plant::new(&model, PlantConfig::default(), &start).unwrap();
        let controller = Controller::configure(&model, config).unwrap();
        let mut cl = ClosedLoop::new(plant, controller, &sampler, 0).unwrap();
        cl.run(2000, |_| {}).unwrap()
    };
    let offset = 0.01 * (n as f64).sqrt();
    let mut fast = omega.clone();
    fast[0] = 5.0;
    fast[3] = 5.0;
    let mut constant = ControllerConfig::new(LawKind::PdGravity, n, RATE);
    constant.common.set("gain_scheduling", &[0.0]).unwrap();
    constant.params.set("omega_n", &fast).unwrap();
    let unstable = hold_run(&constant);
    eprintln!("Jaco candle, constant ω = 5 on joints 1 and 4: max error {:.2e} rad", unstable.max_error);
    assert!(unstable.max_error > 10.0 * offset, "{unstable:?}");
    for law in [
        LawKind::PdGravity,
        LawKind::Pid,
        LawKind::PidCascade,
        LawKind::PartialComputedTorque,
        LawKind::FeedforwardComputedTorque,
    ] {
        let s = hold_run(&ControllerConfig::new(law, n, RATE));
        eprintln!(
            "Jaco candle, {} (defaults): max error {:.2e}, final {:.2e} rad",
            law.name(),
            s.max_error,
            s.final_error
        );
        assert!(s.max_error <= offset * (1.0 + 1e-9), "{}: {s:?}", law.name());
        assert!(s.final_error < 0.5 * offset, "{}: {s:?}", law.name());
    }
}

/// With the schedule on (the default for the PD-type laws), `output` and `commit` of every law stay
/// allocation-free on the Jaco, whose configurations make the schedule act.
#[test]
fn scheduled_output_and_commit_do_not_allocate() {
    let model = arm("kinova_j2s6s200");
    let n = model.nv();
    let q: Vec<f64> = CANDLE.iter().map(|q| q + 0.02).collect();
    let qd = vec![0.1; n];
    let q_ref = CANDLE.to_vec();
    let zero = vec![0.0; n];
    for &law in LawKind::ALL {
        let mut c = Controller::configure(&model, &ControllerConfig::new(law, n, RATE)).unwrap();
        let input = Input { q: &q, qd: &qd, q_ref: &q_ref, qd_ref: &zero, qdd_ref: &zero, task: None };
        c.activate(&input).unwrap();
        c.output(&input).unwrap();
        if c.common().gain_scheduling {
            // near the candle the schedule lowers some joint's gains
            let s = c.common().schedule().unwrap();
            assert!(s.iter().any(|s| *s < 1.0), "{}: {s:?}", law.name());
        }
        assert_eq!(
            c.common().gain_scheduling,
            law.space() == Space::Joint
                && !matches!(law, LawKind::ComputedTorque | LawKind::SlidingMode | LawKind::Adaptive),
            "{}",
            law.name()
        );
        let count = allocations(|| {
            c.output(&input).unwrap();
            c.commit(&input).unwrap();
            c.step(&input).unwrap();
        });
        assert_eq!(count, 0, "{}", law.name());
    }
}
