//! The EDS (CiA 306-1) of a simulated CiA 402 drive: what its object dictionary
//! ([`crate::cia402_od`]) really holds, so a third-party master (python-canopen's
//! `BaseNode402`, ros2_canopen) can be pointed at the simulator with a file instead of one
//! written by hand.
//!
//! Every entry of the dictionary becomes a variable of the EDS with:
//!
//! * its data type and its SDO access (`ro`, `wo`, `rw`, `const`);
//! * `PDOMapping=1` where the drive accepts it in a PDO mapping, found by asking the drive's own
//!   write rules ([`cia402_od::check_write`](crate::cia402_od)) the CiA 301 §7.5.2.38
//!   procedure on a copy of the dictionary (PDO invalid, sub 0 = 0, then the entry with the
//!   type's bit length), for a receive and a transmit PDO: a read-write object mappable into
//!   RPDOs only is `rww`, into TPDOs only `rwr` (CiA 306 §4.6.3);
//! * its value after a reset as `DefaultValue`, a PDO COB-ID as `$NODEID+0x…` (so one file
//!   serves every node id), and its declared range as `LowLimit` / `HighLimit`.
//!
//! `[DeviceInfo]` gives the identity object's vendor id, product code and revision, the
//! number of RPDO and TPDO communication objects present, granularity 8 (whole bytes: the
//! drive remaps). Nothing here sends frames: the test `tests/sim_eds.rs` checks each object of
//! an exported EDS against a simulated node's SDO answers.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use rmc_can::cia402::drive_dictionary::{Access, DataType as OdType, Entry};
use rmc_can::cia402::{objects as obj, Cia402Scaling, ObjectAddress, ObjectDictionary, SdoData};
use rmc_can::config::{BridgeConfig, Protocol};
use rmc_can::eds::{
    AccessType, DataType, DeviceInfo, FileInfo, Object, ObjectDictionaryDescription, ObjectType, PdoDirection, Value,
    Variable, BAUD_RATES_KBIT,
};

use crate::cia402_od;
use crate::error::Error;

/// `[DeviceInfo] VendorName` of a simulated drive.
pub const VENDOR_NAME: &str = "rmc (simulated)";
/// `[DeviceInfo] ProductName` of a simulated drive.
pub const PRODUCT_NAME: &str = "rmc drive-sim CiA 402 drive (CST)";

/// The records and arrays of the drive (CiA 301 §7.5.2, CiA 402-2): index range, name, type.
/// Any other index is a VAR named by its entry.
const COMPOUND: [(u16, u16, &str, ObjectType); 8] = [
    (0x1016, 0x1016, "Consumer heartbeat time", ObjectType::Array),
    (0x1018, 0x1018, "Identity object", ObjectType::Record),
    (0x1029, 0x1029, "Error behaviour", ObjectType::Array),
    (0x1400, 0x15FF, "RPDO communication parameter", ObjectType::Record),
    (0x1600, 0x17FF, "RPDO mapping parameter", ObjectType::Record),
    (0x1800, 0x19FF, "TPDO communication parameter", ObjectType::Record),
    (0x1A00, 0x1BFF, "TPDO mapping parameter", ObjectType::Record),
    (0x60C2, 0x60C2, "Interpolation time period", ObjectType::Record),
];

/// The EDS of one simulated node.
#[derive(Debug, Clone, PartialEq)]
pub struct NodeEds {
    /// Joint name.
    pub joint: String,
    /// Bus interface.
    pub interface: String,
    /// Node id.
    pub node_id: u8,
    /// The description.
    pub description: ObjectDictionaryDescription,
}

impl NodeEds {
    /// A file name for it: `<interface>_node<id>_<joint>.eds`.
    #[must_use]
    pub fn file_name(&self) -> String {
        let safe: String =
            self.joint.chars().map(|c| if c.is_ascii_alphanumeric() || c == '-' { c } else { '_' }).collect();
        format!("{}_node{}_{safe}.eds", self.interface, self.node_id)
    }
}

fn eds_type(t: OdType) -> DataType {
    match t {
        OdType::U8 => DataType::Unsigned8,
        OdType::I8 => DataType::Integer8,
        OdType::U16 => DataType::Unsigned16,
        OdType::I16 => DataType::Integer16,
        OdType::U32 => DataType::Unsigned32,
        OdType::I32 => DataType::Integer32,
    }
}

/// The first PDO of `dir` the dictionary holds: (communication, mapping) index.
fn first_pdo(od: &ObjectDictionary, dir: PdoDirection) -> Option<(u16, u16)> {
    let first = dir.communication_index(0);
    od.entries()
        .iter()
        .map(|e| e.address.index)
        .find(|&i| (first..=first + 0x1FF).contains(&i) && od.entry(ObjectAddress::new(i + 0x200, 1)).is_some())
        .map(|i| (i, i + 0x200))
}

/// Asks the drive's write rules whether it maps objects into a PDO of one direction.
struct MappingProbe {
    od: ObjectDictionary,
    map: u16,
}

impl MappingProbe {
    /// A copy of `od` with the first PDO of `dir` invalid and its mapping emptied (steps 1–2 of
    /// CiA 301 §7.5.2.38); `None` if the drive has no such PDO.
    fn new(od: &ObjectDictionary, dir: PdoDirection) -> Option<Self> {
        let (comm, map) = first_pdo(od, dir)?;
        let mut od = od.clone();
        let cob = od.get(comm, 1).unwrap_or(0);
        od.set(comm, 1, cob | i64::from(obj::PDO_COB_ID_INVALID));
        od.set(map, 0, 0);
        Some(Self { od, map })
    }

    /// Whether the drive accepts `e` with its type's bit length as mapping entry 1 (step 3).
    fn accepts(&self, e: &Entry) -> bool {
        let bits = (e.data_type.size() * 8) as u32;
        let v = u32::from(e.address.index) << 16 | u32::from(e.address.subindex) << 8 | bits;
        cia402_od::check_write(&self.od, ObjectAddress::new(self.map, 1), &SdoData::u32(v), u16::MAX).is_ok()
    }
}

/// The EDS access type of an entry mappable into RPDOs (`rx`) and TPDOs (`tx`), and whether
/// `PDOMapping=1` can say so (an `ro` object can only be said to be TPDO-mappable, a `wo` one
/// RPDO-mappable).
fn access_of(a: Access, rx: bool, tx: bool) -> (AccessType, bool) {
    match a {
        Access::Const => (AccessType::Const, tx),
        Access::ReadOnly => (AccessType::Ro, tx),
        Access::WriteOnly => (AccessType::Wo, rx),
        Access::ReadWrite => match (rx, tx) {
            (true, false) => (AccessType::Rww, true),
            (false, true) => (AccessType::Rwr, true),
            (both, _) => (AccessType::Rw, both),
        },
    }
}

/// Whether `index`:`sub` holds a COB-ID that contains the node id (PDO COB-IDs).
fn is_cob_id(index: u16, sub: u8) -> bool {
    sub == 1 && matches!(index, 0x1400..=0x15FF | 0x1800..=0x19FF)
}

fn capitalised(s: &str) -> String {
    let mut c = s.chars();
    c.next().map(|f| f.to_uppercase().chain(c).collect()).unwrap_or_default()
}

fn variable(e: &Entry, node_id: u8, rx: &Option<MappingProbe>, tx: &Option<MappingProbe>) -> Variable {
    let accepts = |p: &Option<MappingProbe>| p.as_ref().is_some_and(|p| p.accepts(e));
    let (access, pdo_mapping) = access_of(e.access, accepts(rx), accepts(tx));
    let node = i64::from(node_id);
    let default = if is_cob_id(e.address.index, e.address.subindex) && e.value & 0x7F == node {
        Value::NodeIdPlus(i128::from(e.value - node))
    } else {
        Value::Integer(i128::from(e.value))
    };
    let mut v = Variable::new(capitalised(e.name), eds_type(e.data_type), access)
        .with_default(default)
        .with_pdo_mapping(pdo_mapping);
    if let Some((lo, hi)) = e.range {
        v.low_limit = Some(Value::Integer(lo.into()));
        v.high_limit = Some(Value::Integer(hi.into()));
    }
    v
}

/// The name and type of object `index` with entries `subs`.
fn object_of(index: u16, subs: BTreeMap<u8, Variable>) -> Object {
    let compound = COMPOUND.iter().find(|c| (c.0..=c.1).contains(&index));
    match compound {
        Some(&(first, _, name, t)) => {
            let name = match index {
                0x1400..=0x1BFF => {
                    let (kind, what) = name.split_once(' ').unwrap_or((name, ""));
                    format!("{kind}{} {what}", index - first + 1)
                }
                _ => name.to_string(),
            };
            Object::compound(index, name, t, subs)
        }
        None if subs.len() == 1 && subs.contains_key(&0) => {
            let var =
                subs.into_values().next().unwrap_or_else(|| Variable::new("", DataType::Unsigned8, AccessType::Ro));
            Object::var(index, var)
        }
        None => {
            let name = subs.get(&0).map_or_else(|| format!("Object 0x{index:04X}"), |v| v.name.clone());
            Object::compound(index, name, ObjectType::Record, subs)
        }
    }
}

/// The description of a drive with dictionary `od` on node `node_id`; `bitrate`: the bus's,
/// bit/s, for `BaudRate_*` (`None`: every rate CiA 306 names; the simulator runs at any).
#[must_use]
pub fn describe(od: &ObjectDictionary, node_id: u8, bitrate: Option<u32>) -> ObjectDictionaryDescription {
    let rx = MappingProbe::new(od, PdoDirection::Receive);
    let tx = MappingProbe::new(od, PdoDirection::Transmit);
    let mut by_index: BTreeMap<u16, BTreeMap<u8, Variable>> = BTreeMap::new();
    for e in od.entries() {
        by_index.entry(e.address.index).or_default().insert(e.address.subindex, variable(e, node_id, &rx, &tx));
    }
    let objects: BTreeMap<u16, Object> = by_index.into_iter().map(|(i, subs)| (i, object_of(i, subs))).collect();
    let count = |dir: PdoDirection| {
        let first = dir.communication_index(0);
        objects.range(first..=first + 0x1FF).count() as u16
    };
    let identity = |sub| od.get(obj::IDENTITY, sub).map(|v| v as u32);
    let kbit = bitrate.map(|b| (b / 1000) as u16).filter(|k| BAUD_RATES_KBIT.contains(k));
    let device_info = DeviceInfo {
        vendor_name: Some(VENDOR_NAME.into()),
        vendor_number: identity(1),
        product_name: Some(PRODUCT_NAME.into()),
        product_number: identity(2),
        revision_number: identity(3),
        baud_rates_kbit: kbit.map_or_else(|| BAUD_RATES_KBIT.into_iter().collect(), |k| BTreeSet::from([k])),
        simple_boot_up_slave: true,
        granularity: Some(8),
        nr_of_rx_pdo: Some(count(PdoDirection::Receive)),
        nr_of_tx_pdo: Some(count(PdoDirection::Transmit)),
        ..DeviceInfo::default()
    };
    let file_info = FileInfo {
        file_name: Some(format!("node{node_id}.eds")),
        file_version: Some("1".into()),
        file_revision: Some("0".into()),
        eds_version: Some("4.0".into()),
        description: Some(format!("{PRODUCT_NAME}, node {node_id}: exported from its object dictionary")),
        created_by: Some(format!("rmc-drive-sim {}", env!("CARGO_PKG_VERSION"))),
        ..FileInfo::default()
    };
    ObjectDictionaryDescription { file_info, device_info, objects, ..ObjectDictionaryDescription::default() }
}

/// The description of a simulated drive on node `node_id` with `scaling` as it powers on (the
/// defaults of [`cia402_od`]).
#[must_use]
pub fn node_description(node_id: u8, scaling: &Cia402Scaling, bitrate: Option<u32>) -> ObjectDictionaryDescription {
    describe(&cia402_od::dictionary(node_id, scaling), node_id, bitrate)
}

/// One description per CiA 402 joint of `cfg`, in configuration order (MIT motors have no
/// object dictionary).
pub fn config_descriptions(cfg: &BridgeConfig) -> Result<Vec<NodeEds>, Error> {
    cfg.joints
        .iter()
        .filter(|j| j.protocol_kind() == Protocol::Cia402)
        .map(|j| {
            let s = j
                .cia402_scaling()
                .ok_or_else(|| Error::Joint { joint: j.name.clone(), reason: "no CiA 402 scaling".into() })?;
            let bitrate = cfg.buses.iter().find(|b| b.interface == j.bus).map(|b| b.bitrate);
            Ok(NodeEds {
                joint: j.name.clone(),
                interface: j.bus.clone(),
                node_id: j.node_id,
                description: node_description(j.node_id, &s, bitrate),
            })
        })
        .collect()
}

/// Why [`write_dir`] failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ExportError {
    /// A joint cannot be simulated.
    #[error(transparent)]
    Sim(#[from] Error),
    /// A file or the folder cannot be written.
    #[error("{}: cannot write the EDS: {source}", path.display())]
    Write {
        /// The file or folder.
        path: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
    },
}

/// Writes one EDS per CiA 402 joint of `cfg` into `dir` (created if missing), named by
/// [`NodeEds::file_name`]; returns the files written.
pub fn write_dir(cfg: &BridgeConfig, dir: &Path) -> Result<Vec<PathBuf>, ExportError> {
    let nodes = config_descriptions(cfg)?;
    let io = |path: PathBuf| move |source| ExportError::Write { path, source };
    std::fs::create_dir_all(dir).map_err(io(dir.to_path_buf()))?;
    let mut written = Vec::with_capacity(nodes.len());
    for n in nodes {
        let path = dir.join(n.file_name());
        std::fs::write(&path, n.description.to_eds()).map_err(io(path.clone()))?;
        written.push(path);
    }
    Ok(written)
}
