"""Helpers of the interoperability tests (tests/python/test_interop_*.py) and docs/masters.md.

* :func:`traced_fmu`: a copy of an FMU whose binary is the tracing / fault-injecting shim
  ``fmu_tracer.c`` (gcc), the real binary beside it; :func:`read_trace` parses what it wrote.
* one runner per independent master (libcosim, Ecos, fmu-manipulation-toolbox's container run
  by fmpy, fmpy.simulate_fmu, fmpy.ssp), each returning a :class:`MasterRun` with the same
  column names as our driver (``cosim.driver``): ``time``, ``q1..q3``, ``qdot1..3``, ``I1..3``,
  ``U1..3``, ``xi1..3``;
* :func:`compare`: the largest differences of two runs on their common time points.
"""

from __future__ import annotations

import contextlib
import os
import re
import shutil
import subprocess
import sys
import time as _time
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
REPO_ROOT = HERE.parents[1]
if str(REPO_ROOT) not in sys.path:
    sys.path.insert(0, str(REPO_ROOT))

JOINTS = (1, 2, 3)
#: plant outputs and controller outputs every runner reports (our driver's column names)
PLANT_SIGNALS = {f"{c}{i}": f"{v}[{i}]" for v, c in (("q", "q"), ("qd", "qdot"), ("I", "I")) for i in JOINTS}
CONTROLLER_SIGNALS = {f"{c}{i}": f"{v}[{i}]" for v, c in (("U", "U"), ("xi", "xi")) for i in JOINTS}
#: the closed loop of docs/interface.md: (plant output, controller input) and (controller output, plant input)
PLANT_TO_CONTROLLER = [(f"{v}[{i}]", f"{v}[{i}]") for v in ("q", "qd", "I") for i in JOINTS]
CONTROLLER_TO_PLANT = [(f"U[{i}]", f"U[{i}]") for i in JOINTS]


@dataclass
class MasterRun:
    master: str
    version: str
    columns: dict[str, np.ndarray]
    completed: bool
    message: str = ""
    wall_time: float = 0.0
    extra: dict = field(default_factory=dict)

    def __getitem__(self, key: str) -> np.ndarray:
        return self.columns[key]


@contextlib.contextmanager
def private_tmp():
    """Point ``tempfile`` at a fresh directory for the duration, and delete it afterwards:
    fmpy extracts FMUs and SSP files with ``tempfile.mkdtemp`` and leaves them behind when a
    run raises."""
    import tempfile

    old = tempfile.tempdir
    with tempfile.TemporaryDirectory(prefix="interop_") as d:
        tempfile.tempdir = d
        try:
            yield Path(d)
        finally:
            tempfile.tempdir = old


def package_version(name: str) -> str:
    from importlib.metadata import version

    return version(name)


# ---------------------------------------------------------------------------------------------
# Tracing shim
# ---------------------------------------------------------------------------------------------


def _fmu_identifier(fmu: Path) -> str:
    with zipfile.ZipFile(fmu) as zf:
        md = zf.read("modelDescription.xml").decode()
    m = re.search(r'<CoSimulation[^>]*modelIdentifier="([^"]+)"', md)
    if not m:
        raise ValueError(f"{fmu}: no CoSimulation modelIdentifier")
    return m.group(1)


def traced_fmu(src: str | Path, out_dir: str | Path) -> Path:
    """Copy ``src`` to ``out_dir`` with the tracing shim as its binary (see fmu_tracer.c)."""
    import fmpy

    src, out_dir = Path(src), Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    ident = _fmu_identifier(src)
    shim = out_dir / f"{ident}.shim.so"
    include = Path(fmpy.__file__).parent / "c-code"
    cc = shutil.which("gcc") or shutil.which("cc")
    if cc is None:
        raise RuntimeError("no C compiler: the tracing shim cannot be built")
    subprocess.run([cc, "-O2", "-shared", "-fPIC", f"-DMODEL_ID=\"{ident}\"", f"-I{include}", "-o", str(shim),
                    str(HERE / "fmu_tracer.c"), "-ldl", "-lpthread"], check=True, capture_output=True, text=True)
    out = out_dir / src.name
    binary = f"binaries/linux64/{ident}.so"
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as zout:
        for item in zin.infolist():
            data = zin.read(item)
            if item.filename == binary:
                zout.writestr(_exe(f"binaries/linux64/{ident}.traced.so"), data)
                zout.writestr(_exe(binary), shim.read_bytes())
            else:
                zout.writestr(item, data)
    return out


def _exe(name: str) -> zipfile.ZipInfo:
    info = zipfile.ZipInfo(name, date_time=(1980, 1, 1, 0, 0, 0))
    info.external_attr = 0o755 << 16
    info.compress_type = zipfile.ZIP_DEFLATED
    return info


def read_trace(path: str | Path) -> list[dict[str, str]]:
    """The TRACE lines of ``path`` as dicts (key=value pairs)."""
    rows = []
    p = Path(path)
    if not p.exists():
        return rows
    for line in p.read_text().splitlines():
        if not line.startswith("TRACE "):
            continue
        rows.append(dict(kv.split("=", 1) for kv in line[6:].split() if "=" in kv))
    return rows


# ---------------------------------------------------------------------------------------------
# Model descriptions
# ---------------------------------------------------------------------------------------------


def value_references(fmu: str | Path) -> dict[str, int]:
    """name -> value reference of every variable of ``fmu``."""
    from fmpy import read_model_description

    return {v.name: v.valueReference for v in read_model_description(str(fmu)).modelVariables}


# ---------------------------------------------------------------------------------------------
# libcosim (libcosimpy)
# ---------------------------------------------------------------------------------------------

NS = 1_000_000_000  # libcosim counts time in integer nanoseconds


def run_libcosim(plant_fmu: str | Path, controller_fmu: str | Path, stop_time: float = 10.0,
                 step_size: float = 1e-4, ssp: str | Path | None = None) -> MasterRun:
    """Case 1 (FMU defaults) in libcosim's fixed-step algorithm: ``step_size`` and ``stop_time``
    in integer nanoseconds (1e-4 s = 100000 ns). Either the two FMUs are added as local slaves
    and connected here, or ``ssp`` (an .ssp archive or a folder with SystemStructure.ssd) is
    loaded with ``CosimExecution.from_ssp_file``. A time-series observer records every step."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level

    log_output_level(CosimLogLevel.WARNING)  # its default is a debug line per FMI Library call
    h_ns, stop_ns = int(round(step_size * NS)), int(round(stop_time * NS))
    n_steps = stop_ns // h_ns
    if ssp is None:
        ex = CosimExecution.from_step_size(step_size=h_ns)
        plant = ex.add_local_slave(CosimLocalSlave(fmu_path=str(plant_fmu), instance_name="plant"))
        ctrl = ex.add_local_slave(CosimLocalSlave(fmu_path=str(controller_fmu), instance_name="controller"))
    else:
        ex = CosimExecution.from_ssp_file(ssp_path=str(ssp), step_size=h_ns)
        plant = ex.slave_index_from_instance_name("plant")
        ctrl = ex.slave_index_from_instance_name("controller")
        if plant is None or ctrl is None:
            raise RuntimeError(f"{ssp}: no components named plant and controller: {list(ex.slave_infos())}")
    pvr, cvr = value_references(plant_fmu), value_references(controller_fmu)
    if ssp is None:
        for out, inp in PLANT_TO_CONTROLLER:
            if ex.connect_real_variables(plant, pvr[out], ctrl, cvr[inp]) != 0:  # returns the C code
                raise RuntimeError(f"libcosim: cannot connect plant.{out} -> controller.{inp}: {_cosim_error()}")
        for out, inp in CONTROLLER_TO_PLANT:
            if ex.connect_real_variables(ctrl, cvr[out], plant, pvr[inp]) != 0:
                raise RuntimeError(f"libcosim: cannot connect controller.{out} -> plant.{inp}: {_cosim_error()}")
    obs = CosimObserver.create_time_series(buffer_size=n_steps + 10)
    assert ex.add_observer(obs)
    watched = [(plant, pvr[n], col) for col, n in PLANT_SIGNALS.items()] + \
              [(ctrl, cvr[n], col) for col, n in CONTROLLER_SIGNALS.items()]
    for slave, vr, _ in watched:
        assert obs.start_time_series(slave, vr, CosimVariableType.REAL)
    t0 = _time.perf_counter()
    ok = ex.simulate_until(target_time=stop_ns)
    wall = _time.perf_counter() - t0
    status = ex.status()
    cols: dict[str, np.ndarray] = {}
    for slave, vr, col in watched:
        tp, vals = _real_samples(obs, slave, vr, n_steps + 5)
        cols.setdefault("time", tp / NS)
        cols[col] = vals
    msg = "" if ok else f"simulate_until returned failure: {_cosim_error()}"
    reached = status.current_time / NS
    return MasterRun("libcosim", f"libcosimpy {package_version('libcosimpy')} (libcosim {_libcosim_version()})", cols, bool(ok) and abs(reached - stop_time) < 1e-9,
                     msg, wall, {"current_time": reached, "error_code": status.error_code, "state": status.state})


def _real_samples(observer, slave: int, vr: int, count: int) -> tuple[np.ndarray, np.ndarray]:
    """Every sample of a time-series observer from step 0 on: (time points in ns, values).
    Not ``CosimObserver.time_series_real_samples``: libcosimpy 0.0.6 trims its result by the
    number of zero step numbers, which counts the genuine step-0 sample and so drops the last."""
    from ctypes import POINTER, c_double, c_int, c_int64, c_size_t, c_uint32

    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy._internal import libcosimc, wrap_function

    fn = wrap_function(lib=libcosimc(), funcname="cosim_observer_slave_get_real_samples",
                       argtypes=[POINTER(CosimObserver), c_int, c_uint32, c_int64, c_size_t, POINTER(c_double),
                                 POINTER(c_int64), POINTER(c_int64)], restype=c_int64)
    values, steps, times = (c_double * count)(), (c_int64 * count)(), (c_int64 * count)()
    n = fn(observer.ptr(), slave, vr, 0, count, values, steps, times)
    if n < 0:
        raise RuntimeError(f"libcosim: no samples of slave {slave} vr {vr}: {_cosim_error()}")
    return np.ctypeslib.as_array(times)[:n].copy(), np.ctypeslib.as_array(values)[:n].copy()


def _libcosim_version() -> str:
    import ctypes

    from libcosimpy._internal import libcosimc

    class Version(ctypes.Structure):
        _fields_ = [("major", ctypes.c_int), ("minor", ctypes.c_int), ("patch", ctypes.c_int)]

    fn = libcosimc().cosim_libcosim_version
    fn.restype = Version
    v = fn()
    return f"{v.major}.{v.minor}.{v.patch}"


def _cosim_error() -> str:
    from libcosimpy._internal import get_last_error_message

    return get_last_error_message()


# ---------------------------------------------------------------------------------------------
# Ecos (ecospy)
# ---------------------------------------------------------------------------------------------


def run_ecos(plant_fmu: str | Path, controller_fmu: str | Path, stop_time: float = 10.0,
             step_size: float = 1e-4) -> MasterRun:
    """Case 1 in Ecos: both FMUs loaded in process, connected with ``instance::name``
    identifiers, fixed step. Recorded by a post-step listener reading full doubles (Ecos' own
    CSV writer prints 6 decimals, too few for a like-for-like comparison)."""
    from ctypes import byref, c_double

    from ecospy import EcosLib, EcosSimulation, EcosSimulationStructure, SimulationListener
    from ecospy.lib import dll

    EcosLib.set_log_level("warn")
    ss = EcosSimulationStructure()
    ss.add_model("plant", str(plant_fmu))
    ss.add_model("controller", str(controller_fmu))
    for out, inp in PLANT_TO_CONTROLLER:
        ss.make_real_connection(f"plant::{out}", f"controller::{inp}")
    for out, inp in CONTROLLER_TO_PLANT:
        ss.make_real_connection(f"controller::{out}", f"plant::{inp}")
    sim = EcosSimulation(structure=ss, step_size=step_size)
    ids = {col: f"plant::{n}".encode() for col, n in PLANT_SIGNALS.items()}
    ids |= {col: f"controller::{n}".encode() for col, n in CONTROLLER_SIGNALS.items()}
    n_steps = int(round(stop_time / step_size))
    data = np.full((n_steps + 1, len(ids) + 1), np.nan)
    get_real = dll.ecos_simulation_get_real  # argtypes set by EcosSimulation
    value = c_double()
    handle = sim.sim
    row = [0]
    problems: list[str] = []

    def record(t: float) -> None:
        k = row[0]
        if k > n_steps:
            return
        data[k, 0] = t
        for j, ident in enumerate(ids.values(), start=1):
            if get_real(handle, ident, byref(value)):
                data[k, j] = value.value
            elif len(problems) < 5:
                problems.append(f"get_real({ident.decode()}) failed at t = {t}: {EcosLib.get_last_error()}")
        row[0] = k + 1

    class Recorder(SimulationListener):
        def post(self, info):
            record(info.time)

    t0 = _time.perf_counter()
    sim.init()
    record(sim.get_time())  # the initial row, after the initial exchange
    sim.add_listener("recorder", Recorder())
    sim.step(n_steps)
    t_end = sim.get_time()
    sim.terminate()
    wall = _time.perf_counter() - t0
    sim.free()
    ss.free()
    data = data[: row[0]]
    cols = {"time": data[:, 0]} | {col: data[:, j] for j, col in enumerate(ids, start=1)}
    done = abs(t_end - stop_time) <= 1e-9 * stop_time and not problems
    msg = "; ".join(problems) if problems else ("" if done else f"Ecos stopped at t = {t_end}")
    return MasterRun("Ecos", f"ecospy {package_version('ecospy')} (libecos {EcosLib.version()})", cols, done,
                     msg, wall, {"current_time": t_end})


# ---------------------------------------------------------------------------------------------
# Comparison with our driver
# ---------------------------------------------------------------------------------------------


def on_common_times(a: dict[str, np.ndarray], b: dict[str, np.ndarray], tol: float = 1e-9):
    """Row indices (ia, ib) of the time points ``a`` and ``b`` share (to ``tol`` s)."""
    ta, tb = np.asarray(a["time"]), np.asarray(b["time"])
    ib = np.searchsorted(tb, ta - tol)
    ib = np.clip(ib, 0, len(tb) - 1)
    ok = np.abs(tb[ib] - ta) <= tol
    return np.nonzero(ok)[0], ib[ok]


def compare(run: dict[str, np.ndarray], ref: dict[str, np.ndarray], signals: list[str] | None = None,
            split: float = 2.0) -> dict[str, float]:
    """Largest |run - ref| on their common time points, per signal group and window:
    ``q`` (q1..q3), ``qdot``, ``I``, ``U``, each ``<group>`` over the whole run and
    ``<group>_before``/``<group>_after`` for t < ``split`` / t >= ``split``; ``rows`` compared."""
    ia, ib = on_common_times(run, ref)
    t = np.asarray(run["time"])[ia]
    out: dict[str, float] = {"rows": float(len(ia)), "t_last": float(t[-1]) if len(t) else float("nan")}
    groups = {"q": ["q1", "q2", "q3"], "qdot": ["qdot1", "qdot2", "qdot3"], "I": ["I1", "I2", "I3"],
              "U": ["U1", "U2", "U3"]}
    for g, cols in groups.items():
        cols = [c for c in cols if c in run and c in ref and (signals is None or c in signals)]
        if not cols:
            continue
        d = np.max(np.abs(np.stack([np.asarray(run[c])[ia] - np.asarray(ref[c])[ib] for c in cols])), axis=0)
        out[g] = float(d.max()) if len(d) else float("nan")
        out[f"{g}_before"] = float(d[t < split].max()) if np.any(t < split) else 0.0
        out[f"{g}_after"] = float(d[t >= split].max()) if np.any(t >= split) else 0.0
    return out


def constraints_held(cols: dict[str, np.ndarray]) -> float:
    """max |xi| over the run (the controller's barrier coordinate; < 1 means every joint stayed
    inside its time-varying bounds), from the ``xi1..3`` columns."""
    return float(max(np.max(np.abs(cols[f"xi{i}"])) for i in JOINTS))


def sign_changes(u: np.ndarray) -> int:
    return int(np.sum(np.diff(np.sign(u)) != 0))


# ---------------------------------------------------------------------------------------------
# fmu-manipulation-toolbox: the container FMU, run by fmpy
# ---------------------------------------------------------------------------------------------

#: container outputs (exposed names) -> our column names. Not "plant.q[1]": fmucontainer names
#: the locals that carry a link "<fmu>.<port>" itself and does not check an exposed name
#: against them (a duplicate name that fmpy then refuses).
CONTAINER_OUTPUTS = {f"plant_{n}": col for col, n in PLANT_SIGNALS.items()} | \
                    {f"controller_{n}": col for col, n in CONTROLLER_SIGNALS.items()}


def container_description(plant_name: str = "plant.fmu", controller_name: str = "controller.fmu") -> str:
    """The fmucontainer CSV description of the closed loop: both FMUs, the 12 links of
    docs/interface.md, and every recorded signal exposed as an output named ``<unit>_<port>``."""
    rows = ["rule;from_fmu;from_port;to_fmu;to_port", f"FMU;{plant_name};;;", f"FMU;{controller_name};;;"]
    rows += [f"LINK;{plant_name};{o};{controller_name};{i}" for o, i in PLANT_TO_CONTROLLER]
    rows += [f"LINK;{controller_name};{o};{plant_name};{i}" for o, i in CONTROLLER_TO_PLANT]
    for exposed in CONTAINER_OUTPUTS:
        unit, port = exposed.split("_", 1)
        rows.append(f"OUTPUT;{plant_name if unit == 'plant' else controller_name};{port};;{exposed}")
    return "\n".join(rows) + "\n"


def build_container(plant_fmu: str | Path, controller_fmu: str | Path, out_dir: str | Path,
                    step_size: float = 1e-4, extra_args: tuple[str, ...] = ()) -> Path:
    """``fmucontainer -container closed_loop.csv:<step>`` in ``out_dir`` (the two FMUs are
    copied there as plant.fmu and controller.fmu); returns closed_loop.fmu."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(plant_fmu, out / "plant.fmu")
    shutil.copyfile(controller_fmu, out / "controller.fmu")
    (out / "closed_loop.csv").write_text(container_description())
    exe = Path(sys.executable).with_name("fmucontainer")
    cmd = [str(exe) if exe.exists() else "fmucontainer", "-container", f"closed_loop.csv:{step_size!r}",
           "-fmu-directory", str(out), "-no-auto-input", "-no-auto-output", "-no-auto-link", *extra_args]
    p = subprocess.run(cmd, cwd=out, capture_output=True, text=True)
    fmu = out / "closed_loop.fmu"
    if p.returncode != 0 or not fmu.exists():
        raise RuntimeError(f"{' '.join(cmd)} failed ({p.returncode}):\n{p.stdout}\n{p.stderr}")
    (out / "fmucontainer.log").write_text(p.stdout + p.stderr)
    return fmu


def run_container(container_fmu: str | Path, stop_time: float = 10.0, step_size: float = 1e-4) -> MasterRun:
    """The container FMU in ``fmpy.simulate_fmu`` with output_interval = ``step_size`` (one
    container DoStep per internal step)."""
    import fmpy

    t0 = _time.perf_counter()
    try:
        with private_tmp():
            res = fmpy.simulate_fmu(str(container_fmu), stop_time=stop_time, output_interval=step_size,
                                    output=list(CONTAINER_OUTPUTS))
        ok, msg = True, ""
    except Exception as e:  # fmpy raises on a non-OK DoStep
        res, ok, msg = None, False, f"{type(e).__name__}: {e}"
    wall = _time.perf_counter() - t0
    cols: dict[str, np.ndarray] = {}
    if res is not None:
        cols["time"] = np.asarray(res["time"])
        for exposed, col in CONTAINER_OUTPUTS.items():
            cols[col] = np.asarray(res[exposed])
        ok = ok and abs(cols["time"][-1] - stop_time) <= 1e-9 * stop_time
    return MasterRun("fmu-manipulation-toolbox container + fmpy",
                     f"fmu-manipulation-toolbox {package_version('fmu-manipulation-toolbox')}, "
                     f"fmpy {package_version('fmpy')}", cols, ok, msg, wall)


# ---------------------------------------------------------------------------------------------
# Our driver and fmpy.simulate_fmu, in the same MasterRun form
# ---------------------------------------------------------------------------------------------


def run_driver(plant_fmu: str | Path, controller_fmu: str | Path, stop_time: float = 10.0,
               step_size: float = 1e-4, ordering: str = "gauss-seidel", case: str = "case1") -> MasterRun:
    """Our driver (``cosim.driver.run``) on a built-in case with the given stop time and step."""
    from cosim.driver import run
    from cosim.scenario import apply_set, builtin_scenario

    sc = apply_set(apply_set(builtin_scenario(case), f"stop_time={stop_time!r}"), f"step_size={step_size!r}")
    t0 = _time.perf_counter()
    r = run(plant_fmu, controller_fmu, sc, ordering=ordering, progress=False)
    return MasterRun(f"cosim driver ({ordering})", f"fmpy {package_version('fmpy')}", dict(r.columns), r.ok,
                     r.message, _time.perf_counter() - t0)


def run_fmpy_alone(fmu: str | Path, stop_time: float = 0.1, step_size: float = 1e-4,
                   inputs: dict[str, np.ndarray] | None = None, time: np.ndarray | None = None) -> MasterRun:
    """``fmpy.simulate_fmu`` on one FMU (output_interval = ``step_size``); ``inputs`` maps input
    names to samples at ``time`` (fmpy applies them at each communication point)."""
    import fmpy

    signals = None
    if inputs:
        dtype = [("time", np.float64)] + [(n, np.float64) for n in inputs]
        signals = np.zeros(len(time), dtype=dtype)
        signals["time"] = time
        for n, v in inputs.items():
            signals[n] = v
    ident = _fmu_identifier(Path(fmu))
    outputs = list(PLANT_SIGNALS.values()) if ident == "fmu_plant" else list(CONTROLLER_SIGNALS.values())
    names = dict(PLANT_SIGNALS) | dict(CONTROLLER_SIGNALS)
    t0 = _time.perf_counter()
    try:
        with private_tmp():
            res = fmpy.simulate_fmu(str(fmu), stop_time=stop_time, output_interval=step_size, input=signals,
                                    output=outputs)
        ok, msg = True, ""
    except Exception as e:
        res, ok, msg = None, False, f"{type(e).__name__}: {e}"
    wall = _time.perf_counter() - t0
    cols: dict[str, np.ndarray] = {}
    if res is not None:
        cols["time"] = np.asarray(res["time"])
        for col, n in names.items():
            if n in res.dtype.names and n in outputs:
                cols[col] = np.asarray(res[n])
        ok = abs(cols["time"][-1] - stop_time) <= 1e-9
    return MasterRun(f"fmpy.simulate_fmu ({ident} alone)", f"fmpy {package_version('fmpy')}", cols, ok, msg, wall)


# ---------------------------------------------------------------------------------------------
# Which statuses a master honours: inject one with the tracing shim
# ---------------------------------------------------------------------------------------------

STATUS_NAMES = {1: "Warning", 2: "Discard", 3: "Error", 4: "Fatal"}


@dataclass
class StatusProbe:
    master: str
    status: int
    reported: bool  # the master told its caller (exception or failed result)
    completed: bool  # the master ran to its stop time
    calls_after: int  # plant DoStep calls from the first injected one on
    retried_same_step: int  # of those, calls with the same communication point as the injected one
    advanced: bool  # the master went on to a later communication point after the injected status
    message: str

    @property
    def behaviour(self) -> str:
        if self.calls_after == 0:
            return "not reached"
        if self.status == 1 and self.advanced:
            # the next (forwarded) step then fails on the time the shim did not advance: an
            # artefact of the probe, not of the master
            return "steps on (as it should)"
        if not self.advanced and self.retried_same_step <= 1:
            return "stops" + ("" if self.reported else " (silently)")
        if not self.advanced:
            return f"retries the same step ({self.retried_same_step} calls)" + ("" if self.reported else ", no report")
        if self.retried_same_step > 1:
            return f"retries the same step ({self.retried_same_step} calls), then goes on"
        return "ignores it: steps on" + (" and reports at the end" if self.reported else "")


PROBE_TIMEOUT = 120.0
INJECT_COUNT = 5  # injected calls before the shim forwards again (a master that retries ends)


def status_probe(master: str, plant_fmu: str | Path, controller_fmu: str | Path, status: int, work: Path,
                 at: float = 0.005, stop_time: float = 0.01) -> StatusProbe:
    """Run ``master`` (driver, libcosim, ecos, container, fmpy) in a child process on traced
    copies of the FMUs, the plant's fmi2DoStep returning ``status`` without being called for
    the first ``INJECT_COUNT`` calls from t >= ``at`` on; classify from the trace what the
    master did next (stop, retry the same step, or step on)."""
    import json

    work = Path(work)
    work.mkdir(parents=True, exist_ok=True)
    trace = work / f"trace_{master}_{status}.txt"
    trace.unlink(missing_ok=True)
    env = dict(os.environ, FMU_TRACE=str(trace), FMU_INJECT=f"fmu_plant:DoStep:{at!r}:{status}:{INJECT_COUNT}",
               FMU_TRACE_MAX="1000000")
    code = ("import json, sys; sys.path.insert(0, %r); import interop_tools as t; "
            "print('RESULT ' + json.dumps(t._probe_child(*sys.argv[1:])))") % str(HERE)
    try:
        p = subprocess.run([sys.executable, "-c", code, master, str(plant_fmu), str(controller_fmu), str(work),
                            str(status), repr(stop_time)], env=env, capture_output=True, text=True,
                           timeout=PROBE_TIMEOUT, cwd=work)
        lines = [ln for ln in p.stdout.splitlines() if ln.startswith("RESULT ")]
        if lines:
            child = json.loads(lines[-1][7:])
        else:
            child = {"reported": True, "completed": False,
                     "message": f"child exited {p.returncode}: {(p.stderr or p.stdout)[-300:]}"}
    except subprocess.TimeoutExpired:
        child = {"reported": False, "completed": False, "message": f"hung: no end after {PROBE_TIMEOUT:g} s"}
    rows = [r for r in read_trace(trace) if r.get("model") == "fmu_plant" and r.get("fn") == "DoStep"]
    first = next((i for i, r in enumerate(rows) if "injected" in r), None)
    after = rows[first:] if first is not None else []
    t_inj = float(after[0]["t"]) if after else float("nan")
    same = sum(1 for r in after if abs(float(r["t"]) - t_inj) <= 1e-12)
    advanced = any(float(r["t"]) > t_inj + 1e-12 for r in after)
    return StatusProbe(master, status, bool(child["reported"]), bool(child["completed"]), len(after), same,
                       advanced, str(child["message"])[:300])


def _probe_child(master: str, plant: str, ctrl: str, work: str, status: str, stop: str) -> dict:
    stop_time = float(stop)
    work_dir = Path(work)
    tp, tc = traced_fmu(plant, work_dir / "traced"), traced_fmu(ctrl, work_dir / "traced")
    try:
        if master == "driver":
            r = run_driver(tp, tc, stop_time)
        elif master == "libcosim":
            r = run_libcosim(tp, tc, stop_time)
        elif master == "ecos":
            r = run_ecos(tp, tc, stop_time)
        elif master == "container":
            r = run_container(build_container(tp, tc, work_dir / f"container_{status}"), stop_time)
        elif master == "fmpy":
            r = run_fmpy_alone(tp, stop_time)
        else:
            raise ValueError(master)
        return {"reported": not bool(r.completed), "completed": bool(r.completed), "message": str(r.message)}
    except Exception as e:  # a master that raises has reported it
        return {"reported": True, "completed": False, "message": f"{type(e).__name__}: {e}"}


# ---------------------------------------------------------------------------------------------
# SSP: fmpy.ssp, and a reference loop with its start
# ---------------------------------------------------------------------------------------------


def run_fmpy_ssp(ssp: str | Path, stop_time: float = 10.0, step_size: float = 1e-4) -> MasterRun:
    """``fmpy.ssp.simulation.simulate_ssp`` with an explicit step (its default, stop/100, fails
    at once). Its row labelled t holds the values *after* the step from t (outputs read after
    DoStep, then the connections applied), so the rows are relabelled t + h here."""
    from fmpy.ssp.simulation import simulate_ssp

    t0 = _time.perf_counter()
    try:
        with private_tmp():
            res = simulate_ssp(str(ssp), stop_time=stop_time, step_size=step_size)
        ok, msg = True, ""
    except Exception as e:
        res, ok, msg = None, False, f"{type(e).__name__}: {e}"
    wall = _time.perf_counter() - t0
    cols: dict[str, np.ndarray] = {}
    if res is not None:
        cols["time"] = np.asarray(res["time"]) + step_size
        for col, n in PLANT_SIGNALS.items():
            cols[col] = np.asarray(res[f"plant.{n}"])
        for col, n in CONTROLLER_SIGNALS.items():
            cols[col] = np.asarray(res[f"controller.{n}"])
        ok = cols["time"][-1] >= stop_time - 1e-9
    return MasterRun("fmpy.ssp", f"fmpy {package_version('fmpy')}", cols, ok, msg, wall,
                     {"rows": 0 if res is None else len(res)})


def run_reference_jacobi(plant_fmu: str | Path, controller_fmu: str | Path, stop_time: float = 10.0,
                         step_size: float = 1e-4, zero_start: bool = False, accumulate_time: bool = False) -> MasterRun:
    """Our driver's Jacobi loop (cosim.driver's FMU loading and calls), optionally with
    fmpy.ssp's two differences: every connector 0 before the first step (``zero_start``) and
    t += h instead of t = k h (``accumulate_time``), stepping while t < stop like fmpy.ssp.
    With both False it must equal ``cosim.driver.run(ordering="jacobi")`` bit for bit (tested),
    which makes it the like-for-like reference for fmpy.ssp."""
    import ctypes

    from cosim.driver import CONTROLLER_INPUTS, PLANT_OUTPUTS
    from cosim.fmu import FmuLog, load_unit

    plant, ctrl = load_unit(plant_fmu, "plant"), load_unit(controller_fmu, "controller")
    c_double = ctypes.c_double
    p_out, c_in = plant.value_references(PLANT_OUTPUTS), ctrl.value_references(CONTROLLER_INPUTS)
    c_out = ctrl.value_references([f"U[{i}]" for i in JOINTS] + [f"xi[{i}]" for i in JOINTS])
    p_in = plant.value_references([f"U[{i}]" for i in JOINTS])
    pbuf, cbuf = (c_double * 9)(), (c_double * 6)()
    log = FmuLog()
    instances = (plant.instantiate("plant", log), ctrl.instantiate("controller", log))
    cp, cc = (inst.handle for inst in instances)
    rows: list[tuple] = []
    ok, msg = True, ""
    t0 = _time.perf_counter()
    try:
        for unit, c in ((plant, cp), (ctrl, cc)):
            for st in (unit.SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), unit.EnterInitializationMode(c),
                       unit.ExitInitializationMode(c)):
                if st > 1:
                    raise RuntimeError(f"{unit.role}: initialization returned {st}")
        if zero_start:
            zeros9, zeros3 = (c_double * 9)(), (c_double * 3)()
            ctrl.SetReal(cc, c_in, 9, zeros9)
            plant.SetReal(cp, p_in, 3, zeros3)
        else:  # the driver's consistent exchange at t0
            plant.GetReal(cp, p_out, 9, pbuf)
            ctrl.SetReal(cc, c_in, 9, pbuf)
            ctrl.GetReal(cc, c_out, 6, cbuf)
            plant.SetReal(cp, p_in, 3, cbuf)
            rows.append((0.0, *pbuf, *cbuf))
        k, t = 0, 0.0
        while (t < stop_time) if accumulate_time else (k < int(round(stop_time / step_size))):
            if not accumulate_time:
                t = k * step_size
            st_c = ctrl.DoStep(cc, t, step_size, 1)
            st_p = plant.DoStep(cp, t, step_size, 1)
            if st_c > 1 or st_p > 1:
                raise RuntimeError(f"DoStep at t = {t}: controller {st_c}, plant {st_p}")
            k += 1
            t = t + step_size if accumulate_time else k * step_size
            plant.GetReal(cp, p_out, 9, pbuf)
            ctrl.GetReal(cc, c_out, 6, cbuf)
            ctrl.SetReal(cc, c_in, 9, pbuf)
            plant.SetReal(cp, p_in, 3, cbuf)
            rows.append((t, *pbuf, *cbuf))
    except RuntimeError as e:
        ok, msg = False, str(e)
    finally:
        for inst in instances:
            inst.free(terminate=False)
    wall = _time.perf_counter() - t0
    data = np.asarray(rows)
    names = ["time", *(f"{c}{i}" for c in ("q", "qdot", "I") for i in JOINTS), "U1", "U2", "U3", "xi1", "xi2", "xi3"]
    cols = {n: data[:, j] for j, n in enumerate(names)}
    return MasterRun("reference Jacobi loop" + (" (zero start, t += h)" if zero_start else ""), "-", cols, ok, msg,
                     wall)


# ---------------------------------------------------------------------------------------------
# One run per process: the interop test modules share their (10 s) runs through this cache
# ---------------------------------------------------------------------------------------------

_CACHE: dict[tuple, MasterRun] = {}


def cached(fn, *args, **kwargs) -> MasterRun:
    """``fn(*args, **kwargs)`` once per process for the same arguments and FMU files (a path
    argument is keyed by its modification time too, so a rebuilt FMU is run again)."""
    def key_of(a):
        if isinstance(a, (str, Path)) and Path(a).is_file():
            p = Path(a).resolve()
            return (str(p), p.stat().st_mtime_ns)
        return a

    key = (fn.__name__, tuple(key_of(a) for a in args), tuple(sorted((k, key_of(v)) for k, v in kwargs.items())))
    if key not in _CACHE:
        _CACHE[key] = fn(*args, **kwargs)
    return _CACHE[key]
