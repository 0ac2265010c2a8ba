"""What a person looks at after a study: the worst run, reproducible, and the figures.

``DIR/worst.toml``  the worst run as a scenario: the base scenario with the run's values
                    (floats written exactly), so ``python -m cosim run --scenario DIR/worst.toml``
                    repeats it bit for bit (the same FMU calls on fresh instances, which fmi2Reset
                    makes equal to the worker's reused ones).
``DIR/worst/``      that run through ``cosim.driver.run``: its CSV, figures, scenario, FMU log
                    and claims, as ``run`` writes them.
``DIR/margins.png`` the distribution of each joint's smallest margin to its bounds, and of
                    min(1 - |xi|), completed and failed runs apart.
``DIR/drivers.png`` min(1 - |xi|) against the sampled parameters that matter most (largest
                    Spearman correlation with the margin or with failing), failed runs marked;
                    with failures, the failure rate (and its exact 95 % interval) per decile
                    of each of them below.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .. import claims as claims_mod  # noqa: E402
from ..driver import run  # noqa: E402
from ..outputs import write_case_outputs  # noqa: E402
from ..scenario import Scenario, scenario_to_toml  # noqa: E402
from .metrics import JOINTS  # noqa: E402
from .study import WORKER_DIED, candidates, failure_interval  # noqa: E402
from .uncertainty import Uncertain, apply_values  # noqa: E402

WORST = "worst"
POS_UNIT = ("rad", "rad", "m")
MAX_DRIVERS = 6


def worst_scenario(base: Scenario, values: dict[str, Any], run_index: int, why: str, study: str) -> Scenario:
    sc = apply_values(base, values, name=WORST)
    sc.description = f"run {run_index} of the Monte-Carlo study in {study} ({why}); base: {base.name}"
    sc.source = "<worst run>"
    return sc


def write_worst(out: Path, plant_fmu: Path, controller_fmu: Path, base: Scenario, table, uncertain: list[Uncertain],
                worst: int, figures: bool = True) -> list[Path]:
    d = table.slice(worst, 1).to_pylist()[0]
    why = (f"stopped at t = {d['t_end']:.6g} s, the earliest failure" if not d["completed"]
           else f"completed; smallest min(1 - |xi|) = {d['min_xi_margin']:.4g}")
    sc = worst_scenario(base, {u.column: d[u.column] for u in uncertain}, worst, why, out.name)
    toml = out / f"{WORST}.toml"
    toml.write_text(scenario_to_toml(sc), encoding="utf-8")
    res = run(plant_fmu, controller_fmu, sc, progress=False)
    written = [toml, *write_case_outputs(res, out / WORST, 1e-3, figures=figures, scenario=sc)]
    cc = claims_mod.claims_from_result(res)
    claims_mod.write_claims([cc], str(out / WORST / "claims.md"), str(out / WORST / "claims.json"),
                            title=f"Worst run ({worst}) of the study in {out.name}")
    return written + [out / WORST / "claims.md", out / WORST / "claims.json"]


def _columns(table) -> dict[str, np.ndarray]:
    d = table.to_pydict()
    keep = np.array([m != WORKER_DIED for m in d["message"]], dtype=bool)
    return {k: np.asarray(v)[keep] for k, v in d.items()}


def margins_figure(out: Path, table) -> Path:
    c = _columns(table)
    failed = ~c["completed"].astype(bool)
    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5))
    panels = [(f"min_margin[{j}]", f"joint {j}: smallest margin to the bounds [{POS_UNIT[j - 1]}]") for j in JOINTS]
    panels.append(("min_xi_margin", "all joints: smallest 1 - |xi| (barrier coordinate)"))
    for ax, (col, title) in zip(axes.flat, panels):
        x = c[col].astype(float)
        ok = ~np.isnan(x)
        if ok.any():
            bins = np.histogram_bin_edges(x[ok], bins=40)
            ax.hist([x[ok & ~failed], x[ok & failed]], bins=bins, stacked=True, color=["tab:blue", "tab:red"],
                    label=[f"completed ({int((ok & ~failed).sum())})", f"failed ({int((ok & failed).sum())})"])
        ax.axvline(0.0, color="k", lw=0.8, ls="--")
        ax.set_title(title, fontsize=10)
        ax.set_ylabel("runs")
        ax.legend(fontsize=8)
    n, k = len(failed), int(failed.sum())
    lo, hi = failure_interval(k, n)
    rate = f"{k}/{n} runs failed" + (f" (95 % CI {lo:.2%} to {hi:.2%})" if n else "")
    fig.suptitle(f"Monte-Carlo study {out.name}: margins over {n} runs; {rate}", fontsize=11)
    fig.tight_layout()
    path = out / "margins.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def drivers_figure(out: Path, table, uncertain: list[Uncertain], drivers: list[dict[str, Any]]) -> Path | None:
    c = _columns(table)
    keep = np.array([m != WORKER_DIED for m in table.column("message").to_pylist()], dtype=bool)
    failed = ~c["completed"].astype(bool)
    xs = {name: x[keep] for name, x in candidates(table, uncertain).items()}
    logs = {u.column for u in uncertain if u.dist.kind == "log_uniform"}
    chosen = [d for d in drivers if d["parameter"] in xs][:MAX_DRIVERS]
    if not chosen:
        return None
    ncols = min(3, len(chosen))
    blocks = math.ceil(len(chosen) / ncols)
    per_block = 2 if failed.any() else 1
    fig, axes = plt.subplots(blocks * per_block, ncols, figsize=(4.6 * ncols, 3.4 * blocks * per_block), squeeze=False)
    for ax in axes.flat:
        ax.set_visible(False)
    margin = c["min_xi_margin"].astype(float)
    for i, d in enumerate(chosen):
        name = d["parameter"]
        x = xs[name]
        log = name in logs
        row, col = (i // ncols) * per_block, i % ncols
        ax = axes[row][col]
        ax.set_visible(True)
        ax.scatter(x[~failed], margin[~failed], s=6, alpha=0.5, color="tab:blue", label="completed")
        if failed.any():
            ax.scatter(x[failed], margin[failed], s=14, marker="x", color="tab:red", label="failed")
        ax.axhline(0.0, color="k", lw=0.8, ls="--")
        if log:
            ax.set_xscale("log")
        rho, rho_f = d["spearman_min_xi_margin"], d["spearman_failed"]
        title = name + (f": Spearman ρ = {rho:.2f} with the margin" if rho is not None else "")
        if rho_f is not None:
            title += f", {rho_f:.2f} with failing"
        ax.set_title(title, fontsize=9)
        ax.set_xlabel(name, fontsize=8)
        ax.set_ylabel("min(1 - |xi|)", fontsize=8)
        if i == 0:
            ax.legend(fontsize=7)
        if per_block == 2:
            ax = axes[row + 1][col]
            ax.set_visible(True)
            ok = ~np.isnan(x)
            xo, fo = x[ok], failed[ok]
            edges = np.unique(np.quantile(xo, np.linspace(0, 1, 11)))
            if len(edges) < 2:
                edges = np.array([xo.min(), xo.max() + 1])
            which = np.clip(np.searchsorted(edges, xo, side="right") - 1, 0, len(edges) - 2)
            mids, rates, los, his = [], [], [], []
            for b in range(len(edges) - 1):
                sel = which == b
                n, k = int(sel.sum()), int(fo[sel].sum())
                if n == 0:
                    continue
                lo, hi = failure_interval(k, n)
                mids.append(math.sqrt(edges[b] * edges[b + 1]) if log else 0.5 * (edges[b] + edges[b + 1]))
                rates.append(k / n)
                los.append(k / n - lo)
                his.append(hi - k / n)
            ax.errorbar(mids, rates, yerr=[los, his], fmt="o-", color="tab:red", capsize=3, ms=4)
            if log:
                ax.set_xscale("log")
            ax.set_ylim(-0.02, 1.02)
            ax.set_xlabel(name, fontsize=8)
            ax.set_ylabel("failure rate per decile\n(exact 95 % CI)", fontsize=8)
    fig.suptitle(f"Monte-Carlo study {out.name}: what drives the margin (strongest first)", fontsize=11)
    fig.tight_layout()
    path = out / "drivers.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
