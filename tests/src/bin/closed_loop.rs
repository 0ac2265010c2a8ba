//! The monolithic closed loop from the command line:
//!
//!     cargo run --release -p system_tests --bin closed_loop -- \
//!         [--scenario scenarios/case1.toml] [--mode continuous|sampled] [--step-size H] \
//!         [--record-every N | --record-interval S] [--out file.csv]
//!
//! Prints the wall time and, without `--out`, a short summary.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use system_tests::closed_loop::{
    continuous_settings, run_continuous, run_sampled, ClosedLoopSetup,
};
use system_tests::csv::to_csv;
use system_tests::scenario::Scenario;

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("closed_loop: {message}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<(), String> {
    let mut scenario_path = PathBuf::from("scenarios/case1.toml");
    let mut mode = "sampled".to_owned();
    let mut step_size = None;
    let mut record_every = 10usize;
    let mut record_interval = 1e-3;
    let mut out = None;
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        let mut value = || args.next().ok_or_else(|| format!("{arg} needs a value"));
        match arg.as_str() {
            "--scenario" => scenario_path = PathBuf::from(value()?),
            "--mode" => mode = value()?,
            "--step-size" => {
                step_size = Some(
                    value()?
                        .parse::<f64>()
                        .map_err(|e| format!("--step-size: {e}"))?,
                )
            }
            "--record-every" => {
                record_every = value()?
                    .parse()
                    .map_err(|e| format!("--record-every: {e}"))?
            }
            "--record-interval" => {
                record_interval = value()?
                    .parse()
                    .map_err(|e| format!("--record-interval: {e}"))?
            }
            "--out" => out = Some(PathBuf::from(value()?)),
            other => {
                return Err(format!(
                "unknown argument `{other}` (see the doc comment of tests/src/bin/closed_loop.rs)"
            ))
            }
        }
    }
    let scenario = Scenario::from_file(&scenario_path)?;
    let mut setup = ClosedLoopSetup::from_scenario(&scenario)?;
    if let Some(h) = step_size {
        setup.step_size = h;
    }
    let started = Instant::now();
    let record = match mode.as_str() {
        "sampled" => run_sampled(&setup, record_every),
        "continuous" => run_continuous(&setup, record_interval, &continuous_settings()),
        other => {
            return Err(format!(
                "--mode must be continuous or sampled, not `{other}`"
            ))
        }
    };
    let wall = started.elapsed().as_secs_f64();
    eprintln!(
        "{mode} loop, {}: {} samples in {wall:.3} s",
        scenario_path.display(),
        record.samples.len()
    );
    if let Some(failure) = &record.failure {
        eprintln!("stopped early: {failure}");
    }
    if let Some(path) = out {
        std::fs::write(&path, to_csv(&record)).map_err(|e| format!("{}: {e}", path.display()))?;
        eprintln!("wrote {}", path.display());
    } else if let Some(last) = record.samples.last() {
        println!("t = {}: q = {:?}", last.time, last.plant.q.as_slice());
    }
    if record.failure.is_some() {
        return Err("the run did not complete".to_owned());
    }
    Ok(())
}
