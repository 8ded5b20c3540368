//! `fmi2Get*` / `fmi2Set*` for Real, Integer, Boolean and String.
//!
//! Thin: every value is checked and applied by the model type's table ([`crate::fmi2::values`]).
//! Gets recompute stale outputs first. Sets are all-or-nothing and mark the outputs stale when they
//! may depend on the values set ([`crate::fmi2::instance::Instance::set_values`]). Booleans: any
//! non-zero `fmi2Boolean` is true; gets write `fmi2True`/`fmi2False`.

use fmi_sys::fmi2::{
    fmi2Boolean, fmi2Component, fmi2Integer, fmi2Real, fmi2Status, fmi2Status_fmi2OK, fmi2String, fmi2ValueReference,
};

use super::super::contract::{Access, Causality, CoSimModel, Text, MAX_STRING_LEN};
use super::super::guard::{slice, slice_mut, usage, with_instance, Failure};
use super::super::instance::Instance;
use super::super::logger::c_text;
use super::super::state::Func;
use super::super::values::{list_bounded, Boolean, Integer, Kind, Real, VarType};
use super::{c_str, show};

/// Shared body of the numeric getters: the value references are checked before anything is
/// computed, so that a failed call has no side effect at all; then stale outputs are recomputed
/// and the values read.
///
/// # Safety
/// Pointer arguments must be valid for `nvr` elements (or NULL with `nvr == 0`).
unsafe fn get_typed<M: CoSimModel, K: Kind>(
    c: fmi2Component,
    func: Func,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut K::C,
) -> fmi2Status {
    let body = |inst: &mut Instance<M>| {
        // SAFETY: `vr` and `value` point to `nvr` elements (forwarded contract).
        let (vrs, out) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        if nvr == 0 {
            return Ok(fmi2Status_fmi2OK);
        }
        inst.table.check_known(K::TYPE, vrs).map_err(Failure::Usage)?;
        inst.refresh_outputs().map_err(|e| {
            Failure::Usage(format!(
                "cannot compute the outputs from the current inputs and parameters: {e} (outputs stay stale; set valid inputs and retry)"
            ))
        })?;
        inst.table.get::<K>(&inst.model, vrs, out);
        inst.logger.call(|| {
            // SAFETY: `value` points to the `nvr` elements just written.
            let values = unsafe { show(value, nvr) };
            format!("{}: values = {values}", func.name())
        });
        Ok(fmi2Status_fmi2OK)
    };
    // SAFETY: `c` as the FMI standard describes (forwarded contract); `show` reads `nvr` elements.
    unsafe { with_instance::<M>(c, func, || format!("nvr={nvr}, vr={}", show(vr, nvr)), body) }
}

/// Shared body of the numeric setters: all values checked ([`crate::fmi2::values::Table::check`]),
/// then all applied.
///
/// # Safety
/// Pointer arguments must be valid for `nvr` elements (or NULL with `nvr == 0`).
unsafe fn set_typed<M: CoSimModel, K: Kind>(
    c: fmi2Component,
    func: Func,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const K::C,
) -> fmi2Status {
    let body = |inst: &mut Instance<M>| {
        // SAFETY: `vr` and `value` point to `nvr` elements (forwarded contract).
        let (vrs, values) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
        if nvr == 0 {
            return Ok(fmi2Status_fmi2OK);
        }
        inst.set::<K>(func.name(), vrs, values).map_err(Failure::Usage)
    };
    // SAFETY: `c` as the FMI standard describes (forwarded contract); `show` reads `nvr` elements.
    unsafe {
        with_instance::<M>(
            c,
            func,
            || format!("nvr={nvr}, vr={}, value={}", show(vr, nvr), show(value, nvr)),
            body,
        )
    }
}

/// `fmi2GetReal`.
///
/// # Safety
/// Pointer arguments must be valid as the FMI 2.0 standard describes.
pub unsafe fn get_real<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { get_typed::<M, Real>(c, Func::GetReal, vr, nvr, value) }
}

/// `fmi2GetInteger`.
///
/// # Safety
/// Pointer arguments must be valid as the FMI 2.0 standard describes.
pub unsafe fn get_integer<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { get_typed::<M, Integer>(c, Func::GetInteger, vr, nvr, value) }
}

/// `fmi2GetBoolean`: writes `fmi2True`/`fmi2False`.
///
/// # Safety
/// Pointer arguments must be valid as the FMI 2.0 standard describes.
pub unsafe fn get_boolean<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { get_typed::<M, Boolean>(c, Func::GetBoolean, vr, nvr, value) }
}

/// `fmi2GetString`: the texts of String variables, as C strings owned by the instance that stay valid
/// until the next `fmi2GetString` on it (the standard asks for "until the next call").
///
/// # Safety
/// Pointer arguments must be valid as the FMI 2.0 standard describes.
pub unsafe fn get_string<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    let body = |inst: &mut Instance<M>| {
        // SAFETY: `vr` and `value` point to `nvr` elements (forwarded contract).
        let (vrs, out) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        if nvr == 0 {
            return Ok(fmi2Status_fmi2OK);
        }
        inst.table.check_known(VarType::String, vrs).map_err(Failure::Usage)?;
        inst.strings.clear();
        for &vr in vrs {
            if let Some(slot) = inst.table.strings().find(vr) {
                inst.strings.push(c_text((slot.at.get)(&inst.model)));
            }
        }
        for (slot, text) in out.iter_mut().zip(&inst.strings) {
            *slot = text.as_ptr();
        }
        Ok(fmi2Status_fmi2OK)
    };
    // SAFETY: `c` as the FMI standard describes (forwarded contract); `show` reads `nvr` elements.
    unsafe { with_instance::<M>(c, Func::GetString, || format!("nvr={nvr}, vr={}", show(vr, nvr)), body) }
}

/// `fmi2SetReal`: every value must be finite and within the variable's `[min, max]`.
///
/// # Safety
/// Pointer arguments must be valid as the FMI 2.0 standard describes.
pub unsafe fn set_real<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { set_typed::<M, Real>(c, Func::SetReal, vr, nvr, value) }
}

/// `fmi2SetInteger`.
///
/// # Safety
/// Pointer arguments must be valid as the FMI 2.0 standard describes.
pub unsafe fn set_integer<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { set_typed::<M, Integer>(c, Func::SetInteger, vr, nvr, value) }
}

/// `fmi2SetBoolean`: any non-zero value is true.
///
/// # Safety
/// Pointer arguments must be valid as the FMI 2.0 standard describes.
pub unsafe fn set_boolean<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { set_typed::<M, Boolean>(c, Func::SetBoolean, vr, nvr, value) }
}

/// `fmi2SetString`: all-or-nothing like the other setters. Every value must be a non-NULL, valid
/// UTF-8 string of at most [`MAX_STRING_LEN`] bytes, for a String variable settable in the current
/// state; otherwise nothing is applied and the message names every offending pair.
///
/// # Safety
/// Pointer arguments must be valid as the FMI 2.0 standard describes.
pub unsafe fn set_string<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    let body = |inst: &mut Instance<M>| {
        // SAFETY: `vr` and `value` point to `nvr` elements (forwarded contract).
        let (vrs, values) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
        let (table, phase) = (inst.table, inst.rt.phase);
        let text = |k: usize, p: fmi2String| -> Result<&str, String> {
            // SAFETY: a non-NULL value is a NUL-terminated string (forwarded contract).
            let text = unsafe { c_str(p, &format!("value[{k}]")) }.map_err(Failure::into_message)?;
            if text.len() > MAX_STRING_LEN {
                return Err(format!(
                    "value[{k}] has {} bytes, more than the {MAX_STRING_LEN} a String value may have",
                    text.len()
                ));
            }
            Ok(text)
        };
        // The variable's problem and the value's, each reported (both, if both are wrong).
        let problems = vrs.iter().zip(values).enumerate().flat_map(|(k, (&vr, &p))| {
            let var = table.settable_string(vr, phase).err();
            let var = var.map(|e| format!("vr[{k}] = {vr}: {e}"));
            var.into_iter().chain(text(k, p).err())
        });
        let (count, listed) = list_bounded(problems);
        if count > 0 {
            return usage(format!("nothing applied: {listed}"));
        }
        let applied: Vec<_> = vrs
            .iter()
            .zip(values)
            .enumerate()
            .map(|(k, (&vr, &p))| Ok((table.settable_string(vr, phase)?, text(k, p)?)))
            .collect::<Result<_, String>>()
            .map_err(Failure::Usage)?;
        let parameter = applied.iter().any(|(var, _)| var.causality == Causality::Parameter);
        inst.set_values(Func::SetString.name(), parameter, |model| {
            for (var, value) in applied {
                if let Access::String(Text { set: Some(set), .. }) = var.access {
                    set(model, value);
                }
            }
        })
        .map_err(Failure::Usage)
    };
    // SAFETY: `c` as the FMI standard describes (forwarded contract); `show` reads `nvr` elements.
    unsafe { with_instance::<M>(c, Func::SetString, || format!("nvr={nvr}, vr={}", show(vr, nvr)), body) }
}
