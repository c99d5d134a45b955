//! PDO communication and mapping objects of the simulated CiA 402 drive: the default mapping
//! (the codecs' frames), the CiA 301 re-mapping procedure and its refusals, the new COB-IDs and
//! layouts in use afterwards, transmission types, and malformed or unknown frames ignored and
//! counted.

mod common;

use common::*;
use rmc_can::cia402::{pdo, NmtCommand, SdoData};
use rmc_can::frame::raw_id;
use rmc_can::ClassicFrame;
use rmc_drive_sim::SimOptions;

fn bench() -> Bench {
    let mut b = Bench::new(&planar2(), PLANAR_CIA, SimOptions::default());
    b.recv(0);
    b
}

/// An SDO write to node 1 with the object's type: u8 for a mapping's sub 0 and a
/// communication object's transmission type (sub 2), u32 otherwise.
fn w(b: &mut Bench, index: u16, sub: u8, v: u32) -> Result<(), String> {
    let mapping = matches!(index, 0x1600 | 0x1A00 | 0x1A01);
    let d = if (mapping && sub == 0) || (!mapping && sub == 2) { SdoData::u8(v as u8) } else { SdoData::u32(v) };
    b.sdo_write(0, 1, index, sub, d)
}

#[test]
fn default_mapping_is_the_codecs() {
    let mut b = bench();
    for (comm, map, base, entries) in [
        (0x1400u16, 0x1600u16, pdo::RPDO1_BASE, pdo::RPDO1_MAPPING),
        (0x1800, 0x1A00, pdo::TPDO1_BASE, pdo::TPDO1_MAPPING),
        (0x1801, 0x1A01, pdo::TPDO2_BASE, pdo::TPDO2_MAPPING),
    ] {
        assert_eq!(b.sdo_read(0, 1, comm, 1).unwrap().to_u32().unwrap(), u32::from(base) + 1);
        assert_eq!(b.sdo_read(0, 1, comm, 2).unwrap().to_u8().unwrap(), 1, "synchronous, every SYNC");
        assert_eq!(b.sdo_read(0, 1, map, 0).unwrap().to_u8().unwrap(), 2);
        for (k, e) in entries.iter().enumerate() {
            assert_eq!(b.sdo_read(0, 1, map, k as u8 + 1).unwrap().to_u32().unwrap(), *e);
        }
    }
    b.enable(0, &[1]);
    let f = b.cycle(0, &[(1, 0x0F, 0)]);
    assert_eq!(f.with_id(0x181)[0].data().len(), 4);
    assert!(f.tpdo1(1).is_some() && f.tpdo2(1).is_some(), "decoded by the codecs");
}

#[test]
fn remapping_by_the_standard_procedure() {
    let mut b = bench();
    let status_pos = [0x6041_0010u32, 0x6064_0020];
    // While the PDO is valid nothing of its mapping may change.
    assert!(w(&mut b, 0x1A00, 1, status_pos[0]).unwrap_err().contains("0x06040043"));
    assert!(w(&mut b, 0x1A00, 0, 0).unwrap_err().contains("0x06040043"));
    // 1. PDO invalid (bit 31).
    w(&mut b, 0x1800, 1, 0x8000_0181).unwrap();
    // Entries only with sub 0 = 0.
    assert!(w(&mut b, 0x1A00, 1, status_pos[0]).unwrap_err().contains("0x06040043"));
    // 2. sub 0 = 0.
    w(&mut b, 0x1A00, 0, 0).unwrap();
    // 3. entries; what cannot be mapped is refused.
    for (bad, code) in [
        (0x6040_0010u32, "0x06040041"), // an RPDO object in a TPDO
        (0x6064_0010, "0x06040041"),    // wrong bit length
        (0x2000_0008, "0x06020000"),    // no such object
    ] {
        let e = w(&mut b, 0x1A00, 1, bad).unwrap_err();
        assert!(e.contains(code), "0x{bad:08X}: {e}");
    }
    w(&mut b, 0x1A00, 1, status_pos[0]).unwrap();
    w(&mut b, 0x1A00, 2, status_pos[1]).unwrap();
    w(&mut b, 0x1A00, 3, 0x606C_0020).unwrap();
    assert!(w(&mut b, 0x1A00, 0, 3).unwrap_err().contains("0x06040042"), "80 bits do not fit");
    assert!(w(&mut b, 0x1A00, 0, 9).unwrap_err().contains("0x06090031"));
    // 4. count; 5. valid with a new COB-ID.
    w(&mut b, 0x1A00, 0, 2).unwrap();
    assert!(w(&mut b, 0x1800, 1, 0x0000_0601).unwrap_err().contains("0x06090030"), "an SDO COB-ID");
    assert!(w(&mut b, 0x1800, 1, 0x2000_0191).unwrap_err().contains("0x06090030"), "29-bit");
    w(&mut b, 0x1800, 1, 0x0000_0191).unwrap();
    assert!(w(&mut b, 0x1800, 1, 0x0000_0192).unwrap_err().contains("0x06090030"), "changed while valid");
    for (k, e) in status_pos.iter().enumerate() {
        assert_eq!(b.sdo_read(0, 1, 0x1A00, k as u8 + 1).unwrap().to_u32().unwrap(), *e, "read back");
    }
    // In use: statusword + position on 0x191, nothing on 0x181.
    b.sdo_write(0, 1, 0x6060, 0, SdoData::i8(10)).unwrap();
    b.nmt(0, NmtCommand::Start, 1);
    for cw in [0x06, 0x07, 0x0F] {
        b.cycle(0, &[(1, cw, 0)]);
    }
    let f = b.cycle(0, &[(1, 0x0F, 0)]);
    assert!(f.with_id(0x181).is_empty());
    let t = f.with_id(0x191);
    assert_eq!(t.len(), 1);
    let d = t[0].data();
    assert_eq!(d.len(), 6);
    assert_eq!(seen(rmc_can::cia402::Statusword(u16::from_le_bytes([d[0], d[1]]))), Seen::Enabled);
    let pos = i32::from_le_bytes([d[2], d[3], d[4], d[5]]);
    assert_eq!(pos, f.tpdo2(1).unwrap().position_actual, "the same position as TPDO2");
    // Reset communication restores the default mapping.
    b.nmt(0, NmtCommand::ResetCommunication, 1);
    assert_eq!(b.sdo_read(0, 1, 0x1800, 1).unwrap().to_u32().unwrap(), 0x181);
    assert_eq!(b.sdo_read(0, 1, 0x1A00, 2).unwrap().to_u32().unwrap(), pdo::TPDO1_MAPPING[1]);
}

#[test]
fn remapped_rpdo_and_transmission_type() {
    let mut b = bench();
    w(&mut b, 0x1400, 1, 0x8000_0201).unwrap();
    w(&mut b, 0x1600, 0, 0).unwrap();
    assert!(w(&mut b, 0x1600, 1, 0x6041_0010).unwrap_err().contains("0x06040041"), "statusword is not received");
    w(&mut b, 0x1600, 1, 0x6040_0010).unwrap();
    w(&mut b, 0x1600, 0, 1).unwrap();
    w(&mut b, 0x1400, 1, 0x0000_0221).unwrap();
    // TPDO2 every 2nd SYNC.
    w(&mut b, 0x1801, 2, 2).unwrap();
    assert!(w(&mut b, 0x1801, 2, 0).unwrap_err().contains("0x06090030"));
    b.sdo_write(0, 1, 0x6060, 0, SdoData::i8(10)).unwrap();
    b.nmt(0, NmtCommand::Start, 1);
    let ignored = b.sim.ignored_frames();
    let mut states = Vec::new();
    let mut tpdo2 = Vec::new();
    for cw in [0x06u16, 0x07, 0x0F, 0x0F] {
        // The old COB-ID and a 4-byte frame on the new one are not used (and counted).
        b.send(0, ClassicFrame::standard(0x201, &[0x0F, 0, 0, 0]).unwrap());
        b.send(0, ClassicFrame::standard(0x221, &[0x0F, 0, 0, 0]).unwrap());
        b.send(0, ClassicFrame::standard(0x221, &cw.to_le_bytes()).unwrap());
        b.sync(0);
        let f = b.recv(0);
        states.push(seen(f.tpdo1(1).unwrap().statusword));
        tpdo2.push(f.tpdo2(1).is_some());
    }
    assert_eq!(states, vec![Seen::Ready, Seen::SwitchedOn, Seen::Enabled, Seen::Enabled]);
    assert_eq!(tpdo2, vec![false, true, false, true], "every 2nd SYNC");
    assert_eq!(b.sim.ignored_frames() - ignored, 8, "2 unused frames per cycle");
}

#[test]
fn malformed_and_unknown_frames_are_ignored_and_counted() {
    let mut b = bench();
    b.enable(0, &[1, 2]);
    let n0 = b.sim.ignored_frames();
    for (id, data) in [
        (0x201u16, &[0x00u8, 0, 0][..]),  // RPDO1 too short
        (0x201, &[0x00, 0, 0, 0, 0][..]), // too long
        (0x3FF, &[1, 2][..]),             // nobody's COB-ID
        (0x601, &[0x40, 0x41][..]),       // SDO request of 2 bytes
        (0x77F, &[0x05, 0][..]),          // heartbeat of 2 bytes
        (0x000, &[0x01][..]),             // NMT of 1 byte
    ] {
        b.send(0, ClassicFrame::standard(id, data).unwrap());
    }
    assert_eq!(b.sim.ignored_frames() - n0, 6);
    let f = b.cycle(0, &[]);
    assert_eq!(seen(f.tpdo1(1).unwrap().statusword), Seen::Enabled, "the short RPDO did not disable node 1");
    assert!(f.0.iter().all(|fr| raw_id(fr.id()) != 0x581), "no SDO answer to the malformed request");
}

/// One SDO download to node 1: an object of the PDO / configuration set, any sub-index 0..=9,
/// any value, 1, 2 or 4 bytes.
fn write_strategy() -> impl proptest::strategy::Strategy<Value = (u16, u8, u32, usize)> {
    use proptest::prelude::*;
    let index = prop::sample::select(vec![
        0x1400u16, 0x1600, 0x1800, 0x1A00, 0x1801, 0x1A01, 0x1016, 0x6060, 0x605A, 0x6072, 0x60C2,
    ]);
    (index, 0u8..10, any::<u32>(), prop::sample::select(vec![1usize, 2, 4]))
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 64, ..Default::default() })]

    /// Whatever sequence of SDO writes (most refused) the drive gets: every write is answered,
    /// the PDOs it sends are at most 8 bytes on a valid COB-ID, and a refused write changed
    /// nothing it reads back.
    #[test]
    fn arbitrary_sdo_writes_keep_the_pdos_consistent(writes in proptest::collection::vec(write_strategy(), 1..60)) {
        let mut b = bench();
        b.sdo_write(0, 1, 0x6060, 0, SdoData::i8(10)).unwrap();
        b.nmt(0, NmtCommand::Start, 1);
        for (index, sub, v, len) in writes {
            let d = SdoData::new(len, v.to_le_bytes()).unwrap();
            let before = b.sdo_read(0, 1, index, sub).ok();
            match b.sdo_write(0, 1, index, sub, d) {
                Ok(()) => {}
                Err(e) => {
                    proptest::prop_assert!(e.contains("0x0"), "an abort code: {}", e);
                    proptest::prop_assert_eq!(b.sdo_read(0, 1, index, sub).ok(), before);
                }
            }
            b.sync(0);
            for f in b.recv(0).0 {
                let id = raw_id(f.id());
                proptest::prop_assert!(f.data().len() <= 8);
                proptest::prop_assert!(id != 0 && id <= 0x7FF);
            }
        }
    }
}
