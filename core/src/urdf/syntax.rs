//! Step 0: the URDF text itself, read with `quick-xml` before `urdf-rs` sees it, so that a truncated or
//! malformed file, or an attribute value that is not what URDF expects, is reported at its line and column.
//!
//! `urdf-rs` parses the XML, re-serializes it and deserializes that copy with `serde-xml-rs`, so its own
//! errors carry no position in the user's file (and some carry no element either: "missing field `link`",
//! "invalid float literal"). This pass checks, in document order, and stops at the first problem:
//! - well-formed XML (tags closed, end tags matching, quotes closed): a file cut short says which tag is
//!   still open and where it was opened;
//! - the attributes `urdf-rs` requires (`<link name>`, `<joint name type>`, `<parent link>`, `<child link>`,
//!   `<mass value>`, the six of `<inertia>`) are present;
//! - every numeric attribute of the URDF specification (<http://wiki.ros.org/urdf/XML>) holds the number of
//!   floating-point values it must (`xyz`, `rpy`: 3; `rgba`: 4; `effort`: 1, ...), and `<joint type>` is one
//!   of the seven URDF joint types.
//!
//! Positions are 1-based; the column counts characters (not bytes) from the start of the line.

use crate::error::{Error, Result};
use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;

/// How many whitespace-separated floats an attribute of an element holds (`None`: any count ≥ 1).
struct NumericAttr {
    element: &'static str,
    attribute: &'static str,
    count: Option<usize>,
}

const fn num(element: &'static str, attribute: &'static str, count: usize) -> NumericAttr {
    NumericAttr { element, attribute, count: Some(count) }
}

/// The numeric attributes of URDF, declared once.
const NUMERIC: &[NumericAttr] = &[
    num("origin", "xyz", 3),
    num("origin", "rpy", 3),
    num("origin", "quat_xyzw", 4),
    num("axis", "xyz", 3),
    num("mass", "value", 1),
    num("inertia", "ixx", 1),
    num("inertia", "ixy", 1),
    num("inertia", "ixz", 1),
    num("inertia", "iyy", 1),
    num("inertia", "iyz", 1),
    num("inertia", "izz", 1),
    num("limit", "lower", 1),
    num("limit", "upper", 1),
    num("limit", "effort", 1),
    num("limit", "velocity", 1),
    num("limit", "acceleration", 1),
    num("limit", "deceleration", 1),
    num("limit", "jerk", 1),
    num("dynamics", "damping", 1),
    num("dynamics", "friction", 1),
    num("safety_controller", "soft_lower_limit", 1),
    num("safety_controller", "soft_upper_limit", 1),
    num("safety_controller", "k_position", 1),
    num("safety_controller", "k_velocity", 1),
    num("mimic", "multiplier", 1),
    num("mimic", "offset", 1),
    num("calibration", "rising", 1),
    num("calibration", "falling", 1),
    num("box", "size", 3),
    num("cylinder", "radius", 1),
    num("cylinder", "length", 1),
    num("capsule", "radius", 1),
    num("capsule", "length", 1),
    num("sphere", "radius", 1),
    num("mesh", "scale", 3),
    num("color", "rgba", 4),
];

/// Attributes `urdf-rs` cannot do without, per element (`<parent>`/`<child>` only inside `<joint>`).
const REQUIRED: &[(&str, &[&str])] = &[
    ("link", &["name"]),
    ("joint", &["name", "type"]),
    ("parent", &["link"]),
    ("child", &["link"]),
    ("mass", &["value"]),
    ("inertia", &["ixx", "ixy", "ixz", "iyy", "iyz", "izz"]),
];

const JOINT_TYPES: &[&str] = &["revolute", "continuous", "prismatic", "fixed", "floating", "planar", "spherical"];

/// 1-based line and column (in characters) of byte `offset` of `text`.
fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line = before.bytes().filter(|&b| b == b'\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, before[line_start..].chars().count() + 1)
}

fn at(text: &str, offset: usize, what: String) -> Error {
    let (line, column) = line_column(text, offset);
    Error::Urdf { message: format!("line {line}, column {column}: {what}") }
}

/// Checks the XML of a URDF text (see the module doc); the error's message starts with `line L, column C:`.
pub(crate) fn check(text: &str) -> Result<()> {
    let mut reader = Reader::from_str(text);
    reader.config_mut().check_end_names = true;
    // open elements: name and the offset of their `<`
    let mut open: Vec<(String, usize)> = Vec::new();
    let mut seen_root = false;
    loop {
        let start = reader.buffer_position() as usize;
        let event = match reader.read_event() {
            Ok(e) => e,
            Err(e) => {
                let what = match (&e, open.last()) {
                    (quick_xml::Error::IllFormed(_), Some((name, o))) => {
                        let (l, c) = line_column(text, *o);
                        format!("{e} (`<{name}>` opened at line {l}, column {c})")
                    }
                    (quick_xml::Error::Syntax(_), _) => format!("{e}; is the file truncated?"),
                    _ => e.to_string(),
                };
                return Err(at(text, reader.error_position() as usize, what));
            }
        };
        if let Event::Start(e) | Event::Empty(e) = &event {
            if !seen_root && e.name().as_ref() != b"robot" {
                let found = String::from_utf8_lossy(e.name().as_ref()).into_owned();
                return Err(at(text, start, format!("expected `<robot>` as the root element, found `<{found}>`")));
            }
            seen_root = true;
        }
        match event {
            Event::Start(e) => {
                element(text, start, &e, open.last().map(|(n, _)| n.as_str()))?;
                open.push((String::from_utf8_lossy(e.name().as_ref()).into_owned(), start));
            }
            Event::Empty(e) => element(text, start, &e, open.last().map(|(n, _)| n.as_str()))?,
            Event::End(_) => {
                open.pop();
            }
            Event::Eof => {
                return match open.last() {
                    Some((name, o)) => {
                        let (l, c) = line_column(text, *o);
                        Err(at(
                            text,
                            text.len(),
                            format!(
                                "unexpected end of file: expected `</{name}>` (closing `<{name}>` opened at line {l}, column {c}); is the file truncated?"
                            ),
                        ))
                    }
                    None if !seen_root => {
                        Err(at(text, text.len(), "no `<robot>` element: is this a URDF file?".into()))
                    }
                    None => Ok(()),
                };
            }
            _ => {}
        }
    }
}

/// Checks the attributes of one element whose `<` is at byte `start`.
fn element(text: &str, start: usize, e: &BytesStart<'_>, parent: Option<&str>) -> Result<()> {
    let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
    // where an attribute is: its name inside the tag's text (the tag starts at `start + 1`, after `<`)
    let raw: &[u8] = e;
    let attr_offset = |attr: &str| {
        let needle = attr.as_bytes();
        let found = raw.windows(needle.len() + 1).position(|w| {
            w[..needle.len()] == *needle && (w[needle.len()] == b'=' || w[needle.len()].is_ascii_whitespace())
        });
        start + 1 + found.unwrap_or(0)
    };
    let mut attrs: Vec<(String, String)> = Vec::new();
    for a in e.attributes() {
        let a = a.map_err(|err| at(text, start, format!("`<{name}>`: {err}")))?;
        let key = String::from_utf8_lossy(a.key.as_ref()).into_owned();
        let value = a.unescape_value().map_err(|err| at(text, attr_offset(&key), format!("`{key}`: {err}")))?;
        attrs.push((key, value.into_owned()));
    }
    let get = |k: &str| attrs.iter().find(|(key, _)| key == k).map(|(_, v)| v.as_str());
    // `<link>` and `<joint>` of the robot (a `<transmission>` has a `<joint>` of its own), `<parent>` and
    // `<child>` of a joint
    let applies = match name.as_str() {
        "link" | "joint" => parent == Some("robot"),
        "parent" | "child" => parent == Some("joint"),
        _ => true,
    };
    for (_, required) in REQUIRED.iter().filter(|(el, _)| applies && *el == name) {
        if let Some(missing) = required.iter().find(|k| get(k).is_none()) {
            return Err(at(text, start, format!("`<{name}>` has no `{missing}` attribute (URDF requires it)")));
        }
    }
    for spec in NUMERIC.iter().filter(|s| s.element == name) {
        let Some(value) = get(spec.attribute) else { continue };
        let parsed: Vec<Option<f64>> = value.split_whitespace().map(|v| v.parse::<f64>().ok()).collect();
        let ok = parsed.iter().all(Option::is_some)
            && match spec.count {
                Some(n) => parsed.len() == n,
                None => !parsed.is_empty(),
            };
        if !ok {
            let expected = match spec.count {
                Some(1) => "a number".to_string(),
                Some(n) => format!("{n} numbers separated by spaces"),
                None => "numbers separated by spaces".to_string(),
            };
            return Err(at(
                text,
                attr_offset(spec.attribute),
                format!("`<{name} {}=\"{value}\">`: expected {expected}", spec.attribute),
            ));
        }
    }
    if name == "joint" && applies {
        if let Some(t) = get("type").filter(|t| !JOINT_TYPES.contains(t)) {
            return Err(at(
                text,
                attr_offset("type"),
                format!("`<joint type=\"{t}\">`: expected one of {}", JOINT_TYPES.join(", ")),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_and_column_count_characters() {
        let t = "ab\ncdé\nf";
        assert_eq!(line_column(t, 0), (1, 1));
        assert_eq!(line_column(t, 3), (2, 1));
        assert_eq!(line_column(t, 8), (3, 1));
        // past the two-byte é
        assert_eq!(line_column(t, 7), (2, 4));
        assert_eq!(line_column(t, 99), (3, 2));
    }

    fn message(text: &str) -> String {
        match check(text) {
            Err(Error::Urdf { message }) => message,
            other => panic!("expected an error, got {other:?}"),
        }
    }

    #[test]
    fn a_good_file_passes_and_every_numeric_attribute_is_checked() {
        let good = r#"<robot name="r"><link name="a"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link></robot>"#;
        check(good).unwrap();
        for spec in NUMERIC {
            let n = spec.count.unwrap_or(1);
            let ok = format!("<robot name=\"r\"><{} {}=\"{}\"/></robot>", spec.element, spec.attribute, "1 ".repeat(n));
            if !REQUIRED.iter().any(|(e, _)| *e == spec.element) {
                check(&ok).unwrap();
            }
            let bad = format!("<robot name=\"r\">\n  <{} {}=\"x\"/></robot>", spec.element, spec.attribute);
            let m = message(&bad);
            assert!(m.starts_with("line 2, column 3:") || m.contains(spec.attribute), "{m}");
        }
    }
}
