//! Instance lifecycle: platform/version, instantiate/free, debug logging, experiment setup,
//! initialization, terminate, reset.

use std::os::raw::c_char;
use std::ptr::null_mut;

use fmi_sys::fmi2::{
    fmi2Boolean, fmi2CallbackFunctions, fmi2Component, fmi2Real, fmi2Status, fmi2Status_fmi2OK, fmi2Status_fmi2Warning,
    fmi2String, fmi2Type, fmi2Type_fmi2CoSimulation, fmi2Type_fmi2ModelExchange, fmi2TypesPlatform, fmi2Version,
};

use super::super::contract::{file_uri_path, CoSimModel, Environment, ModelError};
use super::super::guard::{instance, slice, usage, with_instance, Failure};
use super::super::handle;
use super::super::instance::Instance;
use super::super::logger::{declared_categories, parse_category, Category, Logger};
use super::super::panic::contain;
use super::super::state::{Func, Phase};
use super::super::values;
use super::{c_ptr, c_quoted, c_str};

/// `fmi2GetTypesPlatform`: `"default"`.
pub fn get_types_platform<M: CoSimModel>() -> *const c_char {
    fmi2TypesPlatform.as_ptr().cast()
}

/// `fmi2GetVersion`: `"2.0"`.
pub fn get_version<M: CoSimModel>() -> *const c_char {
    fmi2Version.as_ptr().cast()
}

/// `fmi2Instantiate`: checks every argument, validates the table, builds the instance with start
/// values applied. Returns NULL (with the reason logged, when a logger exists) on any problem.
///
/// # Safety
/// Pointer arguments must be NULL or valid as the FMI 2.0 standard describes.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate<M: CoSimModel>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    fmu_resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    if functions.is_null() {
        return null_mut();
    }
    // SAFETY: non-null and, per the standard, pointing to a callback struct.
    let f: fmi2CallbackFunctions = unsafe { *functions };
    if f.logger.is_none() {
        return null_mut();
    }
    // SAFETY: forwarded contract.
    let name = unsafe { c_str(instance_name, "instanceName") };
    let shown_name = name.as_ref().map_or("(invalid instanceName)", |s| s);
    let logger = Logger::new(f.logger, f.componentEnvironment, shown_name, logging_on != 0);
    let result = contain(|| {
        // SAFETY: the string arguments are NULL or NUL-terminated (forwarded contract).
        unsafe {
            try_instantiate::<M>(
                (instance_name, name),
                fmu_type,
                fmu_guid,
                fmu_resource_location,
                &f,
                visible,
                logging_on,
                &logger,
            )
        }
    });
    match result {
        Ok(Ok(c)) => c,
        Ok(Err(failure)) => {
            logger.error(&format!("fmi2Instantiate: {}; returning NULL", failure.into_message()));
            null_mut()
        }
        Err(panic) => {
            logger.error(&format!(
                "fmi2Instantiate: internal error (panic: {panic}); returning NULL"
            ));
            null_mut()
        }
    }
}

/// The checks and construction of [`instantiate`] once a logger exists.
#[allow(clippy::too_many_arguments)]
unsafe fn try_instantiate<M: CoSimModel>(
    (instance_name, name): (fmi2String, Result<&str, Failure>),
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    fmu_resource_location: fmi2String,
    f: &fmi2CallbackFunctions,
    visible: fmi2Boolean,
    logging_on: fmi2Boolean,
    logger: &Logger,
) -> Result<fmi2Component, Failure> {
    // SAFETY: `fmuGUID` is NULL or a NUL-terminated string (forwarded contract of `instantiate`).
    let guid = unsafe { c_str(fmu_guid, "fmuGUID") };
    let resources = if fmu_resource_location.is_null() {
        None
    } else {
        Some(
            // SAFETY: non-NULL, so a NUL-terminated string (forwarded contract of `instantiate`).
            unsafe { std::ffi::CStr::from_ptr(fmu_resource_location) }
                .to_string_lossy()
                .into_owned(),
        )
        .filter(|s| !s.is_empty())
    };
    logger.call(|| {
        // SAFETY: forwarded contract (NULL or NUL-terminated strings).
        let (name, guid, resources) = unsafe {
            (
                c_quoted(instance_name),
                c_quoted(fmu_guid),
                c_quoted(fmu_resource_location),
            )
        };
        format!(
            "fmi2Instantiate(instanceName={name}, fmuType={}, fmuGUID={guid}, fmuResourceLocation={resources}, functions={}, visible={visible}, loggingOn={logging_on})",
            type_name(fmu_type),
            c_ptr(f as *const fmi2CallbackFunctions)
        )
    });
    let name = name?;
    if name.trim().is_empty() {
        return usage(format!(
            "instanceName {name:?} has no non-white-space character (FMI 2.0 requires at least one)"
        ));
    }
    if f.allocateMemory.is_none() || f.freeMemory.is_none() {
        return usage(
            "functions->allocateMemory or functions->freeMemory is NULL (FMI 2.0 requires both, \
             although this FMU does not use them: canNotUseMemoryManagementFunctions=true)",
        );
    }
    if fmu_type != fmi2Type_fmi2CoSimulation {
        return usage(format!(
            "fmuType {} is not supported: '{}' implements FMI 2.0 Co-Simulation only",
            type_name(fmu_type),
            M::MODEL_IDENTIFIER
        ));
    }
    let guid = guid.map_err(|e| Failure::Usage(format!("{} (expected GUID {})", e.into_message(), M::GUID)))?;
    if guid != M::GUID {
        return usage(format!(
            "GUID mismatch: expected {}, got {guid:?} (modelDescription.xml and binary differ)",
            M::GUID
        ));
    }
    let table = values::table::<M>()
        .map_err(|errors| Failure::Usage(format!("the FMU's variable table is invalid: {}", errors.join("; "))))?;
    let instance = Instance::<M>::new(logger.clone(), table, resources);
    Ok(handle::alloc(Instance::<M>::TAG, instance).cast())
}

/// `fmi2FreeInstance`: frees the instance and every FMU state it made that the master has not
/// freed with `fmi2FreeFMUstate` (spec: "frees all the allocated memory"). NULL, foreign and
/// already freed pointers are ignored.
///
/// # Safety
/// `c` must be NULL or a pointer some FMU handed out; no other call on `c` may be running.
pub unsafe fn free_instance<M: CoSimModel>(c: fmi2Component) {
    // SAFETY: forwarded contract.
    let Some(inst) = (unsafe { instance::<M>(c) }) else {
        return;
    };
    let _ = contain(|| {
        inst.logger.call(|| "fmi2FreeInstance()".to_owned());
        super::fmu_state::free_states_of::<M>(c as usize);
        // SAFETY: `c` is a live instance (checked above) whose reference `inst` is not used again.
        unsafe { handle::free::<Instance<M>>(c, Instance::<M>::TAG) };
    });
}

/// `fmi2SetDebugLogging`: with `nCategories == 0`, switches every category on or off; with a list
/// and `loggingOn = fmi2True`, exactly the listed categories are logged from now on (all others are
/// switched off); with a list and `loggingOn = fmi2False`, the listed ones are switched off. The
/// always-on error categories stay on in every case. Unknown names are rejected, nothing changed.
///
/// # Safety
/// Pointer arguments must be valid as the FMI 2.0 standard describes.
pub unsafe fn set_debug_logging<M: CoSimModel>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n_categories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    let body = |inst: &mut Instance<M>| {
        // SAFETY: `categories` has `nCategories` elements (forwarded contract).
        let names = unsafe { slice(categories, n_categories, "categories") }?;
        let mut selected = Vec::new();
        if names.is_empty() {
            selected.extend(Category::ALL);
        }
        for (k, p) in names.iter().enumerate() {
            // SAFETY: each category is NULL or a NUL-terminated string (forwarded contract).
            let name = unsafe { c_str(*p, &format!("categories[{k}]")) }?;
            match parse_category(name) {
                Some(cats) => selected.extend(cats),
                None => {
                    let known: Vec<&str> = declared_categories().iter().map(|(n, _)| *n).collect();
                    return usage(format!(
                        "unknown log category {name:?} (declared: {}); nothing changed",
                        known.join(", ")
                    ));
                }
            }
        }
        let on = logging_on != 0;
        if on && !names.is_empty() {
            for cat in Category::ALL {
                inst.logger.set_enabled(cat, false);
            }
        }
        for cat in selected {
            inst.logger.set_enabled(cat, on);
        }
        Ok(fmi2Status_fmi2OK)
    };
    // SAFETY: `c` is NULL or a pointer some FMU handed out (forwarded contract).
    unsafe {
        with_instance::<M>(
            c,
            Func::SetDebugLogging,
            || {
                format!(
                    "loggingOn={logging_on}, nCategories={n_categories}, categories={}",
                    c_ptr(categories)
                )
            },
            body,
        )
    }
}

/// The name of an `fmi2Type` value for traces and messages.
fn type_name(t: fmi2Type) -> String {
    if t == fmi2Type_fmi2CoSimulation {
        "fmi2CoSimulation".to_owned()
    } else if t == fmi2Type_fmi2ModelExchange {
        "fmi2ModelExchange".to_owned()
    } else {
        format!("unknown value {t}")
    }
}

/// `fmi2SetupExperiment`: records start and stop time (the tolerance is accepted and ignored: the
/// models integrate with their own fixed internal schemes).
///
/// # Safety
/// `c` must be NULL or a live instance of this FMU.
pub unsafe fn setup_experiment<M: CoSimModel>(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    let body = |inst: &mut Instance<M>| {
        if !start_time.is_finite() {
            return usage(format!("startTime = {start_time} is not finite"));
        }
        let stop = if stop_time_defined != 0 {
            if !stop_time.is_finite() || stop_time < start_time {
                return usage(format!(
                    "stopTime = {stop_time} must be finite and >= startTime = {start_time}"
                ));
            }
            Some(stop_time)
        } else {
            None
        };
        inst.rt.start_time = start_time;
        inst.rt.time = start_time;
        inst.rt.stop_time = stop;
        Ok(fmi2Status_fmi2OK)
    };
    // SAFETY: `c` is NULL or a pointer some FMU handed out (forwarded contract).
    unsafe {
        with_instance::<M>(
            c,
            Func::SetupExperiment,
            || {
                format!("toleranceDefined={tolerance_defined}, tolerance={tolerance}, startTime={start_time}, stopTimeDefined={stop_time_defined}, stopTime={stop_time}")
            },
            body,
        )
    }
}

/// `fmi2EnterInitializationMode`.
///
/// # Safety
/// `c` must be NULL or a live instance of this FMU.
pub unsafe fn enter_initialization_mode<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    let body = |inst: &mut Instance<M>| {
        inst.rt.phase = Phase::InitializationMode;
        Ok(fmi2Status_fmi2OK)
    };
    // SAFETY: `c` is NULL or a pointer some FMU handed out (forwarded contract).
    unsafe { with_instance::<M>(c, Func::EnterInitializationMode, String::new, body) }
}

/// `fmi2ExitInitializationMode`: the model validates its parameters and initialises its states;
/// its warnings are logged one by one and yield `fmi2Warning`; its errors put the instance in
/// `Error`. Outputs are recomputed and must be finite.
///
/// # Safety
/// `c` must be NULL or a live instance of this FMU.
pub unsafe fn exit_initialization_mode<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    let body = |inst: &mut Instance<M>| {
        let env = Environment {
            start_time: inst.rt.start_time,
            resources: inst.resource_location.as_deref().and_then(file_uri_path),
        };
        let warnings = match inst.model.exit_initialization(&env) {
            Ok(w) => w,
            Err(ModelError::Error(m)) => return Err(Failure::Model(format!("initialization failed: {m}"))),
            Err(ModelError::Discard(m)) => {
                return Err(Failure::Model(format!(
                    "initialization failed (the model discarded it, which has no meaning during initialization): {m}"
                )))
            }
        };
        inst.recompute_and_check_outputs()
            .map_err(|e| Failure::Model(format!("computing the outputs after initialization failed: {e}")))?;
        inst.rt.phase = Phase::StepComplete;
        for w in &warnings {
            inst.logger.warning(&format!("fmi2ExitInitializationMode: {w}"));
        }
        Ok(if warnings.is_empty() {
            fmi2Status_fmi2OK
        } else {
            fmi2Status_fmi2Warning
        })
    };
    // SAFETY: `c` is NULL or a pointer some FMU handed out (forwarded contract).
    unsafe { with_instance::<M>(c, Func::ExitInitializationMode, String::new, body) }
}

/// `fmi2Terminate`.
///
/// # Safety
/// `c` must be NULL or a live instance of this FMU.
pub unsafe fn terminate<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    let body = |inst: &mut Instance<M>| {
        inst.rt.phase = Phase::Terminated;
        Ok(fmi2Status_fmi2OK)
    };
    // SAFETY: `c` is NULL or a pointer some FMU handed out (forwarded contract).
    unsafe { with_instance::<M>(c, Func::Terminate, String::new, body) }
}

/// `fmi2Reset`: back to `Instantiated` with the table's start values and no experiment; logging
/// settings are kept. A panic while rebuilding the model leaves the instance `Fatal`.
///
/// # Safety
/// `c` must be NULL or a live instance of this FMU.
pub unsafe fn reset<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    let body = |inst: &mut Instance<M>| {
        // Fatal until the rebuild succeeded: a panic in `Default` or a String setter cannot be recovered.
        inst.rt.phase = Phase::Fatal;
        inst.reset();
        Ok(fmi2Status_fmi2OK)
    };
    // SAFETY: `c` is NULL or a pointer some FMU handed out (forwarded contract).
    unsafe { with_instance::<M>(c, Func::Reset, String::new, body) }
}
