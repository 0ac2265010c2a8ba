"""Result and golden CSV files: the golden files' format (header of column names, %.10e)."""

from __future__ import annotations

import gzip
import io
import os
from pathlib import Path
from typing import Mapping

import numpy as np

#: The repository root (this file is ``<repo>/cosim/results.py``).
REPO_ROOT = Path(__file__).resolve().parent.parent
#: The environment variable that points the golden-data readers at another folder holding the
#: same files (the Rust readers honour it too: ``test_support::golden_dir``).
GOLDEN_DIR_VARIABLE = "FMU_GOLDEN_DIR"


def read_csv(path: str | Path) -> dict[str, np.ndarray]:
    """Read a CSV (optionally .gz) with a header row into column arrays."""
    path = Path(path)
    opener = gzip.open if path.suffix == ".gz" else open
    with opener(path, "rt") as f:
        header = f.readline().strip().split(",")
        body = f.read()
    # A run stopped before its first row writes the header only.
    data = np.loadtxt(io.StringIO(body), delimiter=",", ndmin=2) if body.strip() else np.empty((0, len(header)))
    return {name: data[:, j].copy() for j, name in enumerate(header)}


def write_csv(path: str | Path, columns: Mapping[str, np.ndarray], rows: np.ndarray | None = None) -> None:
    """Write columns (in their order) to a CSV; ``rows`` selects a subset (index array or mask)."""
    names = list(columns)
    data = np.column_stack([np.asarray(columns[n]) for n in names])
    if rows is not None:
        data = data[rows]
    np.savetxt(path, data, delimiter=",", header=",".join(names), comments="", fmt="%.10e")


def grid_rows(time: np.ndarray, interval: float) -> np.ndarray:
    """Indices of the rows on the grid k * interval (first row, every row at a grid point, last row)."""
    if interval <= 0:
        return np.arange(len(time))
    k = np.round(time / interval)
    on = np.abs(time - k * interval) <= 1e-9 * np.maximum(1.0, np.abs(time))
    # first row of each grid point only (a fine record can't have two at one t, but be safe)
    idx = np.nonzero(on)[0]
    if len(idx):
        keep = np.concatenate(([True], np.diff(k[idx]) > 0))
        idx = idx[keep]
    if len(time) and (len(idx) == 0 or idx[-1] != len(time) - 1):
        idx = np.append(idx, len(time) - 1)
    return idx


def golden_dir() -> Path:
    """The folder of the golden data: ``$FMU_GOLDEN_DIR`` when set (and not empty), else the
    repository's ``tests/golden`` (see its README for provenance and tolerances)."""
    override = os.environ.get(GOLDEN_DIR_VARIABLE)
    return Path(override) if override else REPO_ROOT / "tests" / "golden"


def golden_path(name: str) -> Path:
    """Path of a golden file; FileNotFoundError saying where it was looked for."""
    folder = golden_dir()
    p = folder / name
    if not p.is_file():
        source = (f"{GOLDEN_DIR_VARIABLE} = {folder}" if os.environ.get(GOLDEN_DIR_VARIABLE)
                  else "the repository's tests/golden")
        raise FileNotFoundError(f"golden file {p} is missing (looked in {source}; the golden data is committed in "
                                f"tests/golden/, {GOLDEN_DIR_VARIABLE} points the readers at another folder)")
    return p


def golden_continuous_merged() -> dict[str, np.ndarray]:
    """The continuous case-1 run at its finest: 10 us rows up to 50 ms, then the 1 ms rows."""
    fine = read_csv(golden_path("case1_continuous_0-50ms_10us.csv.gz"))
    coarse = read_csv(golden_path("case1_continuous.csv.gz"))
    t_fine_end = fine["time"][-1]
    keep = coarse["time"] > t_fine_end + 1e-12
    return {n: np.concatenate((fine[n], coarse[n][keep])) for n in coarse}
