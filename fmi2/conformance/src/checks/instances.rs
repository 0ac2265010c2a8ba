//! Instances: version and platform, what fmi2Instantiate accepts, fmi2Reset, several instances
//! side by side (interleaved, in threads, and handles passed to another FMU).

use std::ffi::{c_char, CStr, CString};
use std::ptr;

use fmi_sys::fmi2 as sys;

use super::harness::{collect, ensure, invoke, settable_now};
use crate::recorder::LogRecorder;
use crate::session::{expect, Session};
use crate::{Subject, VariableInfo};
use fmi2::state::{State, TABLE};
use fmi2::status::Status;

/// fmi2GetVersion is "2.0" and fmi2GetTypesPlatform "default".
pub(super) fn version_and_platform(subject: &Subject) -> Result<(), String> {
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
pub(super) fn instantiate_refusals(subject: &Subject) -> Result<(), String> {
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

/// fmi2Reset: start values back, time back, debug categories kept, earlier FMU states still
/// valid, and Reset + SetupExperiment + Enter/ExitInitializationMode is bit-equal to a fresh
/// instance over a run.
pub(super) fn reset_restores_a_fresh_instance(subject: &Subject) -> Result<(), String> {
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

/// Two instances stepped alternately give exactly what each gives alone.
pub(super) fn two_instances_interleaved(subject: &Subject) -> Result<(), String> {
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
pub(super) fn instances_in_threads(subject: &Subject) -> Result<(), String> {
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

/// Handles of FMU `a` given to the functions of FMU `b` (another FMU loaded in the same
/// process) are refused with fmi2Error, fmi2FreeInstance ignores them, and `a` goes on. Not in
/// [`CHECKS`](super::CHECKS): it takes two subjects.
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
