"""Co-simulation master for the plant and controller FMUs, on fmpy's low-level ``FMU2Slave``.

The closed loop of INTERFACE.md::

    plant.q[i] -> controller.q[i]   plant.qd[i] -> controller.qd[i]   plant.I[i] -> controller.I[i]
    controller.U[i] -> plant.U[i]

Two orderings of the exchange at each communication point t_k = k h:

``gauss-seidel`` (default, INTERFACE.md "The closed loop"; "controller first")
    read plant q, qd, I (t_k) -> set controller inputs -> read controller U (direct
    feedthrough: U(t_k) is computed from the measurements of t_k) -> set plant U ->
    fmi2DoStep(t_k, h) on the controller, then on the plant. U is held over [t_k, t_k + h].
    This is the scheme of golden/case1_cosim_h1e-4.csv.gz.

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

Recording: every step while t < ``fine_until`` (default 0.1 s, where the fast transient is),
then every ``record_every`` steps (default: the number of steps in 1e-4 s, i.e. every step at
h = 1e-4). A recorded step costs one GetReal of all 44 controller diagnostics instead of the
3 values of U (U comes first in that value-reference list, so an unrecorded step reads only
the first 3 entries of the same arrays) plus two numpy row copies.

Speed: every value-reference list and value buffer is a ctypes array built once; the ctypes
functions are called directly (no per-call list building or exception machinery of fmpy's
``getReal``/``setReal``); plant outputs are written by GetReal into the very buffer that
SetReal passes to the controller (same order of q, qd, I), so there is no copying.
"""

from __future__ import annotations

import atexit
import ctypes
import math
import shutil
import sys
import tempfile
import time as _time
import zipfile
from ctypes import POINTER, byref, c_char_p, c_double, c_int, c_size_t, c_uint, c_void_p
from dataclasses import dataclass, field
from pathlib import Path
import numpy as np

from .modeldesc import ModelDescription, ScalarVariable, read_model_description
from .scenario import Scenario, Value, effective_parameters, resolve

N_JOINTS = 3
ORDERINGS = ("gauss-seidel", "jacobi")

FMI2_OK, FMI2_WARNING, FMI2_DISCARD, FMI2_ERROR, FMI2_FATAL, FMI2_PENDING = range(6)
STATUS_NAMES = ("OK", "Warning", "Discard", "Error", "Fatal", "Pending")
FMI2_COSIMULATION = 1

# ---------------------------------------------------------------------------------------------
# What is recorded, with the column names of the golden files (golden/README.md).
# ---------------------------------------------------------------------------------------------

#: Plant outputs read at every step, in the order of the controller's measurement inputs.
PLANT_OUTPUTS = [f"{v}[{i}]" for v in ("q", "qd", "I") for i in range(1, 4)]
PLANT_COLUMNS = [f"{c}{i}" for c in ("q", "qdot", "I") for i in range(1, 4)]
#: Controller measurement inputs, same order as PLANT_OUTPUTS (the plant buffer is passed as is).
CONTROLLER_INPUTS = PLANT_OUTPUTS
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

# ---------------------------------------------------------------------------------------------
# FMU logger: one C callback for every instance (fmpy's variadic-format proxy keeps a single
# global Python logger, so there must be exactly one), dispatching into a per-run list.
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class LogRecord:
    instance: str
    status: int
    category: str
    message: str

    def __str__(self) -> str:
        return f"[{self.instance}] {STATUS_NAMES[self.status] if 0 <= self.status < 6 else self.status}: {self.message}"


_LOG: list[LogRecord] = []
_ECHO_LOG = False


def _decode(b: bytes | None) -> str:
    return b.decode("utf-8", errors="replace") if b else ""


def _logger(env: int | None, instance: bytes | None, status: int, category: bytes | None, message: bytes | None) -> None:
    # Must never raise into C.
    try:
        rec = LogRecord(_decode(instance), int(status), _decode(category), _decode(message))
        _LOG.append(rec)
        if _ECHO_LOG:
            print(str(rec), file=sys.stderr)
    except Exception:  # pragma: no cover - defensive
        pass


def _make_callbacks():  # -> fmpy.fmi2.fmi2CallbackFunctions
    from fmpy.fmi2 import fmi2CallbackFunctions, fmi2CallbackLoggerTYPE

    cb = fmi2CallbackFunctions()
    cb.logger = fmi2CallbackLoggerTYPE(_logger)
    # NULL allocateMemory/freeMemory: the FMUs declare canNotUseMemoryManagementFunctions.
    cb.componentEnvironment = None
    try:  # fmpy's C proxy formats printf-style messages before they reach Python
        from fmpy.logging import addLoggerProxy

        addLoggerProxy(byref(cb))
    except Exception:  # pragma: no cover - the raw format string is still logged
        pass
    return cb


_CALLBACKS = None


def _callbacks():
    global _CALLBACKS
    if _CALLBACKS is None:
        _CALLBACKS = _make_callbacks()
    return _CALLBACKS


# ---------------------------------------------------------------------------------------------
# One FMU: extracted once per process, library loaded once, instances made per run.
# ---------------------------------------------------------------------------------------------


class FmuUnit:
    """An extracted FMU with its library loaded through fmpy's ``FMU2Slave``.

    The raw ctypes functions are bound once (with their argtypes) for the hot loop.
    """

    def __init__(self, fmu_path: str | Path, role: str) -> None:
        from fmpy.fmi2 import FMU2Slave

        self.path = Path(fmu_path)
        self.role = role
        self.md: ModelDescription = read_model_description(self.path)
        self.unzip_dir = tempfile.mkdtemp(prefix=f"cosim_{role}_")
        atexit.register(shutil.rmtree, self.unzip_dir, True)
        with zipfile.ZipFile(self.path) as zf:
            zf.extractall(self.unzip_dir)
        self.slave = FMU2Slave(
            guid=self.md.guid,
            modelIdentifier=self.md.model_identifier,
            unzipDirectory=self.unzip_dir,
            instanceName=role,
        )
        dll = self.slave.dll
        vr_p, dbl_p, int_p = POINTER(c_uint), POINTER(c_double), POINTER(c_int)

        def bind(name: str, restype, *argtypes):
            f = getattr(dll, name)
            f.restype = restype
            f.argtypes = list(argtypes)
            return f

        self.Instantiate = bind("fmi2Instantiate", c_void_p, c_char_p, c_int, c_char_p, c_char_p, c_void_p, c_int, c_int)
        self.FreeInstance = bind("fmi2FreeInstance", None, c_void_p)
        self.SetDebugLogging = bind("fmi2SetDebugLogging", c_int, c_void_p, c_int, c_size_t, POINTER(c_char_p))
        self.SetupExperiment = bind("fmi2SetupExperiment", c_int, c_void_p, c_int, c_double, c_double, c_int, c_double)
        self.EnterInitializationMode = bind("fmi2EnterInitializationMode", c_int, c_void_p)
        self.ExitInitializationMode = bind("fmi2ExitInitializationMode", c_int, c_void_p)
        self.Terminate = bind("fmi2Terminate", c_int, c_void_p)
        self.GetReal = bind("fmi2GetReal", c_int, c_void_p, vr_p, c_size_t, dbl_p)
        self.SetReal = bind("fmi2SetReal", c_int, c_void_p, vr_p, c_size_t, dbl_p)
        self.GetInteger = bind("fmi2GetInteger", c_int, c_void_p, vr_p, c_size_t, int_p)
        self.SetInteger = bind("fmi2SetInteger", c_int, c_void_p, vr_p, c_size_t, int_p)
        self.GetBoolean = bind("fmi2GetBoolean", c_int, c_void_p, vr_p, c_size_t, int_p)
        self.SetBoolean = bind("fmi2SetBoolean", c_int, c_void_p, vr_p, c_size_t, int_p)
        self.DoStep = bind("fmi2DoStep", c_int, c_void_p, c_double, c_double, c_int)

    def instantiate(self, instance_name: str) -> int:
        """fmi2Instantiate with the shared logger; returns the component pointer (non-zero)."""
        resource = (Path(self.unzip_dir) / "resources").as_uri()
        c = self.Instantiate(
            instance_name.encode(), FMI2_COSIMULATION, self.md.guid.encode(), resource.encode(),
            ctypes.addressof(_callbacks()), 0, 0,
        )
        if not c:
            raise FmuFailure(self.role, "fmi2Instantiate", 0.0, FMI2_ERROR, _messages_of(instance_name, 0))
        # loggingOn = false at fmi2Instantiate, then switch on just the two status categories: a
        # master reports errors and warnings, and logAll/logEvents would send every call through
        # this Python callback (6 per step: it doubled the per-step cost with the Rust FMUs, which
        # read loggingOn = true as "every category on" and SetDebugLogging as "switch these on").
        # Errors are logged whatever the categories say (INTERFACE.md).
        cats = (c_char_p * 2)(b"logStatusError", b"logStatusWarning")
        self.SetDebugLogging(c, 1, 2, cats)
        return c


_UNITS: dict[tuple[str, float], FmuUnit] = {}


def load_unit(fmu_path: str | Path, role: str) -> FmuUnit:
    """Extract and load an FMU once per process (keyed by path and modification time)."""
    p = Path(fmu_path).resolve()
    if not p.is_file():
        raise FileNotFoundError(
            f"{role} FMU not found at {p}. Build the FMUs first: run `cargo fmu` in the repository "
            f"root (writes target/fmu/fmu_plant.fmu and target/fmu/fmu_controller.fmu), or pass --fmu-dir."
        )
    key = (str(p), p.stat().st_mtime)
    if key not in _UNITS:
        _UNITS[key] = FmuUnit(p, role)
    return _UNITS[key]


# ---------------------------------------------------------------------------------------------
# Results
# ---------------------------------------------------------------------------------------------


class FmuFailure(Exception):
    """An FMU call returned Discard, Error or Fatal."""

    def __init__(self, unit: str, call: str, t: float, status: int, fmu_messages: list[str]) -> None:
        self.unit, self.call, self.t, self.status, self.fmu_messages = unit, call, t, status, fmu_messages
        msg = "; ".join(fmu_messages) if fmu_messages else "(the FMU logged no message)"
        super().__init__(f"{unit} FMU: {call} returned fmi2{STATUS_NAMES[status] if 0 <= status < 6 else status} at t = {t:.6g} s: {msg}")


def _messages_of(instance: str, since: int) -> list[str]:
    return [r.message for r in _LOG[since:] if r.instance == instance and r.status >= FMI2_WARNING]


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
# The run
# ---------------------------------------------------------------------------------------------


def _vr_array(md: ModelDescription, names: list[str], role: str) -> ctypes.Array:
    missing = [n for n in names if n not in md.variables]
    if missing:
        raise KeyError(f"{role} FMU ({md.model_identifier}) lacks the variables {missing} of INTERFACE.md")
    return (c_uint * len(names))(*(md.variables[n].value_reference for n in names))


def _set_parameters(unit: FmuUnit, c: int, items: list[tuple[ScalarVariable, Value]]) -> None:
    """One Set call per base type, with every override of that type."""
    for type_name, setter, ctype in (("Real", unit.SetReal, c_double), ("Integer", unit.SetInteger, c_int),
                                     ("Boolean", unit.SetBoolean, c_int)):
        chosen = [(v, val) for v, val in items if v.type == type_name]
        if not chosen:
            continue
        vrs = (c_uint * len(chosen))(*(v.value_reference for v, _ in chosen))
        vals = (ctype * len(chosen))(*(int(val) if type_name != "Real" else float(val) for _, val in chosen))
        since = len(_LOG)
        st = setter(c, vrs, len(chosen), vals)
        if st >= FMI2_DISCARD:
            names = ", ".join(f"{v.name}={val}" for v, val in chosen)
            raise FmuFailure(unit.role, f"fmi2Set{type_name}({names})", 0.0, st, _messages_of(unit.role, since))


class _Progress:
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
    anything is extracted or instantiated; a bad one raises :class:`~cosim.scenario.ScenarioError`.
    A failing FMU call does not raise: the result has ``status == "error"``, the failing unit,
    call and time, the FMU's log message, and every row recorded up to the failure.
    """
    global _ECHO_LOG
    if ordering not in ORDERINGS:
        raise ValueError(f"ordering must be one of {ORDERINGS}, got {ordering!r}")
    # --- check the scenario against the descriptions: nothing instantiated yet -------------
    descriptions = {
        "plant": read_model_description(_existing(plant_fmu, "plant")),
        "controller": read_model_description(_existing(controller_fmu, "controller")),
    }
    settings = resolve(scenario, descriptions)
    h, stop = float(scenario.step_size), float(scenario.stop_time)
    # Integer step count; t_k = k*h from the integer k. A stop time that is not a whole number
    # of steps (beyond 1e-9 relative) gets a shorter last step.
    ratio = stop / h
    n_steps = int(round(ratio)) if abs(ratio - round(ratio)) <= 1e-9 * max(1.0, ratio) else int(math.ceil(ratio))
    if record_every is None:
        record_every = max(1, int(round(1e-4 / h)))
    fine_steps = min(n_steps, int(math.ceil(fine_until / h - 1e-9))) if fine_until > 0 else 0

    # Rows: every k < fine_steps, every multiple of record_every from there on, and t = stop.
    first_coarse = -(-fine_steps // record_every) * record_every
    n_coarse = max(0, (n_steps - 1 - first_coarse) // record_every + 1) if first_coarse < n_steps else 0
    n_rows = fine_steps + n_coarse + 1
    # The last step is shorter only when stop is not a whole number of steps.
    h_last = h if n_steps * h <= stop * (1 + 1e-12) else stop - (n_steps - 1) * h
    last_k = n_steps - 1

    plant = load_unit(plant_fmu, "plant")
    ctrl = load_unit(controller_fmu, "controller")
    result = RunResult(
        name=scenario.name, columns={}, status="ok", message="", step_size=h, stop_time=stop,
        ordering=ordering, steps_done=0, wall_time=0.0, setup_time=0.0,
        parameters=effective_parameters(settings, descriptions), record_every=record_every,
        fine_until=fine_until,
    )
    # --- buffers and value references, built once ---------------------------------------
    p_out_vr = _vr_array(plant.md, PLANT_OUTPUTS, "plant")
    c_in_vr = _vr_array(ctrl.md, CONTROLLER_INPUTS, "controller")
    c_out_vr = _vr_array(ctrl.md, CONTROLLER_OUTPUTS, "controller")
    p_in_vr = _vr_array(plant.md, [f"U[{i}]" for i in range(1, 4)], "plant")
    n_p, n_c = len(PLANT_OUTPUTS), len(CONTROLLER_OUTPUTS)
    pbuf = (c_double * n_p)()
    cbuf = (c_double * n_c)()
    pview = np.ctypeslib.as_array(pbuf)
    cview = np.ctypeslib.as_array(cbuf)
    # Column-major: each result column is then a contiguous view (no copy at the end).
    T = np.empty(n_rows)
    P = np.empty((n_rows, n_p), order="F")
    C = np.empty((n_rows, n_c), order="F")
    rec = 0

    log_start = len(_LOG)
    _ECHO_LOG = echo_log
    components: dict[str, tuple[FmuUnit, int]] = {}
    in_error = False
    prog = _Progress(scenario.name, n_steps, progress)
    t_setup = _time.perf_counter()
    k = 0
    t = 0.0
    try:
        # --- instantiate, parameters, initialize -------------------------------------------
        for unit in (plant, ctrl):
            components[unit.role] = (unit, unit.instantiate(unit.role))
        for unit in (plant, ctrl):
            c = components[unit.role][1]
            _set_parameters(unit, c, settings[unit.role])
            for call, fn, args in (
                ("fmi2SetupExperiment", unit.SetupExperiment, (0, 0.0, 0.0, 1, stop)),
                ("fmi2EnterInitializationMode", unit.EnterInitializationMode, ()),
                ("fmi2ExitInitializationMode", unit.ExitInitializationMode, ()),
            ):
                since = len(_LOG)
                st = fn(c, *args)
                if st >= FMI2_DISCARD:
                    raise FmuFailure(unit.role, call, 0.0, st, _messages_of(unit.role, since))
        result.setup_time = _time.perf_counter() - t_setup

        cp, cc = components["plant"][1], components["controller"][1]
        pGet, pSet, pStep = plant.GetReal, plant.SetReal, plant.DoStep
        cGet, cSet, cStep = ctrl.GetReal, ctrl.SetReal, ctrl.DoStep

        def check(st: int, role: str, call: str) -> None:
            """Slow path, only when a call returned non-OK: warnings pass, the rest stop."""
            if st >= FMI2_DISCARD:
                raise FmuFailure(role, call, t, st, _messages_of(role, log_start))

        t_loop = _time.perf_counter()
        next_check = prog.check_every
        jacobi = ordering == "jacobi"
        if jacobi:  # consistent exchange at t_0, then exchange after each step
            (st := pGet(cp, p_out_vr, n_p, pbuf)) and check(st, "plant", "fmi2GetReal(q, qd, I)")
            (st := cSet(cc, c_in_vr, n_p, pbuf)) and check(st, "controller", "fmi2SetReal(q, qd, I)")
            (st := cGet(cc, c_out_vr, n_c, cbuf)) and check(st, "controller", "fmi2GetReal(U, diagnostics)")
            (st := pSet(cp, p_in_vr, 3, cbuf)) and check(st, "plant", "fmi2SetReal(U)")
        for k in range(n_steps):
            t = k * h
            step = h if k != last_k else h_last
            record = k < fine_steps or k % record_every == 0
            if not jacobi:
                (st := pGet(cp, p_out_vr, n_p, pbuf)) and check(st, "plant", "fmi2GetReal(q, qd, I)")
                (st := cSet(cc, c_in_vr, n_p, pbuf)) and check(st, "controller", "fmi2SetReal(q, qd, I)")
                # U first in c_out_vr: an unrecorded step reads just U[1..3] into cbuf[0:3].
                (st := cGet(cc, c_out_vr, n_c if record else 3, cbuf)) and check(st, "controller", "fmi2GetReal(U)")
                (st := pSet(cp, p_in_vr, 3, cbuf)) and check(st, "plant", "fmi2SetReal(U)")
            if record:
                T[rec] = t
                P[rec] = pview
                C[rec] = cview
                rec += 1
            (st := cStep(cc, t, step, 1)) and check(st, "controller", "fmi2DoStep")
            (st := pStep(cp, t, step, 1)) and check(st, "plant", "fmi2DoStep")
            result.steps_done = k + 1
            if jacobi:
                t = (k + 1) * h if k < n_steps - 1 else stop
                nxt = k + 1 < fine_steps or (k + 1) % record_every == 0 or k + 1 == n_steps
                # Read everything first (the controller still holds y(t_k)), then set.
                (st := pGet(cp, p_out_vr, n_p, pbuf)) and check(st, "plant", "fmi2GetReal(q, qd, I)")
                (st := cGet(cc, c_out_vr, n_c if nxt else 3, cbuf)) and check(st, "controller", "fmi2GetReal(U)")
                (st := cSet(cc, c_in_vr, n_p, pbuf)) and check(st, "controller", "fmi2SetReal(q, qd, I)")
                (st := pSet(cp, p_in_vr, 3, cbuf)) and check(st, "plant", "fmi2SetReal(U)")
            if k == next_check:
                next_check += prog.check_every
                prog.update(k, t)
        # --- last row at t = stop: one more exchange, no step ----------------------------
        t = stop
        if not jacobi:
            (st := pGet(cp, p_out_vr, n_p, pbuf)) and check(st, "plant", "fmi2GetReal(q, qd, I)")
            (st := cSet(cc, c_in_vr, n_p, pbuf)) and check(st, "controller", "fmi2SetReal(q, qd, I)")
            (st := cGet(cc, c_out_vr, n_c, cbuf)) and check(st, "controller", "fmi2GetReal(U, diagnostics)")
        T[rec], P[rec], C[rec] = stop, pview, cview
        rec += 1
        result.wall_time = _time.perf_counter() - t_loop
        prog.done(f"done, {n_steps} steps in {result.wall_time:.2f} s")
    except FmuFailure as e:
        in_error = True
        result.status = "error"
        result.failed_unit, result.failed_call, result.failed_time = e.unit, e.call, e.t
        result.message = (
            f"{e.unit} FMU failed in {e.call} at t = {e.t:.6g} s (step {k} of {n_steps}, h = {h:g} s); "
            f"FMU says: {'; '.join(e.fmu_messages) if e.fmu_messages else '(no message logged)'}. "
            + (f"Rows up to t = {T[rec - 1]:.6g} s are kept." if rec else "There are no rows (it failed before the first).")
        )
        if result.setup_time == 0.0:
            result.setup_time = _time.perf_counter() - t_setup
        else:
            result.wall_time = _time.perf_counter() - t_loop
        prog.done(f"STOPPED at t = {e.t:.6g} s ({e.unit})")
    finally:
        _ECHO_LOG = False
        for role, (unit, c) in components.items():
            # An instance in the Error state only accepts Get*, Reset and FreeInstance.
            if not in_error:
                unit.Terminate(c)
            unit.FreeInstance(c)
        result.log = _LOG[log_start:]
        del _LOG[log_start:]

    cols = {"time": T[:rec]}
    for j, name in enumerate(PLANT_COLUMNS):
        cols[name] = P[:rec, j]
    for j, name in enumerate(CONTROLLER_COLUMNS):
        cols[name] = C[:rec, j]
    result.columns = {name: cols[name] for name in GOLDEN_ORDER}
    return result


def _existing(path: str | Path, role: str) -> Path:
    p = Path(path)
    if not p.is_file():
        raise FileNotFoundError(
            f"{role} FMU not found at {p}. Build the FMUs first: run `cargo fmu` in the repository "
            f"root (writes target/fmu/fmu_plant.fmu and target/fmu/fmu_controller.fmu), or pass --fmu-dir."
        )
    return p
