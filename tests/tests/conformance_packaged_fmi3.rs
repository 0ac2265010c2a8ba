//! The FMI 3.0 conformance suite of `fmi3_conformance` (every illegal and allowed call of the
//! FMI 3.0 Co-Simulation table, NULLs, value counts, unknown value references, time, absent
//! types, NaN, every rule, FMU states, Event Mode, Reset, threads, ...) against the shipped
//! binaries: `binaries/x86_64-linux/<id>.so` taken out of `target/fmu/fmi3/<id>.fmu`, with each
//! FMU's own failure provoker (the plant driven into its singularity, the controller given a
//! measurement out of its bounds).
#![allow(clippy::expect_used)] // test helpers: a failed expectation is the test failure

use fmi3_conformance::{foreign_instance_handles_refused, run_all, skipped};
use system_tests::packaged_fmi3::subject_with_provoker;

fn check(model_identifier: &str) {
    let subject = subject_with_provoker(model_identifier).expect("packaged FMI 3.0 FMU");
    println!(
        "{model_identifier}: {} checks, trivially passed: {:?}",
        fmi3_conformance::CHECKS.len(),
        skipped(&subject)
    );
    if let Err(failures) = run_all(&subject) {
        panic!("{model_identifier}: conformance failures:\n{failures}");
    }
}

#[test]
fn plant_binary_passes_the_conformance_suite() {
    check("fmu_plant");
}

#[test]
fn controller_binary_passes_the_conformance_suite() {
    check("fmu_controller");
}

#[test]
fn each_fmu_refuses_the_instance_handles_of_the_other() {
    let plant = subject_with_provoker("fmu_plant").expect("plant");
    let controller = subject_with_provoker("fmu_controller").expect("controller");
    foreign_instance_handles_refused(&plant, &controller).expect("controller's functions");
    foreign_instance_handles_refused(&controller, &plant).expect("plant's functions");
}
