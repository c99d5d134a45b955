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
//! **Brake model**: a stiff spring-damper to an anchor (stick), saturated at the holding
//! torque `τ_h` (slip), as a friction brake behaves:
//!
//! ```text
//! τ_s = −k_i · (q_i − a_i) − d_i · q̇_i
//! |τ_s| ≤ τ_h:  τ_b = τ_s                                  (sticking: the joint is held near a_i)
//! |τ_s| > τ_h:  τ_b = τ_h · sign(τ_s),  a_i ← q_i + (τ_b + d_i q̇_i) / k_i   (slipping: the anchor follows)
//! ```
//!
//! The anchor is set to the joint position when the brake engages. Stiffness and damping are
//! critically damped for the joint's apparent inertia `I_i = 1 / (M⁻¹)_ii` (M with armature,
//! at the current q, all other joints free): `k_i = I_i ω²`, `d_i = 2 I_i ω` with
//! `ω = 0.2 / h`. Under a static load τ the held joint deflects by `τ / k_i` (at 1 kHz with 4
//! sub-steps, ω = 3200 rad/s: about 5·10⁻⁶ rad per N·m for 1 kg·m²). The brake torque counts
//! toward the plant's effort saturation like any other torque.

use nalgebra::DMatrix;
use rmc_core::plant::{Integrator, Plant, PlantConfig};
use rmc_core::{crba, Model, Workspace};

use super::error::SimError;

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
            Self::Impedance {
                q_ref,
                qd_ref,
                kp,
                kd,
                tau_ff,
                limit,
            } => (kp * (q_ref - q) + kd * (qd_ref - qd) + tau_ff).clamp(-limit, limit),
        }
    }
}

/// State of one joint's holding brake.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Brake {
    /// Whether the brake is applied.
    pub engaged: bool,
    /// Anchor of the stick spring, rad.
    pub anchor: f64,
    /// Holding torque τ_h, N·m.
    pub hold_nm: f64,
    /// Stick stiffness of the current period, N·m/rad.
    pub k: f64,
    /// Stick damping of the current period, N·m·s/rad.
    pub d: f64,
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
    ) -> Result<Self, SimError> {
        let n = model.nv();
        if q0.len() != n {
            return Err(SimError::InitialPositions {
                expected: n,
                actual: q0.len(),
            });
        }
        if hold_nm.len() != n {
            return Err(SimError::InitialPositions {
                expected: n,
                actual: hold_nm.len(),
            });
        }
        let cfg = PlantConfig {
            integrator,
            substeps: 1,
            saturate: true,
            counts_per_rad: None,
            ..PlantConfig::default()
        };
        let plant = Plant::new(model, cfg, q0)?;
        let ws = Workspace::new(plant.model());
        let armature = plant.model().joints.iter().map(|j| j.drive.armature).collect();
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
                    k: 0.0,
                    d: 0.0,
                })
                .collect(),
        })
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
    pub fn advance(
        &mut self,
        dt: f64,
        act: &[Actuation],
        engaged: &[bool],
    ) -> Result<(), SimError> {
        let n = self.nv();
        if act.len() != n || engaged.len() != n {
            return Err(SimError::InitialPositions {
                expected: n,
                actual: act.len().min(engaged.len()),
            });
        }
        let h = dt / f64::from(self.substeps);
        for (i, b) in self.brakes.iter_mut().enumerate() {
            if engaged[i] && !b.engaged {
                b.anchor = self.q[i];
            }
            b.engaged = engaged[i];
        }
        if engaged.iter().any(|&e| e) {
            self.brake_gains(h)?;
        }
        let alpha = if self.lag_s > 0.0 {
            1.0 - (-h / self.lag_s).exp()
        } else {
            1.0
        };
        for _ in 0..self.substeps {
            for (i, a) in act.iter().enumerate() {
                let (q, qd) = (self.q[i], self.qd[i]);
                let cmd = a.torque(q, qd);
                self.tau_m[i] += alpha * (cmd - self.tau_m[i]);
                let b = &mut self.brakes[i];
                let tb = if b.engaged {
                    let stick = -b.k * (q - b.anchor) - b.d * qd;
                    if stick.abs() <= b.hold_nm {
                        stick
                    } else {
                        let tb = b.hold_nm.copysign(stick);
                        b.anchor = q + (tb + b.d * qd) / b.k;
                        tb
                    }
                } else {
                    0.0
                };
                self.tau[i] = self.tau_m[i] + tb;
            }
            self.plant.step(&self.tau, h)?;
            let s = self.plant.state();
            self.q.copy_from_slice(&s.q);
            self.qd.copy_from_slice(&s.qd);
        }
        Ok(())
    }

    /// Brake stiffness and damping for step `h` from the apparent inertias at the current q.
    fn brake_gains(&mut self, h: f64) -> Result<(), SimError> {
        let n = self.nv();
        let mut m: DMatrix<f64> = crba(self.plant.model(), &mut self.ws, &self.q)?.clone();
        for i in 0..n {
            m[(i, i)] += self.armature[i];
        }
        let diag: Vec<f64> = (0..n).map(|i| m[(i, i)]).collect();
        let inv = m.try_inverse();
        let omega = BRAKE_OMEGA_STEP / h;
        for i in 0..n {
            let apparent = match &inv {
                Some(inv) if inv[(i, i)] > 0.0 => 1.0 / inv[(i, i)],
                _ => diag[i],
            };
            let apparent = if apparent.is_finite() && apparent > 0.0 {
                apparent
            } else {
                1e-6
            };
            self.brakes[i].k = apparent * omega * omega;
            self.brakes[i].d = 2.0 * apparent * omega;
        }
        Ok(())
    }
}
