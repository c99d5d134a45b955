//! The simulated arm behind the drives: brakes hold it, it falls without them, gravity
//! compensation computed by the test master from the reported positions holds it, the torque
//! lag is first-order, the positions follow an independent plant with exactly one cycle of
//! latency, MIT impedance reaches its static equilibrium, and wall-clock time is irrelevant.

mod common;

use common::*;
use rmc_can::cia402::{NmtCommand, SdoData};
use rmc_can::mit::{MitCommand, MitReply, MitSpecial};
use rmc_can::BridgeConfig;
use rmc_core::plant::{Plant, PlantConfig};
use rmc_core::{gravity, Workspace};
use rmc_drive_sim::{SimOptions, DEFAULT_MAX_STEP_S};

const PANDA_Q0: [f64; 7] = [0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8];

fn panda_bench() -> (Bench, BridgeConfig) {
    let cfg = BridgeConfig::from_toml_str(rmc_can_fixtures::PANDA_BRIDGE).unwrap();
    let opts = SimOptions { q0: Some(PANDA_Q0.to_vec()), ..SimOptions::default() };
    (Bench::from_config(&panda(), &cfg, opts), cfg)
}

fn panda_q(b: &Bench) -> Vec<f64> {
    (1..=7).map(|i| b.q(&format!("panda_joint{i}"))).collect()
}

#[test]
fn brakes_hold_the_panda_and_it_falls_without_them() {
    let (mut b, _) = panda_bench();
    for _ in 0..100 {
        b.sync(0);
        b.sync(1);
    }
    let q100 = panda_q(&b);
    for _ in 0..200 {
        b.sync(0);
        b.sync(1);
    }
    let q = panda_q(&b);
    // The held arm sits at the static deflection e = −M⁻¹ g / ω² of the stick law
    // (ω = 0.2 / h, h = 0.25 ms), no drift.
    let model = panda();
    let mut ws = Workspace::new(&model);
    let g = gravity(&model, &mut ws, &PANDA_Q0).unwrap().clone();
    let mut m = rmc_core::crba(&model, &mut ws, &PANDA_Q0).unwrap().clone();
    for i in 0..7 {
        m[(i, i)] += model.joint(i).drive().armature;
    }
    let omega = rmc_drive_sim::BRAKE_OMEGA_STEP / DEFAULT_MAX_STEP_S;
    let e = -(m.try_inverse().unwrap() * g) / (omega * omega);
    for i in 0..7 {
        let got = q[i] - PANDA_Q0[i];
        assert!((got - e[i]).abs() < 0.05 * e.amax() + 1e-9, "joint {}: deflection {got}, expected {}", i + 1, e[i]);
        assert!((q[i] - q100[i]).abs() < 1e-9, "joint {} drifts: {} → {}", i + 1, q100[i], q[i]);
    }
    assert!(e.amax() < 1e-4, "{e}");
    // Enable the CiA 402 joints 1–4 with zero torque: the arm sags under gravity while the
    // braked MIT wrist joints 5–7 stay where they are.
    b.enable(0, &[1, 2]);
    b.enable(1, &[3, 4]);
    let q_enabled = panda_q(&b);
    for _ in 0..300 {
        b.cycle(0, &[(1, 0x0F, 0), (2, 0x0F, 0)]);
        b.cycle(1, &[(3, 0x0F, 0), (4, 0x0F, 0)]);
    }
    let q = panda_q(&b);
    assert!((q[1] - q_enabled[1]).abs() > 0.01, "joint 2 falls: {:?}", q);
    assert!((q[3] - q_enabled[3]).abs() > 0.01, "joint 4 falls: {:?}", q);
    for i in 4..7 {
        assert!((q[i] - PANDA_Q0[i]).abs() < 1e-3, "braked joint {} held: {:?}", i + 1, q);
    }
}

#[test]
fn gravity_compensation_from_reported_positions_holds_the_panda() {
    let (mut b, cfg) = panda_bench();
    let model = panda();
    let mut ws = Workspace::new(&model);
    let cia: Vec<_> = (1..=4).map(|i| cfg.joints[i - 1].cia402_scaling().unwrap()).collect();
    let mit: Vec<_> = (5..=7).map(|i| cfg.joints[i - 1].mit_scaling().unwrap()).collect();
    let mit_bus = [2usize, 2, 3];
    b.enable(0, &[1, 2]);
    b.enable(1, &[3, 4]);
    let mut q = panda_q(&b);
    for (k, id) in (5u8..=7).enumerate() {
        b.mit(mit_bus[k], special(MitSpecial::EnterMotorMode, id), id, 0x7F, &mit[k].ranges);
    }
    let q_start = q.clone();
    let mut qd = [0.0; 7];
    // τ = g(q) + kp·(q_start − q) − kd·q̇ from the reported q, q̇: the weak PD only removes the
    // drift of the quantised torques (kp alone would sag by g/kp ≈ 0.4 rad at joint 2).
    let (kp, kd) = (50.0, 5.0);
    for _ in 0..1000 {
        let g = gravity(&model, &mut ws, &q).unwrap().clone();
        let tau: Vec<f64> = (0..7).map(|i| g[i] + kp * (q_start[i] - q[i]) - kd * qd[i]).collect();
        let pm: Vec<i16> = (0..4).map(|i| cia[i].torque_to_permille(tau[i]).unwrap()).collect();
        for (k, id) in (5u8..=7).enumerate() {
            let c = mit[k].torque_command(tau[4 + k]).unwrap();
            let (rep, _) = b.mit(mit_bus[k], mit_cmd(c, id, &mit[k].ranges), id, 0x7F, &mit[k].ranges);
            let fb = mit[k].feedback(&rep[0]);
            (q[4 + k], qd[4 + k]) = (fb.q, fb.qd);
        }
        let f0 = b.cycle(0, &[(1, 0x0F, pm[0]), (2, 0x0F, pm[1])]);
        let f1 = b.cycle(1, &[(3, 0x0F, pm[2]), (4, 0x0F, pm[3])]);
        for (i, (f, node)) in [(&f0, 1u8), (&f0, 2), (&f1, 3), (&f1, 4)].into_iter().enumerate() {
            let p = f.tpdo2(node).unwrap();
            q[i] = cia[i].counts_to_rad(p.position_actual);
            qd[i] = cia[i].velocity_counts_to_rad_s(p.velocity_actual);
        }
    }
    let q_true = panda_q(&b);
    for i in 0..7 {
        assert!(
            (q_true[i] - q_start[i]).abs() < 0.005,
            "joint {} drifted {} rad in 1 s",
            i + 1,
            q_true[i] - q_start[i]
        );
    }
    // 4 enable cycles on can0; can1's 4 enable SYNCs only caught up with them; then 1000.
    assert!((b.sim.time_s() - 1.004).abs() < 1e-9, "{}", b.sim.time_s());
}

#[test]
fn torque_lag_is_first_order() {
    let opts = SimOptions { torque_lag_s: 2e-3, ..SimOptions::default() };
    let mut b = Bench::new(&planar2(), PLANAR_CIA, opts);
    b.enable(0, &[1]);
    b.cycle(0, &[(1, 0x0F, 1000)]); // latched here, applied from this SYNC on
    for n in 1..=8 {
        let f = b.cycle(0, &[(1, 0x0F, 1000)]);
        let got = f64::from(f.tpdo1(1).unwrap().torque_actual);
        let want = 1000.0 * (1.0 - (-f64::from(n) * 1e-3 / 2e-3).exp());
        assert!((got - want).abs() <= 1.0, "after {n} ms: {got} ‰, expected {want:.1} ‰");
    }
}

#[test]
fn positions_follow_an_independent_plant_with_one_cycle_latency() {
    // No brake delay: the brake lets go as the drive enables (the reference plant has none).
    let opts = SimOptions { torque_lag_s: 0.0, brake_release_ms: 0.0, ..SimOptions::default() };
    let cfg = BridgeConfig::from_toml_str(PLANAR_CIA).unwrap();
    let s = [cfg.joints[0].cia402_scaling().unwrap(), cfg.joints[1].cia402_scaling().unwrap()];
    let model = planar2();
    let mut b = Bench::from_config(&model, &cfg, opts);
    b.enable(0, &[1, 2]);
    let d1 = b.sim.drive("joint1").unwrap().sample;
    let d2 = b.sim.drive("joint2").unwrap().sample;
    let mut reference = Plant::new(&model, PlantConfig::default(), &[d1.q, d2.q]).unwrap();
    reference.set_joint_state(&[d1.q, d2.q], &[d1.qd, d2.qd]).unwrap();
    let m = (1e-3 / DEFAULT_MAX_STEP_S).round() as usize;
    let mut latched = [0.0, 0.0]; // the enable cycles sent torque 0
    for k in 0..150 {
        let pm = [(400.0 * (k as f64 * 0.1).sin()) as i16, (-300.0 * (k as f64 * 0.07).cos()) as i16];
        let f = b.cycle(0, &[(1, 0x0F, pm[0]), (2, 0x0F, pm[1])]);
        for _ in 0..m {
            reference.step(&latched, 1e-3 / m as f64).unwrap();
        }
        latched = [s[0].permille_to_torque(pm[0]), s[1].permille_to_torque(pm[1])];
        let q_ref = &reference.state().q;
        for (i, node) in [1u8, 2].into_iter().enumerate() {
            let q_sim = b.sim.drive(["joint1", "joint2"][i]).unwrap().sample.q;
            assert!((q_sim - q_ref[i]).abs() < 1e-9, "cycle {k} joint {node}: {q_sim} vs {}", q_ref[i]);
            let reported = s[i].counts_to_rad(f.tpdo2(node).unwrap().position_actual);
            assert!((reported - q_ref[i]).abs() <= 0.5 * s[i].position_step_rad() + 1e-12);
        }
    }
    assert!((b.q("joint1") - d1.q).abs() > 1e-3, "the arm moved");
}

#[test]
fn mit_impedance_reaches_its_static_equilibrium() {
    let cfg = BridgeConfig::from_toml_str(PLANAR_MIT).unwrap();
    let s2 = cfg.joint("joint2").unwrap().mit_scaling().unwrap();
    let r1 = cfg.joint("joint1").unwrap().mit_ranges().unwrap();
    let model = planar2();
    let mut b = Bench::from_config(&model, &cfg, SimOptions::default());
    let (kp, kd, q_ref) = (100.0, 5.0, 0.3);
    let hold = s2.command(q_ref, 0.0, kp, kd, 0.0).unwrap();
    b.mit(0, special(MitSpecial::EnterMotorMode, 2), 2, 0x7F, &s2.ranges);
    let mut last: Option<MitReply> = None;
    for _ in 0..1500 {
        // Motor 1 stays out of motor mode (its joint braked) but takes part in every round.
        b.mit(0, mit_cmd(MitCommand::default(), 1, &r1), 1, 0x7F, &r1);
        let (rep, _) = b.mit(0, mit_cmd(hold, 2, &s2.ranges), 2, 0x7F, &s2.ranges);
        last = rep.first().copied();
    }
    assert_eq!(b.sim.cycles(), 1500, "a cycle per complete round");
    let q = [b.q("joint1"), b.q("joint2")];
    assert!(q[0].abs() < 1e-3, "joint 1 braked: {}", q[0]);
    let mut ws = Workspace::new(&model);
    let g = gravity(&model, &mut ws, &q).unwrap()[1];
    let residual = kp * (q_ref - q[1]) - g;
    assert!(residual.abs() < 0.25, "kp·(q_ref − q) = {} vs g = {g} (Coulomb friction 0.2 N·m)", kp * (q_ref - q[1]));
    let fb = s2.feedback(&last.unwrap());
    assert!((fb.q - q[1]).abs() <= s2.ranges.p.step(16));
}

#[test]
fn simulated_time_does_not_depend_on_wall_clock() {
    let run = |sleep: bool| {
        let mut b = Bench::new(&planar2(), PLANAR_CIA, SimOptions::default());
        b.enable(0, &[1, 2]);
        b.sdo_write(0, 1, 0x1017, 0, SdoData::u16(7)).unwrap();
        let mut all = Vec::new();
        for k in 0..40 {
            if sleep && k % 10 == 0 {
                std::thread::sleep(std::time::Duration::from_millis(15));
            }
            all.extend(b.cycle(0, &[(1, 0x0F, 300), (2, 0x0F, -100)]).0);
        }
        b.nmt(0, NmtCommand::Stop, 0);
        (all, b.sim.time_s(), b.q("joint1"))
    };
    let (fast, t_fast, q_fast) = run(false);
    let (slow, t_slow, q_slow) = run(true);
    assert_eq!(fast, slow);
    assert_eq!((t_fast, q_fast), (t_slow, q_slow));
    assert!((t_fast - 44e-3).abs() < 1e-12, "{t_fast}");
}

#[test]
fn a_brake_on_a_moving_joint_slips_at_its_holding_torque_then_holds() {
    let cfg = BridgeConfig::from_toml_str(PLANAR_CIA).unwrap();
    let model = planar2();
    // The arm's brake model alone: no release / engage delay (tests/sim_brake.rs has those).
    let opts = SimOptions { brake_release_ms: 0.0, brake_engage_ms: 0.0, ..SimOptions::default() };
    let mut b = Bench::from_config(&model, &cfg, opts);
    b.enable(0, &[1]);
    for _ in 0..60 {
        b.cycle(0, &[(1, 0x0F, 1200), (2, 0x00, 0)]); // 60 N·m, joint 2 stays braked
    }
    let s0 = b.sim.drive("joint1").unwrap().sample;
    assert!(s0.qd > 0.5, "{s0:?}");
    // Disable joint 1: its brake (100 N·m = max_torque_nm) engages on the moving joint.
    let mut stop = None;
    for k in 0..200 {
        b.cycle(0, &[(1, 0x06, 0), (2, 0x00, 0)]);
        let s = b.sim.drive("joint1").unwrap().sample;
        if stop.is_none() && s.qd.abs() < 1e-3 {
            stop = Some((k, s.q));
        }
    }
    let (k, q_stop) = stop.expect("the brake stops the joint");
    let distance = q_stop - s0.q;
    // a = (τ_h ± |g|) / M₁₁ with |g| ≤ 19.62 N·m and M₁₁ = 2.6677 kg·m² (joint 2 held at 0).
    let m11 = 2.0 * 0.0838333 + 0.25 + 2.25 + 0.0;
    let (lo, hi) = (s0.qd * s0.qd * m11 / (2.0 * (100.0 + 19.62)), s0.qd * s0.qd * m11 / (2.0 * (100.0 - 19.62)));
    assert!(distance > 0.9 * lo && distance < 1.1 * hi, "stopped after {distance} rad (expected {lo}..{hi}) in {k} ms");
    let q_end = b.q("joint1");
    assert!((q_end - q_stop).abs() < 3e-4, "held where it stopped: {q_stop} → {q_end}");
}
