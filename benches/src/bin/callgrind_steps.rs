//! The harness `scripts/callgrind_counts.sh` runs under `valgrind --tool=callgrind`: case 1's
//! closed loop over the packaged FMUs' C ABI (the thin master of `fmu_benches::ThinLoop`) for
//! `--steps N` communication steps (0 for the baseline run). Prints the number of calls of each
//! exported function it made, so that per-call instruction counts can be formed. With
//! `--monolithic`, the same steps of the monolithic sampled loop instead
//! (`system_tests::closed_loop::run_sampled`, the same model code without FMI).
//!
//!     callgrind_steps --steps N [--fmu-dir DIR] [--monolithic]     (default: target/fmu)

use std::process::ExitCode;

use fmi2_conformance::thin::Fmu;
use fmu_benches::{packaged_fmu, ThinLoop};
use system_tests::closed_loop::{run_sampled, ClosedLoopSetup};
use system_tests::scenario::Scenario;

fn run() -> Result<(), String> {
    let mut steps = 100_000usize;
    let mut fmu_dir = None;
    let mut monolithic = false;
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--steps" => {
                steps = args
                    .next()
                    .ok_or("--steps needs a value")?
                    .parse()
                    .map_err(|e| format!("--steps: {e}"))?
            }
            "--fmu-dir" => {
                fmu_dir = Some(std::path::PathBuf::from(
                    args.next().ok_or("--fmu-dir needs a value")?,
                ))
            }
            "--monolithic" => monolithic = true,
            other => return Err(format!("unknown argument `{other}`")),
        }
    }
    let scenario = Scenario::builtin("case1")?;
    let h = scenario.step_size;
    if monolithic {
        let mut setup = ClosedLoopSetup::from_scenario(&scenario)?;
        setup.stop_time = steps as f64 * h;
        let record = run_sampled(&setup, usize::MAX);
        if let Some(failure) = record.failure {
            return Err(failure);
        }
        println!("steps {steps}: monolithic sampled loop");
        return Ok(());
    }
    let stop = (steps as f64 * h).max(h);
    let path = |id: &str| match &fmu_dir {
        Some(dir) => Ok(dir.join(format!("{id}.fmu"))),
        None => packaged_fmu(id),
    };
    let plant = Fmu::load(&path("fmu_plant")?)?;
    let controller = Fmu::load(&path("fmu_controller")?)?;
    let mut lp = ThinLoop::new(&plant, &controller, &scenario, stop)?;
    lp.run(steps, h)?;
    println!(
        "steps {steps}: plant fmi2DoStep {steps}, fmi2GetReal {}, fmi2SetReal {steps}; \
         controller fmi2DoStep {steps}, fmi2GetReal {steps}, fmi2SetReal {steps}; q = {:?}",
        steps + 1,
        lp.q()
    );
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("callgrind_steps: {e}");
            ExitCode::FAILURE
        }
    }
}
