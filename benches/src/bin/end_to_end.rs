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

use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, ChildStdout, Command, ExitCode, Stdio};

use fmi::fmi2::instance::Common;
use fmu_benches::fmi::{preload_global, Fmu};
use fmu_benches::{median, packaged_fmu, repo_root, step_count, timed, ThinLoop};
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

/// One run of a row: its timed seconds and q at the stop time.
type Outcome = Result<(f64, Option<[f64; 3]>), String>;
type RunOnce<'a> = Box<dyn FnMut() -> Outcome + 'a>;

/// A row: how to run it once, and what it measured.
struct Row<'a> {
    key: &'static str,
    label: &'static str,
    note: String,
    steps: usize,
    run: Option<RunOnce<'a>>,
    times: Vec<f64>,
    q_end: Option<[f64; 3]>,
    failure: Option<String>,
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

    fn once(&mut self, keep: bool) {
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

    fn median(&self) -> Option<f64> {
        (self.failure.is_none() && !self.times.is_empty()).then(|| median(&self.times))
    }
}

/// A Python row served by `e2e.py ROW --serve`.
struct PyServer {
    child: Child,
    stdin: ChildStdin,
    stdout: BufReader<ChildStdout>,
}

impl PyServer {
    fn read(&mut self) -> Result<serde_json::Value, String> {
        let mut line = String::new();
        loop {
            line.clear();
            let n = self
                .stdout
                .read_line(&mut line)
                .map_err(|e| format!("reading e2e.py: {e}"))?;
            if n == 0 {
                return Err("e2e.py exited (its stderr above says why)".to_owned());
            }
            if line.trim_start().starts_with('{') {
                break;
            }
        }
        let value: serde_json::Value =
            serde_json::from_str(line.trim()).map_err(|e| format!("e2e.py output: {e}"))?;
        if let Some(skip) = value.get("skip").and_then(|s| s.as_str()) {
            return Err(skip.to_owned());
        }
        Ok(value)
    }

    fn run_once(&mut self) -> Outcome {
        writeln!(self.stdin, "run").map_err(|e| format!("e2e.py: {e}"))?;
        self.stdin.flush().map_err(|e| format!("e2e.py: {e}"))?;
        let v = self.read()?;
        let wall = v["time"].as_f64().ok_or("e2e.py: no time")?;
        Ok((wall, q3(&v["q_end"])))
    }
}

impl Drop for PyServer {
    fn drop(&mut self) {
        let _ = writeln!(self.stdin, "quit");
        let _ = self.child.wait();
    }
}

fn q3(v: &serde_json::Value) -> Option<[f64; 3]> {
    let q: Vec<f64> = v.as_array()?.iter().filter_map(|x| x.as_f64()).collect();
    (q.len() == 3).then(|| [q[0], q[1], q[2]])
}

fn q_of(samples: &[system_tests::closed_loop::Sample]) -> Option<[f64; 3]> {
    samples
        .last()
        .map(|s| [s.plant.q[0], s.plant.q[1], s.plant.q[2]])
}

struct Mocks {
    trivial_plant: PathBuf,
    trivial_controller: PathBuf,
    model_plant: PathBuf,
    model_controller: PathBuf,
}

struct Bench {
    o: Options,
    scenario: Scenario,
    setup: ClosedLoopSetup,
    steps: usize,
    h: f64,
    python: PathBuf,
    work: PathBuf,
}

impl Bench {
    fn wanted(&self, key: &str) -> bool {
        self.o
            .only
            .as_ref()
            .is_none_or(|keys| keys.iter().any(|k| key.starts_with(k.as_str())))
    }

    /// Runs a helper of e2e.py (build-mocks, build-pythonfmu, python-info).
    fn python_json(&self, args: &[&str]) -> Result<serde_json::Value, String> {
        if !self.python.exists() {
            return Err(format!(
                "{} missing: run `bash scripts/setup.sh`",
                self.python.display()
            ));
        }
        let output = Command::new(&self.python)
            .arg(repo_root().join("benches/python/e2e.py"))
            .args(args)
            .current_dir(repo_root())
            .output()
            .map_err(|e| format!("{}: {e}", self.python.display()))?;
        let stdout = String::from_utf8_lossy(&output.stdout);
        let Some(line) = stdout.lines().rev().find(|l| l.starts_with('{')) else {
            let stderr = String::from_utf8_lossy(&output.stderr);
            let tail: Vec<&str> = stderr.lines().rev().take(5).collect();
            return Err(format!(
                "e2e.py {} printed no result; stderr: {}",
                args.join(" "),
                tail.into_iter().rev().collect::<Vec<_>>().join(" | ")
            ));
        };
        let value: serde_json::Value =
            serde_json::from_str(line).map_err(|e| format!("e2e.py output: {e}"))?;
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

    /// Builds PyController.fmu, and makes the process ready to embed CPython for it (the
    /// pythonfmu export library expects libpython's symbols in the process).
    fn pythonfmu(&self) -> Result<PathBuf, String> {
        let v = self.python_json(&["build-pythonfmu", &self.work.to_string_lossy()])?;
        let fmu = v["fmu"]
            .as_str()
            .map(|p| repo_root().join(p))
            .ok_or("build-pythonfmu: no path")?;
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

    fn serve(&self, row: &str, extra: &[String]) -> Result<(PyServer, usize, String), String> {
        if !self.python.exists() {
            return Err(format!(
                "{} missing: run `bash scripts/setup.sh`",
                self.python.display()
            ));
        }
        let mut child = Command::new(&self.python)
            .arg(repo_root().join("benches/python/e2e.py"))
            .arg(row)
            .args(["--serve", "--stop-time", &self.o.stop_time.to_string()])
            .args(extra)
            .current_dir(repo_root())
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .spawn()
            .map_err(|e| format!("{}: {e}", self.python.display()))?;
        let stdin = child.stdin.take().ok_or("no stdin")?;
        let stdout = BufReader::new(child.stdout.take().ok_or("no stdout")?);
        let mut server = PyServer {
            child,
            stdin,
            stdout,
        };
        let ready = server.read()?;
        let steps = ready["steps"].as_u64().unwrap_or(self.steps as u64) as usize;
        let note = ready["note"].as_str().unwrap_or_default().to_owned();
        Ok((server, steps, note))
    }

    fn python_row(
        &self,
        key: &'static str,
        label: &'static str,
        row: &str,
        extra: &[String],
    ) -> Row<'static> {
        let r = Row::new(key, label, self.steps);
        match self.serve(row, extra) {
            Ok((mut server, steps, note)) => {
                let mut r = r.ready(note, Box::new(move || server.run_once()));
                r.steps = steps;
                r
            }
            Err(e) => r.failed(e),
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
        let r = Row::new(key, label, self.steps);
        let loaded = plant
            .and_then(|p| Fmu::load(&p))
            .and_then(|p| Ok((p, Fmu::load(&controller?)?)));
        let (p, c) = match loaded {
            Ok(units) => units,
            Err(e) => return r.failed(e),
        };
        let (steps, h, stop) = (self.steps, self.h, self.o.stop_time);
        let scenario = self.scenario.clone();
        r.ready(
            note,
            Box::new(move || {
                let mut lp = ThinLoop::new(&p, &c, &scenario, stop)?;
                let (result, wall) = timed(|| lp.run(steps, h));
                result?;
                Ok((wall, Some(lp.q())))
            }),
        )
    }

    /// The compiled master of `system_tests::master` (the `fmi` crate's importer), as it is or
    /// with logging switched off after instantiation (`quiet`: with loggingOn = true the FMUs
    /// log every call through the crate's logger, 1.6 µs per step before 4a7aa9b).
    fn fmi_crate_row(&self, quiet: bool) -> Row<'static> {
        let (key, label) = if quiet {
            (
                "b-fmi-quiet",
                "(b) compiled master (Rust, `fmi` crate), logging off",
            )
        } else {
            ("b-fmi", "(b) compiled master (Rust, `fmi` crate), our FMUs")
        };
        let r = Row::new(key, label, self.steps);
        let units = Unit::load("fmu_plant").and_then(|p| Ok((p, Unit::load("fmu_controller")?)));
        let (plant, controller) = match units {
            Ok(units) => units,
            Err(e) => return r.failed(e),
        };
        let (steps, h, stop) = (self.steps, self.h, self.o.stop_time);
        let scenario = self.scenario.clone();
        let note = if quiet {
            "the same, then fmi2SetDebugLogging(fmi2False, no categories) on both"
        } else {
            "system_tests::master::ClosedLoop (measure, actuate, step_both), as it instantiates"
        };
        r.ready(
            note,
            Box::new(move || {
                let mut lp = ClosedLoop::new(&plant, &controller, &scenario, stop)?;
                if quiet {
                    // nCategories = 0: every category off (the runtime still sends errors).
                    for instance in [&mut lp.plant, &mut lp.controller] {
                        instance
                            .set_debug_logging(false, &[])
                            .map_err(|e| format!("fmi2SetDebugLogging: {e}"))?;
                    }
                }
                let (result, wall) = timed(|| -> Result<(), String> {
                    for k in 0..steps {
                        lp.measure()?;
                        lp.actuate()?;
                        lp.step_both(k as f64 * h, h)?;
                    }
                    lp.measure()
                });
                result?;
                Ok((wall, Some(lp.latest().0)))
            }),
        )
    }

    /// Every wanted row, set up and ready to run.
    fn rows(&self) -> Vec<Row<'static>> {
        let mut rows = Vec::new();
        let setup = self.setup;
        let steps = self.steps;
        if self.wanted("a-sampled") {
            rows.push(
                Row::new("a-sampled", "(a) Rust monolithic loop, sampled", steps).ready(
                    "sampled_step: U held over h, ExactHold adaptation (the FMUs' scheme)",
                    Box::new(move || {
                        let (record, wall) = timed(|| run_sampled(&setup, usize::MAX));
                        match record.failure {
                            Some(f) => Err(f),
                            None => Ok((wall, q_of(&record.samples))),
                        }
                    }),
                ),
            );
        }
        if self.wanted("a-continuous") {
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
                            None => Ok((wall, q_of(&record.samples))),
                        }
                    }),
                ),
            );
        }
        if self.wanted("b-thin") {
            rows.push(self.thin_row(
                "b-thin",
                "(b) compiled master (Rust, thin importer), our FMUs",
                packaged_fmu("fmu_plant"),
                packaged_fmu("fmu_controller"),
                "fmi2_conformance::Api fn pointers; GetReal 9, SetReal 9, GetReal 3, SetReal 3, 2 DoStep",
            ));
        }
        if self.wanted("b-fmi") {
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
        let mocks = if ["b-c", "c-floor"].iter().any(|k| self.wanted(k)) {
            Some(self.mocks())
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
        if self.wanted("b-c") {
            rows.push(self.thin_row(
                "b-c",
                "(b) compiled master, hand-written C FMUs (reference)",
                mock(|m| &m.model_plant),
                mock(|m| &m.model_controller),
                "cosim/mock_model.c: RK4 1e-5 s sub-steps, Euler adaptation, gcc -O2",
            ));
        }
        let pythonfmu = if self.wanted("e-") {
            Some(self.pythonfmu())
        } else {
            None
        };
        if self.wanted("e-compiled") {
            let py = pythonfmu
                .clone()
                .unwrap_or_else(|| Err("not built".to_owned()));
            rows.push(self.thin_row(
                "e-compiled",
                "(e) compiled master, pythonfmu controller",
                packaged_fmu("fmu_plant"),
                py,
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
            if !self.wanted(key) {
                continue;
            }
            let mut extra = Vec::new();
            if row.starts_with("fmpy-floor") {
                match (mock(|m| &m.trivial_plant), mock(|m| &m.trivial_controller)) {
                    (Ok(p), Ok(c)) => {
                        extra.push("--mock-plant".to_owned());
                        extra.push(p.to_string_lossy().into_owned());
                        extra.push("--mock-controller".to_owned());
                        extra.push(c.to_string_lossy().into_owned());
                    }
                    (Err(e), _) | (_, Err(e)) => {
                        rows.push(Row::new(key, label, steps).failed(e));
                        continue;
                    }
                }
            }
            rows.push(self.python_row(key, label, row, &extra));
        }
        if self.wanted("e-fmpy") {
            let label = "(e) fmpy bare loop, pythonfmu controller";
            match pythonfmu.unwrap_or_else(|| Err("not built".to_owned())) {
                Ok(py) => {
                    let extra = ["--controller".to_owned(), py.to_string_lossy().into_owned()];
                    let mut r = self.python_row("e-fmpy", label, "pythonfmu-fmpy", &extra);
                    r.note = format!("our plant + PyController.fmu; {}", r.note);
                    rows.push(r);
                }
                Err(e) => rows.push(Row::new("e-fmpy", label, steps).failed(e)),
            }
        }
        rows
    }
}

fn print(o: &Options, h: f64, steps: usize, rows: &[Row<'_>]) {
    let reference = rows.iter().find(|r| r.key == "a-sampled");
    let ref_median = reference.and_then(Row::median);
    let ref_q = reference.and_then(|r| r.q_end);
    println!(
        "case 1: {} s at h = {} s ({} communication steps); median of {} interleaved run(s) after {} warm-up round(s)",
        o.stop_time, h, steps, o.runs, o.warmup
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
    for row in rows {
        match row.median() {
            Some(m) => {
                let ratio = ref_median.map_or("-".to_owned(), |r| format!("{:.2}", m / r));
                let dq = match (row.q_end, ref_q) {
                    (Some(q), Some(r)) => {
                        let d = (0..3).map(|i| (q[i] - r[i]).abs()).fold(0.0, f64::max);
                        format!("{d:.1e}")
                    }
                    _ => "-".to_owned(),
                };
                let min = row.times.iter().copied().fold(f64::INFINITY, f64::min);
                let max = row.times.iter().copied().fold(0.0, f64::max);
                lines.push([
                    row.label.to_owned(),
                    format!("{m:.4}"),
                    format!("{:.3}", m / row.steps as f64 * 1e6),
                    ratio,
                    dq,
                    format!("{} (min {min:.4}, max {max:.4})", row.note),
                ]);
            }
            None => lines.push([
                row.label.to_owned(),
                "-".to_owned(),
                "-".to_owned(),
                "-".to_owned(),
                "-".to_owned(),
                format!(
                    "not measured: {}",
                    row.failure.as_deref().unwrap_or("no run")
                ),
            ]),
        }
    }
    if o.markdown {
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

fn run() -> Result<bool, String> {
    let o = options()?;
    let mut scenario = Scenario::builtin("case1")?;
    scenario.stop_time = o.stop_time;
    let setup = ClosedLoopSetup::from_scenario(&scenario)?;
    let h = setup.step_size;
    let steps = step_count(o.stop_time, h);
    let work = repo_root().join("target/fmu_benches");
    std::fs::create_dir_all(&work).map_err(|e| format!("{}: {e}", work.display()))?;
    let bench = Bench {
        o,
        scenario,
        setup,
        steps,
        h,
        python: repo_root().join(".venv/bin/python"),
        work,
    };
    let mut rows = bench.rows();
    for row in &rows {
        if let Some(f) = &row.failure {
            eprintln!("end_to_end: {}: not available: {f}", row.key);
        }
    }
    let rounds = bench.o.warmup + bench.o.runs;
    for round in 0..rounds {
        let keep = round >= bench.o.warmup;
        for row in rows.iter_mut() {
            row.once(keep);
        }
        eprintln!(
            "end_to_end: round {}/{rounds}{} done",
            round + 1,
            if keep { "" } else { " (warm-up)" }
        );
    }
    print(&bench.o, h, steps, &rows);
    // The run fails when one of the project's own rows did not run.
    let own = [
        "a-sampled",
        "a-continuous",
        "b-thin",
        "b-fmi",
        "c-driver",
        "f-numba",
    ];
    let failed: Vec<&str> = rows
        .iter()
        .filter(|r| own.contains(&r.key) && r.median().is_none())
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
