//! The hot loop the no-allocation tests of the plant and the controller count (with
//! `test_support::CountingAllocator`): `hot_path_plant.rs`, `hot_path_controller.rs`.
//!
//! Why in-process and not on the packaged `.so`: a cdylib has its own Rust global allocator
//! (System malloc), which a `#[global_allocator]` of the loading test binary never sees. So each
//! test binary exports one real model with the runtime's own `fmi2::export_fmu!` (exactly the
//! expansion the cdylib `fmu_plant` / `fmu_controller` has) and calls those exported C functions:
//! the same code as the shipped FMU, with every allocation counted.
#![allow(dead_code, clippy::expect_used)]

use fmi2::{FmuModel, State};
use fmi2_conformance::{Api, Session, Subject};
use test_support::{allocations_during, allocations_on_this_thread};

/// `name[1]`, `name[2]`, `name[3]`: the FMI 2.0 scalars of a per-joint variable.
pub fn per_joint(base: &str) -> Vec<String> {
    (1..=3).map(|i| format!("{base}[{i}]")).collect()
}

/// The plant outputs the controller measures, in the order of the controller's inputs and of
/// `case1_replay::Replay::x`: q, q̇, I per joint.
pub fn measured() -> Vec<String> {
    ["q", "qd", "I"].iter().flat_map(|b| per_joint(b)).collect()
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
/// Returns the allocations the calling thread made after the first `warmup` steps (the linked
/// FMU runs on it), and the last `outputs` read.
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
    let mut before = allocations_on_this_thread();
    for (k, input) in values.iter().enumerate() {
        if k == warmup {
            before = allocations_on_this_thread();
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
    let counted = allocations_on_this_thread() - before;
    // The counter does see the FMU's own allocations: a refused fmi2DoStep (wrong time) formats
    // its log message on the heap.
    // SAFETY: a live handle of the linked FMU.
    let (refused, refusal_allocations) =
        allocations_during(|| unsafe { (api.do_step)(c, -1.0, h, 1) });
    assert_ne!(refused, 0, "fmi2DoStep at the wrong time must be refused");
    assert!(
        refusal_allocations > 0,
        "the counting allocator saw no allocation of a refused call: it is not counting the FMU"
    );
    session.free();
    (counted, out)
}
