"""The files of one run: its CSV, figures, the scenario it used and the FMU log."""

from __future__ import annotations

from pathlib import Path

from .claims import voltage_limits
from .driver import RunResult
from .results import grid_rows, write_csv
from .scenario import Scenario, scenario_to_toml


def write_case_outputs(result: RunResult, case_dir: Path, csv_interval: float, figures: bool = True,
                       scenario: Scenario | None = None) -> list[Path]:
    """Write what ``result`` holds under ``case_dir``; returns the paths written.

    ``<name>.csv`` (rows every ``csv_interval`` s, header only when the run stopped before its
    first row), the figures (when there are at least two rows), ``scenario.toml`` (if
    ``scenario`` is given) and ``fmu_log.txt`` (when the FMUs logged anything)."""
    case_dir.mkdir(parents=True, exist_ok=True)
    written = []
    csv = case_dir / f"{result.name}.csv"
    write_csv(csv, result.columns, grid_rows(result.time, csv_interval))
    written.append(csv)
    if figures and len(result.time) > 1:
        from .figures import write_figures

        u_M = voltage_limits(result.parameters["controller"])
        written += list(write_figures(result.columns, result.name, case_dir, u_M).values())
    if scenario is not None:
        path = case_dir / "scenario.toml"
        path.write_text(scenario_to_toml(scenario))
        written.append(path)
    if result.log:
        path = case_dir / "fmu_log.txt"
        path.write_text("".join(f"{r}\n" for r in result.log))
        written.append(path)
    return written
