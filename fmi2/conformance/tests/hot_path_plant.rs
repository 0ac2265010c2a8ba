//! No heap allocation in the plant FMU's fmi2SetReal, fmi2GetReal and fmi2DoStep after
//! initialization, over the whole of case 1 (100 000 steps; U replayed from the monolithic
//! loop, so the plant goes through exactly the states of the closed loop). Why this is the
//! shipped code: `hot_loop/mod.rs`.
// `export_fmu!` defines the FMU's `unsafe extern "C"` functions in this binary.
#![allow(unsafe_code)]

mod hot_loop;

use hot_loop::{measured, per_joint};
use plant_fmu::PlantFmu;

fmi2::export_fmu!(plant_fmu::PlantFmu);

#[global_allocator]
static ALLOCATOR: test_support::CountingAllocator = test_support::CountingAllocator;

#[test]
fn plant_hot_path_allocates_nothing() {
    let replay = case1_replay::replay().expect("case 1 replayed");
    let subject = fmi2_conformance::Subject::from_table(
        fmi2_conformance::linked_api!(),
        fmi2::guid::<PlantFmu>(),
        <PlantFmu as fmi2::FmuModel>::table(),
    );
    let inputs = hot_loop::vrs(&subject, &per_joint("U"));
    let outputs = hot_loop::vrs(&subject, &measured());
    let (allocations, last) = hot_loop::count_hot_loop::<PlantFmu>(
        fmi2_conformance::linked_api!(),
        &inputs,
        &|k| replay.u[k].to_vec(),
        &outputs,
        replay.steps(),
        10,
        replay.h,
    );
    // The replay reproduced the closed loop (the FMU computed what the monolithic loop did).
    let steps = replay.steps();
    assert_eq!(
        last.as_slice(),
        &replay.x[steps - 1][..],
        "x(t_N-1) read before the last step"
    );
    assert_eq!(
        allocations, 0,
        "heap allocations in the plant's Set/Get/DoStep"
    );
}
