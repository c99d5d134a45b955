//! The EDS `eds_export` writes for a simulated CiA 402 node, checked object by object against
//! the node's own SDO answers on the in-memory bus: every object it answers for is in the EDS
//! and nothing else; every sub-index likewise; data types (the upload's size), values after
//! power-on, SDO access and PDO-mappability (the CiA 301 re-mapping procedure, run on the
//! node) are what the EDS says. The text written reads back equal.

mod common;

use common::*;
use rmc_can::cia402::{AbortCode, SdoData};
use rmc_can::eds::{AccessType, DataType, ObjectDictionaryDescription, PdoDirection, Value};
use rmc_can::BridgeConfig;
use rmc_drive_sim::eds_export::{config_descriptions, write_dir, NodeEds};
use rmc_drive_sim::SimOptions;

fn exported() -> (Bench, Vec<NodeEds>) {
    let cfg = BridgeConfig::from_toml_str(PLANAR_CIA).unwrap();
    let mut b = Bench::from_config(&planar2(), &cfg, SimOptions::default());
    b.recv(0);
    (b, config_descriptions(&cfg).unwrap())
}

fn abort_of(r: Result<SdoData, String>) -> Option<String> {
    r.err()
}

fn code(c: AbortCode) -> String {
    format!("0x{:08X}", c.0)
}

/// The SDO data of `v` with the size of type `t`.
fn data(t: DataType, v: i128) -> SdoData {
    match t.bits() {
        Some(8) => SdoData::u8(v as u8),
        Some(16) => SdoData::u16(v as u16),
        _ => SdoData::u32(v as u32),
    }
}

#[test]
fn objects_and_sub_indices_are_what_the_node_answers() {
    let (mut b, nodes) = exported();
    assert_eq!(nodes.len(), 2);
    for n in &nodes {
        let d = &n.description;
        let node = n.node_id;
        // every index of the communication and device profile areas: present iff it answers
        let mut answered = 0;
        for index in (0x1000..=0x1FFFu16).chain(0x6000..=0x67FF) {
            let r = abort_of(b.sdo_read(0, node, index, 0));
            let missing = r.as_deref().is_some_and(|e| e.contains(&code(AbortCode::OBJECT_DOES_NOT_EXIST)));
            assert_eq!(d.objects.contains_key(&index), !missing, "node {node} 0x{index:04X}: {r:?}");
            answered += usize::from(!missing);
        }
        assert_eq!(answered, d.objects.len(), "no object outside those areas");
        assert!(answered > 30, "{answered} objects");
        // every sub-index of each object
        for (&index, o) in &d.objects {
            for sub in 0..=255u8 {
                let r = b.sdo_read(0, node, index, sub);
                let missing =
                    abort_of(r.clone()).is_some_and(|e| e.contains(&code(AbortCode::SUBINDEX_DOES_NOT_EXIST)));
                assert_eq!(o.subs.contains_key(&sub), !missing, "node {node} 0x{index:04X}:{sub}: {r:?}");
            }
        }
    }
}

#[test]
fn types_values_and_access_are_what_the_node_answers() {
    let (mut b, nodes) = exported();
    for n in &nodes {
        let node = n.node_id;
        for (&index, o) in &n.description.objects {
            for (&sub, v) in &o.subs {
                let at = format!("node {node} 0x{index:04X}:{sub} {}", v.name);
                let got = b.sdo_read(0, node, index, sub).unwrap_or_else(|e| panic!("{at}: {e}"));
                assert_eq!(Some(got.len() as u32 * 8), v.data_type.bits(), "{at}: size");
                let signed = matches!(v.data_type, DataType::Integer8 | DataType::Integer16 | DataType::Integer32);
                let live = if signed { i128::from(got.as_i64_signed()) } else { i128::from(got.as_u32()) };
                let default = v.default.as_ref().and_then(|x| x.resolve(node)).unwrap();
                // values the drive itself changes (statusword, actual values) may differ after boot
                if v.access != AccessType::Ro {
                    assert_eq!(live, default, "{at}: value after power-on");
                }
                if let Some(Value::NodeIdPlus(offset)) = v.default {
                    assert_eq!(live, offset + i128::from(node), "{at}: $NODEID");
                }
                // access: a write of the value it holds is refused as read-only exactly when
                // the EDS says so (other refusals are the object's rules: the PDO procedure,
                // ranges)
                let w = b.sdo_write(0, node, index, sub, data(v.data_type, live));
                let read_only = w.as_ref().err().is_some_and(|e| e.contains(&code(AbortCode::READ_ONLY)));
                assert_eq!(read_only, !v.access.writable(), "{at}: {w:?}");
            }
        }
    }
}

#[test]
fn pdo_mappability_is_what_the_node_accepts() {
    let (mut b, nodes) = exported();
    let n = &nodes[0];
    let d = &n.description;
    let node = n.node_id;
    let mut mappable = [0, 0];
    for (k, dir) in [PdoDirection::Receive, PdoDirection::Transmit].into_iter().enumerate() {
        let (comm, map) = (dir.communication_index(0), dir.mapping_index(0));
        let cob = b.sdo_read(0, node, comm, 1).unwrap().as_u32();
        b.sdo_write(0, node, comm, 1, SdoData::u32(cob | 0x8000_0000)).unwrap();
        b.sdo_write(0, node, map, 0, SdoData::u8(0)).unwrap();
        for (&index, o) in &d.objects {
            for (&sub, v) in &o.subs {
                let bits = v.data_type.bits().unwrap();
                let entry = u32::from(index) << 16 | u32::from(sub) << 8 | bits;
                let accepted = b.sdo_write(0, node, map, 1, SdoData::u32(entry)).is_ok();
                assert_eq!(accepted, d.is_mappable(dir, index, sub), "{} 0x{index:04X}:{sub}", dir.name());
                mappable[k] += usize::from(accepted);
            }
        }
        assert_eq!(d.pdo_count(dir) as usize, d.pdo_numbers(dir).count());
    }
    assert!(mappable[0] >= 2 && mappable[1] >= 6, "{mappable:?}");
    // the default mappings of the EDS are the node's and pass the EDS's own check
    for dir in [PdoDirection::Receive, PdoDirection::Transmit] {
        for k in d.pdo_numbers(dir).collect::<Vec<_>>() {
            let pdo = d.default_pdo(dir, k, node).unwrap().unwrap();
            d.check_mapping(dir, &pdo.mapping).unwrap();
        }
    }
}

#[test]
fn exported_text_reads_back_equal_and_files_are_written() {
    let (_, nodes) = exported();
    for n in &nodes {
        let text = n.description.to_eds();
        let p = ObjectDictionaryDescription::parse_str(&text, &n.file_name()).unwrap();
        assert_eq!(p.description, n.description);
        assert!(p.warnings.is_empty(), "{:?}", p.warnings);
        assert_eq!(p.description.device_info.product_number, Some(0x0402));
    }
    let dir = std::env::temp_dir().join(format!("rmc-eds-{}", std::process::id()));
    let cfg = BridgeConfig::from_toml_str(PLANAR_CIA).unwrap();
    let files = write_dir(&cfg, &dir).unwrap();
    assert_eq!(files.len(), 2);
    for (f, n) in files.iter().zip(&nodes) {
        let p = ObjectDictionaryDescription::from_file(f).unwrap();
        assert_eq!(p.description, n.description, "{}", f.display());
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
