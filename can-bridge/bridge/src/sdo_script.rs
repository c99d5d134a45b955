//! The SDO configuration of one CiA 402 drive (CiA 301 §7.2.4 expedited transfers, one request
//! outstanding per drive) as a script: every write followed by a read-back of the value, the
//! rated torque read and checked, and the PDO mappings verified — and rewritten by the CiA 301
//! §7.3.4 procedure when they differ (COB-ID bit 31 set, sub-index 0 = 0, entries, count, COB-ID
//! valid again), then read back.
//!
//! | object | value |
//! |---|---|
//! | 0x6060 modes of operation | 10 (CST), confirmed in 0x6061 |
//! | 0x6076 rated torque | read, must equal `rated_torque_mnm` |
//! | 0x6072 max torque | `max_torque_nm` in ‰ of the rated torque |
//! | 0x1017 producer heartbeat | `[master] drive_heartbeat_ms` |
//! | 0x1016:1 consumer heartbeat | `master node-id << 16 \| heartbeat_timeout_ms` |
//! | 0x605A / 0x605C / 0x605E / 0x6007 | `[safety]` quick stop / disable operation / fault reaction / abort connection option codes |
//! | 0x1029:1 error behaviour | `[safety] error_behaviour` |
//! | 0x60C2:1, :2 interpolation period | the control period as `units · 10^index` s |
//! | 0x1006 communication cycle period | the control period, µs |
//! | 0x1400/0x1600, 0x1800/0x1A00, 0x1801/0x1A01 | COB-ID, transmission type (TPDOs: 1, every SYNC), mapping |

use rmc_can::cia402::{objects as obj, pdo, sdo, Cia402Scaling, ObjectAddress, SdoData, SdoRequest, SdoResponse};
use rmc_can::{BridgeConfig, CodecError};

use crate::report::{Refusal, StartupStep};

/// What a request's answer must be.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Expect {
    /// A write acknowledgement.
    Ack,
    /// A read reply with this value (sign-extended when `signed`).
    Value {
        /// The value.
        value: i64,
        /// Read as a signed integer of the reply's length.
        signed: bool,
    },
}

/// The PDOs whose mapping is verified.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum PdoGroup {
    Rpdo1 = 0,
    Tpdo1 = 1,
    Tpdo2 = 2,
}

/// One transfer of the script.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SdoOp {
    /// The step (for errors).
    pub step: StartupStep,
    /// The request.
    pub request: SdoRequest,
    /// Its expected answer.
    pub expect: Expect,
    /// A verification of this PDO: a mismatch rewrites it instead of failing.
    pub verifies: Option<PdoGroup>,
}

/// The script of one drive and where it is.
#[derive(Debug, Clone)]
pub(crate) struct SdoClient {
    node: u8,
    ops: Vec<SdoOp>,
    next: usize,
    outstanding: Option<(usize, u64)>,
    remapped: [bool; 3],
}

fn address(index: u16, subindex: u8) -> ObjectAddress {
    ObjectAddress::new(index, subindex)
}

fn what_of(index: u16) -> &'static str {
    match index {
        obj::MODES_OF_OPERATION => "modes of operation",
        obj::MODES_OF_OPERATION_DISPLAY => "modes of operation display",
        obj::RATED_TORQUE => "motor rated torque",
        obj::MAX_TORQUE => "max torque",
        obj::PRODUCER_HEARTBEAT => "producer heartbeat time",
        obj::CONSUMER_HEARTBEAT => "consumer heartbeat time",
        obj::QUICK_STOP_OPTION => "quick stop option code",
        DISABLE_OPERATION_OPTION => "disable operation option code",
        FAULT_REACTION_OPTION => "fault reaction option code",
        ABORT_CONNECTION_OPTION => "abort connection option code",
        ERROR_BEHAVIOUR => "error behaviour",
        INTERPOLATION_PERIOD => "interpolation time period",
        CYCLE_PERIOD => "communication cycle period",
        obj::RPDO1_COMM | obj::TPDO1_COMM | obj::TPDO2_COMM => "PDO communication parameter",
        obj::RPDO1_MAPPING | obj::TPDO1_MAPPING | obj::TPDO2_MAPPING => "PDO mapping",
        _ => "object",
    }
}

/// 0x605C disable operation option code (CiA 402).
pub const DISABLE_OPERATION_OPTION: u16 = 0x605C;
/// 0x605E fault reaction option code (CiA 402).
pub const FAULT_REACTION_OPTION: u16 = 0x605E;
/// 0x6007 abort connection option code (CiA 402).
pub const ABORT_CONNECTION_OPTION: u16 = 0x6007;
/// 0x1029 error behaviour (CiA 301); sub-index 1: communication error.
pub const ERROR_BEHAVIOUR: u16 = 0x1029;
/// 0x60C2 interpolation time period (CiA 402): sub 1 units, sub 2 index (period = units · 10^index s).
pub const INTERPOLATION_PERIOD: u16 = 0x60C2;
/// 0x1006 communication cycle period (CiA 301), µs.
pub const CYCLE_PERIOD: u16 = 0x1006;

/// The control period `period_ns` as 0x60C2 `(units, index)`: exact when some `units ≤ 255` and
/// `index ∈ −3..=−6` give it, otherwise the nearest in 0.1 ms (or 1 ms) steps.
#[must_use]
pub fn interpolation_period(period_ns: u64) -> (u8, i8) {
    for index in [-3i8, -4, -5, -6] {
        let unit_ns = 10u64.pow(u32::from((9 + index) as u8));
        if period_ns.is_multiple_of(unit_ns) && period_ns / unit_ns <= 255 && period_ns / unit_ns > 0 {
            return ((period_ns / unit_ns) as u8, index);
        }
    }
    let tenths = (period_ns as f64 / 1e5).round();
    if (1.0..=255.0).contains(&tenths) {
        (tenths as u8, -4)
    } else {
        ((period_ns as f64 / 1e6).round().clamp(1.0, 255.0) as u8, -3)
    }
}

impl SdoOp {
    fn write(index: u16, subindex: u8, data: SdoData) -> Self {
        let object = address(index, subindex);
        Self {
            step: StartupStep::Sdo { object, what: what_of(index), write: true },
            request: SdoRequest::Write { address: object, data },
            expect: Expect::Ack,
            verifies: None,
        }
    }

    fn read(index: u16, subindex: u8, value: i64, signed: bool) -> Self {
        let object = address(index, subindex);
        Self {
            step: StartupStep::Sdo { object, what: what_of(index), write: false },
            request: SdoRequest::Read { address: object },
            expect: Expect::Value { value, signed },
            verifies: None,
        }
    }

    fn verify(mut self, g: PdoGroup) -> Self {
        self.verifies = Some(g);
        self
    }
}

/// A write and the read-back of the same value (from `read_index`).
fn write_read(ops: &mut Vec<SdoOp>, index: u16, subindex: u8, data: SdoData, signed: bool) {
    ops.push(SdoOp::write(index, subindex, data));
    let value = if signed { data.as_i64_signed() } else { i64::from(data.as_u32()) };
    ops.push(SdoOp::read(index, subindex, value, signed));
}

struct PdoSpec {
    group: PdoGroup,
    comm: u16,
    map: u16,
    cob: u32,
    entries: [u32; 2],
    transmission: Option<u8>,
}

fn pdo_specs(node: u8) -> [PdoSpec; 3] {
    let n = u32::from(node);
    [
        PdoSpec {
            group: PdoGroup::Rpdo1,
            comm: obj::RPDO1_COMM,
            map: obj::RPDO1_MAPPING,
            cob: u32::from(pdo::RPDO1_BASE) + n,
            entries: pdo::RPDO1_MAPPING,
            transmission: None,
        },
        PdoSpec {
            group: PdoGroup::Tpdo1,
            comm: obj::TPDO1_COMM,
            map: obj::TPDO1_MAPPING,
            cob: u32::from(pdo::TPDO1_BASE) + n,
            entries: pdo::TPDO1_MAPPING,
            transmission: Some(pdo::TRANSMISSION_TYPE),
        },
        PdoSpec {
            group: PdoGroup::Tpdo2,
            comm: obj::TPDO2_COMM,
            map: obj::TPDO2_MAPPING,
            cob: u32::from(pdo::TPDO2_BASE) + n,
            entries: pdo::TPDO2_MAPPING,
            transmission: Some(pdo::TRANSMISSION_TYPE),
        },
    ]
}

/// The verification of one PDO: COB-ID valid, transmission type, mapping count and entries.
fn verify_ops(s: &PdoSpec, ops: &mut Vec<SdoOp>) {
    ops.push(SdoOp::read(s.comm, 1, i64::from(s.cob), false).verify(s.group));
    if let Some(t) = s.transmission {
        ops.push(SdoOp::read(s.comm, 2, i64::from(t), false).verify(s.group));
    }
    ops.push(SdoOp::read(s.map, 0, s.entries.len() as i64, false).verify(s.group));
    for (k, e) in s.entries.iter().enumerate() {
        ops.push(SdoOp::read(s.map, k as u8 + 1, i64::from(*e), false).verify(s.group));
    }
}

/// The rewrite of one PDO (CiA 301 §7.3.4): invalidate, clear the count, entries, count, valid
/// COB-ID; each write read back.
fn remap_ops(s: &PdoSpec) -> Vec<SdoOp> {
    let mut ops = Vec::new();
    ops.push(SdoOp::write(s.comm, 1, SdoData::u32(s.cob | 0x8000_0000)));
    write_read(&mut ops, s.map, 0, SdoData::u8(0), false);
    for (k, e) in s.entries.iter().enumerate() {
        write_read(&mut ops, s.map, k as u8 + 1, SdoData::u32(*e), false);
    }
    write_read(&mut ops, s.map, 0, SdoData::u8(s.entries.len() as u8), false);
    if let Some(t) = s.transmission {
        write_read(&mut ops, s.comm, 2, SdoData::u8(t), false);
    }
    write_read(&mut ops, s.comm, 1, SdoData::u32(s.cob), false);
    ops
}

impl SdoClient {
    /// The script of drive `node` with `scaling` under `cfg`.
    pub fn new(node: u8, scaling: &Cia402Scaling, cfg: &BridgeConfig) -> Self {
        let s = &cfg.safety;
        let m = &cfg.master;
        let mut ops = Vec::with_capacity(64);
        ops.push(SdoOp::write(obj::MODES_OF_OPERATION, 0, SdoData::i8(10)));
        ops.push(SdoOp::read(obj::MODES_OF_OPERATION_DISPLAY, 0, 10, true));
        ops.push(SdoOp::read(obj::RATED_TORQUE, 0, i64::from(scaling.rated_torque_mnm), false));
        write_read(&mut ops, obj::MAX_TORQUE, 0, SdoData::u16(scaling.max_torque_permille()), false);
        write_read(&mut ops, obj::PRODUCER_HEARTBEAT, 0, SdoData::u16(m.drive_heartbeat_ms()), false);
        let consumer = sdo::heartbeat_consumer_entry(m.node_id, m.heartbeat_consumer_ms());
        write_read(&mut ops, obj::CONSUMER_HEARTBEAT, 1, SdoData::u32(consumer), false);
        write_read(&mut ops, obj::QUICK_STOP_OPTION, 0, SdoData::i16(s.quick_stop_option), true);
        write_read(&mut ops, DISABLE_OPERATION_OPTION, 0, SdoData::i16(s.disable_operation_option), true);
        write_read(&mut ops, FAULT_REACTION_OPTION, 0, SdoData::i16(s.fault_reaction_option), true);
        write_read(&mut ops, ABORT_CONNECTION_OPTION, 0, SdoData::i16(s.abort_connection_option), true);
        write_read(&mut ops, ERROR_BEHAVIOUR, 1, SdoData::u8(s.error_behaviour), false);
        let (units, index) = interpolation_period(m.period_ns());
        write_read(&mut ops, INTERPOLATION_PERIOD, 1, SdoData::u8(units), false);
        write_read(&mut ops, INTERPOLATION_PERIOD, 2, SdoData::i8(index), true);
        let us = u32::try_from((m.period_ns() + 500) / 1000).unwrap_or(u32::MAX);
        write_read(&mut ops, CYCLE_PERIOD, 0, SdoData::u32(us), false);
        for spec in pdo_specs(node) {
            verify_ops(&spec, &mut ops);
        }
        Self { node, ops, next: 0, outstanding: None, remapped: [false; 3] }
    }

    /// Whether every transfer succeeded.
    pub fn done(&self) -> bool {
        self.outstanding.is_none() && self.next >= self.ops.len()
    }

    /// Whether PDO `g` was rewritten.
    #[cfg(test)]
    pub fn remapped(&self, g: PdoGroup) -> bool {
        self.remapped[g as usize]
    }

    /// The next request to send, if none is outstanding; it must be answered by `deadline_ns`.
    pub fn next_request(&mut self, deadline_ns: u64) -> Option<SdoRequest> {
        if self.outstanding.is_some() || self.next >= self.ops.len() {
            return None;
        }
        let i = self.next;
        self.next += 1;
        self.outstanding = Some((i, deadline_ns));
        Some(self.ops[i].request)
    }

    /// The deadline of the outstanding request.
    pub fn deadline_ns(&self) -> Option<u64> {
        self.outstanding.map(|(_, d)| d)
    }

    /// The outstanding request's step if its deadline has passed at `now_ns`.
    pub fn timed_out(&self, now_ns: u64) -> Option<StartupStep> {
        match self.outstanding {
            Some((i, d)) if now_ns >= d => Some(self.ops[i].step),
            _ => None,
        }
    }

    /// An SDO response of this drive. Responses that answer no outstanding request are ignored
    /// (`Ok(false)`); a wrong answer is the step and the refusal.
    pub fn on_response(&mut self, response: &SdoResponse) -> Result<bool, (StartupStep, Refusal)> {
        let Some((i, _)) = self.outstanding else {
            return Ok(false);
        };
        let op = self.ops[i];
        let answer = match response.answer_to(&op.request) {
            Ok(a) => a,
            Err(CodecError::SdoAbort { code, .. }) => return Err((op.step, Refusal::SdoAbort { code: code.0 })),
            Err(_) => return Ok(false), // an answer to another request: not ours
        };
        self.outstanding = None;
        let actual = match (op.expect, answer) {
            (Expect::Ack, None) => return Ok(true),
            (Expect::Value { signed, .. }, Some(d)) => {
                if signed {
                    d.as_i64_signed()
                } else {
                    i64::from(d.as_u32())
                }
            }
            (Expect::Ack, Some(_)) | (Expect::Value { .. }, None) => {
                return Err((op.step, Refusal::Mismatch { expected: 0, actual: -1 }));
            }
        };
        let Expect::Value { value, .. } = op.expect else { return Ok(true) };
        if actual == value {
            return Ok(true);
        }
        match op.verifies {
            Some(g) if !self.remapped[g as usize] => {
                self.rewrite(g);
                Ok(true)
            }
            _ => Err((op.step, Refusal::Mismatch { expected: value, actual })),
        }
    }

    /// Skips the rest of PDO `g`'s verification and inserts its rewrite (start-up only: allocates).
    fn rewrite(&mut self, g: PdoGroup) {
        self.remapped[g as usize] = true;
        while self.next < self.ops.len() && self.ops[self.next].verifies == Some(g) {
            self.next += 1;
        }
        let spec = pdo_specs(self.node).into_iter().find(|s| s.group == g);
        if let Some(spec) = spec {
            let at = self.next;
            self.ops.splice(at..at, remap_ops(&spec));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    /// A server that accepts every write, answers every read from its table, and logs writes.
    struct Server {
        od: BTreeMap<(u16, u8), u32>,
        writes: Vec<(u16, u8, u32)>,
    }

    impl Server {
        fn answer(&mut self, req: &SdoRequest) -> SdoResponse {
            match *req {
                SdoRequest::Write { address, data } => {
                    self.od.insert((address.index, address.subindex), data.as_u32());
                    self.writes.push((address.index, address.subindex, data.as_u32()));
                    SdoResponse::WriteAck { address }
                }
                SdoRequest::Read { address } => {
                    let v = self.od.get(&(address.index, address.subindex)).copied().unwrap_or(0);
                    // the reply's length as the object's: 1 byte for counts, the rest by value range
                    let data = match address.index {
                        obj::MODES_OF_OPERATION_DISPLAY => SdoData::i8(v as i8),
                        INTERPOLATION_PERIOD if address.subindex == 2 => SdoData::i8(v as i8),
                        obj::QUICK_STOP_OPTION
                        | DISABLE_OPERATION_OPTION
                        | FAULT_REACTION_OPTION
                        | ABORT_CONNECTION_OPTION => SdoData::i16(v as i16),
                        _ => SdoData::u32(v),
                    };
                    SdoResponse::ReadReply { address, data }
                }
                SdoRequest::Abort { address, code } => SdoResponse::Abort { address, code },
            }
        }
    }

    fn config() -> (BridgeConfig, Cia402Scaling) {
        let cfg = BridgeConfig::from_toml_str(rmc_can_fixtures::PLANAR_CIA).unwrap();
        let s = cfg.joints[0].cia402_scaling().unwrap();
        (cfg, s)
    }

    fn run(client: &mut SdoClient, server: &mut Server) -> Result<(), (StartupStep, Refusal)> {
        for _ in 0..1000 {
            if client.done() {
                return Ok(());
            }
            let req = client.next_request(1).unwrap();
            let resp = server.answer(&req);
            assert!(client.on_response(&resp)?, "{req:?} not answered");
        }
        panic!("script did not end");
    }

    fn default_server(node: u8, s: &Cia402Scaling) -> Server {
        let mut od = BTreeMap::new();
        od.insert((obj::RATED_TORQUE, 0), s.rated_torque_mnm);
        for spec in pdo_specs(node) {
            od.insert((spec.comm, 1), spec.cob);
            od.insert((spec.comm, 2), 1);
            od.insert((spec.map, 0), 2);
            od.insert((spec.map, 1), spec.entries[0]);
            od.insert((spec.map, 2), spec.entries[1]);
        }
        // 0x6060 written, 0x6061 echoes it
        Server { od, writes: Vec::new() }
    }

    #[test]
    fn every_write_is_read_back_and_a_matching_mapping_is_left_alone() {
        let (cfg, s) = config();
        let mut client = SdoClient::new(1, &s, &cfg);
        let mut server = default_server(1, &s);
        server.od.insert((obj::MODES_OF_OPERATION_DISPLAY, 0), 10);
        run(&mut client, &mut server).unwrap();
        assert!(!client.remapped(PdoGroup::Tpdo2));
        // every write is followed by a read of the same object (0x6060 by 0x6061)
        let mut writes = 0;
        for op in client.ops.windows(2) {
            if let SdoRequest::Write { address, .. } = op[0].request {
                writes += 1;
                let expected = if address.index == obj::MODES_OF_OPERATION {
                    ObjectAddress::new(obj::MODES_OF_OPERATION_DISPLAY, 0)
                } else {
                    address
                };
                assert!(matches!(op[1].request, SdoRequest::Read { address } if address == expected), "{op:?}");
            }
        }
        assert_eq!(writes, 12); // 0x6060, 0x6072, 0x1017, 0x1016:1, 4 option codes, 0x1029:1, 0x60C2:1/2, 0x1006
                                // the configured values reached the server
        let consumer = sdo::heartbeat_consumer_entry(127, 300);
        assert_eq!(server.od[&(obj::CONSUMER_HEARTBEAT, 1)], consumer);
        assert_eq!(server.od[&(obj::PRODUCER_HEARTBEAT, 0)], 100);
        assert_eq!(server.od[&(CYCLE_PERIOD, 0)], 1000);
        assert_eq!(server.od[&(obj::QUICK_STOP_OPTION, 0)], 2);
        assert_eq!(server.od[&(ABORT_CONNECTION_OPTION, 0)], 3);
        assert!(server.writes.iter().all(|w| w.0 != obj::TPDO2_MAPPING));
    }

    #[test]
    fn a_different_mapping_is_rewritten_by_the_standard_procedure() {
        let (cfg, s) = config();
        let mut client = SdoClient::new(1, &s, &cfg);
        let mut server = default_server(1, &s);
        server.od.insert((obj::MODES_OF_OPERATION_DISPLAY, 0), 10);
        // TPDO2 with its two entries swapped
        server.od.insert((obj::TPDO2_MAPPING, 1), pdo::TPDO2_MAPPING[1]);
        server.od.insert((obj::TPDO2_MAPPING, 2), pdo::TPDO2_MAPPING[0]);
        run(&mut client, &mut server).unwrap();
        assert!(client.remapped(PdoGroup::Tpdo2) && !client.remapped(PdoGroup::Tpdo1));
        let w: Vec<(u16, u8, u32)> =
            server.writes.iter().copied().filter(|w| w.0 == obj::TPDO2_COMM || w.0 == obj::TPDO2_MAPPING).collect();
        let cob = 0x281;
        assert_eq!(
            w,
            vec![
                (obj::TPDO2_COMM, 1, cob | 0x8000_0000),
                (obj::TPDO2_MAPPING, 0, 0),
                (obj::TPDO2_MAPPING, 1, pdo::TPDO2_MAPPING[0]),
                (obj::TPDO2_MAPPING, 2, pdo::TPDO2_MAPPING[1]),
                (obj::TPDO2_MAPPING, 0, 2),
                (obj::TPDO2_COMM, 2, 1),
                (obj::TPDO2_COMM, 1, cob),
            ]
        );
        assert_eq!(server.od[&(obj::TPDO2_MAPPING, 1)], pdo::TPDO2_MAPPING[0]);
    }

    #[test]
    fn a_wrong_value_is_a_mismatch_naming_the_object() {
        let (cfg, s) = config();
        let mut client = SdoClient::new(1, &s, &cfg);
        let mut server = default_server(1, &s);
        server.od.insert((obj::MODES_OF_OPERATION_DISPLAY, 0), 10);
        server.od.insert((obj::RATED_TORQUE, 0), 999);
        let (step, refusal) = run(&mut client, &mut server).unwrap_err();
        assert!(step.to_string().contains("0x6076"), "{step}");
        assert_eq!(refusal, Refusal::Mismatch { expected: 1000, actual: 999 });
        // an abort is named with its code
        let mut client = SdoClient::new(1, &s, &cfg);
        let req = client.next_request(1).unwrap();
        let abort = SdoResponse::Abort { address: req.address(), code: rmc_can::cia402::AbortCode(0x0609_0030) };
        let (step, refusal) = client.on_response(&abort).unwrap_err();
        assert!(step.to_string().contains("0x6060"));
        assert_eq!(refusal, Refusal::SdoAbort { code: 0x0609_0030 });
        // a timeout is found at the deadline, not before
        let mut client = SdoClient::new(1, &s, &cfg);
        client.next_request(100).unwrap();
        assert!(client.timed_out(99).is_none() && client.timed_out(100).is_some());
    }

    #[test]
    fn interpolation_periods() {
        assert_eq!(interpolation_period(1_000_000), (1, -3));
        assert_eq!(interpolation_period(4_000_000), (4, -3));
        assert_eq!(interpolation_period(500_000), (5, -4));
        assert_eq!(interpolation_period(2_000_000), (2, -3));
        assert_eq!(interpolation_period(250_000), (25, -5));
        // 3 kHz: 333 333 ns has no exact form: nearest 0.1 ms step
        assert_eq!(interpolation_period(333_333), (3, -4));
    }
}
