//! A discrete integrator with anti-windup, shared by the PID-type laws ([`pid`](super::pid),
//! [`pid_cascade`](super::pid_cascade)); Åström & Hägglund, *Advanced PID Control* (ISA, 2006), §3.5
//! "Integrator windup".
//!
//! The integral `I(t) = ∫ x dt` of an integrand `x` (already multiplied by its gain, so `I` is in the units
//! of the controller output `u`) is discretized with Tustin's rule (trapezoidal, `1/s → (h/2)(z+1)/(z−1)`),
//! split into a state `s` and a direct feed-through so that it fits `output` / `commit`:
//!
//! - output at tick `k`: `I_k = s_k + (h/2) x_k`;
//! - commit: `s_{k+1} = s_k + h x_k + h Δ_k / T_t` (the last term for back-calculation only),
//!
//! which is `I_k = I_{k−1} + (h/2)(x_k + x_{k−1})`, exact for integrands linear in time. `Δ_k = u_sat − u`
//! is the excess removed by the saturation downstream of the integrator (`0` when not saturated). The
//! schemes differ in what the integrator does while `Δ ≠ 0`:
//!
//! | scheme | update while saturated |
//! |---|---|
//! | `back-calculation` | `s += h (x + Δ / T_t)`: the integral is driven towards the value for which `u = u_sat`, with tracking time constant `T_t` (Åström–Hägglund: `T_t = √(T_i T_d)` for a PID, `T_i` for a PI) |
//! | `clamping` | `s` is held when `x` has the sign that deepens the saturation (`x Δ < 0`), integrates otherwise (MATLAB's "clamping") |
//! | `conditional` | `s` is held whenever the output is saturated (conditional integration) |
//! | `none` | `s += h x` always (the integral winds up) |
//!
//! Under a saturation that persists with a constant integrand, `none` grows linearly; `clamping` and
//! `conditional` stay constant; back-calculation converges to `s*` with `x + Δ(s*)/T_t = 0` (for a
//! saturated output `u = p + s` with the rest `p` of the output, `Δ = u_sat − p − s` and
//! `s* = u_sat − p + T_t x`), at the rate `1 − h/T_t` per tick,
//! which needs `T_t ≥ h` (checked by the laws).

use serde::{Deserialize, Serialize};

/// The anti-windup scheme of an [`Integrator`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum AntiWindup {
    /// Back-calculation with a tracking time constant `T_t`.
    BackCalculation,
    /// Hold the integral while integrating would deepen the saturation.
    Clamping,
    /// Hold the integral while the output is saturated.
    Conditional,
    /// No anti-windup.
    None,
}

impl AntiWindup {
    /// Parameter names, in the order of [`AntiWindup::from_index`].
    pub const NAMES: &'static [&'static str] = &["back-calculation", "clamping", "conditional", "none"];

    /// The scheme with index `i` of [`NAMES`](Self::NAMES) (`none` beyond the end).
    pub fn from_index(i: usize) -> Self {
        match i {
            0 => Self::BackCalculation,
            1 => Self::Clamping,
            2 => Self::Conditional,
            _ => Self::None,
        }
    }

    /// Its parameter name.
    pub fn name(self) -> &'static str {
        match self {
            Self::BackCalculation => Self::NAMES[0],
            Self::Clamping => Self::NAMES[1],
            Self::Conditional => Self::NAMES[2],
            Self::None => Self::NAMES[3],
        }
    }
}

/// A Tustin integrator with anti-windup; `s` is in the units of the controller output.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Integrator {
    /// State `s_k` (output units): the integral up to the previous tick plus half of its last increment.
    pub s: f64,
}

impl Integrator {
    /// An integrator whose state is `s` (preloaded: its output for a zero integrand).
    pub fn new(s: f64) -> Self {
        Self { s }
    }

    /// The integral term at this tick for integrand `x` and step `h` (s): `s + (h/2) x`.
    ///
    /// Real-time: allocation-free.
    #[inline]
    pub fn output(&self, x: f64, h: f64) -> f64 {
        self.s + 0.5 * h * x
    }

    /// Advances by one step `h` (s) with integrand `x`, the excess `excess = u_sat − u` removed by the
    /// saturation downstream (0 when unsaturated), the scheme and its tracking time constant `tt` (s;
    /// used by back-calculation only, `tt ≥ h`).
    ///
    /// Real-time: allocation-free.
    #[inline]
    pub fn advance(&mut self, x: f64, h: f64, excess: f64, scheme: AntiWindup, tt: f64) {
        let saturated = excess != 0.0;
        self.s += match scheme {
            AntiWindup::BackCalculation => h * (x + excess / tt),
            AntiWindup::Clamping if saturated && x * excess < 0.0 => 0.0,
            AntiWindup::Conditional if saturated => 0.0,
            _ => h * x,
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tustin_is_exact_for_a_ramp() {
        // x(t) = 3 + 2t: ∫₀ᵗ x = 3t + t²; the trapezoidal rule is exact for linear integrands, so the only
        // error is rounding (1e-12 on values of order 10 after 1000 additions).
        let (h, mut i) = (1e-3, Integrator::default());
        for k in 0..=1000 {
            let t = k as f64 * h;
            let x = 3.0 + 2.0 * t;
            let exact = 3.0 * t + t * t;
            // I_k = s_k + (h/2) x_k is the trapezoid from 0 to t_k, minus the half step at t = 0
            let trapezoid = i.output(x, h) - 0.5 * h * 3.0;
            assert!((trapezoid - exact).abs() < 1e-12, "t = {t}: {trapezoid} vs {exact}");
            i.advance(x, h, 0.0, AntiWindup::None, 1.0);
        }
    }

    /// A P + I loop whose output saturates at `u_max`: u = p + I, p constant, x constant > 0.
    fn saturated_run(scheme: AntiWindup) -> Vec<f64> {
        let (h, p, x, u_max, tt) = (1e-3, 0.5, 2.0, 1.0, 0.05);
        let mut i = Integrator::default();
        (0..2000)
            .map(|_| {
                let u = p + i.output(x, h);
                let excess = u.clamp(-u_max, u_max) - u;
                i.advance(x, h, excess, scheme, tt);
                i.s
            })
            .collect()
    }

    #[test]
    fn each_scheme_bounds_the_integral_under_saturation() {
        // none: the integral grows as x t (2 × 2 s = 4, minus the steps before saturation)
        let none = saturated_run(AntiWindup::None);
        assert!(none[1999] > 3.9, "{}", none[1999]);
        // clamping and conditional: the integral stops where the output reaches the limit, s ≤ u_max − p
        // plus one step's increment h x
        for scheme in [AntiWindup::Clamping, AntiWindup::Conditional] {
            let s = saturated_run(scheme);
            let top = s.iter().copied().fold(f64::MIN, f64::max);
            assert!(top <= 0.5 + 2e-3 + 1e-12, "{scheme:?}: {top}");
            assert_eq!(s[1999], s[1000], "{scheme:?} must hold the integral");
        }
        // back-calculation: s → u_max − (p + h x / 2) + T_t x = 0.599 (the fixed point of the tracking loop;
        // it converges as (1 − h/T_t)^k = 0.98^k, so 1e-9 after 2000 ticks is far inside)
        let s = saturated_run(AntiWindup::BackCalculation);
        assert!((s[1999] - 0.599).abs() < 1e-9, "{}", s[1999]);
    }

    #[test]
    fn clamping_integrates_back_out_of_saturation() {
        // Saturated high (excess < 0) with a negative integrand: integrating reduces the output, so clamping
        // integrates while conditional integration holds.
        let (h, x, excess) = (1e-3, -1.0, -0.3);
        let mut c = Integrator::new(1.0);
        c.advance(x, h, excess, AntiWindup::Clamping, 1.0);
        assert_eq!(c.s, 1.0 - 1e-3);
        let mut d = Integrator::new(1.0);
        d.advance(x, h, excess, AntiWindup::Conditional, 1.0);
        assert_eq!(d.s, 1.0);
        for (k, name) in AntiWindup::NAMES.iter().enumerate() {
            assert_eq!(AntiWindup::from_index(k).name(), *name);
        }
    }
}
