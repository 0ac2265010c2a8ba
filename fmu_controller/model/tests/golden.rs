//! The first row (t = 0) of the golden case-1 data against this crate, to 1e-9 relative.
//!
//! Provenance: the golden data (`tests/golden/` of the repository, found through
//! `test_support::golden_dir`) was produced by an independent Python implementation of
//! docs/model.md (tests/golden/README.md). At t = 0 the co-simulation and the continuous run share
//! the state (case-1 q = [−1.8, 0.8, −0.6], q̇ = 0, I = 0.1, every adaptive element 0.1), so
//! the continuous file's first row supplies the columns that the co-simulation file lacks.
//!
//! Tolerance 1e-9 relative: the files carry 11 significant digits (rounding ≤ 5e-11 relative),
//! and both implementations evaluate the same closed-form expressions in f64.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure should stop the test

mod common;

use std::io::{BufRead, BufReader};

use common::case1_initial_measurement;
use controller_model::{
    builtin_reference, evaluate, AdaptiveState, ControllerOutput, ControllerParams,
};

/// (header, first data row) of a gzip CSV of the golden data.
fn first_row(name: &str) -> Vec<(String, f64)> {
    let path = test_support::golden_dir().join(name);
    let file = std::fs::File::open(&path).unwrap_or_else(|e| {
        panic!(
            "golden file {} not found ({e}): the golden data is committed in tests/golden/ of \
             the repository; {} points the tests at another folder",
            path.display(),
            test_support::GOLDEN_DIR_VARIABLE
        )
    });
    let mut lines = BufReader::new(flate2::read::GzDecoder::new(file)).lines();
    let header = lines
        .next()
        .expect("empty golden file")
        .expect("unreadable header");
    let row = lines.next().expect("no data row").expect("unreadable row");
    header
        .split(',')
        .map(str::to_owned)
        .zip(
            row.split(',')
                .map(|v| v.trim().parse::<f64>().expect("number")),
        )
        .collect()
}

/// The value of golden column `column` in this crate's output at t = 0.
fn ours(out: &ControllerOutput, a: &AdaptiveState, column: &str) -> Option<f64> {
    let (name, index) = match column
        .char_indices()
        .rev()
        .find(|(_, c)| !c.is_ascii_digit())
    {
        Some((k, _)) if k + 1 < column.len() => {
            let index: usize = column[k + 1..].parse().ok()?;
            (&column[..=k], index.checked_sub(1)?)
        }
        _ => (column, 0),
    };
    let v = match name {
        "u" => out.u,
        "U" => out.u_sat,
        "T_d" => out.t_d,
        "tau_d" => out.tau_d,
        "e1_" => out.e1,
        "e2_" => out.e2,
        "e3_" => out.e3,
        "xi" => out.xi,
        "alpha" => out.alpha,
        "k_upper" => out.k_upper,
        "k_lower" => out.k_lower,
        "x_d" => out.x_d,
        "Dr" => a.dr,
        "Da" => a.da,
        "W1_norm" => return Some(a.w1_norm()),
        "W2_norm" => return Some(a.w2_norm()),
        _ => return None, // time and the plant state q, qdot, I are inputs here
    };
    v.get(index).copied()
}

fn compare_first_row(file: &str) -> (usize, f64) {
    let p = ControllerParams::default();
    let a = AdaptiveState::initial(&p);
    let m = case1_initial_measurement();
    let row = first_row(file);
    // The row's plant state is the case-1 initial state used here.
    for (column, want) in [
        ("q1", m.q[0]),
        ("q2", m.q[1]),
        ("q3", m.q[2]),
        ("I1", m.i[0]),
    ] {
        let got = row.iter().find(|(c, _)| c == column).map(|(_, v)| *v);
        assert_eq!(got, Some(want), "{file}: {column}");
    }
    let out = evaluate(&p, &a, &m, &builtin_reference(&p, 0.0), 0.0).unwrap();
    let mut worst: f64 = 0.0;
    let mut compared = 0;
    for (column, golden) in &row {
        let Some(value) = ours(&out, &a, column) else {
            continue;
        };
        let rel = if *golden == 0.0 {
            value.abs()
        } else {
            ((value - golden) / golden).abs()
        };
        assert!(
            rel <= 1e-9,
            "{file} {column}: ours {value:.12e}, golden {golden:.12e}, relative error {rel:e}"
        );
        worst = worst.max(rel);
        compared += 1;
    }
    eprintln!("{file}: {compared} columns at t = 0, max relative error {worst:e}");
    (compared, worst)
}

#[test]
fn cosim_first_row() {
    // u, U, T_d, e1, e2 (3 each).
    let (compared, _) = compare_first_row("case1_cosim_h1e-4.csv.gz");
    assert_eq!(compared, 15);
}

#[test]
fn continuous_first_row() {
    // Also e3, k_upper, k_lower, ξ, α, τ_d, D̂_r, D̂_a, x_d (9 more vectors) and ‖Ŵ1‖, ‖Ŵ2‖.
    let (compared, _) = compare_first_row("case1_continuous.csv.gz");
    assert_eq!(compared, 3 * 14 + 2);
}
