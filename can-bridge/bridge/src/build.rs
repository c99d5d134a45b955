//! Building a [`Master`](crate::Master): the checks of what it is given beyond the
//! configuration's own validation (controller size and rate, trajectory size), one [`Drive`] per
//! configured joint (refusing an MIT joint without a usable command timeout), and the lookup
//! tables that route a received frame to its drive without searching.

use rmc_can::cia402::Controlword;
use rmc_can::config::{JointConfig, JointProtocol};
use rmc_can::BridgeConfig;
use rmc_core::control::Controller;

use crate::drive::{Drive, DriveKind, Feedback};
use crate::error::BridgeError;
use crate::options::Reference;
use crate::sdo_script::SdoClient;

/// The controller and the reference fit an arm of `n` joints at the configuration's rate.
pub(crate) fn check_core(
    config: &BridgeConfig,
    n: usize,
    controller: &Controller,
    reference: &Reference,
) -> Result<(), BridgeError> {
    let size = |what, actual| BridgeError::Core { source: rmc_core::Error::SizeMismatch { what, expected: n, actual } };
    if controller.model().nv() != n {
        return Err(size("controller joints", controller.model().nv()));
    }
    if (controller.period() - 1.0 / f64::from(config.master.rate_hz)).abs() > 1e-9 * controller.period() {
        return Err(BridgeError::Option {
            name: "controller rate",
            value: 1.0 / controller.period(),
            reason: "must equal [master] rate_hz (build the controller at the bridge's rate)",
        });
    }
    if let Reference::Trajectory { trajectory, tolerance } = reference {
        if trajectory.n() != n {
            return Err(size("trajectory joints", trajectory.n()));
        }
        if !(tolerance.is_finite() && *tolerance >= 0.0) {
            return Err(BridgeError::Option {
                name: "trajectory tolerance",
                value: *tolerance,
                reason: "must be >= 0",
            });
        }
    }
    Ok(())
}

/// The drive of joint `j`: its model joint among `names`, its bus among `interfaces`, its
/// protocol side.
pub(crate) fn build_drive(
    j: &JointConfig,
    names: &[String],
    interfaces: &[&str],
    config: &BridgeConfig,
) -> Result<Drive, BridgeError> {
    let refuse = |reason: String| BridgeError::Joint { joint: j.name.clone(), reason };
    let joint =
        names.iter().position(|m| m == &j.name).ok_or_else(|| refuse("not a movable joint of the model".into()))?;
    let bus = interfaces
        .iter()
        .position(|i| *i == j.bus)
        .ok_or_else(|| refuse(format!("bus `{}` is not declared", j.bus)))?;
    let kind = match j.protocol {
        JointProtocol::Cia402(_) => {
            let scaling = j.cia402_scaling().ok_or_else(|| refuse("no CiA 402 scaling".into()))?;
            DriveKind::Cia402 { sdo: SdoClient::new(j.node_id, &scaling, config), scaling }
        }
        JointProtocol::Mit(p) => {
            let Some(timeout_ms) = p.command_timeout_ms else {
                return Err(refuse(
                    "an MIT joint needs `command_timeout_ms` (the motor's own command timeout: MIT motors have no \
                     heartbeat consumer, so it is what stops them if the bridge dies)"
                        .into(),
                ));
            };
            if u64::from(timeout_ms) * 1_000_000 < 2 * config.master.period_ns() {
                return Err(refuse(format!(
                    "`command_timeout_ms` = {timeout_ms} is shorter than two control periods: the motor would time \
                     out between commands"
                )));
            }
            let scaling = j.mit_scaling().ok_or_else(|| refuse("invalid MIT ranges".into()))?;
            DriveKind::Mit { scaling, master_id: p.master_id }
        }
    };
    Ok(Drive {
        name: j.name.clone(),
        joint,
        bus,
        node: j.node_id,
        kind,
        fb: Feedback::default(),
        booted: false,
        last_cw: Controlword(0),
        warning: false,
        fault_reset: None,
        last_heartbeat: 0,
        stopped: false,
    })
}

/// Frame routing: per bus the drive of each node id, the MIT reply ids, whether a CiA 402 drive
/// is there (SYNC, NMT, heartbeat go to those buses); per model joint its drive.
pub(crate) struct BusTables {
    /// `lookup[bus][node]`.
    pub lookup: Vec<Vec<Option<usize>>>,
    /// MIT master (reply) ids per bus.
    pub mit_ids: Vec<Vec<u16>>,
    /// Whether a CiA 402 drive is on the bus.
    pub cia_bus: Vec<bool>,
    /// The drive of each model joint.
    pub of_joint: Vec<usize>,
}

impl BusTables {
    /// The tables of `drives` on `buses` buses for `n` model joints.
    pub fn new(buses: usize, n: usize, drives: &[Drive]) -> Self {
        let mut t = Self {
            lookup: vec![vec![None; 128]; buses],
            mit_ids: vec![Vec::new(); buses],
            cia_bus: vec![false; buses],
            of_joint: vec![usize::MAX; n],
        };
        for (k, d) in drives.iter().enumerate() {
            t.lookup[d.bus][usize::from(d.node & 0x7F)] = Some(k);
            t.of_joint[d.joint] = k;
            match d.kind {
                DriveKind::Cia402 { .. } => t.cia_bus[d.bus] = true,
                DriveKind::Mit { master_id, .. } => {
                    if !t.mit_ids[d.bus].contains(&master_id) {
                        t.mit_ids[d.bus].push(master_id);
                    }
                }
            }
        }
        t
    }
}
