//! Feedforward computed torque (computed torque feedforward control; Siciliano et al., *Robotics*,
//! §8.4; Craig, *Introduction to Robotics*, §10.8):
//!
//! `τ = M̂(q_d) q̈_d + Ĉ(q_d, q̇_d) q̇_d + ĝ(q_d) + K_P q̃ + K_D q̃̇`, `q̃ = q_d − q`,
//!
//! the model term along the desired trajectory (one RNEA call on `q_d`, `τ_ff = rneâ(q_d, q̇_d, q̈_d) +
//! diag(armature) q̈_d`) plus a PD. The model term does not depend on the measured state, so it can be
//! computed before the motion: when the controller is configured with a [`KnownTrajectory`]
//! (`ControllerConfig::trajectory`, sampled at every tick `t = kT` from activation), `τ_ff` is tabulated
//! at configure time and the table is part of the law's state (saved and restored with it).
//!
//! At tick `k` the entry `min(k, last)` (the last one held after the end) is used when the input's
//! reference equals the table's within `table_tolerance` (in `q`, `q̇` and `q̈`); otherwise `τ_ff` is
//! computed online from the input, so the table is a cache that never changes what the law means. Both
//! paths run the same arithmetic, so along the table's own trajectory the two are bit for bit equal.
//!
//! With the exact model and `q = q_d` at the start, the error dynamics are `M(q) q̃̈ + K_D q̃̇ + K_P q̃ =
//! O(q̃)` (the model term's difference between `q_d` and `q`): a PD around the trajectory, locally
//! stable for `K_P`, `K_D` large against the variation of the dynamics along it.
//!
//! Defaults (PD-type, [`defaults`](super::defaults)): `K_P = M̄ ω²`, `K_D = 2ζω M̄`; with `[common]
//! gain_scheduling` (the default) both multiplied by `s_i(q)` ([`scheduling`](super::scheduling)), `ω`
//! checked on that scheduled loop. The model term is evaluated at `q_d`, so near an unstable equilibrium
//! `K_P` must exceed the gravity gradient `‖∂g/∂q‖` (Kelly, "PD control with desired gravity
//! compensation of robotic manipulators", IJRR 16(5), 1997): with the unscheduled defaults the Kinova
//! Jaco's joint 4 (`ω = 1.5 rad/s`, `K_P = 0.04 N·m/rad` against `∂g_4/∂q_4 ≈ −0.6 N·m/rad` along the
//! move) diverged on the default move (1.36 rad); scheduled, `K_P,4` is 2.8 N·m/rad (at `s = 1`).

use super::params::{Constraint, ParamSet, ParamSpec};
use super::pd_gravity::{pd_gains, PD_PARAMS};
use super::{ControlLaw, Ctx, Input, KnownTrajectory, Output, Setup, Space};
use crate::error::{Error, Result};
use crate::model::Model;
use crate::rnea;
use crate::workspace::Workspace;
use nalgebra::DVector;
use serde::{Deserialize, Serialize};

/// Feedforward computed torque.
#[derive(Clone, Debug)]
pub struct FeedforwardComputedTorque {
    /// `K_P` (N·m/rad).
    pub kp: DVector<f64>,
    /// `K_D` (N·m·s/rad).
    pub kd: DVector<f64>,
    /// Largest difference between the input's reference and the table's for the table to be used.
    pub table_tolerance: f64,
    table: Option<FeedforwardTable>,
    used_table: bool,
}

/// `τ_ff` tabulated per tick along a known trajectory, with the reference it was computed for (row-major:
/// entry `k` of joint `i` at `k·n + i`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FeedforwardTable {
    /// Joints.
    pub n: usize,
    /// `q_d` per tick.
    pub q: Vec<f64>,
    /// `q̇_d` per tick.
    pub qd: Vec<f64>,
    /// `q̈_d` per tick.
    pub qdd: Vec<f64>,
    /// `τ_ff` per tick (N·m).
    pub tau: Vec<f64>,
}

impl FeedforwardTable {
    /// Tabulates `τ_ff = rneâ(q_d, q̇_d, q̈_d) + diag(armature) q̈_d` along `trajectory`. May allocate.
    pub fn new(model: &Model, trajectory: &KnownTrajectory) -> Result<Self> {
        let n = model.nv();
        let len = trajectory.q.len();
        if len == 0 {
            return Err(Error::SizeMismatch { what: "known trajectory ticks", expected: 1, actual: 0 });
        }
        for (what, rows) in
            [("known trajectory qd ticks", trajectory.qd.len()), ("known trajectory qdd ticks", trajectory.qdd.len())]
        {
            if rows != len {
                return Err(Error::SizeMismatch { what, expected: len, actual: rows });
            }
        }
        let mut ws = Workspace::new(model);
        let mut t = Self {
            n,
            q: Vec::with_capacity(len * n),
            qd: Vec::with_capacity(len * n),
            qdd: Vec::with_capacity(len * n),
            tau: vec![0.0; len * n],
        };
        for k in 0..len {
            for (what, row) in [
                ("trajectory q", &trajectory.q[k]),
                ("trajectory qd", &trajectory.qd[k]),
                ("trajectory qdd", &trajectory.qdd[k]),
            ] {
                crate::error::check_len(what, row, n)?;
                crate::error::check_finite(what, row)?;
            }
            t.q.extend_from_slice(&trajectory.q[k]);
            t.qd.extend_from_slice(&trajectory.qd[k]);
            t.qdd.extend_from_slice(&trajectory.qdd[k]);
            let row = &mut t.tau[k * n..(k + 1) * n];
            model_term(model, &mut ws, &trajectory.q[k], &trajectory.qd[k], &trajectory.qdd[k], row)?;
        }
        Ok(t)
    }

    /// Ticks tabulated.
    pub fn len(&self) -> usize {
        self.q.len() / self.n.max(1)
    }

    /// Whether the table is empty.
    pub fn is_empty(&self) -> bool {
        self.q.is_empty()
    }

    /// The entry for tick `tick` (the last one after the end) if `input`'s reference is the table's
    /// within `tolerance`.
    ///
    /// Real-time: allocation-free.
    fn lookup(&self, tick: u64, input: &Input, tolerance: f64) -> Option<&[f64]> {
        let len = self.len();
        if len == 0 || input.q_ref.len() != self.n {
            return None;
        }
        let k = (tick.min(len as u64 - 1)) as usize;
        let r = k * self.n..(k + 1) * self.n;
        let close = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tolerance);
        (close(&self.q[r.clone()], input.q_ref)
            && close(&self.qd[r.clone()], input.qd_ref)
            && close(&self.qdd[r.clone()], input.qdd_ref))
        .then(|| &self.tau[r])
    }
}

/// `rneâ(q, q̇, q̈) + diag(armature) q̈` into `out`.
///
/// Real-time: allocation-free.
fn model_term(model: &Model, ws: &mut Workspace, q: &[f64], qd: &[f64], qdd: &[f64], out: &mut [f64]) -> Result<()> {
    let tau = rnea(model, ws, q, qd, qdd)?;
    for (i, o) in out.iter_mut().enumerate() {
        *o = tau[i] + model.joints()[i].drive().armature * qdd[i];
    }
    Ok(())
}

/// The table of the feedforward, if the trajectory was known.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FeedforwardComputedTorqueState {
    /// `τ_ff` along the known trajectory (`None`: always online).
    pub table: Option<FeedforwardTable>,
}

impl FeedforwardComputedTorque {
    /// Whether the last output took `τ_ff` from the table (false: computed online).
    pub fn used_table(&self) -> bool {
        self.used_table
    }
}

impl ControlLaw for FeedforwardComputedTorque {
    type State = FeedforwardComputedTorqueState;
    const NAME: &'static str = "feedforward-computed-torque";
    const TABLE: &'static str = "feedforward_computed_torque";
    const PARAMS: &'static [ParamSpec] = &[
        PD_PARAMS[0],
        PD_PARAMS[1],
        PD_PARAMS[2],
        PD_PARAMS[3],
        ParamSpec::scalar("table_tolerance", "1", Constraint::NonNegative, "largest difference (rad, rad/s, rad/s2) between the reference and the known trajectory's for the table to be used (default 1e-9)"),
    ];
    const SPACE: Space = Space::Joint;
    const SUMMARY: &'static str =
        "τ = M̂(q_d)q̈_d + Ĉ(q_d, q̇_d)q̇_d + ĝ(q_d) + K_P q̃ + K_D q̃̇, tabulated along a known trajectory";

    fn configure(setup: &Setup, params: &mut ParamSet) -> Result<Self> {
        let (kp, kd, _) = pd_gains(setup, params)?;
        let table_tolerance = params.scalar("table_tolerance", 1e-9)?;
        let table = setup.trajectory.map(|t| FeedforwardTable::new(setup.model, t)).transpose()?;
        Ok(Self { kp, kd, table_tolerance, table, used_table: false })
    }

    fn activate(&mut self, _ctx: &mut Ctx, _input: &Input, _qd: &DVector<f64>) -> Result<Self::State> {
        Ok(FeedforwardComputedTorqueState { table: self.table.clone() })
    }

    /// Real-time: allocation-free.
    fn output(&mut self, ctx: &mut Ctx, state: &Self::State, input: &Input, out: &mut Output) -> Result<()> {
        let n = self.kp.len();
        let row = state.table.as_ref().and_then(|t| t.lookup(ctx.tick, input, self.table_tolerance));
        self.used_table = row.is_some();
        match row {
            Some(row) => out.tau_law.copy_from_slice(row),
            None => {
                model_term(ctx.model, ctx.ws, input.q_ref, input.qd_ref, input.qdd_ref, out.tau_law.as_mut_slice())?
            }
        }
        let mut e2 = 0.0;
        for i in 0..n {
            let e = input.q_ref[i] - input.q[i];
            // [common] gain_scheduling: K_P, K_D scaled by s_i(q)
            let s = ctx.schedule.map_or(1.0, |s| s[i]);
            out.tau_law[i] += s * (self.kp[i] * e + self.kd[i] * (input.qd_ref[i] - out.qd[i]));
            e2 += e * e;
        }
        out.e_norm = e2.sqrt();
        Ok(())
    }

    fn commit(&mut self, _ctx: &mut Ctx, _state: &mut Self::State, _input: &Input, _out: &Output) -> Result<()> {
        Ok(())
    }
}
