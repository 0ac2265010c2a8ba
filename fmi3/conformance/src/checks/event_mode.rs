//! Event Mode: inputs set and outputs read in Event Mode (feedthrough, agreement with Step Mode,
//! fmi3UpdateDiscreteStates), and fmi3EnterEventMode only with eventModeUsed.

use model_description::{BaseType, Causality};

use super::harness::{ensure, feedthrough, refused};
#[cfg(doc)]
use super::instances::instantiate_refusals;
use crate::session::{expect, Session};
use crate::Subject;
use fmi3::state::State;
use fmi3::status::Status;

/// With Event Mode (an FMU with `hasEventMode`, instantiated with eventModeUsed): setting the
/// inputs and reading the outputs evaluates the model at the current time; the outputs with
/// feedthrough follow the inputs, the others do not; the evaluation agrees with Step Mode's
/// (the same inputs and state give the same outputs bit for bit); fmi3UpdateDiscreteStates
/// reports nothing to do; fmi3EnterStepMode and fmi3EnterEventMode go back and forth. Without
/// Event Mode: eventModeUsed is refused ([`instantiate_refusals`]) and so is fmi3EnterEventMode
/// ([`enter_event_mode_needs_event_mode_used`]).
pub(super) fn event_mode_feedthrough(subject: &Subject) -> Result<(), String> {
    if !subject.event_mode {
        return enter_event_mode_needs_event_mode_used(subject);
    }
    let inputs = subject.select(BaseType::Real, |v| {
        v.causality == Causality::Input && v.settable
    });
    let input_vrs: Vec<u32> = inputs.iter().map(|v| v.vr).collect();
    let outputs = subject.select(BaseType::Real, |v| v.causality.is_output());
    let output_vrs: Vec<u32> = outputs.iter().map(|v| v.vr).collect();
    ensure!(
        !inputs.is_empty() && outputs.iter().any(|v| feedthrough(v)),
        "an FMU with Event Mode but no input or no output with feedthrough: the check is void"
    );
    let x = |offset: f64| -> Vec<f64> {
        inputs
            .iter()
            .flat_map(|v| v.start.iter().copied())
            .enumerate()
            .map(|(j, start)| start + offset * (1.0 + 0.1 * j as f64))
            .collect()
    };
    let (x1, x2) = (x(1e-3), x(-2e-3));
    let mut session = Session::in_state(subject, State::EventMode)?;
    let evaluate = |session: &mut Session<'_>, values: &[f64]| -> Result<Vec<f64>, String> {
        expect(
            session.set_float64(&input_vrs, values),
            Status::Ok,
            "fmi3SetFloat64 of the inputs in Event Mode",
        )?;
        session
            .get_float64(&output_vrs)
            .map_err(|s| session.failed("fmi3GetFloat64 of the outputs in Event Mode", s))
    };
    let o1 = evaluate(&mut session, &x1)?;
    let o2 = evaluate(&mut session, &x2)?;
    let o3 = evaluate(&mut session, &x1)?;
    ensure!(
        o1.iter().zip(&o3).all(|(a, b)| a.to_bits() == b.to_bits()),
        "the same inputs gave other outputs in Event Mode"
    );
    let mut offset = 0;
    let mut changed = false;
    for output in &outputs {
        let n = output.elements();
        let same = o1[offset..offset + n]
            .iter()
            .zip(&o2[offset..offset + n])
            .all(|(a, b)| a.to_bits() == b.to_bits());
        if !feedthrough(output) && !same {
            return Err(format!(
                "{} has no feedthrough but changed with the inputs in Event Mode",
                output.name
            ));
        }
        changed |= feedthrough(output) && !same;
        offset += n;
    }
    ensure!(
        changed,
        "no output with feedthrough changed with the inputs in Event Mode"
    );
    let (got, flags, _) = session.update_discrete_states();
    expect(got, Status::Ok, "fmi3UpdateDiscreteStates")?;
    ensure!(
        flags == [false; 5],
        "fmi3UpdateDiscreteStates flags {flags:?}, expected all false"
    );
    expect(session.enter_step_mode(), Status::Ok, "fmi3EnterStepMode")?;
    ensure!(
        session.reported_state()? == State::StepMode,
        "fmi3EnterStepMode did not lead to Step Mode"
    );
    expect(session.step(), Status::Ok, "fmi3DoStep")?;
    expect(session.enter_event_mode(), Status::Ok, "fmi3EnterEventMode")?;
    ensure!(
        session.reported_state()? == State::EventMode,
        "fmi3EnterEventMode did not lead to Event Mode"
    );
    let in_event_mode = session
        .get_float64(&output_vrs)
        .map_err(|s| session.failed("fmi3GetFloat64 in Event Mode after a step", s))?;
    ensure!(
        session.get_float64(&[0]).ok() == Some(vec![subject.step_size]),
        "the time in Event Mode after a step is not h"
    );
    // Step Mode: the same inputs held over the same step, read after it.
    let mut step_mode = Session::in_state(subject, State::StepMode)?;
    expect(
        step_mode.set_float64(&input_vrs, &x1),
        Status::Ok,
        "fmi3SetFloat64 in Step Mode",
    )?;
    expect(step_mode.step(), Status::Ok, "fmi3DoStep in Step Mode")?;
    let in_step_mode = step_mode
        .get_float64(&output_vrs)
        .map_err(|s| step_mode.failed("fmi3GetFloat64 in Step Mode", s))?;
    ensure!(
        in_event_mode
            .iter()
            .zip(&in_step_mode)
            .all(|(a, b)| a.to_bits() == b.to_bits()),
        "the outputs after a step differ between Event Mode and Step Mode for the same inputs"
    );
    // A Set in Event Mode, then Step Mode: a Get is accepted (the evaluation was in Event Mode).
    expect(
        session.set_float64(&input_vrs, &x2),
        Status::Ok,
        "fmi3SetFloat64 in Event Mode",
    )?;
    expect(session.enter_step_mode(), Status::Ok, "fmi3EnterStepMode")?;
    ensure!(
        session.get_float64(&output_vrs).is_ok(),
        "a Get after a Set made in Event Mode was refused in Step Mode; log:\n{}",
        session.log.dump()
    );
    Ok(())
}

/// fmi3EnterEventMode in Step Mode of an instance instantiated with eventModeUsed = false:
/// refused naming eventModeUsed (FMI 3.0 section 4.2).
pub(super) fn enter_event_mode_needs_event_mode_used(subject: &Subject) -> Result<(), String> {
    let mut session = Session::in_state(subject, State::StepMode)?;
    session.log.clear();
    let got = session.enter_event_mode();
    refused(
        &mut session,
        got,
        "fmi3EnterEventMode",
        &["eventModeUsed"],
        "fmi3EnterEventMode without eventModeUsed",
    )
}
