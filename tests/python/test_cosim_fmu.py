"""The closed loop: case 1 against the golden co-simulation and the golden continuous
run with tests/golden/README.md's tolerances, case 2's claims, h = 1e-3 stopping with the
controller's constraint message, and the Jacobi ordering.

Every test runs twice: on the Rust FMUs (``[rust]``; skipped/failed by conftest.py's rules while
they are not built) and on ``[c-model]``, docs/model.md written in C behind the same interface
(tests/python/mocks, built with gcc), which checks the master and these tests themselves
independently of the Rust side. Each full run is made once per session and shared by the
tests; a case-1 run is 100 000 steps, case 2 250 000.
"""

from __future__ import annotations

import re
import shutil
import sys
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO))

from cosim import claims as cl  # noqa: E402
from cosim.driver import RunResult, run  # noqa: E402
from cosim.modeldesc import read_model_description  # noqa: E402
from cosim.results import golden_path, grid_rows, read_csv  # noqa: E402
from cosim.scenario import apply_set, builtin_scenario  # noqa: E402

H = 1e-4


def _golden(name: str) -> dict[str, np.ndarray]:
    try:
        return read_csv(golden_path(name))
    except FileNotFoundError as e:
        pytest.fail(str(e))


def adaptation_parameter(controller_fmu: Path) -> tuple[str, int] | None:
    """(name, value selecting explicit Euler) of the controller's adaptation-method Integer
    parameter, if it has one; the value is read from the variable's description."""
    md = read_model_description(controller_fmu)
    for name, v in md.parameters().items():
        if v.type == "Integer" and "adapt" in name.lower():
            m = re.search(r"(\d+)\s*[=:]?\s*(?:\(|\s)*(?:explicit\s+|forward\s+)?euler", v.description, re.I) or \
                re.search(r"euler[^0-9]{0,20}?(\d+)", v.description, re.I)
            if m:
                return name, int(m.group(1))
            pytest.fail(f"controller parameter {name} exists but its description does not say which value is "
                        f"explicit Euler: {v.description!r}")
    return None


@pytest.fixture(scope="session", params=["rust", "c-model"])
def fmus(request, tmp_path_factory) -> tuple[Path, Path]:
    if request.param == "rust":
        return request.getfixturevalue("plant_fmu"), request.getfixturevalue("controller_fmu")
    if shutil.which("gcc") is None and shutil.which("cc") is None:
        pytest.skip("no C compiler for the C model")
    from mocks import build_mock_fmus

    return build_mock_fmus(tmp_path_factory.mktemp("c_model"), "model")


@pytest.fixture(scope="session")
def case1(fmus) -> RunResult:
    r = run(*fmus, builtin_scenario("case1"), progress=False)
    assert r.ok, r.message
    return r


@pytest.fixture(scope="session")
def case1_euler(fmus) -> RunResult:
    p = adaptation_parameter(fmus[1])
    if p is None:
        pytest.skip("the controller FMU has no adaptation-method parameter: only the exact-hold check applies")
    r = run(*fmus, apply_set(builtin_scenario("case1"), f"controller.{p[0]}={p[1]}"), progress=False)
    assert r.ok, r.message
    return r


@pytest.fixture(scope="session")
def case2(fmus) -> RunResult:
    r = run(*fmus, builtin_scenario("case2"), progress=False)
    assert r.ok, r.message
    return r


def _on_golden_times(r: RunResult, g: dict[str, np.ndarray]) -> np.ndarray:
    """Indices of the rows of r at the golden file's times (exactly on r's time grid)."""
    idx = np.searchsorted(r.time, g["time"] - 1e-12)
    assert np.allclose(r.time[idx], g["time"], rtol=0, atol=1e-9), "golden times are not on the run's rows"
    return idx


def _max_dq(r, g, idx, mask=slice(None)):
    return max(np.max(np.abs(r[f"q{j}"][idx][mask] - g[f"q{j}"][mask])) for j in (1, 2, 3))


def _max_dU(r, g, idx, mask=slice(None)):
    return max(np.max(np.abs(r[f"U{j}"][idx][mask] - g[f"U{j}"][mask])) for j in (1, 2, 3))


def test_case1_defaults_are_the_paper_case(fmus):
    """case1.toml sets nothing: the FMUs' defaults must be case 1 of docs/model.md §3."""
    p = read_model_description(fmus[0]).variables
    c = read_model_description(fmus[1]).variables
    want_p = {"q0": (-1.8, 0.8, -0.6), "qd0": (0, 0, 0), "I0": (0.1, 0.1, 0.1)}
    want_c = {"a_u": (0, 0.8, 0), "a_l": (1.8, 0, 0.6), "a_o": (0.2, 0.2, 0.2), "u_M": (30, 30, 20)}
    for table, want in ((p, want_p), (c, want_c)):
        for base, vals in want.items():
            assert [table[f"{base}[{j}]"].start for j in (1, 2, 3)] == pytest.approx(list(vals)), base


def test_case1_vs_golden_cosim_exact_hold(case1):
    g = _golden("case1_cosim_h1e-4.csv.gz")
    idx = _on_golden_times(case1, g)
    late = g["time"] >= 0.1 - 1e-12
    dq, dU = _max_dq(case1, g, idx), _max_dU(case1, g, idx, late)
    print(f"case 1 vs golden co-simulation (default adaptation): max |dq| = {dq:.3g}, max |dU| (t >= 0.1) = {dU:.3g} V")
    assert dq <= 3e-5
    assert dU <= 1e-3


def test_case1_vs_golden_cosim_euler(case1_euler):
    g = _golden("case1_cosim_h1e-4.csv.gz")
    idx = _on_golden_times(case1_euler, g)
    dq, dU = _max_dq(case1_euler, g, idx), _max_dU(case1_euler, g, idx)
    print(f"case 1 vs golden co-simulation (explicit Euler adaptation): max |dq| = {dq:.3g}, max |dU| = {dU:.3g} V")
    assert dq <= 1e-6
    assert dU <= 1e-3


def test_case1_vs_golden_continuous(case1):
    g = _golden("case1_continuous.csv.gz")
    idx = _on_golden_times(case1, g)
    early, late = g["time"] < 2.0, g["time"] >= 2.0
    dq_early, dq_late = _max_dq(case1, g, idx, early), _max_dq(case1, g, idx, late)
    dU = _max_dU(case1, g, idx, g["time"] > 0.06)
    mine = cl.claims_from_result(case1)
    ref = cl.compute_claims(g, "case1", cl.voltage_limits(case1.parameters["controller"]))
    print(f"case 1 vs continuous: max |dq| {dq_early:.3g} (t < 2 s), {dq_late:.3g} (t >= 2 s); max |dU| (t > 0.06 s) {dU:.3g} V")
    assert dq_early <= 2e-3
    assert dq_late <= 1e-5
    assert dU < 1.0
    for a, b in zip(mine.joints, ref.joints):
        assert a["min_margin"] > 0
        assert abs(a["min_margin"] - b["min_margin"]) <= 1e-5, (a["joint"], a["min_margin"], b["min_margin"])
        assert a["rms_e1_2_10"] == pytest.approx(b["rms_e1_2_10"], rel=0.01)


def test_case1_claims(case1):
    cc = cl.claims_from_result(case1)
    assert {c["id"]: c["holds"] for c in cc.claims if c["claimed"]} == {
        "within_bounds": True, "convergence_2s": True, "saturation_at_start": True, "nn_bounded": True}


def test_case2_claims_hold(case2):
    cc = cl.claims_from_result(case2)
    verdicts = {c["id"]: c for c in cc.claims}
    margins = [jd["min_margin"] for jd in cc.joints]
    print("case 2 min margins:", margins)
    assert all(m > 0 for m in margins), margins
    assert verdicts["within_bounds"]["holds"]
    assert verdicts["near_bounds"]["holds"], verdicts["near_bounds"]["detail"]
    assert verdicts["convergence_2s"]["holds"], verdicts["convergence_2s"]["detail"]


def test_h_1e3_stops_with_the_constraint_message(fmus):
    """docs/model.md §4: at h = 1e-3 case 1 leaves the joint-2 bound at t ≈ 0.52 s."""
    r = run(*fmus, apply_set(builtin_scenario("case1"), "step_size=1e-3"), progress=False)
    print(r.message)
    assert not r.ok and r.status == "error"
    assert r.failed_unit == "controller"
    assert 0.4 <= r.failed_time <= 0.7
    assert re.search(r"joint\s*2", r.message, re.I), r.message
    assert f"t = {r.failed_time:.6g} s" in r.message and "controller FMU failed" in r.message
    # results recorded up to that point are kept, with finite values
    assert len(r.time) > 100 and r.time[-1] >= r.failed_time - 1e-3 - 1e-9 and r.time[-1] <= r.failed_time
    assert all(np.all(np.isfinite(v)) for v in r.columns.values())
    cc = cl.claims_from_result(r)
    assert not {c["id"]: c["holds"] for c in cc.claims}["within_bounds"]


def test_jacobi_runs_case1_to_completion(fmus, case1):
    r = run(*fmus, builtin_scenario("case1"), ordering="jacobi", progress=False)
    assert r.ok, r.message
    cc = cl.claims_from_result(r)
    assert all(jd["min_margin"] > 0 for jd in cc.joints)
    # one step of extra delay: a different sampled loop (C model: max |dq| 0.049 vs Gauss-Seidel,
    # mostly in the first 0.5 s), converging to the same trajectory
    dq = max(np.max(np.abs(r[f"q{j}"] - case1[f"q{j}"])) for j in (1, 2, 3))
    late = r.time >= 2.0
    dq_late = max(np.max(np.abs(r[f"q{j}"][late] - case1[f"q{j}"][late])) for j in (1, 2, 3))
    print(f"jacobi vs gauss-seidel, case 1: max |dq| = {dq:.3g}, for t >= 2 s {dq_late:.3g}")
    assert dq > 0 and dq_late < 0.01


def test_outputs_written_from_session_runs(case1, case2, tmp_path):
    """What `python -m cosim run --case all` writes, from the runs above (no re-run)."""
    from cosim.outputs import write_case_outputs

    cases = []
    for r in (case1, case2):
        written = write_case_outputs(r, tmp_path / r.name, 1e-3)
        assert len([p for p in written if p.suffix == ".png"]) == 6
        d = read_csv(tmp_path / r.name / f"{r.name}.csv")
        assert d["time"][-1] == r.stop_time and np.allclose(np.diff(d["time"]), 1e-3)
        cases.append(cl.claims_from_result(r))
    md = cl.write_claims(cases, str(tmp_path / "claims.md"), str(tmp_path / "claims.json"))
    assert "## case1" in md and "## case2" in md
    assert len(grid_rows(case1.time, 1e-3)) == 10001
