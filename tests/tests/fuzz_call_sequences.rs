//! Random call-sequence fuzzing of both shipped FMUs.
//!
//! Thousands of random sequences of FMI 2.0 calls with random arguments: value references
//! valid, unknown and `u32::MAX`; values finite, NaN, ±inf, huge, tiny, −0; communication points
//! right and wrong, step sizes negative, zero, NaN, inf, huge; FMU states live, freed, foreign
//! and fake; serialized states good, corrupted and truncated; NULL pointers with positive
//! lengths; random debug categories, status kinds, Reset and FreeInstance anywhere.
//!
//! The oracle is a model of the FMI 2.0 Co-Simulation state machine built on the runtime's own
//! table, `fmi2::state::TABLE`: after every call the host is alive, the status is one the
//! runtime documents for that call in that state (a call the table forbids: fmi2Error; never
//! fmi2Fatal, fmi2Warning or fmi2Pending), the state the instance reports (the "illegal call in
//! state X" line of a probe) is one the transition allows, every fmi2Error was logged naming the
//! function, and every value an fmi2GetReal returns with fmi2OK is finite.
//!
//! Seeded and reproducible: sequence `i` runs from seed `FUZZ_SEED + i` (default seed 5), so a
//! failure names the seed to rerun alone (`FUZZ_SEED=<seed> FUZZ_SEQUENCES=1`). Bounded for CI:
//! `FUZZ_SEQUENCES` per FMU (default 10 000) within `FUZZ_SECONDS` per FMU (default 15); a longer
//! run: `FUZZ_SEQUENCES=1000000 FUZZ_SECONDS=3600 cargo test --release --test
//! fuzz_call_sequences -- --nocapture`. `FUZZ_PRINT=1` prints every sequence's calls.
#![allow(clippy::expect_used)] // test helpers: a failed expectation is the test failure

use std::time::{Duration, Instant};

use fmi2::fmi_sys::fmi2 as sys;
use fmi2::state::{Function, State};
use fmi2::Status;
use fmi2_conformance::{Session, Subject};
use model_description::{BaseType, Causality};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use system_tests::packaged::subject;

fn env_or<T: std::str::FromStr>(name: &str, default: T) -> T {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// The statuses the runtime documents for a call the table allows (FMI 2.0 allows each of them
/// for that function; this runtime never returns fmi2Warning, fmi2Pending or fmi2Fatal without
/// a panic).
fn documented_statuses(function: Function) -> &'static [Status] {
    match function {
        Function::EnterInitializationMode | Function::Terminate | Function::Reset => &[Status::Ok],
        Function::GetStatus | Function::GetStringStatus => &[Status::Discard, Status::Error],
        Function::GetIntegerStatus
        | Function::GetDirectionalDerivative
        | Function::SetRealInputDerivatives
        | Function::GetRealOutputDerivatives
        | Function::CancelStep => &[Status::Error],
        _ => &[Status::Ok, Status::Error],
    }
}

/// The states an instance may be in after `function` returned `status` in `state` (allowed by
/// the table). `restored` is the state of the FMU state a successful fmi2SetFMUstate applied.
fn next_states(
    function: Function,
    state: State,
    status: Status,
    restored: Option<State>,
) -> Vec<State> {
    use State::*;
    let failed_computation = |s: State| matches!(s, InitializationMode | StepComplete | Terminated);
    match (function, status) {
        (Function::EnterInitializationMode, Status::Ok) => vec![InitializationMode],
        (Function::ExitInitializationMode, Status::Ok) => vec![StepComplete],
        (Function::Terminate, Status::Ok) => vec![Terminated],
        (Function::Reset, Status::Ok) => vec![Instantiated],
        (Function::DoStep, Status::Ok) => vec![StepComplete],
        (Function::DoStep, Status::Error) => vec![StepComplete, Error],
        (Function::GetReal | Function::GetInteger | Function::GetBoolean, Status::Error)
            if failed_computation(state) =>
        {
            vec![state, Error]
        }
        (Function::SetFMUstate, Status::Ok) => match restored {
            Some(s) => vec![s],
            None => State::ALL.to_vec(),
        },
        _ => vec![state],
    }
}

/// An FMU state handle as the fuzzer knows it.
#[derive(Clone, Copy, Debug)]
struct Handle {
    pointer: sys::fmi2FMUstate,
    /// The calling-sequence state and time it holds (`None` once it was overwritten by a
    /// call whose outcome the fuzzer cannot know).
    holds: Option<(State, f64)>,
}

/// One instance under fuzzing and the fuzzer's model of it.
struct Fuzzed<'s> {
    session: Session<'s>,
    state: State,
    /// Live FMU states of this instance.
    handles: Vec<Handle>,
    /// Pointers of freed FMU states (only passed, never dereferenced by the FMU).
    freed: Vec<sys::fmi2FMUstate>,
    /// Serialized states taken from this instance, with what they hold.
    blobs: Vec<(Vec<u8>, (State, f64))>,
}

impl<'s> Fuzzed<'s> {
    fn new(subject: &'s Subject, rng: &mut ChaCha8Rng) -> Fuzzed<'s> {
        let name = ["fuzz", "fuzz%s%n", "100%", ""][rng.random_range(0..4)];
        let session = Session::named(subject, name, rng.random_bool(0.2)).expect("fmi2Instantiate");
        Fuzzed {
            session,
            state: State::Instantiated,
            handles: Vec::new(),
            freed: Vec::new(),
            blobs: Vec::new(),
        }
    }
}

/// A random Real: mostly near `start`, sometimes anything a careless master might send.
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

fn vr_list(
    rng: &mut ChaCha8Rng,
    subject: &Subject,
    base: BaseType,
    inputs_first: bool,
) -> Vec<u32> {
    let all = subject.vrs(base, |_| true);
    let inputs = subject.vrs(base, |v| v.causality == Causality::Input);
    let n = rng.random_range(0..=4);
    (0..n)
        .map(|_| match rng.random_range(0..100) {
            0..=79 if inputs_first && !inputs.is_empty() && rng.random_bool(0.7) => {
                inputs[rng.random_range(0..inputs.len())]
            }
            0..=84 if !all.is_empty() => all[rng.random_range(0..all.len())],
            0..=89 => subject.unknown_vr(base),
            90..=94 => u32::MAX,
            _ => rng.random(),
        })
        .collect()
}

fn start_of(subject: &Subject, base: BaseType, vr: u32) -> f64 {
    subject
        .variables
        .iter()
        .find(|v| v.base == base && v.vr == vr)
        .map_or(0.0, |v| v.start)
}

/// What one call did, for the oracle.
struct Outcome {
    function: Function,
    status: Option<Status>,
    /// fmi2SetFMUstate(Ok): the state the applied FMU state holds.
    restored: Option<State>,
    /// The instance was freed (fmi2FreeInstance).
    freed: bool,
    /// fmi2GetReal(Ok) values.
    reals: Vec<f64>,
    /// The arguments break a rule checked before anything is computed (a NaN or infinite
    /// communication point, h not finite and > 0): the call may only be refused, never fail.
    bad_arguments: bool,
    what: String,
}

/// Picks and makes one random call.
fn random_call(rng: &mut ChaCha8Rng, f: &mut Fuzzed<'_>, foreign: sys::fmi2FMUstate) -> Outcome {
    let subject = f.session.subject;
    let out = |function: Function, status: Option<Status>, what: String| Outcome {
        function,
        status,
        restored: None,
        freed: false,
        reals: Vec::new(),
        bad_arguments: false,
        what,
    };
    // One call in four moves the instance on as a careful master would, so that sequences
    // reach stepping (and the failures that stepping with random values provokes).
    if rng.random_bool(0.25) {
        let s = &mut f.session;
        return match f.state {
            State::Instantiated => out(
                Function::EnterInitializationMode,
                Some(s.enter_initialization()),
                "fmi2EnterInitializationMode (progress)".into(),
            ),
            State::InitializationMode => out(
                Function::ExitInitializationMode,
                Some(s.exit_initialization()),
                "fmi2ExitInitializationMode (progress)".into(),
            ),
            State::StepComplete => {
                let point = s.time;
                let status = s.step();
                out(
                    Function::DoStep,
                    Some(status),
                    format!("fmi2DoStep({point}, {}) (progress)", subject.step_size),
                )
            }
            _ => {
                let status = s.reset();
                if status == Status::Ok {
                    s.time = 0.0;
                }
                out(Function::Reset, Some(status), "fmi2Reset (progress)".into())
            }
        };
    }
    let s = &mut f.session;
    match rng.random_range(0..1000) {
        // The normal life of an instance, so that sequences get deep.
        0..=59 => {
            let start = [0.0, 0.0, 1.0, -1.0, f64::NAN, 1e300][rng.random_range(0..6)];
            let stop = match rng.random_range(0..5) {
                0 => Some(start + 10.0),
                1 => Some([start - 1.0, f64::NAN, f64::INFINITY, start][rng.random_range(0..4)]),
                2 => Some(start + rng.random_range(0.0..0.01)),
                _ => None,
            };
            let before = s.time;
            let status = s.setup(start, stop);
            if status != Status::Ok {
                s.time = before; // a refused call changes nothing
            }
            out(
                Function::SetupExperiment,
                Some(status),
                format!("fmi2SetupExperiment(start {start}, stop {stop:?})"),
            )
        }
        60..=109 => out(
            Function::EnterInitializationMode,
            Some(s.enter_initialization()),
            "fmi2EnterInitializationMode".into(),
        ),
        110..=169 => out(
            Function::ExitInitializationMode,
            Some(s.exit_initialization()),
            "fmi2ExitInitializationMode".into(),
        ),
        170..=419 => {
            let (point, h) = step_arguments(rng, s.time, subject.step_size);
            let status = s.do_step(point, h);
            if status == Status::Ok {
                s.time = point + h;
            }
            let mut o = out(
                Function::DoStep,
                Some(status),
                format!("fmi2DoStep({point}, {h})"),
            );
            o.bad_arguments = !(point.is_finite() && h > 0.0 && h.is_finite());
            o
        }
        420..=549 => {
            let vrs = vr_list(rng, subject, BaseType::Real, true);
            let values: Vec<f64> = vrs
                .iter()
                .map(|&vr| real(rng, start_of(subject, BaseType::Real, vr)))
                .collect();
            out(
                Function::SetReal,
                Some(s.set_reals(&vrs, &values)),
                format!("fmi2SetReal({vrs:?}, {values:?})"),
            )
        }
        550..=659 => {
            let all = rng.random_bool(0.3);
            let vrs = if all {
                subject.vrs(BaseType::Real, |_| true)
            } else {
                vr_list(rng, subject, BaseType::Real, false)
            };
            let result = s.get_reals(&vrs);
            let mut o = out(
                Function::GetReal,
                Some(*result.as_ref().err().unwrap_or(&Status::Ok)),
                format!(
                    "fmi2GetReal({})",
                    if all {
                        "all".into()
                    } else {
                        format!("{vrs:?}")
                    }
                ),
            );
            o.reals = result.unwrap_or_default();
            o
        }
        660..=689 => {
            let base = [BaseType::Integer, BaseType::Boolean][rng.random_range(0..2)];
            let vrs = vr_list(rng, subject, base, false);
            let values: Vec<i32> = vrs
                .iter()
                .map(|&vr| match rng.random_range(0..10) {
                    0 => i32::MIN,
                    1 => i32::MAX,
                    2 => -1,
                    3 => 2,
                    _ => start_of(subject, base, vr) as i32 ^ rng.random_range(0..2),
                })
                .collect();
            let (function, status) = match base {
                BaseType::Integer => (Function::SetInteger, s.set_integers(&vrs, &values)),
                _ => (Function::SetBoolean, s.set_booleans(&vrs, &values)),
            };
            out(
                function,
                Some(status),
                format!("{function}({vrs:?}, {values:?})"),
            )
        }
        690..=709 => {
            let base = [BaseType::Integer, BaseType::Boolean][rng.random_range(0..2)];
            let vrs = vr_list(rng, subject, base, false);
            let (function, result) = match base {
                BaseType::Integer => (Function::GetInteger, s.get_integers(&vrs).err()),
                _ => (Function::GetBoolean, s.get_booleans(&vrs).err()),
            };
            out(
                function,
                Some(result.unwrap_or(Status::Ok)),
                format!("{function}({vrs:?})"),
            )
        }
        // NULL pointers (and scratch arrays) with a random length, for any function.
        710..=769 => {
            let function =
                fmi2::state::TABLE[rng.random_range(0..fmi2::state::TABLE.len())].function;
            let n = [0, 1, 2, 7][rng.random_range(0..4)];
            let nulls: u8 = rng.random();
            if function == Function::FreeInstance {
                let mut o = out(function, None, "fmi2FreeInstance".into());
                s.free();
                o.freed = true;
                return o;
            }
            let status = s.call_with_nulls(function, n, nulls);
            match (function, status) {
                (Function::DoStep, Some(Status::Ok)) => s.time += subject.step_size,
                (Function::Reset, Some(Status::Ok)) => s.time = 0.0,
                _ => {}
            }
            out(
                function,
                status,
                format!("{function} with n = {n}, NULL mask {nulls:#010b}"),
            )
        }
        // FMU states.
        770..=809 => {
            let mut slot = pick_handle(rng, f, foreign, true);
            let before = slot;
            let status = f.session.get_fmu_state(&mut slot);
            let holds = (f.state, f.session.time);
            if status == Status::Ok {
                if let Some(h) = f.handles.iter_mut().find(|h| h.pointer == slot) {
                    h.holds = Some(holds);
                } else {
                    f.handles.push(Handle {
                        pointer: slot,
                        holds: Some(holds),
                    });
                }
            }
            out(
                Function::GetFMUstate,
                Some(status),
                format!("fmi2GetFMUstate({before:p}) -> {slot:p}"),
            )
        }
        810..=849 => {
            let handle = pick_handle(rng, f, foreign, false);
            let status = f.session.set_fmu_state(handle);
            let holds = f
                .handles
                .iter()
                .find(|h| h.pointer == handle)
                .and_then(|h| h.holds);
            if status == Status::Ok {
                if let Some((_, time)) = holds {
                    f.session.time = time;
                }
            }
            let mut o = out(
                Function::SetFMUstate,
                Some(status),
                format!("fmi2SetFMUstate({handle:p})"),
            );
            o.restored = holds.map(|(state, _)| state);
            o
        }
        850..=869 => {
            let mut slot = pick_handle(rng, f, foreign, true);
            let before = slot;
            let status = f.session.free_fmu_state(&mut slot);
            if status == Status::Ok && !before.is_null() {
                f.handles.retain(|h| h.pointer != before);
                f.freed.push(before);
            }
            out(
                Function::FreeFMUstate,
                Some(status),
                format!("fmi2FreeFMUstate({before:p})"),
            )
        }
        870..=899 => {
            let handle = pick_handle(rng, f, foreign, false);
            let holds = f
                .handles
                .iter()
                .find(|h| h.pointer == handle)
                .and_then(|h| h.holds);
            match f.session.serialized_size(handle) {
                Err(status) => out(
                    Function::SerializedFMUstateSize,
                    Some(status),
                    format!("fmi2SerializedFMUstateSize({handle:p})"),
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
                    out(
                        Function::SerializeFMUstate,
                        Some(result.err().unwrap_or(Status::Ok)),
                        format!("fmi2SerializeFMUstate({handle:p}, size {asked} of {size})"),
                    )
                }
            }
        }
        900..=929 => {
            let (mut blob, holds) = if f.blobs.is_empty() || rng.random_bool(0.1) {
                (vec![0u8; rng.random_range(0..64)], None)
            } else {
                let (blob, holds) = &f.blobs[rng.random_range(0..f.blobs.len())];
                (blob.clone(), Some(*holds))
            };
            let corrupted = !blob.is_empty() && rng.random_bool(0.4);
            if corrupted {
                match rng.random_range(0..3) {
                    0 => {
                        let i = rng.random_range(0..blob.len());
                        blob[i] ^= 1 << rng.random_range(0..8);
                    }
                    1 => blob.truncate(rng.random_range(0..blob.len())),
                    _ => blob.push(rng.random()),
                }
            }
            let mut slot = pick_handle(rng, f, foreign, true);
            let before = slot;
            let status = f.session.deserialize(&blob, &mut slot);
            if status == Status::Ok {
                let holds = if corrupted { None } else { holds };
                if let Some(h) = f.handles.iter_mut().find(|h| h.pointer == slot) {
                    h.holds = holds;
                } else {
                    f.handles.push(Handle {
                        pointer: slot,
                        holds,
                    });
                }
            }
            out(
                Function::DeSerializeFMUstate,
                Some(status),
                format!(
                    "fmi2DeSerializeFMUstate({} bytes{}, {before:p})",
                    blob.len(),
                    if corrupted { ", corrupted" } else { "" }
                ),
            )
        }
        930..=949 => {
            let function = [
                Function::GetStatus,
                Function::GetRealStatus,
                Function::GetIntegerStatus,
                Function::GetBooleanStatus,
                Function::GetStringStatus,
            ][rng.random_range(0..5)];
            let kind: sys::fmi2StatusKind =
                [0, 1, 2, 3, 4, 99, u32::MAX as _][rng.random_range(0..7)];
            let status = s.status_query(function, kind);
            out(function, status, format!("{function}(kind {kind})"))
        }
        950..=969 => {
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
            out(
                Function::SetDebugLogging,
                Some(status),
                "fmi2SetDebugLogging".into(),
            )
        }
        970..=979 => out(
            Function::Terminate,
            Some(s.terminate()),
            "fmi2Terminate".into(),
        ),
        980..=992 => {
            let status = s.reset();
            if status == Status::Ok {
                s.time = 0.0;
            }
            out(Function::Reset, Some(status), "fmi2Reset".into())
        }
        _ => {
            let mut o = out(Function::FreeInstance, None, "fmi2FreeInstance".into());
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

/// A handle to pass: a live one, a freed one, another instance's, a fake one or NULL.
fn pick_handle(
    rng: &mut ChaCha8Rng,
    f: &Fuzzed<'_>,
    foreign: sys::fmi2FMUstate,
    null_ok: bool,
) -> sys::fmi2FMUstate {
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
    states: std::collections::BTreeMap<&'static str, usize>,
    statuses: std::collections::BTreeMap<&'static str, usize>,
    refused_as_illegal: usize,
    /// The slowest call: its duration, sequence seed and description.
    slowest_call: (Duration, u64, String),
}

impl Coverage {
    fn summary(&self) -> String {
        let join = |m: &std::collections::BTreeMap<&str, usize>| {
            m.iter()
                .map(|(k, v)| format!("{k} {v}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        format!(
            "calls made in {}; statuses {}; {} calls the table forbids; slowest call {:.3} s \
             (seed {}): {}",
            join(&self.states),
            join(&self.statuses),
            self.refused_as_illegal,
            self.slowest_call.0.as_secs_f64(),
            self.slowest_call.1,
            self.slowest_call.2
        )
    }
}

/// Checks one call against the model and advances it; `Err` describes the violation.
fn check(f: &mut Fuzzed<'_>, outcome: &Outcome, coverage: &mut Coverage) -> Result<(), String> {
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
    let allowed = function.allowed_in(state);
    *coverage.states.entry(state.name()).or_default() += 1;
    *coverage.statuses.entry(status.name()).or_default() += 1;
    coverage.refused_as_illegal += usize::from(!allowed);
    if !allowed && status != Status::Error {
        return Err(format!(
            "{what} in {state}: {} (the table forbids it: fmi2Error)",
            status.name()
        ));
    }
    if allowed && !documented_statuses(function).contains(&status) {
        return Err(format!(
            "{what} in {state}: {} is not a documented status",
            status.name()
        ));
    }
    if status == Status::Error
        && !entries.iter().any(|e| {
            e.status == Some(Status::Error) && e.text().starts_with(&format!("{function}:"))
        })
    {
        return Err(format!(
            "{what} in {state}: fmi2Error without a log line naming {function}"
        ));
    }
    if let Some(bad) = entries.iter().find(|e| e.formatted.is_none()) {
        return Err(format!(
            "{what}: a log format with an undoubled '%': {:?}",
            bad.raw
        ));
    }
    if let Some(bad) = outcome.reals.iter().find(|v| !v.is_finite()) {
        return Err(format!("{what} in {state}: fmi2GetReal returned {bad}"));
    }
    if outcome.bad_arguments && status != Status::Error {
        return Err(format!(
            "{what} in {state}: {} (bad arguments: fmi2Error)",
            status.name()
        ));
    }
    let possible = if allowed && !outcome.bad_arguments {
        next_states(function, state, status, outcome.restored)
    } else {
        vec![state]
    };
    let reported = f.session.reported_state()?;
    let now = State::ALL
        .into_iter()
        .find(|s| s.name() == reported)
        .ok_or_else(|| format!("unknown state {reported}"))?;
    if !possible.contains(&now) {
        return Err(format!(
            "{what} in {state} returned {}: now in {now}, expected one of {possible:?}",
            status.name()
        ));
    }
    f.state = now;
    Ok(())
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
    let mut bystander = Session::in_state(other, State::StepComplete)?;
    let foreign = bystander.take_fmu_state()?;
    let mut fuzzed = Fuzzed::new(subject, &mut rng);
    let length = rng.random_range(1..=80);
    let mut history: Vec<String> = Vec::new();
    let mut calls = 0;
    for _ in 0..length {
        if fuzzed.session.c.is_null() {
            fuzzed = Fuzzed::new(subject, &mut rng);
            history.push("(new instance)".into());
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
        if let Err(error) = check(&mut fuzzed, &outcome, coverage) {
            let shown = history.len().saturating_sub(15);
            return Err(format!(
                "{} seed {seed}: {error}\nlast calls:\n  {}\nlog:\n{}",
                subject.model_identifier,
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
    let subject = subject(model_identifier).expect("packaged FMU (run `cargo fmu`)");
    let other = system_tests::packaged::subject(other_identifier).expect("packaged FMU");
    let base: u64 = env_or("FUZZ_SEED", 5);
    let sequences: u64 = env_or("FUZZ_SEQUENCES", 10_000);
    let budget = Duration::from_secs_f64(env_or("FUZZ_SECONDS", 15.0));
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
        "fuzz {model_identifier}: {run} sequences (seeds {base}..{}), {calls} calls in {:.1} s; \
         slowest sequence {:.3} s (seed {})\n  {}",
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
}

#[test]
fn plant_survives_random_call_sequences() {
    fuzz("fmu_plant", "fmu_controller");
}

#[test]
fn controller_survives_random_call_sequences() {
    fuzz("fmu_controller", "fmu_plant");
}
