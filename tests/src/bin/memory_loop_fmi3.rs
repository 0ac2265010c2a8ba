//! The memory harness of the FMI 3.0 binaries: the whole life of an instance, over and over,
//! for both shipped FMUs (`binaries/x86_64-linux/<id>.so` of `target/fmu/fmi3/<id>.fmu`):
//!
//! refused instantiations (wrong token, eventModeUsed without Event Mode) / debug logging (and a refused
//! category) / initialize with a parameter set / Event Mode where the FMU has it (inputs set,
//! outputs read, fmi3UpdateDiscreteStates, fmi3EnterStepMode) / step with inputs / get, set, free
//! FMU states / serialize, deserialize (and corrupt and truncated blobs) / refused and illegal
//! calls, each ending the run (Terminated) and brought back by fmi3SetFMUState or fmi3Reset / a
//! failed computation / terminate / reset / initialize again / free with FMU states still
//! outstanding.
//!
//!     cargo run --profile test-opt -p system_tests --bin memory_loop_fmi3 -- \
//!         [--iterations N] [--rss-at N1,N2,...] [--fmu fmu_plant|fmu_controller|both]
//!
//! Run it under valgrind (scripts/valgrind_memory.sh) for leaks and invalid accesses, and
//! without it for the resident set: with `--rss-at`, prints `rss_kib <iterations> <VmRSS>`
//! after those iterations. The libraries stay loaded until the process ends (`process::exit`
//! with the subjects alive), so that their one-time statics (variable tables, the panic hook)
//! are still reachable at exit instead of being reported as lost with an unloaded library.

use fmi3::state::{Function, State};
use fmi3::Status;
use fmi3_conformance::{Session, Subject};
use model_description::{BaseType, Causality};
use system_tests::packaged_fmi3::{subject_with_provoker, MODEL_IDENTIFIERS};

fn main() {
    match run() {
        Ok(subjects) => {
            println!("memory_loop_fmi3: ok");
            // Exit with the libraries still loaded (see the module documentation).
            std::mem::forget(subjects);
            std::process::exit(0)
        }
        Err(message) => {
            eprintln!("memory_loop_fmi3: {message}");
            std::process::exit(1)
        }
    }
}

fn run() -> Result<Vec<Subject>, String> {
    let mut iterations = 20usize;
    let mut rss_at: Vec<usize> = Vec::new();
    let mut which = "both".to_owned();
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        let mut value = || args.next().ok_or_else(|| format!("{arg} needs a value"));
        match arg.as_str() {
            "--iterations" => {
                iterations = value()?.parse().map_err(|e| format!("--iterations: {e}"))?
            }
            "--rss-at" => {
                rss_at = value()?
                    .split(',')
                    .map(|n| n.parse().map_err(|e| format!("--rss-at: {e}")))
                    .collect::<Result<_, String>>()?
            }
            "--fmu" => which = value()?,
            other => return Err(format!("unknown argument {other}")),
        }
    }
    let chosen: Vec<&str> = MODEL_IDENTIFIERS
        .into_iter()
        .filter(|id| which == "both" || which == *id)
        .collect();
    if chosen.is_empty() {
        return Err(format!(
            "--fmu {which}: not fmu_plant, fmu_controller or both"
        ));
    }
    let subjects: Vec<Subject> = chosen
        .iter()
        .map(|id| subject_with_provoker(id))
        .collect::<Result<_, _>>()?;
    let last = iterations.max(rss_at.iter().copied().max().unwrap_or(0));
    for k in 1..=last {
        for s in &subjects {
            life(s, k).map_err(|e| format!("{} iteration {k}: {e}", s.model_identifier))?;
        }
        if rss_at.contains(&k) {
            println!("rss_kib {k} {}", rss_kib()?);
        }
    }
    Ok(subjects)
}

/// VmRSS of this process, in KiB.
fn rss_kib() -> Result<u64, String> {
    let status = std::fs::read_to_string("/proc/self/status").map_err(|e| e.to_string())?;
    status
        .lines()
        .find_map(|line| line.strip_prefix("VmRSS:"))
        .and_then(|rest| rest.trim().trim_end_matches("kB").trim().parse().ok())
        .ok_or_else(|| "no VmRSS in /proc/self/status".to_owned())
}

fn ok(session: &Session<'_>, got: Status, what: &str) -> Result<(), String> {
    fmi3_conformance::expect(got, Status::Ok, what)
        .map_err(|e| format!("{e}; log:\n{}", session.log.dump()))
}

/// A refusal: fmi3Error, and the instance Terminated.
fn refused(session: &mut Session<'_>, got: Status, what: &str) -> Result<(), String> {
    fmi3_conformance::expect(got, Status::Error, what)?;
    match session.reported_state()? {
        State::TerminatedByError => Ok(()),
        other => Err(format!("{what}: refused, but the instance is in {other}")),
    }
}

/// Refused instantiations (a wrong token; eventModeUsed on an FMU without Event Mode) go
/// through the logger and allocate nothing lasting.
fn refused_instantiations(s: &Subject) -> Result<(), String> {
    let wrong = Subject {
        api: s.api.clone(),
        token: "{00000000-0000-0000-0000-000000000000}".to_owned(),
        model_identifier: s.model_identifier.clone(),
        variables: Vec::new(),
        event_mode: s.event_mode,
        step_size: s.step_size,
        steps: 1,
        provoke_failure: None,
        provoke_panic: None,
    };
    if Session::named(&wrong, "memory", true, false).is_ok() {
        return Err("a wrong instantiationToken was accepted".into());
    }
    if !s.event_mode && Session::named(s, "memory", true, true).is_ok() {
        return Err("eventModeUsed was accepted by an FMU without Event Mode".into());
    }
    Ok(())
}

/// One whole life of an instance of `s` (iteration `k` varies the details).
fn life(s: &Subject, k: usize) -> Result<(), String> {
    refused_instantiations(s)?;
    let event_mode = s.event_mode && k.is_multiple_of(3);
    let mut session = Session::named(s, "memory#loop%", k.is_multiple_of(2), event_mode)?;
    if k.is_multiple_of(3) {
        let got = session.set_debug_logging(true, Some(&["logEvents", "logAll"]));
        ok(&session, got, "fmi3SetDebugLogging")?;
    }
    let got = session.set_debug_logging(true, Some(&["logNothing"]));
    refused(&mut session, got, "an unknown category")?;
    let got = session.reset();
    ok(&session, got, "fmi3Reset after the refusal")?;
    let got = session.enter_initialization(0.0, Some(1.0));
    ok(&session, got, "fmi3EnterInitializationMode")?;
    // A parameter set to another valid value and back (the first settable Float64 parameter).
    if let Some(parameter) = s
        .variables
        .iter()
        .find(|v| v.base == BaseType::Real && v.settable && v.causality == Causality::Parameter)
    {
        if let Some(other) = parameter.other_values() {
            let got = session.set_value(parameter, &other);
            ok(&session, got, "setting a parameter")?;
            let got = session.set_value(parameter, &parameter.start);
            ok(&session, got, "setting it back")?;
        }
    }
    let initialized = session.take_fmu_state()?;
    let got = session.set_float64(&[u32::MAX], &[0.0]);
    refused(&mut session, got, "an unknown value reference")?;
    let got = session.set_fmu_state(initialized);
    ok(&session, got, "fmi3SetFMUState back to Initialization Mode")?;
    let got = session.exit_initialization();
    ok(&session, got, "fmi3ExitInitializationMode")?;
    if event_mode {
        event_mode_exchange(&mut session)?;
    }
    session.run(10, k)?;

    // FMU states: get, step, set back, overwrite, serialize, deserialize, free.
    let mut state = session.take_fmu_state()?;
    let at = session.time;
    session.run(3, k)?;
    let got = session.set_fmu_state(state);
    ok(&session, got, "fmi3SetFMUState")?;
    session.time = at;
    let got = session.get_fmu_state(&mut state);
    ok(&session, got, "fmi3GetFMUState over a state")?;
    let blob = session.serialize(state)?;
    let mut restored = std::ptr::null_mut();
    let got = session.deserialize(&blob, &mut restored);
    ok(&session, got, "fmi3DeserializeFMUState")?;
    let got = session.deserialize(&blob, &mut restored);
    ok(&session, got, "fmi3DeserializeFMUState over a state")?;
    let mut corrupt = blob.clone();
    corrupt[blob.len() / 2] ^= 0x10;
    let mut none = std::ptr::null_mut();
    let got = session.deserialize(&corrupt, &mut none);
    refused(&mut session, got, "a corrupt blob")?;
    let got = session.deserialize(&blob[..blob.len() / 2], &mut none);
    refused(&mut session, got, "a truncated blob")?;
    let got = session.set_fmu_state(restored);
    ok(&session, got, "fmi3SetFMUState of a deserialized state")?;
    let got = session.free_fmu_state(&mut restored);
    ok(&session, got, "fmi3FreeFMUState")?;
    session.run(5, k)?;

    // Refused and illegal calls (each logged, each ending the run), brought back by the state.
    let got = session.get_fmu_state(&mut state);
    ok(&session, got, "fmi3GetFMUState")?;
    let at = session.time;
    let got = session.do_step(f64::NAN, s.step_size).status;
    refused(&mut session, got, "fmi3DoStep at NaN")?;
    let got = session.set_fmu_state(state);
    ok(&session, got, "fmi3SetFMUState")?;
    let got = session.enter_initialization(0.0, None);
    refused(&mut session, got, "an illegal call")?;
    let got = session.set_fmu_state(state);
    ok(&session, got, "fmi3SetFMUState")?;
    let got = session
        .call_with_nulls(Function::GetFloat64, 3, 0b11)
        .unwrap_or(Status::Fatal);
    refused(&mut session, got, "NULL arrays")?;
    let got = session.set_fmu_state(state);
    ok(&session, got, "fmi3SetFMUState")?;
    session.time = at;

    // Terminate, reset, initialize again; sometimes a failed computation first.
    if k % 4 == 1 && !event_mode {
        if let Some(provoke) = s.provoke_failure {
            provoke(&mut session)?;
            let got = session.reset();
            ok(&session, got, "fmi3Reset after the failure")?;
        }
    } else {
        let got = session.terminate();
        ok(&session, got, "fmi3Terminate")?;
        let got = session.reset();
        ok(&session, got, "fmi3Reset")?;
    }
    session.drive_to(if event_mode {
        State::EventMode
    } else {
        State::StepMode
    })?;
    if event_mode {
        event_mode_exchange(&mut session)?;
    }
    session.run(3, k)?;
    // Freed with FMU states still outstanding (`state`, `initialized`, and a new one).
    session.take_fmu_state()?;
    session.free();
    Ok(())
}

/// In Event Mode: the inputs set, the outputs read, then back to Step Mode.
fn event_mode_exchange(session: &mut Session<'_>) -> Result<(), String> {
    session.apply_inputs(0, 1)?;
    let outputs = session
        .subject
        .vrs(BaseType::Real, |v| v.causality.is_output());
    session
        .get_float64(&outputs)
        .map_err(|s| session.failed("fmi3GetFloat64 in Event Mode", s))?;
    let (got, _, _) = session.update_discrete_states();
    ok(session, got, "fmi3UpdateDiscreteStates")?;
    let got = session.enter_step_mode();
    ok(session, got, "fmi3EnterStepMode")
}
