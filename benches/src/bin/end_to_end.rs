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
//! The Python rows run `benches/python/e2e.py` (with `.venv/bin/python`), one process per row;
//! a row whose master is not installed or fails prints why in its note instead of a time.

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use fmu_benches::fmi::{preload_global, Fmu};
use fmu_benches::{median, packaged_fmu, repeat, repo_root, step_count, timed, ThinLoop};
use system_tests::closed_loop::{
    continuous_settings, run_continuous, run_sampled, ClosedLoopSetup,
};
use system_tests::master::{ClosedLoop, Unit};
use system_tests::scenario::Scenario;

struct Options {
    runs: usize,
    warmup: usize,
    stop_time: f64,
    smoke: bool,
    only: Option<Vec<String>>,
    markdown: bool,
}

fn options() -> Result<Options, String> {
    let mut o = Options {
        runs: 5,
        warmup: 1,
        stop_time: 10.0,
        smoke: false,
        only: None,
        markdown: false,
    };
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        let mut value = || args.next().ok_or_else(|| format!("{arg} needs a value"));
        match arg.as_str() {
            "--runs" => o.runs = value()?.parse().map_err(|e| format!("--runs: {e}"))?,
            "--warmup" => o.warmup = value()?.parse().map_err(|e| format!("--warmup: {e}"))?,
            "--stop-time" => {
                o.stop_time = value()?.parse().map_err(|e| format!("--stop-time: {e}"))?
            }
            "--only" => o.only = Some(value()?.split(',').map(str::to_owned).collect()),
            "--smoke" => o.smoke = true,
            "--markdown" => o.markdown = true,
            other => return Err(format!("unknown argument `{other}` (see the doc comment)")),
        }
    }
    if o.smoke {
        o.runs = 1;
        o.warmup = 0;
        o.stop_time = 0.05;
    }
    if o.runs == 0 {
        return Err("--runs must be at least 1".to_owned());
    }
    Ok(o)
}

/// One row of the table.
struct Row {
    key: &'static str,
    label: String,
    result: Result<Measured, String>,
}

struct Measured {
    times: Vec<f64>,
    steps: usize,
    q_end: Option<[f64; 3]>,
    note: String,
}

impl Measured {
    fn median(&self) -> f64 {
        median(&self.times)
    }
    fn us_per_step(&self) -> f64 {
        self.median() / self.steps as f64 * 1e6
    }
}

struct Bench {
    o: Options,
    scenario: Scenario,
    setup: ClosedLoopSetup,
    steps: usize,
    h: f64,
    python: PathBuf,
    work: PathBuf,
    rows: Vec<Row>,
}

fn q_of(samples: &[system_tests::closed_loop::Sample]) -> Option<[f64; 3]> {
    samples
        .last()
        .map(|s| [s.plant.q[0], s.plant.q[1], s.plant.q[2]])
}

impl Bench {
    fn wanted(&self, key: &str) -> bool {
        self.o
            .only
            .as_ref()
            .is_none_or(|keys| keys.iter().any(|k| key.starts_with(k.as_str())))
    }

    fn push(&mut self, key: &'static str, label: &str, result: Result<Measured, String>) {
        match &result {
            Ok(m) => eprintln!(
                "end_to_end: {key}: median {:.4} s ({:.3} us/step)",
                m.median(),
                m.us_per_step()
            ),
            Err(e) => eprintln!("end_to_end: {key}: not measured: {e}"),
        }
        self.rows.push(Row {
            key,
            label: label.to_owned(),
            result,
        });
    }

    // ---- (a) the monolithic loop -----------------------------------------------------------

    fn monolithic(&mut self) {
        let setup = self.setup;
        if self.wanted("a-sampled") {
            let mut q_end = None;
            let times = repeat(self.o.warmup, self.o.runs, || {
                let (record, wall) = timed(|| run_sampled(&setup, usize::MAX));
                if let Some(f) = record.failure {
                    return Err(f);
                }
                q_end = q_of(&record.samples);
                Ok(wall)
            });
            let r = times.map(|times| Measured {
                times,
                steps: self.steps,
                q_end,
                note: "sampled_step: U held over h, ExactHold adaptation (the FMUs' scheme)"
                    .to_owned(),
            });
            self.push("a-sampled", "(a) Rust monolithic loop, sampled", r);
        }
        if self.wanted("a-continuous") {
            let interval = setup.stop_time / 10.0;
            let settings = continuous_settings();
            let mut q_end = None;
            let times = repeat(self.o.warmup, self.o.runs, || {
                let (record, wall) = timed(|| run_continuous(&setup, interval, &settings));
                if let Some(f) = record.failure {
                    return Err(f);
                }
                q_end = q_of(&record.samples);
                Ok(wall)
            });
            let r = times.map(|times| Measured {
                times,
                steps: self.steps,
                q_end,
                note: format!(
                    "one ODE (plant + adaptation), DP5(4) rtol {:e} atol {:e}; per 1e-4 s",
                    settings.rtol, settings.atol
                ),
            });
            self.push("a-continuous", "(a) Rust monolithic loop, continuous", r);
        }
    }

    // ---- (b) compiled masters ----------------------------------------------------------------

    fn thin(&self, plant: &Path, controller: &Path) -> Result<Measured, String> {
        let p = Fmu::load(plant)?;
        let c = Fmu::load(controller)?;
        let mut q_end = None;
        let (steps, h, stop) = (self.steps, self.h, self.o.stop_time);
        let times = repeat(self.o.warmup, self.o.runs, || {
            let mut lp = ThinLoop::new(&p, &c, &self.scenario, stop)?;
            let (result, wall) = timed(|| lp.run(steps, h));
            result?;
            q_end = Some(lp.q());
            Ok(wall)
        })?;
        Ok(Measured {
            times,
            steps,
            q_end,
            note: String::new(),
        })
    }

    fn compiled(&mut self) {
        let ours = packaged_fmu("fmu_plant").and_then(|p| Ok((p, packaged_fmu("fmu_controller")?)));
        if self.wanted("b-thin") {
            let r = ours.clone().and_then(|(p, c)| self.thin(&p, &c)).map(|mut m| {
                m.note = "libloading, fn pointers; GetReal 9, SetReal 9, GetReal 3, SetReal 3, 2 DoStep"
                    .to_owned();
                m
            });
            self.push(
                "b-thin",
                "(b) compiled master (Rust, thin importer), our FMUs",
                r,
            );
        }
        if self.wanted("b-fmi") {
            let r = ours.clone().and_then(|_| self.fmi_crate());
            self.push(
                "b-fmi",
                "(b) compiled master (Rust, `fmi` crate), our FMUs",
                r,
            );
        }
        if self.wanted("b-c") {
            let r = self.mocks().and_then(|m| {
                let mut r = self.thin(&m.model_plant, &m.model_controller)?;
                r.note = "cosim/mock_model.c: RK4 1e-5 s sub-steps, Euler adaptation, gcc -O2"
                    .to_owned();
                Ok(r)
            });
            self.push(
                "b-c",
                "(b) compiled master, hand-written C FMUs (reference)",
                r,
            );
        }
        if self.wanted("e-compiled") {
            let r = ours.and_then(|(p, _)| {
                let py = self.pythonfmu()?;
                let mut r = self.thin(&p, &py)?;
                r.note = "our plant + PyController.fmu (pythonfmu), embedded CPython".to_owned();
                Ok(r)
            });
            self.push("e-compiled", "(e) compiled master, pythonfmu controller", r);
        }
    }

    fn fmi_crate(&self) -> Result<Measured, String> {
        let plant = Unit::load("fmu_plant")?;
        let controller = Unit::load("fmu_controller")?;
        let mut q_end = None;
        let (steps, h, stop) = (self.steps, self.h, self.o.stop_time);
        let times = repeat(self.o.warmup, self.o.runs, || {
            let mut lp = ClosedLoop::new(&plant, &controller, &self.scenario, stop)?;
            let (result, wall) = timed(|| -> Result<(), String> {
                for k in 0..steps {
                    lp.measure()?;
                    lp.actuate()?;
                    lp.step_both(k as f64 * h, h)?;
                }
                lp.measure()
            });
            result?;
            q_end = Some(lp.latest().0);
            Ok(wall)
        })?;
        Ok(Measured {
            times,
            steps,
            q_end,
            note: "system_tests::master::ClosedLoop (measure, actuate, step_both)".to_owned(),
        })
    }

    // ---- helpers built on demand ---------------------------------------------------------------

    fn python_json(&self, args: &[&str]) -> Result<serde_json::Value, String> {
        if !self.python.exists() {
            return Err(format!(
                "{} missing: run `bash scripts/setup.sh`",
                self.python.display()
            ));
        }
        let script = repo_root().join("benches/python/e2e.py");
        let output = Command::new(&self.python)
            .arg(&script)
            .args(args)
            .current_dir(repo_root())
            .output()
            .map_err(|e| format!("{}: {e}", self.python.display()))?;
        let stdout = String::from_utf8_lossy(&output.stdout);
        let last = stdout.lines().rev().find(|l| l.starts_with('{'));
        let value: serde_json::Value = match last {
            Some(line) => serde_json::from_str(line).map_err(|e| format!("e2e.py output: {e}"))?,
            None => {
                let stderr = String::from_utf8_lossy(&output.stderr);
                let tail: Vec<&str> = stderr.lines().rev().take(5).collect();
                return Err(format!(
                    "e2e.py {} printed no result; stderr: {}",
                    args.join(" "),
                    tail.into_iter().rev().collect::<Vec<_>>().join(" | ")
                ));
            }
        };
        if let Some(skip) = value.get("skip").and_then(|s| s.as_str()) {
            return Err(skip.to_owned());
        }
        Ok(value)
    }

    fn mocks(&self) -> Result<Mocks, String> {
        let dir = self.work.join("mocks");
        let v = self.python_json(&["build-mocks", &dir.to_string_lossy()])?;
        let path = |flavour: &str, i: usize| -> Result<PathBuf, String> {
            v[flavour][i]
                .as_str()
                .map(|p| repo_root().join(p))
                .ok_or_else(|| format!("build-mocks: no {flavour} path"))
        };
        Ok(Mocks {
            trivial_plant: path("trivial", 0)?,
            trivial_controller: path("trivial", 1)?,
            model_plant: path("model", 0)?,
            model_controller: path("model", 1)?,
        })
    }

    fn pythonfmu(&self) -> Result<PathBuf, String> {
        let v = self.python_json(&["build-pythonfmu", &self.work.to_string_lossy()])?;
        let fmu = v["fmu"]
            .as_str()
            .map(|p| repo_root().join(p))
            .ok_or("build-pythonfmu: no path")?;
        // The pythonfmu export library expects libpython's symbols in the process, and an
        // interpreter that finds its standard library.
        let info = self.python_json(&["python-info"])?;
        let libpython = info["libpython"].as_str().unwrap_or_default();
        if libpython.is_empty() || info["shared"].as_bool() != Some(true) {
            return Err("this Python has no shared libpython to embed".to_owned());
        }
        preload_global(Path::new(libpython))?;
        if let Some(home) = info["home"].as_str() {
            std::env::set_var("PYTHONHOME", home);
        }
        Ok(fmu)
    }

    // ---- (c) (d) (e) (f): Python rows ----------------------------------------------------------

    fn python_row(&self, row: &str, extra: &[String]) -> Result<Measured, String> {
        let stop = self.o.stop_time.to_string();
        let runs = self.o.runs.to_string();
        let warmup = self.o.warmup.to_string();
        let mut args = vec![
            row,
            "--stop-time",
            stop.as_str(),
            "--runs",
            runs.as_str(),
            "--warmup",
            warmup.as_str(),
        ];
        args.extend(extra.iter().map(String::as_str));
        let v = self.python_json(&args)?;
        let times: Vec<f64> = v["times"]
            .as_array()
            .map(|a| a.iter().filter_map(|x| x.as_f64()).collect())
            .unwrap_or_default();
        if times.is_empty() {
            return Err(format!("{row}: no times"));
        }
        let q: Vec<f64> = v["q_end"]
            .as_array()
            .map(|a| a.iter().filter_map(|x| x.as_f64()).collect())
            .unwrap_or_default();
        Ok(Measured {
            times,
            steps: v["steps"].as_u64().unwrap_or(self.steps as u64) as usize,
            q_end: (q.len() == 3).then(|| [q[0], q[1], q[2]]),
            note: v["note"].as_str().unwrap_or_default().to_owned(),
        })
    }

    fn python(&mut self) {
        let python_rows: [(&'static str, &str, &str); 9] = [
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
        let mut mocks = None;
        for (key, row, label) in python_rows {
            if !self.wanted(key) {
                continue;
            }
            let mut extra = Vec::new();
            if row.starts_with("fmpy-floor") {
                if mocks.is_none() {
                    mocks = Some(self.mocks());
                }
                match &mocks {
                    Some(Ok(m)) => {
                        extra.push("--mock-plant".to_owned());
                        extra.push(m.trivial_plant.to_string_lossy().into_owned());
                        extra.push("--mock-controller".to_owned());
                        extra.push(m.trivial_controller.to_string_lossy().into_owned());
                    }
                    Some(Err(e)) => {
                        let e = e.clone();
                        self.push(key, label, Err(e));
                        continue;
                    }
                    None => {}
                }
            }
            let r = self.python_row(row, &extra);
            self.push(key, label, r);
        }
        if self.wanted("e-fmpy") {
            let r = self.pythonfmu().and_then(|py| {
                self.python_row(
                    "pythonfmu-fmpy",
                    &["--controller".to_owned(), py.to_string_lossy().into_owned()],
                )
            });
            let r = r.map(|mut m| {
                m.note = format!("our plant + PyController.fmu; {}", m.note);
                m
            });
            self.push("e-fmpy", "(e) fmpy bare loop, pythonfmu controller", r);
        }
    }

    // ---- the table -----------------------------------------------------------------------------

    fn print(&self) {
        let reference = self
            .rows
            .iter()
            .find(|r| r.key == "a-sampled")
            .and_then(|r| r.result.as_ref().ok());
        let ref_median = reference.map(Measured::median);
        let ref_q = reference.and_then(|m| m.q_end);
        println!(
            "case 1: {} s at h = {} s ({} communication steps); median of {} run(s) after {} warm-up",
            self.o.stop_time, self.h, self.steps, self.o.runs, self.o.warmup
        );
        let header = [
            "row",
            "wall [s]",
            "us/step",
            "x (a) sampled",
            "|dq(T)|",
            "note",
        ];
        let mut lines = Vec::new();
        for row in &self.rows {
            match &row.result {
                Ok(m) => {
                    let ratio =
                        ref_median.map_or("-".to_owned(), |r| format!("{:.2}", m.median() / r));
                    let dq = match (m.q_end, ref_q) {
                        (Some(q), Some(r)) => {
                            let d = (0..3).map(|i| (q[i] - r[i]).abs()).fold(0.0, f64::max);
                            format!("{d:.1e}")
                        }
                        _ => "-".to_owned(),
                    };
                    lines.push([
                        row.label.clone(),
                        format!("{:.4}", m.median()),
                        format!("{:.3}", m.us_per_step()),
                        ratio,
                        dq,
                        format!(
                            "{} (min {:.4}, max {:.4})",
                            m.note,
                            m.times.iter().copied().fold(f64::INFINITY, f64::min),
                            m.times.iter().copied().fold(0.0, f64::max)
                        ),
                    ]);
                }
                Err(e) => lines.push([
                    row.label.clone(),
                    "-".to_owned(),
                    "-".to_owned(),
                    "-".to_owned(),
                    "-".to_owned(),
                    format!("not measured: {e}"),
                ]),
            }
        }
        if self.o.markdown {
            println!("| {} |", header.join(" | "));
            println!("|{}", " --- |".repeat(header.len()));
            for l in &lines {
                println!("| {} |", l.join(" | "));
            }
            return;
        }
        let widths: Vec<usize> = (0..5)
            .map(|i| {
                lines
                    .iter()
                    .map(|l| l[i].chars().count())
                    .chain([header[i].len()])
                    .max()
                    .unwrap_or(0)
            })
            .collect();
        let fmt = |cells: &[String]| {
            let mut s = String::new();
            for (i, c) in cells.iter().enumerate() {
                if i < 5 {
                    let pad = widths[i].saturating_sub(c.chars().count());
                    if i == 0 {
                        s.push_str(c);
                        s.push_str(&" ".repeat(pad));
                    } else {
                        s.push_str(&" ".repeat(pad));
                        s.push_str(c);
                    }
                    s.push_str("  ");
                } else {
                    s.push_str(c);
                }
            }
            s
        };
        println!("{}", fmt(&header.map(str::to_owned)));
        for l in &lines {
            println!("{}", fmt(l));
        }
    }
}

struct Mocks {
    trivial_plant: PathBuf,
    trivial_controller: PathBuf,
    model_plant: PathBuf,
    model_controller: PathBuf,
}

fn run() -> Result<bool, String> {
    let o = options()?;
    let mut scenario = Scenario::builtin("case1")?;
    scenario.stop_time = o.stop_time;
    let setup = ClosedLoopSetup::from_scenario(&scenario)?;
    let h = setup.step_size;
    let steps = step_count(o.stop_time, h);
    let work = repo_root().join("target/fmu_benches");
    std::fs::create_dir_all(&work).map_err(|e| format!("{}: {e}", work.display()))?;
    let mut bench = Bench {
        o,
        scenario,
        setup,
        steps,
        h,
        python: repo_root().join(".venv/bin/python"),
        work,
        rows: Vec::new(),
    };
    bench.monolithic();
    bench.compiled();
    bench.python();
    bench.print();
    // The smoke run fails when one of the project's own rows did not run.
    let own = [
        "a-sampled",
        "a-continuous",
        "b-thin",
        "b-fmi",
        "c-driver",
        "f-numba",
    ];
    let failed: Vec<&str> = bench
        .rows
        .iter()
        .filter(|r| own.contains(&r.key) && r.result.is_err())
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
