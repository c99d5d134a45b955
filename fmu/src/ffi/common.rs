//! The FMI 2.0 common functions (FMI 2.0.2 §2.1.5–§2.1.9): inquiry, instantiation, initialization,
//! get/set, FMU state and directional derivatives.
#![allow(non_snake_case)]

use super::component::Component;
use super::refusal::{Answer, Refusal};
use super::types::*;
use super::{entry, panic_message, slice, slice_mut};
use crate::logger::Logger;
use crate::resources::resource_path;
use crate::state_machine::{Function, State};
use std::ffi::{c_char, c_int, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// A C string, if non-null and UTF-8.
unsafe fn text<'a>(s: Fmi2String) -> Option<&'a str> {
    if s.is_null() {
        return None;
    }
    unsafe { CStr::from_ptr(s) }.to_str().ok()
}

/// `fmi2GetTypesPlatform`: `"default"`.
#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    TYPES_PLATFORM.as_ptr().cast()
}

/// `fmi2GetVersion`: `"2.0"`.
#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    VERSION.as_ptr().cast()
}

/// `fmi2SetDebugLogging`: switches the categories named (all of them when `nCategories` is 0).
///
/// # Safety
/// FMI 2.0 calling conventions: `c` from `fmi2Instantiate`, `categories` holds `nCategories` strings.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: Fmi2Component,
    loggingOn: Fmi2Boolean,
    nCategories: usize,
    categories: *const Fmi2String,
) -> Fmi2Status {
    unsafe {
        entry(c, Function::SetDebugLogging, |comp| {
            let on = loggingOn != FMI2_FALSE;
            let cats = slice(categories, nCategories, "categories", Function::SetDebugLogging)?;
            if cats.is_empty() {
                comp.logger.set_all(on);
            }
            for &cat in cats {
                let name =
                    text(cat).ok_or_else(|| Refusal::error("fmi2SetDebugLogging: a category is NULL or not UTF-8"))?;
                comp.logger
                    .set_category(name, on)
                    .map_err(|n| Refusal::error(format!("fmi2SetDebugLogging: unknown log category `{n}`")))?;
            }
            Ok(Fmi2Status::Ok)
        })
    }
}

/// `fmi2Instantiate`: checks the type (co-simulation only), the GUID and the resource location, reads
/// `resources/settings.toml`, the URDF (and robot and gains files), builds the variable table and the
/// instance. Returns NULL, after logging why, when any of that fails.
///
/// # Safety
/// FMI 2.0 calling conventions: the strings are NUL-terminated or NULL, `functions` points to an
/// `fmi2CallbackFunctions` or is NULL.
#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: Fmi2String,
    fmuType: c_int,
    fmuGUID: Fmi2String,
    fmuResourceLocation: Fmi2String,
    functions: *const Fmi2CallbackFunctions,
    _visible: Fmi2Boolean,
    loggingOn: Fmi2Boolean,
) -> Fmi2Component {
    let result = catch_unwind(AssertUnwindSafe(|| unsafe {
        let callbacks = functions.as_ref().copied();
        let (cb, env) = callbacks.map_or((None, std::ptr::null_mut()), |f| (f.logger, f.component_environment));
        let name = text(instanceName).unwrap_or("");
        let logger = Logger::new(cb, env, name, loggingOn != FMI2_FALSE);
        let fail = |message: String| {
            logger.log(Fmi2Status::Error, &format!("fmi2Instantiate: {message}"));
            std::ptr::null_mut()
        };
        if instanceName.is_null() || name.is_empty() {
            return fail("instanceName is NULL, empty or not UTF-8".into());
        }
        if callbacks.is_none() {
            return fail("functions (fmi2CallbackFunctions) is NULL".into());
        }
        if fmuType != Fmi2Type::CoSimulation as c_int {
            return fail(format!(
                "fmuType {fmuType} is not fmi2CoSimulation ({}): this FMU implements co-simulation only",
                Fmi2Type::CoSimulation as c_int
            ));
        }
        let Some(guid) = text(fmuGUID) else { return fail("fmuGUID is NULL or not UTF-8".into()) };
        let Some(location) = text(fmuResourceLocation) else {
            return fail("fmuResourceLocation is NULL or not UTF-8".into());
        };
        let dir = match resource_path(location) {
            Ok(d) => d,
            Err(e) => return fail(e.to_string()),
        };
        match Component::new(logger, guid, &dir) {
            Ok(comp) => {
                comp.event(&format!("fmi2Instantiate: `{name}` from {} (GUID {guid})", dir.display()));
                Box::into_raw(Box::new(comp)).cast()
            }
            Err(message) => {
                let logger = Logger::new(cb, env, name, loggingOn != FMI2_FALSE);
                logger.log(Fmi2Status::Error, &format!("fmi2Instantiate: {message}"));
                std::ptr::null_mut()
            }
        }
    }));
    result.unwrap_or_else(|payload| {
        let _ = catch_unwind(AssertUnwindSafe(|| unsafe {
            if let Some(f) = functions.as_ref() {
                let logger = Logger::new(f.logger, f.component_environment, text(instanceName).unwrap_or("?"), true);
                logger.log(
                    Fmi2Status::Fatal,
                    &format!("fmi2Instantiate: internal error (panic): {}", panic_message(payload.as_ref())),
                );
            }
        }));
        std::ptr::null_mut()
    })
}

/// `fmi2FreeInstance`.
///
/// # Safety
/// `c` from `fmi2Instantiate`, not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
    let freed = std::cell::Cell::new(false);
    unsafe {
        entry(c, Function::FreeInstance, |comp| {
            comp.event("fmi2FreeInstance");
            comp.magic = 0;
            freed.set(true);
            Ok(Fmi2Status::Ok)
        });
    }
    if freed.get() {
        let _ = catch_unwind(AssertUnwindSafe(|| drop(unsafe { Box::from_raw(c as *mut Component) })));
    }
}

/// `fmi2SetupExperiment`: records the start and stop time (the tolerance is not used: the arm's
/// integrator and the controller are fixed-step).
///
/// # Safety
/// `c` from `fmi2Instantiate`.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: Fmi2Component,
    _toleranceDefined: Fmi2Boolean,
    _tolerance: Fmi2Real,
    startTime: Fmi2Real,
    stopTimeDefined: Fmi2Boolean,
    stopTime: Fmi2Real,
) -> Fmi2Status {
    unsafe {
        entry(c, Function::SetupExperiment, |comp| {
            let stop = (stopTimeDefined != FMI2_FALSE).then_some(stopTime);
            comp.setup_experiment(startTime, stop)?;
            comp.event(&format!("fmi2SetupExperiment: t0 = {startTime}, stop = {stop:?}"));
            Ok(Fmi2Status::Ok)
        })
    }
}

/// `fmi2EnterInitializationMode`.
///
/// # Safety
/// `c` from `fmi2Instantiate`.
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Fmi2Component) -> Fmi2Status {
    unsafe {
        entry(c, Function::EnterInitializationMode, |comp| {
            comp.state = State::InitializationMode;
            comp.event("fmi2EnterInitializationMode");
            Ok(Fmi2Status::Ok)
        })
    }
}

/// `fmi2ExitInitializationMode`: builds the controller (or the plant) from the parameters.
///
/// # Safety
/// `c` from `fmi2Instantiate`.
#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Fmi2Component) -> Fmi2Status {
    unsafe {
        entry(c, Function::ExitInitializationMode, |comp| {
            comp.exit_initialization()
                .map_err(|r| Refusal { message: format!("fmi2ExitInitializationMode: {}", r.message), ..r })?;
            comp.state = State::StepComplete;
            comp.event("fmi2ExitInitializationMode: configured");
            Ok(Fmi2Status::Ok)
        })
    }
}

/// `fmi2Terminate`.
///
/// # Safety
/// `c` from `fmi2Instantiate`.
#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: Fmi2Component) -> Fmi2Status {
    unsafe {
        entry(c, Function::Terminate, |comp| {
            comp.state = State::Terminated;
            comp.event("fmi2Terminate");
            Ok(Fmi2Status::Ok)
        })
    }
}

/// `fmi2Reset`: back to `Instantiated` with every start value.
///
/// # Safety
/// `c` from `fmi2Instantiate`.
#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: Fmi2Component) -> Fmi2Status {
    unsafe {
        entry(c, Function::Reset, |comp| {
            comp.reset();
            comp.event("fmi2Reset: start values restored");
            Ok(Fmi2Status::Ok)
        })
    }
}

/// Runs `each` for every index `0..n` (one value reference each): stops at the first error, goes on
/// after a discard (logged) and returns the worst status.
///
/// Real-time: allocation-free (except when logging).
fn for_each(
    comp: &mut Component,
    n: usize,
    mut each: impl FnMut(&mut Component, usize) -> Answer,
) -> Answer<Fmi2Status> {
    let mut worst = Fmi2Status::Ok;
    for k in 0..n {
        match each(comp, k) {
            Ok(()) => {}
            Err(refusal) if refusal.status == Fmi2Status::Discard => {
                comp.logger.log(Fmi2Status::Discard, &refusal.message);
                worst = worst.max(Fmi2Status::Discard);
            }
            Err(refusal) => return Err(refusal),
        }
    }
    Ok(worst)
}

macro_rules! getter {
    ($(#[$doc:meta])* $name:ident, $ty:ty, $function:expr, |$comp:ident, $r:ident| $get:expr) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// FMI 2.0 calling conventions: `vr` and `value` hold `nvr` elements.
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            nvr: usize,
            value: *mut $ty,
        ) -> Fmi2Status {
            unsafe {
                entry(c, $function, |comp| {
                    let vr = slice(vr, nvr, "vr", $function)?;
                    let out = slice_mut(value, nvr, "value", $function)?;
                    for_each(comp, nvr, |$comp, k| {
                        let $r = vr[k];
                        out[k] = $get?;
                        Ok(())
                    })
                })
            }
        }
    };
}

macro_rules! setter {
    ($(#[$doc:meta])* $name:ident, $ty:ty, $function:expr, |$comp:ident, $r:ident, $v:ident| $set:expr) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// FMI 2.0 calling conventions: `vr` and `value` hold `nvr` elements.
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            nvr: usize,
            value: *const $ty,
        ) -> Fmi2Status {
            unsafe {
                entry(c, $function, |comp| {
                    let vr = slice(vr, nvr, "vr", $function)?;
                    let values = slice(value, nvr, "value", $function)?;
                    for_each(comp, nvr, |$comp, k| {
                        let ($r, $v) = (vr[k], &values[k]);
                        $set
                    })
                })
            }
        }
    };
}

getter!(
    /// `fmi2GetReal`: inputs and parameters as set, outputs computed (`tau` from the current inputs).
    fmi2GetReal, Fmi2Real, Function::GetReal, |comp, r| comp.get_real(r)
);
getter!(
    /// `fmi2GetInteger` (Integers and Enumerations: item `k` is `k + 1`).
    fmi2GetInteger, Fmi2Integer, Function::GetInteger, |comp, r| comp.get_integer(r)
);
getter!(
    /// `fmi2GetBoolean`.
    fmi2GetBoolean, Fmi2Boolean, Function::GetBoolean, |comp, r| comp.get_boolean(r).map(|b| b as Fmi2Boolean)
);
getter!(
    /// `fmi2GetString`: there are no String variables (`fmi2Error` naming what the value reference is).
    fmi2GetString, Fmi2String, Function::GetString, |comp, r| Err::<Fmi2String, _>(comp.string(r, Function::GetString))
);
setter!(
    /// `fmi2SetReal`: a non-finite input is refused with `fmi2Discard` (value not taken).
    fmi2SetReal, Fmi2Real, Function::SetReal, |comp, r, v| comp.set_real(r, *v)
);
setter!(
    /// `fmi2SetInteger`.
    fmi2SetInteger, Fmi2Integer, Function::SetInteger, |comp, r, v| comp.set_integer(r, *v)
);
setter!(
    /// `fmi2SetBoolean`.
    fmi2SetBoolean, Fmi2Boolean, Function::SetBoolean, |comp, r, v| comp.set_boolean(r, *v != FMI2_FALSE)
);
setter!(
    /// `fmi2SetString`: there are no String variables.
    fmi2SetString, Fmi2String, Function::SetString, |comp, r, _v| Err(comp.string(r, Function::SetString))
);

/// An FMU state handed to the importer: the serialized bytes ([`crate::snapshot`]).
pub struct FmuState {
    magic: u64,
    bytes: Vec<u8>,
}

const STATE_MAGIC: u64 = 0x726d_635f_7374_6174; // "rmc_stat"

unsafe fn state_ref<'a>(s: Fmi2FmuState, function: Function) -> Answer<&'a FmuState> {
    let st = unsafe { (s as *const FmuState).as_ref() }
        .ok_or_else(|| Refusal::error(format!("{}: FMUstate is NULL", function.name())))?;
    if st.magic != STATE_MAGIC {
        return Err(Refusal::error(format!("{}: not an FMU state of this library", function.name())));
    }
    Ok(st)
}

/// `fmi2GetFMUstate`: saves the whole instance (a new state, or into `*FMUstate` if non-NULL).
///
/// # Safety
/// `FMUstate` points to NULL or to a state from this instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: Fmi2Component, FMUstate: *mut Fmi2FmuState) -> Fmi2Status {
    unsafe {
        entry(c, Function::GetFmuState, |comp| {
            let slot = FMUstate.as_mut().ok_or_else(|| Refusal::error("fmi2GetFMUstate: FMUstate is NULL"))?;
            let bytes = comp.save()?;
            if slot.is_null() {
                *slot = Box::into_raw(Box::new(FmuState { magic: STATE_MAGIC, bytes })).cast();
            } else {
                state_ref(*slot, Function::GetFmuState)?;
                (*(*slot as *mut FmuState)).bytes = bytes;
            }
            comp.event(&format!("fmi2GetFMUstate at t = {}", comp.time()));
            Ok(Fmi2Status::Ok)
        })
    }
}

/// `fmi2SetFMUstate`: restores a saved state (checked; a foreign one is refused).
///
/// # Safety
/// `FMUstate` from `fmi2GetFMUstate` or `fmi2DeSerializeFMUstate`.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: Fmi2Component, FMUstate: Fmi2FmuState) -> Fmi2Status {
    unsafe {
        entry(c, Function::SetFmuState, |comp| {
            let st = state_ref(FMUstate, Function::SetFmuState)?;
            comp.restore(&st.bytes).map_err(|r| Refusal { message: format!("fmi2SetFMUstate: {}", r.message), ..r })?;
            comp.event(&format!("fmi2SetFMUstate: back at t = {}", comp.time()));
            Ok(Fmi2Status::Ok)
        })
    }
}

/// `fmi2FreeFMUstate`: frees `*FMUstate` and sets it to NULL.
///
/// # Safety
/// `FMUstate` points to NULL or a state from this library.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: Fmi2Component, FMUstate: *mut Fmi2FmuState) -> Fmi2Status {
    unsafe {
        entry(c, Function::FreeFmuState, |_comp| {
            let Some(slot) = FMUstate.as_mut() else { return Ok(Fmi2Status::Ok) };
            if slot.is_null() {
                return Ok(Fmi2Status::Ok);
            }
            state_ref(*slot, Function::FreeFmuState)?;
            let mut st = Box::from_raw(*slot as *mut FmuState);
            st.magic = 0;
            drop(st);
            *slot = std::ptr::null_mut();
            Ok(Fmi2Status::Ok)
        })
    }
}

/// `fmi2SerializedFMUstateSize`.
///
/// # Safety
/// `FMUstate` from this library, `size` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: Fmi2Component,
    FMUstate: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    unsafe {
        entry(c, Function::SerializedFmuStateSize, |_comp| {
            let st = state_ref(FMUstate, Function::SerializedFmuStateSize)?;
            *size.as_mut().ok_or_else(|| Refusal::error("fmi2SerializedFMUstateSize: size is NULL"))? = st.bytes.len();
            Ok(Fmi2Status::Ok)
        })
    }
}

/// `fmi2SerializeFMUstate`: copies the state's bytes (`size` must be at least
/// `fmi2SerializedFMUstateSize`).
///
/// # Safety
/// `serializedState` holds `size` writable bytes.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: Fmi2Component,
    FMUstate: Fmi2FmuState,
    serializedState: *mut Fmi2Byte,
    size: usize,
) -> Fmi2Status {
    unsafe {
        entry(c, Function::SerializeFmuState, |_comp| {
            let st = state_ref(FMUstate, Function::SerializeFmuState)?;
            if size < st.bytes.len() {
                return Err(Refusal::error(format!(
                    "fmi2SerializeFMUstate: size {size} is smaller than the state's {} bytes",
                    st.bytes.len()
                )));
            }
            let out = slice_mut(
                serializedState.cast::<u8>(),
                st.bytes.len(),
                "serializedState",
                Function::SerializeFmuState,
            )?;
            out.copy_from_slice(&st.bytes);
            Ok(Fmi2Status::Ok)
        })
    }
}

/// `fmi2DeSerializeFMUstate`: a new state from bytes, checked now (magic, version, kind, GUID, length,
/// hash, payload): a foreign, truncated or garbage blob is refused with `fmi2Error`.
///
/// # Safety
/// `serializedState` holds `size` bytes; `FMUstate` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: Fmi2Component,
    serializedState: *const Fmi2Byte,
    size: usize,
    FMUstate: *mut Fmi2FmuState,
) -> Fmi2Status {
    unsafe {
        entry(c, Function::DeSerializeFmuState, |comp| {
            let bytes = slice(serializedState.cast::<u8>(), size, "serializedState", Function::DeSerializeFmuState)?;
            let slot = FMUstate.as_mut().ok_or_else(|| Refusal::error("fmi2DeSerializeFMUstate: FMUstate is NULL"))?;
            comp.check_blob(bytes)
                .map_err(|r| Refusal { message: format!("fmi2DeSerializeFMUstate: {}", r.message), ..r })?;
            let state = Box::new(FmuState { magic: STATE_MAGIC, bytes: bytes.to_vec() });
            *slot = Box::into_raw(state).cast();
            Ok(Fmi2Status::Ok)
        })
    }
}

/// `fmi2GetDirectionalDerivative`: `Δτ = (∂τ/∂u) Δu` of the controller's outputs with respect to its
/// inputs (see [`crate`]'s doc on how it is computed).
///
/// # Safety
/// FMI 2.0 calling conventions: the arrays hold `nUnknown` / `nKnown` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: Fmi2Component,
    vUnknown_ref: *const Fmi2ValueReference,
    nUnknown: usize,
    vKnown_ref: *const Fmi2ValueReference,
    nKnown: usize,
    dvKnown: *const Fmi2Real,
    dvUnknown: *mut Fmi2Real,
) -> Fmi2Status {
    unsafe {
        entry(c, Function::GetDirectionalDerivative, |comp| {
            let f = Function::GetDirectionalDerivative;
            let unknown = slice(vUnknown_ref, nUnknown, "vUnknown_ref", f)?;
            let known = slice(vKnown_ref, nKnown, "vKnown_ref", f)?;
            let dv_known = slice(dvKnown, nKnown, "dvKnown", f)?;
            let dv_unknown = slice_mut(dvUnknown, nUnknown, "dvUnknown", f)?;
            comp.directional_derivative(unknown, known, dv_known, dv_unknown)?;
            Ok(Fmi2Status::Ok)
        })
    }
}
