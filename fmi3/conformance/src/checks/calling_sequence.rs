//! The calling sequence: what the state table forbids and allows in every reachable state, what
//! an allowed call returns and leaves the instance in, and the functions these FMUs do not
//! support (refused naming their capability flag).

use super::harness::{call, collect, reachable, refused};
use crate::session::{expect, Session};
use crate::Subject;
use fmi3::state::{Function, State, TABLE};
use fmi3::status::Status;

/// The functions these FMUs do not support, though the table allows them in some state (each
/// refused naming why): fmi3Error, then Terminated.
pub fn unsupported(function: Function) -> bool {
    use Function as F;
    matches!(
        function,
        F::GetNumberOfVariableDependencies
            | F::GetVariableDependencies
            | F::GetDirectionalDerivative
            | F::GetAdjointDerivative
            | F::EnterConfigurationMode
            | F::ExitConfigurationMode
            | F::GetIntervalDecimal
            | F::GetIntervalFraction
            | F::GetShiftDecimal
            | F::GetShiftFraction
            | F::SetIntervalDecimal
            | F::SetIntervalFraction
            | F::SetShiftDecimal
            | F::SetShiftFraction
            | F::EvaluateDiscreteStates
            | F::GetOutputDerivatives
    )
}

/// The status a function returns when the table allows it, with benign arguments.
pub fn expected_when_allowed(function: Function, event_mode_used: bool) -> Status {
    match function {
        f if unsupported(f) => Status::Error,
        Function::EnterEventMode if !event_mode_used => Status::Error,
        _ => Status::Ok,
    }
}

/// The state after `function` returned `got` in `state` (allowed by the table, benign
/// arguments; an FMU state set is one taken in `state`).
pub fn state_after(function: Function, state: State, got: Status, event_mode_used: bool) -> State {
    use Function as F;
    if got == Status::Error {
        return if state.is_setable() {
            State::TerminatedByError
        } else {
            state
        };
    }
    match function {
        F::EnterInitializationMode => State::InitializationMode,
        F::ExitInitializationMode if event_mode_used => State::EventMode,
        F::ExitInitializationMode => State::StepMode,
        F::EnterEventMode => State::EventMode,
        F::EnterStepMode | F::DoStep => State::StepMode,
        F::Terminate => State::Terminated,
        F::Reset => State::Instantiated,
        _ => state,
    }
}

/// Brings an instance back after a refusal: fmi3Reset and a new run to Step Mode (freed when
/// Fatal).
fn carry_on(session: &mut Session<'_>, state: State) -> Result<(), String> {
    if state == State::Fatal {
        session.free();
        return Ok(());
    }
    expect(session.reset(), Status::Ok, "fmi3Reset after the refusal")?;
    session.drive_to(State::StepMode)?;
    expect(session.step(), Status::Ok, "fmi3DoStep after fmi3Reset")
}

/// Every call the table forbids in every reachable state: fmi3Error, the line "fmi3X: illegal
/// call in state Y", the instance Terminated (Fatal stays Fatal), and fmi3Reset brings it back.
pub(super) fn illegal_calls_from_the_table(subject: &Subject) -> Result<(), String> {
    let mut failures = Vec::new();
    for (state, event_mode_used) in reachable(subject) {
        for row in TABLE
            .iter()
            .filter(|row| row.takes_instance && !row.allowed.contains(state))
        {
            let mut session = Session::in_state_with(subject, state, event_mode_used)?;
            let got = call(&mut session, row.function, false)?;
            let line = format!("{}: illegal call in state {}", row.name, state.name());
            if got != Status::Error {
                failures.push(format!("{line}: returned {}", got.name()));
            }
            if !session
                .log
                .entries()
                .iter()
                .any(|e| e.status == Some(Status::Error) && e.body().starts_with(&line))
            {
                failures.push(format!(
                    "no fmi3Error line \"{line}\"; log:\n{}",
                    session.log.dump()
                ));
            }
            let terminated = if state == State::Fatal {
                State::Fatal
            } else {
                State::TerminatedByError
            };
            match session.reported_state() {
                Ok(now) if now == terminated => {}
                Ok(now) => failures.push(format!("{line}: the state became {now}")),
                Err(error) => failures.push(format!("{line}: {error}")),
            }
            if let Err(error) = carry_on(&mut session, state) {
                failures.push(format!(
                    "{line}: afterwards {error}; log:\n{}",
                    session.log.dump()
                ));
            }
        }
    }
    collect(failures)
}

/// Every call the table allows in every reachable state is not refused as illegal, returns
/// what it should with benign arguments, and leaves the instance in the state it should.
pub(super) fn allowed_calls_from_the_table(subject: &Subject) -> Result<(), String> {
    let mut failures = Vec::new();
    for (state, event_mode_used) in reachable(subject) {
        for row in TABLE
            .iter()
            .filter(|row| row.takes_instance && row.allowed.contains(state))
        {
            let mut session = Session::in_state_with(subject, state, event_mode_used)?;
            let got = call(&mut session, row.function, true)?;
            let what = format!(
                "{} in {state} (eventModeUsed = {event_mode_used})",
                row.name
            );
            if session.log.contains(&["illegal call"]) {
                failures.push(format!("{what} was refused as illegal"));
            }
            if row.function == Function::FreeInstance {
                continue;
            }
            let expected = if state == State::Fatal {
                Status::Error
            } else {
                expected_when_allowed(row.function, event_mode_used)
            };
            if got != expected {
                failures.push(format!(
                    "{what}: expected {}, got {}; log:\n{}",
                    expected.name(),
                    got.name(),
                    session.log.dump()
                ));
                continue;
            }
            if got == Status::Error && !session.log.has_error_of(row.name) {
                failures.push(format!("{what}: fmi3Error without a line naming it"));
            }
            let want = state_after(row.function, state, got, event_mode_used);
            match session.reported_state() {
                Ok(now) if now == want => {}
                Ok(now) => failures.push(format!("{what}: now in {now}, expected {want}")),
                Err(error) => failures.push(format!("{what}: {error}")),
            }
        }
    }
    collect(failures)
}

/// The functions these FMUs do not support return fmi3Error naming the capability flag or the
/// reason; the Model Exchange and Scheduled Execution functions say so.
pub(super) fn unsupported_functions_name_their_flag(subject: &Subject) -> Result<(), String> {
    use Function as F;
    let mut failures = Vec::new();
    let mut cases = vec![
        (
            F::GetNumberOfVariableDependencies,
            State::StepMode,
            "providesPerElementDependencies",
        ),
        (
            F::GetVariableDependencies,
            State::StepMode,
            "providesPerElementDependencies",
        ),
        (
            F::GetDirectionalDerivative,
            State::StepMode,
            "providesDirectionalDerivatives",
        ),
        (
            F::GetAdjointDerivative,
            State::StepMode,
            "providesAdjointDerivatives",
        ),
        (
            F::EnterConfigurationMode,
            State::StepMode,
            "structural parameters",
        ),
        (
            F::GetOutputDerivatives,
            State::StepMode,
            "maxOutputDerivativeOrder",
        ),
        (F::GetIntervalDecimal, State::InitializationMode, "clocks"),
        (F::GetIntervalFraction, State::InitializationMode, "clocks"),
        (F::GetShiftDecimal, State::InitializationMode, "clocks"),
        (F::GetShiftFraction, State::InitializationMode, "clocks"),
        (F::SetIntervalDecimal, State::InitializationMode, "clocks"),
        (F::SetIntervalFraction, State::InitializationMode, "clocks"),
        (F::SetShiftDecimal, State::InitializationMode, "clocks"),
        (F::SetShiftFraction, State::InitializationMode, "clocks"),
    ];
    if subject.event_mode {
        cases.push((
            F::EvaluateDiscreteStates,
            State::EventMode,
            "providesEvaluateDiscreteStates",
        ));
    }
    for row in TABLE
        .iter()
        .filter(|row| row.takes_instance && row.allowed == fmi3::state::States::NONE)
    {
        cases.push((
            row.function,
            State::StepMode,
            "Model Exchange or Scheduled Execution",
        ));
    }
    for (function, state, needle) in cases {
        let mut session = Session::in_state(subject, state)?;
        let got = call(&mut session, function, false)?;
        if let Err(error) = refused(
            &mut session,
            got,
            function.name(),
            &[needle],
            &format!("{function} in {state}"),
        ) {
            failures.push(error);
        }
    }
    collect(failures)
}
