//! The stiffness check at plant construction and the automatic choice of substeps.
//!
//! The plant integrates joint damping and Coulomb friction implicitly ([`dissipation`](super::dissipation)),
//! so `h λ_max(M̄⁻¹ D)` may be anything. What stays explicit, and so bounds the step, is, at the initial
//! configuration `q0` (`M̄ = M(q0) + diag(armature)`):
//!
//! * the elastic transmissions: `|λ|` of each elastic joint's relative mode ([`elastic`](super::elastic)'s
//!   `ẍ = −μ (K x + D ẋ)`), usually by far the fastest;
//! * the gravity stiffness `K_g = ∂g/∂q (q0)` (symmetric: the Hessian of the potential): the linearized
//!   arm `M̄ δq̈ = −K_g δq` has modes `ω² = λ(M̄⁻¹ K_g)`; `|λ|` is used, an unstable pose's growth rate `√|λ|`
//!   bounds the step the same way. `K_g` by central differences of [`gravity`] (step 1e-6 rad).
//!
//! RK4 is stable for `h|λ| < 2√2` on the imaginary axis (2.785 on the real one), semi-implicit Euler for
//! `h|λ| < 2`. `auto` takes the fewest substeps with `h|λ| ≤` [`AUTO_TARGET`] = 0.5 for the fastest explicit
//! mode: a factor 5.6 (RK4) or 4 (Euler) inside the stability limit, and accurate (RK4 loses 0.13 % of a
//! mode's amplitude per period at `hω = 0.5`). Modes that appear far from `q0` are not seen (a
//! non-finite state then names the joint and the likely cause).

use crate::error::Result;
use crate::model::Model;
use crate::workspace::Workspace;
use crate::{crba, gravity};
use nalgebra::{DMatrix, DVector};
use std::fmt;
use std::str::FromStr;

use super::Integrator;

/// The `h|λ|` that `auto` substeps aim at for the fastest explicit mode.
pub const AUTO_TARGET: f64 = 0.5;
/// Real-axis stability limit of classical RK4 (`|1 + z + z²/2 + z³/6 + z⁴/24| = 1` at `z ≈ −2.785`).
pub const RK4_REAL_LIMIT: f64 = 2.785;
/// The most substeps `auto` picks.
pub const AUTO_MAX: u32 = 100_000;

/// How many integration steps per control period: a number, or `auto` from the stiffness check.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Substeps {
    /// The fewest substeps that keep the fastest explicit mode at `h|λ| ≤` [`AUTO_TARGET`].
    Auto,
    /// This many (≥ 1).
    Fixed(u32),
}

impl FromStr for Substeps {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        if s.eq_ignore_ascii_case("auto") {
            return Ok(Substeps::Auto);
        }
        match s.parse::<u32>() {
            Ok(n) if n >= 1 => Ok(Substeps::Fixed(n)),
            _ => Err(format!("expected `auto` or an integer ≥ 1, got `{s}`")),
        }
    }
}

impl fmt::Display for Substeps {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Substeps::Auto => f.write_str("auto"),
            Substeps::Fixed(n) => write!(f, "{n}"),
        }
    }
}

/// The substeps chosen for a control period and why.
#[derive(Clone, Debug, PartialEq)]
pub struct SubstepChoice {
    /// Integration steps per control period.
    pub substeps: u32,
    /// What decided it, for a human (`None` when one substep handles everything and nothing is stiff).
    pub note: Option<String>,
}

/// A mode of the plant at `q0` that bounds (or would bound) the step.
#[derive(Clone, Debug, PartialEq)]
pub struct Mode {
    /// The joint it is attributed to (its largest share).
    pub joint: String,
    /// Eigenvalue magnitude `|λ|` (rad/s or 1/s).
    pub lambda: f64,
}

/// What the plant integrates explicitly and implicitly, at `q0`.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Stiffness {
    /// The fastest elastic transmission mode (explicit).
    pub elastic: Option<Mode>,
    /// The fastest mode of the gravity stiffness, `√|λ|max(M̄⁻¹ K_g)` (explicit).
    pub gravity: Option<Mode>,
    /// The fastest viscous decay `λ_max(M̄⁻¹ D)` (1/s): integrated implicitly, reported only.
    pub damping: Option<Mode>,
}

impl Stiffness {
    /// The analysis of `model` at `q0`; `elastic` is the elastic part's fastest mode. Allocates.
    pub(crate) fn at(model: &Model, ws: &mut Workspace, q0: &[f64], elastic: Option<(usize, f64)>) -> Result<Self> {
        let n = model.nv();
        let name = |i: usize| model.joints()[i].name().to_string();
        let mut m = crba(model, ws, q0)?.clone();
        for (i, j) in model.joints().iter().enumerate().take(n) {
            m[(i, i)] += j.drive().armature;
        }
        let Some(chol) = m.clone().cholesky() else {
            return Ok(Self { elastic: elastic.map(|(i, l)| Mode { joint: name(i), lambda: l }), ..Self::default() });
        };
        // L⁻¹ X L⁻ᵀ for a symmetric X: the eigenvalues of M̄⁻¹ X
        let similar = |x: &DMatrix<f64>| {
            let l = chol.l();
            let mut y = x.clone();
            l.solve_lower_triangular_mut(&mut y);
            let mut yt = y.transpose();
            l.solve_lower_triangular_mut(&mut yt);
            0.5 * (&yt + yt.transpose())
        };
        let fastest = |x: &DMatrix<f64>, diag: &dyn Fn(usize) -> f64| -> Option<Mode> {
            let lambda = similar(x).symmetric_eigenvalues().iter().fold(0.0f64, |a, l| a.max(l.abs()));
            let joint = (0..n).max_by(|&a, &b| diag(a).total_cmp(&diag(b)))?;
            (lambda > 0.0 && lambda.is_finite()).then(|| Mode { joint: name(joint), lambda })
        };
        let m_inv = chol.inverse();
        let d = DMatrix::from_diagonal(&DVector::from_iterator(n, model.joints().iter().map(|j| j.friction().viscous)));
        let damping = fastest(&d, &|i| d[(i, i)] * m_inv[(i, i)]);
        let eps = 1e-6;
        let mut k_g = DMatrix::zeros(n, n);
        let mut qp = q0.to_vec();
        for j in 0..n {
            qp[j] = q0[j] + eps;
            let gp = gravity(model, ws, &qp)?.clone();
            qp[j] = q0[j] - eps;
            let gm = gravity(model, ws, &qp)?;
            k_g.set_column(j, &((gp - gm) / (2.0 * eps)));
            qp[j] = q0[j];
        }
        let k_g = 0.5 * (&k_g + k_g.transpose());
        let gravity =
            fastest(&k_g, &|i| (k_g[(i, i)] * m_inv[(i, i)]).abs()).map(|g| Mode { lambda: g.lambda.sqrt(), ..g });
        Ok(Self { elastic: elastic.map(|(i, l)| Mode { joint: name(i), lambda: l }), gravity, damping })
    }

    /// The fastest explicit mode: elastic or gravity, with its kind.
    fn fastest_explicit(&self) -> Option<(&'static str, &Mode)> {
        let e = self.elastic.as_ref().map(|m| ("the elastic transmission of joint", m));
        let g = self.gravity.as_ref().map(|m| ("the gravity stiffness, largest at joint", m));
        match (e, g) {
            (Some(a), Some(b)) => Some(if a.1.lambda >= b.1.lambda { a } else { b }),
            (a, b) => a.or(b),
        }
    }

    /// The substeps for a control period `dt` (s) with `integrator`: the fewest with `h|λ| ≤`
    /// [`AUTO_TARGET`] for the fastest explicit mode, and a note saying why (and which stiff damping is
    /// integrated implicitly).
    pub fn choose(&self, dt: f64, integrator: Integrator) -> SubstepChoice {
        let mut substeps = 1u32;
        let mut parts = Vec::new();
        if let Some((kind, m)) = self.fastest_explicit() {
            let need = (dt * m.lambda / AUTO_TARGET).ceil();
            if need > 1.0 {
                substeps = need.min(AUTO_MAX as f64) as u32;
                let h = dt / substeps as f64;
                parts.push(format!(
                    "{substeps} substeps per control period (h = {h:.3e} s): {kind} `{}` has |λ| = {:.3e} rad/s, \
                     h·|λ| = {:.3} (target {AUTO_TARGET}, {} stability limit {})",
                    m.joint,
                    m.lambda,
                    h * m.lambda,
                    match integrator {
                        Integrator::Rk4 => "RK4",
                        Integrator::SemiImplicitEuler => "semi-implicit Euler",
                    },
                    match integrator {
                        Integrator::Rk4 => RK4_REAL_LIMIT,
                        Integrator::SemiImplicitEuler => 2.0,
                    }
                ));
            }
        }
        let h = dt / substeps as f64;
        if let Some(d) = &self.damping {
            if h * d.lambda > 1.0 {
                parts.push(format!(
                    "joint damping is stiff (λ_max(M⁻¹D) = {:.3e} 1/s, largest at joint `{}`: h·λ = {:.3e}); it is \
                     integrated implicitly, stable for any h",
                    d.lambda,
                    d.joint,
                    h * d.lambda
                ));
            }
        }
        let note = (!parts.is_empty()).then(|| format!("--substeps auto: {}", parts.join("; ")));
        SubstepChoice { substeps, note }
    }
}
