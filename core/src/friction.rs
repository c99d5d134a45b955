//! Joint friction: viscous, Coulomb and Stribeck.
//!
//! `τ_f(q̇) = F_v q̇ + (F_c + (F_s − F_c) exp(−(q̇/v_s)²)) σ(q̇)`, with `σ` the exact sign or the smooth
//! `tanh(q̇/ε)` (Olsson et al., "Friction models and friction compensation", Eur. J. Control 1998, §3).
//! Without Stribeck data `F_s = F_c` and the law is viscous + Coulomb. `τ_f` opposes motion: the plant
//! is `M q̈ + C q̇ + g + τ_f(q̇) = τ`.

use serde::{Deserialize, Serialize};

/// How `σ(q̇)` is evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum SignModel {
    /// `sign(q̇)`, with `sign(0) = 0`.
    Exact,
    /// `tanh(q̇ / velocity)`; `velocity` in rad/s (or m/s) sets the width of the transition.
    Smooth {
        /// Transition velocity ε > 0.
        velocity: f64,
    },
}

impl SignModel {
    /// `σ(q̇)`.
    #[inline(always)]
    pub fn eval(&self, qd: f64) -> f64 {
        match *self {
            SignModel::Exact => {
                if qd > 0.0 {
                    1.0
                } else if qd < 0.0 {
                    -1.0
                } else {
                    0.0
                }
            }
            SignModel::Smooth { velocity } => (qd / velocity).tanh(),
        }
    }
}

/// Stribeck effect: breakaway torque `F_s` at rest decaying to `F_c` over the velocity `v_s`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Stribeck {
    /// Static (breakaway) torque `F_s` (N·m).
    pub static_torque: f64,
    /// Stribeck velocity `v_s` (rad/s), > 0.
    pub velocity: f64,
}

/// Friction of one joint, on the joint side.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Friction {
    /// Viscous coefficient `F_v` (N·m·s/rad).
    pub viscous: f64,
    /// Coulomb torque `F_c` (N·m).
    pub coulomb: f64,
    /// Optional Stribeck term.
    pub stribeck: Option<Stribeck>,
    /// Sign function.
    pub sign: SignModel,
}

impl Default for Friction {
    fn default() -> Self {
        Self { viscous: 0.0, coulomb: 0.0, stribeck: None, sign: SignModel::Exact }
    }
}

impl Friction {
    /// `τ_f(q̇)` for this joint (N·m).
    ///
    /// Real-time: allocation-free.
    #[inline]
    pub fn torque(&self, qd: f64) -> f64 {
        let sigma = self.sign.eval(qd);
        let level = match self.stribeck {
            Some(s) => self.coulomb + (s.static_torque - self.coulomb) * (-(qd / s.velocity).powi(2)).exp(),
            None => self.coulomb,
        };
        self.viscous * qd + level * sigma
    }

    /// Whether the model is all zero.
    pub fn is_zero(&self) -> bool {
        self.viscous == 0.0 && self.coulomb == 0.0 && self.stribeck.is_none_or(|s| s.static_torque == 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn friction_is_dissipative_and_odd() {
        let models = [
            Friction { viscous: 0.3, coulomb: 1.0, stribeck: None, sign: SignModel::Exact },
            Friction {
                viscous: 0.1,
                coulomb: 0.8,
                stribeck: Some(Stribeck { static_torque: 1.5, velocity: 0.05 }),
                sign: SignModel::Smooth { velocity: 0.01 },
            },
        ];
        for f in models {
            for i in -200..=200 {
                let v = i as f64 * 0.013;
                assert!(f.torque(v) * v >= 0.0, "friction must oppose motion");
                assert!((f.torque(v) + f.torque(-v)).abs() < 1e-12, "friction is odd");
            }
        }
    }

    #[test]
    fn stribeck_peaks_near_rest_and_decays_to_coulomb() {
        let f = Friction {
            viscous: 0.0,
            coulomb: 1.0,
            stribeck: Some(Stribeck { static_torque: 2.0, velocity: 0.1 }),
            sign: SignModel::Exact,
        };
        assert!((f.torque(1e-9) - 2.0).abs() < 1e-6);
        assert!((f.torque(5.0) - 1.0).abs() < 1e-9);
        assert_eq!(f.torque(0.0), 0.0);
    }

    #[test]
    fn smooth_sign_approaches_exact() {
        let s = SignModel::Smooth { velocity: 1e-3 };
        assert!((s.eval(0.05) - 1.0).abs() < 1e-12);
        assert!((s.eval(-0.05) + 1.0).abs() < 1e-12);
        assert_eq!(s.eval(0.0), 0.0);
    }
}
