//! The FMUs' own messages, captured per thread, so that a failed run can say what the FMU said.
//!
//! Every message an FMU logs goes to the `log` crate as one record: target the instance name, module
//! path [`FMU_MODULE`], level Error for Error/Fatal, Trace for Discard, Warn for Warning, Info for
//! OK. FMI 2.0 messages get there through the `fmi` crate's callbacks (fmi-sys's C logger formats
//! them), FMI 3.0 messages through [`fmu_message`] ([`super::fmi3`]'s callback). [`capture`]
//! installs, once per process, a logger that keeps the messages of the calling thread while its
//! closure runs; messages of other threads, outside [`capture`], and the importer's own records are
//! dropped, as before. If the host application has installed a logger of its own, nothing is
//! captured and the error alone is reported (its logger gets the records).

use std::cell::RefCell;
use std::sync::Once;

/// At most this many messages are kept per capture (the first ones: they name the cause).
const MAX_MESSAGES: usize = 32;

thread_local! {
    static BUFFER: RefCell<Option<Vec<String>>> = const { RefCell::new(None) };
}

/// The module path of the records of FMU messages: the one fmi-sys's FMI 2.0 logger gives them,
/// and [`fmu_message`] gives FMI 3.0's.
pub const FMU_MODULE: &str = "logger";

/// Logs an FMU's message: `instance` logged `message` with status code `status` (FMI 2.0's and 3.0's
/// numbering), as fmi-sys logs an FMI 2.0 FMU's.
pub fn fmu_message(instance: &str, status: u32, message: &str) {
    let level = match status {
        0 => log::Level::Info,
        1 => log::Level::Warn,
        2 => log::Level::Trace,
        _ => log::Level::Error,
    };
    log::logger().log(
        &log::Record::builder()
            .args(format_args!("{message}"))
            .level(level)
            .module_path(Some(FMU_MODULE))
            .target(instance)
            .build(),
    );
}

struct Capture;

impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }

    fn log(&self, record: &log::Record) {
        // The fmi crate's own records are not the FMU's.
        if record.module_path() != Some(FMU_MODULE) {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fmu_messages_are_captured_on_their_thread_only() {
        let ((), mine) = capture(|| {
            fmu_message("plant", 3, "theta is 89 deg");
            log::error!("the importer's own record");
            std::thread::spawn(|| fmu_message("other", 3, "not mine"))
                .join()
                .unwrap();
        });
        assert_eq!(mine, ["plant: theta is 89 deg"]);
        let (_, none) = capture(|| ());
        assert!(none.is_empty());
    }
}
