//! A drive's object dictionary: what an SDO server (the drive side of CiA 301) holds and
//! answers SDO requests from — typed entries, access rights, value ranges, CiA 301 abort codes.
//! The simulated drives of `rmc-drive-sim` and the test drives use it; a master does not (it is
//! an SDO client: [`super::sdo`]). The indices themselves are named in [`super::objects`].
//!
//! The dictionary is built once (allocating); [`ObjectDictionary::read`],
//! [`ObjectDictionary::write`], [`ObjectDictionary::handle`] and [`ObjectDictionary::serve`] do
//! not allocate. Abort codes: 0x06020000 object does not exist, 0x06090011 subindex does not
//! exist, 0x06010001 write only, 0x06010002 read only, 0x06070010 length mismatch, 0x06090030
//! value range exceeded.

use embedded_can::Frame;

use super::objects::{self as obj, ModeOfOperation};
use super::pdo;
use super::sdo::{AbortCode, ObjectAddress, SdoData, SdoRequest, SdoResponse};
use super::state::{Controlword, Statusword};
use super::units::Cia402Scaling;
use crate::error::CodecError;
use crate::frame::{check_node_id, expect};

/// Data type of an entry.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum DataType {
    /// UNSIGNED8.
    U8,
    /// INTEGER8.
    I8,
    /// UNSIGNED16.
    U16,
    /// INTEGER16.
    I16,
    /// UNSIGNED32.
    U32,
    /// INTEGER32.
    I32,
}

impl DataType {
    /// Size in bytes.
    #[must_use]
    pub const fn size(self) -> usize {
        match self {
            Self::U8 | Self::I8 => 1,
            Self::U16 | Self::I16 => 2,
            Self::U32 | Self::I32 => 4,
        }
    }

    /// Range of the type.
    #[must_use]
    pub const fn bounds(self) -> (i64, i64) {
        match self {
            Self::U8 => (0, u8::MAX as i64),
            Self::I8 => (i8::MIN as i64, i8::MAX as i64),
            Self::U16 => (0, u16::MAX as i64),
            Self::I16 => (i16::MIN as i64, i16::MAX as i64),
            Self::U32 => (0, u32::MAX as i64),
            Self::I32 => (i32::MIN as i64, i32::MAX as i64),
        }
    }

    const fn signed(self) -> bool {
        matches!(self, Self::I8 | Self::I16 | Self::I32)
    }

    fn encode(self, value: i64) -> SdoData {
        match self {
            Self::U8 | Self::I8 => SdoData::u8(value as u8),
            Self::U16 | Self::I16 => SdoData::u16(value as u16),
            Self::U32 | Self::I32 => SdoData::u32(value as u32),
        }
    }

    fn decode(self, data: &SdoData) -> i64 {
        if self.signed() {
            data.as_i64_signed()
        } else {
            i64::from(data.as_u32())
        }
    }
}

/// Access rights of an entry over SDO.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Access {
    /// Read only (the device may change it).
    ReadOnly,
    /// Write only.
    WriteOnly,
    /// Read and write.
    ReadWrite,
    /// Constant.
    Const,
}

impl Access {
    const fn readable(self) -> bool {
        !matches!(self, Self::WriteOnly)
    }
    const fn writable(self) -> bool {
        matches!(self, Self::WriteOnly | Self::ReadWrite)
    }
}

/// One object dictionary entry.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Entry {
    /// Where it lives.
    pub address: ObjectAddress,
    /// Its type.
    pub data_type: DataType,
    /// Its SDO access rights.
    pub access: Access,
    /// Allowed values for SDO writes (inclusive); the type's range if `None`.
    pub range: Option<(i64, i64)>,
    /// Current value (in the type's range).
    pub value: i64,
    /// Short name.
    pub name: &'static str,
}

/// An object dictionary: entries sorted by address.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct ObjectDictionary {
    entries: Vec<Entry>,
}

impl ObjectDictionary {
    /// An empty dictionary.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds (or replaces) an entry. Allocates.
    pub fn insert(&mut self, entry: Entry) {
        match self.entries.binary_search_by_key(&entry.address, |e| e.address) {
            Ok(i) => self.entries[i] = entry,
            Err(i) => self.entries.insert(i, entry),
        }
    }

    /// Adds an entry from its parts. Allocates.
    pub fn add(
        &mut self,
        index: u16,
        subindex: u8,
        name: &'static str,
        data_type: DataType,
        access: Access,
        value: i64,
    ) -> &mut Self {
        self.insert(Entry {
            address: ObjectAddress::new(index, subindex),
            data_type,
            access,
            range: None,
            value,
            name,
        });
        self
    }

    /// Restricts SDO writes of an existing entry to `min..=max`.
    pub fn set_range(&mut self, index: u16, subindex: u8, min: i64, max: i64) -> &mut Self {
        if let Some(e) = self.entry_mut(ObjectAddress::new(index, subindex)) {
            e.range = Some((min, max));
        }
        self
    }

    /// All entries, sorted by address.
    #[must_use]
    pub fn entries(&self) -> &[Entry] {
        &self.entries
    }

    /// The entry at `address`.
    #[must_use]
    pub fn entry(&self, address: ObjectAddress) -> Option<&Entry> {
        self.entries.binary_search_by_key(&address, |e| e.address).ok().map(|i| &self.entries[i])
    }

    fn entry_mut(&mut self, address: ObjectAddress) -> Option<&mut Entry> {
        match self.entries.binary_search_by_key(&address, |e| e.address) {
            Ok(i) => Some(&mut self.entries[i]),
            Err(_) => None,
        }
    }

    fn locate(&self, address: ObjectAddress) -> Result<usize, AbortCode> {
        self.entries.binary_search_by_key(&address, |e| e.address).map_err(|_| {
            if self.entries.iter().any(|e| e.address.index == address.index) {
                AbortCode::SUBINDEX_DOES_NOT_EXIST
            } else {
                AbortCode::OBJECT_DOES_NOT_EXIST
            }
        })
    }

    /// SDO read (upload) with access rights.
    pub fn read(&self, address: ObjectAddress) -> Result<SdoData, AbortCode> {
        let e = &self.entries[self.locate(address)?];
        if !e.access.readable() {
            return Err(AbortCode::WRITE_ONLY);
        }
        Ok(e.data_type.encode(e.value))
    }

    /// SDO write (download) with access rights, length and range checks.
    pub fn write(&mut self, address: ObjectAddress, data: SdoData) -> Result<(), AbortCode> {
        let i = self.locate(address)?;
        let e = &mut self.entries[i];
        if !e.access.writable() {
            return Err(AbortCode::READ_ONLY);
        }
        if data.len() != e.data_type.size() {
            return Err(AbortCode::LENGTH_MISMATCH);
        }
        let v = e.data_type.decode(&data);
        let (min, max) = e.range.unwrap_or(e.data_type.bounds());
        if v < min || v > max {
            return Err(AbortCode::VALUE_RANGE_EXCEEDED);
        }
        e.value = v;
        Ok(())
    }

    /// Serves one request: the response to send, or `None` for a client abort.
    pub fn handle(&mut self, request: &SdoRequest) -> Option<SdoResponse> {
        match *request {
            SdoRequest::Read { address } => Some(match self.read(address) {
                Ok(data) => SdoResponse::ReadReply { address, data },
                Err(code) => SdoResponse::Abort { address, code },
            }),
            SdoRequest::Write { address, data } => Some(match self.write(address, data) {
                Ok(()) => SdoResponse::WriteAck { address },
                Err(code) => SdoResponse::Abort { address, code },
            }),
            SdoRequest::Abort { .. } => None,
        }
    }

    /// Serves an SDO request frame addressed to `node_id`: decodes it, answers it, encodes the
    /// response. A request with an unsupported command byte (segmented/block transfer) is
    /// answered with abort 0x05040001; a frame that is no SDO request of this node is an error.
    pub fn serve<F: Frame>(&mut self, node_id: u8, frame: &F) -> Result<Option<F>, CodecError> {
        let n = check_node_id(node_id)?;
        let response = match SdoRequest::decode(n, frame) {
            Ok(req) => self.handle(&req),
            Err(CodecError::UnknownCommand { .. }) => {
                let d = expect(frame, super::sdo::REQUEST_BASE + u16::from(n), 8, 8)?;
                Some(SdoResponse::Abort {
                    address: ObjectAddress::new(u16::from_le_bytes([d[1], d[2]]), d[3]),
                    code: AbortCode::INVALID_COMMAND,
                })
            }
            Err(e) => return Err(e),
        };
        response.map(|r| r.encode(n)).transpose()
    }

    /// Device-side read of a value (no access check); `None` if the entry does not exist.
    #[must_use]
    pub fn get(&self, index: u16, subindex: u8) -> Option<i64> {
        self.entry(ObjectAddress::new(index, subindex)).map(|e| e.value)
    }

    /// Device-side write of a value (no access or range check, but clipped to the type's
    /// range); returns `false` if the entry does not exist.
    pub fn set(&mut self, index: u16, subindex: u8, value: i64) -> bool {
        match self.entry_mut(ObjectAddress::new(index, subindex)) {
            Some(e) => {
                let (lo, hi) = e.data_type.bounds();
                e.value = value.clamp(lo, hi);
                true
            }
            None => false,
        }
    }

    fn get_or(&self, index: u16, default: i64) -> i64 {
        self.get(index, 0).unwrap_or(default)
    }

    /// Controlword 0x6040.
    #[must_use]
    pub fn controlword(&self) -> Controlword {
        Controlword(self.get_or(obj::CONTROLWORD, 0) as u16)
    }
    /// Sets the statusword 0x6041 (device side).
    pub fn set_statusword(&mut self, sw: Statusword) {
        self.set(obj::STATUSWORD, 0, i64::from(sw.0));
    }
    /// Target torque 0x6071, ‰.
    #[must_use]
    pub fn target_torque(&self) -> i16 {
        self.get_or(obj::TARGET_TORQUE, 0) as i16
    }
    /// Modes of operation 0x6060.
    pub fn mode_of_operation(&self) -> Result<ModeOfOperation, CodecError> {
        ModeOfOperation::from_code(self.get_or(obj::MODES_OF_OPERATION, 0) as i8)
    }
    /// Producer heartbeat time 0x1017, ms (0 = off).
    #[must_use]
    pub fn heartbeat_producer_ms(&self) -> u16 {
        self.get_or(obj::PRODUCER_HEARTBEAT, 0) as u16
    }

    /// Applies a received RPDO1 to the mapped objects (controlword, target torque).
    pub fn apply_rpdo1(&mut self, rpdo: &pdo::Rpdo1) {
        self.set(obj::CONTROLWORD, 0, i64::from(rpdo.controlword.0));
        self.set(obj::TARGET_TORQUE, 0, i64::from(rpdo.target_torque));
    }

    /// TPDO1 from the mapped objects (statusword, torque actual).
    #[must_use]
    pub fn tpdo1(&self) -> pdo::Tpdo1 {
        pdo::Tpdo1 {
            statusword: Statusword(self.get_or(obj::STATUSWORD, 0) as u16),
            torque_actual: self.get_or(obj::TORQUE_ACTUAL, 0) as i16,
        }
    }

    /// TPDO2 from the mapped objects (position and velocity actual).
    #[must_use]
    pub fn tpdo2(&self) -> pdo::Tpdo2 {
        pdo::Tpdo2 {
            position_actual: self.get_or(obj::POSITION_ACTUAL, 0) as i32,
            velocity_actual: self.get_or(obj::VELOCITY_ACTUAL, 0) as i32,
        }
    }

    /// The dictionary of a CiA 402 servo drive with the default CST PDO mapping: device type,
    /// error register, heartbeat producer/consumer, identity, PDO communication and mapping
    /// parameters (read only: the mapping is static), controlword, statusword, quick stop option,
    /// modes of operation (CSP/CSV/CST accepted), position/velocity/torque actual, target torque,
    /// max torque and rated torque, supported drive modes.
    #[must_use]
    pub fn cia402_drive(node_id: u8, scaling: &Cia402Scaling) -> Self {
        use Access::{Const, ReadOnly as Ro, ReadWrite as Rw};
        use DataType::{I16, I32, I8, U16, U32, U8};
        let n = u32::from(node_id);
        let mut od = Self::new();
        od.add(obj::DEVICE_TYPE, 0, "device type", U32, Const, i64::from(obj::DEVICE_TYPE_SERVO))
            .add(obj::ERROR_REGISTER, 0, "error register", U8, Ro, 0)
            .add(obj::CONSUMER_HEARTBEAT, 0, "consumer heartbeat entries", U8, Const, 1)
            .add(obj::CONSUMER_HEARTBEAT, 1, "consumer heartbeat time 1", U32, Rw, 0)
            .add(obj::PRODUCER_HEARTBEAT, 0, "producer heartbeat time", U16, Rw, 0)
            .add(obj::IDENTITY, 0, "identity entries", U8, Const, 4)
            .add(obj::IDENTITY, 1, "vendor id", U32, Const, 0)
            .add(obj::IDENTITY, 2, "product code", U32, Const, 0x0402)
            .add(obj::IDENTITY, 3, "revision", U32, Const, 1)
            .add(obj::IDENTITY, 4, "serial number", U32, Const, i64::from(n));
        let comm = [
            (obj::RPDO1_COMM, pdo::RPDO1_BASE),
            (obj::TPDO1_COMM, pdo::TPDO1_BASE),
            (obj::TPDO2_COMM, pdo::TPDO2_BASE),
        ];
        for (index, base) in comm {
            od.add(index, 0, "PDO communication entries", U8, Const, 2)
                .add(index, 1, "COB-ID", U32, Ro, i64::from(u32::from(base) + n))
                .add(index, 2, "transmission type", U8, Ro, i64::from(pdo::TRANSMISSION_TYPE));
        }
        let maps = [
            (obj::RPDO1_MAPPING, pdo::RPDO1_MAPPING),
            (obj::TPDO1_MAPPING, pdo::TPDO1_MAPPING),
            (obj::TPDO2_MAPPING, pdo::TPDO2_MAPPING),
        ];
        for (index, entries) in maps {
            od.add(index, 0, "mapped objects", U8, Ro, entries.len() as i64);
            for (k, &m) in entries.iter().enumerate() {
                od.add(index, k as u8 + 1, "mapping entry", U32, Ro, i64::from(m));
            }
        }
        od.add(obj::CONTROLWORD, 0, "controlword", U16, Rw, 0)
            .add(obj::STATUSWORD, 0, "statusword", U16, Ro, 0)
            .add(obj::QUICK_STOP_OPTION, 0, "quick stop option code", I16, Rw, 2)
            .add(obj::MODES_OF_OPERATION, 0, "modes of operation", I8, Rw, 0)
            .add(obj::MODES_OF_OPERATION_DISPLAY, 0, "modes of operation display", I8, Ro, 0)
            .add(obj::POSITION_ACTUAL, 0, "position actual value", I32, Ro, 0)
            .add(obj::VELOCITY_ACTUAL, 0, "velocity actual value", I32, Ro, 0)
            .add(obj::TARGET_TORQUE, 0, "target torque", I16, Rw, 0)
            .add(obj::MAX_TORQUE, 0, "max torque", U16, Rw, i64::from(scaling.max_torque_permille()))
            .add(obj::RATED_TORQUE, 0, "motor rated torque", U32, Rw, i64::from(scaling.rated_torque_mnm))
            .add(obj::TORQUE_ACTUAL, 0, "torque actual value", I16, Ro, 0);
        let supported = [
            ModeOfOperation::CyclicSyncPosition,
            ModeOfOperation::CyclicSyncVelocity,
            ModeOfOperation::CyclicSyncTorque,
        ]
        .iter()
        .filter_map(|m| m.supported_bit())
        .fold(0u32, |a, b| a | b);
        od.add(obj::SUPPORTED_DRIVE_MODES, 0, "supported drive modes", U32, Const, i64::from(supported));
        od.set_range(obj::MODES_OF_OPERATION, 0, 8, 10).set_range(obj::QUICK_STOP_OPTION, 0, 0, 8).set_range(
            obj::RATED_TORQUE,
            0,
            1,
            i64::from(u32::MAX),
        );
        od
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::direction::Direction;
    use crate::frame::ClassicFrame;

    fn od() -> ObjectDictionary {
        let s = Cia402Scaling {
            gear_ratio: 100.0,
            direction: Direction::Positive,
            rated_torque_mnm: 1000,
            counts_per_rad: 20000.0,
            velocity_counts_per_rad_s: 20000.0,
            offset_counts: 0,
            max_torque_nm: 87.0,
        };
        ObjectDictionary::cia402_drive(2, &s)
    }

    #[test]
    fn access_rights_and_aborts() {
        let mut od = od();
        let a = |i, s| ObjectAddress::new(i, s);
        assert_eq!(od.read(a(0x1000, 0)).unwrap().to_u32().unwrap(), 0x0002_0192);
        assert_eq!(od.read(a(0x2000, 0)), Err(AbortCode::OBJECT_DOES_NOT_EXIST));
        assert_eq!(od.read(a(0x1018, 9)), Err(AbortCode::SUBINDEX_DOES_NOT_EXIST));
        assert_eq!(od.write(a(0x6041, 0), SdoData::u16(1)), Err(AbortCode::READ_ONLY));
        assert_eq!(od.write(a(0x1000, 0), SdoData::u32(1)), Err(AbortCode::READ_ONLY));
        assert_eq!(od.write(a(0x6040, 0), SdoData::u32(6)), Err(AbortCode::LENGTH_MISMATCH));
        assert_eq!(od.write(a(0x6060, 0), SdoData::i8(3)), Err(AbortCode::VALUE_RANGE_EXCEEDED));
        assert_eq!(od.write(a(0x6060, 0), SdoData::i8(10)), Ok(()));
        assert_eq!(od.mode_of_operation().unwrap(), ModeOfOperation::CyclicSyncTorque);
        assert_eq!(od.write(a(0x6071, 0), SdoData::i16(-300)), Ok(()));
        assert_eq!(od.target_torque(), -300);
        assert_eq!(od.read(a(0x6071, 0)).unwrap().to_i16().unwrap(), -300);
        assert_eq!(od.get(0x1A01, 1), Some(0x6064_0020));
        assert_eq!(od.get(0x1801, 1), Some(0x282));
        assert_eq!(od.get(0x6072, 0), Some(870));
        assert_eq!(od.get(0x6502, 0), Some(0x380));
        od.insert(Entry {
            address: a(0x2001, 0),
            data_type: DataType::U8,
            access: Access::WriteOnly,
            range: None,
            value: 0,
            name: "wo",
        });
        assert_eq!(od.read(a(0x2001, 0)), Err(AbortCode::WRITE_ONLY));
    }

    #[test]
    fn serve_frames() {
        let mut od = od();
        let req: ClassicFrame =
            SdoRequest::Write { address: ObjectAddress::new(0x1017, 0), data: SdoData::u16(100) }.encode(2).unwrap();
        let resp = od.serve(2, &req).unwrap().unwrap();
        assert_eq!(resp.raw_id(), 0x582);
        assert_eq!(resp.data(), &[0x60, 0x17, 0x10, 0, 0, 0, 0, 0]);
        assert_eq!(od.heartbeat_producer_ms(), 100);
        let seg = ClassicFrame::standard(0x602, &[0x21, 0x00, 0x20, 0, 9, 0, 0, 0]).unwrap();
        let resp = od.serve(2, &seg).unwrap().unwrap();
        assert_eq!(resp.data(), &[0x80, 0x00, 0x20, 0, 0x01, 0x00, 0x04, 0x05]);
        let abort: ClassicFrame =
            SdoRequest::Abort { address: ObjectAddress::new(0x6040, 0), code: AbortCode::TIMEOUT }.encode(2).unwrap();
        assert!(od.serve(2, &abort).unwrap().is_none());
        assert!(od.serve(3, &req).is_err());
    }
}
