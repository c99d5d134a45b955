//! The INI layer: the text as sections of `key=value` lines, each with its line number.
//!
//! Lines are tokenised by the `ini_core` crate (a streaming INI parser that counts lines);
//! this layer adds what CiA 306 and the files in the wild need on top: keys and section names
//! compared without regard to case, blanks trimmed, `#` lines taken as comments and an inline
//! comment (`value ;comment`, a `;` after a blank) cut off as python-canopen's configparser
//! does, a section header with blanks around it accepted, duplicate sections and keys refused.

use std::collections::HashMap;

use ini_core::{Item, Parser};

use super::error::EdsProblem;

/// One `key=value` line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Entry<'a> {
    pub(crate) key: &'a str,
    pub(crate) value: &'a str,
    pub(crate) line: usize,
}

/// One `[section]` and its entries in file order.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Section<'a> {
    pub(crate) name: &'a str,
    pub(crate) line: usize,
    pub(crate) entries: Vec<Entry<'a>>,
}

impl<'a> Section<'a> {
    /// The entry of `key` (case-insensitive).
    pub(crate) fn get(&self, key: &str) -> Option<&Entry<'a>> {
        self.entries.iter().find(|e| e.key.eq_ignore_ascii_case(key))
    }
}

/// The sections of a file, in file order, found by name without regard to case.
#[derive(Debug, Clone, Default)]
pub(crate) struct Ini<'a> {
    pub(crate) sections: Vec<Section<'a>>,
    by_name: HashMap<String, usize>,
}

impl<'a> Ini<'a> {
    /// The section `name` (case-insensitive).
    pub(crate) fn section(&self, name: &str) -> Option<&Section<'a>> {
        self.by_name.get(&name.to_ascii_uppercase()).map(|&i| &self.sections[i])
    }
}

/// `value` without an inline comment (from a `;` that follows a blank), trimmed.
fn strip_inline_comment(value: &str) -> &str {
    let b = value.as_bytes();
    let cut = (1..b.len()).find(|&i| b[i] == b';' && b[i - 1].is_ascii_whitespace()).unwrap_or(b.len());
    value[..cut].trim()
}

/// `[name]` with blanks (and an inline comment) around it: the name.
fn header(text: &str) -> Option<&str> {
    strip_inline_comment(text).strip_prefix('[')?.strip_suffix(']').map(str::trim)
}

/// Tokenises `text`; `Err((line, problem))` at the first line that is not INI.
pub(crate) fn tokenize(text: &str) -> Result<Ini<'_>, (usize, Box<EdsProblem>)> {
    tokenize_lines(text).map_err(|(line, p)| (line, Box::new(p)))
}

// private, and boxed by `tokenize` at once
#[allow(clippy::result_large_err)]
fn tokenize_lines(text: &str) -> Result<Ini<'_>, (usize, EdsProblem)> {
    let mut ini = Ini::default();
    let mut parser = Parser::new(text).auto_trim(true);
    loop {
        let line = parser.line() as usize + 1;
        let Some(item) = parser.next() else { break };
        let section_name = match item {
            Item::Section(name) => Some(name),
            Item::Error(text) => Some(header(text).ok_or_else(|| (line, EdsProblem::Malformed { text: text.into() }))?),
            Item::Property(key, None) if key.starts_with('#') => None,
            Item::Property(key, None) => {
                Some(header(key).ok_or_else(|| (line, EdsProblem::Malformed { text: key.into() }))?)
            }
            Item::Property(key, Some(_)) if key.starts_with('#') => None,
            Item::Property(key, Some(value)) => {
                let Some(section) = ini.sections.last_mut() else {
                    return Err((line, EdsProblem::KeyOutsideSection { key: key.into() }));
                };
                if let Some(first) = section.get(key) {
                    return Err((
                        line,
                        EdsProblem::DuplicateKey {
                            section: section.name.into(),
                            key: key.into(),
                            first_line: first.line,
                        },
                    ));
                }
                section.entries.push(Entry { key, value: strip_inline_comment(value), line });
                None
            }
            Item::Comment(_) | Item::Blank | Item::SectionEnd => None,
        };
        if let Some(name) = section_name {
            let upper = name.to_ascii_uppercase();
            if let Some(&first) = ini.by_name.get(&upper) {
                let first_line = ini.sections[first].line;
                return Err((line, EdsProblem::DuplicateSection { section: name.into(), first_line }));
            }
            ini.by_name.insert(upper, ini.sections.len());
            ini.sections.push(Section { name, line, entries: Vec::new() });
        }
    }
    Ok(ini)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sections_keys_and_lines() {
        let text = "; head\r\n[FileInfo]\r\nFileName = a.eds ; the name\r\n\r\n  [1000]  ; object\n# hash comment\nParameterName=Device type;x\nX\u{e9}=1\r[1000SUB1]\nk=\n";
        let ini = tokenize(text).unwrap();
        let names: Vec<_> = ini.sections.iter().map(|s| (s.name, s.line)).collect();
        assert_eq!(names, [("FileInfo", 2), ("1000", 5), ("1000SUB1", 9)]);
        let fi = ini.section("fileinfo").unwrap();
        assert_eq!(fi.get("FILENAME").map(|e| (e.value, e.line)), Some(("a.eds", 3)));
        let o = ini.section("1000").unwrap();
        assert_eq!(o.get("parametername").unwrap().value, "Device type;x", "no blank before ;");
        assert_eq!(o.get("X\u{e9}").unwrap().line, 8);
        assert_eq!(ini.section("1000sub1").unwrap().get("k").unwrap().value, "");
    }

    #[test]
    fn refusals_name_the_line() {
        let e = |t| {
            let (line, problem) = tokenize(t).unwrap_err();
            (line, *problem)
        };
        assert!(matches!(e("a=1\n"), (1, EdsProblem::KeyOutsideSection { .. })));
        assert!(matches!(e("[A]\n\n[B\n"), (3, EdsProblem::Malformed { .. })));
        assert!(matches!(e("[A]\nnovalue\n"), (2, EdsProblem::Malformed { .. })));
        assert!(matches!(e("[A]\n[a]\n"), (2, EdsProblem::DuplicateSection { first_line: 1, .. })));
        assert!(matches!(e("[A]\nk=1\nK=2\n"), (3, EdsProblem::DuplicateKey { first_line: 2, .. })));
    }
}
