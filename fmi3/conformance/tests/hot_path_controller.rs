//! No heap allocation in the controller FMU's hot path after initialization, over the whole of
//! case 1 (100 000 steps; the measurements replayed from the monolithic loop of `case1_replay`,
//! so the controller computes exactly the closed loop's U), in both ways an FMI 3.0 master runs
//! it (docs/fmi3.md): through Event Mode at every communication point (the direct feedthrough of
//! q, qd, I to U), and in Step Mode only (U read after the step). Every U read is compared with
//! the loop's. Why this is the shipped code: `hot_loop/mod.rs`.
// `export_fmu!` defines the FMU's `unsafe extern "C"` functions in this binary.
#![allow(unsafe_code)]
#![allow(clippy::expect_used)]

mod hot_loop;

use case1_replay::Replay;
use controller_fmu::ControllerFmu;
use fmi3::State;
use fmi3_conformance::{Session, Subject};
use hot_loop::{do_step, get_float64, ok, vr};

fmi3::export_fmu!(controller_fmu::ControllerFmu);

#[global_allocator]
static ALLOCATOR: test_support::CountingAllocator = test_support::CountingAllocator;

/// Not bit-equal: the runtime evaluates U at its own time, t_(k-1) + h, where the monolithic
/// loop uses k h (an ulp apart); through the reference and the adaptive states that moves U by
/// far less than this over 100 000 steps (the assertion prints the largest difference).
const U_TOLERANCE: f64 = 1e-11;

fn subject() -> Subject {
    Subject::from_table(
        fmi3_conformance::linked_api!(),
        fmi3::instantiation_token::<ControllerFmu>(),
        <ControllerFmu as fmi3::FmuModel>::table(),
    )
}

/// The measurement inputs q, qd, I and the output U.
fn references(subject: &Subject) -> ([u32; 3], [u32; 1]) {
    (
        [vr(subject, "q"), vr(subject, "qd"), vr(subject, "I")],
        [vr(subject, "U")],
    )
}

/// Panics unless every U read is within [`U_TOLERANCE`] of `expected`.
fn assert_close(read: &[[f64; 3]], expected: &[[f64; 3]], what: &str) {
    if let Some((k, fmu, monolithic)) = hot_loop::first_difference(read, expected, U_TOLERANCE) {
        panic!(
            "{what} at step {k}: the FMU read {fmu:?}, the monolithic loop has {monolithic:?} \
             (largest difference over the run: {:e})",
            hot_loop::largest_difference(read, expected)
        );
    }
}

fn replay() -> Replay {
    case1_replay::replay().expect("case 1 replayed")
}

#[test]
fn controller_hot_path_in_event_mode_allocates_nothing() {
    let replay = replay();
    let subject = subject();
    let (inputs, output) = references(&subject);
    // eventModeUsed, and in Step Mode: every communication point then starts the same way.
    let mut session =
        Session::in_state_with(&subject, State::StepMode, true).expect("in Step Mode");
    let steps = replay.steps();
    let mut read = vec![[f64::NAN; 3]; steps];
    let allocations = hot_loop::count_steps(steps, |k| {
        ok(session.enter_event_mode(), "fmi3EnterEventMode", k);
        ok(
            session.set_float64(&inputs, &replay.x[k]),
            "fmi3SetFloat64 q, qd, I",
            k,
        );
        ok(
            get_float64(&session, &output, &mut read[k]),
            "fmi3GetFloat64 U",
            k,
        );
        let (status, flags, _) = session.update_discrete_states();
        ok(status, "fmi3UpdateDiscreteStates", k);
        // discreteStatesNeedUpdate, terminateSimulation: this controller has no discrete states.
        assert!(
            !flags[0] && !flags[1],
            "fmi3UpdateDiscreteStates at step {k}: {flags:?}"
        );
        ok(session.enter_step_mode(), "fmi3EnterStepMode", k);
        do_step(&mut session, k, replay.h);
    });
    hot_loop::assert_the_counter_sees_the_fmu(&mut session);
    session.free();
    assert_close(&read, &replay.u, "U in Event Mode at t_k");
    assert_eq!(
        allocations, 0,
        "heap allocations in the controller's fmi3EnterEventMode / fmi3SetFloat64 / \
         fmi3GetFloat64 / fmi3UpdateDiscreteStates / fmi3EnterStepMode / fmi3DoStep"
    );
}

#[test]
fn controller_hot_path_in_step_mode_only_allocates_nothing() {
    let replay = replay();
    let subject = subject();
    let (inputs, output) = references(&subject);
    let mut session = Session::in_state(&subject, State::StepMode).expect("in Step Mode");
    let steps = replay.steps();
    let mut read = vec![[f64::NAN; 3]; steps];
    let allocations = hot_loop::count_steps(steps, |k| {
        ok(
            session.set_float64(&inputs, &replay.x[k]),
            "fmi3SetFloat64 q, qd, I",
            k,
        );
        do_step(&mut session, k, replay.h);
        ok(
            get_float64(&session, &output, &mut read[k]),
            "fmi3GetFloat64 U",
            k,
        );
    });
    hot_loop::assert_the_counter_sees_the_fmu(&mut session);
    session.free();
    assert_close(
        &read,
        &replay.u_after_step,
        "U after the step from t_k (the measurement of t_k still set)",
    );
    assert_eq!(
        allocations, 0,
        "heap allocations in the controller's fmi3SetFloat64 / fmi3DoStep / fmi3GetFloat64"
    );
}
