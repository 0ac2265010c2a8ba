"""cosim.claims and cosim.figures on the golden continuous run: an independent check that the
metrics reproduce tests/golden/README.md's "Case 1 figures from the continuous run" table to its
printed precision, and that every figure axis holds data spanning the run."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO))

from cosim import claims as cl  # noqa: E402
from cosim.modeldesc import read_model_description  # noqa: E402
from cosim.results import golden_path, read_csv  # noqa: E402

#: The golden continuous run is case 1 at the controller's defaults: its u_M are the committed
#: description's start values.
U_M = cl.voltage_limits({n: v.start for n, v in
                         read_model_description(REPO / "fmu_controller" / "modelDescription.xml").parameters().items()})


def _golden(name: str) -> dict[str, np.ndarray]:
    try:
        return read_csv(golden_path(name))
    except FileNotFoundError as e:
        pytest.fail(str(e))


@pytest.fixture(scope="module")
def golden_merged() -> dict[str, np.ndarray]:
    """The continuous run as finely as it is stored: 10 us rows to 50 ms, then 1 ms rows."""
    fine = _golden("case1_continuous_0-50ms_10us.csv.gz")
    coarse = _golden("case1_continuous.csv.gz")
    keep = coarse["time"] > fine["time"][-1] + 1e-12
    return {n: np.concatenate((fine[n], coarse[n][keep])) for n in coarse}


@pytest.fixture(scope="module")
def golden_claims(golden_merged) -> cl.CaseClaims:
    return cl.compute_claims(golden_merged, "case1", U_M)


def printed(x: float, text: str) -> bool:
    """x rounds to the printed figure ``text`` (same number of decimals)."""
    decimals = len(text.split(".")[1]) if "." in text else 0
    return f"{x:.{decimals}f}" == text


# tests/golden/README.md, "Case 1 figures from the continuous run"
TABLE = {
    "xi0": ("-0.900", "0.800", "-0.750"),
    "min_margin": ("0.195", "0.186", "0.1905"),
    "max_abs_e1_after_2s": ("0.00712", "0.0140", "0.0189"),
    "rms_e1_2_10": ("0.00304", "0.0118", "0.00952"),
    "settle_0.05": ("1.206", "0.819", "0.959"),
    "peak_abs_U": ("30.000", "29.350", "19.948"),
    "peak_abs_T_d": ("1.0676", "0.2275", "1.0503"),
}


@pytest.mark.parametrize("metric", list(TABLE))
def test_golden_table_row(golden_claims, metric):
    got = [jd[metric] for jd in golden_claims.joints]
    want = TABLE[metric]
    assert all(printed(g, w) for g, w in zip(got, want)), f"{metric}: computed {got}, golden README {want}"


def test_golden_weight_norms(golden_claims):
    w = golden_claims.weights
    # "‖Ŵ1‖ peaks at 14.66 and ends at 1.762; ‖Ŵ2‖ peaks at 12.71 and ends at 0.435."
    assert printed(w["W1_norm_peak"], "14.66") and printed(w["W1_norm_final"], "1.762")
    assert printed(w["W2_norm_peak"], "12.71") and printed(w["W2_norm_final"], "0.435")


def test_golden_verdicts(golden_claims):
    verdicts = {c["id"]: c["holds"] for c in golden_claims.claims if c["claimed"]}
    assert verdicts == {"within_bounds": True, "convergence_2s": True, "saturation_at_start": True, "nn_bounded": True}
    # margins of ~0.19 are not "close to the bounds": computed, reported, not claimed for case 1
    near = next(c for c in golden_claims.claims if c["id"] == "near_bounds")
    assert not near["claimed"] and not near["holds"]


def test_settle_time_definition():
    t = np.arange(6) * 0.1
    e = np.array([1.0, 0.2, 0.01, 0.3, 0.02, 0.01])
    assert cl.settle_time(t, e, 0.05) == pytest.approx(0.4)  # the row after the last bad one
    assert cl.settle_time(t, e, 2.0) == 0.0
    assert cl.settle_time(t, np.array([0, 0, 0, 0, 0, 1.0]), 0.05) is None


def test_rms_is_time_weighted():
    # the same signal sampled at two rates inside the window gives the same RMS
    t = np.concatenate((np.linspace(0, 5, 5001), np.linspace(5.01, 12, 700)))
    e = np.sin(t)
    exact = np.sqrt(((10 - 2) / 2 - (np.sin(20) - np.sin(4)) / 4) / 8)
    assert cl.rms_window(t, e, 2.0, 10.0) == pytest.approx(exact, rel=1e-4)
    assert cl.rms_window(t[t < 9], e[t < 9], 2.0, 10.0) is None  # does not reach 10 s


def test_stopped_run_fails_within_bounds(golden_merged):
    cut = golden_merged["time"] <= 0.5
    part = {k: v[cut] for k, v in golden_merged.items()}
    cc = cl.compute_claims(part, "case1", U_M, completed=False)
    verdicts = {c["id"]: c["holds"] for c in cc.claims}
    assert verdicts["within_bounds"] is False
    assert cc.joints[0]["rms_e1_2_10"] is None


def test_claims_files(tmp_path, golden_claims):
    md = cl.write_claims([golden_claims], str(tmp_path / "claims.md"), str(tmp_path / "claims.json"))
    assert "| time after which abs(e1) < 0.05 stays | 1.206 s | 0.819 s | 0.959 s |" in md
    data = json.loads((tmp_path / "claims.json").read_text())
    assert data["cases"]["case1"]["joints"][1]["settle_0.05"] == pytest.approx(0.819)
    assert {c["id"] for c in data["cases"]["case1"]["claims"] if c["claimed"]} == set(cl.PAPER_CLAIMS["case1"])
    assert "(no; not claimed for this case)" in md


# ---------------------------------------------------------------------------------------------
# figures
# ---------------------------------------------------------------------------------------------


def _axis_span(ax) -> tuple[float, float]:
    xs = [np.asarray(line.get_xdata(), dtype=float) for line in ax.get_lines() if len(line.get_xdata()) > 1]
    assert xs, f"axis {ax.get_ylabel()!r} has no line data"
    return min(x.min() for x in xs), max(x.max() for x in xs)


def test_figures_have_data_spanning_the_run(golden_merged, tmp_path):
    from cosim import figures

    t0, t1 = golden_merged["time"][0], golden_merged["time"][-1]
    figs = figures.build_figures(golden_merged, "golden_case1", U_M)
    try:
        assert set(figs) == set(figures.FIGURES)
        for key, fig in figs.items():
            assert fig._suptitle is not None and fig._suptitle.get_text()
            end = figures.ZOOM_END if key == "zoom" else t1
            for ax in fig.axes:
                lo, hi = _axis_span(ax)
                assert lo <= t0 + 1e-9 and hi >= end - 2e-3, f"{key}/{ax.get_ylabel()}: x data [{lo}, {hi}]"
                assert ax.get_xlabel() in ("time [s]", "")  # shared x: label on the bottom row
                assert ax.get_ylabel(), f"{key}: axis without y label"
                assert ax.get_legend() is not None, f"{key}/{ax.get_ylabel()}: no legend"
                main = ax.get_lines()[0]
                y = np.asarray(main.get_ydata(), dtype=float)
                assert np.all(np.isfinite(y)) and np.ptp(y) > 0, f"{key}/{ax.get_ylabel()}: flat or non-finite"
            assert any(ax.get_xlabel() == "time [s]" for ax in fig.axes)
    finally:
        import matplotlib.pyplot as plt

        for fig in figs.values():
            plt.close(fig)
    paths = figures.write_figures(golden_merged, "golden_case1", tmp_path, U_M)
    for p in paths.values():
        assert p.is_file() and p.stat().st_size > 20_000 and p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


# ---------------------------------------------------------------------------------------------
# empty and short runs: every window not reached is None ("not reached"), never an exception
# ---------------------------------------------------------------------------------------------


def _strict_json(obj) -> None:
    json.dumps(obj, allow_nan=False)  # raises on NaN or infinity: they are not JSON


def test_run_without_rows(golden_merged, tmp_path):
    empty = {k: v[:0] for k, v in golden_merged.items()}
    cc = cl.compute_claims(empty, "case1", U_M, completed=False)
    for jd in cc.joints:
        assert all(jd[k] is None for k in jd if k not in ("joint", "u_M")), jd
    assert all(v is None for v in cc.weights.values())
    assert not any(c["holds"] for c in cc.claims)
    assert cc.run["rows"] == 0 and cc.run["t_end"] is None
    _strict_json(cc.to_dict())
    md = cl.write_claims([cc], str(tmp_path / "claims.md"), str(tmp_path / "claims.json"))
    assert "STOPPED** before its first row" in md and "| min margin to the bounds (whole run) | not reached |" in md


def test_run_with_one_row(golden_merged):
    one = {k: v[:1] for k, v in golden_merged.items()}
    cc = cl.compute_claims(one, "case1", U_M, completed=False)
    for j, jd in enumerate(cc.joints, start=1):
        # the one row's margin, computed here from its columns
        want = min(one[f"k_upper{j}"][0] - one[f"q{j}"][0], one[f"q{j}"][0] - one[f"k_lower{j}"][0])
        assert jd["min_margin"] == pytest.approx(want, rel=1e-15) and jd["min_margin_time"] == 0.0
        assert jd["rms_e1_2_10"] is None and jd["max_abs_e1_after_2s"] is None
        assert jd["peak_abs_U"] == pytest.approx(abs(one[f"U{j}"][0]), rel=1e-15)
    # one row has no tail to compare with its head: the verdict cannot hold
    verdicts = {c["id"]: c for c in cc.claims}
    assert not verdicts["nn_bounded"]["holds"] and "not reached" in verdicts["nn_bounded"]["detail"]
    assert not verdicts["within_bounds"]["holds"]
    _strict_json(cc.to_dict())


def test_run_stopped_inside_the_start_window(golden_merged):
    """Stopped at 0.05 s: the 0.1 s window is judged on what was reached (the golden run's
    |U| is at 0.95 u_M from its first row); the windows from 2 s on are not reached."""
    cut = golden_merged["time"] <= 0.05 + 1e-12
    part = {k: v[cut] for k, v in golden_merged.items()}
    cc = cl.compute_claims(part, "case1", U_M, completed=False)
    verdicts = {c["id"]: c for c in cc.claims}
    assert verdicts["saturation_at_start"]["holds"]
    assert not verdicts["convergence_2s"]["holds"]
    assert verdicts["convergence_2s"]["detail"] == "max abs(e1) after 2 s: not reached, not reached, not reached"
    assert all(jd["settle_0.05"] is None or jd["settle_0.05"] <= 0.05 for jd in cc.joints)
    _strict_json(cc.to_dict())
