//! `rmc_can::eds` on files it did not write (python-canopen's sample EDS/DCF files), on files
//! it wrote (round trips), and on garbage and mutated files (never a panic; errors name a
//! line of the file).

use std::collections::{BTreeMap, BTreeSet};

use proptest::prelude::*;
use rmc_can::eds::{
    AccessType, Commissioning, DataType, DeviceInfo, EdsError, EdsProblem, EdsWarningKind, FileInfo, MappedObject,
    MappingRefusal, Object, ObjectCategory, ObjectDictionaryDescription as Odd, ObjectType, ParsedEds, PdoDirection,
    Value, ValueClass, Variable,
};

const SAMPLE: &[u8] = include_bytes!("data/eds/python-canopen-sample.eds");
const E35: &[u8] = include_bytes!("data/eds/python-canopen-e35.eds");
const DATATYPES: &[u8] = include_bytes!("data/eds/python-canopen-datatypes.eds");
const FILES: [(&str, &[u8]); 3] = [("sample.eds", SAMPLE), ("e35.eds", E35), ("datatypes.eds", DATATYPES)];

fn read(name: &str, bytes: &[u8]) -> ParsedEds {
    Odd::parse_bytes(bytes, name).unwrap_or_else(|e| panic!("{e}"))
}

/// The 1-based line of the first line equal to `text` (found independently of the parser).
fn line_of(bytes: &[u8], text: &str) -> usize {
    let s = String::from_utf8_lossy(bytes);
    s.lines().position(|l| l.trim() == text).map(|i| i + 1).unwrap_or_else(|| panic!("no line {text}"))
}

#[test]
fn python_canopen_sample_dcf() {
    let p = read("sample.eds", SAMPLE);
    let d = &p.description;
    assert_eq!(d.device_info.vendor_name.as_deref(), Some("Vendor Name"));
    assert_eq!(d.device_info.vendor_number, Some(1));
    assert_eq!(d.device_info.baud_rates_kbit, BTreeSet::from([125, 250, 500, 1000]));
    assert_eq!((d.device_info.nr_of_rx_pdo, d.device_info.nr_of_tx_pdo), (Some(4), Some(4)));
    assert_eq!(d.device_info.granularity, Some(8));
    assert!(d.is_dcf());
    let c = d.commissioning.as_ref().unwrap();
    assert_eq!((c.node_id, c.baud_rate_kbit, c.node_name.as_deref()), (Some(0x10), Some(500), Some("Some name")));
    assert_eq!(d.comments, ["|-------------|", "| Don't panic |", "|-------------|"]);
    assert_eq!(d.dummy_usage, BTreeSet::from([3]));
    assert_eq!(d.file_info.last_eds.as_deref(), Some("test.dcf"));
    // the identity record with sub 3 left out
    assert!(d.exists(0x1018, 4) && !d.exists(0x1018, 3) && !d.exists(0x1018, 5));
    assert_eq!(d.objects[&0x1018].object_type, ObjectType::Record);
    assert_eq!(d.objects[&0x1018].category, ObjectCategory::Mandatory);
    assert_eq!(d.variable(0x1018, 1).unwrap().parameter, Some(Value::Integer(1)), "ParameterValue of a DCF");
    assert_eq!(d.integer_value(0x1018, 0, 5), Some(4));
    // access, mappability
    assert!(d.is_writable(0x1017, 0) && !d.is_writable(0x1000, 0) && !d.is_writable(0x1008, 0));
    assert!(d.is_pdo_mappable(0x1001, 0) && !d.is_pdo_mappable(0x1000, 0));
    assert!(d.is_mappable(PdoDirection::Transmit, 0x1001, 0) && !d.is_mappable(PdoDirection::Receive, 0x1001, 0));
    assert!(d.is_mappable(PdoDirection::Receive, 0x2001, 0) && d.is_mappable(PdoDirection::Transmit, 0x2001, 0));
    assert_eq!(d.variable(0x1400, 1).unwrap().access, AccessType::Rw, "`RW` read without regard to case");
    // values of every notation
    assert_eq!(d.variable(0x1400, 1).unwrap().default, Some(Value::NodeIdPlus(512)));
    assert_eq!(d.variable(0x1403, 1).unwrap().default, Some(Value::NodeIdPlus(1280)), "1280+$NODEID");
    assert_eq!(d.integer_value(0x1403, 1, 0x10), Some(1280 + 0x10));
    assert_eq!(d.variable(0x1008, 0).unwrap().default, Some(Value::Text("TEST DEVICE".into())));
    assert_eq!(d.variable(0x3002, 0).unwrap().default, Some(Value::Real(5.2)));
    assert_eq!(d.variable(0x3002, 0).unwrap().low_limit, Some(Value::Real(4.5)));
    let neg = d.variable(0x3030, 0).unwrap();
    assert_eq!(
        (neg.low_limit.clone(), neg.high_limit.clone()),
        (Some(Value::Integer(-0x8000_0000)), Some(Value::Integer(-1)))
    );
    let i64v = d.variable(0x3040, 0).unwrap();
    assert_eq!(
        (i64v.low_limit.clone(), i64v.high_limit.clone()),
        (Some(Value::Integer(-10)), Some(Value::Integer(10)))
    );
    assert_eq!(d.variable(0x2020, 0).unwrap().data_type, DataType::Other(0x40));
    assert_eq!(d.variable(0x2020, 0).unwrap().low_limit, Some(Value::Raw("0x3".into())));
    // compact arrays: names from [3004Name], the count at sub 0
    let arr = &d.objects[&0x3004];
    assert_eq!(arr.subs.len(), 4);
    assert_eq!(arr.subs[&0].default, Some(Value::Integer(3)));
    assert_eq!(arr.subs[&2].name, "Sensor Status 2");
    assert_eq!(arr.subs[&2].default, Some(Value::Integer(3)));
    assert_eq!(d.objects[&0x3006].subs.len(), 25);
    assert_eq!(d.objects[&0x3006].subs[&24].name, "Valve 1 % Open24");
    // PDOs
    assert_eq!(d.pdo_count(PdoDirection::Receive), 4);
    let r0 = d.default_pdo(PdoDirection::Receive, 0, 0x10).unwrap().unwrap();
    assert_eq!(r0.cob_id, Some(0x210));
    assert_eq!(r0.transmission_type, Some(255));
    assert_eq!(r0.mapping, [MappedObject { index: 0x6040, subindex: 0, bits: 16 }], "1614807056");
    assert!(d.default_pdo(PdoDirection::Receive, 9, 1).unwrap().is_none());
    // lines: where each thing is, found in the file by text
    assert_eq!(d.locate(0x1018, Some(4)), Some(("sample.eds", line_of(SAMPLE, "[1018sub4]"))));
    assert_eq!(d.locate(0x3004, Some(2)), Some(("sample.eds", line_of(SAMPLE, "[3004]"))));
    // what is inconsistent in it, by design of its authors
    let kinds: Vec<&EdsWarningKind> = p.warnings.iter().map(|w| &w.kind).collect();
    assert!(kinds.contains(&&EdsWarningKind::CountMismatch {
        section: "1018".into(),
        key: "SubNumber",
        declared: 5,
        found: 4
    }));
    assert!(kinds.contains(&&EdsWarningKind::NotListed { index: 0x2001 }));
    assert!(kinds.contains(&&EdsWarningKind::UnknownDataType { section: "2020".into(), code: 0x40 }));
    let w = p.warnings.iter().find(|w| matches!(w.kind, EdsWarningKind::CountMismatch { key: "SupportedObjects", .. }));
    assert_eq!(w.unwrap().line, Some(line_of(SAMPLE, "[ManufacturerObjects]") + 1));
}

#[test]
fn a_vendors_cia402_drive() {
    let p = read("e35.eds", E35);
    let d = &p.description;
    assert_eq!(d.device_info.vendor_number, Some(101));
    assert_eq!(d.device_info.product_number, Some(25));
    assert_eq!(d.device_info.revision_number, Some(295));
    // every object and sub-index section of the file, counted by its text
    let text = String::from_utf8_lossy(E35);
    let is_hex = |s: &str| s.len() == 4 && s.bytes().all(|b| b.is_ascii_hexdigit());
    let heads: Vec<&str> = text.lines().filter_map(|l| l.trim().strip_prefix('[')?.strip_suffix(']')).collect();
    let objects = heads.iter().filter(|h| is_hex(h)).count();
    let subs = heads.iter().filter(|h| h.len() > 7 && is_hex(&h[..4]) && h[4..7].eq_ignore_ascii_case("sub")).count();
    assert_eq!(d.objects.len(), objects);
    let singles = d.objects.values().filter(|o| o.object_type.is_single()).count();
    assert_eq!(d.objects.values().map(|o| o.subs.len()).sum::<usize>(), subs + singles);
    for dir in [PdoDirection::Receive, PdoDirection::Transmit] {
        assert_eq!(d.pdo_count(dir), 4);
        assert_eq!(d.pdo_numbers(dir).collect::<Vec<_>>(), [0, 1, 2, 3]);
        for n in 0..4 {
            let pdo = d.default_pdo(dir, n, 3).unwrap().unwrap();
            // the vendor's own default mappings are allowed by its own EDS
            d.check_mapping(dir, &pdo.mapping).unwrap_or_else(|e| panic!("{} {n}: {e}", dir.name()));
            assert_eq!(pdo.cob_id.map(|c| c & 0x7F), Some(3), "$NODEID+...");
            // the file also configures node 0x20 (ParameterValue)
            let configured = d.configured_pdo(dir, n, 3).unwrap().unwrap();
            assert_eq!(configured.cob_id.map(|c| c & 0x7F), Some(0x20));
        }
    }
    // the CiA 402 objects a CST master needs
    for (index, writable) in [(0x6040, true), (0x6041, false), (0x6060, true), (0x6064, false), (0x6071, true)] {
        assert!(d.exists(index, 0), "0x{index:04X}");
        assert_eq!(d.is_writable(index, 0), writable, "0x{index:04X}");
    }
    // a mapping the EDS forbids
    let status_into_rpdo = [MappedObject { index: 0x6041, subindex: 0, bits: 16 }];
    assert!(matches!(
        d.check_mapping(PdoDirection::Receive, &status_into_rpdo),
        Err(MappingRefusal::NotMappable { index: 0x6041, .. })
    ));
    let wrong_len = [MappedObject { index: 0x6041, subindex: 0, bits: 8 }];
    assert!(matches!(
        d.check_mapping(PdoDirection::Transmit, &wrong_len),
        Err(MappingRefusal::WrongLength { expected: 16, .. })
    ));
    let absent = [MappedObject { index: 0x5FFF, subindex: 0, bits: 8 }];
    assert!(matches!(d.check_mapping(PdoDirection::Transmit, &absent), Err(MappingRefusal::NotInDictionary { .. })));
    let too_long = [MappedObject { index: 0x6064, subindex: 0, bits: 32 }; 3];
    assert_eq!(d.check_mapping(PdoDirection::Transmit, &too_long), Err(MappingRefusal::TooLong { bits: 96 }));
}

#[test]
fn every_cia301_data_type() {
    let d = read("datatypes.eds", DATATYPES).description;
    let used: std::collections::HashSet<DataType> =
        d.objects.values().flat_map(|o| o.subs.values().map(|v| v.data_type)).collect();
    for t in DataType::standard().filter(|t| !matches!(t, DataType::TimeOfDay | DataType::TimeDifference)) {
        assert!(used.contains(&t), "{} not in the catalogue", t.name());
    }
}

/// Files written by others, then written by us, read back equal.
#[test]
fn other_files_round_trip() {
    for (name, bytes) in FILES {
        let d = read(name, bytes).description;
        let text = d.to_eds();
        let again = Odd::parse_str(&text, "written.eds").unwrap_or_else(|e| panic!("{name}: {e}\n{text}"));
        assert_eq!(again.description, d, "{name}");
        let noisy: Vec<_> =
            again.warnings.iter().filter(|w| !matches!(w.kind, EdsWarningKind::UnknownDataType { .. })).collect();
        assert!(noisy.iter().all(|w| matches!(w.kind, EdsWarningKind::PdoCount { .. })), "{name}: {noisy:?}");
    }
}

fn err(text: &str) -> EdsError {
    Odd::parse_str(text, "bad.eds").map(|_| ()).unwrap_err()
}

const HEAD: &str = "[DeviceInfo]\nVendorNumber=1\n";

#[test]
fn errors_name_file_line_and_fault() {
    let cases: [(String, usize, &str); 11] = [
        (format!("{HEAD}[1000]\nParameterName=x\nDataType=0x7\nAccessType=rx\n"), 6, "[1000] AccessType=rx: not ro"),
        (format!("{HEAD}[1000]\nParameterName=x\nDataType=0x7\n"), 3, "[1000] has no AccessType"),
        (format!("{HEAD}[1000]\nDataType=7\nAccessType=ro\n"), 3, "[1000] has no ParameterName"),
        (
            format!("{HEAD}[1000]\nParameterName=x\nDataType=0x5\nAccessType=ro\nDefaultValue=256\n"),
            7,
            "outside 0..=255 (UNSIGNED8)",
        ),
        (format!("{HEAD}[1000]\nParameterName=x\nDataType=zz\nAccessType=ro\n"), 5, "DataType=zz: not an integer"),
        (format!("{HEAD}[1000]\nParameterName=x\nObjectType=0x3\n"), 5, "ObjectType=0x3"),
        (format!("{HEAD}[1000sub1]\nParameterName=x\nDataType=7\nAccessType=ro\n"), 3, "which has no [1000] section"),
        (
            format!("{HEAD}[1000]\nParameterName=x\nDataType=7\nAccessType=ro\n[1000sub1]\nParameterName=y\n"),
            7,
            "single value",
        ),
        (
            format!("{HEAD}[1000]\nParameterName=x\nDataType=8\nAccessType=ro\nDefaultValue=$NODEID+1\n"),
            7,
            "$NODEID is only for integers",
        ),
        (
            format!("{HEAD}[1000]\nParameterName=x\nDataType=3\nAccessType=rw\nLowLimit=5\nHighLimit=-5\n"),
            7,
            "LowLimit=5 is above HighLimit=-5",
        ),
        (format!("{HEAD}VendorNumber=2\n"), 3, "[DeviceInfo] VendorNumber again (first at line 2)"),
    ];
    for (text, line, what) in cases {
        let e = err(&text);
        let shown = e.to_string();
        assert_eq!(e.line(), Some(line), "{shown}");
        assert!(shown.starts_with(&format!("bad.eds:{line}: ")) && shown.contains(what), "{shown} lacks {what}");
    }
    let e = err("[FileInfo]\nFileName=x\n");
    assert_eq!(e.to_string(), "bad.eds: no [DeviceInfo] section");
    assert!(matches!(e.problem(), Some(EdsProblem::MissingSection { .. })));
    let e = Odd::from_file(std::path::Path::new("/nonexistent/drive.eds")).unwrap_err();
    assert!(e.to_string().starts_with("/nonexistent/drive.eds: "), "{e}");
    // a count the entries do not honour
    let text = format!("{HEAD}[1600]\nParameterName=m\nObjectType=9\n[1600sub0]\nParameterName=n\nDataType=5\nAccessType=rw\nDefaultValue=2\n[1400]\nParameterName=c\nObjectType=9\n");
    let d = Odd::parse_str(&text, "bad.eds").unwrap().description;
    let e = d.default_pdo(PdoDirection::Receive, 0, 1).unwrap_err();
    assert_eq!(e.line(), Some(6), "{e}");
    assert!(e.to_string().contains("sub 0 counts 2 entries, but entry 1 has no default"), "{e}");
}

// ---------------------------------------------------------------- property tests

fn text_strategy() -> impl Strategy<Value = String> {
    "[A-Za-z0-9 _%().:/+-]{0,24}".prop_map(|s| s.trim().to_string())
}

fn nonempty_text() -> impl Strategy<Value = String> {
    "[A-Za-z][A-Za-z0-9 _%().:/+-]{0,24}".prop_map(|s| s.trim().to_string())
}

fn value_of(t: DataType) -> BoxedStrategy<Value> {
    match t.class() {
        ValueClass::Integer { .. } => {
            let (lo, hi) = t.integer_bounds().unwrap();
            let ints = (lo as i64..=hi.min(i128::from(i64::MAX)) as i64).prop_map(|v| Value::Integer(v.into()));
            if matches!(t.class(), ValueClass::Integer { signed: false, bits } if bits >= 16) {
                prop_oneof![ints, (0i64..0x800).prop_map(|v| Value::NodeIdPlus(v.into()))].boxed()
            } else {
                ints.boxed()
            }
        }
        ValueClass::Real { .. } => (-1e12f64..1e12).prop_map(Value::Real).boxed(),
        ValueClass::Text => text_strategy().prop_map(Value::Text).boxed(),
        ValueClass::Bytes => proptest::collection::vec(any::<u8>(), 0..8).prop_map(Value::Bytes).boxed(),
        ValueClass::Opaque => nonempty_text().prop_map(Value::Raw).boxed(),
    }
}

fn variable_strategy() -> impl Strategy<Value = Variable> {
    let types: Vec<DataType> = DataType::standard().chain([DataType::Other(0x40)]).collect();
    let access = prop_oneof![
        Just(AccessType::Ro),
        Just(AccessType::Wo),
        Just(AccessType::Rw),
        Just(AccessType::Rwr),
        Just(AccessType::Rww),
        Just(AccessType::Const)
    ];
    (proptest::sample::select(types), access, nonempty_text(), any::<bool>()).prop_flat_map(|(t, a, name, map)| {
        let v = proptest::option::of(value_of(t));
        (v.clone(), v).prop_map(move |(default, parameter)| Variable {
            name: name.clone(),
            data_type: t,
            access: a,
            pdo_mapping: map,
            default,
            parameter,
            low_limit: None,
            high_limit: None,
        })
    })
}

fn object_strategy() -> impl Strategy<Value = (u16, Object)> {
    let single = (1u16..=0xFFFF, variable_strategy()).prop_map(|(i, v)| (i, Object::var(i, v)));
    let compound = (
        1u16..=0xFFFF,
        nonempty_text(),
        prop_oneof![Just(ObjectType::Array), Just(ObjectType::Record)],
        proptest::collection::btree_map(any::<u8>(), variable_strategy(), 0..6),
    )
        .prop_map(|(i, name, t, subs)| (i, Object::compound(i, name, t, subs)));
    (prop_oneof![single, compound], proptest::sample::select(ObjectCategory::ALL.to_vec())).prop_map(
        |((i, mut o), c)| {
            o.category = c;
            (i, o)
        },
    )
}

fn description_strategy() -> impl Strategy<Value = Odd> {
    let device = (
        proptest::option::of(nonempty_text()),
        proptest::option::of(any::<u32>()),
        proptest::option::of(any::<u32>()),
        proptest::collection::btree_set(proptest::sample::select(rmc_can::eds::BAUD_RATES_KBIT.to_vec()), 0..8),
        proptest::option::of(0u16..=512),
        proptest::option::of(0u8..=64),
        any::<(bool, bool, bool)>(),
    )
        .prop_map(|(vendor_name, vendor_number, product_number, baud_rates_kbit, nr, granularity, (a, b, c))| {
            DeviceInfo {
                vendor_name,
                vendor_number,
                product_number,
                baud_rates_kbit,
                nr_of_rx_pdo: nr,
                granularity,
                simple_boot_up_slave: a,
                group_messaging: b,
                lss_supported: c,
                ..DeviceInfo::default()
            }
        });
    let commissioning = proptest::option::of(
        (proptest::option::of(1u8..=127), proptest::option::of(any::<u32>()))
            .prop_map(|(node_id, baud)| Commissioning { node_id, baud_rate_kbit: baud, ..Commissioning::default() }),
    );
    (
        device,
        proptest::option::of(nonempty_text()),
        proptest::collection::vec(text_strategy(), 0..3),
        proptest::collection::btree_set(1u16..=7, 0..7),
        commissioning,
        proptest::collection::vec(object_strategy(), 0..12),
    )
        .prop_map(|(device_info, description, comments, dummy_usage, commissioning, objects)| Odd {
            file_info: FileInfo { description, ..FileInfo::default() },
            device_info,
            dummy_usage,
            comments,
            commissioning,
            objects: objects.into_iter().collect::<BTreeMap<_, _>>(),
            ..Odd::default()
        })
}

/// Line-level damage to a valid file.
#[derive(Debug, Clone)]
enum Mutation {
    Delete(usize),
    Duplicate(usize),
    Swap(usize, usize),
    Truncate(usize),
    Replace(usize, String),
    Insert(usize, String),
    Byte(usize, u8),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let junk = prop_oneof![
        "[\\[\\]=;#$A-Za-z0-9 x+-]{0,20}",
        Just("[1018]".to_string()),
        Just("[1018sub9]".to_string()),
        Just("DataType=0x7".to_string()),
        Just("ObjectType=0x8".to_string()),
        Just("CompactSubObj=254".to_string()),
        Just("DefaultValue=$NODEID+$NODEID".to_string()),
        Just("SubNumber=999".to_string()),
        Just("[1600sub0]".to_string()),
    ];
    prop_oneof![
        any::<usize>().prop_map(Mutation::Delete),
        any::<usize>().prop_map(Mutation::Duplicate),
        any::<(usize, usize)>().prop_map(|(a, b)| Mutation::Swap(a, b)),
        any::<usize>().prop_map(Mutation::Truncate),
        (any::<usize>(), junk.clone()).prop_map(|(i, s)| Mutation::Replace(i, s)),
        (any::<usize>(), junk).prop_map(|(i, s)| Mutation::Insert(i, s)),
        any::<(usize, u8)>().prop_map(|(i, b)| Mutation::Byte(i, b)),
    ]
}

fn mutate(bytes: &[u8], ms: &[Mutation]) -> Vec<u8> {
    let text = String::from_utf8_lossy(bytes).into_owned();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let mut tail: Option<(usize, u8)> = None;
    for m in ms {
        let n = lines.len().max(1);
        match m {
            Mutation::Delete(i) if !lines.is_empty() => drop(lines.remove(i % n)),
            Mutation::Duplicate(i) if !lines.is_empty() => {
                let l = lines[i % n].clone();
                lines.insert(i % n, l);
            }
            Mutation::Swap(a, b) if !lines.is_empty() => lines.swap(a % n, b % n),
            Mutation::Truncate(i) => lines.truncate(i % n),
            Mutation::Replace(i, s) if !lines.is_empty() => lines[i % n] = s.clone(),
            Mutation::Insert(i, s) => lines.insert(i % n.max(1) % (lines.len() + 1), s.clone()),
            Mutation::Byte(i, b) => tail = Some((*i, *b)),
            _ => {}
        }
    }
    let mut out = lines.join("\n").into_bytes();
    if let Some((i, b)) = tail.filter(|_| !out.is_empty()) {
        let k = i % out.len();
        out[k] = b;
    }
    out
}

/// An error names a line of the file (or none), never one past its end.
fn check_error(e: &EdsError, bytes: &[u8]) {
    let lines = String::from_utf8_lossy(bytes).split(['\n', '\r']).count().max(1);
    if let Some(l) = e.line() {
        assert!((1..=lines).contains(&l), "line {l} of {lines}: {e}");
    }
    assert!(!e.to_string().is_empty());
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// What the writer writes, the reader reads back equal.
    #[test]
    fn written_descriptions_read_back_equal(d in description_strategy()) {
        let text = d.to_eds();
        let p = Odd::parse_str(&text, "w.eds").map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
        prop_assert_eq!(&p.description, &d, "{}", text);
    }

    /// Bytes of any kind: an error or a description, never a panic.
    #[test]
    fn garbage_never_panics(bytes in proptest::collection::vec(any::<u8>(), 0..2000)) {
        if let Err(e) = Odd::parse_bytes(&bytes, "g.eds") {
            check_error(&e, &bytes);
        }
    }

    /// INI-looking garbage reaches the later stages.
    #[test]
    fn ini_garbage_never_panics(lines in proptest::collection::vec(
        prop_oneof![
            "\\[[0-9A-Fa-f]{4}(sub[0-9A-Fa-f]{1,3}|Name|Value)?\\]",
            "(ParameterName|ObjectType|DataType|AccessType|DefaultValue|LowLimit|HighLimit|PDOMapping|SubNumber|CompactSubObj|NrOfEntries|[0-9])=[-$A-Za-z0-9x+ ]{0,12}",
            Just("[DeviceInfo]".to_string()),
            Just("[MandatoryObjects]".to_string()),
            Just("SupportedObjects=3".to_string()),
        ], 0..60)) {
        let text = lines.join("\n");
        if let Ok(p) = Odd::parse_str(&text, "g.eds") {
            let d = p.description;
            for dir in [PdoDirection::Receive, PdoDirection::Transmit] {
                for n in d.pdo_numbers(dir).collect::<Vec<_>>() {
                    if let Ok(Some(pdo)) = d.default_pdo(dir, n, 1) {
                        let _ = d.check_mapping(dir, &pdo.mapping);
                    }
                }
            }
            let _ = d.to_eds();
        } else if let Err(e) = Odd::parse_str(&text, "g.eds") {
            check_error(&e, text.as_bytes());
        }
    }

    /// python-canopen's files, damaged line by line: an error naming a line, or a
    /// description that writes and reads back equal.
    #[test]
    fn mutated_files_never_panic(which in 0usize..3, ms in proptest::collection::vec(mutation(), 1..6)) {
        let bytes = mutate(FILES[which].1, &ms);
        match Odd::parse_bytes(&bytes, "m.eds") {
            Err(e) => check_error(&e, &bytes),
            Ok(p) => {
                let text = p.description.to_eds();
                let again = Odd::parse_str(&text, "w.eds").map_err(|e| TestCaseError::fail(format!("{e}")))?;
                prop_assert_eq!(again.description, p.description);
            }
        }
    }
}
