//! `--trajectory quintic` through the bridge against the simulated drives tracks as `rmc sim`'s
//! closed loop with one cycle of torque delay (`ClosedLoop`, `--delay-cycles 1`): same
//! controller set-up, same reference, same plant integration; the bridge adds only the drives'
//! quantization (encoder counts, ‰ torque steps).

mod common;

use common::*;
use rmc_bridge::{MasterOptions, Reference};
use rmc_can::BridgeConfig;
use rmc_core::control::LawKind;
use rmc_core::plant::{Plant, PlantConfig};
use rmc_core::simulation::ClosedLoop;
use rmc_drive_sim::SimOptions;

const Q0: [f64; 2] = [0.3, -0.4];
/// 2 s motion + 0.5 s hold.
const TICKS: usize = 2500;

#[test]
fn quintic_tracking_matches_the_closed_loop_with_one_cycle_delay() {
    let model = planar2();
    let cfg = BridgeConfig::from_toml_str(PLANAR_CIA).unwrap();
    let law = LawKind::ComputedTorque;
    // a controller model 30 % too heavy, so that the tracking error is well above quantization
    let mut setup = setup(&cfg, law);
    setup.model_error = 0.3;
    let build = || setup.build(&model, None).unwrap();
    // the simulated drives without torque lag or brake delays: the torque delay is the CST
    // drive's one period, as in ClosedLoop with delay 1
    let sim_opts =
        SimOptions { torque_lag_s: 0.0, brake_release_ms: 0.0, brake_engage_ms: 0.0, ..sim_options(Some(Q0.to_vec())) };
    let mut rig =
        Rig::with_configs(&model, &cfg, &cfg, build(), Reference::Quintic, MasterOptions::default(), sim_opts);
    rig.log = false;
    rig.start();
    let mut bridge_err = Vec::new();
    rig.each_cycle(TICKS as u64 + 1, |r| {
        let c = r.master.last_cycle();
        if c.tick.is_some() && bridge_err.len() < TICKS {
            let e: f64 = c.q.iter().zip(&c.q_ref).map(|(a, b)| (a - b) * (a - b)).sum::<f64>().sqrt();
            bridge_err.push(e);
        }
    });
    assert_eq!(bridge_err.len(), TICKS);
    let trajectory = rig.master.trajectory().unwrap().clone();

    // rmc sim: the same controller set-up, the reference from the same start, delay 1, the
    // simulator's integration (RK4, 4 sub-steps at 1 kHz)
    let q_e = trajectory.position(0.0);
    let plant = Plant::new(&model, PlantConfig { substeps: 4, ..PlantConfig::default() }, &q_e).unwrap();
    let reference = |t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]| trajectory.sample_into(t, q, qd, qdd);
    let mut sim = ClosedLoop::new(plant, build(), &reference, 1).unwrap();
    let mut sim_err = Vec::new();
    for _ in 0..TICKS {
        sim_err.push(sim.tick().unwrap().error);
    }
    let rms = |e: &[f64]| (e.iter().map(|x| x * x).sum::<f64>() / e.len() as f64).sqrt();
    let max = |e: &[f64]| e.iter().fold(0.0f64, |m, x| m.max(*x));
    let (rb, rs) = (rms(&bridge_err), rms(&sim_err));
    eprintln!(
        "tracking RMS: bridge {rb:.3e} rad, rmc sim (delay 1) {rs:.3e} rad; max {:.3e} / {:.3e}",
        max(&bridge_err),
        max(&sim_err)
    );
    // the motion is real (0.5 rad per joint) and tracked
    assert!(rs > 1e-4 && rs < 0.05, "{rs}");
    // Measured: 5.699e-3 vs 5.696e-3 rad RMS (0.05 %). Tolerance: 2 % of the closed loop's error
    // plus one encoder count (3.1e-5 rad here).
    // Quantization explains the rest: the encoder count, the torque step (0.05 N·m joint 1,
    // 0.025 N·m joint 2), and the bridge's error being measured on quantized positions.
    assert!((rb - rs).abs() <= 0.02 * rs + 3.1e-5, "bridge RMS {rb} vs rmc sim {rs}");
}

#[test]
fn mit_impedance_mode_tracks_the_quintic_too() {
    // the mixed planar arm (joint 2 MIT): pure torque against the motor's own PD + feed-forward
    use rmc_bridge::MitCommandMode;
    let model = planar2();
    let text = PLANAR_MIXED.replace("master_id = 0x7E", "command_timeout_ms = 20\nmaster_id = 0x7E");
    let cfg = BridgeConfig::from_toml_str(&text).unwrap();
    let run = |mode: MitCommandMode| {
        let opts = MasterOptions { mit_mode: mode, ..MasterOptions::default() };
        let c = controller(&model, &cfg, LawKind::PdGravity);
        let mut rig =
            Rig::with_configs(&model, &cfg, &cfg, c, Reference::Quintic, opts, sim_options(Some(Q0.to_vec())));
        rig.log = false;
        rig.start();
        let mut e2 = 0.0;
        rig.each_cycle(2500, |r| {
            let c = r.master.last_cycle();
            e2 += (c.q[1] - c.q_ref[1]).powi(2);
        });
        assert_eq!(rig.master.phase(), rmc_bridge::Phase::Running);
        (e2 / 2500.0).sqrt()
    };
    let torque = run(MitCommandMode::Torque);
    let impedance = run(MitCommandMode::Impedance { kp: vec![0.0, 200.0], kd: vec![0.0, 2.0] });
    eprintln!("joint 2 RMS error: pure torque {torque:.3e} rad, motor PD {impedance:.3e} rad");
    // both track (PD + gravity on a 0.5 rad move; measured 2.66e-3 and 2.69e-3 rad RMS): the
    // motor's PD, re-evaluated every sub-step of the simulated motor, is no worse than 1.5 × the
    // torque mode (at the sample instants both command the controller's torque)
    assert!(torque < 0.05 && impedance < 0.05, "{torque} {impedance}");
    assert!(impedance <= 1.5 * torque, "{torque} {impedance}");
}
