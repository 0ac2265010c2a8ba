"""Uncertainty files, the draws, the study folder's bookkeeping, and the command line's refusals
before anything starts. The refusals by value come from the FMUs themselves (their messages
are asserted), so this needs the packaged FMUs; no cluster is started."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO))

pytest.importorskip("pyarrow")

from cosim.driver import read_descriptions  # noqa: E402
from cosim.montecarlo import study as st  # noqa: E402
from cosim.montecarlo.uncertainty import (UncertaintyError, apply_values, draw_run, resolve_uncertainty,  # noqa: E402
                                          set_scalars, uncertainty_from_dict)
from cosim.probe import check_with_fmus  # noqa: E402
from cosim.scenario import apply_set, builtin_scenario, effective_parameters, resolve, with_default_experiment  # noqa: E402


@pytest.fixture(scope="module")
def descriptions(plant_fmu, controller_fmu):
    return read_descriptions(plant_fmu, controller_fmu)


def base(descriptions, *sets):
    sc = builtin_scenario("case1")
    for s in sets:
        sc = apply_set(sc, s)
    return with_default_experiment(sc, descriptions)


def resolved(descriptions, data, sets=()):
    b = base(descriptions, *sets)
    return b, resolve_uncertainty(uncertainty_from_dict(data, "u.toml"), b, descriptions,
                                  set_scalars(list(sets), descriptions))


@pytest.mark.parametrize("data, says", [
    ({"plant": {"m2": {"uniform": [1.2, 0.8]}}}, "needs low < high"),
    ({"plant": {"m2": {"uniform": [1.0]}}}, "two finite numbers"),
    ({"plant": {"m2": {"log_uniform": [0.0, 1.0]}}}, "needs 0 < low"),
    ({"plant": {"m2": {"normal": [1.0, 0.1]}}}, "normal needs `within"),
    ({"plant": {"m2": {"normal": [1.0, -0.1], "within": [0.5, 1.5]}}}, "std > 0"),
    ({"plant": {"m2": {"normal": [1.0, 0.01], "within": [5.0, 6.0]}}}, "more than 30 std"),
    ({"plant": {"m2": {"relative": -0.1}}}, "must be > 0"),
    ({"plant": {"q0": {"inside_bounds": 1.5}}}, "must be in (0, 1]"),
    ({"plant": {"m2": {"gaussian": [1, 2]}}}, "give exactly one of"),
    ({"plant": {"m2": {"uniform": [0.8, 1.2], "within": [0, 2]}}}, "`within` belongs to normal only"),
    ({"plant": {"m2": 1.0}}, "expected a distribution"),
    ({"plant": {"enable_dr": {"choice": [True]}}}, "at least two values"),
    ({"experiment": {"h": {"uniform": [1e-4, 1e-3]}}}, "takes step_size and stop_time only"),
    ({"actuators": {}}, "unknown top-level key 'actuators'"),
    ({"plant": {}}, "names no uncertain parameter"),
])
def test_refused_files(data, says):
    with pytest.raises(UncertaintyError, match=None) as e:
        uncertainty_from_dict(data, "u.toml")
    assert says in str(e.value)


@pytest.mark.parametrize("data, sets, says", [
    ({"plant": {"m9": {"relative": 0.2}}}, (), "'m9' is not a parameter of fmu_plant"),
    ({"plant": {"q": {"relative": 0.2}}}, (), "'q' is not a parameter"),
    ({"plant": {"q[1]": {"relative": 0.2}}}, (), "is an output, not a parameter"),
    ({"controller": {"kl[1]": {"relative": 0.2}}}, (), "close matches: k3[1], k2[1], k1[1]"),
    ({"plant": {"enable_dr": {"uniform": [0, 1]}}}, (), "is Boolean: only { choice = [...] }"),
    ({"plant": {"enable_dr": {"choice": [1, 0]}}}, (), "are not Boolean values"),
    ({"plant": {"qd0[1]": {"relative": 0.2}}}, (), "relative needs a base value other than 0"),
    ({"plant": {"m2": {"inside_bounds": 0.5}}}, (), "inside_bounds is for the plant's initial positions"),
    ({"plant": {"q0": {"inside_bounds": 0.5}, "q0[1]": {"uniform": [-1, 1]}}}, (), "q0[1] is uncertain twice"),
    ({"plant": {"m2": {"relative": 0.2}}}, ("plant.m2=1.1",), "m2 is both --set and uncertain"),
    ({"plant": {"q0[3]": {"relative": 0.2}}}, ("plant.q0=[-1.8, 0.8, -0.6]",), "q0[3] is both --set and uncertain"),
    ({"experiment": {"step_size": {"uniform": [1e-4, 2e-4]}}}, ("step_size=1e-4",), "both --set and uncertain"),
    ({"plant": {"q0": {"inside_bounds": 0.5}}}, ("controller.external_reference=true",), "built-in reference"),
])
def test_refused_names(descriptions, data, sets, says):
    with pytest.raises(UncertaintyError) as e:
        resolved(descriptions, data, sets)
    assert says in str(e.value)


DATA = {
    "plant": {"m2": {"relative": 0.2}, "KN": {"uniform": [24.0, 36.0]}, "q0": {"inside_bounds": 0.9},
              "enable_dr": {"choice": [True, False]}},
    "controller": {"Gamma1": {"log_uniform": [10.0, 1000.0]},
                   "k1[1]": {"normal": [3.0, 0.5], "within": [2.5, 4.5]}, "a_o": {"relative": 0.2}},
    "experiment": {"step_size": {"log_uniform": [1e-4, 1e-3]}},
}


def test_draws_depend_on_seed_and_run_only(descriptions):
    b, unc = resolved(descriptions, DATA)
    ctrl = effective_parameters(resolve(b, descriptions), descriptions)["controller"]
    forward = [draw_run(unc, ctrl, 5, r) for r in range(20)]
    backward = [draw_run(unc, ctrl, 5, r) for r in reversed(range(20))][::-1]
    assert forward == backward
    assert forward != [draw_run(unc, ctrl, 6, r) for r in range(20)]
    assert len({tuple(v.values()) for v in forward}) == 20
    assert list(forward[0]) == [u.column for u in unc]
    assert list(forward[0])[:2] == ["plant.m2", "plant.KN[1]"]


def test_distributions(descriptions):
    """2000 draws of each kind against its distribution (Kolmogorov-Smirnov; fixed seeds, so the
    outcome is fixed too; p > 1e-3 is far from a wrong law, which gives p ~ 0 at this size)."""
    from scipy import stats

    b, unc = resolved(descriptions, DATA)
    ctrl = effective_parameters(resolve(b, descriptions), descriptions)["controller"]
    draws = [draw_run(unc, ctrl, 1, r) for r in range(2000)]
    col = {c: np.array([d[c] for d in draws], dtype=float) for c in draws[0]}
    assert stats.kstest(col["plant.m2"], stats.uniform(0.8, 0.4).cdf).pvalue > 1e-3
    assert stats.kstest(col["plant.KN[2]"], stats.uniform(24.0, 12.0).cdf).pvalue > 1e-3
    assert stats.kstest(np.log(col["controller.Gamma1"]), stats.uniform(math.log(10), math.log(100)).cdf).pvalue > 1e-3
    tn = stats.truncnorm((2.5 - 3.0) / 0.5, (4.5 - 3.0) / 0.5, loc=3.0, scale=0.5)
    assert stats.kstest(col["controller.k1[1]"], tn.cdf).pvalue > 1e-3
    assert col["controller.k1[1]"].min() >= 2.5 and col["controller.k1[1]"].max() <= 4.5
    assert 0.45 < col["plant.enable_dr"].mean() < 0.55
    # inside_bounds from the run's own bounds (a_o is uncertain too): xi0 uniform in (-0.9, 0.9)
    for j, (a_u, a_l) in enumerate([(0.0, 1.8), (0.8, 0.0), (0.0, 0.6)], start=1):
        q0, a_o = col[f"plant.q0[{j}]"], col[f"controller.a_o[{j}]"]
        xi0 = np.where(q0 > 0, q0 / (a_u + a_o), q0 / (a_l + a_o))
        assert np.abs(xi0).max() < 0.9
        assert stats.kstest(xi0, stats.uniform(-0.9, 1.8).cdf).pvalue > 1e-3


def test_inside_bounds_gives_the_fmus_own_xi0(descriptions, plant_fmu, controller_fmu):
    """The controller's xi at t = 0 of a drawn start is the drawn xi0: q0 lands where meant."""
    b, unc = resolved(descriptions, {"plant": {"q0": {"inside_bounds": 0.95}},
                                     "controller": {"a_o": {"relative": 0.3}}}, ("stop_time=0.01",))
    ctrl = effective_parameters(resolve(b, descriptions), descriptions)["controller"]
    for r in range(5):
        values = draw_run(unc, ctrl, 2, r)
        check = check_with_fmus(plant_fmu, controller_fmu, apply_values(b, values))
        assert check.ok, check.message
        for j, (a_u, a_l) in enumerate([(0.0, 1.8), (0.8, 0.0), (0.0, 0.6)], start=1):
            q0, a_o = values[f"plant.q0[{j}]"], values[f"controller.a_o[{j}]"]
            xi0 = q0 / (a_u + a_o) if q0 > 0 else q0 / (a_l + a_o)
            # one division each, on both sides: within 2 ulp
            assert check.outputs["controller"][f"xi[{j}]"] == pytest.approx(xi0, rel=4.5e-16, abs=0)


def test_failure_interval_is_clopper_pearson():
    """Against the beta-quantile form of the exact interval."""
    from scipy.stats import beta

    for k, n in [(0, 1000), (3, 1000), (17, 250), (1000, 1000), (1, 2)]:
        lo, hi = st.failure_interval(k, n)
        assert lo == pytest.approx(beta.ppf(0.025, k, n - k + 1) if k else 0.0, rel=1e-9, abs=1e-15)
        assert hi == pytest.approx(beta.ppf(0.975, k + 1, n - k) if k < n else 1.0, rel=1e-9, abs=1e-15)


def test_parts_worst_run_and_assembly(descriptions, tmp_path):
    import pyarrow as pa

    _, unc = resolved(descriptions, {"plant": {"m2": {"relative": 0.2}}})
    schema = st.table_schema(unc)
    (tmp_path / "parts").mkdir()
    nan = math.nan
    figures = {c: nan for c in schema.names if "[" in c and not c.startswith("plant.")} | {"min_xi_margin": nan}

    def row(r, completed, t_end, xi):
        return {"run": r, "plant.m2": 1.0, "completed": completed, "t_end": t_end, "message": "" if completed else "x",
                **figures, "min_xi_margin": xi, "wall_s": 0.1, "worker": "w"}

    st.write_part(tmp_path, [row(0, True, 1.0, 0.5), row(1, True, 1.0, 0.2)], schema)
    st.write_part(tmp_path, [row(2, True, 1.0, 0.1), row(3, True, 1.0, 0.3)], schema)
    (tmp_path / "parts" / ".runs-x.parquet.tmp").write_bytes(b"half a file")
    t = st.assemble(st.read_parts(tmp_path, schema), 4)
    assert not (tmp_path / "parts" / ".runs-x.parquet.tmp").exists()
    assert st.worst_run(t) == 2  # no failure: the smallest min_xi_margin
    st.write_part(tmp_path, [row(5, False, 0.5, -0.1), row(4, False, 0.5, 0.3)], schema)
    t = st.assemble(st.read_parts(tmp_path, schema), 6)
    assert st.worst_run(t) == 4  # the earliest failure; a tie goes to the smaller run
    st.write_part(tmp_path, [row(5, True, 1.0, 0.4)], schema, kind="died")
    with pytest.raises(st.StudyError, match=r"duplicated \[5\]"):
        st.assemble(st.read_parts(tmp_path, schema), 6)
    with pytest.raises(st.StudyError, match=r"missing \[6\]"):
        st.assemble(st.read_parts(tmp_path, schema, drop_died=True), 7)
    assert isinstance(t, pa.Table)


# ---------------------------------------------------------------------------------------------
# The command line: refused before anything starts (exit 2, nothing written, no traceback)
# ---------------------------------------------------------------------------------------------


def cosim(*args: str) -> subprocess.CompletedProcess:
    p = subprocess.run([sys.executable, "-m", "cosim", *args], cwd=REPO, capture_output=True, text=True, timeout=300)
    assert "Traceback" not in p.stderr and "Traceback" not in p.stdout, p.stderr
    return p


@pytest.mark.parametrize("content, extra, says", [
    ('[plant]\nm9 = { relative = 0.2 }\n"q0[7]" = { uniform = [0, 1] }\n', [],
     ["plant.m9: 'm9' is not a parameter", "plant.q0[7]"]),
    ("[plant]\nm2 = { uniform = [-1.0, 1.2] }\n", [],
     ["plant.m2 = -1.0 (low end of m2 = { uniform = [-1, 1.2] })", "m2 = -1 refused: must be > 0"]),
    ('[plant]\n"q0[2]" = { uniform = [-0.5, 1.6] }\n', [],
     ["plant.q0[2] = 1.6 (high end", "the plant FMU refused it", "q0[2] = 1.6 refused: abs(q0[2]) must be < pi/2"]),
    ("[plant]\nm2 = { relative = 0.2 }\n", ["--set", "plant.m2=1.1"], ["m2 is both --set and uncertain"]),
    ("[plant]\nm2 = { relative = 0.2 }\n", ["--case", "all"], ["not all"]),
    ("[experiment]\nstep_size = { uniform = [1e-4, 11.0] }\n", [], ["experiment.step_size = 11.0 (high end", "stop_time 10.0"]),
])
def test_command_line_refuses_before_anything_starts(plant_fmu, tmp_path, content, extra, says):
    u = tmp_path / "u.toml"
    u.write_text(content)
    out = tmp_path / "out"
    p = cosim("montecarlo", "--uncertainty", str(u), "--out", str(out), "--fmu-dir", str(plant_fmu.parent),
              "--runs", "3", *extra)
    assert p.returncode == 2, (p.stdout, p.stderr)
    for s in says:
        assert s in p.stderr, p.stderr
    assert not out.exists()


def test_command_line_options(plant_fmu, tmp_path):
    p = cosim("montecarlo", "--workers", "2", "--scheduler", "tcp://127.0.0.1:1")
    assert p.returncode == 2 and "not allowed with argument" in p.stderr
    p = cosim("montecarlo", "--uncertainty", str(tmp_path / "none.toml"), "--fmu-dir", str(plant_fmu.parent))
    assert p.returncode == 2 and "none.toml not found" in p.stderr
    p = cosim("montecarlo", "--runs", "0")
    assert p.returncode == 2 and "--runs: '0': must be at least 1" in p.stderr
