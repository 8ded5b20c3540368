//! `fmi2Get*` / `fmi2Set*` for Real, Integer, Boolean and String.
//!
//! Gets recompute stale outputs first. Sets are all-or-nothing (see [`crate::fmi2::values`]) and mark
//! the outputs stale when they may depend on the values set
//! ([`crate::fmi2::instance::Instance::values_set`]). Real values take the dense hot path of
//! [`crate::fmi2::reals`] when they can. Booleans: any non-zero `fmi2Boolean` is true; gets write
//! `fmi2True`/`fmi2False`.

use fmi_sys::fmi2::{
    fmi2Boolean, fmi2Component, fmi2False, fmi2Integer, fmi2Real, fmi2Status, fmi2Status_fmi2OK, fmi2String, fmi2True,
    fmi2ValueReference,
};

use super::super::guard::{slice, slice_mut, usage, with_instance, Failure};
use super::super::instance::Instance;
use super::super::logger::c_text;
use super::super::model::{Access, Causality, CoSimModel, Variable, MAX_STRING_LEN};
use super::super::state::Func;
use super::super::values::{
    check_known, check_real, check_settable, get_all, list_bounded, resolve, set_all, Checked, Rejection, VarType,
};
use super::{c_str, show};

/// The dense fast path of a value type: Real has one ([`crate::fmi2::reals`]); Integer and Boolean
/// (both `c_int`) always take the checked path. Each method may decline, and the checked path then
/// decides.
trait FastPath<M: CoSimModel>: Sized {
    fn known(_inst: &Instance<M>, _vrs: &[u32]) -> bool {
        false
    }
    fn read(_inst: &Instance<M>, _vrs: &[u32], _out: &mut [Self]) -> bool {
        false
    }
    fn write(_inst: &mut Instance<M>, _vrs: &[u32], _values: &[Self]) -> Option<bool> {
        None
    }
}

impl<M: CoSimModel> FastPath<M> for fmi2Real {
    fn known(inst: &Instance<M>, vrs: &[u32]) -> bool {
        inst.reals.known(vrs)
    }
    fn read(inst: &Instance<M>, vrs: &[u32], out: &mut [f64]) -> bool {
        inst.reals.read(&inst.model, vrs, out)
    }
    fn write(inst: &mut Instance<M>, vrs: &[u32], values: &[f64]) -> Option<bool> {
        inst.reals.write(&mut inst.model, inst.rt.phase, vrs, values)
    }
}

impl<M: CoSimModel> FastPath<M> for fmi2Integer {}

/// Shared body of the numeric getters.
///
/// # Safety
/// Pointer arguments must be valid for `nvr` elements (or NULL with `nvr == 0`).
unsafe fn get_typed<M: CoSimModel, T: Copy + std::fmt::Display + FastPath<M>>(
    c: fmi2Component,
    func: Func,
    ty: VarType,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut T,
    getter: impl Fn(&'static Variable<M>, &M) -> Option<T>,
) -> fmi2Status {
    // SAFETY: forwarded contract (for every `unsafe` below).
    unsafe {
        with_instance::<M>(
            c,
            func,
            || format!("nvr={nvr}, vr={}", show(vr, nvr)),
            |inst| {
                let vrs = slice(vr, nvr, "vr")?;
                let out = slice_mut(value, nvr, "value")?;
                if nvr == 0 {
                    return Ok(fmi2Status_fmi2OK);
                }
                // Bad value references are reported before anything is computed, so that a failed
                // call has no side effect at all.
                if !T::known(inst, vrs) {
                    check_known::<M>(&inst.index, ty, vrs).map_err(Failure::Usage)?;
                }
                inst.refresh_outputs().map_err(|e| {
                    Failure::Usage(format!(
                        "cannot compute the outputs from the current inputs and parameters: {e} (outputs stay stale; set valid inputs and retry)"
                    ))
                })?;
                if !T::read(inst, vrs, out) {
                    get_all(&inst.model, &inst.index, ty, vrs, out, getter).map_err(Failure::Usage)?;
                }
                inst.logger
                    .call(|| format!("{}: values = {}", func.name(), show(value, nvr)));
                Ok(fmi2Status_fmi2OK)
            },
        )
    }
}

/// Shared body of the numeric setters.
///
/// # Safety
/// Pointer arguments must be valid for `nvr` elements (or NULL with `nvr == 0`).
unsafe fn set_typed<M: CoSimModel, T: Copy + std::fmt::Debug + std::fmt::Display + FastPath<M>, S>(
    c: fmi2Component,
    func: Func,
    ty: VarType,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T,
    setter: impl Fn(&'static Variable<M>, T) -> Checked<M, S>,
) -> fmi2Status {
    // SAFETY: forwarded contract (for every `unsafe` below).
    unsafe {
        with_instance::<M>(
            c,
            func,
            || format!("nvr={nvr}, vr={}, value={}", show(vr, nvr), show(value, nvr)),
            |inst| {
                let vrs = slice(vr, nvr, "vr")?;
                let values = slice(value, nvr, "value")?;
                if nvr == 0 {
                    return Ok(fmi2Status_fmi2OK);
                }
                let phase = inst.rt.phase;
                inst.set_values(func.name(), ty, vrs, |inst| match T::write(inst, vrs, values) {
                    Some(parameter) => Ok(parameter),
                    None => set_all(&mut inst.model, &inst.index, phase, ty, vrs, values, setter),
                })
                .map_err(Failure::Usage)
            },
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
    unsafe {
        get_typed::<M, fmi2Real>(c, Func::GetReal, VarType::Real, vr, nvr, value, |v, m| match v.access {
            Access::Real { get, .. } => Some(get(m)),
            _ => None,
        })
    }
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
    unsafe {
        get_typed::<M, fmi2Integer>(c, Func::GetInteger, VarType::Integer, vr, nvr, value, |v, m| {
            match v.access {
                Access::Integer { get, .. } => Some(get(m)),
                _ => None,
            }
        })
    }
}

/// `fmi2GetBoolean`.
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
    unsafe {
        get_typed::<M, fmi2Boolean>(c, Func::GetBoolean, VarType::Boolean, vr, nvr, value, |v, m| {
            match v.access {
                Access::Boolean { get, .. } => Some(if get(m) {
                    fmi2True as fmi2Boolean
                } else {
                    fmi2False as fmi2Boolean
                }),
                _ => None,
            }
        })
    }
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
    // SAFETY: forwarded contract (for every `unsafe` below).
    unsafe {
        with_instance::<M>(
            c,
            Func::GetString,
            || format!("nvr={nvr}, vr={}", show(vr, nvr)),
            |inst| {
                let vrs = slice(vr, nvr, "vr")?;
                let out = slice_mut(value, nvr, "value")?;
                if nvr == 0 {
                    return Ok(fmi2Status_fmi2OK);
                }
                check_known::<M>(&inst.index, VarType::String, vrs).map_err(Failure::Usage)?;
                let vars = M::variables();
                inst.strings.clear();
                for &vr in vrs {
                    let row = inst.index.find(VarType::String, vr).expect("checked above");
                    if let Access::String { get, .. } = vars[row].access {
                        inst.strings.push(c_text(get(&inst.model)));
                    }
                }
                for (slot, text) in out.iter_mut().zip(&inst.strings) {
                    *slot = text.as_ptr();
                }
                Ok(fmi2Status_fmi2OK)
            },
        )
    }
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
    unsafe {
        set_typed::<M, fmi2Real, f64>(c, Func::SetReal, VarType::Real, vr, nvr, value, |v, x| match v.access {
            Access::Real { set: Some(set), .. } => {
                check_real(v, x)?;
                Ok((set, x))
            }
            _ => Err(Rejection::WrongType),
        })
    }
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
    unsafe {
        set_typed::<M, fmi2Integer, i32>(c, Func::SetInteger, VarType::Integer, vr, nvr, value, |v, x| {
            match v.access {
                Access::Integer { set: Some(set), .. } => Ok((set, x)),
                _ => Err(Rejection::WrongType),
            }
        })
    }
}

/// `fmi2SetBoolean`.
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
    unsafe {
        set_typed::<M, fmi2Boolean, bool>(c, Func::SetBoolean, VarType::Boolean, vr, nvr, value, |v, x| {
            match v.access {
                Access::Boolean { set: Some(set), .. } => Ok((set, x != 0)),
                _ => Err(Rejection::WrongType),
            }
        })
    }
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
    // SAFETY: forwarded contract (for every `unsafe` below).
    unsafe {
        with_instance::<M>(
            c,
            Func::SetString,
            || format!("nvr={nvr}, vr={}", show(vr, nvr)),
            |inst| {
                let vrs = slice(vr, nvr, "vr")?;
                let values = slice(value, nvr, "value")?;
                let phase = inst.rt.phase;
                // The variable's problem and the value's, each reported (both, if both are wrong).
                let variable = |vr: u32| -> Result<&'static Variable<M>, String> {
                    let var = resolve::<M>(&inst.index, VarType::String, vr)?;
                    check_settable(var, phase)?;
                    Ok(var)
                };
                let text = |k: usize, p: fmi2String| -> Result<&str, String> {
                    let text = c_str(p, &format!("value[{k}]")).map_err(Failure::into_message)?;
                    if text.len() > MAX_STRING_LEN {
                        return Err(format!(
                            "value[{k}] has {} bytes, more than the {MAX_STRING_LEN} a String value may have",
                            text.len()
                        ));
                    }
                    Ok(text)
                };
                let problems = vrs.iter().zip(values).enumerate().flat_map(|(k, (&vr, &p))| {
                    let var = variable(vr).err().map(|e| format!("vr[{k}] = {vr}: {e}"));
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
                    .map(|(k, (&vr, &p))| Ok((variable(vr)?, text(k, p)?)))
                    .collect::<Result<_, String>>()
                    .map_err(Failure::Usage)?;
                inst.set_values(Func::SetString.name(), VarType::String, vrs, |inst| {
                    let mut parameter = false;
                    for (var, value) in applied {
                        if let Access::String { set: Some(set), .. } = var.access {
                            set(&mut inst.model, value);
                        }
                        parameter |= var.causality == Causality::Parameter;
                    }
                    Ok(parameter)
                })
                .map_err(Failure::Usage)
            },
        )
    }
}
