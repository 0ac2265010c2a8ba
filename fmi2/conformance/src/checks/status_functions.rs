//! The fmi2Get*Status family, and the functions this runtime does not support.

use std::ptr;

use fmi_sys::fmi2 as sys;

use super::harness::{call, collect};
use crate::session::{status, Session};
use crate::Subject;
use fmi2::state::{Function, State};
use fmi2::status::Status;

/// The fmi2Get*Status family.
pub(super) fn status_functions(subject: &Subject) -> Result<(), String> {
    let mut failures = Vec::new();
    let mut session = Session::in_state(subject, State::StepComplete)?;
    session.run(2, 0)?;
    let c = session.c;
    let api = &subject.api;
    let mut real = f64::NAN;
    let mut boolean = 7;
    let mut integer = 7;
    let mut st: sys::fmi2Status = 99;
    let mut string: sys::fmi2String = ptr::null();
    // SAFETY: a live handle and writable out-parameters.
    let results = unsafe {
        [
            (
                "fmi2GetRealStatus(fmi2LastSuccessfulTime)",
                status((api.get_real_status)(
                    c,
                    sys::fmi2StatusKind_fmi2LastSuccessfulTime,
                    &mut real,
                )),
                Status::Ok,
            ),
            (
                "fmi2GetBooleanStatus(fmi2Terminated)",
                status((api.get_boolean_status)(
                    c,
                    sys::fmi2StatusKind_fmi2Terminated,
                    &mut boolean,
                )),
                Status::Ok,
            ),
            (
                "fmi2GetStatus(fmi2DoStepStatus)",
                status((api.get_status)(
                    c,
                    sys::fmi2StatusKind_fmi2DoStepStatus,
                    &mut st,
                )),
                Status::Discard,
            ),
            (
                "fmi2GetStringStatus(fmi2PendingStatus)",
                status((api.get_string_status)(
                    c,
                    sys::fmi2StatusKind_fmi2PendingStatus,
                    &mut string,
                )),
                Status::Discard,
            ),
            (
                "fmi2GetIntegerStatus(fmi2DoStepStatus)",
                status((api.get_integer_status)(
                    c,
                    sys::fmi2StatusKind_fmi2DoStepStatus,
                    &mut integer,
                )),
                Status::Error,
            ),
            (
                "fmi2GetRealStatus(fmi2DoStepStatus)",
                status((api.get_real_status)(
                    c,
                    sys::fmi2StatusKind_fmi2DoStepStatus,
                    &mut real,
                )),
                Status::Error,
            ),
            (
                "fmi2GetBooleanStatus(99)",
                status((api.get_boolean_status)(c, 99, &mut boolean)),
                Status::Error,
            ),
        ]
    };
    for (what, got, want) in results {
        if got != want {
            failures.push(format!("{what}: {} (expected {})", got.name(), want.name()));
        }
    }
    if real.to_bits() != session.time.to_bits() {
        failures.push(format!(
            "fmi2LastSuccessfulTime = {real}, time {}",
            session.time
        ));
    }
    if boolean != 0 {
        failures.push(format!("fmi2Terminated = {boolean}"));
    }
    collect(failures)
}

/// The unsupported functions return fmi2Error naming the capability flag.
pub(super) fn unsupported_functions_name_their_flag(subject: &Subject) -> Result<(), String> {
    let mut failures = Vec::new();
    let mut session = Session::in_state(subject, State::StepComplete)?;
    for (function, flag) in [
        (
            Function::GetDirectionalDerivative,
            "providesDirectionalDerivative",
        ),
        (Function::SetRealInputDerivatives, "canInterpolateInputs"),
        (
            Function::GetRealOutputDerivatives,
            "maxOutputDerivativeOrder",
        ),
    ] {
        let got = call(&mut session, function, false)?;
        if got != Status::Error || !session.log.contains(&[function.name(), flag]) {
            failures.push(format!("{function}: {} without naming {flag}", got.name()));
        }
    }
    let got = call(&mut session, Function::CancelStep, false)?;
    if got != Status::Error || !session.log.contains(&["fmi2CancelStep", "cancel"]) {
        failures.push(format!("fmi2CancelStep: {} without saying why", got.name()));
    }
    collect(failures)
}
