"""Misuse battery against the raw FMI 3.0 C API of the packaged FMI 3 FMUs.

A careless importer's view: the shared library is taken out of target/fmu/fmi3/<id>.fmu and called
through ctypes (fmi3_raw.py) with wrong states, bad handles, NULL pointers, wrong nValues,
unknown value references, absent types, NaN and infinite values, invalid parameters, infeasible
positions, a Get after a Set in Step Mode, corrupt and foreign serialized states, Reset and
FreeInstance at every point. Every case asserts the status that the FMI 3 interface (docs/fmi3.md,
the team's FMI 3 page; docs/interface.md for the rules it keeps) documents AND a log line naming
the problem, and, when it is over, that every Float64 readable from any instance it made is
finite and that no message holds an undoubled `#` (the `made` fixture checks both at teardown).

FMI 3.0 has no Error state: every fmi3Error returned in the super state FMU State Setable moves
the instance to Terminated, keeping the last good outputs, and fmi3Reset or fmi3SetFMUState bring
it back. So every refused call here also checks that the instance is Terminated (read without
changing it: the state recorded in a serialized FMU state, `TerminatedByError`), that nothing
else changed (the rest of the serialized state is the same), and that fmi3SetFMUState with a state
taken before the call, or fmi3Reset, resumes the run.

Two situations have nothing to log through, by construction: a handle that is not a live instance
of this FMU and a NULL logMessage; there the status (or NULL) is asserted alone.

A crash of the FMU kills the pytest process, which fails the run: no case may crash. A panic
inside the Rust code (fmi3Fatal) cannot be provoked in the shipped FMUs.

The wrong-state cases come from fmi3/src/state.rs's SPEC (FMI 3.0's table written out), checked
here against the table re-stated from the standard's text; `pytest tests/python/test_fmi3_misuse.py
--collect-only -q` counts the cases.
"""

from __future__ import annotations

import ctypes as C
import json
import math
import shutil
import subprocess
import textwrap
from pathlib import Path

import pytest

import fmi2_raw
from conftest import require_fmi3_fmu, require_fmu
from fmi2_raw import split_blob
from fmi3_raw import (ERROR, INTERMEDIATE_UPDATE, NO_INSTANCE, OK, SIGNATURES, STATES, STATUS_NAMES, Fmu, Instance,
                      booleans, calling_sequence_table, float64s, fmi3_blob, int64s, rust_number, vrs)

H = 1e-4
JOINTS = (1, 2, 3)
TABLE = calling_sequence_table()
INSTANCE_FUNCTIONS = [n for n in SIGNATURES if n not in NO_INSTANCE]
# Controller bounds of eq. (33) at t = 0 with the case-1 defaults (docs/interface.md: ref_k_*).
K_UPPER_0 = (0.2, 1.0, 0.2)
K_LOWER_0 = (-2.0, -0.2, -0.8)
TERMINATED_BY_ERROR = "TerminatedByError"
# The advice every fmi3Error gives (the instance is Terminated and how to bring it back).
TERMINATED_ADVICE = "The instance is now Terminated"


# ---- the calling-sequence table, re-stated from FMI 3.0 sections 2.3 and 4.2 -----------------------

def restated_table() -> dict[str, frozenset[str]]:
    """FMI 3.0's Co-Simulation calling sequence from the standard's text, by groups of functions
    (an independent statement of fmi3/src/state.rs's SPEC): StartAndEnd before instantiation, the
    super state FMU State Setable (Instantiated ... Terminated), Get* from Configuration Mode on,
    Set* up to Reconfiguration Mode, clocks and discrete states in Event Mode only, and none of the
    Model Exchange / Scheduled Execution functions in a Co-Simulation instance. FreeInstance is
    also accepted in Fatal (the runtime's one deviation, so that an importer can release it)."""
    setable = {"Instantiated", "ConfigurationMode", "InitializationMode", "EventMode", "StepMode",
               "IntermediateUpdateMode", "ReconfigurationMode", "Terminated"}
    get = setable - {"Instantiated"}
    set_ = setable - {"Terminated"}
    types = ["Float32", "Float64", "Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "Int64", "UInt64",
             "Boolean", "String", "Binary"]
    table: dict[str, set[str]] = {
        "fmi3GetVersion": set(STATES),
        "fmi3SetDebugLogging": setable, "fmi3Reset": setable,
        "fmi3InstantiateModelExchange": {"StartAndEnd"}, "fmi3InstantiateCoSimulation": {"StartAndEnd"},
        "fmi3InstantiateScheduledExecution": {"StartAndEnd"},
        "fmi3FreeInstance": setable | {"Fatal"},
        "fmi3EnterInitializationMode": {"Instantiated"}, "fmi3ExitInitializationMode": {"InitializationMode"},
        "fmi3EnterEventMode": {"StepMode"}, "fmi3Terminate": {"EventMode", "StepMode"},
        "fmi3GetClock": {"EventMode"}, "fmi3SetClock": {"EventMode"},
        "fmi3EvaluateDiscreteStates": {"EventMode"}, "fmi3UpdateDiscreteStates": {"EventMode"},
        "fmi3EnterStepMode": {"EventMode"},
        "fmi3GetDirectionalDerivative": {"InitializationMode", "EventMode", "StepMode", "Terminated"},
        "fmi3GetAdjointDerivative": {"InitializationMode", "EventMode", "StepMode", "Terminated"},
        "fmi3EnterConfigurationMode": {"Instantiated", "EventMode", "StepMode"},
        "fmi3ExitConfigurationMode": {"ConfigurationMode", "ReconfigurationMode"},
        "fmi3GetOutputDerivatives": {"StepMode", "IntermediateUpdateMode", "Terminated"},
        "fmi3DoStep": {"StepMode"},
    }
    for t in types:
        table[f"fmi3Get{t}"], table[f"fmi3Set{t}"] = get, set_
    for f in ("GetNumberOfVariableDependencies", "GetVariableDependencies", "GetFMUState", "SetFMUState",
              "FreeFMUState", "SerializedFMUStateSize", "SerializeFMUState", "DeserializeFMUState"):
        table[f"fmi3{f}"] = setable
    for f in ("IntervalDecimal", "IntervalFraction", "ShiftDecimal", "ShiftFraction"):
        table[f"fmi3Get{f}"] = table[f"fmi3Set{f}"] = {"InitializationMode", "EventMode"}
    for f in ("EnterContinuousTimeMode", "CompletedIntegratorStep", "SetTime", "SetContinuousStates",
              "GetContinuousStateDerivatives", "GetEventIndicators", "GetContinuousStates",
              "GetNominalsOfContinuousStates", "GetNumberOfEventIndicators", "GetNumberOfContinuousStates",
              "ActivateModelPartition"):
        table[f"fmi3{f}"] = set()
    return {name: frozenset(states) for name, states in table.items()}


def test_the_table_the_cases_come_from_is_the_fmi_3_0_table():
    restated = restated_table()
    assert set(restated) == set(TABLE)
    differ = {name: (sorted(TABLE[name]), sorted(restated[name])) for name in TABLE if TABLE[name] != restated[name]}
    assert not differ, f"state.rs SPEC vs FMI 3.0 re-stated: {differ}"


def test_the_binding_agrees_with_fmpys_independent_binding():
    """fmi3_raw's 75 signatures against fmpy's FMI 3 binding (its annotations are its ctypes
    argtypes): the same functions, the same number of arguments, each of the same size."""
    import inspect
    import types
    import typing

    import fmpy.fmi3 as f3

    theirs = {}
    for cls in (f3._FMU3, f3.FMU3Model, f3.FMU3Slave, f3.FMU3ScheduledExecution):
        for name, method in inspect.getmembers(cls, inspect.isfunction):
            if name.startswith("fmi3"):
                params = list(inspect.signature(method).parameters.values())[1:]  # self
                theirs[name] = [typing.get_args(p.annotation)[0] if isinstance(p.annotation, types.UnionType)
                                else p.annotation for p in params]
    assert set(theirs) == set(SIGNATURES)
    for name, (_, ours) in SIGNATURES.items():
        assert len(ours) == len(theirs[name]), name
        for k, (a, b) in enumerate(zip(ours, theirs[name])):
            assert C.sizeof(a) == C.sizeof(b), f"{name} argument {k}: {a} vs {b}"


@pytest.mark.parametrize("model_identifier", ["fmu_plant", "fmu_controller"])
def test_the_library_exports_exactly_the_75_functions(model_identifier, tmp_path):
    nm = shutil.which("nm")
    if nm is None:
        pytest.skip("nm (binutils) is needed")
    import zipfile

    with zipfile.ZipFile(require_fmi3_fmu(model_identifier)) as archive:
        so = tmp_path / f"{model_identifier}.so"
        so.write_bytes(archive.read(f"binaries/x86_64-linux/{model_identifier}.so"))
    out = subprocess.run([nm, "-D", "--defined-only", str(so)], capture_output=True, text=True, check=True).stdout
    exported = {line.split()[-1] for line in out.splitlines() if line.split()[-1].startswith("fmi")}
    assert exported == set(SIGNATURES)


# ---- fixtures -------------------------------------------------------------------------------------

@pytest.fixture(scope="session")
def fmus(tmp_path_factory) -> dict[str, Fmu]:
    loaded = {}
    for key, model_identifier in (("plant", "fmu_plant"), ("controller", "fmu_controller")):
        loaded[key] = Fmu(require_fmi3_fmu(model_identifier), tmp_path_factory.mktemp(f"{model_identifier}_fmi3"))
    return loaded


@pytest.fixture(scope="session")
def fmi2_fmus(fmu_dir: Path, tmp_path_factory) -> dict[str, fmi2_raw.Fmu]:
    """The FMI 2.0 FMUs of the same units (target/fmu/): a second implementation of the same maths."""
    return {key: fmi2_raw.Fmu(require_fmu(fmu_dir, ident), tmp_path_factory.mktemp(f"{ident}_fmi2"))
            for key, ident in (("plant", "fmu_plant"), ("controller", "fmu_controller"))}


# A unit: the plant, the controller, or the controller instantiated with eventModeUsed = true.
UNITS = {"plant": ("plant", False), "controller": ("controller", False), "controller-em": ("controller", True)}


@pytest.fixture
def made(fmus):
    """`made(unit, **kw)` makes an instance; at teardown every instance still alive must hold only
    finite Float64s (where fmi3GetFloat64 is allowed), send no message with an undoubled '#',
    and is freed."""
    instances: list[Instance] = []

    def make(unit: str, name: str = "misuse", logging_on: bool = False) -> Instance:
        key, event_mode = UNITS[unit]
        instance = fmus[key].instantiate(name, logging_on, event_mode)
        instances.append(instance)
        return instance

    yield make
    for instance in instances:
        bad = [r.message for r in instance.log if r.lone_hash]
        assert not bad, f"messages with an undoubled '#': {bad}"
        if instance.c:
            if instance.reported_state() != "Instantiated":
                instance.assert_float64_finite()
            instance.free()


def without_state(payload: dict) -> dict:
    return {k: v for k, v in payload.items() if k != "state"}


def provoke_failure(inst: Instance) -> None:
    """A failed computation in Step Mode: the instance is Terminated with its last good values."""
    if inst.fmu.model_identifier == "fmu_plant":
        assert inst.set(U=[0.0, 1e6, 0.0]) == OK
        assert inst.step(1.0) == ERROR, inst.dump()  # q2 reaches pi/2, M singular
    else:
        assert inst.set(q=[0.0, 5.0, 0.0]) == OK
        assert inst.step(H) == ERROR, inst.dump()  # joint 2 far outside its bounds
    assert inst.reported_state() == TERMINATED_BY_ERROR


def drive(inst: Instance, state: str) -> None:
    """From Instantiated to `state` (EventMode: an eventModeUsed controller just initialized)."""
    if state == "Instantiated":
        return
    assert inst.enter() == OK, inst.dump()
    if state == "InitializationMode":
        return
    assert inst.exit() == OK, inst.dump()
    if state == "EventMode":
        assert inst.event_mode
        return
    if inst.event_mode:
        assert inst.update_discrete_states()[0] == OK and inst.enter_step_mode() == OK, inst.dump()
    for _ in range(2):
        assert inst.step(H) == OK, inst.dump()
    if state == "Terminated":
        assert inst.terminate() == OK
    elif state == TERMINATED_BY_ERROR:
        provoke_failure(inst)
    assert inst.reported_state() == state


def carry_on(inst: Instance, state: str) -> None:
    """From `state` the instance goes on to a successful step."""
    if state in ("Terminated", TERMINATED_BY_ERROR):
        assert inst.reset() == OK, inst.dump()
        state = "Instantiated"
    if state == "Instantiated":
        assert inst.enter() == OK
        state = "InitializationMode"
    if state == "InitializationMode":
        assert inst.exit() == OK, inst.dump()
        state = "EventMode" if inst.event_mode else "StepMode"
    if state == "EventMode":
        assert inst.update_discrete_states()[0] == OK and inst.enter_step_mode() == OK, inst.dump()
    assert inst.step(H) == OK, inst.dump()


def assert_terminated_and_brought_back(inst: Instance, state_before: int, payload_before: dict, state: str,
                                       while_terminated=None) -> None:
    """After an fmi3Error: Terminated, nothing else changed (`while_terminated(inst)` checks more
    there), and fmi3SetFMUState with the state taken before returns the instance to `state`
    exactly; then the run goes on."""
    now = inst.payload()
    assert now["state"] == TERMINATED_BY_ERROR, f"{now['state']} after an fmi3Error\n{inst.dump()}"
    assert without_state(now) == without_state(payload_before), "the refused call changed the instance"
    if state == TERMINATED_BY_ERROR:  # said once: the illegal-call message of that state says it
        assert inst.logged("an fmi3Error terminated the run: fmi3Reset or fmi3SetFMUState bring the instance back")
        assert not inst.logged(TERMINATED_ADVICE), inst.dump()
    else:
        assert inst.logged(TERMINATED_ADVICE, "fmi3Reset or fmi3SetFMUState bring it back"), inst.dump()
    if while_terminated is not None:
        while_terminated(inst)
    assert inst.set_state(state_before) == OK, inst.dump()
    assert inst.payload() == payload_before
    carry_on(inst, state)


def refused_and_recovered(inst: Instance, call, *needles: str, while_terminated=None) -> None:
    """`call()` returns fmi3Error with a line holding every needle; Terminated, nothing changed,
    brought back by fmi3SetFMUState (the instance is in Step Mode or another state with FMU states)."""
    state = inst.reported_state()
    before = inst.get_state()
    payload = inst.payload()
    inst.clear_log()
    status = call()
    assert status == ERROR, f"{STATUS_NAMES.get(status, status)}\n{inst.dump()}"
    assert inst.logged(*needles), f"no line with {needles}:\n{inst.dump()}"
    assert_terminated_and_brought_back(inst, before, payload, state, while_terminated)


# ---- 1. every function in every wrong state -----------------------------------------------------

def benign_args(name: str, c):
    """Harmless arguments for `name` by its C signature: the instance, writable buffers for every
    pointer, 0 / false for scalars (nothing is read before the state check refuses the call)."""
    _, argtypes = SIGNATURES[name]
    args = [c]
    for t in argtypes[1:]:
        if t in (C.c_size_t, C.c_uint32, C.c_int, C.c_int32):
            args.append(0)
        elif t is C.c_bool:
            args.append(False)
        elif t is C.c_double:
            args.append(0.0)
        elif t is C.c_void_p:
            args.append(None)
        elif hasattr(t, "_type_") and not isinstance(t._type_, str):
            args.append((t._type_ * 64)())  # a writable array of the pointee type
        else:
            args.append(None)
    return args


def call(fmu: Fmu, c, name: str):
    return getattr(fmu, name)(*benign_args(name, c))


REACHABLE = {"plant": ("Instantiated", "InitializationMode", "StepMode", "Terminated", TERMINATED_BY_ERROR),
             "controller": ("Instantiated", "InitializationMode", "StepMode", "Terminated", TERMINATED_BY_ERROR),
             "controller-em": ("EventMode", "StepMode")}


def table_state(state: str) -> str:
    return "Terminated" if state == TERMINATED_BY_ERROR else state


WRONG_STATE_CASES = [(unit, state, name) for unit, states in REACHABLE.items() for state in states
                     for name in INSTANCE_FUNCTIONS if table_state(state) not in TABLE[name]]


@pytest.mark.parametrize("unit,state,name", WRONG_STATE_CASES, ids=[f"{u}-{s}-{n}" for u, s, n in WRONG_STATE_CASES])
def test_call_in_a_wrong_state_is_refused_and_terminates_until_set_fmu_state(made, unit, state, name):
    inst = made(unit)
    drive(inst, state)
    before = inst.get_state()
    payload = inst.payload()
    inst.clear_log()
    status = call(inst.fmu, inst.c, name)
    assert status == ERROR, f"{name} in {state}: {STATUS_NAMES.get(status, status)}"
    assert inst.logged(f"{name}: illegal call in state {table_state(state)}"), inst.dump()
    assert_terminated_and_brought_back(inst, before, payload, state)


def test_illegal_call_messages_say_what_to_do(made):
    """Where the table alone does not explain the refusal, the message says what to call instead."""
    em = made("controller-em")
    drive(em, "EventMode")
    refused_and_recovered(em, lambda: em.fmu.fmi3DoStep(*benign_args("fmi3DoStep", em.c)),
                          "fmi3DoStep: illegal call in state EventMode", "leave Event Mode with fmi3EnterStepMode first")
    em.step(H)
    refused_and_recovered(em, em.enter_step_mode, "fmi3EnterStepMode: illegal call in state StepMode",
                          "enter Event Mode with fmi3EnterEventMode first")
    plain = made("controller")
    drive(plain, "StepMode")
    refused_and_recovered(plain, lambda: plain.update_discrete_states()[0],
                          "fmi3UpdateDiscreteStates: illegal call in state StepMode",
                          "instantiated with eventModeUsed = false and never enters Event Mode")
    refused_and_recovered(plain, plain.enter_event_mode, "fmi3EnterEventMode:", "eventModeUsed = false",
                          "instantiate with eventModeUsed = true")
    refused_and_recovered(plain, lambda: plain.fmu.fmi3SetTime(plain.c, 0.0), "fmi3SetTime: illegal call in state",
                          "Model Exchange or Scheduled Execution", "Co-Simulation only")


UNSUPPORTED = {  # function -> (a state the table allows it in, the reason it names)
    "fmi3GetNumberOfVariableDependencies": ("StepMode", "providesPerElementDependencies is false"),
    "fmi3GetVariableDependencies": ("StepMode", "providesPerElementDependencies is false"),
    "fmi3GetDirectionalDerivative": ("StepMode", "providesDirectionalDerivatives is false"),
    "fmi3GetAdjointDerivative": ("InitializationMode", "providesAdjointDerivatives is false"),
    "fmi3EnterConfigurationMode": ("Instantiated", "no structural parameters"),
    "fmi3GetIntervalDecimal": ("InitializationMode", "this FMU has no clocks"),
    "fmi3GetIntervalFraction": ("InitializationMode", "this FMU has no clocks"),
    "fmi3GetShiftDecimal": ("InitializationMode", "this FMU has no clocks"),
    "fmi3GetShiftFraction": ("InitializationMode", "this FMU has no clocks"),
    "fmi3SetIntervalDecimal": ("InitializationMode", "this FMU has no clocks"),
    "fmi3SetIntervalFraction": ("InitializationMode", "this FMU has no clocks"),
    "fmi3SetShiftDecimal": ("InitializationMode", "this FMU has no clocks"),
    "fmi3SetShiftFraction": ("InitializationMode", "this FMU has no clocks"),
    "fmi3EvaluateDiscreteStates": ("EventMode", "providesEvaluateDiscreteStates is false"),
    "fmi3GetOutputDerivatives": ("StepMode", "maxOutputDerivativeOrder is 0"),
}
UNSUPPORTED_CASES = [(unit, name) for unit in ("plant", "controller", "controller-em")
                     for name, (state, _) in UNSUPPORTED.items() if (state == "EventMode") == (unit == "controller-em")]


@pytest.mark.parametrize("unit,name", UNSUPPORTED_CASES, ids=[f"{u}-{n}" for u, n in UNSUPPORTED_CASES])
def test_unsupported_function_in_an_allowed_state_names_the_capability(made, unit, name):
    state, reason = UNSUPPORTED[name]
    inst = made(unit)
    drive(inst, state)
    refused_and_recovered(inst, lambda: call(inst.fmu, inst.c, name), f"{name}: ", reason)


# ---- 2. handles that are not live instances of this FMU ---------------------------------------------

@pytest.mark.parametrize("name", INSTANCE_FUNCTIONS)
@pytest.mark.parametrize("key", ["plant", "controller"])
def test_null_foreign_and_freed_handles_are_refused(made, fmus, key, name):
    """No instance behind the handle: nothing to log through, fmi3Error (FreeInstance: ignored);
    the memory behind a foreign handle is neither written nor (test below) read."""
    other = made("controller" if key == "plant" else "plant")
    drive(other, "StepMode")
    other_payload = other.payload()
    freed = fmus[key].instantiate("freed")
    live = made(key)
    drive(live, "StepMode")
    live_payload = live.payload()
    handle_of_freed = freed.c
    freed.free()
    zeros = (C.c_uint64 * 64)()
    for handle in (None, C.addressof(zeros), other.c, other.c + 8, handle_of_freed, live.c + 1):
        status = call(fmus[key], handle, name)
        if name == "fmi3FreeInstance":
            assert status is None
        else:
            assert status == ERROR, f"{name}({handle:#x}) = {status}" if handle else f"{name}(NULL) = {status}"
    assert bytes(zeros) == bytes(512), "a foreign handle was written through"
    assert other.payload() == other_payload and live.payload() == live_payload
    assert other.step(H) == OK and live.step(H) == OK


def so_mappings(path: Path) -> list[tuple[int, int]]:
    """The address ranges of the shared library at `path` in /proc/self/maps: its file-backed
    segments and the anonymous mapping right after them (its .bss, where the registry lives)."""
    ranges, anonymous = [], []
    for line in Path("/proc/self/maps").read_text().splitlines():
        fields = line.split()
        lo, hi = (int(x, 16) for x in fields[0].split("-"))
        if len(fields) >= 6 and Path(fields[5]) == path.resolve():
            ranges.append((lo, hi))
        elif len(fields) == 5:
            anonymous.append((lo, hi))
    end = max((hi for _, hi in ranges), default=None)
    return ranges + [(lo, hi) for lo, hi in anonymous if lo == end]


@pytest.mark.parametrize("key", ["plant", "controller"])
def test_a_handle_is_a_slot_of_the_library_not_the_instance_memory(fmus, key):
    """What makes a freed handle safe: the importer's handle is the address of a slot in the
    library's own static registry (runtime/src/registry.rs), which holds 0 once the instance is
    freed; the heap memory of the instance is never handed out, so checking a stale handle reads
    only the slot. Each instantiation takes a new slot, so a freed handle does not name the next
    instance either."""
    fmu = fmus[key]
    ranges = so_mappings(fmu.so_path)
    assert ranges, f"{fmu.so_path} not in /proc/self/maps"
    first = fmu.instantiate("first")
    handle = first.c
    assert any(lo <= handle < hi for lo, hi in ranges), f"handle {handle:#x} is not inside the library"
    first.free()
    second = fmu.instantiate("second")
    assert second.c != handle
    second.clear_log()
    assert call(fmu, handle, "fmi3DoStep") == ERROR and second.log == []
    second.free()


VALGRIND_PROGRAM = r"""
#include <dlfcn.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>
typedef void *(*instantiate_t)(const char *, const char *, const char *, bool, bool, bool, bool,
                               const unsigned *, size_t, void *, void *, void *);
typedef int (*one_t)(void *);
typedef int (*enter_t)(void *, bool, double, double, bool, double);
typedef int (*get_t)(void *, const unsigned *, size_t, double *, size_t);
typedef void (*free_t)(void *);
int main(int argc, char **argv) {
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) { fprintf(stderr, "%s\n", dlerror()); return 2; }
    instantiate_t inst = (instantiate_t)dlsym(lib, "fmi3InstantiateCoSimulation");
    enter_t enter = (enter_t)dlsym(lib, "fmi3EnterInitializationMode");
    one_t exit_init = (one_t)dlsym(lib, "fmi3ExitInitializationMode");
    one_t reset = (one_t)dlsym(lib, "fmi3Reset");
    get_t get = (get_t)dlsym(lib, "fmi3GetFloat64");
    free_t free_instance = (free_t)dlsym(lib, "fmi3FreeInstance");
    void *c = inst("x", argv[2], NULL, false, false, false, false, NULL, 0, NULL, NULL, NULL);
    if (!c) return 3;
    if (enter(c, false, 0, 0, false, 0) != 0 || exit_init(c) != 0) return 4;
    free_instance(c);
    /* Every use of the freed handle must be refused without reading the freed instance. */
    unsigned vr = 0;
    double t = -1;
    int refused = (get(c, &vr, 1, &t, 1) == 3) + (reset(c) == 3) + (exit_init(c) == 3);
    free_instance(c); /* a second free is ignored */
    printf("refused %d\n", refused);
    return refused == 3 && t == -1 ? 0 : 5;
}
"""


@pytest.mark.parametrize("key", ["plant", "controller"])
def test_a_freed_handle_is_refused_without_reading_freed_memory_under_valgrind(fmus, key, tmp_path):
    """memcheck reports any read of the freed instance as an error (--error-exitcode)."""
    valgrind, cc = shutil.which("valgrind"), shutil.which("gcc") or shutil.which("cc")
    if valgrind is None or cc is None:
        pytest.skip("valgrind and a C compiler are needed (Debian: apt-get install valgrind gcc)")
    source = tmp_path / "freed_handle.c"
    source.write_text(textwrap.dedent(VALGRIND_PROGRAM))
    exe = tmp_path / "freed_handle"
    subprocess.run([cc, "-O0", "-g", "-o", str(exe), str(source), "-ldl"], check=True, capture_output=True)
    fmu = fmus[key]
    p = subprocess.run([valgrind, "--error-exitcode=99", "--leak-check=no", str(exe), str(fmu.so_path), fmu.token],
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, f"exit {p.returncode}\n{p.stdout}\n{p.stderr[-3000:]}"
    assert "refused 3" in p.stdout and "Invalid read" not in p.stderr


# ---- 3. NULL for each pointer argument -----------------------------------------------------------

def null_cases():
    """(id, unit, state, call(inst, fmu_state, blob) -> status, needle)."""
    b = C.c_bool
    cases = [
        ("SetDebugLogging-categories", "plant", "StepMode",
         lambda i, s, blob: i.fmu.fmi3SetDebugLogging(i.c, True, 2, None),
         "fmi3SetDebugLogging: categories is NULL with a length of 2"),
        ("SetDebugLogging-category-entry", "plant", "StepMode",
         lambda i, s, blob: i.fmu.fmi3SetDebugLogging(i.c, True, 2, (C.c_char_p * 2)(b"logAll", None)),
         "fmi3SetDebugLogging: categories[1] is NULL"),
        ("GetFMUState-FMUState", "plant", "StepMode", lambda i, s, blob: i.fmu.fmi3GetFMUState(i.c, None),
         "fmi3GetFMUState: FMUState is NULL"),
        ("SetFMUState-FMUState", "plant", "StepMode", lambda i, s, blob: i.fmu.fmi3SetFMUState(i.c, None),
         "fmi3SetFMUState: the FMU state is NULL"),
        ("FreeFMUState-FMUState", "plant", "StepMode", lambda i, s, blob: i.fmu.fmi3FreeFMUState(i.c, None),
         "fmi3FreeFMUState: FMUState is NULL"),
        ("SerializedFMUStateSize-FMUState", "plant", "StepMode",
         lambda i, s, blob: i.fmu.fmi3SerializedFMUStateSize(i.c, None, C.byref(C.c_size_t())),
         "fmi3SerializedFMUStateSize: the FMU state is NULL"),
        ("SerializedFMUStateSize-size", "plant", "StepMode",
         lambda i, s, blob: i.fmu.fmi3SerializedFMUStateSize(i.c, s, None), "fmi3SerializedFMUStateSize: size is NULL"),
        ("SerializeFMUState-FMUState", "plant", "StepMode",
         lambda i, s, blob: i.fmu.fmi3SerializeFMUState(i.c, None, C.create_string_buffer(len(blob)), len(blob)),
         "fmi3SerializeFMUState: the FMU state is NULL"),
        ("SerializeFMUState-serializedState", "plant", "StepMode",
         lambda i, s, blob: i.fmu.fmi3SerializeFMUState(i.c, s, None, len(blob)),
         "fmi3SerializeFMUState: serializedState is NULL with a length of"),
        ("DeserializeFMUState-serializedState", "plant", "StepMode",
         lambda i, s, blob: i.fmu.fmi3DeserializeFMUState(i.c, None, len(blob), C.byref(C.c_void_p())),
         "fmi3DeserializeFMUState: serializedState is NULL with a length of"),
        ("DeserializeFMUState-FMUState", "plant", "StepMode",
         lambda i, s, blob: i.fmu.fmi3DeserializeFMUState(i.c, C.create_string_buffer(blob, len(blob)), len(blob),
                                                          None),
         "fmi3DeserializeFMUState: FMUState is NULL"),
    ]
    for f, ctype in (("Float64", C.c_double), ("Int64", C.c_int64), ("Boolean", C.c_bool)):
        for op in ("Get", "Set"):
            def vr_of(i, f=f):
                return vrs([next(v for v in i.fmu.variables if v.type == f and v.causality != "output").vr])
            cases.append((f"{op}{f}-valueReferences", "controller", "InitializationMode",
                          (lambda op, f, ctype: lambda i, s, blob: getattr(i.fmu, f"fmi3{op}{f}")(
                              i.c, None, 1, (ctype * 1)(), 1))(op, f, ctype),
                          f"fmi3{op}{f}: valueReferences is NULL with a length of 1"))
            cases.append((f"{op}{f}-values", "controller", "InitializationMode",
                          (lambda op, f, vr_of: lambda i, s, blob: getattr(i.fmu, f"fmi3{op}{f}")(
                              i.c, vr_of(i), 1, None, 1))(op, f, vr_of),
                          f"fmi3{op}{f}: values is NULL with a length of 1"))
    for t in ("Float32", "Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "UInt64", "String"):
        for op in ("Get", "Set"):
            cases.append((f"{op}{t}-valueReferences", "plant", "StepMode",
                          (lambda name: lambda i, s, blob: getattr(i.fmu, name)(*(
                              [i.c, None, 1] + benign_args(name, i.c)[3:])))(f"fmi3{op}{t}"),
                          f"fmi3{op}{t}: valueReferences is NULL with a length of 1"))
    step_flags = ("eventHandlingNeeded", "terminateSimulation", "earlyReturn", "lastSuccessfulTime")
    for k, flag in enumerate(step_flags):
        def do_step(i, s, blob, k=k):
            outs = [C.byref(b()), C.byref(b()), C.byref(b()), C.byref(C.c_double())]
            outs[k] = None
            return i.fmu.fmi3DoStep(i.c, i.time, H, False, *outs)
        cases.append((f"DoStep-{flag}", "plant", "StepMode", do_step, f"fmi3DoStep: {flag} is NULL"))
    update_flags = ("discreteStatesNeedUpdate", "terminateSimulation", "nominalsOfContinuousStatesChanged",
                    "valuesOfContinuousStatesChanged", "nextEventTimeDefined", "nextEventTime")
    for k, flag in enumerate(update_flags):
        def update(i, s, blob, k=k):
            outs = [C.byref(b()) for _ in range(5)] + [C.byref(C.c_double())]
            outs[k] = None
            return i.fmu.fmi3UpdateDiscreteStates(i.c, *outs)
        cases.append((f"UpdateDiscreteStates-{flag}", "controller-em", "EventMode", update,
                      f"fmi3UpdateDiscreteStates: {flag} is NULL"))
    return cases


NULL_CASES = null_cases()


@pytest.mark.parametrize("case", NULL_CASES, ids=[c[0] for c in NULL_CASES])
def test_null_pointer_argument_is_refused(made, case):
    _, unit, state, function, needle = case
    inst = made(unit)
    drive(inst, state)
    fmu_state = inst.get_state()
    blob = inst.serialize(fmu_state)
    refused_and_recovered(inst, lambda: function(inst, fmu_state, blob), needle)
    assert inst.serialize(fmu_state) == blob, "a refused call changed an FMU state"


@pytest.mark.parametrize("key", ["plant", "controller"])
def test_null_state_to_free_is_ignored_and_null_instance_to_free_is_harmless(made, fmus, key):
    inst = made(key)
    drive(inst, "StepMode")
    slot = C.c_void_p()
    assert inst.fmu.fmi3FreeFMUState(inst.c, C.byref(slot)) == OK  # FMI 3.0: *FMUState == NULL is ignored
    fmus[key].fmi3FreeInstance(None)
    assert inst.reported_state() == "StepMode" and inst.step(H) == OK


# ---- 4. instantiation -----------------------------------------------------------------------------

INSTANTIATE_CASES = [
    # id, instanceName, token ("good": the FMU's), eventModeUsed, refused, needle
    ("NULL-instanceName", None, "good", False, True, "fmi3InstantiateCoSimulation: instanceName is NULL"),
    ("empty-instanceName", b"", "good", False, True, "instanceName is empty or white space only"),
    ("blank-instanceName", b" \t\n", "good", False, True, "instanceName is empty or white space only"),
    ("NULL-token", b"x", None, False, True, "instantiationToken is NULL; this FMU's token is {"),
    ("wrong-token", b"x", "{00000000-0000-0000-0000-000000000000}", False, True,
     "instantiationToken {00000000-0000-0000-0000-000000000000} does not match this FMU's token"),
    ("FMI2-GUID-as-token", b"x", "fmi2", False, True, "does not match this FMU's token"),
    ("eventModeUsed", b"x", "good", True, None, None),  # refused by the plant only (below)
]


@pytest.mark.parametrize("case", INSTANTIATE_CASES, ids=[c[0] for c in INSTANTIATE_CASES])
@pytest.mark.parametrize("key", ["plant", "controller"])
def test_instantiate_refusals(fmus, fmi2_fmus, key, case):
    _, name, token, event_mode, refused, needle = case
    fmu = fmus[key]
    if case[0] == "eventModeUsed":
        refused = key == "plant"
        needle = "eventModeUsed = true, but fmu_plant has no Event Mode (hasEventMode = false" if refused else None
    environment = 900_000 + INSTANTIATE_CASES.index(case)
    token_arg = {"good": fmu.token.encode(), None: None, "fmi2": fmi2_fmus[key].guid.encode()}.get(
        token, None if token is None else str(token).encode())
    mark = len(fmu.records)
    c = fmu.fmi3InstantiateCoSimulation(name, token_arg, None, False, False, event_mode, False, None, 0, environment,
                                        fmu.log_message, INTERMEDIATE_UPDATE())
    lines = [r for r in fmu.records[mark:] if r.environment == environment]
    if refused:
        assert not c, "accepted"
        assert any(needle in r.text and r.status == ERROR for r in lines), [r.text for r in lines]
        if token is None:
            assert any(fmu.token in r.text for r in lines), "the message does not give the expected token"
    else:
        assert c, [r.text for r in lines]
        assert fmu.fmi3EnterInitializationMode(c, False, 0.0, 0.0, False, 0.0) == OK
        assert fmu.fmi3ExitInitializationMode(c) == OK
        fmu.fmi3FreeInstance(c)


ACCEPTED_CASES = [
    # id, resourcePath, earlyReturnAllowed, requiredIntermediateVariables, logMessage
    ("NULL-resourcePath", None, False, [], True),
    ("empty-resourcePath", b"", False, [], True),
    ("file-URI-resourcePath", b"file:///tmp/", False, [], True),
    ("earlyReturnAllowed", None, True, [], True),
    ("requiredIntermediateVariables", None, False, [1, 2], True),
    ("NULL-logMessage", None, False, [], False),
]


@pytest.mark.parametrize("case", ACCEPTED_CASES, ids=[c[0] for c in ACCEPTED_CASES])
@pytest.mark.parametrize("key", ["plant", "controller"])
def test_instantiate_accepts_what_fmi_3_allows_and_runs(fmus, key, case):
    """docs/fmi3.md: a NULL or empty resource path, earlyReturnAllowed (it never returns early),
    any requiredIntermediateVariables and a NULL logMessage (it then logs nothing) are accepted."""
    _, resources, early, required, with_log = case
    fmu = fmus[key]
    mark = len(fmu.records)
    c = fmu.fmi3InstantiateCoSimulation(b"x", fmu.token.encode(), resources, False, True, False, early,
                                        vrs(required) if required else None, len(required), 77,
                                        fmu.log_message if with_log else C.cast(None, type(fmu.log_message)),
                                        INTERMEDIATE_UPDATE())
    assert c
    assert fmu.fmi3EnterInitializationMode(c, False, 0.0, 0.0, False, 0.0) == OK
    assert fmu.fmi3ExitInitializationMode(c) == OK
    flags, last = [C.c_bool(True) for _ in range(3)], C.c_double()
    assert fmu.fmi3DoStep(c, 0.0, H, False, *[C.byref(f) for f in flags], C.byref(last)) == OK
    assert [f.value for f in flags] == [False] * 3 and last.value == H  # never early, no event, no stop
    if not with_log:  # an fmi3Error with nothing to log through: refused quietly, no crash
        assert fmu.fmi3DoStep(c, 1.0, H, False, *[C.byref(f) for f in flags], C.byref(last)) == ERROR
        assert [r for r in fmu.records[mark:] if r.environment == 77] == []
    fmu.fmi3FreeInstance(c)


@pytest.mark.parametrize("function", ["fmi3InstantiateModelExchange", "fmi3InstantiateScheduledExecution"])
@pytest.mark.parametrize("name", [b"me", None])
@pytest.mark.parametrize("key", ["plant", "controller"])
def test_model_exchange_and_scheduled_execution_instantiation_is_refused(fmus, key, function, name):
    fmu = fmus[key]
    environment = 910_000 + hash((key, function, name)) % 1000
    mark = len(fmu.records)
    args = [name, fmu.token.encode(), None, False, True, environment, fmu.log_message]
    if function == "fmi3InstantiateScheduledExecution":
        args += [SIGNATURES[function][1][7](), SIGNATURES[function][1][8](), SIGNATURES[function][1][9]()]
    assert not getattr(fmu, function)(*args)
    lines = [r for r in fmu.records[mark:] if r.environment == environment]
    assert any(r.status == ERROR and f"{function}: {fmu.model_identifier} implements Co-Simulation only" in r.text
               and "fmi3InstantiateCoSimulation" in r.text for r in lines), [r.text for r in lines]


# ---- 5. wrong nValues ----------------------------------------------------------------------------------

def n_values_cases():
    cases = []
    for unit, names in (("plant", ["U"]), ("plant", ["q", "m1"]), ("plant", ["time"]),
                        ("controller", ["W1"]), ("controller", ["U", "W1_norm", "q"])):
        for op in ("get", "set"):
            if op == "set" and names != ["U"] and unit == "plant" or (op == "set" and unit == "controller"
                                                                      and names != ["U", "W1_norm", "q"]):
                continue
            for delta, label in ((-1, "too-few"), (1, "too-many"), (None, "zero")):
                cases.append((unit, tuple(names), op, delta, label))
    return cases


N_VALUES_CASES = n_values_cases()


@pytest.mark.parametrize("unit,names,op,delta,label", N_VALUES_CASES,
                         ids=[f"{u}-{op}-{'+'.join(n)}-{lab}" for u, n, op, _, lab in N_VALUES_CASES])
def test_wrong_n_values_is_refused_naming_both_counts(made, unit, names, op, delta, label):
    inst = made(unit)
    drive(inst, "StepMode")
    refs = [inst.fmu.vr(n) for n in names]
    right = sum(inst.fmu.by_name[n].elements for n in names)
    wrong = 0 if delta is None else right + delta
    buffer = float64s([-7.0] * (right + 1))  # large enough for either count: only nValues is wrong
    function = inst.fmu.fmi3GetFloat64 if op == "get" else inst.fmu.fmi3SetFloat64
    refused_and_recovered(inst, lambda: function(inst.c, vrs(refs), len(refs), buffer, wrong),
                          f"fmi3{op.capitalize()}Float64: nValues = {wrong}, but the {len(refs)} value references "
                          f"name {right} values")
    if op == "get":
        assert list(buffer) == [-7.0] * (right + 1), "a refused get wrote values"


@pytest.mark.parametrize("type_", ["Int64", "Boolean"])
def test_wrong_n_values_of_int64_and_boolean(made, type_):
    inst = made("controller")
    drive(inst, "InitializationMode")
    variable = next(v for v in inst.fmu.variables if v.type == type_)
    array = int64s([0] * 3) if type_ == "Int64" else booleans([False] * 3)
    for op in ("Get", "Set"):
        function = getattr(inst.fmu, f"fmi3{op}{type_}")
        refused_and_recovered(inst, lambda: function(inst.c, vrs([variable.vr]), 1, array, 2),
                              f"fmi3{op}{type_}: nValues = 2, but the 1 value references name 1 values")


# ---- 6. unknown value references, and references of another type -------------------------------

UNKNOWN_CASES = [(unit, type_, op, layout) for unit in ("plant", "controller") for type_ in ("Float64", "Int64", "Boolean")
                 for op in ("get", "set") for layout in ("alone", "u32-max", "valid-then-unknown", "unknown-then-valid")
                 if not (unit == "plant" and type_ == "Int64" and "valid" in layout)]  # the plant has no Int64


@pytest.mark.parametrize("unit,type_,op,layout", UNKNOWN_CASES, ids=["-".join(c) for c in UNKNOWN_CASES])
def test_unknown_value_reference_is_refused_and_nothing_is_applied(made, unit, type_, op, layout):
    inst = made(unit)
    drive(inst, "InitializationMode")
    fmu = inst.fmu
    unknown = 0xFFFF_FFFF if layout == "u32-max" else fmu.unknown_vr()
    valid = next((v for v in fmu.of(type_) if v.causality in ("input", "parameter")), None)
    refs = {"alone": [unknown], "u32-max": [unknown], "valid-then-unknown": [valid.vr if valid else 0, unknown],
            "unknown-then-valid": [unknown, valid.vr if valid else 0]}[layout]
    n = (valid.elements if valid and len(refs) == 2 else 0) + 1
    if op == "get":
        values = {"Float64": float64s([-7.0] * n), "Int64": int64s([-7] * n), "Boolean": booleans([True] * n)}[type_]
    else:
        start = (valid.start or [0.0]) if valid else []
        new = [x + 0.25 if type_ == "Float64" else (1 - int(x) if type_ == "Boolean" else 1 - int(x)) for x in start]
        padded = (new + [0]) if layout.startswith("valid") else ([0] + new)
        values = {"Float64": float64s, "Int64": int64s, "Boolean": booleans}[type_](padded if len(refs) == 2 else [0])
    before = list(values)
    function = getattr(fmu, f"fmi3{op.capitalize()}{type_}")
    refused_and_recovered(inst, lambda: function(inst.c, vrs(refs), len(refs), values, n),
                          f"fmi3{op.capitalize()}{type_}: value reference {unknown} is not a variable of "
                          f"{fmu.model_identifier}")
    if op == "get":
        assert list(values) == before, "a refused get wrote values"


TYPE_MISMATCHES = [
    # unit, function, variable, what it is
    ("plant", "fmi3GetFloat64", "enable_dr", "enable_dr is a Boolean"),
    ("plant", "fmi3SetBoolean", "m1", "m1 is a Float64"),
    ("plant", "fmi3GetInt64", "time", "time is a Float64"),
    ("plant", "fmi3GetBoolean", "time", "time is a Float64"),
    ("controller", "fmi3GetFloat64", "adaptation_method", "adaptation_method is an Int64"),
    ("controller", "fmi3SetInt64", "external_reference", "external_reference is a Boolean"),
    ("controller", "fmi3GetInt64", "U", "U is a Float64"),
]


@pytest.mark.parametrize("case", TYPE_MISMATCHES, ids=[f"{c[0]}-{c[1]}-{c[2]}" for c in TYPE_MISMATCHES])
def test_value_reference_of_another_type_is_refused_naming_its_type(made, case):
    unit, function, name, what = case
    inst = made(unit)
    drive(inst, "InitializationMode")
    v = inst.fmu.by_name[name]
    type_ = function[7:]
    values = {"Float64": float64s, "Int64": int64s, "Boolean": booleans}[type_]([0] * v.elements)
    refused_and_recovered(inst, lambda: getattr(inst.fmu, function)(inst.c, vrs([v.vr]), 1, values, v.elements),
                          f"{function}: value reference {v.vr} is not a", f"variable of {inst.fmu.model_identifier}",
                          f"({what})")


# ---- 7. time: readable everywhere Get is allowed, never settable -----------------------------------

@pytest.mark.parametrize("unit", ["plant", "controller", "controller-em"])
def test_time_is_value_reference_0_readable_and_not_settable(made, unit):
    inst = made(unit)
    assert inst.fmu.by_vr[0].name == "time" and inst.fmu.by_vr[0].causality == "independent"
    assert inst.enter(start=0.25) == OK
    assert inst.get("time") == [0.25]
    assert inst.exit() == OK
    if inst.event_mode:
        assert inst.get("time") == [0.25]  # Event Mode
        assert inst.update_discrete_states()[0] == OK and inst.enter_step_mode() == OK
    for k in range(1, 4):
        assert inst.step(H) == OK
        assert inst.get("time") == [inst.time]
    assert inst.time == ((0.25 + H) + H) + H  # each step ends at the importer's t + h
    # time among other variables, in one call
    status, values = inst.get_float64([inst.fmu.of("Float64", "output")[0].name, "time"])
    assert status == OK and values[-1] == inst.time
    refused_and_recovered(inst, lambda: inst.set_float64([0], [1.0]),
                          "fmi3SetFloat64: time is the independent variable: it cannot be set")
    assert inst.get("time") == [inst.time]
    assert inst.terminate() == OK and inst.get("time") == [inst.time]


# ---- 8. types the FMUs have no variable of ----------------------------------------------------------

ABSENT = ["Float32", "Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "UInt64", "String", "Binary"]
ABSENT_CASES = [(t, op) for t in ABSENT for op in ("Get", "Set")]


def absent_call(inst: Instance, name: str, refs: list[int], n_values: int):
    args = benign_args(name, inst.c)
    args[1], args[2] = (vrs(refs) if refs else None), len(refs)
    if name.endswith("Clock"):
        return getattr(inst.fmu, name)(*args)
    args[-1] = n_values
    return getattr(inst.fmu, name)(*args)


@pytest.mark.parametrize("type_,op", ABSENT_CASES, ids=[f"{op}{t}" for t, op in ABSENT_CASES])
@pytest.mark.parametrize("key", ["plant", "controller"])
def test_absent_type_is_refused_with_references_and_ok_without(made, key, type_, op):
    inst = made(key)
    drive(inst, "StepMode")
    name = f"fmi3{op}{type_}"
    payload = inst.payload()
    assert absent_call(inst, name, [], 0) == OK  # nothing named: nothing to do
    assert inst.payload() == payload
    refused_and_recovered(inst, lambda: absent_call(inst, name, [], 2),
                          f"{name}: nValues = 2, but no value reference names a value")
    article = "an" if type_.startswith(("I", "U")) else "a"
    refused_and_recovered(inst, lambda: absent_call(inst, name, [3], 1),
                          f"{name}: value reference 3 is not {article} {type_} variable of {inst.fmu.model_identifier}",
                          "(it has none: its variables are Float64, Int64 and Boolean)")


@pytest.mark.parametrize("op", ["Get", "Set"])
def test_clocks_in_event_mode_are_absent(made, op):
    inst = made("controller-em")
    drive(inst, "EventMode")
    name = f"fmi3{op}Clock"
    assert absent_call(inst, name, [], 0) == OK
    refused_and_recovered(inst, lambda: absent_call(inst, name, [1], 1),
                          f"{name}: value reference 1 is not a Clock variable of fmu_controller")


# ---- 9. NaN, infinite and out-of-range values -------------------------------------------------------

NAN_INPUTS = {"plant": ["U", "f_ext"],
              "controller": ["q", "qd", "I", "ref_x_d", "ref_x_d_dot", "ref_k_upper", "ref_k_lower",
                             "ref_k_upper_dot", "ref_k_lower_dot"]}
NAN_CASES = [(unit, name, j, bad) for unit, names in NAN_INPUTS.items() for name in names for j in JOINTS
             for bad in ("nan", "inf", "-inf")]


@pytest.mark.parametrize("unit,name,j,bad", NAN_CASES, ids=[f"{u}-{n}[{j}]-{b}" for u, n, j, b in NAN_CASES])
def test_non_finite_input_is_refused_naming_the_element_and_the_last_good_values_stay(made, unit, name, j, bad):
    inst = made(unit)
    drive(inst, "StepMode")
    good = [0.01, 0.02, 0.03]
    assert inst.set(**{name: good}) == OK
    assert inst.step(H) == OK, inst.dump()
    outputs = inst.outputs()
    values = list(good)
    values[j - 1] = float(bad)

    def last_good_values_stay(i):
        assert i.get(name) == good and i.outputs() == outputs
        i.assert_float64_finite()

    refused_and_recovered(inst, lambda: inst.set(**{name: values}),
                          f"fmi3SetFloat64: {name}[{j}] = {rust_number(float(bad))} refused: must be finite",
                          while_terminated=last_good_values_stay)


OTHER_VALUE_CASES = [
    # unit, state, variable, bad value, needle
    ("controller", "InitializationMode", "adaptation_method", [2], "adaptation_method = 2 refused: must be one of"),
    ("controller", "InitializationMode", "adaptation_method", [-1], "adaptation_method = -1 refused: must be one of"),
    ("plant", "InitializationMode", "enable_dr", [2], "enable_dr = 2 refused: an fmi3Boolean must be true (1) or false (0)"),
    ("controller", "InitializationMode", "external_reference", [255], "external_reference = 255 refused"),
    ("plant", "StepMode", "q", [0.0, 0.0, 0.0], "q[1] is an output: outputs are computed by the FMU and cannot be set"),
    ("controller", "StepMode", "U", [0.0, 0.0, 0.0], "U[1] is an output"),
    ("plant", "StepMode", "m2", [1.0], "m2 is a fixed parameter: it can be set only before fmi3ExitInitializationMode"),
    ("controller", "StepMode", "KN", [30.0, 30.0, 30.0], "KN[1] is a fixed parameter"),
    ("controller-em", "EventMode", "a_o", [0.2, 0.2, 0.2], "a_o[1] is a fixed parameter"),
]


@pytest.mark.parametrize("case", OTHER_VALUE_CASES, ids=[f"{c[0]}-{c[2]}={c[3][0]}-{c[1]}" for c in OTHER_VALUE_CASES])
def test_out_of_range_booleans_enumerations_outputs_and_fixed_parameters_are_refused(made, case):
    unit, state, name, value, needle = case
    inst = made(unit)
    drive(inst, state)
    v = inst.fmu.by_name[name]
    if v.type == "Boolean":  # a byte other than 0 or 1 cannot be a c_bool: pass the bytes
        raw = (C.c_uint8 * len(value))(*value)
        function = lambda: inst.fmu.fmi3SetBoolean(inst.c, vrs([v.vr]), 1, C.cast(raw, C.POINTER(C.c_bool)),
                                                   len(value))
    else:
        function = lambda: inst.set_named(name, value)
    refused_and_recovered(inst, function, f"fmi3Set{v.type}: {needle}")


def test_tunable_parameters_are_accepted_in_step_and_event_mode(made):
    inst = made("controller-em")
    drive(inst, "EventMode")
    assert inst.set(k1=[4.0, 4.0, 4.0], Gamma1=50.0) == OK
    assert inst.get("k1", "Gamma1") == [4.0, 4.0, 4.0, 50.0]
    assert inst.update_discrete_states()[0] == OK and inst.enter_step_mode() == OK
    assert inst.set(sigma1=0.1) == OK and inst.step(H) == OK
    assert inst.get("sigma1") == [0.1]


# ---- 10. invalid parameters: every rule of docs/interface.md's table ----------------------------------

def parameter_rule_cases():
    """(unit, array or scalar name, element (1-based, None for a scalar), bad value, rule needle)."""
    cases = []
    positive = {"plant": ["m2", "m3", "L2", "R", "La", "Ke", "KN", "atol", "max_substep"],
                "controller": ["a_o", "tau_M", "u_M", "KN", "k1", "k2", "k3", "eta1", "eta2", "eta3", "nn_width",
                               "Gamma1", "Gamma2", "sigma1", "sigma2", "sigma_r", "sigma_a"]}
    non_negative = {"plant": ["m1", "L1", "g"], "controller": ["a_u", "a_l", "f_bar"]}
    finite = {"plant": ["q0", "qd0", "I0"],
              "controller": ["traj_amp", "traj_freq", "traj_decay", "W1_0", "W2_0", "Dr_0", "Da_0", "nn_center_min",
                             "nn_center_max"]}
    arrays = {"R", "La", "Ke", "KN", "a_o", "tau_M", "u_M", "k1", "k2", "k3", "a_u", "a_l", "f_bar", "q0", "qd0",
              "I0", "traj_amp", "traj_freq", "traj_decay"}
    for unit in ("plant", "controller"):
        for name in positive[unit]:
            for element in (JOINTS if name in arrays else (None,)):
                for value in (0.0, -1.0):
                    cases.append((unit, name, element, value, "must be > 0"))
                cases.append((unit, name, element, math.inf, "must be finite"))
        for name in non_negative[unit]:
            for element in (JOINTS if name in arrays else (None,)):
                cases.append((unit, name, element, -0.5, "must be >= 0"))
                cases.append((unit, name, element, math.nan, "must be finite"))
        for name in finite[unit]:
            for element in (JOINTS if name in arrays else (None,)):
                cases.append((unit, name, element, math.nan, "must be finite"))
    for value in (math.pi / 2, -math.pi / 2, 2.0, -1.5707960):
        cases.append(("plant", "q0", 2, value, "abs(q0[2]) must be < pi/2 - 1e-6"))
    for value in (0.0, 1e-15, 0.011, 1.0):
        cases.append(("plant", "rtol", None, value, "must be in [1e-14, 1e-2]"))
    return cases


PARAMETER_CASES = parameter_rule_cases()
TUNABLE = ("k1", "k2", "k3", "Gamma", "sigma", "eta", "f_bar", "tau_M", "u_M")
PARAMETER_PHASES = [(*case, phase) for case in PARAMETER_CASES for phase in ("Instantiated", "InitializationMode", "StepMode")
                    if phase == "InitializationMode" or (phase == "Instantiated" and case[2] in (None, 1))
                    or (phase == "StepMode" and case[0] == "controller" and case[1].startswith(TUNABLE))]


def element_label(name, element):
    return name if element is None else f"{name}[{element}]"


@pytest.mark.parametrize("unit,name,element,value,rule,phase", PARAMETER_PHASES,
                         ids=[f"{u}-{element_label(n, e)}={v}-{p}" for u, n, e, v, _, p in PARAMETER_PHASES])
def test_invalid_parameter_is_refused_at_set_naming_element_value_and_rule(made, unit, name, element, value, rule,
                                                                          phase):
    """Every single-variable rule is refused at fmi3SetFloat64 (docs/interface.md): the whole array
    is set, one element broken, and nothing of it is applied."""
    inst = made(unit)
    drive(inst, phase)
    v = inst.fmu.by_name[name]
    start = list(v.start)
    bad = list(start)
    bad[(element or 1) - 1] = value
    label = element_label(name, element)
    needle = (f"fmi3SetFloat64: {label} = {rust_number(value)} refused:", rule)
    if phase == "Instantiated":  # no FMU state is needed to get back: fmi3Reset
        inst.clear_log()
        assert inst.set(**{name: bad}) == ERROR
        assert inst.logged(*needle), inst.dump()
        assert inst.reported_state() == TERMINATED_BY_ERROR and inst.get(name) == start
        assert inst.reset() == OK and inst.reported_state() == "Instantiated"
        carry_on(inst, "Instantiated")
        return
    refused_and_recovered(inst, lambda: inst.set(**{name: bad}), *needle)
    assert inst.get(name) == start


EXIT_RULES = [
    # id, unit, values set in Initialization Mode (each accepted alone), needles at
    # fmi3ExitInitializationMode, the correction
    ("centres-equal", "controller", {"nn_center_min": 3.0, "nn_center_max": 3.0},
     ("nn_center_max = 3", "must be greater than nn_center_min = 3"), {"nn_center_min": -3.0}),
    ("centres-reversed", "controller", {"nn_center_min": 4.0, "nn_center_max": -4.0},
     ("nn_center_max = -4", "must be greater than nn_center_min = 4"), {"nn_center_min": -5.0}),
    ("W1_0-norm", "controller", {"W1_0": 1e308}, ("W1_0 = ", "Frobenius norm of the NN weights W1_hat", "not representable"),
     {"W1_0": 0.1}),
    ("KN-I0-torque", "plant", {"KN": [30.0, 1e200, 30.0], "I0": [0.1, 1e200, 0.1]},
     ("tau[2] = KN[2]*I0[2] = inf is not finite", "KN[2] = ", "I0[2] = "),
     {"KN": [30.0, 30.0, 30.0], "I0": [0.1, 0.1, 0.1]}),
]


@pytest.mark.parametrize("case", EXIT_RULES, ids=[c[0] for c in EXIT_RULES])
def test_parameters_refused_at_exit_initialization_terminate_until_set_fmu_state(made, case):
    """FMI 2.0 kept the instance in Initialization Mode; FMI 3.0 ends the run at the fmi3Error:
    fmi3SetFMUState returns to Initialization Mode (with the values set), where they can be corrected."""
    _, unit, values, needles, correction = case
    inst = made(unit)
    drive(inst, "InitializationMode")
    assert inst.set(**values) == OK, inst.dump()
    before = inst.get_state()
    payload = inst.payload()
    inst.clear_log()
    assert inst.exit() == ERROR
    assert inst.logged("fmi3ExitInitializationMode: the parameters were refused", *needles), inst.dump()
    now = inst.payload()
    assert now["state"] == TERMINATED_BY_ERROR and without_state(now) == without_state(payload)
    assert inst.set_state(before) == OK and inst.reported_state() == "InitializationMode"
    assert inst.set(**correction) == OK
    carry_on(inst, "InitializationMode")


@pytest.mark.parametrize("values", [{"W1_0": 1e200}, {"W2_0": -1e200}, {"W1_0": 1e300, "W2_0": 1e300}])
def test_huge_initial_weights_give_finite_norms_and_matrices(made, values):
    inst = made("controller")
    drive(inst, "InitializationMode")
    assert inst.set(**values) == OK
    assert inst.exit() == OK, inst.dump()
    w1, w2 = inst.get("W1_norm", "W2_norm")
    assert math.isfinite(w1) and math.isfinite(w2)
    assert w1 == pytest.approx(math.sqrt(30) * abs(values.get("W1_0", 0.1)))
    assert inst.get("W1") == [values.get("W1_0", 0.1)] * 30  # the FMI 3-only matrix output, element by element


# ---- 11. infeasible initial positions ------------------------------------------------------------------

INFEASIBLE = [(j, side, q) for j in JOINTS for side, q in
              (("below", K_LOWER_0[j - 1] - 0.5), ("above", K_UPPER_0[j - 1] + 0.3))]
VIA = ("Get-U-in-InitializationMode", "Get-U-in-EventMode", "DoStep")
INFEASIBLE_CASES = [(*c, via) for c in INFEASIBLE for via in VIA]


def assert_initial_infeasibility_message(inst, j, side, q, function):
    knob = f"a_l[{j}]" if side == "below" else f"a_u[{j}]"
    assert inst.logged(f"{function}:", f"joint {j} is outside its constraint at t = 0 s",
                       f"q[{j}] = {rust_number(q)}", f"k_lower = {rust_number(K_LOWER_0[j - 1])}",
                       f"k_upper = {rust_number(K_UPPER_0[j - 1])}", f"{side} the", "eq. (33)", knob), inst.dump()


@pytest.mark.parametrize("j,side,q,via", INFEASIBLE_CASES, ids=[f"q[{j}]={q}-{s}-{v}" for j, s, q, v in INFEASIBLE_CASES])
def test_infeasible_initial_position_names_joint_q_bounds_and_eq33(made, j, side, q, via):
    inst = made("controller-em" if via != "DoStep" else "controller")
    assert inst.enter() == OK
    if via != "Get-U-in-InitializationMode":
        assert inst.exit() == OK  # Event Mode (eventModeUsed) or Step Mode at t = 0
    measured = [0.0, 0.0, 0.0]
    measured[j - 1] = q
    assert inst.set(q=measured) == OK  # inputs are checked when used, not when set
    inst.clear_log()
    if via == "DoStep":
        assert inst.step(H) == ERROR
        assert inst.last_step.last_successful_time == 0.0
        function = "fmi3DoStep"
    else:
        status, values = inst.get_float64(["U"])
        assert status == ERROR and all(math.isnan(v) for v in values)
        function = "fmi3GetFloat64"
    assert_initial_infeasibility_message(inst, j, side, q, function)
    assert inst.reported_state() == TERMINATED_BY_ERROR
    assert inst.logged("the outputs keep their last good values", TERMINATED_ADVICE), inst.dump()


@pytest.mark.parametrize("q0", [(-2.5, 0.8, -0.6), (-1.8, 1.2, -0.6), (-1.8, 0.8, 0.5)])
def test_infeasible_plant_start_stops_the_closed_loop_at_t0(made, q0):
    plant, ctrl = made("plant"), made("controller-em")
    assert plant.enter() == OK and plant.set(q0=list(q0)) == OK and plant.exit() == OK
    assert ctrl.enter() == OK and ctrl.exit() == OK  # Event Mode
    assert ctrl.set(q=plant.get("q"), qd=plant.get("qd"), I=plant.get("I")) == OK
    status, _ = ctrl.get_float64(["U"])
    assert status == ERROR
    j = next(i for i in JOINTS if not K_LOWER_0[i - 1] < q0[i - 1] < K_UPPER_0[i - 1])
    side = "below" if q0[j - 1] <= K_LOWER_0[j - 1] else "above"
    assert_initial_infeasibility_message(ctrl, j, side, q0[j - 1], "fmi3GetFloat64")


# ---- 12. a joint leaving its bounds during the run --------------------------------------------------------

OUT_OF_BOUNDS = [(j, side, via) for j in JOINTS for side in ("below", "above") for via in ("Get-U-in-EventMode", "DoStep")]


@pytest.mark.parametrize("j,side,via", OUT_OF_BOUNDS, ids=[f"joint{j}-{s}-{v}" for j, s, v in OUT_OF_BOUNDS])
def test_joint_leaving_its_bounds_names_time_q_bounds_and_step_size_and_keeps_the_last_good_values(made, j, side, via):
    inst = made("controller-em")
    drive(inst, "StepMode")
    for _ in range(5):
        assert inst.step(H) == OK
    t = inst.time
    lo, hi = inst.get("k_lower")[j - 1], inst.get("k_upper")[j - 1]
    good = inst.outputs()
    good_state = inst.get_state()
    q = [0.0, 0.0, 0.0]
    q[j - 1] = lo - 0.25 if side == "below" else hi + 0.25
    if via == "Get-U-in-EventMode":
        assert inst.enter_event_mode() == OK
    assert inst.set(q=q) == OK
    inst.clear_log()
    if via == "DoStep":
        assert inst.step(H) == ERROR
        assert inst.last_step.last_successful_time == t
    else:
        assert inst.get_float64(["U"])[0] == ERROR
    assert inst.logged(f"joint {j} is outside its constraint at t = {rust_number(t)} s", f"q[{j}] = {rust_number(q[j - 1])}",
                       f"k_lower = {rust_number(lo)}", f"k_upper = {rust_number(hi)}",
                       "communication step size is probably too large", "h <= 2e-4 s"), inst.dump()
    assert inst.reported_state() == TERMINATED_BY_ERROR
    assert inst.outputs() == good, "the failed computation changed an output"
    assert inst.step(H, point=t) == ERROR and inst.logged("fmi3DoStep: illegal call in state Terminated")
    assert inst.set_state(good_state) == OK and inst.reported_state() == "StepMode" and inst.step(H) == OK


# ---- 13. Get after Set: refused in Step Mode where it could differ, an evaluation in Event Mode -------------

# (unit, set, get): the values read could depend on what was set, an output with direct
# feedthrough after an input, anything after a tunable parameter.
GET_AFTER_SET_REFUSED = [("controller", "q", "U"), ("controller", "I", "xi"), ("controller", "k2", "xi"),
                         ("controller", "k2", "k1")]
# (unit, set, get): the values read cannot depend on the inputs just set: the plant's outputs are
# its state's (no direct feedthrough), parameters and inputs are what they are.
GET_AFTER_SET_ACCEPTED = [("plant", "U", "q"), ("plant", "U", "tau"), ("plant", "f_ext", "qd"),
                          ("plant", "f_ext", "U"), ("controller", "q", "k1")]


@pytest.mark.parametrize("unit,set_name,get_name", GET_AFTER_SET_REFUSED,
                         ids=[f"{u}-set-{s}-get-{g}" for u, s, g in GET_AFTER_SET_REFUSED])
def test_get_after_set_in_step_mode_is_refused_where_it_could_differ(made, unit, set_name, get_name):
    """FMI 3.0 section 4.2.1: in Step Mode fmi3Get does not evaluate the model, so a Get after a
    Set without fmi3DoStep in between is not allowed; reading before setting, or after the step, is."""
    inst = made(unit)
    drive(inst, "StepMode")
    before = inst.get(get_name)  # reading first is fine
    assert inst.set(**{set_name: inst.get(set_name)}) == OK

    def last_good_values_readable(i):
        assert i.get(get_name) == before

    refused_and_recovered(inst, lambda: inst.get_float64([get_name])[0],
                          "fmi3GetFloat64: a Get after a Set in Step Mode without fmi3DoStep in between is not allowed",
                          "FMI 3.0, section 4.2.1", while_terminated=last_good_values_readable)
    assert inst.set(**{set_name: inst.get(set_name)}) == OK and inst.step(H) == OK
    inst.get(get_name)  # after the step: allowed again


@pytest.mark.parametrize("unit,set_name,get_name", GET_AFTER_SET_ACCEPTED,
                         ids=[f"{u}-set-{s}-get-{g}" for u, s, g in GET_AFTER_SET_ACCEPTED])
def test_get_after_set_in_step_mode_is_accepted_where_it_cannot_differ(made, unit, set_name, get_name):
    """What the Set cannot change reads as before it, the instance stays in Step Mode, and its
    next step equals, bit for bit, that of a second instance given the same values without the Get."""
    inst, twin = made(unit), made(unit, name="twin")
    for i in (inst, twin):
        drive(i, "StepMode")
    before = inst.get(get_name)
    given = [0.9 * v + 1e-3 for v in inst.get(set_name)]  # a small change, inside every bound
    assert inst.set(**{set_name: given}) == OK and twin.set(**{set_name: given}) == OK
    status, after = inst.get_float64([get_name])
    assert status == OK and inst.reported_state() == "StepMode", inst.dump()
    assert list(after) == list(before)
    assert inst.step(H) == OK and twin.step(H) == OK
    assert inst.payload()["model"] == twin.payload()["model"]


def test_get_after_set_in_event_mode_evaluates_the_controller_as_fmi_2_does(made, fmi2_fmus, tmp_path):
    """In Event Mode setting q, qd, I and then reading U evaluates the controller at the current
    time (docs/fmi3.md): the same U as the FMI 2.0 controller's fmi2GetReal after fmi2SetReal,
    bit for bit (the same model code), and another U than before the Set."""
    fmi3 = made("controller-em")
    fmi3.initialize()
    fmi2 = fmi2_fmus["controller"].instantiate("fmi2")
    try:
        fmi2.initialize()
        measurements = [(-0.05 * k, 0.02 * k, 0.01 * k) for k in range(1, 6)]
        for y in measurements:
            assert fmi3.enter_event_mode() == OK
            before = fmi3.get("U")
            assert fmi3.set(q=list(y), qd=[0.1, 0.0, -0.1], I=[0.2, 0.1, 0.0]) == OK
            u3 = fmi3.get("U", "xi")
            status, flags, _ = fmi3.update_discrete_states()
            assert status == OK and flags == [False] * 5  # nothing to update, no next event
            assert fmi3.enter_step_mode() == OK
            names = [f"{b}[{i}]" for b in ("q", "qd", "I") for i in JOINTS]
            assert fmi2.set_reals(names, list(y) + [0.1, 0.0, -0.1] + [0.2, 0.1, 0.0]) == fmi2_raw.OK
            u2 = fmi2.get(*[f"U[{i}]" for i in JOINTS], *[f"xi[{i}]" for i in JOINTS])
            assert u3 == u2
            assert u3[:3] != before
            assert fmi3.step(H) == OK and fmi2.step(H) == fmi2_raw.OK
    finally:
        fmi2.free()


# ---- 14. steps with a wrong communication point or step size; experiment times ------------------------

def step_cases():
    t = 3 * H
    return [
        ("point-1e-6-ahead", t + 1e-6, H, "currentCommunicationPoint"),
        ("point-1e-6-behind", t - 1e-6, H, "currentCommunicationPoint"),
        ("point-restart-at-0", 0.0, H, "currentCommunicationPoint = 0 is not the instance's time"),
        ("point-NaN", math.nan, H, "currentCommunicationPoint = NaN"),
        ("point-inf", math.inf, H, "currentCommunicationPoint = inf"),
        ("h-0", t, 0.0, "communicationStepSize = 0 must be finite and > 0"),
        ("h--0", t, -0.0, "communicationStepSize = -0 must be finite and > 0"),
        ("h-negative", t, -H, "must be finite and > 0"),
        ("h-NaN", t, math.nan, "communicationStepSize = NaN"),
        ("h-inf", t, math.inf, "communicationStepSize = inf"),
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
    refused_and_recovered(inst, lambda: inst.do_step(point, h).status, "fmi3DoStep:", needle)
    assert inst.last_step is not None


EXPERIMENT_CASES = [("start-NaN", math.nan, None, "startTime = NaN must be finite"),
                    ("start-inf", math.inf, None, "startTime = inf must be finite"),
                    ("stop-NaN", 0.0, math.nan, "stopTime = NaN must be finite"),
                    ("stop-before-start", 1.0, 0.5, "stopTime = 0.5 is before startTime = 1")]


@pytest.mark.parametrize("case", EXPERIMENT_CASES, ids=[c[0] for c in EXPERIMENT_CASES])
@pytest.mark.parametrize("key", ["plant", "controller"])
def test_enter_initialization_mode_with_bad_times_is_refused(made, key, case):
    _, start, stop, needle = case
    inst = made(key)
    refused_and_recovered(inst, lambda: inst.fmu.fmi3EnterInitializationMode(
        inst.c, False, 0.0, start, stop is not None, 0.0 if stop is None else stop),
        f"fmi3EnterInitializationMode: {needle}")


# ---- 15. corrupted, truncated, foreign and FMI 2.0 serialized states ----------------------------------------

def corrupt(blob: bytes, other_blob: bytes, fmi2_blob: bytes, token: str):
    version, _, payload = split_blob(blob)

    def flip(i):
        b = bytearray(blob)
        b[i] ^= 0x5A
        return bytes(b)

    def with_payload(path, value):
        d = json.loads(payload)
        node = d
        for k in path[:-1]:
            node = node[k]
        node[path[-1]] = value
        return fmi3_blob(version, token, json.dumps(d).encode())

    data = json.loads(payload)
    model_param = ("model", "params", "m2") if "m2" in data["model"].get("params", {}) \
        else ("model", "params", "nn_width")
    f2_version, f2_guid, f2_payload = split_blob(fmi2_blob)
    return [
        ("magic", flip(0), "bad magic"),
        ("version-byte", flip(8), "corrupt: CRC-32"),
        ("length-field", flip(13), "declares"),
        ("token-byte", flip(30), "corrupt: CRC-32"),
        ("payload-middle", flip(len(blob) // 2), "corrupt: CRC-32"),
        ("checksum", flip(len(blob) - 1), "corrupt: CRC-32"),
        ("empty", b"", "truncated: 0 bytes"),
        ("truncated-to-10", blob[:10], "truncated: 10 bytes"),
        ("truncated-to-half", blob[:len(blob) // 2], "truncated or padded"),
        ("truncated-by-one", blob[:-1], "truncated or padded"),
        ("padded-by-one", blob + b"\0", "truncated or padded"),
        ("garbage", bytes((i * 37 + 11) % 256 for i in range(len(blob))), "bad magic"),
        ("other-FMU", other_blob, "belongs to the FMU with instantiation token"),
        ("other-version", fmi3_blob(version + 1, token, payload), "format version 2"),
        ("FMI-2.0-blob-of-this-unit", fmi2_blob, "was written by an FMI 2.0 FMU; this FMU is FMI 3.0"),
        ("FMI-2.0-payload-in-an-FMI-3.0-blob", fmi3_blob(f2_version, f2_guid, f2_payload),
         "belongs to the FMU with instantiation token"),
        ("FMI-2.0-magic-on-this-blob", fmi3_blob(version, token, payload, magic=b"FMI2RSST"),
         "was written by an FMI 2.0 FMU"),
        ("valid-CRC-bad-json", fmi3_blob(version, token, payload[:-1]), "does not decode"),
        ("valid-CRC-infinite-time", with_payload(("time",), math.inf), "does not decode"),
        ("valid-CRC-rule-broken", with_payload(model_param, -1.0), "which must be > 0"),
        ("valid-CRC-state-Fatal", with_payload(("state",), "Fatal"), "in state Fatal"),
        ("valid-CRC-state-StartAndEnd", with_payload(("state",), "StartAndEnd"), "in state StartAndEnd"),
        ("valid-CRC-unknown-state", with_payload(("state",), "Error"), "does not decode"),
    ]


CORRUPT_IDS = [c[0] for c in corrupt(fmi3_blob(1, "t", b'{"model": {"params": {}}}'), b"",
                                     fmi3_blob(1, "g", b"{}", magic=b"FMI2RSST"), "t")]


@pytest.mark.parametrize("index", range(len(CORRUPT_IDS)), ids=CORRUPT_IDS)
@pytest.mark.parametrize("key", ["plant", "controller"])
def test_corrupt_truncated_foreign_or_fmi2_serialized_state_is_refused_and_nothing_changes(made, fmi2_fmus, key, index):
    inst = made(key)
    other = made("controller" if key == "plant" else "plant")
    drive(inst, "StepMode")
    drive(other, "StepMode")
    fmi2 = fmi2_fmus[key].instantiate("fmi2")
    try:
        fmi2.initialize()
        assert fmi2.step(H) == fmi2_raw.OK
        fmi2_blob = fmi2.serialize(fmi2.get_state())
    finally:
        fmi2.free()
    existing = inst.get_state()
    blob = inst.serialize(existing)
    other_state = other.get_state()
    what, bad, needle = corrupt(blob, other.serialize(other_state), fmi2_blob, inst.fmu.token)[index]
    assert inst.step(H) == OK
    fresh = C.c_void_p()
    refused_and_recovered(inst, lambda: inst.deserialize(bad, fresh), "fmi3DeserializeFMUState:", needle)
    assert fresh.value is None, "a refused fmi3DeserializeFMUState wrote the state"
    slot = C.c_void_p(existing)
    refused_and_recovered(inst, lambda: inst.deserialize(bad, slot), "fmi3DeserializeFMUState:", needle)
    assert slot.value == existing and inst.serialize(existing) == blob, "a refused deserialize changed a state"


FORGED_STATES = [("plant", "EventMode"), ("plant", "ConfigurationMode"), ("plant", "IntermediateUpdateMode"),
                 ("plant", "ReconfigurationMode"), ("controller", "ConfigurationMode"),
                 ("controller", "IntermediateUpdateMode"), ("controller", "ReconfigurationMode")]


@pytest.mark.parametrize("key,state", FORGED_STATES, ids=[f"{k}-{s}" for k, s in FORGED_STATES])
def test_serialized_state_in_a_state_this_instance_never_enters_is_refused(made, key, state):
    """A blob forged into a mode these FMUs never enter (no structural parameters, clocks or
    intermediate updates), or into Event Mode for an instance without it, is refused."""
    inst = made(key)
    drive(inst, "StepMode")
    version, token, payload = split_blob(inst.serialize(inst.get_state()))
    forged = json.loads(payload)
    forged["state"] = state
    slot = C.c_void_p()
    inst.clear_log()
    status = inst.deserialize(fmi3_blob(version, token, json.dumps(forged).encode()), slot)
    assert status == ERROR and inst.logged("fmi3DeserializeFMUState:", state), inst.dump()


def test_fmi3_state_blob_is_refused_by_the_fmi2_unit(made, fmi2_fmus):
    """The reverse direction: an FMI 2.0 instance refuses an FMI 3.0 blob of the same unit."""
    inst = made("plant")
    drive(inst, "StepMode")
    blob = inst.serialize(inst.get_state())
    fmi2 = fmi2_fmus["plant"].instantiate("fmi2")
    try:
        fmi2.initialize()
        fmi2.clear_log()
        slot = C.c_void_p()
        assert fmi2.deserialize(blob, slot) == fmi2_raw.ERROR and slot.value is None
        assert fmi2.logged("fmi2DeSerializeFMUstate:", "was written by an FMI 3.0 FMU; this FMU is FMI 2.0"), fmi2.dump()
    finally:
        fmi2.free()


def test_fmu_state_round_trips_bit_for_bit_across_instances(made):
    """A serialized state of one instance, deserialized into another of the same FMU and set there,
    continues exactly as the first one does."""
    a, b = made("plant"), made("plant")
    a.initialize()
    b.initialize()
    assert a.set(U=[1.0, -2.0, 0.5]) == OK
    for _ in range(50):
        assert a.step(H) == OK
    blob = a.serialize(a.get_state())
    slot = C.c_void_p()
    assert b.deserialize(blob, slot) == OK and b.set_state(slot.value) == OK
    b.time = a.time
    for _ in range(50):
        assert a.step(H) == OK and b.step(H) == OK
    assert [x.hex() for x in a.float64_values()] == [x.hex() for x in b.float64_values()]


# ---- 16. every fmi3Error leads to Terminated; SetFMUState and Reset bring it back --------------------------

ERROR_KINDS = {
    "illegal-call": lambda i: i.fmu.fmi3EnterInitializationMode(i.c, False, 0.0, 0.0, False, 0.0),
    "NULL-argument": lambda i: i.fmu.fmi3GetFMUState(i.c, None),
    "unknown-value-reference": lambda i: i.get_float64([i.fmu.unknown_vr()])[0],
    "NaN-input": lambda i: i.set(**{i.fmu.of("Float64", "input")[0].name: [math.nan] * 3}),
    "bad-step": lambda i: i.do_step(i.time + 1.0, H).status,
    "failed-computation": lambda i: (i.set(**({"U": [0.0, 1e6, 0.0]} if i.fmu.model_identifier == "fmu_plant"
                                              else {"q": [0.0, 5.0, 0.0]})), i.step(1.0 if i.fmu.model_identifier
                                                                                     == "fmu_plant" else H))[1],
}
ALLOWED_IN_TERMINATED = sorted(n for n in INSTANCE_FUNCTIONS if "Terminated" in TABLE[n])


@pytest.mark.parametrize("kind", ERROR_KINDS)
@pytest.mark.parametrize("key", ["plant", "controller"])
def test_every_fmi3_error_terminates_keeps_the_last_good_outputs_and_the_run_resumes_bit_equal(made, key, kind):
    reference, inst = made(key), made(key)
    for unit in (reference, inst):
        unit.initialize()
        for k in range(20):
            assert unit.set(**{unit.fmu.of("Float64", "input")[0].name: [1e-3 * k] * 3}) == OK
            assert unit.step(H) == OK
    good = inst.outputs()
    saved = inst.get_state()
    inst.clear_log()
    assert ERROR_KINDS[kind](inst) == ERROR
    assert inst.reported_state() == TERMINATED_BY_ERROR
    assert inst.logged(TERMINATED_ADVICE), inst.dump()
    assert inst.outputs() == good, "Terminated after an fmi3Error must keep the last good outputs"
    # In Terminated the table allows Get*, FMU states, SetDebugLogging, Reset, FreeInstance: no
    # fmi3Set*, no step.
    assert "fmi3DoStep" not in ALLOWED_IN_TERMINATED and "fmi3SetFloat64" not in ALLOWED_IN_TERMINATED
    assert inst.fmu.fmi3SetDebugLogging(inst.c, False, 0, None) == OK
    assert inst.set(**{inst.fmu.of("Float64", "input")[0].name: [0.0] * 3}) == ERROR
    assert inst.logged("fmi3SetFloat64: illegal call in state Terminated", "an fmi3Error terminated the run")
    assert inst.set_state(saved) == OK and inst.reported_state() == "StepMode"
    inst.time = reference.time
    for k in range(20):
        for unit in (reference, inst):
            assert unit.set(**{unit.fmu.of("Float64", "input")[0].name: [2e-3 * k] * 3}) == OK
            assert unit.step(H) == OK
    assert [x.hex() for x in inst.float64_values()] == [x.hex() for x in reference.float64_values()]
    # and fmi3Reset brings it back too
    assert ERROR_KINDS["illegal-call"](inst) == ERROR and inst.reported_state() == TERMINATED_BY_ERROR
    assert inst.reset() == OK and inst.reported_state() == "Instantiated"
    carry_on(inst, "Instantiated")


def test_terminate_then_terminated_outputs_stay_readable(made):
    """A normal fmi3Terminate (not an error): outputs are readable there, the FMU states work."""
    inst = made("controller")
    drive(inst, "StepMode")
    outputs = inst.outputs()
    assert inst.terminate() == OK and inst.reported_state() == "Terminated"
    assert inst.outputs() == outputs
    state = inst.get_state()
    assert inst.set_state(state) == OK and inst.reported_state() == "Terminated"


# ---- 17. Reset: mid-run and in every state, then bit-equal to a fresh instance ------------------------------

def closed_loop(plant: Instance, ctrl: Instance, h: float, steps: int, record: bool = False):
    """docs/fmi3.md's closed loop with Event Mode: read the plant's q, qd, I; fmi3EnterEventMode on
    the controller (at t_0 it is already there); set its inputs, read U, update, fmi3EnterStepMode;
    set the plant's U; step both. Returns the trace of every Float64 of both after each step."""
    trace = []
    for k in range(steps):
        y = {n: plant.get(n) for n in ("q", "qd", "I")}
        if k > 0:
            assert ctrl.enter_event_mode() == OK, ctrl.dump()
        assert ctrl.set(**y) == OK
        u = ctrl.get("U")
        assert ctrl.update_discrete_states()[0] == OK and ctrl.enter_step_mode() == OK
        assert plant.set(U=u) == OK
        assert plant.step(h) == OK, plant.dump()
        assert ctrl.step(h) == OK, ctrl.dump()
        if record:
            trace.append([x.hex() for x in plant.float64_values() + ctrl.float64_values()])
    return trace


def start_loop(plant: Instance, ctrl: Instance) -> None:
    assert plant.enter() == OK and plant.exit() == OK
    assert ctrl.enter() == OK and ctrl.exit() == OK  # the controller waits in Event Mode


def test_reset_mid_run_then_a_fresh_closed_loop_is_bit_equal_to_new_instances(made):
    steps = 300
    fresh_plant, fresh_ctrl = made("plant"), made("controller-em")
    start_loop(fresh_plant, fresh_ctrl)
    expected = closed_loop(fresh_plant, fresh_ctrl, H, steps, record=True)

    plant, ctrl = made("plant"), made("controller-em")
    assert plant.enter() == OK and plant.set(q0=[-1.0, 0.8, -0.6], m3=0.3) == OK and plant.exit() == OK
    assert ctrl.enter() == OK and ctrl.exit() == OK
    assert ctrl.set(k1=[7.0, 3.0, 3.0], Gamma1=3.0) == OK  # tunable, in Event Mode
    closed_loop(plant, ctrl, H, steps // 2)
    for inst in (plant, ctrl):
        inst.get_state()  # FMU states outstanding across the Reset
        assert inst.reset() == OK and inst.reported_state() == "Instantiated"
    start_loop(plant, ctrl)
    again = closed_loop(plant, ctrl, H, steps, record=True)
    assert again == expected, "the run after fmi3Reset differs from new instances' run"


RESET_STATES = [(unit, state) for unit, states in REACHABLE.items() for state in states]


@pytest.mark.parametrize("unit,state", RESET_STATES, ids=[f"{u}-{s}" for u, s in RESET_STATES])
def test_reset_in_every_state_then_a_run_is_bit_equal_to_a_new_instance(made, unit, state):
    def run(inst):
        trace = []
        name = inst.fmu.of("Float64", "input")[0].name
        for k in range(20):
            assert inst.set(**{name: [1e-3 * k, -1e-3 * k, 0.5e-3 * k]}) == OK
            assert inst.step(H) == OK, inst.dump()
            trace.append([x.hex() for x in inst.float64_values()])
        return trace

    new = made(unit)
    new.initialize()
    expected = run(new)
    inst = made(unit, logging_on=True)
    drive(inst, state)
    inst.clear_log()
    assert inst.reset() == OK
    assert inst.logged("fmi3Reset: back to the start values, state Instantiated", status=OK), inst.dump()
    assert inst.reported_state() == "Instantiated"
    inst.initialize()
    assert run(inst) == expected


# ---- 18. FreeInstance in every state ---------------------------------------------------------------------

@pytest.mark.parametrize("with_states", [False, True], ids=["no-FMU-states", "FMU-states-outstanding"])
@pytest.mark.parametrize("unit,state", RESET_STATES, ids=[f"{u}-{s}" for u, s in RESET_STATES])
def test_free_instance_in_every_state(fmus, unit, state, with_states):
    key, event_mode = UNITS[unit]
    fmu = fmus[key]
    inst = fmu.instantiate("freed", logging_on=True, event_mode=event_mode)
    drive(inst, state)
    if with_states:
        kept = inst.get_state()
        blob = inst.serialize(kept)
        for _ in range(3):
            inst.get_state()
        assert inst.deserialize(blob, C.c_void_p()) == OK
    environment = inst.environment
    mark = len(fmu.records)
    fmu.fmi3FreeInstance(inst.c)
    assert any(r.environment == environment and r.text.endswith("fmi3FreeInstance: instance freed")
               for r in fmu.records[mark:])
    assert call(fmu, inst.c, "fmi3Reset") == ERROR  # the freed handle is dead
    inst.c = None
    again = fmu.instantiate("after")
    again.initialize()
    assert again.step(H) == OK
    again.assert_float64_finite()
    again.free()


# ---- 19. logging rules -----------------------------------------------------------------------------------

@pytest.mark.parametrize("key", ["plant", "controller"])
def test_errors_are_logged_with_logging_off_and_nothing_else_is(made, key):
    inst = made(key, logging_on=False)
    drive(inst, "StepMode")
    assert inst.step(H) == OK
    assert inst.log == [], "a message with logging off"
    assert inst.do_step(0.0, H).status == ERROR
    assert [r.status for r in inst.log] == [ERROR] and inst.log[0].category == "logStatusError"


@pytest.mark.parametrize("key", ["plant", "controller"])
def test_a_hash_in_a_message_is_doubled(fmus, key):
    """FMI 3.0 reserves '#' (#vr# names a variable): the instance name 'arm#1' goes out as 'arm##1'."""
    fmu = fmus[key]
    inst = fmu.instantiate("arm#1")
    try:
        assert inst.do_step(0.0, H).status == ERROR
        assert inst.log and all(r.message.startswith("[arm##1] ") for r in inst.log), [r.message for r in inst.log]
        assert inst.log[0].text.startswith("[arm#1] fmi3DoStep: illegal call in state Instantiated")
        assert not any(r.lone_hash for r in inst.log)
    finally:
        inst.free()


LOGGING_CASES = [("unknown", [b"logNothing"], 'unknown log category "logNothing"'),
                 ("empty-name", [b""], 'unknown log category ""'),
                 ("known-then-unknown", [b"logAll", b"logEvent"], 'unknown log category "logEvent"')]


@pytest.mark.parametrize("case", LOGGING_CASES, ids=[c[0] for c in LOGGING_CASES])
@pytest.mark.parametrize("key", ["plant", "controller"])
def test_unknown_log_category_is_refused_and_nothing_switches(made, key, case):
    _, names, needle = case
    inst = made(key)
    drive(inst, "StepMode")
    categories = (C.c_char_p * len(names))(*names)
    refused_and_recovered(inst, lambda: inst.fmu.fmi3SetDebugLogging(inst.c, True, len(names), categories),
                          "fmi3SetDebugLogging:", needle, "logStatusError, logStatusWarning, logEvents, logAll")
    inst.clear_log()
    assert inst.step(H) == OK
    assert inst.log == [], "a refused fmi3SetDebugLogging switched a category on"


@pytest.mark.parametrize("key", ["plant", "controller"])
def test_debug_logging_switches_only_the_listed_categories(made, key):
    inst = made(key)
    drive(inst, "StepMode")
    assert inst.fmu.fmi3SetDebugLogging(inst.c, True, 1, (C.c_char_p * 1)(b"logEvents")) == OK
    inst.clear_log()
    assert inst.step(H) == OK and inst.terminate() == OK
    assert [r.category for r in inst.log] == ["logEvents"] and "fmi3Terminate: terminated at t = " in inst.log[0].text
    assert inst.fmu.fmi3SetDebugLogging(inst.c, True, 0, None) == OK  # every category
    inst.clear_log()
    assert inst.reset() == OK
    assert {r.category for r in inst.log} == {"logEvents", "logAll"}
