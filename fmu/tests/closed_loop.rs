//! The controller FMU against the plant FMU, each through its exported C functions, equals `rmc sim`'s
//! closed loop ([`ClosedLoop`] with the controller of [`ControllerSetup::build`] and core's [`Plant`])
//! bit for bit when `h = T_c`: the project's rule that the FMU runs the same code as `rmc sim`.

mod common;

use common::{Arm, Fmu, Resources};
use rmc_core::control::setup::{tip_payload, ControllerSetup};
use rmc_core::control::{KnownTrajectory, LawKind};
use rmc_core::plant::{Plant, PlantConfig};
use rmc_core::simulation::ClosedLoop;
use rmc_core::trajectory::DefaultRun;
use rmc_fmu::ffi::types::Fmi2Status;
use rmc_fmu::settings::{FmuKind, TrajectorySource};

const MODEL_ERROR: f64 = 0.2;
const PAYLOAD: f64 = 1.5;

/// `rmc sim --controller law --model-error 0.2 --payload 1.5` on the default quintic: the torque of
/// every tick.
fn sim_torques(arm: Arm, law: LawKind, ticks: u64) -> Result<Vec<Vec<f64>>, rmc_core::Error> {
    let res = Resources::new(FmuKind::Plant, arm, |_| {});
    let model = res.settings.load_model(&res.dir).unwrap();
    let n = model.nv();
    let run = DefaultRun::from_model(&model).unwrap();
    let traj = run.quintic();
    let period = 1.0 / 1000.0;
    let mut known = KnownTrajectory::default();
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for k in 0..=ticks {
        traj.sample_into(k as f64 * period, &mut q, &mut qd, &mut qdd);
        known.q.push(q.clone());
        known.qd.push(qd.clone());
        known.qdd.push(qdd.clone());
    }
    let mut setup = ControllerSetup::new(law, 1000.0);
    setup.model_error = MODEL_ERROR;
    let controller = setup.build(&model, Some(known))?;
    let cfg = PlantConfig { payload: Some(tip_payload(&model, PAYLOAD)), ..PlantConfig::default() };
    let plant = Plant::new(&model, cfg, &run.q_start).unwrap();
    let reference = |t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]| traj.sample_into(t, q, qd, qdd);
    let mut cl = ClosedLoop::new(plant, controller, &reference, 0).unwrap();
    Ok((0..ticks).map(|_| cl.tick().unwrap().tau.clone()).collect())
}

/// The same loop through the two FMUs, as an importer runs it: get the plant's q, q̇ → set the
/// controller's inputs → get tau (`reads` times: it must not change anything) → set the plant's tau →
/// step both, with the importer's accumulated `t += h`. The reference is the built-in quintic, or the
/// same quintic fed through the `q_ref` inputs.
fn fmu_torques(arm: Arm, law: LawKind, ticks: u64, external: bool, reads: usize) -> Vec<Vec<f64>> {
    let cres = Resources::new(FmuKind::Controller, arm, |s| {
        s.controller.law = law.name().to_string();
        s.controller.model_error = MODEL_ERROR;
        s.controller.trajectory = if external { TrajectorySource::External } else { TrajectorySource::Quintic };
    });
    let pres = Resources::new(FmuKind::Plant, arm, |s| s.plant.payload = PAYLOAD);
    let n = cres.table.n();
    let (ctrl, plant) = (Fmu::new(&cres, "controller"), Fmu::new(&pres, "plant"));
    let h = 1e-3;
    ctrl.init(0.0, Some(ticks as f64 * h));
    plant.init(0.0, Some(ticks as f64 * h));
    let (pq, pqd, ptau) = (pres.vrs("q", n), pres.vrs("qd", n), pres.vrs("tau", n));
    let (cq, cqd, ctau) = (cres.vrs("q", n), cres.vrs("qd", n), cres.vrs("tau", n));
    let (cqr, cqdr, cqddr) = (cres.vrs("q_ref", n), cres.vrs("qd_ref", n), cres.vrs("qdd_ref", n));
    let model = cres.settings.load_model(&cres.dir).unwrap();
    let traj = DefaultRun::from_model(&model).unwrap().quintic();
    let (mut r, mut rd, mut rdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut t = 0.0;
    let mut out = Vec::new();
    for k in 0..ticks {
        assert_eq!(ctrl.set_reals(&cq, &plant.reals(&pq)), Fmi2Status::Ok);
        assert_eq!(ctrl.set_reals(&cqd, &plant.reals(&pqd)), Fmi2Status::Ok);
        if external {
            traj.sample_into(k as f64 * h, &mut r, &mut rd, &mut rdd);
            assert_eq!(ctrl.set_reals(&cqr, &r), Fmi2Status::Ok);
            assert_eq!(ctrl.set_reals(&cqdr, &rd), Fmi2Status::Ok);
            assert_eq!(ctrl.set_reals(&cqddr, &rdd), Fmi2Status::Ok);
        }
        let tau = ctrl.reals(&ctau);
        for _ in 1..reads {
            let again = ctrl.reals(&ctau);
            assert!(tau.iter().zip(&again).all(|(a, b)| a.to_bits() == b.to_bits()), "tau read twice differs");
        }
        assert_eq!(plant.set_reals(&ptau, &tau), Fmi2Status::Ok);
        assert_eq!(ctrl.step(t, h), Fmi2Status::Ok, "{:?}", ctrl.log.all());
        assert_eq!(plant.step(t, h), Fmi2Status::Ok, "{:?}", plant.log.all());
        t += h;
        out.push(tau);
    }
    out
}

fn assert_bits(a: &[Vec<f64>], b: &[Vec<f64>], what: &str) {
    assert_eq!(a.len(), b.len());
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        for (i, (u, v)) in x.iter().zip(y).enumerate() {
            assert_eq!(u.to_bits(), v.to_bits(), "{what}: tick {k} joint {}: {u} vs {v}", i + 1);
        }
    }
}

/// Every law on the 2-link arm, built-in reference: tolerance 0 (bits), the project's rule. A law that
/// `rmc sim` cannot configure for this arm (the task-space laws need 3 task coordinates) is refused by
/// `fmi2ExitInitializationMode` with `fmi2Error` and core's reason in the log when selected through the
/// `controller` parameter.
#[test]
fn every_law_equals_rmc_sim_bit_for_bit_on_the_planar_arm() {
    let mut compared = 0;
    for &law in LawKind::ALL {
        let ticks = 400;
        match sim_torques(Arm::Planar2, law, ticks) {
            Ok(sim) => {
                let fmu = fmu_torques(Arm::Planar2, law, ticks, false, 1);
                assert_bits(&sim, &fmu, law.name());
                compared += 1;
            }
            Err(e) => {
                // an FMU cannot be generated with it as the default: select it with fmi2SetInteger
                let res = Resources::new(FmuKind::Controller, Arm::Planar2, |_| {});
                let c = Fmu::new(&res, "c");
                let item = LawKind::ALL.iter().position(|k| *k == law).unwrap() as i32 + 1;
                assert_eq!(c.set_integer(res.vr("controller"), item), Fmi2Status::Ok);
                assert_eq!(c.setup(0.0, None), Fmi2Status::Ok);
                assert_eq!(c.enter_init(), Fmi2Status::Ok);
                assert_eq!(c.exit_init(), Fmi2Status::Error, "{}", law.name());
                assert!(c.log.has(Fmi2Status::Error, &e.to_string()), "{}: {:?}", law.name(), c.log.all());
            }
        }
    }
    assert!(compared >= 8, "only {compared} laws compared");
}

/// Reading `tau` three times per tick and feeding the reference through the inputs changes nothing.
#[test]
fn external_reference_and_repeated_reads_are_bit_identical() {
    for law in [LawKind::ComputedTorque, LawKind::FeedforwardComputedTorque, LawKind::SlidingMode, LawKind::Adaptive] {
        let ticks = 300;
        let sim = sim_torques(Arm::Planar2, law, ticks).unwrap();
        let fmu = fmu_torques(Arm::Planar2, law, ticks, true, 3);
        assert_bits(&sim, &fmu, law.name());
    }
}

/// The bundled Panda (the demo's arm) with every law, the task-space ones included.
#[test]
fn panda_equals_rmc_sim_bit_for_bit() {
    for &law in LawKind::ALL {
        let ticks = 300;
        let sim = sim_torques(Arm::Panda, law, ticks).unwrap();
        let fmu = fmu_torques(Arm::Panda, law, ticks, false, 1);
        assert_bits(&sim, &fmu, law.name());
    }
}
