//! Failures: the values after a refusal, a failed computation (Terminated, the last good values
//! kept) and a panic (Fatal, contained).

use model_description::{BaseType, Causality};

use super::harness::{collect, ensure, refused, settable_now};
use crate::session::{expect, Session};
use crate::Subject;
use fmi3::state::State;
use fmi3::status::Status;

/// A refused call after a step (nothing failed, nothing changed) leaves the instance Terminated
/// with the values of its current state: the outputs read are those a master reads after the
/// same step without the refusal, and agree with the time.
pub(super) fn outputs_after_a_refusal_are_those_of_the_current_state(
    subject: &Subject,
) -> Result<(), String> {
    let mut reference = Session::in_state(subject, State::StepMode)?;
    reference.run(3, 0)?;
    reference.apply_inputs(3, 0)?;
    expect(reference.step(), Status::Ok, "fmi3DoStep")?;
    let expected = reference.snapshot()?;

    let mut session = Session::in_state(subject, State::StepMode)?;
    session.run(3, 0)?;
    session.apply_inputs(3, 0)?;
    expect(session.step(), Status::Ok, "fmi3DoStep")?;
    let unknown = subject.unknown_vr();
    session.log.clear();
    let got = session
        .get_float64_n(&[unknown], 1)
        .err()
        .unwrap_or(Status::Ok);
    refused(
        &mut session,
        got,
        "fmi3GetFloat64",
        &[&format!("value reference {unknown}")],
        "an unknown value reference after a step",
    )?;
    let mut failures = Vec::new();
    let now = session.snapshot()?;
    if now != expected {
        let differing: Vec<String> = subject
            .variables
            .iter()
            .filter(|v| v.base == BaseType::Real)
            .flat_map(|v| v.element_names.iter().cloned())
            .zip(now.iter().skip(1).zip(expected.iter().skip(1)))
            .filter(|(_, (a, b))| a != b)
            .map(|(name, (a, b))| {
                format!(
                    "{name} = {} (expected {})",
                    f64::from_bits(*a),
                    f64::from_bits(*b)
                )
            })
            .take(6)
            .collect();
        failures.push(format!(
            "after a refused call that followed a step, the instance is Terminated with \
             outputs that are not those of its state at t = {} (they are the outputs before the \
             step, never computed for the state after it): {}",
            session.time,
            differing.join(", ")
        ));
    }
    // In Initialization Mode: a parameter set, then a refusal; the outputs read are those of the
    // parameters set (what a Get before the refusal returns).
    let Some(parameter) = subject
        .select(BaseType::Real, |v| {
            settable_now(v, State::InitializationMode) && v.causality == Causality::Parameter
        })
        .into_iter()
        .find(|v| v.other_values().is_some())
    else {
        return collect(failures);
    };
    let other = parameter.other_values().unwrap_or_default();
    let outputs = subject.vrs(BaseType::Real, |v| v.causality.is_output());
    let mut reference = Session::in_state(subject, State::InitializationMode)?;
    let mut session = Session::in_state(subject, State::InitializationMode)?;
    for s in [&mut reference, &mut session] {
        expect(
            s.set_value(parameter, &other),
            Status::Ok,
            &format!("setting {}", parameter.name),
        )?;
    }
    let expected = reference
        .get_float64(&outputs)
        .map_err(|s| reference.failed("fmi3GetFloat64 in Initialization Mode", s))?;
    let got = session.set_float64(&[unknown], &[0.0]);
    refused(
        &mut session,
        got,
        "fmi3SetFloat64",
        &[&format!("value reference {unknown}")],
        "an unknown value reference in Initialization Mode",
    )?;
    let now = session
        .get_float64(&outputs)
        .map_err(|s| session.failed("fmi3GetFloat64 in Terminated", s))?;
    if !now
        .iter()
        .zip(&expected)
        .all(|(a, b)| a.to_bits() == b.to_bits())
    {
        failures.push(format!(
            "after {} was set in Initialization Mode and a call was refused, the outputs read \
             in Terminated are {now:?}, not those of the parameters set, {expected:?} (never \
             computed)",
            parameter.name
        ));
    }
    collect(failures)
}

/// A failed computation: fmi3Error, Terminated, the last good values kept; only Get*, FMU
/// states, fmi3SetDebugLogging, fmi3Reset and fmi3FreeInstance accepted; fmi3SetFMUState and
/// fmi3Reset bring the instance back.
pub(super) fn failed_computation_terminates_keeping_the_last_good_values(
    subject: &Subject,
) -> Result<(), String> {
    let Some(provoke) = subject.provoke_failure else {
        return Ok(());
    };
    let mut session = Session::in_state(subject, State::StepMode)?;
    session.run(3, 0)?;
    // The provoker may set inputs (that is how a master drives a unit out of its range): the
    // values kept are every Float64 but the inputs.
    let reals = subject.vrs(BaseType::Real, |v| v.causality != Causality::Input);
    let good = session
        .get_float64(&reals)
        .map_err(|s| format!("fmi3GetFloat64: {}", s.name()))?;
    let good_time = session.time;
    let saved = session.take_fmu_state()?;
    session.log.clear();
    provoke(&mut session)?;
    ensure!(
        session
            .log
            .entries()
            .iter()
            .any(|e| e.status == Some(Status::Error) && e.text().contains("Terminated")),
        "the failed computation was not logged as an fmi3Error saying Terminated; log:\n{}",
        session.log.dump()
    );
    ensure!(
        session.reported_state()? == State::TerminatedByError,
        "not Terminated after the failure"
    );
    let now = session
        .get_float64(&reals)
        .map_err(|s| format!("fmi3GetFloat64 in Terminated: {}", s.name()))?;
    ensure!(
        now.iter()
            .zip(&good)
            .all(|(a, b)| a.to_bits() == b.to_bits()),
        "the Float64 values changed in the failure (last good values not kept)"
    );
    ensure!(
        session.get_float64(&[0]).ok() == Some(vec![good_time]),
        "the time changed in the failure"
    );
    session.snapshot()?;
    ensure!(
        session.do_step(good_time, subject.step_size).status == Status::Error,
        "fmi3DoStep accepted in Terminated"
    );
    ensure!(
        session.set_float64(&[], &[]) == Status::Error,
        "fmi3SetFloat64 accepted in Terminated"
    );
    ensure!(
        session.terminate() == Status::Error,
        "fmi3Terminate accepted in Terminated"
    );
    ensure!(
        session.reported_state()? == State::TerminatedByError,
        "the refused calls in Terminated changed the state"
    );
    let in_error = session.take_fmu_state()?;
    expect(
        session.set_fmu_state(saved),
        Status::Ok,
        "fmi3SetFMUState in Terminated",
    )?;
    session.time = good_time;
    ensure!(
        session.reported_state()? == State::StepMode,
        "fmi3SetFMUState did not bring the instance back to Step Mode"
    );
    expect(
        session.step(),
        Status::Ok,
        "fmi3DoStep after restoring a good state",
    )?;
    expect(
        session.set_fmu_state(in_error),
        Status::Ok,
        "fmi3SetFMUState of the state taken in Terminated",
    )?;
    ensure!(
        session.reported_state()? == State::TerminatedByError,
        "a state taken after the failure did not restore Terminated"
    );
    expect(session.reset(), Status::Ok, "fmi3Reset in Terminated")?;
    session.drive_to(State::StepMode)?;
    expect(session.step(), Status::Ok, "fmi3DoStep after fmi3Reset")?;
    Ok(())
}

/// A panic inside the FMU: fmi3Fatal and a log line, the host lives, the instance accepts only
/// fmi3FreeInstance, other instances are not affected.
pub(super) fn panic_is_fatal_and_contained(subject: &Subject) -> Result<(), String> {
    let Some(provoke) = subject.provoke_panic else {
        return Ok(());
    };
    let mut bystander = Session::in_state(subject, State::StepMode)?;
    let mut session = Session::in_state(subject, State::StepMode)?;
    bystander.run(2, 0)?;
    session.log.clear();
    provoke(&mut session)?;
    ensure!(
        session
            .log
            .entries()
            .iter()
            .any(|e| e.status == Some(Status::Fatal) && e.text().contains("panic")),
        "the panic was not logged with fmi3Fatal; log:\n{}",
        session.log.dump()
    );
    ensure!(
        session.reported_state()? == State::Fatal,
        "not Fatal after the panic"
    );
    ensure!(
        session.reset() == Status::Error,
        "fmi3Reset accepted after a panic"
    );
    ensure!(
        session.get_float64(&[0]).is_err(),
        "fmi3GetFloat64 accepted after a panic"
    );
    ensure!(
        session.set_debug_logging(true, None) == Status::Error,
        "fmi3SetDebugLogging accepted after a panic"
    );
    ensure!(
        session.reported_state()? == State::Fatal,
        "the refused calls left Fatal"
    );
    failures_of_delivery(&session)?;
    session.free();
    bystander.run(2, 0)?;
    Ok(())
}

fn failures_of_delivery(session: &Session<'_>) -> Result<(), String> {
    let problems = session.log.delivery_problems();
    if problems.is_empty() {
        Ok(())
    } else {
        Err(problems.join("\n"))
    }
}
