//! The conformance suite on the toy FMU, whose 34 FMI symbols `export_fmu!` defines in this
//! test binary; plus the toy-specific cases (failures and panics at each place, exit
//! refusal, Boolean conventions).
#![allow(clippy::unwrap_used, clippy::expect_used)]
// The tests call the exported C functions directly.
#![allow(unsafe_code)]

mod toy;

use fmi2::{State, Status};
use fmi2_conformance::{self as conformance, Session, Subject};
use toy::vr;

fmi2::export_fmu!(toy::Toy);

fn subject() -> Subject {
    toy::subject(fmi2_conformance::linked_api!())
}

macro_rules! conformance_tests {
    ($($name:ident),* $(,)?) => {
        $(
            #[test]
            fn $name() {
                let subject = subject();
                let check = conformance::CHECKS
                    .iter()
                    .find(|(name, _)| *name == stringify!($name))
                    .map(|(_, check)| *check)
                    .expect("a check of that name");
                if let Err(failure) = check(&subject) {
                    panic!("{}: {failure}", stringify!($name));
                }
            }
        )*
    };
}

conformance_tests!(
    version_and_platform,
    instantiate_refusals,
    illegal_calls_from_the_table,
    allowed_calls_from_the_table,
    null_arguments,
    empty_arrays_with_null_pointers,
    unknown_value_references,
    non_finite_values_refused,
    value_rules,
    set_rules_by_causality_and_variability,
    reset_restores_a_fresh_instance,
    fmu_state_round_trip,
    fmu_state_overwrite_and_free,
    serialized_state_round_trip,
    bad_serialized_states_refused,
    foreign_fmu_state_pointers_refused,
    outputs_are_up_to_date,
    two_instances_interleaved,
    instances_in_threads,
    do_step_time_rule,
    setup_experiment_rule,
    debug_logging,
    percent_escaping_and_callback_arguments,
    status_functions,
    unsupported_functions_name_their_flag,
    failed_computation_enters_error_state,
    panic_is_fatal_and_contained,
);

#[test]
fn every_check_of_the_suite_is_a_test_here() {
    assert_eq!(conformance::CHECKS.len(), 27);
    assert!(conformance::skipped(&subject()).is_empty());
}

#[test]
fn run_all_passes() {
    conformance::run_all(&subject()).unwrap();
}

#[test]
fn toy_solves_its_equation() {
    // y' = -a y with y(0) = y0: y(t) = y0 e^{-a t}; RK4 with 4 substeps of 2.5e-3 over 100
    // steps is accurate to ~1e-12 relative, far below the 1e-9 asked.
    let subject = subject();
    let mut session = Session::in_state(&subject, State::StepComplete).unwrap();
    for _ in 0..100 {
        assert_eq!(session.step(), Status::Ok);
    }
    let y = session.get_reals(&[vr("y")]).unwrap()[0];
    let exact = 0.5 * (-session.time).exp();
    assert!((y - exact).abs() <= 1e-9 * exact, "y = {y}, exact {exact}");
    assert_eq!(session.get_integers(&[vr("steps")]).unwrap(), [100]);
    assert_eq!(session.get_booleans(&[vr("positive")]).unwrap(), [1]);
}

#[test]
fn exit_initialization_refusal_keeps_initialization_mode() {
    let subject = subject();
    let mut session = Session::in_state(&subject, State::InitializationMode).unwrap();
    assert_eq!(session.set_reals(&[vr("y0")], &[20.0]), Status::Ok);
    assert_eq!(session.exit_initialization(), Status::Error);
    assert!(session
        .log
        .contains(&["fmi2ExitInitializationMode", "y0 = 20", "y_max = 10"]));
    assert_eq!(session.reported_state().unwrap(), "InitializationMode");
    // Corrected, it goes through.
    assert_eq!(session.set_reals(&[vr("y_max")], &[30.0]), Status::Ok);
    assert_eq!(session.exit_initialization(), Status::Ok);
    assert_eq!(session.get_reals(&[vr("y")]).unwrap(), [20.0]);
}

#[test]
fn outputs_are_lazy_and_follow_inputs_and_tunables() {
    let subject = subject();
    let mut session = Session::in_state(&subject, State::StepComplete).unwrap();
    let z = |s: &Session<'_>| s.get_reals(&[vr("z")]).unwrap()[0];
    assert_eq!(z(&session), 2.0 * 0.5);
    assert_eq!(session.set_reals(&[vr("u")], &[1.0]), Status::Ok);
    assert_eq!(z(&session), 2.0 * 0.5 + 1.0);
    assert_eq!(
        session.set_reals(&[vr("k"), vr("offset")], &[3.0, -0.25]),
        Status::Ok
    );
    assert_eq!(z(&session), 3.0 * 0.5 + 1.0 - 0.25);
    // In initialization mode, outputs come from the parameters.
    let mut init = Session::in_state(&subject, State::InitializationMode).unwrap();
    assert_eq!(init.set_reals(&[vr("y0")], &[-1.5]), Status::Ok);
    assert_eq!(init.get_reals(&[vr("y")]).unwrap(), [-1.5]);
    assert_eq!(init.get_booleans(&[vr("positive")]).unwrap(), [0]);
}

#[test]
fn failing_outputs_at_get_enter_error_keeping_last_good_values() {
    let subject = subject();
    let mut session = Session::in_state(&subject, State::StepComplete).unwrap();
    session.run(3, 0).unwrap();
    let good = session.get_reals(&[vr("y"), vr("z")]).unwrap();
    assert_eq!(session.set_integers(&[vr("fault")], &[3]), Status::Ok);
    // The set made the outputs dirty; computing them fails.
    assert_eq!(session.get_reals(&[vr("z")]), Err(Status::Error));
    assert!(session
        .log
        .contains(&["fmi2GetReal", "100% (fault = 3)", "Error state"]));
    assert_eq!(session.reported_state().unwrap(), "Error");
    // In Error the last good outputs are returned, without computing again.
    assert_eq!(session.get_reals(&[vr("y"), vr("z")]).unwrap(), good);
    // Reading a parameter never computes outputs.
    let mut fresh = Session::in_state(&subject, State::StepComplete).unwrap();
    assert_eq!(fresh.set_integers(&[vr("fault")], &[3]), Status::Ok);
    assert_eq!(fresh.get_reals(&[vr("a")]).unwrap(), [1.0]);
    assert_eq!(fresh.reported_state().unwrap(), "StepComplete");
}

#[test]
fn a_failed_step_leaves_the_instance_as_it_was() {
    let subject = subject();
    let mut session = Session::in_state(&subject, State::StepComplete).unwrap();
    session.run(5, 0).unwrap();
    assert_eq!(session.set_integers(&[vr("fault")], &[1]), Status::Ok);
    let before = session.snapshot().unwrap();
    assert_eq!(session.step(), Status::Error);
    assert!(session
        .log
        .contains(&["fmi2DoStep", "100% of its steps", "Error state"]));
    assert_eq!(session.snapshot().unwrap(), before);
}

#[test]
fn panics_everywhere_are_fatal_and_contained() {
    let subject = subject();
    // In update_outputs, at a Get.
    let mut session = Session::in_state(&subject, State::StepComplete).unwrap();
    assert_eq!(session.set_integers(&[vr("fault")], &[4]), Status::Ok);
    assert_eq!(session.get_reals(&[vr("y")]), Err(Status::Fatal));
    assert!(session
        .log
        .contains(&["fmi2GetReal", "panic", "update_outputs"]));
    assert_eq!(session.reported_state().unwrap(), "Fatal");
    session.free();
    // In exit_initialization.
    let mut session = Session::in_state(&subject, State::InitializationMode).unwrap();
    assert_eq!(session.set_integers(&[vr("fault")], &[5]), Status::Ok);
    assert_eq!(session.exit_initialization(), Status::Fatal);
    assert!(session
        .log
        .contains(&["fmi2ExitInitializationMode", "panic"]));
    let mut state = std::ptr::null_mut();
    assert_eq!(session.get_fmu_state(&mut state), Status::Error);
    assert!(session
        .log
        .contains(&["fmi2GetFMUstate: illegal call in state Fatal"]));
    // In do_step.
    let mut session = Session::in_state(&subject, State::StepComplete).unwrap();
    assert_eq!(session.set_integers(&[vr("fault")], &[2]), Status::Ok);
    assert_eq!(session.step(), Status::Fatal);
    assert!(session.log.contains(&[
        "fmi2DoStep",
        "panic",
        "toy panic in do_step",
        "(at ",
        "toy/mod.rs:"
    ]));
    session.free();
    // The process and other instances live on.
    let mut other = Session::in_state(&subject, State::StepComplete).unwrap();
    other.run(3, 0).unwrap();
}

#[test]
fn booleans_from_c() {
    let subject = subject();
    let mut session = Session::in_state(&subject, State::InitializationMode).unwrap();
    assert_eq!(session.set_booleans(&[vr("use_input")], &[0]), Status::Ok);
    assert_eq!(session.get_booleans(&[vr("use_input")]).unwrap(), [0]);
    assert_eq!(session.set_booleans(&[vr("use_input")], &[1]), Status::Ok);
    assert_eq!(session.get_booleans(&[vr("use_input")]).unwrap(), [1]);
    for bad in [2, -1, 255] {
        assert_eq!(
            session.set_booleans(&[vr("use_input")], &[bad]),
            Status::Error
        );
        assert!(session.log.contains(&[
            "use_input",
            &format!("= {bad}"),
            "fmi2True (1) or fmi2False (0)"
        ]));
    }
    // Flags follow the C convention: loggingOn = 2 is on.
    let recorder = fmi2_conformance::LogRecorder::new();
    let guid = std::ffi::CString::new(subject.guid.as_str()).unwrap();
    // SAFETY: valid strings and callbacks.
    let c = unsafe {
        fmi2Instantiate(
            c"flags".as_ptr(),
            1,
            guid.as_ptr(),
            std::ptr::null(),
            recorder.callbacks(),
            5,
            2,
        )
    };
    assert!(!c.is_null());
    assert!(recorder.contains(&["fmi2Instantiate: instance \"flags\""]));
    // SAFETY: a live handle.
    unsafe { fmi2FreeInstance(c) };
}

#[test]
fn integer_range_and_messages_name_the_variable() {
    let subject = subject();
    let mut session = Session::in_state(&subject, State::InitializationMode).unwrap();
    assert_eq!(session.set_integers(&[vr("substeps")], &[0]), Status::Error);
    assert!(session
        .log
        .contains(&["fmi2SetInteger: substeps = 0 refused: must be in 1..=100"]));
    assert_eq!(session.set_integers(&[vr("substeps")], &[100]), Status::Ok);
    session.log.clear();
    assert_eq!(session.set_reals(&[999], &[1.0]), Status::Error);
    assert!(session
        .log
        .contains(&["fmi2SetReal: value reference 999 is not a Real variable of toy"]));
    assert_eq!(session.set_reals(&[vr("a")], &[-2.0]), Status::Error);
    assert!(session
        .log
        .contains(&["fmi2SetReal: a = -2 refused: must be > 0"]));
    assert_eq!(session.set_reals(&[vr("offset")], &[5.0]), Status::Error);
    assert!(session
        .log
        .contains(&["offset = 5 refused: abs(offset) must be < 5"]));
    let mut stepping = Session::in_state(&subject, State::StepComplete).unwrap();
    assert_eq!(stepping.set_reals(&[vr("a")], &[2.0]), Status::Error);
    assert!(stepping
        .log
        .contains(&["a is a fixed parameter", "StepComplete"]));
    assert_eq!(stepping.set_reals(&[vr("z")], &[2.0]), Status::Error);
    assert!(stepping.log.contains(&["z is an output"]));
}

#[test]
fn fmu_state_blob_is_json_behind_the_header() {
    let subject = subject();
    let mut session = Session::in_state(&subject, State::StepComplete).unwrap();
    session.run(2, 0).unwrap();
    let state = session.take_fmu_state().unwrap();
    let blob = session.serialize(state).unwrap();
    let parts = fmu_runtime::fmu_state::parse(&blob).unwrap();
    assert_eq!(parts.version, fmu_runtime::fmu_state::FORMAT_VERSION);
    assert_eq!(parts.identity, subject.guid.as_bytes());
    let payload: serde_json::Value = serde_json::from_slice(parts.payload).unwrap();
    assert_eq!(payload["state"], "StepComplete");
    assert_eq!(payload["time"], 0.02);
    assert_eq!(payload["model"]["steps"], 2);
    // A payload with a valid frame but a value that breaks a rule is refused.
    let mut tampered = payload.clone();
    tampered["model"]["a"] = serde_json::json!(-1.0);
    let text = serde_json::to_vec(&tampered).unwrap();
    let bad = fmu_runtime::fmu_state::encode(
        fmu_runtime::fmu_state::FMI2,
        fmu_runtime::fmu_state::FORMAT_VERSION,
        &subject.guid,
        &text,
    );
    let mut slot = std::ptr::null_mut();
    assert_eq!(session.deserialize(&bad, &mut slot), Status::Error);
    assert!(session
        .log
        .contains(&["fmi2DeSerializeFMUstate", "a = -1", "must be > 0"]));
    assert!(slot.is_null());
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
        author: "fmi2 tests",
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

impl fmi2::FmuModel for Other {
    fn table() -> &'static model_description::VariableTable<Self> {
        &OTHER_TABLE
    }
    fn exit_initialization(&mut self, _: f64) -> Result<(), fmi2::ModelError> {
        Ok(())
    }
    fn update_outputs(&mut self, _: f64, _: fmi2::Phase) -> Result<(), fmi2::ModelError> {
        Ok(())
    }
    fn do_step(&mut self, _: f64, _: f64) -> Result<(), fmi2::ModelError> {
        Ok(())
    }
}

#[test]
fn a_handle_of_another_model_is_refused() {
    let subject = subject();
    let mut session = Session::in_state(&subject, State::StepComplete).unwrap();
    // SAFETY: the handle is live; the point is that `Other`'s functions do not use it.
    unsafe {
        assert_eq!(fmi2::ffi::do_step::<Other>(session.c, 0.0, 0.01, 0), 3);
        assert_eq!(fmi2::ffi::reset::<Other>(session.c), 3);
        fmi2::ffi::free_instance::<Other>(session.c);
    }
    assert_eq!(session.step(), Status::Ok);
}

#[test]
fn output_array_overlapping_the_vr_array_is_refused() {
    let subject = subject();
    let session = Session::in_state(&subject, State::StepComplete).unwrap();
    let mut buffer = [vr("y"), vr("z"), 0, 0];
    // SAFETY: a live handle; the arrays overlap on purpose, which the FMU refuses before
    // making slices of them.
    let got = unsafe { fmi2GetInteger(session.c, buffer.as_ptr(), 2, buffer.as_mut_ptr().cast()) };
    assert_eq!(got, 3);
    assert!(session.log.contains(&["fmi2GetInteger", "overlaps"]));
    assert_eq!(buffer, [vr("y"), vr("z"), 0, 0]);
}
