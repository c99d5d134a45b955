//! Writing: an [`ObjectDictionaryDescription`] as CiA 306-1 text, in the standard's order:
//! `[FileInfo]`, `[DeviceInfo]`, `[DeviceComissioning]` (DCF), `[DummyUsage]`, `[Comments]`, then
//! each object list followed by its objects (`[xxxx]`, then `[xxxxsubN]` for ARRAY and
//! RECORD). Every value is written the way `parse.rs` and python-canopen read it back
//! (`value::format_value`); a line break in a name or string becomes a blank.

use std::fmt::Write as _;

use super::types::{Object, ObjectCategory, Variable, BAUD_RATES_KBIT};
use super::value::{clean_text, format_value};
use super::ObjectDictionaryDescription;

/// Text under construction, one `key=value` a line.
struct Out(String);

impl Out {
    fn section(&mut self, name: &str) {
        if !self.0.is_empty() {
            self.0.push('\n');
        }
        let _ = writeln!(self.0, "[{name}]");
    }

    fn key(&mut self, key: &str, value: impl std::fmt::Display) {
        let _ = writeln!(self.0, "{key}={value}");
    }

    fn text(&mut self, key: &str, value: Option<&String>) {
        if let Some(v) = value {
            self.key(key, clean_text(v));
        }
    }

    fn opt(&mut self, key: &str, value: Option<impl std::fmt::Display>) {
        if let Some(v) = value {
            self.key(key, v);
        }
    }

    fn flag(&mut self, key: &str, value: bool) {
        self.key(key, u8::from(value));
    }
}

impl ObjectDictionaryDescription {
    /// The description as EDS (or, with [`commissioning`](Self::commissioning), DCF) text.
    #[must_use]
    pub fn to_eds(&self) -> String {
        let mut o = Out(String::new());
        o.section("FileInfo");
        let mut fi = self.file_info.clone();
        for (key, value) in fi.keys() {
            o.text(key, value.as_ref());
        }
        self.write_device_info(&mut o);
        if let Some(c) = &self.commissioning {
            o.section("DeviceComissioning");
            if let Some(n) = c.node_id {
                o.key("NodeID", n);
            }
            o.text("NodeName", c.node_name.as_ref());
            o.opt("Baudrate", c.baud_rate_kbit);
            o.opt("NetNumber", c.net_number);
            o.text("NetworkName", c.network_name.as_ref());
            o.opt("CANopenManager", c.canopen_manager.map(u8::from));
            o.opt("LSS_SerialNumber", c.lss_serial_number);
        }
        o.section("DummyUsage");
        for t in 1..=7u16 {
            o.flag(&format!("Dummy{t:04}"), self.dummy_usage.contains(&t));
        }
        o.section("Comments");
        o.key("Lines", self.comments.len());
        for (k, line) in self.comments.iter().enumerate() {
            o.key(&format!("Line{}", k + 1), clean_text(line));
        }
        for category in ObjectCategory::ALL {
            let listed: Vec<(&u16, &Object)> = self.objects.iter().filter(|(_, x)| x.category == category).collect();
            o.section(category.section());
            o.key("SupportedObjects", listed.len());
            for (k, (index, _)) in listed.iter().enumerate() {
                o.key(&(k + 1).to_string(), format_args!("0x{index:04X}"));
            }
            for (&index, object) in listed {
                write_object(&mut o, index, object);
            }
        }
        o.0
    }

    fn write_device_info(&self, o: &mut Out) {
        let d = &self.device_info;
        o.section("DeviceInfo");
        o.text("VendorName", d.vendor_name.as_ref());
        o.opt("VendorNumber", d.vendor_number.map(|v| format!("0x{v:X}")));
        o.text("ProductName", d.product_name.as_ref());
        o.opt("ProductNumber", d.product_number.map(|v| format!("0x{v:X}")));
        o.opt("RevisionNumber", d.revision_number.map(|v| format!("0x{v:X}")));
        o.text("OrderCode", d.order_code.as_ref());
        for rate in BAUD_RATES_KBIT {
            o.flag(&format!("BaudRate_{rate}"), d.baud_rates_kbit.contains(&rate));
        }
        o.flag("SimpleBootUpMaster", d.simple_boot_up_master);
        o.flag("SimpleBootUpSlave", d.simple_boot_up_slave);
        o.opt("Granularity", d.granularity);
        o.opt("DynamicChannelsSupported", d.dynamic_channels_supported);
        o.opt("CompactPDO", d.compact_pdo);
        o.flag("GroupMessaging", d.group_messaging);
        o.opt("NrOfRXPDO", d.nr_of_rx_pdo);
        o.opt("NrOfTXPDO", d.nr_of_tx_pdo);
        o.flag("LSS_Supported", d.lss_supported);
    }
}

/// One object: a single value in its own section; an ARRAY/RECORD's header, then a section
/// per sub-index.
fn write_object(o: &mut Out, index: u16, object: &Object) {
    o.section(&format!("{index:04X}"));
    o.key("ParameterName", clean_text(&object.name));
    o.key("ObjectType", format_args!("0x{:X}", object.object_type.code()));
    if object.object_type.is_single() {
        if let Some(v) = object.subs.get(&0) {
            write_variable(o, v);
        }
        return;
    }
    o.key("SubNumber", object.subs.len());
    for (sub, v) in &object.subs {
        o.section(&format!("{index:04X}sub{sub:X}"));
        o.key("ParameterName", clean_text(&v.name));
        o.key("ObjectType", "0x7");
        write_variable(o, v);
    }
}

fn write_variable(o: &mut Out, v: &Variable) {
    o.key("DataType", format_args!("0x{:04X}", v.data_type.code()));
    o.key("AccessType", v.access.keyword());
    for (key, value) in [
        ("DefaultValue", &v.default),
        ("ParameterValue", &v.parameter),
        ("LowLimit", &v.low_limit),
        ("HighLimit", &v.high_limit),
    ] {
        if let Some(x) = value {
            o.key(key, format_value(v.data_type, x));
        }
    }
    o.flag("PDOMapping", v.pdo_mapping);
}
