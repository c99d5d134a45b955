//! FMU states (get/set/free/serialize/deserialize), fmi2Reset and independent instances, through the
//! exported C functions.

mod common;

use common::{Arm, Fmu, Resources};
use rmc_core::control::LawKind;
use rmc_fmu::ffi::types::Fmi2Status;
use rmc_fmu::settings::{FmuKind, TrajectorySource};

struct Loop {
    cres: Resources,
    pres: Resources,
    ctrl: Fmu,
    plant: Fmu,
    t: f64,
}

const H: f64 = 1e-3;

impl Loop {
    fn new(law: LawKind, arm: Arm) -> Self {
        let cres = Resources::new(FmuKind::Controller, arm, |s| {
            s.controller.law = law.name().into();
            s.controller.trajectory = TrajectorySource::Quintic;
            s.controller.model_error = 0.2;
        });
        let pres = Resources::new(FmuKind::Plant, arm, |s| s.plant.payload = 0.5);
        let (ctrl, plant) = (Fmu::new(&cres, "c"), Fmu::new(&pres, "p"));
        Self { cres, pres, ctrl, plant, t: 0.0 }
    }

    fn init(&mut self) {
        self.ctrl.init(0.0, None);
        self.plant.init(0.0, None);
    }

    /// `k` closed-loop ticks; the torques, bit patterns.
    fn run(&mut self, k: usize) -> Vec<u64> {
        let n = self.cres.table.n();
        let mut out = Vec::new();
        for _ in 0..k {
            let q = self.plant.reals(&self.pres.vrs("q", n));
            let qd = self.plant.reals(&self.pres.vrs("qd", n));
            assert_eq!(self.ctrl.set_reals(&self.cres.vrs("q", n), &q), Fmi2Status::Ok);
            assert_eq!(self.ctrl.set_reals(&self.cres.vrs("qd", n), &qd), Fmi2Status::Ok);
            let tau = self.ctrl.reals(&self.cres.vrs("tau", n));
            assert_eq!(self.plant.set_reals(&self.pres.vrs("tau", n), &tau), Fmi2Status::Ok);
            assert_eq!(self.ctrl.step(self.t, H), Fmi2Status::Ok, "{:?}", self.ctrl.log.all());
            assert_eq!(self.plant.step(self.t, H), Fmi2Status::Ok, "{:?}", self.plant.log.all());
            self.t += H;
            out.extend(tau.iter().map(|x| x.to_bits()));
        }
        out
    }
}

/// Save at t = 0.2 s, run on, disturb (a kick in the plant's torque and another controller input),
/// restore, run again: the replay equals the first run bit for bit, through in-memory states and through
/// serialized bytes alike. Integrators (PID), estimates (adaptive) and the plant state are in the state.
#[test]
fn replay_from_a_restored_state_is_bit_identical() {
    for law in [LawKind::Pid, LawKind::Adaptive, LawKind::SlidingMode] {
        let mut l = Loop::new(law, Arm::Planar2);
        l.init();
        l.run(200);
        let (cs, ps) = (l.ctrl.get_state(), l.plant.get_state());
        let (cbytes, pbytes) = (l.ctrl.serialize(cs), l.plant.serialize(ps));
        let t_saved = l.t;
        let first = l.run(300);
        // disturb
        let n = l.cres.table.n();
        assert_eq!(l.plant.set_reals(&l.pres.vrs("tau", n), &vec![50.0; n]), Fmi2Status::Ok);
        assert_eq!(l.plant.step(l.t, H), Fmi2Status::Ok);
        assert_eq!(l.ctrl.step(l.t, H), Fmi2Status::Ok);
        // restore the in-memory states
        assert_eq!(l.ctrl.set_state(cs), Fmi2Status::Ok, "{:?}", l.ctrl.log.all());
        assert_eq!(l.plant.set_state(ps), Fmi2Status::Ok, "{:?}", l.plant.log.all());
        l.t = t_saved;
        assert_eq!(l.run(300), first, "{}: replay from fmi2SetFMUstate", law.name());
        // and from the bytes, into fresh instances
        let mut fresh = Loop::new(law, Arm::Planar2);
        let (c2, s2) = fresh.ctrl.deserialize(&cbytes);
        assert_eq!(c2, Fmi2Status::Ok, "{:?}", fresh.ctrl.log.all());
        let (p2, t2) = fresh.plant.deserialize(&pbytes);
        assert_eq!(p2, Fmi2Status::Ok);
        assert_eq!(fresh.ctrl.set_state(s2), Fmi2Status::Ok, "{:?}", fresh.ctrl.log.all());
        assert_eq!(fresh.plant.set_state(t2), Fmi2Status::Ok, "{:?}", fresh.plant.log.all());
        fresh.t = t_saved;
        assert_eq!(fresh.run(300), first, "{}: replay from serialized bytes in a new instance", law.name());
        for (f, s) in [(&l.ctrl, cs), (&l.plant, ps), (&fresh.ctrl, s2), (&fresh.plant, t2)] {
            assert_eq!(f.free_state(s), Fmi2Status::Ok);
        }
    }
}

/// A state saved into an existing one (`*FMUstate` non-NULL) overwrites it.
#[test]
fn get_fmu_state_into_an_existing_state_overwrites_it() {
    let mut l = Loop::new(LawKind::Pid, Arm::Planar2);
    l.init();
    let mut s = l.ctrl.get_state();
    l.run(10);
    let before = l.ctrl.serialize(s);
    assert_eq!(unsafe { rmc_fmu::ffi::common::fmi2GetFMUstate(l.ctrl.c, &mut s) }, Fmi2Status::Ok);
    assert_ne!(l.ctrl.serialize(s), before);
    assert_eq!(l.ctrl.free_state(s), Fmi2Status::Ok);
}

#[test]
fn foreign_truncated_and_garbage_blobs_are_refused() {
    let mut l = Loop::new(LawKind::ComputedTorque, Arm::Planar2);
    l.init();
    l.run(5);
    let s = l.ctrl.get_state();
    let bytes = l.ctrl.serialize(s);
    let check = |f: &Fmu, blob: &[u8], why: &str| {
        f.log.clear();
        let (st, ptr) = f.deserialize(blob);
        assert_eq!(st, Fmi2Status::Error, "{why}");
        assert!(ptr.is_null(), "{why}");
        assert!(f.log.all().iter().any(|m| m.status == Fmi2Status::Error), "{why}: logged");
        assert_eq!(f.reset(), Fmi2Status::Ok);
    };
    check(&l.ctrl, b"definitely not an FMU state", "garbage");
    check(&l.ctrl, &bytes[..bytes.len() / 2], "truncated");
    check(&l.ctrl, &bytes[..bytes.len() - 1], "one byte short");
    let mut flipped = bytes.clone();
    let last = flipped.len() - 1;
    flipped[last] ^= 0x40;
    check(&l.ctrl, &flipped, "a flipped bit");
    check(&l.plant, &bytes, "a controller state into a plant");
    // a controller FMU generated with other settings has another GUID
    let other = Resources::new(FmuKind::Controller, Arm::Planar2, |s| s.controller.model_error = 0.1);
    let o = Fmu::new(&other, "other");
    check(&o, &bytes, "a state of another FMU");
    // a NULL state is refused by fmi2SetFMUstate
    assert_eq!(l.ctrl.set_state(std::ptr::null_mut()), Fmi2Status::Error);
}

/// fmi2Reset restores every start value: a reset instance behaves as a fresh one, bit for bit, whatever
/// was set and run before.
#[test]
fn reset_restores_start_values() {
    let res =
        Resources::new(FmuKind::Controller, Arm::Planar2, |s| s.controller.trajectory = TrajectorySource::Quintic);
    let f = Fmu::new(&res, "r");
    let kp = res.vr("computed_torque.Kp[1]");
    let start_kp = match res.table.by_vr(kp).unwrap().start {
        Some(rmc_fmu::variables::Start::Real(x)) => x,
        ref other => panic!("{other:?}"),
    };
    assert_eq!(f.set_reals(&[kp, res.vr("T_c")], &[start_kp * 2.0, 2e-3]), Fmi2Status::Ok);
    assert_eq!(f.set_integer(res.vr("controller"), 1), Fmi2Status::Ok);
    f.init(0.0, None);
    assert_eq!(f.set_reals(&res.vrs("q", 2), &[0.5, 0.5]), Fmi2Status::Ok);
    assert_eq!(f.step(0.0, 2e-3), Fmi2Status::Ok);
    assert_eq!(f.reset(), Fmi2Status::Ok);
    assert_eq!(f.enter_init(), Fmi2Status::Ok, "fmi2GetReal is allowed from Initialization Mode on");
    assert_eq!(f.real(kp), start_kp);
    assert_eq!(f.real(res.vr("T_c")), 1e-3);
    assert_eq!(f.reset(), Fmi2Status::Ok);
    let fresh = Fmu::new(&res, "fresh");
    for g in [&f, &fresh] {
        g.init(0.0, None);
    }
    let tau = res.vrs("tau", 2);
    let mut t = 0.0;
    for _ in 0..50 {
        assert_eq!(f.reals(&tau), fresh.reals(&tau));
        assert_eq!(f.step(t, 1e-3), Fmi2Status::Ok);
        assert_eq!(fresh.step(t, 1e-3), Fmi2Status::Ok);
        t += 1e-3;
    }
    // a gain set to a value other than its start is explicit; set back to the start it is derived again
    let g = Fmu::new(&res, "gain");
    assert_eq!(g.set_reals(&[kp], &[start_kp * 4.0]), Fmi2Status::Ok);
    assert_eq!(g.set_reals(&[kp], &[start_kp]), Fmi2Status::Ok);
    g.init(0.0, None);
    assert_eq!(g.real(kp), start_kp);
    let h = Fmu::new(&res, "gain2");
    assert_eq!(h.set_reals(&[kp], &[start_kp * 4.0]), Fmi2Status::Ok);
    h.init(0.0, None);
    assert_eq!(h.real(kp), start_kp * 4.0, "the value in use is the explicit one");
    assert_ne!(h.reals(&tau), fresh.reals(&tau));
}

/// Several instances in one process do not share anything: two loops interleaved tick by tick give the
/// torques each gives alone.
#[test]
fn instances_are_independent() {
    let alone_a = {
        let mut a = Loop::new(LawKind::Pid, Arm::Planar2);
        a.init();
        a.run(100)
    };
    let alone_b = {
        let mut b = Loop::new(LawKind::ComputedTorque, Arm::Planar2);
        b.init();
        b.run(100)
    };
    let (mut a, mut b) = (Loop::new(LawKind::Pid, Arm::Planar2), Loop::new(LawKind::ComputedTorque, Arm::Planar2));
    a.init();
    b.init();
    let (mut ra, mut rb) = (Vec::new(), Vec::new());
    for _ in 0..100 {
        ra.extend(a.run(1));
        rb.extend(b.run(1));
    }
    assert_eq!(ra, alone_a);
    assert_eq!(rb, alone_b);
    // and in threads
    let handles: Vec<_> = [LawKind::Pid, LawKind::ComputedTorque]
        .into_iter()
        .map(|law| {
            std::thread::spawn(move || {
                let mut l = Loop::new(law, Arm::Planar2);
                l.init();
                l.run(100)
            })
        })
        .collect();
    let results: Vec<Vec<u64>> = handles.into_iter().map(|h| h.join().unwrap()).collect();
    assert_eq!(results[0], alone_a);
    assert_eq!(results[1], alone_b);
}

/// After an fmi2Error the instance is in Error: stepping is refused, but restoring an FMU state saved
/// before brings it back to stepping, and the run goes on as if the error had not happened.
#[test]
fn restoring_a_state_recovers_from_an_error() {
    let mut l = Loop::new(LawKind::Pid, Arm::Planar2);
    l.init();
    l.run(20);
    let cs = l.ctrl.get_state();
    let (ps, t_saved) = (l.plant.get_state(), l.t);
    let want = l.run(20);
    // an unknown value reference: fmi2Error, the instance is in Error
    assert_eq!(l.ctrl.get_reals(&[u32::MAX]).0, Fmi2Status::Error);
    assert_eq!(l.ctrl.step(l.t, H), Fmi2Status::Error, "no step in Error");
    assert_eq!(l.ctrl.set_state(cs), Fmi2Status::Ok, "{:?}", l.ctrl.log.all());
    assert_eq!(l.plant.set_state(ps), Fmi2Status::Ok);
    l.t = t_saved;
    assert_eq!(l.run(20), want);
}
