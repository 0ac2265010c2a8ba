//! The hot path allocates nothing, and fmi2FreeInstance frees every copy of the model (the toy;
//! the plant's and the controller's hot paths over case 1: `hot_path_plant.rs`,
//! `hot_path_controller.rs`).
//!
//! One `#[test]` in this binary: the live-model count is process-wide, so nothing else may run
//! alongside.
#![allow(clippy::unwrap_used, clippy::expect_used)]
// `export_fmu!` defines the toy's `unsafe extern "C"` functions here, and the test calls them.
#![allow(unsafe_code)]

mod toy;

use std::sync::atomic::Ordering;

use fmi2::{State, Status};
use fmi2_conformance::Session;
use test_support::{allocations_during, CountingAllocator};
use toy::vr;

fmi2::export_fmu!(toy::Toy);

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

fn no_allocation_in_set_get_step() {
    let subject = toy::subject(fmi2_conformance::linked_api!());
    let mut session = Session::in_state(&subject, State::StepComplete).unwrap();
    let c = session.c;
    let u = vr("u");
    let outputs = [vr("y"), vr("z")];
    let steps = [vr("steps")];
    let mut values = [0.0; 2];
    let mut count = [0];
    let mut t = 0.0;
    let h = 0.01;
    // SAFETY: a live handle and arrays of the lengths passed.
    let mut cycle = |k: usize| unsafe {
        let input = 0.1 * k as f64;
        assert_eq!(fmi2SetReal(c, &u, 1, &input), 0);
        assert_eq!(fmi2GetReal(c, outputs.as_ptr(), 2, values.as_mut_ptr()), 0);
        assert_eq!(fmi2GetInteger(c, steps.as_ptr(), 1, count.as_mut_ptr()), 0);
        assert_eq!(fmi2DoStep(c, t, h, 1), 0);
        t += h;
    };
    for k in 0..10 {
        cycle(k);
    }
    let ((), allocations) = allocations_during(|| {
        for k in 10..1010 {
            cycle(k);
        }
    });
    assert_eq!(allocations, 0, "allocations on the hot path");
    // With logAll on, the same calls do log (and may allocate): the counter saw the difference.
    assert_eq!(
        session.set_debug_logging(true, Some(&["logAll"])),
        Status::Ok
    );
    let ((), logged_allocations) = allocations_during(|| cycle(0));
    assert!(logged_allocations > 0);
    assert!(!session.log.entries().is_empty());
    assert_eq!(session.get_integers(&steps).unwrap(), [1011]);
}

fn free_instance_frees_every_copy() {
    let live = || toy::LIVE_TOYS.load(Ordering::SeqCst);
    let subject = toy::subject(fmi2_conformance::linked_api!());
    let baseline = live();
    {
        let mut session = Session::in_state(&subject, State::StepComplete).unwrap();
        session.run(3, 0).unwrap();
        let mut states = Vec::new();
        for _ in 0..4 {
            states.push(session.take_fmu_state().unwrap());
            session.run(1, 0).unwrap();
        }
        let blob = session.serialize(states[0]).unwrap();
        let mut restored = std::ptr::null_mut();
        assert_eq!(session.deserialize(&blob, &mut restored), Status::Ok);
        let mut freed = states.pop().unwrap();
        assert_eq!(session.free_fmu_state(&mut freed), Status::Ok);
        // The instance and 4 FMU states hold a model each.
        assert_eq!(live() - baseline, 5);
        assert_eq!(session.reset(), Status::Ok);
        assert_eq!(live() - baseline, 5, "fmi2Reset keeps the FMU states");
        session.free();
    }
    assert_eq!(live(), baseline, "fmi2FreeInstance left models alive");
}

#[test]
fn hot_path_and_ownership() {
    no_allocation_in_set_get_step();
    free_instance_frees_every_copy();
}
