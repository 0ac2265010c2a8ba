"""Result and golden CSV files: the golden files' format (header of column names, %.10e)."""

from __future__ import annotations

import gzip
import io
from pathlib import Path
from typing import Mapping

import numpy as np

#: The shared golden data, beside the repository (../shared/golden from the repo root).
GOLDEN_DIR = Path(__file__).resolve().parent.parent.parent / "shared" / "golden"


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


def golden_path(name: str) -> Path:
    """Path of a golden file; FileNotFoundError saying where it was looked for."""
    p = GOLDEN_DIR / name
    if not p.is_file():
        raise FileNotFoundError(f"golden file {p} is missing (expected the shared golden data at {GOLDEN_DIR})")
    return p


def golden_continuous_merged() -> dict[str, np.ndarray]:
    """The continuous case-1 run at its finest: 10 us rows up to 50 ms, then the 1 ms rows."""
    fine = read_csv(golden_path("case1_continuous_0-50ms_10us.csv.gz"))
    coarse = read_csv(golden_path("case1_continuous.csv.gz"))
    t_fine_end = fine["time"][-1]
    keep = coarse["time"] > t_fine_end + 1e-12
    return {n: np.concatenate((fine[n], coarse[n][keep])) for n in coarse}
