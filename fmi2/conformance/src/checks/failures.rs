//! Failures and panics: a failed computation leaves the instance in the Error state, a panic in
//! the Fatal state, and neither reaches the host.

use model_description::{BaseType, Causality};

use super::harness::ensure;
use crate::session::{expect, Session};
use crate::Subject;
use fmi2::state::State;
use fmi2::status::Status;

/// A failed computation: fmi2Error, the Error state, the last good values kept; only Get*,
/// FMU states, Reset and FreeInstance (and logging control) accepted.
pub(super) fn failed_computation_enters_error_state(subject: &Subject) -> Result<(), String> {
    let Some(provoke) = subject.provoke_failure else {
        return Ok(());
    };
    let mut session = Session::in_state(subject, State::StepComplete)?;
    session.run(3, 0)?;
    // The provoker may set inputs (that is how a master drives a unit out of its range): the
    // values kept are every Real but the inputs.
    let reals = subject.vrs(BaseType::Real, |v| v.causality != Causality::Input);
    let good = session
        .get_reals(&reals)
        .map_err(|s| format!("fmi2GetReal: {}", s.name()))?;
    let good_time = session.time;
    let saved = session.take_fmu_state()?;
    session.log.clear();
    provoke(&mut session)?;
    ensure!(
        session
            .log
            .entries()
            .iter()
            .any(|e| e.status == Some(Status::Error)),
        "the failed computation was not logged as an error"
    );
    ensure!(
        session.reported_state()? == "Error",
        "not in the Error state after the failure"
    );
    let now = session
        .get_reals(&reals)
        .map_err(|s| format!("fmi2GetReal in Error: {}", s.name()))?;
    ensure!(
        now.iter()
            .zip(&good)
            .all(|(a, b)| a.to_bits() == b.to_bits()),
        "the Real values changed in the failure (last good values not kept)"
    );
    session.snapshot()?;
    ensure!(
        session.do_step(good_time, subject.step_size) == Status::Error,
        "fmi2DoStep accepted in Error"
    );
    ensure!(
        session.set_reals(&[], &[]) == Status::Error,
        "fmi2SetReal accepted in Error"
    );
    ensure!(
        session.terminate() == Status::Error,
        "fmi2Terminate accepted in Error"
    );
    // An FMU state taken before the failure brings the instance back.
    let in_error = session.take_fmu_state()?;
    expect(
        session.set_fmu_state(saved),
        Status::Ok,
        "fmi2SetFMUstate in Error",
    )?;
    session.time = good_time;
    ensure!(
        session.reported_state()? == "StepComplete",
        "fmi2SetFMUstate did not leave the Error state"
    );
    expect(
        session.step(),
        Status::Ok,
        "fmi2DoStep after restoring a good state",
    )?;
    // The state taken in Error restores the Error state; Reset leaves it.
    expect(
        session.set_fmu_state(in_error),
        Status::Ok,
        "fmi2SetFMUstate of the Error state",
    )?;
    ensure!(
        session.reported_state()? == "Error",
        "a state taken in Error did not restore Error"
    );
    expect(session.reset(), Status::Ok, "fmi2Reset in Error")?;
    session.drive_to(State::StepComplete)?;
    expect(session.step(), Status::Ok, "fmi2DoStep after fmi2Reset")?;
    Ok(())
}

/// A panic inside the FMU: fmi2Fatal and a log line, the host lives, the instance accepts only
/// fmi2FreeInstance, other instances are not affected.
pub(super) fn panic_is_fatal_and_contained(subject: &Subject) -> Result<(), String> {
    let Some(provoke) = subject.provoke_panic else {
        return Ok(());
    };
    let mut bystander = Session::in_state(subject, State::StepComplete)?;
    let mut session = Session::in_state(subject, State::StepComplete)?;
    bystander.run(2, 0)?;
    session.log.clear();
    provoke(&mut session)?;
    ensure!(
        session
            .log
            .entries()
            .iter()
            .any(|e| e.status == Some(Status::Fatal) && e.text().contains("panic")),
        "the panic was not logged with fmi2Fatal; log:\n{}",
        session.log.dump()
    );
    ensure!(
        session.reported_state()? == "Fatal",
        "not in the Fatal state after the panic"
    );
    ensure!(
        session.reset() == Status::Error,
        "fmi2Reset accepted after a panic"
    );
    ensure!(
        session.get_reals(&[]).is_err(),
        "fmi2GetReal accepted after a panic"
    );
    session.free();
    bystander.run(2, 0)?;
    Ok(())
}
