//! The monolithic closed loop (no FMI) against the independent golden data of case 1, with the
//! tolerances of `tests/golden/README.md`.
#![allow(clippy::expect_used)] // test helpers: a failed expectation is the test failure

use controller_model::AdaptationMethod;
use system_tests::closed_loop::{
    continuous_settings, run_continuous, run_sampled, ClosedLoopSetup, Record,
};
use system_tests::golden::Golden;
use system_tests::scenario::Scenario;

fn case1() -> ClosedLoopSetup {
    let scenario = Scenario::builtin("case1").expect("scenarios/case1.toml");
    ClosedLoopSetup::from_scenario(&scenario).expect("case 1 applies")
}

/// Largest |Δ| between the record and a golden column, over golden rows with time ≥ `from`;
/// the record is sampled at the golden times (both are on the same 1 ms grid).
fn max_difference(
    record: &Record,
    golden: &Golden,
    column: &str,
    value: impl Fn(&system_tests::closed_loop::Sample) -> f64,
    from: f64,
    until: f64,
) -> f64 {
    let times = golden.column("time");
    let reference = golden.column(column);
    assert!(!reference.is_empty(), "golden column {column} missing");
    let mut worst: f64 = 0.0;
    let mut compared = 0;
    for (t, g) in times.iter().zip(reference) {
        if *t < from || *t >= until {
            continue;
        }
        let sample = record
            .samples
            .iter()
            .find(|s| (s.time - t).abs() < 1e-9)
            .unwrap_or_else(|| panic!("no sample at t = {t}"));
        worst = worst.max((value(sample) - g).abs());
        compared += 1;
    }
    assert!(compared > 0, "nothing compared for {column}");
    worst
}

fn worst_q(record: &Record, golden: &Golden, from: f64, until: f64) -> f64 {
    (0..3)
        .map(|i| {
            max_difference(
                record,
                golden,
                &format!("q{}", i + 1),
                |s| s.plant.q[i],
                from,
                until,
            )
        })
        .fold(0.0, f64::max)
}

fn worst_u(record: &Record, golden: &Golden, from: f64) -> f64 {
    (0..3)
        .map(|i| {
            max_difference(
                record,
                golden,
                &format!("U{}", i + 1),
                |s| s.output.u_sat[i],
                from,
                f64::INFINITY,
            )
        })
        .fold(0.0, f64::max)
}

#[test]
fn sampled_loop_with_euler_adaptation_matches_the_golden_cosimulation() {
    // Like for like: the golden co-simulation used explicit Euler adaptation at t_k and an
    // accurate plant integration. tests/golden/README.md: max |Δq| ≤ 1e-6, max |ΔU| ≤ 1e-3 V.
    let golden = Golden::load("case1_cosim_h1e-4.csv.gz").expect("golden data");
    let mut setup = case1();
    setup.controller.params.adaptation = AdaptationMethod::ExplicitEuler;
    let record = run_sampled(&setup, 10);
    assert!(record.failure.is_none(), "{:?}", record.failure);
    let dq = worst_q(&record, &golden, 0.0, f64::INFINITY);
    let du = worst_u(&record, &golden, 0.0);
    println!("Euler adaptation: max |dq| = {dq:e}, max |dU| = {du:e}");
    assert!(dq <= 1e-6, "max |dq| = {dq:e}");
    assert!(du <= 1e-3, "max |dU| = {du:e}");
}

#[test]
fn sampled_loop_with_exact_hold_adaptation_matches_the_golden_cosimulation() {
    // tests/golden/README.md: a different integration of the adaptive states over the step gets
    // max |Δq| ≤ 3e-5 and max |ΔU| ≤ 1e-3 V for t ≥ 0.1 s.
    let golden = Golden::load("case1_cosim_h1e-4.csv.gz").expect("golden data");
    let setup = case1();
    assert_eq!(
        setup.controller.params.adaptation,
        AdaptationMethod::ExactHold
    );
    let record = run_sampled(&setup, 10);
    assert!(record.failure.is_none(), "{:?}", record.failure);
    let dq = worst_q(&record, &golden, 0.0, f64::INFINITY);
    let du = worst_u(&record, &golden, 0.1);
    println!("exact-hold adaptation: max |dq| = {dq:e}, max |dU| (t >= 0.1) = {du:e}");
    assert!(dq <= 3e-5, "max |dq| = {dq:e}");
    assert!(du <= 1e-3, "max |dU| = {du:e}");
}

#[test]
fn continuous_loop_matches_the_golden_continuous_run() {
    // Both are tight-tolerance integrations of the same ODE: the golden one Radau at rtol 1e-8
    // (cross-checked with DOP853 to 1.8e-9 in q), ours Dormand–Prince at rtol 1e-11. Their
    // difference is then set by the golden run's own error: allow 1e-8 in q (5 times the
    // golden cross-check) and 1e-5 V in U (U amplifies q errors by the loop gain, up to
    // ~1e3 V/rad through K_N e2 and the barrier terms).
    let golden = Golden::load("case1_continuous.csv.gz").expect("golden data");
    let record = run_continuous(&case1(), 1e-3, &continuous_settings());
    assert!(record.failure.is_none(), "{:?}", record.failure);
    let dq = worst_q(&record, &golden, 0.0, f64::INFINITY);
    let du = worst_u(&record, &golden, 0.0);
    println!("continuous: max |dq| = {dq:e}, max |dU| = {du:e}");
    assert!(dq <= 1e-8, "max |dq| = {dq:e}");
    assert!(du <= 1e-5, "max |dU| = {du:e}");
}
