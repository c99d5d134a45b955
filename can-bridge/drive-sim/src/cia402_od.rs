//! The simulated CiA 402 drive's object dictionary and its SDO write rules (CiA 301 §7.4.8 /
//! §7.5.2, CiA 402-2 §6–8): which objects exist, the range every writable object declares, the
//! abort code of each refusal, and the PDO communication / mapping objects with the standard
//! re-mapping procedure (CiA 301 §7.5.2.35–38).
//!
//! # Writable objects and their ranges
//!
//! A write is checked in this order: object / sub-index exists (0x06020000 / 0x06090011),
//! writable (0x06010002), length equals the type's (0x06070010), value (below).
//!
//! | object | type | default | accepted | refusal |
//! |---|---|---|---|---|
//! | 0x1006 communication cycle period, µs | u32 | 0 | 0..=1 000 000 | 0x06090031 |
//! | 0x1016:1..=2 consumer heartbeat `node << 16 \| ms` | u32 | 0 | bits 24–31 = 0, node ≤ 127; one entry per node | 0x06090030; 0x06040043 |
//! | 0x1017 producer heartbeat, ms | u16 | 0 | 0..=65535 | — |
//! | 0x1029:1 error behaviour, communication error | u8 | 1 | 0, 1, 2 | 0x06090030 |
//! | 0x1400 / 0x1800 / 0x1801 :1 COB-ID | u32 | 0x200/0x180/0x280 + node | bit 29 = 0; bits 0–10 in 0x181..=0x57F or 0x680..=0x6DF when valid; changed only while invalid (bit 31) | 0x06090030 |
//! | 0x1400 / 0x1800 / 0x1801 :2 transmission type | u8 | 1 | 1..=240 (every n-th SYNC) | 0x06090030 |
//! | 0x1600 / 0x1A00 / 0x1A01 :0 number of entries | u8 | 2 | 0..=8, only while the PDO is invalid; the entries fit 64 bits | 0x06040043; 0x06090031; 0x06040042 |
//! | 0x1600 / 0x1A00 / 0x1A01 :1..=8 entry `index << 16 \| sub << 8 \| bits` | u32 | the default mapping | only while the PDO is invalid and sub 0 = 0; a mappable object with its exact bit length (or 0) | 0x06040043; 0x06020000 / 0x06040041 |
//! | 0x6007 abort connection option | i16 | 3 | 0..=3 | 0x06090030 |
//! | 0x6040 controlword | u16 | 0 | all | — |
//! | 0x605A quick stop option | i16 | 2 | 0..=8 | 0x06090030 |
//! | 0x605B shutdown option | i16 | 0 | 0, 1 | 0x06090030 |
//! | 0x605C disable operation option | i16 | 1 | 0, 1 | 0x06090030 |
//! | 0x605E fault reaction option | i16 | 2 | 0..=4 | 0x06090030 |
//! | 0x6060 modes of operation | i8 | 0 | 10 (CST) only | 0x06090030 |
//! | 0x6071 target torque, ‰ | i16 | 0 | all (clamped to 0x6072) | — |
//! | 0x6072 max torque, ‰ | u16 | the joint's `max_torque_nm` | 0..= that | 0x06090031 |
//! | 0x6076 rated torque, mN·m | u32 | the configuration's | ≥ 1 | 0x06090032 |
//! | 0x6084 profile deceleration, counts/s² | u32 | 5 rad/s² at the joint | ≥ 1 | 0x06090032 |
//! | 0x6085 quick stop deceleration, counts/s² | u32 | 20 rad/s² at the joint | ≥ 1 | 0x06090032 |
//! | 0x6087 torque slope, ‰/s (used by the `torque-ramp` stop option only) | u32 | 10 000 | ≥ 1 | 0x06090032 |
//! | 0x60C2:1 interpolation period value | u8 | 1 | 0..=255 | — |
//! | 0x60C2:2 interpolation period index (10^index s) | i8 | −3 | −6..=0 | 0x06090031 / 0x06090032 |
//!
//! Read only: 0x1000, 0x1001, 0x1018, 0x603F, 0x6041, 0x6061, 0x6064, 0x606C, 0x6077, 0x6502
//! (CST only), every sub 0 of a record but the mapping counts.
//!
//! # PDO mapping
//!
//! Mappable into RPDO1: 0x6040 (16 bits), 0x6071 (16), 0x6072 (16). Into TPDO1/2: 0x6041 (16),
//! 0x6077 (16), 0x6064 (32), 0x606C (32), 0x6061 (8), 0x603F (16), 0x1001 (8). The procedure:
//! COB-ID with bit 31 set, sub 0 = 0, the entries, sub 0 = count, COB-ID with bit 31 clear.
//! The drive then sends and receives its PDOs with those COB-IDs and layouts (`encode_tpdo`,
//! `decode_rpdo`); the default mapping gives exactly the frames of `rmc_can::cia402::pdo`.

use embedded_can::Frame;
use rmc_can::cia402::drive_dictionary::{Access, DataType, Entry};
use rmc_can::cia402::{
    objects as obj, AbortCode, Cia402Scaling, ModeOfOperation, ObjectAddress, ObjectDictionary, SdoData,
};
use rmc_can::frame::build;
use rmc_can::CodecError;

/// Consumer heartbeat entries (0x1016 sub 1..=this).
pub const CONSUMER_ENTRIES: u8 = 2;
/// Mapping entries per PDO (sub 1..=this).
pub const MAX_MAPPED: u8 = 8;
/// Default slow down ramp (0x6084) at the joint, rad/s².
pub const DEFAULT_SLOW_DOWN_RAD_S2: f64 = 5.0;
/// Default quick stop ramp (0x6085) at the joint, rad/s².
pub const DEFAULT_QUICK_STOP_RAD_S2: f64 = 20.0;

/// Default torque slope (0x6087), ‰ of rated torque per s: rated torque in 100 ms.
pub const DEFAULT_TORQUE_SLOPE_PM_S: i64 = 10_000;

/// 0x06040042 the number and length of the objects to be mapped exceeds the PDO length.
const PDO_LENGTH_EXCEEDED: AbortCode = AbortCode(0x0604_0042);
/// 0x06040043 general parameter incompatibility.
pub const PARAMETER_INCOMPATIBLE: AbortCode = AbortCode(0x0604_0043);

/// Whether a PDO is received or sent by the drive.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Dir {
    Rx,
    Tx,
}

/// One PDO of the drive: its communication and mapping objects.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct PdoSlot {
    pub(crate) comm: u16,
    pub(crate) map: u16,
    pub(crate) dir: Dir,
}

/// RPDO1.
pub(crate) const RPDO1: PdoSlot = PdoSlot { comm: obj::RPDO1_COMM, map: obj::RPDO1_MAPPING, dir: Dir::Rx };
/// TPDO1.
pub(crate) const TPDO1: PdoSlot = PdoSlot { comm: obj::TPDO1_COMM, map: obj::TPDO1_MAPPING, dir: Dir::Tx };
/// TPDO2.
pub(crate) const TPDO2: PdoSlot = PdoSlot { comm: obj::TPDO2_COMM, map: obj::TPDO2_MAPPING, dir: Dir::Tx };
const SLOTS: [PdoSlot; 3] = [RPDO1, TPDO1, TPDO2];

const RX_MAPPABLE: [(u16, u8); 3] = [(obj::CONTROLWORD, 16), (obj::TARGET_TORQUE, 16), (obj::MAX_TORQUE, 16)];
const TX_MAPPABLE: [(u16, u8); 7] = [
    (obj::STATUSWORD, 16),
    (obj::TORQUE_ACTUAL, 16),
    (obj::POSITION_ACTUAL, 32),
    (obj::VELOCITY_ACTUAL, 32),
    (obj::MODES_OF_OPERATION_DISPLAY, 8),
    (obj::ERROR_CODE, 16),
    (obj::ERROR_REGISTER, 8),
];

/// A deceleration at the joint (rad/s²) in 0x6084/0x6085 units (velocity counts/s²).
pub(crate) fn decel_counts(s: &Cia402Scaling, rad_s2: f64) -> i64 {
    (rad_s2 * s.gear_ratio * s.velocity_counts_per_rad_s).round().clamp(1.0, f64::from(u32::MAX)) as i64
}

/// A 0x6084/0x6085 value (velocity counts/s²) at the joint, rad/s².
pub(crate) fn decel_rad_s2(s: &Cia402Scaling, counts: i64) -> f64 {
    counts as f64 / (s.gear_ratio * s.velocity_counts_per_rad_s).abs().max(f64::MIN_POSITIVE)
}

/// The dictionary of the simulated drive (see the module documentation).
pub(crate) fn dictionary(node_id: u8, s: &Cia402Scaling) -> ObjectDictionary {
    use Access::{Const, ReadOnly as Ro, ReadWrite as Rw};
    use DataType::{I16, I8, U16, U32, U8};
    let mut od = ObjectDictionary::cia402_drive(node_id, s);
    od.add(obj::ERROR_CODE, 0, "error code", U16, Ro, 0)
        .add(obj::COMMUNICATION_CYCLE_PERIOD, 0, "communication cycle period", U32, Rw, 0)
        .add(obj::CONSUMER_HEARTBEAT, 0, "consumer heartbeat entries", U8, Const, i64::from(CONSUMER_ENTRIES))
        .add(obj::ERROR_BEHAVIOUR, 0, "error behaviour entries", U8, Const, 1)
        .add(obj::ERROR_BEHAVIOUR, 1, "communication error", U8, Rw, 1)
        .add(obj::ABORT_CONNECTION_OPTION, 0, "abort connection option code", I16, Rw, 3)
        .add(obj::SHUTDOWN_OPTION, 0, "shutdown option code", I16, Rw, 0)
        .add(obj::DISABLE_OPERATION_OPTION, 0, "disable operation option code", I16, Rw, 1)
        .add(obj::FAULT_REACTION_OPTION, 0, "fault reaction option code", I16, Rw, 2)
        .add(obj::PROFILE_DECELERATION, 0, "profile deceleration", U32, Rw, decel_counts(s, DEFAULT_SLOW_DOWN_RAD_S2))
        .add(
            obj::QUICK_STOP_DECELERATION,
            0,
            "quick stop deceleration",
            U32,
            Rw,
            decel_counts(s, DEFAULT_QUICK_STOP_RAD_S2),
        )
        .add(obj::TORQUE_SLOPE, 0, "torque slope", U32, Rw, DEFAULT_TORQUE_SLOPE_PM_S)
        .add(obj::INTERPOLATION_TIME_PERIOD, 0, "interpolation time period entries", U8, Const, 2)
        .add(obj::INTERPOLATION_TIME_PERIOD, 1, "interpolation time period value", U8, Rw, 1)
        .add(obj::INTERPOLATION_TIME_PERIOD, 2, "interpolation time index", I8, Rw, -3);
    for sub in 1..=CONSUMER_ENTRIES {
        od.add(obj::CONSUMER_HEARTBEAT, sub, "consumer heartbeat time", U32, Rw, 0);
    }
    let cst = ModeOfOperation::CyclicSyncTorque.supported_bit().unwrap_or(0);
    od.add(obj::SUPPORTED_DRIVE_MODES, 0, "supported drive modes", U32, Const, i64::from(cst));
    for slot in SLOTS {
        for sub in 1..=2 {
            if let Some(e) = od.entry(ObjectAddress::new(slot.comm, sub)).copied() {
                od.insert(Entry { access: Rw, range: None, ..e });
            }
        }
        let count = od.get(slot.map, 0).unwrap_or(0);
        od.add(slot.map, 0, "mapped objects", U8, Rw, count);
        for sub in 1..=MAX_MAPPED {
            let v = od.get(slot.map, sub).unwrap_or(0);
            od.add(slot.map, sub, "mapping entry", U32, Rw, v);
        }
    }
    // Ranges are checked by `check_write` (with their specific abort codes), not by the table.
    for a in [obj::MODES_OF_OPERATION, obj::QUICK_STOP_OPTION, obj::RATED_TORQUE] {
        if let Some(e) = od.entry(ObjectAddress::new(a, 0)).copied() {
            od.insert(Entry { range: None, ..e });
        }
    }
    od
}

/// The value of an SDO download as the entry's type reads it.
fn value_of(t: DataType, data: &SdoData) -> i64 {
    match t {
        DataType::I8 | DataType::I16 | DataType::I32 => data.as_i64_signed(),
        DataType::U8 | DataType::U16 | DataType::U32 => i64::from(data.as_u32()),
    }
}

fn one_of(v: i64, allowed: &[i64]) -> Result<(), AbortCode> {
    if allowed.contains(&v) {
        Ok(())
    } else {
        Err(AbortCode::VALUE_RANGE_EXCEEDED)
    }
}

fn within(v: i64, min: i64, max: i64) -> Result<(), AbortCode> {
    if v < min {
        Err(AbortCode::VALUE_TOO_LOW)
    } else if v > max {
        Err(AbortCode::VALUE_TOO_HIGH)
    } else {
        Ok(())
    }
}

/// Checks an SDO download against access, length, the object's range and the PDO procedure.
/// `Ok(())`: [`ObjectDictionary::write`] will accept it. `max_torque_pm`: the 0x6072 bound, ‰.
pub(crate) fn check_write(
    od: &ObjectDictionary,
    address: ObjectAddress,
    data: &SdoData,
    max_torque_pm: u16,
) -> Result<(), AbortCode> {
    let Some(e) = od.entry(address) else {
        return Err(missing(od, address));
    };
    if !matches!(e.access, Access::ReadWrite | Access::WriteOnly) {
        return Err(AbortCode::READ_ONLY);
    }
    if data.len() != e.data_type.size() {
        return Err(AbortCode::LENGTH_MISMATCH);
    }
    let v = value_of(e.data_type, data);
    let (index, sub) = (address.index, address.subindex);
    if let Some(slot) = SLOTS.iter().find(|s| s.comm == index || s.map == index) {
        return check_pdo_write(od, *slot, index, sub, v);
    }
    match index {
        obj::MODES_OF_OPERATION => one_of(v, &[i64::from(ModeOfOperation::CyclicSyncTorque.code())]),
        obj::QUICK_STOP_OPTION => one_of(v, &[0, 1, 2, 3, 4, 5, 6, 7, 8]),
        obj::SHUTDOWN_OPTION | obj::DISABLE_OPERATION_OPTION => one_of(v, &[0, 1]),
        obj::FAULT_REACTION_OPTION => one_of(v, &[0, 1, 2, 3, 4]),
        obj::ABORT_CONNECTION_OPTION => one_of(v, &[0, 1, 2, 3]),
        obj::ERROR_BEHAVIOUR => one_of(v, &[0, 1, 2]),
        obj::MAX_TORQUE => within(v, 0, i64::from(max_torque_pm)),
        obj::RATED_TORQUE | obj::PROFILE_DECELERATION | obj::QUICK_STOP_DECELERATION | obj::TORQUE_SLOPE => {
            within(v, 1, i64::from(u32::MAX))
        }
        obj::COMMUNICATION_CYCLE_PERIOD => within(v, 0, 1_000_000),
        obj::INTERPOLATION_TIME_PERIOD if sub == 2 => within(v, -6, 0),
        obj::CONSUMER_HEARTBEAT => check_consumer(od, sub, v),
        _ => Ok(()),
    }
}

/// 0x1016:sub = `v`: a node id ≤ 127 in bits 16–23, bits 24–31 clear, and no second entry
/// with a time for the same node (CiA 301 §7.5.2.21: 0x06040043).
fn check_consumer(od: &ObjectDictionary, sub: u8, v: i64) -> Result<(), AbortCode> {
    let node = (v >> 16) & 0xFF;
    if v >> 24 != 0 || node > 127 {
        return Err(AbortCode::VALUE_RANGE_EXCEEDED);
    }
    let ms = v & 0xFFFF;
    let clash = (1..=CONSUMER_ENTRIES).filter(|&s| s != sub).any(|s| {
        let o = od.get(obj::CONSUMER_HEARTBEAT, s).unwrap_or(0);
        o & 0xFFFF != 0 && (o >> 16) & 0xFF == node
    });
    if ms != 0 && node != 0 && clash {
        return Err(PARAMETER_INCOMPATIBLE);
    }
    Ok(())
}

/// The COB-ID of `slot` if the PDO is valid (bit 31 clear).
pub(crate) fn cob_id(od: &ObjectDictionary, slot: PdoSlot) -> Option<u16> {
    let v = od.get(slot.comm, 1).unwrap_or(0);
    (v & i64::from(obj::PDO_COB_ID_INVALID) == 0).then_some((v & 0x7FF) as u16)
}

/// Transmission type (n: every n-th SYNC) of `slot`.
pub(crate) fn transmission_type(od: &ObjectDictionary, slot: PdoSlot) -> u8 {
    od.get(slot.comm, 2).map_or(1, |v| v.clamp(1, 240) as u8)
}

fn mappable(dir: Dir, index: u16, sub: u8) -> Option<u8> {
    let table: &[(u16, u8)] = match dir {
        Dir::Rx => &RX_MAPPABLE,
        Dir::Tx => &TX_MAPPABLE,
    };
    table.iter().find(|(i, _)| *i == index && sub == 0).map(|(_, b)| *b)
}

fn check_entry(od: &ObjectDictionary, dir: Dir, v: i64) -> Result<u32, AbortCode> {
    if v == 0 {
        return Ok(0);
    }
    let (index, sub, bits) = ((v >> 16) as u16, ((v >> 8) & 0xFF) as u8, (v & 0xFF) as u8);
    if od.entry(ObjectAddress::new(index, sub)).is_none() {
        return Err(AbortCode::OBJECT_DOES_NOT_EXIST);
    }
    match mappable(dir, index, sub) {
        Some(b) if b == bits => Ok(u32::from(bits)),
        _ => Err(AbortCode::NOT_MAPPABLE),
    }
}

fn check_pdo_write(od: &ObjectDictionary, slot: PdoSlot, index: u16, sub: u8, v: i64) -> Result<(), AbortCode> {
    let valid = cob_id(od, slot).is_some();
    if index == slot.comm {
        return match sub {
            1 => check_cob_id(od, slot, v),
            _ => within(v, 1, 240).map_err(|_| AbortCode::VALUE_RANGE_EXCEEDED),
        };
    }
    if valid {
        return Err(PARAMETER_INCOMPATIBLE); // disable the PDO first (COB-ID bit 31)
    }
    if sub == 0 {
        if v > i64::from(MAX_MAPPED) {
            return Err(AbortCode::VALUE_TOO_HIGH);
        }
        let mut bits = 0u32;
        for k in 1..=v as u8 {
            bits += check_entry(od, slot.dir, od.get(slot.map, k).unwrap_or(0))?;
        }
        return if bits > 64 { Err(PDO_LENGTH_EXCEEDED) } else { Ok(()) };
    }
    if od.get(slot.map, 0).unwrap_or(0) != 0 {
        return Err(PARAMETER_INCOMPATIBLE); // disable the mapping first (sub 0 = 0)
    }
    check_entry(od, slot.dir, v).map(|_| ())
}

/// A new COB-ID: 11-bit, in the PDO ranges when valid, and bits 0–10 changed only while the
/// PDO is invalid (CiA 301 §7.5.2.35).
fn check_cob_id(od: &ObjectDictionary, slot: PdoSlot, v: i64) -> Result<(), AbortCode> {
    if v & (1 << 29) != 0 {
        return Err(AbortCode::VALUE_RANGE_EXCEEDED);
    }
    let new_valid = v & i64::from(obj::PDO_COB_ID_INVALID) == 0;
    let id = (v & 0x7FF) as u16;
    if !new_valid {
        return Ok(());
    }
    if !matches!(id, 0x181..=0x57F | 0x680..=0x6DF) {
        return Err(AbortCode::VALUE_RANGE_EXCEEDED);
    }
    match cob_id(od, slot) {
        Some(cur) if cur != id => Err(AbortCode::VALUE_RANGE_EXCEEDED),
        _ => Ok(()),
    }
}

/// The abort code of an address that has no entry.
fn missing(od: &ObjectDictionary, address: ObjectAddress) -> AbortCode {
    if od.entries().iter().any(|e| e.address.index == address.index) {
        AbortCode::SUBINDEX_DOES_NOT_EXIST
    } else {
        AbortCode::OBJECT_DOES_NOT_EXIST
    }
}

/// The mapped `(index, sub, bytes)` of `slot`, in order (at most [`MAX_MAPPED`]).
fn mapped(od: &ObjectDictionary, slot: PdoSlot) -> impl Iterator<Item = (u16, u8, usize)> + '_ {
    let n = od.get(slot.map, 0).unwrap_or(0).clamp(0, i64::from(MAX_MAPPED)) as u8;
    (1..=n).filter_map(move |k| {
        let v = od.get(slot.map, k).unwrap_or(0);
        (v != 0).then_some(((v >> 16) as u16, ((v >> 8) & 0xFF) as u8, ((v & 0xFF) / 8) as usize))
    })
}

/// The frame of TPDO `slot` from the mapped objects (`None` while the PDO is invalid).
pub(crate) fn encode_tpdo<F: Frame>(od: &ObjectDictionary, slot: PdoSlot) -> Option<Result<F, CodecError>> {
    let id = cob_id(od, slot)?;
    let mut data = [0u8; 8];
    let mut len = 0;
    for (index, sub, bytes) in mapped(od, slot) {
        let v = od.get(index, sub).unwrap_or(0).to_le_bytes();
        let end = (len + bytes).min(8);
        data[len..end].copy_from_slice(&v[..end - len]);
        len = end;
    }
    Some(build(id, &data[..len]))
}

/// Applies a received RPDO `data` to the mapped objects; `false` (nothing applied) if its
/// length is not the mapped length.
pub(crate) fn decode_rpdo(od: &mut ObjectDictionary, slot: PdoSlot, data: &[u8]) -> bool {
    let mut fields = [(0u16, 0u8, 0usize); MAX_MAPPED as usize];
    let mut n = 0;
    let mut total = 0;
    for f in mapped(od, slot) {
        fields[n] = f;
        n += 1;
        total += f.2;
    }
    if total != data.len() {
        return false;
    }
    let mut at = 0;
    for &(index, sub, bytes) in &fields[..n] {
        let mut raw = [0u8; 8];
        raw[..bytes].copy_from_slice(&data[at..at + bytes]);
        at += bytes;
        let u = u64::from_le_bytes(raw);
        let signed = od
            .entry(ObjectAddress::new(index, sub))
            .is_some_and(|e| matches!(e.data_type, DataType::I8 | DataType::I16 | DataType::I32));
        let shift = 64 - 8 * bytes as u32;
        let v = if signed { ((u << shift) as i64) >> shift } else { u as i64 };
        od.set(index, sub, v);
    }
    true
}
