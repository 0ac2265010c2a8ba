//! Values and their rules: what may be set (by value, causality, variability and state), and
//! outputs that are up to date when read.

use model_description::{BaseType, Rule};

use super::harness::{collect, ensure, settable_now};
use crate::session::{expect, Session};
use crate::{Subject, VariableInfo};
use fmi2::state::State;
use fmi2::status::Status;

/// NaN and ±inf are refused for every settable Real, naming the variable; its value stays.
pub(super) fn non_finite_values_refused(subject: &Subject) -> Result<(), String> {
    let mut failures = Vec::new();
    for state in [State::InitializationMode, State::StepComplete] {
        let mut session = Session::in_state(subject, state)?;
        for variable in subject
            .variables
            .iter()
            .filter(|v| v.base == BaseType::Real && settable_now(v, state))
        {
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                session.log.clear();
                let got = session.set_reals(&[variable.vr], &[bad]);
                if got != Status::Error {
                    failures.push(format!(
                        "{} = {bad} in {state}: {}",
                        variable.name,
                        got.name()
                    ));
                }
                if !session.log.contains(&[&variable.name, &format!("{bad}")]) {
                    failures.push(format!(
                        "{} = {bad} in {state}: no log line naming the variable and value; log:\n{}",
                        variable.name,
                        session.log.dump()
                    ));
                }
                match session.get_value(variable) {
                    Ok(value) if value.to_bits() == variable.start.to_bits() => {}
                    other => failures.push(format!(
                        "{} = {bad} refused but the value is now {other:?}",
                        variable.name
                    )),
                }
            }
        }
    }
    collect(failures)
}

/// Values that break a variable's rule are refused, naming variable, value and rule.
pub(super) fn value_rules(subject: &Subject) -> Result<(), String> {
    let mut failures = Vec::new();
    let mut session = Session::in_state(subject, State::InitializationMode)?;
    for variable in subject
        .variables
        .iter()
        .filter(|v| settable_now(v, State::InitializationMode))
    {
        let bad: Vec<f64> = match (variable.base, variable.rule) {
            (BaseType::Real, Rule::Positive) => vec![0.0, -1.0],
            (BaseType::Real, Rule::NonNegative) => vec![-1.0, -f64::MIN_POSITIVE],
            (BaseType::Real, Rule::AbsBelow { bound, .. }) => vec![bound, -bound, 2.0 * bound],
            (BaseType::Real, Rule::Within { min, max }) => {
                vec![min - min.abs().max(1.0), max + max.abs().max(1.0)]
            }
            (BaseType::Real, Rule::Finite) => vec![],
            (BaseType::Integer, _) => [
                variable.range.0.checked_sub(1),
                variable.range.1.checked_add(1),
            ]
            .into_iter()
            .flatten()
            .map(f64::from)
            .collect(),
            (BaseType::Boolean, _) => vec![2.0, -1.0],
        };
        for value in bad {
            session.log.clear();
            let got = match variable.base {
                BaseType::Real => session.set_reals(&[variable.vr], &[value]),
                BaseType::Integer => session.set_integers(&[variable.vr], &[value as i32]),
                BaseType::Boolean => session.set_booleans(&[variable.vr], &[value as i32]),
            };
            let shown = match variable.base {
                BaseType::Real => format!("{value}"),
                _ => format!("{}", value as i32),
            };
            let mut needles = vec![variable.name.clone(), shown.clone()];
            if variable.base == BaseType::Real {
                needles.extend(variable.rule.violation(&variable.name, value));
            }
            let needles: Vec<&str> = needles.iter().map(String::as_str).collect();
            if got != Status::Error || !session.log.contains(&needles) {
                failures.push(format!(
                    "{} = {shown}: {}; expected fmi2Error and a line with {needles:?}; log:\n{}",
                    variable.name,
                    got.name(),
                    session.log.dump()
                ));
            }
            match session.get_value(variable) {
                Ok(now) if now.to_bits() == variable.start.to_bits() => {}
                other => failures.push(format!(
                    "{} = {shown} refused but the value is {other:?}",
                    variable.name
                )),
            }
        }
    }
    collect(failures)
}

/// Which variables may be set in which state (FMI 2.0 section 4.2.4): outputs never, fixed
/// parameters before initialization ends, tunable parameters and inputs also in StepComplete.
pub(super) fn set_rules_by_causality_and_variability(subject: &Subject) -> Result<(), String> {
    let mut failures = Vec::new();
    for state in [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
    ] {
        let mut session = Session::in_state(subject, state)?;
        for variable in subject
            .variables
            .iter()
            .filter(|v| v.settable || v.causality.is_output())
        {
            session.log.clear();
            let got = session.set_value(variable, variable.start);
            let allowed = settable_now(variable, state);
            if allowed && got != Status::Ok {
                failures.push(format!(
                    "{} ({:?}, {:?}) refused in {state}; log:\n{}",
                    variable.name,
                    variable.causality,
                    variable.variability,
                    session.log.dump()
                ));
            }
            if !allowed && (got != Status::Error || !session.log.contains(&[&variable.name])) {
                failures.push(format!(
                    "{} ({:?}, {:?}) in {state}: {} (expected fmi2Error naming it); log:\n{}",
                    variable.name,
                    variable.causality,
                    variable.variability,
                    got.name(),
                    session.log.dump()
                ));
            }
        }
    }
    collect(failures)
}

/// Outputs read after a step are those of the new state: forcing a recomputation (setting
/// every input and tunable parameter to the value it has) changes no value.
pub(super) fn outputs_are_up_to_date(subject: &Subject) -> Result<(), String> {
    let touch: Vec<&VariableInfo> = subject
        .variables
        .iter()
        .filter(|v| settable_now(v, State::StepComplete))
        .collect();
    ensure!(
        !touch.is_empty(),
        "the FMU has no input or tunable parameter to touch"
    );
    let mut session = Session::in_state(subject, State::StepComplete)?;
    for k in 0..subject.steps {
        session.apply_inputs(k, 0)?;
        expect(session.step(), Status::Ok, "fmi2DoStep")?;
        let read = session.snapshot()?;
        for variable in &touch {
            let value = session
                .get_value(variable)
                .map_err(|s| format!("getting {}: {}", variable.name, s.name()))?;
            expect(
                session.set_value(variable, value),
                Status::Ok,
                &format!("setting {}", variable.name),
            )?;
        }
        ensure!(
            session.snapshot()? == read,
            "after step {k}, recomputing the outputs changed them: they were stale"
        );
    }
    Ok(())
}
