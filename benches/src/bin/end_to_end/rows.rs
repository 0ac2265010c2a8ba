//! The rows of the table: how each is set up, and how it runs once.

use std::path::PathBuf;

use fmi::fmi2::instance::Common;
use fmi2_conformance::thin::Fmu;
use fmu_benches::thin_fmi3::{fmi3_subject, Exchange, ThinLoopFmi3};
use fmu_benches::{median, packaged_fmu, timed, ThinLoop};
use system_tests::closed_loop::{
    continuous_settings, run_continuous, run_sampled, ClosedLoopSetup, Sample,
};
use system_tests::master::{ClosedLoop, Unit};
use system_tests::scenario::Scenario;

use crate::helper_fmus::{pythonfmu_controller, Mocks};
use crate::options::Options;
use crate::python::E2e;

/// One run of a row: its timed seconds and q at the stop time.
pub type Outcome = Result<(f64, Option<[f64; 3]>), String>;
type RunOnce<'a> = Box<dyn FnMut() -> Outcome + 'a>;

/// A row: how to run it once, and what it measured.
pub struct Row<'a> {
    pub key: &'static str,
    pub label: &'static str,
    pub note: String,
    pub steps: usize,
    run: Option<RunOnce<'a>>,
    pub times: Vec<f64>,
    pub q_end: Option<[f64; 3]>,
    pub failure: Option<String>,
}

impl<'a> Row<'a> {
    fn new(key: &'static str, label: &'static str, steps: usize) -> Self {
        Row {
            key,
            label,
            note: String::new(),
            steps,
            run: None,
            times: Vec::new(),
            q_end: None,
            failure: None,
        }
    }

    fn ready(mut self, note: impl Into<String>, run: RunOnce<'a>) -> Self {
        self.note = note.into();
        self.run = Some(run);
        self
    }

    fn failed(mut self, why: String) -> Self {
        self.failure = Some(why);
        self
    }

    /// Runs the row once (unless it failed before), keeping the time when `keep`.
    pub fn once(&mut self, keep: bool) {
        let Some(run) = self.run.as_mut() else {
            return;
        };
        match run() {
            Ok((wall, q)) => {
                if keep {
                    self.times.push(wall);
                    self.q_end = q.or(self.q_end);
                }
            }
            Err(e) => {
                eprintln!("end_to_end: {}: {e}", self.key);
                self.failure = Some(e);
                self.run = None;
            }
        }
    }

    /// The median time, if the row ran and never failed.
    pub fn median(&self) -> Option<f64> {
        (self.failure.is_none() && !self.times.is_empty()).then(|| median(&self.times))
    }
}

fn final_joint_positions(samples: &[Sample]) -> Option<[f64; 3]> {
    samples
        .last()
        .map(|s| [s.plant.q[0], s.plant.q[1], s.plant.q[2]])
}

/// What every row is set up from.
pub struct Bench {
    pub options: Options,
    pub scenario: Scenario,
    pub setup: ClosedLoopSetup,
    pub steps: usize,
    pub h: f64,
    pub e2e: E2e,
    /// Where helper FMUs are built.
    pub work: PathBuf,
}

impl Bench {
    fn python_row(
        &self,
        key: &'static str,
        label: &'static str,
        row: &str,
        extra: &[String],
    ) -> Row<'static> {
        let blank = Row::new(key, label, self.steps);
        match self.e2e.serve(row, self.options.stop_time, extra) {
            Ok((mut server, ready)) => {
                let mut row = blank.ready(ready.note, Box::new(move || server.run_once()));
                row.steps = ready.steps.unwrap_or(self.steps);
                row
            }
            Err(e) => blank.failed(e),
        }
    }

    fn thin_row(
        &self,
        key: &'static str,
        label: &'static str,
        plant: Result<PathBuf, String>,
        controller: Result<PathBuf, String>,
        note: &str,
    ) -> Row<'static> {
        let row = Row::new(key, label, self.steps);
        let loaded = plant
            .and_then(|path| Fmu::load(&path))
            .and_then(|plant| Ok((plant, Fmu::load(&controller?)?)));
        let (plant, controller) = match loaded {
            Ok(units) => units,
            Err(e) => return row.failed(e),
        };
        let (steps, h, stop) = (self.steps, self.h, self.options.stop_time);
        let scenario = self.scenario.clone();
        row.ready(
            note,
            Box::new(move || {
                let mut thin_loop = ThinLoop::new(&plant, &controller, &scenario, stop)?;
                let (result, wall) = timed(|| thin_loop.run(steps, h));
                result?;
                Ok((wall, Some(thin_loop.q())))
            }),
        )
    }

    /// The thin master over the FMI 3.0 FMUs (`target/fmu/fmi3`), with the exchange given.
    fn thin_fmi3_row(
        &self,
        key: &'static str,
        label: &'static str,
        exchange: Exchange,
    ) -> Row<'static> {
        let row = Row::new(key, label, self.steps);
        let subjects = fmi3_subject("fmu_plant", None)
            .and_then(|plant| Ok((plant, fmi3_subject("fmu_controller", None)?)));
        let (plant, controller) = match subjects {
            Ok(subjects) => subjects,
            Err(e) => return row.failed(e),
        };
        let (steps, h, stop) = (self.steps, self.h, self.options.stop_time);
        let scenario = self.scenario.clone();
        let note = match exchange {
            Exchange::EventMode => {
                "fmi3_conformance::Api fn pointers; GetFloat64 3 (9), EnterEventMode, SetFloat64 3 (9), GetFloat64 U, UpdateDiscreteStates, EnterStepMode, SetFloat64 U, 2 DoStep"
            }
            Exchange::StepMode => {
                "the same without Event Mode: 2 DoStep, then GetFloat64 U, GetFloat64 3 (9), SetFloat64 U, SetFloat64 3 (9); U one step late"
            }
        };
        row.ready(
            note,
            Box::new(move || {
                let mut thin_loop =
                    ThinLoopFmi3::new(&plant, &controller, &scenario, stop, exchange)?;
                let (result, wall) = timed(|| thin_loop.run(steps, h));
                result?;
                Ok((wall, Some(thin_loop.q())))
            }),
        )
    }

    /// The compiled master of `system_tests::master` (the `fmi` crate's importer), as it is or
    /// with logging switched off after instantiation (`quiet`: with loggingOn = true the FMUs
    /// would log every call through the crate's logger).
    fn fmi_crate_row(&self, quiet: bool) -> Row<'static> {
        let (key, label) = if quiet {
            (
                "b-fmi-quiet",
                "(b) compiled master (Rust, `fmi` crate), logging off",
            )
        } else {
            ("b-fmi", "(b) compiled master (Rust, `fmi` crate), our FMUs")
        };
        let row = Row::new(key, label, self.steps);
        let units = Unit::load("fmu_plant").and_then(|p| Ok((p, Unit::load("fmu_controller")?)));
        let (plant, controller) = match units {
            Ok(units) => units,
            Err(e) => return row.failed(e),
        };
        let (steps, h, stop) = (self.steps, self.h, self.options.stop_time);
        let scenario = self.scenario.clone();
        let note = if quiet {
            "the same, then fmi2SetDebugLogging(fmi2False, no categories) on both"
        } else {
            "system_tests::master::ClosedLoop (measure, actuate, step_both), as it instantiates"
        };
        row.ready(
            note,
            Box::new(move || {
                let mut master = ClosedLoop::new(&plant, &controller, &scenario, stop)?;
                if quiet {
                    // nCategories = 0: every category off (the runtime still sends errors).
                    for instance in [&mut master.plant, &mut master.controller] {
                        instance
                            .set_debug_logging(false, &[])
                            .map_err(|e| format!("fmi2SetDebugLogging: {e}"))?;
                    }
                }
                let (result, wall) = timed(|| -> Result<(), String> {
                    for k in 0..steps {
                        master.measure()?;
                        master.actuate()?;
                        master.step_both(k as f64 * h, h)?;
                    }
                    master.measure()
                });
                result?;
                Ok((wall, Some(master.latest().0)))
            }),
        )
    }

    /// Every wanted row, set up and ready to run.
    pub fn rows(&self) -> Vec<Row<'static>> {
        let mut rows = Vec::new();
        let wanted = |key: &str| self.options.wanted(key);
        let setup = self.setup;
        let steps = self.steps;
        if wanted("a-sampled") {
            rows.push(
                Row::new("a-sampled", "(a) Rust monolithic loop, sampled", steps).ready(
                    "sampled_step: U held over h, ExactHold adaptation (the FMUs' scheme)",
                    Box::new(move || {
                        let (record, wall) = timed(|| run_sampled(&setup, usize::MAX));
                        match record.failure {
                            Some(f) => Err(f),
                            None => Ok((wall, final_joint_positions(&record.samples))),
                        }
                    }),
                ),
            );
        }
        if wanted("a-continuous") {
            let interval = setup.stop_time / 10.0;
            let settings = continuous_settings();
            rows.push(
                Row::new(
                    "a-continuous",
                    "(a) Rust monolithic loop, continuous",
                    steps,
                )
                .ready(
                    format!(
                        "one ODE (plant + adaptation), DP5(4) rtol {:e} atol {:e}; per 1e-4 s",
                        settings.rtol, settings.atol
                    ),
                    Box::new(move || {
                        let (record, wall) = timed(|| run_continuous(&setup, interval, &settings));
                        match record.failure {
                            Some(f) => Err(f),
                            None => Ok((wall, final_joint_positions(&record.samples))),
                        }
                    }),
                ),
            );
        }
        if wanted("b-thin") {
            rows.push(self.thin_row(
                "b-thin",
                "(b) compiled master (Rust, thin importer), our FMUs",
                packaged_fmu("fmu_plant"),
                packaged_fmu("fmu_controller"),
                "fmi2_conformance::Api fn pointers; GetReal 9, SetReal 9, GetReal 3, SetReal 3, 2 DoStep",
            ));
        }
        if wanted("b-thin-fmi3-event") {
            rows.push(self.thin_fmi3_row(
                "b-thin-fmi3-event",
                "(b) compiled master (Rust, thin importer), our FMI 3.0 FMUs, Event Mode",
                Exchange::EventMode,
            ));
        }
        if wanted("b-thin-fmi3-step") {
            rows.push(self.thin_fmi3_row(
                "b-thin-fmi3-step",
                "(b) compiled master (Rust, thin importer), our FMI 3.0 FMUs, Step Mode (Jacobi)",
                Exchange::StepMode,
            ));
        }
        if wanted("b-fmi") {
            rows.push(self.fmi_crate_row(false));
            rows.push(self.fmi_crate_row(true));
        }
        // An experiment hook: the thin master over FMUs packaged elsewhere (e.g. a branch with a
        // runtime change; `:`-separated folders), measured in the same interleaved rounds.
        if let Some(dirs) = std::env::var_os("FMU_BENCHES_ALT_FMU_DIR") {
            for dir in std::env::split_paths(&dirs) {
                // Rows live for the whole run: leaking their labels is fine.
                let key: &'static str =
                    Box::leak(format!("b-alt:{}", dir.display()).into_boxed_str());
                let label: &'static str = Box::leak(
                    format!("(b) compiled master (thin), FMUs of {}", dir.display())
                        .into_boxed_str(),
                );
                rows.push(self.thin_row(
                    key,
                    label,
                    Ok(dir.join("fmu_plant.fmu")),
                    Ok(dir.join("fmu_controller.fmu")),
                    "experiment: FMUs packaged from a modified tree (FMU_BENCHES_ALT_FMU_DIR)",
                ));
            }
        }
        let mocks = if ["b-c", "c-floor"].iter().any(|k| wanted(k)) {
            Some(Mocks::build(&self.e2e, &self.work.join("mocks")))
        } else {
            None
        };
        let mock = |pick: fn(&Mocks) -> &PathBuf| -> Result<PathBuf, String> {
            match &mocks {
                Some(Ok(m)) => Ok(pick(m).clone()),
                Some(Err(e)) => Err(e.clone()),
                None => Err("not built".to_owned()),
            }
        };
        if wanted("b-c") {
            rows.push(self.thin_row(
                "b-c",
                "(b) compiled master, hand-written C FMUs (reference)",
                mock(|m| &m.model_plant),
                mock(|m| &m.model_controller),
                "tests/python/mocks (model): RK4 1e-5 s sub-steps, exact-hold adaptation, gcc -O2",
            ));
        }
        let pythonfmu = if wanted("e-") {
            Some(pythonfmu_controller(&self.e2e, &self.work))
        } else {
            None
        };
        if wanted("e-compiled") {
            let controller = pythonfmu
                .clone()
                .unwrap_or_else(|| Err("not built".to_owned()));
            rows.push(self.thin_row(
                "e-compiled",
                "(e) compiled master, pythonfmu controller",
                packaged_fmu("fmu_plant"),
                controller,
                "our plant + PyController.fmu (pythonfmu), embedded CPython",
            ));
        }
        let python_rows: [(&'static str, &'static str, &'static str); 9] = [
            (
                "c-driver",
                "fmpy-driver",
                "(c) our fmpy driver (cosim), no recording",
            ),
            (
                "c-recording",
                "fmpy-driver-recording",
                "(c) our fmpy driver, default recording",
            ),
            ("c-bare", "fmpy-bare", "(c) bare fmpy/ctypes loop, our FMUs"),
            (
                "c-floor-driver",
                "fmpy-floor-driver",
                "(c) floor: our driver, do-nothing FMUs",
            ),
            (
                "c-floor-bare",
                "fmpy-floor-bare",
                "(c) floor: bare loop, do-nothing FMUs",
            ),
            ("d-libcosim", "libcosim", "(d) libcosim (libcosimpy)"),
            ("d-ecos", "ecos", "(d) Ecos (ecospy)"),
            (
                "d-container",
                "container",
                "(d) FMU container (fmu_manipulation_toolbox) in fmpy",
            ),
            ("f-numba", "numba", "(f) numba sampled loop"),
        ];
        for (key, row, label) in python_rows {
            if !wanted(key) {
                continue;
            }
            let mut extra = Vec::new();
            if row.starts_with("fmpy-floor") {
                match (mock(|m| &m.trivial_plant), mock(|m| &m.trivial_controller)) {
                    (Ok(plant), Ok(controller)) => {
                        extra.push("--mock-plant".to_owned());
                        extra.push(plant.to_string_lossy().into_owned());
                        extra.push("--mock-controller".to_owned());
                        extra.push(controller.to_string_lossy().into_owned());
                    }
                    (Err(e), _) | (_, Err(e)) => {
                        rows.push(Row::new(key, label, steps).failed(e));
                        continue;
                    }
                }
            }
            rows.push(self.python_row(key, label, row, &extra));
        }
        if wanted("e-fmpy") {
            let label = "(e) fmpy bare loop, pythonfmu controller";
            match pythonfmu.unwrap_or_else(|| Err("not built".to_owned())) {
                Ok(controller) => {
                    let extra = [
                        "--controller".to_owned(),
                        controller.to_string_lossy().into_owned(),
                    ];
                    let mut row = self.python_row("e-fmpy", label, "pythonfmu-fmpy", &extra);
                    row.note = format!("our plant + PyController.fmu; {}", row.note);
                    rows.push(row);
                }
                Err(e) => rows.push(Row::new("e-fmpy", label, steps).failed(e)),
            }
        }
        rows
    }
}
