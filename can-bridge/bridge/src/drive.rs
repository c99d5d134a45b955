//! One configured drive as the master sees it: where it is (bus, node, model joint), its unit
//! conversions, and what the master last heard from it (feedback, statusword, SDO progress).

use rmc_can::cia402::{Cia402Scaling, Controlword, DriveState, Statusword};
use rmc_can::mit::MitScaling;

use crate::sdo_script::SdoClient;

/// The protocol side of a drive.
#[derive(Debug, Clone)]
pub(crate) enum DriveKind {
    /// A CiA 402 drive in CST.
    Cia402 {
        /// Unit conversions.
        scaling: Cia402Scaling,
        /// Its SDO configuration script and progress.
        sdo: SdoClient,
    },
    /// An MIT motor.
    Mit {
        /// Unit conversions and ranges.
        scaling: MitScaling,
        /// Reply id.
        master_id: u16,
    },
}

/// The feedback of one drive: the last values received and what arrived this cycle.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Feedback {
    /// Joint position, rad.
    pub q: f64,
    /// Joint velocity, rad/s.
    pub qd: f64,
    /// Joint torque, N·m.
    pub tau: f64,
    /// Statusword (CiA 402).
    pub statusword: u16,
    /// TPDO1 received since the last cycle's computation.
    pub got_tpdo1: bool,
    /// TPDO2 received since the last cycle's computation.
    pub got_tpdo2: bool,
    /// MIT reply received since the last command.
    pub got_reply: bool,
    /// A complete feedback was received at least once.
    pub ever: bool,
    /// Consecutive cycles without complete feedback.
    pub missing: u32,
}

/// One drive.
#[derive(Debug, Clone)]
pub(crate) struct Drive {
    /// Joint name.
    pub name: String,
    /// Model joint index.
    pub joint: usize,
    /// Bus index.
    pub bus: usize,
    /// Node / motor id.
    pub node: u8,
    /// Protocol.
    pub kind: DriveKind,
    /// Feedback.
    pub fb: Feedback,
    /// Boot-up (CiA 402) or first reply (MIT) seen during booting.
    pub booted: bool,
    /// The last controlword sent.
    pub last_cw: Controlword,
    /// Warning bit 7 seen set last time.
    pub warning: bool,
    /// The drive was found in Fault at enable and is being reset (cycles in the reset).
    pub fault_reset: Option<u32>,
    /// Master cycle of the last heartbeat (CiA 402; NMT start counts as one).
    pub last_heartbeat: u64,
    /// This drive's stop is done (confirmed, or given up after the stop timeout).
    pub stopped: bool,
}

impl Drive {
    /// Whether this is a CiA 402 drive.
    pub fn is_cia402(&self) -> bool {
        matches!(self.kind, DriveKind::Cia402 { .. })
    }

    /// The CiA 402 state from the last statusword (`None` for MIT or an invalid statusword).
    pub fn state(&self) -> Option<DriveState> {
        match self.kind {
            DriveKind::Cia402 { .. } if self.fb.ever => Statusword(self.fb.statusword).state().ok(),
            _ => None,
        }
    }

    /// Whether this cycle's feedback is complete.
    pub fn fresh(&self) -> bool {
        match self.kind {
            DriveKind::Cia402 { .. } => self.fb.got_tpdo1 && self.fb.got_tpdo2,
            DriveKind::Mit { .. } => self.fb.got_reply,
        }
    }

    /// Feedback frames expected per cycle and missing now.
    pub fn frames_missing(&self) -> u64 {
        match self.kind {
            DriveKind::Cia402 { .. } => u64::from(!self.fb.got_tpdo1) + u64::from(!self.fb.got_tpdo2),
            DriveKind::Mit { .. } => u64::from(!self.fb.got_reply),
        }
    }

    /// At SYNC: forgets TPDOs that arrived since the last computation (late answers to the
    /// previous SYNC: stale now).
    pub fn clear_tpdos(&mut self) {
        self.fb.got_tpdo1 = false;
        self.fb.got_tpdo2 = false;
    }

    /// After the computation: forgets this cycle's arrivals (an MIT reply to the command about to
    /// be sent is the next cycle's feedback).
    pub fn clear_fresh(&mut self) {
        self.clear_tpdos();
        self.fb.got_reply = false;
    }
}
