//! The FMI 2.0 co-simulation functions (FMI 2.0.2 §4.2): stepping and status.
#![allow(non_snake_case)]

use super::entry;
use super::refusal::Refusal;
use super::types::*;
use crate::state_machine::{Function, State};
use std::ffi::c_int;

/// `fmi2SetRealInputDerivatives`: not supported (`canInterpolateInputs="false"`): `fmi2Error`.
///
/// # Safety
/// `c` from `fmi2Instantiate`.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: Fmi2Component,
    _vr: *const Fmi2ValueReference,
    _nvr: usize,
    _order: *const Fmi2Integer,
    _value: *const Fmi2Real,
) -> Fmi2Status {
    unsafe {
        entry(c, Function::SetRealInputDerivatives, |_| {
            Err(Refusal::error(
                "fmi2SetRealInputDerivatives: canInterpolateInputs is false (inputs are held over each step)",
            ))
        })
    }
}

/// `fmi2GetRealOutputDerivatives`: not supported (`maxOutputDerivativeOrder="0"`): `fmi2Error`.
///
/// # Safety
/// `c` from `fmi2Instantiate`.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: Fmi2Component,
    _vr: *const Fmi2ValueReference,
    _nvr: usize,
    _order: *const Fmi2Integer,
    _value: *mut Fmi2Real,
) -> Fmi2Status {
    unsafe {
        entry(c, Function::GetRealOutputDerivatives, |_| {
            Err(Refusal::error("fmi2GetRealOutputDerivatives: maxOutputDerivativeOrder is 0"))
        })
    }
}

/// `fmi2DoStep(t, h)`: checks `t` against the FMU's time (within `1e-9·max(1, |t|)`), `h > 0` and the
/// stop time (`fmi2Error` otherwise), then runs the controller's ticks in `[t, t + h)` or integrates the
/// arm over it. `fmi2Discard` when the plant's state left its limits or went non-finite (the instance is
/// then in `StepFailed`: read `fmi2LastSuccessfulTime`).
///
/// # Safety
/// `c` from `fmi2Instantiate`.
#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: Fmi2Component,
    currentCommunicationPoint: Fmi2Real,
    communicationStepSize: Fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: Fmi2Boolean,
) -> Fmi2Status {
    unsafe {
        entry(c, Function::DoStep, |comp| match comp.do_step(currentCommunicationPoint, communicationStepSize) {
            Ok(()) => Ok(Fmi2Status::Ok),
            Err(r) => {
                if r.status == Fmi2Status::Discard {
                    comp.state = State::StepFailed;
                }
                Err(r)
            }
        })
    }
}

/// `fmi2CancelStep`: never allowed (`fmi2DoStep` is synchronous, no step is ever in progress).
///
/// # Safety
/// `c` from `fmi2Instantiate`.
#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: Fmi2Component) -> Fmi2Status {
    unsafe { entry(c, Function::CancelStep, |_| Ok(Fmi2Status::Error)) }
}

fn no_status(function: Function, kind: c_int) -> Refusal {
    Refusal::discard(format!("{}: status kind {kind} is not provided", function.name()))
}

/// `fmi2GetStatus`: no kind is provided (steps are synchronous: there is never a pending one).
///
/// # Safety
/// `value` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(c: Fmi2Component, s: c_int, _value: *mut Fmi2Status) -> Fmi2Status {
    unsafe { entry(c, Function::GetStatus, |_| Err(no_status(Function::GetStatus, s))) }
}

/// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`: the end of the last successful integration (after a
/// discarded plant step, where it stopped; otherwise the FMU's time).
///
/// # Safety
/// `value` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(c: Fmi2Component, s: c_int, value: *mut Fmi2Real) -> Fmi2Status {
    unsafe {
        entry(c, Function::GetRealStatus, |comp| {
            if s != Fmi2StatusKind::LastSuccessfulTime as c_int {
                return Err(no_status(Function::GetRealStatus, s));
            }
            *value.as_mut().ok_or_else(|| Refusal::error("fmi2GetRealStatus: value is NULL"))? =
                comp.last_successful_time();
            Ok(Fmi2Status::Ok)
        })
    }
}

/// `fmi2GetIntegerStatus`: no kind is provided.
///
/// # Safety
/// `value` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(c: Fmi2Component, s: c_int, _value: *mut Fmi2Integer) -> Fmi2Status {
    unsafe { entry(c, Function::GetIntegerStatus, |_| Err(no_status(Function::GetIntegerStatus, s))) }
}

/// `fmi2GetBooleanStatus(fmi2Terminated)`: true when the plant's last step was discarded (the arm left
/// its limits: the simulation cannot go on without a reset or an FMU state restored).
///
/// # Safety
/// `value` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(c: Fmi2Component, s: c_int, value: *mut Fmi2Boolean) -> Fmi2Status {
    unsafe {
        entry(c, Function::GetBooleanStatus, |comp| {
            if s != Fmi2StatusKind::Terminated as c_int {
                return Err(no_status(Function::GetBooleanStatus, s));
            }
            *value.as_mut().ok_or_else(|| Refusal::error("fmi2GetBooleanStatus: value is NULL"))? =
                if comp.terminated() { FMI2_TRUE } else { FMI2_FALSE };
            Ok(Fmi2Status::Ok)
        })
    }
}

/// `fmi2GetStringStatus`: no kind is provided.
///
/// # Safety
/// `value` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(c: Fmi2Component, s: c_int, _value: *mut Fmi2String) -> Fmi2Status {
    unsafe { entry(c, Function::GetStringStatus, |_| Err(no_status(Function::GetStringStatus, s))) }
}
