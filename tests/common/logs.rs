//! The master's logger: fmi-sys's C variadic logger (`vsnprintf`, like fmpy); [`capture`] routes
//! every message into a per-instance-name buffer ([`logs_of`], [`last_error`]).

use std::collections::HashMap;
use std::ffi::{c_void, CString};
use std::ptr::null_mut;
use std::sync::{Mutex, Once, OnceLock};

use fmi_sys::fmi2::fmi2CallbackFunctions;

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
