"""Misuse battery against the raw C API of the packaged FMUs.

A careless master's view: the shared library is taken out of target/fmu/<id>.fmu and called
through ctypes (fmi2_raw.py) with wrong states, NULL pointers, unknown value references, NaN and
infinite values, invalid parameters, infeasible positions, too large or misplaced steps, corrupt
serialized states, Reset and FreeInstance at every point. Every case asserts the status that
docs/interface.md ("Runtime rules", "Bad input") documents AND a log line that names the problem
(function, variable, value, rule, joint, time, as the case calls for), and, when it is over,
that no Real readable from any instance it made is NaN or infinite (the `made` fixture checks
this at teardown for every instance still alive).

Two situations have nothing to log through, by construction: a NULL (or foreign) instance handle
and fmi2Instantiate without callbacks or logger; there the status (or NULL) is asserted alone.

A crash of the FMU kills the pytest process, which fails the run: no case may crash. A panic
inside the Rust code (fmi2Fatal) cannot be provoked in the shipped FMUs; the runtime's own
conformance suite checks it on its toy model (fmi2/tests/conformance_toy.rs).

749 cases; `pytest tests/python/test_misuse.py --collect-only -q` counts them.
The wrong-state cases come from fmi2/src/state.rs (the FMI 2.0 CS table written out), so they
follow the runtime's one table.
"""

from __future__ import annotations

import ctypes as C
import json
import math
import re
import time
from pathlib import Path

import pytest

from conftest import require_fmu
from fmi2_raw import (DO_STEP_STATUS, ERROR, LAST_SUCCESSFUL_TIME, OK, PENDING_STATUS, STATUS_NAMES, TERMINATED,
                      Fmu, Instance, calling_sequence_table, encode_blob, ints, reals, rust_number, split_blob,
                      vrs)

H = 1e-4
JOINTS = (1, 2, 3)
MEASUREMENTS = [f"{b}[{i}]" for b in ("q", "qd", "I") for i in JOINTS]
VOLTAGES = [f"U[{i}]" for i in JOINTS]
TABLE = calling_sequence_table()
REACHABLE = ("Instantiated", "InitializationMode", "StepComplete", "Terminated", "Error")
GET_STATES = TABLE["fmi2GetReal"]
# Controller bounds of eq. (33) at t = 0 with the case-1 defaults (docs/interface.md: ref_k_*).
K_UPPER_0 = (0.2, 1.0, 0.2)
K_LOWER_0 = (-2.0, -0.2, -0.8)


# ---- fixtures -------------------------------------------------------------------------------------

@pytest.fixture(scope="session")
def fmus(fmu_dir: Path, tmp_path_factory) -> dict[str, Fmu]:
    loaded = {}
    for key, model_identifier in (("plant", "fmu_plant"), ("controller", "fmu_controller")):
        loaded[key] = Fmu(require_fmu(fmu_dir, model_identifier), tmp_path_factory.mktemp(model_identifier))
    return loaded


@pytest.fixture
def made(fmus):
    """`made(key, **kw)` makes an instance; at teardown every instance still alive must hold only
    finite Reals (where fmi2GetReal is allowed), send no format with an undoubled '%', and is freed."""
    instances: list[Instance] = []

    def make(key: str, name: str = "misuse", logging_on: bool = False) -> Instance:
        instance = fmus[key].instantiate(name, logging_on)
        instances.append(instance)
        return instance

    yield make
    for instance in instances:
        bad = [r.format for r in instance.log if r.undoubled_percent]
        assert not bad, f"formats with an undoubled '%': {bad}"
        if instance.c:
            if instance.reported_state() in GET_STATES:
                instance.assert_outputs_finite()
            instance.free()


def provoke_failure(inst: Instance) -> None:
    """A failed computation (docs/interface.md): the instance enters the Error state."""
    if inst.fmu.model_identifier == "fmu_plant":
        assert inst.set(**{"U[2]": 1e6}) == OK
        assert inst.step(1.0) == ERROR, inst.dump()  # q2 reaches pi/2, M singular
    else:
        assert inst.set(**{"q[2]": 5.0}) == OK
        assert inst.get_reals(["U[1]"])[0] == ERROR, inst.dump()
    assert inst.reported_state() == "Error"


def drive(inst: Instance, state: str) -> None:
    if state == "Instantiated":
        return
    assert inst.setup() == OK and inst.enter() == OK, inst.dump()
    if state == "InitializationMode":
        return
    assert inst.exit() == OK, inst.dump()
    for _ in range(2):
        assert inst.step(H) == OK, inst.dump()
    if state == "Terminated":
        assert inst.terminate() == OK
    elif state == "Error":
        provoke_failure(inst)
    assert inst.reported_state() == state


def carry_on(inst: Instance, state: str) -> None:
    """After a refused call in `state` the instance goes on as that state allows."""
    if state in ("Terminated", "Error"):
        assert inst.reset() == OK, inst.dump()
        state = "Instantiated"
    if state == "Instantiated":
        assert inst.setup() == OK and inst.enter() == OK
        state = "InitializationMode"
    if state == "InitializationMode":
        assert inst.exit() == OK, inst.dump()
    assert inst.step(H) == OK, inst.dump()


def snapshot(inst: Instance) -> list[str]:
    """The time (where fmi2GetRealStatus is allowed) and every Real, as bits."""
    time = C.c_double(math.nan)
    status = inst.fmu.fmi2GetRealStatus(inst.c, LAST_SUCCESSFUL_TIME, C.byref(time))
    return [time.value.hex() if status == OK else "no time"] + [float(v).hex() for v in inst.real_values()]


# ---- 1. every function in every wrong state -----------------------------------------------------

def benign_call(fmu: Fmu, c, name: str):
    """`name` with harmless arguments (empty arrays, writable out-parameters)."""
    f = getattr(fmu, name)
    out_int, out_real, out_ptr, size = C.c_int(7), C.c_double(7.0), C.c_void_p(), C.c_size_t()
    string = C.c_char_p()
    calls = {
        "fmi2SetDebugLogging": lambda: f(c, 0, 0, None),
        "fmi2FreeInstance": lambda: f(c),
        "fmi2SetupExperiment": lambda: f(c, 0, 0.0, 0.0, 0, 0.0),
        "fmi2GetReal": lambda: f(c, None, 0, None),
        "fmi2GetInteger": lambda: f(c, None, 0, None),
        "fmi2GetBoolean": lambda: f(c, None, 0, None),
        "fmi2GetString": lambda: f(c, None, 0, None),
        "fmi2SetReal": lambda: f(c, None, 0, None),
        "fmi2SetInteger": lambda: f(c, None, 0, None),
        "fmi2SetBoolean": lambda: f(c, None, 0, None),
        "fmi2SetString": lambda: f(c, None, 0, None),
        "fmi2GetFMUstate": lambda: f(c, C.byref(out_ptr)),
        "fmi2SetFMUstate": lambda: f(c, None),
        "fmi2FreeFMUstate": lambda: f(c, C.byref(out_ptr)),
        "fmi2SerializedFMUstateSize": lambda: f(c, None, C.byref(size)),
        "fmi2SerializeFMUstate": lambda: f(c, None, None, 0),
        "fmi2DeSerializeFMUstate": lambda: f(c, None, 0, C.byref(out_ptr)),
        "fmi2GetDirectionalDerivative": lambda: f(c, None, 0, None, 0, None, None),
        "fmi2SetRealInputDerivatives": lambda: f(c, None, 0, None, None),
        "fmi2GetRealOutputDerivatives": lambda: f(c, None, 0, None, None),
        "fmi2DoStep": lambda: f(c, 0.0, H, 0),
        "fmi2GetStatus": lambda: f(c, DO_STEP_STATUS, C.byref(out_int)),
        "fmi2GetRealStatus": lambda: f(c, LAST_SUCCESSFUL_TIME, C.byref(out_real)),
        "fmi2GetIntegerStatus": lambda: f(c, DO_STEP_STATUS, C.byref(out_int)),
        "fmi2GetBooleanStatus": lambda: f(c, TERMINATED, C.byref(out_int)),
        "fmi2GetStringStatus": lambda: f(c, PENDING_STATUS, C.byref(string)),
    }
    return calls.get(name, lambda: f(c))()


INSTANCE_FUNCTIONS = [n for n in TABLE if n not in ("fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2Instantiate")]
WRONG_STATE_CASES = [(key, state, name) for key in ("plant", "controller") for state in REACHABLE
                     for name in INSTANCE_FUNCTIONS if state not in TABLE[name]]


@pytest.mark.parametrize("key,state,name", WRONG_STATE_CASES,
                         ids=[f"{k}-{s}-{n}" for k, s, n in WRONG_STATE_CASES])
def test_call_in_a_wrong_state_is_refused_and_changes_nothing(made, key, state, name):
    inst = made(key)
    drive(inst, state)
    before = snapshot(inst) if state in GET_STATES else None
    inst.clear_log()
    status = benign_call(inst.fmu, inst.c, name)
    assert status == ERROR, f"{name} in {state}: {STATUS_NAMES.get(status, status)}"
    assert inst.logged(f"{name}: illegal call in state {state}"), inst.dump()
    assert inst.reported_state() == state
    if before is not None:
        assert snapshot(inst) == before, f"{name} refused in {state} changed a value"
    carry_on(inst, state)


@pytest.mark.parametrize("name", INSTANCE_FUNCTIONS)
@pytest.mark.parametrize("key", ["plant", "controller"])
def test_null_and_foreign_instance_handles_are_refused(made, fmus, key, name):
    """No instance behind the handle: nothing to log through, fmi2Error (FreeInstance: ignored)."""
    other = made("controller" if key == "plant" else "plant")
    drive(other, "StepComplete")
    before = snapshot(other)
    zeros = (C.c_uint64 * 64)()
    for handle in (None, C.addressof(zeros), other.c):
        status = benign_call(fmus[key], handle, name)
        if name == "fmi2FreeInstance":
            assert status is None
        else:
            assert status == ERROR, f"{name}({handle}) = {status}"
    assert bytes(zeros) == bytes(512), "a foreign handle was written through"
    assert other.reported_state() == "StepComplete" and snapshot(other) == before
    assert other.step(H) == OK


# ---- 2. NULL for each pointer argument ----------------------------------------------------------

def null_cases():
    """(id, call(inst, state, blob) -> status, expected status, needle of the log line)."""
    def vr1(inst):
        return vrs([inst.fmu.of("Real")[0].vr])

    c_str = C.c_char_p
    return [
        ("SetDebugLogging-categories", lambda i, s, b: i.fmu.fmi2SetDebugLogging(i.c, 1, 2, None),
         ERROR, "fmi2SetDebugLogging: categories is NULL with a length of 2"),
        ("SetDebugLogging-category-entry",
         lambda i, s, b: i.fmu.fmi2SetDebugLogging(i.c, 1, 2, (c_str * 2)(b"logAll", None)),
         ERROR, "fmi2SetDebugLogging: categories[1] is NULL"),
        *[(f"{f}-vr", (lambda f: lambda i, s, b: getattr(i.fmu, f"fmi2{f}")(i.c, None, 1, out(f)))(f),
           ERROR, f"fmi2{f}: vr is NULL with a length of 1")
          for f in ("GetReal", "GetInteger", "GetBoolean", "GetString", "SetReal", "SetInteger", "SetBoolean",
                    "SetString")],
        *[(f"{f}-value", (lambda f: lambda i, s, b: getattr(i.fmu, f"fmi2{f}")(i.c, vr1(i), 1, None))(f),
           ERROR, f"fmi2{f}: value is NULL with a length of 1")
          for f in ("GetReal", "GetInteger", "GetBoolean", "GetString", "SetReal", "SetInteger", "SetBoolean",
                    "SetString")],
        ("GetFMUstate-FMUstate", lambda i, s, b: i.fmu.fmi2GetFMUstate(i.c, None), ERROR,
         "fmi2GetFMUstate: FMUstate is NULL"),
        ("SetFMUstate-FMUstate", lambda i, s, b: i.fmu.fmi2SetFMUstate(i.c, None), ERROR,
         "fmi2SetFMUstate: the FMU state is NULL"),
        ("FreeFMUstate-FMUstate", lambda i, s, b: i.fmu.fmi2FreeFMUstate(i.c, None), ERROR,
         "fmi2FreeFMUstate: FMUstate is NULL"),
        ("SerializedFMUstateSize-FMUstate",
         lambda i, s, b: i.fmu.fmi2SerializedFMUstateSize(i.c, None, C.byref(C.c_size_t())), ERROR,
         "fmi2SerializedFMUstateSize: the FMU state is NULL"),
        ("SerializedFMUstateSize-size", lambda i, s, b: i.fmu.fmi2SerializedFMUstateSize(i.c, s, None), ERROR,
         "fmi2SerializedFMUstateSize: size is NULL"),
        ("SerializeFMUstate-FMUstate",
         lambda i, s, b: i.fmu.fmi2SerializeFMUstate(i.c, None, C.create_string_buffer(len(b)), len(b)), ERROR,
         "fmi2SerializeFMUstate: the FMU state is NULL"),
        ("SerializeFMUstate-serializedState", lambda i, s, b: i.fmu.fmi2SerializeFMUstate(i.c, s, None, len(b)),
         ERROR, "fmi2SerializeFMUstate: serializedState is NULL"),
        ("DeSerializeFMUstate-serializedState",
         lambda i, s, b: i.fmu.fmi2DeSerializeFMUstate(i.c, None, len(b), C.byref(C.c_void_p())), ERROR,
         "fmi2DeSerializeFMUstate: serializedState is NULL"),
        ("DeSerializeFMUstate-FMUstate",
         lambda i, s, b: i.fmu.fmi2DeSerializeFMUstate(i.c, C.create_string_buffer(b, len(b)), len(b), None),
         ERROR, "fmi2DeSerializeFMUstate: FMUstate is NULL"),
        ("GetStatus-value", lambda i, s, b: i.fmu.fmi2GetStatus(i.c, DO_STEP_STATUS, None), ERROR,
         "fmi2GetStatus: value is NULL"),
        ("GetRealStatus-value", lambda i, s, b: i.fmu.fmi2GetRealStatus(i.c, LAST_SUCCESSFUL_TIME, None), ERROR,
         "fmi2GetRealStatus: value is NULL"),
        ("GetIntegerStatus-value", lambda i, s, b: i.fmu.fmi2GetIntegerStatus(i.c, DO_STEP_STATUS, None), ERROR,
         "fmi2GetIntegerStatus: value is NULL"),
        ("GetBooleanStatus-value", lambda i, s, b: i.fmu.fmi2GetBooleanStatus(i.c, TERMINATED, None), ERROR,
         "fmi2GetBooleanStatus: value is NULL"),
        ("GetStringStatus-value", lambda i, s, b: i.fmu.fmi2GetStringStatus(i.c, PENDING_STATUS, None), ERROR,
         "fmi2GetStringStatus: value is NULL"),
        ("GetDirectionalDerivative-all",
         lambda i, s, b: i.fmu.fmi2GetDirectionalDerivative(i.c, None, 1, None, 1, None, None), ERROR,
         "fmi2GetDirectionalDerivative: providesDirectionalDerivative is false"),
        ("SetRealInputDerivatives-all", lambda i, s, b: i.fmu.fmi2SetRealInputDerivatives(i.c, None, 1, None, None),
         ERROR, "fmi2SetRealInputDerivatives: canInterpolateInputs is false"),
        ("GetRealOutputDerivatives-all",
         lambda i, s, b: i.fmu.fmi2GetRealOutputDerivatives(i.c, None, 1, None, None), ERROR,
         "fmi2GetRealOutputDerivatives: maxOutputDerivativeOrder is 0"),
    ]


def out(function: str):
    """A writable one-element array for the value argument of fmi2Get*/fmi2Set*."""
    return {"Real": (C.c_double * 1)(), "Integer": (C.c_int * 1)(), "Boolean": (C.c_int * 1)(),
            "String": (C.c_char_p * 1)()}[function[3:]]


NULL_CASES = null_cases()


@pytest.mark.parametrize("case", NULL_CASES, ids=[c[0] for c in NULL_CASES])
@pytest.mark.parametrize("key", ["plant", "controller"])
def test_null_pointer_argument_is_refused(made, key, case):
    _, call, expected, needle = case
    inst = made(key)
    drive(inst, "StepComplete")
    state = inst.get_state()
    blob = inst.serialize(state)
    before = snapshot(inst)
    inst.clear_log()
    status = call(inst, state, blob)
    assert status == expected, f"{STATUS_NAMES.get(status, status)}\n{inst.dump()}"
    assert inst.logged(needle), f"no line with {needle!r}:\n{inst.dump()}"
    assert inst.reported_state() == "StepComplete" and snapshot(inst) == before
    assert inst.serialize(state) == blob, "a refused call changed an FMU state"
    assert inst.step(H) == OK


@pytest.mark.parametrize("key", ["plant", "controller"])
def test_free_fmu_state_of_a_null_state_is_ignored_and_free_instance_null_is_harmless(made, fmus, key):
    inst = made(key)
    drive(inst, "StepComplete")
    slot = C.c_void_p()
    assert inst.fmu.fmi2FreeFMUstate(inst.c, C.byref(slot)) == OK  # FMI 2.0: *FMUstate == NULL is ignored
    fmus[key].fmi2FreeInstance(None)
    assert inst.step(H) == OK


INSTANTIATE_CASES = [
    # id, instanceName, GUID (None: NULL; "good": the FMU's), resource location, functions, expect NULL, needle
    ("NULL-instanceName", None, "good", b"file:///tmp", "logger", True, "fmi2Instantiate: instanceName is NULL"),
    ("NULL-fmuGUID", b"x", None, b"file:///tmp", "logger", True, "fmi2Instantiate: fmuGUID is NULL"),
    ("wrong-fmuGUID", b"x", "{00000000-0000-0000-0000-000000000000}", None, "logger", True,
     "does not match this FMU's GUID"),
    ("NULL-functions", b"x", "good", None, None, True, None),
    ("NULL-logger", b"x", "good", None, "no-logger", True, None),
    ("NULL-resource-location", b"x", "good", None, "logger", False, None),
    ("empty-resource-location", b"x", "good", b"", "logger", False, None),
    ("NULL-memory-and-stepFinished-callbacks", b"x", "good", b"file:///tmp", "logger", False, None),
]


@pytest.mark.parametrize("case", INSTANTIATE_CASES, ids=[c[0] for c in INSTANTIATE_CASES])
@pytest.mark.parametrize("key", ["plant", "controller"])
def test_instantiate_with_null_or_wrong_arguments(fmus, key, case):
    _, name, guid, resources, functions, refused, needle = case
    fmu = fmus[key]
    environment = 900_000 + INSTANTIATE_CASES.index(case)
    callbacks = {"logger": fmu.callbacks(environment), "no-logger": fmu.callbacks(environment, logger=False),
                 None: None}[functions]
    guid_arg = fmu.guid.encode() if guid == "good" else (None if guid is None else guid.encode())
    mark = len(fmu.records)
    c = fmu.fmi2Instantiate(name, 1, guid_arg, resources, None if callbacks is None else C.byref(callbacks), 0, 0)
    lines = [r for r in fmu.records[mark:] if r.environment == environment]
    if refused:
        assert not c, "accepted"
        if needle:
            assert any(needle in r.text and r.status == ERROR for r in lines), [r.text for r in lines]
            assert all(r.instance_name is not None for r in lines), "a NULL instanceName reached the logger"
    else:
        assert c, [r.text for r in lines]
        assert fmu.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0) == OK
        assert fmu.fmi2EnterInitializationMode(c) == OK and fmu.fmi2ExitInitializationMode(c) == OK
        assert fmu.fmi2DoStep(c, 0.0, H, 0) == OK
        fmu.fmi2FreeInstance(c)


@pytest.mark.parametrize("fmu_type", [0, 2, -1, 7])
@pytest.mark.parametrize("key", ["plant", "controller"])
def test_instantiate_other_fmu_type_is_refused(fmus, key, fmu_type):
    fmu = fmus[key]
    callbacks = fmu.callbacks(800_000 + fmu_type)
    mark = len(fmu.records)
    assert not fmu.fmi2Instantiate(b"x", fmu_type, fmu.guid.encode(), None, C.byref(callbacks), 0, 0)
    # fmi2Type is a C enum, unsigned in the binding: -1 reads as 4294967295.
    assert any(f"fmuType = {fmu_type & 0xFFFF_FFFF} refused" in r.text for r in fmu.records[mark:])


# ---- 3. unknown value references ------------------------------------------------------------------

def value_array(type_: str, values):
    if type_ == "Real":
        return reals(values)
    if type_ == "String":
        return (C.c_char_p * len(values))(*[b"text"] * len(values))
    return ints([int(v) for v in values])


# Mixed layouts need a variable of the type: neither FMU has a String, the plant no Integer.
UNKNOWN_CASES = [(key, type_, op, layout) for key in ("plant", "controller")
                 for type_ in ("Real", "Integer", "Boolean", "String") for op in ("get", "set")
                 for layout in ("alone", "u32-max", "valid-then-unknown", "unknown-then-valid")
                 if layout in ("alone", "u32-max") or not (type_ == "String" or (key, type_) == ("plant", "Integer"))]


@pytest.mark.parametrize("key,type_,op,layout", UNKNOWN_CASES, ids=["-".join(c) for c in UNKNOWN_CASES])
def test_unknown_value_reference_is_refused_and_nothing_is_applied(made, key, type_, op, layout):
    inst = made(key)
    drive(inst, "InitializationMode")
    fmu = inst.fmu
    unknown = 0xFFFF_FFFF if layout == "u32-max" else (fmu.unknown_vr(type_) if fmu.of(type_) else 0)
    # A variable of this type that may be set now (inputs, parameters before initialization ends).
    valid = next((v for v in fmu.of(type_) if v.causality in ("input", "parameter")), None)
    if layout.startswith(("valid", "unknown-then")):
        assert valid is not None, f"{fmu.model_identifier} has no {type_} variable to mix in"
        refs = [valid.vr, unknown] if layout.startswith("valid") else [unknown, valid.vr]
    else:
        refs = [unknown]
    new_value = {"Real": (valid.start or 0.0) + 0.25 if valid else 0.0,
                 "Integer": 1 - int(valid.start or 0) if valid else 0,
                 "Boolean": 1 - int(valid.start or 0) if valid else 0, "String": 0}[type_]
    before = snapshot(inst)
    inst.clear_log()
    function = getattr(fmu, f"fmi2{op.capitalize()}{type_}")
    if op == "get":
        sentinel = {"Real": -7.0, "Integer": -7, "Boolean": -7, "String": None}[type_]
        values = value_array(type_, [sentinel] * len(refs)) if type_ != "String" else (C.c_char_p * len(refs))()
        status = function(inst.c, vrs(refs), len(refs), values)
        assert list(values) == [sentinel] * len(refs), "a refused get wrote values"
    else:
        status = function(inst.c, vrs(refs), len(refs), value_array(type_, [new_value] * len(refs)))
    assert status == ERROR
    assert inst.logged(f"fmi2{op.capitalize()}{type_}: value reference {unknown} is not a"), inst.dump()
    assert snapshot(inst) == before, "a refused call applied a value"
    carry_on(inst, "InitializationMode")


# ---- 4. NaN and infinite inputs -------------------------------------------------------------------

def inputs_of(fmus, key):
    return [v.name for v in fmus[key].of("Real", "input")]


NAN_CASES = [(key, name, bad) for key, names in
             (("plant", [f"{b}[{i}]" for b in ("U", "f_ext") for i in JOINTS]),
              ("controller", MEASUREMENTS + [f"ref_{b}[{i}]" for b in ("x_d", "x_d_dot", "k_upper", "k_lower",
                                                                       "k_upper_dot", "k_lower_dot")
                                             for i in JOINTS]))
             for name in names for bad in ("nan", "inf", "-inf")]


@pytest.mark.parametrize("key,name,bad", NAN_CASES, ids=["-".join(c) for c in NAN_CASES])
def test_non_finite_input_is_refused_naming_it_and_the_last_good_values_stay(made, key, name, bad):
    inst = made(key)
    drive(inst, "StepComplete")
    good = 0.01
    assert inst.set(**{name: good}) == OK
    assert inst.step(H) == OK, inst.dump()
    before = snapshot(inst)
    inst.clear_log()
    value = float(bad)
    assert inst.set(**{name: value}) == ERROR
    assert inst.logged(f"fmi2SetReal: {name} = {rust_number(value)} refused: must be finite"), inst.dump()
    assert inst.get(name) == [good]
    assert snapshot(inst) == before
    # Mixed with a valid value in one call: nothing applied.
    other = next(n for n in inputs_of({key: inst.fmu}, key) if n != name)
    old = inst.get(other)[0]
    assert inst.set_reals([other, name], [old + 0.5, value]) == ERROR
    assert inst.get(other) == [old]
    assert inst.step(H) == OK, inst.dump()
    inst.assert_outputs_finite()


# ---- 5. invalid parameters (every rule of docs/interface.md's "Bad input" table) ------------------------

def parameter_rule_cases():
    cases = []
    positive = {"plant": ["m2", "m3", "L2"] + [f"{p}[{i}]" for p in ("R", "La", "Ke", "KN") for i in JOINTS],
                "controller": [f"{p}[{i}]" for p in ("a_o", "tau_M", "u_M", "KN", "k1", "k2", "k3")
                               for i in JOINTS]
                + ["eta1", "eta2", "eta3", "nn_width", "Gamma1", "Gamma2", "sigma1", "sigma2", "sigma_r",
                   "sigma_a"]}
    non_negative = {"plant": ["m1", "L1", "g"],
                    "controller": [f"{p}[{i}]" for p in ("a_u", "a_l", "f_bar") for i in JOINTS]}
    for key in ("plant", "controller"):
        for name in positive[key]:
            for value in (0.0, -1.0):
                cases.append((key, name, value, "> 0"))
        for name in non_negative[key]:
            cases.append((key, name, -0.5, ">= 0"))
    for value in (math.pi / 2, -math.pi / 2, 2.0, -1.5707960):
        cases.append(("plant", "q0[2]", value, "abs(q0[2]) must be < pi/2"))
    return cases


PARAMETER_CASES = parameter_rule_cases()
TUNABLE = ("k1", "k2", "k3", "Gamma", "sigma", "eta", "f_bar", "tau_M", "u_M")
PARAMETER_PHASES = [(*case, phase) for case in PARAMETER_CASES for phase in ("InitializationMode", "StepComplete")
                    if phase == "InitializationMode" or (case[0] == "controller" and case[1].startswith(TUNABLE))]


@pytest.mark.parametrize("key,name,value,rule,phase", PARAMETER_PHASES,
                         ids=[f"{k}-{n}={v}-{p}" for k, n, v, _, p in PARAMETER_PHASES])
def test_invalid_parameter_is_refused_naming_variable_value_and_rule(made, key, name, value, rule, phase):
    inst = made(key)
    drive(inst, phase)
    start = inst.get(name)[0]
    inst.clear_log()
    status = inst.set(**{name: value})
    needles = (name, f"{name} = {rust_number(value)}", rule)
    if status == ERROR:  # refused at fmi2SetReal
        assert inst.logged("fmi2SetReal", *needles), inst.dump()
        assert inst.get(name) == [start]
        carry_on(inst, phase)
        return
    # Accepted for now: fmi2ExitInitializationMode must refuse it ("at the latest").
    assert status == OK and phase == "InitializationMode", inst.dump()
    assert inst.exit() == ERROR
    assert inst.logged("fmi2ExitInitializationMode", "the instance stays in InitializationMode", *needles), \
        inst.dump()
    assert inst.reported_state() == "InitializationMode"
    assert inst.set(**{name: start}) == OK
    carry_on(inst, "InitializationMode")


@pytest.mark.parametrize("lo,hi", [(3.0, 3.0), (4.0, -4.0), (-3.0, -3.5)])
def test_rbf_centres_must_increase_checked_at_exit_initialization(made, lo, hi):
    inst = made("controller")
    drive(inst, "InitializationMode")
    assert inst.set(nn_center_min=lo, nn_center_max=hi) == OK  # each alone is only required finite
    inst.clear_log()
    assert inst.exit() == ERROR
    assert inst.logged("fmi2ExitInitializationMode", f"nn_center_max = {rust_number(hi)}",
                       f"must be greater than nn_center_min = {rust_number(lo)}"), inst.dump()
    assert inst.reported_state() == "InitializationMode"
    assert inst.set(nn_center_min=-3.0, nn_center_max=3.0) == OK
    carry_on(inst, "InitializationMode")


# ---- 6. infeasible initial positions ----------------------------------------------------------------

INFEASIBLE = [(j, side, q) for j in JOINTS for side, q in
              (("below", K_LOWER_0[j - 1] - 0.5), ("above", K_UPPER_0[j - 1] + 0.3))]
INFEASIBLE_CASES = [(*c, via) for c in INFEASIBLE for via in ("GetReal-U", "DoStep", "GetReal-in-InitializationMode")]


def assert_initial_infeasibility_message(inst, j, side, q, function):
    knob = f"a_l[{j}]" if side == "below" else f"a_u[{j}]"
    assert inst.logged(f"{function}:", f"joint {j} is outside its constraint at t = 0 s",
                       f"q[{j}] = {rust_number(q)}", f"k_lower = {rust_number(K_LOWER_0[j - 1])}",
                       f"k_upper = {rust_number(K_UPPER_0[j - 1])}", f"{side} the", "eq. (33)", knob), inst.dump()


@pytest.mark.parametrize("j,side,q,via", INFEASIBLE_CASES, ids=[f"q[{j}]={q}-{s}-{v}" for j, s, q, v in INFEASIBLE_CASES])
def test_infeasible_initial_position_names_joint_q_bounds_and_eq33(made, j, side, q, via):
    inst = made("controller")
    assert inst.setup() == OK and inst.enter() == OK
    if not via.endswith("InitializationMode"):
        assert inst.exit() == OK  # StepComplete at t = 0
    assert inst.set(**{f"q[{j}]": q}) == OK  # inputs are not checked when set: only when used
    inst.clear_log()
    if via == "DoStep":
        assert inst.step(H) == ERROR
        function = "fmi2DoStep"
    else:
        status, values = inst.get_reals(VOLTAGES)
        assert status == ERROR and all(math.isnan(v) for v in values)
        function = "fmi2GetReal"
    assert_initial_infeasibility_message(inst, j, side, q, function)
    assert inst.reported_state() == "Error"


@pytest.mark.parametrize("q0", [(-2.5, 0.8, -0.6), (-1.8, 1.2, -0.6), (-1.8, 0.8, 0.5)])
def test_infeasible_plant_start_stops_the_closed_loop_at_t0(made, q0):
    plant, ctrl = made("plant"), made("controller")
    assert plant.setup() == OK and plant.enter() == OK
    assert plant.set(**{f"q0[{i}]": v for i, v in zip(JOINTS, q0)}) == OK
    assert plant.exit() == OK
    ctrl.initialize()
    assert ctrl.set_reals(MEASUREMENTS, plant.get(*MEASUREMENTS)) == OK
    status, _ = ctrl.get_reals(VOLTAGES)
    assert status == ERROR
    j = next(i for i in JOINTS if not K_LOWER_0[i - 1] < q0[i - 1] < K_UPPER_0[i - 1])
    side = "below" if q0[j - 1] <= K_LOWER_0[j - 1] else "above"
    assert_initial_infeasibility_message(ctrl, j, side, q0[j - 1], "fmi2GetReal")


# ---- 7. a joint driven out of its bounds during the run ----------------------------------------------

OUT_OF_BOUNDS = [(j, side, via) for j in JOINTS for side in ("below", "above") for via in ("GetReal-U", "DoStep")]


@pytest.mark.parametrize("j,side,via", OUT_OF_BOUNDS, ids=[f"joint{j}-{s}-{v}" for j, s, v in OUT_OF_BOUNDS])
def test_joint_leaving_its_bounds_during_the_run_names_time_q_bounds_and_step_size(made, j, side, via):
    inst = made("controller")
    drive(inst, "StepComplete")
    for _ in range(5):
        assert inst.step(H) == OK
    t = inst.time
    lo, hi = inst.get(f"k_lower[{j}]", f"k_upper[{j}]")
    good = snapshot(inst)
    q = lo - 0.25 if side == "below" else hi + 0.25
    assert inst.set(**{f"q[{j}]": q}) == OK
    inst.clear_log()
    if via == "DoStep":
        assert inst.step(H) == ERROR
    else:
        assert inst.get_reals(VOLTAGES)[0] == ERROR
    assert inst.logged(f"joint {j} is outside its constraint at t = {rust_number(t)} s", f"q[{j}] = {rust_number(q)}",
                       f"k_lower = {rust_number(lo)}", f"k_upper = {rust_number(hi)}",
                       "communication step size is probably too large", "h <= 2e-4 s"), inst.dump()
    assert inst.reported_state() == "Error"
    # The last good values stay (every Real but the input just set; fmi2GetRealStatus, which
    # would give the time, is not allowed in Error).
    now = snapshot(inst)
    q_index = 1 + [v.name for v in inst.fmu.of("Real")].index(f"q[{j}]")
    assert [x for k, x in enumerate(now) if k not in (0, q_index)] == \
        [x for k, x in enumerate(good) if k not in (0, q_index)]
    assert inst.step(H, point=t) == ERROR and inst.logged("fmi2DoStep: illegal call in state Error")


# ---- 7b. failed computations: transactional steps, no non-finite output ---------------------------------------

PLANT_FAILURES = [
    # id, inputs set before the step, h, needles of the message
    ("q2-reaches-pi/2", {"U[2]": 1e6}, 0.2, ("joint 2: q[2] = ", "reached abs(q[2]) >= pi/2 - 1e-6 at t = ",
                                              "inertia matrix M(q) is singular")),
    ("f_ext-1e300-diverges", {"f_ext[3]": 1e300}, 1e-4, ("plant state q[", "is not finite, or becomes non-finite, at t = ")),
    ("U-1e300-diverges", {"U[1]": 1e300}, 1e-4, ("plant state q[", "is not finite, or becomes non-finite, at t = ")),
]


@pytest.mark.parametrize("case", PLANT_FAILURES, ids=[c[0] for c in PLANT_FAILURES])
def test_failed_plant_step_is_refused_naming_joint_and_time_and_keeps_the_last_good_values(made, case):
    _, inputs, h, needles = case
    inst = made("plant")
    drive(inst, "StepComplete")
    t = inst.time
    assert inst.set(**inputs) == OK
    good = snapshot(inst)
    inst.clear_log()
    assert inst.step(h) == ERROR
    assert inst.logged(f"fmi2DoStep: the step from t = {rust_number(t)} with h = {rust_number(h)} failed:", *needles,
                       "The instance is now in the Error state"), inst.dump()
    assert inst.reported_state() == "Error"
    assert snapshot(inst)[1:] == good[1:], "the failed step changed a value (not transactional)"


@pytest.mark.parametrize("max_substep", [1e-12, 1e-300, 5e-324])
def test_step_beyond_the_sub_step_budget_fails_at_once_naming_max_substep(made, max_substep):
    """max_substep > 0 is valid, but a step needing more than the integrator's 1e6 sub-steps
    fails (it used to after the whole budget: seconds, 7 s with a subnormal max_substep)."""
    inst = made("plant")
    drive(inst, "InitializationMode")
    assert inst.set(max_substep=max_substep) == OK
    assert inst.exit() == OK
    inst.clear_log()
    started = time.perf_counter()
    assert inst.step(H) == ERROR
    assert time.perf_counter() - started < 0.2
    assert inst.logged("fmi2DoStep", "plant integration cannot cover h = 0.0001 s from t = 0 s",
                       f"max_substep = {max_substep!r} s",
                       "raise max_substep"), inst.dump()
    assert inst.reported_state() == "Error"


def test_torque_overflow_of_valid_parameters_is_refused_at_exit_initialization(made):
    """KN and I0 each within their rules, KN*I0 not representable: no output may be infinite."""
    inst = made("plant")
    drive(inst, "InitializationMode")
    assert inst.set(**{"KN[2]": 1e200, "I0[2]": 1e200}) == OK
    inst.clear_log()
    assert inst.exit() == ERROR
    assert inst.logged("fmi2ExitInitializationMode", "tau[2] = KN[2]*I0[2] = inf is not finite", "KN[2] = ",
                       "I0[2] = "), inst.dump()
    assert inst.reported_state() == "InitializationMode"
    assert inst.set(**{"KN[2]": 30.0, "I0[2]": 0.1}) == OK
    carry_on(inst, "InitializationMode")


@pytest.mark.parametrize("values", [{"W1_0": 1e200}, {"W2_0": -1e200}, {"W1_0": 1e300, "W2_0": 1e300}])
def test_huge_initial_weights_give_finite_norm_outputs(made, values):
    """Initial weights may be any finite value: the W norms stay representable (|W| < 3e307)."""
    inst = made("controller")
    drive(inst, "InitializationMode")
    assert inst.set(**values) == OK
    assert inst.exit() == OK, inst.dump()
    w1, w2 = inst.get("W1_norm", "W2_norm")
    assert math.isfinite(w1) and math.isfinite(w2)
    assert w1 == pytest.approx(math.sqrt(30) * abs(values.get("W1_0", 0.1)))


def test_initial_weights_whose_norm_is_not_representable_are_refused(made):
    inst = made("controller")
    drive(inst, "InitializationMode")
    assert inst.set(W1_0=1e308) == OK
    inst.clear_log()
    assert inst.exit() == ERROR
    assert inst.logged("fmi2ExitInitializationMode", "W1_0 = ", "Frobenius norm of the NN weights W1_hat",
                       "not representable"), inst.dump()
    assert inst.set(W1_0=0.1) == OK
    carry_on(inst, "InitializationMode")


def test_adaptive_states_overflowing_in_a_step_are_a_failed_computation(made):
    """Explicit-Euler adaptation with Gamma1 = sigma1 = 1e300 (each allowed): the rate overflows."""
    inst = made("controller")
    assert inst.setup() == OK and inst.enter() == OK
    assert inst.set_named("adaptation_method", 1) == OK
    assert inst.exit() == OK
    assert inst.set(**{"Gamma1": 1e300, "sigma1": 1e300}) == OK
    good = snapshot(inst)
    inst.clear_log()
    assert inst.step(1e-4) == ERROR
    assert inst.logged("fmi2DoStep", "the adaptive states overflow over the step to t = 0.0001 s",
                       "W1_hat became -inf", "Gamma*"), inst.dump()
    assert inst.reported_state() == "Error"
    assert snapshot(inst)[1:] == good[1:]


# ---- 7c. debug logging and status queries with wrong arguments ----------------------------------------

LOGGING_CASES = [("unknown", [b"logNothing"], 'unknown log category "logNothing"'),
                 ("empty-name", [b""], 'unknown log category ""'),
                 ("known-then-unknown", [b"logAll", b"logEvent"], 'unknown log category "logEvent"')]


@pytest.mark.parametrize("case", LOGGING_CASES, ids=[c[0] for c in LOGGING_CASES])
@pytest.mark.parametrize("key", ["plant", "controller"])
def test_unknown_log_category_is_refused_and_nothing_switches(made, key, case):
    _, names, needle = case
    inst = made(key)
    drive(inst, "StepComplete")
    inst.clear_log()
    categories = (C.c_char_p * len(names))(*names)
    assert inst.fmu.fmi2SetDebugLogging(inst.c, 1, len(names), categories) == ERROR
    assert inst.logged("fmi2SetDebugLogging:", needle, "logStatusError"), inst.dump()
    inst.clear_log()
    assert inst.step(H) == OK
    assert inst.log == [], "a refused fmi2SetDebugLogging switched a category on"


STATUS_KIND_CASES = [("fmi2GetStatus", LAST_SUCCESSFUL_TIME, C.c_int), ("fmi2GetRealStatus", DO_STEP_STATUS, C.c_double),
                     ("fmi2GetBooleanStatus", PENDING_STATUS, C.c_int), ("fmi2GetStringStatus", 99, C.c_char_p),
                     ("fmi2GetIntegerStatus", DO_STEP_STATUS, C.c_int)]


@pytest.mark.parametrize("case", STATUS_KIND_CASES, ids=[c[0] for c in STATUS_KIND_CASES])
@pytest.mark.parametrize("key", ["plant", "controller"])
def test_status_query_of_the_wrong_kind_is_refused(made, key, case):
    name, kind, ctype = case
    inst = made(key)
    drive(inst, "StepComplete")
    value = ctype()
    inst.clear_log()
    assert getattr(inst.fmu, name)(inst.c, kind, C.byref(value)) == ERROR
    assert inst.logged(f"{name}: status kind"), inst.dump()
    assert inst.step(H) == OK


# ---- 8. a too large communication step ----------------------------------------------------------------

def closed_loop(plant: Instance, ctrl: Instance, h: float, steps: int, record: bool = False):
    """docs/interface.md's exchange: read plant outputs, set controller inputs, read U, set plant U,
    step both. Returns (failed call or None, trace of every Real of both after each step)."""
    trace = []
    for _ in range(steps):
        y = plant.get(*MEASUREMENTS)
        assert ctrl.set_reals(MEASUREMENTS, y) == OK
        status, u = ctrl.get_reals(VOLTAGES)
        if status != OK:
            return "controller fmi2GetReal(U)", trace
        assert plant.set_reals(VOLTAGES, u) == OK
        if plant.step(h) != OK:
            return "plant fmi2DoStep", trace
        if ctrl.step(h) != OK:
            return "controller fmi2DoStep", trace
        if record:
            trace.append([float(v).hex() for v in plant.real_values() + ctrl.real_values()])
    return None, trace


@pytest.mark.parametrize("h", [1e-3, 2e-3, 5e-3])
def test_too_large_communication_step_in_the_closed_loop_stops_with_the_step_size_advice(made, h):
    plant, ctrl = made("plant"), made("controller")
    plant.initialize(stop=10.0)
    ctrl.initialize(stop=10.0)
    failed, _ = closed_loop(plant, ctrl, h, int(2.0 / h))
    assert failed is not None, f"case 1 at h = {h} completed 2 s"
    assert ctrl.reported_state() == "Error" and plant.reported_state() == "StepComplete"
    assert ctrl.logged("is outside its constraint at t = ", "communication step size is probably too large",
                       "h <= 2e-4 s", "k_lower = ", "k_upper = "), ctrl.dump()
    m = re.search(r"is outside its constraint at t = ([0-9.e-]+) s", "\n".join(ctrl.errors()))
    assert m and 0.0 < float(m.group(1)) < 2.0
    assert plant.last_successful_time() == pytest.approx(float(m.group(1)) + (h if failed.endswith("DoStep") else 0))
    for inst in (plant, ctrl):
        inst.assert_outputs_finite()


def test_too_large_step_of_the_controller_alone_is_not_refused_until_a_bound_is_reached(made):
    """A large h alone is never refused (docs/interface.md): the step is taken; the bound is
    checked when outputs are next computed, with q held at 0 while the reference moved away. The
    inputs were set (to 0), so the message blames the step."""
    inst = made("controller")
    inst.initialize()
    assert inst.set_reals(MEASUREMENTS, [0.0] * len(MEASUREMENTS)) == OK
    assert inst.step(2.0) == OK, inst.dump()
    assert inst.get_reals(VOLTAGES)[0] == ERROR
    assert inst.logged("is outside its constraint at t = 2 s", "communication step size is probably too large"), \
        inst.dump()


def test_a_controller_whose_inputs_were_never_set_says_so_instead_of_blaming_the_step(made):
    """A master that never connected q, qd, I: the joint leaves its bounds while the inputs hold
    their start values, and the message names the unconnected inputs, not the step size."""
    inst = made("controller")
    inst.initialize()
    assert inst.step(2.0) == OK, inst.dump()
    assert inst.get_reals(VOLTAGES)[0] == ERROR
    assert inst.logged("is outside its constraint at t = 2 s", "have not been set since it was instantiated",
                       "Connect the plant's outputs q, qd, I"), inst.dump()
    assert not inst.logged("communication step size is probably too large"), inst.dump()
    # After Reset the inputs count as never set again.
    assert inst.reset() == OK
    inst.clear_log()
    inst.initialize()
    assert inst.step(2.0) == OK
    assert inst.get_reals(VOLTAGES)[0] == ERROR
    assert inst.logged("have not been set since it was instantiated"), inst.dump()


# ---- 9. steps with the wrong communication point or step size ------------------------------------------

def step_cases():
    t = 3 * H
    return [
        ("point-1e-6-ahead", t + 1e-6, H, "currentCommunicationPoint"),
        ("point-1e-6-behind", t - 1e-6, H, "currentCommunicationPoint"),
        ("point-2e-9-ahead", t + 2e-9, H, "currentCommunicationPoint"),
        ("point-restart-at-0", 0.0, H, "currentCommunicationPoint"),
        ("point-NaN", math.nan, H, "currentCommunicationPoint = NaN"),
        ("point-inf", math.inf, H, "currentCommunicationPoint = inf"),
        ("point--inf", -math.inf, H, "currentCommunicationPoint = -inf"),
        ("h-0", t, 0.0, "communicationStepSize = 0 must be finite and > 0"),
        ("h--0", t, -0.0, "communicationStepSize = -0 must be finite and > 0"),
        ("h-negative", t, -H, "must be finite and > 0"),
        ("h-NaN", t, math.nan, "communicationStepSize = NaN"),
        ("h-inf", t, math.inf, "communicationStepSize = inf"),
        ("h--inf", t, -math.inf, "communicationStepSize = -inf"),
        ("h-huge", t, 1e300, "past stopTime = 0.5"),
        ("past-stopTime", t, 1.0, "past stopTime = 0.5"),
    ]


STEP_CASES = step_cases()


@pytest.mark.parametrize("case", STEP_CASES, ids=[c[0] for c in STEP_CASES])
@pytest.mark.parametrize("key", ["plant", "controller"])
def test_step_with_a_wrong_communication_point_or_step_size_is_refused(made, key, case):
    _, point, h, needle = case
    inst = made(key)
    inst.initialize(stop=0.5)
    for _ in range(3):
        assert inst.step(H) == OK
    before = snapshot(inst)
    inst.clear_log()
    assert inst.fmu.fmi2DoStep(inst.c, point, h, 0) == ERROR
    assert inst.logged("fmi2DoStep:", needle), inst.dump()
    assert inst.reported_state() == "StepComplete" and snapshot(inst) == before
    assert inst.step(H) == OK


@pytest.mark.parametrize("key", ["plant", "controller"])
def test_step_lost_to_rounding_at_a_large_time_is_refused_not_failed(made, key):
    """At t = 1e17 an h of 1e-4 does not change t: a bad h (refused), not a failed computation."""
    inst = made(key)
    inst.initialize(start=1e17)
    inst.clear_log()
    assert inst.step(H) == ERROR
    assert inst.logged("fmi2DoStep: communicationStepSize = 0.0001 does not advance the time",
                       "t + h rounds to t"), inst.dump()
    assert inst.reported_state() == "StepComplete" and inst.last_successful_time() == 1e17


# ---- 10. corrupted and truncated serialized states ---------------------------------------------------

def corrupt(blob: bytes, other_blob: bytes, guid: str):
    version, _, payload = split_blob(blob)
    data = json.loads(payload)

    def flip(i):
        b = bytearray(blob)
        b[i] ^= 0x5A
        return bytes(b)

    def with_model(path, value):
        d = json.loads(payload)
        node = d
        for k in path[:-1]:
            node = node[k]
        node[path[-1]] = value
        return encode_blob(blob[:8], version, guid, json.dumps(d).encode())

    model_param = ("model", "params", "m2") if "m2" in data["model"].get("params", {}) \
        else ("model", "params", "nn_width")
    return [
        ("magic", flip(0), "bad magic"),
        ("version-byte", flip(8), "corrupt: CRC-32"),
        ("length-field", flip(13), "declares"),
        ("guid-byte", flip(30), "corrupt: CRC-32"),
        ("payload-middle", flip(len(blob) // 2), "corrupt: CRC-32"),
        ("checksum", flip(len(blob) - 1), "corrupt: CRC-32"),
        ("empty", b"", "truncated: 0 bytes"),
        ("truncated-to-10", blob[:10], "truncated: 10 bytes"),
        ("truncated-to-half", blob[:len(blob) // 2], "truncated or padded"),
        ("truncated-by-one", blob[:-1], "truncated or padded"),
        ("padded-by-one", blob + b"\0", "truncated or padded"),
        ("garbage", bytes((i * 37 + 11) % 256 for i in range(len(blob))), "bad magic"),
        ("other-FMU", other_blob, "belongs to the FMU with GUID"),
        ("other-version", encode_blob(blob[:8], version + 1, guid, payload), "format version 2"),
        ("valid-CRC-bad-json", encode_blob(blob[:8], version, guid, payload[:-1]), "does not decode"),
        ("valid-CRC-infinite-time", with_model(("time",), math.inf), "does not decode"),
        ("valid-CRC-rule-broken", with_model(model_param, -1.0), "which must be > 0"),
        ("valid-CRC-state-Fatal", with_model(("state",), "Fatal"), "in state Fatal"),
    ]


CORRUPT_IDS = [c[0] for c in corrupt(encode_blob(b"FMI2RSST", 1, "g", b'{"model": {"params": {}}}'), b"", "g")]


@pytest.mark.parametrize("index", range(len(CORRUPT_IDS)), ids=CORRUPT_IDS)
@pytest.mark.parametrize("key", ["plant", "controller"])
def test_corrupt_or_truncated_serialized_state_is_refused_and_nothing_changes(made, key, index):
    inst = made(key)
    other = made("controller" if key == "plant" else "plant")
    drive(inst, "StepComplete")
    drive(other, "StepComplete")
    existing = inst.get_state()
    blob = inst.serialize(existing)
    _, what, bad, needle = (None, *corrupt(blob, other.serialize(other.get_state()), inst.fmu.guid)[index])
    assert inst.step(H) == OK
    before = snapshot(inst)
    inst.clear_log()
    fresh = C.c_void_p()
    assert inst.deserialize(bad, fresh) == ERROR
    assert fresh.value is None, "a refused fmi2DeSerializeFMUstate wrote the state"
    assert inst.logged("fmi2DeSerializeFMUstate:", needle), inst.dump()
    slot = C.c_void_p(existing)
    assert inst.deserialize(bad, slot) == ERROR and slot.value == existing
    assert inst.serialize(existing) == blob, "a refused fmi2DeSerializeFMUstate changed an existing state"
    assert snapshot(inst) == before and inst.reported_state() == "StepComplete"
    assert inst.step(H) == OK


# ---- 11. Reset in the middle of a run, then a fresh run -------------------------------------------------

def test_reset_mid_run_then_a_fresh_closed_loop_is_bit_equal_to_new_instances(made):
    steps = 300
    fresh_plant, fresh_ctrl = made("plant"), made("controller")
    fresh_plant.initialize()
    fresh_ctrl.initialize()
    _, expected = closed_loop(fresh_plant, fresh_ctrl, H, steps, record=True)

    plant, ctrl = made("plant"), made("controller")
    plant.setup()
    plant.enter()
    assert plant.set(**{"q0[1]": -1.0, "m3": 0.3}) == OK
    assert plant.exit() == OK
    ctrl.initialize()
    assert ctrl.set(**{"k1[1]": 7.0, "Gamma1": 3.0}) == OK  # tunable, in StepComplete
    failed, _ = closed_loop(plant, ctrl, H, steps // 2)
    assert failed is None
    for inst in (plant, ctrl):
        inst.get_state()  # FMU states outstanding across the Reset
        inst.clear_log()
        assert inst.reset() == OK and inst.reported_state() == "Instantiated"
        inst.initialize()
    _, again = closed_loop(plant, ctrl, H, steps, record=True)
    assert again == expected, "the run after fmi2Reset differs from new instances' run"


@pytest.mark.parametrize("state", REACHABLE)
@pytest.mark.parametrize("key", ["plant", "controller"])
def test_reset_in_every_state_then_a_run_is_bit_equal_to_a_new_instance(made, key, state):
    def run(inst):
        trace = []
        for k in range(20):
            name = inst.fmu.of("Real", "input")[k % 3].name
            assert inst.set(**{name: 1e-3 * k}) == OK
            assert inst.step(H) == OK, inst.dump()
            trace.append(snapshot(inst))
        return trace

    new = made(key)
    new.initialize()
    expected = run(new)
    inst = made(key, logging_on=True)
    drive(inst, state)
    inst.clear_log()
    assert inst.reset() == OK
    assert inst.logged("fmi2Reset: back to the start values", status=OK), inst.dump()
    assert inst.reported_state() == "Instantiated"
    inst.initialize()
    assert run(inst) == expected


# ---- 12. FreeInstance in every state -------------------------------------------------------------------

@pytest.mark.parametrize("with_states", [False, True], ids=["no-FMU-states", "FMU-states-outstanding"])
@pytest.mark.parametrize("state", REACHABLE)
@pytest.mark.parametrize("key", ["plant", "controller"])
def test_free_instance_in_every_state(fmus, key, state, with_states):
    fmu = fmus[key]
    inst = fmu.instantiate("freed", logging_on=True)
    drive(inst, state)
    if with_states:
        kept = inst.get_state()
        blob = inst.serialize(kept)
        for _ in range(3):
            inst.get_state()
        assert inst.deserialize(blob, C.c_void_p()) == OK
    inst.clear_log()
    environment = inst.environment
    mark = len(fmu.records)
    fmu.fmi2FreeInstance(inst.c)
    inst.c = None
    assert any(r.environment == environment and r.text == "fmi2FreeInstance: instance freed"
               for r in fmu.records[mark:])
    # The library goes on: a new instance runs as usual.
    again = fmu.instantiate("after")
    again.initialize()
    assert again.step(H) == OK
    again.assert_outputs_finite()
    again.free()
