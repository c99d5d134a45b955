//! Property: whatever sequence of FMI calls an importer makes, with whatever arguments (bad value
//! references, NaN, non-positive steps, garbage states, NULL arrays), no call panics (never `fmi2Fatal`),
//! every refused call is logged, and `fmi2Reset` always brings the instance back to a usable state.
//! Deterministic pseudo-random sequences (a fixed-seed xorshift), 2 × 300 sequences of 40 calls. Then a
//! table: every call of a set in every state, against FMI 2.0.4 §4.2.4, and the Discard → SetReal →
//! Terminate sequence an importer makes.

mod common;

use common::{Arm, Fmu, Resources};
use rmc_fmu::ffi::common::*;
use rmc_fmu::ffi::types::*;
use rmc_fmu::settings::FmuKind;

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
    fn real(&mut self) -> f64 {
        match self.below(8) {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => -1e3,
            3 => 0.0,
            _ => (self.below(2001) as f64 - 1000.0) * 1e-3,
        }
    }
}

fn exercise(res: &Resources, seed: u64) {
    let f = Fmu::new(res, "seq");
    let mut rng = Rng(seed);
    let nvars = res.table.vars().len() as u64;
    let mut t = 0.0;
    let mut saved: Vec<Vec<u8>> = Vec::new();
    for _ in 0..40 {
        let before = f.log.all().len();
        let status = match rng.below(14) {
            0 => f.setup(0.0, if rng.below(2) == 0 { Some(1.0) } else { None }),
            1 => f.enter_init(),
            2 => f.exit_init(),
            3 | 4 => {
                let h = [1e-3, 2.5e-3, 0.0, -1e-3, 0.7][rng.below(5) as usize];
                let s = f.step(t, h);
                if s == Fmi2Status::Ok {
                    t += h;
                }
                s
            }
            5 | 6 => {
                let vr = rng.below(nvars + 3) as u32;
                f.set_reals(&[vr], &[rng.real()])
            }
            7 => f.get_reals(&[rng.below(nvars + 3) as u32]).0,
            8 => f.set_integer(rng.below(nvars) as u32, rng.below(5) as i32 - 1),
            9 => f.set_boolean(rng.below(nvars) as u32, rng.below(2) == 1),
            10 => {
                let mut s: Fmi2FmuState = std::ptr::null_mut();
                let st = unsafe { fmi2GetFMUstate(f.c, &mut s) };
                if st == Fmi2Status::Ok {
                    saved.push(f.serialize(s));
                    assert_eq!(f.free_state(s), Fmi2Status::Ok);
                }
                st
            }
            11 => {
                let mut blob = saved.last().cloned().unwrap_or_else(|| b"junk".to_vec());
                if rng.below(2) == 0 && !blob.is_empty() {
                    let i = rng.below(blob.len() as u64) as usize;
                    blob[i] ^= 1 + rng.below(255) as u8;
                }
                let (st, s) = f.deserialize(&blob);
                if st == Fmi2Status::Ok {
                    let r = f.set_state(s);
                    assert_eq!(f.free_state(s), Fmi2Status::Ok);
                    if r == Fmi2Status::Ok {
                        t = f.last_successful_time_or(t);
                    }
                    r
                } else {
                    st
                }
            }
            12 => unsafe { fmi2GetReal(f.c, std::ptr::null(), 1 + rng.below(3) as usize, std::ptr::null_mut()) },
            _ => {
                t = 0.0;
                f.reset()
            }
        };
        assert_ne!(status, Fmi2Status::Fatal, "seed {seed}: {:?}", f.log.all());
        if matches!(status, Fmi2Status::Error | Fmi2Status::Discard) {
            assert!(f.log.all().len() > before, "seed {seed}: a refused call is logged");
        }
    }
    // whatever happened, a reset gives a usable instance
    assert_eq!(f.reset(), Fmi2Status::Ok);
    f.init(0.0, None);
    assert_eq!(f.step(0.0, 1e-3), Fmi2Status::Ok, "seed {seed}: {:?}", f.log.all());
}

#[test]
fn random_call_sequences_never_panic_and_reset_always_recovers() {
    let c = Resources::new(FmuKind::Controller, Arm::Planar2, |_| {});
    let p = Resources::new(FmuKind::Plant, Arm::Planar2, |_| {});
    for seed in 1..=300u64 {
        exercise(&c, seed.wrapping_mul(0x9E37_79B9_7F4A_7C15));
        exercise(&p, seed.wrapping_mul(0x2545_F491_4F6C_DD1D));
    }
}

/// The states an importer can bring an instance to, each reached on a fresh plant instance.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Reached {
    Instantiated,
    InitializationMode,
    StepComplete,
    /// `fmi2DoStep` answered `fmi2Discard` (a torque that throws the arm out of its limits).
    StepFailed,
    Terminated,
    /// A call that ran returned `fmi2Error` (an unknown value reference).
    Error,
}

const REACHED: [Reached; 6] = [
    Reached::Instantiated,
    Reached::InitializationMode,
    Reached::StepComplete,
    Reached::StepFailed,
    Reached::Terminated,
    Reached::Error,
];

/// A fresh plant instance in `state`, and the communication point to step from.
fn reach(res: &Resources, state: Reached) -> (Fmu, f64) {
    let f = Fmu::new(res, "table");
    let n = res.table.n();
    let mut t = 0.0;
    match state {
        Reached::Instantiated => {}
        Reached::InitializationMode => {
            assert_eq!(f.setup(0.0, None), Fmi2Status::Ok);
            assert_eq!(f.enter_init(), Fmi2Status::Ok);
        }
        _ => f.init(0.0, None),
    }
    match state {
        Reached::StepFailed => {
            assert_eq!(f.set_reals(&res.vrs("tau", n), &vec![1e4; n]), Fmi2Status::Ok);
            assert_eq!(f.step(0.0, 0.5), Fmi2Status::Discard, "{:?}", f.log.all());
            t = f.last_successful_time();
        }
        Reached::Terminated => assert_eq!(f.terminate(), Fmi2Status::Ok),
        Reached::Error => assert_eq!(f.get_reals(&[res.table.vars().len() as u32]).0, Fmi2Status::Error),
        _ => {}
    }
    f.log.clear();
    (f, t)
}

/// The calls of the table, each made once on an instance in a [`Reached`] state.
#[derive(Clone, Copy, Debug)]
enum Call {
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    DoStep,
    SetReal,
    GetReal,
    Terminate,
}

const CALLS: [Call; 7] = [
    Call::SetupExperiment,
    Call::EnterInitializationMode,
    Call::ExitInitializationMode,
    Call::DoStep,
    Call::SetReal,
    Call::GetReal,
    Call::Terminate,
];

fn make(f: &Fmu, res: &Resources, t: f64, call: Call) -> Fmi2Status {
    let n = res.table.n();
    match call {
        Call::SetupExperiment => f.setup(0.0, None),
        Call::EnterInitializationMode => f.enter_init(),
        Call::ExitInitializationMode => f.exit_init(),
        Call::DoStep => f.step(t, 1e-3),
        Call::SetReal => f.set_reals(&res.vrs("tau", n), &vec![0.0; n]),
        Call::GetReal => f.get_reals(&res.vrs("q", n)).0,
        Call::Terminate => f.terminate(),
    }
}

/// Whether FMI 2.0.4 §4.2.4's co-simulation table allows `call` in `state` (written out here from the
/// standard, not from the runtime's masks; `Error` as the standard's `error` state).
fn allowed(state: Reached, call: Call) -> bool {
    use Call::*;
    use Reached as R;
    match call {
        SetupExperiment | EnterInitializationMode => state == R::Instantiated,
        ExitInitializationMode => state == R::InitializationMode,
        DoStep => state == R::StepComplete,
        SetReal => matches!(state, R::Instantiated | R::InitializationMode | R::StepComplete),
        GetReal => state != R::Instantiated,
        Terminate => matches!(state, R::StepComplete | R::StepFailed),
    }
}

/// The state the instance is in, probed with calls whose answers tell the states apart (what the standard
/// allows there is allowed, what it does not is refused), on the instance itself: each probe that is
/// allowed is harmless (a getter, a status) or the last.
fn probe(f: &Fmu, res: &Resources, state: Reached) {
    let n = res.table.n();
    let log = || format!("{state:?}: {:?}", f.log.all());
    let get = f.get_reals(&res.vrs("q", n)).0;
    assert_eq!(get == Fmi2Status::Ok, allowed(state, Call::GetReal), "fmi2GetReal {}", log());
    match state {
        Reached::Instantiated => assert_eq!(f.setup(0.0, None), Fmi2Status::Ok, "{}", log()),
        Reached::InitializationMode => assert_eq!(f.exit_init(), Fmi2Status::Ok, "{}", log()),
        Reached::StepComplete => {
            assert_eq!(f.set_reals(&res.vrs("tau", n), &vec![0.0; n]), Fmi2Status::Ok, "{}", log());
            assert_eq!(f.terminate(), Fmi2Status::Ok, "{}", log());
        }
        Reached::StepFailed => {
            assert!(f.terminated(), "{}", log());
            assert_eq!(f.terminate(), Fmi2Status::Ok, "fmi2Terminate after a discarded step {}", log());
        }
        Reached::Terminated | Reached::Error => {
            assert_eq!(f.terminate(), Fmi2Status::Error, "{}", log());
            assert_eq!(f.reset(), Fmi2Status::Ok, "{}", log());
        }
    }
}

/// Every call of [`CALLS`] in every state of [`REACHED`]: it is refused with `fmi2Error` and an "illegal
/// call sequence" message exactly where FMI 2.0.4's table does not allow it, and a refused call leaves the
/// instance in the state it was in (the calls the table allows there still work; [`probe`]).
#[test]
fn every_call_in_every_state_is_allowed_as_the_standard_says_and_a_refusal_keeps_the_state() {
    let res = Resources::new(FmuKind::Plant, Arm::Planar2, |_| {});
    for state in REACHED {
        for call in CALLS {
            let (f, t) = reach(&res, state);
            let status = make(&f, &res, t, call);
            let what = format!("{call:?} in {state:?}: {status:?} {:?}", f.log.all());
            if allowed(state, call) {
                assert!(matches!(status, Fmi2Status::Ok | Fmi2Status::Discard), "{what}");
                continue;
            }
            assert_eq!(status, Fmi2Status::Error, "{what}");
            assert!(f.log.has(Fmi2Status::Error, "illegal call sequence"), "{what}");
            probe(&f, &res, state);
        }
    }
}

/// The importer's sequence of issue 13: fmi2DoStep → fmi2Discard → fmi2SetReal (illegal in stepFailed:
/// fmi2Error, logged) → fmi2Terminate (allowed in stepFailed: fmi2OK) → fmi2FreeInstance; the outputs
/// read in between are the last good state's.
#[test]
fn do_step_discard_set_real_terminate_free_shuts_the_instance_down_cleanly() {
    let res = Resources::new(FmuKind::Plant, Arm::Planar2, |_| {});
    let n = res.table.n();
    let f = Fmu::new(&res, "plant");
    f.init(0.0, None);
    let tau = res.vrs("tau", n);
    assert_eq!(f.set_reals(&tau, &vec![1e4; n]), Fmi2Status::Ok);
    assert_eq!(f.step(0.0, 0.5), Fmi2Status::Discard, "{:?}", f.log.all());
    let q = f.reals(&res.vrs("q", n));
    assert_eq!(f.set_reals(&tau, &vec![0.0; n]), Fmi2Status::Error);
    let refusal = f.log.all().into_iter().rfind(|m| m.status == Fmi2Status::Error).expect("the refusal is logged");
    assert!(refusal.message.contains("fmi2SetReal: illegal call sequence"), "{refusal:?}");
    assert!(refusal.message.contains("step failed"), "the message names the state: {refusal:?}");
    assert_eq!(f.reals(&res.vrs("q", n)), q, "the refused input changed nothing");
    assert_eq!(f.terminate(), Fmi2Status::Ok, "{:?}", f.log.all());
    assert_eq!(f.reals(&res.vrs("q", n)), q, "outputs stay readable after fmi2Terminate");
    drop(f); // fmi2FreeInstance
}
