//! [`export_fmi3!`](crate::export_fmi3): every function `fmi3Functions.h` declares, for one model.

/// Emits the complete FMI 3.0 C API for one model type: the Co-Simulation functions forwarding to
/// [`crate::fmi3::ffi`], and every other function of `fmi3Functions.h` refusing with its reason
/// (Model Exchange, Scheduled Execution, event and configuration mode, derivatives) or naming the
/// value references of a type this FMU has none of (Float32, Int8, …, Binary, Clock).
///
/// Invoke it once, at the root of a `cdylib` crate, usually through [`crate::export_fmu!`]. Each
/// emitted function's signature is checked at compile time against the `fmi3…TYPE` typedef of
/// `fmi-sys`.
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        $crate::__fmi3_entry_points! { $model;
        implemented {
            fmi3GetVersion: fmi3GetVersionTYPE = get_version() -> *const ::std::os::raw::c_char;
            fmi3SetDebugLogging: fmi3SetDebugLoggingTYPE = set_debug_logging(i: fmi3Instance, on: fmi3Boolean, n: usize, c: *const fmi3String) -> fmi3Status;
            fmi3InstantiateModelExchange: fmi3InstantiateModelExchangeTYPE = instantiate_model_exchange(a: fmi3String, b: fmi3String, c: fmi3String, d: fmi3Boolean, e: fmi3Boolean, f: fmi3InstanceEnvironment, g: fmi3LogMessageCallback) -> fmi3Instance;
            fmi3InstantiateCoSimulation: fmi3InstantiateCoSimulationTYPE = instantiate_co_simulation(a: fmi3String, b: fmi3String, c: fmi3String, d: fmi3Boolean, e: fmi3Boolean, f: fmi3Boolean, g: fmi3Boolean, h: *const fmi3ValueReference, i: usize, j: fmi3InstanceEnvironment, k: fmi3LogMessageCallback, l: fmi3IntermediateUpdateCallback) -> fmi3Instance;
            fmi3InstantiateScheduledExecution: fmi3InstantiateScheduledExecutionTYPE = instantiate_scheduled_execution(a: fmi3String, b: fmi3String, c: fmi3String, d: fmi3Boolean, e: fmi3Boolean, f: fmi3InstanceEnvironment, g: fmi3LogMessageCallback, h: fmi3ClockUpdateCallback, i: fmi3LockPreemptionCallback, j: fmi3UnlockPreemptionCallback) -> fmi3Instance;
            fmi3FreeInstance: fmi3FreeInstanceTYPE = free_instance(i: fmi3Instance) -> ();
            fmi3EnterInitializationMode: fmi3EnterInitializationModeTYPE = enter_initialization_mode(i: fmi3Instance, a: fmi3Boolean, b: fmi3Float64, c: fmi3Float64, d: fmi3Boolean, e: fmi3Float64) -> fmi3Status;
            fmi3ExitInitializationMode: fmi3ExitInitializationModeTYPE = exit_initialization_mode(i: fmi3Instance) -> fmi3Status;
            fmi3Terminate: fmi3TerminateTYPE = terminate(i: fmi3Instance) -> fmi3Status;
            fmi3Reset: fmi3ResetTYPE = reset(i: fmi3Instance) -> fmi3Status;
            fmi3GetFloat64: fmi3GetFloat64TYPE = get_float64(i: fmi3Instance, v: *const fmi3ValueReference, n: usize, x: *mut fmi3Float64, m: usize) -> fmi3Status;
            fmi3GetInt32: fmi3GetInt32TYPE = get_int32(i: fmi3Instance, v: *const fmi3ValueReference, n: usize, x: *mut fmi3Int32, m: usize) -> fmi3Status;
            fmi3GetBoolean: fmi3GetBooleanTYPE = get_boolean(i: fmi3Instance, v: *const fmi3ValueReference, n: usize, x: *mut fmi3Boolean, m: usize) -> fmi3Status;
            fmi3GetString: fmi3GetStringTYPE = get_string(i: fmi3Instance, v: *const fmi3ValueReference, n: usize, x: *mut fmi3String, m: usize) -> fmi3Status;
            fmi3SetFloat64: fmi3SetFloat64TYPE = set_float64(i: fmi3Instance, v: *const fmi3ValueReference, n: usize, x: *const fmi3Float64, m: usize) -> fmi3Status;
            fmi3SetInt32: fmi3SetInt32TYPE = set_int32(i: fmi3Instance, v: *const fmi3ValueReference, n: usize, x: *const fmi3Int32, m: usize) -> fmi3Status;
            fmi3SetBoolean: fmi3SetBooleanTYPE = set_boolean(i: fmi3Instance, v: *const fmi3ValueReference, n: usize, x: *const fmi3Boolean, m: usize) -> fmi3Status;
            fmi3SetString: fmi3SetStringTYPE = set_string(i: fmi3Instance, v: *const fmi3ValueReference, n: usize, x: *const fmi3String, m: usize) -> fmi3Status;
            fmi3GetNumberOfVariableDependencies: fmi3GetNumberOfVariableDependenciesTYPE = get_number_of_variable_dependencies(i: fmi3Instance, v: fmi3ValueReference, n: *mut usize) -> fmi3Status;
            fmi3GetVariableDependencies: fmi3GetVariableDependenciesTYPE = get_variable_dependencies(i: fmi3Instance, v: fmi3ValueReference, a: *mut usize, b: *mut fmi3ValueReference, c: *mut usize, d: *mut fmi3DependencyKind, n: usize) -> fmi3Status;
            fmi3GetFMUState: fmi3GetFMUStateTYPE = get_fmu_state(i: fmi3Instance, s: *mut fmi3FMUState) -> fmi3Status;
            fmi3SetFMUState: fmi3SetFMUStateTYPE = set_fmu_state(i: fmi3Instance, s: fmi3FMUState) -> fmi3Status;
            fmi3FreeFMUState: fmi3FreeFMUStateTYPE = free_fmu_state(i: fmi3Instance, s: *mut fmi3FMUState) -> fmi3Status;
            fmi3SerializedFMUStateSize: fmi3SerializedFMUStateSizeTYPE = serialized_fmu_state_size(i: fmi3Instance, s: fmi3FMUState, n: *mut usize) -> fmi3Status;
            fmi3SerializeFMUState: fmi3SerializeFMUStateTYPE = serialize_fmu_state(i: fmi3Instance, s: fmi3FMUState, b: *mut fmi3Byte, n: usize) -> fmi3Status;
            fmi3DeserializeFMUState: fmi3DeserializeFMUStateTYPE = deserialize_fmu_state(i: fmi3Instance, b: *const fmi3Byte, n: usize, s: *mut fmi3FMUState) -> fmi3Status;
            fmi3DoStep: fmi3DoStepTYPE = do_step(i: fmi3Instance, t: fmi3Float64, h: fmi3Float64, p: fmi3Boolean, a: *mut fmi3Boolean, b: *mut fmi3Boolean, c: *mut fmi3Boolean, d: *mut fmi3Float64) -> fmi3Status;
        }
        other_types {
            fmi3GetFloat32: fmi3GetFloat32TYPE = get "Float32" (v, n; x: *mut fmi3Float32, m: usize);
            fmi3GetInt8: fmi3GetInt8TYPE = get "Int8" (v, n; x: *mut fmi3Int8, m: usize);
            fmi3GetUInt8: fmi3GetUInt8TYPE = get "UInt8" (v, n; x: *mut fmi3UInt8, m: usize);
            fmi3GetInt16: fmi3GetInt16TYPE = get "Int16" (v, n; x: *mut fmi3Int16, m: usize);
            fmi3GetUInt16: fmi3GetUInt16TYPE = get "UInt16" (v, n; x: *mut fmi3UInt16, m: usize);
            fmi3GetUInt32: fmi3GetUInt32TYPE = get "UInt32" (v, n; x: *mut fmi3UInt32, m: usize);
            fmi3GetInt64: fmi3GetInt64TYPE = get "Int64" (v, n; x: *mut fmi3Int64, m: usize);
            fmi3GetUInt64: fmi3GetUInt64TYPE = get "UInt64" (v, n; x: *mut fmi3UInt64, m: usize);
            fmi3GetBinary: fmi3GetBinaryTYPE = get "Binary" (v, n; s: *mut usize, x: *mut fmi3Binary, m: usize);
            fmi3GetClock: fmi3GetClockTYPE = get "Clock" (v, n; x: *mut fmi3Clock);
            fmi3SetFloat32: fmi3SetFloat32TYPE = set "Float32" (v, n; x: *const fmi3Float32, m: usize);
            fmi3SetInt8: fmi3SetInt8TYPE = set "Int8" (v, n; x: *const fmi3Int8, m: usize);
            fmi3SetUInt8: fmi3SetUInt8TYPE = set "UInt8" (v, n; x: *const fmi3UInt8, m: usize);
            fmi3SetInt16: fmi3SetInt16TYPE = set "Int16" (v, n; x: *const fmi3Int16, m: usize);
            fmi3SetUInt16: fmi3SetUInt16TYPE = set "UInt16" (v, n; x: *const fmi3UInt16, m: usize);
            fmi3SetUInt32: fmi3SetUInt32TYPE = set "UInt32" (v, n; x: *const fmi3UInt32, m: usize);
            fmi3SetInt64: fmi3SetInt64TYPE = set "Int64" (v, n; x: *const fmi3Int64, m: usize);
            fmi3SetUInt64: fmi3SetUInt64TYPE = set "UInt64" (v, n; x: *const fmi3UInt64, m: usize);
            fmi3SetBinary: fmi3SetBinaryTYPE = set "Binary" (v, n; s: *const usize, x: *const fmi3Binary, m: usize);
            fmi3SetClock: fmi3SetClockTYPE = set "Clock" (v, n; x: *const fmi3Clock);
            fmi3GetIntervalDecimal: fmi3GetIntervalDecimalTYPE = get "Clock" (v, n; x: *mut fmi3Float64, q: *mut fmi3IntervalQualifier);
            fmi3GetIntervalFraction: fmi3GetIntervalFractionTYPE = get "Clock" (v, n; x: *mut fmi3UInt64, r: *mut fmi3UInt64, q: *mut fmi3IntervalQualifier);
            fmi3GetShiftDecimal: fmi3GetShiftDecimalTYPE = get "Clock" (v, n; x: *mut fmi3Float64);
            fmi3GetShiftFraction: fmi3GetShiftFractionTYPE = get "Clock" (v, n; x: *mut fmi3UInt64, r: *mut fmi3UInt64);
            fmi3SetIntervalDecimal: fmi3SetIntervalDecimalTYPE = set "Clock" (v, n; x: *const fmi3Float64);
            fmi3SetIntervalFraction: fmi3SetIntervalFractionTYPE = set "Clock" (v, n; x: *const fmi3UInt64, r: *const fmi3UInt64);
            fmi3SetShiftDecimal: fmi3SetShiftDecimalTYPE = set "Clock" (v, n; x: *const fmi3Float64);
            fmi3SetShiftFraction: fmi3SetShiftFractionTYPE = set "Clock" (v, n; x: *const fmi3UInt64, r: *const fmi3UInt64);
        }
        refused {
            fmi3EnterEventMode: fmi3EnterEventModeTYPE = "hasEventMode=\"false\": this FMU has no event mode" ();
            fmi3EnterStepMode: fmi3EnterStepModeTYPE = "hasEventMode=\"false\": the FMU is in Step Mode after fmi3ExitInitializationMode" ();
            fmi3EvaluateDiscreteStates: fmi3EvaluateDiscreteStatesTYPE = "hasEventMode=\"false\": this FMU has no discrete states to evaluate" ();
            fmi3UpdateDiscreteStates: fmi3UpdateDiscreteStatesTYPE = "hasEventMode=\"false\": this FMU has no event mode" (a: *mut fmi3Boolean, b: *mut fmi3Boolean, c: *mut fmi3Boolean, d: *mut fmi3Boolean, e: *mut fmi3Boolean, f: *mut fmi3Float64);
            fmi3EnterConfigurationMode: fmi3EnterConfigurationModeTYPE = "this FMU has no structural parameters, so no configuration mode" ();
            fmi3ExitConfigurationMode: fmi3ExitConfigurationModeTYPE = "this FMU has no structural parameters, so no configuration mode" ();
            fmi3GetDirectionalDerivative: fmi3GetDirectionalDerivativeTYPE = "providesDirectionalDerivatives=\"false\"" (a: *const fmi3ValueReference, b: usize, c: *const fmi3ValueReference, d: usize, e: *const fmi3Float64, f: usize, g: *mut fmi3Float64, h: usize);
            fmi3GetAdjointDerivative: fmi3GetAdjointDerivativeTYPE = "providesAdjointDerivatives=\"false\"" (a: *const fmi3ValueReference, b: usize, c: *const fmi3ValueReference, d: usize, e: *const fmi3Float64, f: usize, g: *mut fmi3Float64, h: usize);
            fmi3GetOutputDerivatives: fmi3GetOutputDerivativesTYPE = "maxOutputDerivativeOrder=\"0\"" (a: *const fmi3ValueReference, b: usize, c: *const fmi3Int32, d: *mut fmi3Float64, e: usize);
            fmi3EnterContinuousTimeMode: fmi3EnterContinuousTimeModeTYPE = "Model Exchange is not provided (no <ModelExchange> in modelDescription.xml)" ();
            fmi3CompletedIntegratorStep: fmi3CompletedIntegratorStepTYPE = "Model Exchange is not provided (no <ModelExchange> in modelDescription.xml)" (a: fmi3Boolean, b: *mut fmi3Boolean, c: *mut fmi3Boolean);
            fmi3SetTime: fmi3SetTimeTYPE = "Model Exchange is not provided (no <ModelExchange> in modelDescription.xml)" (a: fmi3Float64);
            fmi3SetContinuousStates: fmi3SetContinuousStatesTYPE = "Model Exchange is not provided (no <ModelExchange> in modelDescription.xml)" (a: *const fmi3Float64, b: usize);
            fmi3GetContinuousStateDerivatives: fmi3GetContinuousStateDerivativesTYPE = "Model Exchange is not provided (no <ModelExchange> in modelDescription.xml)" (a: *mut fmi3Float64, b: usize);
            fmi3GetEventIndicators: fmi3GetEventIndicatorsTYPE = "Model Exchange is not provided (no <ModelExchange> in modelDescription.xml)" (a: *mut fmi3Float64, b: usize);
            fmi3GetContinuousStates: fmi3GetContinuousStatesTYPE = "Model Exchange is not provided (no <ModelExchange> in modelDescription.xml)" (a: *mut fmi3Float64, b: usize);
            fmi3GetNominalsOfContinuousStates: fmi3GetNominalsOfContinuousStatesTYPE = "Model Exchange is not provided (no <ModelExchange> in modelDescription.xml)" (a: *mut fmi3Float64, b: usize);
            fmi3GetNumberOfEventIndicators: fmi3GetNumberOfEventIndicatorsTYPE = "Model Exchange is not provided (no <ModelExchange> in modelDescription.xml)" (a: *mut usize);
            fmi3GetNumberOfContinuousStates: fmi3GetNumberOfContinuousStatesTYPE = "Model Exchange is not provided (no <ModelExchange> in modelDescription.xml)" (a: *mut usize);
            fmi3ActivateModelPartition: fmi3ActivateModelPartitionTYPE = "Scheduled Execution is not provided" (a: fmi3ValueReference, b: fmi3Float64);
        }
        }
    };
}

/// Implementation detail of [`export_fmi3!`]: one function plus one signature check per line, in
/// an anonymous `const` block where the `fmi-sys` type names are in scope.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_entry_points {
    ($model:ty;
     implemented { $( $c_name:ident : $c_type:ident = $generic:ident ( $($arg:ident : $ty:ty),* ) -> $ret:ty ; )* }
     other_types { $( $o_name:ident : $o_type:ident = $dir:ident $o_ty:literal ( $vr:ident, $nvr:ident; $($o_arg:ident : $o_ty2:ty),* ) ; )* }
     refused { $( $r_name:ident : $r_type:ident = $reason:literal ( $($r_arg:ident : $r_ty:ty),* ) ; )* }
    ) => {
        const _: () = {
            #[allow(unused_imports)]
            use $crate::fmi3::ffi::sys::*;
            $(
                #[doc = concat!("The FMI 3.0 entry point `", stringify!($c_name), "`.")]
                ///
                /// # Safety
                /// Arguments must follow the FMI 3.0 standard for this function.
                #[no_mangle]
                #[allow(non_snake_case)]
                pub unsafe extern "C" fn $c_name($($arg: $ty),*) -> $ret {
                    // SAFETY: forwarded contract.
                    unsafe { $crate::fmi3::ffi::$generic::<$model>($($arg),*) }
                }
                const _: $c_type = Some($c_name);
            )*
            $(
                #[doc = concat!("`", stringify!($o_name), "`: this FMU has no ", $o_ty, " variables.")]
                ///
                /// # Safety
                /// Arguments must follow the FMI 3.0 standard for this function.
                #[no_mangle]
                #[allow(non_snake_case)]
                pub unsafe extern "C" fn $o_name(
                    instance: fmi3Instance, $vr: *const fmi3ValueReference, $nvr: usize, $(_: $o_ty2),*
                ) -> fmi3Status {
                    let name = stringify!($o_name);
                    // SAFETY: forwarded contract.
                    let status = unsafe {
                        $crate::__fmi3_other!($dir, $model, instance, name, $o_ty, $vr, $nvr)
                    };
                    $crate::fmi3::ffi::st(status)
                }
                const _: $o_type = Some($o_name);
            )*
            $(
                #[doc = concat!("`", stringify!($r_name), "`: refused (", $reason, ").")]
                ///
                /// # Safety
                /// `instance` must be NULL or a pointer some FMU handed out.
                #[no_mangle]
                #[allow(non_snake_case)]
                pub unsafe extern "C" fn $r_name(instance: fmi3Instance, $(_: $r_ty),*) -> fmi3Status {
                    // SAFETY: forwarded contract.
                    let status = unsafe {
                        $crate::fmi::calls::refuse::<$model, $crate::fmi3::Fmi3>(instance, stringify!($r_name), $reason)
                    };
                    $crate::fmi3::ffi::st(status)
                }
                const _: $r_type = Some($r_name);
            )*
        };
    };
}

/// Implementation detail of [`export_fmi3!`]: the getter or setter body of a type without variables.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_other {
    (get, $model:ty, $i:ident, $name:ident, $ty:literal, $vr:ident, $nvr:ident) => {
        $crate::fmi::calls::get_other_type::<$model, $crate::fmi3::Fmi3>($i, $name, $ty, $vr, $nvr)
    };
    (set, $model:ty, $i:ident, $name:ident, $ty:literal, $vr:ident, $nvr:ident) => {
        $crate::fmi::calls::set_other_type::<$model, $crate::fmi3::Fmi3>($i, $name, $ty, $vr, $nvr)
    };
}
