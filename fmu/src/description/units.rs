//! FMI 2.0 §2.2.2 `UnitDefinitions`: a unit's `BaseUnit` exponents of the SI base units (kg, m, s, A, K,
//! mol, cd) and rad, parsed from the unit strings the variable table uses (`N.m/(rad.s)`, `1/s2`,
//! `kg.m2`): a unit is a product of factors joined by `.`, optionally divided by one factor or a
//! parenthesized product; a factor is a symbol with an optional integer exponent (`s2`, `m-1`) or `1`.
//!
//! | symbol | base units |
//! |---|---|
//! | `kg`, `m`, `s`, `A`, `K`, `mol`, `cd`, `rad` | themselves |
//! | `N` | kg·m·s⁻² |
//! | `J` | kg·m²·s⁻² |
//! | `W` | kg·m²·s⁻³ |
//! | `Hz` | s⁻¹ |
//! | `deg` | rad, factor π/180 |

use crate::error::{FmuError, Result};

/// Exponents of `[kg, m, s, A, K, mol, cd, rad]` and the factor to SI (`value_SI = factor · value`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BaseUnit {
    /// Exponents in the order of [`BASE_NAMES`].
    pub exponents: [i32; 8],
    /// Factor to the base units.
    pub factor: f64,
}

/// Attribute names of the exponents in `<BaseUnit>`.
pub const BASE_NAMES: [&str; 8] = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];

fn symbol(name: &str) -> Option<BaseUnit> {
    let e = |exponents: [i32; 8]| Some(BaseUnit { exponents, factor: 1.0 });
    match name {
        "1" => e([0; 8]),
        "kg" => e([1, 0, 0, 0, 0, 0, 0, 0]),
        "m" => e([0, 1, 0, 0, 0, 0, 0, 0]),
        "s" => e([0, 0, 1, 0, 0, 0, 0, 0]),
        "A" => e([0, 0, 0, 1, 0, 0, 0, 0]),
        "K" => e([0, 0, 0, 0, 1, 0, 0, 0]),
        "mol" => e([0, 0, 0, 0, 0, 1, 0, 0]),
        "cd" => e([0, 0, 0, 0, 0, 0, 1, 0]),
        "rad" => e([0, 0, 0, 0, 0, 0, 0, 1]),
        "N" => e([1, 1, -2, 0, 0, 0, 0, 0]),
        "J" => e([1, 2, -2, 0, 0, 0, 0, 0]),
        "W" => e([1, 2, -3, 0, 0, 0, 0, 0]),
        "Hz" => e([0, 0, -1, 0, 0, 0, 0, 0]),
        "deg" => Some(BaseUnit { exponents: [0, 0, 0, 0, 0, 0, 0, 1], factor: std::f64::consts::PI / 180.0 }),
        _ => None,
    }
}

fn power(u: BaseUnit, k: i32) -> BaseUnit {
    BaseUnit { exponents: u.exponents.map(|x| x * k), factor: u.factor.powi(k) }
}

fn times(a: BaseUnit, b: BaseUnit) -> BaseUnit {
    let mut exponents = a.exponents;
    for (x, y) in exponents.iter_mut().zip(b.exponents) {
        *x += y;
    }
    BaseUnit { exponents, factor: a.factor * b.factor }
}

fn factor(text: &str, unit: &str) -> Result<BaseUnit> {
    let split = text.find(|c: char| c.is_ascii_digit() || c == '-').unwrap_or(text.len());
    let (name, exp) = if text == "1" { ("1", "") } else { text.split_at(split) };
    let bad = || FmuError::Describe { message: format!("unit `{unit}`: cannot read `{text}`") };
    let base = symbol(name).ok_or_else(bad)?;
    let k: i32 = if exp.is_empty() { 1 } else { exp.parse().map_err(|_| bad())? };
    Ok(power(base, k))
}

fn product(text: &str, unit: &str) -> Result<BaseUnit> {
    let text = text.strip_prefix('(').and_then(|t| t.strip_suffix(')')).unwrap_or(text);
    text.split('.').try_fold(symbol("1").unwrap_or(BaseUnit { exponents: [0; 8], factor: 1.0 }), |acc, f| {
        Ok(times(acc, factor(f, unit)?))
    })
}

/// The base units of `unit` (`N.m/rad`), or an error naming the part it cannot read.
pub fn parse(unit: &str) -> Result<BaseUnit> {
    match unit.split_once('/') {
        Some((num, den)) => Ok(times(product(num, unit)?, power(product(den, unit)?, -1))),
        None => product(unit, unit),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derived_units_reduce_to_si() {
        // N.m/(rad.s) = kg m2 s-3 rad-1
        assert_eq!(parse("N.m/(rad.s)").unwrap().exponents, [1, 2, -3, 0, 0, 0, 0, -1]);
        assert_eq!(parse("1/s2").unwrap().exponents, [0, 0, -2, 0, 0, 0, 0, 0]);
        assert_eq!(parse("1/(rad.s2)").unwrap().exponents, [0, 0, -2, 0, 0, 0, 0, -1]);
        assert_eq!(parse("1/J").unwrap().exponents, [-1, -2, 2, 0, 0, 0, 0, 0]);
        assert_eq!(parse("kg.m2").unwrap().exponents, [1, 2, 0, 0, 0, 0, 0, 0]);
        // deg/s: factor π/180 exactly as computed (same expression, so exact equality)
        assert_eq!(parse("deg/s").unwrap().factor, std::f64::consts::PI / 180.0);
        assert!(parse("furlong/s").is_err());
        assert!(parse("m^2").is_err());
    }
}
