//! The simulated arm behind the drives: the core's [`Plant`] (rigid-body dynamics with gravity
//! and coupling, armature, friction, torque saturation at the URDF effort limits) plus what the
//! drives add: a first-order torque lag and a holding brake per joint.
//!
//! One control period `Δt` is cut into `m` sub-steps of `h = Δt / m`; in each sub-step the
//! torque of joint `i` is evaluated from the state at the start of the sub-step and held
//! (sample-and-hold) for one plant step:
//!
//! ```text
//! τ_cmd,i  = commanded motor torque (CiA 402: latched target torque; MIT: kp·(q_ref − q) + kd·(q̇_ref − q̇) + τ_ff, clamped)
//! τ_m,i   += (1 − e^(−h/T)) · (τ_cmd,i − τ_m,i)                    first-order lag, time constant T
//! τ_i      = τ_m,i + τ_b,i                                          τ_b: brake torque (0 when released)
//! ```
//!
//! **Brake model** (a friction brake). Let `S` be the set of braked joints whose brakes stick,
//! each with an anchor `a_i`. Their brake torques make the error `e = q_S − a_S` a critically
//! damped second-order system in every mode, whatever the other joints do:
//!
//! ```text
//! τ_b,S = −Λ_S (ω² e + 2ω ė),     Λ_S = ((M⁻¹)_SS)⁻¹        (M with armature, at the current q)
//! ⇒  ë = −ω² e − 2ω ė + (M⁻¹ (τ_other − C q̇ − g − τ_f))_S
//! ```
//!
//! `Λ_S` is the apparent inertia of the sticking joints with every other joint free, so the
//! held joints neither ring nor creep through the arm's coupling; under a static load they sit
//! within `(M⁻¹ load)_S / ω²` of their anchors (ω = 0.2 / h: 800 rad/s at 1 kHz with 4
//! sub-steps — about 1.6 µrad per rad/s² of load acceleration). A joint whose brake torque would
//! exceed its holding torque `τ_h` slips: it leaves `S` and gets the Coulomb torque `τ_h`
//! against its motion; it sticks again, anchored where it is, once `|q̇_i| ≤ τ_h h / M_ii`
//! (one sub-step of braking would stop it even with the other joints held). A brake that engages on a
//! joint at rest anchors at its position, on a moving joint it slips first. The brake torque
//! counts toward the plant's effort saturation like any other torque. `M⁻¹` is evaluated once
//! per period.
//!
//! **Plant steps.** Each sub-step is one [`Plant::step`] of `h`, which integrates joint damping and
//! Coulomb friction implicitly (stable for any URDF friction) and is itself cut into as many plant
//! substeps as the plant's stiffness check asks for at `h` (`Substeps::Auto`: elastic transmissions,
//! gravity stiffness; usually 1). The check runs when `h` first appears or changes (that period
//! allocates); [`Arm::plant_note`] says what it chose and why.

use nalgebra::DMatrix;
use rmc_core::plant::{Integrator, Plant, PlantConfig, Substeps};
use rmc_core::{crba, Model, Workspace};

use crate::error::Error;

/// `ω·h` of the brake's spring-damper (see the module documentation).
pub const BRAKE_OMEGA_STEP: f64 = 0.2;

/// What drives joint `i` during a period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Actuation {
    /// A constant motor torque, N·m (joint side).
    Torque(f64),
    /// An impedance law evaluated every sub-step (MIT mode), joint side:
    /// `τ = clamp(kp (q_ref − q) + kd (q̇_ref − q̇) + τ_ff, ±limit)`.
    Impedance {
        /// Position set-point, rad.
        q_ref: f64,
        /// Velocity set-point, rad/s.
        qd_ref: f64,
        /// Stiffness, N·m/rad.
        kp: f64,
        /// Damping, N·m·s/rad.
        kd: f64,
        /// Feed-forward torque, N·m.
        tau_ff: f64,
        /// Torque limit, N·m (> 0).
        limit: f64,
    },
}

impl Actuation {
    /// The commanded torque at joint position `q` (rad) and velocity `qd` (rad/s), N·m.
    #[must_use]
    pub fn torque(&self, q: f64, qd: f64) -> f64 {
        match *self {
            Self::Torque(t) => t,
            Self::Impedance { q_ref, qd_ref, kp, kd, tau_ff, limit } => {
                (kp * (q_ref - q) + kd * (qd_ref - qd) + tau_ff).clamp(-limit, limit)
            }
        }
    }
}

/// State of one joint's holding brake.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Brake {
    /// Whether the brake is applied.
    pub engaged: bool,
    /// Anchor, rad.
    pub anchor: f64,
    /// Holding torque τ_h, N·m.
    pub hold_nm: f64,
    /// Velocity below which a slipping brake sticks (this period), rad/s.
    pub v_stick: f64,
    /// Whether the brake is slipping.
    pub slipping: bool,
    /// The brake torque of the last sub-step, N·m.
    pub torque: f64,
}

/// The arm: plant, torque lags, brakes.
#[derive(Debug, Clone)]
pub struct Arm {
    plant: Plant,
    ws: Workspace,
    armature: Vec<f64>,
    lag_s: f64,
    substeps: u32,
    tau_m: Vec<f64>,
    tau: Vec<f64>,
    q: Vec<f64>,
    qd: Vec<f64>,
    brakes: Vec<Brake>,
    /// M⁻¹ of the current period.
    minv: DMatrix<f64>,
    /// The sticking set Λ_S was computed for, and Λ_S.
    stick_set: Vec<usize>,
    lambda: DMatrix<f64>,
    u: Vec<f64>,
    /// The sub-step `h` (s) the plant's substeps were chosen for (0: not yet).
    plant_h: f64,
    /// Why the plant takes more than one step per sub-step (from its stiffness check).
    plant_note: Option<String>,
}

impl Arm {
    /// An arm of `model` at rest at `q0` (rad), brakes engaged, with torque lag `lag_s` (s),
    /// `substeps` sub-steps per period and brake holding torques `hold_nm` (N·m, model order).
    pub fn new(
        model: &Model,
        integrator: Integrator,
        q0: &[f64],
        lag_s: f64,
        substeps: u32,
        hold_nm: &[f64],
    ) -> Result<Self, Error> {
        let n = model.nv();
        if q0.len() != n {
            return Err(Error::InitialPositions { expected: n, actual: q0.len() });
        }
        if hold_nm.len() != n {
            return Err(Error::InitialPositions { expected: n, actual: hold_nm.len() });
        }
        let cfg =
            PlantConfig { integrator, substeps: 1, saturate: true, counts_per_rad: None, ..PlantConfig::default() };
        let plant = Plant::new(model, cfg, q0)?;
        let ws = Workspace::new(plant.model());
        let armature = plant.model().joints().iter().map(|j| j.drive().armature).collect();
        Ok(Self {
            plant,
            ws,
            armature,
            lag_s,
            substeps: substeps.max(1),
            tau_m: vec![0.0; n],
            tau: vec![0.0; n],
            q: q0.to_vec(),
            qd: vec![0.0; n],
            brakes: hold_nm
                .iter()
                .zip(q0)
                .map(|(&h, &q)| Brake {
                    engaged: true,
                    anchor: q,
                    hold_nm: h,
                    v_stick: 0.0,
                    slipping: false,
                    torque: 0.0,
                })
                .collect(),
            minv: DMatrix::identity(n, n),
            stick_set: Vec::new(),
            lambda: DMatrix::zeros(0, 0),
            u: Vec::with_capacity(n),
            plant_h: 0.0,
            plant_note: None,
        })
    }

    /// What the plant's stiffness check chose for the last sub-step length, when it matters (more than
    /// one plant step per sub-step, or stiff damping integrated implicitly); `None` before the first
    /// [`Arm::advance`].
    #[must_use]
    pub fn plant_note(&self) -> Option<&str> {
        self.plant_note.as_deref()
    }

    /// Number of joints.
    #[must_use]
    pub fn nv(&self) -> usize {
        self.q.len()
    }

    /// Joint positions, rad.
    #[must_use]
    pub fn q(&self) -> &[f64] {
        &self.q
    }

    /// Joint velocities, rad/s.
    #[must_use]
    pub fn qd(&self) -> &[f64] {
        &self.qd
    }

    /// Motor torques after the lag (without brake torques), N·m.
    #[must_use]
    pub fn tau_motor(&self) -> &[f64] {
        &self.tau_m
    }

    /// The brakes.
    #[must_use]
    pub fn brakes(&self) -> &[Brake] {
        &self.brakes
    }

    /// The plant.
    #[must_use]
    pub fn plant(&self) -> &Plant {
        &self.plant
    }

    /// Sub-steps per period.
    #[must_use]
    pub fn substeps(&self) -> u32 {
        self.substeps
    }

    /// Advances one control period `dt` (s) with actuations `act` and brake states `engaged`
    /// (both in model order; a brake that engages anchors at the current position).
    pub fn advance(&mut self, dt: f64, act: &[Actuation], engaged: &[bool]) -> Result<(), Error> {
        let n = self.nv();
        if act.len() != n || engaged.len() != n {
            return Err(Error::InitialPositions { expected: n, actual: act.len().min(engaged.len()) });
        }
        let h = dt / f64::from(self.substeps);
        if h != self.plant_h {
            self.plant_note = self.plant.apply_substeps(Substeps::Auto, h)?.note;
            self.plant_h = h;
        }
        let omega = BRAKE_OMEGA_STEP / h;
        let braking = engaged.iter().any(|&e| e);
        if braking {
            self.inverse_inertia(h)?;
        }
        for (i, b) in self.brakes.iter_mut().enumerate() {
            if engaged[i] && !b.engaged {
                b.anchor = self.q[i];
                b.slipping = self.qd[i].abs() > b.v_stick;
            }
            b.engaged = engaged[i];
            if !b.engaged {
                b.torque = 0.0;
            }
        }
        let alpha = if self.lag_s > 0.0 { 1.0 - (-h / self.lag_s).exp() } else { 1.0 };
        for _ in 0..self.substeps {
            if braking {
                self.brake_torques(omega);
            }
            for (i, a) in act.iter().enumerate() {
                let cmd = a.torque(self.q[i], self.qd[i]);
                self.tau_m[i] += alpha * (cmd - self.tau_m[i]);
                self.tau[i] = self.tau_m[i] + self.brakes[i].torque;
            }
            self.plant.step(&self.tau, h)?;
            let s = self.plant.state();
            self.q.copy_from_slice(&s.q);
            self.qd.copy_from_slice(&s.qd);
        }
        Ok(())
    }

    /// `M⁻¹` (with armature) at the current q, and each brake's sticking velocity for step `h`.
    fn inverse_inertia(&mut self, h: f64) -> Result<(), Error> {
        let n = self.nv();
        let mut m: DMatrix<f64> = crba(self.plant.model(), &mut self.ws, &self.q)?.clone();
        for i in 0..n {
            m[(i, i)] += self.armature[i];
        }
        let diag: Vec<f64> = (0..n).map(|i| m[(i, i)]).collect();
        self.minv = m.try_inverse().unwrap_or_else(|| {
            DMatrix::from_fn(n, n, |i, j| if i == j && diag[i] > 0.0 { 1.0 / diag[i] } else { 0.0 })
        });
        self.stick_set.clear(); // Λ_S is recomputed with the new M⁻¹
        self.lambda = DMatrix::zeros(0, 0);
        for (i, b) in self.brakes.iter_mut().enumerate() {
            b.v_stick = if diag[i].is_finite() && diag[i] > 0.0 { b.hold_nm * h / diag[i] } else { 0.0 };
        }
        Ok(())
    }

    /// The brake torques of one sub-step (sets `Brake::torque`).
    fn brake_torques(&mut self, omega: f64) {
        let n = self.nv();
        for (i, b) in self.brakes.iter_mut().enumerate() {
            if b.engaged && b.slipping && self.qd[i].abs() <= b.v_stick {
                b.slipping = false;
                b.anchor = self.q[i];
            }
        }
        let mut set: Vec<usize> = (0..n).filter(|&i| self.brakes[i].engaged && !self.brakes[i].slipping).collect();
        // The sticking joints' torques; a joint beyond its holding torque slips and leaves S.
        loop {
            if set.is_empty() {
                break;
            }
            if set != self.stick_set {
                let k = set.len();
                let sub = DMatrix::from_fn(k, k, |a, b| self.minv[(set[a], set[b])]);
                self.lambda = sub.try_inverse().unwrap_or_else(|| DMatrix::zeros(k, k));
                self.stick_set.clone_from(&set);
            }
            self.u.clear();
            for &j in &set {
                let e = self.q[j] - self.brakes[j].anchor;
                self.u.push(omega * omega * e + 2.0 * omega * self.qd[j]);
            }
            let mut worst: Option<(usize, f64)> = None;
            for (a, &j) in set.iter().enumerate() {
                let t: f64 = -(0..set.len()).map(|b| self.lambda[(a, b)] * self.u[b]).sum::<f64>();
                self.brakes[j].torque = t;
                let over = t.abs() / self.brakes[j].hold_nm.max(f64::MIN_POSITIVE);
                if over > 1.0 && worst.is_none_or(|(_, w)| over > w) {
                    worst = Some((a, over));
                }
            }
            match worst {
                None => break,
                Some((a, _)) => {
                    let j = set.remove(a);
                    let b = &mut self.brakes[j];
                    b.slipping = true;
                    b.torque = b.hold_nm.copysign(b.torque);
                }
            }
        }
        for (i, b) in self.brakes.iter_mut().enumerate() {
            if b.engaged && b.slipping && self.qd[i].abs() > b.v_stick {
                b.torque = -b.hold_nm.copysign(self.qd[i]);
            }
        }
    }
}
