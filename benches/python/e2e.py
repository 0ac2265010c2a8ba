"""The Python rows of the end-to-end benchmark (``cargo run --release -p fmu_benches --bin
end_to_end``, which runs this script once per row and reads the JSON line it prints last).

    python benches/python/e2e.py ROW --stop-time 10 --runs 5 --warmup 1 [--plant F] [--controller F]

Rows (each times only the stepping loop, set-up excluded, like the compiled rows):

``fmpy-driver``            our fmpy driver (``cosim.driver.run``, progress off), recording only the
                           last row (no per-step recording: the same work as the compiled masters)
``fmpy-driver-recording``  the same with the driver's default recording (every step at 1e-4)
``fmpy-bare``              the bare loop of the driver's six ctypes calls per step on the same FMUs
                           (no status checks, no bookkeeping)
``fmpy-floor-driver``      the driver on do-nothing mock FMUs (``tests/python/mocks``, "trivial"): the
                           per-step floor of the driver
``fmpy-floor-bare``        the bare loop on the do-nothing mocks: fmpy/ctypes' own per-call floor
``pythonfmu-fmpy``         the bare loop with the pythonfmu controller (``--controller``) and our plant
``numba``                  the numba sampled loop (benches/python/numba_loop.py), compile excluded
``libcosim``, ``ecos``, ``container``
                           the interoperability masters, through ``tests/python/interop_tools.py``
                           (the interoperability runners; they record every step with their own
                           observers). Skipped with the reason when that module or its master is
                           not available.

Helpers: ``build-mocks DIR``, ``build-pythonfmu DIR``, ``python-info``.

Output: one JSON object on the last line: ``{"times": [...], "steps": n, "q_end": [...],
"note": "..."}`` or ``{"skip": "reason"}``.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import sysconfig
import time
import traceback
from ctypes import c_double
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(HERE))

FMU_DIR = REPO / "target" / "fmu"
MEASURED = [f"{v}[{i}]" for v in ("q", "qd", "I") for i in (1, 2, 3)]
U_NAMES = [f"U[{i}]" for i in (1, 2, 3)]


def _scenario(stop_time: float):
    from cosim.scenario import builtin_scenario

    sc = builtin_scenario("case1")
    sc.stop_time = stop_time
    return sc


def _steps(stop_time: float, h: float = 1e-4) -> int:
    return int(round(stop_time / h))


# --- rows ------------------------------------------------------------------------------------


def driver(plant: Path, controller: Path, stop_time: float, recording: bool):
    from cosim.driver import run

    sc = _scenario(stop_time)
    n = _steps(stop_time)
    kwargs = {} if recording else {"record_every": n + 1, "fine_until": 0.0}

    def once():
        r = run(plant, controller, sc, progress=False, **kwargs)
        if not r.ok:
            raise RuntimeError(r.message)
        q_end = [float(r.columns[f"q{i}"][-1]) for i in (1, 2, 3)]
        return r.wall_time, q_end

    note = "default recording: every step (44 outputs)" if recording else "records the last row only"
    return once, n, note


def bare(plant: Path, controller: Path, stop_time: float):
    """The six calls of a Gauss-Seidel step, straight on the ctypes functions the driver binds."""
    from cosim.fmu import FmuLog, load_unit

    p_unit, c_unit = load_unit(plant, "plant"), load_unit(controller, "controller")
    n = _steps(stop_time)
    h = 1e-4
    p_out, c_in = p_unit.value_references(MEASURED), c_unit.value_references(MEASURED)
    c_u, p_u = c_unit.value_references(U_NAMES), p_unit.value_references(U_NAMES)
    buf9, buf3 = (c_double * 9)(), (c_double * 3)()

    def once():
        log = FmuLog()
        instances = []
        for unit in (p_unit, c_unit):
            inst = unit.instantiate(unit.role, log)
            instances.append(inst)
            inst.initialize(stop_time)
        cp, cc = (inst.handle for inst in instances)
        pGet, pSet, pStep = p_unit.GetReal, p_unit.SetReal, p_unit.DoStep
        cGet, cSet, cStep = c_unit.GetReal, c_unit.SetReal, c_unit.DoStep
        t0 = time.perf_counter()
        for k in range(n):
            t = k * h
            pGet(cp, p_out, 9, buf9)
            cSet(cc, c_in, 9, buf9)
            cGet(cc, c_u, 3, buf3)
            pSet(cp, p_u, 3, buf3)
            cStep(cc, t, h, 1)
            pStep(cp, t, h, 1)
        pGet(cp, p_out, 9, buf9)
        wall = time.perf_counter() - t0
        q_end = list(buf9[:3])
        for inst in instances:
            inst.free(terminate=True)
        if not all(math.isfinite(v) for v in q_end):
            raise RuntimeError("the bare loop produced a non-finite q")
        return wall, q_end

    return once, n, "6 ctypes calls per step, no status checks"


def numba_row(stop_time: float):
    import numba_loop

    t0 = time.perf_counter()
    numba_loop.warm_up()
    compile_s = time.perf_counter() - t0

    def once():
        _t, q, wall = numba_loop.simulate(stop_time=stop_time)
        return wall, [float(v) for v in q[-1]]

    return once, _steps(stop_time), f"JIT compile/cache load {compile_s:.1f} s, excluded"


def interop(master: str, plant: Path, controller: Path, stop_time: float):
    sys.path.insert(0, str(REPO / "tests" / "python"))
    try:
        import interop_tools  # the interoperability runners (tests/python/interop_tools.py)
    except Exception as e:  # noqa: BLE001 - any import problem is a skip with its reason
        return None, f"tests/python/interop_tools.py not importable: {e}"
    runner = {"libcosim": "run_libcosim", "ecos": "run_ecos"}.get(master)

    if master == "container":
        import tempfile

        if not hasattr(interop_tools, "build_container"):
            return None, "interop_tools has no build_container"
        tmp = tempfile.mkdtemp(prefix="e2e_container_")
        try:
            container = interop_tools.build_container(plant, controller, tmp)
        except Exception as e:  # noqa: BLE001
            return None, f"building the fmu-manipulation-toolbox container failed: {e}"

        def run_one():
            return interop_tools.run_container(container, stop_time=stop_time, step_size=1e-4)
    else:
        if runner is None or not hasattr(interop_tools, runner):
            return None, f"interop_tools has no {runner}"

        def run_one():
            return getattr(interop_tools, runner)(plant, controller, stop_time=stop_time, step_size=1e-4)

    def once():
        r = run_one()
        if not r.completed:
            raise RuntimeError(f"{master}: {r.message}")
        q_end = [float(r.columns[f"q{i}"][-1]) for i in (1, 2, 3)] if "q1" in r.columns else []
        return r.wall_time, q_end

    return (once, _steps(stop_time), "records every step (its own observer)"), None


# --- helpers ---------------------------------------------------------------------------------


def build_mocks(out: Path) -> dict:
    """The mock FMUs of tests/python/mocks: "trivial" (the floor rows) and "model" (docs/model.md in C)."""
    sys.path.insert(0, str(REPO / "tests" / "python"))
    from mocks import build_mock_fmus

    trivial = build_mock_fmus(out / "trivial", "trivial")
    model = build_mock_fmus(out / "model", "model")
    return {"trivial": [str(p) for p in trivial], "model": [str(p) for p in model]}


def build_pythonfmu(out: Path) -> dict:
    from pythonfmu.builder import FmuBuilder

    out.mkdir(parents=True, exist_ok=True)
    fmu = FmuBuilder.build_FMU(HERE / "pythonfmu_controller" / "PyController.py", dest=out)
    return {"fmu": str(fmu)}


def python_info() -> dict:
    libdir = sysconfig.get_config_var("LIBDIR") or ""
    ldlib = sysconfig.get_config_var("LDLIBRARY") or ""
    return {
        "libpython": str(Path(libdir) / ldlib) if libdir and ldlib else "",
        "shared": bool(sysconfig.get_config_var("Py_ENABLE_SHARED")),
        "home": sys.base_prefix,
        "path": [p for p in sys.path if p.endswith("site-packages")],
        "version": sys.version.split()[0],
    }


def serve(once, steps: int, note: str) -> int:
    """The row as a server: 'run' -> one run, {"time": s, "q_end": [...]}; EOF or 'quit' ends."""
    print(json.dumps({"ready": True, "steps": steps, "note": note}), flush=True)
    for line in sys.stdin:
        if line.strip() != "run":
            break
        try:
            wall, q_end = once()
            print(json.dumps({"time": wall, "q_end": q_end}), flush=True)
        except Exception as e:  # noqa: BLE001 - the row's failure, reported to the caller
            traceback.print_exc(file=sys.stderr)
            print(json.dumps({"skip": f"failed: {type(e).__name__}: {e}"}), flush=True)
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("row")
    ap.add_argument("dir", nargs="?")
    ap.add_argument("--stop-time", type=float, default=10.0)
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--warmup", type=int, default=1)
    ap.add_argument("--plant", type=Path, default=FMU_DIR / "fmu_plant.fmu")
    ap.add_argument("--controller", type=Path, default=FMU_DIR / "fmu_controller.fmu")
    ap.add_argument("--mock-plant", type=Path)
    ap.add_argument("--mock-controller", type=Path)
    ap.add_argument("--serve", action="store_true",
                    help="set up, print {\"ready\": ...}, then one run per 'run' line on stdin "
                         "(end_to_end interleaves the rows this way)")
    a = ap.parse_args(argv)
    try:
        if a.row == "build-mocks":
            print(json.dumps(build_mocks(Path(a.dir))))
            return 0
        if a.row == "build-pythonfmu":
            print(json.dumps(build_pythonfmu(Path(a.dir))))
            return 0
        if a.row == "python-info":
            print(json.dumps(python_info()))
            return 0
        skip = None
        if a.row == "fmpy-driver":
            row = driver(a.plant, a.controller, a.stop_time, recording=False)
        elif a.row == "fmpy-driver-recording":
            row = driver(a.plant, a.controller, a.stop_time, recording=True)
        elif a.row == "fmpy-bare":
            row = bare(a.plant, a.controller, a.stop_time)
        elif a.row == "fmpy-floor-driver":
            row = driver(a.mock_plant, a.mock_controller, a.stop_time, recording=False)
        elif a.row == "fmpy-floor-bare":
            row = bare(a.mock_plant, a.mock_controller, a.stop_time)
        elif a.row == "pythonfmu-fmpy":
            row = bare(a.plant, a.controller, a.stop_time)
        elif a.row == "numba":
            row = numba_row(a.stop_time)
        elif a.row in ("libcosim", "ecos", "container"):
            row, skip = interop(a.row, a.plant, a.controller, a.stop_time)
        else:
            print(json.dumps({"skip": f"unknown row {a.row}"}))
            return 2
        if row is None:
            print(json.dumps({"skip": skip}))
            return 0
        once, steps, note = row
        if a.serve:
            return serve(once, steps, note)
        for _ in range(a.warmup):
            once()
        times, q_end = [], []
        for _ in range(a.runs):
            wall, q_end = once()
            times.append(wall)
        print(json.dumps({"times": times, "steps": steps, "q_end": q_end, "note": note}))
        return 0
    except Exception as e:  # noqa: BLE001 - reported as the row's failure
        traceback.print_exc(file=sys.stderr)
        print(json.dumps({"skip": f"failed: {type(e).__name__}: {e}"}))
        return 1


if __name__ == "__main__":
    sys.exit(main())
