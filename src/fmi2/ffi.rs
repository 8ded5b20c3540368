//! FMI 2.0's C functions, generic over the model: each converts its arguments (pointers pass
//! through, Booleans and status codes change type) and calls one body of [`crate::fmi::calls`]
//! with [`Fmi2`] as the face. [`crate::export_fmi2!`] emits one `#[no_mangle] extern "C"` function
//! per entry point forwarding here.

use std::os::raw::c_char;
use std::rc::Rc;

use crate::fmi::calls::{self, c_ptr, c_quoted, Request};
use crate::fmi::contract::CoSimModel;
use crate::fmi::face::Status;
use crate::fmi::log::Sink;
use crate::fmi::phase::Func;
use crate::fmi::table::{Boolean, Integer, Real};
use crate::fmi::Failure;

/// The raw FMI 2.0 C types (`fmi2Component`, `fmi2Status`, the `fmi2…TYPE` function typedefs, …),
/// re-exported so that FMU crates and the export macro need no direct `fmi-sys` dependency.
pub use fmi_sys::fmi2 as sys;
use sys::*;

use super::xml::file_uri_path;
use super::Fmi2;

fn st(s: Status) -> fmi2Status {
    s.code() as fmi2Status
}

/// `fmi2GetTypesPlatform`: `"default"`.
pub fn get_types_platform<M: CoSimModel>() -> *const c_char {
    fmi2TypesPlatform.as_ptr().cast()
}

/// `fmi2GetVersion`: `"2.0"`.
pub fn get_version<M: CoSimModel>() -> *const c_char {
    fmi2Version.as_ptr().cast()
}

/// The name of an `fmi2Type` value for traces and messages.
#[allow(non_upper_case_globals)]
fn type_name(t: fmi2Type) -> String {
    match t {
        fmi2Type_fmi2CoSimulation => "fmi2CoSimulation".to_owned(),
        fmi2Type_fmi2ModelExchange => "fmi2ModelExchange".to_owned(),
        _ => format!("unknown value {t}"),
    }
}

/// `fmi2Instantiate`.
///
/// # Safety
/// Pointer arguments must be NULL or valid as the FMI 2.0 standard describes.
pub unsafe fn instantiate<M: CoSimModel>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    fmu_resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    // SAFETY: a non-NULL `functions` points to a callback struct (forwarded contract).
    let f: Option<fmi2CallbackFunctions> = (!functions.is_null()).then(|| unsafe { *functions });
    let missing_callback = match &f {
        None => Some("functions"),
        Some(f) if f.logger.is_none() => Some("functions->logger"),
        Some(f) if f.allocateMemory.is_none() || f.freeMemory.is_none() => {
            Some("functions->allocateMemory or functions->freeMemory")
        }
        Some(_) => None,
    };
    let sink = f.and_then(|f| {
        let (callback, environment) = (f.logger?, f.componentEnvironment);
        // The name messages are filed under; NULL and invalid UTF-8 are refused by the core.
        // SAFETY: a non-NULL `instanceName` is a NUL-terminated string (forwarded contract).
        let valid = (!instance_name.is_null()).then(|| unsafe { std::ffi::CStr::from_ptr(instance_name) });
        let name = match valid.filter(|n| n.to_str().is_ok()) {
            Some(name) => name.to_owned(),
            None => c"(invalid instanceName)".to_owned(),
        };
        let sink: Sink = Rc::new(move |status, category, message| {
            // SAFETY: the master's callback, called as FMI 2.0 defines it; every string is a valid C
            // string that outlives the call, and the message has every `%` escaped, so no variadic
            // argument is ever read.
            unsafe {
                callback(
                    environment,
                    name.as_ptr(),
                    st(status),
                    category.as_ptr(),
                    message.as_ptr(),
                )
            }
        });
        Some(sink)
    });
    // SAFETY: a non-NULL location is a NUL-terminated string (forwarded contract).
    let location = (!fmu_resource_location.is_null()).then(|| {
        unsafe { std::ffi::CStr::from_ptr(fmu_resource_location) }
            .to_string_lossy()
            .into_owned()
    });
    let request = Request {
        instance_name,
        token: (fmu_guid, "fmuGUID"),
        resources: location.as_deref().and_then(file_uri_path),
        logging_on: logging_on != 0,
        sink,
        other_interface: (fmu_type != fmi2Type_fmi2CoSimulation).then(|| format!("fmuType {}", type_name(fmu_type))),
        missing_callback,
        event_mode_used: false,
        required_intermediate: Vec::new(),
    };
    let trace = || {
        // SAFETY: forwarded contract (NULL or NUL-terminated strings).
        let (name, guid, location) = unsafe {
            (
                c_quoted(instance_name),
                c_quoted(fmu_guid),
                c_quoted(fmu_resource_location),
            )
        };
        format!(
            "instanceName={name}, fmuType={}, fmuGUID={guid}, fmuResourceLocation={location}, functions={}, visible={visible}, loggingOn={logging_on}",
            type_name(fmu_type),
            c_ptr(functions)
        )
    };
    // SAFETY: forwarded contract.
    unsafe { calls::instantiate::<M, Fmi2>(request, trace) }
}

/// `fmi2FreeInstance`.
///
/// # Safety
/// As [`calls::free_instance`].
pub unsafe fn free_instance<M: CoSimModel>(c: fmi2Component) {
    // SAFETY: forwarded contract.
    unsafe { calls::free_instance::<M, Fmi2>(c) }
}

/// `fmi2SetDebugLogging`.
///
/// # Safety
/// As [`calls::set_debug_logging`].
pub unsafe fn set_debug_logging<M: CoSimModel>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n_categories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    st(unsafe { calls::set_debug_logging::<M, Fmi2>(c, logging_on != 0, n_categories, categories) })
}

/// `fmi2SetupExperiment`.
///
/// # Safety
/// As [`calls::setup_experiment`].
pub unsafe fn setup_experiment<M: CoSimModel>(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    let tolerance = (tolerance_defined != 0).then_some(tolerance);
    let stop = (stop_time_defined != 0).then_some(stop_time);
    // SAFETY: forwarded contract.
    st(unsafe { calls::setup_experiment::<M, Fmi2>(c, Func::SetupExperiment, tolerance, start_time, stop) })
}

/// Generic FMI 2.0 functions of one instance argument.
macro_rules! simple {
    ($($name:ident => $body:ident;)*) => {$(
        #[doc = concat!("`fmi2` ", stringify!($name), ".")]
        ///
        /// # Safety
        /// `c` must be NULL or a pointer some FMU handed out.
        pub unsafe fn $name<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
            // SAFETY: forwarded contract.
            st(unsafe { calls::$body::<M, Fmi2>(c) })
        }
    )*};
}

simple! {
    enter_initialization_mode => enter_initialization_mode;
    exit_initialization_mode => exit_initialization_mode;
    terminate => terminate;
    reset => reset;
}

/// The numeric getters and setters: one length for both arrays, passed twice.
macro_rules! numeric {
    ($($get:ident, $set:ident: $c:ty => $kind:ty, $gf:ident, $sf:ident;)*) => {$(
        #[doc = concat!("`fmi2", stringify!($gf), "`.")]
        ///
        /// # Safety
        /// Pointer arguments must be valid as the FMI 2.0 standard describes.
        pub unsafe fn $get<M: CoSimModel>(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut $c) -> fmi2Status {
            // SAFETY: forwarded contract.
            st(unsafe { calls::get::<M, Fmi2, $kind>(c, Func::$gf, vr, nvr, value, nvr) })
        }

        #[doc = concat!("`fmi2", stringify!($sf), "`.")]
        ///
        /// # Safety
        /// Pointer arguments must be valid as the FMI 2.0 standard describes.
        pub unsafe fn $set<M: CoSimModel>(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const $c) -> fmi2Status {
            // SAFETY: forwarded contract.
            st(unsafe { calls::set::<M, Fmi2, $kind>(c, Func::$sf, vr, nvr, value, nvr) })
        }
    )*};
}

numeric! {
    get_real, set_real: fmi2Real => Real, GetReal, SetReal;
    get_integer, set_integer: fmi2Integer => Integer, GetInteger, SetInteger;
    get_boolean, set_boolean: fmi2Boolean => Boolean, GetBoolean, SetBoolean;
}

/// `fmi2GetString`.
///
/// # Safety
/// Pointer arguments must be valid as the FMI 2.0 standard describes.
pub unsafe fn get_string<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    st(unsafe { calls::get_string::<M, Fmi2>(c, vr, nvr, value, nvr) })
}

/// `fmi2SetString`.
///
/// # Safety
/// Pointer arguments must be valid as the FMI 2.0 standard describes.
pub unsafe fn set_string<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    st(unsafe { calls::set_string::<M, Fmi2>(c, vr, nvr, value, nvr) })
}

/// `fmi2GetFMUstate`.
///
/// # Safety
/// Pointer arguments must be valid as the FMI 2.0 standard describes.
pub unsafe fn get_fmu_state<M: CoSimModel>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: forwarded contract.
    st(unsafe { calls::get_fmu_state::<M, Fmi2>(c, state) })
}

/// `fmi2SetFMUstate`.
///
/// # Safety
/// Pointer arguments must be valid as the FMI 2.0 standard describes.
pub unsafe fn set_fmu_state<M: CoSimModel>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    // SAFETY: forwarded contract.
    st(unsafe { calls::set_fmu_state::<M, Fmi2>(c, state) })
}

/// `fmi2FreeFMUstate`.
///
/// # Safety
/// Pointer arguments must be valid as the FMI 2.0 standard describes.
pub unsafe fn free_fmu_state<M: CoSimModel>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: forwarded contract.
    st(unsafe { calls::free_fmu_state::<M, Fmi2>(c, state) })
}

/// `fmi2SerializedFMUstateSize`.
///
/// # Safety
/// Pointer arguments must be valid as the FMI 2.0 standard describes.
pub unsafe fn serialized_fmu_state_size<M: CoSimModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    st(unsafe { calls::serialized_fmu_state_size::<M, Fmi2>(c, state, size) })
}

/// `fmi2SerializeFMUstate` (`fmi2Byte` is a C `char`: the bytes pass as they are).
///
/// # Safety
/// Pointer arguments must be valid as the FMI 2.0 standard describes.
pub unsafe fn serialize_fmu_state<M: CoSimModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    st(unsafe { calls::serialize_fmu_state::<M, Fmi2>(c, state, bytes.cast(), size) })
}

/// `fmi2DeSerializeFMUstate`.
///
/// # Safety
/// Pointer arguments must be valid as the FMI 2.0 standard describes.
pub unsafe fn de_serialize_fmu_state<M: CoSimModel>(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    st(unsafe { calls::de_serialize_fmu_state::<M, Fmi2>(c, bytes.cast(), size, state) })
}

/// `fmi2DoStep`.
///
/// # Safety
/// `c` must be NULL or a pointer some FMU handed out.
pub unsafe fn do_step<M: CoSimModel>(
    c: fmi2Component,
    t: fmi2Real,
    h: fmi2Real,
    no_set_prior: fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    st(unsafe { calls::do_step::<M, Fmi2>(c, t, h, no_set_prior != 0, None) })
}

/// The unsupported optional functions: each refused with its reason.
macro_rules! unsupported {
    ($($name:ident ( $($arg:ident : $ty:ty),* ) = $c_name:literal, $reason:literal;)*) => {$(
        #[doc = concat!("`", $c_name, "`: not supported (", $reason, ").")]
        ///
        /// # Safety
        /// `c` must be NULL or a pointer some FMU handed out.
        pub unsafe fn $name<M: CoSimModel>(c: fmi2Component, $(_: $ty),*) -> fmi2Status {
            // SAFETY: forwarded contract.
            st(unsafe { calls::refuse::<M, Fmi2>(c, $c_name, $reason) })
        }
    )*};
}

unsupported! {
    get_directional_derivative(a: *const fmi2ValueReference, b: usize, d: *const fmi2ValueReference, e: usize, f: *const fmi2Real, g: *mut fmi2Real)
        = "fmi2GetDirectionalDerivative", "providesDirectionalDerivative=\"false\"";
    set_real_input_derivatives(a: *const fmi2ValueReference, b: usize, d: *const fmi2Integer, e: *const fmi2Real)
        = "fmi2SetRealInputDerivatives", "canInterpolateInputs=\"false\": inputs are held constant over a step";
    get_real_output_derivatives(a: *const fmi2ValueReference, b: usize, d: *const fmi2Integer, e: *mut fmi2Real)
        = "fmi2GetRealOutputDerivatives", "maxOutputDerivativeOrder=\"0\"";
    cancel_step() = "fmi2CancelStep", "no step is ever pending: asynchronous stepping is not supported";
}

/// Name of a status kind for messages.
#[allow(non_upper_case_globals)]
fn kind_name(s: fmi2StatusKind) -> String {
    match s {
        fmi2StatusKind_fmi2DoStepStatus => "fmi2DoStepStatus".to_owned(),
        fmi2StatusKind_fmi2PendingStatus => "fmi2PendingStatus".to_owned(),
        fmi2StatusKind_fmi2LastSuccessfulTime => "fmi2LastSuccessfulTime".to_owned(),
        fmi2StatusKind_fmi2Terminated => "fmi2Terminated".to_owned(),
        _ => format!("unknown status kind {s}"),
    }
}

/// The answer of a status query for `kind`, `provided` the one kind the function serves.
fn status_of<T>(
    kind: fmi2StatusKind,
    provided: Option<fmi2StatusKind>,
    supported: &str,
    value: T,
) -> Result<T, Failure> {
    if Some(kind) == provided {
        return Ok(value);
    }
    // FMI 2.0 (section 4.2.3): a status kind the FMU cannot provide yields fmi2Discard.
    Err(Failure::Discard(format!(
        "{} is not provided here ({supported})",
        kind_name(kind)
    )))
}

/// `fmi2GetStatus`: `fmi2DoStepStatus` → the status the last `fmi2DoStep` returned.
///
/// # Safety
/// Pointer arguments must be valid as the FMI 2.0 standard describes.
pub unsafe fn get_status<M: CoSimModel>(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status {
    let answer = |inst: &crate::fmi::instance::Instance<M>| {
        let last = st(inst.progress.last_step_status);
        status_of(s, Some(fmi2StatusKind_fmi2DoStepStatus), "only fmi2DoStepStatus", last)
    };
    // SAFETY: forwarded contract.
    st(unsafe { calls::query::<M, Fmi2, _>(c, Func::GetStatus, value, || kind_name(s), answer) })
}

/// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime` → the FMU's current time.
///
/// # Safety
/// Pointer arguments must be valid as the FMI 2.0 standard describes.
pub unsafe fn get_real_status<M: CoSimModel>(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
    let answer = |inst: &crate::fmi::instance::Instance<M>| {
        let time = inst.progress.time;
        status_of(
            s,
            Some(fmi2StatusKind_fmi2LastSuccessfulTime),
            "only fmi2LastSuccessfulTime",
            time,
        )
    };
    // SAFETY: forwarded contract.
    st(unsafe { calls::query::<M, Fmi2, _>(c, Func::GetRealStatus, value, || kind_name(s), answer) })
}

/// `fmi2GetIntegerStatus`: FMI 2.0 defines no Integer status kind.
///
/// # Safety
/// Pointer arguments must be valid as the FMI 2.0 standard describes.
pub unsafe fn get_integer_status<M: CoSimModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    let answer = |_: &crate::fmi::instance::Instance<M>| status_of(s, None, "FMI 2.0 defines no Integer status", 0);
    // SAFETY: forwarded contract.
    st(unsafe { calls::query::<M, Fmi2, _>(c, Func::GetIntegerStatus, value, || kind_name(s), answer) })
}

/// `fmi2GetBooleanStatus`: `fmi2Terminated` → `fmi2False` (these models never ask to end the
/// simulation; a discarded step means "retry smaller or restore", not "stop").
///
/// # Safety
/// Pointer arguments must be valid as the FMI 2.0 standard describes.
pub unsafe fn get_boolean_status<M: CoSimModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    let answer = |_: &crate::fmi::instance::Instance<M>| {
        status_of(
            s,
            Some(fmi2StatusKind_fmi2Terminated),
            "only fmi2Terminated",
            fmi2False as fmi2Boolean,
        )
    };
    // SAFETY: forwarded contract.
    st(unsafe { calls::query::<M, Fmi2, _>(c, Func::GetBooleanStatus, value, || kind_name(s), answer) })
}

/// `fmi2GetStringStatus`: `fmi2PendingStatus` needs a pending asynchronous step, which never exists.
///
/// # Safety
/// Pointer arguments must be valid as the FMI 2.0 standard describes.
pub unsafe fn get_string_status<M: CoSimModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    let answer = |_: &crate::fmi::instance::Instance<M>| {
        status_of(
            s,
            None,
            "no step is ever pending: asynchronous stepping is not supported",
            std::ptr::null(),
        )
    };
    // SAFETY: forwarded contract.
    st(unsafe { calls::query::<M, Fmi2, _>(c, Func::GetStringStatus, value, || kind_name(s), answer) })
}
