//! Random call-sequence fuzzing of both shipped FMI 3.0 FMUs (`target/fmu/fmi3/<id>.fmu`).
//!
//! Thousands of random sequences of FMI 3.0 calls with random arguments: value references valid
//! (of every type), `time` (0), unknown and `u32::MAX`; nValues right, one short, one long or
//! zero; values finite, NaN, ±inf, huge, tiny, −0; Boolean bytes other than 0 and 1;
//! communication points right and wrong, step sizes negative, zero, NaN, inf, huge; experiment
//! times NaN, inf, reversed; FMU states live, freed, foreign (the other FMU's) and fake;
//! serialized states good, corrupted, truncated and re-framed as FMI 2.0 blobs; NULL pointers
//! with positive lengths for any of the 75 functions; random debug categories, Event Mode
//! entered and left, Reset and FreeInstance anywhere; instances with and without eventModeUsed.
//!
//! The oracle is a model of the FMI 3.0 Co-Simulation state machine built on the runtime's own
//! table, `fmi3::state::TABLE`: after every call the host is alive; a call the table forbids
//! returns fmi3Error; an allowed one returns a status the runtime documents for it (never
//! fmi3Warning, fmi3Discard or fmi3Fatal; fmi3Error for what it does not support); the state the
//! instance is in (read without disturbing it) is the one the transition gives, Terminated after
//! every fmi3Error; every fmi3Error was logged naming the function, under logStatusError, with
//! every `#` doubled; a Get after a Set in Step Mode without fmi3DoStep in between is refused
//! where its values could differ (an output with feedthrough after inputs, anything after a
//! parameter: docs/fmi3.md);
//! every Float64 returned with fmi3OK is finite, and `time` is the instance's time.
//!
//! Seeded and reproducible: sequence `i` runs from seed `FUZZ_SEED + i` (default seed 5), so a
//! failure names the seed to rerun alone (`FUZZ_SEED=<seed> FUZZ_SEQUENCES=1`). Bounded for CI:
//! `FUZZ_SEQUENCES` per FMU (default 10 000) within `FUZZ_SECONDS` per FMU (default 25); a longer
//! run: `FUZZ_SEQUENCES=1000000 FUZZ_SECONDS=3600 cargo test --profile test-opt --test
//! fuzz_call_sequences_fmi3 -- --nocapture`. `FUZZ_PRINT=1` prints every sequence's calls.
#![allow(clippy::expect_used)] // test helpers: a failed expectation is the test failure

use std::collections::BTreeMap;
use std::time::{Duration, Instant};

use fmi3::fmi_sys::fmi3 as sys;
use fmi3::fmu_runtime::fmu_state;
use fmi3::state::{Function, State, TABLE};
use fmi3::Status;
use fmi3_conformance::{state_after, unsupported, Session, Subject};
use model_description::{BaseType, Causality};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use system_tests::packaged_fmi3::subject;

fn env_or<T: std::str::FromStr>(name: &str, default: T) -> T {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// The statuses the runtime documents for a call the table allows (FMI 3.0 allows each of them
/// for that function; this runtime never returns fmi3Warning or fmi3Discard, and fmi3Fatal only
/// after a panic).
fn documented_statuses(function: Function, event_mode_used: bool) -> &'static [Status] {
    if unsupported(function) || (function == Function::EnterEventMode && !event_mode_used) {
        &[Status::Error]
    } else {
        &[Status::Ok, Status::Error]
    }
}

/// An FMU state handle as the fuzzer knows it.
#[derive(Clone, Copy, Debug)]
struct Handle {
    pointer: sys::fmi3FMUState,
    /// The calling-sequence state, time and "Set since the last step" it holds (`None` once it
    /// was overwritten by a call whose outcome the fuzzer cannot know).
    holds: Option<(State, f64)>,
}

/// What was set in Step Mode since the last step, the strongest kind kept: after inputs a Get
/// of an output with direct feedthrough is refused, after a parameter every Get.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Pending {
    Nothing,
    Inputs,
    Parameters,
}

/// One instance under fuzzing and the fuzzer's model of it.
struct Fuzzed<'s> {
    session: Session<'s>,
    state: State,
    /// The instance's time, when known.
    time: Option<f64>,
    /// What was set in Step Mode since the last step (`None`: unknown, after an FMU state was
    /// set): a Get must then be refused where its values could differ (docs/fmi3.md).
    set_in_step_mode: Option<Pending>,
    /// Live FMU states of this instance.
    handles: Vec<Handle>,
    /// Pointers of freed FMU states (only passed, never dereferenced by the FMU).
    freed: Vec<sys::fmi3FMUState>,
    /// Serialized states taken from this instance, with what they hold.
    blobs: Vec<(Vec<u8>, (State, f64))>,
}

/// Instantiates with a random name and loggingOn; eventModeUsed random where the FMU has Event
/// Mode. A name FMI 3.0 refuses (empty, white space) and eventModeUsed on an FMU without Event
/// Mode must be refused; then an instance is made with a valid name.
fn new_instance<'s>(subject: &'s Subject, rng: &mut ChaCha8Rng) -> Result<Fuzzed<'s>, String> {
    let logging = rng.random_bool(0.2);
    let event_mode_used = rng.random_bool(0.5);
    let refused_name = ["", " ", "\t\n"][rng.random_range(0..3)];
    if rng.random_bool(0.05) && Session::named(subject, refused_name, logging, false).is_ok() {
        return Err(format!("instanceName {refused_name:?} was accepted"));
    }
    if event_mode_used && !subject.event_mode && Session::named(subject, "x", false, true).is_ok() {
        return Err("eventModeUsed was accepted by an FMU without Event Mode".into());
    }
    let name = ["fuzz", "fuzz#%s#", "100%", "##", "a b"][rng.random_range(0..5)];
    let session = Session::named(
        subject,
        name,
        logging,
        event_mode_used && subject.event_mode,
    )?;
    Ok(Fuzzed {
        session,
        state: State::Instantiated,
        time: Some(0.0),
        set_in_step_mode: Some(Pending::Nothing),
        handles: Vec::new(),
        freed: Vec::new(),
        blobs: Vec::new(),
    })
}

/// A random Float64: mostly near `start`, sometimes anything a careless master might send.
fn real(rng: &mut ChaCha8Rng, start: f64) -> f64 {
    match rng.random_range(0..100) {
        0..=59 => start + rng.random_range(-0.05..0.05),
        60..=69 => rng.random_range(-10.0..10.0),
        70..=74 => f64::NAN,
        75..=77 => f64::INFINITY,
        78..=80 => f64::NEG_INFINITY,
        81..=84 => [1e300, -1e300, f64::MAX, f64::MIN][rng.random_range(0..4)],
        85..=89 => 0.0,
        90..=92 => -0.0,
        93..=95 => [1e-300, f64::MIN_POSITIVE, 5e-324][rng.random_range(0..3)],
        _ => start * rng.random_range(-3.0..3.0),
    }
}

/// Random value references: mostly of type `base` (inputs first when asked), sometimes `time`,
/// another type's, unknown, `u32::MAX` or anything.
fn vr_list(
    rng: &mut ChaCha8Rng,
    subject: &Subject,
    base: BaseType,
    inputs_first: bool,
) -> Vec<u32> {
    let of_type = subject.vrs(base, |_| true);
    let inputs = subject.vrs(base, |v| v.causality == Causality::Input && v.settable);
    let n = rng.random_range(0..=4);
    (0..n)
        .map(|_| match rng.random_range(0..100) {
            0..=69 if inputs_first && !inputs.is_empty() => {
                inputs[rng.random_range(0..inputs.len())]
            }
            0..=79 if !of_type.is_empty() => of_type[rng.random_range(0..of_type.len())],
            80..=84 => 0,
            85..=88 => subject.variables[rng.random_range(0..subject.variables.len())].vr,
            89..=93 => subject.unknown_vr(),
            94..=96 => u32::MAX,
            _ => rng.random(),
        })
        .collect()
}

/// nValues for `vrs`: mostly the elements they name, sometimes one off or zero.
fn n_values(rng: &mut ChaCha8Rng, subject: &Subject, vrs: &[u32]) -> usize {
    let right = subject.elements_of(vrs);
    match rng.random_range(0..100) {
        0..=84 => right,
        85..=89 => right + 1,
        90..=94 => right.saturating_sub(1),
        _ => 0,
    }
}

/// The start of every element `vrs` name, in order (0 for time and unknown references).
fn starts(subject: &Subject, vrs: &[u32]) -> Vec<f64> {
    vrs.iter()
        .flat_map(|&vr| subject.variable(vr).map_or(vec![0.0], |v| v.start.clone()))
        .collect()
}

/// What one call did, for the oracle.
struct Outcome {
    function: Function,
    status: Option<Status>,
    /// fmi3SetFMUState(Ok): the state and time the applied FMU state holds, if known.
    restored: Option<Option<(State, f64)>>,
    /// The instance was freed (fmi3FreeInstance).
    freed: bool,
    /// fmi3GetFloat64(Ok): the value references and values.
    reals: Option<(Vec<u32>, Vec<f64>)>,
    /// A Get or Set that named value references (for the Get-after-Set rule: a Set of nothing
    /// sets nothing, and a Get of nothing reads nothing).
    named_values: bool,
    /// The value references a Get or Set named.
    named: Vec<u32>,
    /// The arguments break a rule checked before anything is computed (a NaN or infinite
    /// communication point or start time, h not finite and > 0, nValues not the elements
    /// named): the call may only be refused.
    bad_arguments: bool,
    /// fmi3EnterInitializationMode(Ok): the start time; fmi3DoStep(Ok): the time reached.
    new_time: Option<f64>,
    /// What the call returned besides its status that breaks the interface (flags, a slot).
    violation: Option<String>,
    what: String,
}

fn outcome(function: Function, status: Option<Status>, what: String) -> Outcome {
    Outcome {
        function,
        status,
        restored: None,
        freed: false,
        reals: None,
        named_values: false,
        named: Vec::new(),
        bad_arguments: false,
        new_time: None,
        violation: None,
        what,
    }
}

/// Sets random inputs (all of them, valid values) for the progress moves.
fn set_inputs(rng: &mut ChaCha8Rng, s: &mut Session<'_>) -> Outcome {
    let subject = s.subject;
    let vrs = subject.vrs(BaseType::Real, |v| {
        v.causality == Causality::Input && v.settable
    });
    let values: Vec<f64> = starts(subject, &vrs)
        .iter()
        .map(|start| start + rng.random_range(-0.01..0.01))
        .collect();
    let mut o = outcome(
        Function::SetFloat64,
        Some(s.set_float64(&vrs, &values)),
        format!("fmi3SetFloat64(inputs {vrs:?}) (progress)"),
    );
    o.named_values = !vrs.is_empty();
    o.named.clone_from(&vrs);
    o
}

/// Picks and makes one random call.
fn random_call(rng: &mut ChaCha8Rng, f: &mut Fuzzed<'_>, foreign: sys::fmi3FMUState) -> Outcome {
    let subject = f.session.subject;
    let h = subject.step_size;
    // One call in four moves the instance on as a careful master would, so that sequences
    // reach stepping and Event Mode (and the failures that stepping with random values
    // provokes).
    // Every fmi3Error ends a run (Terminated), and most random calls are refused: a Terminated
    // instance is brought back more often than the others are moved on, half the time by an
    // FMU state it took (what a master that keeps FMU states does), else by fmi3Reset.
    let terminated = matches!(f.state, State::Terminated | State::TerminatedByError);
    if terminated && rng.random_bool(0.25) {
        if let Some(handle) = f.handles.iter().find(|h| h.holds.is_some()).copied() {
            let status = f.session.set_fmu_state(handle.pointer);
            if let (Status::Ok, Some((_, time))) = (status, handle.holds) {
                f.session.time = time;
            }
            let mut o = outcome(
                Function::SetFMUState,
                Some(status),
                format!("fmi3SetFMUState({:p}) (progress)", handle.pointer),
            );
            o.restored = Some(handle.holds);
            return o;
        }
    }
    if rng.random_bool(if terminated { 0.5 } else { 0.35 }) {
        let s = &mut f.session;
        return match f.state {
            State::Instantiated => {
                let got = s.enter_initialization(0.0, Some(1.0));
                let mut o = outcome(
                    Function::EnterInitializationMode,
                    Some(got),
                    "fmi3EnterInitializationMode(0, 1) (progress)".into(),
                );
                o.new_time = Some(0.0);
                o
            }
            State::InitializationMode => outcome(
                Function::ExitInitializationMode,
                Some(s.exit_initialization()),
                "fmi3ExitInitializationMode (progress)".into(),
            ),
            State::EventMode => match rng.random_range(0..3) {
                0 => set_inputs(rng, s),
                1 => {
                    let vrs = subject.vrs(BaseType::Real, |v| v.causality.is_output());
                    let result = s.get_float64(&vrs);
                    let mut o = outcome(
                        Function::GetFloat64,
                        Some(result.as_ref().err().copied().unwrap_or(Status::Ok)),
                        "fmi3GetFloat64(outputs) (progress)".into(),
                    );
                    o.named_values = !vrs.is_empty();
                    o.named.clone_from(&vrs);
                    o.reals = result.ok().map(|values| (vrs, values));
                    o
                }
                _ => outcome(
                    Function::EnterStepMode,
                    Some(s.enter_step_mode()),
                    "fmi3EnterStepMode (progress)".into(),
                ),
            },
            State::StepMode => {
                if f.set_in_step_mode == Some(Pending::Nothing) && rng.random_bool(0.5) {
                    return set_inputs(rng, s);
                }
                let point = s.time;
                let result = s.do_step(point, h);
                let mut o = outcome(
                    Function::DoStep,
                    Some(result.status),
                    format!("fmi3DoStep({point}, {h}) (progress)"),
                );
                o.new_time = Some(point + h);
                o
            }
            _ => outcome(
                Function::Reset,
                Some(s.reset()),
                "fmi3Reset (progress)".into(),
            ),
        };
    }
    let s = &mut f.session;
    match rng.random_range(0..1000) {
        0..=49 => {
            let start =
                [0.0, 0.0, 1.0, -1.0, f64::NAN, 1e300, f64::INFINITY][rng.random_range(0..7)];
            let stop = match rng.random_range(0..5) {
                0 => Some(start + 10.0),
                1 => Some([start - 1.0, f64::NAN, f64::INFINITY, start][rng.random_range(0..4)]),
                2 => Some(start + rng.random_range(0.0..0.01)),
                _ => None,
            };
            let tolerance = rng.random_bool(0.3);
            let got = s.enter_initialization_with(
                tolerance,
                [1e-6, f64::NAN, -1.0][rng.random_range(0..3)],
                start,
                stop.is_some(),
                stop,
            );
            if got == Status::Ok {
                s.time = start;
            }
            let mut o = outcome(
                Function::EnterInitializationMode,
                Some(got),
                format!("fmi3EnterInitializationMode(start {start}, stop {stop:?})"),
            );
            o.bad_arguments =
                !start.is_finite() || stop.is_some_and(|stop| !stop.is_finite() || stop < start);
            o.new_time = Some(start);
            o
        }
        50..=89 => outcome(
            Function::ExitInitializationMode,
            Some(s.exit_initialization()),
            "fmi3ExitInitializationMode".into(),
        ),
        90..=119 => outcome(
            Function::EnterEventMode,
            Some(s.enter_event_mode()),
            "fmi3EnterEventMode".into(),
        ),
        120..=139 => outcome(
            Function::EnterStepMode,
            Some(s.enter_step_mode()),
            "fmi3EnterStepMode".into(),
        ),
        140..=154 => {
            let (got, flags, _) = s.update_discrete_states();
            let mut o = outcome(
                Function::UpdateDiscreteStates,
                Some(got),
                "fmi3UpdateDiscreteStates".into(),
            );
            if got == Status::Ok && flags != [false; 5] {
                o.violation = Some(format!("it returned the flags {flags:?}, not all false"));
            }
            o
        }
        155..=379 => {
            let (point, step) = step_arguments(rng, s.time, h);
            let result = s.do_step(point, step);
            if result.status == Status::Ok {
                s.time = point + step;
            }
            let mut o = outcome(
                Function::DoStep,
                Some(result.status),
                format!("fmi3DoStep({point}, {step})"),
            );
            o.bad_arguments = !(point.is_finite() && step > 0.0 && step.is_finite());
            o.new_time = Some(point + step);
            let flags_set = result.status == Status::Ok
                && (result.event_handling_needed
                    || result.terminate_simulation
                    || result.early_return);
            let last_wrong = result.status == Status::Ok
                && result.last_successful_time.to_bits() != (point + step).to_bits();
            if flags_set || last_wrong {
                o.violation = Some(format!("it returned {result:?}"));
            }
            o
        }
        380..=509 => {
            let vrs = vr_list(rng, subject, BaseType::Real, true);
            let n = n_values(rng, subject, &vrs);
            let mut values: Vec<f64> = starts(subject, &vrs)
                .iter()
                .map(|&start| real(rng, start))
                .collect();
            values.resize(n, 0.0);
            let mut o = outcome(
                Function::SetFloat64,
                Some(s.set_float64(&vrs, &values)),
                format!("fmi3SetFloat64({vrs:?}, {values:?})"),
            );
            o.named_values = !vrs.is_empty();
            o.named.clone_from(&vrs);
            o.bad_arguments = n != subject.elements_of(&vrs);
            o
        }
        510..=619 => {
            let all = rng.random_bool(0.3);
            let mut vrs = if all {
                subject.vrs(BaseType::Real, |_| true)
            } else {
                vr_list(rng, subject, BaseType::Real, false)
            };
            if rng.random_bool(0.3) {
                vrs.insert(rng.random_range(0..=vrs.len()), 0);
            }
            let n = n_values(rng, subject, &vrs);
            let result = s.get_float64_n(&vrs, n);
            let mut o = outcome(
                Function::GetFloat64,
                Some(result.as_ref().err().copied().unwrap_or(Status::Ok)),
                format!(
                    "fmi3GetFloat64({}, nValues {n})",
                    if all {
                        "all".into()
                    } else {
                        format!("{vrs:?}")
                    }
                ),
            );
            o.bad_arguments = n != subject.elements_of(&vrs);
            o.named_values = !vrs.is_empty();
            o.named.clone_from(&vrs);
            o.reals = result.ok().map(|values| (vrs, values));
            o
        }
        620..=659 => {
            let base = [BaseType::Integer, BaseType::Boolean][rng.random_range(0..2)];
            let vrs = vr_list(rng, subject, base, false);
            let n = n_values(rng, subject, &vrs);
            let mut starts = starts(subject, &vrs);
            starts.resize(n, 0.0);
            let (function, status, shown) = match base {
                BaseType::Integer => {
                    let values: Vec<i64> = starts
                        .iter()
                        .map(|&start| match rng.random_range(0..10) {
                            0 => i64::MIN,
                            1 => i64::MAX,
                            2 => -1,
                            3 => 2,
                            _ => start as i64 ^ rng.random_range(0..2),
                        })
                        .collect();
                    (
                        Function::SetInt64,
                        s.set_int64(&vrs, &values),
                        format!("{values:?}"),
                    )
                }
                _ => {
                    let bytes: Vec<u8> = starts
                        .iter()
                        .map(|&start| match rng.random_range(0..10) {
                            0 => 2,
                            1 => 255,
                            _ => start as u8 ^ rng.random_range(0..2),
                        })
                        .collect();
                    (
                        Function::SetBoolean,
                        s.set_boolean_bytes(&vrs, &bytes),
                        format!("{bytes:?}"),
                    )
                }
            };
            let mut o = outcome(
                function,
                Some(status),
                format!("{function}({vrs:?}, {shown})"),
            );
            o.named_values = !vrs.is_empty();
            o.named.clone_from(&vrs);
            o.bad_arguments = n != subject.elements_of(&vrs);
            o
        }
        660..=689 => {
            let base = [BaseType::Integer, BaseType::Boolean][rng.random_range(0..2)];
            let vrs = vr_list(rng, subject, base, false);
            let n = n_values(rng, subject, &vrs);
            let (function, result) = match base {
                BaseType::Integer => (Function::GetInt64, s.get_int64_n(&vrs, n).err()),
                _ => (Function::GetBoolean, s.get_boolean_bytes_n(&vrs, n).err()),
            };
            let mut o = outcome(
                function,
                Some(result.unwrap_or(Status::Ok)),
                format!("{function}({vrs:?}, nValues {n})"),
            );
            o.bad_arguments = n != subject.elements_of(&vrs);
            o.named_values = !vrs.is_empty();
            o.named.clone_from(&vrs);
            o
        }
        // NULL pointers (and scratch arrays) with a random length, for any function.
        690..=759 => {
            let function = TABLE[rng.random_range(0..TABLE.len())].function;
            let n = [0, 1, 2, 7][rng.random_range(0..4)];
            let nulls: u8 = rng.random();
            if function == Function::FreeInstance {
                let mut o = outcome(function, None, "fmi3FreeInstance".into());
                s.free();
                o.freed = true;
                return o;
            }
            let status = s.call_with_nulls(function, n, nulls);
            if status == Some(Status::Ok) {
                match function {
                    Function::DoStep => s.time += h,
                    Function::Reset => s.time = 0.0,
                    _ => {}
                }
            }
            let mut o = outcome(
                function,
                status,
                format!("{function} with n = {n}, NULL mask {nulls:#010b}"),
            );
            // The scratch value references are 0 (time), the scratch Float64 values 0.0.
            o.named_values = n > 0;
            o.named = vec![0; n];
            o.new_time = match function {
                Function::DoStep => Some(s.time),
                Function::EnterInitializationMode => Some(s.time),
                _ => None,
            };
            o
        }
        // FMU states.
        760..=799 => {
            let mut slot = pick_handle(rng, f, foreign, true);
            let before = slot;
            let status = f.session.get_fmu_state(&mut slot);
            let holds = f.time.map(|time| (f.state, time));
            if status == Status::Ok {
                if let Some(h) = f.handles.iter_mut().find(|h| h.pointer == slot) {
                    h.holds = holds;
                } else {
                    f.handles.push(Handle {
                        pointer: slot,
                        holds,
                    });
                }
            }
            outcome(
                Function::GetFMUState,
                Some(status),
                format!("fmi3GetFMUState({before:p}) -> {slot:p}"),
            )
        }
        800..=839 => {
            let handle = pick_handle(rng, f, foreign, false);
            let status = f.session.set_fmu_state(handle);
            let holds = f
                .handles
                .iter()
                .find(|h| h.pointer == handle)
                .and_then(|h| h.holds);
            if let (Status::Ok, Some((_, time))) = (status, holds) {
                f.session.time = time;
            }
            let mut o = outcome(
                Function::SetFMUState,
                Some(status),
                format!("fmi3SetFMUState({handle:p})"),
            );
            o.restored = Some(holds);
            o
        }
        840..=859 => {
            let mut slot = pick_handle(rng, f, foreign, true);
            let before = slot;
            let status = f.session.free_fmu_state(&mut slot);
            if status == Status::Ok && !before.is_null() {
                f.handles.retain(|h| h.pointer != before);
                f.freed.push(before);
            }
            let mut o = outcome(
                Function::FreeFMUState,
                Some(status),
                format!("fmi3FreeFMUState({before:p})"),
            );
            if status == Status::Ok && !slot.is_null() {
                o.violation = Some(format!("it left *FMUState = {slot:p}"));
            }
            o
        }
        860..=889 => {
            let handle = pick_handle(rng, f, foreign, false);
            let holds = f
                .handles
                .iter()
                .find(|h| h.pointer == handle)
                .and_then(|h| h.holds);
            match f.session.serialized_size(handle) {
                Err(status) => outcome(
                    Function::SerializedFMUStateSize,
                    Some(status),
                    format!("fmi3SerializedFMUStateSize({handle:p})"),
                ),
                Ok(size) => {
                    let asked = match rng.random_range(0..10) {
                        0 => size.saturating_sub(1),
                        1 => size + 1,
                        2 => 0,
                        _ => size,
                    };
                    let result = f.session.serialize_with_size(handle, asked);
                    if let (Ok(blob), Some(holds)) = (&result, holds) {
                        f.blobs.push((blob.clone(), holds));
                    }
                    outcome(
                        Function::SerializeFMUState,
                        Some(result.err().unwrap_or(Status::Ok)),
                        format!("fmi3SerializeFMUState({handle:p}, size {asked} of {size})"),
                    )
                }
            }
        }
        890..=929 => {
            let (mut blob, holds) = if f.blobs.is_empty() || rng.random_bool(0.1) {
                (vec![0u8; rng.random_range(0..64)], None)
            } else {
                let (blob, holds) = &f.blobs[rng.random_range(0..f.blobs.len())];
                (blob.clone(), Some(*holds))
            };
            let mut altered = !blob.is_empty() && rng.random_bool(0.4);
            if altered {
                match rng.random_range(0..4) {
                    0 => {
                        let i = rng.random_range(0..blob.len());
                        blob[i] ^= 1 << rng.random_range(0..8);
                    }
                    1 => blob.truncate(rng.random_range(0..blob.len())),
                    2 => blob.push(rng.random()),
                    _ => match fmu_state::parse(&blob) {
                        // The same state re-framed as an FMI 2.0 blob: refused by FMI 3.0.
                        Ok(parts) => {
                            let identity = String::from_utf8_lossy(parts.identity).into_owned();
                            let payload = parts.payload.to_vec();
                            blob = fmu_state::encode(
                                fmu_state::FMI2,
                                fmu_state::FORMAT_VERSION,
                                &identity,
                                &payload,
                            );
                        }
                        Err(_) => altered = false,
                    },
                }
            }
            let mut slot = pick_handle(rng, f, foreign, true);
            let before = slot;
            let status = f.session.deserialize(&blob, &mut slot);
            if status == Status::Ok {
                let holds = if altered { None } else { holds };
                if let Some(h) = f.handles.iter_mut().find(|h| h.pointer == slot) {
                    h.holds = holds;
                } else {
                    f.handles.push(Handle {
                        pointer: slot,
                        holds,
                    });
                }
            }
            outcome(
                Function::DeserializeFMUState,
                Some(status),
                format!(
                    "fmi3DeserializeFMUState({} bytes{}, {before:p})",
                    blob.len(),
                    if altered { ", altered" } else { "" }
                ),
            )
        }
        930..=959 => {
            let names = [
                "logAll",
                "logEvents",
                "logStatusError",
                "logStatusWarning",
                "logNothing",
                "",
            ];
            let on = rng.random_bool(0.5);
            let status = if rng.random_bool(0.3) {
                s.set_debug_logging(on, None)
            } else {
                let chosen: Vec<&str> = (0..rng.random_range(1..3))
                    .map(|_| names[rng.random_range(0..names.len())])
                    .collect();
                s.set_debug_logging(on, Some(&chosen))
            };
            outcome(
                Function::SetDebugLogging,
                Some(status),
                "fmi3SetDebugLogging".into(),
            )
        }
        960..=974 => outcome(
            Function::Terminate,
            Some(s.terminate()),
            "fmi3Terminate".into(),
        ),
        975..=992 => outcome(Function::Reset, Some(s.reset()), "fmi3Reset".into()),
        _ => {
            let mut o = outcome(Function::FreeInstance, None, "fmi3FreeInstance".into());
            s.free();
            o.freed = true;
            o
        }
    }
}

fn step_arguments(rng: &mut ChaCha8Rng, time: f64, step: f64) -> (f64, f64) {
    let point = match rng.random_range(0..100) {
        0..=84 => time,
        85..=87 => time + 1e-6,
        88..=89 => time - 1e-6,
        90..=91 => time + 0.5e-9,
        92..=93 => f64::NAN,
        94..=95 => [f64::INFINITY, f64::NEG_INFINITY][rng.random_range(0..2)],
        _ => 0.0,
    };
    let h = match rng.random_range(0..100) {
        0..=69 => step,
        70..=79 => rng.random_range(1e-6..1e-3),
        80..=82 => 0.0,
        83..=85 => -step,
        86..=87 => f64::NAN,
        88..=89 => [f64::INFINITY, f64::NEG_INFINITY][rng.random_range(0..2)],
        90..=91 => [1.0, 1e3, 1e300, f64::MAX][rng.random_range(0..4)],
        92..=93 => [5e-324, 1e-300, -0.0][rng.random_range(0..3)],
        _ => rng.random_range(1e-3..0.1),
    };
    (point, h)
}

/// A handle to pass: a live one, a freed one, another FMU's, a fake one or NULL.
fn pick_handle(
    rng: &mut ChaCha8Rng,
    f: &Fuzzed<'_>,
    foreign: sys::fmi3FMUState,
    null_ok: bool,
) -> sys::fmi3FMUState {
    // Freed pointers that now belong to a live state again (the allocator reused the address)
    // are live, not stale.
    let stale: Vec<_> = f
        .freed
        .iter()
        .copied()
        .filter(|p| !f.handles.iter().any(|h| h.pointer == *p))
        .collect();
    match rng.random_range(0..100) {
        0..=59 if !f.handles.is_empty() => f.handles[rng.random_range(0..f.handles.len())].pointer,
        60..=69 if !stale.is_empty() => stale[rng.random_range(0..stale.len())],
        70..=74 if !foreign.is_null() => foreign,
        75..=79 => std::ptr::dangling_mut::<u64>().cast(),
        _ if null_ok => std::ptr::null_mut(),
        _ if !f.handles.is_empty() => f.handles[0].pointer,
        _ => std::ptr::null_mut(),
    }
}

/// What the calls covered: the state each call was made in, and the statuses returned.
#[derive(Default)]
struct Coverage {
    states: BTreeMap<&'static str, usize>,
    statuses: BTreeMap<&'static str, usize>,
    refused_as_illegal: usize,
    get_after_set_refused: usize,
    /// Calls after which the instance's state was read.
    states_read: usize,
    /// Calls after which Terminated by an error was confirmed.
    terminations_confirmed: usize,
    /// The slowest call: its duration, sequence seed and description.
    slowest_call: (Duration, u64, String),
}

impl Coverage {
    fn summary(&self) -> String {
        let join = |m: &BTreeMap<&str, usize>| {
            m.iter()
                .map(|(k, v)| format!("{k} {v}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        format!(
            "calls made in {}; statuses {}; {} calls the table forbids; {} Gets after a Set in \
             Step Mode; the state read after {} calls, Terminated confirmed after {}; slowest \
             call {:.3} s (seed {}): {}",
            join(&self.states),
            join(&self.statuses),
            self.refused_as_illegal,
            self.get_after_set_refused,
            self.states_read,
            self.terminations_confirmed,
            self.slowest_call.0.as_secs_f64(),
            self.slowest_call.1,
            self.slowest_call.2
        )
    }
}

fn state_key(state: State) -> &'static str {
    match state {
        State::TerminatedByError => "Terminated (error)",
        other => other.name(),
    }
}

fn is_get(function: Function) -> bool {
    function.name().starts_with("fmi3Get")
        && TABLE[Function::GetFloat32 as usize..=Function::GetClock as usize]
            .iter()
            .any(|row| row.function == function)
}

/// Whether the instance is Terminated by an fmi3Error, read cheaply: fmi3SetFloat64 of nothing is
/// allowed (and changes nothing) in every state that accepts a Set, and in Terminated it is an
/// illegal call whose message says an fmi3Error ended the run; what it logs is dropped.
fn terminated_by_error(session: &mut Session<'_>) -> bool {
    let kept = session.log.len();
    let got = session.set_float64(&[], &[]);
    let confirmed = got == Status::Error
        && session.log.entries()[kept..].iter().any(|e| {
            e.body().starts_with(
                "fmi3SetFloat64: illegal call in state Terminated; an fmi3Error terminated the run",
            )
        });
    session.log.truncate(kept);
    confirmed
}

/// Checks one call against the model and advances it; `Err` describes the violation.
fn check(
    f: &mut Fuzzed<'_>,
    outcome: &Outcome,
    index: usize,
    coverage: &mut Coverage,
) -> Result<(), String> {
    let what = &outcome.what;
    let entries = f.session.log.take();
    if outcome.freed {
        return Ok(());
    }
    let Some(status) = outcome.status else {
        return Ok(());
    };
    let function = outcome.function;
    let state = f.state;
    let event_mode_used = f.session.event_mode_used;
    let allowed = function.allowed_in(state);
    *coverage.states.entry(state_key(state)).or_default() += 1;
    *coverage.statuses.entry(status.name()).or_default() += 1;
    coverage.refused_as_illegal += usize::from(!allowed);
    if !allowed && status != Status::Error {
        return Err(format!(
            "{what} in {state}: {} (the table forbids it: fmi3Error)",
            status.name()
        ));
    }
    if allowed && !documented_statuses(function, event_mode_used).contains(&status) {
        return Err(format!(
            "{what} in {state}: {} is not a documented status",
            status.name()
        ));
    }
    if outcome.bad_arguments && status != Status::Error {
        return Err(format!(
            "{what} in {state}: {} (bad arguments: fmi3Error)",
            status.name()
        ));
    }
    // FMI 3.0 section 4.2.1: no Get after a Set in Step Mode without fmi3DoStep in between (of
    // value references: a Get of nothing reads nothing).
    let reads_feedthrough = outcome.named.iter().any(|&vr| {
        f.session
            .subject
            .variable(vr)
            .is_some_and(|v| v.causality.feeds_through())
    });
    let get_after_set = allowed
        && state == State::StepMode
        && is_get(function)
        && outcome.named_values
        && match f.set_in_step_mode {
            Some(Pending::Parameters) => true,
            Some(Pending::Inputs) => reads_feedthrough,
            Some(Pending::Nothing) | None => false,
        };
    if get_after_set {
        coverage.get_after_set_refused += 1;
        if status != Status::Error {
            return Err(format!(
                "{what} in Step Mode after a Set without fmi3DoStep: {} (must be refused)",
                status.name()
            ));
        }
    }
    if status == Status::Error && !entries.iter().any(|e| e.is_error_of(function.name())) {
        return Err(format!(
            "{what} in {state}: fmi3Error without a log line naming {function}"
        ));
    }
    if let Some(violation) = &outcome.violation {
        return Err(format!("{what} in {state}: {violation}"));
    }
    if let Some(bad) = log_problem(&entries) {
        return Err(format!("{what}: {bad}"));
    }
    if let Some((vrs, values)) = &outcome.reals {
        if let Some(bad) = values.iter().find(|v| !v.is_finite()) {
            return Err(format!("{what} in {state}: fmi3GetFloat64 returned {bad}"));
        }
        // `time` reads the instance's time, wherever it stands in the list.
        if let Some(time) = f.time {
            let mut offset = 0;
            for &vr in vrs {
                let n = f.session.subject.elements_of(&[vr]);
                if vr == 0 && values[offset].to_bits() != time.to_bits() {
                    return Err(format!(
                        "{what}: time read as {}, the instance's time is {time}",
                        values[offset]
                    ));
                }
                offset += n;
            }
        }
    }
    // The state the call leads to.
    let possible: Vec<State> = if status == Status::Error {
        if state.is_setable() {
            vec![State::TerminatedByError]
        } else {
            vec![state]
        }
    } else {
        match (function, outcome.restored) {
            (Function::SetFMUState, Some(Some((restored, _)))) => vec![restored],
            (Function::SetFMUState, _) => State::ALL
                .into_iter()
                .chain([State::TerminatedByError])
                .collect(),
            _ => vec![state_after(function, state, status, event_mode_used)],
        }
    };
    // The state is read (an FMU state taken, serialized and freed) after every call that can
    // change it (an fmi3Error outside Terminated, a transition), and after one in four of the
    // others (calls that keep the state, refusals in Terminated): what keeps the run within its
    // budget.
    let changes_state = (status == Status::Error && state != State::TerminatedByError)
        || possible.len() != 1
        || matches!(
            function,
            Function::EnterInitializationMode
                | Function::ExitInitializationMode
                | Function::EnterEventMode
                | Function::EnterStepMode
                | Function::Terminate
                | Function::Reset
                | Function::DoStep
                | Function::SetFMUState
                | Function::UpdateDiscreteStates
        );
    let now = if possible == [State::TerminatedByError] && terminated_by_error(&mut f.session) {
        coverage.terminations_confirmed += 1;
        State::TerminatedByError
    } else if changes_state || index.is_multiple_of(4) {
        coverage.states_read += 1;
        f.session.reported_state()?
    } else {
        possible[0]
    };
    if !possible.contains(&now) {
        return Err(format!(
            "{what} in {state} returned {}: now in {now}, expected one of {possible:?}",
            status.name()
        ));
    }
    // Advance the model.
    if status == Status::Ok {
        match function {
            Function::EnterInitializationMode => {
                f.time = outcome.new_time;
            }
            Function::DoStep => {
                f.time = outcome.new_time;
                f.set_in_step_mode = Some(Pending::Nothing);
            }
            Function::Reset => {
                f.time = Some(0.0);
                f.set_in_step_mode = Some(Pending::Nothing);
            }
            Function::SetFMUState => {
                f.time = outcome.restored.flatten().map(|(_, time)| time);
                f.set_in_step_mode = None;
            }
            Function::EnterEventMode | Function::ExitInitializationMode => {
                f.set_in_step_mode = Some(Pending::Nothing);
            }
            Function::SetFloat64 | Function::SetInt64 | Function::SetBoolean
                if now == State::StepMode && outcome.named_values =>
            {
                let parameter = outcome.named.iter().any(|&vr| {
                    f.session
                        .subject
                        .variable(vr)
                        .is_some_and(|v| v.causality == Causality::Parameter)
                });
                let kind = if parameter {
                    Pending::Parameters
                } else {
                    Pending::Inputs
                };
                f.set_in_step_mode = f.set_in_step_mode.map(|pending| pending.max(kind));
            }
            _ => {}
        }
    }
    if now == State::EventMode {
        f.set_in_step_mode = Some(Pending::Nothing);
    }
    f.state = now;
    Ok(())
}

/// What a log's delivery must not show: an undoubled '#', the environment lost, an error under
/// another category than logStatusError.
fn log_problem(entries: &[fmi3_conformance::LogEntry]) -> Option<String> {
    entries.iter().find_map(|e| {
        if e.unescaped.is_none() {
            Some(format!("a message with an undoubled '#': {:?}", e.raw))
        } else if !e.environment_ok {
            Some(format!("instanceEnvironment not passed back: {:?}", e.raw))
        } else if matches!(e.status, Some(Status::Error | Status::Fatal))
            && e.category.as_deref() != Some("logStatusError")
        {
            Some(format!("an error under {:?}: {:?}", e.category, e.raw))
        } else {
            None
        }
    })
}

/// Runs sequence `seed`; `Err` names the seed, the failing call and the calls before it.
fn run_sequence(
    subject: &Subject,
    other: &Subject,
    seed: u64,
    coverage: &mut Coverage,
) -> Result<usize, String> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    // Another instance (of the other FMU), whose FMU state is the foreign one.
    let mut bystander = Session::in_state(other, State::StepMode)?;
    let foreign = bystander.take_fmu_state()?;
    let name = &subject.model_identifier;
    let mut fuzzed =
        new_instance(subject, &mut rng).map_err(|e| format!("{name} seed {seed}: {e}"))?;
    let length = rng.random_range(1..=80);
    let mut history: Vec<String> = Vec::new();
    let mut calls = 0;
    for _ in 0..length {
        if fuzzed.session.c.is_null() {
            fuzzed =
                new_instance(subject, &mut rng).map_err(|e| format!("{name} seed {seed}: {e}"))?;
            history.push(format!(
                "(new instance, eventModeUsed = {})",
                fuzzed.session.event_mode_used
            ));
        }
        let t0 = Instant::now();
        let outcome = random_call(&mut rng, &mut fuzzed, foreign);
        let took = t0.elapsed();
        if took > coverage.slowest_call.0 {
            coverage.slowest_call = (took, seed, outcome.what.clone());
        }
        calls += 1;
        history.push(format!(
            "{} -> {:?}",
            outcome.what,
            outcome.status.map(Status::name)
        ));
        if let Err(error) = check(&mut fuzzed, &outcome, calls, coverage) {
            let shown = history.len().saturating_sub(15);
            return Err(format!(
                "{name} seed {seed}: {error}\nlast calls:\n  {}\nlog:\n{}",
                history[shown..].join("\n  "),
                fuzzed.session.log.dump()
            ));
        }
    }
    if std::env::var_os("FUZZ_PRINT").is_some() {
        println!("seed {seed}:\n  {}", history.join("\n  "));
    }
    // The bystander was not disturbed.
    if bystander.step() != Status::Ok {
        return Err(format!(
            "seed {seed}: the bystander instance of the other FMU cannot step"
        ));
    }
    Ok(calls)
}

fn fuzz(model_identifier: &str, other_identifier: &str) {
    let subject = subject(model_identifier).expect("packaged FMI 3.0 FMU");
    let other = subject_of(other_identifier);
    let base: u64 = env_or("FUZZ_SEED", 5);
    let sequences: u64 = env_or("FUZZ_SEQUENCES", 10_000);
    let budget = Duration::from_secs_f64(env_or("FUZZ_SECONDS", 25.0));
    let started = Instant::now();
    let (mut run, mut calls, mut slowest) = (0u64, 0usize, (Duration::ZERO, 0u64));
    let mut failures = Vec::new();
    let mut coverage = Coverage::default();
    while run < sequences && started.elapsed() < budget {
        let seed = base + run;
        let t0 = Instant::now();
        match run_sequence(&subject, &other, seed, &mut coverage) {
            Ok(n) => calls += n,
            Err(error) => failures.push(error),
        }
        if t0.elapsed() > slowest.0 {
            slowest = (t0.elapsed(), seed);
        }
        run += 1;
        if failures.len() >= 5 {
            break;
        }
    }
    println!(
        "fuzz FMI 3.0 {model_identifier}: {run} sequences (seeds {base}..{}), {calls} calls in \
         {:.1} s; slowest sequence {:.3} s (seed {})\n  {}",
        base + run,
        started.elapsed().as_secs_f64(),
        slowest.0.as_secs_f64(),
        slowest.1,
        coverage.summary()
    );
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
    assert!(
        run >= sequences.min(1000),
        "only {run} sequences within the time budget"
    );
    for state in [
        "Instantiated",
        "InitializationMode",
        "StepMode",
        "Terminated (error)",
    ] {
        assert!(
            coverage.states.get(state).copied().unwrap_or(0) > 0,
            "no call made in {state}: the fuzzer does not reach it"
        );
    }
}

fn subject_of(model_identifier: &str) -> Subject {
    subject(model_identifier).expect("packaged FMI 3.0 FMU")
}

#[test]
fn plant_survives_random_call_sequences() {
    fuzz("fmu_plant", "fmu_controller");
}

#[test]
fn controller_survives_random_call_sequences() {
    fuzz("fmu_controller", "fmu_plant");
}
