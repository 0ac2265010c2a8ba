//! The counting global allocator of the no-allocation tests, and the hot loop they count.
//!
//! Why in-process and not on the packaged `.so`: a cdylib has its own Rust global allocator
//! (System malloc), which a `#[global_allocator]` of the loading test binary never sees. So each
//! test binary exports one real model with the runtime's own `fmi2::export_fmu!` (exactly the
//! expansion the cdylib `fmu_plant` / `fmu_controller` has) and calls those exported C functions:
//! the same code as the shipped FMU, with every allocation counted.
#![allow(dead_code, clippy::expect_used)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use fmi2::{FmuModel, State};
use fmi2_conformance::{Api, Session, Subject};

/// Counts allocations and reallocations while [`COUNTING`] is on.
pub struct Counting;

pub static COUNTING: AtomicBool = AtomicBool::new(false);
pub static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator unchanged; the counters are atomics.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.load(Ordering::Relaxed) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        // SAFETY: the caller's contract, forwarded.
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        if COUNTING.load(Ordering::Relaxed) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        // SAFETY: the caller's contract, forwarded.
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: the caller's contract, forwarded.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if COUNTING.load(Ordering::Relaxed) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        // SAFETY: the caller's contract, forwarded.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

/// Value references by name, from the model's own table.
pub fn vrs(subject: &Subject, names: &[String]) -> Vec<u32> {
    names
        .iter()
        .map(|n| {
            subject
                .variables
                .iter()
                .find(|v| &v.name == n)
                .unwrap_or_else(|| panic!("no variable {n}"))
                .vr
        })
        .collect()
}

/// Every Real output of the model (what a recording master reads).
pub fn all_real_outputs(subject: &Subject) -> Vec<u32> {
    subject
        .variables
        .iter()
        .filter(|v| v.base == model_description::BaseType::Real && v.causality.is_output())
        .map(|v| v.vr)
        .collect()
}

/// The replayed hot loop over `steps` communication steps of case 1: per step fmi2SetReal of
/// `inputs` (values from `input_of(k)`), fmi2GetReal of `outputs` (the few a master exchanges)
/// and of `recorded` (every Real output, as a recording master reads them), fmi2DoStep(t_k, h).
/// Returns the allocations counted after the first `warmup` steps.
#[allow(clippy::too_many_arguments)]
pub fn count_hot_loop<M: FmuModel>(
    api: Api,
    inputs: &[u32],
    input_of: &dyn Fn(usize) -> Vec<f64>,
    outputs: &[u32],
    steps: usize,
    warmup: usize,
    h: f64,
) -> (usize, Vec<f64>) {
    let subject = Subject::from_table(api, fmi2::guid::<M>(), M::table());
    let recorded = all_real_outputs(&subject);
    let mut session = Session::in_state(&subject, State::StepComplete).expect("initialized");
    let c = session.c;
    let api = &subject.api;
    // Every input value computed up front: nothing of the replay allocates while counting.
    let values: Vec<Vec<f64>> = (0..steps).map(input_of).collect();
    let mut out = vec![0.0; outputs.len()];
    let mut all = vec![0.0; recorded.len()];
    for (k, input) in values.iter().enumerate() {
        if k == warmup {
            ALLOCATIONS.store(0, Ordering::SeqCst);
            COUNTING.store(true, Ordering::SeqCst);
        }
        let t = k as f64 * h;
        // SAFETY: a live handle of the linked FMU and arrays of the lengths passed.
        unsafe {
            assert_eq!(
                (api.set_real)(c, inputs.as_ptr(), inputs.len(), input.as_ptr()),
                0
            );
            assert_eq!(
                (api.get_real)(c, outputs.as_ptr(), outputs.len(), out.as_mut_ptr()),
                0
            );
            assert_eq!(
                (api.get_real)(c, recorded.as_ptr(), recorded.len(), all.as_mut_ptr()),
                0
            );
            assert_eq!((api.do_step)(c, t, h, 1), 0, "fmi2DoStep at t = {t}");
        }
    }
    COUNTING.store(false, Ordering::SeqCst);
    let counted = ALLOCATIONS.load(Ordering::SeqCst);
    // The counter does see the FMU's own allocations: a refused fmi2DoStep (wrong time) formats
    // its log message on the heap.
    ALLOCATIONS.store(0, Ordering::SeqCst);
    COUNTING.store(true, Ordering::SeqCst);
    // SAFETY: a live handle of the linked FMU.
    let refused = unsafe { (api.do_step)(c, -1.0, h, 1) };
    COUNTING.store(false, Ordering::SeqCst);
    assert_ne!(refused, 0, "fmi2DoStep at the wrong time must be refused");
    assert!(
        ALLOCATIONS.load(Ordering::SeqCst) > 0,
        "the counting allocator saw no allocation of a refused call: it is not counting the FMU"
    );
    session.free();
    (counted, out)
}
