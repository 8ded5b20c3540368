//! FMI 3.0's implemented C functions, generic over the model: each converts its arguments
//! (pointers pass through; a `bool` array is read as bytes) and calls one body of
//! [`crate::fmi::calls`] with [`Fmi3`] as the face. The functions this FMU refuses are bodies of
//! the export macro itself ([`crate::export_fmi3!`]), one line each.

use std::os::raw::c_char;
use std::path::PathBuf;
use std::rc::Rc;

use crate::fmi::calls::{self, c_ptr, c_quoted, show, Request, Step};
use crate::fmi::contract::CoSimModel;
use crate::fmi::face::Status;
use crate::fmi::log::Sink;
use crate::fmi::phase::Func;
use crate::fmi::table::{Boolean8, Integer, Real};

/// The raw FMI 3.0 C types, re-exported so that FMU crates and the export macro need no direct
/// `fmi-sys` dependency.
pub use fmi_sys::fmi3 as sys;
use sys::*;

use super::Fmi3;

/// The C code of a neutral status.
pub fn st(s: Status) -> fmi3Status {
    s.code() as fmi3Status
}

/// `fmi3GetVersion`: `"3.0"`.
pub fn get_version<M: CoSimModel>() -> *const c_char {
    c"3.0".as_ptr()
}

/// `resourcePath`: a native absolute path with a trailing separator, or NULL (or empty: none).
///
/// # Safety
/// A non-NULL `p` must be a NUL-terminated string.
unsafe fn resources_of(p: fmi3String) -> Option<PathBuf> {
    if p.is_null() {
        return None;
    }
    // SAFETY: forwarded contract.
    let text = unsafe { std::ffi::CStr::from_ptr(p) }.to_string_lossy().into_owned();
    (!text.is_empty()).then(|| PathBuf::from(text))
}

/// The master's `logMessage` as the core's sink (`None` when it gave none: FMI 3.0 allows it).
fn sink(environment: fmi3InstanceEnvironment, log_message: fmi3LogMessageCallback) -> Option<Sink> {
    let callback = log_message?;
    Some(Rc::new(move |status, category, message| {
        // SAFETY: the master's callback, called as FMI 3.0 defines it, with valid C strings that
        // outlive the call.
        unsafe { callback(environment, st(status), category.as_ptr(), message.as_ptr()) }
    }))
}

/// `fmi3InstantiateCoSimulation`.
///
/// # Safety
/// Pointer arguments must be NULL or valid as the FMI 3.0 standard describes.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation<M: CoSimModel>(
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    resource_path: fmi3String,
    visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    early_return_allowed: fmi3Boolean,
    required_intermediate_variables: *const fmi3ValueReference,
    n_required_intermediate_variables: usize,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    intermediate_update: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    let n = n_required_intermediate_variables;
    let required = if n == 0 || required_intermediate_variables.is_null() {
        Vec::new()
    } else {
        // SAFETY: `n` readable value references (forwarded contract); at most 16 are kept, to name them.
        unsafe { std::slice::from_raw_parts(required_intermediate_variables, n.min(16)) }.to_vec()
    };
    let request = Request {
        instance_name,
        token: (instantiation_token, "instantiationToken"),
        // SAFETY: forwarded contract.
        resources: unsafe { resources_of(resource_path) },
        logging_on,
        sink: sink(instance_environment, log_message),
        other_interface: None,
        missing_callback: None,
        event_mode_used,
        required_intermediate: required,
    };
    let trace = || {
        // SAFETY: forwarded contract (NULL or NUL-terminated strings, `n` value references).
        let (name, token, path, vrs) = unsafe {
            (
                c_quoted(instance_name),
                c_quoted(instantiation_token),
                c_quoted(resource_path),
                show(required_intermediate_variables, n),
            )
        };
        format!(
            "instanceName={name}, instantiationToken={token}, resourcePath={path}, visible={visible}, loggingOn={logging_on}, eventModeUsed={event_mode_used}, earlyReturnAllowed={early_return_allowed}, requiredIntermediateVariables={vrs}, intermediateUpdate={}",
            c_ptr(intermediate_update.map_or(std::ptr::null(), |f| f as *const ()))
        )
    };
    // SAFETY: forwarded contract.
    unsafe { calls::instantiate::<M, Fmi3>(request, trace) }
}

/// `fmi3InstantiateModelExchange` and `fmi3InstantiateScheduledExecution`: refused (NULL), the
/// reason logged through `log_message`.
///
/// # Safety
/// Pointer arguments must be NULL or valid as the FMI 3.0 standard describes.
pub unsafe fn instantiate_other<M: CoSimModel>(
    interface: &str,
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    logging_on: fmi3Boolean,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    let request = Request {
        instance_name,
        token: (instantiation_token, "instantiationToken"),
        resources: None,
        logging_on,
        sink: sink(instance_environment, log_message),
        other_interface: Some(interface.to_owned()),
        missing_callback: None,
        event_mode_used: false,
        required_intermediate: Vec::new(),
    };
    // SAFETY: forwarded contract.
    unsafe { calls::instantiate::<M, Fmi3>(request, || interface.to_owned()) }
}

/// `fmi3FreeInstance`.
///
/// # Safety
/// As [`calls::free_instance`].
pub unsafe fn free_instance<M: CoSimModel>(instance: fmi3Instance) {
    // SAFETY: forwarded contract.
    unsafe { calls::free_instance::<M, Fmi3>(instance) }
}

/// `fmi3SetDebugLogging`.
///
/// # Safety
/// As [`calls::set_debug_logging`].
pub unsafe fn set_debug_logging<M: CoSimModel>(
    instance: fmi3Instance,
    logging_on: fmi3Boolean,
    n_categories: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    st(unsafe { calls::set_debug_logging::<M, Fmi3>(instance, logging_on, n_categories, categories) })
}

/// `fmi3EnterInitializationMode`: the experiment, then Initialization Mode.
///
/// # Safety
/// As [`calls::setup_experiment`].
pub unsafe fn enter_initialization_mode<M: CoSimModel>(
    instance: fmi3Instance,
    tolerance_defined: fmi3Boolean,
    tolerance: fmi3Float64,
    start_time: fmi3Float64,
    stop_time_defined: fmi3Boolean,
    stop_time: fmi3Float64,
) -> fmi3Status {
    let (tolerance, stop) = (
        tolerance_defined.then_some(tolerance),
        stop_time_defined.then_some(stop_time),
    );
    let func = Func::EnterInitializationMode;
    // SAFETY: forwarded contract.
    st(unsafe { calls::setup_experiment::<M, Fmi3>(instance, func, tolerance, start_time, stop) })
}

/// `fmi3ExitInitializationMode`.
///
/// # Safety
/// `instance` must be NULL or a pointer some FMU handed out.
pub unsafe fn exit_initialization_mode<M: CoSimModel>(instance: fmi3Instance) -> fmi3Status {
    // SAFETY: forwarded contract.
    st(unsafe { calls::exit_initialization_mode::<M, Fmi3>(instance) })
}

/// `fmi3Terminate`.
///
/// # Safety
/// `instance` must be NULL or a pointer some FMU handed out.
pub unsafe fn terminate<M: CoSimModel>(instance: fmi3Instance) -> fmi3Status {
    // SAFETY: forwarded contract.
    st(unsafe { calls::terminate::<M, Fmi3>(instance) })
}

/// `fmi3Reset`.
///
/// # Safety
/// `instance` must be NULL or a pointer some FMU handed out.
pub unsafe fn reset<M: CoSimModel>(instance: fmi3Instance) -> fmi3Status {
    // SAFETY: forwarded contract.
    st(unsafe { calls::reset::<M, Fmi3>(instance) })
}

/// The numeric getters and setters of the table's types (`bool` arrays read and written as bytes).
macro_rules! numeric {
    ($($get:ident, $set:ident: $c:ty, $as:ty => $kind:ty, $gf:ident, $sf:ident;)*) => {$(
        #[doc = concat!("`fmi3", stringify!($gf), "` of the table's type.")]
        ///
        /// # Safety
        /// Pointer arguments must be valid as the FMI 3.0 standard describes.
        pub unsafe fn $get<M: CoSimModel>(
            instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, values: *mut $c, nv: usize,
        ) -> fmi3Status {
            // SAFETY: forwarded contract.
            st(unsafe { calls::get::<M, Fmi3, $kind>(instance, Func::$gf, vr, nvr, values.cast::<$as>(), nv) })
        }

        #[doc = concat!("`fmi3", stringify!($sf), "` of the table's type.")]
        ///
        /// # Safety
        /// Pointer arguments must be valid as the FMI 3.0 standard describes.
        pub unsafe fn $set<M: CoSimModel>(
            instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, values: *const $c, nv: usize,
        ) -> fmi3Status {
            // SAFETY: forwarded contract.
            st(unsafe { calls::set::<M, Fmi3, $kind>(instance, Func::$sf, vr, nvr, values.cast::<$as>(), nv) })
        }
    )*};
}

numeric! {
    get_float64, set_float64: fmi3Float64, f64 => Real, GetReal, SetReal;
    get_int32, set_int32: fmi3Int32, i32 => Integer, GetInteger, SetInteger;
    get_boolean, set_boolean: fmi3Boolean, u8 => Boolean8, GetBoolean, SetBoolean;
}

/// `fmi3GetString`.
///
/// # Safety
/// Pointer arguments must be valid as the FMI 3.0 standard describes.
pub unsafe fn get_string<M: CoSimModel>(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3String,
    nv: usize,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    st(unsafe { calls::get_string::<M, Fmi3>(instance, vr, nvr, values, nv) })
}

/// `fmi3SetString`.
///
/// # Safety
/// Pointer arguments must be valid as the FMI 3.0 standard describes.
pub unsafe fn set_string<M: CoSimModel>(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3String,
    nv: usize,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    st(unsafe { calls::set_string::<M, Fmi3>(instance, vr, nvr, values, nv) })
}

/// `fmi3GetNumberOfVariableDependencies`.
///
/// # Safety
/// Pointer arguments must be valid as the FMI 3.0 standard describes.
pub unsafe fn get_number_of_variable_dependencies<M: CoSimModel>(
    instance: fmi3Instance,
    vr: fmi3ValueReference,
    n: *mut usize,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    st(unsafe { calls::number_of_variable_dependencies::<M, Fmi3>(instance, vr, n) })
}

/// `fmi3GetVariableDependencies` (`fmi3DependencyKind` is a C enum of the size of an `int`).
///
/// # Safety
/// Pointer arguments must be valid as the FMI 3.0 standard describes.
pub unsafe fn get_variable_dependencies<M: CoSimModel>(
    instance: fmi3Instance,
    dependent: fmi3ValueReference,
    element_of_dependent: *mut usize,
    independents: *mut fmi3ValueReference,
    element_of_independents: *mut usize,
    kinds: *mut fmi3DependencyKind,
    n: usize,
) -> fmi3Status {
    let kinds = kinds.cast::<i32>();
    // SAFETY: forwarded contract.
    st(unsafe {
        calls::variable_dependencies::<M, Fmi3>(
            instance,
            dependent,
            element_of_dependent,
            independents,
            element_of_independents,
            kinds,
            n,
        )
    })
}

/// `fmi3GetFMUState`.
///
/// # Safety
/// Pointer arguments must be valid as the FMI 3.0 standard describes.
pub unsafe fn get_fmu_state<M: CoSimModel>(instance: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    // SAFETY: forwarded contract.
    st(unsafe { calls::get_fmu_state::<M, Fmi3>(instance, state) })
}

/// `fmi3SetFMUState`.
///
/// # Safety
/// Pointer arguments must be valid as the FMI 3.0 standard describes.
pub unsafe fn set_fmu_state<M: CoSimModel>(instance: fmi3Instance, state: fmi3FMUState) -> fmi3Status {
    // SAFETY: forwarded contract.
    st(unsafe { calls::set_fmu_state::<M, Fmi3>(instance, state) })
}

/// `fmi3FreeFMUState`.
///
/// # Safety
/// Pointer arguments must be valid as the FMI 3.0 standard describes.
pub unsafe fn free_fmu_state<M: CoSimModel>(instance: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    // SAFETY: forwarded contract.
    st(unsafe { calls::free_fmu_state::<M, Fmi3>(instance, state) })
}

/// `fmi3SerializedFMUStateSize`.
///
/// # Safety
/// Pointer arguments must be valid as the FMI 3.0 standard describes.
pub unsafe fn serialized_fmu_state_size<M: CoSimModel>(
    instance: fmi3Instance,
    state: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    st(unsafe { calls::serialized_fmu_state_size::<M, Fmi3>(instance, state, size) })
}

/// `fmi3SerializeFMUState`.
///
/// # Safety
/// Pointer arguments must be valid as the FMI 3.0 standard describes.
pub unsafe fn serialize_fmu_state<M: CoSimModel>(
    instance: fmi3Instance,
    state: fmi3FMUState,
    bytes: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    st(unsafe { calls::serialize_fmu_state::<M, Fmi3>(instance, state, bytes, size) })
}

/// `fmi3DeserializeFMUState`.
///
/// # Safety
/// Pointer arguments must be valid as the FMI 3.0 standard describes.
pub unsafe fn deserialize_fmu_state<M: CoSimModel>(
    instance: fmi3Instance,
    bytes: *const fmi3Byte,
    size: usize,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    st(unsafe { calls::de_serialize_fmu_state::<M, Fmi3>(instance, bytes, size, state) })
}

/// `fmi3DoStep`: its out-arguments are written by the core's step.
///
/// # Safety
/// Pointer arguments must be valid as the FMI 3.0 standard describes.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<M: CoSimModel>(
    instance: fmi3Instance,
    t: fmi3Float64,
    h: fmi3Float64,
    no_set_prior: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> fmi3Status {
    let step = Step {
        event_handling_needed,
        terminate_simulation,
        early_return,
        last_successful_time,
    };
    // SAFETY: forwarded contract.
    st(unsafe { calls::do_step::<M, Fmi3>(instance, t, h, no_set_prior, Some(step)) })
}

/// `fmi3InstantiateModelExchange`: refused until the plant offers Model Exchange.
///
/// # Safety
/// Pointer arguments must be NULL or valid as the FMI 3.0 standard describes.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_model_exchange<M: CoSimModel>(
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    _resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    let interface = "Model Exchange (fmi3InstantiateModelExchange)";
    // SAFETY: forwarded contract.
    unsafe {
        instantiate_other::<M>(
            interface,
            instance_name,
            instantiation_token,
            logging_on,
            instance_environment,
            log_message,
        )
    }
}

/// `fmi3InstantiateScheduledExecution`: refused.
///
/// # Safety
/// Pointer arguments must be NULL or valid as the FMI 3.0 standard describes.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_scheduled_execution<M: CoSimModel>(
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    _resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    _clock_update: fmi3ClockUpdateCallback,
    _lock_preemption: fmi3LockPreemptionCallback,
    _unlock_preemption: fmi3UnlockPreemptionCallback,
) -> fmi3Instance {
    let interface = "Scheduled Execution (fmi3InstantiateScheduledExecution)";
    // SAFETY: forwarded contract.
    unsafe {
        instantiate_other::<M>(
            interface,
            instance_name,
            instantiation_token,
            logging_on,
            instance_environment,
            log_message,
        )
    }
}
