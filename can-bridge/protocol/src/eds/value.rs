//! Values as CiA 306 §4.6.3 writes them: integers in decimal, `0x` hexadecimal or `0` octal,
//! `$NODEID+<integer>` expressions, decimal reals, text, hexadecimal bytes; and back.

use super::types::{DataType, Value, ValueClass};

/// Why a value is refused (the caller adds section, key and line).
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum ValueError {
    /// Not an integer of the three notations.
    NotInteger,
    /// Outside the data type's range.
    OutOfRange { min: i128, max: i128 },
    /// Not a decimal real.
    NotReal,
    /// Not pairs of hexadecimal digits.
    NotHex,
    /// `$NODEID` in a value of a type that is not an integer.
    NodeIdNotInteger,
}

/// An unsigned integer literal: `0x`/`0X` hexadecimal, a leading `0` octal, else decimal,
/// with an optional sign. `hex` tells whether it was written in hexadecimal (or octal).
pub(crate) fn parse_integer(text: &str) -> Option<(i128, bool)> {
    let t = text.trim();
    let (negative, t) = match t.as_bytes().first() {
        Some(b'-') => (true, &t[1..]),
        Some(b'+') => (false, &t[1..]),
        _ => (false, t),
    };
    let (digits, radix) = if let Some(h) = t.strip_prefix("0x").or_else(|| t.strip_prefix("0X")) {
        (h, 16)
    } else if t.len() > 1 && t.starts_with('0') {
        (&t[1..], 8)
    } else {
        (t, 10)
    };
    // from_str_radix accepts a sign of its own: refuse a second one
    if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_alphanumeric()) {
        return None;
    }
    let v = i128::from_str_radix(digits, radix).ok()?;
    Some((if negative { -v } else { v }, radix != 10))
}

/// An integer or `$NODEID` expression: `5`, `0x180`, `$NODEID`, `$NODEID+0x180`,
/// `0x180+$NODEID` (case-insensitive, blanks ignored).
fn parse_integer_expr(text: &str) -> Result<(Value, bool), ValueError> {
    let compact: String = text.chars().filter(|c| !c.is_whitespace()).collect();
    let upper = compact.to_ascii_uppercase();
    if let Some(at) = upper.find("$NODEID") {
        let rest = format!("{}{}", &compact[..at], &compact[at + "$NODEID".len()..]);
        let offset = rest.trim_matches('+');
        if rest.matches('+').count() > 1 || offset.contains("$NODEID") {
            return Err(ValueError::NotInteger);
        }
        if offset.is_empty() {
            return Ok((Value::NodeIdPlus(0), false));
        }
        let (v, hex) = parse_integer(offset).ok_or(ValueError::NotInteger)?;
        return Ok((Value::NodeIdPlus(v), hex));
    }
    let (v, hex) = parse_integer(&compact).ok_or(ValueError::NotInteger)?;
    Ok((Value::Integer(v), hex))
}

/// Reads `text` as a value of type `t`. `Ok(None)`: an empty value of a numeric or unknown
/// type (no value); an empty text or byte string is a value.
pub(crate) fn parse_value(t: DataType, text: &str) -> Result<Option<Value>, ValueError> {
    let text = text.trim();
    let class = t.class();
    if text.is_empty() {
        return Ok(match class {
            ValueClass::Text => Some(Value::Text(String::new())),
            ValueClass::Bytes => Some(Value::Bytes(Vec::new())),
            _ => None,
        });
    }
    if text.to_ascii_uppercase().contains("$NODEID") && !matches!(class, ValueClass::Integer { .. }) {
        return Err(ValueError::NodeIdNotInteger);
    }
    Ok(Some(match class {
        ValueClass::Integer { signed, bits } => {
            let (v, hex) = parse_integer_expr(text)?;
            let (min, max) = t.integer_bounds().unwrap_or((i128::MIN, i128::MAX));
            let fix = |n: i128| {
                // a hexadecimal (or octal) pattern of a signed type is its two's complement
                if signed && hex && n > max && n < (1i128 << bits) {
                    n - (1i128 << bits)
                } else {
                    n
                }
            };
            let v = match v {
                Value::Integer(n) => Value::Integer(fix(n)),
                Value::NodeIdPlus(n) => Value::NodeIdPlus(fix(n)),
                other => other,
            };
            let n = match v {
                Value::Integer(n) | Value::NodeIdPlus(n) => n,
                _ => 0,
            };
            if n < min || n > max {
                return Err(ValueError::OutOfRange { min, max });
            }
            v
        }
        ValueClass::Real { .. } => Value::Real(text.parse::<f64>().map_err(|_| ValueError::NotReal)?),
        ValueClass::Text => Value::Text(text.to_string()),
        ValueClass::Bytes => match parse_hex_bytes(text) {
            Some(b) => Value::Bytes(b),
            None if t == DataType::Domain => Value::Raw(text.to_string()),
            None => return Err(ValueError::NotHex),
        },
        ValueClass::Opaque => Value::Raw(text.to_string()),
    }))
}

/// Pairs of hexadecimal digits, blanks between bytes allowed (as Python's `bytes.fromhex`).
fn parse_hex_bytes(text: &str) -> Option<Vec<u8>> {
    let digits: Vec<u8> = text.bytes().filter(|b| !b.is_ascii_whitespace()).collect();
    if !digits.len().is_multiple_of(2) || !digits.iter().all(u8::is_ascii_hexdigit) {
        return None;
    }
    let nibble = |b: u8| char::from(b).to_digit(16).unwrap_or(0) as u8;
    Some(digits.chunks(2).map(|p| (nibble(p[0]) << 4) | nibble(p[1])).collect())
}

/// `text` with line breaks made blanks and surrounding blanks trimmed (what the reader
/// would give back), and a `;` after a blank (an inline comment to the reader) made `,`.
pub(crate) fn clean_text(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut prev_blank = false;
    for c in text.chars() {
        let c = match c {
            '\r' | '\n' => ' ',
            ';' if prev_blank => ',',
            c => c,
        };
        prev_blank = c.is_whitespace();
        out.push(c);
    }
    out.trim().to_string()
}

/// `v` as CiA 306 writes it for type `t`: signed integers in decimal, unsigned ones from 10 on
/// in hexadecimal, `$NODEID+0x…`, reals in the shortest form that reads back the same,
/// bytes as hexadecimal digits.
pub(crate) fn format_value(t: DataType, v: &Value) -> String {
    let signed = matches!(t.class(), ValueClass::Integer { signed: true, .. });
    match v {
        Value::Integer(n) if !signed && *n >= 10 => format!("0x{n:X}"),
        Value::Integer(n) => n.to_string(),
        Value::NodeIdPlus(n) if *n >= 0 => format!("$NODEID+0x{n:X}"),
        Value::NodeIdPlus(n) => format!("{n}+$NODEID"),
        Value::Real(x) => format!("{x:?}"),
        Value::Text(s) | Value::Raw(s) => clean_text(s),
        Value::Bytes(b) => b.iter().map(|x| format!("{x:02X}")).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integer_notations() {
        assert_eq!(parse_integer("10"), Some((10, false)));
        assert_eq!(parse_integer("0x1A"), Some((26, true)));
        assert_eq!(parse_integer("010"), Some((8, true)), "a leading 0 is octal (CiA 306 §4.6.3)");
        assert_eq!(parse_integer("0"), Some((0, false)));
        assert_eq!(parse_integer("-3"), Some((-3, false)));
        assert_eq!(parse_integer("0x"), None);
        assert_eq!(parse_integer("--3"), None);
        assert_eq!(parse_integer("09"), None);
        assert_eq!(parse_integer("1.5"), None);
    }

    #[test]
    fn typed_values() {
        use DataType as D;
        let int = |t, s| parse_value(t, s);
        assert_eq!(int(D::Integer16, "0xFFFF"), Ok(Some(Value::Integer(-1))), "two's complement");
        assert_eq!(int(D::Integer32, "0x80000000"), Ok(Some(Value::Integer(i128::from(i32::MIN)))));
        assert_eq!(int(D::Integer64, "0xFFFFFFFFFFFFFFF6"), Ok(Some(Value::Integer(-10))));
        assert_eq!(int(D::Unsigned8, "256"), Err(ValueError::OutOfRange { min: 0, max: 255 }));
        assert_eq!(int(D::Integer8, "200"), Err(ValueError::OutOfRange { min: -128, max: 127 }), "decimal");
        assert_eq!(int(D::Unsigned32, "$NODEID+0x180"), Ok(Some(Value::NodeIdPlus(0x180))));
        assert_eq!(int(D::Unsigned32, "1280+$NODEID"), Ok(Some(Value::NodeIdPlus(1280))));
        assert_eq!(int(D::Unsigned32, "$nodeid"), Ok(Some(Value::NodeIdPlus(0))));
        assert_eq!(int(D::Unsigned32, " $NODEID + 0x40000180 "), Ok(Some(Value::NodeIdPlus(0x4000_0180))));
        assert_eq!(int(D::Unsigned32, "$NODEID+$NODEID"), Err(ValueError::NotInteger));
        assert_eq!(int(D::Unsigned32, "1+$NODEID+2"), Err(ValueError::NotInteger));
        assert_eq!(int(D::Unsigned16, ""), Ok(None));
        assert_eq!(int(D::Real32, "5.2"), Ok(Some(Value::Real(5.2))));
        assert_eq!(int(D::Real32, "$NODEID"), Err(ValueError::NodeIdNotInteger));
        assert_eq!(int(D::VisibleString, "TEST DEVICE"), Ok(Some(Value::Text("TEST DEVICE".into()))));
        assert_eq!(int(D::VisibleString, ""), Ok(Some(Value::Text(String::new()))));
        assert_eq!(int(D::OctetString, "01 AB"), Ok(Some(Value::Bytes(vec![1, 0xAB]))));
        assert_eq!(int(D::OctetString, "1AB"), Err(ValueError::NotHex));
        assert_eq!(int(D::OctetString, "+1"), Err(ValueError::NotHex));
        assert_eq!(int(D::Domain, "file.bin"), Ok(Some(Value::Raw("file.bin".into()))));
        assert_eq!(int(D::Other(0x40), "0x3"), Ok(Some(Value::Raw("0x3".into()))));
    }

    #[test]
    fn formats_read_back() {
        use DataType as D;
        for (t, v) in [
            (D::Unsigned32, Value::Integer(0x6041_0010)),
            (D::Integer16, Value::Integer(-32768)),
            (D::Unsigned32, Value::NodeIdPlus(0x180)),
            (D::Unsigned32, Value::NodeIdPlus(0)),
            (D::Real64, Value::Real(-1.0e-300)),
            (D::Real32, Value::Real(5.2)),
            (D::OctetString, Value::Bytes(vec![0, 0xFF])),
            (D::VisibleString, Value::Text("a = b: c".into())),
        ] {
            assert_eq!(parse_value(t, &format_value(t, &v)), Ok(Some(v.clone())), "{v:?}");
        }
        assert_eq!(clean_text(" a\nb ;c;d "), "a b ,c;d");
    }
}
