//! Case 1 (10 s at h = 1e-4: 100 000 communication steps) through every master, in one
//! invocation, printed as one table (BENCHMARKS.md):
//!
//!     cargo run --release -p fmu_benches --bin end_to_end -- [--runs 5] [--warmup 1]
//!         [--stop-time 10] [--smoke] [--only a,b,...] [--markdown]
//!
//! Each row: the median wall time of `--runs` runs after `--warmup` discarded ones (set-up and
//! instantiation excluded: the stepping loop only), µs per communication step, the ratio to
//! (a) sampled, and |Δq(T)|, the largest difference of the final joint positions from (a)
//! sampled (0 for masters that compute exactly what the monolithic loop does). `--smoke` (CI):
//! 1 run, no warm-up, 0.05 s of simulated time, every row executed once.
//!
//! The runs are interleaved: every row is set up first, then each round runs every row once
//! (warm-up rounds first), so that a slow period of the shared machine hits all rows alike
//! instead of one row's five runs. The Python rows are `benches/python/e2e.py ROW --serve`
//! processes (with `.venv/bin/python`), one per row, kept alive and told to run once per round;
//! a row whose master is not installed or fails prints why in its note instead of a time.
//!
//! Modules: `options` (the command line), `rows` (what each row sets up and runs),
//! `python` (the protocol of `e2e.py`), `helper_fmus` (the FMUs `e2e.py` builds for the
//! comparison rows), `table` (the printed table).

mod helper_fmus;
mod options;
mod python;
mod rows;
mod table;

use std::process::ExitCode;

use fmu_benches::{repo_root, step_count};
use system_tests::closed_loop::ClosedLoopSetup;
use system_tests::scenario::Scenario;

use crate::options::Options;
use crate::python::E2e;
use crate::rows::Bench;

/// The rows of this project itself: the run fails when one of them did not run.
const OWN_ROWS: [&str; 8] = [
    "a-sampled",
    "a-continuous",
    "b-thin",
    "b-thin-fmi3-event",
    "b-thin-fmi3-step",
    "b-fmi",
    "c-driver",
    "f-numba",
];

fn run() -> Result<bool, String> {
    let options = Options::from_args()?;
    let mut scenario = Scenario::builtin("case1")?;
    scenario.stop_time = options.stop_time;
    let setup = ClosedLoopSetup::from_scenario(&scenario)?;
    let h = setup.step_size;
    let steps = step_count(options.stop_time, h);
    let work = repo_root().join("target/fmu_benches");
    std::fs::create_dir_all(&work).map_err(|e| format!("{}: {e}", work.display()))?;
    let bench = Bench {
        options,
        scenario,
        setup,
        steps,
        h,
        e2e: E2e::new(repo_root().join(".venv/bin/python")),
        work,
    };
    let mut rows = bench.rows();
    for row in &rows {
        if let Some(f) = &row.failure {
            eprintln!("end_to_end: {}: not available: {f}", row.key);
        }
    }
    let rounds = bench.options.warmup + bench.options.runs;
    for round in 0..rounds {
        let keep = round >= bench.options.warmup;
        for row in rows.iter_mut() {
            row.once(keep);
        }
        eprintln!(
            "end_to_end: round {}/{rounds}{} done",
            round + 1,
            if keep { "" } else { " (warm-up)" }
        );
    }
    table::print(&bench.options, h, steps, &rows);
    let failed: Vec<&str> = rows
        .iter()
        .filter(|r| OWN_ROWS.contains(&r.key) && r.median().is_none())
        .map(|r| r.key)
        .collect();
    if !failed.is_empty() {
        eprintln!("end_to_end: rows of this project that did not run: {failed:?}");
    }
    Ok(failed.is_empty())
}

fn main() -> ExitCode {
    match run() {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("end_to_end: {e}");
            ExitCode::FAILURE
        }
    }
}
