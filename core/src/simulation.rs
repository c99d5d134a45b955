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

/// The final error above which a run has not converged (rad, or m in task space): the requirement of
/// the default runs.
pub const CONVERGENCE_TOLERANCE: f64 = 1e-2;

/// The summary of a run (what `rmc sim --json` prints).
///
/// JSON: the scalar fields as named; `saturated_steps_per_joint` and `final_error_per_coordinate` are
/// objects keyed by joint name (task-space laws: `final_error_per_coordinate` by `x`, `y`, `z`), in
/// joint (coordinate) order; `warning` is the [`Diagnosis`] as text, or `null` when the run converged.
#[derive(Clone, Debug, PartialEq)]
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
    /// Per joint (chain order): ticks at which the torque limit clipped that joint.
    pub saturated_steps_per_joint: Vec<usize>,
    /// Joint names (chain order).
    pub joints: Vec<String>,
    /// Per coordinate: `|q_d,i − q_i|` at the end (rad or m), or for task-space laws the tip position
    /// error per axis `|x_d − x|` (m).
    pub final_error_per_coordinate: Vec<f64>,
    /// Names of the coordinates of `final_error_per_coordinate`: the joint names, or `x`, `y`, `z`.
    pub coordinates: Vec<String>,
    /// Why the run did not converge (`final_error > ` [`CONVERGENCE_TOLERANCE`]); `None` when it did.
    pub diagnosis: Option<Diagnosis>,
    /// Simulated time (s).
    pub sim_time_s: f64,
    /// Wall-clock time of the loop (s).
    pub wall_time_s: f64,
}

impl serde::Serialize for Summary {
    fn serialize<S: serde::Serializer>(&self, ser: S) -> std::result::Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        struct Named<'a, T>(&'a [String], &'a [T]);
        impl<T: serde::Serialize> serde::Serialize for Named<'_, T> {
            fn serialize<S: serde::Serializer>(&self, ser: S) -> std::result::Result<S::Ok, S::Error> {
                ser.collect_map(self.0.iter().zip(self.1))
            }
        }
        let mut st = ser.serialize_struct("Summary", 11)?;
        st.serialize_field("controller", &self.controller)?;
        st.serialize_field("rms_error", &self.rms_error)?;
        st.serialize_field("max_error", &self.max_error)?;
        st.serialize_field("final_error", &self.final_error)?;
        st.serialize_field("max_torque", &self.max_torque)?;
        st.serialize_field("saturated_steps", &self.saturated_steps)?;
        st.serialize_field("saturated_steps_per_joint", &Named(&self.joints, &self.saturated_steps_per_joint))?;
        st.serialize_field("final_error_per_coordinate", &Named(&self.coordinates, &self.final_error_per_coordinate))?;
        st.serialize_field("warning", &self.diagnosis.as_ref().map(|d| d.to_string()))?;
        st.serialize_field("sim_time_s", &self.sim_time_s)?;
        st.serialize_field("wall_time_s", &self.wall_time_s)?;
        st.end()
    }
}

/// The likely cause of a run that did not converge, checked in this order.
#[derive(Clone, Debug, PartialEq)]
pub enum Cause {
    /// A joint was held at its torque limit (the worst coordinate's joint if it saturated, else the
    /// joint that saturated most often).
    Saturated {
        /// Joint name.
        joint: String,
        /// Ticks at its limit.
        steps: usize,
        /// Ticks of the run.
        total: usize,
        /// The torque limit `τ_max` (N·m or N).
        limit: f64,
        /// `"N.m"` (revolute) or `"N"` (prismatic).
        torque_unit: &'static str,
    },
    /// The reference entered the soft-stop band of a position limit or asked for more than a velocity
    /// limit, or the common layer's soft stop or velocity/acceleration limiter acted on the joint: there
    /// its limits override the law.
    ReferenceAtLimit {
        /// Joint name.
        joint: String,
        /// Which limit, with its value (`"position limit 2.5 rad"`, `"velocity limit 0.6 rad/s"`).
        limit: String,
        /// Ticks at which the reference was there.
        steps: usize,
        /// Ticks of the run.
        total: usize,
    },
    /// Task space: the tip Jacobian at the final configuration is (nearly) singular.
    Singular {
        /// Smallest singular value of the 3 × n position Jacobian (m/rad).
        sigma_min: f64,
        /// Its largest singular value (m/rad).
        sigma_max: f64,
    },
    /// None of the above: the law itself (gains, model error, adaptation).
    Unknown,
}

/// A run that ended with `final_error > ` [`CONVERGENCE_TOLERANCE`], its worst coordinate and the likely
/// cause. `Display` gives the CLI's warning text (without the `warning: ` prefix).
#[derive(Clone, Debug, PartialEq)]
pub struct Diagnosis {
    /// Final error norm (rad or m).
    pub final_error: f64,
    /// `"rad"` (joint space) or `"m"` (task space, tip position).
    pub unit: &'static str,
    /// `"joint"` or `"coordinate"`.
    pub coordinate_kind: &'static str,
    /// Name of the worst coordinate (joint name, or `x`, `y`, `z`).
    pub worst: String,
    /// Its final error (rad or m).
    pub worst_error: f64,
    /// The likely cause.
    pub cause: Cause,
}

impl std::fmt::Display for Diagnosis {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let u = self.unit;
        write!(
            f,
            "final error {:.2e} {u} exceeds {CONVERGENCE_TOLERANCE:.0e} {u}: worst {} {} ({:.2e} {u}); ",
            self.final_error, self.coordinate_kind, self.worst, self.worst_error
        )?;
        match &self.cause {
            Cause::Saturated { joint, steps, total, limit, torque_unit } => write!(
                f,
                "likely cause: joint {joint} saturated at its effort limit {limit} {torque_unit} in {steps} of {total} steps"
            ),
            Cause::ReferenceAtLimit { joint, limit, steps, total } => write!(
                f,
                "likely cause: the trajectory reaches the {limit} of joint {joint} in {steps} of {total} steps (the limits of [common] override the law there)"
            ),
            Cause::Singular { sigma_min, sigma_max } => write!(
                f,
                "likely cause: a singular pose (smallest singular value of the tip's position Jacobian {sigma_min:.2e} m/rad, largest {sigma_max:.2e})"
            ),
            Cause::Unknown => write!(
                f,
                "no joint saturated, the trajectory stays within the limits{}: the law's gains or model error",
                if self.unit == "m" { " and J is not singular" } else { "" }
            ),
        }
    }
}

/// Per-joint counters of a run (what [`Diagnosis`] reads).
#[derive(Clone, Debug, Default)]
struct RunCounters {
    saturated: Vec<usize>,
    /// Ticks with the reference inside a soft-stop band, or the soft stop acting on the arm there.
    ref_position: Vec<usize>,
    /// Ticks with the reference velocity above the velocity limit, or the velocity/acceleration limiter
    /// acting.
    ref_velocity: Vec<usize>,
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

    /// Runs `ticks` ticks, calling `each` with every record; returns the summary, with the per-joint
    /// saturation counts, the final error per coordinate and, when the final error exceeds
    /// [`CONVERGENCE_TOLERANCE`], a [`Diagnosis`].
    pub fn run(&mut self, ticks: u64, mut each: impl FnMut(&Record)) -> Result<Summary> {
        let start = std::time::Instant::now();
        let n = self.q_ref.len();
        let (mut sum2, mut max_e, mut final_e, mut max_tau, mut sat) = (0.0, 0.0f64, 0.0, 0.0f64, 0usize);
        let mut counters = RunCounters { saturated: vec![0; n], ref_position: vec![0; n], ref_velocity: vec![0; n] };
        for _ in 0..ticks {
            let r = self.tick()?;
            sum2 += r.error * r.error;
            max_e = max_e.max(r.error);
            final_e = r.error;
            max_tau = r.tau.iter().fold(max_tau, |m, t| m.max(t.abs()));
            sat += (r.saturated > 0) as usize;
            each(r);
            self.count_limits(&mut counters);
        }
        let task_space = self.controller.kind().space() == Space::Task;
        let joints: Vec<String> = self.kin_model.joints().iter().map(|j| j.name().to_string()).collect();
        let (coordinates, final_per) = self.final_errors(task_space, &joints)?;
        let diagnosis = if final_e > CONVERGENCE_TOLERANCE {
            Some(self.diagnose(task_space, final_e, &coordinates, &final_per, &counters, ticks as usize)?)
        } else {
            None
        };
        // the error after the last step, at the end time
        Ok(Summary {
            controller: self.controller.kind().name().to_string(),
            rms_error: (sum2 / ticks.max(1) as f64).sqrt(),
            max_error: max_e,
            final_error: final_e,
            max_torque: max_tau,
            saturated_steps: sat,
            saturated_steps_per_joint: counters.saturated,
            joints,
            final_error_per_coordinate: final_per,
            coordinates,
            diagnosis,
            sim_time_s: self.time(),
            wall_time_s: start.elapsed().as_secs_f64(),
        })
    }

    /// Adds this tick's saturated joints, and the joints where the reference or the common layer's soft
    /// limits met a position limit (the soft-stop band) or a velocity limit.
    fn count_limits(&self, c: &mut RunCounters) {
        let out = self.controller.last_output();
        let limits = &self.controller.common().limits;
        for i in 0..self.q_ref.len() {
            c.saturated[i] += out.saturated[i] as usize;
            let in_band = |q: f64| {
                limits.soft_stops[i].as_ref().is_some_and(|s| q >= s.upper - s.margin || q <= s.lower + s.margin)
            };
            let soft = out.tau_soft[i] != 0.0;
            let position = in_band(self.q_ref[i]) || (soft && in_band(self.qm[i]));
            c.ref_position[i] += position as usize;
            c.ref_velocity[i] += (!position && (soft || self.qd_ref[i].abs() > limits.velocity[i])) as usize;
        }
    }

    /// The final error per coordinate: `|q_d,i − q_i|` per joint, or the tip's `|x_d − x|` per axis.
    fn final_errors(&mut self, task_space: bool, joints: &[String]) -> Result<(Vec<String>, Vec<f64>)> {
        let q = &self.record.q;
        if task_space {
            forward_kinematics(&self.kin_model, &mut self.kin_ws, q)?;
            let d = self.kin_ws.o_m_f[self.tip].translation - self.task.x;
            Ok((["x", "y", "z"].map(String::from).to_vec(), d.iter().map(|v| v.abs()).collect()))
        } else {
            Ok((joints.to_vec(), q.iter().zip(&self.record.q_ref).map(|(a, b)| (a - b).abs()).collect()))
        }
    }

    /// The worst coordinate and the likely cause (see [`Cause`] for the order of the checks).
    fn diagnose(
        &mut self,
        task_space: bool,
        final_error: f64,
        coordinates: &[String],
        per: &[f64],
        c: &RunCounters,
        total: usize,
    ) -> Result<Diagnosis> {
        let argmax = |v: &[usize]| v.iter().enumerate().max_by_key(|(_, x)| **x).map_or(0, |(i, _)| i);
        let worst = per.iter().enumerate().fold(0, |b, (i, e)| if *e > per[b] { i } else { b });
        let names: Vec<String> = self.kin_model.joints().iter().map(|j| j.name().to_string()).collect();
        let limits = &self.controller.common().limits;
        // the worst joint's own limits first (joint space), then any joint's
        let own = (!task_space).then_some(worst);
        let sat_joint = own.filter(|&i| c.saturated[i] > 0).unwrap_or_else(|| argmax(&c.saturated));
        let ref_joint = |v: &[usize]| own.filter(|&i| v[i] > 0).unwrap_or_else(|| argmax(v));
        let (pos_joint, vel_joint) = (ref_joint(&c.ref_position), ref_joint(&c.ref_velocity));
        let cause = if c.saturated[sat_joint] > 0 {
            Cause::Saturated {
                joint: names[sat_joint].clone(),
                steps: c.saturated[sat_joint],
                total,
                limit: limits.torque[sat_joint],
                torque_unit: match self.kin_model.joints()[sat_joint].kind() {
                    crate::model::JointKind::Revolute => "N.m",
                    crate::model::JointKind::Prismatic => "N",
                },
            }
        } else if c.ref_position[pos_joint] > 0 {
            let stop = limits.soft_stops[pos_joint].as_ref().map_or((f64::NAN, f64::NAN), |s| (s.lower, s.upper));
            Cause::ReferenceAtLimit {
                joint: names[pos_joint].clone(),
                limit: format!("position limits [{:.4}, {:.4}] (soft-stop band)", stop.0, stop.1),
                steps: c.ref_position[pos_joint],
                total,
            }
        } else if c.ref_velocity[vel_joint] > 0 {
            Cause::ReferenceAtLimit {
                joint: names[vel_joint].clone(),
                limit: format!("velocity limit {:.4}", limits.velocity[vel_joint]),
                steps: c.ref_velocity[vel_joint],
                total,
            }
        } else if task_space {
            let j = crate::frame_jacobian(&self.kin_model, &mut self.kin_ws, &self.record.q, self.tip)?;
            let sv = j.rows(0, 3).into_owned().singular_values();
            let (lo, hi) = (sv.min(), sv.max());
            if lo < SINGULAR_RATIO * hi {
                Cause::Singular { sigma_min: lo, sigma_max: hi }
            } else {
                Cause::Unknown
            }
        } else {
            Cause::Unknown
        };
        Ok(Diagnosis {
            final_error,
            unit: if task_space { "m" } else { "rad" },
            coordinate_kind: if task_space { "coordinate" } else { "joint" },
            worst: coordinates[worst].clone(),
            worst_error: per[worst],
            cause,
        })
    }
}

/// A tip Jacobian whose smallest singular value is below this fraction of its largest counts as
/// singular in a [`Diagnosis`].
pub const SINGULAR_RATIO: f64 = 1e-2;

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
