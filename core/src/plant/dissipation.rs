//! The plant's friction step: joint damping integrated implicitly, Coulomb and Stribeck friction as
//! stiction. Used by every integration step of [`Plant`](super::Plant) whose arm has friction.
//!
//! # The scheme (implicit in the dissipative forces, explicit in the rest)
//!
//! With `M̄ = M(q) + diag(armature)`, `b = C(q, q̇) q̇ + g(q)`, `D = diag(F_v)` and the set-valued Coulomb
//! law `τ_c,i ∈ F_i · Sign(q̇_i)` (`Sign(0) = [−1, 1]`), one (sub)step of `h` from `(q, v)` first solves the
//! velocity-level problem of MuJoCo's `implicitfast` integrator (E. Todorov, "MuJoCo: Modeling, simulation
//! and visualization", mujoco.readthedocs.io, *Computation → Numerical integration*, the damping made
//! implicit), with the friction loss as a clamped velocity-level force as in MuJoCo's `frictionloss` and
//! ODE/Bullet joint motors:
//!
//! ```text
//! (M̄ + h D) v⁺ = M̄ v + h (τ − b) − h τ_c,      |τ_c,i| ≤ F_i(v_i),   τ_c,i = F_i sign(v⁺_i) where v⁺_i ≠ 0
//! F_i(v) = F_c + (F_s − F_c) exp(−(v / v_s)²)      (F_s = F_c without Stribeck data)
//! ```
//!
//! that is, `M̄ (v⁺ − v)/h = τ − b − D v⁺ − τ_c`: the damping acts on the velocity at the end of the step,
//! and the Coulomb torque is the one that stops the joint within the step if a torque `≤ F_i` can do it
//! (stiction: the joint is held at rest while the other torques on it stay below `F_i`), else `±F_i`
//! against the motion. The dissipative torque `τ_d = D v⁺ + τ_c` is then *held* over the step (like the
//! commanded torque) while RK4 or semi-implicit Euler integrate `M̄ q̈ = τ − τ_d − b` as before, so the
//! rest of the dynamics keeps its order. `F_i` is evaluated at the velocity at the start of the step (a
//! joint at rest breaks away at `F_s`); the negative Stribeck slope is thus explicit, but bounded.
//! This set-valued law is used for [`SignModel::Exact`] (the default, and what a URDF `friction` gives);
//! a joint whose robot file asks for [`SignModel::Smooth`] keeps the smooth law `F_i(v) tanh(v/ε)`,
//! linearized implicitly about `v` ([`smooth_coulomb`]), which cannot hold a joint exactly at rest but is
//! stable for any `ε`.
//!
//! Solution: `v_free = (M̄ + hD)⁻¹ (M̄ (v + h a_free))` with `a_free = M̄⁻¹ (τ − b)` from ABA (Cholesky of
//! `M̄ + hD`, SPD), then the Coulomb torques by projected Gauss–Seidel on the Delassus matrix
//! `W = h (M̄ + hD)⁻¹` restricted to the joints with `F_i > 0`: `τ_c,i ← clamp(τ_c,i + v⁺_i / W_ii, ±F_i)`,
//! `v⁺ = v_free − W τ_c` (a box-constrained convex QP, `min ½ v⁺ᵀ(M̄ + hD)v⁺ − v⁺ᵀ M̄(v + h a_free) +
//! h Σ F_i |v⁺_i|`; Gauss–Seidel converges for SPD `W`, exactly in one sweep for one joint or a diagonal
//! `W`). At most [`MAX_SWEEPS`] sweeps, stopping when no `τ_c,i` changes by more than [`SWEEP_TOL`]·`F_i`.
//!
//! # Stability and accuracy
//!
//! For the linear test problem `M̄ v̇ = −D v` (frozen `M̄`) a step maps `v ↦ (M̄ + hD)⁻¹ M̄ v` (RK4 and Euler
//! integrate a held torque exactly in `v`); in `w = M̄^{1/2} v` the map is the symmetric
//! `(I + h M̄^{-1/2} D M̄^{-1/2})⁻¹` with eigenvalues `1 / (1 + h μ_k)` in `(0, 1]`, `μ_k ≥ 0` the eigenvalues
//! of `M̄⁻¹ D`: the kinetic energy `½ vᵀ M̄ v` never grows, for every `h μ` (A- and L-stable, no sign
//! flipping as Crank–Nicolson would give at `h μ ≫ 1`). The Coulomb impulse opposes `v⁺` (maximal
//! dissipation), so it only removes energy too. The caveat of holding `τ_d` over the step: on a joint
//! whose velocity reverses within the step (`v_i v⁺_i < 0`, a swing turning round) the held torque, which
//! opposes `v⁺_i`, pushes along `v_i` until the reversal, work at most `h |τ_d,i| |v_i| / 2`: bounded, and
//! small because it needs `|v_i|` small enough for one step to reverse it; never a growth. The price is first order in the dissipative terms: one
//! joint of inertia `m` and damping `d` decays as `v_n = v_0 (1 + hλ)^{−n}`, `λ = d/m`, against the exact
//! `v_0 e^{−λ t}`; per step `ln(1 + x) = x − x²/2 + …` (`x = hλ`), so the log error at `t = n h` is
//! `t/h · (x − ln(1 + x)) ≤ λ² h t / 2` (2.5 % at λ = 10 s⁻¹, h = 1 ms, t = 0.5 s; at `hλ ≫ 1` both
//! solutions are below `v_0 / (1 + hλ)` after one step). The explicit remainder (gravity, Coriolis, elastic
//! transmissions) keeps RK4's (or Euler's) stability limit, which [`Plant::choose_substeps`](super::Plant::choose_substeps)
//! checks.

use crate::error::{Error, Result};
use crate::friction::{Friction, SignModel};
use crate::model::Model;
use crate::workspace::Workspace;
use crate::{aba, crba};
use nalgebra::{Cholesky, DMatrix, DVector};

/// Largest number of projected Gauss–Seidel sweeps per step.
pub const MAX_SWEEPS: usize = 200;
/// Gauss–Seidel stops when no Coulomb torque changes by more than this fraction of its bound.
pub const SWEEP_TOL: f64 = 1e-12;

/// Whether the joint's Coulomb law is set-valued (stiction): [`SignModel::Exact`]. A
/// [`SignModel::Smooth`] joint keeps its smooth law `F_i(v) tanh(v/ε)`, linearized implicitly instead
/// ([`smooth_coulomb`]).
#[inline]
fn set_valued(f: &Friction) -> bool {
    matches!(f.sign, SignModel::Exact)
}

/// The smooth Coulomb torque `g(v) = F_i(v) tanh(v/ε)` and its slope `max(0, g'(v))` (N·m, N·m·s/rad):
/// the slope enters the implicit matrix like a damping (`g(v⁺) ≈ g(v) + g'(v)(v⁺ − v)`, the linearized
/// velocity-dependent force of MuJoCo's `implicitfast`), so that a narrow transition `ε` (slope
/// `F_c/ε`) is as stable as any damping; a negative (Stribeck) slope stays explicit.
///
/// Real-time: allocation-free.
#[inline]
pub fn smooth_coulomb(f: &Friction, v: f64) -> (f64, f64) {
    let SignModel::Smooth { velocity: eps } = f.sign else { return (0.0, 0.0) };
    let t = (v / eps).tanh();
    let (level, dlevel) = match f.stribeck {
        Some(s) => {
            let e = (-(v / s.velocity).powi(2)).exp();
            (
                f.coulomb + (s.static_torque - f.coulomb) * e,
                (s.static_torque - f.coulomb) * e * (-2.0 * v / (s.velocity * s.velocity)),
            )
        }
        None => (f.coulomb, 0.0),
    };
    (level * t, (dlevel * t + level * (1.0 - t * t) / eps).max(0.0))
}

/// Coulomb bound `F_i(v) = F_c + (F_s − F_c) exp(−(v/v_s)²)` (N·m), ≥ 0.
///
/// Real-time: allocation-free.
#[inline]
pub fn coulomb_bound(f: &Friction, v: f64) -> f64 {
    let level = match f.stribeck {
        Some(s) => f.coulomb + (s.static_torque - f.coulomb) * (-(v / s.velocity).powi(2)).exp(),
        None => f.coulomb,
    };
    level.max(0.0)
}

/// The dissipative torque `τ_d = d v⁺ + τ_c` of one decoupled joint of inertia `m` (kg·m²) at velocity
/// `v` with the other torques `force` (N·m) over a step `h`: the scalar case of the module's problem,
/// `(m + h d) v⁺ = m v + h force − h τ_c`. Returns `(τ_d, v⁺)`.
///
/// Real-time: allocation-free.
#[inline]
pub fn scalar(f: &Friction, m: f64, v: f64, force: f64, h: f64) -> (f64, f64) {
    if !set_valued(f) {
        let (g, slope) = smooth_coulomb(f, v);
        let v_plus = (m * v + h * (force - g + slope * v)) / (m + h * (f.viscous + slope));
        return (f.viscous * v_plus + g + slope * (v_plus - v), v_plus);
    }
    let a = m + h * f.viscous;
    let v_free = (m * v + h * force) / a;
    let bound = coulomb_bound(f, v);
    // τ_c that stops the joint: v⁺ = v_free − h τ_c / a = 0
    let tau_c = (v_free * a / h).clamp(-bound, bound);
    let v_plus = v_free - h * tau_c / a;
    (f.viscous * v_plus + tau_c, v_plus)
}

/// The friction step of a chain (see the module doc): buffers sized once, the solve allocation-free.
#[derive(Clone, Debug)]
pub(crate) struct Dissipation {
    /// Each joint's friction (zero for the joints left out, e.g. the link side of elastic joints).
    friction: Vec<Friction>,
    /// Joints with a set-valued Coulomb or Stribeck term.
    coulomb: Vec<usize>,
    /// Per joint: the smooth Coulomb torque at the step's start and its implicit slope (0 where exact).
    smooth: Vec<(f64, f64)>,
    /// `M̄ + hD`, factorized in place.
    a: DMatrix<f64>,
    /// `W / h = (M̄ + hD)⁻¹` on the Coulomb joints' columns.
    inv: DMatrix<f64>,
    w: DVector<f64>,
    v_plus: DVector<f64>,
    tau_c: DVector<f64>,
    bound: DVector<f64>,
}

impl Dissipation {
    /// `None` when no joint of `model` with `include(i)` has friction.
    pub(crate) fn new(model: &Model, include: impl Fn(usize) -> bool) -> Option<Self> {
        let n = model.nv();
        let friction: Vec<Friction> = model
            .joints()
            .iter()
            .enumerate()
            .map(|(i, j)| if include(i) { *j.friction() } else { Friction::default() })
            .collect();
        if friction.iter().all(Friction::is_zero) {
            return None;
        }
        let coulomb = (0..n)
            .filter(|&i| {
                set_valued(&friction[i])
                    && (friction[i].coulomb > 0.0 || friction[i].stribeck.is_some_and(|s| s.static_torque > 0.0))
            })
            .collect();
        let z = || DVector::zeros(n);
        Some(Self {
            friction,
            coulomb,
            smooth: vec![(0.0, 0.0); n],
            a: DMatrix::zeros(n, n),
            inv: DMatrix::zeros(n, n),
            w: z(),
            v_plus: z(),
            tau_c: z(),
            bound: z(),
        })
    }

    /// The velocity `v⁺` at the end of the last solved step.
    pub(crate) fn v_plus(&self) -> &DVector<f64> {
        &self.v_plus
    }

    /// The dissipative torque `τ_d = D v⁺ + τ_c` (N·m) to hold over a step `h` from `(q, v)` under the
    /// other joint torques `tau` into `out` (see the module doc). `v⁺` is kept ([`Self::v_plus`]).
    ///
    /// Real-time: allocation-free (except on the error path).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn solve(
        &mut self,
        model: &Model,
        ws: &mut Workspace,
        q: &[f64],
        v: &[f64],
        tau: &[f64],
        h: f64,
        out: &mut DVector<f64>,
    ) -> Result<()> {
        let n = model.nv();
        // v + h a_free, a_free = M̄⁻¹ (τ − b)
        let a_free = aba(model, ws, q, v, tau)?;
        for i in 0..n {
            self.v_plus[i] = v[i] + h * a_free[i];
        }
        let m = crba(model, ws, q)?;
        let mut a = std::mem::replace(&mut self.a, DMatrix::zeros(0, 0));
        a.copy_from(m);
        for (i, j) in model.joints().iter().enumerate().take(n) {
            a[(i, i)] += j.drive().armature;
        }
        // w = M̄ (v + h a_free) = M̄ v + h (τ − b), less the smooth Coulomb torques' explicit part
        self.w.gemv(1.0, &a, &self.v_plus, 0.0);
        for i in 0..n {
            let (g, slope) = smooth_coulomb(&self.friction[i], v[i]);
            self.smooth[i] = (g, slope);
            self.w[i] -= h * (g - slope * v[i]);
            a[(i, i)] += h * (self.friction[i].viscous + slope);
        }
        let Some(chol) = Cholesky::new(a) else {
            self.a = DMatrix::zeros(n, n);
            return Err(Error::NotPositiveDefinite { what: "the plant's M(q) + diag(armature) + h·D" });
        };
        self.v_plus.copy_from(&self.w);
        chol.solve_mut(&mut self.v_plus);
        self.tau_c.fill(0.0);
        if !self.coulomb.is_empty() {
            self.inv.fill_with_identity();
            chol.solve_mut(&mut self.inv);
            self.coulomb_pgs(v, h);
        }
        self.a = chol.unpack_dirty();
        for i in 0..n {
            let (g, slope) = self.smooth[i];
            out[i] = self.friction[i].viscous * self.v_plus[i] + self.tau_c[i] + g + slope * (self.v_plus[i] - v[i]);
        }
        Ok(())
    }

    /// Projected Gauss–Seidel for `τ_c` on the Coulomb joints; `v_plus` holds `v_free` on entry and `v⁺`
    /// on return.
    fn coulomb_pgs(&mut self, v: &[f64], h: f64) {
        let (inv, tau_c, bound, v_plus) = (&self.inv, &mut self.tau_c, &mut self.bound, &mut self.v_plus);
        for &i in &self.coulomb {
            bound[i] = coulomb_bound(&self.friction[i], v[i]);
        }
        for _ in 0..MAX_SWEEPS {
            let mut changed = false;
            for &i in &self.coulomb {
                // v⁺_i = v_free,i − h Σ_j inv_ij τ_c,j, kept up to date in v_plus
                let step = (tau_c[i] + v_plus[i] / (h * inv[(i, i)])).clamp(-bound[i], bound[i]) - tau_c[i];
                if step != 0.0 {
                    tau_c[i] += step;
                    for &k in &self.coulomb {
                        v_plus[k] -= h * inv[(k, i)] * step;
                    }
                    changed |= step.abs() > SWEEP_TOL * bound[i];
                }
            }
            if !changed {
                break;
            }
        }
        // the non-Coulomb joints see the Coulomb torques through the coupling: v⁺ = v_free − h A⁻¹ τ_c
        for k in 0..v_plus.len() {
            if !self.coulomb.contains(&k) {
                let s: f64 = self.coulomb.iter().map(|&j| inv[(k, j)] * tau_c[j]).sum();
                v_plus[k] -= h * s;
            }
        }
    }
}
