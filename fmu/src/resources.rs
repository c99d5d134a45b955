//! The `fmuResourceLocation` of `fmi2Instantiate` (FMI 2.0.2 §2.1.6: a URI after RFC 3986, "file" scheme
//! for an unpacked FMU) turned into a directory path.
//!
//! Accepted: `file:///abs/path` (the usual form), `file:/abs/path` (the short form some importers
//! write), `file://localhost/abs/path`, each with percent-encoded octets decoded (`%20` → space; the
//! decoded bytes must be UTF-8), and, for importers that ignore the URI rule, a plain absolute path. A
//! query or fragment ends the path. Refused, with an error naming the location: another scheme, another
//! host, a relative path, a malformed escape (`%2`, `%zz`), an encoded NUL.

use std::path::PathBuf;

/// Why a resource location was refused.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("resource location `{location}`: {reason}")]
pub struct ResourceError {
    /// The location as given.
    pub location: String,
    /// What is wrong with it.
    pub reason: String,
}

/// The directory a resource location names.
pub fn resource_path(location: &str) -> Result<PathBuf, ResourceError> {
    let bad = |reason: &str| ResourceError { location: location.to_string(), reason: reason.to_string() };
    let path = if let Some(rest) = strip_prefix_ignore_case(location, "file:") {
        let rest = rest.split(['?', '#']).next().unwrap_or("");
        if let Some(authority_and_path) = rest.strip_prefix("//") {
            let (host, path) = match authority_and_path.find('/') {
                Some(i) => authority_and_path.split_at(i),
                None => (authority_and_path, ""),
            };
            if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
                return Err(bad(&format!("host `{host}` is not this machine (use file:///path)")));
            }
            if path.is_empty() {
                return Err(bad("no path after the host"));
            }
            path
        } else if rest.starts_with('/') {
            rest
        } else {
            return Err(bad("a file URI needs an absolute path (file:///path)"));
        }
    } else if location.contains("://") || location.split_once(':').is_some_and(|(s, _)| s.len() > 1 && !s.contains('/'))
    {
        return Err(bad("only the file scheme is supported"));
    } else if location.starts_with('/') {
        // a plain path: taken as it is, without percent-decoding
        return Ok(PathBuf::from(location));
    } else {
        return Err(bad("neither a file URI nor an absolute path"));
    };
    let decoded = percent_decode(path).map_err(|r| bad(&r))?;
    Ok(PathBuf::from(decoded))
}

fn strip_prefix_ignore_case<'a>(s: &'a str, prefix: &str) -> Option<&'a str> {
    (s.len() >= prefix.len() && s.is_char_boundary(prefix.len()) && s[..prefix.len()].eq_ignore_ascii_case(prefix))
        .then(|| &s[prefix.len()..])
}

/// RFC 3986 §2.1 percent-decoding of a path.
pub fn percent_decode(s: &str) -> Result<String, String> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = bytes.get(i + 1..i + 3).ok_or_else(|| format!("incomplete escape at byte {i}"))?;
            let hex = std::str::from_utf8(hex).map_err(|_| format!("bad escape at byte {i}"))?;
            let b = u8::from_str_radix(hex, 16).map_err(|_| format!("bad escape `%{hex}` at byte {i}"))?;
            if b == 0 {
                return Err("encoded NUL in the path".into());
            }
            out.push(b);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| "the decoded path is not UTF-8".into())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_three_file_forms_name_the_same_directory() {
        let want = PathBuf::from("/tmp/fmu x/resources");
        for uri in [
            "file:///tmp/fmu%20x/resources",
            "file:/tmp/fmu%20x/resources",
            "file://localhost/tmp/fmu%20x/resources",
            "FILE://LOCALHOST/tmp/fmu%20x/resources",
            "file:///tmp/fmu%20x/resources?x=1#frag",
        ] {
            assert_eq!(resource_path(uri).unwrap(), want, "{uri}");
        }
        // a trailing slash is kept (it names the same directory)
        assert_eq!(resource_path("file:///r/").unwrap(), PathBuf::from("/r/"));
        // a plain absolute path is taken literally (no decoding)
        assert_eq!(resource_path("/tmp/a%20b").unwrap(), PathBuf::from("/tmp/a%20b"));
    }

    #[test]
    fn percent_decoding_round_trips_every_byte_but_nul() {
        // property: encoding every byte of a UTF-8 path as %XX and decoding gives it back
        let path = "/ü/é ß/%/#?/a+b/\u{1F600}";
        let encoded: String = path.bytes().map(|b| format!("%{b:02X}")).collect();
        assert_eq!(percent_decode(&encoded).unwrap(), path);
        assert_eq!(percent_decode(&encoded.to_lowercase()).unwrap(), path);
        assert!(percent_decode("/a%00b").is_err());
        assert!(percent_decode("/a%2").is_err());
        assert!(percent_decode("/a%zz").is_err());
        assert!(percent_decode("/%C3").is_err(), "a cut UTF-8 sequence is refused");
    }

    #[test]
    fn foreign_locations_are_refused_with_the_location_named() {
        for bad in ["http://host/x", "file://otherhost/x", "file:relative/x", "relative/x", "file://", "C:\\x"] {
            let e = resource_path(bad).unwrap_err();
            assert_eq!(e.location, bad);
            assert!(e.to_string().contains(bad));
        }
    }
}
