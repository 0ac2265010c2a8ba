//! Values and their rules: `time` as value reference 0, non-finite values, the rules of the
//! variables, what may be set by causality, variability and state, and a Get after a Set in
//! Step Mode.

use model_description::{BaseType, Causality, Rule};

use super::harness::{collect, ensure, feedthrough, refused, settable_now, Call, Restorer};
use crate::session::{expect, Session};
use crate::{Subject, VariableInfo};
use fmi3::state::State;
use fmi3::status::Status;

/// `time` is value reference 0: fmi3GetFloat64 gives the instance's time (startTime in
/// Initialization Mode, point + h after a step, in every state that allows a Get); setting it,
/// and reading it as another type, is refused.
pub(super) fn time_is_value_reference_0(subject: &Subject) -> Result<(), String> {
    let mut failures = Vec::new();
    let mut session = Session::new(subject)?;
    expect(
        session.enter_initialization(0.25, None),
        Status::Ok,
        "fmi3EnterInitializationMode(0.25)",
    )?;
    match session.get_float64(&[0]) {
        Ok(t) if t == [0.25] => {}
        other => failures.push(format!("time in Initialization Mode: {other:?}, not 0.25")),
    }
    expect(
        session.exit_initialization(),
        Status::Ok,
        "fmi3ExitInitializationMode",
    )?;
    session.run(3, 0)?;
    let point = session.time;
    let h = subject.step_size * 0.75;
    expect(session.step_by(h), Status::Ok, "fmi3DoStep")?;
    match session.get_float64(&[0]) {
        Ok(t) if t[0].to_bits() == (point + h).to_bits() => {}
        other => failures.push(format!("time after a step: {other:?}, not {}", point + h)),
    }
    // Mixed with variables, wherever it stands.
    let reals = subject.vrs(BaseType::Real, |_| true);
    if let Some(&first) = reals.first() {
        let n = subject.elements_of(&[first, 0]);
        match session.get_float64_n(&[first, 0], n) {
            Ok(values) if values[n - 1] == point + h => {}
            other => failures.push(format!("[{first}, 0]: {other:?}")),
        }
    }
    let restorer = Restorer::take(&mut session)?;
    let refusals: [(&str, &[&str], Call); 3] = [
        ("fmi3SetFloat64", &["time", "independent"], |s| {
            let t = s.time;
            s.set_float64(&[0], &[t])
        }),
        ("fmi3GetInt64", &["value reference 0", "Float64"], |s| {
            s.get_int64_n(&[0], 1).err().unwrap_or(Status::Ok)
        }),
        ("fmi3GetBoolean", &["value reference 0", "Float64"], |s| {
            s.get_boolean_bytes_n(&[0], 1).err().unwrap_or(Status::Ok)
        }),
    ];
    for (function, needles, make) in refusals {
        session.log.clear();
        let got = make(&mut session);
        if let Err(error) = refused(
            &mut session,
            got,
            function,
            needles,
            &format!("{function}(0)"),
        ) {
            failures.push(error);
        }
        // Terminated: time is still readable, and unchanged.
        match session.get_float64(&[0]) {
            Ok(t) if t == [point + h] => {}
            other => failures.push(format!("time in Terminated: {other:?}")),
        }
        restorer.restore(&mut session)?;
    }
    expect(session.terminate(), Status::Ok, "fmi3Terminate")?;
    match session.get_float64(&[0]) {
        Ok(t) if t == [point + h] => {}
        other => failures.push(format!("time after fmi3Terminate: {other:?}")),
    }
    collect(failures)
}

/// The states in which values are set in the checks of the rules.
fn set_states(subject: &Subject) -> Vec<(State, bool)> {
    let mut states = vec![
        (State::Instantiated, false),
        (State::InitializationMode, false),
        (State::StepMode, false),
    ];
    if subject.event_mode {
        states.push((State::EventMode, true));
    }
    states
}

/// The value a fresh instance holds in `state` for `variable` (its start, before any set).
fn values_with(variable: &VariableInfo, element: usize, value: f64) -> Vec<f64> {
    let mut values = variable.start.clone();
    values[element] = value;
    values
}

/// NaN and ±inf are refused for every element of every Float64 that may be set, naming the
/// element and the value; nothing is applied.
pub(super) fn non_finite_values_refused(subject: &Subject) -> Result<(), String> {
    let mut failures = Vec::new();
    for (state, event_mode_used) in set_states(subject) {
        if state == State::Instantiated {
            continue;
        }
        let mut session = Session::in_state_with(subject, state, event_mode_used)?;
        let restorer = Restorer::take(&mut session)?;
        for variable in subject.select(BaseType::Real, |v| settable_now(v, state)) {
            let before = session
                .get_value(variable)
                .map_err(|s| format!("reading {} in {state}: {}", variable.name, s.name()))?;
            for element in 0..variable.elements() {
                for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                    let mut values = before.clone();
                    values[element] = bad;
                    session.log.clear();
                    let got = session.set_float64(&[variable.vr], &values);
                    let element_name = &variable.element_names[element];
                    let what = format!("{element_name} = {bad} in {state}");
                    if let Err(error) = refused(
                        &mut session,
                        got,
                        "fmi3SetFloat64",
                        &[element_name, &format!("= {bad}")],
                        &what,
                    ) {
                        failures.push(error);
                    }
                    match session.get_value(variable) {
                        Ok(now)
                            if now
                                .iter()
                                .zip(&before)
                                .all(|(a, b)| a.to_bits() == b.to_bits()) => {}
                        other => failures.push(format!("{what}: refused, but now {other:?}")),
                    }
                    restorer.restore(&mut session)?;
                }
            }
        }
    }
    collect(failures)
}

/// Values that break a variable's rule are refused, naming the element, the value and the rule
/// (every rule of the table: > 0, >= 0, |x| < bound, [min, max], integer ranges, enumeration
/// items, Boolean bytes).
pub(super) fn value_rules(subject: &Subject) -> Result<(), String> {
    let mut failures = Vec::new();
    let mut session = Session::in_state(subject, State::InitializationMode)?;
    let restorer = Restorer::take(&mut session)?;
    for variable in subject
        .variables
        .iter()
        .filter(|v| settable_now(v, State::InitializationMode))
    {
        for element in 0..variable.elements() {
            let bad: Vec<f64> = match variable.base {
                BaseType::Real => match variable.rules[element] {
                    Rule::Positive => vec![0.0, -1.0, -0.0],
                    Rule::NonNegative => vec![-1.0, -f64::MIN_POSITIVE],
                    Rule::AbsBelow { bound, .. } => vec![bound, -bound, 2.0 * bound],
                    Rule::Within { min, max } => {
                        vec![min - min.abs().max(1.0), max + max.abs().max(1.0)]
                    }
                    Rule::Finite => vec![],
                },
                BaseType::Integer => [
                    variable.range.0.checked_sub(1),
                    variable.range.1.checked_add(1),
                ]
                .into_iter()
                .flatten()
                .map(|v| v as f64)
                .collect(),
                BaseType::Boolean => vec![2.0, 255.0],
            };
            for value in bad {
                let element_name = &variable.element_names[element];
                session.log.clear();
                let (got, shown) = match variable.base {
                    BaseType::Real => (
                        session.set_float64(&[variable.vr], &values_with(variable, element, value)),
                        format!("{value}"),
                    ),
                    BaseType::Integer => {
                        let ints: Vec<i64> = values_with(variable, element, value)
                            .iter()
                            .map(|&v| v as i64)
                            .collect();
                        (
                            session.set_int64(&[variable.vr], &ints),
                            format!("{}", value as i64),
                        )
                    }
                    BaseType::Boolean => {
                        let bytes: Vec<u8> = values_with(variable, element, value)
                            .iter()
                            .map(|&v| v as u8)
                            .collect();
                        (
                            session.set_boolean_bytes(&[variable.vr], &bytes),
                            format!("{}", value as u8),
                        )
                    }
                };
                let mut needles = vec![element_name.clone(), format!("= {shown}")];
                if variable.base == BaseType::Real {
                    needles.extend(variable.rules[element].violation(element_name, value));
                }
                let needles: Vec<&str> = needles.iter().map(String::as_str).collect();
                let function = match variable.base {
                    BaseType::Real => "fmi3SetFloat64",
                    BaseType::Integer => "fmi3SetInt64",
                    BaseType::Boolean => "fmi3SetBoolean",
                };
                let what = format!("{element_name} = {shown}");
                if let Err(error) = refused(&mut session, got, function, &needles, &what) {
                    failures.push(error);
                }
                match session.get_value(variable) {
                    Ok(now) if now == variable.start => {}
                    other => failures.push(format!("{what}: refused, but now {other:?}")),
                }
                restorer.restore(&mut session)?;
            }
        }
    }
    collect(failures)
}

/// Which variables may be set in which state (FMI 3.0 section 2.2.4): outputs never, fixed
/// parameters in Instantiated and Initialization Mode, tunable parameters and inputs also in
/// Step Mode and Event Mode; a refusal names the variable.
pub(super) fn set_rules_by_causality_and_variability(subject: &Subject) -> Result<(), String> {
    let mut failures = Vec::new();
    for (state, event_mode_used) in set_states(subject) {
        let mut session = Session::in_state_with(subject, state, event_mode_used)?;
        let restorer = Restorer::take(&mut session)?;
        for variable in subject
            .variables
            .iter()
            .filter(|v| v.settable || v.causality.is_output())
        {
            session.log.clear();
            let got = session.set_value(variable, &variable.start);
            let what = format!(
                "{} ({}, {}) in {state}",
                variable.name,
                variable.causality.name(),
                variable.variability.name()
            );
            if settable_now(variable, state) {
                if got != Status::Ok {
                    failures.push(format!("{what} refused; log:\n{}", session.log.dump()));
                    restorer.restore(&mut session)?;
                }
            } else {
                let function = match variable.base {
                    BaseType::Real => "fmi3SetFloat64",
                    BaseType::Integer => "fmi3SetInt64",
                    BaseType::Boolean => "fmi3SetBoolean",
                };
                if let Err(error) = refused(&mut session, got, function, &[&variable.name], &what) {
                    failures.push(error);
                }
                restorer.restore(&mut session)?;
            }
        }
    }
    collect(failures)
}

/// FMI 3.0 section 4.2.1: in Step Mode a Get after a Set without fmi3DoStep in between is not
/// allowed. The runtime refuses it where the values read could differ from those before the
/// Set (docs/fmi3.md): after a parameter was set, whatever is read; after an input was set, a
/// read of an output with direct feedthrough (a message that points to Event Mode when the FMU
/// has it). What the Set cannot change is read as before it. After fmi3DoStep every Get is
/// accepted, and a Set that names nothing does not count.
pub(super) fn get_after_set_in_step_mode(subject: &Subject) -> Result<(), String> {
    let mut failures = Vec::new();
    let settable = subject
        .variables
        .iter()
        .filter(|v| settable_now(v, State::StepMode))
        .collect::<Vec<_>>();
    ensure!(
        !settable.is_empty(),
        "the FMU has nothing to set in Step Mode: the check is void"
    );
    let mut session = Session::in_state(subject, State::StepMode)?;
    session.run(2, 0)?;
    let restorer = Restorer::take(&mut session)?;
    let through = subject.vrs(BaseType::Real, feedthrough);
    let state_outputs = subject.vrs(BaseType::Real, |v| {
        v.causality.is_output() && !feedthrough(v)
    });
    let parameter = subject
        .vrs(BaseType::Real, |v| v.causality == Causality::Parameter)
        .first()
        .copied();
    let reads = [
        ("an output with feedthrough", through),
        ("an output without feedthrough", state_outputs),
        ("time", vec![0]),
    ]
    .into_iter()
    .chain(parameter.map(|p| ("a parameter", vec![p])))
    .filter(|(_, vrs)| !vrs.is_empty())
    .collect::<Vec<_>>();
    for variable in &settable {
        for (read, vrs) in &reads {
            let after_parameter = variable.causality == Causality::Parameter;
            let may_differ = after_parameter || *read == "an output with feedthrough";
            let before = session
                .get_float64(vrs)
                .map_err(|status| session.failed(&format!("fmi3GetFloat64 of {read}"), status))?;
            session.log.clear();
            expect(
                session.set_value(variable, &variable.start),
                Status::Ok,
                &format!("setting {} in Step Mode", variable.name),
            )?;
            let what = format!("fmi3GetFloat64 of {read} after setting {}", variable.name);
            match session.get_float64(vrs) {
                Err(got) if may_differ => {
                    let advice: &[&str] = if !after_parameter && subject.event_mode {
                        &["Event Mode", "fmi3DoStep"]
                    } else {
                        &["fmi3DoStep"]
                    };
                    if let Err(error) = refused(&mut session, got, "fmi3GetFloat64", advice, &what)
                    {
                        failures.push(error);
                    }
                }
                Ok(values) if may_differ => failures.push(format!(
                    "{what} was accepted ({values:?}): the values could differ from those of the \
                     last communication point"
                )),
                Ok(values) if values != before => failures.push(format!(
                    "{what} changed the values read: {before:?} before the Set, {values:?} after"
                )),
                Ok(_) => {}
                Err(status) => failures.push(format!(
                    "{what} was refused ({}), but the Set cannot change it; log:\n{}",
                    status.name(),
                    session.log.dump()
                )),
            }
            restorer.restore(&mut session)?;
            // After a step, the same Get is accepted.
            expect(
                session.set_value(variable, &variable.start),
                Status::Ok,
                "set",
            )?;
            expect(session.step(), Status::Ok, "fmi3DoStep after the set")?;
            if let Err(status) = session.get_float64(vrs) {
                failures.push(format!(
                    "fmi3GetFloat64 of {read} after set + fmi3DoStep: {}; log:\n{}",
                    status.name(),
                    session.log.dump()
                ));
            }
            restorer.restore(&mut session)?;
        }
    }
    // A Set of nothing sets nothing: a Get afterwards is accepted.
    let outputs = subject.vrs(BaseType::Real, |v| v.causality.is_output());
    expect(session.set_float64(&[], &[]), Status::Ok, "an empty set")?;
    if session.get_float64(&outputs).is_err() {
        failures.push(format!(
            "a Get after an empty Set was refused; log:\n{}",
            session.log.dump()
        ));
    }
    collect(failures)
}

/// The refusal of a Get after a Set in Step Mode is part of the instance's state: an FMU state
/// taken after the Set (before any fmi3DoStep) and set again, directly or through its
/// serialized form, still refuses the Get. Otherwise fmi3Get would evaluate the outputs with
/// the inputs just set, in Step Mode: the feedthrough docs/fmi3.md says Step Mode never gives.
pub(super) fn get_after_set_survives_fmu_states(subject: &Subject) -> Result<(), String> {
    let inputs = subject.select(BaseType::Real, |v| {
        v.causality == Causality::Input && v.settable
    });
    // Only these are refused after an input was set (get_after_set_in_step_mode).
    let outputs = subject.vrs(BaseType::Real, feedthrough);
    let (Some(input), false) = (inputs.first(), outputs.is_empty()) else {
        return Ok(());
    };
    let Some(other) = input.other_values() else {
        return Ok(());
    };
    let mut failures = Vec::new();
    for through_blob in [false, true] {
        let mut session = Session::in_state(subject, State::StepMode)?;
        session.run(2, 0)?;
        expect(
            session.set_value(input, &other),
            Status::Ok,
            &format!("setting {} in Step Mode", input.name),
        )?;
        let mut state = session.take_fmu_state()?;
        if through_blob {
            let blob = session.serialize(state)?;
            expect(
                session.deserialize(&blob, &mut state),
                Status::Ok,
                "fmi3DeserializeFMUState",
            )?;
        }
        expect(
            session.set_fmu_state(state),
            Status::Ok,
            "fmi3SetFMUState of the state taken after the Set",
        )?;
        let how = if through_blob {
            "serialized, deserialized and set"
        } else {
            "set"
        };
        session.log.clear();
        match session.get_float64(&outputs) {
            Err(Status::Error) => {}
            Err(other) => failures.push(format!("{how}: the Get returned {}", other.name())),
            Ok(values) => failures.push(format!(
                "after fmi3SetFMUState of a state taken after setting {} in Step Mode ({how}), \
                 fmi3GetFloat64 of the outputs was accepted (the Set since the last fmi3DoStep \
                 was forgotten; an output with feedthrough is then evaluated with the input just \
                 set): {values:?}",
                input.name
            )),
        }
    }
    collect(failures)
}
