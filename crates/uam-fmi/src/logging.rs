//! Logging through the master's `fmi2CallbackLogger` (FMI 2.0.4 section 2.1.5).
//!
//! Each instance owns a [`Logger`]: the master's callback and environment, the instance name
//! and the set of enabled log categories (`<LogCategories>`, section 2.2.4). Categories are
//! switched with `fmi2SetDebugLogging`; at instantiation all are on if `loggingOn` is true.
//!
//! What is delivered: every message with status `fmi2Warning`, `fmi2Discard`, `fmi2Error` or
//! `fmi2Fatal` (a status other than `fmi2OK` must never go unexplained, whatever `loggingOn`
//! says), and any other message whose category is enabled (or when `logAll` is enabled). Without a logger callback nothing is logged. The message is always
//! passed through the format `"%s"`, so text from the model or the master is never
//! interpreted by `printf`.
//!
//! Messages are only formatted when they will be delivered, so a disabled category costs no
//! allocation.

use std::ffi::{CStr, CString};
use std::fmt;

use crate::types::{fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Status};

/// The categories every harness FMU declares, in this order, before the model's
/// [`crate::Fmi2Model::extra_log_categories`]. Names are those of section 2.2.4 where it
/// defines one.
pub const STANDARD_CATEGORIES: [(&str, &str); 7] = [
    (
        "logEvents",
        "Events: initialization, termination, reset, discarded steps",
    ),
    ("logStatusWarning", "Messages with status fmi2Warning"),
    ("logStatusDiscard", "Messages with status fmi2Discard"),
    ("logStatusError", "Messages with status fmi2Error"),
    ("logStatusFatal", "Messages with status fmi2Fatal"),
    ("logCalls", "A trace of every FMI function call"),
    ("logAll", "Every message"),
];

/// Index of `logEvents` in the category list.
pub const LOG_EVENTS: usize = 0;
const LOG_STATUS_WARNING: usize = 1;
const LOG_STATUS_DISCARD: usize = 2;
const LOG_STATUS_ERROR: usize = 3;
const LOG_STATUS_FATAL: usize = 4;
/// Index of `logCalls` in the category list.
pub const LOG_CALLS: usize = 5;
const LOG_ALL: usize = 6;

/// The enabled set is a `u64` bit mask.
pub const MAX_CATEGORIES: usize = 64;

/// An instance's logger. Models receive `&Logger` in
/// [`crate::Fmi2Model::exit_initialization_mode`] and [`crate::Fmi2Model::do_step`].
pub struct Logger {
    callback: Option<fmi2CallbackLogger>,
    environment: fmi2ComponentEnvironment,
    instance_name: CString,
    /// Standard categories followed by the model's, NUL-terminated for the callback.
    categories: Vec<CString>,
    enabled: u64,
}

impl Logger {
    /// A logger without a callback: logs nothing (for calling model methods outside an FMU,
    /// e.g. in a model's unit tests).
    pub fn silent() -> Logger {
        Logger::new(None, std::ptr::null_mut(), CString::default(), &[], false)
    }

    /// A logger for one instance. `extra` are the model's own categories (names with NUL are
    /// replaced; [`crate::validate_table`] rejects them).
    pub(crate) fn new(
        callback: Option<fmi2CallbackLogger>,
        environment: fmi2ComponentEnvironment,
        instance_name: CString,
        extra: &[(&str, &str)],
        logging_on: bool,
    ) -> Logger {
        let categories = STANDARD_CATEGORIES
            .iter()
            .chain(extra)
            .take(MAX_CATEGORIES)
            .map(|(name, _)| c_string_lossy(name))
            .collect();
        let mut logger = Logger {
            callback,
            environment,
            instance_name,
            categories,
            enabled: 0,
        };
        logger.set_all(logging_on);
        logger
    }

    /// The instance name given to `fmi2Instantiate`.
    pub fn instance_name(&self) -> &CStr {
        &self.instance_name
    }

    fn index_of(&self, category: &str) -> Option<usize> {
        self.categories.iter().position(|c| c.to_bytes() == category.as_bytes())
    }

    /// Enables or disables every category (`fmi2SetDebugLogging` with `nCategories = 0`).
    pub(crate) fn set_all(&mut self, on: bool) {
        let n = self.categories.len();
        self.enabled = if !on {
            0
        } else if n >= 64 {
            u64::MAX
        } else {
            (1u64 << n) - 1
        };
    }

    /// Enables or disables one category by name; `false` if there is no such category.
    pub(crate) fn set_category(&mut self, category: &str, on: bool) -> bool {
        match self.index_of(category) {
            Some(i) if on => {
                self.enabled |= 1 << i;
                true
            }
            Some(i) => {
                self.enabled &= !(1 << i);
                true
            }
            None => false,
        }
    }

    /// Whether a category name is declared.
    pub(crate) fn has_category(&self, category: &str) -> bool {
        self.index_of(category).is_some()
    }

    #[inline]
    fn index_enabled(&self, index: usize) -> bool {
        self.callback.is_some() && (self.enabled & ((1 << index) | (1 << LOG_ALL))) != 0
    }

    /// Whether a message of `status` in `category` would be delivered; use it to skip
    /// expensive formatting.
    pub fn enabled(&self, status: fmi2Status, category: &str) -> bool {
        if self.callback.is_none() {
            return false;
        }
        if status >= fmi2Status::Error {
            return true;
        }
        match self.index_of(category) {
            Some(i) => self.index_enabled(i),
            None => self.index_enabled(LOG_ALL),
        }
    }

    /// Logs a message with a model-defined (or standard) category.
    pub fn log(&self, status: fmi2Status, category: &str, message: fmt::Arguments<'_>) {
        if self.enabled(status, category) {
            let category = self.index_of(category).map_or(LOG_ALL, |i| i);
            self.emit(status, category, message);
        }
    }

    /// Logs a warning (category `logStatusWarning`).
    pub fn warning(&self, message: fmt::Arguments<'_>) {
        self.status(fmi2Status::Warning, message);
    }

    /// Logs an event such as a mode change (category `logEvents`).
    pub fn event(&self, message: fmt::Arguments<'_>) {
        if self.index_enabled(LOG_EVENTS) {
            self.emit(fmi2Status::OK, LOG_EVENTS, message);
        }
    }

    /// Logs a message under the `logStatus*` category that matches `status`.
    pub(crate) fn status(&self, status: fmi2Status, message: fmt::Arguments<'_>) {
        let category = match status {
            fmi2Status::OK | fmi2Status::Pending => LOG_EVENTS,
            fmi2Status::Warning => LOG_STATUS_WARNING,
            fmi2Status::Discard => LOG_STATUS_DISCARD,
            fmi2Status::Error => LOG_STATUS_ERROR,
            fmi2Status::Fatal => LOG_STATUS_FATAL,
        };
        if status >= fmi2Status::Warning || self.index_enabled(category) {
            self.emit(status, category, message);
        }
    }

    /// Logs an error (category `logStatusError`); always delivered when there is a logger.
    pub fn error(&self, message: fmt::Arguments<'_>) {
        self.status(fmi2Status::Error, message);
    }

    /// Traces a function call (category `logCalls`); the closure formats only if enabled.
    #[inline]
    pub(crate) fn trace(&self, message: impl FnOnce() -> String) {
        if self.index_enabled(LOG_CALLS) {
            self.emit(fmi2Status::OK, LOG_CALLS, format_args!("{}", message()));
        }
    }

    fn emit(&self, status: fmi2Status, category: usize, message: fmt::Arguments<'_>) {
        let Some(callback) = self.callback else { return };
        let text = c_string_lossy(&message.to_string());
        let category = self.categories.get(category).map_or(c"logAll", |c| c.as_c_str());
        // SAFETY: the master promised a valid logger for the lifetime of the instance; every
        // pointer passed is a NUL-terminated string that outlives the call, and the format
        // "%s" consumes exactly the one string argument.
        unsafe {
            callback(
                self.environment,
                self.instance_name.as_ptr(),
                status,
                category.as_ptr(),
                c"%s".as_ptr(),
                text.as_ptr(),
            );
        }
    }
}

/// `s` as a C string, with interior NULs shown as `\0`.
pub(crate) fn c_string_lossy(s: &str) -> CString {
    CString::new(s).unwrap_or_else(|_| {
        let escaped = s.replace('\0', "\\0");
        CString::new(escaped).unwrap_or_default()
    })
}
