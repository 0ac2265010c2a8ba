//! Memory of the shipped FMUs, for either standard (`tests/tests/memory.rs`,
//! `memory_fmi3.rs`), through a harness binary that runs the whole life of an instance of both
//! FMUs in a loop (`src/bin/memory_loop.rs`, `src/bin/memory_loop_fmi3.rs`):
//!
//! - under valgrind memcheck: no definitely or indirectly lost bytes, no invalid read or write
//!   (`--error-exitcode=1 --errors-for-leak-kinds=definite,indirect`); a few iterations, so that
//!   it stays well under a minute;
//! - without valgrind: the resident set after 10 N iterations is within [`RSS_GROWTH_KIB`] of
//!   the one after N (memory use stays flat over a long run).
//!
//! scripts/valgrind_memory.sh runs the same checks from the command line (and scripts/test.sh).

use std::process::Command;

/// Iterations under valgrind (each is one life of a plant and of a controller instance).
const VALGRIND_ITERATIONS: usize = 8;
/// The RSS comparison: after N and after 10 N iterations.
const RSS_N: usize = 100;
/// Allowed RSS growth from N to 10 N iterations: 512 KiB over 900 lives of each FMU (≈ 580 bytes
/// per life), far below what one leaked FMU state (a few KiB of serialized state) per life gives.
pub const RSS_GROWTH_KIB: u64 = 512;

/// The harness `harness` (which prints `<name>: ok` at its end) under valgrind memcheck: no
/// error, no definitely or indirectly lost byte.
pub fn valgrind_clean(harness: &str, name: &str) -> Result<(), String> {
    let valgrind = Command::new("valgrind").arg("--version").output();
    if !valgrind.is_ok_and(|o| o.status.success()) {
        return Err("valgrind is not installed (`bash scripts/setup.sh test` installs it)".into());
    }
    let output = Command::new("valgrind")
        .args([
            "--leak-check=full",
            "--error-exitcode=1",
            "--errors-for-leak-kinds=definite,indirect",
            harness,
            "--iterations",
            &VALGRIND_ITERATIONS.to_string(),
        ])
        .output()
        .map_err(|e| format!("cannot run valgrind: {e}"))?;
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
    if !output.status.success() {
        return Err(format!(
            "valgrind reported errors or leaks (exit {:?}):\n{report}",
            output.status.code()
        ));
    }
    if !String::from_utf8_lossy(&output.stdout).contains(&format!("{name}: ok")) {
        return Err(format!("the harness did not finish:\n{report}"));
    }
    if !report.contains("ERROR SUMMARY: 0 errors") {
        return Err(format!("no \"ERROR SUMMARY: 0 errors\":\n{report}"));
    }
    // valgrind omits the LEAK SUMMARY when every block was freed.
    let no_leak_summary = report.contains("All heap blocks were freed");
    for key in ["definitely lost: 0 bytes", "indirectly lost: 0 bytes"] {
        if !(no_leak_summary || report.contains(key)) {
            return Err(format!("no \"{key}\" in the valgrind report:\n{report}"));
        }
    }
    Ok(())
}

/// The harness's resident set after 10 N iterations is within [`RSS_GROWTH_KIB`] of the one
/// after N.
pub fn resident_memory_stays_flat(harness: &str) -> Result<(), String> {
    let output = Command::new(harness)
        .args(["--rss-at", &format!("{RSS_N},{}", 10 * RSS_N)])
        .output()
        .map_err(|e| format!("cannot run the harness: {e}"))?;
    let stdout = String::from_utf8_lossy(&output.stdout);
    if !output.status.success() {
        return Err(format!(
            "{stdout}{}",
            String::from_utf8_lossy(&output.stderr)
        ));
    }
    let rss: Vec<(usize, u64)> = stdout
        .lines()
        .filter_map(|line| {
            let mut parts = line.strip_prefix("rss_kib ")?.split_whitespace();
            Some((parts.next()?.parse().ok()?, parts.next()?.parse().ok()?))
        })
        .collect();
    let [(n, after_n), (ten_n, after_10n)] = rss[..] else {
        return Err(format!("not two rss_kib lines:\n{stdout}"));
    };
    println!(
        "VmRSS after {n} iterations: {after_n} KiB, after {ten_n}: {after_10n} KiB (growth {} KiB, bound {RSS_GROWTH_KIB} KiB)",
        after_10n as i64 - after_n as i64
    );
    if after_10n > after_n + RSS_GROWTH_KIB {
        return Err(format!(
            "VmRSS grew from {after_n} KiB to {after_10n} KiB between {n} and {ten_n} iterations"
        ));
    }
    Ok(())
}
