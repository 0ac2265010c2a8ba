//! Logging: the debug categories, and messages that reach the logger well formed.

use std::ffi::c_char;
use std::ptr;

use fmi_sys::fmi2 as sys;

use super::harness::{collect, ensure};
use crate::recorder::LogRecorder;
use crate::session::{expect, status, Session};
use crate::Subject;
use fmi2::state::State;
use fmi2::status::Status;

/// fmi2SetDebugLogging: refusals logged even with every category off and applying nothing;
/// categories switch what is logged.
pub(super) fn debug_logging(subject: &Subject) -> Result<(), String> {
    let mut failures = Vec::new();
    let mut session = Session::in_state(subject, State::StepComplete)?;
    let refusals: [(&str, Option<&[&str]>); 3] = [
        ("an unknown category", Some(&["logNothing"])),
        (
            "an unknown category after a known one",
            Some(&["logAll", "logNothing"]),
        ),
        ("an empty category name", Some(&[""])),
    ];
    for (what, categories) in refusals {
        session.log.clear();
        let got = session.set_debug_logging(true, categories);
        let entries = session.log.take();
        if got != Status::Error
            || !entries.iter().any(|e| {
                e.status == Some(Status::Error) && e.text().contains("fmi2SetDebugLogging")
            })
        {
            failures.push(format!("{what}: {} without an error line", got.name()));
        }
    }
    // NULL categories with nCategories > 0, and a NULL entry.
    let null_entry: [*const c_char; 2] = [c"logAll".as_ptr(), ptr::null()];
    session.log.clear();
    // SAFETY: a live handle; NULL array / an array of two pointers.
    let (null_array, null_item) = unsafe {
        (
            status((subject.api.set_debug_logging)(
                session.c,
                1,
                3,
                ptr::null(),
            )),
            status((subject.api.set_debug_logging)(
                session.c,
                1,
                2,
                null_entry.as_ptr(),
            )),
        )
    };
    if null_array != Status::Error || null_item != Status::Error {
        failures.push(format!(
            "NULL categories: {}, a NULL category: {}",
            null_array.name(),
            null_item.name()
        ));
    }
    if session.log.take().len() < 2 {
        failures.push("the NULL-category refusals were not both logged".into());
    }
    // Nothing was applied: a step logs nothing (every category is still off).
    expect(session.step(), Status::Ok, "fmi2DoStep")?;
    let entries = session.log.take();
    if !entries.is_empty() {
        failures.push(format!(
            "a refused fmi2SetDebugLogging switched something on: {} lines",
            entries.len()
        ));
    }
    // Known categories one by one.
    for category in model_description::LOG_CATEGORIES
        .iter()
        .map(|category| category.name)
    {
        if session.set_debug_logging(true, Some(&[category])) != Status::Ok {
            failures.push(format!("category {category} refused"));
        }
    }
    // logAll on: a step is logged under logAll; everything off: nothing, except errors.
    expect(
        session.set_debug_logging(false, None),
        Status::Ok,
        "fmi2SetDebugLogging(off, all)",
    )?;
    expect(
        session.set_debug_logging(true, Some(&["logAll"])),
        Status::Ok,
        "logAll on",
    )?;
    session.log.clear();
    expect(session.step(), Status::Ok, "fmi2DoStep")?;
    if !session
        .log
        .entries()
        .iter()
        .any(|e| e.category.as_deref() == Some("logAll"))
    {
        failures.push("with logAll on, fmi2DoStep logged nothing under logAll".into());
    }
    expect(
        session.set_debug_logging(false, None),
        Status::Ok,
        "fmi2SetDebugLogging(off, all)",
    )?;
    session.log.clear();
    expect(session.step(), Status::Ok, "fmi2DoStep")?;
    if !session.log.entries().is_empty() {
        failures.push("with every category off, fmi2DoStep logged".into());
    }
    let _ = session.do_step(f64::NAN, subject.step_size);
    let entries = session.log.take();
    if !entries
        .iter()
        .any(|e| e.status == Some(Status::Error) && e.category.as_deref() == Some("logStatusError"))
    {
        failures.push(
            "with every category off, a refused call was not logged under logStatusError".into(),
        );
    }
    failures.extend(session.log.delivery_problems());
    collect(failures)
}

/// Messages go out as a format with each `%` doubled and no variadic arguments; the
/// componentEnvironment and instanceName reach the logger as given.
pub(super) fn percent_escaping_and_callback_arguments(subject: &Subject) -> Result<(), String> {
    let mut failures = Vec::new();
    let recorder = LogRecorder::new();
    let guid = c"{%d%s%n%%-not-a-guid}";
    let name = c"percent%s%n";
    // SAFETY: valid strings and callbacks.
    let c = unsafe {
        (subject.api.instantiate)(
            name.as_ptr(),
            sys::fmi2Type_fmi2CoSimulation,
            guid.as_ptr(),
            ptr::null(),
            recorder.callbacks(),
            0,
            0,
        )
    };
    ensure!(c.is_null(), "a wrong GUID was accepted");
    let entries = recorder.entries();
    let Some(entry) = entries.first() else {
        return Err("the GUID refusal was not logged".into());
    };
    if !entry.raw.contains("{%%d%%s%%n%%%%-not-a-guid}") {
        failures.push(format!("the message was not escaped: {:?}", entry.raw));
    }
    if entry
        .formatted
        .as_deref()
        .map(|text| text.contains("{%d%s%n%%-not-a-guid}"))
        != Some(true)
    {
        failures.push(format!(
            "formatted, the message does not read as sent: {:?}",
            entry.formatted
        ));
    }
    if entry.instance_name.as_deref() != Some("percent%s%n") {
        failures.push(format!(
            "instanceName reached the logger as {:?}",
            entry.instance_name
        ));
    }
    failures.extend(recorder.delivery_problems());

    // An instance whose name has a '%': every message of a run arrives well-formed.
    let mut session = Session::named(subject, "run%d", true)?;
    session.drive_to(State::StepComplete)?;
    session.run(2, 0)?;
    let _ = session.do_step(-1.0, subject.step_size);
    for entry in session.log.entries() {
        if entry.instance_name.as_deref() != Some("run%d") {
            failures.push(format!(
                "instanceName reached the logger as {:?}",
                entry.instance_name
            ));
            break;
        }
    }
    if session.log.entries().is_empty() {
        failures.push("with loggingOn, a run logged nothing".into());
    }
    failures.extend(session.log.delivery_problems());
    collect(failures)
}
