//! The error paths an importer can reach, through the exported C functions: instantiation checks, the
//! state machine, bad value references, types and values, NULL arrays, bad steps, and logging.

mod common;

use common::{callbacks, Arm, Fmu, Log, Resources};
use rmc_fmu::ffi::common::*;
use rmc_fmu::ffi::cosim::*;
use rmc_fmu::ffi::types::*;
use rmc_fmu::settings::FmuKind;
use std::ffi::CString;

fn controller() -> Resources {
    Resources::new(FmuKind::Controller, Arm::Planar2, |_| {})
}

#[test]
fn instantiate_checks_type_guid_and_resources_and_logs_why() {
    let res = controller();
    let cs = Fmi2Type::CoSimulation as i32;
    let me = Fmi2Type::ModelExchange as i32;
    let log = Fmu::try_new(&res, "i1", &res.guid, &res.uri(), me).err().expect("model exchange refused");
    assert!(log.has(Fmi2Status::Error, "fmi2CoSimulation"), "{:?}", log.all());
    let log = Fmu::try_new(&res, "i2", "{00000000-0000-0000-0000-000000000000}", &res.uri(), cs).err().unwrap();
    assert!(log.has(Fmi2Status::Error, "GUID mismatch"), "{:?}", log.all());
    assert!(log.all().iter().all(|m| m.instance == "i2"), "the instance name is in every message");
    let log = Fmu::try_new(&res, "i3", &res.guid, "http://example.com/resources", cs).err().unwrap();
    assert!(log.has(Fmi2Status::Error, "only the file scheme"), "{:?}", log.all());
    let log = Fmu::try_new(&res, "i4", &res.guid, "file:///nonexistent/rmc/resources", cs).err().unwrap();
    assert!(log.has(Fmi2Status::Error, "settings.toml"), "{:?}", log.all());
    // the three file URI forms all work
    let path = res.dir.display().to_string().replace(' ', "%20");
    for uri in [format!("file://{path}"), format!("file:{path}"), format!("file://localhost{path}")] {
        assert!(Fmu::try_new(&res, "ok", &res.guid, &uri, cs).is_ok(), "{uri}");
    }
    // a resource file changed after packaging is named
    std::fs::write(res.dir.join("planar2.urdf"), "<robot name=\"x\"/>").unwrap();
    let log = Fmu::try_new(&res, "i5", &res.guid, &res.uri(), cs).err().unwrap();
    assert!(log.has(Fmi2Status::Error, "planar2.urdf"), "{:?}", log.all());
}

#[test]
fn instantiate_refuses_null_arguments_without_crashing() {
    let res = controller();
    let log = Box::new(Log::default());
    let cb = callbacks(&log);
    let (g, u) = (CString::new(res.guid.clone()).unwrap(), CString::new(res.uri()).unwrap());
    let n = CString::new("x").unwrap();
    let cs = Fmi2Type::CoSimulation as i32;
    unsafe {
        assert!(fmi2Instantiate(std::ptr::null(), cs, g.as_ptr(), u.as_ptr(), &cb, 0, 1).is_null());
        assert!(fmi2Instantiate(n.as_ptr(), cs, std::ptr::null(), u.as_ptr(), &cb, 0, 1).is_null());
        assert!(fmi2Instantiate(n.as_ptr(), cs, g.as_ptr(), std::ptr::null(), &cb, 0, 1).is_null());
        assert!(fmi2Instantiate(n.as_ptr(), cs, g.as_ptr(), u.as_ptr(), std::ptr::null(), 0, 1).is_null());
    }
    assert_eq!(log.all().iter().filter(|m| m.status == Fmi2Status::Error).count(), 3, "{:?}", log.all());
    // every other function with a NULL component answers fmi2Error
    unsafe {
        let null = std::ptr::null_mut();
        assert_eq!(fmi2DoStep(null, 0.0, 1e-3, 0), Fmi2Status::Error);
        assert_eq!(fmi2GetReal(null, std::ptr::null(), 0, std::ptr::null_mut()), Fmi2Status::Error);
        assert_eq!(fmi2Reset(null), Fmi2Status::Error);
        fmi2FreeInstance(null);
    }
}

#[test]
fn illegal_call_sequences_are_errors_that_keep_the_state_and_after_an_error_only_reset_restore_free() {
    let res = controller();
    let f = Fmu::new(&res, "seq");
    assert_eq!(f.step(0.0, 1e-3), Fmi2Status::Error, "fmi2DoStep before initialization");
    assert!(f.log.has(Fmi2Status::Error, "illegal call sequence"), "{:?}", f.log.all());
    assert!(f.log.all().iter().any(|m| m.instance == "seq" && m.category == "logStatusError"));
    // the refused call left the instance Instantiated: initialization goes on
    f.init(0.0, None);
    assert_eq!(f.step(0.0, 1e-3), Fmi2Status::Ok);
    // a call that ran and failed (an unknown value reference) leads to Error: stepping is refused, reset is not
    assert_eq!(f.get_reals(&[res.table.vars().len() as u32]).0, Fmi2Status::Error);
    assert_eq!(f.step(1e-3, 1e-3), Fmi2Status::Error);
    assert_eq!(f.setup(0.0, None), Fmi2Status::Error);
    assert_eq!(f.reset(), Fmi2Status::Ok);
    f.init(0.0, None);
    assert_eq!(f.step(0.0, 1e-3), Fmi2Status::Ok);
    assert_eq!(f.enter_init(), Fmi2Status::Error, "no second initialization");
    assert_eq!(f.reset(), Fmi2Status::Ok);
    f.init(0.0, None);
    assert_eq!(f.terminate(), Fmi2Status::Ok);
    assert_eq!(f.step(0.0, 1e-3), Fmi2Status::Error, "no step after fmi2Terminate");
    assert_eq!(unsafe { fmi2CancelStep(f.c) }, Fmi2Status::Error);
}

#[test]
fn bad_value_references_types_and_fixed_parameters_are_errors_naming_the_variable() {
    let res = controller();
    let f = Fmu::new(&res, "vars");
    let q1 = res.vr("q[1]");
    let tc = res.vr("T_c");
    // a fixed parameter may be set before initialization
    assert_eq!(f.set_reals(&[tc], &[2e-3]), Fmi2Status::Ok);
    f.init(0.0, None);
    assert_eq!(f.real(tc), 2e-3);
    let unknown = res.table.vars().len() as u32 + 7;
    assert_eq!(f.get_reals(&[unknown]).0, Fmi2Status::Error);
    assert!(f.log.has(Fmi2Status::Error, &format!("unknown value reference {unknown}")), "{:?}", f.log.all());
    // the valid range, inclusive, is the table's: 0 to len - 1
    let last = res.table.vars().len() - 1;
    assert!(f.log.has(Fmi2Status::Error, &format!("(this FMU has 0 to {last})")), "{:?}", f.log.all());
    assert!(res.table.by_vr(last as u32).is_some() && res.table.by_vr(last as u32 + 1).is_none());
    assert_eq!(f.reset(), Fmi2Status::Ok);
    f.init(0.0, None);
    assert_eq!(f.set_reals(&[tc], &[5e-3]), Fmi2Status::Error);
    assert!(f.log.has(Fmi2Status::Error, "`T_c` is a fixed parameter"), "{:?}", f.log.all());
    assert_eq!(f.reset(), Fmi2Status::Ok);
    assert_eq!(f.set_integer(q1, 3), Fmi2Status::Error);
    assert!(f.log.has(Fmi2Status::Error, "`q[1]`"), "{:?}", f.log.all());
    assert!(f.log.has(Fmi2Status::Error, "is a Real, not an Integer"), "{:?}", f.log.all());
    assert_eq!(f.reset(), Fmi2Status::Ok);
    assert_eq!(f.set_reals(&[res.vr("controller")], &[1.0]), Fmi2Status::Error);
    assert!(f.log.has(Fmi2Status::Error, "`controller` (vr"), "{:?}", f.log.all());
    assert!(f.log.has(Fmi2Status::Error, "is an Enumeration, not a Real"), "{:?}", f.log.all());
    assert_eq!(f.reset(), Fmi2Status::Ok);
    f.init(0.0, None);
    assert_eq!(f.set_reals(&[res.vr("tau[1]")], &[1.0]), Fmi2Status::Error);
    assert!(f.log.has(Fmi2Status::Error, "`tau[1]` is an output"), "{:?}", f.log.all());
    assert_eq!(f.reset(), Fmi2Status::Ok);
    // a value outside the declaration, and an enumeration value that is no item
    assert_eq!(f.set_reals(&[res.vr("model_error")], &[-2.0]), Fmi2Status::Error);
    assert!(f.log.has(Fmi2Status::Error, "`model_error` = -2"), "{:?}", f.log.all());
    assert_eq!(f.reset(), Fmi2Status::Ok);
    assert_eq!(f.set_integer(res.vr("controller"), 99), Fmi2Status::Error);
    assert!(f.log.has(Fmi2Status::Error, "`controller` = 99"), "{:?}", f.log.all());
    assert_eq!(f.reset(), Fmi2Status::Ok);
    // a gain outside its constraint: ParamSet's check names it
    assert_eq!(f.set_reals(&[res.vr("computed_torque.Kp[1]")], &[-1.0]), Fmi2Status::Error);
    assert!(f.log.has(Fmi2Status::Error, "computed_torque.Kp[1]"), "{:?}", f.log.all());
    // no strings
    let mut s: Fmi2String = std::ptr::null();
    assert_eq!(f.reset(), Fmi2Status::Ok);
    assert_eq!(unsafe { fmi2SetString(f.c, &q1, 1, &s) }, Fmi2Status::Error);
    assert_eq!(f.reset(), Fmi2Status::Ok);
    f.init(0.0, None);
    assert_eq!(unsafe { fmi2GetString(f.c, &q1, 1, &mut s) }, Fmi2Status::Error);
    assert!(f.log.has(Fmi2Status::Error, "is a Real, not a String"), "{:?}", f.log.all());
}

#[test]
fn non_finite_inputs_are_discarded_and_not_taken() {
    let res = controller();
    let f = Fmu::new(&res, "nan");
    f.init(0.0, None);
    let (q1, tau1) = (res.vr("q[1]"), res.vr("tau[1]"));
    let q_before = f.real(q1);
    let tau_before = f.real(tau1);
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(f.set_reals(&[q1], &[bad]), Fmi2Status::Discard);
        assert_eq!(f.real(q1).to_bits(), q_before.to_bits(), "value not taken");
        assert_eq!(f.real(tau1).to_bits(), tau_before.to_bits());
    }
    assert!(f.log.has(Fmi2Status::Discard, "`q[1]` = NaN"), "{:?}", f.log.all());
    // the other values of the same call are taken, and the instance goes on
    let q2 = res.vr("q[2]");
    assert_eq!(f.set_reals(&[q1, q2], &[f64::NAN, 0.25]), Fmi2Status::Discard);
    assert_eq!(f.real(q2), 0.25);
    assert_eq!(f.step(0.0, 1e-3), Fmi2Status::Ok);
    // a non-finite parameter is an error
    assert_eq!(f.reset(), Fmi2Status::Ok);
    assert_eq!(f.set_reals(&[res.vr("model_error")], &[f64::NAN]), Fmi2Status::Error);
}

#[test]
fn null_arrays_with_elements_are_errors_and_empty_calls_are_fine() {
    let res = controller();
    let f = Fmu::new(&res, "null");
    f.init(0.0, None);
    let vr = [res.vr("q[1]")];
    let mut v = [0.0];
    unsafe {
        assert_eq!(fmi2GetReal(f.c, std::ptr::null(), 0, std::ptr::null_mut()), Fmi2Status::Ok);
        assert_eq!(fmi2SetReal(f.c, std::ptr::null(), 0, std::ptr::null()), Fmi2Status::Ok);
        assert_eq!(fmi2GetReal(f.c, vr.as_ptr(), 1, std::ptr::null_mut()), Fmi2Status::Error);
        assert!(f.log.has(Fmi2Status::Error, "value is NULL with 1 elements"), "{:?}", f.log.all());
        assert_eq!(fmi2Reset(f.c), Fmi2Status::Ok);
        assert_eq!(fmi2SetReal(f.c, std::ptr::null(), 1, v.as_ptr()), Fmi2Status::Error);
        assert_eq!(fmi2Reset(f.c), Fmi2Status::Ok);
        f.init(0.0, None);
        assert_eq!(fmi2GetReal(f.c, vr.as_ptr(), 1, v.as_mut_ptr()), Fmi2Status::Ok);
        assert_eq!(
            fmi2GetRealStatus(f.c, Fmi2StatusKind::LastSuccessfulTime as i32, std::ptr::null_mut()),
            Fmi2Status::Error
        );
    }
}

#[test]
fn do_step_checks_the_step_the_communication_point_and_the_stop_time() {
    let res = controller();
    let f = Fmu::new(&res, "step");
    f.init(0.0, Some(0.01));
    for bad in [0.0, -1e-3, f64::NAN] {
        assert_eq!(f.step(0.0, bad), Fmi2Status::Error, "h = {bad}");
        assert_eq!(f.reset(), Fmi2Status::Ok);
        f.init(0.0, Some(0.01));
    }
    assert!(f.log.has(Fmi2Status::Error, "communicationStepSize"));
    assert_eq!(f.step(2e-9, 1e-3), Fmi2Status::Error, "2e-9 off the FMU's time (tolerance 1e-9)");
    assert!(f.log.has(Fmi2Status::Error, "differs from the FMU's time"), "{:?}", f.log.all());
    assert_eq!(f.reset(), Fmi2Status::Ok);
    f.init(0.0, Some(0.01));
    assert_eq!(f.step(5e-10, 1e-3), Fmi2Status::Ok, "within 1e-9");
    assert_eq!(f.step(1e-3, 0.01), Fmi2Status::Error, "past the stop time");
    assert!(f.log.has(Fmi2Status::Error, "past the stop time"), "{:?}", f.log.all());
    assert_eq!(f.reset(), Fmi2Status::Ok);
    f.init(0.0, Some(0.01));
    assert_eq!(f.step(0.0, 0.01), Fmi2Status::Ok, "to the stop time exactly");
}

#[test]
fn logging_honours_set_debug_logging_and_always_passes_a_percent_s_format() {
    let res = controller();
    let f = Fmu::new(&res, "log%s%n");
    f.init(0.0, None);
    assert!(f.log.all().iter().any(|m| m.category == "logEvents"), "loggingOn: events are logged");
    assert!(f
        .log
        .all()
        .iter()
        .all(|m| m.format == "%s" && m.instance == "log%s%n" && m.message.starts_with("log%s%n: ")));
    let cats = [CString::new("logEvents").unwrap()];
    let ptrs: Vec<Fmi2String> = cats.iter().map(|c| c.as_ptr()).collect();
    unsafe {
        assert_eq!(fmi2SetDebugLogging(f.c, FMI2_FALSE, 1, ptrs.as_ptr()), Fmi2Status::Ok);
    }
    f.log.clear();
    assert_eq!(f.reset(), Fmi2Status::Ok);
    assert!(f.log.all().is_empty(), "logEvents off: {:?}", f.log.all());
    // errors are still logged, with user text (a % in a category name) only as the argument
    let bad = [CString::new("log%s%s%n").unwrap()];
    let p: Vec<Fmi2String> = bad.iter().map(|c| c.as_ptr()).collect();
    assert_eq!(unsafe { fmi2SetDebugLogging(f.c, FMI2_TRUE, 1, p.as_ptr()) }, Fmi2Status::Error);
    assert!(f.log.has(Fmi2Status::Error, "unknown log category `log%s%s%n`"), "{:?}", f.log.all());
    assert!(f.log.all().iter().all(|m| m.format == "%s"));
    // everything off: not even errors
    assert_eq!(f.reset(), Fmi2Status::Ok);
    unsafe { assert_eq!(fmi2SetDebugLogging(f.c, FMI2_FALSE, 0, std::ptr::null()), Fmi2Status::Ok) };
    f.log.clear();
    assert_eq!(f.step(0.0, 1e-3), Fmi2Status::Error);
    assert!(f.log.all().is_empty(), "{:?}", f.log.all());
    // logAll switches everything back on
    let all = [CString::new("logAll").unwrap()];
    let p: Vec<Fmi2String> = all.iter().map(|c| c.as_ptr()).collect();
    unsafe { assert_eq!(fmi2SetDebugLogging(f.c, FMI2_TRUE, 1, p.as_ptr()), Fmi2Status::Ok) };
    assert_eq!(f.reset(), Fmi2Status::Ok);
    assert!(f.log.all().iter().any(|m| m.category == "logEvents" && m.message.contains("fmi2Reset")));
}

#[test]
fn status_functions_answer_what_they_provide() {
    let res = controller();
    let f = Fmu::new(&res, "status");
    f.init(0.5, None);
    assert_eq!(f.step(0.5, 1e-3), Fmi2Status::Ok);
    assert_eq!(f.last_successful_time(), 0.5 + 1e-3);
    assert!(!f.terminated());
    let mut s = Fmi2Status::Ok;
    let mut i = 0;
    unsafe {
        assert_eq!(fmi2GetStatus(f.c, Fmi2StatusKind::DoStepStatus as i32, &mut s), Fmi2Status::Discard);
        assert_eq!(fmi2GetIntegerStatus(f.c, 0, &mut i), Fmi2Status::Discard);
        let mut r = 0.0;
        assert_eq!(fmi2GetRealStatus(f.c, Fmi2StatusKind::Terminated as i32, &mut r), Fmi2Status::Discard);
    }
    assert!(unsafe { CStr::from_ptr(fmi2GetVersion()) }.to_str() == Ok("2.0"));
    assert!(unsafe { CStr::from_ptr(fmi2GetTypesPlatform()) }.to_str() == Ok("default"));
}

use std::ffi::CStr;

/// Without debug logging (`loggingOn = fmi2False`, fmpy's default) the reasons of a status other than
/// fmi2OK still reach the importer's logger: a discarded plant step (`logStatusDiscard`), a NaN input, an
/// error; the lifecycle events do not.
#[test]
fn without_debug_logging_discards_and_warnings_still_reach_the_logger() {
    let res = Resources::new(FmuKind::Plant, Arm::Planar2, |_| {});
    let n = res.table.n();
    let f = Fmu::quiet(&res, "plant");
    f.init(0.0, None);
    assert!(f.log.all().iter().all(|m| m.category != "logEvents"), "no debug logging: {:?}", f.log.all());
    let tau = res.vrs("tau", n);
    assert_eq!(f.set_reals(&tau[..1], &[f64::NAN]), Fmi2Status::Discard);
    assert!(f.log.all().iter().any(|m| m.category == "logStatusDiscard" && m.message.contains("`tau[1]` = NaN")));
    assert_eq!(f.set_reals(&tau, &vec![1e4; n]), Fmi2Status::Ok);
    assert_eq!(f.step(0.0, 0.5), Fmi2Status::Discard);
    let discard = f.log.all().into_iter().rfind(|m| m.status == Fmi2Status::Discard).expect("the discard is logged");
    assert_eq!(discard.category, "logStatusDiscard");
    assert!(discard.message.starts_with("plant: fmi2DoStep"), "{discard:?}");
}

/// A controller built with a built-in trajectory source ignores its reference inputs: setting one after
/// initialization (to a value other than its start) logs one warning at `logStatusWarning`, on without
/// debug logging; the call still succeeds and the torque does not change.
#[test]
fn reference_inputs_under_a_builtin_source_are_warned_about_once() {
    use rmc_fmu::settings::TrajectorySource;
    let res =
        Resources::new(FmuKind::Controller, Arm::Planar2, |s| s.controller.trajectory = TrajectorySource::Quintic);
    let n = res.table.n();
    let f = Fmu::quiet(&res, "ctrl");
    let q_ref = res.vrs("q_ref", n);
    // before initialization (importers write every start value then): no warning
    assert_eq!(f.set_reals(&q_ref, &vec![0.3; n]), Fmi2Status::Ok);
    f.init(0.0, None);
    let tau = f.reals(&res.vrs("tau", n));
    assert!(f.log.all().is_empty(), "{:?}", f.log.all());
    for k in 0..3 {
        assert_eq!(f.set_reals(&q_ref, &vec![0.4 + k as f64; n]), Fmi2Status::Ok);
    }
    let warnings: Vec<_> = f.log.all().into_iter().filter(|m| m.status == Fmi2Status::Warning).collect();
    assert_eq!(warnings.len(), 1, "once per instance: {warnings:?}");
    assert_eq!(warnings[0].category, "logStatusWarning");
    assert!(
        warnings[0].message.contains("`q_ref[1]` = 0.4 is ignored: trajectory.source is `quintic`"),
        "{warnings:?}"
    );
    assert_eq!(f.reals(&res.vrs("tau", n)), tau, "the built-in reference is tracked");
    // with the default source, external, the same inputs are the reference: no warning, the torque moves
    let ext = Resources::new(FmuKind::Controller, Arm::Planar2, |_| {});
    assert_eq!(ext.settings.controller.trajectory, TrajectorySource::External, "the default source");
    let g = Fmu::quiet(&ext, "ext");
    g.init(0.0, None);
    let tau = g.reals(&ext.vrs("tau", n));
    assert_eq!(g.set_reals(&ext.vrs("q_ref", n), &vec![0.4; n]), Fmi2Status::Ok);
    assert!(g.log.all().is_empty(), "{:?}", g.log.all());
    assert_ne!(g.reals(&ext.vrs("tau", n)), tau);
}
