"""A study from start to end: draw, check, distribute on Dask, collect, write.

The driver draws every run's values (they depend on (seed, run) only), asks the FMUs about
every range's ends, and writes the manifest. It then starts a ``distributed.LocalCluster`` of
single-threaded worker processes, or connects to an existing scheduler, ships the FMUs and the
code with one worker plugin (``shipping``), and submits the runs that have no row yet in
batches of consecutive runs: one task per batch, so that the scheduler handles tens of tasks
per worker, not thousands. Each finished batch is written to its part at once; a batch whose
workers died more often than the scheduler allows (``distributed.scheduler.allowed-failures``)
becomes rows with message "worker died", and the study goes on. Dask itself reruns the tasks
of a worker that died elsewhere, and the driver keeps one result per batch, so every run is
in the table once.
"""

from __future__ import annotations

import hashlib
import logging
import math
import sys
import time as _time
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterator

from ..driver import read_descriptions
from ..scenario import Scenario, Value, effective_parameters, resolve
from . import study as st
from .uncertainty import Uncertain, UncertaintySpec, draw_run, value_range

ENGINE_DESCRIPTION = {"compiled": "the driver's Gauss-Seidel loop compiled with numba (cosim.montecarlo.compiled_loop)",
                      "fmpy": "the fmpy driver's Gauss-Seidel loop (cosim.driver, ctypes calls from Python)"}
#: A batch aims at this many seconds of work (a few per worker keeps the load balanced and a
#: lost worker costs little), and each worker gets at least BATCHES_PER_WORKER batches.
BATCH_SECONDS = 5.0
BATCHES_PER_WORKER = 4
#: Each engine's cost per communication step with every point recorded, on an idle core (the
#: fmpy loop: BENCHMARKS.md, row (c); the compiled one: benches/python/montecarlo_bench.py).
STEP_SECONDS = {"compiled": 1.5e-6, "fmpy": 7.5e-6}


@dataclass
class StudyConfig:
    plant_fmu: Path
    controller_fmu: Path
    base: Scenario
    spec: UncertaintySpec
    uncertain: list[Uncertain]
    runs: int
    seed: int
    out: Path
    workers: int | None = None
    scheduler: str | None = None
    resume: bool = False
    batch_size: int | None = None
    progress: bool = True
    engine: str = "compiled"


@dataclass
class StudyResult:
    table: Any  # pyarrow.Table
    summary: dict[str, Any]
    computed: int
    compute_wall_s: float
    n_workers: int
    written: list[Path] = field(default_factory=list)


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _scenario_dict(sc: Scenario) -> dict[str, Any]:
    return {"name": sc.name, "description": sc.description, "stop_time": sc.stop_time, "step_size": sc.step_size,
            "plant": dict(sc.plant), "controller": dict(sc.controller)}


def manifest(cfg: StudyConfig) -> dict[str, Any]:
    descriptions = read_descriptions(cfg.plant_fmu, cfg.controller_fmu)
    return {
        "format": st.FORMAT,
        "seed": cfg.seed,
        "runs": cfg.runs,
        "base_scenario": _scenario_dict(cfg.base),
        "uncertainty": cfg.spec.to_dict(),
        "uncertain": [{"column": u.column, "distribution": u.dist.to_dict(), "base": u.base} for u in cfg.uncertain],
        "fmus": {role: {"guid": descriptions[role].guid, "sha256": _sha256(path)}
                 for role, path in (("plant", cfg.plant_fmu), ("controller", cfg.controller_fmu))},
        "engine": {"name": cfg.engine, "loop": ENGINE_DESCRIPTION[cfg.engine], "ordering": "gauss-seidel",
                   "recording": "every communication point"},
    }


def draw_all(cfg: StudyConfig, runs: list[int]) -> list[tuple[int, dict[str, Value]]]:
    descriptions = read_descriptions(cfg.plant_fmu, cfg.controller_fmu)
    base_controller = effective_parameters(resolve(cfg.base, descriptions), descriptions)["controller"]
    return [(r, draw_run(cfg.uncertain, base_controller, cfg.seed, r)) for r in runs]


def batch_size(cfg: StudyConfig, todo: int, n_workers: int) -> int:
    if cfg.batch_size:
        return cfg.batch_size
    by_column = {u.column: u for u in cfg.uncertain}
    stop, h = cfg.base.stop_time, cfg.base.step_size
    if "experiment.stop_time" in by_column:
        stop = max(map(float, value_range(by_column["experiment.stop_time"], cfg.uncertain, {})))
    if "experiment.step_size" in by_column:
        ends = [float(x) for x in value_range(by_column["experiment.step_size"], cfg.uncertain, {})]
        h = math.sqrt(min(ends) * max(ends))
    steps = stop / h
    run_s = max(steps * STEP_SECONDS[cfg.engine], 1e-3)
    by_time = max(1, round(BATCH_SECONDS / run_s))
    by_balance = max(1, math.ceil(todo / (BATCHES_PER_WORKER * max(1, n_workers))))
    return min(by_time, by_balance)


def code_and_fmus(cfg: StudyConfig) -> tuple[bytes, dict[str, bytes]]:
    from .shipping import package_zip

    package_dir = Path(__file__).resolve().parent.parent
    return package_zip(package_dir), {"plant": cfg.plant_fmu.read_bytes(), "controller": cfg.controller_fmu.read_bytes()}


@contextmanager
def dask_client(workers: int | None, scheduler: str | None) -> Iterator[Any]:
    """A Client on a new LocalCluster of ``workers`` single-threaded processes, or on the
    cluster of ``scheduler``."""
    from distributed import Client, LocalCluster

    if scheduler:
        try:
            client = Client(scheduler, timeout="30s")
        except (OSError, TimeoutError) as e:
            raise ConnectionError(f"cannot reach the Dask scheduler at {scheduler}: {e}") from None
        try:
            yield client
        finally:
            client.close()
        return
    import os

    import warnings

    n = workers or os.cpu_count() or 1
    with warnings.catch_warnings():
        # With the dashboard off, the scheduler's small HTTP server (health, metrics) still
        # tries port 8787 and says so when another cluster holds it; it then takes a free one.
        warnings.filterwarnings("ignore", message="Port .* is already in use", category=UserWarning)
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
                               host="127.0.0.1", scheduler_port=0, silence_logs=logging.ERROR)
    try:
        client = Client(cluster)
        try:
            yield client
        finally:
            client.close()
    finally:
        cluster.close()


class _Progress:
    def __init__(self, total: int, done: int, enabled: bool) -> None:
        from tqdm import tqdm

        self.bar = tqdm(total=total, initial=done, unit="run", desc="montecarlo", file=sys.stderr,
                        disable=not enabled, dynamic_ncols=True, smoothing=0.05)
        self.failed = 0

    def add(self, rows: list[dict[str, Any]]) -> None:
        self.failed += sum(1 for r in rows if not r["completed"])
        self.bar.set_postfix(failed=self.failed, refresh=False)
        self.bar.update(len(rows))

    def close(self) -> None:
        self.bar.close()


def compute(cfg: StudyConfig, pending: list[tuple[int, dict[str, Value]]], done: int, schema) -> tuple[int, float, int]:
    """Run ``pending`` on Dask, writing each batch's part as it finishes. Returns (runs
    computed, wall seconds from the first submission to the last result, workers)."""
    import cloudpickle
    from distributed import as_completed
    from distributed.scheduler import KilledWorker

    from . import shipping

    cloudpickle.register_pickle_by_value(shipping)
    code, fmus = code_and_fmus(cfg)
    with dask_client(cfg.workers, cfg.scheduler) as client:
        if cfg.scheduler:
            try:
                client.wait_for_workers(1, timeout=60)
            except TimeoutError:
                raise ConnectionError(f"the Dask scheduler at {cfg.scheduler} has no worker (waited 60 s): start "
                                      f"some with `dask worker {cfg.scheduler}`") from None
        plugin = shipping.StudyShipment(code, fmus, cfg.engine, cfg.base.step_size)
        try:
            client.register_plugin(plugin)
        except Exception as e:  # the worker's own exception, raised again here
            raise RuntimeError(f"the workers could not set up the study's FMUs: {type(e).__name__}: {e}") from None
        n_workers = sum(client.nthreads().values())
        size = batch_size(cfg, len(pending), n_workers)
        batches = [pending[i:i + size] for i in range(0, len(pending), size)]
        progress = _Progress(cfg.runs, done, cfg.progress)
        t0 = _time.perf_counter()
        base = {k: getattr(cfg.base, k) for k in ("name", "description", "stop_time", "step_size", "plant",
                                                  "controller", "source")}
        task = shipping.batch_task()
        futures = {client.submit(task, plugin.key, base, b, pure=False,
                                 key=f"montecarlo-runs-{b[0][0]}-{b[-1][0]}-{plugin.key}-{_time.time_ns()}"): b
                   for b in batches}
        computed = 0
        try:
            for fut in as_completed(futures):
                batch = futures[fut]
                if fut.status == "error":
                    exc = fut.exception()
                    if not isinstance(exc, KilledWorker):
                        raise RuntimeError(f"the batch of runs {batch[0][0]}..{batch[-1][0]} failed on its worker: "
                                           f"{type(exc).__name__}: {exc}")
                    rows = st.died_rows(batch)
                    st.write_part(cfg.out, rows, schema, kind="died")
                else:
                    rows = fut.result()
                    st.write_part(cfg.out, rows, schema)
                    computed += len(rows)
                progress.add(rows)
                fut.release()
        finally:
            progress.close()
            client.cancel(list(futures))
        return computed, _time.perf_counter() - t0, n_workers


def run_study(cfg: StudyConfig) -> StudyResult:
    """The study (checks already done): manifest, the missing runs, table, summary."""
    man = manifest(cfg)
    st.open_study(cfg.out, man, cfg.resume)
    schema = st.table_schema(cfg.uncertain)
    existing = st.read_parts(cfg.out, schema, drop_died=True)
    have = set(existing.column("run").to_pylist())
    extra = sorted(r for r in have if r >= cfg.runs)
    if extra:
        raise st.StudyError(f"{cfg.out} holds runs beyond --runs {cfg.runs} (e.g. {extra[0]})")
    todo = [r for r in range(cfg.runs) if r not in have]
    computed, wall, n_workers = 0, 0.0, 0
    if todo:
        computed, wall, n_workers = compute(cfg, draw_all(cfg, todo), len(have), schema)
    table = st.assemble(st.read_parts(cfg.out, schema), cfg.runs)
    written = [st.write_table(cfg.out, table)]
    summary = st.summarize(table, man, cfg.uncertain)
    summary["computed_now"] = computed
    summary["compute_wall_s"] = wall
    summary["workers"] = n_workers
    written.append(st.write_summary(cfg.out, summary))
    return StudyResult(table, summary, computed, wall, n_workers, written)
