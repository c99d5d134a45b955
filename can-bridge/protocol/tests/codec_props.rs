//! Property tests of the codecs: nothing panics on any frame, decoders refuse wrong ids and
//! DLCs with typed errors, and round trips hold within one quantisation step.

use embedded_can::{ExtendedId, Frame, StandardId};
use proptest::prelude::*;

use rmc_can::cia402::{
    self, drive_transition, master_controlword, AbortCode, Controlword, DriveEvents, DriveState, Emcy, Heartbeat,
    Message, Nmt, NmtCommand, NodeState, ObjectAddress, ObjectDictionary, QuickStopOption, Rpdo1, SdoData, SdoRequest,
    SdoResponse, Statusword, Sync, Tpdo1, Tpdo2,
};
use rmc_can::config::Direction;
use rmc_can::mit::{self, MitCommand, MitCommandFrame, MitCommandRaw, MitRanges, MitReply, MitReplyRaw};
use rmc_can::transport::decode_error_frame;
use rmc_can::{busload, dbc, BridgeConfig, ClassicFrame, CodecError};

/// Any classic frame: 11- or 29-bit id, 0..=8 bytes, data or remote.
fn any_frame() -> impl Strategy<Value = ClassicFrame> {
    (any::<bool>(), 0u32..0x2000_0000, prop::collection::vec(any::<u8>(), 0..=8), any::<bool>()).prop_map(
        |(ext, id, data, remote)| {
            if ext {
                let id = ExtendedId::new(id).unwrap();
                if remote {
                    ClassicFrame::new_remote(id, data.len()).unwrap()
                } else {
                    ClassicFrame::new(id, &data).unwrap()
                }
            } else {
                let id = StandardId::new((id & 0x7FF) as u16).unwrap();
                if remote {
                    ClassicFrame::new_remote(id, data.len()).unwrap()
                } else {
                    ClassicFrame::new(id, &data).unwrap()
                }
            }
        },
    )
}

/// A data frame with an 11-bit id and 0..=8 bytes (the case the decoders must judge).
fn std_frame() -> impl Strategy<Value = ClassicFrame> {
    (0u16..0x800, prop::collection::vec(any::<u8>(), 0..=8))
        .prop_map(|(id, data)| ClassicFrame::standard(id, &data).unwrap())
}

fn ak_ranges() -> impl Strategy<Value = MitRanges> {
    (0.5f64..100.0, 1.0f64..100.0, 0.5f64..100.0, 0.5f64..200.0, 1.0f64..1000.0, 0.1f64..20.0)
        .prop_map(|(p, v, t, tr, kp, kd)| MitRanges::symmetric(p, v, t, tr, kp, kd).unwrap())
}

fn node() -> impl Strategy<Value = u8> {
    1u8..=127
}

fn sdo_data() -> impl Strategy<Value = SdoData> {
    (1usize..=4, any::<[u8; 4]>()).prop_map(|(n, b)| SdoData::new(n, b).unwrap())
}

fn address() -> impl Strategy<Value = ObjectAddress> {
    (any::<u16>(), any::<u8>()).prop_map(|(i, s)| ObjectAddress::new(i, s))
}

fn drive_state() -> impl Strategy<Value = DriveState> {
    prop::sample::select(DriveState::ALL.to_vec())
}

fn within(a: f64, b: f64, step: f64) -> bool {
    (a - b).abs() <= step * (1.0 + 1e-4) + 1e-9
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    /// No decoder panics on any frame, for any node / master id; everything wrong is an Err.
    #[test]
    fn nothing_panics_on_any_frame(f in any_frame(), n in any::<u8>(), master in any::<u16>(), r in ak_ranges()) {
        let _ = Nmt::decode(&f);
        let _ = Sync::decode(&f);
        let _ = Heartbeat::decode(n, &f);
        let _ = Emcy::decode(n, &f);
        let _ = SdoRequest::decode(n, &f);
        let _ = SdoResponse::decode(n, &f);
        let _ = Rpdo1::decode(n, &f);
        let _ = Tpdo1::decode(n, &f);
        let _ = Tpdo2::decode(n, &f);
        let _ = Message::decode(&f);
        let _ = MitCommandFrame::decode(n, &f, &r);
        let _ = MitReply::decode(n, master, &f, &r);
        let _ = MitReply::peek_motor_id(master, &f);
        let _ = decode_error_frame(rmc_can::frame::raw_id(f.id()), f.data());
        if let Ok(sw) = Tpdo1::decode(n, &f) {
            let _ = sw.statusword.state();
        }
        let mut od = ObjectDictionary::cia402_drive(1, &cia_scaling(Direction::Positive, 100.0, 1000, 0));
        let _ = od.serve::<ClassicFrame>(n, &f);
    }

    /// Decoders refuse other ids with WrongId (or a typed error), wrong DLCs with WrongDlc.
    #[test]
    fn wrong_id_and_dlc_are_typed_errors(f in std_frame(), n in node()) {
        let id = f.raw_id();
        let len = f.data().len();
        let check = |expected_id: u32, dlc_ok: bool, r: Result<(), CodecError>| {
            match r {
                Ok(()) => prop_assert!(id == expected_id && dlc_ok),
                Err(CodecError::WrongId { expected, actual }) => prop_assert!(expected == expected_id && actual == id && id != expected_id),
                Err(CodecError::WrongDlc { dlc, .. }) => prop_assert!(id == expected_id && !dlc_ok && dlc == len),
                Err(CodecError::UnknownCommand { .. } | CodecError::InvalidNodeId { .. } | CodecError::FieldOutOfRange { .. }) => prop_assert!(id == expected_id && dlc_ok),
                Err(e) => prop_assert!(false, "unexpected {e}"),
            }
            Ok(())
        };
        let n32 = u32::from(n);
        check(0x200 + n32, len == 4, Rpdo1::decode(n, &f).map(|_| ()))?;
        check(0x180 + n32, len == 4, Tpdo1::decode(n, &f).map(|_| ()))?;
        check(0x280 + n32, len == 8, Tpdo2::decode(n, &f).map(|_| ()))?;
        check(0x080 + n32, len == 8, Emcy::decode(n, &f).map(|_| ()))?;
        check(0x700 + n32, len == 1, Heartbeat::decode(n, &f).map(|_| ()))?;
        check(0x600 + n32, len == 8, SdoRequest::decode(n, &f).map(|_| ()))?;
        check(0x580 + n32, len == 8, SdoResponse::decode(n, &f).map(|_| ()))?;
        check(0x000, len == 2, Nmt::decode(&f).map(|_| ()))?;
        check(0x080, len <= 1, Sync::decode(&f).map(|_| ()))?;
        check(n32, len == 8, MitCommandFrame::decode(n, &f, &MitRanges::AK80_9).map(|_| ()))?;
        match MitReply::decode(n, 0x7F, &f, &MitRanges::AK80_9) {
            Ok(_) => prop_assert!(id == 0x7F && (6..=8).contains(&len) && f.data()[0] == n),
            Err(CodecError::WrongMotorId { expected, actual }) => prop_assert!(expected == n && actual != n),
            Err(CodecError::WrongId { .. }) => prop_assert!(id != 0x7F),
            Err(CodecError::WrongDlc { .. }) => prop_assert!(!(6..=8).contains(&len)),
            Err(e) => prop_assert!(false, "unexpected {e}"),
        }
    }

    #[test]
    fn cia301_round_trips(n in node(), code in any::<u16>(), reg in any::<u8>(), vendor in any::<[u8; 5]>(),
                          cmd in prop::sample::select(vec![NmtCommand::Start, NmtCommand::Stop, NmtCommand::EnterPreOperational, NmtCommand::ResetNode, NmtCommand::ResetCommunication]),
                          target in 0u8..=127, counter in prop::option::of(1u8..=240),
                          state in prop::sample::select(vec![NodeState::BootUp, NodeState::Stopped, NodeState::Operational, NodeState::PreOperational])) {
        let m = Nmt { command: cmd, node_id: target };
        prop_assert_eq!(Nmt::decode(&m.encode::<ClassicFrame>()?)?, m);
        let s = Sync { counter };
        prop_assert_eq!(Sync::decode(&s.encode::<ClassicFrame>()?)?, s);
        let e = Emcy { node_id: n, error_code: code, error_register: reg, vendor };
        prop_assert_eq!(Emcy::decode(n, &e.encode::<ClassicFrame>()?)?, e);
        let h = Heartbeat { node_id: n, state };
        prop_assert_eq!(Heartbeat::decode(n, &h.encode::<ClassicFrame>()?)?, h);
        for msg in [Message::Emcy(e), Message::Heartbeat(h), Message::Nmt(m), Message::Sync(s)] {
            prop_assert_eq!(Message::decode(&msg.encode::<ClassicFrame>()?)?, msg);
        }
    }

    #[test]
    fn sdo_round_trips(n in node(), a in address(), d in sdo_data(), code in any::<u32>()) {
        for r in [SdoRequest::Write { address: a, data: d }, SdoRequest::Read { address: a }, SdoRequest::Abort { address: a, code: AbortCode(code) }] {
            prop_assert_eq!(SdoRequest::decode(n, &r.encode::<ClassicFrame>(n)?)?, r);
        }
        for r in [SdoResponse::WriteAck { address: a }, SdoResponse::ReadReply { address: a, data: d }, SdoResponse::Abort { address: a, code: AbortCode(code) }] {
            prop_assert_eq!(SdoResponse::decode(n, &r.encode::<ClassicFrame>(n)?)?, r);
        }
        prop_assert_eq!(SdoResponse::ReadReply { address: a, data: d }.answer_to(&SdoRequest::Read { address: a })?, Some(d));
    }

    #[test]
    fn pdo_round_trips(n in node(), cw in any::<u16>(), t in any::<i16>(), sw in any::<u16>(), p in any::<i32>(), v in any::<i32>()) {
        let r = Rpdo1 { controlword: Controlword(cw), target_torque: t };
        prop_assert_eq!(Rpdo1::decode(n, &r.encode::<ClassicFrame>(n)?)?, r);
        let r = Tpdo1 { statusword: Statusword(sw), torque_actual: t };
        prop_assert_eq!(Tpdo1::decode(n, &r.encode::<ClassicFrame>(n)?)?, r);
        let r = Tpdo2 { position_actual: p, velocity_actual: v };
        prop_assert_eq!(Tpdo2::decode(n, &r.encode::<ClassicFrame>(n)?)?, r);
        let m = Message::Tpdo2 { node_id: n, pdo: r };
        prop_assert_eq!(Message::decode(&m.encode::<ClassicFrame>()?)?, m);
    }

    /// Statusword decoding looks only at bits 0–3, 5, 6; encoding then decoding is the identity.
    #[test]
    fn statusword_masks(sw in any::<u16>(), s in drive_state(), extra in any::<u16>()) {
        let other_bits = extra & !0x006F;
        let enc = Statusword(Statusword::for_state(s).0 | other_bits);
        prop_assert_eq!(enc.state()?, s);
        if let Ok(st) = Statusword(sw).state() {
            let mask = if matches!(st, DriveState::NotReadyToSwitchOn | DriveState::SwitchOnDisabled | DriveState::FaultReactionActive | DriveState::Fault) { 0x4F } else { 0x6F };
            prop_assert_eq!(sw & mask, Statusword::for_state(st).0 & mask);
        }
    }

    /// A fault always wins; the master's controlwords reach operation enabled from any state.
    #[test]
    fn state_machine(s in drive_state(), prev in any::<u16>(), cw in any::<u16>(), ev in any::<[bool; 4]>(), stay in any::<bool>()) {
        let qs = if stay { QuickStopOption::StayInQuickStop } else { QuickStopOption::ToSwitchOnDisabled };
        let events = DriveEvents { fault: ev[0], initialised: ev[1], fault_reaction_done: ev[2], quick_stop_done: ev[3] };
        let next = drive_transition(s, Controlword(prev), Controlword(cw), events, qs);
        if events.fault {
            prop_assert!(matches!(next, DriveState::FaultReactionActive | DriveState::Fault));
        }
        if next == DriveState::OperationEnabled && s != DriveState::OperationEnabled {
            prop_assert!(!events.fault);
            prop_assert_eq!(cw & 0x8F, 0x0F, "only enable operation enters operation enabled");
        }
        // convergence
        let mut st = s;
        let mut last = Controlword(prev);
        let ok = DriveEvents { initialised: true, fault_reaction_done: true, ..DriveEvents::default() };
        for _ in 0..8 {
            if st == DriveState::OperationEnabled { break; }
            let c = master_controlword(st, last);
            st = drive_transition(st, last, c, ok, qs);
            last = c;
        }
        prop_assert_eq!(st, DriveState::OperationEnabled);
    }

    #[test]
    fn mit_raw_bytes_are_a_bijection(b in any::<[u8; 8]>(), p in any::<u16>(), v in 0u16..4096, kp in 0u16..4096, kd in 0u16..4096, t in 0u16..4096, id in any::<u8>()) {
        prop_assert_eq!(MitCommandRaw::from_bytes(&b).to_bytes(), b);
        let raw = MitCommandRaw { p, v, kp, kd, t };
        prop_assert_eq!(MitCommandRaw::from_bytes(&raw.to_bytes()), raw);
        let rr = MitReplyRaw { motor_id: id, p, v, t };
        prop_assert_eq!(MitReplyRaw::from_bytes(&rr.to_bytes()), rr);
    }

    /// decode(encode(x)) ≈ clamp(x) within one step, and never above x (truncation).
    #[test]
    fn mit_command_round_trip(r in ak_ranges(), u in prop::array::uniform5(-1.3f64..1.3), n in node()) {
        let (p, v, kp, kd, t) = (r.p, r.v, r.kp, r.kd, r.t);
        let pick = |rg: mit::Range, x: f64| rg.min + (x + 1.0) / 2.0 * (rg.max - rg.min);
        let c = MitCommand { position: pick(p, u[0]), velocity: pick(v, u[1]), kp: pick(kp, u[2]), kd: pick(kd, u[3]), torque: pick(t, u[4]) };
        let f: ClassicFrame = c.encode(n, &r)?;
        let MitCommandFrame::Command(d) = MitCommandFrame::decode(n, &f, &r)? else {
            return Err(TestCaseError::fail("a command was encoded as a mode frame"));
        };
        let clamp = |rg: mit::Range, x: f64| x.clamp(rg.min, rg.max);
        for (got, want, rg, bits) in [
            (d.position, c.position, p, mit::P_BITS),
            (d.velocity, c.velocity, v, mit::V_BITS),
            (d.kp, c.kp, kp, mit::KP_BITS),
            (d.kd, c.kd, kd, mit::KD_BITS),
            (d.torque, c.torque, t, mit::T_BITS),
        ] {
            let w = clamp(rg, want);
            // an all-maximum command with torque raw 0xFFC..0xFFE is moved off the mode frames
            let steps = if f.data()[..7] == [0xFF; 7] && bits == mit::T_BITS { 4.0 } else { 1.0 };
            prop_assert!(within(got, w, steps * rg.step(bits)), "{got} vs {w} (step {})", rg.step(bits));
            prop_assert!(got <= w + 1e-4 * rg.step(bits) + 1e-6);
        }
    }

    #[test]
    fn mit_reply_round_trip(r in ak_ranges(), u in prop::array::uniform3(-1.0f64..1.0), n in node(), master in 0u16..=0x7FF,
                            temp in prop::option::of(any::<u8>()), err in prop::option::of(any::<u8>())) {
        let pick = |rg: mit::Range, x: f64| rg.min + (x + 1.0) / 2.0 * (rg.max - rg.min);
        let rep = MitReply { motor_id: n, position: pick(r.p, u[0]), velocity: pick(r.v, u[1]), torque: pick(r.t_reply, u[2]), temperature: temp, error: err };
        let f: ClassicFrame = rep.encode(master, &r)?;
        prop_assert_eq!(f.dlc(), rep.dlc());
        let d = MitReply::decode(n, master, &f, &r)?;
        prop_assert!(within(d.position, rep.position, r.p.step(mit::P_BITS)));
        prop_assert!(within(d.velocity, rep.velocity, r.v.step(mit::V_BITS)));
        prop_assert!(within(d.torque, rep.torque, r.t_reply.step(mit::T_BITS)));
        prop_assert_eq!(d.error, err);
        prop_assert_eq!(d.temperature, if err.is_some() { Some(temp.unwrap_or(0)) } else { temp });
    }

    /// Joint-side MIT scaling composes with the codec: joint values survive within one step
    /// (scaled through the gear).
    #[test]
    fn mit_joint_round_trip(g in 0.5f64..20.0, neg in any::<bool>(), off in -500i32..500, u in prop::array::uniform3(-0.9f64..0.9)) {
        let s = mit::MitScaling { gear_ratio: g, direction: if neg { Direction::Negative } else { Direction::Positive }, offset_counts: off, max_torque_nm: 1e9, ranges: MitRanges::AK80_9 };
        let r = s.ranges;
        let q = u[0] * 10.0 / g;
        let qd = u[1] * 40.0 / g;
        let tau = u[2] * 15.0 * g;
        let rep = s.reply(3, q, qd, tau)?;
        let f: ClassicFrame = rep.encode(0x10, &r)?;
        let fb = s.feedback(&MitReply::decode(3, 0x10, &f, &r)?);
        prop_assert!(within(fb.q, q, r.p.step(mit::P_BITS) / g));
        prop_assert!(within(fb.qd, qd, r.v.step(mit::V_BITS) / g));
        prop_assert!(within(fb.tau, tau, r.t_reply.step(mit::T_BITS) * g));
    }

    /// CiA 402 unit conversions: within half a step (rounding), torque clamped, monotone.
    #[test]
    fn cia402_unit_round_trips(g in 1.0f64..200.0, rated in 10u32..10_000, neg in any::<bool>(), off in -1_000_000i32..1_000_000,
                               tau in -500.0f64..500.0, tau2 in -500.0f64..500.0, q in -20.0f64..20.0, qd in -10.0f64..10.0) {
        let d = if neg { Direction::Negative } else { Direction::Positive };
        let s = cia_scaling(d, g, rated, off);
        let pm = s.torque_to_permille(tau)?;
        let back = s.permille_to_torque(pm);
        let want = tau.clamp(-s.max_torque_nm, s.max_torque_nm);
        let sat = (d.sign() * want / s.torque_step_nm()).abs() > 32767.0;
        if !sat {
            prop_assert!((back - want).abs() <= 0.5 * s.torque_step_nm() * (1.0 + 1e-9) + 1e-12);
        }
        prop_assert!(back.abs() <= s.max_torque_nm + 0.5 * s.torque_step_nm());
        // monotone in the joint torque (in the motor direction)
        let pm2 = s.torque_to_permille(tau2)?;
        if tau <= tau2 {
            prop_assert!(d.sign() * f64::from(pm) <= d.sign() * f64::from(pm2));
        }
        if let Ok(c) = s.rad_to_counts(q) {
            prop_assert!((s.counts_to_rad(c) - q).abs() <= 0.5 * s.position_step_rad() * (1.0 + 1e-6) + 1e-12);
        }
        if let Ok(v) = s.rad_s_to_velocity_counts(qd) {
            prop_assert!((s.velocity_counts_to_rad_s(v) - qd).abs() <= 0.5 * s.velocity_step_rad_s() * (1.0 + 1e-6) + 1e-12);
        }
    }

    /// The object dictionary answers every request for the object asked, and a successful
    /// write reads back.
    #[test]
    fn object_dictionary_requests(req in prop_oneof![
        (address(), sdo_data()).prop_map(|(a, d)| SdoRequest::Write { address: a, data: d }),
        address().prop_map(|a| SdoRequest::Read { address: a }),
        (prop::sample::select(vec![0x6040u16, 0x6060, 0x6071, 0x6072, 0x1017, 0x1016, 0x6041, 0x1000]), 0u8..3, sdo_data())
            .prop_map(|(i, s, d)| SdoRequest::Write { address: ObjectAddress::new(i, s), data: d }),
    ]) {
        let mut od = ObjectDictionary::cia402_drive(5, &cia_scaling(Direction::Positive, 100.0, 1000, 0));
        let resp = od.handle(&req).expect("a response");
        prop_assert_eq!(resp.address(), req.address());
        if let (SdoRequest::Write { address, data }, SdoResponse::WriteAck { .. }) = (req, resp) {
            let back = od.read(address).map_err(|c| TestCaseError::fail(format!("{c:?}")))?;
            prop_assert_eq!(back, data);
        }
    }

    /// DBC semantics (including Motorola start bits) extract exactly the codec's MIT fields.
    #[test]
    fn dbc_describes_the_mit_layout(b in any::<[u8; 8]>()) {
        let msgs = dbc::messages(&mit_config()).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let cmd = msgs.iter().find(|m| m.name == "m_MIT_Cmd").unwrap();
        let raw = MitCommandRaw::from_bytes(&b);
        let want = [raw.p, raw.v, raw.kp, raw.kd, raw.t].map(u64::from);
        for (s, w) in cmd.signals.iter().zip(want) {
            prop_assert_eq!(s.extract_raw(&b), w, "{}", s.name);
        }
        let rep = msgs.iter().find(|m| m.name == "MIT_Reply_020").unwrap();
        let rr = MitReplyRaw::from_bytes(&[b[0], b[1], b[2], b[3], b[4], b[5]]);
        let want = [u64::from(rr.motor_id), u64::from(rr.p), u64::from(rr.v), u64::from(rr.t), u64::from(b[6]), u64::from(b[7])];
        for (s, w) in rep.signals.iter().zip(want) {
            prop_assert_eq!(s.extract_raw(&b), w, "{}", s.name);
        }
    }

    #[test]
    fn parsers_never_panic(s in ".{0,60}", t in "[a-z_=\\[\\]\" 0-9.\\n]{0,200}") {
        let _ = BridgeConfig::from_toml_str(&t);
        let _ = BridgeConfig::from_toml_str(&s);
    }

    #[test]
    fn bus_load_is_monotone(dlc in 0u8..8, a in 0u32..20, b in 0u32..20) {
        use busload::{cycle_bits, frame_bits, Stuffing};
        prop_assert!(frame_bits(dlc, Stuffing::None) < frame_bits(dlc + 1, Stuffing::None));
        prop_assert!(frame_bits(dlc, Stuffing::WorstCase) >= frame_bits(dlc, Stuffing::None));
        prop_assert!(cycle_bits(a, b, Stuffing::WorstCase) <= cycle_bits(a + 1, b, Stuffing::WorstCase));
        prop_assert!(cycle_bits(a, b, Stuffing::WorstCase) <= cycle_bits(a, b + 1, Stuffing::WorstCase));
    }
}

fn cia_scaling(direction: Direction, gear_ratio: f64, rated: u32, offset: i32) -> cia402::Cia402Scaling {
    cia402::Cia402Scaling {
        gear_ratio,
        direction,
        rated_torque_mnm: rated,
        counts_per_rad: 83443.02680376363,
        velocity_counts_per_rad_s: 8344.302680376363,
        offset_counts: offset,
        max_torque_nm: 150.0,
    }
}

fn mit_config() -> BridgeConfig {
    BridgeConfig::from_toml_str(rmc_can_fixtures::ONE_MIT_JOINT).unwrap()
}
