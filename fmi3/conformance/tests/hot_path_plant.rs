//! No heap allocation in the plant FMU's fmi3SetFloat64, fmi3DoStep and fmi3GetFloat64 after
//! initialization, over the whole of case 1 (100 000 steps; U replayed from the monolithic loop
//! of `case1_replay`, so the plant goes through exactly the states of the closed loop), and
//! every value read is the loop's own, bit for bit. Why this is the shipped code:
//! `hot_loop/mod.rs`.
// `export_fmu!` defines the FMU's `unsafe extern "C"` functions in this binary.
#![allow(unsafe_code)]

mod hot_loop;

use fmi3::State;
use fmi3_conformance::{Session, Subject};
use hot_loop::{do_step, get_float64, ok, vr};
use plant_fmu::PlantFmu;

fmi3::export_fmu!(plant_fmu::PlantFmu);

#[global_allocator]
static ALLOCATOR: test_support::CountingAllocator = test_support::CountingAllocator;

#[test]
fn plant_hot_path_allocates_nothing() {
    let replay = case1_replay::replay().expect("case 1 replayed");
    let subject = Subject::from_table(
        fmi3_conformance::linked_api!(),
        fmi3::instantiation_token::<PlantFmu>(),
        <PlantFmu as fmi3::FmuModel>::table(),
    );
    let input = [vr(&subject, "U")];
    let outputs = [vr(&subject, "q"), vr(&subject, "qd"), vr(&subject, "I")];
    let mut session = Session::in_state(&subject, State::StepMode).expect("in Step Mode");
    let steps = replay.steps();
    // Filled in place while counting (no push, no allocation).
    let mut read = vec![[f64::NAN; 9]; steps];
    let allocations = hot_loop::count_steps(steps, |k| {
        ok(
            session.set_float64(&input, &replay.u[k]),
            "fmi3SetFloat64 U",
            k,
        );
        do_step(&mut session, k, replay.h);
        ok(
            get_float64(&session, &outputs, &mut read[k]),
            "fmi3GetFloat64 q, qd, I",
            k,
        );
    });
    hot_loop::assert_the_counter_sees_the_fmu(&mut session);
    session.free();
    // The plant integrated what the monolithic loop did, with the same U and t_k = k h: the
    // same operations in the same order, so the same bits.
    if let Some((k, fmu, monolithic)) = hot_loop::first_difference(&read, &replay.x[1..], 0.0) {
        panic!(
            "q, qd, I after the step from t_{k}: the FMU read {fmu:?}, the monolithic loop \
             has {monolithic:?}"
        );
    }
    assert_eq!(
        allocations, 0,
        "heap allocations in the plant's fmi3SetFloat64 / fmi3DoStep / fmi3GetFloat64"
    );
}
