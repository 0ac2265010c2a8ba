"""Co-simulation master for the plant and controller FMUs: the closed loop, one run at a time.

The FMUs are called through their C functions with ctypes (``cosim.fmu``); :func:`run` takes a
scenario and returns a :class:`RunResult` (the recorded trajectory, or how far it got and why it
stopped). The closed loop of docs/interface.md::

    plant.q[i] -> controller.q[i]   plant.qd[i] -> controller.qd[i]   plant.I[i] -> controller.I[i]
    controller.U[i] -> plant.U[i]

Two orderings of the exchange at each communication point t_k = k h:

``gauss-seidel`` (default, docs/interface.md "The closed loop"; "controller first")
    read plant q, qd, I (t_k) -> set controller inputs -> read controller U (direct
    feedthrough: U(t_k) is computed from the measurements of t_k) -> set plant U ->
    fmi2DoStep(t_k, h) on the controller, then on the plant. U is held over [t_k, t_k + h].
    This is the scheme of the golden co-simulation (case1_cosim_h1e-4.csv.gz).

``jacobi``
    fmi2DoStep(t_k, h) on both units, then exchange: read *all* outputs first (plant y(t_k+1);
    controller U, computed at t_k+1 from the inputs it still holds, y(t_k)), then set all
    inputs. The U that reaches the plant over [t_k, t_k + h] was computed from the
    measurements of t_{k-1}: one step of extra delay, as a parallel master (libcosim, fmpy's
    SSP runner) does it. The exchange at t_0 is done once Gauss-Seidel style so that the start
    is consistent.

What a row of the result holds: ``time`` = t_k; plant columns are the plant outputs at t_k;
controller columns are the controller outputs read at the exchange of t_k (for Gauss-Seidel:
computed from the measurements of t_k; U is the voltage held over [t_k, t_k + h]). The last
row is t = stop_time (one more exchange, no step). For Jacobi, the controller columns are what
the controller published at t_k (computed from the measurements of t_{k-1}).

Recording (``cosim.schedule``): every step while t < ``fine_until`` (default 0.1 s), then every
``record_every`` steps (default: every 1e-4 s). A recorded step costs one GetReal of all 44
controller diagnostics instead of the 3 values of U (U comes first in that value-reference
list, so an unrecorded step reads only the first 3 entries of the same arrays) plus two numpy
row copies.

Speed: every value-reference list and value buffer is a ctypes array built once; the ctypes
functions are called directly; plant outputs are written by GetReal into the very buffer that
SetReal passes to the controller (same order of q, qd, I), so there is no copying. A status is
looked at only when it is not OK (``if st := call(...)``): the slow path decides.
"""

from __future__ import annotations

import os
import sys
import time as _time
from ctypes import c_double
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .fmu import FMI2_DISCARD, FmuFailure, FmuInstance, FmuLog, FmuUnit, LogRecord, existing_fmu, load_unit
from .modeldesc import ModelDescription, ScalarVariable, read_model_description
from .scenario import Scenario, ScenarioError, Value, effective_parameters, resolve, with_default_experiment
from .schedule import Schedule

N_JOINTS = 3
ORDERINGS = ("gauss-seidel", "jacobi")
UNITS = ("plant", "controller")

# ---------------------------------------------------------------------------------------------
# What is exchanged and recorded, with the column names of the golden files
# ---------------------------------------------------------------------------------------------

#: Plant outputs read at every step, in the order of the controller's measurement inputs.
PLANT_OUTPUTS = [f"{v}[{i}]" for v in ("q", "qd", "I") for i in range(1, 4)]
PLANT_COLUMNS = [f"{c}{i}" for c in ("q", "qdot", "I") for i in range(1, 4)]
#: Controller measurement inputs, same order as PLANT_OUTPUTS (the plant buffer is passed as is).
CONTROLLER_INPUTS = PLANT_OUTPUTS
#: Plant inputs set from the controller's first three outputs.
PLANT_INPUTS = [f"U[{i}]" for i in range(1, 4)]
#: Controller outputs recorded; U[1..3] MUST come first (an unrecorded step reads only those).
_CTRL_VECTORS = [  # (FMU base name, column prefix)
    ("U", "U"), ("u", "u"), ("T_d", "T_d"), ("tau_d", "tau_d"), ("e1", "e1_"), ("e2", "e2_"),
    ("e3", "e3_"), ("xi", "xi"), ("alpha", "alpha"), ("x_d", "x_d"), ("k_upper", "k_upper"),
    ("k_lower", "k_lower"), ("Dr_hat", "Dr"), ("Da_hat", "Da"),
]
CONTROLLER_OUTPUTS = [f"{b}[{i}]" for b, _ in _CTRL_VECTORS for i in range(1, 4)] + ["W1_norm", "W2_norm"]
CONTROLLER_COLUMNS = [f"{p}{i}" for _, p in _CTRL_VECTORS for i in range(1, 4)] + ["W1_norm", "W2_norm"]
#: Column order of results and CSVs: the golden continuous file's order.
GOLDEN_ORDER = (
    ["time"] + PLANT_COLUMNS
    + [f"{p}{i}" for p in ("u", "U", "T_d", "e1_", "e2_", "e3_", "k_upper", "k_lower") for i in range(1, 4)]
    + ["W1_norm", "W2_norm"]
    + [f"{p}{i}" for p in ("xi", "alpha", "tau_d", "Dr", "Da", "x_d") for i in range(1, 4)]
)
assert sorted(GOLDEN_ORDER) == sorted(["time"] + PLANT_COLUMNS + CONTROLLER_COLUMNS)
assert PLANT_INPUTS == CONTROLLER_OUTPUTS[:3]

# The calls of the loop, as failure reports name them.
GET_MEASURED, SET_MEASURED = "fmi2GetReal(q, qd, I)", "fmi2SetReal(q, qd, I)"
GET_U, GET_ALL, SET_U, DO_STEP = "fmi2GetReal(U)", "fmi2GetReal(U, diagnostics)", "fmi2SetReal(U)", "fmi2DoStep"

# ---------------------------------------------------------------------------------------------
# The result
# ---------------------------------------------------------------------------------------------


@dataclass
class RunResult:
    """Everything one co-simulation run produced."""

    name: str
    columns: dict[str, np.ndarray]
    status: str  # "ok" or "error"
    message: str  # "" when ok; otherwise which unit failed, when, and the FMU's message
    step_size: float
    stop_time: float
    ordering: str
    steps_done: int
    wall_time: float  # seconds in the stepping loop
    setup_time: float  # seconds to instantiate, set parameters and initialize
    parameters: dict[str, dict[str, Value]] = field(default_factory=dict)
    failed_unit: str | None = None
    failed_call: str | None = None
    failed_time: float | None = None
    log: list[LogRecord] = field(default_factory=list)
    record_every: int = 1
    fine_until: float = 0.1

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    def __getitem__(self, column: str) -> np.ndarray:
        return self.columns[column]

    @property
    def time(self) -> np.ndarray:
        return self.columns["time"]

    def summary(self) -> str:
        n = len(self.time)
        head = (f"{self.name}: h = {self.step_size:g} s, {self.ordering}, {self.steps_done} steps, "
                f"{n} rows, loop {self.wall_time:.2f} s")
        return head if self.ok else f"{head}\n  STOPPED: {self.message}"


# ---------------------------------------------------------------------------------------------
# The pieces of a run
# ---------------------------------------------------------------------------------------------


def read_descriptions(plant_fmu: str | Path, controller_fmu: str | Path) -> dict[str, ModelDescription]:
    """Both model descriptions, read from the .fmu zips (nothing extracted or loaded)."""
    return {"plant": read_model_description(existing_fmu(plant_fmu, "plant")),
            "controller": read_model_description(existing_fmu(controller_fmu, "controller"))}


class Wiring:
    """The value references of the loop's connections, as ctypes arrays built once."""

    def __init__(self, plant: FmuUnit, controller: FmuUnit) -> None:
        self.plant_out = plant.value_references(PLANT_OUTPUTS)
        self.controller_in = controller.value_references(CONTROLLER_INPUTS)
        self.controller_out = controller.value_references(CONTROLLER_OUTPUTS)
        self.plant_in = plant.value_references(PLANT_INPUTS)


def plan_run(scenario: Scenario, record_every: int | None = None, fine_until: float = 0.1) -> Schedule:
    """The run's schedule (``scenario`` with its stop time and step size given); ScenarioError if
    its rows would not fit in memory (they are preallocated: more than half of this machine's
    memory is refused)."""
    try:
        plan = Schedule.plan(scenario.step_size, scenario.stop_time, record_every, fine_until)
    except ValueError as e:
        raise ScenarioError(f"scenario {scenario.name!r}: {e}") from None
    need = plan.n_rows * (1 + len(PLANT_OUTPUTS) + len(CONTROLLER_OUTPUTS)) * 8
    try:
        limit = os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE") // 2
    except (ValueError, OSError):  # pragma: no cover - not a POSIX system
        limit = need
    if need > limit:
        raise ScenarioError(
            f"scenario {scenario.name!r}: stop_time {plan.stop_time:g} s at h = {plan.step_size:g} s is "
            f"{plan.n_steps} steps and {plan.n_rows} recorded rows ({need / 2**30:.1f} GiB), more than half this "
            f"machine's memory: record fewer rows (--record-every) or shorten the run")
    return plan


class Rows:
    """The exchange buffers and the preallocated result rows."""

    def __init__(self, schedule: Schedule) -> None:
        n_p, n_c, n = len(PLANT_OUTPUTS), len(CONTROLLER_OUTPUTS), schedule.n_rows
        self.plant_buffer = (c_double * n_p)()
        self.controller_buffer = (c_double * n_c)()
        self.plant_view = np.ctypeslib.as_array(self.plant_buffer)
        self.controller_view = np.ctypeslib.as_array(self.controller_buffer)
        # Column-major: each result column is then a contiguous view (no copy at the end).
        self.time = np.empty(n)
        self.plant = np.empty((n, n_p), order="F")
        self.controller = np.empty((n, n_c), order="F")

    def columns(self, n: int) -> dict[str, np.ndarray]:
        """The first ``n`` rows, by column, in GOLDEN_ORDER."""
        cols = {"time": self.time[:n]}
        for j, name in enumerate(PLANT_COLUMNS):
            cols[name] = self.plant[:n, j]
        for j, name in enumerate(CONTROLLER_COLUMNS):
            cols[name] = self.controller[:n, j]
        return {name: cols[name] for name in GOLDEN_ORDER}


class InstancePair:
    """Both units instantiated, given the scenario's values and initialized (``with`` block);
    freed on exit, the one that failed without fmi2Terminate."""

    def __init__(self, plant: FmuUnit, controller: FmuUnit, settings: dict[str, list[tuple[ScalarVariable, Value]]],
                 stop_time: float, log: FmuLog) -> None:
        self.units = {"plant": plant, "controller": controller}
        self.settings, self.stop_time, self.log = settings, stop_time, log
        self.instances: dict[str, FmuInstance] = {}
        self.failed_unit: str | None = None

    @property
    def plant(self) -> FmuInstance:
        return self.instances["plant"]

    @property
    def controller(self) -> FmuInstance:
        return self.instances["controller"]

    def __enter__(self) -> InstancePair:
        try:
            for role in UNITS:
                self.instances[role] = self.units[role].instantiate(role, self.log)
            for role in UNITS:
                self.instances[role].set_values(self.settings[role])
                self.instances[role].initialize(self.stop_time)
        except BaseException as e:  # an interrupt too: nothing instantiated is left behind
            if isinstance(e, FmuFailure):
                self.failed_unit = e.unit
            self.close()
            raise
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def close(self) -> None:
        for role, inst in self.instances.items():
            inst.free(terminate=role != self.failed_unit)

    def on_status(self, status: int, role: str, call: str, t: float) -> None:
        """A call returned non-OK: a warning passes (it is in the log), the rest stop the run."""
        if status >= FMI2_DISCARD:
            raise self.instances[role].failure(status, call, t)


class Progress:
    """A single updating line on stderr: at every 2 % of the steps, or after 1 s without one
    (but not more often than every 0.1 s). Checked only every ``check_every`` steps."""

    def __init__(self, name: str, n_steps: int, enabled: bool) -> None:
        self.name, self.n, self.enabled = name, n_steps, enabled
        self.t0 = self.last = _time.perf_counter()
        self.last_frac = 0.0
        self.check_every = max(1, min(n_steps // 200, 1000))

    def update(self, k: int, t: float) -> None:
        if not self.enabled:
            return
        now = _time.perf_counter()
        frac = k / self.n
        if now - self.last < 0.1 or (frac - self.last_frac < 0.02 and now - self.last < 1.0):
            return
        self.last, self.last_frac = now, frac
        eta = (now - self.t0) * (1 - frac) / frac if frac > 0 else float("nan")
        sys.stderr.write(f"\r  {self.name}: t = {t:8.4f} s  {100 * frac:5.1f} %  ({now - self.t0:5.1f} s, ~{eta:4.0f} s left)   ")
        sys.stderr.flush()

    def done(self, msg: str) -> None:
        if self.enabled:
            sys.stderr.write(f"\r  {self.name}: {msg}" + " " * 30 + "\n")
            sys.stderr.flush()


@dataclass
class LoopEnd:
    """How a stepping loop ended: steps completed, rows written, and the failure if it stopped."""

    steps_done: int
    rows: int
    failure: FmuFailure | None


# ---------------------------------------------------------------------------------------------
# The two stepping loops. Each is one function of local variables: attribute look-ups and
# calls inside the loop are what a Python master pays for per step.
# ---------------------------------------------------------------------------------------------


def gauss_seidel_loop(pair: InstancePair, wiring: Wiring, rows: Rows, plan: Schedule, progress: Progress) -> LoopEnd:
    """At each t_k: exchange (plant -> controller -> plant), record, step controller then plant."""
    cp, cc = pair.plant.handle, pair.controller.handle
    plant, ctrl = pair.plant.unit, pair.controller.unit
    p_get, p_set, p_step = plant.GetReal, plant.SetReal, plant.DoStep
    c_get, c_set, c_step = ctrl.GetReal, ctrl.SetReal, ctrl.DoStep
    p_out, c_in, c_out, p_in = wiring.plant_out, wiring.controller_in, wiring.controller_out, wiring.plant_in
    pbuf, cbuf, pview, cview = rows.plant_buffer, rows.controller_buffer, rows.plant_view, rows.controller_view
    T, P, C = rows.time, rows.plant, rows.controller
    n_p, n_c = len(pbuf), len(cbuf)
    h, n_steps, last_k, h_last = plan.step_size, plan.n_steps, plan.n_steps - 1, plan.last_step
    fine, every = plan.fine_steps, plan.record_every
    on_status = pair.on_status
    next_check = progress.check_every
    rec = k = 0
    t = 0.0
    try:
        # A failure in iteration k leaves k steps done (the plant's DoStep is its last call).
        for k in range(n_steps):
            t = k * h
            record = k < fine or k % every == 0
            if st := p_get(cp, p_out, n_p, pbuf):
                on_status(st, "plant", GET_MEASURED, t)
            if st := c_set(cc, c_in, n_p, pbuf):
                on_status(st, "controller", SET_MEASURED, t)
            # U first in c_out: an unrecorded step reads just U[1..3] into cbuf[0:3].
            if st := c_get(cc, c_out, n_c if record else 3, cbuf):
                on_status(st, "controller", GET_U, t)
            if st := p_set(cp, p_in, 3, cbuf):
                on_status(st, "plant", SET_U, t)
            if record:
                T[rec] = t
                P[rec] = pview
                C[rec] = cview
                rec += 1
            step = h if k != last_k else h_last
            if st := c_step(cc, t, step, 1):
                on_status(st, "controller", DO_STEP, t)
            if st := p_step(cp, t, step, 1):
                on_status(st, "plant", DO_STEP, t)
            if k == next_check:
                next_check += progress.check_every
                progress.update(k, t)
        # The last row, at t = stop: one more exchange, no step.
        k = n_steps
        t = plan.stop_time
        if st := p_get(cp, p_out, n_p, pbuf):
            on_status(st, "plant", GET_MEASURED, t)
        if st := c_set(cc, c_in, n_p, pbuf):
            on_status(st, "controller", SET_MEASURED, t)
        if st := c_get(cc, c_out, n_c, cbuf):
            on_status(st, "controller", GET_ALL, t)
        T[rec], P[rec], C[rec] = t, pview, cview
        rec += 1
    except FmuFailure as failure:
        return LoopEnd(k, rec, failure)
    return LoopEnd(n_steps, rec, None)


def jacobi_loop(pair: InstancePair, wiring: Wiring, rows: Rows, plan: Schedule, progress: Progress) -> LoopEnd:
    """A consistent exchange at t_0; then at each t_k: record, step both, read all outputs, set
    all inputs."""
    cp, cc = pair.plant.handle, pair.controller.handle
    plant, ctrl = pair.plant.unit, pair.controller.unit
    p_get, p_set, p_step = plant.GetReal, plant.SetReal, plant.DoStep
    c_get, c_set, c_step = ctrl.GetReal, ctrl.SetReal, ctrl.DoStep
    p_out, c_in, c_out, p_in = wiring.plant_out, wiring.controller_in, wiring.controller_out, wiring.plant_in
    pbuf, cbuf, pview, cview = rows.plant_buffer, rows.controller_buffer, rows.plant_view, rows.controller_view
    T, P, C = rows.time, rows.plant, rows.controller
    n_p, n_c = len(pbuf), len(cbuf)
    h, n_steps, last_k, h_last, stop = plan.step_size, plan.n_steps, plan.n_steps - 1, plan.last_step, plan.stop_time
    fine, every = plan.fine_steps, plan.record_every
    on_status = pair.on_status
    next_check = progress.check_every
    rec = done = 0
    t = 0.0
    try:
        if st := p_get(cp, p_out, n_p, pbuf):
            on_status(st, "plant", GET_MEASURED, t)
        if st := c_set(cc, c_in, n_p, pbuf):
            on_status(st, "controller", SET_MEASURED, t)
        if st := c_get(cc, c_out, n_c, cbuf):
            on_status(st, "controller", GET_ALL, t)
        if st := p_set(cp, p_in, 3, cbuf):
            on_status(st, "plant", SET_U, t)
        for k in range(n_steps):
            t = k * h
            if k < fine or k % every == 0:
                T[rec] = t
                P[rec] = pview
                C[rec] = cview
                rec += 1
            step = h if k != last_k else h_last
            if st := c_step(cc, t, step, 1):
                on_status(st, "controller", DO_STEP, t)
            if st := p_step(cp, t, step, 1):
                on_status(st, "plant", DO_STEP, t)
            done = k + 1
            t = done * h if k != last_k else stop
            # The next exchange is a row: read every controller output, not only U.
            row_next = done < fine or done % every == 0 or k == last_k
            # Read everything first (the controller still holds y(t_k)), then set.
            if st := p_get(cp, p_out, n_p, pbuf):
                on_status(st, "plant", GET_MEASURED, t)
            if st := c_get(cc, c_out, n_c if row_next else 3, cbuf):
                on_status(st, "controller", GET_U, t)
            if st := c_set(cc, c_in, n_p, pbuf):
                on_status(st, "controller", SET_MEASURED, t)
            if st := p_set(cp, p_in, 3, cbuf):
                on_status(st, "plant", SET_U, t)
            if k == next_check:
                next_check += progress.check_every
                progress.update(k, t)
        T[rec], P[rec], C[rec] = stop, pview, cview
        rec += 1
    except FmuFailure as failure:
        return LoopEnd(done, rec, failure)
    return LoopEnd(done, rec, None)


LOOPS = {"gauss-seidel": gauss_seidel_loop, "jacobi": jacobi_loop}


def failure_report(failure: FmuFailure, plan: Schedule, steps_done: int, last_row_time: float | None) -> str:
    """One paragraph: which unit, which call, when, what the FMU said, and what is kept."""
    says = failure.fmu_says().rstrip()
    end = "" if says.endswith((".", "!", "?")) else "."
    kept = (f"Rows up to t = {last_row_time:.6g} s are kept." if last_row_time is not None
            else "There are no rows (it failed before the first).")
    return (f"{failure.unit} FMU failed in {failure.call} at t = {failure.t:.6g} s "
            f"(after {steps_done} of {plan.n_steps} steps, h = {plan.step_size:g} s); FMU says: {says}{end} {kept}")


# ---------------------------------------------------------------------------------------------
# One run
# ---------------------------------------------------------------------------------------------


def run(
    plant_fmu: str | Path,
    controller_fmu: str | Path,
    scenario: Scenario,
    *,
    ordering: str = "gauss-seidel",
    record_every: int | None = None,
    fine_until: float = 0.1,
    progress: bool = True,
    echo_log: bool = False,
) -> RunResult:
    """Run one scenario through the closed loop and return what was recorded.

    The scenario is checked against both model descriptions (read from the .fmu zips) before
    anything is extracted or instantiated (a stop time or step size it leaves open is the FMUs'
    DefaultExperiment's); a bad one raises :class:`~cosim.scenario.ScenarioError`.
    A failing FMU call does not raise: the result has ``status == "error"``, the failing unit,
    call and time, the FMU's log message, and every row recorded up to the failure. The FMU
    log of the run (``result.log``) holds this run's messages only.
    """
    if ordering not in ORDERINGS:
        raise ValueError(f"ordering must be one of {ORDERINGS}, got {ordering!r}")
    descriptions = read_descriptions(plant_fmu, controller_fmu)
    scenario = with_default_experiment(scenario, descriptions)
    settings = resolve(scenario, descriptions)
    plan = plan_run(scenario, record_every, fine_until)
    rows = Rows(plan)
    plant, ctrl = load_unit(plant_fmu, "plant"), load_unit(controller_fmu, "controller")
    wiring = Wiring(plant, ctrl)
    result = RunResult(
        name=scenario.name, columns={}, status="ok", message="", step_size=plan.step_size,
        stop_time=plan.stop_time, ordering=ordering, steps_done=0, wall_time=0.0, setup_time=0.0,
        parameters=effective_parameters(settings, descriptions), record_every=plan.record_every,
        fine_until=fine_until,
    )
    log = FmuLog(echo=echo_log)
    prog = Progress(scenario.name, plan.n_steps, progress)
    t_setup = _time.perf_counter()
    try:
        with InstancePair(plant, ctrl, settings, plan.stop_time, log) as pair:
            result.setup_time = _time.perf_counter() - t_setup
            t_loop = _time.perf_counter()
            end = LOOPS[ordering](pair, wiring, rows, plan, prog)
            result.wall_time = _time.perf_counter() - t_loop
            pair.failed_unit = end.failure.unit if end.failure else None
    except FmuFailure as setup_failure:  # instantiation, parameters or initialization
        result.setup_time = _time.perf_counter() - t_setup
        end = LoopEnd(0, 0, setup_failure)
    result.steps_done = end.steps_done
    result.columns = rows.columns(end.rows)
    result.log = log.records
    if end.failure is None:
        prog.done(f"done, {plan.n_steps} steps in {result.wall_time:.2f} s")
    else:
        f = end.failure
        result.status = "error"
        result.failed_unit, result.failed_call, result.failed_time = f.unit, f.call, f.t
        result.message = failure_report(f, plan, end.steps_done, float(rows.time[end.rows - 1]) if end.rows else None)
        prog.done(f"STOPPED at t = {f.t:.6g} s ({f.unit})")
    return result

