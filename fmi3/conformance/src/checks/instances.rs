//! Instances: the version, what fmi3InstantiateCoSimulation accepts, fmi3Reset, several
//! instances side by side (interleaved, in threads, and handles passed to another FMU).

use std::ffi::{c_char, CString};
use std::ptr;

use fmi_sys::fmi3 as sys;

use super::harness::{collect, ensure, settable_now};
#[cfg(doc)]
use super::CHECKS;
use crate::calls::{call_benign, Benign};
use crate::recorder::LogRecorder;
use crate::session::{expect, status, Session};
use crate::Subject;
use fmi3::state::{State, TABLE};
use fmi3::status::Status;

/// fmi3GetVersion is "3.0".
pub(super) fn version(subject: &Subject) -> Result<(), String> {
    // SAFETY: returns a static NUL-terminated string.
    let version = unsafe { std::ffi::CStr::from_ptr((subject.api.get_version)()) }.to_owned();
    ensure!(version.as_bytes() == b"3.0", "fmi3GetVersion = {version:?}");
    Ok(())
}

/// What fmi3InstantiateCoSimulation refuses (NULL, logged when there is a callback) and
/// accepts; fmi3InstantiateModelExchange and fmi3InstantiateScheduledExecution return NULL.
pub(super) fn instantiate_refusals(subject: &Subject) -> Result<(), String> {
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

/// fmi3Reset: start values back, time back, debug categories kept, earlier FMU states still
/// valid, and a run after fmi3Reset is bit-equal to a fresh instance's.
pub(super) fn reset_restores_a_fresh_instance(subject: &Subject) -> Result<(), String> {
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

/// Two instances stepped alternately give exactly what each gives alone.
pub(super) fn two_instances_interleaved(subject: &Subject) -> Result<(), String> {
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
pub(super) fn instances_in_threads(subject: &Subject) -> Result<(), String> {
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
