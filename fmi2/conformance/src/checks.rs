//! The checks of the suite. Each takes the subject, creates its own instances, and returns
//! `Err` with what went wrong (and the FMU's log when it helps).

use std::ffi::{c_char, CStr, CString};
use std::ptr;

use fmi_sys::fmi2 as sys;
use model_description::{BaseType, Causality, Rule, Variability};

use super::recorder::LogRecorder;
use super::session::{expect, status, Session};
use super::{Check, Subject, VariableInfo};
use fmi2::state::{Function, State, TABLE};
use fmi2::status::Status;
use fmu_runtime::fmu_state;

/// Every check, by name.
pub const CHECKS: &[(&str, Check)] = &[
    ("version_and_platform", version_and_platform),
    ("instantiate_refusals", instantiate_refusals),
    ("illegal_calls_from_the_table", illegal_calls_from_the_table),
    ("allowed_calls_from_the_table", allowed_calls_from_the_table),
    ("null_arguments", null_arguments),
    (
        "empty_arrays_with_null_pointers",
        empty_arrays_with_null_pointers,
    ),
    ("unknown_value_references", unknown_value_references),
    ("non_finite_values_refused", non_finite_values_refused),
    ("value_rules", value_rules),
    (
        "set_rules_by_causality_and_variability",
        set_rules_by_causality_and_variability,
    ),
    (
        "reset_restores_a_fresh_instance",
        reset_restores_a_fresh_instance,
    ),
    ("fmu_state_round_trip", fmu_state_round_trip),
    ("fmu_state_overwrite_and_free", fmu_state_overwrite_and_free),
    ("serialized_state_round_trip", serialized_state_round_trip),
    (
        "bad_serialized_states_refused",
        bad_serialized_states_refused,
    ),
    (
        "foreign_fmu_state_pointers_refused",
        foreign_fmu_state_pointers_refused,
    ),
    ("outputs_are_up_to_date", outputs_are_up_to_date),
    ("two_instances_interleaved", two_instances_interleaved),
    ("instances_in_threads", instances_in_threads),
    ("do_step_time_rule", do_step_time_rule),
    ("setup_experiment_rule", setup_experiment_rule),
    ("debug_logging", debug_logging),
    (
        "percent_escaping_and_callback_arguments",
        percent_escaping_and_callback_arguments,
    ),
    ("status_functions", status_functions),
    (
        "unsupported_functions_name_their_flag",
        unsupported_functions_name_their_flag,
    ),
    (
        "failed_computation_enters_error_state",
        failed_computation_enters_error_state,
    ),
    ("panic_is_fatal_and_contained", panic_is_fatal_and_contained),
];

macro_rules! ensure {
    ($condition:expr, $($message:tt)+) => {
        if !$condition {
            return Err(format!($($message)+));
        }
    };
}

/// Joins the failures of a check that tries many cases.
fn collect(failures: Vec<String>) -> Result<(), String> {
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
fn reachable(subject: &Subject) -> Vec<State> {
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
fn invoke(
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
fn call(session: &mut Session<'_>, function: Function, prepare: bool) -> Result<Status, String> {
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
fn expected_when_allowed(function: Function) -> Option<Status> {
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

/// After a refused call in `state`, the instance goes on as that state allows.
fn carry_on(session: &mut Session<'_>, state: State) -> Result<(), String> {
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

// ---- checks --------------------------------------------------------------------------------

/// fmi2GetVersion is "2.0" and fmi2GetTypesPlatform "default".
pub fn version_and_platform(subject: &Subject) -> Result<(), String> {
    // SAFETY: both return static NUL-terminated strings.
    let (version, platform) = unsafe {
        (
            CStr::from_ptr((subject.api.get_version)()).to_owned(),
            CStr::from_ptr((subject.api.get_types_platform)()).to_owned(),
        )
    };
    ensure!(version.as_bytes() == b"2.0", "fmi2GetVersion = {version:?}");
    ensure!(
        platform.as_bytes() == b"default",
        "fmi2GetTypesPlatform = {platform:?}"
    );
    Ok(())
}

/// What fmi2Instantiate refuses (NULL, logged when there is a logger) and accepts.
pub fn instantiate_refusals(subject: &Subject) -> Result<(), String> {
    let recorder = LogRecorder::new();
    let guid = CString::new(subject.guid.as_str()).map_err(|e| e.to_string())?;
    let instantiate = |name: *const c_char,
                       fmu_type: sys::fmi2Type,
                       guid: *const c_char,
                       resources: *const c_char,
                       functions: *const sys::fmi2CallbackFunctions,
                       flags: i32| {
        // SAFETY: every pointer is NULL or a valid NUL-terminated string / callbacks struct.
        unsafe {
            (subject.api.instantiate)(name, fmu_type, guid, resources, functions, flags, flags)
        }
    };
    let free = |c: sys::fmi2Component| {
        // SAFETY: a live handle, freed once.
        unsafe { (subject.api.free_instance)(c) }
    };
    let name = c"refusals".as_ptr();
    let cs = sys::fmi2Type_fmi2CoSimulation;
    let mut failures = Vec::new();

    for (what, resources, flags) in [
        ("a resource location", c"file:///tmp/resources".as_ptr(), 0),
        ("a NULL resource location", ptr::null(), 0),
        ("an empty resource location", c"".as_ptr(), 0),
        ("visible and loggingOn", ptr::null(), 1),
    ] {
        let c = instantiate(
            name,
            cs,
            guid.as_ptr(),
            resources,
            recorder.callbacks(),
            flags,
        );
        if c.is_null() {
            failures.push(format!("refused {what}; log:\n{}", recorder.dump()));
        } else {
            free(c);
        }
    }

    let cases: [(&str, *const c_char, sys::fmi2Type, *const c_char, &str); 6] = [
        (
            "NULL instanceName",
            ptr::null(),
            cs,
            guid.as_ptr(),
            "instanceName",
        ),
        ("NULL fmuGUID", name, cs, ptr::null(), "fmuGUID"),
        (
            "a wrong fmuGUID",
            name,
            cs,
            c"{00000000-0000-0000-0000-000000000000}".as_ptr(),
            "{00000000-0000-0000-0000-000000000000}",
        ),
        ("an empty fmuGUID", name, cs, c"".as_ptr(), "fmuGUID"),
        (
            "fmi2ModelExchange",
            name,
            sys::fmi2Type_fmi2ModelExchange,
            guid.as_ptr(),
            "fmuType",
        ),
        ("fmuType 7", name, 7, guid.as_ptr(), "fmuType"),
    ];
    for (what, instance_name, fmu_type, fmu_guid, needle) in cases {
        recorder.clear();
        let c = instantiate(
            instance_name,
            fmu_type,
            fmu_guid,
            ptr::null(),
            recorder.callbacks(),
            0,
        );
        if !c.is_null() {
            free(c);
            failures.push(format!("accepted {what}"));
            continue;
        }
        let entries = recorder.entries();
        let logged = entries.iter().any(|e| {
            e.status == Some(Status::Error)
                && e.text().contains("fmi2Instantiate")
                && e.text().contains(needle)
        });
        if !logged {
            failures.push(format!(
                "refused {what} without a log line naming fmi2Instantiate and {needle:?}; log:\n{}",
                recorder.dump()
            ));
        }
        if instance_name.is_null() && entries.iter().any(|e| e.instance_name.is_none()) {
            failures.push("logged a NULL instanceName to the logger".into());
        }
    }

    // No functions, or no logger: NULL, nothing to log through.
    if !instantiate(name, cs, guid.as_ptr(), ptr::null(), ptr::null(), 0).is_null() {
        failures.push("accepted NULL functions".into());
    }
    let no_logger = sys::fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: recorder.environment(),
    };
    if !instantiate(name, cs, guid.as_ptr(), ptr::null(), &no_logger, 0).is_null() {
        failures.push("accepted a NULL logger".into());
    }
    failures.extend(recorder.delivery_problems());
    collect(failures)
}

/// Every call the table forbids in every reachable state: fmi2Error, the line "fmi2X: illegal
/// call in state Y", the state unchanged, and the instance usable as before.
pub fn illegal_calls_from_the_table(subject: &Subject) -> Result<(), String> {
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

/// Every call the table allows in every reachable state is not refused as illegal, and returns
/// what it should with benign arguments.
pub fn allowed_calls_from_the_table(subject: &Subject) -> Result<(), String> {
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

/// NULL for every pointer argument: fmi2Error, logged, nothing broken.
pub fn null_arguments(subject: &Subject) -> Result<(), String> {
    let mut failures = Vec::new();
    // A NULL instance (and one that is not an instance): fmi2Error, no crash.
    let mut not_an_instance = [0u64; 64];
    for c in [ptr::null_mut(), not_an_instance.as_mut_ptr().cast()] {
        for row in TABLE.iter().filter(|row| row.takes_instance) {
            if let Some(got) = invoke(subject, c, row.function, 0.0, ptr::null_mut(), &[]) {
                if got != Status::Error {
                    failures.push(format!("{} on {c:p}: {}", row.name, got.name()));
                }
            }
        }
    }
    // SAFETY: NULL is ignored by fmi2FreeInstance.
    unsafe { (subject.api.free_instance)(ptr::null_mut()) };

    let mut session = Session::in_state(subject, State::StepComplete)?;
    let c = session.c;
    let api = subject.api.clone();
    let real = subject.vrs(BaseType::Real, |_| true);
    let vr = real.first().copied().unwrap_or(0);
    let mut real_value = 0.0;
    let mut int_value = 0;
    let mut string_value: sys::fmi2String = ptr::null();
    let string_in: sys::fmi2String = c"x".as_ptr();
    let state = session.take_fmu_state()?;
    let blob = session.serialize(state)?;
    let mut size = 0usize;
    let mut buffer = vec![0u8; blob.len()];
    let mut out_state: sys::fmi2FMUstate = ptr::null_mut();
    // SAFETY: each call passes NULL where the case says and valid pointers elsewhere.
    let cases: Vec<(&str, sys::fmi2Status)> = unsafe {
        vec![
            (
                "fmi2GetReal",
                (api.get_real)(c, ptr::null(), 1, &mut real_value),
            ),
            ("fmi2GetReal", (api.get_real)(c, &vr, 1, ptr::null_mut())),
            (
                "fmi2GetInteger",
                (api.get_integer)(c, ptr::null(), 1, &mut int_value),
            ),
            (
                "fmi2GetInteger",
                (api.get_integer)(c, &vr, 1, ptr::null_mut()),
            ),
            (
                "fmi2GetBoolean",
                (api.get_boolean)(c, ptr::null(), 1, &mut int_value),
            ),
            (
                "fmi2GetBoolean",
                (api.get_boolean)(c, &vr, 1, ptr::null_mut()),
            ),
            (
                "fmi2GetString",
                (api.get_string)(c, ptr::null(), 1, &mut string_value),
            ),
            (
                "fmi2GetString",
                (api.get_string)(c, &vr, 1, ptr::null_mut()),
            ),
            (
                "fmi2SetReal",
                (api.set_real)(c, ptr::null(), 1, &real_value),
            ),
            ("fmi2SetReal", (api.set_real)(c, &vr, 1, ptr::null())),
            (
                "fmi2SetInteger",
                (api.set_integer)(c, ptr::null(), 1, &int_value),
            ),
            ("fmi2SetInteger", (api.set_integer)(c, &vr, 1, ptr::null())),
            (
                "fmi2SetBoolean",
                (api.set_boolean)(c, ptr::null(), 1, &int_value),
            ),
            ("fmi2SetBoolean", (api.set_boolean)(c, &vr, 1, ptr::null())),
            (
                "fmi2SetString",
                (api.set_string)(c, ptr::null(), 1, &string_in),
            ),
            ("fmi2SetString", (api.set_string)(c, &vr, 1, ptr::null())),
            (
                "fmi2SetDebugLogging",
                (api.set_debug_logging)(c, 1, 2, ptr::null()),
            ),
            ("fmi2GetFMUstate", (api.get_fmu_state)(c, ptr::null_mut())),
            ("fmi2SetFMUstate", (api.set_fmu_state)(c, ptr::null_mut())),
            ("fmi2FreeFMUstate", (api.free_fmu_state)(c, ptr::null_mut())),
            (
                "fmi2SerializedFMUstateSize",
                (api.serialized_fmu_state_size)(c, ptr::null_mut(), &mut size),
            ),
            (
                "fmi2SerializedFMUstateSize",
                (api.serialized_fmu_state_size)(c, state, ptr::null_mut()),
            ),
            (
                "fmi2SerializeFMUstate",
                (api.serialize_fmu_state)(c, state, ptr::null_mut(), blob.len()),
            ),
            (
                "fmi2SerializeFMUstate",
                (api.serialize_fmu_state)(
                    c,
                    ptr::null_mut(),
                    buffer.as_mut_ptr().cast(),
                    blob.len(),
                ),
            ),
            (
                "fmi2DeSerializeFMUstate",
                (api.deserialize_fmu_state)(c, ptr::null(), blob.len(), &mut out_state),
            ),
            (
                "fmi2DeSerializeFMUstate",
                (api.deserialize_fmu_state)(c, blob.as_ptr().cast(), blob.len(), ptr::null_mut()),
            ),
            (
                "fmi2GetStatus",
                (api.get_status)(c, sys::fmi2StatusKind_fmi2DoStepStatus, ptr::null_mut()),
            ),
            (
                "fmi2GetRealStatus",
                (api.get_real_status)(
                    c,
                    sys::fmi2StatusKind_fmi2LastSuccessfulTime,
                    ptr::null_mut(),
                ),
            ),
            (
                "fmi2GetIntegerStatus",
                (api.get_integer_status)(c, sys::fmi2StatusKind_fmi2DoStepStatus, ptr::null_mut()),
            ),
            (
                "fmi2GetBooleanStatus",
                (api.get_boolean_status)(c, sys::fmi2StatusKind_fmi2Terminated, ptr::null_mut()),
            ),
            (
                "fmi2GetStringStatus",
                (api.get_string_status)(c, sys::fmi2StatusKind_fmi2PendingStatus, ptr::null_mut()),
            ),
        ]
    };
    let entries = session.log.take();
    let mut lines = entries.iter();
    for (i, (name, got)) in cases.iter().enumerate() {
        if status(*got) != Status::Error {
            failures.push(format!(
                "case {i}: {name} with a NULL pointer returned {}",
                status(*got).name()
            ));
        }
        // Each refusal logged a line naming the function.
        if !lines
            .any(|e| e.status == Some(Status::Error) && e.text().starts_with(&format!("{name}:")))
        {
            failures.push(format!(
                "case {i}: {name} with a NULL pointer logged no line naming it"
            ));
        }
    }
    if !out_state.is_null() {
        failures.push("a refused fmi2DeSerializeFMUstate wrote the state".into());
    }
    let mut no_state: sys::fmi2FMUstate = ptr::null_mut();
    if session.free_fmu_state(&mut no_state) != Status::Ok {
        failures.push("fmi2FreeFMUstate(&NULL) is not ignored".into());
    }
    if session.step() != Status::Ok {
        failures.push(format!(
            "fmi2DoStep after the NULL calls failed; log:\n{}",
            session.log.dump()
        ));
    }
    collect(failures)
}

/// nvr = 0 with NULL arrays is fmi2OK for every get and set, in every state that allows them.
pub fn empty_arrays_with_null_pointers(subject: &Subject) -> Result<(), String> {
    let mut failures = Vec::new();
    let functions = [
        Function::GetReal,
        Function::GetInteger,
        Function::GetBoolean,
        Function::GetString,
        Function::SetReal,
        Function::SetInteger,
        Function::SetBoolean,
        Function::SetString,
    ];
    for state in reachable(subject) {
        let session = Session::in_state(subject, state)?;
        for function in functions.into_iter().filter(|f| f.allowed_in(state)) {
            let got = invoke(subject, session.c, function, 0.0, ptr::null_mut(), &[]);
            if got != Some(Status::Ok) {
                failures.push(format!(
                    "{function}(nvr = 0, NULL) in state {state}: {got:?}; log:\n{}",
                    session.log.dump()
                ));
            }
        }
        session.log.clear();
    }
    collect(failures)
}

/// An unknown value reference, alone or among valid ones, is refused and nothing is applied.
pub fn unknown_value_references(subject: &Subject) -> Result<(), String> {
    let mut failures = Vec::new();
    let mut session = Session::in_state(subject, State::InitializationMode)?;
    for base in [BaseType::Real, BaseType::Integer, BaseType::Boolean] {
        for unknown in [subject.unknown_vr(base), u32::MAX] {
            let needle = format!("value reference {unknown}");
            session.log.clear();
            let got = match base {
                BaseType::Real => session.get_reals(&[unknown]).err(),
                BaseType::Integer => session.get_integers(&[unknown]).err(),
                BaseType::Boolean => session.get_booleans(&[unknown]).err(),
            };
            if got != Some(Status::Error) || !session.log.contains(&[&needle]) {
                failures.push(format!(
                    "get {base:?} {needle}: {got:?}; log:\n{}",
                    session.log.dump()
                ));
            }
            session.log.clear();
            let got = match base {
                BaseType::Real => session.set_reals(&[unknown], &[0.0]),
                BaseType::Integer => session.set_integers(&[unknown], &[0]),
                BaseType::Boolean => session.set_booleans(&[unknown], &[0]),
            };
            if got != Status::Error || !session.log.contains(&[&needle]) {
                failures.push(format!(
                    "set {base:?} {needle}: {}; log:\n{}",
                    got.name(),
                    session.log.dump()
                ));
            }
        }
        // Mixed with a valid, settable one: nothing applied, nothing written.
        let unknown = subject.unknown_vr(base);
        let Some(valid) = subject
            .variables
            .iter()
            .find(|v| v.base == base && v.settable && !v.causality.is_output())
        else {
            continue;
        };
        let Some(other) = valid.other_value() else {
            continue;
        };
        let vrs = [valid.vr, unknown];
        let got = match base {
            BaseType::Real => session.set_reals(&vrs, &[other, 0.0]),
            BaseType::Integer => session.set_integers(&vrs, &[other as i32, 0]),
            BaseType::Boolean => session.set_booleans(&vrs, &[other as i32, 0]),
        };
        if got != Status::Error {
            failures.push(format!(
                "set {base:?} [{}, {unknown}]: {}",
                valid.name,
                got.name()
            ));
        }
        match session.get_value(valid) {
            Ok(value) if value.to_bits() == valid.start.to_bits() => {}
            other => failures.push(format!(
                "a refused mixed set changed {} to {other:?} (start {})",
                valid.name, valid.start
            )),
        }
        // A refused get writes nothing.
        let mut sentinel = [-7.0f64, -7.0];
        let mut sentinel_int = [-7i32, -7];
        // SAFETY: arrays of two elements.
        let got = status(unsafe {
            match base {
                BaseType::Real => {
                    (subject.api.get_real)(session.c, vrs.as_ptr(), 2, sentinel.as_mut_ptr())
                }
                BaseType::Integer => {
                    (subject.api.get_integer)(session.c, vrs.as_ptr(), 2, sentinel_int.as_mut_ptr())
                }
                BaseType::Boolean => {
                    (subject.api.get_boolean)(session.c, vrs.as_ptr(), 2, sentinel_int.as_mut_ptr())
                }
            }
        });
        if got != Status::Error || sentinel != [-7.0, -7.0] || sentinel_int != [-7, -7] {
            failures.push(format!(
                "get {base:?} [{}, {unknown}]: {} and wrote values",
                valid.name,
                got.name()
            ));
        }
    }
    // String: no String variable at all.
    let string_vr = 0u32;
    let mut value: sys::fmi2String = ptr::null();
    let input: sys::fmi2String = c"text".as_ptr();
    session.log.clear();
    // SAFETY: arrays of one element.
    let (get, set) = unsafe {
        (
            status((subject.api.get_string)(
                session.c, &string_vr, 1, &mut value,
            )),
            status((subject.api.set_string)(session.c, &string_vr, 1, &input)),
        )
    };
    if get != Status::Error || set != Status::Error || !session.log.contains(&["String"]) {
        failures.push(format!(
            "String value reference 0: get {}, set {}",
            get.name(),
            set.name()
        ));
    }
    if let Err(error) = expect(
        session.exit_initialization(),
        Status::Ok,
        "fmi2ExitInitializationMode",
    ) {
        failures.push(format!(
            "after the refusals: {error}; log:\n{}",
            session.log.dump()
        ));
    }
    collect(failures)
}

fn settable_now(variable: &VariableInfo, state: State) -> bool {
    variable.settable
        && match variable.causality {
            Causality::Output(_) => false,
            Causality::Input => true,
            Causality::Parameter => {
                state != State::StepComplete || variable.variability == Variability::Tunable
            }
        }
}

/// NaN and ±inf are refused for every settable Real, naming the variable; its value stays.
pub fn non_finite_values_refused(subject: &Subject) -> Result<(), String> {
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
pub fn value_rules(subject: &Subject) -> Result<(), String> {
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
pub fn set_rules_by_causality_and_variability(subject: &Subject) -> Result<(), String> {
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

/// fmi2Reset: start values back, time back, debug categories kept, earlier FMU states still
/// valid, and Reset + SetupExperiment + Enter/ExitInitializationMode is bit-equal to a fresh
/// instance over a run.
pub fn reset_restores_a_fresh_instance(subject: &Subject) -> Result<(), String> {
    let steps = subject.steps;
    let mut fresh = Session::in_state(subject, State::StepComplete)?;
    let expected = fresh.run(steps, 0)?;

    let mut used = Session::in_state(subject, State::InitializationMode)?;
    // Change every settable value, run, and take an FMU state.
    let changes: Vec<(&VariableInfo, f64)> = subject
        .variables
        .iter()
        .filter(|v| settable_now(v, State::InitializationMode))
        .filter_map(|v| v.other_value().map(|other| (v, other)))
        .collect();
    for (variable, other) in &changes {
        expect(
            used.set_value(variable, *other),
            Status::Ok,
            &format!("setting {}", variable.name),
        )?;
    }
    // The changed parameters may not pass initialization together; only the reset matters.
    expect(
        used.reset(),
        Status::Ok,
        "fmi2Reset from InitializationMode",
    )?;
    used.drive_to(State::InitializationMode)?;
    for variable in subject
        .variables
        .iter()
        .filter(|v| !v.causality.is_output())
    {
        match used.get_value(variable) {
            Ok(value) if value.to_bits() == variable.start.to_bits() => {}
            other => {
                return Err(format!(
                    "after fmi2Reset {} = {other:?}, start value {}",
                    variable.name, variable.start
                ))
            }
        }
    }
    expect(
        used.exit_initialization(),
        Status::Ok,
        "fmi2ExitInitializationMode",
    )?;
    used.run(steps / 2 + 1, 1)?;
    let taken_at = used.time;
    let state = used.take_fmu_state()?;
    let continuation = used.run(3, 2)?;
    // Keep only logAll: after the reset it must still be the only category on.
    expect(
        used.set_debug_logging(false, None),
        Status::Ok,
        "fmi2SetDebugLogging(off)",
    )?;
    expect(
        used.set_debug_logging(true, Some(&["logAll"])),
        Status::Ok,
        "fmi2SetDebugLogging(on, logAll)",
    )?;
    expect(used.reset(), Status::Ok, "fmi2Reset from StepComplete")?;
    let time = used.last_successful_time();
    ensure!(
        time.is_err(),
        "fmi2GetRealStatus is allowed in Instantiated after fmi2Reset"
    );
    used.log.clear();
    used.drive_to(State::StepComplete)?;
    let entries = used.log.take();
    ensure!(
        !entries.is_empty()
            && entries
                .iter()
                .all(|e| e.category.as_deref() == Some("logAll")),
        "after fmi2Reset the debug categories changed; log:\n{}",
        entries
            .iter()
            .map(|e| format!("{:?} {}", e.category, e.text()))
            .collect::<Vec<_>>()
            .join("\n")
    );
    expect(
        used.set_debug_logging(false, None),
        Status::Ok,
        "fmi2SetDebugLogging(off)",
    )?;
    let after = used.run(steps, 0)?;
    ensure!(
        after == expected,
        "a run after fmi2Reset differs from a fresh instance's run"
    );

    // The FMU state taken before the reset is still valid.
    expect(
        used.set_fmu_state(state),
        Status::Ok,
        "fmi2SetFMUstate of a state taken before fmi2Reset",
    )?;
    used.time = taken_at;
    ensure!(
        used.last_successful_time()?.to_bits() == taken_at.to_bits(),
        "fmi2SetFMUstate did not restore the time"
    );
    let again = used.run(3, 2)?;
    ensure!(
        again == continuation,
        "a state taken before fmi2Reset does not continue as it did"
    );
    Ok(())
}

/// Get a state, step, set it back, step again: bit-equal.
pub fn fmu_state_round_trip(subject: &Subject) -> Result<(), String> {
    let mut session = Session::in_state(subject, State::StepComplete)?;
    session.run(subject.steps / 2, 0)?;
    let taken_at = session.time;
    let before = session.snapshot()?;
    let state = session.take_fmu_state()?;
    let first = session.run(subject.steps, 1)?;
    expect(session.set_fmu_state(state), Status::Ok, "fmi2SetFMUstate")?;
    session.time = taken_at;
    ensure!(
        session.snapshot()? == before,
        "fmi2SetFMUstate did not restore every value"
    );
    let second = session.run(subject.steps, 1)?;
    ensure!(
        first == second,
        "the run after fmi2SetFMUstate differs from the first run"
    );
    // An FMU state taken in InitializationMode brings the instance back there.
    let mut early = Session::in_state(subject, State::InitializationMode)?;
    let initial = early.take_fmu_state()?;
    expect(
        early.exit_initialization(),
        Status::Ok,
        "fmi2ExitInitializationMode",
    )?;
    early.run(2, 0)?;
    expect(
        early.set_fmu_state(initial),
        Status::Ok,
        "fmi2SetFMUstate of an InitializationMode state",
    )?;
    let reported = early.reported_state()?;
    ensure!(
        reported == "InitializationMode",
        "restored an InitializationMode state, now in {reported}"
    );
    Ok(())
}

/// fmi2GetFMUstate with a non-NULL *state overwrites it; fmi2FreeFMUstate frees and NULLs it;
/// a freed state is refused afterwards.
pub fn fmu_state_overwrite_and_free(subject: &Subject) -> Result<(), String> {
    let mut session = Session::in_state(subject, State::StepComplete)?;
    let mut state = session.take_fmu_state()?;
    let original = state;
    session.run(3, 0)?;
    let later = session.time;
    expect(
        session.get_fmu_state(&mut state),
        Status::Ok,
        "fmi2GetFMUstate over an existing state",
    )?;
    ensure!(
        state == original,
        "fmi2GetFMUstate over an existing state returned another pointer"
    );
    session.run(2, 0)?;
    expect(session.set_fmu_state(state), Status::Ok, "fmi2SetFMUstate")?;
    ensure!(
        session.last_successful_time()?.to_bits() == later.to_bits(),
        "the overwritten state does not hold the later time"
    );
    expect(
        session.free_fmu_state(&mut state),
        Status::Ok,
        "fmi2FreeFMUstate",
    )?;
    ensure!(
        state.is_null(),
        "fmi2FreeFMUstate did not set *state to NULL"
    );
    let stale = original;
    session.log.clear();
    ensure!(
        session.set_fmu_state(stale) == Status::Error,
        "fmi2SetFMUstate of a freed state was accepted"
    );
    let mut stale_slot = stale;
    ensure!(
        session.free_fmu_state(&mut stale_slot) == Status::Error,
        "fmi2FreeFMUstate of a freed state was accepted"
    );
    // States never freed by the master are freed by fmi2FreeInstance (no leak, no crash).
    for _ in 0..3 {
        session.take_fmu_state()?;
    }
    session.free();
    Ok(())
}

/// Serialize, deserialize, set: bit-equal runs; serializing is deterministic.
pub fn serialized_state_round_trip(subject: &Subject) -> Result<(), String> {
    let mut session = Session::in_state(subject, State::StepComplete)?;
    session.run(subject.steps / 2, 0)?;
    let taken_at = session.time;
    let state = session.take_fmu_state()?;
    let blob = session.serialize(state)?;
    ensure!(
        session.serialize(state)? == blob,
        "serializing the same state twice differs"
    );
    let first = session.run(subject.steps, 1)?;

    // Into another instance of the same FMU, through a new FMU state.
    let mut other = Session::in_state(subject, State::Instantiated)?;
    let mut restored = ptr::null_mut();
    expect(
        other.deserialize(&blob, &mut restored),
        Status::Ok,
        "fmi2DeSerializeFMUstate",
    )?;
    ensure!(
        !restored.is_null(),
        "fmi2DeSerializeFMUstate returned fmi2OK and NULL"
    );
    ensure!(
        other.serialize(restored)? == blob,
        "deserialize + serialize changes the blob"
    );
    expect(
        other.set_fmu_state(restored),
        Status::Ok,
        "fmi2SetFMUstate of a deserialized state",
    )?;
    other.time = taken_at;
    let second = other.run(subject.steps, 1)?;
    ensure!(
        first == second,
        "the run from the deserialized state differs"
    );

    // Deserializing over an existing state of ours overwrites it.
    let mut slot = session.take_fmu_state()?;
    let kept = slot;
    expect(
        session.deserialize(&blob, &mut slot),
        Status::Ok,
        "fmi2DeSerializeFMUstate over a state",
    )?;
    ensure!(
        slot == kept,
        "fmi2DeSerializeFMUstate over a state returned another pointer"
    );
    expect(session.set_fmu_state(slot), Status::Ok, "fmi2SetFMUstate")?;
    ensure!(
        session.last_successful_time()?.to_bits() == taken_at.to_bits(),
        "the state deserialized over another does not hold its time"
    );
    Ok(())
}

/// A corrupted byte anywhere, a truncated or padded blob, a foreign GUID, another format
/// version, a payload that does not decode: refused, and nothing changes.
pub fn bad_serialized_states_refused(subject: &Subject) -> Result<(), String> {
    let mut session = Session::in_state(subject, State::StepComplete)?;
    session.run(3, 0)?;
    let state = session.take_fmu_state()?;
    let blob = session.serialize(state)?;
    let before = session.snapshot()?;
    let mut failures = Vec::new();

    let mut bad_blobs: Vec<(String, Vec<u8>)> = Vec::new();
    // Every byte for small blobs; an even sample of 4096 positions for large ones.
    let stride = (blob.len() / 4096).max(1);
    for i in (0..blob.len()).step_by(stride) {
        let mut bad = blob.clone();
        bad[i] ^= 0x20;
        bad_blobs.push((format!("byte {i} flipped"), bad));
    }
    for len in (0..blob.len()).step_by(stride).chain([blob.len() - 1]) {
        bad_blobs.push((format!("truncated to {len} bytes"), blob[..len].to_vec()));
    }
    let mut padded = blob.clone();
    padded.push(0);
    bad_blobs.push(("padded by one byte".into(), padded));
    let parts = fmu_state::parse(&blob)?;
    let payload = parts.payload.to_vec();
    bad_blobs.push((
        "a foreign GUID".into(),
        fmu_state::encode(
            fmu_state::FMI2,
            fmu_state::FORMAT_VERSION,
            "{00000000-0000-0000-0000-000000000000}",
            &payload,
        ),
    ));
    bad_blobs.push((
        "another format version".into(),
        fmu_state::encode(
            fmu_state::FMI2,
            fmu_state::FORMAT_VERSION + 1,
            &subject.guid,
            &payload,
        ),
    ));
    bad_blobs.push((
        "the same state written as an FMI 3.0 blob".into(),
        fmu_state::encode(
            fmu_state::FMI3,
            fmu_state::FORMAT_VERSION,
            &subject.guid,
            &payload,
        ),
    ));
    bad_blobs.push((
        "an empty payload".into(),
        fmu_state::encode(
            fmu_state::FMI2,
            fmu_state::FORMAT_VERSION,
            &subject.guid,
            b"{}",
        ),
    ));
    // Sanity: the re-encoder writes what the FMU accepts.
    let mut check = ptr::null_mut();
    let good = fmu_state::encode(
        fmu_state::FMI2,
        fmu_state::FORMAT_VERSION,
        &subject.guid,
        &payload,
    );
    ensure!(
        good == blob,
        "the suite's encoder disagrees with the FMU's serializer"
    );
    expect(
        session.deserialize(&good, &mut check),
        Status::Ok,
        "fmi2DeSerializeFMUstate of a valid blob",
    )?;

    let mut existing = session.take_fmu_state()?;
    let existing_before = session.serialize(existing)?;
    for (what, bad) in &bad_blobs {
        let mut fresh_slot = ptr::null_mut();
        session.log.clear();
        let got = session.deserialize(bad, &mut fresh_slot);
        if got != Status::Error || !fresh_slot.is_null() {
            failures.push(format!("{what}: {} (state {fresh_slot:p})", got.name()));
        }
        if session.log.entries().is_empty() {
            failures.push(format!("{what}: refused without a log line"));
        }
        let kept = existing;
        if session.deserialize(bad, &mut existing) != Status::Error || existing != kept {
            failures.push(format!(
                "{what}: over an existing state, not refused or pointer changed"
            ));
        }
    }
    ensure!(
        session.serialize(existing)? == existing_before,
        "a refused fmi2DeSerializeFMUstate changed the existing state"
    );
    ensure!(
        session.snapshot()? == before,
        "a refused fmi2DeSerializeFMUstate changed the instance"
    );
    if let Err(error) = expect(session.step(), Status::Ok, "fmi2DoStep after the refusals") {
        failures.push(error);
    }
    collect(failures)
}

/// FMU state pointers that this instance did not hand out are refused without being used.
pub fn foreign_fmu_state_pointers_refused(subject: &Subject) -> Result<(), String> {
    let mut a = Session::in_state(subject, State::StepComplete)?;
    let mut b = Session::in_state(subject, State::StepComplete)?;
    let a_state = a.take_fmu_state()?;
    let mut on_stack = [0u64; 8];
    let fake: sys::fmi2FMUstate = on_stack.as_mut_ptr().cast();
    let mut failures = Vec::new();
    for (what, pointer) in [
        ("another instance's state", a_state),
        ("a stack address", fake),
    ] {
        if b.set_fmu_state(pointer) != Status::Error {
            failures.push(format!("fmi2SetFMUstate accepted {what}"));
        }
        let mut slot = pointer;
        if b.free_fmu_state(&mut slot) != Status::Error || slot != pointer {
            failures.push(format!("fmi2FreeFMUstate accepted {what}"));
        }
        let mut slot = pointer;
        if b.get_fmu_state(&mut slot) != Status::Error || slot != pointer {
            failures.push(format!("fmi2GetFMUstate overwrote {what}"));
        }
        let mut size = 0;
        // SAFETY: a live handle and a writable size; the pointer is only passed on.
        let got =
            status(unsafe { (subject.api.serialized_fmu_state_size)(b.c, pointer, &mut size) });
        if got != Status::Error {
            failures.push(format!("fmi2SerializedFMUstateSize accepted {what}"));
        }
    }
    ensure!(on_stack == [0; 8], "a foreign pointer was written through");
    // A's state is untouched and still A's.
    expect(
        a.set_fmu_state(a_state),
        Status::Ok,
        "fmi2SetFMUstate of the instance's own state",
    )?;
    collect(failures)
}

/// Outputs read after a step are those of the new state: forcing a recomputation (setting
/// every input and tunable parameter to the value it has) changes no value.
pub fn outputs_are_up_to_date(subject: &Subject) -> Result<(), String> {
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

/// Two instances stepped alternately give exactly what each gives alone.
pub fn two_instances_interleaved(subject: &Subject) -> Result<(), String> {
    let alone_a = Session::in_state(subject, State::StepComplete)?.run(subject.steps, 0)?;
    let alone_b = Session::in_state(subject, State::StepComplete)?.run(subject.steps, 3)?;
    ensure!(
        alone_a != alone_b,
        "the two input schedules give the same run: the check is void"
    );
    let mut a = Session::in_state(subject, State::StepComplete)?;
    let mut b = Session::in_state(subject, State::StepComplete)?;
    let (mut trace_a, mut trace_b) = (Vec::new(), Vec::new());
    for k in 0..subject.steps {
        a.apply_inputs(k, 0)?;
        b.apply_inputs(k, 3)?;
        expect(a.step(), Status::Ok, "fmi2DoStep of instance A")?;
        expect(b.step(), Status::Ok, "fmi2DoStep of instance B")?;
        trace_b.push(b.snapshot()?);
        trace_a.push(a.snapshot()?);
    }
    ensure!(
        trace_a == alone_a,
        "instance A interleaved with B differs from A alone"
    );
    ensure!(
        trace_b == alone_b,
        "instance B interleaved with A differs from B alone"
    );
    Ok(())
}

/// Instances stepped in several threads at once give the serial results.
pub fn instances_in_threads(subject: &Subject) -> Result<(), String> {
    const THREADS: usize = 4;
    let serial: Vec<_> = (0..THREADS)
        .map(|variant| {
            Session::in_state(subject, State::StepComplete)?.run(subject.steps * 5, variant)
        })
        .collect::<Result<_, String>>()?;
    let parallel: Vec<Result<Vec<Vec<u64>>, String>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..THREADS)
            .map(|variant| {
                scope.spawn(move || {
                    Session::in_state(subject, State::StepComplete)?.run(subject.steps * 5, variant)
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|handle| {
                handle
                    .join()
                    .unwrap_or_else(|_| Err("a thread panicked".into()))
            })
            .collect()
    });
    for (variant, (alone, threaded)) in serial.iter().zip(parallel).enumerate() {
        ensure!(
            &threaded? == alone,
            "instance {variant} in a thread differs from its serial run"
        );
    }
    Ok(())
}

/// fmi2DoStep's time rule: the communication point within 1e-9·max(1, |t|), h finite and > 0,
/// not past stopTime; a refused step changes nothing; the new time is point + h.
pub fn do_step_time_rule(subject: &Subject) -> Result<(), String> {
    let h = subject.step_size;
    let mut failures = Vec::new();
    let mut session = Session::in_state(subject, State::StepComplete)?;
    session.run(3, 0)?;
    let t = session.time;
    let before = session.snapshot()?;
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
        let got = session.do_step(point, step);
        if got != Status::Error || !session.log.contains(&["fmi2DoStep"]) {
            failures.push(format!(
                "{what}: {} (expected fmi2Error and a log line)",
                got.name()
            ));
        }
    }
    match session.snapshot() {
        Ok(now) if now == before => {}
        _ => failures.push("a refused fmi2DoStep changed the instance".into()),
    }
    if session.last_successful_time()?.to_bits() != t.to_bits() {
        failures.push("a refused fmi2DoStep changed the time".into());
    }
    // Within the tolerance: accepted, and the new time is point + h (the master's time wins).
    let point = t + 0.5e-9 * scale;
    expect(
        session.do_step(point, h),
        Status::Ok,
        "fmi2DoStep within the tolerance",
    )?;
    if session.last_successful_time()?.to_bits() != (point + h).to_bits() {
        failures.push("after fmi2DoStep(point, h) the time is not point + h".into());
    }

    // Stop time: 2.5 steps.
    let stop = 2.5 * h;
    let mut bounded = Session::new(subject)?;
    expect(
        bounded.setup(0.0, Some(stop)),
        Status::Ok,
        "fmi2SetupExperiment with a stop time",
    )?;
    expect(
        bounded.enter_initialization(),
        Status::Ok,
        "fmi2EnterInitializationMode",
    )?;
    expect(
        bounded.exit_initialization(),
        Status::Ok,
        "fmi2ExitInitializationMode",
    )?;
    expect(bounded.step(), Status::Ok, "first step")?;
    expect(bounded.step(), Status::Ok, "second step")?;
    bounded.log.clear();
    if bounded.step() != Status::Error || !bounded.log.contains(&["stopTime"]) {
        failures.push(format!(
            "a step past stopTime was not refused naming stopTime; log:\n{}",
            bounded.log.dump()
        ));
    }
    // Landing on stopTime up to the tolerance is accepted.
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

    // At a large time a small h is lost to rounding (t + h == t): a bad h, refused (the
    // instance stays in StepComplete), not a failed computation.
    let mut late = Session::new(subject)?;
    expect(
        late.setup(1e17, None),
        Status::Ok,
        "fmi2SetupExperiment(1e17)",
    )?;
    expect(
        late.enter_initialization(),
        Status::Ok,
        "fmi2EnterInitializationMode",
    )?;
    expect(
        late.exit_initialization(),
        Status::Ok,
        "fmi2ExitInitializationMode",
    )?;
    late.log.clear();
    if late.step_by(h) != Status::Error || !late.log.contains(&["does not advance the time"]) {
        failures.push(format!(
            "a step that t + h rounds to t was not refused; log:\n{}",
            late.log.dump()
        ));
    }
    match late.reported_state() {
        Ok(state) if state == "StepComplete" => {}
        other => failures.push(format!("after a step lost to rounding: state {other:?}")),
    }
    collect(failures)
}

/// fmi2SetupExperiment: finite startTime, finite stopTime when defined, stop ≥ start.
pub fn setup_experiment_rule(subject: &Subject) -> Result<(), String> {
    let mut failures = Vec::new();
    let mut session = Session::new(subject)?;
    for (what, start, stop_defined, stop) in [
        ("startTime = NaN", f64::NAN, 0, 0.0),
        ("startTime = inf", f64::INFINITY, 0, 0.0),
        ("stopTime = NaN", 0.0, 1, f64::NAN),
        ("stopTime = inf", 0.0, 1, f64::INFINITY),
        ("stopTime < startTime", 1.0, 1, 0.5),
    ] {
        session.log.clear();
        // SAFETY: a live handle.
        let got = status(unsafe {
            (subject.api.setup_experiment)(session.c, 0, 0.0, start, stop_defined, stop)
        });
        if got != Status::Error || !session.log.contains(&["fmi2SetupExperiment"]) {
            failures.push(format!("{what}: {}", got.name()));
        }
    }
    // An undefined stop time is not looked at; the tolerance is not used.
    // SAFETY: a live handle.
    let got =
        status(unsafe { (subject.api.setup_experiment)(session.c, 1, 1e-6, 0.25, 0, f64::NAN) });
    if got != Status::Ok {
        failures.push(format!("an undefined NaN stop time: {}", got.name()));
    }
    session.time = 0.25;
    expect(
        session.enter_initialization(),
        Status::Ok,
        "fmi2EnterInitializationMode",
    )?;
    expect(
        session.exit_initialization(),
        Status::Ok,
        "fmi2ExitInitializationMode",
    )?;
    if session.last_successful_time()? != 0.25 {
        failures.push("the time after fmi2SetupExperiment(startTime = 0.25) is not 0.25".into());
    }
    expect(session.step(), Status::Ok, "fmi2DoStep from startTime")?;
    collect(failures)
}

/// fmi2SetDebugLogging: refusals logged even with every category off and applying nothing;
/// categories switch what is logged.
pub fn debug_logging(subject: &Subject) -> Result<(), String> {
    let mut failures = Vec::new();
    let mut session = Session::in_state(subject, State::StepComplete)?;
    let refusals: [(&str, Option<&[&str]>); 3] = [
        ("an unknown category", Some(&["logNothing"])),
        (
            "an unknown category after a known one",
            Some(&["logAll", "logNothing"]),
        ),
        ("an empty category name", Some(&[""])),
    ];
    for (what, categories) in refusals {
        session.log.clear();
        let got = session.set_debug_logging(true, categories);
        let entries = session.log.take();
        if got != Status::Error
            || !entries.iter().any(|e| {
                e.status == Some(Status::Error) && e.text().contains("fmi2SetDebugLogging")
            })
        {
            failures.push(format!("{what}: {} without an error line", got.name()));
        }
    }
    // NULL categories with nCategories > 0, and a NULL entry.
    let null_entry: [*const c_char; 2] = [c"logAll".as_ptr(), ptr::null()];
    session.log.clear();
    // SAFETY: a live handle; NULL array / an array of two pointers.
    let (null_array, null_item) = unsafe {
        (
            status((subject.api.set_debug_logging)(
                session.c,
                1,
                3,
                ptr::null(),
            )),
            status((subject.api.set_debug_logging)(
                session.c,
                1,
                2,
                null_entry.as_ptr(),
            )),
        )
    };
    if null_array != Status::Error || null_item != Status::Error {
        failures.push(format!(
            "NULL categories: {}, a NULL category: {}",
            null_array.name(),
            null_item.name()
        ));
    }
    if session.log.take().len() < 2 {
        failures.push("the NULL-category refusals were not both logged".into());
    }
    // Nothing was applied: a step logs nothing (every category is still off).
    expect(session.step(), Status::Ok, "fmi2DoStep")?;
    let entries = session.log.take();
    if !entries.is_empty() {
        failures.push(format!(
            "a refused fmi2SetDebugLogging switched something on: {} lines",
            entries.len()
        ));
    }
    // Known categories one by one.
    for category in model_description::LOG_CATEGORIES
        .iter()
        .map(|category| category.name)
    {
        if session.set_debug_logging(true, Some(&[category])) != Status::Ok {
            failures.push(format!("category {category} refused"));
        }
    }
    // logAll on: a step is logged under logAll; everything off: nothing, except errors.
    expect(
        session.set_debug_logging(false, None),
        Status::Ok,
        "fmi2SetDebugLogging(off, all)",
    )?;
    expect(
        session.set_debug_logging(true, Some(&["logAll"])),
        Status::Ok,
        "logAll on",
    )?;
    session.log.clear();
    expect(session.step(), Status::Ok, "fmi2DoStep")?;
    if !session
        .log
        .entries()
        .iter()
        .any(|e| e.category.as_deref() == Some("logAll"))
    {
        failures.push("with logAll on, fmi2DoStep logged nothing under logAll".into());
    }
    expect(
        session.set_debug_logging(false, None),
        Status::Ok,
        "fmi2SetDebugLogging(off, all)",
    )?;
    session.log.clear();
    expect(session.step(), Status::Ok, "fmi2DoStep")?;
    if !session.log.entries().is_empty() {
        failures.push("with every category off, fmi2DoStep logged".into());
    }
    let _ = session.do_step(f64::NAN, subject.step_size);
    let entries = session.log.take();
    if !entries
        .iter()
        .any(|e| e.status == Some(Status::Error) && e.category.as_deref() == Some("logStatusError"))
    {
        failures.push(
            "with every category off, a refused call was not logged under logStatusError".into(),
        );
    }
    failures.extend(session.log.delivery_problems());
    collect(failures)
}

/// Messages go out as a format with each `%` doubled and no variadic arguments; the
/// componentEnvironment and instanceName reach the logger as given.
pub fn percent_escaping_and_callback_arguments(subject: &Subject) -> Result<(), String> {
    let mut failures = Vec::new();
    let recorder = LogRecorder::new();
    let guid = c"{%d%s%n%%-not-a-guid}";
    let name = c"percent%s%n";
    // SAFETY: valid strings and callbacks.
    let c = unsafe {
        (subject.api.instantiate)(
            name.as_ptr(),
            sys::fmi2Type_fmi2CoSimulation,
            guid.as_ptr(),
            ptr::null(),
            recorder.callbacks(),
            0,
            0,
        )
    };
    ensure!(c.is_null(), "a wrong GUID was accepted");
    let entries = recorder.entries();
    let Some(entry) = entries.first() else {
        return Err("the GUID refusal was not logged".into());
    };
    if !entry.raw.contains("{%%d%%s%%n%%%%-not-a-guid}") {
        failures.push(format!("the message was not escaped: {:?}", entry.raw));
    }
    if entry
        .formatted
        .as_deref()
        .map(|text| text.contains("{%d%s%n%%-not-a-guid}"))
        != Some(true)
    {
        failures.push(format!(
            "formatted, the message does not read as sent: {:?}",
            entry.formatted
        ));
    }
    if entry.instance_name.as_deref() != Some("percent%s%n") {
        failures.push(format!(
            "instanceName reached the logger as {:?}",
            entry.instance_name
        ));
    }
    failures.extend(recorder.delivery_problems());

    // An instance whose name has a '%': every message of a run arrives well-formed.
    let mut session = Session::named(subject, "run%d", true)?;
    session.drive_to(State::StepComplete)?;
    session.run(2, 0)?;
    let _ = session.do_step(-1.0, subject.step_size);
    for entry in session.log.entries() {
        if entry.instance_name.as_deref() != Some("run%d") {
            failures.push(format!(
                "instanceName reached the logger as {:?}",
                entry.instance_name
            ));
            break;
        }
    }
    if session.log.entries().is_empty() {
        failures.push("with loggingOn, a run logged nothing".into());
    }
    failures.extend(session.log.delivery_problems());
    collect(failures)
}

/// The fmi2Get*Status family.
pub fn status_functions(subject: &Subject) -> Result<(), String> {
    let mut failures = Vec::new();
    let mut session = Session::in_state(subject, State::StepComplete)?;
    session.run(2, 0)?;
    let c = session.c;
    let api = &subject.api;
    let mut real = f64::NAN;
    let mut boolean = 7;
    let mut integer = 7;
    let mut st: sys::fmi2Status = 99;
    let mut string: sys::fmi2String = ptr::null();
    // SAFETY: a live handle and writable out-parameters.
    let results = unsafe {
        [
            (
                "fmi2GetRealStatus(fmi2LastSuccessfulTime)",
                status((api.get_real_status)(
                    c,
                    sys::fmi2StatusKind_fmi2LastSuccessfulTime,
                    &mut real,
                )),
                Status::Ok,
            ),
            (
                "fmi2GetBooleanStatus(fmi2Terminated)",
                status((api.get_boolean_status)(
                    c,
                    sys::fmi2StatusKind_fmi2Terminated,
                    &mut boolean,
                )),
                Status::Ok,
            ),
            (
                "fmi2GetStatus(fmi2DoStepStatus)",
                status((api.get_status)(
                    c,
                    sys::fmi2StatusKind_fmi2DoStepStatus,
                    &mut st,
                )),
                Status::Discard,
            ),
            (
                "fmi2GetStringStatus(fmi2PendingStatus)",
                status((api.get_string_status)(
                    c,
                    sys::fmi2StatusKind_fmi2PendingStatus,
                    &mut string,
                )),
                Status::Discard,
            ),
            (
                "fmi2GetIntegerStatus(fmi2DoStepStatus)",
                status((api.get_integer_status)(
                    c,
                    sys::fmi2StatusKind_fmi2DoStepStatus,
                    &mut integer,
                )),
                Status::Error,
            ),
            (
                "fmi2GetRealStatus(fmi2DoStepStatus)",
                status((api.get_real_status)(
                    c,
                    sys::fmi2StatusKind_fmi2DoStepStatus,
                    &mut real,
                )),
                Status::Error,
            ),
            (
                "fmi2GetBooleanStatus(99)",
                status((api.get_boolean_status)(c, 99, &mut boolean)),
                Status::Error,
            ),
        ]
    };
    for (what, got, want) in results {
        if got != want {
            failures.push(format!("{what}: {} (expected {})", got.name(), want.name()));
        }
    }
    if real.to_bits() != session.time.to_bits() {
        failures.push(format!(
            "fmi2LastSuccessfulTime = {real}, time {}",
            session.time
        ));
    }
    if boolean != 0 {
        failures.push(format!("fmi2Terminated = {boolean}"));
    }
    collect(failures)
}

/// The unsupported functions return fmi2Error naming the capability flag.
pub fn unsupported_functions_name_their_flag(subject: &Subject) -> Result<(), String> {
    let mut failures = Vec::new();
    let mut session = Session::in_state(subject, State::StepComplete)?;
    for (function, flag) in [
        (
            Function::GetDirectionalDerivative,
            "providesDirectionalDerivative",
        ),
        (Function::SetRealInputDerivatives, "canInterpolateInputs"),
        (
            Function::GetRealOutputDerivatives,
            "maxOutputDerivativeOrder",
        ),
    ] {
        let got = call(&mut session, function, false)?;
        if got != Status::Error || !session.log.contains(&[function.name(), flag]) {
            failures.push(format!("{function}: {} without naming {flag}", got.name()));
        }
    }
    let got = call(&mut session, Function::CancelStep, false)?;
    if got != Status::Error || !session.log.contains(&["fmi2CancelStep", "cancel"]) {
        failures.push(format!("fmi2CancelStep: {} without saying why", got.name()));
    }
    collect(failures)
}

/// A failed computation: fmi2Error, the Error state, the last good values kept; only Get*,
/// FMU states, Reset and FreeInstance (and logging control) accepted.
pub fn failed_computation_enters_error_state(subject: &Subject) -> Result<(), String> {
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
pub fn panic_is_fatal_and_contained(subject: &Subject) -> Result<(), String> {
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

/// Handles of FMU `a` given to the functions of FMU `b` (another FMU loaded in the same
/// process) are refused with fmi2Error, fmi2FreeInstance ignores them, and `a` goes on. Not in
/// [`CHECKS`]: it takes two subjects.
pub fn foreign_instance_handles_refused(a: &Subject, b: &Subject) -> Result<(), String> {
    let mut session = Session::in_state(a, State::StepComplete)?;
    let mut failures = Vec::new();
    for row in TABLE.iter().filter(|row| row.takes_instance) {
        if let Some(got) = invoke(
            b,
            session.c,
            row.function,
            session.time,
            ptr::null_mut(),
            &[],
        ) {
            if got != Status::Error {
                failures.push(format!(
                    "{} of the other FMU accepted the handle: {}",
                    row.name,
                    got.name()
                ));
            }
        }
    }
    if let Err(error) = expect(
        session.step(),
        Status::Ok,
        "fmi2DoStep after the other FMU's calls",
    ) {
        failures.push(error);
    }
    collect(failures)
}
