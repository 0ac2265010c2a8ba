//! What the checks share: an early return with a message, the report of a check that tries
//! many cases, the states an instance can be brought to, a call of any function of the state
//! table with benign arguments, an FMU state that brings an instance back after a refusal, what
//! a refusal must look like, and which variables may be set and have direct feedthrough.

use std::ptr;

use fmi_sys::fmi3 as sys;
use model_description::{Causality, Dependencies, Variability};

use crate::calls::{call_benign, Benign};
use crate::session::{expect, Session};
use crate::{Subject, VariableInfo};
use fmi3::state::{Function, State};
use fmi3::status::Status;

macro_rules! ensure {
    ($condition:expr, $($message:tt)+) => {
        if !$condition {
            return Err(format!($($message)+));
        }
    };
}
pub(super) use ensure;

/// Joins the failures of a check that tries many cases.
pub(super) fn collect(failures: Vec<String>) -> Result<(), String> {
    if failures.is_empty() {
        Ok(())
    } else {
        let shown = failures.len().min(20);
        Err(format!(
            "{} failure(s):\n{}",
            failures.len(),
            failures[..shown].join("\n")
        ))
    }
}

/// The states a subject's instances can be brought to, with the eventModeUsed they are
/// instantiated with.
pub fn reachable(subject: &Subject) -> Vec<(State, bool)> {
    let mut states = vec![
        (State::Instantiated, false),
        (State::InitializationMode, false),
        (State::StepMode, false),
        (State::Terminated, false),
    ];
    if subject.event_mode {
        states.push((State::EventMode, true));
        states.push((State::StepMode, true));
    }
    if subject.provoke_failure.is_some() {
        states.push((State::TerminatedByError, false));
    }
    if subject.provoke_panic.is_some() {
        states.push((State::Fatal, false));
    }
    states
}

fn needs_fmu_state(function: Function) -> bool {
    matches!(
        function,
        Function::SetFMUState
            | Function::FreeFMUState
            | Function::SerializedFMUStateSize
            | Function::SerializeFMUState
            | Function::DeserializeFMUState
    )
}

/// Calls `function` on the session's instance; with `prepare`, first takes the FMU state and
/// blob it needs (only done where the call is allowed, so that preparing is legal too).
pub(super) fn call(
    session: &mut Session<'_>,
    function: Function,
    prepare: bool,
) -> Result<Status, String> {
    let (state, blob) = if prepare && needs_fmu_state(function) {
        let state = session.take_fmu_state()?;
        let blob = session.serialize(state)?;
        (state, blob)
    } else {
        (ptr::null_mut(), Vec::new())
    };
    session.log.clear();
    if function == Function::FreeInstance {
        session.free();
        return Ok(Status::Ok);
    }
    let args = Benign {
        time: session.time,
        step: session.subject.step_size,
        state,
        blob: &blob,
    };
    let got = call_benign(&session.subject.api, session.c, function, args)
        .ok_or_else(|| format!("{function} takes no instance"))?;
    if got == Status::Ok && function == Function::DoStep {
        session.time += session.subject.step_size;
    }
    Ok(got)
}

/// An FMU state taken once, set again after each refusal: the instance back where it was.
pub(super) struct Restorer {
    state: sys::fmi3FMUState,
    expected: State,
    time: f64,
}

impl Restorer {
    pub(super) fn take(session: &mut Session<'_>) -> Result<Restorer, String> {
        let expected = session.reported_state()?;
        Ok(Restorer {
            state: session.take_fmu_state()?,
            expected,
            time: session.time,
        })
    }

    pub(super) fn restore(&self, session: &mut Session<'_>) -> Result<(), String> {
        let got = session.set_fmu_state(self.state);
        expect(got, Status::Ok, "fmi3SetFMUState (restoring)")
            .map_err(|e| format!("{e}; log:\n{}", session.log.dump()))?;
        session.time = self.time;
        let now = session.reported_state()?;
        ensure!(
            now == self.expected,
            "fmi3SetFMUState restored {now}, not {}",
            self.expected
        );
        Ok(())
    }
}

/// The refusal of `what`: fmi3Error, a log line of `function` with every needle, and the
/// instance Terminated; `Err` says what was missing.
pub(super) fn refused(
    session: &mut Session<'_>,
    got: Status,
    function: &str,
    needles: &[&str],
    what: &str,
) -> Result<(), String> {
    let mut problems = Vec::new();
    if got != Status::Error {
        problems.push(format!("returned {}", got.name()));
    }
    let logged =
        session.log.entries().iter().any(|e| {
            e.is_error_of(function) && needles.iter().all(|needle| e.text().contains(needle))
        });
    if !logged {
        problems.push(format!("no fmi3Error line of {function} with {needles:?}"));
    }
    match session.reported_state() {
        Ok(State::TerminatedByError) => {}
        Ok(other) => problems.push(format!("the instance is in {other}, not Terminated")),
        Err(error) => problems.push(error),
    }
    if problems.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "{what}: {}; log:\n{}",
            problems.join("; "),
            session.log.dump()
        ))
    }
}

/// May `variable` be set in `state` (FMI 3.0 section 2.2.4 and docs/fmi3.md)? Outputs never;
/// fixed parameters in Instantiated and Initialization Mode; tunable parameters and inputs in
/// every state that allows a Set.
pub(super) fn settable_now(variable: &VariableInfo, state: State) -> bool {
    variable.settable
        && match variable.causality {
            Causality::Output(_) => false,
            Causality::Input => true,
            Causality::Parameter => {
                matches!(state, State::Instantiated | State::InitializationMode)
                    || variable.variability == Variability::Tunable
            }
        }
}

/// Whether an output depends on inputs while stepping (direct feedthrough).
pub(super) fn feedthrough(variable: &VariableInfo) -> bool {
    match variable.causality {
        Causality::Output(dependencies) => dependencies.stepping != Dependencies::Nothing,
        _ => false,
    }
}

/// A call on a session.
pub(super) type Call = fn(&mut Session<'_>) -> Status;

/// A call on a session naming one value reference.
pub(super) type CallWithVr = fn(&mut Session<'_>, u32) -> Status;
