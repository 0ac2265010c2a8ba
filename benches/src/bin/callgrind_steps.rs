//! The harness `scripts/callgrind_counts.sh` runs under `valgrind --tool=callgrind`: case 1's
//! closed loop over the packaged FMUs' C ABI for `--steps N` communication steps (0 for the
//! baseline run). Prints the number of calls of each exported function it made, so that
//! per-call instruction counts can be formed.
//!
//! - `--fmi 2` (the default): the FMI 2.0 FMUs of `target/fmu` over the thin master
//!   `fmu_benches::ThinLoop`;
//! - `--fmi 3`: the FMI 3.0 FMUs of `target/fmu/fmi3` over `fmu_benches::thin_fmi3::ThinLoopFmi3`
//!   with Event Mode (with `--step-mode`: in Step Mode only, the Jacobi loop);
//! - `--monolithic`: the same steps of the monolithic sampled loop instead
//!   (`system_tests::closed_loop::run_sampled`, the same model code without FMI).
//!
//!     callgrind_steps --steps N [--fmi 2|3] [--step-mode] [--fmu-dir DIR] [--monolithic]
//!
//! `--fmu-dir DIR` takes the `.fmu` files of the standard asked for from DIR instead.

use std::path::PathBuf;
use std::process::ExitCode;

use fmi2_conformance::thin::Fmu;
use fmu_benches::thin_fmi3::{fmi3_subject, Exchange, ThinLoopFmi3};
use fmu_benches::{packaged_fmu, ThinLoop};
use system_tests::closed_loop::{run_sampled, ClosedLoopSetup};
use system_tests::scenario::Scenario;

fn run() -> Result<(), String> {
    let mut steps = 100_000usize;
    let mut fmu_dir: Option<PathBuf> = None;
    let mut monolithic = false;
    let mut fmi3 = false;
    let mut exchange = Exchange::EventMode;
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
                fmu_dir = Some(PathBuf::from(args.next().ok_or("--fmu-dir needs a value")?))
            }
            "--fmi" => {
                fmi3 = match args.next().as_deref() {
                    Some("2") => false,
                    Some("3") => true,
                    other => return Err(format!("--fmi takes 2 or 3, not {other:?}")),
                }
            }
            "--step-mode" => exchange = Exchange::StepMode,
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
    if fmi3 {
        let plant = fmi3_subject("fmu_plant", fmu_dir.as_deref())?;
        let controller = fmi3_subject("fmu_controller", fmu_dir.as_deref())?;
        let mut lp = ThinLoopFmi3::new(&plant, &controller, &scenario, stop, exchange)?;
        lp.run(steps, h)?;
        match exchange {
            Exchange::EventMode => println!(
                "steps {steps}: plant fmi3DoStep {steps}, fmi3GetFloat64 {}, fmi3SetFloat64 \
                 {steps}; controller fmi3DoStep {steps}, fmi3GetFloat64 {steps}, \
                 fmi3SetFloat64 {steps}, fmi3EnterEventMode {}, fmi3UpdateDiscreteStates \
                 {steps}, fmi3EnterStepMode {steps} (Event Mode); q = {:?}",
                steps + 1,
                steps.saturating_sub(1),
                lp.q()
            ),
            // Initialization exchanges once in Initialization Mode and once after it.
            Exchange::StepMode => println!(
                "steps {steps}: plant fmi3DoStep {steps}, fmi3GetFloat64 {}, fmi3SetFloat64 \
                 {}; controller fmi3DoStep {steps}, fmi3GetFloat64 {}, fmi3SetFloat64 {} \
                 (Step Mode only, Jacobi); q = {:?}",
                steps + 2,
                steps + 1,
                steps + 1,
                steps + 2,
                lp.q(),
            ),
        }
        return Ok(());
    }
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
