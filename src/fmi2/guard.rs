//! The wrapper every instance entry point runs through: null/tag check of the component, call trace,
//! state-machine check, panic containment, and mapping of failures to a logged message, a status and
//! (for model failures) the `Error` state.

use std::panic::{catch_unwind, AssertUnwindSafe};

use fmi_sys::fmi2::{fmi2Component, fmi2Status, fmi2Status_fmi2Error, fmi2Status_fmi2Fatal};

use super::instance::Instance;
use super::live;
use super::model::CoSimModel;
use super::state::{Func, Phase};

/// Why an entry point failed.
#[derive(Debug)]
pub enum Failure {
    /// Bad arguments or call order: logged, `fmi2Error` returned, the instance is left unchanged.
    Usage(String),
    /// The model failed (or broke the runtime's guarantees): logged, `fmi2Error`, state `Error`.
    Model(String),
}

/// What an entry point body returns.
pub type Outcome = Result<fmi2Status, Failure>;

/// Shorthand for a usage failure.
pub fn usage<T>(message: impl Into<String>) -> Result<T, Failure> {
    Err(Failure::Usage(message.into()))
}

/// The instance behind `c`, if `c` is a live `Instance<M>` handed out by `fmi2Instantiate`.
///
/// NULL, foreign, freed and double-freed pointers are rejected through the registry of live
/// pointers *without* being dereferenced; the tag in the instance is a second check.
///
/// # Safety
/// Calls on one instance must not be concurrent (FMI 2.0 section 2.1.5).
pub unsafe fn instance_ptr<M: CoSimModel>(c: fmi2Component) -> Option<*mut Instance<M>> {
    if c.is_null() {
        return None;
    }
    let p = c.cast::<Instance<M>>();
    if !live::is_live(p, Instance::<M>::TAG) {
        return None;
    }
    // SAFETY: `p` is registered as a live instance of `M`; `tag_ok` reads its first word.
    if unsafe { (*p).tag_ok() } {
        Some(p)
    } else {
        None
    }
}

/// The text of a panic payload.
pub fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_owned()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "(non-string panic payload)".to_owned()
    }
}

/// Runs `body` on the instance behind `c` for entry point `func`.
///
/// - NULL or foreign `c` → `fmi2Error` (nothing can be logged: there is no logger to log to).
/// - `trace` is logged under `logCalls` (built only when that category is on).
/// - A call not allowed in the current state → logged error naming the state, `fmi2Error`, no change.
/// - A panic → state `Error` (or stays `Fatal` if the body had entered it), logged, `fmi2Error`
///   (`fmi2Fatal`); it never unwinds into the master.
///
/// # Safety
/// As for [`instance_ptr`]; `body` receives the only live reference to the instance.
pub unsafe fn with_instance<M: CoSimModel>(
    c: fmi2Component,
    func: Func,
    trace: impl FnOnce() -> String,
    body: impl FnOnce(&mut Instance<M>) -> Outcome,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    let Some(ptr) = (unsafe { instance_ptr::<M>(c) }) else {
        return fmi2Status_fmi2Error;
    };
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `ptr` is a live instance and the master does not call into one instance
        // concurrently (spec 2.1.5: an instance is not thread-safe).
        let inst = unsafe { &mut *ptr };
        inst.logger.call(|| format!("{}({})", func.name(), trace()));
        let phase = inst.rt.phase;
        if !func.is_allowed_in(phase) {
            return usage(format!(
                "not allowed in state {phase:?} (allowed in: {})",
                func.allowed_list()
            ));
        }
        body(inst)
    }));
    // SAFETY: the closure above has returned or unwound; no other reference is alive.
    let inst = unsafe { &mut *ptr };
    let name = func.name();
    match result {
        Ok(Ok(status)) => status,
        Ok(Err(Failure::Usage(msg))) => {
            inst.logger.error(&format!(
                "{name}: {msg} [state {:?}, instance unchanged]",
                inst.rt.phase
            ));
            fmi2Status_fmi2Error
        }
        Ok(Err(Failure::Model(msg))) => {
            let from = inst.rt.phase;
            inst.rt.phase = Phase::Error;
            inst.logger.error(&format!(
                "{name}: {msg} [state {from:?} -> Error; call fmi2Reset, fmi2SetFMUstate or fmi2FreeInstance]"
            ));
            fmi2Status_fmi2Error
        }
        Err(payload) => contain_panic(inst, name, payload.as_ref()),
    }
}

/// Moves the instance to `Error` (or keeps `Fatal`) after a panic and logs it.
fn contain_panic<M: CoSimModel>(
    inst: &mut Instance<M>,
    name: &str,
    payload: &(dyn std::any::Any + Send),
) -> fmi2Status {
    let msg = panic_message(payload);
    if inst.rt.phase == Phase::Fatal {
        inst.logger.fatal(&format!(
            "{name}: internal error (panic: {msg}); the instance is unusable, call fmi2FreeInstance"
        ));
        return fmi2Status_fmi2Fatal;
    }
    let from = inst.rt.phase;
    inst.rt.phase = Phase::Error;
    inst.logger.error(&format!(
        "{name}: internal error in the model (panic: {msg}) [state {from:?} -> Error]"
    ));
    fmi2Status_fmi2Error
}

/// `nvr` elements at `ptr` as a slice; NULL is accepted only when `n == 0`.
///
/// # Safety
/// A non-null `ptr` must point to `n` readable, initialised elements for the returned lifetime.
pub unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> Result<&'a [T], Failure> {
    if n == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return usage(format!("{what} is NULL but {n} elements were announced"));
    }
    // SAFETY: forwarded contract.
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// `n` writable elements at `ptr`; NULL is accepted only when `n == 0`.
///
/// # Safety
/// A non-null `ptr` must point to `n` writable elements for the returned lifetime.
pub unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize, what: &str) -> Result<&'a mut [T], Failure> {
    if n == 0 {
        return Ok(&mut []);
    }
    if ptr.is_null() {
        return usage(format!("{what} is NULL but {n} elements were announced"));
    }
    // SAFETY: forwarded contract.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

/// A single output slot; NULL is an error.
///
/// # Safety
/// A non-null `ptr` must be writable.
pub unsafe fn out<'a, T>(ptr: *mut T, what: &str) -> Result<&'a mut T, Failure> {
    if ptr.is_null() {
        return usage(format!("output pointer {what} is NULL"));
    }
    // SAFETY: forwarded contract.
    Ok(unsafe { &mut *ptr })
}
