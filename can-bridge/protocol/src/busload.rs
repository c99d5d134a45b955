//! Bus load of classic CAN with 11-bit identifiers: the frame math. Planning a configuration
//! with it is [`BridgeConfig::bus_loads`](crate::BridgeConfig::bus_loads) /
//! [`check_bus_load`](crate::BridgeConfig::check_bus_load), beside its validation.
//!
//! A data frame with `n` data bytes has `44 + 8n` bits (SOF, id, RTR, IDE, r0, DLC, data, CRC,
//! CRC delimiter, ACK slot + delimiter, EOF) plus 3 bits of interframe space. Bit stuffing
//! applies to the `34 + 8n` bits from SOF to the end of the CRC; in the worst case it adds
//! `⌊(34 + 8n − 1) / 4⌋` stuff bits (Davis et al., "Controller Area Network (CAN) schedulability
//! analysis", Real-Time Systems 35, 2007, eq. 2). So a frame costs
//!
//! ```text
//! bits(n) = 44 + 8n + 3 [+ ⌊(33 + 8n) / 4⌋ worst case]      n = 0: 47 / 55,  4: 79 / 95,  8: 111 / 135
//! ```
//!
//! Per control cycle a bus carries: CiA 402 — SYNC (DLC 0) once, and per joint RPDO1 (4),
//! TPDO1 (4), TPDO2 (8); MIT — per joint command (8) and reply (counted with DLC 8, the largest
//! any model sends). Heartbeats (DLC 1) are amortised over their periods ([`Heartbeats`]): the
//! master's over `[master] heartbeat_ms` (one per bus with a CiA 402 drive), each CiA 402
//! drive's over `drive_heartbeat_ms` (its 0x1017). Six CiA 402 joints at 1 kHz need 1.661
//! Mbit/s nominal and 2.005 Mbit/s worst case, so a 1 Mbit/s bus at an 80 % limit carries two.
//! Heartbeats are small beside that: two drives and the master at 100 ms are 3 · 65 bit / 0.1 s
//! = 1.95 kbit/s worst case (0.2 % of 1 Mbit/s); drives beating every 10 ms, 13.65 kbit/s.

/// Default limit on the worst-case load of a bus, fraction of its bitrate.
pub const DEFAULT_LIMIT: f64 = 0.8;
/// DLC used for MIT replies in the plan.
pub const MIT_REPLY_DLC: u8 = 8;

/// Whether stuff bits are counted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Stuffing {
    /// No stuff bits (the best case).
    None,
    /// The worst-case number of stuff bits.
    WorstCase,
}

/// Bits on the wire of one classic data frame with an 11-bit id and `dlc` (≤ 8) data bytes,
/// including 3 bits of interframe space.
#[must_use]
pub const fn frame_bits(dlc: u8, stuffing: Stuffing) -> u32 {
    let n = if dlc > 8 { 8 } else { dlc as u32 };
    let fixed = 44 + 8 * n;
    let stuff = match stuffing {
        Stuffing::None => 0,
        Stuffing::WorstCase => (34 + 8 * n - 1) / 4,
    };
    fixed + stuff + 3
}

/// Bits per cycle of one CiA 402 joint (RPDO1 + TPDO1 + TPDO2).
#[must_use]
pub const fn cia402_joint_bits(stuffing: Stuffing) -> u32 {
    frame_bits(4, stuffing) + frame_bits(4, stuffing) + frame_bits(8, stuffing)
}

/// Bits per cycle of one MIT joint (command + reply).
#[must_use]
pub const fn mit_joint_bits(stuffing: Stuffing) -> u32 {
    frame_bits(8, stuffing) + frame_bits(MIT_REPLY_DLC, stuffing)
}

/// Cyclic bits per cycle of a bus with `cia402` and `mit` joints (SYNC only with CiA 402).
#[must_use]
pub const fn cycle_bits(cia402: u32, mit: u32, stuffing: Stuffing) -> u32 {
    let sync = if cia402 > 0 { frame_bits(0, stuffing) } else { 0 };
    sync + cia402 * cia402_joint_bits(stuffing) + mit * mit_joint_bits(stuffing)
}

/// The heartbeat periods of a configuration, ms (0 = that heartbeat is not produced).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Heartbeats {
    /// The master's heartbeat period (`[master] heartbeat_ms`), ms: one frame per bus that has a
    /// CiA 402 drive.
    pub master_ms: u16,
    /// Each CiA 402 drive's heartbeat period (`[master] drive_heartbeat_ms`, its 0x1017), ms.
    pub drive_ms: u16,
}

impl Heartbeats {
    /// The master and the drives beating with the same period `ms`.
    #[must_use]
    pub const fn same(ms: u16) -> Self {
        Self { master_ms: ms, drive_ms: ms }
    }
}

/// Amortised heartbeat traffic, bit/s: one DLC-1 frame of the master every `hb.master_ms` and
/// one per CiA 402 drive every `hb.drive_ms` (none on a bus without a CiA 402 drive).
#[must_use]
pub fn heartbeat_bits_per_s(cia402: u32, hb: Heartbeats, stuffing: Stuffing) -> f64 {
    if cia402 == 0 {
        return 0.0;
    }
    let bits = f64::from(frame_bits(1, stuffing));
    let per_s = |frames: u32, ms: u16| if ms == 0 { 0.0 } else { f64::from(frames) * bits * 1000.0 / f64::from(ms) };
    per_s(1, hb.master_ms) + per_s(cia402, hb.drive_ms)
}

/// Worst-case load of a bus, fraction of `bitrate`.
#[must_use]
pub fn load(cia402: u32, mit: u32, rate_hz: u32, hb: Heartbeats, bitrate: u32) -> f64 {
    let s = Stuffing::WorstCase;
    let bps = f64::from(cycle_bits(cia402, mit, s)) * f64::from(rate_hz) + heartbeat_bits_per_s(cia402, hb, s);
    bps / f64::from(bitrate)
}

/// How many joints of one protocol (no others) fit on a bus within `limit`.
#[must_use]
pub fn max_joints(cia402: bool, rate_hz: u32, hb: Heartbeats, bitrate: u32, limit: f64) -> u32 {
    let mut n = 0;
    while n < 127 {
        let next = if cia402 { load(n + 1, 0, rate_hz, hb, bitrate) } else { load(0, n + 1, rate_hz, hb, bitrate) };
        if next > limit {
            break;
        }
        n += 1;
    }
    n
}

/// The plan of one bus.
#[derive(Debug, Clone, PartialEq)]
pub struct BusLoad {
    /// Interface.
    pub interface: String,
    /// Bitrate, bit/s.
    pub bitrate: u32,
    /// Cycle rate, Hz.
    pub rate_hz: u32,
    /// CiA 402 joints on the bus.
    pub cia402_joints: u32,
    /// MIT joints on the bus.
    pub mit_joints: u32,
    /// The heartbeat periods counted.
    pub heartbeats: Heartbeats,
    /// Cyclic bits per cycle without stuff bits.
    pub cycle_bits_nominal: u32,
    /// Cyclic bits per cycle with worst-case stuffing.
    pub cycle_bits_worst: u32,
    /// Total traffic without stuff bits (cyclic + heartbeats), bit/s.
    pub bits_per_s_nominal: f64,
    /// Total traffic with worst-case stuffing, bit/s.
    pub bits_per_s_worst: f64,
}

impl BusLoad {
    /// The plan of bus `interface` at `bitrate` bit/s carrying `cia402` CiA 402 and `mit` MIT
    /// joints at `rate_hz`, with the heartbeats `hb`.
    #[must_use]
    pub fn new(interface: &str, bitrate: u32, rate_hz: u32, hb: Heartbeats, cia402: u32, mit: u32) -> Self {
        let nominal = cycle_bits(cia402, mit, Stuffing::None);
        let worst = cycle_bits(cia402, mit, Stuffing::WorstCase);
        Self {
            interface: interface.to_string(),
            bitrate,
            rate_hz,
            cia402_joints: cia402,
            mit_joints: mit,
            heartbeats: hb,
            cycle_bits_nominal: nominal,
            cycle_bits_worst: worst,
            bits_per_s_nominal: f64::from(nominal) * f64::from(rate_hz)
                + heartbeat_bits_per_s(cia402, hb, Stuffing::None),
            bits_per_s_worst: f64::from(worst) * f64::from(rate_hz)
                + heartbeat_bits_per_s(cia402, hb, Stuffing::WorstCase),
        }
    }

    /// Worst-case load, fraction of the bitrate.
    #[must_use]
    pub fn load(&self) -> f64 {
        self.bits_per_s_worst / f64::from(self.bitrate)
    }

    /// Nominal load (no stuff bits), fraction of the bitrate.
    #[must_use]
    pub fn load_nominal(&self) -> f64 {
        self.bits_per_s_nominal / f64::from(self.bitrate)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_bit_counts() {
        assert_eq!(frame_bits(0, Stuffing::None), 47);
        assert_eq!(frame_bits(0, Stuffing::WorstCase), 55);
        assert_eq!(frame_bits(4, Stuffing::None), 79);
        assert_eq!(frame_bits(4, Stuffing::WorstCase), 95);
        assert_eq!(frame_bits(8, Stuffing::None), 111);
        assert_eq!(frame_bits(8, Stuffing::WorstCase), 135);
        assert_eq!(frame_bits(1, Stuffing::WorstCase), 65);
    }

    #[test]
    fn six_cia402_joints_at_1khz() {
        let nominal = f64::from(cycle_bits(6, 0, Stuffing::None)) * 1000.0;
        let worst = f64::from(cycle_bits(6, 0, Stuffing::WorstCase)) * 1000.0;
        assert_eq!(nominal, 1_661_000.0);
        assert_eq!(worst, 2_005_000.0);
        assert!((nominal / 1e6 - 1.7).abs() < 0.05, "≈ 1.7 Mbit/s");
        assert!((worst / 1e6 - 2.0).abs() < 0.05, "≈ 2.0 Mbit/s");
    }

    #[test]
    fn one_mbit_bus_carries_two_cia402_joints_at_1khz() {
        let hb = Heartbeats::same(100);
        assert_eq!(max_joints(true, 1000, hb, 1_000_000, 0.8), 2);
        assert!(load(2, 0, 1000, hb, 1_000_000) <= 0.8);
        assert!(load(3, 0, 1000, hb, 1_000_000) > 0.8);
        // MIT: 270 bits per joint and cycle.
        assert_eq!(max_joints(false, 1000, hb, 1_000_000, 0.8), 2);
        // at 500 Hz four CiA 402 joints fit.
        assert_eq!(max_joints(true, 500, hb, 1_000_000, 0.8), 4);
    }

    #[test]
    fn master_and_drive_heartbeats_are_counted_with_their_own_periods() {
        let bits = f64::from(frame_bits(1, Stuffing::WorstCase)); // 65
                                                                  // The worked numbers of the module doc (exact: integer bits over whole ms).
        assert_eq!(heartbeat_bits_per_s(2, Heartbeats::same(100), Stuffing::WorstCase), 1950.0);
        let fast_drives = Heartbeats { master_ms: 100, drive_ms: 10 };
        assert_eq!(heartbeat_bits_per_s(2, fast_drives, Stuffing::WorstCase), 13_650.0);
        // Swapping the periods moves the n-fold term to the other period.
        let fast_master = Heartbeats { master_ms: 10, drive_ms: 100 };
        assert_eq!(heartbeat_bits_per_s(2, fast_master, Stuffing::WorstCase), bits * (100.0 + 20.0));
        // For any n and periods: the sum of the two (within f64 rounding, 1e-9 relative), 0 for
        // a period of 0 and on a bus without CiA 402 drives (no heartbeats there).
        for n in [1u32, 2, 7] {
            for (m, d) in [(1u16, 1u16), (100, 10), (10, 100), (0, 50), (50, 0), (1000, 3)] {
                let hb = Heartbeats { master_ms: m, drive_ms: d };
                let per = |ms: u16| if ms == 0 { 0.0 } else { 1000.0 / f64::from(ms) };
                let want = bits * (per(m) + f64::from(n) * per(d));
                let got = heartbeat_bits_per_s(n, hb, Stuffing::WorstCase);
                assert!((got - want).abs() <= 1e-9 * want.max(1.0), "{n} {hb:?}: {got} vs {want}");
                assert_eq!(heartbeat_bits_per_s(0, hb, Stuffing::WorstCase), 0.0);
            }
        }
        // The load grows with the drives' heartbeat rate, not only the master's.
        assert!(load(2, 0, 1000, fast_drives, 1_000_000) > load(2, 0, 1000, fast_master, 1_000_000));
    }
}
