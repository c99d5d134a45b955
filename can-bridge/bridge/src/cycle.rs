//! The control cycle at `rate_hz` (see the [`crate::master`] module doc for the timing): SYNC
//! and the master heartbeat at the deadline; then, once the feedback is in, the watchdog, and by
//! phase the enable step, the control step or the stop step.
//!
//! The control step is `rmc sim`'s tick (`ClosedLoop::tick`): the reference sampled at
//! `t = tick · Δt`, `Controller::activate` on the first tick, `Controller::step` on
//! `Input { q, q̇, q_d, q̇_d, q̈_d, task }` — the measured values as decoded, nothing else — then
//! the bridge's safety layer (`limits.rs`) and the commands: RPDO1 (0x0F, target torque) and MIT
//! commands (pure torque, or the motor's own PD with the rest as feed-forward).
//!
//! In an arm with both protocols the MIT commands of a tick go out right after the next SYNC, not
//! at once: their replies then sample the state at the same instant as the TPDOs answering that
//! SYNC, and both protocols' commands act one period after the state they were computed from (the
//! RPDO is latched at that SYNC). Sent at once, the MIT joint's state in the controller's input
//! would be one period older than the CiA 402 joint's, and the torques would act over different
//! periods: through the inertia coupling, cross terms of 0 and 2 periods of delay, which made
//! computed torque on the mixed planar arm unstable at 100 Hz (see the crate documentation). An
//! MIT-only arm sends them at once (no SYNC to align with; the reply to the command of tick `k` is
//! the feedback of tick `k + 1`).
//!
//! Real-time: allocation-free, except `Controller::activate` on the first tick.

use rmc_can::cia402::Controlword;
use rmc_core::control::{Input, Space, TaskReference};

use crate::commands::MitSet;
use crate::master::{Master, Stage};
use crate::options::MitCommandMode;
use crate::report::{Phase, StopCause};
use crate::sink::FrameSink;

impl Master {
    /// One step of the cycle machine; `true` if something happened.
    pub(crate) fn poll_cycle(&mut self, now: u64, out: &mut impl FrameSink) -> bool {
        match self.stage {
            Stage::AwaitSync => {
                let due = self.sync_time_ns(self.k);
                if now < due {
                    return false;
                }
                let behind = (now - due) / self.period_ns;
                if behind > 0 {
                    self.counters.overruns += behind;
                    self.k += behind;
                }
                self.begin_cycle(out);
                let window = (self.opts.feedback_window * self.period_ns as f64) as u64;
                self.feedback_deadline_ns = self.sync_time_ns(self.k).saturating_add(window);
                self.stage = Stage::AwaitFeedback;
                true
            }
            Stage::AwaitFeedback => {
                if !(self.feedback_complete() || now >= self.feedback_deadline_ns) {
                    return false;
                }
                self.end_cycle(out);
                self.k += 1;
                self.counters.cycles += 1;
                self.stage = Stage::AwaitSync;
                true
            }
        }
    }

    /// At the deadline: SYNC, the heartbeat every `heartbeat_ms` (counted in cycles: it stops
    /// when the cycle stops), MIT enter-motor-mode while enabling.
    fn begin_cycle(&mut self, out: &mut impl FrameSink) {
        for d in &mut self.drives {
            d.clear_tpdos();
        }
        self.send_sync(out);
        if self.counters.cycles.is_multiple_of(self.heartbeat_cycles) {
            self.send_heartbeat(out);
        }
        // the MIT commands of the last tick (mixed arms), unless a stop took over since
        let running = self.phase == Phase::Running && self.cause.is_none();
        for k in 0..self.mit_pending.len() {
            if let Some(set) = self.mit_pending[k].take() {
                if running {
                    self.send_mit(k, set, out);
                }
            }
        }
        self.enable_after_sync(out);
    }

    /// Once the feedback is in: watchdog, then the phase's step.
    fn end_cycle(&mut self, out: &mut impl FrameSink) {
        self.collect_feedback();
        let rec = &mut self.record;
        rec.cycle = self.counters.cycles;
        rec.t = self.k as f64 * self.dt;
        rec.tick = None;
        rec.activated = false;
        rec.q.copy_from_slice(&self.q);
        rec.qd.copy_from_slice(&self.qd);
        for d in &self.drives {
            rec.tau_measured[d.joint] = d.fb.tau;
            rec.statusword[d.joint] = d.fb.statusword;
            rec.fresh[d.joint] = d.fresh();
        }
        rec.tau_controller.fill(0.0);
        if self.cause.is_some() && self.phase != Phase::Stopping {
            self.on_cause(out);
        } else {
            match self.phase {
                Phase::Enabling => self.enable_step(out),
                Phase::Running => self.control_step(out),
                Phase::Stopping => self.stop_step(out),
                _ => {}
            }
            // a cause raised by this step acts at once (the hold torque replaces the command)
            if self.cause.is_some() && self.phase != Phase::Stopping && !self.phase.is_done() {
                self.on_cause(out);
            }
        }
        self.record.tau_cmd.copy_from_slice(&self.tau_cmd);
        for d in &mut self.drives {
            d.clear_fresh();
        }
    }

    /// The controller's tick: reference, controller, safety layer, commands.
    pub(crate) fn control_step(&mut self, out: &mut impl FrameSink) {
        match self.controller_tick().and_then(|()| self.apply_limits()) {
            Ok(()) => self.send_commands(out),
            Err(cause) => self.raise(cause),
        }
    }

    /// `ClosedLoop::tick`'s controller part: the reference at `t = tick · Δt`, activation on the
    /// first tick, `Controller::step`; the output into the record.
    fn controller_tick(&mut self) -> Result<(), StopCause> {
        let failed = StopCause::Controller { joint: None };
        let rec = &mut self.record;
        let trajectory = self.trajectory.as_ref().ok_or(failed)?;
        let t = self.ticks as f64 * self.dt;
        trajectory.sample_into(t, &mut rec.q_ref, &mut rec.qd_ref, &mut rec.qdd_ref);
        let task_space = self.controller.kind().space() == Space::Task;
        let mut task =
            TaskReference { x: Default::default(), xd: Default::default(), xdd: Default::default(), orientation: None };
        if task_space {
            let tip = self.gravity_model.tip_frame();
            rmc_core::control::task::task_reference_from_joints(
                &self.gravity_model,
                &mut self.ws,
                tip,
                &rec.q_ref,
                &rec.qd_ref,
                &rec.qdd_ref,
                &mut task,
            )
            .map_err(|_| failed)?;
        }
        let input = Input {
            q: &self.q,
            qd: &self.qd,
            q_ref: &rec.q_ref,
            qd_ref: &rec.qd_ref,
            qdd_ref: &rec.qdd_ref,
            task: if task_space { Some(&task) } else { None },
        };
        if self.ticks == 0 {
            self.controller.activate(&input).map_err(|_| failed)?;
            rec.activated = true;
        }
        match self.controller.step(&input) {
            Ok(o) => rec.tau_controller.copy_from_slice(o.tau.as_slice()),
            Err(_) => {
                let joint = self.controller.last_output().tau.iter().position(|t| !t.is_finite());
                return Err(StopCause::Controller { joint });
            }
        }
        rec.tick = Some(self.ticks);
        self.ticks += 1;
        Ok(())
    }

    /// RPDO1 0x0F with `tau_cmd` to every CiA 402 drive, the MIT command to every motor.
    fn send_commands(&mut self, out: &mut impl FrameSink) {
        for k in 0..self.drives.len() {
            let j = self.drives[k].joint;
            let tau = self.tau_cmd[j];
            if self.drives[k].is_cia402() {
                self.send_rpdo(k, Controlword::ENABLE_OPERATION, tau, out);
                continue;
            }
            let set = match &self.opts.mit_mode {
                MitCommandMode::Torque => MitSet { q: 0.0, qd: 0.0, kp: 0.0, kd: 0.0, tau },
                MitCommandMode::Impedance { kp, kd } => {
                    let (e, ed) = (self.record.q_ref[j] - self.q[j], self.record.qd_ref[j] - self.qd[j]);
                    let ff = (tau - kp[j] * e - kd[j] * ed).clamp(-self.tau_max[j], self.tau_max[j]);
                    MitSet { q: self.record.q_ref[j], qd: self.record.qd_ref[j], kp: kp[j], kd: kd[j], tau: ff }
                }
            };
            if self.defer_mit {
                self.mit_pending[k] = Some(set);
            } else {
                self.send_mit(k, set, out);
            }
        }
    }
}
