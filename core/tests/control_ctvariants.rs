//! Evidence for partial computed torque (core/src/control/partial_computed_torque.rs) and feedforward
//! computed torque (core/src/control/feedforward_computed_torque.rs): the sampled bound of the defaults,
//! reaching the goal, the tabulated feedforward equal to the online one bit for bit, its serde round trip,
//! and allocation-free output/commit.
use rmc_core::control::defaults::{mean_inertia_diagonal, sampled_rate_with, SAMPLED_BOUND};
use rmc_core::control::feedforward_computed_torque::FeedforwardComputedTorque;
use rmc_core::control::{
    ControlLaw, Controller, ControllerConfig, ControllerState, Ctx, Input, KnownTrajectory, LawKind, LawState, Output,
    Setup,
};
use rmc_core::plant::{Plant, PlantConfig};
use rmc_core::simulation::{ClosedLoop, ReferenceSource};
use rmc_core::*;

mod common;
use common::{panda, quintic, ur5};

#[global_allocator]
static GLOBAL: rmc_test_support::Counting = rmc_test_support::Counting;
use rmc_test_support::allocations;

/// A move of −0.4 rad on every joint in 1.5 s from a bent configuration inside the limits.
fn bent_move(model: &Model) -> (Vec<f64>, Vec<f64>) {
    let q0: Vec<f64> = (0..model.nv())
        .map(|i| {
            let l = &model.joints()[i].limits();
            if l.lower.is_finite() {
                0.6 * l.upper + 0.4 * l.lower
            } else {
                0.5
            }
        })
        .collect();
    let q1 = q0.iter().map(|q| q - 0.4).collect();
    (q0, q1)
}

/// The reference sampled at every tick `t = k T`, `k = 0..=ticks`, as `ClosedLoop` samples it.
fn known(reference: &dyn ReferenceSource, n: usize, period: f64, ticks: usize) -> KnownTrajectory {
    let mut t = KnownTrajectory::default();
    for k in 0..=ticks {
        let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        reference.sample(k as f64 * period, &mut q, &mut qd, &mut qdd);
        t.q.push(q);
        t.qd.push(qd);
        t.qdd.push(qdd);
    }
    t
}

fn resolved(c: &Controller, key: &str) -> Vec<f64> {
    c.params().resolved().find(|(s, _)| s.key == key).and_then(|(_, v)| v).unwrap().to_vec()
}

#[test]
fn partial_ct_defaults_are_pd_type_and_meet_the_sampled_bound() {
    // K_P = M̄ ω², K_D = 2ζω M̄ (y-gains ω², 2ζω; 1e-12 relative: the same products), and
    // max_q T·λ_max(M(q)⁻¹ K_D(q)) ≤ 0.5 over the configurations defaults.rs samples for the damping the
    // law runs with, K_D(q) = K_D s(q) under the default [common] gain scheduling (to 1e-6 relative:
    // pd_omega stops at the bound with a 1e-9 margin).
    for model in [panda(), ur5()] {
        let n = model.nv();
        let c =
            Controller::configure(&model, &ControllerConfig::new(LawKind::PartialComputedTorque, n, 1000.0)).unwrap();
        let (kp, kd, w, z) = (resolved(&c, "Kp"), resolved(&c, "Kd"), resolved(&c, "omega_n"), resolved(&c, "zeta"));
        let mbar = mean_inertia_diagonal(&model).unwrap();
        for i in 0..n {
            assert!((kp[i] / mbar[i] - w[i] * w[i]).abs() <= 1e-12 * w[i] * w[i], "{} joint {}", model.name(), i + 1);
            assert!((kd[i] / mbar[i] - 2.0 * z[i] * w[i]).abs() <= 1e-12 * w[i], "{} joint {}", model.name(), i + 1);
        }
        assert!(c.common().gain_scheduling);
        let (rate, _, _) = sampled_rate_with(&model, 1e-3, &kd, Some(&mbar)).unwrap();
        assert!(rate <= SAMPLED_BOUND * (1.0 + 1e-6), "{}: {rate}", model.name());
    }
}

fn run(
    model: &Model,
    law: LawKind,
    reference: &dyn ReferenceSource,
    q0: &[f64],
    trajectory: Option<KnownTrajectory>,
    ticks: u64,
) -> (simulation::Summary, Vec<Vec<f64>>) {
    let n = model.nv();
    let mut cfg = ControllerConfig::new(law, n, 1000.0);
    cfg.trajectory = trajectory;
    let ctrl = Controller::configure(model, &cfg).unwrap();
    let plant = Plant::new(model, PlantConfig::default(), q0).unwrap();
    let mut cl = ClosedLoop::new(plant, ctrl, reference, 0).unwrap();
    let mut taus = vec![];
    let s = cl.run(ticks, |r| taus.push(r.tau.clone())).unwrap();
    (s, taus)
}

#[test]
fn partial_and_feedforward_ct_reach_the_goal() {
    // Another move than the smoke test's (bent start, −0.4 rad in 1.5 s, 3.5 s hold): both end within the
    // 1e-2 rad the defaults must reach. Along the move, partial computed torque's M̄ q̈_d tracks closer
    // than PD + gravity with the same gains (measured: 0.56× on the Panda, 0.61× on the UR5), and
    // feedforward computed torque, whose model term is exact here, at least 10 times closer than partial
    // computed torque (measured: 170× and 260×), whose M̄ misses the coupling.
    for model in [panda(), ur5()] {
        let (q0, q1) = bent_move(&model);
        let reference = quintic(q0.clone(), q1, 1.5);
        let (partial, _) = run(&model, LawKind::PartialComputedTorque, &reference, &q0, None, 5000);
        let (ff, _) = run(&model, LawKind::FeedforwardComputedTorque, &reference, &q0, None, 5000);
        let (pd, _) = run(&model, LawKind::PdGravity, &reference, &q0, None, 5000);
        eprintln!(
            "{}: PD + gravity max {:.3e}; partial CT max {:.3e} final {:.3e}; FF CT max {:.3e} final {:.3e}",
            model.name(),
            pd.max_error,
            partial.max_error,
            partial.final_error,
            ff.max_error,
            ff.final_error
        );
        assert!(partial.final_error < 1e-2 && ff.final_error < 1e-2, "{partial:?} {ff:?}");
        assert!(partial.max_error < 0.8 * pd.max_error, "{partial:?} {pd:?}");
        assert!(ff.max_error < 0.1 * partial.max_error, "{ff:?} {partial:?}");
    }
}

#[test]
fn feedforward_table_equals_online_bit_for_bit() {
    // The table is tabulated with the same arithmetic as the online term, for the reference ClosedLoop
    // samples (t = k T), so the commands are equal bit for bit along the whole run, including the hold
    // after the table's last entry (tick 2000 is the end of the move; the run lasts 3000 ticks).
    let model = panda();
    let n = model.nv();
    let (q0, q1) = bent_move(&model);
    let reference = quintic(q0.clone(), q1, 2.0);
    let table = known(&reference, n, 1e-3, 2000);
    let (_, online) = run(&model, LawKind::FeedforwardComputedTorque, &reference, &q0, None, 3000);
    let (_, tabled) = run(&model, LawKind::FeedforwardComputedTorque, &reference, &q0, Some(table), 3000);
    for (k, (a, b)) in online.iter().zip(&tabled).enumerate() {
        let same = a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits());
        assert!(same, "tick {k}: {a:?} vs {b:?}");
    }
}

#[test]
fn feedforward_uses_the_table_only_for_its_own_reference() {
    // Driving the law directly: the table is used at every tick where the reference matches it (also after
    // its end, holding the last entry), and the online term is used (with the same result) when the
    // reference differs by more than table_tolerance (1e-9 by default; here 1e-6).
    let model = ur5();
    let n = model.nv();
    let (q0, q1) = bent_move(&model);
    let reference = quintic(q0.clone(), q1, 1.0);
    let table = known(&reference, n, 1e-3, 1000);
    let cfg = ControllerConfig::new(LawKind::FeedforwardComputedTorque, n, 1000.0);
    let mut params = cfg.params.clone();
    let mut law = FeedforwardComputedTorque::configure(
        &Setup { model: &model, period: 1e-3, trajectory: Some(&table), gain_scheduling: false },
        &mut params,
    )
    .unwrap();
    let mut ws = Workspace::new(&model);
    let (mut qr, mut qdr, mut qddr) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let qd = vec![0.0; n];
    let mut out = Output::new(n);
    let state = {
        let mut ctx = Ctx { model: &model, ws: &mut ws, period: 1e-3, tick: 0, schedule: None };
        reference(0.0, &mut qr, &mut qdr, &mut qddr);
        let input = Input { q: &q0, qd: &qd, q_ref: &qr, qd_ref: &qdr, qdd_ref: &qddr, task: None };
        law.activate(&mut ctx, &input, &nalgebra::DVector::zeros(n)).unwrap()
    };
    for tick in [0u64, 1, 500, 999, 1000, 1500, 5000] {
        reference(tick as f64 * 1e-3, &mut qr, &mut qdr, &mut qddr);
        let mut ctx = Ctx { model: &model, ws: &mut ws, period: 1e-3, tick, schedule: None };
        let input = Input { q: &q0, qd: &qd, q_ref: &qr, qd_ref: &qdr, qdd_ref: &qddr, task: None };
        law.output(&mut ctx, &state, &input, &mut out).unwrap();
        assert!(law.used_table(), "tick {tick}");
        let from_table = out.tau_law.clone();
        qr[0] += 1e-6;
        let shifted = Input { q: &q0, qd: &qd, q_ref: &qr, qd_ref: &qdr, qdd_ref: &qddr, task: None };
        law.output(&mut ctx, &state, &shifted, &mut out).unwrap();
        assert!(!law.used_table(), "tick {tick}: a shifted reference must be computed online");
        // the shift changes the command (K_P 1e-6 and the model term): the online path did run
        assert_ne!(out.tau_law, from_table);
    }
}

/// Steps `ctrl` against `plant` for ticks `from..to`, returning the commands.
fn step_range(
    ctrl: &mut Controller,
    plant: &mut Plant,
    reference: &dyn ReferenceSource,
    from: usize,
    to: usize,
) -> Vec<Vec<f64>> {
    let n = plant.model().nv();
    let (mut q, mut qd, mut qr, mut qdr, mut qddr) =
        (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    (from..to)
        .map(|k| {
            plant.measure_into(&mut q, &mut qd).unwrap();
            reference.sample(k as f64 * 1e-3, &mut qr, &mut qdr, &mut qddr);
            let input = Input { q: &q, qd: &qd, q_ref: &qr, qd_ref: &qdr, qdd_ref: &qddr, task: None };
            if k == 0 {
                ctrl.activate(&input).unwrap();
            }
            let tau = ctrl.step(&input).unwrap().tau.as_slice().to_vec();
            plant.step(&tau, 1e-3).unwrap();
            tau
        })
        .collect()
}

#[test]
fn feedforward_table_survives_a_serde_round_trip() {
    // The table is part of the law's state: a state saved mid-run and restored into a controller
    // configured without the trajectory carries the table and continues bit for bit. (bincode: exact.
    // JSON through serde_json's default float parser is not bit-exact for every f64, so a JSON round trip
    // of any controller state is not either; it is left out here.)
    let model = ur5();
    let n = model.nv();
    let (q0, q1) = bent_move(&model);
    let reference = quintic(q0.clone(), q1, 1.5);
    let mut with = ControllerConfig::new(LawKind::FeedforwardComputedTorque, n, 1000.0);
    with.trajectory = Some(known(&reference, n, 1e-3, 1500));
    let without = ControllerConfig::new(LawKind::FeedforwardComputedTorque, n, 1000.0);
    let mut whole = Controller::configure(&model, &with).unwrap();
    let mut plant = Plant::new(&model, PlantConfig::default(), &q0).unwrap();
    let first = step_range(&mut whole, &mut plant, &reference, 0, 1000);
    assert_eq!(first.len(), 1000);
    let (state, plant_state) = (whole.state().clone(), plant.state().clone());
    let rest = step_range(&mut whole, &mut plant, &reference, 1000, 2500);
    let bytes = bincode::serde::encode_to_vec(&state, bincode::config::standard()).unwrap();
    let (from_bincode, _): (ControllerState, usize) =
        bincode::serde::decode_from_slice(&bytes, bincode::config::standard()).unwrap();
    {
        let decoded = from_bincode;
        assert!(decoded == state, "the decoded state differs");
        assert!(
            matches!(&decoded.law, Some(LawState::FeedforwardComputedTorque(s)) if s.table.as_ref().is_some_and(|t| t.len() == 1501))
        );
        let mut resumed = Controller::configure(&model, &without).unwrap();
        resumed.restore(decoded).unwrap();
        plant.set_state(plant_state.clone()).unwrap();
        let again = step_range(&mut resumed, &mut plant, &reference, 1000, 2500);
        assert_eq!(again, rest);
    }
    // and the restored table is what the law reads: a changed entry changes the command by that change
    // (tick 1000, reference at t = 1 s: the table's entry 1000)
    let mut edited = state.clone();
    if let Some(LawState::FeedforwardComputedTorque(s)) = &mut edited.law {
        if let Some(t) = &mut s.table {
            t.tau[1000 * n] += 1.0;
        }
    }
    let mut a = Controller::configure(&model, &without).unwrap();
    let mut b = Controller::configure(&model, &without).unwrap();
    a.restore(state).unwrap();
    b.restore(edited).unwrap();
    plant.set_state(plant_state).unwrap();
    let (mut q, mut qd, mut qr, mut qdr, mut qddr) =
        (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    plant.measure_into(&mut q, &mut qd).unwrap();
    reference(1.0, &mut qr, &mut qdr, &mut qddr);
    let input = Input { q: &q, qd: &qd, q_ref: &qr, qd_ref: &qdr, qdd_ref: &qddr, task: None };
    let ta = a.output(&input).unwrap().tau_law[0];
    let tb = b.output(&input).unwrap().tau_law[0];
    // (1e-12: the PD terms added to both entries round differently by an ulp of ~30 N·m)
    assert!((tb - ta - 1.0).abs() < 1e-12, "{tb} - {ta}");
}

#[test]
fn output_and_commit_do_not_allocate() {
    let model = ur5();
    let n = model.nv();
    let (q0, q1) = bent_move(&model);
    let reference = quintic(q0.clone(), q1, 1.0);
    let (mut qr, mut qdr, mut qddr) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    reference(0.3, &mut qr, &mut qdr, &mut qddr);
    let qd: Vec<f64> = (0..n).map(|i| 0.2 - 0.05 * i as f64).collect();
    let table = known(&reference, n, 1e-3, 1000);
    for (law, trajectory) in [
        (LawKind::PartialComputedTorque, None),
        (LawKind::FeedforwardComputedTorque, None),
        (LawKind::FeedforwardComputedTorque, Some(table)),
    ] {
        let mut cfg = ControllerConfig::new(law, n, 1000.0);
        cfg.trajectory = trajectory;
        let mut c = Controller::configure(&model, &cfg).unwrap();
        let input = Input { q: &q0, qd: &qd, q_ref: &qr, qd_ref: &qdr, qdd_ref: &qddr, task: None };
        c.activate(&input).unwrap();
        // ticks 0..3 do not match the sampled reference at t = 0.3 (online path); restoring the tick to
        // 300 makes the table path run
        for tick in [0u64, 300] {
            let mut s = c.state().clone();
            s.tick = tick;
            c.restore(s).unwrap();
            for _ in 0..3 {
                assert_eq!(allocations(|| c.output(&input).map(|_| ())), 0, "{law:?} output");
                assert_eq!(allocations(|| c.commit(&input)), 0, "{law:?} commit");
                assert_eq!(allocations(|| c.step(&input).map(|_| ())), 0, "{law:?} step");
            }
        }
    }
    assert!(allocations(|| vec![1u8; 16]) >= 1);
}
