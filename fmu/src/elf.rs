//! A minimal ELF reader (System V ABI, "ELF-64 Object File Format" and the 32-bit "Tool Interface
//! Standard ELF" specification): is a file a shared object (`e_type = ET_DYN`) whose dynamic symbol table
//! (`SHT_DYNSYM` with its linked string table) defines a given symbol? `rmc fmu --lib` uses it to refuse
//! a file that is not the rmc-fmu library before packaging it ([`crate::package::check_library`]).
//!
//! Only the ELF header, the section headers and the `.dynsym`/`.dynstr` pair are read; 32- and 64-bit,
//! little- and big-endian. Every offset is bounds-checked: a truncated or garbage file is an error,
//! never a panic. Pure: bytes in, answer out.

use thiserror::Error;

/// Why a file is not a shared object exporting the symbol.
#[derive(Debug, Error, PartialEq, Eq)]
#[non_exhaustive]
pub enum ElfError {
    /// The first four bytes are not `\x7fELF`.
    #[error("not an ELF file (no \\x7fELF magic)")]
    NotElf,
    /// An unknown `EI_CLASS` or `EI_DATA`.
    #[error("unknown ELF class {class} or data encoding {data}")]
    UnknownFormat {
        /// `e_ident[EI_CLASS]` (1: 32-bit, 2: 64-bit).
        class: u8,
        /// `e_ident[EI_DATA]` (1: little-endian, 2: big-endian).
        data: u8,
    },
    /// A header, table or string lies beyond the end of the file.
    #[error("truncated ELF file ({what} beyond its {len} bytes)")]
    Truncated {
        /// What was being read.
        what: &'static str,
        /// File size (bytes).
        len: usize,
    },
    /// `e_type` is not `ET_DYN` (3).
    #[error("an ELF file of type {e_type}, not a shared object (ET_DYN = 3)")]
    NotSharedObject {
        /// The file's `e_type` (1: relocatable, 2: executable, 4: core).
        e_type: u16,
    },
    /// No `SHT_DYNSYM` section.
    #[error("a shared object without a dynamic symbol table (.dynsym)")]
    NoDynamicSymbols,
    /// The dynamic symbol table has no defined symbol of that name.
    #[error("a shared object that does not export `{symbol}`")]
    MissingSymbol {
        /// The symbol looked for.
        symbol: String,
    },
}

const ET_DYN: u16 = 3;
const SHT_DYNSYM: u32 = 11;
const SHN_UNDEF: u16 = 0;

/// Byte order and word size of one file, with bounds-checked reads.
struct Reader<'a> {
    bytes: &'a [u8],
    big: bool,
    wide: bool,
}

impl Reader<'_> {
    fn slice(&self, at: u64, len: u64, what: &'static str) -> Result<&[u8], ElfError> {
        let range = usize::try_from(at).ok().zip(usize::try_from(len).ok());
        range
            .and_then(|(start, len)| Some(start..start.checked_add(len)?))
            .and_then(|r| self.bytes.get(r))
            .ok_or(self.truncated(what))
    }

    fn u16(&self, at: u64, what: &'static str) -> Result<u16, ElfError> {
        let b: [u8; 2] = self.slice(at, 2, what)?.try_into().map_err(|_| self.truncated(what))?;
        Ok(if self.big { u16::from_be_bytes(b) } else { u16::from_le_bytes(b) })
    }

    fn u32(&self, at: u64, what: &'static str) -> Result<u32, ElfError> {
        let b: [u8; 4] = self.slice(at, 4, what)?.try_into().map_err(|_| self.truncated(what))?;
        Ok(if self.big { u32::from_be_bytes(b) } else { u32::from_le_bytes(b) })
    }

    fn u64(&self, at: u64, what: &'static str) -> Result<u64, ElfError> {
        let b: [u8; 8] = self.slice(at, 8, what)?.try_into().map_err(|_| self.truncated(what))?;
        Ok(if self.big { u64::from_be_bytes(b) } else { u64::from_le_bytes(b) })
    }

    fn truncated(&self, what: &'static str) -> ElfError {
        ElfError::Truncated { what, len: self.bytes.len() }
    }
}

/// A section header's fields this reader needs.
struct Section {
    ty: u32,
    offset: u64,
    size: u64,
    link: u32,
    entsize: u64,
}

fn section(r: &Reader, shoff: u64, shentsize: u64, k: u64) -> Result<Section, ElfError> {
    let what = "section header";
    let at = k.checked_mul(shentsize).and_then(|o| o.checked_add(shoff)).ok_or(r.truncated(what))?;
    r.slice(at, shentsize, what)?;
    Ok(if r.wide {
        Section {
            ty: r.u32(at + 4, what)?,
            offset: r.u64(at + 24, what)?,
            size: r.u64(at + 32, what)?,
            link: r.u32(at + 40, what)?,
            entsize: r.u64(at + 56, what)?,
        }
    } else {
        Section {
            ty: r.u32(at + 4, what)?,
            offset: r.u32(at + 16, what)?.into(),
            size: r.u32(at + 20, what)?.into(),
            link: r.u32(at + 24, what)?,
            entsize: r.u32(at + 36, what)?.into(),
        }
    })
}

/// Checks that `bytes` is an ELF shared object whose dynamic symbol table defines `symbol` (a symbol
/// with that name and a section index other than `SHN_UNDEF`).
pub fn check_exports(bytes: &[u8], symbol: &str) -> Result<(), ElfError> {
    if bytes.get(..4) != Some(b"\x7fELF".as_slice()) {
        return Err(ElfError::NotElf);
    }
    let (class, data) = (bytes.get(4).copied().unwrap_or(0), bytes.get(5).copied().unwrap_or(0));
    let (wide, big) = match (class, data) {
        (1 | 2, 1 | 2) => (class == 2, data == 2),
        _ => return Err(ElfError::UnknownFormat { class, data }),
    };
    let r = Reader { bytes, big, wide };
    let e_type = r.u16(16, "ELF header")?;
    if e_type != ET_DYN {
        return Err(ElfError::NotSharedObject { e_type });
    }
    let (shoff, shentsize, shnum) = if wide {
        (r.u64(0x28, "ELF header")?, r.u16(0x3a, "ELF header")?, r.u16(0x3c, "ELF header")?)
    } else {
        (r.u32(0x20, "ELF header")?.into(), r.u16(0x2e, "ELF header")?, r.u16(0x30, "ELF header")?)
    };
    let min_entsize = if wide { 64 } else { 40 };
    if u64::from(shentsize) < min_entsize && shnum > 0 {
        return Err(r.truncated("section header"));
    }
    let mut found_dynsym = false;
    for k in 0..u64::from(shnum) {
        let dynsym = section(&r, shoff, shentsize.into(), k)?;
        if dynsym.ty != SHT_DYNSYM {
            continue;
        }
        found_dynsym = true;
        let strtab = section(&r, shoff, shentsize.into(), dynsym.link.into())?;
        let strings = r.slice(strtab.offset, strtab.size, "dynamic string table")?;
        let sym_size = if wide { 24 } else { 16 };
        let entsize = dynsym.entsize.max(sym_size);
        let syms = r.slice(dynsym.offset, dynsym.size, "dynamic symbol table")?;
        for s in 0..syms.len() as u64 / entsize {
            let at = dynsym.offset + s * entsize;
            let name = r.u32(at, "dynamic symbol")? as usize;
            let shndx = r.u16(at + if wide { 6 } else { 14 }, "dynamic symbol")?;
            let Some(tail) = strings.get(name..) else { return Err(r.truncated("symbol name")) };
            let end = tail.iter().position(|&c| c == 0).unwrap_or(tail.len());
            if &tail[..end] == symbol.as_bytes() && shndx != SHN_UNDEF {
                return Ok(());
            }
        }
    }
    if found_dynsym {
        Err(ElfError::MissingSymbol { symbol: symbol.to_string() })
    } else {
        Err(ElfError::NoDynamicSymbols)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A little 64-bit little-endian ELF shared object with a `.dynsym` of the given (name, defined)
    /// symbols, its `.dynstr` and an empty first section, laid out by hand.
    fn tiny_elf(symbols: &[(&str, bool)]) -> Vec<u8> {
        let mut strtab = vec![0u8];
        let mut syms = vec![0u8; 24]; // the null symbol
        for (name, defined) in symbols {
            let off = strtab.len() as u32;
            strtab.extend_from_slice(name.as_bytes());
            strtab.push(0);
            let mut s = [0u8; 24];
            s[..4].copy_from_slice(&off.to_le_bytes());
            s[6..8].copy_from_slice(&(u16::from(*defined) * 7).to_le_bytes());
            syms.extend_from_slice(&s);
        }
        let mut f = vec![0u8; 64];
        f[..4].copy_from_slice(b"\x7fELF");
        f[4] = 2;
        f[5] = 1;
        f[16..18].copy_from_slice(&ET_DYN.to_le_bytes());
        let syms_at = f.len() as u64;
        f.extend_from_slice(&syms);
        let str_at = f.len() as u64;
        f.extend_from_slice(&strtab);
        let shoff = f.len() as u64;
        f[0x28..0x30].copy_from_slice(&shoff.to_le_bytes());
        f[0x3a..0x3c].copy_from_slice(&64u16.to_le_bytes());
        f[0x3c..0x3e].copy_from_slice(&3u16.to_le_bytes());
        let header = |ty: u32, offset: u64, size: u64, link: u32, entsize: u64| {
            let mut h = [0u8; 64];
            h[4..8].copy_from_slice(&ty.to_le_bytes());
            h[24..32].copy_from_slice(&offset.to_le_bytes());
            h[32..40].copy_from_slice(&size.to_le_bytes());
            h[40..44].copy_from_slice(&link.to_le_bytes());
            h[56..64].copy_from_slice(&entsize.to_le_bytes());
            h
        };
        f.extend_from_slice(&[0u8; 64]);
        f.extend_from_slice(&header(SHT_DYNSYM, syms_at, syms.len() as u64, 2, 24));
        f.extend_from_slice(&header(3, str_at, strtab.len() as u64, 0, 0));
        f
    }

    #[test]
    fn finds_a_defined_dynamic_symbol_only() {
        let f = tiny_elf(&[("malloc", false), ("fmi2Instantiate", true)]);
        assert_eq!(check_exports(&f, "fmi2Instantiate"), Ok(()));
        // an undefined (imported) symbol is not exported
        assert_eq!(check_exports(&f, "malloc"), Err(ElfError::MissingSymbol { symbol: "malloc".into() }));
        // a prefix of a name is not the name
        assert!(check_exports(&f, "fmi2Inst").is_err());
        let imported = tiny_elf(&[("fmi2Instantiate", false)]);
        assert!(matches!(check_exports(&imported, "fmi2Instantiate"), Err(ElfError::MissingSymbol { .. })));
    }

    #[test]
    fn refuses_other_files_and_types() {
        assert_eq!(check_exports(b"<robot name=\"x\"/>", "f"), Err(ElfError::NotElf));
        assert_eq!(check_exports(b"", "f"), Err(ElfError::NotElf));
        let mut exec = tiny_elf(&[("f", true)]);
        exec[16] = 2;
        assert_eq!(check_exports(&exec, "f"), Err(ElfError::NotSharedObject { e_type: 2 }));
        let mut odd = tiny_elf(&[("f", true)]);
        odd[4] = 9;
        assert_eq!(check_exports(&odd, "f"), Err(ElfError::UnknownFormat { class: 9, data: 1 }));
    }

    #[test]
    fn every_truncation_and_byte_flip_is_an_answer_not_a_panic() {
        // property: for every prefix and every single corrupted byte the reader returns (Ok or Err) without
        // panicking; every proper prefix that cuts the tables is refused
        let f = tiny_elf(&[("fmi2Instantiate", true)]);
        for len in 0..f.len() {
            assert!(check_exports(&f[..len], "fmi2Instantiate").is_err(), "prefix of {len} bytes");
        }
        for k in 0..f.len() {
            for v in [0u8, 0x7f, 0xff] {
                let mut g = f.clone();
                g[k] = v;
                let _ = check_exports(&g, "fmi2Instantiate");
            }
        }
    }
}
