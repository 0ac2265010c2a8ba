//! What the checks share: an early return with a message, the report of a check that tries
//! many cases, the states an instance can be brought to, a call of any function of the state
//! table with benign arguments, and how an instance goes on after a refused call.

use std::ptr;

use fmi_sys::fmi2 as sys;
use model_description::{Causality, Variability};

use crate::session::{expect, status, Session};
use crate::{Subject, VariableInfo};
use fmi2::state::{Function, State};
use fmi2::status::Status;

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

/// The states a subject's instances can be brought to.
pub(super) fn reachable(subject: &Subject) -> Vec<State> {
    let mut states = vec![
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::Terminated,
    ];
    if subject.provoke_failure.is_some() {
        states.push(State::Error);
    }
    if subject.provoke_panic.is_some() {
        states.push(State::Fatal);
    }
    states
}

/// Calls `function` on `c` with benign arguments (empty arrays, the given FMU state and blob).
/// `None` for functions without a status (fmi2FreeInstance) or without an instance.
pub(super) fn invoke(
    subject: &Subject,
    c: sys::fmi2Component,
    function: Function,
    time: f64,
    mut state: sys::fmi2FMUstate,
    blob: &[u8],
) -> Option<Status> {
    let api = &subject.api;
    let h = subject.step_size;
    // SAFETY: every array passed has the length passed (0 with NULL), every out-parameter is
    // a writable local, and `c` is NULL or a live handle (the caller's part).
    let result = unsafe {
        match function {
            Function::GetTypesPlatform | Function::GetVersion | Function::Instantiate => {
                return None
            }
            Function::FreeInstance => {
                (api.free_instance)(c);
                return None;
            }
            Function::SetDebugLogging => (api.set_debug_logging)(c, 0, 0, ptr::null()),
            Function::SetupExperiment => (api.setup_experiment)(c, 0, 0.0, time, 0, 0.0),
            Function::EnterInitializationMode => (api.enter_initialization_mode)(c),
            Function::ExitInitializationMode => (api.exit_initialization_mode)(c),
            Function::Terminate => (api.terminate)(c),
            Function::Reset => (api.reset)(c),
            Function::GetReal => (api.get_real)(c, ptr::null(), 0, ptr::null_mut()),
            Function::GetInteger => (api.get_integer)(c, ptr::null(), 0, ptr::null_mut()),
            Function::GetBoolean => (api.get_boolean)(c, ptr::null(), 0, ptr::null_mut()),
            Function::GetString => (api.get_string)(c, ptr::null(), 0, ptr::null_mut()),
            Function::SetReal => (api.set_real)(c, ptr::null(), 0, ptr::null()),
            Function::SetInteger => (api.set_integer)(c, ptr::null(), 0, ptr::null()),
            Function::SetBoolean => (api.set_boolean)(c, ptr::null(), 0, ptr::null()),
            Function::SetString => (api.set_string)(c, ptr::null(), 0, ptr::null()),
            Function::GetFMUstate => {
                let mut new_state = ptr::null_mut();
                (api.get_fmu_state)(c, &mut new_state)
            }
            Function::SetFMUstate => (api.set_fmu_state)(c, state),
            Function::FreeFMUstate => (api.free_fmu_state)(c, &mut state),
            Function::SerializedFMUstateSize => {
                let mut size = 0;
                (api.serialized_fmu_state_size)(c, state, &mut size)
            }
            Function::SerializeFMUstate => {
                let mut buffer = vec![0u8; blob.len()];
                (api.serialize_fmu_state)(c, state, buffer.as_mut_ptr().cast(), buffer.len())
            }
            Function::DeSerializeFMUstate => {
                let mut new_state = ptr::null_mut();
                (api.deserialize_fmu_state)(c, blob.as_ptr().cast(), blob.len(), &mut new_state)
            }
            Function::GetDirectionalDerivative => (api.get_directional_derivative)(
                c,
                ptr::null(),
                0,
                ptr::null(),
                0,
                ptr::null(),
                ptr::null_mut(),
            ),
            Function::SetRealInputDerivatives => {
                (api.set_real_input_derivatives)(c, ptr::null(), 0, ptr::null(), ptr::null())
            }
            Function::GetRealOutputDerivatives => {
                (api.get_real_output_derivatives)(c, ptr::null(), 0, ptr::null(), ptr::null_mut())
            }
            Function::DoStep => (api.do_step)(c, time, h, 0),
            Function::CancelStep => (api.cancel_step)(c),
            Function::GetStatus => {
                let mut value = 0;
                (api.get_status)(c, sys::fmi2StatusKind_fmi2DoStepStatus, &mut value)
            }
            Function::GetRealStatus => {
                let mut value = 0.0;
                (api.get_real_status)(c, sys::fmi2StatusKind_fmi2LastSuccessfulTime, &mut value)
            }
            Function::GetIntegerStatus => {
                let mut value = 0;
                (api.get_integer_status)(c, sys::fmi2StatusKind_fmi2DoStepStatus, &mut value)
            }
            Function::GetBooleanStatus => {
                let mut value = 0;
                (api.get_boolean_status)(c, sys::fmi2StatusKind_fmi2Terminated, &mut value)
            }
            Function::GetStringStatus => {
                let mut value = ptr::null();
                (api.get_string_status)(c, sys::fmi2StatusKind_fmi2PendingStatus, &mut value)
            }
        }
    };
    Some(status(result))
}

fn needs_fmu_state(function: Function) -> bool {
    matches!(
        function,
        Function::SetFMUstate
            | Function::FreeFMUstate
            | Function::SerializedFMUstateSize
            | Function::SerializeFMUstate
            | Function::DeSerializeFMUstate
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
    invoke(
        session.subject,
        session.c,
        function,
        session.time,
        state,
        &blob,
    )
    .ok_or_else(|| format!("{function} takes no instance"))
}

/// The status each function returns when its call is allowed (with the benign arguments).
pub(super) fn expected_when_allowed(function: Function) -> Option<Status> {
    match function {
        Function::GetDirectionalDerivative
        | Function::SetRealInputDerivatives
        | Function::GetRealOutputDerivatives
        | Function::GetIntegerStatus => Some(Status::Error),
        Function::GetStatus | Function::GetStringStatus => Some(Status::Discard),
        Function::CancelStep => None,
        _ => Some(Status::Ok),
    }
}

/// After a refused call in `state`, the instance goes on as that state allows (a refusal must
/// leave it as usable as it was).
pub(super) fn continue_after_refusal(
    session: &mut Session<'_>,
    state: State,
) -> Result<(), String> {
    match state {
        State::Instantiated => {
            session.drive_to(State::StepComplete)?;
            expect(
                session.step(),
                Status::Ok,
                "fmi2DoStep after the refused call",
            )
        }
        State::InitializationMode => {
            expect(
                session.exit_initialization(),
                Status::Ok,
                "fmi2ExitInitializationMode",
            )?;
            expect(
                session.step(),
                Status::Ok,
                "fmi2DoStep after the refused call",
            )
        }
        State::StepComplete => expect(
            session.step(),
            Status::Ok,
            "fmi2DoStep after the refused call",
        ),
        State::Terminated | State::Error => expect(
            session.reset(),
            Status::Ok,
            "fmi2Reset after the refused call",
        ),
        _ => {
            session.free();
            Ok(())
        }
    }
}

/// `variable` may be set in `state` (FMI 2.0 section 4.2.4): outputs never, fixed parameters
/// before initialization ends, tunable parameters and inputs also in StepComplete.
pub(super) fn settable_now(variable: &VariableInfo, state: State) -> bool {
    variable.settable
        && match variable.causality {
            Causality::Output(_) => false,
            Causality::Input => true,
            Causality::Parameter => {
                state != State::StepComplete || variable.variability == Variability::Tunable
            }
        }
}
