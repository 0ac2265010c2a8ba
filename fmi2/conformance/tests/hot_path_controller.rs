//! No heap allocation in the controller FMU's fmi2SetReal, fmi2GetReal (output evaluation) and
//! fmi2DoStep after initialization, over the whole of case 1 (100 000 steps; the measurements
//! replayed from the monolithic loop, so the controller computes exactly the closed loop's U).
//! Why this is the shipped code: `hot_loop/mod.rs`.
// `export_fmu!` defines the FMU's `unsafe extern "C"` functions in this binary.
#![allow(unsafe_code)]

mod hot_loop;

use controller_fmu::ControllerFmu;
use hot_loop::{measured, per_joint};

fmi2::export_fmu!(controller_fmu::ControllerFmu);

#[global_allocator]
static ALLOCATOR: test_support::CountingAllocator = test_support::CountingAllocator;

#[test]
fn controller_hot_path_allocates_nothing() {
    let replay = case1_replay::replay().expect("case 1 replayed");
    let subject = fmi2_conformance::Subject::from_table(
        fmi2_conformance::linked_api!(),
        fmi2::guid::<ControllerFmu>(),
        <ControllerFmu as fmi2::FmuModel>::table(),
    );
    let inputs = hot_loop::vrs(&subject, &measured());
    let outputs = hot_loop::vrs(&subject, &per_joint("U"));
    let (allocations, last) = hot_loop::count_hot_loop::<ControllerFmu>(
        fmi2_conformance::linked_api!(),
        &inputs,
        &|k| replay.x[k].to_vec(),
        &outputs,
        replay.steps(),
        10,
        replay.h,
    );
    let steps = replay.steps();
    // Not bit-equal: the runtime evaluates the outputs at its own time, t_(k-1) + h, where the
    // monolithic loop uses k h (an ulp apart): ~1e-13 V after 100 000 steps.
    for (fmu, monolithic) in last.iter().zip(&replay.u[steps - 1]) {
        assert!(
            (fmu - monolithic).abs() <= 1e-9,
            "U(t_N-1) = {last:?}, monolithic {:?}",
            replay.u[steps - 1]
        );
    }
    assert_eq!(
        allocations, 0,
        "heap allocations in the controller's Set/Get/DoStep"
    );
}
