//! Benchmarks of the two FMUs and of the closed loop (`BENCHMARKS.md`):
//!
//! - `benches/fmu_calls.rs` (`cargo bench -p fmu_benches`): criterion micro-benchmarks of the
//!   exported C functions of the packaged FMUs, and of the pure model functions beside them;
//! - `src/bin/end_to_end/`: case 1 through every master side by side;
//! - `src/bin/callgrind_steps.rs`: the harness `scripts/callgrind_counts.sh` runs under
//!   callgrind for instruction counts per fmi2DoStep.
//!
//! The FMUs are called through the thin importers of the conformance suites
//! ([`fmi2_conformance::thin`], [`fmi3_conformance::thin`]: plain function pointers, no
//! per-call allocation), which hold every `unsafe` block: this crate keeps the workspace's
//! `unsafe_code = "deny"`. [`ThinLoop`] is the closed loop of the FMI 2.0 FMUs over it,
//! [`thin_fmi3::ThinLoopFmi3`] that of the FMI 3.0 FMUs.

pub mod thin_fmi3;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use fmi2_conformance::thin::{Fmu, Instance, Scalar};
use model_description::VariableTable;
use system_tests::scenario::{assignments, ScalarValue, Scenario};

pub use system_tests::master::{measured, per_joint};

/// The repository root.
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from(".."))
}

/// `target/fmu/<id>.fmu`, or an error saying to run `cargo fmu`.
pub fn packaged_fmu(model_identifier: &str) -> Result<PathBuf, String> {
    system_tests::master::fmu_path(model_identifier)
}

/// Sets a scenario section on `instance`: the scalars [`assignments`] reads from `entries`
/// through the unit's variable `table`, each set by the value reference the loaded FMU's own
/// description gives its name (the FMU may be another build of the same interface).
pub fn apply_section<M>(
    instance: &mut Instance<'_>,
    table: &VariableTable<M>,
    entries: &BTreeMap<String, toml::Value>,
) -> Result<(), String> {
    for assignment in assignments(table, entries)? {
        let value = match assignment.value {
            ScalarValue::Real(x) => Scalar::Real(x),
            ScalarValue::Integer(i) => Scalar::Integer(i),
            ScalarValue::Boolean(b) => Scalar::Boolean(b),
        };
        instance.set_by_name(&assignment.name, value)?;
    }
    Ok(())
}

/// Both units over the thin importer, initialized, with the value references and buffers of the
/// exchange: the compiled master of `BENCHMARKS.md` (b). Gauss–Seidel, controller first
/// (docs/interface.md "The closed loop"), exactly as `cosim/driver.py` and `system_tests::master`.
pub struct ThinLoop<'a> {
    pub plant: Instance<'a>,
    pub controller: Instance<'a>,
    plant_outputs: Vec<u32>,
    controller_inputs: Vec<u32>,
    controller_u: Vec<u32>,
    plant_u: Vec<u32>,
    pub measurements: [f64; 9],
    pub u: [f64; 3],
}

impl<'a> ThinLoop<'a> {
    /// Instantiates, parameterizes (scenario sections) and initializes both units.
    pub fn new(
        plant: &'a Fmu,
        controller: &'a Fmu,
        scenario: &Scenario,
        stop_time: f64,
    ) -> Result<Self, String> {
        let mut plant_instance = plant.instantiate("plant")?;
        let mut controller_instance = controller.instantiate("controller")?;
        plant_instance.enter_initialization(stop_time)?;
        apply_section(&mut plant_instance, plant_fmu::table(), &scenario.plant)?;
        plant_instance.exit_initialization()?;
        controller_instance.enter_initialization(stop_time)?;
        apply_section(
            &mut controller_instance,
            controller_fmu::table(),
            &scenario.controller,
        )?;
        controller_instance.exit_initialization()?;
        Ok(ThinLoop {
            plant: plant_instance,
            controller: controller_instance,
            plant_outputs: plant.reals(&measured())?,
            controller_inputs: controller.reals(&measured())?,
            controller_u: controller.reals(&per_joint("U"))?,
            plant_u: plant.reals(&per_joint("U"))?,
            measurements: [0.0; 9],
            u: [0.0; 3],
        })
    }

    /// One communication step from `time`: exchange, then step the controller and the plant.
    #[inline]
    pub fn step(&mut self, time: f64, h: f64) -> Result<(), String> {
        self.plant
            .get_real(&self.plant_outputs, &mut self.measurements)?;
        self.controller
            .set_real(&self.controller_inputs, &self.measurements)?;
        self.controller.get_real(&self.controller_u, &mut self.u)?;
        self.plant.set_real(&self.plant_u, &self.u)?;
        self.controller.do_step(time, h)?;
        self.plant.do_step(time, h)
    }

    /// `steps` communication steps from t = 0 (t_k = k h); then the final measurement.
    pub fn run(&mut self, steps: usize, h: f64) -> Result<(), String> {
        for k in 0..steps {
            self.step(k as f64 * h, h)?;
        }
        self.plant
            .get_real(&self.plant_outputs, &mut self.measurements)
    }

    /// q as last read.
    pub fn q(&self) -> [f64; 3] {
        [
            self.measurements[0],
            self.measurements[1],
            self.measurements[2],
        ]
    }
}

/// Number of communication steps of `stop_time` at `h`.
pub fn step_count(stop_time: f64, h: f64) -> usize {
    (stop_time / h).round() as usize
}

/// Median of a non-empty sample.
pub fn median(values: &[f64]) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Wall times of `warmup` discarded runs then `runs` measured runs of `f` (each returns its own
/// timed seconds, so that set-up can be excluded).
pub fn repeat<F>(warmup: usize, runs: usize, mut f: F) -> Result<Vec<f64>, String>
where
    F: FnMut() -> Result<f64, String>,
{
    for _ in 0..warmup {
        f()?;
    }
    (0..runs).map(|_| f()).collect()
}

/// Seconds taken by `f`.
pub fn timed<T, F: FnOnce() -> T>(f: F) -> (T, f64) {
    let started = Instant::now();
    let value = f();
    (value, started.elapsed().as_secs_f64())
}

/// The monolithic sampled loop's trajectory of a scenario, for replaying one unit on its own:
/// `x[k]` = plant outputs (q, q̇, I) at t_k in the order of [`measured`], `u[k]` = the U held over
/// [t_k, t_k + h]. Feeding `u` to the plant FMU (or `x` to the controller FMU) reproduces the
/// closed loop exactly, so a unit is timed on the states and inputs of case 1.
#[derive(Clone, Debug)]
pub struct Replay {
    pub h: f64,
    pub time: Vec<f64>,
    pub x: Vec<[f64; 9]>,
    pub u: Vec<[f64; 3]>,
}

impl Replay {
    /// Case 1 (FMU defaults) up to `stop_time`.
    pub fn case1(stop_time: f64) -> Result<Self, String> {
        let scenario = Scenario::builtin("case1")?;
        let mut setup = system_tests::closed_loop::ClosedLoopSetup::from_scenario(&scenario)?;
        setup.stop_time = stop_time;
        let record = system_tests::closed_loop::run_sampled(&setup, 1);
        if let Some(failure) = record.failure {
            return Err(failure);
        }
        let mut replay = Replay {
            h: setup.step_size,
            time: Vec::with_capacity(record.samples.len()),
            x: Vec::with_capacity(record.samples.len()),
            u: Vec::with_capacity(record.samples.len()),
        };
        for s in &record.samples {
            replay.time.push(s.time);
            let p = &s.plant;
            replay.x.push([
                p.q[0], p.q[1], p.q[2], p.qd[0], p.qd[1], p.qd[2], p.i[0], p.i[1], p.i[2],
            ]);
            replay
                .u
                .push([s.output.u_sat[0], s.output.u_sat[1], s.output.u_sat[2]]);
        }
        Ok(replay)
    }

    /// Communication steps available (the last sample has no step after it).
    pub fn steps(&self) -> usize {
        self.time.len().saturating_sub(1)
    }
}
