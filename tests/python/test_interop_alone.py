"""``fmpy.simulate_fmu`` on each FMU alone over 0.1 s (h = 1e-4), and like for like with our driver.

fmpy's co-simulation loop: apply the inputs at t_k, fmi2DoStep(t_k, t_{k+1} - t_k) with
t_k = k h, record the outputs after the step at t_{k+1}; it passes stopTime to
fmi2SetupExperiment. Alone:

* the plant with U = 0 is open-loop unstable (docs/interface.md) but well-behaved over 0.1 s;
* the controller with zero measurements reaches joint 2's bound only at 0.41 s.

Like for like: the plant alone, fed the U our driver (Gauss-Seidel) held over each step, must
retrace the driver's q, qd, I; the controller alone, fed the plant outputs of our driver's
Jacobi run (what a Jacobi master gives it over each step), must publish the driver's U. fmpy's
step is (k+1) h - k h, within an ulp of h: tolerance as for libcosim (test_interop_masters).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import interop_tools as it

STOP, H = 0.1, 1e-4
ATOL = {"q": 1e-9, "qdot": 1e-7, "I": 1e-7, "U": 1e-6}


@pytest.fixture(scope="module")
def plant_alone(plant_fmu: Path) -> it.MasterRun:
    return it.cached(it.run_fmpy_alone, plant_fmu, STOP, H)


@pytest.fixture(scope="module")
def controller_alone(controller_fmu: Path) -> it.MasterRun:
    return it.cached(it.run_fmpy_alone, controller_fmu, STOP, H)


def test_plant_alone_runs_0_1_s(plant_alone: it.MasterRun) -> None:
    assert plant_alone.completed, plant_alone.message
    assert len(plant_alone["time"]) == int(round(STOP / H)) + 1
    for c in ("q1", "q2", "q3", "qdot1", "qdot2", "qdot3", "I1", "I2", "I3"):
        assert np.all(np.isfinite(plant_alone[c])), c
    # it starts at q0 of case 1 and moves (gravity, disturbances; U = 0)
    assert [plant_alone[f"q{i}"][0] for i in it.JOINTS] == [-1.8, 0.8, -0.6]
    assert np.max(np.abs(plant_alone["qdot2"])) > 0


def test_controller_alone_runs_0_1_s_inside_its_bounds(controller_alone: it.MasterRun) -> None:
    assert controller_alone.completed, controller_alone.message
    assert len(controller_alone["time"]) == int(round(STOP / H)) + 1
    assert it.constraints_held(controller_alone.columns) < 1.0
    assert np.all(np.abs(controller_alone["U1"]) <= 30.0) and np.all(np.abs(controller_alone["U3"]) <= 20.0)


def test_plant_alone_fed_our_drivers_voltage_retraces_it(plant_fmu: Path, controller_fmu: Path) -> None:
    ref = it.cached(it.run_driver, plant_fmu, controller_fmu, STOP, H, "gauss-seidel")
    assert ref.completed, ref.message
    inputs = {f"U[{i}]": ref[f"U{i}"] for i in it.JOINTS}
    run = it.run_fmpy_alone(plant_fmu, STOP, H, inputs=inputs, time=ref["time"])
    assert run.completed, run.message
    d = it.compare(run.columns, ref.columns, signals=[f"{c}{i}" for c in ("q", "qdot", "I") for i in it.JOINTS])
    assert d["rows"] == len(ref["time"])
    for group in ("q", "qdot", "I"):
        assert d[group] <= ATOL[group], d


def test_controller_alone_fed_our_drivers_measurements_publishes_its_voltage(plant_fmu: Path,
                                                                             controller_fmu: Path) -> None:
    ref = it.cached(it.run_driver, plant_fmu, controller_fmu, STOP, H, "jacobi")
    assert ref.completed, ref.message
    inputs = {f"{v}[{i}]": ref[f"{c}{i}"] for v, c in (("q", "q"), ("qd", "qdot"), ("I", "I")) for i in it.JOINTS}
    run = it.run_fmpy_alone(controller_fmu, STOP, H, inputs=inputs, time=ref["time"])
    assert run.completed, run.message
    d = it.compare(run.columns, ref.columns, signals=["U1", "U2", "U3"])
    assert d["rows"] == len(ref["time"])
    assert d["U"] <= ATOL["U"], d
    ia, ib = it.on_common_times(run.columns, ref.columns)
    for i in it.JOINTS:
        assert np.max(np.abs(run[f"xi{i}"][ia] - ref[f"xi{i}"][ib])) <= 1e-9
