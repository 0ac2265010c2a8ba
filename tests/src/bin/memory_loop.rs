//! The memory harness: the whole life of an instance, over and
//! over, for both shipped FMUs (`binaries/linux64/<id>.so` of `target/fmu/<id>.fmu`):
//!
//! instantiate (and a refused instantiate) / debug logging / setup / initialize with a parameter
//! set / step with inputs / get, set, free FMU states / serialize, deserialize (and a corrupt
//! blob) / refused and illegal calls, logged / a failed computation (Error state) / terminate /
//! reset / initialize again / free with FMU states still outstanding.
//!
//!     cargo run --release -p system_tests --bin memory_loop -- [--iterations N] \
//!         [--rss-at N1,N2,...] [--fmu fmu_plant|fmu_controller|both]
//!
//! Run it under valgrind (scripts/valgrind_memory.sh) for leaks and invalid accesses, and
//! without it for the resident set: with `--rss-at`, prints `rss_kib <iterations> <VmRSS>`
//! after those iterations. The libraries stay loaded until the process ends (`process::exit`
//! with the subjects alive), so that their one-time statics (variable tables, the panic hook)
//! are still reachable at exit instead of being reported as lost with an unloaded library.

use fmi2::{State, Status};
use fmi2_conformance::{Provoker, Session, Subject};
use model_description::BaseType;
use system_tests::packaged::{subject, MODEL_IDENTIFIERS};

fn main() {
    match run() {
        Ok(subjects) => {
            println!("memory_loop: ok");
            // Exit with the libraries still loaded (see the module documentation).
            std::mem::forget(subjects);
            std::process::exit(0)
        }
        Err(message) => {
            eprintln!("memory_loop: {message}");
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
        .map(|id| subject(id))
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

fn ok(got: Status, what: &str) -> Result<(), String> {
    fmi2_conformance::expect(got, Status::Ok, what)
}

fn refused(got: Status, what: &str) -> Result<(), String> {
    fmi2_conformance::expect(got, Status::Error, what)
}

/// One whole life of an instance of `s` (iteration `k` varies the details).
fn life(s: &Subject, k: usize) -> Result<(), String> {
    // A refused instantiate (wrong GUID) goes through the logger and allocates nothing lasting.
    let wrong = Subject {
        api: s.api.clone(),
        guid: "{00000000-0000-0000-0000-000000000000}".to_owned(),
        model_identifier: s.model_identifier.clone(),
        variables: Vec::new(),
        step_size: s.step_size,
        steps: 1,
        provoke_failure: None,
        provoke_panic: None,
    };
    if Session::new(&wrong).is_ok() {
        return Err("a wrong GUID was accepted".into());
    }

    let mut session = Session::named(s, "memory%loop", k.is_multiple_of(2))?;
    if k.is_multiple_of(3) {
        ok(
            session.set_debug_logging(true, Some(&["logEvents", "logAll"])),
            "fmi2SetDebugLogging",
        )?;
    }
    refused(
        session.set_debug_logging(true, Some(&["logNothing"])),
        "an unknown category",
    )?;
    ok(session.setup(0.0, Some(1.0)), "fmi2SetupExperiment")?;
    ok(
        session.enter_initialization(),
        "fmi2EnterInitializationMode",
    )?;
    // A parameter set to another valid value (the first settable Real parameter).
    if let Some(parameter) = s.variables.iter().find(|v| {
        v.base == BaseType::Real
            && v.settable
            && v.causality == model_description::Causality::Parameter
    }) {
        if let Some(other) = parameter.other_value() {
            ok(session.set_value(parameter, other), "setting a parameter")?;
            ok(
                session.set_value(parameter, parameter.start),
                "setting it back",
            )?;
        }
    }
    refused(
        session.set_reals(&[u32::MAX], &[0.0]),
        "an unknown value reference",
    )?;
    ok(session.exit_initialization(), "fmi2ExitInitializationMode")?;
    session.run(10, k)?;

    // FMU states: get, step, set back, serialize, deserialize, overwrite, free.
    let mut state = session.take_fmu_state()?;
    let at = session.time;
    session.run(3, k)?;
    ok(session.set_fmu_state(state), "fmi2SetFMUstate")?;
    session.time = at;
    ok(
        session.get_fmu_state(&mut state),
        "fmi2GetFMUstate over a state",
    )?;
    let blob = session.serialize(state)?;
    let mut restored = std::ptr::null_mut();
    ok(
        session.deserialize(&blob, &mut restored),
        "fmi2DeSerializeFMUstate",
    )?;
    ok(
        session.deserialize(&blob, &mut restored),
        "fmi2DeSerializeFMUstate over a state",
    )?;
    let mut corrupt = blob.clone();
    corrupt[blob.len() / 2] ^= 0x10;
    let mut none = std::ptr::null_mut();
    refused(session.deserialize(&corrupt, &mut none), "a corrupt blob")?;
    refused(
        session.deserialize(&blob[..blob.len() / 2], &mut none),
        "a truncated blob",
    )?;
    ok(
        session.set_fmu_state(restored),
        "fmi2SetFMUstate of a deserialized state",
    )?;
    ok(session.free_fmu_state(&mut restored), "fmi2FreeFMUstate")?;
    session.run(5, k)?;

    // Refused and illegal calls (each logged).
    refused(session.do_step(f64::NAN, s.step_size), "fmi2DoStep at NaN")?;
    refused(session.enter_initialization(), "an illegal call")?;
    let _ = session.call_with_nulls(fmi2::Function::GetReal, 3, 0b11);

    // Terminate, reset, initialize again; sometimes a failed computation first.
    if k % 4 == 1 {
        if let Some(provoke) = failure_of(s) {
            provoke(&mut session)?;
            ok(session.reset(), "fmi2Reset in Error")?;
        }
    } else {
        ok(session.terminate(), "fmi2Terminate")?;
        ok(session.reset(), "fmi2Reset")?;
    }
    session.drive_to(State::StepComplete)?;
    session.run(3, k)?;
    // Freed with FMU states still outstanding (`state`, and a new one).
    session.take_fmu_state()?;
    session.free();
    Ok(())
}

/// How to make a failed computation of each FMU (the instance enters the Error state).
fn failure_of(s: &Subject) -> Option<Provoker> {
    fn vr(session: &Session<'_>, name: &str) -> Result<u32, String> {
        session
            .subject
            .variables
            .iter()
            .find(|v| v.name == name && v.base == BaseType::Real)
            .map(|v| v.vr)
            .ok_or_else(|| format!("no Real {name}"))
    }
    fn plant(session: &mut Session<'_>) -> Result<(), String> {
        let u2 = vr(session, "U[2]")?;
        ok(session.set_reals(&[u2], &[1e6]), "U[2] = 1e6")?;
        refused(session.step_by(0.5), "a step into the singularity")
    }
    fn controller(session: &mut Session<'_>) -> Result<(), String> {
        let q2 = vr(session, "q[2]")?;
        let u1 = vr(session, "U[1]")?;
        ok(session.set_reals(&[q2], &[5.0]), "q[2] = 5")?;
        match session.get_reals(&[u1]) {
            Err(Status::Error) => Ok(()),
            other => Err(format!("GetReal(U) with q[2] out of bounds: {other:?}")),
        }
    }
    match s.model_identifier.as_str() {
        "fmu_plant" => Some(plant),
        "fmu_controller" => Some(controller),
        _ => None,
    }
}
