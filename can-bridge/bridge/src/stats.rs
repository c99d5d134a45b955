//! Per-cycle timing statistics: wake-up latency and cycle time histograms (p50 / p99 / max), missed
//! deadlines and frames lost.
//!
//! [`Histogram`] is log-linear with fixed buckets (the layout of HdrHistogram, Tene 2015, at 5
//! significant bits): values below 2^[`SUB_BITS`] ns each have their own bucket; above, every power of
//! two `[2^e, 2^(e+1))` is cut into 2^[`SUB_BITS`] = 32 equal buckets, so a bucket is at most 1/32 ≈ 3.1 %
//! of its values wide. Values up to 2^40 ns (~18 min) are resolved; larger ones land in the last
//! bucket. Recording is an index computation and an increment: no allocation, no branch on the data
//! beyond the range clamp. The minimum, maximum, count and sum are kept exactly.

use std::fmt;

/// Sub-bucket bits: 2^SUB_BITS buckets per power of two.
pub const SUB_BITS: u32 = 5;
const SUB: u64 = 1 << SUB_BITS;
/// Largest power of two resolved (values ≥ 2^MAX_EXP ns go to the last bucket).
const MAX_EXP: u32 = 40;
/// Number of buckets.
pub const BUCKETS: usize = (MAX_EXP - SUB_BITS + 1) as usize * SUB as usize + 1;

/// Bucket of a value. Real-time: allocation-free.
#[must_use]
pub const fn bucket_of(v: u64) -> usize {
    if v < SUB {
        return v as usize;
    }
    let e = 63 - v.leading_zeros();
    if e >= MAX_EXP {
        return BUCKETS - 1;
    }
    let sub = (v >> (e - SUB_BITS)) & (SUB - 1);
    ((e - SUB_BITS + 1) as usize) * SUB as usize + sub as usize
}

/// The smallest and largest value of bucket `i` (inclusive).
#[must_use]
pub const fn bucket_range(i: usize) -> (u64, u64) {
    if i < SUB as usize {
        return (i as u64, i as u64);
    }
    if i >= BUCKETS - 1 {
        return (1 << MAX_EXP, u64::MAX);
    }
    let e = (i / SUB as usize) as u32 + SUB_BITS - 1;
    let sub = (i % SUB as usize) as u64;
    let width = 1u64 << (e - SUB_BITS);
    let lo = (1u64 << e) + sub * width;
    (lo, lo + width - 1)
}

/// A fixed-bucket histogram of nanosecond values (see the module doc).
#[derive(Clone)]
pub struct Histogram {
    counts: Box<[u64; BUCKETS]>,
    count: u64,
    sum: u128,
    min: u64,
    max: u64,
}

impl fmt::Debug for Histogram {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Histogram").field("count", &self.count).field("min", &self.min).field("max", &self.max).finish()
    }
}

impl Default for Histogram {
    fn default() -> Self {
        Self::new()
    }
}

impl Histogram {
    /// An empty histogram (allocates its buckets once).
    #[must_use]
    pub fn new() -> Self {
        Self { counts: Box::new([0; BUCKETS]), count: 0, sum: 0, min: u64::MAX, max: 0 }
    }

    /// Records one value, ns. Real-time: allocation-free.
    pub fn record(&mut self, v: u64) {
        self.counts[bucket_of(v)] += 1;
        self.count += 1;
        self.sum += u128::from(v);
        self.min = self.min.min(v);
        self.max = self.max.max(v);
    }

    /// Values recorded.
    #[must_use]
    pub const fn count(&self) -> u64 {
        self.count
    }

    /// Largest value recorded (exact), 0 when empty.
    #[must_use]
    pub const fn max(&self) -> u64 {
        self.max
    }

    /// Smallest value recorded (exact), 0 when empty.
    #[must_use]
    pub const fn min(&self) -> u64 {
        if self.count == 0 {
            0
        } else {
            self.min
        }
    }

    /// Mean value, ns (0 when empty).
    #[must_use]
    pub fn mean(&self) -> f64 {
        if self.count == 0 {
            0.0
        } else {
            self.sum as f64 / self.count as f64
        }
    }

    /// The `p`-quantile (0 ≤ p ≤ 1), ns: the upper end of the bucket holding the ⌈p·count⌉-th smallest
    /// value, capped at the exact maximum (so never below the true quantile and at most one bucket,
    /// ≤ 3.1 %, above it). 0 when empty.
    #[must_use]
    pub fn quantile(&self, p: f64) -> u64 {
        if self.count == 0 {
            return 0;
        }
        let rank = ((p.clamp(0.0, 1.0) * self.count as f64).ceil() as u64).max(1);
        let mut seen = 0;
        for (i, &c) in self.counts.iter().enumerate() {
            seen += c;
            if seen >= rank {
                return bucket_range(i).1.min(self.max).max(self.min);
            }
        }
        self.max
    }

    /// Adds every value of `other`.
    pub fn merge(&mut self, other: &Histogram) {
        for (a, b) in self.counts.iter_mut().zip(other.counts.iter()) {
            *a += b;
        }
        self.count += other.count;
        self.sum += other.sum;
        self.min = self.min.min(other.min);
        self.max = self.max.max(other.max);
    }

    /// p50 / p99 / max in one value.
    #[must_use]
    pub fn summary(&self) -> Percentiles {
        Percentiles { p50_ns: self.quantile(0.5), p99_ns: self.quantile(0.99), max_ns: self.max, count: self.count }
    }
}

/// p50, p99 and maximum of a [`Histogram`], ns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Percentiles {
    /// Median, ns.
    pub p50_ns: u64,
    /// 99th percentile, ns.
    pub p99_ns: u64,
    /// Maximum, ns.
    pub max_ns: u64,
    /// Values recorded.
    pub count: u64,
}

impl fmt::Display for Percentiles {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let us = |ns: u64| ns as f64 / 1e3;
        write!(f, "p50 {:.1} µs, p99 {:.1} µs, max {:.1} µs", us(self.p50_ns), us(self.p99_ns), us(self.max_ns))
    }
}

/// The statistics of one run of the loop.
#[derive(Debug, Clone, Default)]
pub struct LoopStats {
    /// Wake-up latency: actual wake-up minus its deadline, ns.
    pub wake_latency: Histogram,
    /// Cycle time: wake-up to the last frame of the cycle handed to the transports, ns.
    pub cycle_time: Histogram,
    /// Deadlines skipped because a cycle overran (never caught up).
    pub missed_deadlines: u64,
    /// Frames lost: not sent (transmit queue full, ENOBUFS), dropped by a receive queue, or not logged
    /// (telemetry ring full).
    pub frames_lost: u64,
    /// Telemetry records lost: ring full, or a late poll that finished two cycles at once (only the
    /// last one's record is there to log).
    pub records_lost: u64,
    /// Frames sent.
    pub frames_sent: u64,
    /// Frames received.
    pub frames_received: u64,
    /// Bus error events (error frames) received.
    pub bus_errors: u64,
}

impl LoopStats {
    /// Empty statistics (allocates the histograms once).
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Records one cycle. Real-time: allocation-free.
    pub fn record_cycle(&mut self, wake_latency_ns: u64, cycle_time_ns: u64, skipped: u64) {
        self.wake_latency.record(wake_latency_ns);
        self.cycle_time.record(cycle_time_ns);
        self.missed_deadlines += skipped;
    }

    /// A copyable summary of these statistics.
    #[must_use]
    pub fn summary(&self) -> StatsSummary {
        StatsSummary {
            cycles: self.wake_latency.count(),
            wake_latency: self.wake_latency.summary(),
            cycle_time: self.cycle_time.summary(),
            missed_deadlines: self.missed_deadlines,
            frames_lost: self.frames_lost,
            records_lost: self.records_lost,
            frames_sent: self.frames_sent,
            frames_received: self.frames_received,
            bus_errors: self.bus_errors,
        }
    }
}

/// What `rmc bridge` prints at the end.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct StatsSummary {
    /// Cycles run.
    pub cycles: u64,
    /// Wake-up latency.
    pub wake_latency: Percentiles,
    /// Cycle time.
    pub cycle_time: Percentiles,
    /// Deadlines skipped.
    pub missed_deadlines: u64,
    /// Frames lost (see [`LoopStats::frames_lost`]).
    pub frames_lost: u64,
    /// Telemetry records lost.
    pub records_lost: u64,
    /// Frames sent.
    pub frames_sent: u64,
    /// Frames received.
    pub frames_received: u64,
    /// Bus error events.
    pub bus_errors: u64,
}

impl fmt::Display for StatsSummary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "cycles            {}", self.cycles)?;
        writeln!(f, "wake-up latency   {}", self.wake_latency)?;
        writeln!(f, "cycle time        {}", self.cycle_time)?;
        writeln!(f, "missed deadlines  {}", self.missed_deadlines)?;
        writeln!(f, "frames lost       {}", self.frames_lost)?;
        writeln!(f, "records lost      {}", self.records_lost)?;
        write!(
            f,
            "frames            {} sent, {} received, {} bus error events",
            self.frames_sent, self.frames_received, self.bus_errors
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn buckets_tile_the_range() {
        // consecutive buckets are adjacent and non-empty: every value has exactly one bucket
        let mut next = 0u64;
        for i in 0..BUCKETS {
            let (lo, hi) = bucket_range(i);
            assert_eq!(lo, next, "bucket {i}");
            assert!(hi >= lo);
            assert_eq!(bucket_of(lo), i);
            assert_eq!(bucket_of(hi), i);
            next = hi.wrapping_add(1);
        }
        assert_eq!(next, 0, "the last bucket ends at u64::MAX");
    }

    proptest! {
        /// Every value lies in its bucket, and the bucket is at most 1/32 of the value wide
        /// (the resolution the module doc states), below 2^40 ns.
        #[test]
        fn value_in_its_bucket(v in 0u64..(1 << 40)) {
            let (lo, hi) = bucket_range(bucket_of(v));
            prop_assert!(lo <= v && v <= hi);
            prop_assert!((hi - lo) as f64 <= v as f64 / 32.0);
        }

        /// The quantile is never below the exact order statistic and at most 1/32 above it.
        #[test]
        fn quantiles_bound_the_exact_ones(mut vs in proptest::collection::vec(0u64..10_000_000, 1..400), p in 0.0f64..=1.0) {
            let mut h = Histogram::new();
            for &v in &vs {
                h.record(v);
            }
            vs.sort_unstable();
            let rank = ((p * vs.len() as f64).ceil() as usize).max(1);
            let exact = vs[rank - 1];
            let q = h.quantile(p);
            prop_assert!(q >= exact, "q {} exact {}", q, exact);
            prop_assert!(q as f64 <= exact as f64 * (1.0 + 1.0 / 32.0) + 1.0, "q {} exact {}", q, exact);
            prop_assert_eq!(h.max(), *vs.last().unwrap());
            prop_assert_eq!(h.min(), vs[0]);
        }
    }

    #[test]
    fn summary_counts_cycles_and_misses() {
        let mut s = LoopStats::new();
        for k in 0..100 {
            s.record_cycle(1000 + k, 5000, u64::from(k == 50) * 2);
        }
        let sum = s.summary();
        assert_eq!(sum.cycles, 100);
        assert_eq!(sum.missed_deadlines, 2);
        assert_eq!(sum.wake_latency.max_ns, 1099);
        // 1000..1099 lies in buckets 32 ns wide: p50 within one bucket of 1049
        assert!((1049..=1049 + 32).contains(&sum.wake_latency.p50_ns), "{}", sum.wake_latency.p50_ns);
        assert_eq!(sum.cycle_time.p99_ns, 5000);
        assert!(format!("{sum}").contains("missed deadlines  2"));
    }

    #[test]
    fn empty_is_zero() {
        let h = Histogram::new();
        assert_eq!((h.quantile(0.5), h.max(), h.min(), h.count()), (0, 0, 0, 0));
    }
}
