//! The CSV conventions of `rmc sim --out` (`timeseries.csv`) and `rmc log --csv`, declared once:
//! - one header line; a column with a unit carries it in brackets, UCUM-style (`q_shoulder [rad]`,
//!   `tau_shoulder [N.m]`, `t [s]`); counts, flags and codes carry none;
//! - per-joint columns are named by the URDF joint, `<quantity>_<joint>`, in the same order in both files;
//! - numbers in the shortest text that parses back to the same `f64` ([`float`]).

use rmc_core::JointKind;

/// The shortest of Rust's two round-trip forms of `v` (`Display`: `0.25`, `LowerExp`: `1e-14`): both
/// print the fewest significant digits that parse back bit for bit, so either is exact; the shorter keeps
/// `1e-300` from becoming three hundred zeros and `0.5` from becoming `5e-1`.
pub fn float(v: f64) -> String {
    let (plain, exp) = (format!("{v}"), format!("{v:e}"));
    if exp.len() < plain.len() {
        exp
    } else {
        plain
    }
}

/// What a per-joint column holds: position, velocity, acceleration or effort.
#[derive(Clone, Copy)]
pub enum Quantity {
    /// q (rad or m).
    Position,
    /// q̇ (rad/s or m/s).
    Velocity,
    /// q̈ (rad/s² or m/s²).
    Acceleration,
    /// τ (N·m or N).
    Effort,
}

/// The UCUM unit of `quantity` for a joint of `kind`.
pub fn unit(quantity: Quantity, kind: JointKind) -> &'static str {
    match (quantity, kind) {
        (Quantity::Position, JointKind::Revolute) => "rad",
        (Quantity::Position, JointKind::Prismatic) => "m",
        (Quantity::Velocity, JointKind::Revolute) => "rad/s",
        (Quantity::Velocity, JointKind::Prismatic) => "m/s",
        (Quantity::Acceleration, JointKind::Revolute) => "rad/s2",
        (Quantity::Acceleration, JointKind::Prismatic) => "m/s2",
        (Quantity::Effort, JointKind::Revolute) => "N.m",
        (Quantity::Effort, JointKind::Prismatic) => "N",
    }
}

/// `<prefix>_<joint> [unit]` for every joint, in order.
pub fn joint_columns(prefix: &str, quantity: Quantity, joints: &[(String, JointKind)]) -> Vec<String> {
    joints.iter().map(|(name, kind)| format!("{prefix}_{name} [{}]", unit(quantity, *kind))).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats_round_trip_in_the_shorter_form() {
        for v in [0.0, -0.0, 0.5, 1.0, 1e-14, 1e-300, 123456.789, 1e21, f64::MIN_POSITIVE, -3.0e-7, 0.1 + 0.2] {
            let s = float(v);
            assert_eq!(s.parse::<f64>().unwrap().to_bits(), v.to_bits(), "{v} as {s}");
            assert!(s.len() <= format!("{v}").len() && s.len() <= format!("{v:e}").len(), "{s}");
        }
        assert_eq!(float(0.5), "0.5");
        assert_eq!(float(1e-14), "1e-14");
        assert_eq!(float(1000.0), "1e3");
        assert_eq!(float(1234.5), "1234.5");
    }
}
