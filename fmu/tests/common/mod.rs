//! Shared by the runtime's integration tests: unpacked FMU resources in a temporary directory, a test
//! logger that records every message, and a thin safe wrapper over the exported `extern "C"` functions
//! (called directly through the rlib, exactly as an importer calls them through the cdylib).
#![allow(dead_code)]

use rmc_fmu::ffi::common::*;
use rmc_fmu::ffi::cosim::*;
use rmc_fmu::ffi::types::*;
use rmc_fmu::settings::{FmuKind, Lock, Settings};
use rmc_fmu::variables::VariableTable;
use std::ffi::{c_char, c_void, CStr, CString};
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// Which bundled arm.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Arm {
    /// The 2-link planar arm (fast).
    Planar2,
    /// The Panda with its fingers locked.
    Panda,
}

/// An unpacked FMU's `resources/` directory (removed on drop) and the GUID its table gives.
pub struct Resources {
    /// The directory.
    pub dir: PathBuf,
    /// The GUID.
    pub guid: String,
    /// The variable table.
    pub table: VariableTable,
    /// The settings written.
    pub settings: Settings,
}

static COUNTER: AtomicUsize = AtomicUsize::new(0);

impl Resources {
    /// Resources for `kind` on `arm`, with the settings changed by `edit`.
    pub fn new(kind: FmuKind, arm: Arm, edit: impl FnOnce(&mut Settings)) -> Self {
        Self::with_gains(kind, arm, None, edit)
    }

    /// As [`Resources::new`], with a gains file `gains.toml` of this text.
    pub fn with_gains(kind: FmuKind, arm: Arm, gains: Option<&str>, edit: impl FnOnce(&mut Settings)) -> Self {
        let dir = std::env::temp_dir().join(format!(
            "rmc-fmu-test-{}-{} dir",
            std::process::id(),
            COUNTER.fetch_add(1, Ordering::SeqCst)
        ));
        std::fs::create_dir_all(&dir).unwrap();
        let (name, urdf) = match arm {
            Arm::Planar2 => ("planar2.urdf", rmc_core::robots::PLANAR2_URDF),
            Arm::Panda => ("panda.urdf", rmc_core::robots::PANDA_URDF),
        };
        std::fs::write(dir.join(name), urdf).unwrap();
        let mut settings = Settings::new(kind, name, urdf.as_bytes());
        if arm == Arm::Panda {
            settings.arm.locks = vec![
                Lock { joint: "panda_finger_joint1".into(), value: 0.0 },
                Lock { joint: "panda_finger_joint2".into(), value: 0.0 },
            ];
        }
        if let Some(text) = gains {
            std::fs::write(dir.join("gains.toml"), text).unwrap();
            settings = settings.with_gains("gains.toml", text.as_bytes());
        }
        edit(&mut settings);
        std::fs::write(dir.join("settings.toml"), settings.to_toml().unwrap()).unwrap();
        let (_, table) = VariableTable::from_resources(&settings, &dir).unwrap();
        let guid = table.guid();
        Self { dir, guid, table, settings }
    }

    /// The `file:///` URI of the directory (percent-encoded: the directory name has a space).
    pub fn uri(&self) -> String {
        format!("file://{}", self.dir.display().to_string().replace(' ', "%20"))
    }

    /// The value reference of the variable `name`.
    pub fn vr(&self, name: &str) -> u32 {
        self.table.by_name(name).unwrap_or_else(|| panic!("no variable {name}")).vr
    }

    /// Value references of `base[1..=n]`.
    pub fn vrs(&self, base: &str, n: usize) -> Vec<u32> {
        (1..=n).map(|i| self.vr(&format!("{base}[{i}]"))).collect()
    }
}

impl Drop for Resources {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

/// One logged message.
#[derive(Clone, Debug, PartialEq)]
pub struct Logged {
    /// Instance name.
    pub instance: String,
    /// Status.
    pub status: Fmi2Status,
    /// Category.
    pub category: String,
    /// The format string the FMU passed.
    pub format: String,
    /// The message (the `%s` argument).
    pub message: String,
}

/// Where a test logger writes (the `componentEnvironment` points to one).
#[derive(Default)]
pub struct Log {
    /// Messages in order.
    pub messages: Mutex<Vec<Logged>>,
}

impl Log {
    /// Every message so far.
    pub fn all(&self) -> Vec<Logged> {
        self.messages.lock().unwrap().clone()
    }

    /// Whether some message of `status` contains `text`.
    pub fn has(&self, status: Fmi2Status, text: &str) -> bool {
        self.all().iter().any(|m| m.status == status && m.message.contains(text))
    }

    /// Forgets the messages.
    pub fn clear(&self) {
        self.messages.lock().unwrap().clear();
    }
}

unsafe fn str_of(p: *const c_char) -> String {
    if p.is_null() {
        return "<null>".into();
    }
    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
}

/// The test logger, non-variadic: on x86-64 and AArch64 Linux a variadic call passes its first
/// arguments in the same registers as a non-variadic one, so the FMU's call `logger(env, name, status,
/// category, "%s", message)` arrives here with `arg` = the message (stable Rust cannot define a
/// C-variadic function).
unsafe extern "C" fn test_logger(
    env: *mut c_void,
    instance: *const c_char,
    status: Fmi2Status,
    category: *const c_char,
    format: *const c_char,
    arg: *const c_char,
) {
    let log = unsafe { &*(env as *const Log) };
    let m = unsafe {
        Logged {
            instance: str_of(instance),
            status,
            category: str_of(category),
            format: str_of(format),
            message: str_of(arg),
        }
    };
    log.messages.lock().unwrap().push(m);
}

/// Callbacks pointing to `log`.
pub fn callbacks(log: &Log) -> Fmi2CallbackFunctions {
    type Fixed =
        unsafe extern "C" fn(*mut c_void, *const c_char, Fmi2Status, *const c_char, *const c_char, *const c_char);
    let f: Fixed = test_logger;
    // SAFETY: see `test_logger` (the calling convention of the first six integer arguments matches).
    let logger = unsafe {
        std::mem::transmute::<
            Fixed,
            unsafe extern "C" fn(*mut c_void, *const c_char, Fmi2Status, *const c_char, *const c_char, ...),
        >(f)
    };
    Fmi2CallbackFunctions {
        logger: Some(logger),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: log as *const Log as *mut c_void,
    }
}

/// An instance with its log (boxed so the environment pointer stays valid).
pub struct Fmu {
    /// The component.
    pub c: Fmi2Component,
    /// Its log.
    pub log: Box<Log>,
    callbacks: Box<Fmi2CallbackFunctions>,
}

impl Fmu {
    /// `fmi2Instantiate` of `res` as `name` with logging on; panics if it returns NULL.
    pub fn new(res: &Resources, name: &str) -> Self {
        Self::try_new(res, name, &res.guid, &res.uri(), Fmi2Type::CoSimulation as i32)
            .unwrap_or_else(|log| panic!("fmi2Instantiate failed: {:?}", log.all()))
    }

    /// `fmi2Instantiate` with the given GUID, location and type; `Err` with the log when it is NULL.
    pub fn try_new(res: &Resources, name: &str, guid: &str, uri: &str, fmu_type: i32) -> Result<Self, Box<Log>> {
        let _ = res;
        Self::instantiate(name, guid, uri, fmu_type, true)
    }

    /// `fmi2Instantiate` of `res` as `name` with `loggingOn = fmi2False` (no debug logging, as fmpy's
    /// default); panics if it returns NULL.
    pub fn quiet(res: &Resources, name: &str) -> Self {
        Self::instantiate(name, &res.guid, &res.uri(), Fmi2Type::CoSimulation as i32, false)
            .unwrap_or_else(|log| panic!("fmi2Instantiate failed: {:?}", log.all()))
    }

    fn instantiate(name: &str, guid: &str, uri: &str, fmu_type: i32, logging_on: bool) -> Result<Self, Box<Log>> {
        let log = Box::new(Log::default());
        let callbacks = Box::new(callbacks(&log));
        let (n, g, u) = (CString::new(name).unwrap(), CString::new(guid).unwrap(), CString::new(uri).unwrap());
        let on = if logging_on { FMI2_TRUE } else { FMI2_FALSE };
        let c = unsafe { fmi2Instantiate(n.as_ptr(), fmu_type, g.as_ptr(), u.as_ptr(), &*callbacks, FMI2_FALSE, on) };
        if c.is_null() {
            return Err(log);
        }
        Ok(Self { c, log, callbacks })
    }

    /// `fmi2SetupExperiment(t0, stop)`.
    pub fn setup(&self, t0: f64, stop: Option<f64>) -> Fmi2Status {
        unsafe { fmi2SetupExperiment(self.c, FMI2_FALSE, 0.0, t0, stop.is_some() as i32, stop.unwrap_or(0.0)) }
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_init(&self) -> Fmi2Status {
        unsafe { fmi2EnterInitializationMode(self.c) }
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit_init(&self) -> Fmi2Status {
        unsafe { fmi2ExitInitializationMode(self.c) }
    }

    /// Setup, enter and exit initialization, each asserted Ok.
    pub fn init(&self, t0: f64, stop: Option<f64>) {
        assert_eq!(self.setup(t0, stop), Fmi2Status::Ok, "{:?}", self.log.all());
        assert_eq!(self.enter_init(), Fmi2Status::Ok, "{:?}", self.log.all());
        assert_eq!(self.exit_init(), Fmi2Status::Ok, "{:?}", self.log.all());
    }

    /// `fmi2GetReal` of several.
    pub fn get_reals(&self, vr: &[u32]) -> (Fmi2Status, Vec<f64>) {
        let mut v = vec![f64::NAN; vr.len()];
        let s = unsafe { fmi2GetReal(self.c, vr.as_ptr(), vr.len(), v.as_mut_ptr()) };
        (s, v)
    }

    /// `fmi2GetReal`, asserted Ok.
    pub fn reals(&self, vr: &[u32]) -> Vec<f64> {
        let (s, v) = self.get_reals(vr);
        assert_eq!(s, Fmi2Status::Ok, "{:?}", self.log.all());
        v
    }

    /// `fmi2GetReal` of one, asserted Ok.
    pub fn real(&self, vr: u32) -> f64 {
        self.reals(&[vr])[0]
    }

    /// `fmi2SetReal`.
    pub fn set_reals(&self, vr: &[u32], v: &[f64]) -> Fmi2Status {
        assert_eq!(vr.len(), v.len());
        unsafe { fmi2SetReal(self.c, vr.as_ptr(), vr.len(), v.as_ptr()) }
    }

    /// `fmi2GetInteger` of one.
    pub fn get_integer(&self, vr: u32) -> (Fmi2Status, i32) {
        let mut v = 0;
        let s = unsafe { fmi2GetInteger(self.c, &vr, 1, &mut v) };
        (s, v)
    }

    /// `fmi2SetInteger` of one.
    pub fn set_integer(&self, vr: u32, v: i32) -> Fmi2Status {
        unsafe { fmi2SetInteger(self.c, &vr, 1, &v) }
    }

    /// `fmi2GetBoolean` of one.
    pub fn get_boolean(&self, vr: u32) -> (Fmi2Status, bool) {
        let mut v = 0;
        let s = unsafe { fmi2GetBoolean(self.c, &vr, 1, &mut v) };
        (s, v != 0)
    }

    /// `fmi2SetBoolean` of one.
    pub fn set_boolean(&self, vr: u32, v: bool) -> Fmi2Status {
        let b = v as i32;
        unsafe { fmi2SetBoolean(self.c, &vr, 1, &b) }
    }

    /// `fmi2DoStep(t, h)`.
    pub fn step(&self, t: f64, h: f64) -> Fmi2Status {
        unsafe { fmi2DoStep(self.c, t, h, FMI2_TRUE) }
    }

    /// `fmi2Reset`.
    pub fn reset(&self) -> Fmi2Status {
        unsafe { fmi2Reset(self.c) }
    }

    /// `fmi2Terminate`.
    pub fn terminate(&self) -> Fmi2Status {
        unsafe { fmi2Terminate(self.c) }
    }

    /// `fmi2GetFMUstate` into a new state.
    pub fn get_state(&self) -> Fmi2FmuState {
        let mut s: Fmi2FmuState = std::ptr::null_mut();
        assert_eq!(unsafe { fmi2GetFMUstate(self.c, &mut s) }, Fmi2Status::Ok, "{:?}", self.log.all());
        s
    }

    /// `fmi2SetFMUstate`.
    pub fn set_state(&self, s: Fmi2FmuState) -> Fmi2Status {
        unsafe { fmi2SetFMUstate(self.c, s) }
    }

    /// `fmi2FreeFMUstate`.
    pub fn free_state(&self, mut s: Fmi2FmuState) -> Fmi2Status {
        let st = unsafe { fmi2FreeFMUstate(self.c, &mut s) };
        assert!(s.is_null());
        st
    }

    /// `fmi2SerializedFMUstateSize` and `fmi2SerializeFMUstate`.
    pub fn serialize(&self, s: Fmi2FmuState) -> Vec<u8> {
        let mut size = 0usize;
        assert_eq!(unsafe { fmi2SerializedFMUstateSize(self.c, s, &mut size) }, Fmi2Status::Ok);
        let mut bytes = vec![0u8; size];
        assert_eq!(unsafe { fmi2SerializeFMUstate(self.c, s, bytes.as_mut_ptr().cast(), size) }, Fmi2Status::Ok);
        bytes
    }

    /// `fmi2DeSerializeFMUstate`.
    pub fn deserialize(&self, bytes: &[u8]) -> (Fmi2Status, Fmi2FmuState) {
        let mut s: Fmi2FmuState = std::ptr::null_mut();
        let st = unsafe { fmi2DeSerializeFMUstate(self.c, bytes.as_ptr().cast(), bytes.len(), &mut s) };
        (st, s)
    }

    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`.
    pub fn last_successful_time(&self) -> f64 {
        let mut t = f64::NAN;
        assert_eq!(
            unsafe { fmi2GetRealStatus(self.c, Fmi2StatusKind::LastSuccessfulTime as i32, &mut t) },
            Fmi2Status::Ok
        );
        t
    }

    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`, or `default` when the call is refused (before
    /// initialization, in Error).
    pub fn last_successful_time_or(&self, default: f64) -> f64 {
        let mut t = f64::NAN;
        let s = unsafe { fmi2GetRealStatus(self.c, Fmi2StatusKind::LastSuccessfulTime as i32, &mut t) };
        if s == Fmi2Status::Ok {
            t
        } else {
            default
        }
    }

    /// `fmi2GetBooleanStatus(fmi2Terminated)`.
    pub fn terminated(&self) -> bool {
        let mut b = -1;
        assert_eq!(unsafe { fmi2GetBooleanStatus(self.c, Fmi2StatusKind::Terminated as i32, &mut b) }, Fmi2Status::Ok);
        b != 0
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.c) };
        let _ = &self.callbacks;
    }
}
