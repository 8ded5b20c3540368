//! Shared support of the conformance tests (`tests/conformance_*.rs`), the fuzz target (`fuzz/`,
//! which includes this file by path) and the examples driving the real libraries
//! (`tests/fmi2_runtime.rs` uses only its log capture): the REAL built FMU shared libraries
//! (`lib<Name>.so`, the glibc-2.17 build that `cargo build-fmu` ships as binaries/linux64/), loaded with `libloading` and driven through their C ABI exactly as a master
//! would, with the `fmi2…TYPE` function types of `fmi-sys`.
//!
//! - [`Api::load`] finds `lib<Name>.so` (see [`library_path`]) and resolves every entry point.
//! - [`Fmu`] is one instance: typed helpers for every call, freed on drop.
//! - The master's logger is fmi-sys's C variadic logger (`vsnprintf`, like fmpy); [`capture`] routes
//!   every message into a per-instance-name buffer ([`logs_of`], [`last_error`]).
//! - [`Var`] rows come from the committed `modelDescription/<Name>.xml` (the interface contract).
//! - [`Op`] + [`run_ops`]: the random call sequences of the property tests and the fuzz target, with
//!   the invariants every sequence must keep; [`state_tree`] crafts structure-aware FMU states.
#![allow(dead_code)]

pub mod state_tree;

use std::collections::HashMap;
use std::ffi::{c_void, CString};
use std::path::{Path, PathBuf};
use std::ptr::{null, null_mut};
use std::sync::{Mutex, Once, OnceLock};

use fmi_sys::fmi2::*;

pub const OK: fmi2Status = fmi2Status_fmi2OK;
pub const WARNING: fmi2Status = fmi2Status_fmi2Warning;
pub const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
pub const ERROR: fmi2Status = fmi2Status_fmi2Error;
pub const FATAL: fmi2Status = fmi2Status_fmi2Fatal;
pub const PENDING: fmi2Status = fmi2Status_fmi2Pending;

pub const PLANT: &str = "QuadrotorAttitude";
pub const CONTROLLER: &str = "UsdeSmcController";
pub const REFERENCE: &str = "AttitudeReference";
pub const WIND: &str = "WindDisturbance";
pub const FMUS: [&str; 2] = [PLANT, CONTROLLER];
/// The external-model FMUs (no inputs), which get the generic checks: random call sequences, valgrind.
pub const EXTERNAL: [&str; 2] = [REFERENCE, WIND];
/// Every FMU, for the checks that do not depend on what a model computes.
pub const ALL_FMUS: [&str; 4] = [PLANT, CONTROLLER, REFERENCE, WIND];

/// Name of a status for messages.
pub fn status_name(s: fmi2Status) -> &'static str {
    const NAMES: [&str; 6] = [
        "fmi2OK",
        "fmi2Warning",
        "fmi2Discard",
        "fmi2Error",
        "fmi2Fatal",
        "fmi2Pending",
    ];
    NAMES.get(s as usize).copied().unwrap_or("(invalid status)")
}

/// Whether `s` is one of the six statuses FMI 2.0 defines.
pub fn is_valid_status(s: fmi2Status) -> bool {
    s <= fmi2Status_fmi2Pending
}

// ---------------------------------------------------------------------------------------------
// Locating and loading the shared libraries
// ---------------------------------------------------------------------------------------------

/// The workspace root (`CARGO_MANIFEST_DIR` of the root package; the fuzz crate passes its parent).
pub fn workspace_root() -> PathBuf {
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    if here.join("fmus").is_dir() {
        here
    } else {
        here.parent().map(Path::to_path_buf).unwrap_or(here)
    }
}

/// The directory under a target dir where `cargo build-fmu` builds the linux64 (glibc 2.17) libraries:
/// the very files it ships in `binaries/linux64/`.
pub const LINUX64_RELEASE: [&str; 2] = ["x86_64-unknown-linux-gnu", "release"];

/// Where `lib<name>.so` is looked for, in order: `$FMU_LIB_DIR`,
/// `$CARGO_TARGET_DIR/x86_64-unknown-linux-gnu/release` (relative to the workspace root if relative),
/// `<workspace>/target/x86_64-unknown-linux-gnu/release`: the glibc-2.17 build that ships in the FMUs.
pub fn library_candidates(name: &str) -> Vec<PathBuf> {
    let root = workspace_root();
    let file = format!("lib{name}.so");
    let mut dirs = Vec::new();
    if let Some(d) = std::env::var_os("FMU_LIB_DIR") {
        dirs.push(PathBuf::from(d));
    }
    let release = |target: PathBuf| LINUX64_RELEASE.iter().fold(target, |d, part| d.join(part));
    if let Some(d) = std::env::var_os("CARGO_TARGET_DIR") {
        let d = PathBuf::from(d);
        dirs.push(release(if d.is_absolute() { d } else { root.join(d) }));
    }
    dirs.push(release(root.join("target")));
    dirs.into_iter().map(|d| d.join(&file)).collect()
}

/// The first existing candidate of [`library_candidates`]; panics with the build command if none.
pub fn library_path(name: &str) -> PathBuf {
    let candidates = library_candidates(name);
    candidates.iter().find(|p| p.is_file()).cloned().unwrap_or_else(|| {
        panic!(
            "the FMU shared library lib{name}.so was not found (looked at: {}). Build it first with \
             `cargo build-fmu` (`--platform linux64` is enough; with the same CARGO_TARGET_DIR as the \
             tests), or point FMU_LIB_DIR at its directory.",
            candidates
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        )
    })
}

macro_rules! api {
    ($($field:ident : $ty:ident = $sym:literal;)*) => {
        /// Every FMI 2.0 CS entry point of one loaded shared library.
        pub struct Api {
            pub name: &'static str,
            pub path: PathBuf,
            pub guid: String,
            pub vars: Vec<Var>,
            _lib: libloading::Library,
            $(pub $field: unwrap_fn!($ty),)*
        }

        impl Api {
            fn open(name: &'static str) -> Api {
                let path = library_path(name);
                // SAFETY: loading our own FMU library; its initialisers are Rust std only.
                let lib = unsafe { libloading::Library::new(&path) }
                    .unwrap_or_else(|e| panic!("cannot load {}: {e}", path.display()));
                $(
                    // SAFETY: the symbol is the FMI 2.0 entry point of that name, whose C type is `$ty`.
                    let $field = unsafe { lib.get::<$ty>($sym) }
                        .unwrap_or_else(|e| panic!("{}: missing symbol {}: {e}", path.display(),
                            String::from_utf8_lossy(&$sym[..$sym.len() - 1])));
                    let $field = (*$field).unwrap_or_else(|| panic!("NULL symbol"));
                )*
                let (guid, vars) = model_description(name);
                Api { name, path, guid, vars, _lib: lib, $($field,)* }
            }
        }
    };
}

/// `Option<unsafe extern "C" fn(..)>` typedefs of fmi-sys → the inner function pointer type.
macro_rules! unwrap_fn {
    ($ty:ident) => {
        <$ty as FnOf>::F
    };
}

/// Maps `Option<F>` to `F`.
pub trait FnOf {
    type F: Copy;
}
impl<F: Copy> FnOf for Option<F> {
    type F = F;
}

api! {
    get_types_platform: fmi2GetTypesPlatformTYPE = b"fmi2GetTypesPlatform\0";
    get_version: fmi2GetVersionTYPE = b"fmi2GetVersion\0";
    set_debug_logging: fmi2SetDebugLoggingTYPE = b"fmi2SetDebugLogging\0";
    instantiate: fmi2InstantiateTYPE = b"fmi2Instantiate\0";
    free_instance: fmi2FreeInstanceTYPE = b"fmi2FreeInstance\0";
    setup_experiment: fmi2SetupExperimentTYPE = b"fmi2SetupExperiment\0";
    enter_initialization_mode: fmi2EnterInitializationModeTYPE = b"fmi2EnterInitializationMode\0";
    exit_initialization_mode: fmi2ExitInitializationModeTYPE = b"fmi2ExitInitializationMode\0";
    terminate: fmi2TerminateTYPE = b"fmi2Terminate\0";
    reset: fmi2ResetTYPE = b"fmi2Reset\0";
    get_real: fmi2GetRealTYPE = b"fmi2GetReal\0";
    get_integer: fmi2GetIntegerTYPE = b"fmi2GetInteger\0";
    get_boolean: fmi2GetBooleanTYPE = b"fmi2GetBoolean\0";
    get_string: fmi2GetStringTYPE = b"fmi2GetString\0";
    set_real: fmi2SetRealTYPE = b"fmi2SetReal\0";
    set_integer: fmi2SetIntegerTYPE = b"fmi2SetInteger\0";
    set_boolean: fmi2SetBooleanTYPE = b"fmi2SetBoolean\0";
    set_string: fmi2SetStringTYPE = b"fmi2SetString\0";
    get_fmu_state: fmi2GetFMUstateTYPE = b"fmi2GetFMUstate\0";
    set_fmu_state: fmi2SetFMUstateTYPE = b"fmi2SetFMUstate\0";
    free_fmu_state: fmi2FreeFMUstateTYPE = b"fmi2FreeFMUstate\0";
    serialized_fmu_state_size: fmi2SerializedFMUstateSizeTYPE = b"fmi2SerializedFMUstateSize\0";
    serialize_fmu_state: fmi2SerializeFMUstateTYPE = b"fmi2SerializeFMUstate\0";
    de_serialize_fmu_state: fmi2DeSerializeFMUstateTYPE = b"fmi2DeSerializeFMUstate\0";
    get_directional_derivative: fmi2GetDirectionalDerivativeTYPE = b"fmi2GetDirectionalDerivative\0";
    set_real_input_derivatives: fmi2SetRealInputDerivativesTYPE = b"fmi2SetRealInputDerivatives\0";
    get_real_output_derivatives: fmi2GetRealOutputDerivativesTYPE = b"fmi2GetRealOutputDerivatives\0";
    do_step: fmi2DoStepTYPE = b"fmi2DoStep\0";
    cancel_step: fmi2CancelStepTYPE = b"fmi2CancelStep\0";
    get_status: fmi2GetStatusTYPE = b"fmi2GetStatus\0";
    get_real_status: fmi2GetRealStatusTYPE = b"fmi2GetRealStatus\0";
    get_integer_status: fmi2GetIntegerStatusTYPE = b"fmi2GetIntegerStatus\0";
    get_boolean_status: fmi2GetBooleanStatusTYPE = b"fmi2GetBooleanStatus\0";
    get_string_status: fmi2GetStringStatusTYPE = b"fmi2GetStringStatus\0";
}

/// The loaded library of FMU `name` (one of [`FMUS`] or [`EXTERNAL`]), loaded once per process and
/// never unloaded.
pub fn api(name: &str) -> &'static Api {
    static APIS: OnceLock<Mutex<HashMap<String, &'static Api>>> = OnceLock::new();
    let mut apis = APIS
        .get_or_init(Default::default)
        .lock()
        .unwrap_or_else(|e| e.into_inner());
    let name: &'static str = FMUS
        .iter()
        .chain(&EXTERNAL)
        .find(|n| **n == name)
        .unwrap_or_else(|| panic!("unknown FMU {name}"));
    if let Some(a) = apis.get(name).copied() {
        return a;
    }
    let a: &'static Api = Box::leak(Box::new(Api::open(name)));
    apis.insert(name.to_owned(), a);
    a
}

// ---------------------------------------------------------------------------------------------
// The interface contract from modelDescription/<Name>.xml
// ---------------------------------------------------------------------------------------------

/// The FMI type of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ty {
    Real,
    Integer,
    Boolean,
    String,
}

/// One `<ScalarVariable>` of the committed modelDescription.xml.
#[derive(Debug, Clone)]
pub struct Var {
    pub name: String,
    pub vr: u32,
    pub ty: Ty,
    pub causality: String,
    pub variability: String,
    pub start: Option<f64>,
    pub min: Option<f64>,
}

impl Var {
    pub fn is_input(&self) -> bool {
        self.causality == "input"
    }
    pub fn is_output(&self) -> bool {
        self.causality == "output"
    }
    pub fn is_parameter(&self) -> bool {
        self.causality == "parameter"
    }
}

fn attr(tag: &str, name: &str) -> Option<String> {
    let key = format!(" {name}=\"");
    let i = tag.find(&key)? + key.len();
    let j = tag[i..].find('"')? + i;
    Some(tag[i..j].to_owned())
}

/// GUID and variables of `modelDescription/<name>.xml` (a tiny scanner: the file is generated).
pub fn model_description(name: &str) -> (String, Vec<Var>) {
    let path = workspace_root().join("modelDescription").join(format!("{name}.xml"));
    let xml = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let root = xml.find("<fmiModelDescription").expect("root element");
    let guid = attr(&xml[root..], "guid").expect("guid");
    let mut vars = Vec::new();
    for block in xml.split("<ScalarVariable").skip(1) {
        let end = block.find("</ScalarVariable>").expect("closed ScalarVariable");
        let block = &block[..end];
        let head = &block[..block.find('>').expect("tag end")];
        let (ty, body) = [
            ("<Real", Ty::Real),
            ("<Integer", Ty::Integer),
            ("<Boolean", Ty::Boolean),
            ("<String", Ty::String),
        ]
        .iter()
        .find_map(|(t, ty)| block.find(t).map(|i| (*ty, &block[i..])))
        .expect("a type element");
        vars.push(Var {
            name: attr(head, "name").expect("name"),
            vr: attr(head, "valueReference").expect("vr").parse().expect("vr number"),
            ty,
            causality: attr(head, "causality").unwrap_or_else(|| "local".into()),
            variability: attr(head, "variability").unwrap_or_else(|| "continuous".into()),
            start: attr(body, "start")
                .filter(|_| ty != Ty::String)
                .map(|s| match s.as_str() {
                    "true" => 1.0,
                    "false" => 0.0,
                    number => number.parse().expect("start number"),
                }),
            min: attr(body, "min").map(|s| s.parse().expect("min number")),
        });
    }
    (guid, vars)
}

impl Api {
    /// The variable called `name`.
    pub fn var(&self, name: &str) -> &Var {
        self.vars
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("{}: no variable {name}", self.name))
    }

    /// Its value reference.
    pub fn vr(&self, name: &str) -> u32 {
        self.var(name).vr
    }

    /// Variables matching `f`.
    pub fn vars_where(&self, f: impl Fn(&Var) -> bool) -> Vec<&Var> {
        self.vars.iter().filter(|v| f(v)).collect()
    }

    /// Value references of the Real outputs.
    pub fn real_outputs(&self) -> Vec<u32> {
        self.vars_where(|v| v.is_output() && v.ty == Ty::Real)
            .iter()
            .map(|v| v.vr)
            .collect()
    }
}

// ---------------------------------------------------------------------------------------------
// The master's logger
// ---------------------------------------------------------------------------------------------

/// A logged message: its level (Error for fmi2Error/fmi2Fatal, Warn, Trace for fmi2Discard, Info
/// for fmi2OK) and text, as delivered through fmi-sys's C logger.
pub type Logged = (log::Level, String);

static LOGS: Mutex<Option<HashMap<String, Vec<Logged>>>> = Mutex::new(None);

struct Capture;

impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }
    fn log(&self, record: &log::Record) {
        let mut logs = LOGS.lock().unwrap_or_else(|e| e.into_inner());
        let v = logs
            .get_or_insert_with(HashMap::new)
            .entry(record.target().to_owned())
            .or_default();
        // Bounded: a long fuzz run must not grow without limit.
        if v.len() >= 4096 {
            v.drain(..2048);
        }
        v.push((record.level(), record.args().to_string()));
    }
    fn flush(&self) {}
}

static CAPTURE: Capture = Capture;

/// Installs the capturing `log` logger (once per process).
pub fn capture() {
    static INIT: Once = Once::new();
    INIT.call_once(|| {
        if log::set_logger(&CAPTURE).is_ok() {
            log::set_max_level(log::LevelFilter::Trace);
        }
    });
}

/// Everything logged so far for instance `name`.
pub fn logs_of(name: &str) -> Vec<Logged> {
    let logs = LOGS.lock().unwrap_or_else(|e| e.into_inner());
    logs.as_ref().and_then(|m| m.get(name)).cloned().unwrap_or_default()
}

/// Forgets the messages of instance `name`.
pub fn clear_logs(name: &str) {
    let mut logs = LOGS.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(m) = logs.as_mut() {
        m.remove(name);
    }
}

/// The error messages of instance `name`.
pub fn errors_of(name: &str) -> Vec<String> {
    logs_of(name)
        .into_iter()
        .filter(|(l, _)| *l == log::Level::Error)
        .map(|(_, m)| m)
        .collect()
}

/// The last message of instance `name` at `level`.
pub fn last_at(name: &str, level: log::Level) -> Option<String> {
    logs_of(name)
        .into_iter()
        .rev()
        .find(|(l, _)| *l == level)
        .map(|(_, m)| m)
}

/// The last error message of instance `name` (panics if none).
pub fn last_error(name: &str) -> String {
    last_at(name, log::Level::Error).unwrap_or_else(|| panic!("no error was logged for {name}"))
}

unsafe extern "C" fn no_alloc(_n: usize, _size: usize) -> *mut c_void {
    null_mut()
}
unsafe extern "C" fn no_free(_p: *mut c_void) {}

/// Callbacks as a typical master passes them: fmi-sys's variadic logger, dummy allocators.
pub fn callbacks() -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: Some(fmi_sys::fmi2::logger::callback_logger_handler),
        allocateMemory: Some(no_alloc),
        freeMemory: Some(no_free),
        stepFinished: None,
        componentEnvironment: null_mut(),
    }
}

/// Callbacks that live as long as the process (the spec lets the FMU keep the pointer).
pub fn static_callbacks() -> &'static fmi2CallbackFunctions {
    static F: OnceLock<CallbackBox> = OnceLock::new();
    &F.get_or_init(|| CallbackBox(callbacks())).0
}

struct CallbackBox(fmi2CallbackFunctions);
// SAFETY: the struct holds only function pointers and a NULL environment.
unsafe impl Send for CallbackBox {}
// SAFETY: as above; it is never mutated.
unsafe impl Sync for CallbackBox {}

pub fn cstr(s: &str) -> CString {
    CString::new(s).expect("no NUL in test strings")
}

/// A process-unique instance name with `prefix` (so logs of parallel tests never mix).
pub fn unique_name(prefix: &str) -> String {
    use std::sync::atomic::{AtomicUsize, Ordering};
    static N: AtomicUsize = AtomicUsize::new(0);
    format!("{prefix}#{}", N.fetch_add(1, Ordering::Relaxed))
}

// ---------------------------------------------------------------------------------------------
// One instance
// ---------------------------------------------------------------------------------------------

/// One instance of a loaded FMU; `fmi2FreeInstance` on drop.
pub struct Fmu {
    pub api: &'static Api,
    pub c: fmi2Component,
    pub name: String,
}

// SAFETY: an FMI instance may be driven from any thread as long as calls are not concurrent
// (FMI 2.0 section 2.1.5); `Fmu` is not `Sync`, so one thread at a time calls it.
unsafe impl Send for Fmu {}

impl Fmu {
    /// A new Co-Simulation instance with the right GUID and a resource location, `loggingOn` = false.
    pub fn new(fmu: &str) -> Fmu {
        Self::with(fmu, false, Some("file:///tmp/resources"))
    }

    /// A new instance with the given `loggingOn` and `fmuResourceLocation` (None → NULL).
    pub fn with(fmu: &str, logging_on: bool, resources: Option<&str>) -> Fmu {
        Self::named(fmu, &unique_name(fmu), logging_on, resources)
    }

    /// A new instance called `name` (which must be unique in the process, its logs are keyed by it).
    pub fn named(fmu: &str, name: &str, logging_on: bool, resources: Option<&str>) -> Fmu {
        capture();
        let api = api(fmu);
        let name = name.to_owned();
        let (n, g) = (cstr(&name), cstr(&api.guid));
        let r = resources.map(cstr);
        // SAFETY: valid strings and callbacks that outlive the instance.
        let c = unsafe {
            (api.instantiate)(
                n.as_ptr(),
                fmi2Type_fmi2CoSimulation,
                g.as_ptr(),
                r.as_ref().map_or(null(), |r| r.as_ptr()),
                static_callbacks(),
                0,
                logging_on as fmi2Boolean,
            )
        };
        assert!(
            !c.is_null(),
            "fmi2Instantiate({name}) returned NULL: {:?}",
            logs_of(&name)
        );
        Fmu { api, c, name }
    }

    pub fn vr(&self, name: &str) -> u32 {
        self.api.vr(name)
    }

    pub fn last_error(&self) -> String {
        last_error(&self.name)
    }

    pub fn errors(&self) -> Vec<String> {
        errors_of(&self.name)
    }

    pub fn logs(&self) -> Vec<Logged> {
        logs_of(&self.name)
    }

    /// Asserts that the last logged error contains every needle.
    pub fn assert_error(&self, needles: &[&str]) {
        let e = self.last_error();
        for n in needles {
            assert!(e.contains(n), "{}: error {e:?} lacks {n:?}", self.name);
        }
    }

    pub fn setup(&self, t0: f64, stop: Option<f64>) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { (self.api.setup_experiment)(self.c, 0, 0.0, t0, stop.is_some() as i32, stop.unwrap_or(0.0)) }
    }

    pub fn enter_init(&self) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { (self.api.enter_initialization_mode)(self.c) }
    }

    pub fn exit_init(&self) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { (self.api.exit_initialization_mode)(self.c) }
    }

    /// setupExperiment(t0 = 0, no stop time), enter + exit initialization; asserts OK.
    pub fn init(&self) {
        assert_eq!(self.setup(0.0, None), OK, "{:?}", self.errors());
        assert_eq!(self.enter_init(), OK, "{:?}", self.errors());
        assert_eq!(self.exit_init(), OK, "{:?}", self.errors());
    }

    pub fn terminate(&self) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { (self.api.terminate)(self.c) }
    }

    pub fn reset(&self) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { (self.api.reset)(self.c) }
    }

    pub fn step(&self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { (self.api.do_step)(self.c, t, h, 0) }
    }

    pub fn step_with(&self, t: f64, h: f64, no_set_prior: bool) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { (self.api.do_step)(self.c, t, h, no_set_prior as fmi2Boolean) }
    }

    pub fn set_reals(&self, vr: &[u32], v: &[f64]) -> fmi2Status {
        assert_eq!(vr.len(), v.len());
        // SAFETY: live instance, arrays of nvr elements.
        unsafe { (self.api.set_real)(self.c, vr.as_ptr(), vr.len(), v.as_ptr()) }
    }

    pub fn set_real(&self, name: &str, v: f64) -> fmi2Status {
        self.set_reals(&[self.vr(name)], &[v])
    }

    pub fn set_int(&self, name: &str, v: i32) -> fmi2Status {
        let vr = self.vr(name);
        // SAFETY: live instance, one element.
        unsafe { (self.api.set_integer)(self.c, &vr, 1, &v) }
    }

    pub fn get_reals(&self, vr: &[u32]) -> (fmi2Status, Vec<f64>) {
        let mut v = vec![-12345.0; vr.len()];
        // SAFETY: live instance, arrays of nvr elements.
        let s = unsafe { (self.api.get_real)(self.c, vr.as_ptr(), vr.len(), v.as_mut_ptr()) };
        (s, v)
    }

    pub fn try_real(&self, name: &str) -> (fmi2Status, f64) {
        let (s, v) = self.get_reals(&[self.vr(name)]);
        (s, v[0])
    }

    /// The Real called `name`; asserts OK.
    pub fn real(&self, name: &str) -> f64 {
        let (s, v) = self.try_real(name);
        assert_eq!(s, OK, "{}: fmi2GetReal({name}): {:?}", self.name, self.errors());
        v
    }

    /// Every Real output; asserts OK.
    pub fn outputs(&self) -> Vec<f64> {
        let (s, v) = self.get_reals(&self.api.real_outputs());
        assert_eq!(s, OK, "{}: fmi2GetReal(outputs): {:?}", self.name, self.errors());
        v
    }

    pub fn time(&self) -> (fmi2Status, f64) {
        let mut t = f64::NAN;
        // SAFETY: live instance, valid out pointer.
        let s = unsafe { (self.api.get_real_status)(self.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t) };
        (s, t)
    }

    pub fn get_state(&self) -> (fmi2Status, fmi2FMUstate) {
        let mut s: fmi2FMUstate = null_mut();
        // SAFETY: live instance, valid out pointer.
        let st = unsafe { (self.api.get_fmu_state)(self.c, &mut s) };
        (st, s)
    }

    /// `fmi2GetFMUstate`; asserts OK.
    pub fn state(&self) -> fmi2FMUstate {
        let (st, s) = self.get_state();
        assert_eq!(st, OK, "{:?}", self.errors());
        assert!(!s.is_null());
        s
    }

    pub fn set_state(&self, s: fmi2FMUstate) -> fmi2Status {
        // SAFETY: live instance; `s` is whatever the test wants to pass.
        unsafe { (self.api.set_fmu_state)(self.c, s) }
    }

    /// `fmi2FreeFMUstate`; asserts OK and that the slot was cleared.
    pub fn free_state(&self, mut s: fmi2FMUstate) {
        // SAFETY: live instance, valid slot.
        assert_eq!(unsafe { (self.api.free_fmu_state)(self.c, &mut s) }, OK);
        assert!(s.is_null());
    }

    /// Serialized bytes of `s`; asserts OK.
    pub fn serialize(&self, s: fmi2FMUstate) -> Vec<fmi2Byte> {
        let mut size = 0usize;
        assert_eq!(
            // SAFETY: live instance, valid out pointer.
            unsafe { (self.api.serialized_fmu_state_size)(self.c, s, &mut size) },
            OK
        );
        let mut buf = vec![0 as fmi2Byte; size];
        assert_eq!(
            // SAFETY: `buf` has `size` bytes.
            unsafe { (self.api.serialize_fmu_state)(self.c, s, buf.as_mut_ptr(), size) },
            OK
        );
        buf
    }

    pub fn deserialize(&self, bytes: &[fmi2Byte]) -> (fmi2Status, fmi2FMUstate) {
        let mut s: fmi2FMUstate = null_mut();
        // SAFETY: `bytes` is readable for its length.
        let st = unsafe { (self.api.de_serialize_fmu_state)(self.c, bytes.as_ptr(), bytes.len(), &mut s) };
        (st, s)
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: the instance is live and freed exactly once.
        unsafe { (self.api.free_instance)(self.c) };
        clear_logs(&self.name);
    }
}

/// f64 vectors compared bit for bit.
pub fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// n steps of h from t0, setting `input` to u(t) before each: the bits of every Real output at every
/// communication point (the fingerprint of a run, compared bit for bit after restores and resets).
pub fn output_bits(i: &Fmu, t0: f64, n: usize, h: f64, input: &str, u: impl Fn(f64) -> f64) -> Vec<u64> {
    let mut out = Vec::new();
    let mut t = t0;
    for _ in 0..n {
        assert_eq!(i.set_real(input, u(t)), OK);
        out.extend(bits(&i.outputs()));
        assert_eq!(i.step(t, h), OK, "{:?}", i.errors());
        t += h;
    }
    out.extend(bits(&i.outputs()));
    out
}

// ---------------------------------------------------------------------------------------------
// Random call sequences (property tests and the fuzz target)
// ---------------------------------------------------------------------------------------------

/// A Real value class: ordinary, extreme or non-finite.
pub fn real_value(class: u8, x: f64) -> f64 {
    match class % 8 {
        0 => f64::NAN,
        1 => f64::INFINITY,
        2 => f64::NEG_INFINITY,
        3 => x * 1e300,
        4 => 0.0,
        5 => -x.abs(),
        _ => x,
    }
}

/// One call of a random sequence; indices are reduced modulo what they index.
#[derive(Debug, Clone)]
pub enum Op {
    Setup {
        t0: f64,
        stop: Option<f64>,
    },
    EnterInit,
    ExitInit,
    /// `fmi2SetReal` of variable `var` (index into the table, or an unknown vr if past the end).
    SetReal {
        var: u16,
        class: u8,
        x: f64,
    },
    SetInteger {
        var: u16,
        x: i32,
    },
    SetBoolean {
        var: u16,
        x: i32,
    },
    GetReal {
        var: u16,
    },
    GetOutputs,
    GetInteger {
        var: u16,
    },
    GetBoolean {
        var: u16,
    },
    GetString {
        var: u16,
    },
    SetString {
        var: u16,
        utf8: bool,
    },
    /// `fmi2DoStep` at the FMU's time (or `dt` off it) with step `h`.
    DoStep {
        h: f64,
        dt: f64,
        no_set_prior: bool,
    },
    Terminate,
    Reset,
    GetState,
    SetState {
        slot: u8,
    },
    FreeState {
        slot: u8,
    },
    Serialize {
        slot: u8,
        corrupt: Option<u16>,
    },
    DebugLogging {
        on: bool,
        which: u8,
    },
    Status {
        kind: u8,
    },
    NullArrays {
        which: u8,
    },
    Unsupported {
        which: u8,
    },
    /// A structure-aware crafted FMU state ([`state_tree`]): a saved (or the current) state,
    /// decoded, mutated in 1–3 places chosen by `seed`, re-encoded with a valid checksum, then
    /// deserialized; if accepted, it is restored and used, then the instance is put back.
    CraftState {
        slot: u8,
        seed: u64,
    },
}

/// Decodes a byte string into ops (the fuzz target's input format; never fails).
pub fn decode_ops(data: &[u8]) -> Vec<Op> {
    let mut r = Bytes { data, pos: 0 };
    let mut ops = Vec::new();
    while r.pos < data.len() && ops.len() < 256 {
        let op = match r.u8() % 23 {
            0 => Op::Setup {
                t0: r.small_f64(),
                stop: r.bool().then(|| r.small_f64() * 10.0),
            },
            1 => Op::EnterInit,
            2 => Op::ExitInit,
            3 => Op::SetReal {
                var: r.u16(),
                class: r.u8(),
                x: r.small_f64(),
            },
            4 => Op::SetInteger {
                var: r.u16(),
                x: r.i32(),
            },
            5 => Op::SetBoolean {
                var: r.u16(),
                x: r.i32(),
            },
            6 => Op::GetReal { var: r.u16() },
            7 => Op::GetOutputs,
            8 => Op::GetInteger { var: r.u16() },
            9 => Op::GetBoolean { var: r.u16() },
            10 => Op::GetString { var: r.u16() },
            11 => Op::SetString {
                var: r.u16(),
                utf8: r.bool(),
            },
            12..=14 => Op::DoStep {
                h: real_value(r.u8() | 4, r.small_f64() * 1e-2),
                dt: if r.u8() < 16 { r.small_f64() } else { 0.0 },
                no_set_prior: r.bool(),
            },
            15 => Op::Terminate,
            16 => Op::Reset,
            17 => Op::GetState,
            18 => Op::SetState { slot: r.u8() },
            19 => Op::FreeState { slot: r.u8() },
            20 => Op::Serialize {
                slot: r.u8(),
                corrupt: r.bool().then(|| r.u16()),
            },
            21 => Op::DebugLogging {
                on: r.bool(),
                which: r.u8(),
            },
            _ => match r.u8() % 4 {
                0 => Op::Status { kind: r.u8() },
                1 => Op::NullArrays { which: r.u8() },
                2 => Op::Unsupported { which: r.u8() },
                _ => Op::CraftState {
                    slot: r.u8(),
                    seed: u64::from(r.u16()) << 16 | u64::from(r.u16()),
                },
            },
        };
        ops.push(op);
    }
    ops
}

struct Bytes<'a> {
    data: &'a [u8],
    pos: usize,
}

impl Bytes<'_> {
    fn u8(&mut self) -> u8 {
        let b = self.data.get(self.pos).copied().unwrap_or(0);
        self.pos += 1;
        b
    }
    fn u16(&mut self) -> u16 {
        u16::from_le_bytes([self.u8(), self.u8()])
    }
    fn i32(&mut self) -> i32 {
        i32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }
    fn bool(&mut self) -> bool {
        self.u8() & 1 == 1
    }
    /// A value in [-1, 1) with 16 bits of resolution.
    fn small_f64(&mut self) -> f64 {
        self.u16() as f64 / 32768.0 - 1.0
    }
}

/// What the driver knows the instance's state-machine state to be (spec 4.2.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    Instantiated,
    Init,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
}

/// The driver's model of one instance: phase, time, stop time.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Shadow {
    phase: Phase,
    time: f64,
    stop: Option<f64>,
}

impl Shadow {
    const FRESH: Shadow = Shadow {
        phase: Phase::Instantiated,
        time: 0.0,
        stop: None,
    };
}

/// The instance's FMU state, serialized (to compare "before" and "after" a failed call).
fn snapshot_bytes(inst: &Fmu) -> Vec<fmi2Byte> {
    let s = inst.state();
    let b = inst.serialize(s);
    inst.free_state(s);
    b
}

/// What a call must return, as far as the driver can tell.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Expect {
    Ok,
    Error,
    Discard,
    Any,
}

/// Uses an FMU state the FMU accepted from a crafted blob: it must restore, every Real output read
/// with fmi2OK must be finite, and a step from its time must return a valid status (and return at
/// all: the work of every call is bounded).
fn use_crafted(inst: &Fmu, crafted: fmi2FMUstate) -> Result<(), String> {
    let s = inst.set_state(crafted);
    if s != OK {
        return Err(format!(
            "an accepted FMU state could not be restored ({}): {:?}",
            status_name(s),
            inst.errors().last()
        ));
    }
    let outputs = inst.api.real_outputs();
    let finite = |when: &str| {
        let (s, v) = inst.get_reals(&outputs);
        if s == OK && v.iter().any(|x| !x.is_finite()) {
            Err(format!(
                "accepted crafted state: outputs {when} returned fmi2OK with {v:?}"
            ))
        } else {
            Ok(())
        }
    };
    finite("after restoring")?;
    let (_, t) = inst.time();
    let s = inst.step(t, 1e-3);
    if !is_valid_status(s) || s == PENDING || s == FATAL {
        return Err(format!("accepted crafted state: fmi2DoStep returned {s}"));
    }
    finite("after a step")
}

/// Runs `ops` on a fresh instance of `fmu`, checking after every call:
/// - the status is one of the FMI statuses and never `fmi2Pending` or `fmi2Fatal`;
/// - every fmi2Error comes with a logged error message;
/// - calls that are illegal in the current state (or have illegal arguments) return fmi2Error, and
///   calls that are always legal return fmi2OK;
/// - a failed call leaves the instance unchanged (its serialized FMU state is byte-identical), except
///   where the spec moves it to the Error state (a model failure in init or a step);
/// - every Real read with fmi2OK is finite;
/// - `fmi2LastSuccessfulTime` equals the time of the last accepted step;
/// - a serialize → deserialize round trip is byte-identical; corrupted blobs are rejected.
///
/// Returns a description of the first broken invariant.
pub fn run_ops(fmu: &str, ops: &[Op]) -> Result<(), String> {
    let inst = Fmu::new(fmu);
    let mut saved: Vec<(fmi2FMUstate, Shadow)> = Vec::new();
    let result = drive(&inst, ops, &mut saved);
    for (s, _) in saved {
        inst.free_state(s);
    }
    result
}

fn drive(inst: &Fmu, ops: &[Op], saved: &mut Vec<(fmi2FMUstate, Shadow)>) -> Result<(), String> {
    use Expect::{Any, Error as Err_, Ok as Ok_};
    let api = inst.api;
    let nvars = api.vars.len();
    let mut sh = Shadow::FRESH;
    let pick = |var: u16| -> Option<&'static Var> {
        let i = var as usize % (nvars + 2);
        api.vars.get(i)
    };
    let vr_of = |var: u16| pick(var).map_or(9999 + var as u32 % 7, |v| v.vr);
    for (k, op) in ops.iter().enumerate() {
        let before = sh;
        let ctx = |what: &str| format!("op {k} {op:?} in {before:?}: {what}");
        let writable = matches!(before.phase, Phase::Instantiated | Phase::Init | Phase::StepComplete);
        let readable = before.phase != Phase::Instantiated;
        let errors_before = inst.errors().len();
        let blob_before = snapshot_bytes(inst);
        // May this op legitimately change the instance while returning fmi2Error?
        let mut may_enter_error = false;
        let (status, expect) = match op {
            Op::Setup { t0, stop } => {
                let s = inst.setup(*t0, *stop);
                if s == OK {
                    sh.time = *t0;
                    sh.stop = *stop;
                }
                let bad = before.phase != Phase::Instantiated || stop.is_some_and(|e| e < *t0);
                (s, if bad { Err_ } else { Ok_ })
            }
            Op::EnterInit => {
                let s = inst.enter_init();
                if s == OK {
                    sh.phase = Phase::Init;
                }
                (s, if before.phase == Phase::Instantiated { Ok_ } else { Err_ })
            }
            Op::ExitInit => {
                let s = inst.exit_init();
                match s {
                    OK | WARNING => sh.phase = Phase::StepComplete,
                    ERROR if before.phase == Phase::Init => {
                        sh.phase = Phase::Error;
                        may_enter_error = true;
                    }
                    _ => {}
                }
                (s, if before.phase == Phase::Init { Any } else { Err_ })
            }
            Op::SetReal { var, class, x } => {
                let v = real_value(*class, *x);
                let s = inst.set_reals(&[vr_of(*var)], &[v]);
                let unknown = pick(*var).is_none_or(|v| v.ty != Ty::Real);
                let bad = !v.is_finite() || !writable || unknown || pick(*var).is_some_and(|v| v.is_output());
                (s, if bad { Err_ } else { Any })
            }
            Op::SetInteger { var, x } => {
                let vr = vr_of(*var);
                // SAFETY: live instance, one element.
                let s = unsafe { (api.set_integer)(inst.c, &vr, 1, x) };
                let known = pick(*var).is_some_and(|v| v.ty == Ty::Integer);
                let ok = known && matches!(before.phase, Phase::Instantiated | Phase::Init);
                // gain_units accepts any Integer; exit_initialization validates it.
                (s, if ok { Ok_ } else { Err_ })
            }
            Op::SetBoolean { var, x } => {
                let vr = vr_of(*var);
                // SAFETY: live instance, one element.
                let s = unsafe { (api.set_boolean)(inst.c, &vr, 1, x) };
                // The Boolean variables (the controller's wrap_angle_errors) are fixed parameters.
                let ok = pick(*var).is_some_and(|v| v.ty == Ty::Boolean && v.is_parameter())
                    && matches!(before.phase, Phase::Instantiated | Phase::Init);
                (s, if ok { Ok_ } else { Err_ })
            }
            Op::GetReal { var } => {
                let vr = vr_of(*var);
                let (s, v) = inst.get_reals(&[vr]);
                if s == OK && !v[0].is_finite() {
                    return Err(ctx(&format!("fmi2GetReal(vr {vr}) returned fmi2OK with {}", v[0])));
                }
                let unknown = pick(*var).is_none_or(|v| v.ty != Ty::Real);
                (s, if !readable || unknown { Err_ } else { Any })
            }
            Op::GetOutputs => {
                let (s, v) = inst.get_reals(&api.real_outputs());
                if s == OK && v.iter().any(|x| !x.is_finite()) {
                    return Err(ctx(&format!("outputs returned fmi2OK with non-finite values {v:?}")));
                }
                (s, if readable { Any } else { Err_ })
            }
            Op::GetInteger { var } => {
                let vr = vr_of(*var);
                let mut v = 0;
                // SAFETY: live instance, one element.
                let s = unsafe { (api.get_integer)(inst.c, &vr, 1, &mut v) };
                let unknown = pick(*var).is_none_or(|v| v.ty != Ty::Integer);
                (s, if !readable || unknown { Err_ } else { Any })
            }
            Op::GetBoolean { var } => {
                let vr = vr_of(*var);
                let mut v = 0;
                // SAFETY: live instance, one element.
                let s = unsafe { (api.get_boolean)(inst.c, &vr, 1, &mut v) };
                let known = pick(*var).is_some_and(|v| v.ty == Ty::Boolean);
                (s, if known && readable { Ok_ } else { Err_ })
            }
            Op::GetString { var } => {
                let vr = vr_of(*var);
                let mut v: fmi2String = null();
                // SAFETY: live instance, one element.
                let s = unsafe { (api.get_string)(inst.c, &vr, 1, &mut v) };
                let known = pick(*var).is_some_and(|v| v.ty == Ty::String);
                if s == OK && v.is_null() {
                    return Err(ctx("fmi2GetString returned fmi2OK with a NULL string"));
                }
                (s, if known && readable { Ok_ } else { Err_ })
            }
            Op::SetString { var, utf8 } => {
                let vr = vr_of(*var);
                // A file name that does not exist: a later fmi2ExitInitializationMode may fail on it.
                let bytes: &[u8] = if *utf8 { b"no-such-file.csv\0" } else { b"\xff\xfe\0" };
                let p = bytes.as_ptr().cast::<std::os::raw::c_char>();
                // SAFETY: live instance, one NUL-terminated string.
                let s = unsafe { (api.set_string)(inst.c, &vr, 1, &p) };
                // The String variables are fixed parameters.
                let ok = *utf8
                    && pick(*var).is_some_and(|v| v.ty == Ty::String && v.is_parameter())
                    && matches!(before.phase, Phase::Instantiated | Phase::Init);
                (s, if ok { Ok_ } else { Err_ })
            }
            Op::DoStep { h, dt, no_set_prior } => {
                let t = before.time + dt;
                let s = inst.step_with(t, *h, *no_set_prior);
                // A step the model refuses up front (more substeps than its cap) is a usage error
                // that changes nothing; a model failure moves the instance to Error.
                let refused = s == ERROR && snapshot_bytes(inst) == blob_before;
                let args_ok = h.is_finite() && *h > 0.0 && *dt == 0.0;
                let past_stop = before
                    .stop
                    .is_some_and(|stop| t + h > stop + 1e-9 * stop.abs().max(1.0));
                let legal = before.phase == Phase::StepComplete && args_ok && !past_stop;
                match s {
                    OK | WARNING if legal => sh.time = t + h,
                    DISCARD if legal => sh.phase = Phase::StepFailed,
                    ERROR if legal && !refused => {
                        sh.phase = Phase::Error;
                        may_enter_error = true;
                    }
                    _ => {}
                }
                (s, if legal { Any } else { Err_ })
            }
            Op::Terminate => {
                let s = inst.terminate();
                let ok = matches!(before.phase, Phase::StepComplete | Phase::StepFailed);
                if s == OK {
                    sh.phase = Phase::Terminated;
                }
                (s, if ok { Ok_ } else { Err_ })
            }
            Op::Reset => {
                let s = inst.reset();
                if s == OK {
                    sh = Shadow::FRESH;
                }
                (s, Ok_)
            }
            Op::GetState => {
                let (s, st) = inst.get_state();
                if s == OK {
                    if saved.len() >= 8 {
                        let (old, _) = saved.remove(0);
                        inst.free_state(old);
                    }
                    saved.push((st, before));
                }
                (s, Ok_)
            }
            Op::SetState { slot } => {
                if saved.is_empty() {
                    (inst.set_state(null_mut()), Err_)
                } else {
                    let (st, shadow) = saved[*slot as usize % saved.len()];
                    let s = inst.set_state(st);
                    if s == OK {
                        sh = shadow;
                    }
                    (s, Ok_)
                }
            }
            Op::FreeState { slot } => {
                if saved.is_empty() {
                    let mut p: fmi2FMUstate = null_mut();
                    // SAFETY: a slot holding NULL: a no-op per the spec.
                    (unsafe { (api.free_fmu_state)(inst.c, &mut p) }, Ok_)
                } else {
                    let (mut st, _) = saved.remove(*slot as usize % saved.len());
                    // SAFETY: a live FMU state of this instance, freed once.
                    let s = unsafe { (api.free_fmu_state)(inst.c, &mut st) };
                    if !st.is_null() {
                        return Err(ctx("fmi2FreeFMUstate did not clear the slot"));
                    }
                    (s, Ok_)
                }
            }
            Op::Serialize { slot, corrupt } => {
                if saved.is_empty() {
                    continue;
                }
                let (st, shadow) = saved[*slot as usize % saved.len()];
                let mut bytes = inst.serialize(st);
                if let Some(c) = corrupt {
                    let i = *c as usize % bytes.len();
                    bytes[i] ^= 0x5a;
                }
                let (s, back) = inst.deserialize(&bytes);
                if corrupt.is_some() {
                    if !back.is_null() {
                        return Err(ctx(&format!("a corrupted blob was accepted ({})", status_name(s))));
                    }
                    (s, Err_)
                } else {
                    if s != OK || back.is_null() {
                        return Err(ctx(&format!("a valid blob was rejected: {:?}", inst.errors())));
                    }
                    if inst.serialize(back) != bytes {
                        return Err(ctx("serialize(deserialize(blob)) differs from blob"));
                    }
                    saved.push((back, shadow));
                    (s, Ok_)
                }
            }
            Op::DebugLogging { on, which } => {
                let cats = ["logAll", "logCalls", "logStatusWarning", "logNope"];
                let i = *which as usize % (cats.len() + 1);
                let s = if i == cats.len() {
                    // SAFETY: nCategories = 0 with NULL means "all".
                    unsafe { (api.set_debug_logging)(inst.c, *on as i32, 0, null()) }
                } else {
                    let c = cstr(cats[i]);
                    let p = c.as_ptr();
                    // SAFETY: one valid category string.
                    unsafe { (api.set_debug_logging)(inst.c, *on as i32, 1, &p) }
                };
                (s, if i == 3 { Err_ } else { Ok_ })
            }
            Op::Status { kind } => {
                let kind = *kind as u32 % 5;
                let (mut st, mut r, mut b) = (0, 0.0, 0);
                // SAFETY: valid out pointers.
                let s = unsafe {
                    match kind {
                        0 => (api.get_status)(inst.c, fmi2StatusKind_fmi2DoStepStatus, &mut st),
                        1 => (api.get_real_status)(inst.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut r),
                        2 => (api.get_boolean_status)(inst.c, fmi2StatusKind_fmi2Terminated, &mut b),
                        3 => (api.get_real_status)(inst.c, fmi2StatusKind_fmi2PendingStatus, &mut r),
                        _ => (api.get_status)(inst.c, 77, &mut st),
                    }
                };
                if s == OK && kind == 1 && r.to_bits() != before.time.to_bits() {
                    return Err(ctx(&format!("fmi2LastSuccessfulTime = {r}, expected {}", before.time)));
                }
                let allowed = matches!(
                    before.phase,
                    Phase::StepComplete | Phase::StepFailed | Phase::Terminated
                );
                // A status kind the FMU does not provide: fmi2Discard (FMI 2.0, 4.2.3).
                let expect = match (allowed, kind < 3) {
                    (false, _) => Err_,
                    (true, true) => Ok_,
                    (true, false) => Expect::Discard,
                };
                (s, expect)
            }
            Op::NullArrays { which } => {
                let vr = 0u32;
                // SAFETY: the FMU must reject the NULL arrays without touching them.
                let s = unsafe {
                    match which % 5 {
                        0 => (api.get_real)(inst.c, null(), 1, null_mut()),
                        1 => (api.set_real)(inst.c, &vr, 1, null()),
                        2 => (api.get_fmu_state)(inst.c, null_mut()),
                        3 => (api.set_debug_logging)(inst.c, 1, 2, null()),
                        _ => (api.serialized_fmu_state_size)(inst.c, null_mut(), null_mut()),
                    }
                };
                (s, Err_)
            }
            Op::CraftState { slot, seed } => {
                let base = if saved.is_empty() {
                    blob_before.clone()
                } else {
                    inst.serialize(saved[*slot as usize % saved.len()].0)
                };
                let mut tree = state_tree::to_tree(api.name, &base);
                let mut mix = state_tree::Mix(*seed);
                for _ in 0..1 + mix.below(3) {
                    state_tree::mutate(&mut tree, &mut mix, 3000);
                }
                let Some(blob) = state_tree::from_tree(api.name, &tree) else {
                    continue; // the mutation changed a type: nothing to deserialize
                };
                let (s, crafted) = inst.deserialize(&blob);
                if s == OK {
                    let back = inst.state();
                    let used = use_crafted(inst, crafted);
                    inst.free_state(crafted);
                    if inst.set_state(back) != OK {
                        return Err(ctx("cannot restore the instance after using a crafted state"));
                    }
                    inst.free_state(back);
                    used.map_err(|e| ctx(&e))?;
                } else if !crafted.is_null() {
                    return Err(ctx("a rejected blob returned an FMU state"));
                }
                (s, Any)
            }
            Op::Unsupported { which } => {
                let mut out = 0.0;
                let vr = 0u32;
                let order = 1;
                // SAFETY: valid pointers; these functions are unsupported and must say so.
                let s = unsafe {
                    match which % 4 {
                        0 => (api.cancel_step)(inst.c),
                        1 => (api.set_real_input_derivatives)(inst.c, &vr, 1, &order, &out),
                        2 => (api.get_real_output_derivatives)(inst.c, &vr, 1, &order, &mut out),
                        _ => (api.get_directional_derivative)(inst.c, &vr, 1, &vr, 1, &out, &mut out),
                    }
                };
                (s, Err_)
            }
        };
        if !is_valid_status(status) || status == PENDING || status == FATAL {
            return Err(ctx(&format!("invalid status {status}")));
        }
        match expect {
            Expect::Ok if status != OK => {
                return Err(ctx(&format!(
                    "expected fmi2OK, got {}: {:?}",
                    status_name(status),
                    inst.errors().last()
                )))
            }
            Expect::Error if status != ERROR => {
                return Err(ctx(&format!("expected fmi2Error, got {}", status_name(status))))
            }
            Expect::Discard if status != DISCARD => {
                return Err(ctx(&format!("expected fmi2Discard, got {}", status_name(status))))
            }
            _ => {}
        }
        if status == ERROR {
            if inst.errors().len() == errors_before {
                return Err(ctx("fmi2Error without a logged error message"));
            }
            if !may_enter_error && snapshot_bytes(inst) != blob_before {
                return Err(ctx(&format!(
                    "a call that failed with fmi2Error changed the instance: {}",
                    inst.last_error()
                )));
            }
        }
    }
    Ok(())
}
