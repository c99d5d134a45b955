//! The hot path of a co-simulation is allocation-free: after the first ticks (activation may
//! allocate), a closed-loop tick through the C functions (get the plant's q, q̇, set the controller's
//! inputs, get tau, set the plant's tau, fmi2DoStep of both) makes no allocation, for every law the
//! Panda can run.

mod common;

use common::{Arm, Fmu, Resources};
use rmc_core::control::LawKind;
use rmc_fmu::ffi::types::Fmi2Status;
use rmc_fmu::settings::{FmuKind, TrajectorySource};

#[global_allocator]
static GLOBAL: rmc_test_support::Counting = rmc_test_support::Counting;

#[test]
fn closed_loop_ticks_do_not_allocate() {
    let pres = Resources::new(FmuKind::Plant, Arm::Panda, |_| {});
    for &law in LawKind::ALL {
        let cres = Resources::new(FmuKind::Controller, Arm::Panda, |s| {
            s.controller.law = law.name().into();
            s.controller.trajectory = TrajectorySource::Quintic;
        });
        let n = cres.table.n();
        let (ctrl, plant) = (Fmu::new(&cres, "c"), Fmu::new(&pres, "p"));
        ctrl.init(0.0, None);
        plant.init(0.0, None);
        let (pq, pqd, ptau) = (pres.vrs("q", n), pres.vrs("qd", n), pres.vrs("tau", n));
        let (cq, cqd, ctau) = (cres.vrs("q", n), cres.vrs("qd", n), cres.vrs("tau", n));
        let (mut q, mut qd, mut tau) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut t = 0.0;
        let mut tick = |t: &mut f64| {
            use rmc_fmu::ffi::common::{fmi2GetReal, fmi2SetReal};
            use rmc_fmu::ffi::cosim::fmi2DoStep;
            unsafe {
                assert_eq!(fmi2GetReal(plant.c, pq.as_ptr(), n, q.as_mut_ptr()), Fmi2Status::Ok);
                assert_eq!(fmi2GetReal(plant.c, pqd.as_ptr(), n, qd.as_mut_ptr()), Fmi2Status::Ok);
                assert_eq!(fmi2SetReal(ctrl.c, cq.as_ptr(), n, q.as_ptr()), Fmi2Status::Ok);
                assert_eq!(fmi2SetReal(ctrl.c, cqd.as_ptr(), n, qd.as_ptr()), Fmi2Status::Ok);
                assert_eq!(fmi2GetReal(ctrl.c, ctau.as_ptr(), n, tau.as_mut_ptr()), Fmi2Status::Ok);
                assert_eq!(fmi2SetReal(plant.c, ptau.as_ptr(), n, tau.as_ptr()), Fmi2Status::Ok);
                assert_eq!(fmi2DoStep(ctrl.c, *t, 1e-3, 1), Fmi2Status::Ok);
                assert_eq!(fmi2DoStep(plant.c, *t, 1e-3, 1), Fmi2Status::Ok);
            }
            *t += 1e-3;
        };
        for _ in 0..3 {
            tick(&mut t);
        }
        let count = rmc_test_support::allocations(|| {
            for _ in 0..200 {
                tick(&mut t);
            }
        });
        assert_eq!(count, 0, "{}: {count} allocations in 200 ticks", law.name());
    }
}
