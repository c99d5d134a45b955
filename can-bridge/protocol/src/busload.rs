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
//! any model sends). Heartbeats (DLC 1) of each CiA 402 drive and of the master are amortised
//! over `heartbeat_ms`. Six CiA 402 joints at 1 kHz need 1.661 Mbit/s nominal and 2.005 Mbit/s
//! worst case, so a 1 Mbit/s bus at an 80 % limit carries two.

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

/// Amortised heartbeat traffic, bit/s: one DLC-1 frame per CiA 402 drive and one of the master
/// (if there is a CiA 402 drive) every `heartbeat_ms`.
#[must_use]
pub fn heartbeat_bits_per_s(cia402: u32, heartbeat_ms: u16, stuffing: Stuffing) -> f64 {
    if cia402 == 0 || heartbeat_ms == 0 {
        return 0.0;
    }
    f64::from((cia402 + 1) * frame_bits(1, stuffing)) * 1000.0 / f64::from(heartbeat_ms)
}

/// Worst-case load of a bus, fraction of `bitrate`.
#[must_use]
pub fn load(cia402: u32, mit: u32, rate_hz: u32, heartbeat_ms: u16, bitrate: u32) -> f64 {
    let s = Stuffing::WorstCase;
    let bps =
        f64::from(cycle_bits(cia402, mit, s)) * f64::from(rate_hz) + heartbeat_bits_per_s(cia402, heartbeat_ms, s);
    bps / f64::from(bitrate)
}

/// How many joints of one protocol (no others) fit on a bus within `limit`.
#[must_use]
pub fn max_joints(cia402: bool, rate_hz: u32, heartbeat_ms: u16, bitrate: u32, limit: f64) -> u32 {
    let mut n = 0;
    while n < 127 {
        let next = if cia402 {
            load(n + 1, 0, rate_hz, heartbeat_ms, bitrate)
        } else {
            load(0, n + 1, rate_hz, heartbeat_ms, bitrate)
        };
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
    /// joints at `rate_hz`, with heartbeats every `heartbeat_ms`.
    #[must_use]
    pub fn new(interface: &str, bitrate: u32, rate_hz: u32, heartbeat_ms: u16, cia402: u32, mit: u32) -> Self {
        let nominal = cycle_bits(cia402, mit, Stuffing::None);
        let worst = cycle_bits(cia402, mit, Stuffing::WorstCase);
        Self {
            interface: interface.to_string(),
            bitrate,
            rate_hz,
            cia402_joints: cia402,
            mit_joints: mit,
            cycle_bits_nominal: nominal,
            cycle_bits_worst: worst,
            bits_per_s_nominal: f64::from(nominal) * f64::from(rate_hz)
                + heartbeat_bits_per_s(cia402, heartbeat_ms, Stuffing::None),
            bits_per_s_worst: f64::from(worst) * f64::from(rate_hz)
                + heartbeat_bits_per_s(cia402, heartbeat_ms, Stuffing::WorstCase),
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
        assert_eq!(max_joints(true, 1000, 100, 1_000_000, 0.8), 2);
        assert!(load(2, 0, 1000, 100, 1_000_000) <= 0.8);
        assert!(load(3, 0, 1000, 100, 1_000_000) > 0.8);
        // MIT: 270 bits per joint and cycle.
        assert_eq!(max_joints(false, 1000, 100, 1_000_000, 0.8), 2);
        // at 500 Hz four CiA 402 joints fit.
        assert_eq!(max_joints(true, 500, 100, 1_000_000, 0.8), 4);
    }
}
