"""A study's folder: its manifest, the parts written as batches finish, the table and the summary.

``DIR/study.json``   the manifest: seed, runs, base scenario, uncertainty, FMU GUIDs and
                     SHA-256, engine. ``--resume`` refuses a study whose manifest differs in
                     anything but ``runs`` (a larger ``runs`` extends the study).
``DIR/parts/``       one Parquet file per finished batch (``runs-*.parquet``), or per batch whose
                     workers kept dying (``died-*.parquet``, rows with message "worker died"),
                     written under a temporary name and renamed: a part is whole or absent.
``DIR/runs.parquet`` every run once, sorted by ``run``, assembled from the parts at the end.
``DIR/summary.json`` :func:`summarize`.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from .metrics import FIGURE_COLUMNS, JOINTS
from .uncertainty import Uncertain, UncertaintyError
from .worker import WORKER_DIED

MANIFEST = "study.json"
PARTS = "parts"
TABLE = "runs.parquet"
SUMMARY = "summary.json"
QUANTILES = (0.0, 0.01, 0.05, 0.5, 0.95, 1.0)
FORMAT = 1

_ARROW_TYPES = {"Real": pa.float64(), "Integer": pa.int64(), "Boolean": pa.bool_()}


class StudyError(UncertaintyError):
    """A study folder that cannot be used as asked (exit status 2)."""


def table_schema(uncertain: list[Uncertain]) -> pa.Schema:
    """The columns of runs.parquet and of every part, in order."""
    fields = [pa.field("run", pa.int64())]
    fields += [pa.field(u.column, _ARROW_TYPES[u.type]) for u in uncertain]
    fields += [pa.field("completed", pa.bool_()), pa.field("t_end", pa.float64()), pa.field("message", pa.string())]
    fields += [pa.field(c, pa.float64()) for c in FIGURE_COLUMNS]
    fields += [pa.field("wall_s", pa.float64()), pa.field("worker", pa.string())]
    return pa.schema(fields)


def died_rows(batch: list[tuple[int, dict[str, Any]]]) -> list[dict[str, Any]]:
    """The rows of a batch whose workers kept dying: its values, no figures."""
    return [{"run": run, **values, "completed": False, "t_end": math.nan, "message": WORKER_DIED,
             **{c: math.nan for c in FIGURE_COLUMNS}, "wall_s": math.nan, "worker": ""} for run, values in batch]


# ---------------------------------------------------------------------------------------------
# The manifest
# ---------------------------------------------------------------------------------------------


def _differences(old: dict[str, Any], new: dict[str, Any], prefix: str = "") -> list[str]:
    out = []
    for key in sorted(set(old) | set(new)):
        a, b = old.get(key), new.get(key)
        where = f"{prefix}{key}"
        if isinstance(a, dict) and isinstance(b, dict):
            out += _differences(a, b, where + ".")
        elif a != b:
            out.append(f"{where}: the study has {json.dumps(a)}, now {json.dumps(b)}")
    return out


def open_study(out: Path, manifest: dict[str, Any], resume: bool) -> None:
    """Create the study folder, or check it against ``manifest`` when resuming. StudyError if a
    study is there and ``resume`` is false, or its manifest differs."""
    path = out / MANIFEST
    if path.exists():
        if not resume:
            raise StudyError(f"{out} already holds a study ({path}): continue it with --resume, or choose another --out")
        try:
            old = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError) as e:
            raise StudyError(f"{path} cannot be read as a study manifest: {e}") from None
        diffs = _differences({k: v for k, v in old.items() if k != "runs"},
                             {k: v for k, v in manifest.items() if k != "runs"})
        if diffs:
            raise StudyError(f"--resume refused: {out} holds a different study:\n  " + "\n  ".join(diffs)
                             + "\nRun it with the same options and files, or choose another --out")
        if manifest["runs"] < old.get("runs", 0):
            raise StudyError(f"--resume refused: the study in {out} has {old['runs']} runs; --runs {manifest['runs']} "
                             f"would drop some (give --runs {old['runs']} or more)")
    elif resume and out.exists() and any(out.iterdir()):
        raise StudyError(f"--resume: {out} holds no study ({path} is missing)")
    (out / PARTS).mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{MANIFEST}.tmp")
    tmp.write_text(json.dumps(manifest, indent=2) + "\n", encoding="utf-8")
    tmp.replace(path)


# ---------------------------------------------------------------------------------------------
# Parts
# ---------------------------------------------------------------------------------------------


def write_part(out: Path, rows: list[dict[str, Any]], schema: pa.Schema, kind: str = "runs") -> Path:
    """One batch's rows, written under a temporary name and renamed (atomic on one file system)."""
    runs = [r["run"] for r in rows]
    path = out / PARTS / f"{kind}-{min(runs):07d}-{max(runs):07d}-{len(runs)}.parquet"
    tmp = path.with_name(f".{path.name}.tmp")
    pq.write_table(pa.Table.from_pylist(rows, schema=schema), tmp)
    os.replace(tmp, path)
    return path


def read_parts(out: Path, schema: pa.Schema, *, drop_died: bool = False) -> pa.Table:
    """Every part of the study as one table (unsorted). Leftover temporary files of an
    interrupted write are removed; with ``drop_died`` the worker-died parts are too (their runs
    are then missing, and computed again)."""
    folder = out / PARTS
    tables = []
    for path in sorted(folder.glob("*")):
        if path.name.startswith(".") and path.name.endswith(".tmp"):
            path.unlink(missing_ok=True)
            continue
        if not path.name.endswith(".parquet"):
            continue
        if drop_died and path.name.startswith("died-"):
            path.unlink()
            continue
        try:
            table = pq.read_table(path)
        except (OSError, pa.ArrowException) as e:
            raise StudyError(f"{path} cannot be read ({e}): remove it to compute its runs again") from None
        if not table.schema.equals(schema):
            raise StudyError(f"{path} has other columns than this study's table: it does not belong to this study")
        tables.append(table)
    return pa.concat_tables(tables) if tables else schema.empty_table()


def assemble(table: pa.Table, runs: int) -> pa.Table:
    """Sorted by run, each of 0..runs-1 exactly once (StudyError otherwise)."""
    table = table.sort_by("run")
    got = np.asarray(table.column("run"))
    if len(got) != runs or not np.array_equal(got, np.arange(runs)):
        dup = sorted(set(got[np.nonzero(np.diff(got) == 0)[0]].tolist())) if len(got) > 1 else []
        missing = sorted(set(range(runs)) - set(got.tolist()))
        raise StudyError(f"the parts do not hold each run once: duplicated {dup[:10]}, missing {missing[:10]}")
    return table


def write_table(out: Path, table: pa.Table) -> Path:
    path = out / TABLE
    tmp = path.with_name(f".{TABLE}.tmp")
    pq.write_table(table, tmp)
    os.replace(tmp, path)
    return path


# ---------------------------------------------------------------------------------------------
# The summary
# ---------------------------------------------------------------------------------------------


def _finite(x: Any) -> float | None:
    return None if x is None or not math.isfinite(float(x)) else float(x)


def failure_interval(failed: int, n: int) -> list[float | None]:
    """Two-sided exact Clopper-Pearson 95 % interval of the failure rate."""
    if n == 0:
        return [None, None]
    from scipy.stats import binomtest

    ci = binomtest(failed, n).proportion_ci(0.95, "exact")
    return [float(ci.low), float(ci.high)]


def _quantiles(x: np.ndarray) -> dict[str, float | None]:
    x = x[~np.isnan(x)]
    if len(x) == 0:
        return {f"{q:g}": None for q in QUANTILES}
    return {f"{q:g}": _finite(v) for q, v in zip(QUANTILES, np.quantile(x, QUANTILES))}


def worst_run(table: pa.Table) -> int | None:
    """The failed run with the smallest t_end (ties: the smallest run); with no failure, the run
    with the smallest min_xi_margin (ties: the smallest run). Rows of dead workers are no result."""
    d = table.to_pydict()
    result = [i for i, m in enumerate(d["message"]) if m != WORKER_DIED]
    failed = [i for i in result if not d["completed"][i]]
    if failed:
        return d["run"][min(failed, key=lambda i: (d["t_end"][i], d["run"][i]))]
    ranked = [i for i in result if not math.isnan(d["min_xi_margin"][i])]
    if not ranked:
        return None
    return d["run"][min(ranked, key=lambda i: (d["min_xi_margin"][i], d["run"][i]))]


def candidates(table: pa.Table, uncertain: list[Uncertain]) -> dict[str, np.ndarray]:
    """What a margin may depend on: each drawn parameter, and each joint's |xi0| (the start's
    distance to its bound as a fraction, what a drawn q0 means to the barrier, either sign)."""
    d = table.to_pydict()
    out = {u.column: np.asarray(d[u.column], dtype=float) for u in uncertain}
    out.update({f"|xi0[{j}]|": np.abs(np.asarray(d[f"xi0[{j}]"], dtype=float)) for j in JOINTS})
    return out


def drivers(table: pa.Table, uncertain: list[Uncertain]) -> list[dict[str, Any]]:
    """Spearman rank correlation of each candidate (:func:`candidates`) with min_xi_margin and
    with failing, strongest first: what drives the margin."""
    from scipy.stats import spearmanr

    d = table.to_pydict()
    keep = np.array([m != WORKER_DIED for m in d["message"]], dtype=bool)
    margin = np.asarray(d["min_xi_margin"], dtype=float)[keep]
    failed = ~np.asarray(d["completed"], dtype=bool)[keep]
    out = []
    for name, values in candidates(table, uncertain).items():
        x = values[keep]
        ok = ~np.isnan(x)
        if ok.sum() < 3 or np.all(x[ok] == x[ok][0]):
            continue
        both = ok & ~np.isnan(margin)
        rho_m = spearmanr(x[both], margin[both]).statistic if both.sum() >= 3 and np.ptp(margin[both]) > 0 \
            else math.nan
        rho_f = spearmanr(x[ok], failed[ok]).statistic if failed[ok].any() and not failed[ok].all() else math.nan
        out.append({"parameter": name, "spearman_min_xi_margin": _finite(rho_m), "spearman_failed": _finite(rho_f)})
    out.sort(key=lambda e: -max(abs(e["spearman_min_xi_margin"] or 0), abs(e["spearman_failed"] or 0)))
    return out


def summarize(table: pa.Table, manifest: dict[str, Any], uncertain: list[Uncertain]) -> dict[str, Any]:
    """summary.json: counts, the failure rate with its exact interval, the quantiles of the
    margins (over the runs with a result; NaN figures left out), the worst run, the drivers and
    the manifest. A run counts as failed when it did not reach its stop time."""
    d = table.to_pydict()
    died = sum(m == WORKER_DIED for m in d["message"])
    n = len(d["run"]) - died
    failed = sum(1 for c, m in zip(d["completed"], d["message"]) if not c and m != WORKER_DIED)
    keep = np.array([m != WORKER_DIED for m in d["message"]], dtype=bool)
    worst = worst_run(table)
    worst_info = None
    if worst is not None:
        i = d["run"].index(worst)
        worst_info = {"run": worst, "completed": d["completed"][i], "t_end": _finite(d["t_end"][i]),
                      "min_xi_margin": _finite(d["min_xi_margin"][i]), "message": d["message"][i],
                      "parameters": {u.column: d[u.column][i] for u in uncertain}}
    return {
        "runs": len(d["run"]),
        "completed": n - failed,
        "failed": failed,
        "worker_died": died,
        "failure_rate": failed / n if n else None,
        "failure_rate_ci95": failure_interval(failed, n),
        "min_margin_quantiles": {str(j): _quantiles(np.asarray(d[f"min_margin[{j}]"], dtype=float)[keep])
                                 for j in JOINTS},
        "min_xi_margin_quantiles": _quantiles(np.asarray(d["min_xi_margin"], dtype=float)[keep]),
        "worst_run": worst_info,
        "drivers": drivers(table, uncertain),
        "wall_s_per_run_median": _finite(np.nanmedian(np.asarray(d["wall_s"], dtype=float)[keep])) if n else None,
        "manifest": manifest,
    }


def write_summary(out: Path, summary: dict[str, Any]) -> Path:
    path = out / SUMMARY
    path.write_text(json.dumps(summary, indent=2, allow_nan=False) + "\n", encoding="utf-8")
    return path
