//! A master and simulated drives built from the codecs, object dictionary and state machine,
//! talking over the in-memory bus: boot-up, NMT, SDO configuration, the CiA 402 enable
//! sequence, cyclic CST exchange, a fault with EMCY and its reset; and an MIT motor session.

use std::time::Duration;

use rmc_can::cia402::{
    objects, sdo, Cia402Scaling, Controlword, DriveEvents, DriveState, DriveStateMachine, Emcy, Heartbeat, Message,
    ModeOfOperation, Nmt, NmtCommand, NodeState, ObjectAddress, ObjectDictionary, Rpdo1, SdoData, SdoRequest,
    SdoResponse, Statusword, Sync,
};
use rmc_can::mit::{MitCommandFrame, MitReply, MitSpecial};
use rmc_can::transport::{Event, Filter, MemoryBus, MemoryEndpoint, Transport};
use rmc_can::{BridgeConfig, ClassicFrame};

/// A minimal CiA 402 drive: NMT state, object dictionary, power state machine.
struct Drive {
    node: u8,
    nmt: NodeState,
    od: ObjectDictionary,
    sm: DriveStateMachine,
    fault: bool,
    bus: MemoryEndpoint,
}

impl Drive {
    fn new(node: u8, s: &Cia402Scaling, bus: &MemoryBus) -> Self {
        let mut d = Self {
            node,
            nmt: NodeState::BootUp,
            od: ObjectDictionary::cia402_drive(node, s),
            sm: DriveStateMachine::default(),
            fault: false,
            bus: bus.endpoint().unwrap(),
        };
        let boot: ClassicFrame = Heartbeat { node_id: node, state: NodeState::BootUp }.encode().unwrap();
        d.bus.send(&boot).unwrap();
        d.nmt = d.nmt.after_boot();
        d
    }

    /// Handles everything queued; on SYNC runs one drive cycle and sends its TPDOs.
    fn poll(&mut self) {
        while let Some(Event::Frame { frame, .. }) = self.bus.receive(Duration::ZERO).unwrap() {
            match Message::decode(&frame) {
                Ok(Message::Nmt(n)) if n.addresses(self.node) => self.nmt = self.nmt.on_command(n.command),
                Ok(Message::SdoRequest { node_id, .. }) if node_id == self.node && self.nmt.sdo_active() => {
                    if let Some(resp) = self.od.serve::<ClassicFrame>(self.node, &frame).unwrap() {
                        self.bus.send(&resp).unwrap();
                    }
                }
                Ok(Message::Rpdo1 { node_id, pdo }) if node_id == self.node && self.nmt.pdo_active() => {
                    self.od.apply_rpdo1(&pdo)
                }
                Ok(Message::Sync(_)) if self.nmt.pdo_active() => self.cycle(),
                _ => {}
            }
        }
    }

    fn cycle(&mut self) {
        let before = self.sm.state;
        let events =
            DriveEvents { fault: self.fault, initialised: true, fault_reaction_done: true, quick_stop_done: true };
        let st = self.sm.step(self.od.controlword(), events);
        if st == DriveState::FaultReactionActive && before != st {
            let e: ClassicFrame =
                Emcy { node_id: self.node, error_code: Emcy::OVER_CURRENT, error_register: 0x03, vendor: [0; 5] }
                    .encode()
                    .unwrap();
            self.bus.send(&e).unwrap();
        }
        if before == DriveState::Fault && st == DriveState::SwitchOnDisabled {
            let e: ClassicFrame =
                Emcy { node_id: self.node, error_code: Emcy::ERROR_RESET, error_register: 0, vendor: [0; 5] }
                    .encode()
                    .unwrap();
            self.bus.send(&e).unwrap();
        }
        self.od.set_statusword(Statusword::typical(st));
        let mode = self.od.get(objects::MODES_OF_OPERATION, 0).unwrap();
        self.od.set(objects::MODES_OF_OPERATION_DISPLAY, 0, mode);
        // torque actual follows the target in operation enabled
        let tq = if st.torque_enabled() { i64::from(self.od.target_torque()) } else { 0 };
        self.od.set(objects::TORQUE_ACTUAL, 0, tq);
        let t1: ClassicFrame = self.od.tpdo1().encode(self.node).unwrap();
        let t2: ClassicFrame = self.od.tpdo2().encode(self.node).unwrap();
        self.bus.send(&t1).unwrap();
        self.bus.send(&t2).unwrap();
    }
}

fn recv_all(ep: &mut MemoryEndpoint) -> Vec<ClassicFrame> {
    let mut v = Vec::new();
    while let Some(e) = ep.receive(Duration::ZERO).unwrap() {
        if let Event::Frame { frame, .. } = e {
            v.push(frame);
        }
    }
    v
}

fn sdo_transfer(master: &mut MemoryEndpoint, drive: &mut Drive, req: SdoRequest) -> rmc_can::Result<Option<SdoData>> {
    let f: ClassicFrame = req.encode(drive.node)?;
    master.send(&f)?;
    drive.poll();
    let frames = recv_all(master);
    let resp = frames.iter().find_map(|f| SdoResponse::decode(drive.node, f).ok()).expect("an SDO response");
    Ok(resp.answer_to(&req)?)
}

#[test]
fn cia402_master_and_drive_session() {
    let cfg = BridgeConfig::from_toml_str(rmc_can_fixtures::PANDA_BRIDGE).unwrap();
    let joint = &cfg.joints[1]; // panda_joint2: direction −1, offset
    let s = joint.cia402_scaling().unwrap();
    let bus = MemoryBus::new();
    let mut master = bus.endpoint().unwrap();
    let mut drive = Drive::new(joint.node_id, &s, &bus);

    // Boot-up seen by the master.
    let boot = recv_all(&mut master);
    assert_eq!(Heartbeat::decode(2, &boot[0]).unwrap().state, NodeState::BootUp);

    // SDO configuration in pre-operational.
    let w = |i, sub, d| SdoRequest::Write { address: ObjectAddress::new(i, sub), data: d };
    assert_eq!(
        sdo_transfer(&mut master, &mut drive, w(0x6060, 0, SdoData::i8(ModeOfOperation::CyclicSyncTorque.code())))
            .unwrap(),
        None
    );
    assert_eq!(
        sdo_transfer(&mut master, &mut drive, w(0x1017, 0, SdoData::u16(cfg.master.heartbeat_ms))).unwrap(),
        None
    );
    let consumer = sdo::heartbeat_consumer_entry(cfg.master.node_id, 3 * cfg.master.heartbeat_ms);
    assert_eq!(sdo_transfer(&mut master, &mut drive, w(0x1016, 1, SdoData::u32(consumer))).unwrap(), None);
    let e = sdo_transfer(&mut master, &mut drive, w(0x6060, 0, SdoData::i8(1))).unwrap_err();
    assert!(
        matches!(
            e,
            rmc_can::Error::Codec(rmc_can::CodecError::SdoAbort {
                code: rmc_can::cia402::AbortCode::VALUE_RANGE_EXCEEDED,
                ..
            })
        ),
        "{e}"
    );
    let e = sdo_transfer(&mut master, &mut drive, w(0x6041, 0, SdoData::u16(0))).unwrap_err();
    assert!(
        matches!(
            e,
            rmc_can::Error::Codec(rmc_can::CodecError::SdoAbort { code: rmc_can::cia402::AbortCode::READ_ONLY, .. })
        ),
        "{e}"
    );
    let rated = sdo_transfer(&mut master, &mut drive, SdoRequest::Read { address: ObjectAddress::new(0x6076, 0) })
        .unwrap()
        .unwrap();
    assert_eq!(rated.to_u32().unwrap(), 450);

    // NMT start all.
    master.send(&Nmt { command: NmtCommand::Start, node_id: 0 }.encode::<ClassicFrame>().unwrap()).unwrap();
    drive.poll();
    assert_eq!(drive.nmt, NodeState::Operational);

    // Cyclic exchange: SYNC + RPDO1 each cycle, drive answers TPDO1/TPDO2.
    let mut cw = Controlword(0);
    let mut state = DriveState::NotReadyToSwitchOn;
    let tau = 30.0; // N·m at the joint
    let mut measured = 0.0;
    let mut emcy = Vec::new();
    for cycle in 0..40 {
        if cycle == 15 {
            drive.fault = true;
        }
        if cycle == 18 {
            drive.fault = false;
        }
        cw = rmc_can::cia402::master_controlword(state, cw);
        let rpdo: ClassicFrame =
            Rpdo1 { controlword: cw, target_torque: s.torque_to_permille(tau).unwrap() }.encode(2).unwrap();
        master.send(&rpdo).unwrap();
        master.send(&Sync::default().encode::<ClassicFrame>().unwrap()).unwrap();
        drive.poll();
        for f in recv_all(&mut master) {
            match Message::decode(&f).unwrap() {
                Message::Tpdo1 { node_id: 2, pdo } => {
                    state = pdo.statusword.state().unwrap();
                    measured = s.permille_to_torque(pdo.torque_actual);
                }
                Message::Emcy(e) => emcy.push((cycle, e.error_code)),
                _ => {}
            }
        }
        if cycle == 10 || cycle == 39 {
            assert_eq!(state, DriveState::OperationEnabled, "cycle {cycle}");
            assert!((measured - tau).abs() <= s.torque_step_nm(), "{measured}");
        }
        if cycle == 16 {
            assert_eq!(state, DriveState::Fault);
        }
    }
    assert_eq!(emcy.first(), Some(&(15, Emcy::OVER_CURRENT)));
    assert!(emcy.iter().any(|&(c, code)| c > 18 && code == Emcy::ERROR_RESET), "{emcy:?}");
    assert_eq!(drive.od.get(objects::MODES_OF_OPERATION_DISPLAY, 0), Some(10));
}

#[test]
fn mit_session_with_shared_master_id() {
    let cfg = BridgeConfig::from_toml_str(rmc_can_fixtures::PANDA_BRIDGE).unwrap();
    let j5 = cfg.joint("panda_joint5").unwrap();
    let j6 = cfg.joint("panda_joint6").unwrap();
    let master_id = j5.mit_master_id().unwrap();
    let bus = MemoryBus::new();
    let mut master = bus.endpoint().unwrap();
    master.set_filters(&[Filter::exact(master_id)]).unwrap();
    let mut motors: Vec<(u8, rmc_can::mit::MitScaling, MemoryEndpoint, bool)> = [j5, j6]
        .iter()
        .map(|j| {
            let mut ep = bus.endpoint().unwrap();
            ep.set_filters(&[Filter::exact(u16::from(j.node_id))]).unwrap();
            (j.node_id, j.mit_scaling().unwrap(), ep, false)
        })
        .collect();

    for (id, _, _, _) in &motors {
        master.send(&MitSpecial::EnterMotorMode.encode::<ClassicFrame>(*id).unwrap()).unwrap();
    }
    let taus = [3.0, -2.5];
    for (k, (id, s, _, _)) in motors.iter().enumerate() {
        master.send(&s.torque_command(taus[k]).unwrap().encode::<ClassicFrame>(*id, &s.ranges).unwrap()).unwrap();
    }
    // Each motor: mode frames switch it on, commands are answered with a reply.
    for (id, s, ep, enabled) in &mut motors {
        while let Some(Event::Frame { frame, .. }) = ep.receive(Duration::ZERO).unwrap() {
            match MitCommandFrame::decode(*id, &frame, &s.ranges).unwrap() {
                MitCommandFrame::Special(MitSpecial::EnterMotorMode) => *enabled = true,
                MitCommandFrame::Special(_) => {}
                MitCommandFrame::Command(c) => {
                    assert!(*enabled);
                    let r = MitReply {
                        motor_id: *id,
                        position: 0.3,
                        velocity: 0.0,
                        torque: c.torque,
                        temperature: Some(30),
                        error: Some(0),
                    };
                    ep.send(&r.encode::<ClassicFrame>(master_id, &s.ranges).unwrap()).unwrap();
                }
            }
        }
    }
    let replies = recv_all(&mut master);
    assert_eq!(replies.len(), 2);
    for f in replies {
        let id = MitReply::peek_motor_id(master_id, &f).unwrap();
        let k = motors.iter().position(|m| m.0 == id).unwrap();
        let s = &motors[k].1;
        let fb = s.feedback(&MitReply::decode(id, master_id, &f, &s.ranges).unwrap());
        assert!((fb.tau - taus[k]).abs() <= 2.0 * s.ranges.t.step(12), "{} vs {}", fb.tau, taus[k]);
    }
}
