//! The CiA 402 option codes of the simulated drive, driven with frames by the test master:
//! 0x605A quick stop, 0x605C disable operation, 0x605B shutdown, 0x605E fault reaction, 0x6007
//! abort connection with 0x1029:1 error behaviour — statusword sequences, brake, joint motion,
//! and the logged reaction — and a quick stop of the gravity-loaded Panda.

mod common;

use common::*;
use rmc_can::cia402::{sdo, NmtCommand, NodeState, SdoData};
use rmc_can::BridgeConfig;
use rmc_core::{gravity, Workspace};
use rmc_drive_sim::{CstStop, EventKind, FaultSpec, SimOptions, StopCause, StopReaction};

/// The planar arm (both joints CiA 402, joint 2 braked) with `faults`; joint 1 enabled at
/// cycle 4, its brake released at cycle 54, then accelerated by 40 N·m (800 ‰) until cycle 80.
fn falling_joint1(writes: &[(u16, u8, SdoData)], faults: &[&str]) -> Bench {
    let cfg = BridgeConfig::from_toml_str(PLANAR_CIA).unwrap();
    let opts =
        SimOptions { faults: faults.iter().map(|f| FaultSpec::parse(f).unwrap()).collect(), ..SimOptions::default() };
    let mut b = Bench::from_config(&planar2(), &cfg, opts);
    b.recv(0);
    for &(i, s, d) in writes {
        b.sdo_write(0, 1, i, s, d).unwrap();
    }
    b.enable(0, &[1]);
    while b.sim.cycles() < 80 {
        b.cycle(0, &[(1, 0x0F, 800)]);
    }
    assert!(b.sim.drive("joint1").unwrap().sample.qd.abs() > 0.2, "joint 1 moves");
    b
}

/// Cycles with controlword `cw` for node 1 until its state differs from `in_state` (at most
/// `max` cycles); returns the cycles spent and the state it went to.
fn run_while(b: &mut Bench, cw: u16, in_state: Seen, max: usize) -> (usize, Seen) {
    for k in 0..max {
        let s = seen(b.cycle(0, &[(1, cw, 0)]).tpdo1(1).unwrap().statusword);
        if s != in_state {
            return (k, s);
        }
    }
    (max, in_state)
}

fn reactions(b: &Bench) -> Vec<(StopCause, StopReaction)> {
    b.events
        .iter()
        .filter(|e| e.node == 1)
        .filter_map(|e| match e.kind {
            EventKind::StopReaction { cause, reaction } => Some((cause, reaction)),
            _ => None,
        })
        .collect()
}

fn qd1(b: &Bench) -> f64 {
    b.sim.drive("joint1").unwrap().sample.qd
}

#[test]
fn quick_stop_option_codes() {
    let mut durations = Vec::new();
    for code in [0i16, 1, 2] {
        let mut b = falling_joint1(&[(0x605A, 0, SdoData::i16(code))], &[]);
        let v0 = qd1(&b).abs();
        let (n, next) = run_while(&mut b, 0x02, Seen::Enabled, 3);
        assert_eq!((n, next), (0, Seen::QuickStop), "code {code}");
        let (n, next) = run_while(&mut b, 0x02, Seen::QuickStop, 400);
        assert_eq!(next, Seen::SwitchOnDisabled, "code {code}: quick stop ends in switch on disabled");
        let want = [StopReaction::Coast, StopReaction::SlowDownRamp, StopReaction::QuickStopRamp][code as usize];
        assert_eq!(reactions(&b), vec![(StopCause::QuickStop, want)], "code {code}");
        if code == 0 {
            // Coast: torque off at once, the minimum quick stop of 10 ms, the brake holds from
            // 30 ms (engage delay) on; meanwhile the joint kept falling.
            assert!((9..=10).contains(&n), "code 0: {n} cycles");
            assert!(!b.braked("joint1"));
            for _ in 0..20 {
                b.cycle(0, &[(1, 0x00, 0)]);
            }
            assert!(b.braked("joint1"), "brake holds 30 ms after the quick stop");
        } else {
            // Ramp: the reference v0 − a·t reaches 0 after v0 / a (a = 5 or 20 rad/s²), then the
            // brake engages under motor hold (30 ms); the quick stop ends standing, braked. The
            // stop controller started from the 40 N·m the drive was producing (not a holding
            // torque here): its integral term takes up to ~150 ms (≈ 4.5/ω) to unwind.
            let a = if code == 1 { 5.0 } else { 20.0 };
            let ramp = (v0 / a * 1e3) as usize;
            assert!(n >= ramp + 29 && n <= ramp + 30 + 150, "code {code}: {n} cycles, ramp {ramp} ms from {v0} rad/s");
            assert!(b.braked("joint1") && qd1(&b).abs() < 0.01, "code {code}");
        }
        durations.push(n);
    }
    assert!(durations[1] > durations[2], "slow down lasts longer than quick stop: {durations:?}");
}

#[test]
fn quick_stop_codes_5_and_6_stay_in_quick_stop_active() {
    for code in [5i16, 6] {
        let mut b = falling_joint1(&[(0x605A, 0, SdoData::i16(code))], &[]);
        let q_start = b.q("joint1");
        let (n, next) = run_while(&mut b, 0x02, Seen::Enabled, 3);
        assert_eq!((n, next), (0, Seen::QuickStop));
        let (n, _) = run_while(&mut b, 0x02, Seen::QuickStop, 300);
        assert_eq!(n, 300, "code {code}: stays in quick stop active");
        // Standing, held by the motor (brake released), v0²/(2a) + tracking error from where
        // the stop started (v0 < 1.5 rad/s: < 0.23 rad at 5 rad/s²).
        assert!(!b.braked("joint1") && qd1(&b).abs() < 0.01, "code {code}: qd {}", qd1(&b));
        assert!((b.q("joint1") - q_start).abs() < 0.25, "code {code}");
        // Enable operation returns (transition 16); disable voltage leaves (transition 12).
        let (n, next) = run_while(&mut b, 0x0F, Seen::QuickStop, 2);
        assert_eq!((n, next), (0, Seen::Enabled), "code {code}: transition 16");
        b.cycle(0, &[(1, 0x02, 0)]);
        let (n, next) = run_while(&mut b, 0x00, Seen::QuickStop, 2);
        assert_eq!((n, next), (0, Seen::SwitchOnDisabled), "code {code}: transition 12");
        assert_eq!(reactions(&b).last(), Some(&(StopCause::DisableVoltage, StopReaction::Coast)));
    }
}

#[test]
fn disable_operation_and_shutdown_codes() {
    // (object, code, controlword, state reached)
    for (index, code, cw, to) in [
        (0x605Cu16, 0i16, 0x07u16, Seen::SwitchedOn),
        (0x605C, 1, 0x07, Seen::SwitchedOn),
        (0x605B, 0, 0x06, Seen::Ready),
        (0x605B, 1, 0x06, Seen::Ready),
    ] {
        let mut b = falling_joint1(&[(index, 0, SdoData::i16(code))], &[]);
        let (n, next) = run_while(&mut b, cw, Seen::Enabled, 400);
        assert_eq!(next, to, "0x{index:04X} = {code}");
        let cause = if index == 0x605C { StopCause::DisableOperation } else { StopCause::Shutdown };
        if code == 0 {
            assert_eq!(n, 0, "0x{index:04X} = 0: at once");
            assert_eq!(reactions(&b), vec![(cause, StopReaction::Coast)]);
        } else {
            // Operation enabled is reported until the slow down ramp stopped the joint and the
            // brake holds (≥ 30 ms engage delay).
            assert!(n >= 30, "0x{index:04X} = 1: {n} cycles");
            assert!(b.braked("joint1") && qd1(&b).abs() < 0.01);
            assert_eq!(reactions(&b), vec![(cause, StopReaction::SlowDownRamp)]);
        }
    }
}

#[test]
fn fault_reaction_codes() {
    let mut fra = Vec::new();
    for code in [0i16, 1, 2] {
        let mut b = falling_joint1(&[(0x605E, 0, SdoData::i16(code))], &["1:emcy@0.081:0x2310"]);
        let (n, next) = run_while(&mut b, 0x0F, Seen::Enabled, 3);
        assert_eq!((n, next), (0, Seen::FaultReaction), "code {code}");
        let (n, next) = run_while(&mut b, 0x0F, Seen::FaultReaction, 400);
        assert_eq!(next, Seen::Fault, "code {code}");
        let want = [StopReaction::Coast, StopReaction::SlowDownRamp, StopReaction::QuickStopRamp][code as usize];
        assert_eq!(reactions(&b), vec![(StopCause::Fault, want)], "code {code}");
        if code == 0 {
            assert_eq!(n, 0, "coast: fault one cycle after the fault reaction began");
        } else {
            assert!(n >= 30 && b.braked("joint1") && qd1(&b).abs() < 0.01, "code {code}: {n} cycles");
        }
        fra.push(n);
    }
    assert!(fra[1] > fra[2], "{fra:?}");
}

#[test]
fn abort_connection_and_error_behaviour() {
    // (0x6007, 0x1029:1, state after the loss, NMT state after the loss)
    let cases = [
        (0i16, 1u8, Seen::Enabled, NodeState::Operational),
        (1, 1, Seen::FaultReaction, NodeState::Operational),
        (2, 2, Seen::SwitchOnDisabled, NodeState::Stopped),
        (3, 0, Seen::QuickStop, NodeState::PreOperational),
    ];
    for (abort, behaviour, state, nmt) in cases {
        let entry = sdo::heartbeat_consumer_entry(127, 10);
        let writes = [
            (0x6007, 0, SdoData::i16(abort)),
            (0x1029, 1, SdoData::u8(behaviour)),
            (0x1016, 1, SdoData::u32(entry)),
            (0x1017, 0, SdoData::u16(5)),
        ];
        let mut b = falling_joint1(&writes, &[]);
        b.heartbeat(0, 127, NodeState::Operational);
        let mut after = None;
        let mut hb = Vec::new();
        for _ in 0..20 {
            let f = b.cycle(0, &[(1, 0x0F, 0)]);
            hb.extend(f.heartbeats(1));
            if !f.emcys(1).is_empty() {
                after = Some(f.tpdo1(1).map(|t| seen(t.statusword)));
            }
        }
        let after = after.expect("EMCY 0x8130 on the loss");
        let view = b.view("joint1");
        let rmc_drive_sim::DriveView::Cia402 { nmt: now, heartbeat_lost, .. } = view else { panic!() };
        assert!(heartbeat_lost);
        assert_eq!(now, nmt, "0x1029:1 = {behaviour}");
        assert_eq!(hb.last(), Some(&nmt), "the heartbeat says so");
        if nmt == NodeState::Operational {
            assert_eq!(after, Some(state), "0x6007 = {abort}");
        } else {
            // Out of operational: no TPDO tells the state; the reaction is in the log.
            assert_eq!(after, None);
        }
        let r = reactions(&b);
        match abort {
            0 => assert!(r.is_empty(), "{r:?}"),
            1 => assert_eq!(r, vec![(StopCause::ConnectionAbort, StopReaction::QuickStopRamp)], "via 0x605E = 2"),
            2 => assert_eq!(r, vec![(StopCause::ConnectionAbort, StopReaction::Coast)]),
            _ => assert_eq!(r, vec![(StopCause::ConnectionAbort, StopReaction::QuickStopRamp)], "via 0x605A = 2"),
        }
    }
}

#[test]
fn leaving_operational_runs_the_abort_connection_reaction() {
    let mut b = falling_joint1(&[(0x6007, 0, SdoData::i16(2))], &[]);
    b.nmt(0, NmtCommand::EnterPreOperational, 1);
    assert_eq!(reactions(&b), vec![(StopCause::ConnectionAbort, StopReaction::Coast)]);
    let sw = rmc_can::cia402::Statusword(b.sdo_read(0, 1, 0x6041, 0).unwrap().to_u16().unwrap());
    assert_eq!(seen(sw), Seen::SwitchOnDisabled);
}

/// The Panda (fingers locked) at rest under gravity compensation computed from the reported
/// positions; then joint 2 (the one gravity loads most) gets a quick stop.
fn panda_quick_stop(code: i16, cst_stop: CstStop) -> (f64, f64) {
    const Q0: [f64; 7] = [0.0, 0.5, 0.0, -1.5, 0.0, 1.8, 0.8];
    let cfg = BridgeConfig::from_toml_str(rmc_can_fixtures::PANDA_BRIDGE).unwrap();
    let model = panda();
    let mut b =
        Bench::from_config(&model, &cfg, SimOptions { q0: Some(Q0.to_vec()), cst_stop, ..SimOptions::default() });
    let mut ws = Workspace::new(&model);
    let cia: Vec<_> = (0..4).map(|i| cfg.joints[i].cia402_scaling().unwrap()).collect();
    b.sdo_write(0, 2, 0x605A, 0, SdoData::i16(code)).unwrap();
    b.enable(0, &[1, 2]);
    b.enable(1, &[3, 4]);
    let g2 = gravity(&model, &mut ws, &Q0).unwrap()[1];
    let mut q = Q0;
    let mut q2_max_dev = 0.0f64;
    let mut q2_at_stop = None;
    for k in 0..400 {
        // g(q) from the reported positions (the MIT wrist stays braked at Q0).
        let g = gravity(&model, &mut ws, &q).unwrap().clone();
        let pm: Vec<i16> = (0..4).map(|i| cia[i].torque_to_permille(g[i]).unwrap()).collect();
        let cw2 = if k < 150 { 0x0F } else { 0x02 };
        let f0 = b.cycle(0, &[(1, 0x0F, pm[0]), (2, cw2, pm[1])]);
        let f1 = b.cycle(1, &[(3, 0x0F, pm[2]), (4, 0x0F, pm[3])]);
        for (i, (f, node)) in [(&f0, 1u8), (&f0, 2), (&f1, 3), (&f1, 4)].into_iter().enumerate() {
            q[i] = cia[i].counts_to_rad(f.tpdo2(node).unwrap().position_actual);
        }
        if k == 150 {
            q2_at_stop = Some(b.q("panda_joint2"));
        }
        if let Some(q2) = q2_at_stop {
            q2_max_dev = q2_max_dev.max((b.q("panda_joint2") - q2).abs());
        }
    }
    assert!(g2.abs() > 20.0, "joint 2 carries {g2} N·m");
    assert!(b.braked("panda_joint2"), "code {code}: braked at the end");
    (q2_max_dev, g2)
}

#[test]
fn quick_stop_of_a_gravity_loaded_panda_joint() {
    let (ramp, g2) = panda_quick_stop(2, CstStop::VelocityRamp);
    let (coast, _) = panda_quick_stop(0, CstStop::VelocityRamp);
    let (bare, _) = panda_quick_stop(2, CstStop::TorqueRamp);
    eprintln!(
        "Panda joint 2 ({g2:.1} N·m gravity), quick stop from rest: code 2 moved {ramp:.2e} rad, code 0 {coast:.2e} rad, \
         code 2 as a torque ramp {bare:.2e} rad"
    );
    // Code 2: the drive's stop controller starts from the gravity torque it was producing and
    // holds the joint until the brake holds: it moves less than 1 mrad.
    assert!(ramp < 1e-3, "code 2: joint 2 moved {ramp} rad (gravity {g2} N·m)");
    // Code 0 coasts: the joint falls freely for the 30 ms engage delay, ≈ ½·(g/J)·t².
    assert!(coast > 5.0 * ramp && coast > 2e-3, "code 0: joint 2 fell {coast} rad, code 2: {ramp} rad");
    // A bare CST quick stop (torque ramp to zero in ≈ 100 ms at 0x6087 = 10 000 ‰/s, then the
    // brake): the joint falls more than if it coasted.
    assert!(bare > coast, "torque ramp: joint 2 fell {bare} rad, coast {coast} rad");
}

/// The quick stop ramp at the control rates the simulator runs (the vcan guest runs 100–250
/// Hz): the joint, moving at v₀, stops after about v₀²/(2a) (a = 20 rad/s², 0x6085 default)
/// and ends at rest with the brake holding.
#[test]
fn quick_stop_distance_at_every_rate() {
    for rate in [100u32, 250, 500, 1000] {
        let mut cfg = BridgeConfig::from_toml_str(PLANAR_CIA).unwrap();
        cfg.master.rate_hz = rate;
        let mut b = Bench::from_config(&planar2(), &cfg, SimOptions::default());
        b.recv(0);
        b.enable(0, &[1]);
        let per_s = u64::from(rate);
        let until = b.sim.cycles() + per_s / 10; // 100 ms at 40 N·m (brake released after 50)
        while b.sim.cycles() < until {
            b.cycle(0, &[(1, 0x0F, 800)]);
        }
        let (q0, v0) = (b.q("joint1"), qd1(&b));
        assert!(v0 > 0.2, "{rate} Hz: {v0}");
        let mut n = 0;
        while seen(b.cycle(0, &[(1, 0x02, 0)]).tpdo1(1).unwrap().statusword) != Seen::SwitchOnDisabled {
            n += 1;
            assert!(n < per_s, "{rate} Hz: the quick stop lasts over 1 s");
        }
        let d = b.q("joint1") - q0;
        let want = v0 * v0 / (2.0 * 20.0);
        eprintln!("{rate} Hz: from {v0:.3} rad/s stopped after {d:.4} rad (v0²/2a = {want:.4}) in {n} cycles");
        // The loop lags its reference by about 3/ω (ω = 30 rad/s) at v₀: at most v₀·0.1 s more.
        assert!(d > 0.8 * want && d < want + 0.1 * v0, "{rate} Hz: {d} rad vs {want}");
        assert!(b.braked("joint1") && qd1(&b).abs() < 0.01, "{rate} Hz");
    }
}
