//! The wrapper every instance entry point runs through: cookie check of the component, call trace,
//! state-machine check, panic containment, and mapping of failures to a logged message, a status and
//! (for model failures) the `Error` state.

use fmi_sys::fmi2::{fmi2Component, fmi2Status, fmi2Status_fmi2Discard, fmi2Status_fmi2Error, fmi2Status_fmi2Fatal};

use super::contract::CoSimModel;
use super::handle;
use super::instance::Instance;
use super::logger::Category;
use super::panic::contain;
use super::state::{Func, Phase};

/// Why an entry point failed.
#[derive(Debug)]
pub enum Failure {
    /// Bad arguments or call order: logged, `fmi2Error` returned, the instance is left unchanged.
    Usage(String),
    /// The model failed (or broke the runtime's guarantees): logged, `fmi2Error`, state `Error`.
    Model(String),
    /// The FMU cannot provide what was asked (e.g. a status kind it does not support): logged under
    /// `logStatusDiscard`, `fmi2Discard` returned, the instance is left unchanged.
    Discard(String),
}

impl Failure {
    /// The message, whatever the kind of failure.
    pub fn into_message(self) -> String {
        match self {
            Failure::Usage(m) | Failure::Model(m) | Failure::Discard(m) => m,
        }
    }
}

/// What an entry point body returns.
pub type Outcome = Result<fmi2Status, Failure>;

/// Shorthand for a usage failure.
pub fn usage<T>(message: impl Into<String>) -> Result<T, Failure> {
    Err(Failure::Usage(message.into()))
}

/// The instance behind `c`, if `c` is a live `Instance<M>` handed out by `fmi2Instantiate`; NULL,
/// stale and foreign pointers are rejected by the cookie of its cell ([`handle`]).
///
/// # Safety
/// `c` must be NULL or a pointer some FMU handed out; calls on one instance must not be concurrent
/// (FMI 2.0 section 2.1.5).
#[inline]
pub unsafe fn instance<'a, M: CoSimModel>(c: fmi2Component) -> Option<&'a mut Instance<M>> {
    // SAFETY: forwarded contract.
    unsafe { handle::get::<Instance<M>>(c, Instance::<M>::TAG) }
}

/// Runs `body` on the instance behind `c` for entry point `func`.
///
/// - NULL or foreign `c` → `fmi2Error` (nothing can be logged: there is no logger to log to).
/// - `trace` is logged under `logCalls` after the call, with the status it returned (built only when
///   that category is on).
/// - A call not allowed in the current state → logged error naming the state, `fmi2Error`, no change.
/// - A panic → state `Error` (or stays `Fatal` if the body had entered it), logged with its location,
///   `fmi2Error` (`fmi2Fatal`); it never unwinds into the master and prints nothing ([`contain`]).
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
    let Some(inst) = (unsafe { instance::<M>(c) }) else {
        return fmi2Status_fmi2Error;
    };
    let result = contain(|| {
        // The arguments as the call received them, logged after it with its outcome.
        let traced = (inst.logger.is_enabled(Category::Calls)).then(|| format!("{}({})", func.name(), trace()));
        let phase = inst.rt.phase;
        let status = if !func.is_allowed_in(phase) {
            report(inst, func, not_allowed(func, phase))
        } else {
            match body(inst) {
                Ok(status) => status,
                Err(failure) => report(inst, func, failure),
            }
        };
        if let Some(trace) = traced {
            inst.logger.call_outcome(status, &trace);
        }
        status
    });
    match result {
        Ok(status) => status,
        Err(panic) => contain_panic(inst, func.name(), &panic),
    }
}

/// Why `func` may not be called in `phase`.
#[cold]
fn not_allowed(func: Func, phase: Phase) -> Failure {
    // A master that ignores fmi2Discard (fmpy's simulate_fmu does) lands here next: say why.
    let after_discard = if phase == Phase::StepFailed {
        "; the last fmi2DoStep returned fmi2Discard (its reason is the logStatusDiscard message before \
         this one) and the master went on as if it had succeeded: after a discard, restore a saved FMU \
         state (fmi2SetFMUstate) and retry, or end the run with fmi2Terminate or fmi2Reset"
    } else {
        ""
    };
    Failure::Usage(format!(
        "not allowed in state {phase:?} (allowed in: {}){after_discard}",
        func.allowed_list()
    ))
}

/// Logs a failed call of `func` and returns its status; a model failure moves the instance to `Error`.
#[cold]
#[inline(never)]
fn report<M: CoSimModel>(inst: &mut Instance<M>, func: Func, failure: Failure) -> fmi2Status {
    let name = func.name();
    match failure {
        Failure::Usage(msg) => {
            inst.logger.error(&format!(
                "{name}: {msg} [state {:?}, instance unchanged]",
                inst.rt.phase
            ));
            fmi2Status_fmi2Error
        }
        Failure::Model(msg) => {
            let from = inst.rt.phase;
            inst.rt.phase = Phase::Error;
            inst.logger.error(&format!(
                "{name}: {msg} [state {from:?} -> Error; call fmi2Reset, fmi2SetFMUstate or fmi2FreeInstance]"
            ));
            fmi2Status_fmi2Error
        }
        Failure::Discard(msg) => {
            inst.logger.discard(&format!("{name}: {msg} [instance unchanged]"));
            fmi2Status_fmi2Discard
        }
    }
}

/// Moves the instance to `Error` (or keeps `Fatal`) after a panic and logs it.
fn contain_panic<M: CoSimModel>(inst: &mut Instance<M>, name: &str, msg: &str) -> fmi2Status {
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

/// Checks what `std::slice::from_raw_parts` requires of `(ptr, n)` and no caller can promise for
/// absurd arguments: non-NULL unless `n == 0`, aligned, and `n` elements spanning at most
/// `isize::MAX` bytes without wrapping around the address space. `false` for `n == 0` (no slice
/// needs building); every violation is a usage error naming `what`.
#[inline]
fn check_array<T>(ptr: *const T, n: usize, what: &str) -> Result<bool, Failure> {
    if n == 0 {
        return Ok(false);
    }
    let size = std::mem::size_of::<T>().max(1);
    let fits = n
        .checked_mul(size)
        .filter(|bytes| *bytes <= isize::MAX as usize)
        .and_then(|bytes| (ptr as usize).checked_add(bytes))
        .is_some();
    if ptr.is_null() || !fits || !ptr.is_aligned() {
        return Err(bad_array(ptr, n, what));
    }
    Ok(true)
}

/// Why [`check_array`] refused `(ptr, n)`.
#[cold]
#[inline(never)]
fn bad_array<T>(ptr: *const T, n: usize, what: &str) -> Failure {
    let size = std::mem::size_of::<T>().max(1);
    Failure::Usage(if ptr.is_null() {
        format!("{what} is NULL but {n} elements were announced")
    } else if !ptr.is_aligned() && n.checked_mul(size).is_some_and(|b| b <= isize::MAX as usize) {
        format!("{what} = {ptr:?} is not aligned for its element type")
    } else {
        format!("{what}: {n} elements of {size} bytes were announced, more than any address space holds")
    })
}

/// `n` elements at `ptr` as a slice, after [`check_array`]; NULL is accepted only when `n == 0`.
///
/// # Safety
/// A non-null `ptr` must point to `n` readable, initialised elements for the returned lifetime.
#[inline]
pub unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> Result<&'a [T], Failure> {
    if !check_array(ptr, n, what)? {
        return Ok(&[]);
    }
    // SAFETY: `check_array` established what the caller cannot: non-NULL, aligned, size within
    // `isize::MAX`; readability of the `n` elements is the forwarded contract.
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// `n` writable elements at `ptr`, after [`check_array`]; NULL is accepted only when `n == 0`.
///
/// # Safety
/// A non-null `ptr` must point to `n` writable elements for the returned lifetime.
#[inline]
pub unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize, what: &str) -> Result<&'a mut [T], Failure> {
    if !check_array(ptr, n, what)? {
        return Ok(&mut []);
    }
    // SAFETY: as in `slice`; writability of the `n` elements is the forwarded contract.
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
