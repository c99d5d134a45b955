//! Every law brings the bundled arms to the goal of a quintic point-to-point move (the default run).
use rmc_core::control::{Controller, ControllerConfig, LawKind};
use rmc_core::plant::{Plant, PlantConfig};
use rmc_core::simulation::ClosedLoop;
use rmc_core::*;

fn quintic(
    q0: Vec<f64>,
    q1: Vec<f64>,
    tf: f64,
) -> impl Fn(f64, &mut [f64], &mut [f64], &mut [f64]) {
    move |t, q, qd, qdd| {
        let s = (t / tf).clamp(0.0, 1.0);
        let (p, v, a) = (
            10.0 * s.powi(3) - 15.0 * s.powi(4) + 6.0 * s.powi(5),
            (30.0 * s.powi(2) - 60.0 * s.powi(3) + 30.0 * s.powi(4)) / tf,
            (60.0 * s - 180.0 * s.powi(2) + 120.0 * s.powi(3)) / (tf * tf),
        );
        for i in 0..q.len() {
            let d = q1[i] - q0[i];
            q[i] = q0[i] + d * p;
            qd[i] = d * v;
            qdd[i] = d * a;
        }
    }
}

fn run(model: &Model, law: LawKind) -> rmc_core::simulation::Summary {
    let n = model.nv();
    let band = |i: usize| {
        let l = &model.joints[i].limits;
        let (lo, hi) = if l.lower.is_finite() {
            (l.lower, l.upper)
        } else {
            (-std::f64::consts::PI, std::f64::consts::PI)
        };
        let r = hi - lo;
        (lo + 0.05 * r, hi - 0.05 * r)
    };
    let q0: Vec<f64> = (0..n).map(|i| 0.0f64.clamp(band(i).0, band(i).1)).collect();
    let q1: Vec<f64> = (0..n)
        .map(|i| (q0[i] + 0.5).clamp(band(i).0, band(i).1))
        .collect();
    let reference = quintic(q0.clone(), q1, 2.0);
    let plant = Plant::new(model, PlantConfig::default(), &q0).unwrap();
    let ctrl = Controller::configure(model, &ControllerConfig::new(law, n, 1000.0)).unwrap();
    let mut cl = ClosedLoop::new(plant, ctrl, &reference, 0).unwrap();
    let s = cl.run(3000, |_| {}).unwrap();
    eprintln!("{:?} {law:?}: {s:?}", model.name);
    s
}

#[test]
fn default_run_reaches_goal() {
    let panda = Model::from_urdf_str(
        robots::PANDA_URDF,
        &LoadOptions::default()
            .lock("panda_finger_joint1", 0.0)
            .lock("panda_finger_joint2", 0.0),
    )
    .unwrap();
    let ur5 = Model::from_urdf_str(robots::UR5_URDF, &LoadOptions::default()).unwrap();
    for model in [&panda, &ur5] {
        for &law in LawKind::ALL {
            let s = run(model, law);
            assert!(s.final_error < 1e-2, "{law:?} on {}: {s:?}", model.name);
        }
    }
}

/// The robust and adaptive laws reach the goal of the default quintic with the controller's model 20 %
/// wrong (every body's inertial parameters scaled by 1.2) and an unknown 1.5 kg payload at the tip frame.
#[test]
fn robust_laws_reach_goal_with_model_error_and_payload() {
    let panda = Model::from_urdf_str(
        robots::PANDA_URDF,
        &LoadOptions::default()
            .lock("panda_finger_joint1", 0.0)
            .lock("panda_finger_joint2", 0.0),
    )
    .unwrap();
    let ur5 = Model::from_urdf_str(robots::UR5_URDF, &LoadOptions::default()).unwrap();
    for model in [&panda, &ur5] {
        let n = model.nv();
        let pi = dynamic_params(model, FrictionColumns::ViscousCoulomb) * 1.2;
        let ctrl_model = model_with_params(model, pi.as_slice()).unwrap();
        let tip = &model.frames[model.tip_frame()];
        assert_eq!(tip.parent, Some(n - 1));
        let payload = Inertia::from_com(1.5, tip.placement.translation, nalgebra::Matrix3::zeros());
        let band = |i: usize| {
            let l = &model.joints[i].limits;
            let (lo, hi) = if l.lower.is_finite() {
                (l.lower, l.upper)
            } else {
                (-std::f64::consts::PI, std::f64::consts::PI)
            };
            let r = hi - lo;
            (lo + 0.05 * r, hi - 0.05 * r)
        };
        let q0: Vec<f64> = (0..n).map(|i| 0.0f64.clamp(band(i).0, band(i).1)).collect();
        let q1: Vec<f64> = (0..n)
            .map(|i| (q0[i] + 0.5).clamp(band(i).0, band(i).1))
            .collect();
        let reference = quintic(q0.clone(), q1, 2.0);
        for law in [LawKind::SlidingMode, LawKind::Adaptive] {
            let plant = Plant::new(
                model,
                PlantConfig {
                    payload: Some(payload),
                    ..Default::default()
                },
                &q0,
            )
            .unwrap();
            let ctrl =
                Controller::configure(&ctrl_model, &ControllerConfig::new(law, n, 1000.0)).unwrap();
            let mut cl = ClosedLoop::new(plant, ctrl, &reference, 0).unwrap();
            let s = cl.run(3000, |_| {}).unwrap();
            eprintln!(
                "{:?} {law:?} with model error and payload: {s:?}",
                model.name
            );
            assert!(s.final_error < 1e-2, "{law:?} on {}: {s:?}", model.name);
        }
    }
}
