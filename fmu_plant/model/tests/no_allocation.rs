//! `step` allocates nothing (fmi2DoStep must not allocate): counted on this thread by the
//! workspace's counting allocator around a run of steps, at the default and at a long
//! communication step (many sub-steps, rejections) and on the failure paths.

use plant_model::{step, PlantInputs, PlantParams, PlantState, Vec3};
use test_support::{allocations_on_this_thread, CountingAllocator};

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

#[test]
fn step_does_not_allocate() {
    let p = PlantParams::default();
    let inputs = PlantInputs {
        u: Vec3::new(3.0, -2.0, 4.0),
        f_ext: Vec3::new(0.1, 0.0, -0.2),
    };
    let start = PlantState {
        q: Vec3::new(-1.8, 0.8, -0.6),
        qd: Vec3::zeros(),
        i: Vec3::repeat(0.1),
    };
    let mut singular = start;
    singular.q[1] = 2.0;
    let mut non_finite = start;
    non_finite.i[0] = f64::NAN;

    let before = allocations_on_this_thread();
    let mut results_ok = 0;
    for h in [1e-4, 1e-3, 1e-2] {
        let mut x = start;
        for k in 0..20 {
            if let Ok(next) = step(&p, k as f64 * h, h, &x, &inputs) {
                x = next;
                results_ok += 1;
            }
        }
    }
    let refused = [
        step(&p, 0.0, 1e-4, &singular, &inputs).is_err(),
        step(&p, 0.0, 1e-4, &non_finite, &inputs).is_err(),
        step(&p, 0.0, f64::NAN, &start, &inputs).is_err(),
    ];
    let after = allocations_on_this_thread();
    assert_eq!(after - before, 0, "step allocated {} times", after - before);
    assert_eq!(results_ok, 60);
    assert_eq!(refused, [true; 3]);
}

/// The counter works: a Vec on the counted thread is seen.
#[test]
fn counter_sees_an_allocation() {
    let before = allocations_on_this_thread();
    let v = std::hint::black_box(vec![1.0_f64; 16]);
    let after = allocations_on_this_thread();
    drop(v);
    assert!(after > before);
}
