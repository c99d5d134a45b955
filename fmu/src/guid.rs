//! The GUID of an FMU (FMI 2.0 §2.2.1 `guid`): the SHA-256 of a canonical text of the variable table
//! (every variable's name, value reference, type, causality, variability, initial, start value bits,
//! declared type, unit, bounds and description; the enumeration types; the DefaultExperiment; the
//! capability flags) and of the settings file (which holds the SHA-256 of the URDF, the robot file and the
//! gains file), formatted like a UUID: `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}` from the first 16 bytes.
//!
//! So the GUID changes when the arm, the gains, a default or anything the description says changes, and
//! only then; the runtime rebuilds the table from `resources/` and compares its GUID with the one the
//! importer passes to `fmi2Instantiate`.

use crate::variables::{Start, VariableTable};
use sha2::{Digest, Sha256};
use std::fmt::Write;

/// SHA-256 of `bytes`, lowercase hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    hex(&Sha256::digest(bytes))
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().fold(String::with_capacity(2 * bytes.len()), |mut s, b| {
        let _ = write!(s, "{b:02x}");
        s
    })
}

/// The canonical text the GUID hashes (for tests and debugging).
pub fn canonical_text(table: &VariableTable) -> String {
    let mut s = String::from("rmc-fmu guid 1\n");
    let opt = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{:016x}", v.to_bits()));
    let _ = writeln!(s, "kind {:?} model {:?} n {}", table.kind(), table.model_name(), table.n());
    for v in table.vars() {
        let start = match &v.start {
            None => "-".to_string(),
            Some(Start::Real(x)) => format!("r{:016x}", x.to_bits()),
            Some(Start::Integer(i)) => format!("i{i}"),
            Some(Start::Boolean(b)) => format!("b{b}"),
            Some(Start::String(t)) => format!("s{t:?}"),
        };
        let _ = writeln!(
            s,
            "var {} {:?} {:?} {:?} {:?} {:?} {start} {:?} {:?} {} {} {:?}",
            v.vr,
            v.name,
            v.ty,
            v.causality,
            v.variability,
            v.initial,
            v.declared_type,
            v.unit,
            opt(v.min),
            opt(v.max),
            v.description
        );
    }
    for t in table.enum_types() {
        let _ = writeln!(s, "enum {:?} {:?} {:?}", t.name, t.items, t.description);
    }
    let e = table.default_experiment();
    let _ = writeln!(
        s,
        "experiment {:016x} {:016x} {:016x} dd {}",
        e.start_time.to_bits(),
        e.stop_time.to_bits(),
        e.step_size.to_bits(),
        table.provides_directional_derivative()
    );
    s.push_str(&table.settings().to_toml().unwrap_or_default());
    s
}

/// The GUID of `table`.
pub fn of_table(table: &VariableTable) -> String {
    let d = Sha256::digest(canonical_text(table).as_bytes());
    let h = hex(&d[..16]);
    format!("{{{}-{}-{}-{}-{}}}", &h[0..8], &h[8..12], &h[12..16], &h[16..20], &h[20..32])
}
