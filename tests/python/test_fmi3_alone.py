"""``fmpy.simulate_fmu`` on each FMI 3.0 unit alone over 0.1 s (h = 1e-4), compared with the FMI 2.0
unit given the same signals.

fmpy's FMI 3 co-simulation loop (fmpy 0.3.32, simulation.py simulateCS): apply the inputs at t_k,
fmi3DoStep(t_k, t_{k+1} - t_k) with t_k = k h, record after the step; with ``use_event_mode`` the
FMU is instantiated with eventModeUsed = true, leaves fmi3ExitInitializationMode in Event Mode
(fmi3UpdateDiscreteStates, fmi3EnterStepMode), and at every *input event* (a time that appears
twice in the input table) it enters Event Mode, applies the inputs after the event, updates,
returns to Step Mode and records once more. Its FMI 2 loop is the same without Event Mode.

What is compared, and the tolerance:

* FMI 3 against FMI 2 through the same fmpy loop, with the same signals: **bit for bit**. Both
  FMUs run the same model code on the same engine (fmu_runtime), fmpy computes the same time
  arguments for both and interpolates the same table at the same points, so every floating-point
  operation is the same.
* against our FMI 2 driver (``cosim``): ATOL, as in test_interop_alone.py: fmpy's step
  (k+1) h - k h is within an ulp of the driver's h, and that round-off stays below 1e-12 in q
  over 1000 steps; the limits allow a thousand times that.

Signals: the plant gets the U our driver's Gauss-Seidel run held over each step; the controller
gets the plant outputs of our driver's Jacobi run (what a Jacobi master gives it over each step)
and publishes that run's U. With an input event at every communication point, fmpy in Event Mode
gives the controller each new measurement at t_k before it reads U: the Gauss-Seidel exchange,
so fed the Gauss-Seidel run's measurements it publishes that run's U.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import interop_tools as it

STOP, H = 0.1, 1e-4
ATOL = {"q": 1e-9, "qdot": 1e-7, "I": 1e-7, "U": 1e-6}
ROWS = int(round(STOP / H)) + 1
MEASUREMENTS = (("q", "q"), ("qd", "qdot"), ("I", "I"))


def simulate_fmi3(fmu: Path, inputs: dict[str, np.ndarray] | None = None, time: np.ndarray | None = None,
                  use_event_mode: bool = False) -> dict[str, np.ndarray]:
    """``fmpy.simulate_fmu`` on an FMI 3 unit; the result in our driver's column names (q1 ... U3,
    xi1 ...). ``inputs`` maps an array input (q, U, ...) to its samples, shape (len(time), 3)."""
    import fmpy

    signals = None
    if inputs:
        signals = np.zeros(len(time), dtype=[("time", np.float64)] + [(n, np.float64, (3,)) for n in inputs])
        signals["time"] = time
        for n, v in inputs.items():
            signals[n] = v
    plant = it._fmu_identifier(fmu) == "fmu_plant"
    outputs = ["q", "qd", "I"] if plant else ["U", "xi"]
    with it.private_tmp():
        res = fmpy.simulate_fmu(str(fmu), stop_time=STOP, output_interval=H, input=signals, output=outputs,
                                use_event_mode=use_event_mode)
    cols = {"time": np.asarray(res["time"])}
    for name in outputs:
        column = {"qd": "qdot"}.get(name, name)
        for i in it.JOINTS:
            cols[f"{column}{i}"] = np.asarray(res[name][:, i - 1])
    return cols


def fmi2_inputs(columns: dict[str, np.ndarray], names) -> dict[str, np.ndarray]:
    """The same signals for the FMI 2 unit: one scalar input per element (q[1] ...)."""
    return {f"{v}[{i}]": columns[f"{c}{i}"] for v, c in names for i in it.JOINTS}


def fmi3_inputs(columns: dict[str, np.ndarray], names) -> dict[str, np.ndarray]:
    return {v: np.stack([columns[f"{c}{i}"] for i in it.JOINTS], axis=1) for v, c in names}


def assert_bit_equal(a: dict[str, np.ndarray], b: dict[str, np.ndarray], signals) -> None:
    assert np.array_equal(a["time"], b["time"])
    for s in signals:
        assert np.array_equal(a[s], b[s]), f"{s}: largest difference {np.max(np.abs(a[s] - b[s])):.3g}"


PLANT_COLUMNS = [f"{c}{i}" for c in ("q", "qdot", "I") for i in it.JOINTS]
CONTROLLER_COLUMNS = [f"{c}{i}" for c in ("U", "xi") for i in it.JOINTS]


@pytest.fixture(scope="module")
def driver_gs(plant_fmu: Path, controller_fmu: Path) -> it.MasterRun:
    run = it.cached(it.run_driver, plant_fmu, controller_fmu, STOP, H, "gauss-seidel")
    assert run.completed, run.message
    return run


@pytest.fixture(scope="module")
def driver_jacobi(plant_fmu: Path, controller_fmu: Path) -> it.MasterRun:
    run = it.cached(it.run_driver, plant_fmu, controller_fmu, STOP, H, "jacobi")
    assert run.completed, run.message
    return run


def test_plant_alone_runs_0_1_s_as_the_fmi2_plant_does(plant_fmu3: Path, plant_fmu: Path) -> None:
    run = simulate_fmi3(plant_fmu3)
    assert len(run["time"]) == ROWS
    assert [run[f"q{i}"][0] for i in it.JOINTS] == [-1.8, 0.8, -0.6]  # q0 of case 1
    for c in PLANT_COLUMNS:
        assert np.all(np.isfinite(run[c])), c
    assert np.max(np.abs(run["qdot2"])) > 0  # gravity, disturbances; U = 0
    fmi2 = it.cached(it.run_fmpy_alone, plant_fmu, STOP, H)
    assert fmi2.completed, fmi2.message
    assert_bit_equal(run, fmi2.columns, PLANT_COLUMNS)


def test_plant_alone_fed_the_fmi2_drivers_voltage_retraces_it(plant_fmu3: Path, plant_fmu: Path, driver_gs) -> None:
    run = simulate_fmi3(plant_fmu3, fmi3_inputs(driver_gs.columns, [("U", "U")]), driver_gs["time"])
    fmi2 = it.run_fmpy_alone(plant_fmu, STOP, H, inputs=fmi2_inputs(driver_gs.columns, [("U", "U")]),
                             time=driver_gs["time"])
    assert fmi2.completed, fmi2.message
    assert_bit_equal(run, fmi2.columns, PLANT_COLUMNS)
    d = it.compare(run, driver_gs.columns, signals=PLANT_COLUMNS)
    assert d["rows"] == ROWS
    for group in ("q", "qdot", "I"):
        assert d[group] <= ATOL[group], d


@pytest.mark.parametrize("use_event_mode", [False, True], ids=["step-mode-only", "event-mode"])
def test_controller_alone_fed_the_fmi2_drivers_measurements_publishes_its_voltage(
        controller_fmu3: Path, controller_fmu: Path, driver_jacobi, use_event_mode: bool) -> None:
    """No input event in the table: with Event Mode, fmpy uses it only at initialization, so both
    give the same numbers, those of the FMI 2 controller fed the same signals."""
    time = driver_jacobi["time"]
    run = simulate_fmi3(controller_fmu3, fmi3_inputs(driver_jacobi.columns, MEASUREMENTS), time,
                        use_event_mode=use_event_mode)
    fmi2 = it.run_fmpy_alone(controller_fmu, STOP, H, inputs=fmi2_inputs(driver_jacobi.columns, MEASUREMENTS),
                             time=time)
    assert fmi2.completed, fmi2.message
    assert_bit_equal(run, fmi2.columns, CONTROLLER_COLUMNS)
    d = it.compare(run, driver_jacobi.columns, signals=["U1", "U2", "U3"])
    assert d["rows"] == ROWS and d["U"] <= ATOL["U"], d
    assert it.constraints_held(run) < 1.0


def event_table(columns: dict[str, np.ndarray]) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """An input event at every communication point: the measurements of t_{k-1} up to t_k, those
    of t_k from t_k on (the time t_k appears twice)."""
    t = columns["time"]
    index = np.concatenate([[0], np.repeat(np.arange(1, len(t)), 2)])
    held = np.concatenate([[0], np.ravel(np.column_stack([np.arange(0, len(t) - 1), np.arange(1, len(t))]))])
    return t[index], {n: v[held] for n, v in fmi3_inputs(columns, MEASUREMENTS).items()}


def test_controller_in_event_mode_with_an_event_at_every_point_is_the_gauss_seidel_controller(
        controller_fmu3: Path, controller_fmu: Path, driver_gs) -> None:
    """fmpy enters Event Mode at each t_k, sets the measurements of t_k, updates, returns to Step
    Mode and records U: the U our FMI 2 driver (Gauss-Seidel) computed from the same measurements
    and applied over [t_k, t_k+1]. The row recorded just before, after fmi3DoStep, holds the U of
    the held measurements of t_{k-1}, as the FMI 2 controller in fmpy gives it for the same table."""
    time, inputs = event_table(driver_gs.columns)
    run = simulate_fmi3(controller_fmu3, inputs, time, use_event_mode=True)
    t = run["time"]
    # rows: t_0, then at each t_k (k >= 1) the row after fmi3DoStep and the row after the event
    assert len(t) == 1 + 2 * (ROWS - 1) and np.array_equal(t[1::2], t[2::2])
    after_event = {k: np.concatenate([v[:1], v[2::2]]) for k, v in run.items()}
    d = it.compare(after_event, driver_gs.columns, signals=["U1", "U2", "U3"])
    assert d["rows"] == ROWS and d["U"] <= ATOL["U"], d
    assert it.constraints_held(after_event) < 1.0
    after_step = {k: np.concatenate([v[:1], v[1::2]]) for k, v in run.items()}
    fmi2 = it.run_fmpy_alone(controller_fmu, STOP, H, inputs=fmi2_inputs_from(inputs), time=time)
    assert fmi2.completed, fmi2.message
    assert_bit_equal(after_step, fmi2.columns, CONTROLLER_COLUMNS)
    # and Gauss-Seidel is not Jacobi: the two rows of a point differ
    assert np.max(np.abs(run["U1"][1::2] - run["U1"][2::2])) > 1e-3


def fmi2_inputs_from(inputs: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    return {f"{n}[{i}]": v[:, i - 1] for n, v in inputs.items() for i in it.JOINTS}
