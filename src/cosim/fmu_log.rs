//! The FMUs' own messages, captured per thread, so that a failed run can say what the FMU said.
//!
//! The `fmi` crate hands every message an FMU logs to the `log` crate (target: the instance name,
//! level Error for fmi2Error/fmi2Fatal, Trace for fmi2Discard). [`capture`] installs, once per
//! process, a logger that keeps the messages of the calling thread while its closure runs; messages
//! of other threads, outside [`capture`], and the importer's own records are dropped, as before. If the host application has
//! installed a logger of its own, nothing is captured and the error alone is reported.

use std::cell::RefCell;
use std::sync::Once;

/// At most this many messages are kept per capture (the first ones: they name the cause).
const MAX_MESSAGES: usize = 32;

thread_local! {
    static BUFFER: RefCell<Option<Vec<String>>> = const { RefCell::new(None) };
}

struct Capture;

impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }

    fn log(&self, record: &log::Record) {
        // fmi-sys's logger callback sets this module path; the fmi crate's own records are not the FMU's.
        if record.module_path() != Some("logger") {
            return;
        }
        BUFFER.with(|b| {
            if let Some(messages) = b.borrow_mut().as_mut() {
                if messages.len() < MAX_MESSAGES {
                    messages.push(format!("{}: {}", record.target(), record.args()));
                }
            }
        });
    }

    fn flush(&self) {}
}

static CAPTURE: Capture = Capture;
static INSTALL: Once = Once::new();

/// Runs `f` and returns its result with the messages the FMUs logged on this thread meanwhile
/// (each `"<instance>: <message>"`).
pub fn capture<T>(f: impl FnOnce() -> T) -> (T, Vec<String>) {
    INSTALL.call_once(|| {
        if log::set_logger(&CAPTURE).is_ok() {
            log::set_max_level(log::LevelFilter::Trace);
        }
    });
    let previous = BUFFER.with(|b| b.borrow_mut().replace(Vec::new()));
    let out = f();
    let messages = BUFFER
        .with(|b| std::mem::replace(&mut *b.borrow_mut(), previous))
        .unwrap_or_default();
    (out, messages)
}

/// `error`, followed by the FMU messages if there are any: `"<error> (FMU says: <m1>; <m2>)"`.
pub fn with_messages(error: impl std::fmt::Display, messages: &[String]) -> String {
    if messages.is_empty() {
        error.to_string()
    } else {
        format!("{error} (FMU says: {})", messages.join("; "))
    }
}
