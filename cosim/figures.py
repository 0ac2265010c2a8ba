"""Figures equivalent to the paper's Figs. 3-9, from recorded (or golden) columns.

Per case (``<name>_<figure>.png``):

* ``positions``  -- Fig. 3 / 7: q_i with the bounds k̄_o,i (k_upper), k̲_o,i (k_lower) and x_d,i.
* ``inputs``     -- Fig. 4 / 9: desired (saturated) currents T_d,i and voltages U_i with ±u_M.
* ``errors_e1``  -- Fig. 5a / 8: e1,i with its barriers k_upper - x_d and k_lower - x_d.
* ``errors_e2``  -- Fig. 5b: velocity errors e2,i.
* ``weights``    -- Fig. 6: ‖Ŵ1‖, ‖Ŵ2‖ (Frobenius).
* ``zoom``       -- the first 0.3 s, where the transient is: q with bounds, e1 with barriers, U.

Matplotlib with the Agg backend (no display needed).
"""

from __future__ import annotations

from pathlib import Path
from typing import Mapping

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

Data = Mapping[str, np.ndarray]
POS_UNIT = ("rad", "rad", "m")  # joint 3 is prismatic
VEL_UNIT = ("rad/s", "rad/s", "m/s")
ZOOM_END = 0.3  # s
FIGURES = ("positions", "inputs", "errors_e1", "errors_e2", "weights", "zoom")


def _window(t: np.ndarray, t1: float | None) -> slice:
    if t1 is None:
        return slice(None)
    return slice(0, int(np.searchsorted(t, t1, side="right")))


def _finish(fig: Figure, title: str) -> Figure:
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def fig_positions(d: Data, name: str, t1: float | None = None) -> Figure:
    t = d["time"]
    w = _window(t, t1)
    fig, axes = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    for j, ax in enumerate(axes, start=1):
        ax.plot(t[w], d[f"q{j}"][w], label=f"q{j}", lw=1.4)
        ax.plot(t[w], d[f"x_d{j}"][w], "--", label=f"x_d{j}", lw=1.0)
        ax.plot(t[w], d[f"k_upper{j}"][w], "r:", label="upper bound k̄_o", lw=1.2)
        ax.plot(t[w], d[f"k_lower{j}"][w], "m:", label="lower bound k̲_o", lw=1.2)
        ax.set_ylabel(f"q{j} [{POS_UNIT[j - 1]}]")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=8, ncol=4)
    axes[-1].set_xlabel("time [s]")
    return _finish(fig, f"{name}: joint positions with upper and lower bounds (paper Fig. 3 / 7)")


def fig_inputs(d: Data, name: str, u_M: tuple[float, ...], t1: float | None = None) -> Figure:
    t = d["time"]
    w = _window(t, t1)
    fig, axes = plt.subplots(3, 2, figsize=(12, 8), sharex=True)
    for j in range(1, 4):
        a, b = axes[j - 1]
        a.plot(t[w], d[f"T_d{j}"][w], label=f"T_d{j}", lw=1.0)
        a.set_ylabel(f"T_d{j} [A]")
        b.plot(t[w], d[f"U{j}"][w], label=f"U{j}", lw=1.0, color="C1")
        b.axhline(u_M[j - 1], color="k", ls=":", lw=0.8, label="±u_M")
        b.axhline(-u_M[j - 1], color="k", ls=":", lw=0.8)
        b.set_ylabel(f"U{j} [V]")
        for ax in (a, b):
            ax.grid(True, alpha=0.3)
            ax.legend(loc="upper right", fontsize=8)
    axes[0][0].set_title("desired currents T_d (saturated τ_d)")
    axes[0][1].set_title("armature voltages U (saturated u)")
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    return _finish(fig, f"{name}: control inputs (paper Fig. 4 / 9)")


def fig_errors_e1(d: Data, name: str, t1: float | None = None) -> Figure:
    t = d["time"]
    w = _window(t, t1)
    fig, axes = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    for j, ax in enumerate(axes, start=1):
        ax.plot(t[w], d[f"e1_{j}"][w], label=f"e1_{j}", lw=1.2)
        ax.plot(t[w], (d[f"k_upper{j}"] - d[f"x_d{j}"])[w], "r:", label="k_upper − x_d (k_m)", lw=1.2)
        ax.plot(t[w], (d[f"k_lower{j}"] - d[f"x_d{j}"])[w], "m:", label="k_lower − x_d (−k_n)", lw=1.2)
        ax.set_ylabel(f"e1_{j} [{POS_UNIT[j - 1]}]")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=8, ncol=3)
    axes[-1].set_xlabel("time [s]")
    return _finish(fig, f"{name}: position errors e1 with their barriers (paper Fig. 5a / 8)")


def fig_errors_e2(d: Data, name: str, t1: float | None = None) -> Figure:
    t = d["time"]
    w = _window(t, t1)
    fig, axes = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    for j, ax in enumerate(axes, start=1):
        ax.plot(t[w], d[f"e2_{j}"][w], label=f"e2_{j} = q̇{j} − α{j}", lw=1.0)
        ax.set_ylabel(f"e2_{j} [{VEL_UNIT[j - 1]}]")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=8)
    axes[-1].set_xlabel("time [s]")
    return _finish(fig, f"{name}: velocity errors e2 (paper Fig. 5b)")


def fig_weights(d: Data, name: str, t1: float | None = None) -> Figure:
    t = d["time"]
    w = _window(t, t1)
    fig, ax = plt.subplots(1, 1, figsize=(9, 4.5))
    ax.plot(t[w], d["W1_norm"][w], label="‖Ŵ1‖ (desired-current network)")
    ax.plot(t[w], d["W2_norm"][w], label="‖Ŵ2‖ (voltage network)")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("Frobenius norm [-]")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right")
    return _finish(fig, f"{name}: norms of the RBF NN weights (paper Fig. 6)")


def fig_zoom(d: Data, name: str, u_M: tuple[float, ...], t1: float = ZOOM_END) -> Figure:
    t = d["time"]
    w = _window(t, t1)
    fig, axes = plt.subplots(3, 3, figsize=(14, 8), sharex=True)
    for j in range(1, 4):
        a, b, c = axes[j - 1]
        a.plot(t[w], d[f"q{j}"][w], label=f"q{j}")
        a.plot(t[w], d[f"x_d{j}"][w], "--", label=f"x_d{j}")
        a.plot(t[w], d[f"k_upper{j}"][w], "r:", label="k̄_o")
        a.plot(t[w], d[f"k_lower{j}"][w], "m:", label="k̲_o")
        a.set_ylabel(f"q{j} [{POS_UNIT[j - 1]}]")
        b.plot(t[w], d[f"e1_{j}"][w], label=f"e1_{j}")
        b.plot(t[w], (d[f"k_upper{j}"] - d[f"x_d{j}"])[w], "r:", label="k_m")
        b.plot(t[w], (d[f"k_lower{j}"] - d[f"x_d{j}"])[w], "m:", label="−k_n")
        b.set_ylabel(f"e1_{j} [{POS_UNIT[j - 1]}]")
        c.plot(t[w], d[f"U{j}"][w], color="C1", label=f"U{j}")
        c.axhline(u_M[j - 1], color="k", ls=":", lw=0.8, label="±u_M")
        c.axhline(-u_M[j - 1], color="k", ls=":", lw=0.8)
        c.set_ylabel(f"U{j} [V]")
        for ax in (a, b, c):
            ax.grid(True, alpha=0.3)
            ax.legend(loc="best", fontsize=7)
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    return _finish(fig, f"{name}: first {t1:g} s (positions, position errors, voltages)")


def build_figures(d: Data, name: str, u_M: tuple[float, ...]) -> dict[str, Figure]:
    """Every figure of one case, as matplotlib Figures (the caller closes them); ``u_M`` are the
    run's voltage limits (drawn as ±u_M)."""
    return {
        "positions": fig_positions(d, name),
        "inputs": fig_inputs(d, name, u_M),
        "errors_e1": fig_errors_e1(d, name),
        "errors_e2": fig_errors_e2(d, name),
        "weights": fig_weights(d, name),
        "zoom": fig_zoom(d, name, u_M, ZOOM_END),
    }


def write_figures(d: Data, name: str, out_dir: str | Path, u_M: tuple[float, ...],
                  dpi: int = 120) -> dict[str, Path]:
    """Write ``<out_dir>/<name>_<figure>.png`` for every figure; returns the paths."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    paths: dict[str, Path] = {}
    for key, fig in build_figures(d, name, u_M).items():
        p = out_dir / f"{name}_{key}.png"
        fig.savefig(p, dpi=dpi)
        plt.close(fig)
        paths[key] = p
    return paths
