//! The calling sequence: every call that `fmi2::state::TABLE` forbids or allows, in every state
//! an instance can be brought to.

use super::harness::{call, collect, continue_after_refusal, expected_when_allowed, reachable};
use crate::session::Session;
use crate::Subject;
use fmi2::state::TABLE;
use fmi2::status::Status;

/// Every call the table forbids in every reachable state: fmi2Error, the line "fmi2X: illegal
/// call in state Y", the state unchanged, and the instance usable as before.
pub(super) fn illegal_calls_from_the_table(subject: &Subject) -> Result<(), String> {
    let mut failures = Vec::new();
    for state in reachable(subject) {
        for row in TABLE
            .iter()
            .filter(|row| row.takes_instance && !row.allowed.contains(state))
        {
            let mut session = Session::in_state(subject, state)?;
            let got = call(&mut session, row.function, false)?;
            let line = format!("{}: illegal call in state {}", row.name, state);
            if got != Status::Error {
                failures.push(format!("{line}: returned {}", got.name()));
            }
            if !session.log.contains(&[&line]) {
                failures.push(format!(
                    "no log line \"{line}\"; log:\n{}",
                    session.log.dump()
                ));
            }
            match session.reported_state() {
                Ok(reported) if reported == state.name() => {}
                Ok(reported) => failures.push(format!("{line}: the state became {reported}")),
                Err(error) => failures.push(format!("{line}: {error}")),
            }
            if let Err(error) = continue_after_refusal(&mut session, state) {
                failures.push(format!(
                    "{line}: afterwards {error}; log:\n{}",
                    session.log.dump()
                ));
            }
        }
    }
    collect(failures)
}

/// Every call the table allows in every reachable state is not refused as illegal, and returns
/// what it should with benign arguments.
pub(super) fn allowed_calls_from_the_table(subject: &Subject) -> Result<(), String> {
    let mut failures = Vec::new();
    for state in reachable(subject) {
        for row in TABLE
            .iter()
            .filter(|row| row.takes_instance && row.allowed.contains(state))
        {
            let mut session = Session::in_state(subject, state)?;
            let got = call(&mut session, row.function, true)?;
            if session.log.contains(&["illegal call"]) {
                failures.push(format!(
                    "{} in state {state} was refused as illegal",
                    row.name
                ));
            }
            if let Some(expected) = expected_when_allowed(row.function) {
                if got != expected {
                    failures.push(format!(
                        "{} in state {state}: expected {}, got {}; log:\n{}",
                        row.name,
                        expected.name(),
                        got.name(),
                        session.log.dump()
                    ));
                }
            }
        }
    }
    collect(failures)
}
