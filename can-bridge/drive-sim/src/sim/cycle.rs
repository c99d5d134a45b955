//! One control period: the arm advances `Δt`, delayed frames whose time came are sent, the
//! drives sample their joints, due faults fire, the nodes run their per-cycle work; and the
//! routing of every frame a node sends through its transmit-side faults.

use embedded_can::Frame;

use super::{Delayed, DriveSim, Node};
use crate::clock::{Clock, NS_PER_MS};
use crate::error::Error;
use crate::event::{EventKind, SimEvent};
use crate::fault::{FaultKind, FaultSpec, DEFAULT_REBOOT_OFFLINE_MS};
use crate::output::{Outgoing, Output};
use crate::tx_faults::{with_dlc, Route};

impl<F: Frame + Clone> DriveSim<F> {
    pub(super) fn update_feedback(&mut self, k: usize, now_ns: u64) {
        let sample = self.sample(self.drives[k].joint);
        let d = &mut self.drives[k];
        let frozen = d.tx.frozen(now_ns);
        match &mut d.node {
            Node::Cia402(c) => c.update_feedback(sample, frozen),
            Node::Mit(m) => m.update_feedback(sample, frozen),
        }
    }

    pub(super) fn advance_cycle(&mut self, out: &mut Output<F>) -> Result<(), Error> {
        for d in &self.drives {
            self.act[d.joint] = d.node.actuation();
            self.braked[d.joint] = d.node.braked();
        }
        self.arm.advance(self.dt, &self.act, &self.braked)?;
        self.cycles += 1;
        let clock = self.clock();
        self.delayed.retain(|x| {
            if x.at_ns <= clock.now_ns {
                out.frames.push(Outgoing { bus: x.bus, frame: x.frame.clone() });
                false
            } else {
                true
            }
        });
        for k in 0..self.drives.len() {
            self.update_feedback(k, clock.now_ns);
        }
        self.fire_faults(clock, out);
        for k in 0..self.drives.len() {
            match &mut self.drives[k].node {
                Node::Cia402(c) => c.on_cycle(clock, self.period_ns, &mut self.scratch),
                Node::Mit(m) => m.on_cycle(self.period_ns, clock.now_ns, &mut self.scratch),
            }
            self.route(k, out);
        }
        Ok(())
    }

    pub(super) fn fire_faults(&mut self, clock: Clock, out: &mut Output<F>) {
        for f in 0..self.faults.len() {
            let s = self.faults[f];
            if s.fired || s.at_ns > clock.now_ns {
                continue;
            }
            self.faults[f].fired = true;
            for k in 0..self.drives.len() {
                if self.drives[k].node.node_id() != s.spec.node {
                    continue;
                }
                self.apply_fault(k, s.spec, clock);
                self.route(k, out);
            }
        }
    }

    fn apply_fault(&mut self, k: usize, spec: FaultSpec, clock: Clock) {
        let o = &mut self.scratch;
        let d = &mut self.drives[k];
        if d.tx.apply(spec.kind, clock.now_ns) {
            o.ev.push(EventKind::FaultInjected { spec });
            return;
        }
        match (spec.kind, &mut d.node) {
            (FaultKind::Emcy { code }, Node::Cia402(c)) => {
                o.ev.push(EventKind::FaultInjected { spec });
                c.inject_emcy(code, clock, o);
            }
            (FaultKind::Emcy { .. }, Node::Mit(_)) => {
                o.ev.push(EventKind::FaultIgnored { spec, reason: "EMCY needs a CiA 402 node" })
            }
            (FaultKind::Reboot { offline_ms }, node) => {
                o.ev.push(EventKind::FaultInjected { spec });
                let ns = u64::from(offline_ms.unwrap_or(DEFAULT_REBOOT_OFFLINE_MS)) * NS_PER_MS;
                match node {
                    Node::Cia402(c) => c.reboot(ns, clock, o),
                    Node::Mit(m) => m.reboot(clock.now_ns, ns, o),
                }
            }
            _ => {}
        }
    }

    /// Sends drive `k`'s scratch frames through its transmit faults and its events to `out`.
    pub(super) fn route(&mut self, k: usize, out: &mut Output<F>) {
        let now = self.now_ns();
        let t_s = self.time_s();
        let d = &mut self.drives[k];
        for tx in self.scratch.tx.drain(..) {
            let r = d.tx.route(now);
            if r == Route::Drop {
                continue;
            }
            let frame = match (tx.feedback, tx.feedback.then(|| d.tx.take_wrong_dlc()).flatten()) {
                (true, Some(dlc)) => with_dlc(&tx.frame, dlc).unwrap_or(tx.frame),
                _ => tx.frame,
            };
            match r {
                Route::Send => out.frames.push(Outgoing { bus: d.bus, frame }),
                Route::Delay(at_ns) => self.delayed.push(Delayed { at_ns, bus: d.bus, frame }),
                Route::Drop => {}
            }
        }
        for kind in self.scratch.ev.drain(..) {
            out.events.push(SimEvent {
                t_s,
                bus: d.bus,
                interface: self.interfaces[d.bus].clone(),
                node: d.node.node_id(),
                joint: d.name.clone(),
                kind,
            });
        }
    }
}
