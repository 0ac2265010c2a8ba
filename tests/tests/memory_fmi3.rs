//! Memory of the shipped FMI 3.0 FMUs, through the harness `src/bin/memory_loop_fmi3.rs` (the
//! whole life of an instance of both FMUs, Event Mode and refusals that end the run included, in
//! a loop):
//!
//! - under valgrind memcheck: no definitely or indirectly lost bytes, no invalid read or write
//!   (`--error-exitcode=1 --errors-for-leak-kinds=definite,indirect`); a few iterations, so that
//!   it stays well under a minute;
//! - without valgrind: the resident set after 10 N iterations is within [`RSS_GROWTH_KIB`] of
//!   the one after N (memory use stays flat over a long run).
//!
//! scripts/valgrind_memory.sh runs the same checks from the command line (and scripts/test.sh).
#![allow(clippy::expect_used)] // test helpers: a failed expectation is the test failure

use std::process::Command;

const HARNESS: &str = env!("CARGO_BIN_EXE_memory_loop_fmi3");

/// Iterations under valgrind (each is one life of a plant and of a controller instance).
const VALGRIND_ITERATIONS: usize = 8;
/// The RSS comparison: after N and after 10 N iterations.
const RSS_N: usize = 100;
/// Allowed RSS growth from N to 10 N iterations: 512 KiB over 900 lives of each FMU (≈ 580 bytes
/// per life), far below what one leaked FMU state (a few KiB of serialized state) per life gives.
const RSS_GROWTH_KIB: u64 = 512;

#[test]
fn fmi3_no_leak_and_no_invalid_access_under_valgrind() {
    let valgrind = Command::new("valgrind").arg("--version").output();
    assert!(
        valgrind.is_ok_and(|o| o.status.success()),
        "valgrind is not installed (scripts/setup.sh installs it)"
    );
    let output = Command::new("valgrind")
        .args([
            "--leak-check=full",
            "--error-exitcode=1",
            "--errors-for-leak-kinds=definite,indirect",
            HARNESS,
            "--iterations",
            &VALGRIND_ITERATIONS.to_string(),
        ])
        .output()
        .expect("run valgrind");
    let report = String::from_utf8_lossy(&output.stderr);
    let summary: Vec<&str> = report
        .lines()
        .filter(|line| {
            [
                "LEAK SUMMARY",
                "definitely lost",
                "indirectly lost",
                "ERROR SUMMARY",
            ]
            .iter()
            .any(|key| line.contains(key))
        })
        .collect();
    println!("{}", summary.join("\n"));
    assert!(
        output.status.success(),
        "valgrind reported errors or leaks (exit {:?}):\n{report}",
        output.status.code()
    );
    assert!(
        String::from_utf8_lossy(&output.stdout).contains("memory_loop_fmi3: ok"),
        "the harness did not finish:\n{report}"
    );
    assert!(
        report.contains("ERROR SUMMARY: 0 errors"),
        "no \"ERROR SUMMARY: 0 errors\":\n{report}"
    );
    // valgrind omits the LEAK SUMMARY when every block was freed.
    let no_leak_summary = report.contains("All heap blocks were freed");
    for key in ["definitely lost: 0 bytes", "indirectly lost: 0 bytes"] {
        assert!(
            no_leak_summary || report.contains(key),
            "no \"{key}\" in the valgrind report:\n{report}"
        );
    }
}

#[test]
fn fmi3_resident_memory_stays_flat_over_a_long_run() {
    let output = Command::new(HARNESS)
        .args(["--rss-at", &format!("{RSS_N},{}", 10 * RSS_N)])
        .output()
        .expect("run the harness");
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let rss: Vec<(usize, u64)> = stdout
        .lines()
        .filter_map(|line| {
            let mut parts = line.strip_prefix("rss_kib ")?.split_whitespace();
            Some((parts.next()?.parse().ok()?, parts.next()?.parse().ok()?))
        })
        .collect();
    assert_eq!(rss.len(), 2, "{stdout}");
    let (after_n, after_10n) = (rss[0].1, rss[1].1);
    println!(
        "VmRSS after {} iterations: {after_n} KiB, after {}: {after_10n} KiB (growth {} KiB, bound {RSS_GROWTH_KIB} KiB)",
        rss[0].0,
        rss[1].0,
        after_10n as i64 - after_n as i64
    );
    assert!(
        after_10n <= after_n + RSS_GROWTH_KIB,
        "VmRSS grew from {after_n} KiB to {after_10n} KiB between {} and {} iterations",
        rss[0].0,
        rss[1].0
    );
}
