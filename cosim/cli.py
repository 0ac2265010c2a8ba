"""Command line: ``python -m cosim run --case all --out out/`` (from the repository root).

Subcommands:

``run``    co-simulate case 1, case 2 or a scenario file; write figures, CSVs and the claims.
``check``  check a scenario (file, --case, --set) against the FMUs: names and types against the
           model descriptions, then every value against the FMUs themselves (throw-away
           instances, initialized and exchanged once at t = 0); run nothing.
``montecarlo``  thousands of closed loops of one base scenario with uncertain parameters
           (``--uncertainty``), on a local or an existing Dask cluster (``cosim.montecarlo``).

``run`` and ``check`` run the FMI 2.0 FMUs (target/fmu/) or, with ``--fmi 3``, the FMI 3.0 ones
(target/fmu/fmi3/, ``cosim.driver3``): same scenarios, same outputs. ``montecarlo`` runs the
FMI 2.0 FMUs.

Exit status: 0 when every run completed (``check``: every scenario accepted; ``montecarlo``: every
run has its row, failed runs included), 1 when an FMU stopped a run or refused a value (the
run's outputs are still written; ``montecarlo``: some runs were lost to dying workers, resume
to compute them), 2 for a bad command line, a bad scenario or uncertainty file, missing or
unusable FMUs, an unreachable cluster, or an output folder that cannot be written.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from . import claims as claims_mod
from .driver import ORDERINGS, plan_run
from .modeldesc import FmuFileError
from .outputs import write_case_outputs
from .scenario import (BUILTIN_CASES, Scenario, ScenarioError, apply_set, builtin_scenario, load_scenario, resolve,
                       with_default_experiment)
from .standards import STANDARDS

REPO_ROOT = Path(__file__).resolve().parent.parent
DEFAULT_FMU_DIR = REPO_ROOT / "target" / "fmu"

EXIT_OK, EXIT_FMU_STOPPED, EXIT_BAD_INPUT = 0, 1, 2


# ---------------------------------------------------------------------------------------------
# Options shared by every command that takes scenarios (also by benches/python/fmpy_bench.py)
# ---------------------------------------------------------------------------------------------


def positive_seconds(text: str) -> float:
    """argparse type: a finite number of seconds > 0."""
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number of seconds") from None
    if not (math.isfinite(x) and x > 0):
        raise argparse.ArgumentTypeError(f"{text!r}: must be a finite number of seconds > 0")
    return x


def non_negative_seconds(text: str) -> float:
    """argparse type: a finite number of seconds >= 0."""
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number of seconds") from None
    if not (math.isfinite(x) and x >= 0):
        raise argparse.ArgumentTypeError(f"{text!r}: must be a finite number of seconds >= 0")
    return x


def positive_int(text: str) -> int:
    """argparse type: an integer >= 1."""
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if n < 1:
        raise argparse.ArgumentTypeError(f"{text!r}: must be at least 1")
    return n


def fmi_version(text: str) -> int:
    """argparse type: 2 or 3 (also written 2.0, 3.0)."""
    version = {"2": 2, "2.0": 2, "3": 3, "3.0": 3}.get(text.strip())
    if version is None:
        raise argparse.ArgumentTypeError(
            f"{text!r} is not an FMI version this driver runs: give 2 (FMI 2.0) or 3 (FMI 3.0)")
    return version


def add_fmi_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--fmi", type=fmi_version, default=2, metavar="{2,3}",
                   help="FMI standard of the FMUs: 2 (FMI 2.0, default) or 3 (FMI 3.0, from target/fmu/fmi3 "
                        "unless --fmu-dir)")


def non_negative_int(text: str) -> int:
    """argparse type: an integer >= 0."""
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if n < 0:
        raise argparse.ArgumentTypeError(f"{text!r}: must be at least 0")
    return n


def add_scenario_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--case", choices=[*BUILTIN_CASES, "all"], default=None,
                   help="built-in case study (default: all, unless --scenario is given)")
    p.add_argument("--scenario", type=Path, help="scenario TOML file (see scenarios/README.md)")
    p.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="override, e.g. controller.k1[1]=30, plant.enable_dr=false, step_size=5e-5 (repeatable)")
    p.add_argument("--step-size", type=positive_seconds,
                   help="communication step h in s (same as --set step_size=H)")
    p.add_argument("--stop-time", type=positive_seconds, help="stop time in s (same as --set stop_time=T)")
    p.add_argument("--fmu-dir", type=Path, default=None,
                   help=f"folder with fmu_plant.fmu and fmu_controller.fmu (default {DEFAULT_FMU_DIR}, "
                        f"with --fmi 3 {STANDARDS[3].fmu_dir})")


def fmu_paths(fmu_dir: Path | None, fmi: int = 2) -> tuple[Path, Path]:
    """The two FMUs in ``fmu_dir`` (None: where `cargo fmu` writes those of standard ``fmi``)."""
    folder = STANDARDS[fmi].fmu_dir if fmu_dir is None else fmu_dir
    plant, ctrl = folder / "fmu_plant.fmu", folder / "fmu_controller.fmu"
    missing = [p for p in (plant, ctrl) if not p.is_file()]
    if missing:
        built = STANDARDS[fmi].fmu_dir.relative_to(REPO_ROOT)
        raise FileNotFoundError(
            f"{STANDARDS[fmi].label} FMU(s) not found: " + ", ".join(str(p) for p in missing)
            + f"\nBuild them first: run `cargo fmu` in {REPO_ROOT} (it writes {built}/fmu_plant.fmu and "
              f"{built}/fmu_controller.fmu), or point --fmu-dir at a folder holding both."
        )
    return plant, ctrl


def scenarios_from_args(args: argparse.Namespace) -> list[Scenario]:
    """The scenarios the options name, each with the --set/--step-size/--stop-time overrides."""
    if args.scenario and args.case is not None:
        raise ScenarioError("give either --scenario or --case, not both")
    if args.scenario:
        base = [load_scenario(args.scenario)]
    else:
        cases = BUILTIN_CASES if args.case in (None, "all") else (args.case,)
        base = [builtin_scenario(c) for c in cases]
    sets = list(args.set or [])
    # Stop time first: a shorter --stop-time with a --step-size is checked against the new stop.
    if args.stop_time is not None:
        sets.append(f"stop_time={args.stop_time!r}")
    if args.step_size is not None:
        sets.append(f"step_size={args.step_size!r}")
    out = []
    for sc in base:
        for s in sets:
            sc = apply_set(sc, s)
        out.append(sc)
    return out


def checked_scenarios(args: argparse.Namespace) -> tuple[Path, Path, list[Scenario]]:
    """FMU paths and scenarios, every scenario checked against the descriptions (names, types),
    given the FMUs' default experiment where it sets none, and its schedule planned (its rows
    fit in memory)."""
    standard = STANDARDS[getattr(args, "fmi", 2)]
    plant, ctrl = fmu_paths(args.fmu_dir, standard.version)
    descriptions = standard.read_descriptions(plant, ctrl)
    scenarios = [with_default_experiment(sc, descriptions) for sc in scenarios_from_args(args)]
    for sc in scenarios:
        resolve(sc, descriptions)
        plan_run(sc, getattr(args, "record_every", None))
    return plant, ctrl, scenarios


# ---------------------------------------------------------------------------------------------
# Commands
# ---------------------------------------------------------------------------------------------


def cmd_check(args: argparse.Namespace) -> int:
    plant, ctrl, scenarios = checked_scenarios(args)
    standard = STANDARDS[args.fmi]
    descriptions = standard.read_descriptions(plant, ctrl)
    status = EXIT_OK
    for sc in scenarios:
        settings = resolve(sc, descriptions)
        n = sum(len(v) for v in settings.values())
        head = f"{sc.name} ({sc.source}; stop_time {sc.stop_time:g} s, h = {sc.step_size:g} s, {n} parameter(s) set)"
        result = standard.check_with_fmus(plant, ctrl, sc)
        if result.ok:
            U = ", ".join(f"{result.outputs['controller'][f'U[{j}]']:.4g}" for j in (1, 2, 3))
            print(f"{sc.name}: OK, the FMUs accept it: {head}; U(0) = [{U}] V")
        else:
            print(f"{sc.name}: REFUSED by the {result.failure.unit} FMU: {head}")
            print(f"error: {sc.name}: {result.message}", file=sys.stderr)
            status = EXIT_FMU_STOPPED
        for unit, items in settings.items():
            for var, val in items:
                print(f"  {unit}.{var.name} = {val}  (default {var.start})")
    return status


def cmd_run(args: argparse.Namespace) -> int:
    # Every scenario is checked before any runs: a typo in case 2 should not cost a case-1 run.
    plant, ctrl, scenarios = checked_scenarios(args)
    out = Path(args.out)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise OSError(f"cannot create the output folder {out}: {e.strerror or e}") from None
    case_claims = []
    failed = False
    standard = STANDARDS[args.fmi]
    for sc in scenarios:
        if not args.quiet:
            print(f"running {sc.name}: {sc.stop_time:g} s at h = {sc.step_size:g} s "
                  f"({standard.label}, {args.ordering}) ...", file=sys.stderr)
        res = standard.run(plant, ctrl, sc, ordering=args.ordering, record_every=args.record_every,
                           progress=not args.quiet)
        print(res.summary())
        failed |= not res.ok
        write_case_outputs(res, out / sc.name, args.csv_interval, figures=not args.no_figures, scenario=sc)
        case_claims.append(claims_mod.claims_from_result(res))
    md = claims_mod.write_claims(case_claims, str(out / "claims.md"), str(out / "claims.json"))
    print()
    print(md)
    print(f"Outputs written under {out.resolve()}/: " + ", ".join(f"{c.name}/" for c in case_claims)
          + " (figures *.png, <case>.csv every {:g} s, scenario.toml, fmu_log.txt if the FMUs logged), claims.md, claims.json"
          .format(args.csv_interval))
    return EXIT_FMU_STOPPED if failed else EXIT_OK


def parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="python -m cosim", description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    pr = sub.add_parser("run", help="co-simulate and write figures, CSVs and the claims summary")
    add_scenario_options(pr)
    add_fmi_option(pr)
    pr.add_argument("--ordering", choices=ORDERINGS, default="gauss-seidel",
                    help="exchange order at each communication point (default gauss-seidel, docs/interface.md)")
    pr.add_argument("--out", default="out", help="output folder (default out/)")
    pr.add_argument("--quiet", action="store_true", help="no progress line")
    pr.add_argument("--record-every", type=positive_int, default=None,
                    help="record every N steps after the first 0.1 s (default: every 1e-4 s)")
    pr.add_argument("--csv-interval", type=non_negative_seconds, default=1e-3,
                    help="row spacing of the CSVs in s (default 1e-3, the golden files'; 0 = every recorded row)")
    pr.add_argument("--no-figures", action="store_true", help="skip the PNGs")
    pr.set_defaults(func=cmd_run)
    pc = sub.add_parser("check", help="check scenarios against the FMUs without running them")
    add_scenario_options(pc)
    add_fmi_option(pc)
    pc.set_defaults(func=cmd_check)
    from .montecarlo import command as montecarlo

    pm = sub.add_parser("montecarlo", help="closed loops over uncertain parameters, on Dask (cosim.montecarlo)",
                        description="Monte-Carlo closed loops of one base scenario (--case, default case1, or "
                                    "--scenario; then --set, --stop-time, --step-size) with the parameters of "
                                    "--uncertainty drawn per run; results in --out (runs.parquet, summary.json, "
                                    "worst.toml, worst/, figures).")
    add_scenario_options(pm)
    montecarlo.add_options(pm, positive_int, non_negative_int)
    pm.set_defaults(func=montecarlo.cmd_montecarlo)
    return ap


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    try:
        return args.func(args)
    except (ScenarioError, FmuFileError, FileNotFoundError) as e:
        print(f"error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except OSError as e:  # the output folder or a file in it
        print(f"error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
