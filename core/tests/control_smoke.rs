//! Every law brings the bundled arms to the goal of a quintic point-to-point move (the default run).
use rmc_core::control::{Controller, ControllerConfig, LawKind};
use rmc_core::plant::{Plant, PlantConfig};
use rmc_core::simulation::ClosedLoop;
use rmc_core::*;

mod common;
use common::{default_move, panda, payload, quintic, ur5, wrong_model};

fn run(model: &Model, law: LawKind) -> rmc_core::simulation::Summary {
    let n = model.nv();
    let (q0, q1) = default_move(model);
    let reference = quintic(q0.clone(), q1, 2.0);
    let plant = Plant::new(model, PlantConfig::default(), &q0).unwrap();
    let ctrl = Controller::configure(model, &ControllerConfig::new(law, n, 1000.0)).unwrap();
    let mut cl = ClosedLoop::new(plant, ctrl, &reference, 0).unwrap();
    let s = cl.run(3000, |_| {}).unwrap();
    eprintln!("{:?} {law:?}: {s:?}", model.name());
    s
}

#[test]
fn default_run_reaches_goal() {
    let (panda, ur5) = (panda(), ur5());
    for model in [&panda, &ur5] {
        for &law in LawKind::ALL {
            let s = run(model, law);
            assert!(s.final_error < 1e-2, "{law:?} on {}: {s:?}", model.name());
        }
    }
}

/// The default move of `run` with explicit parameters and, optionally, the trajectory known in advance.
fn run_with(model: &Model, law: LawKind, set: &[(&str, f64)], known: bool) -> rmc_core::simulation::Summary {
    let n = model.nv();
    let (q0, q1) = default_move(model);
    let reference = quintic(q0.clone(), q1, 2.0);
    let mut cfg = ControllerConfig::new(law, n, 1000.0);
    for (k, v) in set {
        cfg.params.set(k, &[*v]).unwrap();
    }
    if known {
        let mut t = rmc_core::control::KnownTrajectory::default();
        for k in 0..=3000 {
            let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
            reference(k as f64 * 1e-3, &mut q, &mut qd, &mut qdd);
            t.q.push(q);
            t.qd.push(qd);
            t.qdd.push(qdd);
        }
        cfg.trajectory = Some(t);
    }
    let plant = Plant::new(model, PlantConfig::default(), &q0).unwrap();
    let ctrl = Controller::configure(model, &cfg).unwrap();
    let mut cl = ClosedLoop::new(plant, ctrl, &reference, 0).unwrap();
    let s = cl.run(3000, |_| {}).unwrap();
    eprintln!("{:?} {law:?} {set:?} known {known}: {s:?}", model.name());
    s
}

#[test]
fn variants_of_the_pid_laws_reach_goal() {
    // Non-default settings of pid, pid-cascade and feedforward computed torque that reach the same goal
    // within the same 1e-2 rad. Left out, measured on this move: on the Panda (k_r = 1, joints 1 and 3
    // held to ω ≈ 2.6–2.9 rad/s by the sampled bound) the model-free pid (0.15 rad), the purely
    // decentralized cascade (0.04–0.14 rad), and the p-p-pi (9.6e-3 rad, too close to call) and pi-pi-pi
    // (3.9e-2 rad) cascades.
    let (panda, ur5) = (panda(), ur5());
    struct Case<'m> {
        model: &'m Model,
        law: LawKind,
        set: Vec<(&'static str, f64)>,
        known: bool,
    }
    let mut cases = vec![];
    for model in [&panda, &ur5] {
        cases.push(Case { model, law: LawKind::PidCascade, set: vec![("structure", 0.0)], known: false });
        cases.push(Case { model, law: LawKind::PidCascade, set: vec![("outer_divider", 2.0)], known: false });
        cases.push(Case { model, law: LawKind::FeedforwardComputedTorque, set: vec![], known: true });
    }
    for structure in 0..4 {
        for gravity in [0.0, 1.0] {
            cases.push(Case {
                model: &ur5,
                law: LawKind::PidCascade,
                set: vec![("structure", structure as f64), ("gravity", gravity)],
                known: false,
            });
        }
    }
    cases.push(Case { model: &ur5, law: LawKind::Pid, set: vec![("gravity", 0.0)], known: false });
    for Case { model, law, set, known } in cases {
        let s = run_with(model, law, &set, known);
        assert!(s.final_error < 1e-2, "{law:?} {set:?} on {}: {s:?}", model.name());
    }
}

/// The task-space laws with the orientation task too (`orientation = true`, 6 task rows) reach the goal of
/// the same default quintic: the tip within 1e-2 m (`final_error` is the tip position error for task-space
/// laws).
#[test]
fn task_laws_with_orientation_reach_goal() {
    let (panda, ur5) = (panda(), ur5());
    for model in [&panda, &ur5] {
        for law in [LawKind::TaskSpacePd, LawKind::TaskSpaceId] {
            let n = model.nv();
            let (q0, q1) = default_move(model);
            let reference = quintic(q0.clone(), q1, 2.0);
            let plant = Plant::new(model, PlantConfig::default(), &q0).unwrap();
            let mut cfg = ControllerConfig::new(law, n, 1000.0);
            cfg.params.set("orientation", &[1.0]).unwrap();
            let ctrl = Controller::configure(model, &cfg).unwrap();
            let mut cl = ClosedLoop::new(plant, ctrl, &reference, 0).unwrap();
            let s = cl.run(3000, |_| {}).unwrap();
            eprintln!("{:?} {law:?} (orientation): {s:?}", model.name());
            assert!(s.final_error < 1e-2, "{law:?} (orientation) on {}: {s:?}", model.name());
        }
    }
}

/// The robust and adaptive laws reach the goal of the default quintic with the controller's model 20 %
/// wrong (every body's inertial parameters scaled by 1.2) and an unknown 1.5 kg payload at the tip frame.
#[test]
fn robust_laws_reach_goal_with_model_error_and_payload() {
    let (panda, ur5) = (panda(), ur5());
    for model in [&panda, &ur5] {
        let n = model.nv();
        // 1.0 + 0.2 == 1.2 exactly in f64: the same scaling as before.
        let ctrl_model = wrong_model(model, 0.2);
        let payload = payload(model);
        let (q0, q1) = default_move(model);
        let reference = quintic(q0.clone(), q1, 2.0);
        for law in [LawKind::SlidingMode, LawKind::Adaptive] {
            let plant = Plant::new(model, PlantConfig { payload: Some(payload), ..Default::default() }, &q0).unwrap();
            let ctrl = Controller::configure(&ctrl_model, &ControllerConfig::new(law, n, 1000.0)).unwrap();
            let mut cl = ClosedLoop::new(plant, ctrl, &reference, 0).unwrap();
            let s = cl.run(3000, |_| {}).unwrap();
            eprintln!("{:?} {law:?} with model error and payload: {s:?}", model.name());
            assert!(s.final_error < 1e-2, "{law:?} on {}: {s:?}", model.name());
        }
    }
}
