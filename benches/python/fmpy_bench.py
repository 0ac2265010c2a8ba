"""Wall time per communication step of the fmpy driver (cosim.driver.run), on the real FMUs and
on do-nothing mock FMUs (the floor: what the same loop of ctypes calls costs without a model).

    .venv/bin/python benches/python/fmpy_bench.py [--case case1] [--repeat 5] [--no-recording]
        [--fmu-dir target/fmu] [--floor-fmu-dir DIR] [--ordering jacobi] [--set KEY=VALUE ...]

The runs are interleaved: each round runs every scenario once, then the floor once, so a slow
period of a shared machine hits all of them alike. Set-up (instantiation, initialization) is
excluded: the stepping loop only. The floor FMUs are the "trivial" mocks of tests/python/mocks
(built with gcc into a temporary folder) unless ``--floor-fmu-dir`` names a folder holding
``mock_plant.fmu`` and ``mock_controller.fmu``. Exit status: 0, 1 when a run stopped, 2 for bad
input (as ``python -m cosim``).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / "tests" / "python"))

from cosim.cli import (EXIT_BAD_INPUT, EXIT_FMU_STOPPED, EXIT_OK, add_scenario_options,  # noqa: E402
                       checked_scenarios, positive_int)
from cosim.driver import ORDERINGS, run  # noqa: E402
from cosim.modeldesc import FmuFileError  # noqa: E402
from cosim.scenario import Scenario, ScenarioError  # noqa: E402


def floor_fmus(folder: Path | None, tmp: str) -> tuple[Path, Path]:
    if folder is not None:
        plant, ctrl = folder / "mock_plant.fmu", folder / "mock_controller.fmu"
        missing = [str(p) for p in (plant, ctrl) if not p.is_file()]
        if missing:
            raise FileNotFoundError(f"floor FMU(s) not found: {', '.join(missing)}")
        return plant, ctrl
    from mocks import build_mock_fmus

    return build_mock_fmus(tmp, "trivial")


def describe(name: str, steps: int, times: list[float]) -> str:
    med = statistics.median(times)
    return (f"{name}: {steps} steps, loop wall time median {med:.3f} s over {len(times)} runs "
            f"(min {min(times):.3f}, max {max(times):.3f}); {med / steps * 1e6:.2f} us/step "
            f"(min {min(times) / steps * 1e6:.2f})")


def bench(args: argparse.Namespace) -> int:
    plant, ctrl, scenarios = checked_scenarios(args)
    kwargs = {"record_every": 10**12, "fine_until": 0.0} if args.no_recording else {}
    first = scenarios[0]
    floor_scenario = Scenario(name="floor", stop_time=first.stop_time, step_size=first.step_size)
    times: dict[str, list[float]] = {sc.name: [] for sc in scenarios}
    floor: list[float] = []
    steps: dict[str, int] = {}
    with tempfile.TemporaryDirectory() as tmp:
        mock_plant, mock_ctrl = floor_fmus(args.floor_fmu_dir, tmp)
        for round_ in range(args.warmup + args.repeat):
            keep = round_ >= args.warmup
            for sc in scenarios:
                r = run(plant, ctrl, sc, ordering=args.ordering, progress=False, **kwargs)
                if not r.ok:
                    print(r.summary(), file=sys.stderr)
                    return EXIT_FMU_STOPPED
                if keep:
                    times[sc.name].append(r.wall_time)
                steps[sc.name] = r.steps_done
            m = run(mock_plant, mock_ctrl, floor_scenario, ordering=args.ordering, progress=False, **kwargs)
            if not m.ok:
                print(m.summary(), file=sys.stderr)
                return EXIT_FMU_STOPPED
            if keep:
                floor.append(m.wall_time)
            steps["floor"] = m.steps_done
    recording = "last row only" if args.no_recording else "default recording (every 1e-4 s)"
    print(f"fmpy driver, {args.ordering}, {recording}; {args.repeat} interleaved rounds after {args.warmup} warm-up")
    print(describe("floor (do-nothing mock FMUs)", steps["floor"], floor))
    floor_us = statistics.median(floor) / steps["floor"] * 1e6
    for sc in scenarios:
        print(describe(sc.name, steps[sc.name], times[sc.name])
              + f"; ~{max(0.0, statistics.median(times[sc.name]) / steps[sc.name] * 1e6 - floor_us):.2f} us/step "
                f"above the floor")
    return EXIT_OK


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    add_scenario_options(ap)
    ap.add_argument("--ordering", choices=ORDERINGS, default="gauss-seidel")
    ap.add_argument("--repeat", type=positive_int, default=5, help="timed rounds (default 5)")
    ap.add_argument("--warmup", type=int, choices=range(0, 10), default=1, metavar="N",
                    help="discarded rounds first (default 1)")
    ap.add_argument("--no-recording", action="store_true",
                    help="record the last row only (the compiled masters' work, BENCHMARKS.md row (c))")
    ap.add_argument("--floor-fmu-dir", type=Path, help="folder with mock_plant.fmu and mock_controller.fmu")
    args = ap.parse_args(argv)
    try:
        return bench(args)
    except (ScenarioError, FmuFileError, FileNotFoundError, RuntimeError) as e:
        print(f"error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT


if __name__ == "__main__":
    sys.exit(main())
