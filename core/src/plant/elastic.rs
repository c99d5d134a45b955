//! Elastic joints: the two-mass (flexible-joint) model of Spong, with an optional backlash dead band.
//!
//! ```text
//! link side:     M(q) q̈ + C(q, q̇) q̇ + g(q) = τ_J
//! motor side:    B θ̈ + τ_f(θ̇) + τ_J = τ                      τ = sat(commanded torque), B = diag(k_r² I_m)
//! transmission:  τ_J = K dz(θ − q, δ) + D (θ̇ − q̇) [|θ − q| > δ]
//! dead zone:     dz(x, δ) = x − δ (x > δ),  0 (|x| ≤ δ),  x + δ (x < −δ)
//! ```
//!
//! M. W. Spong, "Modeling and control of elastic joint robots", ASME J. Dyn. Syst. Meas. Control 109(4),
//! 1987, 310–319; A. De Luca, W. Book, "Robots with flexible elements", Springer Handbook of Robotics
//! (2008), ch. 13, §13.1.1 (the "reduced model"). `θ = θ_m / k_r` is the motor position reflected to the
//! joint side; `K`, `D`, `δ` are joint-side quantities (N·m/rad, N·m·s/rad, rad) from the robot file
//! (`joint_stiffness`, `joint_damping`, `backlash`).
//!
//! * **Two masses.** The rotor is a separate mass `B` (the joint's armature) behind the spring, so for an
//!   elastic joint the armature is *not* added to `M(q)`: the link side is integrated with ABA on a copy of
//!   the model whose elastic joints have zero armature. Rigid joints of the same arm keep the rigid law
//!   `(M + diag(armature)) q̈ + … = τ − τ_f(q̇)` and `θ = q`. As in Spong's model, the rotor's kinetic energy
//!   is that of its own spin, `½ B θ̇²`: the gyroscopic coupling between rotor and link motion is neglected
//!   (accurate for large gear ratios); the rotor's mass belongs to the link bodies of the URDF.
//! * **Friction on the motor side.** The joint's whole friction model acts on `θ̇` and the link side is
//!   frictionless (integrated as in the rigid plant, [`dissipation`]: per step the
//!   rotor's `(B + h F_v) θ̇⁺ = B θ̇ + h (τ − τ_J) − h τ_c` with `|τ_c| ≤ F_c` gives the dissipative torque
//!   held over the step; the rigid joints of the arm solve the coupled problem on the link model): friction is in the motor bearings and the gear mesh, in front of the compliant element
//!   (harmonic-drive flexspline, belt, torque sensor), which is how Spong and De Luca place it; and the
//!   parameters were identified as joint-side torques of the whole drive, which this keeps exact in the
//!   rigid limit `K → ∞` (`θ̇ → q̇`).
//! * **Backlash, dead-zone model** (M. Nordin, P.-O. Gutman, "Controlling mechanical systems with backlash —
//!   a survey", Automatica 38, 2002, §2): inside the gap `|θ − q| ≤ δ` no torque is transmitted, outside it
//!   the spring is compressed by `|θ − q| − δ` and the damper acts. Limitations: the damping switches on at
//!   the contact (the torque jumps by `D (θ̇ − q̇)`, a non-smooth right-hand side where RK4 drops to low order
//!   for the step that crosses); with `D > 0` the contact can briefly *pull* while the gap reopens, which a
//!   gear mesh cannot (Nordin–Gutman's "physical" model clips that); impacts have no restitution and the
//!   gap holds no mass. A rigid joint has no backlash here: the dead band needs the contact stiffness `K`
//!   (a stiff default would hide a parameter that decides the step size).
//! * **Energy.** `E = T(q, q̇) + ½ θ̇ᵀ B θ̇ + U_g(q) + Σ ½ K dz(θ − q, δ)²` (`T` without the elastic joints'
//!   armature), `dE/dt = θ̇ᵀ (τ − τ_f(θ̇)) − Σ D (θ̇ − q̇)² [|θ − q| > δ]` over the elastic joints.
//! * **Stiffness and the step.** The relative coordinate `x = θ − q` of joint `i` obeys, linearized at `q0`
//!   with the other joints free, `ẍ = −μ (K x + D ẋ)`, `μ = 1/B + (M_link⁻¹)_ii` (for one joint
//!   `μ = 1/B + 1/I`, natural frequency `ω = √(μ K)`); the fastest eigenvalue has `|λ| = ω` when
//!   underdamped, `(μD + √(μ²D² − 4μK)) / 2` otherwise. Explicit integration is stable for
//!   `h|λ| < 2√2` (RK4, imaginary axis; 2.785 on the real axis) and `h|λ| < 2` (semi-implicit Euler):
//!   [`Plant::step`](super::Plant::step) refuses `h|λ| > 2.5` (RK4) or `> 1.8` (Euler), evaluated at `q0`,
//!   with the number of substeps that would do. Accuracy wants less: at `hω = 0.5` RK4 loses 0.13 % of the
//!   spring mode's amplitude per period, at `hω = 1` 3.8 %.

use crate::error::{Error, Result};
use crate::model::{Joint, Model};
use crate::workspace::Workspace;
use crate::{aba, crba, gravity, kinetic_energy, potential_energy};
use nalgebra::DVector;

use super::dissipation::{self, Dissipation};
use super::{Integrator, PlantState};

/// Largest `h|λ|` [`Plant::step`](super::Plant::step) accepts with RK4 (its stability limit is 2√2 ≈ 2.83).
pub const RK4_STABILITY_BOUND: f64 = 2.5;
/// Largest `h|λ|` accepted with semi-implicit Euler (its stability limit is 2).
pub const EULER_STABILITY_BOUND: f64 = 1.8;

/// `dz(x, δ)`: `x − δ` above the band, `x + δ` below, 0 inside (`δ ≥ 0`).
///
/// Real-time: allocation-free.
#[inline]
pub fn dead_zone(x: f64, delta: f64) -> f64 {
    if x > delta {
        x - delta
    } else if x < -delta {
        x + delta
    } else {
        0.0
    }
}

/// The elastic transmission of one joint (joint-side units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transmission {
    /// Stiffness `K` (N·m/rad), > 0.
    pub stiffness: f64,
    /// Damping `D` (N·m·s/rad), ≥ 0.
    pub damping: f64,
    /// Backlash half width `δ` (rad), ≥ 0.
    pub backlash: f64,
    /// Rotor inertia reflected to the joint, `B = k_r² I_m` (kg·m²), > 0.
    pub rotor: f64,
}

impl Transmission {
    /// The joint's transmission: `None` for a rigid joint; an error naming the joint for invalid data
    /// (`K ≤ 0`, `D < 0`, `δ < 0`, no rotor inertia, or damping/backlash on a rigid joint).
    pub fn of_joint(joint: &Joint) -> Result<Option<Self>> {
        let d = &joint.drive();
        let bad = |key: &str, value: f64, reason: &str| Error::InvalidParameter {
            name: format!("joints.{}.{key}", joint.name()),
            value,
            reason: reason.into(),
        };
        let Some(stiffness) = d.joint_stiffness else {
            for (key, v) in [("joint_damping", d.joint_damping), ("backlash", d.backlash)] {
                if v != 0.0 {
                    return Err(bad(key, v, "only with joint_stiffness (an elastic joint)"));
                }
            }
            return Ok(None);
        };
        if !(stiffness > 0.0 && stiffness.is_finite()) {
            return Err(bad("joint_stiffness", stiffness, "must be finite and > 0"));
        }
        for (key, v) in [("joint_damping", d.joint_damping), ("backlash", d.backlash)] {
            if !(v >= 0.0 && v.is_finite()) {
                return Err(bad(key, v, "must be finite and ≥ 0"));
            }
        }
        if !(d.armature > 0.0 && d.armature.is_finite()) {
            return Err(bad(
                "armature",
                d.armature,
                "an elastic joint needs a rotor: give rotor_inertia > 0 or armature > 0",
            ));
        }
        Ok(Some(Self { stiffness, damping: d.joint_damping, backlash: d.backlash, rotor: d.armature }))
    }

    /// `τ_J = K dz(x, δ) + D ẋ [|x| > δ]` for the deflection `x = θ − q` (rad) and its rate `ẋ` (rad/s).
    ///
    /// Real-time: allocation-free.
    #[inline]
    pub fn torque(&self, x: f64, xd: f64) -> f64 {
        let in_contact = self.backlash == 0.0 || x.abs() > self.backlash;
        if in_contact {
            self.stiffness * dead_zone(x, self.backlash) + self.damping * xd
        } else {
            0.0
        }
    }

    /// Spring energy `½ K dz(x, δ)²` (J).
    #[inline]
    pub fn potential(&self, x: f64) -> f64 {
        let e = dead_zone(x, self.backlash);
        0.5 * self.stiffness * e * e
    }

    /// The static deflection `x` that transmits `tau` (`K dz(x, δ) = τ`; the middle of the gap for τ = 0).
    #[inline]
    pub fn deflection_for(&self, tau: f64) -> f64 {
        let x = tau / self.stiffness;
        if tau > 0.0 {
            x + self.backlash
        } else if tau < 0.0 {
            x - self.backlash
        } else {
            0.0
        }
    }

    /// Fastest eigenvalue magnitude `|λ|` (rad/s) of `ẍ = −μ (K x + D ẋ)`; `mu = 1/B + (M⁻¹)_ii`.
    fn fastest_mode(&self, mu: f64) -> f64 {
        let (c, k) = (mu * self.damping, mu * self.stiffness);
        let disc = c * c - 4.0 * k;
        if disc < 0.0 {
            k.sqrt()
        } else {
            0.5 * (c + disc.sqrt())
        }
    }
}

/// The elastic part of a plant: the link-side model, the transmissions and the extended-state buffers.
#[derive(Clone, Debug)]
pub(crate) struct Elastic {
    sys: TwoMass,
    /// Per joint: undamped natural frequency `√(μ K)` at q0 (rad/s), `None` for a rigid joint.
    omega: Vec<Option<f64>>,
    /// The joint with the fastest transmission mode and its `|λ|` at q0 (rad/s).
    fastest: (usize, f64),
    /// Stage derivatives of the extended state `x = [q; θ]`, `v = [q̇; θ̇]` (length 2n).
    kx: [DVector<f64>; 4],
    kv: [DVector<f64>; 4],
    tx: DVector<f64>,
    tv: DVector<f64>,
    x: DVector<f64>,
    v: DVector<f64>,
    /// Torque on the link side per joint (n).
    tau_link: DVector<f64>,
    /// Dissipative torque held over the step per joint (n): motor side for elastic joints, link side for
    /// rigid ones.
    tau_d: DVector<f64>,
    /// The friction step of the rigid joints on the link model (`None`: none has friction).
    dissipation: Option<Dissipation>,
    /// Whether any elastic joint has motor-side friction.
    motor_friction: bool,
}

impl Elastic {
    /// `None` when every joint is rigid. Computes the natural frequencies at `q0` (allocates).
    pub(crate) fn new(model: &Model, ws: &mut Workspace, q0: &[f64]) -> Result<Option<Self>> {
        let joints = model.joints().iter().map(Transmission::of_joint).collect::<Result<Vec<_>>>()?;
        if joints.iter().all(Option::is_none) {
            return Ok(None);
        }
        let n = model.nv();
        let mut link = model.clone();
        for (j, t) in link.joints.iter_mut().zip(&joints) {
            if t.is_some() {
                j.drive.armature = 0.0;
            }
        }
        let mut m = crba(&link, ws, q0)?.clone();
        for (i, j) in link.joints().iter().enumerate() {
            m[(i, i)] += j.drive().armature;
        }
        let m_inv = m
            .cholesky()
            .ok_or(Error::NotPositiveDefinite { what: "link-side mass matrix M(q0) (no armature on elastic joints)" })?
            .inverse();
        let mut omega = vec![None; n];
        let mut fastest = (0, 0.0);
        for (i, t) in joints.iter().enumerate() {
            if let Some(t) = t {
                let mu = 1.0 / t.rotor + m_inv[(i, i)];
                omega[i] = Some((mu * t.stiffness).sqrt());
                let lambda = t.fastest_mode(mu);
                if lambda > fastest.1 {
                    fastest = (i, lambda);
                }
            }
        }
        let z = || DVector::zeros(2 * n);
        let dissipation = Dissipation::new(&link, |i| joints[i].is_none());
        let motor_friction = joints.iter().zip(link.joints()).any(|(t, j)| t.is_some() && !j.friction().is_zero());
        Ok(Some(Self {
            dissipation,
            motor_friction,
            tau_d: DVector::zeros(n),
            sys: TwoMass { link, joints },
            omega,
            fastest,
            kx: [z(), z(), z(), z()],
            kv: [z(), z(), z(), z()],
            tx: z(),
            tv: z(),
            x: z(),
            v: z(),
            tau_link: DVector::zeros(n),
        }))
    }

    /// Joint `i`'s transmission (`None`: rigid).
    pub(crate) fn transmission(&self, i: usize) -> Option<&Transmission> {
        self.sys.joints.get(i).and_then(Option::as_ref)
    }

    /// Undamped natural frequency of joint `i` at q0 (rad/s).
    pub(crate) fn omega(&self, i: usize) -> Option<f64> {
        self.omega.get(i).copied().flatten()
    }

    /// The joint with the fastest transmission mode and its `|λ|` at q0 (rad/s).
    pub(crate) fn fastest(&self) -> (usize, f64) {
        self.fastest
    }

    /// Motor positions holding the links still against gravity at `q`: `θ_i = q_i + x_i` with
    /// `K dz(x_i, δ) = g_i(q)` for elastic joints, `θ_i = q_i` for rigid ones.
    ///
    /// Real-time: allocation-free.
    pub(crate) fn static_motor_positions(&self, ws: &mut Workspace, q: &[f64], theta: &mut [f64]) -> Result<()> {
        let g = gravity(&self.sys.link, ws, q)?;
        for (i, t) in self.sys.joints.iter().enumerate() {
            theta[i] = q[i] + t.map_or(0.0, |t| t.deflection_for(g[i]));
        }
        Ok(())
    }

    /// Refuses a step `h` (s) too long for the fastest mode, suggesting a number of substeps.
    pub(crate) fn check_step(&self, h: f64, substeps: u32, integrator: Integrator) -> Result<()> {
        let bound = match integrator {
            Integrator::Rk4 => RK4_STABILITY_BOUND,
            Integrator::SemiImplicitEuler => EULER_STABILITY_BOUND,
        };
        let (i, lambda) = self.fastest;
        if h * lambda <= bound {
            return Ok(());
        }
        let needed = (substeps as f64 * h * lambda / bound).ceil();
        Err(Error::StiffJoint {
            joint: self.sys.link.joints()[i].name().to_string(),
            omega: lambda,
            h,
            bound,
            substeps: needed.min(u32::MAX as f64) as u32,
        })
    }

    /// `substeps` integration steps of `h` from `state` with the torque `state.tau_applied`; on error,
    /// or with `Some(joint)` when the state turned non-finite there, the state is unchanged.
    ///
    /// Real-time: allocation-free.
    pub(crate) fn integrate(
        &mut self,
        ws: &mut Workspace,
        integrator: Integrator,
        substeps: u32,
        h: f64,
        state: &mut PlantState,
    ) -> Result<Option<usize>> {
        let n = self.sys.link.nv();
        self.x.as_mut_slice()[..n].copy_from_slice(&state.q);
        self.x.as_mut_slice()[n..].copy_from_slice(&state.theta);
        self.v.as_mut_slice()[..n].copy_from_slice(&state.qd);
        self.v.as_mut_slice()[n..].copy_from_slice(&state.thetad);
        for _ in 0..substeps {
            self.dissipative_torque(ws, &state.tau_applied, h)?;
            match integrator {
                Integrator::Rk4 => self.rk4(ws, &state.tau_applied, h)?,
                Integrator::SemiImplicitEuler => self.semi_implicit_euler(ws, &state.tau_applied, h)?,
            }
        }
        if let Some(bad) = self.x.iter().chain(self.v.iter()).position(|v| !v.is_finite()) {
            return Ok(Some(bad % n));
        }
        let (x, v) = (self.x.as_slice(), self.v.as_slice());
        state.q.copy_from_slice(&x[..n]);
        state.theta.copy_from_slice(&x[n..]);
        state.qd.copy_from_slice(&v[..n]);
        state.thetad.copy_from_slice(&v[n..]);
        for (i, t) in self.sys.joints.iter().enumerate() {
            if t.is_none() {
                state.theta[i] = state.q[i];
                state.thetad[i] = state.qd[i];
            }
        }
        Ok(None)
    }

    /// The dissipative torques `tau_d` to hold over the next step from `(x, v)`: each elastic joint's
    /// rotor alone (scalar implicit step against `τ − τ_J`), the rigid joints coupled on the link model
    /// (against `τ`, with the elastic joints' `τ_J` as their link torque).
    ///
    /// Real-time: allocation-free (except on the error path).
    fn dissipative_torque(&mut self, ws: &mut Workspace, tau: &[f64], h: f64) -> Result<()> {
        let n = self.sys.link.nv();
        let (q, theta) = self.x.as_slice().split_at(n);
        let (qd, thetad) = self.v.as_slice().split_at(n);
        self.tau_d.fill(0.0);
        if let Some(d) = &mut self.dissipation {
            for (i, t) in self.sys.joints.iter().enumerate() {
                self.tau_link[i] = match t {
                    Some(t) => t.torque(theta[i] - q[i], thetad[i] - qd[i]),
                    None => tau[i],
                };
            }
            d.solve(&self.sys.link, ws, q, qd, self.tau_link.as_slice(), h, &mut self.tau_d)?;
        }
        if self.motor_friction {
            for (i, t) in self.sys.joints.iter().enumerate() {
                if let Some(t) = t {
                    let tau_j = t.torque(theta[i] - q[i], thetad[i] - qd[i]);
                    let f = self.sys.link.joints()[i].friction();
                    self.tau_d[i] = dissipation::scalar(f, t.rotor, thetad[i], tau[i] - tau_j, h).0;
                }
            }
        }
        Ok(())
    }

    fn rk4(&mut self, ws: &mut Workspace, tau: &[f64], h: f64) -> Result<()> {
        let (sys, tau_link, tau_d) = (&self.sys, &mut self.tau_link, &self.tau_d);
        let (x, v) = (&mut self.x, &mut self.v);
        let (kx, kv, tx, tv) = (&mut self.kx, &mut self.kv, &mut self.tx, &mut self.tv);
        kx[0].copy_from(v);
        sys.accel(ws, tau, tau_d, x, v, &mut kv[0], tau_link)?;
        for stage in 1..4 {
            let c = if stage == 3 { h } else { 0.5 * h };
            tx.copy_from(x);
            tx.axpy(c, &kx[stage - 1], 1.0);
            tv.copy_from(v);
            tv.axpy(c, &kv[stage - 1], 1.0);
            kx[stage].copy_from(tv);
            sys.accel(ws, tau, tau_d, tx, tv, &mut kv[stage], tau_link)?;
        }
        for (k, w) in [(0usize, 1.0), (1, 2.0), (2, 2.0), (3, 1.0)] {
            x.axpy(w * h / 6.0, &kx[k], 1.0);
            v.axpy(w * h / 6.0, &kv[k], 1.0);
        }
        Ok(())
    }

    fn semi_implicit_euler(&mut self, ws: &mut Workspace, tau: &[f64], h: f64) -> Result<()> {
        self.sys.accel(ws, tau, &self.tau_d, &self.x, &self.v, &mut self.kv[0], &mut self.tau_link)?;
        self.v.axpy(h, &self.kv[0], 1.0);
        self.x.axpy(h, &self.v, 1.0);
        Ok(())
    }

    /// `(T, U)` (J): `T` link kinetic energy (armature of rigid joints included) plus `½ B θ̇²`, `U`
    /// gravity plus `½ K dz(θ − q, δ)²`.
    ///
    /// Real-time: allocation-free.
    pub(crate) fn energy(&self, ws: &mut Workspace, state: &PlantState) -> Result<(f64, f64)> {
        let mut t = kinetic_energy(&self.sys.link, ws, &state.q, &state.qd)?;
        let mut u = potential_energy(&self.sys.link, ws, &state.q)?;
        for (i, tr) in self.sys.joints.iter().enumerate() {
            if let Some(tr) = tr {
                t += 0.5 * tr.rotor * state.thetad[i] * state.thetad[i];
                u += tr.potential(state.theta[i] - state.q[i]);
            }
        }
        Ok((t, u))
    }
}

/// The equations: the link-side model and the transmissions.
#[derive(Clone, Debug)]
struct TwoMass {
    /// The plant model with zero armature on elastic joints (their rotor is the separate mass `B`).
    link: Model,
    /// Per joint: its transmission, `None` for a rigid joint.
    joints: Vec<Option<Transmission>>,
}

impl TwoMass {
    /// `[q̈; θ̈]` of the extended state `x = [q; θ]`, `v = [q̇; θ̇]` into `out` (2n): the transmission
    /// torques, the motor side joint by joint, the link side with ABA on the armature-free link model
    /// (`tau_link`: scratch of length n). Friction is the held dissipative torque `tau_d` (motor side of
    /// elastic joints, link side of rigid ones).
    ///
    /// Real-time: allocation-free.
    #[allow(clippy::too_many_arguments)]
    fn accel(
        &self,
        ws: &mut Workspace,
        tau: &[f64],
        tau_d: &DVector<f64>,
        x: &DVector<f64>,
        v: &DVector<f64>,
        out: &mut DVector<f64>,
        tau_link: &mut DVector<f64>,
    ) -> Result<()> {
        let n = self.link.nv();
        let (q, theta) = x.as_slice().split_at(n);
        let (qd, thetad) = v.as_slice().split_at(n);
        let (qdd_out, thetadd_out) = out.as_mut_slice().split_at_mut(n);
        for (i, t) in self.joints.iter().enumerate() {
            match t {
                Some(t) => {
                    let tau_j = t.torque(theta[i] - q[i], thetad[i] - qd[i]);
                    tau_link[i] = tau_j;
                    thetadd_out[i] = (tau[i] - tau_d[i] - tau_j) / t.rotor;
                }
                None => tau_link[i] = tau[i] - tau_d[i],
            }
        }
        let qdd = aba(&self.link, ws, q, qd, tau_link.as_slice())?;
        qdd_out.copy_from_slice(qdd.as_slice());
        for (i, t) in self.joints.iter().enumerate() {
            if t.is_none() {
                thetadd_out[i] = qdd_out[i];
            }
        }
        Ok(())
    }
}
