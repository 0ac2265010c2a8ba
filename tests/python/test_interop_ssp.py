"""The closed loop as an SSP file (docs/ssp.md): built by ``python -m cosim.ssp``, run in
``fmpy.ssp.simulate_ssp`` and in libcosim, compared with our driver like for like.

fmpy.ssp (0.3.32) differs from our driver's Jacobi ordering in exactly two ways: every connector
starts at 0, so the first step runs the plant with U = 0 and the controller with zero
measurements; and it advances t += h. ``interop_tools.run_reference_jacobi`` is our driver's
Jacobi loop with those two switches: with both off it equals ``cosim.driver.run(jacobi)`` bit
for bit (tested here), with both on it is fmpy.ssp's scheme, and fmpy.ssp must match it bit for
bit too. What the zero start costs against our driver is measured and bounded.
It ignores the SSD's ParameterBindings and needs step_size = 1e-4 (its default, stop/100, fails
at the first step); libcosim reads the bindings and the step (osp:FixedStepAlgorithm).
"""

from __future__ import annotations

import re
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

import interop_tools as it
from test_interop_masters import ATOL

STOP, H = 10.0, 1e-4


@pytest.fixture(scope="module")
def ssp_file(plant_fmu: Path, controller_fmu: Path, tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("ssp") / "closed_loop.ssp"
    p = subprocess.run([sys.executable, "-m", "cosim.ssp", "--fmu-dir", str(plant_fmu.parent), "--out", str(out)],
                       cwd=it.REPO_ROOT, capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stdout + p.stderr
    return out


@pytest.fixture(scope="module")
def ssp_case2(plant_fmu: Path, tmp_path_factory) -> Path:
    from cosim.scenario import builtin_scenario
    from cosim.ssp import build_ssp

    return build_ssp(plant_fmu.parent, tmp_path_factory.mktemp("ssp2") / "closed_loop_case2.ssp",
                     builtin_scenario("case2"))


@pytest.fixture(scope="module")
def fmpy_ssp_run(ssp_file: Path) -> it.MasterRun:
    return it.cached(it.run_fmpy_ssp, ssp_file, STOP, H)


@pytest.fixture(scope="module")
def driver_jacobi(plant_fmu: Path, controller_fmu: Path) -> it.MasterRun:
    return it.cached(it.run_driver, plant_fmu, controller_fmu, STOP, H, "jacobi")


def test_ssd_is_valid_ssp_1_0_with_both_fmus_connections_parameters_and_experiment(ssp_file: Path, plant_fmu: Path,
                                                                                   controller_fmu: Path) -> None:
    from fmpy import read_model_description
    from fmpy.ssp.ssd import read_ssd

    ssd = read_ssd(str(ssp_file), validate=True)  # against the SSP 1.0 schema shipped with fmpy
    comps = {e.name: e for e in ssd.system.elements}
    assert set(comps) == {"plant", "controller"}
    assert comps["plant"].source == "resources/fmu_plant.fmu"
    assert comps["controller"].source == "resources/fmu_controller.fmu"
    conns = {(c.startElement, c.startConnector, c.endElement, c.endConnector) for c in ssd.system.connections}
    want = {("plant", o, "controller", i) for o, i in it.PLANT_TO_CONTROLLER} | \
           {("controller", o, "plant", i) for o, i in it.CONTROLLER_TO_PLANT}
    assert conns == want
    with zipfile.ZipFile(ssp_file) as zf:
        assert zf.read("resources/fmu_plant.fmu") == plant_fmu.read_bytes()
        assert zf.read("resources/fmu_controller.fmu") == controller_fmu.read_bytes()
        text = zf.read("SystemStructure.ssd").decode()
    # case 1 = every parameter at its start value, bound per component
    for comp, fmu in (("plant", plant_fmu), ("controller", controller_fmu)):
        params = [v for v in read_model_description(str(fmu)).modelVariables if v.causality == "parameter"]
        block = text.split(f'name="case1_{comp}"', 1)[1].split("</ssv:ParameterSet>", 1)[0]
        bound = dict(re.findall(r'<ssv:Parameter name="([^"]+)"><ssv:\w+ value="([^"]+)"/>', block))
        assert set(bound) == {v.name for v in params}
        for v in params:
            if v.type == "Real":
                assert float(bound[v.name]) == float(v.start), v.name
            else:
                assert bound[v.name] == str(v.start).lower(), v.name
    assert re.search(r'<ssd:DefaultExperiment startTime="0.0" stopTime="10.0">', text)
    assert 'baseStepSize="0.0001"' in text


def test_reference_loop_is_our_driver(plant_fmu: Path, controller_fmu: Path, driver_jacobi) -> None:
    ref = it.cached(it.run_reference_jacobi, plant_fmu, controller_fmu, STOP, H)
    assert ref.completed, ref.message
    ia, ib = it.on_common_times(ref.columns, driver_jacobi.columns)
    assert len(ia) == len(driver_jacobi["time"])
    for col in ref.columns:
        assert np.array_equal(ref[col][ia], driver_jacobi[col][ib]), col


def test_fmpy_ssp_runs_case_1_inside_the_bounds(fmpy_ssp_run: it.MasterRun) -> None:
    assert fmpy_ssp_run.completed, fmpy_ssp_run.message
    # `while t < stop` with t += h: 10/1e-4 additions end just below 10, so it makes one step more
    assert fmpy_ssp_run.extra["rows"] == int(round(STOP / H)) + 1
    assert it.constraints_held(fmpy_ssp_run.columns) < 1.0


def test_fmpy_ssp_is_bit_equal_to_our_loop_with_its_zero_start(fmpy_ssp_run, plant_fmu: Path,
                                                               controller_fmu: Path) -> None:
    ref = it.cached(it.run_reference_jacobi, plant_fmu, controller_fmu, STOP, H, zero_start=True,
                    accumulate_time=True)
    ia, ib = it.on_common_times(fmpy_ssp_run.columns, ref.columns)
    assert len(ia) == len(fmpy_ssp_run["time"])
    for col in fmpy_ssp_run.columns:
        assert np.array_equal(fmpy_ssp_run[col][ia], ref[col][ib]), col


def test_fmpy_ssp_against_our_driver_differs_only_by_its_zero_start(fmpy_ssp_run, driver_jacobi) -> None:
    """Measured: |dq| <= 1.5e-3 before 2 s (the first step with U = 0 and zero measurements),
    <= 9.6e-7 after (the adaptive weights keep a trace of that step)."""
    d = it.compare(fmpy_ssp_run.columns, driver_jacobi.columns)
    assert d["q_before"] <= 2e-3 and d["q_after"] <= 2e-6, d
    assert d["q_after"] < d["q_before"] / 100, d


def test_fmpy_ssp_default_step_fails_at_once(ssp_file: Path) -> None:
    from fmpy.ssp.simulation import simulate_ssp

    with it.private_tmp(), pytest.raises(Exception, match="fmi2DoStep"):
        simulate_ssp(str(ssp_file), stop_time=STOP)  # step = stop/100 = 0.1 s: joint 1 leaves its bounds


def test_libcosim_runs_the_ssp_like_its_own_connections(ssp_file: Path, plant_fmu: Path, controller_fmu: Path,
                                                        driver_jacobi) -> None:
    run = it.cached(it.run_libcosim, plant_fmu, controller_fmu, STOP, H, ssp=ssp_file)
    assert run.completed, run.message
    assert it.constraints_held(run.columns) < 1.0
    direct = it.cached(it.run_libcosim, plant_fmu, controller_fmu, STOP, H)
    for col in run.columns:
        assert np.array_equal(run[col], direct[col]), col
    d = it.compare(run.columns, driver_jacobi.columns)
    for group, tol in ATOL.items():
        assert d[group] <= tol, d


def test_libcosim_applies_the_parameter_bindings_and_fmpy_ssp_ignores_them(ssp_case2: Path, ssp_file: Path,
                                                                            plant_fmu: Path,
                                                                            controller_fmu: Path) -> None:
    stop = 0.2
    ref = it.cached(it.run_driver, plant_fmu, controller_fmu, stop, H, "jacobi", "case2")
    assert ref.completed, ref.message
    run = it.run_libcosim(plant_fmu, controller_fmu, stop, H, ssp=ssp_case2)
    assert run.completed, run.message
    assert [run[f"q{i}"][0] for i in it.JOINTS] == [-0.1, 0.1, -0.1]  # case 2's q0
    d = it.compare(run.columns, ref.columns)
    for group, tol in ATOL.items():
        assert d[group] <= tol, d
    # fmpy.ssp runs the case-2 file with the FMU defaults, i.e. case 1
    a, b = it.run_fmpy_ssp(ssp_case2, 10 * H, H), it.run_fmpy_ssp(ssp_file, 10 * H, H)
    for col in a.columns:
        assert np.array_equal(a[col], b[col]), col
