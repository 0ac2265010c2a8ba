//! Time: the rules of fmi3DoStep (communication point, step size, stop time) and of
//! fmi3EnterInitializationMode (start time, stop time).

use super::harness::{collect, refused, Restorer};
use crate::session::{expect, Session};
use crate::Subject;
use fmi3::state::State;
use fmi3::status::Status;

/// fmi3DoStep's time rule: the communication point within 1e-9·max(1, |t|), h finite and > 0,
/// not past stopTime; a refused step changes nothing but the state (Terminated), and says
/// lastSuccessfulTime = t; an accepted one says t + h, and no event, termination or early
/// return.
pub(super) fn do_step_time_rule(subject: &Subject) -> Result<(), String> {
    let h = subject.step_size;
    let mut failures = Vec::new();
    let mut session = Session::in_state(subject, State::StepMode)?;
    session.run(3, 0)?;
    let t = session.time;
    let before = session.snapshot()?;
    let restorer = Restorer::take(&mut session)?;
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
        let result = session.do_step(point, step);
        if let Err(error) = refused(&mut session, result.status, "fmi3DoStep", &[], what) {
            failures.push(error);
        }
        if result.last_successful_time.to_bits() != t.to_bits() {
            failures.push(format!(
                "{what}: lastSuccessfulTime = {}, not t = {t}",
                result.last_successful_time
            ));
        }
        match session.snapshot() {
            Ok(now) if now == before => {}
            _ => failures.push(format!(
                "{what}: the refused fmi3DoStep changed the instance"
            )),
        }
        restorer.restore(&mut session)?;
    }
    // Within the tolerance: accepted, and the new time is point + h (the master's time wins).
    let point = t + 0.5e-9 * scale;
    let result = session.do_step(point, h);
    expect(result.status, Status::Ok, "fmi3DoStep within the tolerance")?;
    if result.last_successful_time.to_bits() != (point + h).to_bits()
        || session.get_float64(&[0]).ok() != Some(vec![point + h])
    {
        failures.push(format!(
            "after fmi3DoStep(point, h) lastSuccessfulTime = {} and time {:?}, not point + h = {}",
            result.last_successful_time,
            session.get_float64(&[0]),
            point + h
        ));
    }
    if result.event_handling_needed || result.terminate_simulation || result.early_return {
        failures.push(format!("an accepted fmi3DoStep set a flag: {result:?}"));
    }

    // Stop time: 2.5 steps.
    let stop = 2.5 * h;
    let mut bounded = Session::new(subject)?;
    expect(
        bounded.enter_initialization(0.0, Some(stop)),
        Status::Ok,
        "fmi3EnterInitializationMode with a stop time",
    )?;
    expect(
        bounded.exit_initialization(),
        Status::Ok,
        "fmi3ExitInitializationMode",
    )?;
    expect(bounded.step(), Status::Ok, "first step")?;
    expect(bounded.step(), Status::Ok, "second step")?;
    let near_stop = Restorer::take(&mut bounded)?;
    bounded.log.clear();
    let got = bounded.step();
    if let Err(error) = refused(
        &mut bounded,
        got,
        "fmi3DoStep",
        &["stopTime"],
        "a step past stopTime",
    ) {
        failures.push(error);
    }
    near_stop.restore(&mut bounded)?;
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

    // At a large time a small h is lost to rounding (t + h == t): a bad h, refused.
    let mut late = Session::new(subject)?;
    expect(
        late.enter_initialization(1e17, None),
        Status::Ok,
        "fmi3EnterInitializationMode(1e17)",
    )?;
    expect(
        late.exit_initialization(),
        Status::Ok,
        "fmi3ExitInitializationMode",
    )?;
    late.log.clear();
    let got = late.step_by(h);
    if let Err(error) = refused(
        &mut late,
        got,
        "fmi3DoStep",
        &["does not advance the time"],
        "a step that t + h rounds to t",
    ) {
        failures.push(error);
    }
    collect(failures)
}

/// fmi3EnterInitializationMode takes over fmi2SetupExperiment's rule: finite startTime, finite
/// stopTime when defined, stop ≥ start; an undefined stop time and the tolerance are not used;
/// the time is startTime.
pub(super) fn enter_initialization_mode_experiment_rule(subject: &Subject) -> Result<(), String> {
    let mut failures = Vec::new();
    let mut session = Session::new(subject)?;
    for (what, start, stop_defined, stop) in [
        ("startTime = NaN", f64::NAN, false, 0.0),
        ("startTime = inf", f64::INFINITY, false, 0.0),
        ("startTime = -inf", f64::NEG_INFINITY, false, 0.0),
        ("stopTime = NaN", 0.0, true, f64::NAN),
        ("stopTime = inf", 0.0, true, f64::INFINITY),
        ("stopTime < startTime", 1.0, true, 0.5),
    ] {
        session.log.clear();
        let got = session.enter_initialization_with(false, 0.0, start, stop_defined, Some(stop));
        if let Err(error) = refused(&mut session, got, "fmi3EnterInitializationMode", &[], what) {
            failures.push(error);
        }
        expect(session.reset(), Status::Ok, "fmi3Reset after the refusal")?;
    }
    let got = session.enter_initialization_with(true, 1e-6, 0.25, false, Some(f64::NAN));
    if got != Status::Ok {
        failures.push(format!("an undefined NaN stop time: {}", got.name()));
    }
    session.time = 0.25;
    match session.get_float64(&[0]) {
        Ok(t) if t == [0.25] => {}
        other => failures.push(format!("the time after startTime = 0.25 is {other:?}")),
    }
    expect(
        session.exit_initialization(),
        Status::Ok,
        "fmi3ExitInitializationMode",
    )?;
    expect(session.step(), Status::Ok, "fmi3DoStep from startTime")?;
    // stop = start is an experiment of no length: accepted, and any step is past it.
    let mut empty = Session::new(subject)?;
    expect(
        empty.enter_initialization(1.0, Some(1.0)),
        Status::Ok,
        "stopTime = startTime",
    )?;
    collect(failures)
}
