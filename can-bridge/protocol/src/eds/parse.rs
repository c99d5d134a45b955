//! Reading: the INI sections ([`super::ini`]) into an [`ObjectDictionaryDescription`], in the
//! order of CiA 306 §4.5–4.7: `[FileInfo]`, `[DeviceInfo]`, `[DummyUsage]`, `[Comments]`,
//! `[DeviceComissioning]` (DCF), the object sections with their sub-index and compact
//! (`[xxxxName]`, `[xxxxValue]`) sections, then the three object lists.

use std::collections::{BTreeMap, BTreeSet};

use super::error::{EdsError, EdsProblem, EdsWarning, EdsWarningKind};
use super::ini::{self, Entry, Ini, Section};
use super::types::{
    AccessType, Commissioning, DataType, DeviceInfo, FileInfo, Object, ObjectCategory, ObjectType, Value, Variable,
    BAUD_RATES_KBIT,
};
use super::value::{parse_integer, parse_value, ValueError};
use super::{ObjectDictionaryDescription, ParsedEds, SourceMap};

/// Sections read by name (the object sections are found by their form).
const KNOWN: [&str; 8] = [
    "FileInfo",
    "DeviceInfo",
    "DummyUsage",
    "Comments",
    "MandatoryObjects",
    "OptionalObjects",
    "ManufacturerObjects",
    "DeviceComissioning",
];

/// What a section name says it is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Object(u16),
    Sub(u16, u8),
    /// `[xxxxName]`, `[xxxxValue]`, `[xxxxDenotation]` of a compact array.
    Compact(u16),
    Other,
}

fn classify(name: &str) -> Result<Kind, String> {
    let Some(head) = name.get(..4).filter(|h| h.bytes().all(|b| b.is_ascii_hexdigit())) else {
        return Ok(Kind::Other);
    };
    let index = u16::from_str_radix(head, 16).map_err(|e| e.to_string())?;
    let rest = &name[4..];
    if rest.is_empty() {
        return Ok(Kind::Object(index));
    }
    if rest.len() > 3 && rest[..3].eq_ignore_ascii_case("sub") && rest[3..].bytes().all(|b| b.is_ascii_hexdigit()) {
        return u8::from_str_radix(&rest[3..], 16).map(|s| Kind::Sub(index, s)).map_err(|_| rest[3..].to_string());
    }
    if ["Name", "Value", "Denotation"].iter().any(|k| k.eq_ignore_ascii_case(rest)) {
        return Ok(Kind::Compact(index));
    }
    Ok(Kind::Other)
}

/// The reader's state: the file name (for errors), its sections, the warnings so far.
struct Reader<'a> {
    file: &'a str,
    ini: Ini<'a>,
    warnings: Vec<EdsWarning>,
    source: SourceMap,
}

/// Reads an EDS or DCF text; `file` names it in errors.
pub(crate) fn parse(text: &str, file: &str) -> Result<ParsedEds, EdsError> {
    let ini = ini::tokenize(text).map_err(|(line, problem)| EdsError::Line { file: file.into(), line, problem })?;
    let mut r =
        Reader { file, ini, warnings: Vec::new(), source: SourceMap { file: file.into(), ..SourceMap::default() } };
    let file_info = r.file_info();
    let device_info = r.device_info()?;
    let dummy_usage = r.dummy_usage()?;
    let comments = r.comments()?;
    let commissioning = r.commissioning()?;
    let mut objects = r.objects()?;
    r.object_lists(&mut objects)?;
    r.check_pdo_counts(&device_info, &objects);
    let description = ObjectDictionaryDescription {
        file_info,
        device_info,
        dummy_usage,
        comments,
        commissioning,
        objects,
        source: Some(r.source),
    };
    Ok(ParsedEds { description, warnings: r.warnings })
}

impl<'a> Reader<'a> {
    fn at(&self, line: usize, problem: EdsProblem) -> EdsError {
        EdsError::Line { file: self.file.into(), line, problem: Box::new(problem) }
    }

    fn warn(&mut self, line: Option<usize>, kind: EdsWarningKind) {
        self.warnings.push(EdsWarning { line, kind });
    }

    fn required(&self, s: &Section<'a>, key: &'static str) -> Result<Entry<'a>, EdsError> {
        s.get(key).copied().ok_or_else(|| self.at(s.line, EdsProblem::MissingKey { section: s.name.into(), key }))
    }

    /// An integer key in `min..=max` (`what` names the range in the error).
    fn integer(&self, s: &Section<'_>, e: &Entry<'_>, min: i128, max: i128, what: &str) -> Result<i128, EdsError> {
        let (v, _) = parse_integer(e.value).ok_or_else(|| {
            self.at(e.line, EdsProblem::NotANumber { section: s.name.into(), key: e.key.into(), value: e.value.into() })
        })?;
        if v < min || v > max {
            return Err(self.at(
                e.line,
                EdsProblem::OutOfRange {
                    section: s.name.into(),
                    key: e.key.into(),
                    value: e.value.into(),
                    min,
                    max,
                    what: what.into(),
                },
            ));
        }
        Ok(v)
    }

    fn optional_int(&self, s: &Section<'_>, key: &str, max: i128) -> Result<Option<i128>, EdsError> {
        match s.get(key) {
            Some(e) if e.value.is_empty() => Ok(None),
            Some(e) => self.integer(s, e, 0, max, key).map(Some),
            None => Ok(None),
        }
    }

    /// A flag: absent or 0 is `false`, any other integer `true` (as python-canopen reads it).
    fn flag(&self, s: &Section<'_>, key: &str) -> Result<bool, EdsError> {
        Ok(self.optional_int(s, key, i128::from(u32::MAX))?.is_some_and(|v| v != 0))
    }

    fn file_info(&mut self) -> FileInfo {
        let mut fi = FileInfo::default();
        if let Some(s) = self.ini.section("FileInfo") {
            for (key, field) in fi.keys() {
                *field = s.get(key).map(|e| e.value.to_string());
            }
        }
        fi
    }

    fn device_info(&mut self) -> Result<DeviceInfo, EdsError> {
        let s = self.ini.section("DeviceInfo").ok_or_else(|| EdsError::File {
            file: self.file.into(),
            problem: Box::new(EdsProblem::MissingSection { section: "DeviceInfo" }),
        })?;
        let text = |k: &str| s.get(k).map(|e| e.value.to_string());
        let u32_of = |k: &str| self.optional_int(s, k, i128::from(u32::MAX)).map(|v| v.map(|v| v as u32));
        let mut baud_rates_kbit = BTreeSet::new();
        for rate in BAUD_RATES_KBIT {
            if self.flag(s, &format!("BaudRate_{rate}"))? {
                baud_rates_kbit.insert(rate);
            }
        }
        Ok(DeviceInfo {
            vendor_name: text("VendorName"),
            vendor_number: u32_of("VendorNumber")?,
            product_name: text("ProductName"),
            product_number: u32_of("ProductNumber")?,
            revision_number: u32_of("RevisionNumber")?,
            order_code: text("OrderCode"),
            baud_rates_kbit,
            simple_boot_up_master: self.flag(s, "SimpleBootUpMaster")?,
            simple_boot_up_slave: self.flag(s, "SimpleBootUpSlave")?,
            granularity: self.optional_int(s, "Granularity", 64)?.map(|v| v as u8),
            dynamic_channels_supported: self.optional_int(s, "DynamicChannelsSupported", 255)?.map(|v| v as u8),
            group_messaging: self.flag(s, "GroupMessaging")?,
            nr_of_rx_pdo: self.optional_int(s, "NrOfRXPDO", 512)?.map(|v| v as u16),
            nr_of_tx_pdo: self.optional_int(s, "NrOfTXPDO", 512)?.map(|v| v as u16),
            lss_supported: self.flag(s, "LSS_Supported")?,
            compact_pdo: self.optional_int(s, "CompactPDO", 255)?.map(|v| v as u8),
        })
    }

    /// `[DummyUsage]` `Dummy0001..=Dummy0007`: the data types that may stand as dummies in a
    /// PDO mapping.
    fn dummy_usage(&mut self) -> Result<BTreeSet<u16>, EdsError> {
        let mut set = BTreeSet::new();
        if let Some(s) = self.ini.section("DummyUsage") {
            for t in 1..=7u16 {
                if self.flag(s, &format!("Dummy{t:04}"))? {
                    set.insert(t);
                }
            }
        }
        Ok(set)
    }

    fn comments(&mut self) -> Result<Vec<String>, EdsError> {
        let Some(s) = self.ini.section("Comments") else { return Ok(Vec::new()) };
        let Some(lines) = s.get("Lines") else { return Ok(Vec::new()) };
        let n = self.integer(s, lines, 0, 0xFFFF, "comment lines")?;
        let found: Vec<String> =
            (1..=n).filter_map(|k| s.get(&format!("Line{k}")).map(|e| e.value.to_string())).collect();
        if found.len() as i128 != n {
            let (line, section) = (lines.line, s.name.to_string());
            self.warn(
                Some(line),
                EdsWarningKind::CountMismatch { section, key: "Lines", declared: n as u32, found: found.len() as u32 },
            );
        }
        Ok(found)
    }

    fn commissioning(&mut self) -> Result<Option<Commissioning>, EdsError> {
        let Some(s) = self.ini.section("DeviceComissioning") else { return Ok(None) };
        let text = |k: &str| s.get(k).map(|e| e.value.to_string());
        let u32_of = |k: &str| self.optional_int(s, k, i128::from(u32::MAX)).map(|v| v.map(|v| v as u32));
        let node_id = match s.get("NodeID") {
            Some(e) => Some(self.integer(s, e, 1, 127, "node id")? as u8),
            None => None,
        };
        Ok(Some(Commissioning {
            node_id,
            node_name: text("NodeName"),
            baud_rate_kbit: u32_of("Baudrate")?,
            net_number: u32_of("NetNumber")?,
            network_name: text("NetworkName"),
            canopen_manager: s.get("CANopenManager").map(|_| self.flag(s, "CANopenManager")).transpose()?,
            lss_serial_number: u32_of("LSS_SerialNumber")?,
        }))
    }

    /// Every object section, then every sub-index section into its object.
    fn objects(&mut self) -> Result<BTreeMap<u16, Object>, EdsError> {
        let mut objects = BTreeMap::new();
        let mut subs = Vec::new();
        let ini = std::mem::take(&mut self.ini);
        for s in &ini.sections {
            let kind = classify(s.name).map_err(|v| {
                self.at(
                    s.line,
                    EdsProblem::OutOfRange {
                        section: s.name.into(),
                        key: "sub-index".into(),
                        value: v,
                        min: 0,
                        max: 255,
                        what: "sub-index".into(),
                    },
                )
            })?;
            match kind {
                Kind::Object(index) => {
                    let o = self.object(&ini, s, index)?;
                    objects.insert(index, o);
                }
                Kind::Sub(index, sub) => subs.push((s, index, sub)),
                Kind::Compact(_) => {}
                Kind::Other if KNOWN.iter().any(|k| k.eq_ignore_ascii_case(s.name)) => {}
                Kind::Other => self.warn(Some(s.line), EdsWarningKind::Ignored { section: s.name.into() }),
            }
        }
        for (s, index, sub) in subs {
            let Some(o) = objects.get_mut(&index) else {
                return Err(self.at(s.line, EdsProblem::SubIndexWithoutObject { section: s.name.into(), index }));
            };
            if o.object_type.is_single() {
                let object_type = o.object_type.code();
                return Err(
                    self.at(s.line, EdsProblem::SubIndexOfSingleValue { section: s.name.into(), index, object_type })
                );
            }
            let v = self.variable(s, None)?;
            o.subs.insert(sub, v);
            self.source.lines.insert((index, sub), s.line);
        }
        for (&index, o) in &objects {
            let Some(s) = ini.section(&format!("{index:04X}")) else { continue };
            if let Some(e) = s.get("SubNumber").filter(|_| !o.object_type.is_single()) {
                let declared = self.integer(s, e, 0, 256, "sub-index count")? as u32;
                if declared != o.subs.len() as u32 {
                    let kind = EdsWarningKind::CountMismatch {
                        section: s.name.into(),
                        key: "SubNumber",
                        declared,
                        found: o.subs.len() as u32,
                    };
                    self.warnings.push(EdsWarning { line: Some(e.line), kind });
                }
            }
        }
        self.ini = ini;
        Ok(objects)
    }

    /// The object of section `s` (index `index`): a single value, or an ARRAY/RECORD whose
    /// sub-indices follow in their own sections or come from `CompactSubObj`.
    fn object(&mut self, ini: &Ini<'a>, s: &Section<'a>, index: u16) -> Result<Object, EdsError> {
        let name = self.required(s, "ParameterName")?.value.to_string();
        let object_type = match s.get("ObjectType") {
            None => ObjectType::Var,
            Some(e) => {
                let code = self.integer(s, e, 0, 0xFF, "object code")? as u32;
                ObjectType::from_code(code)
                    .ok_or_else(|| self.at(e.line, EdsProblem::UnknownObjectType { section: s.name.into(), code }))?
            }
        };
        self.source.objects.insert(index, s.line);
        let category = ObjectCategory::of_index(index);
        if object_type.is_single() {
            let domain = (object_type == ObjectType::Domain).then_some(DataType::Domain);
            let v = self.variable(s, domain)?;
            self.source.lines.insert((index, 0), s.line);
            return Ok(Object { name, object_type, category, subs: BTreeMap::from([(0, v)]) });
        }
        let mut o = Object { name, object_type, category, subs: BTreeMap::new() };
        if let Some(e) = s.get("CompactSubObj") {
            if object_type != ObjectType::Array {
                return Err(self.at(e.line, EdsProblem::CompactNotArray { section: s.name.into() }));
            }
            let n = self.integer(s, e, 0, 254, "CompactSubObj")? as u8;
            self.compact(ini, s, index, n, &mut o)?;
        }
        Ok(o)
    }

    /// The sub-indices of a compact ARRAY (CiA 306 §4.5.2.4): sub-index 0 (UNSIGNED8, ro, the
    /// count `n`), 1..=n as the object section describes them, named by `[xxxxName]` and
    /// valued by `[xxxxValue]` (DCF) where those give one.
    fn compact(&mut self, ini: &Ini<'a>, s: &Section<'a>, index: u16, n: u8, o: &mut Object) -> Result<(), EdsError> {
        let template = self.variable(s, None)?;
        let count = Variable::new("Number of entries", DataType::Unsigned8, AccessType::Ro)
            .with_default(Value::Integer(i128::from(n)));
        o.subs.insert(0, count);
        let names = ini.section(&format!("{index:04X}Name"));
        let values = ini.section(&format!("{index:04X}Value"));
        for k in 1..=n {
            let mut v = template.clone();
            v.name = names
                .and_then(|ns| ns.get(&k.to_string()))
                .map_or_else(|| format!("{}{k}", o.name), |e| e.value.into());
            if let Some(e) = values.and_then(|vs| vs.get(&k.to_string())) {
                let vs = values.unwrap_or(s);
                v.parameter = self.value(vs, e, v.data_type)?;
            }
            o.subs.insert(k, v);
        }
        for sub in 0..=n {
            self.source.lines.insert((index, sub), s.line);
        }
        Ok(())
    }

    /// A variable from the keys of section `s`; `data_type`: the type to assume when the
    /// section has no `DataType` (DOMAIN objects).
    fn variable(&mut self, s: &Section<'a>, data_type: Option<DataType>) -> Result<Variable, EdsError> {
        let name = self.required(s, "ParameterName")?.value.to_string();
        let data_type = match (s.get("DataType"), data_type) {
            (Some(e), _) => {
                let code = self.integer(s, e, 0, 0xFFFF, "data type index")? as u16;
                let t = DataType::from_code(code);
                if matches!(t, DataType::Other(_)) {
                    self.warn(Some(e.line), EdsWarningKind::UnknownDataType { section: s.name.into(), code });
                }
                t
            }
            (None, Some(t)) => t,
            (None, None) => self.required(s, "DataType").map(|_| DataType::Domain)?,
        };
        let access_entry = self.required(s, "AccessType")?;
        let access = AccessType::from_keyword(access_entry.value).ok_or_else(|| {
            self.at(
                access_entry.line,
                EdsProblem::UnknownAccessType { section: s.name.into(), value: access_entry.value.into() },
            )
        })?;
        let mut v = Variable::new(name, data_type, access);
        v.pdo_mapping = self.flag(s, "PDOMapping")?;
        let value_of = |key: &str| -> Result<Option<Value>, EdsError> {
            match s.get(key) {
                Some(e) => self.value(s, e, data_type),
                None => Ok(None),
            }
        };
        v.default = value_of("DefaultValue")?;
        v.parameter = value_of("ParameterValue")?;
        v.low_limit = value_of("LowLimit")?;
        v.high_limit = value_of("HighLimit")?;
        self.check_limits(s, &v)?;
        Ok(v)
    }

    /// The value of entry `e` of section `s` as type `t`.
    fn value(&self, s: &Section<'_>, e: &Entry<'_>, t: DataType) -> Result<Option<Value>, EdsError> {
        let (section, key, value) = (s.name.to_string(), e.key.to_string(), e.value.to_string());
        parse_value(t, e.value).map_err(|err| {
            let problem = match err {
                ValueError::NotInteger => EdsProblem::NotANumber { section, key, value },
                ValueError::OutOfRange { min, max } => {
                    EdsProblem::OutOfRange { section, key, value, min, max, what: t.name() }
                }
                ValueError::NotReal => {
                    EdsProblem::InvalidValue { section, key, value, data_type: t, reason: "not a decimal real" }
                }
                ValueError::NotHex => EdsProblem::InvalidValue {
                    section,
                    key,
                    value,
                    data_type: t,
                    reason: "not pairs of hexadecimal digits",
                },
                ValueError::NodeIdNotInteger => EdsProblem::InvalidValue {
                    section,
                    key,
                    value,
                    data_type: t,
                    reason: "$NODEID is only for integers",
                },
            };
            self.at(e.line, problem)
        })
    }

    /// `LowLimit <= HighLimit` (an error otherwise); default and parameter values within
    /// them (a warning otherwise). Only integer and real limits are compared.
    fn check_limits(&mut self, s: &Section<'_>, v: &Variable) -> Result<(), EdsError> {
        let num = |x: &Option<Value>| match x {
            Some(Value::Integer(n)) => Some(*n as f64),
            Some(Value::Real(r)) => Some(*r),
            _ => None,
        };
        let (lo, hi) = (num(&v.low_limit), num(&v.high_limit));
        if let (Some(l), Some(h)) = (lo, hi) {
            if l > h {
                let line = s.get("LowLimit").map_or(s.line, |e| e.line);
                let text = |k: &str| s.get(k).map(|e| e.value.to_string()).unwrap_or_default();
                let problem = EdsProblem::LimitsReversed {
                    section: s.name.into(),
                    low: text("LowLimit"),
                    high: text("HighLimit"),
                };
                return Err(self.at(line, problem));
            }
        }
        for (key, x) in [("DefaultValue", &v.default), ("ParameterValue", &v.parameter)] {
            if let Some(x) = num(x) {
                if lo.is_some_and(|l| x < l) || hi.is_some_and(|h| x > h) {
                    let line = s.get(key).map(|e| e.line);
                    self.warn(line, EdsWarningKind::OutsideLimits { section: s.name.into(), key });
                }
            }
        }
        Ok(())
    }

    /// The three object lists: each object's category, and the warnings for objects listed
    /// without a section, sections in no list, counts that differ.
    fn object_lists(&mut self, objects: &mut BTreeMap<u16, Object>) -> Result<(), EdsError> {
        let mut listed = BTreeSet::new();
        for category in ObjectCategory::ALL {
            let list = category.section();
            let Some(s) = self.ini.section(list).cloned() else { continue };
            let mut found = 0u32;
            for e in s.entries.iter().filter(|e| e.key.bytes().all(|b| b.is_ascii_digit())) {
                found += 1;
                let index = self.integer(&s, e, 0, 0xFFFF, "object index")? as u16;
                match objects.get_mut(&index) {
                    Some(o) => {
                        o.category = category;
                        listed.insert(index);
                    }
                    None => self.warn(Some(e.line), EdsWarningKind::ListedWithoutSection { list, index }),
                }
            }
            if let Some(e) = s.get("SupportedObjects") {
                let declared = self.integer(&s, e, 0, 0xFFFF, "object count")? as u32;
                if declared != found {
                    let kind = EdsWarningKind::CountMismatch {
                        section: s.name.into(),
                        key: "SupportedObjects",
                        declared,
                        found,
                    };
                    self.warn(Some(e.line), kind);
                }
            }
        }
        for &index in objects.keys().filter(|i| !listed.contains(i)) {
            let line = self.source.objects.get(&index).copied();
            self.warnings.push(EdsWarning { line, kind: EdsWarningKind::NotListed { index } });
        }
        Ok(())
    }

    /// `NrOfRXPDO` / `NrOfTXPDO` against the communication objects present.
    fn check_pdo_counts(&mut self, d: &DeviceInfo, objects: &BTreeMap<u16, Object>) {
        for (key, declared, range) in
            [("NrOfRXPDO", d.nr_of_rx_pdo, 0x1400..=0x15FF), ("NrOfTXPDO", d.nr_of_tx_pdo, 0x1800..=0x19FF)]
        {
            let found = objects.range(range).count() as u16;
            if let Some(declared) = declared.filter(|&n| n != found) {
                let line = self.ini.section("DeviceInfo").and_then(|s| s.get(key)).map(|e| e.line);
                self.warn(line, EdsWarningKind::PdoCount { key, declared, found });
            }
        }
    }
}
