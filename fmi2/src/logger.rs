//! Logging through the FMI logger callback, and only through it (never stdout/stderr).
//!
//! Categories are the shared ones of `fmu_runtime::log`. A message is sent when its
//! category is enabled, except that every refusal and failure (`fmi2Error`, `fmi2Fatal`) is
//! sent whatever the categories say. Messages are formatted in Rust only when they will be sent,
//! so a disabled category costs no allocation.
//!
//! The callback is C-variadic (`printf`-like). The finished message goes in as the *format*
//! argument with every `%` doubled and no variadic argument: an importer that formats prints
//! the message as it was, and one that reads no variadic arguments (a Python `ctypes` logger,
//! for one) shows it as it is (with doubled `%`) instead of a bare `%s`.

use std::ffi::{c_char, CStr, CString};
use std::fmt;

use fmi_sys::fmi2 as sys;
pub use fmu_runtime::log::Category;
use fmu_runtime::log::Enabled;

use crate::status::Status;

/// The logger callback, without its `Option`.
pub type LoggerFn = unsafe extern "C" fn(
    sys::fmi2ComponentEnvironment,
    sys::fmi2String,
    sys::fmi2Status,
    sys::fmi2String,
    sys::fmi2String,
    ...
);

const C_NAMES: [&CStr; 4] = [
    c"logStatusError",
    c"logStatusWarning",
    c"logEvents",
    c"logAll",
];

/// The category's name as a C string.
fn c_name(category: Category) -> &'static CStr {
    C_NAMES[category as usize]
}

/// Doubles every `%` (the message becomes a printf format that prints itself) and replaces NUL
/// bytes, which C strings cannot hold, by `\0`.
pub fn escape_message(message: &str) -> CString {
    let mut bytes = Vec::with_capacity(message.len() + 8);
    for &byte in message.as_bytes() {
        match byte {
            b'%' => bytes.extend_from_slice(b"%%"),
            0 => bytes.extend_from_slice(b"\\0"),
            other => bytes.push(other),
        }
    }
    // The loop removed every NUL byte, so this cannot fail; the fallback is never used.
    CString::new(bytes).unwrap_or_default()
}

/// One instance's logger: the callback and environment as the master gave them, the copied
/// instance name, and which categories are on.
pub struct Logger {
    callback: LoggerFn,
    environment: sys::fmi2ComponentEnvironment,
    instance_name: CString,
    enabled: Enabled,
}

impl Logger {
    /// `instance_name` is copied; `logging_on` switches every category (fmi2Instantiate).
    pub fn new(
        callback: LoggerFn,
        environment: sys::fmi2ComponentEnvironment,
        instance_name: &CStr,
        logging_on: bool,
    ) -> Self {
        Logger {
            callback,
            environment,
            instance_name: instance_name.to_owned(),
            enabled: Enabled::all(logging_on),
        }
    }

    /// The instance name as copied at fmi2Instantiate.
    pub fn instance_name(&self) -> &CStr {
        &self.instance_name
    }

    pub fn enabled(&self, category: Category) -> bool {
        self.enabled.is_on(category)
    }

    /// fmi2SetDebugLogging: `chosen` is `None` for every category.
    pub fn set(&mut self, on: bool, chosen: Option<[bool; 4]>) {
        self.enabled.set(on, chosen);
    }

    /// Sends `message` if its category is on, or unconditionally for fmi2Error and fmi2Fatal.
    pub fn log(&self, status: Status, category: Category, message: fmt::Arguments<'_>) {
        if status >= Status::Error || self.enabled(category) {
            self.emit(status, category, &message.to_string());
        }
    }

    /// A refusal or failure (`fmi2Error`, category logStatusError): always sent.
    pub fn error(&self, message: &str) {
        self.emit(Status::Error, Category::StatusError, message);
    }

    /// Sends one message whatever the categories say.
    pub fn emit(&self, status: Status, category: Category, message: &str) {
        let message = escape_message(message);
        // SAFETY: the callback is the master's logger (FMI 2.0: callable from any FMI function
        // until fmi2FreeInstance); every pointer argument is a NUL-terminated string that lives
        // across the call, the environment is passed back exactly as given, and no variadic
        // argument is passed: `message` contains no conversion (each `%` is doubled).
        unsafe {
            (self.callback)(
                self.environment,
                self.instance_name.as_ptr(),
                status.to_c(),
                c_name(category).as_ptr(),
                message.as_ptr(),
            );
        }
    }
}

/// Logs through a logger that belongs to no instance yet (refusals of fmi2Instantiate).
///
/// # Safety
/// `callback` is a logger callback; `instance_name` is NULL or a NUL-terminated string.
pub unsafe fn log_without_instance(
    callback: LoggerFn,
    environment: sys::fmi2ComponentEnvironment,
    instance_name: *const c_char,
    message: &str,
) {
    let name: &CStr = if instance_name.is_null() {
        // A NULL name goes out as "" rather than NULL: many loggers print it unchecked.
        c""
    } else {
        // SAFETY: a non-NULL instanceName is a NUL-terminated string (FMI 2.0 fmi2Instantiate),
        // only read during this call.
        unsafe { CStr::from_ptr(instance_name) }
    };
    Logger::new(callback, environment, name, false).error(message);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn category_names_are_the_model_description_ones() {
        for category in Category::ALL {
            assert_eq!(c_name(category).to_str().ok(), Some(category.name()));
            assert_eq!(
                Category::from_name(category.name().as_bytes()),
                Some(category)
            );
        }
        assert_eq!(Category::from_name(b"logNothing"), None);
    }

    #[test]
    fn escaping_doubles_percent_and_removes_nul() {
        assert_eq!(escape_message("100% of %s").as_bytes(), b"100%% of %%s");
        assert_eq!(escape_message("a\0b").as_bytes(), b"a\\0b");
        assert_eq!(escape_message("").as_bytes(), b"");
    }
}
