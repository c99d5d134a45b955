//! The codecs against the one declaration of every frame's bits (`rmc_can::layout`, from which
//! the DBC is generated): for random contents, each encoded field reads back from where the
//! layout puts it, a frame assembled from the layout decodes to the same contents, the DLC is
//! the layout's, and the value tables name exactly the codes the codecs write. Exact equality
//! everywhere: these are integer bit fields, nothing is rounded.

use embedded_can::Frame;
use proptest::prelude::*;
use rmc_can::cia402::{
    Controlword, Emcy, Heartbeat, Nmt, NmtCommand, NodeState, ObjectAddress, Rpdo1, SdoData, SdoRequest, SdoResponse,
    Statusword, Tpdo1, Tpdo2,
};
use rmc_can::layout::{self, Field, Layout};
use rmc_can::mit::{MitCommandRaw, MitRanges, MitReply, MitReplyRaw};
use rmc_can::ClassicFrame;

const NMT_COMMANDS: [NmtCommand; 5] = [
    NmtCommand::Start,
    NmtCommand::Stop,
    NmtCommand::EnterPreOperational,
    NmtCommand::ResetNode,
    NmtCommand::ResetCommunication,
];
const NODE_STATES: [NodeState; 4] =
    [NodeState::BootUp, NodeState::Stopped, NodeState::Operational, NodeState::PreOperational];

/// The 8 data bytes of a frame, zero-padded.
fn bytes(f: &ClassicFrame) -> [u8; 8] {
    let mut b = [0u8; 8];
    b[..f.data().len()].copy_from_slice(f.data());
    b
}

/// The value of field `f` in `data`: its raw bits, sign-extended if the field is signed.
fn value(f: &Field, data: &[u8]) -> i64 {
    let raw = f.extract(data);
    let shift = 64 - f.length;
    if f.signed {
        ((raw << shift) as i64) >> shift
    } else {
        raw as i64
    }
}

/// Checks that `frame` holds the value `values[k]` in field `k` of `layout` (with the field's
/// signedness) and has the layout's DLC.
fn holds<const N: usize>(layout: &Layout<N>, frame: &ClassicFrame, values: [i64; N]) -> Result<(), TestCaseError> {
    prop_assert_eq!(frame.data().len(), usize::from(layout.dlc));
    let d = bytes(frame);
    for (f, x) in layout.fields.iter().zip(values) {
        prop_assert_eq!(value(f, &d), x, "field {}", f.name);
    }
    Ok(())
}

/// The data bytes the layout gives for `raw` (DLC bytes).
fn assemble<const N: usize>(layout: &Layout<N>, raw: [i64; N]) -> Vec<u8> {
    let mut d = [0u8; 8];
    for (f, x) in layout.fields.iter().zip(raw) {
        f.insert(&mut d, f.raw_of(x));
    }
    d[..usize::from(layout.dlc)].to_vec()
}

fn frame(id: u16, data: &[u8]) -> ClassicFrame {
    ClassicFrame::standard(id, data).unwrap()
}

fn value_of(f: &Field, name: &str) -> Option<u32> {
    f.values.iter().find(|(_, n)| *n == name).map(|(v, _)| *v)
}

#[test]
fn value_tables_name_the_codes_the_codecs_write() {
    let cmd = &layout::NMT.fields[0];
    assert_eq!(cmd.values.len(), NMT_COMMANDS.len());
    for c in NMT_COMMANDS {
        assert_eq!(value_of(cmd, &format!("{c:?}")), Some(u32::from(c.code())));
    }
    let st = &layout::HEARTBEAT.fields[0];
    assert_eq!(st.values.len(), NODE_STATES.len());
    for s in NODE_STATES {
        assert_eq!(value_of(st, &format!("{s:?}")), Some(u32::from(s.code())));
    }
    let a = ObjectAddress::new(0x6040, 0);
    let req = &layout::SDO_REQUEST.fields[0];
    let resp = &layout::SDO_RESPONSE.fields[0];
    for len in 1..=4 {
        let data = SdoData::new(len, [1, 2, 3, 4]).unwrap();
        let w = SdoRequest::Write { address: a, data }.to_bytes()[0];
        assert_eq!(value_of(req, &format!("Write{len}")), Some(u32::from(w)));
        let r = SdoResponse::ReadReply { address: a, data }.to_bytes()[0];
        assert_eq!(value_of(resp, &format!("Reply{len}")), Some(u32::from(r)));
    }
    let code = rmc_can::cia402::AbortCode::GENERAL;
    let read = SdoRequest::Read { address: a }.to_bytes()[0];
    assert_eq!(value_of(req, "Read"), Some(u32::from(read)));
    let abort = SdoRequest::Abort { address: a, code }.to_bytes()[0];
    assert_eq!(value_of(req, "Abort"), Some(u32::from(abort)));
    let ack = SdoResponse::WriteAck { address: a }.to_bytes()[0];
    assert_eq!(value_of(resp, "WriteAck"), Some(u32::from(ack)));
    let abort = SdoResponse::Abort { address: a, code }.to_bytes()[0];
    assert_eq!(value_of(resp, "Abort"), Some(u32::from(abort)));
    assert_eq!((req.values.len(), resp.values.len()), (6, 6));
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn cia301_frames_follow_the_layout(
        c in 0usize..5, s in 0usize..4, node in 1u8..=127, all in any::<bool>(),
        code in any::<u16>(), register in any::<u8>(), vendor in any::<[u8; 5]>(),
    ) {
        let nmt = Nmt { command: NMT_COMMANDS[c], node_id: if all { 0 } else { node } };
        let f: ClassicFrame = nmt.encode().unwrap();
        holds(&layout::NMT, &f, [i64::from(nmt.command.code()), i64::from(nmt.node_id)])?;
        let back = frame(0, &assemble(&layout::NMT, [i64::from(nmt.command.code()), i64::from(nmt.node_id)]));
        prop_assert_eq!(Nmt::decode(&back).unwrap(), nmt);

        let hb = Heartbeat { node_id: node, state: NODE_STATES[s] };
        let f: ClassicFrame = hb.encode().unwrap();
        holds(&layout::HEARTBEAT, &f, [i64::from(hb.state.code())])?;
        let back = frame(0x700 + u16::from(node), &assemble(&layout::HEARTBEAT, [i64::from(hb.state.code())]));
        prop_assert_eq!(Heartbeat::decode(node, &back).unwrap(), hb);

        let emcy = Emcy { node_id: node, error_code: code, error_register: register, vendor };
        let f: ClassicFrame = emcy.encode().unwrap();
        let mut v = [0u8; 8];
        v[..5].copy_from_slice(&vendor);
        let raw = [i64::from(code), i64::from(register), u64::from_le_bytes(v) as i64];
        holds(&layout::EMCY, &f, raw)?;
        let back = frame(0x80 + u16::from(node), &assemble(&layout::EMCY, raw));
        prop_assert_eq!(Emcy::decode(node, &back).unwrap(), emcy);
    }

    #[test]
    fn pdos_follow_the_layout(
        node in 1u8..=127, cw in any::<u16>(), tq in any::<i16>(), p in any::<i32>(), v in any::<i32>(),
    ) {
        let n = u16::from(node);
        let rpdo = Rpdo1 { controlword: Controlword(cw), target_torque: tq };
        let raw = [i64::from(cw), i64::from(tq)];
        holds(&layout::RPDO1, &rpdo.encode(node).unwrap(), raw)?;
        prop_assert_eq!(Rpdo1::decode(node, &frame(0x200 + n, &assemble(&layout::RPDO1, raw))).unwrap(), rpdo);

        let tpdo1 = Tpdo1 { statusword: Statusword(cw), torque_actual: tq };
        holds(&layout::TPDO1, &tpdo1.encode(node).unwrap(), raw)?;
        prop_assert_eq!(Tpdo1::decode(node, &frame(0x180 + n, &assemble(&layout::TPDO1, raw))).unwrap(), tpdo1);

        let tpdo2 = Tpdo2 { position_actual: p, velocity_actual: v };
        let raw = [i64::from(p), i64::from(v)];
        holds(&layout::TPDO2, &tpdo2.encode(node).unwrap(), raw)?;
        prop_assert_eq!(Tpdo2::decode(node, &frame(0x280 + n, &assemble(&layout::TPDO2, raw))).unwrap(), tpdo2);
    }

    #[test]
    fn sdo_frames_follow_the_layout(
        node in 1u8..=127, index in any::<u16>(), sub in any::<u8>(), len in 1usize..=4, b in any::<[u8; 4]>(),
    ) {
        let n = u16::from(node);
        let address = ObjectAddress::new(index, sub);
        let data = SdoData::new(len, b).unwrap();
        let value = i64::from(data.as_u32());
        let req = SdoRequest::Write { address, data };
        let raw = [i64::from(req.to_bytes()[0]), i64::from(index), i64::from(sub), value];
        holds(&layout::SDO_REQUEST, &req.encode(node).unwrap(), raw)?;
        prop_assert_eq!(SdoRequest::decode(node, &frame(0x600 + n, &assemble(&layout::SDO_REQUEST, raw))).unwrap(), req);

        let resp = SdoResponse::ReadReply { address, data };
        let raw = [i64::from(resp.to_bytes()[0]), i64::from(index), i64::from(sub), value];
        holds(&layout::SDO_RESPONSE, &resp.encode(node).unwrap(), raw)?;
        prop_assert_eq!(SdoResponse::decode(node, &frame(0x580 + n, &assemble(&layout::SDO_RESPONSE, raw))).unwrap(), resp);
    }

    #[test]
    fn mit_frames_follow_the_layout(
        p in any::<u16>(), v in 0u16..0x1000, kp in 0u16..0x1000, kd in 0u16..0x1000, t in 0u16..0x1000,
        motor in 1u8..=127, temperature in any::<u8>(), error in any::<u8>(),
    ) {
        let cmd = MitCommandRaw { p, v, kp, kd, t };
        let raw = [p, v, kp, kd, t].map(i64::from);
        let f = frame(1, &cmd.to_bytes());
        holds(&layout::MIT_COMMAND, &f, raw)?;
        let mut d = [0u8; 8];
        d.copy_from_slice(&assemble(&layout::MIT_COMMAND, raw));
        prop_assert_eq!(MitCommandRaw::from_bytes(&d), cmd);

        let head = MitReplyRaw { motor_id: motor, p, v, t };
        let raw = [motor.into(), p.into(), v.into(), t.into(), temperature.into(), error.into()];
        let mut b = [0u8; 8];
        b[..6].copy_from_slice(&head.to_bytes());
        b[6] = temperature;
        b[7] = error;
        holds(&layout::MIT_REPLY, &frame(0x7F, &b), raw)?;
        let d = assemble(&layout::MIT_REPLY, raw);
        prop_assert_eq!(&d[..], &b[..]);
        let mut h = [0u8; 6];
        h.copy_from_slice(&d[..6]);
        prop_assert_eq!(MitReplyRaw::from_bytes(&h), head);
        // The reply codec puts temperature and error in bytes 6 and 7, where the layout has them.
        let r = MitRanges::AK80_9;
        let reply = MitReply { motor_id: motor, temperature: Some(temperature), error: Some(error), ..MitReply::default() };
        let f: ClassicFrame = reply.encode(0x7F, &r).unwrap();
        let e = bytes(&f);
        prop_assert_eq!(layout::MIT_REPLY.fields[4].extract(&e), u64::from(temperature));
        prop_assert_eq!(layout::MIT_REPLY.fields[5].extract(&e), u64::from(error));
        prop_assert_eq!(layout::MIT_REPLY.fields[0].extract(&e), u64::from(motor));
    }
}
