//! Logging through the master's `fmi3LogMessageCallback`, and only through it (never
//! stdout/stderr), by FMI 3.0's rules (section 2.2): every fmi3Error and fmi3Fatal is sent
//! whatever `loggingOn` and the categories say; every other message only when its category is
//! on. Without a callback (a NULL `logMessage`) nothing is sent. Messages are plain text, not a
//! printf format; `#` is FMI 3.0's escape character (`#vr#` names a variable), so a literal `#`
//! goes out as `##`.

use std::ffi::{c_char, CStr, CString};

use fmi_sys::fmi3 as sys;
pub use fmu_runtime::log::Category;
use fmu_runtime::log::Enabled;

use crate::status::Status;

/// The callback, without its `Option`.
pub type LogMessageFn = unsafe extern "C" fn(
    sys::fmi3InstanceEnvironment,
    sys::fmi3Status,
    sys::fmi3String,
    sys::fmi3String,
);

const C_NAMES: [&CStr; 4] = [
    c"logStatusError",
    c"logStatusWarning",
    c"logEvents",
    c"logAll",
];

fn c_name(category: Category) -> &'static CStr {
    C_NAMES[category as usize]
}

/// Doubles every `#` and replaces NUL bytes, which C strings cannot hold, by `\0`.
pub fn escape_message(message: &str) -> CString {
    let mut bytes = Vec::with_capacity(message.len() + 8);
    for &byte in message.as_bytes() {
        match byte {
            b'#' => bytes.extend_from_slice(b"##"),
            0 => bytes.extend_from_slice(b"\\0"),
            other => bytes.push(other),
        }
    }
    // The loop removed every NUL byte, so this cannot fail; the fallback is never used.
    CString::new(bytes).unwrap_or_default()
}

/// One instance's logger: the callback and environment as the master gave them, the copied
/// instance name (prefixed to each message, since the FMI 3.0 callback has no name argument),
/// and which categories are on.
pub struct Logger {
    callback: Option<LogMessageFn>,
    environment: sys::fmi3InstanceEnvironment,
    instance_name: String,
    enabled: Enabled,
}

impl Logger {
    pub fn new(
        callback: Option<LogMessageFn>,
        environment: sys::fmi3InstanceEnvironment,
        instance_name: &str,
        logging_on: bool,
    ) -> Self {
        Logger {
            callback,
            environment,
            instance_name: instance_name.to_owned(),
            enabled: Enabled::all(logging_on),
        }
    }

    pub fn enabled(&self, category: Category) -> bool {
        self.callback.is_some() && self.enabled.is_on(category)
    }

    /// fmi3SetDebugLogging: `chosen` is `None` for every category.
    pub fn set(&mut self, on: bool, chosen: Option<[bool; 4]>) {
        self.enabled.set(on, chosen);
    }

    /// A refusal or failure (`fmi3Error`, category logStatusError): always sent.
    pub fn error(&self, message: &str) {
        self.emit(Status::Error, Category::StatusError, message);
    }

    /// Sends one message whatever the categories say (nothing without a callback).
    pub fn emit(&self, status: Status, category: Category, message: &str) {
        let Some(callback) = self.callback else {
            return;
        };
        let text = escape_message(&format!("[{}] {message}", self.instance_name));
        // SAFETY: the callback is the master's logMessage (FMI 3.0: callable from any function
        // of the instance until fmi3FreeInstance); the category and message are NUL-terminated
        // strings that live across the call, and the environment is passed back as given.
        unsafe {
            callback(
                self.environment,
                status.to_c(),
                c_name(category).as_ptr(),
                text.as_ptr(),
            );
        }
    }
}

/// Logs through a callback that belongs to no instance (refusals of the instantiate
/// functions).
///
/// # Safety
/// `callback` is NULL or a logMessage callback; `instance_name` is NULL or NUL-terminated.
pub unsafe fn log_without_instance(
    callback: Option<LogMessageFn>,
    environment: sys::fmi3InstanceEnvironment,
    instance_name: *const c_char,
    message: &str,
) {
    let name = if instance_name.is_null() {
        String::new()
    } else {
        // SAFETY: a non-NULL instanceName is a NUL-terminated string (FMI 3.0), only read here.
        unsafe { CStr::from_ptr(instance_name) }
            .to_string_lossy()
            .into_owned()
    };
    Logger::new(callback, environment, &name, false).error(message);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn category_names_are_the_model_description_ones() {
        for category in Category::ALL {
            assert_eq!(c_name(category).to_str().ok(), Some(category.name()));
        }
    }

    #[test]
    fn escaping_doubles_hash_keeps_percent_and_removes_nul() {
        assert_eq!(
            escape_message("vr #3# at 100%").as_bytes(),
            b"vr ##3## at 100%"
        );
        assert_eq!(escape_message("a\0b").as_bytes(), b"a\\0b");
    }
}
