"""The driver's loop, orderings, time handling, recording and failure reporting, against mock
FMUs with docs/interface.md's variable names and dynamics whose closed loop is known exactly
(tests/python/mocks, "trivial": plant q' = U, controller U = -k1 q). Needs gcc, not the Rust FMUs."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO))

from cosim.driver import GOLDEN_ORDER, run  # noqa: E402
from cosim.scenario import Scenario, apply_set, builtin_scenario  # noqa: E402

pytestmark = pytest.mark.skipif(shutil.which("gcc") is None and shutil.which("cc") is None,
                                reason="no C compiler for the mock FMUs")

Q0 = np.array([-1.8, 0.8, -0.6])
K1 = 3.0


@pytest.fixture(scope="module")
def mocks(tmp_path_factory):
    from mocks import build_mock_fmus

    return build_mock_fmus(tmp_path_factory.mktemp("mock"))


def test_gauss_seidel_is_the_exact_sampled_loop(mocks):
    h = 1e-4
    r = run(*mocks, Scenario(name="gs", stop_time=0.5, step_size=h), progress=False)
    assert r.ok and r.steps_done == 5000
    assert list(r.columns) == GOLDEN_ORDER
    k = np.round(r.time / h)
    assert np.array_equal(r.time, k * h)  # t_k = k h from the integer k
    for j in range(3):
        # q_{k+1} = q_k + h U_k with U_k = -k1 q_k (U of the row is the one held over [t, t+h])
        assert np.allclose(r[f"q{j + 1}"], Q0[j] * (1 - h * K1) ** k, rtol=0, atol=1e-13)
        assert np.allclose(r[f"U{j + 1}"], -K1 * r[f"q{j + 1}"], rtol=0, atol=1e-13)
    assert r.time[-1] == 0.5


def test_jacobi_delays_U_by_one_step(mocks):
    h = 1e-4
    r = run(*mocks, Scenario(name="j", stop_time=0.05, step_size=h), ordering="jacobi", progress=False)
    assert r.ok
    q = np.empty(501)
    q[0] = Q0[0]
    q[1] = q[0] - h * K1 * q[0]  # consistent exchange at t_0
    for n in range(1, 500):
        q[n + 1] = q[n] - h * K1 * q[n - 1]  # U over [t_n, t_n+1] from the measurement of t_n-1
    assert np.allclose(r["q1"], q, rtol=0, atol=1e-13)
    # the controller columns are what it published: U(t_k) = -k1 q(t_k-1)
    assert np.allclose(r["U1"][1:], -K1 * q[:-1], rtol=0, atol=1e-13)


def test_recording_schedule(mocks):
    h = 1e-4
    r = run(*mocks, Scenario(name="rec", stop_time=1.0, step_size=h), record_every=10, fine_until=0.1, progress=False)
    t = r.time
    dt = np.diff(t)
    assert np.allclose(dt[t[:-1] < 0.1 - 1e-12], h)
    assert np.allclose(dt[t[:-1] >= 0.1 - 1e-12], 10 * h)
    assert t[-1] == 1.0 and len(t) == 1000 + 900 + 1
    # the values are those of the full-rate run at the same times
    full = run(*mocks, Scenario(name="full", stop_time=1.0, step_size=h), progress=False)
    idx = np.searchsorted(full.time, t)
    assert np.array_equal(full["q2"][idx], r["q2"]) and np.array_equal(full["U3"][idx], r["U3"])
    # default: every 1e-4 s whatever h
    r2 = run(*mocks, Scenario(name="h5", stop_time=0.2, step_size=5e-5), progress=False)
    assert np.allclose(np.diff(r2.time)[r2.time[:-1] >= 0.1], 1e-4)


def test_stop_time_not_a_multiple_of_h(mocks):
    r = run(*mocks, Scenario(name="odd", stop_time=0.00105, step_size=1e-4), progress=False)
    assert r.ok and r.steps_done == 11 and r.time[-1] == 0.00105
    # last step is the short one: q(stop) = q(t_10) (1 - 0.5e-4 k1)
    q10 = Q0[0] * (1 - 1e-4 * K1) ** 10
    assert r["q1"][-1] == pytest.approx(q10 * (1 - 0.5e-4 * K1), abs=1e-14)


def test_fmu_failure_is_reported_and_rows_kept(mocks):
    # k1 h = 2.5: the sampled loop diverges (q <- -1.5 q) and the mock controller's bound check fires
    sc = apply_set(Scenario(name="unstable", stop_time=1.0, step_size=1e-4), "controller.k1[2]=25000")
    r = run(*mocks, sc, progress=False)
    assert not r.ok and r.status == "error"
    assert r.failed_unit == "controller" and r.failed_call.startswith("fmi2GetReal")
    assert r.failed_time == pytest.approx(1e-4)
    assert "joint 2 left its bounds" in r.message and "t = 0.0001" in r.message
    assert "controller FMU failed" in r.message
    assert len(r.time) == 1 and r["q2"][0] == 0.8  # the rows before the failure are kept
    assert any("joint 2" in rec.message for rec in r.log)
    # instances were freed cleanly: the same units run again in this process
    assert run(*mocks, Scenario(name="again", stop_time=0.01, step_size=1e-4), progress=False).ok


def test_plant_failure_is_reported(mocks):
    # k1 = 1e308 makes U = +inf at t = 0; the mock plant refuses a non-finite input (fmi2Error)
    sc = apply_set(Scenario(name="inf", stop_time=0.1), "controller.k1[1]=1e308")
    r = run(*mocks, sc, progress=False)
    assert not r.ok and r.failed_unit == "plant" and r.failed_call == "fmi2SetReal(U)"
    assert r.failed_time == 0.0 and len(r.time) == 0
    assert "plant FMU failed in fmi2SetReal(U) at t = 0 s" in r.message and "no rows" in r.message


def test_cli_with_mock_fmus(mocks, tmp_path):
    """python -m cosim run --case all --out DIR writes everything and prints the claims table."""
    fmu_dir = tmp_path / "fmu"
    fmu_dir.mkdir()
    shutil.copy(mocks[0], fmu_dir / "fmu_plant.fmu")
    shutil.copy(mocks[1], fmu_dir / "fmu_controller.fmu")
    out = tmp_path / "out"
    p = subprocess.run([sys.executable, "-m", "cosim", "run", "--case", "all", "--out", str(out), "--fmu-dir",
                        str(fmu_dir), "--quiet", "--set", "stop_time=2.5"],
                       cwd=REPO, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    assert "min margin to the bounds" in p.stdout and str(out.resolve()) in p.stdout
    for case in ("case1", "case2"):
        assert (out / case / f"{case}.csv").is_file()
        assert len(list((out / case).glob("*.png"))) == 6
        assert "stop_time = 2.5" in (out / case / "scenario.toml").read_text()
    assert (out / "claims.md").is_file() and (out / "claims.json").is_file()
    # 1 ms CSV rows, like the golden files
    from cosim.results import read_csv

    d = read_csv(out / "case1" / "case1.csv")
    assert np.allclose(np.diff(d["time"]), 1e-3) and d["time"][-1] == 2.5


def test_cli_refuses_bad_scenario_and_missing_fmus(mocks, tmp_path):
    fmu_dir = tmp_path / "fmu"
    fmu_dir.mkdir()
    p = subprocess.run([sys.executable, "-m", "cosim", "run", "--fmu-dir", str(fmu_dir)], cwd=REPO,
                       capture_output=True, text=True)
    assert p.returncode == 2 and "cargo fmu" in p.stderr
    shutil.copy(mocks[0], fmu_dir / "fmu_plant.fmu")
    shutil.copy(mocks[1], fmu_dir / "fmu_controller.fmu")
    p = subprocess.run([sys.executable, "-m", "cosim", "run", "--case", "case1", "--fmu-dir", str(fmu_dir),
                        "--set", "controller.k1[9]=1", "--out", str(tmp_path / "o")], cwd=REPO,
                       capture_output=True, text=True)
    assert p.returncode == 2 and "k1[9]" in p.stderr and "close matches" in p.stderr
    assert not (tmp_path / "o").exists()  # nothing ran


def test_builtin_cases_run_on_mocks(mocks):
    sc = apply_set(builtin_scenario("case2"), "stop_time=0.1")
    r = run(*mocks, sc, progress=False)
    assert r.ok and r["q1"][0] == -0.1
    assert r.parameters["controller"]["a_o[2]"] == 0.01 and r.parameters["controller"]["u_M[3]"] == 20.0
