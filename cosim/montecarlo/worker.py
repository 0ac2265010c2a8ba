"""What a worker process does: its FMUs loaded once, instances reused, batches of runs.

The FMUs arrive with the study's worker plugin (``cosim.montecarlo.shipping``), which calls
:func:`install` once per worker process with the paths it extracted them to. Everything a run
needs that does not depend on its parameters lives in :class:`WorkerFmus` for the life of the
process: the loaded units, their descriptions, the loop's wiring, the preallocated rows, and
a pool of instance pairs. A pair is reused across runs with fmi2Reset, which returns an
instance to what fmi2Instantiate gave (docs/interface.md, tested bit-equal to a fresh one); one
that the FMU no longer resets (after fmi2Fatal) is freed and instantiated anew. Each run gets
its own :class:`~cosim.fmu.FmuLog`.

A run never raises: an FMU that stops it, a sampled value a scenario cannot take, even a bug
here, all become its row with the message.
"""

from __future__ import annotations

import math
import queue
import time as _time
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..claims import voltage_limits
from ..driver import (GET_ALL, GET_U, PLANT_COLUMNS, SET_MEASURED, UNITS, InstancePair, LoopEnd, Progress, Rows,
                      Wiring, failure_report, gauss_seidel_loop, plan_run)
from ..fmu import FmuFailure, FmuLog, FmuUnit
from ..modeldesc import ModelDescription
from ..scenario import Scenario, Value, effective_parameters, resolve, with_default_experiment
from ..schedule import Schedule
from .metrics import FIGURE_COLUMNS, failing_row, run_figures
from .uncertainty import apply_values

#: Calls of the controller at a communication point, after the plant's outputs there were read.
_AT_A_POINT = (SET_MEASURED, GET_U, GET_ALL)
WORKER_DIED = "worker died"


class ReusablePair(InstancePair):
    """An :class:`~cosim.driver.InstancePair` whose instances outlive a run: :meth:`prepare`
    resets (or first instantiates) them, sets a run's values and initializes them."""

    def __init__(self, plant: FmuUnit, controller: FmuUnit) -> None:
        super().__init__(plant, controller, {}, 0.0, FmuLog())

    def prepare(self, settings, stop_time: float, log: FmuLog) -> None:
        self.settings, self.stop_time, self.log, self.failed_unit = settings, stop_time, log, None
        try:
            for role in UNITS:
                inst = self.instances.get(role)
                if inst is not None and not inst.reset(log):
                    inst.free(terminate=False)
                    del self.instances[role]
                if role not in self.instances:
                    self.instances[role] = self.units[role].instantiate(role, log)
            for role in UNITS:
                self.instances[role].set_values(settings[role])
                self.instances[role].initialize(stop_time)
        except FmuFailure as e:
            self.failed_unit = e.unit
            raise


@dataclass
class RunOutcome:
    """What one closed loop gave."""

    completed: bool
    t_end: float
    message: str
    figures: dict[str, float]
    loop_s: float


#: The engines: the fmpy driver's loop (ctypes calls from Python) and the same loop compiled.
ENGINES = ("compiled", "fmpy")


class WorkerFmus:
    """The FMUs of one study in one worker process, and the engine's loop."""

    def __init__(self, plant_path: str, controller_path: str, engine: str = "compiled") -> None:
        if engine not in ENGINES:
            raise ValueError(f"engine must be one of {ENGINES}, got {engine!r}")
        self.units = {"plant": FmuUnit(plant_path, "plant"), "controller": FmuUnit(controller_path, "controller")}
        self.descriptions: dict[str, ModelDescription] = {r: u.md for r, u in self.units.items()}
        self.wiring = Wiring(self.units["plant"], self.units["controller"])
        self.engine = engine
        if engine == "compiled":
            from .compiled_loop import CompiledLoop

            compiled = CompiledLoop(self.units["plant"], self.units["controller"], self.wiring)
            self._loop = lambda pair, rows, plan: compiled(pair, rows, plan)
        else:
            wiring = self.wiring
            self._loop = lambda pair, rows, plan: gauss_seidel_loop(pair, wiring, rows, plan,
                                                                    Progress("", plan.n_steps, False))
        self._pairs: queue.SimpleQueue[ReusablePair] = queue.SimpleQueue()  # a worker may run threads
        self._all_pairs: list[ReusablePair] = []
        self._rows: queue.SimpleQueue[Rows] = queue.SimpleQueue()

    def _pair(self) -> ReusablePair:
        try:
            return self._pairs.get_nowait()
        except queue.Empty:
            pair = ReusablePair(self.units["plant"], self.units["controller"])
            self._all_pairs.append(pair)
            return pair

    def _rows_for(self, plan: Schedule) -> Rows:
        try:
            rows = self._rows.get_nowait()
        except queue.Empty:
            return Rows(plan)
        if len(rows.time) < plan.n_rows:
            return Rows(plan)
        return rows

    def close(self) -> None:
        for pair in self._all_pairs:
            pair.close()
        self._all_pairs.clear()

    def closed_loop(self, scenario: Scenario) -> RunOutcome:
        """One run of ``scenario`` on a reused pair, every communication point recorded, and its
        figures (computed before the rows go back to the pool)."""
        scenario = with_default_experiment(scenario, self.descriptions)
        settings = resolve(scenario, self.descriptions)
        plan = plan_run(scenario, record_every=1, fine_until=0.0)
        parameters = effective_parameters(settings, self.descriptions)
        log = FmuLog()
        pair, rows = self._pair(), self._rows_for(plan)
        try:
            t0 = _time.perf_counter()
            try:
                pair.prepare(settings, plan.stop_time, log)
                end = self._loop(pair, rows, plan)
            except FmuFailure as setup_failure:
                end = LoopEnd(0, 0, setup_failure)
            loop_s = _time.perf_counter() - t0
            columns = rows.columns(end.rows)
            if end.failure is None:
                message, t_end = "", plan.stop_time
            else:
                f = end.failure
                last = float(rows.time[end.rows - 1]) if end.rows else None
                message, t_end = failure_report(f, plan, end.steps_done, last), float(f.t)
                if f.unit == "controller" and f.call in _AT_A_POINT:
                    plant_values = dict(zip(PLANT_COLUMNS, (float(x) for x in rows.plant_view)))
                    columns = failing_row(columns, f.t, plant_values, parameters["controller"])
            completed = end.failure is None
            figures = run_figures(columns, completed, plan.stop_time, voltage_limits(parameters["controller"]))
            return RunOutcome(completed, t_end, message, figures, loop_s)
        finally:
            self._pairs.put(pair)
            self._rows.put(rows)

    def warm_up(self, base: Scenario) -> None:
        """Two steps of ``base``: compiles the engine's loop (numba) before the first real run."""
        self.closed_loop(Scenario(name="warm-up", stop_time=2 * base.step_size, step_size=base.step_size))

    def run_row(self, base: Scenario, run: int, values: dict[str, Value], worker: str) -> dict[str, Any]:
        """Run ``run`` and return its row (see cosim.montecarlo.study.table_schema)."""
        t0 = _time.perf_counter()
        row: dict[str, Any] = {"run": run, **values}
        try:
            out = self.closed_loop(apply_values(base, values))
            row.update(completed=out.completed, t_end=out.t_end, message=out.message, **out.figures)
        except Exception as e:  # a value no scenario can take, or a bug: the row says so, the study goes on
            row.update(completed=False, t_end=0.0, message=f"run {run} could not run: {type(e).__name__}: {e}",
                       **{c: math.nan for c in FIGURE_COLUMNS})
        row.update(wall_s=_time.perf_counter() - t0, worker=worker)
        return row


_INSTALLED: dict[str, WorkerFmus] = {}


def install(key: str, plant_path: str, controller_path: str, engine: str, step_size: float) -> None:
    """Called by the worker plugin once per worker process: load the study's FMUs and make the
    engine ready (the compiled loop is compiled here, not in the first run)."""
    if key not in _INSTALLED:
        fmus = WorkerFmus(plant_path, controller_path, engine)
        fmus.warm_up(Scenario(step_size=step_size))
        _INSTALLED[key] = fmus


def uninstall(key: str) -> None:
    fmus = _INSTALLED.pop(key, None)
    if fmus is not None:
        fmus.close()


def installed(key: str) -> WorkerFmus:
    try:
        return _INSTALLED[key]
    except KeyError:
        raise RuntimeError(f"this worker has no FMUs of study {key}: the study's worker plugin did not set it up "
                           f"(see the worker's log)") from None


def run_batch(key: str, base: Scenario, batch: list[tuple[int, dict[str, Value]]]) -> list[dict[str, Any]]:
    """The task: run every (run, values) of ``batch``; one row each, in order."""
    try:
        from distributed import get_worker

        worker = get_worker().address
    except (ImportError, ValueError):  # called outside a worker (tests, the benchmark)
        worker = "local"
    fmus = installed(key)
    return [fmus.run_row(base, run, values, worker) for run, values in batch]
