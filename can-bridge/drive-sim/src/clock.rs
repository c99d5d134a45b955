//! Simulated time: the cycle count `n` and `t = n · Δt` in nanoseconds (never accumulated, never
//! read from a clock).

/// Nanoseconds per millisecond (the unit of every fault duration and heartbeat time).
pub const NS_PER_MS: u64 = 1_000_000;

/// The simulated clock at one point: cycle count and time `cycle · Δt`, ns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Clock {
    /// Control cycles so far.
    pub cycle: u64,
    /// Simulated time, ns.
    pub now_ns: u64,
}
