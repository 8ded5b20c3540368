//! Panic containment for FMI calls: a panic inside an entry point never unwinds into the master and
//! never writes to the host's stderr.
//!
//! Rust's default panic hook prints "thread '…' panicked at …" to stderr (and, with
//! `RUST_BACKTRACE=1`, captures a backtrace whose symbolizer cache stays allocated). An FMU must
//! never print, so [`contain`] installs, once per copy of the runtime (each cdylib carries its own
//! std and therefore its own hook), a hook that, *while an FMI call is running on this thread*,
//! only records the panic's message and location; the caller then reports them through the master's
//! logger. Panics outside FMI calls — where the runtime is linked into a Rust process, as in the
//! in-process tests — go to the hook that was installed before, unchanged.

use std::any::Any;
use std::cell::{Cell, RefCell};
use std::panic::{self, AssertUnwindSafe, PanicHookInfo};
use std::sync::Once;

thread_local! {
    /// Depth of FMI calls running on this thread (0: the panic is not ours).
    static IN_CALL: Cell<u32> = const { Cell::new(0) };
    /// "message at file:line:column" of the last panic inside an FMI call on this thread.
    static LAST_PANIC: RefCell<Option<String>> = const { RefCell::new(None) };
}

static INSTALL: Once = Once::new();

fn install_hook() {
    INSTALL.call_once(|| {
        let previous = panic::take_hook();
        panic::set_hook(Box::new(move |info: &PanicHookInfo<'_>| {
            if IN_CALL.with(Cell::get) == 0 {
                previous(info);
                return;
            }
            let message = payload_text(info.payload());
            let text = match info.location() {
                Some(l) => format!("{message} at {}:{}:{}", l.file(), l.line(), l.column()),
                None => message,
            };
            // `try_borrow_mut`: a panic while the slot is borrowed must not panic again (that aborts).
            LAST_PANIC.with(|slot| {
                if let Ok(mut slot) = slot.try_borrow_mut() {
                    *slot = Some(text);
                }
            });
        }));
    });
}

/// The text of a panic payload.
pub fn payload_text(payload: &(dyn Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_owned()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "(non-string panic payload)".to_owned()
    }
}

/// Runs `f` as the body of an FMI call: `Ok` with its result, or `Err` with the panic's message and
/// location ("… at src/…:line:column") if it panicked. Nothing is printed either way.
pub fn contain<R>(f: impl FnOnce() -> R) -> Result<R, String> {
    install_hook();
    // One thread-local access per call (in a shared library each costs a `__tls_get_addr` call).
    let result = IN_CALL.with(|depth| {
        depth.set(depth.get() + 1);
        let result = panic::catch_unwind(AssertUnwindSafe(f));
        depth.set(depth.get() - 1);
        result
    });
    result.map_err(|payload| {
        LAST_PANIC
            .with(|slot| slot.try_borrow_mut().ok().and_then(|mut s| s.take()))
            .unwrap_or_else(|| payload_text(payload.as_ref()))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_contained_panic_reports_message_and_location() {
        let err = contain(|| -> u32 { panic!("boom {}", 7) }).unwrap_err();
        assert!(err.starts_with("boom 7 at "), "{err}");
        assert!(err.contains("src/fmi/panic.rs:"), "{err}");
        assert_eq!(contain(|| 3), Ok(3));
        // The depth counter is back to zero: later panics are not ours.
        assert_eq!(IN_CALL.with(Cell::get), 0);
    }
}
