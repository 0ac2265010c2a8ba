"""The figures of one Monte-Carlo run, from its rows (every communication point), with
``cosim/claims.py``'s functions: the nominal run's figures are the claims' figures.

Per joint i: ``min_margin[i]`` (min over the rows of min(k_upper - q, q - k_lower)),
``max_abs_e1_after_2s[i]``, ``rms_e1[i]`` (time-weighted RMS of e1 on [2 s, stop]; NaN when the
run did not reach its stop time) and ``peak_abs_U[i]``; over the joints, ``min_xi_margin``
(min of 1 - |xi|) and ``xi0[i]`` (xi at t = 0). A figure whose window holds no row is NaN.

A run the controller stopped at a communication point (|xi| >= 1, bounds that do not enclose
the reference, a non-finite value) has one more row than it recorded: the failing point, with
the plant's q measured there and the bounds of eq. (33) at that time (:func:`bounds_at`, the
controller's own formula), so the margins include the point where the bound was reached
(<= 0 there). The controller publishes nothing at that point (its outputs keep their last good
values), so U and the other controller columns of that row are NaN.
"""

from __future__ import annotations

import math
from typing import Any, Mapping

import numpy as np

from ..claims import CONVERGENCE_FROM, N_JOINTS, compute_claims, rms_window

JOINTS = range(1, N_JOINTS + 1)
PER_JOINT = ("min_margin", "max_abs_e1_after_2s", "rms_e1", "peak_abs_U")
#: The figure columns of runs.parquet, in order.
FIGURE_COLUMNS = [f"{name}[{j}]" for name in PER_JOINT for j in JOINTS] + ["min_xi_margin"] + \
    [f"xi0[{j}]" for j in JOINTS]
#: exp() arguments are clamped there by the controller (reference.rs, EXP_ARG_MAX).
_EXP_ARG_MAX = 690.0


def _exp_clamped(x: float) -> float:
    return math.exp(min(x, _EXP_ARG_MAX))


def bounds_at(t: float, controller: Mapping[str, Any], joint: int) -> tuple[float, float, float]:
    """(x_d, k_lower, k_upper) of joint ``joint`` at time t: the built-in reference and eq. (33),
    k_upper = a_u e^-t + x_d + a_o, k_lower = -a_l e^-t + x_d - a_o, with x_d = amp sin(freq t)
    exp(-decay t), evaluated in the controller's order of operations (reference.rs)."""
    widening = _exp_clamped(-t)
    amp, freq, decay = (float(controller[f"{p}[{joint}]"]) for p in ("traj_amp", "traj_freq", "traj_decay"))
    x_d = amp * math.sin(freq * t) * _exp_clamped(-decay * t)
    a_u, a_l, a_o = (float(controller[f"{p}[{joint}]"]) for p in ("a_u", "a_l", "a_o"))
    return x_d, -(a_l * widening) + x_d - a_o, a_u * widening + x_d + a_o


def failing_row(columns: Mapping[str, np.ndarray], t: float, plant_values: Mapping[str, float],
                controller: Mapping[str, Any]) -> dict[str, np.ndarray]:
    """``columns`` with the failing point appended (see the module's doc); NaN where nothing
    was computed there. Without the built-in reference the bounds are unknown: NaN too."""
    builtin = not controller.get("external_reference", False)
    extra: dict[str, float] = {name: math.nan for name in columns}
    extra["time"] = t
    extra.update(plant_values)
    for j in JOINTS:
        if not builtin:
            continue
        x_d, lower, upper = bounds_at(t, controller, j)
        q = plant_values[f"q{j}"]
        e1 = q - x_d
        side = upper - x_d if e1 > 0 else x_d - lower
        extra.update({f"x_d{j}": x_d, f"k_lower{j}": lower, f"k_upper{j}": upper, f"e1_{j}": e1,
                      f"xi{j}": e1 / side if side != 0 else math.copysign(math.inf, e1)})
    return {name: np.append(col, extra[name]) for name, col in columns.items()}


def _nan(x: float | None) -> float:
    return math.nan if x is None else float(x)


def run_figures(columns: Mapping[str, np.ndarray], completed: bool, stop_time: float,
                u_M: tuple[float, ...]) -> dict[str, float]:
    """The figure columns of one run (FIGURE_COLUMNS), NaN where there is none."""
    t = np.asarray(columns["time"], dtype=float)
    figures = {name: math.nan for name in FIGURE_COLUMNS}
    if len(t) == 0:
        return figures
    cc = compute_claims(columns, "run", u_M, completed=completed, stop_time=stop_time, claims=[])
    xi_peak = -math.inf
    for jd in cc.joints:
        j = jd["joint"]
        figures[f"min_margin[{j}]"] = _nan(jd["min_margin"])
        figures[f"max_abs_e1_after_2s[{j}]"] = _nan(jd["max_abs_e1_after_2s"])
        figures[f"peak_abs_U[{j}]"] = _nan(jd["peak_abs_U"])
        if stop_time > CONVERGENCE_FROM:
            figures[f"rms_e1[{j}]"] = _nan(rms_window(t, np.asarray(columns[f"e1_{j}"], dtype=float),
                                                      CONVERGENCE_FROM, stop_time))
        xi = np.abs(np.asarray(columns[f"xi{j}"], dtype=float))
        computed = xi[~np.isnan(xi)]  # an infinite xi (a bound of zero width) counts
        if len(computed):
            xi_peak = max(xi_peak, float(np.max(computed)))
        figures[f"xi0[{j}]"] = _nan(jd["xi0"])
    figures["min_xi_margin"] = 1.0 - xi_peak if xi_peak > -math.inf else math.nan
    return figures
