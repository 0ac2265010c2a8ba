//! Unload safety of the shipped binaries, for either standard (`tests/tests/unload_cycles.rs`,
//! `unload_cycles_fmi3.rs`): a host may load an FMU, use it and unload it, over and over, from
//! threads that outlive the unload and from threads that exit right after it.
//!
//! Rust registers thread-local destructors with glibc's `__cxa_thread_atexit_impl` where glibc
//! has it (2.18 and later), which keeps the library mapped until those threads have exited. On
//! glibc 2.17, the oldest the binaries are built for, Rust falls back to pthread-key
//! destructors, and a thread that called into the FMU and exits after the host unloaded it runs
//! code that is gone (rust-lang/rust#91979). The binaries are therefore linked with
//! `-z nodelete` (`fmu_link`): `dlclose` leaves them mapped. A glibc with
//! `__cxa_thread_atexit_impl` cannot show the crash, so beside the cycles the flag itself is
//! checked ([`assert_nodelete`]).

use std::path::Path;
use std::process::Command;
use std::thread;

/// Load/step/unload cycles in all: half in threads that exit right after their one cycle, half
/// in threads that run many cycles.
pub const CYCLES: usize = 1000;
const LONG_LIVED_THREADS: usize = 2;
/// Short-lived threads alive at once.
const SHORT_LIVED_BATCH: usize = 2;

/// Runs `cycle` (load both libraries, instantiate, step, free, unload; the bits of every value
/// exchanged) once for a reference, then [`CYCLES`] times from short- and long-lived threads,
/// each of which must give the reference's bits (the same binary given the same inputs computes
/// the same bits, so no tolerance applies). `expected_values` is the reference's length.
pub fn cycles_from_short_and_long_lived_threads(
    cycle: &(dyn Fn() -> Result<Vec<u64>, String> + Sync),
    expected_values: usize,
) -> Result<(), String> {
    let reference = cycle()?;
    if reference.len() != expected_values {
        return Err(format!(
            "the reference cycle exchanged {} values, not {expected_values}",
            reference.len()
        ));
    }
    let short_lived = CYCLES / 2;
    let per_long_lived = (CYCLES - short_lived) / LONG_LIVED_THREADS;
    let reference = &reference;

    thread::scope(|scope| -> Result<(), String> {
        let long_lived: Vec<_> = (0..LONG_LIVED_THREADS)
            .map(|index| {
                scope.spawn(move || -> Result<(), String> {
                    for n in 0..per_long_lived {
                        let what = format!("long-lived thread {index}, cycle {n}");
                        check(cycle(), reference, &what)?;
                    }
                    Ok(())
                })
            })
            .collect();
        for batch in 0..short_lived / SHORT_LIVED_BATCH {
            let threads: Vec<_> = (0..SHORT_LIVED_BATCH)
                .map(|index| {
                    scope.spawn(move || {
                        let what = format!("short-lived thread {index} of batch {batch}");
                        check(cycle(), reference, &what)
                    })
                })
                .collect();
            for thread in threads {
                thread
                    .join()
                    .map_err(|_| "a short-lived thread panicked")??;
            }
        }
        for thread in long_lived {
            thread
                .join()
                .map_err(|_| "a long-lived thread panicked")??;
        }
        Ok(())
    })
}

fn check(trace: Result<Vec<u64>, String>, reference: &[u64], what: &str) -> Result<(), String> {
    let trace = trace.map_err(|e| format!("{what}: {e}"))?;
    if trace != reference {
        let at = trace
            .iter()
            .zip(reference)
            .position(|(a, b)| a != b)
            .unwrap_or(trace.len().min(reference.len()));
        return Err(format!(
            "{what}: value {at} of the exchange differs from a fresh pair's ({:?} vs {:?})",
            trace.get(at).map(|b| f64::from_bits(*b)),
            reference.get(at).map(|b| f64::from_bits(*b))
        ));
    }
    Ok(())
}

/// `readelf -d` of the shared library `path` shows NODELETE among its FLAGS_1.
pub fn assert_nodelete(path: &Path) -> Result<(), String> {
    let output = Command::new("readelf")
        .args(["-d", "-W"])
        .arg(path)
        .output()
        .map_err(|e| format!("cannot run readelf (binutils): {e}"))?;
    let dynamic = String::from_utf8_lossy(&output.stdout);
    let flags_1 = dynamic
        .lines()
        .find(|line| line.contains("(FLAGS_1)"))
        .unwrap_or("no FLAGS_1 entry");
    if flags_1.split_whitespace().any(|word| word == "NODELETE") {
        Ok(())
    } else {
        Err(format!("{}: {flags_1}", path.display()))
    }
}
