//! The checks of the suite. Each takes the subject, creates its own instances, and returns
//! `Err` with what went wrong (and the FMU's log when it helps).
//!
//! FMI 3.0 ends a run at every fmi3Error: after a refusal the instance is Terminated (only
//! fmi3Get*, FMU states, fmi3SetDebugLogging, fmi3Reset and fmi3FreeInstance accepted), so a
//! check that provokes one refusal after another brings the instance back in between with an
//! FMU state taken before ([`Restorer`]) or uses a new instance.

use std::ffi::{c_char, CString};
use std::ptr;

use fmi_sys::fmi3 as sys;
use model_description::{BaseType, Causality, Dependencies, Rule, Variability};

use super::calls::{call_benign, Benign};
use super::recorder::LogRecorder;
use super::session::{expect, status, Session};
use super::{Check, Subject, VariableInfo};
use fmi3::state::{Function, State, TABLE};
use fmi3::status::Status;
use fmu_runtime::fmu_state;

/// Every check, by name.
pub const CHECKS: &[(&str, Check)] = &[
    ("version", version),
    ("instantiate_refusals", instantiate_refusals),
    ("illegal_calls_from_the_table", illegal_calls_from_the_table),
    ("allowed_calls_from_the_table", allowed_calls_from_the_table),
    ("null_and_foreign_instances", null_and_foreign_instances),
    ("null_arguments", null_arguments),
    (
        "empty_arrays_with_null_pointers",
        empty_arrays_with_null_pointers,
    ),
    (
        "value_counts_match_the_elements",
        value_counts_match_the_elements,
    ),
    ("unknown_value_references", unknown_value_references),
    ("time_is_value_reference_0", time_is_value_reference_0),
    ("absent_types_refused", absent_types_refused),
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
    ("get_after_set_in_step_mode", get_after_set_in_step_mode),
    (
        "get_after_set_survives_fmu_states",
        get_after_set_survives_fmu_states,
    ),
    ("event_mode_feedthrough", event_mode_feedthrough),
    (
        "enter_event_mode_needs_event_mode_used",
        enter_event_mode_needs_event_mode_used,
    ),
    (
        "fmu_state_keeps_the_instantiation_promise",
        fmu_state_keeps_the_instantiation_promise,
    ),
    ("two_instances_interleaved", two_instances_interleaved),
    ("instances_in_threads", instances_in_threads),
    ("do_step_time_rule", do_step_time_rule),
    (
        "enter_initialization_mode_experiment_rule",
        enter_initialization_mode_experiment_rule,
    ),
    ("debug_logging", debug_logging),
    ("hash_escaping_and_no_printf", hash_escaping_and_no_printf),
    (
        "unsupported_functions_name_their_flag",
        unsupported_functions_name_their_flag,
    ),
    (
        "outputs_after_a_refusal_are_those_of_the_current_state",
        outputs_after_a_refusal_are_those_of_the_current_state,
    ),
    (
        "failed_computation_terminates_keeping_the_last_good_values",
        failed_computation_terminates_keeping_the_last_good_values,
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
struct Restorer {
    state: sys::fmi3FMUState,
    expected: State,
    time: f64,
}

impl Restorer {
    fn take(session: &mut Session<'_>) -> Result<Restorer, String> {
        let expected = session.reported_state()?;
        Ok(Restorer {
            state: session.take_fmu_state()?,
            expected,
            time: session.time,
        })
    }

    fn restore(&self, session: &mut Session<'_>) -> Result<(), String> {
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
fn refused(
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
fn settable_now(variable: &VariableInfo, state: State) -> bool {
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
fn feedthrough(variable: &VariableInfo) -> bool {
    match variable.causality {
        Causality::Output(dependencies) => dependencies.stepping != Dependencies::Nothing,
        _ => false,
    }
}

// ---- identity, instantiation ---------------------------------------------------------------

/// fmi3GetVersion is "3.0".
pub fn version(subject: &Subject) -> Result<(), String> {
    // SAFETY: returns a static NUL-terminated string.
    let version = unsafe { std::ffi::CStr::from_ptr((subject.api.get_version)()) }.to_owned();
    ensure!(version.as_bytes() == b"3.0", "fmi3GetVersion = {version:?}");
    Ok(())
}

/// What fmi3InstantiateCoSimulation refuses (NULL, logged when there is a callback) and
/// accepts; fmi3InstantiateModelExchange and fmi3InstantiateScheduledExecution return NULL.
pub fn instantiate_refusals(subject: &Subject) -> Result<(), String> {
    let recorder = LogRecorder::new();
    let token = CString::new(subject.token.as_str()).map_err(|e| e.to_string())?;
    let intermediate = [1u32, 2];
    #[derive(Clone, Copy)]
    struct Args {
        name: *const c_char,
        token: *const c_char,
        resources: *const c_char,
        visible: bool,
        logging_on: bool,
        event_mode_used: bool,
        early_return: bool,
        intermediate: bool,
        callback: bool,
    }
    let instantiate = |a: Args| {
        let (vrs, n) = if a.intermediate {
            (intermediate.as_ptr(), intermediate.len())
        } else {
            (ptr::null(), 0)
        };
        // SAFETY: every pointer is NULL or a valid NUL-terminated string / array of `n` value
        // references; the environment and callback outlive the instance (freed below).
        unsafe {
            (subject.api.instantiate_co_simulation)(
                a.name,
                a.token,
                a.resources,
                a.visible,
                a.logging_on,
                a.event_mode_used,
                a.early_return,
                vrs,
                n,
                recorder.environment(),
                if a.callback {
                    recorder.callback()
                } else {
                    None
                },
                None,
            )
        }
    };
    let free = |c: sys::fmi3Instance| {
        // SAFETY: a live handle, freed once.
        unsafe { (subject.api.free_instance)(c) }
    };
    let base = Args {
        name: c"refusals".as_ptr(),
        token: token.as_ptr(),
        resources: c"/tmp/resources/".as_ptr(),
        visible: false,
        logging_on: false,
        event_mode_used: false,
        early_return: false,
        intermediate: false,
        callback: true,
    };
    let mut failures = Vec::new();

    let accepted = [
        ("a resource path", base),
        (
            "a NULL resource path",
            Args {
                resources: ptr::null(),
                ..base
            },
        ),
        (
            "an empty resource path",
            Args {
                resources: c"".as_ptr(),
                ..base
            },
        ),
        (
            "visible and loggingOn",
            Args {
                visible: true,
                logging_on: true,
                ..base
            },
        ),
        (
            "earlyReturnAllowed",
            Args {
                early_return: true,
                ..base
            },
        ),
        (
            "requiredIntermediateVariables",
            Args {
                intermediate: true,
                ..base
            },
        ),
        (
            "a NULL logMessage",
            Args {
                callback: false,
                ..base
            },
        ),
    ];
    for (what, args) in accepted {
        recorder.clear();
        let c = instantiate(args);
        if c.is_null() {
            failures.push(format!("refused {what}; log:\n{}", recorder.dump()));
            continue;
        }
        if !args.callback {
            // Without a callback a refused call must not crash (nothing to log through).
            // SAFETY: a live handle.
            let got = status(unsafe { (subject.api.exit_initialization_mode)(c) });
            if got != Status::Error || !recorder.is_empty() {
                failures.push(format!(
                    "with a NULL logMessage, an illegal call gave {} and {} log lines",
                    got.name(),
                    recorder.len()
                ));
            }
        }
        free(c);
    }

    let mut refusals = vec![
        (
            "a NULL instanceName",
            Args {
                name: ptr::null(),
                ..base
            },
            "instanceName",
        ),
        (
            "an empty instanceName",
            Args {
                name: c"".as_ptr(),
                ..base
            },
            "instanceName",
        ),
        (
            "an all-white-space instanceName",
            Args {
                name: c" \t\n ".as_ptr(),
                ..base
            },
            "white space",
        ),
        (
            "a NULL instantiationToken",
            Args {
                token: ptr::null(),
                ..base
            },
            "instantiationToken",
        ),
        (
            "an empty instantiationToken",
            Args {
                token: c"".as_ptr(),
                ..base
            },
            "instantiationToken",
        ),
        (
            "a wrong instantiationToken",
            Args {
                token: c"{00000000-0000-0000-0000-000000000000}".as_ptr(),
                ..base
            },
            "{00000000-0000-0000-0000-000000000000}",
        ),
    ];
    if !subject.event_mode {
        refusals.push((
            "eventModeUsed without Event Mode",
            Args {
                event_mode_used: true,
                ..base
            },
            "eventModeUsed",
        ));
    }
    for (what, args, needle) in refusals {
        recorder.clear();
        let c = instantiate(args);
        if !c.is_null() {
            free(c);
            failures.push(format!("accepted {what}"));
            continue;
        }
        if !recorder
            .entries()
            .iter()
            .any(|e| e.is_error_of("fmi3InstantiateCoSimulation") && e.text().contains(needle))
        {
            failures.push(format!(
                "refused {what} without a log line naming fmi3InstantiateCoSimulation and \
                 {needle:?}; log:\n{}",
                recorder.dump()
            ));
        }
        // Refused without a callback: NULL, and no crash.
        if !instantiate(Args {
            callback: false,
            ..args
        })
        .is_null()
        {
            failures.push(format!("accepted {what} with a NULL logMessage"));
        }
    }

    // An FMU with Event Mode accepts eventModeUsed and enters Event Mode after initialization.
    if subject.event_mode {
        match Session::in_state(subject, State::EventMode) {
            Ok(mut session) => match session.reported_state() {
                Ok(State::EventMode) => {}
                other => failures.push(format!(
                    "eventModeUsed: fmi3ExitInitializationMode led to {other:?}, not EventMode"
                )),
            },
            Err(error) => failures.push(format!("eventModeUsed refused: {error}")),
        }
    }

    // Model Exchange and Scheduled Execution: NULL, logged naming the function.
    recorder.clear();
    // SAFETY: valid strings and a callback that outlives the call.
    let (me, se) = unsafe {
        (
            (subject.api.instantiate_model_exchange)(
                base.name,
                base.token,
                base.resources,
                false,
                false,
                recorder.environment(),
                recorder.callback(),
            ),
            (subject.api.instantiate_scheduled_execution)(
                base.name,
                base.token,
                base.resources,
                false,
                false,
                recorder.environment(),
                recorder.callback(),
                None,
                None,
                None,
            ),
        )
    };
    for (function, c) in [
        ("fmi3InstantiateModelExchange", me),
        ("fmi3InstantiateScheduledExecution", se),
    ] {
        if !c.is_null() {
            free(c);
            failures.push(format!("{function} returned an instance"));
        } else if !recorder
            .entries()
            .iter()
            .any(|e| e.is_error_of(function) && e.text().contains("Co-Simulation"))
        {
            failures.push(format!(
                "{function} refused without a line saying Co-Simulation; log:\n{}",
                recorder.dump()
            ));
        }
    }
    failures.extend(recorder.delivery_problems());
    collect(failures)
}

// ---- the calling-sequence table ------------------------------------------------------------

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
pub fn illegal_calls_from_the_table(subject: &Subject) -> Result<(), String> {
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
pub fn allowed_calls_from_the_table(subject: &Subject) -> Result<(), String> {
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

/// A NULL instance, a pointer that is no instance, and a freed instance: fmi3Error for every
/// function, nothing read; fmi3FreeInstance ignores them.
pub fn null_and_foreign_instances(subject: &Subject) -> Result<(), String> {
    let mut failures = Vec::new();
    let mut not_an_instance = [0u64; 64];
    let freed = {
        let mut session = Session::new(subject)?;
        let c = session.c;
        session.free();
        c
    };
    for (what, c) in [
        ("NULL", ptr::null_mut()),
        ("a stack address", not_an_instance.as_mut_ptr().cast()),
        ("a freed instance", freed),
    ] {
        for row in TABLE.iter().filter(|row| row.takes_instance) {
            let args = Benign {
                time: 0.0,
                step: subject.step_size,
                state: ptr::null_mut(),
                blob: &[],
            };
            if let Some(got) = call_benign(&subject.api, c, row.function, args) {
                if got != Status::Error {
                    failures.push(format!("{} on {what}: {}", row.name, got.name()));
                }
            }
        }
    }
    ensure!(
        not_an_instance == [0; 64],
        "a function wrote through a pointer that is no instance"
    );
    let mut session = Session::in_state(subject, State::StepMode)?;
    if let Err(error) = expect(session.step(), Status::Ok, "fmi3DoStep afterwards") {
        failures.push(error);
    }
    collect(failures)
}

/// A call on a session.
type Call = fn(&mut Session<'_>) -> Status;
/// A call on a session naming one value reference.
type CallWithVr = fn(&mut Session<'_>, u32) -> Status;
/// One call with a NULL where the C contract wants a pointer.
type NullCase = (&'static str, State, Call);

fn null_cases(subject: &Subject) -> Vec<NullCase> {
    fn first(s: &Session<'_>, base: BaseType) -> (u32, usize) {
        s.subject
            .variables
            .iter()
            .find(|v| v.base == base)
            .map_or((0, 1), |v| (v.vr, v.elements()))
    }
    let mut cases: Vec<NullCase> = vec![
        ("fmi3GetFloat64", State::StepMode, |s| {
            let (_, n) = first(s, BaseType::Real);
            let mut values = vec![0.0; n];
            // SAFETY: NULL value references with a length of 1 (refused), a writable array.
            status(unsafe {
                (s.subject.api.get_float64)(s.c, ptr::null(), 1, values.as_mut_ptr(), n)
            })
        }),
        ("fmi3GetFloat64", State::StepMode, |s| {
            let (vr, n) = first(s, BaseType::Real);
            // SAFETY: a valid value reference and a NULL values array of length n (refused).
            status(unsafe { (s.subject.api.get_float64)(s.c, &vr, 1, ptr::null_mut(), n) })
        }),
        ("fmi3SetFloat64", State::InitializationMode, |s| {
            let (_, n) = first(s, BaseType::Real);
            let values = vec![0.0; n];
            // SAFETY: as above.
            status(unsafe { (s.subject.api.set_float64)(s.c, ptr::null(), 1, values.as_ptr(), n) })
        }),
        ("fmi3SetFloat64", State::InitializationMode, |s| {
            let (vr, n) = first(s, BaseType::Real);
            // SAFETY: as above.
            status(unsafe { (s.subject.api.set_float64)(s.c, &vr, 1, ptr::null(), n) })
        }),
        ("fmi3GetFloat32", State::StepMode, |s| {
            let mut value = 0.0f32;
            // SAFETY: NULL value references with a length of 1 (refused).
            status(unsafe { (s.subject.api.get_float32)(s.c, ptr::null(), 1, &mut value, 1) })
        }),
        ("fmi3SetDebugLogging", State::StepMode, |s| {
            // SAFETY: NULL categories with nCategories = 2 (refused).
            status(unsafe { (s.subject.api.set_debug_logging)(s.c, true, 2, ptr::null()) })
        }),
        ("fmi3SetDebugLogging", State::StepMode, |s| {
            let categories: [sys::fmi3String; 2] = [c"logAll".as_ptr(), ptr::null()];
            // SAFETY: two pointers, the second NULL (refused).
            status(unsafe { (s.subject.api.set_debug_logging)(s.c, true, 2, categories.as_ptr()) })
        }),
        ("fmi3GetFMUState", State::StepMode, |s| {
            // SAFETY: a NULL out-parameter (refused).
            status(unsafe { (s.subject.api.get_fmu_state)(s.c, ptr::null_mut()) })
        }),
        ("fmi3SetFMUState", State::StepMode, |s| {
            s.set_fmu_state(ptr::null_mut())
        }),
        ("fmi3FreeFMUState", State::StepMode, |s| {
            // SAFETY: a NULL out-parameter (refused).
            status(unsafe { (s.subject.api.free_fmu_state)(s.c, ptr::null_mut()) })
        }),
        ("fmi3SerializedFMUStateSize", State::StepMode, |s| {
            let mut size = 0;
            // SAFETY: a NULL FMU state (refused) and a writable size.
            status(unsafe {
                (s.subject.api.serialized_fmu_state_size)(s.c, ptr::null_mut(), &mut size)
            })
        }),
        ("fmi3SerializedFMUStateSize", State::StepMode, |s| {
            let Ok(state) = s.take_fmu_state() else {
                return Status::Fatal;
            };
            // SAFETY: a NULL size (refused).
            status(unsafe {
                (s.subject.api.serialized_fmu_state_size)(s.c, state, ptr::null_mut())
            })
        }),
        ("fmi3SerializeFMUState", State::StepMode, |s| {
            let Ok(state) = s.take_fmu_state() else {
                return Status::Fatal;
            };
            let size = s.serialized_size(state).unwrap_or(0);
            // SAFETY: a NULL buffer with the right size (refused).
            status(unsafe {
                (s.subject.api.serialize_fmu_state)(s.c, state, ptr::null_mut(), size)
            })
        }),
        ("fmi3DeserializeFMUState", State::StepMode, |s| {
            let mut slot = ptr::null_mut();
            // SAFETY: a NULL blob of 100 bytes (refused), a writable slot.
            let got = status(unsafe {
                (s.subject.api.deserialize_fmu_state)(s.c, ptr::null(), 100, &mut slot)
            });
            if slot.is_null() {
                got
            } else {
                Status::Fatal
            }
        }),
        ("fmi3DeserializeFMUState", State::StepMode, |s| {
            let Ok(state) = s.take_fmu_state() else {
                return Status::Fatal;
            };
            let Ok(blob) = s.serialize(state) else {
                return Status::Fatal;
            };
            // SAFETY: a valid blob and a NULL out-parameter (refused).
            status(unsafe {
                (s.subject.api.deserialize_fmu_state)(
                    s.c,
                    blob.as_ptr(),
                    blob.len(),
                    ptr::null_mut(),
                )
            })
        }),
    ];
    if subject
        .variables
        .iter()
        .any(|v| v.base == BaseType::Integer)
    {
        cases.push(("fmi3GetInt64", State::StepMode, |s| {
            let (vr, n) = first(s, BaseType::Integer);
            // SAFETY: a NULL values array of length n (refused).
            status(unsafe { (s.subject.api.get_int64)(s.c, &vr, 1, ptr::null_mut(), n) })
        }));
        cases.push(("fmi3SetInt64", State::InitializationMode, |s| {
            let (_, n) = first(s, BaseType::Integer);
            let values = vec![0i64; n];
            // SAFETY: NULL value references with a length of 1 (refused).
            status(unsafe { (s.subject.api.set_int64)(s.c, ptr::null(), 1, values.as_ptr(), n) })
        }));
    }
    if subject
        .variables
        .iter()
        .any(|v| v.base == BaseType::Boolean)
    {
        cases.push(("fmi3GetBoolean", State::StepMode, |s| {
            let (vr, n) = first(s, BaseType::Boolean);
            // SAFETY: a NULL values array of length n (refused).
            status(unsafe { (s.subject.api.get_boolean)(s.c, &vr, 1, ptr::null_mut(), n) })
        }));
        cases.push(("fmi3SetBoolean", State::InitializationMode, |s| {
            let (vr, n) = first(s, BaseType::Boolean);
            // SAFETY: a NULL values array of length n (refused).
            status(unsafe { (s.subject.api.set_boolean)(s.c, &vr, 1, ptr::null(), n) })
        }));
    }
    // fmi3DoStep: each of its four out-parameters NULL.
    let steps: [Call; 4] = [
        |s| {
            s.call_with_nulls(Function::DoStep, 1, 0b0001)
                .unwrap_or(Status::Fatal)
        },
        |s| {
            s.call_with_nulls(Function::DoStep, 1, 0b0010)
                .unwrap_or(Status::Fatal)
        },
        |s| {
            s.call_with_nulls(Function::DoStep, 1, 0b0100)
                .unwrap_or(Status::Fatal)
        },
        |s| {
            s.call_with_nulls(Function::DoStep, 1, 0b1000)
                .unwrap_or(Status::Fatal)
        },
    ];
    cases.extend(steps.map(|f| ("fmi3DoStep", State::StepMode, f)));
    if subject.event_mode {
        let updates: [Call; 6] = [
            |s| {
                s.call_with_nulls(Function::UpdateDiscreteStates, 1, 1)
                    .unwrap_or(Status::Fatal)
            },
            |s| {
                s.call_with_nulls(Function::UpdateDiscreteStates, 1, 2)
                    .unwrap_or(Status::Fatal)
            },
            |s| {
                s.call_with_nulls(Function::UpdateDiscreteStates, 1, 4)
                    .unwrap_or(Status::Fatal)
            },
            |s| {
                s.call_with_nulls(Function::UpdateDiscreteStates, 1, 8)
                    .unwrap_or(Status::Fatal)
            },
            |s| {
                s.call_with_nulls(Function::UpdateDiscreteStates, 1, 16)
                    .unwrap_or(Status::Fatal)
            },
            |s| {
                s.call_with_nulls(Function::UpdateDiscreteStates, 1, 32)
                    .unwrap_or(Status::Fatal)
            },
        ];
        cases.extend(updates.map(|f| ("fmi3UpdateDiscreteStates", State::EventMode, f)));
    }
    cases
}

/// NULL for every pointer argument (with a positive length where there is one): fmi3Error,
/// logged naming the function, the instance Terminated, nothing written; fmi3FreeFMUState of a
/// NULL state is ignored.
pub fn null_arguments(subject: &Subject) -> Result<(), String> {
    let mut failures = Vec::new();
    for (i, (function, state, case)) in null_cases(subject).into_iter().enumerate() {
        let mut session = Session::in_state(subject, state)?;
        session.log.clear();
        let got = case(&mut session);
        if let Err(error) = refused(
            &mut session,
            got,
            function,
            &["NULL"],
            &format!("case {i}: {function} with a NULL pointer"),
        ) {
            failures.push(error);
        }
    }
    // Every Get and Set, of every type: NULL value references with nValueReferences = 1, and
    // (where the values are read or written: Float64, Int64, Boolean) NULL values with
    // nValues = 1.
    for row in &TABLE[Function::GetFloat32 as usize..=Function::SetClock as usize] {
        let state = if row.allowed.contains(State::StepMode) {
            State::StepMode
        } else if subject.event_mode {
            State::EventMode
        } else {
            continue;
        };
        let typed = matches!(
            row.function,
            Function::GetFloat64
                | Function::GetInt64
                | Function::GetBoolean
                | Function::SetFloat64
                | Function::SetInt64
                | Function::SetBoolean
        );
        let masks: &[u8] = if typed { &[0b01, 0b10] } else { &[0b01] };
        for &nulls in masks {
            let mut session = Session::in_state(subject, state)?;
            session.log.clear();
            let got = session
                .call_with_nulls(row.function, 1, nulls)
                .unwrap_or(Status::Fatal);
            let what = if nulls == 0b01 {
                "NULL valueReferences"
            } else {
                "NULL values"
            };
            if let Err(error) = refused(
                &mut session,
                got,
                row.name,
                &["NULL"],
                &format!("{} with {what} and a length of 1", row.name),
            ) {
                failures.push(error);
            }
        }
    }
    let mut session = Session::in_state(subject, State::StepMode)?;
    let mut no_state: sys::fmi3FMUState = ptr::null_mut();
    if session.free_fmu_state(&mut no_state) != Status::Ok {
        failures.push("fmi3FreeFMUState(&NULL) is not ignored".into());
    }
    if session.step() != Status::Ok {
        failures.push(format!(
            "fmi3DoStep after fmi3FreeFMUState(&NULL) failed; log:\n{}",
            session.log.dump()
        ));
    }
    collect(failures)
}

/// nValueReferences = 0 and nValues = 0 with NULL arrays is fmi3OK for every Get and Set, of
/// every type, in every state that allows it, and changes nothing.
pub fn empty_arrays_with_null_pointers(subject: &Subject) -> Result<(), String> {
    let mut failures = Vec::new();
    // fmi3GetFloat32 … fmi3SetClock, in the header's order.
    let functions: Vec<Function> = TABLE
        [Function::GetFloat32 as usize..=Function::SetClock as usize]
        .iter()
        .map(|row| row.function)
        .collect();
    ensure!(
        functions.len() == 28,
        "{} Get/Set functions",
        functions.len()
    );
    for (state, event_mode_used) in reachable(subject) {
        if state == State::Fatal {
            continue;
        }
        let mut session = Session::in_state_with(subject, state, event_mode_used)?;
        for &function in functions.iter().filter(|f| f.allowed_in(state)) {
            let got = call(&mut session, function, false)?;
            if got != Status::Ok {
                failures.push(format!(
                    "{function}(nvr = 0, NULL) in {state}: {}; log:\n{}",
                    got.name(),
                    session.log.dump()
                ));
            }
        }
        match session.reported_state() {
            Ok(now) if now == state => {}
            other => failures.push(format!("after the empty calls in {state}: {other:?}")),
        }
    }
    collect(failures)
}

// ---- values --------------------------------------------------------------------------------

/// nValues must equal the elements the value references name: too few, too many and zero are
/// refused with both counts named, and a refused Get writes nothing, a refused Set sets nothing.
pub fn value_counts_match_the_elements(subject: &Subject) -> Result<(), String> {
    let mut failures = Vec::new();
    let mut session = Session::in_state(subject, State::InitializationMode)?;
    let restorer = Restorer::take(&mut session)?;
    for base in [BaseType::Real, BaseType::Integer, BaseType::Boolean] {
        // The widest variable of this type, and one settable now.
        let Some(widest) = subject
            .select(base, |_| true)
            .into_iter()
            .max_by_key(|v| v.elements())
        else {
            continue;
        };
        let settable = subject
            .select(base, |v| settable_now(v, State::InitializationMode))
            .into_iter()
            .max_by_key(|v| v.elements());
        let (get_name, set_name) = match base {
            BaseType::Real => ("fmi3GetFloat64", "fmi3SetFloat64"),
            BaseType::Integer => ("fmi3GetInt64", "fmi3SetInt64"),
            BaseType::Boolean => ("fmi3GetBoolean", "fmi3SetBoolean"),
        };
        let elements = widest.elements();
        for n in [elements - 1, elements + 1, 0, 2 * elements] {
            if n == elements {
                continue;
            }
            session.log.clear();
            let got = match base {
                BaseType::Real => session.get_float64_n(&[widest.vr], n).err(),
                BaseType::Integer => session.get_int64_n(&[widest.vr], n).err(),
                BaseType::Boolean => session.get_boolean_bytes_n(&[widest.vr], n).err(),
            }
            .unwrap_or(Status::Ok);
            let what = format!(
                "{get_name}({}) with nValues = {n} of {elements}",
                widest.name
            );
            let counts = [format!("nValues = {n}"), format!("name {elements} values")];
            let needles: Vec<&str> = counts.iter().map(String::as_str).collect();
            if let Err(error) = refused(&mut session, got, get_name, &needles, &what) {
                failures.push(error);
            }
            restorer.restore(&mut session)?;
        }
        // A refused Get writes nothing: a buffer longer than the elements keeps its sentinels.
        let mut sentinel = vec![-7.0f64; elements + 1];
        let vr = widest.vr;
        if base == BaseType::Real {
            // SAFETY: a valid value reference and a writable array of elements + 1 values.
            let got = status(unsafe {
                (subject.api.get_float64)(session.c, &vr, 1, sentinel.as_mut_ptr(), elements + 1)
            });
            if got != Status::Error || sentinel.iter().any(|&v| v != -7.0) {
                failures.push(format!(
                    "{get_name}({}) with one value too many: {} and values written",
                    widest.name,
                    got.name()
                ));
            }
            restorer.restore(&mut session)?;
        }
        let Some(settable) = settable else { continue };
        let elements = settable.elements();
        let Some(other) = settable.other_values() else {
            continue;
        };
        for n in [elements - 1, elements + 1] {
            let mut values = other.clone();
            values.resize(n, other[0]);
            session.log.clear();
            let got = match base {
                BaseType::Real => session.set_float64(&[settable.vr], &values),
                BaseType::Integer => {
                    let ints: Vec<i64> = values.iter().map(|&v| v as i64).collect();
                    session.set_int64(&[settable.vr], &ints)
                }
                BaseType::Boolean => {
                    let bytes: Vec<u8> = values.iter().map(|&v| u8::from(v != 0.0)).collect();
                    session.set_boolean_bytes(&[settable.vr], &bytes)
                }
            };
            let what = format!(
                "{set_name}({}) with nValues = {n} of {elements}",
                settable.name
            );
            let count = format!("nValues = {n}");
            if let Err(error) = refused(&mut session, got, set_name, &[&count], &what) {
                failures.push(error);
            }
            match session.get_value(settable) {
                Ok(now) if now == settable.start => {}
                other => failures.push(format!("{what}: refused, but the value is now {other:?}")),
            }
            restorer.restore(&mut session)?;
        }
    }
    // Two value references: nValues is their sum.
    if let [a, b, ..] = subject.vrs(BaseType::Real, |_| true)[..] {
        let n = subject.elements_of(&[a, b]);
        if session.get_float64_n(&[a, b], n).is_err() {
            failures.push(format!(
                "fmi3GetFloat64 of two variables with nValues = {n} refused; log:\n{}",
                session.log.dump()
            ));
        }
        session.log.clear();
        let got = session
            .get_float64_n(&[a, b], n - 1)
            .err()
            .unwrap_or(Status::Ok);
        if let Err(error) = refused(
            &mut session,
            got,
            "fmi3GetFloat64",
            &[&format!("nValues = {}", n - 1)],
            "two variables with one value too few",
        ) {
            failures.push(error);
        }
    }
    collect(failures)
}

/// An unknown value reference, alone or among valid ones, is refused naming it, and nothing is
/// applied or written; a value reference of another type is refused naming both types.
pub fn unknown_value_references(subject: &Subject) -> Result<(), String> {
    let mut failures = Vec::new();
    let mut session = Session::in_state(subject, State::InitializationMode)?;
    let restorer = Restorer::take(&mut session)?;
    let unknowns = [subject.unknown_vr(), u32::MAX];
    for unknown in unknowns {
        let needle = format!("value reference {unknown}");
        let calls: [(&str, CallWithVr); 6] = [
            ("fmi3GetFloat64", |s, vr| {
                s.get_float64_n(&[vr], 1).err().unwrap_or(Status::Ok)
            }),
            ("fmi3GetInt64", |s, vr| {
                s.get_int64_n(&[vr], 1).err().unwrap_or(Status::Ok)
            }),
            ("fmi3GetBoolean", |s, vr| {
                s.get_boolean_bytes_n(&[vr], 1).err().unwrap_or(Status::Ok)
            }),
            ("fmi3SetFloat64", |s, vr| s.set_float64(&[vr], &[0.0])),
            ("fmi3SetInt64", |s, vr| s.set_int64(&[vr], &[0])),
            ("fmi3SetBoolean", |s, vr| s.set_boolean_bytes(&[vr], &[0])),
        ];
        for (function, make) in calls {
            session.log.clear();
            let got = make(&mut session, unknown);
            if let Err(error) = refused(
                &mut session,
                got,
                function,
                &[&needle],
                &format!("{function} of {needle}"),
            ) {
                failures.push(error);
            }
            restorer.restore(&mut session)?;
        }
    }
    // Mixed with a valid, settable one: nothing applied; a refused Get writes nothing.
    let unknown = subject.unknown_vr();
    for base in [BaseType::Real, BaseType::Integer, BaseType::Boolean] {
        let Some(valid) = subject
            .select(base, |v| settable_now(v, State::InitializationMode))
            .into_iter()
            .next()
        else {
            continue;
        };
        let Some(mut values) = valid.other_values() else {
            continue;
        };
        values.push(0.0);
        let vrs = [valid.vr, unknown];
        session.log.clear();
        let got = match base {
            BaseType::Real => session.set_float64(&vrs, &values),
            BaseType::Integer => {
                let ints: Vec<i64> = values.iter().map(|&v| v as i64).collect();
                session.set_int64(&vrs, &ints)
            }
            BaseType::Boolean => {
                let bytes: Vec<u8> = values.iter().map(|&v| u8::from(v != 0.0)).collect();
                session.set_boolean_bytes(&vrs, &bytes)
            }
        };
        if got != Status::Error {
            failures.push(format!("set [{}, {unknown}]: {}", valid.name, got.name()));
        }
        match session.get_value(valid) {
            Ok(now) if now == valid.start => {}
            other => failures.push(format!(
                "a refused mixed set changed {} to {other:?} (start {:?})",
                valid.name, valid.start
            )),
        }
        restorer.restore(&mut session)?;
        let n = values.len();
        let mut sentinel = vec![-7.0f64; n];
        let mut sentinel_int = vec![-7i64; n];
        let mut sentinel_bytes = vec![7u8; n];
        // SAFETY: arrays of `n` elements, the values written as whole bytes for Booleans.
        let got = status(unsafe {
            match base {
                BaseType::Real => {
                    (subject.api.get_float64)(session.c, vrs.as_ptr(), 2, sentinel.as_mut_ptr(), n)
                }
                BaseType::Integer => (subject.api.get_int64)(
                    session.c,
                    vrs.as_ptr(),
                    2,
                    sentinel_int.as_mut_ptr(),
                    n,
                ),
                BaseType::Boolean => (subject.api.get_boolean)(
                    session.c,
                    vrs.as_ptr(),
                    2,
                    sentinel_bytes.as_mut_ptr().cast(),
                    n,
                ),
            }
        });
        if got != Status::Error
            || sentinel.iter().any(|&v| v != -7.0)
            || sentinel_int.iter().any(|&v| v != -7)
            || sentinel_bytes.iter().any(|&v| v != 7)
        {
            failures.push(format!(
                "get [{}, {unknown}]: {} and values written",
                valid.name,
                got.name()
            ));
        }
        restorer.restore(&mut session)?;
    }
    // A value reference of another type.
    let typed: Vec<(&VariableInfo, &str)> = [BaseType::Real, BaseType::Integer, BaseType::Boolean]
        .into_iter()
        .filter_map(|base| subject.select(base, |_| true).first().copied())
        .map(|v| (v, v.type_name))
        .collect();
    for (variable, type_name) in &typed {
        for (function, other_type) in [
            ("fmi3GetFloat64", "Float64"),
            ("fmi3GetInt64", "Int64"),
            ("fmi3GetBoolean", "Boolean"),
        ] {
            if *type_name == other_type {
                continue;
            }
            session.log.clear();
            let vrs = [variable.vr];
            let n = variable.elements();
            let got = match other_type {
                "Float64" => session.get_float64_n(&vrs, n).err(),
                "Int64" => session.get_int64_n(&vrs, n).err(),
                _ => session.get_boolean_bytes_n(&vrs, n).err(),
            }
            .unwrap_or(Status::Ok);
            if let Err(error) = refused(
                &mut session,
                got,
                function,
                &[&variable.name, other_type, type_name],
                &format!("{function} of {} ({type_name})", variable.name),
            ) {
                failures.push(error);
            }
            restorer.restore(&mut session)?;
        }
    }
    expect(
        session.exit_initialization(),
        Status::Ok,
        "fmi3ExitInitializationMode after the refusals",
    )
    .map_err(|e| format!("{e}; log:\n{}", session.log.dump()))?;
    collect(failures)
}

/// `time` is value reference 0: fmi3GetFloat64 gives the instance's time (startTime in
/// Initialization Mode, point + h after a step, in every state that allows a Get); setting it,
/// and reading it as another type, is refused.
pub fn time_is_value_reference_0(subject: &Subject) -> Result<(), String> {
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

/// fmi3Get/Set of every type these FMUs have no variable of is refused when it names value
/// references (whatever they are), naming the type; with none it is fmi3OK
/// ([`empty_arrays_with_null_pointers`]), but nValues > 0 with no value reference is refused.
pub fn absent_types_refused(subject: &Subject) -> Result<(), String> {
    use Function as F;
    let mut failures = Vec::new();
    let absent = [
        (F::GetFloat32, "Float32"),
        (F::GetInt8, "Int8"),
        (F::GetUInt8, "UInt8"),
        (F::GetInt16, "Int16"),
        (F::GetUInt16, "UInt16"),
        (F::GetInt32, "Int32"),
        (F::GetUInt32, "UInt32"),
        (F::GetUInt64, "UInt64"),
        (F::GetString, "String"),
        (F::GetBinary, "Binary"),
        (F::GetClock, "Clock"),
        (F::SetFloat32, "Float32"),
        (F::SetInt8, "Int8"),
        (F::SetUInt8, "UInt8"),
        (F::SetInt16, "Int16"),
        (F::SetUInt16, "UInt16"),
        (F::SetInt32, "Int32"),
        (F::SetUInt32, "UInt32"),
        (F::SetUInt64, "UInt64"),
        (F::SetString, "String"),
        (F::SetBinary, "Binary"),
        (F::SetClock, "Clock"),
    ];
    let named = subject.variables.first().map_or(1, |v| v.vr);
    for (function, type_name) in absent {
        let state = if matches!(function, F::GetClock | F::SetClock) {
            if !subject.event_mode {
                continue;
            }
            State::EventMode
        } else {
            State::StepMode
        };
        for vr in [named, 0, subject.unknown_vr()] {
            let mut session = Session::in_state(subject, state)?;
            session.log.clear();
            // Value reference `vr` in the scratch arrays of one element.
            let got = call_with_vr(&mut session, function, vr);
            if let Err(error) = refused(
                &mut session,
                got,
                function.name(),
                &[type_name],
                &format!("{function}([{vr}])"),
            ) {
                failures.push(error);
            }
        }
        if !matches!(function, F::GetClock | F::SetClock) {
            let mut session = Session::in_state(subject, state)?;
            session.log.clear();
            let got = call_with_counts(&mut session, function, 0, 3);
            if let Err(error) = refused(
                &mut session,
                got,
                function.name(),
                &["nValues = 3"],
                &format!("{function} of no value reference with nValues = 3"),
            ) {
                failures.push(error);
            }
        }
    }
    collect(failures)
}

/// A Get or Set of an absent type with one value reference `vr` and one value.
fn call_with_vr(session: &mut Session<'_>, function: Function, vr: u32) -> Status {
    use Function as F;
    let api = session.subject.api.clone();
    let c = session.c;
    let vrs = [vr];
    let p = vrs.as_ptr();
    let mut f32s = [0.0f32];
    let mut i8s = [0i8];
    let mut u8s = [0u8];
    let mut i16s = [0i16];
    let mut u16s = [0u16];
    let mut i32s = [0i32];
    let mut u32s = [0u32];
    let mut u64s = [0u64];
    let mut strings: [sys::fmi3String; 1] = [c"text".as_ptr()];
    let mut sizes = [1usize];
    let mut binaries: [sys::fmi3Binary; 1] = [u8s.as_ptr()];
    let mut clocks = [0u8];
    // SAFETY: one value reference and one writable or readable value of the function's type;
    // Clock values are bytes of 0 (false).
    status(unsafe {
        match function {
            F::GetFloat32 => (api.get_float32)(c, p, 1, f32s.as_mut_ptr(), 1),
            F::GetInt8 => (api.get_int8)(c, p, 1, i8s.as_mut_ptr(), 1),
            F::GetUInt8 => (api.get_uint8)(c, p, 1, u8s.as_mut_ptr(), 1),
            F::GetInt16 => (api.get_int16)(c, p, 1, i16s.as_mut_ptr(), 1),
            F::GetUInt16 => (api.get_uint16)(c, p, 1, u16s.as_mut_ptr(), 1),
            F::GetInt32 => (api.get_int32)(c, p, 1, i32s.as_mut_ptr(), 1),
            F::GetUInt32 => (api.get_uint32)(c, p, 1, u32s.as_mut_ptr(), 1),
            F::GetUInt64 => (api.get_uint64)(c, p, 1, u64s.as_mut_ptr(), 1),
            F::GetString => (api.get_string)(c, p, 1, strings.as_mut_ptr(), 1),
            F::GetBinary => (api.get_binary)(c, p, 1, sizes.as_mut_ptr(), binaries.as_mut_ptr(), 1),
            F::GetClock => (api.get_clock)(c, p, 1, clocks.as_mut_ptr().cast()),
            F::SetFloat32 => (api.set_float32)(c, p, 1, f32s.as_ptr(), 1),
            F::SetInt8 => (api.set_int8)(c, p, 1, i8s.as_ptr(), 1),
            F::SetUInt8 => (api.set_uint8)(c, p, 1, u8s.as_ptr(), 1),
            F::SetInt16 => (api.set_int16)(c, p, 1, i16s.as_ptr(), 1),
            F::SetUInt16 => (api.set_uint16)(c, p, 1, u16s.as_ptr(), 1),
            F::SetInt32 => (api.set_int32)(c, p, 1, i32s.as_ptr(), 1),
            F::SetUInt32 => (api.set_uint32)(c, p, 1, u32s.as_ptr(), 1),
            F::SetUInt64 => (api.set_uint64)(c, p, 1, u64s.as_ptr(), 1),
            F::SetString => (api.set_string)(c, p, 1, strings.as_ptr(), 1),
            F::SetBinary => (api.set_binary)(c, p, 1, sizes.as_ptr(), binaries.as_ptr(), 1),
            F::SetClock => (api.set_clock)(c, p, 1, clocks.as_ptr().cast()),
            _ => return Status::Fatal,
        }
    })
}

/// A Get or Set of an absent type with `n_vrs` value references (NULL when 0) and nValues
/// `n_values` (the values array is never read by these FMUs when no value reference is named;
/// a scratch array of `n_values` is passed anyway).
fn call_with_counts(
    session: &mut Session<'_>,
    function: Function,
    n_vrs: usize,
    n_values: usize,
) -> Status {
    use Function as F;
    let api = session.subject.api.clone();
    let c = session.c;
    let vrs = vec![0u32; n_vrs];
    let p = if n_vrs == 0 {
        ptr::null()
    } else {
        vrs.as_ptr()
    };
    let n = n_values.max(1);
    let mut f32s = vec![0.0f32; n];
    let mut i8s = vec![0i8; n];
    let mut u8s = vec![0u8; n];
    let mut i16s = vec![0i16; n];
    let mut u16s = vec![0u16; n];
    let mut i32s = vec![0i32; n];
    let mut u32s = vec![0u32; n];
    let mut u64s = vec![0u64; n];
    let mut strings: Vec<sys::fmi3String> = vec![c"text".as_ptr(); n];
    let mut sizes = vec![0usize; n];
    let mut binaries: Vec<sys::fmi3Binary> = vec![u8s.as_ptr(); n];
    let k = n_vrs;
    let m = n_values;
    // SAFETY: `k` value references (NULL when 0) and arrays of at least `m` values.
    status(unsafe {
        match function {
            F::GetFloat32 => (api.get_float32)(c, p, k, f32s.as_mut_ptr(), m),
            F::GetInt8 => (api.get_int8)(c, p, k, i8s.as_mut_ptr(), m),
            F::GetUInt8 => (api.get_uint8)(c, p, k, u8s.as_mut_ptr(), m),
            F::GetInt16 => (api.get_int16)(c, p, k, i16s.as_mut_ptr(), m),
            F::GetUInt16 => (api.get_uint16)(c, p, k, u16s.as_mut_ptr(), m),
            F::GetInt32 => (api.get_int32)(c, p, k, i32s.as_mut_ptr(), m),
            F::GetUInt32 => (api.get_uint32)(c, p, k, u32s.as_mut_ptr(), m),
            F::GetUInt64 => (api.get_uint64)(c, p, k, u64s.as_mut_ptr(), m),
            F::GetString => (api.get_string)(c, p, k, strings.as_mut_ptr(), m),
            F::GetBinary => (api.get_binary)(c, p, k, sizes.as_mut_ptr(), binaries.as_mut_ptr(), m),
            F::SetFloat32 => (api.set_float32)(c, p, k, f32s.as_ptr(), m),
            F::SetInt8 => (api.set_int8)(c, p, k, i8s.as_ptr(), m),
            F::SetUInt8 => (api.set_uint8)(c, p, k, u8s.as_ptr(), m),
            F::SetInt16 => (api.set_int16)(c, p, k, i16s.as_ptr(), m),
            F::SetUInt16 => (api.set_uint16)(c, p, k, u16s.as_ptr(), m),
            F::SetInt32 => (api.set_int32)(c, p, k, i32s.as_ptr(), m),
            F::SetUInt32 => (api.set_uint32)(c, p, k, u32s.as_ptr(), m),
            F::SetUInt64 => (api.set_uint64)(c, p, k, u64s.as_ptr(), m),
            F::SetString => (api.set_string)(c, p, k, strings.as_ptr(), m),
            F::SetBinary => (api.set_binary)(c, p, k, sizes.as_ptr(), binaries.as_ptr(), m),
            _ => return Status::Fatal,
        }
    })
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
pub fn non_finite_values_refused(subject: &Subject) -> Result<(), String> {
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
pub fn value_rules(subject: &Subject) -> Result<(), String> {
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
pub fn set_rules_by_causality_and_variability(subject: &Subject) -> Result<(), String> {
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

// ---- reset and FMU states ------------------------------------------------------------------

/// fmi3Reset: start values back, time back, debug categories kept, earlier FMU states still
/// valid, and a run after fmi3Reset is bit-equal to a fresh instance's.
pub fn reset_restores_a_fresh_instance(subject: &Subject) -> Result<(), String> {
    let steps = subject.steps;
    let mut fresh = Session::in_state(subject, State::StepMode)?;
    let expected = fresh.run(steps, 0)?;

    let mut used = Session::in_state(subject, State::InitializationMode)?;
    for variable in subject
        .variables
        .iter()
        .filter(|v| settable_now(v, State::InitializationMode))
    {
        if let Some(other) = variable.other_values() {
            expect(
                used.set_value(variable, &other),
                Status::Ok,
                &format!("setting {}", variable.name),
            )
            .map_err(|e| format!("{e}; log:\n{}", used.log.dump()))?;
        }
    }
    // The changed parameters may not pass initialization together; only the reset matters.
    expect(
        used.reset(),
        Status::Ok,
        "fmi3Reset from InitializationMode",
    )?;
    ensure!(
        used.reported_state()? == State::Instantiated,
        "fmi3Reset did not lead to Instantiated"
    );
    used.drive_to(State::InitializationMode)?;
    for variable in subject
        .variables
        .iter()
        .filter(|v| !v.causality.is_output())
    {
        match used.get_value(variable) {
            Ok(value)
                if value
                    .iter()
                    .zip(&variable.start)
                    .all(|(a, b)| a.to_bits() == b.to_bits()) => {}
            other => {
                return Err(format!(
                    "after fmi3Reset {} = {other:?}, start value {:?}",
                    variable.name, variable.start
                ))
            }
        }
    }
    expect(
        used.exit_initialization(),
        Status::Ok,
        "fmi3ExitInitializationMode",
    )?;
    used.run(steps / 2 + 1, 1)?;
    let taken_at = used.time;
    let state = used.take_fmu_state()?;
    let continuation = used.run(3, 2)?;
    // Keep only logAll: after the reset it must still be the only category on.
    expect(
        used.set_debug_logging(false, None),
        Status::Ok,
        "fmi3SetDebugLogging(off)",
    )?;
    expect(
        used.set_debug_logging(true, Some(&["logAll"])),
        Status::Ok,
        "fmi3SetDebugLogging(on, logAll)",
    )?;
    expect(used.reset(), Status::Ok, "fmi3Reset from StepMode")?;
    used.log.clear();
    used.drive_to(State::StepMode)?;
    let entries = used.log.take();
    ensure!(
        !entries.is_empty()
            && entries
                .iter()
                .all(|e| e.category.as_deref() == Some("logAll")),
        "after fmi3Reset the debug categories changed; log:\n{}",
        entries
            .iter()
            .map(|e| format!("{:?} {}", e.category, e.text()))
            .collect::<Vec<_>>()
            .join("\n")
    );
    expect(
        used.set_debug_logging(false, None),
        Status::Ok,
        "fmi3SetDebugLogging(off)",
    )?;
    let after = used.run(steps, 0)?;
    ensure!(
        after == expected,
        "a run after fmi3Reset differs from a fresh instance's run"
    );
    // The FMU state taken before the reset is still valid.
    expect(
        used.set_fmu_state(state),
        Status::Ok,
        "fmi3SetFMUState of a state taken before fmi3Reset",
    )?;
    used.time = taken_at;
    ensure!(
        used.get_float64(&[0]).ok() == Some(vec![taken_at]),
        "fmi3SetFMUState did not restore the time"
    );
    let again = used.run(3, 2)?;
    ensure!(
        again == continuation,
        "a state taken before fmi3Reset does not continue as it did"
    );
    // From Terminated too.
    expect(used.terminate(), Status::Ok, "fmi3Terminate")?;
    expect(used.reset(), Status::Ok, "fmi3Reset from Terminated")?;
    used.drive_to(State::StepMode)?;
    ensure!(
        used.run(steps, 0)? == expected,
        "a run after fmi3Terminate + fmi3Reset differs from a fresh instance's run"
    );
    Ok(())
}

/// Get a state, step, set it back, step again: bit-equal; a state restores the
/// calling-sequence state it was taken in (Initialization Mode, Event Mode, Terminated).
pub fn fmu_state_round_trip(subject: &Subject) -> Result<(), String> {
    let mut session = Session::in_state(subject, State::StepMode)?;
    session.run(subject.steps / 2, 0)?;
    let taken_at = session.time;
    let before = session.snapshot()?;
    let state = session.take_fmu_state()?;
    let first = session.run(subject.steps, 1)?;
    expect(session.set_fmu_state(state), Status::Ok, "fmi3SetFMUState")?;
    session.time = taken_at;
    ensure!(
        session.snapshot()? == before,
        "fmi3SetFMUState did not restore every value"
    );
    let second = session.run(subject.steps, 1)?;
    ensure!(
        first == second,
        "the run after fmi3SetFMUState differs from the first run"
    );
    let mut states = vec![
        (State::InitializationMode, false),
        (State::Terminated, false),
    ];
    if subject.event_mode {
        states.push((State::EventMode, true));
    }
    for (state, event_mode_used) in states {
        let mut early = Session::in_state_with(subject, state, event_mode_used)?;
        let taken = early.take_fmu_state()?;
        expect(early.reset(), Status::Ok, "fmi3Reset")?;
        early.drive_to(State::StepMode)?;
        early.run(2, 0)?;
        expect(
            early.set_fmu_state(taken),
            Status::Ok,
            &format!("fmi3SetFMUState of a {state} state"),
        )?;
        let reported = early.reported_state()?;
        ensure!(
            reported == state,
            "restored a {state} state, now in {reported}"
        );
    }
    Ok(())
}

/// fmi3GetFMUState with a non-NULL *state overwrites it; fmi3FreeFMUState frees and NULLs it;
/// a freed state is refused afterwards; fmi3FreeInstance frees the states never freed.
pub fn fmu_state_overwrite_and_free(subject: &Subject) -> Result<(), String> {
    let mut session = Session::in_state(subject, State::StepMode)?;
    let mut state = session.take_fmu_state()?;
    let original = state;
    session.run(3, 0)?;
    let later = session.time;
    expect(
        session.get_fmu_state(&mut state),
        Status::Ok,
        "fmi3GetFMUState over an existing state",
    )?;
    ensure!(
        state == original,
        "fmi3GetFMUState over an existing state returned another pointer"
    );
    session.run(2, 0)?;
    expect(session.set_fmu_state(state), Status::Ok, "fmi3SetFMUState")?;
    ensure!(
        session.get_float64(&[0]).ok() == Some(vec![later]),
        "the overwritten state does not hold the later time"
    );
    expect(
        session.free_fmu_state(&mut state),
        Status::Ok,
        "fmi3FreeFMUState",
    )?;
    ensure!(
        state.is_null(),
        "fmi3FreeFMUState did not set *state to NULL"
    );
    session.log.clear();
    let got = session.set_fmu_state(original);
    refused(
        &mut session,
        got,
        "fmi3SetFMUState",
        &["not an FMU state of this instance"],
        "fmi3SetFMUState of a freed state",
    )?;
    let mut stale_slot = original;
    ensure!(
        session.free_fmu_state(&mut stale_slot) == Status::Error && stale_slot == original,
        "fmi3FreeFMUState of a freed state was accepted"
    );
    expect(session.reset(), Status::Ok, "fmi3Reset")?;
    session.drive_to(State::StepMode)?;
    for _ in 0..3 {
        session.take_fmu_state()?;
    }
    session.free();
    Ok(())
}

/// Serialize, deserialize, set: bit-equal runs, in another instance too; serializing is
/// deterministic; deserializing over an existing state overwrites it.
pub fn serialized_state_round_trip(subject: &Subject) -> Result<(), String> {
    let mut session = Session::in_state(subject, State::StepMode)?;
    session.run(subject.steps / 2, 0)?;
    let taken_at = session.time;
    let state = session.take_fmu_state()?;
    let blob = session.serialize(state)?;
    ensure!(
        session.serialize(state)? == blob,
        "serializing the same state twice differs"
    );
    let first = session.run(subject.steps, 1)?;

    let mut other = Session::in_state(subject, State::Instantiated)?;
    let mut restored = ptr::null_mut();
    expect(
        other.deserialize(&blob, &mut restored),
        Status::Ok,
        "fmi3DeserializeFMUState",
    )?;
    ensure!(
        !restored.is_null(),
        "fmi3DeserializeFMUState returned fmi3OK and NULL"
    );
    ensure!(
        other.serialize(restored)? == blob,
        "deserialize + serialize changes the blob"
    );
    expect(
        other.set_fmu_state(restored),
        Status::Ok,
        "fmi3SetFMUState of a deserialized state",
    )?;
    other.time = taken_at;
    let second = other.run(subject.steps, 1)?;
    ensure!(
        first == second,
        "the run from the deserialized state differs"
    );

    let mut slot = session.take_fmu_state()?;
    let kept = slot;
    expect(
        session.deserialize(&blob, &mut slot),
        Status::Ok,
        "fmi3DeserializeFMUState over a state",
    )?;
    ensure!(
        slot == kept,
        "fmi3DeserializeFMUState over a state returned another pointer"
    );
    expect(session.set_fmu_state(slot), Status::Ok, "fmi3SetFMUState")?;
    ensure!(
        session.get_float64(&[0]).ok() == Some(vec![taken_at]),
        "the state deserialized over another does not hold its time"
    );
    Ok(())
}

/// A corrupted byte anywhere, a truncated or padded blob, a foreign token, another format
/// version, the FMI 2.0 blob of the same state, a payload that does not decode: refused and
/// logged, no state written, the existing state and the values unchanged; the instance is
/// Terminated, and its own FMU state brings it back.
pub fn bad_serialized_states_refused(subject: &Subject) -> Result<(), String> {
    let mut session = Session::in_state(subject, State::StepMode)?;
    session.run(3, 0)?;
    let state = session.take_fmu_state()?;
    let blob = session.serialize(state)?;
    let before = session.snapshot()?;
    let mut failures = Vec::new();

    let mut bad_blobs: Vec<(String, Vec<u8>)> = Vec::new();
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
    let encode = |standard, version, identity: &str, payload: &[u8]| {
        fmu_state::encode(standard, version, identity, payload)
    };
    bad_blobs.push((
        "a foreign instantiationToken".into(),
        encode(
            fmu_state::FMI3,
            fmu_state::FORMAT_VERSION,
            "{00000000-0000-0000-0000-000000000000}",
            &payload,
        ),
    ));
    bad_blobs.push((
        "another format version".into(),
        encode(
            fmu_state::FMI3,
            fmu_state::FORMAT_VERSION + 1,
            &subject.token,
            &payload,
        ),
    ));
    bad_blobs.push((
        "the same state written as an FMI 2.0 blob".into(),
        encode(
            fmu_state::FMI2,
            fmu_state::FORMAT_VERSION,
            &subject.token,
            &payload,
        ),
    ));
    bad_blobs.push((
        "an empty payload".into(),
        encode(
            fmu_state::FMI3,
            fmu_state::FORMAT_VERSION,
            &subject.token,
            b"{}",
        ),
    ));
    let good = encode(
        fmu_state::FMI3,
        fmu_state::FORMAT_VERSION,
        &subject.token,
        &payload,
    );
    ensure!(
        good == blob,
        "the suite's encoder disagrees with the FMU's serializer"
    );
    let mut check = ptr::null_mut();
    expect(
        session.deserialize(&good, &mut check),
        Status::Ok,
        "fmi3DeserializeFMUState of a valid blob",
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
        if !session.log.has_error_of("fmi3DeserializeFMUState") {
            failures.push(format!("{what}: refused without a log line"));
        }
        let kept = existing;
        if session.deserialize(bad, &mut existing) != Status::Error || existing != kept {
            failures.push(format!(
                "{what}: over an existing state, not refused or pointer changed"
            ));
        }
    }
    match session.reported_state() {
        Ok(State::TerminatedByError) => {}
        other => failures.push(format!("after the refusals the instance is in {other:?}")),
    }
    ensure!(
        session.serialize(existing)? == existing_before,
        "a refused fmi3DeserializeFMUState changed the existing state"
    );
    ensure!(
        session.snapshot()? == before,
        "a refused fmi3DeserializeFMUState changed the instance"
    );
    expect(
        session.set_fmu_state(state),
        Status::Ok,
        "fmi3SetFMUState after the refusals",
    )?;
    if let Err(error) = expect(session.step(), Status::Ok, "fmi3DoStep after the refusals") {
        failures.push(error);
    }
    collect(failures)
}

/// FMU state pointers that this instance did not hand out are refused without being used.
pub fn foreign_fmu_state_pointers_refused(subject: &Subject) -> Result<(), String> {
    let mut a = Session::in_state(subject, State::StepMode)?;
    let mut b = Session::in_state(subject, State::StepMode)?;
    let b_restorer = Restorer::take(&mut b)?;
    let a_state = a.take_fmu_state()?;
    let mut on_stack = [0u64; 8];
    let fake: sys::fmi3FMUState = on_stack.as_mut_ptr().cast();
    let mut failures = Vec::new();
    for (what, pointer) in [
        ("another instance's state", a_state),
        ("a stack address", fake),
    ] {
        b.log.clear();
        let got = b.set_fmu_state(pointer);
        if let Err(error) = refused(
            &mut b,
            got,
            "fmi3SetFMUState",
            &["not an FMU state of this instance"],
            &format!("fmi3SetFMUState of {what}"),
        ) {
            failures.push(error);
        }
        let mut slot = pointer;
        if b.free_fmu_state(&mut slot) != Status::Error || slot != pointer {
            failures.push(format!("fmi3FreeFMUState accepted {what}"));
        }
        let mut slot = pointer;
        if b.get_fmu_state(&mut slot) != Status::Error || slot != pointer {
            failures.push(format!("fmi3GetFMUState overwrote {what}"));
        }
        if b.serialized_size(pointer) != Err(Status::Error) {
            failures.push(format!("fmi3SerializedFMUStateSize accepted {what}"));
        }
        let mut slot = pointer;
        let blob = a.serialize(a_state)?;
        if b.deserialize(&blob, &mut slot) != Status::Error || slot != pointer {
            failures.push(format!("fmi3DeserializeFMUState over {what} was accepted"));
        }
        b_restorer.restore(&mut b)?;
    }
    ensure!(on_stack == [0; 8], "a foreign pointer was written through");
    expect(
        a.set_fmu_state(a_state),
        Status::Ok,
        "fmi3SetFMUState of the instance's own state",
    )?;
    collect(failures)
}

// ---- Step Mode and Event Mode --------------------------------------------------------------

/// FMI 3.0 section 4.2.1: in Step Mode a Get after a Set without fmi3DoStep in between is not
/// allowed. The runtime refuses it where the values read could differ from those before the
/// Set (docs/fmi3.md): after a parameter was set, whatever is read; after an input was set, a
/// read of an output with direct feedthrough (a message that points to Event Mode when the FMU
/// has it). What the Set cannot change is read as before it. After fmi3DoStep every Get is
/// accepted, and a Set that names nothing does not count.
pub fn get_after_set_in_step_mode(subject: &Subject) -> Result<(), String> {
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
pub fn get_after_set_survives_fmu_states(subject: &Subject) -> Result<(), String> {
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

/// With Event Mode (an FMU with `hasEventMode`, instantiated with eventModeUsed): setting the
/// inputs and reading the outputs evaluates the model at the current time; the outputs with
/// feedthrough follow the inputs, the others do not; the evaluation agrees with Step Mode's
/// (the same inputs and state give the same outputs bit for bit); fmi3UpdateDiscreteStates
/// reports nothing to do; fmi3EnterStepMode and fmi3EnterEventMode go back and forth. Without
/// Event Mode: eventModeUsed is refused ([`instantiate_refusals`]) and so is fmi3EnterEventMode
/// ([`enter_event_mode_needs_event_mode_used`]).
pub fn event_mode_feedthrough(subject: &Subject) -> Result<(), String> {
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
pub fn enter_event_mode_needs_event_mode_used(subject: &Subject) -> Result<(), String> {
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

/// An instance instantiated with eventModeUsed = false never enters Event Mode, whatever FMU
/// state it is given: a state taken in Event Mode (by an instance with eventModeUsed) is
/// refused by fmi3SetFMUState, or leaves the instance out of Event Mode.
pub fn fmu_state_keeps_the_instantiation_promise(subject: &Subject) -> Result<(), String> {
    if !subject.event_mode {
        return Ok(());
    }
    let mut with = Session::in_state(subject, State::EventMode)?;
    let state = with.take_fmu_state()?;
    let blob = with.serialize(state)?;
    let mut without = Session::in_state(subject, State::StepMode)?;
    let mut restored = ptr::null_mut();
    let got = without.deserialize(&blob, &mut restored);
    if got != Status::Ok {
        return Ok(());
    }
    let got = without.set_fmu_state(restored);
    if got != Status::Ok {
        return Ok(());
    }
    match without.reported_state()? {
        State::EventMode => Err(
            "an instance instantiated with eventModeUsed = false is in Event Mode after \
             fmi3SetFMUState of a state taken in Event Mode by another instance (FMI 3.0 \
             section 4.2: without eventModeUsed, Event Mode must not be entered)"
                .into(),
        ),
        _ => Ok(()),
    }
}

// ---- several instances ---------------------------------------------------------------------

/// Two instances stepped alternately give exactly what each gives alone.
pub fn two_instances_interleaved(subject: &Subject) -> Result<(), String> {
    let alone_a = Session::in_state(subject, State::StepMode)?.run(subject.steps, 0)?;
    let alone_b = Session::in_state(subject, State::StepMode)?.run(subject.steps, 3)?;
    ensure!(
        alone_a != alone_b,
        "the two input schedules give the same run: the check is void"
    );
    let mut a = Session::in_state(subject, State::StepMode)?;
    let mut b = Session::in_state(subject, State::StepMode)?;
    let (mut trace_a, mut trace_b) = (Vec::new(), Vec::new());
    for k in 0..subject.steps {
        a.apply_inputs(k, 0)?;
        b.apply_inputs(k, 3)?;
        expect(a.step(), Status::Ok, "fmi3DoStep of instance A")?;
        expect(b.step(), Status::Ok, "fmi3DoStep of instance B")?;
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
        .map(|variant| Session::in_state(subject, State::StepMode)?.run(subject.steps * 5, variant))
        .collect::<Result<_, String>>()?;
    let parallel: Vec<Result<Vec<Vec<u64>>, String>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..THREADS)
            .map(|variant| {
                scope.spawn(move || {
                    Session::in_state(subject, State::StepMode)?.run(subject.steps * 5, variant)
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

// ---- time ----------------------------------------------------------------------------------

/// fmi3DoStep's time rule: the communication point within 1e-9·max(1, |t|), h finite and > 0,
/// not past stopTime; a refused step changes nothing but the state (Terminated), and says
/// lastSuccessfulTime = t; an accepted one says t + h, and no event, termination or early
/// return.
pub fn do_step_time_rule(subject: &Subject) -> Result<(), String> {
    let h = subject.step_size;
    let mut failures = Vec::new();
    let mut session = Session::in_state(subject, State::StepMode)?;
    session.run(3, 0)?;
    let t = session.time;
    let before = session.snapshot()?;
    let restorer = Restorer::take(&mut session)?;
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
        let result = session.do_step(point, step);
        if let Err(error) = refused(&mut session, result.status, "fmi3DoStep", &[], what) {
            failures.push(error);
        }
        if result.last_successful_time.to_bits() != t.to_bits() {
            failures.push(format!(
                "{what}: lastSuccessfulTime = {}, not t = {t}",
                result.last_successful_time
            ));
        }
        match session.snapshot() {
            Ok(now) if now == before => {}
            _ => failures.push(format!(
                "{what}: the refused fmi3DoStep changed the instance"
            )),
        }
        restorer.restore(&mut session)?;
    }
    // Within the tolerance: accepted, and the new time is point + h (the master's time wins).
    let point = t + 0.5e-9 * scale;
    let result = session.do_step(point, h);
    expect(result.status, Status::Ok, "fmi3DoStep within the tolerance")?;
    if result.last_successful_time.to_bits() != (point + h).to_bits()
        || session.get_float64(&[0]).ok() != Some(vec![point + h])
    {
        failures.push(format!(
            "after fmi3DoStep(point, h) lastSuccessfulTime = {} and time {:?}, not point + h = {}",
            result.last_successful_time,
            session.get_float64(&[0]),
            point + h
        ));
    }
    if result.event_handling_needed || result.terminate_simulation || result.early_return {
        failures.push(format!("an accepted fmi3DoStep set a flag: {result:?}"));
    }

    // Stop time: 2.5 steps.
    let stop = 2.5 * h;
    let mut bounded = Session::new(subject)?;
    expect(
        bounded.enter_initialization(0.0, Some(stop)),
        Status::Ok,
        "fmi3EnterInitializationMode with a stop time",
    )?;
    expect(
        bounded.exit_initialization(),
        Status::Ok,
        "fmi3ExitInitializationMode",
    )?;
    expect(bounded.step(), Status::Ok, "first step")?;
    expect(bounded.step(), Status::Ok, "second step")?;
    let near_stop = Restorer::take(&mut bounded)?;
    bounded.log.clear();
    let got = bounded.step();
    if let Err(error) = refused(
        &mut bounded,
        got,
        "fmi3DoStep",
        &["stopTime"],
        "a step past stopTime",
    ) {
        failures.push(error);
    }
    near_stop.restore(&mut bounded)?;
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

    // At a large time a small h is lost to rounding (t + h == t): a bad h, refused.
    let mut late = Session::new(subject)?;
    expect(
        late.enter_initialization(1e17, None),
        Status::Ok,
        "fmi3EnterInitializationMode(1e17)",
    )?;
    expect(
        late.exit_initialization(),
        Status::Ok,
        "fmi3ExitInitializationMode",
    )?;
    late.log.clear();
    let got = late.step_by(h);
    if let Err(error) = refused(
        &mut late,
        got,
        "fmi3DoStep",
        &["does not advance the time"],
        "a step that t + h rounds to t",
    ) {
        failures.push(error);
    }
    collect(failures)
}

/// fmi3EnterInitializationMode takes over fmi2SetupExperiment's rule: finite startTime, finite
/// stopTime when defined, stop ≥ start; an undefined stop time and the tolerance are not used;
/// the time is startTime.
pub fn enter_initialization_mode_experiment_rule(subject: &Subject) -> Result<(), String> {
    let mut failures = Vec::new();
    let mut session = Session::new(subject)?;
    for (what, start, stop_defined, stop) in [
        ("startTime = NaN", f64::NAN, false, 0.0),
        ("startTime = inf", f64::INFINITY, false, 0.0),
        ("startTime = -inf", f64::NEG_INFINITY, false, 0.0),
        ("stopTime = NaN", 0.0, true, f64::NAN),
        ("stopTime = inf", 0.0, true, f64::INFINITY),
        ("stopTime < startTime", 1.0, true, 0.5),
    ] {
        session.log.clear();
        let got = session.enter_initialization_with(false, 0.0, start, stop_defined, Some(stop));
        if let Err(error) = refused(&mut session, got, "fmi3EnterInitializationMode", &[], what) {
            failures.push(error);
        }
        expect(session.reset(), Status::Ok, "fmi3Reset after the refusal")?;
    }
    let got = session.enter_initialization_with(true, 1e-6, 0.25, false, Some(f64::NAN));
    if got != Status::Ok {
        failures.push(format!("an undefined NaN stop time: {}", got.name()));
    }
    session.time = 0.25;
    match session.get_float64(&[0]) {
        Ok(t) if t == [0.25] => {}
        other => failures.push(format!("the time after startTime = 0.25 is {other:?}")),
    }
    expect(
        session.exit_initialization(),
        Status::Ok,
        "fmi3ExitInitializationMode",
    )?;
    expect(session.step(), Status::Ok, "fmi3DoStep from startTime")?;
    // stop = start is an experiment of no length: accepted, and any step is past it.
    let mut empty = Session::new(subject)?;
    expect(
        empty.enter_initialization(1.0, Some(1.0)),
        Status::Ok,
        "stopTime = startTime",
    )?;
    collect(failures)
}

// ---- logging -------------------------------------------------------------------------------

/// fmi3SetDebugLogging: refusals logged even with every category off and applying nothing;
/// nCategories = 0 switches all; categories switch what is logged; fmi3Error is always logged,
/// under logStatusError.
pub fn debug_logging(subject: &Subject) -> Result<(), String> {
    let mut failures = Vec::new();
    let mut session = Session::in_state(subject, State::StepMode)?;
    let restorer = Restorer::take(&mut session)?;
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
        if let Err(error) = refused(&mut session, got, "fmi3SetDebugLogging", &[], what) {
            failures.push(error);
        }
        // Nothing was applied: an accepted call logs nothing (every category is still off).
        session.log.clear();
        let _ = session.get_float64(&[0]);
        if !session.log.is_empty() {
            failures.push(format!(
                "{what}: the refused fmi3SetDebugLogging switched something on:\n{}",
                session.log.dump()
            ));
        }
        restorer.restore(&mut session)?;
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
    // logAll only: a step is logged under logAll.
    expect(
        session.set_debug_logging(false, None),
        Status::Ok,
        "fmi3SetDebugLogging(off, all)",
    )?;
    expect(
        session.set_debug_logging(true, Some(&["logAll"])),
        Status::Ok,
        "logAll on",
    )?;
    session.log.clear();
    expect(session.step(), Status::Ok, "fmi3DoStep")?;
    let entries = session.log.take();
    if !entries
        .iter()
        .any(|e| e.category.as_deref() == Some("logAll") && e.body().starts_with("fmi3DoStep"))
    {
        failures.push("with logAll on, fmi3DoStep logged nothing under logAll".into());
    }
    if entries
        .iter()
        .any(|e| e.category.as_deref() != Some("logAll"))
    {
        failures.push("with logAll only, a step logged under another category".into());
    }
    // logEvents only: the lifecycle under logEvents, not every call.
    expect(
        session.set_debug_logging(false, None),
        Status::Ok,
        "fmi3SetDebugLogging(off, all)",
    )?;
    expect(
        session.set_debug_logging(true, Some(&["logEvents"])),
        Status::Ok,
        "logEvents on",
    )?;
    session.log.clear();
    expect(session.terminate(), Status::Ok, "fmi3Terminate")?;
    expect(session.reset(), Status::Ok, "fmi3Reset")?;
    let entries = session.log.take();
    if entries.is_empty()
        || entries
            .iter()
            .any(|e| e.category.as_deref() != Some("logEvents"))
    {
        failures.push(format!(
            "with logEvents only, fmi3Terminate and fmi3Reset logged {} lines, not all under \
             logEvents",
            entries.len()
        ));
    }
    // Every category off: nothing but errors.
    expect(
        session.set_debug_logging(false, None),
        Status::Ok,
        "fmi3SetDebugLogging(off, all)",
    )?;
    session.log.clear();
    session.drive_to(State::StepMode)?;
    expect(session.step(), Status::Ok, "fmi3DoStep")?;
    if !session.log.is_empty() {
        failures.push("with every category off, a run logged".into());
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
    // nCategories = 0 with loggingOn = true: every category on.
    expect(session.reset(), Status::Ok, "fmi3Reset")?;
    expect(
        session.set_debug_logging(true, None),
        Status::Ok,
        "fmi3SetDebugLogging(on, all)",
    )?;
    session.log.clear();
    session.drive_to(State::StepMode)?;
    let entries = session.log.take();
    for category in ["logAll", "logEvents"] {
        if !entries
            .iter()
            .any(|e| e.category.as_deref() == Some(category))
        {
            failures.push(format!(
                "with every category on, initialization logged nothing under {category}"
            ));
        }
    }
    // loggingOn = true at instantiation: the instantiation itself is logged.
    let logged = Session::named(subject, "logging", true, false)?;
    if !logged
        .log
        .contains(&["fmi3InstantiateCoSimulation", "logging"])
    {
        failures.push("with loggingOn = true, the instantiation was not logged".into());
    }
    failures.extend(session.log.delivery_problems());
    failures.extend(logged.log.delivery_problems());
    collect(failures)
}

/// Messages are plain text: a literal `#` goes out doubled (FMI 3.0's escape character), a `%`
/// as it is (no printf processing), and the instanceEnvironment comes back as given.
pub fn hash_escaping_and_no_printf(subject: &Subject) -> Result<(), String> {
    let mut failures = Vec::new();
    let recorder = LogRecorder::new();
    let token = c"{%d#1#%s%n%%-not-a-token}";
    let name = c"hash#%s";
    // SAFETY: valid strings and a callback whose environment outlives the call.
    let c = unsafe {
        (subject.api.instantiate_co_simulation)(
            name.as_ptr(),
            token.as_ptr(),
            ptr::null(),
            false,
            false,
            false,
            false,
            ptr::null(),
            0,
            recorder.environment(),
            recorder.callback(),
            None,
        )
    };
    ensure!(c.is_null(), "a wrong instantiationToken was accepted");
    let entries = recorder.entries();
    let Some(entry) = entries.first() else {
        return Err("the token refusal was not logged".into());
    };
    if !entry.raw.contains("{%d##1##%s%n%%-not-a-token}") {
        failures.push(format!(
            "the message was not escaped by FMI 3.0's rule ('#' doubled, nothing else): {:?}",
            entry.raw
        ));
    }
    if !entry.text().contains("{%d#1#%s%n%%-not-a-token}") {
        failures.push(format!(
            "unescaped, the message does not read as sent: {entry:?}"
        ));
    }
    if entry.instance_name() != Some("hash#%s") {
        failures.push(format!(
            "the instance name reached the log as {:?}",
            entry.instance_name()
        ));
    }
    failures.extend(recorder.delivery_problems());

    // An instance whose name has '#' and '%': every message of a run arrives well-formed.
    let mut session = Session::named(subject, "run#%d", true, false)?;
    session.drive_to(State::StepMode)?;
    session.run(2, 0)?;
    let _ = session.do_step(-1.0, subject.step_size);
    let entries = session.log.entries();
    if entries.is_empty() {
        failures.push("with loggingOn, a run logged nothing".into());
    }
    if let Some(entry) = entries
        .iter()
        .find(|e| e.instance_name() != Some("run#%d") || !e.raw.contains("[run##%d]"))
    {
        failures.push(format!(
            "a line without the escaped instance name: {entry:?}"
        ));
    }
    failures.extend(session.log.delivery_problems());
    collect(failures)
}

/// The functions these FMUs do not support return fmi3Error naming the capability flag or the
/// reason; the Model Exchange and Scheduled Execution functions say so.
pub fn unsupported_functions_name_their_flag(subject: &Subject) -> Result<(), String> {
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

// ---- failures ------------------------------------------------------------------------------

/// A refused call after a step (nothing failed, nothing changed) leaves the instance Terminated
/// with the values of its current state: the outputs read are those a master reads after the
/// same step without the refusal, and agree with the time.
pub fn outputs_after_a_refusal_are_those_of_the_current_state(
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
pub fn failed_computation_terminates_keeping_the_last_good_values(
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
pub fn panic_is_fatal_and_contained(subject: &Subject) -> Result<(), String> {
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

/// Handles of FMU `a` given to the functions of FMU `b` (another FMU loaded in the same
/// process) are refused with fmi3Error, fmi3FreeInstance ignores them, and `a` goes on. Not in
/// [`CHECKS`]: it takes two subjects.
pub fn foreign_instance_handles_refused(a: &Subject, b: &Subject) -> Result<(), String> {
    let mut session = Session::in_state(a, State::StepMode)?;
    let mut failures = Vec::new();
    for row in TABLE.iter().filter(|row| row.takes_instance) {
        let args = Benign {
            time: session.time,
            step: b.step_size,
            state: ptr::null_mut(),
            blob: &[],
        };
        if let Some(got) = call_benign(&b.api, session.c, row.function, args) {
            if got != Status::Error {
                failures.push(format!(
                    "{} of the other FMU accepted the handle: {}",
                    row.name,
                    got.name()
                ));
            }
        }
    }
    match session.reported_state() {
        Ok(State::StepMode) => {}
        other => failures.push(format!(
            "the other FMU's calls changed the instance's state: {other:?}"
        )),
    }
    if let Err(error) = expect(
        session.step(),
        Status::Ok,
        "fmi3DoStep after the other FMU's calls",
    ) {
        failures.push(error);
    }
    collect(failures)
}
