"""``python -m cosim montecarlo``: the options, the checks before anything starts, the outputs."""

from __future__ import annotations

import argparse
import sys
import time as _time
from pathlib import Path

from ..scenario import SCENARIO_DIR, ScenarioError

DEFAULT_UNCERTAINTY = SCENARIO_DIR / "uncertainty.toml"
NEEDS = ("dask, distributed, pyarrow, tqdm, numba and scipy (requirements-montecarlo.txt: run "
         "`bash scripts/setup.sh montecarlo`)")


def add_options(p: argparse.ArgumentParser, positive_int, non_negative_int) -> None:
    p.add_argument("--uncertainty", type=Path, default=DEFAULT_UNCERTAINTY,
                   help="uncertainty TOML file (default scenarios/uncertainty.toml; see scenarios/README.md)")
    p.add_argument("--runs", type=positive_int, default=100, help="number of closed loops (default 100)")
    p.add_argument("--seed", type=non_negative_int, default=0,
                   help="seed: run r's values depend on (seed, r) only (default 0)")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--workers", type=positive_int, default=None,
                       help="a local Dask cluster of N single-threaded worker processes (default: the machine's cores)")
    where.add_argument("--scheduler", metavar="ADDRESS",
                       help="an existing Dask cluster, e.g. tcp://10.0.0.5:8786 (`dask scheduler` / `dask worker`)")
    p.add_argument("--out", type=Path, default=Path("out") / "montecarlo", help="study folder (default out/montecarlo)")
    p.add_argument("--resume", action="store_true",
                   help="continue the study in --out: compute only the runs it lacks (a larger --runs extends it)")
    p.add_argument("--batch-size", type=positive_int, default=None,
                   help="runs per task (default: about 5 s of work, and at least 4 tasks per worker)")
    p.add_argument("--engine", choices=("compiled", "fmpy"), default="compiled",
                   help="the closed loop: compiled (numba; the same FMU calls, default) or fmpy (cosim.driver's loop)")
    p.add_argument("--no-figures", action="store_true", help="skip the PNGs (the worst run's included)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")


def base_scenario(args: argparse.Namespace):
    """The one base scenario: --case or --scenario, then --set, --stop-time, --step-size."""
    from ..cli import scenarios_from_args

    if args.case == "all":
        raise ScenarioError("montecarlo varies one base scenario: give --case case1 or --case case2 (not all), "
                            "or --scenario FILE")
    if args.case is None and not args.scenario:
        args.case = "case1"
    return scenarios_from_args(args)[0]


def cmd_montecarlo(args: argparse.Namespace) -> int:
    from ..cli import EXIT_BAD_INPUT, EXIT_FMU_STOPPED, EXIT_OK, fmu_paths

    try:
        import distributed  # noqa: F401
        import pyarrow  # noqa: F401
        import scipy  # noqa: F401
        import tqdm  # noqa: F401
        if args.engine == "compiled":
            import numba  # noqa: F401
    except ImportError as e:
        print(f"error: python -m cosim montecarlo needs {NEEDS}; missing: {e.name}", file=sys.stderr)
        return EXIT_BAD_INPUT
    from ..driver import read_descriptions
    from ..scenario import resolve, with_default_experiment
    from . import report
    from .precheck import check_ranges
    from .runner import StudyConfig, run_study
    from .uncertainty import load_uncertainty, resolve_uncertainty, set_scalars

    t_start = _time.perf_counter()
    plant, ctrl = fmu_paths(args.fmu_dir)
    descriptions = read_descriptions(plant, ctrl)
    base = with_default_experiment(base_scenario(args), descriptions)
    resolve(base, descriptions)
    sets = list(args.set or [])
    if args.step_size is not None:
        sets.append("step_size=")
    if args.stop_time is not None:
        sets.append("stop_time=")
    spec = load_uncertainty(args.uncertainty)
    uncertain = resolve_uncertainty(spec, base, descriptions, set_scalars(sets, descriptions))
    asked = check_ranges(plant, ctrl, base, uncertain, str(args.uncertainty))
    if not args.quiet:
        print(f"montecarlo: {base.name} ({base.stop_time:g} s at h = {base.step_size:g} s), {len(uncertain)} uncertain "
              f"parameter(s) from {args.uncertainty}; the FMUs accept all {asked} values at the ranges' ends; "
              f"{args.runs} runs, seed {args.seed}", file=sys.stderr)
    cfg = StudyConfig(plant_fmu=plant, controller_fmu=ctrl, base=base, spec=spec, uncertain=uncertain,
                      runs=args.runs, seed=args.seed, out=args.out, workers=args.workers, scheduler=args.scheduler,
                      resume=args.resume, batch_size=args.batch_size, progress=not args.quiet,
                      engine=args.engine)
    try:
        result = run_study(cfg)
    except ConnectionError as e:
        print(f"error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except RuntimeError as e:
        print(f"error: {e}\nThe batches finished so far are in {args.out / 'parts'}: fix the cause and continue "
              f"with --resume.", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print(f"interrupted: the batches finished so far are in {args.out / 'parts'}; continue with --resume",
              file=sys.stderr)
        return 130
    s = result.summary
    written = list(result.written)
    if s["worst_run"] is not None:
        written += report.write_worst(args.out, plant, ctrl, base, result.table, uncertain, s["worst_run"]["run"],
                                        figures=not args.no_figures)
    if not args.no_figures:
        written.append(report.margins_figure(args.out, result.table))
        drivers = report.drivers_figure(args.out, result.table, uncertain, s["drivers"])
        if drivers is not None:
            written.append(drivers)
    lo, hi = s["failure_rate_ci95"]
    rate = (f"failure rate {s['failure_rate']:.2%} (95 % CI {lo:.2%} to {hi:.2%})" if s["failure_rate"] is not None
            else "no result")
    if not args.quiet:
        print(f"Outputs under {args.out.resolve()}/: " + ", ".join(p.name for p in written if p.parent == args.out)
              + (", worst/" if s["worst_run"] is not None else ""), file=sys.stderr)
    computing = (f"{result.computed} computed now on {result.n_workers} worker(s)" if result.computed else
                 "all from earlier parts, none computed now")
    speed = (f" (runs {result.compute_wall_s:.1f} s), {result.computed / result.compute_wall_s:.2f} runs/s"
             if result.computed and result.compute_wall_s > 0 else "")
    print(f"montecarlo: {s['runs']} runs ({computing}), {s['failed']} failed, {s['worker_died']} lost to dying "
          f"workers; {rate}; wall time {_time.perf_counter() - t_start:.1f} s{speed}")
    return EXIT_FMU_STOPPED if s["worker_died"] else EXIT_OK
