//! `step` allocates nothing (issue 2: no allocation inside fmi2DoStep): counted with a global
//! allocator wrapper around a run of steps, at the default and at a long communication step
//! (many sub-steps, rejections) and on the failure paths.
//!
//! This file is the one place in the crate with `unsafe`: implementing `GlobalAlloc` requires it.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use plant_model::{step, PlantInputs, PlantParams, PlantState, Vec3};

struct CountingAllocator;

thread_local! {
    // Counted per thread: the harness's and the other tests' threads allocate when they like
    // (output capture, timers). A const-initialized Cell needs no allocation to access.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count_allocation() {
    // try_with: during thread teardown the slot may be gone; those allocations are not ours.
    let _ = ALLOCATIONS.try_with(|count| count.set(count.get() + 1));
}

fn allocations_on_this_thread() -> usize {
    ALLOCATIONS.with(Cell::get)
}

// SAFETY: every call is forwarded unchanged to the system allocator, which upholds the
// GlobalAlloc contract; the counter has no effect on the memory handed out.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count_allocation();
        // SAFETY: same layout contract as our caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: ptr came from System.alloc with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count_allocation();
        // SAFETY: forwarded with the caller's guarantees.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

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
