"""Case 1 (10 s, h = 1e-4) in independent masters, each compared with our driver like for like.

How each master exchanges (measured with the tracing shim, docs/masters.md): libcosim, Ecos and
the fmu-manipulation-toolbox container (default, "parallel" mode) step both FMUs and then
exchange, so the plant gets over [t_k, t_k + h] the U the controller published after its step
to t_k, computed from the measurements of t_{k-1}: one step of extra delay. All three start
from a consistent exchange at t_0. That is our driver's ``ordering="jacobi"``; they are compared
with it, and Gauss-Seidel (our default) differs from it by the known 4.9e-2 in q before 2 s.

Tolerance, from the coupling scheme. Same scheme means the same floating-point operations on
the same inputs; what differs is only how a master forms the time arguments of fmi2DoStep:

* the container passes t_k = k h and h, as our driver: bit-equal;
* libcosim counts integer nanoseconds: t_k = k 100000 ns / 1e9 and h = t_{k+1} - t_k, each
  within an ulp of ours (h off by up to ~2e-15 s at t = 10 s);
* Ecos accumulates t += h (t_k off by up to ~1e-11 s at 10 s).

A perturbation of an ulp per step, through the reference x_d(t) and the held U over h, stays at
~1e-12 in q over 10^5 steps (docs/masters.md gives what each master reached). We allow ATOL (1e-9 in
q, scaled for the other signals by their size and the controller gain: qd, I 1e-7, U 1e-6): a
thousand times the expected round-off, and 10^5 times below the difference a change of scheme
makes (4.9e-2 / 5.9e-4 in q), so a master that ordered differently could not pass.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import interop_tools as it

#: |master - our driver (same scheme)| allowed, per signal group (module docstring)
ATOL = {"q": 1e-9, "qdot": 1e-7, "I": 1e-7, "U": 1e-6}
STOP, H = 10.0, 1e-4


def _need(module: str) -> None:
    try:
        __import__(module)
    except Exception as e:  # installed by `bash scripts/setup.sh test` (requirements-interop.txt)
        pytest.fail(f"{module} cannot be imported ({type(e).__name__}: {e}); run `bash scripts/setup.sh test`, "
                    f"which installs requirements-interop.txt (and libtbb12 for ecospy)")


@pytest.fixture(scope="module")
def driver_gs(plant_fmu: Path, controller_fmu: Path) -> it.MasterRun:
    return it.cached(it.run_driver, plant_fmu, controller_fmu, STOP, H, "gauss-seidel")


@pytest.fixture(scope="module")
def driver_jacobi(plant_fmu: Path, controller_fmu: Path) -> it.MasterRun:
    return it.cached(it.run_driver, plant_fmu, controller_fmu, STOP, H, "jacobi")


@pytest.fixture(scope="module")
def libcosim_run(plant_fmu: Path, controller_fmu: Path) -> it.MasterRun:
    _need("libcosimpy")
    return it.cached(it.run_libcosim, plant_fmu, controller_fmu, STOP, H)


@pytest.fixture(scope="module")
def ecos_run(plant_fmu: Path, controller_fmu: Path) -> it.MasterRun:
    _need("ecospy")
    return it.cached(it.run_ecos, plant_fmu, controller_fmu, STOP, H)


@pytest.fixture(scope="module")
def container_run(plant_fmu: Path, controller_fmu: Path, tmp_path_factory) -> it.MasterRun:
    _need("fmu_manipulation_toolbox")
    out = tmp_path_factory.getbasetemp() / "interop_container"
    fmu = it.cached(it.build_container, plant_fmu, controller_fmu, out, H)
    return it.cached(it.run_container, fmu, STOP, H)


MASTERS = ["libcosim_run", "ecos_run", "container_run"]


def test_our_drivers_delayed_ordering_matches_the_independent_measurement(driver_gs, driver_jacobi) -> None:
    """The jacobi option reproduces what the issue measured with an independent implementation
    for a one-step-delayed U at h = 1e-4: q differs from Gauss-Seidel by up to 4.9e-2 before
    2 s and 5.9e-4 after, and the run completes with the margins held."""
    assert driver_gs.completed and driver_jacobi.completed, (driver_gs.message, driver_jacobi.message)
    d = it.compare(driver_jacobi.columns, driver_gs.columns)
    assert d["q_before"] == pytest.approx(4.9e-2, rel=0.05), d
    assert d["q_after"] == pytest.approx(5.9e-4, rel=0.05), d
    assert it.constraints_held(driver_jacobi.columns) < 1.0


@pytest.mark.parametrize("master", MASTERS)
def test_master_completes_case_1(master: str, request) -> None:
    run: it.MasterRun = request.getfixturevalue(master)
    assert run.completed, f"{run.master} {run.version}: {run.message}"
    assert run["time"][-1] == pytest.approx(STOP, abs=1e-9)
    for col, values in run.columns.items():
        assert np.all(np.isfinite(values)), f"{run.master}: {col} is not finite"


@pytest.mark.parametrize("master", MASTERS)
def test_master_holds_the_constraints(master: str, request) -> None:
    """|xi| < 1 for every joint at every recorded step: each joint inside its bounds."""
    run: it.MasterRun = request.getfixturevalue(master)
    assert it.constraints_held(run.columns) < 1.0


@pytest.mark.parametrize("master", MASTERS)
def test_master_agrees_with_our_driver_like_for_like(master: str, request, driver_jacobi, driver_gs) -> None:
    run: it.MasterRun = request.getfixturevalue(master)
    # Ecos records U by reading the controller again after it set the new measurements (a
    # direct-feedthrough output recomputed from y(t_k)), not the U it passed to the plant, so
    # for Ecos only the plant's signals are compared; they carry the applied U.
    signals = None
    if master == "ecos_run":
        signals = [f"{c}{i}" for c in ("q", "qdot", "I") for i in it.JOINTS]
    d = it.compare(run.columns, driver_jacobi.columns, signals=signals)
    assert d["rows"] >= STOP / H, d  # every step compared
    for group, tol in ATOL.items():
        if group in d:
            assert d[group] <= tol, f"{run.master} vs driver (jacobi): |d{group}| = {d[group]:.3g} > {tol:g}; {d}"
    # and it is a one-step-delay master: Gauss-Seidel is far from it
    assert it.compare(run.columns, driver_gs.columns, signals=["q1", "q2", "q3"])["q_before"] > 1e-2


def test_container_is_bit_equal_to_our_driver(container_run, driver_jacobi) -> None:
    """Same scheme and the same time arguments (t_k = k h, h): the same numbers."""
    ia, ib = it.on_common_times(container_run.columns, driver_jacobi.columns)
    assert len(ia) == int(round(STOP / H)) + 1
    for col in container_run.columns:
        assert np.array_equal(container_run[col][ia], driver_jacobi[col][ib]), col
