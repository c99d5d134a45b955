//! One simulated MIT-mode motor (Mini Cheetah / CubeMars AK / Damiao class).
//!
//! * Every frame to the motor (CAN id = motor id, DLC 8) is answered with one reply on the
//!   master id (6 bytes: id, 16-bit position, 12-bit velocity, 12-bit torque), as the
//!   reference firmware does — commands, mode frames, and commands ignored outside motor mode.
//!   Frames that do not decode (other DLC) are ignored without a reply.
//! * `… FC` enters motor mode (the command is reset to zero torque), `… FD` leaves it, `… FE`
//!   sets the current position as zero: the position offset becomes the 16-bit step nearest to
//!   the current motor position, so the reply then reads 0 (within one step) and later
//!   position commands are relative to it.
//! * In motor mode the motor applies `τ = kp·(p − p_m) + kd·(v − v_m) + τ_ff` (motor side,
//!   clamped to its torque range), re-evaluated every integration sub-step as a motor's fast
//!   current loop would; out of motor mode it produces no torque and the joint's holding brake
//!   is applied (the arm does not fall while the motors are off).
//! * Command timeout: after more than `timeout` control periods (the joint's `command_timeout_ms`
//!   rounded up to whole periods; see [`SimOptions::mit_timeout_cycles`](crate::SimOptions)) in motor mode without an
//!   impedance command the command becomes zero (p = v = kp = kd = τ = 0: no torque, no brake
//!   — the motor is limp, as a real one is), until the next command. The time without a command
//!   is counted as a real motor counts it, on its own clock: one period per control cycle, plus
//!   the wall-clock time handed to [`DriveSim::idle`](crate::DriveSim::idle) while no cycles run (a dead master sends
//!   nothing, so no cycles end).
//! * Reboot: out of motor mode, zero offset back to the configured one; no reply to anything
//!   while off line (the reboot fault's time).

use embedded_can::Frame;

use crate::arm::Actuation;
use crate::event::EventKind;
use crate::node::{JointSample, NodeOut};
use rmc_can::mit::{MitCommand, MitCommandFrame, MitScaling, MitSpecial, P_BITS};

/// The motor.
#[derive(Debug, Clone)]
pub(crate) struct MitNode {
    pub(crate) node_id: u8,
    master_id: u16,
    base: MitScaling,
    scaling: MitScaling,
    /// Command timeout, control periods (≥ 1).
    timeout: u32,
    motor_mode: bool,
    cmd: MitCommand,
    /// Time without an impedance command, ns (periods of cycles plus idle wall-clock time).
    since_cmd_ns: u64,
    timed_out: bool,
    fb: JointSample,
    now_ns: u64,
    offline_until_ns: u64,
}

impl MitNode {
    /// A motor out of motor mode, with a command timeout of `timeout` control periods (at
    /// least 1).
    pub(crate) fn new(node_id: u8, master_id: u16, scaling: MitScaling, timeout: u32) -> Self {
        Self {
            node_id,
            master_id,
            base: scaling,
            scaling,
            timeout: timeout.max(1),
            motor_mode: false,
            cmd: MitCommand::default(),
            since_cmd_ns: 0,
            timed_out: false,
            fb: JointSample::default(),
            now_ns: 0,
            offline_until_ns: 0,
        }
    }

    /// The command timeout, control periods.
    pub(crate) fn timeout_cycles(&self) -> u32 {
        self.timeout
    }

    /// Whether the motor is in motor mode.
    pub(crate) fn motor_mode(&self) -> bool {
        self.motor_mode
    }

    /// Whether the command timed out.
    pub(crate) fn timed_out(&self) -> bool {
        self.timed_out
    }

    /// The position offset, 16-bit position steps.
    pub(crate) fn offset_counts(&self) -> i32 {
        self.scaling.offset_counts
    }

    /// Whether the holding brake is applied.
    pub(crate) fn braked(&self) -> bool {
        !self.motor_mode
    }

    /// The joint-side impedance law of the current command.
    pub(crate) fn actuation(&self) -> Actuation {
        if !self.motor_mode {
            return Actuation::Torque(0.0);
        }
        let s = &self.scaling;
        let (n, d) = (s.gear_ratio, s.direction.sign());
        let c = &self.cmd;
        let t_lim = s.ranges.t.max.min(-s.ranges.t.min).max(0.0);
        Actuation::Impedance {
            q_ref: d * (c.position - s.offset_rad()) / n,
            qd_ref: d * c.velocity / n,
            kp: n * n * c.kp,
            kd: n * n * c.kd,
            tau_ff: d * n * c.torque,
            limit: (n * t_lim).min(s.max_torque_nm),
        }
    }

    /// Stores the sampled joint state for the replies (unless `frozen`).
    pub(crate) fn update_feedback(&mut self, sample: JointSample, frozen: bool) {
        if !frozen {
            self.fb = sample;
        }
    }

    /// A frame to this motor: mode change or command, then the reply.
    pub(crate) fn on_frame<F: Frame>(&mut self, frame: &F, o: &mut NodeOut<F>) {
        if self.now_ns < self.offline_until_ns {
            return;
        }
        let Ok(m) = MitCommandFrame::decode(self.node_id, frame, &self.scaling.ranges) else {
            return;
        };
        match m {
            MitCommandFrame::Special(MitSpecial::EnterMotorMode) => {
                if !self.motor_mode {
                    self.motor_mode = true;
                    self.cmd = MitCommand::default();
                    self.since_cmd_ns = 0;
                    self.timed_out = false;
                    o.ev.push(EventKind::MotorMode { on: true });
                }
            }
            MitCommandFrame::Special(MitSpecial::ExitMotorMode) => {
                if self.motor_mode {
                    self.motor_mode = false;
                    self.cmd = MitCommand::default();
                    o.ev.push(EventKind::MotorMode { on: false });
                }
            }
            MitCommandFrame::Special(MitSpecial::SetZero) => {
                let s = &self.scaling;
                let p_motor = s.direction.sign() * s.gear_ratio * self.fb.q;
                let step = s.ranges.p.step(P_BITS);
                let o_steps = (-p_motor / step).round();
                self.scaling.offset_counts = o_steps.clamp(f64::from(i32::MIN), f64::from(i32::MAX)) as i32;
                o.ev.push(EventKind::ZeroSet);
            }
            MitCommandFrame::Command(c) => {
                if self.motor_mode {
                    self.cmd = c;
                    self.since_cmd_ns = 0;
                    if self.timed_out {
                        self.timed_out = false;
                        o.ev.push(EventKind::CommandsResumed);
                    }
                }
            }
        }
        if let Ok(r) = self.scaling.reply(self.node_id, self.fb.q, self.fb.qd, self.fb.tau) {
            o.feedback(r.encode(self.master_id, &self.scaling.ranges));
        }
    }

    /// One control cycle of `period_ns` passed, now `now_ns`: the command timeout.
    pub(crate) fn on_cycle<F: Frame>(&mut self, period_ns: u64, now_ns: u64, o: &mut NodeOut<F>) {
        self.now_ns = now_ns;
        self.elapse(period_ns, period_ns, o);
    }

    /// Wall-clock time `elapsed_ns` passed without control cycles (of `period_ns`): the command
    /// timeout runs on it.
    pub(crate) fn on_idle<F: Frame>(&mut self, period_ns: u64, elapsed_ns: u64, o: &mut NodeOut<F>) {
        self.elapse(period_ns, elapsed_ns, o);
    }

    fn elapse<F: Frame>(&mut self, period_ns: u64, elapsed_ns: u64, o: &mut NodeOut<F>) {
        if !self.motor_mode {
            return;
        }
        self.since_cmd_ns = self.since_cmd_ns.saturating_add(elapsed_ns);
        let period_ns = period_ns.max(1);
        if self.since_cmd_ns > u64::from(self.timeout).saturating_mul(period_ns) && !self.timed_out {
            self.timed_out = true;
            self.cmd = MitCommand::default();
            let cycles = u32::try_from(self.since_cmd_ns / period_ns).unwrap_or(u32::MAX);
            o.ev.push(EventKind::CommandTimeout { cycles });
        }
    }

    /// The reboot fault at `now_ns`: off line for `offline_ns`.
    pub(crate) fn reboot<F: Frame>(&mut self, now_ns: u64, offline_ns: u64, o: &mut NodeOut<F>) {
        self.now_ns = now_ns;
        self.offline_until_ns = now_ns.saturating_add(offline_ns);
        self.motor_mode = false;
        self.scaling = self.base;
        self.cmd = MitCommand::default();
        self.since_cmd_ns = 0;
        self.timed_out = false;
        o.ev.push(EventKind::Rebooted { offline_ms: offline_ns / 1_000_000 });
    }
}
