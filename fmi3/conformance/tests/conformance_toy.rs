//! The FMI 3.0 conformance suite on the toy FMU, whose 75 FMI 3.0 symbols `export_fmu!` defines
//! in this test binary; plus the toy-specific cases (failures and panics at each place, the
//! Event Mode evaluation against the toy's formula, exit refusal, Boolean bytes, enumerations).
#![allow(clippy::unwrap_used, clippy::expect_used)]
// The tests call the exported C functions directly.
#![allow(unsafe_code)]

mod toy;

use fmi3::{State, Status};
use fmi3_conformance::{self as conformance, Session, Subject};
use toy::vr;

fmi3::export_fmu!(toy::Toy);

fn subject() -> Subject {
    toy::subject(fmi3_conformance::linked_api!())
}

macro_rules! conformance_tests {
    ($($(#[$attribute:meta])* $name:ident),* $(,)?) => {
        $(
            #[test]
            $(#[$attribute])*
            fn $name() {
                if let Err(failure) = conformance::run_check(&subject(), stringify!($name)) {
                    panic!("{}: {failure}", stringify!($name));
                }
            }
        )*
    };
}

conformance_tests!(
    version,
    instantiate_refusals,
    illegal_calls_from_the_table,
    allowed_calls_from_the_table,
    null_and_foreign_instances,
    null_arguments,
    empty_arrays_with_null_pointers,
    value_counts_match_the_elements,
    unknown_value_references,
    time_is_value_reference_0,
    absent_types_refused,
    non_finite_values_refused,
    value_rules,
    set_rules_by_causality_and_variability,
    reset_restores_a_fresh_instance,
    fmu_state_round_trip,
    fmu_state_overwrite_and_free,
    serialized_state_round_trip,
    bad_serialized_states_refused,
    foreign_fmu_state_pointers_refused,
    get_after_set_in_step_mode,
    get_after_set_survives_fmu_states,
    event_mode_feedthrough,
    enter_event_mode_needs_event_mode_used,
    fmu_state_keeps_the_instantiation_promise,
    two_instances_interleaved,
    instances_in_threads,
    do_step_time_rule,
    enter_initialization_mode_experiment_rule,
    debug_logging,
    hash_escaping_and_no_printf,
    unsupported_functions_name_their_flag,
    outputs_after_a_refusal_are_those_of_the_current_state,
    failed_computation_terminates_keeping_the_last_good_values,
    panic_is_fatal_and_contained,
);

#[test]
fn every_check_of_the_suite_is_a_test_here() {
    assert_eq!(conformance::CHECKS.len(), 35);
    assert!(conformance::skipped(&subject()).is_empty());
}

#[test]
fn run_all_checks_at_once() {
    conformance::run_all(&subject()).unwrap();
}

#[test]
fn toy_solves_its_equation() {
    // y' = -a y with y(0) = y0: y(t) = y0 e^{-a t}; RK4 with 4 substeps of 2.5e-3 over 100
    // steps is accurate to ~1e-12 relative, far below the 1e-9 asked.
    let subject = subject();
    let mut session = Session::in_state(&subject, State::StepMode).unwrap();
    for _ in 0..100 {
        assert_eq!(session.step(), Status::Ok);
    }
    let y = session.get_float64(&[vr("y")]).unwrap()[0];
    let exact = 0.5 * (-session.time).exp();
    assert!((y - exact).abs() <= 1e-9 * exact, "y = {y}, exact {exact}");
    assert_eq!(
        session.get_float64(&[vr("g")]).unwrap(),
        [y, 2.0 * y, 3.0 * y]
    );
    assert_eq!(session.get_int64(&[vr("steps")]).unwrap(), [100]);
    assert_eq!(session.get_boolean(&[vr("positive")]).unwrap(), [true]);
    assert_eq!(session.get_float64(&[0]).unwrap(), [session.time]);
}

#[test]
fn euler_is_the_enumeration_item_1() {
    // Explicit Euler with 1 substep: y1 = y0 (1 - a h) exactly.
    let subject = subject();
    let mut session = Session::in_state(&subject, State::InitializationMode).unwrap();
    assert_eq!(
        session.set_int64(&[vr("method"), vr("substeps")], &[1, 1]),
        Status::Ok
    );
    assert_eq!(session.exit_initialization(), Status::Ok);
    assert_eq!(session.step(), Status::Ok);
    assert_eq!(
        session.get_float64(&[vr("y")]).unwrap(),
        [0.5 * (1.0 - 0.01)]
    );
    let mut init = Session::in_state(&subject, State::InitializationMode).unwrap();
    assert_eq!(init.set_int64(&[vr("method")], &[2]), Status::Error);
    assert!(init
        .log
        .contains(&["fmi3SetInt64: method = 2 refused: must be one of 0 (rk4), 1 (euler)"]));
}

#[test]
fn event_mode_evaluates_the_toy_formula() {
    // z = k y + u + offset + sum(mask w v): computed here from the values set.
    let subject = subject();
    let mut session = Session::in_state(&subject, State::EventMode).unwrap();
    let z = |s: &Session<'_>| s.get_float64(&[vr("z")]).unwrap()[0];
    assert_eq!(z(&session), 2.0 * 0.5);
    assert_eq!(session.set_float64(&[vr("u")], &[1.0]), Status::Ok);
    assert_eq!(z(&session), 2.0 * 0.5 + 1.0);
    assert_eq!(
        session.set_float64(&[vr("v"), vr("k")], &[2.0, 4.0, 8.0, 3.0]),
        Status::Ok
    );
    // mask = [true, true, false], w = [0.5, -0.25, 1]: 1 - 1 + 0.
    assert_eq!(z(&session), 3.0 * 0.5 + 1.0 + 0.0);
    assert_eq!(
        session.set_boolean_bytes(&[vr("mask")], &[1, 0, 1]),
        Status::Ok
    );
    assert_eq!(z(&session), 3.0 * 0.5 + 1.0 + 1.0 + 8.0);
    // In Initialization Mode, outputs come from the parameters.
    let mut init = Session::in_state(&subject, State::InitializationMode).unwrap();
    assert_eq!(init.set_float64(&[vr("y0")], &[-1.5]), Status::Ok);
    assert_eq!(init.get_float64(&[vr("y")]).unwrap(), [-1.5]);
    assert_eq!(init.get_boolean(&[vr("positive")]).unwrap(), [false]);
}

#[test]
fn exit_initialization_refusal_terminates_and_reset_brings_it_back() {
    let subject = subject();
    let mut session = Session::in_state(&subject, State::InitializationMode).unwrap();
    assert_eq!(session.set_float64(&[vr("y0")], &[20.0]), Status::Ok);
    assert_eq!(session.exit_initialization(), Status::Error);
    assert!(session.log.contains(&[
        "fmi3ExitInitializationMode",
        "y0 = 20",
        "y_max = 10",
        "Terminated"
    ]));
    assert_eq!(session.reported_state().unwrap(), State::TerminatedByError);
    // The parameter set is kept for reading; fmi3Reset starts again from the start values.
    assert_eq!(session.get_float64(&[vr("y0")]).unwrap(), [20.0]);
    assert_eq!(session.reset(), Status::Ok);
    session.drive_to(State::StepMode).unwrap();
    assert_eq!(session.get_float64(&[vr("y")]).unwrap(), [0.5]);
}

#[test]
fn failing_outputs_terminate_keeping_the_last_good_values() {
    let subject = subject();
    // In Event Mode, at a Get.
    let mut session = Session::in_state(&subject, State::EventMode).unwrap();
    let good = session.get_float64(&[vr("y"), vr("z")]).unwrap();
    assert_eq!(session.set_int64(&[vr("fault")], &[3]), Status::Ok);
    assert_eq!(session.get_float64(&[vr("z")]), Err(Status::Error));
    // The model's message arrives whole, its '#' doubled on the wire.
    assert!(session
        .log
        .contains(&["fmi3GetFloat64", "100% (fault = 3) #3#", "Terminated"]));
    assert!(session
        .log
        .entries()
        .iter()
        .any(|e| e.raw.contains("100% (fault = 3) ##3##")));
    assert_eq!(session.reported_state().unwrap(), State::TerminatedByError);
    assert_eq!(session.get_float64(&[vr("y"), vr("z")]).unwrap(), good);
    // In Step Mode, at the step (the outputs are brought up to date first).
    let mut stepping = Session::in_state(&subject, State::StepMode).unwrap();
    stepping.run(2, 0).unwrap();
    assert_eq!(stepping.set_int64(&[vr("fault")], &[3]), Status::Ok);
    let t = stepping.time;
    let result = stepping.do_step(t, 0.01);
    assert_eq!(result.status, Status::Error);
    assert_eq!(result.last_successful_time, t);
    assert!(stepping
        .log
        .contains(&["fmi3DoStep", "before the step failed", "fault = 3"]));
    // Reading a parameter never computes outputs.
    let mut fresh = Session::in_state(&subject, State::EventMode).unwrap();
    assert_eq!(fresh.set_int64(&[vr("fault")], &[3]), Status::Ok);
    assert_eq!(fresh.get_float64(&[vr("a")]).unwrap(), [1.0]);
    assert_eq!(fresh.reported_state().unwrap(), State::EventMode);
}

#[test]
fn a_failed_step_leaves_the_instance_as_it_was() {
    let subject = subject();
    let mut session = Session::in_state(&subject, State::StepMode).unwrap();
    session.run(5, 0).unwrap();
    let before = session.snapshot().unwrap();
    assert_eq!(session.set_int64(&[vr("fault")], &[1]), Status::Ok);
    let t = session.time;
    let result = session.do_step(t, 0.01);
    assert_eq!(result.status, Status::Error);
    assert_eq!(result.last_successful_time.to_bits(), t.to_bits());
    assert!(!result.event_handling_needed && !result.terminate_simulation && !result.early_return);
    assert!(session
        .log
        .contains(&["fmi3DoStep", "100% of its steps", "Terminated"]));
    // Everything but the fault parameter just set is as before the step.
    let mut now = session.snapshot().unwrap();
    let fault = subject
        .variables
        .iter()
        .filter(|v| v.base == model_description::BaseType::Real)
        .map(|v| v.elements())
        .sum::<usize>()
        + 1
        + subject
            .variables
            .iter()
            .filter(|v| v.base == model_description::BaseType::Integer)
            .position(|v| v.name == "fault")
            .unwrap();
    assert_eq!(now[fault], 1);
    now[fault] = 0;
    assert_eq!(now, before);
}

#[test]
fn panics_everywhere_are_fatal_and_contained() {
    let subject = subject();
    // In update_outputs, at a Get in Event Mode.
    let mut session = Session::in_state(&subject, State::EventMode).unwrap();
    assert_eq!(session.set_int64(&[vr("fault")], &[4]), Status::Ok);
    assert_eq!(session.get_float64(&[vr("y")]), Err(Status::Fatal));
    assert!(session
        .log
        .contains(&["fmi3GetFloat64", "panic", "update_outputs"]));
    assert_eq!(session.reported_state().unwrap(), State::Fatal);
    session.free();
    // In exit_initialization.
    let mut session = Session::in_state(&subject, State::InitializationMode).unwrap();
    assert_eq!(session.set_int64(&[vr("fault")], &[5]), Status::Ok);
    assert_eq!(session.exit_initialization(), Status::Fatal);
    assert!(session
        .log
        .contains(&["fmi3ExitInitializationMode", "panic"]));
    let mut state = std::ptr::null_mut();
    assert_eq!(session.get_fmu_state(&mut state), Status::Error);
    assert!(session
        .log
        .contains(&["fmi3GetFMUState: illegal call in state Fatal"]));
    // In do_step.
    let mut session = Session::in_state(&subject, State::StepMode).unwrap();
    assert_eq!(session.set_int64(&[vr("fault")], &[2]), Status::Ok);
    assert_eq!(session.step(), Status::Fatal);
    assert!(session.log.contains(&[
        "fmi3DoStep",
        "panic",
        "toy panic in do_step",
        "(at ",
        "toy/mod.rs:"
    ]));
    session.free();
    // The process and other instances live on.
    let mut other = Session::in_state(&subject, State::StepMode).unwrap();
    other.run(3, 0).unwrap();
}

#[test]
fn booleans_from_c_are_bytes_of_0_or_1() {
    let subject = subject();
    let mut session = Session::in_state(&subject, State::InitializationMode).unwrap();
    let restore = session.take_fmu_state().unwrap();
    assert_eq!(
        session.set_boolean_bytes(&[vr("use_input")], &[0]),
        Status::Ok
    );
    assert_eq!(session.get_boolean(&[vr("use_input")]).unwrap(), [false]);
    assert_eq!(
        session.set_boolean_bytes(&[vr("mask"), vr("use_input")], &[0, 1, 0, 1]),
        Status::Ok
    );
    assert_eq!(
        session.get_boolean(&[vr("mask"), vr("use_input")]).unwrap(),
        [false, true, false, true]
    );
    for bad in [2u8, 255] {
        assert_eq!(
            session.set_boolean_bytes(&[vr("mask")], &[1, bad, 0]),
            Status::Error
        );
        assert!(session
            .log
            .contains(&["mask[2]", &format!("= {bad}"), "true (1) or false (0)"]));
        // Nothing of the refused call was applied.
        assert_eq!(
            session.get_boolean(&[vr("mask")]).unwrap(),
            [false, true, false]
        );
        assert_eq!(session.set_fmu_state(restore), Status::Ok);
        assert_eq!(
            session.set_boolean_bytes(&[vr("mask"), vr("use_input")], &[0, 1, 0, 1]),
            Status::Ok
        );
    }
}

#[test]
fn messages_name_the_element_and_the_rule() {
    let subject = subject();
    let mut session = Session::in_state(&subject, State::InitializationMode).unwrap();
    let restore = session.take_fmu_state().unwrap();
    let refused = |s: &mut Session<'_>, status: Status, line: &str| {
        assert_eq!(status, Status::Error, "{line}");
        assert!(s.log.contains(&[line]), "{line}; log:\n{}", s.log.dump());
        assert_eq!(s.set_fmu_state(restore), Status::Ok);
        s.log.clear();
    };
    let got = session.set_int64(&[vr("substeps")], &[0]);
    refused(
        &mut session,
        got,
        "fmi3SetInt64: substeps = 0 refused: must be in 1..=100",
    );
    let got = session.set_float64(&[999], &[1.0]);
    refused(
        &mut session,
        got,
        "fmi3SetFloat64: value reference 999 is not a variable of toy3",
    );
    let got = session.set_float64(&[vr("a")], &[-2.0]);
    refused(
        &mut session,
        got,
        "fmi3SetFloat64: a = -2 refused: must be > 0",
    );
    let got = session.set_float64(&[vr("w")], &[0.0, 0.0, -1.0]);
    refused(
        &mut session,
        got,
        "fmi3SetFloat64: w[3] = -1 refused: must be >= 0",
    );
    let got = session.set_float64(&[vr("w")], &[11.0, 0.0, 0.0]);
    refused(
        &mut session,
        got,
        "w[1] = 11 refused: must be in [-10.0, 10.0]",
    );
    let got = session.set_float64(&[vr("offset")], &[5.0]);
    refused(
        &mut session,
        got,
        "offset = 5 refused: abs(offset) must be < 5",
    );
    let got = session.set_float64(&[vr("v")], &[1.0, 2.0]);
    refused(
        &mut session,
        got,
        "fmi3SetFloat64: nValues = 2, but the 1 value references name 3 values",
    );
    let got = session.set_int64(&[vr("u")], &[1]);
    refused(
        &mut session,
        got,
        "value reference 8 is not an Int64 variable of toy3 (u is a Float64)",
    );
    let mut stepping = Session::in_state(&subject, State::StepMode).unwrap();
    assert_eq!(stepping.set_float64(&[vr("a")], &[2.0]), Status::Error);
    assert!(stepping
        .log
        .contains(&["a is a fixed parameter", "StepMode"]));
    let mut stepping = Session::in_state(&subject, State::StepMode).unwrap();
    assert_eq!(stepping.set_float64(&[vr("z")], &[2.0]), Status::Error);
    assert!(stepping.log.contains(&["z is an output"]));
}

#[test]
fn fmu_state_blob_is_json_behind_the_header() {
    let subject = subject();
    let mut session = Session::in_state(&subject, State::StepMode).unwrap();
    session.run(2, 0).unwrap();
    let state = session.take_fmu_state().unwrap();
    let blob = session.serialize(state).unwrap();
    let parts = fmu_runtime::fmu_state::parse(&blob).unwrap();
    assert_eq!(parts.standard, fmu_runtime::fmu_state::FMI3);
    assert_eq!(parts.version, fmu_runtime::fmu_state::FORMAT_VERSION);
    assert_eq!(parts.identity, subject.token.as_bytes());
    let payload: serde_json::Value = serde_json::from_slice(parts.payload).unwrap();
    assert_eq!(payload["state"], "StepMode");
    assert_eq!(payload["time"], 0.02);
    assert_eq!(payload["model"]["steps"], 2);
    // A payload with a valid frame but a value that breaks a rule is refused.
    let mut tampered = payload.clone();
    tampered["model"]["w"][2] = serde_json::json!(-1.0);
    let text = serde_json::to_vec(&tampered).unwrap();
    let bad = fmu_runtime::fmu_state::encode(
        fmu_runtime::fmu_state::FMI3,
        fmu_runtime::fmu_state::FORMAT_VERSION,
        &subject.token,
        &text,
    );
    let mut slot = std::ptr::null_mut();
    assert_eq!(session.deserialize(&bad, &mut slot), Status::Error);
    assert!(session
        .log
        .contains(&["fmi3DeserializeFMUState", "w[3] = -1", "must be >= 0"]));
    assert!(slot.is_null());
    // A state in a state where none is taken (Fatal) is refused.
    let mut fatal = payload.clone();
    fatal["state"] = serde_json::json!("Fatal");
    let bad = fmu_runtime::fmu_state::encode(
        fmu_runtime::fmu_state::FMI3,
        fmu_runtime::fmu_state::FORMAT_VERSION,
        &subject.token,
        &serde_json::to_vec(&fatal).unwrap(),
    );
    assert_eq!(session.deserialize(&bad, &mut slot), Status::Error);
    assert!(session
        .log
        .contains(&["in state Fatal, where none is taken"]));
}

/// Another model type: its functions must refuse a handle of the toy (each model's handles
/// carry the identity of its table).
#[derive(Clone, Default, serde::Serialize, serde::Deserialize)]
struct Other;

static OTHER_TABLE: model_description::VariableTable<Other> = model_description::VariableTable::new(
    model_description::ModelInfo {
        model_identifier: "other",
        model_name: "other",
        description: "a model without variables",
        author: "fmi3 tests",
        version: "0.1.0",
        reference: "",
        default_experiment: model_description::DefaultExperiment {
            start_time: 0.0,
            stop_time: 10.0,
            step_size: 0.01,
        },
        event_mode: false,
        directional_derivatives: false,
        terminals: &[],
    },
    Other::default,
    &[],
);

impl fmi3::FmuModel for Other {
    fn table() -> &'static model_description::VariableTable<Self> {
        &OTHER_TABLE
    }
    fn exit_initialization(&mut self, _: f64) -> Result<(), fmi3::ModelError> {
        Ok(())
    }
    fn update_outputs(&mut self, _: f64, _: fmi3::Phase) -> Result<(), fmi3::ModelError> {
        Ok(())
    }
    fn do_step(&mut self, _: f64, _: f64) -> Result<(), fmi3::ModelError> {
        Ok(())
    }
}

#[test]
fn a_handle_of_another_model_is_refused() {
    let subject = subject();
    let mut session = Session::in_state(&subject, State::StepMode).unwrap();
    let (mut a, mut b, mut c, mut t) = (false, false, false, 0.0);
    // SAFETY: the handle is live; the point is that `Other`'s functions do not use it.
    unsafe {
        assert_eq!(
            fmi3::ffi::do_step::<Other>(
                session.c, 0.0, 0.01, false, &mut a, &mut b, &mut c, &mut t
            ),
            3
        );
        assert_eq!(
            fmi3::ffi::simple::<Other>(session.c, fmi3::Function::Reset),
            3
        );
        fmi3::ffi::free_instance::<Other>(session.c);
    }
    assert_eq!(session.step(), Status::Ok);
    assert_eq!(session.reported_state().unwrap(), State::StepMode);
}

#[test]
fn output_array_overlapping_the_vr_array_is_refused() {
    let subject = subject();
    let mut session = Session::in_state(&subject, State::StepMode).unwrap();
    let mut buffer = [vr("steps"), vr("steps"), 0, 0];
    // SAFETY: a live handle; the arrays overlap on purpose, which the FMU refuses before
    // making slices of them.
    let got = unsafe { fmi3GetInt64(session.c, buffer.as_ptr(), 2, buffer.as_mut_ptr().cast(), 2) };
    assert_eq!(got, 3);
    assert!(session.log.contains(&["fmi3GetInt64", "overlaps"]));
    assert_eq!(buffer, [vr("steps"), vr("steps"), 0, 0]);
    assert_eq!(session.reported_state().unwrap(), State::TerminatedByError);
}
