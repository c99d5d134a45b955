//! The FMI 2.0 C types, declared by hand from `fmi2TypesPlatform.h` and `fmi2FunctionTypes.h` (FMI 2.0.2
//! standard, section 2.1.3–2.1.5 and 4.2): the ones the common and co-simulation functions use.

use std::ffi::{c_char, c_int, c_uint, c_void};

/// `fmi2Component`: the instance pointer the importer passes back (`*mut` of our instance).
pub type Fmi2Component = *mut c_void;
/// `fmi2ComponentEnvironment`: the importer's pointer given back to its logger.
pub type Fmi2ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`: a saved FMU state.
pub type Fmi2FmuState = *mut c_void;
/// `fmi2ValueReference`.
pub type Fmi2ValueReference = c_uint;
/// `fmi2Real`.
pub type Fmi2Real = f64;
/// `fmi2Integer`.
pub type Fmi2Integer = c_int;
/// `fmi2Boolean` (`fmi2True` = 1, `fmi2False` = 0).
pub type Fmi2Boolean = c_int;
/// `fmi2Char`.
pub type Fmi2Char = c_char;
/// `fmi2String`.
pub type Fmi2String = *const c_char;
/// `fmi2Byte`.
pub type Fmi2Byte = c_char;

/// `fmi2True`.
pub const FMI2_TRUE: Fmi2Boolean = 1;
/// `fmi2False`.
pub const FMI2_FALSE: Fmi2Boolean = 0;

/// `fmi2Status`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Fmi2Status {
    /// All well.
    Ok = 0,
    /// Something is not right, but the computation continues.
    Warning = 1,
    /// The call was not carried out (co-simulation: the step was refused or cut short).
    Discard = 2,
    /// The call failed; the instance may only be reset, restored or freed.
    Error = 3,
    /// The instance is unusable; only `fmi2FreeInstance` is allowed.
    Fatal = 4,
    /// An asynchronous `fmi2DoStep` is running (never returned here: steps are synchronous).
    Pending = 5,
}

/// `fmi2Type`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fmi2Type {
    /// `fmi2ModelExchange`.
    ModelExchange = 0,
    /// `fmi2CoSimulation`.
    CoSimulation = 1,
}

/// `fmi2StatusKind`, the argument of the `fmi2Get*Status` functions.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fmi2StatusKind {
    /// `fmi2DoStepStatus`.
    DoStepStatus = 0,
    /// `fmi2PendingStatus`.
    PendingStatus = 1,
    /// `fmi2LastSuccessfulTime`.
    LastSuccessfulTime = 2,
    /// `fmi2Terminated`.
    Terminated = 3,
}

/// `fmi2CallbackLogger`: variadic, `message` is a printf format. We always pass `"%s"` and the message.
pub type Fmi2CallbackLogger = Option<
    unsafe extern "C" fn(
        env: Fmi2ComponentEnvironment,
        instance_name: Fmi2String,
        status: Fmi2Status,
        category: Fmi2String,
        message: Fmi2String,
        ...
    ),
>;
/// `fmi2CallbackAllocateMemory` (unused: the FMU says `canNotUseMemoryManagementFunctions="true"`).
pub type Fmi2CallbackAllocateMemory = Option<unsafe extern "C" fn(nobj: usize, size: usize) -> *mut c_void>;
/// `fmi2CallbackFreeMemory` (unused).
pub type Fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(obj: *mut c_void)>;
/// `fmi2StepFinished` (unused: `fmi2DoStep` is synchronous).
pub type Fmi2StepFinished = Option<unsafe extern "C" fn(env: Fmi2ComponentEnvironment, status: Fmi2Status)>;

/// `fmi2CallbackFunctions`.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct Fmi2CallbackFunctions {
    /// Logger (may be null: then nothing is logged).
    pub logger: Fmi2CallbackLogger,
    /// Allocator (ignored).
    pub allocate_memory: Fmi2CallbackAllocateMemory,
    /// Deallocator (ignored).
    pub free_memory: Fmi2CallbackFreeMemory,
    /// Asynchronous step callback (ignored).
    pub step_finished: Fmi2StepFinished,
    /// The importer's pointer, given back to the logger.
    pub component_environment: Fmi2ComponentEnvironment,
}

/// `fmi2TypesPlatform` as `fmi2GetTypesPlatform` returns it.
pub const TYPES_PLATFORM: &[u8] = b"default\0";
/// `fmi2Version` as `fmi2GetVersion` returns it.
pub const VERSION: &[u8] = b"2.0\0";
