//! Logging: fmi3SetDebugLogging and its categories, and messages as plain text (`#` doubled,
//! no printf processing, the instanceEnvironment given back).

use std::ptr;

use super::harness::{collect, ensure, refused, Restorer};
use crate::recorder::LogRecorder;
use crate::session::{expect, Session};
use crate::Subject;
use fmi3::state::State;
use fmi3::status::Status;

/// fmi3SetDebugLogging: refusals logged even with every category off and applying nothing;
/// nCategories = 0 switches all; categories switch what is logged; fmi3Error is always logged,
/// under logStatusError.
pub(super) fn debug_logging(subject: &Subject) -> Result<(), String> {
    let mut failures = Vec::new();
    let mut session = Session::in_state(subject, State::StepMode)?;
    let restorer = Restorer::take(&mut session)?;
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
        if let Err(error) = refused(&mut session, got, "fmi3SetDebugLogging", &[], what) {
            failures.push(error);
        }
        // Nothing was applied: an accepted call logs nothing (every category is still off).
        session.log.clear();
        let _ = session.get_float64(&[0]);
        if !session.log.is_empty() {
            failures.push(format!(
                "{what}: the refused fmi3SetDebugLogging switched something on:\n{}",
                session.log.dump()
            ));
        }
        restorer.restore(&mut session)?;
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
    // logAll only: a step is logged under logAll.
    expect(
        session.set_debug_logging(false, None),
        Status::Ok,
        "fmi3SetDebugLogging(off, all)",
    )?;
    expect(
        session.set_debug_logging(true, Some(&["logAll"])),
        Status::Ok,
        "logAll on",
    )?;
    session.log.clear();
    expect(session.step(), Status::Ok, "fmi3DoStep")?;
    let entries = session.log.take();
    if !entries
        .iter()
        .any(|e| e.category.as_deref() == Some("logAll") && e.body().starts_with("fmi3DoStep"))
    {
        failures.push("with logAll on, fmi3DoStep logged nothing under logAll".into());
    }
    if entries
        .iter()
        .any(|e| e.category.as_deref() != Some("logAll"))
    {
        failures.push("with logAll only, a step logged under another category".into());
    }
    // logEvents only: the lifecycle under logEvents, not every call.
    expect(
        session.set_debug_logging(false, None),
        Status::Ok,
        "fmi3SetDebugLogging(off, all)",
    )?;
    expect(
        session.set_debug_logging(true, Some(&["logEvents"])),
        Status::Ok,
        "logEvents on",
    )?;
    session.log.clear();
    expect(session.terminate(), Status::Ok, "fmi3Terminate")?;
    expect(session.reset(), Status::Ok, "fmi3Reset")?;
    let entries = session.log.take();
    if entries.is_empty()
        || entries
            .iter()
            .any(|e| e.category.as_deref() != Some("logEvents"))
    {
        failures.push(format!(
            "with logEvents only, fmi3Terminate and fmi3Reset logged {} lines, not all under \
             logEvents",
            entries.len()
        ));
    }
    // Every category off: nothing but errors.
    expect(
        session.set_debug_logging(false, None),
        Status::Ok,
        "fmi3SetDebugLogging(off, all)",
    )?;
    session.log.clear();
    session.drive_to(State::StepMode)?;
    expect(session.step(), Status::Ok, "fmi3DoStep")?;
    if !session.log.is_empty() {
        failures.push("with every category off, a run logged".into());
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
    // nCategories = 0 with loggingOn = true: every category on.
    expect(session.reset(), Status::Ok, "fmi3Reset")?;
    expect(
        session.set_debug_logging(true, None),
        Status::Ok,
        "fmi3SetDebugLogging(on, all)",
    )?;
    session.log.clear();
    session.drive_to(State::StepMode)?;
    let entries = session.log.take();
    for category in ["logAll", "logEvents"] {
        if !entries
            .iter()
            .any(|e| e.category.as_deref() == Some(category))
        {
            failures.push(format!(
                "with every category on, initialization logged nothing under {category}"
            ));
        }
    }
    // loggingOn = true at instantiation: the instantiation itself is logged.
    let logged = Session::named(subject, "logging", true, false)?;
    if !logged
        .log
        .contains(&["fmi3InstantiateCoSimulation", "logging"])
    {
        failures.push("with loggingOn = true, the instantiation was not logged".into());
    }
    failures.extend(session.log.delivery_problems());
    failures.extend(logged.log.delivery_problems());
    collect(failures)
}

/// Messages are plain text: a literal `#` goes out doubled (FMI 3.0's escape character), a `%`
/// as it is (no printf processing), and the instanceEnvironment comes back as given.
pub(super) fn hash_escaping_and_no_printf(subject: &Subject) -> Result<(), String> {
    let mut failures = Vec::new();
    let recorder = LogRecorder::new();
    let token = c"{%d#1#%s%n%%-not-a-token}";
    let name = c"hash#%s";
    // SAFETY: valid strings and a callback whose environment outlives the call.
    let c = unsafe {
        (subject.api.instantiate_co_simulation)(
            name.as_ptr(),
            token.as_ptr(),
            ptr::null(),
            false,
            false,
            false,
            false,
            ptr::null(),
            0,
            recorder.environment(),
            recorder.callback(),
            None,
        )
    };
    ensure!(c.is_null(), "a wrong instantiationToken was accepted");
    let entries = recorder.entries();
    let Some(entry) = entries.first() else {
        return Err("the token refusal was not logged".into());
    };
    if !entry.raw.contains("{%d##1##%s%n%%-not-a-token}") {
        failures.push(format!(
            "the message was not escaped by FMI 3.0's rule ('#' doubled, nothing else): {:?}",
            entry.raw
        ));
    }
    if !entry.text().contains("{%d#1#%s%n%%-not-a-token}") {
        failures.push(format!(
            "unescaped, the message does not read as sent: {entry:?}"
        ));
    }
    if entry.instance_name() != Some("hash#%s") {
        failures.push(format!(
            "the instance name reached the log as {:?}",
            entry.instance_name()
        ));
    }
    failures.extend(recorder.delivery_problems());

    // An instance whose name has '#' and '%': every message of a run arrives well-formed.
    let mut session = Session::named(subject, "run#%d", true, false)?;
    session.drive_to(State::StepMode)?;
    session.run(2, 0)?;
    let _ = session.do_step(-1.0, subject.step_size);
    let entries = session.log.entries();
    if entries.is_empty() {
        failures.push("with loggingOn, a run logged nothing".into());
    }
    if let Some(entry) = entries
        .iter()
        .find(|e| e.instance_name() != Some("run#%d") || !e.raw.contains("[run##%d]"))
    {
        failures.push(format!(
            "a line without the escaped instance name: {entry:?}"
        ));
    }
    failures.extend(session.log.delivery_problems());
    collect(failures)
}
