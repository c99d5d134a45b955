//! Frames in: NMT, SYNC (which may end a cycle), RPDO1 (on whatever COB-ID a drive has), SDO requests, heartbeats, MIT frames
//! (whose rounds end a cycle while no SYNC runs), and wall-clock idle time.

use std::time::Duration;

use embedded_can::Frame;
use rmc_can::cia402::{nmt, sdo, Nmt, Sync};
use rmc_can::frame::standard_id;

use super::{DriveSim, Node};
use crate::error::Error;
use crate::output::Output;

impl<F: Frame + Clone> DriveSim<F> {
    /// Starts the simulation at t = 0: faults due at 0 fire, then every CiA 402 drive sends
    /// its boot-up frame. Called by the first [`DriveSim::handle`] if not before; later calls
    /// do nothing.
    pub fn start(&mut self, out: &mut Output<F>) {
        if self.started {
            return;
        }
        self.started = true;
        let clock = self.clock();
        for k in 0..self.drives.len() {
            self.update_feedback(k, clock.now_ns);
        }
        self.fire_faults(clock, out);
        for k in 0..self.drives.len() {
            if let Node::Cia402(c) = &mut self.drives[k].node {
                c.boot(&mut self.scratch);
            }
            self.route(k, out);
        }
    }

    /// Handles one frame received on bus `bus`. Frames that are not for a simulated node, or do
    /// not decode, are ignored. Errors only if the plant fails.
    pub fn handle(&mut self, bus: usize, frame: &F, out: &mut Output<F>) -> Result<(), Error> {
        self.start(out);
        if bus >= self.interfaces.len() {
            self.ignored += 1;
            return Ok(());
        }
        let Ok(id) = standard_id(frame) else {
            self.ignored += 1;
            return Ok(());
        };
        match id {
            nmt::NMT_ID => self.on_nmt(bus, frame, out),
            nmt::SYNC_ID => return self.on_sync(bus, frame, out),
            1..=0x7F => match self.lookup[bus][usize::from(id)] {
                Some(k) if matches!(self.drives[k].node, Node::Mit(_)) => return self.on_mit(k, frame, out),
                _ => self.ignored += 1,
            },
            _ => {
                let node = (id & 0x7F) as u8;
                let base = id & 0x780;
                let cia =
                    self.lookup[bus][usize::from(node)].filter(|&k| matches!(self.drives[k].node, Node::Cia402(_)));
                let clock = self.clock();
                match (base, cia) {
                    (sdo::REQUEST_BASE, Some(k)) => {
                        let used = match &mut self.drives[k].node {
                            Node::Cia402(c) => c.on_sdo(frame, clock, &mut self.scratch),
                            Node::Mit(_) => false,
                        };
                        self.ignored += u64::from(!used);
                        self.route(k, out);
                    }
                    (nmt::HEARTBEAT_BASE, _) if node != 0 && frame.data().len() == 1 => {
                        for i in 0..self.on_bus[bus].len() {
                            let k = self.on_bus[bus][i];
                            if let Node::Cia402(c) = &mut self.drives[k].node {
                                c.on_heartbeat(node, clock, &mut self.scratch);
                            }
                            self.route(k, out);
                        }
                    }
                    _ => self.on_rpdo(bus, id, frame),
                }
            }
        }
        Ok(())
    }

    /// Wall-clock time `elapsed` passed without control cycles: runs what a real drive runs on
    /// its own clock — the CiA 402 heartbeat producers and consumers and the MIT command
    /// timeouts — and nothing else (simulated time stands still; see the crate documentation,
    /// "Time").
    pub fn idle(&mut self, elapsed: Duration, out: &mut Output<F>) {
        self.start(out);
        let ns = u64::try_from(elapsed.as_nanos()).unwrap_or(u64::MAX);
        let clock = self.clock();
        for k in 0..self.drives.len() {
            match &mut self.drives[k].node {
                Node::Cia402(c) => c.on_idle(ns, clock, &mut self.scratch),
                Node::Mit(m) => m.on_idle(self.period_ns, ns, &mut self.scratch),
            }
            self.route(k, out);
        }
    }

    /// A frame on a COB-ID some drive of `bus` receives its RPDO1 on (counted as ignored if
    /// none does, or the drive does not use it: not operational, wrong length).
    fn on_rpdo(&mut self, bus: usize, id: u16, frame: &F) {
        let mut used = false;
        for i in 0..self.on_bus[bus].len() {
            let k = self.on_bus[bus][i];
            if let Node::Cia402(c) = &mut self.drives[k].node {
                if c.rpdo_cob_id() == Some(id) {
                    used |= c.on_rpdo(frame);
                }
            }
        }
        self.ignored += u64::from(!used);
    }

    fn on_nmt(&mut self, bus: usize, frame: &F, out: &mut Output<F>) {
        let Ok(cmd) = Nmt::decode(frame) else {
            self.ignored += 1;
            return;
        };
        let clock = self.clock();
        for i in 0..self.on_bus[bus].len() {
            let k = self.on_bus[bus][i];
            if let Node::Cia402(c) = &mut self.drives[k].node {
                if cmd.addresses(c.node_id) {
                    c.on_nmt(cmd.command, clock, &mut self.scratch);
                }
            }
            self.route(k, out);
        }
    }

    fn on_sync(&mut self, bus: usize, frame: &F, out: &mut Output<F>) -> Result<(), Error> {
        if Sync::decode(frame).is_err() {
            self.ignored += 1;
            return Ok(());
        }
        if !self.sync_mode {
            // From now on SYNC drives the cycles; the cycles of MIT rounds so far count as done.
            self.sync_mode = true;
            self.round.iter_mut().for_each(|r| *r = false);
            let n = self.cycles;
            self.bus_syncs.iter_mut().for_each(|s| *s = n);
        }
        self.bus_syncs[bus] += 1;
        if self.bus_syncs[bus] > self.cycles {
            self.advance_cycle(out)?;
        }
        let clock = self.clock();
        for i in 0..self.on_bus[bus].len() {
            let k = self.on_bus[bus][i];
            if let Node::Cia402(c) = &mut self.drives[k].node {
                c.on_sync(clock, &mut self.scratch);
            }
            self.route(k, out);
        }
        Ok(())
    }

    fn on_mit(&mut self, k: usize, frame: &F, out: &mut Output<F>) -> Result<(), Error> {
        if frame.data().len() != 8 {
            self.ignored += 1;
            return Ok(());
        }
        if !self.sync_mode && self.round[k] {
            self.advance_cycle(out)?;
            self.round.iter_mut().for_each(|r| *r = false);
        }
        if let Node::Mit(m) = &mut self.drives[k].node {
            m.on_frame(frame, &mut self.scratch);
        }
        self.route(k, out);
        if !self.sync_mode {
            self.round[k] = true;
            let complete = self.drives.iter().zip(&self.round).all(|(d, &r)| r || !matches!(d.node, Node::Mit(_)));
            if complete {
                self.advance_cycle(out)?;
                self.round.iter_mut().for_each(|r| *r = false);
            }
        }
        Ok(())
    }
}
