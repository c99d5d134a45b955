//! One parameter table per control law, declared once (key, shape, unit, constraint, default rule), from
//! which the gains file is parsed and validated, the defaults are derived, and the FMU declares its
//! parameters (ros2_controllers' `generate_parameter_library` idea: declared once, a typed struct out).
//!
//! A gains file (`--gains FILE.toml`) has one table per controller, named by the law's table name
//! (`[computed_torque]`; the CLI name `[computed-torque]` is accepted too), and a `[common]` table for
//! what wraps every law (velocity estimation, friction compensation, limits):
//!
//! ```toml
//! [pd_gravity]
//! omega_n = 6.0            # scalar: every joint
//! zeta = [1, 1, 1, 1, 1, 1, 0.9]
//! Kd = [40, 40, 30, 30, 5, 5, 2]   # explicit gains override the ones derived from omega_n, zeta
//! [common]
//! velocity_estimator = "differentiator"
//! ```
//!
//! A scalar applies to every joint, a list gives one value per joint (chain order). Unknown tables and
//! keys, wrong lengths, NaN and values outside the declared range (a gain that would not be positive
//! definite) are errors naming the key.

use crate::error::{Error, Result};
use nalgebra::DVector;

/// How many values a parameter has.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// One per joint (`Kp[i]`); a scalar in the gains file applies to every joint.
    PerJoint,
    /// One value.
    Scalar,
}

/// The type of a parameter's values.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A real number.
    Real,
    /// `true`/`false`, stored as 1.0/0.0.
    Bool,
    /// One of the given names, stored as its index.
    Choice(&'static [&'static str]),
    /// A non-negative integer (counts, dividers), stored as f64.
    Integer,
}

/// What values are allowed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Constraint {
    /// `> 0` (a diagonal gain that must be positive definite).
    Positive,
    /// `≥ 0`.
    NonNegative,
    /// Any finite value.
    Finite,
    /// Within `[lo, hi]`.
    Range(f64, f64),
}

/// One declared parameter of a law (or of the common layer).
#[derive(Clone, Copy, Debug)]
pub struct ParamSpec {
    /// Key in the gains file and base name of the FMU parameter (`Kp`, `omega_n`, ...).
    pub key: &'static str,
    /// Per joint or scalar.
    pub shape: Shape,
    /// Value type.
    pub kind: Kind,
    /// Unit as FMI writes it (`N.m/rad`, `1/s2`, `rad/s`, `1`); for prismatic joints the law's docs say
    /// how it reads (m for rad).
    pub unit: &'static str,
    /// Allowed values.
    pub constraint: Constraint,
    /// What it is, and how its default is found (written into FMU descriptions and `--help`).
    pub description: &'static str,
}

impl ParamSpec {
    /// A per-joint real parameter.
    pub const fn joint(
        key: &'static str,
        unit: &'static str,
        constraint: Constraint,
        description: &'static str,
    ) -> Self {
        Self { key, shape: Shape::PerJoint, kind: Kind::Real, unit, constraint, description }
    }
    /// A scalar real parameter.
    pub const fn scalar(
        key: &'static str,
        unit: &'static str,
        constraint: Constraint,
        description: &'static str,
    ) -> Self {
        Self { key, shape: Shape::Scalar, kind: Kind::Real, unit, constraint, description }
    }
    /// A boolean switch.
    pub const fn switch(key: &'static str, description: &'static str) -> Self {
        Self {
            key,
            shape: Shape::Scalar,
            kind: Kind::Bool,
            unit: "1",
            constraint: Constraint::Range(0.0, 1.0),
            description,
        }
    }
    /// A choice among names.
    pub const fn choice(key: &'static str, names: &'static [&'static str], description: &'static str) -> Self {
        Self {
            key,
            shape: Shape::Scalar,
            kind: Kind::Choice(names),
            unit: "1",
            constraint: Constraint::NonNegative,
            description,
        }
    }
    /// A non-negative integer.
    pub const fn integer(key: &'static str, constraint: Constraint, description: &'static str) -> Self {
        Self { key, shape: Shape::Scalar, kind: Kind::Integer, unit: "1", constraint, description }
    }

    fn check(&self, table: &str, index: Option<usize>, v: f64) -> Result<()> {
        let name = match index {
            Some(i) => format!("{table}.{}[{}]", self.key, i + 1),
            None => format!("{table}.{}", self.key),
        };
        let bad =
            |reason: &str| Err(Error::InvalidParameter { name: name.clone(), value: v, reason: reason.to_string() });
        if !v.is_finite() {
            return bad("must be finite");
        }
        match self.constraint {
            Constraint::Positive if !(v > 0.0) => return bad("must be > 0 (the gain must be positive definite)"),
            Constraint::NonNegative if !(v >= 0.0) => return bad("must be ≥ 0"),
            Constraint::Range(lo, hi) if !(v >= lo && v <= hi) => return bad(&format!("must be within [{lo}, {hi}]")),
            _ => {}
        }
        match self.kind {
            Kind::Integer | Kind::Bool if v.fract() != 0.0 => bad("must be an integer"),
            Kind::Choice(names) if v.fract() != 0.0 || v as usize >= names.len() => {
                bad(&format!("must be one of {names:?}"))
            }
            _ => Ok(()),
        }
    }
}

/// The values of one table: explicit ones (from a gains file or an FMU's parameters) and, after
/// [`resolve`](ParamSet::resolve) has run for a key, the value in use (explicit or derived).
#[derive(Clone, Debug)]
pub struct ParamSet {
    table: &'static str,
    specs: &'static [ParamSpec],
    n: usize,
    explicit: Vec<Option<Vec<f64>>>,
    resolved: Vec<Option<Vec<f64>>>,
}

impl ParamSet {
    /// No explicit values: every parameter takes its default.
    pub fn new(table: &'static str, specs: &'static [ParamSpec], n: usize) -> Self {
        Self { table, specs, n, explicit: vec![None; specs.len()], resolved: vec![None; specs.len()] }
    }

    /// The table name (`pd_gravity`).
    pub fn table(&self) -> &'static str {
        self.table
    }

    /// The declared parameters.
    pub fn specs(&self) -> &'static [ParamSpec] {
        self.specs
    }

    fn index(&self, key: &str) -> Result<usize> {
        self.specs.iter().position(|s| s.key == key).ok_or_else(|| Error::UnknownParameter {
            table: self.table.to_string(),
            key: key.to_string(),
            known: self.specs.iter().map(|s| s.key).collect::<Vec<_>>().join(", "),
        })
    }

    /// Sets a parameter explicitly: one value (applies to every joint for a per-joint parameter) or one
    /// per joint. Checked against the declaration.
    pub fn set(&mut self, key: &str, values: &[f64]) -> Result<()> {
        let k = self.index(key)?;
        let spec = self.specs[k];
        let expanded = match (spec.shape, values.len()) {
            (_, 1) if spec.shape == Shape::Scalar => values.to_vec(),
            (Shape::PerJoint, 1) => vec![values[0]; self.n],
            (Shape::PerJoint, len) if len == self.n => values.to_vec(),
            (Shape::PerJoint, len) => {
                return Err(Error::ParameterLength {
                    name: format!("{}.{}", self.table, key),
                    expected: self.n,
                    actual: len,
                })
            }
            (Shape::Scalar, len) => {
                return Err(Error::ParameterLength {
                    name: format!("{}.{}", self.table, key),
                    expected: 1,
                    actual: len,
                })
            }
        };
        for (i, v) in expanded.iter().enumerate() {
            spec.check(self.table, (spec.shape == Shape::PerJoint).then_some(i), *v)?;
        }
        self.explicit[k] = Some(expanded);
        Ok(())
    }

    /// Sets one entry of a per-joint parameter (an FMU's `Kp[3]`, 0-based here), or the scalar (`index 0`).
    pub fn set_entry(&mut self, key: &str, index: usize, value: f64) -> Result<()> {
        let k = self.index(key)?;
        let spec = self.specs[k];
        let len = if spec.shape == Shape::PerJoint { self.n } else { 1 };
        if index >= len {
            return Err(Error::ParameterLength {
                name: format!("{}.{}", self.table, key),
                expected: len,
                actual: index + 1,
            });
        }
        spec.check(self.table, (spec.shape == Shape::PerJoint).then_some(index), value)?;
        let current = match (&self.explicit[k], &self.resolved[k]) {
            (Some(e), _) => e.clone(),
            (None, Some(r)) => r.clone(),
            (None, None) => vec![f64::NAN; len],
        };
        let mut v = current;
        v[index] = value;
        self.explicit[k] = Some(v);
        Ok(())
    }

    /// Whether a key was set explicitly.
    pub fn is_set(&self, key: &str) -> bool {
        self.index(key).is_ok_and(|k| self.explicit[k].is_some())
    }

    /// The value in use for `key`: the explicit one, else `default()` (a derived default); recorded so
    /// [`resolved`](Self::resolved) reports it. Entries set one by one keep the default where unset.
    pub fn resolve(&mut self, key: &str, default: impl FnOnce() -> Vec<f64>) -> Result<Vec<f64>> {
        let k = self.index(key)?;
        let spec = self.specs[k];
        let v = match &self.explicit[k] {
            Some(e) if e.iter().all(|x| !x.is_nan()) => e.clone(),
            other => {
                let mut d = default();
                let len = if spec.shape == Shape::PerJoint { self.n } else { 1 };
                if d.len() == 1 && len > 1 {
                    d = vec![d[0]; len];
                }
                if d.len() != len {
                    return Err(Error::ParameterLength {
                        name: format!("{}.{}", self.table, key),
                        expected: len,
                        actual: d.len(),
                    });
                }
                if let Some(partial) = other {
                    for (di, e) in d.iter_mut().zip(partial) {
                        if !e.is_nan() {
                            *di = *e;
                        }
                    }
                }
                for (i, x) in d.iter().enumerate() {
                    spec.check(self.table, (spec.shape == Shape::PerJoint).then_some(i), *x)?;
                }
                d
            }
        };
        self.resolved[k] = Some(v.clone());
        Ok(v)
    }

    /// [`resolve`](Self::resolve) of a per-joint parameter as a vector.
    pub fn joint(&mut self, key: &str, default: impl FnOnce() -> Vec<f64>) -> Result<DVector<f64>> {
        Ok(DVector::from_vec(self.resolve(key, default)?))
    }

    /// [`resolve`](Self::resolve) of a scalar parameter.
    pub fn scalar(&mut self, key: &str, default: f64) -> Result<f64> {
        Ok(self.resolve(key, || vec![default])?[0])
    }

    /// [`resolve`](Self::resolve) of a switch.
    pub fn flag(&mut self, key: &str, default: bool) -> Result<bool> {
        Ok(self.scalar(key, if default { 1.0 } else { 0.0 })? != 0.0)
    }

    /// [`resolve`](Self::resolve) of a choice: its index.
    pub fn choice(&mut self, key: &str, default: usize) -> Result<usize> {
        Ok(self.scalar(key, default as f64)? as usize)
    }

    /// Every parameter with the value in use (after configuration), in declaration order; `None` for a
    /// parameter the law did not read.
    pub fn resolved(&self) -> impl Iterator<Item = (&'static ParamSpec, Option<&[f64]>)> + '_ {
        self.specs.iter().zip(&self.resolved).map(|(s, r)| (s, r.as_deref()))
    }

    /// Fills explicit values from a TOML table (a gains-file section).
    pub fn read_toml(&mut self, table: &toml::Table) -> Result<()> {
        for (key, value) in table {
            let k = self.index(key)?;
            let spec = self.specs[k];
            let name = format!("{}.{}", self.table, key);
            let scalar = |v: &toml::Value| -> Result<f64> {
                match (v, spec.kind) {
                    (toml::Value::Float(f), Kind::Real) => Ok(*f),
                    (toml::Value::Integer(i), Kind::Real | Kind::Integer) => Ok(*i as f64),
                    (toml::Value::Boolean(b), Kind::Bool) => Ok(if *b { 1.0 } else { 0.0 }),
                    (toml::Value::String(s), Kind::Choice(names)) => {
                        names.iter().position(|n| n == s).map(|i| i as f64).ok_or_else(|| Error::GainsFile {
                            message: format!("{name} = \"{s}\": expected one of {names:?}"),
                        })
                    }
                    (other, kind) => Err(Error::GainsFile {
                        message: format!("{name}: expected {}, got {}", kind_name(kind), other.type_str()),
                    }),
                }
            };
            let values = match value {
                toml::Value::Array(items) => items.iter().map(scalar).collect::<Result<Vec<f64>>>()?,
                v => vec![scalar(v)?],
            };
            self.set(key, &values)?;
        }
        Ok(())
    }
}

fn kind_name(kind: Kind) -> &'static str {
    match kind {
        Kind::Real => "a number or a list of numbers",
        Kind::Bool => "true or false",
        Kind::Choice(_) => "a string",
        Kind::Integer => "an integer",
    }
}

/// A parsed gains file: its tables, not yet matched against laws.
#[derive(Clone, Debug, Default)]
pub struct GainsFile {
    tables: toml::Table,
}

impl GainsFile {
    /// Parses TOML text; every top-level item must be a table.
    pub fn from_toml(text: &str) -> Result<Self> {
        let tables: toml::Table = toml::from_str(text).map_err(|e| Error::GainsFile { message: e.to_string() })?;
        for (k, v) in &tables {
            if !v.is_table() {
                return Err(Error::GainsFile {
                    message: format!("`{k}` must be a table ([{k}]) of one controller's parameters"),
                });
            }
        }
        Ok(Self { tables })
    }

    /// Reads and parses a file.
    pub fn from_file(path: &std::path::Path) -> Result<Self> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| Error::Io { path: path.display().to_string(), message: e.to_string() })?;
        Self::from_toml(&text).map_err(|e| match e {
            Error::GainsFile { message } => Error::GainsFile { message: format!("{}: {message}", path.display()) },
            other => other,
        })
    }

    /// The section for a table name, accepting `snake_case` or `kebab-case`.
    pub fn section(&self, table: &str) -> Option<&toml::Table> {
        let kebab = table.replace('_', "-");
        self.tables.get(table).or_else(|| self.tables.get(&kebab)).and_then(|v| v.as_table())
    }

    /// Table names present in the file.
    pub fn table_names(&self) -> impl Iterator<Item = &str> {
        self.tables.keys().map(|s| s.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SPECS: &[ParamSpec] = &[
        ParamSpec::joint("Kp", "N.m/rad", Constraint::Positive, "stiffness"),
        ParamSpec::scalar("rho", "N.m", Constraint::NonNegative, "bound"),
        ParamSpec::switch("gravity", "add g"),
        ParamSpec::choice("mode", &["a", "b"], "mode"),
    ];

    #[test]
    fn scalar_expands_and_list_must_match() {
        let mut p = ParamSet::new("law", SPECS, 3);
        p.set("Kp", &[2.0]).unwrap();
        assert_eq!(p.resolve("Kp", || vec![9.0]).unwrap(), vec![2.0; 3]);
        assert!(matches!(p.set("Kp", &[1.0, 2.0]), Err(Error::ParameterLength { expected: 3, actual: 2, .. })));
        assert!(
            matches!(p.set("Kp", &[1.0, -2.0, 3.0]), Err(Error::InvalidParameter { ref name, .. }) if name == "law.Kp[2]")
        );
        assert!(matches!(p.set("Kx", &[1.0]), Err(Error::UnknownParameter { ref key, .. }) if key == "Kx"));
        assert!(matches!(p.set("rho", &[f64::NAN]), Err(Error::InvalidParameter { .. })));
    }

    #[test]
    fn defaults_fill_unset_entries() {
        let mut p = ParamSet::new("law", SPECS, 3);
        p.set_entry("Kp", 1, 5.0).unwrap();
        assert_eq!(p.resolve("Kp", || vec![1.0, 2.0, 3.0]).unwrap(), vec![1.0, 5.0, 3.0]);
        assert_eq!(p.scalar("rho", 0.5).unwrap(), 0.5);
        let used: Vec<_> = p.resolved().filter_map(|(s, v)| v.map(|v| (s.key, v.to_vec()))).collect();
        assert_eq!(used, vec![("Kp", vec![1.0, 5.0, 3.0]), ("rho", vec![0.5])]);
    }

    #[test]
    fn toml_tables() {
        let g = GainsFile::from_toml("[my-law]\nKp = [1, 2.5, 3]\ngravity = true\nmode = \"b\"\n").unwrap();
        let mut p = ParamSet::new("my_law", SPECS, 3);
        p.read_toml(g.section("my_law").unwrap()).unwrap();
        assert_eq!(p.resolve("Kp", Vec::new).unwrap(), vec![1.0, 2.5, 3.0]);
        assert!(p.flag("gravity", false).unwrap());
        assert_eq!(p.choice("mode", 0).unwrap(), 1);
        let bad = GainsFile::from_toml("[law]\nmode = \"c\"\n").unwrap();
        let mut p = ParamSet::new("law", SPECS, 3);
        assert!(matches!(p.read_toml(bad.section("law").unwrap()), Err(Error::GainsFile { .. })));
        assert!(GainsFile::from_toml("Kp = 3").is_err());
    }
}
