"""The raw FMI 3.0 C API of a packaged FMU through ctypes, as a careless importer would call it.

No fmpy on the call path: the shared library is taken out of target/fmu/fmi3/<id>.fmu and every
one of the 75 functions of ``fmi3Functions.h`` is called with exactly the arguments a test passes,
NULL included (``None``). Used by test_fmi3_misuse.py.

C types as the header declares them: ``fmi3Boolean`` is a C ``bool`` (one byte, ``c_bool``),
``fmi3ValueReference`` a ``uint32``, ``size_t`` every count; fmi3Get*/fmi3Set* take
``nValueReferences`` *and* ``nValues`` (the elements of the arrays the references name).

The logger: ``fmi3LogMessageCallback(env, status, category, message)`` is not variadic (unlike
FMI 2.0's); the message is plain text in which FMI 3.0 reserves ``#`` (``#vr#`` names a variable),
so a literal ``#`` comes doubled. Each record keeps the message as sent; ``text`` reads ``##`` as
``#`` and ``lone_hash`` flags a ``#`` that is not doubled (these FMUs never name a variable that
way). The FMU prefixes each message with ``[instanceName]``, as the FMI 3.0 callback has no name
argument.
"""

from __future__ import annotations

import ctypes as C
import itertools
import json
import math
import re
import zipfile
from dataclasses import dataclass
from pathlib import Path

from fmpy import read_model_description

from fmi2_raw import encode_blob, split_blob

REPO_ROOT = Path(__file__).resolve().parents[2]

OK, WARNING, DISCARD, ERROR, FATAL = range(5)
STATUS_NAMES = {OK: "fmi3OK", WARNING: "fmi3Warning", DISCARD: "fmi3Discard", ERROR: "fmi3Error",
                FATAL: "fmi3Fatal"}

# The states of the FMI 3.0 Co-Simulation state machine, in the column order of
# fmi3/src/state.rs's SPEC (FMI 3.0 sections 2.3 and 4.2).
STATES = ("StartAndEnd", "Instantiated", "ConfigurationMode", "InitializationMode", "EventMode", "StepMode",
          "IntermediateUpdateMode", "ReconfigurationMode", "Terminated", "Fatal")

# The FMI 3.0 magic of a serialized FMU state (runtime/src/fmu_state.rs); the FMI 2.0 one is FMI2RSST.
MAGIC = b"FMI3RSST"

P = C.POINTER
_vp, _bool, _dbl, _sz, _str, _vr = C.c_void_p, C.c_bool, C.c_double, C.c_size_t, C.c_char_p, C.c_uint32
_status = C.c_int
_u64, _i32, _i64 = C.c_uint64, C.c_int32, C.c_int64

LOG_MESSAGE = C.CFUNCTYPE(None, C.c_void_p, C.c_int, C.c_char_p, C.c_char_p)
INTERMEDIATE_UPDATE = C.CFUNCTYPE(None, C.c_void_p, C.c_double, C.c_bool, C.c_bool, C.c_bool, C.c_bool,
                                  P(C.c_bool), P(C.c_double))
CLOCK_UPDATE = C.CFUNCTYPE(None, C.c_void_p)
PREEMPTION = C.CFUNCTYPE(None)

# The element type of each fmi3Get/Set{VariableType} value array.
VALUE_TYPES = {"Float32": C.c_float, "Float64": C.c_double, "Int8": C.c_int8, "UInt8": C.c_uint8,
               "Int16": C.c_int16, "UInt16": C.c_uint16, "Int32": C.c_int32, "UInt32": C.c_uint32,
               "Int64": C.c_int64, "UInt64": C.c_uint64, "Boolean": C.c_bool, "String": C.c_char_p,
               "Binary": P(C.c_uint8), "Clock": C.c_bool}


def _get_set_signatures() -> dict[str, tuple[object, list[object]]]:
    signatures: dict[str, tuple[object, list[object]]] = {}
    for type_name, value in VALUE_TYPES.items():
        if type_name == "Binary":
            signatures["fmi3GetBinary"] = (_status, [_vp, P(_vr), _sz, P(_sz), P(value), _sz])
            signatures["fmi3SetBinary"] = (_status, [_vp, P(_vr), _sz, P(_sz), P(value), _sz])
        elif type_name == "Clock":  # no nValues: a clock is never an array element count
            signatures["fmi3GetClock"] = (_status, [_vp, P(_vr), _sz, P(value)])
            signatures["fmi3SetClock"] = (_status, [_vp, P(_vr), _sz, P(value)])
        else:
            signatures[f"fmi3Get{type_name}"] = (_status, [_vp, P(_vr), _sz, P(value), _sz])
            signatures[f"fmi3Set{type_name}"] = (_status, [_vp, P(_vr), _sz, P(value), _sz])
    return signatures


_DERIVATIVE = [_vp, P(_vr), _sz, P(_vr), _sz, P(_dbl), _sz, P(_dbl), _sz]

# Every function of fmi3Functions.h (FMI 3.0), argument by argument as fmi3FunctionTypes.h declares it.
SIGNATURES: dict[str, tuple[object, list[object]]] = {
    "fmi3GetVersion": (_str, []),
    "fmi3SetDebugLogging": (_status, [_vp, _bool, _sz, P(_str)]),
    "fmi3InstantiateModelExchange": (_vp, [_str, _str, _str, _bool, _bool, _vp, LOG_MESSAGE]),
    "fmi3InstantiateCoSimulation": (_vp, [_str, _str, _str, _bool, _bool, _bool, _bool, P(_vr), _sz, _vp,
                                          LOG_MESSAGE, INTERMEDIATE_UPDATE]),
    "fmi3InstantiateScheduledExecution": (_vp, [_str, _str, _str, _bool, _bool, _vp, LOG_MESSAGE, CLOCK_UPDATE,
                                                PREEMPTION, PREEMPTION]),
    "fmi3FreeInstance": (None, [_vp]),
    "fmi3EnterInitializationMode": (_status, [_vp, _bool, _dbl, _dbl, _bool, _dbl]),
    "fmi3ExitInitializationMode": (_status, [_vp]),
    "fmi3EnterEventMode": (_status, [_vp]),
    "fmi3Terminate": (_status, [_vp]),
    "fmi3Reset": (_status, [_vp]),
    **_get_set_signatures(),
    "fmi3GetNumberOfVariableDependencies": (_status, [_vp, _vr, P(_sz)]),
    "fmi3GetVariableDependencies": (_status, [_vp, _vr, P(_sz), P(_vr), P(_sz), P(C.c_int), _sz]),
    "fmi3GetFMUState": (_status, [_vp, P(_vp)]),
    "fmi3SetFMUState": (_status, [_vp, _vp]),
    "fmi3FreeFMUState": (_status, [_vp, P(_vp)]),
    "fmi3SerializedFMUStateSize": (_status, [_vp, _vp, P(_sz)]),
    "fmi3SerializeFMUState": (_status, [_vp, _vp, _vp, _sz]),
    "fmi3DeserializeFMUState": (_status, [_vp, _vp, _sz, P(_vp)]),
    "fmi3GetDirectionalDerivative": (_status, _DERIVATIVE),
    "fmi3GetAdjointDerivative": (_status, _DERIVATIVE),
    "fmi3EnterConfigurationMode": (_status, [_vp]),
    "fmi3ExitConfigurationMode": (_status, [_vp]),
    "fmi3GetIntervalDecimal": (_status, [_vp, P(_vr), _sz, P(_dbl), P(C.c_int)]),
    "fmi3GetIntervalFraction": (_status, [_vp, P(_vr), _sz, P(_u64), P(_u64), P(C.c_int)]),
    "fmi3GetShiftDecimal": (_status, [_vp, P(_vr), _sz, P(_dbl)]),
    "fmi3GetShiftFraction": (_status, [_vp, P(_vr), _sz, P(_u64), P(_u64)]),
    "fmi3SetIntervalDecimal": (_status, [_vp, P(_vr), _sz, P(_dbl)]),
    "fmi3SetIntervalFraction": (_status, [_vp, P(_vr), _sz, P(_u64), P(_u64)]),
    "fmi3SetShiftDecimal": (_status, [_vp, P(_vr), _sz, P(_dbl)]),
    "fmi3SetShiftFraction": (_status, [_vp, P(_vr), _sz, P(_u64), P(_u64)]),
    "fmi3EvaluateDiscreteStates": (_status, [_vp]),
    "fmi3UpdateDiscreteStates": (_status, [_vp, P(_bool), P(_bool), P(_bool), P(_bool), P(_bool), P(_dbl)]),
    "fmi3EnterContinuousTimeMode": (_status, [_vp]),
    "fmi3CompletedIntegratorStep": (_status, [_vp, _bool, P(_bool), P(_bool)]),
    "fmi3SetTime": (_status, [_vp, _dbl]),
    "fmi3SetContinuousStates": (_status, [_vp, P(_dbl), _sz]),
    "fmi3GetContinuousStateDerivatives": (_status, [_vp, P(_dbl), _sz]),
    "fmi3GetEventIndicators": (_status, [_vp, P(_dbl), _sz]),
    "fmi3GetContinuousStates": (_status, [_vp, P(_dbl), _sz]),
    "fmi3GetNominalsOfContinuousStates": (_status, [_vp, P(_dbl), _sz]),
    "fmi3GetNumberOfEventIndicators": (_status, [_vp, P(_sz)]),
    "fmi3GetNumberOfContinuousStates": (_status, [_vp, P(_sz)]),
    "fmi3EnterStepMode": (_status, [_vp]),
    "fmi3GetOutputDerivatives": (_status, [_vp, P(_vr), _sz, P(_i32), P(_dbl), _sz]),
    "fmi3DoStep": (_status, [_vp, _dbl, _dbl, _bool, P(_bool), P(_bool), P(_bool), P(_dbl)]),
    "fmi3ActivateModelPartition": (_status, [_vp, _vr, _dbl]),
}

# Functions without an fmi3Instance argument.
NO_INSTANCE = ("fmi3GetVersion", "fmi3InstantiateModelExchange", "fmi3InstantiateCoSimulation",
               "fmi3InstantiateScheduledExecution")


def calling_sequence_table() -> dict[str, frozenset[str]]:
    """fmi3/src/state.rs's SPEC (FMI 3.0's Co-Simulation table written out, checked against the
    runtime's TABLE by that crate's own test): function name -> the states it may be called in."""
    source = (REPO_ROOT / "fmi3" / "src" / "state.rs").read_text(encoding="utf-8")
    rows = re.findall(r'\("(fmi3\w+)", "([x.]{10})"\)', source)
    table = {name: frozenset(s for s, mark in zip(STATES, marks) if mark == "x") for name, marks in rows}
    assert len(rows) == len(table) == 75, f"state.rs SPEC has {len(rows)} rows, {len(table)} distinct"
    assert set(table) == set(SIGNATURES), "state.rs SPEC and the 75 functions of fmi3Functions.h differ"
    return table


@dataclass
class LogRecord:
    environment: int
    status: int
    category: str | None
    message: str

    @property
    def text(self) -> str:
        return self.message.replace("##", "#")

    @property
    def lone_hash(self) -> bool:
        return "#" in self.message.replace("##", "")

    @property
    def instance_name(self) -> str | None:
        m = re.match(r"\[(.*?)\] ", self.message)
        return m.group(1) if m else None


@dataclass
class Variable:
    name: str
    vr: int
    type: str  # Float64, Int64 (fmpy: Enumeration), Boolean
    causality: str
    variability: str
    elements: int
    start: list[float] | None
    dims: tuple[int, ...] = ()


def _start_values(value, type_: str) -> list[float] | None:
    if value is None:
        return None
    words = str(value).split()
    return [float({"true": 1, "false": 0}.get(w, w)) for w in words]


class Fmu:
    """One packaged FMI 3.0 FMU's shared library loaded with ctypes, its description and a log
    recorder (one callback shared by every instance; the instance environment tells them apart)."""

    _environments = itertools.count(1)

    def __init__(self, fmu_path: Path, scratch: Path):
        self.path = fmu_path
        md = read_model_description(str(fmu_path))
        assert md.fmiVersion == "3.0", f"{fmu_path} is FMI {md.fmiVersion}"
        self.token: str = md.instantiationToken
        self.model_identifier: str = md.coSimulation.modelIdentifier
        self.variables = []
        for v in md.modelVariables:
            dims = tuple(int(d.start) for d in v.dimensions)
            elements = math.prod(dims) if dims else 1
            type_ = "Int64" if v.type == "Enumeration" else v.type
            self.variables.append(Variable(v.name, v.valueReference, type_, v.causality, v.variability, elements,
                                           _start_values(v.start, type_), dims))
        self.by_name = {v.name: v for v in self.variables}
        self.by_vr = {v.vr: v for v in self.variables}
        so = scratch / f"{self.model_identifier}.so"
        with zipfile.ZipFile(fmu_path) as archive:
            so.write_bytes(archive.read(f"binaries/x86_64-linux/{self.model_identifier}.so"))
        self.so_path = so
        self.lib = C.CDLL(str(so), mode=C.RTLD_LOCAL)
        for name, (restype, argtypes) in SIGNATURES.items():
            function = getattr(self.lib, name)
            function.restype = restype
            function.argtypes = argtypes
        self.records: list[LogRecord] = []
        self.log_message = LOG_MESSAGE(self._log)  # kept alive as long as the Fmu

    def _log(self, environment, status, category, message) -> None:
        self.records.append(LogRecord(
            environment or 0, status,
            None if category is None else category.decode("utf-8", "replace"),
            "" if message is None else message.decode("utf-8", "replace"),
        ))

    def __getattr__(self, name: str):
        if name.startswith("fmi3"):
            return getattr(self.lib, name)
        raise AttributeError(name)

    def vr(self, name: str) -> int:
        return self.by_name[name].vr

    def of(self, type_: str | None = None, causality: str | None = None) -> list[Variable]:
        return [v for v in self.variables
                if (type_ is None or v.type == type_) and (causality is None or v.causality == causality)]

    def unknown_vr(self) -> int:
        return max(v.vr for v in self.variables) + 1

    def instantiate(self, name: str = "misuse", logging_on: bool = False, event_mode: bool = False) -> "Instance":
        return Instance(self, name, logging_on, event_mode)


def float64s(values) -> C.Array:
    return (C.c_double * len(values))(*values)


def int64s(values) -> C.Array:
    return (C.c_int64 * len(values))(*values)


def booleans(values) -> C.Array:
    return (C.c_bool * len(values))(*values)


def vrs(values) -> C.Array:
    return (C.c_uint32 * len(values))(*values)


ARRAYS = {"Float64": float64s, "Int64": int64s, "Boolean": booleans}


@dataclass
class StepResult:
    status: int
    event_handling_needed: bool
    terminate_simulation: bool
    early_return: bool
    last_successful_time: float


class Instance:
    """One Co-Simulation instance with its own instanceEnvironment (so its log lines are told apart)."""

    def __init__(self, fmu: Fmu, name: str = "misuse", logging_on: bool = False, event_mode: bool = False):
        self.fmu = fmu
        self.environment = next(Fmu._environments)
        self.name = name
        self.event_mode = event_mode
        self.log_start = len(fmu.records)
        self.c = fmu.fmi3InstantiateCoSimulation(name.encode(), fmu.token.encode(), None, False, logging_on,
                                                 event_mode, False, None, 0, self.environment, fmu.log_message,
                                                 INTERMEDIATE_UPDATE())
        assert self.c, f"fmi3InstantiateCoSimulation returned NULL:\n{self.dump()}"
        self.time = 0.0
        self.last_step: StepResult | None = None

    # ---- log --------------------------------------------------------------------------------
    @property
    def log(self) -> list[LogRecord]:
        return [r for r in self.fmu.records[self.log_start:] if r.environment == self.environment]

    def clear_log(self) -> None:
        self.log_start = len(self.fmu.records)

    def dump(self) -> str:
        return "\n".join(f"[{STATUS_NAMES.get(r.status, r.status)} {r.category}] {r.text}" for r in self.log)

    def errors(self) -> list[str]:
        return [r.text for r in self.log if r.status == ERROR]

    def logged(self, *needles: str, status: int | None = ERROR) -> bool:
        """Some line (of `status`, if given) holds every needle."""
        return any(all(n in r.text for n in needles) for r in self.log if status is None or r.status == status)

    # ---- lifecycle --------------------------------------------------------------------------
    def free(self) -> None:
        if self.c:
            self.fmu.fmi3FreeInstance(self.c)
            self.c = None

    def enter(self, start: float = 0.0, stop: float | None = None) -> int:
        self.time = start
        return self.fmu.fmi3EnterInitializationMode(self.c, False, 0.0, start, stop is not None, stop or 0.0)

    def exit(self) -> int:
        return self.fmu.fmi3ExitInitializationMode(self.c)

    def initialize(self, start: float = 0.0, stop: float | None = None) -> None:
        """To Step Mode (an instance with eventModeUsed leaves Initialization Mode for Event Mode,
        then goes on to Step Mode)."""
        assert self.enter(start, stop) == OK, self.dump()
        assert self.exit() == OK, self.dump()
        if self.event_mode:
            assert self.update_discrete_states()[0] == OK, self.dump()
            assert self.enter_step_mode() == OK, self.dump()

    def enter_event_mode(self) -> int:
        return self.fmu.fmi3EnterEventMode(self.c)

    def enter_step_mode(self) -> int:
        return self.fmu.fmi3EnterStepMode(self.c)

    def update_discrete_states(self) -> tuple[int, list[bool], float]:
        flags = [C.c_bool(True) for _ in range(5)]
        next_time = C.c_double(math.nan)
        status = self.fmu.fmi3UpdateDiscreteStates(self.c, *[C.byref(f) for f in flags], C.byref(next_time))
        return status, [f.value for f in flags], next_time.value

    def terminate(self) -> int:
        return self.fmu.fmi3Terminate(self.c)

    def reset(self) -> int:
        return self.fmu.fmi3Reset(self.c)

    def do_step(self, point: float, h: float) -> StepResult:
        flags = [C.c_bool(True) for _ in range(3)]
        last = C.c_double(math.nan)
        status = self.fmu.fmi3DoStep(self.c, point, h, False, *[C.byref(f) for f in flags], C.byref(last))
        self.last_step = StepResult(status, flags[0].value, flags[1].value, flags[2].value, last.value)
        return self.last_step

    def step(self, h: float, point: float | None = None) -> int:
        start = self.time if point is None else point
        result = self.do_step(start, h)
        if result.status == OK:
            self.time = start + h
        return result.status

    def reported_state(self) -> str:
        """The calling-sequence state the FMU reports, read without changing it: the `state` of
        the serialized FMU state (runtime/src/fmu_state.rs payload; `TerminatedByError` is the
        Terminated of an fmi3Error, which keeps the last good outputs). FMU states may be taken in
        every state from Instantiated to Terminated."""
        return self.payload()["state"]

    def payload(self) -> dict:
        """The JSON payload of a fresh FMU state of the instance (taken, serialized, freed)."""
        state = self.get_state()
        try:
            _, token, payload = split_blob(self.serialize(state))
            assert token == self.fmu.token
            return json.loads(payload)
        finally:
            self.free_state(state)

    # ---- values -----------------------------------------------------------------------------
    def _resolve(self, names_or_vrs) -> tuple[list[int], int]:
        refs, count = [], 0
        for n in names_or_vrs:
            v = self.fmu.by_name[n] if isinstance(n, str) else self.fmu.by_vr.get(n)
            refs.append(v.vr if isinstance(n, str) else n)
            count += v.elements if v is not None else 1
        return refs, count

    def get_float64(self, names_or_vrs, n_values: int | None = None) -> tuple[int, list[float]]:
        refs, count = self._resolve(names_or_vrs)
        count = count if n_values is None else n_values
        out = float64s([math.nan] * count)
        status = self.fmu.fmi3GetFloat64(self.c, vrs(refs), len(refs), out, count)
        return status, list(out)

    def get(self, *names: str) -> list[float]:
        """The values of `names` (arrays flattened), asserting fmi3OK."""
        status, values = self.get_float64(names)
        assert status == OK, f"fmi3GetFloat64({names}) = {STATUS_NAMES.get(status, status)}\n{self.dump()}"
        return values

    def set_float64(self, names_or_vrs, values, n_values: int | None = None) -> int:
        refs, _ = self._resolve(names_or_vrs)
        values = list(values)
        count = len(values) if n_values is None else n_values
        return self.fmu.fmi3SetFloat64(self.c, vrs(refs), len(refs), float64s(values), count)

    def set(self, **values) -> int:
        """fmi3SetFloat64 of every named variable in one call; an array takes a list."""
        flat: list[float] = []
        for name, value in values.items():
            flat.extend(value if isinstance(value, (list, tuple)) else [value])
        return self.set_float64(list(values), flat)

    def set_named(self, name: str, value) -> int:
        """Any variable by its type: Float64, Int64 (integers and enumerations) or Boolean."""
        v = self.fmu.by_name[name]
        values = list(value) if isinstance(value, (list, tuple)) else [value]
        function = getattr(self.fmu, f"fmi3Set{v.type}")
        return function(self.c, vrs([v.vr]), 1, ARRAYS[v.type](values), len(values))

    def float64_values(self) -> list[float]:
        """Every Float64 but time, in description order (arrays flattened)."""
        names = [v.name for v in self.fmu.of("Float64") if v.causality != "independent"]
        status, values = self.get_float64(names)
        assert status == OK, self.dump()
        return values

    def outputs(self) -> dict[str, list[float]]:
        return {v.name: self.get(v.name) for v in self.fmu.of("Float64", "output")}

    def assert_float64_finite(self) -> None:
        """Every readable Float64 (outputs included) is finite, read one variable at a time so that
        a refused one does not hide the others."""
        for v in self.fmu.of("Float64"):
            out = float64s([math.nan] * v.elements)
            status = self.fmu.fmi3GetFloat64(self.c, vrs([v.vr]), 1, out, v.elements)
            if status == OK:
                bad = [x for x in out if not math.isfinite(x)]
                assert not bad, f"{self.fmu.model_identifier}.{v.name} = {list(out)}"
            else:
                assert status == ERROR, f"fmi3GetFloat64({v.name}) = {status}"
                assert all(math.isnan(x) for x in out), f"a refused fmi3GetFloat64 wrote {v.name}"

    # ---- FMU states -------------------------------------------------------------------------
    def get_state(self) -> int:
        state = C.c_void_p()
        assert self.fmu.fmi3GetFMUState(self.c, C.byref(state)) == OK, self.dump()
        assert state.value
        return state.value

    def set_state(self, state: int) -> int:
        return self.fmu.fmi3SetFMUState(self.c, state)

    def free_state(self, state: int) -> None:
        slot = C.c_void_p(state)
        assert self.fmu.fmi3FreeFMUState(self.c, C.byref(slot)) == OK, self.dump()
        assert slot.value is None

    def serialize(self, state: int) -> bytes:
        size = C.c_size_t()
        assert self.fmu.fmi3SerializedFMUStateSize(self.c, state, C.byref(size)) == OK, self.dump()
        buffer = C.create_string_buffer(size.value)
        assert self.fmu.fmi3SerializeFMUState(self.c, state, buffer, size.value) == OK, self.dump()
        return buffer.raw

    def deserialize(self, blob: bytes, slot: C.c_void_p) -> int:
        buffer = C.create_string_buffer(blob, len(blob)) if blob else C.create_string_buffer(1)
        return self.fmu.fmi3DeserializeFMUState(self.c, buffer, len(blob), C.byref(slot))


def fmi3_blob(version: int, token: str, payload: bytes, magic: bytes = MAGIC) -> bytes:
    """A serialized FMU state in the layout of runtime/src/fmu_state.rs, with a valid CRC-32."""
    return encode_blob(magic, version, token, payload)


def rust_number(value: float) -> str:
    """A float as Rust's `{}` Display writes it (what the FMUs put in their messages): the shortest
    digits that read back, always positional (1e-15 is 0.000000000000001), NaN, inf, -inf."""
    from decimal import Decimal

    if math.isnan(value):
        return "NaN"
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    if value == 0:
        return "-0" if math.copysign(1.0, value) < 0 else "0"
    text = format(Decimal(repr(value)), "f")
    return text[:-2] if text.endswith(".0") else text
