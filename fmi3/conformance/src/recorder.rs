//! A `fmi3LogMessageCallback` that records what an FMU logs. FMI 3.0's callback is not
//! variadic (the message is plain text, no printf format), so it is a Rust function.

use std::ffi::{c_char, c_void, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::Mutex;

use fmi_sys::fmi3 as sys;

use fmi3::Status;

/// One call of the callback.
#[derive(Clone, Debug)]
pub struct LogEntry {
    pub status: Option<Status>,
    pub category: Option<String>,
    /// The message as the FMU passed it (a literal `#` doubled, FMI 3.0 section 2.2).
    pub raw: String,
    /// What a user reads: `##` read back as `#`. `None` when `raw` holds a `#` that is not
    /// doubled (a `#vr#` reference, which these FMUs never send).
    pub unescaped: Option<String>,
    /// The callback received the instanceEnvironment the suite gave.
    pub environment_ok: bool,
}

impl LogEntry {
    /// What a user reads (the raw text when it does not unescape).
    pub fn text(&self) -> &str {
        self.unescaped.as_deref().unwrap_or(&self.raw)
    }

    /// The message after the instance-name prefix the runtime writes (`[name] `), since the FMI
    /// 3.0 callback has no instance-name argument.
    pub fn body(&self) -> &str {
        let text = self.text();
        match text
            .strip_prefix('[')
            .and_then(|rest| rest.split_once("] "))
        {
            Some((_, body)) => body,
            None => text,
        }
    }

    /// The instance name of the prefix, if there is one.
    pub fn instance_name(&self) -> Option<&str> {
        let text = self.text();
        text.strip_prefix('[')
            .and_then(|rest| rest.split_once("] "))
            .map(|(name, _)| name)
    }

    /// An fmi3Error line whose message starts with `function:`.
    pub fn is_error_of(&self, function: &str) -> bool {
        self.status == Some(Status::Error)
            && self
                .body()
                .strip_prefix(function)
                .is_some_and(|rest| rest.starts_with(':'))
    }
}

/// `##` → `#`; `None` when a `#` is not doubled.
fn unescape(raw: &str) -> Option<String> {
    let mut text = String::with_capacity(raw.len());
    let mut chars = raw.chars();
    while let Some(c) = chars.next() {
        if c == '#' && chars.next() != Some('#') {
            return None;
        }
        text.push(c);
    }
    Some(text)
}

/// What the suite passes as instanceEnvironment: the record, behind a marker that proves the
/// pointer is the one given.
struct Records {
    marker: u64,
    entries: Mutex<Vec<LogEntry>>,
}

const MARKER: u64 = 0x4649_3343_4f4e_464f;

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

/// The suite's `fmi3LogMessageCallback`.
///
/// # Safety
/// `environment` is NULL or what [`LogRecorder::environment`] returned for a live recorder;
/// the strings are NULL or NUL-terminated.
unsafe extern "C" fn record(
    environment: sys::fmi3InstanceEnvironment,
    status: sys::fmi3Status,
    category: sys::fmi3String,
    message: sys::fmi3String,
) {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        if environment.is_null() {
            // The FMU did not pass instanceEnvironment back: nowhere to record it; the checks
            // then miss the line they expect.
            return;
        }
        // SAFETY: every environment the suite hands out is a `Records` of a live recorder,
        // which outlives the instances it logs for (the caller's contract).
        let records = unsafe { &*(environment as *const Records) };
        let environment_ok = records.marker == MARKER;
        // SAFETY: the FMU passes NULL or NUL-terminated strings.
        let (category, raw) = unsafe { (copy(category), copy(message)) };
        let raw = raw.unwrap_or_default();
        let entry = LogEntry {
            status: Status::from_c(status),
            category,
            unescaped: unescape(&raw),
            raw,
            environment_ok,
        };
        records
            .entries
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .push(entry);
    }));
}

/// Records every message of the instances it is given to ([`LogRecorder::callback`] and
/// [`LogRecorder::environment`]).
pub struct LogRecorder {
    records: Box<Records>,
}

impl Default for LogRecorder {
    fn default() -> Self {
        Self::new()
    }
}

/// The category names of FMI 3.0 these FMUs declare.
const CATEGORIES: [&str; 4] = ["logStatusError", "logStatusWarning", "logEvents", "logAll"];

impl LogRecorder {
    pub fn new() -> Self {
        LogRecorder {
            records: Box::new(Records {
                marker: MARKER,
                entries: Mutex::new(Vec::new()),
            }),
        }
    }

    /// The logMessage argument of fmi3InstantiateCoSimulation.
    pub fn callback(&self) -> sys::fmi3LogMessageCallback {
        Some(record)
    }

    /// The instanceEnvironment the FMU must pass back; valid as long as the recorder.
    pub fn environment(&self) -> sys::fmi3InstanceEnvironment {
        &*self.records as *const Records as *mut c_void
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Vec<LogEntry>> {
        self.records
            .entries
            .lock()
            .unwrap_or_else(|e| e.into_inner())
    }

    /// A copy of every entry so far.
    pub fn entries(&self) -> Vec<LogEntry> {
        self.lock().clone()
    }

    /// How many entries there are.
    pub fn len(&self) -> usize {
        self.lock().len()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Drops the entries after the first `len` (what a probe logged).
    pub fn truncate(&self, len: usize) {
        self.lock().truncate(len);
    }

    /// Every entry so far, clearing the record.
    pub fn take(&self) -> Vec<LogEntry> {
        std::mem::take(&mut *self.lock())
    }

    pub fn clear(&self) {
        self.take();
    }

    /// Some entry's text contains every one of `needles`.
    pub fn contains(&self, needles: &[&str]) -> bool {
        self.lock()
            .iter()
            .any(|entry| needles.iter().all(|needle| entry.text().contains(needle)))
    }

    /// Some fmi3Error entry starts with `function:` (after the instance name).
    pub fn has_error_of(&self, function: &str) -> bool {
        self.lock().iter().any(|entry| entry.is_error_of(function))
    }

    /// Every entry as text, for failure messages.
    pub fn dump(&self) -> String {
        self.lock()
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

    /// Problems with how messages arrived: a `#` that was not doubled, the environment not
    /// passed back, a NULL or undeclared category, a status outside the enum, a category that
    /// does not match the status (an fmi3Error or fmi3Fatal under another category than
    /// logStatusError).
    pub fn delivery_problems(&self) -> Vec<String> {
        let mut problems = Vec::new();
        for entry in self.lock().iter() {
            if entry.unescaped.is_none() {
                problems.push(format!("message with an undoubled '#': {:?}", entry.raw));
            }
            if !entry.environment_ok {
                problems.push(format!(
                    "instanceEnvironment not passed back: {:?}",
                    entry.raw
                ));
            }
            match entry.category.as_deref() {
                None => problems.push(format!("NULL category: {:?}", entry.raw)),
                Some(category) if !CATEGORIES.contains(&category) => {
                    problems.push(format!("undeclared category {category:?}: {:?}", entry.raw))
                }
                Some(category) => {
                    if matches!(entry.status, Some(Status::Error | Status::Fatal))
                        && category != "logStatusError"
                    {
                        problems.push(format!(
                            "an {} under {category}: {:?}",
                            entry.status.map_or("?", Status::name),
                            entry.raw
                        ));
                    }
                }
            }
            if entry.status.is_none() {
                problems.push(format!("a status outside fmi3Status: {:?}", entry.raw));
            }
        }
        problems
    }
}

#[cfg(test)]
mod tests {
    use super::unescape;

    #[test]
    fn unescaping_reads_doubled_hashes_and_refuses_single_ones() {
        assert_eq!(unescape("a ## b").as_deref(), Some("a # b"));
        assert_eq!(unescape("100% ####").as_deref(), Some("100% ##"));
        assert_eq!(unescape("#3#"), None);
        assert_eq!(unescape("end#"), None);
    }
}
