//! How the simulated CiA 402 drive stops (CiA 402-2 §6.3.3–6.3.7 option codes) and how it
//! controls its holding brake: the reactions of 0x605A quick stop, 0x605B shutdown, 0x605C
//! disable operation, 0x605E fault reaction and 0x6007 abort connection, for a drive in
//! cyclic synchronous torque mode (CST).
//!
//! # Reactions
//!
//! | reaction | option codes | what the power stage does |
//! |---|---|---|
//! | coast ("disable drive function") | 0x605A 0, 0x605B 0, 0x605C 0, 0x605E 0; disable voltage | torque 0 at once, brake applied at once: it holds after the engage delay, the joint is free until then |
//! | slow down ramp | 0x605A 1 / 5, 0x605B 1, 0x605C 1, 0x605E 1 | velocity ramp to standstill at 0x6084 profile deceleration |
//! | quick stop ramp | 0x605A 2 / 6, 0x605E 2 | velocity ramp to standstill at 0x6085 quick stop deceleration |
//! | torque limit | 0x605A 3 / 4 / 7 / 8, 0x605E 3 / 4 | velocity ramp at `τ_max / J` (the fastest the torque limit allows) |
//!
//! A CST drive has no velocity set-point of its own, so "ramp" is the velocity-ramp stop most
//! CST servo drives implement: the drive's own speed controller takes over, bumpless, from the
//! last torque it produced `τ₀` (≈ the master's gravity compensation), and tracks the
//! reference `v_r(t) = v₀ − sgn(v₀)·a·t` down to 0 (`q_r = ∫v_r`, from the position at the start):
//!
//! ```text
//! τ = clamp(τ₀ + τ_i + kp·(q_r − q) + kd·(v_r − q̇), ±τ_max)      τ_i += ki·(q_r − q)·Δt  (every period)
//! kp = 3ω²J,  kd = 3ωJ,  ki = ω³J                                   (triple pole at −ω, ω = STOP_BANDWIDTH)
//! ```
//!
//! with `J` the joint's inertia as the drive was tuned for (the diagonal of the arm's inertia
//! matrix at the start position, plus armature) and `τ_max` the smaller of 0x6072 and the
//! joint's `max_torque_nm`. The stop reaches standstill once `v_r = 0` and `|q̇|` is below
//! [`STOPPED_VELOCITY`](crate::STOPPED_VELOCITY). Then, for the reactions that end disabled
//! (0x605A 1/2, 0x605B, 0x605C, 0x605E), the drive applies the brake and keeps holding with the
//! motor during the engage delay; only then is the power stage switched off and the state
//! transition completed (quick stop active → switch on disabled, fault reaction active → fault,
//! operation enabled → switched on / ready to switch on). With 0x605A 5/6 the drive stays in
//! quick stop active and keeps holding with the motor (brake released) until the master
//! disables voltage or enables operation again.
//!
//! With [`CstStop::TorqueRamp`] (an option) a ramp is instead the torque going from `τ₀` to
//! zero at 0x6087 torque slope, with no regard to the motion: a gravity-loaded joint falls
//! until its brake holds (the "bare CST quick stop" a master must not rely on).
//!
//! The stop distance from `v₀` is `v₀² / (2a)` plus the tracking error of the loop; a stop from
//! rest on a gravity-loaded joint whose `τ₀` is its gravity torque holds it in place.
//!
//! # Brake
//!
//! `BrakeCtl`: the drive commands its brake released when it enters operation enabled and
//! applied when it leaves it (or at the end of a stop as above); the brake follows its command
//! after the release delay / engage delay (whole periods: the first cycle at or after it). A
//! torque commanded before the brake is released acts against the brake (the arm's brake
//! model: it holds up to its holding torque, then slips).

use crate::arm::Actuation;
use crate::node::JointSample;

/// Bandwidth `ω` of the drive's own stop controller, rad/s (≈ 5 Hz: robust at every control
/// rate the simulator runs, 100 Hz to 1 kHz).
pub const STOP_BANDWIDTH: f64 = 30.0;

/// How a CST drive implements a ramp stop ([`crate::SimOptions::cst_stop`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum CstStop {
    /// The drive's own speed controller ramps the velocity to zero (the default; see the
    /// module documentation).
    #[default]
    VelocityRamp,
    /// The torque ramps from `τ₀` to zero at 0x6087 torque slope (the decelerations are not
    /// used): a "bare" CST stop, under which a gravity-loaded joint falls until its brake holds.
    TorqueRamp,
}

/// What the power stage does when it leaves "follow the set-point".
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StopReaction {
    /// Torque off at once, brake applied ("disable drive function").
    Coast,
    /// Velocity ramp at 0x6084 profile deceleration.
    SlowDownRamp,
    /// Velocity ramp at 0x6085 quick stop deceleration.
    QuickStopRamp,
    /// Velocity ramp at the deceleration the torque limit gives, `τ_max / J` (0x605A 3, 4, 7,
    /// 8 and 0x605E 3, 4: "slow down on current / voltage limit").
    TorqueLimitRamp,
}

impl StopReaction {
    /// A lower-case name for the log.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::Coast => "coast (torque off, brake applied)",
            Self::SlowDownRamp => "slow down ramp",
            Self::QuickStopRamp => "quick stop ramp",
            Self::TorqueLimitRamp => "stop at the torque limit",
        }
    }

    /// The reaction of a 0x605A quick stop option code (0 coast, 1/5 slow down, 2/6 quick
    /// stop, 3/4/7/8 torque limit; 5–8 then stay in quick stop active).
    #[must_use]
    pub const fn of_quick_stop_code(code: i64) -> Self {
        match code {
            0 => Self::Coast,
            1 | 5 => Self::SlowDownRamp,
            3 | 4 | 7 | 8 => Self::TorqueLimitRamp,
            _ => Self::QuickStopRamp,
        }
    }

    /// The reaction of a 0x605B / 0x605C code (0 coast, 1 slow down ramp).
    #[must_use]
    pub const fn of_disable_code(code: i64) -> Self {
        if code == 1 {
            Self::SlowDownRamp
        } else {
            Self::Coast
        }
    }

    /// The reaction of a 0x605E fault reaction option code (0 coast, 1 slow down, 2 quick
    /// stop, 3/4 torque limit).
    #[must_use]
    pub const fn of_fault_code(code: i64) -> Self {
        match code {
            1 => Self::SlowDownRamp,
            2 => Self::QuickStopRamp,
            3 | 4 => Self::TorqueLimitRamp,
            _ => Self::Coast,
        }
    }
}

/// Why a stop reaction ran.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StopCause {
    /// Controlword quick stop (transition 11), per 0x605A.
    QuickStop,
    /// Controlword shutdown from operation enabled (transition 8), per 0x605B.
    Shutdown,
    /// Controlword disable operation (transition 5), per 0x605C.
    DisableOperation,
    /// Controlword disable voltage, or quick stop active left by disable voltage: always coast.
    DisableVoltage,
    /// A fault (transition 13), per 0x605E.
    Fault,
    /// Communication lost (consumer heartbeat, NMT operational left), per 0x6007.
    ConnectionAbort,
    /// Power lost (reset node, reboot).
    PowerLoss,
}

impl StopCause {
    /// A lower-case name for the log.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::QuickStop => "quick stop (0x605A)",
            Self::Shutdown => "shutdown (0x605B)",
            Self::DisableOperation => "disable operation (0x605C)",
            Self::DisableVoltage => "disable voltage",
            Self::Fault => "fault reaction (0x605E)",
            Self::ConnectionAbort => "abort connection (0x6007)",
            Self::PowerLoss => "power loss",
        }
    }
}

/// Gains of the stop controller, joint side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct StopGains {
    kp: f64,
    kd: f64,
    ki: f64,
}

impl StopGains {
    /// The triple-pole gains for inertia `j` (kg·m²) at [`STOP_BANDWIDTH`].
    pub(crate) fn for_inertia(j: f64) -> Self {
        let w = STOP_BANDWIDTH;
        let j = if j.is_finite() && j > 0.0 { j } else { 1e-3 };
        Self { kp: 3.0 * w * w * j, kd: 3.0 * w * j, ki: w * w * w * j }
    }
}

/// A running ramp stop (then holding at standstill).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RampStop {
    /// `Some(slope)`, N·m/s: a torque ramp ([`CstStop::TorqueRamp`]) instead of the velocity ramp.
    torque_slope: Option<f64>,
    t0_ns: u64,
    q0: f64,
    v0: f64,
    decel: f64,
    tau0: f64,
    tau_i: f64,
    /// Whether the drive disables itself once stopped and braked (false: 0x605A 5/6).
    pub(crate) then_disable: bool,
}

impl RampStop {
    /// A stop from `joint` at `now_ns` with deceleration `decel` (rad/s², > 0).
    pub(crate) fn new(joint: JointSample, now_ns: u64, decel: f64, then_disable: bool) -> Self {
        Self {
            torque_slope: None,
            t0_ns: now_ns,
            q0: joint.q,
            v0: joint.qd,
            decel: if decel.is_finite() && decel > 0.0 { decel } else { 1.0 },
            tau0: joint.tau,
            tau_i: 0.0,
            then_disable,
        }
    }

    /// A torque ramp from the joint's torque to zero at `slope` (N·m/s, > 0).
    pub(crate) fn torque_ramp(joint: JointSample, now_ns: u64, slope: f64, then_disable: bool) -> Self {
        let s = Self::new(joint, now_ns, 1.0, then_disable);
        Self { torque_slope: Some(if slope.is_finite() && slope > 0.0 { slope } else { 1.0 }), ..s }
    }

    /// Whether the stop needs the joint at rest before it ends (the velocity ramp does).
    pub(crate) fn needs_standstill(&self) -> bool {
        self.torque_slope.is_none()
    }

    /// The torque of a torque ramp at `t_ns`, and whether it reached zero.
    fn ramp_torque(&self, slope: f64, t_ns: u64) -> (f64, bool) {
        let t = t_ns.saturating_sub(self.t0_ns) as f64 * 1e-9;
        let left = self.tau0.abs() - slope * t;
        (left.max(0.0).copysign(self.tau0), left <= 0.0)
    }

    /// The reference `(q_r, v_r)` at `t_ns`, and whether the ramp is over.
    fn reference(&self, t_ns: u64) -> (f64, f64, bool) {
        let t = t_ns.saturating_sub(self.t0_ns) as f64 * 1e-9;
        let s = self.v0.signum();
        let t_stop = self.v0.abs() / self.decel;
        if t < t_stop {
            (self.q0 + self.v0 * t - s * self.decel * t * t / 2.0, self.v0 - s * self.decel * t, false)
        } else {
            (self.q0 + self.v0 * self.v0.abs() / (2.0 * self.decel), 0.0, true)
        }
    }

    /// Whether the ramp is over at `now_ns`.
    pub(crate) fn ramp_done(&self, now_ns: u64) -> bool {
        match self.torque_slope {
            Some(slope) => self.ramp_torque(slope, now_ns).1,
            None => self.reference(now_ns).2,
        }
    }

    /// The actuation for the period `[now, now + period)` (reference at mid-period).
    pub(crate) fn actuation(&self, now_ns: u64, period_ns: u64, g: StopGains, limit: f64) -> Actuation {
        if let Some(slope) = self.torque_slope {
            return Actuation::Torque(self.ramp_torque(slope, now_ns + period_ns / 2).0.clamp(-limit, limit));
        }
        let (q_r, v_r, _) = self.reference(now_ns + period_ns / 2);
        Actuation::Impedance {
            q_ref: q_r,
            qd_ref: v_r,
            kp: g.kp,
            kd: g.kd,
            tau_ff: self.tau0 + self.tau_i,
            limit: limit.max(f64::MIN_POSITIVE),
        }
    }

    /// The integral term after one more period of `period_s` ending at `now_ns` with joint
    /// position `q`.
    pub(crate) fn integrate(&mut self, q: f64, now_ns: u64, period_s: f64, g: StopGains, limit: f64) {
        let (q_r, _, _) = self.reference(now_ns);
        let lim = limit.abs() * 2.0;
        self.tau_i = (self.tau_i + g.ki * (q_r - q) * period_s).clamp(-lim, lim);
    }
}

/// The holding brake's control: the commanded state and the mechanical one, which follows
/// after the release / engage delay.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct BrakeCtl {
    release_ns: u64,
    engage_ns: u64,
    cmd_release: bool,
    released: bool,
    since_ns: u64,
}

impl BrakeCtl {
    /// A brake that is applied, with delays in ns.
    pub(crate) fn new(release_ns: u64, engage_ns: u64) -> Self {
        Self { release_ns, engage_ns, cmd_release: false, released: false, since_ns: 0 }
    }

    /// Commands the brake released (`true`) or applied at `now_ns`; returns a mechanical change
    /// that happens at once (zero delay): `Some(engaged)`.
    pub(crate) fn command(&mut self, release: bool, now_ns: u64) -> Option<bool> {
        if release != self.cmd_release {
            self.cmd_release = release;
            self.since_ns = now_ns;
        }
        self.update(now_ns)
    }

    /// Lets time pass up to `now_ns`; returns `Some(engaged)` when the brake just changed.
    pub(crate) fn update(&mut self, now_ns: u64) -> Option<bool> {
        if self.cmd_release == self.released {
            return None;
        }
        let delay = if self.cmd_release { self.release_ns } else { self.engage_ns };
        if now_ns.saturating_sub(self.since_ns) >= delay {
            self.released = self.cmd_release;
            Some(!self.released)
        } else {
            None
        }
    }

    /// Whether the brake holds (mechanically).
    pub(crate) fn engaged(&self) -> bool {
        !self.released
    }

    /// Whether the brake is commanded applied and holds.
    pub(crate) fn applied_and_holding(&self) -> bool {
        !self.cmd_release && !self.released
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brake_follows_its_command_after_the_delays() {
        let ms = 1_000_000;
        let mut b = BrakeCtl::new(50 * ms, 30 * ms);
        assert!(b.engaged());
        assert_eq!(b.command(true, 10 * ms), None);
        assert_eq!(b.update(59 * ms), None);
        assert_eq!(b.update(60 * ms), Some(false));
        assert!(!b.engaged());
        // Applied, then released again before it held: stays released, the timer restarts.
        assert_eq!(b.command(false, 100 * ms), None);
        assert_eq!(b.command(true, 110 * ms), None);
        assert_eq!(b.update(200 * ms), None);
        assert!(!b.engaged());
        assert_eq!(b.command(false, 300 * ms), None);
        assert_eq!(b.update(330 * ms), Some(true));
        assert!(b.applied_and_holding());
        let mut z = BrakeCtl::new(0, 0);
        assert_eq!(z.command(true, 5), Some(false));
    }

    /// The reference decelerates at `a` and stops `v₀²/(2a)` further (exact to rounding).
    #[test]
    fn ramp_reference_stops_at_v0_squared_over_2a() {
        let s = RampStop::new(JointSample { q: 1.0, qd: -2.0, tau: 0.0 }, 0, 20.0, true);
        let (q, v, done) = s.reference(50_000_000);
        assert!(!done && (v + 1.0).abs() < 1e-12 && (q - 0.925).abs() < 1e-12, "{q} {v}");
        let (q, v, done) = s.reference(1_000_000_000);
        assert!(done && v == 0.0 && (q - 0.9).abs() < 1e-12, "{q}");
        assert_eq!(StopReaction::of_quick_stop_code(6), StopReaction::QuickStopRamp);
        assert_eq!(StopReaction::of_fault_code(0), StopReaction::Coast);
    }
}
