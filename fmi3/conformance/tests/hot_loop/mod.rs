//! What the FMI 3.0 no-allocation tests of the plant and the controller share
//! (`hot_path_plant.rs`, `hot_path_controller.rs`): the calls of the hot loop, counted with
//! `test_support::CountingAllocator`, and the proof that the counter sees the FMU.
//!
//! Why in-process and not on the packaged `.so`: a cdylib has its own Rust global allocator
//! (System malloc), which a `#[global_allocator]` of the loading test binary never sees. So each
//! test binary exports one real model with the runtime's own `fmi3::export_fmu!` (exactly the
//! expansion the cdylibs `fmu_plant_fmi3` / `fmu_controller_fmi3` have) and calls those exported
//! C functions: the same code as the shipped FMU, with every allocation counted. The calls go
//! through the suite's [`Session`], whose Set, DoStep and mode calls allocate nothing; its Get
//! returns a new `Vec`, so the loop reads into buffers of its own ([`get_float64`]).
#![allow(dead_code, clippy::expect_used)]

use fmi3::Status;
use fmi3_conformance::{Session, Subject};
use test_support::{allocations_during, allocations_on_this_thread};

/// Steps run before counting: anything made once per instance (lazily, on a first call) is not
/// the hot path.
pub const WARMUP: usize = 10;

/// The value reference of the variable `name` (FMI 3.0: an array is one value reference).
pub fn vr(subject: &Subject, name: &str) -> u32 {
    subject
        .named(name)
        .unwrap_or_else(|| panic!("{} has no variable {name}", subject.model_identifier))
        .vr
}

/// Panics unless `got` is fmi3OK (the message is made only then: nothing allocates otherwise).
pub fn ok(got: Status, call: &str, k: usize) {
    assert_eq!(got, Status::Ok, "{call} at step {k}");
}

/// fmi3GetFloat64 of `vrs` into `values` (nValues = `values.len()`).
#[allow(unsafe_code)]
pub fn get_float64(session: &Session, vrs: &[u32], values: &mut [f64]) -> Status {
    // SAFETY: a live instance of the linked FMU, and arrays of the lengths passed.
    fmi3_conformance::status(unsafe {
        (session.subject.api.get_float64)(
            session.c,
            vrs.as_ptr(),
            vrs.len(),
            values.as_mut_ptr(),
            values.len(),
        )
    })
}

/// fmi3DoStep(t_k = k h, h), which must neither return early nor ask for termination.
pub fn do_step(session: &mut Session, k: usize, h: f64) {
    let result = session.do_step(k as f64 * h, h);
    ok(result.status, "fmi3DoStep", k);
    assert!(
        !result.early_return && !result.terminate_simulation,
        "fmi3DoStep at step {k}: {result:?}"
    );
}

/// Runs `step(k)` for k = 0..`steps` and returns how many allocations this thread (on which the
/// linked FMU runs) made from step [`WARMUP`] on.
pub fn count_steps(steps: usize, mut step: impl FnMut(usize)) -> usize {
    assert!(steps > WARMUP, "{steps} steps leave none to count");
    for k in 0..WARMUP {
        step(k);
    }
    let before = allocations_on_this_thread();
    for k in WARMUP..steps {
        step(k);
    }
    allocations_on_this_thread() - before
}

/// The counter sees the FMU's own allocations: fmi3GetFMUState copies the instance onto the
/// heap, inside the FMU (the suite's call allocates nothing when it succeeds). Without this, a
/// count of 0 could come from a counter that is not installed or counts another thread.
pub fn assert_the_counter_sees_the_fmu(session: &mut Session) {
    let (state, allocations) = allocations_during(|| session.take_fmu_state());
    let mut state = state.expect("fmi3GetFMUState");
    assert!(
        allocations > 0,
        "the counting allocator saw no allocation of fmi3GetFMUState: it is not counting the FMU"
    );
    ok(session.free_fmu_state(&mut state), "fmi3FreeFMUState", 0);
}

/// The first step at which `read` and `expected` differ by more than `tolerance` in some element
/// (`tolerance` 0: in some bit), with both rows, or `None`.
pub fn first_difference<const N: usize>(
    read: &[[f64; N]],
    expected: &[[f64; N]],
    tolerance: f64,
) -> Option<(usize, [f64; N], [f64; N])> {
    assert_eq!(read.len(), expected.len(), "rows read and expected");
    read.iter()
        .zip(expected)
        .position(|(r, e)| {
            r.iter().zip(e).any(|(r, e)| {
                if tolerance == 0.0 {
                    r.to_bits() != e.to_bits()
                } else {
                    let difference = (r - e).abs();
                    difference.is_nan() || difference > tolerance
                }
            })
        })
        .map(|k| (k, read[k], expected[k]))
}

/// The largest difference of any element of `read` from `expected`.
pub fn largest_difference<const N: usize>(read: &[[f64; N]], expected: &[[f64; N]]) -> f64 {
    read.iter()
        .flatten()
        .zip(expected.iter().flatten())
        .map(|(r, e)| (r - e).abs())
        .fold(0.0, f64::max)
}
