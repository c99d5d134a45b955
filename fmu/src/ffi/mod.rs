//! The FMI 2.0 C ABI: every common and co-simulation function (FMI 2.0.2 §2.1 and §4.2), exported
//! `#[no_mangle] extern "C"`, and nothing else.
//!
//! Every entry point, in this order (the private `entry`):
//! 1. runs inside `catch_unwind`: a panic becomes `fmi2Fatal` (logged, the instance goes to `Fatal`),
//!    it never unwinds into the importer;
//! 2. checks the component pointer (non-null, and a live instance of this library by its magic word);
//! 3. checks the state machine's mask for the function ([`crate::state_machine`]): "illegal call
//!    sequence" is `fmi2Error` otherwise, and the instance **keeps its state**: the call was refused
//!    before it did anything, so whatever the standard allows next in that state is still allowed (after
//!    `fmi2DoStep` answered `fmi2Discard`, an illegal `fmi2SetReal` is refused and `fmi2Terminate`,
//!    `fmi2Reset`, `fmi2FreeInstance` still work, FMI 2.0.4 §4.2.4's table for `stepFailed`);
//! 4. checks array pointers against their sizes (`nvr > 0` with a null array is `fmi2Error`);
//! 5. delegates to safe Rust ([`component::Component`]) and logs any refusal with the variable's name;
//!    an `fmi2Error` moves the instance to `Error`, an `fmi2Fatal` to `Fatal`.
//!
//! Get/set over several value references stops at the first error; a non-finite input is skipped
//! (`fmi2Discard`, the other values are taken).

pub mod common;
pub mod component;
pub mod cosim;
pub mod refusal;
pub mod types;

use crate::state_machine::{self, Function, State};
use component::{Component, COMPONENT_MAGIC};
use refusal::{Answer, Refusal};
use std::panic::{catch_unwind, AssertUnwindSafe};
use types::{Fmi2Component, Fmi2Status};

/// The component behind a pointer, if it is a live instance of this library.
///
/// # Safety
/// `c` is null or a pointer this library returned from `fmi2Instantiate` (a freed pointer is detected
/// only as long as its memory still holds the cleared magic word).
unsafe fn component<'a>(c: Fmi2Component) -> Option<&'a mut Component> {
    let comp = unsafe { (c as *mut Component).as_mut()? };
    (comp.magic == COMPONENT_MAGIC).then_some(comp)
}

/// The text of a panic payload.
pub(crate) fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".to_string())
}

/// Runs `body` for the instance `c` as function `function`, with the checks of the module doc.
///
/// # Safety
/// `c` as for [`component`].
pub(crate) unsafe fn entry(
    c: Fmi2Component,
    function: Function,
    body: impl FnOnce(&mut Component) -> Answer<Fmi2Status>,
) -> Fmi2Status {
    let result = catch_unwind(AssertUnwindSafe(|| {
        let Some(comp) = (unsafe { component(c) }) else {
            return Fmi2Status::Error;
        };
        if let Err(message) = state_machine::check(comp.state, function) {
            // refused before anything ran: the instance keeps its state (see the module doc)
            if comp.state != State::Fatal {
                comp.logger.log(Fmi2Status::Error, &message);
            }
            return Fmi2Status::Error;
        }
        match body(comp) {
            Ok(status) => status,
            Err(Refusal { status, message }) => {
                comp.logger.log(status, &message);
                comp.state = comp.state.after(status);
                status
            }
        }
    }));
    match result {
        Ok(status) => status,
        Err(payload) => {
            let message = format!("{}: internal error (panic): {}", function.name(), panic_message(payload.as_ref()));
            // the closure's borrow has ended; the instance is marked unusable
            let _ = catch_unwind(AssertUnwindSafe(|| {
                if let Some(comp) = unsafe { component(c) } {
                    comp.state = State::Fatal;
                    comp.logger.log(Fmi2Status::Fatal, &message);
                }
            }));
            Fmi2Status::Fatal
        }
    }
}

/// `n` elements at `ptr`, checked: empty when `n == 0` (any pointer), an error naming `what` when
/// `ptr` is null with `n > 0`.
///
/// # Safety
/// `ptr` non-null points to `n` valid elements.
pub(crate) unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str, function: Function) -> Answer<&'a [T]> {
    if n == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return Err(Refusal::error(format!("{}: {what} is NULL with {n} elements", function.name())));
    }
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// As [`slice`], mutable.
///
/// # Safety
/// `ptr` non-null points to `n` valid, writable elements.
pub(crate) unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize, what: &str, function: Function) -> Answer<&'a mut [T]> {
    if n == 0 {
        return Ok(&mut []);
    }
    if ptr.is_null() {
        return Err(Refusal::error(format!("{}: {what} is NULL with {n} elements", function.name())));
    }
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::logger::Logger;
    use crate::settings::{FmuKind, Settings};
    use crate::variables::VariableTable;
    use std::ffi::{c_char, c_void, CStr};
    use std::sync::Mutex;

    static LOGGED: Mutex<Vec<(Fmi2Status, String)>> = Mutex::new(Vec::new());

    /// Non-variadic stand-in for the importer's logger (the first six integer arguments of a variadic
    /// call arrive in the same registers on x86-64 and AArch64 Linux).
    unsafe extern "C" fn logger(
        _env: *mut c_void,
        _name: *const c_char,
        status: Fmi2Status,
        _category: *const c_char,
        _format: *const c_char,
        message: *const c_char,
    ) {
        let m = unsafe { CStr::from_ptr(message) }.to_string_lossy().into_owned();
        LOGGED.lock().unwrap().push((status, m));
    }

    #[test]
    fn a_panic_becomes_fatal_and_only_free_is_allowed_afterwards() {
        let dir = std::env::temp_dir().join(format!("rmc-fmu-panic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let urdf = rmc_core::robots::PLANAR2_URDF;
        std::fs::write(dir.join("planar2.urdf"), urdf).unwrap();
        let settings = Settings::new(FmuKind::Plant, "planar2.urdf", urdf.as_bytes());
        std::fs::write(dir.join("settings.toml"), settings.to_toml().unwrap()).unwrap();
        let guid = VariableTable::from_resources(&settings, &dir).unwrap().1.guid();
        type Fixed =
            unsafe extern "C" fn(*mut c_void, *const c_char, Fmi2Status, *const c_char, *const c_char, *const c_char);
        // SAFETY: see `logger`.
        let cb = unsafe {
            std::mem::transmute::<
                Fixed,
                unsafe extern "C" fn(*mut c_void, *const c_char, Fmi2Status, *const c_char, *const c_char, ...),
            >(logger)
        };
        let comp = Component::new(Logger::new(Some(cb), std::ptr::null_mut(), "p", true), &guid, &dir).unwrap();
        let c: Fmi2Component = Box::into_raw(Box::new(comp)).cast();
        let status = unsafe { entry(c, Function::SetReal, |_| panic!("boom {}", 42)) };
        assert_eq!(status, Fmi2Status::Fatal);
        assert_eq!(unsafe { component(c) }.map(|k| k.state), Some(State::Fatal));
        assert!(LOGGED.lock().unwrap().iter().any(|(s, m)| *s == Fmi2Status::Fatal && m.contains("boom 42")));
        // Fatal: everything but fmi2FreeInstance is refused
        assert_eq!(unsafe { common::fmi2Reset(c) }, Fmi2Status::Error);
        assert_eq!(unsafe { cosim::fmi2DoStep(c, 0.0, 1e-3, 0) }, Fmi2Status::Error);
        unsafe { common::fmi2FreeInstance(c) };
        let _ = std::fs::remove_dir_all(&dir);
    }
}
