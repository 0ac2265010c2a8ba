//! The plant's open-loop trajectory under a held-input schedule against the independent scipy
//! reference of `tests/reference/` (the equations of docs/model.md transcribed separately in Python,
//! DOP853 rtol 1e-12 atol 1e-14, integrated segment by segment; provenance in the script).
//!
//! The accuracy asked of the plant: |Δx| ≤ 1e-6 (1 + |x|) for each of q, q̇, I over 0.2 s at
//! h = 1e-4 and 1e-3. The reference is integrated orders of magnitude tighter than both that and
//! the regression bound below (other integrators at other tolerances agree with it far below
//! them), so a difference is the plant's.

mod common;

use common::{input_schedule, max_scaled_errors, reference_trajectory, simulate_schedule};
use plant_model::PlantParams;

/// The accuracy asked of the plant.
const REQUIRED: f64 = 1e-6;
/// Regression bound for the default settings (rtol = atol = 1e-10): two orders above the
/// integrator's tolerance, room for other machines' libm and compilers, while a real loss of
/// accuracy (a wrong coefficient, a tolerance relaxed by orders of magnitude) exceeds it.
const REGRESSION: f64 = 1e-8;

fn check(scenario: &str, h: f64) -> [f64; 3] {
    let p = PlantParams::default();
    let reference = reference_trajectory(scenario);
    let schedule = input_schedule(scenario);
    let simulated = match simulate_schedule(&p, &schedule, h, 0.2) {
        Ok(s) => s,
        Err(e) => panic!("{scenario}, h = {h}: {e}"),
    };
    let errors = max_scaled_errors(&simulated, &reference);
    eprintln!(
        "{scenario}, h = {h:e}: max |Δ|/(1 + |x|): q {:.2e}, qd {:.2e}, I {:.2e}",
        errors[0], errors[1], errors[2]
    );
    for (name, error) in ["q", "qd", "I"].into_iter().zip(errors) {
        assert!(
            error <= REQUIRED,
            "{scenario}, h = {h}: {name} error {error}"
        );
        assert!(
            error <= REGRESSION,
            "{scenario}, h = {h}: {name} error {error}"
        );
    }
    errors
}

#[test]
fn matches_reference_at_h_1e_4() {
    check("zero_fext", 1e-4);
}

#[test]
fn matches_reference_at_h_1e_3() {
    check("zero_fext", 1e-3);
}

/// h = 1e-2 (compared every 10 ms): the error control keeps the same accuracy; only the cost
/// per step grows (README).
#[test]
fn matches_reference_at_h_1e_2() {
    check("zero_fext", 1e-2);
}

/// A held external force too: pins the sign of f_ext (docs/interface.md) against the independent
/// transcription, at the default and a long step.
#[test]
fn matches_reference_with_external_force() {
    check("fext", 1e-4);
    check("fext", 1e-2);
}
