//! Frames out: RPDO1 (controlword + target torque), MIT commands and special frames, NMT, SYNC
//! and the master heartbeat — each encoded with `rmc-can`'s codecs into the caller's sink, a
//! frame that cannot be encoded or queued counted as not sent; and the gravity torque `ĝ(q)` of
//! the controller's model that enabling and stopping command.
//!
//! Real-time: allocation-free.

use rmc_can::cia402::{Controlword, Heartbeat, Nmt, NmtCommand, NodeState, Rpdo1, Sync};
use rmc_can::mit::MitSpecial;
use rmc_can::{ClassicFrame, CodecError};

use crate::drive::DriveKind;
use crate::master::Master;
use crate::sink::FrameSink;

impl Master {
    pub(crate) fn push(&mut self, bus: usize, frame: Result<ClassicFrame, CodecError>, out: &mut impl FrameSink) {
        match frame {
            Ok(f) if out.push(bus, f) => {}
            _ => self.counters.not_sent += 1,
        }
    }

    /// RPDO1 of CiA 402 drive `k`: controlword `cw`, target torque `tau` (N·m, joint side; a
    /// non-finite value is sent as 0 — the safety layer never hands one over).
    pub(crate) fn send_rpdo(&mut self, k: usize, cw: Controlword, tau: f64, out: &mut impl FrameSink) {
        let d = &self.drives[k];
        let DriveKind::Cia402 { scaling, .. } = &d.kind else { return };
        let target_torque = scaling.torque_to_permille(if tau.is_finite() { tau } else { 0.0 }).unwrap_or(0);
        let frame = Rpdo1 { controlword: cw, target_torque }.encode(d.node);
        let bus = d.bus;
        self.drives[k].last_cw = cw;
        self.push(bus, frame, out);
    }

    /// The MIT command of motor `k` for joint set-points (`q`, `q̇`, `kp`, `kd`, `τ_ff`, joint
    /// side).
    pub(crate) fn send_mit(&mut self, k: usize, set: MitSet, out: &mut impl FrameSink) {
        let d = &self.drives[k];
        let DriveKind::Mit { scaling, .. } = &d.kind else { return };
        let tau = if set.tau.is_finite() { set.tau } else { 0.0 };
        let frame = scaling
            .command(set.q, set.qd, set.kp, set.kd, tau)
            .and_then(|c| c.encode::<ClassicFrame>(d.node, &scaling.ranges));
        let bus = d.bus;
        self.push(bus, frame, out);
    }

    /// An MIT special frame (enter / exit motor mode) to motor `k`.
    pub(crate) fn send_mit_special(&mut self, k: usize, special: MitSpecial, out: &mut impl FrameSink) {
        let d = &self.drives[k];
        let frame = special.encode(d.node);
        let bus = d.bus;
        self.push(bus, frame, out);
    }

    /// An NMT command to every node (node id 0) on every bus with a CiA 402 drive.
    pub(crate) fn send_nmt_all(&mut self, command: NmtCommand, out: &mut impl FrameSink) {
        for b in 0..self.buses {
            if self.cia_bus[b] {
                self.push(b, Nmt { command, node_id: 0 }.encode(), out);
            }
        }
    }

    /// SYNC (no counter) on every bus with a CiA 402 drive.
    pub(crate) fn send_sync(&mut self, out: &mut impl FrameSink) {
        for b in 0..self.buses {
            if self.cia_bus[b] {
                self.push(b, Sync { counter: None }.encode(), out);
            }
        }
    }

    /// The master's heartbeat (0x700 + node id, operational) on every bus with a CiA 402 drive.
    pub(crate) fn send_heartbeat(&mut self, out: &mut impl FrameSink) {
        let hb = Heartbeat { node_id: self.master_node, state: NodeState::Operational };
        for b in 0..self.buses {
            if self.cia_bus[b] {
                self.push(b, hb.encode(), out);
            }
        }
    }

    /// `tau_hold = clamp(ĝ(q) − d·q̇)` of the controller's model at the current measured state,
    /// with `d` = `damping` (0: the bare gravity torque). On a model error (never with finite
    /// `q`) the last value is kept.
    pub(crate) fn hold_torque(&mut self, damping: f64) {
        if let Ok(g) = rmc_core::gravity(&self.gravity_model, &mut self.ws, &self.q) {
            for i in 0..self.n {
                let t = g[i] - damping * self.qd[i];
                if t.is_finite() {
                    self.tau_hold[i] = t.clamp(-self.tau_max[i], self.tau_max[i]);
                }
            }
        }
    }

    /// Sends the hold command to drive `k` (CiA 402: controlword `cw` with `tau_hold`; MIT:
    /// `kp = 0`, `kd = stop_damping`, `τ_ff = ĝ`, i.e. `tau_hold` computed without damping).
    pub(crate) fn send_hold(&mut self, k: usize, cw: Controlword, out: &mut impl FrameSink) {
        let j = self.drives[k].joint;
        if self.drives[k].is_cia402() {
            self.send_rpdo(k, cw, self.tau_hold[j], out);
        } else {
            // the motor's own damping replaces the −d q̇ term
            let tau = self.tau_hold[j] + self.opts.stop_damping * self.qd[j];
            let tau = tau.clamp(-self.tau_max[j], self.tau_max[j]);
            let set = MitSet { q: 0.0, qd: 0.0, kp: 0.0, kd: self.opts.stop_damping, tau };
            self.send_mit(k, set, out);
        }
    }
}

/// Joint-side set-points of one MIT command.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct MitSet {
    /// Position set-point, rad.
    pub q: f64,
    /// Velocity set-point, rad/s.
    pub qd: f64,
    /// Stiffness, N·m/rad.
    pub kp: f64,
    /// Damping, N·m·s/rad.
    pub kd: f64,
    /// Feed-forward torque, N·m.
    pub tau: f64,
}
