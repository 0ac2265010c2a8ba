"""Command line: ``python -m cosim run --case all --out out/`` (from the repository root).

Subcommands:

``run``    co-simulate case 1, case 2 or a scenario file; write figures, CSVs and the claims.
``check``  check a scenario (file, --case, --set) against the FMUs' parameters; run nothing.
``bench``  wall time of case runs, and the per-step floor of the same fmpy/ctypes loop
           against do-nothing mock FMUs (needs gcc).

Exit status: 0 when every run completed, 1 when an FMU stopped a run (its outputs are still
written), 2 for a bad scenario or missing FMUs.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
from pathlib import Path

from . import claims as claims_mod
from .driver import ORDERINGS, RunResult, run
from .modeldesc import read_model_description
from .results import grid_rows, write_csv
from .scenario import BUILTIN_CASES, Scenario, ScenarioError, apply_set, builtin_scenario, load_scenario, resolve, scenario_to_toml

REPO_ROOT = Path(__file__).resolve().parent.parent
DEFAULT_FMU_DIR = REPO_ROOT / "target" / "fmu"


def _fmu_paths(fmu_dir: Path) -> tuple[Path, Path]:
    plant, ctrl = fmu_dir / "fmu_plant.fmu", fmu_dir / "fmu_controller.fmu"
    missing = [p for p in (plant, ctrl) if not p.is_file()]
    if missing:
        raise FileNotFoundError(
            "FMU(s) not found: " + ", ".join(str(p) for p in missing)
            + f"\nBuild them first: run `cargo fmu` in {REPO_ROOT} (it writes target/fmu/fmu_plant.fmu and "
              "target/fmu/fmu_controller.fmu), or point --fmu-dir at a folder holding both."
        )
    return plant, ctrl


def _scenarios(args: argparse.Namespace) -> list[Scenario]:
    if args.scenario:
        base = [load_scenario(args.scenario)]
    else:
        cases = BUILTIN_CASES if args.case in (None, "all") else (args.case,)
        base = [builtin_scenario(c) for c in cases]
    sets = list(args.set or [])
    if args.step_size is not None:
        sets.append(f"step_size={args.step_size!r}")
    out = []
    for sc in base:
        for s in sets:
            sc = apply_set(sc, s)
        out.append(sc)
    return out


def _add_common(p: argparse.ArgumentParser) -> None:
    p.add_argument("--case", choices=[*BUILTIN_CASES, "all"], default=None,
                   help="built-in case study (default: all, unless --scenario is given)")
    p.add_argument("--scenario", type=Path, help="scenario TOML file (see scenarios/README.md)")
    p.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="override, e.g. controller.k1[1]=30, plant.enable_dr=false, step_size=5e-5 (repeatable)")
    p.add_argument("--step-size", type=float, help="communication step h in s (same as --set step_size=H)")
    p.add_argument("--fmu-dir", type=Path, default=DEFAULT_FMU_DIR,
                   help=f"folder with fmu_plant.fmu and fmu_controller.fmu (default {DEFAULT_FMU_DIR})")


def cmd_check(args: argparse.Namespace) -> int:
    plant, ctrl = _fmu_paths(args.fmu_dir)
    descs = {"plant": read_model_description(plant), "controller": read_model_description(ctrl)}
    for sc in _scenarios(args):
        settings = resolve(sc, descs)
        n = sum(len(v) for v in settings.values())
        print(f"{sc.name}: OK ({sc.source}; stop_time {sc.stop_time:g} s, h = {sc.step_size:g} s, {n} parameter(s) set)")
        for unit, items in settings.items():
            for var, val in items:
                print(f"  {unit}.{var.name} = {val}  (default {var.start})")
    return 0


def write_case_outputs(result: RunResult, case_dir: Path, csv_interval: float, figures: bool = True) -> list[Path]:
    """CSV, scenario used and figures of one run under ``case_dir``."""
    from .figures import write_figures

    case_dir.mkdir(parents=True, exist_ok=True)
    written = []
    csv = case_dir / f"{result.name}.csv"
    write_csv(csv, result.columns, grid_rows(result.time, csv_interval))
    written.append(csv)
    if figures and len(result.time) > 1:
        u_M = claims_mod.voltage_limits(result.parameters["controller"])
        written += list(write_figures(result.columns, result.name, case_dir, u_M).values())
    return written


def cmd_run(args: argparse.Namespace) -> int:
    plant, ctrl = _fmu_paths(args.fmu_dir)
    scenarios = _scenarios(args)
    # Check every scenario before running any (a typo in case 2 should not cost a case-1 run).
    descs = {"plant": read_model_description(plant), "controller": read_model_description(ctrl)}
    for sc in scenarios:
        resolve(sc, descs)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    case_claims = []
    failed = False
    for sc in scenarios:
        if not args.quiet:
            print(f"running {sc.name}: {sc.stop_time:g} s at h = {sc.step_size:g} s ({args.ordering}) ...", file=sys.stderr)
        res = run(plant, ctrl, sc, ordering=args.ordering, record_every=args.record_every, progress=not args.quiet)
        print(res.summary())
        failed |= not res.ok
        case_dir = out / sc.name
        write_case_outputs(res, case_dir, args.csv_interval, figures=not args.no_figures)
        (case_dir / "scenario.toml").write_text(scenario_to_toml(sc))
        if res.log:
            (case_dir / "fmu_log.txt").write_text("\n".join(str(r) for r in res.log) + "\n")
        case_claims.append(claims_mod.claims_from_result(res))
    md = claims_mod.write_claims(case_claims, str(out / "claims.md"), str(out / "claims.json"))
    print()
    print(md)
    print(f"Outputs written under {out.resolve()}/: " + ", ".join(f"{c.name}/" for c in case_claims)
          + " (figures *.png, <case>.csv every {:g} s, scenario.toml), claims.md, claims.json".format(args.csv_interval))
    return 1 if failed else 0


def cmd_bench(args: argparse.Namespace) -> int:
    """Median wall time of the stepping loop, real FMUs vs do-nothing mocks (the call floor)."""
    from .mockfmu import build_mock_fmus

    plant, ctrl = _fmu_paths(args.fmu_dir)
    rows = []
    for sc in _scenarios(args):
        times = []
        for _ in range(args.repeat):
            r = run(plant, ctrl, sc, ordering=args.ordering, progress=False)
            if not r.ok:
                print(r.summary())
                return 1
            times.append(r.wall_time)
        rows.append((sc, r.steps_done, times))
    with tempfile.TemporaryDirectory() as tmp:
        mp, mc = build_mock_fmus(tmp)
        floor = []
        n_floor = 0
        for _ in range(args.repeat):
            m = run(mp, mc, Scenario(name="mock", stop_time=10.0, step_size=1e-4), ordering=args.ordering, progress=False)
            floor.append(m.wall_time)
            n_floor = m.steps_done
    f_us = statistics.median(floor) / n_floor * 1e6
    print(f"per-step floor (same loop, do-nothing mock FMUs, {args.repeat} runs): {f_us:.2f} us/step")
    for sc, n, times in rows:
        med = statistics.median(times)
        print(f"{sc.name}: {n} steps, loop wall time median {med:.3f} s over {len(times)} runs "
              f"(min {min(times):.3f}, max {max(times):.3f}); {med / n * 1e6:.2f} us/step, "
              f"of which ~{max(0.0, med / n * 1e6 - f_us):.2f} us in the FMUs")
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m cosim", description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    pr = sub.add_parser("run", help="co-simulate and write figures, CSVs and the claims summary")
    _add_common(pr)
    pr.add_argument("--ordering", choices=ORDERINGS, default="gauss-seidel",
                    help="exchange order at each communication point (default gauss-seidel, INTERFACE.md)")
    pr.add_argument("--out", default="out", help="output folder (default out/)")
    pr.add_argument("--quiet", action="store_true", help="no progress line")
    pr.add_argument("--record-every", type=int, default=None,
                    help="record every N steps after the first 0.1 s (default: every 1e-4 s)")
    pr.add_argument("--csv-interval", type=float, default=1e-3,
                    help="row spacing of the CSVs in s (default 1e-3, the golden files'; 0 = every recorded row)")
    pr.add_argument("--no-figures", action="store_true", help="skip the PNGs")
    pr.set_defaults(func=cmd_run)
    pc = sub.add_parser("check", help="check scenarios against the FMUs' parameters without running")
    _add_common(pc)
    pc.set_defaults(func=cmd_check)
    pb = sub.add_parser("bench", help="wall time per case and the per-step floor of the fmpy loop")
    _add_common(pb)
    pb.add_argument("--ordering", choices=ORDERINGS, default="gauss-seidel")
    pb.add_argument("--repeat", type=int, default=3)
    pb.set_defaults(func=cmd_bench)
    args = ap.parse_args(argv)
    try:
        return args.func(args)
    except ScenarioError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except FileNotFoundError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
