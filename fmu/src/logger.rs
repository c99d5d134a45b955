//! The FMU's log: messages to the importer's `fmi2CallbackLogger` by category (FMI 2.0.2 §2.1.5 and the
//! `LogCategories` of `modelDescription.xml`), switched by `fmi2SetDebugLogging`.
//!
//! | category | what | on by default |
//! |---|---|---|
//! | `logEvents` | lifecycle: instantiation, initialization, reset, state save/restore | with `loggingOn` |
//! | `logStatusWarning` | warnings (a reference input ignored under a built-in trajectory source) | always |
//! | `logStatusDiscard` | calls answered `fmi2Discard` (a NaN input, a plant leaving its limits) | always |
//! | `logStatusError` | calls answered `fmi2Error` (illegal call sequence, unknown value reference, ...) | always |
//! | `logStatusFatal` | calls answered `fmi2Fatal` (a panic caught at the FFI boundary) | always |
//! | `logAll` | every category at once (a name for `fmi2SetDebugLogging`, not a category of its own) | — |
//!
//! `loggingOn` is *debug* logging (FMI 2.0.4 §2.1.5): only the lifecycle events follow it.
//! `fmi2Instantiate(loggingOn = fmi2False)` still reports warnings, discards, errors and fatal errors,
//! the reasons of a status other than `fmi2OK`, so that an importer that does not ask for debug logging
//! (fmpy's default, `debug_logging=False`) still shows why a step was discarded;
//! `fmi2SetDebugLogging(fmi2False, 0, NULL)` silences everything.
//! `fmi2SetDebugLogging(on, n, categories)` switches the named categories (`logAll`: all of them).
//!
//! The logger is variadic with a printf format: it is always called with the format `"%s"` and the message
//! as the argument, so a `%` in a variable name or a path cannot be read as a conversion. The message
//! starts with the instance name (`ctrl: fmi2DoStep: ...`), which is also passed as `instanceName`:
//! importers that print only the message (fmpy) still say which instance spoke.

use crate::ffi::types::{Fmi2CallbackLogger, Fmi2ComponentEnvironment, Fmi2Status};
use std::ffi::CString;

/// A log category (the names declared in `modelDescription.xml`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    /// `logEvents`.
    Events,
    /// `logStatusWarning`.
    Warning,
    /// `logStatusDiscard`.
    Discard,
    /// `logStatusError`.
    Error,
    /// `logStatusFatal`.
    Fatal,
}

impl Category {
    /// Every category, in the order of [`CATEGORY_NAMES`].
    pub const ALL: [Category; 5] =
        [Category::Events, Category::Warning, Category::Discard, Category::Error, Category::Fatal];

    /// The category's name in `modelDescription.xml`.
    pub fn name(self) -> &'static str {
        match self {
            Category::Events => "logEvents",
            Category::Warning => "logStatusWarning",
            Category::Discard => "logStatusDiscard",
            Category::Error => "logStatusError",
            Category::Fatal => "logStatusFatal",
        }
    }

    /// The category of a status (`Ok` and `Pending`: events).
    pub fn of_status(status: Fmi2Status) -> Self {
        match status {
            Fmi2Status::Ok | Fmi2Status::Pending => Category::Events,
            Fmi2Status::Warning => Category::Warning,
            Fmi2Status::Discard => Category::Discard,
            Fmi2Status::Error => Category::Error,
            Fmi2Status::Fatal => Category::Fatal,
        }
    }

    fn index(self) -> usize {
        self as usize
    }
}

/// The `LogCategories` to declare, with their descriptions (the last, `logAll`, switches every other).
pub const CATEGORY_NAMES: [(&str, &str); 6] = [
    ("logEvents", "lifecycle: instantiation, initialization, reset, FMU state save and restore"),
    ("logStatusWarning", "warnings (a reference input ignored under a built-in trajectory source)"),
    ("logStatusDiscard", "calls that return fmi2Discard (non-finite inputs, a plant state leaving its limits)"),
    ("logStatusError", "calls that return fmi2Error (illegal call sequence, unknown value reference, bad value)"),
    ("logStatusFatal", "calls that return fmi2Fatal (an internal error caught at the FMI boundary)"),
    ("logAll", "every category"),
];

/// The name that switches every category in `fmi2SetDebugLogging`.
pub const LOG_ALL: &str = "logAll";

/// An instance's logger: the importer's callback, its environment pointer, the instance name and the
/// categories switched on.
#[derive(Debug)]
pub struct Logger {
    callback: Fmi2CallbackLogger,
    env: Fmi2ComponentEnvironment,
    instance_name: CString,
    enabled: [bool; 5],
}

// The environment pointer is the importer's and only handed back to its callback.
unsafe impl Send for Logger {}

impl Logger {
    /// A logger for `instance_name`; `logging_on` as `fmi2Instantiate`'s `loggingOn` (debug logging:
    /// the events; warnings, discards, errors and fatal errors are on either way).
    pub fn new(
        callback: Fmi2CallbackLogger,
        env: Fmi2ComponentEnvironment,
        instance_name: &str,
        logging_on: bool,
    ) -> Self {
        let mut enabled = [true; 5];
        enabled[Category::Events.index()] = logging_on;
        Self { callback, env, instance_name: c_string(instance_name), enabled }
    }

    /// The instance name (as given to `fmi2Instantiate`).
    pub fn instance_name(&self) -> &str {
        self.instance_name.to_str().unwrap_or("?")
    }

    /// Whether `category` is logged.
    pub fn is_enabled(&self, category: Category) -> bool {
        self.enabled[category.index()]
    }

    /// `fmi2SetDebugLogging` with no categories: every category on or off.
    pub fn set_all(&mut self, on: bool) {
        self.enabled = [on; 5];
    }

    /// `fmi2SetDebugLogging` for one named category (`logAll`: every one). `Err` with the name when the
    /// category is unknown.
    pub fn set_category(&mut self, name: &str, on: bool) -> Result<(), String> {
        if name == LOG_ALL {
            self.set_all(on);
            return Ok(());
        }
        let c = Category::ALL.iter().find(|c| c.name() == name).ok_or_else(|| name.to_string())?;
        self.enabled[c.index()] = on;
        Ok(())
    }

    /// Logs `message` with `status` in the status's category, if that category is on.
    pub fn log(&self, status: Fmi2Status, message: &str) {
        self.log_in(Category::of_status(status), status, message);
    }

    /// Logs `message` in `category` with `status`, if that category is on.
    pub fn log_in(&self, category: Category, status: Fmi2Status, message: &str) {
        if !self.is_enabled(category) {
            return;
        }
        let Some(cb) = self.callback else { return };
        let cat = c_string(category.name());
        // the instance name leads the message too: importers such as fmpy print only the message
        let msg = c_string(&format!("{}: {message}", self.instance_name()));
        // SAFETY: the importer's logger, called with valid NUL-terminated strings that outlive the call and
        // a "%s" format consuming exactly the one string argument.
        unsafe {
            cb(self.env, self.instance_name.as_ptr(), status, cat.as_ptr(), c"%s".as_ptr(), msg.as_ptr());
        }
    }
}

/// A C string of `s`, with any interior NUL replaced (a message must never be cut or lost).
fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', "\u{FFFD}")).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn categories_switch_independently_and_log_all_switches_all() {
        let mut l = Logger::new(None, std::ptr::null_mut(), "inst", false);
        assert!(!l.is_enabled(Category::Events));
        for c in [Category::Warning, Category::Discard, Category::Error, Category::Fatal] {
            assert!(l.is_enabled(c), "{c:?} is on without debug logging");
        }
        l.set_category("logEvents", true).unwrap();
        l.set_category("logStatusDiscard", false).unwrap();
        assert!(l.is_enabled(Category::Events) && !l.is_enabled(Category::Discard));
        l.set_category(LOG_ALL, false).unwrap();
        assert!(Category::ALL.iter().all(|c| !l.is_enabled(*c)));
        assert_eq!(l.set_category("logNothing", true), Err("logNothing".to_string()));
        // every category is declared, and logAll last
        for (c, (name, _)) in Category::ALL.iter().zip(CATEGORY_NAMES) {
            assert_eq!(c.name(), name);
        }
        assert_eq!(CATEGORY_NAMES[5].0, LOG_ALL);
    }

    #[test]
    fn interior_nul_does_not_lose_the_message() {
        assert_eq!(c_string("a\0b").to_str().unwrap(), "a\u{FFFD}b");
    }
}
