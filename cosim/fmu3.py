"""One FMI 3.0 Co-Simulation FMU, called through its C functions with ctypes.

The FMI 3.0 counterpart of :mod:`cosim.fmu`, and for the same reason: fmpy's ``FMU3Slave`` is
used only to load the FMU's shared library from the extracted folder. Its calls go through a
Python wrapper that looks the function up, checks the status and raises on every call, and its
``getFloat64``/``setFloat64`` build lists; the closed loop calls the functions bound here, with
their argtypes, directly, and decides itself what a status means.

What differs from FMI 2.0 (docs/fmi3.md): one value-reference space; an array variable is set
or got whole (``nValues`` counts its elements); ``fmi3Boolean`` is a C ``bool``; an Enumeration
is set with fmi3SetInt64; the logger callback is not variadic and has no instance-name argument
(the FMU prefixes its messages with ``[name]``), so a plain ctypes callback suffices, and it
finds the run's log through the ``instanceEnvironment`` pointer, as in FMI 2.0. An instance
leaves Initialization Mode into Step Mode, or into Event Mode when it was created with
``eventModeUsed``; every fmi3Error moves it to Terminated, where fmi3Terminate is not allowed.
"""

from __future__ import annotations

import atexit
import ctypes
import itertools
import shutil
import sys
import tempfile
import zipfile
from ctypes import CFUNCTYPE, POINTER, c_bool, c_char_p, c_double, c_int, c_int64, c_size_t, c_uint, c_void_p
from pathlib import Path

from .fmu import FMI2_DISCARD as FMI3_DISCARD  # the status codes 0..4 are the same in both standards
from .fmu import FMI2_ERROR as FMI3_ERROR
from .fmu import FmuFailure, FmuLog, LogRecord, status_name
from .modeldesc import FmuFileError, ScalarVariable
from .modeldesc3 import ModelDescription3, read_model_description3

#: The ctypes type of one value of each FMI 3.0 variable type this driver sets or gets.
C_TYPES = {"Float64": c_double, "Boolean": c_bool, "Int64": c_int64, "Enumeration": c_int64}
#: The fmi3Get/fmi3Set suffix of each variable type (an Enumeration goes through Int64, §2.2).
CALL_TYPES = {"Float64": "Float64", "Boolean": "Boolean", "Int64": "Int64", "Enumeration": "Int64"}

#: Instance modes (docs/fmi3.md "States"): fmi3Terminate is allowed in Event and Step Mode only.
INSTANTIATED, INITIALIZATION, EVENT, STEP = "Instantiated", "Initialization Mode", "Event Mode", "Step Mode"


# ---------------------------------------------------------------------------------------------
# The log: one C callback, routed to the run's FmuLog by the instanceEnvironment token
# ---------------------------------------------------------------------------------------------

LogMessageCallback = CFUNCTYPE(None, c_void_p, c_int, c_char_p, c_char_p)

_ROUTES: dict[int, tuple[FmuLog, str]] = {}
_TOKENS = itertools.count(1)  # 0 would arrive as a NULL environment


def _message_text(raw: bytes | None, instance: str) -> str:
    """The FMU's message without its ``[instance]`` prefix, with FMI 3.0's ``##`` as ``#``."""
    text = raw.decode("utf-8", errors="replace") if raw else ""
    prefix = f"[{instance}] "
    if text.startswith(prefix):
        text = text[len(prefix):]
    return text.replace("##", "#")


def _route(env: int | None, status: int, category: bytes | None, message: bytes | None) -> None:
    # Called from C: must never raise.
    try:
        route = _ROUTES.get(env or 0)
        if route is None:  # an instance this module did not create, or one already freed
            text = message.decode("utf-8", errors="replace") if message else ""
            print(f"FMU message outside any run: {status_name(int(status))}: {text}", file=sys.stderr)
            return
        log, instance = route
        category_text = category.decode("utf-8", errors="replace") if category else ""
        log.add(LogRecord(instance, int(status), category_text, _message_text(message, instance)))
    except Exception:  # pragma: no cover - defensive
        pass


#: The one callback, alive for the life of the process (an FMU keeps its address).
_LOGGER = LogMessageCallback(_route)


# ---------------------------------------------------------------------------------------------
# Failures
# ---------------------------------------------------------------------------------------------


class Fmi3Failure(FmuFailure):
    """An FMI 3.0 call returned Discard, Error or Fatal, or a DoStep asked to stop."""

    def __init__(self, unit: str, call: str, t: float, status: int, fmu_messages: list[str]) -> None:
        super().__init__(unit, call, t, status, fmu_messages)
        Exception.__init__(self, f"{unit} FMU: {call} returned fmi3{status_name(status)} at t = {t:.6g} s: "
                                 f"{self.fmu_says()}")


# ---------------------------------------------------------------------------------------------
# An FMU and its instances
# ---------------------------------------------------------------------------------------------


class FmuUnit3:
    """An extracted FMI 3.0 FMU with its library loaded; the raw ctypes functions bound once."""

    def __init__(self, fmu_path: str | Path, role: str) -> None:
        from fmpy.fmi3 import FMU3Slave

        self.path = Path(fmu_path)
        self.role = role
        self.md: ModelDescription3 = read_model_description3(self.path)
        self.unzip_dir = tempfile.mkdtemp(prefix=f"cosim3_{role}_")
        atexit.register(shutil.rmtree, self.unzip_dir, True)
        try:
            with zipfile.ZipFile(self.path) as zf:
                zf.extractall(self.unzip_dir)
            self.slave = FMU3Slave(guid=self.md.guid, modelIdentifier=self.md.model_identifier,
                                   unzipDirectory=self.unzip_dir, instanceName=role)
        except Exception as e:  # fmpy raises plain Exceptions for a missing or unloadable binary
            raise FmuFileError(f"{role} FMU {self.path}: its binary cannot be loaded: {e}") from None
        dll = self.slave.dll
        vr_p = POINTER(c_uint)

        def bind(name: str, restype, *argtypes):
            try:
                f = getattr(dll, name)
            except AttributeError:
                raise FmuFileError(f"{role} FMU {self.path}: its binary does not export {name}") from None
            f.restype = restype
            f.argtypes = list(argtypes)
            return f

        self.InstantiateCoSimulation = bind(
            "fmi3InstantiateCoSimulation", c_void_p, c_char_p, c_char_p, c_char_p, c_bool, c_bool, c_bool, c_bool,
            vr_p, c_size_t, c_void_p, LogMessageCallback, c_void_p)
        self.FreeInstance = bind("fmi3FreeInstance", None, c_void_p)
        self.SetDebugLogging = bind("fmi3SetDebugLogging", c_int, c_void_p, c_bool, c_size_t, POINTER(c_char_p))
        self.EnterInitializationMode = bind("fmi3EnterInitializationMode", c_int, c_void_p, c_bool, c_double,
                                            c_double, c_bool, c_double)
        self.ExitInitializationMode = bind("fmi3ExitInitializationMode", c_int, c_void_p)
        self.EnterEventMode = bind("fmi3EnterEventMode", c_int, c_void_p)
        self.EnterStepMode = bind("fmi3EnterStepMode", c_int, c_void_p)
        # The out-arguments of these two, called at every step, are passed as addresses (ints):
        # ctypes converts an argument declared POINTER(...) several times slower than a void*.
        self.UpdateDiscreteStates = bind("fmi3UpdateDiscreteStates", c_int, c_void_p, *[c_void_p] * 6)
        self.Terminate = bind("fmi3Terminate", c_int, c_void_p)
        self.DoStep = bind("fmi3DoStep", c_int, c_void_p, c_double, c_double, c_bool, *[c_void_p] * 4)
        self.getters, self.setters = {}, {}
        for call_type, ctype in (("Float64", c_double), ("Boolean", c_bool), ("Int64", c_int64)):
            self.getters[call_type] = bind(f"fmi3Get{call_type}", c_int, c_void_p, vr_p, c_size_t,
                                           POINTER(ctype), c_size_t)
            self.setters[call_type] = bind(f"fmi3Set{call_type}", c_int, c_void_p, vr_p, c_size_t,
                                           POINTER(ctype), c_size_t)
        self.GetFloat64, self.SetFloat64 = self.getters["Float64"], self.setters["Float64"]

    def value_references(self, variables: list[str],
                         what: str = "the closed loop's interface") -> tuple[ctypes.Array, int]:
        """A ctypes array of the value references of the variables named, and the number of
        values they hold together (an array counts all its elements)."""
        missing = [n for n in variables if n not in self.md.arrays]
        if missing:
            raise FmuFileError(f"{self.role} FMU ({self.md.model_identifier}) lacks the variables {missing} of {what}")
        chosen = [self.md.arrays[n] for n in variables]
        return (c_uint * len(chosen))(*(v.value_reference for v in chosen)), sum(v.size for v in chosen)

    def instantiate(self, instance_name: str, log: FmuLog, event_mode: bool) -> FmuInstance3:
        """fmi3InstantiateCoSimulation (``eventModeUsed`` = ``event_mode``), its messages going
        to ``log``; Fmi3Failure if the FMU refuses."""
        token = next(_TOKENS)
        _ROUTES[token] = (log, instance_name)
        resources = str(Path(self.unzip_dir) / "resources") + "/"
        handle = self.InstantiateCoSimulation(instance_name.encode(), self.md.guid.encode(), resources.encode(),
                                              False, False, event_mode, False, None, 0, token, _LOGGER, None)
        if not handle:
            del _ROUTES[token]
            raise Fmi3Failure(self.role, "fmi3InstantiateCoSimulation", 0.0, FMI3_ERROR, log.problems(instance_name))
        # loggingOn = false at instantiation, then only the two status categories: errors are
        # logged whatever the categories say (docs/fmi3.md), and logEvents/logAll would send
        # every call through the Python callback.
        categories = (c_char_p * 2)(b"logStatusError", b"logStatusWarning")
        self.SetDebugLogging(handle, True, 2, categories)
        return FmuInstance3(self, handle, instance_name, log, token)


class FmuInstance3:
    """One instance: its handle for the hot loop's raw calls, its mode, and the slow path."""

    def __init__(self, unit: FmuUnit3, handle: int, name: str, log: FmuLog, token: int) -> None:
        self.unit, self.handle, self.name, self.log = unit, handle, name, log
        self._token = token
        self.mode = INSTANTIATED

    def failure(self, status: int, call: str, t: float) -> Fmi3Failure:
        return Fmi3Failure(self.unit.role, call, t, status, self.log.problems(self.name))

    def check(self, status: int, call: str, t: float = 0.0) -> None:
        """Warnings pass (they are in the log); Discard, Error and Fatal raise Fmi3Failure."""
        if status >= FMI3_DISCARD:
            raise self.failure(status, call, t)

    def set_values(self, items: list[tuple[ScalarVariable, object]]) -> None:
        """The scenario's element values (``cosim.scenario.resolve`` against the element view),
        each array given whole: the elements the scenario leaves alone keep their start values.
        One Set call per variable type with every variable of that type."""
        md = self.unit.md
        arrays: dict[str, list] = {}
        given: dict[str, list[str]] = {}
        for element, value in items:
            var, index = md.variable_of(element.name)
            if var.name not in arrays:
                if var.start is None:
                    raise FmuFileError(f"{self.unit.role} FMU ({md.model_identifier}): {var.name} has no start "
                                       f"value, so {element.name} cannot be set alone")
                arrays[var.name] = list(var.start)
                given[var.name] = []
            arrays[var.name][index] = value
            given[var.name].append(f"{element.name}={value}")
        by_type: dict[str, list[str]] = {}
        for name in arrays:
            by_type.setdefault(CALL_TYPES[md.arrays[name].type], []).append(name)
        for call_type, names in by_type.items():
            ctype = C_TYPES[call_type]
            vrs = (c_uint * len(names))(*(md.arrays[n].value_reference for n in names))
            flat = [ctype(v).value for n in names for v in arrays[n]]
            values = (ctype * len(flat))(*flat)
            what = ", ".join(s for n in names for s in given[n])
            self.check(self.unit.setters[call_type](self.handle, vrs, len(names), values, len(flat)),
                       f"fmi3Set{call_type}({what})")

    def enter_initialization(self, stop_time: float) -> None:
        """fmi3EnterInitializationMode(no tolerance, start 0, stop ``stop_time``)."""
        self.check(self.unit.EnterInitializationMode(self.handle, False, 0.0, 0.0, True, stop_time),
                   "fmi3EnterInitializationMode")
        self.mode = INITIALIZATION

    def exit_initialization(self, event_mode: bool) -> None:
        """fmi3ExitInitializationMode: into Event Mode if instantiated with eventModeUsed."""
        self.check(self.unit.ExitInitializationMode(self.handle), "fmi3ExitInitializationMode")
        self.mode = EVENT if event_mode else STEP

    def get_float64(self, variables: list[str], t: float, what: str) -> list[float]:
        """fmi3GetFloat64 of whole variables, their elements in row-major order (slow path)."""
        vrs, n = self.unit.value_references(variables, what)
        values = (c_double * n)()
        self.check(self.unit.GetFloat64(self.handle, vrs, len(vrs), values, n), f"fmi3GetFloat64({what})", t)
        return list(values)

    def set_float64(self, variables: list[str], values: list[float], t: float, what: str) -> None:
        vrs, n = self.unit.value_references(variables, what)
        buf = (c_double * n)(*values)
        self.check(self.unit.SetFloat64(self.handle, vrs, len(vrs), buf, n), f"fmi3SetFloat64({what})", t)

    def free(self, terminate: bool) -> None:
        """fmi3Terminate (if ``terminate`` and the instance is in Event or Step Mode: after an
        fmi3Error it is Terminated already), then fmi3FreeInstance. Idempotent."""
        if not self.handle:
            return
        if terminate and self.mode in (EVENT, STEP):
            self.unit.Terminate(self.handle)
        self.unit.FreeInstance(self.handle)
        self.handle = 0
        _ROUTES.pop(self._token, None)


_UNITS: dict[tuple[str, float], FmuUnit3] = {}


def existing_fmu3(path: str | Path, role: str) -> Path:
    """``path`` if it is a file; FileNotFoundError saying how to build the FMI 3.0 FMUs otherwise."""
    p = Path(path)
    if not p.is_file():
        raise FileNotFoundError(
            f"{role} FMI 3.0 FMU not found at {p}. Build the FMUs first: run `cargo fmu` in the repository "
            f"root (writes target/fmu/fmi3/fmu_plant.fmu and target/fmu/fmi3/fmu_controller.fmu), or pass --fmu-dir."
        )
    return p


def load_unit3(fmu_path: str | Path, role: str) -> FmuUnit3:
    """Extract and load an FMI 3.0 FMU once per process (keyed by path and modification time)."""
    p = existing_fmu3(fmu_path, role).resolve()
    key = (str(p), p.stat().st_mtime)
    if key not in _UNITS:
        _UNITS[key] = FmuUnit3(p, role)
    return _UNITS[key]

