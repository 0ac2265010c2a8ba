//! Pointer arguments: NULL, foreign and freed instances, NULL for every pointer argument, and
//! empty arrays with NULL pointers.

use std::ptr;

use fmi_sys::fmi3 as sys;
use model_description::BaseType;

use super::harness::{call, collect, ensure, reachable, refused, Call};
use crate::calls::{call_benign, Benign};
use crate::session::{expect, status, Session};
use crate::Subject;
use fmi3::state::{Function, State, TABLE};
use fmi3::status::Status;

/// A NULL instance, a pointer that is no instance, and a freed instance: fmi3Error for every
/// function, nothing read; fmi3FreeInstance ignores them.
pub(super) fn null_and_foreign_instances(subject: &Subject) -> Result<(), String> {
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
pub(super) fn null_arguments(subject: &Subject) -> Result<(), String> {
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
pub(super) fn empty_arrays_with_null_pointers(subject: &Subject) -> Result<(), String> {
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
