"""The raw FMI 2.0 C API of a packaged FMU through ctypes, as a careless master would call it.

No fmpy on the call path: the shared library is taken out of the .fmu and every one of the 34
FMI 2.0 common and Co-Simulation functions is called with exactly the arguments a test passes,
NULL included (``None``). Used by test_misuse.py.

The logger: an FMI 2.0 logger is variadic (``fmi2CallbackLogger(env, name, status, category,
message, ...)``). A ctypes ``CFUNCTYPE`` callback cannot be variadic, but on x86-64 it receives
the fixed arguments in the same registers, and the message as the printf *format*. Our FMUs
double every ``%`` and pass no variadic arguments, so the format prints itself: the message is
the format with ``%%`` read as ``%``. Each record keeps both, and ``undoubled_percent`` flags a
format with a lone ``%`` (which would make a printf-style logger read arguments never passed).
"""

from __future__ import annotations

import ctypes as C
import itertools
import math
import re
import struct
import zipfile
import zlib
from dataclasses import dataclass
from pathlib import Path

from fmpy import read_model_description

REPO_ROOT = Path(__file__).resolve().parents[2]

OK, WARNING, DISCARD, ERROR, FATAL, PENDING = range(6)
STATUS_NAMES = {OK: "fmi2OK", WARNING: "fmi2Warning", DISCARD: "fmi2Discard", ERROR: "fmi2Error",
                FATAL: "fmi2Fatal", PENDING: "fmi2Pending"}
CO_SIMULATION = 1
# fmi2StatusKind
DO_STEP_STATUS, PENDING_STATUS, LAST_SUCCESSFUL_TIME, TERMINATED = range(4)

# The states of the FMI 2.0 CS state machine, in the column order of fmi2/src/state.rs's SPEC.
STATES = ("StartAndEnd", "Instantiated", "InitializationMode", "StepComplete", "StepInProgress",
          "StepFailed", "StepCanceled", "Terminated", "Error", "Fatal")

LOGGER = C.CFUNCTYPE(None, C.c_void_p, C.c_char_p, C.c_int, C.c_char_p, C.c_char_p)
STEP_FINISHED = C.CFUNCTYPE(None, C.c_void_p, C.c_int)
ALLOCATE = C.CFUNCTYPE(C.c_void_p, C.c_size_t, C.c_size_t)
FREE = C.CFUNCTYPE(None, C.c_void_p)


class CallbackFunctions(C.Structure):
    _fields_ = [
        ("logger", LOGGER),
        ("allocateMemory", ALLOCATE),
        ("freeMemory", FREE),
        ("stepFinished", STEP_FINISHED),
        ("componentEnvironment", C.c_void_p),
    ]


P = C.POINTER
_vp, _int, _uint, _dbl, _sz, _str = C.c_void_p, C.c_int, C.c_uint, C.c_double, C.c_size_t, C.c_char_p

SIGNATURES: dict[str, tuple[object, list[object]]] = {
    "fmi2GetTypesPlatform": (_str, []),
    "fmi2GetVersion": (_str, []),
    "fmi2SetDebugLogging": (_int, [_vp, _int, _sz, P(_str)]),
    "fmi2Instantiate": (_vp, [_str, _int, _str, _str, P(CallbackFunctions), _int, _int]),
    "fmi2FreeInstance": (None, [_vp]),
    "fmi2SetupExperiment": (_int, [_vp, _int, _dbl, _dbl, _int, _dbl]),
    "fmi2EnterInitializationMode": (_int, [_vp]),
    "fmi2ExitInitializationMode": (_int, [_vp]),
    "fmi2Terminate": (_int, [_vp]),
    "fmi2Reset": (_int, [_vp]),
    "fmi2GetReal": (_int, [_vp, P(_uint), _sz, P(_dbl)]),
    "fmi2GetInteger": (_int, [_vp, P(_uint), _sz, P(_int)]),
    "fmi2GetBoolean": (_int, [_vp, P(_uint), _sz, P(_int)]),
    "fmi2GetString": (_int, [_vp, P(_uint), _sz, P(_str)]),
    "fmi2SetReal": (_int, [_vp, P(_uint), _sz, P(_dbl)]),
    "fmi2SetInteger": (_int, [_vp, P(_uint), _sz, P(_int)]),
    "fmi2SetBoolean": (_int, [_vp, P(_uint), _sz, P(_int)]),
    "fmi2SetString": (_int, [_vp, P(_uint), _sz, P(_str)]),
    "fmi2GetFMUstate": (_int, [_vp, P(_vp)]),
    "fmi2SetFMUstate": (_int, [_vp, _vp]),
    "fmi2FreeFMUstate": (_int, [_vp, P(_vp)]),
    "fmi2SerializedFMUstateSize": (_int, [_vp, _vp, P(_sz)]),
    "fmi2SerializeFMUstate": (_int, [_vp, _vp, _vp, _sz]),
    "fmi2DeSerializeFMUstate": (_int, [_vp, _vp, _sz, P(_vp)]),
    "fmi2GetDirectionalDerivative": (_int, [_vp, P(_uint), _sz, P(_uint), _sz, P(_dbl), P(_dbl)]),
    "fmi2SetRealInputDerivatives": (_int, [_vp, P(_uint), _sz, P(_int), P(_dbl)]),
    "fmi2GetRealOutputDerivatives": (_int, [_vp, P(_uint), _sz, P(_int), P(_dbl)]),
    "fmi2DoStep": (_int, [_vp, _dbl, _dbl, _int]),
    "fmi2CancelStep": (_int, [_vp]),
    "fmi2GetStatus": (_int, [_vp, _int, P(_int)]),
    "fmi2GetRealStatus": (_int, [_vp, _int, P(_dbl)]),
    "fmi2GetIntegerStatus": (_int, [_vp, _int, P(_int)]),
    "fmi2GetBooleanStatus": (_int, [_vp, _int, P(_int)]),
    "fmi2GetStringStatus": (_int, [_vp, _int, P(_str)]),
}


def calling_sequence_table() -> dict[str, frozenset[str]]:
    """fmi2/src/state.rs's SPEC (the FMI 2.0 CS table written out, checked against TABLE by that
    crate's own test): function name -> the states it may be called in."""
    source = (REPO_ROOT / "fmi2" / "src" / "state.rs").read_text(encoding="utf-8")
    rows = re.findall(r'\("(fmi2\w+)", "([x.]{10})"\)', source)
    table = {name: frozenset(s for s, mark in zip(STATES, marks) if mark == "x") for name, marks in rows}
    assert set(table) == set(SIGNATURES), "state.rs SPEC and the 34 FMI 2.0 CS functions differ"
    return table


def rust_number(value: float) -> str:
    """A float as Rust's `{}` Display writes it (what the FMUs put in their messages)."""
    if math.isnan(value):
        return "NaN"
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    if value == int(value) and abs(value) < 1e16:
        return ("-" if math.copysign(1.0, value) < 0 and value == 0 else "") + str(int(value))
    text = repr(value)
    assert "e" not in text, f"rust_number: {text} needs Rust's positional form; pick another value"
    return text


@dataclass
class LogRecord:
    environment: int
    instance_name: str | None
    status: int
    category: str | None
    format: str

    @property
    def text(self) -> str:
        return self.format.replace("%%", "%")

    @property
    def undoubled_percent(self) -> bool:
        return "%" in self.format.replace("%%", "")


@dataclass
class Variable:
    name: str
    vr: int
    type: str  # Real, Integer, Boolean
    causality: str
    variability: str
    start: float | None


class Fmu:
    """One packaged FMU's shared library loaded with ctypes, its description and a logger."""

    _environments = itertools.count(1)

    def __init__(self, fmu_path: Path, scratch: Path):
        self.path = fmu_path
        md = read_model_description(str(fmu_path))
        self.guid: str = md.guid
        self.model_identifier: str = md.coSimulation.modelIdentifier
        self.variables = [
            Variable(v.name, v.valueReference, v.type, v.causality, v.variability,
                     None if v.start is None else float({"true": 1, "false": 0}.get(str(v.start), v.start)))
            for v in md.modelVariables
        ]
        self.by_name = {v.name: v for v in self.variables}
        so = scratch / f"{self.model_identifier}.so"
        with zipfile.ZipFile(fmu_path) as archive:
            so.write_bytes(archive.read(f"binaries/linux64/{self.model_identifier}.so"))
        self.lib = C.CDLL(str(so), mode=C.RTLD_LOCAL)
        for name, (restype, argtypes) in SIGNATURES.items():
            function = getattr(self.lib, name)
            function.restype = restype
            function.argtypes = argtypes
        self.records: list[LogRecord] = []
        self.logger = LOGGER(self._log)  # kept alive as long as the Fmu

    def _log(self, environment, instance_name, status, category, message) -> None:
        self.records.append(LogRecord(
            environment or 0,
            None if instance_name is None else instance_name.decode("utf-8", "replace"),
            status,
            None if category is None else category.decode("utf-8", "replace"),
            "" if message is None else message.decode("utf-8", "replace"),
        ))

    def __getattr__(self, name: str):
        if name.startswith("fmi2"):
            return getattr(self.lib, name)
        raise AttributeError(name)

    def vr(self, name: str) -> int:
        return self.by_name[name].vr

    def of(self, type_: str, causality: str | None = None) -> list[Variable]:
        return [v for v in self.variables
                if v.type == type_ and (causality is None or v.causality == causality)]

    def unknown_vr(self, type_: str) -> int:
        return max(v.vr for v in self.of(type_)) + 1

    def callbacks(self, environment: int, logger: bool = True) -> CallbackFunctions:
        return CallbackFunctions(self.logger if logger else LOGGER(), ALLOCATE(), FREE(), STEP_FINISHED(),
                                 environment)

    def instantiate(self, name: str = "misuse", logging_on: bool = False) -> "Instance":
        return Instance(self, name, logging_on)


def reals(values) -> C.Array:
    return (C.c_double * len(values))(*values)


def vrs(values) -> C.Array:
    return (C.c_uint * len(values))(*values)


def ints(values) -> C.Array:
    return (C.c_int * len(values))(*values)


class Instance:
    """One instance with its own componentEnvironment (so its log lines are told apart)."""

    def __init__(self, fmu: Fmu, name: str = "misuse", logging_on: bool = False):
        self.fmu = fmu
        self.environment = next(Fmu._environments)
        self.name = name
        self._callbacks = fmu.callbacks(self.environment)
        self.c = fmu.fmi2Instantiate(name.encode(), CO_SIMULATION, fmu.guid.encode(), b"file:///tmp",
                                     C.byref(self._callbacks), 0, int(logging_on))
        assert self.c, f"fmi2Instantiate returned NULL:\n{self.dump()}"
        self.time = 0.0
        self.log_start = len(fmu.records)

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
            self.fmu.fmi2FreeInstance(self.c)
            self.c = None

    def setup(self, start: float = 0.0, stop: float | None = None) -> int:
        self.time = start
        return self.fmu.fmi2SetupExperiment(self.c, 0, 0.0, start, int(stop is not None), stop or 0.0)

    def enter(self) -> int:
        return self.fmu.fmi2EnterInitializationMode(self.c)

    def exit(self) -> int:
        return self.fmu.fmi2ExitInitializationMode(self.c)

    def initialize(self, start: float = 0.0, stop: float | None = None) -> None:
        assert self.setup(start, stop) == OK, self.dump()
        assert self.enter() == OK, self.dump()
        assert self.exit() == OK, self.dump()

    def terminate(self) -> int:
        return self.fmu.fmi2Terminate(self.c)

    def reset(self) -> int:
        return self.fmu.fmi2Reset(self.c)

    def step(self, h: float, point: float | None = None) -> int:
        status = self.fmu.fmi2DoStep(self.c, self.time if point is None else point, h, 1)
        if status == OK:
            self.time = (self.time if point is None else point) + h
        return status

    def reported_state(self) -> str:
        """The state named by fmi2CancelStep's refusal (illegal in every state this runtime enters)."""
        mark = len(self.fmu.records)
        assert self.fmu.fmi2CancelStep(self.c) == ERROR
        for record in self.fmu.records[mark:]:
            m = re.search(r"illegal call in state (\w+)", record.text)
            if record.environment == self.environment and m:
                return m.group(1)
        raise AssertionError("fmi2CancelStep logged no 'illegal call in state' line")

    def last_successful_time(self) -> float:
        value = C.c_double(math.nan)
        assert self.fmu.fmi2GetRealStatus(self.c, LAST_SUCCESSFUL_TIME, C.byref(value)) == OK, self.dump()
        return value.value

    # ---- values -----------------------------------------------------------------------------
    def get_reals(self, names_or_vrs) -> tuple[int, list[float]]:
        refs = [self.fmu.vr(n) if isinstance(n, str) else n for n in names_or_vrs]
        out = reals([math.nan] * len(refs))
        status = self.fmu.fmi2GetReal(self.c, vrs(refs), len(refs), out)
        return status, list(out)

    def get(self, *names: str) -> list[float]:
        status, values = self.get_reals(names)
        assert status == OK, f"fmi2GetReal({names}) = {status}\n{self.dump()}"
        return values

    def set(self, **values: float) -> int:
        names = list(values)
        return self.set_reals(names, [values[n] for n in names])

    def set_reals(self, names_or_vrs, values) -> int:
        refs = [self.fmu.vr(n) if isinstance(n, str) else n for n in names_or_vrs]
        return self.fmu.fmi2SetReal(self.c, vrs(refs), len(refs), reals(values))

    def set_named(self, name: str, value) -> int:
        v = self.fmu.by_name[name]
        if v.type == "Real":
            return self.fmu.fmi2SetReal(self.c, vrs([v.vr]), 1, reals([value]))
        function = self.fmu.fmi2SetInteger if v.type == "Integer" else self.fmu.fmi2SetBoolean
        return function(self.c, vrs([v.vr]), 1, ints([int(value)]))

    def real_values(self) -> list[float]:
        """Every Real, in description order (the comparison of two instances)."""
        status, values = self.get_reals([v.vr for v in self.fmu.of("Real")])
        assert status == OK, self.dump()
        return values

    def outputs(self) -> dict[str, float]:
        outs = self.fmu.of("Real", "output")
        status, values = self.get_reals([v.vr for v in outs])
        assert status == OK, f"fmi2GetReal(outputs) = {status}\n{self.dump()}"
        return {v.name: x for v, x in zip(outs, values)}

    def assert_outputs_finite(self) -> None:
        """Every Real (outputs included) is finite, read one by one so that a refused output does
        not hide the others. Only where fmi2GetReal is allowed and the outputs can be computed."""
        for v in self.fmu.of("Real"):
            out = reals([math.nan])
            status = self.fmu.fmi2GetReal(self.c, vrs([v.vr]), 1, out)
            if status == OK:
                assert math.isfinite(out[0]), f"{self.fmu.model_identifier}.{v.name} = {out[0]}"
            else:
                assert status == ERROR, f"fmi2GetReal({v.name}) = {status}"
                assert math.isnan(out[0]), f"a refused fmi2GetReal wrote {v.name}"

    # ---- FMU states -------------------------------------------------------------------------
    def get_state(self) -> int:
        state = C.c_void_p()
        assert self.fmu.fmi2GetFMUstate(self.c, C.byref(state)) == OK, self.dump()
        assert state.value
        return state.value

    def serialize(self, state: int) -> bytes:
        size = C.c_size_t()
        assert self.fmu.fmi2SerializedFMUstateSize(self.c, state, C.byref(size)) == OK, self.dump()
        buffer = C.create_string_buffer(size.value)
        assert self.fmu.fmi2SerializeFMUstate(self.c, state, buffer, size.value) == OK, self.dump()
        return buffer.raw

    def deserialize(self, blob: bytes, slot: C.c_void_p) -> int:
        buffer = C.create_string_buffer(blob, len(blob)) if blob else C.create_string_buffer(1)
        return self.fmu.fmi2DeSerializeFMUstate(self.c, buffer, len(blob), C.byref(slot))


# ---- serialized-state format of fmi2/src/fmu_state.rs ------------------------------------------
MAGIC_LEN, HEADER = 8, 24  # magic, version u32, total length u64, GUID length u32


def split_blob(blob: bytes) -> tuple[int, str, bytes]:
    version, _total, guid_len = struct.unpack_from("<IQI", blob, MAGIC_LEN)
    guid = blob[HEADER:HEADER + guid_len].decode()
    return version, guid, blob[HEADER + guid_len:-4]


def encode_blob(magic: bytes, version: int, guid: str, payload: bytes) -> bytes:
    g = guid.encode()
    total = HEADER + len(g) + len(payload) + 4
    body = magic + struct.pack("<IQI", version, total, len(g)) + g + payload
    return body + struct.pack("<I", zlib.crc32(body))
