"""The Monte-Carlo study's three speed figures, in one command:

    .venv/bin/python benches/python/montecarlo_bench.py [--rounds 3] [--runs 16] [--stop-time 10]
        [--engine compiled|fmpy] [--study-runs 1000] [--fmu-dir target/fmu]

1. Per run, what the study costs against the fmpy driver's loop for the same run in one process
   (cosim.driver.run with every communication point recorded, as the study records; its loop
   time, so instantiation is excluded on both sides): the study's wall time on one worker, from
   the first task submitted to the last part written, over its runs, / the driver's loop time
   for the same runs. Target: <= 1.2.
2. Runs per second with 1 and with 2 workers, and their ratio. Target: >= 1.7.
   Figures 1 and 2 come from interleaved rounds (each round: the driver loop alone, the study on
   1 worker, the study on 2 workers), medians over the rounds, so that a slow minute of a shared
   machine hits every row alike. The two local clusters are started once and kept (the workers
   load the FMUs and compile the loop once, as in a study); each study is a new one in a new
   folder, its runs the default uncertainty's draws (scenarios/uncertainty.toml) of case 1.
3. The wall time of the full study: ``python -m cosim montecarlo --case case1 --runs 1000
   --workers 2`` as a user runs it (a subprocess: start-up, checks, worst run and figures
   included). Target: < 10 min. ``--study-runs 0`` skips it.

The machine's load average is printed beside each round: the targets are for a machine whose
cores the benchmark has to itself. Exit status 0 (the figures are reported, not judged), 2 for
bad input.
"""

from __future__ import annotations

import argparse
import logging
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO))

from cosim.cli import DEFAULT_FMU_DIR, fmu_paths, positive_int, positive_seconds  # noqa: E402
from cosim.driver import read_descriptions, run  # noqa: E402
from cosim.montecarlo.runner import StudyConfig, draw_all, run_study  # noqa: E402
from cosim.montecarlo.uncertainty import apply_values, load_uncertainty, resolve_uncertainty  # noqa: E402
from cosim.scenario import SCENARIO_DIR, apply_set, builtin_scenario, with_default_experiment  # noqa: E402


def load() -> str:
    return "load {:.1f} {:.1f} {:.1f}".format(*os.getloadavg())


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--rounds", type=positive_int, default=3)
    ap.add_argument("--runs", type=positive_int, default=16, help="runs per study in figures 1-2 (default 16)")
    ap.add_argument("--stop-time", type=positive_seconds, default=10.0, help="of case 1 in figures 1-2 (default 10)")
    ap.add_argument("--engine", choices=("compiled", "fmpy"), default="compiled")
    ap.add_argument("--study-runs", type=int, default=1000, help="runs of figure 3's study (0: skip it)")
    ap.add_argument("--fmu-dir", type=Path, default=DEFAULT_FMU_DIR)
    args = ap.parse_args()
    try:
        plant, ctrl = fmu_paths(args.fmu_dir)
    except FileNotFoundError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    from distributed import LocalCluster

    logging.getLogger("distributed").setLevel(logging.ERROR)

    descriptions = read_descriptions(plant, ctrl)
    base = with_default_experiment(apply_set(builtin_scenario("case1"), f"stop_time={args.stop_time!r}"),
                                   descriptions)
    spec = load_uncertainty(SCENARIO_DIR / "uncertainty.toml")
    uncertain = resolve_uncertainty(spec, base, descriptions, set())
    print(f"montecarlo_bench: case 1, {args.stop_time:g} s at h = {base.step_size:g} s, {args.runs} runs per study, "
          f"{args.rounds} rounds, engine {args.engine}; {os.cpu_count()} cores, {load()}")
    clusters = {n: LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
                                host="127.0.0.1", scheduler_port=0, silence_logs=logging.ERROR) for n in (1, 2)}
    loop_s, per_run, rate = [], [], {1: [], 2: []}
    try:
        with tempfile.TemporaryDirectory() as tmp:
            def study(n: int, name: str):
                cfg = StudyConfig(plant_fmu=plant, controller_fmu=ctrl, base=base, spec=spec, uncertain=uncertain,
                                  runs=args.runs, seed=1, out=Path(tmp) / name, scheduler=clusters[n].scheduler_address,
                                  progress=False, engine=args.engine)
                return cfg, run_study(cfg)

            cfg, _ = study(1, "warm-1")  # the workers load the FMUs and compile the loop
            study(2, "warm-2")
            draws = draw_all(cfg, list(range(args.runs)))
            for r in range(args.rounds):
                alone = 0.0
                for _, values in draws:
                    res = run(plant, ctrl, apply_values(base, values), record_every=1, progress=False)
                    alone += res.wall_time
                _, one = study(1, f"one-{r}")
                _, two = study(2, f"two-{r}")
                loop_s.append(alone)
                per_run.append(one.compute_wall_s / alone)
                rate[1].append(one.computed / one.compute_wall_s)
                rate[2].append(two.computed / two.compute_wall_s)
                print(f"  round {r + 1}: driver loop {alone / args.runs:.3f} s/run; study on 1 worker "
                      f"{one.compute_wall_s / args.runs:.3f} s/run ({per_run[-1]:.2f} x the loop), "
                      f"{rate[1][-1]:.2f} runs/s; on 2 workers {rate[2][-1]:.2f} runs/s; {load()}")
    finally:
        for c in clusters.values():
            c.close()
    med = statistics.median
    print(f"1. per run, the study (1 worker) costs {med(per_run):.2f} x the driver's loop alone "
          f"(median of {args.rounds}; min {min(per_run):.2f}, max {max(per_run):.2f}); target <= 1.2")
    print(f"2. runs per second: 1 worker {med(rate[1]):.2f}, 2 workers {med(rate[2]):.2f}: "
          f"{med(rate[2]) / med(rate[1]):.2f} x (ratios per round: "
          + ", ".join(f"{b / a:.2f}" for a, b in zip(rate[1], rate[2])) + "); target >= 1.7")
    if args.study_runs > 0:
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            p = subprocess.run([sys.executable, "-m", "cosim", "montecarlo", "--case", "case1", "--runs",
                                str(args.study_runs), "--workers", "2", "--engine", args.engine, "--out",
                                str(Path(tmp) / "study"), "--quiet", "--fmu-dir", str(args.fmu_dir)],
                               cwd=REPO, capture_output=True, text=True)
            wall = time.perf_counter() - t0
        print(p.stdout.strip())
        if p.returncode not in (0, 1):
            print(p.stderr, file=sys.stderr)
        print(f"3. the {args.study_runs}-run case-1 study on 2 workers took {wall:.0f} s ({wall / 60:.1f} min) "
              f"end to end; target < 600 s; {load()}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
