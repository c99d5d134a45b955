//! [`CycleRecord`]: what one control cycle measured, gave the controller, got from it and sent —
//! preallocated once and overwritten every cycle, for telemetry and for the replay of a run
//! through the core.

/// One cycle, in model joint order (SI units: rad, rad/s, N·m; m, m/s, N for prismatic joints).
#[derive(Debug, Clone, PartialEq)]
pub struct CycleRecord {
    /// Control cycles since NMT start (this one's index).
    pub cycle: u64,
    /// Time of this cycle's SYNC since NMT start, s (`cycle · Δt`).
    pub t: f64,
    /// The controller's tick, counted from its activation (`None`: no controller step this cycle:
    /// enabling or stopping).
    pub tick: Option<u64>,
    /// Whether the controller was activated this cycle (with this cycle's input, before its
    /// first step).
    pub activated: bool,
    /// Measured positions as given to the controller (the last received value where this cycle's
    /// feedback was missing).
    pub q: Vec<f64>,
    /// Measured velocities as given to the controller.
    pub qd: Vec<f64>,
    /// Measured torques (CiA 402 torque actual, MIT reply torque).
    pub tau_measured: Vec<f64>,
    /// The reference `q_d`, `q̇_d`, `q̈_d` given to the controller.
    pub q_ref: Vec<f64>,
    /// `q̇_d`.
    pub qd_ref: Vec<f64>,
    /// `q̈_d`.
    pub qdd_ref: Vec<f64>,
    /// The controller's output `τ` (zeros when it did not step).
    pub tau_controller: Vec<f64>,
    /// The torque commanded after the bridge's safety layer (before quantization), what went out.
    pub tau_cmd: Vec<f64>,
    /// Statusword per joint (0 for MIT joints).
    pub statusword: Vec<u16>,
    /// Whether this cycle's feedback of the joint arrived (all frames).
    pub fresh: Vec<bool>,
}

impl CycleRecord {
    /// Zeros for `n` joints (allocates once).
    #[must_use]
    pub fn new(n: usize) -> Self {
        let z = || vec![0.0; n];
        Self {
            cycle: 0,
            t: 0.0,
            tick: None,
            activated: false,
            q: z(),
            qd: z(),
            tau_measured: z(),
            q_ref: z(),
            qd_ref: z(),
            qdd_ref: z(),
            tau_controller: z(),
            tau_cmd: z(),
            statusword: vec![0; n],
            fresh: vec![false; n],
        }
    }
}
