//! SDO writes to the simulated CiA 402 drive against the declared ranges of its objects: what
//! is accepted reads back, what is refused gets its CiA 301 abort code and leaves the object
//! unchanged (0x06090030 / 31 / 32 value, 0x06010002 read only, 0x06070010 length,
//! 0x06020000 / 0x06090011 no such object), for the objects a master configures.

mod common;

use common::*;
use proptest::prelude::*;
use rmc_can::cia402::{sdo, SdoData};
use rmc_drive_sim::SimOptions;

fn bench() -> Bench {
    let mut b = Bench::new(&planar2(), PLANAR_CIA, SimOptions::default());
    b.recv(0);
    b
}

/// The abort code (the 8-hex-digit number) in a refusal message of the test master.
fn code(e: &str) -> Option<u32> {
    e.match_indices("0x").find_map(|(i, _)| {
        let hex: String = e[i + 2..].chars().take_while(char::is_ascii_hexdigit).collect();
        if hex.len() == 8 {
            u32::from_str_radix(&hex, 16).ok()
        } else {
            None
        }
    })
}

fn read_i64(b: &mut Bench, index: u16, sub: u8, len: usize) -> i64 {
    let d = b.sdo_read(0, 1, index, sub).unwrap();
    assert_eq!(d.len(), len, "0x{index:04X}:{sub} length");
    let mut raw = [0u8; 8];
    raw[..len].copy_from_slice(d.bytes());
    i64::from_le_bytes(raw)
}

#[test]
fn objects_the_master_configures_read_back() {
    let mut b = bench();
    // (index, sub, value written)
    let writes: [(u16, u8, SdoData); 15] = [
        (0x6060, 0, SdoData::i8(10)),
        (0x605A, 0, SdoData::i16(6)),
        (0x605B, 0, SdoData::i16(1)),
        (0x605C, 0, SdoData::i16(1)),
        (0x605E, 0, SdoData::i16(1)),
        (0x6007, 0, SdoData::i16(1)),
        (0x1029, 1, SdoData::u8(2)),
        (0x6072, 0, SdoData::u16(500)),
        (0x1017, 0, SdoData::u16(20)),
        (0x1016, 1, SdoData::u32(sdo::heartbeat_consumer_entry(127, 60))),
        (0x1016, 2, SdoData::u32(sdo::heartbeat_consumer_entry(100, 80))),
        (0x60C2, 1, SdoData::u8(4)),
        (0x60C2, 2, SdoData::i8(-3)),
        (0x1006, 0, SdoData::u32(4000)),
        (0x6085, 0, SdoData::u32(123_456)),
    ];
    for (i, s, d) in writes {
        b.sdo_write(0, 1, i, s, d).unwrap_or_else(|e| panic!("0x{i:04X}:{s}: {e}"));
        assert_eq!(b.sdo_read(0, 1, i, s).unwrap(), d, "0x{i:04X}:{s} reads back");
    }
    assert_eq!(b.sdo_read(0, 1, 0x6061, 0).unwrap().to_i8().unwrap(), 10, "0x6061 echoes 0x6060");
    assert_eq!(b.sdo_read(0, 1, 0x6076, 0).unwrap().to_u32().unwrap(), 1000, "rated torque readable");
    assert_eq!(b.sdo_read(0, 1, 0x6502, 0).unwrap().to_u32().unwrap(), 1 << 9, "CST only");
    assert_eq!(b.sdo_read(0, 1, 0x1016, 0).unwrap().to_u8().unwrap(), 2, "two consumer entries");
    // The defaults the master may rely on.
    let mut d = bench();
    for (i, s, len, want) in [
        (0x605A, 0, 2, 2),
        (0x605B, 0, 2, 0),
        (0x605C, 0, 2, 1),
        (0x605E, 0, 2, 2),
        (0x6007, 0, 2, 3),
        (0x1029, 1, 1, 1),
        (0x60C2, 1, 1, 1),
        (0x60C2, 2, 1, 0xFD),
        (0x1006, 0, 4, 0),
        (0x6072, 0, 2, 2000), // max_torque_nm 100 N·m at 0.05 N·m per ‰
    ] {
        assert_eq!(read_i64(&mut d, i, s, len), want, "default of 0x{i:04X}:{s}");
    }
}

#[test]
fn refusals_name_what_is_wrong() {
    let mut b = bench();
    let max_pm = b.sdo_read(0, 1, 0x6072, 0).unwrap().to_u16().unwrap();
    // (index, sub, data, abort code)
    let cases: Vec<(u16, u8, SdoData, u32)> = vec![
        (0x6060, 0, SdoData::i8(8), 0x0609_0030),
        (0x6060, 0, SdoData::i8(0), 0x0609_0030),
        (0x605A, 0, SdoData::i16(9), 0x0609_0030),
        (0x605A, 0, SdoData::i16(-1), 0x0609_0030),
        (0x605B, 0, SdoData::i16(2), 0x0609_0030),
        (0x605C, 0, SdoData::i16(3), 0x0609_0030),
        (0x605E, 0, SdoData::i16(5), 0x0609_0030),
        (0x6007, 0, SdoData::i16(4), 0x0609_0030),
        (0x1029, 1, SdoData::u8(3), 0x0609_0030),
        (0x6072, 0, SdoData::u16(max_pm + 1), 0x0609_0031),
        (0x6076, 0, SdoData::u32(0), 0x0609_0032),
        (0x6085, 0, SdoData::u32(0), 0x0609_0032),
        (0x1006, 0, SdoData::u32(1_000_001), 0x0609_0031),
        (0x60C2, 2, SdoData::i8(1), 0x0609_0031),
        (0x60C2, 2, SdoData::i8(-7), 0x0609_0032),
        (0x1016, 1, SdoData::u32(0x0180_0064), 0x0609_0030), // node 0x180 > 127
        (0x6041, 0, SdoData::u16(0), 0x0601_0002),
        (0x6061, 0, SdoData::i8(10), 0x0601_0002),
        (0x6064, 0, SdoData::i32(0), 0x0601_0002),
        (0x1000, 0, SdoData::u32(0), 0x0601_0002),
        (0x6502, 0, SdoData::u32(0), 0x0601_0002),
        (0x1016, 0, SdoData::u8(1), 0x0601_0002),
        (0x6060, 0, SdoData::i16(10), 0x0607_0010),
        (0x605A, 0, SdoData::u32(2), 0x0607_0010),
        (0x1017, 0, SdoData::u8(1), 0x0607_0010),
        (0x6072, 0, SdoData::u32(10), 0x0607_0010),
        (0x2000, 0, SdoData::u8(0), 0x0602_0000),
        (0x1016, 3, SdoData::u32(0), 0x0609_0011),
    ];
    for (i, s, d, want) in cases {
        let before = b.sdo_read(0, 1, i, s).ok();
        let e = b.sdo_write(0, 1, i, s, d).expect_err(&format!("0x{i:04X}:{s} = {d:?} accepted"));
        assert_eq!(code(&e), Some(want), "0x{i:04X}:{s} = {d:?}: {e}");
        assert_eq!(b.sdo_read(0, 1, i, s).ok(), before, "0x{i:04X}:{s} unchanged");
    }
    // Two consumer entries for the same node: 0x06040043.
    b.sdo_write(0, 1, 0x1016, 1, SdoData::u32(sdo::heartbeat_consumer_entry(127, 60))).unwrap();
    let e = b.sdo_write(0, 1, 0x1016, 2, SdoData::u32(sdo::heartbeat_consumer_entry(127, 90))).unwrap_err();
    assert_eq!(code(&e), Some(0x0604_0043), "{e}");
}

/// The accepted set of each enumerated option code.
fn allowed(index: u16) -> &'static [i64] {
    match index {
        0x605A => &[0, 1, 2, 3, 4, 5, 6, 7, 8],
        0x605B | 0x605C => &[0, 1],
        0x605E => &[0, 1, 2, 3, 4],
        0x6007 => &[0, 1, 2, 3],
        _ => &[10],
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// Any value written to an option code or the mode: accepted and read back exactly when it
    /// is in the object's set, else 0x06090030 and the old value stays.
    #[test]
    fn option_codes_accept_exactly_their_set(k in 0usize..6, v in -40i16..40) {
        let index = [0x605A, 0x605B, 0x605C, 0x605E, 0x6007, 0x6060][k];
        let mut b = bench();
        let data = if index == 0x6060 { SdoData::i8(v as i8) } else { SdoData::i16(v) };
        let len = data.len();
        let before = read_i64(&mut b, index, 0, len);
        let r = b.sdo_write(0, 1, index, 0, data);
        let after = read_i64(&mut b, index, 0, len);
        let signed = |x: i64| if len == 1 { i64::from(x as i8) } else { i64::from(x as i16) };
        if allowed(index).contains(&i64::from(v)) {
            prop_assert!(r.is_ok());
            prop_assert_eq!(signed(after), i64::from(v));
        } else {
            prop_assert_eq!(code(&r.unwrap_err()), Some(0x0609_0030));
            prop_assert_eq!(after, before);
        }
    }

    /// 0x6072 max torque: 0..=the joint's max_torque_nm in ‰ accepted, above it 0x06090031.
    #[test]
    fn max_torque_up_to_the_joint_limit(v in 0u16..3000) {
        let mut b = bench();
        let max_pm = b.sdo_read(0, 1, 0x6072, 0).unwrap().to_u16().unwrap();
        let r = b.sdo_write(0, 1, 0x6072, 0, SdoData::u16(v));
        let after = b.sdo_read(0, 1, 0x6072, 0).unwrap().to_u16().unwrap();
        if v <= max_pm {
            prop_assert!(r.is_ok());
            prop_assert_eq!(after, v);
        } else {
            prop_assert_eq!(code(&r.unwrap_err()), Some(0x0609_0031));
            prop_assert_eq!(after, max_pm);
        }
    }
}
