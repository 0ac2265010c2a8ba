//! Value references and counts: nValues against the elements the value references name,
//! unknown value references, and the types these FMUs have no variable of.

use std::ptr;

use fmi_sys::fmi3 as sys;
use model_description::BaseType;

#[cfg(doc)]
use super::arguments::empty_arrays_with_null_pointers;
use super::harness::{collect, refused, settable_now, CallWithVr, Restorer};
use crate::session::{expect, status, Session};
use crate::{Subject, VariableInfo};
use fmi3::state::{Function, State};
use fmi3::status::Status;

/// nValues must equal the elements the value references name: too few, too many and zero are
/// refused with both counts named, and a refused Get writes nothing, a refused Set sets nothing.
pub(super) fn value_counts_match_the_elements(subject: &Subject) -> Result<(), String> {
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
pub(super) fn unknown_value_references(subject: &Subject) -> Result<(), String> {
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

/// fmi3Get/Set of every type these FMUs have no variable of is refused when it names value
/// references (whatever they are), naming the type; with none it is fmi3OK
/// ([`empty_arrays_with_null_pointers`]), but nValues > 0 with no value reference is refused.
pub(super) fn absent_types_refused(subject: &Subject) -> Result<(), String> {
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
