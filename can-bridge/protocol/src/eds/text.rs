//! Bytes to text. CiA 306 files are ASCII; tools on Windows write names with `°`, `µ` or
//! umlauts in Windows-1252, others in UTF-8 (some with a byte-order mark). Valid UTF-8 is
//! taken as such, anything else as Latin-1 (each byte its code point: Windows-1252 differs
//! only in 0x80..=0x9F, characters that do not appear in EDS names).

use std::borrow::Cow;

/// The text of an EDS/DCF file's bytes.
pub(crate) fn decode(bytes: &[u8]) -> Cow<'_, str> {
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    match std::str::from_utf8(bytes) {
        Ok(s) => Cow::Borrowed(s),
        Err(_) => Cow::Owned(bytes.iter().map(|&b| char::from(b)).collect()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn utf8_bom_and_latin1() {
        assert_eq!(decode(b"\xEF\xBB\xBF[A]"), "[A]");
        assert_eq!(decode("µ".as_bytes()), "µ");
        assert_eq!(decode(b"Temperatur \xB0C"), "Temperatur °C");
    }
}
