//! The codecs, unit conversions, state machine and object-dictionary service are
//! "Real-time: allocation-free": proven with a counting global allocator.

use rmc_can::cia402::{
    drive_transition, master_controlword, Controlword, DriveEvents, DriveState, Message, ObjectAddress,
    ObjectDictionary, QuickStopOption, Rpdo1, SdoData, SdoRequest, Statusword, Tpdo1, Tpdo2,
};
use rmc_can::mit::{MitCommand, MitCommandFrame, MitRanges, MitReply};
use rmc_can::transport::decode_error_frame;
use rmc_can::{BridgeConfig, ClassicFrame};

#[global_allocator]
static GLOBAL: rmc_test_support::Counting = rmc_test_support::Counting;
use rmc_test_support::allocations;

#[test]
fn one_control_cycle_allocates_nothing() {
    let cfg = BridgeConfig::from_toml_str(rmc_can_fixtures::PANDA_BRIDGE).unwrap();
    let cia = cfg.joints[0].cia402_scaling().unwrap();
    let mit = cfg.joints[4].mit_scaling().unwrap();
    let mut od = ObjectDictionary::cia402_drive(1, &cia);
    let sdo: ClassicFrame =
        SdoRequest::Write { address: ObjectAddress::new(0x6060, 0), data: SdoData::i8(10) }.encode(1).unwrap();
    let bad = ClassicFrame::standard(0x181, &[1, 2, 3]).unwrap();

    let n = allocations(|| {
        for k in 0..100 {
            let tau = f64::from(k) - 50.0;
            // master side, CiA 402
            let cw = master_controlword(DriveState::SwitchedOn, Controlword(0));
            let rpdo: ClassicFrame =
                Rpdo1 { controlword: cw, target_torque: cia.torque_to_permille(tau).unwrap() }.encode(1).unwrap();
            // drive side
            let Message::Rpdo1 { pdo, .. } = Message::decode(&rpdo).unwrap() else { panic!() };
            od.apply_rpdo1(&pdo);
            let st = drive_transition(
                DriveState::SwitchedOn,
                Controlword(0),
                od.controlword(),
                DriveEvents::default(),
                QuickStopOption::default(),
            );
            od.set_statusword(Statusword::typical(st));
            let t1: ClassicFrame = od.tpdo1().encode(1).unwrap();
            let t2: ClassicFrame =
                Tpdo2 { position_actual: cia.rad_to_counts(0.5).unwrap(), velocity_actual: 7 }.encode(1).unwrap();
            // master decodes feedback
            let fb = Tpdo1::decode(1, &t1).unwrap();
            assert_eq!(fb.statusword.state().unwrap(), DriveState::OperationEnabled);
            let p = Tpdo2::decode(1, &t2).unwrap();
            let _ = cia.counts_to_rad(p.position_actual) + cia.velocity_counts_to_rad_s(p.velocity_actual);
            // SDO service and a refused frame (errors do not allocate either)
            let _ = od.serve::<ClassicFrame>(1, &sdo).unwrap();
            assert!(Tpdo1::decode(1, &bad).is_err());
            // MIT both sides
            let c = mit.command(0.1, 0.0, 10.0, 0.5, tau).unwrap();
            let f: ClassicFrame = c.encode(5, &mit.ranges).unwrap();
            let MitCommandFrame::Command(_) = MitCommandFrame::decode(5, &f, &mit.ranges).unwrap() else { panic!() };
            let r: ClassicFrame = mit.reply(5, 0.1, 0.2, tau).unwrap().encode(0x7F, &mit.ranges).unwrap();
            let _ = mit.feedback(&MitReply::decode(5, 0x7F, &r, &MitRanges::AK80_9).unwrap());
            let _ = MitCommand::default().to_raw(&MitRanges::AK80_9).unwrap();
            let _ = decode_error_frame(0x2000_0040, &[0; 8]).unwrap();
        }
    });
    assert_eq!(n, 0, "{n} allocations in 100 cycles");
}
