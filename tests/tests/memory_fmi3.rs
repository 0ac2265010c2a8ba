//! Memory of the shipped FMI 3.0 FMUs, through the harness `src/bin/memory_loop_fmi3.rs` (the
//! whole life of an instance of both FMUs, Event Mode and refusals that end the run included, in
//! a loop): valgrind memcheck clean, resident memory flat over a long run (the checks:
//! `system_tests::memory_checks`).

use system_tests::memory_checks::{resident_memory_stays_flat, valgrind_clean};

const HARNESS: &str = env!("CARGO_BIN_EXE_memory_loop_fmi3");

#[test]
fn fmi3_no_leak_and_no_invalid_access_under_valgrind() -> Result<(), String> {
    valgrind_clean(HARNESS, "memory_loop_fmi3")
}

#[test]
fn fmi3_resident_memory_stays_flat_over_a_long_run() -> Result<(), String> {
    resident_memory_stays_flat(HARNESS)
}
