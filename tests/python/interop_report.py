"""Measure what docs/masters.md reports: ``.venv/bin/python tests/python/interop_report.py``.

Runs case 1 (10 s, h = 1e-4) in every master on target/fmu/*.fmu (build them with ``cargo fmu``),
compares each with our driver like for like, probes which statuses each master honours, runs
case 1 at h = 1e-3 (where the controller stops with fmi2Error) in each, and prints Markdown
tables. Takes about two minutes.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import interop_tools as it  # noqa: E402

ROOT = it.REPO_ROOT
P, C = ROOT / "target" / "fmu" / "fmu_plant.fmu", ROOT / "target" / "fmu" / "fmu_controller.fmu"
PLANT_ONLY = [f"{c}{i}" for c in ("q", "qdot", "I") for i in it.JOINTS]


def fmt(x: float) -> str:
    return "0 (bit-equal)" if x == 0 else f"{x:.2g}"


def main() -> int:
    tmp = Path(tempfile.mkdtemp(prefix="interop_report_"))
    gs = it.run_driver(P, C, ordering="gauss-seidel")
    jac = it.run_driver(P, C, ordering="jacobi")
    ssp = tmp / "closed_loop.ssp"
    from cosim.ssp import build_ssp

    build_ssp(P.parent, ssp)
    runs = [
        ("libcosim", it.run_libcosim(P, C), jac, None),
        ("libcosim (SSP)", it.run_libcosim(P, C, ssp=ssp), jac, None),
        ("Ecos", it.run_ecos(P, C), jac, PLANT_ONLY),
        ("fmucontainer + fmpy", it.run_container(it.build_container(P, C, tmp / "container")), jac, None),
        ("fmpy.ssp", it.run_fmpy_ssp(ssp), jac, None),
        ("our driver, jacobi", jac, gs, None),
    ]
    print("| master | version | completed | max abs(xi) | U sign changes (joint 1) | vs | max abs(dq) t<2 s | "
          "max abs(dq) t>=2 s | max abs(dU) | loop wall s |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for name, run, ref, signals in runs:
        d = it.compare(run.columns, ref.columns, signals=signals)
        vs = "driver GS" if ref is gs else "driver jacobi"
        du = fmt(d["U"]) if "U" in d else "n/a (see text)"
        print(f"| {name} | {run.version} | {run.completed} | {it.constraints_held(run.columns):.6f} | "
              f"{it.sign_changes(run['U1'])} | {vs} | {fmt(d['q_before'])} | {fmt(d['q_after'])} | {du} | "
              f"{run.wall_time:.2f} |")
    print(f"\nour driver, Gauss-Seidel: U1 sign changes {it.sign_changes(gs['U1'])}, "
          f"max abs(xi) {it.constraints_held(gs.columns):.6f}, loop {gs.wall_time:.2f} s")

    ref0 = it.run_reference_jacobi(P, C, zero_start=True, accumulate_time=True)
    d0 = it.compare(runs[4][1].columns, ref0.columns)
    print(f"fmpy.ssp vs our Jacobi loop with its zero start and t += h: q {fmt(d0['q'])}, U {fmt(d0['U'])}")

    plant_alone, ctrl_alone = it.run_fmpy_alone(P), it.run_fmpy_alone(C)
    print(f"fmpy.simulate_fmu alone, 0.1 s: plant completed {plant_alone.completed} "
          f"(q(0.1) = {[round(float(plant_alone[f'q{i}'][-1]), 4) for i in it.JOINTS]}), controller completed "
          f"{ctrl_alone.completed} (max abs(xi) {it.constraints_held(ctrl_alone.columns):.4f})")

    print("\n| master | Warning | Discard | Error | Fatal |\n|---|---|---|---|---|")
    for master in ("driver", "libcosim", "ecos", "container", "fmpy"):
        cells = []
        for status in (1, 2, 3, 4):
            p = it.status_probe(master, P, C, status, tmp / "probes")
            cells.append(p.behaviour + ("" if p.completed or not p.reported or p.status == 1 else "; reports it"))
        print(f"| {master} | " + " | ".join(cells) + " |")

    print("\ncase 1 at h = 1e-3 (the controller refuses the step once a joint leaves its bounds):")
    for name, fn in (("our driver (jacobi)", lambda: it.run_driver(P, C, 2.0, 1e-3, "jacobi")),
                     ("libcosim", lambda: it.run_libcosim(P, C, 2.0, 1e-3)),
                     ("Ecos", lambda: it.run_ecos(P, C, 2.0, 1e-3)),
                     ("fmucontainer + fmpy", lambda: it.run_container(it.build_container(P, C, tmp / "c3", 1e-3),
                                                                       2.0, 1e-3))):
        r = fn()
        t = r.columns.get("time", np.array([np.nan]))
        print(f"- {name}: completed {r.completed}, last row t = {t[-1]:.4g} s; {r.message[:160]}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
