//! Logging through the master's `fmi2CallbackLogger`, with the FMU's log categories.
//!
//! Policy (documented in the XML category descriptions too):
//! - `logStatusError` and `logStatusFatal` messages are **always** delivered: they explain an
//!   `fmi2Error`/`fmi2Fatal` return, and a bare error code helps nobody. (The Reference FMUs log
//!   errors regardless of `loggingOn` as well.)
//! - `logStatusWarning` and `logStatusDiscard` are on after `fmi2Instantiate` whatever `loggingOn`
//!   says; a master may switch them off explicitly with `fmi2SetDebugLogging`.
//! - `logCalls` (a trace of every FMI call with its arguments) is on only when `loggingOn` is true.
//!
//! The message is handed to the logger as its *format* string with no further arguments (masters such
//! as fmpy pass it to `vsnprintf`), so every `%` in it is escaped as `%%`. A message may also reference
//! variables as `#<type><vr>#` (FMI 2.0 section 2.1.5, e.g. `#r100#`; FMI 3.0's `logMessage` the same
//! with `#<vr>#`), which a master may replace by the variable's name, so a literal `#` is written `##`;
//! none of our messages references a variable that way (they name variables in full), so every `#` is
//! escaped. The instance name and the category are plain strings, passed as they are. Interior NUL bytes
//! are replaced in all three.

use std::ffi::{CStr, CString};

use fmi_sys::fmi2::{
    fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Status, fmi2Status_fmi2Discard, fmi2Status_fmi2Error,
    fmi2Status_fmi2Fatal, fmi2Status_fmi2OK, fmi2Status_fmi2Pending, fmi2Status_fmi2Warning,
};

/// One log category declared in `<LogCategories>`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Category {
    /// Messages accompanying `fmi2Warning`.
    Warning,
    /// Messages accompanying `fmi2Discard`.
    Discard,
    /// Messages accompanying `fmi2Error` (always on).
    Error,
    /// Messages accompanying `fmi2Fatal` (always on).
    Fatal,
    /// Trace of every FMI call and its arguments (debug).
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

    /// The category name used in the XML and by `fmi2SetDebugLogging`.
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
    const fn c_name(self) -> &'static CStr {
        match self {
            Category::Warning => c"logStatusWarning",
            Category::Discard => c"logStatusDiscard",
            Category::Error => c"logStatusError",
            Category::Fatal => c"logStatusFatal",
            Category::Calls => c"logCalls",
        }
    }

    /// The category description used in the XML.
    pub const fn description(self) -> &'static str {
        match self {
            Category::Warning => "Log messages with status fmi2Warning",
            Category::Discard => "Log messages with status fmi2Discard",
            Category::Error => "Log messages with status fmi2Error (always on)",
            Category::Fatal => "Log messages with status fmi2Fatal (always on)",
            Category::Calls => "Trace every FMI function call with its arguments",
        }
    }

    /// The category of a message logged with `status`.
    pub const fn of_status(status: fmi2Status) -> Category {
        if status == fmi2Status_fmi2Warning {
            Category::Warning
        } else if status == fmi2Status_fmi2Discard {
            Category::Discard
        } else if status == fmi2Status_fmi2Error {
            Category::Error
        } else if status == fmi2Status_fmi2Fatal {
            Category::Fatal
        } else {
            Category::Calls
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

/// Name of the pseudo-category that stands for all categories in `fmi2SetDebugLogging`.
pub const LOG_ALL: &str = "logAll";
/// Description of [`LOG_ALL`] in the XML.
pub const LOG_ALL_DESCRIPTION: &str = "All of the above";

/// Every category `fmi2SetDebugLogging` accepts, as (name, description), in XML order.
pub fn declared_categories() -> Vec<(&'static str, &'static str)> {
    let mut v: Vec<_> = Category::ALL.iter().map(|c| (c.name(), c.description())).collect();
    v.push((LOG_ALL, LOG_ALL_DESCRIPTION));
    v
}

/// Parses a category name from `fmi2SetDebugLogging`; `logAll` yields every category.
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

/// Makes `message` safe to pass as a printf format string with no arguments (`%` → `%%`) and keeps
/// its `#` literal (`#` → `##`, FMI 2.0 section 2.1.5: `#…#` references a variable).
pub fn escape_message(message: &str) -> CString {
    c_text(&message.replace('%', "%%").replace('#', "##"))
}

/// The master's logger callback plus this instance's identity and category switches.
#[derive(Clone)]
pub struct Logger {
    callback: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
    instance_name: CString,
    enabled: [bool; Category::ALL.len()],
}

impl Logger {
    /// A logger for `instance_name`; `logging_on` switches the debug category `logCalls` on.
    pub fn new(
        callback: fmi2CallbackLogger,
        environment: fmi2ComponentEnvironment,
        instance_name: &str,
        logging_on: bool,
    ) -> Logger {
        let mut enabled = [true; Category::ALL.len()];
        enabled[Category::Calls.index()] = logging_on;
        Logger {
            callback,
            environment,
            instance_name: c_text(instance_name),
            enabled,
        }
    }

    /// Whether a message of `category` would be delivered now.
    pub fn is_enabled(&self, category: Category) -> bool {
        !category.can_be_disabled() || self.enabled[category.index()]
    }

    /// Switches `category` on or off (no effect on the always-on error categories).
    pub fn set_enabled(&mut self, category: Category, on: bool) {
        self.enabled[category.index()] = on;
    }

    /// Delivers `message` with `status` (its category derived from the status) if enabled.
    pub fn log(&self, status: fmi2Status, message: &str) {
        self.deliver(Category::of_status(status), status, message);
    }

    /// Delivers `message` with `status` under `category` if enabled.
    fn deliver(&self, category: Category, status: fmi2Status, message: &str) {
        if !self.is_enabled(category) {
            return;
        }
        let Some(callback) = self.callback else {
            return;
        };
        let message = escape_message(message);
        // SAFETY: the callback was provided by the master for exactly this use; every string is a
        // valid NUL-terminated C string that outlives the call, and the message contains no
        // unescaped conversion specification, so no variadic argument is ever read.
        unsafe {
            callback(
                self.environment,
                self.instance_name.as_ptr(),
                status,
                category.c_name().as_ptr(),
                message.as_ptr(),
            );
        }
    }

    /// Logs an error message (always delivered).
    pub fn error(&self, message: &str) {
        self.log(fmi2Status_fmi2Error, message);
    }

    /// Logs a fatal message (always delivered).
    pub fn fatal(&self, message: &str) {
        self.log(fmi2Status_fmi2Fatal, message);
    }

    /// Logs a warning (category `logStatusWarning`).
    pub fn warning(&self, message: &str) {
        self.log(fmi2Status_fmi2Warning, message);
    }

    /// Logs a discard message (category `logStatusDiscard`).
    pub fn discard(&self, message: &str) {
        self.log(fmi2Status_fmi2Discard, message);
    }

    /// Logs a call trace (category `logCalls`); the message is only built when the category is on.
    pub fn call(&self, message: impl FnOnce() -> String) {
        if self.is_enabled(Category::Calls) {
            self.log(fmi2Status_fmi2OK, &message());
        }
    }

    /// Logs a finished call's trace with the status it returned (category `logCalls`, delivered with
    /// that status): `fmi2DoStep(…) -> fmi2Discard`, after whatever the call itself logged.
    pub fn call_outcome(&self, status: fmi2Status, trace: &str) {
        self.deliver(Category::Calls, status, &format!("{trace} -> {}", status_name(status)));
    }
}

/// The name of an FMI 2.0 status, as the standard spells it.
pub fn status_name(status: fmi2Status) -> &'static str {
    [
        (fmi2Status_fmi2OK, "fmi2OK"),
        (fmi2Status_fmi2Warning, "fmi2Warning"),
        (fmi2Status_fmi2Discard, "fmi2Discard"),
        (fmi2Status_fmi2Error, "fmi2Error"),
        (fmi2Status_fmi2Fatal, "fmi2Fatal"),
        (fmi2Status_fmi2Pending, "fmi2Pending"),
    ]
    .into_iter()
    .find(|(s, _)| *s == status)
    .map_or("an unknown status", |(_, name)| name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percent_and_hash_are_escaped_and_nul_replaced() {
        assert_eq!(escape_message("100% %s\0x").to_str().ok(), Some("100%% %%s\\0x"));
        // `#r100#` would be a variable reference, `##` a literal `#`.
        assert_eq!(
            escape_message("csv_file /tmp/#r100#.csv: ## %#").to_str().ok(),
            Some("csv_file /tmp/##r100##.csv: #### %%##")
        );
        // The instance name is not a format string: passed as it is.
        let l = Logger::new(None, std::ptr::null_mut(), "%s%s%n", false);
        assert_eq!(l.instance_name.to_str().ok(), Some("%s%s%n"));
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
    fn errors_cannot_be_disabled_but_calls_follow_logging_on() {
        let mut l = Logger::new(None, std::ptr::null_mut(), "x", false);
        assert!(!l.is_enabled(Category::Calls));
        assert!(l.is_enabled(Category::Warning));
        l.set_enabled(Category::Error, false);
        assert!(l.is_enabled(Category::Error));
        l.set_enabled(Category::Warning, false);
        assert!(!l.is_enabled(Category::Warning));
    }
}
