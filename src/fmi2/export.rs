//! [`export_fmi2!`](crate::export_fmi2), and [`export_fmu!`](crate::export_fmu): the one line an
//! FMU cdylib crate needs.

/// Emits the complete FMI 2.0 common + Co-Simulation C API for one model type.
///
/// Invoke it once, at the root of a `cdylib` crate, usually through [`crate::export_fmu!`].
///
/// Each emitted `#[no_mangle] pub unsafe extern "C" fn fmi2…` only forwards to the generic
/// `quadrotor_fmu::fmi2::ffi::…::<Model>` function, and its signature is checked at compile time
/// against the `fmi2…TYPE` typedef of `fmi-sys`. Model Exchange functions are not emitted (the FMU
/// declares only `<CoSimulation>`).
///
/// Link the crate with the version script (see `fmus/fmi_build.rs`) so that only the `fmi2…` and
/// `fmi3…` symbols are exported.
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        $crate::__fmi2_entry_points! { $model;
            fmi2GetTypesPlatform: fmi2GetTypesPlatformTYPE = get_types_platform() -> *const ::std::os::raw::c_char;
            fmi2GetVersion: fmi2GetVersionTYPE = get_version() -> *const ::std::os::raw::c_char;
            fmi2SetDebugLogging: fmi2SetDebugLoggingTYPE = set_debug_logging(c: fmi2Component, logging_on: fmi2Boolean, n_categories: usize, categories: *const fmi2String) -> fmi2Status;
            fmi2Instantiate: fmi2InstantiateTYPE = instantiate(instance_name: fmi2String, fmu_type: fmi2Type, fmu_guid: fmi2String, fmu_resource_location: fmi2String, functions: *const fmi2CallbackFunctions, visible: fmi2Boolean, logging_on: fmi2Boolean) -> fmi2Component;
            fmi2FreeInstance: fmi2FreeInstanceTYPE = free_instance(c: fmi2Component) -> ();
            fmi2SetupExperiment: fmi2SetupExperimentTYPE = setup_experiment(c: fmi2Component, tolerance_defined: fmi2Boolean, tolerance: fmi2Real, start_time: fmi2Real, stop_time_defined: fmi2Boolean, stop_time: fmi2Real) -> fmi2Status;
            fmi2EnterInitializationMode: fmi2EnterInitializationModeTYPE = enter_initialization_mode(c: fmi2Component) -> fmi2Status;
            fmi2ExitInitializationMode: fmi2ExitInitializationModeTYPE = exit_initialization_mode(c: fmi2Component) -> fmi2Status;
            fmi2Terminate: fmi2TerminateTYPE = terminate(c: fmi2Component) -> fmi2Status;
            fmi2Reset: fmi2ResetTYPE = reset(c: fmi2Component) -> fmi2Status;
            fmi2GetReal: fmi2GetRealTYPE = get_real(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Real) -> fmi2Status;
            fmi2GetInteger: fmi2GetIntegerTYPE = get_integer(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Integer) -> fmi2Status;
            fmi2GetBoolean: fmi2GetBooleanTYPE = get_boolean(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Boolean) -> fmi2Status;
            fmi2GetString: fmi2GetStringTYPE = get_string(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2String) -> fmi2Status;
            fmi2SetReal: fmi2SetRealTYPE = set_real(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Real) -> fmi2Status;
            fmi2SetInteger: fmi2SetIntegerTYPE = set_integer(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Integer) -> fmi2Status;
            fmi2SetBoolean: fmi2SetBooleanTYPE = set_boolean(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Boolean) -> fmi2Status;
            fmi2SetString: fmi2SetStringTYPE = set_string(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2String) -> fmi2Status;
            fmi2GetFMUstate: fmi2GetFMUstateTYPE = get_fmu_state(c: fmi2Component, fmu_state: *mut fmi2FMUstate) -> fmi2Status;
            fmi2SetFMUstate: fmi2SetFMUstateTYPE = set_fmu_state(c: fmi2Component, fmu_state: fmi2FMUstate) -> fmi2Status;
            fmi2FreeFMUstate: fmi2FreeFMUstateTYPE = free_fmu_state(c: fmi2Component, fmu_state: *mut fmi2FMUstate) -> fmi2Status;
            fmi2SerializedFMUstateSize: fmi2SerializedFMUstateSizeTYPE = serialized_fmu_state_size(c: fmi2Component, fmu_state: fmi2FMUstate, size: *mut usize) -> fmi2Status;
            fmi2SerializeFMUstate: fmi2SerializeFMUstateTYPE = serialize_fmu_state(c: fmi2Component, fmu_state: fmi2FMUstate, serialized_state: *mut fmi2Byte, size: usize) -> fmi2Status;
            fmi2DeSerializeFMUstate: fmi2DeSerializeFMUstateTYPE = de_serialize_fmu_state(c: fmi2Component, serialized_state: *const fmi2Byte, size: usize, fmu_state: *mut fmi2FMUstate) -> fmi2Status;
            fmi2GetDirectionalDerivative: fmi2GetDirectionalDerivativeTYPE = get_directional_derivative(c: fmi2Component, v_unknown_ref: *const fmi2ValueReference, n_unknown: usize, v_known_ref: *const fmi2ValueReference, n_known: usize, dv_known: *const fmi2Real, dv_unknown: *mut fmi2Real) -> fmi2Status;
            fmi2SetRealInputDerivatives: fmi2SetRealInputDerivativesTYPE = set_real_input_derivatives(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer, value: *const fmi2Real) -> fmi2Status;
            fmi2GetRealOutputDerivatives: fmi2GetRealOutputDerivativesTYPE = get_real_output_derivatives(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer, value: *mut fmi2Real) -> fmi2Status;
            fmi2DoStep: fmi2DoStepTYPE = do_step(c: fmi2Component, current_communication_point: fmi2Real, communication_step_size: fmi2Real, no_set_fmu_state_prior_to_current_point: fmi2Boolean) -> fmi2Status;
            fmi2CancelStep: fmi2CancelStepTYPE = cancel_step(c: fmi2Component) -> fmi2Status;
            fmi2GetStatus: fmi2GetStatusTYPE = get_status(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status;
            fmi2GetRealStatus: fmi2GetRealStatusTYPE = get_real_status(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status;
            fmi2GetIntegerStatus: fmi2GetIntegerStatusTYPE = get_integer_status(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Integer) -> fmi2Status;
            fmi2GetBooleanStatus: fmi2GetBooleanStatusTYPE = get_boolean_status(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Boolean) -> fmi2Status;
            fmi2GetStringStatus: fmi2GetStringStatusTYPE = get_string_status(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2String) -> fmi2Status;
        }
    };
}

/// Exports one model through both faces: every FMI 2.0 and every FMI 3.0 function, from one binary
/// that serves both archives. The one line an FMU cdylib crate needs:
///
/// ```ignore
/// quadrotor_fmu::export_fmu!(quadrotor_fmu::fmus::QuadrotorAttitude);
/// ```
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        $crate::export_fmi2!($model);
        $crate::export_fmi3!($model);
    };
}

/// Implementation detail of [`export_fmi2!`]: one forwarding function plus one signature check per
/// line. The functions live in an anonymous `const` block, where the `fmi-sys` type names are in
/// scope; `#[no_mangle]` makes them the exported C symbols all the same.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_entry_points {
    ($model:ty; $( $c_name:ident : $c_type:ident = $generic:ident ( $($arg:ident : $ty:ty),* ) -> $ret:ty ; )*) => {
        const _: () = {
            #[allow(unused_imports)]
            use $crate::fmi2::ffi::sys::*;
            $(
                #[doc = concat!("The FMI 2.0 entry point `", stringify!($c_name), "`.")]
                ///
                /// # Safety
                /// Arguments must follow the FMI 2.0 standard for this function.
                #[no_mangle]
                #[allow(non_snake_case)]
                pub unsafe extern "C" fn $c_name($($arg: $ty),*) -> $ret {
                    // SAFETY: forwarded contract.
                    unsafe { $crate::fmi2::ffi::$generic::<$model>($($arg),*) }
                }
                // Compile-time check of the exact C signature against fmi-sys.
                const _: $c_type = Some($c_name);
            )*
        };
    };
}
