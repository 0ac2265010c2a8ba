"""Case 1 (10 s, h = 1e-4, every default) with the FMI 3.0 FMUs: the closed loop of docs/fmi3.md
on fmpy's FMI 3 API, and what the project's other masters (requirements-interop.txt) do with
FMI 3.0 FMUs (docs/masters.md, "FMI 3.0").

The closed loop on fmpy's FMI 3 API (fmpy.fmi3.FMU3Slave, an FMI 3 binding independent of ours),
in the two exchanges docs/fmi3.md gives:

* with Event Mode (the controller instantiated with eventModeUsed = true): at each t_k read the
  plant's q, qd, I; fmi3EnterEventMode on the controller (at t_0 it is there already); set its
  inputs, read U; fmi3UpdateDiscreteStates; fmi3EnterStepMode; set the plant's U; step both.
  That is our FMI 2 driver's Gauss-Seidel loop;
* Step Mode only: the exchange at t_0 in Initialization Mode (where a Get after a Set evaluates),
  then step both, read every output, then set every input (a Get after a Set is not allowed in
  Step Mode). That is the driver's ``--ordering jacobi``.

Each is compared with the FMI 2.0 driver run of the same ordering **bit for bit**: the same
model code on the same engine, the same time arguments (t_k = k h, h) and the same exchange give
the same floating-point operations, so any difference is a bug.

The other masters, measured (the tests pin what each does, so that docs/masters.md stays true):

* libcosim (libcosimpy 0.0.6, libcosim 0.11.2) reads FMI 1.0 and 2.0 only: loading an FMI 3 FMU
  fails with "Unsupported feature: Unsupported FMI version";
* Ecos (ecospy 0.7.2) loads FMI 3 FMUs but treats every variable as a scalar: it calls
  fmi3GetFloat64/fmi3SetFloat64 with nValues = 1 for an array of 3, which the FMUs refuse (every
  fmi3Error ends their run), cannot name an element (`plant::q[1]` is "No such real property"),
  and, honouring no status (as with FMI 2), runs to the stop time and reports success with zeros;
* the fmu-manipulation-toolbox container (2.0) as an FMI 3 container (`-fmi 3`) embeds FMI 3
  FMUs with arrays and drives the controller's Event Mode. Its initialization sets the plant's U
  and reads the plant's outputs again in Step Mode, a Get after a Set that FMI 3.0 section 4.2.1
  tells masters not to make; the plant accepts it because its outputs have no direct
  feedthrough (docs/fmi3.md), and the container's closed loop is our FMI 2 driver's
  ``--ordering jacobi`` run bit for bit (it steps both FMUs, then exchanges, with t_k = k h and
  h as our driver). As an FMI 2 container (`-fmi 2`) it passes an array to fmi3GetFloat64 as one
  value (nValues = 1), which the plant refuses, and the container's fmi2GetReal fails.
"""

from __future__ import annotations

import ctypes as C
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import interop_tools as it

STOP, H = 10.0, 1e-4
SHORT = 0.01  # the failing masters need only a few steps to show what they do


def _need(module: str) -> None:
    try:
        __import__(module)
    except Exception as e:  # installed by `bash scripts/setup.sh test` (requirements-interop.txt)
        pytest.fail(f"{module} cannot be imported ({type(e).__name__}: {e}); run `bash scripts/setup.sh test`, "
                    f"which installs requirements-interop.txt (and libtbb12 for ecospy)")


# ---- the closed loop of docs/fmi3.md on fmpy's FMI 3 API --------------------------------------------

def _slave(fmu: Path, name: str, event_mode: bool):
    from fmpy import extract, read_model_description
    from fmpy.fmi3 import FMU3Slave

    md = read_model_description(str(fmu))
    slave = FMU3Slave(guid=md.guid, unzipDirectory=extract(str(fmu)), modelIdentifier=md.coSimulation.modelIdentifier,
                      instanceName=name)
    slave.instantiate(eventModeUsed=event_mode)
    return slave, {v.name: v.valueReference for v in md.modelVariables}


def run_fmi3_loop(plant_fmu: Path, controller_fmu: Path, event_mode: bool, stop: float = STOP,
                  h: float = H) -> dict[str, np.ndarray]:
    """Case 1 with the FMI 3 FMUs, rows as our driver records them: at t_k the plant's q, qd, I
    and the controller's U, xi in use over [t_k, t_k+1]; the last row at the stop time."""
    plant, pvr = _slave(plant_fmu, "plant", False)
    ctrl, cvr = _slave(controller_fmu, "controller", event_mode)

    def refs(table, names):
        return (C.c_uint32 * len(names))(*(table[n] for n in names))

    y_out, y_in = refs(pvr, ["q", "qd", "I"]), refs(cvr, ["q", "qd", "I"])
    u_out, u_in = refs(cvr, ["U", "xi"]), refs(pvr, ["U"])
    y, u = (C.c_double * 9)(), (C.c_double * 6)()
    flags = [C.c_bool() for _ in range(3)]
    last = C.c_double()
    step_out = [C.byref(f) for f in flags] + [C.byref(last)]
    n = int(round(stop / h))
    rows = np.empty((n + 1, 16))

    def exchange_in_event_mode(k: int) -> None:
        plant.fmi3GetFloat64(plant.component, y_out, 3, y, 9)
        if k > 0:
            ctrl.enterEventMode()
        ctrl.fmi3SetFloat64(ctrl.component, y_in, 3, y, 9)
        ctrl.fmi3GetFloat64(ctrl.component, u_out, 2, u, 6)
        ctrl.updateDiscreteStates()
        ctrl.enterStepMode()

    try:
        for unit in (plant, ctrl):
            unit.enterInitializationMode(startTime=0.0, stopTime=stop)
        if not event_mode:  # the consistent exchange at t_0, in Initialization Mode
            plant.fmi3GetFloat64(plant.component, y_out, 3, y, 9)
            ctrl.fmi3SetFloat64(ctrl.component, y_in, 3, y, 9)
            ctrl.fmi3GetFloat64(ctrl.component, u_out, 2, u, 6)
            plant.fmi3SetFloat64(plant.component, u_in, 1, u, 3)
        for unit in (plant, ctrl):
            unit.exitInitializationMode()
        for k in range(n):
            t = k * h
            if event_mode:
                exchange_in_event_mode(k)
                plant.fmi3SetFloat64(plant.component, u_in, 1, u, 3)
            rows[k, 0], rows[k, 1:10], rows[k, 10:] = t, y, u
            ctrl.fmi3DoStep(ctrl.component, t, h, False, *step_out)
            plant.fmi3DoStep(plant.component, t, h, False, *step_out)
            if not event_mode:  # read everything, then set
                plant.fmi3GetFloat64(plant.component, y_out, 3, y, 9)
                ctrl.fmi3GetFloat64(ctrl.component, u_out, 2, u, 6)
                ctrl.fmi3SetFloat64(ctrl.component, y_in, 3, y, 9)
                plant.fmi3SetFloat64(plant.component, u_in, 1, u, 3)
        if event_mode:
            exchange_in_event_mode(n)
        rows[n, 0], rows[n, 1:10], rows[n, 10:] = n * h if n * h == stop else stop, y, u
    finally:
        for unit in (plant, ctrl):
            unit.freeInstance()
    names = ["time", *(f"{c}{i}" for c in ("q", "qdot", "I") for i in it.JOINTS),
             *(f"{c}{i}" for c in ("U", "xi") for i in it.JOINTS)]
    return {name: rows[:, j] for j, name in enumerate(names)}


@pytest.fixture(scope="module")
def fmi3_gauss_seidel(plant_fmu3: Path, controller_fmu3: Path) -> dict[str, np.ndarray]:
    return run_fmi3_loop(plant_fmu3, controller_fmu3, event_mode=True)


@pytest.fixture(scope="module")
def fmi3_jacobi(plant_fmu3: Path, controller_fmu3: Path) -> dict[str, np.ndarray]:
    return run_fmi3_loop(plant_fmu3, controller_fmu3, event_mode=False)


@pytest.mark.parametrize("ordering", ["gauss-seidel", "jacobi"])
def test_fmi3_closed_loop_is_the_fmi2_closed_loop_bit_for_bit(request, plant_fmu: Path, controller_fmu: Path,
                                                               ordering: str) -> None:
    fmi3 = request.getfixturevalue("fmi3_gauss_seidel" if ordering == "gauss-seidel" else "fmi3_jacobi")
    fmi2 = it.cached(it.run_driver, plant_fmu, controller_fmu, STOP, H, ordering)
    assert fmi2.completed, fmi2.message
    assert len(fmi2["time"]) == len(fmi3["time"]) == int(round(STOP / H)) + 1
    for column, values in fmi3.items():
        assert np.array_equal(values, fmi2[column]), \
            f"{column}: largest difference {np.max(np.abs(values - fmi2[column])):.3g} ({ordering})"
    assert it.constraints_held(fmi3) < 1.0


# ---- libcosim: FMI 1.0 and 2.0 only ------------------------------------------------------------------

def test_libcosim_does_not_load_fmi3_fmus(plant_fmu3: Path) -> None:
    """libcosimpy's CosimLocalSlave of an FMI 3 FMU is a failed load (adding it to an execution
    then crashes libcosimpy 0.0.6, which does not check: not done here)."""
    _need("libcosimpy")
    from libcosimpy._internal import get_last_error_message
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimSlave import CosimLocalSlave

    log_output_level(CosimLogLevel.ERROR)
    slave = CosimLocalSlave(fmu_path=str(plant_fmu3), instance_name="plant")
    message = get_last_error_message()
    assert "Unsupported FMI version" in message, message
    assert not slave.ptr(), "cosim_local_slave_create returned a slave"  # a NULL POINTER is false


# ---- Ecos: loads FMI 3, but every variable as a scalar ---------------------------------------------------

ECOS_CHILD = """
import json, sys
from ctypes import byref, c_double
from ecospy import EcosLib, EcosSimulation, EcosSimulationStructure
from ecospy.lib import dll
plant, ctrl, stop = sys.argv[1], sys.argv[2], float(sys.argv[3])
EcosLib.set_log_level("debug")
ss = EcosSimulationStructure()
ss.add_model("plant", plant)
ss.add_model("controller", ctrl)
element = None
try:
    ss.make_real_connection("plant::q[1]", "controller::q[1]")
    EcosSimulation(structure=ss, step_size=1e-4)
except Exception as e:
    element = str(e)
ss.free()
ss = EcosSimulationStructure()
ss.add_model("plant", plant)
ss.add_model("controller", ctrl)
for n in ("q", "qd", "I"):
    ss.make_real_connection(f"plant::{n}", f"controller::{n}")
ss.make_real_connection("controller::U", "plant::U")
sim = EcosSimulation(structure=ss, step_size=1e-4)
sim.init()
sim.step(int(round(stop / 1e-4)))
t = sim.get_time()
v = c_double()
got = dll.ecos_simulation_get_real(sim.sim, b"plant::q", byref(v))
sim.terminate()
print("RESULT " + json.dumps({"element": element, "time": t, "got": bool(got), "plant_q": v.value}), flush=True)
"""


@pytest.fixture(scope="module")
def ecos_fmi3(plant_fmu3: Path, controller_fmu3: Path, tmp_path_factory) -> dict:
    _need("ecospy")
    work = tmp_path_factory.mktemp("ecos_fmi3")
    p = subprocess.run([sys.executable, "-c", ECOS_CHILD, str(plant_fmu3), str(controller_fmu3), repr(SHORT)],
                       capture_output=True, text=True, timeout=300, cwd=work)
    lines = [ln for ln in p.stdout.splitlines() if ln.startswith("RESULT ")]
    assert lines, f"the Ecos child failed ({p.returncode}):\n{p.stdout[-2000:]}\n{p.stderr[-2000:]}"
    return json.loads(lines[-1][7:]) | {"log": p.stdout + p.stderr}


def test_ecos_loads_fmi3_but_cannot_name_an_array_element(ecos_fmi3: dict) -> None:
    assert "Loading FMI version 3" in ecos_fmi3["log"]
    assert ecos_fmi3["element"] is not None and "No such real property: plant::q[1]" in ecos_fmi3["element"]


def test_ecos_passes_arrays_as_scalars_the_fmus_refuse_and_ecos_reports_success_with_zeros(ecos_fmi3: dict) -> None:
    log = ecos_fmi3["log"]
    assert "fmi3GetFloat64: nValues = 1, but the 1 value references name 3 values" in log
    assert "fmi3DoStep: illegal call in state Terminated" in log  # the FMUs' runs ended at the first refusal
    assert ecos_fmi3["time"] == pytest.approx(SHORT)  # ... and Ecos stepped on to the stop time
    assert ecos_fmi3["got"] and ecos_fmi3["plant_q"] == 0.0  # not q0 = -1.8: the refused value never arrived


# ---- fmu-manipulation-toolbox's container --------------------------------------------------------------

CONTAINER_STOP = 1.0  # 10^4 steps: long enough for any ordering difference to show (4.9e-2 in q at 2 s)

CONTAINER_CHILD = """
import sys, fmpy, numpy as np
try:
    res = fmpy.simulate_fmu(sys.argv[1], stop_time=float(sys.argv[2]), output_interval=float(sys.argv[3]),
                            debug_logging=True, output=["plant_q", "controller_U"])
    np.save(sys.argv[4], res)
    print("RESULT completed", flush=True)
except Exception as e:
    print(f"RESULT {type(e).__name__}: {e}", flush=True)
"""


def container_csv() -> str:
    rows = ["rule;from_fmu;from_port;to_fmu;to_port", "FMU;plant.fmu;;;", "FMU;controller.fmu;;;"]
    rows += [f"LINK;plant.fmu;{n};controller.fmu;{n}" for n in ("q", "qd", "I")]
    rows.append("LINK;controller.fmu;U;plant.fmu;U")
    rows += ["OUTPUT;plant.fmu;q;;plant_q", "OUTPUT;controller.fmu;U;;controller_U"]
    return "\n".join(rows) + "\n"


def build_fmi3_container(plant: Path, ctrl: Path, out: Path, fmi: str) -> Path:
    import shutil

    out.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(plant, out / "plant.fmu")
    shutil.copyfile(ctrl, out / "controller.fmu")
    (out / "closed_loop.csv").write_text(container_csv())
    exe = Path(sys.executable).with_name("fmucontainer")
    cmd = [str(exe) if exe.exists() else "fmucontainer", "-container", f"closed_loop.csv:{H!r}", "-fmi", fmi,
           "-fmu-directory", str(out), "-no-auto-input", "-no-auto-output", "-no-auto-link"]
    p = subprocess.run(cmd, cwd=out, capture_output=True, text=True, timeout=300)
    fmu = out / "closed_loop.fmu"
    assert p.returncode == 0 and fmu.exists(), f"{' '.join(cmd)} failed ({p.returncode}):\n{p.stdout}\n{p.stderr}"
    return fmu


def run_container_child(fmu: Path, stop: float) -> tuple[str, str, np.ndarray | None]:
    """The container in fmpy.simulate_fmu in a child process (its log goes to the child's
    stdout): the result line, the log, and the recorded q and U when it completed."""
    saved = fmu.parent / "result.npy"
    p = subprocess.run([sys.executable, "-c", CONTAINER_CHILD, str(fmu), repr(stop), repr(H), str(saved)],
                       capture_output=True, text=True, timeout=600, cwd=fmu.parent)
    lines = [ln for ln in p.stdout.splitlines() if ln.startswith("RESULT ")]
    assert lines, f"the container child failed ({p.returncode}):\n{p.stdout[-2000:]}\n{p.stderr[-2000:]}"
    result = np.load(saved) if saved.exists() else None
    return lines[-1][7:], p.stdout + p.stderr, result


def test_fmi3_container_runs_the_closed_loop_as_our_jacobi_driver_bit_for_bit(
        plant_fmu3: Path, controller_fmu3: Path, plant_fmu: Path, controller_fmu: Path, tmp_path: Path) -> None:
    _need("fmu_manipulation_toolbox")
    fmu = build_fmi3_container(plant_fmu3, controller_fmu3, tmp_path / "fmi3", "3")
    result, log, res = run_container_child(fmu, CONTAINER_STOP)
    assert result == "completed", result + log[-2000:]
    assert "[closed_loop.plant.fmu] fmi3SetFloat64 -> fmi3OK (state StepMode)" in log  # the Get after Set...
    assert "fmi3Error" not in log  # ... accepted
    assert "[closed_loop.controller.fmu] fmi3UpdateDiscreteStates -> fmi3OK (state EventMode)" in log
    assert "[closed_loop.controller.fmu] fmi3EnterStepMode -> fmi3OK (state StepMode)" in log
    ref = it.run_driver(plant_fmu, controller_fmu, CONTAINER_STOP, H, "jacobi")
    assert ref.completed, ref.message
    assert np.array_equal(res["time"], ref["time"])  # t_k = k h in both
    for name, cols in (("plant_q", ("q1", "q2", "q3")), ("controller_U", ("U1", "U2", "U3"))):
        assert np.array_equal(res[name], np.stack([ref[c] for c in cols], axis=1)), name


def test_fmi2_container_passes_an_array_as_one_value_and_fails(plant_fmu3: Path, controller_fmu3: Path,
                                                                tmp_path: Path) -> None:
    _need("fmu_manipulation_toolbox")
    fmu = build_fmi3_container(plant_fmu3, controller_fmu3, tmp_path / "fmi2", "2")
    result, log, _ = run_container_child(fmu, SHORT)
    assert result == "FMICallException: fmi2GetReal failed with status 3 (error).", result
    assert "[closed_loop.plant.fmu] fmi3GetFloat64: nValues = 1, but the 1 value references name 3 values" in log
