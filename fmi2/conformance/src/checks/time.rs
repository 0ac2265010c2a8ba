//! Time: the rules of fmi2DoStep (communication point, step size, stop time) and of
//! fmi2SetupExperiment.

use super::harness::collect;
use crate::session::{expect, status, Session};
use crate::Subject;
use fmi2::state::State;
use fmi2::status::Status;

/// fmi2DoStep's time rule: the communication point within 1e-9·max(1, |t|), h finite and > 0,
/// not past stopTime; a refused step changes nothing; the new time is point + h.
pub(super) fn do_step_time_rule(subject: &Subject) -> Result<(), String> {
    let h = subject.step_size;
    let mut failures = Vec::new();
    let mut session = Session::in_state(subject, State::StepComplete)?;
    session.run(3, 0)?;
    let t = session.time;
    let before = session.snapshot()?;
    let scale = t.abs().max(1.0);
    for (what, point, step) in [
        ("a communication point 1e-6 ahead", t + 1e-6 * scale, h),
        ("a communication point 1e-6 behind", t - 1e-6 * scale, h),
        ("a communication point 1e-8 ahead", t + 1e-8 * scale, h),
        ("a NaN communication point", f64::NAN, h),
        ("an infinite communication point", f64::INFINITY, h),
        ("h = NaN", t, f64::NAN),
        ("h = 0", t, 0.0),
        ("h = -0", t, -0.0),
        ("h < 0", t, -h),
        ("h = inf", t, f64::INFINITY),
        ("h = -inf", t, f64::NEG_INFINITY),
    ] {
        session.log.clear();
        let got = session.do_step(point, step);
        if got != Status::Error || !session.log.contains(&["fmi2DoStep"]) {
            failures.push(format!(
                "{what}: {} (expected fmi2Error and a log line)",
                got.name()
            ));
        }
    }
    match session.snapshot() {
        Ok(now) if now == before => {}
        _ => failures.push("a refused fmi2DoStep changed the instance".into()),
    }
    if session.last_successful_time()?.to_bits() != t.to_bits() {
        failures.push("a refused fmi2DoStep changed the time".into());
    }
    // Within the tolerance: accepted, and the new time is point + h (the master's time wins).
    let point = t + 0.5e-9 * scale;
    expect(
        session.do_step(point, h),
        Status::Ok,
        "fmi2DoStep within the tolerance",
    )?;
    if session.last_successful_time()?.to_bits() != (point + h).to_bits() {
        failures.push("after fmi2DoStep(point, h) the time is not point + h".into());
    }

    // Stop time: 2.5 steps.
    let stop = 2.5 * h;
    let mut bounded = Session::new(subject)?;
    expect(
        bounded.setup(0.0, Some(stop)),
        Status::Ok,
        "fmi2SetupExperiment with a stop time",
    )?;
    expect(
        bounded.enter_initialization(),
        Status::Ok,
        "fmi2EnterInitializationMode",
    )?;
    expect(
        bounded.exit_initialization(),
        Status::Ok,
        "fmi2ExitInitializationMode",
    )?;
    expect(bounded.step(), Status::Ok, "first step")?;
    expect(bounded.step(), Status::Ok, "second step")?;
    bounded.log.clear();
    if bounded.step() != Status::Error || !bounded.log.contains(&["stopTime"]) {
        failures.push(format!(
            "a step past stopTime was not refused naming stopTime; log:\n{}",
            bounded.log.dump()
        ));
    }
    // Landing on stopTime up to the tolerance is accepted.
    let to_stop = stop - bounded.time + 0.5e-9 * stop.abs().max(1.0);
    if bounded.step_by(to_stop) != Status::Ok {
        failures.push(format!(
            "a step ending within the tolerance of stopTime was refused; log:\n{}",
            bounded.log.dump()
        ));
    }
    if bounded.step_by(h) != Status::Error {
        failures.push("a step after reaching stopTime was accepted".into());
    }

    // At a large time a small h is lost to rounding (t + h == t): a bad h, refused (the
    // instance stays in StepComplete), not a failed computation.
    let mut late = Session::new(subject)?;
    expect(
        late.setup(1e17, None),
        Status::Ok,
        "fmi2SetupExperiment(1e17)",
    )?;
    expect(
        late.enter_initialization(),
        Status::Ok,
        "fmi2EnterInitializationMode",
    )?;
    expect(
        late.exit_initialization(),
        Status::Ok,
        "fmi2ExitInitializationMode",
    )?;
    late.log.clear();
    if late.step_by(h) != Status::Error || !late.log.contains(&["does not advance the time"]) {
        failures.push(format!(
            "a step that t + h rounds to t was not refused; log:\n{}",
            late.log.dump()
        ));
    }
    match late.reported_state() {
        Ok(state) if state == "StepComplete" => {}
        other => failures.push(format!("after a step lost to rounding: state {other:?}")),
    }
    collect(failures)
}

/// fmi2SetupExperiment: finite startTime, finite stopTime when defined, stop ≥ start.
pub(super) fn setup_experiment_rule(subject: &Subject) -> Result<(), String> {
    let mut failures = Vec::new();
    let mut session = Session::new(subject)?;
    for (what, start, stop_defined, stop) in [
        ("startTime = NaN", f64::NAN, 0, 0.0),
        ("startTime = inf", f64::INFINITY, 0, 0.0),
        ("stopTime = NaN", 0.0, 1, f64::NAN),
        ("stopTime = inf", 0.0, 1, f64::INFINITY),
        ("stopTime < startTime", 1.0, 1, 0.5),
    ] {
        session.log.clear();
        // SAFETY: a live handle.
        let got = status(unsafe {
            (subject.api.setup_experiment)(session.c, 0, 0.0, start, stop_defined, stop)
        });
        if got != Status::Error || !session.log.contains(&["fmi2SetupExperiment"]) {
            failures.push(format!("{what}: {}", got.name()));
        }
    }
    // An undefined stop time is not looked at; the tolerance is not used.
    // SAFETY: a live handle.
    let got =
        status(unsafe { (subject.api.setup_experiment)(session.c, 1, 1e-6, 0.25, 0, f64::NAN) });
    if got != Status::Ok {
        failures.push(format!("an undefined NaN stop time: {}", got.name()));
    }
    session.time = 0.25;
    expect(
        session.enter_initialization(),
        Status::Ok,
        "fmi2EnterInitializationMode",
    )?;
    expect(
        session.exit_initialization(),
        Status::Ok,
        "fmi2ExitInitializationMode",
    )?;
    if session.last_successful_time()? != 0.25 {
        failures.push("the time after fmi2SetupExperiment(startTime = 0.25) is not 0.25".into());
    }
    expect(session.step(), Status::Ok, "fmi2DoStep from startTime")?;
    collect(failures)
}
