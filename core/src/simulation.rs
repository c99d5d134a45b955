//! The closed loop of `rmc sim`: a [`Controller`] against a [`Plant`] at the control rate.
//!
//! At tick `k` (`t_k = k T`): the plant is measured (`q`, `q̇`, quantized and noisy as configured), the
//! reference is sampled at `t_k`, the controller computes `τ_k` and commits, and the plant holds the torque
//! computed `d` ticks earlier (`--delay-cycles d`, as a CAN bus delays it; zero torque before the first)
//! over `[t_k, t_{k+1})`. For task-space laws the reference is the forward kinematics of the joint
//! reference at the tip frame: `x_d = p(q_d)`, `ẋ_d = J(q_d) q̇_d`, `ẍ_d = J(q_d) q̈_d + J̇(q_d, q̇_d) q̇_d`.

use crate::control::task::task_reference_from_joints;
use crate::control::{Controller, Input, Space, TaskReference};
use crate::error::{Error, Result};
use crate::forward_kinematics;
use crate::model::Model;
use crate::plant::Plant;
use crate::workspace::Workspace;
use nalgebra::{DVector, Vector3};

/// A joint reference sampled at time `t`: writes `q_d`, `q̇_d`, `q̈_d`.
pub trait ReferenceSource {
    /// Samples the reference at `t` (s since the start).
    fn sample(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]);
}

impl<F: Fn(f64, &mut [f64], &mut [f64], &mut [f64])> ReferenceSource for F {
    fn sample(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        self(t, q, qd, qdd)
    }
}

/// One tick of the closed loop, as recorded.
#[derive(Clone, Debug, PartialEq)]
pub struct Record {
    /// Time (s).
    pub t: f64,
    /// True plant position.
    pub q: Vec<f64>,
    /// Joint reference.
    pub q_ref: Vec<f64>,
    /// Commanded torque (after the controller's limits).
    pub tau: Vec<f64>,
    /// Tracking error norm as the controller reports it (rad or m).
    pub e_norm: f64,
    /// True tracking error: joint-space `‖q_d − q‖` or tip position error (m) for task-space laws.
    pub error: f64,
    /// Lyapunov value (NaN where undefined).
    pub lyapunov: f64,
    /// Joints saturated at this tick.
    pub saturated: usize,
}

/// The summary of a run (what `rmc sim --json` prints).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Summary {
    /// CLI name of the law.
    pub controller: String,
    /// RMS over ticks of the true tracking error (rad, or m in task space).
    pub rms_error: f64,
    /// Maximum of the true tracking error.
    pub max_error: f64,
    /// The error at the end of the run.
    pub final_error: f64,
    /// Largest commanded `|τ_i|` (N·m).
    pub max_torque: f64,
    /// Ticks at which any joint saturated.
    pub saturated_steps: usize,
    /// Simulated time (s).
    pub sim_time_s: f64,
    /// Wall-clock time of the loop (s).
    pub wall_time_s: f64,
}

/// Beyond this `|q|` (rad / m) or `|q̇|` (rad/s / m/s) a finite plant state counts as diverged.
pub const DIVERGED_STATE: f64 = 1e6;

/// A controller error as the loop reports it: a non-finite torque is the controller's only when the plant
/// state it was given is plausible (finite, `|q|, |q̇| ≤` [`DIVERGED_STATE`]); otherwise the plant diverged
/// (named by [`Plant::divergence`] at its fastest joint). Allocates (error path).
fn blame(plant: &Plant, period: f64, e: Error) -> Error {
    if !matches!(e, Error::Control { .. } | Error::NotFinite { .. }) {
        return e;
    }
    let s = plant.state();
    let size = |i: usize| s.q[i].abs().max(s.qd[i].abs());
    let worst = (0..s.q.len()).max_by(|&a, &b| size(a).total_cmp(&size(b)).then(b.cmp(&a)));
    match worst {
        Some(i) if !(size(i) <= DIVERGED_STATE) => {
            plant.divergence(i, period, &format!("its state grew so large that the controller's output failed ({e})"))
        }
        _ => e,
    }
}

/// A controller, a plant and a reference, stepped together.
pub struct ClosedLoop<'r> {
    /// The plant (true arm).
    pub plant: Plant,
    /// The controller.
    pub controller: Controller,
    reference: &'r dyn ReferenceSource,
    kin_model: Model,
    kin_ws: Workspace,
    tip: usize,
    delay: Vec<DVector<f64>>,
    tick: u64,
    qm: Vec<f64>,
    qdm: Vec<f64>,
    q_ref: Vec<f64>,
    qd_ref: Vec<f64>,
    qdd_ref: Vec<f64>,
    tau: Vec<f64>,
    task: TaskReference,
    started: bool,
    record: Record,
}

impl<'r> ClosedLoop<'r> {
    /// A loop with `delay_cycles` of torque delay. The controller's model turns the joint reference into a
    /// task reference and measures the tip error at its tip frame (`--model-error` scales inertial
    /// parameters only, so its kinematics are the plant's).
    pub fn new(
        plant: Plant,
        controller: Controller,
        reference: &'r dyn ReferenceSource,
        delay_cycles: usize,
    ) -> Result<Self> {
        let kin_model = controller.model().clone();
        let n = kin_model.nv();
        if plant.model().nv() != n {
            return Err(Error::SizeMismatch { what: "plant joints", expected: n, actual: plant.model().nv() });
        }
        let kin_ws = Workspace::new(&kin_model);
        let tip = kin_model.tip_frame();
        let z = || vec![0.0; n];
        let task =
            TaskReference { x: Vector3::zeros(), xd: Vector3::zeros(), xdd: Vector3::zeros(), orientation: None };
        Ok(Self {
            plant,
            controller,
            reference,
            kin_model,
            kin_ws,
            tip,
            delay: vec![DVector::zeros(n); delay_cycles + 1],
            tick: 0,
            qm: z(),
            qdm: z(),
            q_ref: z(),
            qd_ref: z(),
            qdd_ref: z(),
            tau: z(),
            task,
            started: false,
            record: Record {
                t: 0.0,
                q: z(),
                q_ref: z(),
                tau: z(),
                e_norm: 0.0,
                error: 0.0,
                lyapunov: f64::NAN,
                saturated: 0,
            },
        })
    }

    /// Simulated time of the next tick.
    pub fn time(&self) -> f64 {
        self.tick as f64 * self.controller.period()
    }

    fn task_reference(&mut self) -> Result<()> {
        task_reference_from_joints(
            &self.kin_model,
            &mut self.kin_ws,
            self.tip,
            &self.q_ref,
            &self.qd_ref,
            &self.qdd_ref,
            &mut self.task,
        )
    }

    /// Runs one control tick; returns what happened (overwritten by the next tick).
    pub fn tick(&mut self) -> Result<&Record> {
        let t = self.time();
        self.plant.measure_into(&mut self.qm, &mut self.qdm)?;
        self.reference.sample(t, &mut self.q_ref, &mut self.qd_ref, &mut self.qdd_ref);
        let task_space = self.controller.kind().space() == Space::Task;
        if task_space {
            self.task_reference()?;
        }
        let input = Input {
            q: &self.qm,
            qd: &self.qdm,
            q_ref: &self.q_ref,
            qd_ref: &self.qd_ref,
            qdd_ref: &self.qdd_ref,
            task: if task_space { Some(&self.task) } else { None },
        };
        if !self.started {
            self.controller.activate(&input)?;
            self.started = true;
        }
        let period = self.controller.period();
        let out = match self.controller.step(&input) {
            Ok(out) => out,
            Err(e) => return Err(blame(&self.plant, period, e)),
        };
        let (e_norm, lyapunov, saturated) = (out.e_norm, out.lyapunov, out.saturated_count);
        // delay line: slot 0 is applied now, the new command enters at the back
        self.delay.rotate_left(1);
        let last = self.delay.len() - 1;
        self.delay[last].copy_from(&out.tau);
        self.tau.copy_from_slice(self.delay[0].as_slice());
        let rec = &mut self.record;
        rec.tau.copy_from_slice(out.tau.as_slice());
        rec.q.copy_from_slice(&self.plant.state().q);
        rec.q_ref.copy_from_slice(&self.q_ref);
        rec.error = if task_space {
            forward_kinematics(&self.kin_model, &mut self.kin_ws, &rec.q)?;
            (self.kin_ws.o_m_f[self.tip].translation - self.task.x).norm()
        } else {
            rec.q.iter().zip(&self.q_ref).map(|(a, b)| (a - b) * (a - b)).sum::<f64>().sqrt()
        };
        (rec.t, rec.e_norm, rec.lyapunov, rec.saturated) = (t, e_norm, lyapunov, saturated);
        self.plant.step(&self.tau, self.controller.period())?;
        self.tick += 1;
        Ok(&self.record)
    }

    /// Runs `ticks` ticks, calling `each` with every record; returns the summary.
    pub fn run(&mut self, ticks: u64, mut each: impl FnMut(&Record)) -> Result<Summary> {
        let start = std::time::Instant::now();
        let (mut sum2, mut max_e, mut final_e, mut max_tau, mut sat) = (0.0, 0.0f64, 0.0, 0.0f64, 0usize);
        for _ in 0..ticks {
            let r = self.tick()?;
            sum2 += r.error * r.error;
            max_e = max_e.max(r.error);
            final_e = r.error;
            max_tau = r.tau.iter().fold(max_tau, |m, t| m.max(t.abs()));
            sat += (r.saturated > 0) as usize;
            each(r);
        }
        // the error after the last step, at the end time
        Ok(Summary {
            controller: self.controller.kind().name().to_string(),
            rms_error: (sum2 / ticks.max(1) as f64).sqrt(),
            max_error: max_e,
            final_error: final_e,
            max_torque: max_tau,
            saturated_steps: sat,
            sim_time_s: self.time(),
            wall_time_s: start.elapsed().as_secs_f64(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::PlantConfig;
    use crate::{robots, LoadOptions};

    #[test]
    fn a_controller_error_on_a_diverged_plant_is_the_plants() {
        let model = Model::from_urdf_str(robots::PLANAR2_URDF, &LoadOptions::default()).unwrap();
        let mut plant = Plant::new(&model, PlantConfig::default(), &[0.1, 0.2]).unwrap();
        let law = || Error::Control { law: "computed-torque", reason: "non-finite torque at joint 2".into() };
        // a plausible state: the controller's own error
        assert_eq!(blame(&plant, 1e-3, law()), law());
        // a finite but absurd state (the plant diverged): named at its fastest joint, with the cause
        let mut s = plant.state().clone();
        s.qd = vec![3.0, 1e200];
        plant.set_state(s).unwrap();
        let e = blame(&plant, 1e-3, law());
        let text = e.to_string();
        assert!(matches!(e, Error::PlantDiverged { ref joint, .. } if joint == model.joints()[1].name()), "{text}");
        assert!(text.contains("controller's output failed") && text.contains("non-finite torque at joint 2"), "{text}");
        // other errors pass through
        let other = Error::Lifecycle { call: "output", state: "inactive" };
        assert_eq!(blame(&plant, 1e-3, other.clone()), other);
    }
}
