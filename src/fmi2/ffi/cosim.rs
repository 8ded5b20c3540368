//! Co-Simulation functions: `fmi2DoStep`, the status queries, and the unsupported optional
//! functions (directional derivatives, input/output derivatives, `fmi2CancelStep`), which log why
//! and return `fmi2Error`.

use fmi_sys::fmi2::{
    fmi2Boolean, fmi2Component, fmi2False, fmi2Integer, fmi2Real, fmi2Status, fmi2StatusKind,
    fmi2StatusKind_fmi2DoStepStatus, fmi2StatusKind_fmi2LastSuccessfulTime, fmi2StatusKind_fmi2PendingStatus,
    fmi2StatusKind_fmi2Terminated, fmi2Status_fmi2Discard, fmi2Status_fmi2Error, fmi2Status_fmi2OK,
    fmi2Status_fmi2Warning, fmi2String, fmi2ValueReference,
};

use super::super::contract::{CoSimModel, ModelError};
use super::super::guard::{out, usage, with_instance, Failure};
use super::super::instance::Instance;
use super::super::state::{Func, Phase};

/// Relative tolerance for matching `currentCommunicationPoint` with the FMU's time, and a step's end
/// with `stopTime`: `|t - t_fmu| <= 1e-9 · max(1, |t_fmu|)`.
///
/// After every accepted step the FMU adopts the master's clock (`t_fmu = t + h`), so only the
/// rounding of one addition has to be absorbed; a master that accumulates its time differently
/// (e.g. `n · h`) stays within this tolerance for any practical number of steps.
pub const COMM_POINT_REL_TOLERANCE: f64 = 1e-9;

fn tolerance(t: f64) -> f64 {
    COMM_POINT_REL_TOLERANCE * t.abs().max(1.0)
}

/// `lo < x < hi`; false for NaN (two compares, where `is_finite` costs bit arithmetic).
fn between(lo: f64, x: f64, hi: f64) -> bool {
    lo < x && x < hi
}

/// `|d| <= tol`; false for NaN and infinite `d`.
fn within(d: f64, tol: f64) -> bool {
    d.abs() <= tol
}

/// `fmi2DoStep`: advances the model over `[t, t + h)`.
///
/// - `h` must be finite and > 0, `t` must equal the FMU's time (see [`COMM_POINT_REL_TOLERANCE`]),
///   `t + h` must be finite and must not pass a defined `stopTime`, and the model's
///   `CoSimModel::check_step` must accept the step (usage errors, instance unchanged).
/// - warnings of `CoSimModel::check_step` are logged and a successful step returns `fmi2Warning`.
/// - `ModelError::Discard` → `fmi2Discard`, state `StepFailed`, time not advanced.
/// - `ModelError::Error`, a panic, or a non-finite Real output afterwards (as far as the step decides
///   it, see [`crate::fmi2::instance::Instance::outputs_after_step`]) → `fmi2Error`, state `Error`.
///
/// # Safety
/// `c` must be NULL or a live instance of this FMU.
pub unsafe fn do_step<M: CoSimModel>(
    c: fmi2Component,
    current_communication_point: fmi2Real,
    communication_step_size: fmi2Real,
    no_set_fmu_state_prior_to_current_point: fmi2Boolean,
) -> fmi2Status {
    let (t, h) = (current_communication_point, communication_step_size);
    let body = |inst: &mut Instance<M>| {
        if !between(0.0, h, f64::INFINITY) {
            return usage(format!("communicationStepSize = {h} must be finite and > 0"));
        }
        let now = inst.rt.time;
        // A NaN or infinite `t` fails too: its distance to the FMU's time is not within the tolerance.
        if !within(t - now, tolerance(now)) {
            return usage(format!(
                "currentCommunicationPoint = {t} does not match the FMU's time {now} (difference {:e}, tolerance {:e})",
                t - now,
                tolerance(now)
            ));
        }
        if !between(f64::NEG_INFINITY, t + h, f64::INFINITY) {
            return usage(format!(
                "step from {t} with h = {h} ends at {}, which is not a finite time",
                t + h
            ));
        }
        if let Some(stop) = inst.rt.stop_time {
            if t + h > stop + tolerance(stop) {
                return usage(format!(
                    "step from {t} with h = {h} ends at {} after stopTime = {stop}",
                    t + h
                ));
            }
        }
        let warnings = inst
            .model
            .check_step(t, h)
            .map_err(|e| Failure::Usage(format!("step from {t} with h = {h} refused: {e}")))?;
        // Outputs stale since the last set are computed first: the step uses them (e.g. a
        // controller's torque), `CoSimModel::do_step` may rely on them being current, and
        // their failure is reported here.
        let result = inst
            .refresh_outputs()
            .map_err(|e| ("computing the outputs before the step", e))
            .and_then(|()| inst.model.do_step(t, h).map_err(|e| ("the step", e)))
            .and_then(|()| {
                inst.outputs_after_step(t + h)
                    .map_err(|e| ("checking the outputs after the step", e))
            });
        match result {
            Ok(()) => {
                inst.rt.time = t + h;
                for w in &warnings {
                    inst.logger
                        .warning(&format!("fmi2DoStep: step from {t} with h = {h}: {w}"));
                }
                let status = if warnings.is_empty() {
                    fmi2Status_fmi2OK
                } else {
                    fmi2Status_fmi2Warning
                };
                inst.rt.last_step_status = status;
                Ok(status)
            }
            Err((what, ModelError::Discard(m))) => {
                inst.rt.phase = Phase::StepFailed;
                inst.rt.last_step_status = fmi2Status_fmi2Discard;
                inst.rt.outputs_stale = true;
                inst.logger.discard(&format!(
                            "fmi2DoStep: step from {t} with h = {h} discarded in {what}: {m} [state StepComplete -> StepFailed; last successful time {now}; restore an FMU state with fmi2SetFMUstate, or fmi2Terminate/fmi2Reset]"
                        ));
                Ok(fmi2Status_fmi2Discard)
            }
            Err((what, ModelError::Error(m))) => {
                inst.rt.last_step_status = fmi2Status_fmi2Error;
                Err(Failure::Model(format!(
                    "step from {t} with h = {h} failed in {what}: {m}"
                )))
            }
        }
    };
    // SAFETY: `c` is NULL or a pointer some FMU handed out (forwarded contract).
    unsafe {
        with_instance::<M>(
            c,
            Func::DoStep,
            || {
                format!("currentCommunicationPoint={t}, communicationStepSize={h}, noSetFMUStatePriorToCurrentPoint={no_set_fmu_state_prior_to_current_point}")
            },
            body,
        )
    }
}

/// `fmi2CancelStep`: steps are never pending (`canRunAsynchronuously="false"`), so it is never
/// allowed.
///
/// # Safety
/// `c` must be NULL or a live instance of this FMU.
pub unsafe fn cancel_step<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { with_instance::<M>(c, Func::CancelStep, String::new, |_| usage("unreachable")) }
}

/// Name of a status kind for messages.
fn kind_name(s: fmi2StatusKind) -> String {
    [
        (fmi2StatusKind_fmi2DoStepStatus, "fmi2DoStepStatus"),
        (fmi2StatusKind_fmi2PendingStatus, "fmi2PendingStatus"),
        (fmi2StatusKind_fmi2LastSuccessfulTime, "fmi2LastSuccessfulTime"),
        (fmi2StatusKind_fmi2Terminated, "fmi2Terminated"),
    ]
    .iter()
    .find(|(k, _)| *k == s)
    .map_or_else(|| format!("unknown status kind {s}"), |(_, n)| (*n).to_owned())
}

/// FMI 2.0 (section 4.2.3): a status kind the FMU cannot provide yields `fmi2Discard`.
fn unsupported_kind<T>(s: fmi2StatusKind, supported: &str) -> Result<T, Failure> {
    Err(Failure::Discard(format!(
        "{} is not provided here ({supported})",
        kind_name(s)
    )))
}

/// `fmi2GetStatus`: `fmi2DoStepStatus` → the status the last `fmi2DoStep` returned.
///
/// # Safety
/// Pointer arguments must be valid as the FMI 2.0 standard describes.
pub unsafe fn get_status<M: CoSimModel>(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status {
    let body = |inst: &mut Instance<M>| {
        // SAFETY: a non-NULL `value` is writable (forwarded contract).
        let value = unsafe { out(value, "value") }?;
        if s != fmi2StatusKind_fmi2DoStepStatus {
            return unsupported_kind(s, "only fmi2DoStepStatus");
        }
        *value = inst.rt.last_step_status;
        Ok(fmi2Status_fmi2OK)
    };
    // SAFETY: `c` is NULL or a pointer some FMU handed out (forwarded contract).
    unsafe { with_instance::<M>(c, Func::GetStatus, || kind_name(s), body) }
}

/// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime` → the FMU's current time.
///
/// # Safety
/// Pointer arguments must be valid as the FMI 2.0 standard describes.
pub unsafe fn get_real_status<M: CoSimModel>(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
    let body = |inst: &mut Instance<M>| {
        // SAFETY: a non-NULL `value` is writable (forwarded contract).
        let value = unsafe { out(value, "value") }?;
        if s != fmi2StatusKind_fmi2LastSuccessfulTime {
            return unsupported_kind(s, "only fmi2LastSuccessfulTime");
        }
        *value = inst.rt.time;
        Ok(fmi2Status_fmi2OK)
    };
    // SAFETY: `c` is NULL or a pointer some FMU handed out (forwarded contract).
    unsafe { with_instance::<M>(c, Func::GetRealStatus, || kind_name(s), body) }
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
    let body = |_: &mut Instance<M>| {
        // SAFETY: a non-NULL `value` is writable (forwarded contract).
        unsafe { out(value, "value") }?;
        unsupported_kind(s, "FMI 2.0 defines no Integer status")
    };
    // SAFETY: `c` is NULL or a pointer some FMU handed out (forwarded contract).
    unsafe { with_instance::<M>(c, Func::GetIntegerStatus, || kind_name(s), body) }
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
    let body = |_: &mut Instance<M>| {
        // SAFETY: a non-NULL `value` is writable (forwarded contract).
        let value = unsafe { out(value, "value") }?;
        if s != fmi2StatusKind_fmi2Terminated {
            return unsupported_kind(s, "only fmi2Terminated");
        }
        *value = fmi2False as fmi2Boolean;
        Ok(fmi2Status_fmi2OK)
    };
    // SAFETY: `c` is NULL or a pointer some FMU handed out (forwarded contract).
    unsafe { with_instance::<M>(c, Func::GetBooleanStatus, || kind_name(s), body) }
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
    let body = |_: &mut Instance<M>| {
        // SAFETY: a non-NULL `value` is writable (forwarded contract).
        unsafe { out(value, "value") }?;
        unsupported_kind(s, "no step is ever pending: asynchronous stepping is not supported")
    };
    // SAFETY: `c` is NULL or a pointer some FMU handed out (forwarded contract).
    unsafe { with_instance::<M>(c, Func::GetStringStatus, || kind_name(s), body) }
}

/// `fmi2GetDirectionalDerivative`: not provided (`providesDirectionalDerivative="false"`).
///
/// # Safety
/// `c` must be NULL or a live instance of this FMU.
pub unsafe fn get_directional_derivative<M: CoSimModel>(
    c: fmi2Component,
    _v_unknown_ref: *const fmi2ValueReference,
    n_unknown: usize,
    _v_known_ref: *const fmi2ValueReference,
    n_known: usize,
    _dv_known: *const fmi2Real,
    _dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    let body = |_: &mut Instance<M>| usage("not supported by this FMU (providesDirectionalDerivative=\"false\")");
    // SAFETY: `c` is NULL or a pointer some FMU handed out (forwarded contract).
    unsafe {
        with_instance::<M>(
            c,
            Func::GetDirectionalDerivative,
            || format!("nUnknown={n_unknown}, nKnown={n_known}"),
            body,
        )
    }
}

/// `fmi2SetRealInputDerivatives`: not supported (`canInterpolateInputs="false"`).
///
/// # Safety
/// `c` must be NULL or a live instance of this FMU.
pub unsafe fn set_real_input_derivatives<M: CoSimModel>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    let body = |_: &mut Instance<M>| {
        usage("not supported by this FMU (canInterpolateInputs=\"false\"): inputs are held constant over a step")
    };
    // SAFETY: `c` is NULL or a pointer some FMU handed out (forwarded contract).
    unsafe { with_instance::<M>(c, Func::SetRealInputDerivatives, || format!("nvr={nvr}"), body) }
}

/// `fmi2GetRealOutputDerivatives`: not supported (`maxOutputDerivativeOrder="0"`).
///
/// # Safety
/// `c` must be NULL or a live instance of this FMU.
pub unsafe fn get_real_output_derivatives<M: CoSimModel>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    let body = |_: &mut Instance<M>| usage("not supported by this FMU (maxOutputDerivativeOrder=\"0\")");
    // SAFETY: `c` is NULL or a pointer some FMU handed out (forwarded contract).
    unsafe { with_instance::<M>(c, Func::GetRealOutputDerivatives, || format!("nvr={nvr}"), body) }
}
