"""One FMI 2.0 Co-Simulation FMU, called through its C functions with ctypes.

fmpy's ``FMU2Slave`` is used for one thing only: loading the FMU's shared library from the
extracted folder (it knows the platform's binary layout). Every function a master calls is then
bound here by hand, with its argtypes, and called directly: fmpy's ``getReal``/``setReal`` build
lists and raise on every call, which would dominate the per-step cost of the closed loop.

The FMU log belongs to the caller. Every instance is created with a :class:`FmuLog` (one per run
or check), and its messages go there and nowhere else: the one C logger callback (fmpy's
variadic-format proxy keeps a single Python logger per process, so there can only be one)
finds the log through the ``componentEnvironment`` pointer the FMU passes back with each
message, a token that is registered while the instance lives.
"""

from __future__ import annotations

import atexit
import ctypes
import itertools
import shutil
import sys
import tempfile
import zipfile
from ctypes import POINTER, byref, c_char_p, c_double, c_int, c_size_t, c_uint, c_void_p
from dataclasses import dataclass, field
from pathlib import Path

from .modeldesc import FmuFileError, ModelDescription, ScalarVariable, read_model_description

FMI2_OK, FMI2_WARNING, FMI2_DISCARD, FMI2_ERROR, FMI2_FATAL, FMI2_PENDING = range(6)
STATUS_NAMES = ("OK", "Warning", "Discard", "Error", "Fatal", "Pending")
FMI2_COSIMULATION = 1


def status_name(status: int) -> str:
    return STATUS_NAMES[status] if 0 <= status < len(STATUS_NAMES) else str(status)


# ---------------------------------------------------------------------------------------------
# The log
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class LogRecord:
    instance: str
    status: int
    category: str
    message: str

    def __str__(self) -> str:
        return f"[{self.instance}] {status_name(self.status)}: {self.message}"


@dataclass
class FmuLog:
    """The messages the FMU instances of one run (or one check) logged, in order."""

    echo: bool = False  # also print each record to stderr as it arrives
    records: list[LogRecord] = field(default_factory=list)

    def add(self, record: LogRecord) -> None:
        self.records.append(record)
        if self.echo:
            print(str(record), file=sys.stderr)

    def problems(self, instance: str) -> list[str]:
        """The warnings and errors ``instance`` logged."""
        return [r.message for r in self.records if r.instance == instance and r.status >= FMI2_WARNING]

    def text(self) -> str:
        return "".join(f"{r}\n" for r in self.records)


_ROUTES: dict[int, FmuLog] = {}
_TOKENS = itertools.count(1)  # 0 would arrive as a NULL environment


def _decode(b: bytes | None) -> str:
    return b.decode("utf-8", errors="replace") if b else ""


def _route(env: int | None, instance: bytes | None, status: int, category: bytes | None,
           message: bytes | None) -> None:
    # Called from C: must never raise.
    try:
        record = LogRecord(_decode(instance), int(status), _decode(category), _decode(message))
        log = _ROUTES.get(env or 0)
        if log is not None:
            log.add(record)
        else:  # an instance this module did not create, or one already freed
            print(f"FMU message outside any run: {record}", file=sys.stderr)
    except Exception:  # pragma: no cover - defensive
        pass


_LOGGER = None  # the one fmi2CallbackLoggerTYPE; kept alive for the life of the process


def _callbacks(token: int):  # -> fmpy.fmi2.fmi2CallbackFunctions
    """A callbacks struct whose logger routes to the log registered under ``token``."""
    global _LOGGER
    from fmpy.fmi2 import fmi2CallbackFunctions, fmi2CallbackLoggerTYPE

    if _LOGGER is None:
        _LOGGER = fmi2CallbackLoggerTYPE(_route)
    cb = fmi2CallbackFunctions()
    cb.logger = _LOGGER
    # NULL allocateMemory/freeMemory: the FMUs declare canNotUseMemoryManagementFunctions.
    cb.componentEnvironment = token
    try:
        # fmpy's C proxy formats printf-style messages before they reach Python. It keeps the
        # Python logger in one global, which another user of fmpy in this process may have
        # replaced: installing it again for each instance puts ours back.
        from fmpy.logging import addLoggerProxy

        addLoggerProxy(byref(cb))
    except Exception:  # pragma: no cover - the raw format string is still logged
        pass
    return cb


# ---------------------------------------------------------------------------------------------
# Failures
# ---------------------------------------------------------------------------------------------


class FmuFailure(Exception):
    """An FMU call returned Discard, Error or Fatal."""

    def __init__(self, unit: str, call: str, t: float, status: int, fmu_messages: list[str]) -> None:
        self.unit, self.call, self.t, self.status, self.fmu_messages = unit, call, t, status, fmu_messages
        super().__init__(f"{unit} FMU: {call} returned fmi2{status_name(status)} at t = {t:.6g} s: "
                         f"{self.fmu_says()}")

    def fmu_says(self) -> str:
        return "; ".join(self.fmu_messages) if self.fmu_messages else "(the FMU logged no message)"


# ---------------------------------------------------------------------------------------------
# An FMU and its instances
# ---------------------------------------------------------------------------------------------


class FmuUnit:
    """An extracted FMU with its library loaded; the raw ctypes functions bound once."""

    def __init__(self, fmu_path: str | Path, role: str) -> None:
        from fmpy.fmi2 import FMU2Slave

        self.path = Path(fmu_path)
        self.role = role
        self.md: ModelDescription = read_model_description(self.path)
        self.unzip_dir = tempfile.mkdtemp(prefix=f"cosim_{role}_")
        atexit.register(shutil.rmtree, self.unzip_dir, True)
        try:
            with zipfile.ZipFile(self.path) as zf:
                zf.extractall(self.unzip_dir)
            self.slave = FMU2Slave(guid=self.md.guid, modelIdentifier=self.md.model_identifier,
                                   unzipDirectory=self.unzip_dir, instanceName=role)
        except Exception as e:  # fmpy raises plain Exceptions for a missing or unloadable binary
            raise FmuFileError(f"{role} FMU {self.path}: its binary cannot be loaded: {e}") from None
        dll = self.slave.dll
        vr_p, dbl_p, int_p = POINTER(c_uint), POINTER(c_double), POINTER(c_int)

        def bind(name: str, restype, *argtypes):
            try:
                f = getattr(dll, name)
            except AttributeError:
                raise FmuFileError(f"{role} FMU {self.path}: its binary does not export {name}") from None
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
        self.Reset = bind("fmi2Reset", c_int, c_void_p)

    def value_references(self, names: list[str]) -> ctypes.Array:
        """A ctypes array of the value references of ``names``, in order."""
        missing = [n for n in names if n not in self.md.variables]
        if missing:
            raise FmuFileError(f"{self.role} FMU ({self.md.model_identifier}) lacks the variables {missing} "
                               f"of the closed loop's interface")
        return (c_uint * len(names))(*(self.md.variables[n].value_reference for n in names))

    def instantiate(self, instance_name: str, log: FmuLog) -> FmuInstance:
        """fmi2Instantiate, its messages going to ``log``; FmuFailure if the FMU refuses."""
        token = next(_TOKENS)
        _ROUTES[token] = log
        callbacks = _callbacks(token)
        resource = (Path(self.unzip_dir) / "resources").as_uri()
        handle = self.Instantiate(instance_name.encode(), FMI2_COSIMULATION, self.md.guid.encode(),
                                  resource.encode(), ctypes.addressof(callbacks), 0, 0)
        if not handle:
            del _ROUTES[token]
            raise FmuFailure(self.role, "fmi2Instantiate", 0.0, FMI2_ERROR, log.problems(instance_name))
        # loggingOn = false at fmi2Instantiate, then switch on just the two status categories: a
        # master reports errors and warnings, and logAll/logEvents would send every call through
        # the Python callback. Errors are logged whatever the categories say (docs/interface.md).
        categories = (c_char_p * 2)(b"logStatusError", b"logStatusWarning")
        self.SetDebugLogging(handle, 1, 2, categories)
        return FmuInstance(self, handle, instance_name, log, callbacks, token)


class FmuInstance:
    """One instance: its handle for the hot loop's raw calls, and the slow-path helpers."""

    def __init__(self, unit: FmuUnit, handle: int, name: str, log: FmuLog, callbacks, token: int) -> None:
        self.unit, self.handle, self.name, self.log = unit, handle, name, log
        self._callbacks = callbacks  # the FMU may keep the struct's address until it is freed
        self._token = token
        self.initialized = False  # fmi2Terminate is legal only after initialization

    def failure(self, status: int, call: str, t: float) -> FmuFailure:
        return FmuFailure(self.unit.role, call, t, status, self.log.problems(self.name))

    def check(self, status: int, call: str, t: float = 0.0) -> None:
        """Warnings pass (they are in the log); Discard, Error and Fatal raise FmuFailure."""
        if status >= FMI2_DISCARD:
            raise self.failure(status, call, t)

    def set_values(self, items: list[tuple[ScalarVariable, object]]) -> None:
        """One Set call per base type with every value of that type."""
        unit = self.unit
        for type_name, setter, ctype in (("Real", unit.SetReal, c_double), ("Integer", unit.SetInteger, c_int),
                                         ("Boolean", unit.SetBoolean, c_int)):
            chosen = [(v, val) for v, val in items if v.type == type_name]
            if not chosen:
                continue
            vrs = (c_uint * len(chosen))(*(v.value_reference for v, _ in chosen))
            vals = (ctype * len(chosen))(*(float(val) if type_name == "Real" else int(val) for _, val in chosen))
            names = ", ".join(f"{v.name}={val}" for v, val in chosen)
            self.check(setter(self.handle, vrs, len(chosen), vals), f"fmi2Set{type_name}({names})")

    def initialize(self, stop_time: float) -> None:
        """fmi2SetupExperiment(start 0, stop ``stop_time``), enter and exit initialization."""
        unit = self.unit
        self.check(unit.SetupExperiment(self.handle, 0, 0.0, 0.0, 1, stop_time), "fmi2SetupExperiment")
        self.check(unit.EnterInitializationMode(self.handle), "fmi2EnterInitializationMode")
        self.check(unit.ExitInitializationMode(self.handle), "fmi2ExitInitializationMode")
        self.initialized = True

    def get_reals(self, names: list[str], t: float, what: str) -> list[float]:
        """fmi2GetReal of ``names`` (slow path: builds its arrays each call)."""
        vrs = self.unit.value_references(names)
        values = (c_double * len(names))()
        self.check(self.unit.GetReal(self.handle, vrs, len(names), values), f"fmi2GetReal({what})", t)
        return list(values)

    def set_reals(self, names: list[str], values: list[float], t: float, what: str) -> None:
        vrs = self.unit.value_references(names)
        buf = (c_double * len(names))(*values)
        self.check(self.unit.SetReal(self.handle, vrs, len(names), buf), f"fmi2SetReal({what})", t)

    def reset(self, log: FmuLog) -> bool:
        """fmi2Reset, for the next run: the instance is then as fmi2Instantiate gave it
        (docs/interface.md: bit-equal to a fresh one once initialized) and its messages go to
        ``log`` from now on. False when the FMU refuses (after fmi2Fatal): free it then."""
        _ROUTES[self._token] = self.log = log
        if self.unit.Reset(self.handle) >= FMI2_DISCARD:
            return False
        self.initialized = False
        return True

    def free(self, terminate: bool) -> None:
        """fmi2Terminate (if ``terminate`` and the instance was initialized: one in the Error
        state accepts only Get*, Reset and FreeInstance), then fmi2FreeInstance. Idempotent."""
        if not self.handle:
            return
        if terminate and self.initialized:
            self.unit.Terminate(self.handle)
        self.unit.FreeInstance(self.handle)
        self.handle = 0
        _ROUTES.pop(self._token, None)


_UNITS: dict[tuple[str, float], FmuUnit] = {}


def existing_fmu(path: str | Path, role: str) -> Path:
    """``path`` if it is a file; FileNotFoundError saying how to build the FMUs otherwise."""
    p = Path(path)
    if not p.is_file():
        raise FileNotFoundError(
            f"{role} FMU not found at {p}. Build the FMUs first: run `cargo fmu` in the repository "
            f"root (writes target/fmu/fmu_plant.fmu and target/fmu/fmu_controller.fmu), or pass --fmu-dir."
        )
    return p


def load_unit(fmu_path: str | Path, role: str) -> FmuUnit:
    """Extract and load an FMU once per process (keyed by path and modification time)."""
    p = existing_fmu(fmu_path, role).resolve()
    key = (str(p), p.stat().st_mtime)
    if key not in _UNITS:
        _UNITS[key] = FmuUnit(p, role)
    return _UNITS[key]
