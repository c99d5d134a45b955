//! The FMI 2.0 co-simulation state machine (FMI 2.0.2 §4.2.4, figure 10 and the table of the functions
//! allowed in each state), as a pure function of (state, function) to "allowed", and the state each
//! returned status leads to.
//!
//! States: `Instantiated` → (`fmi2EnterInitializationMode`) `InitializationMode` → (`fmi2ExitInitializationMode`)
//! `slaveInitialized` → (`fmi2Terminate`) `Terminated`. `slaveInitialized` has the sub-states the spec names
//! after `fmi2DoStep`'s return: [`State::StepComplete`] (stepping, the normal case) and
//! [`State::StepFailed`] (`fmi2DoStep` returned `fmi2Discard`: the step was cut short; outputs, status and
//! the FMU state may still be read, and the instance terminated, reset or freed). `fmi2DoStep` is
//! synchronous, so `stepInProgress` and `stepCanceled` never hold between calls. Any function that runs
//! and returns `fmi2Error` leads to [`State::Error`], where only reading (values, status, FMU state), restoring an FMU
//! state, `fmi2Reset` and `fmi2FreeInstance` are allowed; `fmi2Fatal` leads to [`State::Fatal`], where only
//! `fmi2FreeInstance` is.
//!
//! Every entry point checks its mask first ([`check`]) and answers "illegal call sequence" (`fmi2Error`)
//! otherwise, as the Modelica Reference-FMUs do (`src/fmi2Functions.c`, `allowedState` and the
//! `MASK_fmi2*` table, github.com/modelica/Reference-FMUs at 1258711: their masks for `StepFailed` are
//! ours: `fmi2Terminate`, `fmi2Reset`, `fmi2FreeInstance`, getters and FMU-state calls, no setter, no
//! `fmi2DoStep`). **An illegal call leaves the state as it was**: nothing ran, the instance's own
//! computation encountered no error, so the calls the table allows in that state stay allowed; this is
//! where we differ from the Reference-FMUs, whose `BEGIN_FUNCTION` sends an illegal call through
//! `CALL(Error)` and so to `Terminated`, where `fmi2Terminate` is then illegal too: an importer that set an
//! input after a discarded step could not terminate the instance. A call that ran and returned `fmi2Error`
//! (a bad value reference or value, a failed configuration) still leads to [`State::Error`] (FMI 2.0.4
//! §2.1.3: "the simulation cannot be continued", `fmi2Reset`, `fmi2SetFMUstate` or `fmi2FreeInstance`).

use crate::ffi::types::Fmi2Status;

/// A state of a co-simulation instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum State {
    /// After `fmi2Instantiate` or `fmi2Reset`: parameters and start values may be set.
    Instantiated,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    InitializationMode,
    /// `slaveInitialized`, the last step (if any) complete: stepping.
    StepComplete,
    /// `slaveInitialized` after `fmi2DoStep` returned `fmi2Discard`.
    StepFailed,
    /// After `fmi2Terminate`.
    Terminated,
    /// After a call returned `fmi2Error`.
    Error,
    /// After a call returned `fmi2Fatal`.
    Fatal,
}

impl State {
    const fn bit(self) -> u16 {
        1 << self as u16
    }

    /// The state's name in messages.
    pub fn name(self) -> &'static str {
        match self {
            State::Instantiated => "Instantiated",
            State::InitializationMode => "InitializationMode",
            State::StepComplete => "slaveInitialized (step complete)",
            State::StepFailed => "slaveInitialized (step failed)",
            State::Terminated => "Terminated",
            State::Error => "Error",
            State::Fatal => "Fatal",
        }
    }

    /// The state after a call in `self` returned `status` (the function's own transitions, such as
    /// `fmi2ExitInitializationMode` to `StepComplete`, are made by the function itself on success).
    pub fn after(self, status: Fmi2Status) -> State {
        match status {
            Fmi2Status::Error => match self {
                State::Fatal => State::Fatal,
                _ => State::Error,
            },
            Fmi2Status::Fatal => State::Fatal,
            _ => self,
        }
    }
}

const INST: u16 = State::Instantiated.bit();
const INIT: u16 = State::InitializationMode.bit();
const DONE: u16 = State::StepComplete.bit();
const FAIL: u16 = State::StepFailed.bit();
const TERM: u16 = State::Terminated.bit();
const ERR: u16 = State::Error.bit();
const FATAL: u16 = State::Fatal.bit();

/// Every FMI 2.0 common and co-simulation function that takes an instance, with its allowed-state mask.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[allow(missing_docs)] // the variants are the FMI function names
pub enum Function {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    SerializedFmuStateSize,
    SerializeFmuState,
    DeSerializeFmuState,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

impl Function {
    /// The states in which the function may be called (FMI 2.0.2 §4.2.4's table; the `fmi2Get*Status`
    /// functions also in `Error`, so an importer can ask what happened).
    pub const fn mask(self) -> u16 {
        use Function::*;
        let any = INST | INIT | DONE | FAIL | TERM | ERR;
        let read = INIT | DONE | FAIL | TERM | ERR;
        match self {
            SetDebugLogging => any,
            FreeInstance => any | FATAL,
            SetupExperiment | EnterInitializationMode => INST,
            ExitInitializationMode => INIT,
            Terminate => DONE | FAIL,
            Reset => any,
            GetReal | GetInteger | GetBoolean | GetString => read,
            SetReal | SetInteger | SetBoolean | SetString => INST | INIT | DONE,
            GetFmuState
            | SetFmuState
            | FreeFmuState
            | SerializedFmuStateSize
            | SerializeFmuState
            | DeSerializeFmuState => any,
            GetDirectionalDerivative => read,
            SetRealInputDerivatives => INST | INIT | DONE,
            GetRealOutputDerivatives => DONE | FAIL | TERM | ERR,
            DoStep => DONE,
            // fmi2DoStep is synchronous: there is never a step in progress to cancel
            CancelStep => 0,
            GetStatus | GetRealStatus | GetIntegerStatus | GetBooleanStatus | GetStringStatus => {
                DONE | FAIL | TERM | ERR
            }
        }
    }

    /// The C name (`fmi2DoStep`).
    pub fn name(self) -> &'static str {
        use Function::*;
        match self {
            SetDebugLogging => "fmi2SetDebugLogging",
            FreeInstance => "fmi2FreeInstance",
            SetupExperiment => "fmi2SetupExperiment",
            EnterInitializationMode => "fmi2EnterInitializationMode",
            ExitInitializationMode => "fmi2ExitInitializationMode",
            Terminate => "fmi2Terminate",
            Reset => "fmi2Reset",
            GetReal => "fmi2GetReal",
            GetInteger => "fmi2GetInteger",
            GetBoolean => "fmi2GetBoolean",
            GetString => "fmi2GetString",
            SetReal => "fmi2SetReal",
            SetInteger => "fmi2SetInteger",
            SetBoolean => "fmi2SetBoolean",
            SetString => "fmi2SetString",
            GetFmuState => "fmi2GetFMUstate",
            SetFmuState => "fmi2SetFMUstate",
            FreeFmuState => "fmi2FreeFMUstate",
            SerializedFmuStateSize => "fmi2SerializedFMUstateSize",
            SerializeFmuState => "fmi2SerializeFMUstate",
            DeSerializeFmuState => "fmi2DeSerializeFMUstate",
            GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            DoStep => "fmi2DoStep",
            CancelStep => "fmi2CancelStep",
            GetStatus => "fmi2GetStatus",
            GetRealStatus => "fmi2GetRealStatus",
            GetIntegerStatus => "fmi2GetIntegerStatus",
            GetBooleanStatus => "fmi2GetBooleanStatus",
            GetStringStatus => "fmi2GetStringStatus",
        }
    }
}

/// Whether `function` may be called in `state`; `Err` with the "illegal call sequence" message otherwise.
pub fn check(state: State, function: Function) -> Result<(), String> {
    if function.mask() & state.bit() != 0 {
        Ok(())
    } else {
        Err(format!("{}: illegal call sequence (called in state {})", function.name(), state.name()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use Function::*;

    const ALL_STATES: [State; 7] = [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::StepFailed,
        State::Terminated,
        State::Error,
        State::Fatal,
    ];

    #[test]
    fn after_error_only_reading_restoring_reset_and_free() {
        let allowed: Vec<&str> = [
            SetDebugLogging,
            FreeInstance,
            SetupExperiment,
            EnterInitializationMode,
            ExitInitializationMode,
            Terminate,
            Reset,
            GetReal,
            GetInteger,
            GetBoolean,
            GetString,
            SetReal,
            SetInteger,
            SetBoolean,
            SetString,
            GetFmuState,
            SetFmuState,
            FreeFmuState,
            SerializedFmuStateSize,
            SerializeFmuState,
            DeSerializeFmuState,
            GetDirectionalDerivative,
            SetRealInputDerivatives,
            GetRealOutputDerivatives,
            DoStep,
            CancelStep,
            GetStatus,
            GetRealStatus,
            GetIntegerStatus,
            GetBooleanStatus,
            GetStringStatus,
        ]
        .into_iter()
        .filter(|f| check(State::Error, *f).is_ok())
        .map(|f| f.name())
        .collect();
        for f in &allowed {
            assert!(
                !f.starts_with("fmi2Set") || *f == "fmi2SetFMUstate" || *f == "fmi2SetDebugLogging",
                "{f} sets something after an error"
            );
            assert!(!matches!(
                *f,
                "fmi2DoStep" | "fmi2EnterInitializationMode" | "fmi2ExitInitializationMode" | "fmi2Terminate"
            ));
        }
        for f in ["fmi2Reset", "fmi2FreeInstance", "fmi2SetFMUstate", "fmi2GetFMUstate", "fmi2FreeFMUstate"] {
            assert!(allowed.contains(&f), "{f} must be allowed after an error");
        }
    }

    #[test]
    fn fatal_allows_only_free() {
        for f in [Reset, GetReal, SetFmuState, DoStep, GetStatus, SetDebugLogging] {
            assert!(check(State::Fatal, f).is_err(), "{f:?}");
        }
        assert!(check(State::Fatal, FreeInstance).is_ok());
    }

    #[test]
    fn the_lifecycle_sequence_is_allowed_and_skipping_is_not() {
        assert!(check(State::Instantiated, SetupExperiment).is_ok());
        assert!(check(State::Instantiated, EnterInitializationMode).is_ok());
        assert!(check(State::InitializationMode, ExitInitializationMode).is_ok());
        assert!(check(State::StepComplete, DoStep).is_ok());
        assert!(check(State::StepComplete, Terminate).is_ok());
        assert!(check(State::Instantiated, DoStep).is_err());
        assert!(check(State::InitializationMode, DoStep).is_err());
        assert!(check(State::StepFailed, DoStep).is_err());
        assert!(check(State::Terminated, DoStep).is_err());
        assert!(check(State::StepComplete, SetupExperiment).is_err());
        assert!(check(State::Instantiated, GetReal).is_err(), "FMI 2.0 CS: no fmi2GetReal before initialization");
        let msg = check(State::Terminated, DoStep).unwrap_err();
        assert!(msg.contains("illegal call sequence") && msg.contains("fmi2DoStep"), "{msg}");
    }

    #[test]
    fn statuses_lead_to_error_and_fatal_and_fatal_is_final() {
        for s in ALL_STATES {
            assert_eq!(s.after(Fmi2Status::Ok), s);
            assert_eq!(s.after(Fmi2Status::Discard), s);
            assert_eq!(s.after(Fmi2Status::Fatal), State::Fatal);
            let e = s.after(Fmi2Status::Error);
            assert_eq!(e, if s == State::Fatal { State::Fatal } else { State::Error });
        }
    }
}
