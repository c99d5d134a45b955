//! Independent joint control: per joint a cascade of position, velocity and (optionally) acceleration
//! loops in motor-side coordinates (Siciliano et al., *Robotics*, §8.3.1; decentralized feedforward
//! compensation, §8.3):
//!
//! `v_c = C_P(q̃_m) + q̇_md`, `a_c = C_V(v_c − q̇_m) + q̈_md`, `τ_m = C_A(a_c − â_m) + I q̈_md + F_m q̇_md`,
//! `τ = k_r τ_m`, each `C` either `K` (P) or `K (1 + sT)/s` (PI),
//!
//! with `q_m = k_r q` (gear ratio `k_r`, 1 without drive data), `I = M̄_ii / k_r²` the motor-side inertia
//! (`M̄` the average diagonal of `M(q) + diag(armature)`; the armature is the rotor's `k_r² I_m`, so the
//! rotor is not counted twice) and `F_m` the viscous friction reflected to the motor. The coupling and
//! the rest of the dynamics are a disturbance `d = (τ − M̄ q̈) / k_r` (shrinking as `k_r` grows), rejected
//! by the disturbance rejection factor `X_R` ([`PidCascade::disturbance_rejection`]): at low frequency
//! the error is `q̃_m ≈ sᵐ d / X_R`, `m` the number of integrators. Positions and velocities are measured
//! directly (transducer constants `k_TP = k_TV = k_TA = 1`). The law commands the joint torque; the torque
//! constant `k_t` of the drive only converts it to the current the drive's own current loop tracks.
//!
//! | `structure` | loops | `X_R` | closed-loop poles of the defaults |
//! |---|---|---|---|
//! | `pi` | `τ_m = C_P(q̃_m) + F_e (q̇_md − q̇_m)`, `C_P` PI | `K_P` | `(s² + 2ζωs + ω²)(s + ω)` |
//! | `p-pi` (default) | `C_P` P, `C_V` PI | `K_P K_V` | `(s² + 2ζωs + ω²)(s + ρω)`, `ρ = 1/(2(1+ζ))` |
//! | `p-p-pi` | `C_P`, `C_V` P, `C_A` PI | `K_P K_V K_A` | `(s² + 2ζωs + ω²)(s + ω)(s + 1/T_f)` |
//! | `pi-pi-pi` | all PI | `K_P K_V K_A` | `(s² + 2ζωs + ω²)(s + ω)³(s + 1/T_f)` |
//!
//! - `pi`: Siciliano's position feedback assumes a voltage-driven motor, whose back-EMF damps the rotor
//!   (`F = k_t k_v / R_a`); a torque-driven joint has no such damping and `I s³ + K_P T_P s + K_P` is
//!   unstable for every gain, so `F_e` emulates it (it does not enter `X_R`).
//! - `p-pi`: `I s³ + K_V T_V s² + K_V (1 + K_P T_V) s + K_V K_P`; its gains are real only for a third pole
//!   `ρω` with `ρ ≤ 1/(2(1+ζ))` (a triple pole is out of reach); the defaults take the bound, where
//!   `K_P = 1/T_V`.
//! - `p-p-pi`, `pi-pi-pi`: `â_m = (q̇_m − v_f)/T_f` differentiates the first-order filtered velocity `v_f`.
//!   Keeping the filter pole `−1/T_f` as a closed-loop pole forces `T_A = T_f`: the PI zero cancels it,
//!   and then the measured path through the filter and `C_A` is exactly `K_A q̇_m`, i.e. on a torque-driven
//!   joint the acceleration loop acts as velocity feedback `K_A` plus the command path
//!   `K_A (1 + sT_f)/s · a_c` (the remaining poles follow from `I s³ + K_A(1 + K_V T_f) s² + ...`). An
//!   explicit `Ta ≠ Tf` gives true acceleration feedback (apparent inertia `I + K_A T_A` at low
//!   frequency) but adds `K_A (T_A − T_f)/T_f` to the high-frequency damping the sampled bound limits.
//!   Defaults: `T_f = 1/(5ω)`.
//!
//! The high-frequency velocity gain of each structure (`F_e`, `K_V T_V`, `K_A (1 + K_V T_f)`,
//! `K_A (1 + K_V T_V T_f)`) is `2 ζ_eff ω I` with `ζ_eff` = `ζ + 1/2`, `ζ + ρ/2`, `ζ + 1/2`, `ζ + 3/2`; the
//! default `ω` per joint is [`pd_omega_with`] with `ζ_eff`, so the sampled bound of
//! [`defaults`](super::defaults) holds for that gain on the coupled arm. With `[common] gain_scheduling`
//! (the default) the loop whose gain is proportional to `I` (`C_P` and `F_e` of `pi`, `C_V` of `p-pi`,
//! `C_A` otherwise) is multiplied by `s_i(q)` ([`scheduling`](super::scheduling)), as if the joint's
//! inertia were `s_i I` there, and the check is made on that scheduled loop; the feedforward `I q̈_md`
//! keeps `I`.
//!
//! Discretization: every PI integral with Tustin's rule ([`Integrator`]), the velocity filter with its
//! exact zero-order-hold step `v_f ← v_f + (1 − e^{−T/T_f})(q̇_m − v_f)`. Anti-windup (`anti_windup`) of
//! each integral against the saturation of its own output (`v_max`, `a_max`, the controller's torque
//! limit) and of the loops inside it (the inner excess divided by the inner proportional gain: the command
//! change that would have produced it). With `outer_divider = d` the position loop runs every `d` ticks
//! (its integral with step `dT`) and its output is held in the state in between (ticks counted from
//! activation, so restored runs repeat exactly); the feedforward terms are fresh every tick.
//!
//! `gravity = true` (the default) adds the gravity feedforward `ĝ(q_d)/k_r`. Without it the scheme is
//! purely decentralized and gravity is rejected by the integral action alone. That suffices on the UR5
//! (the default move ends within 1.2e-4 rad with `p-pi`, 7e-6 with `pi`, 3e-6 with `p-p-pi`, 8e-4 with
//! `pi-pi-pi`), not on the Panda without drive data: with `k_r = 1` the sampled bound holds joints 1 and
//! 3 to `ω ≈ 2.6 rad/s` (the `q1 − q3` mode at `q2 ≈ 0`), so `X_R = ρ I ω³` is small there, and joint
//! 3's gravity (0 → 2.8 N·m along the move) leaves 0.14 rad (`p-pi`; 0.04–0.09 rad with the other
//! structures) after the 1 s hold; with the feedforward the default move ends within 3.5e-3 rad (these
//! numbers without gain scheduling; with the default `[common] gain_scheduling`, whose check leaves
//! joints 1 and 3 at `ω ≈ 10 rad/s`, the default move ends within 2.9e-3 rad without the feedforward and
//! 2.0e-3 with it). The
//! decentralized premise (a disturbance reduced by `1/k_r`) is what a geared arm with rotor inertia
//! provides (see `core/tests/control_cascade.rs`). The innermost
//! integral is preloaded at activation so that the command is `ĝ(q)` (plus the feedback of the initial
//! error): bumpless.

use super::antiwindup::{AntiWindup, Integrator};
use super::defaults::{mean_inertia_diagonal, pd_omega_with, OMEGA_MAX, ZETA};
use super::params::{Constraint, ParamSet, ParamSpec};
use super::pid::GRAVITY_DEFAULT;
use super::{ControlLaw, Ctx, Input, Output, Setup, Space};
use crate::error::{Error, Result};
use crate::gravity;
use nalgebra::DVector;
use serde::{Deserialize, Serialize};

/// Default `T_f = 1/(FILTER_RATIO · ω)`.
pub const FILTER_RATIO: f64 = 5.0;

/// The loops of the cascade.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Structure {
    /// Position PI with emulated back-EMF damping.
    Pi,
    /// Position P, velocity PI.
    PPi,
    /// Position P, velocity P, acceleration PI.
    PPPi,
    /// Position, velocity and acceleration PI.
    PiPiPi,
}

impl Structure {
    /// Parameter names, in the order of [`Structure::from_index`].
    pub const NAMES: &'static [&'static str] = &["pi", "p-pi", "p-p-pi", "pi-pi-pi"];

    /// The structure with index `i` of [`NAMES`](Self::NAMES).
    pub fn from_index(i: usize) -> Self {
        match i {
            0 => Self::Pi,
            1 => Self::PPi,
            2 => Self::PPPi,
            _ => Self::PiPiPi,
        }
    }

    /// Its parameter name.
    pub fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }

    fn position_pi(self) -> bool {
        matches!(self, Self::Pi | Self::PiPiPi)
    }

    fn acceleration_loop(self) -> bool {
        matches!(self, Self::PPPi | Self::PiPiPi)
    }

    /// `ζ_eff` of the structure's high-frequency velocity gain `2 ζ_eff ω I`.
    fn zeta_eff(self, zeta: f64) -> f64 {
        match self {
            Self::Pi | Self::PPPi => zeta + 0.5,
            Self::PPi => zeta + 0.25 / (1.0 + zeta),
            Self::PiPiPi => zeta + 1.5,
        }
    }
}

/// Motor-side gains of one joint (units per structure, see [`PidCascade`]'s parameters).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LoopGains {
    /// `K_P` of `C_P`.
    pub kp: f64,
    /// `T_P` of `C_P` (s; PI only).
    pub tp: f64,
    /// `K_V` of `C_V`.
    pub kv: f64,
    /// `T_V` of `C_V` (s; PI only).
    pub tv: f64,
    /// `K_A` of `C_A`.
    pub ka: f64,
    /// `T_A` of `C_A` (s).
    pub ta: f64,
    /// Emulated back-EMF damping `F_e` (N·m·s/rad motor side; `pi` only).
    pub fe: f64,
    /// Velocity filter time constant `T_f` (s; acceleration loops only).
    pub tf: f64,
}

/// The default gains of `structure` for motor-side inertia `inertia`, natural frequency `omega` and
/// damping `zeta` (the pole placements of the module docs).
pub fn default_gains(structure: Structure, inertia: f64, omega: f64, zeta: f64) -> Result<LoopGains> {
    let (i, w, z) = (inertia, omega, zeta);
    let mut g = LoopGains::default();
    match structure {
        Structure::Pi => {
            g.fe = (2.0 * z + 1.0) * w * i;
            g.kp = w * w * w * i;
            g.tp = (2.0 * z + 1.0) / w;
        }
        Structure::PPi => {
            let rho = 0.5 / (1.0 + z);
            g.kv = i * w * w * (1.0 + 2.0 * z * rho) / 2.0;
            g.tv = 2.0 * (2.0 * z + rho) / (w * (1.0 + 2.0 * z * rho));
            g.kp = 1.0 / g.tv;
        }
        Structure::PPPi => {
            // I s³ + K_A(1 + K_V T_f) s² + K_A K_V (1 + T_f K_P) s + K_A K_V K_P = I (s² + 2ζωs + ω²)(s + ω)
            let (c2, c1, c0) = ((2.0 * z + 1.0) * w, (2.0 * z + 1.0) * w * w, w * w * w);
            g.tf = 1.0 / (FILTER_RATIO * w);
            g.ta = g.tf;
            g.kp = c0 / (c1 - c0 * g.tf);
            let u = c2 - g.tf * (c1 - c0 * g.tf);
            g.ka = i * u;
            g.kv = (c1 - c0 * g.tf) / u;
        }
        Structure::PiPiPi => {
            let n = pipipi_normalized(z).ok_or_else(|| Error::InvalidParameter {
                name: "pid_cascade.zeta".into(),
                value: z,
                reason: "no real pi-pi-pi pole placement for this damping ratio; give the gains".into(),
            })?;
            g.tf = 1.0 / (FILTER_RATIO * w);
            g.ta = g.tf;
            g.ka = i * n.u * w;
            g.kv = n.kv * w * w;
            g.tv = n.tv / w;
            g.kp = n.kp * w * w;
            g.tp = n.tp / w;
        }
    }
    Ok(g)
}

/// `pi-pi-pi` gains for `ω = 1`, `I = 1`, `T_f = 1/FILTER_RATIO`.
struct Normalized {
    u: f64,
    kv: f64,
    tv: f64,
    kp: f64,
    tp: f64,
}

/// Solves `s⁵ + u s⁴ + u K_V (1 + sT_f)(1 + sT_V)(s² + K_P T_P s + K_P) = (s² + 2ζs + 1)(s + 1)³` (the
/// reduced characteristic polynomial with `T_A = T_f`, `ω = 1`): with `W = u K_V`, `S = T_f + T_V`,
/// `Π = T_f T_V`, the coefficients give `W K_P = c₀`, `T_P = c₁/c₀ − S`, `1/K_P = c₂/c₀ − S T_P − Π`,
/// `u = c₄ − W Π`, leaving `c₀ S / K_P + c₀ Π T_P = c₃` as one equation in `T_V`, solved by a scan and
/// bisection for the first root with all gains positive.
fn pipipi_normalized(zeta: f64) -> Option<Normalized> {
    // (s² + 2ζs + 1)(s + 1)³, ascending coefficients
    let c = poly_mul(&poly_mul(&[1.0, 2.0 * zeta, 1.0], &[1.0, 1.0]), &poly_mul(&[1.0, 1.0], &[1.0, 1.0]));
    let tf = 1.0 / FILTER_RATIO;
    let gains = |tv: f64| -> Option<(Normalized, f64)> {
        let (s, p) = (tf + tv, tf * tv);
        let tp = c[1] / c[0] - s;
        let inv_kp = c[2] / c[0] - s * tp - p;
        if !(tp > 0.0 && inv_kp > 0.0) {
            return None;
        }
        let kp = 1.0 / inv_kp;
        let w = c[0] / kp;
        let u = c[4] - w * p;
        let residual = c[0] * s * inv_kp + c[0] * p * tp - c[3];
        (u > 0.0).then_some((Normalized { u, kv: w / u, tv, kp, tp }, residual))
    };
    let (steps, top) = (4000, c[1] / c[0] - tf);
    let mut prev: Option<(f64, f64)> = None;
    for k in 1..steps {
        let tv = top * k as f64 / steps as f64;
        let r = gains(tv).map(|(_, r)| r);
        if let (Some((t0, r0)), Some(r1)) = (prev, r) {
            if r0 * r1 <= 0.0 {
                let (mut lo, mut hi) = (t0, tv);
                for _ in 0..100 {
                    let mid = 0.5 * (lo + hi);
                    match gains(mid) {
                        Some((_, rm)) if rm * r0 > 0.0 => lo = mid,
                        Some(_) => hi = mid,
                        None => return None,
                    }
                }
                return gains(0.5 * (lo + hi)).map(|(g, _)| g);
            }
        }
        prev = r.map(|r| (tv, r));
    }
    None
}

/// Resolves one gain of every joint: explicit values, else the field of `defaults`.
fn take(
    p: &mut ParamSet,
    key: &str,
    defaults: &[LoopGains],
    g: &mut [LoopGains],
    field: fn(&mut LoopGains) -> &mut f64,
) -> Result<()> {
    let v = p.joint(key, || defaults.iter().map(|x| *field(&mut x.clone())).collect())?;
    for (gi, vi) in g.iter_mut().zip(v.iter()) {
        *field(gi) = *vi;
    }
    Ok(())
}

fn poly_mul(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut r = vec![0.0; a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            r[i + j] += x * y;
        }
    }
    r
}

/// Independent joint control.
#[derive(Clone, Debug)]
pub struct PidCascade {
    /// The loops.
    pub structure: Structure,
    /// Gear ratio `k_r` per joint.
    pub gear_ratio: DVector<f64>,
    /// Motor-side inertia `I = M̄_ii / k_r²` (kg·m²).
    pub inertia: DVector<f64>,
    /// Motor-side viscous friction `F_m` (N·m·s/rad).
    pub viscous: DVector<f64>,
    /// Loop gains per joint (motor side).
    pub gains: Vec<LoopGains>,
    /// Velocity command limit (rad/s motor side; ∞: none).
    pub v_max: DVector<f64>,
    /// Acceleration command limit (rad/s² motor side; ∞: none).
    pub a_max: DVector<f64>,
    /// Add `q̇_md` to the velocity command (`pi`: damp `q̇_md − q̇_m`).
    pub velocity_feedforward: bool,
    /// Add `q̈_md` to the acceleration command.
    pub acceleration_feedforward: bool,
    /// Add `I q̈_md + F_m q̇_md` to the motor torque.
    pub torque_feedforward: bool,
    /// Add `ĝ(q_d)/k_r` to the motor torque.
    pub gravity: bool,
    /// Anti-windup scheme of every integral.
    pub anti_windup: AntiWindup,
    /// Back-calculation `T_t` of the position, velocity and acceleration integrals (s).
    pub tt: Vec<[f64; 3]>,
    /// The position loop runs every `outer_divider` ticks.
    pub outer_divider: u64,
    x_r: DVector<f64>,
    filter_gain: DVector<f64>,
    scratch: Vec<Scratch>,
}

/// What `output` computed per joint for `commit` (integrands, own excesses, the position output).
#[derive(Clone, Copy, Debug, Default)]
struct Scratch {
    x_p: f64,
    x_v: f64,
    x_a: f64,
    excess_p: f64,
    excess_v: f64,
    u_p: f64,
}

/// The cascade's evolving state (motor side).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PidCascadeState {
    /// Integral of `C_P` per joint (`pi`: N·m; `pi-pi-pi`: rad/s).
    pub position: Vec<Integrator>,
    /// Integral of `C_V` (`p-pi`: N·m; `pi-pi-pi`: rad/s²).
    pub velocity: Vec<Integrator>,
    /// Integral of `C_A` (N·m).
    pub acceleration: Vec<Integrator>,
    /// Filtered velocity `v_f` (rad/s).
    pub filtered_velocity: Vec<f64>,
    /// Output of the position loop, held between its ticks (rad/s; `pi`: N·m).
    pub held: Vec<f64>,
}

const PARAMS: &[ParamSpec] = &[
    ParamSpec::choice("structure", Structure::NAMES, "loops: pi, p-pi (default), p-p-pi, pi-pi-pi (Siciliano §8.3.1)"),
    ParamSpec::joint("omega_n", "rad/s", Constraint::Positive, "natural frequency of the pole placement (default: the sampled bound on the high-frequency velocity gain, ≤ 25 rad/s)"),
    ParamSpec::joint("zeta", "1", Constraint::Positive, "damping ratio of the dominant pair (default 1)"),
    ParamSpec::joint("Kp", "1/s", Constraint::Positive, "K_P of C_P (p-pi, p-p-pi: 1/s; pi: N.m/(rad.s); pi-pi-pi: 1/s2; motor side)"),
    ParamSpec::joint("Tp", "s", Constraint::Positive, "T_P of C_P (pi, pi-pi-pi)"),
    ParamSpec::joint("Kv", "N.m/rad", Constraint::Positive, "K_V of C_V (p-pi: N.m/rad; p-p-pi: 1/s; pi-pi-pi: 1/s2; motor side)"),
    ParamSpec::joint("Tv", "s", Constraint::Positive, "T_V of C_V (p-pi, pi-pi-pi)"),
    ParamSpec::joint("Ka", "N.m.s/rad", Constraint::Positive, "K_A of C_A (p-p-pi, pi-pi-pi; motor side)"),
    ParamSpec::joint("Ta", "s", Constraint::Positive, "T_A of C_A (default T_f: the zero cancels the filter pole)"),
    ParamSpec::joint("Fe", "N.m.s/rad", Constraint::Positive, "emulated back-EMF damping F_e (pi; motor side)"),
    ParamSpec::joint("Tf", "s", Constraint::Positive, "velocity filter time constant for the acceleration estimate (default 1/(5ω))"),
    ParamSpec::joint("v_max", "rad/s", Constraint::NonNegative, "velocity command limit, motor side (default k_r × the URDF velocity limit; 0: none)"),
    ParamSpec::joint("a_max", "rad/s2", Constraint::NonNegative, "acceleration command limit, motor side (default 0: none)"),
    ParamSpec::switch("velocity_feedforward", "add q̇_md to the velocity command (default true)"),
    ParamSpec::switch("acceleration_feedforward", "add q̈_md to the acceleration command (default true)"),
    ParamSpec::switch("torque_feedforward", "add I q̈_md + F_m q̇_md to the motor torque (default true)"),
    ParamSpec::switch("gravity", "add the gravity feedforward ĝ(q_d) (default true; false: gravity is rejected by the integral action)"),
    ParamSpec::choice("anti_windup", AntiWindup::NAMES, "anti-windup of every integral (default back-calculation)"),
    ParamSpec::scalar("Tt_ratio", "1", Constraint::Positive, "back-calculation T_t of each loop as a multiple of its T_i (default 1, Åström–Hägglund's T_t = T_i for a PI)"),
    ParamSpec::integer("outer_divider", Constraint::Range(1.0, 1e6), "the position loop runs every outer_divider ticks (default 1)"),
];

impl PidCascade {
    /// The disturbance rejection factor `X_R` per joint for the structure in use (motor side: `pi`
    /// N·m/(rad·s), `p-pi` N·m/(rad·s), `p-p-pi` N·m/(rad·s), `pi-pi-pi` N·m/(rad·s³)); the low-frequency
    /// disturbance-to-error transfer is `sᵐ / X_R`.
    pub fn disturbance_rejection(&self) -> &DVector<f64> {
        &self.x_r
    }

    fn resolve_gains(
        setup: &Setup,
        p: &mut ParamSet,
        structure: Structure,
        inertia: &[f64],
        mbar: &[f64],
    ) -> Result<Vec<LoopGains>> {
        let n = inertia.len();
        let zeta = p.joint("zeta", || vec![ZETA; n])?;
        let omega = if p.is_set("omega_n") {
            p.joint("omega_n", Vec::new)?
        } else {
            let zeta_eff: Vec<f64> = zeta.iter().map(|z| structure.zeta_eff(*z)).collect();
            let w = pd_omega_with(setup.model, setup.period, &zeta_eff, mbar, OMEGA_MAX, setup.gain_scheduling)?;
            p.joint("omega_n", move || w)?
        };
        let d = (0..n).map(|i| default_gains(structure, inertia[i], omega[i], zeta[i])).collect::<Result<Vec<_>>>()?;
        let mut g = d.clone();
        take(p, "Kp", &d, &mut g, |x| &mut x.kp)?;
        if structure.position_pi() {
            take(p, "Tp", &d, &mut g, |x| &mut x.tp)?;
        }
        if structure != Structure::Pi {
            take(p, "Kv", &d, &mut g, |x| &mut x.kv)?;
        }
        if matches!(structure, Structure::PPi | Structure::PiPiPi) {
            take(p, "Tv", &d, &mut g, |x| &mut x.tv)?;
        }
        if structure.acceleration_loop() {
            take(p, "Ka", &d, &mut g, |x| &mut x.ka)?;
            take(p, "Tf", &d, &mut g, |x| &mut x.tf)?;
            // T_A defaults to the T_f in use (explicit or derived)
            let tf: Vec<LoopGains> = g.iter().map(|x| LoopGains { ta: x.tf, ..*x }).collect();
            take(p, "Ta", &tf, &mut g, |x| &mut x.ta)?;
        }
        if structure == Structure::Pi {
            take(p, "Fe", &d, &mut g, |x| &mut x.fe)?;
        }
        Ok(g)
    }
}

/// Reads a per-joint limit where 0 means none.
fn limit(p: &mut ParamSet, key: &str, default: Vec<f64>) -> Result<DVector<f64>> {
    Ok(p.joint(key, move || default)?.map(|v| if v > 0.0 { v } else { f64::INFINITY }))
}

/// `X_R` of one joint: the product of the loops' integral (or P) gains.
fn disturbance_rejection(structure: Structure, g: &LoopGains) -> f64 {
    match structure {
        Structure::Pi => g.kp,
        Structure::PPi => g.kp * g.kv,
        Structure::PPPi | Structure::PiPiPi => g.kp * g.kv * g.ka,
    }
}

/// The model's drive data, motor side.
struct DriveData {
    gear_ratio: DVector<f64>,
    /// `M̄_ii` (joint side, with the armature).
    mbar: Vec<f64>,
    /// `M̄_ii / k_r²`.
    inertia: Vec<f64>,
    /// Viscous friction over `k_r²`.
    viscous: DVector<f64>,
}

impl DriveData {
    fn new(model: &crate::model::Model) -> Result<Self> {
        let n = model.nv();
        if let Some((i, j)) = model
            .joints()
            .iter()
            .enumerate()
            .find(|(_, j)| !(j.drive().gear_ratio > 0.0 && j.drive().gear_ratio.is_finite()))
        {
            return Err(Error::InvalidParameter {
                name: format!("joint {} gear_ratio", i + 1),
                value: j.drive().gear_ratio,
                reason: "must be finite and > 0".into(),
            });
        }
        let gear_ratio = DVector::from_iterator(n, model.joints().iter().map(|j| j.drive().gear_ratio));
        let mbar = mean_inertia_diagonal(model)?;
        let inertia = (0..n).map(|i| mbar[i] / (gear_ratio[i] * gear_ratio[i])).collect();
        let viscous = DVector::from_iterator(
            n,
            model.joints().iter().map(|j| j.friction().viscous / (j.drive().gear_ratio * j.drive().gear_ratio)),
        );
        Ok(Self { gear_ratio, mbar, inertia, viscous })
    }
}

/// The state must belong to a controller of `n` joints (a restored state may not).
fn check_state(state: &PidCascadeState, n: usize) -> Result<()> {
    for (what, len) in [
        ("pid-cascade state position", state.position.len()),
        ("pid-cascade state velocity", state.velocity.len()),
        ("pid-cascade state acceleration", state.acceleration.len()),
        ("pid-cascade state filtered_velocity", state.filtered_velocity.len()),
        ("pid-cascade state held", state.held.len()),
    ] {
        if len != n {
            return Err(Error::SizeMismatch { what, expected: n, actual: len });
        }
    }
    Ok(())
}

impl ControlLaw for PidCascade {
    type State = PidCascadeState;
    const NAME: &'static str = "pid-cascade";
    const TABLE: &'static str = "pid_cascade";
    const PARAMS: &'static [ParamSpec] = PARAMS;
    const SPACE: Space = Space::Joint;
    const SUMMARY: &'static str = "independent joint control: position/velocity/acceleration loops per joint, motor side, feedforward, anti-windup";

    fn configure(setup: &Setup, params: &mut ParamSet) -> Result<Self> {
        let (model, period) = (setup.model, setup.period);
        let n = model.nv();
        let structure = Structure::from_index(params.choice("structure", 1)?);
        let drive = DriveData::new(model)?;
        let gains = Self::resolve_gains(setup, params, structure, &drive.inertia, &drive.mbar)?;
        let v_default = model
            .joints()
            .iter()
            .map(|j| if j.limits().velocity.is_finite() { j.drive().gear_ratio * j.limits().velocity } else { 0.0 })
            .collect();
        let v_max = limit(params, "v_max", v_default)?;
        let a_max = limit(params, "a_max", vec![0.0; n])?;
        let velocity_feedforward = params.flag("velocity_feedforward", true)?;
        let acceleration_feedforward =
            structure.acceleration_loop() && params.flag("acceleration_feedforward", true)?;
        let torque_feedforward = params.flag("torque_feedforward", true)?;
        let gravity = params.flag("gravity", GRAVITY_DEFAULT)?;
        let anti_windup = AntiWindup::from_index(params.choice("anti_windup", 0)?);
        let ratio = params.scalar("Tt_ratio", 1.0)?;
        let outer_divider = params.scalar("outer_divider", 1.0)? as u64;
        let h_outer = outer_divider as f64 * period;
        let tt = gains
            .iter()
            .map(|g| [(ratio * g.tp).max(h_outer), (ratio * g.tv).max(period), (ratio * g.ta).max(period)])
            .collect();
        let x_r = DVector::from_iterator(n, gains.iter().map(|g| disturbance_rejection(structure, g)));
        let filter_gain = DVector::from_iterator(
            n,
            gains.iter().map(|g| if g.tf > 0.0 { 1.0 - (-period / g.tf).exp() } else { 1.0 }),
        );
        Ok(Self {
            structure,
            gear_ratio: drive.gear_ratio,
            inertia: DVector::from_vec(drive.inertia),
            viscous: drive.viscous,
            gains,
            v_max,
            a_max,
            velocity_feedforward,
            acceleration_feedforward,
            torque_feedforward,
            gravity,
            anti_windup,
            tt,
            outer_divider,
            x_r,
            filter_gain,
            scratch: vec![Scratch::default(); n],
        })
    }

    fn activate(&mut self, ctx: &mut Ctx, input: &Input, qd: &DVector<f64>) -> Result<Self::State> {
        let n = self.gear_ratio.len();
        let mut preload: Vec<f64> =
            gravity(ctx.model, ctx.ws, input.q)?.iter().zip(self.gear_ratio.iter()).map(|(g, kr)| g / kr).collect();
        if self.gravity {
            let gd = gravity(ctx.model, ctx.ws, input.q_ref)?;
            for i in 0..n {
                preload[i] -= gd[i] / self.gear_ratio[i];
            }
        }
        let zeros = vec![Integrator::default(); n];
        let preloaded: Vec<Integrator> = preload.iter().map(|s| Integrator::new(*s)).collect();
        let (mut position, mut velocity, mut acceleration) = (zeros.clone(), zeros.clone(), zeros);
        match self.structure {
            Structure::Pi => position = preloaded,
            Structure::PPi => velocity = preloaded,
            Structure::PPPi | Structure::PiPiPi => acceleration = preloaded,
        }
        let filtered_velocity = (0..n).map(|i| self.gear_ratio[i] * qd[i]).collect();
        Ok(PidCascadeState { position, velocity, acceleration, filtered_velocity, held: vec![0.0; n] })
    }

    /// Real-time: allocation-free.
    fn output(&mut self, ctx: &mut Ctx, state: &Self::State, input: &Input, out: &mut Output) -> Result<()> {
        check_state(state, self.gear_ratio.len())?;
        let outer = ctx.tick.is_multiple_of(self.outer_divider);
        let g = if self.gravity { Some(gravity(ctx.model, ctx.ws, input.q_ref)?) } else { None };
        let mut e2 = 0.0;
        for i in 0..self.gear_ratio.len() {
            let kr = self.gear_ratio[i];
            let m = Motor {
                q: kr * input.q[i],
                v: kr * out.qd[i],
                q_d: kr * input.q_ref[i],
                v_d: kr * input.qd_ref[i],
                a_d: kr * input.qdd_ref[i],
            };
            // [common] gain_scheduling: the feedback gains proportional to I scaled by s_i(q)
            let s = ctx.schedule.map_or(1.0, |s| s[i]);
            let (mut tau_m, scratch) = self.joint_output(i, s, state, &m, outer, ctx.period);
            self.scratch[i] = scratch;
            if self.torque_feedforward {
                tau_m += self.inertia[i] * m.a_d + self.viscous[i] * m.v_d;
            }
            if let Some(g) = g {
                tau_m += g[i] / kr;
            }
            out.tau_law[i] = kr * tau_m;
            let e = input.q_ref[i] - input.q[i];
            e2 += e * e;
        }
        out.e_norm = e2.sqrt();
        Ok(())
    }

    /// Real-time: allocation-free.
    fn commit(&mut self, ctx: &mut Ctx, state: &mut Self::State, _input: &Input, out: &Output) -> Result<()> {
        check_state(state, self.gear_ratio.len())?;
        let outer = ctx.tick.is_multiple_of(self.outer_divider);
        let (h, h_outer) = (ctx.period, self.outer_divider as f64 * ctx.period);
        let aw = self.anti_windup;
        for i in 0..self.gear_ratio.len() {
            let sched = ctx.schedule.map_or(1.0, |s| s[i]);
            let (s, g, tt) = (self.scratch[i], self.scheduled_gains(i, sched), self.tt[i]);
            let kr = self.gear_ratio[i];
            // the torque the limit removed, motor side
            let d_tau = (out.tau[i] - out.tau_law[i]) / kr;
            match self.structure {
                Structure::Pi => {
                    if outer {
                        state.position[i].advance(s.x_p, h_outer, d_tau, aw, tt[0]);
                    }
                }
                Structure::PPi => state.velocity[i].advance(s.x_v, h, d_tau, aw, tt[1]),
                Structure::PPPi => state.acceleration[i].advance(s.x_a, h, d_tau, aw, tt[2]),
                Structure::PiPiPi => {
                    state.acceleration[i].advance(s.x_a, h, d_tau, aw, tt[2]);
                    let excess_v = s.excess_v + d_tau / (g.ka * g.ta);
                    state.velocity[i].advance(s.x_v, h, excess_v, aw, tt[1]);
                    if outer {
                        let excess_p = s.excess_p + excess_v / (g.kv * g.tv);
                        state.position[i].advance(s.x_p, h_outer, excess_p, aw, tt[0]);
                    }
                }
            }
            if self.structure.acceleration_loop() {
                let v = kr * out.qd[i];
                state.filtered_velocity[i] += self.filter_gain[i] * (v - state.filtered_velocity[i]);
            }
            if outer {
                state.held[i] = s.u_p;
            }
        }
        Ok(())
    }
}

/// One joint's motor-side measurement and reference.
struct Motor {
    q: f64,
    v: f64,
    q_d: f64,
    v_d: f64,
    a_d: f64,
}

impl PidCascade {
    /// The gains of joint `i` with the loop whose gain is proportional to `I` scaled by the schedule
    /// `s` (`C_P` and `F_e` of `pi`, `C_V` of `p-pi`, `C_A` of `p-p-pi` and `pi-pi-pi`; the outer loops'
    /// gains do not depend on `I`): the default feedback gains for the inertia `s I` (the feedforward
    /// `I q̈_md` keeps `I`).
    ///
    /// Real-time: allocation-free.
    fn scheduled_gains(&self, i: usize, s: f64) -> LoopGains {
        let mut g = self.gains[i];
        match self.structure {
            Structure::Pi => {
                g.kp *= s;
                g.fe *= s;
            }
            Structure::PPi => g.kv *= s,
            Structure::PPPi | Structure::PiPiPi => g.ka *= s,
        }
        g
    }

    /// The loops of joint `i` (motor torque before feedforward) with the schedule `s`, and what
    /// `commit` needs.
    ///
    /// Real-time: allocation-free.
    fn joint_output(
        &self,
        i: usize,
        s_i: f64,
        state: &PidCascadeState,
        m: &Motor,
        outer: bool,
        h: f64,
    ) -> (f64, Scratch) {
        let g = self.scheduled_gains(i, s_i);
        let mut s = Scratch::default();
        let e = m.q_d - m.q;
        let h_outer = self.outer_divider as f64 * h;
        s.u_p = match (outer, self.structure.position_pi()) {
            (false, _) => state.held[i],
            (true, true) => {
                s.x_p = g.kp * e;
                g.kp * g.tp * e + state.position[i].output(s.x_p, h_outer)
            }
            (true, false) => g.kp * e,
        };
        let v_ff = if self.velocity_feedforward { m.v_d } else { 0.0 };
        if self.structure == Structure::Pi {
            return (s.u_p + g.fe * (v_ff - m.v), s);
        }
        let v_raw = s.u_p + v_ff;
        let v_c = v_raw.clamp(-self.v_max[i], self.v_max[i]);
        s.excess_p = v_c - v_raw;
        let e_v = v_c - m.v;
        let a_fb = match self.structure {
            Structure::PPi => {
                s.x_v = g.kv * e_v;
                return (g.kv * g.tv * e_v + state.velocity[i].output(s.x_v, h), s);
            }
            Structure::PiPiPi => {
                s.x_v = g.kv * e_v;
                g.kv * g.tv * e_v + state.velocity[i].output(s.x_v, h)
            }
            _ => g.kv * e_v,
        };
        let a_raw = a_fb + if self.acceleration_feedforward { m.a_d } else { 0.0 };
        let a_c = a_raw.clamp(-self.a_max[i], self.a_max[i]);
        s.excess_v = a_c - a_raw;
        let a_hat = (m.v - state.filtered_velocity[i]) / g.tf;
        let e_a = a_c - a_hat;
        s.x_a = g.ka * e_a;
        (g.ka * g.ta * e_a + state.acceleration[i].output(s.x_a, h), s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn add(a: &[f64], b: &[f64]) -> Vec<f64> {
        (0..a.len().max(b.len())).map(|i| a.get(i).unwrap_or(&0.0) + b.get(i).unwrap_or(&0.0)).collect()
    }

    /// `(numerator, denominator)` of `K` (P) or `K (1 + sT)/s` (PI), ascending powers of `s`.
    fn controller(k: f64, t: Option<f64>) -> (Vec<f64>, Vec<f64>) {
        match t {
            Some(t) => (vec![k, k * t], vec![0.0, 1.0]),
            None => (vec![k], vec![1.0]),
        }
    }

    /// The continuous closed-loop characteristic polynomial of one joint `I s² θ = τ` under the cascade
    /// (the velocity filter `1/(1 + sT_f)` in the acceleration measurement), ascending, made monic.
    fn characteristic(structure: Structure, i: f64, g: &LoopGains) -> Vec<f64> {
        let c = match structure {
            Structure::Pi => vec![g.kp, g.kp * g.tp, g.fe, i],
            Structure::PPi => {
                // I s² + C_V (C_P + s) = 0
                let (nv, dv) = controller(g.kv, Some(g.tv));
                let (np, dp) = controller(g.kp, None);
                add(
                    &poly_mul(&poly_mul(&[0.0, 0.0, i], &dv), &dp),
                    &poly_mul(&nv, &add(&np, &poly_mul(&[0.0, 1.0], &dp))),
                )
            }
            Structure::PPPi | Structure::PiPiPi => {
                // I s² + C_A (C_V C_P + C_V s + s²/(1 + sT_f)) = 0
                let pi = structure == Structure::PiPiPi;
                let (np, dp) = controller(g.kp, pi.then_some(g.tp));
                let (nv, dv) = controller(g.kv, pi.then_some(g.tv));
                let (na, da) = controller(g.ka, Some(g.ta));
                let f = [1.0, g.tf];
                let plant = poly_mul(&poly_mul(&poly_mul(&poly_mul(&[0.0, 0.0, i], &da), &dv), &dp), &f);
                let inner = add(
                    &add(
                        &poly_mul(&poly_mul(&nv, &np), &f),
                        &poly_mul(&poly_mul(&poly_mul(&nv, &dp), &[0.0, 1.0]), &f),
                    ),
                    &poly_mul(&poly_mul(&dv, &dp), &[0.0, 0.0, 1.0]),
                );
                add(&plant, &poly_mul(&na, &inner))
            }
        };
        let lead = *c.last().unwrap();
        c.iter().map(|x| x / lead).collect()
    }

    #[test]
    fn default_gains_place_the_stated_poles() {
        // the characteristic polynomial of each structure, built from the gains alone, equals the target
        // of the module docs; 1e-9 relative to the coefficient sizes (ω⁵ ≈ 1e7 here) leaves room for the
        // bisection of pi-pi-pi (converged to 1e-15 relative) and rounding.
        for (i, w, z) in [(0.8, 12.0, 1.0), (2.5e-3, 25.0, 0.7), (1.0, 3.0, 1.3)] {
            let pair = [w * w, 2.0 * z * w, 1.0];
            for structure in [Structure::Pi, Structure::PPi, Structure::PPPi, Structure::PiPiPi] {
                let g = default_gains(structure, i, w, z).unwrap();
                let target = match structure {
                    Structure::Pi => poly_mul(&pair, &[w, 1.0]),
                    Structure::PPi => poly_mul(&pair, &[w * 0.5 / (1.0 + z), 1.0]),
                    Structure::PPPi => poly_mul(&poly_mul(&pair, &[w, 1.0]), &[1.0 / g.tf, 1.0]),
                    Structure::PiPiPi => poly_mul(
                        &poly_mul(&poly_mul(&pair, &[w, 1.0]), &poly_mul(&[w, 1.0], &[w, 1.0])),
                        &[1.0 / g.tf, 1.0],
                    ),
                };
                let c = characteristic(structure, i, &g);
                assert_eq!(c.len(), target.len(), "{structure:?}");
                let scale = target.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                for (k, (a, b)) in c.iter().zip(&target).enumerate() {
                    assert!((a - b).abs() <= 1e-9 * scale, "{structure:?} ω {w} ζ {z}: s^{k}: {a} vs {b}");
                }
                // X_R is the constant term of the (monic) polynomial times I, without the filter pole
                let x_r = match structure {
                    Structure::Pi => g.kp,
                    Structure::PPi => g.kp * g.kv,
                    _ => g.kp * g.kv * g.ka,
                };
                let filter = if structure.acceleration_loop() { g.tf } else { 1.0 };
                assert!((x_r - i * c[0] * filter).abs() <= 1e-9 * x_r, "{structure:?}: {x_r} vs {}", i * c[0] * filter);
            }
        }
    }

    #[test]
    fn high_frequency_velocity_gain_is_two_zeta_eff_omega_inertia() {
        // the gain pd_omega bounds: F_e, K_V T_V, K_A (1 + K_V T_f), K_A (1 + K_V T_V T_f)
        let (i, w, z) = (0.3, 10.0, 1.0);
        for structure in [Structure::Pi, Structure::PPi, Structure::PPPi, Structure::PiPiPi] {
            let g = default_gains(structure, i, w, z).unwrap();
            let d = match structure {
                Structure::Pi => g.fe,
                Structure::PPi => g.kv * g.tv,
                Structure::PPPi => g.ka * (1.0 + g.kv * g.tf),
                Structure::PiPiPi => g.ka * (1.0 + g.kv * g.tv * g.tf),
            };
            let expected = 2.0 * structure.zeta_eff(z) * w * i;
            assert!((d - expected).abs() < 1e-9 * expected, "{structure:?}: {d} vs {expected}");
        }
    }
}
