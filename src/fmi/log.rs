//! Logging through the master's callback, with the FMU's log categories, and the policy of which
//! category is delivered when — the part that is the same in every version; a face wraps its
//! callback into a [`Sink`], and its [`Rules`] say what differs:
//!
//! - `logStatusError` and `logStatusFatal` messages are **always** delivered (when there is a
//!   callback): they explain an Error/Fatal return, and a bare error code helps nobody. Both
//!   standards allow it (FMI 3.0 2.3.1: "error logging is always enabled").
//! - `logStatusWarning` and `logStatusDiscard` follow `loggingOn` at instantiation, except where the
//!   face's [`Rules::warnings_without_logging_on`] turns them on regardless (FMI 2.0 here; FMI 3.0
//!   forbids any other message while `loggingOn` is false). A master switches any of them on or off
//!   with SetDebugLogging.
//! - `logCalls` (a trace of every call with its arguments) is on only when `loggingOn` is true.
//!
//! A message may reference variables as `#<type><vr>#` (FMI 2.0 section 2.1.5, e.g. `#r100#`; FMI
//! 3.0 the same with `#<vr>#`), which a master may replace by the variable's name, so a literal `#`
//! is written `##`; none of our messages references a variable that way (they name variables in
//! full), so every `#` is escaped. FMI 2.0's logger takes the message as a printf *format* string
//! with no further arguments (masters such as fmpy pass it to `vsnprintf`), so there every `%` is
//! escaped as `%%` too ([`Rules::printf_logger`]). Interior NUL bytes are replaced.

use std::ffi::{CStr, CString};
use std::rc::Rc;

use super::face::{Rules, Status};

/// One log category declared in `<LogCategories>`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Category {
    /// Messages accompanying a Warning status.
    Warning,
    /// Messages accompanying a Discard status.
    Discard,
    /// Messages accompanying an Error status (always on).
    Error,
    /// Messages accompanying a Fatal status (always on).
    Fatal,
    /// Trace of every call and its arguments (debug).
    Calls,
}

impl Category {
    /// Every category, in the order of `<LogCategories>` (before `logAll`).
    pub const ALL: [Category; 5] = [
        Category::Warning,
        Category::Discard,
        Category::Error,
        Category::Fatal,
        Category::Calls,
    ];

    /// The category name used in the XML and by SetDebugLogging.
    pub const fn name(self) -> &'static str {
        match self {
            Category::Warning => "logStatusWarning",
            Category::Discard => "logStatusDiscard",
            Category::Error => "logStatusError",
            Category::Fatal => "logStatusFatal",
            Category::Calls => "logCalls",
        }
    }

    /// [`Category::name`] as the C string handed to the master's logger.
    pub const fn c_name(self) -> &'static CStr {
        match self {
            Category::Warning => c"logStatusWarning",
            Category::Discard => c"logStatusDiscard",
            Category::Error => c"logStatusError",
            Category::Fatal => c"logStatusFatal",
            Category::Calls => c"logCalls",
        }
    }

    /// The category description in `rules`' XML.
    pub fn description(self, rules: &Rules) -> String {
        let status = |s| format!("Log messages with status {}", rules.status_name(s));
        match self {
            Category::Warning => status(Status::Warning),
            Category::Discard => status(Status::Discard),
            Category::Error => status(Status::Error) + " (always on)",
            Category::Fatal => status(Status::Fatal) + " (always on)",
            Category::Calls => "Trace every FMI function call with its arguments".to_owned(),
        }
    }

    /// The category of a message logged with `status`.
    pub const fn of_status(status: Status) -> Category {
        match status {
            Status::Warning => Category::Warning,
            Status::Discard => Category::Discard,
            Status::Error => Category::Error,
            Status::Fatal => Category::Fatal,
            Status::Ok => Category::Calls,
        }
    }

    /// Whether this category can be switched off.
    pub const fn can_be_disabled(self) -> bool {
        !matches!(self, Category::Error | Category::Fatal)
    }

    const fn index(self) -> usize {
        self as usize
    }
}

/// Name of the pseudo-category that stands for all categories in SetDebugLogging.
pub const LOG_ALL: &str = "logAll";
/// Description of [`LOG_ALL`] in the XML.
pub const LOG_ALL_DESCRIPTION: &str = "All of the above";

/// Every category SetDebugLogging accepts, as (name, description), in XML order.
pub fn declared_categories(rules: &Rules) -> Vec<(&'static str, String)> {
    let mut v: Vec<_> = Category::ALL.iter().map(|c| (c.name(), c.description(rules))).collect();
    v.push((LOG_ALL, LOG_ALL_DESCRIPTION.to_owned()));
    v
}

/// Parses a category name from SetDebugLogging; `logAll` yields every category.
pub fn parse_category(name: &str) -> Option<Vec<Category>> {
    if name == LOG_ALL {
        return Some(Category::ALL.to_vec());
    }
    Category::ALL.iter().find(|c| c.name() == name).map(|c| vec![*c])
}

/// `text` as a C string, with interior NUL bytes shown as `\0`.
pub fn c_text(text: &str) -> CString {
    // Cannot fail: every NUL byte is replaced.
    CString::new(text.replace('\0', "\\0")).unwrap_or_default()
}

/// `message` with every `#` doubled (a literal `#`, not a variable reference) and, for a printf
/// logger, every `%` doubled (no conversion specification is left for `vsnprintf` to read).
pub fn escape_message(message: &str, printf: bool) -> CString {
    let hashes = message.replace('#', "##");
    c_text(&if printf { hashes.replace('%', "%%") } else { hashes })
}

/// A face's delivery of one message to its master's callback: (status, category, message).
pub type Sink = Rc<dyn Fn(Status, &CStr, &CStr)>;

/// The master's logger and this instance's category switches.
#[derive(Clone)]
pub struct Logger {
    /// `None`: the master gave no callback (FMI 3.0 allows it), so nothing is ever delivered.
    sink: Option<Sink>,
    printf: bool,
    enabled: [bool; Category::ALL.len()],
}

impl Logger {
    /// A logger delivering through `sink`, with the categories `rules` switch on for `logging_on`.
    pub fn new(sink: Option<Sink>, rules: &Rules, logging_on: bool) -> Logger {
        let mut enabled = [true; Category::ALL.len()];
        let warnings = logging_on || rules.warnings_without_logging_on;
        enabled[Category::Warning.index()] = warnings;
        enabled[Category::Discard.index()] = warnings;
        enabled[Category::Calls.index()] = logging_on;
        Logger {
            sink,
            printf: rules.printf_logger,
            enabled,
        }
    }

    /// Whether a message of `category` would be delivered now.
    pub fn is_enabled(&self, category: Category) -> bool {
        self.sink.is_some() && (!category.can_be_disabled() || self.enabled[category.index()])
    }

    /// Switches `category` on or off (no effect on the always-on error categories).
    pub fn set_enabled(&mut self, category: Category, on: bool) {
        self.enabled[category.index()] = on;
    }

    /// Delivers `message` with `status` (its category derived from the status) if enabled.
    pub fn log(&self, status: Status, message: &str) {
        self.deliver(Category::of_status(status), status, message);
    }

    /// Delivers `message` with `status` under `category` if enabled.
    fn deliver(&self, category: Category, status: Status, message: &str) {
        if !self.is_enabled(category) {
            return;
        }
        if let Some(sink) = &self.sink {
            sink(status, category.c_name(), &escape_message(message, self.printf));
        }
    }

    /// Logs an error message (always delivered).
    pub fn error(&self, message: &str) {
        self.log(Status::Error, message);
    }

    /// Logs a fatal message (always delivered).
    pub fn fatal(&self, message: &str) {
        self.log(Status::Fatal, message);
    }

    /// Logs a warning (category `logStatusWarning`).
    pub fn warning(&self, message: &str) {
        self.log(Status::Warning, message);
    }

    /// Logs a discard message (category `logStatusDiscard`).
    pub fn discard(&self, message: &str) {
        self.log(Status::Discard, message);
    }

    /// Logs a call trace (category `logCalls`); the message is only built when the category is on.
    pub fn call(&self, message: impl FnOnce() -> String) {
        if self.is_enabled(Category::Calls) {
            self.log(Status::Ok, &message());
        }
    }

    /// Logs a finished call's trace with the status it returned (category `logCalls`, delivered with
    /// that status): `fmi2DoStep(…) -> fmi2Discard`, after whatever the call itself logged.
    pub fn call_outcome(&self, rules: &Rules, status: Status, trace: &str) {
        self.deliver(
            Category::Calls,
            status,
            &format!("{trace} -> {}", rules.status_name(status)),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi::face::Face;

    #[test]
    fn percent_is_escaped_for_printf_loggers_only_hash_always_and_nul_replaced() {
        assert_eq!(escape_message("100% %s\0x", true).to_str().ok(), Some("100%% %%s\\0x"));
        assert_eq!(escape_message("100% %s", false).to_str().ok(), Some("100% %s"));
        // `#r100#` would be a variable reference, `##` a literal `#`.
        assert_eq!(
            escape_message("csv_file /tmp/#r100#.csv: ## %#", true).to_str().ok(),
            Some("csv_file /tmp/##r100##.csv: #### %%##")
        );
    }

    #[test]
    fn log_all_expands_to_every_category() {
        assert_eq!(parse_category("logAll").map(|v| v.len()), Some(5));
        assert_eq!(parse_category("logCalls"), Some(vec![Category::Calls]));
        assert_eq!(parse_category("logNonsense"), None);
        for c in Category::ALL {
            assert_eq!(c.c_name().to_str().ok(), Some(c.name()));
        }
    }

    #[test]
    fn errors_cannot_be_disabled_and_warnings_follow_the_faces_policy() {
        let sink: Sink = Rc::new(|_, _, _| {});
        let mut l = Logger::new(Some(sink.clone()), crate::fmi2::Fmi2::RULES, false);
        assert!(!l.is_enabled(Category::Calls));
        assert!(l.is_enabled(Category::Warning), "FMI 2.0: warnings without loggingOn");
        l.set_enabled(Category::Error, false);
        assert!(l.is_enabled(Category::Error));
        l.set_enabled(Category::Warning, false);
        assert!(!l.is_enabled(Category::Warning));
        let quiet = Logger::new(Some(sink), crate::fmi3::Fmi3::RULES, false);
        assert!(
            !quiet.is_enabled(Category::Warning),
            "FMI 3.0: only errors without loggingOn"
        );
        assert!(quiet.is_enabled(Category::Error));
        assert!(!Logger::new(None, crate::fmi3::Fmi3::RULES, true).is_enabled(Category::Error));
    }
}
