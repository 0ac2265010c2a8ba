//! Pointer arguments and value references: NULL pointers, empty arrays, unknown references.

use std::ptr;

use fmi_sys::fmi2 as sys;
use model_description::BaseType;

use super::harness::{collect, invoke, reachable};
use crate::session::{expect, status, Session};
use crate::Subject;
use fmi2::state::{Function, State, TABLE};
use fmi2::status::Status;

/// NULL for every pointer argument: fmi2Error, logged, nothing broken.
pub(super) fn null_arguments(subject: &Subject) -> Result<(), String> {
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
pub(super) fn empty_arrays_with_null_pointers(subject: &Subject) -> Result<(), String> {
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
pub(super) fn unknown_value_references(subject: &Subject) -> Result<(), String> {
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
