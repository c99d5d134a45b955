//! Property: whatever sequence of FMI calls an importer makes, with whatever arguments (bad value
//! references, NaN, non-positive steps, garbage states, NULL arrays), no call panics (never `fmi2Fatal`),
//! every refused call is logged, and `fmi2Reset` always brings the instance back to a usable state.
//! Deterministic pseudo-random sequences (a fixed-seed xorshift), 2 × 300 sequences of 40 calls.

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
