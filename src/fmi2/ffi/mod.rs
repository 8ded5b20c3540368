//! The generic bodies of every FMI 2.0 common + Co-Simulation entry point.
//!
//! [`crate::export_fmi2!`] emits one `#[no_mangle] extern "C"` function per entry point that forwards
//! to the function of the same (snake_case) name here, instantiated for the FMU's model type.
//! Every function here is panic-proof (no unwinding reaches the caller), checks its pointers and the
//! state machine, and reports failures through the master's logger.

mod cosim;
mod fmu_state;
mod lifecycle;
mod values;

pub use cosim::{
    cancel_step, do_step, get_boolean_status, get_directional_derivative, get_integer_status,
    get_real_output_derivatives, get_real_status, get_status, get_string_status, set_real_input_derivatives,
    COMM_POINT_REL_TOLERANCE,
};
pub use fmu_state::{
    de_serialize_fmu_state, free_fmu_state, get_fmu_state, serialize_fmu_state, serialized_fmu_state_size,
    set_fmu_state,
};
pub use lifecycle::{
    enter_initialization_mode, exit_initialization_mode, free_instance, get_types_platform, get_version, instantiate,
    reset, set_debug_logging, setup_experiment, terminate,
};
pub use values::{get_boolean, get_integer, get_real, get_string, set_boolean, set_integer, set_real, set_string};

/// The raw FMI 2.0 C types (`fmi2Component`, `fmi2Status`, the `fmi2…TYPE` function typedefs, …),
/// re-exported so that FMU crates and the export macro need no direct `fmi-sys` dependency.
pub use fmi_sys::fmi2 as sys;

use std::ffi::CStr;

use sys::fmi2String;

use super::guard::{usage, Failure};

/// A NUL-terminated UTF-8 string argument; NULL and invalid UTF-8 are usage errors naming `what`.
///
/// # Safety
/// A non-null `p` must point to a NUL-terminated string that outlives `'a`.
pub(crate) unsafe fn c_str<'a>(p: fmi2String, what: &str) -> Result<&'a str, Failure> {
    if p.is_null() {
        return usage(format!("{what} is NULL"));
    }
    // SAFETY: forwarded contract.
    let s = unsafe { CStr::from_ptr(p) };
    match s.to_str() {
        Ok(s) => Ok(s),
        Err(e) => usage(format!("{what} is not valid UTF-8 ({e}): {:?}", s.to_string_lossy())),
    }
}

/// Formats up to 16 elements of a C array for call traces as a C programmer writes them,
/// `{1, 0.5, 3}` (`NULL` if the pointer is NULL).
///
/// # Safety
/// A non-null `p` must point to `n` readable elements.
pub(crate) unsafe fn show<T: std::fmt::Display>(p: *const T, n: usize) -> String {
    if n == 0 {
        return "{}".to_owned();
    }
    if p.is_null() {
        return "NULL".to_owned();
    }
    // SAFETY: forwarded contract (only the first 16 elements are read).
    let s = unsafe { std::slice::from_raw_parts(p, n.min(16)) };
    let items: Vec<String> = s.iter().map(ToString::to_string).collect();
    if n > 16 {
        format!("{{{}, ...}} ({n} elements)", items.join(", "))
    } else {
        format!("{{{}}}", items.join(", "))
    }
}

/// A pointer for call traces: `NULL` or `0x…`.
pub(crate) fn c_ptr<T>(p: *const T) -> String {
    if p.is_null() {
        "NULL".to_owned()
    } else {
        format!("{p:p}")
    }
}

/// A C string argument for call traces: `NULL`, or its text in double quotes (lossy UTF-8).
///
/// # Safety
/// A non-null `p` must point to a NUL-terminated string.
pub(crate) unsafe fn c_quoted(p: fmi2String) -> String {
    if p.is_null() {
        return "NULL".to_owned();
    }
    // SAFETY: forwarded contract.
    format!("\"{}\"", unsafe { CStr::from_ptr(p) }.to_string_lossy())
}
