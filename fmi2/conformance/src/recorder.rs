//! A logger that records what an FMU logs, through the real variadic C calling convention.

use std::ffi::{c_char, c_uint, c_void, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::Mutex;

use fmi_sys::fmi2 as sys;

use fmi2::status::Status;

unsafe extern "C" {
    /// `logger.c`: an `fmi2CallbackLogger` that forwards to the environment's sink.
    fn conformance_logger_for_fmi2(
        environment: sys::fmi2ComponentEnvironment,
        instance_name: sys::fmi2String,
        status: sys::fmi2Status,
        category: sys::fmi2String,
        message: sys::fmi2String,
        ...
    );
}

/// One logger call.
#[derive(Clone, Debug)]
pub struct LogEntry {
    pub instance_name: Option<String>,
    pub status: Option<Status>,
    pub category: Option<String>,
    /// The message as the FMU passed it: the printf format.
    pub raw: String,
    /// As a printf-formatting importer shows it; `None` when `raw` holds a `%` that is not
    /// doubled (which no FMU may send without variadic arguments).
    pub formatted: Option<String>,
    /// The logger received the componentEnvironment the suite gave.
    pub environment_ok: bool,
}

impl LogEntry {
    /// What a user reads.
    pub fn text(&self) -> &str {
        self.formatted.as_deref().unwrap_or(&self.raw)
    }
}

type Sink = unsafe extern "C" fn(
    *mut c_void,
    *mut c_void,
    *const c_char,
    c_uint,
    *const c_char,
    *const c_char,
    *const c_char,
);

/// `struct fmi2_conformance_environment` of logger.c.
#[repr(C)]
struct Environment {
    sink: Sink,
    context: *mut c_void,
}

struct Records {
    entries: Mutex<Vec<LogEntry>>,
}

/// Copies a C string (`None` for NULL).
///
/// # Safety
/// A non-NULL `text` is NUL-terminated and valid for the call.
unsafe fn copy(text: *const c_char) -> Option<String> {
    if text.is_null() {
        None
    } else {
        // SAFETY: the caller's contract.
        Some(
            unsafe { CStr::from_ptr(text) }
                .to_string_lossy()
                .into_owned(),
        )
    }
}

/// Called by logger.c for every message.
///
/// # Safety
/// `context` is the `Records` of a live recorder; the strings are NULL or NUL-terminated.
unsafe extern "C" fn sink(
    context: *mut c_void,
    environment: *mut c_void,
    instance_name: *const c_char,
    status: c_uint,
    category: *const c_char,
    message: *const c_char,
    formatted: *const c_char,
) {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `context` is the recorder's `Records` (set in `LogRecorder::new`), alive as
        // long as the recorder, which outlives every instance it logs for.
        let records = unsafe { &*(context as *const Records) };
        // SAFETY: logger.c passes the strings it received from the FMU, or its own buffer.
        let entry = unsafe {
            LogEntry {
                instance_name: copy(instance_name),
                status: Status::from_c(status),
                category: copy(category),
                raw: copy(message).unwrap_or_default(),
                formatted: copy(formatted),
                environment_ok: false,
            }
        };
        let mut entries = records.entries.lock().unwrap_or_else(|e| e.into_inner());
        entries.push(LogEntry {
            environment_ok: environment_matches(environment, context),
            ..entry
        });
    }));
}

/// The environment the suite passes is the `Environment` whose context is `context`.
fn environment_matches(environment: *mut c_void, context: *mut c_void) -> bool {
    if environment.is_null() {
        return false;
    }
    // SAFETY: logger.c only calls the sink after reading `sink` through this same pointer, so
    // it points to an `Environment`.
    unsafe { (*(environment as *const Environment)).context == context }
}

/// Records every message of the instances it is given to (see [`LogRecorder::callbacks`]).
pub struct LogRecorder {
    environment: Box<Environment>,
    records: Box<Records>,
    callbacks: Box<sys::fmi2CallbackFunctions>,
}

// SAFETY: the raw pointers point into the recorder's own boxes, which are only read through
// them, and `Records` is a `Mutex`.
unsafe impl Send for LogRecorder {}
// SAFETY: as above.
unsafe impl Sync for LogRecorder {}

impl Default for LogRecorder {
    fn default() -> Self {
        Self::new()
    }
}

impl LogRecorder {
    /// A recorder whose callbacks offer no memory functions (the suite checks that an FMU
    /// declaring canNotUseMemoryManagementFunctions needs none).
    pub fn new() -> Self {
        Self::with_memory_functions(None, None)
    }

    /// A recorder whose callbacks also offer `allocate` and `free`, as a general-purpose master
    /// does for FMUs that use them.
    pub fn with_memory_functions(
        allocate: sys::fmi2CallbackAllocateMemory,
        free: sys::fmi2CallbackFreeMemory,
    ) -> Self {
        let records = Box::new(Records {
            entries: Mutex::new(Vec::new()),
        });
        let mut environment = Box::new(Environment {
            sink,
            context: &*records as *const Records as *mut c_void,
        });
        let callbacks = Box::new(sys::fmi2CallbackFunctions {
            logger: Some(conformance_logger_for_fmi2),
            allocateMemory: allocate,
            freeMemory: free,
            stepFinished: None,
            componentEnvironment: &mut *environment as *mut Environment as *mut c_void,
        });
        LogRecorder {
            environment,
            records,
            callbacks,
        }
    }

    /// The callbacks to pass to fmi2Instantiate: this logger, its environment, the memory
    /// functions given at construction (none from [`LogRecorder::new`]), no stepFinished. They
    /// stay valid as long as the recorder, and moving the recorder does not move them.
    pub fn callbacks(&self) -> *const sys::fmi2CallbackFunctions {
        &*self.callbacks
    }

    /// The componentEnvironment the FMU must pass back.
    pub fn environment(&self) -> *mut c_void {
        &*self.environment as *const Environment as *mut c_void
    }

    /// A copy of every entry so far.
    pub fn entries(&self) -> Vec<LogEntry> {
        self.records
            .entries
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .clone()
    }

    /// Every entry so far, clearing the record.
    pub fn take(&self) -> Vec<LogEntry> {
        std::mem::take(
            &mut *self
                .records
                .entries
                .lock()
                .unwrap_or_else(|e| e.into_inner()),
        )
    }

    pub fn clear(&self) {
        self.take();
    }

    /// Some entry's text contains every one of `needles`.
    pub fn contains(&self, needles: &[&str]) -> bool {
        self.entries()
            .iter()
            .any(|entry| needles.iter().all(|needle| entry.text().contains(needle)))
    }

    /// Every entry as text, for failure messages.
    pub fn dump(&self) -> String {
        self.entries()
            .iter()
            .map(|entry| {
                format!(
                    "[{} {}] {}",
                    entry.status.map_or("?", Status::name),
                    entry.category.as_deref().unwrap_or("NULL"),
                    entry.text()
                )
            })
            .collect::<Vec<_>>()
            .join("\n")
    }

    /// Problems with how messages arrived: a `%` that was not doubled, the environment not
    /// passed back, a NULL category.
    pub fn delivery_problems(&self) -> Vec<String> {
        let mut problems = Vec::new();
        for entry in self.entries() {
            if entry.formatted.is_none() {
                problems.push(format!("message with an undoubled '%': {:?}", entry.raw));
            }
            if !entry.environment_ok {
                problems.push(format!(
                    "componentEnvironment not passed back: {:?}",
                    entry.raw
                ));
            }
            if entry.category.is_none() {
                problems.push(format!("NULL category: {:?}", entry.raw));
            }
        }
        problems
    }
}
