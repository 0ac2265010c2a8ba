"""The paper's claims (Section 4), measured on recorded closed-loop data.

Input is any mapping of golden-style column names to arrays (``time``, ``q1``, ``e1_1``,
``k_upper1``, ``U1``, ``T_d1``, ``W1_norm`` ...): a :class:`cosim.driver.RunResult`'s columns,
or a golden CSV. Nothing is resampled: every metric is taken over the rows as recorded, so
the sampling is part of the figure and is reported with it. The driver records every step at
h = 1e-4 s (see cosim.driver), so the co-simulation metrics are full-rate; the golden
continuous run is sampled every 10 us up to 50 ms and every 1 ms after (the merge of its two
files, which is what reproduces the golden README's table).

Definitions (per joint i):

* min margin: min over rows of min(k_upper,i - q_i, q_i - k_lower,i) (the bounds k̄_o, k̲_o).
* settle time for a threshold c: the earliest row time t_s such that |e1,i| < c at every row
  with t >= t_s (so: the row after the last one with |e1,i| >= c); None if the last row is not
  below c. The golden README's "time after which abs(e1) < 0.05 stays" uses this definition.
* RMS e1 on [2, 10] s: sqrt(∫ e1² dt / 8 s), trapezoidal over the rows with 2 <= t <= 10
  (time-weighted, so a change of sampling rate inside the window does not bias it); None if
  the run does not reach 10 s.
* peak |U|, and the last row time at which |U_i| >= 0.95 u_M,i (u_M from the run's parameters).
* peak |T_d|; peak and final ‖Ŵ1‖, ‖Ŵ2‖.

Verdicts (yes/no), each with its criterion stated in the output:

* ``within_bounds``: the run completed and every joint's min margin is > 0.
* ``convergence_2s``: max |e1,i| over t >= 2 s is < 0.05 for every joint.
* ``saturation_at_start``: every joint's |U_i| reaches 0.95 u_M,i at some row with t <= 0.1 s.
* ``nn_bounded``: ‖Ŵ1‖ and ‖Ŵ2‖ are finite at every row, and neither grows at the end: the max
  over the last 20 % of the run is <= 1.1 x the max over the first 80 %.
* ``near_bounds`` (claimed for case 2): every min margin is > 0 and < 1e-3 (docs/model.md §3:
  "margins of a few 1e-4").

Every verdict is computed for every case; each carries ``claimed`` (whether the paper makes that
claim for that case, :data:`PAPER_CLAIMS`), and the summary prints the unclaimed ones in
parentheses.

The 0.01 settle time is reported as a figure, not a verdict.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from typing import Any, Mapping

import numpy as np

N_JOINTS = 3
SAT_FRACTION = 0.95
START_WINDOW = 0.1  # s: "at the start"
CONVERGENCE_FROM = 2.0  # s
CONVERGENCE_BAND = 0.05
FINE_BAND = 0.01
RMS_WINDOW = (2.0, 10.0)
NEAR_BOUND = 1e-3
TAIL_FRACTION = 0.2
TAIL_GROWTH = 1.1

Data = Mapping[str, np.ndarray]

CLAIM_TEXT = {
    "within_bounds": "joints stay within the time-varying bounds over the whole run",
    "convergence_2s": "errors converge: abs(e1) < 0.05 from 2 s on",
    "saturation_at_start": "voltages saturate at the start",
    "nn_bounded": "NN weight norms stay bounded",
    "near_bounds": "errors ride close to the bounds without crossing them",
}
CLAIM_CRITERION = {
    "within_bounds": "run completed and min over t of min(k_upper - q, q - k_lower) > 0 for every joint",
    "convergence_2s": f"max abs(e1_i) over t >= {CONVERGENCE_FROM:g} s < {CONVERGENCE_BAND:g} for every joint",
    "saturation_at_start": f"abs(U_i) >= {SAT_FRACTION:g} u_M,i at some t <= {START_WINDOW:g} s, every joint",
    "nn_bounded": (f"‖Ŵ1‖, ‖Ŵ2‖ finite at every row and max over the last {TAIL_FRACTION:.0%} of the run "
                   f"<= {TAIL_GROWTH:g} x max over the rest"),
    "near_bounds": f"0 < min margin < {NEAR_BOUND:g} for every joint (docs/model.md §3: a few 1e-4)",
}
#: Which claims the paper makes for which case. Section 4.1 (Figs. 3-6) claims bounds, convergence
#: within 2 s, saturated voltages and bounded weights; Section 4.2 (Figs. 7-9: positions, errors,
#: τ_d) claims bounds, tracking, and errors growing close to the bounds without crossing them --
#: it says nothing of voltage saturation or of the weights. Every verdict is computed for every
#: case; the ones not claimed for a case are reported as such, not hidden.
PAPER_CLAIMS = {
    "case1": ["within_bounds", "convergence_2s", "saturation_at_start", "nn_bounded"],
    "case2": ["within_bounds", "convergence_2s", "near_bounds"],
}


def settle_time(t: np.ndarray, e: np.ndarray, band: float) -> float | None:
    """Earliest row time after which |e| < band at every row; None if the last row is not (or
    there are no rows)."""
    if len(t) == 0:
        return None
    bad = np.nonzero(~(np.abs(e) < band))[0]  # NaN counts as bad
    if len(bad) == 0:
        return float(t[0])
    last = bad[-1]
    return None if last + 1 >= len(t) else float(t[last + 1])


def rms_window(t: np.ndarray, e: np.ndarray, t0: float, t1: float) -> float | None:
    """Time-weighted RMS of e over [t0, t1] (trapezoid over the rows inside); None if not covered."""
    tol = 1e-9 * max(1.0, t1)
    if len(t) == 0 or t[0] > t0 + tol or t[-1] < t1 - tol:
        return None
    w = (t >= t0 - tol) & (t <= t1 + tol)
    tw, ew = t[w], e[w]
    if len(tw) < 2:
        return None
    return float(math.sqrt(np.trapezoid(ew * ew, tw) / (tw[-1] - tw[0])))


@dataclass
class CaseClaims:
    """Metrics and verdicts of one run."""

    name: str
    joints: list[dict[str, Any]]
    weights: dict[str, float | None]
    claims: list[dict[str, Any]]
    run: dict[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "run": self.run, "joints": self.joints, "weights": self.weights,
                "claims": self.claims}


def _f(x: Any) -> float | None:
    """A float for the JSON, None where there is no finite value (no row, or NaN)."""
    return None if x is None or not math.isfinite(float(x)) else float(x)


def _extreme(t: np.ndarray, x: np.ndarray, pick) -> tuple[float | None, float | None]:
    """(value, time) of ``pick`` (np.nanargmin / np.nanargmax) over the finite rows; (None, None)
    when there is none."""
    finite = np.isfinite(x)
    if not finite.any():
        return None, None
    i = int(pick(np.where(finite, x, np.nan)))
    return float(x[i]), float(t[i])


def _max_where(x: np.ndarray, rows: np.ndarray) -> float | None:
    """max of x over the selected rows, None when none is selected."""
    return _f(np.max(x[rows])) if rows.any() else None


def _joint_metrics(data: Data, t: np.ndarray, j: int, u_M: float) -> dict[str, Any]:
    q, e1 = np.asarray(data[f"q{j}"], dtype=float), np.asarray(data[f"e1_{j}"], dtype=float)
    ku, kl = np.asarray(data[f"k_upper{j}"], dtype=float), np.asarray(data[f"k_lower{j}"], dtype=float)
    absU = np.abs(np.asarray(data[f"U{j}"], dtype=float))
    absTd = np.abs(np.asarray(data[f"T_d{j}"], dtype=float))
    upper, lower = ku - q, q - kl
    margin = np.minimum(upper, lower)
    min_margin, min_margin_time = _extreme(t, margin, np.nanargmin)
    side = None
    if min_margin_time is not None:
        i = int(np.searchsorted(t, min_margin_time))
        side = "upper" if upper[i] <= lower[i] else "lower"
    peak_U, peak_U_time = _extreme(t, absU, np.nanargmax)
    peak_Td, peak_Td_time = _extreme(t, absTd, np.nanargmax)
    near_sat = np.nonzero(absU >= SAT_FRACTION * u_M)[0]
    xi = data.get(f"xi{j}")
    return {
        "joint": j,
        "xi0": _f(xi[0]) if xi is not None and len(xi) else None,
        "min_margin": min_margin,
        "min_margin_time": min_margin_time,
        "min_margin_side": side,
        "max_abs_e1_after_2s": _max_where(np.abs(e1), t >= CONVERGENCE_FROM - 1e-12),
        "settle_0.05": settle_time(t, e1, CONVERGENCE_BAND),
        "settle_0.01": settle_time(t, e1, FINE_BAND),
        "rms_e1_2_10": rms_window(t, e1, *RMS_WINDOW),
        "peak_abs_U": peak_U,
        "peak_abs_U_time": peak_U_time,
        "u_M": float(u_M),
        "last_time_U_within_5pct_of_u_M": float(t[near_sat[-1]]) if len(near_sat) else None,
        "max_abs_U_first_0.1s": _max_where(absU, t <= START_WINDOW + 1e-12),
        "peak_abs_T_d": peak_Td,
        "peak_abs_T_d_time": peak_Td_time,
    }


def _weight_metrics(data: Data, t: np.ndarray) -> tuple[dict[str, float | None], bool, bool]:
    """Peaks, finals and the tail/head ratio of both norms; (metrics, all finite, tail ok).
    The tail check needs rows on both sides of the 80 % cut: a run too short for it fails it."""
    weights: dict[str, float | None] = {}
    finite_w, tail_ok = True, True
    t_end = float(t[-1]) if len(t) else 0.0
    for w in ("W1_norm", "W2_norm"):
        x = np.asarray(data[w], dtype=float)
        finite_w &= bool(np.all(np.isfinite(x)))
        weights[f"{w}_peak"], weights[f"{w}_peak_time"] = _extreme(t, x, np.nanargmax)
        weights[f"{w}_final"] = _f(x[-1]) if len(x) else None
        head, tail = _head_and_tail(t, t_end, x)
        if len(head) and len(tail):
            hmax, tmax = float(np.max(head)), float(np.max(tail))
            tail_ok &= bool(tmax <= TAIL_GROWTH * hmax)
            weights[f"{w}_tail_max_over_head_max"] = _f(tmax / hmax) if hmax > 0 else None
        else:
            tail_ok = False
            weights[f"{w}_tail_max_over_head_max"] = None
    return weights, finite_w and len(t) > 0, tail_ok


def _head_and_tail(t: np.ndarray, t_end: float, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """x over the first 80 % of the run's time span and over the last 20 %."""
    if len(t) == 0:
        return x[:0], x[:0]
    cut = t[0] + (1 - TAIL_FRACTION) * (t_end - t[0])
    return x[t < cut], x[t >= cut]


def _show(x: float | None, spec: str, missing: str = "not reached") -> str:
    return missing if x is None else f"{x:{spec}}"


def compute_claims(
    data: Data,
    name: str,
    u_M: tuple[float, ...],
    *,
    completed: bool = True,
    stop_time: float | None = None,
    run_info: dict[str, Any] | None = None,
    claims: list[str] | None = None,
) -> CaseClaims:
    """Metrics per joint and the yes/no claims for one case.

    ``u_M``: the voltage limits u_M,1..3 the run used (the saturation claim compares with them).
    ``completed``: whether the run reached its stop time (a stopped run fails within_bounds).
    ``claims``: which verdicts to give (default: the paper's for ``name``, else all).
    Any number of rows is accepted, none included: a metric whose window was not reached is
    None ("not reached" in the Markdown), and a verdict that cannot be decided is "no".
    """
    t = np.asarray(data["time"], dtype=float)
    t_end = float(t[-1]) if len(t) else 0.0
    joints = [_joint_metrics(data, t, j, u_M[j - 1]) for j in range(1, N_JOINTS + 1)]
    weights, finite_w, tail_ok = _weight_metrics(data, t)

    margins = [jd["min_margin"] for jd in joints]
    stopped = "" if completed else (f"; run STOPPED at t = {t_end:.6g} s" if len(t) else
                                    "; run STOPPED before its first row")
    after_2s = [jd["max_abs_e1_after_2s"] for jd in joints]
    first_U = [jd["max_abs_U_first_0.1s"] for jd in joints]
    ratios = [weights[f"{w}_tail_max_over_head_max"] for w in ("W1_norm", "W2_norm")]
    verdicts = {
        "within_bounds": (completed and all(m is not None and m > 0 for m in margins),
                          "min margins " + ", ".join(_show(m, ".4g") for m in margins) + stopped),
        "convergence_2s": (all(e is not None and e < CONVERGENCE_BAND for e in after_2s),
                           "max abs(e1) after 2 s: " + ", ".join(_show(e, ".3g") for e in after_2s)),
        "saturation_at_start": (all(u is not None and u >= SAT_FRACTION * jd["u_M"] for u, jd in zip(first_U, joints)),
                                "max abs(U) in the first 0.1 s: " + ", ".join(
                                    f"{u:.4g}/{jd['u_M']:g} V" if u is not None else f"not reached (u_M {jd['u_M']:g} V)"
                                    for u, jd in zip(first_U, joints))),
        "nn_bounded": (bool(finite_w and tail_ok),
                       f"finite: {'yes' if finite_w else 'no'}; tail/head max ratio "
                       f"{_show(ratios[0], '.3g', 'not reached')} (W1), {_show(ratios[1], '.3g', 'not reached')} (W2)"),
        "near_bounds": (completed and all(m is not None and 0 < m < NEAR_BOUND for m in margins),
                        "min margins " + ", ".join(_show(m, ".3g") for m in margins) + stopped),
    }
    chosen = claims if claims is not None else PAPER_CLAIMS.get(name, list(CLAIM_TEXT))
    claim_list = [{"id": c, "claim": CLAIM_TEXT[c], "criterion": CLAIM_CRITERION[c], "claimed": c in chosen,
                   "holds": bool(verdicts[c][0]), "detail": verdicts[c][1]}
                  for c in [*chosen, *(c for c in CLAIM_TEXT if c not in chosen)]]
    info = dict(run_info or {})
    info.setdefault("completed", completed)
    info.setdefault("t_end", t_end if len(t) else None)
    info.setdefault("rows", int(len(t)))
    if stop_time is not None:
        info.setdefault("stop_time", stop_time)
    return CaseClaims(name=name, joints=joints, weights=weights, claims=claim_list, run=info)


def voltage_limits(parameters: Mapping[str, Any]) -> tuple[float, ...]:
    """u_M,1..3 from a unit's parameter values (a run's ``parameters["controller"]``, which
    holds every parameter: the FMU's start value or the scenario's override)."""
    try:
        return tuple(float(parameters[f"u_M[{j}]"]) for j in range(1, N_JOINTS + 1))
    except KeyError as e:
        raise KeyError(f"the controller parameters hold no {e.args[0]}: cannot judge the voltage saturation") from None


def claims_from_result(result: Any) -> CaseClaims:
    """compute_claims for a :class:`cosim.driver.RunResult` (u_M from the run's parameters)."""
    dt = np.diff(result.time)
    info = {
        "status": result.status, "message": result.message, "step_size": result.step_size,
        "ordering": result.ordering, "wall_time_s": round(result.wall_time, 3),
        "sampling": (f"every step for t < {result.fine_until:g} s, then every {result.record_every} step(s) "
                     f"({result.record_every * result.step_size:g} s); metrics over these rows"),
        "min_row_spacing": float(dt.min()) if len(dt) else None,
        "max_row_spacing": float(dt.max()) if len(dt) else None,
    }
    return compute_claims(result.columns, result.name, voltage_limits(result.parameters["controller"]),
                          completed=result.ok, stop_time=result.stop_time, run_info=info)


# ---------------------------------------------------------------------------------------------
# Output
# ---------------------------------------------------------------------------------------------


def _fmt(x: Any, spec: str, unit: str = "", has_rows: bool = True) -> str:
    """A metric for the table; None is "never" for a time that did not occur in the recorded
    rows, and "not reached" for a window the run did not reach (or when there are no rows)."""
    if x is None:
        return "never" if unit == " s" and has_rows else "not reached"
    return f"{x:{spec}}{unit}"


_ROWS = [
    ("ξ(0)", "xi0", ".3f", ""),
    ("min margin to the bounds (whole run)", "min_margin", ".4g", ""),
    ("  at t", "min_margin_time", ".3f", " s"),
    ("max abs(e1) for t ≥ 2 s", "max_abs_e1_after_2s", "#.3g", ""),
    ("time after which abs(e1) < 0.05 stays", "settle_0.05", ".3f", " s"),
    ("time after which abs(e1) < 0.01 stays", "settle_0.01", ".3f", " s"),
    ("RMS e1 on [2, 10] s", "rms_e1_2_10", "#.3g", ""),
    ("peak abs(U)", "peak_abs_U", ".3f", " V"),
    ("last time abs(U) ≥ 0.95 u_M", "last_time_U_within_5pct_of_u_M", ".4f", " s"),
    ("peak abs(T_d)", "peak_abs_T_d", ".4f", " A"),
]


def case_markdown(cc: CaseClaims) -> str:
    """One case: a metrics table (joints as columns), the weight norms, the verdicts."""
    run = cc.run
    lines = [f"## {cc.name}", ""]
    has_rows = run.get("rows", 1) > 0
    if run.get("completed", True):
        status = "completed"
    elif has_rows:
        status = f"**STOPPED** at t = {run['t_end']:.6g} s"
    else:
        status = "**STOPPED** before its first row"
    desc = [f"run {status}"]
    if "step_size" in run:
        desc.append(f"h = {run['step_size']:g} s, {run.get('ordering', '')}")
    if "wall_time_s" in run:
        desc.append(f"loop wall time {run['wall_time_s']:.2f} s")
    if "sampling" in run:
        desc.append(f"sampling: {run['sampling']}")
    lines += ["; ".join(desc) + ".", ""]
    if run.get("message"):
        lines += [f"> {run['message']}", ""]
    lines += ["| | joint 1 | joint 2 | joint 3 |", "| --- | --- | --- | --- |"]
    for label, key, spec, unit in _ROWS:
        lines.append(f"| {label} | " + " | ".join(_fmt(jd[key], spec, unit, has_rows) for jd in cc.joints) + " |")
    w = cc.weights
    norms = [f"‖Ŵ{n}‖ peaks at {_fmt(w[f'W{n}_norm_peak'], '.4g', '', has_rows)} "
             f"(t = {_fmt(w[f'W{n}_norm_peak_time'], '.3f', ' s', has_rows)}) and ends at "
             f"{_fmt(w[f'W{n}_norm_final'], '.4g', '', has_rows)}" for n in (1, 2)]
    lines += ["", "; ".join(norms) + "." if has_rows else "No rows: the weight norms were not recorded.", "",
              "| claim of the paper | holds | criterion | measured |", "| --- | --- | --- | --- |"]
    for c in cc.claims:
        verdict = f"**{'yes' if c['holds'] else 'no'}**" if c["claimed"] else \
            f"({'yes' if c['holds'] else 'no'}; not claimed for this case)"
        lines.append(f"| {c['claim']} | {verdict} | {c['criterion']} | {c['detail']} |")
    return "\n".join(lines) + "\n"


def write_claims(cases: list[CaseClaims], md_path: str, json_path: str, title: str = "Claims of the paper, measured") -> str:
    """Write claims.md and claims.json; returns the Markdown."""
    parts = [f"# {title}", "",
             "Metrics over the recorded rows (see each case's sampling); definitions in `cosim/claims.py`.", ""]
    parts += [case_markdown(c) for c in cases]
    md = "\n".join(parts)
    with open(md_path, "w", encoding="utf-8") as f:
        f.write(md)
    with open(json_path, "w", encoding="utf-8") as f:
        json.dump({"definitions": {k: CLAIM_CRITERION[k] for k in CLAIM_TEXT},
                   "cases": {c.name: c.to_dict() for c in cases}}, f, indent=2)
    return md
